//! Axisymmetric pipe start-up against the exact Bessel-mode solution (Waters & King 1970, pipe
//! case) and the steady linear PTT cubic; the axis conditions. Each test states its tolerance;
//! all run R = 1, r₀ = 0.02 (50 rings across the radius), h = 0.9 r₀.

use ptt_sph::analysis::pipe::Pipe;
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

/// The Oldroyd-B or Newtonian case's exact solution (the probes' `u_p2_ref`).
fn exact(c: &Case) -> Pipe {
    let Some(Reference::Pipe(p)) = reference_of(c) else { panic!("the pipe has an exact solution") };
    *p
}

/// The pipe problem of any case (for the PTT steady state).
fn pipe_of(c: &Case) -> Pipe {
    let g = c.flow().as_any().downcast_ref::<ptt_sph::flow::pipe::Pipe>().expect("a pipe case");
    Pipe::new(g.radius, g.body_force, c.fluid().density, c.rheology())
}

/// (t, u on the axis) every `every` steps, and the final solver.
fn run_centreline(c: &Case, every: u64) -> (Vec<(Real, Real)>, Solver) {
    let mut samples = vec![];
    let solver = simulate(c, |s| {
        if s.step % every == 0 {
            samples.push((s.time, c.flow().probes(s, None).get("u_p2").expect("u_p2")));
        }
    })
    .expect("pipe run stays stable");
    (samples, solver)
}

fn worst_error(samples: &[(Real, Real)], pipe: &Pipe) -> Real {
    samples.iter().map(|&(t, u)| (u - pipe.start_up_u(0.0, t)).abs() / pipe.u0()).fold(0.0, Real::max)
}

#[test]
fn oldroyd_b_pipe_follows_the_exact_solution() {
    // Criterion: |u(0, t) − exact| ≤ 2 % of U = 0.158114 at every sample to t = 5 (measured 0.45 %);
    // the first overshoot 2.505335 U at t = 0.5025 within 2 % in value and time (measured 2.50523 U
    // at t = 0.5020).
    let c = case("cases/pipe_oldroyd_b.toml", &["time.end=5"]);
    let pipe = exact(&c);
    let (samples, _) = run_centreline(&c, 10);
    let worst = worst_error(&samples, &pipe);
    assert!(worst < 0.02, "max |u − exact| = {:.3} % of U", 100.0 * worst);
    let (t_peak, u_peak) = samples.iter().copied().fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    assert!((u_peak / pipe.u0() / 2.505335 - 1.0).abs() < 0.02, "peak {} U", u_peak / pipe.u0());
    assert!((t_peak / 0.5025 - 1.0).abs() < 0.02, "peak time {t_peak}");
}

#[test]
fn newtonian_pipe_follows_the_exact_solution() {
    // Criterion: |u(0, t) − exact| ≤ 1 % of U at every sample to t = 1 (u/U = 0.999882 there;
    // measured 0.14 % to t = 5).
    let c = case("cases/pipe_newtonian.toml", &["time.end=1"]);
    let pipe = exact(&c);
    let (samples, _) = run_centreline(&c, 20);
    let worst = worst_error(&samples, &pipe);
    assert!(worst < 0.01, "max |u − exact| = {:.3} % of U", 100.0 * worst);
}

#[test]
fn linear_ptt_pipe_reaches_the_steady_cubic() {
    // Criterion: the centreline at t = 6 within 1 % of the steady 0.1595312 (the slowest mode has
    // decayed there); every particle's τ_rz within 2 % of the steady wall stress of the cubic with
    // T = ρFr/2 at its radius.
    let c = case("cases/pipe_ptt.toml", &["time.end=6"]);
    let pipe = pipe_of(&c);
    let (samples, solver) = run_centreline(&c, 1000);
    let u_c = samples.last().map(|s| s.1).unwrap_or_default();
    assert!((u_c / 0.1595312 - 1.0).abs() < 0.01, "steady centreline {u_c}");
    assert!((pipe.steady_u(0.0) - 0.1595312).abs() < 1e-7);
    let s = &solver.state;
    let wall = pipe.steady_tau(1.0);
    let worst = (0..s.len())
        .map(|i| (s.tau[i].y_axis.x + pipe.steady_tau(s.x[i].y)).abs() / wall)
        .fold(0.0, Real::max);
    assert!(worst < 0.02, "max |τ_rz − cubic| = {:.3} % of the wall stress", 100.0 * worst);
}

