//! The radial acceleration that a uniform acoustic pressure p′ gives the rings of a small round
//! drop at rest (no gravity, ρ = 1.001 ρ₀ everywhere, no artificial viscosity), in p′/(ρ r₀), for
//! the rings within 2 r₀ of the drop's mid-height, innermost first, under each momentum form. The
//! continuum has none; docs/axisymmetric.md quotes it.
//! Usage: cargo run --release --example axis_pressure -- [KEY=VALUE ...]
use ptt_sph::case::Case;
use ptt_sph::sph::{DeviatorForm, Real};
use std::path::Path;

fn main() {
    let base = ["discretisation.spacing=2.5e-4", "drop.diameter=0.006", "drop.gravity=0"];
    let sets: Vec<String> = base.iter().map(|s| s.to_string()).chain(std::env::args().skip(1)).collect();
    let sets = [sets, vec!["fluid.artificial_viscosity=0".into()]].concat();
    let case = Case::load(Path::new("cases/drop_axisymmetric.toml"), &sets).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    });
    let r0 = case.discretisation().spacing;
    for form in [DeviatorForm::Hoop, DeviatorForm::Conserving] {
        let mut solver = ptt_sph::scenario::build(&case);
        if let Some(axis) = solver.params.axisymmetry.as_mut() {
            axis.deviator = form;
        }
        let rho0 = solver.params.eos.rho0;
        let p = solver.params.eos.pressure(1.001 * rho0) - solver.params.eos.p_b;
        let s = &mut solver.state;
        s.v.iter_mut().for_each(|v| *v = glam::DVec2::ZERO);
        s.rho.iter_mut().for_each(|r| *r = 1.001 * rho0);
        let mid = s.x.iter().map(|x| x.y).sum::<Real>() / s.len() as Real;
        let x0 = s.x.clone();
        solver.advance().expect("one step of a drop at rest");
        let scale = rho0 * r0 / (p * solver.params.dt);
        let mut rings: Vec<(Real, Real)> = (0..x0.len())
            .filter(|&i| (x0[i].y - mid).abs() < 2.0 * r0)
            .map(|i| (x0[i].x / r0, solver.state.v[i].x * scale))
            .collect();
        rings.sort_by(|a, b| a.0.total_cmp(&b.0));
        rings.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9);
        let row: Vec<String> = rings.iter().take(10).map(|(r, a)| format!("r = {r:.2}: {a:+.3}")).collect();
        println!("{form:?} form, p′ = {p:.1} Pa: {}", row.join(", "));
    }
}
