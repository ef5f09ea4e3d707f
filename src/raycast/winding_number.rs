//! Generalized winding number of a triangle soup (Jacobson, Kavan and Sorkine-Hornung,
//! "Robust Inside-Outside Segmentation using Generalized Winding Numbers", SIGGRAPH 2013),
//! evaluated hierarchically after Barill et al., "Fast Winding Numbers for Soups and Clouds",
//! SIGGRAPH 2018: near triangles contribute their exact solid angle, a far BVH node the first
//! two terms of the Taylor expansion of its integrand about the node's centre (their
//! "order 2"), so the error falls as the square of radius over distance.

use glam::{DMat3, DVec3};

/// A node is far from a query point when the point is more than this many node radii from
/// the node's expansion centre (Barill et al. use 2).
pub(crate) const FAR_FIELD_RATIO: f64 = 2.0;

/// Far-field data of a group of triangles about its expansion centre `center` (the
/// area-weighted centroid): total vector area `N = sum a_t n_t`, first moment
/// `M = sum (c_t - center) (a_t n_t)^T` (c_t the triangle centroids), total area, and a
/// radius bounding the group around the centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FarField {
    pub center: DVec3,
    pub vector_area: DVec3,
    pub moment: DMat3,
    pub area: f64,
    pub radius: f64,
}

/// Solid angle of triangle `corners` seen from `p`, divided by 4π (Van Oosterom and
/// Strackee 1983). Positive when `p` lies on the side opposite to the triangle's
/// counter-clockwise normal; zero for degenerate triangles or `p` on a corner.
pub(crate) fn triangle_winding(p: DVec3, corners: &[DVec3; 3]) -> f64 {
    let [a, b, c] = corners.map(|v| v - p);
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    let numerator = a.dot(b.cross(c));
    let denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    2.0 * numerator.atan2(denominator) / (4.0 * std::f64::consts::PI)
}

impl FarField {
    /// No triangles: contributes nothing anywhere.
    pub const EMPTY: FarField = FarField {
        center: DVec3::ZERO,
        vector_area: DVec3::ZERO,
        moment: DMat3::ZERO,
        area: 0.0,
        radius: 0.0,
    };

    /// Far-field data of triangles `corners`, bounded by the box `[min, max]`.
    pub fn of_triangles(corners: &[[DVec3; 3]], min: DVec3, max: DVec3) -> FarField {
        let parts = corners.iter().map(|[a, b, c]| {
            let vector_area = 0.5 * (*b - *a).cross(*c - *a);
            let area = vector_area.length();
            FarField {
                center: (*a + *b + *c) / 3.0,
                vector_area,
                moment: DMat3::ZERO,
                area,
                radius: 0.0,
            }
        });
        Self::combine(parts, min, max)
    }

    /// Far-field data of two groups merged, bounded by the box `[min, max]`.
    pub fn merge(left: &FarField, right: &FarField, min: DVec3, max: DVec3) -> FarField {
        Self::combine([*left, *right].into_iter(), min, max)
    }

    /// Re-expands groups about their common area-weighted centroid (the box centre when
    /// they have no area): `M = sum (M_g + (c_g - center) N_g^T)`.
    fn combine(parts: impl Iterator<Item = FarField> + Clone, min: DVec3, max: DVec3) -> FarField {
        let area: f64 = parts.clone().map(|g| g.area).sum();
        let center = if area > 0.0 {
            parts.clone().map(|g| g.center * g.area).sum::<DVec3>() / area
        } else {
            0.5 * (min + max)
        };
        let mut vector_area = DVec3::ZERO;
        let mut moment = DMat3::ZERO;
        for group in parts {
            vector_area += group.vector_area;
            moment += group.moment + outer(group.center - center, group.vector_area);
        }
        FarField {
            center,
            vector_area,
            moment,
            area,
            radius: radius_around(center, min, max),
        }
    }

