//! Coarse-to-fine spherical embedding (after Praun & Hoppe 2003, "Spherical parametrization
//! and remeshing", with the symmetric Dirichlet energy of Smith & Schaefer 2015 in place of
//! their stretch metric).
//!
//! The mesh is simplified to a tetrahedron ([`Hierarchy`]), which is placed on the sphere as a
//! regular tetrahedron. The collapses are then undone in reverse order: each restored vertex
//! is put inside the kernel of its star on the sphere (so every spherical triangle stays
//! positively oriented), and vertices are relaxed one at a time by damped Newton steps on the
//! symmetric Dirichlet energy between each face's *reference triangle* (its skin triangle,
//! scaled so that the face gets the share of 4π that its skin area is of the total) and its
//! spherical image. A step is taken only if every spherical triangle around the vertex stays
//! positively oriented under the exact orientation test and the energy decreases, so the map
//! is a bijection after every step.
//!
//! Why this and not a Tutte or conformal map: those squeeze long limbs exponentially (a
//! cylinder of length L and circumference C shrinks by about exp(-2πL/C) in area), far below
//! double precision on a human; here the coarse levels give every limb its share of the
//! sphere before its detail is inserted, and the energy's `‖J⁻¹‖²` term is a barrier against
//! squeezing.

use super::geometry::{
    kernel_centroid, local_model, star_energy, tangent_basis, ReferenceTriangle, StarFace,
};
use super::hierarchy::Hierarchy;
use super::SphereError;
use crate::progress::Progress;
use glam::DVec3;
use std::f64::consts::PI;

/// Smallest target area a face may get, as a fraction of the mean face area of the skin, so
/// that a degenerate skin triangle still gets a usable spherical triangle.
const MIN_RELATIVE_TARGET_AREA: f64 = 1e-3;

/// Relaxation sweeps (over the active vertices) after each round of the hierarchy is
/// restored: `SWEEP_WORK / vertices`, clamped to `MIN_SWEEPS..=MAX_SWEEPS`, so the small
/// coarse levels, which set the global layout, get many and the large fine ones few.
const SWEEP_WORK: usize = 10_000;
const MIN_SWEEPS: usize = 1;
const MAX_SWEEPS: usize = 30;
/// Sweeps over the full mesh at the end.
const FINAL_SWEEPS: usize = 4;
/// Relative decrease of a star's energy above which a relaxed vertex's neighbours are
/// relaxed again.
const ACTIVE_TOLERANCE: f64 = 1e-4;
/// A Newton step shorter than this fraction of the star's reach is tried longer too.
const DOUBLING_BELOW: f64 = 0.05;

/// Unit-sphere positions for the vertices of a validated closed genus-0 mesh such that every
/// spherical triangle is positively oriented (exact test).
pub(crate) fn embed_on_sphere(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    progress: Progress,
) -> Result<Vec<DVec3>, SphereError> {
    let positions = &normalised(positions);
    let hierarchy = Hierarchy::build(positions, triangles, progress)?;
    let mut embedding = Embedding::new(positions, hierarchy);
    embedding.place_tetrahedron()?;
    let rounds = embedding.hierarchy.round_ends.clone();
    embedding.sweeps(embedding.sweep_count());
    for round in (0..rounds.len()).rev() {
        let start = if round == 0 { 0 } else { rounds[round - 1] };
        for index in (start..rounds[round]).rev() {
            embedding.restore(index)?;
        }
        embedding.sweeps(embedding.sweep_count());
        progress.report(
            "sphere: embed",
            embedding.hierarchy.level.alive_vertices as f64 / positions.len() as f64,
        )?;
    }
    embedding.sweeps(FINAL_SWEEPS);
    Ok(embedding.sphere)
}

