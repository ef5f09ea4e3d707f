//! The rest skeleton: joint positions and parents, validated, and the cage skeleton derived
//! from it (see [`CageSkeleton`]).

mod cage_skeleton;
pub mod end_joints;

pub use cage_skeleton::{CageSkeleton, JointKind, MAX_LINKS};

use glam::DVec3;

/// What is wrong with a rig; every variant names the offending joint.
#[derive(Debug, Clone, PartialEq)]
pub enum SkeletonError {
    Empty,
    LengthMismatch {
        positions: usize,
        parents: usize,
        names: usize,
    },
    NonFiniteJoint {
        joint: String,
    },
    /// A coordinate beyond [`MAX_JOINT_COORDINATE`] in magnitude.
    JointOutOfRange {
        joint: String,
        value: f64,
    },
    /// Two or more joints, all at one point: no bone has a length.
    AllJointsCoincide {
        joints: usize,
    },
    DuplicateName {
        name: String,
        first: usize,
        second: usize,
    },
    ParentOutOfRange {
        joint: String,
        parent: i64,
        joint_count: usize,
    },
    NoRoot,
    MultipleRoots {
        first: String,
        second: String,
    },
    Cycle {
        joint: String,
    },
    NoEndJoints,
    UnknownEndJoint {
        name: String,
    },
    EndJointOutOfRange {
        index: i64,
        joint_count: usize,
    },
    DuplicateEndJoint {
        joint: String,
    },
    EndJointOnPath {
        end: String,
        beyond: String,
    },
    EndJointIsRoot {
        joint: String,
    },
    NoJunction,
    TooManyLinks {
        joint: String,
        links: usize,
        max: usize,
    },
}

impl std::fmt::Display for SkeletonError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SkeletonError::Empty => write!(f, "skeleton has no joints"),
            SkeletonError::LengthMismatch { positions, parents, names } => write!(
                f,
                "skeleton has {positions} positions, {parents} parents and {names} names; they must match"
            ),
            SkeletonError::NonFiniteJoint { joint } => write!(f, "joint {joint} has a non-finite position"),
            SkeletonError::JointOutOfRange { joint, value } => write!(
                f,
                "joint {joint} has a coordinate of {value:e}, beyond the supported range of +-{MAX_JOINT_COORDINATE:e}"
            ),
            SkeletonError::AllJointsCoincide { joints } => write!(
                f,
                "all {joints} joints are at one point, so no bone has a length; give the joints their rest positions"
            ),
            SkeletonError::DuplicateName { name, first, second } => write!(
                f,
                "joints {first} and {second} (0-based) are both named '{name}'; joint names must be unique"
            ),
            SkeletonError::ParentOutOfRange { joint, parent, joint_count } => write!(
                f,
                "joint {joint} has parent index {parent}, but the skeleton has {joint_count} joints (use -1 for the root)"
            ),
            SkeletonError::NoRoot => write!(f, "skeleton has no root joint (parent -1)"),
            SkeletonError::MultipleRoots { first, second } => {
                write!(f, "skeleton has more than one root: {first} and {second}; one root is required")
            }
            SkeletonError::Cycle { joint } => write!(f, "joint {joint} is its own ancestor (a cycle of parents)"),
            SkeletonError::NoEndJoints => write!(f, "no end joints were given"),
            SkeletonError::UnknownEndJoint { name } => write!(f, "end joint '{name}' is not a joint of the skeleton"),
            SkeletonError::EndJointOutOfRange { index, joint_count } => {
                write!(f, "end joint index {index} is out of range; the skeleton has {joint_count} joints")
            }
            SkeletonError::DuplicateEndJoint { joint } => write!(f, "end joint {joint} is given twice"),
            SkeletonError::EndJointOnPath { end, beyond } => write!(
                f,
                "end joint {end} lies on the path from the root to end joint {beyond}; end joints must be leaves of the cage skeleton"
            ),
            SkeletonError::EndJointIsRoot { joint } => {
                write!(f, "end joint {joint} is the root of the cage skeleton; pick joints at the tips of the limbs")
            }
            SkeletonError::NoJunction => write!(
                f,
                "the end joints give a single chain without a junction; give at least three end joints (e.g. hands, feet, head)"
            ),
            SkeletonError::TooManyLinks { joint, links, max } => write!(
                f,
                "joint {joint} joins {links} bones on the paths to the end joints; a junction may join at most {max}: give fewer end joints below it"
            ),
        }
    }
}

impl std::error::Error for SkeletonError {}

/// A validated joint hierarchy with one root.
#[derive(Debug, Clone)]
pub struct Skeleton {
    names: Vec<String>,
    parents: Vec<Option<u32>>,
    positions: Vec<DVec3>,
}

