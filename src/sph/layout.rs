//! Where the particles of one evaluation come from: the fluid, then the dummies of each wall, then
//! the wall mirrors (§3.1), then the axis ghosts of any of those (axisymmetric runs). The mirror and
//! ghost sets are found when the neighbour lists are rebuilt and kept until the next rebuild; every
//! evaluation places them afresh from their sources ([`assemble`]), and the probes take the same
//! images ([`Layout::image`]).

use super::Real;
use super::axisymmetric::{Axisymmetry, DeviatorForm};
use super::kernel::Smoothing;
use super::neighbours::delta;
use super::params::Params;
use super::scratch::{Images, LEAF, PairSums, Scratch, leaves};
use super::state::FluidState;
use super::walls::Wall;
use crate::team::Team;
use glam::{DMat2, DVec2};

impl Images {
    /// The mirrors of every fluid particle within `reach` of a wall and the ghosts of every
    /// particle within `reach` of the axis, in a fixed order.
    pub fn find(team: &Team, params: &Params, state: &FluidState, reach: Real) -> Self {
        let mirror_of = mirror_sources(team, &params.walls, &state.x, reach);
        let ghost_of = match params.axisymmetry {
            Some(axis) => ghost_sources(team, params, state, &mirror_of, axis, reach),
            None => Vec::new(),
        };
        Self { mirror_of, ghost_of }
    }

    pub fn layout<'a>(&'a self, params: &'a Params, n_fluid: usize) -> Layout<'a> {
        Layout::new(params, n_fluid, &self.mirror_of, &self.ghost_of)
    }
}

/// A particle image beyond a wall or the axis: position, velocity, polymer stress, density and area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Image {
    pub x: DVec2,
    pub v: DVec2,
    pub tau: DMat2,
    /// The source's density (a mirror and a ghost take their source's ρ).
    pub rho: Real,
    pub volume: Real,
}

/// (fluid particle, wall) for every fluid particle within `reach` of a wall, in a fixed order.
fn mirror_sources(team: &Team, walls: &[Wall], x: &[DVec2], reach: Real) -> Vec<(usize, usize)> {
    let sources = |c: usize| {
        let run = c * LEAF..((c + 1) * LEAF).min(x.len());
        let near = |i: usize| {
            walls.iter().enumerate().filter(move |(_, w)| w.mirror_position(x[i], reach).is_some())
        };
        run.flat_map(|i| near(i).map(move |(w, _)| (i, w))).collect::<Vec<_>>()
    };
    team.map_reduce(0..x.len().div_ceil(LEAF), sources, Vec::new(), |mut all, run| {
        all.extend(run);
        all
    })
}

/// Every fluid particle, dummy and mirror within `reach` of the axis, in index order: the sources
/// of the axis ghosts.
fn ghost_sources(
    team: &Team,
    params: &Params,
    state: &FluidState,
    mirror_of: &[(usize, usize)],
    axis: Axisymmetry,
    reach: Real,
) -> Vec<usize> {
    let n = state.len() + params.n_wall() + mirror_of.len();
    let layout = Layout::new(params, state.len(), mirror_of, &[]);
    let sources = |c: usize| {
        let run = c * LEAF..((c + 1) * LEAF).min(n);
        run.filter(|&n| axis.radius(layout.motion(n, state).0) < reach).collect::<Vec<_>>()
    };
    team.map_reduce(0..n.div_ceil(LEAF), sources, Vec::new(), |mut all, run| {
        all.extend(run);
        all
    })
}

/// Where particle n of the all-particle arrays comes from.
#[derive(Clone, Copy)]
pub(super) enum Origin<'a> {
    Fluid(usize),
    /// Dummy k of a wall.
    Wall(&'a Wall, usize),
    /// The mirror of fluid particle i in a wall.
    Mirror(usize, &'a Wall),
}

/// The particles of one evaluation: fluid, wall dummies, wall mirrors, then the axis ghosts of
/// any of those (axisymmetric runs).
#[derive(Clone, Copy)]
pub(super) struct Layout<'a> {
    pub n_fluid: usize,
    walls: &'a [Wall],
    mirror_of: &'a [(usize, usize)],
    ghost_of: &'a [usize],
    first_mirror: usize,
    first_ghost: usize,
    pub axis: Option<Axisymmetry>,
    /// The walls' Navier slip length ℓ [m].
    slip: Real,
}

