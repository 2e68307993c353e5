//! `[drop]`: a drop falling onto a rigid plate at y = 0 (the seed's §4.2): planar (an endless
//! liquid cylinder) or round (axisymmetric about x = 0, only r = x ≥ 0 simulated).

use super::{CaseButton, Flow, Measure, Plot, Scales, Setup, Switch, table_of};
use crate::analysis::Table;
use crate::analysis::probes::{self, ProbeRow, Reference};
use crate::analysis::spreading::spreading;
use crate::check::{CaseError, invalid, positive};
use crate::sph::walls::wall_row;
use crate::sph::{Axisymmetry, DeviatorForm, Real, Solver, Wall};
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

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

/// The explorer's drop buttons, at the explorer's resolution.
pub const BUTTONS: [CaseButton; 3] = [
    CaseButton { label: "Drop (PTT)", case: "drop_ptt", sets: &["discretisation.spacing=5e-4"] },
    CaseButton { label: "Drop (Newtonian)", case: "drop_newtonian", sets: &["discretisation.spacing=5e-4"] },
    CaseButton { label: "Drop (round)", case: "drop_axisymmetric", sets: &["discretisation.spacing=5e-4"] },
];

/// The drop's table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drop {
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

impl Drop {
    fn round(&self) -> bool {
        self.symmetry == Symmetry::Axisymmetric
    }

    /// The plate: the wall y = 0 over |x| ≤ `plate_half_width`, fluid above, with these dummies.
    fn plate(&self, particles: Vec<DVec2>) -> Wall {
        let w = self.plate_half_width;
        Wall { y: 0.0, side: 1.0, x_range: Some((-w, w)), velocity: DVec2::ZERO, particles }
    }
}

