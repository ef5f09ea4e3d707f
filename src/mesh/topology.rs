//! Edge topology of a triangle surface: manifoldness, boundary, orientation, components, genus.

use super::MeshError;
use std::collections::HashMap;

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
    pub fn of_closed_surface(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<Topology, MeshError> {
        let edges = edge_uses(triangles);
        check_edges(&edges)?;
        check_connected(triangles)?;
        let mut used = vec![false; vertex_count];
        triangles.iter().flatten().for_each(|&v| used[v as usize] = true);
        Ok(Topology { vertices: used.iter().filter(|&&u| u).count(), edges: edges.len(), faces: triangles.len() })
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

/// For each undirected edge (smaller index first): how often it is used forward (as written)
/// and backward.
fn edge_uses(triangles: &[[u32; 3]]) -> HashMap<(u32, u32), (u32, u32)> {
    let mut uses: HashMap<(u32, u32), (u32, u32)> = HashMap::with_capacity(triangles.len() * 3 / 2);
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let entry = uses.entry((a.min(b), a.max(b))).or_default();
            if a < b {
                entry.0 += 1;
            } else {
                entry.1 += 1;
            }
        }
    }
    uses
}

fn check_edges(edges: &HashMap<(u32, u32), (u32, u32)>) -> Result<(), MeshError> {
    let mut sorted: Vec<_> = edges.iter().map(|(&e, &u)| (e, u)).collect();
    sorted.sort_unstable();
    if let Some(((a, b), (f, r))) = sorted.iter().find(|(_, (f, r))| f + r > 2) {
        return Err(MeshError::NonManifoldEdge { edge: [*a, *b], faces: (f + r) as usize });
    }
    let boundary: Vec<(u32, u32)> = sorted.iter().filter(|(_, (f, r))| f + r == 1).map(|(e, _)| *e).collect();
    if let Some(&(a, b)) = boundary.first() {
        return Err(MeshError::Open {
            boundary_loops: count_loops(&boundary),
            boundary_edges: boundary.len(),
            example_edge: [a, b],
        });
    }
    match sorted.iter().find(|(_, (f, r))| *f != 1 || *r != 1) {
        Some(((a, b), _)) => Err(MeshError::InconsistentOrientation { edge: [*a, *b] }),
        None => Ok(()),
    }
}

/// Boundary loops = connected components of the graph of boundary edges.
fn count_loops(boundary: &[(u32, u32)]) -> usize {
    let mut sets = DisjointSets::default();
    boundary.iter().for_each(|&(a, b)| sets.union(a, b));
    let mut roots: Vec<u32> = boundary.iter().map(|&(a, _)| sets.find(a)).collect();
    roots.sort_unstable();
    roots.dedup();
    roots.len()
}

fn check_connected(triangles: &[[u32; 3]]) -> Result<(), MeshError> {
    let mut sets = DisjointSets::default();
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

/// Union-find over vertex indices, created on demand.
#[derive(Default)]
struct DisjointSets {
    parent: HashMap<u32, u32>,
}

impl DisjointSets {
    fn find(&mut self, x: u32) -> u32 {
        let mut root = x;
        while let Some(&p) = self.parent.get(&root) {
            if p == root {
                break;
            }
            root = p;
        }
        let mut node = x;
        while node != root {
            let next = *self.parent.get(&node).unwrap_or(&root);
            self.parent.insert(node, root);
            node = next;
        }
        self.parent.entry(root).or_insert(root);
        root
    }

    fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.parent.insert(ra.max(rb), ra.min(rb));
        }
    }
}
