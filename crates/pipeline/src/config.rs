//! `pipeline.toml`: the raw schema (defaults are the paper's values) and its resolution into a
//! validated [`Plan`].

use crate::grid::expand;
use crate::stage::Stage;
use models::DamperKind;
use serde::{Deserialize, Serialize};
use serde_json::{Value as Json, json};
use solvers::Integrator;
use solvers::spectrum::PeakReading;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Why a configuration could not be used.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The IO error.
        source: std::io::Error,
    },
    /// Not valid TOML, or a value of the wrong type or an unknown key.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message (it names the line, the key and what was expected).
        message: String,
    },
    /// A value of the right type that makes no sense.
    #[error("{path}: `{key}`: {problem}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The TOML key, dotted (`spectra.periods_s`).
        key: String,
        /// What is wrong and what would be accepted.
        problem: String,
    },
}

/// `[physics]`: constants shared by every stage.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct RawPhysics {
    /// Frame mass m, kg.
    pub mass_kg: f64,
    /// Gravity g, m/s² (converts τ to a slip force and g to m/s²).
    pub g_mps2: f64,
    /// Viscous damping ratio ξ of the frame.
    pub xi: f64,
    /// Regularisation α of the friction slider, s/m.
    pub alpha_s_per_m: f64,
}

impl Default for RawPhysics {
    fn default() -> Self {
        Self { mass_kg: 1.0, g_mps2: 9.81, xi: 0.05, alpha_s_per_m: 100.0 }
    }
}

/// `[motions]`: which records, where, and the PGA they are scaled to.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct RawMotions {
    /// Directory of the AT2 files, relative to the config file.
    pub dir: String,
    /// The records: a list of file names, or one pattern matched against the names in `dir`
    /// (`"*.AT2"`; `*` and `?` wildcards, case-sensitive), taken in name order.
    pub records: RecordSelection,
    /// Run on the synthetic stand-in set when none of the records is present. Without it a
    /// listed record that is missing is an error. A file that changes `records` or `dir` does
    /// not inherit it from its `base`.
    pub synthetic_fallback: bool,
    /// Target peak ground acceleration, g.
    pub target_pga_g: f64,
}

/// `records = [...]` or `records = "*.AT2"`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum RecordSelection {
    /// File names, in this order.
    List(Vec<String>),
    /// Every file of the directory whose name matches, in name order.
    Pattern(String),
}

impl Default for RawMotions {
    fn default() -> Self {
        Self {
            dir: "ground_motions".into(),
            records: RecordSelection::List(vec![
                "RSN77_SFERN_PUL164.AT2".into(),
                "RSN1050_NORTHR_PAC175.AT2".into(),
                "RSN825_CAPEMEND_CPM000.AT2".into(),
                "RSN1601_DUZCE_ARE000.AT2".into(),
            ]),
            synthetic_fallback: false,
            target_pga_g: 0.36,
        }
    }
}

/// An integrator choice for one model: `{ method = "rk4", dt_s = 1e-4 }`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawIntegrator {
    /// `rk4`, `dopri5`, `rodas4`, `exact` or `newmark`.
    pub method: String,
    /// Step of the fixed-step methods, s.
    pub dt_s: Option<f64>,
    /// Relative tolerance of the adaptive methods.
    pub rtol: Option<f64>,
    /// Longest grid step of the exact method, s.
    pub max_step_s: Option<f64>,
}

/// `[validation]`: the paper's Figs 3–4 case.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct RawValidation {
    /// Frame ω, rad/s.
    pub omega_rad_s: f64,
    /// Slip force, N (the paper's τ = 0.4 read with g normalised to 1).
    pub slip_force_n: f64,
    /// γ² = k_b/k.
    pub gamma2: f64,
    /// Force amplitude A, N.
    pub force_amplitude_n: f64,
    /// Forcing frequency λ, rad/s.
    pub forcing_rad_s: f64,
    /// Duration, s.
    pub t_end_s: f64,
    /// Models to run.
    pub models: Vec<String>,
    /// Thinning of the stored histories, s (0 keeps every step).
    pub output_interval_s: f64,
    /// Integrator per model (defaults: exact where possible, rodas4 otherwise).
    pub integrators: BTreeMap<String, RawIntegrator>,
}

impl Default for RawValidation {
    fn default() -> Self {
        Self {
            omega_rad_s: 1.0,
            slip_force_n: 0.4,
            gamma2: 100.0,
            force_amplitude_n: 1.0,
            forcing_rad_s: 0.4,
            t_end_s: 100.0,
            models: ["friction_only", "damper_assembly", "elasto_plastic", "coulomb"]
                .map(String::from)
                .into(),
            output_interval_s: 0.02,
            integrators: BTreeMap::new(),
        }
    }
}

