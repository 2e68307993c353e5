//! The tables of a case file other than its flow's: what each key means, its default and its
//! accepted range.

use crate::check::{CaseError, invalid, non_negative, positive};
pub use crate::sph::artificial_stress::PairWeight;
use crate::sph::{HoopContinuity, Quintic, Real, Smoothing, WallStress};
use serde::{Deserialize, Serialize};

/// `[fluid]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fluid {
    /// Reference density ρ₀ [kg/m³].
    pub density: Real,
    /// Sound speed c [m/s]; default: the 1 % density criterion (docs/validation.md, "Reference solutions", and `Physics::of`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sound_speed: Option<Real>,
    /// Background pressure p_b in units of c²ρ₀; default 0.01 for the channel, 0 for a free
    /// surface. The seed's S4 amounts to 1, but then p_b = c²ρ₀ = 100ρFL in the channel: rows of
    /// particles sliding past each other feel lattice forces of order p_b·(1e-4..1e-3)/h, comparable
    /// with F, and the Newtonian steady velocity comes out 15 % low. 0.01 is twice the peak polymer
    /// tension of the seed channel, enough to keep the tensile instability away (0 lets it grow by t ≈ 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub background_pressure: Option<Real>,
    /// Monaghan's artificial viscosity α (0 = none, the default). It damps the acoustic waves of
    /// the weakly compressible fluid; its shear viscosity ≈ αch/8 vanishes with h.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub artificial_viscosity: Option<Real>,
    /// Molteni & Colagrossi's density diffusion δ (0 = none, the default; 0.1 is usual): the
    /// continuity equation gains δhc times a discrete ∇²ρ, which damps the particle-scale
    /// pressure noise of the weakly compressible fluid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_diffusion: Option<Real>,
}

/// `[channel]`: planar Poiseuille start-up between walls at y = 0 and y = height, periodic in x.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Discretisation {
    /// Initial particle spacing r₀ [m].
    pub spacing: Real,
    /// Smoothing length h/r₀ (the seed: 0.9).
    #[serde(default = "default_h_ratio")]
    pub h_over_spacing: Real,
    /// One smoothing length for every pair, or each ring's own (axisymmetric runs).
    #[serde(default)]
    pub smoothing: Smoothing,
    /// Continuity's hoop part from the ring's own v_r/r or its kernel average (axisymmetric runs).
    #[serde(default, skip_serializing_if = "is_ring")]
    pub hoop_continuity: HoopContinuity,
}

fn is_ring(h: &HoopContinuity) -> bool {
    *h == HoopContinuity::Ring
}

fn default_h_ratio() -> Real {
    0.9
}

/// The artificial-stress form names of case files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ArtificialStressForm {
    None,
    Monaghan,
    Principal,
    Component,
}

/// The case file's word for the form.
impl std::fmt::Display for ArtificialStressForm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ArtificialStressForm::None => "none",
            ArtificialStressForm::Monaghan => "monaghan",
            ArtificialStressForm::Principal => "principal",
            ArtificialStressForm::Component => "component",
        })
    }
}

/// `[artificial_stress]`: against the tensile instability of free surfaces.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArtificialStressSpec {
    pub form: ArtificialStressForm,
    /// ε of Monaghan's and the principal-axis form, b of the component-wise form.
    #[serde(default)]
    pub coefficient: Real,
    /// Which pairs it acts on (default: those closer than r₀).
    #[serde(default)]
    pub pair_weight: PairWeight,
}

/// `[walls]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Walls {
    #[serde(default = "default_wall_stress")]
    pub polymer_stress: WallStress,
    /// Navier slip length ℓ of every wall [m]: the fluid's tangential velocity relative to the wall
    /// extrapolates to zero a distance ℓ behind it. 0 (the default) is no slip.
    #[serde(default)]
    pub slip_length: Real,
    /// Reach of the walls' repulsion in units of r₀ (0: none): fluid closer than this to a wall is
    /// pushed back into the fluid (docs/method.md).
    #[serde(default = "default_repulsion")]
    pub repulsion: Real,
}

fn default_repulsion() -> Real {
    0.25
}

fn default_wall_stress() -> WallStress {
    WallStress::Constitutive
}

impl Default for Walls {
    fn default() -> Self {
        Self { polymer_stress: default_wall_stress(), slip_length: 0.0, repulsion: default_repulsion() }
    }
}

impl Walls {
    pub(super) fn validate(&self) -> Result<(), CaseError> {
        non_negative("walls.slip_length", self.slip_length, "must be ≥ 0 [m] (0: no slip)")?;
        if !(0.0..=0.5).contains(&self.repulsion) {
            return Err(invalid(
                "walls.repulsion",
                self.repulsion,
                "must lie in [0, 0.5] (units of r₀; 0: none)",
            ));
        }
        Ok(())
    }
}

/// `[time]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Time {
    /// End time [s].
    pub end: Real,
    /// Fixed time step [s]; automatic from the stability limits when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt: Option<Real>,
}

/// `[output]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Simulated time between probe rows [s].
    pub probe_interval: Real,
    /// Simulated time between PNG frames [s].
    pub frame_interval: Real,
    /// Times at which `profiles.csv` gets a profile across the channel [s].
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub profile_times: Vec<Real>,
    /// Write the particles for ParaView at every frame time (`vtk/`, `particles.pvd`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub vtk: bool,
    /// Simulated time between checkpoints (`checkpoint.bin`, for `--restart`) [s]; none when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint_interval: Option<Real>,
    /// The world box the frames show, [x_min, y_min, x_max, y_max] [m] (a round run: r as x, its
    /// cross-section drawn whole); the flow's own box when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub view: Option<[Real; 4]>,
}

