//! `--headless`: run a case to its end time and write probes, profiles and a summary.

use crate::analysis::probes::{self, ProbeRow, Reference};
use crate::case::{Case, Physics, TimeStepLimits};
use crate::output::checkpoint::{Checkpoint, RunProgress};
use crate::output::vtk::VtkWriter;
use crate::output::{CsvWriter, write_atomic};
use crate::run::{Advanced, Run};
use crate::sph::{Divergence, Indicators, Real};
use anyhow::Context;
use serde::Serialize;
use std::fs;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Where and what to write.
#[derive(Clone, Debug)]
pub struct RunOptions {
    pub out: PathBuf,
    /// Replace the results of another case in `out`.
    pub overwrite: bool,
    pub frames: Option<crate::render::FrameSettings>,
    /// Join the frames into `animation.png` (an animated PNG) at the end.
    pub animate: bool,
    /// Stop at this simulated time with a checkpoint (`checkpoint.bin`) instead of at the end.
    pub stop_at: Option<Real>,
}

/// How a run ended.
#[derive(Clone, Debug, Serialize, PartialEq)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum Outcome {
    Completed,
    Diverged {
        diagnosis: String,
        step: u64,
        time: Real,
        particle: usize,
        quantity: String,
    },
    /// Stopped at `--stop-at` with a checkpoint to continue from (`--restart`).
    Stopped {
        checkpoint: PathBuf,
    },
}

/// `summary.json`.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub case_name: String,
    pub case: Case,
    pub physics: Physics,
    pub dt: Real,
    pub dt_limits: TimeStepLimits,
    pub particles: Particles,
    pub steps: u64,
    pub simulated_time: Real,
    pub wall_time_s: Real,
    pub threads: usize,
    pub stage_seconds: Vec<(String, Real)>,
    pub mass: MassBalance,
    pub memory: MemoryUse,
    pub final_indicators: IndicatorsOut,
    pub reference: Option<String>,
    /// Largest |u_p2 − u_p2_ref| over the probe rows, in units of the velocity scale.
    pub max_u_p2_error: Option<Real>,
    pub frames_written: usize,
    /// The animated PNG of the frames, when asked for.
    pub animation: Option<PathBuf>,
    #[serde(flatten)]
    pub status: Outcome,
}

#[derive(Clone, Copy, Debug, Serialize)]
pub struct Particles {
    pub fluid: usize,
    pub wall: usize,
}

/// Heap memory: the case's estimate before the run, and the peak the run reached.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct MemoryUse {
    pub estimated_bytes: Real,
    /// `null` where the program does not count its heap ([`crate::memory`]).
    pub peak_heap_bytes: Option<usize>,
    pub peak_heap_bytes_per_particle: Option<Real>,
}

#[derive(Clone, Copy, Debug, Serialize)]
pub struct MassBalance {
    pub initial: Real,
    pub r#final: Real,
}

#[derive(Clone, Copy, Debug, Serialize)]
pub struct IndicatorsOut {
    pub density_deviation: Real,
    pub min_pair_distance_r0: Real,
    pub max_tau: Real,
    pub max_speed: Real,
}

impl From<Indicators> for IndicatorsOut {
    fn from(i: Indicators) -> Self {
        Self {
            density_deviation: i.density_deviation,
            min_pair_distance_r0: i.min_pair_distance,
            max_tau: i.max_tau,
            max_speed: i.max_speed,
        }
    }
}

