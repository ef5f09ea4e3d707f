//! `cagecast_cage_repair`: removes a cage's folds and self-intersections on its skin.

use super::{
    boundary, cage::cagecast_cage, cagecast_progress_fn, cagecast_status, failure, handle,
    init_struct, mesh::cagecast_mesh, sized_input, sized_output, with_progress, Extensible,
    Failure,
};
use crate::cage::Cage;
use crate::repair::{
    check_built_on, describe_residual, repair_cage, repair_together, residual_pairs, sphere_map_of,
    CageOnSkin, RepairOptions, RepairReport,
};
use crate::sphere::SphereMap;
use std::ffi::c_void;

/// Repair tuning; set up with `cagecast_repair_options_init()` (defaults and `struct_size`),
/// then change fields.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct cagecast_repair_options {
    /// `sizeof(struct cagecast_repair_options)`, set by `cagecast_repair_options_init`.
    pub struct_size: u32,
    /// k_A, weight of every face's degeneracy penalty; negative for 4 pi times the mean area of the
    /// faces around each face (the paper's 4 pi times the mean face area on a cage of even faces). Default -1.
    pub k_area: f64,
    /// k_R, weight of every vertex's ray-deviation term; negative for the mean area of the faces around
    /// each vertex (the paper's mean face area on a cage of even faces). Default -1.
    pub k_ray: f64,
    /// Candidate positions per labelled vertex and round, 1..1024 (k + 1 times as many after k rounds without a move). Default 48.
    pub candidates_per_vertex: u32,
    /// Largest deflection of a candidate ray from the vertex's original ray, in degrees, (0, 90]. Default 30.
    pub max_deflection_degrees: f64,
    /// Limit on rounds of the greedy search. Default 0xFFFFFFFF: no limit, rounds go on while
    /// the problems fall. A repair stopped by a limit with problems left returns
    /// CAGECAST_REPAIR_INCOMPLETE. (Default 100 in 1.0.)
    pub max_iterations: u32,
    /// Seed of the candidate rays (results are deterministic for a seed). Default 0x5eed.
    pub seed: u64,
    /// Steps per cage edge of the faces' patches on the sphere, 1..64 (1: the paper's geodesic
    /// triangle through the corners). Default 16.
    pub patch_steps: u32,
    /// Once no faces intersect in 3D and none is degenerate, go on only while the sphere folds
    /// fall, and stop after two rounds in a row in which they do not, even if folds remain:
    /// faster. Default false: the search for the last folds goes on while it makes progress.
    pub stop_when_solid: bool,
}

// SAFETY: repr(C) with `struct_size: u32` first.
unsafe impl Extensible for cagecast_repair_options {}

/// What a repair found and did; set up with `cagecast_repair_report_init()`.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct cagecast_repair_report {
    /// `sizeof(struct cagecast_repair_report)`, set by `cagecast_repair_report_init`.
    pub struct_size: u32,
    /// Cage faces whose patch on the skin's sphere is inverted, before and after; on a skin of
    /// genus > 0 (no sphere map), faces that turn against the skin under them.
    pub sphere_folds_before: usize,
    pub sphere_folds_after: usize,
    /// Pairs of cage faces sharing no vertex that intersect in 3D, before and after.
    pub intersecting_pairs_before: usize,
    pub intersecting_pairs_after: usize,
    /// Faces with (nearly) zero area, before and after.
    pub degenerate_faces_before: usize,
    pub degenerate_faces_after: usize,
    pub moved_vertices: usize,
    pub iterations: usize,
    pub energy_before: f64,
    pub energy_after: f64,
    /// Seconds spent, spherical parameterization included when it was computed by this call.
    pub seconds: f64,
    /// Smallest sphere triangle area of the skin's parameterization relative to 4 pi / F; 0
    /// when the skin has genus > 0 and so no parameterization (the cage was repaired in 3D
    /// only, and the sphere fold counts are 0).
    pub sphere_smallest_relative_area: f64,
}

// SAFETY: repr(C) with `struct_size: u32` first.
unsafe impl Extensible for cagecast_repair_report {}

/// Fills `options` with the default repair options (the paper's weights) and its
/// `struct_size`.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`options` NULL). Ownership: `options`
/// is the caller's. Aliasing: none. Thread safety: callable from any thread.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_repair_options_init(
    options: *mut cagecast_repair_options,
) -> cagecast_status {
    unsafe { init_struct(options, default_options(), "options") }
}

