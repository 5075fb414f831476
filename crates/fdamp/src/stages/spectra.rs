//! Stage `spectra`: normalised displacement spectra for each record, model, γ², τ and period
//! (`spectra.parquet`), from the scaled records of stage `motions`.

use super::Outcome;
use super::shards::{CASE_INDEX, Rows, Slice};
use super::tables_out::{bools, f64s, failure_notes, failures_table, i64s, strs, write_failures};
use anyhow::{Context, Result};
use pipeline::shard::Shard;
use pipeline::{Plan, Stage};
use report::schema::{self, motions_records, motions_summary, spectra};
use serde_json::json;
use solvers::spectrum::PeakReading;
use std::path::Path;
use sweep::spectra::RecordInput;
use tables::{Column, Table, read_parquet, write_parquet};

/// Scaled records as written by stage `motions`.
pub struct Records {
    pub names: Vec<String>,
    pub synthetic: Vec<bool>,
    pub dt_s: Vec<f64>,
    pub accel: Vec<Vec<f64>>,
}

impl Records {
    /// The records as the sweeps take them (borrowing the samples).
    pub fn inputs(&self) -> Vec<RecordInput<'_>> {
        (0..self.names.len())
            .map(|i| RecordInput {
                name: self.names[i].clone(),
                synthetic: self.synthetic[i],
                dt_s: self.dt_s[i],
                accel_mps2: &self.accel[i],
            })
            .collect()
    }
}

pub fn read_records(results: &Path) -> Result<Records> {
    let dir = results.join(Stage::Motions.name());
    let summary = read_parquet(
        &dir.join(motions_summary::FILE),
        Some(&[motions_summary::RECORD, motions_summary::DT_S, motions_summary::SYNTHETIC]),
    )?;
    let series = read_parquet(&dir.join(motions_records::FILE), None)?;
    let names = summary.strs(schema::motions_summary::RECORD)?.to_vec();
    let (rec, acc) = (series.strs(motions_records::RECORD)?, series.f64s(motions_records::ACCEL_MPS2)?);
    let mut accel = vec![Vec::new(); names.len()];
    for (r, a) in rec.iter().zip(acc) {
        let i = names
            .iter()
            .position(|n| n == r)
            .with_context(|| format!("records.parquet: unknown record {r}"))?;
        accel[i].push(*a);
    }
    Ok(Records {
        names,
        synthetic: summary.bools(schema::motions_summary::SYNTHETIC)?.to_vec(),
        dt_s: summary.f64s(schema::motions_summary::DT_S)?.to_vec(),
        accel,
    })
}

/// E_D/E_I: the share of the input the slider took (0 where no energy came in).
fn dissipation_ratio(r: &sweep::spectra::SpectrumRow) -> f64 {
    if r.input_energy_j > 0.0 { r.dissipated_energy_j / r.input_energy_j } else { 0.0 }
}

pub fn run(plan: &Plan, results: &Path, out: &Path) -> Result<Outcome> {
    finish(plan, results, sweep(plan, results, None)?.0, out)
}

