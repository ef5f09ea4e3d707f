//! `cagecast_binding`: mean value coordinates of a point set with respect to a cage, and the
//! one-shot streaming map.

use super::{
    boundary, cage::cagecast_cage, cagecast_progress_fn, cagecast_status, failure, free_handle,
    handle, input, mesh::read_points, new_handle, out_param, output, with_progress, CallResult,
    Failure,
};
use crate::mesh::{Mesh, MeshError};
use crate::mvc::{map_points, Binding};
use glam::DVec3;
use std::ffi::c_void;

/// Stored mean value weights (computed in f64, stored as f32: one row of cage-vertex weights
/// per point). Immutable once created; any number of threads may deform with it at once.
#[allow(non_camel_case_types)]
pub struct cagecast_binding {
    pub(crate) binding: Binding,
}

pub(crate) fn write_points(points: &[DVec3], out: *mut f64, capacity: usize) -> CallResult {
    let target = unsafe { output(out, capacity, points.len() * 3, "out_points") }?;
    for (chunk, p) in target.chunks_exact_mut(3).zip(points) {
        chunk.copy_from_slice(&p.to_array());
    }
    Ok(())
}

/// Binds `point_count` points (xyz triples) to `cage`: computes their mean value coordinates
/// (Ju, Schaefer and Warren 2005) in parallel. Points may lie outside the cage (weights stay
/// finite; some may be negative). Progress stage "bind", possibly from worker threads.
/// Memory: 4 * point_count * cage vertex count bytes (weights are stored as f32).
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`cage` or `out_binding` NULL, or
/// `points` NULL with a non-zero count); `CAGECAST_EMPTY_POINTS`; `CAGECAST_NON_FINITE_POINT`;
/// `CAGECAST_WEIGHTS_UNDEFINED` (a point too far from the cage for f64); `CAGECAST_CANCELLED`.
/// Ownership: the caller owns the new binding (`*out_binding`, written only on success) and
/// frees it with `cagecast_binding_free`; it keeps no reference to `cage` or `points`.
/// Aliasing: none (inputs are read-only). Thread safety: thread-safe, except during a repair
/// of the same cage.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_binding_create(
    cage: *const cagecast_cage,
    points: *const f64,
    point_count: usize,
    progress: cagecast_progress_fn,
    user_data: *mut c_void,
    out_binding: *mut *mut cagecast_binding,
) -> cagecast_status {
    boundary(|| {
        let cage = &unsafe { handle(cage, "cage") }?.cage;
        let points = unsafe { read_points(points, point_count, "points") }?;
        let out = unsafe { out_param(out_binding, "out_binding") }?;
        let binding = with_progress(progress, user_data, |p| {
            Binding::new(&cage.positions, &cage.triangles, &points, p)
        })?;
        *out = new_handle(cagecast_binding { binding });
        Ok(())
    })
}

/// Binds `point_count` points (xyz triples) to a cage the host supplies (e.g. a TD's own
/// hand-built cage): `vertex_count` positions (xyz triples) and `triangle_count` triangles
/// (3 zero-based vertex indices each, counter-clockwise seen from outside). The cage is
/// validated first as a closed, manifold, consistently and outward oriented surface; then
/// the binding is computed exactly as `cagecast_binding_create` computes it for a built cage
/// with these positions and triangles (the same weights, bit for bit). Deform it with
/// `cagecast_binding_deform_positions` (the host's animated positions, same vertex order), or
/// with `cagecast_binding_deform` and a cage of the same triangles. Progress stage "bind".
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`out_binding` NULL, or an array NULL
/// with a non-zero count); `CAGECAST_INVALID_ARGUMENT` (a count too large to address);
/// `CAGECAST_MALFORMED_CAGE` (no triangles, an index past the positions, a non-finite
/// position, a degenerate triangle, several pieces); `CAGECAST_HOST_CAGE_OPEN`;
/// `CAGECAST_HOST_CAGE_NON_MANIFOLD`; `CAGECAST_HOST_CAGE_INCONSISTENT_ORIENTATION`;
/// `CAGECAST_HOST_CAGE_INSIDE_OUT`; `CAGECAST_EMPTY_POINTS`; `CAGECAST_NON_FINITE_POINT`;
/// `CAGECAST_WEIGHTS_UNDEFINED`; `CAGECAST_CANCELLED`. The messages name the offending
/// triangle, edge or vertex (0-based).
/// Ownership: the arrays are only read during the call; the caller owns the new binding
/// (`*out_binding`, written only on success) and frees it with `cagecast_binding_free`.
/// Aliasing: none (inputs are read-only). Thread safety: thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_binding_create_for_cage(
    cage_positions: *const f64,
    vertex_count: usize,
    cage_triangles: *const u32,
    triangle_count: usize,
    points: *const f64,
    point_count: usize,
    progress: cagecast_progress_fn,
    user_data: *mut c_void,
    out_binding: *mut *mut cagecast_binding,
) -> cagecast_status {
    boundary(|| {
        let positions = unsafe { read_points(cage_positions, vertex_count, "cage_positions") }?;
        let flat = unsafe {
            input(
                cage_triangles,
                triangle_count.saturating_mul(3),
                "cage_triangles",
            )
        }?;
        let points = unsafe { read_points(points, point_count, "points") }?;
        let out = unsafe { out_param(out_binding, "out_binding") }?;
        let triangles: Vec<[u32; 3]> = flat.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
        check_host_cage(&positions, &triangles)?;
        let binding = with_progress(progress, user_data, |p| {
            Binding::new(&positions, &triangles, &points, p)
        })?;
        *out = new_handle(cagecast_binding { binding });
        Ok(())
    })
}

