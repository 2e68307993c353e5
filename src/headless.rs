//! `--headless`: run a case to its end time and write probes, profiles and a summary.

use crate::analysis::probes::{self, ProbeRow, Reference};
use crate::case::{Case, Geometry, Physics, TimeStepLimits};
use crate::checkpoint::{Checkpoint, RunProgress};
use crate::scenario;
use crate::sph::{Divergence, Indicators, Real, Solver};
use crate::vtk::VtkWriter;
use anyhow::Context;
use serde::Serialize;
use std::fs::{self, File};
use std::io::Write;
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
    pub peak_heap_bytes: usize,
    pub peak_heap_bytes_per_particle: Real,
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

/// A CSV file written row by row, each row whole on disk before the next: a killed run leaves
/// whole rows, and a row that cannot be written (disk full, a file-size limit) is taken back, so
/// the file keeps every row before it and no part of it.
pub struct CsvWriter {
    file: File,
    path: PathBuf,
    /// Bytes of whole rows written.
    len: u64,
    columns: usize,
}

impl CsvWriter {
    /// Continues a file whose rows so far are `text` (header included): writes them, then appends.
    pub fn resume(path: &Path, text: &str) -> anyhow::Result<Self> {
        let columns = text.lines().next().map_or(0, |h| h.split(',').count());
        let file = File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
        let mut w = Self { file, path: path.to_path_buf(), len: 0, columns };
        w.append(text)?;
        Ok(w)
    }

    pub fn create(path: &Path, header: &[&str]) -> anyhow::Result<Self> {
        let mut w = Self::resume(path, "")?;
        w.columns = header.len();
        w.append(&format!("{}\n", header.join(",")))?;
        Ok(w)
    }

    pub fn row(&mut self, values: &[Real]) -> anyhow::Result<()> {
        debug_assert_eq!(values.len(), self.columns);
        let line: Vec<String> = values.iter().map(|v| format!("{v:.9e}")).collect();
        self.append(&(line.join(",") + "\n"))
    }

    fn append(&mut self, text: &str) -> anyhow::Result<()> {
        match self.file.write_all(text.as_bytes()) {
            Ok(()) => {
                self.len += text.len() as u64;
                Ok(())
            }
            Err(e) => {
                let _ = self.file.set_len(self.len); // take back the part of the row that got out
                Err(anyhow::Error::new(e).context(format!("cannot write {}", self.path.display())))
            }
        }
    }
}

