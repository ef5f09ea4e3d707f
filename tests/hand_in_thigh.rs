//! A hand pushed into the thigh, built here by posing the template: the skin passes through
//! itself, and the body's volume (arm, hand, thigh, torso) has a handle, so no cage on the
//! skin itself can be free of intersections and no sphere map of the volume exists. On the
//! skin (`--envelope off`) the cage and retarget commands fail with a message and write
//! nothing; by default (`auto`) and with `on` the envelope cuts the handle and the cage on it
//! repairs to no pair. Heavy: run with `cargo test --release`.

#[path = "common/command_line.rs"]
mod command_line;
#[path = "common/poses.rs"]
mod poses;
#[path = "common/sample_data.rs"]
mod sample_data;

use cagecast::envelope::{build_envelope, EnvelopeOptions};
use cagecast::repair::intersect;
use command_line::{repaired_cage, scratch_folder};
use poses::{hand_in_thigh_template, write_character};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The posed template written into a scratch folder of its own: the folder, the OBJ and the
/// skeleton JSON.
fn posed_files(test: &str) -> (PathBuf, PathBuf, PathBuf) {
    let dir = scratch_folder(test);
    let (skin, rig) = hand_in_thigh_template();
    let (obj, json) = write_character(&dir, "posed", &skin, &rig);
    (dir, obj, json)
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build; run with cargo test --release"
)]
fn the_envelope_cuts_the_handle_between_hand_and_thigh() {
    let (skin, rig) = hand_in_thigh_template();
    let crossing = intersect::intersecting_pairs(skin.positions(), skin.triangles());
    assert!(!crossing.is_empty(), "the posed skin passes through itself");
    let joints: Vec<_> = (0..rig.len()).map(|j| rig.position(j)).collect();
    let envelope = build_envelope(
        skin.positions(),
        skin.triangles(),
        &joints,
        &EnvelopeOptions::default(),
    )
    .expect("a genus-0 envelope");
    assert_eq!(envelope.mesh.genus(), 0);
    let left_arm = ["upperarm_l", "lowerarm_l", "hand_l"].map(|n| rig.find(n));
    assert!(
        envelope
            .report
            .cuts
            .iter()
            .any(|cut| left_arm.contains(&cut.nearest_joint)),
        "a cut at the left arm: {:?}",
        envelope.report.cuts
    );
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build; run with cargo test --release"
)]
fn a_cage_on_the_skin_fails_and_by_default_one_on_the_envelope_repairs_clean() {
    let (dir, obj, json) = posed_files("hand-in-thigh");
    let (output, report) = (dir.join("cage.obj"), dir.join("report.json"));
    let out = repaired_cage(&obj, &json, "off", &[], &output, &report);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("cagecast: error: "), "{stderr}");
    assert!(
        !output.exists() && !report.exists(),
        "a failed cage writes nothing"
    );

    for mode in ["auto", "on"] {
        let out = repaired_cage(&obj, &json, mode, &[], &output, &report);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{mode}: {stderr}");
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
        assert_eq!(report["envelope"]["used"], true, "{mode}");
        let reason = report["envelope"]["reason"].as_str().unwrap();
        assert_eq!(
            reason.starts_with("no cage on the skin itself: "),
            mode == "auto",
            "{reason}"
        );
        assert_eq!(report["repair"]["complete"], true, "{mode}");
        assert_eq!(report["repair"]["after"]["intersecting_pairs"], 0, "{mode}");
        assert_eq!(report["repair"]["after"]["sphere_folds"], 0, "{mode}");
    }
}

fn retarget(target: (&Path, &Path), envelope: &str, output: &Path) -> Output {
    let data = sample_data::folder();
    Command::new(env!("CARGO_BIN_EXE_cagecast"))
        .args(["retarget", "--quiet", "--envelope", envelope])
        .arg("--template-skin")
        .arg(data.join("template.obj"))
        .arg("--template-skeleton")
        .arg(data.join("template.skeleton.json"))
        .arg("--target-skin")
        .arg(target.0)
        .arg("--target-skeleton")
        .arg(target.1)
        .arg("-o")
        .arg(output)
        .arg("--report")
        .arg(output.join("report.json"))
        .output()
        .unwrap()
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build; run with cargo test --release"
)]
fn a_retarget_into_the_posed_skin_fails_on_it_and_by_default_uses_its_envelope() {
    let (dir, obj, json) = posed_files("hand-in-thigh-retarget");
    let output = dir.join("out");
    let out = retarget((&obj, &json), "off", &output);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("cagecast: error: ") && stderr.contains("posed.obj: a Section ray"),
        "the error names the target's skin: {stderr}"
    );
    assert!(!output.exists(), "a failed retarget writes nothing");

    let out = retarget((&obj, &json), "auto", &output);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(output.join("report.json")).unwrap())
            .unwrap();
    let envelope = &report["envelope"];
    assert!(
        envelope["template"].is_null(),
        "the template keeps its skin"
    );
    assert_eq!(envelope["target"]["used"], true);
    let reason = envelope["target"]["reason"].as_str().unwrap();
    assert!(
        reason.starts_with("no cage on the skin itself: "),
        "{reason}"
    );
    for side in ["template", "target"] {
        let repair = &report["repair"][side];
        assert_eq!(repair["after"]["intersecting_pairs"], 0, "{side}: {repair}");
    }
}
