//! A closed skin of genus 1, built here from the bundled characters by joining their thighs
//! with a tube (as a modeller's weld of a hand to a hip would): it has no sphere map, so its
//! cages are repaired directly in 3D, on the skin itself. With `--envelope off` the cage and
//! retarget commands work on that skin; by default (`auto`) the envelope is used instead, as
//! for every skin that is not one closed genus-0 surface.

#[path = "common/command_line.rs"]
mod command_line;
#[path = "common/handles.rs"]
mod handles;
#[path = "common/poses.rs"]
mod poses;
#[path = "common/sample_data.rs"]
mod sample_data;

use cagecast::cage::{build_cage_for_rig, CageOptions};
use cagecast::progress::Progress;
use cagecast::repair::{intersect, repair_on_skin, RepairOptions};
use command_line::{repaired_cage, scratch_folder};
use handles::thighs_joined;
use poses::write_character;
use sample_data::{folder, END_JOINTS};
use std::path::Path;
use std::process::Command;

#[test]
fn joining_the_thighs_makes_a_closed_skin_of_genus_one_without_new_intersections() {
    let (skin, _) = sample_data::character("template").unwrap();
    let (joined, _) = thighs_joined("template");
    assert_eq!((skin.genus(), joined.genus()), (0, 1));
    // The bundled skin touches itself in a few places; the tube adds no crossing of its own.
    let pairs = |m: &cagecast::mesh::Mesh| {
        intersect::intersecting_pairs(m.positions(), m.triangles()).len()
    };
    assert_eq!(pairs(&joined), pairs(&skin));
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in a debug build; run with cargo test --release"
)]
fn cages_on_a_skin_with_a_handle_are_repaired_in_3d_to_no_pair_on_any_thread_count() {
    for name in ["template", "fat"] {
        let (skin, rig) = thighs_joined(name);
        let ends = rig.find_all(&END_JOINTS).unwrap();
        for (a, b, c) in [(8, 8, 4), (12, 12, 6)] {
            let options = CageOptions::with_density(a, b, c);
            let (_, cage) =
                build_cage_for_rig(&skin, &rig, &ends, &options, Progress::none()).unwrap();
            let repaired_on = |threads: usize| {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                pool.install(|| {
                    repair_on_skin(&skin, &cage, &RepairOptions::default(), Progress::none())
                })
                .unwrap()
            };
            let (fixed, report, sphere) = repaired_on(2);
            let label = format!("{name} ({a},{b},{c})");
            println!("{label}: {report:?}");
            assert!(
                sphere.is_none(),
                "{label}: a genus-1 skin has no sphere map"
            );
            assert!(
                report.before.intersecting_pairs > 0,
                "{label}: nothing to repair"
            );
            assert!(report.is_complete(), "{label}");
            // Without a sphere map a fold is a face turned against the skin under it.
            assert!(report.before.sphere_folds > 0, "{label}: no fold as built");
            assert_eq!(report.after.sphere_folds, 0, "{label}");
            assert_eq!(
                intersect::intersecting_pairs(&fixed.positions, &fixed.triangles).len(),
                0,
                "{label}: exact 3D test, contact included"
            );
            assert_eq!(fixed.triangles, cage.triangles, "{label}");
            let off_skin = skin
                .bvh()
                .closest_distances(&fixed.positions)
                .into_iter()
                .fold(0.0, f64::max);
            assert!(off_skin < 1e-9 * skin.diagonal(), "{label}: {off_skin}");
            assert_eq!(repaired_on(1).0.positions, fixed.positions, "{label}");
        }
    }
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in a debug build; run with cargo test --release"
)]
fn the_cage_command_repairs_on_the_skin_itself_with_envelope_off_and_on_the_envelope_by_default() {
    let dir = scratch_folder("handle-cage");
    let (skin, rig) = thighs_joined("template");
    let (obj, skeleton) = write_character(&dir, "joined", &skin, &rig);
    let (output, report) = (dir.join("cage.obj"), dir.join("cage.json"));

    let off = repaired_cage(&obj, &skeleton, "off", &[], &output, &report);
    let stdout = String::from_utf8_lossy(&off.stdout);
    assert!(
        off.status.success(),
        "{}",
        String::from_utf8_lossy(&off.stderr)
    );
    assert!(stdout.contains("repair: in 3D only"), "{stdout}");
    let r = json(&report);
    assert_eq!(r["skin"]["genus"], 1);
    assert!(r["envelope"].is_null(), "{}", r["envelope"]);
    assert_eq!(r["repair"]["sphere_map"], false);
    assert!(r["repair"]["sphere_seconds"].is_null());
    assert_eq!(r["repair"]["complete"], true);
    assert_eq!(r["repair"]["after"]["intersecting_pairs"], 0);

    let auto = repaired_cage(&obj, &skeleton, "auto", &[], &output, &report);
    assert!(
        auto.status.success(),
        "{}",
        String::from_utf8_lossy(&auto.stderr)
    );
    let r = json(&report);
    assert_eq!(r["envelope"]["used"], true);
    assert_eq!(r["repair"]["sphere_map"], true);
    assert_eq!(r["repair"]["complete"], true);

    // No round at all: the pairs the cage was built with stay, and the error says that the
    // repair had no sphere map to work on.
    std::fs::remove_file(&output).unwrap();
    let failed = repaired_cage(
        &obj,
        &skeleton,
        "off",
        &["--repair-rounds", "0"],
        &output,
        &report,
    );
    let stderr = String::from_utf8_lossy(&failed.stderr);
    assert_eq!(failed.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("repair incomplete: cage: the repair left")
            && stderr.contains("repaired in 3D only as the skin has handles (genus > 0)"),
        "{stderr}"
    );
    assert!(!output.exists(), "an incomplete repair writes no cage");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in a debug build; run with cargo test --release"
)]
fn a_retarget_into_a_skin_with_a_handle_fits_and_keeps_the_muscles_inside() {
    let dir = scratch_folder("handle-retarget");
    let (skin, rig) = thighs_joined("fat");
    let (obj, skeleton) = write_character(&dir, "fat_joined", &skin, &rig);
    let (output, report) = (dir.join("out"), dir.join("report.json"));
    let data = folder();
    let run = Command::new(env!("CARGO_BIN_EXE_cagecast"))
        .arg("retarget")
        .arg("--template-skin")
        .arg(data.join("template.obj"))
        .arg("--template-skeleton")
        .arg(data.join("template.skeleton.json"))
        .arg("--target-skin")
        .arg(&obj)
        .arg("--target-skeleton")
        .arg(&skeleton)
        .arg("--embed")
        .arg(data.join("template_muscles.obj"))
        .args(["--repair", "--density", "8,8,4", "--envelope", "off"])
        .arg("--output")
        .arg(&output)
        .arg("--report")
        .arg(&report)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(stdout.contains("repair (target): in 3D only"), "{stdout}");
    assert!(
        !stdout.contains("repair (template): in 3D only"),
        "{stdout}"
    );
    let r = json(&report);
    println!("{}", r["fit"]);
    assert_eq!(r["repair"]["template"]["sphere_map"], true);
    assert_eq!(r["repair"]["target"]["sphere_map"], false);
    for side in ["template", "target"] {
        assert_eq!(r["repair"][side]["complete"], true, "{side}");
        assert_eq!(
            r["repair"][side]["after"]["intersecting_pairs"], 0,
            "{side}"
        );
    }
    // The same goals as the retarget into the plain fat character (which fits at 0.08% of
    // the diagonal in the paper's region): the tube between the thighs changes little.
    let fit = &r["fit"]["mapped_to_target"];
    assert!(fit["mean_percent"].as_f64().unwrap() <= 0.15, "{fit}");
    assert!(fit["max_percent"].as_f64().unwrap() <= 1.5, "{fit}");
    assert!(r["fit"]["embedded_inside_target"].as_f64().unwrap() >= 0.99);
    let _ = std::fs::remove_dir_all(&dir);
}
