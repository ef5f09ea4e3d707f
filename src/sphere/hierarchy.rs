//! A progressive-mesh hierarchy of a closed genus-0 triangle mesh: half-edge collapses that
//! take it down to a tetrahedron, recorded so they can be undone one at a time.
//!
//! Collapses are done in rounds; in each round the removed vertices are independent (no two
//! adjacent), those with the shortest edges first, so every round thins the mesh evenly (as in
//! Praun & Hoppe 2003, "Spherical parametrization and remeshing", and Kirkpatrick's
//! hierarchy), each into the neighbour that leaves the best-shaped skin triangles. A collapse
//! `v → u` is allowed only when it keeps the mesh a simplicial 2-sphere: the link condition
//! `N(u) ∩ N(v) = {the two wing vertices}` (Dey et al. 1999). Every triangulated sphere other
//! than the tetrahedron has such an edge (Steinitz), so the rounds always reach 4 vertices.
//!
//! Each face carries a *mass*: the skin area it stands for. A collapse hands the mass of the
//! removed vertex's star to the new faces of that star, so coarse faces know how much of the
//! sphere their part of the skin should take.

use super::SphereError;
use crate::progress::Progress;
use glam::DVec3;
use std::ops::Range;

/// The current level of the hierarchy: faces (some dead), faces around each vertex, masses.
pub(crate) struct LevelMesh {
    /// Corners of every face of the input mesh, rewritten by collapses.
    pub faces: Vec<[u32; 3]>,
    pub face_alive: Vec<bool>,
    /// The alive faces around each alive vertex. A removed vertex keeps the star it had when
    /// it was removed, which its undo restores.
    pub vertex_faces: Vec<Vec<u32>>,
    pub vertex_alive: Vec<bool>,
    pub alive_vertices: usize,
    /// Skin area each face stands for at this level.
    pub mass: Vec<f64>,
}

/// One half-edge collapse `removed → kept`.
#[derive(Debug, Clone)]
pub(crate) struct Collapse {
    pub removed: u32,
    pub kept: u32,
    /// The two faces that contained the collapsed edge.
    pub removed_faces: [u32; 2],
    /// Range in the undo log of the faces whose `removed` corner became `kept`.
    changed: Range<usize>,
}

/// The coarsest level plus the collapses that led there, grouped in rounds.
pub(crate) struct Hierarchy {
    pub level: LevelMesh,
    pub collapses: Vec<Collapse>,
    /// `collapses[round_ends[k-1]..round_ends[k]]` were done in round `k`.
    pub round_ends: Vec<usize>,
    changed_faces: Vec<u32>,
    changed_old_mass: Vec<f64>,
}

/// Limits on a collapse that keep the coarse levels well shaped. A round in which no vertex
/// meets them is redone without them.
#[derive(Debug, Clone, Copy)]
struct CollapseLimits {
    /// Largest valence the kept vertex may get.
    max_valence: usize,
    /// Smallest shape quality `4√3·area / Σ edge²` of a new skin triangle.
    min_quality: f64,
}

const PREFERRED_LIMITS: CollapseLimits = CollapseLimits {
    max_valence: 12,
    min_quality: 0.05,
};

impl Hierarchy {
    /// Collapses a validated closed genus-0 mesh down to a tetrahedron.
    pub fn build(
        positions: &[DVec3],
        triangles: &[[u32; 3]],
        progress: Progress,
    ) -> Result<Hierarchy, SphereError> {
        let mut hierarchy = Hierarchy {
            level: LevelMesh::new(positions, triangles),
            collapses: Vec::new(),
            round_ends: Vec::new(),
            changed_faces: Vec::new(),
            changed_old_mass: Vec::new(),
        };
        let vertex_count = positions.len();
        while hierarchy.level.alive_vertices > 4 {
            let before = hierarchy.collapses.len();
            hierarchy.collapse_round(positions, Some(PREFERRED_LIMITS));
            if hierarchy.collapses.len() == before {
                hierarchy.collapse_round(positions, None);
            }
            if hierarchy.collapses.len() == before {
                // Cannot happen on a simplicial sphere (see the module notes).
                return Err(SphereError::SimplificationFailed {
                    vertices: hierarchy.level.alive_vertices,
                });
            }
            hierarchy.round_ends.push(hierarchy.collapses.len());
            let fraction = 1.0
                - (hierarchy.level.alive_vertices - 4) as f64 / (vertex_count - 4).max(1) as f64;
            progress.report("sphere: simplify", fraction)?;
        }
        Ok(hierarchy)
    }

