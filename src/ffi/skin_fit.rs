//! `cagecast_mesh_fit_points`: the retarget's skin fit of mapped geometry, for hosts that map with
//! their own bindings.

use super::{
    binding::write_points, boundary, cagecast_status, failure, handle, init_struct,
    mesh::cagecast_mesh, mesh::read_points, sized_optional_output, CallResult, Extensible,
};
use crate::mvc::{check_points, MvcError};
use crate::retarget::skin_fit::fit_to_skin;
use glam::DVec3;

/// The radius the retarget command uses, as a fraction of the target skin's bounding-box
/// diagonal.
#[allow(dead_code)] // for C callers (cbindgen exports it); a test ties it to the retarget's radius
pub const CAGECAST_SKIN_FIT_DEFAULT_RADIUS: f64 = 0.02;

/// What `cagecast_mesh_fit_points` did; set up with `cagecast_skin_fit_report_init()`.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct cagecast_skin_fit_report {
    /// `sizeof(struct cagecast_skin_fit_report)`, set by `cagecast_skin_fit_report_init`.
    pub struct_size: u32,
    /// The radius used, in the target's units.
    pub radius: f64,
    /// Points that moved, and the longest move (target units).
    pub moved_points: usize,
    pub largest_move: f64,
}

// SAFETY: repr(C) with `struct_size: u32` first.
unsafe impl Extensible for cagecast_skin_fit_report {}

/// Fills `report` with zeros and its `struct_size`, ready for `cagecast_mesh_fit_points`.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`report` NULL). Ownership: `report` is
/// the caller's. Aliasing: none. Thread safety: callable from any thread.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_skin_fit_report_init(
    report: *mut cagecast_skin_fit_report,
) -> cagecast_status {
    let zero = cagecast_skin_fit_report {
        struct_size: cagecast_skin_fit_report::SIZE,
        ..Default::default()
    };
    unsafe { init_struct(report, zero, "report") }
}

/// Fits points mapped into a target to the target's skin, as `cagecast retarget` does after
/// its mean value mapping: every point within `radius_fraction` of the target skin's
/// bounding-box diagonal from the mapped template skin moves by that skin's smoothed miss of
/// `target_skin`, fading out with depth (`CAGECAST_SKIN_FIT_DEFAULT_RADIUS` is the usual
/// radius); a point that is then still outside `target_skin` but within the radius of it is
/// pulled to just under its surface (1% of the radius deep). Deep points do not move.
///
/// - `mapped_skin`: the template skin's `mapped_skin_count` vertices (xyz triples) mapped the
///   same way as the points (e.g. bound to the template cage and deformed with the target cage).
/// - `points`: `point_count` mapped points (xyz triples); `out_points` receives the fitted
///   points (3 * point_count doubles of `capacity`).
/// - `out_report`: NULL, or set up by `cagecast_skin_fit_report_init`.
///
/// Nothing is written on failure. The result does not depend on the thread count.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`target_skin` or `out_points` NULL, or
/// an array NULL with a non-zero count); `CAGECAST_EMPTY_POINTS` (no points or no skin
/// vertices); `CAGECAST_NON_FINITE_POINT` (naming the point or skin vertex);
/// `CAGECAST_INVALID_ARGUMENT` (radius not within (1e-9, 1], or a wrong
/// `out_report->struct_size`); `CAGECAST_BUFFER_TOO_SMALL`.
/// Ownership: borrows everything for the call; the outputs are the caller's.
/// Aliasing: the inputs are copied before anything is written, so `out_points` may alias
/// `points` or `mapped_skin`. Thread safety: thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_mesh_fit_points(
    target_skin: *const cagecast_mesh,
    mapped_skin: *const f64,
    mapped_skin_count: usize,
    radius_fraction: f64,
    points: *const f64,
    point_count: usize,
    out_points: *mut f64,
    capacity: usize,
    out_report: *mut cagecast_skin_fit_report,
) -> cagecast_status {
    boundary(|| {
        let target = &unsafe { handle(target_skin, "target_skin") }?.mesh;
        let skin = unsafe { read_points(mapped_skin, mapped_skin_count, "mapped_skin") }?;
        let moving = unsafe { read_points(points, point_count, "points") }?;
        let report_out = unsafe { sized_optional_output(out_report, "out_report") }?;
        check_inputs(&skin, &moving, radius_fraction)?;
        let (fitted, report) =
            fit_to_skin(&skin, target, &moving, radius_fraction * target.diagonal());
        write_points(&fitted, out_points, capacity)?;
        if let Some(out) = report_out {
            *out = cagecast_skin_fit_report {
                struct_size: cagecast_skin_fit_report::SIZE,
                radius: report.radius,
                moved_points: report.moved_points,
                largest_move: report.largest_move,
            };
        }
        Ok(())
    })
}

fn check_inputs(skin: &[DVec3], points: &[DVec3], radius_fraction: f64) -> CallResult {
    match check_points(skin) {
        Err(MvcError::NonFinitePoint { index }) => {
            return Err(failure(
                cagecast_status::CAGECAST_NON_FINITE_POINT,
                format!("mapped skin vertex {index} has a NaN or infinite coordinate"),
            ));
        }
        Err(MvcError::EmptyPoints) => {
            return Err(failure(
                cagecast_status::CAGECAST_EMPTY_POINTS,
                "the skin fit needs mapped skin vertices",
            ))
        }
        _ => {}
    }
    check_points(points)?;
    if !(radius_fraction > 1e-9 && radius_fraction <= 1.0) {
        return Err(failure(
            cagecast_status::CAGECAST_INVALID_ARGUMENT,
            format!("skin fit radius {radius_fraction} must be a fraction of the diagonal within (1e-9, 1]"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_default_radius_is_the_retargets() {
        assert_eq!(
            super::CAGECAST_SKIN_FIT_DEFAULT_RADIUS,
            crate::retarget::skin_fit::DEFAULT_RADIUS
        );
    }
}