/// `[frequency_response.steady]`: how a steady state is recognised.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct RawSteady {
    /// Converged when the estimated distance of the envelope to its limit is below this,
    /// relative (the change per window, extrapolated over the windows still to come).
    pub rel_tol: f64,
    /// Consecutive cycles that must agree.
    pub window_cycles: u32,
    /// Cycles always run before testing.
    pub min_cycles: u32,
    /// Give up (row marked unconverged) after this many forcing cycles.
    pub max_cycles: u32,
    /// Jump ahead along a slowly decaying mode once the cycle-end states converge along it.
    pub extrapolate: bool,
}

impl Default for RawSteady {
    fn default() -> Self {
        Self { rel_tol: 1e-6, window_cycles: 3, min_cycles: 6, max_cycles: 10_000, extrapolate: true }
    }
}

fn range(min: f64, max: f64, count: i64, log: bool) -> toml::Value {
    let mut t = toml::Table::new();
    t.insert("min".into(), min.into());
    t.insert("max".into(), max.into());
    t.insert("count".into(), count.into());
    t.insert("spacing".into(), (if log { "log" } else { "linear" }).into());
    toml::Value::Table(t)
}

fn list(v: &[f64]) -> toml::Value {
    toml::Value::Array(v.iter().map(|&x| x.into()).collect())
}

const PAPER_GAMMA2: [f64; 8] = [0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0];
const PAPER_TAU: [f64; 7] = [0.02, 0.04, 0.06, 0.08, 0.10, 0.12, 0.14];

/// `[frequency_response]`: Figs 5–6.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct RawFrequencyResponse {
    /// Force amplitude A, N.
    pub force_amplitude_n: f64,
    /// Forcing frequency λ, rad/s; the frame's ω = λ/β.
    pub forcing_rad_s: f64,
    /// β = λ/ω grid.
    pub beta: toml::Value,
    /// γ² grid.
    pub gamma2: toml::Value,
    /// τ grid (f_s = τ m g).
    pub tau: toml::Value,
    /// Models to run.
    pub models: Vec<String>,
    /// Steady-state detection.
    pub steady: RawSteady,
    /// Integrator per model.
    pub integrators: BTreeMap<String, RawIntegrator>,
}

impl Default for RawFrequencyResponse {
    fn default() -> Self {
        Self {
            force_amplitude_n: 1.0,
            forcing_rad_s: 10.0,
            beta: range(0.05, 10.0, 200, true),
            gamma2: list(&PAPER_GAMMA2),
            tau: list(&PAPER_TAU),
            models: ["friction_only", "damper_assembly", "elasto_plastic"].map(String::from).into(),
            steady: RawSteady::default(),
            integrators: BTreeMap::new(),
        }
    }
}

/// `[spectra]`: Figs 8–11.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct RawSpectra {
    /// Period grid, s.
    pub periods_s: toml::Value,
    /// γ² grid.
    pub gamma2: toml::Value,
    /// τ grid.
    pub tau: toml::Value,
    /// Models to run.
    pub models: Vec<String>,
    /// Sub-step the bare frame's spectrum (the normaliser) to at most this fraction of the
    /// period (matters only for the `samples` peak reading).
    pub max_step_fraction: f64,
    /// `continuous` (the true maximum inside a step) or `samples` (at grid instants).
    pub peak: String,
    /// Integrator per model.
    pub integrators: BTreeMap<String, RawIntegrator>,
}

impl Default for RawSpectra {
    fn default() -> Self {
        Self {
            periods_s: range(0.05, 5.0, 100, true),
            gamma2: list(&PAPER_GAMMA2),
            tau: list(&PAPER_TAU),
            models: ["damper_assembly", "elasto_plastic"].map(String::from).into(),
            max_step_fraction: 0.1,
            peak: "continuous".into(),
            integrators: BTreeMap::new(),
        }
    }
}

/// `[report]`: which slices of the grids the figures show.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct RawReport {
    /// γ² of Fig. 5 (every τ).
    pub fig05_gamma2: f64,
    /// γ² values of Fig. 6.
    pub fig06_gamma2: Vec<f64>,
    /// τ values of Fig. 6.
    pub fig06_tau: Vec<f64>,
    /// Records drawn in the figures with one panel row per record (Figs 7–11): the first this
    /// many, in table order; the tables keep every record.
    pub figure_records: usize,
    /// γ² of Figs 8, 9, 10, 11 (one figure each).
    pub spectra_gamma2: Vec<f64>,
}

