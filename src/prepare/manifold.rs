//! Non-manifold edges and vertices split into manifold fans.
//!
//! Faces are glued to each other across their edges: an edge of exactly two faces glues
//! them; at an edge of three or more faces, the faces are sorted by angle around the edge and
//! each face is glued to the neighbour on its inner side (the side its normal points away
//! from) when that neighbour runs the edge the other way, so solids that touch along an edge
//! stay apart and a stray fin comes off. Then every vertex gets one copy per fan of corners
//! that the glued edges connect: a vertex where two fans touch (an hourglass) is split too.

use super::degenerate::Polygons;
use crate::mesh::DisjointSets;
use glam::DVec3;

/// Two polygons glued across an edge, and whether they run it the same way (one of them is
/// then flipped by the orientation step).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Glue {
    pub first: u32,
    pub second: u32,
    pub same_direction: bool,
}

/// The polygons with their corners renumbered into manifold fans.
#[derive(Debug, Clone)]
pub struct Split {
    pub polygons: Polygons,
    pub glue: Vec<Glue>,
    /// Vertex copies appended after the input's vertices: the vertex each one copies.
    pub copies: Vec<u32>,
    /// Edges (input vertex pairs) that had more than two faces.
    pub non_manifold_edges: Vec<[u32; 2]>,
    /// Edges glued to no other face, as their polygon runs them (renumbered vertices), with
    /// the polygon.
    pub boundary: Vec<(u32, u32, u32)>,
}

/// Splits `polygons` (over `positions`) into manifold fans; see the module documentation.
pub fn split_non_manifold(positions: &[DVec3], polygons: Polygons) -> Split {
    let offsets = polygons.offsets();
    let corner_count = polygons.indices.len();
    let mut polygon_of = vec![0u32; corner_count];
    let mut next = vec![0u32; corner_count];
    for p in 0..polygons.len() {
        let (start, end) = (offsets[p], offsets[p + 1]);
        for c in start..end {
            polygon_of[c] = p as u32;
            next[c] = if c + 1 == end { start } else { c + 1 } as u32;
        }
    }
    let corners = Corners {
        indices: &polygons.indices,
        next: &next,
    };
    let mut sets = DisjointSets::new(corner_count);
    let mut glue = Vec::new();
    let mut non_manifold_edges = Vec::new();
    let mut glued = vec![false; corner_count];
    let keyed = edge_keys(&corners);
    for run in keyed.chunk_by(|x, y| x.0 == y.0) {
        let pairs = match run {
            [(_, c), (_, d)] => vec![[*c, *d]],
            [(key, _), ..] if run.len() > 2 => {
                non_manifold_edges.push([(key >> 32) as u32, *key as u32]);
                let group: Vec<u32> = run.iter().map(|&(_, c)| c).collect();
                pair_around_edge(positions, &corners, &group)
            }
            _ => Vec::new(),
        };
        for [c, d] in pairs {
            glued[c as usize] = true;
            glued[d as usize] = true;
            glue.push(corners.glue(&mut sets, c, d, &polygon_of));
        }
    }
    let (indices, copies) = renumber(&mut sets, &polygons.indices, positions.len());
    let boundary = (0..corner_count)
        .filter(|&c| !glued[c])
        .map(|c| (indices[c], indices[next[c] as usize], polygon_of[c]))
        .collect();
    Split {
        polygons: Polygons {
            indices,
            ..polygons
        },
        glue,
        copies,
        non_manifold_edges,
        boundary,
    }
}

struct Corners<'a> {
    indices: &'a [u32],
    next: &'a [u32],
}

impl Corners<'_> {
    /// The edge that starts at corner `c`, smaller vertex first, and whether `c` runs it that way.
    fn edge(&self, c: u32) -> (u32, u32, bool) {
        let a = self.indices[c as usize];
        let b = self.indices[self.next[c as usize] as usize];
        (a.min(b), a.max(b), a < b)
    }

    fn glue(&self, sets: &mut DisjointSets, c: u32, d: u32, polygon_of: &[u32]) -> Glue {
        let same_direction = self.indices[c as usize] == self.indices[d as usize];
        let (c_next, d_next) = (self.next[c as usize], self.next[d as usize]);
        if same_direction {
            sets.union(c, d);
            sets.union(c_next, d_next);
        } else {
            sets.union(c, d_next);
            sets.union(c_next, d);
        }
        Glue {
            first: polygon_of[c as usize],
            second: polygon_of[d as usize],
            same_direction,
        }
    }
}

/// Every corner keyed by the undirected edge it starts (smaller vertex in the high half),
/// sorted, so the corners of an edge are neighbours.
fn edge_keys(corners: &Corners) -> Vec<(u64, u32)> {
    let mut keyed: Vec<(u64, u32)> = (0..corners.indices.len() as u32)
        .map(|c| {
            let (a, b, _) = corners.edge(c);
            ((u64::from(a) << 32) | u64::from(b), c)
        })
        .collect();
    keyed.sort_unstable();
    keyed
}

