//! A closed triangle cage, validated and prepared once for mean value coordinate evaluation:
//! its unique edges, the edge opposite each triangle corner, unit face normals and the
//! snapping tolerances derived from its size.

use super::MvcError;
use glam::DVec3;
use std::collections::HashMap;

/// A point closer than this fraction of the cage's bounding box diagonal to a cage vertex
/// gets that vertex's weight 1.
pub const VERTEX_SNAP_TOLERANCE: f64 = 1e-12;
/// A point closer than this fraction of the cage diagonal to the plane of a triangle, and
/// projecting inside it, gets that triangle's barycentric coordinates.
pub const FACE_SNAP_TOLERANCE: f64 = 1e-12;

/// The cage edge opposite each corner of one triangle, and whether the triangle walks that
/// edge in its stored direction (`+1.0`) or against it (`-1.0`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct OppositeEdges {
    edge: [u32; 3],
    sign: [f64; 3],
}

/// Triangles per block of the kernel's interleaved edge and triangle passes.
pub(crate) const TRIANGLE_BLOCK: usize = 16;

/// What the kernel reads per triangle of non-zero area: its corners, the edge opposite each
/// corner with the sign of the triangle's walk along it, and `corner_sign[k] = edge_sign[k]
/// * edge_sign[0]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct KernelTriangle {
    pub index: u32,
    pub corners: [u32; 3],
    pub edges: [u32; 3],
    pub edge_sign: [f64; 3],
    pub corner_sign: [f64; 3],
}

/// A validated closed triangle cage ready for [`MvcCage::weights`].
///
/// Contract: the triangles form a closed, consistently oriented surface (every edge is
/// used equally often in both directions, so non-manifold edges shared by four triangles
/// are accepted). Either global orientation works. Vertices that no triangle uses get
/// weight 0. Triangles of exactly zero area contribute nothing and are skipped.
#[derive(Debug, Clone)]
pub struct MvcCage {
    pub(crate) positions: Vec<DVec3>,
    pub(crate) triangles: Vec<[u32; 3]>,
    /// Whether a triangle uses the vertex (only used vertices can capture a point).
    pub(crate) referenced: Vec<bool>,
    /// Unique undirected edges `[a, b]` with `a < b`, in order of first use.
    pub(crate) edges: Vec<[u32; 2]>,
    /// `v_b - v_a` per edge.
    pub(crate) edge_vectors: Vec<DVec3>,
    /// The triangles with non-zero area, the only ones the kernel visits.
    pub(crate) kernel_triangles: Vec<KernelTriangle>,
    /// Per block of [`TRIANGLE_BLOCK`] kernel triangles: one past the largest edge index
    /// used by this block or any before it.
    pub(crate) edge_frontier: Vec<u32>,
    /// Unit normal per triangle following its corner order; zero for zero-area triangles.
    pub(crate) normals: Vec<DVec3>,
    /// Twice the area of each triangle.
    pub(crate) double_areas: Vec<f64>,
    pub(crate) vertex_tolerance: f64,
    pub(crate) face_tolerance: f64,
}

impl MvcCage {
    /// Validates the cage and builds its edge tables.
    ///
    /// `positions`: the cage vertices. `triangles`: corner indices into `positions`.
    /// Errors: [`MvcError::EmptyCage`], [`MvcError::NonFiniteCageVertex`],
    /// [`MvcError::TriangleIndexOutOfRange`], [`MvcError::RepeatedTriangleVertex`],
    /// [`MvcError::OpenCage`], [`MvcError::DegenerateCage`].
    pub fn new(positions: &[DVec3], triangles: &[[u32; 3]]) -> Result<Self, MvcError> {
        if positions.is_empty() || triangles.is_empty() {
            return Err(MvcError::EmptyCage);
        }
        check_finite_vertices(positions)?;
        check_triangle_indices(triangles, positions.len())?;
        let (edges, opposite_edges) = build_edge_tables(triangles)?;
        let diagonal = bounding_box_diagonal(positions);
        if diagonal <= 0.0 || !diagonal.is_finite() {
            return Err(MvcError::DegenerateCage);
        }
        let (normals, double_areas): (Vec<DVec3>, Vec<f64>) = triangles
            .iter()
            .map(|t| normal_and_double_area(positions, *t))
            .unzip();
        let kernel_triangles: Vec<KernelTriangle> = (0..triangles.len())
            .filter(|&t| double_areas[t] > 0.0)
            .map(|t| {
                let OppositeEdges { edge, sign } = opposite_edges[t];
                KernelTriangle {
                    index: t as u32,
                    corners: triangles[t],
                    edges: edge,
                    edge_sign: sign,
                    corner_sign: sign.map(|s| s * sign[0]),
                }
            })
            .collect();
        let edge_frontier = edge_frontiers(&kernel_triangles);
        let edge_vectors = edges
            .iter()
            .map(|&[a, b]| positions[b as usize] - positions[a as usize])
            .collect();
        let mut referenced = vec![false; positions.len()];
        for corner in triangles.iter().flatten() {
            referenced[*corner as usize] = true;
        }
        Ok(MvcCage {
            positions: positions.to_vec(),
            triangles: triangles.to_vec(),
            referenced,
            edges,
            edge_vectors,
            kernel_triangles,
            edge_frontier,
            normals,
            double_areas,
            vertex_tolerance: VERTEX_SNAP_TOLERANCE * diagonal,
            face_tolerance: FACE_SNAP_TOLERANCE * diagonal,
        })
    }

