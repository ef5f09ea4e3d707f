//! End joints on the sample rig, a Mixamo-style renamed copy, a copy with extra spine and neck
//! joints, a copy with a tail, and the same rigs with names no convention knows.

use super::*;
use crate::io::skeleton_json::read_skeleton_json;

const PERSON_PICKS: [&str; 5] = ["hand_l", "hand_r", "foot_l", "foot_r", "head"];

/// A rig as plain arrays, to edit.
#[derive(Clone)]
struct Rig {
    names: Vec<String>,
    parents: Vec<i64>,
    positions: Vec<DVec3>,
}

impl Rig {
    fn sample() -> Rig {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("data/makehuman/template.skeleton.json");
        let file = read_skeleton_json(&path).unwrap();
        Rig {
            names: file.names,
            parents: file.parents,
            positions: file.positions,
        }
    }

    fn skeleton(&self) -> Skeleton {
        Skeleton::new(&self.positions, &self.parents, self.names.clone()).unwrap()
    }

    fn index(&self, name: &str) -> usize {
        self.names.iter().position(|n| n == name).unwrap()
    }

    /// Inserts a joint called `name` halfway along the bone into `child`.
    fn split_bone(&mut self, child: &str, name: &str) {
        let c = self.index(child);
        let p = self.parents[c] as usize;
        self.names.push(name.into());
        self.parents.push(p as i64);
        self.positions
            .push((self.positions[p] + self.positions[c]) * 0.5);
        self.parents[c] = (self.names.len() - 1) as i64;
    }

    /// Appends a chain of joints from `from`, each `step` on from the last.
    fn add_chain(&mut self, from: &str, name: &str, count: usize, step: DVec3) {
        let mut parent = self.index(from);
        for k in 0..count {
            self.names.push(format!("{name}{k}"));
            self.parents.push(parent as i64);
            self.positions.push(self.positions[parent] + step);
            parent = self.names.len() - 1;
        }
    }

    fn renamed(&self, rename: impl Fn(&str) -> String) -> Rig {
        Rig {
            names: self.names.iter().map(|n| rename(n)).collect(),
            ..self.clone()
        }
    }

    /// Names no convention knows: structure and geometry alone must decide.
    fn anonymous(&self) -> Rig {
        Rig {
            names: (0..self.names.len())
                .map(|j| format!("bone{j:03}"))
                .collect(),
            ..self.clone()
        }
    }

    fn picks(&self, indices: &[usize]) -> Vec<usize> {
        let mut picks = indices.to_vec();
        picks.sort_unstable();
        picks
    }

    fn person_picks(&self) -> Vec<usize> {
        self.picks(&PERSON_PICKS.map(|n| self.index(n)))
    }
}

/// MakeHuman game-engine names to Mixamo's, with the `mixamorig:` prefix.
fn mixamo(name: &str) -> String {
    let side = |n: &str| match n.rsplit_once('_') {
        Some((base, "l")) => Some(("Left", base.to_string())),
        Some((base, "r")) => Some(("Right", base.to_string())),
        _ => None,
    };
    let base = match name {
        "pelvis" => "Hips".into(),
        "spine_01" => "Spine".into(),
        "spine_02" => "Spine1".into(),
        "spine_03" => "Spine2".into(),
        "neck_01" => "Neck".into(),
        "head" => "Head".into(),
        "head_end" => "HeadTop_End".into(),
        n => match side(n) {
            Some((s, base)) => {
                let part = match base.as_str() {
                    "thigh" => "UpLeg",
                    "calf" => "Leg",
                    "foot" => "Foot",
                    "ball" => "ToeBase",
                    "clavicle" => "Shoulder",
                    "upperarm" => "Arm",
                    "lowerarm" => "ForeArm",
                    "hand" => "Hand",
                    other => return format!("mixamorig:{s}Hand{}", other.replace('_', "")),
                };
                format!("{s}{part}")
            }
            None => n.replace('_', ""),
        },
    };
    format!("mixamorig:{base}")
}

#[test]
fn the_sample_rig_gets_the_joints_a_person_picks() {
    let rig = Rig::sample();
    let found = find_end_joints(&rig.skeleton()).unwrap();
    assert!(found.by_name);
    let names: Vec<&str> = found
        .joints
        .iter()
        .map(|&j| rig.names[j].as_str())
        .collect();
    assert_eq!(names, PERSON_PICKS);
    assert!(
        found.extra_candidates.is_empty(),
        "{:?}",
        found.extra_candidates
    );
}

