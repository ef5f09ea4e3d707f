//! `cagecast cage`: build one character's cage.

use crate::envelope_input::{
    cage_surface, envelope_after_failed_cage, CageSurface, EnvelopeMode, SurfaceInputs,
};
use crate::inputs;
use crate::output_files::{check_outputs, write_all};
use crate::progress_display::{Display, Reporter};
use crate::repair_outcome::{RepairOutcomeArgs, WHY_NO_SPHERE_MAP};
use cagecast::cage::{build_cage_for_rig, Cage};
use cagecast::io::obj::{self, PolygonMesh};
use cagecast::mesh::Mesh;
use cagecast::progress::Progress;
use cagecast::raycast::TriangleBvh;
use cagecast::repair::{face_joints, repair_on_skin, RepairReport, SphereStats};
use cagecast::skeleton::Skeleton;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct CageArgs {
    /// The character's skin (OBJ). Seams, extra parts, holes, non-manifold edges and flipped
    /// faces are prepared away (see the report's "preparation"), unless --strict.
    #[arg(
        long,
        required_unless_present = "character",
        conflicts_with = "character"
    )]
    skin: Option<PathBuf>,
    /// The character's rest skeleton (skeleton/v1 JSON).
    #[arg(
        long,
        required_unless_present = "character",
        conflicts_with = "character"
    )]
    skeleton: Option<PathBuf>,
    /// The character as one glTF 2.0 file (.glb or .gltf): skinned mesh and skeleton.
    #[arg(long)]
    character: Option<PathBuf>,
    /// With --character: the mesh (or node) to read; default the skinned mesh with most vertices.
    #[arg(long, requires = "character")]
    mesh: Option<String>,
    /// Comma-separated end joints where the cage is capped, e.g. hand_l,hand_r,foot_l,foot_r,head;
    /// `auto` finds the wrists, ankles and head from the rig's names and structure.
    #[arg(long = "end-joints", default_value = inputs::AUTO_END_JOINTS)]
    end_joints: String,
    /// Follow the hands and feet to their tips: caps at the last finger joints and the toes,
    /// each hand a palm from the wrist to the knuckles with the fingers branching from it
    /// (the head keeps its end joint).
    #[arg(long = "whole-body")]
    whole_body: bool,
    /// Cage densities d_c,d_b,d_r.
    #[arg(long, default_value = "8,8,4", allow_hyphen_values = true)]
    density: String,
    /// How chains are cut into cross-sections: `layout` (per canonical body segment) or
    /// `per-bone` (the paper's scheme).
    #[arg(long, default_value = "layout")]
    sections: String,
    /// Output cage OBJ.
    #[arg(short = 'o', long = "output")]
    output: PathBuf,
    /// Optional JSON report: counts, per-stage times, skin-to-cage distances, over-shooting fixes.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Repair the cage's folds and self-intersections on the skin's spherical parameterization
    /// (directly in 3D on a skin of genus > 0, which has none).
    #[arg(long)]
    repair: bool,
    /// Build the cage on the genus-0 envelope of the skin's parts: auto (when the skin is
    /// not one closed genus-0 surface), on, off.
    #[arg(long, value_enum, default_value_t)]
    envelope: EnvelopeMode,
    /// Refuse a skin that is not closed, welded, one piece and consistently oriented, and a
    /// joint outside it, instead of preparing them.
    #[arg(long)]
    strict: bool,
    /// No progress on stderr.
    #[arg(long)]
    quiet: bool,
    #[command(flatten)]
    outcome: RepairOutcomeArgs,
}

