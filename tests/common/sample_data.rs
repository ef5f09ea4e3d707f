//! The CC0 MakeHuman characters of `data/makehuman/`, for tests and benchmarks only (the one
//! home of this fixture; not library API). The library's unit tests, the integration tests
//! and the benchmarks each include this file as their own `sample_data` module, so it names
//! the library `cagecast` (the library aliases itself so under `cfg(test)`).
#![allow(dead_code)] // each test or benchmark crate uses a part

use cagecast::io::{obj::read_obj, skeleton_json::read_skeleton_json};
use cagecast::mesh::Mesh;
use cagecast::skeleton::Skeleton;
use std::path::{Path, PathBuf};

/// The five bundled characters; the first is the template.
pub const CHARACTERS: [&str; 5] = ["template", "muscular", "fat", "chubby", "slim_female"];

/// The sample rig's natural end joints (wrists, ankles, head).
pub const END_JOINTS: [&str; 5] = ["hand_l", "hand_r", "foot_l", "foot_r", "head"];

/// The folder holding the bundled characters.
pub fn folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data/makehuman")
}

/// A bundled character's skin, triangulated as every skin is ([`Mesh::from_polygons`]).
pub fn skin(name: &str) -> Result<Mesh, String> {
    let polygons = read_obj(&folder().join(format!("{name}.obj")))?;
    Mesh::from_polygons(
        &polygons.positions,
        &polygons.face_counts,
        &polygons.face_indices,
    )
    .map_err(|e| format!("{name}.obj: {e}"))
}

/// A bundled character's skin and rig.
pub fn character(name: &str) -> Result<(Mesh, Skeleton), String> {
    let skin = skin(name)?;
    let file = read_skeleton_json(&folder().join(format!("{name}.skeleton.json")))?;
    let rig = Skeleton::new(&file.positions, &file.parents, file.names)
        .map_err(|e| format!("{name}.skeleton.json: {e}"))?;
    Ok((skin, rig))
}
