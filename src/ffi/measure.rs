//! Fit measurement through the C ABI: Metro-style point-to-surface distances.

use super::{
    boundary, cagecast_progress_fn, cagecast_status, handle, mesh::cagecast_mesh,
    mesh::read_points, out_param, with_progress,
};
use crate::metrics::one_sided_distance;
use std::ffi::c_void;

/// Distance figures; the `_percent` fields are % of the surface's bounding-box diagonal.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct cagecast_distance_stats {
    pub count: usize,
    pub mean: f64,
    pub rms: f64,
    pub max: f64,
    pub mean_percent: f64,
    pub max_percent: f64,
}

/// Distances from `point_count` points (xyz triples, e.g. surface samples or the vertices of a
/// mapped mesh) to the nearest point of `surface`. Progress stage "measure".
/// Errors: `CAGECAST_EMPTY_POINTS`, `CAGECAST_NON_FINITE_POINT`, `CAGECAST_INVALID_ARGUMENT`
/// for a point with a coordinate beyond +-1e15 (its message names the 0-based point),
/// `CAGECAST_CANCELLED`.
#[no_mangle]
pub unsafe extern "C" fn cagecast_measure_distance(
    points: *const f64,
    point_count: usize,
    surface: *const cagecast_mesh,
    progress: cagecast_progress_fn,
    user_data: *mut c_void,
    out_stats: *mut cagecast_distance_stats,
) -> cagecast_status {
    boundary(|| {
        let surface = &unsafe { handle(surface, "surface") }?.mesh;
        let points = unsafe { read_points(points, point_count, "points") }?;
        let out = unsafe { out_param(out_stats, "out_stats") }?;
        if points.is_empty() {
            return Err(crate::mvc::MvcError::EmptyPoints.into());
        }
        check_in_range(&points)?;
        let stats = with_progress(progress, user_data, |p| {
            one_sided_distance(&points, surface.bvh(), None, &p)
        })?;
        let diagonal = surface.diagonal();
        *out = cagecast_distance_stats {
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
