//! The axisymmetric (round) drop: rest, free fall, mass and thread independence. Its impact
//! against the Figueiredo et al. (2016) benchmark needs minutes per run and lives in
//! `scripts/round_drop_benchmark.sh` (docs/validation.md). Each test states its tolerance.

use ptt_sph::analysis::probes::{drop_probes, paired_fraction};
use ptt_sph::case::Case;
use ptt_sph::run::simulate;
use ptt_sph::sph::Real;
use std::path::Path;

fn case(sets: &[&str]) -> Case {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Case::load(Path::new("cases/drop_axisymmetric.toml"), &sets).expect("valid case")
}

/// A small round drop (1 cm, 158 rings at 5e-4 m) without gravity or artificial viscosity, high
/// above the plate, with one more `--set`.
fn small_drop(set: &str) -> Case {
    case(&[
        "discretisation.spacing=5e-4",
        "drop.diameter=0.01",
        "drop.gravity=0",
        "fluid.artificial_viscosity=0",
        set,
    ])
}

#[test]
fn a_round_ptt_drop_at_rest_stays_at_rest() {
    // Without gravity and at rest, a PTT drop stays at rest: the largest speed stays below
    // 1e-3 V over 10 relaxation times (0.2 s), and no particle reaches or crosses the axis (the
    // guard stops a run whose fluid leaves r > 0).
    let c = case(&[
        "discretisation.spacing=1e-3",
        "drop.gravity=0",
        "model.constitutive=ptt-linear",
        "model.epsilon=0.25",
        "time.end=0.2",
    ]);
    let mut solver = ptt_sph::scenario::build(&c);
    solver.state.v.iter_mut().for_each(|v| *v = glam::DVec2::ZERO);
    let r_min = |s: &ptt_sph::sph::Solver| s.state.x.iter().fold(Real::INFINITY, |r, x| r.min(x.x));
    let r0 = r_min(&solver);
    while solver.step < c.steps() {
        solver.advance().expect("the drop at rest stays stable");
        let speed = solver.indicators().max_speed;
        assert!(speed < 1e-3, "speed {speed} m/s at t = {}", solver.time);
    }
    assert!(r_min(&solver) >= r0, "a particle moved towards the axis");
}

#[test]
fn a_round_drop_falls_freely_with_exact_mass() {
    // Until the fluid comes within the plate's reach 3h: the mass-weighted centroid falls as
    // cy = 0.04 − t − 4.905t², vy = −(1 + 9.81t), each within 1e-9 relative (uniform motion has no
    // internal force, and kick–drift–kick integrates a uniform acceleration exactly); the diameter
    // stays D (within 1e-12: the outermost ring at D/2 − r₀/2 plus r₀). Ring masses: exact.
    let c = case(&["discretisation.spacing=5e-4", "time.end=0.02"]);
    let reach = 3.0 * c.smoothing_length();
    let s = simulate(&c, |s| {
        let row = drop_probes(s);
        let get = |name| row.get(name).expect("probe");
        if get("y_min") > reach {
            let t = s.time;
            assert!((get("cy") / (0.04 - t - 4.905 * t * t) - 1.0).abs() < 1e-9, "cy at t = {t}");
            assert!((get("vy") / -(1.0 + 9.81 * t) - 1.0).abs() < 1e-9, "vy at t = {t}");
            assert!((get("diameter") - 0.02).abs() < 1e-12, "diameter {} at t = {t}", get("diameter"));
            assert_eq!(get("contact_width"), 0.0, "a foot on the plate before contact, t = {t}");
        }
    })
    .expect("free fall");
    assert_eq!(s.total_mass(), ptt_sph::scenario::build(&c).total_mass());
    // The rings hold the drop's volume (4/3)πR³ρ within 1 %.
    let sphere = 4.0 / 3.0 * std::f64::consts::PI * 0.01_f64.powi(3) * 1000.0;
    assert!((s.total_mass() / sphere - 1.0).abs() < 0.01, "{} kg", s.total_mass());
}

#[test]
fn the_impact_is_thread_independent() {
    // Through contact (t = 0.03 s) one and two threads give bitwise-identical states, as shipped
    // and with the local h, the excess pair weight and the kernel-averaged hoop part.
    let kernel = [
        "discretisation.smoothing=local",
        "artificial_stress.pair_weight=excess",
        "discretisation.hoop_continuity=kernel",
    ];
    for extra in [&[][..], &kernel[..]] {
        let c = case(&[&["discretisation.spacing=5e-4", "time.end=0.03"][..], extra].concat());
        let run = |threads| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
            pool.install(|| simulate(&c, |_| {}).expect("stable"))
        };
        let (one, two) = (run(1), run(2));
        assert_eq!(one.state, two.state, "{extra:?}: 1 and 2 threads differ");
        assert!(drop_probes(&one).get("diameter").expect("probe") > 0.021, "{extra:?}: the drop has spread");
    }
}

