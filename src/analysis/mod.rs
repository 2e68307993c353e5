//! Probes of the simulated flow and the analytical solutions they are compared with.

pub mod analytical;
pub mod pipe;
pub mod probes;
pub mod spreading;
pub mod table;

pub use table::Table;
