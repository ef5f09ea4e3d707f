//! `--envelope auto|on|off`: build the cage on the prepared skin, or on the genus-0 envelope
//! of the skin's parts when preparation cannot make one closed genus-0 skin of them, or when
//! no cage can be built on the skin (see `cagecast::envelope`).

use crate::inputs;
use cagecast::envelope::{build_envelope, Envelope, EnvelopeOptions};
use cagecast::io::obj::PolygonMesh;
use cagecast::mesh::Mesh;
use cagecast::prepare::PreparedCharacter;
use cagecast::skeleton::Skeleton;
use serde_json::json;
use std::path::Path;

/// When to build the cage on an envelope instead of the prepared skin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum EnvelopeMode {
    /// When preparation cannot make one closed, manifold, genus-0 skin, or no cage can be
    /// built on it (never with --strict).
    #[default]
    Auto,
    /// Always.
    On,
    /// Never: a skin preparation cannot make one closed surface is an error; a closed skin
    /// with handles (genus > 0) keeps them, and its cage is repaired in 3D.
    Off,
}

/// The surface a cage is built on: the prepared skin, or the envelope of the skin's parts
/// (with the rig as read and the envelope's report).
pub enum CageSurface {
    Prepared(PreparedCharacter),
    Envelope {
        envelope: Envelope,
        rig: Skeleton,
        /// Why the envelope was used.
        reason: String,
    },
}

impl CageSurface {
    pub fn skin(&self) -> &Mesh {
        match self {
            CageSurface::Prepared(p) => &p.skin.mesh,
            CageSurface::Envelope { envelope, .. } => &envelope.mesh,
        }
    }

    pub fn rig(&self) -> &Skeleton {
        match self {
            CageSurface::Prepared(p) => &p.rig,
            CageSurface::Envelope { rig, .. } => rig,
        }
    }

    pub fn prepared(&self) -> Option<&PreparedCharacter> {
        match self {
            CageSurface::Prepared(p) => Some(p),
            CageSurface::Envelope { .. } => None,
        }
    }

    /// Prints what preparation changed, or that an envelope was used; `who` is "" or
    /// " (template)" and the like.
    pub fn print_summary(&self, who: &str) {
        match self {
            CageSurface::Prepared(prepared) => {
                for line in prepared.skin.report.summary() {
                    println!("preparation{who}: {line}");
                }
                for moved in &prepared.moved_joints {
                    println!(
                        "preparation{who}: joint {} was {:.2}% of the diagonal outside the skin; moved inside",
                        moved.joint, moved.outside_percent
                    );
                }
            }
            CageSurface::Envelope {
                envelope, reason, ..
            } => println!(
                "envelope{who}: {} vertices, voxel {:.4}, at most {:.2}% of the diagonal from the parts, {} handle(s) cut, {:.2} s ({reason})",
                envelope.mesh.positions().len(),
                envelope.report.voxel_size,
                100.0 * envelope.report.distance_to_parts.max / envelope.mesh.diagonal(),
                envelope.report.cuts.len(),
                envelope.report.seconds,
            ),
        }
    }

    /// The report's `envelope` entry: null when the prepared skin was used.
    pub fn envelope_json(&self) -> serde_json::Value {
        match self {
            CageSurface::Prepared(_) => serde_json::Value::Null,
            CageSurface::Envelope {
                envelope,
                rig,
                reason,
            } => envelope_json(envelope, rig, reason),
        }
    }
}

/// What the surface is built from: the skin's polygons and rig and the files they came from.
pub struct SurfaceInputs<'a> {
    pub polygons: &'a PolygonMesh,
    pub skin_path: &'a Path,
    pub rig: &'a Skeleton,
    pub rig_path: &'a Path,
    pub ends: &'a [usize],
    pub strict: bool,
}

/// The surface to build the cage on under `mode`. With `strict`, `auto` is `off`: a skin
/// the strict checks refuse is refused, not wrapped.
pub fn cage_surface(input: &SurfaceInputs, mode: EnvelopeMode) -> Result<CageSurface, String> {
    let mode = match mode {
        EnvelopeMode::Auto if input.strict => EnvelopeMode::Off,
        other => other,
    };
    let prepared = (mode != EnvelopeMode::On).then(|| {
        inputs::prepare(
            input.polygons,
            input.skin_path,
            input.rig,
            input.rig_path,
            input.ends,
            input.strict,
        )
    });
    let reason = match prepared {
        Some(Ok(p)) if mode == EnvelopeMode::Off || p.skin.mesh.genus() == 0 => {
            return Ok(CageSurface::Prepared(p))
        }
        Some(Err(e)) if mode == EnvelopeMode::Off => return Err(e),
        Some(Ok(ref p)) => format!(
            "{}: the prepared skin has genus {}",
            input.skin_path.display(),
            p.skin.mesh.genus()
        ),
        Some(Err(ref e)) => e.clone(),
        None => "--envelope on".to_string(),
    };
    let problem = match &prepared {
        Some(Err(problem)) => Some(problem.as_str()),
        _ => None,
    };
    envelope_surface(input, reason, problem)
}