    /// Number of cage vertices, the length of every weight row.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// The cage triangles as given.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The cage vertex positions as given.
    pub fn positions(&self) -> &[DVec3] {
        &self.positions
    }

    /// Number of unique edges.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }
}

fn check_finite_vertices(positions: &[DVec3]) -> Result<(), MvcError> {
    match positions.iter().position(|p| !p.is_finite()) {
        Some(index) => Err(MvcError::NonFiniteCageVertex { index }),
        None => Ok(()),
    }
}

fn check_triangle_indices(triangles: &[[u32; 3]], vertex_count: usize) -> Result<(), MvcError> {
    for (triangle, corners) in triangles.iter().enumerate() {
        if let Some(&vertex) = corners.iter().find(|&&v| v as usize >= vertex_count) {
            return Err(MvcError::TriangleIndexOutOfRange {
                triangle,
                vertex,
                vertex_count,
            });
        }
        let [a, b, c] = *corners;
        if a == b || a == c {
            return Err(MvcError::RepeatedTriangleVertex {
                triangle,
                vertex: a,
            });
        }
        if b == c {
            return Err(MvcError::RepeatedTriangleVertex {
                triangle,
                vertex: b,
            });
        }
    }
    Ok(())
}

/// Unique edges in order of first use, the opposite edge of every triangle corner, and the
/// check that every edge is walked equally often in both directions (closed and oriented).
fn build_edge_tables(
    triangles: &[[u32; 3]],
) -> Result<(Vec<[u32; 2]>, Vec<OppositeEdges>), MvcError> {
    let mut index_of: HashMap<[u32; 2], u32> = HashMap::with_capacity(triangles.len() * 2);
    let mut edges: Vec<[u32; 2]> = Vec::with_capacity(triangles.len() * 3 / 2);
    let mut balance: Vec<i64> = Vec::with_capacity(triangles.len() * 3 / 2);
    let mut opposite_edges = Vec::with_capacity(triangles.len());
    for corners in triangles {
        let mut entry = OppositeEdges {
            edge: [0; 3],
            sign: [1.0; 3],
        };
        for k in 0..3 {
            let from = corners[(k + 1) % 3];
            let to = corners[(k + 2) % 3];
            let key = [from.min(to), from.max(to)];
            let next = edges.len() as u32;
            let edge = *index_of.entry(key).or_insert(next);
            if edge == next {
                edges.push(key);
                balance.push(0);
            }
            let forward = from < to;
            balance[edge as usize] += if forward { 1 } else { -1 };
            entry.edge[k] = edge;
            entry.sign[k] = if forward { 1.0 } else { -1.0 };
        }
        opposite_edges.push(entry);
    }
    if let Some(open) = balance.iter().position(|&b| b != 0) {
        return Err(MvcError::OpenCage { edge: edges[open] });
    }
    Ok((edges, opposite_edges))
}

fn edge_frontiers(triangles: &[KernelTriangle]) -> Vec<u32> {
    let mut frontier = 0;
    triangles
        .chunks(TRIANGLE_BLOCK)
        .map(|block| {
            let block_end = block
                .iter()
                .flat_map(|t| t.edges)
                .max()
                .map_or(0, |e| e + 1);
            frontier = frontier.max(block_end);
            frontier
        })
        .collect()
}

