//! Oldroyd-B: an upper-convected Maxwell polymer in a Newtonian solvent. Its rate, with the
//! relaxation scaled by a factor f, is also PTT's ([`super::ptt`]).

use super::{BETA, Key, Law, ModelFile, Rheology, Unit, WE, split};
use crate::Real;
use glam::DMat2;

/// The Oldroyd-B model's unit.
pub struct OldroydB;

impl Unit for OldroydB {
    fn display(&self) -> &'static str {
        "Oldroyd-B"
    }

    fn keys(&self) -> &'static [Key] {
        &[WE, BETA]
    }

    fn law(&self, m: &ModelFile, eta: Real, time_unit: Real) -> Rheology {
        let (eta_s, eta_p) = split(eta, m.beta.unwrap_or_default());
        Rheology { eta_s, eta_p, lambda: m.we.unwrap_or_default() * time_unit, law: Law::OldroydB }
    }
}

/// S11, corrected (the paper prints the relaxation term as −fτ; S6 and its units need 1/λ₁):
/// Dτ/Dt = kτ + τkᵀ + (η_p/λ₁) γ̇ − (f/λ₁) τ, with γ̇ = k + kᵀ; f = 1 for Oldroyd-B.
#[inline]
pub fn rate(eta_p: Real, lambda: Real, k: DMat2, tau: DMat2, f: Real) -> DMat2 {
    let gamma_dot = k + k.transpose();
    k * tau + tau * k.transpose() + gamma_dot * (eta_p / lambda) - tau * (f / lambda)
}

/// The same for the one diagonal component outside the plane whose velocity gradient is `k_extra`
/// (the hoop component of an axisymmetric flow, k_θθ = v_r/r):
/// Dτ_θθ/Dt = 2k_θθ τ_θθ + (η_p/λ₁) 2k_θθ − (f/λ₁) τ_θθ.
#[inline]
pub fn extra_rate(eta_p: Real, lambda: Real, k_extra: Real, tau_extra: Real, f: Real) -> Real {
    2.0 * k_extra * tau_extra + 2.0 * k_extra * (eta_p / lambda) - tau_extra * (f / lambda)
}
