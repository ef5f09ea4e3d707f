//! The repair energy `E = E_S + k_A E_A + k_R E_R` of the paper's section 4.1, with its weights
//! taken locally.
//!
//! - `E_S = sum_T w_T |A_T|`: sphere patch areas, weighted by `w_T = S^-1(A_T) / A_T` (the ratio
//!   of the face's 3D area to its patch area, taken once from the cage as built) so that faces
//!   squeezed small by the parameterization (arms, legs) weigh as much as the others. Without
//!   folds `sum |A_T| = 4 pi`; overlapping patches add to it.
//! - `k_A E_A = sum_T 4 pi r_T ((a_T - r_T) / r_T)^2` with `a_T = S^-1(A_T)` the face's 3D area:
//!   keeps faces from degenerating. `r_T` is the mean area, as built, of the faces around the
//!   face's corners.
//! - `k_R E_R = sum_i r_i (1 - cos theta_i)`, `theta_i` the angle between vertex `i`'s original
//!   ray and the ray from the same joint to its current position, `r_i` the mean area, as built,
//!   of the faces around vertex `i`. The paper writes `sum cos^2 theta_i`, which, minimised,
//!   would push vertices away from their rays, against its stated intent ("we expect the new
//!   cage point to be close to the associated joint"); `1 - cos theta` is zero on the original
//!   ray and grows with the deflection, as intended.
//!
//! **Local weights.** The paper weighs both terms by the whole cage's mean face area
//! (`k_A = 4 pi / N sum_T a_T`, `k_R = 1 / N sum_T a_T`, and `E_A` against the mean area), which
//! is what the local weights give on a cage of even faces like its own. A whole-body cage is not
//! even: its finger faces are far smaller than its torso faces. With the mean, adding the hands
//! lowered the weight of the torso's ray deviations and pushed every torso face, far above the
//! mean, to shrink, so the torso was repaired differently from a cage capped at the wrists, and
//! worse. Measured on the retargets at (8,8,4), against the capped cage: fat's belly (target
//! vertices nearest `spine_02`, ground-truth error, four repair seeds) fitted 3.1% worse with the
//! mean and fits 0.9% better with local weights; chubby's paper's-region Metro mean (six seeds)
//! was 1.5% worse and is 0.3% better. With local weights a vertex's terms depend only on the
//! faces around it. A `k_A` or `k_R` given by the caller replaces the local weight of every face
//! or vertex.

use glam::DVec3;

/// Per-face terms of the energy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceTerms {
    /// Signed sphere patch area; `None` on a skin without a sphere map (genus > 0), where a
    /// face has no patch, never folds and adds nothing to `E_S`.
    pub patch_area: Option<f64>,
    /// Without a sphere map: the cosine of the angle between the face's normal and the skin's
    /// under it; at or below 0 the face turns against the skin (a face flipped over its
    /// neighbour), the fold the sphere would show. `None` with a map.
    pub skin_cosine: Option<f64>,
    /// 3D area.
    pub area: f64,
}

impl FaceTerms {
    /// Whether the face's sphere patch is inverted (or has no area), or without a map whether
    /// the face turns against the skin: a fold.
    pub fn is_fold(&self) -> bool {
        self.skin_cosine.is_some_and(|c| c <= 0.0) || self.patch_area.is_some_and(|a| a <= 0.0)
    }

    /// How far the face is folded: its patch's area if negative, or without a map how far it
    /// turns against the skin (minus [`Self::skin_cosine`]); else 0. A fold no single move
    /// undoes can so be undone a step at a time.
    pub fn inverted_area(&self) -> f64 {
        match (self.patch_area, self.skin_cosine) {
            (Some(a), _) => (-a).max(0.0),
            (None, Some(c)) => (-c).max(0.0),
            (None, None) => 0.0,
        }
    }
}

/// The fixed parts of the energy: weights and coefficients.
#[derive(Debug, Clone)]
pub struct Energy {
    pub weights: Vec<f64>,
    /// Per face, the area its degeneracy is measured against: the mean, as built, of the areas
    /// of the faces around its corners.
    area_references: Vec<f64>,
    /// Per face, `k_A` of its degeneracy term.
    area_weights: Vec<f64>,
    /// Per vertex, `k_R` of its ray term.
    ray_weights: Vec<f64>,
}

impl Energy {
    /// Weights and coefficients from the cage as built: its `faces`' terms, its `triangles`.
    pub fn new(
        faces: &[FaceTerms],
        triangles: &[[u32; 3]],
        vertex_count: usize,
        k_area: Option<f64>,
        k_ray: Option<f64>,
    ) -> Energy {
        let n = faces.len().max(1) as f64;
        let floor = 1e-12 * 4.0 * std::f64::consts::PI / n;
        let weights = faces
            .iter()
            .map(|f| f.patch_area.map_or(0.0, |a| f.area / a.abs().max(floor)))
            .collect();
        let around = mean_area_around_vertices(faces, triangles, vertex_count);
        let area_references: Vec<f64> = triangles
            .iter()
            .map(|t| t.iter().map(|&v| around[v as usize]).sum::<f64>() / 3.0)
            .collect();
        Energy {
            weights,
            area_weights: area_references
                .iter()
                .map(|&r| k_area.unwrap_or(4.0 * std::f64::consts::PI * r))
                .collect(),
            area_references,
            ray_weights: around.iter().map(|&a| k_ray.unwrap_or(a)).collect(),
        }
    }

