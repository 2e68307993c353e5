//! Axisymmetric flow without swirl, solved in the meridian plane (r ≥ 0, z).
//!
//! The solver's plane coordinates are (r, z) in some order: `radial` is the unit vector e_r of the
//! plane, so r = x·e_r (the drop: r = x, z = y; the pipe: z = x, r = y). A particle is a ring of
//! fixed mass M_i = 2π r_i ρ_i A_i (A_i: its area in the meridian plane). Every plane sum of the
//! planar solver (S9, S10, S12) then holds with the particle's *plane mass* μ_j = M_j/(2π r_j) =
//! ρ_j A_j in place of m_j, and the hoop terms below complete the cylindrical equations:
//! - continuity: Dρ/Dt = −ρ (∇·v + v_r/r);
//! - momentum: ρ Dv/Dt = (1/r)∇·(rσ) − σ_θθ e_r/r, i.e. ∂σ_rr/∂r + ∂σ_rz/∂z + (σ_rr − σ_θθ)/r
//!   radially and ∂σ_rz/∂r + ∂σ_zz/∂z + σ_rz/r axially;
//! - the hoop component of the velocity gradient k_θθ = v_r/r and of the stress τ_θθ, whose rate
//!   is S11's diagonal with k_θθ ([`crate::models::Rheology::stress_rate`]).
//!
//! The momentum equation's SPH form, with p = p_b + p′ (the background and the acoustic pressure)
//! and r_j signed (negative for a ghost):
//!
//! Dv_i/Dt = Σ_j μ_j (σ_i/ρ_i² + σ_j/ρ_j² − (r_j/r_i − 1) p′_j/ρ_j² I)·∇_i W_ij
//! + ((σ_i + p_b I) − (σ_θθ,i + p_b) I)·e_r/(ρ_i r_i).
//!
//! For p′ this is the form that the continuity equation above makes energy-conserving,
//! −Σ_j μ_j (p′_i/ρ_i² + (r_j/r_i) p′_j/ρ_j²)∇_i W_ij + p′_i e_r/(ρ_i r_i): the plain planar sum
//! with the hoop term (σ − σ_θθ I)·e_r/r lets radial acoustic modes near the axis grow (e-folding
//! 0.02 s at c = 20 in the pipe). The conservative form for the whole σ instead leaves p_b times
//! the lattice's moment error over r near the axis (the pipe's centreline 10–60 % off); so p_b
//! (uniform: no hoop force) and the deviatoric stress stay in the planar sum with the hoop term.
//! Writing p′'s hoop term as the same pair sum of p′_i (a difference form, exact for a uniform p′
//! on any particle arrangement) breaks the conservation again: the round drop then threw a particle
//! off at t = 0.09 s at both 5e-4 and 2.5e-4 m. This is the pipe's form ([`DeviatorForm::Hoop`]).
//!
//! A free-surface drop breaks up, and in that form a fragment on the axis is pushed along it by its
//! own shear stress σ_rz/(ρr), which no pair term balances: rings thrown out of the top of the
//! domain. The drop therefore takes the conserving form ([`DeviatorForm::Conserving`]): everything
//! but p_b, σ′ = σ + p_b I, and the artificial stress R, go into the pair sum with r̃_j = max(|r_j|, r₀/2),
//! a ghost weighed as its source, and the artificial viscosity's pair term by (r̃_i + r̃_j)/(2r̃_i):
//!
//! Dv_i/Dt = Σ_j μ_j (σ_i/ρ_i² + σ_j/ρ_j² + (r̃_j/r̃_i − 1) σ′_j/ρ_j² + (R_i + (r̃_j/r̃_i) R_j) f_ij)·∇_i W_ij
//! − (2η_s k_θθ,i + τ_θθ,i − p′_i) e_r/(ρ_i r̃_i).
//!
//! With the ring mass M_i = 2π r̃_i μ_i every pair's axial forces on the two rings are equal and
//! opposite, the pairs of a ring and a ghost included (ring i on k's ghost against k on i's), so no
//! body pushes itself along the axis. The price: a ghost's r̃_j σ′_j is not the smooth continuation of
//! rσ across the axis, which biases the shear stress within a kernel of the axis (in the pipe, the
//! innermost ring's τ_rz comes out 5 times the exact value); docs/axisymmetric.md has both forms' results.
//!
//! The axis: every particle within the kernel's reach of r = 0 gets a ghost reflected across it
//! (position and velocity reflected, v_r and τ_rz change sign, ρ, p and the plane mass copied), so
//! the plane sums near the axis see a complete neighbourhood. The 1/r of the hoop terms is taken at
//! the regularised radius r̃ = max(r, r₀/2): the lattice starts half a spacing off the axis, so r̃ = r
//! for every particle in order, and a particle pushed closer keeps bounded hoop terms, which vanish
//! with v_r and σ_rz on the axis. A ring that drifts through the axis comes out on the other side
//! with v_r reversed: its ghost has come in.