/// `[guard]`: divergence thresholds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuardSpec {
    /// Largest allowed |ρ/ρ₀ − 1| (default 0.3). The 1 % design target bounds steady flow; an
    /// impact compresses the first particles by about V/c ≈ 10 % (the water-hammer transient).
    #[serde(default = "default_density_deviation")]
    pub max_density_deviation: Real,
    /// Smallest allowed fluid pair distance / r₀ (default 0.001: near overlap). An impact brings
    /// pairs briefly to a few hundredths of r₀ that separate again; the indicator is in the probes.
    #[serde(default = "default_min_pair")]
    pub min_pair_distance: Real,
}

/// Heap bytes a run needs per fluid particle: `ptt-sph bench` measures a peak of 1.1–2.1 kB
/// (channels 1.1–1.2 kB, drops with their plate 2.0–2.1 kB); with a margin.
fn default_density_deviation() -> Real {
    0.3
}
fn default_min_pair() -> Real {
    0.001
}

impl Default for GuardSpec {
    fn default() -> Self {
        Self { max_density_deviation: default_density_deviation(), min_pair_distance: default_min_pair() }
    }
}

/// No artificial stress: a case without an `[artificial_stress]` table.
pub(super) fn no_artificial_stress() -> ArtificialStressSpec {
    ArtificialStressSpec {
        form: ArtificialStressForm::None,
        coefficient: 0.0,
        pair_weight: PairWeight::Excess,
    }
}

impl Fluid {
    pub(super) fn validate(&self) -> Result<(), CaseError> {
        positive("fluid.density", self.density)?;
        if let Some(c) = self.sound_speed {
            positive("fluid.sound_speed", c)?;
        }
        if let Some(pb) = self.background_pressure {
            non_negative("fluid.background_pressure", pb, "must be ≥ 0 (units of c²ρ₀)")?;
        }
        if let Some(alpha) = self.artificial_viscosity {
            non_negative("fluid.artificial_viscosity", alpha, "must be ≥ 0")?;
        }
        if let Some(delta) = self.density_diffusion
            && !(0.0..=1.0).contains(&delta)
        {
            return Err(invalid("fluid.density_diffusion", delta, "must lie in [0, 1] (0.1 is usual)"));
        }
        Ok(())
    }
}

impl Discretisation {
    pub(super) fn validate(&self) -> Result<(), CaseError> {
        positive("discretisation.spacing", self.spacing)?;
        if !(0.5..=2.0).contains(&self.h_over_spacing) {
            return Err(invalid(
                "discretisation.h_over_spacing",
                self.h_over_spacing,
                "must lie in [0.5, 2]",
            ));
        }
        Ok(())
    }

    /// The kernel's reach 3h [m].
    pub fn support(&self) -> Real {
        Quintic::SUPPORT * self.h_over_spacing * self.spacing
    }
}

impl ArtificialStressSpec {
    /// The solver's form of the correction.
    pub fn solver_form(&self) -> crate::sph::ArtificialStress {
        use crate::sph::ArtificialStress;
        let c = self.coefficient;
        match self.form {
            ArtificialStressForm::None => ArtificialStress::None,
            ArtificialStressForm::Monaghan => ArtificialStress::Monaghan { coefficient: c },
            ArtificialStressForm::Principal => ArtificialStress::Principal { coefficient: c },
            ArtificialStressForm::Component => ArtificialStress::Component { b: c },
        }
    }

    pub(super) fn validate(&self) -> Result<(), CaseError> {
        non_negative("artificial_stress.coefficient", self.coefficient, "must be ≥ 0")
    }
}

impl Time {
    pub(super) fn validate(&self) -> Result<(), CaseError> {
        positive("time.end", self.end)?;
        if let Some(dt) = self.dt {
            positive("time.dt", dt)?;
            if dt > self.end {
                return Err(invalid("time.dt", dt, "must not exceed time.end"));
            }
        }
        Ok(())
    }
}

impl Output {
    pub(super) fn validate(&self) -> Result<(), CaseError> {
        positive("output.probe_interval", self.probe_interval)?;
        positive("output.frame_interval", self.frame_interval)?;
        if let Some(t) = self.checkpoint_interval {
            positive("output.checkpoint_interval", t)?;
        }
        for &t in &self.profile_times {
            non_negative("output.profile_times", t, "times must be ≥ 0")?;
        }
        if let Some([x0, y0, x1, y1]) = self.view {
            let ordered = x1 > x0 && y1 > y0 && [x0, y0, x1, y1].iter().all(|v| v.is_finite());
            if !ordered {
                let value = format!("[{x0}, {y0}, {x1}, {y1}]");
                let reason =
                    "must be [x_min, y_min, x_max, y_max] [m], finite, with x_max > x_min and y_max > y_min";
                return Err(invalid("output.view", value, reason));
            }
        }
        Ok(())
    }
}

impl GuardSpec {
    pub(super) fn validate(&self) -> Result<(), CaseError> {
        positive("guard.max_density_deviation", self.max_density_deviation)?;
        if !(self.min_pair_distance >= 0.0 && self.min_pair_distance < 1.0) {
            return Err(invalid("guard.min_pair_distance", self.min_pair_distance, "must lie in [0, 1)"));
        }
        Ok(())
    }
}
