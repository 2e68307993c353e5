//! Solid walls after the seed's §3.1: a row of fixed dummy particles on the wall line, whose p
//! and τ are Shepard-interpolated from the fluid (S13), plus a mirror particle for every fluid
//! particle within 3h of the wall.
//!
//! Walls are horizontal lines y = const (the channel's plates, the drop's plate).

use super::Real;
use glam::{DMat2, DVec2};

/// A horizontal wall.
#[derive(Clone, Debug, PartialEq)]
pub struct Wall {
    /// Height of the wall line [m].
    pub y: Real,
    /// +1 when the fluid lies above the wall (y > wall), −1 when below.
    pub side: Real,
    /// Extent in x [m]; `None` for a wall across the whole (periodic) domain.
    pub x_range: Option<(Real, Real)>,
    /// Wall velocity v_o [m/s].
    pub velocity: DVec2,
    /// Positions of the dummy particles on this wall.
    pub particles: Vec<DVec2>,
}

impl Wall {
    /// Signed distance of x into the fluid side.
    pub fn distance(&self, x: DVec2) -> Real {
        (x.y - self.y) * self.side
    }

    fn covers(&self, x: Real) -> bool {
        self.x_range.is_none_or(|(a, b)| (a..=b).contains(&x))
    }

    /// The point mirrored in the wall line.
    pub fn reflect(&self, x: DVec2) -> DVec2 {
        DVec2::new(x.x, 2.0 * self.y - x.y)
    }

    /// The mirror of a fluid particle at x, if it lies within `reach` of this wall.
    pub fn mirror_position(&self, x: DVec2, reach: Real) -> Option<DVec2> {
        let d = self.distance(x);
        (d > 0.0 && d < reach && self.covers(x.x)).then(|| self.reflect(x))
    }

    /// Mirror velocity of fluid particle i at x_i with v_i, under Navier slip with length ℓ (0: no
    /// slip): relative to the wall, u = v_i − v_o, the normal part reflected and the tangential part
    /// scaled by s = (ℓ − d)/(ℓ + d), d the source's distance from the wall, so that the tangential
    /// profile runs on linearly through zero at ℓ behind the wall. v_m = v_o + (s u_x, −u_y); at
    /// ℓ = 0, §3.1's v_m = 2v_o − v_i.
    pub fn mirror_velocity(&self, slip: Real, x_i: DVec2, v_i: DVec2) -> DVec2 {
        let u = v_i - self.velocity;
        self.velocity + DVec2::new(slip_factor(slip, self.distance(x_i)) * u.x, -u.y)
    }

    /// Velocity gradient k_m = ∂v_m/∂x of the mirrored field at the mirror of x_i, from the
    /// source's gradient k_i: with η = d the distance from the wall, v_m,x(−η) = s(η) u_x(η) and
    /// v_m,y(−η) = −u_y(η), so ∂v_m,x/∂x = s k_xx, ∂v_m,y/∂x = −k_yx, ∂v_m,y/∂y = k_yy and
    /// ∂v_m,x/∂y = side·2ℓu_x/(ℓ + d)² − s k_xy (the change of s across the wall). At ℓ = 0,
    /// k_m = −k_i R with R = diag(1, −1).
    pub fn mirror_gradient(&self, slip: Real, x_i: DVec2, v_i: DVec2, k_i: DMat2) -> DMat2 {
        let d = self.distance(x_i);
        let s = slip_factor(slip, d);
        let u_x = v_i.x - self.velocity.x;
        let shear = self.side * 2.0 * slip * u_x / ((slip + d) * (slip + d)) - s * k_i.y_axis.x;
        DMat2::from_cols(DVec2::new(s * k_i.x_axis.x, -k_i.x_axis.y), DVec2::new(shear, k_i.y_axis.y))
    }

    /// The velocity on the wall line that fluid at x with velocity v implies under Navier slip: the
    /// tangential profile through zero at ℓ behind the wall, v_o + (ℓ/(ℓ + d)) u_x along the wall.
    pub fn slip_velocity(&self, slip: Real, x: DVec2, v: DVec2) -> DVec2 {
        let d = self.distance(x).max(0.0);
        self.velocity + DVec2::new(slip / (slip + d) * (v.x - self.velocity.x), 0.0)
    }

