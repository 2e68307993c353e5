//! The solver thread: owns the simulation, advances it, and publishes immutable frames.
//! The UI talks to it only through [`Command`]s; it never waits for the UI (frames are offered
//! with `try_send`, and probe samples that could not be delivered travel with the next frame).

use crate::analysis::probes::{ProbeRow, Reference};
use crate::case::{ArtificialStressSpec, Case, CaseError, Constitutive};
use crate::output::checkpoint::{Checkpoint, CheckpointError, RunProgress};
use crate::render::Snapshot;
use crate::run::{Advanced, Run};
use crate::sph::Real;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, TrySendError};
use std::time::{Duration, Instant};

/// The rheology and artificial stress a user can change while a run goes on.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelChange {
    pub constitutive: Constitutive,
    pub epsilon: Real,
    pub we: Real,
    pub re: Real,
    pub beta: Real,
    pub artificial_stress: ArtificialStressSpec,
}

impl ModelChange {
    pub fn of(case: &Case) -> Self {
        let m = case.model();
        Self {
            constitutive: m.constitutive,
            epsilon: m.epsilon.unwrap_or_default(),
            we: m.we.unwrap_or_default(),
            re: m.re,
            beta: m.beta.unwrap_or_default(),
            artificial_stress: case.artificial_stress().clone(),
        }
    }

    /// The case with this change applied, validated.
    pub fn apply_to(&self, case: &Case) -> Result<Case, crate::case::CaseError> {
        let a = &self.artificial_stress;
        let sets = [
            format!("model.constitutive={}", serde_name(&self.constitutive)),
            format!("model.epsilon={}", self.epsilon),
            format!("model.we={}", self.we),
            format!("model.re={}", self.re),
            format!("model.beta={}", self.beta),
            format!("artificial_stress.form={}", a.form),
            format!("artificial_stress.coefficient={}", a.coefficient),
            format!("artificial_stress.pair_weight={}", a.pair_weight),
        ];
        case.with_overrides(&sets)
    }
}

/// The case-file word of an enum value (its serde name).
fn serde_name(value: &impl serde::Serialize) -> String {
    serde_json::to_value(value).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default()
}

/// UI → solver.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Apply new parameters to the running simulation.
    SetModel(ModelChange),
    Pause,
    Resume,
    /// Advance one step (while paused).
    Step,
    /// Start over with the parameters in effect.
    Restart,
    /// Replace the case and start it.
    LoadCase(Box<Case>),
    /// Change r₀ and start over.
    SetSpacing(Real),
    /// Solver steps between published frames.
    SetStepsPerFrame(u32),
    /// Change the end time; a finished run goes on when it is raised.
    SetEndTime(Real),
    /// Write the run's state to a checkpoint file (the format of `--restart`).
    SaveState(PathBuf),
    /// Continue from a checkpoint file (one of the explorer's or of a headless run).
    LoadState(PathBuf),
}

/// One probe sample of the plots: the values of the flow's plotted columns
/// ([`crate::flow::plotted_columns`]) at time `t`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sample {
    pub t: Real,
    pub values: Vec<Option<Real>>,
}

/// Something the UI should show once.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// A new run started (restart, load, resolution).
    Started,
    /// Parameters were applied at simulated time t.
    Applied(Real),
    /// A command was refused; the run goes on unchanged.
    Refused(String),
    /// The run diverged and stopped.
    Diverged(String),
    /// Something was done that the user should see confirmed (a state saved).
    Done(String),
}

/// Solver → UI: an immutable picture of the simulation and what changed since the last one.
#[derive(Clone, Debug)]
pub struct Frame {
    pub snapshot: Arc<Snapshot>,
    pub case: Arc<Case>,
    /// Samples since the previous delivered frame.
    pub samples: Vec<Sample>,
    pub events: Vec<Event>,
    pub status: RunStatus,
}

/// Run status for the status bar.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunStatus {
    pub time: Real,
    pub step: u64,
    pub dt: Real,
    pub particles: usize,
    pub steps_per_s: Real,
    pub paused: bool,
    pub diverged: bool,
    /// The run reached its end time (raising it goes on).
    pub finished: bool,
    /// Mach number max|v|/c.
    pub mach: Real,
    /// Share of the step time per stage.
    pub stages: Vec<(&'static str, Real)>,
}

