//! The stages of a step and the time spent in each. The step is written as a script of stage
//! calls on [`Step`], which times every call by the stage it belongs to: the physics knows
//! nothing of clocks.

use super::Real;
use super::axisymmetric::HoopContinuity;
use super::forces;
use super::guard::Flag;
use super::kinematics;
use super::layout;
use super::params::Params;
use super::scratch::{Images, Scratch, leaves};
use super::state::FluidState;
use crate::team::Team;
use glam::DVec2;
use std::time::{Duration, Instant};

/// A stage of the step, as the timings report it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Finding and placing the wall mirrors and axis ghosts.
    Ghosts,
    /// Rebuilding the neighbour lists.
    Neighbours,
    /// Kernel values of every pair with the velocity gradient (S12) and continuity (S9), with the
    /// density diffusion where a case has one.
    Kinematics,
    /// Stresses (with the wall dummies' values, S13), then momentum (S10) in one pass with the
    /// closing kick and the divergence guard's look at every particle.
    Forces,
    /// The opening kick and the drift, ρ and τ (S9, S11).
    Integrate,
}

impl Stage {
    pub const ALL: [Stage; 5] =
        [Stage::Ghosts, Stage::Neighbours, Stage::Kinematics, Stage::Forces, Stage::Integrate];

    pub fn name(self) -> &'static str {
        match self {
            Stage::Ghosts => "ghosts",
            Stage::Neighbours => "neighbours",
            Stage::Kinematics => "kinematics",
            Stage::Forces => "forces",
            Stage::Integrate => "integrate",
        }
    }
}

/// Wall-clock time spent in each stage, summed over the run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimings([Duration; 5]);

impl StageTimings {
    pub fn of(&self, stage: Stage) -> Duration {
        self.0[stage as usize]
    }

    /// (name, time) of every stage, in the order of the step.
    pub fn stages(&self) -> [(&'static str, Duration); 5] {
        Stage::ALL.map(|s| (s.name(), self.of(s)))
    }
}

/// One step's view of the solver: each method is a stage of the method, timed as such.
pub(super) struct Step<'a> {
    pub team: &'a Team,
    pub params: &'a Params,
    /// Mass of each planar fluid particle m = ρ₀ r₀² (and of a wall dummy).
    pub mass: Real,
    pub state: &'a mut FluidState,
    pub scratch: &'a mut Scratch,
    /// The acceleration of every fluid particle, for the next kick.
    pub accel: &'a mut Vec<DVec2>,
    pub timings: &'a mut StageTimings,
}

impl Step<'_> {
    fn timed<R>(&mut self, stage: Stage, f: impl FnOnce(&mut Self) -> R) -> R {
        let start = Instant::now();
        let result = f(self);
        self.timings.0[stage as usize] += start.elapsed();
        result
    }

    /// v += ½Δt a, x += Δt v; whether the neighbour lists are due for a rebuild.
    pub fn kick_drift(&mut self) -> bool {
        let moved = self
            .timed(Stage::Integrate, |s| s.state.kick_drift(s.team, s.params, s.accel, &s.scratch.built_at));
        moved >= 0.5 * self.params.skin
    }

    /// The rates at the current positions: images and neighbours (renewed when `rebuild`), the
    /// wall dummies' slip velocity (Navier slip only), kinematics, then — with a time step — ρ and
    /// τ advanced over it, then the stresses.
    pub fn rates(&mut self, rebuild: bool, material_dt: Option<Real>) {
        self.place_images(rebuild);
        if rebuild {
            self.rebuild_neighbours();
        }
        if self.params.slip_length > 0.0 {
            self.timed(Stage::Ghosts, |s| layout::slip_dummies(s.team, s.params, s.scratch));
        }
        self.timed(Stage::Kinematics, |s| kinematics::kinematics(s.team, s.params, s.mass, s.scratch));
        if let Some(axis) =
            self.params.axisymmetry.filter(|_| self.params.hoop_continuity == HoopContinuity::Kernel)
        {
            self.timed(Stage::Kinematics, |s| {
                kinematics::kernel_hoop_continuity(s.team, s.params, axis, s.scratch)
            });
        }
        if self.params.density_diffusion > 0.0 {
            self.timed(Stage::Kinematics, |s| kinematics::density_diffusion(s.team, s.params, s.scratch));
        }
        if let Some(dt) = material_dt {
            self.timed(Stage::Integrate, |s| s.state.advance_material(s.team, dt, s.params, &s.scratch.sums));
        }
        self.timed(Stage::Forces, |s| forces::stresses(s.team, s.params, s.mass, s.state, s.scratch));
    }

    /// The accelerations of the current state (S10), without a kick: those of the initial state.
    pub fn accelerate(&mut self) {
        self.timed(Stage::Forces, |s| {
            let acceleration = forces::acceleration(s.params, s.mass, s.scratch);
            s.accel.resize(s.state.len(), DVec2::ZERO);
            s.team.for_each(leaves(s.accel), |(i0, a)| {
                (i0..).zip(a).for_each(|(i, a)| *a = acceleration(i));
            });
        });
    }

    /// The closing kick with the new accelerations (S10), v += ½Δt a, the divergence guard's look
    /// at every particle and the nearest pair [m], in one pass over the fluid.
    pub fn accelerate_kick_scan(&mut self) -> (Option<(usize, Flag)>, Real) {
        self.timed(Stage::Forces, |s| {
            let acceleration = forces::acceleration(s.params, s.mass, s.scratch);
            let fluid = &s.scratch.sums[..s.scratch.n_fluid];
            s.state.accelerate_kick_scan(s.team, s.params, s.accel, acceleration, fluid)
        })
    }

    /// The mirror and ghost sets (renewed when `rebuild`: radius 3h + skin) placed at their
    /// sources' current positions.
    fn place_images(&mut self, rebuild: bool) {
        self.timed(Stage::Ghosts, |s| {
            if rebuild {
                let reach = s.params.kernel.radius() + s.params.skin;
                s.scratch.images = Images::find(s.team, s.params, s.state, reach);
            }
            layout::assemble(s.team, s.params, s.mass, s.state, s.scratch);
        });
    }

    /// The images and neighbour lists of the state's positions (a resumed run: those of its
    /// last rebuild).
    pub fn rebuild_images_and_neighbours(&mut self) {
        self.place_images(true);
        self.rebuild_neighbours();
    }

    fn rebuild_neighbours(&mut self) {
        self.timed(Stage::Neighbours, |s| {
            let reach = s.params.kernel.radius() + s.params.skin;
            let sc = &mut *s.scratch;
            let walls = sc.n_fluid..sc.n_fluid + sc.n_wall;
            sc.neighbours.build(s.team, &sc.x, walls.end, reach, s.params.periodic, walls);
            sc.built_at.clone_from(&s.state.x);
        });
    }
}
