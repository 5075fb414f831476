//! Stage `frequency_response`: steady amplitudes over β, γ², τ for each model
//! (`response.parquet`), normalised by the bare frame's closed-form steady amplitude.

use super::Outcome;
use super::tables_out::{bools, f64s, failure_notes, i64s, strs, write_failures};
use anyhow::Result;
use pipeline::Plan;
use report::schema::{self, response};
use serde_json::json;
use std::path::Path;
use tables::{Table, write_parquet};

pub fn run(plan: &Plan, out: &Path) -> Result<Outcome> {
    let report =
        sweep::studies::frequency_response(&plan.frequency_response, &plan.physics, &crate::progress::draw);
    let rows = &report.rows;
    let t = Table::new()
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
    write_parquet(&t, &out.join(response::FILE))?;
    write_failures(out, &report.failures)?;
    eprintln!("{}", report.summary_line("frequency_response"));
    let unconverged = rows.iter().filter(|(_, r)| !r.converged).count();
    let mut notes = failure_notes("frequency_response", &report.failures);
    if unconverged > 0 {
        notes.push(format!("{unconverged} rows hit the cycle cap before a steady state (converged = false)"));
    }
    Ok(Outcome {
        synthetic: false,
        notes,
        summary: json!({ "cases": report.cases, "rows": rows.len(), "failures": report.failures.len(),
                         "unconverged": unconverged, "wall_s": report.wall_s,
                         "cases_per_s": report.cases as f64 / report.wall_s.max(1e-9) }),
    })
}