/// A host's cage must be a valid closed surface (the one validation every surface gets,
/// [`Mesh::from_triangles`]) that faces outward as handed in.
fn check_host_cage(positions: &[DVec3], triangles: &[[u32; 3]]) -> CallResult {
    let status_of = |error: &MeshError| match error {
        MeshError::Open { .. } => cagecast_status::CAGECAST_HOST_CAGE_OPEN,
        MeshError::NonManifoldEdge { .. } => cagecast_status::CAGECAST_HOST_CAGE_NON_MANIFOLD,
        MeshError::InconsistentOrientation { .. } => {
            cagecast_status::CAGECAST_HOST_CAGE_INCONSISTENT_ORIENTATION
        }
        _ => cagecast_status::CAGECAST_MALFORMED_CAGE,
    };
    let surface = Mesh::from_triangles(positions, triangles)
        .map_err(|e| failure(status_of(&e), format!("host cage: {e}")))?;
    if surface.was_turned_outward() {
        return Err(failure(
            cagecast_status::CAGECAST_HOST_CAGE_INSIDE_OUT,
            "host cage: its triangles face inward (negative enclosed volume); reverse every triangle's winding",
        ));
    }
    Ok(())
}

/// Number of vertices of the cage the points were bound to (0 for NULL): the length of each
/// row of `cagecast_binding_copy_weights`.
///
/// Statuses: none (cannot fail). Ownership: borrows `binding` for the call. Aliasing: none.
/// Thread safety: thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_binding_cage_vertex_count(
    binding: *const cagecast_binding,
) -> usize {
    unsafe { binding.as_ref() }.map_or(0, |b| b.binding.cage_vertex_count())
}

/// Copies the weight rows of `index_count` bound points (`point_indices`, 0-based indices
/// into the bound points) into `out_weights`: row r holds the `n =
/// cagecast_binding_cage_vertex_count(binding)` weights of point `point_indices[r]`, one per
/// cage vertex, at `out_weights[r * n .. (r + 1) * n]`; `capacity` (in elements) must be at
/// least `index_count * n`. The rows are the weights deformation applies (stored as f32,
/// normalized in f64 here), so each row sums to 1 (to f64 rounding) and
/// `sum_i row[i] * cage_position[i]` is the deformed point.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`binding` or `out_weights` NULL, or
/// `point_indices` NULL with a non-zero count); `CAGECAST_INVALID_ARGUMENT` (an index past
/// the bound points; the message names it); `CAGECAST_BUFFER_TOO_SMALL`. Nothing is written
/// on failure.
/// Ownership: borrows `binding` and `point_indices`; `out_weights` is the caller's.
/// Aliasing: `out_weights` must not overlap `point_indices`. Thread safety: thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_binding_copy_weights(
    binding: *const cagecast_binding,
    point_indices: *const u32,
    index_count: usize,
    out_weights: *mut f64,
    capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let binding = &unsafe { handle(binding, "binding") }?.binding;
        let indices = unsafe { input(point_indices, index_count, "point_indices") }?;
        let rows = weight_rows(binding, indices)?;
        let n = binding.cage_vertex_count();
        let target = unsafe { output(out_weights, capacity, indices.len() * n, "out_weights") }?;
        for (out, row) in target.chunks_exact_mut(n.max(1)).zip(&rows) {
            let sum: f64 = row.iter().map(|&w| f64::from(w)).sum();
            out.iter_mut()
                .zip(row.iter())
                .for_each(|(o, &w)| *o = f64::from(w) / sum);
        }
        Ok(())
    })
}

/// The stored rows of the listed points, each index checked.
fn weight_rows<'a>(binding: &'a Binding, indices: &[u32]) -> Result<Vec<&'a [f32]>, Box<Failure>> {
    indices
        .iter()
        .enumerate()
        .map(|(r, &index)| {
            binding.weights(index as usize).ok_or_else(|| {
                failure(
                    cagecast_status::CAGECAST_INVALID_ARGUMENT,
                    format!(
                        "point_indices[{r}] is {index} but the binding has {} points",
                        binding.point_count()
                    ),
                )
            })
        })
        .collect()
}