impl Flow for Drop {
    fn table(&self) -> &'static str {
        "drop"
    }

    fn to_table(&self) -> toml::Table {
        table_of(self)
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    fn validate(&self, r0: Real, _support: Real) -> Result<(), CaseError> {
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
                "the drop must start above the plate: drop.centre y − drop.diameter/2 ≥ r0",
            ));
        }
        if self.round() && (self.centre[0] != 0.0 || self.velocity[0] != 0.0) {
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
                format!(
                    "the drop (drop.diameter {}) does not fit over the plate |x| ≤ {} (drop.plate_half_width)",
                    self.diameter, self.plate_half_width
                ),
            ));
        }
        Ok(())
    }

    /// U = |V| and L = D; the fastest speed expected is the free fall from the release height onto
    /// the plate. A free surface takes no background pressure.
    fn scales(&self, density: Real, re: Real) -> Scales {
        let u = (self.velocity[0].powi(2) + self.velocity[1].powi(2)).sqrt();
        let fall = (self.centre[1] - 0.5 * self.diameter).max(0.0);
        Scales {
            velocity: u,
            length: self.diameter,
            eta: density * u * self.diameter / re,
            body_force: [0.0, self.gravity],
            expected_max_speed: (u * u + 2.0 * self.gravity.abs() * fall).sqrt(),
            background_pressure: 0.0,
        }
    }

    fn fluid_area(&self) -> Real {
        let d = self.diameter;
        if self.round() { PI * 0.125 * d * d } else { PI * 0.25 * d * d }
    }

    fn axisymmetric(&self) -> bool {
        self.round()
    }

    /// Round: the half disc r = x ≥ 0 on half rings (see [`half_drop_rings`]), the plate's dummies
    /// on x > 0 (their axis ghosts complete it). Planar: the whole disc on rings ([`drop_rings`]).
    fn setup(&self, r0: Real, _density: Real) -> Setup {
        let centre = DVec2::from(self.centre);
        let w = self.plate_half_width;
        let top = 2.0 * (self.centre[1] + self.diameter);
        if self.round() {
            let (offsets, areas): (Vec<DVec2>, Vec<Real>) =
                half_drop_rings(0.5 * self.diameter, r0).into_iter().unzip();
            let x: Vec<DVec2> = offsets.into_iter().map(|o| centre + o).collect();
            Setup {
                v: vec![DVec2::from(self.velocity); x.len()],
                x,
                areas: Some(areas),
                walls: vec![self.plate(wall_row(0.0, 0.0, w, r0, 0.0))],
                periodic: None,
                // A free surface breaks up: the conserving form, so no fragment pushes itself.
                axisymmetry: Some(Axisymmetry {
                    radial: DVec2::X,
                    min_radius: 0.5 * r0,
                    deviator: DeviatorForm::Conserving,
                }),
                domain: (DVec2::ZERO, DVec2::new(w, top)),
            }
        } else {
            let x: Vec<DVec2> = drop_rings(0.5 * self.diameter, r0).into_iter().map(|o| centre + o).collect();
            Setup {
                v: vec![DVec2::from(self.velocity); x.len()],
                x,
                areas: None,
                walls: vec![self.plate(wall_row(0.0, -w, w, r0, centre.x))],
                periodic: None,
                axisymmetry: None,
                domain: (DVec2::new(-w, 0.0), DVec2::new(w, top)),
            }
        }
    }

    fn probes(&self, solver: &Solver, _reference: Option<&Reference>) -> ProbeRow {
        probes::drop_probes(solver)
    }

    fn view_box(&self) -> (DVec2, DVec2) {
        let top = self.centre[1] + 0.6 * self.diameter;
        let half = (2.5 * self.diameter).max(0.7 * top);
        (DVec2::new(self.centre[0] - half, -0.05 * top), DVec2::new(self.centre[0] + half, top))
    }

    fn view_follows_fluid(&self) -> bool {
        true
    }

    fn plots(&self) -> &'static [Plot] {
        &[
            Plot { id: "width", label: "drop width [m]", lines: &[("", "width")], reference: None },
            Plot {
                id: "velocity",
                label: "centroid velocity v [m/s]",
                lines: &[("", "vy")],
                reference: None,
            },
        ]
    }

    fn main_quantity(&self) -> (&'static str, &'static str) {
        ("width", "drop width [m]")
    }

    /// The spreading diameter's first maximum, recoil minimum and last value, each in metres and
    /// in D₀ with its time in seconds and in D₀/V. The diameter is the body's (particles shed
    /// from the rim do not count) plus one spacing, the extent the particles' areas cover; the
    /// curve must turn back by 1.5 r₀ for an extremum to count.
    fn results(&self, probes: &Table, u: Real, r0: Real) -> Vec<Measure> {
        let (t, width) =
            (probes.column("t").unwrap_or_default(), probes.column("body_width").unwrap_or_default());
        let d: Vec<Real> = width.iter().map(|w| w + r0).collect();
        let s = spreading(&t, &d, 1.5 * r0);
        let (d0, unit) = (self.diameter, self.diameter / u);
        let mut out = vec![];
        for (name, event, label) in [
            (
                ["first_max", "first_max_t", "first_max_D0", "first_max_t_DV"],
                s.first_max,
                "first maximum D/D₀",
            ),
            (
                ["recoil_min", "recoil_min_t", "recoil_min_D0", "recoil_min_t_DV"],
                s.recoil_min,
                "recoil minimum D/D₀",
            ),
            (["final_width", "final_width_t", "final_width_D0", "final_width_t_DV"], s.last, "final D/D₀"),
        ] {
            out.push(Measure::new(name[0], event.map(|e| e.1)));
            out.push(Measure::new(name[1], event.map(|e| e.0)));
            out.push(Measure::new(name[2], event.map(|e| e.1 / d0)).plotted(label));
            out.push(Measure::new(name[3], event.map(|e| e.0 / unit)));
        }
        out
    }

    fn spacing_range(&self) -> (Real, Real) {
        (2e-4, 1.25e-3)
    }

    fn switches(&self) -> &'static [Switch] {
        &[Switch {
            key: "drop.symmetry",
            label: "drop",
            values: &[
                ("planar", "Planar", "A 2-D drop: an endless liquid cylinder (the seed's)"),
                (
                    "axisymmetric",
                    "Axisymmetric",
                    "A round drop, axisymmetric about its vertical axis (restarts)",
                ),
            ],
        }]
    }
}

