//! Acceptance of cage construction on the bundled characters (issue: skeleton-driven cage
//! construction). Heavy: run with `cargo test --release`.

#[path = "common/sample_data.rs"]
mod sample_data;

use cagecast::cage::hub::find_hubs;
use cagecast::cage::{build_cage, build_cage_for_rig, Cage, CageError, CageOptions};
use cagecast::mesh::{Mesh, MeshError, Topology};
use cagecast::progress::Progress;
use cagecast::skeleton::{CageSkeleton, Skeleton, SkeletonError};
use glam::{DMat3, DQuat, DVec3};
use sample_data::{character, CHARACTERS, END_JOINTS};

fn cage_of(skin: &Mesh, rig: &Skeleton, density: (u32, u32, u32)) -> (CageSkeleton, Cage) {
    let ends = rig.find_all(&END_JOINTS).unwrap();
    build_cage_for_rig(
        skin,
        rig,
        &ends,
        &CageOptions::with_density(density.0, density.1, density.2),
        Progress::none(),
    )
    .unwrap()
}

fn assert_valid_cage(name: &str, skin: &Mesh, cage: &Cage) {
    let topology = Topology::of_closed_surface(cage.positions.len(), &cage.triangles)
        .unwrap_or_else(|e| panic!("{name}: cage is not a closed oriented manifold: {e}"));
    assert_eq!(topology.euler_characteristic(), 2, "{name}");
    assert_eq!(
        topology.vertices,
        cage.positions.len(),
        "{name}: unreferenced cage vertices"
    );
    let volume = cagecast::mesh::signed_volume(&cage.positions, &cage.triangles);
    assert!(volume > 0.0, "{name}: cage faces point inward");
    let tolerance = 1e-9 * skin.diagonal();
    for (v, p) in cage.positions.iter().enumerate() {
        let distance = skin.bvh().closest_point(*p).unwrap().distance;
        assert!(
            distance <= tolerance,
            "{name}: cage vertex {v} is {distance} from the skin"
        );
    }
}

#[test]
fn cages_are_closed_on_the_skin_and_share_faces_across_characters() {
    for density in [(8, 4, 2), (8, 8, 4)] {
        let mut reference: Option<Vec<[u32; 3]>> = None;
        for name in CHARACTERS {
            let (skin, rig) = character(name).unwrap();
            let (_, cage) = cage_of(&skin, &rig, density);
            assert_valid_cage(name, &skin, &cage);
            match &reference {
                None => reference = Some(cage.triangles.clone()),
                Some(faces) => assert!(
                    faces == &cage.triangles,
                    "{name} at {density:?}: faces differ from the template's"
                ),
            }
        }
    }
}

#[test]
fn template_cage_at_842_has_a_paper_sized_vertex_count() {
    let (skin, rig) = character("template").unwrap();
    let (_, cage) = cage_of(&skin, &rig, (8, 4, 2));
    assert!(
        (300..=900).contains(&cage.positions.len()),
        "{} vertices",
        cage.positions.len()
    );
    assert_eq!(
        cage.positions.len(),
        508,
        "the vertex-count formula of cage::mod for the sample rig"
    );
}

/// Bones a vertex may land nearest to: those with an end at its source joint, or at a joint
/// adjacent to it. A junction's vertices come from the whole junction (its nodes, with the
/// clavicles absorbed in the sample rig), whose adjacent joints are its links' first joints.
fn allowed_bones(skeleton: &CageSkeleton, node: usize) -> Vec<bool> {
    let hub = find_hubs(skeleton)
        .into_iter()
        .find(|h| h.nodes.contains(&node));
    let sources = hub.map_or(vec![node], |h| h.nodes);
    let mut near = vec![false; skeleton.len()];
    for &s in &sources {
        near[s] = true;
        skeleton
            .neighbours(s)
            .into_iter()
            .for_each(|m| near[m] = true);
    }
    skeleton
        .bones()
        .iter()
        .map(|&[a, b]| near[a] || near[b])
        .collect()
}

