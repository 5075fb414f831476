//! `pipeline.toml`, 1:1: the raw schema of every table, with the paper's values as defaults.
//! [`crate::resolve`] validates it into a [`study::Plan`].

use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::PathBuf;
use study::RecordSelection;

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
    /// Sampling interval of the stored histories, s (events are always stored; 0: every step).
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

pub(crate) const PAPER_GAMMA2: [f64; 8] = [0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0];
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

/// One `[[frames.buildings]]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawFrameBuilding {
    /// Name in the tables.
    pub name: String,
    /// Floor masses, kg, lowest first.
    pub mass_kg: Vec<f64>,
    /// Relative storey stiffnesses, as many as masses.
    pub stiffness_profile: Vec<f64>,
    /// Bare fundamental period, s (the profile is scaled to it).
    pub fundamental_period_s: f64,
}

/// `[frames]`: shear buildings with a damper in every storey.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct RawFrames {
    /// The buildings.
    pub buildings: Vec<RawFrameBuilding>,
    /// Rayleigh damping ratio.
    pub xi: f64,
    /// The two Rayleigh modes, 1-based.
    pub rayleigh_modes: Vec<usize>,
    /// Damper models (elasto_plastic, damper_assembly).
    pub models: Vec<String>,
    /// γ² grid.
    pub gamma2: toml::Value,
    /// τ grid.
    pub tau: toml::Value,
    /// Slip distributions: `weight_above`, `uniform`.
    pub slip_distribution: Vec<String>,
    /// The optimum slip load's tolerance band (0.05: within 5 % of the minimum).
    pub optimum_band: f64,
}

impl Default for RawFrames {
    fn default() -> Self {
        let uniform = |name: &str, n: usize, t1: f64| RawFrameBuilding {
            name: name.into(),
            mass_kg: vec![1.0; n],
            stiffness_profile: vec![1.0; n],
            fundamental_period_s: t1,
        };
        Self {
            buildings: vec![uniform("3-storey", 3, 0.5), uniform("10-storey", 10, 1.2)],
            xi: 0.05,
            rayleigh_modes: vec![1, 2],
            models: vec!["elasto_plastic".into()],
            gamma2: list(&[1.0]),
            tau: list(&[0.02, 0.05, 0.1, 0.2, 0.5, 1.0]),
            slip_distribution: vec!["weight_above".into(), "uniform".into()],
            optimum_band: 0.05,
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
    /// `[frames]`.
    pub frames: RawFrames,
    /// `[report]`.
    pub report: RawReport,
}
