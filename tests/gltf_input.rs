//! glTF 2.0 characters in and out (issue 11, items 1 and 6): the same character as OBJ +
//! JSON gives the same cage, node transforms and primitives are honoured, real-exporter spec
//! breaks are read with a warning, bad files get their own status naming the element, and
//! written `.glb` files read back.

mod gltf_fixture;

#[path = "common/sample_data.rs"]
mod sample_data;

use cagecast::cage::{build_cage_for_rig, Cage, CageOptions};
use cagecast::io::gltf::write::ExtraMesh;
use cagecast::io::gltf::{parse_gltf, read_gltf, GltfCharacter, GltfError, GltfOptions};
use cagecast::mesh::Mesh;
use cagecast::progress::Progress;
use cagecast::skeleton::Skeleton;
use glam::{DMat4, DQuat, DVec3};
use gltf_fixture::{data, makehuman, Character, Doc, Layout};
use sample_data::END_JOINTS;
use serde_json::json;

fn read(bytes: &[u8]) -> Result<GltfCharacter, GltfError> {
    parse_gltf(bytes, None, &GltfOptions::default())
}

fn cage(positions: &[DVec3], face_counts: &[u32], indices: &[u32], rig: &Skeleton) -> Cage {
    let skin = Mesh::from_polygons(positions, face_counts, indices).unwrap();
    let ends = rig.find_all(&END_JOINTS).unwrap();
    build_cage_for_rig(
        &skin,
        rig,
        &ends,
        &CageOptions::with_density(8, 8, 4),
        Progress::none(),
    )
    .unwrap()
    .1
}

fn cage_of_gltf(c: &GltfCharacter) -> Cage {
    let s = &c.skeleton;
    let rig = Skeleton::new(&s.positions, &s.parents, s.names.clone()).unwrap();
    cage(
        &c.skin.positions,
        &c.skin.face_counts,
        &c.skin.face_indices,
        &rig,
    )
}

fn cage_of_character(c: &Character) -> Cage {
    let rig = Skeleton::new(&c.joints, &c.parents, c.names.clone()).unwrap();
    let indices: Vec<u32> = c.triangles.iter().flatten().copied().collect();
    cage(&c.positions, &vec![3; c.triangles.len()], &indices, &rig)
}

fn largest_distance(a: &[DVec3], b: &[DVec3]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(p, q)| p.distance(*q))
        .fold(0.0, f64::max)
}

/// Centimetres, Z up, under an `Armature` node that scales by 0.01 and turns Z up into Y up.
fn export_armature() -> DMat4 {
    DMat4::from_scale_rotation_translation(
        DVec3::splat(0.01),
        DQuat::from_rotation_x(-std::f64::consts::FRAC_PI_2),
        DVec3::new(0.5, 0.0, -0.25),
    )
}

#[test]
fn gltf_of_the_template_gives_the_same_cage_as_its_obj_and_json() {
    let template = makehuman("template");
    let read = read(&Doc::skinned(&template, &Layout::plain(&template)).glb()).unwrap();
    assert_eq!(read.skin.positions, template.positions);
    assert_eq!(read.skeleton.positions, template.joints);
    assert_eq!(read.skeleton.names, template.names);
    assert_eq!(read.skeleton.parents, template.parents);
    assert!(read.info.warnings.is_empty(), "{:?}", read.info.warnings);
    assert_eq!(read.info.rest_differs, None);
    let from_gltf = cage_of_gltf(&read);
    let from_obj = cage_of_character(&template);
    assert_eq!(from_gltf.triangles, from_obj.triangles);
    assert_eq!(from_gltf.positions, from_obj.positions);
}

#[test]
fn armature_scale_and_z_up_rotation_are_applied_and_reported() {
    let template = makehuman("template");
    let layout = Layout {
        armature: Some(export_armature()),
        mesh_under_armature: true,
        ..Layout::plain(&template)
    };
    let read = read(&Doc::skinned(&template, &layout).glb()).unwrap();
    let diagonal = 10.0;
    assert!(largest_distance(&read.skin.positions, &template.positions) < 1e-6 * diagonal);
    assert!(largest_distance(&read.skeleton.positions, &template.joints) < 1e-6 * diagonal);
    assert!((read.info.bind_space_scale - 0.01).abs() < 1e-9);
    assert_eq!(read.info.bind_space_up_axis, "+Z");
    assert_eq!((read.info.units, read.info.up_axis), ("metres", "+Y"));
    assert_eq!(read.info.rest_differs, None);
    assert!(read.info.warnings[0].starts_with("NODE_SKINNED_MESH_NON_ROOT"));
    let from_gltf = cage_of_gltf(&read);
    let from_obj = cage_of_character(&template);
    assert_eq!(from_gltf.triangles, from_obj.triangles);
    assert!(largest_distance(&from_gltf.positions, &from_obj.positions) < 1e-5 * diagonal);
}

