//! Stage `frames`'s tables as rows: the bare frames' periods, the damped cases' per-storey
//! response and the optimum slip loads.

use super::FailedCase;
use crate::ReportError;
use crate::schema::{frames_modes as FM, frames_optimum as FO, frames_response as FR};
use std::path::Path;
use tables::{Table, read_parquet};

/// One storey of one damped case (`response.parquet`).
#[derive(Clone, Debug, PartialEq)]
pub struct FrameResponseRow {
    /// Record name.
    pub record: String,
    /// A synthetic stand-in?
    pub synthetic: bool,
    /// Building name.
    pub building: String,
    /// Damper model.
    pub model: String,
    /// γ².
    pub gamma2: f64,
    /// τ.
    pub tau: f64,
    /// `weight_above` or `uniform`.
    pub slip_distribution: String,
    /// Storey (1 = lowest); its floor is the one above.
    pub storey: i64,
    /// Peak |drift|, m.
    pub peak_drift_m: f64,
    /// The bare frame's peak |drift|, m.
    pub bare_peak_drift_m: f64,
    /// Peak absolute acceleration of the floor above the storey, m/s².
    pub peak_floor_accel_mps2: f64,
    /// The bare frame's, m/s².
    pub bare_peak_floor_accel_mps2: f64,
    /// Peak roof displacement over the bare frame's (the whole building's; every storey's row).
    pub roof_disp_ratio: f64,
    /// Peak base shear over the bare frame's (the whole building's).
    pub base_shear_ratio: f64,
}

/// One optimum search (`optimum.parquet`).
#[derive(Clone, Debug, PartialEq)]
pub struct FrameOptimumRow {
    /// Record name.
    pub record: String,
    /// A synthetic stand-in?
    pub synthetic: bool,
    /// Building name.
    pub building: String,
    /// γ².
    pub gamma2: f64,
    /// `weight_above` or `uniform`.
    pub slip_distribution: String,
    /// No-slip threshold τ*.
    pub tau_star: f64,
    /// τ of the smallest peak roof displacement.
    pub tau_opt: f64,
    /// Roof displacement there over the bare frame's.
    pub roof_disp_ratio_at_opt: f64,
    /// Base shear there over the bare frame's.
    pub base_shear_ratio_at_opt: f64,
    /// The minimum is at the search range's floor (τ*/1000).
    pub at_search_floor: bool,
}

/// Stage `frames`'s output.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frames {
    /// Per building (table order): its name and bare periods, s, longest first.
    pub periods: Vec<(String, Vec<f64>)>,
    /// `response.parquet`.
    pub response: Vec<FrameResponseRow>,
    /// `optimum.parquet`.
    pub optimum: Vec<FrameOptimumRow>,
    /// `failures.parquet`.
    pub failures: Vec<FailedCase>,
}

impl Frames {
    /// From the stage's four tables.
    pub fn from_tables(
        modes: &Table,
        response: &Table,
        optimum: &Table,
        failures: &Table,
    ) -> Result<Self, ReportError> {
        Ok(Self {
            periods: read_periods(modes)?,
            response: read_response(response)?,
            optimum: read_optimum(optimum)?,
            failures: FailedCase::from_table(failures)?,
        })
    }

    /// The tables in `dir`.
    pub fn read(dir: &Path) -> Result<Self, ReportError> {
        let r = |file: &str| read_parquet(&dir.join(file), None);
        let (m, re, o) = (r(FM::FILE)?, r(FR::FILE)?, r(FO::FILE)?);
        Self::from_tables(&m, &re, &o, &r(crate::schema::failures::FILE)?)
    }

    /// Any row from a synthetic record?
    pub fn synthetic(&self) -> bool {
        self.response.iter().any(|r| r.synthetic) || self.optimum.iter().any(|r| r.synthetic)
    }

    /// Storeys of `building` (0 if it has no modes).
    pub fn storeys(&self, building: &str) -> usize {
        self.periods.iter().find(|(b, _)| b == building).map_or(0, |(_, p)| p.len())
    }
}

fn read_periods(m: &Table) -> Result<Vec<(String, Vec<f64>)>, ReportError> {
    let (b, floor, period) = (m.strs(FM::BUILDING)?, m.i64s(FM::FLOOR)?, m.f64s(FM::PERIOD_S)?);
    let mut out: Vec<(String, Vec<f64>)> = Vec::new();
    for k in (0..m.rows()).filter(|&k| floor[k] == 1) {
        match out.iter_mut().find(|(name, _)| name == &b[k]) {
            Some((_, p)) => p.push(period[k]),
            None => out.push((b[k].clone(), vec![period[k]])),
        }
    }
    Ok(out)
}

fn read_response(t: &Table) -> Result<Vec<FrameResponseRow>, ReportError> {
    let (rec, syn, b, m) =
        (t.strs(FR::RECORD)?, t.bools(FR::SYNTHETIC)?, t.strs(FR::BUILDING)?, t.strs(FR::MODEL)?);
    let (g, tau, dist, st) =
        (t.f64s(FR::GAMMA2)?, t.f64s(FR::TAU)?, t.strs(FR::SLIP_DISTRIBUTION)?, t.i64s(FR::STOREY)?);
    let (d, bd, a, ba) = (
        t.f64s(FR::PEAK_DRIFT_M)?,
        t.f64s(FR::BARE_PEAK_DRIFT_M)?,
        t.f64s(FR::PEAK_FLOOR_ACCEL_MPS2)?,
        t.f64s(FR::BARE_PEAK_FLOOR_ACCEL_MPS2)?,
    );
    let (roof, base) = (t.f64s(FR::ROOF_DISP_RATIO)?, t.f64s(FR::BASE_SHEAR_RATIO)?);
    Ok((0..t.rows())
        .map(|k| FrameResponseRow {
            record: rec[k].clone(),
            synthetic: syn[k],
            building: b[k].clone(),
            model: m[k].clone(),
            gamma2: g[k],
            tau: tau[k],
            slip_distribution: dist[k].clone(),
            storey: st[k],
            peak_drift_m: d[k],
            bare_peak_drift_m: bd[k],
            peak_floor_accel_mps2: a[k],
            bare_peak_floor_accel_mps2: ba[k],
            roof_disp_ratio: roof[k],
            base_shear_ratio: base[k],
        })
        .collect())
}

fn read_optimum(t: &Table) -> Result<Vec<FrameOptimumRow>, ReportError> {
    let (rec, syn, b, g, dist) = (
        t.strs(FO::RECORD)?,
        t.bools(FO::SYNTHETIC)?,
        t.strs(FO::BUILDING)?,
        t.f64s(FO::GAMMA2)?,
        t.strs(FO::SLIP_DISTRIBUTION)?,
    );
    let (star, opt, roof, base, floor) = (
        t.f64s(FO::TAU_STAR)?,
        t.f64s(FO::TAU_OPT)?,
        t.f64s(FO::ROOF_DISP_RATIO_AT_OPT)?,
        t.f64s(FO::BASE_SHEAR_RATIO_AT_OPT)?,
        t.bools(FO::AT_SEARCH_FLOOR)?,
    );
    Ok((0..t.rows())
        .map(|k| FrameOptimumRow {
            record: rec[k].clone(),
            synthetic: syn[k],
            building: b[k].clone(),
            gamma2: g[k],
            slip_distribution: dist[k].clone(),
            tau_star: star[k],
            tau_opt: opt[k],
            roof_disp_ratio_at_opt: roof[k],
            base_shear_ratio_at_opt: base[k],
            at_search_floor: floor[k],
        })
        .collect())
}
