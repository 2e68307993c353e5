//! The time step: kick–drift–kick (velocity Verlet) with one rate evaluation per step.
//!
//! A step is a script of stages:
//! kick v += ½Δt a → drift x += Δt v → ghosts (mirror particles) → neighbours → kernel values →
//! kinematics: velocity gradient (S12) and continuity (S9) → ρ += Δt Dρ/Dt, τ by S11 →
//! stresses, with the wall dummies' Shepard values (S13) → momentum (S10) → kick v += ½Δt a.
//!
//! Density is advanced with the mid-step velocity between the two kicks, so the acoustic pair
//! (ρ, v) is integrated like (x, v) in Störmer–Verlet: second order and neutrally stable up to the
//! acoustic time-step limit. The stress ODE S11 is advanced by the midpoint rule under the
//! step's velocity gradient.

use super::artificial_stress::{ArtificialStress, PairFactor, PairWeight};
use super::axisymmetric::Axisymmetry;
use super::constitutive::Rheology;
use super::eos::Eos;
use super::equations;
use super::guard::{Divergence, Flag, Guard, Quantity};
use super::kernel::Quintic;
use super::neighbours::{NeighbourList, PeriodicX, delta};
use super::walls::Wall;
use super::{Real, max_abs};
use crate::team::{Team, fill_ranges};
use glam::{DMat2, DVec2};
use multiversion::multiversion;
use std::time::{Duration, Instant};

/// Particles per item of a parallel loop: about 30 items per loop on the paper drop, so the threads
/// finish within a few microseconds of each other.
const LEAF: usize = 256;

/// `data` in runs of [`LEAF`], each with the index of its first element.
fn leaves<T>(data: &mut [T]) -> impl Iterator<Item = (usize, &mut [T])> {
    data.chunks_mut(LEAF).enumerate().map(|(c, run)| (c * LEAF, run))
}

/// Everything the step needs that does not change while it runs.
#[derive(Clone, Debug)]
pub struct Params {
    /// Initial particle spacing r₀ [m].
    pub spacing: Real,
    pub kernel: Quintic,
    pub eos: Eos,
    pub rheology: Rheology,
    /// Body force per unit mass F [m/s²].
    pub body_force: DVec2,
    pub artificial_stress: ArtificialStress,
    /// Which pairs the artificial stress acts on.
    pub pair_weight: PairWeight,
    /// Monaghan's artificial viscosity α (0: none).
    pub artificial_viscosity: Real,
    pub periodic: Option<PeriodicX>,
    /// The meridian plane of an axisymmetric flow; `None` for a planar one.
    pub axisymmetry: Option<Axisymmetry>,
    pub walls: Vec<Wall>,
    /// How the wall dummies get their polymer stress.
    pub wall_stress: WallStress,
    /// Time step [s].
    pub dt: Real,
    /// Extra neighbour-search radius beyond the support 3h [m]: lists are rebuilt only when a
    /// particle has moved half of it. Results do not depend on it beyond round-off.
    pub skin: Real,
    pub guard: Guard,
}

/// Where the wall dummies' polymer stress τ_w comes from (`walls.polymer_stress` of a case file:
/// `shepard` or `constitutive`, the default).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WallStress {
    /// S13: the Shepard average of the fluid neighbours. It samples τ about 1.3 r₀ inside the
    /// fluid, a first-order error in the wall stress.
    Shepard,
    /// S11 integrated at the dummies with their own velocity gradient: a no-slip dummy is a
    /// material point of the wall (v = v_o), so Dτ/Dt there is the constitutive equation itself.
    Constitutive,
}