    /// One round of independent collapses, vertices with the shortest edge first, each into
    /// the neighbour that passes the link condition (and `limits`, if any) and gives the
    /// best-shaped new skin triangles.
    fn collapse_round(&mut self, positions: &[DVec3], limits: Option<CollapseLimits>) {
        let mut candidates: Vec<(f64, u32)> = (0..positions.len() as u32)
            .filter(|&v| self.level.vertex_alive[v as usize])
            .map(|v| {
                let shortest = self
                    .level
                    .neighbours(v)
                    .map(|w| positions[v as usize].distance_squared(positions[w as usize]));
                (shortest.fold(f64::INFINITY, f64::min), v)
            })
            .collect();
        candidates.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        let mut blocked = vec![false; positions.len()];
        let mut neighbours = Vec::new();
        for (_, v) in candidates {
            if self.level.alive_vertices <= 4 {
                break;
            }
            if blocked[v as usize] {
                continue;
            }
            neighbours.clear();
            neighbours.extend(self.level.neighbours(v));
            neighbours.sort_unstable();
            neighbours.dedup();
            let best = neighbours
                .iter()
                .filter_map(|&u| {
                    self.collapse_quality(positions, v, u, limits)
                        .map(|(quality, faces)| (quality, u, faces))
                })
                .max_by(|x, y| x.0.total_cmp(&y.0).then(y.1.cmp(&x.1)));
            if let Some((_, u, removed_faces)) = best {
                self.collapse(positions, v, u, removed_faces);
                neighbours.iter().for_each(|&w| blocked[w as usize] = true);
            }
        }
    }

    /// If collapsing `v` into its neighbour `u` keeps a simplicial sphere (and meets `limits`),
    /// the smallest shape quality of the skin triangles it creates and the two faces it
    /// removes.
    fn collapse_quality(
        &self,
        positions: &[DVec3],
        v: u32,
        u: u32,
        limits: Option<CollapseLimits>,
    ) -> Option<(f64, [u32; 2])> {
        let level = &self.level;
        let star = &level.vertex_faces[v as usize];
        let shared: Vec<u32> = star
            .iter()
            .copied()
            .filter(|&f| level.faces[f as usize].contains(&u))
            .collect();
        let [first, second] = shared[..] else {
            return None;
        };
        let wings = [first, second].map(|f| level.third_corner(f, u, v));
        if limits
            .is_some_and(|l| level.vertex_faces[u as usize].len() + star.len() - 4 > l.max_valence)
        {
            return None;
        }
        let neighbours_u: Vec<u32> = level.neighbours(u).collect();
        if level
            .neighbours(v)
            .any(|w| w != u && !wings.contains(&w) && neighbours_u.contains(&w))
        {
            return None;
        }
        let quality = star
            .iter()
            .filter(|&&f| f != first && f != second)
            .map(|&f| {
                triangle_quality(
                    positions,
                    level.faces[f as usize].map(|c| if c == v { u } else { c }),
                )
            })
            .fold(f64::INFINITY, f64::min);
        if limits.is_some_and(|l| quality < l.min_quality) {
            return None;
        }
        Some((quality, [first, second]))
    }

