//! The roots of a pattern's quadratic eigenproblem ([`super`]): the continuant's Newton ratio,
//! the Aberth–Ehrlich iteration that takes N starts to the N eigenvalues with Im λ > 0, and its
//! fallback start, the undamped frequencies and modal dampings (the runs start from the bare
//! frame's modes, `start.rs`).

use super::vectors::start_entry;
use super::{TridiagonalQep, Work};
use crate::tridiagonal;
use faer::c64;

/// The root of a classically damped mode of circular frequency `w` and φᵀCφ / φᵀMφ = `ratio`:
/// −ζω + iω√(1 − ζ²), ζ = ratio / 2ω, clamped to [0, ½] (a start, not a root to keep).
pub(super) fn classical_root(w: f64, ratio: f64) -> c64 {
    let zeta = (ratio / (2.0 * w)).clamp(0.0, 0.5);
    c64::new(-zeta * w, w * (1.0 - zeta * zeta).sqrt())
}

/// Aberth passes before giving up.
const MAX_PASSES: usize = 60;
/// A root has settled when its last correction is below this, relative to the root (the
/// eigenpair's refinement takes it to round-off).
const SETTLED: f64 = 1e-8;
/// The smallest |Im λ| / |λ| taken for an underdamped mode; nearer the real axis a root may be
/// one of a real pair, which the conjugate-pair iteration cannot represent.
const MIN_OSCILLATION: f64 = 1e-6;

