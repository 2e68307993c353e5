//! The soak: the seed PTT channel run for many steps, reporting the drift of mass, density and
//! symmetry that a long relaxation study would otherwise meet without warning.

use crate::case::Case;
use crate::run::{Advanced, Run};
use crate::sph::{Real, Solver};
use std::ops::ControlFlow;

/// One soak report of the seed channel.
pub struct SoakReport {
    pub step: u64,
    pub time: Real,
    /// (M − M₀)/M₀.
    pub mass_change: Real,
    /// mean ρ/ρ₀ − 1.
    pub mean_density_drift: Real,
    /// max_y |τ_xy(y) + τ_xy(L − y)| / max|τ_xy| (τ_xy is odd about the centreline).
    pub tau_antisymmetry: Real,
    /// max_y |u(y) − u(L − y)| / max u.
    pub u_asymmetry: Real,
    /// max |v| over the fluid (the flow is parallel: v = 0 exactly).
    pub max_v: Real,
}

/// Runs the seed PTT channel (with `overrides`) for `steps`, calling `report` every `every` steps.
pub fn soak(
    overrides: &[String],
    steps: u64,
    every: u64,
    mut report: impl FnMut(&SoakReport),
) -> anyhow::Result<()> {
    let sets = [overrides, &["time.end=1e9".to_string()]].concat();
    let case = Case::builtin("poiseuille_ptt", &sets)?;
    let Some(height) = case.flow().profile_span() else { anyhow::bail!("the soak case must be a channel") };
    let mut run = Run::new(case);
    let m0 = run.solver.total_mass();
    let rho0 = run.solver.params.eos.rho0;
    let interval = every.max(1) as Real * run.solver.params.dt;
    let ended = run.advance(steps, |r| {
        if r.due(interval) || r.solver.step == steps {
            report(&drift(&r.solver, height, m0, rho0));
        }
        ControlFlow::<()>::Continue(())
    });
    if let Advanced::Diverged(d) = ended {
        return Err((*d).into());
    }
    Ok(())
}

/// The soak's figures of the channel's state.
fn drift(solver: &Solver, height: Real, m0: Real, rho0: Real) -> SoakReport {
    let profile = crate::analysis::probes::channel_profile(solver, height, 40);
    let (u, tau_xy): (Vec<Real>, Vec<Real>) = profile.iter().map(|&[_, u, tau_xy, ..]| (u, tau_xy)).unzip();
    let largest = |v: &[Real]| v.iter().fold(0.0, |a: Real, x| a.max(x.abs())).max(1e-300);
    let (tau_max, u_max) = (largest(&tau_xy), largest(&u));
    // u is even and τ_xy odd about the centreline: compare each row with its mirror row.
    let (mut ta, mut ua) = (0.0, 0.0);
    for (k, m) in (0..u.len()).zip((0..u.len()).rev()) {
        ta = Real::max(ta, (tau_xy[k] + tau_xy[m]).abs() / tau_max);
        ua = Real::max(ua, (u[k] - u[m]).abs() / u_max);
    }
    let s = &solver.state;
    SoakReport {
        step: solver.step,
        time: solver.time,
        mass_change: solver.total_mass() / m0 - 1.0,
        mean_density_drift: s.rho.iter().sum::<Real>() / (s.len() as Real * rho0) - 1.0,
        tau_antisymmetry: ta,
        u_asymmetry: ua,
        max_v: s.v.iter().fold(0.0, |a: Real, v| a.max(v.y.abs())),
    }
}
