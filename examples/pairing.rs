//! How many fluid particles have collapsed onto a neighbour (another fluid particle closer than
//! 0.2 r₀), and the mean plane area of the particles (μ/ρ, in r₀²), at t = 0.035, 0.04, 0.045,
//! 0.05, 0.06, 0.08 and 0.1 s of a drop case; docs/axisymmetric.md quotes it.
//! Usage: cargo run --release --example pairing -- CASE [KEY=VALUE ...]
use ptt_sph::analysis::probes::paired_fraction;
use ptt_sph::case::Case;
use ptt_sph::run::{Advanced, Run};
use std::ops::ControlFlow;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((spec, sets)) = args.split_first() else {
        eprintln!("usage: pairing CASE [KEY=VALUE ...]");
        std::process::exit(2);
    };
    let case = Case::open(spec, sets).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    });
    let times = [0.035, 0.04, 0.045, 0.05, 0.06, 0.08, 0.1];
    let mut next = 0;
    let mut run = Run::new(case);
    let ended = run.complete(|r| {
        if next < times.len() && r.solver.time >= times[next] {
            next += 1;
            report(r);
        }
        ControlFlow::<()>::Continue(())
    });
    if let Advanced::Diverged(d) = ended {
        println!("{d}");
    }
}

fn report(run: &Run) {
    let (s, r0) = (&run.solver.state, run.solver.params.spacing);
    let area = |i: usize| match run.solver.params.axisymmetry {
        Some(axis) => axis.plane_mass(s.ring_mass[i], s.x[i]) / (s.rho[i] * r0 * r0),
        None => run.solver.mass / (s.rho[i] * r0 * r0),
    };
    let n = s.len();
    let mean_area = (0..n).map(area).sum::<f64>() / n as f64;
    println!(
        "t={:.3} s: {:.1} % of {n} particles paired (closer than 0.2 r0); mean plane area {mean_area:.3} r0²",
        run.solver.time,
        100.0 * paired_fraction(&run.solver, 0.2 * r0)
    );
}
