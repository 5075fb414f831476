//! Stage `frames`: shear buildings with a friction damper in every storey under the scaled
//! records of stage `motions` — the bare frames' modes (`modes.parquet`) and, per record,
//! building, model, γ², τ, slip distribution and storey, the peaks against the bare frame's
//! (`response.parquet`). Not sharded: one run per case, seconds for the default grid.
//!
//! The bare frame (no dampers) runs once per record and building with the exact integrator; the
//! damped cases run with the exact integrator (elasto_plastic) or RODAS4 at rtol 1e-6
//! (damper_assembly), each from rest to the record's end. A case that fails is a row of
//! `failures.parquet` (bare runs first, then the damped cases, in grid order); the damped cases
//! of a bare run that failed fail with it.

use super::Outcome;
use super::spectra::{Records, read_records};
use super::tables_out::{failure_notes, failures_table, write_failures};
use anyhow::{Context, Result};
use frames::exact::ExactOptions;
use frames::{Building, FrameResult, GroundLoad, NullFrameSink, SlipDistribution, StoreyDampers};
use models::DamperKind;
use pipeline::Plan;
use report::schema::{frames_modes as fm, frames_response as fr};
use serde_json::json;
use std::path::Path;
use sweep::{CaseError, Failure, par_map};
use tables::{Column, Table, write_parquet};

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

fn load(recs: &Records, r: usize) -> (GroundLoad<'_>, f64) {
    let (dt, a) = (recs.dt_s[r], &recs.accel[r]);
    (GroundLoad::Record { dt_s: dt, accel_mps2: a }, (a.len().max(2) - 1) as f64 * dt)
}

fn other(e: impl std::fmt::Display) -> CaseError {
    CaseError::Other(e.to_string())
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

fn modes_table(plan: &Plan, blds: &[Building]) -> Result<Table> {
    let (mut name, mut storeys, mut mode_no, mut floor_no) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut period, mut gamma, mut eff, mut shape, mut k, mut m) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (b, spec) in blds.iter().zip(&plan.frames.buildings) {
        let md = b.modes();
        let n = b.storeys();
        for mode in 0..n {
            for floor in 0..n {
                name.push(spec.name.clone());
                storeys.push(n as i64);
                mode_no.push(mode as i64 + 1);
                floor_no.push(floor as i64 + 1);
                period.push(md.period_s[mode]);
                gamma.push(md.participation[mode]);
                eff.push(md.effective_mass_kg[mode]);
                shape.push(md.shapes[mode][floor]);
                k.push(b.stiffness()[floor]);
                m.push(b.mass()[floor]);
            }
        }
    }
    Ok(Table::new()
        .with(fm::BUILDING, Column::Str(name))?
        .with(fm::STOREYS, Column::I64(storeys))?
        .with(fm::MODE, Column::I64(mode_no))?
        .with(fm::PERIOD_S, Column::F64(period))?
        .with(fm::PARTICIPATION, Column::F64(gamma))?
        .with(fm::EFFECTIVE_MASS_KG, Column::F64(eff))?
        .with(fm::FLOOR, Column::I64(floor_no))?
        .with(fm::SHAPE, Column::F64(shape))?
        .with(fm::STOREY_STIFFNESS_N_PER_M, Column::F64(k))?
        .with(fm::MASS_KG, Column::F64(m))?)
}

/// The per-storey columns of `response.parquet`, filled row by row.
#[derive(Default)]
struct Response {
    record: Vec<String>,
    synthetic: Vec<bool>,
    building: Vec<String>,
    model: Vec<String>,
    integrator: Vec<String>,
    gamma2: Vec<f64>,
    tau: Vec<f64>,
    distribution: Vec<String>,
    storey: Vec<i64>,
    slip_force: Vec<f64>,
    drift: Vec<f64>,
    bare_drift: Vec<f64>,
    drift_ratio: Vec<f64>,
    accel: Vec<f64>,
    bare_accel: Vec<f64>,
    accel_ratio: Vec<f64>,
    damper_force: Vec<f64>,
    slip: Vec<f64>,
    dissipated: Vec<f64>,
    input: Vec<f64>,
    residual: Vec<f64>,
    base_shear: Vec<f64>,
    bare_base_shear: Vec<f64>,
}

/// peak / bare (1 where the bare peak is 0: nothing moved either way).
fn ratio(peak: f64, bare: f64) -> f64 {
    if bare > 0.0 { peak / bare } else { 1.0 }
}

