//! Flows as units. Each flow — a channel, a round pipe, a drop onto a plate — is one module behind
//! the [`Flow`] trait: its case-file table and validation, the particles and walls it starts from,
//! its scales, its probes and their reference solution, how it is shown and plotted. A case holds
//! its flow as a `dyn Flow`; nothing outside this module names a flow kind except [`FLOWS`], the
//! registration of the flows a case file can name.
//!
//! Adding a flow: a module with a table struct (serde, `deny_unknown_fields`) implementing
//! [`Flow`], one line in [`FLOWS`], and a case file in `cases/` (docs/method.md, "Adding a flow").

pub mod channel;
pub mod drop;
pub mod pipe;

use crate::analysis::Table;
use crate::analysis::probes::{ProbeRow, Reference};
use crate::check::{CaseError, invalid, positive};
use crate::models::Rheology;
use crate::sph::{Axisymmetry, PeriodicX, Real, Solver, Wall};
use glam::DVec2;
use std::any::Any;
use std::sync::Arc;

/// A flow of a case: geometry, boundaries, scales, probes and presentation.
pub trait Flow: std::fmt::Debug + Send + Sync + Any {
    /// The case-file table it is read from (`channel`): the flow's name.
    fn table(&self) -> &'static str;

    /// Its table's values as a case file writes them.
    fn to_table(&self) -> toml::Table;

    /// The concrete flow, for code that knows which flow it holds (tests).
    fn as_any(&self) -> &dyn Any;

    /// Checks the table's values, and the resolution `spacing` r₀ (kernel reach `support` = 3h)
    /// against the geometry.
    fn validate(&self, spacing: Real, support: Real) -> Result<(), CaseError>;

    /// U, L, η and the body force of a fluid of `density` at Reynolds number `re`.
    fn scales(&self, density: Real, re: Real) -> Scales;

    /// Area of the fluid in the plane of the run [m²] (the meridian half of a round body).
    fn fluid_area(&self) -> Real;

    /// Whether the run is axisymmetric (the plane is a meridian half-plane).
    fn axisymmetric(&self) -> bool {
        false
    }

    /// The initial particles and the boundaries at spacing r₀ and density ρ₀.
    fn setup(&self, spacing: Real, density: Real) -> Setup;

    /// The exact or reference solution a run of this flow is compared with, if there is one, for
    /// walls with Navier slip length `slip_length` [m] (0: no slip).
    fn reference(&self, density: Real, rheology: Rheology, slip_length: Real) -> Option<Reference> {
        let _ = (density, rheology, slip_length);
        None
    }

    /// One row of `probes.csv` for the current state.
    fn probes(&self, solver: &Solver, reference: Option<&Reference>) -> ProbeRow;

    /// The distance from y = 0 across which `profiles.csv` samples the flow (a channel's height,
    /// a pipe's radius); `None` where the flow has no profiles.
    fn profile_span(&self) -> Option<Real> {
        None
    }

    /// The world rectangle the flow is shown in (lower-left, upper-right) [m].
    fn view_box(&self) -> (DVec2, DVec2);

    /// Whether the explorer's view follows the fluid (a drop), rather than showing the whole box.
    fn view_follows_fluid(&self) -> bool {
        false
    }

    /// The explorer's plots of a run of this flow.
    fn plots(&self) -> &'static [Plot];

    /// The probe column a sweep plots against time, with its axis label.
    fn main_quantity(&self) -> (&'static str, &'static str);

    /// What a sweep's results table reports of a finished run, read from its probe rows; `u` is the
    /// velocity scale U and `r0` the spacing of the run's case.
    fn results(&self, probes: &Table, u: Real, r0: Real) -> Vec<Measure>;

    /// The explorer's range for the resolution slider r₀ [m].
    fn spacing_range(&self) -> (Real, Real);

    /// Case keys the explorer offers as switches (a drop's symmetry), with their values.
    fn switches(&self) -> &'static [Switch] {
        &[]
    }
}

/// The scales and body force a flow gives its fluid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scales {
    /// Velocity scale U [m/s].
    pub velocity: Real,
    /// Length scale L [m].
    pub length: Real,
    /// Total viscosity η that the Reynolds number gives [Pa·s].
    pub eta: Real,
    /// Body force per unit mass [m/s²].
    pub body_force: [Real; 2],
    /// The largest speed expected, for the sound speed's 1 % criterion [m/s].
    pub expected_max_speed: Real,
    /// Background pressure in units of c²ρ₀ when the case gives none.
    pub background_pressure: Real,
}

/// The particles and boundaries a run starts from.
#[derive(Clone, Debug)]
pub struct Setup {
    pub x: Vec<DVec2>,
    pub v: Vec<DVec2>,
    /// The area of each particle in the meridian plane (axisymmetric runs), for its ring mass.
    pub areas: Option<Vec<Real>>,
    pub walls: Vec<Wall>,
    pub periodic: Option<PeriodicX>,
    pub axisymmetry: Option<Axisymmetry>,
    /// The box the fluid must stay in (the divergence guard's).
    pub domain: (DVec2, DVec2),
}

