//! `cagecast_status`: one result code for every call; codes are never reused. The type is a
//! 32-bit signed integer in the header (`#[repr(i32)]`), whatever the C compiler's enum width.

use crate::cage::CageError;
use crate::mesh::MeshError;
use crate::metrics::MetricsError;
use crate::mvc::MvcError;
use crate::prepare::PrepareProblem;
use crate::skeleton::SkeletonError;
use crate::sphere::SphereError;
use crate::Error;

/// Result of every fallible cagecast call. `CAGECAST_OK` is 0; every other code has a
/// message from `cagecast_last_error()` on the calling thread that names the offending element.
#[allow(non_camel_case_types)]
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum cagecast_status {
    CAGECAST_OK = 0,
    /// A required pointer argument was NULL.
    CAGECAST_NULL_ARGUMENT = 1,
    /// An argument is out of its documented range (options, counts, sizes).
    CAGECAST_INVALID_ARGUMENT = 2,
    /// An output buffer is smaller than the documented size.
    CAGECAST_BUFFER_TOO_SMALL = 3,
    /// The loaded library is not compatible with the header the host was compiled against
    /// (`cagecast_version_check`): another major version, or an older minor one.
    CAGECAST_VERSION_MISMATCH = 4,
    /// No joint of the skeleton has the name asked for (`cagecast_skeleton_find_joint`).
    CAGECAST_JOINT_NOT_FOUND = 5,
    /// The mesh has no faces, or face counts and indices disagree, or a face has < 3 corners.
    CAGECAST_MALFORMED_MESH = 10,
    /// A face uses a vertex index past the end of the positions.
    CAGECAST_INDEX_OUT_OF_RANGE = 11,
    /// A vertex used by a face has a NaN or infinite coordinate.
    CAGECAST_NON_FINITE_VERTEX = 12,
    /// A face has zero area or repeats a vertex.
    CAGECAST_DEGENERATE_FACE = 13,
    /// The surface has boundary edges; a closed surface is required.
    CAGECAST_OPEN_SURFACE = 14,
    /// An edge is shared by more than two faces.
    CAGECAST_NON_MANIFOLD_EDGE = 15,
    /// Neighbouring faces disagree in orientation.
    CAGECAST_INCONSISTENT_ORIENTATION = 16,
    /// The surface has more than one connected piece.
    CAGECAST_DISCONNECTED_SURFACE = 17,
    /// Preparation: no piece of the skin encloses the cage skeleton's joints.
    CAGECAST_NO_BODY = 18,
    /// Preparation: a hole cannot be closed (its cap would cross the skin, or two holes
    /// meet at a vertex).
    CAGECAST_HOLE_NOT_CLOSABLE = 19,
    /// The skeleton's joint arrays are empty, of different lengths, or not finite.
    CAGECAST_MALFORMED_SKELETON = 30,
    /// A parent index is neither -1 nor a joint index.
    CAGECAST_PARENT_OUT_OF_RANGE = 31,
    /// The parents form a cycle.
    CAGECAST_SKELETON_CYCLE = 32,
    /// The skeleton has no root or more than one.
    CAGECAST_ROOT_COUNT = 33,
    /// An end joint index or name is not a joint of the skeleton.
    CAGECAST_UNKNOWN_END_JOINT = 34,
    /// The end joints do not describe a branching cage skeleton (duplicates, one on another's
    /// path, the root, fewer than one junction).
    CAGECAST_BAD_END_JOINTS = 35,
    /// A retarget's template and target bodies have different parts (a tail or an arm on one
    /// side only); the message names the part and its joints.
    CAGECAST_BODIES_DIFFER = 36,
    /// A joint of the cage skeleton lies outside the skin.
    CAGECAST_JOINT_OUTSIDE_SKIN = 40,
    /// A cage ray found no skin: the skin does not enclose the skeleton there.
    CAGECAST_RAY_MISSED_SKIN = 41,
    /// The skin is not genus 0 (it has handles); the message gives their number. No call of
    /// 1.3 returns it: the repair works in 3D on such a skin.
    CAGECAST_NOT_GENUS_ZERO = 50,
    /// The spherical parameterization of the skin could not be completed (the message says why).
    CAGECAST_SPHERE_MAP_FAILED = 51,
    /// A repair ended with cage faces that still intersect or touch (or degenerate faces): the
    /// repaired cage and the report are written all the same (the best cage found, for a host
    /// to show) and the message names the remaining pairs (0-based face indices, 0-based rig
    /// joint indices of their vertices). Not a success: the cage is not fit for a mapping.
    CAGECAST_REPAIR_INCOMPLETE = 52,
    /// Two cages (or a cage and a binding) have different vertex counts or triangles.
    CAGECAST_CONNECTIVITY_MISMATCH = 60,
    /// A point to bind, map or measure has a NaN or infinite coordinate.
    CAGECAST_NON_FINITE_POINT = 61,
    /// There are no points to bind, map or measure.
    CAGECAST_EMPTY_POINTS = 62,
    /// Cage positions or triangles handed in are unusable (non-finite, out of range, open).
    CAGECAST_MALFORMED_CAGE = 63,
    /// Mean value weights are undefined at a point (far beyond f64 range from the cage).
    CAGECAST_WEIGHTS_UNDEFINED = 64,
    /// A cage handed in by the host has boundary edges (it must be closed).
    CAGECAST_HOST_CAGE_OPEN = 65,
    /// An edge of a cage handed in by the host is shared by more than two triangles.
    CAGECAST_HOST_CAGE_NON_MANIFOLD = 66,
    /// Neighbouring triangles of a cage handed in by the host disagree in orientation.
    CAGECAST_HOST_CAGE_INCONSISTENT_ORIENTATION = 67,
    /// A cage handed in by the host is consistently oriented but inside out (its triangles
    /// face inward: negative enclosed volume); reverse every triangle.
    CAGECAST_HOST_CAGE_INSIDE_OUT = 68,
    /// Preparation: several pieces of the skin each enclose part of the cage skeleton.
    CAGECAST_SEVERAL_BODIES = 70,
    /// Preparation: a piece of the skin is one-sided (a Moebius band) and cannot be oriented.
    CAGECAST_NON_ORIENTABLE_SURFACE = 71,
    /// A triangle soup handed to an inside/outside query or an envelope has no triangles.
    CAGECAST_EMPTY_SOUP = 80,
    /// Every part of a triangle soup is flat: it encloses no volume, nothing is inside.
    CAGECAST_SOUP_WITHOUT_VOLUME = 81,
    /// No voxel centre of the envelope grid is inside the parts (all thinner than a voxel).
    CAGECAST_ENVELOPE_NOTHING_INSIDE = 82,
    /// The envelope grid would be too large; lower the resolution.
    CAGECAST_ENVELOPE_GRID_TOO_LARGE = 83,
    /// The envelope surface failed its own validation (an internal error; the message says why).
    CAGECAST_ENVELOPE_FAILED = 84,
    /// The progress callback returned false; no output was produced.
    CAGECAST_CANCELLED = 90,
    /// An internal error was caught at the API boundary; please report it with the input.
    CAGECAST_INTERNAL_ERROR = 99,
}