/// Checks the output folder before anything runs: creatable, writable, and not holding another
/// case's results (unless `overwrite`).
pub fn prepare_output(out: &Path, case_name: &str, overwrite: bool) -> anyhow::Result<()> {
    if out.exists() && !out.is_dir() {
        anyhow::bail!("--out {}: exists and is not a folder", out.display());
    }
    let summary = out.join("summary.json");
    if summary.exists() && !overwrite {
        let text = fs::read_to_string(&summary).unwrap_or_default();
        let other = serde_json::from_str::<serde_json::Value>(&text)
            .ok()
            .and_then(|v| v.get("case_name").and_then(|n| n.as_str()).map(str::to_owned));
        match other {
            Some(name) if name == case_name => {
                eprintln!("note: replacing the earlier results of case '{name}' in {}", out.display())
            }
            _ => anyhow::bail!(
                "--out {}: holds the results of another run (case '{}'); choose another folder or pass --overwrite",
                out.display(),
                other.unwrap_or_else(|| "unknown".into())
            ),
        }
    }
    fs::create_dir_all(out).with_context(|| format!("--out {}: cannot create the folder", out.display()))?;
    let probe = out.join(".write-test");
    fs::write(&probe, b"ok")
        .with_context(|| format!("--out {}: the folder is not writable", out.display()))?;
    fs::remove_file(&probe).ok();
    Ok(())
}

/// Error of a run: a bad output folder (exit 2, before the run), divergence (exit 3), or a file
/// that could not be written during the run (exit 4; what was written before is intact).
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("{0:#}")]
    Output(anyhow::Error),
    #[error("{0}")]
    Diverged(Box<Divergence>, Box<Summary>),
    #[error("{0:#}")]
    Io(anyhow::Error),
}

/// Where a run starts: the case's initial state, or a checkpoint of that case.
pub enum Start {
    Initial,
    Checkpoint(Box<Checkpoint>),
}

/// Runs a validated case to its end time, writing into `opts.out`.
pub fn run(case: &Case, opts: &RunOptions, progress: impl FnMut(Real)) -> Result<Summary, RunError> {
    run_from(case, opts, Start::Initial, progress)
}

