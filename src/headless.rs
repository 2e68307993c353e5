//! `--headless`: run a case to its end time and write probes, profiles and a summary.

use crate::analysis::probes::{self, ProbeRow, Reference};
use crate::case::{Case, Geometry, Physics, TimeStepLimits};
use crate::scenario;
use crate::sph::{Divergence, Indicators, Real, Solver};
use anyhow::Context;
use serde::Serialize;
use std::fs::{self, File};
use std::io::{BufWriter, Write};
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
}

/// How a run ended.
#[derive(Clone, Debug, Serialize, PartialEq)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum Status {
    Completed,
    Diverged { diagnosis: String, step: u64, time: Real, particle: usize, quantity: String },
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
    pub final_indicators: IndicatorsOut,
    pub reference: Option<String>,
    /// Largest |u_p2 − u_p2_ref| over the probe rows, in units of the velocity scale.
    pub max_u_p2_error: Option<Real>,
    pub frames_written: usize,
    /// The animated PNG of the frames, when asked for.
    pub animation: Option<PathBuf>,
    #[serde(flatten)]
    pub status: Status,
}

#[derive(Clone, Copy, Debug, Serialize)]
pub struct Particles {
    pub fluid: usize,
    pub wall: usize,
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

/// A CSV file written row by row and flushed after each row, so a killed run leaves whole rows.
pub struct CsvWriter {
    out: BufWriter<File>,
    columns: usize,
}

impl CsvWriter {
    pub fn create(path: &Path, header: &[&str]) -> anyhow::Result<Self> {
        let file = File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
        let mut w = Self { out: BufWriter::new(file), columns: header.len() };
        writeln!(w.out, "{}", header.join(","))?;
        w.out.flush()?;
        Ok(w)
    }

    pub fn row(&mut self, values: &[Real]) -> anyhow::Result<()> {
        debug_assert_eq!(values.len(), self.columns);
        let line: Vec<String> = values.iter().map(|v| format!("{v:.9e}")).collect();
        writeln!(self.out, "{}", line.join(","))?;
        self.out.flush()?;
        Ok(())
    }
}

/// Writes `contents` to `path` through a temporary file and a rename, so readers never see half a file.
pub fn write_atomic(path: &Path, contents: &[u8]) -> anyhow::Result<()> {
    let tmp = path.with_extension("tmp");
    fs::write(&tmp, contents).with_context(|| format!("cannot write {}", tmp.display()))?;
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

/// Error of a run: bad output folder / I/O (exit 2 before the run, 1 during), or divergence (exit 3).
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("{0:#}")]
    Output(anyhow::Error),
    #[error("{0}")]
    Diverged(Box<Divergence>, Box<Summary>),
    #[error("{0:#}")]
    Io(anyhow::Error),
}

/// Runs a validated case to its end time, writing into `opts.out`.
pub fn run(case: &Case, opts: &RunOptions, mut progress: impl FnMut(Real)) -> Result<Summary, RunError> {
    prepare_output(&opts.out, &case.name, opts.overwrite).map_err(RunError::Output)?;
    let started = Instant::now();
    let mut solver = scenario::build(case);
    let mut reference = Reference::for_case(case);
    let initial_mass = solver.total_mass();
    let io = RunError::Io;

    let first = probes::probes(case, &solver, reference.as_ref());
    let header: Vec<&str> = first.values.iter().map(|(n, _)| *n).collect();
    let mut probe_csv = CsvWriter::create(&opts.out.join("probes.csv"), &header).map_err(io)?;
    let write_probe =
        |w: &mut CsvWriter, row: &ProbeRow| w.row(&row.values.iter().map(|(_, v)| *v).collect::<Vec<_>>());
    write_probe(&mut probe_csv, &first).map_err(io)?;
    let channel_height = match case.geometry() {
        Geometry::Channel(c) => Some(c.height),
        Geometry::Pipe(p) => Some(p.radius),
        Geometry::Drop(_) => None,
    };
    let mut profile_csv = match channel_height {
        Some(_) => Some(
            CsvWriter::create(
                &opts.out.join("profiles.csv"),
                &["t", "y", "u", "tau_xy", "tau_xx", "tau_yy", "u_ref"],
            )
            .map_err(io)?,
        ),
        None => None,
    };
    let mut frames = match &opts.frames {
        Some(settings) => {
            Some(crate::render::FrameWriter::new(&opts.out, settings.clone(), case).map_err(io)?)
        }
        None => None,
    };
    if let Some(f) = frames.as_mut() {
        f.write(&solver).map_err(io)?;
    }
    let mut vtk = match case.output.vtk {
        true => Some(crate::vtk::VtkWriter::new(&opts.out).map_err(io)?),
        false => None,
    };
    if let Some(v) = vtk.as_mut() {
        v.write(&solver, case).map_err(io)?;
    }

    let dt = solver.params.dt;
    let n_steps = case.steps();
    let probe_every = ((case.output.probe_interval / dt).round() as u64).max(1);
    let frame_every = ((case.output.frame_interval / dt).round() as u64).max(1);
    let mut profile_times: Vec<Real> = case.output.profile_times.clone();
    profile_times.sort_by(Real::total_cmp);
    let mut next_profile = 0;
    let mut max_err: Option<Real> = None;
    let u_scale = case.physics().velocity_scale;
    let track = |row: &ProbeRow, max_err: &mut Option<Real>| {
        if let (Some(u), Some(r)) = (row.get("u_p2"), row.get("u_p2_ref")) {
            let e = (u - r).abs() / u_scale;
            *max_err = Some(max_err.map_or(e, |m: Real| m.max(e)));
        }
    };
    track(&first, &mut max_err);

    let mut status = Status::Completed;
    let mut divergence = None;
    while solver.step < n_steps {
        if let Err(d) = solver.advance() {
            status = Status::Diverged {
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
