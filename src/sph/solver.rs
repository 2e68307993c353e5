//! One rate evaluation and the second-order time step.
//!
//! A rate evaluation is a script of stages:
//! ghosts (mirror particles) → neighbours → kernel values → wall Shepard values (S13) →
//! velocity gradient (S12) → stresses → rates: continuity (S9), momentum (S10), stress (S11).
//! The step is the explicit midpoint rule (predictor–corrector) on (x, v, ρ, τ).

use super::artificial_stress::{self, ArtificialStress};
use super::constitutive::Rheology;
use super::eos::Eos;
use super::kernel::Quintic;
use super::neighbours::{NeighbourList, PeriodicX, delta, par_fill_ranges};
use super::walls::Wall;
use super::{Real, max_abs};
use glam::{DMat2, DVec2};
use rayon::prelude::*;
use std::time::{Duration, Instant};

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
    pub periodic: Option<PeriodicX>,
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

/// Where the wall dummies' polymer stress τ_w comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WallStress {
    /// S13: the Shepard average of the fluid neighbours. It samples τ about 1.3 r₀ inside the
    /// fluid, a first-order error in the wall stress.
    Shepard,
    /// S11 integrated at the dummies with their own velocity gradient: a no-slip dummy is a
    /// material point of the wall (v = v_o), so Dτ/Dt there is the constitutive equation itself.
    Constitutive,
}

/// Thresholds past which a run is declared diverged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Guard {
    /// Largest allowed |ρ/ρ₀ − 1|.
    pub max_density_deviation: Real,
    /// Smallest allowed fluid pair distance, as a fraction of r₀ (particle clustering).
    pub min_pair_distance: Real,
    /// Box the fluid must stay in.
    pub domain: (DVec2, DVec2),
}

/// The evolving state: the fluid particles, and the wall dummies' polymer stress when it is
/// integrated ([`WallStress::Constitutive`]; empty otherwise).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FluidState {
    pub x: Vec<DVec2>,
    pub v: Vec<DVec2>,
    pub rho: Vec<Real>,
    pub tau: Vec<DMat2>,
    pub wall_tau: Vec<DMat2>,
}

impl FluidState {
    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// self = base + dt · R, positions moving with base's velocity (the predictor).
    fn predict(&mut self, base: &FluidState, dt: Real, r: &Rates) {
        self.clone_from(base);
        self.correct(dt, &base.v, r);
    }

    /// self += dt · R, positions moving with `velocity` (the corrector).
    fn correct(&mut self, dt: Real, velocity: &[DVec2], r: &Rates) {
        self.x.par_iter_mut().zip(velocity).for_each(|(x, v)| *x += *v * dt);
        self.v.par_iter_mut().zip(&r.dv).for_each(|(v, a)| *v += *a * dt);
        self.rho.par_iter_mut().zip(&r.drho).for_each(|(rho, d)| *rho += d * dt);
        self.tau.par_iter_mut().zip(&r.dtau).for_each(|(tau, d)| *tau += *d * dt);
        for (tau, d) in self.wall_tau.iter_mut().zip(&r.dtau_wall) {
            *tau = Wall::without_normal_stress(*tau + *d * dt);
        }
    }
}

/// What a run is watched for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Quantity {
    NonFinite(&'static str),
    DensityDeviation,
    LeftDomain,
    Clustering,
}

/// Why and where a run stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct Divergence {
    pub step: u64,
    pub time: Real,
    pub particle: usize,
    pub quantity: Quantity,
    pub value: Real,
    pub limit: Real,
}

impl std::fmt::Display for Divergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let what = match self.quantity {
            Quantity::NonFinite(field) => format!("non-finite {field}"),
            Quantity::DensityDeviation => {
                format!("density deviation |rho/rho0 - 1| = {:.4} beyond {:.4}", self.value, self.limit)
            }
            Quantity::LeftDomain => format!("left the domain (coordinate {:.6} m)", self.value),
            Quantity::Clustering => {
                format!("particle clustering: pair distance {:.4} r0 below {:.4} r0", self.value, self.limit)
            }
        };
        write!(
            f,
            "simulation diverged at step {} (t = {:.6} s): particle {} {what}",
            self.step, self.time, self.particle
        )
    }
}

impl std::error::Error for Divergence {}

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
    pub kernel: Duration,
    pub walls: Duration,
    pub gradient: Duration,
    pub rates: Duration,
    pub integrate: Duration,
}