impl Response {
    fn push(&mut self, plan: &Plan, recs: &Records, c: &Case, d: &Done, bare: &FrameResult) {
        let r = &d.result;
        for i in 0..r.peak_drift_m.len() {
            self.record.push(recs.names[c.record].clone());
            self.synthetic.push(recs.synthetic[c.record]);
            self.building.push(plan.frames.buildings[c.building].name.clone());
            self.model.push(c.model.as_str().into());
            self.integrator.push(d.integrator.into());
            self.gamma2.push(c.gamma2);
            self.tau.push(c.tau);
            self.distribution.push(c.distribution.as_str().into());
            self.storey.push(i as i64 + 1);
            self.slip_force.push(d.slip_force_n[i]);
            self.drift.push(r.peak_drift_m[i]);
            self.bare_drift.push(bare.peak_drift_m[i]);
            self.drift_ratio.push(ratio(r.peak_drift_m[i], bare.peak_drift_m[i]));
            self.accel.push(r.peak_floor_accel_mps2[i]);
            self.bare_accel.push(bare.peak_floor_accel_mps2[i]);
            self.accel_ratio.push(ratio(r.peak_floor_accel_mps2[i], bare.peak_floor_accel_mps2[i]));
            self.damper_force.push(r.peak_damper_force_n[i]);
            self.slip.push(r.accumulated_slip_m[i]);
            self.dissipated.push(r.energy.damper);
            self.input.push(r.energy.input);
            self.residual.push(r.energy.relative_residual());
            self.base_shear.push(r.peak_base_shear_n);
            self.bare_base_shear.push(bare.peak_base_shear_n);
        }
    }

    fn table(self) -> Result<Table> {
        Ok(Table::new()
            .with(fr::RECORD, Column::Str(self.record))?
            .with(fr::SYNTHETIC, Column::Bool(self.synthetic))?
            .with(fr::BUILDING, Column::Str(self.building))?
            .with(fr::MODEL, Column::Str(self.model))?
            .with(fr::INTEGRATOR, Column::Str(self.integrator))?
            .with(fr::GAMMA2, Column::F64(self.gamma2))?
            .with(fr::TAU, Column::F64(self.tau))?
            .with(fr::SLIP_DISTRIBUTION, Column::Str(self.distribution))?
            .with(fr::STOREY, Column::I64(self.storey))?
            .with(fr::SLIP_FORCE_N, Column::F64(self.slip_force))?
            .with(fr::PEAK_DRIFT_M, Column::F64(self.drift))?
            .with(fr::BARE_PEAK_DRIFT_M, Column::F64(self.bare_drift))?
            .with(fr::DRIFT_RATIO, Column::F64(self.drift_ratio))?
            .with(fr::PEAK_FLOOR_ACCEL_MPS2, Column::F64(self.accel))?
            .with(fr::BARE_PEAK_FLOOR_ACCEL_MPS2, Column::F64(self.bare_accel))?
            .with(fr::ACCEL_RATIO, Column::F64(self.accel_ratio))?
            .with(fr::PEAK_DAMPER_FORCE_N, Column::F64(self.damper_force))?
            .with(fr::ACCUMULATED_SLIP_M, Column::F64(self.slip))?
            .with(fr::DISSIPATED_ENERGY_J, Column::F64(self.dissipated))?
            .with(fr::INPUT_ENERGY_J, Column::F64(self.input))?
            .with(fr::ENERGY_RESIDUAL, Column::F64(self.residual))?
            .with(fr::PEAK_BASE_SHEAR_N, Column::F64(self.base_shear))?
            .with(fr::BARE_PEAK_BASE_SHEAR_N, Column::F64(self.bare_base_shear))?)
    }
}

