//! `cargo xtask`: the project's automation. Cheap to build (no polars, no numerics in its own
//! graph beyond the small `pipeline` crate): it decides which stages are stale and shells out to
//! the release-built `fdamp` binary to run them.
//!
//! - `reproduce [--force]`: every stale stage, in dependency order, saying why each ran.
//! - `stage NAME [--force]`: one stage, after any stale stage it depends on.
//! - `status`: each stage fresh or dirty, with the reason.
//! - `archive [--verify FILE]`: pack results with a top-level manifest; verify an archive.
//! - `bench`: the performance figures, as a table.

mod archive;
mod orchestrate;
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
