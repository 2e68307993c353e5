//! Initial particles and solver parameters of a validated case.

use crate::case::{Case, Geometry, Symmetry};
use crate::sph::walls::wall_row;
use crate::sph::{
    Axisymmetry, Eos, FluidState, Guard, Params, PeriodicX, Quintic, Real, Rheology, Solver, Wall, WallStress,
};
use glam::{DMat2, DVec2};
use std::f64::consts::PI;

/// Builds the solver for a validated case.
pub fn build(case: &Case) -> Solver {
    let (params, state) = setup(case);
    Solver::new(params, state)
}

/// The solver parameters of a validated case (a running solver takes them on a parameter change).
pub fn params(case: &Case) -> Params {
    setup(case).0
}

fn setup(case: &Case) -> (Params, FluidState) {
    let r0 = case.discretisation.spacing;
    let rho0 = case.fluid.density;
    // Axisymmetric runs: each particle's area in the meridian plane, for its ring mass.
    let mut areas: Option<Vec<Real>> = None;
    let mut axisymmetry = None;
    let (x, v, walls, periodic, domain) = match &case.geometry {
        Geometry::Channel(c) => {
            // Fluid on the lattice ((i + ½)r₀, j r₀), j = 1 … n−1; the walls' dummy rows at j = 0
            // and j = n complete the lattice, and the mirrors continue it beyond the walls.
            let nx = (c.length / r0).round() as usize;
            let ny = (c.height / r0).round() as usize;
            let x: Vec<DVec2> = (1..ny)
                .flat_map(|j| (0..nx).map(move |i| DVec2::new((i as Real + 0.5) * r0, j as Real * r0)))
                .collect();
            let row = |y| wall_row(y, 0.0, c.length, r0, 0.0);
            let walls = vec![
                Wall { y: 0.0, side: 1.0, x_range: None, velocity: DVec2::ZERO, particles: row(0.0) },
                Wall {
                    y: c.height,
                    side: -1.0,
                    x_range: None,
                    velocity: DVec2::ZERO,
                    particles: row(c.height),
                },
            ];
            let v = vec![DVec2::ZERO; x.len()];
            let domain = (DVec2::new(-c.length, 0.0), DVec2::new(2.0 * c.length, c.height));
            (x, v, walls, Some(PeriodicX { x_min: 0.0, length: c.length }), domain)
        }
        Geometry::Pipe(p) => {
            // The meridian plane with the axis along x: fluid on the lattice ((i + ½)r₀, (j + ½)r₀),
            // so the axis ghosts continue it across r = 0 and the wall mirrors across r = R. The
            // wall has mirrors only: a dummy row on r = R would sit half a spacing from the last
            // fluid row and from its mirror, and it put the centreline 7 % of U off the exact
            // solution at t = 0.75 (0.45 % without it; docs/validation.md).
            let nx = (p.length / r0).round() as usize;
            let nr = (p.radius / r0).round() as usize;
            let x: Vec<DVec2> = (0..nr)
                .flat_map(|j| {
                    (0..nx).map(move |i| DVec2::new((i as Real + 0.5) * r0, (j as Real + 0.5) * r0))
                })
                .collect();
            let walls = vec![Wall {
                y: p.radius,
                side: -1.0,
                x_range: None,
                velocity: DVec2::ZERO,
                particles: Vec::new(),
            }];
            areas = Some(vec![r0 * r0; x.len()]);
            axisymmetry = Some(Axisymmetry { radial: DVec2::Y, min_radius: 0.5 * r0 });
            let v = vec![DVec2::ZERO; x.len()];
            let domain = (DVec2::new(-p.length, 0.0), DVec2::new(2.0 * p.length, p.radius));
            (x, v, walls, Some(PeriodicX { x_min: 0.0, length: p.length }), domain)
        }
        Geometry::Drop(d) if d.symmetry == Symmetry::Axisymmetric => {
            // The half disc r = x ≥ 0 on half rings (see `half_drop_rings`), the plate's dummies
            // on x > 0 (their axis ghosts complete it).
            let centre = DVec2::from(d.centre);
            let (offsets, a): (Vec<DVec2>, Vec<Real>) =
                half_drop_rings(0.5 * d.diameter, r0).into_iter().unzip();
            let x: Vec<DVec2> = offsets.into_iter().map(|o| centre + o).collect();
            let w = d.plate_half_width;
            let walls = vec![plate(w, wall_row(0.0, 0.0, w, r0, 0.0))];
            areas = Some(a);
            axisymmetry = Some(Axisymmetry { radial: DVec2::X, min_radius: 0.5 * r0 });
            let v = vec![DVec2::from(d.velocity); x.len()];
            let top = 2.0 * (d.centre[1] + d.diameter);
            (x, v, walls, None, (DVec2::ZERO, DVec2::new(w, top)))
        }
        Geometry::Drop(d) => {
            let centre = DVec2::from(d.centre);
            let x: Vec<DVec2> = drop_rings(0.5 * d.diameter, r0).into_iter().map(|o| centre + o).collect();
            let w = d.plate_half_width;
            let walls = vec![plate(w, wall_row(0.0, -w, w, r0, centre.x))];
            let v = vec![DVec2::from(d.velocity); x.len()];
            let top = 2.0 * (d.centre[1] + d.diameter);
            (x, v, walls, None, (DVec2::new(-w, 0.0), DVec2::new(w, top)))
        }
    };
    let n = x.len();
    let params = physical(case, walls, periodic, axisymmetry, domain);
    let n_wall = match params.wall_stress {
        WallStress::Constitutive => params.walls.iter().map(|w| w.particles.len()).sum(),
        WallStress::Shepard => 0,
    };
    let (tau_hoop, ring_mass) = match (axisymmetry, areas) {
        (Some(axis), Some(areas)) => {
            (vec![0.0; n], x.iter().zip(&areas).map(|(&x, &a)| axis.ring_mass(x, rho0, a)).collect())
        }
        _ => (Vec::new(), Vec::new()),
    };
    let state = FluidState {
        x,
        v,
        rho: vec![rho0; n],
        tau: vec![DMat2::ZERO; n],
        wall_tau: vec![DMat2::ZERO; n_wall],
        tau_hoop,
        ring_mass,
    };
    (params, state)
}

