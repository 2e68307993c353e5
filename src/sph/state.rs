//! The evolving state of the fluid and the integrator's updates of it.
//!
//! Kick–drift–kick (velocity Verlet) with one rate evaluation per step: v += ½Δt a and x += Δt v
//! ([`FluidState::kick_drift`]); ρ and τ over Δt from the rates at the new positions
//! ([`FluidState::advance_material`]); v += ½Δt a with the new accelerations
//! ([`FluidState::kick`]). Density is advanced with the mid-step velocity between the two kicks, so
//! the acoustic pair (ρ, v) is integrated like (x, v) in Störmer–Verlet: second order and neutrally
//! stable up to the acoustic time-step limit.

use super::Real;
use super::axisymmetric::Axisymmetry;
use super::guard::Flag;
use super::neighbours::delta;
use super::params::Params;
use super::scratch::{LEAF, PairSums, leaves};
use super::walls::Wall;
use crate::team::Team;
use glam::{DMat2, DVec2};
use std::ops::{Add, Mul};

/// The evolving state: the fluid particles, and the wall dummies' polymer stress when it is
/// integrated ([`super::WallStress::Constitutive`]; empty otherwise). The polymer stress has the
/// plane block τ and one diagonal component outside the plane, τ_zz of a planar run or the hoop
/// stress τ_θθ of an axisymmetric one (`tau_extra`). Axisymmetric runs add each particle's fixed
/// ring mass (empty in planar runs).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FluidState {
    pub x: Vec<DVec2>,
    pub v: Vec<DVec2>,
    pub rho: Vec<Real>,
    pub tau: Vec<DMat2>,
    pub wall_tau: Vec<DMat2>,
    pub tau_extra: Vec<Real>,
    pub wall_tau_extra: Vec<Real>,
    /// M_i = 2π r_i ρ_i A_i [kg], fixed.
    pub ring_mass: Vec<Real>,
}

impl FluidState {
    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// The opening half of a step, one pass: v += ½Δt · a, then x += Δt · v; in an axisymmetric run
    /// a ring that drifts through the axis comes out on the other side with v_r reversed (its ghost
    /// comes in). Returns the largest distance of a particle from where it was at the last
    /// neighbour rebuild (`built_at`; ∞ when there was none), which decides the next rebuild.
    pub(super) fn kick_drift(
        &mut self,
        team: &Team,
        params: &Params,
        accel: &[DVec2],
        built_at: &[DVec2],
    ) -> Real {
        let (dt, periodic, axis) = (params.dt, params.periodic, params.axisymmetry);
        let leaves = leaves(&mut self.x).zip(self.v.chunks_mut(LEAF)).zip(accel.chunks(LEAF));
        team.map_reduce(
            leaves,
            |(((i0, x), v), a)| {
                let mut moved: Real = 0.0;
                for (i, ((x, v), a)) in (i0..).zip(x.iter_mut().zip(v).zip(a)) {
                    *v += *a * (0.5 * dt);
                    *x += *v * dt;
                    if let Some(p) = periodic {
                        *x = p.wrap_position(*x);
                    }
                    if let Some(axis) = axis
                        && axis.radius(*x) < 0.0
                    {
                        (*x, *v) = (axis.reflect(*x), axis.reflect(*v));
                    }
                    let from_build =
                        built_at.get(i).map_or(Real::INFINITY, |&x0| delta(periodic, *x, x0).length());
                    moved = moved.max(from_build);
                }
                moved
            },
            0.0,
            Real::max,
        )
    }

    /// The closing half of a step, one pass: a = Dv/Dt from `acceleration` into `accel`, v += ½Δt · a,
    /// the divergence guard's look at each particle as soon as it is kicked, and the smallest of
    /// the fluid's nearest-neighbour distances in `sums`. Returns the lowest-numbered particle the
    /// guard flags (whatever the thread count) and that distance.
    pub(super) fn accelerate_kick_scan(
        &mut self,
        team: &Team,
        params: &Params,
        accel: &mut [DVec2],
        acceleration: impl Fn(usize) -> DVec2 + Sync,
        sums: &[PairSums],
    ) -> (Option<(usize, Flag)>, Real) {
        let (half_dt, guard, rho0) = (0.5 * params.dt, &params.guard, params.eos.rho0);
        // The rheology, where the guard must watch the dumbbells' extension (FENE).
        let extensible = params.rheology.is_extensible().then_some(&params.rheology);
        let Self { x, v, rho, tau, tau_extra, .. } = self;
        let leaves = leaves(v).zip(accel.chunks_mut(LEAF)).zip(sums.chunks(LEAF));
        team.map_reduce(
            leaves,
            |(((i0, v), a), sums)| {
                let (mut flagged, mut nearest) = (None, Real::INFINITY);
                for (i, ((v, a), sums)) in (i0..).zip(v.iter_mut().zip(a).zip(sums)) {
                    *a = acceleration(i); // S10
                    *v += *a * half_dt; // the closing kick
                    flagged = flagged.or_else(|| {
                        guard.flag(x[i], *v, rho[i], (tau[i], tau_extra[i]), extensible, rho0).map(|f| (i, f))
                    });
                    nearest = nearest.min(sums.nearest);
                }
                (flagged, nearest)
            },
            (None, Real::INFINITY),
            |(f, r), (g, q)| (f.or(g), r.min(q)),
        )
    }

