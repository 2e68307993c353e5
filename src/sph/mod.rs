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
//! The core knows nothing of the UI or of files; it uses glam for its vectors, the crate's thread
//! team (`crate::team`) for its parallel loops and multiversion for the AVX2 copies of its pair loops.
//!
//! The step (`solver.rs`) is a script of stages (`stages.rs`): the integrator's updates of the
//! state (`state.rs`), the images beyond walls and the axis (`layout.rs`), the pass over the pairs
//! for kernel values, velocity gradient and continuity (`kinematics.rs`) and the pass for stresses
//! and momentum (`forces.rs`); each term is a function of `equations.rs` or of its own module.

pub mod artificial_stress;
pub mod axisymmetric;
pub mod eos;
pub mod equations;
mod forces;
pub mod guard;
pub mod kernel;
mod kinematics;
mod layout;
pub mod neighbours;
mod params;
mod scratch;
pub mod solver;
mod stages;
mod state;
pub mod walls;

pub use crate::Real;

pub use artificial_stress::ArtificialStress;
pub use axisymmetric::{Axisymmetry, DeviatorForm, HoopContinuity};
pub use eos::Eos;
pub use guard::{Divergence, Guard, Quantity};
pub use kernel::{Quintic, Smoothing};
pub use layout::Image;
pub use neighbours::PeriodicX;
pub use params::{Params, WallStress};
pub use solver::{Indicators, Solver};
pub use stages::{Stage, StageTimings};
pub use state::{FluidState, SavedSolver};
pub use walls::Wall;

/// Largest absolute component of a 2×2 matrix.
pub fn max_abs(m: glam::DMat2) -> Real {
    m.to_cols_array().iter().fold(0.0, |a: Real, &e| a.max(e.abs()))
}
