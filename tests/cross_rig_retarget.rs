//! Retargeting between rigs of different sources (issue 12): the template's game-engine rig
//! into every (character, rig style) fits as well as into the same rig, the report lists the
//! part match, and bodies whose parts differ give their own status naming the part.

mod common;

#[path = "common/sample_data.rs"]
mod sample_data;

use cagecast::cage::layout::{Part, Side};
use cagecast::cage::{CageError, CageOptions};
use cagecast::ffi::cagecast_status;
use cagecast::io::obj::read_obj;
use cagecast::progress::Progress;
use cagecast::retarget::{match_parts, retarget, skin_fit, Character, Retargeted};
use cagecast::skeleton::Skeleton;
use cagecast::Error;
use common::rigs::{self, styled, Style, STYLES};
use glam::DVec3;
use sample_data::{character, folder, CHARACTERS};

fn template() -> (cagecast::mesh::Mesh, Skeleton, Vec<usize>) {
    let (skin, rig) = character("template").unwrap();
    let ends = rig.find_all(&rigs::end_joint_names(Style::Game)).unwrap();
    (skin, rig, ends)
}

/// The template's game rig with a three-joint tail from the pelvis, backwards and down.
fn with_tail(rig: &Skeleton) -> Skeleton {
    let mut joints = rigs::joints_of(rig);
    let pelvis = rig.position(0);
    let mut parent = rig.name(0).to_string();
    for k in 1..=3 {
        let name = format!("tail_0{k}");
        joints.push(rigs::Joint {
            name: name.clone(),
            parent: Some(parent),
            position: pelvis + DVec3::new(0.0, -0.25, -0.3) * k as f64,
        });
        parent = name;
    }
    rigs::skeleton_of(&joints)
}

#[test]
fn a_tail_on_the_target_only_is_named() {
    let (skin, rig, ends) = template();
    let tailed = with_tail(&rig);
    let mut tailed_ends = tailed
        .find_all(&rigs::end_joint_names(Style::Game))
        .unwrap();
    tailed_ends.push(tailed.find("tail_03").unwrap());
    let t = Character {
        skin: &skin,
        rig: &rig,
        end_joints: &ends,
        region_end_joints: &ends,
    };
    let target = Character {
        skin: &skin,
        rig: &tailed,
        end_joints: &tailed_ends,
        region_end_joints: &tailed_ends,
    };
    let error = match_parts(t, target, &[], &CageOptions::default())
        .err()
        .unwrap();
    let Error::Cage(CageError::BodiesDiffer(mismatch)) = &error else {
        panic!("{error}");
    };
    assert_eq!(
        (mismatch.part, mismatch.present_on),
        (Part::Extra, Side::Target)
    );
    let message = error.to_string();
    assert!(
        message.contains("target has a part") && message.contains("tail_03"),
        "{message}"
    );
    assert_eq!(
        cagecast_status::of(&error),
        cagecast_status::CAGECAST_BODIES_DIFFER
    );
}

#[test]
fn a_rig_missing_the_left_arm_is_named() {
    let (skin, rig, ends) = template();
    let one_armed = rig
        .find_all(&["hand_r", "foot_l", "foot_r", "head"])
        .unwrap();
    let t = Character {
        skin: &skin,
        rig: &rig,
        end_joints: &ends,
        region_end_joints: &ends,
    };
    let target = Character {
        skin: &skin,
        rig: &rig,
        end_joints: &one_armed,
        region_end_joints: &one_armed,
    };
    let error = match_parts(t, target, &[], &CageOptions::default())
        .err()
        .unwrap();
    let Error::Cage(CageError::BodiesDiffer(mismatch)) = &error else {
        panic!("{error}");
    };
    assert_eq!(
        (mismatch.part, mismatch.present_on),
        (Part::LeftArm, Side::Template)
    );
    assert!(error.to_string().contains("left arm"), "{error}");
    assert!(error.to_string().contains("hand_l"), "{error}");
}

#[test]
fn a_joint_map_overrides_the_automatic_match() {
    let (skin, rig, ends) = template();
    let map = [
        (rig.find("hand_l").unwrap(), rig.find("hand_r").unwrap()),
        (rig.find("hand_r").unwrap(), rig.find("hand_l").unwrap()),
    ];
    let t = Character {
        skin: &skin,
        rig: &rig,
        end_joints: &ends,
        region_end_joints: &ends,
    };
    let matched = match_parts(t, t, &map, &CageOptions::default()).unwrap();
    let arm = matched
        .parts
        .iter()
        .find(|m| m.part == Part::LeftArm)
        .unwrap();
    assert!(arm.template_joints.contains(&"hand_l".to_string()));
    assert!(
        arm.target_joints.contains(&"hand_r".to_string()),
        "the map makes the target's right arm match the template's left: {arm:?}"
    );
}

fn retarget_into(target: Character, muscles: &[DVec3]) -> Retargeted {
    let (skin, rig, ends) = template();
    let t = Character {
        skin: &skin,
        rig: &rig,
        end_joints: &ends,
        region_end_joints: &ends,
    };
    retarget(
        t,
        target,
        muscles,
        &CageOptions::with_density(8, 8, 4),
        None,
        Some(skin_fit::DEFAULT_RADIUS),
        Progress::none(),
    )
    .unwrap()
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build; run with cargo test --release"
)]
fn the_game_rig_retargets_into_every_rig_style_as_into_the_same_rig() {
    let muscles = read_obj(&folder().join("template_muscles.obj"))
        .unwrap()
        .positions;
    for name in CHARACTERS {
        let (skin, game) = character(name).unwrap();
        let mut same_rig: Option<(f64, f64)> = None;
        for style in STYLES {
            let styled = styled(&game, style);
            let target = Character {
                skin: &skin,
                rig: &styled.rig,
                end_joints: &styled.end_joints,
                region_end_joints: &styled.end_joints,
            };
            let r = retarget_into(target, &muscles);
            let mean = r.fit.percent(r.fit.mapped_to_target.mean);
            let inside = 100.0 * r.embedded_inside.unwrap();
            let parts: Vec<&str> = r.part_match.iter().map(|m| m.part.name()).collect();
            println!(
                "{name} {style:?}: Metro mean {mean:.4}%, inside {inside:.3}%, parts {parts:?}"
            );
            assert_eq!(r.part_match.len(), 6, "{name} {style:?}");
            match same_rig {
                None => same_rig = Some((mean, inside)),
                Some((m0, i0)) => {
                    assert!(
                        (mean - m0).abs() <= 0.02,
                        "{name} {style:?}: mean {mean} vs {m0}"
                    );
                    assert!(
                        (inside - i0).abs() <= 0.02,
                        "{name} {style:?}: inside {inside} vs {i0}"
                    );
                }
            }
        }
    }
}
