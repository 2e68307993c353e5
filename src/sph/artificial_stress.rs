//! Artificial stress against the tensile instability.
//!
//! Each form gives a tensor R_i from the particle's total stress σ_i; the momentum equation then
//! gains Σ_j m_j (R_i + R_j) F_ij · ∇_i W_ij, where the pair weight F_ij is a function of
//! f_ij = W(r_ij)/W(r₀) with n = 4 ([`PairWeight`]). Tensors are in the σ-convention (tension
//! positive), so a repulsive correction is negative.
//!
//! **Seed weight, F = min(f, 1)ⁿ on every pair.** The cap f ≤ 1 departs from Monaghan (2000) and
//! Gray et al. (2001), whose f grows for pairs closer than r₀. With h = 0.9r₀ it grows fast
//! (W(0)/W(r₀) = 3.19, so f⁴ reaches 100), and at a free surface, where a particle's own term
//! R_i Σ_j m_j f⁴ ∇W_ij does not cancel, b·f⁴ > 1 makes the correction outweigh the tension it
//! corrects: lower density, more tension, more push. The drop at rest was seen to be linearly
//! unstable, and every form diverged within a millisecond of impact at r₀ = 4e-4 and 2e-4 m.
//! Capped, the weight acts on every neighbour, and for a smooth R the pair sum is a consistent
//! divergence: Σ_j V_j (R_i + R_j) F_ij ∇_i W_ij → c_F ∇·R with c_F = −Σ_j V_j F_ij r_ij W'_ij x̂²,
//! 0.58 on a square and 0.75 on a hexagonal lattice. The correction is then an extra stress
//! −b c_F σ⁺ of the continuum: at b = 0.6 the tensile principal stresses lose 35–45 % at every
//! resolution, and the collapsed pairs come back as r₀ shrinks (docs/method.md, "Drop convergence").
//!
//! **Excess weight (default), F = min(fⁿ − 1, 1/b) for pairs closer than r₀, 0 beyond.** Only
//! pairs that have come closer than the lattice spacing are pushed apart, so on an undisturbed
//! lattice c_F = 0 and the correction vanishes where the particles are in order; the cap b·F ≤ 1
//! keeps the push below the tension it corrects (at r₀ = 4e-4 m, F ≤ 5 diverged at impact).
//!
//! **Axisymmetric runs: f at the particles' own spacing.** A ring that moves outward stretches
//! azimuthally, and its area in the meridian plane, μ/ρ, shrinks: after the round drop's impact
//! the plane holds its particles at about 0.7 r₀. Weighted on r₀, the correction then acts on the
//! crowded lattice's every neighbour, as in the planar seed weight, and the round drop paired (a
//! half of its particles closer than 0.2 r₀ to another, docs/axisymmetric.md). There f_ij is taken
//! against the pair's own spacing Δx = √(μ/ρ) ([`PairFactor::at_spacing`]).

use super::Real;
use glam::{DMat2, DVec2};

/// The exponent n of f_ij.
pub const EXPONENT: i32 = 4;

/// Which pairs the correction acts on (see the module note); `artificial_stress.pair_weight` of
/// a case file (`seed` or `excess`, the default).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PairWeight {
    /// F = min(f, 1)ⁿ on every pair: the seed's fⁿ, capped at 1.
    Seed,
    /// F = min(fⁿ − 1, 1/b) on pairs closer than r₀, 0 beyond.
    #[default]
    Excess,
}

/// The case file's word for the weight.
impl std::fmt::Display for PairWeight {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            PairWeight::Seed => "seed",
            PairWeight::Excess => "excess",
        })
    }
}

/// F_ij as a function of W(r_ij) for one weight and coefficient b.
#[derive(Clone, Copy, Debug)]
pub struct PairFactor {
    weight: PairWeight,
    inv_w_r0: Real,
    cap: Real,
}

impl PairFactor {
    /// From W(r₀) and the form's coefficient b.
    pub fn new(weight: PairWeight, w_r0: Real, coefficient: Real) -> Self {
        Self { weight, inv_w_r0: 1.0 / w_r0, cap: 1.0 / coefficient }
    }

    /// F_ij with f_ij = W(r_ij)/W(r₀).
    pub fn of(&self, w_ij: Real) -> Real {
        self.weight(w_ij * self.inv_w_r0)
    }

