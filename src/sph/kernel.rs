//! Quintic spline kernel (Morris 1997), support 3h, 2-D normalisation 7/(478πh²).

use super::Real;
use glam::DVec2;
use std::f64::consts::PI;

/// Which smoothing length each pair takes (`discretisation.smoothing` of a case file: `uniform`,
/// the default, or `local`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Smoothing {
    /// Every pair h.
    #[default]
    Uniform,
    /// Axisymmetric runs: each ring its own h_i = (h/r₀)·min(r₀, √(μ_i/ρ_i)), which follows its
    /// plane spacing as the ring moves out and its plane area shrinks (never above h, so the
    /// neighbour search, the dummies and the images keep their reach); a pair the harmonic mean
    /// h_ij = 2h_i h_j/(h_i + h_j), so W_ij = W_ji and every pair term stays antisymmetric.
    Local,
}

/// The case file's word for the smoothing.
impl std::fmt::Display for Smoothing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Smoothing::Uniform => "uniform",
            Smoothing::Local => "local",
        })
    }
}

/// The quintic spline W(r, h) and its radial derivative.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quintic {
    /// Smoothing length h [m].
    pub h: Real,
    /// α_2D = 7/(478πh²).
    norm: Real,
    /// 1/h, so that the pair loop multiplies instead of dividing.
    inv_h: Real,
}

impl Quintic {
    /// Support radius in units of h.
    pub const SUPPORT: Real = 3.0;

    pub fn new(h: Real) -> Self {
        Self { h, norm: 7.0 / (478.0 * PI * h * h), inv_h: 1.0 / h }
    }

    /// Support radius 3h [m].
    pub fn radius(&self) -> Real {
        Self::SUPPORT * self.h
    }

    /// W(r) = α [(3−q)⁵ − 6(2−q)⁵ + 15(1−q)⁵], each term only where its bracket is positive.
    pub fn w(&self, r: Real) -> Real {
        self.w_dw(r).0
    }

    /// dW/dr = (α/h) [−5(3−q)⁴ + 30(2−q)⁴ − 75(1−q)⁴], each term only where its bracket is positive.
    pub fn dw_dr(&self, r: Real) -> Real {
        self.w_dw(r).1
    }

    /// (W, dW/dr) together: they share the powers (a − q)⁴, which the solver needs once per pair.
    /// Branch-free (a bracket outside its range is clamped to zero): in a disordered particle
    /// cloud the branches on q mispredict and cost more than the arithmetic they skip.
    #[inline]
    pub fn w_dw(&self, r: Real) -> (Real, Real) {
        Self::shape(r * self.inv_h, self.norm, self.inv_h)
    }

    /// (W, dW/dr) at q = r/h of a kernel with α_2D `norm` and 1/h `inv_h`.
    #[inline(always)]
    fn shape(q: Real, norm: Real, inv_h: Real) -> (Real, Real) {
        let (mut w, mut dw) = (0.0, 0.0);
        for (a, cw, cd) in [(3.0, 1.0, -5.0), (2.0, -6.0, 30.0), (1.0, 15.0, -75.0)] {
            let t = Real::max(a - q, 0.0);
            let t4 = (t * t) * (t * t);
            w += cw * t4 * t;
            dw += cd * t4;
        }
        (norm * w, norm * inv_h * dw)
    }

    /// ∇_i W_ij = dW/dr · x_ij / r, with x_ij = x_i − x_j and r = |x_ij| (zero at r = 0).
    pub fn grad(&self, x_ij: DVec2, r: Real) -> DVec2 {
        x_ij * self.w_grad_factor(r).1
    }

    /// (W, (dW/dr)/r) of this kernel's shape at the smoothing length 1/`inv_h` (a pair's own h_ij).
    #[inline]
    pub fn w_grad_factor_at(&self, r: Real, inv_h: Real) -> (Real, Real) {
        let scale = inv_h * self.h;
        let (w, dw) = Self::shape(r * inv_h, self.norm * scale * scale, inv_h);
        (w, if r > 0.0 { dw / r } else { 0.0 })
    }

