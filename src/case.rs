//! Case files: TOML as the paper gives its parameters (Re, We, β, ε with ρ, L and F or V),
//! validated and converted to physical values in one place ([`Case::physics`]).
//!
//! `--set KEY=VALUE` overrides edit the TOML document before it is parsed, so errors still
//! point at a line.

pub use crate::sph::artificial_stress::PairWeight;
use crate::sph::{ArtificialStress, Quintic, Real};
pub use crate::sph::{Constitutive, WallStress};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A user error in a case: which key, which value, and why it is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CaseError {
    #[error("cannot read case file {path}: {reason}")]
    Read { path: String, reason: String },
    #[error("case file {path}: {message}")]
    Parse { path: String, message: String },
    #[error("--set {0}: expected KEY=VALUE, e.g. model.epsilon=0.1")]
    SetSyntax(String),
    /// A `--set KEY=VALUE` that the case file took without error made the case unreadable.
    #[error("--set {set}: {message}")]
    Override { set: String, message: String },
    #[error("{key} = {value}: {reason}")]
    Invalid { key: String, value: String, reason: String },
}

/// The error of a value out of its range: the key, the value and why.
pub(crate) fn invalid(key: &str, value: impl std::fmt::Display, reason: impl Into<String>) -> CaseError {
    CaseError::Invalid { key: key.into(), value: value.to_string(), reason: reason.into() }
}

/// `[model]`: the rheology in the paper's dimensionless groups.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    pub constitutive: Constitutive,
    /// PTT extensional parameter ε ≥ 0 (ignored by Oldroyd-B and Newtonian).
    pub epsilon: Real,
    /// Weissenberg number We = λ₁U/L > 0.
    pub we: Real,
    /// Reynolds number Re = ρUL/η > 0.
    pub re: Real,
    /// Viscosity ratio β = η_s/η in [0, 1] (a Newtonian fluid is all solvent).
    pub beta: Real,
}

/// `[fluid]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fluid {
    /// Reference density ρ₀ [kg/m³].
    pub density: Real,
    /// Sound speed c [m/s]; default: the 1 % density criterion (physics.md §7).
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
}

/// `[channel]`: planar Poiseuille start-up between walls at y = 0 and y = height, periodic in x.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChannelGeometry {
    /// Periodic length L_x [m].
    pub length: Real,
    /// Wall distance L [m]; the length scale.
    pub height: Real,
    /// Body force per unit mass F along x [m/s²].
    pub body_force: Real,
}

/// `[pipe]`: start-up of flow in a round pipe of radius R, periodic along the axis. Solved in the
/// meridian plane with the axis along x (z = x, r = y): the wall r = R is the line y = R.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PipeGeometry {
    /// Radius R [m]; the length scale.
    pub radius: Real,
    /// Periodic length along the axis [m].
    pub length: Real,
    /// Body force per unit mass F along the axis [m/s²].
    pub body_force: Real,
}

/// Whether a drop is a planar cylinder of liquid or a body of revolution about x = 0.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Symmetry {
    /// A 2-D drop: an endless liquid cylinder lying on the plate (the seed's).
    #[default]
    Planar,
    /// A round drop: axisymmetric about the vertical axis x = 0, only r = x ≥ 0 simulated.
    Axisymmetric,
}

impl std::fmt::Display for Symmetry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Symmetry::Planar => "planar",
            Symmetry::Axisymmetric => "axisymmetric",
        })
    }
}

/// `[drop]`: a round drop falling onto a plate at y = 0.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DropGeometry {
    /// Diameter D [m]; the length scale.
    pub diameter: Real,
    /// Centre at t = 0 [m].
    pub centre: [Real; 2],
    /// Initial velocity [m/s]; |V| is the velocity scale.
    pub velocity: [Real; 2],
    /// Gravity along y [m/s²] (negative: downwards).
    pub gravity: Real,
    /// The plate spans −half_width ≤ x ≤ half_width at y = 0 [m].
    pub plate_half_width: Real,
    /// Planar (default) or axisymmetric about x = 0 (then the centre and velocity have x = 0).
    #[serde(default)]
    pub symmetry: Symmetry,
}

