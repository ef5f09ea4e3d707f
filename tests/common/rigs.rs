//! Rigs of other sources built from a bundled character's game-engine rig (same joint
//! positions, so every joint stays inside the skin): Mixamo names and order, an Unreal-style
//! rig with five spine joints and arm twist bones, a CMU-style rig with zero-length hip bones
//! and its joints in another order, the default MakeHuman rig with breast bones. Joints added
//! inside a bone lie on it.

#![allow(dead_code)]

use cagecast::skeleton::Skeleton;
use glam::DVec3;
use std::collections::{HashMap, HashSet};

/// The rig styles the tests build, the bundled game-engine rig first.
pub const STYLES: [Style; 5] = [
    Style::Game,
    Style::Mixamo,
    Style::Unreal,
    Style::Cmu,
    Style::MakeHumanDefault,
];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    Game,
    Mixamo,
    Unreal,
    Cmu,
    MakeHumanDefault,
}

/// One joint of a rig being written: name, parent name, position.
pub struct Joint {
    pub name: String,
    pub parent: Option<String>,
    pub position: DVec3,
}

/// A rig and the end joints (wrists, ankles, head) in its own names.
pub struct StyledRig {
    pub rig: Skeleton,
    pub end_joints: Vec<usize>,
}

/// The joints of `rig` in order, for editing.
pub fn joints_of(rig: &Skeleton) -> Vec<Joint> {
    (0..rig.len())
        .map(|j| Joint {
            name: rig.name(j).to_string(),
            parent: rig.parent(j).map(|p| rig.name(p).to_string()),
            position: rig.position(j),
        })
        .collect()
}

/// A skeleton from joints whose parents are named; parents must come first.
pub fn skeleton_of(joints: &[Joint]) -> Skeleton {
    let index: HashMap<&str, i64> = joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.as_str(), i as i64))
        .collect();
    let parents: Vec<i64> = joints
        .iter()
        .map(|j| j.parent.as_deref().map_or(-1, |p| index[p]))
        .collect();
    let positions: Vec<DVec3> = joints.iter().map(|j| j.position).collect();
    let names = joints.iter().map(|j| j.name.clone()).collect();
    Skeleton::new(&positions, &parents, names).unwrap()
}

/// The rig of `style` built from a bundled game-engine `rig`.
pub fn styled(rig: &Skeleton, style: Style) -> StyledRig {
    let joints = match style {
        Style::Game => joints_of(rig),
        Style::Mixamo => mixamo(rig),
        Style::Unreal => unreal(rig),
        Style::Cmu => cmu(rig),
        Style::MakeHumanDefault => makehuman_default(rig),
    };
    let ends = end_joint_names(style);
    let rig = skeleton_of(&joints);
    let end_joints = rig.find_all(&ends).unwrap();
    StyledRig { rig, end_joints }
}

/// Wrists, ankles and head in the names of `style` (hand_l, hand_r, foot_l, foot_r, head).
pub fn end_joint_names(style: Style) -> [&'static str; 5] {
    match style {
        Style::Game | Style::Unreal => ["hand_l", "hand_r", "foot_l", "foot_r", "head"],
        Style::Mixamo => [
            "mixamorig:LeftHand",
            "mixamorig:RightHand",
            "mixamorig:LeftFoot",
            "mixamorig:RightFoot",
            "mixamorig:Head",
        ],
        Style::Cmu => ["LeftHand", "RightHand", "LeftFoot", "RightFoot", "Head"],
        Style::MakeHumanDefault => ["wrist.L", "wrist.R", "foot.L", "foot.R", "head"],
    }
}

fn renamed(rig: &Skeleton, rename: impl Fn(&str) -> String) -> Vec<Joint> {
    joints_of(rig)
        .into_iter()
        .map(|j| Joint {
            name: rename(&j.name),
            parent: j.parent.as_deref().map(&rename),
            position: j.position,
        })
        .collect()
}

