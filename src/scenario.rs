//! A validated case → the solver: its flow's particles and boundaries, and the solver parameters
//! of its physics and numerics.

use crate::case::Case;
use crate::flow::Setup;
use crate::sph::{Eos, FluidState, Guard, Params, Quintic, Solver, WallStress};
use glam::{DMat2, DVec2};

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
    let rho0 = case.fluid().density;
    let Setup { x, v, areas, walls, periodic, axisymmetry, domain } =
        case.flow().setup(case.discretisation().spacing, rho0);
    let n = x.len();
    let params =
        Params { walls, periodic, axisymmetry, guard: Guard { domain, ..guard(case) }, ..numerics(case) };
    let n_wall = match params.wall_stress {
        WallStress::Constitutive => params.n_wall(),
        WallStress::Shepard => 0,
    };
    let ring_mass = match (axisymmetry, areas) {
        (Some(axis), Some(areas)) => {
            x.iter().zip(&areas).map(|(&x, &a)| axis.ring_mass(x, rho0, a)).collect()
        }
        _ => Vec::new(),
    };
    let state = FluidState {
        x,
        v,
        rho: vec![rho0; n],
        tau: vec![DMat2::ZERO; n],
        wall_tau: vec![DMat2::ZERO; n_wall],
        tau_extra: vec![0.0; n],
        wall_tau_extra: vec![0.0; n_wall],
        ring_mass,
    };
    (params, state)
}

/// The solver parameters of `case` on the geometry of `running` (walls, periodicity, axis and
/// domain): what a parameter change in a running simulation needs, with no particles laid out.
pub fn retuned(running: &Params, case: &Case) -> Params {
    Params {
        walls: running.walls.clone(),
        periodic: running.periodic,
        axisymmetry: running.axisymmetry,
        guard: Guard { domain: running.guard.domain, ..guard(case) },
        ..numerics(case)
    }
}

/// The case's physics and numerics, on no geometry yet.
fn numerics(case: &Case) -> Params {
    let phys = case.physics();
    let r0 = case.discretisation().spacing;
    Params {
        spacing: r0,
        kernel: Quintic::new(case.smoothing_length()),
        smoothing: case.discretisation().smoothing,
        hoop_continuity: case.discretisation().hoop_continuity,
        eos: Eos { c: phys.sound_speed, rho0: case.fluid().density, p_b: phys.background_pressure },
        rheology: case.rheology(),
        body_force: DVec2::from(phys.body_force),
        artificial_stress: case.artificial_stress().solver_form(),
        pair_weight: case.artificial_stress().pair_weight,
        artificial_viscosity: case.physics().artificial_viscosity,
        density_diffusion: case.physics().density_diffusion,
        periodic: None,
        axisymmetry: None,
        walls: Vec::new(),
        wall_stress: case.walls().polymer_stress,
        slip_length: case.walls().slip_length,
        wall_repulsion: case.walls().repulsion * r0,
        dt: case.dt(),
        skin: 0.1 * Quintic::SUPPORT * case.smoothing_length(),
        guard: guard(case),
    }
}

/// The divergence guard's thresholds, with an unbounded domain until the flow gives its own.
fn guard(case: &Case) -> Guard {
    let g = case.guard();
    Guard {
        max_density_deviation: g.max_density_deviation,
        min_pair_distance: g.min_pair_distance,
        domain: (DVec2::splat(f64::NEG_INFINITY), DVec2::splat(f64::INFINITY)),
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
            let edits =
                ["model.epsilon=0.4", "model.we=2", "model.beta=0.3", "artificial_stress.coefficient=0.3"];
            let changed = case.with_overrides(&edits.map(String::from)).unwrap();
            assert_eq!(
                format!("{:?}", retuned(&running, &changed)),
                format!("{:?}", params(&changed)),
                "{name}"
            );
        }
    }
}
