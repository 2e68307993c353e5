//! Checkpoints: a run stopped (`--stop-at`) and resumed (`--restart`) writes the same files, byte
//! for byte, as one that never stopped; a checkpoint that is not this case's, of another format
//! version, truncated or damaged is refused with a message that names the reason.

use std::path::Path;
use std::process::Output;

mod support;
use support::{bin, scratch, stderr};

/// The round drop through impact (t ≈ 0.026 s) with VTK output, at a coarse resolution.
const CASE: &str = "cases/drop_axisymmetric.toml";
const SETS: [&str; 4] = ["--set", "discretisation.spacing=8e-4", "--set", "output.frame_interval=0.005"];

fn run(out: &Path, extra: &[&str]) -> Output {
    let o = bin()
        .args(["--headless", CASE, "--end-time", "0.05", "--no-frames", "--vtk", "--out"])
        .arg(out)
        .args(SETS)
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.success(), "{extra:?}: {}", stderr(&o));
    o
}

fn restart(checkpoint: &Path, out: &Path, extra: &[&str]) -> Output {
    bin()
        .args(["--headless", "--restart"])
        .arg(checkpoint)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn a_run_stopped_and_resumed_writes_what_an_uninterrupted_run_writes() {
    let straight = scratch("restart_straight");
    run(&straight, &[]);
    // Before contact, at the first spreading, and during the recoil; on one thread, resumed on two.
    for stop in ["0.011", "0.0271", "0.0433"] {
        let split = scratch(&format!("restart_split_{stop}"));
        let o = run(&split, &["--stop-at", stop, "--threads", "1"]);
        assert!(String::from_utf8_lossy(&o.stdout).contains("--restart"), "tells how to go on");
        let summary = std::fs::read_to_string(split.join("summary.json")).unwrap();
        assert!(summary.contains("\"status\": \"stopped\""), "{summary}");
        let o = restart(&split.join("checkpoint.bin"), &split, &[]);
        assert!(o.status.success(), "resume at {stop}: {}", stderr(&o));
        for file in ["probes.csv", "particles.pvd", "vtk/particles_000007.vtp", "vtk/particles_000010.vtp"] {
            assert!(
                std::fs::read(straight.join(file)).unwrap() == std::fs::read(split.join(file)).unwrap(),
                "split at t = {stop}: {file} differs"
            );
        }
    }
}

#[test]
fn a_checkpoint_of_another_case_version_or_length_is_refused() {
    let out = scratch("restart_refusals");
    run(&out, &["--stop-at", "0.002"]);
    let good = std::fs::read(out.join("checkpoint.bin")).unwrap();
    let refused = |name: &str, bytes: &[u8], extra: &[&str], reason: &str| {
        let path = out.join(name);
        std::fs::write(&path, bytes).unwrap();
        let o = restart(&path, &scratch("restart_refused_out"), extra);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(reason) && stderr(&o).contains(name), "{name}: {}", stderr(&o));
    };
    refused("truncated.bin", &good[..good.len() / 2], &[], "truncated");
    refused("header.bin", &good[..10], &[], "truncated");
    let mut version = good.clone();
    version[8] = 99;
    refused("version.bin", &version, &[], "format version 99");
    let mut damaged = good.clone();
    let last = damaged.len() - 100;
    damaged[last] ^= 0xff;
    refused("damaged.bin", &damaged, &[], "damaged");
    refused("notes.bin", b"not a checkpoint at all", &[], "not a ptt-sph checkpoint");
    refused("other.bin", &good, &["cases/drop_ptt.toml"], "not the case given");
    refused("changed.bin", &good, &[CASE, "--set", "model.we=2"], "we = 2");
    // Only the end time may change: a finished part continues further.
    let o = restart(&out.join("checkpoint.bin"), &out, &["--end-time", "0.004"]);
    assert!(o.status.success(), "{}", stderr(&o));
}
