//! Modal analysis of the bare frame with faer: K φ = ω² M φ for diagonal M, as the symmetric
//! problem M^{-1/2} K M^{-1/2} ψ = ω² ψ, φ = M^{-1/2} ψ.

use crate::building::Building;
use crate::error::FrameError;
use faer::{Mat, Side};

/// The bare frame's modes, fundamental (longest period) first.
#[derive(Clone, Debug, PartialEq)]
pub struct Modes {
    /// ω_n, rad/s, ascending.
    pub omega_rad_s: Vec<f64>,
    /// T_n = 2π/ω_n, s, descending.
    pub period_s: Vec<f64>,
    /// Mass-normalised shapes (φ_nᵀ M φ_n = 1): `shapes[n][i]` is floor i+1 of mode n+1,
    /// signed so that the roof's component is positive.
    pub shapes: Vec<Vec<f64>>,
    /// Participation factors Γ_n = φ_nᵀ M 1 / φ_nᵀ M φ_n.
    pub participation: Vec<f64>,
    /// Effective modal masses Γ_n² φ_nᵀ M φ_n, kg (they sum to Σ m_i).
    pub effective_mass_kg: Vec<f64>,
}

impl Modes {
    /// The modes of masses `mass_kg` on storey springs `stiffness_n_per_m` (both > 0, same
    /// length; [`Building::new`] validates them).
    pub fn of(mass_kg: &[f64], stiffness_n_per_m: &[f64]) -> Result<Self, FrameError> {
        let n = mass_kg.len();
        let k = Building::chain_matrix(stiffness_n_per_m);
        let inv_sqrt_m: Vec<f64> = mass_kg.iter().map(|m| 1.0 / m.sqrt()).collect();
        let s = Mat::from_fn(n, n, |i, j| inv_sqrt_m[i] * k[(i, j)] * inv_sqrt_m[j]);
        let evd = s
            .self_adjoint_eigen(Side::Lower)
            .map_err(|e| FrameError::LinearAlgebra { what: format!("bare-frame eigenproblem: {e:?}") })?;
        let (u, w2) = (evd.U(), evd.S().column_vector());
        let mut out = Modes {
            omega_rad_s: Vec::with_capacity(n),
            period_s: Vec::with_capacity(n),
            shapes: Vec::with_capacity(n),
            participation: Vec::with_capacity(n),
            effective_mass_kg: Vec::with_capacity(n),
        };
        // faer sorts the eigenvalues ascending: ω ascending, T descending
        for col in 0..n {
            let omega = w2[col].max(0.0).sqrt();
            let mut phi: Vec<f64> = (0..n).map(|i| inv_sqrt_m[i] * u[(i, col)]).collect();
            if phi[n - 1] < 0.0 {
                phi.iter_mut().for_each(|x| *x = -*x);
            }
            let gen_mass: f64 = (0..n).map(|i| mass_kg[i] * phi[i] * phi[i]).sum();
            let norm = 1.0 / gen_mass.sqrt();
            phi.iter_mut().for_each(|x| *x *= norm);
            let gamma: f64 = (0..n).map(|i| mass_kg[i] * phi[i]).sum();
            out.omega_rad_s.push(omega);
            out.period_s.push(2.0 * std::f64::consts::PI / omega);
            out.participation.push(gamma);
            out.effective_mass_kg.push(gamma * gamma);
            out.shapes.push(phi);
        }
        Ok(out)
    }
}
