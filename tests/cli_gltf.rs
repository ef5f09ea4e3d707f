//! The command line on glTF characters: `cage --character`, `retarget --template/--target`,
//! the report's `gltf` entry, glTF written back, and an embedded OBJ that comes back with
//! everything it had.

mod gltf_fixture;

#[path = "common/command_line.rs"]
mod command_line;
use cagecast::io::gltf::{read_gltf, GltfOptions};
use cagecast::io::obj::{format_obj, parse_obj, read_obj, PolygonMesh};
use command_line::scratch_folder;
use glam::{DMat4, DQuat, DVec3};
use gltf_fixture::{data, makehuman, Doc, Layout};
use std::path::{Path, PathBuf};
use std::process::Command;

const ENDS: &str = "hand_l,hand_r,foot_l,foot_r,head";

fn scratch(test: &str) -> PathBuf {
    scratch_folder(&format!("cli-gltf-{test}"))
}

/// `name` as an exported .glb: centimetres, Z up, under a scaled and rotated Armature.
fn exported(name: &str, dir: &Path) -> PathBuf {
    let c = makehuman(name);
    let armature = DMat4::from_scale_rotation_translation(
        DVec3::splat(0.01),
        DQuat::from_rotation_x(-std::f64::consts::FRAC_PI_2),
        DVec3::ZERO,
    );
    let layout = Layout {
        armature: Some(armature),
        mesh_under_armature: true,
        ..Layout::plain(&c)
    };
    let path = dir.join(format!("{name}.glb"));
    std::fs::write(&path, Doc::skinned(&c, &layout).glb()).unwrap();
    path
}

fn cagecast(args: &[&std::ffi::OsStr]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_cagecast"))
        .args(args)
        .output()
        .unwrap()
}

fn faces_of(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .filter(|l| l.starts_with("f "))
        .map(str::to_string)
        .collect()
}

