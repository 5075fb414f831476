//! The paper's Figs 1 and 3–11 and the analysis stage's figures, one function each; each writes
//! one SVG file into a directory and returns a [`Figure`] (the SVG text, a title and a caption
//! for the page).
//!
//! File names are stable contracts ([`FIG01`], [`FIG03`] … [`FIG07`], [`spectra_file_name`],
//! the validation case's energy balance [`VALIDATION_ENERGY`], and the analysis figures
//! [`NO_SLIP_THRESHOLD`], [`OPTIMAL_SLIP`], [`MODEL_AGREEMENT`],
//! [`DISSIPATION_RATIO`], the shear buildings' [`FRAME_PROFILES`] and [`FRAME_SLIP_LOAD`], named by content since the spectra figures' numbers follow the
//! `[report]` list). Every
//! function takes a `setup` line (the parameters that produced the table, as the caller wants
//! them shown; may be empty): it is printed under the figure title and in the caption.

mod analysis;
mod frames;
mod frequency;
mod friction;
mod motions;
mod panel;
mod spectra;
mod validation;

use crate::ReportError;
use crate::data::FailedCase;
use std::path::Path;

pub use analysis::{dissipation_ratio, median_tau, model_agreement, no_slip_threshold, optimal_slip};
pub use frames::{frame_profiles, frame_slip_load};
pub use frequency::{freq_response_models, freq_response_tau};
pub use friction::friction_law;
pub use motions::ground_motions;
pub(crate) use panel::esc;
pub use spectra::spectra;
pub use validation::{energy_balance, hysteresis, validation_histories};

/// Fig. 1: the regularised friction law against sgn(v).
pub const FIG01: &str = "fig01_friction_law.svg";
/// Analysis: the no-slip threshold τ* against period, with the grid's slipped and stuck runs.
pub const NO_SLIP_THRESHOLD: &str = "analysis_no_slip_threshold.svg";
/// Analysis: the optimum slip load τ_opt and τ_opt/τ* against period, with the 5 % band.
pub const OPTIMAL_SLIP: &str = "analysis_optimal_slip.svg";
/// Analysis: damper_assembly / elasto_plastic − 1 against Π_α.
pub const MODEL_AGREEMENT: &str = "analysis_model_agreement.svg";
/// Analysis: E_D/E_I spectra.
pub const DISSIPATION_RATIO: &str = "analysis_dissipation_ratio.svg";
/// Shear buildings: peak drift and floor acceleration over the height, bare and damped.
pub const FRAME_PROFILES: &str = "frames_profiles.svg";
/// Shear buildings: roof displacement and base shear over the bare frame's against τ.
pub const FRAME_SLIP_LOAD: &str = "frames_slip_load.svg";
/// The validation case's energy account over time, per model.
pub const VALIDATION_ENERGY: &str = "validation_energy.svg";
/// Fig. 3: displacement and velocity histories of the validation case.
pub const FIG03: &str = "fig03_validation_histories.svg";
/// Fig. 4: hysteresis loops and friction force against velocity.
pub const FIG04: &str = "fig04_hysteresis.svg";
/// Fig. 5: normalised amplitude over β for one γ² and every τ.
pub const FIG05: &str = "fig05_freq_response_tau.svg";
/// Fig. 6: the models compared over β for a few (γ², τ).
pub const FIG06: &str = "fig06_freq_response_models.svg";
/// Fig. 7: the scaled accelerograms.
pub const FIG07: &str = "fig07_ground_motions.svg";

/// File of the `index`-th spectra figure (0-based: Fig. 8, 9, …), for `gamma2`:
/// `fig08_spectra_gamma2_0.25.svg`, `fig09_spectra_gamma2_0.5.svg`, `fig10_spectra_gamma2_1.svg`.
/// γ² is written in Rust's shortest round-trip form (`{}` of `f64`): no trailing zeros, no
/// `.0` on whole numbers, never an exponent for the values a grid holds (0.001 to 1e15).
pub fn spectra_file_name(index: usize, gamma2: f64) -> String {
    format!("fig{:02}_spectra_gamma2_{}.svg", 8 + index, gamma2)
}