impl Skeleton {
    /// Validates joints: `parents[j]` is the parent index of joint `j`, `-1` for the root.
    /// `names` may be empty, in which case each joint is named by its 0-based index (`"3"`,
    /// so messages read "joint 3"). Names must be unique, coordinates within
    /// [`MAX_JOINT_COORDINATE`], and the joints not all at one point.
    pub fn new(
        positions: &[DVec3],
        parents: &[i64],
        names: Vec<String>,
    ) -> Result<Skeleton, SkeletonError> {
        let names = if names.is_empty() {
            (0..positions.len()).map(|j| j.to_string()).collect()
        } else {
            names
        };
        if positions.is_empty() {
            return Err(SkeletonError::Empty);
        }
        if parents.len() != positions.len() || names.len() != positions.len() {
            return Err(SkeletonError::LengthMismatch {
                positions: positions.len(),
                parents: parents.len(),
                names: names.len(),
            });
        }
        if let Some(j) = positions.iter().position(|p| !p.is_finite()) {
            return Err(SkeletonError::NonFiniteJoint {
                joint: names[j].clone(),
            });
        }
        check_range(positions, &names)?;
        check_unique_names(&names)?;
        let parents = resolve_parents(parents, &names)?;
        check_single_root(&parents, &names)?;
        check_acyclic(&parents, &names)?;
        Ok(Skeleton {
            names,
            parents,
            positions: positions.to_vec(),
        })
    }

    pub fn len(&self) -> usize {
        self.positions.len()
    }

    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    pub fn name(&self, joint: usize) -> &str {
        &self.names[joint]
    }

    pub fn parent(&self, joint: usize) -> Option<usize> {
        self.parents[joint].map(|p| p as usize)
    }

    pub fn position(&self, joint: usize) -> DVec3 {
        self.positions[joint]
    }

    pub fn positions(&self) -> &[DVec3] {
        &self.positions
    }

    /// The joint called `name`.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Resolves end joint names to indices.
    pub fn find_all(&self, names: &[&str]) -> Result<Vec<usize>, SkeletonError> {
        names
            .iter()
            .map(|n| {
                self.find(n.trim())
                    .ok_or_else(|| SkeletonError::UnknownEndJoint {
                        name: n.trim().to_string(),
                    })
            })
            .collect()
    }
}

/// Joint coordinates beyond this magnitude are refused: bone lengths and the distances to
/// the skin square them (a pelvis at 1e308 overflows), and the ray tree stores f32.
pub const MAX_JOINT_COORDINATE: f64 = 1e15;

fn check_range(positions: &[DVec3], names: &[String]) -> Result<(), SkeletonError> {
    if let Some(j) = positions
        .iter()
        .position(|p| p.abs().max_element() > MAX_JOINT_COORDINATE)
    {
        let p = positions[j];
        let value = [p.x, p.y, p.z]
            .into_iter()
            .fold(0.0f64, |a, c| if c.abs() > a.abs() { c } else { a });
        return Err(SkeletonError::JointOutOfRange {
            joint: names[j].clone(),
            value,
        });
    }
    if positions.len() >= 2 && positions.iter().all(|p| *p == positions[0]) {
        return Err(SkeletonError::AllJointsCoincide {
            joints: positions.len(),
        });
    }
    Ok(())
}

/// Joint names resolve end joints, so two joints may not share one.
fn check_unique_names(names: &[String]) -> Result<(), SkeletonError> {
    let mut seen = std::collections::HashMap::with_capacity(names.len());
    for (joint, name) in names.iter().enumerate() {
        if let Some(&first) = seen.get(name.as_str()) {
            return Err(SkeletonError::DuplicateName {
                name: name.clone(),
                first,
                second: joint,
            });
        }
        seen.insert(name.as_str(), joint);
    }
    Ok(())
}

fn resolve_parents(parents: &[i64], names: &[String]) -> Result<Vec<Option<u32>>, SkeletonError> {
    parents
        .iter()
        .enumerate()
        .map(|(j, &p)| match p {
            -1 => Ok(None),
            p if p >= 0 && (p as usize) < parents.len() => Ok(Some(p as u32)),
            p => Err(SkeletonError::ParentOutOfRange {
                joint: names[j].clone(),
                parent: p,
                joint_count: parents.len(),
            }),
        })
        .collect()
}

fn check_single_root(parents: &[Option<u32>], names: &[String]) -> Result<(), SkeletonError> {
    let mut roots = parents
        .iter()
        .enumerate()
        .filter(|(_, p)| p.is_none())
        .map(|(j, _)| j);
    match (roots.next(), roots.next()) {
        (None, _) => Err(SkeletonError::NoRoot),
        (Some(a), Some(b)) => Err(SkeletonError::MultipleRoots {
            first: names[a].clone(),
            second: names[b].clone(),
        }),
        _ => Ok(()),
    }
}

