//! `cagecast retarget`: cages for a template and a target, the template skin and embedded
//! geometry mapped into the target, and the fit measured.

use crate::cage_command::elapsed_ms;
use crate::inputs;
use cagecast::io::obj::{self, PolygonMesh};
use cagecast::io::write_atomically;
use cagecast::progress::Progress;
use cagecast::repair::RepairOptions;
use cagecast::retarget::{retarget, skin_fit, Character, Retargeted};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct RetargetArgs {
    /// OBJ file of the template character's skin (a closed surface; the muscles sit inside it).
    #[arg(long = "template-skin")]
    template_skin: PathBuf,
    /// Skeleton JSON of the template character's rest pose (joint positions and parents).
    #[arg(long = "template-skeleton")]
    template_skeleton: PathBuf,
    /// OBJ file of the target character's skin (the same kind of character, any proportions).
    #[arg(long = "target-skin")]
    target_skin: PathBuf,
    /// Skeleton JSON of the target character's rest pose (the same joint names as the template).
    #[arg(long = "target-skeleton")]
    target_skeleton: PathBuf,
    /// Comma-separated end joints (the same names in both rigs).
    #[arg(long = "end-joints")]
    end_joints: String,
    /// Cage densities d_c,d_b,d_r.
    #[arg(long, default_value = "8,8,4")]
    density: String,
    /// OBJ files of geometry inside the template (muscles); each is written mapped under its own name. Repeatable.
    #[arg(long)]
    embed: Vec<PathBuf>,
    /// Output folder.
    #[arg(short = 'o', long = "output")]
    output: PathBuf,
    /// Optional JSON report: fit figures and timings.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Repair both cages' folds and self-intersections on the skins' spherical
    /// parameterization. This is the default; the flag is kept for scripts that pass it.
    #[arg(long, conflicts_with = "no_repair")]
    repair: bool,
    /// Skip the cage repair: faster, but without it the max error is 2-35% of the diagonal.
    #[arg(long = "no-repair")]
    no_repair: bool,
    /// Radius of the skin fit of the embedded geometry, as a fraction of the target's diagonal:
    /// points near the skin move with the mapped template skin's miss of the target skin.
    #[arg(long = "skin-fit", default_value_t = skin_fit::DEFAULT_RADIUS)]
    skin_fit: f64,
    /// Write the embedded geometry straight from the mean value mapping, without the skin fit.
    #[arg(long = "no-skin-fit", conflicts_with = "skin_fit")]
    no_skin_fit: bool,
}

pub fn run(args: &RetargetArgs) -> Result<(), String> {
    let started = Instant::now();
    let options = inputs::density(&args.density)?;
    let template_polygons = obj::read_obj(&args.template_skin)?;
    let template_skin = inputs::skin_from_polygons(&template_polygons, &args.template_skin)?;
    let template_rig = inputs::read_rig(&args.template_skeleton)?;
    let target_skin = inputs::read_skin(&args.target_skin)?;
    let target_rig = inputs::read_rig(&args.target_skeleton)?;
    let template_ends = inputs::end_joints(&template_rig, &args.end_joints)?;
    let target_ends = inputs::end_joints(&target_rig, &args.end_joints)?;
    let embedded: Vec<PolygonMesh> = args
        .embed
        .iter()
        .map(|p| obj::read_obj(p))
        .collect::<Result<_, _>>()?;
    check_embed_names(&args.embed)?;
    let points: Vec<_> = embedded
        .iter()
        .flat_map(|m| m.positions.iter().copied())
        .collect();
    let read_ms = elapsed_ms(started);
    let template = Character {
        skin: &template_skin,
        rig: &template_rig,
        end_joints: &template_ends,
    };
    let target = Character {
        skin: &target_skin,
        rig: &target_rig,
        end_joints: &target_ends,
    };
    let repair = (!args.no_repair).then(RepairOptions::default);
    let fit = (!args.no_skin_fit).then_some(args.skin_fit);
    let result = retarget(
        template,
        target,
        &points,
        &options,
        repair.as_ref(),
        fit,
        Progress::none(),
    )
    .map_err(|e| e.to_string())?;
    let mut files = vec![
        (
            args.output.join("template_cage.obj"),
            cage_obj(&result.template_cage, "template cage"),
        ),
        (
            args.output.join("target_cage.obj"),
            cage_obj(&result.target_cage, "target cage"),
        ),
        (
            args.output.join("mapped_skin.obj"),
            with_positions(
                &template_polygons,
                &result.mapped_skin,
                "template skin mapped into the target",
            ),
        ),
    ];
    let mut offset = 0;
    for (path, mesh) in args.embed.iter().zip(&embedded) {
        let mapped = &result.mapped_embedded[offset..offset + mesh.positions.len()];
        offset += mesh.positions.len();
        let name = path.file_name().map(PathBuf::from).unwrap_or_default();
        files.push((
            args.output.join(name),
            with_positions(mesh, mapped, "mapped into the target by cagecast"),
        ));
    }
    let report = report_json(args, &result, read_ms, elapsed_ms(started));
    if let Some(path) = &args.report {
        files.push((
            path.clone(),
            serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?,
        ));
    }
    std::fs::create_dir_all(&args.output).map_err(|e| format!("{}: {e}", args.output.display()))?;
    write_all(&files)?;
    print_summary(&result);
    println!("written to {}", args.output.display());
    Ok(())
}

