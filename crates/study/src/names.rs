//! The names of models, integrators and peak readings, as files and the command line spell them.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Which damper law. The names are the ones used in files and on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DamperKind {
    /// No damper: the bare frame, the normaliser of every result.
    Elastic,
    /// Eq. 1–3: a rigidly attached regularised slider, f_d = f_s (2/π) atan(α u̇).
    FrictionOnly,
    /// The α → ∞ limit of friction_only: exact Coulomb stick/slip.
    Coulomb,
    /// Eq. 4–6: staging spring k_b in series with the regularised slider.
    DamperAssembly,
    /// Eq. 7–8: staging spring k_b whose force is capped at ±f_s (α → ∞ of damper_assembly).
    ElastoPlastic,
}

impl DamperKind {
    /// Every kind, in the order tables list them.
    pub const ALL: [DamperKind; 5] = [
        DamperKind::Elastic,
        DamperKind::FrictionOnly,
        DamperKind::Coulomb,
        DamperKind::DamperAssembly,
        DamperKind::ElastoPlastic,
    ];

    /// The name used in files and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            DamperKind::Elastic => "elastic",
            DamperKind::FrictionOnly => "friction_only",
            DamperKind::Coulomb => "coulomb",
            DamperKind::DamperAssembly => "damper_assembly",
            DamperKind::ElastoPlastic => "elasto_plastic",
        }
    }

    /// Does the law have a staging spring (and so use γ²)?
    pub fn has_staging(self) -> bool {
        matches!(self, DamperKind::DamperAssembly | DamperKind::ElastoPlastic)
    }

    /// Does the law use the regularisation parameter α?
    pub fn is_regularised(self) -> bool {
        matches!(self, DamperKind::FrictionOnly | DamperKind::DamperAssembly)
    }
}

impl fmt::Display for DamperKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.as_str())
    }
}

impl FromStr for DamperKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        DamperKind::ALL.into_iter().find(|k| k.as_str() == s).ok_or_else(|| {
            let names: Vec<_> = DamperKind::ALL.iter().map(|k| k.as_str()).collect();
            format!("unknown model \"{s}\": expected one of {}", names.join(", "))
        })
    }
}

/// An integrator and its settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case")]
pub enum Integrator {
    /// Classical RK4 with fixed step `dt_s` (the paper's method; damper_assembly in the paper's
    /// Eq. 6 form, with its tan pole).
    Rk4 {
        /// Step, s.
        dt_s: f64,
    },
    /// Adaptive Dormand–Prince 5(4); damper_assembly in the slip-rate form.
    Dopri5 {
        /// Relative tolerance.
        rtol: f64,
    },
    /// Adaptive L-stable Rosenbrock RODAS4 (order 4); damper_assembly in the slip-rate form.
    Rodas4 {
        /// Relative tolerance.
        rtol: f64,
    },
    /// Adaptive L-stable Rosenbrock RODAS3 (order 3, cheaper steps); damper_assembly in the
    /// slip-rate form.
    Rodas3 {
        /// Relative tolerance.
        rtol: f64,
    },
    /// Adaptive L-stable Rosenbrock ROS3 (order 3, two force evaluations a step);
    /// damper_assembly in the slip-rate form.
    Ros3 {
        /// Relative tolerance.
        rtol: f64,
    },
    /// Adaptive with automatic stiffness switching: Dormand–Prince 5(4) where the problem is
    /// not stiff, RODAS4 where it is; damper_assembly in the slip-rate form.
    Auto {
        /// Relative tolerance.
        rtol: f64,
    },
    /// Piecewise-exact event-driven (elastic, elasto_plastic, coulomb).
    Exact {
        /// Longest grid step, s (`None`: a quarter of the shortest period in play).
        max_step_s: Option<f64>,
    },
    /// Newmark average acceleration with return mapping (elastic, elasto_plastic).
    Newmark {
        /// Step, s.
        dt_s: f64,
    },
}

impl Integrator {
    /// Every integrator name.
    pub const NAMES: [&'static str; 8] =
        ["rk4", "dopri5", "ros3", "rodas3", "rodas4", "auto", "exact", "newmark"];

    /// The name used in files and on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::Rk4 { .. } => "rk4",
            Integrator::Dopri5 { .. } => "dopri5",
            Integrator::Rodas4 { .. } => "rodas4",
            Integrator::Rodas3 { .. } => "rodas3",
            Integrator::Ros3 { .. } => "ros3",
            Integrator::Auto { .. } => "auto",
            Integrator::Exact { .. } => "exact",
            Integrator::Newmark { .. } => "newmark",
        }
    }

    /// Build from a name and the settings that name uses (`dt_s` for fixed-step methods, `rtol`
    /// for adaptive ones, `max_step_s` for exact); missing settings take defaults
    /// (dt 1e-3 s, rtol 1e-6).
    pub fn from_parts(
        name: &str,
        dt_s: Option<f64>,
        rtol: Option<f64>,
        max_step_s: Option<f64>,
    ) -> Result<Self, String> {
        Ok(match name {
            "rk4" => Integrator::Rk4 { dt_s: dt_s.unwrap_or(1e-3) },
            "dopri5" => Integrator::Dopri5 { rtol: rtol.unwrap_or(1e-6) },
            "rodas4" => Integrator::Rodas4 { rtol: rtol.unwrap_or(1e-6) },
            "rodas3" => Integrator::Rodas3 { rtol: rtol.unwrap_or(1e-6) },
            "ros3" => Integrator::Ros3 { rtol: rtol.unwrap_or(1e-6) },
            "auto" => Integrator::Auto { rtol: rtol.unwrap_or(1e-6) },
            "exact" => Integrator::Exact { max_step_s },
            "newmark" => Integrator::Newmark { dt_s: dt_s.unwrap_or(1e-3) },
            other => {
                return Err(format!(
                    "unknown integrator \"{other}\": expected one of {}",
                    Self::NAMES.join(", ")
                ));
            }
        })
    }
}

impl fmt::Display for Integrator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

impl FromStr for Integrator {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::from_parts(s, None, None, None)
    }
}

/// How the peak |u| is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PeakReading {
    /// The largest |u| at the (sub-)step instants.
    Samples,
    /// The largest |u| of the continuous solution (interior extrema located exactly).
    Continuous,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_serialise_as_files_spell_them() {
        for k in DamperKind::ALL {
            assert_eq!(k.as_str().parse::<DamperKind>(), Ok(k));
            assert_eq!(serde_json::to_value(k).expect("json"), serde_json::json!(k.as_str()));
        }
        for n in Integrator::NAMES {
            let i: Integrator = n.parse().expect("known");
            assert_eq!(i.name(), n);
            assert_eq!(serde_json::to_value(i).expect("json")["method"], serde_json::json!(n));
        }
        assert!("rk5".parse::<Integrator>().is_err_and(|e| e.contains("rk4")));
        assert_eq!(
            serde_json::to_value(PeakReading::Continuous).expect("json"),
            serde_json::json!("continuous")
        );
    }
}
