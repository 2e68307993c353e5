//! Exact and reference solutions of pipe start-up (Waters & King 1970, pipe case).
//!
//! Pipe of radius R, no slip at r = R, fluid at rest and stress-free, body force F along the axis
//! from t = 0. In the Bessel modes u = Σ b_n(t) J0(α_n r/R) (α_n the zeros of J0), each amplitude
//! obeys ρλ₁ b″ + (ρ + λ₁η_s k²) b′ + ηk² b = ρF_n, k = α_n/R, F_n = 2F/(α_n J1(α_n)),
//! b(0) = 0, b′(0) = F_n; a Newtonian fluid (λ₁ = 0) has ρ b′ + ηk² b = ρF_n.

use crate::models::Rheology;
use crate::sph::Real;
use std::f64::consts::PI;

/// Bessel functions J0 and J1 (Hankel's asymptotic series beyond x = 25, the trapezoidal rule on
/// Bessel's integral J_n(x) = (1/π)∫₀^π cos(nθ − x sin θ) dθ below, both accurate to ~1e-13).
pub fn bessel_j(n: u32, x: Real) -> Real {
    let x_abs = x.abs();
    let sign = if n == 1 && x < 0.0 { -1.0 } else { 1.0 };
    if x_abs < 25.0 {
        // The integrand is periodic and analytic: the trapezoidal rule converges geometrically.
        let m = 96;
        let h = PI / m as Real;
        let f = |t: Real| (n as Real * t - x_abs * t.sin()).cos();
        let sum: Real = (1..m).map(|k| f(k as Real * h)).sum::<Real>() + 0.5 * (f(0.0) + f(PI));
        return sign * sum * h / PI;
    }
    let mu = 4.0 * (n * n) as Real;
    let (mut p, mut q) = (1.0, 0.0);
    let mut term = 1.0;
    for k in 1..=12 {
        let kk = k as Real;
        term *= (mu - (2.0 * kk - 1.0).powi(2)) / (kk * 8.0 * x_abs);
        if k % 2 == 1 {
            q += if (k / 2) % 2 == 0 { term } else { -term };
        } else {
            p += if (k / 2) % 2 == 0 { term } else { -term };
        }
    }
    let chi = x_abs - (0.5 * n as Real + 0.25) * PI;
    sign * (2.0 / (PI * x_abs)).sqrt() * (p * chi.cos() - q * chi.sin())
}

/// The first `count` positive zeros of J0 (McMahon's expansion, polished by Newton with J0′ = −J1).
pub fn bessel_j0_zeros(count: usize) -> Vec<Real> {
    (1..=count)
        .map(|n| {
            let b = (n as Real - 0.25) * PI;
            let mut x = b + 1.0 / (8.0 * b) - 31.0 / (384.0 * b.powi(3)) + 3779.0 / (15360.0 * b.powi(5));
            for _ in 0..3 {
                x += bessel_j(0, x) / bessel_j(1, x);
            }
            x
        })
        .collect()
}

/// A pipe start-up problem in physical units.
#[derive(Clone, Debug, PartialEq)]
pub struct Pipe {
    /// Radius R [m].
    pub radius: Real,
    /// Body force per unit mass F along the axis [m/s²].
    pub body_force: Real,
    /// Density ρ [kg/m³].
    pub density: Real,
    pub rheology: Rheology,
    /// (α_n, J1(α_n)) of the modes summed.
    modes: Vec<(Real, Real)>,
}

impl Pipe {
    /// With 2000 Bessel modes (the reference file's self-check values use as many).
    pub fn new(radius: Real, body_force: Real, density: Real, rheology: Rheology) -> Self {
        let modes = bessel_j0_zeros(2000).into_iter().map(|a| (a, bessel_j(1, a))).collect();
        Self { radius, body_force, density, rheology, modes }
    }

    fn eta(&self) -> Real {
        self.rheology.eta_s + self.rheology.eta_p
    }

    /// Velocity scale U = ρFR²/(4η), the steady Newtonian centreline speed.
    pub fn u0(&self) -> Real {
        self.density * self.body_force * self.radius.powi(2) / (4.0 * self.eta())
    }

    /// u(r, t) of Oldroyd-B (or Newtonian, when the fluid has no polymer) start-up.
    pub fn start_up_u(&self, r: Real, t: Real) -> Real {
        let (rho, eta, eta_s, lambda) = (self.density, self.eta(), self.rheology.eta_s, self.rheology.lambda);
        let polymer = self.rheology.has_polymer();
        let mut u = 0.0;
        for &(alpha, j1) in &self.modes {
            let k2 = (alpha / self.radius).powi(2);
            let f_n = 2.0 * self.body_force / (alpha * j1);
            let b_inf = rho * f_n / (eta * k2);
            let b = if !polymer {
                b_inf * (1.0 - (-eta * k2 * t / rho).exp())
            } else {
                // ρλ s² + (ρ + λη_s k²) s + ηk² = 0; b = b_∞ + A e^{s₁t} + B e^{s₂t}.
                let (a2, a1, a0) = (rho * lambda, rho + lambda * eta_s * k2, eta * k2);
                let disc = a1 * a1 - 4.0 * a2 * a0;
                if disc >= 0.0 {
                    let sq = disc.sqrt();
                    let s1 = -2.0 * a0 / (a1 + sq); // the slow root, without cancellation
                    let s2 = -(a1 + sq) / (2.0 * a2);
                    // A + B = −b_∞, A s₁ + B s₂ = F_n.
                    let big_b = (f_n + b_inf * s1) / (s2 - s1);
                    let big_a = -b_inf - big_b;
                    b_inf + big_a * (s1 * t).exp() + big_b * (s2 * t).exp()
                } else {
                    let (re, im) = (-a1 / (2.0 * a2), (-disc).sqrt() / (2.0 * a2));
                    // b = b_∞ + e^{re t}(C cos(im t) + D sin(im t)), C = −b_∞, re C + im D = F_n.
                    let c = -b_inf;
                    let d = (f_n - re * c) / im;
                    b_inf + (re * t).exp() * (c * (im * t).cos() + d * (im * t).sin())
                }
            };
            u += b * if r == 0.0 { 1.0 } else { bessel_j(0, alpha * r / self.radius) };
        }
        u
    }

