//! The demo's main run: the template's skin and muscle pack retargeted into each other
//! character, the files `cagecast retarget` writes, per-vertex fit distances for the heat
//! maps and the one colour range they share, and the tables of cages, fit figures and times.

use super::subjects::{Muscles, Subject};
use super::table::{figure, Table};
use crate::output_files::write_all;
use crate::progress_display::Stage;
use crate::retarget_command::{cage_obj, with_positions};
use cagecast::cage::{build_cage_for_rig, Cage, CageOptions};
use cagecast::metrics::{distances_to_surface, DistanceStats};
use cagecast::progress::Progress;
use cagecast::repair::{RepairOptions, RepairReport, SphereStats};
use cagecast::retarget::fit::FitReport;
use cagecast::retarget::{retarget, skin_fit, Retargeted};
use std::path::Path;
use std::time::Instant;

/// One retargeted character.
pub struct CharacterRun {
    pub name: String,
    /// Its cage as built, before the repair (`result.target_cage` is the repaired one).
    pub raw_cage: Cage,
    pub result: Retargeted,
    /// Per vertex of the mapped template skin: its distance to the target skin's surface.
    pub vertex_distances: Vec<f64>,
    /// Wall-clock seconds of the whole run (cages, repair, retarget, files, distances).
    pub seconds: f64,
}