    /// `E_S` of one face (0 without a patch).
    pub fn sphere_term(&self, face: usize, terms: FaceTerms) -> f64 {
        terms
            .patch_area
            .map_or(0.0, |a| self.weights[face] * a.abs())
    }

    /// `k_A E_A` of one face with 3D area `area`.
    pub fn degeneracy_term(&self, face: usize, area: f64) -> f64 {
        let reference = self.area_references[face];
        if reference <= 0.0 {
            return 0.0;
        }
        self.area_weights[face] * ((area - reference) / reference).powi(2)
    }

    /// How face `face`'s `k_A E_A` changes when its 3D area goes from `old` to `new`.
    pub fn degeneracy_change(&self, face: usize, old: f64, new: f64) -> f64 {
        self.degeneracy_term(face, new) - self.degeneracy_term(face, old)
    }

    /// `k_R E_R` of one vertex whose ray deviates by `deviation` ([`ray_deviation`]).
    pub fn ray_term(&self, vertex: usize, deviation: f64) -> f64 {
        self.ray_weights[vertex] * deviation
    }
}

/// Per vertex, the mean 3D area of the faces around it (0 for a vertex of no face).
fn mean_area_around_vertices(
    faces: &[FaceTerms],
    triangles: &[[u32; 3]],
    vertex_count: usize,
) -> Vec<f64> {
    let mut sums = vec![(0.0, 0usize); vertex_count];
    for (f, t) in faces.iter().zip(triangles) {
        for &v in t {
            sums[v as usize].0 += f.area;
            sums[v as usize].1 += 1;
        }
    }
    sums.iter()
        .map(|&(sum, count)| if count == 0 { 0.0 } else { sum / count as f64 })
        .collect()
}

/// `1 - cos` of the angle between a vertex's original ray and the ray to its position.
pub fn ray_deviation(ray_origin: DVec3, original_direction: DVec3, position: DVec3) -> f64 {
    let now = (position - ray_origin).normalize_or(original_direction);
    1.0 - original_direction
        .normalize_or(now)
        .dot(now)
        .clamp(-1.0, 1.0)
}

/// 3D area of a triangle.
pub fn triangle_area(c: [DVec3; 3]) -> f64 {
    0.5 * (c[1] - c[0]).cross(c[2] - c[0]).length()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn faces_of(areas: &[f64]) -> Vec<FaceTerms> {
        areas
            .iter()
            .map(|&area| FaceTerms {
                patch_area: Some(0.1),
                skin_cosine: None,
                area,
            })
            .collect()
    }

    /// The four faces of a tetrahedron's surface (vertices 0-3).
    const TETRAHEDRON: [[u32; 3]; 4] = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];

    #[test]
    fn on_even_faces_the_weights_are_the_papers() {
        let energy = Energy::new(&faces_of(&[2.0; 4]), &TETRAHEDRON, 4, None, None);
        let k_area = 4.0 * std::f64::consts::PI * 2.0;
        assert!((energy.degeneracy_term(0, 3.0) - k_area * 0.25).abs() < 1e-12);
        assert_eq!(energy.degeneracy_term(1, 2.0), 0.0);
        assert_eq!(energy.ray_term(3, 0.5), 2.0 * 0.5);
    }

    #[test]
    fn a_vertex_and_a_face_are_weighed_by_the_faces_around_them_only() {
        let torso = [1.0, 2.0, 4.0, 0.5];
        let alone = Energy::new(&faces_of(&torso), &TETRAHEDRON, 4, None, None);
        // The same faces and a far tetrahedron of faces a thousandth their size (a finger).
        let mut triangles = TETRAHEDRON.to_vec();
        triangles.extend(TETRAHEDRON.map(|t| t.map(|v| v + 4)));
        let mut areas = torso.to_vec();
        areas.extend([1e-3; 4]);
        let with_finger = Energy::new(&faces_of(&areas), &triangles, 8, None, None);
        for f in 0..4 {
            assert_eq!(
                alone.degeneracy_term(f, 3.0),
                with_finger.degeneracy_term(f, 3.0)
            );
        }
        for v in 0..4 {
            assert_eq!(alone.ray_term(v, 0.3), with_finger.ray_term(v, 0.3));
        }
        // Around vertex 0 lie faces 0, 1 and 3.
        assert!((alone.ray_term(0, 1.0) - 3.5 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn given_weights_replace_the_local_ones() {
        let energy = Energy::new(
            &faces_of(&[1.0, 2.0, 4.0, 0.5]),
            &TETRAHEDRON,
            4,
            Some(3.0),
            Some(7.0),
        );
        assert_eq!(energy.ray_term(2, 0.5), 3.5);
        // A face shrunk to nothing is as far below its reference as any: 1 times k_A.
        assert_eq!(energy.degeneracy_term(0, 0.0), 3.0);
    }

    #[test]
    fn ray_deviation_is_zero_on_the_ray_and_grows() {
        let origin = DVec3::ZERO;
        assert_eq!(
            ray_deviation(origin, DVec3::X, DVec3::new(3.0, 0.0, 0.0)),
            0.0
        );
        let small = ray_deviation(origin, DVec3::X, DVec3::new(3.0, 0.3, 0.0));
        let large = ray_deviation(origin, DVec3::X, DVec3::new(3.0, 3.0, 0.0));
        assert!(0.0 < small && small < large);
    }
}