/// The plots' sample of a probe row taken at time `t`.
pub fn sample(case: &Case, t: Real, row: &ProbeRow) -> Sample {
    let columns = crate::flow::plotted_columns(case.flow().plots());
    Sample { t, values: columns.into_iter().map(|c| row.get(c)).collect() }
}

/// A run continued from a checkpoint file.
fn resumed(path: &Path) -> Result<Run, CheckpointError> {
    let checkpoint = Checkpoint::read(path)?;
    let case = checkpoint.case(path)?;
    Ok(checkpoint.resume(case).0)
}

/// Writes the run's state as a checkpoint (no files of a headless run travel with it).
fn save(run: &Run, path: &Path) -> anyhow::Result<()> {
    let progress = RunProgress {
        initial_mass: run.solver.total_mass(),
        reference: run.reference.as_ref().and_then(Reference::saved),
        ..RunProgress::default()
    };
    Checkpoint::new(&run.case, &run.solver, progress)?.write(path)
}

/// The solver thread's loop; returns when the UI side hangs up. It runs on a worker of the rayon
/// pool, so the solver's parallel loops start from a thread that takes part in them.
pub fn run(
    case: Case,
    commands: Receiver<Command>,
    frames: SyncSender<Frame>,
    repaint: impl Fn() + Send + 'static,
) {
    rayon::scope(|_| serve(case, commands, frames, repaint))
}

fn serve(case: Case, commands: Receiver<Command>, frames: SyncSender<Frame>, repaint: impl Fn()) {
    let mut run = Run::new(case);
    let mut paused = false;
    let mut diverged = false;
    let mut steps_per_frame: u32 = 20;
    let mut pending: Vec<Sample> = Vec::new();
    let mut events = vec![Event::Started];
    let mut rate = 0.0;
    let mut publish_now = true;
    loop {
        // Commands: block briefly while idle, never while running.
        let idle = paused || diverged;
        let first = if idle {
            match commands.recv_timeout(Duration::from_millis(50)) {
                Ok(c) => Some(c),
                Err(RecvTimeoutError::Timeout) => None,
                Err(RecvTimeoutError::Disconnected) => return,
            }
        } else {
            match commands.try_recv() {
                Ok(c) => Some(c),
                Err(std::sync::mpsc::TryRecvError::Empty) => None,
                Err(std::sync::mpsc::TryRecvError::Disconnected) => return,
            }
        };
        let mut single_step = false;
        let batch: Vec<Command> =
            first.into_iter().chain(std::iter::from_fn(|| commands.try_recv().ok())).collect();
        // A run to start once the batch is read: however many restarts and loads a batch holds
        // (a hand faster than the solver), one run is built.
        let mut fresh: Option<Case> = None;
        for cmd in superseded_dropped(batch) {
            publish_now = true;
            // The case a command works on: the one about to start, else the running one.
            let current = fresh.as_ref().unwrap_or(&run.case).clone();
            let mut start = |c: Result<Case, CaseError>, events: &mut Vec<Event>| match c
                .and_then(|c| fits_explorer(&c).map(|()| c))
            {
                Ok(c) => fresh = Some(c),
                Err(e) => events.push(Event::Refused(e.to_string())),
            };
            match cmd {
                Command::SetModel(change) => match change.apply_to(&current) {
                    Ok(case) if fresh.is_some() => fresh = Some(case),
                    Ok(case) => {
                        run.retune(case);
                        events.push(Event::Applied(run.solver.time));
                    }
                    Err(e) => events.push(Event::Refused(e.to_string())),
                },
                Command::Pause => paused = true,
                Command::Resume => paused = false,
                Command::Step => single_step = true,
                Command::Restart => start(Ok(current), &mut events),
                Command::LoadCase(case) => start(Ok(*case), &mut events),
                Command::SetSpacing(r0) => {
                    start(current.with_overrides(&[format!("discretisation.spacing={r0}")]), &mut events)
                }
                Command::SetStepsPerFrame(n) => steps_per_frame = n.max(1),
                Command::SetEndTime(t) => match current.with_overrides(&[format!("time.end={t}")]) {
                    Ok(c) if fresh.is_some() => fresh = Some(c),
                    Ok(c) => run.case = c,
                    Err(e) => events.push(Event::Refused(e.to_string())),
                },
                Command::SaveState(path) => events.push(match save(&run, &path) {
                    Ok(()) => Event::Done(format!(
                        "saved the state at t = {:.5} s to {}",
                        run.solver.time,
                        path.display()
                    )),
                    Err(e) => Event::Refused(format!("{e:#}")),
                }),
                Command::LoadState(path) => match resumed(&path) {
                    Ok(r) => {
                        run = r;
                        fresh = None;
                        diverged = false;
                        pending.clear();
                        events.push(Event::Started);
                        events.push(Event::Done(format!("continuing from {}", path.display())));
                    }
                    Err(e) => events.push(Event::Refused(e.to_string())),
                },
            }
        }
        if let Some(case) = fresh {
            run = Run::new(case);
            diverged = false;
            pending.clear();
            events.push(Event::Started);
        }
        let steps = if diverged {
            0
        } else if single_step {
            1
        } else if paused {
            0
        } else {
            steps_per_frame
        };
        if steps > 0 && !run.finished() {
            let started = Instant::now();
            let ended = run.advance(u64::from(steps), |r| {
                if r.due(r.case.output().probe_interval) {
                    let row = r.probes();
                    pending.push(sample(&r.case, r.solver.time, &row));
                }
                ControlFlow::<()>::Continue(())
            });
            if let Advanced::Diverged(d) = ended {
                diverged = true;
                events.push(Event::Diverged(d.to_string()));
            }
            rate = steps as Real / started.elapsed().as_secs_f64().max(1e-9);
            publish_now = true;
        } else if !idle {
            std::thread::sleep(Duration::from_millis(20)); // finished: nothing to compute
        }
        if !publish_now {
            continue;
        }
        let frame = Frame {
            snapshot: Arc::new(Snapshot::of(&run.solver, &run.case)),
            case: Arc::new(run.case.clone()),
            samples: std::mem::take(&mut pending),
            events: std::mem::take(&mut events),
            status: status(&run, paused, diverged, rate),
        };
        match frames.try_send(frame) {
            Ok(()) => {
                publish_now = false;
                repaint();
            }
            Err(TrySendError::Full(f)) => {
                // The UI is behind: keep what it has not seen for the next frame.
                pending = f.samples;
                events = f.events;
            }
            Err(TrySendError::Disconnected(_)) => return,
        }
    }
}