impl StageTimings {
    pub fn stages(&self) -> [(&'static str, Duration); 7] {
        [
            ("ghosts", self.ghosts),
            ("neighbours", self.neighbours),
            ("kernel", self.kernel),
            ("walls", self.walls),
            ("gradient", self.gradient),
            ("rates", self.rates),
            ("integrate", self.integrate),
        ]
    }
}

/// Time derivatives of the fluid state.
#[derive(Clone, Debug, Default)]
struct Rates {
    drho: Vec<Real>,
    dv: Vec<DVec2>,
    dtau: Vec<DMat2>,
    dtau_wall: Vec<DMat2>,
}

/// Per-evaluation working memory for all particles (fluid, wall dummies, mirrors).
#[derive(Clone, Debug, Default)]
struct Scratch {
    n_fluid: usize,
    n_wall: usize,
    x: Vec<DVec2>,
    v: Vec<DVec2>,
    rho: Vec<Real>,
    p: Vec<Real>,
    tau: Vec<DMat2>,
    k: Vec<DMat2>,
    sigma: Vec<DMat2>,
    art: Vec<DMat2>,
    /// For each mirror: (fluid source, wall); fixed between neighbour rebuilds.
    mirror_of: Vec<(usize, usize)>,
    neighbours: NeighbourList,
    /// Fluid positions at the last neighbour rebuild.
    built_at: Vec<DVec2>,
    /// W_ij and ∇_i W_ij, aligned with the neighbour pairs.
    kern: Vec<PairKernel>,
    /// Distance from each fluid particle to its nearest fluid neighbour (∞ when it has none).
    nearest: Vec<Real>,
    rates: Rates,
}

/// Kernel values of one pair, computed once per evaluation and used by every pass.
#[derive(Clone, Copy, Debug, Default)]
struct PairKernel {
    w: Real,
    grad_w: DVec2,
}

impl Scratch {
    /// Largest fluid displacement since the last rebuild.
    fn max_displacement(&self, state: &FluidState, periodic: Option<PeriodicX>) -> Real {
        if self.built_at.len() != state.len() {
            return Real::INFINITY;
        }
        state
            .x
            .par_iter()
            .zip(&self.built_at)
            .map(|(&x, &x0)| delta(periodic, x, x0).length())
            .reduce(|| 0.0, Real::max)
    }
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
    half: FluidState,
    scratch: Scratch,
    min_pair: Real,
}

impl Solver {
    pub fn new(params: Params, state: FluidState) -> Self {
        let mass = params.eos.rho0 * params.spacing * params.spacing;
        let mut solver = Self {
            mass,
            half: state.clone(),
            state,
            params,
            time: 0.0,
            step: 0,
            timings: StageTimings::default(),
            scratch: Scratch::default(),
            min_pair: Real::INFINITY,
        };
        // One evaluation fills the neighbour list, so the indicators hold from step 0.
        let Self { params, mass, state, scratch, timings, .. } = &mut solver;
        evaluate(params, *mass, state, scratch, timings, true);
        solver.min_pair = min_fluid_pair(&solver.scratch) / solver.params.spacing;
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

    /// Total fluid mass [kg/m].
    pub fn total_mass(&self) -> Real {
        self.mass * self.n_fluid() as Real
    }

    /// Mirror particles of the current state: (position, velocity, τ), for interpolation.
    pub fn mirrors(&self) -> Vec<(DVec2, DVec2, DMat2)> {
        let s = &self.state;
        mirror_sources(&self.params.walls, &s.x, self.params.kernel.radius())
            .map(|(i, w)| {
                let wall = &self.params.walls[w];
                (wall.reflect(s.x[i]), wall.mirror_velocity(s.v[i]), s.tau[i])
            })
            .collect()
    }

    /// Advances one time step with the explicit midpoint rule:
    /// S* = Sⁿ + ½Δt R(Sⁿ), Sⁿ⁺¹ = Sⁿ + Δt R(S*).
    pub fn advance(&mut self) -> Result<(), Divergence> {
        let dt = self.params.dt;
        let Self { params, mass, state, half, scratch, timings, min_pair, .. } = self;
        // Both evaluations of this step stay within the skin if nothing moves more than
        // skin/2 − Δt·v_max since the last rebuild.
        let v_max = state.v.par_iter().map(|v| v.length()).reduce(|| 0.0, Real::max);
        let rebuild = scratch.max_displacement(state, params.periodic) + dt * v_max >= 0.5 * params.skin;
        evaluate(params, *mass, state, scratch, timings, rebuild);
        let t0 = Instant::now();
        half.predict(state, 0.5 * dt, &scratch.rates);
        timings.integrate += t0.elapsed();
        evaluate(params, *mass, half, scratch, timings, false);
        let t0 = Instant::now();
        state.correct(dt, &half.v, &scratch.rates);
        if let Some(p) = params.periodic {
            state.x.par_iter_mut().for_each(|x| *x = p.wrap_position(*x));
        }
        *min_pair = min_fluid_pair(scratch) / params.spacing;
        timings.integrate += t0.elapsed();
        self.time += dt;
        self.step += 1;
        self.check()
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

    /// Stops the run when a watched quantity leaves its bounds.
    fn check(&self) -> Result<(), Divergence> {
        let g = &self.params.guard;
        let rho0 = self.params.eos.rho0;
        let s = &self.state;
        let fail = |particle, quantity, value, limit| {
            Err(Divergence { step: self.step, time: self.time, particle, quantity, value, limit })
        };
        for i in 0..s.len() {
            let finite = [
                ("position", s.x[i].is_finite()),
                ("velocity", s.v[i].is_finite()),
                ("density", s.rho[i].is_finite()),
                ("polymer stress", s.tau[i].is_finite()),
            ];
            if let Some((field, _)) = finite.iter().find(|(_, ok)| !ok) {
                return fail(i, Quantity::NonFinite(field), Real::NAN, 0.0);
            }
            let dev = (s.rho[i] / rho0 - 1.0).abs();
            if dev > g.max_density_deviation {
                return fail(i, Quantity::DensityDeviation, dev, g.max_density_deviation);
            }
            let (lo, hi) = g.domain;
            let x = s.x[i];
            if x.x < lo.x || x.y < lo.y || x.x > hi.x || x.y > hi.y {
                let c = if x.y < lo.y || x.y > hi.y { x.y } else { x.x };
                return fail(i, Quantity::LeftDomain, c, 0.0);
            }
        }
        if self.min_pair < g.min_pair_distance {
            let i = closest_pair_particle(&self.scratch);
            return fail(i, Quantity::Clustering, self.min_pair, g.min_pair_distance);
        }
        Ok(())
    }
}

/// (fluid particle, wall) for every fluid particle within `reach` of a wall, in a fixed order.
fn mirror_sources<'a>(
    walls: &'a [Wall],
    x: &'a [DVec2],
    reach: Real,
) -> impl Iterator<Item = (usize, usize)> + 'a {
    x.iter().enumerate().flat_map(move |(i, &x_i)| {
        walls
            .iter()
            .enumerate()
            .filter(move |(_, w)| w.mirror_position(x_i, reach).is_some())
            .map(move |(w, _)| (i, w))
    })
}

fn min_fluid_pair(s: &Scratch) -> Real {
    s.nearest.iter().copied().fold(Real::INFINITY, Real::min)
}

fn closest_pair_particle(s: &Scratch) -> usize {
    (0..s.nearest.len()).fold(0, |best, i| if s.nearest[i] < s.nearest[best] { i } else { best })
}

/// Evaluates the rates of `state` into `scratch.rates`; `rebuild` renews the mirror set and the
/// neighbour lists (radius 3h + skin).
fn evaluate(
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
        s.mirror_of.clear();
        s.mirror_of.extend(mirror_sources(&params.walls, &state.x, reach));
    }
    assemble_particles(params, state, s);
    let t1 = Instant::now();
    if rebuild {
        s.neighbours.build(&s.x, s.n_fluid + s.n_wall, reach, params.periodic);
        s.built_at.clone_from(&state.x);
    }
    let t2 = Instant::now();
    let (kernel, periodic, x, nf) = (params.kernel, params.periodic, &s.x, s.n_fluid);
    let neighbours = &s.neighbours;
    s.kern.resize(neighbours.pairs.len(), PairKernel::default());
    par_fill_ranges(&mut s.kern, &neighbours.start, |i, out| {
        for (k, &j) in out.iter_mut().zip(neighbours.of(i)) {
            let x_ij = delta(periodic, x[i], x[j as usize]);
            let r = x_ij.length();
            let (w, dw) = kernel.w_dw(r);
            *k = PairKernel { w, grad_w: Quintic::grad_from(x_ij, r, dw) };
        }
    });
    s.nearest.resize(nf, 0.0);
    s.nearest.par_iter_mut().enumerate().for_each(|(i, nearest)| {
        *nearest = neighbours
            .of(i)
            .iter()
            .filter(|&&j| (j as usize) < nf)
            .map(|&j| delta(periodic, x[i], x[j as usize]).length_squared())
            .fold(Real::INFINITY, Real::min)
            .sqrt();
    });
    let t3 = Instant::now();
    wall_values(params, mass, state, s);
    let t4 = Instant::now();
    velocity_gradient(mass, s);
    stresses(params, s);
    let t5 = Instant::now();
    fluid_rates(params, mass, s);
    let t6 = Instant::now();
    timings.ghosts += t1 - t0;
    timings.neighbours += t2 - t1;
    timings.kernel += t3 - t2;
    timings.walls += t4 - t3;
    timings.gradient += t5 - t4;
    timings.rates += t6 - t5;
}

