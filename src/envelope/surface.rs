//! The boundary of a voxel ball as a closed manifold triangle surface: one quad per face
//! between a ball voxel and an outside voxel (the combinatorics of surface nets, Gibson
//! 1998), made manifold the way 6-connected objects ask for — where four quads meet at a
//! lattice edge, each voxel's two quads are joined, so voxels touching only along an edge
//! stay apart — and one vertex per fan of quads around each lattice point. Each vertex is
//! then placed as in surface nets: at the mean of the points where the signed distance
//! crosses zero on the voxel-centre segments its quads stand on.

use super::grid::Grid;
use glam::DVec3;
use std::collections::HashMap;

/// A closed triangle surface, counter-clockwise seen from outside.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Surface {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
}

/// A quad: the face of `voxel` towards `direction` (axis 0..3, positive or not).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct Face {
    voxel: usize,
    axis: usize,
    positive: bool,
}

/// The boundary surface of `ball`; `distance` gives each voxel's distance to the parts (no
/// sign), floored at `floor` so a crossing never sits exactly on a voxel centre.
pub(crate) fn ball_surface(grid: &Grid, ball: &[bool], distance: &[f64], floor: f64) -> Surface {
    let faces = boundary_faces(grid, ball);
    let index: HashMap<Face, usize> = faces.iter().enumerate().map(|(i, f)| (*f, i)).collect();
    let corners: Vec<[usize; 4]> = faces.iter().map(|f| face_corners(grid, f)).collect();
    let mut slots = UnionFind::new(4 * faces.len());
    // Edges where two voxels of the ball touch along a lattice edge only: each voxel's pair
    // of quads gets its own vertex on the edge, so the two pairs never share an edge.
    let mut splits: HashMap<(usize, usize, usize), u32> = HashMap::new();
    let mut split_of_edge = vec![None; 4 * faces.len()];
    for (q, face) in faces.iter().enumerate() {
        for k in 0..4 {
            let (partner_face, diagonal) = partner_across(grid, ball, face, k);
            let partner = index[&partner_face];
            let (p, r) = (corners[q][k], corners[q][(k + 1) % 4]);
            for lattice_point in [p, r] {
                let mine = 4 * q + corners[q].iter().position(|&c| c == lattice_point).unwrap();
                let theirs = 4 * partner
                    + corners[partner]
                        .iter()
                        .position(|&c| c == lattice_point)
                        .unwrap();
                slots.union(mine, theirs);
            }
            if diagonal {
                let next = splits.len() as u32;
                split_of_edge[4 * q + k] = Some(
                    *splits
                        .entry((q.min(partner), p.min(r), p.max(r)))
                        .or_insert(next),
                );
            }
        }
    }
    let mut vertex_of_root = HashMap::new();
    let mut sums: Vec<(DVec3, f64)> = Vec::new();
    let mut slot_vertex = vec![0u32; 4 * faces.len()];
    for (slot, vertex) in slot_vertex.iter_mut().enumerate() {
        let root = slots.find(slot);
        *vertex = *vertex_of_root.entry(root).or_insert_with(|| {
            sums.push((DVec3::ZERO, 0.0));
            sums.len() as u32 - 1
        });
        let crossing = zero_crossing(grid, &faces[slot / 4], distance, floor);
        let sum = &mut sums[*vertex as usize];
        sum.0 += crossing;
        sum.1 += 1.0;
    }
    let mut positions: Vec<DVec3> = sums.iter().map(|(sum, n)| *sum / *n).collect();
    let split_base = positions.len() as u32;
    positions.resize(positions.len() + splits.len(), DVec3::ZERO);
    let mut triangles = Vec::with_capacity(2 * faces.len());
    for q in 0..faces.len() {
        let corner = |k: usize| slot_vertex[4 * q + k];
        if (0..4).all(|k| split_of_edge[4 * q + k].is_none()) {
            let [a, b, c, d] = [0, 1, 2, 3].map(corner);
            triangles.extend([[a, b, c], [a, c, d]]);
            continue;
        }
        let mut polygon = Vec::with_capacity(8);
        for k in 0..4 {
            polygon.push(corner(k));
            if let Some(split) = split_of_edge[4 * q + k] {
                let (a, b) = (
                    positions[corner(k) as usize],
                    positions[corner((k + 1) % 4) as usize],
                );
                // Pulled towards the voxel the pair belongs to, so the two pairs' vertices differ.
                positions[(split_base + split) as usize] =
                    (0.5 * (a + b)).lerp(grid.centre(faces[q].voxel), 0.25);
                polygon.push(split_base + split);
            }
        }
        let centre = polygon
            .iter()
            .map(|&v| positions[v as usize])
            .sum::<DVec3>()
            / polygon.len() as f64;
        positions.push(centre);
        let hub = positions.len() as u32 - 1;
        for i in 0..polygon.len() {
            triangles.push([hub, polygon[i], polygon[(i + 1) % polygon.len()]]);
        }
    }
    Surface {
        positions,
        triangles,
    }
}

