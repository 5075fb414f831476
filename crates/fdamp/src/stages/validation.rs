//! Stage `validation`: the paper's validation case (Figs 3–4) for each model, as time histories
//! (`histories.parquet`), the energy account over each run (`energy.parquet`) and per-model
//! peaks (`summary.parquet`).

use super::Outcome;
use super::tables_out::{f64s, failure_notes, failures_table, i64s, strs, write_failures};
use anyhow::Result;
use pipeline::Plan;
use report::schema::{self, validation_energy, validation_histories, validation_summary};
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
        .with(schema::validation_histories::MODEL, Column::Str(model))?
        .with(schema::validation_histories::T_S, Column::F64(t))?
        .with(schema::validation_histories::DISP_M, Column::F64(u))?
        .with(schema::validation_histories::VEL_MPS, Column::F64(v))?
        .with(schema::validation_histories::DAMPER_FORCE_N, Column::F64(f))?
        .with(schema::validation_histories::SLIP_DISP_M, Column::F64(s))?
        .with(schema::validation_histories::SLIP_VEL_MPS, Column::F64(sv))?
        .with(schema::validation_histories::DISSIPATED_ENERGY_J, Column::F64(e))?;
    write_parquet(&hist, &out.join(validation_histories::FILE))?;
    write_parquet(&energy_table(&report.rows)?, &out.join(validation_energy::FILE))?;
    let rows = &report.rows;
    let summary = Table::new()
        .with(schema::validation_summary::MODEL, strs(rows, |r| r.model.as_str().into()))?
        .with(schema::validation_summary::INTEGRATOR, strs(rows, |r| r.integrator.name().into()))?
        .with(schema::validation_summary::PEAK_DISP_M, f64s(rows, |r| r.peaks.peak_disp))?
        .with(schema::validation_summary::PEAK_TIME_S, f64s(rows, |r| r.peaks.peak_time))?
        .with(schema::validation_summary::MAX_DAMPER_FORCE_N, f64s(rows, |r| r.peaks.max_damper_force))?
        .with(schema::validation_summary::ACCUMULATED_SLIP_M, f64s(rows, |r| r.peaks.accumulated_slip))?
        .with(schema::validation_summary::DISSIPATED_ENERGY_J, f64s(rows, |r| r.stats.energy.damper))?
        .with(schema::validation_summary::INPUT_ENERGY_J, f64s(rows, |r| r.stats.energy.input))?
        .with(
            schema::validation_summary::ENERGY_RESIDUAL,
            f64s(rows, |r| r.stats.energy.relative_residual()),
        )?
        .with(schema::validation_summary::STEPS, i64s(rows, |r| r.stats.work.steps as i64))?
        .with(schema::validation_summary::RHS_EVALS, i64s(rows, |r| r.stats.work.rhs_evals as i64))?;
    write_parquet(&summary, &out.join(validation_summary::FILE))?;
    let failures = failures_table(&report.failures)?;
    write_failures(out, &failures)?;
    eprintln!("{}", report.summary_line("validation"));
    let peaks: serde_json::Map<String, serde_json::Value> =
        rows.iter().map(|(_, r)| (r.model.as_str().to_string(), json!(r.peaks.peak_disp))).collect();
    Ok(Outcome {
        synthetic: false,
        notes: failure_notes("validation", &failures)?,
        summary: json!({ "cases": report.cases, "failures": report.failures.len(), "wall_s": report.wall_s,
                         "peak_disp_m": peaks }),
    })
}

/// Every model's energy account over its run, one row per kept step end.
fn energy_table(rows: &[(usize, sweep::studies::ValidationRun)]) -> Result<Table> {
    let mut model = Vec::new();
    let mut c = [(); 7].map(|_| Vec::new());
    for (_, r) in rows {
        for (t, e) in &r.energy {
            model.push(r.model.as_str().to_string());
            for (col, v) in
                c.iter_mut().zip([*t, e.input, e.kinetic, e.strain, e.viscous, e.damper, e.residual()])
            {
                col.push(v);
            }
        }
    }
    let [t, input, kinetic, strain, viscous, damper, residual] = c;
    Ok(Table::new()
        .with(validation_energy::MODEL, Column::Str(model))?
        .with(validation_energy::T_S, Column::F64(t))?
        .with(validation_energy::INPUT_ENERGY_J, Column::F64(input))?
        .with(validation_energy::KINETIC_ENERGY_J, Column::F64(kinetic))?
        .with(validation_energy::STRAIN_ENERGY_J, Column::F64(strain))?
        .with(validation_energy::VISCOUS_ENERGY_J, Column::F64(viscous))?
        .with(validation_energy::DAMPER_ENERGY_J, Column::F64(damper))?
        .with(validation_energy::RESIDUAL_ENERGY_J, Column::F64(residual))?)
}
