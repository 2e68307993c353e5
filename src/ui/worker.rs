//! The solver thread: owns the simulation, advances it, and publishes immutable frames.
//! The UI talks to it only through [`Command`]s; it never waits for the UI (frames are offered
//! with `try_send`, and probe samples that could not be delivered travel with the next frame).

use crate::analysis::probes::{ProbeRow, Reference};
use crate::case::{ArtificialStressSpec, Case, CaseError};
use crate::models::ModelFile;
use crate::output::checkpoint::{Checkpoint, CheckpointError, RunProgress};
use crate::render::Snapshot;
use crate::run::{Advanced, Run};
use crate::sph::Real;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, TrySendError};
use std::time::{Duration, Instant};

/// The rheology, artificial stress, wall slip and density diffusion a user can change while a run
/// goes on: the `[model]` table (the model and every key the explorer's sliders set), the
/// artificial stress, `walls.slip_length` and `fluid.density_diffusion`.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelChange {
    pub model: ModelFile,
    pub artificial_stress: ArtificialStressSpec,
    /// The walls' Navier slip length ℓ [m].
    pub slip_length: Real,
    /// Molteni & Colagrossi's density diffusion δ.
    pub density_diffusion: Real,
}

impl ModelChange {
    pub fn of(case: &Case) -> Self {
        Self {
            model: case.model().clone(),
            artificial_stress: case.artificial_stress().clone(),
            slip_length: case.walls().slip_length,
            density_diffusion: case.physics().density_diffusion,
        }
    }