/// The drop's plate: the wall y = 0 over |x| ≤ `half_width`, fluid above, with these dummies.
fn plate(half_width: Real, particles: Vec<DVec2>) -> Wall {
    Wall { y: 0.0, side: 1.0, x_range: Some((-half_width, half_width)), velocity: DVec2::ZERO, particles }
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

/// The solver parameters of `case` on the geometry of `running` (walls, periodicity, axis and
/// domain): what a parameter change in a running simulation needs, with no particles laid out.
pub fn retuned(running: &Params, case: &Case) -> Params {
    physical(case, running.walls.clone(), running.periodic, running.axisymmetry, running.guard.domain)
}

/// The case's physics, numerics and guard on a given geometry.
fn physical(
    case: &Case,
    walls: Vec<Wall>,
    periodic: Option<PeriodicX>,
    axisymmetry: Option<Axisymmetry>,
    domain: (DVec2, DVec2),
) -> Params {
    let phys = case.physics();
    let r0 = case.discretisation.spacing;
    let rho0 = case.fluid.density;
    Params {
        spacing: r0,
        kernel: Quintic::new(case.smoothing_length()),
        eos: Eos { c: phys.sound_speed, rho0, p_b: phys.background_pressure },
        rheology: Rheology {
            model: case.constitutive(),
            eta_s: phys.eta_s,
            eta_p: phys.eta_p,
            lambda: phys.lambda,
            epsilon: phys.epsilon,
        },
        body_force: DVec2::from(phys.body_force),
        artificial_stress: case.artificial_stress(),
        pair_weight: case.artificial_stress.pair_weight,
        artificial_viscosity: case.fluid.artificial_viscosity.unwrap_or(0.0),
        periodic,
        axisymmetry,
        walls,
        wall_stress: case.walls.polymer_stress,
        dt: case.dt(),
        skin: 0.1 * Quintic::SUPPORT * case.smoothing_length(),
        guard: Guard {
            max_density_deviation: case.guard.max_density_deviation,
            min_pair_distance: case.guard.min_pair_distance,
            domain,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_running_solver_retuned_to_new_parameters_gets_what_a_fresh_setup_gets() {
        let coarse = ["discretisation.spacing=8e-4".to_string()];
        for (name, sets) in [
            ("drop_ptt", &coarse[..]),
            ("drop_axisymmetric", &coarse),
            ("poiseuille_ptt", &[]),
            ("pipe_ptt", &[]),
        ] {
            let case = Case::builtin(name, sets).unwrap();
            let running = params(&case);
            let mut changed = case.clone();
            (changed.model.epsilon, changed.model.we, changed.model.beta) = (0.4, 2.0, 0.3);
            changed.artificial_stress.coefficient = 0.3;
            assert_eq!(
                format!("{:?}", retuned(&running, &changed)),
                format!("{:?}", params(&changed)),
                "{name}"
            );
        }
    }

    #[test]
    fn half_drop_rings_hold_the_sphere_off_the_axis() {
        // Ring masses 2πrρA add up to the sphere's volume (4/3)πR³ within 0.5 % at R = 50 r₀, the
        // areas to the half disc πR²/2 exactly, and no particle sits on or across the axis.
        let (radius, r0) = (0.01, 2e-4);
        let pts = half_drop_rings(radius, r0);
        assert!(pts.iter().all(|(p, _)| p.x > 0.1 * r0 && p.length() < radius));
        let area: Real = pts.iter().map(|(_, a)| a).sum();
        assert!((area / (0.5 * std::f64::consts::PI * radius * radius) - 1.0).abs() < 1e-12, "{area}");
        let volume: Real = pts.iter().map(|(p, a)| std::f64::consts::TAU * p.x * a).sum();
        let sphere = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
        assert!((volume / sphere - 1.0).abs() < 5e-3, "{volume} vs {sphere}");
    }

    #[test]
    fn drop_rings_fill_the_disc_symmetrically() {
        // ≈ πR²/r₀² particles (7 854 for R = 50 r₀, within 0.5 %), mirror-symmetric about x = 0.
        let pts = drop_rings(0.01, 2e-4);
        let expected = std::f64::consts::PI * 50.0 * 50.0;
        assert!(((pts.len() as Real) / expected - 1.0).abs() < 5e-3, "{}", pts.len());
        assert!(pts.iter().all(|p| p.length() < 0.01));
        for p in &pts {
            let mirrored = DVec2::new(-p.x, p.y);
            assert!(pts.iter().any(|q| (*q - mirrored).length() < 1e-12), "{p:?} has no mirror image");
        }
    }
}