    /// ρ += dt · Dρ/Dt (S9) and τ over dt by the midpoint rule of S11 under the step's velocity
    /// gradient, from the pair sums of the fluid and then the wall dummies (whose τ is integrated
    /// with [`super::WallStress::Constitutive`]).
    pub(super) fn advance_material(&mut self, team: &Team, dt: Real, params: &Params, sums: &[PairSums]) {
        let (rheology, axis) = (&params.rheology, params.axisymmetry);
        let (fluid, wall) = sums.split_at(self.x.len());
        if !rheology.has_polymer() {
            // τ of a fluid without polymer stays zero: only ρ advances.
            team.for_each(self.rho.chunks_mut(LEAF).zip(fluid.chunks(LEAF)), |(rho, sums)| {
                rho.iter_mut().zip(sums).for_each(|(rho, t)| *rho += t.drho * dt);
            });
            return;
        }
        // (τ, τ_extra) together, with k_extra = k_θθ of a fluid ring (0 for a planar particle and
        // for a dummy, which is at rest); in a planar flow whose τ_zz stays zero, τ alone.
        let plane_only = axis.is_none() && rheology.plane_closed();
        let advance = |t: &PairSums, k_extra: Real, tau: &mut DMat2, extra: &mut Real| {
            if plane_only {
                *tau = midpoint(*tau, dt, |tau| rheology.plane_stress_rate(t.k, tau));
            } else {
                let rate = |s: Polymer| Polymer::from(rheology.stress_rate(t.k, k_extra, s.0, s.1));
                Polymer(*tau, *extra) = midpoint(Polymer(*tau, *extra), dt, rate);
            }
        };
        let Self { x, v, rho, tau, tau_extra, wall_tau, wall_tau_extra, .. } = self;
        let k_hoop = |i: usize| Axisymmetry::hoop_strain_rate_in(axis, x[i], v[i]);
        let fluid_leaves =
            leaves(rho).zip(tau.chunks_mut(LEAF)).zip(tau_extra.chunks_mut(LEAF)).zip(fluid.chunks(LEAF));
        team.for_each(fluid_leaves, |((((i0, rho), tau), extra), sums)| {
            for (i, (((rho, tau), extra), t)) in (i0..).zip(rho.iter_mut().zip(tau).zip(extra).zip(sums)) {
                *rho += t.drho * dt;
                advance(t, k_hoop(i), tau, extra);
            }
        });
        let wall_leaves =
            wall_tau.chunks_mut(LEAF).zip(wall_tau_extra.chunks_mut(LEAF)).zip(wall.chunks(LEAF));
        team.for_each(wall_leaves, |((wall_tau, extra), sums)| {
            for ((tau, extra), t) in wall_tau.iter_mut().zip(extra).zip(sums) {
                // A dummy out of the fluid's reach (k = 0, τ = 0) stays at τ = 0: skip it.
                if t.k != DMat2::ZERO || *tau != DMat2::ZERO || *extra != 0.0 {
                    advance(t, 0.0, tau, extra);
                    *tau = Wall::without_normal_stress(*tau);
                }
            }
        });
    }
}

/// The midpoint rule of S11 over dt: y + dt · rate(y + ½dt · rate(y)).
#[inline]
fn midpoint<S>(y: S, dt: Real, rate: impl Fn(S) -> S) -> S
where
    S: Copy + Add<Output = S> + Mul<Real, Output = S>,
{
    y + rate(y + rate(y) * (0.5 * dt)) * dt
}

/// A particle's polymer stress: the plane block and the third diagonal component, as the midpoint
/// rule steps them together.
#[derive(Clone, Copy)]
struct Polymer(DMat2, Real);

impl From<(DMat2, Real)> for Polymer {
    fn from((tau, extra): (DMat2, Real)) -> Self {
        Self(tau, extra)
    }
}

impl Add for Polymer {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self(self.0 + o.0, self.1 + o.1)
    }
}

impl Mul<Real> for Polymer {
    type Output = Self;
    fn mul(self, a: Real) -> Self {
        Self(self.0 * a, self.1 * a)
    }
}

/// A solver's evolving values, as [`super::Solver::saved`] gives them (checkpoints).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SavedSolver {
    pub state: FluidState,
    pub time: Real,
    pub step: u64,
    pub(super) accel: Vec<DVec2>,
    pub(super) min_pair: Real,
    pub(super) built_at: Vec<DVec2>,
}
