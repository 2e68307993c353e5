//! Exact and reference solutions of planar Poiseuille start-up (docs/validation.md, "Reference solutions").
//!
//! Channel 0 < y < L, fluid at rest and stress-free, body force F along x from t = 0; no slip, except
//! for the method of lines, which also takes Navier slip ([`LineReference::with_slip`]).

use crate::models::{Constitutive, ModelFile, Rheology};
use crate::sph::Real;
use glam::DMat2;
use std::f64::consts::PI;

/// A start-up flow along x in physical units: a channel 0 < y < L, or a pipe of radius R.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineFlow {
    /// The channel's height L, or the pipe's radius R ([`LineReference::pipe`]) [m].
    pub span: Real,
    /// Body force per unit mass F [m/s²].
    pub body_force: Real,
    /// Density ρ [kg/m³].
    pub density: Real,
    pub rheology: Rheology,
}

impl LineFlow {
    fn eta(&self) -> Real {
        self.rheology.eta_s + self.rheology.eta_p
    }

    /// Steady Newtonian centreline velocity U₀ = ρFL²/(8η).
    pub fn u0(&self) -> Real {
        self.density * self.body_force * self.span.powi(2) / (8.0 * self.eta())
    }

    /// Newtonian start-up (Morris, Fox & Zhu 1997, sign corrected), with ν = η/ρ:
    /// u = (F/2ν) y(L−y) − Σ 4FL²/(νπ³N³) sin(Nπy/L) exp(−N²π²νt/L²), N = 2n+1.
    pub fn newtonian_u(&self, y: Real, t: Real) -> Real {
        let (l, f) = (self.span, self.body_force);
        let nu = self.eta() / self.density;
        let mut u = f / (2.0 * nu) * y * (l - y);
        for n in 0..4000 {
            let m = (2 * n + 1) as Real;
            let decay = (-(m * PI).powi(2) * nu * t / (l * l)).exp();
            u -= 4.0 * f * l * l / (nu * PI.powi(3) * m.powi(3)) * (m * PI * y / l).sin() * decay;
            if decay < 1e-300 {
                break;
            }
        }
        u
    }

    /// Oldroyd-B start-up (Waters & King 1970), with t* = ηt/(ρL²), E = λ₁η/(ρL²), β = η_s/η:
    /// u/U₀ = 4y(1−y) − 32 Σ sin(Ny)/N³ e^{−α_N t*/(2E)} G_N(t*), N = (2n+1)π.
    pub fn oldroyd_b_u(&self, y: Real, t: Real) -> Real {
        let eta = self.eta();
        let beta = self.rheology.eta_s / eta;
        let e = self.rheology.lambda * eta / (self.density * self.span.powi(2));
        let (ys, ts) = (y / self.span, eta * t / (self.density * self.span.powi(2)));
        let x = ts / (2.0 * e);
        let mut sum = 0.0;
        for n in 0..4000 {
            let big_n = (2 * n + 1) as Real * PI;
            let n2 = big_n * big_n;
            let alpha = 1.0 + beta * e * n2;
            let gamma = 1.0 + beta * e * n2 - 2.0 * e * n2;
            let disc = alpha * alpha - 4.0 * e * n2;
            // e^{−αx} G_N, written so that nothing overflows.
            let g = if disc >= 0.0 {
                let b = disc.sqrt();
                let r = if b > 0.0 { gamma / b } else { 0.0 };
                if b > 0.0 {
                    0.5 * ((1.0 + r) * ((b - alpha) * x).exp() + (1.0 - r) * (-(b + alpha) * x).exp())
                } else {
                    (-alpha * x).exp() * (1.0 + gamma * x)
                }
            } else {
                let b = (-disc).sqrt();
                (-alpha * x).exp() * ((b * x).cos() + gamma / b * (b * x).sin())
            };
            sum += (big_n * ys).sin() / big_n.powi(3) * g;
        }
        self.u0() * (4.0 * ys * (1.0 - ys) - 32.0 * sum)
    }