impl Default for RawReport {
    fn default() -> Self {
        Self {
            fig05_gamma2: 1.0,
            fig06_gamma2: vec![0.5, 1.0, 2.0],
            fig06_tau: vec![0.04, 0.10],
            spectra_gamma2: vec![0.25, 0.5, 1.0, 2.0],
            figure_records: 4,
        }
    }
}

/// `pipeline.toml`, 1:1. Every table and key is optional; missing ones take the paper's values.
/// A top-level `base = "other.toml"` (relative to this file) starts from that file instead.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct RawConfig {
    /// A configuration this one overrides, key by key.
    pub base: Option<String>,
    /// `[physics]`.
    pub physics: RawPhysics,
    /// `[motions]`.
    pub motions: RawMotions,
    /// `[validation]`.
    pub validation: RawValidation,
    /// `[frequency_response]`.
    pub frequency_response: RawFrequencyResponse,
    /// `[spectra]`.
    pub spectra: RawSpectra,
    /// `[report]`.
    pub report: RawReport,
}

/// Resolved `[physics]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Physics {
    /// kg.
    pub mass_kg: f64,
    /// m/s².
    pub g_mps2: f64,
    /// −.
    pub xi: f64,
    /// s/m.
    pub alpha_s_per_m: f64,
}

/// Resolved `[motions]`.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionsPlan {
    /// The directory as written in the config (for messages and manifests).
    pub dir_as_written: String,
    /// The directory, joined to the config file's directory.
    pub dir: PathBuf,
    /// The selection as written (what the fingerprint records: the files themselves are inputs).
    pub selection: RecordSelection,
    /// File names: the list, or the pattern's matches in `dir` in name order.
    pub records: Vec<String>,
    /// Run on the synthetic set when no record is present (else a missing record is an error).
    pub synthetic_fallback: bool,
    /// g.
    pub target_pga_g: f64,
}

/// Resolved `[validation]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidationPlan {
    /// rad/s.
    pub omega_rad_s: f64,
    /// N.
    pub slip_force_n: f64,
    /// −.
    pub gamma2: f64,
    /// N.
    pub force_amplitude_n: f64,
    /// rad/s.
    pub forcing_rad_s: f64,
    /// s.
    pub t_end_s: f64,
    /// Models with their integrators, in the order given.
    pub models: Vec<(DamperKind, Integrator)>,
    /// s.
    pub output_interval_s: f64,
}

/// Resolved `[frequency_response.steady]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteadyPlan {
    /// Relative tolerance on the cycle peak.
    pub rel_tol: f64,
    /// Cycles that must agree.
    pub window_cycles: u32,
    /// Cycles run before testing.
    pub min_cycles: u32,
    /// Cap on cycles.
    pub max_cycles: u32,
    /// Jump to the fixed point of the fitted cycle map (Poincaré extrapolation)?
    pub extrapolate: bool,
}

/// Resolved `[frequency_response]`.
#[derive(Clone, Debug, PartialEq)]
pub struct FrequencyPlan {
    /// N.
    pub force_amplitude_n: f64,
    /// rad/s.
    pub forcing_rad_s: f64,
    /// β points.
    pub beta: Vec<f64>,
    /// γ² points.
    pub gamma2: Vec<f64>,
    /// τ points.
    pub tau: Vec<f64>,
    /// Models with their integrators.
    pub models: Vec<(DamperKind, Integrator)>,
    /// Steady-state detection.
    pub steady: SteadyPlan,
}

/// Resolved `[spectra]`.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectraPlan {
    /// s.
    pub periods_s: Vec<f64>,
    /// γ² points.
    pub gamma2: Vec<f64>,
    /// τ points.
    pub tau: Vec<f64>,
    /// Models with their integrators.
    pub models: Vec<(DamperKind, Integrator)>,
    /// Sub-steps of the bare frame's spectrum ≤ this fraction of the period.
    pub max_step_fraction: f64,
    /// Peak reading.
    pub peak: PeakReading,
}

/// Resolved `[report]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportPlan {
    /// γ² of Fig. 5.
    pub fig05_gamma2: f64,
    /// γ² of Fig. 6.
    pub fig06_gamma2: Vec<f64>,
    /// τ of Fig. 6.
    pub fig06_tau: Vec<f64>,
    /// γ² of Figs 8–11.
    pub spectra_gamma2: Vec<f64>,
    /// Records drawn in Figs 7–11 (the first this many).
    pub figure_records: usize,
}

/// The validated study.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The config file this came from (as given).
    pub config_path: PathBuf,
    /// `[physics]`.
    pub physics: Physics,
    /// `[motions]`.
    pub motions: MotionsPlan,
    /// `[validation]`.
    pub validation: ValidationPlan,
    /// `[frequency_response]`.
    pub frequency_response: FrequencyPlan,
    /// `[spectra]`.
    pub spectra: SpectraPlan,
    /// `[report]`.
    pub report: ReportPlan,
}