#[test]
fn every_primitive_of_the_mesh_is_read_as_a_group() {
    let template = makehuman("template");
    let n = template.triangles.len();
    let layout = Layout {
        primitives: vec![0..n / 3, n / 3..n / 2, n / 2..n],
        ..Layout::plain(&template)
    };
    let shared = read(&Doc::skinned(&template, &layout).glb()).unwrap();
    assert_eq!(shared.info.primitives, 3);
    assert_eq!(shared.skin.positions.len(), template.positions.len());
    let groups: Vec<(usize, usize)> = shared
        .skin
        .objects
        .iter()
        .map(|o| (o.first_face, o.face_count))
        .collect();
    assert_eq!(
        groups,
        vec![(0, n / 3), (n / 3, n / 2 - n / 3), (n / 2, n - n / 2)]
    );
    assert_eq!(
        shared.skin.objects[1].name,
        "meshes[0] 'body' primitives[1]"
    );
    assert_eq!(
        cage_of_gltf(&shared).positions,
        cage_of_character(&template).positions
    );
    let separate = Layout {
        shared_positions: false,
        ..layout
    };
    let split = read(&Doc::skinned(&template, &separate).glb()).unwrap();
    assert!(split.skin.positions.len() > template.positions.len());
    assert_eq!(split.skin.face_counts.len(), n);
}

#[test]
fn a_rest_pose_away_from_the_bind_pose_is_reported_and_the_bind_pose_used() {
    let template = makehuman("template");
    let mut doc = Doc::skinned(&template, &Layout::plain(&template));
    let elbow = template
        .names
        .iter()
        .position(|n| n == "lowerarm_l")
        .unwrap();
    doc.json["nodes"][elbow]["translation"][1] = json!(0.5);
    let read = read(&doc.glb()).unwrap();
    assert_eq!(read.skeleton.positions, template.joints);
    let difference = read.info.rest_differs.unwrap();
    assert_eq!(difference.topmost_joint, "lowerarm_l");
    assert!(
        difference.joints >= 2,
        "the elbow and everything below it moved"
    );
}

#[test]
fn spec_breaks_of_real_exporters_are_read_with_warnings() {
    let template = makehuman("template");
    let mut doc = Doc::skinned(&template, &Layout::plain(&template));
    let weights = doc.json["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"]
        .as_u64()
        .unwrap() as usize;
    doc.set_f32(weights, 4, 7, 0, 0.5);
    let joints = doc.json["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"]
        .as_u64()
        .unwrap() as usize;
    let view = doc.json["accessors"][joints]["bufferView"]
        .as_u64()
        .unwrap() as usize;
    let at = doc.json["bufferViews"][view]["byteOffset"]
        .as_u64()
        .unwrap() as usize
        + 2;
    doc.bin[at..at + 2].copy_from_slice(&3u16.to_le_bytes());
    let body = doc.json["nodes"].as_array().unwrap().len() - 1;
    doc.json["nodes"][body]["translation"] = json!([0.0, 1.0, 0.0]);
    let read = read(&doc.glb()).unwrap();
    let codes: Vec<&str> = read
        .info
        .warnings
        .iter()
        .map(|w| w.split(':').next().unwrap())
        .collect();
    assert_eq!(
        codes,
        [
            "NODE_SKINNED_MESH_LOCAL_TRANSFORMS",
            "ACCESSOR_WEIGHTS_NON_NORMALIZED",
            "ACCESSOR_JOINTS_USED_ZERO_WEIGHT"
        ]
    );
    assert!(
        read.info.warnings[1].contains("vertex 7"),
        "{}",
        read.info.warnings[1]
    );
    assert_eq!(
        read.skin.positions, template.positions,
        "the node's own transform is ignored"
    );
}

fn small_character() -> Character {
    let template = makehuman("template");
    Character {
        triangles: template.triangles[..200].to_vec(),
        ..template
    }
}

fn expect_error(bytes: &[u8], status: u8, words: &[&str]) {
    let error = read(bytes).map(|_| ()).unwrap_err();
    let message = error.to_string();
    assert_eq!(error.status(), status, "{message}");
    for word in words {
        assert!(message.contains(word), "'{message}' should name {word}");
    }
}

