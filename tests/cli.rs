//! The command-line contract: exit codes 0 / 2 / 3, messages that name the key, nothing written
//! for bad input, intact output after a divergence, identical results for any thread count.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod support;
use support::{bin, scratch, stderr};

fn headless(case: &str, out: &Path, extra: &[&str]) -> Output {
    let mut cmd = bin();
    cmd.args(["--headless", case, "--no-frames", "--out"]).arg(out).args(extra);
    cmd.output().expect("binary runs")
}

#[test]
fn invalid_values_exit_2_and_name_the_key() {
    let cases = [
        ("model.beta=1.5", "model.beta"),
        ("model.re=0", "model.re"),
        ("model.we=-1", "model.we"),
        ("discretisation.spacing=0", "discretisation.spacing"),
        ("discretisation.spacing=0.3", "discretisation.spacing"),
        ("time.end=-1", "time.end"),
        ("time.dt=0", "time.dt"),
        ("model.constitutive=maxwell", "constitutive"),
        ("artificial_stress.form=magic", "form"),
        ("artificial_stress.pair_weight=all", "pair_weight"),
        ("discretisation.smoothing=local", "discretisation.smoothing"), // a planar channel
        ("discretisation.smoothing=adaptive", "smoothing"),
        ("discretisation.hoop_continuity=kernel", "discretisation.hoop_continuity"), // a planar channel
        ("discretisation.hoop_continuity=own", "hoop_continuity"),
        ("model.colour=3", "colour"),
        ("model.beta=\"high\"", "beta"),
        ("channel.length=0.05", "channel.length"),
        ("fluid.artificial_viscosity=-0.1", "fluid.artificial_viscosity"),
        ("fluid.density_diffusion=2", "fluid.density_diffusion"),
        ("output.view=[0.0, 0.0, -1.0, 1.0]", "output.view"),
        ("output.view=[0.0, 0.0, 1.0]", "view"),
    ];
    for (set, key) in cases {
        let out = scratch("invalid");
        let o = headless("cases/poiseuille_oldroyd_b.toml", &out, &["--set", set]);
        assert_eq!(o.status.code(), Some(2), "--set {set}: {}", stderr(&o));
        assert!(stderr(&o).contains(key), "--set {set}: message does not name {key}: {}", stderr(&o));
        assert!(!out.exists(), "--set {set}: wrote {}", out.display());
    }
    // A model's own key is checked where the model reads it, named with its range: PTT's ε,
    // Giesekus's α, FENE's L², Carreau–Yasuda's n and λ_c.
    let own = [
        ("cases/poiseuille_ptt.toml", "model.epsilon=-0.1", "must lie in [0, ∞)"),
        ("cases/poiseuille_giesekus.toml", "model.alpha=0.7", "must lie in [0, 0.5]"),
        ("cases/poiseuille_fene_p.toml", "model.extensibility=2", "must lie in (3, ∞)"),
        ("cases/poiseuille_carreau.toml", "model.power_index=0", "must lie in (0, ∞)"),
        ("cases/poiseuille_carreau.toml", "model.carreau_we=-1", "must lie in [0, ∞)"),
    ];
    for (case, set, range) in own {
        let out = scratch("invalid_own");
        let o = headless(case, &out, &["--set", set]);
        let key = set.split('=').next().unwrap();
        assert_eq!(o.status.code(), Some(2), "--set {set}: {}", stderr(&o));
        assert!(stderr(&o).contains(key) && stderr(&o).contains(range), "--set {set}: {}", stderr(&o));
        assert!(!out.exists(), "--set {set}: wrote {}", out.display());
    }
    // The soak reads its --set like headless does.
    let o = bin().args(["soak", "--steps", "1", "--set", "time.dt=0"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "soak: {}", stderr(&o));
    assert!(stderr(&o).contains("time.dt"), "soak: {}", stderr(&o));
    // Geometry errors of the drop.
    for (set, key) in
        [("drop.centre=[0.0, 0.005]", "drop.centre"), ("drop.centre=[0.3, 0.04]", "drop.centre")]
    {
        let o = headless("cases/drop_ptt.toml", &scratch("invalid_drop"), &["--set", set]);
        assert_eq!(o.status.code(), Some(2), "--set {set}");
        assert!(stderr(&o).contains(key), "--set {set}: {}", stderr(&o));
    }
}

#[test]
fn a_key_the_model_does_not_use_is_a_warning_that_names_it() {
    // PTT's ε given to Oldroyd-B: the run goes on (exit 0) and stderr names the key.
    let out = scratch("unused_key");
    let o = headless("poiseuille_oldroyd_b", &out, &["--end-time", "0.01", "--set", "model.epsilon=0.3"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning: model.epsilon is not used by the Oldroyd-B model"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_missing_required_key_is_named_with_its_line() {
    let dir = scratch("missing_key");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string("cases/poiseuille_newtonian.toml").unwrap().replace("re = 0.1", "");
    let file = dir.join("case.toml");
    std::fs::write(&file, text).unwrap();
    let o = headless(file.to_str().unwrap(), &dir.join("out"), &[]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("missing field `re`") && e.contains("line"), "{e}");
}

#[test]
fn a_diverging_run_exits_3_with_a_diagnosis_and_keeps_its_output() {
    // dt = 0.04 s is 110 times the automatic 3.6e-4 s.
    let out = scratch("diverge");
    let o = headless("cases/poiseuille_oldroyd_b.toml", &out, &["--set", "time.dt=0.04"]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("diverged at step") && e.contains("particle"), "{e}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "diverged");
    let step = summary["step"].as_u64().unwrap();
    assert!(step <= 20, "stopped only at step {step}");
    let probes = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let mut lines = probes.lines();
    let columns = lines.next().unwrap().split(',').count();
    for line in lines {
        let values: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(values.len(), columns, "a half-written row: {line}");
    }
}

#[test]
fn probes_are_identical_for_one_and_two_threads() {
    let run = |threads: &str| {
        let out = scratch(&format!("threads_{threads}"));
        let o = headless("cases/poiseuille_ptt.toml", &out, &["--end-time", "0.3", "--threads", threads]);
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read(out.join("probes.csv")).unwrap()
    };
    assert_eq!(run("1"), run("2"));
}

#[test]
fn another_case_results_are_not_overwritten() {
    let out = scratch("no_overwrite");
    let o = headless("cases/poiseuille_newtonian.toml", &out, &["--end-time", "0.001"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = std::fs::read(out.join("summary.json")).unwrap();
    let o = headless("cases/poiseuille_ptt.toml", &out, &["--end-time", "0.001"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--overwrite"), "{}", stderr(&o));
    assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), before);
}

#[test]
fn an_unwritable_output_folder_is_refused_before_the_run() {
    // A folder below a regular file cannot be created.
    let dir = scratch("unwritable");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let o = headless("cases/poiseuille_newtonian.toml", &file.join("out"), &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--out"), "{}", stderr(&o));
}

#[test]
fn a_killed_run_leaves_whole_rows_and_whole_frames() {
    let out = scratch("killed");
    let mut child = bin()
        .args(["--headless", "cases/drop_ptt.toml", "--set", "discretisation.spacing=4e-4"])
        .args(["--frame-interval", "0.0005", "--size", "320x200", "--out"])
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("binary starts");
    // Kill once a few frames exist (or after 20 s at the latest).
    let frames = out.join("frames");
    for _ in 0..200 {
        std::thread::sleep(std::time::Duration::from_millis(100));
        if std::fs::read_dir(&frames).map(|d| d.count()).unwrap_or(0) >= 4 {
            break;
        }
    }
    child.kill().expect("kill");
    child.wait().expect("reaped");
    let probes = std::fs::read_to_string(out.join("probes.csv")).expect("probes written before the kill");
    let mut lines = probes.lines();
    let columns = lines.next().expect("header").split(',').count();
    let rows: Vec<&str> = lines.collect();
    assert!(!rows.is_empty(), "no probe rows before the kill");
    for row in rows {
        let values: Result<Vec<f64>, _> = row.split(',').map(str::parse::<f64>).collect();
        assert!(values.is_ok_and(|v| v.len() == columns), "a half-written row: {row}");
    }
    let mut decoded = 0;
    for entry in std::fs::read_dir(&frames).expect("frames folder") {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "png") {
            image::open(&path).unwrap_or_else(|e| panic!("{} is not a whole PNG: {e}", path.display()));
            decoded += 1;
        }
    }
    assert!(decoded >= 1, "no frame survived");
    assert!(
        !out.join("summary.json").exists()
            || serde_json::from_str::<serde_json::Value>(
                &std::fs::read_to_string(out.join("summary.json")).unwrap()
            )
            .is_ok()
    );
}

/// An in-process sweep of a coarse channel case (r₀ = 0.04, length 0.24) to `end`.
fn coarse_channel_sweep(case: &str, vary: &str, out: &Path, end: f64) -> std::process::Output {
    bin()
        .args(["sweep", case, "--vary", vary, "--out"])
        .arg(out)
        .args(["--set", &format!("time.end={end}")])
        .args(["--set", "channel.length=0.24", "--set", "discretisation.spacing=0.04"])
        .output()
        .unwrap()
}

#[test]
fn a_tiny_sweep_writes_standalone_runs_and_a_combined_csv() {
    let out = scratch("sweep");
    let o = coarse_channel_sweep("cases/poiseuille_ptt.toml", "model.we=0.05,0.1", &out, 0.2);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..3], &["model.we", "t", "u_p2"]);
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    // Each point's rows equal its own standalone run's probes.csv, with the value in front.
    for we in ["0.05", "0.1"] {
        let run = out.join("runs").join(format!("model.we={we}"));
        let own = std::fs::read_to_string(run.join("probes.csv")).unwrap();
        let own_rows = own.lines().skip(1).count();
        let mine: Vec<&Vec<f64>> = rows.iter().filter(|r| r[0] == we.parse::<f64>().unwrap()).collect();
        assert_eq!(mine.len(), own_rows, "rows of model.we={we}");
        assert!(run.join("summary.json").exists());
    }
    // Larger We: a later, higher first velocity peak (the seed's fig 4a), already by t = 0.2.
    let last_u = |we: f64| rows.iter().rfind(|r| r[0] == we).map(|r| r[2]).unwrap();
    assert!(last_u(0.1) > last_u(0.05), "u_p2 at t = 0.2: {} vs {}", last_u(0.1), last_u(0.05));
    assert!(out.join("sweep.png").exists());
    // results.csv: a row per run with its value, status and the start-up's results; its u_max is
    // the largest u_p2 of the run's own probes.
    let results = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = results.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..4], &["id", "status", "model.we", "u_max"], "{results}");
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells[1], "completed", "{line}");
        let we: f64 = cells[2].parse().unwrap();
        let largest = rows.iter().filter(|r| r[0] == we).map(|r| r[2]).fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(cells[3].parse::<f64>().unwrap(), largest, "{line}");
    }
    assert!(out.join("plots").join("overshoot_vs_model.we.png").exists());
    // An invalid value anywhere stops the sweep before it runs, naming the key.
    let bad = scratch("sweep_bad");
    let o = bin()
        .args(["sweep", "cases/poiseuille_ptt.toml", "--vary", "model.beta=0.5,1.5", "--out"])
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("model.beta") && !bad.exists(), "{}", stderr(&o));
}

