//! The `frames` stage's tables, filled row by row: the bare frames' modes, the damped cases'
//! per-storey response and the optimum slip loads.

use super::optimum::{BuildingOptimum, OptimumCase};
use super::{Case, Done};
use crate::stages::spectra::Records;
use anyhow::Result;
use frames::{Building, FrameResult};
use pipeline::Plan;
use report::schema::{frames_modes as fm, frames_response as fr};
use tables::{Column, Table};

pub(super) fn modes_table(plan: &Plan, blds: &[Building]) -> Result<Table> {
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
pub(super) struct Response {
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
    base_shear_ratio: Vec<f64>,
    roof: Vec<f64>,
    bare_roof: Vec<f64>,
    roof_ratio: Vec<f64>,
}

/// peak / bare (1 where the bare peak is 0: nothing moved either way).
pub(super) fn ratio(peak: f64, bare: f64) -> f64 {
    if bare > 0.0 { peak / bare } else { 1.0 }
}

impl Response {
    pub(super) fn push(&mut self, plan: &Plan, recs: &Records, c: &Case, d: &Done, bare: &FrameResult) {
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
            self.base_shear_ratio.push(ratio(r.peak_base_shear_n, bare.peak_base_shear_n));
            self.roof.push(r.peak_roof_disp_m);
            self.bare_roof.push(bare.peak_roof_disp_m);
            self.roof_ratio.push(ratio(r.peak_roof_disp_m, bare.peak_roof_disp_m));
        }
    }

    pub(super) fn table(self) -> Result<Table> {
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
            .with(fr::BARE_PEAK_BASE_SHEAR_N, Column::F64(self.bare_base_shear))?
            .with(fr::BASE_SHEAR_RATIO, Column::F64(self.base_shear_ratio))?
            .with(fr::PEAK_ROOF_DISP_M, Column::F64(self.roof))?
            .with(fr::BARE_PEAK_ROOF_DISP_M, Column::F64(self.bare_roof))?
            .with(fr::ROOF_DISP_RATIO, Column::F64(self.roof_ratio))?)
    }
}

/// `optimum.parquet` from the searches that succeeded.
pub(super) fn optimum_table(
    plan: &Plan,
    recs: &Records,
    cases: &[OptimumCase],
    rows: &[(usize, BuildingOptimum)],
) -> Result<Table> {
    use report::schema::frames_optimum as fo;
    let f = &plan.frames;
    let pick = |g: fn(&OptimumCase, &BuildingOptimum) -> f64| -> Vec<f64> {
        rows.iter().map(|(i, o)| g(&cases[*i], o)).collect()
    };
    let text = |g: &dyn Fn(&OptimumCase) -> String| -> Vec<String> {
        rows.iter().map(|(i, _)| g(&cases[*i])).collect()
    };
    Ok(Table::new()
        .with(fo::RECORD, Column::Str(text(&|c| recs.names[c.record].clone())))?
        .with(
            fo::SYNTHETIC,
            Column::Bool(rows.iter().map(|(i, _)| recs.synthetic[cases[*i].record]).collect()),
        )?
        .with(fo::BUILDING, Column::Str(text(&|c| f.buildings[c.building].name.clone())))?
        .with(fo::MODEL, Column::Str(text(&|_| "elasto_plastic".into())))?
        .with(fo::GAMMA2, Column::F64(pick(|c, _| c.gamma2)))?
        .with(fo::SLIP_DISTRIBUTION, Column::Str(text(&|c| c.distribution.as_str().into())))?
        .with(fo::TAU_STAR, Column::F64(pick(|_, o| o.tau_star)))?
        .with(fo::TAU_OPT, Column::F64(pick(|_, o| o.optimum.tau_opt)))?
        .with(fo::ROOF_DISP_RATIO_AT_OPT, Column::F64(pick(|_, o| o.optimum.normalized_at_opt)))?
        .with(fo::MAX_DRIFT_RATIO_AT_OPT, Column::F64(pick(|_, o| o.max_drift_ratio)))?
        .with(fo::BASE_SHEAR_RATIO_AT_OPT, Column::F64(pick(|_, o| o.base_shear_ratio)))?
        .with(fo::TAU_BAND_LO, Column::F64(pick(|_, o| o.optimum.tau_band_lo)))?
        .with(fo::TAU_BAND_HI, Column::F64(pick(|_, o| o.optimum.tau_band_hi)))?
        .with(fo::BAND, Column::F64(rows.iter().map(|_| f.optimum_band).collect()))?
        .with(
            fo::AT_SEARCH_FLOOR,
            Column::Bool(rows.iter().map(|(_, o)| o.optimum.at_search_floor).collect()),
        )?
        .with(fo::RUNS, Column::I64(rows.iter().map(|(_, o)| o.optimum.runs as i64).collect()))?)
}
