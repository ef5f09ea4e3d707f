//! The winding-number field sampled at voxel centres.
//!
//! The winding number changes only across a triangle or near an open edge (the rim of an
//! open part or a hole, [`Solid::open_edges`]). So the segments between neighbouring voxel
//! centres that a triangle crosses are found first, by rasterizing each triangle along the
//! three axes (conservatively: a triangle within [`CROSSING_TOLERANCE`] of a segment
//! blocks it), and the voxels are grouped into pieces joined through segments that cross
//! nothing, leaving out the voxels within [`RIM_VOXELS`] of an open edge. Each rim voxel
//! gets its own inside test, each piece one test at its first voxel: for parts that are all
//! closed, the exact winding number is the same integer over a piece, so this answers as a
//! test per voxel would. A piece joined (through a segment that crosses nothing) to a rim
//! voxel with the other answer is one the number changes across (a hole wider than the rim
//! band); its voxels are tested one by one instead: those within [`BAND_VOXELS`] of a
//! triangle each, the others taking the answer of the voxel at their even coordinates
//! (within `sqrt(3)` voxels, so the segment between the two cannot cross a triangle).
//!
//! Distances to the triangles are measured where they are needed: for the walls (voxels
//! within half a voxel of a triangle) and, once the ball is known, on its boundary.

use super::grid::{Grid, FACE_OFFSETS};
use crate::raycast::Solid;
use glam::{DVec2, DVec3};
use rayon::prelude::*;
use std::collections::VecDeque;

/// Half-width of the distance band, in voxels; must exceed `sqrt(3)` (see the module docs).
pub(crate) const BAND_VOXELS: f64 = 2.0;
/// Voxels whose centre is within this many voxels of an open edge are tested one by one.
const RIM_VOXELS: f64 = 2.0;
/// A triangle this close (in voxels) to a segment between voxel centres blocks it.
const CROSSING_TOLERANCE: f64 = 1e-4;

/// Inside flags and walls, one per voxel.
#[derive(Debug, Clone)]
pub(crate) struct Field {
    pub inside: Vec<bool>,
    /// Voxels whose centre is within half a voxel of a triangle.
    pub walls: Vec<bool>,
}

/// Samples `solid` on `grid`.
pub(crate) fn sample_field(solid: &Solid, grid: &Grid) -> Field {
    let wall_radius = 0.5 * grid.voxel;
    let near = band_voxels(solid, grid, wall_radius);
    let near_walls: Vec<bool> = near
        .par_iter()
        .with_min_len(64)
        .map(|&v| {
            solid
                .bvh()
                .closest_point_within(grid.centre(v), wall_radius)
                .is_some_and(|c| c.distance <= wall_radius)
        })
        .collect();
    let mut walls = vec![false; grid.len()];
    near.iter()
        .zip(&near_walls)
        .for_each(|(&v, &w)| walls[v] = w);
    let blocked = crossed_segments(solid, grid);
    let rim = rim_voxels(solid, grid, RIM_VOXELS * grid.voxel);
    let pieces = Pieces::of(grid, &blocked, &rim);
    let mut known = vec![None; grid.len()];
    let contacts = pieces.contacts(grid, &blocked, &rim);
    let mut first_tests: Vec<usize> = (0..grid.len())
        .filter(|&v| rim[v])
        .chain(pieces.first.iter().copied())
        .chain(contacts.iter().copied())
        .collect();
    first_tests.sort_unstable();
    first_tests.dedup();
    test_voxels(solid, grid, &first_tests, &mut known);
    let piece_inside: Vec<bool> = pieces
        .first
        .iter()
        .map(|&v| known[v] == Some(true))
        .collect();
    let mut changing = vec![false; pieces.first.len()];
    for &v in &contacts {
        let piece = pieces.label[v] as usize;
        changing[piece] |= known[v] != Some(piece_inside[piece]);
    }
    let in_changing = |v: usize| !rim[v] && changing[pieces.label[v] as usize];
    if changing.contains(&true) {
        let mut in_band = vec![false; grid.len()];
        for v in band_voxels(solid, grid, BAND_VOXELS * grid.voxel) {
            in_band[v] = true;
        }
        let mut one_by_one: Vec<usize> = (0..grid.len())
            .filter(|&v| in_changing(v))
            .map(|v| if in_band[v] { v } else { even_voxel(grid, v) })
            .filter(|&v| known[v].is_none())
            .collect();
        one_by_one.sort_unstable();
        one_by_one.dedup();
        test_voxels(solid, grid, &one_by_one, &mut known);
    }
    let inside = (0..grid.len())
        .map(|v| {
            if rim[v] {
                known[v] == Some(true)
            } else if in_changing(v) {
                known[v].or(known[even_voxel(grid, v)]) == Some(true)
            } else {
                piece_inside[pieces.label[v] as usize]
            }
        })
        .collect();
    Field { inside, walls }
}

