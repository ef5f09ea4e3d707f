//! The cage skeleton: the part of a rig the cage is built around.
//!
//! It is the union of the paths from the root to the caller's end joints (wrists, ankles,
//! head, ...), with every other joint ignored (fingers, toes, face and breast bones). Then:
//! - the chain from the rig root down to the first branching joint is dropped unless the
//!   root is itself an end joint (a floor-level `root` joint above the pelvis carries no cage);
//! - coincident joints (zero-length bones, as in rigs with a separate hip joint at the pelvis
//!   centre) are merged into one node;
//! - a joint below the cage root with at least [`PALM_MIN_CHILDREN`] child bones (a hand with
//!   its fingers and thumb, as whole-body end joints give) gets a **palm**: a node of its own
//!   at the centroid of those children, between the joint and them, so the joint itself (the
//!   wrist) is a plain linear node and the children branch from the palm. Without it the hand
//!   is a junction at the wrist whose links run side by side through the flat palm (their
//!   tubes would share its space) and whose forearm link reaches back to the elbow. A palm
//!   node stands for no rig joint of its own: [`CageSkeleton::joint`] gives the wrist's,
//!   [`CageSkeleton::merged_joints`] none, and its name is the wrist's with ` palm` added.
//!
//! Nodes are numbered in depth-first order from the cage root, children in rig joint order,
//! so two rigs with the same structure give the same numbering. A node of degree 1 is an
//! end, of degree 2 a linear linkage, of degree k >= 3 a junction.

use super::{Skeleton, SkeletonError};
use glam::DVec3;

/// Bones shorter than this fraction of the rig's bounding-box diagonal are zero-length.
const COINCIDENT_RELATIVE_DISTANCE: f64 = 1e-6;

/// Child bones (on the paths) from which a joint below the cage root gets a palm node.
pub(crate) const PALM_MIN_CHILDREN: usize = 4;

/// The most bones a junction of the cage skeleton may join.
pub const MAX_LINKS: usize = 64;

/// How a cage node links to its neighbours.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    End,
    Linear,
    Junction,
}

/// Cage skeleton nodes with positions and the tree of bones between them.
#[derive(Debug, Clone)]
pub struct CageSkeleton {
    joints: Vec<Vec<usize>>,
    names: Vec<String>,
    positions: Vec<DVec3>,
    parents: Vec<Option<usize>>,
    children: Vec<Vec<usize>>,
    /// Per rig joint, the node it was merged into.
    node_of: Vec<Option<usize>>,
}

