//! Sweeps: one case over the product of value lists. A sweep is a plan folder: `runs.tsv` lists one
//! run per row ([`Plan`]); each row runs on its own ([`run_row`], `ptt-sph sweep --run DIR ID`), in
//! this process, under Snakemake or in a Slurm array, and skips what is done or continues from its
//! last checkpoint; [`gather`] reads every row's folder back into `results.csv` and plots.

mod gather;
mod plan;
mod progress;

pub use gather::{Gathered, gather};
pub use plan::{Plan, Row, Vary};
pub use progress::Progress;

use crate::case::{Case, CaseError};
use crate::headless::{self, RunError, RunOptions, Start};
use crate::output::checkpoint::Checkpoint;
use crate::output::write_atomic;
use crate::render::FrameSettings;
use rayon::prelude::*;
use std::path::Path;

/// Why a sweep (or a run of it) failed: bad input (exit 2), a diverged run (exit 3), or output
/// (exit 4).
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{0}")]
    Invalid(CaseError),
    #[error("{0}")]
    Input(String),
    #[error("{0}")]
    Diverged(String),
    #[error("{0}")]
    Output(String),
}

/// The file in a run's folder that says how the run ended (`completed`, `diverged` or `failed`, and
/// on the next line why); written last, atomically, so that it exists only for a run that ended.
pub const STATUS_FILE: &str = "status.txt";

/// How a run of a sweep ended, as its status file says.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    Completed,
    Diverged(String),
    Failed(String),
    /// Started and stopped before its end (killed): its folder holds a checkpoint or partial files.
    Incomplete,
    NotRun,
}

impl Status {
    pub fn name(&self) -> &'static str {
        match self {
            Status::Completed => "completed",
            Status::Diverged(_) => "diverged",
            Status::Failed(_) => "failed",
            Status::Incomplete => "incomplete",
            Status::NotRun => "not-run",
        }
    }

    pub fn message(&self) -> &str {
        match self {
            Status::Diverged(m) | Status::Failed(m) => m,
            _ => "",
        }
    }

    /// The status of the run whose folder is `dir`.
    pub fn of(dir: &Path) -> Status {
        match std::fs::read_to_string(dir.join(STATUS_FILE)) {
            Ok(text) => {
                let (word, why) = text.split_once('\n').unwrap_or((text.as_str(), ""));
                let why = why.trim().to_string();
                match word.trim() {
                    "completed" => Status::Completed,
                    "diverged" => Status::Diverged(why),
                    _ => Status::Failed(why),
                }
            }
            Err(_) if dir.is_dir() => Status::Incomplete,
            Err(_) => Status::NotRun,
        }
    }

    fn write(&self, dir: &Path) -> anyhow::Result<()> {
        write_atomic(&dir.join(STATUS_FILE), format!("{}\n{}\n", self.name(), self.message()).as_bytes())
    }
}

/// One headless run of `case` into `dir` from its start (replacing an earlier run there), its
/// progress on a bar `label`.
pub fn run_case(
    case: &Case,
    dir: &Path,
    label: &str,
    frames: bool,
    progress: &Progress,
) -> Result<(), SweepError> {
    run_into(case, dir, label, frames, Start::Initial, progress)
}

fn run_into(
    case: &Case,
    dir: &Path,
    label: &str,
    frames: bool,
    start: Start,
    progress: &Progress,
) -> Result<(), SweepError> {
    let opts = RunOptions {
        out: dir.to_path_buf(),
        overwrite: true,
        frames: frames.then(FrameSettings::default),
        animate: false,
        stop_at: None,
    };
    let end = case.time().end;
    match progress.run(label, |report| headless::run_from(case, &opts, start, |t| report(t / end))) {
        Ok(_) => Ok(()),
        Err(RunError::Diverged(d, _)) => Err(SweepError::Diverged(format!("{label}: {d}"))),
        Err(e) => Err(SweepError::Output(format!("{label}: {e}"))),
    }
}

