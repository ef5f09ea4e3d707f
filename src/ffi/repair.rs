//! `cagecast_cage_repair`: removes a cage's folds and self-intersections on its skin.

use super::{boundary, cage::cagecast_cage, cagecast_progress_fn, cagecast_status, handle, mesh::cagecast_mesh, out_param, with_progress};
use crate::repair::{repair_cage, RepairOptions};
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
    /// Candidate positions per labelled vertex and round, 1..1024. Default 24.
    pub candidates_per_vertex: u32,
    /// Largest deflection of a candidate ray from the vertex's original ray, in degrees, (0, 90]. Default 30.
    pub max_deflection_degrees: f64,
    /// Limit on rounds of the greedy search. Default 100.
    pub max_iterations: u32,
    /// Seed of the candidate rays (results are deterministic for a seed). Default 0x5eed.
    pub seed: u64,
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
    }
}

impl From<&cagecast_repair_options> for RepairOptions {
    fn from(o: &cagecast_repair_options) -> Self {
        RepairOptions {
            k_area: (o.k_area >= 0.0).then_some(o.k_area),
            k_ray: (o.k_ray >= 0.0).then_some(o.k_ray),
            candidates_per_vertex: o.candidates_per_vertex,
            max_deflection_degrees: o.max_deflection_degrees,
            max_iterations: o.max_iterations,
            seed: o.seed,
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
        let cage_handle = unsafe { cage.as_mut() }
            .ok_or_else(|| super::failure(cagecast_status::CAGECAST_NULL_ARGUMENT, "cage is NULL"))?;
        let options = unsafe { options.as_ref() }.map_or_else(RepairOptions::default, RepairOptions::from);
        let out = unsafe { out_param(out_report, "out_report") }?;
        let started = std::time::Instant::now();
        let (repaired, report, sphere_smallest) = with_progress(progress, user_data, |p| -> Result<_, crate::Error> {
            let mesh = &skin_handle.mesh;
            let sphere = match skin_handle.sphere.get() {
                Some(sphere) => sphere,
                None => {
                    let sphere = SphereMap::new(mesh.positions(), mesh.triangles(), p)?;
                    skin_handle.sphere.get_or_init(|| sphere)
                }
            };
            let (repaired, report) = repair_cage(mesh, sphere, &cage_handle.cage, &options, p)?;
            Ok((repaired, report, sphere.smallest_relative_area()))
        })?;
        *out = cagecast_repair_report {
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
            seconds: started.elapsed().as_secs_f64(),
            sphere_smallest_relative_area: sphere_smallest,
        };
        cage_handle.cage = repaired;
        Ok(())
    })
}