use super::Real;
use glam::{DMat2, DVec2};
use std::f64::consts::TAU;

/// Where continuity's hoop part −ρ_i k_θθ takes k_θθ from (`discretisation.hoop_continuity` of a
/// case file: `ring`, the default, or `kernel`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HoopContinuity {
    /// The ring's own k_θθ,i = v_r,i/r̃_i: its density follows its own radius (ρrA stays fixed).
    #[default]
    Ring,
    /// The Shepard average ⟨k_θθ⟩_i = Σ_j V_j W_ij k_θθ,j / Σ_j V_j W_ij over the ring itself and its
    /// fluid and image neighbours (the wall dummies left out), a kernel average like the plane
    /// divergence beside it: a ring's particle-scale noise in v_r does not enter its density at 1/r.
    Kernel,
}

/// The case file's word for the hoop part.
impl std::fmt::Display for HoopContinuity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            HoopContinuity::Ring => "ring",
            HoopContinuity::Kernel => "kernel",
        })
    }
}

/// The meridian plane of an axisymmetric run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axisymmetry {
    /// Unit vector e_r of the radial coordinate in the solver's plane.
    pub radial: DVec2,
    /// Smallest radius the 1/r terms are taken at: half the particle spacing [m].
    pub min_radius: Real,
    /// Where the momentum equation takes the stress beyond the planar sum.
    pub deviator: DeviatorForm,
}

/// Where the momentum equation takes the deviatoric stress D = η_s γ̇ + τ (module note).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeviatorForm {
    /// In the planar pair sum, with the hoop term D·e_r/(ρ r̃): right for a smooth field next to
    /// the axis (the pipe's), but a fragment on the axis is pushed by its own stress.
    Hoop,
    /// With p′ and the artificial stress, in the pair sum Σ_j μ_j (r̃_j/r̃_i − 1) σ′_j/ρ_j² ·∇_i W_ij,
    /// σ′ = σ + p_b I and r̃_j = max(|r_j|, r₀/2) (a ghost weighed as its source), which conserves
    /// the axial momentum of every pair of rings, the pairs across the axis included: no body
    /// pushes itself along the axis (a free-surface drop). The price is a bias of the shear stress
    /// within a kernel of the axis (docs/axisymmetric.md).
    Conserving,
}

impl Axisymmetry {
    /// r of a point of the plane.
    #[inline]
    pub fn radius(&self, x: DVec2) -> Real {
        x.dot(self.radial)
    }

    /// r̃ = max(r, r₀/2), where the 1/r terms are evaluated.
    #[inline]
    pub fn regularised_radius(&self, x: DVec2) -> Real {
        self.radius(x).max(self.min_radius)
    }

