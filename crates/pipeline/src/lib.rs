//! The bookkeeping that makes the study's stages incremental and safe.
//!
//! **For**: the schema of `pipeline.toml` ([`RawConfig`], a 1:1 serde image with the paper's
//! values as defaults) and its validation into a [`study::Plan`] ([`load_plan`]: grids
//! expanded, names checked, errors naming the TOML key); the stage graph ([`Stage`]); stage
//! fingerprints ([`fingerprint`]) over a stage's serialised plan ([`stage_params`]), its input
//! files' contents, its upstream stages' output hashes and the source that computes it — never
//! mtimes or absolute paths; finding the workspace and its git revision at run time
//! ([`workspace`]); manifests ([`Manifest`]); the atomic commit of a stage's outputs
//! ([`StageCommit`]: clear the manifest, write to a staging directory, rename, write the
//! manifest last); archives.
//!
//! **Not for**: computing anything physical, or reading tables (that is `tables`). It depends on
//! `study` and small crates only (no models, solvers, polars or rayon), so that `xtask` can
//! decide what is stale without building the numerics (a tidy test holds the graph).

pub mod archive;
mod commit;
pub mod fingerprint;
mod grid;
mod manifest;
pub mod orchestrate;
mod params;
mod resolve;
mod schema;
pub mod shard;
mod stage;
pub mod status;
pub mod time;
pub mod workspace;

pub use commit::{StageCommit, atomic_write};
pub use fingerprint::{
    CodeSource, Fingerprinter, MissingCodePath, SourceFile, code_hash, differing_files, sha256_file,
    sha256_hex, source_files,
};
pub use grid::Spacing;
pub use manifest::{FileEntry, Manifest, ManifestError, UpstreamEntry};
pub use params::{all_params, stage_params};
pub use resolve::load_plan;
pub use schema::{ConfigError, RawConfig};
pub use stage::Stage;
pub use study::{
    FrequencyPlan, MotionsPlan, Physics, Plan, RecordSelection, ReportPlan, SpectraPlan, SteadyPlan,
    ValidationPlan,
};
