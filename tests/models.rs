//! Giesekus, FENE-P, FENE-CR and Carreau–Yasuda in the channel and the pipe (docs/validation.md,
//! "Models in the channel and the pipe"): the SPH centreline against the 1-D method-of-lines
//! reference of the same model (the probes' `u_p2_ref`) over the start-up, within 2 % of U, and the
//! final centreline within 1 % of the steady value of models.md. The references themselves are
//! checked against the start-up and steady values of models.md in `analysis::analytical`.

use ptt_sph::analysis::probes::Reference;
use ptt_sph::case::Case;
use ptt_sph::run::{reference_of, simulate};
use ptt_sph::sph::Real;
use std::path::Path;

/// Runs `file` with `sets` and returns (worst |u − u_MOL| / U over the run, final centreline u).
fn centreline_against_the_reference(file: &str, sets: &[&str], u_scale: Real) -> (Real, Real) {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let c = Case::load(Path::new(file), &sets).expect("shipped case is valid");
    let Some(Reference::Line(mut line)) = reference_of(&c) else {
        panic!("{file}: a method-of-lines reference")
    };
    let mut samples = vec![];
    let solver = simulate(&c, |s| {
        if s.step % 20 == 0 {
            samples.push((s.time, c.flow().probes(s, None).get("u_p2").expect("u_p2")));
        }
    })
    .expect("the run stays stable");
    let axis = if line.cylindrical { 0.0 } else { 0.5 * line.flow.span };
    let mut worst: Real = 0.0;
    for &(t, u) in &samples {
        line.advance_to(t);
        worst = worst.max((u - line.u(axis)).abs() / u_scale);
    }
    let last = c.flow().probes(&solver, None).get("u_p2").expect("u_p2");
    (worst, last)
}

fn check(what: &str, (worst, last): (Real, Real), steady: Real) {
    assert!(worst < 0.02, "{what}: max |u − u_MOL| = {:.3} % of U", 100.0 * worst);
    assert!((last / steady - 1.0).abs() < 0.01, "{what}: centreline {last} against the steady {steady}");
}

/// The seed channel's U = 0.1118034 and the pipe's U = 0.1581139 (Re = We = β = 0.1).
const CHANNEL_U: Real = 0.1118034;
const PIPE_U: Real = 0.1581139;

#[test]
fn giesekus_channel() {
    let run = centreline_against_the_reference("cases/poiseuille_giesekus.toml", &["time.end=6"], CHANNEL_U);
    check("Giesekus α = 0.2", run, 0.1160817);
}

#[test]
fn fene_p_channel() {
    let run = centreline_against_the_reference("cases/poiseuille_fene_p.toml", &["time.end=8"], CHANNEL_U);
    check("FENE-P L² = 100", run, 0.1119548);
}

#[test]
fn fene_cr_channel() {
    // FENE-CR's shear viscosity is constant: the steady centreline is Oldroyd-B's U; only N₁ differs.
    let sets = ["model.constitutive=fene-cr", "time.end=8"];
    let run = centreline_against_the_reference("cases/poiseuille_fene_p.toml", &sets, CHANNEL_U);
    check("FENE-CR L² = 100", run, 0.1118034);
}

#[test]
fn carreau_channel() {
    // Inelastic: steady by t ≈ 2 (the viscous time ρL²/η₀ ≈ 0.9 s).
    let run = centreline_against_the_reference("cases/poiseuille_carreau.toml", &["time.end=3"], CHANNEL_U);
    check("Carreau n = 0.5", run, 0.1146432);
}

#[test]
fn fene_p_pipe() {
    let run = centreline_against_the_reference("cases/pipe_fene_p.toml", &["time.end=6"], PIPE_U);
    check("FENE-P L² = 100, pipe", run, 0.1581674);
}

#[test]
fn giesekus_pipe() {
    let sets = ["model.constitutive=giesekus", "model.alpha=0.2", "time.end=6"];
    let run = centreline_against_the_reference("cases/pipe_fene_p.toml", &sets, PIPE_U);
    check("Giesekus α = 0.2, pipe", run, 0.1596020);
}

#[test]
fn fene_cr_pipe() {
    let sets = ["model.constitutive=fene-cr", "time.end=6"];
    let run = centreline_against_the_reference("cases/pipe_fene_p.toml", &sets, PIPE_U);
    check("FENE-CR L² = 100, pipe", run, 0.1581139);
}

#[test]
fn carreau_pipe() {
    // λ_c = 1 s in the pipe's time unit R/U = 1/0.1581139 s; steady by t ≈ 1 (its slowest mode
    // decays as e^{−9.1 t}).
    let sets = [
        "model.constitutive=carreau-yasuda",
        "model.power_index=0.5",
        "model.carreau_we=0.1581139",
        "time.end=1.5",
    ];
    let run = centreline_against_the_reference("cases/pipe_fene_p.toml", &sets, PIPE_U);
    check("Carreau n = 0.5, pipe", run, 0.1601065);
}

#[test]
fn a_fene_dumbbell_at_full_extension_stops_the_run_with_its_diagnosis() {
    // L² = 3.01 leaves the dumbbells no room (tr A = 3 at rest): the channel's first shear drives
    // tr A past L² within a few steps, and the run stops naming the quantity and its limit.
    let sets: Vec<String> =
        ["model.extensibility=3.01", "model.we=0.01", "time.end=1"].iter().map(|s| s.to_string()).collect();
    let c = Case::load(Path::new("cases/poiseuille_fene_p.toml"), &sets).expect("valid");
    let Err(e) = simulate(&c, |_| {}) else { panic!("the run does not diverge") };
    let text = e.to_string();
    assert!(text.contains("FENE dumbbells at full extension") && text.contains("L² = 3.01"), "{text}");
}

#[test]
fn fene_p_alone_moves_the_out_of_plane_stress_of_a_planar_flow() {
    // FENE-P's f couples A_zz to the plane (τ_zz ≠ 0 under shear); Oldroyd-B's τ_zz, from rest,
    // stays exactly 0 (probe max_tau_extra).
    let run = |sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let c = Case::load(Path::new("cases/poiseuille_fene_p.toml"), &sets).expect("valid");
        let s = simulate(&c, |_| {}).expect("stable");
        c.flow().probes(&s, None).get("max_tau_extra").expect("max_tau_extra")
    };
    assert!(run(&["time.end=0.5"]) > 1e-6);
    assert_eq!(run(&["time.end=0.5", "model.constitutive=oldroyd-b"]), 0.0);
}
