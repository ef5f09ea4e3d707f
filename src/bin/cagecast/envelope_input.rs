//! `--envelope auto|on|off`: build the cage on the skin itself, or on the genus-0 envelope of
//! its parts when the skin is not one closed genus-0 surface (see `cagecast::envelope`).

use crate::inputs;
use cagecast::envelope::{build_envelope, Envelope, EnvelopeOptions};
use cagecast::io::obj::PolygonMesh;
use cagecast::mesh::Mesh;
use cagecast::skeleton::Skeleton;
use serde_json::json;
use std::path::Path;

/// When to build the cage on an envelope instead of the skin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum EnvelopeMode {
    /// When the skin is not one closed, manifold, genus-0 surface.
    #[default]
    Auto,
    /// Always.
    On,
    /// Never: a skin that is not one closed genus-0 surface is an error.
    Off,
}

/// The surface to build the cage on, and the envelope's report when one was built.
pub fn cage_surface(
    polygons: &PolygonMesh,
    path: &Path,
    rig: &Skeleton,
    mode: EnvelopeMode,
) -> Result<(Mesh, Option<serde_json::Value>), String> {
    let skin = inputs::skin_from_polygons(polygons, path);
    let reason = match (&skin, mode) {
        (_, EnvelopeMode::Off) => return skin.map(|s| (s, None)),
        (Ok(s), EnvelopeMode::Auto) if s.genus() == 0 => return Ok((skin?, None)),
        (Ok(s), EnvelopeMode::Auto) => {
            format!("{}: the skin has genus {}", path.display(), s.genus())
        }
        (Err(e), _) => e.clone(),
        (Ok(_), EnvelopeMode::On) => "--envelope on".to_string(),
    };
    let triangles = polygons.fan_triangles(0..polygons.face_counts.len());
    let envelope = build_envelope(
        &polygons.positions,
        &triangles,
        rig.positions(),
        &EnvelopeOptions::default(),
    )
    .map_err(|e| format!("{}: envelope: {e}", path.display()))?;
    let report = envelope_json(&envelope, rig, &reason);
    Ok((envelope.mesh, Some(report)))
}

fn envelope_json(envelope: &Envelope, rig: &Skeleton, reason: &str) -> serde_json::Value {
    let r = &envelope.report;
    let cuts: Vec<_> = r
        .cuts
        .iter()
        .map(|c| {
            json!({ "voxels": c.voxels, "centre": c.centre.to_array(),
                         "nearest_joint": c.nearest_joint.map(|j| rig.name(j)) })
        })
        .collect();
    let d = &r.distance_to_parts;
    json!({ "used": true, "reason": reason, "voxel_size": r.voxel_size, "grid": r.grid,
            "parts": r.parts, "turned_triangles": r.turned_triangles,
            "dropped_voxels": r.dropped_voxels, "filled_voxels": r.filled_voxels, "cuts": cuts,
            "vertices": envelope.mesh.positions().len(),
            "distance_to_parts": { "mean": d.mean, "max": d.max,
                                   "mean_percent": 100.0 * d.mean / envelope.mesh.diagonal(),
                                   "max_percent": 100.0 * d.max / envelope.mesh.diagonal() },
            "seconds": r.seconds })
}
