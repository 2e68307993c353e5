//! The explorer driven by label with egui_kittest, from a fixed frame (no live solver thread).

use egui::accesskit::Role;
use egui_kittest::{Harness, kittest::NodeT as _, kittest::Queryable as _};
use ptt_sph::case::Case;
use ptt_sph::render::{FrameSettings, Snapshot, render};
use ptt_sph::run::simulate;
use ptt_sph::ui::app::{Explorer, MAX_RUNS, MAX_SAMPLES};
use ptt_sph::ui::worker::{self, Command, Event, Frame, RunStatus};
use std::path::Path;
use std::sync::Arc;
use std::sync::mpsc::{self, Receiver};
use std::time::{Duration, Instant};

/// The coarse PTT drop 1 900 steps in (just after impact), with its probe history.
fn fixed_frame() -> (Case, Frame) {
    let case = Case::load(
        Path::new("cases/drop_ptt.toml"),
        &["discretisation.spacing=8e-4".into(), "time.end=0.0272".into()],
    )
    .expect("valid case");
    let mut samples = vec![];
    let solver = simulate(&case, |s| {
        if s.step % 20 == 0 {
            samples.push(worker::sample(&case, s.time, &case.flow().probes(s, None)));
        }
    })
    .expect("stable");
    let status = RunStatus {
        time: solver.time,
        step: solver.step,
        dt: solver.params.dt,
        particles: solver.n_fluid(),
        ..RunStatus::default()
    };
    let frame = Frame {
        snapshot: Arc::new(Snapshot::of(&solver, &case)),
        case: Arc::new(case.clone()),
        samples,
        events: vec![Event::Started],
        status,
    };
    (case, frame)
}

fn explorer() -> (Explorer, Receiver<Command>) {
    let (case, frame) = fixed_frame();
    let (command_tx, command_rx) = mpsc::channel();
    let (frame_tx, frame_rx) = mpsc::sync_channel(4);
    frame_tx.send(frame).expect("queue a frame");
    std::mem::forget(frame_tx); // keep the channel open, as a live solver would
    (Explorer::new(command_tx, frame_rx, &case, None), command_rx)
}

fn harness(app: Explorer) -> Harness<'static, Explorer> {
    Harness::builder().with_size([1280.0, 800.0]).build_ui_state(|ui, app: &mut Explorer| app.show(ui), app)
}

#[test]
fn each_slider_reaches_the_solver() {
    let (app, commands) = explorer();
    let mut h = harness(app);
    h.run();
    for (label, value) in [
        ("ε", 0.5),
        ("We", 2.0),
        ("β", 0.3),
        ("Re", 10.0),
        ("wall slip ℓ/L", 0.05),
        ("density diffusion δ", 0.1),
    ] {
        h.get_by_role_and_label(Role::Slider, label).set_value_accesskit(value);
        h.run();
        let sent: Vec<Command> = commands.try_iter().collect();
        let Some(Command::SetModel(m)) = sent.last() else {
            panic!("{label}: no parameter command in {sent:?}")
        };
        let got = match label {
            "ε" => m.model.epsilon.unwrap(),
            "We" => m.model.we.unwrap(),
            "β" => m.model.beta.unwrap(),
            "Re" => m.model.re,
            "density diffusion δ" => m.density_diffusion,
            // ℓ in units of the drop's diameter D = 0.02 m.
            _ => m.slip_length / 0.02,
        };
        assert!((got - value).abs() < 1e-9, "{label}: solver got {got}, slider set {value}");
    }
}