/// The meridian half of a round drop: on each ring r_k = (k + ½)r₀ of [`drop_rings`], n_k =
/// round(πr_k/r₀) particles at θ = −π/2 + (j + ½)π/n_k, so none lies on the axis and the axis
/// ghosts complete every ring symmetrically. Each comes with its area πr_k r₀/n_k (the ring's
/// annulus shared out), from which its ring mass follows.
pub fn half_drop_rings(radius: Real, r0: Real) -> Vec<(DVec2, Real)> {
    rings(radius, r0, PI, -0.5 * PI)
}

/// Particles on the rings r_k = (k + ½)r₀, k < R/r₀, each over the arc θ ∈ [start, start + arc]:
/// n_k = round(arc r_k/r₀) of them at θ = start + (j + ½) arc/n_k, each with its area r_k r₀ arc/n_k.
fn rings(radius: Real, r0: Real, arc: Real, start: Real) -> Vec<(DVec2, Real)> {
    let count = (radius / r0).round() as usize;
    let mut out = Vec::new();
    for k in 0..count {
        let r = (k as Real + 0.5) * r0;
        let n = ((arc * r / r0).round() as usize).max(1);
        let dtheta = arc / n as Real;
        out.extend((0..n).map(|j| {
            let theta = start + (j as Real + 0.5) * dtheta;
            (DVec2::new(r * theta.cos(), r * theta.sin()), r * dtheta * r0)
        }));
    }
    out
}

/// Particle offsets of a round drop on concentric rings r_k = (k + ½)r₀, k < R/r₀, with
/// n_k = round(2πr_k/r₀) particles each (area per particle ≈ r₀², so the uniform mass ρ₀r₀² holds
/// to O(1/n_k)). The angles θ = π/2 + (j + ½)2π/n_k make every ring symmetric about x = 0, and
/// the drop is round at the bottom: a lattice drop has a flat bottom row that hits the plate all at
/// once, a water hammer p ≈ ρcV that squirts particles sideways at √(2p/ρ) ≈ 5 m/s.
pub fn drop_rings(radius: Real, r0: Real) -> Vec<DVec2> {
    rings(radius, r0, 2.0 * PI, 0.5 * PI).into_iter().map(|(x, _)| x).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_drop_rings_hold_the_sphere_off_the_axis() {
        // Ring masses 2πrρA add up to the sphere's volume (4/3)πR³ within 0.5 % at R = 50 r₀, the
        // areas to the half disc πR²/2 exactly, and no particle sits on or across the axis.
        let (radius, r0) = (0.01, 2e-4);
        let pts = half_drop_rings(radius, r0);
        assert!(pts.iter().all(|(p, _)| p.x > 0.1 * r0 && p.length() < radius));
        let area: Real = pts.iter().map(|(_, a)| a).sum();
        assert!((area / (0.5 * PI * radius * radius) - 1.0).abs() < 1e-12, "{area}");
        let volume: Real = pts.iter().map(|(p, a)| std::f64::consts::TAU * p.x * a).sum();
        let sphere = 4.0 / 3.0 * PI * radius.powi(3);
        assert!((volume / sphere - 1.0).abs() < 5e-3, "{volume} vs {sphere}");
    }

    #[test]
    fn drop_rings_fill_the_disc_symmetrically() {
        // ≈ πR²/r₀² particles (7 854 for R = 50 r₀, within 0.5 %), mirror-symmetric about x = 0.
        let pts = drop_rings(0.01, 2e-4);
        let expected = PI * 50.0 * 50.0;
        assert!(((pts.len() as Real) / expected - 1.0).abs() < 5e-3, "{}", pts.len());
        assert!(pts.iter().all(|p| p.length() < 0.01));
        for p in &pts {
            let mirrored = DVec2::new(-p.x, p.y);
            assert!(pts.iter().any(|q| (*q - mirrored).length() < 1e-12), "{p:?} has no mirror image");
        }
    }
}
