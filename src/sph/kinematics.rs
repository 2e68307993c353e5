//! The kinematics pass: one loop over the pairs of every fluid and wall particle gives the kernel
//! values (kept for the force pass), the velocity gradient S12, the continuity equation S9 and the
//! artificial viscosity's pair sum; then, where a case asks for them, continuity's hoop part as a
//! kernel average and the density diffusion.

use super::Real;
use super::axisymmetric::{Axisymmetry, DeviatorForm, HoopContinuity};
use super::equations;
use super::kernel::Smoothing;
use super::neighbours::{NeighbourList, delta};
use super::params::Params;
use super::scratch::{PairKernel, PairSums, Scratch, leaves};
use crate::team::{Team, fill_ranges};
use glam::{DMat2, DVec2};
use multiversion::multiversion;

/// Pairs per block of the kinematics pass.
const LANES: usize = 8;

/// One pass over the pairs of every fluid and wall particle: the kernel values W_ij, ∇_i W_ij
/// (kept for the later passes), the velocity gradient, the fluid's Dρ/Dt and the artificial
/// viscosity's pair sum:
/// S12: k_i = Σ_j (m_j/ρ_j)(v_j − v_i) ⊗ ∇_i W_ij;  S9: Dρ_i/Dt = Σ_j m_j v_ij · ∇_i W_ij.
/// Axisymmetric runs take the plane masses μ_j for m_j and add the hoop part −ρ_i v_r/r to S9 (the
/// ring's own; its kernel average is [`kernel_hoop_continuity`]).
pub(super) fn kinematics(team: &Team, params: &Params, mass: Real, s: &mut Scratch) {
    let (neighbours, x, v, rho, volume, mu, inv_h) =
        (&s.neighbours, &s.x, &s.v, &s.rho, &s.volume, &s.mu, &s.inv_h);
    let h = params.kernel.h;
    let (two_alpha_c_h, eps_h2) = (2.0 * params.artificial_viscosity * params.eos.c * h, 0.01 * h * h);
    let n_fluid = s.n_fluid;
    let pairs =
        Pairs { params, mass, n_fluid, neighbours, x, v, rho, volume, mu, inv_h, two_alpha_c_h, eps_h2 };
    let viscous = two_alpha_c_h > 0.0;
    s.kern.resize(neighbours.pairs.len(), PairKernel::default());
    s.sums.resize(neighbours.n_targets(), PairSums::default());
    let local = params.smoothing == Smoothing::Local;
    // One instance of the pass per combination, chosen once, not per particle.
    let (kern, sums) = (&mut s.kern, &mut s.sums);
    let ring_hoop = params.axisymmetry.filter(|_| params.hoop_continuity == HoopContinuity::Ring);
    match (viscous, params.axisymmetry) {
        (true, None) => pass::<true, false, false>(team, &pairs, None, kern, sums),
        (false, None) => pass::<false, false, false>(team, &pairs, None, kern, sums),
        (true, Some(_)) if local => pass::<true, true, true>(team, &pairs, ring_hoop, kern, sums),
        (false, Some(_)) if local => pass::<false, true, true>(team, &pairs, ring_hoop, kern, sums),
        (true, Some(_)) => pass::<true, true, false>(team, &pairs, ring_hoop, kern, sums),
        (false, Some(_)) => pass::<false, true, false>(team, &pairs, ring_hoop, kern, sums),
    }
}

/// Continuity's hoop part as a kernel average (`HoopContinuity::Kernel`, not in the seed): every
/// fluid ring's Dρ_i/Dt −= ρ_i ⟨k_θθ⟩_i, ⟨k_θθ⟩_i = Σ_j V_j W_ij k_θθ,j / Σ_j V_j W_ij over the ring
/// itself and its fluid and image neighbours, with the kernel values of the kinematics pass. The wall
/// dummies and their axis ghosts are left out (a dummy's v_r is the wall's, not the fluid's).
pub(super) fn kernel_hoop_continuity(team: &Team, params: &Params, axis: Axisymmetry, s: &mut Scratch) {
    let layout = s.images.layout(params, s.n_fluid);
    let dummies = s.n_fluid..s.n_fluid + s.n_wall;
    let (neighbours, kern, x, v, rho, volume, inv_h) =
        (&s.neighbours, &s.kern, &s.x, &s.v, &s.rho, &s.volume, &s.inv_h);
    // Each particle's weight V_j (0 for a dummy or its ghost) and k_θθ,j, once, not once per pair.
    let weighed: Vec<(Real, Real)> = (0..x.len())
        .map(|j| {
            let volume = if dummies.contains(&layout.source(j).0) { 0.0 } else { volume[j] };
            (volume, axis.signed_hoop_strain_rate(x[j], v[j]))
        })
        .collect();
    let kernel = params.kernel;
    team.for_each(leaves(&mut s.sums[..s.n_fluid]), |(i0, sums)| {
        for (i, sums) in (i0..).zip(sums) {
            let w_own =
                if inv_h.is_empty() { kernel.w(0.0) } else { kernel.w_grad_factor_at(0.0, inv_h[i]).0 };
            let own = (weighed[i].0 * w_own, weighed[i].1);
            let (weighted, weight) = neighbours
                .of(i)
                .iter()
                .zip(&kern[neighbours.start[i]..])
                .map(|(&j, pair)| (weighed[j as usize].0 * pair.w, weighed[j as usize].1))
                .chain(std::iter::once(own))
                .fold((0.0, 0.0), |(s, w), (w_j, k_j)| (s + w_j * k_j, w + w_j));
            sums.drho -= rho[i] * weighted / weight;
        }
    });
}

