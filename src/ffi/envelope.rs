//! `cagecast_envelope_build`: the closed, manifold, genus-0 envelope of a character made of
//! many parts, as a mesh a cage can be built on (see `cagecast::envelope`).

use super::inside::{read_triangles, soup_failure};
use super::mesh::{cagecast_mesh, read_points};
use super::{boundary, cagecast_status, failure, new_handle, out_param, Failure};
use crate::envelope::{build_envelope, EnvelopeError, EnvelopeOptions};

/// Options of `cagecast_envelope_build`; fill with `cagecast_envelope_options_init`.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct cagecast_envelope_options {
    /// `sizeof(cagecast_envelope_options)`, set by `cagecast_envelope_options_init`.
    pub struct_size: u32,
    /// Voxels along the skeleton's largest extent (default 160; at least 8).
    pub voxels_per_height: f64,
}

/// How an envelope was built; fill `struct_size` with `cagecast_envelope_report_init`.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct cagecast_envelope_report {
    /// `sizeof(cagecast_envelope_report)`, set by `cagecast_envelope_report_init`.
    pub struct_size: u32,
    /// Voxel side, in the character's units, and the grid's voxel counts.
    pub voxel_size: f64,
    pub grid: [usize; 3],
    /// Parts of the soup, and triangles turned to orient them outwards.
    pub parts: usize,
    pub turned_triangles: usize,
    /// Handles cut for genus 0: regions and voxels left out.
    pub cut_regions: usize,
    pub cut_voxels: usize,
    /// Distance from the envelope's vertices to the parts: mean and largest.
    pub distance_mean: f64,
    pub distance_max: f64,
    pub seconds: f64,
}

/// Fills `options` with the defaults and its `struct_size`. NULL is ignored.
#[no_mangle]
pub unsafe extern "C" fn cagecast_envelope_options_init(options: *mut cagecast_envelope_options) {
    if let Some(options) = unsafe { options.as_mut() } {
        *options = cagecast_envelope_options {
            struct_size: std::mem::size_of::<cagecast_envelope_options>() as u32,
            voxels_per_height: EnvelopeOptions::default().voxels_per_height,
        };
    }
}

/// Sets `report`'s `struct_size` (and zeroes the rest). NULL is ignored.
#[no_mangle]
pub unsafe extern "C" fn cagecast_envelope_report_init(report: *mut cagecast_envelope_report) {
    if let Some(report) = unsafe { report.as_mut() } {
        *report = cagecast_envelope_report {
            struct_size: std::mem::size_of::<cagecast_envelope_report>() as u32,
            ..Default::default()
        };
    }
}

/// Builds the envelope of the parts `triangles` over `positions` (as for
/// `cagecast_solid_create`) at a resolution tied to the rest skeleton's `joint_count` joint
/// positions (xyz triples; 0 joints: the parts' largest extent stands for the height).
///
/// - `options`: NULL for the defaults, else initialised by `cagecast_envelope_options_init`.
/// - `out_mesh`: receives the envelope (closed, manifold, genus 0) on success; the caller owns
///   it and frees it with `cagecast_mesh_free`. Untouched on failure.
/// - `out_report`: NULL, or initialised by `cagecast_envelope_report_init`; written on success.
///
/// Errors: those of `cagecast_solid_create`; `CAGECAST_INVALID_ARGUMENT` (a wrong
/// `struct_size`, a resolution below 8 or not finite), `CAGECAST_NON_FINITE_POINT` (a joint),
/// `CAGECAST_ENVELOPE_NOTHING_INSIDE` (every part thinner than a voxel),
/// `CAGECAST_ENVELOPE_GRID_TOO_LARGE`, `CAGECAST_ENVELOPE_FAILED` (an internal error, with the
/// reason). The result does not depend on the thread count. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn cagecast_envelope_build(
    positions: *const f64,
    vertex_count: usize,
    triangles: *const u32,
    triangle_count: usize,
    joints: *const f64,
    joint_count: usize,
    options: *const cagecast_envelope_options,
    out_mesh: *mut *mut cagecast_mesh,
    out_report: *mut cagecast_envelope_report,
) -> cagecast_status {
    boundary(|| {
        let out = unsafe { out_param(out_mesh, "out_mesh") }?;
        let options = unsafe { read_options(options) }?;
        let report_slot = unsafe { out_report.as_mut() };
        if let Some(report) = &report_slot {
            check_size(
                report.struct_size,
                size_of::<cagecast_envelope_report>(),
                "out_report",
            )?;
        }
        let points = unsafe { read_points(positions, vertex_count, "positions") }?;
        let triangles = unsafe { read_triangles(triangles, triangle_count) }?;
        let joints = unsafe { read_points(joints, joint_count, "joints") }?;
        let envelope = build_envelope(&points, &triangles, &joints, &options)
            .map_err(|e| envelope_failure(&e))?;
        if let Some(slot) = report_slot {
            let r = &envelope.report;
            *slot = cagecast_envelope_report {
                struct_size: slot.struct_size,
                voxel_size: r.voxel_size,
                grid: r.grid,
                parts: r.parts,
                turned_triangles: r.turned_triangles,
                cut_regions: r.cuts.len(),
                cut_voxels: r.cuts.iter().map(|c| c.voxels).sum(),
                distance_mean: r.distance_to_parts.mean,
                distance_max: r.distance_to_parts.max,
                seconds: r.seconds,
            };
        }
        *out = new_handle(cagecast_mesh {
            mesh: envelope.mesh,
            sphere: std::sync::OnceLock::new(),
        });
        Ok(())
    })
}