    /// The wall's repulsion on fluid at x (not in the seed): along the wall normal, for a particle
    /// closer than `reach` d_c to the wall line, a = D[(d_c/d)⁴ − (d_c/d)²]/d (the form of Monaghan
    /// & Kos 1999, p₁ = 4, p₂ = 2), zero at d_c and beyond; `None` there. It acts where the mirrors,
    /// whose pull under tension grows as a particle nears the wall, have let it come too close.
    pub fn repulsion(&self, x: DVec2, reach: Real, strength: Real) -> Option<DVec2> {
        let d = self.distance(x);
        if d >= reach || !self.covers(x.x) {
            return None;
        }
        // A particle on or past the wall line is pushed back as one at 10⁻³ d_c.
        let d = d.max(1e-3 * reach);
        let q = reach / d;
        Some(DVec2::new(0.0, self.side) * (strength * (q.powi(4) - q * q) / d))
    }

    /// The wall-normal normal stress is set to zero on the dummy particles (§3.1): τ_yy = 0.
    pub fn without_normal_stress(tau: DMat2) -> DMat2 {
        DMat2::from_cols(tau.x_axis, DVec2::new(tau.y_axis.x, 0.0))
    }
}

/// s = (ℓ − d)/(ℓ + d): the mirror's share of its source's tangential velocity (−1 without slip).
fn slip_factor(slip: Real, d: Real) -> Real {
    (slip - d) / (slip + d)
}

