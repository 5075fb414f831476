//! `fdamp stage NAME`: run one pipeline stage into `results/`, with its manifest.
//!
//! Each stage module exposes `run(&Plan, out_dir) -> Outcome`; this module does the
//! bookkeeping around it: fingerprint, atomic commit, manifest, one-line summary.

mod analysis;
mod frequency_response;
mod motions;
mod report;
mod spectra;
mod tables_out;
mod validation;

use anyhow::{Context, bail};
use clap::Args;
use pipeline::status::StageState;
use pipeline::{Manifest, Stage, StageCommit};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Run one stage, whatever its state (its upstream stages must have results).
#[derive(Args, Debug)]
pub struct StageArgs {
    /// Stage: motions, validation, frequency_response, spectra, analysis, report.
    #[arg(value_parser = parse_stage)]
    name: Stage,
    /// The study's configuration.
    #[arg(long, default_value = "pipeline.toml")]
    config: PathBuf,
    /// Where stage outputs go (one directory per stage).
    #[arg(long, default_value = "results")]
    results: PathBuf,
    /// The fdamp workspace (for the git revision, and the check that its source is the code
    /// this binary was built from). Default: the one `cargo run` names, else the nearest above
    /// the config file, else above the current directory; none outside a workspace.
    #[arg(long)]
    workspace: Option<PathBuf>,
}

fn parse_stage(s: &str) -> Result<Stage, String> {
    s.parse()
}

/// What a stage reports besides its files.
pub struct Outcome {
    /// Any output computed from synthetic records.
    pub synthetic: bool,
    /// Messages for the user (also stored in the manifest).
    pub notes: Vec<String>,
    /// Stage-specific numbers for the manifest.
    pub summary: serde_json::Value,
}

/// Environment variable naming a stage to abort just before its commit (for the tests of
/// interrupted runs).
const ABORT_HOOK: &str = "FDAMP_TEST_ABORT_BEFORE_COMMIT";

pub fn run(args: &StageArgs) -> anyhow::Result<ExitCode> {
    let plan = pipeline::load_plan(&args.config)?;
    let stage = args.name;
    let prov = crate::provenance::establish(args.workspace.as_deref(), &args.config, &[stage])?;
    let state = StageState::current(&plan, &args.results, stage, &prov.code)
        .with_context(|| format!("stage {stage}: reading its inputs"))?;
    if let Some(e) = &state.missing_upstream {
        bail!("stage {stage}: {e}");
    }
    let started_utc = pipeline::time::now_utc();
    let t0 = Instant::now();
    let commit = StageCommit::begin(&args.results, stage)
        .with_context(|| format!("stage {stage}: preparing {}", args.results.display()))?;
    let outcome = match stage {
        Stage::Motions => motions::run(&plan, commit.dir()),
        Stage::Validation => validation::run(&plan, commit.dir()),
        Stage::FrequencyResponse => frequency_response::run(&plan, commit.dir()),
        Stage::Spectra => spectra::run(&plan, &args.results, commit.dir()),
        Stage::Analysis => analysis::run(&plan, &args.results, commit.dir()),
        Stage::Report => report::run(&plan, &args.results, commit.dir(), &prov.git),
    }
    .with_context(|| format!("stage {stage}"))?;
    if std::env::var(ABORT_HOOK).is_ok_and(|s| s == stage.name()) {
        eprintln!("{ABORT_HOOK}={stage}: aborting before the commit");
        std::process::abort();
    }
    let wall_s = t0.elapsed().as_secs_f64();
    let manifest = Manifest {
        stage: stage.name().into(),
        fingerprint: state.fingerprint,
        code_hash: state.code_hash,
        params: state.params,
        inputs: state.inputs,
        upstream: state.upstream,
        outputs: vec![],
        outputs_digest: String::new(),
        synthetic: outcome.synthetic,
        fdamp_version: env!("CARGO_PKG_VERSION").into(),
        git_revision: prov.git.to_string(),
        started_utc,
        wall_s,
        notes: outcome.notes.clone(),
        summary: outcome.summary,
    };
    let m = commit.commit(manifest).with_context(|| format!("stage {stage}: writing results"))?;
    for n in &outcome.notes {
        eprintln!("{stage}: note: {n}");
    }
    let files: Vec<_> = m.outputs.iter().map(|o| o.path.as_str()).collect();
    eprintln!(
        "{stage}: wrote {} in {:.2} s{}",
        files.join(", "),
        wall_s,
        if m.synthetic { " (SYNTHETIC records)" } else { "" }
    );
    Ok(ExitCode::SUCCESS)
}
