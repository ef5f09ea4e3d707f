//! `cagecast retarget`: cages for a template and a target, the template skin and embedded
//! geometry mapped into the target, and the fit measured.

use crate::cage_command::{elapsed_ms, repair_json};
use crate::envelope_input::{
    cage_surface, edge_length_change, envelope_after_failed_cage, with_parts, CageSurface,
    EnvelopeMode, SurfaceInputs,
};
use crate::inputs;
use crate::output_files::{check_folder, check_outputs, write_all};
use crate::progress_display::{Display, Reporter};
use cagecast::cage::build_cage_for_rig;
use cagecast::error::Error;
use cagecast::io::gltf::write::ExtraMesh;
use cagecast::io::gltf::GltfCharacter;
use cagecast::io::obj::{self, PolygonMesh};
use cagecast::mesh::Mesh;
use cagecast::mvc::MvcError;
use cagecast::progress::Progress;
use cagecast::retarget::{retarget_mapped, skin_fit, Character, Retargeted};
use cagecast::skeleton::{CageSkeleton, Skeleton};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct RetargetArgs {
    /// OBJ file of the template character's skin (the muscles sit inside it; seams, extra
    /// parts and holes are prepared away unless --strict).
    #[arg(
        long = "template-skin",
        required_unless_present = "template",
        conflicts_with = "template"
    )]
    template_skin: Option<PathBuf>,
    /// Skeleton JSON of the template character's rest pose (joint positions and parents).
    #[arg(
        long = "template-skeleton",
        required_unless_present = "template",
        conflicts_with = "template"
    )]
    template_skeleton: Option<PathBuf>,
    /// The template as one glTF 2.0 file (.glb or .gltf); the mapped skin is then written as
    /// mapped_skin.glb.
    #[arg(long)]
    template: Option<PathBuf>,
    /// OBJ file of the target character's skin (the same kind of character, any proportions).
    #[arg(
        long = "target-skin",
        required_unless_present = "target",
        conflicts_with = "target"
    )]
    target_skin: Option<PathBuf>,
    /// Skeleton JSON of the target character's rest pose (any humanoid rig).
    #[arg(
        long = "target-skeleton",
        required_unless_present = "target",
        conflicts_with = "target"
    )]
    target_skeleton: Option<PathBuf>,
    /// The target as one glTF 2.0 file; the embedded geometry is then also written into
    /// target_with_embedded.glb, skinned to the nearest cage joint.
    #[arg(long)]
    target: Option<PathBuf>,
    /// With --template/--target: the mesh (or node) to read from each glTF file; default the
    /// skinned mesh with most vertices.
    #[arg(long)]
    mesh: Option<String>,
    /// Comma-separated end joints of the template; in the target the same names, or the
    /// target joints `--joint-map` maps them to; `auto` finds each rig's wrists, ankles and
    /// head from its names and structure.
    #[arg(long = "end-joints", default_value = inputs::AUTO_END_JOINTS)]
    end_joints: String,
    /// Comma-separated end joints of the target, when its rig names them differently.
    #[arg(long = "target-end-joints")]
    target_end_joints: Option<String>,
    /// JSON object {"template joint": "target joint"} that overrides the automatic match of
    /// body parts (and translates end joint names).
    #[arg(long = "joint-map")]
    joint_map: Option<PathBuf>,
    /// How chains are cut into cross-sections: `layout` (per canonical body segment, rigs may
    /// differ) or `per-bone` (the paper's scheme, same rig structure only).
    #[arg(long, default_value = "layout")]
    sections: String,
    /// Follow the hands and feet of both rigs to their tips (caps at the last finger joints and
    /// the toes, a palm per hand): the fit is then also measured over the whole skin.
    #[arg(long = "whole-body")]
    whole_body: bool,
    /// Cage densities d_c,d_b,d_r.
    #[arg(long, default_value = "8,8,4", allow_hyphen_values = true)]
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
    /// parameterization (directly in 3D on a skin of genus > 0, which has none). This is the
    /// default; the flag is kept for scripts that pass it.
    #[arg(long, conflicts_with = "no_repair")]
    repair: bool,
    /// Skip the cage repair: faster, but without it the max error is 2-35% of the diagonal.
    #[arg(long = "no-repair")]
    no_repair: bool,
    #[command(flatten)]
    outcome: crate::repair_outcome::RepairOutcomeArgs,
    /// Radius of the skin fit of the embedded geometry, as a fraction of the target's diagonal:
    /// points near the skin move with the mapped template skin's miss of the target skin, and
    /// those still outside the target skin within the radius are pulled to just under it.
    #[arg(long = "skin-fit", default_value_t = skin_fit::DEFAULT_RADIUS)]
    skin_fit: f64,
    /// Write the embedded geometry straight from the mean value mapping, without the skin fit.
    #[arg(long = "no-skin-fit", conflicts_with = "skin_fit")]
    no_skin_fit: bool,
    /// Refuse skins that need preparation (seams, extra parts, holes, ...) and joints outside
    /// the skin instead of preparing them.
    #[arg(long)]
    strict: bool,
    /// No progress on stderr.
    #[arg(long)]
    quiet: bool,
    /// Build each character's cage on the genus-0 envelope of its skin's parts: auto (when
    /// preparation cannot make one closed genus-0 skin, or no cage can be built on that
    /// character's skin itself; never with --strict), on, off. The template's real parts are
    /// then mapped through the cages as embedded geometry.
    #[arg(long, value_enum, default_value_t)]
    envelope: EnvelopeMode,
}

