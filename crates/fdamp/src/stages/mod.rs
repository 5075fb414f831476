//! `fdamp stage NAME`: run one pipeline stage into `results/`, with its manifest;
//! `fdamp stage NAME --shard K/N`: one part of a sweep stage into `results/.parts-NAME/`;
//! `fdamp merge NAME`: the parts into the stage's tables and manifest.
//!
//! Each stage module exposes `run(&Plan, out_dir) -> Outcome`, and each sweep stage `sweep`
//! (rows of a range of cases) and `finish` (the tables from the rows of all cases, `run` being
//! the two in a row: see `shards.rs`); this module does the bookkeeping around them:
//! fingerprint, atomic commit, manifest, one-line summary.

mod analysis;
mod frequency_response;
mod motions;
mod report;
mod shards;
mod spectra;
mod tables_out;
mod validation;

use anyhow::{Context, bail};
use clap::Args;
use pipeline::shard::{PartCommit, PartManifest, PartState, Shard, part_state, ready_parts};
use pipeline::status::StageState;
use pipeline::{Manifest, Plan, Stage, StageCommit};
use shards::{Rows, Slice};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Run one stage, whatever its state (its upstream stages must have results).
///
/// With `--shard K/N` (sweep stages: frequency_response, spectra, analysis) only the K-th of N
/// parts of the stage's case list runs, into results/.parts-NAME/K-of-N/; the parts are split
/// by an estimated cost per case so that they take about equally long. `fdamp merge NAME`
/// then writes the stage's tables, the same bytes as an unsharded run.
#[derive(Args, Debug)]
pub struct StageArgs {
    /// Stage: motions, validation, frequency_response, spectra, analysis, report.
    #[arg(value_parser = parse_stage)]
    name: Stage,
    /// Run only part K of N (1 <= K <= N), e.g. `--shard $SLURM_ARRAY_TASK_ID/8`.
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// With --shard: do nothing if the part is already there, complete and current (so a
    /// re-submitted job array re-runs only the parts that are missing, failed or stale).
    #[arg(long, requires = "shard")]
    only_missing: bool,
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

/// Merge the N parts of a sharded sweep stage into its tables and manifest.
///
/// Checks that every part K/N is there, complete and computed from the stage's current
/// fingerprint (parameters, inputs, upstream results, code); if not, it names the parts to
/// re-run and writes nothing. The merged tables are byte-identical to an unsharded run.
#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Stage: frequency_response, spectra or analysis.
    #[arg(value_parser = parse_stage)]
    name: Stage,
    /// The number of parts N (default: the one split found under results/.parts-NAME/).
    #[arg(long, value_name = "N")]
    shards: Option<usize>,
    /// The study's configuration.
    #[arg(long, default_value = "pipeline.toml")]
    config: PathBuf,
    /// Where stage outputs go (one directory per stage).
    #[arg(long, default_value = "results")]
    results: PathBuf,
    /// The fdamp workspace (as for `fdamp stage`).
    #[arg(long)]
    workspace: Option<PathBuf>,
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

/// The rows of a sweep stage over `shard`'s cases (all when `None`).
fn sweep_rows(
    stage: Stage,
    plan: &Plan,
    results: &Path,
    shard: Option<Shard>,
) -> anyhow::Result<(Rows, Slice)> {
    match stage {
        Stage::FrequencyResponse => frequency_response::sweep(plan, shard),
        Stage::Spectra => spectra::sweep(plan, results, shard),
        Stage::Analysis => analysis::sweep(plan, results, shard),
        other => {
            shards::require_shardable(other)?;
            unreachable!("every shardable stage has a sweep")
        }
    }
}

/// A sweep stage's tables from the rows of all its cases.
fn finish(stage: Stage, plan: &Plan, results: &Path, rows: Rows, out: &Path) -> anyhow::Result<Outcome> {
    match stage {
        Stage::FrequencyResponse => frequency_response::finish(plan, rows, out),
        Stage::Spectra => spectra::finish(plan, results, rows, out),
        Stage::Analysis => analysis::finish(plan, results, rows, out),
        other => {
            shards::require_shardable(other)?;
            unreachable!("every shardable stage has a finish")
        }
    }
}

/// The plan, provenance and current state of `stage`, its upstream stages there.
fn prepare(
    config: &Path,
    results: &Path,
    workspace: Option<&Path>,
    stage: Stage,
) -> anyhow::Result<(Plan, crate::provenance::Provenance, StageState)> {
    let plan = pipeline::load_plan(config)?;
    let prov = crate::provenance::establish(workspace, config, &[stage])?;
    let state = StageState::current(&plan, results, stage, &prov.code)
        .with_context(|| format!("stage {stage}: reading its inputs"))?;
    if let Some(e) = &state.missing_upstream {
        bail!("stage {stage}: {e}");
    }
    Ok((plan, prov, state))
}

pub fn run(args: &StageArgs) -> anyhow::Result<ExitCode> {
    if let Some(shard) = args.shard {
        return run_part(args, shard);
    }
    let stage = args.name;
    let (plan, prov, state) = prepare(&args.config, &args.results, args.workspace.as_deref(), stage)?;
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
    commit_stage(stage, state, &prov, started_utc, t0, commit, outcome)
}

/// Write the manifest of a stage run (or merge) begun at `t0`, and say what it wrote.
fn commit_stage(
    stage: Stage,
    state: StageState,
    prov: &crate::provenance::Provenance,
    started_utc: String,
    t0: Instant,
    commit: StageCommit,
    outcome: Outcome,
) -> anyhow::Result<ExitCode> {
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

/// The host name for a part's manifest (`HOSTNAME`, else `/etc/hostname`).
fn host() -> String {
    std::env::var("HOSTNAME")
        .ok()
        .or_else(|| std::fs::read_to_string("/etc/hostname").ok())
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "unknown".into())
}

/// `fdamp stage NAME --shard K/N`.
fn run_part(args: &StageArgs, shard: Shard) -> anyhow::Result<ExitCode> {
    let stage = args.name;
    shards::require_shardable(stage)?;
    let (plan, prov, state) = prepare(&args.config, &args.results, args.workspace.as_deref(), stage)?;
    if args.only_missing
        && let PartState::Ready(m) = part_state(&args.results, stage, shard, &state.fingerprint)
    {
        eprintln!(
            "{stage}: part {shard} is there and current (cases {}..{}): nothing to do (--only-missing)",
            m.case_start, m.case_end
        );
        return Ok(ExitCode::SUCCESS);
    }
    let started_utc = pipeline::time::now_utc();
    let t0 = Instant::now();
    let commit = PartCommit::begin(&args.results, stage, shard)
        .with_context(|| format!("stage {stage}: preparing part {shard} under {}", args.results.display()))?;
    let (rows, slice) = sweep_rows(stage, &plan, &args.results, Some(shard))
        .with_context(|| format!("stage {stage}, part {shard}"))?;
    shards::write_part(commit.dir(), &rows)
        .with_context(|| format!("stage {stage}: writing part {shard}"))?;
    if std::env::var(ABORT_HOOK).is_ok_and(|s| s == stage.name()) {
        eprintln!("{ABORT_HOOK}={stage}: aborting before the commit of part {shard}");
        std::process::abort();
    }
    let m = PartManifest {
        stage: stage.name().into(),
        fingerprint: state.fingerprint,
        shard,
        case_start: slice.range.start,
        case_end: slice.range.end,
        cases_total: slice.total,
        estimated_cost: slice.cost,
        estimated_cost_total: slice.cost_total,
        rows: rows.rows.rows(),
        failures: rows.failures.rows(),
        outputs: vec![],
        sweep_wall_s: rows.wall_s,
        wall_s: t0.elapsed().as_secs_f64(),
        started_utc,
        host: host(),
        fdamp_version: env!("CARGO_PKG_VERSION").into(),
        git_revision: prov.git.to_string(),
    };
    let m = commit.commit(m).with_context(|| format!("stage {stage}: writing part {shard}"))?;
    eprintln!(
        "{stage}: part {shard}: cases {}..{} of {} ({:.1} % of the estimated cost), {} failures, in {:.2} s",
        m.case_start,
        m.case_end,
        m.cases_total,
        100.0 * m.estimated_cost / m.estimated_cost_total.max(1e-300),
        m.failures,
        m.wall_s
    );
    Ok(ExitCode::SUCCESS)
}

/// `fdamp merge NAME`.
pub fn merge(args: &MergeArgs) -> anyhow::Result<ExitCode> {
    let stage = args.name;
    shards::require_shardable(stage)?;
    let (plan, prov, state) = prepare(&args.config, &args.results, args.workspace.as_deref(), stage)?;
    let parts = ready_parts(&args.results, stage, args.shards, &state.fingerprint)?;
    let started_utc = pipeline::time::now_utc();
    let t0 = Instant::now();
    let rows = shards::read_parts(&args.results, stage, &parts)?;
    let commit = StageCommit::begin(&args.results, stage)
        .with_context(|| format!("stage {stage}: preparing {}", args.results.display()))?;
    let outcome =
        finish(stage, &plan, &args.results, rows, commit.dir()).with_context(|| format!("stage {stage}"))?;
    eprintln!("{stage}: merged {} parts", parts.len());
    commit_stage(stage, state, &prov, started_utc, t0, commit, outcome)
}