unsafe fn read_options(
    options: *const cagecast_envelope_options,
) -> Result<EnvelopeOptions, Box<Failure>> {
    let Some(options) = (unsafe { options.as_ref() }) else {
        return Ok(EnvelopeOptions::default());
    };
    check_size(
        options.struct_size,
        size_of::<cagecast_envelope_options>(),
        "options",
    )?;
    Ok(EnvelopeOptions {
        voxels_per_height: options.voxels_per_height,
    })
}

fn check_size(found: u32, expected: usize, name: &str) -> Result<(), Box<Failure>> {
    if found as usize == expected {
        return Ok(());
    }
    Err(failure(
        cagecast_status::CAGECAST_INVALID_ARGUMENT,
        format!(
            "{name}.struct_size is {found}, expected {expected}: initialise it with its _init call"
        ),
    ))
}

fn envelope_failure(error: &EnvelopeError) -> Box<Failure> {
    use cagecast_status::*;
    let status = match error {
        EnvelopeError::Soup(soup) => return soup_failure(soup),
        EnvelopeError::InvalidResolution { .. } => CAGECAST_INVALID_ARGUMENT,
        EnvelopeError::NonFiniteJoint { .. } => CAGECAST_NON_FINITE_POINT,
        EnvelopeError::NothingInside { .. } => CAGECAST_ENVELOPE_NOTHING_INSIDE,
        EnvelopeError::GridTooLarge { .. } => CAGECAST_ENVELOPE_GRID_TOO_LARGE,
        EnvelopeError::InvalidSurface(_) | EnvelopeError::NotGenusZero { .. } => {
            CAGECAST_ENVELOPE_FAILED
        }
    };
    failure(status, error.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_meshes::icosphere;

    #[test]
    fn an_envelope_is_built_through_the_c_call_and_bad_options_are_refused() {
        let sphere = icosphere(3);
        let flat: Vec<f64> = sphere.positions.iter().flat_map(|p| p.to_array()).collect();
        let indices: Vec<u32> = sphere.triangles.iter().flatten().copied().collect();
        let mut options = unsafe { std::mem::zeroed::<cagecast_envelope_options>() };
        unsafe { cagecast_envelope_options_init(&mut options) };
        options.voxels_per_height = 40.0;
        let mut report = cagecast_envelope_report::default();
        unsafe { cagecast_envelope_report_init(&mut report) };
        let build = |options: &cagecast_envelope_options, report: &mut cagecast_envelope_report| {
            let mut mesh = std::ptr::null_mut();
            let status = unsafe {
                cagecast_envelope_build(
                    flat.as_ptr(),
                    sphere.positions.len(),
                    indices.as_ptr(),
                    sphere.triangles.len(),
                    std::ptr::null(),
                    0,
                    options,
                    &mut mesh,
                    report,
                )
            };
            if !mesh.is_null() {
                unsafe { crate::ffi::mesh::cagecast_mesh_free(mesh) };
            }
            status
        };
        assert_eq!(build(&options, &mut report), cagecast_status::CAGECAST_OK);
        assert!(report.distance_max < 2.0 * report.voxel_size);
        assert_eq!(report.cut_regions, 0);
        let mut bad = options;
        bad.struct_size += 1;
        assert_eq!(
            build(&bad, &mut report),
            cagecast_status::CAGECAST_INVALID_ARGUMENT
        );
        bad = options;
        bad.voxels_per_height = f64::NAN;
        assert_eq!(
            build(&bad, &mut report),
            cagecast_status::CAGECAST_INVALID_ARGUMENT
        );
    }
}
