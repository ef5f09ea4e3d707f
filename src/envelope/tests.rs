use super::test_characters::{hand_on_thigh, robot, sample_rig, skin_shells, Soup};
use super::*;
use crate::skeleton::Skeleton;
use crate::test_meshes::sample_skin;

/// Largest distance from the envelope to the parts, as a share of the parts' diagonal, that
/// 99% of the envelope's vertices stay within.
const TOLERANCE: f64 = 0.005;

fn envelope_of(soup: &Soup, rig: &Skeleton) -> Envelope {
    build_envelope(
        &soup.positions,
        &soup.triangles,
        rig.positions(),
        &EnvelopeOptions::default(),
    )
    .expect("envelope")
}

/// True when the triangles around every vertex form one fan (closed edge-manifold input).
fn every_vertex_has_one_fan(mesh: &Mesh) -> bool {
    let mut around: Vec<Vec<[u32; 2]>> = vec![Vec::new(); mesh.positions().len()];
    for &[a, b, c] in mesh.triangles() {
        around[a as usize].push([b, c]);
        around[b as usize].push([c, a]);
        around[c as usize].push([a, b]);
    }
    around.iter().all(|link| {
        let Some(&[first, mut next]) = link.first() else {
            return true;
        };
        let mut steps = 1;
        while next != first && steps <= link.len() {
            match link.iter().find(|e| e[0] == next) {
                Some(e) => next = e[1],
                None => return false,
            }
            steps += 1;
        }
        steps == link.len()
    })
}

/// Share of envelope vertices within `TOLERANCE` of the parts' diagonal, and the largest
/// distance in % of it.
fn closeness(envelope: &Envelope, soup: &Soup) -> (f64, f64) {
    let parts = crate::raycast::TriangleBvh::new(&soup.positions, &soup.triangles).unwrap();
    let limit = TOLERANCE * parts.diagonal();
    let distances: Vec<f64> = envelope
        .mesh
        .positions()
        .iter()
        .map(|&p| parts.closest_point(p).unwrap().distance)
        .collect();
    let within = distances.iter().filter(|&&d| d <= limit).count();
    let max = distances.iter().copied().fold(0.0, f64::max);
    (
        within as f64 / distances.len() as f64,
        100.0 * max / parts.diagonal(),
    )
}

/// Points that must stay outside: between the knees, between the ankles, between each
/// forearm and the torso.
fn gaps(rig: &Skeleton) -> Vec<(&'static str, DVec3)> {
    let joint = |name: &str| rig.position(rig.find(name).unwrap());
    let torso_side = |side: f64| DVec3::new(side * 1.35, joint("lowerarm_l").y, 0.1);
    vec![
        ("knees", 0.5 * (joint("calf_l") + joint("calf_r"))),
        ("ankles", 0.5 * (joint("foot_l") + joint("foot_r"))),
        ("right arm", 0.5 * (joint("lowerarm_r") + torso_side(-1.0))),
    ]
}

fn check_envelope(name: &str, soup: &Soup, rig: &Skeleton, gaps: &[(&str, DVec3)]) -> Envelope {
    let envelope = envelope_of(soup, rig);
    let mesh = &envelope.mesh;
    assert_eq!(mesh.genus(), 0, "{name}");
    assert!(
        every_vertex_has_one_fan(mesh),
        "{name}: a vertex is not manifold"
    );
    let (within, max_percent) = closeness(&envelope, soup);
    eprintln!(
        "{name}: {} vertices, voxel {:.4}, {:.2}% within {}% (max {:.3}%), cuts {:?}, filled {}, dropped {}, {} covering corners, {:.3} s",
        mesh.positions().len(),
        envelope.report.voxel_size,
        100.0 * within,
        100.0 * TOLERANCE,
        max_percent,
        envelope.report.cuts.iter().map(|c| c.voxels).collect::<Vec<_>>(),
        envelope.report.filled_voxels,
        envelope.report.dropped_voxels,
        envelope.report.covering_vertices,
        envelope.report.seconds,
    );
    assert!(
        within >= 0.99,
        "{name}: only {within} of the vertices are close"
    );
    for (gap, point) in gaps {
        assert!(!mesh.bvh().contains(*point), "{name}: the {gap} are fused");
    }
    envelope
}

#[test]
fn a_robot_of_overlapping_boxes_gets_a_tight_genus_zero_envelope_with_limbs_apart() {
    let rig = sample_rig("template");
    let envelope = check_envelope("robot", &robot(&rig), &rig, &gaps(&rig));
    assert!(envelope.report.cuts.is_empty());
    assert!(envelope.report.parts > 20);
}