#[test]
fn bad_files_get_their_own_status_and_name_the_element() {
    let c = small_character();
    let plain = Layout::plain(&c);
    expect_error(b"v 0 0 0\nf 1 1 1\n", 21, &["not a glTF"]);
    expect_error(b"glTF\x02\0\0\0", 21, &["not a glTF"]);

    let mut no_skin = Doc::skinned(&c, &plain);
    let body = no_skin.json["nodes"].as_array().unwrap().len() - 1;
    no_skin.json["nodes"][body]
        .as_object_mut()
        .unwrap()
        .remove("skin");
    expect_error(&no_skin.glb(), 23, &["no skin", "meshes[0] 'body'"]);

    let mut no_joints = Doc::skinned(&c, &plain);
    no_joints.json["skins"][0]["joints"] = json!([]);
    no_joints.json["skins"][0]
        .as_object_mut()
        .unwrap()
        .remove("inverseBindMatrices");
    expect_error(&no_joints.glb(), 24, &["skins[0]", "no joints"]);

    let external = Doc::skinned(&c, &plain).gltf_with_external_buffer("no_such_file.bin");
    let folder = std::env::temp_dir();
    let error = parse_gltf(&external, Some(&folder), &GltfOptions::default())
        .map(|_| ())
        .unwrap_err();
    assert_eq!(error.status(), 22);
    assert!(
        error.to_string().contains("buffers[0]") && error.to_string().contains("no_such_file.bin")
    );

    let mut lines = Doc::skinned(&c, &plain);
    lines.json["meshes"][0]["primitives"][0]["mode"] = json!(1);
    expect_error(
        &lines.glb(),
        25,
        &["meshes[0] 'body' primitives[0]", "LINES", "TRIANGLES"],
    );

    let mut nan = Doc::skinned(&c, &plain);
    let position = nan.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"]
        .as_u64()
        .unwrap() as usize;
    nan.set_f32(position, 3, 42, 1, f32::NAN);
    expect_error(
        &nan.glb(),
        26,
        &[&format!("accessors[{position}]"), "element 42"],
    );

    let mut out_of_range = Doc::skinned(&c, &plain);
    let indices = out_of_range.json["meshes"][0]["primitives"][0]["indices"]
        .as_u64()
        .unwrap() as usize;
    out_of_range.set_u32(indices, 5, 1_000_000);
    expect_error(
        &out_of_range.glb(),
        27,
        &[&format!("accessors[{indices}]"), "1000000", "element 5"],
    );

    let unknown = parse_gltf(
        &Doc::skinned(&c, &plain).glb(),
        None,
        &GltfOptions {
            mesh: Some("Hair".into()),
        },
    );
    assert_eq!(unknown.map(|_| ()).unwrap_err().status(), 28);
}

#[test]
fn external_buffers_beside_a_gltf_file_are_read() {
    let c = small_character();
    let doc = Doc::skinned(&c, &Layout::plain(&c));
    let folder =
        std::env::temp_dir().join(format!("cagecast-gltf-external-{}", std::process::id()));
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::write(folder.join("my body.bin"), &doc.bin).unwrap();
    std::fs::write(
        folder.join("body.gltf"),
        doc.gltf_with_external_buffer("my%20body.bin"),
    )
    .unwrap();
    let read = read_gltf(&folder.join("body.gltf"), &GltfOptions::default()).unwrap();
    assert_eq!(read.skin.face_counts.len(), 200);
    std::fs::remove_dir_all(&folder).unwrap();
}

#[test]
fn the_skinned_mesh_with_most_vertices_is_chosen_and_the_others_reported() {
    let c = small_character();
    let mut doc = Doc::skinned(&c, &Layout::plain(&c));
    let small =
        json!({ "name": "eyes", "primitives": [doc.json["meshes"][0]["primitives"][0].clone()] });
    let mut primitive = small["primitives"][0].clone();
    let few: Vec<u8> = [0u32, 1, 2].iter().flat_map(|i| i.to_le_bytes()).collect();
    primitive["indices"] = json!(doc.accessor(&few, 5125, 3, "SCALAR"));
    doc.json["meshes"]
        .as_array_mut()
        .unwrap()
        .insert(0, json!({ "name": "eyes", "primitives": [primitive] }));
    // Both meshes share the POSITION accessor; give the eyes fewer vertices of their own.
    let eye_positions: Vec<u8> = [0f32; 9].iter().flat_map(|x| x.to_le_bytes()).collect();
    let eye_accessor = doc.accessor(&eye_positions, 5126, 3, "VEC3");
    doc.json["accessors"][eye_accessor]["min"] = json!([0.0, 0.0, 0.0]);
    doc.json["accessors"][eye_accessor]["max"] = json!([0.0, 0.0, 0.0]);
    doc.json["meshes"][0]["primitives"][0]["attributes"] = json!({ "POSITION": eye_accessor });
    let body = doc.json["nodes"].as_array().unwrap().len() - 1;
    doc.json["nodes"][body]["mesh"] = json!(1);
    let eyes = doc.node(json!({ "name": "eyes", "mesh": 0, "skin": 0 }));
    doc.json["scenes"][0]["nodes"]
        .as_array_mut()
        .unwrap()
        .push(json!(eyes));
    let read = read(&doc.glb()).unwrap();
    assert_eq!(read.info.mesh, "meshes[1] 'body'");
    assert_eq!(
        read.info.other_meshes,
        vec!["meshes[0] 'eyes' (3 vertices, skinned)"]
    );
    let chosen = parse_gltf(
        &doc.glb(),
        None,
        &GltfOptions {
            mesh: Some("eyes".into()),
        },
    )
    .unwrap();
    assert_eq!(chosen.skin.face_counts.len(), 1);
}

