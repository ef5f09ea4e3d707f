//! How cage density affects the fit, as in the paper's Figure 12: the template skin alone (no
//! muscles, to keep it quick) retargeted into one character at densities that vary one
//! parameter at a time around (8, 8, 4).

use super::subjects::Subject;
use super::table::{figure, Table};
use crate::progress_display::Stage;
use crate::render::plot::line_plot;
use crate::render::raster::Image;
use cagecast::cage::{build_cage_for_rig, CageOptions};
use cagecast::metrics::per_vertex_error;
use cagecast::mvc::map_points;
use cagecast::progress::Progress;
use cagecast::retarget::check_same_connectivity;
use cagecast::retarget::fit::region_distance;
use cagecast::retarget::region::body_region;
use std::time::Instant;

/// The character the sweep retargets into.
pub const SWEEP_CHARACTER: &str = "fat";

/// A density parameter and the values it takes, the others held at (8, 8, 4).
pub struct Parameter {
    pub name: &'static str,
    pub label: &'static str,
    pub values: [u32; 5],
    density: fn(u32) -> (u32, u32, u32),
}

pub const PARAMETERS: [Parameter; 3] = [
    Parameter {
        name: "d_c",
        label: "d_c (cross-section)",
        values: [4, 6, 8, 10, 12],
        density: |v| (v, 8, 4),
    },
    Parameter {
        name: "d_b",
        label: "d_b (bone sections)",
        values: [2, 4, 6, 8, 10],
        density: |v| (8, v, 4),
    },
    Parameter {
        name: "d_r",
        label: "d_r (junction rings)",
        values: [1, 2, 3, 4, 5],
        density: |v| (8, 8, v),
    },
];

/// Cage densities (d_c, d_b, d_r).
type Density = (u32, u32, u32);

/// The fit at one density.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepFit {
    pub cage_vertices: usize,
    pub mean_percent: f64,
    pub max_percent: f64,
    pub truth_mean_percent: Option<f64>,
    pub seconds: f64,
}

/// One point of the sweep: which parameter, its value, the density used and the fit (or why
/// the cage or the mapping failed at that density).
pub struct SweepPoint {
    pub parameter: &'static str,
    pub value: u32,
    pub density: (u32, u32, u32),
    pub outcome: Result<SweepFit, String>,
}

/// The densities of the sweep, the first `steps` values of each parameter, in table order.
pub fn plan(steps: usize) -> Vec<(&'static str, u32, (u32, u32, u32))> {
    PARAMETERS
        .iter()
        .flat_map(|p| {
            p.values
                .iter()
                .take(steps)
                .map(move |&v| (p.name, v, (p.density)(v)))
        })
        .collect()
}

/// Retargets the template skin into `target` at every density of [`plan`] with the cages as
/// built (no repair: it takes several seconds per density); a density shared by several
/// parameters is computed once. Each density is a step of `stage`, named after the target,
/// the density and its place among the densities ("fat (8,8,4), 3 of 13").
pub fn run_sweep(
    template: &Subject,
    target: &Subject,
    steps: usize,
    stage: &Stage,
) -> Vec<SweepPoint> {
    let planned = plan(steps);
    let mut unique: Vec<(u32, u32, u32)> = planned.iter().map(|p| p.2).collect();
    unique.sort_unstable();
    unique.dedup();
    let region = body_region(&template.rig, &template.ends, template.skin.positions());
    let fits: Vec<(Density, Result<SweepFit, String>)> = unique
        .iter()
        .enumerate()
        .map(|(k, &density)| {
            let step = format!(
                "{} ({},{},{}), {} of {}",
                target.name,
                density.0,
                density.1,
                density.2,
                k + 1,
                unique.len()
            );
            stage.report(&step, 0.0);
            let fit = fit_at(template, target, &region, density);
            stage.report(&step, 1.0);
            (density, fit)
        })
        .collect();
    planned
        .into_iter()
        .map(|(parameter, value, density)| {
            let outcome = fits
                .iter()
                .find(|f| f.0 == density)
                .map_or_else(|| Err("not run".to_string()), |f| f.1.clone());
            SweepPoint {
                parameter,
                value,
                density,
                outcome,
            }
        })
        .collect()
}

