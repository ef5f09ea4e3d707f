//! `cagecast_solid`: inside/outside queries over any triangles (a closed skin, a skin with
//! holes, a soup of overlapping, open or inconsistently oriented parts), by generalized
//! winding numbers after each part is oriented (see `cagecast::raycast::Solid`).

use super::mesh::read_points;
use super::{
    boundary, cagecast_status, failure, free_handle, handle, input, new_handle, out_param, output,
    Failure,
};
use crate::raycast::{Solid, SolidError};
use glam::DVec3;
use rayon::prelude::*;

/// Inside/outside queries over a triangle soup. Opaque; created by `cagecast_solid_create`,
/// freed by `cagecast_solid_free`. Immutable, so one solid may be queried from any number of
/// threads at once.
#[allow(non_camel_case_types)]
pub struct cagecast_solid {
    solid: Solid,
}

/// The status and message of a soup that cannot answer inside queries.
pub(crate) fn soup_failure(error: &SolidError) -> Box<Failure> {
    use cagecast_status::*;
    let status = match error {
        SolidError::Empty => CAGECAST_EMPTY_SOUP,
        SolidError::NonFiniteVertex { .. } => CAGECAST_NON_FINITE_VERTEX,
        SolidError::VertexIndexOutOfRange { .. } => CAGECAST_INDEX_OUT_OF_RANGE,
        SolidError::NoVolume { .. } => CAGECAST_SOUP_WITHOUT_VOLUME,
        SolidError::TooManyTriangles { .. } => CAGECAST_INVALID_ARGUMENT,
    };
    failure(status, error.to_string())
}

/// Reads `triangle_count` triangles of three zero-based vertex indices.
pub(crate) unsafe fn read_triangles(
    ptr: *const u32,
    count: usize,
) -> Result<Vec<[u32; 3]>, Box<Failure>> {
    let flat = unsafe { input(ptr, count.saturating_mul(3), "triangles") }?;
    Ok(flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
}

/// Creates an inside/outside query object over triangles.
///
/// - `positions`: `vertex_count` xyz triples (3 * vertex_count doubles), copied.
/// - `triangles`: `triangle_count` triples of zero-based indices into `positions`, copied.
///   Any soup: parts need not be closed, connected or consistently oriented; each part
///   (triangles joined through shared edges, after welding equal positions) is oriented
///   first.
/// - `out_solid`: receives the new object on success. Untouched on failure.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`out_solid` NULL, or an array NULL
/// with a non-zero count); `CAGECAST_EMPTY_SOUP` (no triangles); `CAGECAST_INDEX_OUT_OF_RANGE`
/// (naming the 0-based triangle); `CAGECAST_NON_FINITE_VERTEX` (naming the 0-based vertex);
/// `CAGECAST_SOUP_WITHOUT_VOLUME` (every part is flat); `CAGECAST_INVALID_ARGUMENT` (more
/// triangles than 32-bit indices name). Ownership: the arrays are copied; the caller owns the
/// new solid and frees it with `cagecast_solid_free`. Aliasing: none (inputs are read-only).
/// Thread safety: thread-safe.
///
/// # Safety
/// Each array holds the number of elements its count gives; `out_solid` is writable.
#[no_mangle]
pub unsafe extern "C" fn cagecast_solid_create(
    positions: *const f64,
    vertex_count: usize,
    triangles: *const u32,
    triangle_count: usize,
    out_solid: *mut *mut cagecast_solid,
) -> cagecast_status {
    boundary(|| {
        let out = unsafe { out_param(out_solid, "out_solid") }?;
        let points = unsafe { read_points(positions, vertex_count, "positions") }?;
        let triangles = unsafe { read_triangles(triangles, triangle_count) }?;
        let solid = Solid::new(&points, &triangles).map_err(|e| soup_failure(&e))?;
        *out = new_handle(cagecast_solid { solid });
        Ok(())
    })
}

/// Whether each of `point_count` points (xyz triples) is inside the solid: `out_inside[i]`
/// is 1 when the winding number at point i is at least 1/2, else 0 (non-finite points are
/// outside). Points are tested in parallel; the result does not depend on the thread count.
/// `out_inside` must hold `point_count` bytes (`capacity`).
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`solid` or `out_inside` NULL, or
/// `points` NULL with a non-zero count); `CAGECAST_BUFFER_TOO_SMALL` (nothing is written).
/// Ownership: borrows `solid` and `points` for the call; `out_inside` is the caller's.
/// Aliasing: `out_inside` must not overlap `points`. Thread safety: thread-safe; any number
/// of threads may query one solid at once.
///
/// # Safety
/// `solid` is NULL or a live solid; the arrays hold the elements their counts give.
#[no_mangle]
pub unsafe extern "C" fn cagecast_solid_contains(
    solid: *const cagecast_solid,
    points: *const f64,
    point_count: usize,
    out_inside: *mut u8,
    capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let solid = &unsafe { handle(solid, "solid") }?.solid;
        let points = unsafe { read_points(points, point_count, "points") }?;
        let flags = query(&points, |p| u8::from(solid.contains(p)));
        unsafe { output(out_inside, capacity, point_count, "out_inside") }?.copy_from_slice(&flags);
        Ok(())
    })
}

