//! Reading the command line's inputs, with errors that name the file.

use cagecast::cage::CageOptions;
use cagecast::io::gltf::{read_gltf, GltfCharacter, GltfInfo, GltfOptions};
use cagecast::io::obj::{read_obj, PolygonMesh};
use cagecast::io::skeleton_json::read_skeleton_json;
use cagecast::mesh::Mesh;
use cagecast::skeleton::Skeleton;
use std::path::Path;

pub fn read_skin(path: &Path) -> Result<Mesh, String> {
    skin_from_polygons(&read_obj(path)?, path)
}

pub fn skin_from_polygons(polygons: &PolygonMesh, path: &Path) -> Result<Mesh, String> {
    Mesh::from_polygons(
        &polygons.positions,
        &polygons.face_counts,
        &polygons.face_indices,
    )
    .map_err(|e| format!("{}: {e}", path.display()))
}

pub fn read_rig(path: &Path) -> Result<Skeleton, String> {
    let file = read_skeleton_json(path)?;
    Skeleton::new(&file.positions, &file.parents, file.names)
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// End joint names separated by commas, resolved to joint indices.
pub fn end_joints(rig: &Skeleton, list: &str) -> Result<Vec<usize>, String> {
    let names: Vec<&str> = list
        .split(',')
        .map(str::trim)
        .filter(|n| !n.is_empty())
        .collect();
    rig.find_all(&names).map_err(|e| e.to_string())
}

/// `d_c,d_b,d_r`, e.g. `8,4,2`.
pub fn density(text: &str) -> Result<CageOptions, String> {
    let parts: Vec<u32> = text
        .split(',')
        .map(|p| p.trim().parse::<u32>())
        .collect::<Result<_, _>>()
        .map_err(|_| {
            format!("--density '{text}' must be three whole numbers d_c,d_b,d_r such as 8,4,2")
        })?;
    let [d_c, d_b, d_r] = parts[..] else {
        return Err(format!(
            "--density '{text}' must have three numbers d_c,d_b,d_r"
        ));
    };
    let options = CageOptions::with_density(d_c, d_b, d_r);
    options.validate().map_err(|e| e.to_string())?;
    Ok(options)
}

/// A command's failure: the message, and the exit status (1, or a glTF input status 20-29).
pub struct Failure {
    pub status: u8,
    pub message: String,
}

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure { status: 1, message }
    }
}

/// A character read from one glTF file: its skin polygons (world space, bind pose), the
/// skin's skeleton, and what the report says about the file. Warnings go to stderr.
pub fn read_character(path: &Path, mesh: Option<&str>) -> Result<GltfCharacter, Failure> {
    let options = GltfOptions {
        mesh: mesh.map(str::to_string),
    };
    let character = read_gltf(path, &options).map_err(|e| Failure {
        status: e.status(),
        message: format!("{}: {e}", path.display()),
    })?;
    for warning in &character.info.warnings {
        eprintln!("cagecast: warning: {}: {warning}", path.display());
    }
    if let Some(rest) = &character.info.rest_differs {
        eprintln!(
            "cagecast: note: {}: the node tree's rest pose differs from the bind pose at {} joints (from '{}'); the bind pose is used",
            path.display(),
            rest.joints,
            rest.topmost_joint
        );
    }
    Ok(character)
}

/// The skeleton of a glTF character.
pub fn rig_of(character: &GltfCharacter, path: &Path) -> Result<Skeleton, String> {
    let file = &character.skeleton;
    Skeleton::new(&file.positions, &file.parents, file.names.clone())
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// The report's `gltf` entry.
pub fn gltf_report(path: &Path, info: &GltfInfo) -> serde_json::Value {
    serde_json::json!({
        "file": path, "mesh": info.mesh, "node": info.node, "primitives": info.primitives,
        "other_meshes": info.other_meshes, "units": info.units, "up_axis": info.up_axis,
        "bind_space": { "scale": info.bind_space_scale, "up_axis": info.bind_space_up_axis },
        "rest_pose_differs": info.rest_differs.as_ref().map(|r| serde_json::json!({
            "joints": r.joints, "topmost_joint": r.topmost_joint, "largest_distance": r.largest_distance,
            "used": "bind pose" })),
        "warnings": info.warnings,
    })
}