/// Retargets `template`'s skin and `muscles` into `target` with cages of `options`, the two
/// repaired together with `repair`; writes `<output>/<target>/{template_cage,target_cage,
/// mapped_skin}.obj` (the repaired cages) and the mapped muscles, and measures each mapped
/// skin vertex's distance to the target skin.
pub fn retarget_character(
    template: &Subject,
    target: &Subject,
    muscles: &Muscles,
    (options, repair): (&CageOptions, &RepairOptions),
    output: &Path,
    stage: &Stage,
) -> Result<CharacterRun, String> {
    let started = Instant::now();
    let callback = |step: &str, fraction: f64| stage.report(step, fraction);
    let progress = Progress::new(&callback);
    // The same build retarget starts from (the build is deterministic), kept for the pictures.
    let (_, raw_cage) = build_cage_for_rig(
        &target.skin,
        &target.rig,
        &target.ends,
        options,
        Progress::none(),
    )
    .map_err(|e| format!("{}: {e}", target.name))?;
    let result = retarget(
        template.character(),
        target.character(),
        &muscles.mesh.positions,
        options,
        Some(repair),
        Some(skin_fit::DEFAULT_RADIUS),
        progress,
    )
    .map_err(|e| format!("{}: {e}", target.name))?;
    let folder = output.join(&target.name);
    std::fs::create_dir_all(&folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    write_all(&[
        (
            folder.join("template_cage.obj"),
            cage_obj(
                &result.template_cage,
                &format!("template cage, repaired with the cage of {}", target.name),
            ),
        ),
        (
            folder.join("target_cage.obj"),
            cage_obj(
                &result.target_cage,
                &format!("cage of {}, repaired with the template's", target.name),
            ),
        ),
        (
            folder.join("mapped_skin.obj"),
            with_positions(
                &template.polygons,
                &result.mapped_skin,
                "template skin mapped into the target",
            ),
        ),
        (
            folder.join(Muscles::FILE),
            with_positions(
                &muscles.mesh,
                &result.mapped_embedded,
                "mapped into the target by cagecast",
            ),
        ),
    ])?;
    let vertex_distances =
        distances_to_surface(&result.mapped_skin, target.skin.bvh(), &Progress::none())
            .map_err(|e| format!("{}: mapped skin: {e}", target.name))?;
    Ok(CharacterRun {
        name: target.name.clone(),
        raw_cage,
        result,
        vertex_distances,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// The colour range every fit heat map shares, so that one colour means one error on every
/// character: the largest "max %" of the [`fit_table`] (the Metro maximum over the measured
/// region, in % of each target's diagonal), with the character it comes from. None without
/// runs.
pub fn fit_colour_range(runs: &[CharacterRun]) -> Option<(f64, &str)> {
    largest_max(runs.iter().map(|run| (run.name.as_str(), &run.result.fit)))
}

/// The largest mapped-to-target maximum of `fits`, in % of its target's diagonal, and whose.
fn largest_max<'a>(
    fits: impl IntoIterator<Item = (&'a str, &'a FitReport)>,
) -> Option<(f64, &'a str)> {
    fits.into_iter()
        .map(|(name, fit)| (fit.percent(fit.mapped_to_target.max), name))
        .max_by(|a, b| a.0.total_cmp(&b.0))
}

/// "before -> after" of a repair count.
fn change(before: usize, after: usize) -> String {
    format!("{before} -> {after}")
}

/// Vertex and face counts of every cage, how many rays the over-shooting fix replaced, and
/// what the joint repair of the template's and each target's cage found and left.
pub fn cage_table(template: &Subject, template_cage: &Cage, runs: &[CharacterRun]) -> Table {
    let mut table = Table::new(
        "Cages: construction and repair (each target's cage repaired together with the template's)",
        &[
            "character",
            "cage v",
            "cage t",
            "rays replaced",
            "folds",
            "pairs",
            "template folds",
            "template pairs",
            "moved v",
        ],
    );
    let before = runs
        .first()
        .and_then(|r| r.result.template_repair.as_ref())
        .map(|(r, _)| r.before);
    table.push(vec![
        format!("{} (as built)", template.name),
        template_cage.positions.len().to_string(),
        template_cage.triangles.len().to_string(),
        template_cage.stats.rays_replaced.to_string(),
        before.map_or("-".into(), |b| b.sphere_folds.to_string()),
        before.map_or("-".into(), |b| b.intersecting_pairs.to_string()),
    ]);
    for run in runs {
        let r = &run.result;
        let mut row = vec![
            run.name.clone(),
            r.target_cage.positions.len().to_string(),
            r.target_cage.triangles.len().to_string(),
            r.target_cage.stats.rays_replaced.to_string(),
        ];
        if let (Some((target, _)), Some((template, _))) = (&r.target_repair, &r.template_repair) {
            row.extend([
                change(target.before.sphere_folds, target.after.sphere_folds),
                change(
                    target.before.intersecting_pairs,
                    target.after.intersecting_pairs,
                ),
                change(template.before.sphere_folds, template.after.sphere_folds),
                change(
                    template.before.intersecting_pairs,
                    template.after.intersecting_pairs,
                ),
                (target.moved_vertices + template.moved_vertices).to_string(),
            ]);
        }
        table.push(row);
    }
    table.note("rays replaced: cage vertices whose ray the over-shooting fix (paper section 4) replaced by a deflected one.");
    table.note("folds: cage faces whose patch on the skin's spherical parameterization is inverted; pairs: pairs of cage faces that intersect in 3D; before -> after the repair (paper section 4, Table 1).");
    table.note("template folds, pairs: the template's cage in that joint repair; moved v: vertices moved in both cages.");
    table
}

/// The fit of each mapped template skin to its target, in % of the target's diagonal, and
/// the colour range the heat maps share.
pub fn fit_table(runs: &[CharacterRun]) -> Table {
    let mut table = Table::new(
        "Fit of the mapped template skin (torso, arms, legs; whole skin), % of the target's bounding-box diagonal",
        &[
            "character",
            "cage v",
            "mean %",
            "max %",
            "whole mean %",
            "whole max %",
            "id mean %",
            "id max %",
            "truth %",
            "inside MVC %",
            "inside %",
        ],
    );
    for run in runs {
        let (r, f) = (&run.result, &run.result.fit);
        let percent = |stats: &DistanceStats, value: fn(&DistanceStats) -> f64| {
            figure(Some(f.percent(value(stats))), 3)
        };
        table.push(vec![
            run.name.clone(),
            r.target_cage.positions.len().to_string(),
            percent(&f.mapped_to_target, |s| s.mean),
            percent(&f.mapped_to_target, |s| s.max),
            percent(&f.whole_skin.mapped_to_target, |s| s.mean),
            percent(&f.whole_skin.mapped_to_target, |s| s.max),
            percent(&f.identity_to_target, |s| s.mean),
            percent(&f.identity_to_target, |s| s.max),
            figure(f.ground_truth.map(|s| f.percent(s.mean)), 3),
            figure(r.embedded_inside_mapped.map(|share| 100.0 * share), 2),
            figure(r.embedded_inside.map(|share| 100.0 * share), 2),
        ]);
    }
    table.note("mean %, max %: Metro distance (200k samples) from the mapped template skin to the target skin, over torso, arms and legs (the paper's region).");
    table.note("whole mean %, whole max %: the same over the whole skin, head, hands and feet included (the same samples).");
    table.note("id mean %, id max %: the paper's region of the template skin left where it is, the baseline a mapping must beat.");
    table.note("truth %: mean distance from each mapped skin vertex of the region to the same vertex of the target (the skins share topology).");
    table.note("inside MVC %: share of the muscle vertices mapped with mean value coordinates inside the target skin; inside %: the same after the skin fit (muscles near the skin moved with the mapped skin's miss, radius 2% of the diagonal).");
    if let Some((range, name)) = fit_colour_range(runs) {
        table.note(&format!(
            "Heat maps: one colour range for every character, {}, the largest max % above ({name}).",
            range_text(range)
        ));
    }
    table
}

/// How the pictures and the table name the shared colour range.
pub fn range_text(percent: f64) -> String {
    format!("0 to {}% of the diagonal", figure(Some(percent), 3))
}

/// Where each character's time went, in seconds.
pub fn time_table(runs: &[CharacterRun]) -> Table {
    let mut table = Table::new(
        "Times per character, s",
        &[
            "character",
            "cages s",
            "sphere s",
            "repair s",
            "map s",
            "measure s",
            "total s",
        ],
    );
    for run in runs {
        let (r, t) = (&run.result, &run.result.timings);
        let sphere = |repair: &Option<(RepairReport, Option<SphereStats>)>| {
            repair
                .as_ref()
                .and_then(|(_, stats)| stats.map(|s| s.seconds))
        };
        let spheres = sphere(&r.target_repair).zip(sphere(&r.template_repair));
        table.push(vec![
            run.name.clone(),
            figure(Some(t.template_cage + t.target_cage), 2),
            figure(spheres.map(|(a, b)| a + b), 2),
            figure(
                r.target_repair.as_ref().map(|(report, _)| report.seconds),
                2,
            ),
            figure(Some(t.map), 2),
            figure(Some(t.measure), 2),
            figure(Some(run.seconds), 2),
        ]);
    }
    table.note("Both cages repaired together. cages s: building both; sphere s: both skins' spherical parameterizations; repair s: the joint repair; map s: the mean value mapping of skin and muscles; measure s: fit figures and inside shares; total s: the whole character, files and distances for the heat map included.");
    table
}

#[cfg(test)]
mod tests {
    use super::*;
    use cagecast::retarget::fit::WholeSkinFit;

    fn fit(diagonal: f64, max: f64) -> FitReport {
        let stats = DistanceStats {
            max,
            ..DistanceStats::EMPTY
        };
        FitReport {
            diagonal,
            mapped_to_target: stats,
            target_to_mapped: DistanceStats::EMPTY,
            identity_to_target: DistanceStats::EMPTY,
            ground_truth: None,
            identity_ground_truth: None,
            whole_skin: WholeSkinFit {
                mapped_to_target: DistanceStats::EMPTY,
                target_to_mapped: DistanceStats::EMPTY,
            },
        }
    }

    #[test]
    fn the_shared_range_is_the_largest_max_in_percent_of_each_diagonal() {
        // 0.3 of 10 is 3%, more than 0.4 of 20 (2%) though the absolute figure is smaller.
        let (a, b) = (fit(10.0, 0.3), fit(20.0, 0.4));
        let (percent, name) = largest_max([("a", &a), ("b", &b)]).unwrap();
        assert_eq!(name, "a");
        assert_eq!(figure(Some(percent), 3), figure(Some(a.percent(0.3)), 3));
        assert_eq!(range_text(percent), "0 to 3.000% of the diagonal");
        assert_eq!(largest_max([]), None);
    }
}
