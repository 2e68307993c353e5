//! The explorer under an exploring hand: a seeded random walk of actions on a live solver thread —
//! sliders to random and extreme values, model and form changes, case and symmetry switches,
//! resolution changes, pause / step / restart, end times, clear — and after each: no panic, an
//! invalid value refused with a visible message while the run goes on, a diverged run shown with
//! its diagnosis and recovered by Restart, and bounded memory (the plots keep at most
//! `MAX_RUNS` runs of at most `MAX_SAMPLES` samples).
//!
//! `cargo test` runs it for a few seconds with a fixed seed; `PTT_SPH_STRESS_SECONDS=600
//! PTT_SPH_STRESS_SEED=7` runs a longer soak.

use egui::accesskit::Role;
use egui_kittest::{Harness, kittest::Queryable as _};
use ptt_sph::case::Case;
use ptt_sph::ui::app::{Explorer, MAX_RUNS, MAX_SAMPLES};
use ptt_sph::ui::worker;
use std::path::Path;
use std::sync::mpsc;
use std::time::{Duration, Instant};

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
    let case = Case::load(Path::new("cases/drop_ptt.toml"), &["discretisation.spacing=8e-4".into()]).unwrap();
    let (command_tx, command_rx) = mpsc::channel();
    let (frame_tx, frame_rx) = mpsc::sync_channel(4);
    let worker_case = case.clone();
    let thread = std::thread::spawn(move || worker::run(worker_case, command_rx, frame_tx, || {}));
    let app = Explorer::new(command_tx, frame_rx, &case, None);
    let mut h =
        Harness::builder().with_size([1280.0, 800.0]).build_ui_state(|ui, a: &mut Explorer| a.show(ui), app);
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
    drop(h);
    thread.join().expect("the solver thread did not panic");
}

/// A run that diverges is shown as diverged with its diagnosis (step, time, quantity), and
/// Restart starts it again from t = 0.
#[test]
fn a_diverged_run_shows_its_diagnosis_and_restarts() {
    // A density guard of 1e-5 trips at the first contact with the plate.
    let sets = ["discretisation.spacing=8e-4".into(), "guard.max_density_deviation=1e-5".into()];
    let case = Case::load(Path::new("cases/drop_ptt.toml"), &sets).unwrap();
    let (command_tx, command_rx) = mpsc::channel();
    let (frame_tx, frame_rx) = mpsc::sync_channel(4);
    let worker_case = case.clone();
    let thread = std::thread::spawn(move || worker::run(worker_case, command_rx, frame_tx, || {}));
    let app = Explorer::new(command_tx, frame_rx, &case, None);
    let mut h =
        Harness::builder().with_size([1280.0, 800.0]).build_ui_state(|ui, a: &mut Explorer| a.show(ui), app);
    let wait = |h: &mut Harness<'static, Explorer>, what: &str, done: &dyn Fn(&Explorer) -> bool| {
        let deadline = Instant::now() + Duration::from_secs(60);
        while !done(h.state()) {
            assert!(Instant::now() < deadline, "timed out waiting for {what}");
            h.step();
            std::thread::sleep(Duration::from_millis(5));
        }
    };
    wait(&mut h, "the divergence", &|a| a.status().diverged);
    let diverged_at = h.state().status().time;
    let message = format!("{:?}", h.state().message);
    assert!(message.contains("density") && message.contains("step") && message.contains("t ="), "{message}");
    h.run();
    assert!(h.query_by_label_contains("DIVERGED").is_some(), "the status bar says so");
    h.get_by_label("Restart").click();
    wait(&mut h, "the restart", &|a| !a.status().diverged && a.status().time < 0.5 * diverged_at);
    drop(h);
    thread.join().unwrap();
}