/// A parameter the chosen model does not read is greyed out: PTT has no α, Oldroyd-B neither ε
/// nor α, Giesekus no ε, FENE its L², Carreau–Yasuda its own four but not We and β, Newtonian none
/// but Re; the model change sent names the model.
#[test]
fn sliders_the_model_does_not_use_are_greyed_out() {
    let (app, commands) = explorer();
    let mut h = harness(app);
    h.run();
    let disabled = |h: &Harness<'static, Explorer>, label: &str| {
        h.get_by_role_and_label(Role::Slider, label).accesskit_node().is_disabled()
    };
    assert!(!disabled(&h, "ε") && !disabled(&h, "We") && !disabled(&h, "β"), "PTT reads ε, We, β");
    assert!(disabled(&h, "α"), "PTT has no α");
    let cases: [(&str, &[&str], &[&str]); 6] = [
        ("Oldroyd-B", &["ε", "α", "L²"], &["We", "β", "Re"]),
        ("Giesekus", &["ε", "L²"], &["α", "We", "β", "Re"]),
        ("FENE-P", &["ε", "α", "n"], &["L²", "We", "β", "Re"]),
        ("FENE-CR", &["ε", "α", "η_∞/η₀"], &["L²", "We", "β", "Re"]),
        ("Carreau–Yasuda", &["ε", "α", "L²", "We", "β"], &["n", "a", "λ_c U/L", "η_∞/η₀", "Re"]),
        ("Newtonian", &["ε", "α", "L²", "We", "β", "n"], &["Re"]),
    ];
    for (model, greyed, live) in cases {
        h.get_by_role_and_label(Role::ComboBox, "model").click();
        h.run();
        h.get_by_label(model).click();
        h.run();
        for label in greyed {
            assert!(disabled(&h, label), "{model}: {label} should be greyed");
        }
        for label in live {
            assert!(!disabled(&h, label), "{model}: {label} should be live");
        }
        let sent: Vec<Command> = commands.try_iter().collect();
        assert!(
            matches!(sent.last(), Some(Command::SetModel(m)) if m.model.constitutive.to_string() == model),
            "{sent:?}"
        );
    }
}

#[test]
fn pause_and_restart_send_their_commands() {
    let (app, commands) = explorer();
    let mut h = harness(app);
    h.run();
    h.get_by_label("Pause").click();
    h.run();
    assert_eq!(commands.try_iter().collect::<Vec<_>>(), vec![Command::Pause]);
    h.get_by_label("Resume").click();
    h.run();
    assert_eq!(commands.try_iter().collect::<Vec<_>>(), vec![Command::Resume]);
    h.get_by_label("Restart").click();
    h.run();
    let sent: Vec<Command> = commands.try_iter().collect();
    assert!(matches!(sent.as_slice(), [Command::SetModel(_), Command::Restart]), "{sent:?}");
}

#[test]
fn the_window_matches_its_snapshot() {
    // egui_kittest rewrites a differing snapshot when UPDATE_SNAPSHOTS is set, and the test then
    // passes: under CI that would check nothing, so it is refused there (frames.rs ignores it).
    let update = std::env::var("UPDATE_SNAPSHOTS").is_ok_and(|v| !v.is_empty() && v != "0");
    assert!(!(update && std::env::var_os("CI").is_some()), "UPDATE_SNAPSHOTS is set under CI: unset it");
    let (app, _commands) = explorer();
    let mut h = harness(app);
    h.run();
    h.snapshot("explorer_drop_impact");
}

#[test]
fn saved_frame_equals_the_headless_frame() {
    let (app, _commands) = explorer();
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("explorer_save");
    let _ = std::fs::remove_dir_all(&dir);
    let mut h = harness(app);
    h.state_mut().set_out_dir(dir.clone());
    h.run();
    h.get_by_label("Save frame").click();
    h.run();
    let (_, frame) = fixed_frame();
    let saved = image::open(dir.join(format!("frame_{:06}.png", frame.snapshot.step)))
        .expect("saved frame")
        .to_rgba8();
    // The picture as shown: the headless renderer with the explorer's fitted view.
    let mut shown = (*frame.snapshot).clone();
    shown.view = h.state().shown_view().expect("a view");
    let headless = render(&shown, &FrameSettings::default());
    assert!(saved == headless, "the explorer's saved frame differs from the headless renderer's");
}