impl cagecast_status {
    /// The status an error maps to.
    pub fn of(error: &Error) -> cagecast_status {
        use cagecast_status::*;
        match error {
            Error::Mesh(e) => match e {
                MeshError::Empty
                | MeshError::FaceCountsMismatch { .. }
                | MeshError::FaceTooSmall { .. }
                | MeshError::TooLarge { .. }
                | MeshError::CoordinateOutOfRange { .. }
                | MeshError::TooSmall { .. } => CAGECAST_MALFORMED_MESH,
                MeshError::IndexOutOfRange { .. } => CAGECAST_INDEX_OUT_OF_RANGE,
                MeshError::NonFiniteVertex { .. } => CAGECAST_NON_FINITE_VERTEX,
                MeshError::DegenerateFace { .. } => CAGECAST_DEGENERATE_FACE,
                MeshError::Open { .. } => CAGECAST_OPEN_SURFACE,
                MeshError::NonManifoldEdge { .. } => CAGECAST_NON_MANIFOLD_EDGE,
                MeshError::InconsistentOrientation { .. } => CAGECAST_INCONSISTENT_ORIENTATION,
                MeshError::Disconnected { .. } => CAGECAST_DISCONNECTED_SURFACE,
            },
            Error::Skeleton(e) => match e {
                SkeletonError::Empty
                | SkeletonError::LengthMismatch { .. }
                | SkeletonError::NonFiniteJoint { .. }
                | SkeletonError::JointOutOfRange { .. }
                | SkeletonError::AllJointsCoincide { .. }
                | SkeletonError::DuplicateName { .. } => CAGECAST_MALFORMED_SKELETON,
                SkeletonError::ParentOutOfRange { .. } => CAGECAST_PARENT_OUT_OF_RANGE,
                SkeletonError::Cycle { .. } => CAGECAST_SKELETON_CYCLE,
                SkeletonError::NoRoot | SkeletonError::MultipleRoots { .. } => CAGECAST_ROOT_COUNT,
                SkeletonError::UnknownEndJoint { .. }
                | SkeletonError::EndJointOutOfRange { .. } => CAGECAST_UNKNOWN_END_JOINT,
                SkeletonError::NoEndJoints
                | SkeletonError::DuplicateEndJoint { .. }
                | SkeletonError::EndJointOnPath { .. }
                | SkeletonError::EndJointIsRoot { .. }
                | SkeletonError::NoJunction
                | SkeletonError::TooManyLinks { .. } => CAGECAST_BAD_END_JOINTS,
            },
            Error::Cage(e) => match e {
                CageError::InvalidOptions(_) => CAGECAST_INVALID_ARGUMENT,
                CageError::JointOutsideSkin { .. } => CAGECAST_JOINT_OUTSIDE_SKIN,
                CageError::RayMissedSkin { .. } => CAGECAST_RAY_MISSED_SKIN,
                CageError::TooManyVertices { .. } => CAGECAST_INVALID_ARGUMENT,
                CageError::BodiesDiffer(_) => CAGECAST_BODIES_DIFFER,
                CageError::Cancelled => CAGECAST_CANCELLED,
            },
            Error::Mvc(e) => match e {
                MvcError::EmptyPoints => CAGECAST_EMPTY_POINTS,
                MvcError::NonFinitePoint { .. } => CAGECAST_NON_FINITE_POINT,
                MvcError::WeightsUndefined { .. } => CAGECAST_WEIGHTS_UNDEFINED,
                MvcError::CageVertexCountMismatch { .. }
                | MvcError::CageTriangleCountMismatch { .. }
                | MvcError::CageTriangleMismatch { .. } => CAGECAST_CONNECTIVITY_MISMATCH,
                MvcError::OutputLengthMismatch { .. } => CAGECAST_BUFFER_TOO_SMALL,
                MvcError::Cancelled => CAGECAST_CANCELLED,
                MvcError::EmptyCage
                | MvcError::DegenerateCage
                | MvcError::NonFiniteCageVertex { .. }
                | MvcError::TriangleIndexOutOfRange { .. }
                | MvcError::RepeatedTriangleVertex { .. }
                | MvcError::OpenCage { .. } => CAGECAST_MALFORMED_CAGE,
            },
            Error::Metrics(e) => match e {
                MetricsError::NonFinitePoint { .. } => CAGECAST_NON_FINITE_POINT,
                MetricsError::Cancelled => CAGECAST_CANCELLED,
                _ => CAGECAST_INVALID_ARGUMENT,
            },
            Error::Sphere(e) => match e {
                SphereError::NotGenusZero { .. } => CAGECAST_NOT_GENUS_ZERO,
                SphereError::Cancelled => CAGECAST_CANCELLED,
                SphereError::NotClosed { .. } => CAGECAST_OPEN_SURFACE,
                SphereError::NonManifoldEdge { .. } | SphereError::NonManifoldVertex { .. } => {
                    CAGECAST_NON_MANIFOLD_EDGE
                }
                SphereError::InconsistentOrientation { .. } => CAGECAST_INCONSISTENT_ORIENTATION,
                SphereError::NotConnected { .. } => CAGECAST_DISCONNECTED_SURFACE,
                SphereError::NonFinitePosition { .. } => CAGECAST_NON_FINITE_VERTEX,
                SphereError::IndexOutOfRange { .. } => CAGECAST_INDEX_OUT_OF_RANGE,
                SphereError::DegenerateFace { .. } => CAGECAST_DEGENERATE_FACE,
                SphereError::UnreferencedVertex { .. } | SphereError::TooFewVertices { .. } => {
                    CAGECAST_MALFORMED_MESH
                }
                SphereError::SimplificationFailed { .. }
                | SphereError::PlacementFailed { .. }
                | SphereError::DidNotConverge { .. } => CAGECAST_SPHERE_MAP_FAILED,
            },
            Error::Prepare(e) => match e.problems.first() {
                Some(problem) => cagecast_status::of_problem(problem),
                None => CAGECAST_INTERNAL_ERROR,
            },
            Error::Cancelled => CAGECAST_CANCELLED,
            Error::Argument(_) => CAGECAST_INVALID_ARGUMENT,
        }
    }

