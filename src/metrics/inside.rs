//! Which points lie inside a closed surface (e.g. retargeted muscle vertices in a skin).

use crate::raycast::TriangleBvh;
use glam::DVec3;
use rayon::prelude::*;

/// For each point, whether it is inside `surface` ([`TriangleBvh::contains`], generalized
/// winding number); non-finite points are outside.
pub fn points_inside(points: &[DVec3], surface: &TriangleBvh) -> Vec<bool> {
    points
        .par_iter()
        .with_min_len(256)
        .map(|&p| surface.contains(p))
        .collect()
}

/// The share of `points` inside `surface`, in [0, 1]; 0 when there are no points.
pub fn inside_fraction(points: &[DVec3], surface: &TriangleBvh) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let inside = points_inside(points, surface)
        .iter()
        .filter(|&&is_inside| is_inside)
        .count();
    inside as f64 / points.len() as f64
}
