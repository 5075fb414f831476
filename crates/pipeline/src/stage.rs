//! The stage graph.

use std::fmt;
use std::str::FromStr;

/// A pipeline stage. Data flows one way:
/// motions → spectra; validation and frequency_response from the config alone; motions,
/// frequency_response and spectra → analysis; motions → frames; every stage but frames → report.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Stage {
    /// Read, check and scale the ground-motion records.
    Motions,
    /// Time histories of the paper's validation case (Figs 3–4).
    Validation,
    /// Steady-state frequency response over β, γ², τ (Figs 5–6).
    FrequencyResponse,
    /// Normalised displacement response spectra (Figs 8–11).
    Spectra,
    /// The paper's claims made exact: no-slip thresholds and boundaries, model agreement.
    Analysis,
    /// Shear buildings with a friction damper in every storey under the records.
    Frames,
    /// Figures and the HTML report.
    Report,
}

impl Stage {
    /// Every stage in dependency order.
    pub const ALL: [Stage; 7] = [
        Stage::Motions,
        Stage::Validation,
        Stage::FrequencyResponse,
        Stage::Spectra,
        Stage::Analysis,
        Stage::Frames,
        Stage::Report,
    ];

    /// The name used on the command line and as the directory under `results/`.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Motions => "motions",
            Stage::Validation => "validation",
            Stage::FrequencyResponse => "frequency_response",
            Stage::Spectra => "spectra",
            Stage::Analysis => "analysis",
            Stage::Frames => "frames",
            Stage::Report => "report",
        }
    }

    /// Stages whose outputs this one reads.
    pub fn upstream(self) -> &'static [Stage] {
        match self {
            Stage::Motions | Stage::Validation | Stage::FrequencyResponse => &[],
            Stage::Spectra | Stage::Frames => &[Stage::Motions],
            Stage::Analysis => &[Stage::Motions, Stage::FrequencyResponse, Stage::Spectra],
            Stage::Report => &[
                Stage::Motions,
                Stage::Validation,
                Stage::FrequencyResponse,
                Stage::Spectra,
                Stage::Analysis,
                Stage::Frames,
            ],
        }
    }

    /// The `pipeline.toml` tables this stage's results depend on.
    pub fn tables(self) -> &'static [&'static str] {
        match self {
            Stage::Motions => &["physics", "motions"],
            Stage::Validation => &["physics", "validation"],
            Stage::FrequencyResponse => &["physics", "frequency_response"],
            Stage::Spectra => &["physics", "spectra"],
            Stage::Analysis => &["physics", "frequency_response", "spectra"],
            Stage::Frames => &["physics", "frames"],
            Stage::Report => &["report"],
        }
    }

    /// Workspace paths whose source computes this stage (hashed into its fingerprint): what
    /// every stage shares, then its own crates and stage module.
    pub fn code_paths(self) -> Vec<&'static str> {
        let mut paths = vec![
            "Cargo.lock",
            "crates/pipeline/src",
            "crates/tables/src",
            "crates/fdamp/src/stages/mod.rs",
            "crates/fdamp/src/stages/shards.rs",
            "crates/fdamp/src/stages/tables_out.rs",
        ];
        const NUMERICS: [&str; 3] = ["crates/models/src", "crates/solvers/src", "crates/sweep/src"];
        match self {
            Stage::Motions => paths.extend(["crates/motion/src", "crates/fdamp/src/stages/motions.rs"]),
            Stage::Validation => {
                paths.extend(NUMERICS);
                paths.push("crates/fdamp/src/stages/validation.rs");
            }
            Stage::FrequencyResponse => {
                paths.extend(NUMERICS);
                paths.push("crates/fdamp/src/stages/frequency_response.rs");
            }
            Stage::Spectra => {
                paths.extend(NUMERICS);
                paths.extend(["crates/motion/src", "crates/fdamp/src/stages/spectra.rs"]);
            }
            Stage::Analysis => {
                paths.extend(NUMERICS);
                paths.extend(["crates/fdamp/src/stages/analysis", "crates/fdamp/src/stages/spectra.rs"]);
            }
            Stage::Frames => paths.extend([
                "crates/models/src",
                "crates/solvers/src",
                "crates/sweep/src",
                "crates/frames/src",
                "crates/fdamp/src/stages/frames",
                "crates/fdamp/src/stages/spectra.rs",
            ]),
            Stage::Report => paths.extend(["crates/report/src", "crates/fdamp/src/stages/report.rs"]),
        }
        paths
    }
}

impl fmt::Display for Stage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

impl FromStr for Stage {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Stage::ALL.into_iter().find(|st| st.name() == s).ok_or_else(|| {
            let names: Vec<_> = Stage::ALL.iter().map(|s| s.name()).collect();
            format!("unknown stage \"{s}\": expected one of {}", names.join(", "))
        })
    }
}
