//! Watertight ray/triangle intersection in f64, after Woop, Benthin and Wald, "Watertight
//! Ray/Triangle Intersection", JCGT 2(1), 2013.
//!
//! The ray is sheared so that it runs along +z through the origin; each triangle corner is
//! transformed by the same per-ray map, and the three 2D edge functions are evaluated on the
//! transformed corners. Two triangles that share an edge evaluate that edge's function from
//! the same two transformed corners with the operands swapped, which gives exactly the
//! negated value in floating point, so a ray through a shared edge or vertex cannot slip
//! between the triangles around it: it hits at least one of them.

use glam::DVec3;

/// A ray prepared for the watertight test: the shear that maps it onto the +z axis.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ShearedRay {
    pub origin: DVec3,
    pub direction: DVec3,
    /// Component-wise reciprocal of `direction`, for slab tests.
    pub inverse_direction: DVec3,
    axes: [usize; 3],
    shear: DVec3,
}

/// Where a ray meets a triangle: parameter along the ray and the corner weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TriangleCrossing {
    pub t: f64,
    pub barycentric: [f64; 3],
}

impl ShearedRay {
    /// Prepares `origin + t * direction`. `direction` must be finite and non-zero.
    pub fn new(origin: DVec3, direction: DVec3) -> ShearedRay {
        let kz = direction.abs().max_position();
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if direction[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let shear = DVec3::new(
            direction[kx] / direction[kz],
            direction[ky] / direction[kz],
            1.0 / direction[kz],
        );
        ShearedRay {
            origin,
            direction,
            // `+ 0.0` turns -0.0 into +0.0, so a zero component inverts to +inf, never -inf.
            inverse_direction: DVec3::ONE / (direction + DVec3::ZERO),
            axes: [kx, ky, kz],
            shear,
        }
    }

    /// Crossing of the ray's supporting line with triangle `corners` (either orientation),
    /// including its edges and corners; `None` when the line misses it or lies in its plane
    /// (degenerate triangles included). `t` may be of any sign; callers clip it.
    pub fn cross(&self, corners: &[DVec3; 3]) -> Option<TriangleCrossing> {
        let [kx, ky, kz] = self.axes;
        let relative = corners.map(|c| c - self.origin);
        let sheared = relative.map(|r| {
            DVec3::new(
                r[kx] - self.shear.x * r[kz],
                r[ky] - self.shear.y * r[kz],
                self.shear.z * r[kz],
            )
        });
        let [a, b, c] = sheared;
        let u = c.x * b.y - c.y * b.x;
        let v = a.x * c.y - a.y * c.x;
        let w = b.x * a.y - b.y * a.x;
        let has_negative = u < 0.0 || v < 0.0 || w < 0.0;
        let has_positive = u > 0.0 || v > 0.0 || w > 0.0;
        if has_negative && has_positive {
            return None;
        }
        let determinant = u + v + w;
        if determinant == 0.0 || !determinant.is_finite() {
            return None;
        }
        let scaled_t = u * a.z + v * b.z + w * c.z;
        let t = scaled_t / determinant;
        let barycentric = [u / determinant, v / determinant, w / determinant];
        Some(TriangleCrossing { t, barycentric })
    }

    /// Entry parameter of the ray into the box `[min, max]` within `[0, t_limit]`, or `None`
    /// when it does not meet it there. Boxes are closed: a ray parallel to an axis that starts
    /// on one of the box's planes of that axis counts as inside that slab.
    pub fn enters_box(&self, min: DVec3, max: DVec3, t_limit: f64) -> Option<f64> {
        self.box_interval(min, max, t_limit).map(|(enter, _)| enter)
    }

    /// The parameters `(enter, exit)` between which the ray is inside the box `[min, max]`,
    /// within `[0, t_limit]`, as for [`Self::enters_box`].
    pub fn box_interval(&self, min: DVec3, max: DVec3, t_limit: f64) -> Option<(f64, f64)> {
        let mut t_enter = 0.0_f64;
        let mut t_exit = t_limit;
        for axis in 0..3 {
            let (near, far) = slab_interval(
                min[axis],
                max[axis],
                self.origin[axis],
                self.inverse_direction[axis],
            );
            t_enter = t_enter.max(near);
            t_exit = t_exit.min(far);
        }
        (t_enter <= t_exit).then_some((t_enter, t_exit))
    }
}

/// The parameter interval in which a ray coordinate `origin + t / inverse` lies in
/// `[low, high]`. `inverse` is never -inf (zero directions are made +0 first); `0 * inf`
/// (origin on a plane of a parallel ray) means that plane does not bound the interval.
fn slab_interval(low: f64, high: f64, origin: f64, inverse: f64) -> (f64, f64) {
    let mut to_low = (low - origin) * inverse;
    let mut to_high = (high - origin) * inverse;
    if to_low.is_nan() {
        to_low = f64::NEG_INFINITY;
    }
    if to_high.is_nan() {
        to_high = f64::INFINITY;
    }
    (to_low.min(to_high), to_low.max(to_high))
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
    fn crossing_gives_parameter_and_weights() {
        let ray = ShearedRay::new(DVec3::new(0.25, 0.25, 2.0), DVec3::new(0.0, 0.0, -4.0));
        let crossing = ray.cross(&TRIANGLE).unwrap();
        assert!((crossing.t - 0.5).abs() < 1e-15);
        let expected = [0.5, 0.25, 0.25];
        for (got, want) in crossing.barycentric.iter().zip(expected) {
            assert!((got - want).abs() < 1e-15, "{:?}", crossing.barycentric);
        }
    }

    #[test]
    fn crossing_works_for_both_orientations_and_misses_outside() {
        let flipped = [TRIANGLE[0], TRIANGLE[2], TRIANGLE[1]];
        let ray = ShearedRay::new(DVec3::new(0.1, 0.2, -1.0), DVec3::Z);
        assert!(ray.cross(&TRIANGLE).is_some());
        assert!(ray.cross(&flipped).is_some());
        let outside = ShearedRay::new(DVec3::new(0.6, 0.6, -1.0), DVec3::Z);
        assert!(outside.cross(&TRIANGLE).is_none());
    }

    #[test]
    fn ray_through_shared_edge_hits_at_least_one_side() {
        let quad_a = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
        ];
        let quad_b = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ];
        for i in 0..1000 {
            let s = i as f64 / 999.0;
            let origin =
                DVec3::new(s * 0.3 + 0.1, s * 0.3 + 0.1, 1.0) + DVec3::new(0.37, 0.0, 0.0) * s;
            let target = DVec3::new(s, s, 0.0);
            let ray = ShearedRay::new(origin, target - origin);
            assert!(
                ray.cross(&quad_a).is_some() || ray.cross(&quad_b).is_some(),
                "lost ray {i}"
            );
        }
    }

    #[test]
    fn degenerate_triangles_give_no_crossing_and_no_nan() {
        let collinear = [DVec3::ZERO, DVec3::X, DVec3::X * 2.0];
        let point = [DVec3::ONE; 3];
        let ray = ShearedRay::new(DVec3::new(0.5, 0.0, -1.0), DVec3::Z);
        assert!(ray.cross(&collinear).is_none());
        let through_point = ShearedRay::new(DVec3::new(1.0, 1.0, -1.0), DVec3::Z);
        assert!(through_point.cross(&point).is_none());
    }

    #[test]
    fn box_entry_is_clipped_to_the_interval() {
        let ray = ShearedRay::new(DVec3::new(-2.0, 0.5, 0.5), DVec3::X);
        assert_eq!(ray.enters_box(DVec3::ZERO, DVec3::ONE, 10.0), Some(2.0));
        assert_eq!(ray.enters_box(DVec3::ZERO, DVec3::ONE, 1.0), None);
        for direction in [DVec3::X, DVec3::new(1.0, -0.0, 0.0)] {
            for y in [0.0, 1.0] {
                let on_plane = ShearedRay::new(DVec3::new(-2.0, y, 0.5), direction);
                assert_eq!(
                    on_plane.enters_box(DVec3::ZERO, DVec3::ONE, 10.0),
                    Some(2.0)
                );
            }
            let beside = ShearedRay::new(DVec3::new(-2.0, 1.5, 0.5), direction);
            assert_eq!(beside.enters_box(DVec3::ZERO, DVec3::ONE, 10.0), None);
        }
    }
}
