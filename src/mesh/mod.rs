//! The skin: a validated, triangulated closed surface.
//!
//! Input is a polygon mesh the way DCCs hand it over (f64 positions, per-face vertex counts,
//! flat face indices, like Maya's `MFnMesh` or USD's `faceVertexCounts`). Polygons are
//! triangulated (quads along the diagonal that gives the better-shaped pair, larger polygons
//! as a fan from their first corner), then validated: finite coordinates, indices in range,
//! no degenerate faces, closed, edge-manifold, one connected component, consistent
//! orientation. Surfaces whose enclosed volume is negative are turned outward.

mod topology;
mod triangulate;

pub use topology::Topology;
pub(crate) use topology::{sorted_edges, DisjointSets};
pub(crate) use triangulate::{degenerate_area, polygon_is_degenerate};

use crate::raycast::TriangleBvh;
use glam::DVec3;
use std::sync::OnceLock;

/// What is wrong with a polygon mesh; every variant names the offending element.
#[derive(Debug, Clone, PartialEq)]
pub enum MeshError {
    Empty,
    FaceCountsMismatch {
        declared: usize,
        supplied: usize,
    },
    FaceTooSmall {
        face: usize,
        corners: u32,
    },
    IndexOutOfRange {
        face: usize,
        index: u64,
        vertex_count: usize,
    },
    NonFiniteVertex {
        vertex: usize,
    },
    /// A coordinate beyond [`MAX_COORDINATE`] in magnitude.
    CoordinateOutOfRange {
        vertex: usize,
        value: f64,
    },
    /// A bounding box diagonal below [`MIN_DIAGONAL`].
    TooSmall {
        diagonal: f64,
    },
    DegenerateFace {
        face: usize,
    },
    Open {
        boundary_loops: usize,
        boundary_edges: usize,
        example_edge: [u32; 2],
    },
    NonManifoldEdge {
        edge: [u32; 2],
        faces: usize,
    },
    InconsistentOrientation {
        edge: [u32; 2],
    },
    Disconnected {
        components: usize,
    },
    TooLarge {
        triangles: usize,
    },
}

impl std::fmt::Display for MeshError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MeshError::Empty => write!(f, "mesh has no faces"),
            MeshError::FaceCountsMismatch { declared, supplied } => write!(
                f,
                "face vertex counts add up to {declared} indices but {supplied} face indices were given"
            ),
            MeshError::FaceTooSmall { face, corners } => {
                write!(f, "face {face} has {corners} corners; a face needs at least 3")
            }
            MeshError::IndexOutOfRange { face, index, vertex_count } => write!(
                f,
                "face {face} uses vertex {index}, but the mesh has only {vertex_count} vertices"
            ),
            MeshError::NonFiniteVertex { vertex } => {
                write!(f, "vertex {vertex} has a non-finite coordinate (NaN or infinity)")
            }
            MeshError::CoordinateOutOfRange { vertex, value } => write!(
                f,
                "vertex {vertex} has a coordinate of {value:e}, beyond the supported range of +-{MAX_COORDINATE:e}; scale the mesh down"
            ),
            MeshError::TooSmall { diagonal } => write!(
                f,
                "mesh is only {diagonal:e} across (bounding box diagonal), below the supported {MIN_DIAGONAL:e}; scale the mesh up"
            ),
            MeshError::DegenerateFace { face } => {
                write!(f, "face {face} is degenerate (zero area or a repeated vertex)")
            }
            MeshError::Open { boundary_loops, boundary_edges, example_edge } => write!(
                f,
                "skin has {boundary_loops} boundary loop(s) ({boundary_edges} open edges, e.g. vertices {}-{}); a closed surface is required",
                example_edge[0], example_edge[1]
            ),
            MeshError::NonManifoldEdge { edge, faces } => write!(
                f,
                "edge between vertices {} and {} is shared by {faces} faces; an edge-manifold surface is required",
                edge[0], edge[1]
            ),
            MeshError::InconsistentOrientation { edge } => write!(
                f,
                "faces on both sides of the edge between vertices {} and {} have opposite orientation; flip one side so normals agree",
                edge[0], edge[1]
            ),
            MeshError::TooLarge { triangles } => {
                write!(f, "mesh has {triangles} triangles, more than a 32-bit face index can name")
            }
            MeshError::Disconnected { components } => write!(
                f,
                "skin has {components} separate pieces; one connected surface is required"
            ),
        }
    }
}