fn bounding_box_diagonal(positions: &[DVec3]) -> f64 {
    let (low, high) = positions
        .iter()
        .fold((positions[0], positions[0]), |(low, high), p| {
            (low.min(*p), high.max(*p))
        });
    (high - low).length()
}

/// Unit normal of a triangle in corner order and twice its area, or zeros if the area is
/// exactly zero.
fn normal_and_double_area(positions: &[DVec3], [a, b, c]: [u32; 3]) -> (DVec3, f64) {
    let (a, b, c) = (
        positions[a as usize],
        positions[b as usize],
        positions[c as usize],
    );
    let doubled_area_vector = (b - a).cross(c - a);
    let length = doubled_area_vector.length();
    if length > 0.0 && length.is_finite() {
        (doubled_area_vector / length, length)
    } else {
        (DVec3::ZERO, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetrahedron() -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let positions = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
        let triangles = vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
        (positions, triangles)
    }

    #[test]
    fn tetrahedron_has_six_edges_each_walked_once_each_way() {
        let (positions, triangles) = tetrahedron();
        let cage = MvcCage::new(&positions, &triangles).unwrap();
        assert_eq!(cage.edge_count(), 6);
        for (t, corners) in triangles.iter().enumerate() {
            let entry = cage.kernel_triangles[t];
            assert_eq!(entry.corners, *corners);
            for k in 0..3 {
                assert_eq!(
                    entry.corner_sign[k],
                    entry.edge_sign[k] * entry.edge_sign[0]
                );
                let [a, b] = cage.edges[entry.edges[k] as usize];
                let (from, to) = (corners[(k + 1) % 3], corners[(k + 2) % 3]);
                if entry.edge_sign[k] > 0.0 {
                    assert_eq!((a, b), (from, to));
                } else {
                    assert_eq!((a, b), (to, from));
                }
            }
        }
        assert!((cage.vertex_tolerance - 1e-12 * 3f64.sqrt()).abs() < 1e-20);
    }

    #[test]
    fn open_cage_names_a_boundary_edge() {
        let (positions, triangles) = tetrahedron();
        let err = MvcCage::new(&positions, &triangles[..3]).unwrap_err();
        assert!(
            matches!(err, MvcError::OpenCage { edge } if [[1, 2], [2, 3], [1, 3]].contains(&edge))
        );
    }

    #[test]
    fn flipped_triangle_is_an_orientation_error() {
        let (positions, mut triangles) = tetrahedron();
        triangles[3] = [1, 3, 2];
        assert!(matches!(
            MvcCage::new(&positions, &triangles),
            Err(MvcError::OpenCage { .. })
        ));
    }

    #[test]
    fn bad_input_gives_precise_errors() {
        let (mut positions, mut triangles) = tetrahedron();
        assert_eq!(
            MvcCage::new(&[], &triangles).unwrap_err(),
            MvcError::EmptyCage
        );
        assert_eq!(
            MvcCage::new(&positions, &[]).unwrap_err(),
            MvcError::EmptyCage
        );
        triangles[2] = [0, 3, 9];
        assert_eq!(
            MvcCage::new(&positions, &triangles).unwrap_err(),
            MvcError::TriangleIndexOutOfRange {
                triangle: 2,
                vertex: 9,
                vertex_count: 4
            }
        );
        triangles[2] = [0, 3, 3];
        assert_eq!(
            MvcCage::new(&positions, &triangles).unwrap_err(),
            MvcError::RepeatedTriangleVertex {
                triangle: 2,
                vertex: 3
            }
        );
        positions[1].y = f64::NAN;
        assert_eq!(
            MvcCage::new(&positions, &triangles).unwrap_err(),
            MvcError::NonFiniteCageVertex { index: 1 }
        );
        let (_, triangles) = tetrahedron();
        assert_eq!(
            MvcCage::new(&[DVec3::ONE; 4], &triangles).unwrap_err(),
            MvcError::DegenerateCage
        );
    }

    #[test]
    fn unused_vertices_are_flagged_unreferenced() {
        let (mut positions, triangles) = tetrahedron();
        positions.push(DVec3::splat(5.0));
        let cage = MvcCage::new(&positions, &triangles).unwrap();
        assert_eq!(cage.referenced, vec![true, true, true, true, false]);
        assert_eq!(cage.kernel_triangles.len(), 4);
    }
}
