//! Checks that a triangle mesh is a closed, consistently oriented, connected 2-manifold of
//! genus 0: the precondition of a spherical parameterization.

use super::SphereError;
use glam::DVec3;

/// Validates `positions` (#V points) and `triangles` (#F index triples) as a closed genus-0
/// surface: finite positions, indices in range, no repeated corner, every edge shared by
/// exactly two faces with opposite directions, one fan of faces around every vertex, every
/// vertex used, one connected component, Euler characteristic `V - E + F = 2`.
pub(crate) fn validate_genus_zero(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
) -> Result<(), SphereError> {
    let vertex_count = positions.len();
    if let Some(vertex) = positions.iter().position(|p| !p.is_finite()) {
        return Err(SphereError::NonFinitePosition { vertex });
    }
    check_faces(triangles, vertex_count)?;
    let edges = sorted_half_edges(triangles, vertex_count);
    let edge_count = check_edges_pair_up(&edges)?;
    check_vertices_used(triangles, vertex_count)?;
    check_vertex_fans(triangles, &edges, vertex_count)?;
    let components = count_components(triangles, vertex_count);
    if components != 1 {
        return Err(SphereError::NotConnected { components });
    }
    let euler = vertex_count as i64 - edge_count as i64 + triangles.len() as i64;
    if euler != 2 {
        // A closed connected orientable surface has V - E + F = 2 - 2g.
        return Err(SphereError::NotGenusZero {
            handles: ((2 - euler) / 2).max(0) as usize,
        });
    }
    if vertex_count < 4 {
        return Err(SphereError::TooFewVertices {
            vertices: vertex_count,
        });
    }
    Ok(())
}

fn check_faces(triangles: &[[u32; 3]], vertex_count: usize) -> Result<(), SphereError> {
    if triangles.is_empty() {
        return Err(SphereError::TooFewVertices {
            vertices: vertex_count,
        });
    }
    for (face, corners) in triangles.iter().enumerate() {
        if let Some(&index) = corners.iter().find(|&&i| i as usize >= vertex_count) {
            return Err(SphereError::IndexOutOfRange {
                face,
                index,
                vertex_count,
            });
        }
        let [a, b, c] = *corners;
        if a == b || b == c || c == a {
            return Err(SphereError::DegenerateFace { face });
        }
    }
    Ok(())
}

/// A directed edge `from → to` of a face, keyed by its undirected vertex pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct HalfEdge {
    pub key: u64,
    pub from: u32,
    pub to: u32,
    pub face: u32,
}

fn undirected_key(a: u32, b: u32, vertex_count: usize) -> u64 {
    let (low, high) = if a < b { (a, b) } else { (b, a) };
    low as u64 * vertex_count as u64 + high as u64
}

/// All half-edges sorted by undirected key (then direction and face), so the two halves of
/// an edge are neighbours in the list.
pub(crate) fn sorted_half_edges(triangles: &[[u32; 3]], vertex_count: usize) -> Vec<HalfEdge> {
    let mut edges = Vec::with_capacity(3 * triangles.len());
    for (face, corners) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (from, to) = (corners[k], corners[(k + 1) % 3]);
            edges.push(HalfEdge {
                key: undirected_key(from, to, vertex_count),
                from,
                to,
                face: face as u32,
            });
        }
    }
    edges.sort_unstable();
    edges
}

/// Checks that every undirected edge has exactly two halves of opposite direction and
/// returns the number of undirected edges.
fn check_edges_pair_up(edges: &[HalfEdge]) -> Result<usize, SphereError> {
    let mut count = 0;
    for group in edges.chunk_by(|x, y| x.key == y.key) {
        let edge = [
            group[0].from.min(group[0].to),
            group[0].from.max(group[0].to),
        ];
        match group {
            [_] => return Err(SphereError::NotClosed { edge }),
            [first, second] if first.from == second.from => {
                return Err(SphereError::InconsistentOrientation {
                    edge,
                    faces: [first.face, second.face],
                })
            }
            [_, _] => count += 1,
            _ => {
                return Err(SphereError::NonManifoldEdge {
                    edge,
                    faces: group.len(),
                })
            }
        }
    }
    Ok(count)
}

fn check_vertices_used(triangles: &[[u32; 3]], vertex_count: usize) -> Result<(), SphereError> {
    let mut used = vec![false; vertex_count];
    triangles
        .iter()
        .flatten()
        .for_each(|&v| used[v as usize] = true);
    match used.iter().position(|&u| !u) {
        Some(vertex) => Err(SphereError::UnreferencedVertex { vertex }),
        None => Ok(()),
    }
}

/// Walks the faces around each vertex across its edges; a vertex whose faces do not form a
/// single fan (two cones touching at a point) is not a manifold vertex.
fn check_vertex_fans(
    triangles: &[[u32; 3]],
    edges: &[HalfEdge],
    vertex_count: usize,
) -> Result<(), SphereError> {
    // The face across the edge `to → from` of each half-edge, indexed by face * 3 + corner.
    let mut across = vec![0u32; 3 * triangles.len()];
    for pair in edges.chunks_exact(2) {
        for (this, other) in [(pair[0], pair[1]), (pair[1], pair[0])] {
            let corner = triangles[this.face as usize]
                .iter()
                .position(|&v| v == this.from)
                .unwrap_or(0);
            across[3 * this.face as usize + corner] = other.face;
        }
    }
    let mut incident = vec![0usize; vertex_count];
    let mut first_face = vec![u32::MAX; vertex_count];
    for (face, corners) in triangles.iter().enumerate() {
        for &v in corners {
            incident[v as usize] += 1;
            if first_face[v as usize] == u32::MAX {
                first_face[v as usize] = face as u32;
            }
        }
    }
    for vertex in 0..vertex_count {
        let start = first_face[vertex];
        let (mut face, mut steps) = (start, 0);
        loop {
            // Leave `face` across its edge that starts at `vertex`.
            let corners = triangles[face as usize];
            let corner = corners
                .iter()
                .position(|&v| v as usize == vertex)
                .unwrap_or(0);
            face = across[3 * face as usize + corner];
            steps += 1;
            if face == start || steps > incident[vertex] {
                break;
            }
        }
        if steps != incident[vertex] {
            return Err(SphereError::NonManifoldVertex { vertex });
        }
    }
    Ok(())
}