#[test]
fn structure_alone_finds_the_same_joints_on_the_sample_rig() {
    let rig = Rig::sample();
    let found = find_end_joints(&rig.anonymous().skeleton()).unwrap();
    assert!(!found.by_name);
    assert_eq!(rig.picks(&found.joints), rig.person_picks());
}

#[test]
fn mixamo_names_are_recognised() {
    let rig = Rig::sample();
    let renamed = rig.renamed(mixamo);
    assert_eq!(renamed.names[rig.index("hand_l")], "mixamorig:LeftHand");
    assert_eq!(renamed.names[rig.index("foot_r")], "mixamorig:RightFoot");
    let found = find_end_joints(&renamed.skeleton()).unwrap();
    assert!(found.by_name);
    assert_eq!(found.joints, PERSON_PICKS.map(|n| rig.index(n)).to_vec());
}

#[test]
fn extra_spine_and_neck_joints_change_nothing() {
    let mut rig = Rig::sample();
    rig.split_bone("spine_02", "spine_01b");
    rig.split_bone("spine_03", "spine_02b");
    rig.split_bone("head", "neck_02");
    let by_name = find_end_joints(&rig.skeleton()).unwrap();
    assert_eq!(rig.picks(&by_name.joints), rig.person_picks());
    let by_structure = find_end_joints(&rig.anonymous().skeleton()).unwrap();
    assert!(!by_structure.by_name);
    assert_eq!(rig.picks(&by_structure.joints), rig.person_picks());
}

#[test]
fn a_tail_is_an_extra_candidate() {
    let mut rig = Rig::sample();
    let back = DVec3::new(0.0, -0.3, -0.9);
    rig.add_chain("pelvis", "tail_", 5, back);
    let on_tail = |joints: &[usize]| joints.iter().any(|&j| rig.names[j].starts_with("tail_"));
    let found = find_end_joints(&rig.skeleton()).unwrap();
    assert!(found.by_name);
    assert_eq!(found.extra_candidates.len(), 1);
    assert!(
        on_tail(&found.extra_candidates),
        "{:?}",
        found.extra_candidates
    );
    let anonymous = find_end_joints(&rig.anonymous().skeleton()).unwrap();
    assert_eq!(rig.picks(&anonymous.joints), rig.person_picks());
    assert!(on_tail(&anonymous.extra_candidates));
}

#[test]
fn unknown_names_get_the_nearest_names_suggested() {
    let rig = Rig::sample().renamed(mixamo).skeleton();
    let error = resolve_end_joints(&rig, &["LeftHand", "mixamorig:Head", "foot_l"]).unwrap_err();
    let EndJointError::Unknown { names } = &error else {
        panic!("{error:?}");
    };
    assert_eq!(names.len(), 2, "every unknown name is listed");
    assert_eq!(names[0].0, "LeftHand");
    assert_eq!(names[0].1[0], "mixamorig:LeftHand");
    assert_eq!(names[1].1[0], "mixamorig:LeftFoot");
    let message = error.to_string();
    assert!(
        message.contains("did you mean `mixamorig:LeftHand`"),
        "{message}"
    );
}

#[test]
fn a_rig_without_limbs_is_refused_with_what_was_found() {
    let mut rig = Rig {
        names: vec!["root".into()],
        parents: vec![-1],
        positions: vec![DVec3::ZERO],
    };
    rig.add_chain("root", "chain_", 10, DVec3::Y);
    let error = find_end_joints(&rig.skeleton()).unwrap_err();
    assert!(
        matches!(error, EndJointError::TooFewLimbs { .. }),
        "{error:?}"
    );
    assert!(error.to_string().contains("--end-joints"));
}

#[test]
fn names_are_compared_without_prefixes_case_or_separators() {
    assert_eq!(normalized("mixamorig:LeftHand"), "lefthand");
    assert_eq!(normalized("DEF-hand.L"), "handl");
    assert_eq!(normalized("Hand_L"), "handl");
    assert_eq!(edit_distance("kitten", "sitting"), 3);
}
