//! Repairs of cages on posed characters, built here by a simple skinning of a sample skin (each
//! vertex follows the bone nearest to it, blended in near the joint that turns): the left arm
//! lowered 40 degrees towards the body, the right elbow bent 90 degrees. Whatever the repair
//! reaches, its outcome must be told the same way everywhere: complete exactly when the one 3D
//! check ([`intersect::intersecting_pairs`], contact included) finds no pair in the cage it
//! returns, and otherwise every remaining pair listed. Heavy: run with `cargo test --release`.

#[path = "common/poses.rs"]
mod poses;
#[path = "common/sample_data.rs"]
mod sample_data;

use cagecast::cage::{build_cage_for_rig, CageOptions};
use cagecast::progress::Progress;
use cagecast::repair::{intersect, repair_on_skin, residual_pairs, RepairOptions};
use poses::posed_template;
use sample_data::END_JOINTS;

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build; run with cargo test --release"
)]
fn a_posed_cage_is_repaired_or_its_remaining_pairs_are_listed() {
    let (skin, rig) = posed_template();
    let ends = rig.find_all(&END_JOINTS).unwrap();
    for density in [(8, 4, 2), (8, 8, 4)] {
        let (_, cage) = build_cage_for_rig(
            &skin,
            &rig,
            &ends,
            &CageOptions::with_density(density.0, density.1, density.2),
            Progress::none(),
        )
        .unwrap();
        let (fixed, report, sphere) =
            repair_on_skin(&skin, &cage, &RepairOptions::default(), Progress::none()).unwrap();
        assert!(
            sphere.is_some(),
            "the posed skin keeps genus 0 and its sphere map"
        );
        println!(
            "posed template {density:?}: folds {} -> {}, pairs {} -> {}, {} rounds, {:.2} s",
            report.before.sphere_folds,
            report.after.sphere_folds,
            report.before.intersecting_pairs,
            report.after.intersecting_pairs,
            report.iterations,
            report.seconds
        );
        let pairs = intersect::intersecting_pairs(&fixed.positions, &fixed.triangles);
        assert_eq!(report.after.intersecting_pairs, pairs.len(), "{density:?}");
        assert_eq!(
            report.is_complete(),
            pairs.is_empty() && report.after.degenerate_faces == 0,
            "{density:?}"
        );
        let listed: Vec<[u32; 2]> = residual_pairs(&fixed).iter().map(|p| p.faces).collect();
        assert_eq!(listed, pairs, "{density:?}: every remaining pair is listed");
    }
}