    /// The status of one problem preparation cannot fix.
    fn of_problem(problem: &PrepareProblem) -> cagecast_status {
        use cagecast_status::*;
        match problem {
            PrepareProblem::Mesh(e) => cagecast_status::of(&Error::Mesh(e.clone())),
            PrepareProblem::NonOrientable { .. } => CAGECAST_NON_ORIENTABLE_SURFACE,
            PrepareProblem::PinchedBoundary { .. } | PrepareProblem::CapCrossesSurface { .. } => {
                CAGECAST_HOLE_NOT_CLOSABLE
            }
            PrepareProblem::NoBody { .. } => CAGECAST_NO_BODY,
            PrepareProblem::SeveralBodies { .. } => CAGECAST_SEVERAL_BODIES,
            PrepareProblem::JointOutside { .. } => CAGECAST_JOINT_OUTSIDE_SKIN,
        }
    }

    /// The constant's name, e.g. `"CAGECAST_OPEN_SURFACE"`.
    pub fn name(self) -> &'static str {
        use cagecast_status::*;
        match self {
            CAGECAST_OK => "CAGECAST_OK",
            CAGECAST_NULL_ARGUMENT => "CAGECAST_NULL_ARGUMENT",
            CAGECAST_INVALID_ARGUMENT => "CAGECAST_INVALID_ARGUMENT",
            CAGECAST_BUFFER_TOO_SMALL => "CAGECAST_BUFFER_TOO_SMALL",
            CAGECAST_VERSION_MISMATCH => "CAGECAST_VERSION_MISMATCH",
            CAGECAST_JOINT_NOT_FOUND => "CAGECAST_JOINT_NOT_FOUND",
            CAGECAST_MALFORMED_MESH => "CAGECAST_MALFORMED_MESH",
            CAGECAST_INDEX_OUT_OF_RANGE => "CAGECAST_INDEX_OUT_OF_RANGE",
            CAGECAST_NON_FINITE_VERTEX => "CAGECAST_NON_FINITE_VERTEX",
            CAGECAST_DEGENERATE_FACE => "CAGECAST_DEGENERATE_FACE",
            CAGECAST_OPEN_SURFACE => "CAGECAST_OPEN_SURFACE",
            CAGECAST_NON_MANIFOLD_EDGE => "CAGECAST_NON_MANIFOLD_EDGE",
            CAGECAST_INCONSISTENT_ORIENTATION => "CAGECAST_INCONSISTENT_ORIENTATION",
            CAGECAST_DISCONNECTED_SURFACE => "CAGECAST_DISCONNECTED_SURFACE",
            CAGECAST_NO_BODY => "CAGECAST_NO_BODY",
            CAGECAST_HOLE_NOT_CLOSABLE => "CAGECAST_HOLE_NOT_CLOSABLE",
            CAGECAST_MALFORMED_SKELETON => "CAGECAST_MALFORMED_SKELETON",
            CAGECAST_PARENT_OUT_OF_RANGE => "CAGECAST_PARENT_OUT_OF_RANGE",
            CAGECAST_SKELETON_CYCLE => "CAGECAST_SKELETON_CYCLE",
            CAGECAST_ROOT_COUNT => "CAGECAST_ROOT_COUNT",
            CAGECAST_UNKNOWN_END_JOINT => "CAGECAST_UNKNOWN_END_JOINT",
            CAGECAST_BAD_END_JOINTS => "CAGECAST_BAD_END_JOINTS",
            CAGECAST_BODIES_DIFFER => "CAGECAST_BODIES_DIFFER",
            CAGECAST_JOINT_OUTSIDE_SKIN => "CAGECAST_JOINT_OUTSIDE_SKIN",
            CAGECAST_RAY_MISSED_SKIN => "CAGECAST_RAY_MISSED_SKIN",
            CAGECAST_NOT_GENUS_ZERO => "CAGECAST_NOT_GENUS_ZERO",
            CAGECAST_SPHERE_MAP_FAILED => "CAGECAST_SPHERE_MAP_FAILED",
            CAGECAST_REPAIR_INCOMPLETE => "CAGECAST_REPAIR_INCOMPLETE",
            CAGECAST_CONNECTIVITY_MISMATCH => "CAGECAST_CONNECTIVITY_MISMATCH",
            CAGECAST_NON_FINITE_POINT => "CAGECAST_NON_FINITE_POINT",
            CAGECAST_EMPTY_POINTS => "CAGECAST_EMPTY_POINTS",
            CAGECAST_MALFORMED_CAGE => "CAGECAST_MALFORMED_CAGE",
            CAGECAST_WEIGHTS_UNDEFINED => "CAGECAST_WEIGHTS_UNDEFINED",
            CAGECAST_HOST_CAGE_OPEN => "CAGECAST_HOST_CAGE_OPEN",
            CAGECAST_HOST_CAGE_NON_MANIFOLD => "CAGECAST_HOST_CAGE_NON_MANIFOLD",
            CAGECAST_HOST_CAGE_INCONSISTENT_ORIENTATION => {
                "CAGECAST_HOST_CAGE_INCONSISTENT_ORIENTATION"
            }
            CAGECAST_HOST_CAGE_INSIDE_OUT => "CAGECAST_HOST_CAGE_INSIDE_OUT",
            CAGECAST_SEVERAL_BODIES => "CAGECAST_SEVERAL_BODIES",
            CAGECAST_NON_ORIENTABLE_SURFACE => "CAGECAST_NON_ORIENTABLE_SURFACE",
            CAGECAST_EMPTY_SOUP => "CAGECAST_EMPTY_SOUP",
            CAGECAST_SOUP_WITHOUT_VOLUME => "CAGECAST_SOUP_WITHOUT_VOLUME",
            CAGECAST_ENVELOPE_NOTHING_INSIDE => "CAGECAST_ENVELOPE_NOTHING_INSIDE",
            CAGECAST_ENVELOPE_GRID_TOO_LARGE => "CAGECAST_ENVELOPE_GRID_TOO_LARGE",
            CAGECAST_ENVELOPE_FAILED => "CAGECAST_ENVELOPE_FAILED",
            CAGECAST_CANCELLED => "CAGECAST_CANCELLED",
            CAGECAST_INTERNAL_ERROR => "CAGECAST_INTERNAL_ERROR",
        }
    }

    /// All codes, for `cagecast_status_name` lookups by number.
    pub const ALL: [cagecast_status; 46] = {
        use cagecast_status::*;
        [
            CAGECAST_OK,
            CAGECAST_NULL_ARGUMENT,
            CAGECAST_INVALID_ARGUMENT,
            CAGECAST_BUFFER_TOO_SMALL,
            CAGECAST_VERSION_MISMATCH,
            CAGECAST_JOINT_NOT_FOUND,
            CAGECAST_MALFORMED_MESH,
            CAGECAST_INDEX_OUT_OF_RANGE,
            CAGECAST_NON_FINITE_VERTEX,
            CAGECAST_DEGENERATE_FACE,
            CAGECAST_OPEN_SURFACE,
            CAGECAST_NON_MANIFOLD_EDGE,
            CAGECAST_INCONSISTENT_ORIENTATION,
            CAGECAST_DISCONNECTED_SURFACE,
            CAGECAST_NO_BODY,
            CAGECAST_HOLE_NOT_CLOSABLE,
            CAGECAST_MALFORMED_SKELETON,
            CAGECAST_PARENT_OUT_OF_RANGE,
            CAGECAST_SKELETON_CYCLE,
            CAGECAST_ROOT_COUNT,
            CAGECAST_UNKNOWN_END_JOINT,
            CAGECAST_BAD_END_JOINTS,
            CAGECAST_BODIES_DIFFER,
            CAGECAST_JOINT_OUTSIDE_SKIN,
            CAGECAST_RAY_MISSED_SKIN,
            CAGECAST_NOT_GENUS_ZERO,
            CAGECAST_SPHERE_MAP_FAILED,
            CAGECAST_REPAIR_INCOMPLETE,
            CAGECAST_CONNECTIVITY_MISMATCH,
            CAGECAST_NON_FINITE_POINT,
            CAGECAST_EMPTY_POINTS,
            CAGECAST_MALFORMED_CAGE,
            CAGECAST_WEIGHTS_UNDEFINED,
            CAGECAST_HOST_CAGE_OPEN,
            CAGECAST_HOST_CAGE_NON_MANIFOLD,
            CAGECAST_HOST_CAGE_INCONSISTENT_ORIENTATION,
            CAGECAST_HOST_CAGE_INSIDE_OUT,
            CAGECAST_SEVERAL_BODIES,
            CAGECAST_NON_ORIENTABLE_SURFACE,
            CAGECAST_EMPTY_SOUP,
            CAGECAST_SOUP_WITHOUT_VOLUME,
            CAGECAST_ENVELOPE_NOTHING_INSIDE,
            CAGECAST_ENVELOPE_GRID_TOO_LARGE,
            CAGECAST_ENVELOPE_FAILED,
            CAGECAST_CANCELLED,
            CAGECAST_INTERNAL_ERROR,
        ]
    };
}