fn segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
    (p - a.lerp(b, t)).length()
}

#[test]
fn no_vertex_over_shoots_onto_another_limb() {
    for name in CHARACTERS {
        let (skin, rig) = character(name).unwrap();
        for density in [(8, 4, 2), (8, 8, 4)] {
            let (skeleton, cage) = cage_of(&skin, &rig, density);
            let bones = skeleton.bones();
            for (v, origin) in cage.origins.iter().enumerate() {
                let allowed = allowed_bones(&skeleton, origin.node);
                let p = cage.positions[v];
                let (mut own, mut other) = (f64::INFINITY, f64::INFINITY);
                for (bone, &ok) in bones.iter().zip(&allowed) {
                    let d =
                        segment_distance(p, skeleton.position(bone[0]), skeleton.position(bone[1]));
                    if ok {
                        own = own.min(d)
                    } else {
                        other = other.min(d)
                    }
                }
                let nearest_other = bones
                    .iter()
                    .zip(&allowed)
                    .filter(|(_, &ok)| !ok)
                    .min_by(|x, y| {
                        segment_distance(p, skeleton.position(x.0[0]), skeleton.position(x.0[1]))
                            .total_cmp(&segment_distance(
                                p,
                                skeleton.position(y.0[0]),
                                skeleton.position(y.0[1]),
                            ))
                    })
                    .map(|(b, _)| (skeleton.name(b[0]), skeleton.name(b[1])));
                assert!(own <= other, "{name} {density:?}: vertex {v} at {p} ray from {} dir {} from {} ({:?}) lands nearer another limb {nearest_other:?} ({own} > {other})", origin.ray_origin, origin.ray_direction,
                    skeleton.name(origin.node), origin.part);
            }
            assert_eq!(cage.stats.unresolved, 0, "{name} {density:?}");
        }
    }
}

#[test]
fn rotated_translated_scaled_character_gives_the_same_faces() {
    let (skin, rig) = character("muscular").unwrap();
    let (_, cage) = cage_of(&skin, &rig, (8, 8, 4));
    let rotation = DMat3::from_quat(DQuat::from_axis_angle(
        DVec3::new(0.3, -0.8, 0.52).normalize(),
        2.1,
    ));
    let (scale, shift) = (1.7, DVec3::new(12.0, -3.5, 40.0));
    let transform = |p: DVec3| rotation * p * scale + shift;
    let skin_positions: Vec<DVec3> = skin.positions().iter().map(|&p| transform(p)).collect();
    let moved_skin = Mesh::from_triangles(&skin_positions, skin.triangles()).unwrap();
    let names: Vec<String> = (0..rig.len()).map(|j| rig.name(j).to_string()).collect();
    let parents: Vec<i64> = (0..rig.len())
        .map(|j| rig.parent(j).map_or(-1, |p| p as i64))
        .collect();
    let joints: Vec<DVec3> = rig.positions().iter().map(|&p| transform(p)).collect();
    let moved_rig = Skeleton::new(&joints, &parents, names).unwrap();
    let (_, moved) = cage_of(&moved_skin, &moved_rig, (8, 8, 4));
    assert!(moved.triangles == cage.triangles);
    let tolerance = 1e-9 * moved_skin.diagonal();
    for (v, (a, b)) in cage.positions.iter().zip(&moved.positions).enumerate() {
        let o = &cage.origins[v];
        assert!(
            (transform(*a) - *b).length() <= tolerance,
            "vertex {v} ({:?} of node {}): {} vs {}",
            o.part,
            o.node,
            transform(*a),
            b
        );
    }
}

