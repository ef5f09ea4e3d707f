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
        let edges = check_edges(vertex_count, triangles)?;
        check_connected(vertex_count, triangles)?;
        let mut used = vec![false; vertex_count];
        triangles
            .iter()
            .flatten()
            .for_each(|&v| used[v as usize] = true);
        Ok(Topology {
            vertices: used.iter().filter(|&&u| u).count(),
            edges,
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

/// `edges` (vertex pairs either way round, vertices below `vertex_count`, each with a tag) as
/// `(smaller vertex, larger vertex, tag)`, sorted. A counting sort on the smaller vertex, then
/// a sort of each vertex's few edges: linear in the number of edges.
pub(crate) fn sorted_edges<T: Copy + Ord + Default>(
    vertex_count: usize,
    edges: impl Iterator<Item = (u32, u32, T)> + Clone,
) -> Vec<(u32, u32, T)> {
    let mut start = vec![0u32; vertex_count + 1];
    edges
        .clone()
        .for_each(|(a, b, _)| start[a.min(b) as usize + 1] += 1);
    for v in 0..vertex_count {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut sorted = vec![(0, 0, T::default()); start[vertex_count] as usize];
    for (a, b, tag) in edges {
        let slot = &mut fill[a.min(b) as usize];
        sorted[*slot as usize] = (a.min(b), a.max(b), tag);
        *slot += 1;
    }
    for v in 0..vertex_count {
        sorted[start[v] as usize..start[v + 1] as usize].sort_unstable();
    }
    sorted
}

/// Checks that every edge has exactly two faces, which run it one way each; returns the
/// number of edges. Of several problems, a non-manifold edge is named first, then the
/// boundary, then a misoriented edge; the smallest edge of each kind is the example.
fn check_edges(vertex_count: usize, triangles: &[[u32; 3]]) -> Result<usize, MeshError> {
    let directed = triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3], t[k] < t[(k + 1) % 3])));
    let sorted = sorted_edges(vertex_count, directed);
    let mut edges = 0;
    let mut boundary: Vec<(u32, u32)> = Vec::new();
    let mut misoriented = None;
    for uses in sorted.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
        let (a, b, _) = uses[0];
        edges += 1;
        match uses.len() {
            1 => boundary.push((a, b)),
            2 if uses[0].2 == uses[1].2 => {
                misoriented.get_or_insert([a, b]);
            }
            2 => {}
            faces => {
                return Err(MeshError::NonManifoldEdge {
                    edge: [a, b],
                    faces,
                })
            }
        }
    }
    if let Some(&(a, b)) = boundary.first() {
        return Err(MeshError::Open {
            boundary_loops: count_loops(&boundary),
            boundary_edges: boundary.len(),
            example_edge: [a, b],
        });
    }
    match misoriented {
        Some(edge) => Err(MeshError::InconsistentOrientation { edge }),
        None => Ok(edges),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_are_sorted_undirected_with_their_tags() {
        let edges = [(2, 0), (1, 3), (0, 2), (0, 1), (3, 1), (2, 1)];
        let tagged = edges.iter().enumerate().map(|(i, &(a, b))| (a, b, i));
        assert_eq!(
            sorted_edges(4, tagged),
            vec![
                (0, 1, 3),
                (0, 2, 0),
                (0, 2, 2),
                (1, 2, 5),
                (1, 3, 1),
                (1, 3, 4)
            ]
        );
    }
}
