//! Progress of the demo, `cage` and `retarget` on stderr: a bar per stage (its name, the library step it is in, the
//! step's share done and the stage's elapsed time) when stderr is a terminal, one plain line
//! per finished step otherwise ("[  1.2s] fat: map 100%"), nothing with `--quiet`.
//!
//! A [`Stage`] is fed by the library's [`cagecast::progress::Progress`] callback through
//! [`Stage::report`], which worker threads may call at once; it never cancels.

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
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
}

impl Reporter {
    pub fn new(display: Display) -> Reporter {
        let bars = (display == Display::Bars)
            .then(|| MultiProgress::with_draw_target(ProgressDrawTarget::stderr()));
        Reporter {
            display,
            started: Instant::now(),
            bars,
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
            bar,
            step: Mutex::new(Step::default()),
            started: OnceLock::new(),
        }
    }

    fn log(&self, line: &str) {
        if self.display == Display::Lines {
            eprintln!("[{:>6.1}s] {line}", self.elapsed());
        }
    }
}

/// A running stage's bar.
fn running_style() -> ProgressStyle {
    ProgressStyle::with_template(BAR_TEMPLATE)
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ")
}

/// The library step a stage is in and how far it got.
#[derive(Default)]
struct Step {
    name: String,
    fraction: f64,
    logged: bool,
}

/// One stage on the display; see the module documentation.
pub struct Stage<'r> {
    reporter: &'r Reporter,
    name: String,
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
            *current = Step {
                name: step.to_string(),
                fraction: 0.0,
                logged: false,
            };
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
            self.reporter.log(&format!("{}: {step} 100%", self.name));
        }
        true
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
            None => self.reporter.log(&format!(
                "{}: {summary} ({:.1} s)",
                self.name,
                self.elapsed()
            )),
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