#[test]
fn written_glb_files_read_back_with_new_positions_and_extra_meshes() {
    let c = small_character();
    let original = Doc::skinned(
        &c,
        &Layout {
            armature: Some(export_armature()),
            mesh_under_armature: true,
            ..Layout::plain(&c)
        },
    );
    let read = read(&original.glb()).unwrap();
    let moved: Vec<DVec3> = read
        .skin
        .positions
        .iter()
        .map(|p| *p * 1.5 + DVec3::X)
        .collect();
    let again = parse_gltf(
        &read.with_positions_glb(&moved).unwrap(),
        None,
        &GltfOptions::default(),
    )
    .unwrap();
    assert!(largest_distance(&again.skin.positions, &moved) < 1e-5);
    assert_eq!(again.skeleton.positions, read.skeleton.positions);
    assert_eq!(again.skin.face_indices, read.skin.face_indices);

    let part = ExtraMesh {
        name: "muscle".into(),
        positions: vec![
            c.joints[0],
            c.joints[0] + DVec3::X * 0.01,
            c.joints[5] + DVec3::Y * 0.01,
        ],
        triangles: vec![[0, 1, 2]],
        normals: true,
    };
    let bytes = read
        .with_extra_meshes_glb(std::slice::from_ref(&part), &[0, 5])
        .unwrap();
    let document = gltf::Gltf::from_slice(&bytes).unwrap();
    assert_eq!(document.meshes().len(), 2);
    let extra = document.meshes().nth(1).unwrap();
    assert_eq!(extra.name(), Some("muscle"));
    let buffer = document.blob.as_deref().unwrap();
    let primitive = extra.primitives().next().unwrap();
    let reader = primitive.reader(|_| Some(buffer));
    let joints: Vec<[u16; 4]> = reader.read_joints(0).unwrap().into_u16().collect();
    assert_eq!(joints, vec![[0, 0, 0, 0], [0, 0, 0, 0], [5, 0, 0, 0]]);
    let stored: Vec<DVec3> = reader
        .read_positions()
        .unwrap()
        .map(|p| DVec3::from_array(p.map(f64::from)))
        .collect();
    let world: Vec<DVec3> = stored
        .iter()
        .map(|&p| export_armature().transform_point3(p))
        .collect();
    assert!(largest_distance(&world, &part.positions) < 1e-6);
    assert!(reader.read_normals().is_some());
    assert_eq!(
        parse_gltf(&bytes, None, &GltfOptions::default())
            .unwrap()
            .skin
            .positions,
        read.skin.positions
    );
}

#[test]
fn the_production_export_reads_in_metres_y_up_with_prefixed_joints() {
    let export = read_gltf(
        &data("data/production/template_export.glb"),
        &GltfOptions::default(),
    )
    .unwrap();
    let prod = read_gltf(
        &data("data/production/template_prod.glb"),
        &GltfOptions::default(),
    )
    .unwrap();
    assert_eq!(export.info.mesh, "meshes[0] 'Body'");
    assert_eq!(export.info.other_meshes.len(), 2);
    assert!((export.info.bind_space_scale - 0.01).abs() < 1e-6);
    assert_eq!(export.info.bind_space_up_axis, "+Z");
    assert!(export
        .skeleton
        .names
        .iter()
        .all(|n| n.starts_with("mixamorig:")));
    let diagonal = 2.0;
    assert!(
        largest_distance(&export.skeleton.positions, &prod.skeleton.positions) < 1e-6 * diagonal
    );
    assert_eq!(prod.info.warnings, Vec::<String>::new());
    assert_eq!(prod.info.rest_differs, None);
}