/// Distance from each voxel centre on either side of the boundary of `ball` to the nearest
/// triangle, capped at [`BAND_VOXELS`] voxels (the cap everywhere else).
pub(crate) fn boundary_distances(solid: &Solid, grid: &Grid, ball: &[bool]) -> Vec<f64> {
    let cap = BAND_VOXELS * grid.voxel;
    let boundary: Vec<usize> = (0..grid.len())
        .filter(|&v| {
            let cell = grid.cell(v);
            FACE_OFFSETS
                .iter()
                .any(|o| grid.offset(cell, *o).is_none_or(|n| ball[n] != ball[v]))
        })
        .collect();
    let near: Vec<f64> = boundary
        .par_iter()
        .with_min_len(64)
        .map(|&v| {
            solid
                .bvh()
                .closest_point_within(grid.centre(v), cap)
                .map_or(cap, |c| c.distance.min(cap))
        })
        .collect();
    let mut distance = vec![cap; grid.len()];
    boundary
        .iter()
        .zip(&near)
        .for_each(|(&v, &d)| distance[v] = d);
    distance
}

/// Inside tests of `voxels` (in parallel), written into `known` by index.
fn test_voxels(solid: &Solid, grid: &Grid, voxels: &[usize], known: &mut [Option<bool>]) {
    let answers: Vec<bool> = voxels
        .par_iter()
        .with_min_len(64)
        .map(|&v| solid.contains(grid.centre(v)))
        .collect();
    voxels
        .iter()
        .zip(answers)
        .for_each(|(&v, a)| known[v] = Some(a));
}

/// The voxel at the even coordinates at or below those of `v`.
fn even_voxel(grid: &Grid, v: usize) -> usize {
    let [i, j, k] = grid.cell(v);
    grid.index([i & !1, j & !1, k & !1])
}

/// Bit `axis` of voxel `v`: a triangle crosses the segment from `v`'s centre to the centre
/// of its neighbour one step up along `axis`.
fn crossed_segments(solid: &Solid, grid: &Grid) -> Vec<u8> {
    let bvh = solid.bvh();
    let mut blocked = vec![0u8; grid.len()];
    for t in bvh.triangles() {
        let corners = t.map(|v| bvh.positions()[v as usize]);
        for axis in 0..3 {
            block_crossings(grid, &corners, axis, &mut blocked);
        }
    }
    blocked
}