/// One character of a retarget as read, from OBJ + JSON or from glTF: its polygons and rig,
/// the files they came from, and the report's entry for it.
struct Side {
    polygons: PolygonMesh,
    skin_path: PathBuf,
    rig: cagecast::skeleton::Skeleton,
    rig_path: PathBuf,
    gltf: Option<GltfCharacter>,
    report: serde_json::Value,
}

fn read_side(
    skin: &Option<PathBuf>,
    skeleton: &Option<PathBuf>,
    character: &Option<PathBuf>,
    mesh: Option<&str>,
) -> Result<Side, inputs::Failure> {
    match (character, skin, skeleton) {
        (Some(path), _, _) => {
            let gltf = inputs::read_character(path, mesh)?;
            Ok(Side {
                rig: inputs::rig_of(&gltf, path)?,
                polygons: gltf.skin.clone(),
                skin_path: path.clone(),
                rig_path: path.clone(),
                report: json!({ "skin": path, "skeleton": path, "gltf": inputs::gltf_report(path, &gltf.info) }),
                gltf: Some(gltf),
            })
        }
        (None, Some(skin), Some(skeleton)) => Ok(Side {
            polygons: obj::read_obj(skin)?,
            skin_path: skin.clone(),
            rig: inputs::read_rig(skeleton)?,
            rig_path: skeleton.clone(),
            gltf: None,
            report: json!({ "skin": skin, "skeleton": skeleton }),
        }),
        _ => Err(
            "give the skin and skeleton of each character, or a glTF file"
                .to_string()
                .into(),
        ),
    }
}

/// What a side's cage surface is built from.
fn surface_inputs<'a>(side: &'a Side, ends: &'a [usize], strict: bool) -> SurfaceInputs<'a> {
    SurfaceInputs {
        polygons: &side.polygons,
        skin_path: &side.skin_path,
        rig: &side.rig,
        rig_path: &side.rig_path,
        ends,
        strict,
    }
}

/// After the retarget failed to build a cage: the first side (template, then target) on its
/// prepared skin whose cage does not build alone, and why. `None` when both are on envelopes
/// or each side's cage builds alone.
fn side_without_cage(
    sides: &[SurfaceInputs; 2],
    surfaces: &[CageSurface; 2],
    options: &cagecast::cage::CageOptions,
) -> Option<(usize, String)> {
    sides
        .iter()
        .zip(surfaces)
        .enumerate()
        .filter(|(_, (_, surface))| surface.prepared().is_some())
        .find_map(|(index, (input, surface))| {
            let built = build_cage_for_rig(
                surface.skin(),
                surface.rig(),
                input.ends,
                options,
                Progress::none(),
            );
            built.err().map(|problem| (index, problem.to_string()))
        })
}

