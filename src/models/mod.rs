//! Constitutive models as units. Each model is one module: its `[model]` keys with their ranges
//! and defaults, its conversion from the dimensionless groups to physical parameters, its display
//! name, and its law — the rate of the polymer stress and the stress itself — that the solver
//! integrates. [`Constitutive`] registers the models a case file can name; [`Law`] dispatches the
//! solver's calls, one `match` per operation, here and nowhere else.
//!
//! Adding a model: a module with its [`Unit`] (keys, physical law) and its law's functions, a
//! variant of [`Constitutive`] and of [`Law`] with their arms below (docs/method.md, "Adding a
//! model").

pub mod carreau_yasuda;
pub mod fene;
pub mod giesekus;
pub mod newtonian;
pub mod oldroyd_b;
pub mod ptt;

use crate::Real;
use crate::check::{CaseError, invalid};
use glam::DMat2;
use serde::{Deserialize, Serialize};

/// Which constitutive equation closes the stress (`model.constitutive` of a case file, in kebab
/// case: `ptt-linear`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Constitutive {
    /// No polymer; the whole viscosity is the solvent's.
    Newtonian,
    OldroydB,
    /// PTT with f = 1 + (ελ₁/η_p) tr τ (S8).
    PttLinear,
    /// PTT with f = exp((ελ₁/η_p) tr τ).
    PttExponential,
    /// Giesekus, with the mobility α.
    Giesekus,
    /// FENE-P, with the extensibility L².
    FeneP,
    /// FENE-CR, with the extensibility L².
    FeneCr,
    /// Carreau–Yasuda: an inelastic shear-thinning viscosity.
    CarreauYasuda,
}

impl Constitutive {
    /// Every model's keys, each once: the models' own in the order of [`Self::ALL`], then We and β,
    /// which several share (the explorer's sliders).
    pub fn all_keys() -> Vec<&'static Key> {
        let mut keys: Vec<&'static Key> = Vec::new();
        for key in Self::ALL.iter().flat_map(|m| m.unit().keys()) {
            if keys.iter().all(|k| k.name != key.name) {
                keys.push(key);
            }
        }
        keys.sort_by_key(|k| [WE.name, BETA.name].contains(&k.name));
        keys
    }

    /// Every model, in the order menus list them.
    pub const ALL: [Constitutive; 8] = [
        Constitutive::Newtonian,
        Constitutive::OldroydB,
        Constitutive::PttLinear,
        Constitutive::PttExponential,
        Constitutive::Giesekus,
        Constitutive::FeneP,
        Constitutive::FeneCr,
        Constitutive::CarreauYasuda,
    ];

    /// The model's unit: the registration of each model.
    pub fn unit(self) -> &'static dyn Unit {
        match self {
            Constitutive::Newtonian => &newtonian::Newtonian,
            Constitutive::OldroydB => &oldroyd_b::OldroydB,
            Constitutive::PttLinear => &ptt::Ptt(ptt::Kind::Linear),
            Constitutive::PttExponential => &ptt::Ptt(ptt::Kind::Exponential),
            Constitutive::Giesekus => &giesekus::Giesekus,
            Constitutive::FeneP => &fene::Fene(fene::Kind::P),
            Constitutive::FeneCr => &fene::Fene(fene::Kind::Cr),
            Constitutive::CarreauYasuda => &carreau_yasuda::CarreauYasuda,
        }
    }
}

/// The name users read (captions, the explorer, legends).
impl std::fmt::Display for Constitutive {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.unit().display())
    }
}

/// What a model is to a case: the keys it reads and the law they give.
pub trait Unit: Sync {
    /// The name users read.
    fn display(&self) -> &'static str;

    /// The `[model]` keys it reads besides `constitutive` and `re`.
    fn keys(&self) -> &'static [Key];

    /// Its law in physical units, for a fluid of total viscosity `eta` in a flow whose time unit
    /// is `time_unit` = L/U (so λ₁ = We · L/U).
    fn law(&self, m: &ModelFile, eta: Real, time_unit: Real) -> Rheology;
}