#[test]
fn the_spreading_round_drop_keeps_its_particles_apart() {
    // After impact the outward-moving rings crowd the meridian plane (each ring's plane area
    // shrinks as its radius grows). With the artificial stress weighted on each particle's own
    // spacing, fewer than 20 % of the particles have a neighbour closer than 0.2 r₀ at every
    // 500th step to t = 0.06 s (11.5 % at t = 0.05 s); weighted on r₀, as in the planar drop, a
    // third did (33.9 % at t = 0.05 s).
    let c = case(&["discretisation.spacing=4e-4", "time.end=0.06"]);
    let r0 = c.discretisation().spacing;
    let mut worst: Real = 0.0;
    simulate(&c, |s| {
        if s.step % 500 == 0 {
            worst = worst.max(paired_fraction(s, 0.2 * r0));
        }
    })
    .expect("stable");
    assert!(worst < 0.2, "{:.1} % of the particles paired", 100.0 * worst);
}

#[test]
fn the_local_pairing_and_foot_probes_of_a_spreading_drop() {
    // Planar: the own spacing is r₀, so min_pair_local equals min_pair_r0. Round: each ring's is
    // √(μ/ρ), which the outward-moving rings shrink below r₀, so the same closest pair is more of
    // its own spacings apart than of r₀; the paired share is a fraction.
    let planar = Case::builtin("drop_ptt", &["discretisation.spacing=8e-4".into(), "time.end=0.035".into()])
        .expect("valid");
    let s = simulate(&planar, |_| {}).expect("stable");
    let row = drop_probes(&s);
    assert_eq!(row.get("min_pair_local"), row.get("min_pair_r0"));
    let c = case(&["discretisation.spacing=5e-4", "time.end=0.05"]);
    let s = simulate(&c, |_| {}).expect("stable");
    let row = drop_probes(&s);
    let (local, r0, paired) = (
        row.get("min_pair_local").unwrap(),
        row.get("min_pair_r0").unwrap(),
        row.get("paired_local").unwrap(),
    );
    assert!(local > 0.0 && local.is_finite() && local > r0, "local {local} against r₀'s {r0}");
    assert!((0.0..=1.0).contains(&paired), "{paired}");
    // 1.2 D/V after contact the drop has spread over the plate: its foot is wider than D₀ and no
    // wider than its body.
    let (foot, body) = (row.get("contact_width").unwrap(), row.get("body_width").unwrap());
    assert!(foot > 0.02 && foot <= body, "foot {foot} m, body {body} m");
}

#[test]
fn without_artificial_viscosity_no_particle_passes_through_the_plate() {
    // r₀ = 4e-4 m and α = 0, with either pair weight: with `walls.repulsion=0` a particle under
    // tension is pulled through the plate (the guard stopped the run at t = 0.0424 s with the seed
    // weight and 0.0327 s with the excess weight); with the shipped repulsion the drop reaches
    // t = 0.05 s, 1.2 D/V after contact, with every particle above the plate.
    for weight in ["seed", "excess"] {
        let weight = format!("artificial_stress.pair_weight={weight}");
        let sets = ["discretisation.spacing=4e-4", "fluid.artificial_viscosity=0", &weight, "time.end=0.05"];
        let solver = simulate(&case(&sets), |_| {}).unwrap_or_else(|d| panic!("{weight}: {d}"));
        let y_min = solver.state.x.iter().fold(Real::INFINITY, |y, x| y.min(x.y));
        assert!(y_min > 0.0, "{weight}: lowest particle at y = {y_min} m");
    }
}