/// Lays out fluid, wall dummies and the current mirror set in the scratch arrays. Mirrors (§3.1) copy the
/// source's ρ, p and τ, take v_m = 2v_o − v_i, and sit at the mirrored position.
fn assemble_particles(params: &Params, state: &FluidState, s: &mut Scratch) {
    let eos = params.eos;
    s.n_fluid = state.len();
    s.n_wall = params.walls.iter().map(|w| w.particles.len()).sum();
    s.x.clear();
    s.v.clear();
    s.rho.clear();
    s.tau.clear();
    s.x.extend_from_slice(&state.x);
    s.v.extend_from_slice(&state.v);
    s.rho.extend_from_slice(&state.rho);
    s.tau.extend_from_slice(&state.tau);
    for wall in &params.walls {
        s.x.extend_from_slice(&wall.particles);
        s.v.extend(std::iter::repeat_n(wall.velocity, wall.particles.len()));
        s.rho.extend(std::iter::repeat_n(eos.rho0, wall.particles.len()));
        s.tau.extend(std::iter::repeat_n(DMat2::ZERO, wall.particles.len()));
    }
    for &(i, w) in &s.mirror_of {
        let wall = &params.walls[w];
        s.x.push(wall.reflect(state.x[i]));
        s.v.push(wall.mirror_velocity(state.v[i]));
        s.rho.push(state.rho[i]);
        s.tau.push(state.tau[i]);
    }
    let n = s.x.len();
    s.p.resize(n, 0.0);
    s.p.par_iter_mut().zip(&s.rho).for_each(|(p, &rho)| *p = eos.pressure(rho));
    s.k.resize(n, DMat2::ZERO);
    s.sigma.resize(n, DMat2::ZERO);
    s.art.resize(n, DMat2::ZERO);
}

