//! The `cagecast` command line: outputs and reports on good input, a clear message, a non-zero
//! exit and no output file on bad input.

#[path = "common/command_line.rs"]
mod command_line;
use command_line::scratch_folder;
use std::path::{Path, PathBuf};
use std::process::Command;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/makehuman")
        .join(name)
}

fn scratch(test: &str) -> PathBuf {
    scratch_folder(&format!("cli-{test}"))
}

fn cage_command(
    skin: &Path,
    skeleton: &Path,
    ends: &str,
    output: &Path,
    report: &Path,
) -> std::process::Output {
    cage_command_with(skin, skeleton, &["--end-joints", ends], output, report)
}

fn cage_command_with(
    skin: &Path,
    skeleton: &Path,
    extra: &[&str],
    output: &Path,
    report: &Path,
) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cagecast"))
        .args(["cage", "--skin"])
        .arg(skin)
        .arg("--skeleton")
        .arg(skeleton)
        .args(extra)
        .args(["--density", "8,4,2", "-o"])
        .arg(output)
        .arg("--report")
        .arg(report)
        .output()
        .unwrap()
}

const ENDS: &str = "hand_l,hand_r,foot_l,foot_r,head";

#[test]
fn cage_writes_the_cage_and_a_report() {
    let dir = scratch("good");
    let (cage, report) = (dir.join("cage.obj"), dir.join("report.json"));
    let out = cage_command(
        &data("template.obj"),
        &data("template.skeleton.json"),
        ENDS,
        &cage,
        &report,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mesh = cagecast::io::obj::read_obj(&cage).unwrap();
    assert_eq!(mesh.positions.len(), 508);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(report["cage"]["vertices"], 508);
    for key in ["mean", "max", "mean_percent", "max_percent"] {
        assert!(report["skin_to_cage"][key].as_f64().unwrap() > 0.0, "{key}");
    }
    assert!(report["overshoot"]["rays_replaced"].is_u64());
    assert!(
        report["overshoot"]["rays_through_cavities"]
            .as_u64()
            .unwrap()
            > 0,
        "the template's mouth"
    );
    assert!(report["times_ms"]["cage"].as_f64().unwrap() > 0.0);
}

/// `ends` is the --end-joints value, optionally followed by more flags.
fn expect_failure(test: &str, skin: &Path, skeleton: &Path, ends: &str, message: &str) {
    let dir = scratch(test);
    let (cage, report) = (dir.join("cage.obj"), dir.join("report.json"));
    let mut extra = vec!["--end-joints"];
    extra.extend(ends.split(' '));
    let out = cage_command_with(skin, skeleton, &extra, &cage, &report);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{test}: should fail");
    assert!(
        stderr.contains(message),
        "{test}: '{stderr}' lacks '{message}'"
    );
    assert!(!cage.exists() && !report.exists(), "{test}: wrote output");
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "{test}: left files behind"
    );
}

#[test]
fn an_open_skin_is_prepared_with_found_end_joints_and_progress_lines() {
    let dir = scratch("prepared");
    let text = std::fs::read_to_string(data("template.obj")).unwrap();
    let last_face = text.rfind("\nf ").unwrap();
    let open = dir.join("open.obj");
    std::fs::write(&open, &text[..last_face + 1]).unwrap();
    let (cage, report) = (dir.join("cage.obj"), dir.join("report.json"));
    let out = cage_command_with(&open, &data("template.skeleton.json"), &[], &cage, &report);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("cage: prepare done"),
        "one line per stage when piped: {stderr}"
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("preparation: closed a hole of 4 boundary vertices"),
        "{stdout}"
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let preparation = &report["preparation"];
    assert_eq!(
        preparation["skin"]["holes_closed"][0]["boundary_vertices"],
        4
    );
    assert_eq!(preparation["end_joints"]["chosen_by"], "names");
    assert_eq!(
        preparation["end_joints"]["joints"],
        serde_json::json!(["hand_l", "hand_r", "foot_l", "foot_r", "head"])
    );
    assert_eq!(report["cage"]["vertices"], 508);
}

#[test]
fn an_unknown_end_joint_gets_suggestions_naming_the_rig_file() {
    let skeleton = data("template.skeleton.json");
    expect_failure(
        "suggestion",
        &data("template.obj"),
        &skeleton,
        "LeftHand,hand_r,foot_l,foot_r,Head",
        "did you mean `hand_l`",
    );
    expect_failure(
        "file named",
        &data("template.obj"),
        &skeleton,
        "LeftHand,hand_r,foot_l,foot_r,Head",
        "template.skeleton.json: end joint 'LeftHand' is not a joint of this rig",
    );
}

