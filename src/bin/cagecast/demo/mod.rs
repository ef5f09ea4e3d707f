//! `cagecast demo`: the template's cage, the template's skin and muscles retargeted into each
//! other bundled character, a cage density sweep, pictures of all of it and a page that shows
//! them, written to one folder:
//!
//! - `<name>/{template_cage,target_cage,mapped_skin,template_muscles}.obj` per character, as
//!   `cagecast retarget` writes them;
//! - `pictures/*.png` (see [`pictures`]);
//! - `index.html`, the tables and every picture.
//!
//! Progress goes to stderr ([`crate::progress_display`]: bars on a terminal, one line per finished step
//! otherwise, nothing with `--quiet`); the tables (at most 120 columns wide) and the closing
//! "wrote" line go to stdout whatever `--quiet` says, since they are the demo's result.

mod bundled;
mod characters;
mod html;
mod pictures;
mod repairs;
mod subjects;
mod sweep;
mod table;

use crate::inputs;
use crate::progress_display::{Display, Reporter, Stage};
use crate::render::colormap::ColourRange;
use crate::render::raster::Image;
use bundled::CHARACTERS;
use cagecast::cage::{build_cage_for_rig, Cage};
use cagecast::progress::Progress;
use characters::{
    cage_table, fit_colour_range, fit_table, range_text, retarget_character, time_table,
    CharacterRun,
};
use pictures::{render_all, Job, PLOT};
use rayon::prelude::*;
use repairs::REPAIR_CHARACTER;
use std::path::PathBuf;
use subjects::{Muscles, Subject};
use sweep::{run_sweep, sweep_plot, sweep_table, Measure, SweepPoint, SWEEP_CHARACTER};
use table::Table;

/// The character the others are retargeted from.
const TEMPLATE: &str = "template";

#[derive(clap::Args)]
pub struct DemoArgs {
    /// Output folder.
    #[arg(short = 'o', long = "output", default_value = "out/demo")]
    output: PathBuf,
    /// Cage densities d_c,d_b,d_r.
    #[arg(long, default_value = "8,8,4")]
    density: String,
    /// No progress on stderr (the tables and the closing line still print on stdout).
    #[arg(long)]
    quiet: bool,
    /// Only these characters (comma-separated), for quick runs and tests.
    #[arg(long, hide = true)]
    characters: Option<String>,
    /// How many values of each density parameter the sweep tries (the first of each list); 0 skips it.
    #[arg(long = "sweep-steps", hide = true, default_value_t = 5)]
    sweep_steps: usize,
    #[command(flatten)]
    outcome: crate::repair_outcome::RepairOutcomeArgs,
}