#[test]
fn a_stressed_drop_does_not_push_itself_along_the_axis() {
    // A small round drop at rest, without gravity and far above the plate, given a uniform shear
    // stress τ_rz = 100 Pa (a fragment that carries its stress away from the body): its own stress
    // must leave its axial momentum Σ M_i v_z at zero. The drop's conserving form keeps it within
    // 1e-12 of Σ M_i |v_z| after 20 steps; the pipe's hoop form, given the same drop, pushes it
    // (more than 10 % of Σ M_i |v_z|).
    use ptt_sph::sph::DeviatorForm;
    // `local`: each ring's own smoothing length, on rings whose densities (and so h_i) differ.
    let axial_momentum = |deviator: DeviatorForm, local: bool| {
        let smoothing =
            if local { "discretisation.smoothing=local" } else { "discretisation.smoothing=uniform" };
        let c = case(&["discretisation.spacing=7.5e-4", "drop.diameter=0.006", "drop.gravity=0", smoothing]);
        let mut solver = ptt_sph::scenario::build(&c);
        if let Some(axis) = solver.params.axisymmetry.as_mut() {
            axis.deviator = deviator;
        }
        let s = &mut solver.state;
        s.v.iter_mut().for_each(|v| *v = glam::DVec2::ZERO);
        if local {
            let rho0 = s.rho[0];
            s.rho
                .iter_mut()
                .enumerate()
                .for_each(|(i, r)| *r = rho0 * (1.0 + 0.08 * (7.0 * i as Real).sin()));
        }
        s.tau.iter_mut().for_each(|t| *t = glam::DMat2::from_cols_array(&[0.0, 100.0, 100.0, 0.0]));
        for _ in 0..20 {
            solver.advance().expect("stable");
        }
        let s = &solver.state;
        let net: Real = (0..s.len()).map(|i| s.ring_mass[i] * s.v[i].y).sum();
        let total: Real = (0..s.len()).map(|i| s.ring_mass[i] * s.v[i].y.abs()).sum();
        assert!(total > 0.0, "the stress moved nothing");
        net.abs() / total
    };
    let conserving = axial_momentum(DeviatorForm::Conserving, false);
    assert!(conserving < 1e-12, "net axial momentum {conserving:e} of Σ M|v_z| (conserving form)");
    // With each ring's own smoothing length (h_ij symmetric), on rings whose densities, and so
    // their plane areas and h_i, differ by up to ±8 %: still within 1e-12.
    let local = axial_momentum(DeviatorForm::Conserving, true);
    assert!(local < 1e-12, "net axial momentum {local:e} of Σ M|v_z| (local smoothing length)");
    let hoop = axial_momentum(DeviatorForm::Hoop, false);
    assert!(hoop > 0.1, "net axial momentum {hoop:e} of Σ M|v_z| (hoop form)");
}

#[test]
fn the_density_diffusion_damps_particle_scale_density_noise() {
    // A small round drop at rest without gravity (158 rings), its densities given a ±0.5 %
    // particle-scale pattern (a fixed pseudo-random sign per ring): after 60 steps (about 13 r₀/c)
    // the spread of ρ about its mean falls below 20 % of its start with `fluid.density_diffusion` =
    // 0.1 (0.136 measured), while without it the noise only turns into sound (above 50 %; 0.616).
    // Total ring mass is exact either way, and the run with the term is the same on 1 and 2 threads.
    let run = |delta: &str, threads: usize| {
        let mut solver = ptt_sph::scenario::build(&small_drop(delta));
        let s = &mut solver.state;
        s.v.iter_mut().for_each(|v| *v = glam::DVec2::ZERO);
        let rho0 = s.rho[0];
        for (i, rho) in s.rho.iter_mut().enumerate() {
            let sign = if (i * 2_654_435_761) % 7 < 3 { 1.0 } else { -1.0 };
            *rho = rho0 * (1.0 + 0.005 * sign);
        }
        let spread = |rho: &[Real]| {
            let mean = rho.iter().sum::<Real>() / rho.len() as Real;
            (rho.iter().map(|r| (r - mean).powi(2)).sum::<Real>() / rho.len() as Real).sqrt()
        };
        let start = spread(&solver.state.rho);
        let mass = solver.total_mass();
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
        pool.install(|| {
            for _ in 0..60 {
                solver.advance().expect("stable");
            }
        });
        assert_eq!(solver.total_mass(), mass);
        (spread(&solver.state.rho) / start, solver.state)
    };
    let (damped, one) = run("fluid.density_diffusion=0.1", 1);
    let (ringing, _) = run("fluid.density_diffusion=0", 1);
    assert!(damped < 0.2, "with the term the noise keeps {damped} of its spread");
    assert!(ringing > 0.5, "without it {ringing}");
    let (_, two) = run("fluid.density_diffusion=0.1", 2);
    assert!(one == two, "1 and 2 threads differ");
}