/// `[discretisation]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Discretisation {
    /// Initial particle spacing r₀ [m].
    pub spacing: Real,
    /// Smoothing length h/r₀ (the seed: 0.9).
    #[serde(default = "default_h_ratio")]
    pub h_over_spacing: Real,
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
}

fn default_wall_stress() -> WallStress {
    WallStress::Constitutive
}

impl Default for Walls {
    fn default() -> Self {
        Self { polymer_stress: default_wall_stress() }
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
pub const BYTES_PER_PARTICLE: Real = 2500.0;

/// Where [`available_memory`] reads the memory a run may use.
pub const MEMORY_SOURCE: &str = "MemAvailable of /proc/meminfo, or PTT_SPH_MEMORY=BYTES (K, M, G suffixes)";

/// The memory a run may use [bytes]: `PTT_SPH_MEMORY` when set (e.g. `8G` on a shared machine),
/// else what the system reports available; `None` when neither says.
pub fn available_memory() -> Option<Real> {
    if let Ok(v) = std::env::var("PTT_SPH_MEMORY") {
        let v = v.trim();
        let (digits, unit) = match v.char_indices().last() {
            Some((i, c)) if c.is_ascii_alphabetic() => (&v[..i], c.to_ascii_uppercase()),
            _ => (v, 'B'),
        };
        let factor = match unit {
            'K' => 1e3,
            'M' => 1e6,
            'G' => 1e9,
            _ => 1.0,
        };
        return digits.trim().parse::<Real>().ok().map(|n| n * factor);
    }
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: Real = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// "1.2 MB", "41.3 GB".
fn human_bytes(b: Real) -> String {
    match b {
        b if b >= 1e9 => format!("{:.1} GB", b / 1e9),
        b if b >= 1e6 => format!("{:.1} MB", b / 1e6),
        b => format!("{:.0} kB", b / 1e3),
    }
}

/// The most fluid particles a case may ask for, whatever the machine.
pub const MAX_PARTICLES: Real = 2e7;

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

/// A whole case, parsed and validated: what a case file says, with its one geometry.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(into = "CaseFile")]
pub struct Case {
    /// Short name; names the default output folder.
    pub name: String,
    pub description: String,
    pub model: Model,
    pub fluid: Fluid,
    pub geometry: Geometry,
    pub discretisation: Discretisation,
    pub artificial_stress: ArtificialStressSpec,
    pub walls: Walls,
    pub time: Time,
    pub output: Output,
    pub guard: GuardSpec,
}

/// A case file as written: its geometry is one of three optional tables.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseFile {
    name: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    description: String,
    model: Model,
    fluid: Fluid,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    channel: Option<ChannelGeometry>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    drop: Option<DropGeometry>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pipe: Option<PipeGeometry>,
    discretisation: Discretisation,
    #[serde(default = "no_artificial_stress")]
    artificial_stress: ArtificialStressSpec,
    #[serde(default)]
    walls: Walls,
    time: Time,
    output: Output,
    #[serde(default)]
    guard: GuardSpec,
}

impl TryFrom<CaseFile> for Case {
    type Error = CaseError;

    fn try_from(f: CaseFile) -> Result<Self, CaseError> {
        let geometry = match (f.channel, f.drop, f.pipe) {
            (Some(c), None, None) => Geometry::Channel(c),
            (None, Some(d), None) => Geometry::Drop(d),
            (None, None, Some(p)) => Geometry::Pipe(p),
            (None, None, None) => {
                return Err(invalid(
                    "channel",
                    "missing",
                    "a case needs a [channel], [drop] or [pipe] table",
                ));
            }
            _ => return Err(invalid("channel", "several geometry tables", "a case has one geometry table")),
        };
        Ok(Self {
            name: f.name,
            description: f.description,
            model: f.model,
            fluid: f.fluid,
            geometry,
            discretisation: f.discretisation,
            artificial_stress: f.artificial_stress,
            walls: f.walls,
            time: f.time,
            output: f.output,
            guard: f.guard,
        })
    }
}

impl From<Case> for CaseFile {
    fn from(c: Case) -> Self {
        let (mut channel, mut drop, mut pipe) = (None, None, None);
        match c.geometry {
            Geometry::Channel(g) => channel = Some(g),
            Geometry::Drop(g) => drop = Some(g),
            Geometry::Pipe(g) => pipe = Some(g),
        }
        Self {
            name: c.name,
            description: c.description,
            model: c.model,
            fluid: c.fluid,
            channel,
            drop,
            pipe,
            discretisation: c.discretisation,
            artificial_stress: c.artificial_stress,
            walls: c.walls,
            time: c.time,
            output: c.output,
            guard: c.guard,
        }
    }
}

fn no_artificial_stress() -> ArtificialStressSpec {
    ArtificialStressSpec {
        form: ArtificialStressForm::None,
        coefficient: 0.0,
        pair_weight: PairWeight::Excess,
    }
}

/// The flow geometry of a case: the one of its `[channel]`, `[drop]` or `[pipe]` tables.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    Channel(ChannelGeometry),
    Drop(DropGeometry),
    Pipe(PipeGeometry),
}

impl Geometry {
    pub fn as_drop(&self) -> Option<&DropGeometry> {
        if let Geometry::Drop(d) = self { Some(d) } else { None }
    }

