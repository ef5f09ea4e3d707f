//! The repair energy `E = E_S + k_A E_A + k_R E_R` of the paper's section 4.1.
//!
//! - `E_S = sum_T w_T |A_T|`: sphere patch areas, weighted by `w_T = S^-1(A_T) / A_T` (the ratio
//!   of the face's 3D area to its patch area, taken once from the cage as built) so that faces
//!   squeezed small by the parameterization (arms, legs) weigh as much as the others. Without
//!   folds `sum |A_T| = 4 pi`; overlapping patches add to it.
//! - `E_A = sum_T ((a_T - mean a) / mean a)^2` with `a_T = S^-1(A_T)` the face's 3D area: keeps
//!   faces from degenerating.
//! - `E_R = sum_i (1 - cos theta_i)`, `theta_i` the angle between vertex `i`'s original ray and
//!   the ray from the same joint to its current position. The paper writes `sum cos^2 theta_i`,
//!   which, minimised, would push vertices away from their rays, against its stated intent
//!   ("we expect the new cage point to be close to the associated joint"); `1 - cos theta` is
//!   zero on the original ray and grows with the deflection, as intended.
//! - `k_A = 4 pi / N sum_T a_T` and `k_R = 1 / N sum_T a_T` as in the paper, with `N` faces.

use glam::DVec3;

/// Per-face terms of the energy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceTerms {
    /// Signed sphere patch area; `None` on a skin without a sphere map (genus > 0), where a
    /// face has no patch, never folds and adds nothing to `E_S`.
    pub patch_area: Option<f64>,
    /// Without a sphere map: whether the face turns against the skin under it (a face flipped
    /// over its neighbour), the fold the sphere would show. False with a map.
    pub turned: bool,
    /// 3D area.
    pub area: f64,
}

impl FaceTerms {
    /// Whether the face's sphere patch is inverted (or has no area), or without a map whether
    /// the face turns against the skin: a fold.
    pub fn is_fold(&self) -> bool {
        self.turned || self.patch_area.is_some_and(|a| a <= 0.0)
    }

    /// How far the patch is inverted: its area if negative, else 0.
    pub fn inverted_area(&self) -> f64 {
        self.patch_area.map_or(0.0, |a| (-a).max(0.0))
    }
}

/// The fixed parts of the energy: weights and coefficients.
#[derive(Debug, Clone)]
pub struct Energy {
    pub weights: Vec<f64>,
    pub k_area: f64,
    pub k_ray: f64,
}

impl Energy {
    /// Weights and coefficients from the cage as built.
    pub fn new(faces: &[FaceTerms], k_area: Option<f64>, k_ray: Option<f64>) -> Energy {
        let n = faces.len().max(1) as f64;
        let total_area: f64 = faces.iter().map(|f| f.area).sum();
        let floor = 1e-12 * 4.0 * std::f64::consts::PI / n;
        let weights = faces
            .iter()
            .map(|f| f.patch_area.map_or(0.0, |a| f.area / a.abs().max(floor)))
            .collect();
        Energy {
            weights,
            k_area: k_area.unwrap_or(4.0 * std::f64::consts::PI / n * total_area),
            k_ray: k_ray.unwrap_or(total_area / n),
        }
    }

    /// `E_S` of one face (0 without a patch).
    pub fn sphere_term(&self, face: usize, terms: FaceTerms) -> f64 {
        terms
            .patch_area
            .map_or(0.0, |a| self.weights[face] * a.abs())
    }
}

/// Running sums from which `E_A` follows in O(1): `E_A = S2 / m^2 - 2 S1 / m + N`, `m = S1 / N`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AreaSums {
    pub count: f64,
    pub sum: f64,
    pub sum_of_squares: f64,
}

impl AreaSums {
    pub fn of(faces: &[FaceTerms]) -> AreaSums {
        faces.iter().fold(
            AreaSums {
                count: faces.len() as f64,
                ..AreaSums::default()
            },
            |s, f| s.with(0.0, f.area),
        )
    }

    /// The sums with one face's area changed from `old` to `new`.
    pub fn with(self, old: f64, new: f64) -> AreaSums {
        AreaSums {
            sum: self.sum - old + new,
            sum_of_squares: self.sum_of_squares - old * old + new * new,
            ..self
        }
    }

    pub fn degeneracy(&self) -> f64 {
        if self.sum <= 0.0 {
            return 0.0;
        }
        let mean = self.sum / self.count;
        (self.sum_of_squares / (mean * mean) - 2.0 * self.sum / mean + self.count).max(0.0)
    }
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

    #[test]
    fn degeneracy_from_sums_matches_the_definition() {
        let faces: Vec<FaceTerms> = [1.0, 2.0, 4.0, 0.5]
            .iter()
            .map(|&a| FaceTerms {
                patch_area: Some(0.1),
                turned: false,
                area: a,
            })
            .collect();
        let mean = 7.5 / 4.0;
        let direct: f64 = faces.iter().map(|f| ((f.area - mean) / mean).powi(2)).sum();
        assert!((AreaSums::of(&faces).degeneracy() - direct).abs() < 1e-12);
        let changed = AreaSums::of(&faces).with(4.0, 1.0);
        let mean = 4.5 / 4.0;
        let direct: f64 = [1.0, 2.0, 1.0, 0.5]
            .iter()
            .map(|a: &f64| ((a - mean) / mean).powi(2))
            .sum();
        assert!((changed.degeneracy() - direct).abs() < 1e-12);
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