/// Molteni & Colagrossi's density diffusion (δ > 0, not in the seed): every fluid particle's
/// Dρ_i/Dt += δh_ij c Σ_j 2(ρ_j − ρ_i)(x_ji · ∇_i W_ij)/|x_ji|² V_j over its fluid and image
/// neighbours, with the kernel values of the kinematics pass. The wall dummies, held at ρ₀, and their
/// axis ghosts are left out (with them a fluid at rest under gravity would be pulled towards ρ₀ at
/// the plate).
pub(super) fn density_diffusion(team: &Team, params: &Params, s: &mut Scratch) {
    let layout = s.images.layout(params, s.n_fluid);
    let dummies = s.n_fluid..s.n_fluid + s.n_wall;
    let (neighbours, kern, x, rho, volume, inv_h) =
        (&s.neighbours, &s.kern, &s.x, &s.rho, &s.volume, &s.inv_h);
    let (delta_c, h, periodic) = (params.density_diffusion * params.eos.c, params.kernel.h, params.periodic);
    team.for_each(leaves(&mut s.sums[..s.n_fluid]), |(i0, sums)| {
        for (i, sums) in (i0..).zip(sums) {
            let pairs = neighbours.of(i).iter().zip(&kern[neighbours.start[i]..]);
            let diffusion: Real = pairs
                .filter(|(j, _)| !dummies.contains(&layout.source(**j as usize).0))
                .map(|(&j, pair)| {
                    let j = j as usize;
                    // h_ij, the harmonic mean of the pair's own h with a local smoothing length.
                    let h_ij = if inv_h.is_empty() { h } else { 2.0 / (inv_h[i] + inv_h[j]) };
                    let x_ij = delta(periodic, x[i], x[j]);
                    h_ij * equations::density_diffusion(rho[i], rho[j], x_ij, volume[j], pair.grad_w)
                })
                .sum();
            sums.drho += delta_c * diffusion;
        }
    });
}

/// The pass over every target with its kernel values into `kern`, and the hoop part of continuity
/// in an axisymmetric run.
fn pass<const VISCOUS: bool, const AXISYMMETRIC: bool, const LOCAL: bool>(
    team: &Team,
    pairs: &Pairs,
    axis: Option<Axisymmetry>,
    kern: &mut [PairKernel],
    sums: &mut [PairSums],
) {
    fill_ranges(team, kern, &pairs.neighbours.start, sums, |i, out, sums| {
        *sums = kinematics_of::<VISCOUS, AXISYMMETRIC, LOCAL>(i, pairs, out);
        if let Some(axis) = axis {
            *sums = hoop_continuity(i, pairs.n_fluid, pairs, axis, *sums);
        }
    });
}

/// The hoop part of continuity: k_θθ = v_r/r and Dρ_i/Dt −= ρ_i k_θθ for a fluid particle (a
/// dummy is at rest: k_θθ = 0).
#[inline]
fn hoop_continuity(
    i: usize,
    n_fluid: usize,
    pairs: &Pairs,
    axis: Axisymmetry,
    mut sums: PairSums,
) -> PairSums {
    if i < n_fluid {
        sums.drho -= pairs.rho[i] * axis.hoop_strain_rate(pairs.x[i], pairs.v[i]);
    }
    sums
}

/// What the kinematics pass reads. The artificial viscosity (Monaghan 1992, not in the seed) is
/// Π_ij = −α c h min(v_ij·x_ij, 0) / ((r_ij² + 0.01h²) ρ̄_ij) with ρ̄_ij = (ρ_i + ρ_j)/2, and
/// Dv_i/Dt gains −Σ_j m_j Π_ij ∇_i W_ij; with α = 0 the sum is zero.
struct Pairs<'a> {
    params: &'a Params,
    mass: Real,
    n_fluid: usize,
    neighbours: &'a NeighbourList,
    x: &'a [DVec2],
    v: &'a [DVec2],
    rho: &'a [Real],
    volume: &'a [Real],
    /// Plane masses μ_j (axisymmetric runs).
    mu: &'a [Real],
    /// 1/h_j (a local smoothing length only).
    inv_h: &'a [Real],
    /// 2αch.
    two_alpha_c_h: Real,
    /// 0.01h².
    eps_h2: Real,
}

