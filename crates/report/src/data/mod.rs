//! The stages' tables as plain typed rows: what the figures and the page draw from.
//!
//! Each type has `from_tables` (for tables already in memory, as the tests build them) and
//! `read` (the stage directory's Parquet files, reading only the columns used). Column names and
//! units are those of `results/README.md`. The `validation` stage's tables are in [`validation`],
//! the `analysis` stage's in [`analysis`], the `frames` stage's in [`frames`]; the others stay
//! here together (one short reader per table).

mod analysis;
mod frames;
mod validation;

pub use analysis::{
    Agreement, AgreementDecade, Analysis, AnalysisTables, BoundaryRow, ClaimRow, NoSlipRow, OptimumRow,
    Verdict,
};
pub use frames::{FrameOptimumRow, FrameResponseRow, Frames};
pub use validation::{EnergyHistory, History, Validation, ValidationModel};

use crate::ReportError;
use crate::schema::{self, response as R, spectra as S};
use std::collections::BTreeMap;
use std::path::Path;
use tables::{Table, read_parquet};

/// A case that produced no row (`failures.parquet`), with its description parsed.
#[derive(Clone, Debug, PartialEq)]
pub struct FailedCase {
    /// Index of the case in its stage's grid.
    pub index: i64,
    /// The description as written, e.g. `model damper_assembly, gamma2 1, tau 0.1, beta 2.5`.
    pub case: String,
    /// The error.
    pub error: String,
    /// `key value` pairs of `case` (`model` → `damper_assembly`, `beta` → `2.5`, `period` → `0.1 s`).
    pub fields: BTreeMap<String, String>,
}

impl FailedCase {
    /// A failure, its description parsed into `fields`.
    pub fn new(index: i64, case: &str, error: &str) -> Self {
        let fields = case
            .split(", ")
            .filter_map(|kv| kv.split_once(' '))
            .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
            .collect();
        Self { index, case: case.into(), error: error.into(), fields }
    }

    /// A field as text.
    pub fn text(&self, key: &str) -> Option<&str> {
        self.fields.get(key).map(String::as_str)
    }

    /// A field as a number (a unit after the number, `0.1 s`, is ignored).
    pub fn number(&self, key: &str) -> Option<f64> {
        self.text(key)?.split_whitespace().next()?.parse().ok()
    }

    /// `failures.parquet` rows.
    pub fn from_table(t: &Table) -> Result<Vec<Self>, ReportError> {
        let (i, c, e) = (
            t.i64s(schema::failures::CASE_INDEX)?,
            t.strs(schema::failures::CASE)?,
            t.strs(schema::failures::ERROR)?,
        );
        Ok((0..t.rows()).map(|k| Self::new(i[k], &c[k], &e[k])).collect())
    }

    /// `<dir>/failures.parquet`.
    pub fn read(dir: &Path) -> Result<Vec<Self>, ReportError> {
        Self::from_table(&read_parquet(&dir.join(schema::failures::FILE), None)?)
    }
}

/// Models whose law has no staging spring: their rows do not depend on γ² (the frequency
/// response computes them once, for the first γ², and repeats the rows).
pub fn has_staging(model: &str) -> bool {
    !matches!(model, "friction_only" | "coulomb")
}

/// Same grid value, allowing for a decimal written differently (`0.1` vs `0.1000000000001`).
pub fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-12)
}

// ------------------------------------------------------------------------------------------

/// One scaled ground-motion record (`motions/summary.parquet` and `records.parquet`).
#[derive(Clone, Debug, PartialEq)]
pub struct MotionRecord {
    /// Record name.
    pub record: String,
    /// Where it came from (`ground_motions/RSN77….AT2`, or `synthetic:…`).
    pub source_file: String,
    /// SHA-256 of the file, hex.
    pub sha256: String,
    /// The AT2 header's event line (event, date, station, component).
    pub event: String,
    /// Samples.
    pub npts: i64,
    /// Sample step, s.
    pub dt_s: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// PGA of the record as read, g.
    pub pga_g: f64,
    /// Time of the PGA, s.
    pub peak_time_s: f64,
    /// Factor that scales it to the target PGA.
    pub scale_factor: f64,
    /// A synthetic stand-in, not a recorded motion.
    pub synthetic: bool,
    /// Time, s.
    pub t_s: Vec<f64>,
    /// Scaled ground acceleration, m/s².
    pub accel_mps2: Vec<f64>,
}

/// The records of stage `motions`, in summary order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Motions {
    /// One entry per record.
    pub records: Vec<MotionRecord>,
}