    /// F_ij with f_ij taken at the pair's own spacing, f_ij = W(r_ij)·½(1/W(Δx_i) + 1/W(Δx_j)),
    /// from `inv_w_i` = 1/W(Δx_i) of each particle (axisymmetric runs, where Δx_i = √(μ_i/ρ_i), the
    /// side of the particle's plane area, shrinks as its ring moves out: module note).
    pub fn at_spacing(&self, w_ij: Real, inv_w_i: Real, inv_w_j: Real) -> Real {
        self.weight(w_ij * 0.5 * (inv_w_i + inv_w_j))
    }

    fn weight(&self, f: Real) -> Real {
        match self.weight {
            PairWeight::Seed => f.min(1.0).powi(EXPONENT),
            PairWeight::Excess => (f.powi(EXPONENT) - 1.0).clamp(0.0, self.cap),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ArtificialStress {
    None,
    /// Monaghan 2000: R = −b|p|/ρ² I where p < 0 (b, the coefficient, is Monaghan's ε).
    Monaghan {
        coefficient: Real,
    },
    /// Gray, Monaghan & Swift 2001: R̄^{ii} = −b σ̄^{ii}/ρ² for tensile principal stresses σ̄^{ii} > 0.
    Principal {
        coefficient: Real,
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

    /// The coefficient b.
    pub fn coefficient(&self) -> Real {
        match *self {
            ArtificialStress::None => 0.0,
            ArtificialStress::Monaghan { coefficient } | ArtificialStress::Principal { coefficient } => {
                coefficient
            }
            ArtificialStress::Component { b } => b,
        }
    }

    /// R_i for a particle with total stress σ, pressure p and 1/ρ² (which the caller has at hand).
    pub fn tensor(&self, sigma: DMat2, p: Real, inv_rho2: Real) -> DMat2 {
        match *self {
            ArtificialStress::None => DMat2::ZERO,
            ArtificialStress::Monaghan { coefficient } => {
                if p < 0.0 {
                    DMat2::IDENTITY * (coefficient * p * inv_rho2) // −b|p|/ρ² = bp/ρ² for p < 0
                } else {
                    DMat2::ZERO
                }
            }
            ArtificialStress::Principal { coefficient } => {
                let r = |s: Real| {
                    if s > 0.0 { -coefficient * s * inv_rho2 } else { 0.0 }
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
    use crate::sph::Quintic;

    #[test]
    fn the_weight_at_a_particles_own_spacing_is_the_r0_weight_scaled_to_it() {
        // at_spacing with 1/W(r₀) for both particles is `of`; at a spacing Δx < r₀ a pair at Δx
        // has f = 1 (the seed weight's cap, the excess weight's zero), as a pair at r₀ has on
        // the undisturbed lattice.
        let k = Quintic::new(0.9);
        for weight in [PairWeight::Seed, PairWeight::Excess] {
            let f = PairFactor::new(weight, k.w(1.0), 0.6);
            let inv = 1.0 / k.w(1.0);
            for r in [0.3, 0.7, 1.0, 1.4] {
                assert_eq!(f.at_spacing(k.w(r), inv, inv), f.of(k.w(r)));
            }
            let inv_dx = 1.0 / k.w(0.7);
            assert!((f.at_spacing(k.w(0.7), inv_dx, inv_dx) - f.of(k.w(1.0))).abs() < 1e-12);
        }
    }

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
        let inv_rho2 = 0.25; // ρ = 2
        // Pure compression: no correction in any form.
        let compression = DMat2::IDENTITY * -5.0;
        for form in [
            ArtificialStress::Monaghan { coefficient: 0.2 },
            ArtificialStress::Principal { coefficient: 0.2 },
            ArtificialStress::Component { b: 0.2 },
        ] {
            assert_eq!(form.tensor(compression, 5.0, inv_rho2), DMat2::ZERO);
        }
        // Uniaxial tension σ_xx = 4: R_xx = −0.2·4/4 = −0.2 for both tensor forms.
        let tension = DMat2::from_cols_array(&[4.0, 0.0, 0.0, -1.0]);
        for form in [ArtificialStress::Principal { coefficient: 0.2 }, ArtificialStress::Component { b: 0.2 }]
        {
            let r = form.tensor(tension, 0.0, inv_rho2);
            assert!((r.x_axis.x + 0.2).abs() < 1e-12 && r.y_axis.y.abs() < 1e-12, "{form:?}");
        }
        // Monaghan's form reads the pressure only: p = −4 gives R = −0.2 I.
        let r = ArtificialStress::Monaghan { coefficient: 0.2 }.tensor(tension, -4.0, inv_rho2);
        assert!(crate::sph::max_abs(r - DMat2::IDENTITY * -0.2) < 1e-12);
    }

    #[test]
    fn pair_factors_are_capped() {
        let seed = PairFactor::new(PairWeight::Seed, 1.0, 0.5);
        assert_eq!(seed.of(2.0), 1.0);
        assert!((seed.of(0.5) - 0.0625).abs() < 1e-15);
        let excess = PairFactor::new(PairWeight::Excess, 1.0, 0.5);
        assert_eq!(excess.of(0.5), 0.0);
        assert!((excess.of(1.1) - (1.1f64.powi(4) - 1.0)).abs() < 1e-15);
        assert_eq!(excess.of(2.0), 2.0); // 2⁴ − 1 = 15, capped at 1/b
    }

    /// c_F = −Σ_j V_j F_ij r_ij W'(r_ij) x̂_ij² over a lattice of spacing `a`·r₀ (unit volume
    /// r₀² per particle): the factor by which a smooth R enters the momentum equation.
    fn lattice_moment(hexagonal: bool, a: Real, weight: PairWeight) -> Real {
        let (r0, kernel) = (1.0, Quintic::new(0.9));
        let factor = PairFactor::new(weight, kernel.w(r0), 0.6);
        let (dy, volume) = if hexagonal { (0.75f64.sqrt(), 0.75f64.sqrt()) } else { (1.0, 1.0) };
        let mut c = 0.0;
        for row in -6i32..=6 {
            for col in -6i32..=6 {
                let shift = if hexagonal && row % 2 != 0 { 0.5 } else { 0.0 };
                let (x, y) = (a * (col as Real + shift), a * dy * row as Real);
                let r = x.hypot(y);
                if r > 0.0 {
                    c -= volume * a * a * factor.of(kernel.w(r)) * r * kernel.dw_dr(r) * (x / r).powi(2);
                }
            }
        }
        c
    }

    #[test]
    fn the_seed_weight_is_an_extra_stress_the_excess_weight_is_not() {
        // F = 1 gives the consistency Σ_j V_j x_ji ⊗ ∇_i W = I; the seed weight a fixed fraction
        // of it, c_F = 0.577 (square) and 0.746 (hexagonal), so b·c_F of the tensile stress at any
        // resolution; the excess weight nothing on a lattice at r₀, and little on one compressed
        // by 1 % in density (a = 0.995: c_F = 0.028 and 0.036).
        for hexagonal in [false, true] {
            let seed = lattice_moment(hexagonal, 1.0, PairWeight::Seed);
            let (lo, hi) = if hexagonal { (0.74, 0.76) } else { (0.57, 0.59) };
            assert!((lo..hi).contains(&seed), "c_F = {seed} (hexagonal: {hexagonal})");
            assert_eq!(lattice_moment(hexagonal, 1.0, PairWeight::Excess), 0.0);
            let compressed = lattice_moment(hexagonal, 0.995, PairWeight::Excess);
            assert!(compressed > 0.0 && compressed < 0.05, "c_F = {compressed} at 1 % compression");
        }
    }

    #[test]
    fn principal_form_is_rotation_invariant() {
        let rot = |t: Real| DMat2::from_cols(DVec2::new(t.cos(), t.sin()), DVec2::new(-t.sin(), t.cos()));
        let s = DMat2::from_cols_array(&[2.0, 0.0, 0.0, -3.0]);
        let form = ArtificialStress::Principal { coefficient: 0.3 };
        let q = rot(0.7);
        let rotated = form.tensor(q * s * q.transpose(), 0.0, 1.0);
        let expected = q * form.tensor(s, 0.0, 1.0) * q.transpose();
        assert!(crate::sph::max_abs(rotated - expected) < 1e-12);
    }
}
