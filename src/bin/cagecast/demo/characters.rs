//! The demo's main run: the template's skin and muscle pack retargeted into each other
//! character, the files `cagecast retarget` writes, per-vertex fit distances for the heat
//! maps, and the tables of cages and fit figures.

use super::stages::Stage;
use super::subjects::{Muscles, Subject};
use super::table::{figure, Table};
use crate::retarget_command::{cage_obj, with_positions, write_all};
use cagecast::cage::{Cage, CageOptions};
use cagecast::repair::{repair_on_skin, RepairOptions, RepairReport, SphereStats};
use cagecast::mesh::Mesh;
use cagecast::metrics::DistanceStats;
use cagecast::progress::Progress;
use cagecast::retarget::{build_character_cage, repair_pair, retarget_with_cages, BuiltCage, Retargeted};
use glam::DVec3;
use rayon::prelude::*;
use std::path::Path;
use std::time::Instant;

/// A character's cage as built and after the repair.
pub struct Cages {
    pub raw: Cage,
    pub repaired: BuiltCage,
}

/// Builds `subject`'s cage with `options` and repairs it on its skin's spherical
/// parameterization, reporting the steps to `stage`.
pub fn build_and_repair(subject: &Subject, options: &CageOptions, repair: &RepairOptions, stage: &Stage) -> Result<Cages, String> {
    let callback = |step: &str, fraction: f64| stage.report(step, fraction);
    let progress = Progress::new(&callback);
    let started = Instant::now();
    let raw = build_character_cage(subject.character(), options, progress).map_err(|e| format!("{}: {e}", subject.name))?;
    let (cage, report, sphere) =
        repair_on_skin(&subject.skin, &raw.cage, repair, progress).map_err(|e| format!("{}: repair: {e}", subject.name))?;
    let repaired = BuiltCage { cage, repair: Some((report, sphere)), seconds: started.elapsed().as_secs_f64() };
    Ok(Cages { raw: raw.cage, repaired })
}

/// One retargeted character.
pub struct CharacterRun {
    pub name: String,
    /// Its cage before the repair (`result.target_cage` is the repaired one).
    pub raw_cage: Cage,
    pub result: Retargeted,
    /// Per vertex of the mapped template skin: its distance to the target skin's surface.
    pub vertex_distances: Vec<f64>,
    /// Wall-clock seconds of the retarget, the files and the distances (the cages are built
    /// before: see `result.timings.target_cage`).
    pub seconds: f64,
}

