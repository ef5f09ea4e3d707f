use super::*;
use crate::cage::{build_cage_for_rig, CageOptions};
use crate::mesh::Topology;
use crate::progress::Progress;
use crate::sample_data::{character, END_JOINTS};
use crate::sphere::SphereMap;
use glam::DVec3;

fn repaired(
    name: &str,
    density: (u32, u32, u32),
    threads: usize,
) -> (
    crate::mesh::Mesh,
    crate::cage::Cage,
    crate::cage::Cage,
    RepairReport,
) {
    let (skin, rig) = character(name).unwrap();
    let sphere = SphereMap::new(skin.positions(), skin.triangles(), Progress::none()).unwrap();
    let ends = rig.find_all(&END_JOINTS).unwrap();
    let options = CageOptions::with_density(density.0, density.1, density.2);
    let (_, cage) = build_cage_for_rig(&skin, &rig, &ends, &options, Progress::none()).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let (fixed, report) = pool
        .install(|| {
            repair_cage(
                &skin,
                Some(&sphere),
                &cage,
                &RepairOptions::default(),
                Progress::none(),
            )
        })
        .unwrap();
    (skin, cage, fixed, report)
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in a debug build; run with cargo test --release"
)]
fn repair_removes_3d_intersections_keeps_faces_and_stays_on_the_skin() {
    let (skin, cage, fixed, report) = repaired("fat", (8, 8, 4), 2);
    println!("fat (8,8,4): {report:?}");
    assert!(
        report.before.intersecting_pairs > 0,
        "the unrepaired dense cage intersects itself"
    );
    assert_eq!(report.after.intersecting_pairs, 0);
    assert_eq!(report.after.degenerate_faces, 0);
    assert!(
        report.before.sphere_folds > 0,
        "the unrepaired dense cage folds on the sphere"
    );
    assert_eq!(report.after.sphere_folds, 0);
    assert_eq!(
        intersect::intersecting_pairs(&fixed.positions, &fixed.triangles).len(),
        0,
        "an independent recount agrees"
    );
    let sphere = SphereMap::new(skin.positions(), skin.triangles(), Progress::none()).unwrap();
    let steps = RepairOptions::default().patch_subdivision;
    assert_eq!(
        folded_faces(&skin, &sphere, &cage, steps).len(),
        report.before.sphere_folds,
        "an independent recount agrees"
    );
    assert_eq!(folded_faces(&skin, &sphere, &fixed, steps).len(), 0);
    assert_eq!(fixed.triangles, cage.triangles);
    assert_eq!(
        Topology::of_closed_surface(fixed.positions.len(), &fixed.triangles)
            .unwrap()
            .euler_characteristic(),
        2
    );
    let tolerance = 1e-9 * skin.diagonal();
    for (p, o) in fixed.positions.iter().zip(&fixed.origins) {
        assert!(skin.bvh().closest_point(*p).unwrap().distance <= tolerance);
        assert!(
            (skin.point_on(o.face, o.barycentric) - *p).length() <= tolerance,
            "provenance follows the move"
        );
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in a debug build; run with cargo test --release"
)]
fn repair_is_the_same_on_one_and_two_threads() {
    let (_, _, one, a) = repaired("template", (8, 4, 2), 1);
    let (_, _, two, b) = repaired("template", (8, 4, 2), 2);
    assert_eq!(one.positions, two.positions);
    assert_eq!(a.after, b.after);
}

#[test]
fn a_torus_is_not_genus_zero() {
    let (positions, triangles) = crate::mesh::test_shapes::torus(24, 12, 2.0, 0.6);
    let error = SphereMap::new(&positions, &triangles, Progress::none()).unwrap_err();
    let error = crate::Error::from(error);
    assert!(error.to_string().contains("1 handle"), "{error}");
    assert_eq!(
        crate::ffi::cagecast_status::of(&error),
        crate::ffi::cagecast_status::CAGECAST_NOT_GENUS_ZERO
    );
}

/// Deflects vertex `v`'s ray past its neighbour `towards` (by `beyond` times the angle between
/// their rays, seen from `v`'s ray origin) and puts `v` where that ray leaves the skin, as if
/// the cage had been built that way.
fn deflect_past(
    skin: &crate::mesh::Mesh,
    cage: &mut crate::cage::Cage,
    v: usize,
    towards: usize,
    beyond: f64,
) {
    let origin = cage.origins[v].ray_origin;
    let (a, b) = (
        (cage.positions[v] - origin).normalize(),
        (cage.positions[towards] - origin).normalize(),
    );
    let angle = a.angle_between(b);
    let axis = a.cross(b).normalize();
    let direction = glam::DQuat::from_axis_angle(axis, beyond * angle) * a;
    let hit = skin
        .bvh()
        .first_hit(origin, direction, f64::INFINITY)
        .filter(|h| h.facing > 0.0)
        .unwrap();
    cage.positions[v] = hit.point;
    cage.origins[v] = crate::cage::VertexOrigin {
        ray_direction: direction,
        face: hit.face,
        barycentric: hit.barycentric,
        ..cage.origins[v]
    };
}