impl Motions {
    /// From `summary.parquet` and `records.parquet`.
    pub fn from_tables(summary: &Table, series: &Table) -> Result<Self, ReportError> {
        let s = summary;
        let (rec, src, sha, ev) = (
            s.strs(schema::motions_summary::RECORD)?,
            s.strs(schema::motions_summary::SOURCE_FILE)?,
            s.strs(schema::motions_summary::SHA256)?,
            s.strs(schema::motions_summary::EVENT)?,
        );
        let (npts, dt, dur, pga) = (
            s.i64s(schema::motions_summary::NPTS)?,
            s.f64s(schema::motions_summary::DT_S)?,
            s.f64s(schema::motions_summary::DURATION_S)?,
            s.f64s(schema::motions_summary::PGA_G)?,
        );
        let (pt, sf, syn) = (
            s.f64s(schema::motions_summary::PEAK_TIME_S)?,
            s.f64s(schema::motions_summary::SCALE_FACTOR)?,
            s.bools(schema::motions_summary::SYNTHETIC)?,
        );
        let mut records: Vec<MotionRecord> = (0..s.rows())
            .map(|i| MotionRecord {
                record: rec[i].clone(),
                source_file: src[i].clone(),
                sha256: sha[i].clone(),
                event: ev[i].clone(),
                npts: npts[i],
                dt_s: dt[i],
                duration_s: dur[i],
                pga_g: pga[i],
                peak_time_s: pt[i],
                scale_factor: sf[i],
                synthetic: syn[i],
                t_s: Vec::new(),
                accel_mps2: Vec::new(),
            })
            .collect();
        let (r, t, a) = (
            series.strs(schema::motions_records::RECORD)?,
            series.f64s(schema::motions_records::T_S)?,
            series.f64s(schema::motions_records::ACCEL_MPS2)?,
        );
        for k in 0..series.rows() {
            let m =
                records.iter_mut().find(|m| m.record == r[k]).ok_or_else(|| ReportError::Inconsistent {
                    table: "motions/records.parquet".into(),
                    problem: format!("record {} is not in summary.parquet", r[k]),
                })?;
            m.t_s.push(t[k]);
            m.accel_mps2.push(a[k]);
        }
        Ok(Self { records })
    }

    /// `<dir>/summary.parquet` and `<dir>/records.parquet`.
    pub fn read(dir: &Path) -> Result<Self, ReportError> {
        use schema::{motions_records as rec, motions_summary};
        let summary = read_parquet(&dir.join(motions_summary::FILE), None)?;
        let series = read_parquet(&dir.join(rec::FILE), Some(&[rec::RECORD, rec::T_S, rec::ACCEL_MPS2]))?;
        Self::from_tables(&summary, &series)
    }

    /// Any record synthetic?
    pub fn synthetic(&self) -> bool {
        self.records.iter().any(|r| r.synthetic)
    }
}

// ------------------------------------------------------------------------------------------

// ------------------------------------------------------------------------------------------

/// One row of `frequency_response/response.parquet` (the columns drawn).
#[derive(Clone, Debug, PartialEq)]
pub struct FrequencyRow {
    /// Model name.
    pub model: String,
    /// Integrator name.
    pub integrator: String,
    /// γ² = k_b/k.
    pub gamma2: f64,
    /// τ = f_s/(m g).
    pub tau: f64,
    /// β = λ/ω.
    pub beta: f64,
    /// Steady amplitude / bare frame's.
    pub normalized: f64,
    /// Did the slider slip?
    pub slipped: bool,
    /// Steady state reached before the cycle cap?
    pub converged: bool,
}

/// Stage `frequency_response`'s output.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrequencyResponse {
    /// Rows in table order.
    pub rows: Vec<FrequencyRow>,
    /// Cases without a row.
    pub failures: Vec<FailedCase>,
}

impl FrequencyResponse {
    /// Columns read from `response.parquet`.
    pub const COLUMNS: [&str; 8] =
        [R::MODEL, R::INTEGRATOR, R::GAMMA2, R::TAU, R::BETA, R::NORMALIZED, R::SLIPPED, R::CONVERGED];

    /// From `response.parquet` and the failures.
    pub fn from_tables(t: &Table, failures: Vec<FailedCase>) -> Result<Self, ReportError> {
        let (m, i, g, ta) = (
            t.strs(schema::response::MODEL)?,
            t.strs(schema::response::INTEGRATOR)?,
            t.f64s(schema::response::GAMMA2)?,
            t.f64s(schema::response::TAU)?,
        );
        let (b, n, s, c) = (
            t.f64s(schema::response::BETA)?,
            t.f64s(schema::response::NORMALIZED)?,
            t.bools(schema::response::SLIPPED)?,
            t.bools(schema::response::CONVERGED)?,
        );
        let rows = (0..t.rows())
            .map(|k| FrequencyRow {
                model: m[k].clone(),
                integrator: i[k].clone(),
                gamma2: g[k],
                tau: ta[k],
                beta: b[k],
                normalized: n[k],
                slipped: s[k],
                converged: c[k],
            })
            .collect();
        Ok(Self { rows, failures })
    }