/// Frees a binding.
///
/// Statuses: none (cannot fail). Ownership: takes back a binding from
/// `cagecast_binding_create`; NULL is accepted and ignored. Aliasing: none. Thread safety: no
/// other call may use the binding during or after this one.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_binding_free(binding: *mut cagecast_binding) {
    unsafe { free_handle(binding) }
}

/// Number of bound points (0 for NULL).
///
/// Statuses: none (cannot fail). Ownership: borrows `binding` for the call. Aliasing: none.
/// Thread safety: thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_binding_point_count(binding: *const cagecast_binding) -> usize {
    unsafe { binding.as_ref() }.map_or(0, |b| b.binding.point_count())
}

/// Moves the bound points with `target_cage`, which must have the bound cage's triangles.
/// `out_points` must hold 3 * point_count doubles (`capacity` in elements); written only on
/// success.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`binding`, `target_cage` or
/// `out_points` NULL); `CAGECAST_CONNECTIVITY_MISMATCH` (other vertex count or triangles);
/// `CAGECAST_BUFFER_TOO_SMALL`. Ownership: borrows the handles for the call; `out_points` is
/// the caller's. Aliasing: none. Thread safety: thread-safe, except during a repair of
/// `target_cage`.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_binding_deform(
    binding: *const cagecast_binding,
    target_cage: *const cagecast_cage,
    out_points: *mut f64,
    capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let binding = &unsafe { handle(binding, "binding") }?.binding;
        let cage = &unsafe { handle(target_cage, "target_cage") }?.cage;
        let mut moved = vec![DVec3::ZERO; binding.point_count()];
        binding.deform_with_triangles(&cage.positions, &cage.triangles, &mut moved)?;
        write_points(&moved, out_points, capacity)
    })
}

/// Moves the bound points with raw cage positions (`cage_vertex_count` xyz triples, the bound
/// cage's vertex order), e.g. a cage animated in the host. `out_points` as in
/// `cagecast_binding_deform`.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`binding` or `out_points` NULL, or
/// `cage_positions` NULL with a non-zero count); `CAGECAST_CONNECTIVITY_MISMATCH` (the count
/// differs from the bound cage's); `CAGECAST_MALFORMED_CAGE` (a NaN or infinite position);
/// `CAGECAST_BUFFER_TOO_SMALL`. Ownership: borrows everything for the call. Aliasing:
/// `out_points` must not overlap `cage_positions`. Thread safety: thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_binding_deform_positions(
    binding: *const cagecast_binding,
    cage_positions: *const f64,
    cage_vertex_count: usize,
    out_points: *mut f64,
    capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let binding = &unsafe { handle(binding, "binding") }?.binding;
        let positions =
            unsafe { read_points(cage_positions, cage_vertex_count, "cage_positions") }?;
        let mut moved = vec![DVec3::ZERO; binding.point_count()];
        binding.deform(&positions, &mut moved)?;
        write_points(&moved, out_points, capacity)
    })
}

/// One-shot map of `point_count` points from `template_cage` into `target_cage` (same
/// triangles) without storing weights: memory stays small for any number of points. The
/// result equals bind + deform bit for bit. Progress stage "map". `out_points` holds
/// `capacity` doubles, at least 3 * point_count.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (a cage or `out_points` NULL, or `points`
/// NULL with a non-zero count); `CAGECAST_BUFFER_TOO_SMALL`; `CAGECAST_CONNECTIVITY_MISMATCH`;
/// `CAGECAST_EMPTY_POINTS`; `CAGECAST_NON_FINITE_POINT`; `CAGECAST_WEIGHTS_UNDEFINED`;
/// `CAGECAST_CANCELLED`. Ownership: borrows everything for the call. Aliasing: `out_points`
/// may be `points` (the points are copied first). Thread safety: thread-safe, except during a
/// repair of either cage.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_map_points(
    template_cage: *const cagecast_cage,
    target_cage: *const cagecast_cage,
    points: *const f64,
    point_count: usize,
    progress: cagecast_progress_fn,
    user_data: *mut c_void,
    out_points: *mut f64,
    capacity: usize,
) -> cagecast_status {
    boundary(|| {
        let template = &unsafe { handle(template_cage, "template_cage") }?.cage;
        let target = &unsafe { handle(target_cage, "target_cage") }?.cage;
        let points = unsafe { read_points(points, point_count, "points") }?;
        unsafe { output(out_points, capacity, point_count * 3, "out_points") }?;
        crate::retarget::check_same_connectivity(template, target)?;
        let mapped = with_progress(progress, user_data, |p| {
            map_points(
                &template.positions,
                &template.triangles,
                &target.positions,
                &points,
                p,
            )
        })?;
        write_points(&mapped, out_points, capacity)
    })
}
