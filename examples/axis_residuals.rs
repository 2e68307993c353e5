//! Two fields the continuum gives no force, set on a small round drop at rest (6 mm, 2.5e-4 m, no
//! gravity, no artificial viscosity or stress), and the radial acceleration that one step gives the
//! rings within 2 r₀ of its mid-height, innermost first, under each momentum form:
//! - a uniform acoustic pressure p′ (ρ = 1.001 ρ₀ everywhere), in p′/(ρ r₀);
//! - a Newtonian uniaxial stretching flow v = (a r, −2a (z − z_mid)), a = 1/s, in η a/(ρ r₀).
//!
//! docs/axisymmetric.md quotes it. Usage: cargo run --release --example axis_residuals
use glam::DVec2;
use ptt_sph::case::Case;
use ptt_sph::sph::{DeviatorForm, Real, Solver};
use std::path::Path;

fn main() {
    let sets = [
        "discretisation.spacing=2.5e-4",
        "drop.diameter=0.006",
        "drop.gravity=0",
        "fluid.artificial_viscosity=0",
        "artificial_stress.form=none",
        "model.constitutive=newtonian",
    ]
    .map(String::from);
    let case = Case::load(Path::new("cases/drop_axisymmetric.toml"), &sets).expect("a valid case");
    let r0 = case.discretisation().spacing;
    let eta = case.rheology().solvent_viscosity(glam::DMat2::ZERO, 0.0);
    println!("η = {eta} Pa·s, r₀ = {r0} m");
    for form in [DeviatorForm::Hoop, DeviatorForm::Conserving] {
        let pressure = radial_accelerations(&case, form, |s, _| {
            let rho = 1.001 * s.params.eos.rho0;
            s.state.rho.iter_mut().for_each(|r| *r = rho);
            s.state.v.iter_mut().for_each(|v| *v = DVec2::ZERO);
            let p = s.params.eos.pressure(rho) - s.params.eos.p_b;
            s.params.eos.rho0 * r0 / p
        });
        let stretching = radial_accelerations(&case, form, |s, mid| {
            for (v, x) in s.state.v.iter_mut().zip(&s.state.x) {
                *v = DVec2::new(x.x, -2.0 * (x.y - mid));
            }
            s.params.eos.rho0 * r0 / eta
        });
        println!("{form:?} form, uniform p′:        {}", row(&pressure, r0));
        println!("{form:?} form, uniaxial stretching: {}", row(&stretching, r0));
    }
}

/// (r, radial acceleration × the scale `set` returns) of the rings near mid-height after one step
/// from the state `set` gives the drop.
fn radial_accelerations(
    case: &Case,
    form: DeviatorForm,
    set: impl Fn(&mut Solver, Real) -> Real,
) -> Vec<(Real, Real)> {
    let mut solver = ptt_sph::scenario::build(case);
    if let Some(axis) = solver.params.axisymmetry.as_mut() {
        axis.deviator = form;
    }
    let mid = solver.state.x.iter().map(|x| x.y).sum::<Real>() / solver.state.len() as Real;
    let scale = set(&mut solver, mid);
    let (x0, v0) = (solver.state.x.clone(), solver.state.v.clone());
    solver.advance().expect("one step of a drop at rest");
    let r0 = case.discretisation().spacing;
    let mut rings: Vec<(Real, Real)> = (0..x0.len())
        .filter(|&i| (x0[i].y - mid).abs() < 2.0 * r0)
        .map(|i| (x0[i].x, (solver.state.v[i].x - v0[i].x) / solver.params.dt * scale))
        .collect();
    rings.sort_by(|a, b| a.0.total_cmp(&b.0));
    rings.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12);
    rings
}

fn row(rings: &[(Real, Real)], r0: Real) -> String {
    let cells: Vec<String> =
        rings.iter().take(9).map(|(r, a)| format!("{:.2} r₀: {a:+.3}", r / r0)).collect();
    cells.join(", ")
}