/// The template's file and the embedded files, with how many points each adds, for naming a
/// point by its index in the retarget's input.
fn point_files<'a>(
    args: &'a RetargetArgs,
    template_skin: &Mesh,
    embedded: &[PolygonMesh],
) -> Vec<(&'a std::path::Path, usize)> {
    let template_path = args.template.as_ref().or(args.template_skin.as_ref());
    let mut files = vec![(
        template_path.map_or(std::path::Path::new("template"), |p| p.as_path()),
        template_skin.positions().len(),
    )];
    files.extend(
        args.embed
            .iter()
            .zip(embedded)
            .map(|(p, m)| (p.as_path(), m.positions.len())),
    );
    files
}

pub fn run(args: &RetargetArgs) -> Result<(), inputs::Failure> {
    let started = Instant::now();
    check_folder(&args.output)?;
    check_embed_names(&args.embed)?;
    check_outputs(&output_paths(args), &input_paths(args))?;
    let reporter = Reporter::new(Display::for_stderr(args.quiet));
    let stage = reporter.stage("retarget");
    let callback = |step: &str, fraction: f64| stage.report(step, fraction);
    let mut options = inputs::density(&args.density)?;
    options.sections = inputs::sections(&args.sections)?;
    let mesh = args.mesh.as_deref();
    let template_side = read_side(
        &args.template_skin,
        &args.template_skeleton,
        &args.template,
        mesh,
    )?;
    let target_side = read_side(&args.target_skin, &args.target_skeleton, &args.target, mesh)?;
    let template_polygons = &template_side.polygons;
    let template_ends = inputs::end_joints(
        &template_side.rig,
        &args.end_joints,
        &template_side.rig_path,
    )?;
    let joint_map = match &args.joint_map {
        Some(path) => read_joint_map(path, &template_side.rig, &target_side.rig)?,
        None => Vec::new(),
    };
    let target_ends = match &args.target_end_joints {
        Some(list) => inputs::end_joints(&target_side.rig, list, &target_side.rig_path)?,
        None if args.end_joints.trim() == inputs::AUTO_END_JOINTS => {
            inputs::end_joints(&target_side.rig, &args.end_joints, &target_side.rig_path)?
        }
        None => {
            let joints = translated_end_joints(
                &template_ends.joints,
                &joint_map,
                &target_side.rig,
                &template_side.rig,
            )?;
            inputs::EndJointsUsed {
                names: joints
                    .iter()
                    .map(|&j| target_side.rig.name(j).to_string())
                    .collect(),
                method: "given",
                extra_candidates: Vec::new(),
                region_joints: joints.clone(),
                joints,
                whole_body: false,
            }
        }
    };
    let template_ends = template_ends.for_body(&template_side.rig, args.whole_body);
    let target_ends = target_ends.for_body(&target_side.rig, args.whole_body);
    stage.report("read", 1.0);
    let sides = || {
        [
            surface_inputs(&template_side, &template_ends.joints, args.strict),
            surface_inputs(&target_side, &target_ends.joints, args.strict),
        ]
    };
    let [template_input, target_input] = sides();
    let mut surfaces = [
        cage_surface(&template_input, args.envelope)?,
        cage_surface(&target_input, args.envelope)?,
    ];
    stage.report("prepare", 1.0);
    let embedded: Vec<PolygonMesh> = args
        .embed
        .iter()
        .map(|p| obj::read_obj(p))
        .collect::<Result<_, _>>()?;
    let points: Vec<_> = embedded
        .iter()
        .flat_map(|m| m.positions.iter().copied())
        .collect();
    if let Some(index) = points.iter().position(|p| !p.is_finite()) {
        let files = point_files(args, surfaces[0].skin(), &embedded);
        return Err(format!(
            "{} has a non-finite coordinate (NaN or infinity)",
            inputs::describe_point(surfaces[0].skin().positions().len() + index, &files)
        )
        .into());
    }
    let read_ms = elapsed_ms(started);
    let repair = (!args.no_repair).then(|| args.outcome.options());
    let fit = (!args.no_skin_fit).then_some(args.skin_fit);
    let result = loop {
        let [template_prepared, target_prepared] = &surfaces;
        let template = Character {
            skin: template_prepared.skin(),
            rig: template_prepared.rig(),
            end_joints: &template_ends.joints,
            region_end_joints: &template_ends.region_joints,
        };
        let target = Character {
            skin: target_prepared.skin(),
            rig: target_prepared.rig(),
            end_joints: &target_ends.joints,
            region_end_joints: &target_ends.region_joints,
        };
        let attempt = retarget_mapped(
            template,
            target,
            &joint_map,
            &points,
            &options,
            repair.as_ref(),
            fit,
            Progress::new(&callback),
        );
        let without_cage = match &attempt {
            Err(Error::Cage(_)) => side_without_cage(&sides(), &surfaces, &options),
            _ => None,
        };
        match without_cage {
            // `--envelope auto`: that side's envelope instead, then the retarget again.
            Some((side, problem)) => {
                match envelope_after_failed_cage(&sides()[side], args.envelope, &problem) {
                    Some(envelope) => surfaces[side] = envelope?,
                    None => {
                        let path = sides()[side].skin_path.display().to_string();
                        return Err(format!("{path}: {problem}").into());
                    }
                }
            }
            None => {
                let files = point_files(args, surfaces[0].skin(), &embedded);
                break attempt.map_err(|e| in_users_terms(e, &files))?;
            }
        }
    };
    let [template_prepared, target_prepared] = surfaces;
    let target_rig = target_prepared.rig();
    for (which, cage, repair, rig) in [
        (
            "template cage",
            &result.template_cage,
            &result.template_repair,
            template_prepared.rig(),
        ),
        (
            "target cage",
            &result.target_cage,
            &result.target_repair,
            target_rig,
        ),
    ] {
        if let Some((report, sphere)) = repair {
            args.outcome
                .check(which, cage, report, sphere.is_some(), rig)?;
        }
    }
    let mapped_positions = match template_prepared.prepared() {
        Some(prepared) => skin_in_input_numbering(template_polygons, prepared, &result)?,
        None => parts_mapped(template_polygons, &result)?,
    };
    let template_parts = template_prepared
        .prepared()
        .is_none()
        .then(|| edge_length_change(template_polygons, &mapped_positions, target_prepared.skin()));
    let mapped_skin = match &template_side.gltf {
        Some(gltf) => (
            args.output.join("mapped_skin.glb"),
            gltf.with_positions_glb(&mapped_positions)
                .map_err(|e| e.to_string())?,
        ),
        None => (
            args.output.join("mapped_skin.obj"),
            with_positions(
                template_polygons,
                &mapped_positions,
                "template skin mapped into the target",
            )
            .into_bytes(),
        ),
    };
    let mut files = vec![
        (
            args.output.join("template_cage.obj"),
            cage_obj(&result.template_cage, "template cage").into_bytes(),
        ),
        (
            args.output.join("target_cage.obj"),
            cage_obj(&result.target_cage, "target cage").into_bytes(),
        ),
        mapped_skin,
    ];
    let mut parts = Vec::new();
    let mut offset = 0;
    for (path, mesh) in args.embed.iter().zip(&embedded) {
        let mapped = &result.mapped_embedded[offset..offset + mesh.positions.len()];
        offset += mesh.positions.len();
        let name = path.file_name().map(PathBuf::from).unwrap_or_default();
        files.push((
            args.output.join(name),
            with_positions(mesh, mapped, "mapped into the target by cagecast").into_bytes(),
        ));
        parts.extend(extra_meshes(path, mesh, mapped));
    }
    if let Some(gltf) = &target_side.gltf {
        let cage_skeleton =
            CageSkeleton::new(target_rig, &target_ends.joints).map_err(|e| e.to_string())?;
        let joints: Vec<usize> = (0..cage_skeleton.len())
            .map(|n| cage_skeleton.joint(n))
            .collect();
        files.push((
            args.output.join("target_with_embedded.glb"),
            gltf.with_extra_meshes_glb(&parts, &joints)
                .map_err(|e| e.to_string())?,
        ));
    }
    let mut report = report_json(
        args,
        (&template_side.report, &target_side.report),
        (&template_side.rig, &target_side.rig),
        &result,
        read_ms,
        elapsed_ms(started),
    );
    let preparation = |surface: &CageSurface, ends, cage: &cagecast::cage::Cage| {
        surface.prepared().map(|prepared| {
            let on_caps = prepared
                .skin
                .report
                .count_on_caps(&prepared.skin.mesh, cage.origins.iter().map(|o| o.face));
            inputs::preparation_json(prepared, ends, on_caps)
        })
    };
    report["preparation"] = serde_json::json!({
        "template": preparation(&template_prepared, &template_ends, &result.template_cage),
        "target": preparation(&target_prepared, &target_ends, &result.target_cage),
    });
    report["envelope"] = serde_json::json!({
        "template": with_parts(template_prepared.envelope_json(), template_parts.as_ref()),
        "target": target_prepared.envelope_json(),
    });
    if let Some(path) = &args.report {
        files.push((
            path.clone(),
            serde_json::to_string_pretty(&report)
                .map_err(|e| e.to_string())?
                .into_bytes(),
        ));
    }
    write_all(&files)?;
    stage.finish("done");
    template_prepared.print_summary(" (template)");
    target_prepared.print_summary(" (target)");
    if let Some(parts) = &template_parts {
        println!(
            "envelope (template): {} parts mapped as embedded geometry, {:.2}% of their vertices inside the target; largest change of an edge length {:.2}% (part with face {})",
            parts.parts, 100.0 * parts.inside_target, 100.0 * parts.largest_change, parts.face + 1
        );
    }
    print_summary(&result);
    println!("written to {}", args.output.display());
    Ok(())
}