impl CageSkeleton {
    /// Extracts the cage skeleton for the given end joints (rig joint indices).
    pub fn new(skeleton: &Skeleton, end_joints: &[usize]) -> Result<CageSkeleton, SkeletonError> {
        let is_end = mark_end_joints(skeleton, end_joints)?;
        let on_path = mark_paths(skeleton, end_joints, &is_end)?;
        let rig_children = children_on_path(skeleton, &on_path);
        // A joint with this many bones on the paths is refused before the tree is built.
        if let Some(j) = (0..skeleton.len()).find(|&j| rig_children[j].len() > MAX_LINKS) {
            return Err(SkeletonError::TooManyLinks {
                joint: skeleton.name(j).to_string(),
                links: rig_children[j].len() + usize::from(skeleton.parent(j).is_some()),
                max: MAX_LINKS,
            });
        }
        let root = cage_root(skeleton, &rig_children, &is_end)?;
        let mut cage = CageSkeleton {
            joints: Vec::new(),
            names: Vec::new(),
            positions: Vec::new(),
            parents: Vec::new(),
            children: Vec::new(),
            node_of: vec![None; skeleton.len()],
        };
        let tolerance = COINCIDENT_RELATIVE_DISTANCE * rig_diagonal(skeleton);
        cage.add_tree(skeleton, &rig_children, root, tolerance);
        if (0..cage.len()).all(|n| cage.kind(n) != JointKind::Junction) {
            return Err(SkeletonError::NoJunction);
        }
        cage.check_link_counts()?;
        Ok(cage)
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    pub fn position(&self, node: usize) -> DVec3 {
        self.positions[node]
    }

    /// The rig joint a node stands for (the first of the coincident joints merged into it; for
    /// a palm node, its wrist's).
    pub fn joint(&self, node: usize) -> usize {
        match self.joints[node].first() {
            Some(&joint) => joint,
            None => self.parents[node].map_or(0, |p| self.joint(p)),
        }
    }

    /// The rig name of the joint a node stands for.
    pub fn name(&self, node: usize) -> &str {
        &self.names[node]
    }

    /// Whether a node is a palm (see the module documentation).
    pub fn is_palm(&self, node: usize) -> bool {
        self.joints[node].is_empty()
    }

    /// All rig joints merged into a node (none for a palm node).
    pub fn merged_joints(&self, node: usize) -> &[usize] {
        &self.joints[node]
    }

    pub fn parent(&self, node: usize) -> Option<usize> {
        self.parents[node]
    }

    pub fn children(&self, node: usize) -> &[usize] {
        &self.children[node]
    }

    /// Parent first, then children in order.
    pub fn neighbours(&self, node: usize) -> Vec<usize> {
        self.parents[node]
            .into_iter()
            .chain(self.children[node].iter().copied())
            .collect()
    }

    pub fn degree(&self, node: usize) -> usize {
        self.children[node].len() + usize::from(self.parents[node].is_some())
    }

    pub fn kind(&self, node: usize) -> JointKind {
        match self.degree(node) {
            0 | 1 => JointKind::End,
            2 => JointKind::Linear,
            _ => JointKind::Junction,
        }
    }

    /// Bones as (parent node, child node), in node order of the child.
    pub fn bones(&self) -> Vec<[usize; 2]> {
        (0..self.len())
            .filter_map(|n| self.parents[n].map(|p| [p, n]))
            .collect()
    }

    /// The node that stands for a rig joint, if that joint is part of the cage skeleton.
    pub fn node_of_joint(&self, joint: usize) -> Option<usize> {
        self.node_of.get(joint).copied().flatten()
    }

    /// No junction may join more than [`MAX_LINKS`] bones (a junction's construction compares
    /// its links pairwise).
    fn check_link_counts(&self) -> Result<(), SkeletonError> {
        match (0..self.len()).find(|&n| self.degree(n) > MAX_LINKS) {
            Some(node) => Err(SkeletonError::TooManyLinks {
                joint: self.name(node).to_string(),
                links: self.degree(node),
                max: MAX_LINKS,
            }),
            None => Ok(()),
        }
    }

    /// Number of joints of the rig the cage skeleton was taken from.
    pub fn rig_joint_count(&self) -> usize {
        self.node_of.len()
    }

    /// A structural fingerprint: equal for rigs whose cage skeletons have the same shape.
    pub fn structure(&self) -> Vec<Option<usize>> {
        self.parents.clone()
    }

    /// Adds the rig joints below `root` (on the paths) depth first, children in rig order,
    /// with an explicit stack so a chain of any length cannot overflow the call stack.
    fn add_tree(
        &mut self,
        skeleton: &Skeleton,
        rig_children: &[Vec<usize>],
        root: usize,
        tolerance: f64,
    ) {
        let mut stack = vec![(root, None)];
        while let Some((joint, parent)) = stack.pop() {
            let mut node = self.add_joint(skeleton, joint, parent, tolerance);
            let children = &rig_children[joint];
            if parent.is_some() && children.len() >= PALM_MIN_CHILDREN {
                node = self.add_palm(skeleton, node, children);
            }
            stack.extend(children.iter().rev().map(|&c| (c, Some(node))));
        }
    }

    /// Adds the palm node of `wrist` at the centroid of its child joints `children`.
    fn add_palm(&mut self, skeleton: &Skeleton, wrist: usize, children: &[usize]) -> usize {
        let centroid = children
            .iter()
            .map(|&c| skeleton.position(c))
            .sum::<DVec3>()
            / children.len() as f64;
        let node = self.positions.len();
        self.joints.push(Vec::new());
        self.names.push(format!("{} palm", self.names[wrist]));
        self.positions.push(centroid);
        self.parents.push(Some(wrist));
        self.children.push(Vec::new());
        self.children[wrist].push(node);
        node
    }

    /// Adds one rig joint under cage node `parent`, merged into it when they coincide.
    fn add_joint(
        &mut self,
        skeleton: &Skeleton,
        joint: usize,
        parent: Option<usize>,
        tolerance: f64,
    ) -> usize {
        let coincident = parent
            .filter(|&p| (skeleton.position(joint) - self.positions[p]).length() <= tolerance);
        let node = match coincident {
            Some(p) => {
                self.joints[p].push(joint);
                p
            }
            None => {
                let node = self.positions.len();
                self.joints.push(vec![joint]);
                self.names.push(skeleton.name(joint).to_string());
                self.positions.push(skeleton.position(joint));
                self.parents.push(parent);
                self.children.push(Vec::new());
                if let Some(p) = parent {
                    self.children[p].push(node);
                }
                node
            }
        };
        self.node_of[joint] = Some(node);
        node
    }
}

fn mark_end_joints(skeleton: &Skeleton, end_joints: &[usize]) -> Result<Vec<bool>, SkeletonError> {
    if end_joints.is_empty() {
        return Err(SkeletonError::NoEndJoints);
    }
    let mut is_end = vec![false; skeleton.len()];
    for &e in end_joints {
        if e >= skeleton.len() {
            return Err(SkeletonError::EndJointOutOfRange {
                index: e as i64,
                joint_count: skeleton.len(),
            });
        }
        if std::mem::replace(&mut is_end[e], true) {
            return Err(SkeletonError::DuplicateEndJoint {
                joint: skeleton.name(e).to_string(),
            });
        }
    }
    Ok(is_end)
}

/// Marks the joints on the paths from the root to the end joints, each joint walked once.
fn mark_paths(
    skeleton: &Skeleton,
    end_joints: &[usize],
    is_end: &[bool],
) -> Result<Vec<bool>, SkeletonError> {
    let mut on_path = vec![false; skeleton.len()];
    for &e in end_joints {
        on_path[e] = true;
        let mut joint = e;
        while let Some(p) = skeleton.parent(joint) {
            if is_end[p] {
                return Err(SkeletonError::EndJointOnPath {
                    end: skeleton.name(p).to_string(),
                    beyond: skeleton.name(e).to_string(),
                });
            }
            if std::mem::replace(&mut on_path[p], true) {
                // An earlier walk went on from here to the root and met no end joint.
                break;
            }
            joint = p;
        }
    }
    Ok(on_path)
}

fn children_on_path(skeleton: &Skeleton, on_path: &[bool]) -> Vec<Vec<usize>> {
    let mut children = vec![Vec::new(); skeleton.len()];
    for (j, &on) in on_path.iter().enumerate().take(skeleton.len()) {
        if let Some(p) = skeleton.parent(j).filter(|_| on) {
            children[p].push(j);
        }
    }
    children
}

/// Walks down from the rig root while the path does not branch.
fn cage_root(
    skeleton: &Skeleton,
    rig_children: &[Vec<usize>],
    is_end: &[bool],
) -> Result<usize, SkeletonError> {
    let mut joint = (0..skeleton.len())
        .find(|&j| skeleton.parent(j).is_none())
        .ok_or(SkeletonError::NoRoot)?;
    if is_end[joint] {
        return Err(SkeletonError::EndJointIsRoot {
            joint: skeleton.name(joint).to_string(),
        });
    }
    while let [only_child] = rig_children[joint][..] {
        if is_end[only_child] {
            return Err(SkeletonError::NoJunction);
        }
        joint = only_child;
    }
    Ok(joint)
}

fn rig_diagonal(skeleton: &Skeleton) -> f64 {
    let (lo, hi) = crate::mesh::bounds(skeleton.positions().iter().copied());
    (hi - lo).length()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::skeleton_json::read_skeleton_json;

    fn sample_rig(name: &str) -> Skeleton {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("data/makehuman/{name}.skeleton.json"));
        let file = read_skeleton_json(&path).unwrap();
        Skeleton::new(&file.positions, &file.parents, file.names).unwrap()
    }