#[test]
fn the_solver_thread_refuses_an_invalid_parameter_and_keeps_running() {
    // β = 0 with a polymer model is invalid (no solvent viscosity): refused with a message naming
    // the key; the run goes on with the old β; a valid change is applied.
    let (case, _) = fixed_frame();
    let (command_tx, command_rx) = mpsc::channel();
    let (frame_tx, frame_rx) = mpsc::sync_channel(64);
    let worker_case = case.clone();
    let thread = std::thread::spawn(move || worker::run(worker_case, command_rx, frame_tx, || {}));
    let mut bad = worker::ModelChange::of(&case);
    bad.model.beta = Some(0.0);
    command_tx.send(Command::SetModel(bad)).unwrap();
    let mut good = Some(worker::ModelChange::of(&case));
    if let Some(g) = good.as_mut() {
        g.model.epsilon = Some(0.3);
    }
    let (mut refused, mut applied, mut last_case, mut advanced) = (None, false, None, false);
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(30);
    while std::time::Instant::now() < deadline && !(refused.is_some() && applied && advanced) {
        // The valid change once the invalid one is answered (sent at once, it would supersede it).
        if refused.is_some()
            && let Some(g) = good.take()
        {
            command_tx.send(Command::SetModel(g)).unwrap();
        }
        if let Ok(f) = frame_rx.recv_timeout(std::time::Duration::from_millis(200)) {
            for e in &f.events {
                match e {
                    Event::Refused(m) => refused = Some(m.clone()),
                    Event::Applied(_) => applied = true,
                    _ => {}
                }
            }
            advanced |= f.status.step > 0 && applied;
            last_case = Some(f.case.clone());
        }
    }
    drop(command_tx);
    drop(frame_rx);
    thread.join().unwrap();
    let msg = refused.expect("the invalid β was not refused");
    assert!(msg.contains("model.beta"), "{msg}");
    assert!(applied && advanced, "the valid change was not applied or the run stopped");
    let c = last_case.unwrap();
    assert_eq!(c.model().beta, case.model().beta, "the refused β leaked into the run");
    assert_eq!(c.model().epsilon, Some(0.3));
}

#[test]
fn the_symmetry_switch_loads_the_same_drop_as_a_round_one() {
    // Axisymmetric sends the shown (planar) case back with only drop.symmetry changed.
    let (app, commands) = explorer();
    let mut h = harness(app);
    h.run();
    h.get_by_label("Axisymmetric").click();
    h.run();
    let sent: Vec<Command> = commands.try_iter().collect();
    let Some(Command::LoadCase(round)) = sent.last() else { panic!("no case loaded: {sent:?}") };
    let (planar, _) = fixed_frame();
    assert!(round.flow().axisymmetric(), "the loaded drop is round");
    let expected = planar.with_overrides(&["drop.symmetry=axisymmetric".into()]).expect("valid");
    assert_eq!(**round, expected, "only the symmetry may change");
}

#[test]
fn the_controls_and_legends_use_the_display_names() {
    // The model, form and pair weight by their names (no Rust `Debug` names such as `PttLinear`):
    // the combo boxes' values, and the model in the legends.
    let (app, _commands) = explorer();
    let mut h = harness(app);
    h.run();
    for (combo, shown) in [("model", "linear PTT"), ("form", "principal"), ("pairs", "excess")] {
        let node = h.get_by_role_and_label(Role::ComboBox, combo);
        assert_eq!(node.value().as_deref(), Some(shown), "{combo}");
    }
    assert!(h.query_all_by_label_contains("linear PTT ε=0.01").next().is_some(), "legend");
    for debug in ["PttLinear", "Principal", "Excess"] {
        assert!(
            h.query_all_by_label_contains(debug).next().is_none(),
            "a widget shows the Debug name {debug:?}"
        );
    }
}

#[test]
fn keyboard_shortcuts_pause_step_and_restart() {
    // Space pauses (and resumes), S steps, R restarts with the parameters shown.
    let (app, commands) = explorer();
    let mut h = harness(app);
    h.run();
    h.key_press(egui::Key::Space);
    h.run();
    assert_eq!(commands.try_iter().collect::<Vec<_>>(), vec![Command::Pause]);
    h.key_press(egui::Key::S);
    h.run();
    assert_eq!(commands.try_iter().collect::<Vec<_>>(), vec![Command::Step]);
    h.key_press(egui::Key::Space);
    h.run();
    assert_eq!(commands.try_iter().collect::<Vec<_>>(), vec![Command::Resume]);
    h.key_press(egui::Key::R);
    h.run();
    let sent: Vec<Command> = commands.try_iter().collect();
    assert!(matches!(sent.as_slice(), [Command::SetModel(_), Command::Restart]), "{sent:?}");
}

