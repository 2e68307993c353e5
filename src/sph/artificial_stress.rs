//! Artificial stress against the tensile instability.
//!
//! Each form gives a tensor R_i from the particle's total stress σ_i; the momentum equation then
//! gains Σ_j m_j (R_i + R_j) f_ijⁿ · ∇_i W_ij with f_ij = min(W(r_ij)/W(r₀), 1) and n = 4.
//! Tensors are in the σ-convention (tension positive), so a repulsive correction is negative.
//!
//! The cap f ≤ 1 departs from Monaghan (2000) and Gray et al. (2001), whose f grows for pairs
//! closer than r₀. With h = 0.9r₀ it grows fast (W(0)/W(r₀) = 3.19, so f⁴ reaches 100), and at a
//! free surface, where a particle's own term R_i Σ_j m_j f⁴ ∇W_ij does not cancel, b·f⁴ > 1 makes
//! the correction outweigh the tension it corrects: lower density, more tension, more push. The
//! drop at rest was seen to be linearly unstable (noise of 1e-11 Pa grew 3.6 % per step), and every
//! form diverged within a millisecond of impact at r₀ = 4e-4 and 2e-4 m. With the cap they run.

use super::Real;
use glam::{DMat2, DVec2};

/// The exponent n of f_ij.
pub const EXPONENT: i32 = 4;

