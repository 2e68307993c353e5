//! The solver's working memory for one evaluation: every particle's motion and stresses, the
//! neighbour lists and the pair sums. Nothing here outlives a step except what the next one reuses.

use super::Real;
use super::neighbours::NeighbourList;
use glam::{DMat2, DVec2};

/// Particles per item of a parallel loop: about 30 items per loop on the paper drop, so the threads
/// finish within a few microseconds of each other.
pub(super) const LEAF: usize = 256;

/// `data` in runs of [`LEAF`], each with the index of its first element.
pub(super) fn leaves<T>(data: &mut [T]) -> impl Iterator<Item = (usize, &mut [T])> {
    data.chunks_mut(LEAF).enumerate().map(|(c, run)| (c * LEAF, run))
}

/// The images of the current neighbour lists (`layout.rs` finds and places them).
#[derive(Clone, Debug, Default)]
pub(super) struct Images {
    /// For each mirror: (fluid source, wall).
    pub mirror_of: Vec<(usize, usize)>,
    /// For each axis ghost: the particle it reflects (fluid, dummy or mirror). Empty in planar runs.
    pub ghost_of: Vec<usize>,
}

/// Per-evaluation working memory for all particles (fluid, wall dummies, mirrors, axis ghosts).
#[derive(Clone, Debug, Default)]
pub(super) struct Scratch {
    pub n_fluid: usize,
    pub n_wall: usize,
    /// The wall mirrors and axis ghosts of the current neighbour lists.
    pub images: Images,
    pub x: Vec<DVec2>,
    pub v: Vec<DVec2>,
    /// ρ and m/ρ of every particle at the start of the step (the kinematics pass reads them).
    pub rho: Vec<Real>,
    pub volume: Vec<Real>,
    /// Plane mass μ of every particle (axisymmetric runs only; planar ones use the one mass).
    pub mu: Vec<Real>,
    /// 1/h_i of every particle (axisymmetric runs with a local smoothing length only).
    pub inv_h: Vec<Real>,
    /// σ/ρ² of every particle (the pair term of S10).
    pub sigma_rho2: Vec<DMat2>,
    /// The artificial stress tensor R of every particle.
    pub art: Vec<DMat2>,
    /// 1/W(√(μ/ρ)) of every particle: the artificial stress's f at its own spacing (axisymmetric
    /// runs only; [`super::artificial_stress::PairFactor::at_spacing`]).
    pub inv_w_spacing: Vec<Real>,
    /// The hoop force per unit mass of every fluid particle (axisymmetric runs only).
    pub hoop_force: Vec<DVec2>,
    /// p′/ρ² of every particle, p′ = p − p_b (axisymmetric runs only).
    pub p_acoustic_rho2: Vec<Real>,
    /// (σ + p_b I)/ρ² of every particle: its stress but the uniform background pressure
    /// (axisymmetric runs with [`super::DeviatorForm::Conserving`]).
    pub conserved_rho2: Vec<DMat2>,
    pub neighbours: NeighbourList,
    /// Fluid positions at the last neighbour rebuild.
    pub built_at: Vec<DVec2>,
    /// W_ij and ∇_i W_ij, aligned with the neighbour pairs.
    pub kern: Vec<PairKernel>,
    /// The pair sums of every fluid and wall particle.
    pub sums: Vec<PairSums>,
}

/// What the kinematics pass gathers for one fluid or wall particle.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct PairSums {
    /// Velocity gradient (S12).
    pub k: DMat2,
    /// Dρ/Dt (S9); not used for wall dummies.
    pub drho: Real,
    /// Distance to the nearest fluid neighbour (∞ when it has none; for fluid particles only).
    pub nearest: Real,
    /// −Σ_j Π_ij ∇_i W_ij, the artificial viscosity's acceleration over m; in axisymmetric runs with
    /// the plane masses inside the sum, so the acceleration itself.
    pub viscous: DVec2,
}

/// Kernel values of one pair, computed once per evaluation and used by every pass.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct PairKernel {
    pub w: Real,
    pub grad_w: DVec2,
}

impl Scratch {
    /// The fluid particle with the nearest fluid neighbour.
    pub fn closest_pair_particle(&self) -> usize {
        let nearest = |i: usize| self.sums[i].nearest;
        (0..self.n_fluid).fold(0, |best, i| if nearest(i) < nearest(best) { i } else { best })
    }

    /// Each fluid particle's nearest fluid neighbour in units of its own spacing ℓ_i — √(μ_i/ρ_i), the
    /// square root of its meridian-plane area, in an axisymmetric run; r₀ (`spacing`) in a planar one:
    /// the smallest over the fluid and the share of the fluid below `bound` (∞ and 0 before the
    /// first pair pass).
    pub fn local_pairing(&self, axisymmetric: bool, spacing: Real, bound: Real) -> (Real, Real) {
        let n = self.n_fluid.min(self.sums.len()).min(self.volume.len());
        let ratio = |i: usize| {
            let own = if axisymmetric { self.volume[i].sqrt() } else { spacing };
            self.sums[i].nearest / own
        };
        let (min, below) = (0..n)
            .map(ratio)
            .fold((Real::INFINITY, 0usize), |(m, b), r| (m.min(r), b + usize::from(r < bound)));
        (min, below as Real / n.max(1) as Real)
    }

    /// The smallest nearest-neighbour distance of the fluid [m].
    pub fn nearest_pair(&self) -> Real {
        self.sums[..self.n_fluid].iter().fold(Real::INFINITY, |r, t| r.min(t.nearest))
    }
}
