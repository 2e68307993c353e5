//! `ptt-sph rheology`: the material functions of a case's fluid, computed by the solver's own rate
//! functions in homogeneous flows — the steady shear viscosity η(γ̇) and first normal-stress
//! difference N₁(γ̇), and the start-up extensional viscosity η_E⁺(t) at several rates — as a
//! rheologist checks a model before running a flow.

use crate::Real;
use crate::models::{Constitutive, ModelFile, Rheology};
use glam::{DMat2, DVec2};

/// RK4 of the polymer stress (plane block and the one component outside the plane) under a fixed
/// velocity gradient k and hoop rate k_θθ, from rest for `t_end` in steps of at most `dt`; calls
/// `sample` after each step with the time and the stress.
pub fn integrate(
    r: &Rheology,
    k: DMat2,
    k_hoop: Real,
    t_end: Real,
    dt: Real,
    mut sample: impl FnMut(Real, DMat2, Real),
) -> (DMat2, Real) {
    let n = (t_end / dt).ceil().max(1.0) as usize;
    let dt = t_end / n as Real;
    let rate = |tau: DMat2, hoop: Real| r.stress_rate(k, k_hoop, tau, hoop);
    let (mut tau, mut hoop) = (DMat2::ZERO, 0.0);
    for step in 1..=n {
        let (a, ah) = rate(tau, hoop);
        let (b, bh) = rate(tau + a * (dt / 2.0), hoop + ah * (dt / 2.0));
        let (c, ch) = rate(tau + b * (dt / 2.0), hoop + bh * (dt / 2.0));
        let (d, dh) = rate(tau + c * dt, hoop + ch * dt);
        tau += (a + b * 2.0 + c * 2.0 + d) * (dt / 6.0);
        hoop += (ah + 2.0 * bh + 2.0 * ch + dh) * (dt / 6.0);
        sample(step as Real * dt, tau, hoop);
    }
    (tau, hoop)
}

/// The polymer stress of steady simple shear u = γ̇y (k_xy = γ̇): (τ_xy, N₁ = τ_xx − τ_yy), reached
/// by integrating from rest over 40 relaxation times.
pub fn steady_shear(r: &Rheology, shear_rate: Real) -> (Real, Real) {
    if !r.has_polymer() {
        return (0.0, 0.0);
    }
    let k = DMat2::from_cols(DVec2::ZERO, DVec2::new(shear_rate, 0.0));
    let dt = (1e-3 * r.lambda).min(0.02 / shear_rate);
    let (tau, _) = integrate(r, k, 0.0, 40.0 * r.lambda, dt, |_, _, _| {});
    (tau.y_axis.x, tau.x_axis.x - tau.y_axis.y)
}

/// Start-up of uniaxial extension at rate ε̇ (v = ε̇(−r/2, z) in the meridian plane, k_θθ = −ε̇/2):
/// (t, τ_zz − τ_rr) at `samples` equal steps to `t_end`.
pub fn extension(r: &Rheology, rate: Real, t_end: Real, samples: usize) -> Vec<(Real, Real)> {
    let k = DMat2::from_diagonal(DVec2::new(-0.5 * rate, rate));
    let every = t_end / samples as Real;
    let dt = (1e-3 * r.lambda).min(0.02 / rate).min(every);
    let mut out = vec![(0.0, 0.0)];
    let mut next = every;
    integrate(r, k, -0.5 * rate, t_end, dt, |t, tau, _| {
        if t >= next - 1e-9 * every {
            out.push((t, tau.y_axis.y - tau.x_axis.x));
            next += every;
        }
    });
    out
}

/// The material functions of one fluid.
pub struct MaterialFunctions {
    /// The fluid as the legends name it (model and its parameter).
    pub label: String,
    /// (γ̇ [1/s], η [Pa·s], N₁ [Pa]) at each shear rate.
    pub shear: Vec<[Real; 3]>,
    /// (λε̇, [(t [s], η_E⁺ [Pa·s])]) at each extension rate.
    pub extension: Vec<(Real, Vec<(Real, Real)>)>,
}

/// The extension rates, in units of 1/λ: below and above the coil–stretch rate ½ of Oldroyd-B.
pub const EXTENSION_WI: [Real; 4] = [0.1, 0.4, 1.0, 3.0];

/// η(γ̇), N₁(γ̇) at 25 shear rates λγ̇ = 10⁻² … 10², and η_E⁺(t) to t = 5λ at [`EXTENSION_WI`],
/// with λ the time scale `lambda` (the case's relaxation time, shared by the fluids compared).
pub fn material_functions(label: String, r: &Rheology, lambda: Real) -> MaterialFunctions {
    let shear = (0..25)
        .map(|k| {
            let g = 10f64.powf(-2.0 + k as Real / 6.0) / lambda;
            let (xy, n1) = steady_shear(r, g);
            let k = DMat2::from_cols(DVec2::ZERO, DVec2::new(g, 0.0));
            [g, r.solvent_viscosity(k, 0.0) + xy / g, n1]
        })
        .collect();
    let extension = EXTENSION_WI
        .iter()
        .map(|&wi| {
            let rate = wi / lambda;
            let curve = match r.has_polymer() {
                true => extension(r, rate, 5.0 * lambda, 100),
                false => vec![(0.0, 0.0), (5.0 * lambda, 0.0)],
            };
            // The solvent's part 3η(γ̇) at the extension's γ̇ = √3 ε̇.
            let eta = r.solvent_viscosity(DMat2::from_diagonal(DVec2::new(-0.5 * rate, rate)), -0.5 * rate);
            (wi, curve.into_iter().map(|(t, d)| (t, 3.0 * eta + d / rate)).collect())
        })
        .collect();
    MaterialFunctions { label, shear, extension }
}