    pub fn as_drop_mut(&mut self) -> Option<&mut DropGeometry> {
        if let Geometry::Drop(d) = self { Some(d) } else { None }
    }
}

/// Physical values derived from the dimensionless groups.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Physics {
    /// Velocity scale U [m/s]: ρFL²/(8η) for the channel, |V| for the drop.
    pub velocity_scale: Real,
    /// Length scale L [m]: the channel height or the drop diameter.
    pub length_scale: Real,
    /// Total viscosity η [Pa·s].
    pub eta: Real,
    /// Solvent viscosity η_s [Pa·s].
    pub eta_s: Real,
    /// Polymer viscosity η_p [Pa·s].
    pub eta_p: Real,
    /// Relaxation time λ₁ [s].
    pub lambda: Real,
    pub epsilon: Real,
    /// Sound speed c [m/s].
    pub sound_speed: Real,
    /// Background pressure p_b [Pa].
    pub background_pressure: Real,
    /// Largest speed expected, used by the 1 % criterion [m/s].
    pub expected_max_speed: Real,
    /// Body force per unit mass [m/s²].
    pub body_force: [Real; 2],
}

/// The stability limits of the time step [s].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TimeStepLimits {
    /// 0.25 h/c.
    pub acoustic: Real,
    /// 0.125 h²ρ/η_s.
    pub viscous: Real,
    /// 0.25 √(h/|F|).
    pub body_force: Real,
    /// 0.1 λ₁.
    pub relaxation: Real,
    /// 0.25 h/√(η_p/(ρλ₁)), the elastic shear-wave crossing time.
    pub elastic: Real,
}

impl TimeStepLimits {
    pub fn min(&self) -> Real {
        [self.acoustic, self.viscous, self.body_force, self.relaxation, self.elastic]
            .into_iter()
            .fold(Real::INFINITY, Real::min)
    }
}