/// Fills `report` with zeros and its `struct_size`, ready for `cagecast_cage_repair`.
///
/// Statuses: `CAGECAST_OK`; `CAGECAST_NULL_ARGUMENT` (`report` NULL). Ownership: `report` is
/// the caller's. Aliasing: none. Thread safety: callable from any thread.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_repair_report_init(
    report: *mut cagecast_repair_report,
) -> cagecast_status {
    let zero = cagecast_repair_report {
        struct_size: cagecast_repair_report::SIZE,
        ..Default::default()
    };
    unsafe { init_struct(report, zero, "report") }
}

fn default_options() -> cagecast_repair_options {
    let d = RepairOptions::default();
    cagecast_repair_options {
        struct_size: cagecast_repair_options::SIZE,
        k_area: -1.0,
        k_ray: -1.0,
        candidates_per_vertex: d.candidates_per_vertex,
        max_deflection_degrees: d.max_deflection_degrees,
        max_iterations: d.max_iterations,
        seed: d.seed,
        patch_steps: d.patch_subdivision,
        stop_when_solid: d.stop_when_solid,
    }
}

impl From<&cagecast_repair_options> for RepairOptions {
    fn from(o: &cagecast_repair_options) -> Self {
        RepairOptions {
            // Negative means the default; NaN is kept so that validation refuses it.
            k_area: (o.k_area.is_nan() || o.k_area >= 0.0).then_some(o.k_area),
            k_ray: (o.k_ray.is_nan() || o.k_ray >= 0.0).then_some(o.k_ray),
            candidates_per_vertex: o.candidates_per_vertex,
            max_deflection_degrees: o.max_deflection_degrees,
            max_iterations: o.max_iterations,
            seed: o.seed,
            patch_subdivision: o.patch_steps,
            stop_when_solid: o.stop_when_solid,
            ..RepairOptions::default()
        }
    }
}

/// Repairs `cage` (built on `skin`) in place: moves vertices along the skin until its folds on
/// the skin's spherical parameterization and its 3D self-intersections are gone, or the
/// problems stop falling. The triangles never change. Contact counts as intersection (a
/// vertex within 1e-12 of the cage's diagonal of another face). The skin's parameterization
/// is computed on the first repair and kept with the mesh. A skin of genus > 0 (a hand welded
/// to a hip) has none: its cage is repaired directly in 3D, vertices still moving only on the
/// skin, until no faces meet and none turns against the skin under it (since 1.3; before,
/// `CAGECAST_NOT_GENUS_ZERO`). `options` may be NULL for the defaults. Progress stages
/// "sphere: simplify" and "sphere: embed" (a genus-0 skin's first repair only), "repair".
/// Contact also counts: two faces overlapping in a plane.
///
/// Statuses: `CAGECAST_OK` (no two faces sharing no vertex meet, none is degenerate);
/// `CAGECAST_REPAIR_INCOMPLETE` (some still do: the cage and `out_report` are written all the
/// same, the best cage found, and the message names the pairs, 0-based faces and joints);
/// `CAGECAST_NULL_ARGUMENT` (`cage`, `skin` or `out_report` NULL);
/// `CAGECAST_INVALID_ARGUMENT` (an option out of range, or a wrong `struct_size` of `options`
/// or `out_report`, or a cage whose vertices name faces the skin does not have: built on
/// another skin); `CAGECAST_SPHERE_MAP_FAILED`; `CAGECAST_CANCELLED`. On every status but the
/// first two the cage is unchanged. Ownership:
/// `cage` stays the caller's and is changed in place; `skin` is borrowed (its
/// parameterization is cached in it); `options` is only read; `out_report` is the caller's,
/// written on `CAGECAST_OK` and `CAGECAST_REPAIR_INCOMPLETE`. Aliasing: none. Thread safety:
/// no other call may use `cage` during the repair; `skin` may be shared with other calls.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_repair(
    cage: *mut cagecast_cage,
    skin: *const cagecast_mesh,
    options: *const cagecast_repair_options,
    progress: cagecast_progress_fn,
    user_data: *mut c_void,
    out_report: *mut cagecast_repair_report,
) -> cagecast_status {
    boundary(|| {
        let skin_handle = unsafe { handle(skin, "skin") }?;
        // SAFETY: a non-NULL cage handle created by this library (the contract).
        let cage_handle = unsafe { cage.as_mut() }.ok_or_else(|| {
            super::failure(cagecast_status::CAGECAST_NULL_ARGUMENT, "cage is NULL")
        })?;
        let options = unsafe { repair_options(options) }?;
        let out = unsafe { sized_output(out_report, "out_report") }?;
        let started = std::time::Instant::now();
        let (repaired, report, sphere_smallest) =
            with_progress(progress, user_data, |p| -> Result<_, crate::Error> {
                let mesh = &skin_handle.mesh;
                check_built_on(mesh, &cage_handle.cage)?;
                let sphere = sphere_of(skin_handle, p)?;
                let (repaired, report) = repair_cage(mesh, sphere, &cage_handle.cage, &options, p)?;
                Ok((repaired, report, smallest_relative_area(sphere)))
            })?;
        *out = report_of(&report, started.elapsed().as_secs_f64(), sphere_smallest);
        let outcome = outcome(&[residual(&repaired, &report, "")]);
        cage_handle.cage = repaired;
        outcome
    })
}

