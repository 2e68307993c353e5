//! Polymer stress: PTT (linear or exponential), Oldroyd-B (ε = 0) and Newtonian (η_p = 0).

use super::Real;
use glam::DMat2;

/// Which constitutive equation closes the polymer stress τ (`model.constitutive` of a case file,
/// in kebab case: `ptt-linear`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Constitutive {
    /// τ ≡ 0; the whole viscosity is the solvent's.
    Newtonian,
    /// PTT with f ≡ 1.
    OldroydB,
    /// f = 1 + (ελ₁/η_p) tr τ (S8).
    PttLinear,
    /// f = exp((ελ₁/η_p) tr τ).
    PttExponential,
}

/// The name users read (captions, the explorer, legends).
impl std::fmt::Display for Constitutive {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Constitutive::Newtonian => "Newtonian",
            Constitutive::OldroydB => "Oldroyd-B",
            Constitutive::PttLinear => "linear PTT",
            Constitutive::PttExponential => "exponential PTT",
        })
    }
}

/// Rheological parameters in physical units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rheology {
    pub model: Constitutive,
    /// Solvent viscosity η_s [Pa·s].
    pub eta_s: Real,
    /// Polymer viscosity η_p [Pa·s]; zero for a Newtonian fluid.
    pub eta_p: Real,
    /// Relaxation time λ₁ [s].
    pub lambda: Real,
    /// PTT extensional parameter ε [-]; zero for Oldroyd-B.
    pub epsilon: Real,
}

impl Rheology {
    pub fn has_polymer(&self) -> bool {
        self.model != Constitutive::Newtonian && self.eta_p > 0.0
    }

    /// The PTT stress function f(tr τ) (S8 and its exponential form).
    pub fn f(&self, trace: Real) -> Real {
        let x = self.epsilon * self.lambda / self.eta_p * trace;
        match self.model {
            Constitutive::Newtonian | Constitutive::OldroydB => 1.0,
            Constitutive::PttLinear => 1.0 + x,
            Constitutive::PttExponential => x.exp(),
        }
    }

    /// Dτ/Dt = kτ + τkᵀ + (η_p/λ₁) γ̇ − (f(tr τ)/λ₁) τ, with k^{ab} = ∂v^a/∂x^b and γ̇ = k + kᵀ.
    /// S11, corrected: the paper prints the relaxation term as −fτ; S6 and its units need 1/λ₁.
    pub fn stress_rate(&self, k: DMat2, tau: DMat2) -> DMat2 {
        if !self.has_polymer() {
            return DMat2::ZERO;
        }
        self.plane_rate(k, tau, self.f(tau.x_axis.x + tau.y_axis.y))
    }

    /// S11 in the meridian plane of an axisymmetric flow: the plane block as [`Self::stress_rate`]
    /// but with f of the whole trace τ_rr + τ_zz + τ_θθ, and the hoop component
    /// Dτ_θθ/Dt = 2k_θθ τ_θθ + (η_p/λ₁) 2k_θθ − (f/λ₁) τ_θθ, k_θθ = v_r/r.
    pub fn axisymmetric_stress_rate(
        &self,
        k: DMat2,
        k_hoop: Real,
        tau: DMat2,
        tau_hoop: Real,
    ) -> (DMat2, Real) {
        if !self.has_polymer() {
            return (DMat2::ZERO, 0.0);
        }
        let f = self.f(tau.x_axis.x + tau.y_axis.y + tau_hoop);
        let hoop = 2.0 * k_hoop * tau_hoop + 2.0 * k_hoop * (self.eta_p / self.lambda)
            - tau_hoop * (f / self.lambda);
        (self.plane_rate(k, tau, f), hoop)
    }

