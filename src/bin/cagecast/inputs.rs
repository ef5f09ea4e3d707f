//! Reading the command line's inputs, with errors that name the file.

use cagecast::cage::CageOptions;
use cagecast::io::gltf::{read_gltf, GltfCharacter, GltfInfo, GltfOptions};
use cagecast::io::obj::PolygonMesh;
use cagecast::io::skeleton_json::read_skeleton_json;
use cagecast::mesh::{Mesh, MeshError};
use cagecast::prepare::{
    prepare_character, FaceGroup, PrepareOptions, PreparedCharacter, SkinPolygons,
};
use cagecast::skeleton::end_joints::{find_end_joints, resolve_end_joints, EndJoints};
use cagecast::skeleton::{whole_body_end_joints, Skeleton};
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
    .map_err(|e| format!("{}: {}", path.display(), in_obj_numbering(&e)))
}

/// A mesh error with the OBJ file's 1-based vertex and face numbers (the library counts
/// from 0, as the C API does).
pub fn in_obj_numbering(error: &MeshError) -> String {
    let edge = |[a, b]: [u32; 2]| format!("{} and {}", a as u64 + 1, b as u64 + 1);
    match error {
        MeshError::FaceTooSmall { face, corners } => {
            format!("face {} has {corners} corners; a face needs at least 3", face + 1)
        }
        MeshError::IndexOutOfRange { face, index, vertex_count } => format!(
            "face {} uses vertex {}, but the file has only {vertex_count} vertices",
            face + 1,
            index + 1
        ),
        MeshError::NonFiniteVertex { vertex } => {
            format!("vertex {} has a non-finite coordinate (NaN or infinity)", vertex + 1)
        }
        MeshError::CoordinateOutOfRange { vertex, value } => format!(
            "vertex {} has a coordinate of {value:e}, beyond the supported range of +-{:e}; scale the mesh down",
            vertex + 1,
            cagecast::mesh::MAX_COORDINATE
        ),
        MeshError::DegenerateFace { face } => {
            format!("face {} is degenerate (zero area or a repeated vertex)", face + 1)
        }
        MeshError::Open { boundary_loops, boundary_edges, example_edge } => format!(
            "skin has {boundary_loops} boundary loop(s) ({boundary_edges} open edges, e.g. between vertices {}); a closed surface is required",
            edge(*example_edge)
        ),
        MeshError::NonManifoldEdge { edge: e, faces } => format!(
            "edge between vertices {} is shared by {faces} faces; an edge-manifold surface is required",
            edge(*e)
        ),
        MeshError::InconsistentOrientation { edge: e } => format!(
            "faces on both sides of the edge between vertices {} have opposite orientation; flip one side so normals agree",
            edge(*e)
        ),
        other => other.to_string(),
    }
}

/// Names point `index` of the points a retarget maps (the template skin's vertices, then
/// each `--embed` file's in order) by its file and 1-based OBJ vertex number.
pub fn describe_point(index: usize, files: &[(&Path, usize)]) -> String {
    let mut first = 0;
    for (path, count) in files {
        if index < first + count {
            return format!("{}: vertex {}", path.display(), index - first + 1);
        }
        first += count;
    }
    format!("point {index}")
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
    let groups = FaceGroup::of_objects(polygons);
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
        let message = match &e {
            cagecast::Error::Prepare(p) => preparation_in_obj_numbering(p),
            cagecast::Error::Mesh(m) => in_obj_numbering(m),
            other => other.to_string(),
        };
        format!("{}: {message}", path.display())
    })
}