fn side_name(name: &str, table: &[(&str, &str)], left: &str, right: &str) -> Option<String> {
    let (base, side) = if let Some(b) = name.strip_suffix("_l") {
        (b, left)
    } else if let Some(b) = name.strip_suffix("_r") {
        (b, right)
    } else {
        (name, "")
    };
    table
        .iter()
        .find(|(from, _)| *from == base)
        .map(|(_, to)| to.replace('#', side))
}

/// Mixamo: `mixamorig:` names, spine then head then left arm, right arm, left leg, right leg.
fn mixamo(rig: &Skeleton) -> Vec<Joint> {
    const TABLE: [(&str, &str); 16] = [
        ("pelvis", "Hips"),
        ("spine_01", "Spine"),
        ("spine_02", "Spine1"),
        ("spine_03", "Spine2"),
        ("neck_01", "Neck"),
        ("head", "Head"),
        ("head_end", "HeadTop_End"),
        ("clavicle", "#Shoulder"),
        ("upperarm", "#Arm"),
        ("lowerarm", "#ForeArm"),
        ("hand", "#Hand"),
        ("thigh", "#UpLeg"),
        ("calf", "#Leg"),
        ("foot", "#Foot"),
        ("ball", "#ToeBase"),
        ("ball_end", "#Toe_End"),
    ];
    let rename = |name: &str| {
        let base = side_name(name, &TABLE, "Left", "Right").unwrap_or_else(|| {
            // Fingers: index_01_l -> LeftHandIndex1.
            let side = if name.ends_with("_l") || name.contains("_l_") {
                "Left"
            } else {
                "Right"
            };
            let mut parts = name.split('_');
            let finger = parts.next().unwrap_or("");
            let number = parts.next().unwrap_or("").trim_start_matches('0');
            let finger = finger[..1].to_uppercase() + &finger[1..];
            let end = if name.ends_with("_end") { "_End" } else { "" };
            format!("{side}Hand{finger}{number}{end}")
        });
        format!("mixamorig:{base}")
    };
    let mut joints = renamed(rig, rename);
    let rank = |name: &str| {
        let n = name.trim_start_matches("mixamorig:");
        if n.starts_with("Left") && (n.contains("Leg") || n.contains("Foot") || n.contains("Toe")) {
            4
        } else if n.starts_with("Right")
            && (n.contains("Leg") || n.contains("Foot") || n.contains("Toe"))
        {
            5
        } else if n.starts_with("Left") {
            2
        } else if n.starts_with("Right") {
            3
        } else if n == "Hips" {
            0
        } else {
            1
        }
    };
    joints.sort_by_key(|j| rank(&j.name));
    parents_first(joints)
}

/// Unreal mannequin style: spine_01..spine_05 (two joints added inside the lower spine bone)
/// and a twist joint inside each upper arm and forearm.
fn unreal(rig: &Skeleton) -> Vec<Joint> {
    let mut joints = joints_of(rig);
    let rename = |joints: &mut [Joint], from: &str, to: &str| {
        for j in joints.iter_mut() {
            if j.name == from {
                j.name = to.to_string();
            }
            if j.parent.as_deref() == Some(from) {
                j.parent = Some(to.to_string());
            }
        }
    };
    rename(&mut joints, "spine_03", "spine_05");
    rename(&mut joints, "spine_02", "spine_04");
    insert_between(
        &mut joints,
        "spine_01",
        "spine_04",
        &["spine_02", "spine_03"],
    );
    for side in ["l", "r"] {
        insert_between(
            &mut joints,
            &format!("upperarm_{side}"),
            &format!("lowerarm_{side}"),
            &[&format!("upperarm_twist_01_{side}")],
        );
        insert_between(
            &mut joints,
            &format!("lowerarm_{side}"),
            &format!("hand_{side}"),
            &[&format!("lowerarm_twist_01_{side}")],
        );
    }
    joints
}

