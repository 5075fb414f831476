//! Stage `validation`: the paper's validation case (Figs 3–4) for each model, as time histories
//! (`histories.parquet`) and per-model peaks (`summary.parquet`).

use super::Outcome;
use super::tables_out::{f64s, failure_notes, i64s, strs, write_failures};
use anyhow::Result;
use pipeline::Plan;
use serde_json::json;
use std::path::Path;
use tables::{Column, Table, write_parquet};

pub fn run(plan: &Plan, out: &Path) -> Result<Outcome> {
    let report = sweep::studies::validation(&plan.validation, &plan.physics, &crate::progress::draw);
    let mut h = [(); 7].map(|_| Vec::new());
    let mut model = Vec::new();
    for (_, r) in &report.rows {
        for o in &r.points {
            model.push(r.model.as_str().to_string());
            for (col, v) in
                h.iter_mut().zip([o.t, o.disp, o.vel, o.damper_force, o.slip, o.slip_vel, o.dissipated])
            {
                col.push(v);
            }
        }
    }
    let [t, u, v, f, s, sv, e] = h;
    let hist = Table::new()
        .with("model", Column::Str(model))?
        .with("t_s", Column::F64(t))?
        .with("disp_m", Column::F64(u))?
        .with("vel_mps", Column::F64(v))?
        .with("damper_force_n", Column::F64(f))?
        .with("slip_disp_m", Column::F64(s))?
        .with("slip_vel_mps", Column::F64(sv))?
        .with("dissipated_energy_j", Column::F64(e))?;
    write_parquet(&hist, &out.join("histories.parquet"))?;
    let rows = &report.rows;
    let summary = Table::new()
        .with("model", strs(rows, |r| r.model.as_str().into()))?
        .with("integrator", strs(rows, |r| r.integrator.name().into()))?
        .with("peak_disp_m", f64s(rows, |r| r.peaks.peak_disp))?
        .with("peak_time_s", f64s(rows, |r| r.peaks.peak_time))?
        .with("max_damper_force_n", f64s(rows, |r| r.peaks.max_damper_force))?
        .with("accumulated_slip_m", f64s(rows, |r| r.peaks.accumulated_slip))?
        .with("dissipated_energy_j", f64s(rows, |r| r.stats.energy.damper))?
        .with("input_energy_j", f64s(rows, |r| r.stats.energy.input))?
        .with("energy_residual", f64s(rows, |r| r.stats.energy.relative_residual()))?
        .with("steps", i64s(rows, |r| r.stats.work.steps as i64))?
        .with("rhs_evals", i64s(rows, |r| r.stats.work.rhs_evals as i64))?;
    write_parquet(&summary, &out.join("summary.parquet"))?;
    write_failures(out, &report.failures)?;
    eprintln!("{}", report.summary_line("validation"));
    let peaks: serde_json::Map<String, serde_json::Value> =
        rows.iter().map(|(_, r)| (r.model.as_str().to_string(), json!(r.peaks.peak_disp))).collect();
    Ok(Outcome {
        synthetic: false,
        notes: failure_notes("validation", &report.failures),
        summary: json!({ "cases": report.cases, "failures": report.failures.len(), "wall_s": report.wall_s,
                         "peak_disp_m": peaks }),
    })
}