/// `auto` when no cage could be built on the prepared skin (`problem` says why: a skin that
/// passes through itself, a hand pushed into a thigh, leaves rays with nowhere to land): the
/// envelope instead. `None` for other modes and with `strict`, where the problem stands.
pub fn envelope_after_failed_cage(
    input: &SurfaceInputs,
    mode: EnvelopeMode,
    problem: &str,
) -> Option<Result<CageSurface, String>> {
    (mode == EnvelopeMode::Auto && !input.strict).then(|| {
        let reason = format!("no cage on the skin itself: {problem}");
        envelope_surface(input, reason, Some(problem))
    })
}

/// The envelope of the skin's parts; `problem` is what stopped the skin itself, if anything.
fn envelope_surface(
    input: &SurfaceInputs,
    reason: String,
    problem: Option<&str>,
) -> Result<CageSurface, String> {
    let polygons = input.polygons;
    let triangles = polygons.fan_triangles(0..polygons.face_counts.len());
    let envelope = build_envelope(
        &polygons.positions,
        &triangles,
        input.rig.positions(),
        &EnvelopeOptions::default(),
    )
    .map_err(|e| match problem {
        // The skin's problem names it in the file's terms (a NaN vertex stops both).
        Some(problem) => format!("{problem}; nor can an envelope be built: {e}"),
        None => format!("{}: envelope: {e}", input.skin_path.display()),
    })?;
    Ok(CageSurface::Envelope {
        envelope,
        rig: input.rig.clone(),
        reason,
    })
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

/// How much mapping changed the edges of a character's parts (the pieces of its polygon
/// mesh joined through shared vertices): rigid parts should stay rigid-looking.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartEdgeChange {
    pub parts: usize,
    /// Largest `|mapped length / length - 1|` over the edges of all parts.
    pub largest_change: f64,
    /// A face (0-based) of the part with that edge.
    pub face: usize,
    /// Share of the mapped parts' vertices inside the target's surface (its envelope or skin).
    pub inside_target: f64,
}

/// [`PartEdgeChange`] of `polygons` moved to `mapped` (one position per vertex) inside
/// `target`.
pub fn edge_length_change(
    polygons: &PolygonMesh,
    mapped: &[glam::DVec3],
    target: &Mesh,
) -> PartEdgeChange {
    let mut parent: Vec<usize> = (0..polygons.positions.len()).collect();
    fn root(parent: &mut [usize], mut v: usize) -> usize {
        while parent[v] != v {
            parent[v] = parent[parent[v]];
            v = parent[v];
        }
        v
    }
    let mut change = PartEdgeChange {
        parts: 0,
        largest_change: 0.0,
        face: 0,
        inside_target: cagecast::retarget::fit::share_inside(mapped, target),
    };
    let mut start = 0;
    for (face, &count) in polygons.face_counts.iter().enumerate() {
        let corners = &polygons.face_indices[start..start + count as usize];
        start += count as usize;
        for (k, &a) in corners.iter().enumerate() {
            let b = corners[(k + 1) % corners.len()];
            let (a, b) = (a as usize, b as usize);
            let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
            parent[ra] = rb;
            let before = polygons.positions[a].distance(polygons.positions[b]);
            if before > 0.0 {
                let ratio = (mapped[a].distance(mapped[b]) / before - 1.0).abs();
                if ratio > change.largest_change {
                    change.largest_change = ratio;
                    change.face = face;
                }
            }
        }
    }
    let used: std::collections::BTreeSet<usize> = polygons
        .face_indices
        .iter()
        .map(|&v| root(&mut parent, v as usize))
        .collect();
    change.parts = used.len();
    change
}

/// An `envelope` report entry with the parts' edge change added (when both exist).
pub fn with_parts(
    mut envelope: serde_json::Value,
    parts: Option<&PartEdgeChange>,
) -> serde_json::Value {
    if let (Some(entry), Some(parts)) = (envelope.as_object_mut(), parts) {
        entry.insert(
            "parts_mapped".to_string(),
            json!({ "parts": parts.parts, "largest_edge_length_change": parts.largest_change,
                    "largest_edge_length_change_percent": 100.0 * parts.largest_change,
                    "face_1_based": parts.face + 1, "inside_target": parts.inside_target }),
        );
    }
    envelope
}
