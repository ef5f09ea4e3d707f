//! The crate-wide error: one enum over every stage's own error type.

use crate::cage::CageError;
use crate::mesh::MeshError;
use crate::skeleton::SkeletonError;

/// Any failure of a cagecast call. The message of each variant says what is wrong with the
/// caller's mesh, rig or arguments.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    Mesh(MeshError),
    Skeleton(SkeletonError),
    Cage(CageError),
    /// A caller error that is not about geometry: a NULL pointer, a short buffer, a bad option.
    Argument(String),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Mesh(e) => e.fmt(f),
            Error::Skeleton(e) => e.fmt(f),
            Error::Cage(e) => e.fmt(f),
            Error::Argument(message) => f.write_str(message),
        }
    }
}

impl std::error::Error for Error {}

impl From<MeshError> for Error {
    fn from(e: MeshError) -> Self {
        Error::Mesh(e)
    }
}

impl From<SkeletonError> for Error {
    fn from(e: SkeletonError) -> Self {
        Error::Skeleton(e)
    }
}

impl From<CageError> for Error {
    fn from(e: CageError) -> Self {
        Error::Cage(e)
    }
}

impl From<crate::progress::Cancelled> for Error {
    fn from(_: crate::progress::Cancelled) -> Self {
        Error::Cage(CageError::Cancelled)
    }
}