    /// Total shear stress of steady flow T(y) = ρF(L/2 − y).
    fn total_shear(&self, y: Real) -> Real {
        self.density * self.body_force * (0.5 * self.span - y)
    }

    /// Steady polymer shear stress of linear PTT with solvent (Cruz, Pinho & Oliveira 2005):
    /// the one real root of aτ³ + bτ − T = 0, a = 2ελ₁²η_s/η_p³, b = η/η_p (Cardano, hyperbolic form).
    pub fn steady_tau_xy(&self, y: Real) -> Real {
        let r = self.rheology;
        let t = self.total_shear(y);
        if !r.has_polymer() {
            return 0.0;
        }
        let a = 2.0 * r.epsilon() * r.lambda.powi(2) * r.eta_s / r.eta_p.powi(3);
        let b = self.eta() / r.eta_p;
        let mut tau = if a > 0.0 {
            // τ³ + pτ + q = 0 with p = b/a > 0, q = −T/a: τ = −2√(p/3) sinh(⅓ asinh(3q/(2p) √(3/p))).
            let (p, q) = (b / a, -t / a);
            -2.0 * (p / 3.0).sqrt() * ((1.5 * q / p * (3.0 / p).sqrt()).asinh() / 3.0).sinh()
        } else {
            t / b
        };
        // One Newton step polishes the root to round-off.
        tau -= (a * tau.powi(3) + b * tau - t) / (3.0 * a * tau * tau + b);
        tau
    }

    /// Steady polymer normal stress τ_xx = 2λ₁τ_xy²/η_p (τ_yy = 0).
    pub fn steady_tau_xx(&self, y: Real) -> Real {
        let r = self.rheology;
        if !r.has_polymer() {
            return 0.0;
        }
        2.0 * r.lambda * self.steady_tau_xy(y).powi(2) / r.eta_p
    }

    /// Steady velocity u(y) = ∫₀^y (T − τ_xy)/η_s ds (Simpson's rule, 2000 intervals).
    /// The linear PTT form is exact for `PttLinear` and Oldroyd-B; needs η_s > 0.
    pub fn steady_u(&self, y: Real) -> Real {
        let y = y.min(self.span - y); // symmetric about the centreline
        let n = 2000;
        let dy = y / n as Real;
        let rate = |s: Real| (self.total_shear(s) - self.steady_tau_xy(s)) / self.rheology.eta_s;
        (0..=n)
            .map(|k| {
                let w = if k == 0 || k == n {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * rate(k as Real * dy)
            })
            .sum::<Real>()
            * dy
            / 3.0
    }
}

/// 1-D method-of-lines reference for the start-up of any model (docs/validation.md): u(y) on nodes
/// and the whole polymer stress on cell centres, the plane block τ and the component outside the
/// plane, under the shear k_xy = u_y with the solver's own rate ([`Rheology::stress_rate`]):
/// ρu_t = ρF + ∂_y(η(u_y) u_y + τ_xy), Dτ/Dt = S11(k, τ) (for PTT and Oldroyd-B τ_yy and the third
/// component stay 0; Giesekus and FENE-P carry them). Staggered second-order finite differences
/// and classical RK4 in time. In a pipe ([`LineReference::pipe`]; y = r from the axis, `span` = R)
/// the momentum equation is ρu_t = ρF + (1/r)∂_r(r(η u_r + τ_rz)) in finite volumes, with the axis
/// node's volume the disc r < Δr/2; the third component is τ_θθ (k_θθ = v_r/r = 0). A wall node
/// takes Navier slip u_w = ℓ ∂u/∂n, with the one-sided second-order ∂u/∂n; ℓ = 0 is u_w = 0.
#[derive(Clone, Debug)]
pub struct LineReference {
    pub flow: LineFlow,
    /// A pipe (axis at y = 0, wall at y = span) rather than a channel (walls at both ends).
    pub cylindrical: bool,
    /// Navier slip length ℓ at the walls [m].
    pub slip_length: Real,
    cells: usize,
    /// u at nodes y_j = jΔy, j = 0..=cells (the wall nodes set by the slip condition).
    u: Vec<Real>,
    /// (τ, τ_extra) at cell centres.
    tau: Vec<(DMat2, Real)>,
    pub time: Real,
}

/// The evolving values of a [`LineReference`] (checkpoints).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LineState {
    time: Real,
    u: Vec<Real>,
    tau: Vec<(DMat2, Real)>,
}