    /// (W, (dW/dr)/r), the second 0 at r = 0: ∇_i W_ij = x_ij · (dW/dr)/r. Branch-free, so that a
    /// loop over pairs of it packs the square roots and divisions.
    #[inline]
    pub fn w_grad_factor(&self, r: Real) -> (Real, Real) {
        let (w, dw) = self.w_dw(r);
        (w, if r > 0.0 { dw / r } else { 0.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sums f(x) dA over a fine lattice covering the support, centred on the origin.
    fn lattice_sum(k: &Quintic, mut f: impl FnMut(DVec2) -> glam::DMat2) -> glam::DMat2 {
        let n = 400;
        let dx = 2.0 * k.radius() / n as Real;
        let mut acc = glam::DMat2::ZERO;
        for i in 0..n {
            for j in 0..n {
                let x =
                    DVec2::new(-k.radius() + (i as Real + 0.5) * dx, -k.radius() + (j as Real + 0.5) * dx);
                acc += f(x) * (dx * dx);
            }
        }
        acc
    }

    #[test]
    fn zeroth_moment_is_one() {
        // ∫W dA = 1; midpoint rule on a 400² lattice: error ≲ 1e-5.
        let k = Quintic::new(0.3);
        let m = lattice_sum(&k, |x| glam::DMat2::from_diagonal(DVec2::splat(k.w(x.length()))));
        assert!((m.x_axis.x - 1.0).abs() < 1e-5, "∫W = {}", m.x_axis.x);
    }

    #[test]
    fn gradient_moments() {
        // ∫∇W dA = 0 and ∫ x ⊗ ∇W dA = −I (integration by parts), tolerance 1e-4.
        let k = Quintic::new(0.3);
        let first = lattice_sum(&k, |x| {
            let g = k.grad(x, x.length());
            glam::DMat2::from_cols(g, DVec2::ZERO)
        });
        assert!(first.x_axis.length() < 1e-9);
        let second = lattice_sum(&k, |x| {
            let g = k.grad(x, x.length());
            glam::DMat2::from_cols(x * g.x, x * g.y)
        });
        let err = second + glam::DMat2::IDENTITY;
        for v in [err.x_axis, err.y_axis] {
            assert!(v.abs().max_element() < 1e-4, "∫x⊗∇W + I = {err:?}");
        }
    }

    #[test]
    fn closed_form_values() {
        // W(0) = α(3⁵ − 6·2⁵ + 15) = 66α; zero at and beyond 3h; W(r₀)/W(0) = 0.313876 for h = 0.9 r₀.
        let h = 0.9;
        let k = Quintic::new(h);
        let alpha = 7.0 / (478.0 * PI * h * h);
        assert!((k.w(0.0) - 66.0 * alpha).abs() < 1e-14);
        assert_eq!(k.w(3.0 * h), 0.0);
        assert_eq!(k.dw_dr(3.0 * h + 1e-12), 0.0);
        assert!((k.w(1.0) / k.w(0.0) - 0.313876).abs() < 1e-6);
    }

    #[test]
    fn a_pairs_own_smoothing_length_gives_that_kernel() {
        // W and (dW/dr)/r at 1/h_ij from a kernel of another h equal those of the kernel of h_ij,
        // to 1e-14 relative, over the whole support.
        let k = Quintic::new(0.9);
        for h in [0.45, 0.63, 0.9] {
            let own = Quintic::new(h);
            for i in 0..=310 {
                let r = i as Real * 0.01 * h;
                let (at, exact) = (k.w_grad_factor_at(r, 1.0 / h), own.w_grad_factor(r));
                let close = |a: Real, b: Real, scale: Real| (a - b).abs() <= 1e-14 * scale;
                let (w0, f0) = own.w_grad_factor(0.5 * h);
                assert!(close(at.0, exact.0, w0) && close(at.1, exact.1, f0.abs()), "h = {h}, r = {r}");
            }
        }
    }

    #[test]
    fn derivative_matches_finite_difference() {
        // Central difference with step 1e-6 h: agreement to 1e-6 relative, across all three pieces.
        let k = Quintic::new(0.5);
        for i in 1..300 {
            let r = i as Real * 0.01 * k.h;
            let d = 1e-6 * k.h;
            let fd = (k.w(r + d) - k.w(r - d)) / (2.0 * d);
            let scale = k.dw_dr(0.5 * k.h).abs();
            assert!((fd - k.dw_dr(r)).abs() < 1e-6 * scale, "r/h = {}", r / k.h);
        }
    }
}