/// Maps the template skin into `target` through cages of `density` as built (no repair) and
/// measures what the main table shows: the Metro distance (200k samples) from the mapped
/// skin's torso, arms and legs to the target skin, and the per-vertex ground truth. The other
/// two distances a full retarget measures (target to mapped, identity) are left out: the
/// sweep does not show them, and they would double its time.
fn fit_at(
    template: &Subject,
    target: &Subject,
    region: &[bool],
    (d_c, d_b, d_r): (u32, u32, u32),
) -> Result<SweepFit, String> {
    let started = Instant::now();
    let options = CageOptions::with_density(d_c, d_b, d_r);
    let cage_of = |subject: &Subject| {
        build_cage_for_rig(
            &subject.skin,
            &subject.rig,
            &subject.ends,
            &options,
            Progress::none(),
        )
        .map(|(_, cage)| cage)
        .map_err(|e| format!("{}: {e}", subject.name))
    };
    let (from, into) = (cage_of(template)?, cage_of(target)?);
    check_same_connectivity(&from, &into).map_err(|e| e.to_string())?;
    let mapped = map_points(
        &from.positions,
        &from.triangles,
        &into.positions,
        template.skin.positions(),
        Progress::none(),
    )
    .map_err(|e| e.to_string())?;
    let fit = region_distance(
        &mapped,
        template.skin.triangles(),
        region,
        target.skin.bvh(),
        &Progress::none(),
    )
    .map_err(|e| e.to_string())?;
    let truth = (mapped.len() == target.skin.positions().len())
        .then(|| per_vertex_error(&mapped, target.skin.positions(), Some(region)))
        .transpose()
        .map_err(|e| e.to_string())?;
    let percent = |value: f64| 100.0 * value / target.skin.diagonal();
    Ok(SweepFit {
        cage_vertices: into.positions.len(),
        mean_percent: percent(fit.mean),
        max_percent: percent(fit.max),
        truth_mean_percent: truth.map(|t| percent(t.mean)),
        seconds: started.elapsed().as_secs_f64(),
    })
}

pub fn sweep_table(points: &[SweepPoint]) -> Table {
    let mut table = Table::new(
        &format!("Cage density sweep (unrepaired cages): template skin into {SWEEP_CHARACTER}, fit in % of the diagonal (paper Fig. 12)"),
        &["parameter", "value", "density", "cage v", "mean %", "max %", "truth mean %", "s"],
    );
    let mut failures = Vec::new();
    for p in points {
        let density = format!("{},{},{}", p.density.0, p.density.1, p.density.2);
        let mut row = vec![p.parameter.to_string(), p.value.to_string(), density];
        match &p.outcome {
            Ok(f) => row.extend([
                f.cage_vertices.to_string(),
                figure(Some(f.mean_percent), 3),
                figure(Some(f.max_percent), 3),
                figure(f.truth_mean_percent, 3),
                figure(Some(f.seconds), 2),
            ]),
            Err(message) => {
                row.push("failed (see below)".into());
                failures.push(format!("{} = {}: {message}", p.parameter, p.value));
            }
        }
        table.push(row);
    }
    for failure in &failures {
        table.note(&format!("failed at {failure}"));
    }
    table.note("Each parameter varies with the other two at 8, 8, 4; skin only (no muscles); Metro with 200k samples.");
    table.note("Cages as built, not repaired: where a cage folds, a few skin points map far off and the mean and max show it.");
    table
}

/// What a sweep plot shows on its y axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// The Metro mean of the mapped skin to the target skin.
    Metro,
    /// The per-vertex ground truth mean.
    Truth,
}

