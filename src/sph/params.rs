//! What a step needs that does not change while it runs.

use super::Real;
use super::artificial_stress::{ArtificialStress, PairWeight};
use super::axisymmetric::{Axisymmetry, HoopContinuity};
use super::eos::Eos;
use super::guard::Guard;
use super::kernel::{Quintic, Smoothing};
use super::neighbours::PeriodicX;
use super::walls::Wall;
use crate::models::Rheology;
use glam::DVec2;

/// The solver's fixed parameters: discretisation, fluid, boundaries and the time step.
#[derive(Clone, Debug)]
pub struct Params {
    /// Initial particle spacing r₀ [m].
    pub spacing: Real,
    pub kernel: Quintic,
    /// Whether the pairs take h or their own h_ij (axisymmetric runs only).
    pub smoothing: Smoothing,
    /// Where continuity's hoop part takes k_θθ from (axisymmetric runs only).
    pub hoop_continuity: HoopContinuity,
    pub eos: Eos,
    pub rheology: Rheology,
    /// Body force per unit mass F [m/s²].
    pub body_force: DVec2,
    pub artificial_stress: ArtificialStress,
    /// Which pairs the artificial stress acts on.
    pub pair_weight: PairWeight,
    /// Monaghan's artificial viscosity α (0: none).
    pub artificial_viscosity: Real,
    /// Molteni & Colagrossi's density diffusion δ (0: none).
    pub density_diffusion: Real,
    pub periodic: Option<PeriodicX>,
    /// The meridian plane of an axisymmetric flow; `None` for a planar one.
    pub axisymmetry: Option<Axisymmetry>,
    pub walls: Vec<Wall>,
    /// How the wall dummies get their polymer stress.
    pub wall_stress: WallStress,
    /// Navier slip length ℓ of every wall [m] (0: no slip; see [`Wall::mirror_velocity`]).
    pub slip_length: Real,
    /// Reach d_c of the walls' repulsion [m] (0: none; see [`Wall::repulsion`]).
    pub wall_repulsion: Real,
    /// Time step [s].
    pub dt: Real,
    /// Extra neighbour-search radius beyond the support 3h [m]: lists are rebuilt only when a
    /// particle has moved half of it. Results do not depend on it beyond round-off.
    pub skin: Real,
    pub guard: Guard,
}

impl Params {
    /// Wall dummies of every wall together.
    pub fn n_wall(&self) -> usize {
        self.walls.iter().map(|w| w.particles.len()).sum()
    }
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