/// Pairs the faces around an edge of more than two: sorted by angle, each face that runs the
/// edge forwards (its normal towards increasing angle) is paired with the nearest unpaired
/// face before it that runs the edge backwards, cyclically (matching brackets).
fn pair_around_edge(positions: &[DVec3], corners: &Corners, group: &[u32]) -> Vec<[u32; 2]> {
    let (a, b, _) = corners.edge(group[0]);
    let origin = positions[a as usize];
    let axis = (positions[b as usize] - origin).normalize_or_zero();
    let u = axis.any_orthonormal_vector();
    let v = axis.cross(u);
    let mut around: Vec<(f64, u32, bool)> = group
        .iter()
        .map(|&c| {
            let wing = corners.next[corners.next[c as usize] as usize];
            let w = positions[corners.indices[wing as usize] as usize] - origin;
            let (_, _, forward) = corners.edge(c);
            (w.dot(v).atan2(w.dot(u)), c, forward)
        })
        .collect();
    around.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    let mut paired = vec![false; around.len()];
    let mut open: Vec<usize> = Vec::new();
    let mut pairs = Vec::new();
    for k in 0..2 * around.len() {
        let i = k % around.len();
        if paired[i] {
            continue;
        }
        if !around[i].2 {
            open.push(i);
            continue;
        }
        while let Some(j) = open.pop() {
            if !paired[j] && j != i {
                paired[i] = true;
                paired[j] = true;
                pairs.push([around[j].1, around[i].1]);
                break;
            }
        }
    }
    pairs
}

/// One vertex per class of glued corners: the first class of a vertex (in corner order)
/// keeps its number, every further class gets a copy appended after `vertex_count`.
fn renumber(sets: &mut DisjointSets, indices: &[u32], vertex_count: usize) -> (Vec<u32>, Vec<u32>) {
    let mut class_vertex = vec![u32::MAX; indices.len()];
    let mut taken = vec![false; vertex_count];
    let mut copies = Vec::new();
    let renumbered = (0..indices.len())
        .map(|c| {
            let root = sets.find(c as u32) as usize;
            if class_vertex[root] == u32::MAX {
                let v = indices[c];
                class_vertex[root] = if std::mem::replace(&mut taken[v as usize], true) {
                    copies.push(v);
                    (vertex_count + copies.len() - 1) as u32
                } else {
                    v
                };
            }
            class_vertex[root]
        })
        .collect();
    (renumbered, copies)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::test_shapes::cube_quads;

    fn polygons(counts: Vec<u32>, indices: Vec<u32>) -> Polygons {
        let source = (0..counts.len() as u32).collect();
        Polygons {
            counts,
            indices,
            source,
        }
    }

    #[test]
    fn closed_cube_is_untouched() {
        let (positions, counts, indices) = cube_quads();
        let split = split_non_manifold(&positions, polygons(counts, indices.clone()));
        assert_eq!(split.polygons.indices, indices);
        assert!(split.copies.is_empty() && split.non_manifold_edges.is_empty());
        assert!(split.boundary.is_empty());
        assert_eq!(split.glue.len(), 12);
    }

    #[test]
    fn a_fin_on_an_edge_comes_off_and_the_cube_stays_closed() {
        let (mut positions, mut counts, mut indices) = cube_quads();
        positions.push(DVec3::new(0.5, -1.0, 0.0));
        counts.push(3);
        indices.extend([0, 1, 8]);
        let split = split_non_manifold(&positions, polygons(counts, indices.clone()));
        assert_eq!(split.non_manifold_edges, vec![[0, 1]]);
        assert_eq!(split.glue.len(), 12, "the fin is glued to nothing");
        assert_eq!(&split.polygons.indices[..24], &indices[..24]);
        assert_eq!(
            split.copies,
            vec![0, 1],
            "the fin gets its own copies of 0 and 1"
        );
        assert_eq!(&split.polygons.indices[24..], &[9, 10, 8]);
        assert_eq!(split.boundary, vec![(9, 10, 6), (10, 8, 6), (8, 9, 6)]);
    }

    #[test]
    fn two_cubes_touching_at_an_edge_come_apart() {
        let (mut positions, mut counts, mut indices) = cube_quads();
        // A second cube diagonally across the edge x = 1, y = 1 (vertices 3 and 7).
        let (p2, c2, i2) = cube_quads();
        let shift = DVec3::new(1.0, 1.0, 0.0);
        positions.extend(p2.iter().map(|p| *p + shift));
        counts.extend(c2);
        // Its vertices 0 (at 1,1,0) and 4 (at 1,1,1) are the first cube's 3 and 7.
        indices.extend(i2.iter().map(|&i| match i {
            0 => 3,
            4 => 7,
            i => i + 8,
        }));
        let split = split_non_manifold(&positions, polygons(counts, indices));
        assert_eq!(split.non_manifold_edges, vec![[3, 7]]);
        assert_eq!(split.glue.len(), 24, "each cube closed on its own");
        assert_eq!(split.copies, vec![3, 7]);
    }
}