/// The velocity gradient of the shear u_y: k_xy = u_y (row x, column y).
fn shear(u_y: Real) -> DMat2 {
    DMat2::from_cols(glam::DVec2::ZERO, glam::DVec2::new(u_y, 0.0))
}

impl LineReference {
    pub fn saved(&self) -> LineState {
        LineState { time: self.time, u: self.u.clone(), tau: self.tau.clone() }
    }

    /// Continues from [`LineReference::saved`] of a reference with the same grid.
    pub fn restore(&mut self, saved: LineState) {
        debug_assert_eq!((saved.u.len(), saved.tau.len()), (self.u.len(), self.tau.len()));
        (self.time, self.u, self.tau) = (saved.time, saved.u, saved.tau);
    }

    /// The cells of a run's reference: 200 (second order: 5e-5 U at the seed channel's overshoot),
    /// 100 for a fluid without polymer, whose whole viscosity η₀ sets the explicit step.
    pub fn cells(rheology: &Rheology) -> usize {
        if rheology.has_polymer() { 200 } else { 100 }
    }

    pub fn new(flow: LineFlow, cells: usize) -> Self {
        Self {
            flow,
            cylindrical: false,
            slip_length: 0.0,
            cells,
            u: vec![0.0; cells + 1],
            tau: vec![(DMat2::ZERO, 0.0); cells],
            time: 0.0,
        }
    }

    /// The pipe of radius `pipe.span` (the axis at y = 0).
    pub fn pipe(pipe: LineFlow, cells: usize) -> Self {
        Self { cylindrical: true, ..Self::new(pipe, cells) }
    }

    /// The same flow with Navier slip of length ℓ at its walls.
    pub fn with_slip(self, slip_length: Real) -> Self {
        Self { slip_length, ..self }
    }

    fn dy(&self) -> Real {
        self.flow.span / self.cells as Real
    }

    /// Sets u at the wall nodes from the interior under Navier slip: u_w = ℓ ∂u/∂n with
    /// ∂u/∂n = (4u₁ − u₂ − 3u_w)/(2Δy) into the fluid, so u_w = ℓ(4u₁ − u₂)/(2Δy + 3ℓ).
    fn slip_walls(&self) -> impl Fn(&mut [Real]) + use<> {
        let (l, dy, cylindrical) = (self.slip_length, self.dy(), self.cylindrical);
        move |u: &mut [Real]| {
            if l == 0.0 {
                return;
            }
            let n = u.len() - 1;
            let wall = |u1: Real, u2: Real| l * (4.0 * u1 - u2) / (2.0 * dy + 3.0 * l);
            u[n] = wall(u[n - 1], u[n - 2]);
            if !cylindrical {
                u[0] = wall(u[1], u[2]);
            }
        }
    }

    /// A stable step: a fifth of the explicit diffusion limit (at the largest viscosity, η₀ of a
    /// shear-thinning fluid) and of the elastic-wave crossing time.
    pub fn stable_dt(&self) -> Real {
        let c = &self.flow;
        let r = c.rheology;
        let dy = self.dy();
        // The pipe's axis node diffuses twice as fast as an interior node.
        let diffusion = if self.cylindrical { 0.1 } else { 0.2 };
        let mut dt = diffusion * dy * dy * c.density / r.eta_s.max(1e-300);
        if r.has_polymer() {
            dt = dt.min(0.2 * dy / (r.eta_p / (c.density * r.lambda)).sqrt()).min(0.1 * r.lambda);
        }
        dt
    }