/// A preparation failure with the OBJ file's 1-based vertex and face numbers.
fn preparation_in_obj_numbering(error: &cagecast::prepare::PrepareError) -> String {
    use cagecast::prepare::PrepareProblem;
    let problem = |p: &PrepareProblem| {
        match p {
        PrepareProblem::Mesh(m) => in_obj_numbering(m),
        PrepareProblem::NonOrientable { face } => format!(
            "the piece of the skin with face {} cannot be oriented (it is one-sided, like a Moebius band)",
            *face as u64 + 1
        ),
        PrepareProblem::PinchedBoundary { vertex } => format!(
            "two holes of the skin meet at vertex {}; they cannot be capped apart",
            *vertex as u64 + 1
        ),
        PrepareProblem::CapCrossesSurface { vertex } => format!(
            "the cap of the hole at vertex {} would cross the skin",
            *vertex as u64 + 1
        ),
        other => other.to_string(),
    }
    };
    match &error.problems[..] {
        [only] if error.more == 0 => problem(only),
        problems => {
            let listed: Vec<String> = problems
                .iter()
                .enumerate()
                .map(|(k, p)| format!("{}) {}", k + 1, problem(p)))
                .collect();
            let more = if error.more > 0 {
                format!("; and {} more", error.more)
            } else {
                String::new()
            };
            format!(
                "{} problems; {}{more}",
                problems.len() + error.more,
                listed.join("; ")
            )
        }
    }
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
    /// Whether the hands and feet were followed to their tips (`--whole-body`).
    pub whole_body: bool,
    /// The end joints the paper's fit region is capped at: `joints` before `--whole-body`
    /// followed the hands and feet to their tips.
    pub region_joints: Vec<usize>,
}

impl EndJointsUsed {
    pub fn json(&self) -> serde_json::Value {
        json!({ "joints": self.names, "chosen_by": self.method, "extra_candidates": self.extra_candidates,
                "whole_body": self.whole_body })
    }

    /// With `whole_body` (`--whole-body`), the hands and feet followed to their tips, the last
    /// finger joints and the toes ([`whole_body_end_joints`]); else unchanged.
    pub fn for_body(self, rig: &Skeleton, whole_body: bool) -> EndJointsUsed {
        if !whole_body {
            return self;
        }
        let joints = whole_body_end_joints(rig, &self.joints);
        EndJointsUsed {
            names: joints.iter().map(|&j| rig.name(j).to_string()).collect(),
            region_joints: self.joints,
            joints,
            whole_body: true,
            ..self
        }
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
            region_joints: joints.clone(),
            joints,
            whole_body: false,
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
        region_joints: joints.clone(),
        joints,
        whole_body: false,
    })
}

/// The reports' `density` entry, one shape in every report: `{"d_c", "d_b", "d_r"}`.
pub fn density_json(options: &CageOptions) -> serde_json::Value {
    json!({ "d_c": options.cross_section, "d_b": options.bone_sections, "d_r": options.rings })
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
    let parts: Vec<i64> = text
        .split(',')
        .map(|p| p.trim().parse::<i64>())
        .collect::<Result<_, _>>()
        .map_err(|_| {
            format!("--density '{text}' must be three whole numbers d_c,d_b,d_r such as 8,4,2")
        })?;
    let [d_c, d_b, d_r] = parts[..] else {
        return Err(format!(
            "--density '{text}' must have three numbers d_c,d_b,d_r"
        ));
    };
    let counts = [("d_c", d_c), ("d_b", d_b), ("d_r", d_r)].map(|(name, value)| {
        u32::try_from(value)
            .map_err(|_| format!("--density '{text}': {name} = {value} must be a positive count"))
    });
    let [d_c, d_b, d_r] = counts;
    let options = CageOptions::with_density(d_c?, d_b?, d_r?);
    options
        .validate()
        .map_err(|e| format!("--density '{text}': {e}"))?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_negative_density_is_named() {
        let error = density("-8,8,4").unwrap_err();
        assert_eq!(
            error,
            "--density '-8,8,4': d_c = -8 must be a positive count"
        );
        assert!(density("8,8,4").is_ok());
    }

    #[test]
    fn mesh_errors_use_the_files_one_based_numbers() {
        let message = in_obj_numbering(&MeshError::DegenerateFace { face: 0 });
        assert_eq!(
            message,
            "face 1 is degenerate (zero area or a repeated vertex)"
        );
        let message = in_obj_numbering(&MeshError::InconsistentOrientation { edge: [0, 4] });
        assert!(message.contains("vertices 1 and 5"), "{message}");
    }

    #[test]
    fn a_mapped_point_is_named_by_its_file_and_vertex() {
        let files = [(Path::new("skin.obj"), 10), (Path::new("muscles.obj"), 5)];
        assert_eq!(describe_point(3, &files), "skin.obj: vertex 4");
        assert_eq!(describe_point(12, &files), "muscles.obj: vertex 3");
    }
}