    /// `<dir>/response.parquet` and `failures.parquet`.
    pub fn read(dir: &Path) -> Result<Self, ReportError> {
        let t = read_parquet(&dir.join(schema::response::FILE), Some(&Self::COLUMNS))?;
        Self::from_tables(&t, FailedCase::read(dir)?)
    }
}

// ------------------------------------------------------------------------------------------

/// One row of `spectra/spectra.parquet` (the columns drawn).
#[derive(Clone, Debug, PartialEq)]
pub struct SpectraRow {
    /// Record name.
    pub record: String,
    /// Computed from a synthetic record.
    pub synthetic: bool,
    /// Model name.
    pub model: String,
    /// Integrator name.
    pub integrator: String,
    /// γ².
    pub gamma2: f64,
    /// τ.
    pub tau: f64,
    /// Frame period, s.
    pub period_s: f64,
    /// Peak |u| / bare frame's.
    pub normalized: f64,
    /// Slip events.
    pub slip_count: i64,
    /// Slider dissipation over the record's input work, E_D/E_I.
    pub dissipation_ratio: f64,
}

/// Stage `spectra`'s output.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Spectra {
    /// Rows in table order.
    pub rows: Vec<SpectraRow>,
    /// Cases without a row.
    pub failures: Vec<FailedCase>,
}

impl Spectra {
    /// Columns read from `spectra.parquet`.
    pub const COLUMNS: [&str; 10] = [
        S::RECORD,
        S::SYNTHETIC,
        S::MODEL,
        S::INTEGRATOR,
        S::GAMMA2,
        S::TAU,
        S::PERIOD_S,
        S::NORMALIZED,
        S::SLIP_COUNT,
        S::DISSIPATION_RATIO,
    ];

    /// From `spectra.parquet` and the failures.
    pub fn from_tables(t: &Table, failures: Vec<FailedCase>) -> Result<Self, ReportError> {
        let (r, sy, m, i) = (
            t.strs(schema::spectra::RECORD)?,
            t.bools(schema::spectra::SYNTHETIC)?,
            t.strs(schema::spectra::MODEL)?,
            t.strs(schema::spectra::INTEGRATOR)?,
        );
        let (g, ta, p, n) = (
            t.f64s(schema::spectra::GAMMA2)?,
            t.f64s(schema::spectra::TAU)?,
            t.f64s(schema::spectra::PERIOD_S)?,
            t.f64s(schema::spectra::NORMALIZED)?,
        );
        let (sc, dr) = (t.i64s(schema::spectra::SLIP_COUNT)?, t.f64s(schema::spectra::DISSIPATION_RATIO)?);
        let rows = (0..t.rows())
            .map(|k| SpectraRow {
                record: r[k].clone(),
                synthetic: sy[k],
                model: m[k].clone(),
                integrator: i[k].clone(),
                gamma2: g[k],
                tau: ta[k],
                period_s: p[k],
                normalized: n[k],
                slip_count: sc[k],
                dissipation_ratio: dr[k],
            })
            .collect();
        Ok(Self { rows, failures })
    }

    /// `<dir>/spectra.parquet` and `failures.parquet`.
    pub fn read(dir: &Path) -> Result<Self, ReportError> {
        let t = read_parquet(&dir.join(schema::spectra::FILE), Some(&Self::COLUMNS))?;
        Self::from_tables(&t, FailedCase::read(dir)?)
    }

    /// Any row from a synthetic record?
    pub fn synthetic(&self) -> bool {
        self.rows.iter().any(|r| r.synthetic)
    }
}

/// Distinct values in order of first appearance.
pub fn distinct<T: PartialEq + Clone>(values: impl IntoIterator<Item = T>) -> Vec<T> {
    let mut out: Vec<T> = Vec::new();
    for v in values {
        if !out.contains(&v) {
            out.push(v);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failure_descriptions_parse_into_fields() {
        let f =
            FailedCase::new(3, "record R1, model elasto_plastic, gamma2 0.5, tau 0.1, period 0.25 s", "boom");
        assert_eq!(f.text("record"), Some("R1"));
        assert_eq!(f.text("model"), Some("elasto_plastic"));
        assert_eq!(f.number("period"), Some(0.25));
        assert_eq!(f.number("tau"), Some(0.1));
        assert_eq!(f.number("beta"), None);
        let v = FailedCase::new(0, "model coulomb, integrator exact", "x");
        assert_eq!(v.text("integrator"), Some("exact"));
    }

    #[test]
    fn grid_values_compare_with_a_relative_tolerance() {
        assert!(same(0.1, 0.1 + 1e-15));
        assert!(!same(0.1, 0.12));
        assert!(same(0.0, 0.0));
    }
}