    /// The case with this change applied, validated.
    pub fn apply_to(&self, case: &Case) -> Result<Case, crate::case::CaseError> {
        let (a, m) = (&self.artificial_stress, &self.model);
        // The keys the chosen model reads (a key the table lacks at its default or the slider's
        // start); the others keep what the case has.
        let own = m.constitutive.unit().keys().iter().map(|k| (k.name, k.shown(m)));
        let sets: Vec<String> = [format!("model.constitutive={}", serde_name(&m.constitutive))]
            .into_iter()
            .chain(own.map(|(k, v)| format!("model.{k}={v}")))
            .chain([
                format!("model.re={}", m.re),
                format!("artificial_stress.form={}", a.form),
                format!("artificial_stress.coefficient={}", a.coefficient),
                format!("artificial_stress.pair_weight={}", a.pair_weight),
                format!("walls.slip_length={}", self.slip_length),
                format!("fluid.density_diffusion={}", self.density_diffusion),
            ])
            .collect();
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

/// The solver thread's session: the run and what the UI has yet to be told of it.
struct Session {
    run: Run,
    paused: bool,
    diverged: bool,
    steps_per_frame: u32,
    /// One step asked for while paused.
    single_step: bool,
    /// Samples and events the UI has not received yet.
    pending: Vec<Sample>,
    events: Vec<Event>,
    /// Solver steps per second of the last advance.
    rate: Real,
    /// Something changed since the last frame the UI received.
    publish: bool,
    /// The case a command of the current batch starts (built once, when the batch is done).
    fresh: Option<Case>,
}

/// What the loop does after a command or a step: go on, or stop (the UI has hung up).
enum Next {
    GoOn,
    Stop,
}

impl Session {
    fn new(case: Case) -> Self {
        Self {
            run: Run::new(case),
            paused: false,
            diverged: false,
            steps_per_frame: 20,
            single_step: false,
            pending: Vec::new(),
            events: vec![Event::Started],
            rate: 0.0,
            publish: true,
            fresh: None,
        }
    }

    fn idle(&self) -> bool {
        self.paused || self.diverged
    }

    /// The commands since the last look: block briefly while idle, never while running; `None`
    /// when the UI has hung up.
    fn receive(&self, commands: &Receiver<Command>) -> Option<Vec<Command>> {
        let first = if self.idle() {
            match commands.recv_timeout(Duration::from_millis(50)) {
                Ok(c) => Some(c),
                Err(RecvTimeoutError::Timeout) => None,
                Err(RecvTimeoutError::Disconnected) => return None,
            }
        } else {
            match commands.try_recv() {
                Ok(c) => Some(c),
                Err(std::sync::mpsc::TryRecvError::Empty) => None,
                Err(std::sync::mpsc::TryRecvError::Disconnected) => return None,
            }
        };
        Some(first.into_iter().chain(std::iter::from_fn(|| commands.try_recv().ok())).collect())
    }

    /// A batch of commands, one at a time; a run that one of them starts is built once, after
    /// the last (a hand faster than the solver restarts one run, however many it asked for).
    fn handle_batch(&mut self, batch: Vec<Command>) {
        for command in superseded_dropped(batch) {
            self.publish = true;
            self.handle(command);
        }
        if let Some(case) = self.fresh.take() {
            self.start(Run::new(case));
        }
    }

    /// The case a command works on: the one about to start, else the running one.
    fn current(&self) -> Case {
        self.fresh.as_ref().unwrap_or(&self.run.case).clone()
    }

    /// A case to start once the batch is read, or the reason it is refused.
    fn start_later(&mut self, case: Result<Case, CaseError>) {
        match case.and_then(|c| fits_explorer(&c).map(|()| c)) {
            Ok(c) => self.fresh = Some(c),
            Err(e) => self.events.push(Event::Refused(e.to_string())),
        }
    }

    /// A changed case for the running simulation (or for the one about to start).
    fn change(&mut self, case: Result<Case, CaseError>, applied: impl FnOnce(&mut Self, Case)) {
        match case {
            Ok(case) if self.fresh.is_some() => self.fresh = Some(case),
            Ok(case) => applied(self, case),
            Err(e) => self.events.push(Event::Refused(e.to_string())),
        }
    }

    fn handle(&mut self, command: Command) {
        match command {
            Command::SetModel(change) => self.change(change.apply_to(&self.current()), |s, case| {
                s.run.retune(case);
                s.events.push(Event::Applied(s.run.solver.time));
            }),
            Command::Pause => self.paused = true,
            Command::Resume => self.paused = false,
            Command::Step => self.single_step = true,
            Command::Restart => self.start_later(Ok(self.current())),
            Command::LoadCase(case) => self.start_later(Ok(*case)),
            Command::SetSpacing(r0) => {
                self.start_later(self.current().with_overrides(&[format!("discretisation.spacing={r0}")]))
            }
            Command::SetStepsPerFrame(n) => self.steps_per_frame = n.max(1),
            Command::SetEndTime(t) => {
                self.change(self.current().with_overrides(&[format!("time.end={t}")]), |s, c| s.run.case = c)
            }
            Command::SaveState(path) => {
                let event = match save(&self.run, &path) {
                    Ok(()) => Event::Done(format!(
                        "saved the state at t = {:.5} s to {}",
                        self.run.solver.time,
                        path.display()
                    )),
                    Err(e) => Event::Refused(format!("{e:#}")),
                };
                self.events.push(event);
            }
            Command::LoadState(path) => match resumed(&path) {
                Ok(run) => {
                    self.fresh = None;
                    self.start(run);
                    self.events.push(Event::Done(format!("continuing from {}", path.display())));
                }
                Err(e) => self.events.push(Event::Refused(e.to_string())),
            },
        }
    }

    /// Replaces the run with a new one.
    fn start(&mut self, run: Run) {
        self.run = run;
        self.diverged = false;
        self.pending.clear();
        self.events.push(Event::Started);
    }

    /// The steps of this turn: one asked for, the frame's worth while running, none while paused,
    /// diverged or finished; a finished run waits a little instead.
    fn advance(&mut self) {
        let steps = match (self.diverged, std::mem::take(&mut self.single_step), self.paused) {
            (true, ..) => 0,
            (false, true, _) => 1,
            (false, false, true) => 0,
            (false, false, false) => self.steps_per_frame,
        };
        if steps == 0 || self.run.finished() {
            if !self.idle() {
                std::thread::sleep(Duration::from_millis(20)); // finished: nothing to compute
            }
            return;
        }
        let started = Instant::now();
        let pending = &mut self.pending;
        let ended = self.run.advance(u64::from(steps), |r| {
            if r.due(r.case.output().probe_interval) {
                let row = r.probes();
                pending.push(sample(&r.case, r.solver.time, &row));
            }
            ControlFlow::<()>::Continue(())
        });
        if let Advanced::Diverged(d) = ended {
            self.diverged = true;
            self.events.push(Event::Diverged(d.to_string()));
        }
        self.rate = steps as Real / started.elapsed().as_secs_f64().max(1e-9);
        self.publish = true;
    }

    /// Offers the UI a frame when something changed; what it has no room for waits for the next.
    fn publish(&mut self, frames: &SyncSender<Frame>, repaint: &impl Fn()) -> Next {
        if !self.publish {
            return Next::GoOn;
        }
        let run = &self.run;
        let frame = Frame {
            snapshot: Arc::new(Snapshot::of(&run.solver, &run.case)),
            case: Arc::new(run.case.clone()),
            samples: std::mem::take(&mut self.pending),
            events: std::mem::take(&mut self.events),
            status: status(run, self.paused, self.diverged, self.rate),
        };
        match frames.try_send(frame) {
            Ok(()) => {
                self.publish = false;
                repaint();
            }
            Err(TrySendError::Full(f)) => {
                // The UI is behind: keep what it has not seen for the next frame.
                self.pending = f.samples;
                self.events = f.events;
            }
            Err(TrySendError::Disconnected(_)) => return Next::Stop,
        }
        Next::GoOn
    }
}

fn serve(case: Case, commands: Receiver<Command>, frames: SyncSender<Frame>, repaint: impl Fn()) {
    let mut session = Session::new(case);
    while let Some(batch) = session.receive(&commands) {
        session.handle_batch(batch);
        session.advance();
        if let Next::Stop = session.publish(&frames, &repaint) {
            return;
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