/// The fitted view holds every fluid particle, and the plate beneath, with a margin of at least r₀.
#[test]
fn the_view_fits_the_fluid_with_a_margin() {
    let (_, frame) = fixed_frame();
    let (app, _commands) = explorer();
    let mut h = harness(app);
    h.run();
    let (lo, hi) = h.state().shown_view().expect("a view");
    let r0 = frame.snapshot.spacing;
    for x in &frame.snapshot.x {
        assert!(
            x.x - lo.x >= r0 && hi.x - x.x >= r0 && x.y - lo.y >= r0 && hi.y - x.y >= r0,
            "{x} near {lo}–{hi}"
        );
    }
    assert!(lo.y < 0.0, "the plate's surface y = 0 is in view");
    // Much tighter than the case's frame box, which is five drop diameters wide.
    assert!(hi.x - lo.x < 0.5 * (frame.snapshot.view.1.x - frame.snapshot.view.0.x));
}

/// An explorer on a live solver thread; returns it with the thread's handle.
fn live(sets: &[&str]) -> (Harness<'static, Explorer>, std::thread::JoinHandle<()>) {
    live_case("cases/drop_ptt.toml", sets)
}

/// The explorer on case file `path` with `sets`, its solver on a thread of its own.
fn live_case(path: &str, sets: &[&str]) -> (Harness<'static, Explorer>, std::thread::JoinHandle<()>) {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let case = Case::load(Path::new(path), &sets).expect("valid case");
    let (command_tx, command_rx) = mpsc::channel();
    let (frame_tx, frame_rx) = mpsc::sync_channel(4);
    let worker_case = case.clone();
    let thread = std::thread::spawn(move || worker::run(worker_case, command_rx, frame_tx, || {}));
    (harness(Explorer::new(command_tx, frame_rx, &case, None)), thread)
}

/// Steps the window until `done` holds (at most 60 s).
fn until(h: &mut Harness<'static, Explorer>, what: &str, done: impl Fn(&Explorer) -> bool) {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    while !done(h.state()) {
        assert!(std::time::Instant::now() < deadline, "timed out waiting for {what}");
        h.step();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    h.run();
}

/// Points the explorer's exports at an empty scratch folder.
fn scratch_out(h: &mut Harness<'static, Explorer>, name: &str) {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    h.state_mut().set_out_dir(dir);
}

fn close(h: Harness<'static, Explorer>, thread: std::thread::JoinHandle<()>) {
    drop(h); // hangs up the channels, which ends the solver thread
    thread.join().unwrap();
}

/// Every sample of every run lies inside the drop's two plots (width, then centroid velocity).
fn assert_runs_inside_plots(app: &Explorer) {
    let [(wx, wy), (vx, vy)] = [app.plot_bounds[0], app.plot_bounds[1]];
    for run in app.previous.iter().chain([&app.current]) {
        for s in &run.samples {
            let inside = |v: f64, r: [f64; 2]| (r[0]..=r[1]).contains(&v);
            let (width, v) = (s.values[0].expect("width"), s.values[1].expect("vy"));
            assert!(
                inside(s.t, wx) && inside(width, wy),
                "{}: width {width} at t = {} outside {wx:?} {wy:?}",
                run.label,
                s.t
            );
            assert!(
                inside(s.t, vx) && inside(v, vy),
                "{}: v {v} at t = {} outside {vx:?} {vy:?}",
                run.label,
                s.t
            );
        }
    }
}

#[test]
fn the_round_drop_width_peak_stays_inside_its_plot() {
    // Seen under Xvfb: the round drop's width peak (0.0347 m at t ≈ 0.078 s) ran off the top. The
    // peak is 0.0338 m since the drop conserves axial momentum; the check below makes sure the run
    // still reaches it, so that the plot's top is what is tested.
    let (mut h, thread) =
        live_case("cases/drop_axisymmetric.toml", &["discretisation.spacing=4e-4", "time.end=0.08"]);
    until(&mut h, "the run to end", |a| a.status().finished);
    for _ in 0..3 {
        h.run(); // the plots take in the last samples
    }
    let app = h.state();
    assert_runs_inside_plots(app);
    let peak = app.current.samples.iter().filter_map(|s| s.values[0]).fold(0.0, f64::max);
    assert!(peak > 0.0335, "the peak {peak} m");
    assert!(
        peak < app.legend_floors[0],
        "the peak {peak} m reaches the legend's band from {}",
        app.legend_floors[0]
    );
    close(h, thread);
}

