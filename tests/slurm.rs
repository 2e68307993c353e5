//! The sweep workflow on a Slurm cluster for real: a single-node Slurm started on this machine
//! (scripts/slurm_local.sh), workflow/Snakefile run on it with Snakemake's Slurm executor, each
//! job's requested memory and time checked in `scontrol show job`, and everything started stopped.
//! Needs root, Debian's slurm-wlm and munge, and snakemake with its Slurm plugin (scripts/test.sh
//! installs all of them when run as root).

mod support;
use std::path::{Path, PathBuf};
use std::process::Command;
use support::{bin, path_with_binary, scratch, stderr, tool};

const SCRIPT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/slurm_local.sh");

/// Stops the Slurm it started when the test ends, passed or not.
struct Cluster(PathBuf);

impl Cluster {
    fn start(dir: &Path) -> Cluster {
        let is_root = Command::new("id").arg("-u").output().is_ok_and(|o| o.stdout.starts_with(b"0\n"));
        assert!(is_root, "this test starts a single-node Slurm and needs root: run scripts/test.sh as root");
        let o = Command::new(SCRIPT).arg("start").arg(dir).output().unwrap();
        assert!(o.status.success(), "{}{}", String::from_utf8_lossy(&o.stdout), stderr(&o));
        Cluster(dir.to_path_buf())
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = Command::new(SCRIPT).arg("stop").arg(&self.0).status();
    }
}

/// `hh:mm:ss` (or `d-hh:mm:ss`) of a Slurm time limit in minutes.
fn limit(minutes: u64) -> String {
    let (d, h, m) = (minutes / 1440, minutes / 60 % 24, minutes % 60);
    if d > 0 { format!("{d}-{h:02}:{m:02}:00") } else { format!("{h:02}:{m:02}:00") }
}

#[test]
fn the_sweep_workflow_runs_on_slurm_with_each_runs_memory_and_time() {
    let snakemake = tool("snakemake");
    let dir = scratch("slurm");
    let plan = dir.join("plan");
    // Two resolutions of a short round drop: two different memory and time requests.
    let o = bin()
        .args(["sweep", "drop_axisymmetric", "--vary", "discretisation.spacing=5e-4,7e-4", "--plan"])
        .arg(&plan)
        .args(["--set", "time.end=0.03", "--rate", "1e4"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let tsv = std::fs::read_to_string(plan.join("runs.tsv")).unwrap();
    let rows: Vec<Vec<String>> =
        tsv.lines().skip(1).map(|l| l.split('\t').map(str::to_string).collect()).collect();
    assert_ne!((&rows[0][4], &rows[0][5]), (&rows[1][4], &rows[1][5]), "{tsv}");

    let cluster = Cluster::start(&dir.join("cluster"));
    let o = Command::new(snakemake)
        .args(["-s", concat!(env!("CARGO_MANIFEST_DIR"), "/workflow/Snakefile"), "--directory"])
        .arg(&plan)
        .args(["--executor", "slurm", "--jobs", "2", "--latency-wait", "10"])
        // Accounting is off on this cluster: job states from squeue, no account to check.
        .args(["--slurm-status-command", "squeue", "--slurm-no-account"])
        .args(["--slurm-init-seconds-before-status-checks", "1", "--seconds-between-status-checks", "2"])
        .env("PATH", path_with_binary())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));

    let jobs = Command::new("scontrol").args(["show", "job", "-o"]).output().unwrap();
    let jobs = String::from_utf8_lossy(&jobs.stdout).into_owned();
    for row in &rows {
        let (id, mem, minutes) = (&row[0], &row[4], row[5].parse::<u64>().unwrap());
        let job = jobs
            .lines()
            .find(|j| j.contains(&format!("Comment=rule_run_wildcards_{id} ")))
            .unwrap_or_else(|| panic!("no Slurm job of run {id} in:\n{jobs}"));
        assert!(job.contains(&format!(" MinMemoryNode={mem}M ")), "run {id} asks for {mem} MiB:\n{job}");
        assert!(job.contains(&format!(" TimeLimit={} ", limit(minutes))), "run {id}: {minutes} min:\n{job}");
        assert!(job.contains(" JobState=COMPLETED "), "{job}");
    }
    let results = std::fs::read_to_string(plan.join("results.csv")).unwrap();
    assert_eq!(results.lines().skip(1).filter(|l| l.contains(",completed,")).count(), 2, "{results}");

    // The same plan as a plain job array (--emit slurm), for clusters without Snakemake.
    let array = dir.join("array");
    let o = bin()
        .args(["sweep", "drop_axisymmetric", "--vary", "discretisation.spacing=5e-4,7e-4", "--plan"])
        .arg(&array)
        .args(["--set", "time.end=0.03", "--rate", "1e4", "--emit", "slurm"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let o = Command::new("sbatch")
        .arg("--wait")
        .arg(array.join("sweep.sbatch"))
        .env("PATH", path_with_binary())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let o = bin().args(["sweep", "--gather"]).arg(&array).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let table = |d: &Path| std::fs::read_to_string(d.join("results.csv")).unwrap();
    assert_eq!(table(&array), table(&plan), "the array's table is the workflow's");
    let largest = rows.iter().map(|r| r[4].parse::<u64>().unwrap()).max().unwrap();
    let jobs = Command::new("scontrol").args(["show", "job", "-o"]).output().unwrap();
    let jobs = String::from_utf8_lossy(&jobs.stdout).into_owned();
    let tasks: Vec<&str> = jobs.lines().filter(|j| j.contains(" JobName=ptt-sph-sweep ")).collect();
    assert_eq!(tasks.len(), 2, "{jobs}");
    for task in tasks {
        assert!(task.contains(&format!(" MinMemoryNode={largest}M ")), "{task}");
        assert!(task.contains(" JobState=COMPLETED "), "{task}");
    }

    // Everything it started is stopped: none of the daemons' processes is left.
    let pids: Vec<String> = ["slurmctld", "slurmd", "munged"]
        .iter()
        .map(|d| std::fs::read_to_string(cluster.0.join(format!("{d}.pid"))).unwrap().trim().to_string())
        .collect();
    drop(cluster);
    for pid in pids {
        assert!(!Path::new(&format!("/proc/{pid}")).exists(), "process {pid} is still running");
    }
}