#[test]
fn skin_patches_thickened_into_shells_get_a_genus_zero_envelope_with_the_hollow_filled() {
    let rig = sample_rig("template");
    let soup = skin_shells(0);
    let envelope = check_envelope("shells", &soup, &rig, &gaps(&rig));
    assert!(envelope.report.filled_voxels > 0);
    // Overlapping patches share the skin's vertices there, so welding joins them into parts.
    assert_eq!(envelope.report.turned_triangles, 0);
    // The skin itself is the parts' outer surface: away from gaps (where it faces itself
    // across less than two voxels of outside) most of it lies on the envelope; what does not
    // is finer than the voxels (fingers, lips, eyelids).
    let skin = sample_skin("template");
    let skin_bvh = crate::raycast::TriangleBvh::new(&skin.positions, &skin.triangles).unwrap();
    let normals = crate::io::normals::area_weighted_normals(&skin.positions, &skin.triangles);
    let gap = 2.0 * envelope.report.voxel_size;
    let limit = TOLERANCE * envelope.mesh.diagonal();
    let open: Vec<DVec3> = skin
        .positions
        .iter()
        .zip(&normals)
        .filter(|(&p, n)| {
            let n = n.normalize();
            skin_bvh.first_hit(p + n * 0.05 * gap, n, gap).is_none()
        })
        .map(|(&p, _)| p)
        .collect();
    let close = open
        .iter()
        .filter(|&&p| envelope.mesh.bvh().closest_point(p).unwrap().distance <= limit)
        .count();
    eprintln!(
        "skin vertices away from gaps: {} of {}, {close} within",
        open.len(),
        skin.positions.len()
    );
    assert!(open.len() as f64 >= 0.9 * skin.positions.len() as f64);
    assert!(
        close as f64 >= 0.9 * open.len() as f64,
        "{close} of {}",
        open.len()
    );
}

#[test]
fn shells_with_half_of_them_open_get_a_genus_zero_envelope() {
    let rig = sample_rig("template");
    check_envelope("open shells", &skin_shells(20), &rig, &gaps(&rig));
}

#[test]
fn a_hand_resting_on_the_thigh_is_cut_off_the_thigh_for_genus_zero() {
    let posed = hand_on_thigh(&sample_rig("template"));
    let soup = robot(&posed);
    let envelope = check_envelope("hand on thigh", &soup, &posed, &gaps(&posed));
    let cut = envelope.report.cuts.first().expect("the handle is cut");
    let joint = posed.name(cut.nearest_joint.unwrap());
    assert!(
        joint.ends_with("_l") || joint.contains("_l_"),
        "cut near {joint}"
    );
}

#[test]
fn bad_resolutions_and_joints_are_refused() {
    let rig = sample_rig("template");
    let soup = robot(&rig);
    let options = EnvelopeOptions {
        voxels_per_height: f64::NAN,
    };
    assert!(matches!(
        build_envelope(&soup.positions, &soup.triangles, rig.positions(), &options),
        Err(EnvelopeError::InvalidResolution { .. })
    ));
    let mut joints = rig.positions().to_vec();
    joints[4].x = f64::INFINITY;
    assert_eq!(
        build_envelope(
            &soup.positions,
            &soup.triangles,
            &joints,
            &EnvelopeOptions::default()
        )
        .unwrap_err(),
        EnvelopeError::NonFiniteJoint { joint: 4 }
    );
    assert_eq!(
        build_envelope(
            &soup.positions,
            &[],
            &joints[..0],
            &EnvelopeOptions::default()
        )
        .unwrap_err(),
        EnvelopeError::Soup(SolidError::Empty)
    );
}

