//! The demo's main run: the template's skin and muscle pack retargeted into each other
//! character, the files `cagecast retarget` writes, per-vertex fit distances for the heat
//! maps, and the tables of cages and fit figures.

use super::stages::Stage;
use super::subjects::{Muscles, Subject};
use super::table::{figure, Table};
use crate::retarget_command::{cage_obj, with_positions, write_all};
use cagecast::cage::{Cage, CageOptions};
use cagecast::mesh::Mesh;
use cagecast::metrics::DistanceStats;
use cagecast::progress::Progress;
use cagecast::retarget::{retarget, Retargeted};
use glam::DVec3;
use rayon::prelude::*;
use std::path::Path;
use std::time::Instant;

/// One retargeted character.
pub struct CharacterRun {
    pub name: String,
    pub result: Retargeted,
    /// Per vertex of the mapped template skin: its distance to the target skin's surface.
    pub vertex_distances: Vec<f64>,
    /// Wall-clock seconds of the whole run (retarget, files, distances).
    pub seconds: f64,
}

/// Retargets `template`'s skin and `muscles` into `target` with `options`, writes
/// `<output>/<target>/{template_cage,target_cage,mapped_skin}.obj` and the mapped muscles, and
/// measures each mapped skin vertex's distance to the target skin.
pub fn retarget_character(
    template: &Subject,
    target: &Subject,
    muscles: &Muscles,
    options: &CageOptions,
    output: &Path,
    stage: &Stage,
) -> Result<CharacterRun, String> {
    let started = Instant::now();
    let callback = |step: &str, fraction: f64| stage.report(step, fraction);
    let result = retarget(template.character(), target.character(), &muscles.mesh.positions, options, None, Progress::new(&callback))
        .map_err(|e| format!("{}: {e}", target.name))?;
    let folder = output.join(&target.name);
    std::fs::create_dir_all(&folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    write_all(&[
        (folder.join("template_cage.obj"), cage_obj(&result.template_cage, "template cage")),
        (folder.join("target_cage.obj"), cage_obj(&result.target_cage, &format!("cage of {}", target.name))),
        (folder.join("mapped_skin.obj"), with_positions(&template.polygons, &result.mapped_skin, "template skin mapped into the target")),
        (folder.join(Muscles::FILE), with_positions(&muscles.mesh, &result.mapped_embedded, "mapped into the target by cagecast")),
    ])?;
    stage.report("closest points", 0.0);
    let vertex_distances = distances_to_surface(&result.mapped_skin, &target.skin);
    stage.report("closest points", 1.0);
    Ok(CharacterRun { name: target.name.clone(), result, vertex_distances, seconds: started.elapsed().as_secs_f64() })
}

/// Distance from each point to the closest point of `surface` (in parallel, in point order).
pub fn distances_to_surface(points: &[DVec3], surface: &Mesh) -> Vec<f64> {
    let bvh = surface.bvh();
    points.par_iter().map(|&p| bvh.closest_point(p).map_or(f64::NAN, |c| c.distance)).collect()
}

/// Vertex and face counts of every cage and how many rays the over-shooting fix replaced.
pub fn cage_table(template: &Subject, template_cage: &Cage, runs: &[CharacterRun]) -> Table {
    let mut table = Table::new("Cages", &["character", "skin vertices", "cage vertices", "cage triangles", "rays replaced", "build s"]);
    let row = |name: &str, skin_vertices: usize, cage: &Cage, seconds: f64| {
        vec![
            name.to_string(),
            skin_vertices.to_string(),
            cage.positions.len().to_string(),
            cage.triangles.len().to_string(),
            cage.stats.rays_replaced.to_string(),
            figure(Some(seconds), 3),
        ]
    };
    let template_seconds = runs.first().map_or(f64::NAN, |r| r.result.timings.template_cage);
    table.push(row(&template.name, template.skin.positions().len(), template_cage, template_seconds));
    for run in runs {
        table.push(row(&run.name, run.result.mapped_skin.len(), &run.result.target_cage, run.result.timings.target_cage));
    }
    table.note("rays replaced: cage vertices whose ray the over-shooting fix (paper section 4) replaced by a deflected one.");
    table
}

/// The fit of each mapped template skin to its target, in % of the target's diagonal.
pub fn fit_table(runs: &[CharacterRun]) -> Table {
    let mut table = Table::new(
        "Fit of the mapped template skin (torso, arms, legs), % of the target's bounding-box diagonal",
        &[
            "character", "cage v", "mean %", "max %", "identity mean %", "identity max %", "truth mean %", "inside %", "cages s", "map s",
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
            figure(Some(r.timings.template_cage + r.timings.target_cage), 2),
            figure(Some(r.timings.map), 2),
            figure(Some(r.timings.measure), 2),
            figure(Some(run.seconds), 2),
        ]);
    }
    table.note("mean %, max %: Metro distance (200k samples) from the mapped template skin to the target skin.");
    table.note("identity: the same for the template skin left where it is, the baseline a mapping must beat.");
    table.note("truth: mean distance from each mapped skin vertex to the same vertex of the target (the skins share topology).");
    table.note("inside %: share of the mapped muscle vertices inside the target skin.");
    table
}