/// Runs a case from `start` to its end time (or to `opts.stop_at`), writing into `opts.out`. A run
/// resumed from a checkpoint writes the same files, byte for byte, as one that never stopped.
pub fn run_from(
    case: &Case,
    opts: &RunOptions,
    start: Start,
    mut progress: impl FnMut(Real),
) -> Result<Summary, RunError> {
    prepare_output(&opts.out, case.name(), opts.overwrite).map_err(RunError::Output)?;
    let started = Instant::now();
    let heap_before = crate::memory::reset_peak();
    let io = RunError::Io;
    let (mut run, resumed) = match start {
        Start::Initial => (Run::new(case.clone()), None),
        Start::Checkpoint(cp) => {
            let (run, progress) = cp.resume(case.clone());
            (run, Some(progress))
        }
    };
    let mut files = Files::open(&mut run, opts, resumed).map_err(io)?;
    let ended = run.complete(|run| {
        if run.due(run.case.output().probe_interval) {
            progress(run.solver.time);
        }
        match files.after_step(run, opts.stop_at) {
            Ok(false) => ControlFlow::Continue(()),
            Ok(true) => ControlFlow::Break(None),
            Err(e) => ControlFlow::Break(Some(e)),
        }
    });
    let (status, divergence) = match ended {
        Advanced::Diverged(d) => (
            Outcome::Diverged {
                diagnosis: d.to_string(),
                step: d.step,
                time: d.time,
                particle: d.particle,
                quantity: format!("{:?}", d.quantity),
            },
            Some(d),
        ),
        Advanced::Broke(Some(e)) => return Err(io(e)),
        Advanced::Broke(None) => (Outcome::Stopped { checkpoint: files.checkpoint_path() }, None),
        Advanced::Steps | Advanced::Finished => (Outcome::Completed, None),
    };

    let animation = match (&files.frames, opts.animate) {
        (Some(f), true) => {
            let path = opts.out.join("animation.png");
            crate::output::png::write_animation(&f.paths(), &path).map_err(io)?;
            Some(path)
        }
        _ => None,
    };
    let solver = &run.solver;
    let summary = Summary {
        case_name: case.name().to_string(),
        case: case.clone(),
        physics: case.physics(),
        dt: solver.params.dt,
        dt_limits: case.time_step_limits(),
        particles: Particles { fluid: solver.n_fluid(), wall: solver.n_wall() },
        steps: solver.step,
        simulated_time: solver.time,
        wall_time_s: started.elapsed().as_secs_f64(),
        threads: rayon::current_num_threads(),
        stage_seconds: solver
            .timings
            .stages()
            .iter()
            .map(|(n, d)| (n.to_string(), d.as_secs_f64()))
            .collect(),
        mass: MassBalance { initial: files.initial_mass, r#final: solver.total_mass() },
        memory: {
            let peak = crate::memory::peak_since(heap_before);
            MemoryUse {
                estimated_bytes: case.memory_estimate(),
                peak_heap_bytes: peak,
                peak_heap_bytes_per_particle: peak.map(|p| p as Real / solver.n_fluid().max(1) as Real),
            }
        },
        final_indicators: solver.indicators().into(),
        reference: run.reference.as_ref().map(|r| r.name().to_string()),
        max_u_p2_error: files.max_u_p2_error,
        frames_written: files.frames.as_ref().map_or(0, |f| f.written()),
        animation,
        status,
    };
    let json = serde_json::to_string_pretty(&summary).map_err(|e| io(e.into()))?;
    write_atomic(&opts.out.join("summary.json"), json.as_bytes()).map_err(io)?;
    match divergence {
        Some(d) => Err(RunError::Diverged(d, Box::new(summary))),
        None => Ok(summary),
    }
}

/// The files of a headless run, written as the run goes: probes, profiles, frames, VTK and
/// checkpoints.
struct Files {
    out: PathBuf,
    probes: CsvWriter,
    /// The channel's height or the pipe's radius, and the profile file, for those geometries.
    profiles: Option<(Real, CsvWriter)>,
    /// Profile times still due, earliest first.
    profile_times: Vec<Real>,
    next_profile: usize,
    frames: Option<crate::output::png::FrameWriter>,
    frames_before: usize,
    vtk: Option<VtkWriter>,
    max_u_p2_error: Option<Real>,
    initial_mass: Real,
}

impl Files {
    /// Creates the files of a new run with their first rows and frames, or continues those of the
    /// run a checkpoint was written by.
    fn open(run: &mut Run, opts: &RunOptions, resumed: Option<RunProgress>) -> anyhow::Result<Self> {
        let out = opts.out.clone();
        let first = resumed.is_none().then(|| run.probes());
        let case = &run.case;
        let probes_path = out.join("probes.csv");
        let probes = match (&first, &resumed) {
            (Some(row), _) => {
                let header: Vec<&str> = row.values.iter().map(|(n, _)| *n).collect();
                CsvWriter::create(&probes_path, &header)?
            }
            (None, r) => CsvWriter::resume(&probes_path, r.as_ref().map_or("", |r| &r.probes_csv))?,
        };
        let height = case.flow().profile_span();
        let profiles_path = out.join("profiles.csv");
        let profiles = match (height, resumed.as_ref().and_then(|r| r.profiles_csv.as_ref())) {
            (None, _) => None,
            (Some(h), Some(text)) => Some((h, CsvWriter::resume(&profiles_path, text)?)),
            (Some(h), None) => Some((
                h,
                CsvWriter::create(&profiles_path, &["t", "y", "u", "tau_xy", "tau_xx", "tau_yy", "u_ref"])?,
            )),
        };
        let frames_before = resumed.as_ref().map_or(0, |r| r.frames_written);
        let frames = match &opts.frames {
            Some(settings) => {
                Some(crate::output::png::FrameWriter::resume(&out, settings.clone(), case, frames_before)?)
            }
            None => None,
        };
        let vtk = match (case.output().vtk, &resumed) {
            (false, _) => None,
            (true, None) => Some(VtkWriter::new(&out)?),
            (true, Some(r)) => Some(VtkWriter::resume(&out, r.vtk_series.clone())?),
        };
        let mut profile_times = case.output().profile_times.clone();
        profile_times.sort_by(Real::total_cmp);
        let mut files = Self {
            out,
            probes,
            profiles,
            profile_times,
            next_profile: resumed.as_ref().map_or(0, |r| r.next_profile),
            frames,
            frames_before,
            vtk,
            max_u_p2_error: resumed.as_ref().and_then(|r| r.max_u_p2_error),
            initial_mass: resumed.as_ref().map_or_else(|| run.solver.total_mass(), |r| r.initial_mass),
        };
        if let Some(row) = first {
            files.record(run, &row)?;
            files.write_frames(run)?;
        }
        Ok(files)
    }

    /// What is due after a step; true when the run is to stop here (at `stop_at`, with a checkpoint).
    fn after_step(&mut self, run: &mut Run, stop_at: Option<Real>) -> anyhow::Result<bool> {
        let o = &run.case.output();
        let (probe_interval, frame_interval, checkpoint_interval) =
            (o.probe_interval, o.frame_interval, o.checkpoint_interval);
        let dt = run.solver.params.dt;
        if run.due(probe_interval) {
            self.write_probes(run)?;
        }
        while let Some(&t) = self.profile_times.get(self.next_profile) {
            if self.profiles.is_none() || run.solver.time + 0.5 * dt < t {
                break;
            }
            self.write_profile(run)?;
            self.next_profile += 1;
        }
        if run.due(frame_interval) {
            self.write_frames(run)?;
        }
        let stop = stop_at.is_some_and(|t| run.solver.time + 0.5 * dt >= t) && !run.finished();
        if stop || checkpoint_interval.is_some_and(|i| run.due(i)) {
            self.write_checkpoint(run)?;
        }
        Ok(stop)
    }

    fn write_probes(&mut self, run: &mut Run) -> anyhow::Result<()> {
        let row = run.probes();
        self.record(run, &row)
    }

    /// Writes a probe row and tracks the largest |u_p2 − u_p2_ref|.
    fn record(&mut self, run: &Run, row: &ProbeRow) -> anyhow::Result<()> {
        if let (Some(u), Some(r)) = (row.get("u_p2"), row.get("u_p2_ref")) {
            let e = (u - r).abs() / run.case.physics().velocity_scale;
            self.max_u_p2_error = Some(self.max_u_p2_error.map_or(e, |m| m.max(e)));
        }
        self.probes.row(&row.values.iter().map(|(_, v)| *v).collect::<Vec<_>>())
    }

    fn write_profile(&mut self, run: &mut Run) -> anyhow::Result<()> {
        let Some((height, w)) = self.profiles.as_mut() else { return Ok(()) };
        run.advance_reference();
        let t = run.solver.time;
        for [y, u, xy, xx, yy] in probes::channel_profile(&run.solver, *height, 40) {
            let u_ref = run.reference.as_ref().map_or(Real::NAN, |r| r.u(y, t));
            w.row(&[t, y, u, xy, xx, yy, u_ref])?;
        }
        Ok(())
    }

    fn write_frames(&mut self, run: &Run) -> anyhow::Result<()> {
        if let Some(f) = self.frames.as_mut() {
            f.write(&run.solver)?;
        }
        if let Some(v) = self.vtk.as_mut() {
            v.write(&run.solver, &run.case)?;
        }
        Ok(())
    }

    fn checkpoint_path(&self) -> PathBuf {
        self.out.join("checkpoint.bin")
    }

    fn write_checkpoint(&self, run: &Run) -> anyhow::Result<()> {
        let read =
            |path: &Path| fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()));
        let progress = RunProgress {
            probes_csv: read(&self.out.join("probes.csv"))?,
            profiles_csv: match self.profiles {
                Some(_) => Some(read(&self.out.join("profiles.csv"))?),
                None => None,
            },
            next_profile: self.next_profile,
            max_u_p2_error: self.max_u_p2_error,
            initial_mass: self.initial_mass,
            frames_written: self.frames.as_ref().map_or(self.frames_before, |f| f.written()),
            vtk_series: self.vtk.as_ref().map_or_else(Vec::new, |v| v.series().to_vec()),
            reference: run.reference.as_ref().and_then(Reference::saved),
        };
        Checkpoint::new(&run.case, &run.solver, progress)?.write(&self.checkpoint_path())
    }
}
