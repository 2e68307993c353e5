//! What a case's values are checked with: the error that names the key, the value and the reason,
//! and the range checks the tables share.

use crate::Real;

/// A user error in a case: which key, which value, and why it is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CaseError {
    #[error("cannot read case file {path}: {reason}")]
    Read { path: String, reason: String },
    #[error("case file {path}: {message}")]
    Parse { path: String, message: String },
    #[error("--set {0}: expected KEY=VALUE, e.g. model.epsilon=0.1")]
    SetSyntax(String),
    /// A `--set KEY=VALUE` that the case file took without error made the case unreadable.
    #[error("--set {set}: {message}")]
    Override { set: String, message: String },
    #[error("{key} = {value}: {reason}")]
    Invalid { key: String, value: String, reason: String },
}

/// The error of a value out of its range: the key, the value and why.
pub fn invalid(key: &str, value: impl std::fmt::Display, reason: impl Into<String>) -> CaseError {
    CaseError::Invalid { key: key.into(), value: value.to_string(), reason: reason.into() }
}

/// A finite value > 0.
pub fn positive(key: &str, v: Real) -> Result<(), CaseError> {
    if v.is_finite() && v > 0.0 { Ok(()) } else { Err(invalid(key, v, "must be a finite number > 0")) }
}

/// A finite value ≥ 0, with the reason a bad one is refused.
pub fn non_negative(key: &str, v: Real, reason: &str) -> Result<(), CaseError> {
    if v.is_finite() && v >= 0.0 { Ok(()) } else { Err(invalid(key, v, reason)) }
}
