//! The seed's terms, one function each, with their equation numbers (Yang et al. 2011). The
//! solver's fused passes (`kinematics.rs`, `forces.rs`) call them pair by pair, so that one loop
//! over the neighbours gathers several of them; each reads here as its equation.

use super::Real;
use glam::{DMat2, DVec2};

/// S12, one neighbour's part of the velocity gradient k_i = Σ_j (m_j/ρ_j) (v_j − v_i) ⊗ ∇_i W_ij,
/// with `v_ji` = v_j − v_i and `volume_j` = m_j/ρ_j.
#[inline(always)]
pub fn velocity_gradient(v_ji: DVec2, volume_j: Real, grad_w: DVec2) -> DMat2 {
    let dv = v_ji * volume_j;
    DMat2::from_cols(dv * grad_w.x, dv * grad_w.y)
}

/// S9, one neighbour's part of the continuity equation Dρ_i/Dt = Σ_j m_j (v_i − v_j) · ∇_i W_ij.
#[inline(always)]
pub fn continuity(m_j: Real, v_ji: DVec2, grad_w: DVec2) -> Real {
    -(m_j * v_ji.dot(grad_w))
}

/// S10, one neighbour's part of the momentum equation Dv_i/Dt = Σ_j m_j (σ_i/ρ_i² + σ_j/ρ_j²) · ∇_i W_ij,
/// with `pair` = σ_i/ρ_i² + σ_j/ρ_j² (plus whatever corrections the pass adds to the pair's tensor),
/// before the factor m_j.
#[inline(always)]
pub fn momentum(pair: DMat2, grad_w: DVec2) -> DVec2 {
    pair * grad_w
}

/// S3 and S5, the total stress σ = −p I + η_s γ̇ + τ with γ̇ = k + kᵀ.
#[inline(always)]
pub fn total_stress(p: Real, eta_s: Real, k: DMat2, tau: DMat2) -> DMat2 {
    DMat2::IDENTITY * -p + (k + k.transpose()) * eta_s + tau
}

/// Monaghan's (1992) artificial viscosity (not in the seed), as −Π_ij: Π_ij = −αch (v_ij · x_ij) /
/// ((r² + 0.01h²) ρ̄_ij) for approaching pairs, 0 for receding ones, with `q` = 2αch /
/// ((r² + 0.01h²)(ρ_i + ρ_j)); receding pairs get 0 through min(·, 0), not a branch that would
/// mispredict every other pair.
#[inline(always)]
pub fn artificial_viscosity(q: Real, v_ji: DVec2, x_ij: DVec2) -> Real {
    q * (-v_ji).dot(x_ij).min(0.0)
}

/// S13, the Shepard weight of fluid neighbour j in a wall dummy's value A_w = Σ_j V_j A_j W_wj /
/// Σ_j V_j W_wj, with V_j = m_j/ρ_j.
#[inline(always)]
pub fn shepard_weight(m_j: Real, rho_j: Real, w: Real) -> Real {
    m_j / rho_j * w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_uniform_expansion_gives_its_divergence_and_a_falling_density() {
        // v = a x: for neighbour j at x_ij = x_i − x_j, v_ji = −a x_ij, and ∇W ∥ x_ij.
        let (a, x_ij) = (0.5, DVec2::new(0.3, -0.4));
        let grad_w = -x_ij * 2.0; // ∇_i W_ij = W′ x̂_ij with W′ < 0
        let k = velocity_gradient(-a * x_ij, 1.0, grad_w);
        assert!((k.col(0).x - a * x_ij.x * 2.0 * x_ij.x).abs() < 1e-15);
        assert!(continuity(1.0, -a * x_ij, grad_w) < 0.0, "an expanding pair lowers ρ");
        // Approaching pairs (v_ij · x_ij < 0, i.e. v_ji ∥ x_ij) are damped, receding ones not.
        assert!(artificial_viscosity(1.0, x_ij, x_ij) < 0.0);
        assert_eq!(artificial_viscosity(1.0, -x_ij, x_ij), 0.0);
        assert_eq!(shepard_weight(2.0, 4.0, 3.0), 1.5);
    }

    #[test]
    fn total_stress_and_momentum_read_as_their_equations() {
        // Simple shear u = γ̇y: σ = −p I + η_s γ̇ (off-diagonal) + τ; a pair under uniform pressure
        // pushes along −∇W scaled by 2p/ρ².
        let k = DMat2::from_cols_array(&[0.0, 0.0, 2.0, 0.0]);
        let tau = DMat2::from_cols_array(&[3.0, 1.0, 1.0, 0.0]);
        let sigma = total_stress(5.0, 0.5, k, tau);
        assert_eq!(sigma, DMat2::from_cols_array(&[-2.0, 2.0, 2.0, -5.0]));
        let (p, rho) = (2.0, 1.0);
        let pair = DMat2::IDENTITY * (-p / (rho * rho)) * 2.0;
        assert_eq!(momentum(pair, DVec2::new(0.5, -1.0)), DVec2::new(-2.0, 4.0));
    }
}