impl std::error::Error for MeshError {}

/// A closed, edge-manifold, consistently and outward oriented triangle surface.
#[derive(Debug, Clone)]
pub struct Mesh {
    positions: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    triangle_polygon: Vec<u32>,
    topology: Topology,
    turned_outward: bool,
    /// Built by the first query ([`Mesh::bvh`]), not by validation: skin preparation and
    /// the strict checks need no tree, the cage build and everything after it do.
    bvh: OnceLock<TriangleBvh>,
}

impl Mesh {
    /// Validates and triangulates a polygon mesh.
    ///
    /// `face_counts[f]` corners of face `f` are read in order from `face_indices`.
    pub fn from_polygons(
        positions: &[DVec3],
        face_counts: &[u32],
        face_indices: &[u32],
    ) -> Result<Mesh, MeshError> {
        check_faces(positions.len(), face_counts, face_indices)?;
        check_positions(positions, face_indices)?;
        let (mut triangles, triangle_polygon) =
            triangulate::triangulate(positions, face_counts, face_indices)?;
        let turned_outward = signed_volume(positions, &triangles) < 0.0;
        if turned_outward {
            triangles.iter_mut().for_each(|t| t.swap(1, 2));
        }
        if u32::try_from(triangles.len()).is_err() {
            return Err(MeshError::TooLarge {
                triangles: triangles.len(),
            });
        }
        let topology = Topology::of_closed_surface(positions.len(), &triangles)?;
        Ok(Mesh {
            positions: positions.to_vec(),
            triangles,
            triangle_polygon,
            topology,
            turned_outward,
            bvh: OnceLock::new(),
        })
    }

    /// Validates a triangle mesh.
    pub fn from_triangles(positions: &[DVec3], triangles: &[[u32; 3]]) -> Result<Mesh, MeshError> {
        let counts = vec![3u32; triangles.len()];
        let indices: Vec<u32> = triangles.iter().flatten().copied().collect();
        Mesh::from_polygons(positions, &counts, &indices)
    }

    pub fn positions(&self) -> &[DVec3] {
        &self.positions
    }

    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The input polygon each triangle came from.
    pub fn triangle_polygon(&self) -> &[u32] {
        &self.triangle_polygon
    }

    pub fn topology(&self) -> &Topology {
        &self.topology
    }

    /// Number of handles: 0 for a sphere-like surface.
    pub fn genus(&self) -> usize {
        self.topology.genus()
    }

    /// True when the input faces pointed inward and were reversed.
    pub fn was_turned_outward(&self) -> bool {
        self.turned_outward
    }

    /// Length of the diagonal of the axis-aligned bounding box of the referenced vertices.
    pub fn diagonal(&self) -> f64 {
        let positions = self.positions();
        let (lo, hi) = bounds(
            self.triangles()
                .iter()
                .flatten()
                .map(|&i| positions[i as usize]),
        );
        (hi - lo).length()
    }

    /// The ray, closest-point and inside-test tree over the triangles, built by the first
    /// call (threads that ask at once wait for that one build).
    pub fn bvh(&self) -> &TriangleBvh {
        self.bvh.get_or_init(|| {
            TriangleBvh::of_validated_closed_surface(&self.positions, &self.triangles)
        })
    }

    /// The point with barycentric coordinates `b` on triangle `face`.
    pub fn point_on(&self, face: u32, b: [f64; 3]) -> DVec3 {
        let [i, j, k] = self.triangles()[face as usize];
        let positions = self.positions();
        positions[i as usize] * b[0] + positions[j as usize] * b[1] + positions[k as usize] * b[2]
    }
}