/// The template's real parts (every vertex of its file) mapped through the cages built on
/// its envelope and the target's.
fn parts_mapped(polygons: &PolygonMesh, result: &Retargeted) -> Result<Vec<glam::DVec3>, String> {
    cagecast::mvc::map_points(
        &result.template_cage.positions,
        &result.template_cage.triangles,
        &result.target_cage.positions,
        &polygons.positions,
        Progress::none(),
    )
    .map_err(|e| format!("mapping the template's parts: {e}"))
}

/// The mapped template skin in the numbering of the template's own file: vertices of the
/// prepared skin from the mapped skin, the others (set-aside parts, welded seam copies that
/// became one) mapped through the same cages.
fn skin_in_input_numbering(
    polygons: &PolygonMesh,
    prepared: &cagecast::prepare::PreparedCharacter,
    result: &Retargeted,
) -> Result<Vec<glam::DVec3>, String> {
    let target = &prepared.skin.report.vertex_target;
    let others: Vec<usize> = (0..polygons.positions.len())
        .filter(|&v| target[v] == u32::MAX && polygons.positions[v].is_finite())
        .collect();
    let mut mapped: Vec<glam::DVec3> = (0..polygons.positions.len())
        .map(|v| match target[v] {
            u32::MAX => polygons.positions[v],
            t => result.mapped_skin[t as usize],
        })
        .collect();
    if !others.is_empty() {
        let points: Vec<glam::DVec3> = others.iter().map(|&v| polygons.positions[v]).collect();
        let moved = cagecast::mvc::map_points(
            &result.template_cage.positions,
            &result.template_cage.triangles,
            &result.target_cage.positions,
            &points,
            Progress::none(),
        )
        .map_err(|e| format!("mapping the template's set-aside parts: {e}"))?;
        others.iter().zip(moved).for_each(|(&v, p)| mapped[v] = p);
    }
    Ok(mapped)
}