fn count_components(triangles: &[[u32; 3]], vertex_count: usize) -> usize {
    let mut parent: Vec<u32> = (0..vertex_count as u32).collect();
    fn root(parent: &mut [u32], mut v: u32) -> u32 {
        while parent[v as usize] != v {
            parent[v as usize] = parent[parent[v as usize] as usize];
            v = parent[v as usize];
        }
        v
    }
    for &[a, b, c] in triangles {
        for (x, y) in [(a, b), (b, c)] {
            let (rx, ry) = (root(&mut parent, x), root(&mut parent, y));
            if rx != ry {
                parent[rx.max(ry) as usize] = rx.min(ry);
            }
        }
    }
    (0..vertex_count as u32)
        .filter(|&v| root(&mut parent, v) == v)
        .count()
}

#[cfg(test)]
mod tests {
    use super::super::test_meshes::{icosphere, sphere_with_handles, torus};
    use super::*;

    fn tetrahedron() -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let positions = vec![
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(1.0, -1.0, -1.0),
            DVec3::new(-1.0, 1.0, -1.0),
            DVec3::new(-1.0, -1.0, 1.0),
        ];
        (positions, vec![[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]])
    }

    #[test]
    fn closed_genus_zero_meshes_pass() {
        let (p, t) = tetrahedron();
        assert_eq!(validate_genus_zero(&p, &t), Ok(()));
        let (p, t) = icosphere(2);
        assert_eq!(validate_genus_zero(&p, &t), Ok(()));
    }

    #[test]
    fn handles_are_counted() {
        let (p, t) = torus(8, 5);
        assert_eq!(
            validate_genus_zero(&p, &t),
            Err(SphereError::NotGenusZero { handles: 1 })
        );
        for handles in [1, 2] {
            let (p, t) = sphere_with_handles(handles);
            assert_eq!(
                validate_genus_zero(&p, &t),
                Err(SphereError::NotGenusZero { handles })
            );
        }
    }

    #[test]
    fn each_defect_is_named() {
        let (p, t) = tetrahedron();
        assert_eq!(
            validate_genus_zero(&p, &t[..3]),
            Err(SphereError::NotClosed { edge: [1, 2] })
        );
        let mut flipped = t.clone();
        flipped[3] = [1, 2, 3];
        assert!(matches!(
            validate_genus_zero(&p, &flipped),
            Err(SphereError::InconsistentOrientation { .. })
        ));
        let mut bad = t.clone();
        bad[1] = [0, 2, 9];
        assert_eq!(
            validate_genus_zero(&p, &bad),
            Err(SphereError::IndexOutOfRange {
                face: 1,
                index: 9,
                vertex_count: 4
            })
        );
        bad[1] = [0, 2, 2];
        assert_eq!(
            validate_genus_zero(&p, &bad),
            Err(SphereError::DegenerateFace { face: 1 })
        );
        let mut nan = p.clone();
        nan[2].y = f64::NAN;
        assert_eq!(
            validate_genus_zero(&nan, &t),
            Err(SphereError::NonFinitePosition { vertex: 2 })
        );
        let mut extra = p.clone();
        extra.push(DVec3::ZERO);
        assert_eq!(
            validate_genus_zero(&extra, &t),
            Err(SphereError::UnreferencedVertex { vertex: 4 })
        );
    }

    #[test]
    fn an_edge_with_three_faces_is_not_manifold() {
        let (p, mut t) = tetrahedron();
        let mut positions = p.clone();
        positions.push(DVec3::new(0.0, 0.0, 3.0));
        // A fin on edge 0-1 (used by faces [0,1,2]... and [0,3,1]).
        t.push([0, 1, 4]);
        assert_eq!(
            validate_genus_zero(&positions, &t),
            Err(SphereError::NonManifoldEdge {
                edge: [0, 1],
                faces: 3
            })
        );
    }

    #[test]
    fn two_spheres_are_two_components_and_a_pinched_pair_is_not_manifold() {
        let (p, t) = tetrahedron();
        let mut positions = p.clone();
        positions.extend(p.iter().map(|q| *q + DVec3::X * 5.0));
        let mut triangles = t.clone();
        triangles.extend(t.iter().map(|f| f.map(|v| v + 4)));
        assert_eq!(
            validate_genus_zero(&positions, &triangles),
            Err(SphereError::NotConnected { components: 2 })
        );
        // Glue the second tetrahedron's vertex 4 onto vertex 0: two cones at one vertex.
        let pinched: Vec<[u32; 3]> = triangles
            .iter()
            .map(|f| {
                f.map(|v| {
                    if v == 4 {
                        0
                    } else if v > 4 {
                        v - 1
                    } else {
                        v
                    }
                })
            })
            .collect();
        positions.remove(4);
        assert_eq!(
            validate_genus_zero(&positions, &pinched),
            Err(SphereError::NonManifoldVertex { vertex: 0 })
        );
    }
}
