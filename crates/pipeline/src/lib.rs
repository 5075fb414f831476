//! The study as data, and the bookkeeping that makes its stages incremental and safe.
//!
//! **For**: the schema of `pipeline.toml` ([`RawConfig`], a 1:1 serde image with the paper's
//! values as defaults) and its validation into a [`Plan`] (grids expanded, model and integrator
//! names checked, errors naming the TOML key); the stage graph ([`Stage`]); stage fingerprints
//! ([`fingerprint`]) that hash a stage's resolved table, its input files' contents, its
//! upstream stages' output hashes and the source of the code that computes it — never mtimes
//! or absolute paths; finding the workspace and its git revision at run time ([`workspace`]); stage manifests ([`Manifest`]); and the atomic commit of a stage's
//! outputs ([`StageCommit`]: clear the manifest, write to a staging directory, rename, write the
//! manifest last).
//!
//! **Not for**: computing anything physical, or reading tables (that is `tables`). This crate is
//! cheap to build (no polars, no rayon) so that `xtask` can decide what is stale without
//! building the numerics.

pub mod archive;
mod commit;
mod config;
pub mod fingerprint;
mod grid;
mod manifest;
pub mod orchestrate;
mod stage;
pub mod status;
pub mod time;
pub mod workspace;

pub use commit::{StageCommit, atomic_write};
pub use config::{
    ConfigError, FrequencyPlan, MotionsPlan, Physics, Plan, RawConfig, RecordSelection, ReportPlan,
    SpectraPlan, SteadyPlan, ValidationPlan, steady_rtol_for,
};
pub use fingerprint::{
    CodeSource, Fingerprinter, MissingCodePath, SourceFile, code_hash, differing_files, sha256_file,
    sha256_hex, source_files,
};
pub use grid::Spacing;
pub use manifest::{FileEntry, Manifest, ManifestError, UpstreamEntry};
pub use stage::Stage;
