//! What can be wrong with the inputs of the mean value coordinate stage.

use crate::progress::Cancelled;

/// Why a cage, a point set or a deformation request was rejected. Every variant names the
/// offending element so the user can find it in their data.
#[derive(Debug, Clone, PartialEq)]
pub enum MvcError {
    /// The cage has no vertices or no triangles.
    EmptyCage,
    /// All cage vertices coincide (bounding box diagonal zero).
    DegenerateCage,
    /// A cage vertex coordinate is NaN or infinite.
    NonFiniteCageVertex { index: usize },
    /// A triangle refers to a vertex that does not exist.
    TriangleIndexOutOfRange {
        triangle: usize,
        vertex: u32,
        vertex_count: usize,
    },
    /// A triangle uses the same vertex twice.
    RepeatedTriangleVertex { triangle: usize, vertex: u32 },
    /// The triangles do not form a closed, consistently oriented surface: the edge between
    /// these two vertices is used a different number of times in each direction (a boundary
    /// edge, or neighbouring triangles with opposite orientations).
    OpenCage { edge: [u32; 2] },
    /// There are no points to bind or map.
    EmptyPoints,
    /// A point coordinate is NaN or infinite.
    NonFinitePoint { index: usize },
    /// The weights are undefined at this point in f64 (the point is so far from the cage
    /// that distances overflow, or every triangle of the cage has zero area).
    WeightsUndefined { index: usize },
    /// A deformation cage has a different number of vertices than the bound cage.
    CageVertexCountMismatch { expected: usize, actual: usize },
    /// A deformation cage has a different number of triangles than the bound cage.
    CageTriangleCountMismatch { expected: usize, actual: usize },
    /// A deformation cage's triangle differs from the bound cage's triangle at this index.
    CageTriangleMismatch {
        index: usize,
        expected: [u32; 3],
        actual: [u32; 3],
    },
    /// An output slice has the wrong length.
    OutputLengthMismatch { expected: usize, actual: usize },
    /// The progress callback cancelled the call; no output was produced.
    Cancelled,
}

impl std::fmt::Display for MvcError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use MvcError::*;
        match self {
            EmptyCage => f.write_str("the cage has no vertices or no triangles"),
            DegenerateCage => f.write_str("all cage vertices are at the same position"),
            NonFiniteCageVertex { index } => {
                write!(f, "cage vertex {index} has a NaN or infinite coordinate")
            }
            TriangleIndexOutOfRange { triangle, vertex, vertex_count } => write!(
                f,
                "cage triangle {triangle} refers to vertex {vertex}, but the cage has only {vertex_count} vertices"
            ),
            RepeatedTriangleVertex { triangle, vertex } => {
                write!(f, "cage triangle {triangle} uses vertex {vertex} more than once")
            }
            OpenCage { edge: [a, b] } => write!(
                f,
                "the cage is not a closed, consistently oriented surface: edge {a}-{b} is used a different number of times in each direction"
            ),
            EmptyPoints => f.write_str("there are no points"),
            NonFinitePoint { index } => write!(f, "point {index} has a NaN or infinite coordinate"),
            WeightsUndefined { index } => write!(
                f,
                "mean value weights are undefined at point {index} (too far from the cage for f64, or the cage has no area)"
            ),
            CageVertexCountMismatch { expected, actual } => write!(
                f,
                "the cage has {actual} vertices but the binding was made with a cage of {expected} vertices"
            ),
            CageTriangleCountMismatch { expected, actual } => write!(
                f,
                "the cage has {actual} triangles but the binding was made with a cage of {expected} triangles"
            ),
            CageTriangleMismatch { index, expected, actual } => write!(
                f,
                "cage triangle {index} is {actual:?} but the binding was made with {expected:?}: the connectivity differs"
            ),
            OutputLengthMismatch { expected, actual } => {
                write!(f, "the output holds {actual} elements but {expected} are needed")
            }
            Cancelled => f.write_str("cancelled by the progress callback"),
        }
    }
}

impl std::error::Error for MvcError {}

impl From<Cancelled> for MvcError {
    fn from(_: Cancelled) -> Self {
        MvcError::Cancelled
    }
}
