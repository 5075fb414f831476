//! Stage `frames`: shear buildings with a friction damper in every storey under the scaled
//! records of stage `motions` — the bare frames' modes (`modes.parquet`) and, per record,
//! building, model, γ², τ, slip distribution and storey, the peaks against the bare frame's
//! (`response.parquet`). Not sharded: one run per case, seconds for the default grid.
//!
//! The bare frame (no dampers) runs once per record and building with the exact integrator; the
//! damped cases run with the exact integrator (elasto_plastic) or RODAS4 at rtol 1e-6
//! (damper_assembly), each from rest to the record's end; per record, building, γ² and slip
//! distribution the optimum slip load of the elasto-plastic dampers (`optimum.parquet`, see
//! [`optimum`]). A case that fails is a row of `failures.parquet` (bare runs first, then the
//! damped cases, then the searches, each in grid order); the cases of a bare run that failed
//! fail with it.

mod optimum;
mod rows;

use super::Outcome;
use super::spectra::{Records, read_records};
use super::tables_out::{failure_notes, failures_table, write_failures};
use anyhow::{Context, Result};
use frames::exact::{ExactOptions, PatternCache};
use frames::{Building, FrameError, FrameResult, GroundLoad, NullFrameSink, SlipDistribution, StoreyDampers};
use models::DamperKind;
use pipeline::Plan;
use report::schema::{frames_modes as fm, frames_optimum as fo, frames_response as fr};
use serde_json::json;
use std::path::Path;
use sweep::{CaseError, Failure, SweepReport, par_map};
use tables::write_parquet;

/// The relative tolerance of RODAS4 for damper_assembly.
const RTOL: f64 = 1e-6;

/// One damped case of the grid.
struct Case {
    record: usize,
    building: usize,
    model: DamperKind,
    gamma2: f64,
    tau: f64,
    distribution: SlipDistribution,
}

/// A damped case's result with what its rows need.
struct Done {
    result: FrameResult,
    slip_force_n: Vec<f64>,
    integrator: &'static str,
}

pub(super) fn load(recs: &Records, r: usize) -> (GroundLoad<'_>, f64) {
    let (dt, a) = (recs.dt_s[r], &recs.accel[r]);
    (GroundLoad::Record { dt_s: dt, accel_mps2: a }, (a.len().max(2) - 1) as f64 * dt)
}

/// The exact integrator with continuous peaks, from rest to `t_end_s`.
pub(super) fn exact(
    building: &Building,
    dampers: &StoreyDampers,
    load: &GroundLoad<'_>,
    t_end_s: f64,
) -> Result<FrameResult, FrameError> {
    exact_cached(building, dampers, load, t_end_s, &mut PatternCache::new())
}

/// [`exact`] with the stick/slip patterns of earlier runs of the same building and braces.
pub(super) fn exact_cached(
    building: &Building,
    dampers: &StoreyDampers,
    load: &GroundLoad<'_>,
    t_end_s: f64,
    cache: &mut PatternCache,
) -> Result<FrameResult, FrameError> {
    let opts = ExactOptions::default();
    frames::exact::run_cached(building, dampers, load, t_end_s, &opts, &mut NullFrameSink, cache)
}

/// The error of a case whose bare run (record, building) failed.
pub(super) fn bare_failed(recs: &Records, names: &[String], record: usize, building: usize) -> CaseError {
    CaseError::ReferenceFailed {
        reference: format!("the bare frame of record {}, building {}", recs.names[record], names[building]),
    }
}

/// The plan's buildings, their stiffnesses scaled to the fundamental periods.
pub fn buildings(plan: &Plan) -> Result<Vec<Building>> {
    let f = &plan.frames;
    f.buildings
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let n = b.mass_kg.len();
            let modes = (f.rayleigh_modes.0.min(n), f.rayleigh_modes.1.min(n));
            Building::with_fundamental_period(
                &b.mass_kg,
                &b.stiffness_profile,
                b.fundamental_period_s,
                f.xi,
                modes,
            )
            .with_context(|| format!("frames.buildings[{i}] ({})", b.name))
        })
        .collect()
}