/// f_ijⁿ with f_ij = min(W(r_ij)/W(r₀), 1) (see the module note on the cap), from 1/W(r₀).
pub fn pair_factor(w_ij: Real, inv_w_r0: Real) -> Real {
    (w_ij * inv_w_r0).min(1.0).powi(EXPONENT)
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ArtificialStress {
    None,
    /// Monaghan 2000: R = −ε|p|/ρ² I where p < 0.
    Monaghan {
        epsilon: Real,
    },
    /// Gray, Monaghan & Swift 2001: R̄^{ii} = −ε σ̄^{ii}/ρ² for tensile principal stresses σ̄^{ii} > 0.
    Principal {
        epsilon: Real,
    },
    /// Simplified component-wise form: R^{ab} = −b σ^{ab}/ρ² where σ^{ab} > 0, else 0.
    Component {
        b: Real,
    },
}

impl ArtificialStress {
    pub fn is_active(&self) -> bool {
        !matches!(self, ArtificialStress::None)
    }

    /// R_i for a particle with total stress σ, pressure p and density ρ.
    pub fn tensor(&self, sigma: DMat2, p: Real, rho: Real) -> DMat2 {
        let inv_rho2 = 1.0 / (rho * rho);
        match *self {
            ArtificialStress::None => DMat2::ZERO,
            ArtificialStress::Monaghan { epsilon } => {
                if p < 0.0 {
                    DMat2::IDENTITY * (epsilon * p * inv_rho2) // −ε|p|/ρ² = εp/ρ² for p < 0
                } else {
                    DMat2::ZERO
                }
            }
            ArtificialStress::Principal { epsilon } => {
                let r = |s: Real| {
                    if s > 0.0 { -epsilon * s * inv_rho2 } else { 0.0 }
                };
                principal_map(sigma, r)
            }
            ArtificialStress::Component { b } => {
                let r = |s: Real| if s > 0.0 { -b * s * inv_rho2 } else { 0.0 };
                DMat2::from_cols(
                    DVec2::new(r(sigma.x_axis.x), r(sigma.x_axis.y)),
                    DVec2::new(r(sigma.y_axis.x), r(sigma.y_axis.y)),
                )
            }
        }
    }
}

/// Σ_k r(σ_k) e_k e_kᵀ over the principal stresses σ_k and axes e_k of the symmetric σ, through
/// the spectral projector P₊ = (σ − σ₋I)/(σ₊ − σ₋): r(σ₋) I + (r(σ₊) − r(σ₋)) P₊. No angles are
/// computed; for a Lipschitz r the quotient stays bounded as σ₊ → σ₋ (and is 0 when they are equal).
fn principal_map(sigma: DMat2, r: impl Fn(Real) -> Real) -> DMat2 {
    let (xx, xy, yy) = (sigma.x_axis.x, sigma.y_axis.x, sigma.y_axis.y);
    let (mean, half_diff) = (0.5 * (xx + yy), 0.5 * (xx - yy));
    let radius = (half_diff * half_diff + xy * xy).sqrt();
    let (high, low) = (mean + radius, mean - radius);
    let (r_high, r_low) = (r(high), r(low));
    let slope = if radius > 0.0 { (r_high - r_low) / (2.0 * radius) } else { 0.0 };
    DMat2::IDENTITY * r_low + (sigma - DMat2::IDENTITY * low) * slope
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn principal_map_acts_on_the_principal_stresses_of_a_rotated_tensor() {
        // σ = Q diag(3, −1) Qᵀ with Q a rotation by 0.4 rad; r keeps tension and doubles it.
        let (sin, cos) = 0.4_f64.sin_cos();
        let q = DMat2::from_cols(DVec2::new(cos, sin), DVec2::new(-sin, cos));
        let sigma = q * DMat2::from_diagonal(DVec2::new(3.0, -1.0)) * q.transpose();
        let r = |s: Real| if s > 0.0 { 2.0 * s } else { 0.0 };
        let want = q * DMat2::from_diagonal(DVec2::new(6.0, 0.0)) * q.transpose();
        let got = principal_map(sigma, r);
        assert!((got - want).abs().to_cols_array().iter().all(|e| *e < 1e-12), "{got:?} vs {want:?}");
        // The identity map returns σ; an isotropic σ maps to r(σ) I.
        let back = principal_map(sigma, |s| s);
        assert!((back - sigma).abs().to_cols_array().iter().all(|e| *e < 1e-12));
        assert_eq!(principal_map(DMat2::IDENTITY * 2.0, r), DMat2::IDENTITY * 4.0);
    }

    #[test]
    fn only_tension_is_corrected() {
        let rho = 2.0;
        // Pure compression: no correction in any form.
        let compression = DMat2::IDENTITY * -5.0;
        for form in [
            ArtificialStress::Monaghan { epsilon: 0.2 },
            ArtificialStress::Principal { epsilon: 0.2 },
            ArtificialStress::Component { b: 0.2 },
        ] {
            assert_eq!(form.tensor(compression, 5.0, rho), DMat2::ZERO);
        }
        // Uniaxial tension σ_xx = 4: R_xx = −0.2·4/4 = −0.2 for both tensor forms.
        let tension = DMat2::from_cols_array(&[4.0, 0.0, 0.0, -1.0]);
        for form in [ArtificialStress::Principal { epsilon: 0.2 }, ArtificialStress::Component { b: 0.2 }] {
            let r = form.tensor(tension, 0.0, rho);
            assert!((r.x_axis.x + 0.2).abs() < 1e-12 && r.y_axis.y.abs() < 1e-12, "{form:?}");
        }
        // Monaghan's form reads the pressure only: p = −4 gives R = −0.2 I.
        let r = ArtificialStress::Monaghan { epsilon: 0.2 }.tensor(tension, -4.0, rho);
        assert!(crate::sph::max_abs(r - DMat2::IDENTITY * -0.2) < 1e-12);
    }

    #[test]
    fn pair_factor_is_capped_at_one() {
        assert_eq!(pair_factor(2.0, 1.0), 1.0);
        assert!((pair_factor(0.5, 1.0) - 0.0625).abs() < 1e-15);
    }

    #[test]
    fn principal_form_is_rotation_invariant() {
        let rot = |t: Real| DMat2::from_cols(DVec2::new(t.cos(), t.sin()), DVec2::new(-t.sin(), t.cos()));
        let s = DMat2::from_cols_array(&[2.0, 0.0, 0.0, -3.0]);
        let form = ArtificialStress::Principal { epsilon: 0.3 };
        let q = rot(0.7);
        let rotated = form.tensor(q * s * q.transpose(), 0.0, 1.0);
        let expected = q * form.tensor(s, 0.0, 1.0) * q.transpose();
        assert!(crate::sph::max_abs(rotated - expected) < 1e-12);
    }
}
