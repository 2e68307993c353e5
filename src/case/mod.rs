//! Case files: TOML as the paper gives its parameters (Re, We, β, ε with ρ, L and F or V), parsed
//! once into a validated [`Case`] whose physical values ([`Case::physics`]) are derived at load.
//!
//! `--set KEY=VALUE` overrides edit the TOML document before it is parsed, so errors still
//! point at a line. A case is never changed in place: [`Case::with_overrides`] parses an edited
//! copy and returns the error of a bad edit.

mod file;
mod physics;
mod tables;

pub use crate::check::CaseError;
use crate::check::invalid;
use crate::flow::Flow;
use crate::models::Rheology;
pub use crate::models::{Constitutive, ModelFile};
pub use crate::sph::WallStress;
use crate::sph::{HoopContinuity, Real, Smoothing};
use file::{CaseFile, apply_override};
use glam::DVec2;
pub use physics::{Physics, TimeStepLimits};
use std::path::Path;
use std::sync::Arc;
pub use tables::{
    ArtificialStressForm, ArtificialStressSpec, Discretisation, Fluid, GuardSpec, Output, PairWeight, Time,
    Walls,
};

/// The most fluid particles a case may ask for, whatever the machine.
pub const MAX_PARTICLES: Real = 2e7;

/// A whole case, parsed and validated: what a case file says, with its one flow, and the physical
/// values derived from it.
#[derive(Clone, Debug)]
pub struct Case {
    name: String,
    description: String,
    model: ModelFile,
    fluid: Fluid,
    flow: Arc<dyn Flow>,
    discretisation: Discretisation,
    artificial_stress: ArtificialStressSpec,
    walls: Walls,
    time: Time,
    output: Output,
    guard: GuardSpec,
    rheology: Rheology,
    physics: Physics,
    dt: Real,
    /// What the case gives that its model does not use (see [`ModelFile::validate`]).
    warnings: Vec<String>,
}

impl PartialEq for Case {
    fn eq(&self, other: &Self) -> bool {
        let flows = self.flow.table() == other.flow.table() && self.flow.to_table() == other.flow.to_table();
        flows
            && (&self.name, &self.description, &self.model, &self.fluid, &self.discretisation)
                == (&other.name, &other.description, &other.model, &other.fluid, &other.discretisation)
            && (&self.artificial_stress, &self.walls, &self.time, &self.output, &self.guard)
                == (&other.artificial_stress, &other.walls, &other.time, &other.output, &other.guard)
    }
}

