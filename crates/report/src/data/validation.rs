//! Stage `validation`'s tables: the per-model summary, the sampled histories and the energy
//! account over each run, gathered per model.

use super::FailedCase;
use crate::ReportError;
use crate::schema::{self, validation_energy as E};
use std::path::Path;
use tables::{Table, read_parquet};

/// The energy account of one model's run at the integrator's step ends (about one per output
/// interval), all in J.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EnergyHistory {
    /// s.
    pub t_s: Vec<f64>,
    /// Input work ∫ f u̇ dt.
    pub input_j: Vec<f64>,
    /// Kinetic energy ½ m u̇².
    pub kinetic_j: Vec<f64>,
    /// Strain energy of the frame and the damper's spring.
    pub strain_j: Vec<f64>,
    /// Viscous dissipation ∫ c u̇² dt.
    pub viscous_j: Vec<f64>,
    /// Damper (slider) dissipation.
    pub damper_j: Vec<f64>,
    /// input − (kinetic + strain + viscous + damper).
    pub residual_j: Vec<f64>,
}

fn read_energy(models: &mut [ValidationModel], t: &Table) -> Result<(), ReportError> {
    let names = t.strs(E::MODEL)?;
    let cols = [
        t.f64s(E::T_S)?,
        t.f64s(E::INPUT_ENERGY_J)?,
        t.f64s(E::KINETIC_ENERGY_J)?,
        t.f64s(E::STRAIN_ENERGY_J)?,
        t.f64s(E::VISCOUS_ENERGY_J)?,
        t.f64s(E::DAMPER_ENERGY_J)?,
        t.f64s(E::RESIDUAL_ENERGY_J)?,
    ];
    for k in 0..t.rows() {
        let m = models.iter_mut().find(|m| m.model == names[k]).ok_or_else(|| ReportError::Inconsistent {
            table: "validation/energy.parquet".into(),
            problem: format!("model {} has no row in summary.parquet", names[k]),
        })?;
        let e = &mut m.energy;
        for (dst, src) in [
            &mut e.t_s,
            &mut e.input_j,
            &mut e.kinetic_j,
            &mut e.strain_j,
            &mut e.viscous_j,
            &mut e.damper_j,
            &mut e.residual_j,
        ]
        .into_iter()
        .zip(&cols)
        {
            dst.push(src[k]);
        }
    }
    Ok(())
}

/// Time history of one model's validation run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct History {
    /// s.
    pub t_s: Vec<f64>,
    /// Frame displacement u, m.
    pub disp_m: Vec<f64>,
    /// Frame velocity u̇, m/s.
    pub vel_mps: Vec<f64>,
    /// Damper (friction) force, N.
    pub damper_force_n: Vec<f64>,
    /// Slip displacement, m.
    pub slip_disp_m: Vec<f64>,
    /// Slip velocity u̇_p, m/s.
    pub slip_vel_mps: Vec<f64>,
    /// Energy dissipated by the damper, J.
    pub dissipated_energy_j: Vec<f64>,
}

/// One model of the validation case (`validation/summary.parquet` and its history).
#[derive(Clone, Debug, PartialEq)]
pub struct ValidationModel {
    /// Model name.
    pub model: String,
    /// Integrator name.
    pub integrator: String,
    /// Peak |u|, m.
    pub peak_disp_m: f64,
    /// Time of the peak, s.
    pub peak_time_s: f64,
    /// Largest |damper force|, N.
    pub max_damper_force_n: f64,
    /// Σ|slip|, m.
    pub accumulated_slip_m: f64,
    /// Energy dissipated by the damper, J.
    pub dissipated_energy_j: f64,
    /// Input energy, J.
    pub input_energy_j: f64,
    /// Relative energy-balance residual.
    pub energy_residual: f64,
    /// Steps taken.
    pub steps: i64,
    /// Right-hand-side evaluations.
    pub rhs_evals: i64,
    /// The stored history.
    pub history: History,
    /// The energy account over the run.
    pub energy: EnergyHistory,
}