/// The generalized winding number at each of `point_count` points (xyz triples), within
/// `CAGECAST_WINDING_ERROR_BOUND` of the exact sum: about 1 inside a part, 2 where two
/// overlap, 0 outside. `out_winding` must hold `point_count` doubles (`capacity`).
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`solid` or `out_winding` NULL, or
/// `points` NULL with a non-zero count); `CAGECAST_BUFFER_TOO_SMALL` (nothing is written).
/// Ownership: borrows `solid` and `points` for the call; `out_winding` is the caller's.
/// Aliasing: `out_winding` must not overlap `points`. Thread safety: thread-safe; the result
/// does not depend on the thread count.
///
/// # Safety
/// `solid` is NULL or a live solid; the arrays hold the elements their counts give.
#[no_mangle]
pub unsafe extern "C" fn cagecast_solid_winding_numbers(
    solid: *const cagecast_solid,
    points: *const f64,
    point_count: usize,
    out_winding: *mut f64,
    capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let solid = &unsafe { handle(solid, "solid") }?.solid;
        let points = unsafe { read_points(points, point_count, "points") }?;
        let values = query(&points, |p| solid.winding_number(p));
        unsafe { output(out_winding, capacity, point_count, "out_winding") }?
            .copy_from_slice(&values);
        Ok(())
    })
}

/// Largest difference between `cagecast_solid_winding_numbers` and the exact sum.
#[allow(dead_code)] // for C callers (cbindgen exports it); a test ties it to the library's bound
pub const CAGECAST_WINDING_ERROR_BOUND: f64 = 0.05;

/// Frees a solid.
///
/// Statuses: none (cannot fail). Ownership: takes back a solid from `cagecast_solid_create`;
/// NULL is accepted and ignored. Aliasing: the solid must not be used afterwards. Thread
/// safety: no other call may use the solid during or after this one.
///
/// # Safety
/// `solid` is NULL or a solid from `cagecast_solid_create` not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_solid_free(solid: *mut cagecast_solid) {
    unsafe { free_handle(solid) }
}

fn query<T: Send>(points: &[DVec3], answer: impl Fn(DVec3) -> T + Sync) -> Vec<T> {
    points
        .par_iter()
        .with_min_len(256)
        .map(|&p| answer(p))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_meshes::unit_cube;

    fn create(
        positions: &[DVec3],
        triangles: &[[u32; 3]],
    ) -> (cagecast_status, *mut cagecast_solid) {
        let flat: Vec<f64> = positions.iter().flat_map(|p| p.to_array()).collect();
        let indices: Vec<u32> = triangles.iter().flatten().copied().collect();
        let mut out = std::ptr::null_mut();
        let status = unsafe {
            cagecast_solid_create(
                flat.as_ptr(),
                positions.len(),
                indices.as_ptr(),
                triangles.len(),
                &mut out,
            )
        };
        (status, out)
    }

    #[test]
    fn a_solid_answers_inside_in_parallel_and_bad_soups_have_their_own_statuses() {
        let cube = unit_cube();
        let (status, solid) = create(&cube.positions, &cube.triangles);
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        let points = [0.0, 0.0, 0.0, 2.0, 0.0, 0.0];
        let mut inside = [9u8; 2];
        let status =
            unsafe { cagecast_solid_contains(solid, points.as_ptr(), 2, inside.as_mut_ptr(), 2) };
        assert_eq!((status, inside), (cagecast_status::CAGECAST_OK, [1, 0]));
        let status =
            unsafe { cagecast_solid_contains(solid, points.as_ptr(), 2, inside.as_mut_ptr(), 1) };
        assert_eq!(status, cagecast_status::CAGECAST_BUFFER_TOO_SMALL);
        unsafe { cagecast_solid_free(solid) };
        assert_eq!(
            create(&cube.positions, &[]).0,
            cagecast_status::CAGECAST_EMPTY_SOUP
        );
        let mut nan = cube.positions.clone();
        nan[0].x = f64::NAN;
        assert_eq!(
            create(&nan, &cube.triangles).0,
            cagecast_status::CAGECAST_NON_FINITE_VERTEX
        );
        let flat: Vec<DVec3> = cube
            .positions
            .iter()
            .map(|p| DVec3::new(p.x, p.y, 0.0))
            .collect();
        assert_eq!(
            create(&flat, &[[0, 1, 3], [0, 3, 2]]).0,
            cagecast_status::CAGECAST_SOUP_WITHOUT_VOLUME
        );
        assert_eq!(
            CAGECAST_WINDING_ERROR_BOUND,
            crate::raycast::WINDING_ERROR_BOUND
        );
    }
}
