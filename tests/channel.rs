//! Planar Poiseuille start-up against the analytical solutions (docs/validation.md, "Reference solutions").
//! Each test states its tolerance; all run the seed geometry (0.2 × 1, r₀ = 0.02, h = 0.9 r₀).

use ptt_sph::analysis::analytical::{LineFlow, LineReference};
use ptt_sph::analysis::probes::Reference;
use ptt_sph::case::Case;
use ptt_sph::run::reference_of;
use ptt_sph::run::simulate;
use ptt_sph::sph::{Real, Solver};
use std::path::Path;

fn case(file: &str, sets: &[&str]) -> Case {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Case::load(Path::new(file), &sets).expect("shipped case is valid")
}

/// Runs a channel case, returning (t, u_p2) samples every `every` steps and the final solver.
fn run_centreline(case: &Case, every: u64) -> (Vec<(Real, Real)>, Solver) {
    let mut samples = vec![];
    let solver = simulate(case, |s| {
        if s.step % every == 0 {
            let row = case.flow().probes(s, None);
            samples.push((s.time, row.values[1].1));
        }
    })
    .expect("channel run stays stable");
    (samples, solver)
}

/// The largest |u_p2 − u_MOL| over the samples, in units of the reference's U₀, advancing the
/// method-of-lines reference to each sample's time.
fn worst_against_line(samples: &[(Real, Real)], line: &mut LineReference) -> Real {
    let u = line.flow.u0();
    samples.iter().fold(0.0, |worst: Real, &(t, u_sph)| {
        line.advance_to(t);
        worst.max((u_sph - line.u(0.5)).abs() / u)
    })
}

#[test]
fn oldroyd_b_follows_waters_and_king() {
    // Criterion: |u_p2 − u_WK| ≤ 2 % of the steady value U = 0.111803 at every sample to t = 5;
    // the first overshoot (0.318121 at t = 0.4725) within 2 % in value and in time.
    let c = case("cases/poiseuille_oldroyd_b.toml", &[]);
    let Some(Reference::OldroydB(wk)) = reference_of(&c) else { panic!("Oldroyd-B reference") };
    let (samples, _) = run_centreline(&c, 10);
    let u = wk.u0();
    let mut worst: Real = 0.0;
    for &(t, u_sph) in &samples {
        worst = worst.max((u_sph - wk.oldroyd_b_u(0.5, t)).abs() / u);
    }
    assert!(worst < 0.02, "max |u − u_WK| = {:.3} % of U", 100.0 * worst);
    let (t_peak, u_peak) = samples.iter().copied().fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    assert!((u_peak / 0.318121 - 1.0).abs() < 0.02, "peak {u_peak}");
    assert!((t_peak / 0.4725 - 1.0).abs() < 0.02, "peak time {t_peak}");
}

#[test]
fn linear_ptt_reaches_the_steady_cubic() {
    // Criterion: centreline velocity within 1 % of 0.1157654 at t = 6 (the slowest mode has decayed
    // to e^{−6.6}); every particle's τ_xy within 2 % of the largest steady |τ_xy| (the wall value) of
    // the Cruz–Pinho–Oliveira cubic at its height.
    let c = case("cases/poiseuille_ptt.toml", &["time.end=6"]);
    let Some(Reference::Line(line)) = reference_of(&c) else { panic!("PTT reference") };
    let steady: &LineFlow = &line.flow;
    let (samples, solver) = run_centreline(&c, 1000);
    let u_c = samples.last().map(|s| s.1).unwrap_or_default();
    assert!((u_c / 0.1157654 - 1.0).abs() < 0.01, "steady centreline {u_c}");
    let tau_wall = steady.steady_tau_xy(0.0);
    let s = &solver.state;
    let worst = (0..s.len())
        .map(|i| (s.tau[i].y_axis.x - steady.steady_tau_xy(s.x[i].y)).abs() / tau_wall)
        .fold(0.0, Real::max);
    assert!(worst < 0.02, "max |τ_xy − cubic| = {:.3} % of the wall stress", 100.0 * worst);
}

#[test]
fn linear_ptt_transient_follows_the_line_reference() {
    // Criterion: |u_p2 − u_MOL| ≤ 2 % of U to t = 3 (no analytical transient exists for PTT; the
    // method-of-lines reference agrees with Waters & King to 2e-4 U at ε = 0, see analytical.rs).
    let c = case("cases/poiseuille_ptt.toml", &["time.end=3"]);
    let Some(Reference::Line(mut line)) = reference_of(&c) else { panic!("PTT reference") };
    let (samples, _) = run_centreline(&c, 20);
    let worst = worst_against_line(&samples, &mut line);
    assert!(worst < 0.02, "max |u − u_MOL| = {:.3} % of U", 100.0 * worst);
}