/// Writes `contents` to `path` through a temporary file and a rename, so readers never see half a file.
pub fn write_atomic(path: &Path, contents: &[u8]) -> anyhow::Result<()> {
    let tmp = path.with_extension("tmp");
    if let Err(e) = fs::write(&tmp, contents) {
        let _ = fs::remove_file(&tmp);
        return Err(anyhow::Error::new(e).context(format!("cannot write {}", path.display())));
    }
    fs::rename(&tmp, path).with_context(|| format!("cannot rename {} to {}", tmp.display(), path.display()))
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
    prepare_output(&opts.out, &case.name, opts.overwrite).map_err(RunError::Output)?;
    let started = Instant::now();
    let heap_before = crate::bench::memory::reset_peak();
    let io = RunError::Io;
    let (mut solver, mut reference, resumed) = match start {
        Start::Initial => (scenario::build(case), Reference::for_case(case), None),
        Start::Checkpoint(cp) => {
            let (solver, reference, run) = cp.resume(case);
            (solver, reference, Some(run))
        }
    };
    let initial_mass = resumed.as_ref().map_or_else(|| solver.total_mass(), |r| r.initial_mass);
    let u_scale = case.physics().velocity_scale;
    let mut max_err: Option<Real> = resumed.as_ref().and_then(|r| r.max_u_p2_error);
    let track = |row: &ProbeRow, max_err: &mut Option<Real>| {
        if let (Some(u), Some(r)) = (row.get("u_p2"), row.get("u_p2_ref")) {
            let e = (u - r).abs() / u_scale;
            *max_err = Some(max_err.map_or(e, |m: Real| m.max(e)));
        }
    };
    let write_probe =
        |w: &mut CsvWriter, row: &ProbeRow| w.row(&row.values.iter().map(|(_, v)| *v).collect::<Vec<_>>());

    let probes_path = opts.out.join("probes.csv");
    let mut probe_csv = match &resumed {
        None => {
            let first = probes::probes(case, &solver, reference.as_ref());
            let header: Vec<&str> = first.values.iter().map(|(n, _)| *n).collect();
            let mut w = CsvWriter::create(&probes_path, &header).map_err(io)?;
            write_probe(&mut w, &first).map_err(io)?;
            track(&first, &mut max_err);
            w
        }
        Some(r) => CsvWriter::resume(&probes_path, &r.probes_csv).map_err(io)?,
    };
    let channel_height = match case.geometry() {
        Geometry::Channel(c) => Some(c.height),
        Geometry::Pipe(p) => Some(p.radius),
        Geometry::Drop(_) => None,
    };
    let profiles_path = opts.out.join("profiles.csv");
    let mut profile_csv = match (channel_height, resumed.as_ref().and_then(|r| r.profiles_csv.as_ref())) {
        (None, _) => None,
        (Some(_), Some(text)) => Some(CsvWriter::resume(&profiles_path, text).map_err(io)?),
        (Some(_), None) => Some(
            CsvWriter::create(&profiles_path, &["t", "y", "u", "tau_xy", "tau_xx", "tau_yy", "u_ref"])
                .map_err(io)?,
        ),
    };
    let frames_before = resumed.as_ref().map_or(0, |r| r.frames_written);
    let mut frames = match &opts.frames {
        Some(settings) => Some(
            crate::render::FrameWriter::resume(&opts.out, settings.clone(), case, frames_before)
                .map_err(io)?,
        ),
        None => None,
    };
    let mut vtk = match (case.output.vtk, &resumed) {
        (false, _) => None,
        (true, None) => Some(VtkWriter::new(&opts.out).map_err(io)?),
        (true, Some(r)) => Some(VtkWriter::resume(&opts.out, r.vtk_series.clone()).map_err(io)?),
    };
    if resumed.is_none() {
        if let Some(f) = frames.as_mut() {
            f.write(&solver).map_err(io)?;
        }
        if let Some(v) = vtk.as_mut() {
            v.write(&solver, case).map_err(io)?;
        }
    }

    let dt = solver.params.dt;
    let n_steps = case.steps();
    let every = |interval: Real| ((interval / dt).round() as u64).max(1);
    let (probe_every, frame_every) = (every(case.output.probe_interval), every(case.output.frame_interval));
    let checkpoint_every = case.output.checkpoint_interval.map(every);
    let checkpoint_path = opts.out.join("checkpoint.bin");
    let mut profile_times: Vec<Real> = case.output.profile_times.clone();
    profile_times.sort_by(Real::total_cmp);
    let mut next_profile = resumed.as_ref().map_or(0, |r| r.next_profile);

    let mut status = Outcome::Completed;
    let mut divergence = None;
    while solver.step < n_steps {
        if let Err(d) = solver.advance() {
            status = Outcome::Diverged {
                diagnosis: d.to_string(),
                step: d.step,
                time: d.time,
                particle: d.particle,
                quantity: format!("{:?}", d.quantity),
            };
            divergence = Some(d);
            break;
        }
        let last = solver.step == n_steps;
        if solver.step.is_multiple_of(probe_every) || last {
            if let Some(r) = reference.as_mut() {
                r.advance_to(solver.time);
            }
            let row = probes::probes(case, &solver, reference.as_ref());
            track(&row, &mut max_err);
            write_probe(&mut probe_csv, &row).map_err(io)?;
            progress(solver.time);
        }
        while let (Some(h), Some(&t)) = (channel_height, profile_times.get(next_profile)) {
            if solver.time + 0.5 * dt < t {
                break;
            }
            if let Some(r) = reference.as_mut() {
                r.advance_to(solver.time);
            }
            let w = profile_csv.as_mut().ok_or_else(|| io(anyhow::anyhow!("no profile file")))?;
            for [y, u, xy, xx, yy] in probes::channel_profile(&solver, h, 40) {
                let u_ref = reference.as_ref().map_or(Real::NAN, |r| r.u(y, solver.time));
                w.row(&[solver.time, y, u, xy, xx, yy, u_ref]).map_err(io)?;
            }
            next_profile += 1;
        }
        if solver.step.is_multiple_of(frame_every) || last {
            if let Some(f) = frames.as_mut() {
                f.write(&solver).map_err(io)?;
            }
            if let Some(v) = vtk.as_mut() {
                v.write(&solver, case).map_err(io)?;
            }
        }
        let stop = opts.stop_at.is_some_and(|t| solver.time + 0.5 * dt >= t) && !last;
        let due = checkpoint_every.is_some_and(|k| solver.step.is_multiple_of(k) || last);
        if stop || due {
            let read = |path: &Path| {
                fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))
            };
            let run = RunProgress {
                probes_csv: read(&probes_path).map_err(io)?,
                profiles_csv: match profile_csv {
                    Some(_) => Some(read(&profiles_path).map_err(io)?),
                    None => None,
                },
                next_profile,
                max_u_p2_error: max_err,
                initial_mass,
                frames_written: frames.as_ref().map_or(frames_before, |f| f.written()),
                vtk_series: vtk.as_ref().map_or_else(Vec::new, |v| v.series().to_vec()),
                reference: reference.as_ref().and_then(Reference::saved),
            };
            let checkpoint = Checkpoint::new(case, &solver, run).map_err(|e| io(e.into()))?;
            checkpoint.write(&checkpoint_path).map_err(io)?;
        }
        if stop {
            status = Outcome::Stopped { checkpoint: checkpoint_path.clone() };
            break;
        }
    }

    let animation = match (&frames, opts.animate) {
        (Some(f), true) => {
            let path = opts.out.join("animation.png");
            crate::render::write_animation(&f.paths(), &path).map_err(io)?;
            Some(path)
        }
        _ => None,
    };
    let summary = Summary {
        case_name: case.name.clone(),
        case: case.clone(),
        physics: case.physics(),
        dt,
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
        mass: MassBalance { initial: initial_mass, r#final: solver.total_mass() },
        memory: {
            let peak = crate::bench::memory::peak().saturating_sub(heap_before);
            MemoryUse {
                estimated_bytes: case.memory_estimate(),
                peak_heap_bytes: peak,
                peak_heap_bytes_per_particle: peak as Real / solver.n_fluid().max(1) as Real,
            }
        },
        final_indicators: solver.indicators().into(),
        reference: reference.as_ref().map(|r| r.name().to_string()),
        max_u_p2_error: max_err,
        frames_written: frames.as_ref().map_or(0, |f| f.written()),
        animation,
        status,
    };
    let json = serde_json::to_string_pretty(&summary).map_err(|e| io(e.into()))?;
    write_atomic(&opts.out.join("summary.json"), json.as_bytes()).map_err(io)?;
    match divergence {
        Some(d) => Err(RunError::Diverged(Box::new(d), Box::new(summary))),
        None => Ok(summary),
    }
}

/// Runs a case in memory (no files), returning the solver at the end or the divergence.
pub fn simulate(case: &Case, mut each_step: impl FnMut(&Solver)) -> Result<Solver, Box<Divergence>> {
    let mut solver = scenario::build(case);
    let n_steps = case.steps();
    while solver.step < n_steps {
        solver.advance().map_err(Box::new)?;
        each_step(&solver);
    }
    Ok(solver)
}
