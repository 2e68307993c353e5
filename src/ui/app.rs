//! The explorer window: controls, the particle view (the shared renderer, as a texture), live plots.

use super::worker::{Command, Event, Frame, ModelChange, RunStatus, Sample};
use crate::case::{ArtificialStressForm, Case, Constitutive, PairWeight};
use crate::render::{self, Field, FrameSettings, Range, Snapshot};
use crate::sph::Real;
use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};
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
    /// The points of plotted column `k` ([`Sample::values`]).
    fn points(&self, k: usize) -> PlotPoints<'static> {
        self.samples.iter().filter_map(|s| s.values.get(k).copied().flatten().map(|v| [s.t, v])).collect()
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
    format!(
        "{} ε={} We={} β={} Re={} r₀={}",
        m.constitutive,
        m.epsilon.unwrap_or_default(),
        m.we.unwrap_or_default(),
        m.beta.unwrap_or_default(),
        m.re,
        case.discretisation().spacing
    )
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

    /// Space: pause / resume, S: one step, R: restart — unless a text field has the keyboard.
    fn shortcuts(&mut self, ui: &mut egui::Ui) {
        if ui.ctx().memory(|m| m.focused().is_some()) {
            return;
        }
        let (space, s, r) = ui.input(|i| {
            (i.key_pressed(egui::Key::Space), i.key_pressed(egui::Key::S), i.key_pressed(egui::Key::R))
        });
        if space {
            self.toggle_pause();
        }
        if s {
            self.send(Command::Step);
        }
        if r {
            self.restart();
        }
    }

    fn toggle_pause(&mut self) {
        self.paused = !self.paused;
        self.send(if self.paused { Command::Pause } else { Command::Resume });
    }

    fn restart(&mut self) {
        self.send(Command::SetModel(self.controls.model.clone()));
        self.send(Command::Restart);
    }

    fn toolbar_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            let pause = if self.paused { "Resume" } else { "Pause" };
            if ui.button(pause).on_hover_text("Space").clicked() {
                self.toggle_pause();
            }
            if ui.button("Step").on_hover_text("S: one step while paused").clicked() {
                self.send(Command::Step);
            }
            if ui.button("Restart").on_hover_text("R: from t = 0 with the parameters shown").clicked() {
                self.restart();
            }
            let mut speed = self.controls.steps_per_frame;
            if ui.add(egui::Slider::new(&mut speed, 1..=400).logarithmic(true).text("steps/frame")).changed()
            {
                self.controls.steps_per_frame = speed;
                self.send(Command::SetStepsPerFrame(speed));
            }
            ui.separator();
            let folder = format!("Saves go to {} (choose another)", self.out_dir.display());
            if ui.button("Folder…").on_hover_text(folder).clicked() {
                self.open_dialog(Dialog::OutputFolder);
            }
            if ui.button("Save frame").clicked() {
                self.save_frame();
            }
            if ui.button("Save CSV").clicked() {
                self.save_csv();
            }
            if ui.button("Save case").clicked() {
                self.save_case();
            }
            if ui
                .button("Save state")
                .on_hover_text("A checkpoint: Load state or --restart continues it")
                .clicked()
            {
                let path = self.out_dir.join("state.bin");
                if self.ensure_out().is_some() {
                    self.send(Command::SaveState(path));
                }
            }
            if ui
                .button("Load state")
                .on_hover_text("Continue from the last saved state (or the .bin in the path field)")
                .clicked()
            {
                let typed = self.controls.case_path.trim();
                let path = if typed.ends_with(".bin") {
                    PathBuf::from(typed)
                } else {
                    self.out_dir.join("state.bin")
                };
                self.view = None;
                self.send(Command::LoadState(path));
            }
            let record = if self.recording.is_some() { "Stop recording" } else { "Record" };
            if ui.button(record).on_hover_text("The frames shown, as one animated PNG").clicked() {
                self.toggle_recording();
            }
            if let Some((m, is_error)) = &self.message {
                let colour = if *is_error { egui::Color32::LIGHT_RED } else { egui::Color32::LIGHT_GREEN };
                ui.colored_label(colour, m);
            }
        });
    }

    fn status_ui(&mut self, ui: &mut egui::Ui) {
        let s = &self.status;
        let stages: Vec<String> = s.stages.iter().map(|(n, f)| format!("{n} {:.0}%", 100.0 * f)).collect();
        ui.horizontal_wrapped(|ui| {
            ui.label(format!(
                "t = {:.5} s   step {}   dt = {:.3e} s   {} particles   {:.0} steps/s   Ma = {:.3}   UI {:.1} ms{}",
                s.time,
                s.step,
                s.dt,
                s.particles,
                s.steps_per_s,
                s.mach,
                self.ui_ms,
                if s.diverged {
                    "   DIVERGED"
                } else if s.finished {
                    "   finished (raise the end time to go on)"
                } else if s.paused {
                    "   paused"
                } else {
                    ""
                }
            ));
            ui.label(stages.join("  "));
        });
    }

    fn controls_ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Case");
        ui.horizontal(|ui| {
            if ui.button("Drop (PTT)").clicked() {
                self.load("drop_ptt", &["discretisation.spacing=5e-4"]);
            }
            if ui.button("Drop (Newtonian)").clicked() {
                self.load("drop_newtonian", &["discretisation.spacing=5e-4"]);
            }
            if ui.button("Channel").clicked() {
                self.load("poiseuille_ptt", &[]);
            }
        });
        ui.horizontal(|ui| {
            if ui.button("Drop (round)").clicked() {
                self.load("drop_axisymmetric", &["discretisation.spacing=5e-4"]);
            }
            if ui.button("Pipe").clicked() {
                self.load("pipe_ptt", &[]);
            }
        });
        self.switches_ui(ui);
        ui.horizontal(|ui| {
            let mut chosen = None;
            egui::ComboBox::from_label("built-in case").selected_text("open…").show_ui(ui, |ui| {
                for c in crate::builtin::CASES {
                    if ui.selectable_label(false, c.name).on_hover_text(c.summary()).clicked() {
                        chosen = Some(c.name);
                    }
                }
            });
            if let Some(name) = chosen {
                self.load(name, &[]);
            }
        });
        ui.horizontal(|ui| {
            ui.add(
                egui::TextEdit::singleline(&mut self.controls.case_path)
                    .hint_text("case file or built-in name")
                    .desired_width(180.0),
            );
            if ui.button("Open").on_hover_text("The path or built-in name typed here").clicked() {
                let spec = self.controls.case_path.trim().to_string();
                if spec.ends_with(".bin") {
                    self.view = None;
                    self.send(Command::LoadState(PathBuf::from(spec)));
                } else {
                    self.load(&spec, &[]);
                }
            }
            if ui.button("Browse…").on_hover_text("A case file (.toml) or a saved state (.bin)").clicked() {
                self.open_dialog(Dialog::OpenCase);
            }
        });

        ui.separator();
        ui.heading("Rheology");
        let mut m = self.controls.model.clone();
        egui::ComboBox::from_label("model").selected_text(m.constitutive.to_string()).show_ui(ui, |ui| {
            for v in [
                Constitutive::Newtonian,
                Constitutive::OldroydB,
                Constitutive::PttLinear,
                Constitutive::PttExponential,
            ] {
                ui.selectable_value(&mut m.constitutive, v, v.to_string());
            }
        });
        let scales = self.case.as_deref().map(|c| {
            let p = c.physics();
            format!(
                "U = {:.4} m/s, L = {:.4} m, ρ = {} kg/m³",
                p.velocity_scale,
                p.length_scale,
                c.fluid().density
            )
        });
        let scales = scales.unwrap_or_default();
        ui.add(egui::Slider::new(&mut m.epsilon, 0.0..=1.0).text("ε"))
            .on_hover_text("PTT extensional parameter ε in f = 1 + ελ₁ tr τ/η_p (0: Oldroyd-B)");
        ui.add(egui::Slider::new(&mut m.we, 0.01..=10.0).logarithmic(true).text("We"))
            .on_hover_text(format!("Weissenberg number We = λ₁U/L, with {scales}"));
        ui.add(egui::Slider::new(&mut m.beta, 0.0..=1.0).text("β"))
            .on_hover_text("viscosity ratio β = η_s/η, η = η_s + η_p");
        ui.add(egui::Slider::new(&mut m.re, 0.01..=100.0).logarithmic(true).text("Re"))
            .on_hover_text(format!("Reynolds number Re = ρUL/η, with {scales}"));
        ui.label("artificial stress");
        egui::ComboBox::from_label("form").selected_text(m.artificial_stress.form.to_string()).show_ui(
            ui,
            |ui| {
                for v in [
                    ArtificialStressForm::None,
                    ArtificialStressForm::Monaghan,
                    ArtificialStressForm::Principal,
                    ArtificialStressForm::Component,
                ] {
                    ui.selectable_value(&mut m.artificial_stress.form, v, v.to_string());
                }
            },
        );
        ui.add(egui::Slider::new(&mut m.artificial_stress.coefficient, 0.0..=1.0).text("coefficient"));
        egui::ComboBox::from_label("pairs")
            .selected_text(m.artificial_stress.pair_weight.to_string())
            .show_ui(ui, |ui| {
                for v in [PairWeight::Excess, PairWeight::Seed] {
                    ui.selectable_value(&mut m.artificial_stress.pair_weight, v, v.to_string());
                }
            })
            .response
            .on_hover_text(
                "excess: only pairs closer than r₀ are pushed apart. seed: every pair, min(f, 1)⁴",
            );
        if m != self.controls.model {
            self.controls.model = m.clone();
            self.send(Command::SetModel(m));
        }
        self.derived_ui(ui);

        ui.separator();
        ui.heading("Run");
        let mut end = self.controls.end_time;
        let drag = egui::DragValue::new(&mut end).speed(0.001).range(1e-6..=1e6).suffix(" s");
        let response = ui.horizontal(|ui| {
            let label = ui.label("end time");
            ui.add(drag).labelled_by(label.id)
        });
        if response.inner.on_hover_text("A finished run goes on when its end time is raised").changed() {
            self.controls.end_time = end;
            self.send(Command::SetEndTime(end));
        }
        ui.heading("Resolution");
        let mut r0 = self.controls.spacing;
        let (lo, hi) = self.case.as_deref().map_or((0.005, 0.05), |c| c.flow().spacing_range());
        ui.add(egui::Slider::new(&mut r0, lo..=hi).logarithmic(true).text("r₀ [m]"));
        if ui.button("Apply resolution (restarts)").clicked() {
            self.send(Command::SetSpacing(r0));
        }
        self.controls.spacing = r0;

        ui.separator();
        ui.heading("View");
        egui::ComboBox::from_label("colour by").selected_text(self.controls.field.label()).show_ui(
            ui,
            |ui| {
                for f in Field::ALL {
                    ui.selectable_value(&mut self.controls.field, f, f.label());
                }
            },
        );
        ui.checkbox(&mut self.controls.auto_range, "auto range");
        if !self.controls.auto_range {
            ui.add(egui::DragValue::new(&mut self.controls.range.0).speed(0.01).prefix("min "));
            ui.add(egui::DragValue::new(&mut self.controls.range.1).speed(0.01).prefix("max "));
        }
        if ui.button("Reset view").clicked() {
            self.view = None;
        }
        if ui.button("Clear earlier runs").clicked() {
            self.previous.clear();
        }
    }

    /// The flow's switches (a drop's Planar / Axisymmetric): the same case with another value of
    /// the key (restarts it).
    fn switches_ui(&mut self, ui: &mut egui::Ui) {
        let Some(case) = self.case.clone() else { return };
        let table = case.flow().to_table();
        for switch in case.flow().switches() {
            let field = switch.key.rsplit('.').next().unwrap_or(switch.key);
            let now = table.get(field).and_then(|v| v.as_str()).unwrap_or_default().to_string();
            let mut chosen = now.clone();
            ui.horizontal(|ui| {
                ui.label(switch.label);
                for (value, text, tooltip) in switch.values {
                    ui.radio_value(&mut chosen, value.to_string(), *text).on_hover_text(*tooltip);
                }
            });
            if chosen != now {
                match case.with_overrides(&[format!("{}={chosen}", switch.key)]) {
                    Ok(changed) => {
                        self.view = None;
                        self.send(Command::LoadCase(Box::new(changed)));
                    }
                    Err(e) => self.message = Some((e.to_string(), true)),
                }
            }
        }
    }

    /// η_s, η_p, λ₁ and the dt limits the controls imply.
    fn derived_ui(&mut self, ui: &mut egui::Ui) {
        let Some(case) = self.case.as_deref() else { return };
        match self.controls.model.apply_to(case) {
            Ok(c) => {
                let p = c.physics();
                let l = c.time_step_limits();
                ui.label(format!(
                    "η_s = {:.4} Pa·s   η_p = {:.4} Pa·s   λ₁ = {:.4} s",
                    p.eta_s, p.eta_p, p.lambda
                ));
                ui.label(format!(
                    "dt limits: acoustic {:.2e}, viscous {:.2e}, elastic {:.2e} s",
                    l.acoustic, l.viscous, l.elastic
                ));
            }
            Err(e) => {
                ui.colored_label(egui::Color32::LIGHT_RED, e.to_string());
            }
        }
    }

    fn plots_ui(&mut self, ui: &mut egui::Ui) {
        let Some(case) = self.case.clone() else { return };
        let plots = case.flow().plots();
        let runs: Vec<&Series> = self.previous.iter().chain(std::iter::once(&self.current)).collect();
        let height = (ui.available_height() / plots.len().max(1) as f32 - 20.0).max(80.0);
        let reset = std::mem::take(&mut self.reset_plots);
        let mut bounds = Vec::new();
        let mut column = 0;
        for p in plots {
            ui.label(p.label);
            let mut plot = Plot::new(p.id).height(height).legend(Legend::default()).x_axis_label("t [s]");
            if reset {
                plot = plot.reset();
            }
            let first = column;
            let shown = plot.show(ui, |plot_ui| {
                for s in &runs {
                    for (k, (suffix, _)) in p.lines.iter().enumerate() {
                        let name =
                            if suffix.is_empty() { s.label.clone() } else { format!("{} {suffix}", s.label) };
                        plot_ui.line(Line::new(name, s.points(first + k)));
                    }
                    for &t in &s.changes {
                        plot_ui.vline(VLine::new("parameter change", t));
                    }
                }
                if p.reference.is_some() {
                    let exact = self.current.points(first + p.lines.len());
                    plot_ui.line(Line::new("analytical", exact).style(egui_plot::LineStyle::dashed_dense()));
                }
            });
            column += p.lines.len() + usize::from(p.reference.is_some());
            let b = shown.transform.bounds();
            bounds.push(([b.min()[0], b.max()[0]], [b.min()[1], b.max()[1]]));
        }
        self.plot_bounds = bounds;
    }

    fn frame_settings(&self, width: u32, height: u32) -> FrameSettings {
        FrameSettings {
            width,
            height,
            field: self.controls.field,
            range: if self.controls.auto_range {
                Range::Auto
            } else {
                Range::Fixed(self.controls.range.0, self.controls.range.1)
            },
        }
    }

    /// The snapshot as shown: with the user's pan/zoom.
    fn shown_snapshot(&self) -> Option<Snapshot> {
        let s = self.snapshot.as_deref()?;
        let mut shown = s.clone();
        if let Some(v) = self.shown_view() {
            shown.view = v;
        }
        Some(shown)
    }

    fn view_ui(&mut self, ui: &mut egui::Ui) {
        let size = ui.available_size();
        let ppp = ui.ctx().pixels_per_point();
        let px = [((size.x * ppp) as usize).max(64), ((size.y * ppp) as usize).max(64)];
        let Some(snapshot) = self.shown_snapshot() else {
            ui.label("waiting for the solver…");
            return;
        };
        let key = (
            snapshot.step,
            px,
            self.controls.field,
            self.controls.auto_range,
            self.controls.range,
            self.view,
        );
        if self.texture_key != Some(key) {
            let img = render::render(&snapshot, &self.frame_settings(px[0] as u32, px[1] as u32));
            let colour = egui::ColorImage::from_rgba_unmultiplied(px, img.as_raw());
            match &mut self.texture {
                Some(t) => t.set(colour, egui::TextureOptions::NEAREST),
                None => {
                    self.texture =
                        Some(ui.ctx().load_texture("particles", colour, egui::TextureOptions::NEAREST))
                }
            }
            self.texture_key = Some(key);
        }
        let Some(texture) = &self.texture else { return };
        let sized = egui::load::SizedTexture::new(texture.id(), size);
        let response = ui.add(egui::Image::new(sized).sense(egui::Sense::click_and_drag()));
        // Pan by dragging, zoom with the scroll wheel about the pointer.
        let (lo, hi) = self.view.unwrap_or(snapshot.view);
        let world_per_point = (hi - lo) / DVec2::new(size.x as Real, size.y as Real);
        let mut view = (lo, hi);
        let drag = response.drag_delta();
        if drag != egui::Vec2::ZERO {
            let d = DVec2::new(-drag.x as Real, drag.y as Real) * world_per_point.max_element();
            view = (lo + d, hi + d);
        }
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if response.hovered() && scroll != 0.0 {
            let factor = (-scroll as Real * 0.002).exp();
            let c = 0.5 * (lo + hi);
            view = (c + (lo - c) * factor, c + (hi - c) * factor);
        }
        if view != (lo, hi) {
            self.view = Some(view);
        }
    }

    /// Opens a case file, or a built-in case by name.
    fn load(&mut self, spec: &str, sets: &[&str]) {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        match Case::open(spec, &sets) {
            Ok(case) => {
                self.controls.model = ModelChange::of(&case);
                self.controls.spacing = case.discretisation().spacing;
                self.view = None;
                self.send(Command::LoadCase(Box::new(case)));
            }
            Err(e) => self.message = Some((e.to_string(), true)),
        }
    }

    fn ensure_out(&mut self) -> Option<PathBuf> {
        match std::fs::create_dir_all(&self.out_dir) {
            Ok(()) => Some(self.out_dir.clone()),
            Err(e) => {
                self.message = Some((format!("cannot create {}: {e}", self.out_dir.display()), true));
                None
            }
        }
    }

    /// The current frame through the headless renderer at the headless default size.
    pub fn save_frame(&mut self) {
        let (Some(dir), Some(s)) = (self.ensure_out(), self.shown_snapshot()) else { return };
        let d = FrameSettings::default();
        let img = render::render(&s, &self.frame_settings(d.width, d.height));
        let path = dir.join(format!("frame_{:06}.png", s.step));
        self.message = Some(match crate::output::png::save_png_atomic(&img, &path) {
            Ok(()) => (format!("saved {}", path.display()), false),
            Err(e) => (format!("cannot save {}: {e}", path.display()), true),
        });
    }

    /// The plotted series of the current run: `t` and the plotted probe columns, named as in
    /// `probes.csv`.
    fn save_csv(&mut self) {
        let (Some(dir), Some(case)) = (self.ensure_out(), self.case.clone()) else { return };
        let path = dir.join("probes.csv");
        let columns = crate::flow::plotted_columns(case.flow().plots());
        let mut text = format!("t,{}\n", columns.join(","));
        for s in &self.current.samples {
            let values = s.values.iter().map(|v| v.map_or(String::new(), |v| format!("{v:.9e}")));
            text += &format!("{:.9e},{}\n", s.t, values.collect::<Vec<_>>().join(","));
        }
        self.message = Some(match crate::output::write_atomic(&path, text.as_bytes()) {
            Ok(()) => (format!("saved {}", path.display()), false),
            Err(e) => (format!("{e:#}"), true),
        });
    }

    fn save_case(&mut self) {
        let (Some(dir), Some(case)) = (self.ensure_out(), self.case.clone()) else { return };
        let path = dir.join(format!("{}_explorer.toml", case.name()));
        let written = case
            .to_toml()
            .map_err(|e| anyhow::anyhow!("cannot write the case as TOML: {e}"))
            .and_then(|text| crate::output::write_atomic(&path, text.as_bytes()));
        self.message = Some(match written {
            Ok(()) => (format!("saved {} (run it with --headless)", path.display()), false),
            Err(e) => (format!("{e:#}"), true),
        });
    }

    /// Opens a native file dialog on a thread of its own, so the window keeps drawing; the answer
    /// arrives in [`Self::dialog_answer`].
    fn open_dialog(&mut self, purpose: Dialog) {
        if self.dialog.is_some() {
            return;
        }
        let (tx, rx) = std::sync::mpsc::channel();
        let start = std::env::current_dir().unwrap_or_default();
        std::thread::spawn(move || {
            let dialog = rfd::FileDialog::new().set_directory(start);
            let answer = match purpose {
                Dialog::OpenCase => dialog
                    .add_filter("case or saved state", &["toml", "bin"])
                    .set_title("Open a case or a saved state")
                    .pick_file(),
                Dialog::OutputFolder => {
                    dialog.set_title("Folder for saved frames, CSV, cases and states").pick_folder()
                }
            };
            let _ = tx.send(answer);
        });
        self.dialog = Some((purpose, rx));
    }

    /// Acts on a file dialog's answer, once it has one (a cancelled dialog answers nothing).
    fn dialog_answer(&mut self) {
        let Some((purpose, rx)) = &self.dialog else { return };
        let answer = match rx.try_recv() {
            Ok(answer) => answer,
            Err(std::sync::mpsc::TryRecvError::Empty) => return,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => None,
        };
        let purpose = *purpose;
        self.dialog = None;
        let Some(path) = answer else { return };
        match purpose {
            Dialog::OpenCase => {
                // The path field shows what was opened, for the next Open or a script.
                self.controls.case_path = path.display().to_string();
                if path.extension().is_some_and(|e| e == "bin") {
                    self.view = None;
                    self.send(Command::LoadState(path));
                } else {
                    self.load(&path.display().to_string(), &[]);
                }
            }
            Dialog::OutputFolder => {
                self.message = Some((format!("saves go to {}", path.display()), false));
                self.out_dir = path;
            }
        }
    }

    /// Starts a recording, or ends one and joins its frames into an animated PNG.
    pub fn toggle_recording(&mut self) {
        match self.recording.take() {
            None => {
                let Some(out) = self.ensure_out() else { return };
                let n = (0..).find(|n| !out.join(format!("recording_{n:03}")).exists()).unwrap_or(0);
                let dir = out.join(format!("recording_{n:03}"));
                match std::fs::create_dir_all(&dir) {
                    Ok(()) => {
                        self.message = Some((format!("recording into {}", dir.display()), false));
                        self.recording = Some(Recording { dir, frames: Vec::new(), last_step: None });
                        self.record_frame();
                    }
                    Err(e) => self.message = Some((format!("cannot create {}: {e}", dir.display()), true)),
                }
            }
            Some(r) => {
                let path = r.dir.with_extension("png");
                self.message = Some(match crate::output::png::write_animation(&r.frames, &path) {
                    Ok(()) => (format!("saved {} ({} frames)", path.display(), r.frames.len()), false),
                    Err(e) => (format!("{e:#}"), true),
                });
            }
        }
    }

    /// While recording: the snapshot shown, once per solver step, as the next PNG frame.
    fn record_frame(&mut self) {
        let Some(step) = self.snapshot.as_ref().map(|s| s.step) else { return };
        if self.recording.as_ref().is_none_or(|r| r.last_step == Some(step)) {
            return;
        }
        let Some(shown) = self.shown_snapshot() else { return };
        let d = FrameSettings::default();
        let img = render::render(&shown, &self.frame_settings(d.width, d.height));
        let Some(r) = self.recording.as_mut() else { return };
        let path = r.dir.join(format!("frame_{:06}.png", r.frames.len()));
        match crate::output::png::save_png_atomic(&img, &path) {
            Ok(()) => {
                r.frames.push(path);
                r.last_step = Some(step);
            }
            Err(e) => {
                self.message =
                    Some((format!("recording stopped: cannot write {}: {e}", path.display()), true));
                self.recording = None;
            }
        }
    }

    /// Sets where exports go (tests use a scratch folder).
    pub fn set_out_dir(&mut self, dir: PathBuf) {
        self.out_dir = dir;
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
