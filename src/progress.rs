//! One progress and cancel type that every long stage reports through.
//!
//! The callback receives a stage name and the completed fraction of that stage in [0, 1]
//! and returns `false` to cancel. It may be called from several worker threads at once,
//! so it must be `Sync`. Reports are throttled by the caller of [`Progress::report`] only
//! in the sense that stages report at coarse steps; the callback should be cheap.

/// The long call was cancelled by its progress callback; no output was produced.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cancelled;

impl std::fmt::Display for Cancelled {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("cancelled by the progress callback")
    }
}

impl std::error::Error for Cancelled {}

/// A progress report: stage and fraction in, false to cancel.
type Callback<'a> = dyn Fn(&str, f64) -> bool + Sync + 'a;

/// A borrowed progress callback, or none.
#[derive(Clone, Copy, Default)]
pub struct Progress<'a> {
    callback: Option<&'a Callback<'a>>,
}

impl<'a> Progress<'a> {
    /// No reporting and no cancellation.
    pub fn none() -> Self {
        Progress { callback: None }
    }

    /// Reports through `callback(stage, fraction)`; returning `false` cancels.
    pub fn new(callback: &'a (dyn Fn(&str, f64) -> bool + Sync)) -> Self {
        Progress {
            callback: Some(callback),
        }
    }

    /// Reports that `stage` is `fraction` done; `Err(Cancelled)` if the callback asks to stop.
    pub fn report(&self, stage: &str, fraction: f64) -> Result<(), Cancelled> {
        match self.callback {
            Some(callback) if !callback(stage, fraction.clamp(0.0, 1.0)) => Err(Cancelled),
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn none_never_cancels() {
        assert_eq!(Progress::none().report("x", 0.5), Ok(()));
    }

    #[test]
    fn callback_false_cancels_and_fraction_is_clamped() {
        let seen = std::sync::Mutex::new(Vec::new());
        let callback = |stage: &str, fraction: f64| {
            seen.lock().unwrap().push((stage.to_string(), fraction));
            fraction < 1.0
        };
        let progress = Progress::new(&callback);
        assert_eq!(progress.report("bind", -3.0), Ok(()));
        assert_eq!(progress.report("bind", 7.0), Err(Cancelled));
        assert_eq!(
            *seen.lock().unwrap(),
            vec![("bind".to_string(), 0.0), ("bind".to_string(), 1.0)]
        );
    }
}