    /// True when `p` is far enough for [`FarField::winding`] to stand for the exact sum.
    pub fn is_far_from(&self, p: DVec3) -> bool {
        p.distance_squared(self.center) > (FAR_FIELD_RATIO * self.radius).powi(2)
    }

    /// Approximate winding number of the group at `p`: with `r = center - p`,
    /// `(r.N / |r|^3 + tr(M) / |r|^3 - 3 r.M r / |r|^5) / 4π`.
    pub fn winding(&self, p: DVec3) -> f64 {
        let r = self.center - p;
        let inverse_distance = 1.0 / r.length();
        let inverse_cube = inverse_distance * inverse_distance * inverse_distance;
        let first = r.dot(self.vector_area) * inverse_cube;
        let trace = self.moment.x_axis.x + self.moment.y_axis.y + self.moment.z_axis.z;
        let quadratic = r.dot(self.moment * r) * inverse_distance * inverse_distance;
        let second = (trace - 3.0 * quadratic) * inverse_cube;
        (first + second) / (4.0 * std::f64::consts::PI)
    }
}

/// The matrix `a b^T`.
fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Distance from `center` to the farthest corner of the box `[min, max]`.
fn radius_around(center: DVec3, min: DVec3, max: DVec3) -> f64 {
    (center - min).abs().max((max - center).abs()).length()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRIANGLE: [DVec3; 3] = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
    ];

    #[test]
    fn octant_triangle_subtends_an_eighth_of_the_sphere() {
        let octant = [DVec3::X, DVec3::Y, DVec3::Z];
        assert!((triangle_winding(DVec3::ZERO, &octant) - 0.125).abs() < 1e-15);
        let reversed = [DVec3::X, DVec3::Z, DVec3::Y];
        assert!((triangle_winding(DVec3::ZERO, &reversed) + 0.125).abs() < 1e-15);
    }

    #[test]
    fn degenerate_and_corner_cases_are_zero() {
        assert_eq!(triangle_winding(DVec3::ZERO, &TRIANGLE), 0.0);
        assert_eq!(
            triangle_winding(DVec3::new(5.0, 1.0, 2.0), &[DVec3::ONE; 3]),
            0.0
        );
    }

    #[test]
    fn far_field_error_falls_with_the_square_of_the_distance() {
        let patch = [
            TRIANGLE,
            [
                DVec3::new(1.0, 0.0, 0.0),
                DVec3::new(1.0, 1.0, 0.5),
                DVec3::new(0.0, 1.0, 0.0),
            ],
        ];
        let far_field = FarField::of_triangles(&patch, DVec3::ZERO, DVec3::new(1.0, 1.0, 0.5));
        let error_at = |distance: f64| {
            let p = DVec3::new(0.3, -0.4, 0.2) * distance;
            let exact: f64 = patch.iter().map(|t| triangle_winding(p, t)).sum();
            assert!(far_field.is_far_from(p));
            ((far_field.winding(p) - exact) / exact).abs()
        };
        let (near, far) = (error_at(10.0), error_at(20.0));
        assert!(near < 1e-2, "relative error {near}");
        assert!(
            far < near / 3.5,
            "relative error should fall faster than linearly: {near} then {far}"
        );
    }

    #[test]
    fn merged_far_field_equals_one_built_at_once() {
        let second = [
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.5),
            DVec3::new(0.0, 1.0, 0.0),
        ];
        let (min, max) = (DVec3::ZERO, DVec3::new(1.0, 1.0, 0.5));
        let at_once = FarField::of_triangles(&[TRIANGLE, second], min, max);
        let merged = FarField::merge(
            &FarField::of_triangles(&[TRIANGLE], min, max),
            &FarField::of_triangles(&[second], min, max),
            min,
            max,
        );
        let p = DVec3::new(3.0, -4.0, 2.0);
        assert!((at_once.winding(p) - merged.winding(p)).abs() < 1e-15);
    }
}
