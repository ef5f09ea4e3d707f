//! Acceptance of the cage repair on the bundled characters at (8,8,4) and (12,12,6): after
//! the repair no sphere fold and no 3D intersecting face pair is left, the cage is still a
//! closed genus-0 2-manifold with every vertex on the skin, and its faces are the faces it was
//! built with (which `cage_acceptance` checks are the same for every character). Whole-body
//! cages (fingers, toes, head) at (8,4,2) and (8,8,4) are closed genus-0 cages on the skin with
//! the same faces on every character, and repair clean too: no intersecting pair, no fold.
//! Heavy: run with `cargo test --release`.

#[path = "common/sample_data.rs"]
mod sample_data;

use cagecast::cage::{build_cage_for_rig, CageOptions};
use cagecast::mesh::Topology;
use cagecast::progress::Progress;
use cagecast::repair::{folded_faces, intersect, repair_cage, RepairOptions};
use cagecast::skeleton::whole_body_end_joints;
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
                repair_cage(&skin, Some(&sphere), &cage, &options, Progress::none()).unwrap();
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

/// The whole-body cage of `name` (`whole_body_end_joints`: last finger joints, toes, head).
fn whole_body_cage(
    name: &str,
    density: (u32, u32, u32),
) -> (cagecast::mesh::Mesh, cagecast::cage::Cage) {
    let (skin, rig) = character(name).unwrap();
    let ends = whole_body_end_joints(&rig, &rig.find_all(&END_JOINTS).unwrap());
    let (_, cage) = build_cage_for_rig(
        &skin,
        &rig,
        &ends,
        &CageOptions::with_density(density.0, density.1, density.2),
        Progress::none(),
    )
    .unwrap();
    (skin, cage)
}

#[test]
fn whole_body_cages_are_closed_genus_0_on_the_skin_with_the_same_faces_on_every_character() {
    for density in [(8, 4, 2), (8, 8, 4)] {
        let mut faces: Option<Vec<[u32; 3]>> = None;
        for name in CHARACTERS {
            let (skin, cage) = whole_body_cage(name, density);
            let topology =
                Topology::of_closed_surface(cage.positions.len(), &cage.triangles).unwrap();
            assert_eq!(topology.euler_characteristic(), 2, "{name} {density:?}");
            let tolerance = 1e-9 * skin.diagonal();
            assert!(
                cage.positions
                    .iter()
                    .all(|&p| skin.bvh().closest_point(p).unwrap().distance <= tolerance),
                "{name} {density:?}: off the skin"
            );
            match &faces {
                Some(first) => assert_eq!(&cage.triangles, first, "{name} {density:?}"),
                None => faces = Some(cage.triangles.clone()),
            }
        }
    }
}

/// Whole-body cages repaired with the default options: no faces meet and no sphere fold is
/// left (the report's list of folded faces agrees with an independent recount).
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build; run with cargo test --release"
)]
fn whole_body_cages_are_repaired_clean_on_every_character() {
    let options = RepairOptions::default();
    for name in CHARACTERS {
        let (skin, _) = character(name).unwrap();
        let sphere = SphereMap::new(skin.positions(), skin.triangles(), Progress::none()).unwrap();
        for density in [(8, 4, 2), (8, 8, 4)] {
            let (skin, cage) = whole_body_cage(name, density);
            let (fixed, report) =
                repair_cage(&skin, Some(&sphere), &cage, &options, Progress::none()).unwrap();
            println!(
                "{name} whole body {density:?}: pairs {} -> {}, folds {} -> {}, {:.2} s",
                report.before.intersecting_pairs,
                report.after.intersecting_pairs,
                report.before.sphere_folds,
                report.after.sphere_folds,
                report.seconds
            );
            // The palm as built (smoothed loop, fingers' sections on their walls, half-angle
            // vertices on the silhouette) leaves few problems: before it, 63-83 pairs as built
            // at (8,4,2), 303-386 at (8,8,4).
            let built_pairs = if density == (8, 4, 2) { 60 } else { 200 };
            assert!(
                report.before.intersecting_pairs <= built_pairs,
                "{name} {density:?}: {} pairs as built",
                report.before.intersecting_pairs
            );
            assert!(report.is_clean(), "{name} {density:?}: {:?}", report.after);
            assert_eq!(
                intersect::intersecting_pairs(&fixed.positions, &fixed.triangles),
                Vec::<[u32; 2]>::new(),
                "{name} {density:?}: pairs left"
            );
            assert_eq!(report.after.degenerate_faces, 0, "{name} {density:?}");
            assert_eq!(fixed.triangles, cage.triangles, "{name} {density:?}");
            let recounted = folded_faces(&skin, &sphere, &fixed, options.patch_subdivision);
            assert_eq!(
                report.folded_faces,
                recounted.iter().map(|&f| f as u32).collect::<Vec<_>>(),
                "{name} {density:?}: the report names the folds an independent recount finds"
            );
            assert_eq!(report.folded_faces.len(), report.after.sphere_folds);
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
