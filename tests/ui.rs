//! The explorer driven by label with egui_kittest, from a fixed frame (no live solver thread).

use egui_kittest::{Harness, kittest::Queryable as _};
use ptt_sph::case::Case;
use ptt_sph::headless::simulate;
use ptt_sph::render::{FrameSettings, Snapshot, render};
use ptt_sph::ui::app::Explorer;
use ptt_sph::ui::worker::{self, Command, Event, Frame, Status};
use std::path::Path;
use std::sync::Arc;
use std::sync::mpsc::{self, Receiver};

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
            samples.push(worker::sample(&case, s, None));
        }
    })
    .expect("stable");
    let status = Status {
        time: solver.time,
        step: solver.step,
        dt: solver.params.dt,
        particles: solver.n_fluid(),
        ..Status::default()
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
    for (label, value) in [("ε", 0.5), ("We", 2.0), ("β", 0.3), ("Re", 10.0)] {
        h.get_by_role_and_label(egui::accesskit::Role::Slider, label).set_value_accesskit(value);
        h.run();
        let sent: Vec<Command> = commands.try_iter().collect();
        let Some(Command::SetModel(m)) = sent.last() else {
            panic!("{label}: no parameter command in {sent:?}")
        };
        let got = match label {
            "ε" => m.epsilon,
            "We" => m.we,
            "β" => m.beta,
            _ => m.re,
        };
        assert!((got - value).abs() < 1e-9, "{label}: solver got {got}, slider set {value}");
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
    bad.beta = 0.0;
    command_tx.send(Command::SetModel(bad)).unwrap();
    let mut good = Some(worker::ModelChange::of(&case));
    if let Some(g) = good.as_mut() {
        g.epsilon = 0.3;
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
    assert_eq!(c.model.beta, case.model.beta, "the refused β leaked into the run");
    assert_eq!(c.model.epsilon, 0.3);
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
    let (mut planar, _) = fixed_frame();
    assert_eq!(round.drop.as_ref().map(|d| d.symmetry), Some(ptt_sph::case::Symmetry::Axisymmetric));
    if let Some(d) = planar.drop.as_mut() {
        d.symmetry = ptt_sph::case::Symmetry::Axisymmetric;
    }
    assert_eq!(**round, planar, "only the symmetry may change");
}

#[test]
fn the_controls_and_legends_use_the_display_names() {
    // The model, form and pair weight by their names (no Rust `Debug` names such as `PttLinear`):
    // the combo boxes' values, and the model in the legends.
    let (app, _commands) = explorer();
    let mut h = harness(app);
    h.run();
    for (combo, shown) in [("model", "linear PTT"), ("form", "principal"), ("pairs", "excess")] {
        let node = h.get_by_role_and_label(egui::accesskit::Role::ComboBox, combo);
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
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let case = Case::load(Path::new("cases/drop_ptt.toml"), &sets).expect("valid case");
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

fn close(h: Harness<'static, Explorer>, thread: std::thread::JoinHandle<()>) {
    drop(h); // hangs up the channels, which ends the solver thread
    thread.join().unwrap();
}

#[test]
fn after_a_restart_at_a_higher_epsilon_every_run_stays_inside_the_plots() {
    let (mut h, thread) = live(&["discretisation.spacing=8e-4", "time.end=0.034"]);
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("explorer_record");
    let _ = std::fs::remove_dir_all(&dir);
    h.state_mut().set_out_dir(dir.clone());
    h.get_by_label("Record").click();
    until(&mut h, "the first run to end", |a| a.status().finished);
    h.get_by_label("Stop recording").click();
    h.run();
    // The recording of the first run: an animated PNG of the frames shown.
    let message = format!("{:?}", h.state().message);
    assert!(message.contains("recording_000.png") && message.contains("frames"), "{message}");
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "ε").set_value_accesskit(0.75);
    h.run();
    h.get_by_label("Restart").click();
    until(&mut h, "the second run", |a| !a.previous.is_empty() && a.status().finished);
    for _ in 0..3 {
        h.run(); // the plots take in the last samples
    }
    let app = h.state();
    assert_eq!(app.previous.len(), 1);
    let [(wx, wy), (vx, vy)] = [app.plot_bounds[0], app.plot_bounds[1]];
    for run in app.previous.iter().chain([&app.current]) {
        for s in &run.samples {
            let inside = |v: f64, r: [f64; 2]| (r[0]..=r[1]).contains(&v);
            assert!(
                inside(s.t, wx) && inside(s.width, wy),
                "{}: width {} at t = {} outside {wx:?} {wy:?}",
                run.label,
                s.width,
                s.t
            );
            assert!(
                inside(s.t, vx) && inside(s.velocity, vy),
                "{}: v {} at t = {} outside {vx:?} {vy:?}",
                run.label,
                s.velocity,
                s.t
            );
        }
    }
    assert!(app.current.label.contains("ε=0.75"), "{}", app.current.label);
    close(h, thread);
}

#[test]
fn the_caption_shows_a_new_epsilon_at_once_while_paused() {
    let (mut h, thread) = live(&["discretisation.spacing=8e-4"]);
    h.get_by_label("Pause").click();
    until(&mut h, "a first frame", |a| a.caption().is_some());
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "ε").set_value_accesskit(0.4);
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
    h.get_by_role_and_label(egui::accesskit::Role::SpinButton, "end time").set_value_accesskit(0.004);
    until(&mut h, "the run to reach the new end", |a| a.status().finished && a.status().time > 0.0039);
    assert!(h.state().current.samples.iter().any(|s| s.t > 0.003), "the plots go on with the run");
    close(h, thread);
}

#[test]
fn a_saved_state_loads_back_where_it_was() {
    let (mut h, thread) = live(&["discretisation.spacing=8e-4", "time.end=0.003"]);
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("explorer_state");
    let _ = std::fs::remove_dir_all(&dir);
    h.state_mut().set_out_dir(dir.clone());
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
