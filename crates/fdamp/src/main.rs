//! `fdamp`: the command-line face of the workspace. Runs one pipeline stage, one simulation, or
//! inspects AT2 files. `cargo xtask` orchestrates the stages on top of `fdamp stage`.

mod at2;
mod frame;
mod progress;
mod provenance;
mod simulate;
mod stages;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// mimalloc rather than glibc's malloc: a building run's pattern tables (thousands of small
/// blocks) cost glibc a page fault for most fresh pages, a tenth of a 10-storey run
/// (`docs/performance.md`); the stages' allocations gain too.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Friction dampers on a linear SDOF frame: the Patankar & Shrikhande study, reproduced.
///
/// Start with `cargo xtask reproduce` to rebuild every table and figure; use the subcommands
/// below for single stages, single runs and record inspection.
#[derive(Parser, Debug)]
#[command(name = "fdamp", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Inspect PEER AT2 ground-motion files.
    At2 {
        #[command(subcommand)]
        command: At2Command,
    },
    /// Run one pipeline stage (unconditionally; `cargo xtask stage` skips fresh ones).
    Stage(stages::StageArgs),
    /// Merge the parts of a sharded sweep stage (`fdamp stage NAME --shard K/N`) into its tables.
    Merge(stages::MergeArgs),
    /// Run one simulation and print its peaks, energy residual and work counters.
    Simulate(Box<simulate::SimulateArgs>),
    /// Run one N-storey shear building with a damper per storey.
    Frame(Box<frame::FrameArgs>),
}

#[derive(Subcommand, Debug)]
enum At2Command {
    /// Header fields, npts, dt_s, duration_s, pga_g (unscaled), the time of the peak, and whether
    /// fdamp generated the record (synthetic).
    Info {
        /// AT2 files (any number; a bad one is reported and the others still are).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// One JSON object per line instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Write N synthetic records (the four stand-in presets in turn, each with its own seed),
    /// for a record-suite study: `[motions] dir = "DIR"`, `records = "*.AT2"`. Their first line
    /// says SYNTHETIC, and a study that reads them marks them so in every table (`synthetic`),
    /// manifest and the report.
    Synth {
        /// How many records.
        #[arg(long, default_value_t = 100)]
        count: usize,
        /// Where to write them (created).
        #[arg(long)]
        out: PathBuf,
        /// Seed of the first record (the others follow).
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::At2 { command: At2Command::Info { files, json } } => at2::info(&files, json),
        Command::At2 { command: At2Command::Synth { count, out, seed } } => at2::synth(count, &out, seed),
        Command::Stage(args) => stages::run(&args),
        Command::Merge(args) => stages::merge(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Frame(args) => frame::run(&args),
    };
    match result {
        Ok(code) => code,
        // the reader of stdout has gone (`fdamp frame --json | head -c 100`): it has what it
        // wanted, nothing is left to say
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// Whether `e` is, or was caused by, writing to a pipe whose reader has closed it.
fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}
