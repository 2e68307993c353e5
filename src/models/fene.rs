//! FENE-P and FENE-CR: dumbbells of finite extensibility L² (tr A < L²), written for the
//! conformation tensor A (A = I at rest) with A∇ = DA/Dt − kA − Akᵀ:
//! - FENE-P: A∇ = −(fA − aI)/λ, τ = (η_p/λ)(fA − aI), f = L²/(L² − tr A), a = L²/(L² − 3);
//! - FENE-CR: A∇ = −f(A − I)/λ, τ = (η_p/λ) f(A − I), f = (L² − 3)/(L² − tr A).
//!
//! Both have the zero-shear polymer viscosity η_p and f = 1 (CR) or f = a (P) at rest, so λ is the
//! relaxation time at rest. The solver carries τ (three components: the plane block and the one
//! diagonal component outside the plane, τ_zz or τ_θθ); the rate is the conformation's, mapped to
//! τ by the chain rule: A from τ in closed form, Ȧ from the evolution, τ̇ = ∂τ/∂A · Ȧ. tr A counts
//! the third component: in a planar flow FENE-P's f couples A_zz to the plane, so τ_zz ≠ 0.

use super::{BETA, Key, Law, ModelFile, Rheology, Slider, Unit, WE, split};
use crate::Real;
use glam::DMat2;

/// The extensibility L².
pub const EXTENSIBILITY: Key = Key {
    name: "extensibility",
    symbol: "L²",
    doc: "the FENE extensibility L² (tr A < L²; > 3, ∞: Oldroyd-B)",
    range: (3.0, Real::INFINITY, false, false),
    default: None,
    slider: Slider { range: (4.0, 1000.0), logarithmic: true, start: 100.0 },
};

/// FENE-P or FENE-CR.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    P,
    Cr,
}

/// The FENE models' unit.
pub struct Fene(pub Kind);

impl Unit for Fene {
    fn display(&self) -> &'static str {
        match self.0 {
            Kind::P => "FENE-P",
            Kind::Cr => "FENE-CR",
        }
    }

    fn keys(&self) -> &'static [Key] {
        &[EXTENSIBILITY, WE, BETA]
    }

    fn law(&self, m: &ModelFile, eta: Real, time_unit: Real) -> Rheology {
        let (eta_s, eta_p) = split(eta, m.beta.unwrap_or_default());
        let law = Law::Fene(FeneLaw { kind: self.0, l2: m.extensibility.unwrap_or_default() });
        Rheology { eta_s, eta_p, lambda: m.we.unwrap_or_default() * time_unit, law }
    }
}

/// A FENE model's own parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FeneLaw {
    pub kind: Kind,
    /// L².
    pub l2: Real,
}

/// The conformation of a stress: the plane block of A, its third component, tr A and f.
struct Conformation {
    plane: DMat2,
    extra: Real,
    trace: Real,
    f: Real,
}

impl FeneLaw {
    /// f at rest, a = L²/(L² − 3) for FENE-P (also its stress's shift); 1 for FENE-CR, whose stress
    /// is f(A − I).
    pub fn f_at_rest(&self) -> Real {
        match self.kind {
            Kind::P => self.l2 / (self.l2 - 3.0),
            Kind::Cr => 1.0,
        }
    }

    /// A from τ, with s = λ/η_p. FENE-P: B = sτ + aI = fA, so tr B = f tr A and
    /// f = 1 + tr B/L². FENE-CR: C = sτ = f(A − I), so tr C = (f − 1)(L² − 3).
    fn conformation(&self, s: Real, tau: DMat2, tau_extra: Real) -> Conformation {
        let (l2, a) = (self.l2, self.f_at_rest());
        let (b, b_extra) = (tau * s, tau_extra * s);
        let tr_b = b.x_axis.x + b.y_axis.y + b_extra;
        match self.kind {
            Kind::P => {
                let f = 1.0 + (tr_b + 3.0 * a) / l2;
                let (plane, extra) = ((b + DMat2::IDENTITY * a) * (1.0 / f), (b_extra + a) / f);
                Conformation { plane, extra, trace: plane.x_axis.x + plane.y_axis.y + extra, f }
            }
            Kind::Cr => {
                let f = 1.0 + tr_b / (l2 - 3.0);
                let (plane, extra) = (DMat2::IDENTITY + b * (1.0 / f), 1.0 + b_extra / f);
                Conformation { plane, extra, trace: plane.x_axis.x + plane.y_axis.y + extra, f }
            }
        }
    }

    /// (tr A, L²) of a stress.
    pub fn extension(&self, r: &Rheology, tau: DMat2, tau_extra: Real) -> (Real, Real) {
        (self.conformation(r.lambda / r.eta_p, tau, tau_extra).trace, self.l2)
    }

