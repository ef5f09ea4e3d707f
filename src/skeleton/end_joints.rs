//! End joints found for the caller: the wrists, ankles and head of a humanoid rig.
//!
//! [`find_end_joints`] first looks for the names of the common conventions (MakeHuman,
//! Unreal `hand_l`, Mixamo `mixamorig:LeftHand`, CMU `LeftHand`, Rigify `DEF-hand.L`, Blender
//! `hand.L`): names are compared after dropping a namespace (`mixamorig:`), a Rigify layer
//! prefix (`DEF-`, `ORG-`, `MCH-`), case and the separators `_ . - `. When the names do not
//! give all five, the rig's structure and geometry do: a limb end is a joint whose subtree is
//! small (every joint of it within [`LIMB_END_REACH`] of the rig's diagonal, like a hand with
//! its fingers) under a parent whose subtree is not; from there the end moves down a straight
//! chain (the neck to the head) while the chain goes on. The five extremities farthest from
//! the root along the bones are the end joints; further limb ends (a tail, more limbs) are
//! reported as extra candidates.
//!
//! [`resolve_end_joints`] looks names up and, for each unknown one, suggests the nearest
//! joint names ("did you mean `mixamorig:LeftHand`?").

use super::Skeleton;
use glam::DVec3;

/// A subtree whose joints are all within this fraction of the rig's diagonal from its root
/// is a limb end (a hand with its fingers, a foot with its toes, a head with its face bones).
const LIMB_END_REACH: f64 = 0.14;
/// Subtrees smaller than this fraction (twist and helper bones) are not limb ends.
const SMALLEST_LIMB_END: f64 = 0.03;
/// A chain below a limb end continues it when it turns by less than this (degrees).
const STRAIGHT_DEGREES: f64 = 30.0;
/// Suggestions offered for an unknown name.
const SUGGESTIONS: usize = 3;

/// The five extremities, in this order.
pub const ROLES: [&str; 5] = ["left hand", "right hand", "left foot", "right foot", "head"];

/// Names of each role in the common conventions, normalized (see the module documentation).
const ROLE_NAMES: [&[&str]; 5] = [
    &[
        "handl",
        "lefthand",
        "lhand",
        "handleft",
        "wristl",
        "leftwrist",
        "lwrist",
    ],
    &[
        "handr",
        "righthand",
        "rhand",
        "handright",
        "wristr",
        "rightwrist",
        "rwrist",
    ],
    &[
        "footl",
        "leftfoot",
        "lfoot",
        "footleft",
        "anklel",
        "leftankle",
        "lankle",
    ],
    &[
        "footr",
        "rightfoot",
        "rfoot",
        "footright",
        "ankler",
        "rightankle",
        "rankle",
    ],
    &["head", "spine006"],
];

/// The end joints chosen and how.
#[derive(Debug, Clone, PartialEq)]
pub struct EndJoints {
    /// Rig joint indices: by role (see [`ROLES`]) when found by name, else in rig order.
    pub joints: Vec<usize>,
    /// True when the names of a convention gave all five.
    pub by_name: bool,
    /// Further limb ends the structure shows (a tail, more limbs), not used.
    pub extra_candidates: Vec<usize>,
}

/// Why end joints could not be found or looked up.
#[derive(Debug, Clone, PartialEq)]
pub enum EndJointError {
    /// Names that are not joints of the rig, each with the nearest joint names.
    Unknown { names: Vec<(String, Vec<String>)> },
    /// Neither names nor structure gave five extremities: the limb ends that were found.
    TooFewLimbs { found: Vec<String> },
}

