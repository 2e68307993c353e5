//! The divergence guard: what a run is watched for, the thresholds, and the diagnosis a diverged run
//! stops with (step, time, particle, quantity, value and limit).

use super::Real;
use crate::models::Rheology;
use glam::{DMat2, DVec2};

/// Thresholds past which a run is declared diverged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Guard {
    /// Largest allowed |ρ/ρ₀ − 1|.
    pub max_density_deviation: Real,
    /// Smallest allowed fluid pair distance, as a fraction of r₀ (particle clustering).
    pub min_pair_distance: Real,
    /// Box the fluid must stay in.
    pub domain: (DVec2, DVec2),
}

/// What the guard found wrong with a particle: the quantity, its value and the limit.
pub(super) type Flag = (Quantity, Real, Real);

impl Guard {
    /// The first watched quantity of one fluid particle that is out of bounds; `tau` is its
    /// polymer stress (the plane block and the component outside the plane), and `extensible` the
    /// rheology where it bounds the dumbbells' extension (FENE; `None` otherwise).
    #[inline]
    pub(super) fn flag(
        &self,
        x: DVec2,
        v: DVec2,
        rho: Real,
        tau: (DMat2, Real),
        extensible: Option<&Rheology>,
        rho0: Real,
    ) -> Option<Flag> {
        // Every particle of a healthy run passes these few comparisons (a NaN fails them).
        let (lo, hi) = self.domain;
        let healthy = (rho / rho0 - 1.0).abs() <= self.max_density_deviation
            && x.cmpge(lo).all()
            && x.cmple(hi).all()
            && v.is_finite()
            && tau.0.is_finite()
            && tau.1.is_finite()
            && extensible.is_none();
        if healthy { None } else { self.diagnose(x, v, rho, tau, extensible, rho0) }
    }

    /// [`Guard::flag`] for a particle that failed its quick look: which quantity, in a fixed order.
    #[cold]
    #[inline(never)]
    fn diagnose(
        &self,
        x: DVec2,
        v: DVec2,
        rho: Real,
        tau: (DMat2, Real),
        extensible: Option<&Rheology>,
        rho0: Real,
    ) -> Option<Flag> {
        let finite = [
            ("position", x.is_finite()),
            ("velocity", v.is_finite()),
            ("density", rho.is_finite()),
            ("polymer stress", tau.0.is_finite() && tau.1.is_finite()),
        ];
        if let Some((field, _)) = finite.iter().find(|(_, ok)| !ok) {
            return Some((Quantity::NonFinite(field), Real::NAN, 0.0));
        }
        // A FENE dumbbell stretched to its length: tr A < L² (or a state no A gives).
        if let Some((trace, l2)) = extensible.and_then(|r| r.extension(tau.0, tau.1))
            && !(trace > 0.0 && trace < l2)
        {
            return Some((Quantity::Extension, trace, l2));
        }
        let dev = (rho / rho0 - 1.0).abs();
        if dev > self.max_density_deviation {
            return Some((Quantity::DensityDeviation, dev, self.max_density_deviation));
        }
        let (lo, hi) = self.domain;
        let out =
            [("x", x.x, lo.x, hi.x), ("y", x.y, lo.y, hi.y)].into_iter().find(|&(_, c, a, b)| c < a || c > b);
        out.map(|(axis, c, a, b)| (Quantity::LeftDomain(axis), c, if c < a { a } else { b }))
    }
}

/// What a run is watched for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Quantity {
    NonFinite(&'static str),
    DensityDeviation,
    /// Out of the domain box along this coordinate.
    LeftDomain(&'static str),
    Clustering,
    /// A FENE conformation's tr A at or beyond L².
    Extension,
}

/// Why and where a run stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct Divergence {
    pub step: u64,
    pub time: Real,
    pub particle: usize,
    pub quantity: Quantity,
    pub value: Real,
    pub limit: Real,
}

impl std::fmt::Display for Divergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let what = match self.quantity {
            Quantity::NonFinite(field) => format!("non-finite {field}"),
            Quantity::DensityDeviation => {
                format!("density deviation |rho/rho0 - 1| = {:.4} beyond {:.4}", self.value, self.limit)
            }
            Quantity::LeftDomain(axis) => {
                format!(
                    "left the domain: {axis} = {:.4e} m beyond its bound {:.4e} m",
                    self.value, self.limit
                )
            }
            Quantity::Extension => {
                format!(
                    "FENE dumbbells at full extension: tr A = {:.6} of the conformation reached L² = {}",
                    self.value, self.limit
                )
            }
            Quantity::Clustering => {
                format!("particle clustering: pair distance {:.4} r0 below {:.4} r0", self.value, self.limit)
            }
        };
        write!(
            f,
            "simulation diverged at step {} (t = {:.6} s): particle {} {what}",
            self.step, self.time, self.particle
        )
    }
}

impl std::error::Error for Divergence {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_guard_names_the_coordinate_and_the_bound_a_particle_crossed() {
        let guard = Guard {
            max_density_deviation: 0.3,
            min_pair_distance: 0.0,
            domain: (DVec2::new(0.0, 0.0), DVec2::new(0.25, 0.12)),
        };
        let flag = |x: DVec2| guard.flag(x, DVec2::ZERO, 1000.0, (DMat2::ZERO, 0.0), None, 1000.0);
        assert_eq!(flag(DVec2::new(0.1, 0.05)), None);
        assert_eq!(flag(DVec2::new(0.1, -1e-7)), Some((Quantity::LeftDomain("y"), -1e-7, 0.0)));
        assert_eq!(flag(DVec2::new(0.3, 0.05)), Some((Quantity::LeftDomain("x"), 0.3, 0.25)));
        let d = Divergence {
            step: 7,
            time: 0.5,
            particle: 3,
            quantity: Quantity::LeftDomain("y"),
            value: -1e-7,
            limit: 0.0,
        };
        assert!(
            d.to_string().contains("left the domain: y = -1.0000e-7 m beyond its bound 0.0000e0 m"),
            "{d}"
        );
    }
}