/// The cage of a test character built on its envelope at the CLI's default density, and its
/// repair's intersecting pairs before and after (no face is left degenerate).
fn cage_on_envelope(name: &str, soup: &Soup, rig: &Skeleton) -> (usize, usize) {
    use crate::cage::{build_cage_for_rig, CageOptions};
    use crate::progress::Progress;
    use crate::repair::{repair_on_skin, RepairOptions};
    let envelope = envelope_of(soup, rig);
    let ends = rig.find_all(&crate::sample_data::END_JOINTS).unwrap();
    let options = CageOptions::with_density(8, 8, 4);
    let (_, cage) = build_cage_for_rig(&envelope.mesh, rig, &ends, &options, Progress::none())
        .unwrap_or_else(|e| panic!("{name}: no cage on the envelope: {e}"));
    let (_, report, sphere) = repair_on_skin(
        &envelope.mesh,
        &cage,
        &RepairOptions::default(),
        Progress::none(),
    )
    .unwrap_or_else(|e| panic!("{name}: repair: {e}"));
    assert!(
        sphere.is_some(),
        "{name}: the envelope has genus 0 and a sphere map"
    );
    eprintln!(
        "{name}: cage {} vertices; intersecting pairs {} before the repair, {} after; sphere folds {} -> {}",
        cage.positions.len(),
        report.before.intersecting_pairs,
        report.after.intersecting_pairs,
        report.before.sphere_folds,
        report.after.sphere_folds,
    );
    assert_eq!(report.after.degenerate_faces, 0, "{name}");
    (
        report.before.intersecting_pairs,
        report.after.intersecting_pairs,
    )
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build: four envelopes, cages and repairs; run with cargo test --release"
)]
fn cages_build_on_the_envelopes_of_the_test_characters_and_repair_to_no_intersecting_pair() {
    let rig = sample_rig("template");
    let posed = hand_on_thigh(&rig);
    let characters = [
        ("(a) robot", robot(&rig), &rig),
        ("(b) shells", skin_shells(0), &rig),
        ("(c) open shells", skin_shells(20), &rig),
        ("(d) hand on thigh", robot(&posed), &posed),
    ];
    for (name, soup, rig) in &characters {
        let (before, after) = cage_on_envelope(name, soup, rig);
        assert_eq!(
            after, 0,
            "{name}: {before} intersecting pairs before the repair"
        );
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build: two envelopes and a repaired retarget; run with cargo test --release"
)]
fn a_robot_retargeted_to_a_fat_robot_keeps_its_parts_inside_the_target_envelope() {
    use crate::cage::CageOptions;
    use crate::progress::Progress;
    use crate::repair::RepairOptions;
    use crate::retarget::{retarget, skin_fit, Character};
    let (template_rig, fat_rig) = (sample_rig("template"), sample_rig("fat"));
    let (template_robot, fat_robot) = (robot(&template_rig), robot(&fat_rig));
    let template_envelope = envelope_of(&template_robot, &template_rig);
    let fat_envelope = envelope_of(&fat_robot, &fat_rig);
    let ends_t = template_rig
        .find_all(&crate::sample_data::END_JOINTS)
        .unwrap();
    let ends_f = fat_rig.find_all(&crate::sample_data::END_JOINTS).unwrap();
    let r = retarget(
        Character {
            skin: &template_envelope.mesh,
            rig: &template_rig,
            end_joints: &ends_t,
            region_end_joints: &ends_t,
        },
        Character {
            skin: &fat_envelope.mesh,
            rig: &fat_rig,
            end_joints: &ends_f,
            region_end_joints: &ends_f,
        },
        &template_robot.positions,
        &CageOptions::with_density(8, 8, 4),
        Some(&RepairOptions::default()),
        Some(skin_fit::DEFAULT_RADIUS),
        Progress::none(),
    )
    .expect("retarget");
    // The envelopes cover the boxes' corners, and the skin fit pulls in the corners the
    // mapping leaves just outside the fat robot's envelope.
    let inside = r.embedded_inside.unwrap();
    let own = r.embedded_inside_template.unwrap();
    eprintln!(
        "robot parts inside the fat robot's envelope: {:.2}% ({:.2}% as mapped; the template's in its own: {:.2}%)",
        100.0 * inside,
        100.0 * r.embedded_inside_mapped.unwrap(),
        100.0 * own
    );
    assert!(
        own >= 0.995,
        "the template's corners in its own envelope: {own}"
    );
    assert!(inside >= 0.995, "{inside} of the parts' vertices inside");
    // Every part keeps its triangles, so it stays closed; it must not turn inside out, and
    // its edges should keep their lengths (rigid parts stay rigid-looking).
    let mut largest_change: f64 = 0.0;
    for range in template_robot.part_ranges() {
        let part = &template_robot.triangles[range];
        let volume = crate::mesh::signed_volume(&r.mapped_embedded, part);
        assert!(volume > 0.0, "a part turned inside out: volume {volume}");
        for t in part {
            for k in 0..3 {
                let (a, b) = (t[k] as usize, t[(k + 1) % 3] as usize);
                let before = template_robot.positions[a].distance(template_robot.positions[b]);
                let after = r.mapped_embedded[a].distance(r.mapped_embedded[b]);
                largest_change = largest_change.max((after / before - 1.0).abs());
            }
        }
    }
    eprintln!(
        "largest change of a part's edge length: {:.1}% (skin fit {:?})",
        100.0 * largest_change,
        r.skin_fit
    );
}
