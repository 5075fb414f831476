//! `cargo xtask`: the project's automation. Cheap to build (no polars, no numerics in its own
//! graph beyond the small `pipeline` crate): it decides which stages are stale and shells out to
//! the release-built `fdamp` binary to run them.
//!
//! - `reproduce [--force]`: every stale stage, in dependency order, saying why each ran.
//! - `stage NAME [--force]`: one stage, after any stale stage it depends on.
//! - `status`: each stage fresh or dirty, with the reason.
//! - `archive [--verify FILE]`: pack results with a top-level manifest; verify an archive.
//! - `bench`: the performance figures, as a table.
//! - `merge NAME [--only-missing]`: merge a sharded stage's parts (running missing ones here).
//! - `slurm --stages … --shards N [--submit] | --status`: the sharded stages as Slurm jobs.

mod archive;
mod orchestrate;
mod slurm;
mod tidy;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Reproduce the study: `cargo xtask reproduce` rebuilds every table and figure that is out of
/// date, from the records in `pipeline.toml`'s `[motions]` (or a synthetic set when they are
/// absent, marked as such everywhere).
#[derive(Parser, Debug)]
#[command(name = "cargo xtask", about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// The study's configuration.
    #[arg(long, global = true, default_value = "pipeline.toml")]
    config: PathBuf,
    /// Where stage outputs go.
    #[arg(long, global = true, default_value = "results")]
    results: PathBuf,
    /// The fdamp workspace (default: the one `cargo` runs in, else the nearest above the
    /// current directory).
    #[arg(long, global = true)]
    workspace: Option<PathBuf>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run every stale stage in dependency order.
    Reproduce {
        /// Run every stage, fresh or not.
        #[arg(long)]
        force: bool,
    },
    /// Run one stage, after any stale stage it depends on.
    Stage {
        /// motions, validation, frequency_response, spectra, analysis or report.
        name: String,
        /// Run it even if fresh.
        #[arg(long)]
        force: bool,
    },
    /// Say which stages are fresh and why the others are dirty.
    Status,
    /// Pack the current results into results/archive/<date>-<hash>.tar.gz and verify it.
    Archive {
        /// Instead, re-check the hashes of an existing archive.
        #[arg(long)]
        verify: Option<PathBuf>,
    },
    /// Merge the N parts of a sharded sweep stage into its tables (with the release fdamp).
    Merge {
        /// frequency_response, spectra or analysis.
        name: String,
        /// N (default: the one split under results/.parts-NAME/).
        #[arg(long, value_name = "N")]
        shards: Option<usize>,
        /// First run the parts that are missing, failed or stale, here, one after another
        /// (needs --shards N when no part exists yet).
        #[arg(long)]
        only_missing: bool,
    },
    /// Write (and with --submit, submit) Slurm jobs that run sweep stages in N parts: a job
    /// array per stage (task K runs part K/N), a merge job after it (afterok), then the stages
    /// downstream. The jobs run the release fdamp by absolute path on the results directory,
    /// which must be on a filesystem the compute nodes share. With --status: which parts exist.
    ///
    /// Example: cargo xtask slurm --stages spectra --shards 8 --partition short --time 00:30:00 --submit
    #[command(verbatim_doc_comment)]
    Slurm {
        /// Stages to split, comma-separated: frequency_response, spectra, analysis.
        #[arg(long, value_delimiter = ',', value_parser = parse_stage, required_unless_present = "status")]
        stages: Vec<pipeline::Stage>,
        /// The number of parts N of each (one array task each).
        #[arg(long, value_name = "N", required_unless_present = "status")]
        shards: Option<usize>,
        /// `#SBATCH --partition` of every job (default: the cluster's).
        #[arg(long, value_name = "P")]
        partition: Option<String>,
        /// `#SBATCH --time` of every job, HH:MM:SS (default: the partition's).
        #[arg(long, value_name = "HH:MM:SS", value_parser = slurm::parse_time)]
        time: Option<String>,
        /// `#SBATCH --cpus-per-task` of every job; each task runs that many threads
        /// (default: Slurm's, and a task uses the CPUs it can see).
        #[arg(long, value_name = "C")]
        cpus_per_task: Option<usize>,
        /// Another `#SBATCH` line for every job, verbatim (repeatable): --sbatch-arg=--account=x
        #[arg(long = "sbatch-arg", value_name = "ARG", allow_hyphen_values = true)]
        sbatch_args: Vec<String>,
        /// Array tasks only for the parts that are missing, failed or stale (of the first
        /// stage; every task skips a part that is already there in any case).
        #[arg(long)]
        only_missing: bool,
        /// Where the scripts go (default: <results>/.slurm/).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// The fdamp binary the jobs run (default: the release build, built now).
        #[arg(long, value_name = "PATH")]
        fdamp: Option<PathBuf>,
        /// Submit the jobs with sbatch and print their ids.
        #[arg(long, conflicts_with = "status")]
        submit: bool,
        /// Stop the chain after the last merge: no jobs for the stages downstream (analysis,
        /// report); run them later with `cargo xtask reproduce`.
        #[arg(long)]
        no_downstream: bool,
        /// Instead: the parts of each sweep stage (or of --stages) and their state.
        #[arg(long)]
        status: bool,
    },
    /// Run the benchmarks and print the performance figures: the kernels (divan), then every
    /// stage on the full grids of the config, timed, into a scratch results directory.
    Bench {
        /// Only the kernel benchmarks.
        #[arg(long, conflicts_with = "grids_only")]
        kernels_only: bool,
        /// Only the full-grid stage timings.
        #[arg(long)]
        grids_only: bool,
    },
}

fn parse_stage(s: &str) -> Result<pipeline::Stage, String> {
    s.parse()
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let ctx = match orchestrate::Context::new(cli.config, cli.results, cli.workspace.as_deref()) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e:#}");
            return ExitCode::FAILURE;
        }
    };
    let result = match cli.command {
        Command::Reproduce { force } => ctx.reproduce(force),
        Command::Stage { name, force } => ctx.stage(&name, force),
        Command::Status => ctx.status(),
        Command::Archive { verify: None } => archive::create_archive(&ctx),
        Command::Archive { verify: Some(f) } => archive::verify(&f),
        Command::Merge { name, shards, only_missing } => name
            .parse()
            .map_err(anyhow::Error::msg)
            .and_then(|stage| slurm::merge(&ctx, stage, shards, only_missing)),
        Command::Slurm { status: true, stages, .. } => slurm::status(&ctx, &stages),
        Command::Slurm {
            stages,
            shards,
            partition,
            time,
            cpus_per_task,
            sbatch_args,
            only_missing,
            out,
            fdamp,
            submit,
            no_downstream,
            status: false,
        } => slurm::slurm(
            &ctx,
            &slurm::SlurmOptions {
                stages,
                shards: shards.unwrap_or(1),
                partition,
                time,
                cpus_per_task,
                sbatch_args,
                only_missing,
                out: out.unwrap_or_else(|| ctx.results.join(".slurm")),
                fdamp,
                submit,
                no_downstream,
            },
        ),
        Command::Bench { kernels_only, grids_only } => orchestrate::bench(&ctx, !grids_only, !kernels_only),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