/// Retargets `template`'s skin and `muscles` into `target`: the two cages as built are
/// repaired together (so they keep corresponding; each character's own repair in `Cages` is
/// for the cage table and pictures), then the template skin and muscles are mapped; writes `<output>/<target>/{template_cage,target_cage,mapped_skin}.obj` and the
/// mapped muscles, and measures each mapped skin vertex's distance to the target skin.
pub fn retarget_character(
    (template, template_cages): (&Subject, &Cages),
    (target, target_cages): (&Subject, Cages),
    muscles: &Muscles,
    repair: &RepairOptions,
    output: &Path,
    stage: &Stage,
) -> Result<CharacterRun, String> {
    let started = Instant::now();
    let callback = |step: &str, fraction: f64| stage.report(step, fraction);
    let progress = Progress::new(&callback);
    let (template_cage, target_cage) =
        repair_pair(template.character(), &template_cages.raw, target.character(), &target_cages.raw, repair, progress)
            .map_err(|e| format!("{}: repair: {e}", target.name))?;
    let result = retarget_with_cages(template.character(), template_cage, target.character(), target_cage, &muscles.mesh.positions, progress)
        .map_err(|e| format!("{}: {e}", target.name))?;
    let folder = output.join(&target.name);
    std::fs::create_dir_all(&folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    write_all(&[
        (folder.join("template_cage.obj"), cage_obj(&result.template_cage, "template cage, repaired")),
        (folder.join("target_cage.obj"), cage_obj(&result.target_cage, &format!("cage of {}, repaired", target.name))),
        (folder.join("mapped_skin.obj"), with_positions(&template.polygons, &result.mapped_skin, "template skin mapped into the target")),
        (folder.join(Muscles::FILE), with_positions(&muscles.mesh, &result.mapped_embedded, "mapped into the target by cagecast")),
    ])?;
    stage.report("closest points", 0.0);
    let vertex_distances = distances_to_surface(&result.mapped_skin, &target.skin);
    stage.report("closest points", 1.0);
    Ok(CharacterRun {
        name: target.name.clone(),
        raw_cage: target_cages.raw,
        result,
        vertex_distances,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// Distance from each point to the closest point of `surface` (in parallel, in point order).
pub fn distances_to_surface(points: &[DVec3], surface: &Mesh) -> Vec<f64> {
    let bvh = surface.bvh();
    points.par_iter().map(|&p| bvh.closest_point(p).map_or(f64::NAN, |c| c.distance)).collect()
}

/// Vertex and face counts of every cage, how many rays the over-shooting fix replaced, what
/// the repair found and left, and what it all took.
pub fn cage_table(template: &Subject, template_cages: &Cages, runs: &[CharacterRun]) -> Table {
    let mut table = Table::new(
        "Cages: construction and repair",
        &[
            "character", "skin v", "cage v", "cage t", "rays replaced", "folds", "pairs", "moved v", "sphere s", "repair s", "total s",
        ],
    );
    let row = |name: &str, skin_vertices: usize, built: (&Cage, Option<&(RepairReport, SphereStats)>, f64)| {
        let (cage, repair, seconds) = built;
        let mut cells = vec![
            name.to_string(),
            skin_vertices.to_string(),
            cage.positions.len().to_string(),
            cage.triangles.len().to_string(),
            cage.stats.rays_replaced.to_string(),
        ];
        cells.extend(match repair {
            Some((r, sphere)) => vec![
                format!("{} -> {}", r.before.sphere_folds, r.after.sphere_folds),
                format!("{} -> {}", r.before.intersecting_pairs, r.after.intersecting_pairs),
                r.moved_vertices.to_string(),
                figure(Some(sphere.seconds), 2),
                figure(Some(r.seconds), 2),
            ],
            None => vec!["-".to_string(); 5],
        });
        cells.push(figure(Some(seconds), 2));
        cells
    };
    let t = &template_cages.repaired;
    table.push(row(&template.name, template.skin.positions().len(), (&t.cage, t.repair.as_ref(), t.seconds)));
    for run in runs {
        let r = &run.result;
        table.push(row(&run.name, r.mapped_skin.len(), (&r.target_cage, r.target_repair.as_ref(), r.timings.target_cage)));
    }
    table.note("rays replaced: cage vertices whose ray the over-shooting fix (paper section 4) replaced by a deflected one.");
    table.note("folds: cage faces whose patch on the skin's spherical parameterization is inverted; pairs: pairs of cage faces that intersect in 3D; before -> after the repair (paper section 4, Table 1).");
    table.note("moved v: cage vertices the repair moved along the skin; total s: cage, sphere map and repair.");
    table
}

/// The fit of each mapped template skin to its target, in % of the target's diagonal.
pub fn fit_table(runs: &[CharacterRun]) -> Table {
    let mut table = Table::new(
        "Fit of the mapped template skin (torso, arms, legs), % of the target's bounding-box diagonal",
        &[
            "character", "cage v", "mean %", "max %", "identity mean %", "identity max %", "truth mean %", "inside %", "cage s", "map s",
            "measure s", "total s",
        ],
    );
    for run in runs {
        let (r, f) = (&run.result, &run.result.fit);
        let percent = |stats: &DistanceStats, value: fn(&DistanceStats) -> f64| figure(Some(f.percent(value(stats))), 3);
        table.push(vec![
            run.name.clone(),
            r.target_cage.positions.len().to_string(),
            percent(&f.mapped_to_target, |s| s.mean),
            percent(&f.mapped_to_target, |s| s.max),
            percent(&f.identity_to_target, |s| s.mean),
            percent(&f.identity_to_target, |s| s.max),
            figure(f.ground_truth.map(|s| f.percent(s.mean)), 3),
            figure(r.embedded_inside.map(|share| 100.0 * share), 2),
            figure(Some(r.timings.target_cage), 2),
            figure(Some(r.timings.map), 2),
            figure(Some(r.timings.measure), 2),
            figure(Some(run.seconds), 2),
        ]);
    }
    table.note("mean %, max %: Metro distance (200k samples) from the mapped template skin to the target skin.");
    table.note("identity: the same for the template skin left where it is, the baseline a mapping must beat.");
    table.note("truth: mean distance from each mapped skin vertex to the same vertex of the target (the skins share topology).");
    table.note("inside %: share of the mapped muscle vertices inside the target skin.");
    table.note("Both cages repaired. cage s: the target's cage and its repair (the template's is built once, see Cages); total s: map, measure, files.");
    table
}
