//! The dampers of a building, one per storey: the law (`models`' [`DamperKind`]), the staging
//! (brace) stiffness k_b,i and the slip force f_s,i of each storey.

use crate::building::Building;
use crate::error::{FrameError, check};
use models::DamperKind;

/// How a slip load per unit weight τ is spread over the storeys.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SlipDistribution {
    /// f_s,i = τ g Σ_{j ≥ i} m_j: each storey's slip force in proportion to the weight above it
    /// (the storey shear of a uniform acceleration τ g).
    WeightAbove,
    /// f_s,i = τ g Σ m_j / N: the same slip force in every storey.
    Uniform,
}

impl SlipDistribution {
    /// Both, in a fixed order.
    pub const ALL: [SlipDistribution; 2] = [SlipDistribution::WeightAbove, SlipDistribution::Uniform];

    /// The name files and the CLI use (`weight_above`, `uniform`).
    pub fn as_str(self) -> &'static str {
        match self {
            SlipDistribution::WeightAbove => "weight_above",
            SlipDistribution::Uniform => "uniform",
        }
    }

    /// The slip forces f_s,i (N) of `building` for τ (−) and gravity `g_mps2` (m/s²).
    pub fn slip_forces(self, building: &Building, tau: f64, g_mps2: f64) -> Vec<f64> {
        let m = building.mass();
        let n = m.len();
        match self {
            SlipDistribution::WeightAbove => {
                (0..n).map(|i| tau * g_mps2 * m[i..].iter().sum::<f64>()).collect()
            }
            SlipDistribution::Uniform => vec![tau * g_mps2 * building.total_mass() / n as f64; n],
        }
    }
}

impl std::str::FromStr for SlipDistribution {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|d| d.as_str() == s)
            .ok_or_else(|| format!("unknown slip distribution {s:?}: expected weight_above or uniform"))
    }
}

/// One damper per storey. `elastic` has none (its lists are ignored); `elasto_plastic` is the
/// brace k_b,i capped at ±f_s,i (f_s,i = ∞ gives the stiffened linear building);
/// `damper_assembly` and `friction_only` are `models`' regularised slider with α.
#[derive(Clone, Debug, PartialEq)]
pub struct StoreyDampers {
    /// The law, the same in every storey.
    pub kind: DamperKind,
    /// k_b,i, N/m (≥ 0; used by elasto_plastic and damper_assembly).
    pub brace_stiffness_n_per_m: Vec<f64>,
    /// f_s,i, N (> 0; may be ∞ for elasto_plastic: a brace that never slips).
    pub slip_force_n: Vec<f64>,
    /// α of the regularised slider, s/m.
    pub alpha_s_per_m: f64,
}

impl StoreyDampers {
    /// (k_b, f_s) per storey for an integrator of the piecewise-linear kinds only: `elastic`
    /// (no brace: k_b = 0, f_s = ∞) or `elasto_plastic`; any other kind is `Unsupported`,
    /// naming `integrator` and saying `why`.
    pub(crate) fn piecewise_linear(
        &self,
        n: usize,
        integrator: &'static str,
        why: &'static str,
    ) -> Result<(Vec<f64>, Vec<f64>), FrameError> {
        match self.kind {
            DamperKind::Elastic => Ok((vec![0.0; n], vec![f64::INFINITY; n])),
            DamperKind::ElastoPlastic => {
                Ok((self.brace_stiffness_n_per_m.clone(), self.slip_force_n.clone()))
            }
            other => Err(solvers::SolveError::Unsupported { integrator, model: other.as_str(), why }.into()),
        }
    }

    /// No dampers in a building of `storeys` storeys.
    pub fn elastic(storeys: usize) -> Self {
        Self {
            kind: DamperKind::Elastic,
            brace_stiffness_n_per_m: vec![0.0; storeys],
            slip_force_n: vec![f64::INFINITY; storeys],
            alpha_s_per_m: 1.0,
        }
    }

    /// Elasto-plastic dampers with braces `brace_stiffness_n_per_m` and slip forces
    /// `slip_force_n`.
    pub fn elasto_plastic(brace_stiffness_n_per_m: Vec<f64>, slip_force_n: Vec<f64>) -> Self {
        Self { kind: DamperKind::ElastoPlastic, brace_stiffness_n_per_m, slip_force_n, alpha_s_per_m: 1.0 }
    }

    /// Braces that never slip: the stiffened linear building.
    pub fn stiffened(brace_stiffness_n_per_m: Vec<f64>) -> Self {
        let n = brace_stiffness_n_per_m.len();
        Self::elasto_plastic(brace_stiffness_n_per_m, vec![f64::INFINITY; n])
    }

    /// k_b,i = γ² k_i for `building`.
    pub fn braces_from_gamma2(building: &Building, gamma2: f64) -> Vec<f64> {
        building.stiffness().iter().map(|k| gamma2 * k).collect()
    }

    /// Check the lists against `building` and the values the law uses.
    pub fn validate(&self, building: &Building) -> Result<(), FrameError> {
        let n = building.storeys();
        if self.kind == DamperKind::Elastic {
            return Ok(());
        }
        for (what, list) in
            [("brace_stiffness_n_per_m", &self.brace_stiffness_n_per_m), ("slip_force_n", &self.slip_force_n)]
        {
            if list.len() != n {
                return Err(FrameError::LengthMismatch { what, got: list.len(), storeys: n });
            }
        }
        for (i, &f) in self.slip_force_n.iter().enumerate() {
            let ok = f > 0.0 && (f.is_finite() || self.kind == DamperKind::ElastoPlastic);
            if !ok || f.is_nan() {
                return Err(FrameError::OutOfRange {
                    name: "slip_force_n",
                    storey: Some(i + 1),
                    value: f,
                    expected: "a slip force > 0 N",
                });
            }
        }
        if self.kind.has_staging() {
            for (i, &k) in self.brace_stiffness_n_per_m.iter().enumerate() {
                check("brace_stiffness_n_per_m", Some(i + 1), k, k > 0.0, "a brace stiffness > 0 N/m")?;
            }
        }
        if self.kind.is_regularised() {
            check("alpha_s_per_m", None, self.alpha_s_per_m, self.alpha_s_per_m > 0.0, "alpha > 0 s/m")?;
        }
        Ok(())
    }
}
