//! The winding-number field sampled at voxel centres, in a narrow band.
//!
//! Voxels whose centre lies within [`BAND_VOXELS`] voxels of a triangle get their own inside
//! test and their distance to the triangles. Every other voxel takes the inside answer of the
//! voxel at its even coordinates (within `sqrt(3)` voxels, so the segment between the two
//! cannot cross a triangle: both ends are farther from every triangle than half its length),
//! which costs an eighth of the queries off the band.

use super::grid::Grid;
use crate::raycast::Solid;
use rayon::prelude::*;

/// Half-width of the band, in voxels; must exceed `sqrt(3)` (see the module docs).
pub(crate) const BAND_VOXELS: f64 = 2.0;

/// Inside flags and capped distances to the triangles, one per voxel.
#[derive(Debug, Clone)]
pub(crate) struct Field {
    pub inside: Vec<bool>,
    /// Distance from the voxel centre to the nearest triangle, at most the band half-width.
    pub distance: Vec<f64>,
}

impl Field {
    /// Voxels whose centre is within half a voxel of a triangle.
    pub fn walls(&self, voxel: f64) -> Vec<bool> {
        self.distance.iter().map(|&d| d <= 0.5 * voxel).collect()
    }
}

/// Samples `solid` on `grid`.
pub(crate) fn sample_field(solid: &Solid, grid: &Grid) -> Field {
    let band_radius = BAND_VOXELS * grid.voxel;
    let band = band_voxels(solid, grid, band_radius);
    let mut inside = vec![false; grid.len()];
    let mut distance = vec![band_radius; grid.len()];
    let band_values: Vec<(bool, f64)> = band
        .par_iter()
        .with_min_len(64)
        .map(|&v| {
            let centre = grid.centre(v);
            let d = solid
                .bvh()
                .closest_point_within(centre, band_radius)
                .map_or(band_radius, |c| c.distance);
            (solid.contains(centre), d)
        })
        .collect();
    let mut in_band = vec![false; grid.len()];
    for (&v, &(is_inside, d)) in band.iter().zip(&band_values) {
        in_band[v] = true;
        inside[v] = is_inside;
        distance[v] = d;
    }
    let representative = |v: usize| {
        let [i, j, k] = grid.cell(v);
        grid.index([i & !1, j & !1, k & !1])
    };
    let mut coarse: Vec<usize> = (0..grid.len())
        .filter(|&v| !in_band[v])
        .map(representative)
        .filter(|&r| !in_band[r])
        .collect();
    coarse.dedup();
    coarse.sort_unstable();
    coarse.dedup();
    let coarse_inside: Vec<bool> = coarse
        .par_iter()
        .with_min_len(64)
        .map(|&r| solid.contains(grid.centre(r)))
        .collect();
    for (&r, &is_inside) in coarse.iter().zip(&coarse_inside) {
        inside[r] = is_inside;
    }
    for v in 0..grid.len() {
        if !in_band[v] {
            inside[v] = inside[representative(v)];
        }
    }
    Field { inside, distance }
}

/// Voxels whose centre may lie within `radius` of a triangle (box and plane tests), in order.
fn band_voxels(solid: &Solid, grid: &Grid, radius: f64) -> Vec<usize> {
    let bvh = solid.bvh();
    let mut marked = vec![false; grid.len()];
    for t in bvh.triangles() {
        let [a, b, c] = t.map(|v| bvh.positions()[v as usize]);
        let normal = (b - a).cross(c - a).normalize_or_zero();
        let lower = a.min(b).min(c) - radius;
        let upper = a.max(b).max(c) + radius;
        let [xs, ys, zs] = grid.cells_covering(lower, upper);
        for k in zs {
            for j in ys.clone() {
                for i in xs.clone() {
                    let v = grid.index([i, j, k]);
                    if !marked[v] && (grid.centre(v) - a).dot(normal).abs() <= radius {
                        marked[v] = true;
                    }
                }
            }
        }
    }
    (0..grid.len()).filter(|&v| marked[v]).collect()
}
