//! Giesekus: an anisotropic drag on the dumbbells, τ + λτ∇ + (αλ/η_p) τ·τ = η_p γ̇, i.e. Oldroyd-B's
//! rate with the quadratic term −(α/η_p) τ·τ. The mobility α lies in [0, ½]; α = 0 is Oldroyd-B.
//! It thins in shear and bounds the extensional stress. In a planar flow τ_zz, which starts at 0,
//! stays 0, so the plane block carries the whole stress.

use super::{BETA, Key, Law, ModelFile, Rheology, Slider, Unit, WE, split};
use crate::Real;
use glam::DMat2;

/// The mobility α.
pub const ALPHA: Key = Key {
    name: "alpha",
    symbol: "α",
    doc: "the Giesekus mobility α (0: Oldroyd-B)",
    range: (0.0, 0.5, true, true),
    default: None,
    slider: Slider { range: (0.0, 0.5), logarithmic: false, start: 0.2 },
};

/// The Giesekus model's unit.
pub struct Giesekus;

impl Unit for Giesekus {
    fn display(&self) -> &'static str {
        "Giesekus"
    }

    fn keys(&self) -> &'static [Key] {
        &[ALPHA, WE, BETA]
    }

    fn law(&self, m: &ModelFile, eta: Real, time_unit: Real) -> Rheology {
        let (eta_s, eta_p) = split(eta, m.beta.unwrap_or_default());
        let law = Law::Giesekus { alpha: m.alpha.unwrap_or_default() };
        Rheology { eta_s, eta_p, lambda: m.we.unwrap_or_default() * time_unit, law }
    }
}

/// The quadratic term of the plane block, −(α/η_p) τ·τ.
pub fn mobility(alpha: Real, eta_p: Real, tau: DMat2) -> DMat2 {
    tau * tau * (-alpha / eta_p)
}

/// The quadratic term of the one diagonal component outside the plane, −(α/η_p) τ_θθ².
pub fn extra_mobility(alpha: Real, eta_p: Real, tau_extra: Real) -> Real {
    -alpha / eta_p * tau_extra * tau_extra
}
