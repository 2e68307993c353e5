//! The force pass: every particle's stress (the wall dummies' from their fluid neighbours, S13),
//! then the momentum equation S10 of every fluid particle from the kernel values of the
//! kinematics pass.

use super::Real;
use super::artificial_stress::PairFactor;
use super::axisymmetric::{Axisymmetry, DeviatorForm};
use super::equations;
use super::layout::Origin;
use super::params::{Params, WallStress};
use super::scratch::{LEAF, PairKernel, PairSums, Scratch, leaves};
use super::state::FluidState;
use super::walls::Wall;
use crate::team::Team;
use glam::{DMat2, DVec2};
use multiversion::multiversion;

/// σ = −p I + η_s γ̇ + τ (S3, S5) and the artificial stress tensor of every particle, from ρ and τ
/// after they have advanced: the fluid's, the source's on a mirror, and on a wall dummy ρ₀ with p
/// (and, with [`WallStress::Shepard`], τ) as Shepard averages over its fluid neighbours (S13):
/// A_w = Σ_j (m_j/ρ_j) A_j W_wj / Σ_j (m_j/ρ_j) W_wj, the wall-normal normal stress zero.
/// Axisymmetric runs: the Shepard averages also take the axis ghosts of the fluid, with their
/// areas and reflected τ, and every fluid particle gets its hoop force.
pub(super) fn stresses(team: &Team, params: &Params, mass: Real, state: &FluidState, s: &mut Scratch) {
    let eos = params.eos;
    let layout = s.images.layout(params, s.n_fluid);
    let (neighbours, kern, sums, mu) = (&s.neighbours, &s.kern, &s.sums, &s.mu);
    let wall_values = |n: usize, w: usize| {
        let (mut den, mut p, mut tau) = (0.0, 0.0, DMat2::ZERO);
        let base = neighbours.start[n];
        for (k, &j) in neighbours.of(n).iter().enumerate() {
            let j = j as usize;
            let (source, ghost) = layout.source(j);
            if source < layout.n_fluid {
                // The area m/ρ (axisymmetric: μ/ρ) at the advanced ρ.
                let m_j = if layout.axis.is_some() { mu[j] } else { mass };
                let vw = equations::shepard_weight(m_j, state.rho[source], kern[base + k].w);
                den += vw;
                p += vw * eos.pressure(state.rho[source]);
                tau += layout.reflected(ghost, state.tau[source], Axisymmetry::reflect_tensor) * vw;
            }
        }
        let tau = match params.wall_stress {
            WallStress::Constitutive => state.wall_tau[w],
            WallStress::Shepard if den > 0.0 => tau * (1.0 / den),
            WallStress::Shepard => DMat2::ZERO,
        };
        (if den > 0.0 { p / den } else { eos.p_b }, Wall::without_normal_stress(tau))
    };
    let law = StressLaw { params, active: params.artificial_stress.is_active() };
    // The fluid, which is nearly every particle, without the images' lookups.
    let fluid_stress = |n: usize| {
        let rho = state.rho[n];
        let k_hoop = Axisymmetry::hoop_strain_rate_in(layout.axis, state.x[n], state.v[n]);
        law.of(eos.pressure(rho), rho, sums[n].k, k_hoop, state.tau[n])
    };
    // An image: its origin found once; ρ the source's (ρ₀ on a dummy).
    let image_stress = |n: usize| {
        let (source, ghost) = layout.source(n);
        let origin = layout.origin(source);
        // A ghost of a fluid ring takes its source's k_θθ; a dummy or a mirror has none.
        let (rho, p, tau, k_hoop) = match origin {
            Origin::Fluid(i) => {
                let k_hoop = Axisymmetry::hoop_strain_rate_in(layout.axis, state.x[i], state.v[i]);
                (state.rho[i], eos.pressure(state.rho[i]), state.tau[i], k_hoop)
            }
            Origin::Mirror(i, _) => (state.rho[i], eos.pressure(state.rho[i]), state.tau[i], 0.0),
            Origin::Wall(..) => {
                let (p, tau) = wall_values(source, source - layout.n_fluid);
                (eos.rho0, p, tau, 0.0)
            }
        };
        let tau = layout.reflected(ghost, tau, Axisymmetry::reflect_tensor);
        let k = layout.reflected(
            ghost,
            layout.gradient_at(origin, source, sums, state),
            Axisymmetry::reflect_tensor,
        );
        law.of(p, rho, k, k_hoop, tau)
    };
    let stress = |n: usize| if n < layout.n_fluid { fluid_stress(n) } else { image_stress(n) };
    if let Some(axis) = params.axisymmetry {
        let runs =
            leaves(&mut s.sigma_rho2).zip(s.art.chunks_mut(LEAF)).zip(s.p_acoustic_rho2.chunks_mut(LEAF));
        match axis.deviator {
            DeviatorForm::Hoop => team.for_each(runs, |(((n0, sigma_rho2), r), q)| {
                for (n, ((sigma_rho2, r), q)) in (n0..).zip(sigma_rho2.iter_mut().zip(r).zip(q)) {
                    (*sigma_rho2, *r, *q, _) = stress(n);
                }
            }),
            DeviatorForm::Conserving => {
                team.for_each(runs.zip(s.conserved_rho2.chunks_mut(LEAF)), |(runs, d)| {
                    let (((n0, sigma_rho2), r), q) = runs;
                    for (n, (((sigma_rho2, r), q), d)) in
                        (n0..).zip(sigma_rho2.iter_mut().zip(r).zip(q).zip(d))
                    {
                        let p_b_rho2;
                        (*sigma_rho2, *r, *q, p_b_rho2) = stress(n);
                        // (σ + p_b I)/ρ²: the stress of the conserving pair sum.
                        *d = *sigma_rho2 + DMat2::IDENTITY * p_b_rho2;
                    }
                })
            }
        }
    } else {
        let runs = leaves(&mut s.sigma_rho2).zip(s.art.chunks_mut(LEAF));
        team.for_each(runs, |((n0, sigma_rho2), r)| {
            for (n, (sigma_rho2, r)) in (n0..).zip(sigma_rho2.iter_mut().zip(r)) {
                let (sigma, tensor, _, _) = stress(n);
                *sigma_rho2 = sigma;
                if law.active {
                    *r = tensor;
                }
            }
        });
    }
    if let Some(axis) = params.axisymmetry {
        let (volume, inv_h) = (&s.volume, &s.inv_h);
        team.for_each(leaves(&mut s.inv_w_spacing), |(n0, inv_w)| {
            for (n, inv_w) in (n0..).zip(inv_w) {
                // W(Δx_i) at the particle's own smoothing length.
                let w = match inv_h.get(n) {
                    Some(&inv_h) => params.kernel.w_grad_factor_at(volume[n].sqrt(), inv_h).0,
                    None => params.kernel.w(volume[n].sqrt()),
                };
                *inv_w = 1.0 / w;
            }
        });
        team.for_each(leaves(&mut s.hoop_force), |(i0, force)| {
            for (i, force) in (i0..).zip(force) {
                *force = hoop_force(&axis, params, state, &sums[i], i);
            }
        });
    }
}

