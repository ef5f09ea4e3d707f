//! Cage self-intersection repair in parameter space (the paper's section 4 and Table 1),
//! checked again in 3D.
//!
//! The cage's vertices are pinned to the skin through their skin face and barycentric
//! coordinates and mapped to the skin's spherical parameterization ([`crate::sphere`]), so each
//! cage face becomes a patch on the sphere ([`patch`]: the polygon of its edges carried to the
//! skin along their ends' interpolated rays, then to the sphere; the paper's geodesic triangle
//! through the corners is subdivision 1). A cage without folds maps to patches that tile the
//! sphere once: every patch is positively oriented and their areas add up to 4 pi; a fold
//! shows as inverted patches and an area sum above 4 pi. The greedy search of Table 1 moves
//! one cage vertex per iteration to the best of several candidate positions, each found by
//! casting a randomly deflected copy of the vertex's original ray onto the skin (seeded, so
//! the result is deterministic), so vertices stay on the skin and connectivity never changes.
//!
//! Candidates are compared first by the 3D problems their move leaves (pairs of cage faces that
//! intersect, degenerate faces), then by inverted sphere patches (their number, then their
//! inverted area, so a fold no single move undoes shrinks a move at a time), and then by the
//! energy `E = E_S + k_A E_A + k_R E_R` ([`energy`]). The 3D test goes beyond the paper: the sphere
//! does not see a cage face cutting through a fold of the skin, so exact triangle-triangle
//! tests ([`intersect`]) keep the repair going until no two faces that share no vertex meet.
//! A skin of genus > 0 has no sphere map; its cages are repaired the same way directly in 3D
//! ([`CageOnSkin`]): vertices still move only to skin points, and a fold is a face that turns
//! against the skin under it (its normal against the skin normals at its corners), which the
//! intersection test does not see (faces sharing a vertex never count as meeting); how far it
//! turns takes the place of the inverted patch area.
//!
//! Besides deflected rays, a vertex may slide along the skin towards its neighbours or go back
//! to where the cage put it. Once no faces meet, a short polish lets the moved vertices make
//! such moves, or turn their rays part of the way back (half, a quarter), wherever they lower
//! the energy without a new problem, most of all its ray term (measured: the retargets' fit
//! over the paper's region improves by up to 2.4%).
//!
//! The loop ends when no problem is left (or, with [`RepairOptions::stop_when_solid`], no 3D
//! problem and a few rounds in a row that no longer lower the folds), or when the problems have not fallen
//! for a few rounds in a row (each retried with more candidates); no fixed round budget decides
//! it (a host may still set one). Contact counts
//! as intersection ([`intersect`]).
//!
//! **The outcome is part of the result.** A repair that leaves any 3D problem (a pair of faces
//! that meet, a degenerate face) is incomplete ([`RepairReport::is_complete`]): the repaired
//! cage is still returned, the best found, and [`residual_pairs`] names what is left; the C API
//! returns `CAGECAST_REPAIR_INCOMPLETE` and the CLI exits non-zero unless asked to accept it.

pub mod energy;
mod face_grid;
mod greedy;
pub mod intersect;
pub mod patch;

pub(crate) use greedy::check_built_on;
pub use greedy::{repair_cage, repair_together, CageOnSkin};

/// Tuning of the repair. `Default` has the paper's energy weights, taken locally ([`energy`]),
/// and this library's search settings (48 candidates, 16 patch steps per edge, folds repaired
/// too); every one can be overridden.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RepairOptions {
    /// `k_A`, the weight of every face's degeneracy penalty; `None` for `4 pi` times the mean
    /// area of the faces around each face (the paper's `4 pi / N sum S^-1(A_T)` on a cage of
    /// even faces, see [`energy`]).
    pub k_area: Option<f64>,
    /// `k_R`, the weight of every vertex's ray-deviation term; `None` for the mean area of the
    /// faces around each vertex (the paper's `1 / N sum S^-1(A_T)` on a cage of even faces).
    pub k_ray: Option<f64>,
    /// Candidate positions tried per labelled vertex and iteration; after `k` rounds in a row
    /// without a move, `(k + 1)` times as many.
    pub candidates_per_vertex: u32,
    /// Largest deflection of a candidate ray from the vertex's original ray, in degrees.
    pub max_deflection_degrees: f64,
    /// Limit on rounds of the greedy search; by default none (`u32::MAX`): rounds go on while
    /// the problems fall. A repair stopped by the limit with problems left is incomplete.
    pub max_iterations: u32,
    /// Seed of the candidate rays.
    pub seed: u64,
    /// Faces with less than this fraction of the mean face area count as degenerate.
    pub degenerate_relative_area: f64,
    /// Once no faces intersect in 3D and none is degenerate, go on only while the sphere folds
    /// fall, and stop after a few rounds in a row in which they (and their inverted area) do
    /// not (then polish, see the module doc), even if folds remain: faster (no patient search
    /// for the last folds), and the 3D problems are the ones that break a mean value mapping.
    /// By default the search runs until the sphere folds are gone too (or stall).
    pub stop_when_solid: bool,
    /// Steps per cage edge of the sphere patches ([`patch`]); 1 is the paper's geodesic
    /// triangle through the corners.
    pub patch_subdivision: u32,
}

