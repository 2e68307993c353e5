//! ptt-sph: viscoelastic Phan-Thien–Tanner fluids with weakly compressible SPH.
//!
//! Data path: case file → [`case`] (validated physical parameters) → [`scenario`] (initial
//! particles) → [`sph`] (the solver) → [`analysis`] (probes, analytical solutions); [`run`]
//! advances a solver to its end time for every consumer (headless files, the explorer, bench, soak).

/// The floating-point type of every physical value.
pub type Real = f64;

pub mod analysis;
pub mod bench;
pub mod builtin;
pub mod case;
pub mod check;
pub mod figures;
pub mod flow;
pub mod headless;
pub mod memory;
pub mod models;
pub mod output;
pub mod plot;
pub mod render;
pub mod rheometer;
pub mod run;
pub mod scenario;
pub mod soak;
pub mod sph;
pub mod sweep;
pub mod team;
pub mod ui;
