//! The paper's fat model has about 700 vertices: a cage on a skin that coarse sits on large
//! flat triangles, where cage vertices land on shared faces and the repair meets contact
//! rather than crossing. The skin here is the template decimated in the test to 700 vertices
//! ([`decimate`]); its cage at (12,12,6) must repair to no intersecting pair (contact
//! included) and no sphere fold. Heavy: run with `cargo test --release`.

#[path = "common/decimate.rs"]
mod decimate;
#[path = "common/sample_data.rs"]
mod sample_data;

use cagecast::cage::{build_cage_for_rig, CageOptions};
use cagecast::mesh::Mesh;
use cagecast::prepare::prepare_joints;
use cagecast::progress::Progress;
use cagecast::repair::{intersect, repair_on_skin, RepairOptions};
use decimate::decimate;
use sample_data::{character, END_JOINTS};

const VERTICES: usize = 700;

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build; run with cargo test --release"
)]
fn a_cage_on_a_700_vertex_skin_repairs_to_no_pair() {
    let (skin, rig) = character("template").unwrap();
    let (positions, triangles) = decimate(skin.positions(), skin.triangles(), VERTICES);
    let low = Mesh::from_triangles(&positions, &triangles).expect("a valid decimated skin");
    assert_eq!((positions.len(), low.genus()), (VERTICES, 0));
    let skin_pairs = intersect::intersecting_pairs(&positions, &triangles);
    assert!(
        skin_pairs.is_empty(),
        "the decimated skin meets itself: {skin_pairs:?}"
    );
    let ends = rig.find_all(&END_JOINTS).unwrap();
    let (rig, moved) = prepare_joints(&low, &rig, &ends, 10).expect("joints inside");
    let (_, cage) = build_cage_for_rig(
        &low,
        &rig,
        &ends,
        &CageOptions::with_density(12, 12, 6),
        Progress::none(),
    )
    .expect("cage");
    let (fixed, report, sphere) =
        repair_on_skin(&low, &cage, &RepairOptions::default(), Progress::none()).unwrap();
    assert!(
        sphere.is_some(),
        "the decimated skin keeps genus 0 and its sphere map"
    );
    println!(
        "{VERTICES}-vertex skin, {} joints moved inside, cage of {} vertices: folds {} -> {}, \
         pairs {} -> {}, {} rounds, {:.2} s",
        moved.len(),
        fixed.positions.len(),
        report.before.sphere_folds,
        report.after.sphere_folds,
        report.before.intersecting_pairs,
        report.after.intersecting_pairs,
        report.iterations,
        report.seconds
    );
    let pairs = intersect::intersecting_pairs(&fixed.positions, &fixed.triangles);
    assert_eq!(
        pairs,
        Vec::<[u32; 2]>::new(),
        "no pair left, contact included"
    );
    assert_eq!(report.after.sphere_folds, 0);
    assert!(report.is_complete());
}