    fn collapse(&mut self, positions: &[DVec3], v: u32, u: u32, removed_faces: [u32; 2]) {
        let level = &mut self.level;
        let star = level.vertex_faces[v as usize].clone();
        let star_mass: f64 = star.iter().map(|&f| level.mass[f as usize]).sum();
        for &f in &removed_faces {
            level.face_alive[f as usize] = false;
            for corner in level.faces[f as usize] {
                if corner != v {
                    level.vertex_faces[corner as usize].retain(|&g| g != f);
                }
            }
        }
        let start = self.changed_faces.len();
        let changed: Vec<u32> = star
            .iter()
            .copied()
            .filter(|f| !removed_faces.contains(f))
            .collect();
        for &f in &changed {
            let corners = &mut level.faces[f as usize];
            corners.iter_mut().filter(|c| **c == v).for_each(|c| *c = u);
            level.vertex_faces[u as usize].push(f);
            self.changed_faces.push(f);
            self.changed_old_mass.push(level.mass[f as usize]);
        }
        // Hand the star's mass to its new faces by their skin area, with a floor so that no
        // face of a degenerate coarse triangle is left without area.
        let areas: Vec<f64> = changed
            .iter()
            .map(|&f| face_area(positions, level.faces[f as usize]))
            .collect();
        let floor = 0.1 * areas.iter().sum::<f64>() / areas.len() as f64 + f64::MIN_POSITIVE;
        let weight_sum: f64 = areas.iter().map(|a| a + floor).sum();
        for (&f, area) in changed.iter().zip(&areas) {
            level.mass[f as usize] = star_mass * (area + floor) / weight_sum;
        }
        level.vertex_alive[v as usize] = false;
        level.alive_vertices -= 1;
        self.collapses.push(Collapse {
            removed: v,
            kept: u,
            removed_faces,
            changed: start..self.changed_faces.len(),
        });
    }

    /// Undoes collapse `index`, which must be the most recent collapse not yet undone.
    pub fn undo(&mut self, index: usize) {
        let Collapse {
            removed: v,
            kept: u,
            removed_faces,
            ref changed,
        } = self.collapses[index];
        let level = &mut self.level;
        for (&f, &mass) in self.changed_faces[changed.clone()]
            .iter()
            .zip(&self.changed_old_mass[changed.clone()])
        {
            level.faces[f as usize]
                .iter_mut()
                .filter(|c| **c == u)
                .for_each(|c| *c = v);
            level.mass[f as usize] = mass;
        }
        let changed_faces = &self.changed_faces[changed.clone()];
        level.vertex_faces[u as usize].retain(|f| !changed_faces.contains(f));
        for &f in &removed_faces {
            level.face_alive[f as usize] = true;
            for corner in level.faces[f as usize] {
                if corner != v {
                    level.vertex_faces[corner as usize].push(f);
                }
            }
        }
        level.vertex_alive[v as usize] = true;
        level.alive_vertices += 1;
    }

    /// The faces whose corners or mass the undo of collapse `index` changes (valid after it).
    pub fn faces_touched_by(&self, index: usize) -> impl Iterator<Item = u32> + '_ {
        let collapse = &self.collapses[index];
        self.changed_faces[collapse.changed.clone()]
            .iter()
            .copied()
            .chain(collapse.removed_faces)
    }
}

impl LevelMesh {
    fn new(positions: &[DVec3], triangles: &[[u32; 3]]) -> LevelMesh {
        let mut vertex_faces = vec![Vec::with_capacity(6); positions.len()];
        for (f, corners) in triangles.iter().enumerate() {
            corners
                .iter()
                .for_each(|&v| vertex_faces[v as usize].push(f as u32));
        }
        LevelMesh {
            faces: triangles.to_vec(),
            face_alive: vec![true; triangles.len()],
            vertex_faces,
            vertex_alive: vec![true; positions.len()],
            alive_vertices: positions.len(),
            mass: triangles.iter().map(|&f| face_area(positions, f)).collect(),
        }
    }

    /// The neighbours of `v`, each listed twice (once per face on either side of the edge).
    pub fn neighbours(&self, v: u32) -> impl Iterator<Item = u32> + '_ {
        self.vertex_faces[v as usize]
            .iter()
            .flat_map(move |&f| self.faces[f as usize])
            .filter(move |&w| w != v)
    }

    fn third_corner(&self, face: u32, a: u32, b: u32) -> u32 {
        self.faces[face as usize]
            .into_iter()
            .find(|&c| c != a && c != b)
            .unwrap_or(a)
    }

    /// Position of `vertex` among the corners of `face` (0 if it is not a corner).
    pub fn corner_of(&self, face: u32, vertex: u32) -> usize {
        self.faces[face as usize]
            .iter()
            .position(|&c| c == vertex)
            .unwrap_or(0)
    }
}

