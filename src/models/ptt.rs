//! Phan-Thien–Tanner: Oldroyd-B's rate with the relaxation scaled by f(tr τ) — linear,
//! f = 1 + (ελ₁/η_p) tr τ (S8), or exponential, f = exp((ελ₁/η_p) tr τ). ε = 0 is Oldroyd-B.

use super::{BETA, Constitutive, Key, Law, ModelFile, Rheology, Slider, Unit, WE, split};
use crate::Real;

/// PTT's extensional parameter ε.
pub const EPSILON: Key = Key {
    name: "epsilon",
    symbol: "ε",
    doc: "the PTT extensional parameter ε in f = 1 + ελ₁ tr τ/η_p (0: Oldroyd-B)",
    range: (0.0, Real::INFINITY, true, false),
    default: None,
    slider: Slider { range: (0.0, 1.0), logarithmic: false, start: 0.25 },
};

/// The form of f.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Linear,
    Exponential,
}

/// The PTT model's unit, linear or exponential.
pub struct Ptt(pub Kind);

impl Unit for Ptt {
    fn display(&self) -> &'static str {
        match self.0 {
            Kind::Linear => "linear PTT",
            Kind::Exponential => "exponential PTT",
        }
    }

    fn keys(&self) -> &'static [Key] {
        &[EPSILON, WE, BETA]
    }

    fn law(&self, m: &ModelFile, eta: Real, time_unit: Real) -> Rheology {
        let (eta_s, eta_p) = split(eta, m.beta.unwrap_or_default());
        let law = Law::Ptt(PttLaw { kind: self.0, epsilon: m.epsilon.unwrap_or_default() });
        Rheology { eta_s, eta_p, lambda: m.we.unwrap_or_default() * time_unit, law }
    }
}

/// PTT's own parameters: the form of f and ε.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PttLaw {
    pub kind: Kind,
    pub epsilon: Real,
}

impl PttLaw {
    pub fn model(&self) -> Constitutive {
        match self.kind {
            Kind::Linear => Constitutive::PttLinear,
            Kind::Exponential => Constitutive::PttExponential,
        }
    }