    fn rates(&self, u: &[Real], tau: &[(DMat2, Real)]) -> (Vec<Real>, Vec<(DMat2, Real)>) {
        let c = &self.flow;
        let r = c.rheology;
        let dy = self.dy();
        let u_y = |j: usize| (u[j + 1] - u[j]) / dy;
        // The shear stress η(u_y) u_y + τ_xy on cell j.
        let stress = |j: usize| {
            let g = u_y(j);
            r.solvent_viscosity(shear(g), 0.0) * g + tau[j].0.y_axis.x
        };
        let mut du = vec![0.0; u.len()];
        if self.cylindrical {
            // Finite volumes: the flux r(η u_r + τ_rz) at the cell faces r = (j + ½)Δr.
            let flux = |j: usize| (j as Real + 0.5) * dy * stress(j);
            du[0] = c.body_force + flux(0) / (c.density * 0.125 * dy * dy);
            for (j, du) in du.iter_mut().enumerate().take(self.cells).skip(1) {
                *du = c.body_force + (flux(j) - flux(j - 1)) / (c.density * j as Real * dy * dy);
            }
        } else {
            for (j, du) in du.iter_mut().enumerate().take(self.cells).skip(1) {
                *du = c.body_force + (stress(j) - stress(j - 1)) / (dy * c.density);
            }
        }
        let dtau = (0..self.cells).map(|j| r.stress_rate(shear(u_y(j)), 0.0, tau[j].0, tau[j].1)).collect();
        (du, dtau)
    }

    /// Advances to time `t` with steps no larger than `stable_dt`.
    pub fn advance_to(&mut self, t: Real) {
        let steps = ((t - self.time) / self.stable_dt()).ceil().max(0.0) as usize;
        if steps == 0 {
            return;
        }
        let dt = (t - self.time) / steps as Real;
        let axpy = |a: &[Real], b: &[Real], s: Real| -> Vec<Real> {
            a.iter().zip(b).map(|(x, y)| x + s * y).collect()
        };
        let axpy_tau = |a: &[(DMat2, Real)], b: &[(DMat2, Real)], s: Real| -> Vec<(DMat2, Real)> {
            a.iter().zip(b).map(|(x, y)| (x.0 + y.0 * s, x.1 + s * y.1)).collect()
        };
        // A stage's velocities with their wall nodes from the slip condition.
        let slip_walls = self.slip_walls();
        let stage = |u: &[Real], du: &[Real], s: Real| {
            let mut u = axpy(u, du, s);
            slip_walls(&mut u);
            u
        };
        for _ in 0..steps {
            let (u, tau) = (&self.u, &self.tau);
            let (k1u, k1t) = self.rates(u, tau);
            let (k2u, k2t) = self.rates(&stage(u, &k1u, dt / 2.0), &axpy_tau(tau, &k1t, dt / 2.0));
            let (k3u, k3t) = self.rates(&stage(u, &k2u, dt / 2.0), &axpy_tau(tau, &k2t, dt / 2.0));
            let (k4u, k4t) = self.rates(&stage(u, &k3u, dt), &axpy_tau(tau, &k3t, dt));
            let mut u_new: Vec<Real> = (0..u.len())
                .map(|j| u[j] + dt / 6.0 * (k1u[j] + 2.0 * k2u[j] + 2.0 * k3u[j] + k4u[j]))
                .collect();
            slip_walls(&mut u_new);
            let tau_new = (0..tau.len())
                .map(|j| {
                    let d = (k1t[j].0 + k2t[j].0 * 2.0 + k3t[j].0 * 2.0 + k4t[j].0) * (dt / 6.0);
                    let de = dt / 6.0 * (k1t[j].1 + 2.0 * k2t[j].1 + 2.0 * k3t[j].1 + k4t[j].1);
                    (tau[j].0 + d, tau[j].1 + de)
                })
                .collect();
            self.u = u_new;
            self.tau = tau_new;
        }
        self.time = t;
    }