/// What `cage` still has wrong after a repair, unless its `report` is complete.
fn residual(cage: &Cage, report: &RepairReport, which: &str) -> Option<String> {
    (!report.is_complete()).then(|| {
        let text = describe_residual(
            &residual_pairs(cage),
            report.after.degenerate_faces,
            &|joint| format!("#{joint}"),
            &|face| face.to_string(),
        );
        format!("{which}{text}")
    })
}

/// CAGECAST_REPAIR_INCOMPLETE with `residuals` as its message, unless there are none.
fn outcome(residuals: &[Option<String>]) -> super::CallResult {
    let found: Vec<&str> = residuals.iter().flatten().map(String::as_str).collect();
    if found.is_empty() {
        return Ok(());
    }
    Err(super::failure(
        cagecast_status::CAGECAST_REPAIR_INCOMPLETE,
        format!(
            "{} (0-based face indices, rig joints by 0-based index)",
            found.join("; ")
        ),
    ))
}

/// The caller's options (NULL for the defaults), size-checked.
unsafe fn repair_options(
    options: *const cagecast_repair_options,
) -> Result<RepairOptions, Box<Failure>> {
    Ok(unsafe { sized_input(options, "options") }?
        .map_or_else(RepairOptions::default, RepairOptions::from))
}

/// The skin's spherical parameterization, computed on first use and kept with the mesh;
/// `None` for a skin of genus > 0, which has none ([`sphere_map_of`]).
fn sphere_of<'a>(
    skin: &'a cagecast_mesh,
    progress: crate::progress::Progress,
) -> Result<Option<&'a SphereMap>, crate::Error> {
    if let Some(sphere) = skin.sphere.get() {
        return Ok(Some(sphere));
    }
    let Some((sphere, _)) = sphere_map_of(&skin.mesh, progress)? else {
        return Ok(None);
    };
    Ok(Some(skin.sphere.get_or_init(|| sphere)))
}

/// The report's `sphere_smallest_relative_area`: 0 without a parameterization.
fn smallest_relative_area(sphere: Option<&SphereMap>) -> f64 {
    sphere.map_or(0.0, SphereMap::smallest_relative_area)
}

fn report_of(report: &RepairReport, seconds: f64, sphere_smallest: f64) -> cagecast_repair_report {
    cagecast_repair_report {
        struct_size: cagecast_repair_report::SIZE,
        sphere_folds_before: report.before.sphere_folds,
        sphere_folds_after: report.after.sphere_folds,
        intersecting_pairs_before: report.before.intersecting_pairs,
        intersecting_pairs_after: report.after.intersecting_pairs,
        degenerate_faces_before: report.before.degenerate_faces,
        degenerate_faces_after: report.after.degenerate_faces,
        moved_vertices: report.moved_vertices,
        iterations: report.iterations,
        energy_before: report.energy_before,
        energy_after: report.energy_after,
        seconds,
        sphere_smallest_relative_area: sphere_smallest,
    }
}