impl std::fmt::Display for EndJointError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EndJointError::Unknown { names } => {
                let parts: Vec<String> = names
                    .iter()
                    .map(|(name, near)| match &near[..] {
                        [] => format!("end joint '{name}' is not a joint of this rig"),
                        near => format!(
                            "end joint '{name}' is not a joint of this rig; did you mean {}?",
                            near.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(" or ")
                        ),
                    })
                    .collect();
                f.write_str(&parts.join("; "))
            }
            EndJointError::TooFewLimbs { found } => write!(
                f,
                "could not find the wrists, ankles and head of this rig (limb ends found: {}); give them with --end-joints",
                if found.is_empty() { "none".to_string() } else { found.join(", ") }
            ),
        }
    }
}

impl std::error::Error for EndJointError {}

/// Picks the wrists, ankles and head of `rig`; see the module documentation.
pub fn find_end_joints(rig: &Skeleton) -> Result<EndJoints, EndJointError> {
    let limb_ends = limb_ends(rig);
    if let Some(joints) = by_name(rig) {
        let extra_candidates = limb_ends
            .iter()
            .copied()
            .filter(|&e| !joints.iter().any(|&j| related(rig, e, j)))
            .collect();
        return Ok(EndJoints {
            joints,
            by_name: true,
            extra_candidates,
        });
    }
    if limb_ends.len() < 5 {
        return Err(EndJointError::TooFewLimbs {
            found: limb_ends.iter().map(|&j| rig.name(j).to_string()).collect(),
        });
    }
    let mut ranked = limb_ends.clone();
    ranked.sort_by(|&a, &b| {
        path_length(rig, b)
            .total_cmp(&path_length(rig, a))
            .then(a.cmp(&b))
    });
    let mut joints = ranked[..5].to_vec();
    joints.sort_unstable();
    Ok(EndJoints {
        joints,
        by_name: false,
        extra_candidates: ranked[5..].to_vec(),
    })
}

/// Looks up end joint names; lists every unknown one with suggestions.
pub fn resolve_end_joints(rig: &Skeleton, names: &[&str]) -> Result<Vec<usize>, EndJointError> {
    let mut found = Vec::with_capacity(names.len());
    let mut unknown = Vec::new();
    for name in names {
        match rig.find(name.trim()) {
            Some(j) => found.push(j),
            None => unknown.push((name.trim().to_string(), suggestions(rig, name.trim()))),
        }
    }
    if unknown.is_empty() {
        Ok(found)
    } else {
        Err(EndJointError::Unknown { names: unknown })
    }
}

/// Whether `name` is a head's name in one of the common conventions.
pub fn is_head_name(name: &str) -> bool {
    ROLE_NAMES[4].contains(&normalized(name).as_str())
}

/// A joint name without namespace, Rigify layer prefix, case or separators.
pub fn normalized(name: &str) -> String {
    let base = name.rsplit(':').next().unwrap_or(name).to_lowercase();
    let base = ["def-", "org-", "mch-"]
        .iter()
        .find_map(|p| base.strip_prefix(p))
        .unwrap_or(&base);
    base.chars().filter(|c| !"_.- ".contains(*c)).collect()
}

fn by_name(rig: &Skeleton) -> Option<Vec<usize>> {
    let names: Vec<String> = (0..rig.len()).map(|j| normalized(rig.name(j))).collect();
    let joints: Vec<usize> = ROLE_NAMES
        .iter()
        .map(|role| {
            role.iter()
                .find_map(|wanted| names.iter().position(|n| n == wanted))
        })
        .collect::<Option<_>>()?;
    let distinct = (0..5).all(|a| (a + 1..5).all(|b| !related(rig, joints[a], joints[b])));
    distinct.then_some(joints)
}

/// Whether one joint is the other or an ancestor of it.
fn related(rig: &Skeleton, a: usize, b: usize) -> bool {
    is_ancestor_or_self(rig, a, b) || is_ancestor_or_self(rig, b, a)
}

pub(super) fn is_ancestor_or_self(rig: &Skeleton, ancestor: usize, joint: usize) -> bool {
    let mut j = Some(joint);
    while let Some(k) = j {
        if k == ancestor {
            return true;
        }
        j = rig.parent(k);
    }
    false
}