/// `4√3·area / Σ edge²`: 1 for an equilateral triangle, 0 for a degenerate one.
fn triangle_quality(positions: &[DVec3], [a, b, c]: [u32; 3]) -> f64 {
    let (a, b, c) = (
        positions[a as usize],
        positions[b as usize],
        positions[c as usize],
    );
    let squares = a.distance_squared(b) + b.distance_squared(c) + c.distance_squared(a);
    let quality = 2.0 * 3f64.sqrt() * (b - a).cross(c - a).length() / squares;
    if quality.is_finite() {
        quality
    } else {
        0.0
    }
}

pub(crate) fn face_area(positions: &[DVec3], [a, b, c]: [u32; 3]) -> f64 {
    let (a, b, c) = (
        positions[a as usize],
        positions[b as usize],
        positions[c as usize],
    );
    0.5 * (b - a).cross(c - a).length()
}

#[cfg(test)]
mod tests {
    use super::super::test_meshes::icosphere;
    use super::super::topology::validate_genus_zero;
    use super::*;

    fn alive_mesh(level: &LevelMesh) -> (Vec<u32>, Vec<[u32; 3]>) {
        let alive: Vec<u32> = (0..level.vertex_alive.len() as u32)
            .filter(|&v| level.vertex_alive[v as usize])
            .collect();
        let faces = (0..level.faces.len())
            .filter(|&f| level.face_alive[f])
            .map(|f| level.faces[f])
            .collect();
        (alive, faces)
    }

    #[test]
    fn reaches_a_tetrahedron_conserving_mass_and_undoes_exactly() {
        let (positions, triangles) = icosphere(3);
        let total: f64 = triangles.iter().map(|&f| face_area(&positions, f)).sum();
        let mut hierarchy = Hierarchy::build(&positions, &triangles, Progress::none()).unwrap();
        assert_eq!(hierarchy.level.alive_vertices, 4);
        assert_eq!(hierarchy.collapses.len(), positions.len() - 4);
        assert!(
            hierarchy.round_ends.len() < 60,
            "{} rounds",
            hierarchy.round_ends.len()
        );
        let (alive, faces) = alive_mesh(&hierarchy.level);
        assert_eq!(faces.len(), 4);
        // The coarsest mesh is a closed tetrahedron on its four vertices.
        let remap = |v: u32| alive.iter().position(|&a| a == v).unwrap() as u32;
        let compact: Vec<[u32; 3]> = faces.iter().map(|f| f.map(remap)).collect();
        let corners: Vec<DVec3> = alive.iter().map(|&v| positions[v as usize]).collect();
        assert_eq!(validate_genus_zero(&corners, &compact), Ok(()));
        let coarse_mass: f64 = (0..triangles.len())
            .filter(|&f| hierarchy.level.face_alive[f])
            .map(|f| hierarchy.level.mass[f])
            .sum();
        assert!((coarse_mass / total - 1.0).abs() < 1e-12);
        for index in (0..hierarchy.collapses.len()).rev() {
            hierarchy.undo(index);
        }
        assert_eq!(hierarchy.level.faces, triangles);
        assert!(hierarchy.level.face_alive.iter().all(|&a| a));
        for (f, &corners) in triangles.iter().enumerate() {
            assert_eq!(hierarchy.level.mass[f], face_area(&positions, corners));
        }
        for v in 0..positions.len() as u32 {
            let mut star = hierarchy.level.vertex_faces[v as usize].clone();
            star.sort_unstable();
            let expected: Vec<u32> = (0..triangles.len() as u32)
                .filter(|&f| triangles[f as usize].contains(&v))
                .collect();
            assert_eq!(star, expected, "vertex {v}");
        }
    }

    #[test]
    fn every_intermediate_level_is_a_simplicial_sphere() {
        let (positions, triangles) = icosphere(1);
        let mut hierarchy = Hierarchy::build(&positions, &triangles, Progress::none()).unwrap();
        for index in (0..hierarchy.collapses.len()).rev() {
            hierarchy.undo(index);
            let (alive, faces) = alive_mesh(&hierarchy.level);
            let remap = |v: u32| alive.iter().position(|&a| a == v).unwrap() as u32;
            let compact: Vec<[u32; 3]> = faces.iter().map(|f| f.map(remap)).collect();
            let corners: Vec<DVec3> = alive.iter().map(|&v| positions[v as usize]).collect();
            assert_eq!(
                validate_genus_zero(&corners, &compact),
                Ok(()),
                "after undoing {index}"
            );
        }
    }
}