/// The most fluid particles the explorer runs: beyond it a step takes too long to explore (about
/// 20 steps/s at 2×10⁵ on two cores) and building the run holds the window up; larger runs are
/// for `--headless`.
pub const MAX_EXPLORER_PARTICLES: Real = 2e5;

/// Refuses a case the explorer should not start: more particles than it runs, or more memory than
/// the machine has.
pub fn fits_explorer(case: &Case) -> Result<(), crate::case::CaseError> {
    let n = case.fluid_particles();
    if n > MAX_EXPLORER_PARTICLES {
        return Err(crate::check::invalid(
            "discretisation.spacing",
            case.discretisation().spacing,
            format!(
                "about {n:.3e} particles; the explorer runs at most {MAX_EXPLORER_PARTICLES:.0e} (run it with --headless)"
            ),
        ));
    }
    case.check_machine_memory()
}

/// The commands of one batch without those a later one makes moot: a parameter change or end
/// time directly followed by another of its kind (a dragged slider sends one per UI frame; a
/// solver behind the UI applies only the latest instead of working through the queue).
fn superseded_dropped(batch: Vec<Command>) -> Vec<Command> {
    let same_kind = |a: &Command, b: &Command| {
        matches!(
            (a, b),
            (Command::SetModel(_), Command::SetModel(_)) | (Command::SetEndTime(_), Command::SetEndTime(_))
        )
    };
    let mut kept: Vec<Command> = Vec::with_capacity(batch.len());
    for c in batch {
        if kept.last().is_some_and(|last| same_kind(last, &c)) {
            kept.pop();
        }
        kept.push(c);
    }
    kept
}

fn status(run: &Run, paused: bool, diverged: bool, rate: Real) -> RunStatus {
    let s = &run.solver;
    let total: Real = s.timings.stages().iter().map(|(_, d)| d.as_secs_f64()).sum();
    RunStatus {
        time: s.time,
        step: s.step,
        dt: s.params.dt,
        particles: s.n_fluid(),
        steps_per_s: rate,
        paused,
        diverged,
        finished: run.finished(),
        mach: s.indicators().max_speed / s.params.eos.c,
        stages: s
            .timings
            .stages()
            .iter()
            .map(|(n, d)| (*n, if total > 0.0 { d.as_secs_f64() / total } else { 0.0 }))
            .collect(),
    }
}
