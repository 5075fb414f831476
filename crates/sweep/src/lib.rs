//! The paper's three studies as grids of cases, run in parallel.
//!
//! **For**: expanding a resolved [`study::Plan`] table into cases (with the
//! integrators the config left to the defaults: [`solvers::default_integrator`], and for steady
//! states [`steady::default_integrator`]), running them on rayon
//! ([`par_map`]: results in case order whatever the thread count, a failing or panicking case
//! becomes a [`Failure`] with its [`CaseError`] and the sweep goes on, progress reported to the
//! caller's [`OnProgress`] callback), steady-state
//! detection for the harmonic study ([`steady`]), normalisation by the bare frame, and an
//! estimated cost per case ([`cost`]) by which a sweep is split into parts (`--shard K/N`: each
//! study runs any contiguous range of its case list, rows keeping their index in the whole).
//!
//! **Not for**: integration (that is `solvers`), or files: rows come back as plain structs and
//! the stage writes them. This is the only crate that uses parallelism; the kernels are serial.

pub mod analysis;
pub mod cost;
mod error;
pub mod optimum;
mod par;
mod progress;
pub mod spectra;
pub mod steady;
pub mod studies;

pub use error::CaseError;
pub use par::{Failure, SweepReport, par_map, par_map_grouped};
pub use progress::{OnProgress, Progress, no_progress};