/// CMU / BVH style: Hips, zero-length LHipJoint/RHipJoint, LowerBack/Spine/Spine1, two neck
/// joints, and the joints listed legs last, right side before left.
fn cmu(rig: &Skeleton) -> Vec<Joint> {
    const TABLE: [(&str, &str); 14] = [
        ("pelvis", "Hips"),
        ("spine_01", "LowerBack"),
        ("spine_02", "Spine"),
        ("spine_03", "Spine1"),
        ("neck_01", "Neck"),
        ("head", "Head"),
        ("clavicle", "#Shoulder"),
        ("upperarm", "#Arm"),
        ("lowerarm", "#ForeArm"),
        ("hand", "#Hand"),
        ("thigh", "#UpLeg"),
        ("calf", "#Leg"),
        ("foot", "#Foot"),
        ("ball", "#ToeBase"),
    ];
    let kept: Vec<Joint> = joints_of(rig)
        .into_iter()
        .filter(|j| side_name(&j.name, &TABLE, "", "").is_some() || j.name.starts_with("thumb_01"))
        .collect();
    let rename = |name: &str| {
        side_name(name, &TABLE, "Left", "Right").unwrap_or_else(|| {
            let side = if name.ends_with("_l") { "L" } else { "R" };
            format!("{side}Thumb")
        })
    };
    let mut joints: Vec<Joint> = kept
        .into_iter()
        .map(|j| Joint {
            name: rename(&j.name),
            parent: j.parent.as_deref().map(rename),
            position: j.position,
        })
        .collect();
    let hips = joints[0].position;
    for (side, hip) in [("Left", "LHipJoint"), ("Right", "RHipJoint")] {
        joints.push(Joint {
            name: hip.into(),
            parent: Some("Hips".into()),
            position: hips,
        });
        let up_leg = joints
            .iter_mut()
            .find(|j| j.name == format!("{side}UpLeg"))
            .unwrap();
        up_leg.parent = Some(hip.into());
    }
    insert_between(&mut joints, "Neck", "Head", &["Neck1"]);
    // Another order: reversed, then parents moved before their children.
    joints.reverse();
    parents_first(joints)
}

/// MakeHuman's default rig: spine05..spine01 (two joints added inside the lower spine bone),
/// neck01..neck03, a zero-length pelvis.L/R at the root, upper and lower leg and arm split
/// into two joints each, and breast bones on the
/// chest that no path to an end joint passes.
fn makehuman_default(rig: &Skeleton) -> Vec<Joint> {
    const TABLE: [(&str, &str); 12] = [
        ("pelvis", "root"),
        ("spine_01", "spine05"),
        ("spine_02", "spine02"),
        ("spine_03", "spine01"),
        ("neck_01", "neck01"),
        ("head", "head"),
        ("clavicle", "clavicle.#"),
        ("upperarm", "shoulder01.#"),
        ("lowerarm", "lowerarm01.#"),
        ("hand", "wrist.#"),
        ("thigh", "upperleg01.#"),
        ("calf", "lowerleg01.#"),
    ];
    let kept: Vec<Joint> = joints_of(rig)
        .into_iter()
        .filter(|j| side_name(&j.name, &TABLE, "", "").is_some() || j.name.starts_with("foot"))
        .collect();
    let rename = |name: &str| {
        side_name(name, &TABLE, "L", "R")
            .unwrap_or_else(|| format!("foot.{}", if name.ends_with("_l") { "L" } else { "R" }))
    };
    let mut joints: Vec<Joint> = kept
        .into_iter()
        .map(|j| Joint {
            name: rename(&j.name),
            parent: j.parent.as_deref().map(rename),
            position: j.position,
        })
        .collect();
    insert_between(&mut joints, "spine05", "spine02", &["spine04", "spine03"]);
    insert_between(&mut joints, "neck01", "head", &["neck02", "neck03"]);
    let root = joints[0].position;
    for side in ["L", "R"] {
        let pelvis = format!("pelvis.{side}");
        joints.push(Joint {
            name: pelvis.clone(),
            parent: Some("root".into()),
            position: root,
        });
        let thigh = joints
            .iter_mut()
            .find(|j| j.name == format!("upperleg01.{side}"))
            .unwrap();
        thigh.parent = Some(pelvis);
        let s = |n: &str| format!("{n}.{side}");
        insert_between(
            &mut joints,
            &s("upperleg01"),
            &s("lowerleg01"),
            &[&s("upperleg02")],
        );
        insert_between(
            &mut joints,
            &s("lowerleg01"),
            &s("foot"),
            &[&s("lowerleg02")],
        );
        insert_between(
            &mut joints,
            &s("shoulder01"),
            &s("lowerarm01"),
            &[&s("upperarm02")],
        );
        insert_between(
            &mut joints,
            &s("lowerarm01"),
            &s("wrist"),
            &[&s("lowerarm02")],
        );
        let shoulder = joints
            .iter()
            .find(|j| j.name == s("shoulder01"))
            .unwrap()
            .position;
        let x = if side == "L" { 1.0 } else { -1.0 };
        let chest = joints
            .iter()
            .find(|j| j.name == "spine01")
            .unwrap()
            .position;
        joints.push(Joint {
            name: s("breast"),
            parent: Some("spine01".into()),
            position: chest + DVec3::new(0.25 * x * shoulder.x.abs(), 1.0, 0.4),
        });
    }
    parents_first(joints)
}

