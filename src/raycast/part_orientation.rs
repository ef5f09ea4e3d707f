//! The parts of a triangle soup and their orientation, fixed before winding numbers are
//! summed over it (Barill et al. 2018 assume "a consistently oriented soup").
//!
//! A part is a set of triangles joined through shared edges, after vertices at the same
//! position are welded (so unwelded seams do not split a part). Inside a part, triangles are
//! turned to agree with their neighbours across every edge shared by exactly two of them
//! (breadth first from the part's first triangle; a non-orientable part keeps the first
//! choice made). Then each part is turned so that the volume it spans about its centroid is
//! positive: outward for a closed part, the convex side out for an open one.

use glam::DVec3;
use std::collections::{HashMap, VecDeque};

/// A soup's triangles after [`orient_parts`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct OrientedParts {
    /// The input triangles, some with two corners swapped, in input order.
    pub triangles: Vec<[u32; 3]>,
    /// Part of each triangle, numbered by first triangle.
    pub part_of_triangle: Vec<u32>,
    /// Signed volume each part spans about its centroid, after orienting (>= 0).
    pub part_volumes: Vec<f64>,
    /// How many triangles were turned.
    pub turned_triangles: usize,
    /// Edges of the oriented triangles that do not cancel out (after welding, as many
    /// triangles run along them one way as the other): the rims of open parts and holes.
    /// Only near these does the winding number change without crossing a triangle.
    /// Corner indices into the positions, in increasing order.
    pub open_edges: Vec<[u32; 2]>,
}

/// Orients every part of the soup `triangles` (corner indices into `positions`, which must
/// be in range; checked by the caller).
pub(crate) fn orient_parts(positions: &[DVec3], triangles: &[[u32; 3]]) -> OrientedParts {
    let welded = weld_by_position(positions);
    let corners: Vec<[u32; 3]> = triangles
        .iter()
        .map(|t| t.map(|v| welded[v as usize]))
        .collect();
    let neighbours = edge_neighbours(&corners);
    let (part_of_triangle, mut turned) = propagate_orientation(&corners, &neighbours);
    let part_count = part_of_triangle.iter().map(|&p| p as usize + 1).max();
    let volumes = part_volumes(
        positions,
        triangles,
        &part_of_triangle,
        &turned,
        part_count.unwrap_or(0),
    );
    for (triangle, &part) in part_of_triangle.iter().enumerate() {
        if volumes[part as usize] < 0.0 {
            turned[triangle] = !turned[triangle];
        }
    }
    let oriented: Vec<[u32; 3]> = triangles
        .iter()
        .zip(&turned)
        .map(|(&[a, b, c], &turn)| if turn { [a, c, b] } else { [a, b, c] })
        .collect();
    OrientedParts {
        open_edges: open_edges(&oriented, &welded),
        triangles: oriented,
        part_of_triangle,
        part_volumes: volumes.iter().map(|v| v.abs()).collect(),
        turned_triangles: turned.iter().filter(|&&t| t).count(),
    }
}

/// Welded edges of `triangles` whose directed uses do not sum to zero, as welded indices.
fn open_edges(triangles: &[[u32; 3]], welded: &[u32]) -> Vec<[u32; 2]> {
    let mut net: HashMap<[u32; 2], i64> = HashMap::new();
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (welded[t[k] as usize], welded[t[(k + 1) % 3] as usize]);
            if a != b {
                *net.entry([a.min(b), a.max(b)]).or_insert(0) += if a < b { 1 } else { -1 };
            }
        }
    }
    let mut open: Vec<[u32; 2]> = net
        .into_iter()
        .filter(|&(_, n)| n != 0)
        .map(|(e, _)| e)
        .collect();
    open.sort_unstable();
    open
}

/// For each vertex, the first vertex at exactly the same position (-0.0 and 0.0 agree).
fn weld_by_position(positions: &[DVec3]) -> Vec<u32> {
    let mut first: HashMap<[u64; 3], u32> = HashMap::with_capacity(positions.len());
    positions
        .iter()
        .enumerate()
        .map(|(index, p)| {
            let key = (*p + DVec3::ZERO).to_array().map(f64::to_bits);
            *first.entry(key).or_insert(index as u32)
        })
        .collect()
}

/// An edge of triangle `triangle` from corner `from` to corner `to` (welded indices).
#[derive(Debug, Clone, Copy)]
struct HalfEdge {
    from: u32,
    to: u32,
    triangle: u32,
}

/// For each triangle, its neighbours across shared edges: (neighbour, same_direction),
/// where `same_direction` says both run the edge the same way (so one must be turned), and
/// whether the edge is shared by exactly two triangles (only those carry orientation).
fn edge_neighbours(corners: &[[u32; 3]]) -> Vec<Vec<(u32, bool, bool)>> {
    let mut edges: Vec<HalfEdge> = corners
        .iter()
        .enumerate()
        .flat_map(|(triangle, &[a, b, c])| {
            [(a, b), (b, c), (c, a)].map(|(from, to)| HalfEdge {
                from,
                to,
                triangle: triangle as u32,
            })
        })
        .filter(|e| e.from != e.to)
        .collect();
    let key = |e: &HalfEdge| (e.from.min(e.to), e.from.max(e.to));
    edges.sort_by_key(|e| (key(e), e.triangle));
    let mut neighbours = vec![Vec::new(); corners.len()];
    for group in edges.chunk_by(|a, b| key(a) == key(b)) {
        let manifold = group.len() == 2;
        for a in group {
            for b in group.iter().filter(|b| b.triangle != a.triangle) {
                neighbours[a.triangle as usize].push((b.triangle, a.from == b.from, manifold));
            }
        }
    }
    neighbours
}

