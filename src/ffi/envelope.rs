//! `cagecast_envelope_build`: the closed, manifold, genus-0 envelope of a character made of
//! many parts, as a mesh a cage can be built on (see `cagecast::envelope`).

use super::inside::{read_triangles, soup_failure};
use super::mesh::{cagecast_mesh, read_points};
use super::{
    boundary, cagecast_status, failure, init_struct, new_handle, out_param, sized_input,
    sized_optional_output, Extensible, Failure,
};
use crate::envelope::{build_envelope, EnvelopeError, EnvelopeOptions, EnvelopeReport};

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

// SAFETY: repr(C) with `struct_size: u32` first.
unsafe impl Extensible for cagecast_envelope_options {}
// SAFETY: repr(C) with `struct_size: u32` first.
unsafe impl Extensible for cagecast_envelope_report {}

/// Fills `options` with the defaults and its `struct_size`.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`options` NULL). Ownership: `options`
/// is the caller's. Aliasing: none. Thread safety: callable from any thread.
///
/// # Safety
/// `options` is NULL or points to writable memory for one `cagecast_envelope_options`.
#[no_mangle]
pub unsafe extern "C" fn cagecast_envelope_options_init(
    options: *mut cagecast_envelope_options,
) -> cagecast_status {
    let defaults = cagecast_envelope_options {
        struct_size: cagecast_envelope_options::SIZE,
        voxels_per_height: EnvelopeOptions::default().voxels_per_height,
    };
    unsafe { init_struct(options, defaults, "options") }
}

/// Fills `report` with zeros and its `struct_size`, ready for `cagecast_envelope_build`.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`report` NULL). Ownership: `report` is
/// the caller's. Aliasing: none. Thread safety: callable from any thread.
///
/// # Safety
/// `report` is NULL or points to writable memory for one `cagecast_envelope_report`.
#[no_mangle]
pub unsafe extern "C" fn cagecast_envelope_report_init(
    report: *mut cagecast_envelope_report,
) -> cagecast_status {
    let zero = cagecast_envelope_report {
        struct_size: cagecast_envelope_report::SIZE,
        ..Default::default()
    };
    unsafe { init_struct(report, zero, "report") }
}

/// Builds the envelope of the parts `triangles` over `positions` (as for
/// `cagecast_solid_create`) at a resolution tied to the rest skeleton's `joint_count` joint
/// positions (xyz triples; 0 joints: the parts' largest extent stands for the height). Use it
/// when `cagecast_mesh_prepare` cannot make one closed genus-0 skin of a character's parts;
/// the envelope is then the skin a cage is built on.
///
/// - `options`: NULL for the defaults, else initialised by `cagecast_envelope_options_init`.
/// - `out_mesh`: receives the envelope (closed, manifold, genus 0) on success.
/// - `out_report`: NULL, or initialised by `cagecast_envelope_report_init`; written on success.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`out_mesh` NULL, or an array NULL
/// with a non-zero count); `CAGECAST_EMPTY_SOUP`; `CAGECAST_INDEX_OUT_OF_RANGE`;
/// `CAGECAST_NON_FINITE_VERTEX`; `CAGECAST_SOUP_WITHOUT_VOLUME` (as `cagecast_solid_create`);
/// `CAGECAST_INVALID_ARGUMENT` (a wrong `struct_size`, a resolution below 8 or not finite);
/// `CAGECAST_NON_FINITE_POINT` (a joint); `CAGECAST_ENVELOPE_NOTHING_INSIDE` (every part
/// thinner than a voxel); `CAGECAST_ENVELOPE_GRID_TOO_LARGE`; `CAGECAST_ENVELOPE_FAILED` (an
/// internal error, with the reason). Indices in messages are 0-based.
/// Ownership: the arrays are copied and `options` borrowed for the call; the caller owns
/// `*out_mesh` and frees it with `cagecast_mesh_free`; `out_report` is the caller's. Nothing
/// is written on failure. Aliasing: the outputs must not overlap the inputs.
/// Thread safety: thread-safe; the result does not depend on the thread count.
///
/// # Safety
/// Each array holds the number of elements its count gives; `options` and `out_report` are
/// NULL or initialised by their `*_init` call; `out_mesh` is writable.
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
        let report_slot = unsafe { sized_optional_output(out_report, "out_report") }?;
        let points = unsafe { read_points(positions, vertex_count, "positions") }?;
        let triangles = unsafe { read_triangles(triangles, triangle_count) }?;
        let joints = unsafe { read_points(joints, joint_count, "joints") }?;
        let envelope = build_envelope(&points, &triangles, &joints, &options)
            .map_err(|e| envelope_failure(&e))?;
        if let Some(slot) = report_slot {
            *slot = report_of(&envelope.report);
        }
        *out = new_handle(cagecast_mesh {
            mesh: envelope.mesh,
            sphere: std::sync::OnceLock::new(),
        });
        Ok(())
    })
}

pub(super) fn report_of(r: &EnvelopeReport) -> cagecast_envelope_report {
    cagecast_envelope_report {
        struct_size: cagecast_envelope_report::SIZE,
        voxel_size: r.voxel_size,
        grid: r.grid,
        parts: r.parts,
        turned_triangles: r.turned_triangles,
        cut_regions: r.cuts.len(),
        cut_voxels: r.cuts.iter().map(|c| c.voxels).sum(),
        distance_mean: r.distance_to_parts.mean,
        distance_max: r.distance_to_parts.max,
        seconds: r.seconds,
    }
}

unsafe fn read_options(
    options: *const cagecast_envelope_options,
) -> Result<EnvelopeOptions, Box<Failure>> {
    Ok(match unsafe { sized_input(options, "options") }? {
        Some(options) => EnvelopeOptions {
            voxels_per_height: options.voxels_per_height,
        },
        None => EnvelopeOptions::default(),
    })
}

pub(super) fn envelope_failure(error: &EnvelopeError) -> Box<Failure> {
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
        let status = unsafe { cagecast_envelope_options_init(&mut options) };
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        options.voxels_per_height = 40.0;
        let mut report = cagecast_envelope_report::default();
        let status = unsafe { cagecast_envelope_report_init(&mut report) };
        assert_eq!(status, cagecast_status::CAGECAST_OK);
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