impl Default for RepairOptions {
    fn default() -> Self {
        RepairOptions {
            k_area: None,
            k_ray: None,
            candidates_per_vertex: 48,
            max_deflection_degrees: 30.0,
            max_iterations: u32::MAX,
            seed: 0x5eed,
            degenerate_relative_area: 1e-3,
            stop_when_solid: false,
            patch_subdivision: 16,
        }
    }
}

/// Largest accepted `k_area` / `k_ray`: beyond it the weighted energy overflows to
/// infinity on real cages and every move compares equal.
pub const MAX_ENERGY_WEIGHT: f64 = 1e12;

impl RepairOptions {
    pub fn validate(&self) -> Result<(), String> {
        for (name, weight) in [("k_A", self.k_area), ("k_R", self.k_ray)] {
            if let Some(w) = weight.filter(|w| !(0.0..=MAX_ENERGY_WEIGHT).contains(w)) {
                return Err(format!(
                    "repair weight {name} = {w} must be within 0..={MAX_ENERGY_WEIGHT:e}"
                ));
            }
        }
        if !(1..=1024).contains(&self.candidates_per_vertex) {
            return Err(format!(
                "candidates per vertex = {} must be within 1..=1024",
                self.candidates_per_vertex
            ));
        }
        if !(self.max_deflection_degrees > 0.0 && self.max_deflection_degrees <= 90.0) {
            return Err(format!(
                "maximum deflection {} must be within (0, 90] degrees",
                self.max_deflection_degrees
            ));
        }
        if !(1..=64).contains(&self.patch_subdivision) {
            return Err(format!(
                "patch steps per edge = {} must be within 1..=64",
                self.patch_subdivision
            ));
        }
        if !(self.degenerate_relative_area >= 0.0 && self.degenerate_relative_area < 1.0) {
            return Err("degenerate relative area must be within [0, 1)".into());
        }
        Ok(())
    }
}

/// Problems of a cage, counted.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Problems {
    /// Cage faces whose sphere patch is inverted; without a sphere map (a skin of genus > 0),
    /// faces that turn against the skin under them (normal against the summed normals of the
    /// skin faces their corners lie on).
    pub sphere_folds: usize,
    /// Pairs of cage faces sharing no vertex that intersect in 3D.
    pub intersecting_pairs: usize,
    /// Faces with (nearly) no area.
    pub degenerate_faces: usize,
}

/// What the repair did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RepairReport {
    pub before: Problems,
    pub after: Problems,
    /// The faces (0-based, ascending) that are folds after the repair: the `after.sphere_folds`
    /// faces whose sphere patch is inverted, or without a sphere map that turn against the skin.
    pub folded_faces: Vec<u32>,
    /// Sum of the absolute sphere patch areas minus 4 pi, before and after (0 without folds,
    /// and without a sphere map).
    pub sphere_area_excess_before: f64,
    pub sphere_area_excess_after: f64,
    /// Vertices labelled as taking part in a problem at the start.
    pub labelled_vertices: usize,
    /// Distinct vertices that moved.
    pub moved_vertices: usize,
    /// Vertex moves applied (a vertex may move more than once).
    pub moves: usize,
    /// Rounds of the greedy search.
    pub iterations: usize,
    pub energy_before: f64,
    pub energy_after: f64,
    pub seconds: f64,
}

impl RepairReport {
    /// Whether the repaired cage is free of 3D problems: no two faces sharing no vertex meet
    /// (contact included, [`intersect::faces_meet`]) and no face is degenerate. Sphere folds
    /// left by a repair with [`RepairOptions::stop_when_solid`] do not make it incomplete.
    pub fn is_complete(&self) -> bool {
        self.after.intersecting_pairs == 0 && self.after.degenerate_faces == 0
    }

    /// Whether the repair ended clean: complete ([`RepairReport::is_complete`]) and without
    /// folds (the rule for a clean repair: 0 pairs, contact included, and 0 sphere
    /// folds). A complete repair that left folds is usable: no faces meet.
    pub fn is_clean(&self) -> bool {
        self.is_complete() && self.after.sphere_folds == 0
    }
}

/// A pair of cage faces that still meet after a repair, with the rig joints their vertices
/// belong to (ascending, each once).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ResidualPair {
    /// Cage face indices, 0-based, smaller first.
    pub faces: [u32; 2],
    pub joints: [Vec<usize>; 2],
}

/// The pairs of faces of `cage` that meet ([`intersect::intersecting_pairs`]), each with its
/// faces' source joints.
pub fn residual_pairs(cage: &crate::cage::Cage) -> Vec<ResidualPair> {
    intersect::intersecting_pairs(&cage.positions, &cage.triangles)
        .into_iter()
        .map(|faces| ResidualPair {
            faces,
            joints: faces.map(|f| face_joints(cage, f)),
        })
        .collect()
}