/// S13: wall dummies take p (and, with [`WallStress::Shepard`], τ) as Shepard averages over their
/// fluid neighbours, A_w = Σ_j (m_j/ρ_j) A_j W_wj / Σ_j (m_j/ρ_j) W_wj; the wall-normal normal
/// stress is zero. With [`WallStress::Constitutive`] τ_w is the integrated state.
fn wall_values(params: &Params, mass: Real, state: &FluidState, s: &mut Scratch) {
    let (nf, nw) = (s.n_fluid, s.n_wall);
    let (neighbours, kern, rho, p_all, tau_all) = (&s.neighbours, &s.kern, &s.rho, &s.p, &s.tau);
    let values: Vec<(Real, DMat2)> = (nf..nf + nw)
        .into_par_iter()
        .map(|i| {
            let (mut den, mut p, mut tau) = (0.0, 0.0, DMat2::ZERO);
            let base = neighbours.start[i];
            for (k, &j) in neighbours.of(i).iter().enumerate() {
                let j = j as usize;
                if j < nf {
                    let vw = mass / rho[j] * kern[base + k].w;
                    den += vw;
                    p += vw * p_all[j];
                    tau += tau_all[j] * vw;
                }
            }
            let tau = match params.wall_stress {
                WallStress::Constitutive => state.wall_tau[i - nf],
                WallStress::Shepard if den > 0.0 => tau * (1.0 / den),
                WallStress::Shepard => DMat2::ZERO,
            };
            let p = if den > 0.0 { p / den } else { params.eos.p_b };
            (p, Wall::without_normal_stress(tau))
        })
        .collect();
    for (k, (p, tau)) in values.into_iter().enumerate() {
        s.p[nf + k] = p;
        s.tau[nf + k] = tau;
    }
}