pub fn run(plan: &Plan, results: &Path, out: &Path) -> Result<Outcome> {
    let recs = read_records(results).context("reading the output of stage motions")?;
    let blds = buildings(plan)?;
    let f = &plan.frames;
    let g = plan.physics.g_mps2;
    let distributions: Vec<SlipDistribution> =
        f.slip_distribution.iter().map(|d| d.parse().map_err(anyhow::Error::msg)).collect::<Result<_>>()?;

    // the bare frames, once per (record, building)
    let bare_cases: Vec<(usize, usize)> =
        (0..recs.names.len()).flat_map(|r| (0..blds.len()).map(move |b| (r, b))).collect();
    let bare = par_map(
        "frames (bare)",
        &crate::progress::draw,
        &bare_cases,
        |&(r, b)| format!("record {}, building {}, bare frame", recs.names[r], f.buildings[b].name),
        |&(r, b)| {
            let (l, t_end) = load(&recs, r);
            let d = StoreyDampers::elastic(blds[b].storeys());
            frames::exact::run(&blds[b], &d, &l, t_end, &ExactOptions::default(), &mut NullFrameSink)
                .map_err(other)
        },
    );
    let mut bare_of: Vec<Option<&FrameResult>> = vec![None; bare_cases.len()];
    for (i, res) in &bare.rows {
        bare_of[*i] = Some(res);
    }

    let mut cases = Vec::new();
    for record in 0..recs.names.len() {
        for building in 0..blds.len() {
            for &model in &f.models {
                for &gamma2 in &f.gamma2 {
                    for &tau in &f.tau {
                        for &distribution in &distributions {
                            cases.push(Case { record, building, model, gamma2, tau, distribution });
                        }
                    }
                }
            }
        }
    }
    let describe = |c: &Case| {
        format!(
            "record {}, building {}, {}, gamma2 {}, tau {}, {}",
            recs.names[c.record],
            f.buildings[c.building].name,
            c.model,
            c.gamma2,
            c.tau,
            c.distribution.as_str()
        )
    };
    let damped = par_map("frames", &crate::progress::draw, &cases, describe, |c| {
        if bare_of[c.record * blds.len() + c.building].is_none() {
            return Err(CaseError::Other("the bare frame of this record and building failed".into()));
        }
        let b = &blds[c.building];
        let (l, t_end) = load(&recs, c.record);
        let slip_force_n = c.distribution.slip_forces(b, c.tau, g);
        let kb = StoreyDampers::braces_from_gamma2(b, c.gamma2);
        let d = StoreyDampers {
            kind: c.model,
            brace_stiffness_n_per_m: kb,
            slip_force_n: slip_force_n.clone(),
            alpha_s_per_m: plan.physics.alpha_s_per_m,
        };
        let (result, integrator) = match c.model {
            DamperKind::ElastoPlastic => {
                (frames::exact::run(b, &d, &l, t_end, &ExactOptions::default(), &mut NullFrameSink), "exact")
            }
            _ => (frames::rosenbrock::run(b, &d, &l, t_end, RTOL), "rodas4"),
        };
        Ok(Done { result: result.map_err(other)?, slip_force_n, integrator })
    });
    eprintln!("{}", bare.summary_line("frames (bare)"));
    eprintln!("{}", damped.summary_line("frames"));

    let mut resp = Response::default();
    for (i, d) in &damped.rows {
        let c = &cases[*i];
        let bare_r = bare_of[c.record * blds.len() + c.building]
            .unwrap_or_else(|| unreachable!("a damped case without its bare run failed above"));
        resp.push(plan, &recs, c, d, bare_r);
    }
    let n_bare = bare_cases.len();
    let mut failures: Vec<Failure> = bare.failures.clone();
    failures.extend(damped.failures.iter().cloned().map(|mut fl| {
        fl.index += n_bare;
        fl
    }));
    write_parquet(&modes_table(plan, &blds)?, &out.join(fm::FILE))?;
    write_parquet(&resp.table()?, &out.join(fr::FILE))?;
    let failures = failures_table(&failures)?;
    write_failures(out, &failures)?;
    let synthetic = recs.synthetic.iter().any(|&s| s);
    let mut notes = failure_notes("frames", &failures)?;
    if synthetic {
        notes.push("computed from SYNTHETIC records (no listed PEER record was present)".into());
    }
    let wall_s = bare.wall_s + damped.wall_s;
    let cases_total = n_bare + cases.len();
    let periods: Vec<serde_json::Value> = blds
        .iter()
        .zip(&f.buildings)
        .map(|(b, s)| json!({ "building": s.name, "periods_s": b.modes().period_s }))
        .collect();
    Ok(Outcome {
        synthetic,
        notes,
        summary: json!({ "cases": cases_total, "bare_cases": n_bare, "failures": failures.rows(),
                         "wall_s": wall_s, "cases_per_s": cases_total as f64 / wall_s.max(1e-9),
                         "records": recs.names, "buildings": periods,
                         "integrators": "exact (bare, elasto_plastic), rodas4 at rtol 1e-6 (damper_assembly); continuous peaks" }),
    })
}
