//! [`Solid`]: the one inside/outside answer for any triangles — a closed skin, a skin with
//! holes, or a soup of overlapping, open or inconsistently oriented parts.
//!
//! The parts are oriented first ([`super::part_orientation`]), then a point is inside when
//! the generalized winding number of all triangles there is at least 1/2 (Jacobson et al.
//! 2013), evaluated hierarchically ([`TriangleBvh::winding_number`], Barill et al. 2018).
//! Overlapping parts sum (2 in the overlap), a hole lowers the number only near itself, so a
//! point deep in a head with open eye sockets stays inside.
//!
//! Error bound: the hierarchical number differs from the exact sum by at most
//! [`WINDING_ERROR_BOUND`] (tested on the sample skin, the skin with holes and a soup, for
//! points near and far). Points whose exact number is within that bound of 1/2 — only near
//! holes and open rims — may be classified either way.

use super::part_orientation::orient_parts;
use super::{triangle_corners, RaycastError, TriangleBvh};
use glam::DVec3;

/// Largest difference between [`Solid::winding_number`] and the exact sum over all triangles
/// (measured: 0.038 at worst over the 61,864 muscle vertices inside the template skin,
/// `cargo bench --bench winding`).
pub const WINDING_ERROR_BOUND: f64 = 0.05;

/// A part spanning less volume than this times the cube of the soup's diagonal is flat.
const RELATIVE_FLAT_VOLUME: f64 = 1e-12;

/// What is wrong with the triangles handed to [`Solid::new`].
#[derive(Debug, Clone, PartialEq)]
pub enum SolidError {
    /// No triangles at all.
    Empty,
    /// A vertex used by a triangle has a NaN or infinite coordinate.
    NonFiniteVertex { vertex: usize, position: [f64; 3] },
    /// A triangle corner names a vertex that does not exist.
    VertexIndexOutOfRange {
        triangle: usize,
        corner: usize,
        index: u32,
        vertex_count: usize,
    },
    /// Every part is flat (or all triangles are degenerate): nothing has an inside.
    NoVolume { parts: usize },
    /// More triangles than a `u32` face index can name.
    TooManyTriangles { count: usize },
}

impl std::fmt::Display for SolidError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolidError::Empty => write!(f, "the triangle soup is empty: there is no inside to test"),
            SolidError::NonFiniteVertex { vertex, position } => {
                write!(f, "vertex {vertex} (0-based) has a non-finite position {position:?}")
            }
            SolidError::VertexIndexOutOfRange { triangle, corner, index, vertex_count } => write!(
                f,
                "triangle {triangle} (0-based) corner {corner} uses vertex {index}, but there are only {vertex_count} vertices"
            ),
            SolidError::NoVolume { parts } => write!(
                f,
                "all {parts} part(s) of the triangle soup are flat: they enclose no volume, so nothing is inside"
            ),
            SolidError::TooManyTriangles { count } => {
                write!(f, "{count} triangles are more than a 32-bit index can name")
            }
        }
    }
}

impl std::error::Error for SolidError {}

impl From<RaycastError> for SolidError {
    fn from(error: RaycastError) -> Self {
        match error {
            RaycastError::NoTriangles => SolidError::Empty,
            RaycastError::NonFiniteVertex { vertex, position } => {
                SolidError::NonFiniteVertex { vertex, position }
            }
            RaycastError::VertexIndexOutOfRange {
                triangle,
                corner,
                index,
                vertex_count,
            } => SolidError::VertexIndexOutOfRange {
                triangle,
                corner,
                index,
                vertex_count,
            },
            RaycastError::TooManyTriangles { count } => SolidError::TooManyTriangles { count },
        }
    }
}

/// Inside/outside queries over oriented triangles; `Send + Sync`.
#[derive(Debug, Clone)]
pub struct Solid {
    bvh: TriangleBvh,
    parts: usize,
    turned_triangles: usize,
    open_edges: Vec<[DVec3; 2]>,
}

impl Solid {
    /// Orients the parts of `triangles` (corner indices into `positions`) and builds the tree.
    pub fn new(positions: &[DVec3], triangles: &[[u32; 3]]) -> Result<Solid, SolidError> {
        triangle_corners(positions, triangles)?;
        let oriented = orient_parts(positions, triangles);
        let (lower, upper) =
            crate::mesh::bounds(triangles.iter().flatten().map(|&v| positions[v as usize]));
        let flat = RELATIVE_FLAT_VOLUME * lower.distance(upper).powi(3);
        let parts = oriented.part_volumes.len();
        if oriented.part_volumes.iter().all(|&v| v <= flat) {
            return Err(SolidError::NoVolume { parts });
        }
        Ok(Solid {
            bvh: TriangleBvh::new(positions, &oriented.triangles)?,
            parts,
            turned_triangles: oriented.turned_triangles,
            open_edges: oriented
                .open_edges
                .iter()
                .map(|e| e.map(|v| positions[v as usize]))
                .collect(),
        })
    }

    /// Generalized winding number at `p` (about 1 inside one part, 2 where two overlap, 0
    /// outside), within [`WINDING_ERROR_BOUND`] of the exact sum.
    pub fn winding_number(&self, p: DVec3) -> f64 {
        self.bvh.winding_number(p)
    }

    /// True when `p` is inside: winding number >= 1/2. Non-finite points are outside.
    pub fn contains(&self, p: DVec3) -> bool {
        self.bvh.contains(p)
    }

    /// The tree over the oriented triangles (closest points, rays).
    pub fn bvh(&self) -> &TriangleBvh {
        &self.bvh
    }

    /// Number of parts (triangles joined through shared edges after welding).
    pub fn part_count(&self) -> usize {
        self.parts
    }

    /// The rims of open parts and holes: edges along which the oriented triangles do not
    /// cancel out. Empty when every part is closed; then the winding number is constant
    /// along any path that crosses no triangle.
    pub fn open_edges(&self) -> &[[DVec3; 2]] {
        &self.open_edges
    }

    /// How many triangles were turned to agree with their part's outward orientation.
    pub fn turned_triangles(&self) -> usize {
        self.turned_triangles
    }
}

#[cfg(test)]
mod tests;
