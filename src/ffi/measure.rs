//! Fit measurement through the C ABI: Metro-style point-to-surface distances.

use super::{
    boundary, cagecast_progress_fn, cagecast_status, handle, init_struct, mesh::cagecast_mesh,
    mesh::read_points, sized_output, with_progress, Extensible,
};
use crate::metrics::one_sided_distance;
use std::ffi::c_void;

/// Distance figures; the `_percent` fields are % of the surface's bounding-box diagonal. Set
/// up with `cagecast_distance_stats_init()`.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct cagecast_distance_stats {
    /// `sizeof(struct cagecast_distance_stats)`, set by `cagecast_distance_stats_init`.
    pub struct_size: u32,
    pub count: usize,
    pub mean: f64,
    pub rms: f64,
    pub max: f64,
    pub mean_percent: f64,
    pub max_percent: f64,
}

// SAFETY: repr(C) with `struct_size: u32` first.
unsafe impl Extensible for cagecast_distance_stats {}

/// Fills `stats` with zeros and its `struct_size`, ready for `cagecast_mesh_measure_distance`.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`stats` NULL). Ownership: `stats` is
/// the caller's. Aliasing: none. Thread safety: callable from any thread.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_distance_stats_init(
    stats: *mut cagecast_distance_stats,
) -> cagecast_status {
    let zero = cagecast_distance_stats {
        struct_size: cagecast_distance_stats::SIZE,
        ..Default::default()
    };
    unsafe { init_struct(stats, zero, "stats") }
}

/// Distances from `point_count` points (xyz triples, e.g. surface samples or the vertices of a
/// mapped mesh) to the nearest point of `surface`. Progress stage "measure".
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`surface` or `out_stats` NULL, or
/// `points` NULL with a non-zero count); `CAGECAST_INVALID_ARGUMENT` (wrong
/// `out_stats->struct_size`, or a point with a coordinate beyond +-1e15: the message names
/// the 0-based point); `CAGECAST_EMPTY_POINTS`; `CAGECAST_NON_FINITE_POINT`;
/// `CAGECAST_CANCELLED`. Ownership: borrows `surface` and `points` for the call; `out_stats`
/// is the caller's, written only on success. Aliasing: none. Thread safety: thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_mesh_measure_distance(
    surface: *const cagecast_mesh,
    points: *const f64,
    point_count: usize,
    progress: cagecast_progress_fn,
    user_data: *mut c_void,
    out_stats: *mut cagecast_distance_stats,
) -> cagecast_status {
    boundary(|| {
        let surface = &unsafe { handle(surface, "surface") }?.mesh;
        let points = unsafe { read_points(points, point_count, "points") }?;
        let out = unsafe { sized_output(out_stats, "out_stats") }?;
        if points.is_empty() {
            return Err(crate::mvc::MvcError::EmptyPoints.into());
        }
        check_in_range(&points)?;
        let stats = with_progress(progress, user_data, |p| {
            one_sided_distance(&points, surface.bvh(), None, &p)
        })?;
        let diagonal = surface.diagonal();
        *out = cagecast_distance_stats {
            struct_size: cagecast_distance_stats::SIZE,
            count: stats.count,
            mean: stats.mean,
            rms: stats.rms,
            max: stats.max,
            mean_percent: 100.0 * stats.mean / diagonal,
            max_percent: 100.0 * stats.max / diagonal,
        };
        Ok(())
    })
}

/// Distances square coordinate differences: points beyond the range a mesh may have are
/// refused by name rather than reported as an infinite distance.
fn check_in_range(points: &[glam::DVec3]) -> Result<(), crate::error::Error> {
    let limit = crate::mesh::MAX_COORDINATE;
    match points.iter().position(|p| p.abs().max_element() > limit) {
        Some(index) => Err(crate::error::Error::Argument(format!(
            "point {index} (0-based) has a coordinate beyond the supported range of +-{limit:e}"
        ))),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_far_point_is_named_not_called_distance_0() {
        let points = [glam::DVec3::ZERO, glam::DVec3::new(0.0, 1e300, 0.0)];
        let error = super::check_in_range(&points).unwrap_err().to_string();
        assert!(error.contains("point 1 (0-based)"), "{error}");
    }
}
