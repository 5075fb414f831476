//! The study as plain data: what is computed, not how.
//!
//! **For**: the name-level enums every crate speaks ([`DamperKind`], [`Integrator`] with its
//! settings, [`PeakReading`]), and the resolved, validated plan of each stage ([`Plan`]) that
//! `pipeline` makes from `pipeline.toml` and `sweep` and the stages run. Everything derives
//! `Serialize`: a stage's parameter fingerprint is the serialisation of its plan, so a field
//! cannot be left out of it.
//!
//! **Not for**: numerics (which integrator a model gets by default, at which tolerance, is the
//! solvers' and sweeps' policy: a plan says only what the user chose), files, or TOML (the raw
//! schema and its resolution are `pipeline`'s). It sits at the bottom of the crate graph and
//! depends on serde alone.

mod names;
mod plan;

pub use names::{DamperKind, Integrator, PeakReading};
pub use plan::{
    FrameBuildingPlan, FramesPlan, FrequencyPlan, ModelChoice, MotionsPlan, Physics, Plan, RecordSelection,
    ReportPlan, SpectraPlan, SteadyPlan, ValidationPlan,
};
