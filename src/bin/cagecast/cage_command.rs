//! `cagecast cage`: build one character's cage.

use crate::envelope_input::{cage_surface, EnvelopeMode};
use crate::inputs;
use cagecast::cage::{build_cage_for_rig, Cage};
use cagecast::io::{obj, write_atomically};
use cagecast::mesh::Mesh;
use cagecast::progress::Progress;
use cagecast::raycast::TriangleBvh;
use cagecast::repair::{repair_on_skin, RepairOptions, RepairReport, SphereStats};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct CageArgs {
    /// The character's skin: a closed OBJ surface.
    #[arg(long)]
    skin: PathBuf,
    /// The character's rest skeleton (skeleton/v1 JSON).
    #[arg(long)]
    skeleton: PathBuf,
    /// Comma-separated end joints where the cage is capped, e.g. hand_l,hand_r,foot_l,foot_r,head.
    #[arg(long = "end-joints")]
    end_joints: String,
    /// Cage densities d_c,d_b,d_r.
    #[arg(long, default_value = "8,8,4")]
    density: String,
    /// Output cage OBJ.
    #[arg(short = 'o', long = "output")]
    output: PathBuf,
    /// Optional JSON report: counts, per-stage times, skin-to-cage distances, over-shooting fixes.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Repair the cage's folds and self-intersections on the skin's spherical parameterization.
    #[arg(long)]
    repair: bool,
    /// Build the cage on the genus-0 envelope of the skin's parts: auto (when the skin is
    /// not one closed genus-0 surface), on, off.
    #[arg(long, value_enum, default_value_t)]
    envelope: EnvelopeMode,
}

pub fn run(args: &CageArgs) -> Result<(), String> {
    let started = Instant::now();
    let options = inputs::density(&args.density)?;
    let rig = inputs::read_rig(&args.skeleton)?;
    let polygons = obj::read_obj(&args.skin)?;
    let (skin, envelope) = cage_surface(&polygons, &args.skin, &rig, args.envelope)?;
    let ends = inputs::end_joints(&rig, &args.end_joints)?;
    let read_ms = elapsed_ms(started);
    let build_started = Instant::now();
    let (cage_skeleton, cage) = build_cage_for_rig(&skin, &rig, &ends, &options, Progress::none())
        .map_err(|e| e.to_string())?;
    let build_ms = elapsed_ms(build_started);
    let repair_started = Instant::now();
    let (cage, repair) = if args.repair {
        let (repaired, report, sphere) =
            repair_on_skin(&skin, &cage, &RepairOptions::default(), Progress::none())
                .map_err(|e| e.to_string())?;
        (repaired, Some(repair_json(&report, &sphere)))
    } else {
        (cage, None)
    };
    let repair_ms = elapsed_ms(repair_started);
    let measure_started = Instant::now();
    let distances = skin_to_cage(&skin, &cage)?;
    let measure_ms = elapsed_ms(measure_started);
    let text = obj::format_obj(
        &obj::triangles_to_polygons(&cage.positions, &cage.triangles),
        "cagecast cage",
    );
    let report = json!({
        "skin": { "path": args.skin, "vertices": skin.positions().len(), "triangles": skin.triangles().len(),
                  "genus": skin.genus(), "diagonal": skin.diagonal() },
        "skeleton": { "path": args.skeleton, "joints": rig.len(), "cage_joints": cage_skeleton.len(),
                      "end_joints": args.end_joints },
        "density": { "d_c": options.cross_section, "d_b": options.bone_sections, "d_r": options.rings },
        "cage": { "vertices": cage.positions.len(), "triangles": cage.triangles.len() },
        "overshoot": { "rays_cast": cage.stats.rays_cast, "rays_replaced": cage.stats.rays_replaced,
                       "unresolved": cage.stats.unresolved, "rays_through_cavities": cage.stats.rays_through_cavities },
        "skin_to_cage": distances,
        "repair": repair,
        "envelope": envelope,
        "times_ms": { "read": read_ms, "cage": build_ms, "repair": repair_ms, "measure": measure_ms, "total": elapsed_ms(started) },
    });
    let report_text = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
    write_atomically(&args.output, text.as_bytes())
        .map_err(|e| format!("{}: {e}", args.output.display()))?;
    if let Some(path) = &args.report {
        write_atomically(path, report_text.as_bytes())
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    println!(
        "cage: {} vertices, {} triangles ({} rays replaced by the over-shooting fix, {} moved out of a cavity) -> {}",
        cage.positions.len(),
        cage.triangles.len(),
        cage.stats.rays_replaced,
        cage.stats.rays_through_cavities,
        args.output.display()
    );
    Ok(())
}

/// Distances from the skin's vertices to the cage surface, absolute and in % of the skin's diagonal.
pub fn skin_to_cage(skin: &Mesh, cage: &Cage) -> Result<serde_json::Value, String> {
    let bvh = TriangleBvh::new(&cage.positions, &cage.triangles).map_err(|e| e.to_string())?;
    let distances: Vec<f64> = skin
        .positions()
        .iter()
        .filter_map(|&p| bvh.closest_point(p))
        .map(|c| c.distance)
        .collect();
    let mean = distances.iter().sum::<f64>() / distances.len().max(1) as f64;
    let max = distances.iter().copied().fold(0.0, f64::max);
    let diagonal = skin.diagonal();
    Ok(
        json!({ "samples": "skin vertices", "mean": mean, "max": max,
               "mean_percent": 100.0 * mean / diagonal, "max_percent": 100.0 * max / diagonal }),
    )
}

/// A repair's report as JSON.
pub fn repair_json(r: &RepairReport, sphere: &SphereStats) -> serde_json::Value {
    let problems = |p: &cagecast::repair::Problems| json!({ "sphere_folds": p.sphere_folds, "intersecting_pairs": p.intersecting_pairs, "degenerate_faces": p.degenerate_faces });
    json!({ "before": problems(&r.before), "after": problems(&r.after),
            "sphere_area_excess_before": r.sphere_area_excess_before, "sphere_area_excess_after": r.sphere_area_excess_after,
            "labelled_vertices": r.labelled_vertices, "moved_vertices": r.moved_vertices, "moves": r.moves,
            "iterations": r.iterations, "energy_before": r.energy_before, "energy_after": r.energy_after,
            "seconds": r.seconds, "sphere_seconds": sphere.seconds,
            "sphere_smallest_relative_area": sphere.smallest_relative_area, "sphere_inverted_triangles": sphere.inverted_triangles })
}

pub fn elapsed_ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}