/// `ptt-sph bench` prints the lines scripts read: `case=NAME particles=N threads=T
/// particle_steps_per_s=X` first, for 1 and 2 threads, and the 2-thread line's speed-up and that
/// of two independent copies.
#[test]
fn bench_prints_one_line_per_case_and_thread_count() {
    let out =
        bin().args(["bench", "--only", "channel-seed", "--repeats", "1"]).output().expect("binary runs");
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<&str> = text.lines().filter(|l| l.starts_with("case=")).collect();
    assert_eq!(lines.len(), 2, "{text}");
    for (line, threads) in lines.iter().zip([1, 2]) {
        let fields: Vec<&str> = line.split(' ').collect();
        assert_eq!(fields[..3], ["case=channel-seed", "particles=490", &format!("threads={threads}")[..]]);
        let rate: f64 = fields[3].strip_prefix("particle_steps_per_s=").expect(line).parse().expect(line);
        assert!(rate > 0.0, "{line}");
        for field in [" speedup=", " copies_speedup="] {
            let value = line.split(field).nth(1).map(|v| v.split(' ').next().unwrap().parse::<f64>());
            match value {
                Some(v) => assert!(threads == 2 && v.expect(line) > 0.0, "{line}"),
                None => assert_eq!(threads, 1, "{line}"),
            }
        }
    }
    let out = bin().args(["bench", "--only", "ceiling", "--repeats", "1"]).output().expect("binary runs");
    let text = String::from_utf8_lossy(&out.stdout);
    let ceiling: f64 =
        text.trim().strip_prefix("case=ceiling threads=2 speedup=").expect(&text).parse().expect(&text);
    assert!(ceiling > 0.0, "{text}");
}