    /// u at height y, linear between nodes.
    pub fn u(&self, y: Real) -> Real {
        let s = (y / self.dy()).clamp(0.0, self.cells as Real);
        let j = (s.floor() as usize).min(self.cells - 1);
        let a = s - j as Real;
        self.u[j] * (1.0 - a) + self.u[j + 1] * a
    }

    /// (τ_xy, τ_xx) at height y, linear between cell centres.
    pub fn tau(&self, y: Real) -> (Real, Real) {
        let s = (y / self.dy() - 0.5).clamp(0.0, (self.cells - 1) as Real);
        let j = (s.floor() as usize).min(self.cells.saturating_sub(2));
        let a = s - j as Real;
        let (p, q) = (self.tau[j].0, self.tau[(j + 1).min(self.cells - 1)].0);
        (p.y_axis.x * (1.0 - a) + q.y_axis.x * a, p.x_axis.x * (1.0 - a) + q.x_axis.x * a)
    }
}

/// The seed channel of a `[model]` table with ρ = F = L = 1 (docs/validation.md): η from
/// Re = ρUL/η with U = ρFL²/(8η), the time unit L/U.
pub fn seed_channel(model: &ModelFile) -> LineFlow {
    let eta = (1.0 / (8.0 * model.re)).sqrt();
    LineFlow { span: 1.0, body_force: 1.0, density: 1.0, rheology: model.law(eta, 8.0 * eta) }
}

/// The seed's round pipe of a `[model]` table with ρ = F = R = 1: U = ρFR²/(4η).
pub fn seed_pipe(model: &ModelFile) -> LineFlow {
    let eta = (1.0 / (4.0 * model.re)).sqrt();
    LineFlow { span: 1.0, body_force: 1.0, density: 1.0, rheology: model.law(eta, 4.0 * eta) }
}