    /// The reflection across the axis, R = I − 2 e_r e_rᵀ, applied to a point or a vector.
    #[inline]
    pub fn reflect(&self, x: DVec2) -> DVec2 {
        x - self.radial * (2.0 * x.dot(self.radial))
    }

    /// A tensor of the reflected field, R M R (for k and τ: the rz components change sign).
    #[inline]
    pub fn reflect_tensor(&self, m: DMat2) -> DMat2 {
        let r = DMat2::IDENTITY - outer(self.radial, self.radial) * 2.0;
        r * m * r
    }

    /// k_θθ = v_r/r̃, the hoop component of the velocity gradient.
    #[inline]
    pub fn hoop_strain_rate(&self, x: DVec2, v: DVec2) -> Real {
        v.dot(self.radial) / self.regularised_radius(x)
    }

    /// k_θθ = v_r/(±r̃) with the sign of r: an axis ghost (r and v_r reflected) carries its source's
    /// value, so the field is even across the axis.
    #[inline]
    pub fn signed_hoop_strain_rate(&self, x: DVec2, v: DVec2) -> Real {
        let r = self.radius(x);
        v.dot(self.radial) / r.abs().max(self.min_radius).copysign(r)
    }

    /// k_θθ of a particle at x moving at v in a round run (`axis`), 0 in a planar one.
    #[inline]
    pub fn hoop_strain_rate_in(axis: Option<Self>, x: DVec2, v: DVec2) -> Real {
        axis.map_or(0.0, |axis| axis.hoop_strain_rate(x, v))
    }

    /// Plane mass μ = M/(2π r̃) of a ring of mass M at x (= ρA).
    #[inline]
    pub fn plane_mass(&self, ring_mass: Real, x: DVec2) -> Real {
        ring_mass / (TAU * self.regularised_radius(x))
    }

    /// Ring mass M = 2π r ρ A of a particle of area A in the meridian plane at x.
    pub fn ring_mass(&self, x: DVec2, density: Real, area: Real) -> Real {
        TAU * self.radius(x) * density * area
    }

    /// The hoop force per unit mass of the momentum equation's SPH form (module note),
    /// ((σ + p_b I) − (σ_θθ + p_b) I)·e_r/(ρ r̃) = (η_s γ̇ + τ − (2η_s k_θθ + τ_θθ) I + p′ I)·e_r/(ρ r̃):
    /// `deviator` = η_s γ̇ + τ, `hoop_deviator` = 2η_s k_θθ + τ_θθ, `p_acoustic` = p′ = p − p_b.
    #[inline]
    pub fn hoop_acceleration(
        &self,
        x: DVec2,
        rho: Real,
        deviator: DMat2,
        hoop_deviator: Real,
        p_acoustic: Real,
    ) -> DVec2 {
        let d = deviator - DMat2::IDENTITY * (hoop_deviator - p_acoustic);
        d * self.radial * (1.0 / (rho * self.regularised_radius(x)))
    }

    /// r_j/r̃_i: the weight of neighbour j's acoustic pressure in the momentum pair sum (module note).
    #[inline]
    pub fn radius_ratio(&self, x_i: DVec2, x_j: DVec2) -> Real {
        self.radius(x_j) / self.regularised_radius(x_i)
    }

    /// r̃_j/r̃_i − 1 with r̃_j = max(|r_j|, r₀/2), a ghost weighed as its source: the weight of
    /// neighbour j's stress in the conserving pair sum ([`DeviatorForm::Conserving`]), on top of
    /// the planar sum's. Ring i's mass is 2π r̃_i μ_i, so the pair's forces on the two rings'
    /// masses are equal and opposite.
    /// `inv_radius_i` = 1/r̃_i, computed once per ring.
    #[inline]
    pub fn conserving_weight(&self, inv_radius_i: Real, x_j: DVec2) -> Real {
        self.radius(x_j).abs().max(self.min_radius) * inv_radius_i - 1.0
    }
}