    /// kτ + τkᵀ + (η_p/λ₁) γ̇ − (f/λ₁) τ for a given f.
    fn plane_rate(&self, k: DMat2, tau: DMat2, f: Real) -> DMat2 {
        let gamma_dot = k + k.transpose();
        k * tau + tau * k.transpose() + gamma_dot * (self.eta_p / self.lambda) - tau * (f / self.lambda)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn simple_shear(rate: Real) -> DMat2 {
        // u = γ̇ y: k_xy = ∂u/∂y = γ̇ (row x, column y).
        DMat2::from_cols_array(&[0.0, 0.0, rate, 0.0])
    }

    /// Integrates Dτ/Dt under a fixed velocity gradient with RK4 (independent of the solver's
    /// integrator, so this checks the rate function alone).
    fn integrate(r: &Rheology, k: DMat2, t_end: Real, n: usize) -> DMat2 {
        let dt = t_end / n as Real;
        let mut tau = DMat2::ZERO;
        for _ in 0..n {
            let k1 = r.stress_rate(k, tau);
            let k2 = r.stress_rate(k, tau + k1 * (dt / 2.0));
            let k3 = r.stress_rate(k, tau + k2 * (dt / 2.0));
            let k4 = r.stress_rate(k, tau + k3 * dt);
            tau += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        }
        tau
    }

    #[test]
    fn oldroyd_b_start_up_of_shear_is_exact() {
        // τ_xy = η_p γ̇ (1 − e^{−s}), τ_xx = 2η_pλγ̇² (1 − e^{−s}(1 + s)), τ_yy = 0, s = t/λ.
        let r = Rheology { model: Constitutive::OldroydB, eta_s: 0.1, eta_p: 0.9, lambda: 0.5, epsilon: 0.0 };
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
        for model in [Constitutive::PttLinear, Constitutive::PttExponential] {
            let r = Rheology { model, eta_s: 0.0, eta_p: 1.5, lambda: 0.8, epsilon: 0.25 };
            let g = 3.0;
            let tau = integrate(&r, simple_shear(g), 40.0, 40_000);
            let (xy, xx) = (tau.y_axis.x, tau.x_axis.x);
            let f = r.f(xx);
            assert!((f * xy - r.eta_p * g).abs() < 1e-9, "{model:?}: shear balance");
            assert!((f * xx - 2.0 * r.lambda * g * xy).abs() < 1e-9, "{model:?}: normal balance");
            // Shear thinning relative to Oldroyd-B.
            assert!(xy < 0.9 * r.eta_p * g, "{model:?}: τ_xy = {xy}");
        }
        // For the linear model the balance reduces to (1 + 2ελ²τ²/η_p²) τ = η_p γ̇.
        let r =
            Rheology { model: Constitutive::PttLinear, eta_s: 0.0, eta_p: 1.5, lambda: 0.8, epsilon: 0.25 };
        let tau = integrate(&r, simple_shear(3.0), 40.0, 40_000).y_axis.x;
        let lhs = (1.0 + 2.0 * r.epsilon * r.lambda.powi(2) * tau * tau / r.eta_p.powi(2)) * tau;
        assert!((lhs - r.eta_p * 3.0).abs() < 1e-9);
    }

    #[test]
    fn hoop_component_matches_the_plane_diagonal_under_the_same_stretch() {
        // Biaxial stretching in the meridian plane (k_rr = k_θθ = ȧ, k_zz = −2ȧ) is symmetric
        // between r and θ, so τ_θθ must follow τ_rr exactly; a fluid at rest with τ_θθ alone relaxes
        // as dτ/dt = −fτ/λ₁ with f of the whole trace.
        let r =
            Rheology { model: Constitutive::PttLinear, eta_s: 0.1, eta_p: 0.9, lambda: 0.5, epsilon: 0.3 };
        let a = 0.7;
        let k = DMat2::from_diagonal(glam::DVec2::new(a, -2.0 * a));
        let (mut tau, mut hoop) = (DMat2::ZERO, 0.0);
        let dt = 1e-4;
        for _ in 0..5000 {
            let (d, dh) = r.axisymmetric_stress_rate(k, a, tau, hoop);
            tau += d * dt;
            hoop += dh * dt;
        }
        assert!(hoop > 0.1 && (hoop - tau.x_axis.x).abs() < 1e-12 * hoop, "{hoop} vs {}", tau.x_axis.x);
        let (_, dh) = r.axisymmetric_stress_rate(DMat2::ZERO, 0.0, DMat2::ZERO, 2.0);
        assert!((dh + r.f(2.0) * 2.0 / r.lambda).abs() < 1e-12);
    }

    #[test]
    fn newtonian_has_no_polymer_stress() {
        let r =
            Rheology { model: Constitutive::Newtonian, eta_s: 1.0, eta_p: 0.0, lambda: 1.0, epsilon: 0.0 };
        assert_eq!(r.stress_rate(simple_shear(1.0), DMat2::ZERO), DMat2::ZERO);
    }

    #[test]
    fn rate_is_symmetric_for_symmetric_stress() {
        let r = Rheology {
            model: Constitutive::PttExponential,
            eta_s: 0.1,
            eta_p: 0.9,
            lambda: 0.5,
            epsilon: 0.3,
        };
        let k = DMat2::from_cols_array(&[0.3, -1.2, 0.7, -0.3]);
        let tau = DMat2::from_cols_array(&[0.4, 0.2, 0.2, -0.1]);
        let d = r.stress_rate(k, tau);
        assert_eq!(d.x_axis.y, d.y_axis.x);
    }
}