/// The sweep as a line plot: one line per parameter, x its value, y the mean fit % that
/// `measure` names.
pub fn sweep_plot(points: &[SweepPoint], measure: Measure, width: u32, height: u32) -> Image {
    let value = |f: &SweepFit| match measure {
        Measure::Metro => Some(f.mean_percent),
        Measure::Truth => f.truth_mean_percent,
    };
    let series: Vec<(&str, Vec<(f64, f64)>)> = PARAMETERS
        .iter()
        .map(|parameter| {
            let line = points
                .iter()
                .filter(|p| p.parameter == parameter.name)
                .filter_map(|p| {
                    p.outcome
                        .as_ref()
                        .ok()
                        .and_then(value)
                        .map(|y| (f64::from(p.value), y))
                })
                .collect();
            (parameter.label, line)
        })
        .collect();
    let (y_label, title) = match measure {
        Measure::Metro => (
            "Metro mean (% of diagonal)",
            format!("Fit into {SWEEP_CHARACTER} vs cage density, unrepaired"),
        ),
        Measure::Truth => (
            "ground-truth mean (% of diagonal)",
            format!("Per-vertex error in {SWEEP_CHARACTER} vs cage density, unrepaired"),
        ),
    };
    line_plot(
        &series,
        "density parameter value (others at 8, 8, 4)",
        y_label,
        &title,
        width,
        height,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plan_varies_one_parameter_at_a_time() {
        let full = plan(5);
        assert_eq!(full.len(), 15);
        assert_eq!(full[0], ("d_c", 4, (4, 8, 4)));
        assert_eq!(full[9], ("d_b", 10, (8, 10, 4)));
        assert_eq!(full[14], ("d_r", 5, (8, 8, 5)));
        assert!(full
            .iter()
            .all(|&(_, _, d)| CageOptions::with_density(d.0, d.1, d.2).validate().is_ok()));
        assert_eq!(plan(2).len(), 6);
    }

    #[test]
    fn plots_show_the_measure_asked_for_and_skip_failures() {
        let fit = |mean: f64, truth: f64| {
            Ok(SweepFit {
                cage_vertices: 1,
                mean_percent: mean,
                max_percent: 1.0,
                truth_mean_percent: Some(truth),
                seconds: 0.0,
            })
        };
        let point = |value: u32, outcome: Result<SweepFit, String>| SweepPoint {
            parameter: "d_c",
            value,
            density: (value, 8, 4),
            outcome,
        };
        let points = vec![
            point(4, fit(0.3, 0.42)),
            point(6, fit(9.0, 0.41)),
            point(8, Err("cage failed".into())),
        ];
        let (metro, truth) = (
            sweep_plot(&points, Measure::Metro, 400, 300),
            sweep_plot(&points, Measure::Truth, 400, 300),
        );
        assert_eq!((metro.width(), metro.height()), (400, 300));
        assert!(metro != truth);
        let without_failure = sweep_plot(&points[..2], Measure::Metro, 400, 300);
        assert!(metro == without_failure, "a failed density draws nothing");
    }

    #[test]
    fn the_sweep_measures_what_a_retarget_does() {
        let (template, fat) = (
            Subject::load("template").unwrap(),
            Subject::load(SWEEP_CHARACTER).unwrap(),
        );
        let region = body_region(&template.rig, &template.ends, template.skin.positions());
        let sweep = fit_at(&template, &fat, &region, (4, 2, 1)).unwrap();
        let options = CageOptions::with_density(4, 2, 1);
        let full = cagecast::retarget::retarget(
            template.character(),
            fat.character(),
            &[],
            &options,
            None,
            None,
            Progress::none(),
        )
        .unwrap();
        let f = &full.fit;
        assert_eq!(sweep.cage_vertices, full.target_cage.positions.len());
        assert_eq!(sweep.mean_percent, f.percent(f.mapped_to_target.mean));
        assert_eq!(sweep.max_percent, f.percent(f.mapped_to_target.max));
        assert_eq!(
            sweep.truth_mean_percent,
            f.ground_truth.map(|t| f.percent(t.mean))
        );
    }
}