/// A figure as written.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// File name inside the output directory.
    pub file: String,
    /// Title (also in the SVG).
    pub title: String,
    /// What the figure shows, from which table and parameters (plain text).
    pub caption: String,
    /// The SVG document.
    pub svg: String,
    /// Things the reader should know (a slice with no rows, failed cases, …).
    pub notes: Vec<String>,
}

impl Figure {
    /// Finish the caption with the parameters line and write the SVG into `dir`.
    fn write(mut self, dir: &Path, setup: &str) -> Result<Self, ReportError> {
        if !setup.is_empty() {
            self.caption.push_str(&format!(" Parameters: {}.", setup.trim_end_matches('.')));
        }
        let path = dir.join(&self.file);
        std::fs::create_dir_all(dir).map_err(|source| ReportError::Io { path: dir.into(), source })?;
        std::fs::write(&path, self.svg.as_bytes()).map_err(|source| ReportError::Io { path, source })?;
        Ok(self)
    }
}

/// Longest series drawn (BUILD.md: an 8000-point SVG line is 200 KB).
const MAX_POINTS: usize = 2000;

/// `γ² = 0.5`, `τ = 0.04`: a grid value as shown in titles and legends.
fn num(v: f64) -> String {
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Does a failure belong to the slice `fields` (`model`, `gamma2`, `tau`, `record`, …)?
/// A failure lacking one of the fields does not match; γ² is ignored for models without a
/// staging spring (their cases are computed once, for the first γ²).
fn failure_matches(f: &FailedCase, model: &str, numbers: &[(&str, f64)], texts: &[(&str, &str)]) -> bool {
    f.text("model") == Some(model)
        && numbers.iter().all(|&(k, v)| {
            (k == "gamma2" && !crate::data::has_staging(model))
                || f.number(k).is_some_and(|x| crate::data::same(x, v))
        })
        && texts.iter().all(|&(k, v)| f.text(k) == Some(v))
}

/// Caption ending: which markers the figure shows.
fn marker_note(unconverged: usize, failed: usize) -> String {
    let mut s = String::new();
    if unconverged > 0 {
        s.push_str(&format!(
            " Hollow circles: {unconverged} rows that did not reach a steady state before the cycle cap \
             (converged = false); their value is the last cycle's."
        ));
    }
    if failed > 0 {
        s.push_str(&format!(
            " Filled triangles on the bottom axis: {failed} failed cases (failures.parquet), which have no value."
        ));
    }
    s
}

/// `setup` as a subtitle line list (empty: none).
fn setup_lines(setup: &str) -> Vec<String> {
    if setup.is_empty() { vec![] } else { vec![setup.to_string()] }
}

/// Grid values as `0.25, 0.5, 1`.
fn list(v: &[f64]) -> String {
    v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ")
}

/// `SYNTHETIC ` before a synthetic record's name.
fn record_label(record: &str, synthetic: bool) -> String {
    format!("{}{record}", if synthetic { "SYNTHETIC " } else { "" })
}

/// A log range covering the positive `values`, widened by `pad` (a factor) each way.
fn log_span(values: impl IntoIterator<Item = f64>, pad: f64, fallback: (f64, f64)) -> (f64, f64) {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if lo > hi {
        fallback
    } else if hi / lo < 1.5 {
        (lo / 1.5, hi * 1.5)
    } else {
        (lo / pad, hi * pad)
    }
}

fn synthetic_suffix(synthetic: bool) -> &'static str {
    if synthetic { " (SYNTHETIC records)" } else { "" }
}

fn synthetic_caption(synthetic: bool) -> &'static str {
    if synthetic { " Computed from SYNTHETIC records, not the paper's." } else { "" }
}