    /// Steady polymer shear stress magnitude of linear PTT at radius r: the channel's cubic
    /// aτ³ + bτ − T = 0 with the pipe's total shear stress T = ρFr/2.
    pub fn steady_tau(&self, r: Real) -> Real {
        let rh = self.rheology;
        let t = 0.5 * self.density * self.body_force * r;
        if !rh.has_polymer() {
            return 0.0;
        }
        let a = 2.0 * rh.epsilon() * rh.lambda.powi(2) * rh.eta_s / rh.eta_p.powi(3);
        let b = self.eta() / rh.eta_p;
        let mut tau = t / b;
        for _ in 0..60 {
            tau -= (a * tau.powi(3) + b * tau - t) / (3.0 * a * tau * tau + b);
        }
        tau
    }

    /// Steady velocity u(r) = ∫_r^R (T − τ)/η_s ds (Simpson's rule, 2000 intervals).
    pub fn steady_u(&self, r: Real) -> Real {
        let n = 2000;
        let ds = (self.radius - r) / n as Real;
        let rate =
            |s: Real| (0.5 * self.density * self.body_force * s - self.steady_tau(s)) / self.rheology.eta_s;
        let weight = |k: usize| {
            if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            }
        };
        (0..=n).map(|k| weight(k) * rate(r + k as Real * ds)).sum::<Real>() * ds / 3.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::Constitutive;

    /// The reference file's pipe: R = F = ρ = 1, Re = We = β = 0.1.
    fn reference_pipe(model: Constitutive, epsilon: Real) -> Pipe {
        use crate::analysis::analytical::{seed_model, seed_pipe};
        Pipe::new(1.0, 1.0, 1.0, seed_pipe(&seed_model(model, &[("epsilon", epsilon)])).rheology)
    }

    #[test]
    fn bessel_functions_and_zeros() {
        // Tabulated values (Abramowitz & Stegun 9.1, 9.5) on both sides of the x = 25 switch.
        assert!((bessel_j(0, 1.0) - 0.765_197_686_557_966_6).abs() < 1e-13);
        assert!((bessel_j(1, 1.0) - 0.440_050_585_744_933_5).abs() < 1e-13);
        assert!((bessel_j(0, 30.0) - -0.086_367_983_581_040_2).abs() < 1e-12);
        assert!((bessel_j(0, 24.999) - bessel_j(0, 25.001)).abs() < 1e-3);
        let z = bessel_j0_zeros(2000);
        assert!((z[0] - 2.404_825_557_695_773).abs() < 1e-12 && (z[1] - 5.520_078_110_286_311).abs() < 1e-12);
        assert!(z.iter().all(|&a| bessel_j(0, a).abs() < 1e-12));
    }

    #[test]
    fn waters_king_pipe_self_check_values() {
        // The reference file's table (mode sum, 2000 modes): u(0, t)/U to its 6 printed digits.
        let p = reference_pipe(Constitutive::OldroydB, 0.0);
        assert!((p.u0() - 0.158114).abs() < 1e-6 && (p.rheology.lambda - 0.632456).abs() < 1e-6);
        for (t, want) in
            [(0.25, 1.575324), (0.5, 2.505203), (1.0, 0.949773), (2.0, 1.101072), (5.0, 0.994943)]
        {
            let got = p.start_up_u(0.0, t) / p.u0();
            assert!((got - want).abs() < 1e-6, "t = {t}: {got} vs {want}");
        }
        assert!((p.start_up_u(0.0, 0.5025) / p.u0() - 2.505335).abs() < 1e-6);
        // Far in time the profile is Poiseuille's, U(1 − r²).
        assert!((p.start_up_u(0.5, 60.0) / p.u0() - 0.75).abs() < 1e-6);
        let n = reference_pipe(Constitutive::Newtonian, 0.0);
        for (t, want) in [(0.1, 0.557083), (0.5, 0.988546), (1.0, 0.999882)] {
            let got = n.start_up_u(0.0, t) / n.u0();
            assert!((got - want).abs() < 1e-6, "Newtonian t = {t}: {got} vs {want}");
        }
    }

    #[test]
    fn steady_linear_ptt_centreline() {
        // The reference file: ε = 0.25 gives 1.0089642 U = 0.1595312; ε = 0 gives U.
        let p = reference_pipe(Constitutive::PttLinear, 0.25);
        assert!((p.steady_u(0.0) - 0.1595312).abs() < 1e-7, "{}", p.steady_u(0.0));
        let ob = reference_pipe(Constitutive::OldroydB, 0.0);
        assert!((ob.steady_u(0.0) / ob.u0() - 1.0).abs() < 1e-9);
    }
}