/// Marks the segments along `axis` that triangle `corners` crosses or comes within the
/// tolerance of.
fn block_crossings(grid: &Grid, corners: &[DVec3; 3], axis: usize, blocked: &mut [u8]) {
    let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
    let eps = CROSSING_TOLERANCE * grid.voxel;
    let flat = corners.map(|p| DVec2::new(p[b], p[c]));
    let lower = flat[0].min(flat[1]).min(flat[2]) - eps;
    let upper = flat[0].max(flat[1]).max(flat[2]) + eps;
    let along: Vec<f64> = corners.iter().map(|p| p[axis]).collect();
    let (low_a, high_a) = (
        along.iter().copied().fold(f64::INFINITY, f64::min),
        along.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    let normal = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
    let steep = normal[axis].abs() > 1e-9 * normal.length();
    let centres = |axis: usize, low: f64, high: f64| {
        let to = |x: f64| (x - grid.origin[axis]) / grid.voxel - 0.5;
        let first = to(low).ceil().max(0.0) as i64;
        let last = (to(high).floor() as i64).min(grid.dims[axis] as i64 - 1);
        first..=last
    };
    for k in centres(c, lower.y, upper.y) {
        for j in centres(b, lower.x, upper.x) {
            let mut cell = [0usize; 3];
            cell[b] = j as usize;
            cell[c] = k as usize;
            let centre = grid.centre(grid.index(cell));
            let q = DVec2::new(centre[b], centre[c]);
            if !covers(&flat, q, eps) {
                continue;
            }
            let (low, high) = if steep {
                let offset = normal[b] * (q.x - flat[0].x) + normal[c] * (q.y - flat[0].y);
                let hit = (corners[0][axis] - offset / normal[axis]).clamp(low_a, high_a);
                (hit - eps, hit + eps)
            } else {
                (low_a - eps, high_a + eps)
            };
            let to = |x: f64| (x - grid.origin[axis]) / grid.voxel;
            let first = (to(low) - 1.5).ceil().max(0.0) as i64;
            let last = ((to(high) - 0.5).floor() as i64).min(grid.dims[axis] as i64 - 2);
            for i in first..=last {
                cell[axis] = i as usize;
                blocked[grid.index(cell)] |= 1 << axis;
            }
        }
    }
}

/// True when `q` lies in the triangle `flat` or within `eps` of it.
fn covers(flat: &[DVec2; 3], q: DVec2, eps: f64) -> bool {
    let side = |k: usize| (flat[(k + 1) % 3] - flat[k]).perp_dot(q - flat[k]);
    let sides = [side(0), side(1), side(2)];
    if sides.iter().all(|&s| s >= 0.0) || sides.iter().all(|&s| s <= 0.0) {
        return true;
    }
    (0..3).any(|k| {
        let (a, b) = (flat[k], flat[(k + 1) % 3]);
        let ab = b - a;
        let t = if ab.length_squared() > 0.0 {
            ((q - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        q.distance(a + ab * t) <= eps
    })
}

/// Voxels whose centre is within `radius` of an open edge of `solid`.
fn rim_voxels(solid: &Solid, grid: &Grid, radius: f64) -> Vec<bool> {
    let mut rim = vec![false; grid.len()];
    for &[a, b] in solid.open_edges() {
        let [xs, ys, zs] = grid.cells_covering(a.min(b) - radius, a.max(b) + radius);
        for k in zs {
            for j in ys.clone() {
                for i in xs.clone() {
                    let v = grid.index([i, j, k]);
                    if !rim[v] && segment_distance(grid.centre(v), a, b) <= radius {
                        rim[v] = true;
                    }
                }
            }
        }
    }
    rim
}

fn segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * t)
}

/// The pieces of the voxels off the rim joined face to face through segments no triangle
/// crosses.
struct Pieces {
    /// Piece of each voxel off the rim (`u32::MAX` on it).
    label: Vec<u32>,
    /// First voxel of each piece, in increasing order.
    first: Vec<usize>,
}

/// The face neighbour of `v` at `offset` and whether the segment to it is crossed.
fn step(grid: &Grid, blocked: &[u8], v: usize, offset: &[i64; 3]) -> Option<(usize, bool)> {
    let n = grid.offset(grid.cell(v), *offset)?;
    let axis = offset.iter().position(|&o| o != 0)?;
    let lower = if offset[axis] > 0 { v } else { n };
    Some((n, blocked[lower] & (1 << axis) != 0))
}

impl Pieces {
    fn of(grid: &Grid, blocked: &[u8], rim: &[bool]) -> Pieces {
        let mut label = vec![u32::MAX; grid.len()];
        let mut first = Vec::new();
        let mut queue = VecDeque::new();
        for start in 0..grid.len() {
            if rim[start] || label[start] != u32::MAX {
                continue;
            }
            let id = first.len() as u32;
            first.push(start);
            label[start] = id;
            queue.push_back(start);
            while let Some(v) = queue.pop_front() {
                for offset in &FACE_OFFSETS {
                    if let Some((n, false)) = step(grid, blocked, v, offset) {
                        if !rim[n] && label[n] == u32::MAX {
                            label[n] = id;
                            queue.push_back(n);
                        }
                    }
                }
            }
        }
        Pieces { label, first }
    }

    /// Voxels off the rim joined to a rim voxel through a segment no triangle crosses, in
    /// increasing order: where the winding number may change within a piece.
    fn contacts(&self, grid: &Grid, blocked: &[u8], rim: &[bool]) -> Vec<usize> {
        (0..grid.len())
            .filter(|&v| {
                !rim[v]
                    && FACE_OFFSETS.iter().any(|offset| {
                        matches!(step(grid, blocked, v, offset), Some((n, false)) if rim[n])
                    })
            })
            .collect()
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::envelope::test_characters::{robot, sample_rig, skin_shells, Soup};

    /// Voxels where the field's answer differs from an inside test of the voxel's own centre.
    fn disagreements(soup: &Soup, voxels_per_height: f64) -> (usize, usize) {
        let solid = Solid::new(&soup.positions, &soup.triangles).unwrap();
        let (lower, upper) = crate::mesh::bounds(soup.positions.iter().copied());
        let grid = Grid::around(
            lower,
            upper,
            (upper - lower).max_element() / voxels_per_height,
        );
        let field = sample_field(&solid, &grid);
        let differ = (0..grid.len())
            .filter(|&v| field.inside[v] != solid.contains(grid.centre(v)))
            .count();
        (differ, grid.len())
    }

    #[test]
    fn pieces_answer_as_a_test_of_every_voxel_would_for_closed_parts() {
        let (differ, voxels) = disagreements(&robot(&sample_rig("template")), 60.0);
        assert_eq!(differ, 0, "{differ} of {voxels} voxels");
    }

    #[test]
    fn pieces_and_rims_answer_as_a_test_of_every_voxel_would_for_open_shells() {
        let (differ, voxels) = disagreements(&skin_shells(20), 60.0);
        assert_eq!(differ, 0, "{differ} of {voxels} voxels");
    }

    #[test]
    fn the_field_is_the_same_on_one_and_two_threads() {
        let soup = skin_shells(20);
        let solid = Solid::new(&soup.positions, &soup.triangles).unwrap();
        let (lower, upper) = crate::mesh::bounds(soup.positions.iter().copied());
        let grid = Grid::around(lower, upper, (upper - lower).max_element() / 80.0);
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| sample_field(&solid, &grid))
        };
        let (one, two) = (on(1), on(2));
        assert_eq!(one.inside, two.inside);
        assert_eq!(one.walls, two.walls);
    }
}