impl<'a> Layout<'a> {
    fn new(
        params: &'a Params,
        n_fluid: usize,
        mirror_of: &'a [(usize, usize)],
        ghost_of: &'a [usize],
    ) -> Self {
        let first_mirror = n_fluid + params.n_wall();
        Self {
            n_fluid,
            walls: &params.walls,
            mirror_of,
            ghost_of,
            first_mirror,
            first_ghost: first_mirror + mirror_of.len(),
            axis: params.axisymmetry,
            slip: params.slip_length,
        }
    }

    /// Particles in all: fluid, dummies, mirrors and ghosts.
    pub fn len(&self) -> usize {
        self.first_ghost + self.ghost_of.len()
    }

    /// The particle n reproduces, and whether it does so as its axis ghost.
    pub fn source(&self, n: usize) -> (usize, bool) {
        match n.checked_sub(self.first_ghost) {
            Some(g) => (self.ghost_of[g], true),
            None => (n, false),
        }
    }

    /// A reflected copy of a vector or tensor of the source, for a ghost.
    pub fn reflected<T>(&self, ghost: bool, value: T, reflect: impl Fn(&Axisymmetry, T) -> T) -> T {
        match (ghost, &self.axis) {
            (true, Some(axis)) => reflect(axis, value),
            _ => value,
        }
    }

