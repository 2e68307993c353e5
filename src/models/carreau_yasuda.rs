//! Carreau–Yasuda: an inelastic shear-thinning fluid, η(γ̇) = η_∞ + (η₀ − η_∞)[1 + (λ_c γ̇)^a]^((n−1)/a)
//! with γ̇ = √(½ D:D), D = k + kᵀ (three components: the plane block and the one outside it). No
//! polymer stress; the solvent term takes η(γ̇) particle by particle. η₀ is the viscosity Re gives;
//! n = 1 or λ_c = 0 is Newtonian, a = 2 is Carreau. β and We do not apply. The viscous time-step
//! limit is taken at η₀, the largest viscosity of a shear-thinning fluid.

use super::{Key, Law, ModelFile, Rheology, Slider, Unit};
use crate::Real;
use glam::DMat2;

/// The power-law index n.
pub const POWER_INDEX: Key = Key {
    name: "power_index",
    symbol: "n",
    doc: "the Carreau–Yasuda power-law index n (< 1: shear thinning, 1: Newtonian)",
    range: (0.0, Real::INFINITY, false, false),
    default: None,
    slider: Slider { range: (0.1, 1.5), logarithmic: false, start: 0.5 },
};

/// The Yasuda exponent a.
pub const YASUDA: Key = Key {
    name: "yasuda",
    symbol: "a",
    doc: "the Yasuda exponent a (2: Carreau)",
    range: (0.0, Real::INFINITY, false, false),
    default: Some(2.0),
    slider: Slider { range: (0.5, 4.0), logarithmic: false, start: 2.0 },
};

/// The Carreau time in the flow's time unit, λ_c U/L.
pub const CARREAU_WE: Key = Key {
    name: "carreau_we",
    symbol: "λ_c U/L",
    doc: "the Carreau time λ_c in units of L/U (0: Newtonian)",
    range: (0.0, Real::INFINITY, true, false),
    default: None,
    slider: Slider { range: (0.01, 10.0), logarithmic: true, start: 1.0 },
};

/// η_∞/η₀.
pub const VISCOSITY_RATIO_INF: Key = Key {
    name: "viscosity_ratio_inf",
    symbol: "η_∞/η₀",
    doc: "the infinite-shear viscosity ratio η_∞/η₀",
    range: (0.0, 1.0, true, false),
    default: Some(0.0),
    slider: Slider { range: (0.0, 0.9), logarithmic: false, start: 0.0 },
};

/// The Carreau–Yasuda model's unit.
pub struct CarreauYasuda;

impl Unit for CarreauYasuda {
    fn display(&self) -> &'static str {
        "Carreau–Yasuda"
    }

    fn keys(&self) -> &'static [Key] {
        &[POWER_INDEX, YASUDA, CARREAU_WE, VISCOSITY_RATIO_INF]
    }

    fn law(&self, m: &ModelFile, eta: Real, time_unit: Real) -> Rheology {
        let lambda = CARREAU_WE.shown(m) * time_unit;
        let law = Law::CarreauYasuda(CarreauYasudaLaw {
            n: POWER_INDEX.shown(m),
            a: YASUDA.shown(m),
            lambda_c: lambda,
            eta_inf: VISCOSITY_RATIO_INF.shown(m) * eta,
        });
        Rheology { eta_s: eta, eta_p: 0.0, lambda, law }
    }
}

/// The law's parameters in physical units (η₀ is the rheology's η_s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CarreauYasudaLaw {
    pub n: Real,
    pub a: Real,
    /// λ_c [s].
    pub lambda_c: Real,
    /// η_∞ [Pa·s].
    pub eta_inf: Real,
}

impl CarreauYasudaLaw {
    /// η(γ̇) with η₀ = `eta0`.
    pub fn viscosity(&self, eta0: Real, shear_rate: Real) -> Real {
        let x = (self.lambda_c * shear_rate).powf(self.a);
        self.eta_inf + (eta0 - self.eta_inf) * (1.0 + x).powf((self.n - 1.0) / self.a)
    }
}

/// γ̇ = √(½ D:D) of the velocity gradient k and the third diagonal component k_extra.
pub fn shear_rate(k: DMat2, k_extra: Real) -> Real {
    let d = k + k.transpose();
    let dd: Real = d.to_cols_array().iter().map(|e| e * e).sum::<Real>() + 4.0 * k_extra * k_extra;
    (0.5 * dd).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viscosity_has_its_limits_and_gamma_dot_is_the_shear_rate() {
        // Simple shear u = γ̇y: γ̇ = |du/dy|; uniaxial extension ε̇: γ̇ = √3 ε̇.
        let shear = DMat2::from_cols_array(&[0.0, 0.0, -2.5, 0.0]);
        assert!((shear_rate(shear, 0.0) - 2.5).abs() < 1e-15);
        let ext = DMat2::from_diagonal(glam::DVec2::new(-0.5, 1.0));
        assert!((shear_rate(ext, -0.5) - 3f64.sqrt()).abs() < 1e-15);
        let law = CarreauYasudaLaw { n: 0.5, a: 2.0, lambda_c: 1.0, eta_inf: 0.1 };
        assert_eq!(law.viscosity(2.0, 0.0), 2.0);
        // Carreau (a = 2) at λ_cγ̇ = 1: η_∞ + (η₀ − η_∞) 2^(−1/4).
        assert!((law.viscosity(2.0, 1.0) - (0.1 + 1.9 * 2f64.powf(-0.25))).abs() < 1e-14);
        // Far out: the power law η ≈ η_∞ + (η₀ − η_∞)(λ_cγ̇)^(n−1).
        let eta = law.viscosity(2.0, 1e6);
        assert!(((eta - 0.1) / (1.9 * 1e-3) - 1.0).abs() < 1e-6, "{eta}");
        // n = 1 is Newtonian.
        assert_eq!(CarreauYasudaLaw { n: 1.0, ..law }.viscosity(2.0, 50.0), 2.0);
    }
}
