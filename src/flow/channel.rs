//! `[channel]`: planar Poiseuille start-up between walls at y = 0 and y = height, periodic in x
//! (the seed's §4.1). Point 1 is y = L/4, point 2 the centreline.

use super::periodic_box;
use super::{CaseButton, Flow, Measure, Plot, Scales, Setup, table_of};
use crate::analysis::Table;
use crate::analysis::analytical::{LineFlow, LineReference};
use crate::analysis::probes::{self, ProbeRow, Reference};
use crate::check::CaseError;
use crate::models::{Constitutive, Rheology};
use crate::sph::walls::wall_row;
use crate::sph::{PeriodicX, Real, Solver, Wall};
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The explorer's channel button.
pub const BUTTONS: [CaseButton; 1] = [CaseButton { label: "Channel", case: "poiseuille_ptt", sets: &[] }];

/// The channel's table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Channel {
    /// Periodic length L_x [m].
    pub length: Real,
    /// Wall distance L [m]; the length scale.
    pub height: Real,
    /// Body force per unit mass F along x [m/s²].
    pub body_force: Real,
}

impl Flow for Channel {
    fn table(&self) -> &'static str {
        "channel"
    }

    fn to_table(&self) -> toml::Table {
        table_of(self)
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn validate(&self, spacing: Real, support: Real) -> Result<(), CaseError> {
        periodic_box("channel", ("height", self.height), self.length, self.body_force, spacing, support)
    }

    /// Re = ρUL/η with U = ρFL²/(8η), the steady Newtonian centreline velocity (Ellero & Tanner's
    /// normalisation): η = √(ρ²FL³/(8Re)).
    fn scales(&self, density: Real, re: Real) -> Scales {
        let (rho, f, l) = (density, self.body_force, self.height);
        let eta = (rho * rho * f * l.powi(3) / (8.0 * re)).sqrt();
        let u = rho * f * l.powi(2) / (8.0 * eta);
        Scales {
            velocity: u,
            length: l,
            eta,
            body_force: [f, 0.0],
            expected_max_speed: u,
            background_pressure: 0.01,
        }
    }

    fn fluid_area(&self) -> Real {
        self.length * self.height
    }

    /// Fluid on the lattice ((i + ½)r₀, j r₀), j = 1 … n−1; the walls' dummy rows at j = 0 and
    /// j = n complete the lattice, and the mirrors continue it beyond the walls.
    fn setup(&self, spacing: Real, _density: Real) -> Setup {
        let r0 = spacing;
        let nx = (self.length / r0).round() as usize;
        let ny = (self.height / r0).round() as usize;
        let x: Vec<DVec2> = (1..ny)
            .flat_map(|j| (0..nx).map(move |i| DVec2::new((i as Real + 0.5) * r0, j as Real * r0)))
            .collect();
        let row = |y| wall_row(y, 0.0, self.length, r0, 0.0);
        let wall = |y, side| Wall { y, side, x_range: None, velocity: DVec2::ZERO, particles: row(y) };
        Setup {
            v: vec![DVec2::ZERO; x.len()],
            x,
            areas: None,
            walls: vec![wall(0.0, 1.0), wall(self.height, -1.0)],
            periodic: Some(PeriodicX { x_min: 0.0, length: self.length }),
            axisymmetry: None,
            domain: (DVec2::new(-self.length, 0.0), DVec2::new(2.0 * self.length, self.height)),
        }
    }

    /// Morris et al.'s series (Newtonian), Waters & King (Oldroyd-B), and the 1-D method of lines
    /// for every other model and for walls with slip (no analytical transient exists).
    fn reference(&self, density: Real, rheology: Rheology, slip_length: Real) -> Option<Reference> {
        let channel = LineFlow { span: self.height, body_force: self.body_force, density, rheology };
        Some(match rheology.model() {
            Constitutive::Newtonian if slip_length == 0.0 => Reference::Newtonian(channel),
            Constitutive::OldroydB if slip_length == 0.0 => Reference::OldroydB(channel),
            _ => {
                let line =
                    LineReference::new(channel, LineReference::cells(&rheology)).with_slip(slip_length);
                Reference::Line(Box::new(line))
            }
        })
    }

    fn probes(&self, solver: &Solver, reference: Option<&Reference>) -> ProbeRow {
        probes::line_probes(solver, 0.25 * self.height, 0.5 * self.height, reference)
    }

    fn profile_span(&self) -> Option<Real> {
        Some(self.height)
    }

    fn view_box(&self) -> (DVec2, DVec2) {
        let pad = 0.02 * self.height;
        (DVec2::new(0.0, -pad), DVec2::new(self.length, self.height + pad))
    }

    fn plots(&self) -> &'static [Plot] {
        &super::LINE_PLOTS
    }

    fn main_quantity(&self) -> (&'static str, &'static str) {
        ("u_p2", "u at point 2 [m/s]")
    }

    fn results(&self, probes: &Table, u: Real, _r0: Real) -> Vec<Measure> {
        super::start_up_results(probes, u)
    }

    fn spacing_range(&self) -> (Real, Real) {
        (0.005, 0.05)
    }
}
