//! `cagecast_cage_repair`: removes a cage's folds and self-intersections on its skin.

use super::{
    boundary, cage::cagecast_cage, cagecast_progress_fn, cagecast_status, handle,
    mesh::cagecast_mesh, out_param, with_progress,
};
use crate::repair::{repair_cage, repair_together, CageOnSkin, RepairOptions, RepairReport};
use crate::sphere::SphereMap;
use std::ffi::c_void;

/// Repair tuning; get defaults from `cagecast_repair_options_default()`.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct cagecast_repair_options {
    /// k_A, weight of the degeneracy penalty; negative for the paper's 4 pi / N sum of face areas. Default -1.
    pub k_area: f64,
    /// k_R, weight of the ray-deviation term; negative for the paper's mean face area. Default -1.
    pub k_ray: f64,
    /// Candidate positions per labelled vertex and round, 1..1024 (k + 1 times as many after k rounds without a move). Default 48.
    pub candidates_per_vertex: u32,
    /// Largest deflection of a candidate ray from the vertex's original ray, in degrees, (0, 90]. Default 30.
    pub max_deflection_degrees: f64,
    /// Limit on rounds of the greedy search. Default 100.
    pub max_iterations: u32,
    /// Seed of the candidate rays (results are deterministic for a seed). Default 0x5eed.
    pub seed: u64,
    /// Steps per cage edge of the faces' patches on the sphere, 1..64 (1: the paper's geodesic
    /// triangle through the corners). Default 16. (Since 0.2.)
    pub patch_steps: u32,
    /// Stop as soon as no faces intersect in 3D and none is degenerate, even if sphere folds
    /// remain: faster. Default false: the folds are repaired too. (Since 0.2.)
    pub stop_when_solid: bool,
}

/// What a repair found and did.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct cagecast_repair_report {
    /// Cage faces whose patch on the skin's sphere is inverted, before and after.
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
    /// Smallest sphere triangle area of the skin's parameterization relative to 4 pi / F.
    pub sphere_smallest_relative_area: f64,
}

/// The default repair options (the paper's weights).
#[no_mangle]
pub extern "C" fn cagecast_repair_options_default() -> cagecast_repair_options {
    let d = RepairOptions::default();
    cagecast_repair_options {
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
/// the skin's spherical parameterization and its 3D self-intersections are gone, or no move
/// improves it. The triangles never change. The skin must be genus 0
/// (`CAGECAST_NOT_GENUS_ZERO` otherwise); its parameterization is computed on the first
/// repair and kept with the mesh. `options` may be NULL for the defaults. Progress stages
/// "sphere: simplify", "sphere: embed", "repair". On failure or cancel the cage is unchanged.
/// Not thread-safe for the same cage: no other call may use `cage` during the repair.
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
        let options =
            unsafe { options.as_ref() }.map_or_else(RepairOptions::default, RepairOptions::from);
        let out = unsafe { out_param(out_report, "out_report") }?;
        let started = std::time::Instant::now();
        let (repaired, report, sphere_smallest) =
            with_progress(progress, user_data, |p| -> Result<_, crate::Error> {
                let mesh = &skin_handle.mesh;
                let sphere = sphere_of(skin_handle, p)?;
                let (repaired, report) = repair_cage(mesh, sphere, &cage_handle.cage, &options, p)?;
                Ok((repaired, report, sphere.smallest_relative_area()))
            })?;
        *out = report_of(&report, started.elapsed().as_secs_f64(), sphere_smallest);
        cage_handle.cage = repaired;
        Ok(())
    })
}

/// The skin's spherical parameterization, computed on first use and kept with the mesh.
fn sphere_of<'a>(
    skin: &'a cagecast_mesh,
    progress: crate::progress::Progress,
) -> Result<&'a SphereMap, crate::Error> {
    if let Some(sphere) = skin.sphere.get() {
        return Ok(sphere);
    }
    let sphere = SphereMap::new(skin.mesh.positions(), skin.mesh.triangles(), progress)?;
    Ok(skin.sphere.get_or_init(|| sphere))
}

fn report_of(report: &RepairReport, seconds: f64, sphere_smallest: f64) -> cagecast_repair_report {
    cagecast_repair_report {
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
/// target cage. Reports go to `out_template_report` and `out_target_report`. On failure or
/// cancel neither cage changes. Not thread-safe for the same cages.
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
        if std::ptr::eq(template_cage, target_cage) {
            return Err(super::failure(
                cagecast_status::CAGECAST_INVALID_ARGUMENT,
                "template_cage and target_cage are the same cage",
            ));
        }
        // SAFETY: distinct non-NULL cage handles created by this library (the contract).
        let template = unsafe { template_cage.as_mut() }.ok_or_else(|| {
            super::failure(
                cagecast_status::CAGECAST_NULL_ARGUMENT,
                "template_cage is NULL",
            )
        })?;
        let target = unsafe { target_cage.as_mut() }.ok_or_else(|| {
            super::failure(
                cagecast_status::CAGECAST_NULL_ARGUMENT,
                "target_cage is NULL",
            )
        })?;
        let options =
            unsafe { options.as_ref() }.map_or_else(RepairOptions::default, RepairOptions::from);
        let out_template = unsafe { out_param(out_template_report, "out_template_report") }?;
        let out_target = unsafe { out_param(out_target_report, "out_target_report") }?;
        let started = std::time::Instant::now();
        let (repaired, smallest) =
            with_progress(progress, user_data, |p| -> Result<_, crate::Error> {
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
                    spheres.map(SphereMap::smallest_relative_area),
                ))
            })?;
        let seconds = started.elapsed().as_secs_f64();
        let mut repaired = repaired.into_iter();
        if let (Some((t, tr)), Some((g, gr))) = (repaired.next(), repaired.next()) {
            *out_template = report_of(&tr, seconds, smallest[0]);
            *out_target = report_of(&gr, seconds, smallest[1]);
            template.cage = t;
            target.cage = g;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nan_weight_from_c_is_refused_not_taken_for_the_default() {
        let mut options = cagecast_repair_options_default();
        options.k_area = f64::NAN;
        assert!(RepairOptions::from(&options).validate().is_err());
        options.k_area = -1.0;
        assert_eq!(RepairOptions::from(&options).k_area, None);
    }
}