/// A `[model]` key: its name, the symbol users read, what it means, its accepted range and its
/// default (`None`: required).
#[derive(Clone, Copy, Debug)]
pub struct Key {
    pub name: &'static str,
    pub symbol: &'static str,
    pub doc: &'static str,
    /// The accepted values: (low, high, low included, high included).
    pub range: (Real, Real, bool, bool),
    pub default: Option<Real>,
    /// The explorer's slider.
    pub slider: Slider,
}

/// The explorer's slider of a key: its range, scale and the value a model switched to starts at
/// when the case does not give it.
#[derive(Clone, Copy, Debug)]
pub struct Slider {
    pub range: (Real, Real),
    pub logarithmic: bool,
    pub start: Real,
}

impl Key {
    /// The key's value in `m`, its default where it is absent; an error naming the key where it
    /// is absent without a default or out of its range.
    pub fn value(&self, m: &ModelFile) -> Result<Real, CaseError> {
        let key = format!("model.{}", self.name);
        let v = match (m.get(self.name), self.default) {
            (Some(v), _) => v,
            (None, Some(d)) => return Ok(d),
            (None, None) => {
                return Err(invalid(
                    &key,
                    "missing",
                    format!("the {} model needs {}", m.constitutive, self.doc),
                ));
            }
        };
        let (lo, hi, lo_in, hi_in) = self.range;
        let above = if lo_in { v >= lo } else { v > lo };
        let below = if hi_in { v <= hi } else { v < hi };
        if v.is_finite() && above && below {
            return Ok(v);
        }
        let (a, b) = (if lo_in { "[" } else { "(" }, if hi_in { "]" } else { ")" });
        let hi_text = if hi.is_infinite() { "∞".to_string() } else { hi.to_string() };
        Err(invalid(&key, v, format!("{} must lie in {a}{lo}, {hi_text}{b}", self.doc)))
    }

    /// The value the case gives, else the default, else the slider's start (no check).
    pub fn shown(&self, m: &ModelFile) -> Real {
        m.get(self.name).or(self.default).unwrap_or(self.slider.start)
    }
}

/// Weissenberg number We = λ₁U/L.
pub const WE: Key = Key {
    name: "we",
    symbol: "We",
    doc: "the Weissenberg number We = λ₁U/L",
    range: (0.0, Real::INFINITY, false, false),
    default: None,
    slider: Slider { range: (0.01, 10.0), logarithmic: true, start: 1.0 },
};

/// Viscosity ratio β = η_s/η.
pub const BETA: Key = Key {
    name: "beta",
    symbol: "β",
    doc: "the viscosity ratio β = η_s/η (> 0: the solver needs a solvent viscosity)",
    range: (0.0, 1.0, false, true),
    default: None,
    slider: Slider { range: (0.0, 1.0), logarithmic: false, start: 0.1 },
};

/// The optional keys of [`ModelFile`], listed once: its `KEYS` and its field lookup.
macro_rules! model_keys {
    ($($key:ident),* $(,)?) => {
        impl ModelFile {
            /// The keys a `[model]` table may have besides `constitutive` and `re`.
            pub const KEYS: [&'static str; [$(stringify!($key)),*].len()] = [$(stringify!($key)),*];

            /// The value of a key other than `constitutive` and `re`, if the table has it.
            pub fn get(&self, key: &str) -> Option<Real> {
                $(if key == stringify!($key) {
                    return self.$key;
                })*
                None
            }

            fn slot(&mut self, key: &str) -> Option<&mut Option<Real>> {
                $(if key == stringify!($key) {
                    return Some(&mut self.$key);
                })*
                None
            }
        }
    };
}

model_keys!(epsilon, we, beta, alpha, extensibility, power_index, yasuda, carreau_we, viscosity_ratio_inf);

/// `[model]`: the rheology in the paper's dimensionless groups. The keys a model does not read are
/// kept (and written back) but warned of, so that `--set model.constitutive=…` switches the model
/// of any case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    pub constitutive: Constitutive,
    /// PTT extensional parameter ε ≥ 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub epsilon: Option<Real>,
    /// Weissenberg number We = λ₁U/L > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub we: Option<Real>,
    /// Reynolds number Re = ρUL/η > 0.
    pub re: Real,
    /// Viscosity ratio β = η_s/η in (0, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta: Option<Real>,
    /// Giesekus mobility α in [0, ½].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<Real>,
    /// FENE extensibility L² > 3.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extensibility: Option<Real>,
    /// Carreau–Yasuda power-law index n > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub power_index: Option<Real>,
    /// Carreau–Yasuda exponent a > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yasuda: Option<Real>,
    /// Carreau time λ_c U/L ≥ 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub carreau_we: Option<Real>,
    /// η_∞/η₀ in [0, 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscosity_ratio_inf: Option<Real>,
}