pub fn run(args: &CageArgs) -> Result<(), inputs::Failure> {
    let started = Instant::now();
    let outputs: Vec<PathBuf> = std::iter::once(args.output.clone())
        .chain(args.report.clone())
        .collect();
    let inputs: Vec<PathBuf> = [&args.skin, &args.skeleton, &args.character]
        .into_iter()
        .flatten()
        .cloned()
        .collect();
    check_outputs(&outputs, &inputs)?;
    let reporter = Reporter::new(Display::for_stderr(args.quiet));
    let stage = reporter.stage("cage");
    let callback = |step: &str, fraction: f64| stage.report(step, fraction);
    let progress = Progress::new(&callback);
    let mut options = inputs::density(&args.density)?;
    options.sections = inputs::sections(&args.sections)?;
    let read = read_inputs(args)?;
    let (polygons, rig) = (&read.polygons, &read.rig);
    let ends =
        inputs::end_joints(rig, &args.end_joints, &read.rig_path)?.for_body(rig, args.whole_body);
    stage.report("read", 1.0);
    let read_ms = elapsed_ms(started);
    let prepare_started = Instant::now();
    let surface_inputs = SurfaceInputs {
        polygons,
        skin_path: &read.skin_path,
        rig,
        rig_path: &read.rig_path,
        ends: &ends.joints,
        strict: args.strict,
    };
    let surface = cage_surface(&surface_inputs, args.envelope)?;
    stage.report("prepare", 1.0);
    let prepare_ms = elapsed_ms(prepare_started);
    let build_started = Instant::now();
    let build = |surface: &CageSurface| {
        build_cage_for_rig(
            surface.skin(),
            surface.rig(),
            &ends.joints,
            &options,
            progress,
        )
        .map_err(|e| e.to_string())
    };
    let (surface, (cage_skeleton, cage)) = match build(&surface) {
        Err(problem) if surface.prepared().is_some() => {
            match envelope_after_failed_cage(&surface_inputs, args.envelope, &problem) {
                Some(envelope) => {
                    let envelope = envelope?;
                    let built = build(&envelope)?;
                    (envelope, built)
                }
                None => return Err(problem.into()),
            }
        }
        built => (surface, built?),
    };
    let (skin, rig) = (surface.skin(), surface.rig());
    let build_ms = elapsed_ms(build_started);
    let preparation = surface.prepared().map(|prepared| {
        let rays_on_caps = prepared
            .skin
            .report
            .count_on_caps(skin, cage.origins.iter().map(|o| o.face));
        inputs::preparation_json(prepared, &ends, rays_on_caps)
    });
    let repair_started = Instant::now();
    let (cage, repair) = if args.repair {
        let (repaired, report, sphere) =
            repair_on_skin(skin, &cage, &args.outcome.options(), progress)
                .map_err(|e| e.to_string())?;
        args.outcome
            .check("cage", &repaired, &report, sphere.is_some(), rig)?;
        (repaired, Some((report, sphere)))
    } else {
        (cage, None)
    };
    let repair_ms = elapsed_ms(repair_started);
    let measure_started = Instant::now();
    let distances = skin_to_cage(skin, &cage)?;
    stage.report("measure", 1.0);
    let measure_ms = elapsed_ms(measure_started);
    let text = obj::format_obj(
        &obj::triangles_to_polygons(&cage.positions, &cage.triangles),
        "cagecast cage",
    );
    let report = json!({
        "skin": { "path": args.skin.as_ref().or(args.character.as_ref()), "vertices": skin.positions().len(), "triangles": skin.triangles().len(),
                  "genus": skin.genus(), "diagonal": skin.diagonal() },
        "gltf": read.gltf,
        "skeleton": { "path": read.rig_path, "joints": rig.len(), "cage_joints": cage_skeleton.len(),
                      "end_joints": ends.names.join(","), "whole_body": args.whole_body },
        "preparation": preparation,
        "density": inputs::density_json(&options),
        "cage": { "vertices": cage.positions.len(), "triangles": cage.triangles.len() },
        "overshoot": { "rays_cast": cage.stats.rays_cast, "rays_replaced": cage.stats.rays_replaced,
                       "unresolved": cage.stats.unresolved, "rays_through_cavities": cage.stats.rays_through_cavities },
        "skin_to_cage": distances,
        "repair": repair.as_ref().map(|(r, sphere)| repair_json(r, sphere.as_ref(), &cage, rig)),
        "envelope": surface.envelope_json(),
        "times_ms": { "read": read_ms, "prepare": prepare_ms, "cage": build_ms, "repair": repair_ms, "measure": measure_ms, "total": elapsed_ms(started) },
    });
    let report_text = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
    let mut files = vec![(args.output.clone(), text)];
    if let Some(path) = &args.report {
        files.push((path.clone(), report_text));
    }
    write_all(&files)?;
    stage.finish(&format!("{} cage vertices", cage.positions.len()));
    surface.print_summary("");
    println!(
        "cage: {} vertices, {} triangles ({} rays replaced by the over-shooting fix, {} moved out of a cavity) -> {}",
        cage.positions.len(),
        cage.triangles.len(),
        cage.stats.rays_replaced,
        cage.stats.rays_through_cavities,
        args.output.display()
    );
    if let Some((report, sphere)) = &repair {
        print_repair_outcome("", report, sphere.as_ref(), false);
    }
    Ok(())
}