/// The kinematics pass for target i, its kernel values into `out`. Compiled also for AVX2 (chosen
/// at run time), which packs four lanes where baseline x86-64 packs two; there is no fused
/// multiply-add without `mul_add`, so both versions give the same numbers.
#[multiversion(targets("x86_64+avx2+fma"))]
fn kinematics_of<const VISCOUS: bool, const AXISYMMETRIC: bool, const LOCAL: bool>(
    i: usize,
    pairs: &Pairs,
    out: &mut [PairKernel],
) -> PairSums {
    let Pairs { params, mass, n_fluid: nf, neighbours, x, v, rho, volume, mu, inv_h, two_alpha_c_h, eps_h2 } =
        *pairs;
    let (inv_h_i, two_alpha_c) = if LOCAL { (inv_h[i], two_alpha_c_h / params.kernel.h) } else { (0.0, 0.0) };
    let (kernel, periodic) = (params.kernel, params.periodic);
    let conserving = params.axisymmetry.filter(|a| AXISYMMETRIC && a.deviator == DeviatorForm::Conserving);
    let inv_radius_i = conserving.map_or(0.0, |a| 1.0 / a.regularised_radius(x[i]));
    let (mut k, mut d_rho, mut r_min, mut viscous) = (DMat2::ZERO, 0.0, Real::INFINITY, DVec2::ZERO);
    let rho_i = rho[i];
    // The kernel values of a block of pairs are computed lane by lane over fixed-size arrays,
    // which the compiler turns into packed square roots and divisions; the sums then run in pair
    // order.
    for (block, js) in out.chunks_mut(LANES).zip(neighbours.of(i).chunks(LANES)) {
        let (mut dx, mut dy, mut rho_j) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        let mut inv_h_ij = [1.0; LANES];
        for (n, &j) in js.iter().enumerate() {
            let d = delta(periodic, x[i], x[j as usize]);
            (dx[n], dy[n]) = (d.x, d.y);
            if VISCOUS {
                rho_j[n] = rho[j as usize];
            }
            if LOCAL {
                // 1/h_ij = (1/h_i + 1/h_j)/2: h_ij the harmonic mean, the same from either side.
                inv_h_ij[n] = 0.5 * (inv_h_i + inv_h[j as usize]);
            }
        }
        let (mut r, mut w, mut f, mut q) = ([0.0; LANES], [0.0; LANES], [0.0; LANES], [0.0; LANES]);
        for n in 0..LANES {
            let r2 = dx[n] * dx[n] + dy[n] * dy[n];
            r[n] = r2.sqrt();
            if LOCAL {
                (w[n], f[n]) = kernel.w_grad_factor_at(r[n], inv_h_ij[n]);
                if VISCOUS {
                    // Π_ij with h_ij: 2αch_ij/((r² + 0.01h_ij²)ρ̄) = 2αc/h_ij / ((r²/h_ij² + 0.01)ρ̄).
                    let s = inv_h_ij[n] * inv_h_ij[n];
                    q[n] = two_alpha_c * inv_h_ij[n] / ((r2 * s + 0.01) * (rho_i + rho_j[n]));
                }
            } else {
                (w[n], f[n]) = kernel.w_grad_factor(r[n]);
                if VISCOUS {
                    q[n] = two_alpha_c_h / ((r2 + eps_h2) * (rho_i + rho_j[n])); // −Π_ij / min(v_ij·x_ij, 0)
                }
            }
        }
        for (n, (pair, &j)) in block.iter_mut().zip(js).enumerate() {
            let j = j as usize;
            let g = DVec2::new(dx[n] * f[n], dy[n] * f[n]);
            *pair = PairKernel { w: w[n], grad_w: g };
            let v_ji = v[j] - v[i];
            k += equations::velocity_gradient(v_ji, volume[j], g);
            let m_j = if AXISYMMETRIC { mu[j] } else { mass };
            d_rho += equations::continuity(m_j, v_ji, g);
            if VISCOUS {
                let pi = equations::artificial_viscosity(q[n], v_ji, DVec2::new(dx[n], dy[n]));
                // The conserving form weighs the pair by (r̃_i + r̃_j)/(2r̃_i), symmetric in the
                // rings' masses: the viscosity conserves their axial momentum.
                let pi = match conserving {
                    Some(axis) => pi * (1.0 + 0.5 * axis.conserving_weight(inv_radius_i, x[j])),
                    None => pi,
                };
                viscous += g * if AXISYMMETRIC { pi * m_j } else { pi };
            }
            if j < nf {
                r_min = r_min.min(r[n]);
            }
        }
    }
    PairSums { k, drho: d_rho, nearest: if i < nf { r_min } else { Real::INFINITY }, viscous }
}
