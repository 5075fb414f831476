//! The resolved plan of every stage: validated values with units in their names, grids
//! expanded. Serialising a stage's plan is its parameter fingerprint (`pipeline::stage_params`),
//! so every field that changes results is serialised; the two that are not (`MotionsPlan::dir`,
//! `MotionsPlan::records`) are covered by other fields and by the input files' hashes.

use crate::names::{DamperKind, Integrator, PeakReading};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// `[physics]`: the frame and slider constants every stage shares.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Physics {
    /// Frame mass m, kg.
    pub mass_kg: f64,
    /// Gravity, m/s² (converts τ to a slip force, f_s = τ m g, and g to m/s²).
    pub g_mps2: f64,
    /// Viscous damping ratio ξ of the frame.
    pub xi: f64,
    /// Regularisation α of the slider, s/m.
    pub alpha_s_per_m: f64,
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

/// `[motions]`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MotionsPlan {
    /// The directory as written in the config (what the fingerprint records).
    #[serde(rename = "dir")]
    pub dir_as_written: String,
    /// The directory, joined to the config file's directory (a path on this machine: not in
    /// the fingerprint).
    #[serde(skip)]
    pub dir: PathBuf,
    /// The selection as written.
    #[serde(rename = "records")]
    pub selection: RecordSelection,
    /// File names: the list, or the pattern's matches in `dir` in name order (the files
    /// themselves are the stage's inputs, hashed into its fingerprint).
    #[serde(skip)]
    pub records: Vec<String>,
    /// Run on the synthetic set when no record is present (else a missing record is an error).
    pub synthetic_fallback: bool,
    /// Target PGA, g.
    pub target_pga_g: f64,
}

/// A model and the integrator the config chose for it (`None`: the stage's default, which
/// the numerics decide and the tables name in their `integrator` column).
pub type ModelChoice = (DamperKind, Option<Integrator>);

/// `[validation]`: the paper's validation case (Figs 3–4).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ValidationPlan {
    /// Frame ω, rad/s.
    pub omega_rad_s: f64,
    /// f_s, N.
    pub slip_force_n: f64,
    /// γ² = k_b / k.
    pub gamma2: f64,
    /// Force amplitude A, N.
    pub force_amplitude_n: f64,
    /// Forcing frequency λ, rad/s.
    pub forcing_rad_s: f64,
    /// Duration from rest, s.
    pub t_end_s: f64,
    /// Models with their integrators, in the order given.
    pub models: Vec<ModelChoice>,
    /// Spacing of the stored histories, s.
    pub output_interval_s: f64,
}

/// `[frequency_response.steady]`: when a run from rest has reached its steady state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SteadyPlan {
    /// Relative tolerance on the cycle peak's distance to its limit.
    pub rel_tol: f64,
    /// Cycles per window.
    pub window_cycles: u32,
    /// Cycles run before testing.
    pub min_cycles: u32,
    /// Cap on cycles.
    pub max_cycles: u32,
    /// Jump to the fixed point of the fitted cycle map (Poincaré extrapolation)?
    pub extrapolate: bool,
}

/// `[frequency_response]` (Figs 5–6).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrequencyPlan {
    /// Force amplitude A, N.
    pub force_amplitude_n: f64,
    /// Forcing frequency λ, rad/s (the frame's ω = λ/β).
    pub forcing_rad_s: f64,
    /// β points.
    pub beta: Vec<f64>,
    /// γ² points.
    pub gamma2: Vec<f64>,
    /// τ points.
    pub tau: Vec<f64>,
    /// Models with their integrators.
    pub models: Vec<ModelChoice>,
    /// Steady-state detection.
    pub steady: SteadyPlan,
}

/// `[spectra]` (Figs 8–11).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpectraPlan {
    /// Frame periods, s.
    pub periods_s: Vec<f64>,
    /// γ² points.
    pub gamma2: Vec<f64>,
    /// τ points.
    pub tau: Vec<f64>,
    /// Models with their integrators.
    pub models: Vec<ModelChoice>,
    /// Sub-steps of the bare frame's spectrum ≤ this fraction of the period.
    pub max_step_fraction: f64,
    /// Peak reading.
    pub peak: PeakReading,
}

/// One `[[frames.buildings]]`: a shear building by its masses, relative storey stiffnesses
/// and bare fundamental period.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrameBuildingPlan {
    /// Name in the tables.
    pub name: String,
    /// Floor masses, kg, lowest floor first.
    pub mass_kg: Vec<f64>,
    /// Relative storey stiffnesses (as many as masses), scaled so that the bare T₁ is
    /// `fundamental_period_s`.
    pub stiffness_profile: Vec<f64>,
    /// The bare frame's fundamental period, s.
    pub fundamental_period_s: f64,
}

/// `[frames]`: shear buildings with a friction damper in every storey, under the motions
/// stage's records.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FramesPlan {
    /// The buildings, in the order given.
    pub buildings: Vec<FrameBuildingPlan>,
    /// Rayleigh damping ratio ξ at the two modes.
    pub xi: f64,
    /// The bare-frame modes (1-based) Rayleigh damping puts ξ at; each capped at a building's N.
    pub rayleigh_modes: (usize, usize),
    /// Damper models (elastic, the bare frame, is always run as the reference).
    pub models: Vec<DamperKind>,
    /// γ² = k_b,i / k_i points.
    pub gamma2: Vec<f64>,
    /// τ points (slip load per unit weight).
    pub tau: Vec<f64>,
    /// Slip distributions by name (`weight_above`, `uniform`).
    pub slip_distribution: Vec<String>,
    /// The optimum slip load's band: τ within this fraction of the minimum roof displacement.
    pub optimum_band: f64,
}

/// `[report]`: which slices of the grids the figures show.
#[derive(Clone, Debug, PartialEq, Serialize)]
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
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    /// The config file this came from (as given; not in any fingerprint).
    #[serde(skip)]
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
    /// `[frames]`.
    pub frames: FramesPlan,
    /// `[report]`.
    pub report: ReportPlan,
}