pub fn run(plan: &Plan, results: &Path, out: &Path) -> Result<Outcome> {
    let recs = read_records(results).context("reading the output of stage motions")?;
    let blds = buildings(plan)?;
    let f = &plan.frames;
    let names: Vec<String> = f.buildings.iter().map(|b| b.name.clone()).collect();
    let distributions: Vec<SlipDistribution> =
        f.slip_distribution.iter().map(|d| d.parse().map_err(anyhow::Error::msg)).collect::<Result<_>>()?;

    let (bare_cases, bare) = bare_runs(&recs, &blds, &names);
    let mut bare_of: Vec<Option<&FrameResult>> = vec![None; bare_cases.len()];
    for (i, res) in &bare.rows {
        bare_of[*i] = Some(res);
    }
    let bare_at = |record: usize, building: usize| bare_of[record * blds.len() + building];

    let cases = damped_cases(plan, recs.names.len(), blds.len(), &distributions);
    let damped = par_map(
        "frames",
        &crate::progress::draw,
        &cases,
        |c| describe(&recs, &names, c),
        |c| {
            bare_at(c.record, c.building).ok_or_else(|| bare_failed(&recs, &names, c.record, c.building))?;
            damped_run(plan, &recs, &blds[c.building], c)
        },
    );

    let mut searches = Vec::new();
    for record in 0..recs.names.len() {
        for building in 0..blds.len() {
            for &gamma2 in &f.gamma2 {
                for &distribution in &distributions {
                    searches.push(optimum::OptimumCase { record, building, gamma2, distribution });
                }
            }
        }
    }
    let optima =
        optimum::search_all(&blds, &names, &searches, bare_at, &recs, plan.physics.g_mps2, f.optimum_band);
    eprintln!("{}", bare.summary_line("frames (bare)"));
    eprintln!("{}", damped.summary_line("frames"));
    eprintln!("{}", optima.summary_line("frames (optimum slip load)"));

    let mut resp = rows::Response::default();
    for (i, d) in &damped.rows {
        let c = &cases[*i];
        let bare_r = bare_at(c.record, c.building)
            .unwrap_or_else(|| unreachable!("a damped case without its bare run failed above"));
        resp.push(plan, &recs, c, d, bare_r);
    }
    let failures = all_failures(
        &[&bare.failures, &damped.failures, &optima.failures],
        &[bare_cases.len(), cases.len(), searches.len()],
    );
    write_parquet(&rows::modes_table(plan, &blds)?, &out.join(fm::FILE))?;
    write_parquet(&resp.table()?, &out.join(fr::FILE))?;
    write_parquet(&rows::optimum_table(plan, &recs, &searches, &optima.rows)?, &out.join(fo::FILE))?;
    let failures = failures_table(&failures)?;
    write_failures(out, &failures)?;
    let synthetic = recs.synthetic.iter().any(|&s| s);
    let mut notes = failure_notes("frames", &failures)?;
    if synthetic {
        notes.push("computed from SYNTHETIC records (no listed PEER record was present)".into());
    }
    let wall_s = bare.wall_s + damped.wall_s + optima.wall_s;
    let runs: usize = optima.rows.iter().map(|(_, o)| o.optimum.runs + 2).sum();
    let periods: Vec<serde_json::Value> = blds
        .iter()
        .zip(&names)
        .map(|(b, name)| json!({ "building": name, "periods_s": b.modes().period_s }))
        .collect();
    Ok(Outcome {
        synthetic,
        notes,
        summary: json!({ "cases": bare_cases.len() + cases.len(), "bare_cases": bare_cases.len(),
                         "optimum_searches": searches.len(), "optimum_runs": runs,
                         "failures": failures.rows(), "wall_s": wall_s,
                         "wall_s_by_part": { "bare": bare.wall_s, "damped": damped.wall_s, "optimum": optima.wall_s },
                         "records": recs.names, "buildings": periods,
                         "integrators": "exact (bare, elasto_plastic, the optimum searches), rodas4 at rtol 1e-6 (damper_assembly); continuous peaks" }),
    })
}

/// The bare frames, once per (record, building): the cases (record-major) and their runs.
fn bare_runs(
    recs: &Records,
    blds: &[Building],
    names: &[String],
) -> (Vec<(usize, usize)>, SweepReport<FrameResult>) {
    let cases: Vec<(usize, usize)> =
        (0..recs.names.len()).flat_map(|r| (0..blds.len()).map(move |b| (r, b))).collect();
    let report = par_map(
        "frames (bare)",
        &crate::progress::draw,
        &cases,
        |&(r, b)| format!("record {}, building {}, bare frame", recs.names[r], names[b]),
        |&(r, b)| {
            let (l, t_end) = load(recs, r);
            Ok(exact(&blds[b], &StoreyDampers::elastic(blds[b].storeys()), &l, t_end)?)
        },
    );
    (cases, report)
}

/// The damped grid, in table order: record, building, model, γ², τ, distribution.
fn damped_cases(
    plan: &Plan,
    records: usize,
    buildings: usize,
    distributions: &[SlipDistribution],
) -> Vec<Case> {
    let f = &plan.frames;
    let mut cases = Vec::new();
    for record in 0..records {
        for building in 0..buildings {
            for &model in &f.models {
                for &gamma2 in &f.gamma2 {
                    for &tau in &f.tau {
                        for &distribution in distributions {
                            cases.push(Case { record, building, model, gamma2, tau, distribution });
                        }
                    }
                }
            }
        }
    }
    cases
}

fn describe(recs: &Records, names: &[String], c: &Case) -> String {
    format!(
        "record {}, building {}, {}, gamma2 {}, tau {}, {}",
        recs.names[c.record],
        names[c.building],
        c.model,
        c.gamma2,
        c.tau,
        c.distribution.as_str()
    )
}

/// One damped case: exact for elasto_plastic, RODAS4 for the regularised sliders.
fn damped_run(plan: &Plan, recs: &Records, b: &Building, c: &Case) -> Result<Done, CaseError> {
    let (l, t_end) = load(recs, c.record);
    let slip_force_n = c.distribution.slip_forces(b, c.tau, plan.physics.g_mps2);
    let d = StoreyDampers {
        kind: c.model,
        brace_stiffness_n_per_m: StoreyDampers::braces_from_gamma2(b, c.gamma2),
        slip_force_n: slip_force_n.clone(),
        alpha_s_per_m: plan.physics.alpha_s_per_m,
    };
    let (result, integrator) = match c.model {
        DamperKind::ElastoPlastic => (exact(b, &d, &l, t_end), "exact"),
        _ => (frames::rosenbrock::run(b, &d, &l, t_end, RTOL), "rodas4"),
    };
    Ok(Done { result: result?, slip_force_n, integrator })
}

/// The failures of the parts in order, each part's case indices after those of the parts
/// before it (`sizes`: the parts' case counts).
fn all_failures(parts: &[&Vec<Failure>], sizes: &[usize]) -> Vec<Failure> {
    let mut out = Vec::new();
    let mut offset = 0;
    for (part, size) in parts.iter().zip(sizes) {
        out.extend(part.iter().cloned().map(|mut fl| {
            fl.index += offset;
            fl
        }));
        offset += size;
    }
    out
}