/// Every joint must reach the root within `len` steps.
#[allow(clippy::needless_range_loop)] // `start` indexes parents, names and reaches_root
fn check_acyclic(parents: &[Option<u32>], names: &[String]) -> Result<(), SkeletonError> {
    let mut reaches_root = vec![false; parents.len()];
    for start in 0..parents.len() {
        let mut path = Vec::new();
        let mut joint = start;
        loop {
            if reaches_root[joint] {
                break;
            }
            if path.len() > parents.len() {
                return Err(SkeletonError::Cycle {
                    joint: names[start].clone(),
                });
            }
            path.push(joint);
            match parents[joint] {
                Some(p) => joint = p as usize,
                None => break,
            }
        }
        path.into_iter().for_each(|j| reaches_root[j] = true);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(n: usize) -> Vec<String> {
        (0..n).map(|i| format!("j{i}")).collect()
    }

    #[test]
    fn duplicate_joint_names_are_refused_naming_both() {
        let error = Skeleton::new(
            &[DVec3::ZERO, DVec3::Y, DVec3::X],
            &[-1, 0, 0],
            vec!["root".into(), "hand".into(), "hand".into()],
        )
        .unwrap_err();
        assert_eq!(
            error,
            SkeletonError::DuplicateName {
                name: "hand".into(),
                first: 1,
                second: 2
            }
        );
        assert!(error.to_string().contains("joints 1 and 2"));
    }

    #[test]
    fn unnamed_joints_are_named_by_their_index_once() {
        let error =
            Skeleton::new(&[DVec3::ZERO, DVec3::Y, DVec3::X], &[-1, 2, 1], vec![]).unwrap_err();
        assert_eq!(
            error.to_string(),
            "joint 1 is its own ancestor (a cycle of parents)"
        );
    }

    #[test]
    fn far_or_coincident_joints_are_named_as_such() {
        let far = Skeleton::new(&[DVec3::new(0.0, 1e308, 0.0), DVec3::Y], &[-1, 0], names(2))
            .unwrap_err();
        assert_eq!(
            far,
            SkeletonError::JointOutOfRange {
                joint: "j0".into(),
                value: 1e308
            }
        );
        let one_point = Skeleton::new(&[DVec3::ONE; 3], &[-1, 0, 1], names(3)).unwrap_err();
        assert_eq!(one_point, SkeletonError::AllJointsCoincide { joints: 3 });
        assert!(one_point
            .to_string()
            .contains("all 3 joints are at one point"));
    }

    #[test]
    fn valid_chain() {
        let s = Skeleton::new(&[DVec3::ZERO, DVec3::Y], &[-1, 0], names(2)).unwrap();
        assert_eq!(s.parent(1), Some(0));
        assert_eq!(s.find("j1"), Some(1));
        assert_eq!(
            s.find_all(&["j1", "x"]).unwrap_err(),
            SkeletonError::UnknownEndJoint { name: "x".into() }
        );
    }

    #[test]
    fn cycle_is_named() {
        let error =
            Skeleton::new(&[DVec3::ZERO, DVec3::Y, DVec3::X], &[-1, 2, 1], names(3)).unwrap_err();
        assert_eq!(error, SkeletonError::Cycle { joint: "j1".into() });
    }

    #[test]
    fn parent_out_of_range_is_named() {
        let error = Skeleton::new(&[DVec3::ZERO, DVec3::Y], &[-1, 7], names(2)).unwrap_err();
        assert_eq!(
            error,
            SkeletonError::ParentOutOfRange {
                joint: "j1".into(),
                parent: 7,
                joint_count: 2
            }
        );
        assert!(error.to_string().contains("j1"));
    }

    #[test]
    fn roots_and_finiteness() {
        assert_eq!(
            Skeleton::new(&[DVec3::ZERO, DVec3::Y], &[0, 0], names(2)).unwrap_err(),
            SkeletonError::NoRoot
        );
        assert!(matches!(
            Skeleton::new(&[DVec3::ZERO, DVec3::Y], &[-1, -1], names(2)),
            Err(SkeletonError::MultipleRoots { .. })
        ));
        assert_eq!(
            Skeleton::new(
                &[DVec3::ZERO, DVec3::new(0.0, f64::INFINITY, 0.0)],
                &[-1, 0],
                names(2)
            )
            .unwrap_err(),
            SkeletonError::NonFiniteJoint { joint: "j1".into() }
        );
        assert_eq!(
            Skeleton::new(&[], &[], vec![]).unwrap_err(),
            SkeletonError::Empty
        );
    }
}