/// One of the explorer's plots: its label and the probe columns drawn in it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plot {
    pub id: &'static str,
    /// The y-axis label.
    pub label: &'static str,
    /// (legend suffix, probe column) of each line.
    pub lines: &'static [(&'static str, &'static str)],
    /// The probe column of a reference curve drawn dashed, if the run has it.
    pub reference: Option<&'static str>,
}

/// One result of a run in a sweep's results table (`results.csv`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measure {
    /// Its column in results.csv.
    pub name: &'static str,
    pub value: Real,
    /// The axis label where the sweep plots it against each varied parameter.
    pub plot: Option<&'static str>,
}

impl Measure {
    fn new(name: &'static str, value: Option<Real>) -> Self {
        Self { name, value: value.unwrap_or(Real::NAN), plot: None }
    }
    fn plotted(self, label: &'static str) -> Self {
        Self { plot: Some(label), ..self }
    }
}

/// The start-up of a channel or a pipe: the largest u at point 2 and its time, the steady (last)
/// value, the overshoot u_max/u_steady − 1, and the largest and last |u_p2 − u_p2_ref| in units of U.
fn start_up_results(probes: &Table, u: Real) -> Vec<Measure> {
    let (t, up) = (probes.column("t").unwrap_or_default(), probes.column("u_p2").unwrap_or_default());
    let peak = t.iter().zip(&up).filter(|(_, v)| v.is_finite()).max_by(|a, b| a.1.total_cmp(b.1));
    let steady = up.last().copied();
    let errors: Vec<Real> = probes.xy("u_p2", "u_p2_ref").iter().map(|(a, b)| (a - b).abs() / u).collect();
    let overshoot = peak.zip(steady).map(|((_, max), s)| max / s - 1.0);
    vec![
        Measure::new("u_max", peak.map(|p| *p.1)),
        Measure::new("u_max_t", peak.map(|p| *p.0)),
        Measure::new("u_steady", steady).plotted("steady u at point 2 [m/s]"),
        Measure::new("overshoot", overshoot).plotted("overshoot u_max/u_steady − 1"),
        Measure::new("error_max_U", errors.iter().copied().reduce(Real::max))
            .plotted("max |u_p2 − reference| / U"),
        Measure::new("error_final_U", errors.last().copied()),
    ]
}

/// The probe columns the explorer plots, in the order of the plots: each plot's lines, then its
/// reference.
pub fn plotted_columns(plots: &[Plot]) -> Vec<&'static str> {
    plots.iter().flat_map(|p| p.lines.iter().map(|(_, c)| *c).chain(p.reference)).collect()
}

/// A case key the explorer offers as a radio button group, e.g. `drop.symmetry`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Switch {
    pub key: &'static str,
    pub label: &'static str,
    /// (value, button text, tooltip).
    pub values: &'static [(&'static str, &'static str, &'static str)],
}

/// A flow a case file can name: its table, how it is read, and the shipped cases of it that the
/// explorer offers as buttons.
pub struct FlowKind {
    pub table: &'static str,
    pub parse: fn(toml::Table) -> Result<Arc<dyn Flow>, String>,
    pub buttons: &'static [CaseButton],
}

/// A shipped case as an explorer button: its label, the built-in case and the overrides it opens
/// with (a resolution that runs at interactive speed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CaseButton {
    pub label: &'static str,
    pub case: &'static str,
    pub sets: &'static [&'static str],
}

/// Every flow a case file can name: one line per flow.
pub const FLOWS: &[FlowKind] = &[
    FlowKind { table: "drop", parse: parse::<drop::Drop>, buttons: &drop::BUTTONS },
    FlowKind { table: "channel", parse: parse::<channel::Channel>, buttons: &channel::BUTTONS },
    FlowKind { table: "pipe", parse: parse::<pipe::Pipe>, buttons: &pipe::BUTTONS },
];

/// Reads a flow's table into its struct.
fn parse<F: Flow + serde::de::DeserializeOwned>(table: toml::Table) -> Result<Arc<dyn Flow>, String> {
    let flow: F = table.try_into().map_err(|e: toml::de::Error| e.message().to_string())?;
    Ok(Arc::new(flow))
}

/// A flow's table as TOML values, through its serde form.
fn table_of(value: &impl serde::Serialize) -> toml::Table {
    toml::Table::try_from(value).unwrap_or_default()
}

/// The names of the flow tables, for messages.
pub fn tables() -> String {
    FLOWS.iter().map(|k| format!("[{}]", k.table)).collect::<Vec<_>>().join(", ")
}

/// The plots of a flow probed on two lines (channel, pipe): u at point 2 with its reference, and
/// τ_xy at points 1 and 2.
pub(crate) const LINE_PLOTS: [Plot; 2] = [
    Plot { id: "velocity", label: "u at point 2 [m/s]", lines: &[("", "u_p2")], reference: Some("u_p2_ref") },
    Plot {
        id: "tau",
        label: "τxy at points 1 and 2 [Pa]",
        lines: &[("point 1", "tau_xy_p1"), ("point 2", "tau_xy_p2")],
        reference: None,
    },
];

/// Checks a periodic box (the channel, the pipe): positive sizes and force, a cross-section
/// (`across`: the height or the radius) of at least 8 spacings, whole numbers of spacings, and a
/// periodic length of at least twice the kernel support.
pub(crate) fn periodic_box(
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