/// The sample rig with a floor-level root above the pelvis, a zero-length hip joint between
/// pelvis and spine, and extra leaf bones (breasts, a tail) that are not on any end path.
fn untidy_rig(rig: &Skeleton) -> Skeleton {
    let mut names: Vec<String> = vec!["root".into()];
    let mut positions = vec![DVec3::new(0.0, -9.0, 0.0)];
    let mut parents: Vec<i64> = vec![-1];
    for j in 0..rig.len() {
        names.push(rig.name(j).to_string());
        positions.push(rig.position(j));
        parents.push(rig.parent(j).map_or(0, |p| p as i64 + 1));
    }
    let index = |names: &Vec<String>, n: &str| names.iter().position(|m| m == n).unwrap() as i64;
    let pelvis = index(&names, "pelvis");
    names.push("hip".into());
    positions.push(rig.position(rig.find("pelvis").unwrap()));
    parents.push(pelvis);
    let hip = (names.len() - 1) as i64;
    let spine_01 = index(&names, "spine_01") as usize;
    parents[spine_01] = hip;
    let chest = rig.position(rig.find("spine_03").unwrap());
    for (name, offset) in [
        ("breast_l", DVec3::new(0.6, 1.5, 0.8)),
        ("breast_r", DVec3::new(-0.6, 1.5, 0.8)),
    ] {
        names.push(name.into());
        positions.push(chest + offset);
        parents.push(index(&names, "spine_03"));
    }
    names.push("tail".into());
    positions.push(rig.position(rig.find("pelvis").unwrap()) + DVec3::new(0.0, -0.3, -0.5));
    parents.push(hip);
    Skeleton::new(&positions, &parents, names).unwrap()
}

#[test]
fn extra_leaf_bones_and_a_zero_length_hip_do_not_change_connectivity() {
    let (skin, rig) = character("template").unwrap();
    let (_, clean) = cage_of(&skin, &rig, (8, 8, 4));
    let (_, untidy) = cage_of(&skin, &untidy_rig(&rig), (8, 8, 4));
    assert!(clean.triangles == untidy.triangles);
    assert_eq!(clean.positions.len(), untidy.positions.len());
}

fn template_polygons() -> (Vec<DVec3>, Vec<u32>, Vec<u32>) {
    let polygons =
        cagecast::io::obj::read_obj(&sample_data::folder().join("template.obj")).unwrap();
    (
        polygons.positions,
        polygons.face_counts,
        polygons.face_indices,
    )
}

#[test]
fn broken_skins_are_named() {
    let (positions, counts, indices) = template_polygons();
    // Open: the last face removed.
    let n = indices.len() - counts[counts.len() - 1] as usize;
    let open =
        Mesh::from_polygons(&positions, &counts[..counts.len() - 1], &indices[..n]).unwrap_err();
    assert!(
        matches!(
            open,
            MeshError::Open {
                boundary_loops: 1,
                ..
            }
        ),
        "{open}"
    );
    assert!(open.to_string().contains("1 boundary loop"));
    // Non-manifold: a fin triangle on an existing edge.
    let (mut p2, mut c2, mut i2) = (positions.clone(), counts.clone(), indices.clone());
    p2.push(positions[indices[0] as usize] + DVec3::new(0.0, 0.0, 0.5));
    c2.push(3);
    i2.extend([indices[0], indices[1], (p2.len() - 1) as u32]);
    assert!(matches!(
        Mesh::from_polygons(&p2, &c2, &i2),
        Err(MeshError::NonManifoldEdge { faces: 3, .. })
    ));
    // NaN vertex.
    let mut p3 = positions.clone();
    p3[4321].x = f64::NAN;
    assert_eq!(
        Mesh::from_polygons(&p3, &counts, &indices).unwrap_err(),
        MeshError::NonFiniteVertex { vertex: 4321 }
    );
    // Index out of range.
    let mut i4 = indices.clone();
    i4[10] = 99_999;
    assert_eq!(
        Mesh::from_polygons(&positions, &counts, &i4).unwrap_err(),
        MeshError::IndexOutOfRange {
            face: 2,
            index: 99_999,
            vertex_count: positions.len()
        }
    );
    // Degenerate: a quad collapsed onto one point.
    let mut p5 = positions.clone();
    let quad = &indices[40..44];
    for &v in &quad[1..] {
        p5[v as usize] = p5[quad[0] as usize];
    }
    assert!(matches!(
        Mesh::from_polygons(&p5, &counts, &indices),
        Err(MeshError::DegenerateFace { .. })
    ));
}

