//! Every viscoelastic model's rate functions against independent check values (docs/validation.md,
//! "Model check values"): steady simple shear at Wi = 1 and 10 (τ_xy and N₁ = τ_xx − τ_yy) and the
//! start-up of uniaxial extension at λε̇ = 1 (τ_zz − τ_rr at t = 1 and 3), with η_p = λ = 1 and no
//! solvent, each to 1e-6 of the table. The extension is the axisymmetric rate with the axis along z:
//! k_zz = ε̇, k_rr = k_θθ = −ε̇/2.

use super::{Law, Rheology, fene, ptt};
use crate::Real;
use glam::{DMat2, DVec2};

fn polymer(law: Law) -> Rheology {
    Rheology { eta_s: 0.0, eta_p: 1.0, lambda: 1.0, law }
}

/// The models of the table: name, law, and its rows (Wi = 1: τ_xy, N₁; Wi = 10: τ_xy, N₁;
/// extension: t = 1, t = 3).
fn table() -> Vec<(&'static str, Law, [Real; 6])> {
    let ptt = |kind, epsilon| Law::Ptt(ptt::PttLaw { kind, epsilon });
    let fene = |kind| Law::Fene(fene::FeneLaw { kind, l2: 100.0 });
    vec![
        ("Oldroyd-B", Law::OldroydB, [1.0, 2.0, 10.0, 200.0, 3.868896, 38.669834]),
        (
            "linear PTT ε = 0.25",
            ptt(ptt::Kind::Linear, 0.25),
            [0.7709170, 1.1886260, 2.4695457, 12.1973114, 3.316605, 6.150918],
        ),
        (
            "exponential PTT ε = 0.25",
            ptt(ptt::Kind::Exponential, 0.25),
            [0.7530892, 1.1342866, 1.8400082, 6.7712603, 3.221693, 4.492597],
        ),
        (
            "Giesekus α = 0.2",
            Law::Giesekus { alpha: 0.2 },
            [0.7392871, 1.2306939, 1.5584667, 10.6811904, 3.269327, 6.792939],
        ),
        (
            "FENE-P L² = 100",
            fene(fene::Kind::P),
            [0.9821707, 1.8714390, 5.9786163, 69.3430748, 3.988252, 37.638849],
        ),
        ("FENE-CR L² = 100", fene(fene::Kind::Cr), [1.0, 1.9603805, 10.0, 98.9864401, 3.944985, 40.224347]),
    ]
}

/// The rheometer's integrator ([`crate::rheometer::integrate`]) from rest to `t_end`, dt = 1e-3.
fn integrate(r: &Rheology, k: DMat2, k_hoop: Real, t_end: Real) -> (DMat2, Real) {
    crate::rheometer::integrate(r, k, k_hoop, t_end, 1e-3, |_, _, _| {})
}

fn close(name: &str, what: &str, got: Real, want: Real) {
    assert!((got / want - 1.0).abs() < 1e-6, "{name}, {what}: {got:.9} against {want}");
}

#[test]
fn steady_simple_shear_matches_the_table() {
    for (name, law, row) in table() {
        let r = polymer(law);
        for (wi, xy, n1) in [(1.0, row[0], row[1]), (10.0, row[2], row[3])] {
            // u = Wi·y: k_xy = ∂u/∂y (row x, column y); planar, so no hoop rate. Steady by t = 40λ.
            let k = DMat2::from_cols(DVec2::ZERO, DVec2::new(wi, 0.0));
            let (tau, zz) = integrate(&r, k, 0.0, 40.0);
            if !matches!(law, Law::Fene(fene::FeneLaw { kind: fene::Kind::P, .. })) {
                assert_eq!(zz, 0.0, "{name}: the out-of-plane stress stays at rest");
            }
            close(name, &format!("τ_xy at Wi = {wi}"), tau.y_axis.x, xy);
            close(name, &format!("N₁ at Wi = {wi}"), tau.x_axis.x - tau.y_axis.y, n1);
        }
    }
}

#[test]
fn start_up_of_uniaxial_extension_matches_the_table() {
    for (name, law, row) in table() {
        let r = polymer(law);
        // (r, z) plane: k_rr = −½, k_zz = 1; the hoop rate k_θθ = v_r/r = −½.
        let k = DMat2::from_diagonal(DVec2::new(-0.5, 1.0));
        for (t, want) in [(1.0, row[4]), (3.0, row[5])] {
            let (tau, hoop) = integrate(&r, k, -0.5, t);
            assert!((hoop - tau.x_axis.x).abs() <= 1e-12 * hoop.abs().max(1.0), "{name}: τ_θθ = τ_rr");
            close(name, &format!("τ_zz − τ_rr at t = {t}"), tau.y_axis.y - tau.x_axis.x, want);
        }
    }
}

#[test]
fn the_plane_rate_is_the_whole_rate_of_a_planar_flow() {
    // Where τ_zz of a planar flow stays zero (every law but FENE's), the solver steps the plane
    // block alone: its rate must be the whole rate's plane block, bit for bit, and τ_zz's rate 0.
    let k = DMat2::from_cols_array(&[0.3, -1.2, 2.0, -0.3]);
    let tau = DMat2::from_cols_array(&[1.5, 0.4, 0.4, -0.2]);
    let mut closed = 0;
    for (name, law, _) in table() {
        let r = polymer(law);
        if r.plane_closed() {
            let (plane, zz) = r.stress_rate(k, 0.0, tau, 0.0);
            assert_eq!(r.plane_stress_rate(k, tau), plane, "{name}");
            assert_eq!(zz, 0.0, "{name}");
            closed += 1;
        }
    }
    assert_eq!(closed, 4, "Oldroyd-B, both PTT forms and Giesekus step the plane block alone");
}