impl Case {
    /// Reads a case file, applies `--set` overrides, parses and validates it.
    pub fn load(path: &Path, overrides: &[String]) -> Result<Case, CaseError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CaseError::Read { path: path.display().to_string(), reason: e.to_string() })?;
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        Self::from_toml(&text, &path.display().to_string(), &stem, overrides)
    }

    /// A case file, or where no file has that path, the built-in case of that name
    /// (`drop_ptt`, `drop_ptt.toml` or `cases/drop_ptt.toml`).
    pub fn open(spec: &str, overrides: &[String]) -> Result<Case, CaseError> {
        let path = Path::new(spec);
        match crate::builtin::find(spec) {
            Some(_) if path.is_file() => Self::load(path, overrides),
            Some(b) => Self::builtin(b.name, overrides),
            None if path.exists() || spec.contains('/') || spec.ends_with(".toml") => {
                Self::load(path, overrides)
            }
            None => Err(CaseError::Read {
                path: spec.into(),
                reason: format!(
                    "no such file, and no built-in case of that name (built in: {})",
                    crate::builtin::names()
                ),
            }),
        }
    }

    /// A built-in case by name, as compiled into the binary (the files of `cases/` at build time).
    pub fn builtin(name: &str, overrides: &[String]) -> Result<Case, CaseError> {
        let b = crate::builtin::find(name).ok_or_else(|| CaseError::Read {
            path: name.into(),
            reason: format!("no built-in case of that name (built in: {})", crate::builtin::names()),
        })?;
        Self::from_toml(b.text, &format!("{} (built in)", b.name), b.name, overrides)
    }

    /// Parses TOML text (`origin` names it in messages; `default_name` fills a missing `name`).
    pub fn from_toml(
        text: &str,
        origin: &str,
        default_name: &str,
        overrides: &[String],
    ) -> Result<Case, CaseError> {
        let parse_err = |message: String| CaseError::Parse { path: origin.into(), message };
        let mut doc: toml_edit::DocumentMut =
            text.parse().map_err(|e: toml_edit::TomlError| parse_err(e.to_string()))?;
        if !doc.contains_key("name") && !default_name.is_empty() {
            doc["name"] = toml_edit::value(default_name);
        }
        // The file alone first, so that its errors keep its line numbers; then each override in
        // turn, so that an error an override brings in names that override.
        let mut file: CaseFile = toml::from_str(&doc.to_string()).map_err(|e| parse_err(e.to_string()))?;
        for o in overrides {
            apply_override(&mut doc, o)?;
            file = toml::from_str(&doc.to_string()).map_err(|e| CaseError::Override {
                set: o.trim().to_string(),
                message: e.message().to_string(),
            })?;
        }
        let case = Case::try_from(file)?;
        case.validate()?;
        Ok(case)
    }

    /// About how many fluid particles the case has: the fluid's area over r₀².
    pub fn fluid_particles(&self) -> Real {
        let area = match &self.geometry {
            Geometry::Channel(c) => c.length * c.height,
            Geometry::Drop(d) if d.symmetry == Symmetry::Axisymmetric => {
                std::f64::consts::PI * 0.125 * d.diameter * d.diameter
            }
            Geometry::Drop(d) => std::f64::consts::PI * 0.25 * d.diameter * d.diameter,
            Geometry::Pipe(p) => p.length * p.radius,
        };
        let r0 = self.discretisation.spacing;
        area / (r0 * r0)
    }

    /// The heap a run of the case needs, estimated from its fluid particles [bytes].
    pub fn memory_estimate(&self) -> Real {
        self.fluid_particles() * BYTES_PER_PARTICLE
    }

    /// Refuses a case whose run would not fit in `available` bytes of memory.
    pub fn check_memory(&self, available: Real) -> Result<(), CaseError> {
        let need = self.memory_estimate();
        if need <= available {
            return Ok(());
        }
        Err(invalid(
            "discretisation.spacing",
            self.discretisation.spacing,
            format!(
                "too fine for this machine: the run needs about {} ({:.3e} particles × {BYTES_PER_PARTICLE:.0} bytes), more than the {} of memory available ({MEMORY_SOURCE})",
                human_bytes(need),
                self.fluid_particles(),
                human_bytes(available),
            ),
        ))
    }

    /// [`Self::check_memory`] against what this machine has ([`available_memory`]; nothing is
    /// refused where it cannot tell).
    pub fn check_machine_memory(&self) -> Result<(), CaseError> {
        available_memory().map_or(Ok(()), |available| self.check_memory(available))
    }

    /// The case as TOML text that `Case::from_toml` reads back.
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(self)
    }

    pub fn constitutive(&self) -> Constitutive {
        self.model.constitutive
    }

    pub fn artificial_stress(&self) -> ArtificialStress {
        let c = self.artificial_stress.coefficient;
        match self.artificial_stress.form {
            ArtificialStressForm::None => ArtificialStress::None,
            ArtificialStressForm::Monaghan => ArtificialStress::Monaghan { coefficient: c },
            ArtificialStressForm::Principal => ArtificialStress::Principal { coefficient: c },
            ArtificialStressForm::Component => ArtificialStress::Component { b: c },
        }
    }

    pub fn smoothing_length(&self) -> Real {
        self.discretisation.h_over_spacing * self.discretisation.spacing
    }

    /// Re, We, β, ε with ρ, L and F (or V) → η, η_s, η_p, λ₁, c, p_b. The only place they are converted.
    pub fn physics(&self) -> Physics {
        let m = &self.model;
        let rho = self.fluid.density;
        let (u, l, eta, force, v_max, p_b_default) = match &self.geometry {
            Geometry::Channel(c) => {
                // Re = ρUL/η with U = ρFL²/(8η) (the steady Newtonian centreline velocity):
                // η = √(ρ²FL³/(8Re)).
                let eta = (rho * rho * c.body_force * c.height.powi(3) / (8.0 * m.re)).sqrt();
                let u = rho * c.body_force * c.height.powi(2) / (8.0 * eta);
                (u, c.height, eta, [c.body_force, 0.0], u, 0.01)
            }
            Geometry::Pipe(p) => {
                // Re = ρUR/η with U = ρFR²/(4η), the steady Newtonian centreline speed (a pipe's
                // Poiseuille flow): η = √(ρ²FR³/(4Re)).
                let eta = (rho * rho * p.body_force * p.radius.powi(3) / (4.0 * m.re)).sqrt();
                let u = rho * p.body_force * p.radius.powi(2) / (4.0 * eta);
                (u, p.radius, eta, [p.body_force, 0.0], u, 0.01)
            }
            Geometry::Drop(d) => {
                let u = (d.velocity[0].powi(2) + d.velocity[1].powi(2)).sqrt();
                let eta = rho * u * d.diameter / m.re;
                // Fastest speed: free fall from the release height onto the plate.
                let fall = (d.centre[1] - 0.5 * d.diameter).max(0.0);
                let v_max = (u * u + 2.0 * d.gravity.abs() * fall).sqrt();
                (u, d.diameter, eta, [0.0, d.gravity], v_max, 0.0)
            }
        };
        let (eta_s, eta_p) = match self.constitutive() {
            Constitutive::Newtonian => (eta, 0.0),
            _ => (m.beta * eta, (1.0 - m.beta) * eta),
        };
        let epsilon = match self.constitutive() {
            Constitutive::PttLinear | Constitutive::PttExponential => m.epsilon,
            _ => 0.0,
        };
        // 1 % density criterion: c² ≥ max(V²/δ, νV/(Lδ), |F|L/δ), δ = 0.01 (Morris 1997).
        let delta = 0.01;
        let f_abs = (force[0].powi(2) + force[1].powi(2)).sqrt();
        let c_auto =
            (v_max * v_max / delta).max(eta / rho * v_max / (l * delta)).max(f_abs * l / delta).sqrt();
        let c = self.fluid.sound_speed.unwrap_or(c_auto);
        let p_b = self.fluid.background_pressure.unwrap_or(p_b_default) * c * c * rho;
        Physics {
            velocity_scale: u,
            length_scale: l,
            eta,
            eta_s,
            eta_p,
            lambda: m.we * l / u,
            epsilon,
            sound_speed: c,
            background_pressure: p_b,
            expected_max_speed: v_max,
            body_force: force,
        }
    }

    pub fn time_step_limits(&self) -> TimeStepLimits {
        let p = self.physics();
        let h = self.smoothing_length();
        let rho = self.fluid.density;
        let f = (p.body_force[0].powi(2) + p.body_force[1].powi(2)).sqrt();
        let polymer = p.eta_p > 0.0;
        TimeStepLimits {
            acoustic: 0.25 * h / p.sound_speed,
            viscous: if p.eta_s > 0.0 { 0.125 * h * h * rho / p.eta_s } else { Real::INFINITY },
            body_force: if f > 0.0 { 0.25 * (h / f).sqrt() } else { Real::INFINITY },
            relaxation: if polymer { 0.1 * p.lambda } else { Real::INFINITY },
            elastic: if polymer { 0.25 * h / (p.eta_p / (rho * p.lambda)).sqrt() } else { Real::INFINITY },
        }
    }

    /// Steps to reach `time.end` (the last one may end just past it).
    pub fn steps(&self) -> u64 {
        (self.time.end / self.dt() - 1e-9).ceil() as u64
    }

    /// The time step in use: the fixed one or the smallest limit.
    pub fn dt(&self) -> Real {
        self.time.dt.unwrap_or_else(|| self.time_step_limits().min())
    }

    /// Checks every value against its accepted range: each table its own, then what depends on
    /// several (the resolution against the geometry, the time step, the particle count).
    pub fn validate(&self) -> Result<(), CaseError> {
        if self.name.is_empty() || self.name.contains(['/', '\\']) {
            return Err(invalid("name", &self.name, "must be a non-empty name without path separators"));
        }
        self.model.validate()?;
        self.fluid.validate()?;
        self.discretisation.validate()?;
        let (r0, support) = (self.discretisation.spacing, self.discretisation.support());
        match &self.geometry {
            Geometry::Channel(c) => {
                periodic_box("channel", ("height", c.height), c.length, c.body_force, r0, support)?
            }
            Geometry::Pipe(p) => {
                periodic_box("pipe", ("radius", p.radius), p.length, p.body_force, r0, support)?
            }
            Geometry::Drop(d) => d.validate(r0)?,
        }
        let particles = self.fluid_particles();
        if !particles.is_finite() || particles > MAX_PARTICLES {
            return Err(invalid(
                "discretisation.spacing",
                r0,
                format!("too fine: about {particles:.3e} particles (the limit is {MAX_PARTICLES:.0e})"),
            ));
        }
        self.artificial_stress.validate()?;
        self.time.validate()?;
        self.output.validate()?;
        self.guard.validate()?;
        let dt = self.dt();
        if !(dt.is_finite() && dt > 0.0) {
            let key = if self.time.dt.is_some() { "time.dt" } else { "discretisation.spacing" };
            return Err(invalid(key, dt, "gives no usable time step (the stability limits underflow)"));
        }
        Ok(())
    }
}

