//! N-storey shear buildings with a friction damper in every storey: the model, its modes and
//! integrators that are exact between events or a familiar cross-check.
//!
//! **For**: a bare frame from floor masses and storey stiffnesses ([`Building`]: K, Rayleigh C
//! from two of its modes, [`Modes`] with periods, mass-normalised shapes, participation and
//! effective masses); per-storey dampers ([`StoreyDampers`]); running one building under a
//! record or a harmonic ground acceleration ([`exact::run`], [`newmark::run`],
//! [`rosenbrock::run`]) to peaks per storey and floor and of the roof, damper forces, slips, an
//! energy account and work counters.
//!
//! **Not for**: sweeps, parallelism, files or tables (the `frames` stage and the CLI do those);
//! the SDOF frame (that is `models` + `solvers`, which an N = 1 building reproduces to
//! round-off). Kernels are serial and faer runs sequentially (`Par::Seq`: this crate is built
//! without faer's rayon), so a sweep may fan runs out over threads.
//!
//! # Conventions
//! SI units. Floors i = 1..N (1 lowest; index 0 in slices), relative displacements u, storey
//! drifts d_i = u_i − u_{i−1}. `M ü + C u̇ + K u + Bᵀ f_d = −M 1 a_g(t)`, f_d the storey damper
//! forces acting on the drifts (B maps u to d).

mod building;
mod dampers;
mod error;
pub mod exact;
mod load;
mod modes;
pub mod newmark;
mod pattern;
mod pattern_modes;
mod qep;
mod result;
pub mod rosenbrock;
mod search;
mod sink;
mod tridiagonal;
mod viscous;

pub use building::Building;
pub use dampers::{SlipDistribution, StoreyDampers};
pub use error::FrameError;
pub use load::GroundLoad;
pub use modes::Modes;
pub use result::{FrameEnergy, FrameResult, FrameWork};
pub use sink::{FrameHistory, FrameRow, FrameSink, FrameState, NullFrameSink};