    const SAMPLE_ENDS: [&str; 5] = ["hand_l", "hand_r", "foot_l", "foot_r", "head"];

    #[test]
    fn sample_rig_has_pelvis_and_chest_junctions() {
        let rig = sample_rig("template");
        let cage = CageSkeleton::new(&rig, &rig.find_all(&SAMPLE_ENDS).unwrap()).unwrap();
        let junctions: Vec<&str> = (0..cage.len())
            .filter(|&n| cage.kind(n) == JointKind::Junction)
            .map(|n| rig.name(cage.joint(n)))
            .collect();
        assert_eq!(junctions, vec!["pelvis", "spine_03"]);
        assert_eq!(cage.degree(0), 3);
        assert_eq!(
            cage.degree(cage.node_of_joint(rig.find("spine_03").unwrap()).unwrap()),
            4
        );
        let ends: Vec<&str> = (0..cage.len())
            .filter(|&n| cage.kind(n) == JointKind::End)
            .map(|n| rig.name(cage.joint(n)))
            .collect();
        assert_eq!(ends, vec!["foot_l", "foot_r", "hand_l", "hand_r", "head"]);
        assert_eq!(cage.len(), 20, "fingers, toes and *_end joints are ignored");
        assert!(cage
            .node_of_joint(rig.find("index_01_l").unwrap())
            .is_none());
    }