    /// Dτ/Dt of the plane block and of the third component under the velocity gradient k and
    /// the third component's k_extra.
    pub fn rate(&self, r: &Rheology, k: DMat2, k_extra: Real, tau: DMat2, tau_extra: Real) -> (DMat2, Real) {
        let (lambda, l2, a) = (r.lambda, self.l2, self.f_at_rest());
        let s = lambda / r.eta_p;
        let c = self.conformation(s, tau, tau_extra);
        let f = c.f;
        // A∇'s right-hand side, then DA/Dt = kA + Akᵀ + that.
        let (relax, relax_extra) = match self.kind {
            Kind::P => ((c.plane * f - DMat2::IDENTITY * a) * (-1.0 / lambda), -(f * c.extra - a) / lambda),
            Kind::Cr => ((c.plane - DMat2::IDENTITY) * (-f / lambda), -f * (c.extra - 1.0) / lambda),
        };
        let da = k * c.plane + c.plane * k.transpose() + relax;
        let da_extra = 2.0 * k_extra * c.extra + relax_extra;
        // τ̇ = (1/s)(f Ȧ + M f′ tr Ȧ), M = A (P) or A − I (CR), f′ = df/d tr A.
        let tr_da = da.x_axis.x + da.y_axis.y + da_extra;
        let (m, m_extra, f_prime) = match self.kind {
            Kind::P => (c.plane, c.extra, f * f / l2),
            Kind::Cr => (c.plane - DMat2::IDENTITY, c.extra - 1.0, f * f / (l2 - 3.0)),
        };
        let g = f_prime * tr_da;
        ((da * f + m * g) * (1.0 / s), (f * da_extra + m_extra * g) / s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fene(kind: Kind) -> Rheology {
        Rheology { eta_s: 0.0, eta_p: 2.0, lambda: 0.5, law: Law::Fene(FeneLaw { kind, l2: 50.0 }) }
    }

    #[test]
    fn rest_is_a_fixed_point_and_the_conformation_round_trips() {
        for kind in [Kind::P, Kind::Cr] {
            let r = fene(kind);
            let Law::Fene(law) = r.law else { unreachable!() };
            assert_eq!(law.rate(&r, DMat2::ZERO, 0.0, DMat2::ZERO, 0.0), (DMat2::ZERO, 0.0), "{kind:?}");
            let c = law.conformation(r.lambda / r.eta_p, DMat2::ZERO, 0.0);
            assert!((c.trace - 3.0).abs() < 1e-14, "{kind:?}: tr A = {} at rest", c.trace);
            // τ from A by the model's stress, back to A.
            let tau = DMat2::from_cols_array(&[3.0, 0.7, 0.7, -0.4]);
            let c = law.conformation(r.lambda / r.eta_p, tau, -0.2);
            let back = match kind {
                Kind::P => (c.plane * c.f - DMat2::IDENTITY * law.f_at_rest()) * (r.eta_p / r.lambda),
                Kind::Cr => (c.plane - DMat2::IDENTITY) * (c.f * r.eta_p / r.lambda),
            };
            assert!((back - tau).to_cols_array().iter().all(|e| e.abs() < 1e-13), "{kind:?}: {back}");
            let f_of_trace = match kind {
                Kind::P => law.l2 / (law.l2 - c.trace),
                Kind::Cr => (law.l2 - 3.0) / (law.l2 - c.trace),
            };
            assert!((c.f - f_of_trace).abs() < 1e-13, "{kind:?}: f");
        }
    }

    #[test]
    fn the_rate_is_the_chain_rule_of_the_conformation_rate() {
        // A finite-difference check: τ(A(t + δ)) − τ(A(t)) over δ with A advanced by its own
        // evolution equation, against the rate.
        let k = DMat2::from_cols_array(&[0.3, -0.5, 1.2, -0.3]);
        for kind in [Kind::P, Kind::Cr] {
            let r = fene(kind);
            let Law::Fene(law) = r.law else { unreachable!() };
            let s = r.lambda / r.eta_p;
            let (tau, extra) = (DMat2::from_cols_array(&[2.0, 0.4, 0.4, 0.5]), 0.3);
            let c = law.conformation(s, tau, extra);
            let (f, a) = (c.f, law.f_at_rest());
            let relax = match kind {
                Kind::P => (c.plane * f - DMat2::IDENTITY * a) * (-1.0 / r.lambda),
                Kind::Cr => (c.plane - DMat2::IDENTITY) * (-f / r.lambda),
            };
            let relax_extra = match kind {
                Kind::P => -(f * c.extra - a) / r.lambda,
                Kind::Cr => -f * (c.extra - 1.0) / r.lambda,
            };
            let delta = 1e-7;
            let plane = c.plane + (k * c.plane + c.plane * k.transpose() + relax) * delta;
            let e = c.extra + (0.7 * 2.0 * c.extra + relax_extra) * delta;
            let tr = plane.x_axis.x + plane.y_axis.y + e;
            let (t2, e2) = match kind {
                Kind::P => {
                    let f2 = law.l2 / (law.l2 - tr);
                    ((plane * f2 - DMat2::IDENTITY * a) * (1.0 / s), (f2 * e - a) / s)
                }
                Kind::Cr => {
                    let f2 = (law.l2 - 3.0) / (law.l2 - tr);
                    ((plane - DMat2::IDENTITY) * (f2 / s), f2 * (e - 1.0) / s)
                }
            };
            let (d, de) = law.rate(&r, k, 0.7, tau, extra);
            let fd = (t2 - tau) * (1.0 / delta);
            for (x, y) in fd.to_cols_array().iter().zip(d.to_cols_array()) {
                assert!((x - y).abs() < 1e-5 * (1.0 + y.abs()), "{kind:?}: {fd} vs {d}");
            }
            assert!(((e2 - extra) / delta - de).abs() < 1e-5 * (1.0 + de.abs()), "{kind:?}: extra");
        }
    }
}