/// Limb ends in rig order; see the module documentation.
fn limb_ends(rig: &Skeleton) -> Vec<usize> {
    let (lo, hi) = crate::mesh::bounds(rig.positions().iter().copied());
    let diagonal = (hi - lo).length();
    let reach = subtree_reach(rig);
    let children = children(rig);
    (0..rig.len())
        .filter(|&j| {
            let small = reach[j] < LIMB_END_REACH * diagonal;
            let substantial = reach[j] >= SMALLEST_LIMB_END * diagonal;
            let parent_large = rig
                .parent(j)
                .is_some_and(|p| reach[p] >= LIMB_END_REACH * diagonal);
            small && substantial && parent_large
        })
        .map(|j| down_straight_chain(rig, &children, j))
        .collect()
}

/// For every joint, the largest distance from it to a joint of its subtree.
fn subtree_reach(rig: &Skeleton) -> Vec<f64> {
    let mut reach = vec![0.0f64; rig.len()];
    for j in 0..rig.len() {
        let at = rig.position(j);
        let mut a = rig.parent(j);
        while let Some(k) = a {
            reach[k] = reach[k].max(rig.position(k).distance(at));
            a = rig.parent(k);
        }
    }
    reach
}

fn children(rig: &Skeleton) -> Vec<Vec<usize>> {
    let mut children = vec![Vec::new(); rig.len()];
    for j in 0..rig.len() {
        if let Some(p) = rig.parent(j) {
            children[p].push(j);
        }
    }
    children
}

/// From a limb end, down its only child while the chain goes straight on and does not end.
fn down_straight_chain(rig: &Skeleton, children: &[Vec<usize>], mut joint: usize) -> usize {
    while let ([child], Some(parent)) = (&children[joint][..], rig.parent(joint)) {
        let incoming: DVec3 = rig.position(joint) - rig.position(parent);
        let outgoing: DVec3 = rig.position(*child) - rig.position(joint);
        let straight = incoming.angle_between(outgoing).to_degrees() < STRAIGHT_DEGREES;
        if !straight || children[*child].is_empty() {
            break;
        }
        joint = *child;
    }
    joint
}

/// Bone length from the root to `joint`.
fn path_length(rig: &Skeleton, joint: usize) -> f64 {
    let mut length = 0.0;
    let mut j = joint;
    while let Some(p) = rig.parent(j) {
        length += rig.position(j).distance(rig.position(p));
        j = p;
    }
    length
}

/// The joint names nearest to `name`: the same normalized name or the same role in another
/// convention (`hand_l` and `mixamorig:LeftHand`) first, then by edit distance.
fn suggestions(rig: &Skeleton, name: &str) -> Vec<String> {
    let wanted = normalized(name);
    let lower = name.to_lowercase();
    let role = ROLE_NAMES
        .iter()
        .find(|names| names.contains(&wanted.as_str()));
    let mut scored: Vec<(usize, &str)> = (0..rig.len())
        .map(|j| {
            let candidate = rig.name(j);
            let same_role =
                role.is_some_and(|names| names.contains(&normalized(candidate).as_str()));
            let score = if normalized(candidate) == wanted || same_role {
                0
            } else {
                1 + edit_distance(&lower, &candidate.to_lowercase())
                    .min(edit_distance(&wanted, &normalized(candidate)))
            };
            (score, candidate)
        })
        .filter(|&(score, _)| score <= 1 + (wanted.len() / 3).max(2))
        .collect();
    scored.sort();
    scored
        .into_iter()
        .take(SUGGESTIONS)
        .map(|(_, n)| n.to_string())
        .collect()
}

/// Levenshtein distance over characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (k, &cb) in b.iter().enumerate() {
            let substituted = diagonal + usize::from(ca != cb);
            diagonal = row[k + 1];
            row[k + 1] = substituted.min(row[k] + 1).min(row[k + 1] + 1);
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests;