/// Whether `dir` holds a completed run of exactly `case` (its summary.json says so).
fn completed(dir: &Path, case: &Case) -> bool {
    let Ok(text) = std::fs::read_to_string(dir.join("summary.json")) else { return false };
    let Ok(summary) = serde_json::from_str::<serde_json::Value>(&text) else { return false };
    summary.get("status").and_then(|s| s.as_str()) == Some("completed")
        && serde_json::to_value(case).ok().as_ref() == summary.get("case")
}

/// What [`run_row`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Done {
    /// The row's folder already held its completed run.
    Skipped,
    /// Ran from the start, or on from the checkpoint at this step.
    Ran { resumed_at_step: Option<u64> },
}

/// Runs the row `id` of the plan in `dir` into `dir/runs/ID`: not at all where that folder holds the
/// completed run of the same case, on from its last checkpoint where it holds one of the same case,
/// and from the start otherwise. Writes the row's status file at the end, also when the run diverges
/// or a file cannot be written (and returns that error).
pub fn run_row(dir: &Path, id: &str, frames: bool, progress: &Progress) -> Result<Done, SweepError> {
    let plan = Plan::read(dir)?;
    let row = plan.row(id)?;
    let case = plan.case_of(row).map_err(SweepError::Invalid)?;
    let out = dir.join(row.dir());
    std::fs::create_dir_all(&out).map_err(|e| SweepError::Output(format!("{}: {e}", out.display())))?;
    // One process a run: a second --run of the row (a job left over from a killed workflow) would
    // write the same files. The lock goes with the process, also when it is killed.
    let lock = out.join(".lock");
    let held =
        std::fs::File::create(&lock).map_err(|e| SweepError::Output(format!("{}: {e}", lock.display())))?;
    if let Err(e) = held.try_lock() {
        return Err(SweepError::Input(format!(
            "run {id} is running in another process (it holds {}): {e}",
            lock.display()
        )));
    }
    let status = out.join(STATUS_FILE);
    if status.exists() {
        std::fs::remove_file(&status)
            .map_err(|e| SweepError::Output(format!("{}: {e}", status.display())))?;
    }
    let record = |s: Status| s.write(&out).map_err(|e| SweepError::Output(format!("{e:#}")));
    if completed(&out, &case) {
        progress.log(&format!("{id}: already completed"));
        record(Status::Completed)?;
        return Ok(Done::Skipped);
    }
    let checkpoint = out.join("checkpoint.bin");
    let resumed = Checkpoint::read(&checkpoint).ok().filter(|c| c.check_case(&checkpoint, &case).is_ok());
    let resumed_at_step = resumed.as_ref().map(|c| c.solver.step);
    if let Some(c) = &resumed {
        progress.log(&format!(
            "{id}: resuming from its checkpoint at t = {:.6} s (step {})",
            c.solver.time, c.solver.step
        ));
    }
    let start = resumed.map_or(Start::Initial, |c| Start::Checkpoint(Box::new(c)));
    match run_into(&case, &out, id, frames, start, progress) {
        Ok(()) => record(Status::Completed).map(|()| Done::Ran { resumed_at_step }),
        Err(e) => {
            let status = match &e {
                SweepError::Diverged(d) => Status::Diverged(d.clone()),
                other => Status::Failed(other.to_string()),
            };
            record(status)?;
            Err(e)
        }
    }
}

/// The result of an in-process sweep: the table gathered, and the first error of a run, if any
/// (every other run still ran).
pub struct Swept {
    pub gathered: Gathered,
    pub error: Option<SweepError>,
}

/// Plans the sweep into `out` (or extends the plan there), runs its rows in parallel in this process
/// and gathers them: what Snakemake does with the same plan, on one machine.
pub fn in_process(plan: &Plan, out: &Path, frames: bool, progress: &Progress) -> Result<Swept, SweepError> {
    let plan = plan.write(out)?;
    let results: Vec<Result<Done, SweepError>> =
        plan.rows.par_iter().map(|row| run_row(out, &row.id, frames, progress)).collect();
    let error = results.into_iter().find_map(Result::err);
    Ok(Swept { gathered: gather(out)?, error })
}