/// A neighbour of `v` in the cage built by the same joint's rays.
fn neighbour_of_same_part(cage: &crate::cage::Cage, v: usize) -> usize {
    cage.triangles
        .iter()
        .filter(|t| t.contains(&(v as u32)))
        .flatten()
        .map(|&w| w as usize)
        .find(|&w| {
            w != v
                && cage.origins[w].part == cage.origins[v].part
                && cage.origins[w].joint == cage.origins[v].joint
        })
        .unwrap()
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in a debug build; run with cargo test --release"
)]
fn cages_folded_on_purpose_at_the_shoulder_and_the_pelvis_fan_are_repaired() {
    use crate::cage::VertexPart;
    let (skin, rig) = character("template").unwrap();
    let sphere = SphereMap::new(skin.positions(), skin.triangles(), Progress::none()).unwrap();
    let ends = rig.find_all(&END_JOINTS).unwrap();
    let (_, built) = build_cage_for_rig(
        &skin,
        &rig,
        &ends,
        &CageOptions::with_density(8, 4, 2),
        Progress::none(),
    )
    .unwrap();
    let find = |joint: &str, part: VertexPart| {
        let joint = rig.find(joint).unwrap();
        built
            .origins
            .iter()
            .position(|o| o.joint == joint && o.part == part)
            .unwrap()
    };
    let shoulder = find("upperarm_l", VertexPart::Section);
    let fan = find("pelvis", VertexPart::JunctionRing);
    let mut broken = built.clone();
    for v in [shoulder, fan] {
        let next = neighbour_of_same_part(&built, v);
        deflect_past(&skin, &mut broken, v, next, 1.6);
    }
    let incident: Vec<usize> = (0..broken.triangles.len())
        .filter(|&f| {
            broken.triangles[f]
                .iter()
                .any(|&w| w as usize == shoulder || w as usize == fan)
        })
        .collect();
    let steps = RepairOptions::default().patch_subdivision;
    let folded_before = folded_faces(&skin, &sphere, &broken, steps);
    assert!(
        incident.iter().any(|f| folded_before.contains(f)),
        "breaking the rays folds the cage there"
    );
    let (fixed, report) = repair_cage(
        &skin,
        Some(&sphere),
        &broken,
        &RepairOptions::default(),
        Progress::none(),
    )
    .unwrap();
    println!("broken template (8,4,2): {report:?}");
    assert_eq!(
        folded_faces(&skin, &sphere, &fixed, steps),
        Vec::<usize>::new(),
        "no fold is left"
    );
    assert_eq!(report.after.sphere_folds, 0);
    assert_eq!(
        intersect::intersecting_pairs(&fixed.positions, &fixed.triangles).len(),
        0
    );
    assert_eq!(report.after.degenerate_faces, 0);
    assert_eq!(fixed.triangles, built.triangles);
}

#[test]
fn the_template_with_a_handle_bored_through_a_hand_is_not_genus_zero() {
    let (skin, rig) = character("template").unwrap();
    let hand = rig.position(rig.find("hand_l").unwrap());
    // The faces where rays from the hand joint leave the palm and the back of the hand.
    let exit = |d: DVec3| skin.bvh().first_hit(hand, d, f64::INFINITY).unwrap().face as usize;
    let (palm, back) = (exit(DVec3::Y), exit(-DVec3::Y));
    assert_ne!(palm, back);
    let (a, b) = (skin.triangles()[palm], skin.triangles()[back]);
    let mut triangles: Vec<[u32; 3]> = skin
        .triangles()
        .iter()
        .enumerate()
        .filter(|&(f, _)| f != palm && f != back)
        .map(|(_, t)| *t)
        .collect();
    // A tube from the palm's hole to the back's: c runs around the back's hole the other way.
    let c = [b[0], b[2], b[1]];
    for i in 0..3 {
        let j = (i + 1) % 3;
        triangles.push([a[i], a[j], c[j]]);
        triangles.push([a[i], c[j], c[i]]);
    }
    let error = SphereMap::new(skin.positions(), &triangles, Progress::none()).unwrap_err();
    let error = crate::Error::from(error);
    assert!(error.to_string().contains("1 handle"), "{error}");
    assert_eq!(
        crate::ffi::cagecast_status::of(&error),
        crate::ffi::cagecast_status::CAGECAST_NOT_GENUS_ZERO
    );
}

#[test]
fn repair_weights_that_are_nan_infinite_or_huge_are_refused() {
    for bad in [f64::NAN, f64::INFINITY, 1e308, -0.5] {
        for options in [
            RepairOptions {
                k_area: Some(bad),
                ..RepairOptions::default()
            },
            RepairOptions {
                k_ray: Some(bad),
                ..RepairOptions::default()
            },
        ] {
            let error = options.validate().unwrap_err();
            assert!(error.contains("must be within"), "{error}");
        }
    }
    let fine = RepairOptions {
        k_area: Some(0.0),
        k_ray: Some(1e3),
        ..RepairOptions::default()
    };
    fine.validate().unwrap();
}

/// Complete is about 3D problems only; clean also needs no fold left.
#[test]
fn a_complete_repair_with_folds_left_is_not_clean() {
    let left = |pairs, folds, degenerate| RepairReport {
        after: Problems {
            sphere_folds: folds,
            intersecting_pairs: pairs,
            degenerate_faces: degenerate,
        },
        ..RepairReport::default()
    };
    let cases = [
        (0, 0, 0, true, true),
        (0, 3, 0, true, false),
        (1, 0, 0, false, false),
        (0, 0, 1, false, false),
    ];
    for (pairs, folds, degenerate, complete, clean) in cases {
        let r = left(pairs, folds, degenerate);
        assert_eq!((r.is_complete(), r.is_clean()), (complete, clean), "{r:?}");
    }
}