#[test]
fn bad_inputs_fail_with_a_message_and_no_output() {
    let dir = scratch("inputs");
    let text = std::fs::read_to_string(data("template.obj")).unwrap();
    let last_face = text.rfind("\nf ").unwrap();
    let open = dir.join("open.obj");
    std::fs::write(&open, &text[..last_face + 1]).unwrap();
    expect_failure(
        "open",
        &open,
        &data("template.skeleton.json"),
        &format!("{ENDS} --strict"),
        "boundary loop",
    );
    let nan = dir.join("nan.obj");
    std::fs::write(&nan, text.replacen("v -0.337867", "v nan", 1)).unwrap();
    expect_failure(
        "nan",
        &nan,
        &data("template.skeleton.json"),
        ENDS,
        "vertex 1 has a non-finite coordinate",
    );
    expect_failure(
        "unknown end joint",
        &data("template.obj"),
        &data("template.skeleton.json"),
        "hand_l,tail",
        "'tail'",
    );
    let rig = std::fs::read_to_string(data("template.skeleton.json")).unwrap();
    let cycle = dir.join("cycle.json");
    std::fs::write(&cycle, rig.replacen("\"parent\": -1", "\"parent\": 1", 1)).unwrap();
    expect_failure("cycle", &data("template.obj"), &cycle, ENDS, "root");
    expect_failure(
        "missing file",
        &dir.join("nothing.obj"),
        &data("template.skeleton.json"),
        ENDS,
        "nothing.obj",
    );
}

fn retarget_command(output: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cagecast"))
        .arg("retarget")
        .arg("--template-skin")
        .arg(data("template.obj"))
        .arg("--template-skeleton")
        .arg(data("template.skeleton.json"))
        .arg("--target-skin")
        .arg(data("chubby.obj"))
        .arg("--target-skeleton")
        .arg(data("chubby.skeleton.json"))
        .args(["--end-joints", ENDS, "--density", "8,4,2", "--embed"])
        .arg(data("template_muscles.obj"))
        .arg("-o")
        .arg(output)
        .arg("--report")
        .arg(output.join("report.json"))
        .args(extra)
        .output()
        .unwrap()
}

fn report_of(output: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(output.join("report.json")).unwrap()).unwrap()
}