impl ModelFile {
    /// A table of this model with no keys but Re.
    pub fn new(constitutive: Constitutive, re: Real) -> Self {
        let mut m: ModelFile =
            toml::from_str(&format!("constitutive = 'newtonian'\nre = {re}")).expect("a table");
        m.constitutive = constitutive;
        m
    }

    /// Sets a key of [`Self::KEYS`] (`None` removes it); false for any other name.
    pub fn set(&mut self, key: &str, value: Option<Real>) -> bool {
        self.slot(key).map(|slot| *slot = value).is_some()
    }
    /// The keys the table has besides `constitutive` and `re`.
    fn given(&self) -> impl Iterator<Item = &'static str> + '_ {
        Self::KEYS.into_iter().filter(|k| self.get(k).is_some())
    }

    /// Checks Re and every key the model reads; returns the warnings of the keys it does not read.
    pub fn validate(&self) -> Result<Vec<String>, CaseError> {
        if !(self.re.is_finite() && self.re > 0.0) {
            return Err(invalid("model.re", self.re, "must be a finite number > 0"));
        }
        let unit = self.constitutive.unit();
        for key in unit.keys() {
            key.value(self)?;
        }
        let unused = self.given().filter(|k| unit.keys().iter().all(|key| key.name != *k));
        Ok(unused.map(|k| format!("model.{k} is not used by the {} model", self.constitutive)).collect())
    }

    /// (symbol, value) of each key the model reads, in its order (for captions and legends).
    pub fn parameters(&self) -> Vec<(&'static str, Real)> {
        self.constitutive.unit().keys().iter().map(|k| (k.symbol, k.shown(self))).collect()
    }

    /// The model's law in physical units (see [`Unit::law`]); the table must have been validated.
    pub fn law(&self, eta: Real, time_unit: Real) -> Rheology {
        self.constitutive.unit().law(self, eta, time_unit)
    }
}

/// The rheology in physical units: the solvent viscosity and the polymer's law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rheology {
    /// Solvent viscosity η_s [Pa·s].
    pub eta_s: Real,
    /// Polymer viscosity η_p [Pa·s]; zero without a polymer.
    pub eta_p: Real,
    /// Relaxation time λ₁ [s] (reported for every model; a law without polymer has no use of it).
    pub lambda: Real,
    pub law: Law,
}

/// The law of the polymer stress, with the model's own parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Law {
    /// τ ≡ 0.
    Newtonian,
    /// Dτ/Dt = kτ + τkᵀ + (η_p/λ₁) γ̇ − τ/λ₁.
    OldroydB,
    /// PTT: the relaxation term scaled by f(tr τ).
    Ptt(ptt::PttLaw),
    /// Giesekus: Oldroyd-B's rate − (α/η_p) τ·τ.
    Giesekus { alpha: Real },
    /// FENE-P or FENE-CR, through the conformation.
    Fene(fene::FeneLaw),
    /// No polymer; the solvent's viscosity is η(γ̇).
    CarreauYasuda(carreau_yasuda::CarreauYasudaLaw),
}

impl Rheology {
    /// Which model the law is.
    pub fn model(&self) -> Constitutive {
        match self.law {
            Law::Newtonian => Constitutive::Newtonian,
            Law::OldroydB => Constitutive::OldroydB,
            Law::Ptt(p) => p.model(),
            Law::Giesekus { .. } => Constitutive::Giesekus,
            Law::Fene(f) => match f.kind {
                fene::Kind::P => Constitutive::FeneP,
                fene::Kind::Cr => Constitutive::FeneCr,
            },
            Law::CarreauYasuda(_) => Constitutive::CarreauYasuda,
        }
    }