impl TridiagonalQep<'_> {
    /// p(λ)/p'(λ) by the continuant's recurrence (rescaled as it goes: p grows like λ^{2N}).
    pub(super) fn newton_ratio(&self, z: c64) -> c64 {
        let zero = c64::new(0.0, 0.0);
        let (mut p0, mut d0) = (c64::new(1.0, 0.0), zero);
        let (mut p1, mut d1) = (zero, zero);
        for i in 0..self.n() {
            let a = z * z * self.mass[i] + z * self.c_diag[i] + self.k_diag[i];
            let da = z * (2.0 * self.mass[i]) + self.c_diag[i];
            let (p, d) = if i == 0 {
                (a, da)
            } else {
                let b = z * self.c_off[i - 1] + self.k_off[i - 1];
                let b2 = b * b;
                let db2 = b * (2.0 * self.c_off[i - 1]);
                // p_i = a p_{i−1} − b² p_{i−2}, and its derivative
                (a * p0 - b2 * p1, da * p0 + a * d0 - db2 * p1 - b2 * d1)
            };
            (p1, d1) = (p0, d0);
            (p0, d0) = (p, d);
            // every fourth row: a row multiplies the terms by at most |λ|²m + |λ|c + k (a few
            // powers of ten), so four stay far inside the range the window below leaves
            if i % 4 != 3 {
                continue;
            }
            let size = p0.re.abs()
                + p0.im.abs()
                + d0.re.abs()
                + d0.im.abs()
                + p1.re.abs()
                + p1.im.abs()
                + d1.re.abs()
                + d1.im.abs();
            if !(1e-100..=1e100).contains(&size) && size > 0.0 && size.is_finite() {
                let s = 1.0 / size;
                p0 *= s;
                d0 *= s;
                p1 *= s;
                d1 *= s;
            }
        }
        p0 / d0
    }

    /// The undamped circular frequencies, ascending: the eigenvalues ω² of the symmetric
    /// tridiagonal M^{-½}K_S M^{-½}.
    pub(super) fn undamped(&self) -> Option<Vec<f64>> {
        let n = self.n();
        let s: Vec<f64> = self.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
        let mut d: Vec<f64> = (0..n).map(|i| self.k_diag[i] * s[i] * s[i]).collect();
        let mut e: Vec<f64> =
            (0..n).map(|i| if i + 1 < n { self.k_off[i] * s[i] * s[i + 1] } else { 0.0 }).collect();
        tridiagonal::symmetric_eigenvalues(&mut d, &mut e)?;
        d.sort_by(f64::total_cmp);
        d.iter().map(|&x| (x > 0.0).then(|| x.sqrt())).collect()
    }

    /// The N eigenvalues with Im λ > 0 (in the order of their starts), or `None`: from `start`
    /// if given and the iteration settles there, else from the undamped start.
    pub(super) fn upper_eigenvalues(&self, work: &mut Work, start: Option<&[c64]>) -> Option<Vec<c64>> {
        if let Some(z) = start.filter(|s| s.len() == self.n()).and_then(|s| self.aberth(s.to_vec())) {
            return Some(z);
        }
        let z = self.undamped_start(work)?;
        self.aberth(z)
    }

    /// Each root at its undamped frequency, damped by the classical estimate
    /// ζ = φᵀCφ / (2ω φᵀMφ) with the undamped mode shape φ (one step of inverse iteration).
    fn undamped_start(&self, work: &mut Work) -> Option<Vec<c64>> {
        let omega = self.undamped()?;
        let ratios = self.modal_dampings(&omega, work)?;
        Some(omega.iter().zip(&ratios).map(|(&w, &r)| classical_root(w, r)).collect())
    }

    /// Aberth–Ehrlich iteration from the roots `z` (one per mode, Im λ > 0) to the N eigenvalues
    /// with Im λ > 0, or `None` if it does not settle on N distinct underdamped ones.
    pub(super) fn aberth(&self, mut z: Vec<c64>) -> Option<Vec<c64>> {
        let n = self.n();
        let mut settled = false;
        // a root whose last correction was below SETTLED is not corrected again: the next would
        // be at most of the order of its square, and the eigenpair's Rayleigh step takes the root
        // to round-off anyway
        let mut done = vec![false; n];
        for _ in 0..MAX_PASSES {
            let mut worst = 0.0f64;
            for k in 0..n {
                if done[k] {
                    continue;
                }
                let zk = z[k];
                let ratio = self.newton_ratio(zk);
                // the other roots: every z_j and every conjugate but z_k itself
                let mut repel = (zk - zk.conj()).inv();
                for (j, &zj) in z.iter().enumerate() {
                    if j != k {
                        repel += (zk - zj).inv() + (zk - zj.conj()).inv();
                    }
                }
                let w = ratio / (c64::new(1.0, 0.0) - ratio * repel);
                if !(w.re.is_finite() && w.im.is_finite()) {
                    return None;
                }
                z[k] = zk - w;
                let step = w.norm_sqr() / z[k].norm_sqr();
                done[k] = step < SETTLED * SETTLED;
                worst = worst.max(step);
            }
            if worst < SETTLED * SETTLED {
                settled = true;
                break;
            }
        }
        // a root may settle on the conjugate of the one it started near: the same pair
        for zk in &mut z {
            if zk.im < 0.0 {
                *zk = zk.conj();
            }
        }
        if !settled || z.iter().any(|zk| !(zk.re < 0.0) || !(zk.im > MIN_OSCILLATION * zk.norm())) {
            return None;
        }
        // distinct roots: a pair closer than this has no well-conditioned eigenvectors
        for k in 0..n {
            for j in k + 1..n {
                if (z[k] - z[j]).norm_sqr() < 1e-16 * z[k].norm_sqr().max(z[j].norm_sqr()) {
                    return None;
                }
            }
        }
        Some(z)
    }

    /// φᵀCφ / φᵀMφ for the undamped mode of each circular frequency in `omega`: φ from one step
    /// of inverse iteration on K_S − ω²M (pivoted, so a shift on the eigenvalue itself is safe),
    /// every mode's solve in one batch.
    pub(super) fn modal_dampings(&self, omega: &[f64], work: &mut Work) -> Option<Vec<f64>> {
        let (n, k) = (self.n(), omega.len());
        let b = &mut work.batch;
        for (sys, &w) in omega.iter().enumerate() {
            let w2 = w * w;
            for i in 0..n {
                b.d[i * k + sys] = c64::new(self.k_diag[i] - w2 * self.mass[i], 0.0);
                b.e[i * k + sys] = c64::new(if i + 1 < n { self.k_off[i] } else { 0.0 }, 0.0);
                b.x[i * k + sys] = start_entry(i);
            }
            b.scales[sys] = work.term_scale.at(c64::new(0.0, w));
        }
        b.solve(n, k)?;
        (0..k)
            .map(|sys| {
                let phi = |i: usize| b.x[i * k + sys].re;
                let (mut c, mut m) = (0.0, 0.0);
                for i in 0..n {
                    let p = phi(i);
                    c += self.c_diag[i] * p * p;
                    if i + 1 < n {
                        c += 2.0 * self.c_off[i] * p * phi(i + 1);
                    }
                    m += self.mass[i] * p * p;
                }
                let ratio = c / m;
                ratio.is_finite().then_some(ratio)
            })
            .collect()
    }
}
