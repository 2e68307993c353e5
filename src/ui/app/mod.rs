//! The explorer window: controls, the particle view (the shared renderer, as a texture), live plots.
//! One file per part of the window, each an `impl Explorer` with its `*_ui` method: the toolbar
//! (run controls), the case, rheology, run and view controls, the plots, the status bar and the
//! exports (saving, recording, file dialogs).

mod case;
mod export;
mod plots;
mod rheology;
mod run;
mod status;
mod toolbar;
mod view;

use super::worker::{Command, Event, Frame, ModelChange, RunStatus, Sample};
use crate::case::Case;
use crate::render::{Field, Snapshot};
use crate::sph::Real;
use egui_plot::PlotPoints;
use glam::DVec2;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender};

/// Cap of each plotted series, so the plots stay cheap to draw.
pub const MAX_SAMPLES: usize = 5000;
/// Earlier runs the plots keep (the oldest goes first): memory stays bounded however long a
/// person explores.
pub const MAX_RUNS: usize = 20;

/// The plotted history of one run, labelled by its parameters.
#[derive(Clone, Debug, Default)]
pub struct Series {
    pub label: String,
    pub samples: Vec<Sample>,
    /// Simulated times at which parameters changed.
    pub changes: Vec<Real>,
}

impl Series {
    /// The (t, value) pairs of plotted column `k` ([`Sample::values`]).
    fn column(&self, k: usize) -> impl Iterator<Item = [Real; 2]> + '_ {
        self.samples.iter().filter_map(move |s| s.values.get(k).copied().flatten().map(|v| [s.t, v]))
    }

    /// The points of plotted column `k`.
    fn points(&self, k: usize) -> PlotPoints<'static> {
        self.column(k).collect()
    }
}

/// What the controls show; sent to the solver as a [`ModelChange`].
#[derive(Clone, Debug, PartialEq)]
pub struct Controls {
    pub model: ModelChange,
    pub spacing: Real,
    pub steps_per_frame: u32,
    pub field: Field,
    pub auto_range: bool,
    pub range: (Real, Real),
    pub case_path: String,
    /// The run's end time [s].
    pub end_time: Real,
}

/// What the particle texture was last rendered from: step, size in pixels, field, auto range,
/// fixed range, pan/zoom.
type TextureKey = (u64, [usize; 2], Field, bool, (Real, Real), Option<(DVec2, DVec2)>);

/// The explorer's state.
pub struct Explorer {
    commands: Sender<Command>,
    frames: Receiver<Frame>,
    pub controls: Controls,
    snapshot: Option<Arc<Snapshot>>,
    case: Option<Arc<Case>>,
    status: RunStatus,
    pub current: Series,
    pub previous: Vec<Series>,
    pub message: Option<(String, bool)>,
    paused: bool,
    /// Pan/zoom: the world rectangle shown, when the user moved away from the fitted view.
    view: Option<(DVec2, DVec2)>,
    /// The world rectangle fitted to the fluid (and the walls beside it) since the run started:
    /// it grows when the flow leaves it and never shrinks, so the picture does not jump.
    fit: Option<(DVec2, DVec2)>,
    /// Let the plots fit their data afresh (a new run started).
    reset_plots: bool,
    /// The plots' bounds as last drawn (x, y ranges), for tests.
    pub plot_bounds: Vec<([Real; 2], [Real; 2])>,
    /// Each plot's value where its legend's band begins, which the data should stay below.
    pub legend_floors: Vec<Real>,
    /// Frames being recorded into an animation.
    recording: Option<Recording>,
    /// A native file dialog open on its own thread, and what its answer is for.
    dialog: Option<(Dialog, std::sync::mpsc::Receiver<Option<PathBuf>>)>,
    texture: Option<egui::TextureHandle>,
    texture_key: Option<TextureKey>,
    /// Close the window after this many seconds (for CI).
    exit_after: Option<f64>,
    out_dir: PathBuf,
    /// egui-side time of the last frames [ms], for the status bar.
    ui_ms: Real,
    /// UI frames drawn and their summed egui-side time [s], reported on exit.
    ui_frames: u64,
    ui_seconds: Real,
    /// Solver steps/s of every frame received, reported on exit (median).
    solver_rates: Vec<Real>,
}

