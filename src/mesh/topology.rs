//! Edge topology of a triangle surface: manifoldness, boundary, orientation, components, genus.

use super::MeshError;

/// Counts that describe a closed, edge-manifold, oriented triangle surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Topology {
    pub vertices: usize,
    pub edges: usize,
    pub faces: usize,
}

impl Topology {
    /// Checks that `triangles` form one closed, edge-manifold, consistently oriented surface.
    /// Vertices no triangle uses are not counted.
    pub fn of_closed_surface(
        vertex_count: usize,
        triangles: &[[u32; 3]],
    ) -> Result<Topology, MeshError> {
        let edges = edge_uses(triangles);
        check_edges(&edges)?;
        check_connected(vertex_count, triangles)?;
        let mut used = vec![false; vertex_count];
        triangles
            .iter()
            .flatten()
            .for_each(|&v| used[v as usize] = true);
        Ok(Topology {
            vertices: used.iter().filter(|&&u| u).count(),
            edges: edges.len(),
            faces: triangles.len(),
        })
    }

    /// V - E + F.
    pub fn euler_characteristic(&self) -> i64 {
        self.vertices as i64 - self.edges as i64 + self.faces as i64
    }

    /// Number of handles of the closed surface: (2 - chi) / 2.
    pub fn genus(&self) -> usize {
        ((2 - self.euler_characteristic()).max(0) / 2) as usize
    }
}

/// One entry per undirected edge (smaller index first): how often it is used forward (as
/// written, from the smaller index) and backward. Sorted by edge.
fn edge_uses(triangles: &[[u32; 3]]) -> Vec<((u32, u32), (u32, u32))> {
    let mut directed: Vec<(u32, u32, bool)> = triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
        .map(|(a, b)| (a.min(b), a.max(b), a < b))
        .collect();
    directed.sort_unstable();
    let mut uses: Vec<((u32, u32), (u32, u32))> = Vec::with_capacity(directed.len() / 2 + 1);
    for (a, b, forward) in directed {
        match uses.last_mut() {
            Some((edge, count)) if *edge == (a, b) => {
                if forward {
                    count.0 += 1
                } else {
                    count.1 += 1
                }
            }
            _ => uses.push(((a, b), if forward { (1, 0) } else { (0, 1) })),
        }
    }
    uses
}

/// An undirected edge (smaller vertex first) and its (forward, reverse) use counts.
type EdgeUses = ((u32, u32), (u32, u32));

fn check_edges(edges: &[EdgeUses]) -> Result<(), MeshError> {
    if let Some(((a, b), (f, r))) = edges.iter().find(|(_, (f, r))| f + r > 2) {
        return Err(MeshError::NonManifoldEdge {
            edge: [*a, *b],
            faces: (f + r) as usize,
        });
    }
    let boundary: Vec<(u32, u32)> = edges
        .iter()
        .filter(|(_, (f, r))| f + r == 1)
        .map(|(e, _)| *e)
        .collect();
    if let Some(&(a, b)) = boundary.first() {
        return Err(MeshError::Open {
            boundary_loops: count_loops(&boundary),
            boundary_edges: boundary.len(),
            example_edge: [a, b],
        });
    }
    match edges.iter().find(|(_, (f, r))| *f != 1 || *r != 1) {
        Some(((a, b), _)) => Err(MeshError::InconsistentOrientation { edge: [*a, *b] }),
        None => Ok(()),
    }
}

/// Boundary loops = connected components of the graph of boundary edges.
fn count_loops(boundary: &[(u32, u32)]) -> usize {
    let size = boundary
        .iter()
        .map(|&(_, b)| b as usize + 1)
        .max()
        .unwrap_or(0);
    let mut sets = DisjointSets::new(size);
    boundary.iter().for_each(|&(a, b)| sets.union(a, b));
    let mut roots: Vec<u32> = boundary.iter().map(|&(a, _)| sets.find(a)).collect();
    roots.sort_unstable();
    roots.dedup();
    roots.len()
}

fn check_connected(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<(), MeshError> {
    let mut sets = DisjointSets::new(vertex_count);
    for t in triangles {
        sets.union(t[0], t[1]);
        sets.union(t[1], t[2]);
    }
    let mut roots: Vec<u32> = triangles.iter().map(|t| sets.find(t[0])).collect();
    roots.sort_unstable();
    roots.dedup();
    match roots.len() {
        1 => Ok(()),
        components => Err(MeshError::Disconnected { components }),
    }
}

/// Union-find over vertex (or any) indices; the smaller index becomes the root.
pub(crate) struct DisjointSets {
    parent: Vec<u32>,
}

impl DisjointSets {
    pub(crate) fn new(size: usize) -> Self {
        DisjointSets {
            parent: (0..size as u32).collect(),
        }
    }

    pub(crate) fn find(&mut self, x: u32) -> u32 {
        let mut root = x;
        while self.parent[root as usize] != root {
            root = self.parent[root as usize];
        }
        let mut node = x;
        while node != root {
            let next = self.parent[node as usize];
            self.parent[node as usize] = root;
            node = next;
        }
        root
    }

    pub(crate) fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.parent[ra.max(rb) as usize] = ra.min(rb);
        }
    }
}