/// The `--joint-map` file: `{"template joint": "target joint", ...}` as joint index pairs.
fn read_joint_map(
    path: &std::path::Path,
    template: &cagecast::skeleton::Skeleton,
    target: &cagecast::skeleton::Skeleton,
) -> Result<Vec<(usize, usize)>, String> {
    let file = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: {e}"))?;
    let map: serde_json::Map<String, serde_json::Value> = serde_json::from_str(&text)
        .map_err(|e| format!("{file}: not a JSON object of joint names: {e}"))?;
    map.iter()
        .map(|(from, to)| {
            let to = to.as_str().ok_or_else(|| {
                format!("{file}: the target joint for template joint '{from}' must be a name")
            })?;
            let from_joint = template
                .find(from)
                .ok_or_else(|| format!("{file}: '{from}' is not a joint of the template rig"))?;
            let to_joint = target
                .find(to)
                .ok_or_else(|| format!("{file}: '{to}' is not a joint of the target rig"))?;
            Ok((from_joint, to_joint))
        })
        .collect()
}

/// The target's end joints: each template end joint through the joint map, or by its name.
fn translated_end_joints(
    template_ends: &[usize],
    joint_map: &[(usize, usize)],
    target: &cagecast::skeleton::Skeleton,
    template: &cagecast::skeleton::Skeleton,
) -> Result<Vec<usize>, String> {
    template_ends
        .iter()
        .map(|&end| match joint_map.iter().find(|(from, _)| *from == end) {
            Some(&(_, to)) => Ok(to),
            None => target.find(template.name(end)).ok_or_else(|| {
                format!(
                    "end joint '{}' is not a joint of the target rig; give --target-end-joints or map it in --joint-map",
                    template.name(end)
                )
            }),
        })
        .collect()
}