/// Axis-aligned bounds of a point set; (inf, -inf) when empty.
pub fn bounds(points: impl Iterator<Item = DVec3>) -> (DVec3, DVec3) {
    points.fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| {
        (lo.min(p), hi.max(p))
    })
}

/// Volume enclosed by a closed triangle surface, positive when faces point outward.
pub fn signed_volume(positions: &[DVec3], triangles: &[[u32; 3]]) -> f64 {
    triangles
        .iter()
        .map(|&[a, b, c]| {
            let (a, b, c) = (
                positions[a as usize],
                positions[b as usize],
                positions[c as usize],
            );
            a.dot(b.cross(c))
        })
        .sum::<f64>()
        / 6.0
}

fn check_faces(
    vertex_count: usize,
    face_counts: &[u32],
    face_indices: &[u32],
) -> Result<(), MeshError> {
    match face_problems(vertex_count, face_counts, face_indices, 1).first() {
        Some(problem) => Err(problem.clone()),
        None => Ok(()),
    }
}

/// Every problem of the face arrays (no faces, counts that disagree with the indices, faces
/// with fewer than 3 corners, indices out of range), up to `limit` of them.
pub fn face_problems(
    vertex_count: usize,
    face_counts: &[u32],
    face_indices: &[u32],
    limit: usize,
) -> Vec<MeshError> {
    if face_counts.is_empty() {
        return vec![MeshError::Empty];
    }
    let declared: usize = face_counts.iter().map(|&c| c as usize).sum();
    if declared != face_indices.len() {
        return vec![MeshError::FaceCountsMismatch {
            declared,
            supplied: face_indices.len(),
        }];
    }
    let mut problems = Vec::new();
    let mut start = 0usize;
    for (face, &corners) in face_counts.iter().enumerate() {
        if problems.len() >= limit {
            break;
        }
        let corner_indices = &face_indices[start..start + corners as usize];
        start += corners as usize;
        if corners < 3 {
            problems.push(MeshError::FaceTooSmall { face, corners });
        } else if let Some(&index) = corner_indices.iter().find(|&&i| i as usize >= vertex_count) {
            problems.push(MeshError::IndexOutOfRange {
                face,
                index: index as u64,
                vertex_count,
            });
        }
    }
    problems
}

/// Coordinates beyond this magnitude are refused: the size-relative tolerances square
/// lengths (a diagonal of 1e154 squared overflows) and the ray tree stores f32.
pub const MAX_COORDINATE: f64 = 1e15;
/// Meshes whose bounding box diagonal is below this are refused, for the same reasons at
/// the other end (squares of 1e-300 underflow to zero, f32 to subnormals).
pub const MIN_DIAGONAL: f64 = 1e-12;

/// Only vertices that some face uses must be finite and in range; stray unused vertices
/// are ignored. A mesh too large or too small is named as such, never as a degenerate face.
fn check_positions(positions: &[DVec3], face_indices: &[u32]) -> Result<(), MeshError> {
    if let Some(problem) = position_problems(positions, face_indices, 1)
        .into_iter()
        .next()
    {
        return Err(problem);
    }
    let used = used_vertices(positions.len(), face_indices);
    let (lo, hi) = bounds(
        positions
            .iter()
            .enumerate()
            .filter(|(i, _)| used[*i])
            .map(|(_, p)| *p),
    );
    let diagonal = (hi - lo).length();
    if diagonal < MIN_DIAGONAL {
        return Err(MeshError::TooSmall { diagonal });
    }
    Ok(())
}

fn used_vertices(vertex_count: usize, face_indices: &[u32]) -> Vec<bool> {
    let mut used = vec![false; vertex_count];
    face_indices.iter().for_each(|&i| used[i as usize] = true);
    used
}