fn check_embed_names(paths: &[PathBuf]) -> Result<(), String> {
    let mut names: Vec<_> = paths.iter().filter_map(|p| p.file_name()).collect();
    let count = names.len();
    names.sort();
    names.dedup();
    for reserved in ["template_cage.obj", "target_cage.obj", "mapped_skin.obj"] {
        if names.iter().any(|n| *n == reserved) {
            return Err(format!(
                "--embed file name {reserved} would overwrite a retarget output; rename it"
            ));
        }
    }
    if names.len() != count {
        return Err(
            "two --embed files have the same name; their outputs would overwrite each other".into(),
        );
    }
    Ok(())
}

/// Writes every file atomically; on a failure removes the ones already written.
pub fn write_all(files: &[(PathBuf, String)]) -> Result<(), String> {
    for (done, (path, text)) in files.iter().enumerate() {
        if let Err(e) = write_atomically(path, text.as_bytes()) {
            files[..done].iter().for_each(|(p, _)| {
                let _ = std::fs::remove_file(p);
            });
            return Err(format!("{}: {e}", path.display()));
        }
    }
    Ok(())
}

pub fn cage_obj(cage: &cagecast::cage::Cage, header: &str) -> String {
    obj::format_obj(
        &obj::triangles_to_polygons(&cage.positions, &cage.triangles),
        &format!("cagecast {header}"),
    )
}

/// The same faces and objects with new positions.
pub fn with_positions(mesh: &PolygonMesh, positions: &[glam::DVec3], header: &str) -> String {
    let moved = PolygonMesh {
        positions: positions.to_vec(),
        ..mesh.clone()
    };
    obj::format_obj(&moved, header)
}

fn stats_json(stats: &cagecast::metrics::DistanceStats, diagonal: f64) -> serde_json::Value {
    json!({ "mean": stats.mean, "rms": stats.rms, "max": stats.max, "variance": stats.variance, "samples": stats.count,
            "mean_percent": 100.0 * stats.mean / diagonal, "rms_percent": 100.0 * stats.rms / diagonal,
            "max_percent": 100.0 * stats.max / diagonal })
}

fn report_json(
    args: &RetargetArgs,
    r: &Retargeted,
    read_ms: f64,
    total_ms: f64,
) -> serde_json::Value {
    let d = r.fit.diagonal;
    json!({
        "template": { "skin": args.template_skin, "skeleton": args.template_skeleton },
        "target": { "skin": args.target_skin, "skeleton": args.target_skeleton, "diagonal": d },
        "density": args.density,
        "cage": { "vertices": r.template_cage.positions.len(), "triangles": r.template_cage.triangles.len(),
                  "template_rays_replaced": r.template_cage.stats.rays_replaced,
                  "target_rays_replaced": r.target_cage.stats.rays_replaced },
        "fit": {
            "region": "torso, arms and legs (skin points whose nearest bone is not beyond an end joint)",
            "mapped_to_target": stats_json(&r.fit.mapped_to_target, d),
            "target_to_mapped": stats_json(&r.fit.target_to_mapped, d),
            "identity_to_target": stats_json(&r.fit.identity_to_target, d),
            "ground_truth": r.fit.ground_truth.map(|s| stats_json(&s, d)),
            "identity_ground_truth": r.fit.identity_ground_truth.map(|s| stats_json(&s, d)),
            "embedded_inside_target": r.embedded_inside,
            "embedded_inside_target_mapped": r.embedded_inside_mapped,
            "embedded_inside_template": r.embedded_inside_template,
        },
        "skin_fit": r.skin_fit.map(|s| json!({ "radius": s.radius, "radius_fraction": s.radius / d, "moved_points": s.moved_points,
                                                "largest_move": s.largest_move, "largest_move_percent": 100.0 * s.largest_move / d })),
        "repair": { "template": r.template_repair.map(|(rep, s)| crate::cage_command::repair_json(&rep, &s)),
                    "target": r.target_repair.map(|(rep, s)| crate::cage_command::repair_json(&rep, &s)) },
        "times_ms": { "read": read_ms, "template_cage": 1e3 * r.timings.template_cage, "target_cage": 1e3 * r.timings.target_cage,
                      "repair": 1e3 * r.timings.repair, "map": 1e3 * r.timings.map, "skin_fit": 1e3 * r.timings.skin_fit, "measure": 1e3 * r.timings.measure, "total": total_ms },
    })
}

fn print_summary(r: &Retargeted) {
    let f = &r.fit;
    println!(
        "fit (torso, arms, legs): mapped->target mean {:.3}% max {:.3}% of the diagonal (identity {:.3}% / {:.3}%)",
        f.percent(f.mapped_to_target.mean),
        f.percent(f.mapped_to_target.max),
        f.percent(f.identity_to_target.mean),
        f.percent(f.identity_to_target.max)
    );
    if let (Some(inside), Some(mapped)) = (r.embedded_inside, r.embedded_inside_mapped) {
        match r.skin_fit {
            Some(fit) => println!(
                "embedded vertices inside the target skin: {:.2}% after the skin fit (largest move {:.3}% of the diagonal), {:.2}% as mapped",
                100.0 * inside,
                f.percent(fit.largest_move),
                100.0 * mapped
            ),
            None => println!("embedded vertices inside the target skin: {:.2}%", 100.0 * inside),
        }
    }
}
