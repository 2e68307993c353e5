//! The solver: the state, its parameters and working memory, and the time step as a script of
//! the method's stages (kick–drift–kick with one rate evaluation per step; `state.rs` has the
//! integrator, `kinematics.rs` and `forces.rs` the passes over the pairs).

use super::guard::{Divergence, Quantity};
use super::layout::Image;
use super::params::Params;
use super::scratch::Scratch;
use super::stages::{StageTimings, Step};
use super::state::{FluidState, SavedSolver};
use super::{Real, max_abs};
use crate::team::Team;
use glam::DVec2;

/// A pair closer than this fraction of a particle's own spacing counts as paired.
pub const PAIRED: Real = 0.25;

/// Cheap health indicators of the current state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Indicators {
    /// max |ρ/ρ₀ − 1| over the fluid.
    pub density_deviation: Real,
    /// Smallest fluid–fluid pair distance / r₀ in the last neighbour list.
    pub min_pair_distance: Real,
    /// Smallest over the fluid of the nearest fluid neighbour's distance over the particle's own
    /// spacing (√(μ/ρ) round, r₀ planar; [`Scratch::local_pairing`]).
    pub min_pair_local: Real,
    /// Share of the fluid whose nearest neighbour is closer than [`PAIRED`] of its own spacing.
    pub paired_local: Real,
    /// max over the fluid of the largest |τ^{ab}| of the plane block [Pa].
    pub max_tau: Real,
    /// max over the fluid of |τ_zz| (planar) or |τ_θθ| (round), the component outside the plane [Pa].
    pub max_tau_extra: Real,
    /// max |v| over the fluid [m/s].
    pub max_speed: Real,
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
        Team::scope(|team| {
            let mut step = solver.stepper(team);
            step.rates(true, None);
            step.accelerate();
        });
        solver.min_pair = solver.scratch.nearest_pair() / solver.params.spacing;
        solver.timings = StageTimings::default();
        solver
    }

    fn stepper<'a>(&'a mut self, team: &'a Team) -> Step<'a> {
        let Self { params, mass, state, scratch, accel, timings, .. } = self;
        Step { team, params, mass: *mass, state, scratch, accel, timings }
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
        // The neighbour lists, mirror set and axis ghosts as the last rebuild made them: from the
        // fluid positions of that moment (the other fields do not enter a rebuild).
        let at_rebuild = FluidState { x: built_at, ..state.clone() };
        let mut solver = Self {
            mass,
            accel,
            state: at_rebuild,
            params,
            time,
            step,
            timings: StageTimings::default(),
            scratch: Scratch::default(),
            min_pair,
        };
        Team::scope(|team| solver.stepper(team).rebuild_images_and_neighbours());
        solver.state = state;
        solver.timings = StageTimings::default();
        solver
    }

    /// Advances one time step by kick–drift–kick:
    /// v½ = vⁿ + ½Δt aⁿ, xⁿ⁺¹ = xⁿ + Δt v½, (ρ, τ)ⁿ⁺¹ from the rates at (xⁿ⁺¹, v½), vⁿ⁺¹ = v½ + ½Δt aⁿ⁺¹.
    pub fn advance(&mut self) -> Result<(), Divergence> {
        let dt = self.params.dt;
        let (flagged, nearest) = Team::scope(|team| {
            let mut step = self.stepper(team);
            let rebuild = step.kick_drift(); // v += ½Δt a, x += Δt v
            step.rates(rebuild, Some(dt)); // S12, S9, S11 and the stresses (S13) at xⁿ⁺¹
            step.accelerate_kick_scan() // S10, v += ½Δt a, the guard
        });
        self.time += dt;
        self.step += 1;
        self.min_pair = nearest / self.params.spacing;
        self.verdict(flagged)
    }

    /// The divergence the guard found, if any: a flagged particle, or particles closer than the
    /// clustering limit.
    fn verdict(&self, flagged: Option<(usize, super::guard::Flag)>) -> Result<(), Divergence> {
        let fail = |particle, (quantity, value, limit)| {
            Err(Divergence { step: self.step, time: self.time, particle, quantity, value, limit })
        };
        if let Some((i, flag)) = flagged {
            return fail(i, flag);
        }
        let g = &self.params.guard;
        if self.min_pair < g.min_pair_distance {
            let i = self.scratch.closest_pair_particle();
            return fail(i, (Quantity::Clustering, self.min_pair, g.min_pair_distance));
        }
        Ok(())
    }

    pub fn n_fluid(&self) -> usize {
        self.state.len()
    }

    pub fn n_wall(&self) -> usize {
        self.params.n_wall()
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
    /// interpolation: wall mirrors (v_m = 2v_o − v, τ copied) and, in axisymmetric runs, the axis
    /// ghosts of the fluid and of those mirrors (v and τ reflected), each with its source's
    /// density and area.
    pub fn mirrors(&self) -> Vec<Image> {
        let reach = self.params.kernel.radius();
        self.scratch.images.layout(&self.params, self.n_fluid()).images(&self.state, self.mass, reach)
    }

    /// Health indicators of the current state.
    pub fn indicators(&self) -> Indicators {
        let rho0 = self.params.eos.rho0;
        let s = &self.state;
        let axisymmetric = self.params.axisymmetry.is_some();
        let (min_pair_local, paired_local) =
            self.scratch.local_pairing(axisymmetric, self.params.spacing, PAIRED);
        Indicators {
            density_deviation: s.rho.iter().fold(0.0, |a, r| a.max((r / rho0 - 1.0).abs())),
            min_pair_distance: self.min_pair,
            min_pair_local,
            paired_local,
            max_tau: s.tau.iter().fold(0.0, |a, t| a.max(max_abs(*t))),
            max_tau_extra: s.tau_extra.iter().fold(0.0, |a, t| a.max(t.abs())),
            max_speed: s.v.iter().fold(0.0, |a, v| a.max(v.length())),
        }
    }
}
