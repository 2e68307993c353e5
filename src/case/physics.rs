//! Re, We, β, ε with ρ and the flow's scales → η, η_s, η_p, λ₁, c, p_b, and the time step's
//! stability limits: the only place the dimensionless groups become physical values.

use super::tables::Fluid;
use crate::flow::Scales;
use crate::models::Rheology;
use crate::sph::Real;
use serde::Serialize;

/// Physical values derived from the dimensionless groups.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Physics {
    /// Velocity scale U [m/s]: ρFL²/(8η) for the channel, |V| for the drop.
    pub velocity_scale: Real,
    /// Length scale L [m]: the channel height or the drop diameter.
    pub length_scale: Real,
    /// Total viscosity η [Pa·s].
    pub eta: Real,
    /// Solvent viscosity η_s [Pa·s].
    pub eta_s: Real,
    /// Polymer viscosity η_p [Pa·s].
    pub eta_p: Real,
    /// Relaxation time λ₁ [s].
    pub lambda: Real,
    /// The polymer's relaxation time at rest, λ₁/f(A = I) [s] (λ₁ but for FENE-P).
    pub relaxation_time: Real,
    pub epsilon: Real,
    /// Sound speed c [m/s].
    pub sound_speed: Real,
    /// Background pressure p_b [Pa].
    pub background_pressure: Real,
    /// Artificial viscosity α (Monaghan 1992; 0 unless the case gives one).
    pub artificial_viscosity: Real,
    /// Density diffusion δ (Molteni & Colagrossi 2009; 0 unless the case gives one).
    pub density_diffusion: Real,
    /// Largest speed expected, used by the 1 % criterion [m/s].
    pub expected_max_speed: Real,
    /// Body force per unit mass [m/s²].
    pub body_force: [Real; 2],
}

/// The stability limits of the time step [s].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TimeStepLimits {
    /// 0.25 h/c.
    pub acoustic: Real,
    /// 0.125 h²ρ/η_s.
    pub viscous: Real,
    /// 0.25 √(h/|F|).
    pub body_force: Real,
    /// 0.1 λ₁/f(A = I): 0.1 λ₁ but for FENE-P.
    pub relaxation: Real,
    /// 0.25 h/√(η_p/(ρλ₁)), the elastic shear-wave crossing time.
    pub elastic: Real,
}

impl TimeStepLimits {
    pub fn min(&self) -> Real {
        [self.acoustic, self.viscous, self.body_force, self.relaxation, self.elastic]
            .into_iter()
            .fold(Real::INFINITY, Real::min)
    }
}

impl Physics {
    /// The physical values of a fluid (`rheology`, `fluid`) in a flow with these `scales`.
    pub(super) fn of(rheology: &Rheology, fluid: &Fluid, scales: Scales) -> Physics {
        let rho = fluid.density;
        let Scales { velocity: u, length: l, eta, body_force: force, expected_max_speed: v_max, .. } = scales;
        let Rheology { eta_s, eta_p, lambda, .. } = *rheology;
        let epsilon = rheology.epsilon();
        // 1 % density criterion: c² ≥ max(V²/δ, νV/(Lδ), |F|L/δ), δ = 0.01 (Morris 1997).
        let delta = 0.01;
        let f_abs = (force[0].powi(2) + force[1].powi(2)).sqrt();
        let c_auto =
            (v_max * v_max / delta).max(eta / rho * v_max / (l * delta)).max(f_abs * l / delta).sqrt();
        let c = fluid.sound_speed.unwrap_or(c_auto);
        let p_b = fluid.background_pressure.unwrap_or(scales.background_pressure) * c * c * rho;
        Physics {
            velocity_scale: u,
            length_scale: l,
            eta,
            eta_s,
            eta_p,
            lambda,
            relaxation_time: rheology.relaxation_time(),
            epsilon,
            sound_speed: c,
            background_pressure: p_b,
            artificial_viscosity: fluid.artificial_viscosity.unwrap_or(0.0),
            density_diffusion: fluid.density_diffusion.unwrap_or(0.0),
            expected_max_speed: v_max,
            body_force: force,
        }
    }

    /// The stability limits with smoothing length `h` and density `rho`.
    pub fn time_step_limits(&self, h: Real, rho: Real) -> TimeStepLimits {
        let p = self;
        let f = (p.body_force[0].powi(2) + p.body_force[1].powi(2)).sqrt();
        let polymer = p.eta_p > 0.0;
        TimeStepLimits {
            acoustic: 0.25 * h / p.sound_speed,
            viscous: if p.eta_s > 0.0 { 0.125 * h * h * rho / p.eta_s } else { Real::INFINITY },
            body_force: if f > 0.0 { 0.25 * (h / f).sqrt() } else { Real::INFINITY },
            relaxation: if polymer { 0.1 * p.relaxation_time } else { Real::INFINITY },
            elastic: if polymer { 0.25 * h / (p.eta_p / (rho * p.lambda)).sqrt() } else { Real::INFINITY },
        }
    }
}
