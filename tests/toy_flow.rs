//! A flow defined here, in a test, and nowhere else: a fluid at rest between two walls, periodic
//! in x, with no body force. Adding it touches no file of the crate (the flow is handed to
//! `Case::with_flow`), and the run driver, probes and renderer take it as they take the shipped
//! flows. At rest it must stay at rest: the largest speed stays below 1e-12 m/s and the density
//! at ρ₀ within 1e-12 over 500 steps.

use glam::DVec2;
use ptt_sph::analysis::Table;
use ptt_sph::analysis::probes::{ProbeRow, Reference};
use ptt_sph::case::{Case, CaseError};
use ptt_sph::flow::{Flow, Measure, Plot, Scales, Setup};
use ptt_sph::render::{FrameSettings, Snapshot, render};
use ptt_sph::run::simulate;
use ptt_sph::sph::walls::wall_row;
use ptt_sph::sph::{PeriodicX, Real, Solver, Wall};
use std::sync::Arc;

#[derive(Debug, serde::Serialize)]
struct RestBox {
    length: Real,
    height: Real,
}

impl Flow for RestBox {
    fn table(&self) -> &'static str {
        "rest_box"
    }

    fn to_table(&self) -> toml::Table {
        toml::Table::try_from(self).expect("a table")
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn validate(&self, spacing: Real, _support: Real) -> Result<(), CaseError> {
        assert!(self.height > 8.0 * spacing);
        Ok(())
    }

    /// U = 1 m/s nominally, L = height; nothing drives the fluid.
    fn scales(&self, density: Real, re: Real) -> Scales {
        Scales {
            velocity: 1.0,
            length: self.height,
            eta: density * self.height / re,
            body_force: [0.0, 0.0],
            expected_max_speed: 1.0,
            background_pressure: 0.01,
        }
    }

    fn fluid_area(&self) -> Real {
        self.length * self.height
    }

    fn setup(&self, r0: Real, _density: Real) -> Setup {
        let (nx, ny) = ((self.length / r0).round() as usize, (self.height / r0).round() as usize);
        let x: Vec<DVec2> = (1..ny)
            .flat_map(|j| (0..nx).map(move |i| DVec2::new((i as Real + 0.5) * r0, j as Real * r0)))
            .collect();
        let wall = |y, side| Wall {
            y,
            side,
            x_range: None,
            velocity: DVec2::ZERO,
            particles: wall_row(y, 0.0, self.length, r0, 0.0),
        };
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

    fn probes(&self, solver: &Solver, _reference: Option<&Reference>) -> ProbeRow {
        let speed = solver.indicators().max_speed;
        ProbeRow { values: vec![("t", solver.time), ("max_speed", speed)] }
    }

    fn view_box(&self) -> (DVec2, DVec2) {
        (DVec2::ZERO, DVec2::new(self.length, self.height))
    }

    fn plots(&self) -> &'static [Plot] {
        &[Plot { id: "speed", label: "largest speed [m/s]", lines: &[("", "max_speed")], reference: None }]
    }

    fn main_quantity(&self) -> (&'static str, &'static str) {
        ("max_speed", "largest speed [m/s]")
    }

    /// A sweep reports the largest speed of the run, in units of U.
    fn results(&self, probes: &Table, u: Real, _r0: Real) -> Vec<Measure> {
        let largest = probes.column("max_speed").unwrap_or_default().into_iter().fold(0.0, Real::max);
        vec![Measure { name: "max_speed_U", value: largest / u, plot: Some("largest speed / U") }]
    }

    fn spacing_range(&self) -> (Real, Real) {
        (0.01, 0.1)
    }
}

const TABLES: &str = r#"
name = "rest_box"
[model]
constitutive = "ptt-linear"
epsilon = 0.25
we = 0.1
re = 0.1
beta = 0.1
[fluid]
density = 1.0
sound_speed = 10.0
[discretisation]
spacing = 0.05
[time]
end = 1.0
dt = 0.002
[output]
probe_interval = 0.1
frame_interval = 0.5
"#;

#[test]
fn a_flow_defined_in_a_test_runs_and_a_fluid_at_rest_stays_at_rest() {
    let case = Case::with_flow(TABLES, Arc::new(RestBox { length: 0.5, height: 1.0 })).expect("valid case");
    let solver = simulate(&case, |s| {
        let i = s.indicators();
        assert!(i.max_speed < 1e-12, "speed {} m/s at step {}", i.max_speed, s.step);
        assert!(i.density_deviation < 1e-12, "density deviation {} at step {}", i.density_deviation, s.step);
    })
    .expect("stable");
    assert_eq!(solver.step, 500);
    // Its probes and a frame come from the flow like any other's.
    let row = case.flow().probes(&solver, None);
    assert_eq!(row.values.iter().map(|(n, _)| *n).collect::<Vec<_>>(), ["t", "max_speed"]);
    let img = render(
        &Snapshot::of(&solver, &case),
        &FrameSettings { width: 320, height: 200, ..Default::default() },
    );
    assert_eq!(img.dimensions(), (320, 200));
}