/// A `[model]` table of the seed's groups Re = We = β = 0.1 with the model's own keys.
pub fn seed_model(constitutive: Constitutive, own: &[(&str, Real)]) -> ModelFile {
    let mut m = ModelFile::new(constitutive, 0.1);
    for key in ["we", "beta"].into_iter().map(|k| (k, 0.1)).chain(own.iter().copied()) {
        m.set(key.0, Some(key.1));
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn waters_king_self_check_values() {
        // Check values (docs/validation.md): β = 0.1, E = 1, centreline u/U₀ at t*; agreement to the 5 printed digits.
        let c = seed_channel(&seed_model(Constitutive::OldroydB, &[]));
        let eta = c.rheology.eta_s + c.rheology.eta_p;
        for (ts, want) in [(0.1, 0.79985), (0.5, 2.83708), (1.0, 1.55704), (2.0, 0.73225), (5.0, 1.02041)] {
            let got = c.oldroyd_b_u(0.5, ts / eta) / c.u0();
            assert!((got - want).abs() < 6e-6, "t* = {ts}: {got} vs {want}");
        }
        // First maximum 2.845363 at t* = 0.52823 (U₀ = 0.111803: 0.318121 at t = 0.4725).
        assert!((c.oldroyd_b_u(0.5, 0.52823 / eta) / c.u0() - 2.845363).abs() < 2e-6);
        assert!((c.u0() - 0.1118034).abs() < 1e-7);
    }

    #[test]
    fn newtonian_self_check_values() {
        // Check values (docs/validation.md): centreline u/u₀ against νt/L².
        let c = seed_channel(&seed_model(Constitutive::Newtonian, &[]));
        let nu = c.rheology.eta_s / c.density;
        for (s, want) in [(0.05, 0.370386), (0.1, 0.615353), (0.2, 0.856637), (0.5, 0.992578)] {
            let got = c.newtonian_u(0.5, s / nu) / c.u0();
            assert!((got - want).abs() < 1e-6, "νt/L² = {s}: {got}");
        }
    }

    #[test]
    fn steady_ptt_self_check_and_cubic() {
        // Check values (docs/validation.md): steady centreline 0.1157654 (ε = 0.25), 0.1118034 for Oldroyd-B.
        let ptt = seed_channel(&seed_model(Constitutive::PttLinear, &[("epsilon", 0.25)]));
        assert!((ptt.steady_u(0.5) - 0.1157654).abs() < 1e-7, "{}", ptt.steady_u(0.5));
        let ob = seed_channel(&seed_model(Constitutive::OldroydB, &[]));
        assert!((ob.steady_u(0.5) - 0.1118034).abs() < 1e-7);
        let r = ptt.rheology;
        let a = 2.0 * r.epsilon() * r.lambda.powi(2) * r.eta_s / r.eta_p.powi(3);
        let b = (r.eta_s + r.eta_p) / r.eta_p;
        for y in [0.0, 0.1, 0.3, 0.5, 0.8] {
            let tau = ptt.steady_tau_xy(y);
            assert!((a * tau.powi(3) + b * tau - ptt.total_shear(y)).abs() < 1e-14);
        }
    }

    #[test]
    fn line_reference_matches_waters_king_and_the_cubic() {
        // 200 cells: second-order error ≈ 1e-5 U₀; tolerance 2e-4 U₀ at the centreline and at y = L/4.
        let c = seed_channel(&seed_model(Constitutive::OldroydB, &[]));
        let mut line = LineReference::new(c, 200);
        for t in [0.2, 0.4725, 1.0, 2.0, 4.0] {
            line.advance_to(t);
            for y in [0.25, 0.5] {
                let err = (line.u(y) - c.oldroyd_b_u(y, t)).abs() / c.u0();
                assert!(err < 2e-4, "t = {t}, y = {y}: error {err} U₀");
            }
        }
        // The pipe's version against the exact Bessel-mode sum (Oldroyd-B) and the steady PTT
        // centreline 0.1595312 at t = 12 (the reference file's values), with 100 cells: 5e-4 U on the
        // axis (measured 1.2e-4 U at the overshoot, 1.3e-7 relative at t = 20).
        let pipe_of = |model, epsilon| seed_pipe(&seed_model(model, &[("epsilon", epsilon)]));
        let ob = seed_pipe(&seed_model(Constitutive::OldroydB, &[]));
        let exact = crate::analysis::pipe::Pipe::new(1.0, 1.0, 1.0, ob.rheology);
        let mut line = LineReference::pipe(ob, 100);
        for t in [0.25, 0.5025, 1.0, 2.0] {
            line.advance_to(t);
            let err = (line.u(0.0) - exact.start_up_u(0.0, t)).abs() / exact.u0();
            assert!(err < 5e-4, "pipe, t = {t}: error {err} U");
        }
        let mut line = LineReference::pipe(pipe_of(Constitutive::PttLinear, 0.25), 100);
        line.advance_to(12.0);
        assert!((line.u(0.0) / 0.1595312 - 1.0).abs() < 5e-4, "pipe PTT steady {}", line.u(0.0));
        // Linear PTT relaxes to the cubic's steady state: 1e-4 U₀ on u, 1e-3 relative on τ_xy.
        let p = seed_channel(&seed_model(Constitutive::PttLinear, &[("epsilon", 0.25)]));
        let mut line = LineReference::new(p, 200);
        line.advance_to(20.0);
        assert!((line.u(0.5) - p.steady_u(0.5)).abs() < 1e-4 * p.u0());
        for y in [0.1, 0.25, 0.4] {
            let (xy, xx) = line.tau(y);
            assert!((xy / p.steady_tau_xy(y) - 1.0).abs() < 1e-3, "τ_xy at {y}");
            assert!((xx / p.steady_tau_xx(y) - 1.0).abs() < 3e-3, "τ_xx at {y}");
        }
    }

    #[test]
    fn line_reference_with_navier_slip_matches_the_robin_series_and_the_slip_profiles() {
        // Newtonian start-up between plates with u = ℓ∂u/∂n at y = 0, L (ℓ = 0.1 L): the series
        // u = u_s(y) − Σ a_n cos(k_n(y − L/2)) e^{−νk_n²t}, with u_s = (F/2ν)(y(L − y) + ℓL), the
        // symmetric modes' cot(k_nL/2) = ℓk_n and a_n the projections of u_s (Simpson, 4000
        // intervals). 100 cells: within 2e-4 U₀ at y = L/2 and L/4 from t = 0.05 to 1.
        let c = seed_channel(&seed_model(Constitutive::Newtonian, &[]));
        let (l, slip, nu) = (1.0, 0.1, c.eta() / c.density);
        let steady = |y: Real| c.body_force / (2.0 * nu) * (y * (l - y) + slip * l);
        let root = |n: usize| {
            // cot x = (2ℓ/L) x on (nπ, nπ + π/2), by bisection.
            let g = |x: Real| x.cos() - 2.0 * slip / l * x * x.sin();
            let (mut a, mut b) = (n as Real * PI + 1e-12, n as Real * PI + 0.5 * PI);
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                if g(a) * g(m) <= 0.0 { b = m } else { a = m }
            }
            2.0 * (0.5 * (a + b)) / l
        };
        let simpson = |f: &dyn Fn(Real) -> Real| {
            let n = 4000;
            let h = l / n as Real;
            (0..=n)
                .map(|i| {
                    f(i as Real * h)
                        * if i == 0 || i == n {
                            1.0
                        } else if i % 2 == 1 {
                            4.0
                        } else {
                            2.0
                        }
                })
                .sum::<Real>()
                * h
                / 3.0
        };
        let modes: Vec<(Real, Real)> = (0..200)
            .map(|n| {
                let k = root(n);
                let phi = move |y: Real| (k * (y - 0.5 * l)).cos();
                (k, simpson(&|y| steady(y) * phi(y)) / simpson(&|y| phi(y) * phi(y)))
            })
            .collect();
        let series = |y: Real, t: Real| {
            steady(y)
                - modes
                    .iter()
                    .map(|&(k, a)| a * (k * (y - 0.5 * l)).cos() * (-nu * k * k * t).exp())
                    .sum::<Real>()
        };
        assert!(series(0.5, 0.0).abs() < 1e-3 * c.u0(), "the series starts at rest: {}", series(0.5, 0.0));
        let mut line = LineReference::new(c, 100).with_slip(slip);
        for t in [0.05, 0.1, 0.2, 0.5, 1.0] {
            line.advance_to(t);
            for y in [0.25, 0.5] {
                let err = (line.u(y) - series(y, t)).abs() / c.u0();
                assert!(err < 2e-4, "t = {t}, y = {y}: error {err} U₀");
            }
        }
        // Steady Oldroyd-B flow is the Newtonian one at η = η_s + η_p: the slip profiles
        // (F/2ν)(y(L − y) + ℓL) in the channel and (F/4ν)(R² − r² + 2ℓR) in the pipe, to 1e-4 U₀ at t = 20.
        let ob = seed_channel(&seed_model(Constitutive::OldroydB, &[]));
        let mut line = LineReference::new(ob, 100).with_slip(slip);
        line.advance_to(20.0);
        let nu = ob.eta() / ob.density;
        for y in [0.0, 0.1, 0.25, 0.5] {
            let want = ob.body_force / (2.0 * nu) * (y * (l - y) + slip * l);
            assert!(
                (line.u(y) - want).abs() < 1e-4 * ob.u0(),
                "channel y = {y}: {} against {want}",
                line.u(y)
            );
        }
        let pipe = seed_pipe(&seed_model(Constitutive::OldroydB, &[]));
        let mut line = LineReference::pipe(pipe, 100).with_slip(slip);
        line.advance_to(20.0);
        let nu = pipe.eta() / pipe.density;
        for r in [0.0, 0.5, 0.9, 1.0] {
            let want = pipe.body_force / (4.0 * nu) * (1.0 - r * r + 2.0 * slip);
            assert!((line.u(r) - want).abs() < 1e-4 * want, "pipe r = {r}: {} against {want}", line.u(r));
        }
    }

    /// The models of models.md with their own keys (α = 0.2, L² = 100; Carreau–Yasuda n = 0.5,
    /// a = 2, λ_c = 1 s, which in the channel's time unit L/U = 8η is λ_c U/L = 1/(8η)).
    fn models_md(constitutive: Constitutive, channel: bool) -> ModelFile {
        let time_unit =
            if channel { 8.0 } else { 4.0 } * (1.0 / ((if channel { 8.0 } else { 4.0 }) * 0.1f64)).sqrt();
        seed_model(
            constitutive,
            &[
                ("alpha", 0.2),
                ("extensibility", 100.0),
                ("epsilon", 0.25),
                ("power_index", 0.5),
                ("carreau_we", 1.0 / time_unit),
            ],
        )
    }

    #[test]
    fn line_reference_start_up_of_every_model_matches_the_check_values() {
        // models.md: the channel's centreline u at t = 0.25, 0.5, 1, 2, 5, 10, to 1e-4 U (U = 0.1118034),
        // with the cells of a run's reference ([`LineReference::cells`]).
        let table = [
            (Constitutive::Giesekus, [0.2364877, 0.3171333, 0.1309777, 0.1172810, 0.1154455, 0.1160854]),
            (Constitutive::FeneP, [0.2361151, 0.3131688, 0.1214188, 0.1179745, 0.1109646, 0.1119586]),
            (Constitutive::CarreauYasuda, [0.1059538, 0.1139671, 0.1146391, 0.1146432, 0.1146432, 0.1146432]),
        ];
        for (model, values) in table {
            let flow = seed_channel(&models_md(model, true));
            let mut line = LineReference::new(flow, LineReference::cells(&flow.rheology));
            for (t, want) in [0.25, 0.5, 1.0, 2.0, 5.0, 10.0].into_iter().zip(values) {
                line.advance_to(t);
                let err = (line.u(0.5) - want).abs() / flow.u0();
                assert!(err < 1e-4, "{model}, t = {t}: {} against {want}, error {err:.2e} U", line.u(0.5));
            }
        }
    }

    #[test]
    fn line_reference_steady_state_of_every_model_matches_the_check_values() {
        // models.md: steady centreline (channel) and axis (pipe) speeds, to 1e-4 relative, with 100
        // cells (50 for the pipe's Carreau–Yasuda fluid, whose whole viscosity sets the explicit
        // step), at t = 20 for the elastic fluids and t = 5 for the inelastic one.
        let end = |m: Constitutive| if m == Constitutive::CarreauYasuda { 5.0 } else { 20.0 };
        let channel = [
            (Constitutive::Giesekus, 0.1160817),
            (Constitutive::FeneP, 0.1119548),
            (Constitutive::FeneCr, 0.1118034),
            (Constitutive::PttExponential, 0.1158698),
            (Constitutive::CarreauYasuda, 0.1146432),
        ];
        for (model, want) in channel {
            let mut line = LineReference::new(seed_channel(&models_md(model, true)), 100);
            line.advance_to(end(model));
            assert!(
                (line.u(0.5) / want - 1.0).abs() < 1e-4,
                "channel {model}: {} against {want}",
                line.u(0.5)
            );
        }
        let pipe = [
            (Constitutive::Giesekus, 0.1596020),
            (Constitutive::FeneP, 0.1581674),
            (Constitutive::FeneCr, 0.1581139),
            (Constitutive::PttExponential, 0.1595407),
            (Constitutive::CarreauYasuda, 0.1601065),
        ];
        for (model, want) in pipe {
            let cells = if model == Constitutive::CarreauYasuda { 50 } else { 100 };
            let mut line = LineReference::pipe(seed_pipe(&models_md(model, false)), cells);
            line.advance_to(end(model));
            assert!((line.u(0.0) / want - 1.0).abs() < 1e-4, "pipe {model}: {} against {want}", line.u(0.0));
        }
    }
}
