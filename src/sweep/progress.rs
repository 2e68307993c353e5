//! Progress of long batch work (sweeps, figures): one bar per run in flight and one for the whole.

use crate::Real;
use std::time::Instant;

/// Progress of long work: one bar per run in flight and one for the whole, with the time left.
/// Drawn only on a terminal; log lines go to stderr either way.
#[derive(Clone)]
pub struct Progress {
    multi: indicatif::MultiProgress,
    overall: indicatif::ProgressBar,
    started: Instant,
}

/// Bar resolution: thousandths of a run.
const STEPS_PER_RUN: u64 = 1000;

impl Progress {
    /// Progress of `runs` runs of equal weight.
    pub fn new(runs: u64) -> Self {
        let multi = indicatif::MultiProgress::new();
        let overall = multi.add(indicatif::ProgressBar::new(runs * STEPS_PER_RUN));
        overall.set_style(
            indicatif::ProgressStyle::with_template(
                "{prefix:>14} {bar:40} {percent:>3}%  {elapsed} elapsed, ~{eta} left",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        overall.set_prefix("all runs");
        Self { multi, overall, started: Instant::now() }
    }

    /// A line above the bars (or on stderr where there are none), with the time since the start.
    pub fn log(&self, message: &str) {
        let line = format!("{message} ({:.0} s)", self.started.elapsed().as_secs_f64());
        if self.multi.is_hidden() {
            eprintln!("{line}");
        } else {
            let _ = self.multi.println(line);
        }
    }

    /// Runs `work` with a bar labelled `label`; `work` reports the fraction done in [0, 1].
    pub fn run<T>(&self, label: &str, work: impl FnOnce(&mut dyn FnMut(Real)) -> T) -> T {
        let bar = self.multi.insert_before(&self.overall, indicatif::ProgressBar::new(STEPS_PER_RUN));
        bar.set_style(
            indicatif::ProgressStyle::with_template("{prefix:>14} {bar:40} {percent:>3}%")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar.set_prefix(label.to_string());
        let mut done = 0;
        let result = work(&mut |fraction: Real| {
            let now = ((fraction.clamp(0.0, 1.0) * STEPS_PER_RUN as Real) as u64).max(done);
            self.overall.inc(now - done);
            bar.set_position(now);
            done = now;
        });
        self.overall.inc(STEPS_PER_RUN - done);
        bar.finish_and_clear();
        result
    }

    pub fn finish(&self) {
        self.overall.finish_and_clear();
    }
}