#[test]
fn broken_rigs_are_named() {
    let (_, rig) = character("template").unwrap();
    let names: Vec<String> = (0..rig.len()).map(|j| rig.name(j).to_string()).collect();
    let mut parents: Vec<i64> = (0..rig.len())
        .map(|j| rig.parent(j).map_or(-1, |p| p as i64))
        .collect();
    let calf = rig.find("calf_l").unwrap();
    let thigh = rig.find("thigh_l").unwrap();
    parents[thigh] = calf as i64;
    let cycle = Skeleton::new(rig.positions(), &parents, names.clone()).unwrap_err();
    assert!(matches!(&cycle, SkeletonError::Cycle { .. }), "{cycle}");
    parents[thigh] = 200;
    let out = Skeleton::new(rig.positions(), &parents, names).unwrap_err();
    assert_eq!(
        out,
        SkeletonError::ParentOutOfRange {
            joint: "thigh_l".into(),
            parent: 200,
            joint_count: rig.len()
        }
    );
    assert_eq!(
        rig.find_all(&["hand_l", "tail"]).unwrap_err(),
        SkeletonError::UnknownEndJoint {
            name: "tail".into()
        }
    );
}

#[test]
fn joint_outside_the_skin_is_named() {
    let (skin, rig) = character("template").unwrap();
    let mut positions = rig.positions().to_vec();
    positions[rig.find("lowerarm_l").unwrap()] += DVec3::new(0.0, 0.0, 5.0);
    let names: Vec<String> = (0..rig.len()).map(|j| rig.name(j).to_string()).collect();
    let parents: Vec<i64> = (0..rig.len())
        .map(|j| rig.parent(j).map_or(-1, |p| p as i64))
        .collect();
    let moved = Skeleton::new(&positions, &parents, names).unwrap();
    let cage_skeleton = CageSkeleton::new(&moved, &moved.find_all(&END_JOINTS).unwrap()).unwrap();
    let error = build_cage(
        &skin,
        &cage_skeleton,
        &CageOptions::default(),
        Progress::none(),
    )
    .unwrap_err();
    assert_eq!(
        error,
        CageError::JointOutsideSkin {
            joint: "lowerarm_l".into()
        }
    );
}

#[test]
fn a_bone_through_the_air_misses_the_skin() {
    // The left hand joint inside the right ankle: the forearm bone crosses the gap between the
    // legs, and sections cast from there find no skin to leave through.
    let (skin, rig) = character("template").unwrap();
    let mut positions = rig.positions().to_vec();
    positions[rig.find("hand_l").unwrap()] =
        rig.position(rig.find("foot_r").unwrap()) + DVec3::new(0.0, 0.3, 0.0);
    let names: Vec<String> = (0..rig.len()).map(|j| rig.name(j).to_string()).collect();
    let parents: Vec<i64> = (0..rig.len())
        .map(|j| rig.parent(j).map_or(-1, |p| p as i64))
        .collect();
    let moved = Skeleton::new(&positions, &parents, names).unwrap();
    let cage_skeleton = CageSkeleton::new(&moved, &moved.find_all(&END_JOINTS).unwrap()).unwrap();
    let error = build_cage(
        &skin,
        &cage_skeleton,
        &CageOptions::default(),
        Progress::none(),
    )
    .unwrap_err();
    assert!(
        matches!(&error, CageError::RayMissedSkin { joint, .. } if joint == "lowerarm_l" || joint == "hand_l"),
        "{error}"
    );
}

#[test]
fn cancelling_returns_cancelled() {
    let (skin, rig) = character("template").unwrap();
    let cancel = |_: &str, fraction: f64| fraction < 0.3;
    let ends = rig.find_all(&END_JOINTS).unwrap();
    let error = build_cage_for_rig(
        &skin,
        &rig,
        &ends,
        &CageOptions::default(),
        Progress::new(&cancel),
    )
    .unwrap_err();
    assert_eq!(error, cagecast::Error::Cancelled);
}
