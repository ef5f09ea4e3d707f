//! The crate-wide error: one enum over every stage's own error type.

use crate::cage::CageError;
use crate::mesh::MeshError;
use crate::metrics::MetricsError;
use crate::mvc::MvcError;
use crate::prepare::PrepareError;
use crate::skeleton::SkeletonError;
use crate::sphere::SphereError;

/// Any failure of a cagecast call. The message of each variant says what is wrong with the
/// caller's mesh, rig or arguments.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    Mesh(MeshError),
    Skeleton(SkeletonError),
    Cage(CageError),
    Mvc(MvcError),
    Metrics(MetricsError),
    Sphere(SphereError),
    /// What skin or rig preparation found and could not fix.
    Prepare(PrepareError),
    /// A progress callback cancelled the call; no output was produced.
    Cancelled,
    /// A caller error that is not about geometry: a NULL pointer, a short buffer, a bad option.
    Argument(String),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Mesh(e) => e.fmt(f),
            Error::Skeleton(e) => e.fmt(f),
            Error::Cage(e) => e.fmt(f),
            Error::Mvc(e) => e.fmt(f),
            Error::Metrics(e) => e.fmt(f),
            Error::Sphere(e) => e.fmt(f),
            Error::Prepare(e) => e.fmt(f),
            Error::Cancelled => {
                f.write_str("cancelled by the progress callback; no output was produced")
            }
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
        match e {
            CageError::Cancelled => Error::Cancelled,
            e => Error::Cage(e),
        }
    }
}

impl From<MvcError> for Error {
    fn from(e: MvcError) -> Self {
        match e {
            MvcError::Cancelled => Error::Cancelled,
            e => Error::Mvc(e),
        }
    }
}

impl From<MetricsError> for Error {
    fn from(e: MetricsError) -> Self {
        match e {
            MetricsError::Cancelled => Error::Cancelled,
            e => Error::Metrics(e),
        }
    }
}

impl From<SphereError> for Error {
    fn from(e: SphereError) -> Self {
        match e {
            SphereError::Cancelled => Error::Cancelled,
            e => Error::Sphere(e),
        }
    }
}

impl From<PrepareError> for Error {
    fn from(e: PrepareError) -> Self {
        Error::Prepare(e)
    }
}

impl From<crate::progress::Cancelled> for Error {
    fn from(_: crate::progress::Cancelled) -> Self {
        Error::Cancelled
    }
}