pub fn run(args: &DemoArgs) -> Result<(), String> {
    let options = inputs::density(&args.density)?;
    let names = target_names(args.characters.as_deref())?;
    let reporter = Reporter::new(Display::for_stderr(args.quiet));
    std::fs::create_dir_all(&args.output).map_err(|e| format!("{}: {e}", args.output.display()))?;
    // Every stage is shown from the start, so each progress line can say where in the whole
    // run it is.
    let load_stage = reporter.stage("load");
    let template_stage = reporter.stage(TEMPLATE);
    let stages: Vec<Stage> = names.iter().map(|name| reporter.stage(name)).collect();
    let sweep_stage = (args.sweep_steps > 0).then(|| reporter.stage("density sweep"));
    let pictures_stage = reporter.stage("pictures");

    let stage = load_stage;
    let template = Subject::load(TEMPLATE)?;
    let muscles = Muscles::load()?;
    let targets: Vec<Subject> = names
        .iter()
        .map(|name| Subject::load(name))
        .collect::<Result<_, _>>()?;
    stage.finish(&format!(
        "{} characters, {} muscles",
        targets.len() + 1,
        muscles.objects.len()
    ));

    let stage = template_stage;
    let callback = |step: &str, fraction: f64| stage.report(step, fraction);
    let (_, template_cage) = build_cage_for_rig(
        &template.skin,
        &template.rig,
        &template.ends,
        &options,
        Progress::new(&callback),
    )
    .map_err(|e| format!("{TEMPLATE}: {e}"))?;
    stage.finish(&format!("{} cage vertices", template_cage.positions.len()));

    // The repair runs mostly on one thread, the mapping and the measures on all: the
    // characters are retargeted side by side, and beside them the sweep.
    let repair = args.outcome.options();
    let sweep_target = match targets.iter().find(|t| t.name == SWEEP_CHARACTER) {
        None if args.sweep_steps > 0 => Some(Subject::load(SWEEP_CHARACTER)?),
        _ => None,
    };
    let (runs, sweep_points) = rayon::join(
        || {
            targets
                .par_iter()
                .zip(&stages)
                .map(|(target, stage)| {
                    let run = retarget_character(
                        &template,
                        target,
                        &muscles,
                        (&options, &repair),
                        &args.output,
                        stage,
                    )?;
                    check_repairs(&args.outcome, &template, target, &run)?;
                    let fit = &run.result.fit;
                    stage.finish(&format!(
                        "fit mean {:.3}%, max {:.3}%",
                        fit.percent(fit.mapped_to_target.mean),
                        fit.percent(fit.mapped_to_target.max)
                    ));
                    Ok(run)
                })
                .collect::<Vec<Result<CharacterRun, String>>>()
        },
        || match &sweep_stage {
            Some(stage) => {
                let target = sweep_target
                    .as_ref()
                    .or_else(|| targets.iter().find(|t| t.name == SWEEP_CHARACTER));
                let points = target
                    .map(|target| run_sweep(&template, target, args.sweep_steps, stage))
                    .unwrap_or_default();
                stage.finish(&format!("{} densities", points.len()));
                points
            }
            None => Vec::new(),
        },
    );
    let runs = runs
        .into_iter()
        .collect::<Result<Vec<CharacterRun>, String>>()?;

    let stage = pictures_stage;
    stage.report("sphere", 0.0);
    let repaired = repair_pictures(&targets, &runs)?;
    stage.report("sphere", 1.0);
    let jobs = picture_jobs(
        &template,
        &template_cage,
        &targets,
        &runs,
        &muscles,
        repaired.as_ref(),
        &sweep_points,
    );
    let pictures = render_all(&jobs, &args.output.join("pictures"), &stage)?;
    stage.finish(&format!("{} pictures", pictures.len()));

    let mut tables = vec![
        cage_table(&template, &template_cage, &runs),
        fit_table(&runs),
        time_table(&runs),
    ];
    if !sweep_points.is_empty() {
        tables.push(sweep_table(&sweep_points));
    }
    let intro = format!(
        "The template's skin and muscle pack retargeted into {} with cages of density d_c,d_b,d_r = {}, \
         each target's repaired together with the template's on the skins' spherical parameterizations (Yang et al., Automatic Cage Construction for \
         Retargetted Muscle Fitting). Whole run: {:.1} s.",
        names.join(", "),
        args.density,
        reporter.elapsed()
    );
    let page = args.output.join("index.html");
    let tables_ref: Vec<&Table> = tables.iter().collect();
    cagecast::io::write_atomically(
        &page,
        html::index_page(&intro, &tables_ref, &pictures).as_bytes(),
    )
    .map_err(|e| format!("{}: {e}", page.display()))?;
    for table in &tables {
        println!("{}", table.to_text());
    }
    println!("demo took {:.1} s", reporter.elapsed());
    println!("wrote {}", page.display());
    Ok(())
}

/// The characters to retarget into: all but the template, or those `list` names.
fn target_names(list: Option<&str>) -> Result<Vec<String>, String> {
    let others: Vec<&str> = CHARACTERS
        .iter()
        .copied()
        .filter(|&n| n != TEMPLATE)
        .collect();
    let Some(list) = list else {
        return Ok(others.iter().map(|n| n.to_string()).collect());
    };
    let names: Vec<String> = list
        .split(',')
        .map(str::trim)
        .filter(|n| !n.is_empty())
        .map(String::from)
        .collect();
    match names.iter().find(|n| !others.contains(&n.as_str())) {
        Some(unknown) => Err(format!(
            "--characters: '{unknown}' is not one of {}",
            others.join(", ")
        )),
        None if names.is_empty() => Err("--characters names no character".into()),
        None => Ok(names),
    }
}

/// The repair of `run` is an error unless it left no faces meeting (or residuals are allowed).
fn check_repairs(
    outcome: &crate::repair_outcome::RepairOutcomeArgs,
    template: &Subject,
    target: &Subject,
    run: &CharacterRun,
) -> Result<(), String> {
    let r = &run.result;
    for (which, cage, repair, rig) in [
        (
            "template cage",
            &r.template_cage,
            &r.template_repair,
            &template.rig,
        ),
        ("cage", &r.target_cage, &r.target_repair, &target.rig),
    ] {
        if let Some((report, sphere)) = repair {
            let which = format!("{}: {which}", target.name);
            outcome.check(&which, cage, report, sphere.is_some(), rig)?;
        }
    }
    Ok(())
}

/// The problems of the pictured character's cage before and after the repair, when it is
/// among the characters run.
struct RepairPictures<'a> {
    subject: &'a Subject,
    run: &'a CharacterRun,
    before: repairs::Problems,
    after: repairs::Problems,
}

fn repair_pictures<'a>(
    targets: &'a [Subject],
    runs: &'a [CharacterRun],
) -> Result<Option<RepairPictures<'a>>, String> {
    let Some((subject, run)) = targets
        .iter()
        .zip(runs)
        .find(|(t, _)| t.name == REPAIR_CHARACTER)
    else {
        return Ok(None);
    };
    let (before, after) =
        repairs::problems_before_and_after(subject, &run.raw_cage, &run.result.target_cage)?;
    Ok(Some(RepairPictures {
        subject,
        run,
        before,
        after,
    }))
}