/// Parts (by shared edges) and which triangles to turn so each part agrees with its first
/// triangle across its two-triangle edges.
fn propagate_orientation(
    corners: &[[u32; 3]],
    neighbours: &[Vec<(u32, bool, bool)>],
) -> (Vec<u32>, Vec<bool>) {
    let mut part = vec![u32::MAX; corners.len()];
    let mut turned = vec![false; corners.len()];
    let mut oriented = vec![false; corners.len()];
    let mut parts = 0;
    let mut queue = VecDeque::new();
    for start in 0..corners.len() {
        if part[start] != u32::MAX {
            continue;
        }
        part[start] = parts;
        oriented[start] = true;
        queue.push_back(start);
        while let Some(t) = queue.pop_front() {
            // A triangle reached only through non-manifold edges starts its own orientation.
            oriented[t] = true;
            for &(n, same_direction, manifold) in &neighbours[t] {
                let n = n as usize;
                if manifold && !oriented[n] {
                    oriented[n] = true;
                    turned[n] = turned[t] ^ same_direction;
                }
                if part[n] == u32::MAX {
                    part[n] = parts;
                    queue.push_back(n);
                }
            }
        }
        parts += 1;
    }
    (part, turned)
}

/// Signed volume of each part about its vertex centroid, with `turned` applied.
fn part_volumes(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    part_of_triangle: &[u32],
    turned: &[bool],
    part_count: usize,
) -> Vec<f64> {
    let mut sums = vec![(DVec3::ZERO, 0.0); part_count];
    for (triangle, &part) in triangles.iter().zip(part_of_triangle) {
        let entry = &mut sums[part as usize];
        entry.0 += triangle
            .iter()
            .map(|&v| positions[v as usize])
            .sum::<DVec3>();
        entry.1 += 3.0;
    }
    let centroids: Vec<DVec3> = sums.iter().map(|(sum, n)| *sum / *n).collect();
    let mut volumes = vec![0.0; part_count];
    for (index, (triangle, &part)) in triangles.iter().zip(part_of_triangle).enumerate() {
        let c = centroids[part as usize];
        let [a, b, d] = triangle.map(|v| positions[v as usize] - c);
        let volume = a.dot(b.cross(d)) / 6.0;
        volumes[part as usize] += if turned[index] { -volume } else { volume };
    }
    volumes
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_meshes::{icosphere, unit_cube};

    #[test]
    fn a_closed_part_turned_inside_out_is_turned_back() {
        let cube = unit_cube();
        let reversed: Vec<[u32; 3]> = cube.triangles.iter().map(|&[a, b, c]| [a, c, b]).collect();
        let oriented = orient_parts(&cube.positions, &reversed);
        assert_eq!(oriented.triangles, cube.triangles);
        assert_eq!(oriented.turned_triangles, 12);
        assert!((oriented.part_volumes[0] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn triangles_turned_at_random_agree_with_their_part_again() {
        let sphere = icosphere(2);
        let scrambled: Vec<[u32; 3]> = sphere
            .triangles
            .iter()
            .enumerate()
            .map(|(i, &[a, b, c])| if i % 3 == 1 { [b, a, c] } else { [a, b, c] })
            .collect();
        let oriented = orient_parts(&sphere.positions, &scrambled);
        let same_orientation =
            |t: [u32; 3], u: [u32; 3]| (0..3).any(|k| [t[k], t[(k + 1) % 3], t[(k + 2) % 3]] == u);
        assert!(oriented
            .triangles
            .iter()
            .zip(&sphere.triangles)
            .all(|(&t, &u)| same_orientation(t, u)));
    }

    #[test]
    fn unwelded_copies_of_a_vertex_join_one_part_and_separate_pieces_are_parts() {
        let cube = unit_cube();
        let mut positions = cube.positions.clone();
        let mut triangles = cube.triangles.clone();
        // Split the cube's first face pair off onto its own copies of the vertices.
        for triangle in triangles.iter_mut().take(2) {
            for v in triangle.iter_mut() {
                positions.push(positions[*v as usize]);
                *v = positions.len() as u32 - 1;
            }
        }
        let far_cube = cube
            .triangles
            .iter()
            .map(|t| t.map(|v| v + positions.len() as u32));
        let shifted = cube
            .positions
            .iter()
            .map(|p| *p + DVec3::new(5.0, 0.0, 0.0));
        let offset_triangles: Vec<[u32; 3]> = far_cube.collect();
        positions.extend(shifted);
        triangles.extend(offset_triangles);
        let oriented = orient_parts(&positions, &triangles);
        assert!(oriented.part_of_triangle[..12].iter().all(|&p| p == 0));
        assert!(oriented.part_of_triangle[12..].iter().all(|&p| p == 1));
        assert_eq!(oriented.part_volumes.len(), 2);
    }
}
