//! `[pipe]`: start-up of flow in a round pipe of radius R, periodic along the axis. Solved in the
//! meridian plane with the axis along x (z = x, r = y): the wall r = R is the line y = R. Probes
//! keep the channel's names: point 2 on the axis, point 1 at r = R/2, τ_xy = τ_rz.

use super::periodic_box;
use super::{CaseButton, Flow, Measure, Plot, Scales, Setup, table_of};
use crate::analysis::Table;
use crate::analysis::analytical::{LineFlow, LineReference};
use crate::analysis::pipe::Pipe as Exact;
use crate::analysis::probes::{self, ProbeRow, Reference};
use crate::check::CaseError;
use crate::models::{Constitutive, Rheology};
use crate::sph::{Axisymmetry, DeviatorForm, PeriodicX, Real, Solver, Wall};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The explorer's pipe button.
pub const BUTTONS: [CaseButton; 1] = [CaseButton { label: "Pipe", case: "pipe_ptt", sets: &[] }];

/// The pipe's table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pipe {
    /// Radius R [m]; the length scale.
    pub radius: Real,
    /// Periodic length along the axis [m].
    pub length: Real,
    /// Body force per unit mass F along the axis [m/s²].
    pub body_force: Real,
}

impl Flow for Pipe {
    fn table(&self) -> &'static str {
        "pipe"
    }

    fn to_table(&self) -> toml::Table {
        table_of(self)
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn validate(&self, spacing: Real, support: Real) -> Result<(), CaseError> {
        periodic_box("pipe", ("radius", self.radius), self.length, self.body_force, spacing, support)
    }

    /// Re = ρUR/η with U = ρFR²/(4η), the steady Newtonian centreline speed of a pipe's
    /// Poiseuille flow: η = √(ρ²FR³/(4Re)).
    fn scales(&self, density: Real, re: Real) -> Scales {
        let (rho, f, r) = (density, self.body_force, self.radius);
        let eta = (rho * rho * f * r.powi(3) / (4.0 * re)).sqrt();
        let u = rho * f * r.powi(2) / (4.0 * eta);
        Scales {
            velocity: u,
            length: r,
            eta,
            body_force: [f, 0.0],
            expected_max_speed: u,
            background_pressure: 0.01,
        }
    }

    fn fluid_area(&self) -> Real {
        self.length * self.radius
    }

    fn axisymmetric(&self) -> bool {
        true
    }

    /// Fluid on the lattice ((i + ½)r₀, (j + ½)r₀), so the axis ghosts continue it across r = 0 and
    /// the wall's mirrors across r = R. The wall has mirrors only: a dummy row on r = R would sit
    /// half a spacing from the last fluid row and from its mirror, and it put the centreline 7 % of
    /// U off the exact solution at t = 0.75 (0.45 % without it; docs/axisymmetric.md).
    fn setup(&self, spacing: Real, _density: Real) -> Setup {
        let r0 = spacing;
        let nx = (self.length / r0).round() as usize;
        let nr = (self.radius / r0).round() as usize;
        let x: Vec<DVec2> = (0..nr)
            .flat_map(|j| (0..nx).map(move |i| DVec2::new((i as Real + 0.5) * r0, (j as Real + 0.5) * r0)))
            .collect();
        let wall =
            Wall { y: self.radius, side: -1.0, x_range: None, velocity: DVec2::ZERO, particles: Vec::new() };
        Setup {
            v: vec![DVec2::ZERO; x.len()],
            areas: Some(vec![r0 * r0; x.len()]),
            x,
            walls: vec![wall],
            periodic: Some(PeriodicX { x_min: 0.0, length: self.length }),
            axisymmetry: Some(Axisymmetry {
                radial: DVec2::Y,
                min_radius: 0.5 * r0,
                deviator: DeviatorForm::Hoop,
            }),
            domain: (DVec2::new(-self.length, 0.0), DVec2::new(2.0 * self.length, self.radius)),
        }
    }

    /// The Bessel-mode sum of Waters & King's pipe case (Oldroyd-B, Newtonian); no exact transient
    /// exists for the other models in a pipe, nor for a wall with slip: the cylindrical method of lines.
    fn reference(&self, density: Real, rheology: Rheology, slip_length: Real) -> Option<Reference> {
        Some(match rheology.model() {
            Constitutive::Newtonian | Constitutive::OldroydB if slip_length == 0.0 => {
                Reference::Pipe(Box::new(Exact::new(self.radius, self.body_force, density, rheology)))
            }
            _ => {
                let pipe = LineFlow { span: self.radius, body_force: self.body_force, density, rheology };
                let line = LineReference::pipe(pipe, LineReference::cells(&rheology)).with_slip(slip_length);
                Reference::Line(Box::new(line))
            }
        })
    }

    fn probes(&self, solver: &Solver, reference: Option<&Reference>) -> ProbeRow {
        probes::line_probes(solver, 0.5 * self.radius, 0.0, reference)
    }

    fn profile_span(&self) -> Option<Real> {
        Some(self.radius)
    }

    /// The whole diameter: the simulated half r = y ≥ 0 and its mirror image.
    fn view_box(&self) -> (DVec2, DVec2) {
        let pad = 0.04 * self.radius;
        (DVec2::new(0.0, -self.radius - pad), DVec2::new(self.length, self.radius + pad))
    }

    fn plots(&self) -> &'static [Plot] {
        &super::LINE_PLOTS
    }

    fn main_quantity(&self) -> (&'static str, &'static str) {
        ("u_p2", "u on the axis [m/s]")
    }

    fn results(&self, probes: &Table, u: Real, _r0: Real) -> Vec<Measure> {
        super::start_up_results(probes, u)
    }

    fn spacing_range(&self) -> (Real, Real) {
        (0.005, 0.05)
    }
}