/// Merge `over` into `base`, key by key (tables recursively; other values replaced).
fn merge(base: &mut toml::Table, over: toml::Table) {
    for (k, v) in over {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

/// The names of the files in `dir` that match `pattern`, in name order (empty if `dir` is absent).
fn matching_files(dir: &Path, pattern: &str) -> Result<Vec<String>, String> {
    if pattern.contains('/') || pattern.contains('\\') {
        return Err(format!("\"{pattern}\" is matched against file names in `dir`: no directory separators"));
    }
    let p = glob::Pattern::new(pattern).map_err(|e| format!("\"{pattern}\" is not a valid pattern: {e}"))?;
    let Ok(entries) = std::fs::read_dir(dir) else { return Ok(Vec::new()) };
    let mut names: Vec<String> = entries
        .flatten()
        .filter(|e| e.path().is_file())
        .filter_map(|e| e.file_name().to_str().map(str::to_string))
        .filter(|n| p.matches(n))
        .collect();
    names.sort();
    Ok(names)
}

fn load_table(path: &Path, depth: u32) -> Result<toml::Table, ConfigError> {
    let text =
        std::fs::read_to_string(path).map_err(|source| ConfigError::Read { path: path.into(), source })?;
    let mut table: toml::Table = toml::from_str(&text)
        .map_err(|e| ConfigError::Parse { path: path.into(), message: e.to_string() })?;
    if let Some(base) = table.remove("base") {
        let Some(b) = base.as_str() else {
            return Err(ConfigError::Invalid {
                path: path.into(),
                key: "base".into(),
                problem: "expected a file name".into(),
            });
        };
        if depth > 8 {
            return Err(ConfigError::Invalid {
                path: path.into(),
                key: "base".into(),
                problem: "more than 8 levels of base files (a cycle?)".into(),
            });
        }
        let base_path = path.parent().unwrap_or(Path::new(".")).join(b);
        let mut merged = load_table(&base_path, depth + 1)?;
        // The synthetic fallback belongs to the record list it was written beside: a file that
        // names its own records (or directory) must opt in itself.
        if let Some(toml::Value::Table(m)) = table.get_mut("motions")
            && (m.contains_key("records") || m.contains_key("dir"))
            && !m.contains_key("synthetic_fallback")
        {
            m.insert("synthetic_fallback".into(), toml::Value::Boolean(false));
        }
        merge(&mut merged, table);
        table = merged;
    }
    Ok(table)
}

impl RawConfig {
    /// Read `path` (following `base`), with the paper's values for everything not given.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let table = load_table(path, 0)?;
        let raw: RawConfig = toml::Table::try_into(table)
            .map_err(|e| ConfigError::Parse { path: path.into(), message: e.to_string() })?;
        Ok(raw)
    }

    /// Validate and expand. `path` is the file this came from: relative directories are joined
    /// to its directory, and every error names it with the offending key.
    pub fn resolve(&self, path: &Path) -> Result<Plan, ConfigError> {
        let bad =
            |key: &str, problem: String| ConfigError::Invalid { path: path.into(), key: key.into(), problem };
        let positive = |key: &str, v: f64| {
            if v > 0.0 && v.is_finite() {
                Ok(v)
            } else {
                Err(bad(key, format!("{v} must be a finite number > 0")))
            }
        };
        let p = &self.physics;
        let physics = Physics {
            mass_kg: positive("physics.mass_kg", p.mass_kg)?,
            g_mps2: positive("physics.g_mps2", p.g_mps2)?,
            xi: if (0.0..1.0).contains(&p.xi) {
                p.xi
            } else {
                return Err(bad("physics.xi", format!("{} must be in [0, 1)", p.xi)));
            },
            alpha_s_per_m: positive("physics.alpha_s_per_m", p.alpha_s_per_m)?,
        };
        let m = &self.motions;
        let config_dir = path.parent().unwrap_or(Path::new("."));
        let dir = config_dir.join(&m.dir);
        let records = match &m.records {
            RecordSelection::List(l) if l.is_empty() => {
                return Err(bad("motions.records", "the list is empty; name at least one AT2 file".into()));
            }
            RecordSelection::List(l) => l.clone(),
            RecordSelection::Pattern(p) => matching_files(&dir, p).map_err(|e| bad("motions.records", e))?,
        };
        let motions = MotionsPlan {
            dir_as_written: m.dir.clone(),
            dir,
            selection: m.records.clone(),
            records,
            synthetic_fallback: m.synthetic_fallback,
            target_pga_g: positive("motions.target_pga_g", m.target_pga_g)?,
        };
        let grid = |key: &str, v: &toml::Value| -> Result<Vec<f64>, ConfigError> {
            let g = expand(v).map_err(|e| bad(key, e))?;
            if let Some(x) = g.iter().find(|x| !(**x > 0.0 && x.is_finite())) {
                return Err(bad(key, format!("{x} is not a finite number > 0")));
            }
            Ok(g)
        };
        let models = |key: &str,
                      names: &[String],
                      settings: &BTreeMap<String, RawIntegrator>,
                      steady_rtol: Option<f64>| {
            let mut out = Vec::new();
            if names.is_empty() {
                return Err(bad(key, "no models: name at least one".into()));
            }
            for (i, n) in names.iter().enumerate() {
                let kind: DamperKind = n.parse().map_err(|e| bad(&format!("{key}[{i}]"), e))?;
                // steady-state runs of the regularised models: DOPRI5/RODAS4 switching (they are
                // stiff only while slipping; most cycles are smooth) at the tolerance given
                let integ = match steady_rtol {
                    Some(t) if kind.is_regularised() => Integrator::Auto { rtol: steady_rtol_for(kind, t) },
                    _ => Integrator::default_for(kind),
                };
                out.push((kind, integ));
            }
            let ikey = key.replace("models", "integrators");
            for (name, raw) in settings {
                let kind: DamperKind = name.parse().map_err(|e| bad(&format!("{ikey}.{name}"), e))?;
                let integ = Integrator::from_parts(&raw.method, raw.dt_s, raw.rtol, raw.max_step_s)
                    .map_err(|e| bad(&format!("{ikey}.{name}.method"), e))?;
                for (key_s, v) in [("dt_s", raw.dt_s), ("rtol", raw.rtol), ("max_step_s", raw.max_step_s)] {
                    if let Some(v) = v {
                        positive(&format!("{ikey}.{name}.{key_s}"), v)?;
                    }
                }
                for slot in out.iter_mut().filter(|(k, _)| *k == kind) {
                    slot.1 = integ;
                }
            }
            Ok(out)
        };
        let v = &self.validation;
        let validation = ValidationPlan {
            omega_rad_s: positive("validation.omega_rad_s", v.omega_rad_s)?,
            slip_force_n: positive("validation.slip_force_n", v.slip_force_n)?,
            gamma2: positive("validation.gamma2", v.gamma2)?,
            force_amplitude_n: positive("validation.force_amplitude_n", v.force_amplitude_n)?,
            forcing_rad_s: positive("validation.forcing_rad_s", v.forcing_rad_s)?,
            t_end_s: positive("validation.t_end_s", v.t_end_s)?,
            models: models("validation.models", &v.models, &v.integrators, None)?,
            output_interval_s: if v.output_interval_s >= 0.0 {
                v.output_interval_s
            } else {
                return Err(bad("validation.output_interval_s", "must be >= 0".into()));
            },
        };
        let f = &self.frequency_response;
        let st = &f.steady;
        if !(st.rel_tol >= 1e-12 && st.rel_tol < 1.0) {
            return Err(bad(
                "frequency_response.steady.rel_tol",
                format!("{} is outside [1e-12, 1): the integrators run at a tenth of it", st.rel_tol),
            ));
        }
        if st.max_cycles < st.min_cycles || st.window_cycles == 0 {
            return Err(bad(
                "frequency_response.steady",
                "need window_cycles >= 1 and max_cycles >= min_cycles".into(),
            ));
        }
        let frequency_response = FrequencyPlan {
            force_amplitude_n: positive("frequency_response.force_amplitude_n", f.force_amplitude_n)?,
            forcing_rad_s: positive("frequency_response.forcing_rad_s", f.forcing_rad_s)?,
            beta: grid("frequency_response.beta", &f.beta)?,
            gamma2: grid("frequency_response.gamma2", &f.gamma2)?,
            tau: grid("frequency_response.tau", &f.tau)?,
            models: models("frequency_response.models", &f.models, &f.integrators, Some(st.rel_tol))?,
            steady: SteadyPlan {
                rel_tol: positive("frequency_response.steady.rel_tol", st.rel_tol)?,
                window_cycles: st.window_cycles,
                min_cycles: st.min_cycles,
                max_cycles: st.max_cycles,
                extrapolate: st.extrapolate,
            },
        };
        let s = &self.spectra;
        let spectra = SpectraPlan {
            periods_s: grid("spectra.periods_s", &s.periods_s)?,
            gamma2: grid("spectra.gamma2", &s.gamma2)?,
            tau: grid("spectra.tau", &s.tau)?,
            models: models("spectra.models", &s.models, &s.integrators, None)?,
            max_step_fraction: match s.max_step_fraction {
                x if x > 0.0 && x <= 0.5 => x,
                x => return Err(bad("spectra.max_step_fraction", format!("{x} must be in (0, 0.5]"))),
            },
            peak: match s.peak.as_str() {
                "continuous" => PeakReading::Continuous,
                "samples" => PeakReading::Samples,
                other => {
                    return Err(bad(
                        "spectra.peak",
                        format!("\"{other}\": expected \"continuous\" or \"samples\""),
                    ));
                }
            },
        };
        let r = &self.report;
        let report = ReportPlan {
            fig05_gamma2: r.fig05_gamma2,
            fig06_gamma2: r.fig06_gamma2.clone(),
            fig06_tau: r.fig06_tau.clone(),
            spectra_gamma2: r.spectra_gamma2.clone(),
            figure_records: if r.figure_records > 0 {
                r.figure_records
            } else {
                return Err(bad("report.figure_records", "must be at least 1".into()));
            },
        };
        Ok(Plan {
            config_path: path.into(),
            physics,
            motions,
            validation,
            frequency_response,
            spectra,
            report,
        })
    }
}

fn integ_json(models: &[(DamperKind, Integrator)]) -> Json {
    Json::Array(
        models
            .iter()
            .map(|(k, i)| {
                let settings = match i {
                    Integrator::Rk4 { dt_s } | Integrator::Newmark { dt_s } => json!({ "dt_s": dt_s }),
                    Integrator::Dopri5 { rtol }
                    | Integrator::Rodas4 { rtol }
                    | Integrator::Rodas3 { rtol }
                    | Integrator::Ros3 { rtol }
                    | Integrator::Auto { rtol } => {
                        json!({ "rtol": rtol })
                    }
                    Integrator::Exact { max_step_s } => json!({ "max_step_s": max_step_s }),
                };
                json!({ "model": k.as_str(), "integrator": i.name(), "settings": settings })
            })
            .collect(),
    )
}

impl Plan {
    /// Read and resolve a config file.
    pub fn load(path: &Path) -> Result<Plan, ConfigError> {
        RawConfig::load(path)?.resolve(path)
    }

    /// The resolved tables a stage depends on, as canonical JSON (the stage fingerprint hashes
    /// this: comments, formatting and other tables do not count).
    pub fn stage_params(&self, stage: Stage) -> Json {
        let mut out = serde_json::Map::new();
        for table in stage.tables() {
            out.insert((*table).into(), self.table_json(table));
        }
        Json::Object(out)
    }

    fn table_json(&self, table: &str) -> Json {
        match table {
            "physics" => {
                let p = &self.physics;
                json!({ "mass_kg": p.mass_kg, "g_mps2": p.g_mps2, "xi": p.xi, "alpha_s_per_m": p.alpha_s_per_m })
            }
            "motions" => {
                let m = &self.motions;
                json!({ "dir": m.dir_as_written, "records": m.selection, "synthetic_fallback": m.synthetic_fallback,
                        "target_pga_g": m.target_pga_g })
            }
            "validation" => {
                let v = &self.validation;
                json!({ "omega_rad_s": v.omega_rad_s, "slip_force_n": v.slip_force_n, "gamma2": v.gamma2,
                        "force_amplitude_n": v.force_amplitude_n, "forcing_rad_s": v.forcing_rad_s,
                        "t_end_s": v.t_end_s, "models": integ_json(&v.models), "output_interval_s": v.output_interval_s })
            }
            "frequency_response" => {
                let f = &self.frequency_response;
                json!({ "force_amplitude_n": f.force_amplitude_n, "forcing_rad_s": f.forcing_rad_s,
                        "beta": f.beta, "gamma2": f.gamma2, "tau": f.tau, "models": integ_json(&f.models),
                        "steady": { "rel_tol": f.steady.rel_tol, "window_cycles": f.steady.window_cycles,
                                    "min_cycles": f.steady.min_cycles, "max_cycles": f.steady.max_cycles,
                                    "extrapolate": f.steady.extrapolate } })
            }
            "spectra" => {
                let s = &self.spectra;
                json!({ "periods_s": s.periods_s, "gamma2": s.gamma2, "tau": s.tau, "models": integ_json(&s.models),
                        "max_step_fraction": s.max_step_fraction,
                        "peak": match s.peak { PeakReading::Continuous => "continuous", PeakReading::Samples => "samples" } })
            }
            "report" => {
                let r = &self.report;
                json!({ "fig05_gamma2": r.fig05_gamma2, "fig06_gamma2": r.fig06_gamma2, "fig06_tau": r.fig06_tau,
                        "spectra_gamma2": r.spectra_gamma2, "figure_records": r.figure_records })
            }
            _ => Json::Null,
        }
    }

    /// All resolved tables (for the archive's top-level manifest).
    pub fn all_params(&self) -> Json {
        let mut out = serde_json::Map::new();
        for t in ["physics", "motions", "validation", "frequency_response", "spectra", "report"] {
            out.insert(t.into(), self.table_json(t));
        }
        Json::Object(out)
    }
}

/// The default rtol of a regularised model's steady-state runs for the test tolerance `rel_tol`:
/// the integrator's error must sit below what the test measures (it extrapolates from the
/// changes per window). Measured on the full paper grid against a rel_tol 1e-8 / rtol 1e-9
/// reference: damper_assembly rows stay within 4e-6 at rel_tol/3 (as at /10, 20 % faster);
/// friction_only near resonance needs rel_tol/10 (7e-6; at /5 and /3 a few rows land 1.2e-5
/// and 1.4e-5 off, on step patterns that lock in differently).
pub fn steady_rtol_for(kind: DamperKind, rel_tol: f64) -> f64 {
    if kind == DamperKind::FrictionOnly { rel_tol / 10.0 } else { rel_tol / 3.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn resolve(text: &str) -> Result<Plan, ConfigError> {
        let raw: RawConfig = toml::from_str(text)
            .map_err(|e| ConfigError::Parse { path: "t.toml".into(), message: e.to_string() })?;
        raw.resolve(Path::new("dir/t.toml"))
    }

    #[test]
    fn an_empty_file_is_the_papers_study() {
        let p = resolve("").expect("defaults are valid");
        assert_eq!(p.frequency_response.beta.len(), 200);
        assert_eq!(p.spectra.periods_s.len(), 100);
        assert_eq!(p.spectra.gamma2, PAPER_GAMMA2.to_vec());
        assert_eq!(p.motions.dir, Path::new("dir/ground_motions"));
        assert_eq!(p.validation.models.len(), 4);
        // tied to steady.rel_tol = 1e-6: friction_only at a tenth, damper_assembly at a third
        assert_eq!(
            p.frequency_response.models[0],
            (DamperKind::FrictionOnly, Integrator::Auto { rtol: 1e-7 })
        );
        assert_eq!(
            p.frequency_response.models[1],
            (DamperKind::DamperAssembly, Integrator::Auto { rtol: 1e-6 / 3.0 })
        );
        assert_eq!(p.spectra.models[0], (DamperKind::DamperAssembly, Integrator::Rodas4 { rtol: 1e-4 }));
    }

    #[test]
    fn errors_name_the_key() {
        let e = resolve("[spectra]\ntau = [0.1, -2]\n").expect_err("negative tau").to_string();
        assert!(e.contains("`spectra.tau`") && e.contains("-2"), "{e}");
        let e = resolve("[spectra]\nmodels = [\"maxwell\"]\n").expect_err("bad model").to_string();
        assert!(e.contains("spectra.models[0]") && e.contains("elasto_plastic"), "{e}");
        let e = resolve("[spectra.integrators.damper_assembly]\nmethod = \"euler\"\n")
            .expect_err("bad")
            .to_string();
        assert!(e.contains("spectra.integrators.damper_assembly.method") && e.contains("rodas4"), "{e}");
        let e = resolve("[physics]\nxi = 1.5\n").expect_err("xi").to_string();
        assert!(e.contains("physics.xi"), "{e}");
        let e = resolve("[physics]\nmass = 1.0\n").expect_err("unknown key").to_string();
        assert!(e.contains("mass") && e.contains("mass_kg"), "{e}");
        let e = resolve("[frequency_response]\nbeta = { min = 0, max = 1, count = 5, spacing = \"log\" }\n")
            .expect_err("log from 0")
            .to_string();
        assert!(e.contains("frequency_response.beta") && e.contains("min > 0"), "{e}");
    }

    #[test]
    fn integrators_can_be_chosen_per_model() {
        let p =
            resolve("[spectra.integrators.damper_assembly]\nmethod = \"rk4\"\ndt_s = 1e-4\n").expect("valid");
        assert_eq!(p.spectra.models[0], (DamperKind::DamperAssembly, Integrator::Rk4 { dt_s: 1e-4 }));
        assert_eq!(p.spectra.models[1].1, Integrator::Exact { max_step_s: None });
    }

    #[test]
    fn stage_params_ignore_other_tables() {
        let a = resolve("").expect("valid");
        let b = resolve("[spectra]\ntau = [0.5]\n").expect("valid");
        assert_eq!(a.stage_params(Stage::Validation), b.stage_params(Stage::Validation));
        assert_ne!(a.stage_params(Stage::Spectra), b.stage_params(Stage::Spectra));
    }

    #[test]
    fn records_may_be_a_pattern_over_the_directory_in_name_order() {
        let dir = tempfile::tempdir().expect("tempdir");
        std::fs::create_dir_all(dir.path().join("gm")).expect("mkdir");
        for f in ["b.AT2", "a.AT2", "c.at2", "notes.txt"] {
            std::fs::write(dir.path().join("gm").join(f), "x").expect("write");
        }
        let cfg = dir.path().join("c.toml");
        std::fs::write(&cfg, "[motions]\ndir = \"gm\"\nrecords = \"*.AT2\"\n").expect("write");
        let p = Plan::load(&cfg).expect("valid");
        assert_eq!(p.motions.records, ["a.AT2", "b.AT2"], "name order, case-sensitive");
        assert_eq!(p.stage_params(Stage::Motions)["motions"]["records"], json!("*.AT2"));
        std::fs::write(&cfg, "[motions]\ndir = \"gm\"\nrecords = \"gm/*.AT2\"\n").expect("write");
        let e = Plan::load(&cfg).expect_err("a path").to_string();
        assert!(e.contains("motions.records") && e.contains("separators"), "{e}");
    }

    #[test]
    fn a_config_with_its_own_records_does_not_inherit_the_synthetic_fallback() {
        let dir = tempfile::tempdir().expect("tempdir");
        std::fs::write(dir.path().join("a.toml"), "[motions]\nsynthetic_fallback = true\n").expect("write");
        let write = |name: &str, body: &str| {
            std::fs::write(dir.path().join(name), format!("base = \"a.toml\"\n{body}")).expect("write")
        };
        write("same.toml", "[physics]\nxi = 0.03\n");
        write("own.toml", "[motions]\nrecords = [\"mine.AT2\"]\n");
        write("own_dir.toml", "[motions]\ndir = \"elsewhere\"\n");
        write("opted.toml", "[motions]\nrecords = [\"mine.AT2\"]\nsynthetic_fallback = true\n");
        let fallback = |f: &str| Plan::load(&dir.path().join(f)).expect("valid").motions.synthetic_fallback;
        assert!(fallback("same.toml"), "the base's record list, the base's fallback");
        assert!(!fallback("own.toml") && !fallback("own_dir.toml"), "own records: no inherited fallback");
        assert!(fallback("opted.toml"));
        assert!(!RawConfig::default().motions.synthetic_fallback, "off unless asked for");
    }

    #[test]
    fn base_files_are_overridden_key_by_key() {
        let dir = tempfile::tempdir().expect("tempdir");
        std::fs::write(dir.path().join("a.toml"), "[physics]\nxi = 0.02\nmass_kg = 3.0\n").expect("write");
        std::fs::write(dir.path().join("b.toml"), "base = \"a.toml\"\n[physics]\nxi = 0.03\n")
            .expect("write");
        let p = Plan::load(&dir.path().join("b.toml")).expect("valid");
        assert_eq!((p.physics.xi, p.physics.mass_kg), (0.03, 3.0));
    }
}

#[cfg(test)]
mod shipped {
    use super::*;

    fn workspace() -> PathBuf {
        let dir = std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo test sets CARGO_MANIFEST_DIR");
        PathBuf::from(dir).join("../..")
    }

    #[test]
    fn the_shipped_pipeline_toml_states_the_defaults() {
        // pipeline.toml documents every key; it must say exactly what the code defaults to.
        let path = workspace().join("pipeline.toml");
        let shipped = Plan::load(&path).expect("pipeline.toml resolves");
        let mut defaults = RawConfig::default().resolve(&path).expect("defaults resolve");
        // except the one key the shipped file sets on purpose: its own record list may fall back
        // to the synthetic set (a user's config must opt in)
        assert!(shipped.motions.synthetic_fallback && !defaults.motions.synthetic_fallback);
        defaults.motions.synthetic_fallback = true;
        assert_eq!(shipped, defaults);
    }

    #[test]
    fn the_shared_records_config_resolves() {
        let p = Plan::load(&workspace().join("configs/shared_records.toml")).expect("resolves");
        assert!(!p.motions.synthetic_fallback, "a missing shared record must be an error");
        assert_eq!(p.motions.records.len(), 4);
        assert!(p.motions.dir.ends_with("shared/ground_motions"));
        assert_eq!(p.spectra.periods_s.len(), 100, "the rest comes from the base file");
    }
}