    /// Where particle n comes from; for an axis ghost, its source's origin.
    pub fn origin(&self, n: usize) -> Origin<'a> {
        let n = self.source(n).0;
        if n < self.n_fluid {
            return Origin::Fluid(n);
        }
        let mut k = n - self.n_fluid;
        for wall in self.walls {
            if k < wall.particles.len() {
                return Origin::Wall(wall, k);
            }
            k -= wall.particles.len();
        }
        let (i, w) = self.mirror_of[k];
        Origin::Mirror(i, &self.walls[w])
    }

    /// Position and velocity of particle n: the fluid's, a dummy's (at rest with its wall; with slip,
    /// [`slip_dummies`] then moves it), a mirror's (§3.1: mirrored position, v_m = 2v_o − v_i
    /// without slip, [`Wall::mirror_velocity`]), or the reflection of a ghost's source.
    pub fn motion(&self, n: usize, state: &FluidState) -> (DVec2, DVec2) {
        let (x, v, _) = self.placed(n, state, 0.0);
        (x, v)
    }

    /// Position, velocity and ρ of particle n ([`Self::motion`]; ρ the fluid's, ρ₀ on the wall
    /// dummies, the source's on a mirror or a ghost), its origin found once.
    pub fn placed(&self, n: usize, state: &FluidState, rho0: Real) -> (DVec2, DVec2, Real) {
        if n < self.n_fluid {
            return (state.x[n], state.v[n], state.rho[n]);
        }
        let (source, ghost) = self.source(n);
        let (x, v, rho) = match self.origin(source) {
            Origin::Fluid(i) => (state.x[i], state.v[i], state.rho[i]),
            Origin::Wall(wall, k) => (wall.particles[k], wall.velocity, rho0),
            Origin::Mirror(i, wall) => (
                wall.reflect(state.x[i]),
                wall.mirror_velocity(self.slip, state.x[i], state.v[i]),
                state.rho[i],
            ),
        };
        (self.reflected(ghost, x, Axisymmetry::reflect), self.reflected(ghost, v, Axisymmetry::reflect), rho)
    }

    /// Plane mass μ of particle n in an axisymmetric run: M/(2πr̃) for the fluid, its source's for
    /// a mirror or a ghost (a reflection keeps ρA), ρ₀r₀² (= m) for a dummy.
    pub fn plane_mass(&self, n: usize, state: &FluidState, mass: Real, axis: &Axisymmetry) -> Real {
        match self.origin(n) {
            Origin::Fluid(i) | Origin::Mirror(i, _) => axis.plane_mass(state.ring_mass[i], state.x[i]),
            Origin::Wall(..) => mass,
        }
    }

    /// Velocity gradient k of `source` (not an axis ghost: reflect it for one) from its origin: a
    /// fluid particle's or a dummy's own pair sums; a mirror takes the reflected gradient of its
    /// source ([`Wall::mirror_gradient`]; k_m = −k_i R without slip).
    pub fn gradient_at(&self, origin: Origin, source: usize, sums: &[PairSums], state: &FluidState) -> DMat2 {
        match origin {
            Origin::Mirror(i, wall) => wall.mirror_gradient(self.slip, state.x[i], state.v[i], sums[i].k),
            _ => sums[source].k,
        }
    }

    /// The images of the fluid within `reach` of a wall or of the axis as the state has them now —
    /// wall mirrors, and the ghosts of the fluid and of those mirrors (not the dummies') — with
    /// their sources' density and area.
    pub fn images(&self, state: &FluidState, mass: Real, reach: Real) -> Vec<Image> {
        let near = |n: usize| match self.origin(n) {
            Origin::Wall(..) => None,
            Origin::Fluid(i) => Some(i),
            Origin::Mirror(i, wall) => wall.mirror_position(state.x[i], reach).map(|_| i),
        };
        let near_axis = |n: usize| self.axis.is_none_or(|a| a.radius(self.motion(n, state).0) < reach);
        let mirrors = (self.first_mirror..self.first_ghost).filter_map(|n| near(n).map(|i| (n, i)));
        let ghosts = (self.first_ghost..self.len())
            .filter_map(|n| near(self.source(n).0).map(|i| (n, i)))
            .filter(|&(n, _)| near_axis(self.source(n).0));
        mirrors
            .chain(ghosts)
            .map(|(n, i)| {
                let (x, v) = self.motion(n, state);
                let tau = self.reflected(self.source(n).1, state.tau[i], Axisymmetry::reflect_tensor);
                let mu = match &self.axis {
                    Some(axis) => axis.plane_mass(state.ring_mass[i], state.x[i]),
                    None => mass,
                };
                Image { x, v, tau, rho: state.rho[i], volume: mu / state.rho[i] }
            })
            .collect()
    }
}

