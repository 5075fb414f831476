//! Stage `frequency_response`: steady amplitudes over β, γ², τ for each model
//! (`response.parquet`), normalised by the bare frame's closed-form steady amplitude.

use super::Outcome;
use super::shards::{CASE_INDEX, Rows, Slice};
use super::tables_out::{bools, f64s, failure_notes, failures_table, i64s, strs, write_failures};
use anyhow::{Context, Result};
use models::DamperKind;
use pipeline::Plan;
use pipeline::shard::Shard;
use report::schema::{self, response};
use serde_json::json;
use std::path::Path;
use tables::{Column, Table, write_parquet};

pub fn run(plan: &Plan, out: &Path) -> Result<Outcome> {
    finish(plan, sweep(plan, None)?.0, out)
}

/// The steady states of `shard`'s cases (all when `None`): `response.parquet`'s columns and
/// `case_index`, friction_only (which does not depend on γ²) at the first γ² only.
pub fn sweep(plan: &Plan, shard: Option<Shard>) -> Result<(Rows, Slice)> {
    let fr = &plan.frequency_response;
    let slice = Slice::select(&sweep::studies::frequency_costs(fr), shard, 1);
    let report = sweep::studies::frequency_response_part(
        fr,
        &plan.physics,
        slice.range.clone(),
        &crate::progress::draw,
    );
    eprintln!("{}", report.summary_line("frequency_response"));
    let rows = &report.rows;
    let t = Table::new()
        .with(CASE_INDEX, Column::I64(rows.iter().map(|(i, _)| *i as i64).collect()))?
        .with(schema::response::MODEL, strs(rows, |r| r.model.as_str().into()))?
        .with(schema::response::INTEGRATOR, strs(rows, |r| r.integrator.name().into()))?
        .with(schema::response::GAMMA2, f64s(rows, |r| r.gamma2))?
        .with(schema::response::TAU, f64s(rows, |r| r.tau))?
        .with(schema::response::SLIP_FORCE_N, f64s(rows, |r| r.slip_force_n))?
        .with(schema::response::BETA, f64s(rows, |r| r.beta))?
        .with(schema::response::OMEGA_RAD_S, f64s(rows, |r| r.omega_rad_s))?
        .with(schema::response::AMPLITUDE_M, f64s(rows, |r| r.amplitude_m))?
        .with(schema::response::HALF_PEAK_TO_PEAK_M, f64s(rows, |r| r.half_peak_to_peak_m))?
        .with(schema::response::BARE_AMPLITUDE_M, f64s(rows, |r| r.bare_amplitude_m))?
        .with(schema::response::NORMALIZED, f64s(rows, |r| r.normalized))?
        .with(schema::response::SLIPPED, bools(rows, |r| r.slipped))?
        .with(schema::response::CYCLES, i64s(rows, |r| i64::from(r.cycles)))?
        .with(schema::response::CONVERGED, bools(rows, |r| r.converged))?
        .with(schema::response::EXTRAPOLATIONS, i64s(rows, |r| i64::from(r.extrapolations)))?
        .with(schema::response::PI_ALPHA, f64s(rows, |r| r.pi_alpha))?
        .with(schema::response::ENERGY_RESIDUAL, f64s(rows, |r| r.energy_residual))?;
    let failures = failures_table(&report.failures)?;
    Ok((Rows { rows: t, failures, wall_s: report.wall_s }, slice))
}

/// `response.parquet` (friction_only's rows repeated for every γ², as
/// `sweep::studies::unstaged_expansion` says) and `failures.parquet` from the rows of every
/// case, and the manifest's notes and summary.
pub fn finish(plan: &Plan, rows: Rows, out: &Path) -> Result<Outcome> {
    let gamma2 = &plan.frequency_response.gamma2;
    let models: Vec<DamperKind> = rows
        .rows
        .strs(schema::response::MODEL)?
        .iter()
        .map(|m| m.parse().map_err(anyhow::Error::msg))
        .collect::<Result<_>>()
        .context("the model column of the frequency response's rows")?;
    let plan_rows = sweep::studies::unstaged_expansion(&models, gamma2.len());
    let source: Vec<usize> = plan_rows.iter().map(|(k, _)| *k).collect();
    let expanded = rows.rows.take(&source);
    let g = expanded.f64s(schema::response::GAMMA2)?;
    let g: Vec<f64> = plan_rows.iter().zip(g).map(|((_, o), &v)| o.map_or(v, |o| gamma2[o])).collect();
    let t = expanded.replace(schema::response::GAMMA2, Column::F64(g))?.without(CASE_INDEX);
    write_parquet(&t, &out.join(response::FILE))?;
    write_failures(out, &rows.failures)?;
    let unconverged = t.bools(schema::response::CONVERGED)?.iter().filter(|c| !**c).count();
    let mut notes = failure_notes("frequency_response", &rows.failures)?;
    if unconverged > 0 {
        notes.push(format!("{unconverged} rows hit the cycle cap before a steady state (converged = false)"));
    }
    let cases = t.rows() + rows.failures.rows();
    Ok(Outcome {
        synthetic: false,
        notes,
        summary: json!({ "cases": cases, "rows": t.rows(), "failures": rows.failures.rows(),
                         "unconverged": unconverged, "wall_s": rows.wall_s,
                         "cases_per_s": cases as f64 / rows.wall_s.max(1e-9) }),
    })
}
