//! Progress of the demo, `cage` and `retarget` on stderr: a bar per stage (its name, the library step it is in, the
//! step's share done and the stage's elapsed time) when stderr is a terminal, nothing with
//! `--quiet`, and otherwise (piped) one plain line per finished step and per finished stage,
//! each saying which stage of the run it is, what finished and how long it took:
//!
//! ```text
//! [3/8] fat: repair done in 3.12 s
//! [3/8] fat finished in 26.8 s: fit mean 0.226%, max 1.682% (4 of 8 stages done, 27.5 s)
//! ```
//!
//! A stage's number is its place among the run's stages, in the order they were created; the
//! total is the number created, so a run creates them all before the work starts. A step
//! that comes again in a stage (both cages report "cage") is counted: "cage #2".
//!
//! A [`Stage`] is fed by the library's [`cagecast::progress::Progress`] callback through
//! [`Stage::report`], which worker threads may call at once; it never cancels.

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

/// Bar positions run 0..=BAR_STEPS for a step's fraction 0..=1.
const BAR_STEPS: u64 = 1000;
const BAR_TEMPLATE: &str = "{prefix:<18} [{bar:32}] {percent:>3}% {elapsed:>4}  {msg}";
/// A stage shown before its work starts.
const WAITING_TEMPLATE: &str = "{prefix:<18} waiting";
/// How often a bar redraws by itself, so the elapsed time moves between reports.
const TICK: Duration = Duration::from_millis(120);

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Display {
    /// indicatif bars on stderr.
    Bars,
    /// One line per finished step on stderr.
    Lines,
    /// Nothing.
    Quiet,
}

impl Display {
    /// Bars on a terminal, lines elsewhere, nothing when `quiet`.
    pub fn for_stderr(quiet: bool) -> Display {
        if quiet {
            Display::Quiet
        } else if std::io::stderr().is_terminal() {
            Display::Bars
        } else {
            Display::Lines
        }
    }
}

/// The clock and display shared by every stage of one demo run. Stages may run at once:
/// their bars stack in the order the stages were started.
pub struct Reporter {
    display: Display,
    started: Instant,
    bars: Option<MultiProgress>,
    /// Stages created, and stages finished.
    created: AtomicUsize,
    finished: AtomicUsize,
}

impl Reporter {
    pub fn new(display: Display) -> Reporter {
        let bars = (display == Display::Bars)
            .then(|| MultiProgress::with_draw_target(ProgressDrawTarget::stderr()));
        Reporter {
            display,
            started: Instant::now(),
            bars,
            created: AtomicUsize::new(0),
            finished: AtomicUsize::new(0),
        }
    }

    /// Seconds since the run started.
    pub fn elapsed(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// Starts showing the stage `name` (e.g. "fat", "pictures").
    pub fn stage(&self, name: &str) -> Stage<'_> {
        let bar = self.bars.as_ref().map(|bars| {
            let waiting = ProgressStyle::with_template(WAITING_TEMPLATE)
                .unwrap_or_else(|_| ProgressStyle::default_bar());
            let bar = bars.add(
                ProgressBar::new(BAR_STEPS)
                    .with_style(waiting)
                    .with_prefix(name.to_string()),
            );
            bar.enable_steady_tick(TICK);
            bar
        });
        Stage {
            reporter: self,
            name: name.to_string(),
            number: self.created.fetch_add(1, Ordering::Relaxed) + 1,
            bar,
            step: Mutex::new(Step::default()),
            started: OnceLock::new(),
        }
    }

    /// How many stages the run has (all created so far).
    fn total(&self) -> usize {
        self.created.load(Ordering::Relaxed)
    }

    fn log(&self, line: &str) {
        if self.display == Display::Lines {
            eprintln!("{line}");
        }
    }
}

/// The line for step `step` of stage `number` of `total`, `name`, finished after `seconds`.
fn step_line((number, total): (usize, usize), name: &str, step: &str, seconds: f64) -> String {
    format!("[{number}/{total}] {name}: {step} done in {seconds:.2} s")
}

/// The line for stage `number` of `total`, `name`, finished after `seconds` with `summary`,
/// the `finished`-th stage to finish, `elapsed` seconds into the run.
fn finish_line(
    (number, total): (usize, usize),
    name: &str,
    (seconds, summary): (f64, &str),
    (finished, elapsed): (usize, f64),
) -> String {
    format!(
        "[{number}/{total}] {name} finished in {seconds:.1} s: {summary} ({finished} of {total} stages done, {elapsed:.1} s)"
    )
}

/// A running stage's bar.
fn running_style() -> ProgressStyle {
    ProgressStyle::with_template(BAR_TEMPLATE)
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ")
}

/// The library step a stage is in, how far it got and since when, and the steps it finished.
#[derive(Default)]
struct Step {
    name: String,
    fraction: f64,
    logged: bool,
    started: Option<Instant>,
    finished: Vec<String>,
}

/// One stage on the display; see the module documentation.
pub struct Stage<'r> {
    reporter: &'r Reporter,
    name: String,
    /// Place among the run's stages, from 1.
    number: usize,
    bar: Option<ProgressBar>,
    step: Mutex<Step>,
    /// When the first report came: a stage may be shown before its work starts.
    started: OnceLock<Instant>,
}