fn outer(a: DVec2, b: DVec2) -> DMat2 {
    DMat2::from_cols(a * b.x, a * b.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drop_axis() -> Axisymmetry {
        Axisymmetry { radial: DVec2::X, min_radius: 0.5, deviator: DeviatorForm::Hoop }
    }

    #[test]
    fn reflection_flips_the_radial_components_only() {
        for a in [drop_axis(), Axisymmetry { radial: DVec2::Y, ..drop_axis() }] {
            let x = DVec2::new(0.3, -1.7);
            assert_eq!(a.reflect(a.reflect(x)), x);
            assert_eq!(a.radius(a.reflect(x)), -a.radius(x));
            // τ = [[τ_rr, τ_rz], [τ_rz, τ_zz]]: R τ R keeps the diagonal and flips τ_rz.
            let tau = DMat2::from_cols_array(&[2.0, 0.5, 0.5, -1.0]);
            let t = a.reflect_tensor(tau);
            assert_eq!((t.x_axis.x, t.y_axis.y), (2.0, -1.0));
            assert_eq!((t.x_axis.y, t.y_axis.x), (-0.5, -0.5));
        }
    }

    #[test]
    fn reflected_gradient_is_the_gradient_of_the_reflected_field() {
        // v(x) = A x; the ghost field v_g(x) = R v(R x) = R A R x has gradient R A R.
        let a = DMat2::from_cols_array(&[0.3, -0.2, 1.1, 0.4]);
        let ax = drop_axis();
        let x = DVec2::new(0.7, 0.2);
        let v_g = |p: DVec2| ax.reflect(a * ax.reflect(p));
        let eps = 1e-6;
        let num = DMat2::from_cols(
            (v_g(x + DVec2::X * eps) - v_g(x)) / eps,
            (v_g(x + DVec2::Y * eps) - v_g(x)) / eps,
        );
        let exact = ax.reflect_tensor(a);
        assert!((num - exact).to_cols_array().iter().all(|e| e.abs() < 1e-9), "{num} vs {exact}");
    }

    #[test]
    fn hoop_terms_are_bounded_at_the_axis_and_exact_off_it() {
        let ax = drop_axis();
        // Off the axis: k_θθ = v_r/r exactly, and the hoop force of σ_rr − σ_θθ = 1, σ_rz = 2
        // (with p′ = 0.25 moved to the pair sum's conservative part).
        assert_eq!(ax.hoop_strain_rate(DVec2::new(2.0, 0.0), DVec2::new(3.0, 5.0)), 1.5);
        let dev = DMat2::from_cols_array(&[1.5, 2.0, 2.0, 0.0]);
        assert_eq!(ax.hoop_acceleration(DVec2::new(2.0, 1.0), 1.0, dev, 0.75, 0.25), DVec2::new(0.5, 1.0));
        // At and beyond the axis the radius is held at r₀/2: finite, with the sign of v_r.
        assert_eq!(ax.hoop_strain_rate(DVec2::new(1e-12, 0.0), DVec2::new(1.0, 0.0)), 2.0);
        assert!(ax.plane_mass(1.0, DVec2::new(-0.1, 0.0)).is_finite());
        // The signed rate: an axis ghost (r and v_r reflected) carries its source's v_r/r̃.
        for x in [DVec2::new(2.0, 1.0), DVec2::new(0.2, 1.0)] {
            let v = DVec2::new(3.0, 5.0);
            let (own, ghost) =
                (ax.signed_hoop_strain_rate(x, v), ax.signed_hoop_strain_rate(ax.reflect(x), ax.reflect(v)));
            assert_eq!((own, ghost), (ax.hoop_strain_rate(x, v), own));
        }
        // A ring's plane mass is ρA where the ring sits.
        let x = DVec2::new(3.0, 1.0);
        let m = ax.ring_mass(x, 1000.0, 0.01);
        assert!((ax.plane_mass(m, x) - 10.0).abs() < 1e-12);
    }
}