#[test]
fn cage_reads_a_gltf_character_and_reports_the_file() {
    let dir = scratch("cage");
    let glb = exported("template", &dir);
    let (cage, report) = (dir.join("cage.obj"), dir.join("report.json"));
    let out = cagecast(&[
        "cage".as_ref(),
        "--character".as_ref(),
        glb.as_os_str(),
        "--end-joints".as_ref(),
        ENDS.as_ref(),
        "--density".as_ref(),
        "8,4,2".as_ref(),
        "-o".as_ref(),
        cage.as_os_str(),
        "--report".as_ref(),
        report.as_os_str(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("NODE_SKINNED_MESH_NON_ROOT"));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let gltf = &report["gltf"];
    assert_eq!(gltf["mesh"], "meshes[0] 'body'");
    assert_eq!(
        (gltf["units"].as_str(), gltf["up_axis"].as_str()),
        (Some("metres"), Some("+Y"))
    );
    assert_eq!(gltf["bind_space"]["up_axis"], "+Z");
    assert!((gltf["bind_space"]["scale"].as_f64().unwrap() - 0.01).abs() < 1e-9);
    assert!(gltf["rest_pose_differs"].is_null());
    assert_eq!(report["cage"]["vertices"], 508);

    let obj_cage = dir.join("obj_cage.obj");
    let out = cagecast(&[
        "cage".as_ref(),
        "--skin".as_ref(),
        data("data/makehuman/template.obj").as_os_str(),
        "--skeleton".as_ref(),
        data("data/makehuman/template.skeleton.json").as_os_str(),
        "--end-joints".as_ref(),
        ENDS.as_ref(),
        "--density".as_ref(),
        "8,4,2".as_ref(),
        "-o".as_ref(),
        obj_cage.as_os_str(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(faces_of(&cage), faces_of(&obj_cage));
}

#[test]
fn a_bad_gltf_character_exits_with_its_status_and_writes_nothing() {
    let dir = scratch("bad");
    let not_gltf = dir.join("skin.glb");
    std::fs::write(&not_gltf, b"v 0 0 0\n").unwrap();
    let cage = dir.join("cage.obj");
    let run = |character: &Path| {
        cagecast(&[
            "cage".as_ref(),
            "--character".as_ref(),
            character.as_os_str(),
            "--end-joints".as_ref(),
            ENDS.as_ref(),
            "-o".as_ref(),
            cage.as_os_str(),
        ])
    };
    let out = run(&not_gltf);
    assert_eq!(out.status.code(), Some(21));
    assert!(String::from_utf8_lossy(&out.stderr).contains("skin.glb: not a glTF 2.0 file"));
    assert!(!cage.exists());

    let c = makehuman("template");
    let mut doc = Doc::skinned(&c, &Layout::plain(&c));
    doc.json["skins"] = serde_json::json!([]);
    let body = doc.json["nodes"].as_array().unwrap().len() - 1;
    doc.json["nodes"][body]
        .as_object_mut()
        .unwrap()
        .remove("skin");
    let unskinned = dir.join("unskinned.glb");
    std::fs::write(&unskinned, doc.glb()).unwrap();
    let out = run(&unskinned);
    assert_eq!(out.status.code(), Some(23));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no skin"));
    assert!(!cage.exists());

    let both = cagecast(&[
        "cage".as_ref(),
        "--character".as_ref(),
        unskinned.as_os_str(),
        "--skin".as_ref(),
        not_gltf.as_os_str(),
        "--end-joints".as_ref(),
        ENDS.as_ref(),
        "-o".as_ref(),
        cage.as_os_str(),
    ]);
    assert!(!both.status.success());
    assert!(String::from_utf8_lossy(&both.stderr).contains("cannot be used with"));
}

/// A few muscle faces dressed with UVs, normals, materials and smoothing groups, two of
/// them before the first group.
fn dressed_embed(dir: &Path) -> PathBuf {
    let muscles = read_obj(&data("data/makehuman/template_muscles.obj")).unwrap();
    let faces: Vec<&[u32]> = {
        let offsets = cagecast::io::obj::face_offsets(&muscles.face_counts);
        (0..4)
            .map(|f| &muscles.face_indices[offsets[f]..offsets[f + 1]])
            .collect()
    };
    let mut used: Vec<u32> = faces.iter().flat_map(|f| f.iter().copied()).collect();
    used.sort_unstable();
    used.dedup();
    let mut text = String::from("mtllib muscles.mtl\nusemtl red\n");
    for &v in &used {
        let p = muscles.positions[v as usize];
        text += &format!("v {} {} {}\nvt 0.{v} 0.5\nvn 0 1 0\n", p.x, p.y, p.z);
    }
    let corner = |v: &u32| {
        let i = used.binary_search(v).unwrap() + 1;
        format!("{i}/{i}/{i}")
    };
    for (f, face) in faces.iter().enumerate() {
        if f == 2 {
            text += "g deltoid\nusemtl skin\ns 1\n";
        }
        text += &format!(
            "f {}\n",
            face.iter().map(corner).collect::<Vec<_>>().join(" ")
        );
    }
    let path = dir.join("dressed.obj");
    std::fs::write(&path, text).unwrap();
    path
}

fn without_positions(mesh: &PolygonMesh) -> PolygonMesh {
    PolygonMesh {
        positions: Vec::new(),
        ..mesh.clone()
    }
}

#[test]
fn retarget_between_gltf_characters_writes_gltf_back_and_keeps_the_embedded_obj_whole() {
    let dir = scratch("retarget");
    let (template, target, embed) = (
        exported("template", &dir),
        exported("chubby", &dir),
        dressed_embed(&dir),
    );
    let output = dir.join("out");
    let report = output.join("report.json");
    let out = cagecast(&[
        "retarget".as_ref(),
        "--template".as_ref(),
        template.as_os_str(),
        "--target".as_ref(),
        target.as_os_str(),
        "--end-joints".as_ref(),
        ENDS.as_ref(),
        "--density".as_ref(),
        "8,4,2".as_ref(),
        "--embed".as_ref(),
        embed.as_os_str(),
        "-o".as_ref(),
        output.as_os_str(),
        "--report".as_ref(),
        report.as_os_str(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let input = parse_obj(&std::fs::read_to_string(&embed).unwrap()).unwrap();
    let mapped = read_obj(&output.join("dressed.obj")).unwrap();
    assert_eq!(without_positions(&mapped), without_positions(&input));
    assert_eq!(
        mapped.face_counts.len(),
        4,
        "faces before the first group are kept"
    );
    assert_ne!(
        format_obj(&mapped, ""),
        format_obj(&input, ""),
        "the positions moved"
    );

    let skin = read_gltf(&output.join("mapped_skin.glb"), &GltfOptions::default()).unwrap();
    let template_read = read_gltf(&template, &GltfOptions::default()).unwrap();
    assert_eq!(skin.skin.face_indices, template_read.skin.face_indices);
    assert!(!output.join("mapped_skin.obj").exists());

    let with_parts = std::fs::read(output.join("target_with_embedded.glb")).unwrap();
    let document = gltf::Gltf::from_slice(&with_parts).unwrap();
    let names: Vec<_> = document
        .meshes()
        .filter_map(|m| m.name().map(str::to_string))
        .collect();
    assert_eq!(names, ["body", "dressed", "dressed/deltoid"]);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(report["target"]["gltf"]["mesh"], "meshes[0] 'body'");
    assert!(report["target"]["diagonal"].as_f64().unwrap() > 0.0);
}
