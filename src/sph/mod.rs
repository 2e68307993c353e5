//! The SPH solver core: weakly compressible SPH for a PTT fluid after Yang, Ouyang, Jiang & Xu
//! (2011), "S(n)" below is that paper's equation n.
//!
//! Conventions, used everywhere in this module:
//! - x_ij = x_i − x_j, v_ij = v_i − v_j, ∇_i W_ij = (dW/dr) x_ij / r.
//! - The velocity gradient is k^{ab} = ∂v^a/∂x^b (row a, column b): `k.col(b).a` in glam's
//!   column-major storage. γ̇ = k + kᵀ (no factor ½).
//! - σ = −p I + η_s γ̇ + τ; tension is positive.
//! - Particles are ordered fluid, then wall dummies, then mirrors in every per-evaluation array.
//!
//! This module depends on glam and rayon only: no UI, no files.

pub mod artificial_stress;
pub mod axisymmetric;
pub mod constitutive;
pub mod eos;
pub mod equations;
pub mod guard;
pub mod kernel;
pub mod neighbours;
pub mod solver;
pub mod walls;

/// The solver's floating-point type.
pub type Real = f64;

pub use artificial_stress::ArtificialStress;
pub use axisymmetric::Axisymmetry;
pub use constitutive::{Constitutive, Rheology};
pub use eos::Eos;
pub use guard::{Divergence, Guard, Quantity};
pub use kernel::Quintic;
pub use neighbours::PeriodicX;
pub use solver::{FluidState, Image, Indicators, Params, SavedSolver, Solver, StageTimings, WallStress};
pub use walls::Wall;

/// Largest absolute component of a 2×2 matrix.
pub fn max_abs(m: glam::DMat2) -> Real {
    m.to_cols_array().iter().fold(0.0, |a: Real, &e| a.max(e.abs()))
}