/// Repairs a template's and a target's cages together, in place, so they keep corresponding
/// vertex for vertex (repaired one at a time their vertices move differently and a mean value
/// mapping between them breaks). Both cages must have the same triangles
/// (`CAGECAST_CONNECTIVITY_MISMATCH`); each move deflects the same vertex's ray by the same
/// angles in both. Use this before binding with the template cage and deforming with the
/// target cage. Reports go to `out_template_report` and `out_target_report`. A skin of
/// genus > 0 has no parameterization: its cage is repaired in 3D only, as in
/// `cagecast_cage_repair` (since 1.3).
///
/// Statuses: `CAGECAST_OK` (neither cage has faces that meet or degenerate faces);
/// `CAGECAST_REPAIR_INCOMPLETE` (one has: both cages and reports are written all the same and
/// the message names the pairs of each); `CAGECAST_NULL_ARGUMENT` (a cage, skin or report
/// NULL); `CAGECAST_INVALID_ARGUMENT` (the two cages are the same handle, an option out of
/// range, a wrong `struct_size`, or a cage whose vertices name faces its skin does not have);
/// `CAGECAST_CONNECTIVITY_MISMATCH`; `CAGECAST_SPHERE_MAP_FAILED`; `CAGECAST_CANCELLED`. On
/// every status but the first two neither cage changes. Ownership: the cages stay the caller's and
/// are changed in place; the skins are borrowed (their parameterizations are cached in them);
/// the reports are the caller's, written on `CAGECAST_OK` and `CAGECAST_REPAIR_INCOMPLETE`.
/// Aliasing: the two cages must be different handles; the skins may be the same mesh; the
/// reports must not overlap. Thread safety: no other call may use either cage during the
/// repair.
///
/// # Safety
/// Each pointer is NULL or valid for the reads and writes described above during the call,
/// and each handle was made by this library and not yet freed.
#[no_mangle]
pub unsafe extern "C" fn cagecast_cage_repair_pair(
    template_cage: *mut cagecast_cage,
    template_skin: *const cagecast_mesh,
    target_cage: *mut cagecast_cage,
    target_skin: *const cagecast_mesh,
    options: *const cagecast_repair_options,
    progress: cagecast_progress_fn,
    user_data: *mut c_void,
    out_template_report: *mut cagecast_repair_report,
    out_target_report: *mut cagecast_repair_report,
) -> cagecast_status {
    boundary(|| {
        let template_skin = unsafe { handle(template_skin, "template_skin") }?;
        let target_skin = unsafe { handle(target_skin, "target_skin") }?;
        let (template, target) = unsafe { two_cages(template_cage, target_cage) }?;
        let options = unsafe { repair_options(options) }?;
        let out_template = unsafe { sized_output(out_template_report, "out_template_report") }?;
        let out_target = unsafe { sized_output(out_target_report, "out_target_report") }?;
        let started = std::time::Instant::now();
        let (repaired, smallest) =
            with_progress(progress, user_data, |p| -> Result<_, crate::Error> {
                check_built_on(&template_skin.mesh, &template.cage)?;
                check_built_on(&target_skin.mesh, &target.cage)?;
                let spheres = [sphere_of(template_skin, p)?, sphere_of(target_skin, p)?];
                let cages = [
                    CageOnSkin {
                        skin: &template_skin.mesh,
                        sphere: spheres[0],
                        cage: &template.cage,
                    },
                    CageOnSkin {
                        skin: &target_skin.mesh,
                        sphere: spheres[1],
                        cage: &target.cage,
                    },
                ];
                Ok((
                    repair_together(&cages, &options, p)?,
                    spheres.map(smallest_relative_area),
                ))
            })?;
        let seconds = started.elapsed().as_secs_f64();
        let mut repaired = repaired.into_iter();
        if let (Some((t, tr)), Some((g, gr))) = (repaired.next(), repaired.next()) {
            *out_template = report_of(&tr, seconds, smallest[0]);
            *out_target = report_of(&gr, seconds, smallest[1]);
            let outcome = outcome(&[
                residual(&t, &tr, "template cage: "),
                residual(&g, &gr, "target cage: "),
            ]);
            template.cage = t;
            target.cage = g;
            return outcome;
        }
        Ok(())
    })
}

/// The two cages of a pair repair: neither NULL (checked first), and not the same handle.
unsafe fn two_cages<'a>(
    template_cage: *mut cagecast_cage,
    target_cage: *mut cagecast_cage,
) -> Result<(&'a mut cagecast_cage, &'a mut cagecast_cage), Box<Failure>> {
    let null = |name: &str| {
        failure(
            cagecast_status::CAGECAST_NULL_ARGUMENT,
            format!("{name} is NULL"),
        )
    };
    if template_cage.is_null() {
        return Err(null("template_cage"));
    }
    if target_cage.is_null() {
        return Err(null("target_cage"));
    }
    if std::ptr::eq(template_cage, target_cage) {
        return Err(failure(
            cagecast_status::CAGECAST_INVALID_ARGUMENT,
            "template_cage and target_cage are the same cage",
        ));
    }
    // SAFETY: distinct non-NULL cage handles created by this library (the contract).
    Ok(unsafe { (&mut *template_cage, &mut *target_cage) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nan_weight_from_c_is_refused_not_taken_for_the_default() {
        let mut slot = std::mem::MaybeUninit::<cagecast_repair_options>::zeroed();
        let status = unsafe { cagecast_repair_options_init(slot.as_mut_ptr()) };
        assert_eq!(status, cagecast_status::CAGECAST_OK);
        let mut options = unsafe { slot.assume_init() };
        options.k_area = f64::NAN;
        assert!(RepairOptions::from(&options).validate().is_err());
        options.k_area = -1.0;
        assert_eq!(RepairOptions::from(&options).k_area, None);
    }
}