/// Every face between a ball voxel and a voxel outside the ball, in voxel then face order.
fn boundary_faces(grid: &Grid, ball: &[bool]) -> Vec<Face> {
    let mut faces = Vec::new();
    for voxel in (0..grid.len()).filter(|&v| ball[v]) {
        let cell = grid.cell(voxel);
        for axis in 0..3 {
            for positive in [false, true] {
                let mut step = [0i64; 3];
                step[axis] = if positive { 1 } else { -1 };
                if !grid.offset(cell, step).is_some_and(|n| ball[n]) {
                    faces.push(Face {
                        voxel,
                        axis,
                        positive,
                    });
                }
            }
        }
    }
    faces
}

/// The in-plane offsets of the four corners of a face, counter-clockwise seen from outside:
/// `(b, c)` steps along the next two axes after the face's axis.
fn corner_steps(positive: bool) -> [[usize; 2]; 4] {
    if positive {
        [[0, 0], [1, 0], [1, 1], [0, 1]]
    } else {
        [[0, 0], [0, 1], [1, 1], [1, 0]]
    }
}

/// Lattice points of the four corners of `face`.
fn face_corners(grid: &Grid, face: &Face) -> [usize; 4] {
    let cell = grid.cell(face.voxel);
    let (b, c) = ((face.axis + 1) % 3, (face.axis + 2) % 3);
    corner_steps(face.positive).map(|[sb, sc]| {
        let mut point = cell;
        point[face.axis] += usize::from(face.positive);
        point[b] += sb;
        point[c] += sc;
        grid.corner_index(point)
    })
}

/// The quad joined to `face` across its edge `k` (corner `k` to `k + 1`), and whether the
/// edge is one where two ball voxels touch only along it (four quads meet there).
fn partner_across(grid: &Grid, ball: &[bool], face: &Face, k: usize) -> (Face, bool) {
    let steps = corner_steps(face.positive);
    let (from, to) = (steps[k], steps[(k + 1) % 4]);
    // The edge runs along b when its c step is constant, and lies on the side of that step.
    let (b, c) = ((face.axis + 1) % 3, (face.axis + 2) % 3);
    let (side_axis, side_positive) = if from[1] == to[1] {
        (c, from[1] == 1)
    } else {
        (b, from[0] == 1)
    };
    let cell = grid.cell(face.voxel);
    let step = |axis: usize, positive: bool| {
        let mut s = [0i64; 3];
        s[axis] = if positive { 1 } else { -1 };
        s
    };
    let in_ball = |v: Option<usize>| v.is_some_and(|v| ball[v]);
    let side = grid.offset(cell, step(side_axis, side_positive));
    let beyond = |v: usize| grid.offset(grid.cell(v), step(face.axis, face.positive));
    let Some(side) = side.filter(|&v| ball[v]) else {
        let diagonal = side.and_then(beyond).or_else(|| {
            let outer = grid.offset(cell, step(face.axis, face.positive))?;
            grid.offset(grid.cell(outer), step(side_axis, side_positive))
        });
        let face = Face {
            voxel: face.voxel,
            axis: side_axis,
            positive: side_positive,
        };
        return (face, in_ball(diagonal));
    };
    let diagonal = beyond(side);
    let partner = match diagonal {
        Some(d) if ball[d] => Face {
            voxel: d,
            axis: side_axis,
            positive: !side_positive,
        },
        _ => Face {
            voxel: side,
            axis: face.axis,
            positive: face.positive,
        },
    };
    (partner, false)
}

/// Where the signed distance (negative in the ball voxel) crosses zero between the centres
/// of the two voxels `face` separates.
fn zero_crossing(grid: &Grid, face: &Face, distance: &[f64], floor: f64) -> DVec3 {
    let inner = grid.centre(face.voxel);
    let mut outer = inner;
    outer[face.axis] += if face.positive {
        grid.voxel
    } else {
        -grid.voxel
    };
    let cell = grid.cell(face.voxel);
    let mut step = [0i64; 3];
    step[face.axis] = if face.positive { 1 } else { -1 };
    let inside = distance[face.voxel].max(floor);
    let outside = grid
        .offset(cell, step)
        .map_or(grid.voxel, |n| distance[n])
        .max(floor);
    inner + (outer - inner) * (inside / (inside + outside))
}

/// Disjoint sets over `0..n` with path halving; roots are the smallest index of their set.
struct UnionFind(Vec<usize>);

impl UnionFind {
    fn new(n: usize) -> UnionFind {
        UnionFind((0..n).collect())
    }

    fn find(&mut self, mut x: usize) -> usize {
        while self.0[x] != x {
            self.0[x] = self.0[self.0[x]];
            x = self.0[x];
        }
        x
    }

    fn union(&mut self, a: usize, b: usize) {
        let (a, b) = (self.find(a), self.find(b));
        let (low, high) = (a.min(b), a.max(b));
        self.0[high] = low;
    }
}