/// What σ/ρ² and R of one particle take from the case.
struct StressLaw<'a> {
    params: &'a Params,
    /// Whether there is artificial stress: without it R is never read, and not computed.
    active: bool,
}

impl StressLaw<'_> {
    /// (σ/ρ², R, p′/ρ², p_b/ρ²) of a particle with pressure p, density ρ, velocity gradient k,
    /// k_θθ and τ. Inlined: the fluid's loop calls it for nearly every particle.
    #[inline(always)]
    fn of(&self, p: Real, rho: Real, k: DMat2, k_hoop: Real, tau: DMat2) -> (DMat2, DMat2, Real, Real) {
        let (rheology, eos) = (&self.params.rheology, self.params.eos);
        let sigma = equations::total_stress(p, rheology.solvent_viscosity(k, k_hoop), k, tau);
        if sigma == DMat2::ZERO {
            // A dummy out of the fluid's reach (p = p_b = 0, k = 0, τ = 0).
            return (DMat2::ZERO, DMat2::ZERO, 0.0, 0.0);
        }
        let inv_rho2 = 1.0 / (rho * rho);
        let art = self.params.artificial_stress;
        let tensor = if self.active { art.tensor(sigma, p, inv_rho2) } else { DMat2::ZERO };
        (sigma * inv_rho2, tensor, (p - eos.p_b) * inv_rho2, eos.p_b * inv_rho2)
    }
}

/// The hoop force per unit mass of fluid particle i (see [`super::axisymmetric`]).
#[inline]
fn hoop_force(axis: &Axisymmetry, params: &Params, state: &FluidState, sums: &PairSums, i: usize) -> DVec2 {
    let k_hoop = axis.hoop_strain_rate(state.x[i], state.v[i]);
    let (rho, eta_s) = (state.rho[i], params.rheology.solvent_viscosity(sums.k, k_hoop));
    // The conserving form has the share of η_s γ̇ + τ along e_r in its pair sum.
    let deviator = match axis.deviator {
        DeviatorForm::Hoop => (sums.k + sums.k.transpose()) * eta_s + state.tau[i],
        DeviatorForm::Conserving => DMat2::ZERO,
    };
    let hoop_deviator = 2.0 * eta_s * k_hoop + state.tau_extra[i];
    let p_acoustic = params.eos.pressure(rho) - params.eos.p_b;
    axis.hoop_acceleration(state.x[i], rho, deviator, hoop_deviator, p_acoustic)
}

