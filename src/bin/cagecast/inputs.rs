//! Reading the command line's inputs, with errors that name the file.

use cagecast::cage::CageOptions;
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

/// `--sections layout|per-bone`.
pub fn sections(text: &str) -> Result<cagecast::cage::layout::SectionScheme, String> {
    use cagecast::cage::layout::SectionScheme;
    match text {
        "layout" => Ok(SectionScheme::Layout),
        "per-bone" => Ok(SectionScheme::PerBone),
        _ => Err(format!("--sections '{text}' must be layout or per-bone")),
    }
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
