//! Boxes in f32 for the pruning tests of closest-point searches: a box test in f32 lanes
//! costs a few instructions where the f64 one costs a score, and half the memory.
//!
//! Coordinates are taken in a frame centred on the tree's box and scaled by its size, so they
//! stay in f32's range and precision; every box is widened by [`WIDENING`] of that size, more
//! than any rounding of a corner of the tree's box or of a query point near it. (The f64
//! boxes copied are already padded by a relative 1e-9 of the model's scale, which covers the
//! rounding of computed closest points; f32 rounding of a padded corner farther out eats a
//! fraction 2^-24 of that padding at most.) The gap between a
//! query and a box computed this way is then never more than the exact gap (up to a relative
//! rounding that [`CoarseFrame::exceeds`] allows for), so a box is only pruned when it is
//! truly beyond the bound: the searches stay exact.

use glam::{DVec3, Vec3A};

/// Widening of every coarse box, in units of the frame's size: 2^-20, against at most 2^-21
/// of rounding of a corner or a near query point in f32.
const WIDENING: f32 = 1.0 / (1u32 << 20) as f32;

/// Relative slack of [`CoarseFrame::exceeds`]: 2^-16, far above the relative rounding of a
/// coarse squared gap (a few times 2^-24).
const RELATIVE_SLACK: f64 = 1.0 / (1u32 << 16) as f64;

/// Coordinates beyond this (in units of the frame's size) are clamped, so that squared gaps
/// stay finite in f32; a clamped query point only lies nearer the boxes than it is.
const CLAMP: f64 = 1e18;

/// An axis-aligned box in frame coordinates, widened by [`WIDENING`].
#[derive(Debug, Clone, Copy)]
pub(super) struct CoarseBox {
    min: Vec3A,
    max: Vec3A,
}

/// The frame of one tree's coarse boxes.
#[derive(Debug, Clone, Copy)]
pub(super) struct CoarseFrame {
    origin: DVec3,
    inverse_size: f64,
    /// Squared size over (1 + [`RELATIVE_SLACK`]): turns a coarse squared gap into a lower
    /// bound of the exact one.
    squared_size_with_slack: f64,
}

impl CoarseFrame {
    /// The frame of a tree whose box is `min..max`.
    pub(super) fn of_box(min: DVec3, max: DVec3) -> CoarseFrame {
        let size = min.distance(max).max(f64::MIN_POSITIVE.sqrt());
        CoarseFrame {
            origin: (min + max) * 0.5,
            inverse_size: 1.0 / size,
            squared_size_with_slack: size * size / (1.0 + RELATIVE_SLACK),
        }
    }

    /// A query point in frame coordinates.
    #[inline(always)]
    pub(super) fn point(&self, p: DVec3) -> Vec3A {
        ((p - self.origin) * self.inverse_size)
            .clamp(DVec3::splat(-CLAMP), DVec3::splat(CLAMP))
            .as_vec3a()
    }

    /// The coarse box holding the box `min..max`.
    pub(super) fn box_of(&self, min: DVec3, max: DVec3) -> CoarseBox {
        CoarseBox {
            min: self.point(min) - Vec3A::splat(WIDENING),
            max: self.point(max) + Vec3A::splat(WIDENING),
        }
    }

    /// True only when the exact squared gap, of which `coarse_gap` is the coarse measure,
    /// is more than `bound`.
    #[inline(always)]
    pub(super) fn exceeds(&self, coarse_gap: f32, bound: f64) -> bool {
        f64::from(coarse_gap) * self.squared_size_with_slack > bound
    }
}

impl CoarseBox {
    /// Squared gap, in frame units, between this box and the box `lower..upper` (a point is
    /// the box `p..p`), 0 when they overlap.
    #[inline(always)]
    pub(super) fn gap_squared(&self, lower: Vec3A, upper: Vec3A) -> f32 {
        (self.min - upper)
            .max(lower - self.max)
            .max(Vec3A::ZERO)
            .length_squared()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::SplitMix64;

    /// The exact squared gap between the box `min..max` and the point `p`.
    fn exact_gap(min: DVec3, max: DVec3, p: DVec3) -> f64 {
        (min - p).max(p - max).max(DVec3::ZERO).length_squared()
    }

    /// Boxes in a model far from the origin (rounding in f32 is largest there) and query
    /// points around them: inside, just outside a face (1e-9 of the size, far below f32's
    /// resolution), nearby and very far away.
    fn cases() -> Vec<(DVec3, DVec3, DVec3)> {
        let mut random = SplitMix64::new(17);
        let mut unit = || DVec3::new(random.next_unit(), random.next_unit(), random.next_unit());
        let (model_min, model_size) = (DVec3::new(1234.5, -987.25, 50.0), 3.7);
        let mut cases = Vec::new();
        for i in 0..20_000 {
            let corner = model_min + unit() * model_size;
            let max = corner + unit() * model_size * 0.05;
            let outside = [1e-9, 1e-6, 0.01, 1.0, 1e6, 1e20][i % 6] * model_size;
            let mut p = corner + (max - corner) * unit();
            match i % 4 {
                0 => {}
                1 => p.x = max.x + outside,
                2 => p.y = corner.y - outside,
                _ => p = max + unit() * outside,
            }
            cases.push((corner, max, p));
        }
        cases
    }

    fn model_frame() -> CoarseFrame {
        let min = DVec3::new(1234.5, -987.25, 50.0);
        CoarseFrame::of_box(min, min + DVec3::splat(3.7 * 1.05))
    }

    #[test]
    fn a_coarse_box_never_prunes_what_the_exact_test_keeps() {
        let frame = model_frame();
        for (min, max, p) in cases() {
            let q = frame.point(p);
            let coarse = frame.box_of(min, max).gap_squared(q, q);
            let exact = exact_gap(min, max, p);
            assert!(
                !frame.exceeds(coarse, exact),
                "{min} {max} {p}: {coarse} vs {exact}"
            );
        }
    }

    #[test]
    fn a_coarse_box_prunes_what_is_clearly_beyond_the_bound() {
        let frame = model_frame();
        let mut pruned = 0;
        let mut far = 0;
        for (min, max, p) in cases() {
            let exact = exact_gap(min, max, p);
            // Gaps up to 1e9 units, far inside the clamp (1e18 model sizes).
            if exact > 1e-4 && exact < 1e18 {
                far += 1;
                let q = frame.point(p);
                pruned += usize::from(
                    frame.exceeds(frame.box_of(min, max).gap_squared(q, q), exact * 0.999),
                );
            }
        }
        assert!(far > 5_000);
        assert_eq!(pruned, far);
    }

    #[test]
    fn points_beyond_f32_range_are_clamped_to_finite_coordinates() {
        let frame = model_frame();
        let q = frame.point(DVec3::new(1e300, -1e300, 0.0));
        assert!(q.is_finite());
        let gap = frame.box_of(DVec3::ZERO, DVec3::ONE).gap_squared(q, q);
        assert!(gap.is_finite() && gap > 0.0);
    }
}