#[test]
fn after_a_restart_at_a_higher_epsilon_every_run_stays_inside_the_plots() {
    let (mut h, thread) = live(&["discretisation.spacing=8e-4", "time.end=0.034"]);
    scratch_out(&mut h, "explorer_record");
    h.get_by_label("Record").click();
    until(&mut h, "the first run to end", |a| a.status().finished);
    h.get_by_label("Stop recording").click();
    h.run();
    // The recording of the first run: an animated PNG of the frames shown.
    let message = format!("{:?}", h.state().message);
    assert!(message.contains("recording_000.png") && message.contains("frames"), "{message}");
    h.get_by_role_and_label(Role::Slider, "ε").set_value_accesskit(0.75);
    h.run();
    h.get_by_label("Restart").click();
    until(&mut h, "the second run", |a| !a.previous.is_empty() && a.status().finished);
    for _ in 0..3 {
        h.run(); // the plots take in the last samples
    }
    let app = h.state();
    assert_eq!(app.previous.len(), 1);
    assert_runs_inside_plots(app);
    assert!(app.current.label.contains("ε=0.75"), "{}", app.current.label);
    close(h, thread);
}

#[test]
fn the_caption_shows_a_new_epsilon_at_once_while_paused() {
    let (mut h, thread) = live(&["discretisation.spacing=8e-4"]);
    h.get_by_label("Pause").click();
    until(&mut h, "a first frame", |a| a.caption().is_some());
    h.get_by_role_and_label(Role::Slider, "ε").set_value_accesskit(0.4);
    until(&mut h, "the caption with ε = 0.4", |a| a.caption().is_some_and(|c| c.contains("ε = 0.4")));
    assert!(h.state().status().paused);
    close(h, thread);
}

#[test]
fn a_finished_run_goes_on_when_its_end_time_is_raised() {
    let (mut h, thread) = live(&["discretisation.spacing=8e-4", "time.end=0.002"]);
    until(&mut h, "the run to end", |a| a.status().finished);
    let stopped_at = h.state().status().time;
    assert!(stopped_at < 0.0021, "{stopped_at}");
    h.get_by_role_and_label(Role::SpinButton, "end time").set_value_accesskit(0.004);
    until(&mut h, "the run to reach the new end", |a| a.status().finished && a.status().time > 0.0039);
    assert!(h.state().current.samples.iter().any(|s| s.t > 0.003), "the plots go on with the run");
    close(h, thread);
}

#[test]
fn a_saved_state_loads_back_where_it_was() {
    let (mut h, thread) = live(&["discretisation.spacing=8e-4", "time.end=0.003"]);
    scratch_out(&mut h, "explorer_state");
    until(&mut h, "the run to end", |a| a.status().finished);
    let saved = h.state().status().clone();
    h.get_by_label("Save state").click();
    until(&mut h, "the state saved", |a| format!("{:?}", a.message).contains("saved the state"));
    h.get_by_label("Restart").click();
    until(&mut h, "the restart", |a| a.status().step < saved.step);
    h.get_by_label("Load state").click();
    until(&mut h, "the state loaded", |a| format!("{:?}", a.message).contains("continuing from"));
    assert_eq!((h.state().status().step, h.state().status().time), (saved.step, saved.time));
    close(h, thread);
}

// The explorer under an exploring hand: a seeded random walk of actions on a live solver thread —
// sliders to random and extreme values, model and form changes, case and symmetry switches,
// resolution changes, pause / step / restart, end times, clear — and after each: no panic, an
// invalid value refused with a visible message while the run goes on, a diverged run shown with
// its diagnosis and recovered by Restart, and bounded memory (the plots keep at most `MAX_RUNS`
// runs of at most `MAX_SAMPLES` samples). `cargo test` runs it for a few seconds with a fixed
// seed; `PTT_SPH_STRESS_SECONDS=600 PTT_SPH_STRESS_SEED=7` runs a longer soak.

/// xorshift64*: a seeded, dependency-free sequence for the walk.
struct Walk(u64);