/// The evolving state: the fluid particles, and the wall dummies' polymer stress when it is
/// integrated ([`WallStress::Constitutive`]; empty otherwise). Axisymmetric runs add each
/// particle's hoop stress τ_θθ and its fixed ring mass (both empty in planar runs).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FluidState {
    pub x: Vec<DVec2>,
    pub v: Vec<DVec2>,
    pub rho: Vec<Real>,
    pub tau: Vec<DMat2>,
    pub wall_tau: Vec<DMat2>,
    pub tau_hoop: Vec<Real>,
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
    /// comes in). Returns the largest
    /// distance of a particle from where it was at the last neighbour rebuild (`built_at`; ∞ when
    /// there was none), which decides the next rebuild.
    fn kick_drift(&mut self, team: &Team, params: &Params, accel: &[DVec2], built_at: &[DVec2]) -> Real {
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

    /// The closing half of a step, one pass: a = Dv/Dt from `acceleration` into `accel`,
    /// v += ½Δt · a, and the guard's scan of each particle as soon as it is kicked, with the
    /// smallest of the fluid's nearest-pair distances in `sums`. Returns the lowest-numbered
    /// particle the guard flags (whatever the thread count) and that distance.
    fn accelerate_kick_scan(
        &mut self,
        team: &Team,
        params: &Params,
        accel: &mut [DVec2],
        acceleration: impl Fn(usize) -> DVec2 + Sync,
        sums: &[PairSums],
    ) -> (Option<(usize, Flag)>, Real) {
        let (half_dt, guard, rho0) = (0.5 * params.dt, &params.guard, params.eos.rho0);
        let Self { x, v, rho, tau, .. } = self;
        let leaves = leaves(v).zip(accel.chunks_mut(LEAF)).zip(sums.chunks(LEAF));
        team.map_reduce(
            leaves,
            |(((i0, v), a), sums)| {
                let (mut flagged, mut nearest) = (None, Real::INFINITY);
                for (i, ((v, a), sums)) in (i0..).zip(v.iter_mut().zip(a).zip(sums)) {
                    *a = acceleration(i);
                    *v += *a * half_dt;
                    flagged = flagged.or_else(|| guard.flag(x[i], *v, rho[i], tau[i], rho0).map(|f| (i, f)));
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
    /// with [`WallStress::Constitutive`]).
    fn advance_material(&mut self, team: &Team, dt: Real, rheology: &Rheology, sums: &[PairSums]) {
        let midpoint = |k: DMat2, tau: DMat2| {
            let half = tau + rheology.stress_rate(k, tau) * (0.5 * dt);
            tau + rheology.stress_rate(k, half) * dt
        };
        let (fluid, wall) = sums.split_at(self.x.len());
        let Self { rho, tau, tau_hoop, wall_tau, .. } = self;
        if tau_hoop.is_empty() {
            let fluid_leaves = rho.chunks_mut(LEAF).zip(tau.chunks_mut(LEAF)).zip(fluid.chunks(LEAF));
            team.for_each(fluid_leaves, |((rho, tau), sums)| {
                for ((rho, tau), t) in rho.iter_mut().zip(tau).zip(sums) {
                    *rho += t.drho * dt;
                    *tau = midpoint(t.k, *tau);
                }
            });
        } else {
            // The same midpoint rule on (τ, τ_θθ) together.
            let rate = |t: &PairSums, tau, hoop| rheology.axisymmetric_stress_rate(t.k, t.hoop, tau, hoop);
            let fluid_leaves = rho
                .chunks_mut(LEAF)
                .zip(tau.chunks_mut(LEAF))
                .zip(tau_hoop.chunks_mut(LEAF))
                .zip(fluid.chunks(LEAF));
            team.for_each(fluid_leaves, |(((rho, tau), hoop), sums)| {
                for (((rho, tau), hoop), t) in rho.iter_mut().zip(tau).zip(hoop).zip(sums) {
                    *rho += t.drho * dt;
                    let (d, dh) = rate(t, *tau, *hoop);
                    let (d, dh) = rate(t, *tau + d * (0.5 * dt), *hoop + dh * (0.5 * dt));
                    (*tau, *hoop) = (*tau + d * dt, *hoop + dh * dt);
                }
            });
        }
        team.for_each(wall_tau.chunks_mut(LEAF).zip(wall.chunks(LEAF)), |(wall_tau, sums)| {
            for (tau, t) in wall_tau.iter_mut().zip(sums) {
                // A dummy out of the fluid's reach (k = 0, τ = 0) stays at τ = 0: skip it.
                if t.k != DMat2::ZERO || *tau != DMat2::ZERO {
                    *tau = Wall::without_normal_stress(midpoint(t.k, *tau));
                }
            }
        });
    }
}

/// Cheap health indicators of the current state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Indicators {
    /// max |ρ/ρ₀ − 1| over the fluid.
    pub density_deviation: Real,
    /// Smallest fluid–fluid pair distance / r₀ in the last neighbour list.
    pub min_pair_distance: Real,
    /// max over the fluid of the largest |τ^{ab}| [Pa].
    pub max_tau: Real,
    /// max |v| over the fluid [m/s].
    pub max_speed: Real,
}

/// Wall-clock time spent in each stage, summed over the run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimings {
    pub ghosts: Duration,
    pub neighbours: Duration,
    /// Kernel values of every pair with the velocity gradient (S12) and continuity (S9).
    pub kinematics: Duration,
    /// Stresses (with the wall dummies' values, S13), then momentum (S10) in one pass with the
    /// closing kick and the divergence guard's scan of every particle.
    pub forces: Duration,
    /// The opening kick and the drift, ρ and τ (S9, S11).
    pub integrate: Duration,
}

impl StageTimings {
    pub fn stages(&self) -> [(&'static str, Duration); 5] {
        [
            ("ghosts", self.ghosts),
            ("neighbours", self.neighbours),
            ("kinematics", self.kinematics),
            ("forces", self.forces),
            ("integrate", self.integrate),
        ]
    }
}

/// Per-evaluation working memory for all particles (fluid, wall dummies, mirrors).
#[derive(Clone, Debug, Default)]
struct Scratch {
    n_fluid: usize,
    n_wall: usize,
    x: Vec<DVec2>,
    v: Vec<DVec2>,
    /// ρ and m/ρ of every particle at the start of the step (the kinematics pass reads them).
    rho: Vec<Real>,
    volume: Vec<Real>,
    /// σ/ρ² of every particle (the pair term of S10).
    sigma_rho2: Vec<DMat2>,
    art: Vec<DMat2>,
    /// 1/W(√(μ/ρ)) of every particle: the artificial stress's f at its own spacing (axisymmetric
    /// runs only; [`PairFactor::at_spacing`]).
    inv_w_spacing: Vec<Real>,
    /// For each mirror: (fluid source, wall); fixed between neighbour rebuilds.
    mirror_of: Vec<(usize, usize)>,
    /// For each axis ghost: the particle it reflects (fluid, dummy or mirror); fixed between
    /// neighbour rebuilds. Empty in planar runs.
    ghost_of: Vec<usize>,
    /// Plane mass μ of every particle (axisymmetric runs only; planar ones use the one mass).
    mu: Vec<Real>,
    /// The hoop force per unit mass of every fluid particle (axisymmetric runs only).
    hoop_force: Vec<DVec2>,
    /// p′/ρ² of every particle, p′ = p − p_b (axisymmetric runs only).
    p_acoustic_rho2: Vec<Real>,
    neighbours: NeighbourList,
    /// Fluid positions at the last neighbour rebuild.
    built_at: Vec<DVec2>,
    /// W_ij and ∇_i W_ij, aligned with the neighbour pairs.
    kern: Vec<PairKernel>,
    /// The pair sums of every fluid and wall particle.
    sums: Vec<PairSums>,
}

/// What the kinematics pass gathers for one fluid or wall particle.
#[derive(Clone, Copy, Debug, Default)]
struct PairSums {
    /// Velocity gradient (S12).
    k: DMat2,
    /// Dρ/Dt (S9); not used for wall dummies.
    drho: Real,
    /// Distance to the nearest fluid neighbour (∞ when it has none; for fluid particles only).
    nearest: Real,
    /// −Σ_j Π_ij ∇_i W_ij, the artificial viscosity's acceleration over m (see [`Pairs`]); in
    /// axisymmetric runs with the plane masses inside the sum, so the acceleration itself.
    viscous: DVec2,
    /// k_θθ = v_r/r (axisymmetric runs; zero otherwise and on the wall dummies).
    hoop: Real,
}

/// Kernel values of one pair, computed once per evaluation and used by every pass.
#[derive(Clone, Copy, Debug, Default)]
struct PairKernel {
    w: Real,
    grad_w: DVec2,
}

/// A solver's evolving values, as [`Solver::saved`] gives them (checkpoints).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SavedSolver {
    pub state: FluidState,
    pub time: Real,
    pub step: u64,
    accel: Vec<DVec2>,
    min_pair: Real,
    built_at: Vec<DVec2>,
}

/// The solver: state, parameters and scratch memory.
#[derive(Clone, Debug)]
pub struct Solver {
    pub params: Params,
    /// Mass of each fluid particle m = ρ₀ r₀² [kg/m].
    pub mass: Real,
    pub state: FluidState,
    pub time: Real,
    pub step: u64,
    pub timings: StageTimings,
    /// Acceleration of each fluid particle at the current state (S10), for the next first kick.
    accel: Vec<DVec2>,
    scratch: Scratch,
    min_pair: Real,
}

impl Solver {
    pub fn new(params: Params, state: FluidState) -> Self {
        let mass = params.eos.rho0 * params.spacing * params.spacing;
        let mut solver = Self {
            mass,
            accel: Vec::new(),
            state,
            params,
            time: 0.0,
            step: 0,
            timings: StageTimings::default(),
            scratch: Scratch::default(),
            min_pair: Real::INFINITY,
        };
        // The acceleration of the initial state, for the first kick; it also fills the neighbour
        // list, so the indicators hold from step 0.
        let Self { params, mass, state, scratch, timings, accel, .. } = &mut solver;
        Team::scope(|team| {
            locate(team, params, *mass, state, scratch, timings, true);
            kinematics(team, params, *mass, scratch, timings);
            stresses(team, params, *mass, state, scratch);
            accel.resize(state.len(), DVec2::ZERO);
            let acceleration = acceleration(params, *mass, scratch);
            team.for_each(leaves(accel), |(i0, a)| {
                (i0..).zip(a).for_each(|(i, a)| *a = acceleration(i));
            });
        });
        let nearest = scratch.sums[..scratch.n_fluid].iter().fold(Real::INFINITY, |r, t| r.min(t.nearest));
        solver.min_pair = nearest / solver.params.spacing;
        solver.timings = StageTimings::default();
        solver
    }

    /// What a later run needs to continue this one bit for bit: the state, the clock, the
    /// acceleration of the next first kick, and the positions of the last neighbour rebuild (the
    /// lists, mirrors and ghosts are rebuilt from them exactly as they were).
    pub fn saved(&self) -> SavedSolver {
        SavedSolver {
            state: self.state.clone(),
            time: self.time,
            step: self.step,
            accel: self.accel.clone(),
            min_pair: self.min_pair,
            built_at: self.scratch.built_at.clone(),
        }
    }

    /// Continues a run from [`Solver::saved`] with the parameters of the same case.
    pub fn resume(params: Params, saved: SavedSolver) -> Self {
        let mass = params.eos.rho0 * params.spacing * params.spacing;
        let SavedSolver { state, time, step, accel, min_pair, built_at } = saved;
        let mut solver = Self {
            mass,
            accel,
            state,
            params,
            time,
            step,
            timings: StageTimings::default(),
            scratch: Scratch::default(),
            min_pair,
        };
        // The neighbour lists, mirror set and axis ghosts as the last rebuild made them: from the
        // fluid positions of that moment (the other fields do not enter a rebuild).
        let at_rebuild = FluidState { x: built_at, ..solver.state.clone() };
        let Self { params, mass, scratch, timings, .. } = &mut solver;
        Team::scope(|team| locate(team, params, *mass, &at_rebuild, scratch, timings, true));
        solver.timings = StageTimings::default();
        solver
    }

    pub fn n_fluid(&self) -> usize {
        self.state.len()
    }

    pub fn n_wall(&self) -> usize {
        self.params.walls.iter().map(|w| w.particles.len()).sum()
    }

    /// Pressure of fluid particle i.
    pub fn pressure(&self, i: usize) -> Real {
        self.params.eos.pressure(self.state.rho[i])
    }

    /// Mean number of neighbours (within 3h) of a fluid particle in the last evaluation.
    pub fn mean_neighbours(&self) -> Real {
        let s = &self.scratch;
        let n: usize = (0..s.n_fluid)
            .map(|i| {
                let base = s.neighbours.start[i];
                (0..s.neighbours.of(i).len()).filter(|&k| s.kern[base + k].w > 0.0).count()
            })
            .sum();
        n as Real / s.n_fluid.max(1) as Real
    }

    /// Total fluid mass: [kg/m] planar, [kg] axisymmetric (the sum of the ring masses).
    pub fn total_mass(&self) -> Real {
        match self.params.axisymmetry {
            None => self.mass * self.n_fluid() as Real,
            Some(_) => self.state.ring_mass.iter().sum(),
        }
    }

    /// Mass of fluid particle i: [kg/m] planar, its ring mass [kg] axisymmetric.
    pub fn particle_mass(&self, i: usize) -> Real {
        match self.params.axisymmetry {
            None => self.mass,
            Some(_) => self.state.ring_mass[i],
        }
    }

    /// Area of fluid particle i in the plane of the run, m/ρ (axisymmetric: μ/ρ with the plane
    /// mass μ = M/(2πr̃)) [m²].
    pub fn volume(&self, i: usize) -> Real {
        let s = &self.state;
        match self.params.axisymmetry {
            None => self.mass / s.rho[i],
            Some(axis) => axis.plane_mass(s.ring_mass[i], s.x[i]) / s.rho[i],
        }
    }

    /// The images of the fluid within the kernel's reach of a wall or of the axis, for
    /// interpolation: wall mirrors (v_m = 2v_o − v, τ copied, with the volume m/ρ₀) and, in
    /// axisymmetric runs, the axis ghosts of the fluid and of those mirrors (v and τ reflected).
    pub fn mirrors(&self) -> Vec<Image> {
        let s = &self.state;
        let reach = self.params.kernel.radius();
        let sources = Team::scope(|team| mirror_sources(team, &self.params.walls, &s.x, reach));
        let mut images: Vec<Image> = sources
            .into_iter()
            .map(|(i, w)| {
                let wall = &self.params.walls[w];
                let volume = match self.params.axisymmetry {
                    None => self.mass / s.rho[i],
                    Some(_) => self.volume(i),
                };
                let (x, v) = (wall.reflect(s.x[i]), wall.mirror_velocity(s.v[i]));
                Image { x, v, tau: s.tau[i], rho: s.rho[i], volume }
            })
            .collect();
        if let Some(axis) = self.params.axisymmetry {
            let fluid = (0..s.len()).map(|i| Image {
                x: s.x[i],
                v: s.v[i],
                tau: s.tau[i],
                rho: s.rho[i],
                volume: self.volume(i),
            });
            let near: Vec<Image> =
                fluid.chain(images.iter().copied()).filter(|m| axis.radius(m.x) < reach).collect();
            images.extend(near.into_iter().map(|m| Image {
                x: axis.reflect(m.x),
                v: axis.reflect(m.v),
                tau: axis.reflect_tensor(m.tau),
                rho: m.rho,
                volume: m.volume,
            }));
        }
        images
    }

    /// Advances one time step by kick–drift–kick:
    /// v½ = vⁿ + ½Δt aⁿ, xⁿ⁺¹ = xⁿ + Δt v½, (ρ, τ)ⁿ⁺¹ from the rates at (xⁿ⁺¹, v½), vⁿ⁺¹ = v½ + ½Δt aⁿ⁺¹.
    pub fn advance(&mut self) -> Result<(), Divergence> {
        let dt = self.params.dt;
        let Self { params, mass, state, scratch, timings, accel, min_pair, .. } = self;
        let flagged = Team::scope(|team| {
            let t0 = Instant::now();
            let moved = state.kick_drift(team, params, accel, &scratch.built_at);
            timings.integrate += t0.elapsed();
            let rebuild = moved >= 0.5 * params.skin;
            locate(team, params, *mass, state, scratch, timings, rebuild);
            kinematics(team, params, *mass, scratch, timings);
            let t0 = Instant::now();
            state.advance_material(team, dt, &params.rheology, &scratch.sums);
            timings.integrate += t0.elapsed();
            let t0 = Instant::now();
            stresses(team, params, *mass, state, scratch);
            let acceleration = acceleration(params, *mass, scratch);
            let nearest = &scratch.sums[..scratch.n_fluid];
            let (flagged, nearest) = state.accelerate_kick_scan(team, params, accel, acceleration, nearest);
            *min_pair = nearest / params.spacing;
            timings.forces += t0.elapsed();
            flagged
        });
        self.time += dt;
        self.step += 1;
        let fail = |particle, (quantity, value, limit)| {
            Err(Divergence { step: self.step, time: self.time, particle, quantity, value, limit })
        };
        if let Some((i, flag)) = flagged {
            return fail(i, flag);
        }
        let g = &self.params.guard;
        if self.min_pair < g.min_pair_distance {
            let i = closest_pair_particle(&self.scratch);
            return fail(i, (Quantity::Clustering, self.min_pair, g.min_pair_distance));
        }
        Ok(())
    }

    /// Health indicators of the current state.
    pub fn indicators(&self) -> Indicators {
        let rho0 = self.params.eos.rho0;
        let s = &self.state;
        Indicators {
            density_deviation: s.rho.iter().fold(0.0, |a, r| a.max((r / rho0 - 1.0).abs())),
            min_pair_distance: self.min_pair,
            max_tau: s.tau.iter().fold(0.0, |a, t| a.max(max_abs(*t))),
            max_speed: s.v.iter().fold(0.0, |a, v| a.max(v.length())),
        }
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

fn closest_pair_particle(s: &Scratch) -> usize {
    let nearest = |i: usize| s.sums[i].nearest;
    (0..s.n_fluid).fold(0, |best, i| if nearest(i) < nearest(best) { i } else { best })
}

/// Places fluid, wall dummies and mirrors at the state's positions and velocities; `rebuild` renews
/// the mirror set and the neighbour lists (radius 3h + skin).
fn locate(
    team: &Team,
    params: &Params,
    mass: Real,
    state: &FluidState,
    s: &mut Scratch,
    timings: &mut StageTimings,
    rebuild: bool,
) {
    let t0 = Instant::now();
    let reach = params.kernel.radius() + params.skin;
    if rebuild {
        s.mirror_of = mirror_sources(team, &params.walls, &state.x, reach);
        s.ghost_of = match params.axisymmetry {
            Some(axis) => ghost_sources(team, params, state, &s.mirror_of, axis, reach),
            None => Vec::new(),
        };
    }
    assemble_motion(team, params, mass, state, s);
    let t1 = Instant::now();
    if rebuild {
        let walls = s.n_fluid..s.n_fluid + s.n_wall;
        s.neighbours.build(team, &s.x, walls.end, reach, params.periodic, walls);
        s.built_at.clone_from(&state.x);
    }
    let t2 = Instant::now();
    timings.ghosts += t1 - t0;
    timings.neighbours += t2 - t1;
}

/// Where particle n of the all-particle arrays comes from: the fluid first, then the dummies of
/// each wall, then the mirrors of the current set.
#[derive(Clone, Copy)]
enum Origin<'a> {
    Fluid(usize),
    /// Dummy k of a wall.
    Wall(&'a Wall, usize),
    /// The mirror of fluid particle i in a wall.
    Mirror(usize, &'a Wall),
}

/// The particles of one evaluation: fluid, wall dummies, wall mirrors, then the axis ghosts of
/// any of those (axisymmetric runs).
#[derive(Clone, Copy)]
struct Layout<'a> {
    n_fluid: usize,
    walls: &'a [Wall],
    mirror_of: &'a [(usize, usize)],
    ghost_of: &'a [usize],
    first_ghost: usize,
    axis: Option<Axisymmetry>,
}

impl<'a> Layout<'a> {
    /// The particle n reproduces, and whether it does so as its axis ghost.
    fn source(&self, n: usize) -> (usize, bool) {
        match n.checked_sub(self.first_ghost) {
            Some(g) => (self.ghost_of[g], true),
            None => (n, false),
        }
    }

    /// A reflected copy of a vector or tensor of the source, for a ghost.
    fn reflected<T>(&self, ghost: bool, value: T, reflect: impl Fn(&Axisymmetry, T) -> T) -> T {
        match (ghost, &self.axis) {
            (true, Some(axis)) => reflect(axis, value),
            _ => value,
        }
    }

    /// Where particle n comes from; for an axis ghost, its source's origin.
    fn origin(&self, n: usize) -> Origin<'a> {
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

    fn new(
        params: &'a Params,
        n_fluid: usize,
        mirror_of: &'a [(usize, usize)],
        ghost_of: &'a [usize],
    ) -> Self {
        let n_wall: usize = params.walls.iter().map(|w| w.particles.len()).sum();
        Self {
            n_fluid,
            walls: &params.walls,
            mirror_of,
            ghost_of,
            first_ghost: n_fluid + n_wall + mirror_of.len(),
            axis: params.axisymmetry,
        }
    }

    /// Position and velocity of particle n: the fluid's, a dummy's (at rest with its wall), a
    /// mirror's (§3.1: mirrored position, v_m = 2v_o − v_i), or the reflection of a ghost's source.
    fn motion(&self, n: usize, state: &FluidState) -> (DVec2, DVec2) {
        let (x, v) = match self.origin(n) {
            Origin::Fluid(i) => (state.x[i], state.v[i]),
            Origin::Wall(wall, k) => (wall.particles[k], wall.velocity),
            Origin::Mirror(i, wall) => (wall.reflect(state.x[i]), wall.mirror_velocity(state.v[i])),
        };
        let ghost = self.source(n).1;
        (self.reflected(ghost, x, Axisymmetry::reflect), self.reflected(ghost, v, Axisymmetry::reflect))
    }

    /// Plane mass μ of particle n in an axisymmetric run: M/(2πr̃) for the fluid, its source's for
    /// a mirror or a ghost (a reflection keeps ρA), ρ₀r₀² (= m) for a dummy.
    fn plane_mass(&self, n: usize, state: &FluidState, mass: Real, axis: &Axisymmetry) -> Real {
        match self.origin(n) {
            Origin::Fluid(i) | Origin::Mirror(i, _) => axis.plane_mass(state.ring_mass[i], state.x[i]),
            Origin::Wall(..) => mass,
        }
    }

    /// ρ of particle n: the fluid's, ρ₀ on the wall dummies, the source's on a mirror.
    fn density(&self, n: usize, state: &FluidState, rho0: Real) -> Real {
        match self.origin(n) {
            Origin::Fluid(i) | Origin::Mirror(i, _) => state.rho[i],
            Origin::Wall(..) => rho0,
        }
    }

    /// Velocity gradient k of particle n from the pair sums of the fluid and the dummies; a mirror
    /// takes the reflected gradient of its source, k_m = −k_i R, and an axis ghost R k R.
    fn velocity_gradient(&self, n: usize, sums: &[PairSums]) -> DMat2 {
        let (source, ghost) = self.source(n);
        let k = match self.origin(source) {
            Origin::Mirror(i, _) => Wall::mirror_gradient(sums[i].k),
            _ => sums[source].k,
        };
        self.reflected(ghost, k, Axisymmetry::reflect_tensor)
    }
}

/// Lays out what the kinematics pass reads of fluid, wall dummies, the current mirror set and
/// the axis ghosts: positions, velocities, ρ and the area m/ρ (axisymmetric: μ/ρ, with the plane
/// masses μ). Mirrors (§3.1) and ghosts take their source's ρ; dummies are at rest with ρ₀.
fn assemble_motion(team: &Team, params: &Params, mass: Real, state: &FluidState, s: &mut Scratch) {
    s.n_fluid = state.len();
    s.n_wall = params.walls.iter().map(|w| w.particles.len()).sum();
    let n = s.n_fluid + s.n_wall + s.mirror_of.len() + s.ghost_of.len();
    s.x.resize(n, DVec2::ZERO);
    s.v.resize(n, DVec2::ZERO);
    s.rho.resize(n, 0.0);
    s.volume.resize(n, 0.0);
    let axis = params.axisymmetry;
    s.mu.resize(if axis.is_some() { n } else { 0 }, 0.0);
    let layout = Layout::new(params, s.n_fluid, &s.mirror_of, &s.ghost_of);
    if let Some(axis) = &axis {
        team.for_each(leaves(&mut s.mu), |(n0, mu)| {
            for (n, mu) in (n0..).zip(mu) {
                *mu = layout.plane_mass(n, state, mass, axis);
            }
        });
    }
    let mu = &s.mu;
    let runs =
        leaves(&mut s.x).zip(s.v.chunks_mut(LEAF)).zip(s.rho.chunks_mut(LEAF)).zip(s.volume.chunks_mut(LEAF));
    team.for_each(runs, |((((n0, x), v), rho), volume)| {
        for (n, (((x, v), rho), volume)) in (n0..).zip(x.iter_mut().zip(v).zip(rho).zip(volume)) {
            (*x, *v) = layout.motion(n, state);
            *rho = layout.density(n, state, params.eos.rho0);
            *volume = if axis.is_some() { mu[n] } else { mass } / *rho;
        }
    });
    if axis.is_some() {
        s.hoop_force.resize(s.n_fluid, DVec2::ZERO);
        s.p_acoustic_rho2.resize(n, 0.0);
    }
    s.sigma_rho2.resize(n, DMat2::ZERO);
    s.art.resize(n, DMat2::ZERO);
    s.inv_w_spacing.resize(if axis.is_some() { n } else { 0 }, 0.0);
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
    let n_wall: usize = params.walls.iter().map(|w| w.particles.len()).sum();
    let n = state.len() + n_wall + mirror_of.len();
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

/// A placeholder for the planar momentum pass, which reads no axis.
const PLANAR: Axisymmetry = Axisymmetry { radial: DVec2::X, min_radius: 1.0 };

/// Pairs per block of the kinematics pass.
const LANES: usize = 8;

/// One pass over the pairs of every fluid and wall particle: the kernel values W_ij, ∇_i W_ij
/// (kept for the later passes), the velocity gradient, the fluid's Dρ/Dt and the artificial
/// viscosity's pair sum:
/// S12: k_i = Σ_j (m_j/ρ_j)(v_j − v_i) ⊗ ∇_i W_ij;  S9: Dρ_i/Dt = Σ_j m_j v_ij · ∇_i W_ij.
/// Axisymmetric runs take the plane masses μ_j for m_j and add the hoop part −ρ_i v_r/r to S9.
fn kinematics(team: &Team, params: &Params, mass: Real, s: &mut Scratch, timings: &mut StageTimings) {
    let t0 = Instant::now();
    let (neighbours, x, v, rho, volume, mu) = (&s.neighbours, &s.x, &s.v, &s.rho, &s.volume, &s.mu);
    let h = params.kernel.h;
    let (two_alpha_c_h, eps_h2) = (2.0 * params.artificial_viscosity * params.eos.c * h, 0.01 * h * h);
    let n_fluid = s.n_fluid;
    let pairs = Pairs { params, mass, n_fluid, neighbours, x, v, rho, volume, mu, two_alpha_c_h, eps_h2 };
    let viscous = two_alpha_c_h > 0.0;
    s.kern.resize(neighbours.pairs.len(), PairKernel::default());
    s.sums.resize(neighbours.n_targets(), PairSums::default());
    fill_ranges(team, &mut s.kern, &neighbours.start, &mut s.sums, |i, out, sums| {
        *sums = match (viscous, params.axisymmetry) {
            (true, None) => kinematics_of::<true, false>(i, &pairs, out),
            (false, None) => kinematics_of::<false, false>(i, &pairs, out),
            (true, Some(axis)) => {
                hoop_continuity(i, n_fluid, &pairs, axis, kinematics_of::<true, true>(i, &pairs, out))
            }
            (false, Some(axis)) => {
                hoop_continuity(i, n_fluid, &pairs, axis, kinematics_of::<false, true>(i, &pairs, out))
            }
        };
    });
    timings.kinematics += t0.elapsed();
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
        sums.hoop = axis.hoop_strain_rate(pairs.x[i], pairs.v[i]);
        sums.drho -= pairs.rho[i] * sums.hoop;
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
    /// 2αch.
    two_alpha_c_h: Real,
    /// 0.01h².
    eps_h2: Real,
}

/// The kinematics pass for target i, its kernel values into `out`. Compiled also for AVX2 (chosen
/// at run time), which packs four lanes where baseline x86-64 packs two; there is no fused
/// multiply-add without `mul_add`, so both versions give the same numbers.
#[multiversion(targets("x86_64+avx2+fma"))]
fn kinematics_of<const VISCOUS: bool, const AXISYMMETRIC: bool>(
    i: usize,
    pairs: &Pairs,
    out: &mut [PairKernel],
) -> PairSums {
    let Pairs { params, mass, n_fluid: nf, neighbours, x, v, rho, volume, mu, two_alpha_c_h, eps_h2 } =
        *pairs;
    let (kernel, periodic) = (params.kernel, params.periodic);
    let (mut k, mut d_rho, mut r_min, mut viscous) = (DMat2::ZERO, 0.0, Real::INFINITY, DVec2::ZERO);
    let rho_i = rho[i];
    // The kernel values of a block of pairs are computed lane by lane over fixed-size arrays,
    // which the compiler turns into packed square roots and divisions; the sums then run in pair
    // order.
    for (block, js) in out.chunks_mut(LANES).zip(neighbours.of(i).chunks(LANES)) {
        let (mut dx, mut dy, mut rho_j) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        for (n, &j) in js.iter().enumerate() {
            let d = delta(periodic, x[i], x[j as usize]);
            (dx[n], dy[n]) = (d.x, d.y);
            if VISCOUS {
                rho_j[n] = rho[j as usize];
            }
        }
        let (mut r, mut w, mut f, mut q) = ([0.0; LANES], [0.0; LANES], [0.0; LANES], [0.0; LANES]);
        for n in 0..LANES {
            let r2 = dx[n] * dx[n] + dy[n] * dy[n];
            r[n] = r2.sqrt();
            (w[n], f[n]) = kernel.w_grad_factor(r[n]);
            if VISCOUS {
                q[n] = two_alpha_c_h / ((r2 + eps_h2) * (rho_i + rho_j[n])); // −Π_ij / min(v_ij·x_ij, 0)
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
                viscous += g * if AXISYMMETRIC { pi * m_j } else { pi };
            }
            if j < nf {
                r_min = r_min.min(r[n]);
            }
        }
    }
    PairSums { k, drho: d_rho, nearest: if i < nf { r_min } else { Real::INFINITY }, viscous, hoop: 0.0 }
}

/// σ = −p I + η_s γ̇ + τ (S3, S5) and the artificial stress tensor of every particle, from ρ and τ
/// after they have advanced: the fluid's, the source's on a mirror, and on a wall dummy ρ₀ with p
/// (and, with [`WallStress::Shepard`], τ) as Shepard averages over its fluid neighbours (S13):
/// A_w = Σ_j (m_j/ρ_j) A_j W_wj / Σ_j (m_j/ρ_j) W_wj, the wall-normal normal stress zero.
/// Axisymmetric runs: the Shepard averages also take the axis ghosts of the fluid, with their
/// areas and reflected τ, and every fluid particle gets its hoop force.
fn stresses(team: &Team, params: &Params, mass: Real, state: &FluidState, s: &mut Scratch) {
    let (eta_s, eos) = (params.rheology.eta_s, params.eos);
    let art = params.artificial_stress;
    let layout = Layout::new(params, s.n_fluid, &s.mirror_of, &s.ghost_of);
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
    // (σ/ρ², R, p′/ρ²) of particle n.
    let stress = |n: usize| {
        let rho = layout.density(n, state, eos.rho0);
        let (source, ghost) = layout.source(n);
        let (p, tau) = match layout.origin(source) {
            Origin::Fluid(i) | Origin::Mirror(i, _) => (eos.pressure(rho), state.tau[i]),
            Origin::Wall(..) => wall_values(source, source - layout.n_fluid),
        };
        let tau = layout.reflected(ghost, tau, Axisymmetry::reflect_tensor);
        let k = layout.velocity_gradient(n, sums);
        let sigma = DMat2::IDENTITY * -p + (k + k.transpose()) * eta_s + tau;
        if sigma == DMat2::ZERO {
            // A dummy out of the fluid's reach (p = p_b = 0, k = 0, τ = 0).
            return (DMat2::ZERO, DMat2::ZERO, 0.0);
        }
        let inv_rho2 = 1.0 / (rho * rho);
        (sigma * inv_rho2, art.tensor(sigma, p, rho), (p - eos.p_b) * inv_rho2)
    };
    let runs = leaves(&mut s.sigma_rho2).zip(s.art.chunks_mut(LEAF));
    if params.axisymmetry.is_some() {
        team.for_each(runs.zip(s.p_acoustic_rho2.chunks_mut(LEAF)), |(((n0, sigma_rho2), r), q)| {
            for (n, ((sigma_rho2, r), q)) in (n0..).zip(sigma_rho2.iter_mut().zip(r).zip(q)) {
                (*sigma_rho2, *r, *q) = stress(n);
            }
        });
    } else {
        team.for_each(runs, |((n0, sigma_rho2), r)| {
            for (n, (sigma_rho2, r)) in (n0..).zip(sigma_rho2.iter_mut().zip(r)) {
                (*sigma_rho2, *r, _) = stress(n);
            }
        });
    }
    if let Some(axis) = params.axisymmetry {
        let volume = &s.volume;
        team.for_each(leaves(&mut s.inv_w_spacing), |(n0, inv_w)| {
            for (n, inv_w) in (n0..).zip(inv_w) {
                *inv_w = 1.0 / params.kernel.w(volume[n].sqrt());
            }
        });
        team.for_each(leaves(&mut s.hoop_force), |(i0, force)| {
            for (i, force) in (i0..).zip(force) {
                *force = hoop_force(&axis, params, state, &sums[i], i);
            }
        });
    }
}

/// The hoop force per unit mass of fluid particle i (see [`super::axisymmetric`]).
#[inline]
fn hoop_force(axis: &Axisymmetry, params: &Params, state: &FluidState, sums: &PairSums, i: usize) -> DVec2 {
    let (rho, eta_s) = (state.rho[i], params.rheology.eta_s);
    let deviator = (sums.k + sums.k.transpose()) * eta_s + state.tau[i];
    let hoop_deviator = 2.0 * eta_s * sums.hoop + state.tau_hoop[i];
    let p_acoustic = params.eos.pressure(rho) - params.eos.p_b;
    axis.hoop_acceleration(state.x[i], rho, deviator, hoop_deviator, p_acoustic)
}

/// S10: Dv_i/Dt = Σ_j m_j (σ_i/ρ_i² + σ_j/ρ_j² + (R_i + R_j) F_ij) · ∇_i W_ij + F of fluid particle
/// i, with the artificial viscosity's sum from the kinematics pass.
fn acceleration<'a>(params: &'a Params, mass: Real, s: &'a Scratch) -> impl Fn(usize) -> DVec2 + Sync + 'a {
    let art = &params.artificial_stress;
    let pair_factor = art
        .is_active()
        .then(|| PairFactor::new(params.pair_weight, params.kernel.w(params.spacing), art.coefficient()));
    move |i| match params.axisymmetry {
        Some(axis) => {
            momentum_of::<true>(i, s, pair_factor, axis)
                + s.sums[i].viscous
                + s.hoop_force[i]
                + params.body_force
        }
        None => {
            (momentum_of::<false>(i, s, pair_factor, PLANAR) + s.sums[i].viscous) * mass + params.body_force
        }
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
    axis: Axisymmetry,
) -> DVec2 {
    let (neighbours, kern, sigma_rho2, art) = (&s.neighbours, &s.kern, &s.sigma_rho2, &s.art);
    let base = neighbours.start[i];
    let mut acc = DVec2::ZERO;
    for (n, &j) in neighbours.of(i).iter().enumerate() {
        let (j, PairKernel { w, grad_w: g }) = (j as usize, kern[base + n]);
        let mut m_ij = sigma_rho2[i] + sigma_rho2[j];
        if AXISYMMETRIC {
            m_ij -= DMat2::IDENTITY * ((axis.pair_weight(s.x[i], s.x[j]) - 1.0) * s.p_acoustic_rho2[j]);
        }
        if let Some(factor) = pair_factor {
            let f = if AXISYMMETRIC {
                factor.at_spacing(w, s.inv_w_spacing[i], s.inv_w_spacing[j])
            } else {
                factor.of(w)
            };
            m_ij += (art[i] + art[j]) * f;
        }
        acc += if AXISYMMETRIC { (m_ij * g) * s.mu[j] } else { m_ij * g };
    }
    acc
}