/// Every picture the demo draws, in page order.
fn picture_jobs<'a>(
    template: &'a Subject,
    template_cage: &'a Cage,
    targets: &'a [Subject],
    runs: &'a [CharacterRun],
    muscles: &'a Muscles,
    repaired: Option<&'a RepairPictures<'a>>,
    sweep_points: &'a [SweepPoint],
) -> Vec<Job<'a>> {
    let template_outside = pictures::outside_skin(template, &muscles.mesh.positions);
    let mut jobs = vec![
        Job::new(
            "template_cage.png".into(),
            TEMPLATE,
            "The template's cage as built, over its skin, with the cage skeleton (paper Fig. 9 c)"
                .into(),
            || pictures::cage_on_skin(template, template_cage),
        ),
        Job::new(
            "template_muscles.png".into(),
            TEMPLATE,
            muscles_title(
                "The template's muscle pack inside its skin (paper Fig. 9 b)",
                &template_outside,
                muscles,
            ),
            move || {
                pictures::muscles_in_skin(
                    template,
                    muscles,
                    (&muscles.mesh.positions, &template_outside),
                    "template muscles",
                )
            },
        ),
    ];
    let range = fit_colour_range(runs);
    for (target, run) in targets.iter().zip(runs) {
        let name = target.name.as_str();
        let r = &run.result;
        let outside = pictures::outside_skin(target, &r.mapped_embedded);
        jobs.push(Job::new(
            format!("{name}_cage.png"),
            name,
            format!("The cage of {name}, repaired, over its skin, with its cage skeleton"),
            move || pictures::cage_on_skin(target, &r.target_cage),
        ));
        jobs.push(Job::new(
            format!("{name}_muscles.png"),
            name,
            muscles_title(
                &format!("The template's muscles retargeted into {name}"),
                &outside,
                muscles,
            ),
            move || {
                pictures::muscles_in_skin(
                    target,
                    muscles,
                    (&r.mapped_embedded, &outside),
                    &format!("muscles in {name}"),
                )
            },
        ));
        if let Some((percent, widest)) = range {
            jobs.push(Job::new(
                format!("{name}_fit.png"),
                name,
                format!(
                    "The template skin mapped into {name}, coloured by each vertex's distance to the skin of {name}. Colour range {} \
                     for every character: the largest max % of the fit table ({widest}). Faded: outside the region the table measures.",
                    range_text(percent)
                ),
                move || fit_picture(template, target, run, percent),
            ));
        }
    }
    if let Some(view) = repaired {
        for (region, bounds) in repairs::regions(view.subject) {
            let name = &view.subject.name;
            jobs.push(Job::new(
                format!("repair_{region}.png"),
                "repair",
                format!(
                    "The {region} of {name}: its cage before and after the repair (paper Fig. 10). Red: faces that intersect another \
                     face; amber: folds (faces whose patch on the skin's spherical parameterization is inverted). The counts are of the whole cage."
                ),
                move || {
                    pictures::repair_region(
                        view.subject,
                        bounds,
                        (&view.run.raw_cage, (&view.before.intersecting, &view.before.folded), &view.before.caption("before")),
                        (&view.run.result.target_cage, (&view.after.intersecting, &view.after.folded), &view.after.caption("after")),
                    )
                },
            ));
        }
    }
    if !sweep_points.is_empty() {
        jobs.push(Job::new(
            "density.png".into(),
            "density",
            "Metro mean fit error against each cage density parameter, unrepaired cages (paper Fig. 12): a fold maps a few skin points far off".into(),
            || Ok(sweep_plot(sweep_points, Measure::Metro, PLOT.0, PLOT.1)),
        ));
        jobs.push(Job::new(
            "density_truth.png".into(),
            "density",
            "Mean per-vertex (ground-truth) error against each cage density parameter, unrepaired cages: hardly moved by the few far-off points".into(),
            || Ok(sweep_plot(sweep_points, Measure::Truth, PLOT.0, PLOT.1)),
        ));
    }
    jobs
}

/// A muscle picture's title: `what`, then what its key and red dots show.
fn muscles_title(what: &str, outside: &[glam::DVec3], muscles: &Muscles) -> String {
    let label = pictures::outside_label(outside.len(), muscles.mesh.positions.len());
    format!("{what}, with a key naming the muscles. Red dots: muscle vertices {label}.")
}

/// The fit heat map of one character over the shared colour range, `percent` of the target's
/// diagonal, fading what lies outside the region the fit was measured on.
fn fit_picture(
    template: &Subject,
    target: &Subject,
    run: &CharacterRun,
    percent: f64,
) -> Result<Image, String> {
    let diagonal = target.skin.diagonal();
    let range = ColourRange {
        max: (percent / 100.0 * diagonal).max(f64::MIN_POSITIVE),
        unit_label: pictures::UNIT,
        diagonal,
    };
    let caption = format!("template skin mapped into {}", target.name);
    pictures::fit_heatmap(
        &caption,
        (&run.result.mapped_skin, template.skin.triangles()),
        &run.vertex_distances,
        &run.result.fit_region,
        range,
    )
}