    #[inline]
    pub fn has_polymer(&self) -> bool {
        !matches!(self.law, Law::Newtonian | Law::CarreauYasuda(_)) && self.eta_p > 0.0
    }

    /// PTT's ε; zero for every other law.
    pub fn epsilon(&self) -> Real {
        match self.law {
            Law::Ptt(p) => p.epsilon,
            _ => 0.0,
        }
    }

    /// The factor of the relaxation term, f(tr τ): 1 but for PTT (S8 and its exponential form).
    #[inline]
    pub fn f(&self, trace: Real) -> Real {
        match self.law {
            Law::Ptt(p) => p.f(self, trace),
            _ => 1.0,
        }
    }

    /// The solvent viscosity under the velocity gradient k (plane block) and k_extra (the third
    /// diagonal component): η_s, or Carreau–Yasuda's η(γ̇).
    #[inline]
    pub fn solvent_viscosity(&self, k: DMat2, k_extra: Real) -> Real {
        match self.law {
            Law::CarreauYasuda(cy) => cy.viscosity(self.eta_s, carreau_yasuda::shear_rate(k, k_extra)),
            _ => self.eta_s,
        }
    }

    /// S11: Dτ/Dt of the plane block and of the one diagonal component outside the plane (τ_zz of a
    /// planar flow, whose k_extra = 0; τ_θθ of an axisymmetric one, k_extra = k_θθ = v_r/r), with f
    /// of the whole trace.
    #[inline]
    pub fn stress_rate(&self, k: DMat2, k_extra: Real, tau: DMat2, tau_extra: Real) -> (DMat2, Real) {
        if !self.has_polymer() {
            return (DMat2::ZERO, 0.0);
        }
        let (eta_p, lambda) = (self.eta_p, self.lambda);
        if let Law::Fene(fene) = self.law {
            return fene.rate(self, k, k_extra, tau, tau_extra);
        }
        let f = self.f(tau.x_axis.x + tau.y_axis.y + tau_extra);
        let extra = oldroyd_b::extra_rate(eta_p, lambda, k_extra, tau_extra, f);
        let extra = match self.law {
            Law::Giesekus { alpha } => extra + giesekus::extra_mobility(alpha, eta_p, tau_extra),
            _ => extra,
        };
        (self.plane_rate(k, tau, f), extra)
    }

    /// Whether τ_zz of a planar flow stays zero, so that [`Rheology::plane_stress_rate`] is the
    /// whole of S11 there: every law but FENE's, whose conformation carries A_zz.
    pub fn plane_closed(&self) -> bool {
        !matches!(self.law, Law::Fene(_))
    }

    /// S11 of the plane block of a planar flow whose τ_zz stays zero ([`Rheology::plane_closed`]):
    /// [`Rheology::stress_rate`] with k_zz = τ_zz = 0, without the third component.
    #[inline]
    pub fn plane_stress_rate(&self, k: DMat2, tau: DMat2) -> DMat2 {
        if !self.has_polymer() {
            return DMat2::ZERO;
        }
        self.plane_rate(k, tau, self.f(tau.x_axis.x + tau.y_axis.y))
    }

    /// The plane block of S11 under a non-FENE law with the relaxation factor f.
    #[inline]
    fn plane_rate(&self, k: DMat2, tau: DMat2, f: Real) -> DMat2 {
        let plane = oldroyd_b::rate(self.eta_p, self.lambda, k, tau, f);
        match self.law {
            Law::Giesekus { alpha } => plane + giesekus::mobility(alpha, self.eta_p, tau),
            _ => plane,
        }
    }

    /// The polymer's relaxation time at rest, λ₁/f(A = I): λ₁ but for FENE-P, whose f is
    /// a = L²/(L² − 3) at rest (the relaxation's time-step limit).
    pub fn relaxation_time(&self) -> Real {
        match self.law {
            Law::Fene(fene) => self.lambda / fene.f_at_rest(),
            _ => self.lambda,
        }
    }