/// Every vertex that a face uses and that has a non-finite coordinate or one beyond
/// [`MAX_COORDINATE`], up to `limit`. The indices must be in range (see [`face_problems`]).
pub fn position_problems(
    positions: &[DVec3],
    face_indices: &[u32],
    limit: usize,
) -> Vec<MeshError> {
    let used = used_vertices(positions.len(), face_indices);
    positions
        .iter()
        .enumerate()
        .filter(|(i, _)| used[*i])
        .filter_map(|(vertex, p)| {
            if !p.is_finite() {
                return Some(MeshError::NonFiniteVertex { vertex });
            }
            (p.abs().max_element() > MAX_COORDINATE).then(|| {
                let value =
                    [p.x, p.y, p.z]
                        .into_iter()
                        .fold(0.0, |a: f64, c| if c.abs() > a.abs() { c } else { a });
                MeshError::CoordinateOutOfRange { vertex, value }
            })
        })
        .take(limit)
        .collect()
}

#[cfg(test)]
pub(crate) mod test_shapes;

#[cfg(test)]
mod tests {
    use super::test_shapes::*;
    use super::*;

    #[test]
    fn cube_is_closed_genus_zero_and_outward() {
        let (positions, counts, indices) = cube_quads();
        let mesh = Mesh::from_polygons(&positions, &counts, &indices).unwrap();
        assert_eq!(mesh.triangles().len(), 12);
        assert_eq!(mesh.genus(), 0);
        assert!(!mesh.was_turned_outward());
        assert!((signed_volume(mesh.positions(), mesh.triangles()) - 1.0).abs() < 1e-12);
        assert!((mesh.diagonal() - 3f64.sqrt()).abs() < 1e-12);
    }

    /// One far vertex, or the whole skin scaled far up or down, is named as what it is,
    /// never as "face 0 is degenerate".
    #[test]
    fn out_of_range_scales_are_named_not_called_degenerate() {
        let (positions, counts, indices) = cube_quads();
        let mut far = positions.clone();
        far[5] = DVec3::new(0.0, 1e200, 0.0);
        assert_eq!(
            Mesh::from_polygons(&far, &counts, &indices).unwrap_err(),
            MeshError::CoordinateOutOfRange {
                vertex: 5,
                value: 1e200
            }
        );
        for scale in [1e154, 1e300] {
            let scaled: Vec<DVec3> = positions
                .iter()
                .map(|p| *p * scale + DVec3::ONE * scale)
                .collect();
            let error = Mesh::from_polygons(&scaled, &counts, &indices).unwrap_err();
            assert!(
                matches!(error, MeshError::CoordinateOutOfRange { vertex: 0, .. }),
                "{error}"
            );
        }
        let tiny: Vec<DVec3> = positions.iter().map(|p| *p * 1e-300).collect();
        let error = Mesh::from_polygons(&tiny, &counts, &indices).unwrap_err();
        assert!(matches!(error, MeshError::TooSmall { .. }), "{error}");
        assert!(error.to_string().contains("scale the mesh up"));
        for scale in [1e-6, 1e6, 1e12] {
            let scaled: Vec<DVec3> = positions.iter().map(|p| *p * scale).collect();
            Mesh::from_polygons(&scaled, &counts, &indices).unwrap();
        }
    }

    #[test]
    fn inward_cube_is_turned_outward() {
        let (positions, counts, mut indices) = cube_quads();
        indices.chunks_mut(4).for_each(|q| q.reverse());
        let mesh = Mesh::from_polygons(&positions, &counts, &indices).unwrap();
        assert!(mesh.was_turned_outward());
        assert!(signed_volume(mesh.positions(), mesh.triangles()) > 0.0);
    }

    #[test]
    fn open_cube_names_its_boundary() {
        let (positions, mut counts, mut indices) = cube_quads();
        counts.pop();
        indices.truncate(indices.len() - 4);
        let error = Mesh::from_polygons(&positions, &counts, &indices).unwrap_err();
        assert!(
            matches!(
                error,
                MeshError::Open {
                    boundary_loops: 1,
                    boundary_edges: 4,
                    ..
                }
            ),
            "{error:?}"
        );
        assert!(error.to_string().contains("1 boundary loop"));
    }