/// Dummy-particle positions x = x₀ + (i + ½)r₀ along a wall, for i with x in [x_min, x_max].
pub fn wall_row(y: Real, x_min: Real, x_max: Real, spacing: Real, offset: Real) -> Vec<DVec2> {
    let first = ((x_min - offset) / spacing - 0.5 - 1e-9).ceil() as i64;
    let last = ((x_max - offset) / spacing - 0.5 + 1e-9).floor() as i64;
    (first..=last).map(|i| DVec2::new(offset + (i as Real + 0.5) * spacing, y)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plate(y: Real, side: Real) -> Wall {
        Wall { y, side, x_range: None, velocity: DVec2::new(0.05, 0.0), particles: vec![] }
    }

    #[test]
    fn mirror_gradient_without_slip_is_minus_k_r() {
        // v(x) = A x; v_m(x) = 2v_o − A R x, so ∂v_m/∂x = −A R.
        let a = DMat2::from_cols_array(&[0.3, -0.2, 1.1, 0.4]);
        let r = DMat2::from_diagonal(DVec2::new(1.0, -1.0));
        let (x, v) = (DVec2::new(0.1, 0.2), DVec2::new(0.3, -0.1));
        assert_eq!(plate(0.0, 1.0).mirror_gradient(0.0, x, v, a), -a * r);
    }

    #[test]
    fn mirror_gradient_is_the_derivative_of_the_mirrored_field() {
        // v(x) = v₀ + A (x − x₀) near a source at x₀; the mirror field at Rx is mirror_velocity(x, v(x)).
        // Its derivative by central differences, against mirror_gradient, for slip and no slip on
        // walls with the fluid above and below.
        let a = DMat2::from_cols_array(&[0.3, -0.2, 1.1, 0.4]);
        let (v0, e) = (DVec2::new(0.7, -0.2), 1e-6);
        for (wall, x0) in
            [(plate(0.0, 1.0), DVec2::new(0.1, 0.03)), (plate(1.0, -1.0), DVec2::new(0.4, 0.96))]
        {
            for slip in [0.0, 0.01, 0.1] {
                let field = |x: DVec2| v0 + a * (x - x0);
                let mirrored = |xm: DVec2| {
                    let x = wall.reflect(xm);
                    wall.mirror_velocity(slip, x, field(x))
                };
                let xm = wall.reflect(x0);
                let column = |dir: DVec2| (mirrored(xm + dir * e) - mirrored(xm - dir * e)) / (2.0 * e);
                let numeric = DMat2::from_cols(column(DVec2::X), column(DVec2::Y));
                let k = wall.mirror_gradient(slip, x0, v0, a);
                let e = (k - numeric).abs();
                assert!(e.x_axis.max(e.y_axis).max_element() < 1e-8, "ℓ = {slip}: {k} vs {numeric}");
            }
        }
    }

    #[test]
    fn a_linear_slip_profile_continues_through_the_mirrors_and_onto_the_wall() {
        // u_x = γ̇ (d + ℓ) in the fluid at distance d: the mirror at −d has γ̇(ℓ − d), and the
        // wall line γ̇ℓ, from any source distance.
        let (gamma, slip) = (3.0, 0.02);
        for wall in [plate(0.0, 1.0), plate(1.0, -1.0)] {
            for d in [0.001, 0.01, 0.05] {
                let x = DVec2::new(0.2, wall.y + wall.side * d);
                let v = wall.velocity + DVec2::new(gamma * (d + slip), 0.4);
                let vm = wall.mirror_velocity(slip, x, v);
                assert!((vm.x - wall.velocity.x - gamma * (slip - d)).abs() < 1e-12);
                assert_eq!(vm.y, -0.4);
                let vw = wall.slip_velocity(slip, x, v);
                assert!((vw - wall.velocity - DVec2::new(gamma * slip, 0.0)).length() < 1e-12);
            }
        }
    }

    #[test]
    fn the_repulsion_pushes_into_the_fluid_only_within_its_reach_and_grows_towards_the_wall() {
        let (reach, strength) = (0.1, 2.0);
        for wall in [plate(0.0, 1.0), plate(1.0, -1.0)] {
            let at = |d: Real| wall.repulsion(DVec2::new(0.3, wall.y + wall.side * d), reach, strength);
            assert_eq!(at(reach * (1.0 + 1e-9)), None);
            assert_eq!(at(0.5), None);
            // Continuous at d_c: the push just inside it is small.
            assert!(at(reach * (1.0 - 1e-9)).unwrap().length() < 1e-6);
            let mut last = 0.0;
            for d in [0.09, 0.07, 0.05, 0.03, 0.01, 1e-3] {
                let a = at(d).unwrap();
                assert_eq!(a.x, 0.0);
                assert!(a.y * wall.side > last, "d = {d}: {a}");
                last = a.y * wall.side;
            }
            // On and past the wall line: the push at 10⁻³ d_c.
            assert_eq!(at(0.0), at(-0.01));
            assert!(at(0.0).unwrap().y * wall.side > last);
        }
        let short = Wall { x_range: Some((0.0, 0.2)), ..plate(0.0, 1.0) };
        assert_eq!(short.repulsion(DVec2::new(0.3, 0.01), reach, strength), None);
    }

    #[test]
    fn mirrors_only_within_reach_and_range() {
        let wall =
            Wall { y: 0.0, side: 1.0, x_range: Some((-1.0, 1.0)), velocity: DVec2::ZERO, particles: vec![] };
        assert_eq!(wall.mirror_position(DVec2::new(0.5, 0.2), 0.3), Some(DVec2::new(0.5, -0.2)));
        assert_eq!(wall.mirror_position(DVec2::new(0.5, 0.4), 0.3), None);
        assert_eq!(wall.mirror_position(DVec2::new(1.5, 0.2), 0.3), None);
        assert_eq!(wall.mirror_position(DVec2::new(0.5, -0.1), 0.3), None);
        assert_eq!(
            wall.mirror_velocity(0.0, DVec2::new(0.5, 0.2), DVec2::new(1.0, -2.0)),
            DVec2::new(-1.0, 2.0)
        );
    }

    #[test]
    fn wall_rows_are_symmetric_and_aligned() {
        let row = wall_row(0.0, -0.25, 0.25, 0.1, 0.0);
        let xs: Vec<Real> = row.iter().map(|p| p.x).collect();
        assert_eq!(xs.len(), 6);
        assert!((xs[0] + 0.25).abs() < 1e-12 && (xs[5] - 0.25).abs() < 1e-12);
        assert!(xs.iter().zip(xs.iter().rev()).all(|(a, b)| (a + b).abs() < 1e-12));
    }
}