    /// Whether the law bounds the dumbbells' extension (FENE: tr A < L²).
    pub fn is_extensible(&self) -> bool {
        matches!(self.law, Law::Fene(_)) && self.has_polymer()
    }

    /// (tr A, L²) of a FENE fluid's stress, whose tr A must stay below L²; None for other laws.
    pub fn extension(&self, tau: DMat2, tau_extra: Real) -> Option<(Real, Real)> {
        match self.law {
            Law::Fene(fene) if self.is_extensible() => Some(fene.extension(self, tau, tau_extra)),
            _ => None,
        }
    }
}

/// η_s and η_p of a fluid of total viscosity `eta` with viscosity ratio β = η_s/η.
pub(crate) fn split(eta: Real, beta: Real) -> (Real, Real) {
    (beta * eta, (1.0 - beta) * eta)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> ModelFile {
        toml::from_str(text).expect("a [model] table")
    }

    #[test]
    fn a_model_checks_its_own_keys_and_warns_of_the_others() {
        // Oldroyd-B reads We and β; PTT's ε is kept but warned of; a missing We is an error that
        // names the key; β out of (0, 1] names its range.
        let ob = table("constitutive = 'oldroyd-b'\nepsilon = 0.3\nwe = 0.1\nre = 0.1\nbeta = 0.1");
        assert_eq!(ob.validate().unwrap(), ["model.epsilon is not used by the Oldroyd-B model"]);
        let e = table("constitutive = 'oldroyd-b'\nre = 0.1\nbeta = 0.1").validate().unwrap_err().to_string();
        assert!(e.starts_with("model.we = missing") && e.contains("Weissenberg"), "{e}");
        let e = table("constitutive = 'ptt-linear'\nepsilon = 0.2\nwe = 1\nre = 1\nbeta = 0").validate();
        assert!(e.unwrap_err().to_string().contains("model.beta = 0: the viscosity ratio"));
        let e = table("constitutive = 'ptt-linear'\nepsilon = -1\nwe = 1\nre = 1\nbeta = 0.5").validate();
        assert!(e.unwrap_err().to_string().contains("must lie in [0, ∞)"));
        // Giesekus: α in [0, ½], named with its range; required.
        let e = table("constitutive = 'giesekus'\nalpha = 0.7\nwe = 1\nre = 1\nbeta = 0.5").validate();
        let e = e.unwrap_err().to_string();
        assert!(e.starts_with("model.alpha = 0.7") && e.contains("must lie in [0, 0.5]"), "{e}");
        let e = table("constitutive = 'giesekus'\nwe = 1\nre = 1\nbeta = 0.5").validate().unwrap_err();
        assert!(e.to_string().starts_with("model.alpha = missing"), "{e}");
        let g = table("constitutive = 'giesekus'\nalpha = 0.2\nwe = 1\nre = 1\nbeta = 0.5");
        assert!(g.validate().unwrap().is_empty());
        assert_eq!(g.law(1.0, 1.0).law, Law::Giesekus { alpha: 0.2 });
        // Newtonian reads only Re; its law is all solvent.
        let n = table("constitutive = 'newtonian'\nre = 5");
        assert!(n.validate().unwrap().is_empty());
        let law = n.law(4.0, 0.02);
        assert_eq!((law.eta_s, law.eta_p, law.has_polymer()), (4.0, 0.0, false));
    }

    #[test]
    fn the_dimensionless_groups_give_the_seed_drops_law() {
        // Re = 5, We = 1, β = 0.1 with η = 4 Pa·s and L/U = 0.02 s: η_s = 0.4, η_p = 3.6, λ₁ = 0.02.
        let m = table("constitutive = 'ptt-linear'\nepsilon = 0.01\nwe = 1\nre = 5\nbeta = 0.1");
        let r = m.law(4.0, 0.02);
        assert!(
            (r.eta_s - 0.4).abs() < 1e-12 && (r.eta_p - 3.6).abs() < 1e-12 && (r.lambda - 0.02).abs() < 1e-15
        );
        assert_eq!((r.model(), r.epsilon()), (Constitutive::PttLinear, 0.01));
    }
}

#[cfg(test)]
mod checks;