fn check_embed_names(paths: &[PathBuf]) -> Result<(), String> {
    let mut names: Vec<_> = paths.iter().filter_map(|p| p.file_name()).collect();
    let count = names.len();
    names.sort();
    names.dedup();
    for reserved in CAGE_OUTPUTS {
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

/// A retarget error in the command's terms: points by file and OBJ vertex, and a cage
/// mismatch as the two rigs giving different cages (the user made no binding).
fn in_users_terms(error: Error, point_files: &[(&std::path::Path, usize)]) -> String {
    match error {
        Error::Mvc(MvcError::NonFinitePoint { index }) => format!(
            "{} has a non-finite coordinate (NaN or infinity)",
            inputs::describe_point(index, point_files)
        ),
        Error::Mvc(MvcError::WeightsUndefined { index }) => format!(
            "{}: mean value weights are undefined there (too far from the template cage)",
            inputs::describe_point(index, point_files)
        ),
        Error::Mvc(
            MvcError::CageVertexCountMismatch { expected, actual }
            | MvcError::CageTriangleCountMismatch { expected, actual },
        ) => format!(
            "the template and target cages differ ({expected} and {actual} elements): the two rigs give cage skeletons of different shape (a zero-length bone, a missing or extra joint on the paths to the end joints); check the target rig"
        ),
        Error::Mvc(MvcError::CageTriangleMismatch { index, .. }) => format!(
            "the template and target cages differ from cage triangle {} on: the two rigs give cage skeletons of different shape; check the target rig",
            index + 1
        ),
        other => other.to_string(),
    }
}

/// Names a retarget may write in its folder (an --embed file must not take one of them).
const CAGE_OUTPUTS: [&str; 5] = [
    "template_cage.obj",
    "target_cage.obj",
    "mapped_skin.obj",
    "mapped_skin.glb",
    "target_with_embedded.glb",
];

/// Every file the command writes: the three fixed outputs, one per `--embed`, the report.
fn output_paths(args: &RetargetArgs) -> Vec<PathBuf> {
    let embedded = args
        .embed
        .iter()
        .map(|p| args.output.join(p.file_name().unwrap_or_default()));
    let mapped_skin = if args.template.is_some() {
        "mapped_skin.glb"
    } else {
        "mapped_skin.obj"
    };
    let target_glb = args.target.is_some().then_some("target_with_embedded.glb");
    ["template_cage.obj", "target_cage.obj", mapped_skin]
        .into_iter()
        .chain(target_glb)
        .map(|name| args.output.join(name))
        .chain(embedded)
        .chain(args.report.clone())
        .collect()
}

fn input_paths(args: &RetargetArgs) -> Vec<PathBuf> {
    [
        &args.template_skin,
        &args.template_skeleton,
        &args.template,
        &args.target_skin,
        &args.target_skeleton,
        &args.target,
    ]
    .into_iter()
    .flatten()
    .chain(&args.embed)
    .cloned()
    .collect()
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

/// Each object of a mapped embedded file (the faces before its first object too) as a
/// triangle mesh of its own vertices, named `file/object`.
fn extra_meshes(
    path: &std::path::Path,
    mesh: &PolygonMesh,
    mapped: &[glam::DVec3],
) -> Vec<ExtraMesh> {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let first = mesh
        .objects
        .first()
        .map_or(mesh.face_counts.len(), |o| o.first_face);
    let mut ranges = vec![(stem.clone(), 0..first)];
    ranges.extend(mesh.objects.iter().map(|o| {
        (
            format!("{stem}/{}", o.name),
            o.first_face..o.first_face + o.face_count,
        )
    }));
    ranges
        .into_iter()
        .filter(|(_, faces)| !faces.is_empty())
        .map(|(name, faces)| {
            let triangles = mesh.fan_triangles(faces);
            let mut used: Vec<u32> = triangles.iter().flatten().copied().collect();
            used.sort_unstable();
            used.dedup();
            let local = |i: u32| used.binary_search(&i).map_or(0, |l| l as u32);
            ExtraMesh {
                name,
                positions: used.iter().map(|&i| mapped[i as usize]).collect(),
                triangles: triangles.iter().map(|t| t.map(local)).collect(),
                normals: !mesh.corner_normals.is_empty(),
            }
        })
        .collect()
}

fn stats_json(stats: &cagecast::metrics::DistanceStats, diagonal: f64) -> serde_json::Value {
    json!({ "mean": stats.mean, "rms": stats.rms, "max": stats.max, "variance": stats.variance, "samples": stats.count,
            "mean_percent": 100.0 * stats.mean / diagonal, "rms_percent": 100.0 * stats.rms / diagonal,
            "max_percent": 100.0 * stats.max / diagonal })
}

/// The Metro distances of the mapped template skin to the target and back over the whole skin
/// (hands, feet and head included), beside the paper's region.
fn whole_skin_json(r: &Retargeted) -> serde_json::Value {
    let (whole, d) = (&r.fit.whole_skin, r.fit.diagonal);
    json!({
        "region": "the whole skin",
        "mapped_to_target": stats_json(&whole.mapped_to_target, d),
        "target_to_mapped": stats_json(&whole.target_to_mapped, d),
    })
}

fn report_json(
    args: &RetargetArgs,
    (template, target): (&serde_json::Value, &serde_json::Value),
    rigs: (&Skeleton, &Skeleton),
    r: &Retargeted,
    read_ms: f64,
    total_ms: f64,
) -> serde_json::Value {
    let d = r.fit.diagonal;
    json!({
        "template": template,
        "target": merged(target, json!({ "diagonal": d })),
        "density": inputs::density(&args.density).ok().as_ref().map(inputs::density_json),
        "sections": args.sections,
        "part_match": r.part_match.iter().map(|m| json!({ "part": m.part.name(), "template_joints": m.template_joints,
                                                          "target_joints": m.target_joints })).collect::<Vec<_>>(),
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
        "fit_whole_skin": whole_skin_json(r),
        "skin_fit": r.skin_fit.map(|s| json!({ "radius": s.radius, "radius_fraction": s.radius / d, "moved_points": s.moved_points,
                                                "largest_move": s.largest_move, "largest_move_percent": 100.0 * s.largest_move / d })),
        "repair": { "template": r.template_repair.as_ref().map(|(rep, s)| repair_json(rep, s.as_ref(), &r.template_cage, rigs.0)),
                    "target": r.target_repair.as_ref().map(|(rep, s)| repair_json(rep, s.as_ref(), &r.target_cage, rigs.1)) },
        "times_ms": { "read": read_ms, "template_cage": 1e3 * r.timings.template_cage, "target_cage": 1e3 * r.timings.target_cage,
                      "repair": 1e3 * r.timings.repair, "map": 1e3 * r.timings.map, "skin_fit": 1e3 * r.timings.skin_fit, "measure": 1e3 * r.timings.measure, "total": total_ms },
    })
}

fn merged(a: &serde_json::Value, b: serde_json::Value) -> serde_json::Value {
    let mut out = a.clone();
    if let (Some(out), Some(b)) = (out.as_object_mut(), b.as_object()) {
        out.extend(b.clone());
    }
    out
}

fn print_summary(r: &Retargeted) {
    for (which, repair) in [
        (" (template)", &r.template_repair),
        (" (target)", &r.target_repair),
    ] {
        if let Some((report, sphere)) = repair {
            crate::cage_command::print_repair_outcome(which, report, sphere.as_ref(), true);
        }
    }
    let f = &r.fit;
    println!(
        "fit (torso, arms, legs): mapped->target mean {:.3}% max {:.3}% of the diagonal (identity {:.3}% / {:.3}%)",
        f.percent(f.mapped_to_target.mean),
        f.percent(f.mapped_to_target.max),
        f.percent(f.identity_to_target.mean),
        f.percent(f.identity_to_target.max)
    );
    println!(
        "fit (whole skin): mapped->target mean {:.3}% max {:.3}% of the diagonal",
        f.percent(f.whole_skin.mapped_to_target.mean),
        f.percent(f.whole_skin.mapped_to_target.max)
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