/// Adds `names` evenly on the bone `parent -> child` (which must be a bone of `joints`).
pub fn insert_between(joints: &mut Vec<Joint>, parent: &str, child: &str, names: &[&str]) {
    let position =
        |joints: &[Joint], n: &str| joints.iter().find(|j| j.name == n).unwrap().position;
    let (a, b) = (position(joints, parent), position(joints, child));
    let mut previous = parent.to_string();
    for (k, name) in names.iter().enumerate() {
        let t = (k + 1) as f64 / (names.len() + 1) as f64;
        joints.push(Joint {
            name: name.to_string(),
            parent: Some(previous.clone()),
            position: a.lerp(b, t),
        });
        previous = name.to_string();
    }
    let c = joints.iter_mut().find(|j| j.name == child).unwrap();
    assert_eq!(
        c.parent.as_deref(),
        Some(parent),
        "{child} is not a child of {parent}"
    );
    c.parent = Some(previous);
    let moved = std::mem::take(joints);
    *joints = parents_first(moved);
}

/// The same joints in their order, except that a joint listed before its parent moves to
/// just after it.
pub fn parents_first(joints: Vec<Joint>) -> Vec<Joint> {
    let mut waiting: HashMap<String, Vec<Joint>> = HashMap::new();
    let mut placed_names: HashSet<String> = HashSet::new();
    let mut placed = Vec::with_capacity(joints.len());
    for joint in joints {
        let ready = joint
            .parent
            .as_deref()
            .is_none_or(|p| placed_names.contains(p));
        if !ready {
            let parent = joint.parent.clone().unwrap_or_default();
            waiting.entry(parent).or_default().push(joint);
            continue;
        }
        let mut stack = vec![joint];
        while let Some(j) = stack.pop() {
            let children = waiting.remove(&j.name).unwrap_or_default();
            placed_names.insert(j.name.clone());
            placed.push(j);
            stack.extend(children.into_iter().rev());
        }
    }
    assert!(waiting.is_empty(), "some joints have no parent in the rig");
    placed
}

/// A random order of `rig`'s joints that keeps parents first (seeded, reproducible).
pub fn permuted(rig: &Skeleton, seed: u64) -> Skeleton {
    let joints = joints_of(rig);
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 33) as usize
    };
    let mut placed: Vec<Joint> = Vec::new();
    let mut pending = joints;
    while !pending.is_empty() {
        let ready: Vec<usize> = (0..pending.len())
            .filter(|&i| {
                pending[i]
                    .parent
                    .as_deref()
                    .is_none_or(|p| placed.iter().any(|q| q.name == p))
            })
            .collect();
        let pick = ready[next() % ready.len()];
        placed.push(pending.remove(pick));
    }
    skeleton_of(&placed)
}