/// What `cage` read: the skin's polygons and the rig, the files they came from, and the
/// report's `gltf` entry when they came from one glTF file.
struct Inputs {
    polygons: PolygonMesh,
    skin_path: PathBuf,
    rig: cagecast::skeleton::Skeleton,
    rig_path: PathBuf,
    gltf: Option<serde_json::Value>,
}

fn read_inputs(args: &CageArgs) -> Result<Inputs, inputs::Failure> {
    match (&args.character, &args.skin, &args.skeleton) {
        (Some(path), _, _) => {
            let character = inputs::read_character(path, args.mesh.as_deref())?;
            let rig = inputs::rig_of(&character, path)?;
            Ok(Inputs {
                gltf: Some(inputs::gltf_report(path, &character.info)),
                polygons: character.skin,
                skin_path: path.clone(),
                rig,
                rig_path: path.clone(),
            })
        }
        (None, Some(skin), Some(skeleton)) => Ok(Inputs {
            polygons: obj::read_obj(skin)?,
            skin_path: skin.clone(),
            rig: inputs::read_rig(skeleton)?,
            rig_path: skeleton.clone(),
            gltf: None,
        }),
        _ => Err("give --skin and --skeleton, or --character"
            .to_string()
            .into()),
    }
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

/// The repair's outcome in one line, `repair{which}: ...` (`which` is "" or " (target)"): the
/// intersecting face pairs and the folds before and after, and its time (`together`: the time
/// of the cages repaired together). Without a sphere map
/// (`sphere` is `None`) it says the repair worked in 3D only and why, and the folds are the
/// faces turned against the skin. A complete repair that left folds says so: no faces meet, so
/// the cage is usable, but it is not clean.
pub fn print_repair_outcome(
    which: &str,
    r: &RepairReport,
    sphere: Option<&SphereStats>,
    together: bool,
) {
    let (how, folds, why) = match sphere {
        Some(_) => (
            String::new(),
            "sphere folds",
            "patches overlap others on the skin's sphere map",
        ),
        None => (
            format!(" in 3D only, {WHY_NO_SPHERE_MAP}:"),
            "faces turned against the skin",
            "turn against the skin under them",
        ),
    };
    let n = r.after.sphere_folds;
    let left = if r.is_clean() || !r.is_complete() {
        String::new()
    } else {
        let faces = if n == 1 { "face's" } else { "faces'" };
        format!(": usable (no faces meet), not clean ({n} {faces} {why})")
    };
    let shared = if together {
        " (both cages together)"
    } else {
        ""
    };
    println!(
        "repair{which}:{how} {} -> {} intersecting face pairs, {} -> {n} {folds} in {:.2} s{shared}{left}",
        r.before.intersecting_pairs, r.after.intersecting_pairs, r.before.sphere_folds, r.seconds
    );
}

/// A repair's report as JSON. `sphere` is `None` for a skin of genus > 0, whose cage was
/// repaired in 3D only: `sphere_map` is then false and the sphere map's figures are null.
/// `folded_faces` names the folds left on the repaired `cage` (1-based faces of its OBJ, the
/// `rig`'s joints of their corners), so a cage that is usable but not clean says where.
pub fn repair_json(
    r: &RepairReport,
    sphere: Option<&SphereStats>,
    cage: &Cage,
    rig: &Skeleton,
) -> serde_json::Value {
    let folded_faces: Vec<serde_json::Value> = (r.folded_faces.iter())
        .map(|&f| {
            let joints: Vec<&str> = (face_joints(cage, f).into_iter())
                .map(|j| rig.name(j))
                .collect();
            json!({ "face": f + 1, "joints": joints })
        })
        .collect();
    let problems = |p: &cagecast::repair::Problems| json!({ "sphere_folds": p.sphere_folds, "intersecting_pairs": p.intersecting_pairs, "degenerate_faces": p.degenerate_faces });
    json!({ "before": problems(&r.before), "after": problems(&r.after),
            "sphere_area_excess_before": r.sphere_area_excess_before, "sphere_area_excess_after": r.sphere_area_excess_after,
            "labelled_vertices": r.labelled_vertices, "moved_vertices": r.moved_vertices, "moves": r.moves,
            "iterations": r.iterations, "complete": r.is_complete(), "clean": r.is_clean(), "folded_faces": folded_faces, "energy_before": r.energy_before, "energy_after": r.energy_after,
            "seconds": r.seconds, "sphere_map": sphere.is_some(), "sphere_seconds": sphere.map(|s| s.seconds),
            "sphere_smallest_relative_area": sphere.map(|s| s.smallest_relative_area),
            "sphere_inverted_triangles": sphere.map(|s| s.inverted_triangles) })
}

pub fn elapsed_ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}