/// The skin moved and scaled into the box [-1/2, 1/2]³ centred at the origin, so areas and
/// squared lengths can neither overflow nor underflow (only their ratios matter).
fn normalised(positions: &[DVec3]) -> Vec<DVec3> {
    let (low, high) = positions
        .iter()
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(*p), hi.max(*p))
        });
    let centre = 0.5 * low + 0.5 * high;
    let size = (high - centre).max_element() * 2.0;
    let scale = if size > 0.0 && size.is_finite() {
        1.0 / size
    } else {
        1.0
    };
    positions.iter().map(|p| (*p - centre) * scale).collect()
}

struct Embedding<'a> {
    positions: &'a [DVec3],
    hierarchy: Hierarchy,
    sphere: Vec<DVec3>,
    references: Vec<ReferenceTriangle>,
    /// Steradians per unit of skin area.
    area_scale: f64,
    /// Smallest mass a face's target area is computed from.
    mass_floor: f64,
    /// Scratch: the star of the vertex being relaxed and its corner indices.
    star: Vec<StarFace>,
    star_corners: Vec<[u32; 2]>,
    /// Vertices to relax in the next sweep.
    active: Vec<bool>,
}

impl<'a> Embedding<'a> {
    fn new(positions: &'a [DVec3], hierarchy: Hierarchy) -> Embedding<'a> {
        let level = &hierarchy.level;
        let total_mass: f64 = (0..level.faces.len())
            .filter(|&f| level.face_alive[f])
            .map(|f| level.mass[f])
            .sum();
        let face_count = level.faces.len();
        // A skin of zero area (all points in one place) gets equal targets for all faces.
        let (area_scale, mass_floor) = if total_mass > 0.0 && total_mass.is_finite() {
            (
                4.0 * PI / total_mass,
                MIN_RELATIVE_TARGET_AREA * total_mass / face_count as f64,
            )
        } else {
            (4.0 * PI / face_count as f64, 1.0)
        };
        let placeholder = ReferenceTriangle {
            cotangents: [0.0; 3],
            area: 0.0,
        };
        let mut embedding = Embedding {
            positions,
            references: vec![placeholder; face_count],
            sphere: vec![DVec3::ZERO; positions.len()],
            area_scale,
            mass_floor,
            hierarchy,
            star: Vec::new(),
            star_corners: Vec::new(),
            active: vec![true; positions.len()],
        };
        for f in 0..face_count {
            if embedding.hierarchy.level.face_alive[f] {
                embedding.update_reference(f as u32);
            }
        }
        embedding
    }

    fn update_reference(&mut self, face: u32) {
        let level = &self.hierarchy.level;
        let corners = level.faces[face as usize].map(|v| self.positions[v as usize]);
        let area = self.area_scale * level.mass[face as usize].max(self.mass_floor);
        self.references[face as usize] = ReferenceTriangle::new(corners, area);
    }

    /// Puts the four vertices of the coarsest level on a regular tetrahedron, oriented like
    /// the mesh.
    fn place_tetrahedron(&mut self) -> Result<(), SphereError> {
        let level = &self.hierarchy.level;
        let alive: Vec<usize> = (0..level.vertex_alive.len())
            .filter(|&v| level.vertex_alive[v])
            .collect();
        let corners = [
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(1.0, -1.0, -1.0),
            DVec3::new(-1.0, 1.0, -1.0),
            DVec3::new(-1.0, -1.0, 1.0),
        ];
        for (&v, corner) in alive.iter().zip(corners) {
            self.sphere[v] = corner.normalize();
        }
        let first_face = (0..level.faces.len())
            .find(|&f| level.face_alive[f])
            .unwrap_or(0);
        let [a, b, c] = level.faces[first_face].map(|v| self.sphere[v as usize]);
        if super::geometry::orientation(a, b, c) < 0.0 {
            self.sphere.swap(alive[0], alive[1]);
        }
        match alive.iter().find(|&&v| !self.star_is_valid(v as u32)) {
            Some(&vertex) => Err(SphereError::PlacementFailed { vertex }),
            None => Ok(()),
        }
    }

    fn sweep_count(&self) -> usize {
        (SWEEP_WORK / self.hierarchy.level.alive_vertices.max(1)).clamp(MIN_SWEEPS, MAX_SWEEPS)
    }

    /// Up to `count` Gauss-Seidel sweeps in index order over the active vertices: a vertex is
    /// relaxed when it or a neighbour moved enough since its last relaxation, so the work goes
    /// where the map is still changing.
    fn sweeps(&mut self, count: usize) {
        for _ in 0..count {
            let mut any = false;
            for v in 0..self.sphere.len() as u32 {
                if self.active[v as usize] && self.hierarchy.level.vertex_alive[v as usize] {
                    any = true;
                    self.active[v as usize] = false;
                    self.relax(v, 1);
                }
            }
            if !any {
                break;
            }
        }
    }

    /// Marks `vertex` and its neighbours for relaxation.
    fn activate_around(&mut self, vertex: u32) {
        self.active[vertex as usize] = true;
        let level = &self.hierarchy.level;
        for &f in &level.vertex_faces[vertex as usize] {
            level.faces[f as usize]
                .iter()
                .for_each(|&w| self.active[w as usize] = true);
        }
    }

    /// Undoes collapse `index`: the removed vertex comes back inside the kernel of its star
    /// and is relaxed; it and its neighbours are marked for the next sweep.
    fn restore(&mut self, index: usize) -> Result<(), SphereError> {
        self.hierarchy.undo(index);
        let touched: Vec<u32> = self.hierarchy.faces_touched_by(index).collect();
        touched.into_iter().for_each(|f| self.update_reference(f));
        let (vertex, kept) = (
            self.hierarchy.collapses[index].removed,
            self.hierarchy.collapses[index].kept,
        );
        self.sphere[vertex as usize] = self.kernel_point(vertex, kept)?;
        self.relax(vertex, 4);
        self.activate_around(vertex);
        Ok(())
    }

    /// A point inside the kernel of the star of the restored `vertex`: of the centroid of its
    /// ring and the centroid of its kernel, the valid one with less energy, else a point close
    /// to the `kept` vertex along a direction that sees both faces of the split edge
    /// positively (such a point lies in the kernel once close enough, because the coarse star
    /// of `kept` covered the same region).
    fn kernel_point(&mut self, vertex: u32, kept: u32) -> Result<DVec3, SphereError> {
        self.gather_star(vertex);
        let anchor = self.sphere[kept as usize];
        let ring_centroid = self
            .star
            .iter()
            .map(|face| face.b)
            .sum::<DVec3>()
            .normalize_or_zero();
        let candidates = [Some(ring_centroid), kernel_centroid(anchor, &self.star)];
        let best = candidates
            .into_iter()
            .flatten()
            .filter_map(|p| star_energy(p, &self.star).map(|energy| (energy, p)))
            .min_by(|x, y| x.0.total_cmp(&y.0));
        if let Some((_, point)) = best {
            return Ok(point);
        }
        let mut direction = DVec3::ZERO;
        let mut reach = f64::INFINITY;
        for (face, &[b, c]) in self.star.iter().zip(&self.star_corners) {
            if b == kept {
                direction += anchor.cross(face.c).normalize();
            } else if c == kept {
                direction += face.b.cross(anchor).normalize();
            } else {
                reach = reach
                    .min(anchor.distance(face.b))
                    .min(anchor.distance(face.c));
            }
        }
        let direction = direction.normalize();
        let mut length = 0.5 * reach.min(1.0);
        for _ in 0..100 {
            let candidate = (anchor + length * direction).normalize();
            if star_energy(candidate, &self.star).is_some() {
                return Ok(candidate);
            }
            length *= 0.5;
        }
        Err(SphereError::PlacementFailed {
            vertex: vertex as usize,
        })
    }

    fn gather_star(&mut self, vertex: u32) {
        self.star.clear();
        self.star_corners.clear();
        let level = &self.hierarchy.level;
        for &f in &level.vertex_faces[vertex as usize] {
            let corner = level.corner_of(f, vertex);
            let corners = level.faces[f as usize];
            let (b, c) = (corners[(corner + 1) % 3], corners[(corner + 2) % 3]);
            self.star.push(StarFace::new(
                self.sphere[b as usize],
                self.sphere[c as usize],
                &self.references[f as usize],
                corner,
            ));
            self.star_corners.push([b, c]);
        }
    }

    fn star_is_valid(&mut self, vertex: u32) -> bool {
        self.gather_star(vertex);
        star_energy(self.sphere[vertex as usize], &self.star).is_some()
    }

    /// Up to `iterations` damped Newton steps on the energy of the star of `vertex`, each
    /// accepted only if all its spherical triangles stay positive and the energy decreases.
    /// If the star energy drops by more than [`ACTIVE_TOLERANCE`], the neighbours are marked
    /// for relaxation.
    fn relax(&mut self, vertex: u32, iterations: usize) {
        self.gather_star(vertex);
        let mut p = self.sphere[vertex as usize];
        let reach = self
            .star
            .iter()
            .map(|face| p.distance(face.b))
            .fold(0.0, f64::max);
        let (mut start_energy, mut end_energy) = (None, 0.0);
        for _ in 0..iterations {
            let basis = tangent_basis(p);
            let Some(model) = local_model(p, basis, &self.star) else {
                break;
            };
            let [h11, h12, h22] = model.hessian;
            let [g1, g2] = model.gradient;
            let determinant = h11 * h22 - h12 * h12;
            if determinant.is_nan() || determinant <= 0.0 {
                break;
            }
            let (d1, d2) = (
                (h12 * g2 - h22 * g1) / determinant,
                (h12 * g1 - h11 * g2) / determinant,
            );
            let predicted_decrease = -(g1 * d1 + g2 * d2);
            if predicted_decrease.is_nan() || predicted_decrease <= 1e-14 * model.energy {
                break;
            }
            let mut step = d1 * basis[0] + d2 * basis[1];
            if step.length() > reach {
                step *= reach / step.length();
            }
            match self.line_search(p, step, model.energy, reach) {
                Some((energy, candidate)) => {
                    p = candidate;
                    start_energy.get_or_insert(model.energy);
                    end_energy = energy;
                }
                None => break,
            }
        }
        self.sphere[vertex as usize] = p;
        if start_energy.is_some_and(|start| start - end_energy > ACTIVE_TOLERANCE * start) {
            self.activate_around(vertex);
        }
    }

    /// Backtracks from `p + step` until the star is valid with less energy than `energy`, and
    /// returns the new energy and position. If a full step much shorter than the star is
    /// accepted, it keeps doubling the step while the energy goes on decreasing: a vertex
    /// pressed against an edge escapes the `1/area²` barrier in one search instead of many
    /// Newton steps. The step never exceeds `reach`.
    fn line_search(&self, p: DVec3, step: DVec3, energy: f64, reach: f64) -> Option<(f64, DVec3)> {
        let evaluate = |step: DVec3| {
            let candidate = (p + step).normalize();
            star_energy(candidate, &self.star)
                .filter(|&e| e < energy)
                .map(|e| (e, candidate))
        };
        let mut step = step;
        for halving in 0..20 {
            if let Some(mut best) = evaluate(step) {
                if halving == 0 && step.length() < DOUBLING_BELOW * reach {
                    while 2.0 * step.length() <= reach {
                        step *= 2.0;
                        match evaluate(step) {
                            Some(better) if better.0 < best.0 => best = better,
                            _ => break,
                        }
                    }
                }
                return Some(best);
            }
            step *= 0.5;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::super::geometry::{orientation, spherical_triangle_area};
    use super::super::hierarchy::face_area;
    use super::super::test_meshes::{capsule, icosphere, starfish};
    use super::*;

    /// Embeds, checks that the map is a bijection, and returns the smallest ratio of a face's
    /// spherical area to its share of 4π by skin area.
    fn smallest_area_ratio(positions: &[DVec3], triangles: &[[u32; 3]]) -> f64 {
        let sphere = embed_on_sphere(positions, triangles, Progress::none()).unwrap();
        assert!(sphere.iter().all(|p| (p.length() - 1.0).abs() < 1e-14));
        let corners = |f: &[u32; 3]| f.map(|v| sphere[v as usize]);
        let areas: Vec<f64> = triangles
            .iter()
            .map(|f| {
                let [a, b, c] = corners(f);
                assert!(orientation(a, b, c) > 0.0, "face {f:?} inverted");
                spherical_triangle_area(a, b, c)
            })
            .collect();
        assert!(areas.iter().all(|&a| a > 0.0));
        let total: f64 = areas.iter().sum();
        assert!((total / (4.0 * PI) - 1.0).abs() < 1e-12, "{total}");
        let skin: Vec<f64> = triangles.iter().map(|&f| face_area(positions, f)).collect();
        let skin_total: f64 = skin.iter().sum();
        areas
            .iter()
            .zip(&skin)
            .map(|(area, skin_area)| area / (4.0 * PI * skin_area / skin_total))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn icosphere_maps_to_nearly_itself() {
        let (positions, triangles) = icosphere(3);
        let smallest = smallest_area_ratio(&positions, &triangles);
        assert!(smallest > 0.8, "{smallest}");
    }

    #[test]
    fn long_capsule_keeps_its_ends() {
        // A conformal map would shrink the end caps by about exp(-20) in area.
        let (positions, triangles) = capsule(24, 20.0);
        let smallest = smallest_area_ratio(&positions, &triangles);
        assert!(smallest > 0.1, "{smallest}");
    }

    #[test]
    fn starfish_arms_keep_their_share() {
        let (positions, triangles) = starfish(3, 4.0);
        let smallest = smallest_area_ratio(&positions, &triangles);
        assert!(smallest > 0.1, "{smallest}");
    }

    #[test]
    fn degenerate_skin_triangles_still_get_a_bijection() {
        // Collapse some vertices onto a neighbour's position: zero-area and repeated-point
        // skin triangles (the topology stays a sphere).
        let (mut positions, triangles) = icosphere(2);
        for &[a, b, _] in triangles.iter().step_by(17) {
            positions[b as usize] = positions[a as usize];
        }
        smallest_area_ratio(&positions, &triangles);
        // All points at one place: every reference triangle is the regularised equilateral.
        let same = vec![DVec3::new(1e300, -3.0, 0.0); positions.len()];
        smallest_area_ratio(&same, &triangles);
    }

    #[test]
    fn units_and_placement_of_the_skin_do_not_matter() {
        let (positions, triangles) = starfish(2, 2.0);
        let embed = |positions: &[DVec3]| {
            let sphere = embed_on_sphere(positions, &triangles, Progress::none()).unwrap();
            sphere
                .iter()
                .flat_map(|p| p.to_array().map(f64::to_bits))
                .collect::<Vec<u64>>()
        };
        let original = embed(&positions);
        // Scaling by powers of two is exact, so the map is bit for bit the same.
        for factor in [2f64.powi(-500), 2f64.powi(500)] {
            let scaled: Vec<DVec3> = positions.iter().map(|p| *p * factor).collect();
            assert_eq!(embed(&scaled), original);
        }
        let far: Vec<DVec3> = positions
            .iter()
            .map(|p| *p + DVec3::new(1e6, -2e6, 5e5))
            .collect();
        smallest_area_ratio(&far, &triangles);
        assert_eq!(embed(&positions), original, "deterministic");
    }
}
