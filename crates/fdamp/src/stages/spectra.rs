//! Stage `spectra`: normalised displacement spectra for each record, model, γ², τ and period
//! (`spectra.parquet`), from the scaled records of stage `motions`.

use super::Outcome;
use super::tables_out::{bools, f64s, failure_notes, i64s, strs, write_failures};
use anyhow::{Context, Result};
use pipeline::{Plan, Stage};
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

pub fn read_records(results: &Path) -> Result<Records> {
    let dir = results.join(Stage::Motions.name());
    let summary = read_parquet(&dir.join("summary.parquet"), Some(&["record", "dt_s", "synthetic"]))?;
    let series = read_parquet(&dir.join("records.parquet"), None)?;
    let names = summary.strs("record")?.to_vec();
    let (rec, acc) = (series.strs("record")?, series.f64s("accel_mps2")?);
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
        synthetic: summary.bools("synthetic")?.to_vec(),
        dt_s: summary.f64s("dt_s")?.to_vec(),
        accel,
    })
}

pub fn run(plan: &Plan, results: &Path, out: &Path) -> Result<Outcome> {
    let recs = read_records(results).context("reading the output of stage motions")?;
    let inputs: Vec<RecordInput<'_>> = (0..recs.names.len())
        .map(|i| RecordInput {
            name: recs.names[i].clone(),
            synthetic: recs.synthetic[i],
            dt_s: recs.dt_s[i],
            accel_mps2: &recs.accel[i],
        })
        .collect();
    let report = sweep::spectra::spectra(&plan.spectra, &plan.physics, &inputs, &crate::progress::draw);
    let rows = &report.rows;
    let t = Table::new()
        .with("record", strs(rows, |r| recs.names[r.record].clone()))?
        .with("synthetic", bools(rows, |r| recs.synthetic[r.record]))?
        .with("model", strs(rows, |r| r.model.as_str().into()))?
        .with("integrator", strs(rows, |r| r.integrator.name().into()))?
        .with("gamma2", f64s(rows, |r| r.gamma2))?
        .with("tau", f64s(rows, |r| r.tau))?
        .with("period_s", f64s(rows, |r| r.period_s))?
        .with("peak_disp_m", f64s(rows, |r| r.peak_disp_m))?
        .with("peak_time_s", f64s(rows, |r| r.peak_time_s))?
        .with("bare_peak_disp_m", f64s(rows, |r| r.bare_peak_disp_m))?
        .with("normalized", f64s(rows, |r| r.normalized))?
        .with("slip_count", i64s(rows, |r| r.slip_count as i64))?
        .with("max_damper_force_n", f64s(rows, |r| r.max_damper_force_n))?
        .with("dissipated_energy_j", f64s(rows, |r| r.dissipated_energy_j))?
        .with("energy_residual", f64s(rows, |r| r.energy_residual))?
        .with("bare_peak_vel_mps", f64s(rows, |r| r.bare_peak_vel_mps))?
        .with("pi_alpha", f64s(rows, |r| r.pi_alpha))?;
    write_parquet(&t, &out.join("spectra.parquet"))?;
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