/// The shipped cases are compiled in: from a folder without `cases/`, a case runs by name, the
/// bench and the cheapest figure work, and a case exports to a file that runs as it was.
#[test]
fn built_in_cases_work_from_an_empty_folder() {
    let dir = scratch("empty_folder");
    std::fs::create_dir_all(&dir).unwrap();
    let run = |args: &[&str]| {
        let o = bin().current_dir(&dir).args(args).output().expect("binary runs");
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    assert!(run(&["cases"]).lines().any(|l| l.starts_with("drop_axisymmetric ")));
    run(&["--headless", "poiseuille_ptt", "--end-time", "0.01", "--no-frames", "--out", "by_name"]);
    assert!(dir.join("by_name/probes.csv").is_file());
    let bench = run(&["bench", "--only", "channel-seed", "--repeats", "1"]);
    assert!(bench.contains("particle_steps_per_s="), "{bench}");
    run(&["figures", "--quick", "--only", "3", "--out", "figs"]);
    assert!(dir.join("figs/fig3_oldroyd_b.png").is_file());

    run(&["--export-case", "poiseuille_ptt"]);
    let exported = std::fs::read_to_string(dir.join("poiseuille_ptt.toml")).unwrap();
    assert_eq!(exported, std::fs::read_to_string("cases/poiseuille_ptt.toml").unwrap());
    run(&["--headless", "poiseuille_ptt.toml", "--end-time", "0.01", "--no-frames", "--out", "by_file"]);
    assert_eq!(
        std::fs::read(dir.join("by_name/probes.csv")).unwrap(),
        std::fs::read(dir.join("by_file/probes.csv")).unwrap()
    );
    // An export never replaces an edited file unasked.
    let o = bin().current_dir(&dir).args(["--export-case", "poiseuille_ptt"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--overwrite"), "{}", stderr(&o));
}

#[test]
fn an_unknown_case_name_lists_the_built_in_ones() {
    let o = headless("no_such_case", &scratch("unknown_case"), &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("no_such_case") && stderr(&o).contains("drop_axisymmetric"),
        "{}",
        stderr(&o)
    );
}

/// `--animate` joins the run's frames into one looping animated PNG: as many frames as were
/// written, of their size, each frame the PNG of the same index.
#[test]
fn animate_writes_every_frame_into_one_animated_png() {
    use image::AnimationDecoder;
    let out = scratch("animate");
    let o = bin()
        .args(["--headless", "cases/drop_ptt.toml", "--animate", "--size", "320x200", "--out"])
        .arg(&out)
        .args(["--set", "discretisation.spacing=8e-4", "--end-time", "0.006", "--frame-interval", "0.002"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let mut pngs: Vec<PathBuf> =
        std::fs::read_dir(out.join("frames")).unwrap().map(|e| e.unwrap().path()).collect();
    pngs.sort();
    assert!(pngs.len() >= 4, "frames at t = 0, 0.002, 0.004, 0.006 (and the last step)");
    let file = std::io::BufReader::new(std::fs::File::open(out.join("animation.png")).unwrap());
    let decoder = image::codecs::png::PngDecoder::new(file).unwrap();
    let frames = decoder.apng().unwrap().into_frames().collect_frames().unwrap();
    assert_eq!(frames.len(), pngs.len());
    for (frame, png) in frames.iter().zip(&pngs) {
        assert_eq!(frame.buffer().dimensions(), (320, 200));
        let (ms, per) = frame.delay().numer_denom_ms();
        assert_eq!(15 * ms, 1000 * per, "15 frames a second");
        assert!(frame.buffer() == &image::open(png).unwrap().to_rgba8(), "{} differs", png.display());
    }
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("animation.png"), "{summary}");
    // No animation without frames.
    let o = headless("cases/drop_ptt.toml", &scratch("animate_none"), &["--animate"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// `--vtk` output as VTK's own reader sees it (the `vtk` Python package, which `.ci/run`
/// installs): the last file holds every fluid particle of the run's final state, first in order,
/// with the named arrays, and the fluid's τ_xx and positions are the state's to the last bit.
#[test]
fn vtk_files_read_back_with_vtk_match_the_state() {
    let out = scratch("vtk");
    let sets = ["discretisation.spacing=8e-4", "time.end=0.03", "output.frame_interval=0.01"];
    let mut args: Vec<&str> = vec!["--vtk"];
    sets.iter().for_each(|s| args.extend(["--set", s]));
    let o = headless("cases/drop_axisymmetric.toml", &out, &args);
    assert!(o.status.success(), "{}", stderr(&o));

    let case = ptt_sph::case::Case::load(
        Path::new("cases/drop_axisymmetric.toml"),
        &sets.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
    )
    .unwrap();
    let solver = ptt_sph::run::simulate(&case, |_| {}).unwrap();
    let pvd = std::fs::read_to_string(out.join("particles.pvd")).unwrap();
    let last =
        pvd.lines().filter_map(|l| l.split("file=\"").nth(1)).next_back().unwrap().trim_end_matches("\"/>");
    assert_eq!(pvd.matches("<DataSet").count(), 5, "t = 0, 0.01, 0.02, 0.03 and the last step: {pvd}");

    let python = Command::new(support::tool("python3"))
        .arg("tests/support/read_vtp.py")
        .arg(out.join(last))
        .args(["tau_xx", "kind"])
        .output()
        .expect("python3 runs");
    assert!(
        python.status.success(),
        "VTK's reader (scripts/test.sh installs the vtk package into target/venv): {}",
        stderr(&python)
    );
    let read: serde_json::Value = serde_json::from_slice(&python.stdout).unwrap();
    let arrays: Vec<&str> = read["arrays"].as_array().unwrap().iter().map(|a| a.as_str().unwrap()).collect();
    for name in ["velocity", "p", "rho", "tau_xx", "tau_xy", "tau_yy", "tau_tt", "tr_tau", "kind", "r", "z"] {
        assert!(arrays.contains(&name), "{name} missing from {arrays:?}");
    }
    let n = solver.n_fluid();
    let kind: Vec<i64> = read["kind"].as_array().unwrap().iter().map(|k| k.as_i64().unwrap()).collect();
    assert_eq!(read["points"], read["verts"]);
    assert_eq!(kind.len(), read["points"].as_u64().unwrap() as usize);
    assert_eq!(kind.iter().filter(|&&k| k == 0).count(), n);
    assert!(
        kind[..n].iter().all(|&k| k == 0) && kind.contains(&1) && kind.contains(&2),
        "fluid, wall, images"
    );
    for i in 0..n {
        assert_eq!(read["tau_xx"][i].as_f64().unwrap(), solver.state.tau[i].x_axis.x, "tau_xx of {i}");
        assert_eq!(read["coordinates"][i][0].as_f64().unwrap(), solver.state.x[i].x, "x of {i}");
        assert_eq!(read["coordinates"][i][1].as_f64().unwrap(), solver.state.x[i].y, "y of {i}");
    }
}

/// A case beyond the machine's memory is refused before anything is allocated or written, with
/// the estimate; `PTT_SPH_MEMORY` stands in for the machine's available memory.
#[test]
fn a_case_beyond_the_available_memory_is_refused_with_its_estimate() {
    let run = |memory: &str, sets: &[&str], out: &Path| {
        let mut cmd = bin();
        cmd.env("PTT_SPH_MEMORY", memory).args(["--headless", "cases/poiseuille_ptt.toml", "--no-frames"]);
        cmd.args(["--end-time", "0.001", "--out"]).arg(out);
        sets.iter().for_each(|s| {
            cmd.args(["--set", s]);
        });
        cmd.output().unwrap()
    };
    // 500 particles by area (490 placed): an estimated 1.25 MB.
    let out = scratch("memory_fits");
    assert!(run("2M", &[], &out).status.success());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let per_particle = summary["memory"]["peak_heap_bytes_per_particle"].as_f64().unwrap();
    assert!(per_particle > 100.0 && per_particle < 2500.0, "measured {per_particle} bytes per particle");
    // Half the spacing, four times the particles: 5.0 MB.
    let out = scratch("memory_refused");
    let o = run("2M", &["discretisation.spacing=0.01"], &out);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let msg = stderr(&o);
    assert!(
        msg.contains("discretisation.spacing")
            && msg.contains("about 5.0 MB")
            && msg.contains("2.0 MB")
            && msg.contains("PTT_SPH_MEMORY"),
        "{msg}"
    );
    assert!(!out.exists(), "wrote {}", out.display());
}

/// A file that cannot be written mid-run (here: a file-size limit of 8 kB, `ulimit -f` in the
/// child with SIGXFSZ ignored, as a full disk behaves) stops the run with exit 4 and a message
/// naming the file; what was written before is intact: whole CSV rows, no partial frame.
#[test]
fn an_output_failure_mid_run_exits_4_and_keeps_what_was_written() {
    let limited = |out: &Path, extra: &str| {
        let script = format!(
            "trap '' XFSZ; ulimit -f 8; exec '{}' --headless cases/drop_ptt.toml --set discretisation.spacing=8e-4 --end-time 0.1 --out '{}' {extra}",
            env!("CARGO_BIN_EXE_ptt-sph"),
            out.display()
        );
        Command::new("bash").args(["-c", &script]).output().expect("bash runs")
    };
    let out = scratch("output_failure_csv");
    let o = limited(&out, "--no-frames");
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    assert!(stderr(&o).contains("probes.csv") && stderr(&o).contains("intact"), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let columns = csv.lines().next().unwrap().split(',').count();
    assert!(csv.ends_with('\n') && csv.lines().count() > 10, "{} rows", csv.lines().count());
    assert!(csv.lines().all(|l| l.split(',').count() == columns), "a partial row");

    let out = scratch("output_failure_frame");
    let o = limited(&out, "");
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    assert!(stderr(&o).contains("frame_000000.png"), "{}", stderr(&o));
    let left: Vec<_> =
        std::fs::read_dir(out.join("frames")).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert!(left.is_empty(), "a partial frame was left: {left:?}");
}

/// A sweep plan is runs.tsv and nothing else; re-planning the same sweep with one more value keeps
/// the old rows (and their ids) and adds the new one; bad input is refused before anything is
/// written, naming the reason.
#[test]
fn a_sweep_plan_is_stable_and_refuses_bad_input() {
    let dir = scratch("plan");
    let plan = |vary: &[&str], extra: &[&str]| {
        let mut c = bin();
        c.args(["sweep", "drop_axisymmetric", "--plan"]).arg(&dir).args(["--rate", "1e6"]);
        for v in vary {
            c.args(["--vary", v]);
        }
        c.args(extra).output().unwrap()
    };
    let rows = || -> Vec<String> {
        std::fs::read_to_string(dir.join("runs.tsv")).unwrap().lines().map(str::to_string).collect()
    };
    let o = plan(&["model.we=1,2", "model.beta=0.1,0.5"], &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let first = rows();
    assert_eq!(first.len(), 5, "a header and the 2 × 2 product: {first:?}");
    assert!(
        first[0].starts_with("id\tout\tcase\tset\tmem_mb\truntime_min\tmodel.we\tmodel.beta"),
        "{}",
        first[0]
    );
    assert!(
        first[1]
            .starts_with("model.we=1_model.beta=0.1\truns/model.we=1_model.beta=0.1\tdrop_axisymmetric\t")
    );
    let names: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    assert_eq!(names, ["runs.tsv"]);
    // One more We: the old rows stay, first and unchanged; two are added.
    let o = plan(&["model.we=1,2,4", "model.beta=0.1,0.5"], &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let second = rows();
    assert_eq!(&second[..5], &first[..], "{second:?}");
    assert_eq!(second.len(), 7);
    assert!(second[5].starts_with("model.we=4_model.beta=0.1\t"), "{}", second[5]);

    let refused = |o: std::process::Output, says: &str| {
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains(says), "expected '{says}' in: {}", stderr(&o));
    };
    // Another sweep in the same folder: refused, the plan untouched.
    refused(plan(&["model.re=1,5"], &[]), "holds another sweep");
    refused(plan(&["model.we=1,2"], &["--set", "drop.gravity=0"]), "holds another sweep");
    assert_eq!(rows(), second);
    // A key that does not exist, an empty list, a value out of range, a key the model does not use.
    let fresh = scratch("plan_bad");
    let bad = |vary: &str| {
        bin().args(["sweep", "drop_axisymmetric", "--vary", vary, "--plan"]).arg(&fresh).output().unwrap()
    };
    refused(bad("model.colour=1,2"), "model.colour");
    refused(bad("model.we="), "no values");
    refused(bad("model.we=1,-2"), "model.we");
    refused(bad("model.epsilon=0.1,0.2"), "model.epsilon is not used by the Oldroyd-B model");
    assert!(!fresh.exists(), "nothing is written for a refused plan");
    // A folder of other files is not a plan folder.
    let other = scratch("plan_other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("notes.txt"), "mine").unwrap();
    let o = bin()
        .args(["sweep", "drop_axisymmetric", "--vary", "model.we=1,2", "--plan"])
        .arg(&other)
        .output()
        .unwrap();
    refused(o, "holds other files");
    // --run of an id the plan does not have, and --gather of a folder without a plan.
    let o = bin().args(["sweep", "--run"]).arg(&dir).arg("model.we=3_model.beta=0.1").output().unwrap();
    refused(o, "no run 'model.we=3_model.beta=0.1'");
    let o = bin().args(["sweep", "--gather"]).arg(&other).output().unwrap();
    refused(o, "runs.tsv");
}

/// A run of a sweep that diverges is a result: recorded in results.csv with its diagnosis, while
/// the other runs go on; the sweep then exits 3.
#[test]
fn a_diverged_run_is_recorded_and_the_others_complete() {
    let out = scratch("sweep_diverged");
    let o = coarse_channel_sweep("cases/poiseuille_oldroyd_b.toml", "time.dt=0.04,0.001", &out, 0.5);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let results = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let rows: Vec<Vec<&str>> = results.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!((rows[0][1], rows[1][1]), ("diverged", "completed"), "{results}");
    assert!(rows[0].last().unwrap().contains("diverged at step 5"), "{results}");
    assert!(rows[1][3].parse::<f64>().unwrap() > 0.0, "the stable run's u_max: {results}");
    let status = std::fs::read_to_string(out.join("runs/time.dt=0.04/status.txt")).unwrap();
    assert!(status.starts_with("diverged\n"), "{status}");
}

/// A row runs in one process at a time: a second `sweep --run` of a running row (a job left over
/// from a killed workflow) is refused instead of writing the same files.
#[test]
fn a_running_row_is_not_run_twice() {
    let dir = scratch("plan_lock");
    let o = bin()
        .args(["sweep", "drop_axisymmetric", "--vary", "model.we=1", "--rate", "1e6", "--plan"])
        .arg(&dir)
        .args(["--set", "discretisation.spacing=5e-4"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let mut first = bin().args(["sweep", "--run"]).arg(&dir).arg("model.we=1").spawn().unwrap();
    let probes = dir.join("runs/model.we=1/probes.csv");
    let start = std::time::Instant::now();
    while !probes.exists() && start.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let second = bin().args(["sweep", "--run"]).arg(&dir).arg("model.we=1").output().unwrap();
    first.kill().unwrap();
    first.wait().unwrap();
    assert_eq!(second.status.code(), Some(2), "{}", stderr(&second));
    assert!(stderr(&second).contains("is running in another process"), "{}", stderr(&second));
}

/// `ptt-sph rheology --compare` against the closed forms: Oldroyd-B's constant viscosity and
/// N₁ = 2η_pλγ̇², linear PTT's η = η_s + η_p/f and N₁ = 2η_pλγ̇²/f² with f³ − f² − 2εWi² = 0,
/// FENE-P's η = η_s + aη_p/f with L²f³ − (L² + 3a)f² − 2aWi² = 0 (largest root), FENE-CR's constant
/// η and N₁ = 2η_pλγ̇²/f with f = [1 + √(1 + 8Wi²/(L² − 3))]/2, Carreau's η₀[1 + (λγ̇)²]^(−1/4) (n = ½,
/// λ_c = λ, η₀ = η_s + η_p), and Oldroyd-B's start-up of extension; each to 1e-6 relative. The drop's
/// fluid: η_s = 0.4, η_p = 3.6 Pa·s, λ = 0.02 s, ε = 0.01; L² = 100.
#[test]
fn the_rheometer_matches_the_closed_forms() {
    let out = scratch("rheology");
    let o = bin().args(["rheology", "drop_ptt", "--compare", "--out"]).arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let (eta_s, eta_p, lambda, eps) = (0.4, 3.6, 0.02, 0.01);
    let rows = |file: &str| -> Vec<(String, Vec<f64>)> {
        let text = std::fs::read_to_string(out.join(file)).unwrap();
        text.lines()
            .skip(1)
            .map(|l| {
                // The model's cell is quoted where its label has a comma (Carreau–Yasuda's).
                let (model, rest) = match l.strip_prefix('"') {
                    Some(q) => q.split_once("\",").unwrap(),
                    None => l.split_once(',').unwrap(),
                };
                (model.to_string(), rest.split(',').map(|v| v.parse().unwrap()).collect())
            })
            .collect()
    };
    let close = |what: &str, got: f64, want: f64| {
        assert!((got / want - 1.0).abs() < 1e-6, "{what}: {got} against {want}");
    };
    let shear = rows("shear.csv");
    assert_eq!(shear.len(), 8 * 25, "eight models, 25 shear rates");
    let (l2, mut checked) = (100.0f64, 0);
    for (model, v) in &shear {
        let (g, eta, n1) = (v[0], v[1], v[2]);
        match model.as_str() {
            "Oldroyd-B" => {
                close("Oldroyd-B η", eta, eta_s + eta_p);
                close("Oldroyd-B N₁", n1, 2.0 * eta_p * lambda * g * g);
            }
            "linear PTT ε = 0.01" => {
                let wi: f64 = lambda * g;
                let mut f: f64 = 1.0 + 2.0 * eps * wi * wi; // Newton from above the root
                for _ in 0..60 {
                    f -= (f.powi(3) - f * f - 2.0 * eps * wi * wi) / (3.0 * f * f - 2.0 * f);
                }
                close(&format!("PTT η at Wi = {wi}"), eta, eta_s + eta_p / f);
                close(&format!("PTT N₁ at Wi = {wi}"), n1, 2.0 * eta_p * lambda * g * g / (f * f));
            }
            "FENE-P L² = 100" => {
                let (wi, a) = (lambda * g, l2 / (l2 - 3.0));
                let mut f: f64 = a + 2.0 * wi; // Newton from above the largest root
                for _ in 0..200 {
                    let (p, dp) = (
                        l2 * f.powi(3) - (l2 + 3.0 * a) * f * f - 2.0 * a * wi * wi,
                        3.0 * l2 * f * f - 2.0 * (l2 + 3.0 * a) * f,
                    );
                    f -= p / dp;
                }
                close(&format!("FENE-P η at Wi = {wi}"), eta, eta_s + a * eta_p / f);
            }
            "FENE-CR L² = 100" => {
                let wi = lambda * g;
                let f = (1.0 + (1.0 + 8.0 * wi * wi / (l2 - 3.0)).sqrt()) / 2.0;
                close("FENE-CR η", eta, eta_s + eta_p);
                close(&format!("FENE-CR N₁ at Wi = {wi}"), n1, 2.0 * eta_p * lambda * g * g / f);
            }
            m if m.starts_with("Carreau") => {
                let eta0 = eta_s + eta_p;
                close(&format!("Carreau η at {g}"), eta, eta0 * (1.0 + (lambda * g).powi(2)).powf(-0.25));
                assert_eq!(n1, 0.0, "an inelastic fluid has no N₁");
            }
            _ => continue,
        }
        checked += 1;
    }
    assert_eq!(checked, 5 * 25, "each checked model at every rate");
    // Oldroyd-B, start-up of extension at Wi = λε̇ < ½: τ_zz − τ_rr = η_pε̇ [2(1 − e^{−(1−2Wi)s})/(1−2Wi)
    // + (1 − e^{−(1+Wi)s})/(1+Wi)], s = t/λ; η_E⁺ = 3η_s + (τ_zz − τ_rr)/ε̇.
    let ext = rows("extension.csv");
    let mut checked = 0;
    for (model, v) in &ext {
        let (wi, t, eta_e) = (v[0], v[1], v[2]);
        if model == "Oldroyd-B" && wi < 0.5 && t > 0.0 {
            let s = t / lambda;
            let d = 2.0 * (1.0 - (-(1.0 - 2.0 * wi) * s).exp()) / (1.0 - 2.0 * wi)
                + (1.0 - (-(1.0 + wi) * s).exp()) / (1.0 + wi);
            close(&format!("Oldroyd-B η_E⁺ at Wi = {wi}, t = {t}"), eta_e, 3.0 * eta_s + eta_p * d);
            checked += 1;
        }
    }
    assert_eq!(checked, 200, "two rates below ½, 100 times each");
    for png in ["shear_viscosity.png", "first_normal_difference.png", "extensional_viscosity_wi1.png"] {
        assert!(out.join(png).exists(), "{png}");
    }
    // A Newtonian case has no relaxation time to compare models at.
    let o = bin()
        .args(["rheology", "drop_newtonian", "--compare", "--out"])
        .arg(scratch("rheology_n"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--compare"), "{}", stderr(&o));
}