/// The spectra of `shard`'s cases (all when `None`): `spectra.parquet`'s columns and
/// `case_index`. Parts start at a multiple of the kernel's lane count, so cases are grouped as
/// in the whole sweep.
pub fn sweep(plan: &Plan, results: &Path, shard: Option<Shard>) -> Result<(Rows, Slice)> {
    let recs = read_records(results).context("reading the output of stage motions")?;
    let inputs = recs.inputs();
    let costs = sweep::spectra::spectra_costs(&plan.spectra, &inputs);
    let slice = Slice::select(&costs, shard, sweep::spectra::LANES);
    let report = sweep::spectra::spectra_part(
        &plan.spectra,
        &plan.physics,
        &inputs,
        slice.range.clone(),
        &crate::progress::draw,
    );
    eprintln!("{}", report.summary_line("spectra"));
    let rows = &report.rows;
    let t = Table::new()
        .with(CASE_INDEX, Column::I64(rows.iter().map(|(i, _)| *i as i64).collect()))?
        .with(schema::spectra::RECORD, strs(rows, |r| recs.names[r.record].clone()))?
        .with(schema::spectra::SYNTHETIC, bools(rows, |r| recs.synthetic[r.record]))?
        .with(schema::spectra::MODEL, strs(rows, |r| r.model.as_str().into()))?
        .with(schema::spectra::INTEGRATOR, strs(rows, |r| r.integrator.name().into()))?
        .with(schema::spectra::GAMMA2, f64s(rows, |r| r.gamma2))?
        .with(schema::spectra::TAU, f64s(rows, |r| r.tau))?
        .with(schema::spectra::PERIOD_S, f64s(rows, |r| r.period_s))?
        .with(schema::spectra::PEAK_DISP_M, f64s(rows, |r| r.peak_disp_m))?
        .with(schema::spectra::PEAK_TIME_S, f64s(rows, |r| r.peak_time_s))?
        .with(schema::spectra::BARE_PEAK_DISP_M, f64s(rows, |r| r.bare_peak_disp_m))?
        .with(schema::spectra::NORMALIZED, f64s(rows, |r| r.normalized))?
        .with(schema::spectra::SLIP_COUNT, i64s(rows, |r| r.slip_count as i64))?
        .with(schema::spectra::MAX_DAMPER_FORCE_N, f64s(rows, |r| r.max_damper_force_n))?
        .with(schema::spectra::DISSIPATED_ENERGY_J, f64s(rows, |r| r.dissipated_energy_j))?
        .with(schema::spectra::ENERGY_RESIDUAL, f64s(rows, |r| r.energy_residual))?
        .with(schema::spectra::BARE_PEAK_VEL_MPS, f64s(rows, |r| r.bare_peak_vel_mps))?
        .with(schema::spectra::PI_ALPHA, f64s(rows, |r| r.pi_alpha))?
        .with(schema::spectra::INPUT_ENERGY_J, f64s(rows, |r| r.input_energy_j))?
        .with(schema::spectra::DISSIPATION_RATIO, f64s(rows, dissipation_ratio))?;
    let failures = failures_table(&report.failures)?;
    Ok((Rows { rows: t, failures, wall_s: report.wall_s }, slice))
}

/// `spectra.parquet` and `failures.parquet` from the rows of every case, and the manifest's
/// notes and summary.
pub fn finish(plan: &Plan, results: &Path, rows: Rows, out: &Path) -> Result<Outcome> {
    let names = read_parquet(
        &results.join(Stage::Motions.name()).join(motions_summary::FILE),
        Some(&[motions_summary::RECORD, motions_summary::SYNTHETIC]),
    )
    .context("reading the output of stage motions")?;
    let cases = rows.rows.rows() + rows.failures.rows();
    write_parquet(&rows.rows.without(CASE_INDEX), &out.join(spectra::FILE))?;
    write_failures(out, &rows.failures)?;
    let synthetic = names.bools(motions_summary::SYNTHETIC)?.iter().any(|&s| s);
    let mut notes = failure_notes("spectra", &rows.failures)?;
    if synthetic {
        notes.push("computed from SYNTHETIC records (no listed PEER record was present)".into());
    }
    let peak = match plan.spectra.peak {
        PeakReading::Continuous => "continuous maximum inside steps",
        PeakReading::Samples => "largest value at grid instants",
    };
    Ok(Outcome {
        synthetic,
        notes,
        summary: json!({ "cases": cases, "failures": rows.failures.rows(), "wall_s": rows.wall_s,
                         "cases_per_s": cases as f64 / rows.wall_s.max(1e-9),
                         "records": names.strs(motions_summary::RECORD)?, "input": "linear between samples; bare spectrum sub-stepped to <= max_step_fraction x period; exact integrators on a grid of a quarter of the shortest period (results independent of it)",
                         "peak_reading": peak }),
    })
}