    /// f(tr τ) (S8 and its exponential form).
    #[inline]
    pub fn f(&self, rheology: &Rheology, trace: Real) -> Real {
        let x = self.epsilon * rheology.lambda / rheology.eta_p * trace;
        match self.kind {
            Kind::Linear => 1.0 + x,
            Kind::Exponential => x.exp(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Kind, PttLaw};
    use crate::Real;
    use crate::models::{Law, Rheology};
    use glam::DMat2;

    /// A rheology of the given law with η_s = 0.1, η_p = 0.9, λ₁ = 0.5 (or the given values).
    fn law(law: Law, eta_s: Real, eta_p: Real, lambda: Real) -> Rheology {
        Rheology { eta_s, eta_p, lambda, law }
    }

    fn ptt(kind: Kind, epsilon: Real) -> Law {
        Law::Ptt(PttLaw { kind, epsilon })
    }

    fn simple_shear(rate: Real) -> DMat2 {
        // u = γ̇ y: k_xy = ∂u/∂y = γ̇ (row x, column y).
        DMat2::from_cols_array(&[0.0, 0.0, rate, 0.0])
    }

    /// Dτ/Dt integrated under a fixed planar velocity gradient by the rheometer's RK4 (independent
    /// of the solver's integrator, so this checks the rate function alone), n steps to `t_end`.
    fn integrate(r: &Rheology, k: DMat2, t_end: Real, n: usize) -> DMat2 {
        crate::rheometer::integrate(r, k, 0.0, t_end, t_end / n as Real, |_, _, _| {}).0
    }

    #[test]
    fn oldroyd_b_start_up_of_shear_is_exact() {
        // τ_xy = η_p γ̇ (1 − e^{−s}), τ_xx = 2η_pλγ̇² (1 − e^{−s}(1 + s)), τ_yy = 0, s = t/λ.
        let r = law(Law::OldroydB, 0.1, 0.9, 0.5);
        let g = 2.0;
        for t in [0.1, 0.5, 1.0, 3.0] {
            let tau = integrate(&r, simple_shear(g), t, 2000);
            let s = t / r.lambda;
            let xy = r.eta_p * g * (1.0 - (-s).exp());
            let xx = 2.0 * r.eta_p * r.lambda * g * g * (1.0 - (-s).exp() * (1.0 + s));
            // RK4 with 2000 steps: error ≲ 1e-10.
            assert!((tau.y_axis.x - xy).abs() < 1e-10, "τ_xy({t})");
            assert!((tau.x_axis.y - xy).abs() < 1e-10, "τ_yx({t})");
            assert!((tau.x_axis.x - xx).abs() < 1e-9, "τ_xx({t})");
            assert!(tau.y_axis.y.abs() < 1e-14, "τ_yy({t})");
        }
    }

    #[test]
    fn linear_ptt_steady_shear_satisfies_its_algebraic_balance() {
        // Steady simple shear: f τ_xy = η_p γ̇ and f τ_xx = 2λγ̇ τ_xy with f = 1 + ελτ_xx/η_p,
        // so τ_xy solves 2ελ²γ̇ τ³/η_p² ... eliminated: (1 + 2ελ²τ_xy²/η_p²) τ_xy = η_p γ̇.
        for kind in [Kind::Linear, Kind::Exponential] {
            let r = law(ptt(kind, 0.25), 0.0, 1.5, 0.8);
            let g = 3.0;
            let tau = integrate(&r, simple_shear(g), 40.0, 40_000);
            let (xy, xx) = (tau.y_axis.x, tau.x_axis.x);
            let f = r.f(xx);
            assert!((f * xy - r.eta_p * g).abs() < 1e-9, "{kind:?}: shear balance");
            assert!((f * xx - 2.0 * r.lambda * g * xy).abs() < 1e-9, "{kind:?}: normal balance");
            // Shear thinning relative to Oldroyd-B.
            assert!(xy < 0.9 * r.eta_p * g, "{kind:?}: τ_xy = {xy}");
        }
        // For the linear model the balance reduces to (1 + 2ελ²τ²/η_p²) τ = η_p γ̇.
        let r = law(ptt(Kind::Linear, 0.25), 0.0, 1.5, 0.8);
        let tau = integrate(&r, simple_shear(3.0), 40.0, 40_000).y_axis.x;
        let lhs = (1.0 + 2.0 * r.epsilon() * r.lambda.powi(2) * tau * tau / r.eta_p.powi(2)) * tau;
        assert!((lhs - r.eta_p * 3.0).abs() < 1e-9);
    }

    #[test]
    fn hoop_component_matches_the_plane_diagonal_under_the_same_stretch() {
        // Biaxial stretching in the meridian plane (k_rr = k_θθ = ȧ, k_zz = −2ȧ) is symmetric
        // between r and θ, so τ_θθ must follow τ_rr exactly; a fluid at rest with τ_θθ alone relaxes
        // as dτ/dt = −fτ/λ₁ with f of the whole trace.
        let r = law(ptt(Kind::Linear, 0.3), 0.1, 0.9, 0.5);
        let a = 0.7;
        let k = DMat2::from_diagonal(glam::DVec2::new(a, -2.0 * a));
        let (mut tau, mut hoop) = (DMat2::ZERO, 0.0);
        let dt = 1e-4;
        for _ in 0..5000 {
            let (d, dh) = r.stress_rate(k, a, tau, hoop);
            tau += d * dt;
            hoop += dh * dt;
        }
        assert!(hoop > 0.1 && (hoop - tau.x_axis.x).abs() < 1e-12 * hoop, "{hoop} vs {}", tau.x_axis.x);
        let (_, dh) = r.stress_rate(DMat2::ZERO, 0.0, DMat2::ZERO, 2.0);
        assert!((dh + r.f(2.0) * 2.0 / r.lambda).abs() < 1e-12);
    }

    #[test]
    fn newtonian_has_no_polymer_stress() {
        let r = law(Law::Newtonian, 1.0, 0.0, 1.0);
        assert_eq!(r.stress_rate(simple_shear(1.0), 0.0, DMat2::ZERO, 0.0), (DMat2::ZERO, 0.0));
    }

    #[test]
    fn rate_is_symmetric_for_symmetric_stress() {
        let r = law(ptt(Kind::Exponential, 0.3), 0.1, 0.9, 0.5);
        let k = DMat2::from_cols_array(&[0.3, -1.2, 0.7, -0.3]);
        let tau = DMat2::from_cols_array(&[0.4, 0.2, 0.2, -0.1]);
        let d = r.stress_rate(k, 0.0, tau, 0.0).0;
        assert_eq!(d.x_axis.y, d.y_axis.x);
    }
}