/// S12: k_i = Σ_j (m_j/ρ_j)(v_j − v_i) ⊗ ∇_i W_ij for fluid and wall particles; mirrors take the
/// reflected gradient of their source, k_m = −k_i R.
fn velocity_gradient(mass: Real, s: &mut Scratch) {
    let n_targets = s.n_fluid + s.n_wall;
    let (neighbours, kern, rho, v) = (&s.neighbours, &s.kern, &s.rho, &s.v);
    s.k[..n_targets].par_iter_mut().enumerate().for_each(|(i, k)| {
        let base = neighbours.start[i];
        let mut acc = DMat2::ZERO;
        for (n, &j) in neighbours.of(i).iter().enumerate() {
            let j = j as usize;
            let dv = (v[j] - v[i]) * (mass / rho[j]);
            let g = kern[base + n].grad_w;
            acc += DMat2::from_cols(dv * g.x, dv * g.y);
        }
        *k = acc;
    });
    for (m, &(i, _)) in s.mirror_of.iter().enumerate() {
        s.k[n_targets + m] = Wall::mirror_gradient(s.k[i]);
    }
}

/// σ = −p I + η_s γ̇ + τ (S3, S5) and the artificial stress tensor of every particle.
fn stresses(params: &Params, s: &mut Scratch) {
    let eta_s = params.rheology.eta_s;
    let art = params.artificial_stress;
    let (p, k, tau, rho) = (&s.p, &s.k, &s.tau, &s.rho);
    s.sigma.par_iter_mut().zip(&mut s.art).enumerate().for_each(|(i, (sigma, r))| {
        *sigma = DMat2::IDENTITY * -p[i] + (k[i] + k[i].transpose()) * eta_s + tau[i];
        *r = art.tensor(*sigma, p[i], rho[i]);
    });
}

/// Fluid rates: continuity (S9), momentum (S10) with artificial stress, stress transport (S11).
fn fluid_rates(params: &Params, mass: Real, s: &mut Scratch) {
    let nf = s.n_fluid;
    let r = &mut s.rates;
    r.drho.resize(nf, 0.0);
    r.dv.resize(nf, DVec2::ZERO);
    r.dtau.resize(nf, DMat2::ZERO);
    let (neighbours, kern, rho, v, sigma, art, k, tau) =
        (&s.neighbours, &s.kern, &s.rho, &s.v, &s.sigma, &s.art, &s.k, &s.tau);
    let w_r0 = params.kernel.w(params.spacing);
    let with_art = params.artificial_stress.is_active();
    let (force, rheology) = (params.body_force, params.rheology);
    r.drho.par_iter_mut().zip(&mut r.dv).zip(&mut r.dtau).enumerate().for_each(|(i, ((drho, dv), dtau))| {
        let base = neighbours.start[i];
        let s_i = sigma[i] * (1.0 / (rho[i] * rho[i]));
        let (mut d_rho, mut acc) = (0.0, DVec2::ZERO);
        for (n, &j) in neighbours.of(i).iter().enumerate() {
            let (j, PairKernel { w, grad_w: g, .. }) = (j as usize, kern[base + n]);
            // S9: Dρ_i/Dt = Σ_j m_j v_ij · ∇_i W_ij
            d_rho += mass * (v[i] - v[j]).dot(g);
            // S10: Dv_i/Dt = Σ_j m_j (σ_i/ρ_i² + σ_j/ρ_j² + (R_i + R_j) f_ijⁿ) · ∇_i W_ij + F
            let mut m_ij = s_i + sigma[j] * (1.0 / (rho[j] * rho[j]));
            if with_art {
                let f = artificial_stress::pair_factor(w, w_r0);
                m_ij += (art[i] + art[j]) * f;
            }
            acc += m_ij * g * mass;
        }
        *drho = d_rho;
        *dv = acc + force;
        // S11 with the 1/λ₁ correction (see Rheology::stress_rate).
        *dtau = rheology.stress_rate(k[i], tau[i]);
    });
    // S11 at the wall dummies with their own velocity gradient (WallStress::Constitutive).
    r.dtau_wall.clear();
    if params.wall_stress == WallStress::Constitutive {
        r.dtau_wall.extend((nf..nf + s.n_wall).map(|i| rheology.stress_rate(k[i], tau[i])));
    }
}
