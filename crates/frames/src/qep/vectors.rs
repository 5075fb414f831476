//! The eigenvectors of a pattern's quadratic eigenproblem ([`super`]): at each root, inverse
//! iteration in batches of the N roots (their tridiagonal solves side by side), the root refined
//! by the Rayleigh functional, and the residual every pair must pass.

use super::{TridiagonalQep, Work};
#[cfg(test)]
use crate::tridiagonal;
use faer::c64;

impl TridiagonalQep<'_> {
    /// One step of inverse iteration at `z`: x ← Q(z)⁻¹x, normalised (`scale`: Q's
    /// [`TridiagonalQep::term_scale`] near z). The runs take it in batches
    /// ([`TridiagonalQep::batch_inverse_step`]); the tests measure backward errors with it.
    #[cfg(test)]
    pub(super) fn inverse_step(&self, z: c64, x: &mut [c64], work: &mut Work, scale: f64) -> Option<()> {
        self.q_at(z, &mut work.diag, &mut work.off);
        tridiagonal::solve(&mut work.diag, &work.off, &mut work.solve, x, scale)?;
        normalise(x)
    }

    /// A vector no mode singles out, to start inverse iteration from, into `x`.
    pub(super) fn start_vector(&self, x: &mut [c64]) {
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = start_entry(i);
        }
    }

    /// The eigenpair near each root in `roots`: one step of inverse iteration, the root refined
    /// by the Rayleigh functional of that vector (a Newton step on the matrix itself, free of the
    /// continuant's rounding; Q is complex symmetric, so φ is its own left vector), one more step
    /// there; `None` if a residual is not round-off. The roots' solves go in batches
    /// ([`tridiagonal::solve_batch`]). The refined roots, and the vectors one after another
    /// (N entries each). V⁻¹ from the pencil's orthogonality is only as good as these pairs.
    pub(super) fn eigenpairs(&self, roots: &[c64], work: &mut Work) -> Option<(Vec<c64>, Vec<c64>)> {
        let (n, k) = (self.n(), roots.len());
        // the size of Q's terms at each root, which the refinement (~1e-8 of it) does not change
        for (sys, z) in roots.iter().enumerate() {
            work.batch.scales[sys] = work.term_scale.at(*z);
        }
        let mut x = vec![c64::new(0.0, 0.0); n * k];
        for xs in x.chunks_exact_mut(n) {
            self.start_vector(xs);
        }
        self.batch_inverse_step(roots, &mut x, work)?;
        let refined: Vec<c64> =
            roots.iter().zip(x.chunks_exact(n)).map(|(&z, xs)| z - self.rayleigh_step(z, xs, work)).collect();
        self.batch_inverse_step(&refined, &mut x, work)?;
        for (sys, (&z, xs)) in refined.iter().zip(x.chunks_exact(n)).enumerate() {
            if !(self.residual(z, xs, work) <= 1e-13 * work.batch.scales[sys]) {
                return None;
            }
        }
        Some((refined, x))
    }

    /// One step of inverse iteration at each of `roots` on its vector in `x` (N entries each,
    /// one after another): x_s ← Q(z_s)⁻¹x_s, normalised, with the batch's scales.
    pub(super) fn batch_inverse_step(&self, roots: &[c64], x: &mut [c64], work: &mut Work) -> Option<()> {
        let (n, k) = (self.n(), roots.len());
        let b = &mut work.batch;
        for (sys, &z) in roots.iter().enumerate() {
            for i in 0..n {
                b.d[i * k + sys] = z * z * self.mass[i] + z * self.c_diag[i] + self.k_diag[i];
                b.e[i * k + sys] =
                    if i + 1 < n { z * self.c_off[i] + self.k_off[i] } else { c64::new(0.0, 0.0) };
                b.x[i * k + sys] = x[sys * n + i];
            }
        }
        b.solve(n, k)?;
        for (sys, xs) in x.chunks_exact_mut(n).enumerate() {
            for (i, xi) in xs.iter_mut().enumerate() {
                *xi = b.x[i * k + sys];
            }
            normalise(xs)?;
        }
        Some(())
    }

    /// φᵀQ(λ)φ / φᵀ(2λM + C)φ: the Newton correction of λ for the vector φ.
    pub(super) fn rayleigh_step(&self, z: c64, x: &[c64], work: &mut Work) -> c64 {
        let n = self.n();
        self.q_at(z, &mut work.diag, &mut work.off);
        let (mut num, mut den) = (c64::new(0.0, 0.0), c64::new(0.0, 0.0));
        for i in 0..n {
            let mut qx = work.diag[i] * x[i];
            let mut dx = x[i] * (z * (2.0 * self.mass[i]) + self.c_diag[i]);
            if i > 0 {
                qx += work.off[i - 1] * x[i - 1];
                dx += x[i - 1] * self.c_off[i - 1];
            }
            if i + 1 < n {
                qx += work.off[i] * x[i + 1];
                dx += x[i + 1] * self.c_off[i];
            }
            num += x[i] * qx;
            den += x[i] * dx;
        }
        if den.norm_sqr() > 0.0 { num / den } else { c64::new(0.0, 0.0) }
    }

    /// |Q(λ) x| (largest component) for the eigenvalue `z`.
    pub(super) fn residual(&self, z: c64, x: &[c64], work: &mut Work) -> f64 {
        let n = self.n();
        self.q_at(z, &mut work.diag, &mut work.off);
        let mut res = 0.0f64;
        for i in 0..n {
            let mut r = work.diag[i] * x[i];
            if i > 0 {
                r += work.off[i - 1] * x[i - 1];
            }
            if i + 1 < n {
                r += work.off[i] * x[i + 1];
            }
            res = res.max(r.norm_sqr());
        }
        res.sqrt()
    }
}

/// x scaled to unit length, or `None` if its length is zero or not finite.
fn normalise(x: &mut [c64]) -> Option<()> {
    let norm = x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
    if !(norm > 0.0 && norm.is_finite()) {
        return None;
    }
    let inv = 1.0 / norm;
    x.iter_mut().for_each(|v| *v *= inv);
    Some(())
}

/// Entry i of the vector inverse iteration starts from (no mode singles it out).
#[inline]
pub(super) fn start_entry(i: usize) -> c64 {
    c64::new(1.0 + 0.31 * i as f64, 0.0)
}