#[test]
fn linear_ptt_pipe_transient_follows_the_line_reference() {
    // Criterion: |u(0, t) − u_MOL| ≤ 2 % of U to t = 3 (no analytical transient exists for PTT; the
    // cylindrical method of lines agrees with the exact Oldroyd-B solution to 1.2e-4 U, see
    // analytical.rs).
    let c = case("cases/pipe_ptt.toml", &["time.end=3"]);
    let Some(Reference::Line(mut line)) = reference_of(&c) else { panic!("PTT pipe reference") };
    let u = pipe_of(&c).u0();
    let (samples, _) = run_centreline(&c, 20);
    let mut worst: Real = 0.0;
    for &(t, u_sph) in &samples {
        line.advance_to(t);
        worst = worst.max((u_sph - line.u(0.0)).abs() / u);
    }
    assert!(worst < 0.02, "max |u − u_MOL| = {:.3} % of U", 100.0 * worst);
}

#[test]
fn axis_conditions_hold_on_the_innermost_ring() {
    // At t = 3 (near steady), on the rings at r = r₀/2: τ_rz within 5 % of the exact linear
    // τ_rz(r) = −(η_p/η)ρFr/2 there (1 % of the wall value), and τ_rr = τ_θθ (= 0 in pipe flow)
    // to 1e-3 of the wall shear stress; on the axis itself the interpolated τ_rz vanishes (the
    // ghosts are its odd reflection).
    let c = case("cases/pipe_oldroyd_b.toml", &["time.end=3"]);
    let (_, solver) = run_centreline(&c, 100_000);
    let s = &solver.state;
    let p = c.physics();
    let wall = p.eta_p / p.eta * 0.5;
    let inner: Vec<usize> = (0..s.len()).filter(|&i| s.x[i].y < 0.02).collect();
    assert_eq!(inner.len(), 10);
    for &i in &inner {
        let exact = -p.eta_p / p.eta * 0.5 * s.x[i].y;
        let tau_rz = s.tau[i].y_axis.x;
        assert!((tau_rz / exact - 1.0).abs() < 0.05, "τ_rz = {tau_rz} vs {exact}");
        let (rr, tt) = (s.tau[i].y_axis.y, s.tau_extra[i]);
        assert!((rr - tt).abs() < 1e-3 * wall, "τ_rr = {rr}, τ_θθ = {tt}");
    }
    let on_axis = c.flow().probes(&solver, None).get("tau_xy_p2").expect("probe");
    assert!(on_axis.abs() < 1e-12 * wall, "τ_rz on the axis {on_axis}");
}

#[test]
fn error_converges_at_an_observed_order_down_to_the_shipped_resolution() {
    // Oldroyd-B to t = 2 in a 0.24-long pipe (a whole number of spacings for both): the max error
    // falls from r₀ = 0.04 to 0.02 at an observed order p = log₂(e(0.04)/e(0.02)) of at least 0.5.
    // Below 0.02 it stops falling (to t = 5: 0.71 %, 0.45 %, then 0.50 % at 0.01): a floor set by
    // the background pressure's lattice error, as in the planar channel (docs/axisymmetric.md).
    let error = |r0: &str| {
        let c = case(
            "cases/pipe_oldroyd_b.toml",
            &["pipe.length=0.24", &format!("discretisation.spacing={r0}"), "time.end=2"],
        );
        let pipe = exact(&c);
        worst_error(&run_centreline(&c, 10).0, &pipe)
    };
    let (coarse, fine) = (error("0.04"), error("0.02"));
    let order = (coarse / fine).log2();
    eprintln!("max error {coarse:.5} at r0 = 0.04, {fine:.5} at 0.02: observed order {order:.3}");
    assert!(order >= 0.5, "observed order {order:.3} (errors {coarse} at r0 = 0.04, {fine} at 0.02)");
}

#[test]
fn mass_and_thread_independence() {
    // Ring masses are fixed: the total is exact. One and two threads give bitwise-identical states.
    let c = case("cases/pipe_ptt.toml", &["time.end=0.2"]);
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
        pool.install(|| simulate(&c, |_| {}).expect("stable"))
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.state, two.state, "1 and 2 threads differ");
    assert_eq!(one.total_mass(), ptt_sph::scenario::build(&c).total_mass());
    assert!(one.state.tau_extra.iter().all(|t| t.is_finite()));
}