/// The fluids to measure: the case's own, or with `compare` every model with the case's η, β
/// and λ (We), each with its own parameters from the case where the case gives them, else the
/// values of the check table (ε = 0.25, α = 0.2, L² = 100; Carreau–Yasuda n = 0.5 with λ_c = λ).
/// Labelled by model and those parameters.
pub fn fluids(case: &crate::case::Case, compare: bool) -> Vec<(String, Rheology)> {
    let r = case.rheology();
    let m = case.model();
    let label = |m: &ModelFile| {
        let own: Vec<String> = m
            .parameters()
            .into_iter()
            .filter(|(symbol, _)| !["We", "β"].contains(symbol))
            .map(|(symbol, v)| format!("{symbol} = {v}"))
            .collect();
        format!("{} {}", m.constitutive, own.join(", ")).trim_end().to_string()
    };
    if !compare {
        return vec![(label(m), r)];
    }
    let (eta, we) = (r.eta_s + r.eta_p, m.we.unwrap_or(1.0));
    let time_unit = r.lambda / we;
    Constitutive::ALL
        .iter()
        .map(|&model| {
            let mut fluid = m.clone();
            fluid.constitutive = model;
            for (key, v) in [
                ("epsilon", 0.25),
                ("alpha", 0.2),
                ("extensibility", 100.0),
                ("power_index", 0.5),
                ("carreau_we", we),
            ] {
                if fluid.get(key).is_none() {
                    fluid.set(key, Some(v));
                }
            }
            (label(&fluid), fluid.law(eta, time_unit))
        })
        .collect()
}

/// Writes `shear.csv`, `extension.csv` and their plots into `dir`: η and N₁ against log₁₀ γ̇
/// (`shear_viscosity.png`, `first_normal_difference.png`), and η_E⁺ against t at each extension
/// rate (`extensional_viscosity_wiX.png`); one curve per fluid.
pub fn write(dir: &std::path::Path, fluids: &[MaterialFunctions]) -> anyhow::Result<()> {
    use crate::plot::{Curve, line_chart};
    std::fs::create_dir_all(dir)?;
    let mut shear = String::from("model,shear_rate,viscosity,n1\n");
    let mut ext = String::from("model,wi,t,extensional_viscosity\n");
    for f in fluids {
        for [g, eta, n1] in &f.shear {
            shear += &format!("{},{g:.9e},{eta:.9e},{n1:.9e}\n", crate::output::csv_cell(&f.label));
        }
        for (wi, curve) in &f.extension {
            for (t, e) in curve {
                ext += &format!("{},{wi},{t:.9e},{e:.9e}\n", crate::output::csv_cell(&f.label));
            }
        }
    }
    crate::output::write_atomic(&dir.join("shear.csv"), shear.as_bytes())?;
    crate::output::write_atomic(&dir.join("extension.csv"), ext.as_bytes())?;
    let log = |pts: Vec<(Real, Real)>| -> Vec<(Real, Real)> {
        pts.into_iter().filter(|(x, y)| *x > 0.0 && *y > 0.0).map(|(x, y)| (x.log10(), y.log10())).collect()
    };
    let each = |col: usize| -> Vec<Curve> {
        fluids
            .iter()
            .map(|f| Curve::marked(&f.label, log(f.shear.iter().map(|s| (s[0], s[col])).collect())))
            .collect()
    };
    line_chart(
        &dir.join("shear_viscosity.png"),
        "steady shear viscosity",
        "log₁₀ shear rate [1/s]",
        "log₁₀ η [Pa·s]",
        &each(1),
    )?;
    line_chart(
        &dir.join("first_normal_difference.png"),
        "first normal-stress difference",
        "log₁₀ shear rate [1/s]",
        "log₁₀ N₁ [Pa]",
        &each(2),
    )?;
    // One plot per extension rate, one curve per fluid: Oldroyd-B's grows without bound above
    // λε̇ = ½ and would flatten every other curve in a shared plot.
    for (k, wi) in EXTENSION_WI.iter().enumerate() {
        let curves: Vec<Curve> = fluids
            .iter()
            .map(|f| {
                let curve = f.extension.get(k).map_or(&[][..], |(_, c)| &c[..]);
                Curve::solid(
                    &f.label,
                    curve.iter().filter(|(_, e)| *e > 0.0).map(|&(t, e)| (t, e.log10())).collect(),
                )
            })
            .collect();
        line_chart(
            &dir.join(format!("extensional_viscosity_wi{wi}.png")),
            &format!("start-up of uniaxial extension at λ·rate = {wi}"),
            "t [s]",
            "log₁₀ extensional viscosity [Pa·s]",
            &curves,
        )?;
    }
    Ok(())
}
