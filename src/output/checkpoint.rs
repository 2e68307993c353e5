//! Checkpoints: the whole state of a headless run in one file, from which `--restart` continues
//! it bit for bit (the resumed `probes.csv` equals an uninterrupted run's byte for byte).
//!
//! File format, version [`FORMAT_VERSION`] (all integers little-endian):
//!
//! | bytes | content |
//! |---|---|
//! | 8 | the magic `PTTSPHCK` |
//! | 4 | format version (u32) |
//! | 8 | payload length n (u64) |
//! | 4 | CRC-32 of the payload (u32) |
//! | n | the payload: [`Checkpoint`] encoded with postcard (serde) |
//!
//! The case travels as its TOML text, so that a checkpoint names its case the way a user reads it.
//! A new field or a changed meaning raises the version; a file of another version is refused.

use crate::analysis::analytical::LineState;
use crate::case::Case;
use crate::run::Run;
use crate::sph::{Real, SavedSolver, Solver};
use serde::{Deserialize, Serialize};
use std::path::Path;

pub const MAGIC: &[u8; 8] = b"PTTSPHCK";
/// 2: the polymer stress outside the plane in every run (`tau_extra`, and the wall dummies'), and the
/// 1-D reference's whole stress.
pub const FORMAT_VERSION: u32 = 2;
const HEADER: usize = 8 + 4 + 8 + 4;

/// Everything a headless run carries from one step to the next.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The program that wrote it (for messages; the format version decides what is read).
    pub program_version: String,
    /// The case, as `Case::to_toml` writes it.
    pub case_toml: String,
    pub solver: SavedSolver,
    pub run: RunProgress,
}

/// The run loop's own state: what was written so far and what the next rows depend on.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunProgress {
    /// `probes.csv` and `profiles.csv` as written up to the checkpoint.
    pub probes_csv: String,
    pub profiles_csv: Option<String>,
    /// Index of the next profile time due.
    pub next_profile: usize,
    pub max_u_p2_error: Option<Real>,
    pub initial_mass: Real,
    pub frames_written: usize,
    /// (time, file) of every VTK file written.
    pub vtk_series: Vec<(Real, String)>,
    /// The method-of-lines reference, when the case has one.
    pub reference: Option<LineState>,
}

/// Why a checkpoint is refused.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("checkpoint {path}: cannot read it: {reason}")]
    Read { path: String, reason: String },
    #[error("checkpoint {path}: not a ptt-sph checkpoint (it does not start with PTTSPHCK)")]
    NotACheckpoint { path: String },
    #[error(
        "checkpoint {path}: written in checkpoint format version {found}; this program ({}) reads version {FORMAT_VERSION}",
        env!("CARGO_PKG_VERSION")
    )]
    Version { path: String, found: u32 },
    #[error("checkpoint {path}: truncated: {have} of {need} bytes")]
    Truncated { path: String, have: usize, need: usize },
    #[error("checkpoint {path}: damaged: {reason}")]
    Damaged { path: String, reason: String },
    #[error("checkpoint {path}: it holds case '{theirs}', which is not the case given: {difference}")]
    OtherCase { path: String, theirs: String, difference: String },
}

impl Checkpoint {
    /// The checkpoint of `solver` running `case`, with the run loop's own state `run`.
    pub fn new(case: &Case, solver: &Solver, run: RunProgress) -> Result<Self, toml::ser::Error> {
        Ok(Self {
            program_version: env!("CARGO_PKG_VERSION").to_string(),
            case_toml: case.to_toml()?,
            solver: solver.saved(),
            run,
        })
    }

    /// The run continued with `case` (checked with [`Self::check_case`] or read from the
    /// checkpoint itself), and the run loop's state.
    pub fn resume(self, case: Case) -> (Run, RunProgress) {
        let run = Run::resume(case, self.solver, self.run.reference.clone());
        (run, self.run)
    }

    /// The case it holds.
    pub fn case(&self, path: &Path) -> Result<Case, CheckpointError> {
        Case::from_toml(&self.case_toml, &path.display().to_string(), "", &[])
            .map_err(|e| CheckpointError::Damaged { path: path.display().to_string(), reason: e.to_string() })
    }

    /// Refuses a `given` case that differs from the checkpoint's in anything but its end time.
    pub fn check_case(&self, path: &Path, given: &Case) -> Result<(), CheckpointError> {
        let saved = self.case(path)?;
        let saved = saved.with_overrides(&[format!("time.end={}", given.time().end)]).unwrap_or(saved);
        if saved == *given {
            return Ok(());
        }
        let (a, b) = (saved.to_toml().unwrap_or_default(), given.to_toml().unwrap_or_default());
        let difference =
            a.lines().zip(b.lines()).find(|(x, y)| x != y).map_or("a table differs".to_string(), |(x, y)| {
                format!("the checkpoint has `{x}`, the case `{y}`")
            });
        Err(CheckpointError::OtherCase {
            path: path.display().to_string(),
            theirs: saved.name().to_string(),
            difference,
        })
    }

    pub fn to_bytes(&self) -> Vec<u8> {
        let payload = postcard::to_stdvec(self).expect("a checkpoint always encodes");
        let mut bytes = Vec::with_capacity(HEADER + payload.len());
        bytes.extend_from_slice(MAGIC);
        bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        bytes.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
        bytes.extend_from_slice(&payload);
        bytes
    }

    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Self, CheckpointError> {
        let path_s = || path.display().to_string();
        if bytes.len() < MAGIC.len() || &bytes[..8] != MAGIC {
            return Err(CheckpointError::NotACheckpoint { path: path_s() });
        }
        let truncated = |need: usize| CheckpointError::Truncated { path: path_s(), have: bytes.len(), need };
        if bytes.len() < HEADER {
            return Err(truncated(HEADER));
        }
        let word = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"));
        let found = word(8);
        if found != FORMAT_VERSION {
            return Err(CheckpointError::Version { path: path_s(), found });
        }
        let len = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes")) as usize;
        let need = HEADER.saturating_add(len);
        if bytes.len() < need {
            return Err(truncated(need));
        }
        let payload = &bytes[HEADER..need];
        if crc32fast::hash(payload) != word(20) {
            return Err(CheckpointError::Damaged {
                path: path_s(),
                reason: "its checksum does not match".into(),
            });
        }
        postcard::from_bytes(payload)
            .map_err(|e| CheckpointError::Damaged { path: path_s(), reason: e.to_string() })
    }

    /// Writes through a temporary file and a rename: a checkpoint on disk is always whole.
    pub fn write(&self, path: &Path) -> anyhow::Result<()> {
        crate::output::write_atomic(path, &self.to_bytes())
    }

    pub fn read(path: &Path) -> Result<Self, CheckpointError> {
        let bytes = std::fs::read(path)
            .map_err(|e| CheckpointError::Read { path: path.display().to_string(), reason: e.to_string() })?;
        Self::from_bytes(&bytes, path)
    }
}
