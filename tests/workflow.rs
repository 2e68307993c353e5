//! The sweep workflow (workflow/Snakefile) for real: Snakemake over a planned 2 × 2 sweep of a coarse
//! round PTT drop, killed during its third run and started again. Needs snakemake (scripts/test.sh
//! installs it into target/venv).

mod support;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant, SystemTime};
use support::{bin, path_with_binary, scratch, stderr, tool};

/// Two ε × two We of the round drop at r₀ = 5e-4 m (about 1 000 particles, seconds each).
const CASE: &str = "drop_axisymmetric";
const SETS: [&str; 4] = ["--set", "model.constitutive=ptt-linear", "--set", "discretisation.spacing=5e-4"];
const VARY: [&str; 4] = ["--vary", "model.epsilon=0.1,0.5", "--vary", "model.we=1,2"];

fn snakemake(dir: &Path) -> Command {
    let mut c = Command::new(tool("snakemake"));
    c.args(["-s", concat!(env!("CARGO_MANIFEST_DIR"), "/workflow/Snakefile"), "--directory"])
        .arg(dir)
        // One run at a time on both cores, so that "the third run" is one run.
        .args(["--cores", "2", "--set-threads", "run=2"])
        .env("PATH", path_with_binary());
    c
}

fn run_dirs(dir: &Path) -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(dir.join("runs"))
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    dirs.sort();
    dirs
}

fn modified(path: &Path) -> SystemTime {
    std::fs::metadata(path).and_then(|m| m.modified()).unwrap()
}

#[test]
fn a_killed_snakemake_sweep_resumes_and_matches_the_in_process_sweep() {
    let dir = scratch("workflow");
    let o = bin().args(["sweep", CASE]).args(VARY).args(SETS).arg("--plan").arg(&dir).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));

    // Start Snakemake in a process group of its own; when two runs have finished and a third has
    // written a checkpoint, SIGTERM the group (Snakemake and its jobs).
    let mut first =
        snakemake(&dir).process_group(0).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
    let started = Instant::now();
    let (done, killed) = loop {
        let dirs = run_dirs(&dir);
        let done: Vec<PathBuf> = dirs.iter().filter(|d| d.join("status.txt").exists()).cloned().collect();
        let running =
            dirs.iter().find(|d| !d.join("status.txt").exists() && d.join("checkpoint.bin").exists());
        if let (2, Some(third)) = (done.len(), running) {
            break (done, third.clone());
        }
        assert!(done.len() < 3, "the third run ended before a checkpoint was seen: {dirs:?}");
        if let Some(status) = first.try_wait().unwrap() {
            let mut err = String::new();
            std::io::Read::read_to_string(first.stderr.as_mut().unwrap(), &mut err).unwrap();
            panic!("snakemake ended ({status}) before the third run: {err}");
        }
        assert!(started.elapsed() < Duration::from_secs(300), "no third run with a checkpoint in 300 s");
        std::thread::sleep(Duration::from_millis(50));
    };
    let group = first.id().to_string();
    assert!(Command::new("kill").args(["-TERM", "--", &format!("-{group}")]).status().unwrap().success());
    first.wait().unwrap();
    assert!(!killed.join("status.txt").exists(), "the killed run has no status");
    let completed: Vec<(PathBuf, SystemTime)> =
        done.iter().map(|d| (d.clone(), modified(&d.join("summary.json")))).collect();

    // Again: the two completed runs are not run again, the killed one continues from its checkpoint.
    let again = snakemake(&dir).arg("--rerun-incomplete").output().unwrap();
    assert!(again.status.success(), "{}", stderr(&again));
    for (d, t) in &completed {
        assert_eq!(modified(&d.join("summary.json")), *t, "{} ran again", d.display());
    }
    let log = std::fs::read_to_string(killed.join("run.log")).unwrap();
    assert!(log.contains("resuming from its checkpoint"), "{}: {log}", killed.display());
    for d in run_dirs(&dir) {
        assert_eq!(
            std::fs::read_to_string(d.join("status.txt")).unwrap(),
            "completed\n\n",
            "{}",
            d.display()
        );
    }

    // The same sweep in one process: the same table, number for number.
    let local = scratch("workflow_in_process");
    let o = bin().args(["sweep", CASE]).args(VARY).args(SETS).arg("--out").arg(&local).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let table = |d: &Path| std::fs::read_to_string(d.join("results.csv")).unwrap();
    assert_eq!(table(&dir), table(&local));
    // And the table says what a study compares: every run completed, with a recoil.
    let text = table(&dir);
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    assert_eq!(text.lines().count(), 5, "{text}");
    for line in text.lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells[col("status")], "completed", "{line}");
        let (max, min): (f64, f64) =
            (cells[col("first_max_D0")].parse().unwrap(), cells[col("recoil_min_D0")].parse().unwrap());
        assert!(max > 1.5 && min < max, "{line}");
    }
    for plot in ["first_max_D0_vs_model.we.png", "recoil_min_D0_vs_model.epsilon.png"] {
        assert!(dir.join("plots").join(plot).exists(), "{plot}");
    }
}
