//! The Newtonian fluid: no polymer, the whole viscosity the solvent's (η_s = η).

use super::{Key, Law, ModelFile, Rheology, Unit};
use crate::Real;

/// The Newtonian model's unit.
pub struct Newtonian;

impl Unit for Newtonian {
    fn display(&self) -> &'static str {
        "Newtonian"
    }

    fn keys(&self) -> &'static [Key] {
        &[]
    }

    fn law(&self, _m: &ModelFile, eta: Real, _time_unit: Real) -> Rheology {
        Rheology { eta_s: eta, eta_p: 0.0, lambda: 0.0, law: Law::Newtonian }
    }
}
