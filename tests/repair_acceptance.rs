//! Acceptance of the cage repair on the bundled characters at (8,8,4) and (12,12,6): after
//! the repair no sphere fold and no 3D intersecting face pair is left, the cage is still a
//! closed genus-0 2-manifold with every vertex on the skin, and its faces are the faces it was
//! built with (which `cage_acceptance` checks are the same for every character). Heavy: run
//! with `cargo test --release`.

#[path = "common/sample_data.rs"]
mod sample_data;

use cagecast::cage::{build_cage_for_rig, CageOptions};
use cagecast::mesh::Topology;
use cagecast::progress::Progress;
use cagecast::repair::{folded_faces, intersect, repair_cage, RepairOptions};
use cagecast::sphere::SphereMap;
use sample_data::{character, CHARACTERS, END_JOINTS};

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build; run with cargo test --release"
)]
fn every_sample_cage_is_repaired_to_no_fold_and_no_intersection() {
    let options = RepairOptions::default();
    for name in CHARACTERS {
        let (skin, rig) = character(name).unwrap();
        let ends = rig.find_all(&END_JOINTS).unwrap();
        let sphere = SphereMap::new(skin.positions(), skin.triangles(), Progress::none()).unwrap();
        for density in [(8, 8, 4), (12, 12, 6)] {
            let (_, cage) = build_cage_for_rig(
                &skin,
                &rig,
                &ends,
                &CageOptions::with_density(density.0, density.1, density.2),
                Progress::none(),
            )
            .unwrap();
            let (fixed, report) =
                repair_cage(&skin, &sphere, &cage, &options, Progress::none()).unwrap();
            println!(
                "{name} {density:?}: folds {} -> {}, pairs {} -> {}, {:.2} s",
                report.before.sphere_folds,
                report.after.sphere_folds,
                report.before.intersecting_pairs,
                report.after.intersecting_pairs,
                report.seconds
            );
            assert!(
                report.before.intersecting_pairs > 0,
                "{name} {density:?}: the dense cage intersects itself as built"
            );
            assert_eq!(
                folded_faces(&skin, &sphere, &fixed, options.patch_subdivision),
                Vec::<usize>::new(),
                "{name} {density:?}: folds left"
            );
            assert_eq!(
                intersect::intersecting_pairs(&fixed.positions, &fixed.triangles),
                Vec::<[u32; 2]>::new(),
                "{name} {density:?}: pairs left"
            );
            assert_eq!(report.after.degenerate_faces, 0, "{name} {density:?}");
            assert_eq!(
                fixed.triangles, cage.triangles,
                "{name} {density:?}: connectivity never changes"
            );
            let topology =
                Topology::of_closed_surface(fixed.positions.len(), &fixed.triangles).unwrap();
            assert_eq!(topology.euler_characteristic(), 2, "{name} {density:?}");
            let tolerance = 1e-9 * skin.diagonal();
            assert!(
                fixed
                    .positions
                    .iter()
                    .all(|&p| skin.bvh().closest_point(p).unwrap().distance <= tolerance),
                "{name} {density:?}: off the skin"
            );
        }
    }
}