    #[test]
    fn end_joint_on_a_path_is_rejected() {
        let rig = sample_rig("template");
        let ends = rig.find_all(&["hand_l", "lowerarm_l", "foot_l"]).unwrap();
        let error = CageSkeleton::new(&rig, &ends).unwrap_err();
        assert_eq!(
            error,
            SkeletonError::EndJointOnPath {
                end: "lowerarm_l".into(),
                beyond: "hand_l".into()
            }
        );
    }

    #[test]
    fn single_chain_has_no_junction() {
        let rig = sample_rig("template");
        let ends = rig.find_all(&["hand_l"]).unwrap();
        assert_eq!(
            CageSkeleton::new(&rig, &ends).unwrap_err(),
            SkeletonError::NoJunction
        );
    }

    #[test]
    fn bad_end_joint_lists() {
        let rig = sample_rig("template");
        assert_eq!(
            CageSkeleton::new(&rig, &[]).unwrap_err(),
            SkeletonError::NoEndJoints
        );
        assert!(matches!(
            CageSkeleton::new(&rig, &[3, 3]),
            Err(SkeletonError::DuplicateEndJoint { .. })
        ));
        assert!(matches!(
            CageSkeleton::new(&rig, &[999]),
            Err(SkeletonError::EndJointOutOfRange { index: 999, .. })
        ));
        assert!(matches!(
            CageSkeleton::new(&rig, &[0]),
            Err(SkeletonError::EndJointIsRoot { .. })
        ));
    }

    #[test]
    fn zero_length_hip_and_floor_root_give_the_same_structure() {
        let rig = sample_rig("template");
        let clean = CageSkeleton::new(&rig, &rig.find_all(&SAMPLE_ENDS).unwrap()).unwrap();
        // A floor-level root above the pelvis, and a zero-length "hip" joint between pelvis and spine.
        let mut names: Vec<String> = (0..rig.len()).map(|j| rig.name(j).to_string()).collect();
        let mut positions = rig.positions().to_vec();
        let mut parents: Vec<i64> = (0..rig.len())
            .map(|j| rig.parent(j).map_or(-1, |p| p as i64 + 1))
            .collect();
        names.insert(0, "root".into());
        positions.insert(0, DVec3::new(0.0, -9.0, 0.0));
        parents.insert(0, -1);
        parents[1] = 0;
        names.push("hip".into());
        positions.push(positions[1]);
        parents.push(1);
        let hip = (names.len() - 1) as i64;
        let spine_01 = names.iter().position(|n| n == "spine_01").unwrap();
        parents[spine_01] = hip;
        let edited = Skeleton::new(&positions, &parents, names).unwrap();
        let cage = CageSkeleton::new(&edited, &edited.find_all(&SAMPLE_ENDS).unwrap()).unwrap();
        assert_eq!(cage.len(), clean.len());
        assert_eq!(cage.degree(0), 3);
        assert_eq!(cage.merged_joints(0).len(), 2);
    }
}