impl Stage<'_> {
    /// Shows that the library step `step` of this stage is `fraction` done. A new step name,
    /// or a fraction below the last one after the step was finished, starts a new step.
    /// Returns `true` (never cancels), so it serves as the library's progress callback.
    pub fn report(&self, step: &str, fraction: f64) -> bool {
        self.started.get_or_init(|| {
            if let Some(bar) = &self.bar {
                bar.set_style(running_style());
                bar.reset_elapsed();
            }
            Instant::now()
        });
        let Ok(mut current) = self.step.lock() else {
            return true;
        };
        let restarted = current.logged && fraction < current.fraction;
        if current.name != step || restarted {
            current.name = step.to_string();
            current.fraction = 0.0;
            current.logged = false;
            current.started = Some(Instant::now());
            if let Some(bar) = &self.bar {
                bar.set_message(step.to_string());
            }
        }
        current.fraction = fraction;
        if let Some(bar) = &self.bar {
            bar.set_position((fraction.clamp(0.0, 1.0) * BAR_STEPS as f64).round() as u64);
        }
        if fraction >= 1.0 && !current.logged {
            current.logged = true;
            let seconds = current.started.map_or(0.0, |t| t.elapsed().as_secs_f64());
            let label = current.finish(step);
            self.reporter
                .log(&step_line(self.position(), &self.name, &label, seconds));
        }
        true
    }

    /// This stage's number and the run's number of stages.
    fn position(&self) -> (usize, usize) {
        (self.number, self.reporter.total())
    }

    /// Shows `done` of `total` items of the step `step` finished.
    pub fn count(&self, step: &str, done: usize, total: usize) {
        self.report(step, done as f64 / total.max(1) as f64);
    }

    /// Seconds since the stage's first report (0 before it).
    pub fn elapsed(&self) -> f64 {
        self.started
            .get()
            .map_or(0.0, |t| t.elapsed().as_secs_f64())
    }

    /// Ends the stage, leaving `summary` on its line.
    pub fn finish(&self, summary: &str) {
        self.started.get_or_init(Instant::now);
        match &self.bar {
            Some(bar) => {
                bar.set_style(running_style());
                bar.set_position(BAR_STEPS);
                bar.finish_with_message(summary.to_string());
            }
            None => {
                let finished = self.reporter.finished.fetch_add(1, Ordering::Relaxed) + 1;
                self.reporter.log(&finish_line(
                    self.position(),
                    &self.name,
                    (self.elapsed(), summary),
                    (finished, self.reporter.elapsed()),
                ));
            }
        }
    }
}

impl Step {
    /// Records `step` as finished; its label, numbered when the stage finished it before.
    fn finish(&mut self, step: &str) -> String {
        let before = self.finished.iter().filter(|s| *s == step).count();
        self.finished.push(step.to_string());
        match before {
            0 => step.to_string(),
            n => format!("{step} #{}", n + 1),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_restart_on_a_new_name_or_after_finishing() {
        let reporter = Reporter::new(Display::Quiet);
        let stage = reporter.stage("fat");
        let state = |stage: &Stage| {
            let s = stage.step.lock().unwrap();
            (s.name.clone(), s.fraction, s.logged)
        };
        assert!(stage.report("cage", 0.5));
        assert_eq!(state(&stage), ("cage".into(), 0.5, false));
        stage.report("cage", 1.0);
        assert_eq!(state(&stage), ("cage".into(), 1.0, true));
        // The target's cage: the same step name again from zero.
        stage.report("cage", 0.0);
        assert_eq!(state(&stage), ("cage".into(), 0.0, false));
        stage.report("map", 0.3);
        stage.report("map", 0.2); // a late report from another worker
        assert_eq!(state(&stage), ("map".into(), 0.2, false));
        stage.count("pictures", 3, 4);
        assert_eq!(state(&stage), ("pictures".into(), 0.75, false));
        assert!(stage.elapsed() > 0.0);
        assert_eq!(reporter.stage("not started").elapsed(), 0.0);
        stage.finish("done");
    }

    #[test]
    fn lines_say_which_stage_of_how_many_what_finished_and_how_long_it_took() {
        assert_eq!(
            step_line((3, 8), "fat", "repair", 3.1234),
            "[3/8] fat: repair done in 3.12 s"
        );
        assert_eq!(
            finish_line((3, 8), "fat", (26.84, "fit mean 0.226%"), (4, 27.51)),
            "[3/8] fat finished in 26.8 s: fit mean 0.226% (4 of 8 stages done, 27.5 s)"
        );
        let reporter = Reporter::new(Display::Quiet);
        let stages: Vec<Stage> = ["load", "template", "fat"]
            .iter()
            .map(|n| reporter.stage(n))
            .collect();
        assert_eq!(stages[0].position(), (1, 3));
        assert_eq!(stages[2].position(), (3, 3));
        let mut step = Step::default();
        assert_eq!(step.finish("cage"), "cage");
        assert_eq!(step.finish("map"), "map");
        assert_eq!(step.finish("cage"), "cage #2");
    }

    #[test]
    fn the_callback_is_shareable_across_threads() {
        let reporter = Reporter::new(Display::Quiet);
        let stage = reporter.stage("map");
        let callback = |step: &str, fraction: f64| stage.report(step, fraction);
        let progress = cagecast::progress::Progress::new(&callback);
        std::thread::scope(|scope| {
            for k in 0..4 {
                scope.spawn(move || progress.report("map", f64::from(k) / 4.0));
            }
        });
        assert_eq!(progress.report("map", 1.0), Ok(()));
        assert!(stage.step.lock().unwrap().logged);
    }
}