    #[test]
    fn nan_vertex_is_named() {
        let (mut positions, counts, indices) = cube_quads();
        positions[5].y = f64::NAN;
        assert_eq!(
            Mesh::from_polygons(&positions, &counts, &indices).unwrap_err(),
            MeshError::NonFiniteVertex { vertex: 5 }
        );
    }

    #[test]
    fn index_out_of_range_is_named() {
        let (positions, counts, mut indices) = cube_quads();
        indices[9] = 99;
        assert_eq!(
            Mesh::from_polygons(&positions, &counts, &indices).unwrap_err(),
            MeshError::IndexOutOfRange {
                face: 2,
                index: 99,
                vertex_count: 8
            }
        );
    }

    #[test]
    fn degenerate_face_is_named() {
        let (mut positions, counts, indices) = cube_quads();
        // Collapse the top face (vertices 4..8) to a line.
        positions[6] = positions[4];
        positions[7] = positions[5];
        let error = Mesh::from_polygons(&positions, &counts, &indices).unwrap_err();
        assert!(
            matches!(error, MeshError::DegenerateFace { .. }),
            "{error:?}"
        );
    }

    #[test]
    fn repeated_corner_is_degenerate() {
        let positions = vec![DVec3::ZERO, DVec3::X, DVec3::Y];
        let error = Mesh::from_polygons(&positions, &[3], &[0, 1, 1]).unwrap_err();
        assert_eq!(error, MeshError::DegenerateFace { face: 0 });
    }

    #[test]
    fn counts_must_match_indices() {
        let (positions, counts, mut indices) = cube_quads();
        indices.pop();
        assert!(matches!(
            Mesh::from_polygons(&positions, &counts, &indices),
            Err(MeshError::FaceCountsMismatch { .. })
        ));
        assert_eq!(
            Mesh::from_polygons(&positions, &[], &[]).unwrap_err(),
            MeshError::Empty
        );
        assert!(matches!(
            Mesh::from_polygons(&positions, &[2], &[0, 1]),
            Err(MeshError::FaceTooSmall { .. })
        ));
    }

    #[test]
    fn extra_fin_face_makes_a_non_manifold_edge() {
        let (mut positions, mut counts, mut indices) = cube_quads();
        positions.push(DVec3::new(0.5, -1.0, 0.5));
        counts.push(3);
        indices.extend([0, 1, 8]);
        let error = Mesh::from_polygons(&positions, &counts, &indices).unwrap_err();
        assert!(
            matches!(error, MeshError::NonManifoldEdge { faces: 3, .. }),
            "{error:?}"
        );
    }

    #[test]
    fn one_flipped_face_is_inconsistent() {
        let (positions, counts, mut indices) = cube_quads();
        indices[0..4].reverse();
        let error = Mesh::from_polygons(&positions, &counts, &indices).unwrap_err();
        assert!(
            matches!(error, MeshError::InconsistentOrientation { .. }),
            "{error:?}"
        );
    }

    #[test]
    fn two_cubes_are_disconnected() {
        let (mut positions, mut counts, mut indices) = cube_quads();
        let (p2, c2, i2) = cube_quads();
        positions.extend(p2.iter().map(|p| *p + DVec3::splat(5.0)));
        counts.extend(c2);
        indices.extend(i2.iter().map(|i| i + 8));
        assert_eq!(
            Mesh::from_polygons(&positions, &counts, &indices).unwrap_err(),
            MeshError::Disconnected { components: 2 }
        );
    }

    #[test]
    fn torus_has_genus_one() {
        let (positions, triangles) = torus(12, 8, 2.0, 0.5);
        assert_eq!(
            Mesh::from_triangles(&positions, &triangles)
                .unwrap()
                .genus(),
            1
        );
    }
}