impl serde::Serialize for Case {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.file().serialize(s)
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
        // serde's errors come whole (with the line) for the file and as their message alone for
        // an override (whose error is at no line of the file).
        let read = |doc: &toml_edit::DocumentMut, whole: bool| -> Result<(CaseFile, Arc<dyn Flow>), String> {
            let parsed: Result<CaseFile, _> = toml::from_str(&doc.to_string());
            let mut file = parsed.map_err(|e| if whole { e.to_string() } else { e.message().to_string() })?;
            let flow = file.take_flow()?;
            Ok((file, flow))
        };
        let mut parsed = read(&doc, true).map_err(parse_err)?;
        for o in overrides {
            apply_override(&mut doc, o)?;
            parsed = read(&doc, false)
                .map_err(|message| CaseError::Override { set: o.trim().to_string(), message })?;
        }
        let (file, flow) = parsed;
        Self::new(file, flow)
    }

    /// The case of a file's other tables with `flow` as its flow: for flows that no case file can
    /// name (a test's), whose TOML carries no flow table.
    pub fn with_flow(text: &str, flow: Arc<dyn Flow>) -> Result<Case, CaseError> {
        let parse_err = |message: String| CaseError::Parse { path: "the given text".into(), message };
        let mut file: CaseFile = toml::from_str(text).map_err(|e| parse_err(e.to_string()))?;
        if !file.flow.is_empty() {
            return Err(parse_err("the text has a flow table; the flow is given".into()));
        }
        file.flow.clear();
        Self::new(file, flow)
    }

    /// This case with `KEY=VALUE` edits, parsed and validated as a case file is; the error names
    /// the edit that is refused and why.
    pub fn with_overrides(&self, overrides: &[String]) -> Result<Case, CaseError> {
        let text = self.to_toml().map_err(|e| invalid("case", &self.name, e.to_string()))?;
        Self::from_toml(&text, &format!("case {}", self.name), "", overrides)
    }

    fn new(f: CaseFile, flow: Arc<dyn Flow>) -> Result<Case, CaseError> {
        let warnings = f.model.validate()?;
        let scales = flow.scales(f.fluid.density, f.model.re);
        let rheology = f.model.law(scales.eta, scales.length / scales.velocity);
        let physics = Physics::of(&rheology, &f.fluid, scales);
        let mut case = Case {
            name: f.name,
            description: f.description,
            model: f.model,
            fluid: f.fluid,
            flow,
            discretisation: f.discretisation,
            artificial_stress: f.artificial_stress,
            walls: f.walls,
            time: f.time,
            output: f.output,
            guard: f.guard,
            rheology,
            physics,
            dt: 0.0,
            warnings,
        };
        case.dt = case.time.dt.unwrap_or_else(|| case.time_step_limits().min());
        case.validate()?;
        Ok(case)
    }

    /// The case as its file writes it.
    fn file(&self) -> CaseFile {
        CaseFile {
            name: self.name.clone(),
            description: self.description.clone(),
            model: self.model.clone(),
            fluid: self.fluid.clone(),
            flow: Default::default(),
            discretisation: self.discretisation.clone(),
            artificial_stress: self.artificial_stress.clone(),
            walls: self.walls.clone(),
            time: self.time.clone(),
            output: self.output.clone(),
            guard: self.guard.clone(),
        }
        .with_flow(self.flow.as_ref())
    }

    /// The case as TOML text that `Case::from_toml` reads back.
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(&self.file())
    }

    /// Short name; names the default output folder.
    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn description(&self) -> &str {
        &self.description
    }

    /// `[model]`: the rheology in the paper's dimensionless groups.
    pub fn model(&self) -> &ModelFile {
        &self.model
    }

    pub fn constitutive(&self) -> Constitutive {
        self.model.constitutive
    }

    pub fn fluid(&self) -> &Fluid {
        &self.fluid
    }

    /// The case's flow: geometry, boundaries, probes.
    pub fn flow(&self) -> &dyn Flow {
        self.flow.as_ref()
    }

    pub fn discretisation(&self) -> &Discretisation {
        &self.discretisation
    }

    pub fn artificial_stress(&self) -> &ArtificialStressSpec {
        &self.artificial_stress
    }

    pub fn walls(&self) -> &Walls {
        &self.walls
    }

    pub fn time(&self) -> &Time {
        &self.time
    }

    pub fn output(&self) -> &Output {
        &self.output
    }

    /// The world box (lower-left, upper-right) the frames show: `output.view`, else the flow's.
    pub fn view_box(&self) -> (DVec2, DVec2) {
        match self.output.view {
            Some([x0, y0, x1, y1]) => (DVec2::new(x0, y0), DVec2::new(x1, y1)),
            None => self.flow().view_box(),
        }
    }

    pub fn guard(&self) -> &GuardSpec {
        &self.guard
    }

    /// Re, We, β, ε with ρ, L and F (or V) → η, η_s, η_p, λ₁, c, p_b (derived once, at load).
    pub fn physics(&self) -> Physics {
        self.physics
    }

    /// The rheology in physical units, as the solver and the reference solutions take it.
    pub fn rheology(&self) -> Rheology {
        self.rheology
    }

    /// The keys the case gives that its model does not use, as warnings to show.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    pub fn smoothing_length(&self) -> Real {
        self.discretisation.h_over_spacing * self.discretisation.spacing
    }

    pub fn time_step_limits(&self) -> TimeStepLimits {
        self.physics.time_step_limits(self.smoothing_length(), self.fluid.density)
    }

    /// The time step in use: the fixed one or the smallest limit.
    pub fn dt(&self) -> Real {
        self.dt
    }

    /// Steps to reach `time.end` (the last one may end just past it).
    pub fn steps(&self) -> u64 {
        (self.time.end / self.dt() - 1e-9).ceil() as u64
    }

    /// About how many fluid particles the case has: the fluid's area over r₀².
    pub fn fluid_particles(&self) -> Real {
        let r0 = self.discretisation.spacing;
        self.flow.fluid_area() / (r0 * r0)
    }

    /// The heap a run of the case needs, estimated from its fluid particles [bytes].
    pub fn memory_estimate(&self) -> Real {
        self.fluid_particles() * crate::memory::BYTES_PER_PARTICLE
    }

    /// Refuses a case whose run would not fit in `available` bytes of memory.
    pub fn check_memory(&self, available: Real) -> Result<(), CaseError> {
        use crate::memory::{BYTES_PER_PARTICLE, MEMORY_SOURCE, human_bytes};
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

    /// [`Self::check_memory`] against what this machine has ([`crate::memory::available_memory`];
    /// nothing is refused where it cannot tell).
    pub fn check_machine_memory(&self) -> Result<(), CaseError> {
        crate::memory::available_memory().map_or(Ok(()), |available| self.check_memory(available))
    }

    /// Checks every value against its accepted range: each table its own, then what depends on
    /// several (the resolution against the geometry, the time step, the particle count).
    fn validate(&self) -> Result<(), CaseError> {
        if self.name.is_empty() || self.name.contains(['/', '\\']) {
            return Err(invalid("name", &self.name, "must be a non-empty name without path separators"));
        }
        self.fluid.validate()?;
        self.discretisation.validate()?;
        let r0 = self.discretisation.spacing;
        self.flow.validate(r0, self.discretisation.support())?;
        if self.discretisation.smoothing == Smoothing::Local && !self.flow.axisymmetric() {
            let reason = "`local` follows each ring's plane area: it needs an axisymmetric flow (a round drop or a pipe)";
            return Err(invalid("discretisation.smoothing", Smoothing::Local, reason));
        }
        if self.discretisation.hoop_continuity == HoopContinuity::Kernel && !self.flow.axisymmetric() {
            let reason = "a planar flow has no hoop part: `kernel` needs an axisymmetric flow (a round drop or a pipe)";
            return Err(invalid("discretisation.hoop_continuity", HoopContinuity::Kernel, reason));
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
        self.walls.validate()?;
        self.time.validate()?;
        self.output.validate()?;
        self.guard.validate()?;
        let dt = self.dt();
        if !(dt.is_finite() && dt > 0.0) {
            let key = if self.time.dt.is_some() { "time.dt" } else { "discretisation.spacing" };
            let l = self.time_step_limits();
            return Err(invalid(
                key,
                dt,
                format!(
                    "gives no usable time step: the stability limits underflow (acoustic {:.1e} s, viscous {:.1e} s, \
                     body force {:.1e} s, relaxation {:.1e} s, elastic {:.1e} s); check the flow's speed and force scales",
                    l.acoustic, l.viscous, l.body_force, l.relaxation, l.elastic
                ),
            ));
        }
        Ok(())
    }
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
        // docs/validation.md, "Reference solutions": η = 1.118034, η_s = 0.111803, η_p = 1.006231, λ₁ = 0.894427, U = 0.111803.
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
    fn the_frames_show_the_flow_box_or_the_output_view() {
        let c = Case::from_toml(CHANNEL, "t", "t", &[]).unwrap();
        assert_eq!(c.view_box(), c.flow().view_box());
        let c = Case::from_toml(CHANNEL, "t", "t", &["output.view=[-0.1, 0.0, 0.2, 0.5]".into()]).unwrap();
        assert_eq!(c.view_box(), (DVec2::new(-0.1, 0.0), DVec2::new(0.2, 0.5)));
        for bad in ["[0.2, 0.0, 0.1, 0.5]", "[0.0, 0.5, 0.2, 0.5]", "[0.0, 0.0, inf, 0.5]"] {
            let e = Case::from_toml(CHANNEL, "t", "t", &[format!("output.view={bad}")]).unwrap_err();
            assert!(e.to_string().contains("output.view") && e.to_string().contains("x_max > x_min"), "{e}");
        }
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
