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

/// The diffusive term of Molteni & Colagrossi (2009, not in the seed), one neighbour's part of
/// D_i = δhc Σ_j 2(ρ_j − ρ_i) (x_ji · ∇_i W_ij)/|x_ji|² V_j, added to Dρ_i/Dt: with `x_ij` =
/// x_i − x_j and `volume_j` = V_j, before the factor δhc. A discrete ∇²ρ, zero in a uniform density.
#[inline(always)]
pub fn density_diffusion(rho_i: Real, rho_j: Real, x_ij: DVec2, volume_j: Real, grad_w: DVec2) -> Real {
    -2.0 * (rho_j - rho_i) * x_ij.dot(grad_w) / x_ij.length_squared() * volume_j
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
    fn density_diffusion_is_a_laplacian_that_conserves_pairwise() {
        // On a square lattice of spacing 1 (V_j = 1, h = 0.9) about particle i at the origin: a
        // uniform or linear ρ gives zero, by symmetry exactly; ρ = a|x|² gives ∇²ρ = 4a within 1 %.
        let kernel = super::super::kernel::Quintic::new(0.9);
        let reach = kernel.radius().ceil() as i32;
        let sum = |rho: &dyn Fn(DVec2) -> Real| {
            let mut d = 0.0;
            for (ix, iy) in (-reach..=reach).flat_map(|ix| (-reach..=reach).map(move |iy| (ix, iy))) {
                let x_j = DVec2::new(ix as Real, iy as Real);
                if x_j != DVec2::ZERO {
                    let grad_w = kernel.grad(-x_j, x_j.length());
                    d += density_diffusion(rho(DVec2::ZERO), rho(x_j), -x_j, 1.0, grad_w);
                }
            }
            d
        };
        assert!(sum(&|_| 1000.0).abs() < 1e-12);
        assert!(sum(&|x| 1000.0 + 3.0 * x.x - 2.0 * x.y).abs() < 1e-12);
        let a = 0.7;
        let laplacian = sum(&|x| 1000.0 + a * x.length_squared());
        assert!((laplacian / (4.0 * a) - 1.0).abs() < 0.01, "∇²ρ = {laplacian}, exact {}", 4.0 * a);
        // A pair exchanges density volume-weighted: V_i D_ij + V_j D_ji = 0, so the fluid's Σ_i V_i D_i
        // is zero whatever the arrangement.
        let (x_ij, rho_i, rho_j, v_i, v_j) = (DVec2::new(0.31, -0.77), 1003.0, 998.5, 0.8, 1.3);
        let grad_w = kernel.grad(x_ij, x_ij.length());
        let (d_ij, d_ji) = (
            density_diffusion(rho_i, rho_j, x_ij, v_j, grad_w),
            density_diffusion(rho_j, rho_i, -x_ij, v_i, -grad_w),
        );
        assert!(d_ij < 0.0, "a lighter neighbour lowers ρ_i");
        assert!((v_i * d_ij + v_j * d_ji).abs() < 1e-12 * d_ij.abs());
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