/// S10: Dv_i/Dt = Σ_j m_j (σ_i/ρ_i² + σ_j/ρ_j² + (R_i + R_j) F_ij) · ∇_i W_ij + F of fluid particle
/// i, with the artificial viscosity's sum from the kinematics pass and the walls' repulsion.
pub(super) fn acceleration<'a>(
    params: &'a Params,
    mass: Real,
    s: &'a Scratch,
) -> impl Fn(usize) -> DVec2 + Sync + 'a {
    let art = &params.artificial_stress;
    let pair_factor = art
        .is_active()
        .then(|| PairFactor::new(params.pair_weight, params.kernel.w(params.spacing), art.coefficient()));
    // The walls' repulsion D = (c/10)², the square of the largest speed the sound speed is set for.
    let (reach, strength) = (params.wall_repulsion, 0.01 * params.eos.c * params.eos.c);
    let repelled = move |i: usize, a: DVec2| {
        let pushes = params.walls.iter().filter_map(|w| w.repulsion(s.x[i], reach, strength));
        pushes.fold(a, |a, push| a + push)
    };
    move |i| {
        let a = match params.axisymmetry {
            Some(axis) => {
                momentum_of::<true>(i, s, pair_factor, Some(axis))
                    + s.sums[i].viscous
                    + s.hoop_force[i]
                    + params.body_force
            }
            None => {
                (momentum_of::<false>(i, s, pair_factor, None) + s.sums[i].viscous) * mass + params.body_force
            }
        };
        if reach > 0.0 { repelled(i, a) } else { a }
    }
}

/// Σ_j (σ_i/ρ_i² + σ_j/ρ_j² + (R_i + R_j) F_ij) · ∇_i W_ij of S10 for target i; also compiled
/// for AVX2, as [`kinematics_of`]. `pair_factor` gives F_ij where there is artificial stress.
/// Axisymmetric runs take the plane mass μ_j into the sum (planar ones multiply by m outside).
#[multiversion(targets("x86_64+avx2+fma"))]
fn momentum_of<const AXISYMMETRIC: bool>(
    i: usize,
    s: &Scratch,
    pair_factor: Option<PairFactor>,
    axis: Option<Axisymmetry>,
) -> DVec2 {
    let (neighbours, kern, sigma_rho2, art) = (&s.neighbours, &s.kern, &s.sigma_rho2, &s.art);
    let axis = if AXISYMMETRIC { axis } else { None };
    let base = neighbours.start[i];
    let inv_radius_i = axis.map_or(0.0, |a| 1.0 / a.regularised_radius(s.x[i]));
    let mut acc = DVec2::ZERO;
    for (n, &j) in neighbours.of(i).iter().enumerate() {
        let (j, PairKernel { w, grad_w: g }) = (j as usize, kern[base + n]);
        let mut m_ij = sigma_rho2[i] + sigma_rho2[j];
        // Neighbour j's axisymmetric share (module note): p′ weighted by r_j/r̃_i, or in the
        // conserving form its stress but p_b, and its artificial stress, by r̃_j/r̃_i.
        let mut art_weight = 1.0;
        if let Some(axis) = axis {
            match axis.deviator {
                DeviatorForm::Hoop => {
                    let ratio = axis.radius_ratio(s.x[i], s.x[j]);
                    m_ij -= DMat2::IDENTITY * ((ratio - 1.0) * s.p_acoustic_rho2[j]);
                }
                DeviatorForm::Conserving => {
                    let weight = axis.conserving_weight(inv_radius_i, s.x[j]);
                    m_ij += s.conserved_rho2[j] * weight;
                    art_weight += weight;
                }
            }
        }
        if let Some(factor) = pair_factor {
            let f = if AXISYMMETRIC {
                factor.at_spacing(w, s.inv_w_spacing[i], s.inv_w_spacing[j])
            } else {
                factor.of(w)
            };
            m_ij += (art[i] + art[j] * art_weight) * f;
        }
        let a_ij = equations::momentum(m_ij, g);
        acc += if AXISYMMETRIC { a_ij * s.mu[j] } else { a_ij };
    }
    acc
}
