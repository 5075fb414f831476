//! Where a pattern's roots start their Aberth iteration ([`super`]): from the bare frame's modes,
//! which every building has (faer's, [`crate::Modes`]). A set of stuck braces adds
//! Bᵀ diag(k_b) B to K; with the bare mass-normalised shapes φ_j its Rayleigh quotient,
//! ω_j² + Σ_s k_b,s (φ_j,s − φ_j,s−1)², estimates the braced frame's frequencies, and φ_jᵀCφ_j
//! its modal dampings (the start is then the roots themselves where the braces are in proportion
//! to the storeys, all stuck or none, and ζ ≤ 0.5). O(N²) a pattern and a pure function of it, in place of the undamped start (QL of the
//! braced frame and an inverse-iteration solve per mode), which stays the fallback.

use super::roots::classical_root;
use crate::modes::Modes;
use faer::{Mat, c64};

/// The bare frame's modal data the starts are made of.
pub(crate) struct BareStart {
    /// ω_j², ascending
    omega2: Vec<f64>,
    /// (φ_j,s − φ_j,s−1)², laid out [j][s]
    drift2: Vec<f64>,
    /// φ_jᵀCφ_j
    damping: Vec<f64>,
}

impl BareStart {
    /// From the bare frame's `modes` and its damping `c` (N × N).
    pub(crate) fn new(modes: &Modes, c: &Mat<f64>) -> Self {
        let n = modes.shapes.len();
        let mut drift2 = Vec::with_capacity(n * n);
        let mut damping = Vec::with_capacity(n);
        for phi in &modes.shapes {
            drift2.extend((0..n).map(|s| {
                let d = phi[s] - if s > 0 { phi[s - 1] } else { 0.0 };
                d * d
            }));
            damping.push((0..n).map(|i| (0..n).map(|j| phi[i] * c[(i, j)] * phi[j]).sum::<f64>()).sum());
        }
        Self { omega2: modes.omega_rad_s.iter().map(|w| w * w).collect(), drift2, damping }
    }

    /// The start roots (Im λ > 0, one per mode) of the pattern with braces `kb_stuck` (k_b,s
    /// where storey s is stuck, else 0) into `out`: each mode's [`classical_root`] at the
    /// estimated frequency.
    pub(crate) fn roots(&self, kb_stuck: &[f64], out: &mut Vec<c64>) {
        let n = self.omega2.len();
        out.clear();
        for (j, (w2, c)) in self.omega2.iter().zip(&self.damping).enumerate() {
            let added: f64 = self.drift2[j * n..(j + 1) * n].iter().zip(kb_stuck).map(|(d, k)| d * k).sum();
            out.push(classical_root((w2 + added).sqrt(), *c));
        }
    }
}
