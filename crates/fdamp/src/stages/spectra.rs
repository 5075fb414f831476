//! Stage `spectra`: normalised displacement spectra for each record, model, γ², τ and period
//! (`spectra.parquet`), from the scaled records of stage `motions`.

use super::Outcome;
use super::tables_out::{bools, f64s, failure_notes, i64s, strs, write_failures};
use anyhow::{Context, Result};
use pipeline::{Plan, Stage};
use report::schema::{self, motions_records, motions_summary, spectra};
use serde_json::json;
use solvers::spectrum::PeakReading;
use std::path::Path;
use sweep::spectra::RecordInput;
use tables::{Table, read_parquet, write_parquet};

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
    let recs = read_records(results).context("reading the output of stage motions")?;
    let inputs = recs.inputs();
    let report = sweep::spectra::spectra(&plan.spectra, &plan.physics, &inputs, &crate::progress::draw);
    let rows = &report.rows;
    let t = Table::new()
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
    write_parquet(&t, &out.join(spectra::FILE))?;
    write_failures(out, &report.failures)?;
    eprintln!("{}", report.summary_line("spectra"));
    let synthetic = recs.synthetic.iter().any(|&s| s);
    let mut notes = failure_notes("spectra", &report.failures);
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
        summary: json!({ "cases": report.cases, "failures": report.failures.len(), "wall_s": report.wall_s,
                         "cases_per_s": report.cases as f64 / report.wall_s.max(1e-9),
                         "records": recs.names, "input": "linear between samples; bare spectrum sub-stepped to <= max_step_fraction x period; exact integrators on a grid of a quarter of the shortest period (results independent of it)",
                         "peak_reading": peak }),
    })
}