/// Lays out what the kinematics pass reads of fluid, wall dummies, the current mirror set and
/// the axis ghosts: positions, velocities, ρ and the area m/ρ (axisymmetric: μ/ρ, with the plane
/// masses μ). Mirrors (§3.1) and ghosts take their source's ρ; dummies are at rest with ρ₀.
pub(super) fn assemble(team: &Team, params: &Params, mass: Real, state: &FluidState, s: &mut Scratch) {
    s.n_fluid = state.len();
    s.n_wall = params.n_wall();
    let layout = s.images.layout(params, s.n_fluid);
    let n = layout.len();
    s.x.resize(n, DVec2::ZERO);
    s.v.resize(n, DVec2::ZERO);
    s.rho.resize(n, 0.0);
    s.volume.resize(n, 0.0);
    let axis = params.axisymmetry;
    s.mu.resize(if axis.is_some() { n } else { 0 }, 0.0);
    if let Some(axis) = &axis {
        team.for_each(leaves(&mut s.mu), |(n0, mu)| {
            for (n, mu) in (n0..).zip(mu) {
                *mu = layout.plane_mass(n, state, mass, axis);
            }
        });
    }
    // The fluid as it is, then the dummies, mirrors and ghosts placed from their sources, each
    // with its area m/ρ (axisymmetric: μ/ρ), in one pass.
    let (nf, rho0, mu) = (s.n_fluid, params.eos.rho0, &s.mu);
    let runs =
        leaves(&mut s.x).zip(s.v.chunks_mut(LEAF)).zip(s.rho.chunks_mut(LEAF)).zip(s.volume.chunks_mut(LEAF));
    team.for_each(runs, |((((n0, x), v), rho), volume)| {
        for (n, (((x, v), rho), volume)) in (n0..).zip(x.iter_mut().zip(v).zip(rho).zip(volume)) {
            (*x, *v, *rho) =
                if n < nf { (state.x[n], state.v[n], state.rho[n]) } else { layout.placed(n, state, rho0) };
            *volume = if axis.is_some() { mu[n] } else { mass } / *rho;
        }
    });
    if let Some(axis) = axis {
        s.hoop_force.resize(s.n_fluid, DVec2::ZERO);
        s.p_acoustic_rho2.resize(n, 0.0);
        let conserving = axis.deviator == DeviatorForm::Conserving;
        s.conserved_rho2.resize(if conserving { n } else { 0 }, DMat2::ZERO);
    }
    s.sigma_rho2.resize(n, DMat2::ZERO);
    s.art.resize(n, DMat2::ZERO);
    s.inv_w_spacing.resize(if axis.is_some() { n } else { 0 }, 0.0);
    let local = axis.is_some() && params.smoothing == Smoothing::Local;
    s.inv_h.resize(if local { n } else { 0 }, 0.0);
    if local {
        let (inv_h0, r0, volume) = (1.0 / params.kernel.h, params.spacing, &s.volume);
        team.for_each(leaves(&mut s.inv_h), |(n0, inv_h)| {
            for (n, inv_h) in (n0..).zip(inv_h) {
                *inv_h = inv_h0 * Real::max(1.0, r0 / volume[n].sqrt());
            }
        });
    }
}

/// Navier slip (ℓ > 0): every wall dummy moves along its wall at the Shepard average, over its fluid
/// neighbours and their axis ghosts, of the velocity each implies on the wall line
/// ([`Wall::slip_velocity`]): v_w = Σ_j A_j W_wj v_s,j / Σ_j A_j W_wj with the areas A_j of the
/// kinematics pass (a dummy out of the fluid's reach stays at rest with its wall); the dummies'
/// axis ghosts follow. Reads the neighbour lists of the current positions.
pub(super) fn slip_dummies(team: &Team, params: &Params, s: &mut Scratch) {
    let layout = s.images.layout(params, s.n_fluid);
    let (neighbours, x, v, volume) = (&s.neighbours, &s.x, &s.v, &s.volume);
    let (kernel, periodic, slip) = (params.kernel, params.periodic, params.slip_length);
    let mut moved = vec![DVec2::ZERO; s.n_wall];
    team.for_each(leaves(&mut moved), |(k0, moved)| {
        for (n, moved) in (layout.n_fluid + k0..).zip(moved) {
            let Origin::Wall(wall, _) = layout.origin(n) else { continue };
            let (mut den, mut sum) = (0.0, DVec2::ZERO);
            for &j in neighbours.of(n) {
                let j = j as usize;
                if layout.source(j).0 < layout.n_fluid {
                    let weight = volume[j] * kernel.w(delta(periodic, x[n], x[j]).length());
                    den += weight;
                    sum += wall.slip_velocity(slip, x[j], v[j]) * weight;
                }
            }
            *moved = if den > 0.0 { sum / den } else { wall.velocity };
        }
    });
    let dummies = s.n_fluid..s.n_fluid + s.n_wall;
    s.v[dummies.clone()].copy_from_slice(&moved);
    if let Some(axis) = params.axisymmetry {
        let first_ghost = s.x.len() - s.images.ghost_of.len();
        for (g, &source) in s.images.ghost_of.iter().enumerate() {
            if dummies.contains(&source) {
                s.v[first_ghost + g] = axis.reflect(s.v[source]);
            }
        }
    }
}
