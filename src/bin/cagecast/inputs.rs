//! Reading the command line's inputs, with errors that name the file.

use cagecast::cage::CageOptions;
use cagecast::io::obj::PolygonMesh;
use cagecast::io::skeleton_json::read_skeleton_json;
use cagecast::mesh::Mesh;
use cagecast::prepare::{
    prepare_character, FaceGroup, PrepareOptions, PreparedCharacter, SkinPolygons,
};
use cagecast::skeleton::end_joints::{find_end_joints, resolve_end_joints, EndJoints};
use cagecast::skeleton::Skeleton;
use serde_json::json;
use std::path::Path;

/// The value of `--end-joints` that asks cagecast to find them (also the default).
pub const AUTO_END_JOINTS: &str = "auto";

pub fn skin_from_polygons(polygons: &PolygonMesh, path: &Path) -> Result<Mesh, String> {
    Mesh::from_polygons(
        &polygons.positions,
        &polygons.face_counts,
        &polygons.face_indices,
    )
    .map_err(|e| format!("{}: {e}", path.display()))
}

/// Prepares a skin read from `skin_path` around `rig` (from `rig_path`): welding, parts set
/// aside, holes closed, joints just outside moved (see `cagecast::prepare`), or with `strict`
/// today's checks alone. Errors name the file they are about.
pub fn prepare(
    polygons: &PolygonMesh,
    skin_path: &Path,
    rig: &Skeleton,
    rig_path: &Path,
    ends: &[usize],
    strict: bool,
) -> Result<PreparedCharacter, String> {
    let groups: Vec<FaceGroup> = polygons
        .objects
        .iter()
        .map(|o| FaceGroup {
            name: o.name.clone(),
            faces: o.first_face..o.first_face + o.face_count,
        })
        .collect();
    let skin = SkinPolygons {
        positions: &polygons.positions,
        face_counts: &polygons.face_counts,
        face_indices: &polygons.face_indices,
        groups: &groups,
    };
    let options = PrepareOptions {
        strict,
        ..PrepareOptions::default()
    };
    prepare_character(skin, rig, ends, &options).map_err(|e| {
        let path = match e {
            cagecast::Error::Prepare(ref p)
                if p.problems.iter().all(|p| {
                    matches!(p, cagecast::prepare::PrepareProblem::JointOutside { .. })
                }) =>
            {
                rig_path
            }
            cagecast::Error::Skeleton(_) => rig_path,
            _ => skin_path,
        };
        format!("{}: {e}", path.display())
    })
}

/// The report's "preparation" entry: what was changed in the skin and the rig.
pub fn preparation_json(
    prepared: &PreparedCharacter,
    ends: &EndJointsUsed,
    rays_on_caps: usize,
) -> serde_json::Value {
    json!({
        "skin": prepared.skin.report,
        "changes": prepared.skin.report.summary(),
        "moved_joints": prepared.moved_joints,
        "end_joints": ends.json(),
        "cage_rays_on_caps": rays_on_caps,
    })
}

pub fn read_rig(path: &Path) -> Result<Skeleton, String> {
    let file = read_skeleton_json(path)?;
    Skeleton::new(&file.positions, &file.parents, file.names)
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// The end joints of one rig and how they were chosen.
pub struct EndJointsUsed {
    pub joints: Vec<usize>,
    pub names: Vec<String>,
    /// "names" (the conventions' names), "structure" (the rig's shape) or "given".
    pub method: &'static str,
    pub extra_candidates: Vec<String>,
}

impl EndJointsUsed {
    pub fn json(&self) -> serde_json::Value {
        json!({ "joints": self.names, "chosen_by": self.method, "extra_candidates": self.extra_candidates })
    }
}

/// End joint names separated by commas resolved to joint indices, or with `auto` (the
/// default) found from the rig's names and structure. Errors name the rig's file.
pub fn end_joints(rig: &Skeleton, list: &str, rig_path: &Path) -> Result<EndJointsUsed, String> {
    let in_file = |e: &dyn std::fmt::Display| format!("{}: {e}", rig_path.display());
    let names = |joints: &[usize]| joints.iter().map(|&j| rig.name(j).to_string()).collect();
    if list.trim() == AUTO_END_JOINTS {
        let EndJoints {
            joints,
            by_name,
            extra_candidates,
        } = find_end_joints(rig).map_err(|e| in_file(&e))?;
        return Ok(EndJointsUsed {
            names: names(&joints),
            method: if by_name { "names" } else { "structure" },
            extra_candidates: names(&extra_candidates),
            joints,
        });
    }
    let wanted: Vec<&str> = list
        .split(',')
        .map(str::trim)
        .filter(|n| !n.is_empty())
        .collect();
    let joints = resolve_end_joints(rig, &wanted).map_err(|e| in_file(&e))?;
    Ok(EndJointsUsed {
        names: names(&joints),
        method: "given",
        extra_candidates: Vec::new(),
        joints,
    })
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