#[test]
fn the_kernel_averaged_hoop_continuity_is_exact_for_a_uniform_hoop_rate_and_smooths_noise() {
    // A small round drop without gravity, far above the plate (no wall image in reach), moving at
    // v_r = a r̃ (r̃ = max(r, r₀/2), where the hoop terms take 1/r): v_r/r̃ = a everywhere, so the
    // kernel average of continuity's hoop part (`discretisation.hoop_continuity=kernel`) is the
    // ring's own, and one step gives the same density changes within 2aΔt of them (the step's
    // drift leaves v_r/r̃ = a on the rings inside r₀/2 and a/(1 + aΔt) outside; 7e-7 measured).
    // With a ±20 % particle-scale pattern on v_r, the part of the density change that the pattern
    // adds on the rings within 1.5 r₀ of the axis, where the hoop part weighs most, is smaller by
    // more than 15 % with the kernel average (27 % measured; the plane divergence carries the rest).
    let a = 0.5;
    let run = |hoop: &str, noise: Real| {
        let mut solver = ptt_sph::scenario::build(&small_drop(hoop));
        let (rho0, near_axis): (Vec<Real>, Vec<bool>) =
            solver.state.rho.iter().zip(&solver.state.x).map(|(&rho, x)| (rho, x.x < 7.5e-4)).unzip();
        let s = &mut solver.state;
        for (i, (v, x)) in s.v.iter_mut().zip(&s.x).enumerate() {
            let sign = if (i * 2_654_435_761) % 7 < 3 { 1.0 } else { -1.0 };
            *v = glam::DVec2::new(a * x.x.max(2.5e-4) * (1.0 + noise * sign), 0.0);
        }
        solver.advance().expect("stable");
        let change: Vec<Real> = solver.state.rho.iter().zip(&rho0).map(|(r, r0)| r / r0 - 1.0).collect();
        (change, near_axis, solver.params.dt)
    };
    let (ring, near_axis, dt) = run("discretisation.hoop_continuity=ring", 0.0);
    let (kernel, ..) = run("discretisation.hoop_continuity=kernel", 0.0);
    let scale = ring.iter().fold(0.0, |m: Real, d| m.max(d.abs()));
    assert!(scale > 0.0, "the expansion changed no density");
    let worst = ring.iter().zip(&kernel).fold(0.0, |m: Real, (r, k)| m.max((r - k).abs() / scale));
    assert!(worst <= 2.0 * a * dt, "ring and kernel differ by {worst:e} of the change (aΔt = {:e})", a * dt);
    // The root mean square near the axis of what the pattern adds to the density change.
    let added = |noisy: &[Real], clean: &[Real]| {
        let near: Vec<Real> = noisy
            .iter()
            .zip(clean)
            .zip(&near_axis)
            .filter(|(_, near)| **near)
            .map(|((n, c), _)| n - c)
            .collect();
        (near.iter().map(|e| e * e).sum::<Real>() / near.len() as Real).sqrt()
    };
    let by_ring = added(&run("discretisation.hoop_continuity=ring", 0.2).0, &ring);
    let by_kernel = added(&run("discretisation.hoop_continuity=kernel", 0.2).0, &kernel);
    assert!(
        by_ring > 0.0 && by_kernel < 0.85 * by_ring,
        "near the axis: kernel {by_kernel:e}, ring's own {by_ring:e}"
    );
}

#[test]
fn with_the_kernel_hoop_part_and_the_local_h_the_coarse_drop_keeps_its_particles_apart() {
    // r₀ = 4e-4 m, Oldroyd-B at Wi = 1, each ring's own smoothing length, the excess pair weight and
    // continuity's hoop part as a kernel average: from t = 0.03 s (3.5 ms after contact) to 5 D/V
    // (0.1 s), at every probe time, every fluid particle's nearest neighbour lies beyond 0.25 of its
    // own spacing √(μ/ρ) (0.2712 at the closest, measured; during the impact's first 3.5 ms a pair
    // comes to 0.179) and no particle leaves the body (shed = 0 throughout). With the ring's own
    // hoop part the first column beside the axis collapses along z (0.0003 of the own spacing).
    let closest = |hoop: &str| {
        let sets = [
            "discretisation.spacing=4e-4",
            "discretisation.smoothing=local",
            "artificial_stress.pair_weight=excess",
            hoop,
        ];
        let (mut closest, mut shed): (Real, Real) = (Real::INFINITY, 0.0);
        simulate(&case(&sets), |s| {
            // Every 28th step (Δt = 7.14e-6 s): about every probe time (2e-4 s).
            if s.step % 28 == 0 {
                let row = drop_probes(s);
                if s.time > 0.03 {
                    closest = closest.min(row.get("min_pair_local").expect("probe"));
                }
                shed = shed.max(row.get("shed").expect("probe"));
            }
        })
        .expect("stable");
        (closest, shed)
    };
    let (kernel, shed) = closest("discretisation.hoop_continuity=kernel");
    assert!(kernel >= 0.25 && shed == 0.0, "closest pair {kernel} of the own spacing, {shed} shed");
    let (ring, _) = closest("discretisation.hoop_continuity=ring");
    assert!(ring < 0.25, "with the ring's own hoop part the closest pair is {ring}");
}