impl Walk {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    /// The low end, the high end, or a point between (log-uniform where the slider is).
    fn value(&mut self, lo: f64, hi: f64, log: bool) -> f64 {
        let u = (self.next() >> 11) as f64 / (1u64 << 53) as f64;
        match self.below(4) {
            0 => lo,
            1 => hi,
            _ if log => (lo.ln() + u * (hi.ln() - lo.ln())).exp(),
            _ => lo + u * (hi - lo),
        }
    }
}

fn env_or<T: std::str::FromStr>(key: &str, default: T) -> T {
    std::env::var(key).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

const BUTTONS: [&str; 11] = [
    "Step",
    "Restart",
    "Drop (PTT)",
    "Drop (Newtonian)",
    "Channel",
    "Drop (round)",
    "Pipe",
    "Apply resolution (restarts)",
    "Clear earlier runs",
    "Reset view",
    "Planar",
];
const SLIDERS: [(&str, f64, f64, bool); 6] = [
    ("ε", 0.0, 1.0, false),
    ("We", 0.01, 10.0, true),
    ("β", 0.0, 1.0, false),
    ("Re", 0.01, 100.0, true),
    ("coefficient", 0.0, 1.0, false),
    ("r₀ [m]", 2e-4, 0.05, true),
];
const CHOICES: [(&str, &[&str]); 3] = [
    ("model", &["Newtonian", "Oldroyd-B", "linear PTT", "exponential PTT"]),
    ("form", &["principal", "seed", "none"]),
    ("pairs", &["excess", "seed", "all"]),
];

#[test]
fn a_random_walk_of_actions_leaves_the_explorer_working() {
    let seconds: f64 = env_or("PTT_SPH_STRESS_SECONDS", 6.0);
    let mut walk = Walk(env_or("PTT_SPH_STRESS_SEED", 0x5eed_u64) | 1);
    let (mut h, thread) = live(&["discretisation.spacing=8e-4"]);
    h.run();

    let started = Instant::now();
    let (mut actions, mut refusals, mut divergences, mut restarts) = (0, 0, 0, 0);
    let mut log: Vec<String> = Vec::new();
    while started.elapsed().as_secs_f64() < seconds {
        let action = match walk.below(6) {
            0 | 1 => {
                let (label, lo, hi, log_scale) = SLIDERS[walk.below(SLIDERS.len())];
                let v = walk.value(lo, hi, log_scale);
                if let Some(s) = h.query_by_role_and_label(Role::Slider, label) {
                    s.set_value_accesskit(v);
                }
                format!("{label} = {v:.4}")
            }
            2 => {
                let label = BUTTONS[walk.below(BUTTONS.len())];
                if let Some(b) = h.query_by_label(label) {
                    b.click();
                }
                label.to_string()
            }
            3 => {
                let (combo, options) = CHOICES[walk.below(CHOICES.len())];
                let option = options[walk.below(options.len())];
                if let Some(c) = h.query_by_role_and_label(Role::ComboBox, combo) {
                    c.click();
                    h.run_steps(2);
                    if let Some(o) = h.query_all_by_label(option).last() {
                        o.click();
                    }
                }
                format!("{combo}: {option}")
            }
            4 => {
                let label = if h.query_by_label("Pause").is_some() { "Pause" } else { "Resume" };
                h.get_by_label(label).click();
                label.to_string()
            }
            _ => {
                let end = walk.value(1e-4, 0.2, true);
                if let Some(s) = h.query_by_role_and_label(Role::SpinButton, "end time") {
                    s.set_value_accesskit(end);
                }
                format!("end time = {end:.4}")
            }
        };
        actions += 1;
        log.push(action.clone());
        for _ in 0..2 {
            h.step();
        }
        let app = h.state();
        let message = format!("{:?}", app.message);
        refusals += usize::from(message.contains("refused"));
        // Bounded memory, whatever was done.
        assert!(app.previous.len() <= MAX_RUNS, "{} runs kept", app.previous.len());
        for run in app.previous.iter().chain([&app.current]) {
            assert!(run.samples.len() <= MAX_SAMPLES + 1000, "{} samples in one run", run.samples.len());
        }
        // A diverged run says why, and Restart (with sane parameters) recovers it.
        if app.status().diverged {
            divergences += 1;
            assert!(message.contains("step") && message.contains("t ="), "no diagnosis shown: {message}");
            h.get_by_role_and_label(Role::Slider, "β").set_value_accesskit(0.5);
            h.get_by_role_and_label(Role::Slider, "coefficient").set_value_accesskit(0.6);
            h.get_by_role_and_label(Role::SpinButton, "end time").set_value_accesskit(0.01);
            h.get_by_label("Drop (PTT)").click();
            let deadline = Instant::now() + Duration::from_secs(30);
            while h.state().status().diverged {
                assert!(
                    Instant::now() < deadline,
                    "no recovery after: {:?}",
                    &log[log.len().saturating_sub(10)..]
                );
                h.step();
                std::thread::sleep(Duration::from_millis(5));
            }
            restarts += 1;
        }
    }
    let walked = started.elapsed().as_secs_f64();
    assert!(refusals > 0, "the walk never met an invalid value (β = 0 with a polymer model)");
    // Still alive at the end: the solver thread answers with frames.
    let step0 = h.state().status().step;
    if h.query_by_label("Resume").is_some() {
        h.get_by_label("Resume").click();
    }
    h.get_by_label("Drop (PTT)").click();
    let deadline = Instant::now() + Duration::from_secs(30);
    while h.state().status().step == step0 || h.state().status().step == 0 {
        let a = h.state();
        assert!(
            Instant::now() < deadline,
            "the solver stopped answering (thread ended: {}): {:?} {:?}; last actions {:?}",
            thread.is_finished(),
            a.status(),
            a.message,
            &log[log.len().saturating_sub(8)..]
        );
        h.step();
        std::thread::sleep(Duration::from_millis(5));
    }
    eprintln!(
        "{actions} actions in {walked:.1} s (then {:.1} s to a fresh run): {refusals} frames showed a refusal, {divergences} divergences, {restarts} recovered",
        started.elapsed().as_secs_f64() - walked
    );
    close(h, thread);
}

/// A run that diverges is shown as diverged with its diagnosis (step, time, quantity), and
/// Restart starts it again from t = 0.
#[test]
fn a_diverged_run_shows_its_diagnosis_and_restarts() {
    // A density guard of 1e-5 trips at the first contact with the plate.
    let (mut h, thread) = live(&["discretisation.spacing=8e-4", "guard.max_density_deviation=1e-5"]);
    until(&mut h, "the divergence", |a| a.status().diverged);
    let diverged_at = h.state().status().time;
    let message = format!("{:?}", h.state().message);
    assert!(message.contains("density") && message.contains("step") && message.contains("t ="), "{message}");
    h.run();
    assert!(h.query_by_label_contains("DIVERGED").is_some(), "the status bar says so");
    h.get_by_label("Restart").click();
    until(&mut h, "the restart", |a| !a.status().diverged && a.status().time < 0.5 * diverged_at);
    close(h, thread);
}

#[test]
fn the_explorer_refuses_a_run_too_large_to_explore() {
    // The seed channel at r₀ = 2e-4 (the finest drop resolution): 5×10⁶ particles.
    let fine =
        Case::load(Path::new("cases/poiseuille_ptt.toml"), &["discretisation.spacing=2e-4".into()]).unwrap();
    let e = worker::fits_explorer(&fine).unwrap_err().to_string();
    assert!(e.contains("discretisation.spacing") && e.contains("--headless"), "{e}");
    let coarse = Case::load(Path::new("cases/drop_ptt.toml"), &[]).unwrap();
    assert!(worker::fits_explorer(&coarse).is_ok(), "the paper drop is explored");
}

#[test]
fn a_file_dialog_does_not_hold_up_the_window() {
    // The native dialog runs on a thread of its own (here, with no desktop portal, it answers
    // nothing at once): the window goes on drawing and answering its buttons meanwhile.
    let (app, commands) = explorer();
    let mut h = harness(app);
    h.run();
    h.get_by_label("Browse…").click();
    h.run();
    h.get_by_label("Pause").click();
    h.run();
    assert_eq!(commands.try_iter().collect::<Vec<_>>(), vec![Command::Pause]);
}