fn positive(key: &str, v: Real) -> Result<(), CaseError> {
    if v.is_finite() && v > 0.0 { Ok(()) } else { Err(invalid(key, v, "must be a finite number > 0")) }
}

fn non_negative(key: &str, v: Real, reason: &str) -> Result<(), CaseError> {
    if v.is_finite() && v >= 0.0 { Ok(()) } else { Err(invalid(key, v, reason)) }
}

impl Model {
    fn validate(&self) -> Result<(), CaseError> {
        non_negative("model.epsilon", self.epsilon, "must be ≥ 0")?;
        positive("model.we", self.we)?;
        positive("model.re", self.re)?;
        if !(0.0..=1.0).contains(&self.beta) {
            return Err(invalid("model.beta", self.beta, "must lie in [0, 1]"));
        }
        if self.beta == 0.0 && self.constitutive != Constitutive::Newtonian {
            return Err(invalid(
                "model.beta",
                self.beta,
                "must be > 0: the solver needs a solvent viscosity (η_s = βη)",
            ));
        }
        Ok(())
    }
}

impl Fluid {
    fn validate(&self) -> Result<(), CaseError> {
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
        Ok(())
    }
}

impl Discretisation {
    fn validate(&self) -> Result<(), CaseError> {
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
    fn support(&self) -> Real {
        Quintic::SUPPORT * self.h_over_spacing * self.spacing
    }
}

impl DropGeometry {
    fn validate(&self, r0: Real) -> Result<(), CaseError> {
        positive("drop.diameter", self.diameter)?;
        positive("drop.plate_half_width", self.plate_half_width)?;
        if !self.gravity.is_finite() {
            return Err(invalid("drop.gravity", self.gravity, "must be finite"));
        }
        let speed = (self.velocity[0].powi(2) + self.velocity[1].powi(2)).sqrt();
        if !(speed.is_finite() && speed > 0.0) {
            return Err(invalid(
                "drop.velocity",
                format!("{:?}", self.velocity),
                "must be non-zero: |V| is the velocity scale of Re and We",
            ));
        }
        if self.diameter < 8.0 * r0 {
            return Err(invalid(
                "discretisation.spacing",
                r0,
                format!("too coarse: the drop diameter {} needs at least 8 spacings", self.diameter),
            ));
        }
        let radius = 0.5 * self.diameter;
        if self.centre[1] - radius < r0 {
            return Err(invalid(
                "drop.centre",
                format!("{:?}", self.centre),
                "the drop must start above the plate (centre y − D/2 ≥ r0)",
            ));
        }
        if self.symmetry == Symmetry::Axisymmetric && (self.centre[0] != 0.0 || self.velocity[0] != 0.0) {
            return Err(invalid(
                "drop.symmetry",
                self.symmetry,
                format!(
                    "an axisymmetric drop lies on the axis x = 0: centre and velocity need x = 0 (they are {:?}, {:?})",
                    self.centre, self.velocity
                ),
            ));
        }
        if self.centre[0].abs() + radius > self.plate_half_width {
            return Err(invalid(
                "drop.centre",
                format!("{:?}", self.centre),
                format!("the drop does not fit over the plate |x| ≤ {}", self.plate_half_width),
            ));
        }
        Ok(())
    }
}

impl ArtificialStressSpec {
    fn validate(&self) -> Result<(), CaseError> {
        non_negative("artificial_stress.coefficient", self.coefficient, "must be ≥ 0")
    }
}

impl Time {
    fn validate(&self) -> Result<(), CaseError> {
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
    fn validate(&self) -> Result<(), CaseError> {
        positive("output.probe_interval", self.probe_interval)?;
        positive("output.frame_interval", self.frame_interval)?;
        if let Some(t) = self.checkpoint_interval {
            positive("output.checkpoint_interval", t)?;
        }
        for &t in &self.profile_times {
            non_negative("output.profile_times", t, "times must be ≥ 0")?;
        }
        Ok(())
    }
}

impl GuardSpec {
    fn validate(&self) -> Result<(), CaseError> {
        positive("guard.max_density_deviation", self.max_density_deviation)?;
        if !(self.min_pair_distance >= 0.0 && self.min_pair_distance < 1.0) {
            return Err(invalid("guard.min_pair_distance", self.min_pair_distance, "must lie in [0, 1)"));
        }
        Ok(())
    }
}

/// Checks a periodic box (the channel, the pipe): positive sizes and force, a cross-section
/// (`across`: the height or the radius) of at least 8 spacings, whole numbers of spacings, and a
/// periodic length of at least twice the kernel support.
fn periodic_box(
    table: &str,
    across: (&str, Real),
    length: Real,
    body_force: Real,
    r0: Real,
    support: Real,
) -> Result<(), CaseError> {
    let (across_name, across) = across;
    positive(&format!("{table}.{across_name}"), across)?;
    positive(&format!("{table}.length"), length)?;
    positive(&format!("{table}.body_force"), body_force)?;
    if across / r0 < 8.0 - 1e-9 {
        return Err(invalid(
            "discretisation.spacing",
            r0,
            format!("too coarse: the {table} {across_name} {across} needs at least 8 spacings"),
        ));
    }
    for (name, len) in [(across_name, across), ("length", length)] {
        let n = len / r0;
        if (n - n.round()).abs() > 1e-6 * n.max(1.0) {
            return Err(invalid(
                &format!("{table}.{name}"),
                len,
                format!("must be a whole number of spacings (r0 = {r0}); it is {n:.4}"),
            ));
        }
    }
    if length < 2.0 * support {
        return Err(invalid(
            &format!("{table}.length"),
            length,
            format!("must be at least twice the kernel support 3h = {support:.4} m"),
        ));
    }
    Ok(())
}

/// Applies one `KEY=VALUE` override: VALUE is read as a TOML value (number, string, bool, array),
/// and as a plain string when it is none of those (so `model.constitutive=oldroyd-b` works).
fn apply_override(doc: &mut toml_edit::DocumentMut, o: &str) -> Result<(), CaseError> {
    let (key, raw) = o.split_once('=').ok_or_else(|| CaseError::SetSyntax(o.into()))?;
    let key = key.trim();
    let parts: Vec<&str> = key.split('.').map(str::trim).collect();
    if key.is_empty() || parts.iter().any(|p| p.is_empty()) {
        return Err(CaseError::SetSyntax(o.into()));
    }
    let value: toml_edit::Value = raw.trim().parse().unwrap_or_else(|_| raw.trim().into());
    let mut table = doc.as_table_mut();
    for part in &parts[..parts.len() - 1] {
        let entry = table.entry(part).or_insert_with(|| toml_edit::Item::Table(toml_edit::Table::new()));
        table = entry.as_table_mut().ok_or_else(|| invalid(key, raw, format!("`{part}` is not a table")))?;
    }
    table[parts[parts.len() - 1]] = toml_edit::Item::Value(value);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const CHANNEL: &str = r#"
        name = "t"
        [model]
        constitutive = "oldroyd-b"
        epsilon = 0.0
        we = 0.1
        re = 0.1
        beta = 0.1
        [fluid]
        density = 1.0
        sound_speed = 10.0
        [channel]
        length = 0.2
        height = 1.0
        body_force = 1.0
        [discretisation]
        spacing = 0.02
        [time]
        end = 1.0
        [output]
        probe_interval = 0.01
        frame_interval = 0.1
    "#;

    #[test]
    fn seed_channel_physics() {
        // physics.md §0: η = 1.118034, η_s = 0.111803, η_p = 1.006231, λ₁ = 0.894427, U = 0.111803.
        let c = Case::from_toml(CHANNEL, "t", "t", &[]).unwrap();
        let p = c.physics();
        for (got, want) in [
            (p.eta, 1.118034),
            (p.eta_s, 0.111803),
            (p.eta_p, 1.006231),
            (p.lambda, 0.894427),
            (p.velocity_scale, 0.111803),
        ] {
            assert!((got - want).abs() < 1e-6, "{got} vs {want}");
        }
        assert!((p.background_pressure - 1.0).abs() < 1e-12); // 0.01 c²ρ₀ with c = 10
    }

    #[test]
    fn a_case_survives_its_own_toml() {
        let c = Case::from_toml(CHANNEL, "t", "t", &["model.epsilon=0.2".into()]).unwrap();
        let again = Case::from_toml(&c.to_toml().unwrap(), "saved", "", &[]).unwrap();
        assert_eq!(c, again);
    }

    #[test]
    fn overrides_reach_their_keys() {
        let set = |s: &str| vec![s.to_string()];
        let c = Case::from_toml(CHANNEL, "t", "t", &set("model.constitutive=ptt-linear")).unwrap();
        assert_eq!(c.model.constitutive, Constitutive::PttLinear);
        let c = Case::from_toml(CHANNEL, "t", "t", &set("time.dt=1e-4")).unwrap();
        assert_eq!(c.time.dt, Some(1e-4));
        let e = Case::from_toml(CHANNEL, "t", "t", &set("model.beta=1.5")).unwrap_err();
        assert!(e.to_string().contains("model.beta"), "{e}");
        let e = Case::from_toml(CHANNEL, "t", "t", &set("model.colour=3")).unwrap_err();
        assert!(e.to_string().contains("colour"), "{e}");
    }

    #[test]
    fn an_override_error_names_the_override_and_the_keys_allowed() {
        // The bad key came from the command line: the message says so and lists the table's keys,
        // with no line number of the file (whose lines are fine).
        let sets = vec!["model.re=5".to_string(), "model.nope=1".to_string()];
        let e = Case::from_toml(CHANNEL, "t", "t", &sets).unwrap_err().to_string();
        assert!(e.starts_with("--set model.nope=1: unknown field `nope`"), "{e}");
        assert!(e.contains("constitutive") && e.contains("beta") && !e.contains("line"), "{e}");
        let e = Case::from_toml(CHANNEL, "t", "t", &["fluid.density=dense".into()]).unwrap_err().to_string();
        assert!(e.starts_with("--set fluid.density=dense: "), "{e}");
        // An error of the file itself keeps the file's name and line.
        let broken = CHANNEL.replace("we = 0.1", "we = 0.1\n        wee = 2");
        let e =
            Case::from_toml(&broken, "cases/x.toml", "t", &["model.re=5".into()]).unwrap_err().to_string();
        assert!(e.starts_with("case file cases/x.toml:") && e.contains("line") && e.contains("wee"), "{e}");
    }
}