#[test]
fn newtonian_follows_the_series() {
    // Criterion: |u_p2 − u_series| ≤ 1 % of the steady value at every sample to νt/L² = 0.34.
    let c = case("cases/poiseuille_newtonian.toml", &["time.end=0.3"]);
    let Some(Reference::Newtonian(series)) = reference_of(&c) else { panic!("series") };
    let (samples, _) = run_centreline(&c, 10);
    let worst = samples
        .iter()
        .map(|&(t, u_sph)| (u_sph - series.newtonian_u(0.5, t)).abs() / series.u0())
        .fold(0.0, Real::max);
    assert!(worst < 0.01, "max |u − series| = {:.3} % of U", 100.0 * worst);
}

#[test]
fn navier_slip_follows_the_line_reference() {
    // Walls with slip length ℓ = 0.1 L (`walls.slip_length`): the 1-D method of lines with
    // u_w = ℓ∂u/∂n is the reference (it matches the Robin series, analytical.rs). Criteria:
    // |u_p2 − u_MOL| ≤ 1 % of U to t = 1 for the Newtonian fluid and 2 % to t = 2 for Oldroyd-B,
    // and at t = 1 every Newtonian particle within 1 % of the steady centreline speed of the slip
    // profile (F/2ν)(y(L − y) + ℓL) (the slowest mode has decayed to e^{−7.7}).
    for (file, end, tolerance) in
        [("cases/poiseuille_newtonian.toml", 1.0, 0.01), ("cases/poiseuille_oldroyd_b.toml", 2.0, 0.02)]
    {
        let c = case(file, &["walls.slip_length=0.1", &format!("time.end={end}")]);
        let Some(Reference::Line(mut line)) = reference_of(&c) else { panic!("{file}: a line reference") };
        let (samples, solver) = run_centreline(&c, 10);
        let worst = worst_against_line(&samples, &mut line);
        assert!(worst < tolerance, "{file}: max |u − u_MOL| = {:.3} % of U", 100.0 * worst);
        if file.contains("newtonian") {
            let nu = c.physics().eta / c.fluid().density;
            let steady = |y: Real| 1.0 / (2.0 * nu) * (y * (1.0 - y) + 0.1);
            let s = &solver.state;
            let worst = (0..s.len()).map(|i| (s.v[i].x - steady(s.x[i].y)).abs()).fold(0.0, Real::max);
            assert!(
                worst < 0.01 * steady(0.5),
                "max |u − slip profile| = {:.3} % of its centreline",
                100.0 * worst / steady(0.5)
            );
        }
    }
}

#[test]
fn error_converges_at_an_observed_order() {
    // Oldroyd-B to t = 2 in a 0.24-long box (a whole number of spacings for both): the max error
    // against Waters & King falls with r₀ at an observed order p = log₂(e(0.04)/e(0.02)) of at least
    // 0.5. The wall dummies sit on the wall line, a first-order approximation of the boundary, so
    // p ≈ 1 is the most to expect; a p below 0.5 means convergence has stalled.
    let error = |r0: &str| {
        let c = case(
            "cases/poiseuille_oldroyd_b.toml",
            &["channel.length=0.24", &format!("discretisation.spacing={r0}"), "time.end=2"],
        );
        let Some(Reference::OldroydB(wk)) = reference_of(&c) else { panic!() };
        let (samples, _) = run_centreline(&c, 10);
        samples.iter().map(|&(t, u)| (u - wk.oldroyd_b_u(0.5, t)).abs() / wk.u0()).fold(0.0, Real::max)
    };
    let (coarse, fine) = (error("0.04"), error("0.02"));
    let order = (coarse / fine).log2();
    eprintln!("max error {coarse:.5} at r0 = 0.04, {fine:.5} at 0.02: observed order {order:.3}");
    assert!(order >= 0.5, "observed order {order:.3} (errors {coarse} at r0 = 0.04, {fine} at 0.02)");
}

#[test]
fn mass_symmetry_and_thread_independence() {
    // Mass is carried by particles of fixed mass: exact. τ stays bitwise symmetric (the rate
    // kτ + τkᵀ adds the same two products in both off-diagonal slots). One and two threads give
    // bitwise-identical states (gather loops in a fixed neighbour order).
    let c = case("cases/poiseuille_ptt.toml", &["time.end=0.2"]);
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
        pool.install(|| simulate(&c, |_| {}).expect("stable"))
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.state, two.state, "1 and 2 threads differ");
    assert_eq!(one.total_mass(), ptt_sph::scenario::build(&c).total_mass());
    assert!(one.state.tau.iter().all(|t| t.x_axis.y == t.y_axis.x), "τ lost its symmetry");
    assert!(one.state.tau.iter().any(|t| t.x_axis.y != 0.0), "the test needs a non-zero τ_xy");
}

#[test]
fn line_reference_is_reachable_from_a_case() {
    // The PTT case builds the method-of-lines reference with the case's physical parameters.
    let c = case("cases/poiseuille_ptt.toml", &[]);
    let Some(Reference::Line(line)) = reference_of(&c) else { panic!() };
    let l: &LineReference = &line;
    assert!((l.flow.steady_u(0.5) - 0.1157654).abs() < 1e-6);
}