/// The rig joints the corners of face `face` of `cage` belong to, ascending, each once.
pub fn face_joints(cage: &crate::cage::Cage, face: u32) -> Vec<usize> {
    let mut joints: Vec<usize> = cage.triangles[face as usize]
        .iter()
        .map(|&v| cage.origins[v as usize].joint)
        .collect();
    joints.sort_unstable();
    joints.dedup();
    joints
}

/// Pairs named at most in an incomplete repair's message; the rest are counted.
pub const NAMED_PAIRS: usize = 12;

/// "the repair left 3 pairs of cage faces that intersect or touch: faces 12 and 345 (joints
/// hand_l / thigh_l), ..." with `name` naming a joint; faces are given as `face(f)` shows them
/// (0-based for the C API, 1-based for a cage written to OBJ).
pub fn describe_residual(
    pairs: &[ResidualPair],
    degenerate_faces: usize,
    name: &dyn Fn(usize) -> String,
    face: &dyn Fn(u32) -> String,
) -> String {
    let joints = |j: &[usize]| j.iter().map(|&j| name(j)).collect::<Vec<_>>().join(", ");
    let mut listed: Vec<String> = pairs
        .iter()
        .take(NAMED_PAIRS)
        .map(|p| {
            format!(
                "faces {} and {} (joints {} / {})",
                face(p.faces[0]),
                face(p.faces[1]),
                joints(&p.joints[0]),
                joints(&p.joints[1])
            )
        })
        .collect();
    if pairs.len() > NAMED_PAIRS {
        listed.push(format!("and {} more", pairs.len() - NAMED_PAIRS));
    }
    let mut text = format!(
        "the repair left {} pair{} of cage faces that intersect or touch",
        pairs.len(),
        if pairs.len() == 1 { "" } else { "s" }
    );
    if !listed.is_empty() {
        text += &format!(": {}", listed.join("; "));
    }
    if degenerate_faces > 0 {
        text += &format!(" and {degenerate_faces} degenerate faces");
    }
    text
}

#[cfg(test)]
mod tests;

/// The faces of `cage` (built on `skin`, whose parameterization is `sphere`) whose sphere
/// patch at `subdivision` ([`patch`]) is inverted, in face order: the folds a repair counts.
pub fn folded_faces(
    skin: &crate::mesh::Mesh,
    sphere: &crate::sphere::SphereMap,
    cage: &crate::cage::Cage,
    subdivision: u32,
) -> Vec<usize> {
    use rayon::prelude::*;
    let patches = patch::Patches {
        skin,
        sphere,
        subdivision: subdivision as usize,
    };
    let corners = patch::cage_corners(Some(sphere), cage);
    let folded: Vec<bool> = cage
        .triangles
        .par_iter()
        .map(|t| patches.signed_area(t.map(|v| corners[v as usize])) <= 0.0)
        .collect();
    (0..cage.triangles.len()).filter(|&f| folded[f]).collect()
}

/// The skin's spherical parameterization, built for a repair, and what it cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereStats {
    pub seconds: f64,
    pub smallest_relative_area: f64,
    pub inverted_triangles: usize,
}

/// The skin's spherical parameterization and what it cost, or `None` for a skin of genus > 0,
/// which has none (its cages are repaired in 3D only, see [`CageOnSkin`]). Any other reason
/// the map cannot be built is an error.
pub fn sphere_map_of(
    skin: &crate::mesh::Mesh,
    progress: crate::progress::Progress,
) -> Result<Option<(crate::sphere::SphereMap, SphereStats)>, crate::Error> {
    use crate::sphere::{SphereError, SphereMap};
    let started = std::time::Instant::now();
    let sphere = match SphereMap::new(skin.positions(), skin.triangles(), progress) {
        Ok(sphere) => sphere,
        Err(SphereError::NotGenusZero { .. }) => return Ok(None),
        Err(error) => return Err(error.into()),
    };
    let stats = SphereStats {
        seconds: started.elapsed().as_secs_f64(),
        smallest_relative_area: sphere.smallest_relative_area(),
        inverted_triangles: sphere.inverted_triangles(),
    };
    Ok(Some((sphere, stats)))
}

/// Builds the skin's spherical parameterization and repairs `cage` on it, or in 3D only on a
/// skin of genus > 0 ([`sphere_map_of`]; the statistics are then `None`).
pub fn repair_on_skin(
    skin: &crate::mesh::Mesh,
    cage: &crate::cage::Cage,
    options: &RepairOptions,
    progress: crate::progress::Progress,
) -> Result<(crate::cage::Cage, RepairReport, Option<SphereStats>), crate::Error> {
    let sphere = sphere_map_of(skin, progress)?;
    let map = sphere.as_ref().map(|(map, _)| map);
    let (repaired, report) = repair_cage(skin, map, cage, options, progress)?;
    Ok((repaired, report, sphere.map(|(_, stats)| stats)))
}