/// Stage `validation`'s output.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Validation {
    /// Models in summary order.
    pub models: Vec<ValidationModel>,
    /// Models that failed.
    pub failures: Vec<FailedCase>,
}

impl Validation {
    /// From `summary.parquet`, `histories.parquet`, `energy.parquet` and the failures.
    pub fn from_tables(
        summary: &Table,
        histories: &Table,
        energy: &Table,
        failures: Vec<FailedCase>,
    ) -> Result<Self, ReportError> {
        let s = summary;
        let (model, integ) =
            (s.strs(schema::validation_summary::MODEL)?, s.strs(schema::validation_summary::INTEGRATOR)?);
        let (pd, pt, mf) = (
            s.f64s(schema::validation_summary::PEAK_DISP_M)?,
            s.f64s(schema::validation_summary::PEAK_TIME_S)?,
            s.f64s(schema::validation_summary::MAX_DAMPER_FORCE_N)?,
        );
        let (sl, de, ie) = (
            s.f64s(schema::validation_summary::ACCUMULATED_SLIP_M)?,
            s.f64s(schema::validation_summary::DISSIPATED_ENERGY_J)?,
            s.f64s(schema::validation_summary::INPUT_ENERGY_J)?,
        );
        let (er, st, rhs) = (
            s.f64s(schema::validation_summary::ENERGY_RESIDUAL)?,
            s.i64s(schema::validation_summary::STEPS)?,
            s.i64s(schema::validation_summary::RHS_EVALS)?,
        );
        let mut models: Vec<ValidationModel> = (0..s.rows())
            .map(|i| ValidationModel {
                model: model[i].clone(),
                integrator: integ[i].clone(),
                peak_disp_m: pd[i],
                peak_time_s: pt[i],
                max_damper_force_n: mf[i],
                accumulated_slip_m: sl[i],
                dissipated_energy_j: de[i],
                input_energy_j: ie[i],
                energy_residual: er[i],
                steps: st[i],
                rhs_evals: rhs[i],
                history: History::default(),
                energy: EnergyHistory::default(),
            })
            .collect();
        let h = histories;
        let hm = h.strs(schema::validation_histories::MODEL)?;
        let cols = [
            h.f64s(schema::validation_histories::T_S)?,
            h.f64s(schema::validation_histories::DISP_M)?,
            h.f64s(schema::validation_histories::VEL_MPS)?,
            h.f64s(schema::validation_histories::DAMPER_FORCE_N)?,
            h.f64s(schema::validation_histories::SLIP_DISP_M)?,
            h.f64s(schema::validation_histories::SLIP_VEL_MPS)?,
            h.f64s(schema::validation_histories::DISSIPATED_ENERGY_J)?,
        ];
        for k in 0..h.rows() {
            let m =
                models.iter_mut().find(|m| m.model == hm[k]).ok_or_else(|| ReportError::Inconsistent {
                    table: "validation/histories.parquet".into(),
                    problem: format!("model {} has no row in summary.parquet", hm[k]),
                })?;
            let hh = &mut m.history;
            for (dst, src) in [
                &mut hh.t_s,
                &mut hh.disp_m,
                &mut hh.vel_mps,
                &mut hh.damper_force_n,
                &mut hh.slip_disp_m,
                &mut hh.slip_vel_mps,
                &mut hh.dissipated_energy_j,
            ]
            .into_iter()
            .zip(cols)
            {
                dst.push(src[k]);
            }
        }
        read_energy(&mut models, energy)?;
        Ok(Self { models, failures })
    }

    /// `<dir>/summary.parquet`, `histories.parquet`, `energy.parquet`, `failures.parquet`.
    pub fn read(dir: &Path) -> Result<Self, ReportError> {
        let summary = read_parquet(&dir.join(schema::validation_summary::FILE), None)?;
        let histories = read_parquet(&dir.join(schema::validation_histories::FILE), None)?;
        let energy = read_parquet(&dir.join(schema::validation_energy::FILE), None)?;
        Self::from_tables(&summary, &histories, &energy, FailedCase::read(dir)?)
    }
}