/// What a native file dialog was opened for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Dialog {
    OpenCase,
    OutputFolder,
}

/// An animation being recorded: its folder, the frames so far, the solver step of the last one.
struct Recording {
    dir: PathBuf,
    frames: Vec<PathBuf>,
    last_step: Option<u64>,
}

/// The world rectangle that holds the fluid and the walls beside it (the plate under a drop),
/// with a margin; the channel's and pipe's whole domain.
fn fitted_view(s: &Snapshot, case: &Case) -> (DVec2, DVec2) {
    if !case.flow().view_follows_fluid() || s.x.is_empty() {
        return s.view;
    }
    let (lo, hi) =
        s.x.iter().fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    let beside = s.walls.iter().filter(|w| (lo.x..=hi.x).contains(&w.x));
    let (lo, hi) = beside.fold((lo, hi), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    let margin = 0.08 * (hi - lo).max_element() + s.spacing;
    (lo - DVec2::splat(margin), hi + DVec2::splat(margin))
}

fn label_of(case: &Case) -> String {
    let m = &case.model();
    let own: String = m.parameters().iter().map(|(symbol, v)| format!(" {symbol}={v}")).collect();
    let slip = case.walls().slip_length;
    let slip = if slip > 0.0 { format!(" ℓ={slip:.3e}") } else { String::new() };
    let delta = case.physics().density_diffusion;
    let delta = if delta > 0.0 { format!(" δ={delta}") } else { String::new() };
    format!("{}{own} Re={} r₀={}{slip}{delta}", m.constitutive, m.re, case.discretisation().spacing)
}

impl Explorer {
    pub fn new(
        commands: Sender<Command>,
        frames: Receiver<Frame>,
        case: &Case,
        exit_after: Option<f64>,
    ) -> Self {
        Self {
            commands,
            frames,
            controls: Controls {
                model: ModelChange::of(case),
                spacing: case.discretisation().spacing,
                steps_per_frame: 20,
                field: Field::Speed,
                auto_range: true,
                range: (0.0, 1.0),
                case_path: String::new(),
                end_time: case.time().end,
            },
            snapshot: None,
            case: Some(Arc::new(case.clone())),
            status: RunStatus::default(),
            current: Series { label: label_of(case), ..Series::default() },
            previous: Vec::new(),
            message: None,
            paused: false,
            view: None,
            fit: None,
            reset_plots: false,
            plot_bounds: Vec::new(),
            legend_floors: Vec::new(),
            recording: None,
            dialog: None,
            texture: None,
            texture_key: None,
            exit_after,
            out_dir: PathBuf::from("out").join("explorer"),
            ui_ms: 0.0,
            ui_frames: 0,
            ui_seconds: 0.0,
            solver_rates: Vec::new(),
        }
    }

    fn send(&mut self, c: Command) {
        if self.commands.send(c).is_err() {
            self.message = Some(("the solver thread has stopped".into(), true));
        }
    }

    /// Takes in every frame the solver published since the last UI frame.
    fn receive(&mut self) {
        while let Ok(frame) = self.frames.try_recv() {
            for e in &frame.events {
                match e {
                    Event::Started => {
                        if !self.current.samples.is_empty() {
                            let done = std::mem::take(&mut self.current);
                            self.previous.push(done);
                            if self.previous.len() > MAX_RUNS {
                                self.previous.remove(0);
                                self.message = Some((
                                    format!(
                                        "the plots keep the {MAX_RUNS} latest runs: the oldest was dropped"
                                    ),
                                    false,
                                ));
                            }
                        }
                        self.current = Series { label: label_of(&frame.case), ..Series::default() };
                        self.fit = None;
                        self.reset_plots = true;
                        self.controls.end_time = frame.case.time().end;
                    }
                    Event::Applied(t) => {
                        self.current.changes.push(*t);
                        self.message = Some((format!("applied at t = {t:.5} s"), false));
                    }
                    Event::Refused(m) => self.message = Some((format!("refused: {m}"), true)),
                    Event::Diverged(m) => self.message = Some((m.clone(), true)),
                    Event::Done(m) => self.message = Some((m.clone(), false)),
                }
            }
            self.current.samples.extend_from_slice(&frame.samples);
            if self.current.samples.len() > MAX_SAMPLES {
                let excess = self.current.samples.len() - MAX_SAMPLES;
                self.current.samples.drain(..excess);
            }
            if frame.status.steps_per_s > 0.0 {
                self.solver_rates.push(frame.status.steps_per_s);
            }
            self.status = frame.status;
            let fitted = fitted_view(&frame.snapshot, &frame.case);
            self.fit = Some(match self.fit {
                Some((lo, hi)) => (lo.min(fitted.0), hi.max(fitted.1)),
                None => fitted,
            });
            self.snapshot = Some(frame.snapshot);
            self.case = Some(frame.case);
            self.record_frame();
        }
    }

    /// The caption of the picture shown (the parameters in force).
    pub fn caption(&self) -> Option<&str> {
        self.snapshot.as_deref().map(|s| s.caption.as_str())
    }

    /// The status of the last frame.
    pub fn status(&self) -> &RunStatus {
        &self.status
    }

    /// The world rectangle shown: the user's pan/zoom, else the fitted view.
    pub fn shown_view(&self) -> Option<(DVec2, DVec2)> {
        self.view.or(self.fit)
    }

    /// The whole window.
    pub fn show(&mut self, ui: &mut egui::Ui) {
        let started = std::time::Instant::now();
        self.receive();
        self.dialog_answer();
        if let Some(limit) = self.exit_after
            && ui.input(|i| i.time) > limit
        {
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
        }
        self.shortcuts(ui);
        egui::Panel::top("toolbar").show(ui, |ui| self.toolbar_ui(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status_ui(ui));
        egui::Panel::left("controls").resizable(true).default_size(300.0).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| self.controls_ui(ui));
        });
        egui::Panel::right("plots").resizable(true).default_size(420.0).show(ui, |ui| self.plots_ui(ui));
        egui::CentralPanel::default().show(ui, |ui| self.view_ui(ui));
        let spent = started.elapsed().as_secs_f64();
        self.ui_ms = 0.9 * self.ui_ms + 0.1 * spent * 1e3;
        self.ui_frames += 1;
        self.ui_seconds += spent;
    }

    /// "N UI frames, mean egui time X ms, median solver Y steps/s".
    pub fn session_summary(&self) -> String {
        let mut rates = self.solver_rates.clone();
        rates.sort_by(Real::total_cmp);
        let median = rates.get(rates.len() / 2).copied().unwrap_or(0.0);
        format!(
            "explorer: {} UI frames, mean egui-side time {:.2} ms per frame, median solver {:.0} steps/s ({} particles)",
            self.ui_frames,
            1e3 * self.ui_seconds / self.ui_frames.max(1) as Real,
            median,
            self.status.particles
        )
    }
}

impl Explorer {
    /// The left panel: case, rheology, run and view, one section each.
    pub(super) fn controls_ui(&mut self, ui: &mut egui::Ui) {
        self.case_ui(ui);
        ui.separator();
        self.rheology_ui(ui);
        ui.separator();
        self.run_ui(ui);
        ui.separator();
        self.view_controls_ui(ui);
    }
}

impl eframe::App for Explorer {
    fn on_exit(&mut self) {
        eprintln!("{}", self.session_summary());
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.show(ui);
        if self.exit_after.is_some() {
            ui.ctx().request_repaint(); // keep the clock running so the window closes on time
        }
    }
}