#[test]
fn retarget_writes_cages_mapped_skin_and_muscles_and_reports_the_skin_fit() {
    let dir = scratch("retarget");
    let fitted = dir.join("fitted");
    let out = retarget_command(&fitted, &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for file in [
        "template_cage.obj",
        "target_cage.obj",
        "mapped_skin.obj",
        "template_muscles.obj",
    ] {
        assert!(fitted.join(file).exists(), "{file}");
    }
    let muscles = cagecast::io::obj::read_obj(&fitted.join("template_muscles.obj")).unwrap();
    let pack = cagecast::io::obj::read_obj(&data("template_muscles.obj")).unwrap();
    assert_eq!(
        muscles.objects.iter().map(|o| &o.name).collect::<Vec<_>>(),
        pack.objects.iter().map(|o| &o.name).collect::<Vec<_>>()
    );
    let report = report_of(&fitted);
    let stdout = String::from_utf8_lossy(&out.stdout);
    for side in ["template", "target"] {
        let r = &report["repair"][side];
        let line = format!(
            "repair ({side}): {} -> 0 intersecting face pairs, {} -> {} sphere folds in ",
            r["before"]["intersecting_pairs"],
            r["before"]["sphere_folds"],
            r["after"]["sphere_folds"]
        );
        assert!(
            stdout.contains(&line) && stdout.contains("s (both cages together)"),
            "{line:?} in {stdout}"
        );
        assert_eq!(
            Some(r["folded_faces"].as_array().unwrap().len() as u64),
            r["after"]["sphere_folds"].as_u64(),
            "{side}: {r}"
        );
    }
    let (inside, mapped) = (
        report["fit"]["embedded_inside_target"].as_f64().unwrap(),
        report["fit"]["embedded_inside_target_mapped"]
            .as_f64()
            .unwrap(),
    );
    assert!(
        inside >= mapped,
        "the skin fit keeps muscles in: {inside} < {mapped}"
    );
    assert!((report["skin_fit"]["radius_fraction"].as_f64().unwrap() - 0.02).abs() < 1e-12);
    assert!(report["skin_fit"]["moved_points"].as_u64().unwrap() > 0);
    assert!(report["times_ms"]["skin_fit"].as_f64().unwrap() > 0.0);

    let plain = dir.join("plain");
    let out = retarget_command(&plain, &["--no-skin-fit"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = report_of(&plain);
    assert!(report["skin_fit"].is_null());
    assert_eq!(
        report["fit"]["embedded_inside_target"],
        report["fit"]["embedded_inside_target_mapped"]
    );
    assert_eq!(
        std::fs::read(plain.join("mapped_skin.obj")).unwrap(),
        std::fs::read(fitted.join("mapped_skin.obj")).unwrap(),
        "the skin fit leaves the measured skin alone"
    );

    let refused = dir.join("refused");
    let out = retarget_command(&refused, &["--skin-fit", "0"]);
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("skin fit radius 0 must be a fraction"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!refused.exists(), "no output on a refused radius");
}

fn listing(folder: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(folder)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// `cage -o existing.obj --report <under a regular file>` fails before any work, and the
/// existing cage keeps its bytes; a report path equal to the cage path is refused.
#[test]
fn a_bad_report_path_keeps_the_existing_cage_and_leaves_no_stray_file() {
    let dir = scratch("keep");
    let cage = dir.join("existing.obj");
    std::fs::write(&cage, b"earlier cage").unwrap();
    std::fs::write(dir.join("bad"), b"a regular file").unwrap();
    let (skin, rig) = (data("template.obj"), data("template.skeleton.json"));
    for report in [dir.join("bad/report.json"), cage.clone()] {
        let started = std::time::Instant::now();
        let out = cage_command(&skin, &rig, ENDS, &cage, &report);
        assert!(!out.status.success());
        assert!(
            started.elapsed().as_secs_f64() < 2.0,
            "failed only after the work"
        );
        assert_eq!(std::fs::read(&cage).unwrap(), b"earlier cage");
        assert_eq!(listing(&dir), vec!["bad", "existing.obj"]);
    }
    let out = cage_command(&skin, &rig, ENDS, &skin, &dir.join("r.json"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("would overwrite the input"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `retarget -o <regular file>` and a report that is one of the outputs (an `--embed`
/// file's name) fail at once; the
/// earlier results in the folder keep their bytes.
#[test]
fn retarget_output_collisions_fail_at_once_and_keep_earlier_results() {
    let dir = scratch("retarget-keep");
    let file = dir.join("not_a_folder");
    std::fs::write(&file, b"x").unwrap();
    let started = std::time::Instant::now();
    let out = retarget_command(&file, &[]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("is not a folder"), "{stderr}");
    let folder = dir.join("out");
    std::fs::create_dir(&folder).unwrap();
    std::fs::write(folder.join("template_cage.obj"), b"earlier").unwrap();
    let collide = folder.join("template_cage.obj");
    let embed_named_like_the_report = dir.join("report.json");
    std::fs::write(&embed_named_like_the_report, b"v 0 0 0").unwrap();
    let out = retarget_command(
        &folder,
        &["--embed", embed_named_like_the_report.to_str().unwrap()],
    );
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("are the same file"), "{stderr}");
    assert!(
        started.elapsed().as_secs_f64() < 2.0,
        "failed only after the work"
    );
    assert_eq!(std::fs::read(&collide).unwrap(), b"earlier");
    assert_eq!(listing(&folder), vec!["template_cage.obj"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_negative_density_is_read_as_a_value_and_refused() {
    let dir = scratch("density");
    let out = Command::new(env!("CARGO_BIN_EXE_cagecast"))
        .args(["cage", "--skin"])
        .arg(data("template.obj"))
        .arg("--skeleton")
        .arg(data("template.skeleton.json"))
        .args(["--end-joints", ENDS, "--density", "-8,8,4", "-o"])
        .arg(dir.join("cage.obj"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("d_c = -8 must be a positive count"),
        "{stderr}"
    );
    assert_eq!(listing(&dir), Vec::<String>::new());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `cage --repair` on the template at (8,4,2), stopped after `rounds` rounds.
fn repair_command(output: &Path, rounds: &str, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cagecast"))
        .args(["cage", "--skin"])
        .arg(data("template.obj"))
        .arg("--skeleton")
        .arg(data("template.skeleton.json"))
        .args(["--end-joints", ENDS, "--density", "8,4,2", "--repair"])
        .args(["--repair-rounds", rounds])
        .args(extra)
        .arg("-o")
        .arg(output)
        .output()
        .unwrap()
}

#[test]
fn a_repair_that_leaves_pairs_fails_and_names_them_unless_residuals_are_allowed() {
    let dir = scratch("residual");
    let cage = dir.join("cage.obj");
    // No round at all: the template's (8,4,2) cage keeps the pairs it was built with.
    let out = repair_command(&cage, "0", &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("repair incomplete: cage: the repair left")
            && stderr.contains("pairs of cage faces that intersect or touch: faces ")
            && stderr.contains("(joints "),
        "{stderr}"
    );
    assert!(!cage.exists(), "an incomplete repair writes no cage");
    let out = repair_command(&cage, "0", &["--allow-residual"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning: cage: the repair left"),
        "{stderr}"
    );
    assert!(cage.exists(), "--allow-residual writes the cage");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("repair: ") && !stdout.contains("usable"),
        "an incomplete repair is not called usable: {stdout}"
    );
}

/// The closing line states the repair's outcome, as the report counts it; a repair that left
/// sphere folds but no faces meeting (slim_female's whole-body cage at (8,4,2) stopped after
/// one round: 11 -> 0 pairs, 30 -> 19 folds) is called usable, not clean.
#[test]
fn a_repair_prints_its_outcome_and_says_when_folds_are_left() {
    let dir = scratch("repair-outcome");
    let (cage, report) = (dir.join("cage.obj"), dir.join("report.json"));
    let mut folds_seen = false;
    for extra in [
        &["--end-joints", ENDS, "--repair"][..],
        &["--whole-body", "--repair"],
        &["--whole-body", "--repair", "--repair-rounds", "1"],
    ] {
        let out = cage_command_with(
            &data("slim_female.obj"),
            &data("slim_female.skeleton.json"),
            extra,
            &cage,
            &report,
        );
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{extra:?}: {stdout}");
        let repair = &report_of(&dir)["repair"];
        let count = |when: &str, what: &str| repair[when][what].as_u64().unwrap();
        let line = format!(
            "repair: {} -> 0 intersecting face pairs, {} -> {} sphere folds in ",
            count("before", "intersecting_pairs"),
            count("before", "sphere_folds"),
            count("after", "sphere_folds")
        );
        assert!(stdout.contains(&line), "{extra:?}: {line:?} in {stdout}");
        let folds = count("after", "sphere_folds");
        folds_seen |= folds > 0;
        let unclean = format!(": usable (no faces meet), not clean ({folds} faces' patches");
        assert_eq!(stdout.contains(&unclean), folds > 1, "{extra:?}: {stdout}");
        assert_eq!(
            stdout.contains("not clean"),
            folds > 0,
            "{extra:?}: {stdout}"
        );
        assert_eq!(repair["clean"], folds == 0, "{extra:?}: {repair}");
        let listed = repair["folded_faces"].as_array().unwrap();
        assert_eq!(listed.len() as u64, folds, "{extra:?}: {repair}");
        let triangles = report_of(&dir)["cage"]["triangles"].as_u64().unwrap();
        let rig = std::fs::read_to_string(data("slim_female.skeleton.json")).unwrap();
        for fold in listed {
            let face = fold["face"].as_u64().unwrap();
            assert!(
                (1..=triangles).contains(&face),
                "{extra:?}: 1-based: {fold}"
            );
            let joints = fold["joints"].as_array().unwrap();
            assert!(
                !joints.is_empty()
                    && joints
                        .iter()
                        .all(|j| rig.contains(&format!("\"{}\"", j.as_str().unwrap()))),
                "{extra:?}: the rig's joints: {fold}"
            );
        }
    }
    assert!(
        folds_seen,
        "no repair here left a fold, so the not-clean line went untested: pick a cage that keeps one"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_retarget_whose_repair_leaves_pairs_fails_without_output() {
    let dir = scratch("retarget-residual");
    let out = retarget_command(&dir, &["--repair", "--repair-rounds", "0"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("repair incomplete: template cage: the repair left"),
        "{stderr}"
    );
    assert!(!dir.join("target_cage.obj").exists() && !dir.join("report.json").exists());
}
