//! A sweep stage in two steps, so that it can run whole or in parts: the *sweep* over a range
//! of its case list gives [`Rows`] (a table with the stage's columns and `case_index`, and its
//! failures), and *finish* turns the rows of the whole list into the stage's tables. The
//! unsharded stage is sweep(all) → finish; `--shard K/N` writes sweep(part K) to
//! `results/.parts-<stage>/K-of-N/`; `merge` reads the N parts, concatenates them in case order
//! and calls the same finish — so the tables are the same bytes either way.

use anyhow::{Context, Result, bail};
use pipeline::Stage;
use pipeline::shard::{PartManifest, Shard, part_dir};
use std::ops::Range;
use std::path::Path;
use tables::{Table, read_parquet, write_parquet};

/// The column every part's rows carry: the row's case in the stage's full case list.
pub const CASE_INDEX: &str = "case_index";
/// The rows file of a part.
pub const ROWS_FILE: &str = "rows.parquet";
/// The failures file of a part (the stage's `failures.parquet` columns).
pub const FAILURES_FILE: &str = "failures.parquet";

/// The sweep's results over some cases.
pub struct Rows {
    /// The stage's columns and [`CASE_INDEX`], in case order.
    pub rows: Table,
    /// `failures.parquet`'s columns, in case order.
    pub failures: Table,
    /// Wall time of the sweep (the sum over parts, after a merge), s.
    pub wall_s: f64,
}

/// Which cases a sweep ran, out of how many, at what estimated cost.
pub struct Slice {
    /// The cases.
    pub range: Range<usize>,
    /// Cases in the full list.
    pub total: usize,
    /// Estimated cost of `range`.
    pub cost: f64,
    /// Estimated cost of the full list.
    pub cost_total: f64,
}

impl Slice {
    /// The cases of `shard` (all when `None`) of a list with these estimated `costs`, split
    /// with boundaries at multiples of `align`.
    pub fn select(costs: &[f64], shard: Option<Shard>, align: usize) -> Self {
        let range = shard.map_or(0..costs.len(), |s| s.range(costs, align));
        Self {
            cost: costs[range.clone()].iter().sum(),
            cost_total: costs.iter().sum(),
            total: costs.len(),
            range,
        }
    }
}

/// An error unless `stage` is one of the sweeps (`pipeline::shard::SHARDABLE`).
pub fn require_shardable(stage: Stage) -> Result<()> {
    if !pipeline::shard::SHARDABLE.contains(&stage) {
        let names: Vec<&str> = pipeline::shard::SHARDABLE.iter().map(|s| s.name()).collect();
        bail!(
            "stage {stage} is not split into parts (only the sweeps are: {}); it takes seconds whole: run \
             `fdamp stage {stage}`",
            names.join(", ")
        );
    }
    Ok(())
}

/// Write a part's rows and failures into `dir` (a part's staging directory).
pub fn write_part(dir: &Path, rows: &Rows) -> Result<()> {
    write_parquet(&rows.rows, &dir.join(ROWS_FILE))?;
    write_parquet(&rows.failures, &dir.join(FAILURES_FILE))?;
    Ok(())
}

/// The rows of every part, concatenated in case order (the parts checked by
/// `pipeline::shard::ready_parts`); the wall time is the sum of the parts' sweeps.
pub fn read_parts(results: &Path, stage: Stage, parts: &[PartManifest]) -> Result<Rows> {
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    for p in parts {
        let dir = part_dir(results, stage, p.shard);
        let read = |f: &str| {
            read_parquet(&dir.join(f), None).with_context(|| format!("stage {stage}: part {}", p.shard))
        };
        rows.push(read(ROWS_FILE)?);
        failures.push(read(FAILURES_FILE)?);
    }
    let rows = Table::concat(&rows).with_context(|| format!("stage {stage}: joining the parts' rows"))?;
    let failures =
        Table::concat(&failures).with_context(|| format!("stage {stage}: joining the parts' failures"))?;
    let indices = rows.i64s(CASE_INDEX)?;
    if indices.windows(2).any(|w| w[0] >= w[1]) {
        bail!("stage {stage}: the parts' rows are not in case order: re-run the parts (they are damaged)");
    }
    Ok(Rows { rows, failures, wall_s: parts.iter().map(|p| p.sweep_wall_s).sum() })
}
