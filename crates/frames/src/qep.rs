//! The structured solver of a stick/slip pattern's modes ([`crate::pattern_modes`]): the
//! quadratic eigenproblem (λ²M + λC + K_S)φ = 0 with M diagonal, C and K_S tridiagonal. The
//! eigenvalues are the roots of the continuant det(λ²M + λC + K_S), found by Aberth–Ehrlich
//! iteration from the undamped frequencies; each vector by tridiagonal inverse iteration with a
//! Rayleigh-functional refinement of its root; V⁻¹ from the symmetric pencil's orthogonality.
//! O(N²) a pattern; `None` wherever it does not apply (overdamped modes).

use crate::pattern_modes::StateModes;
use crate::tridiagonal::{self, SolveSpace};
use faer::c64;

/// The pattern's matrices: M = diag(`mass`), C and K_S tridiagonal and symmetric (diagonals
/// of N, off-diagonals of N − 1).
pub(crate) struct TridiagonalQep<'a> {
    pub mass: &'a [f64],
    pub c_diag: &'a [f64],
    pub c_off: &'a [f64],
    pub k_diag: &'a [f64],
    pub k_off: &'a [f64],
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
    fn n(&self) -> usize {
        self.mass.len()
    }

    /// p(λ)/p'(λ) by the continuant's recurrence (rescaled as it goes: p grows like λ^{2N}).
    fn newton_ratio(&self, z: c64) -> c64 {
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

    /// Q(λ)'s diagonal, and its off-diagonal (symmetric).
    fn q_at(&self, z: c64, diag: &mut [c64], off: &mut [c64]) {
        for i in 0..self.n() {
            diag[i] = z * z * self.mass[i] + z * self.c_diag[i] + self.k_diag[i];
        }
        for i in 0..self.n().saturating_sub(1) {
            off[i] = z * self.c_off[i] + self.k_off[i];
        }
    }

    /// The undamped circular frequencies, ascending: the eigenvalues ω² of the symmetric
    /// tridiagonal M^{-½}K_S M^{-½}.
    fn undamped(&self) -> Option<Vec<f64>> {
        let n = self.n();
        let s: Vec<f64> = self.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
        let mut d: Vec<f64> = (0..n).map(|i| self.k_diag[i] * s[i] * s[i]).collect();
        let mut e: Vec<f64> =
            (0..n).map(|i| if i + 1 < n { self.k_off[i] * s[i] * s[i + 1] } else { 0.0 }).collect();
        tridiagonal::symmetric_eigenvalues(&mut d, &mut e)?;
        d.sort_by(f64::total_cmp);
        d.iter().map(|&x| (x > 0.0).then(|| x.sqrt())).collect()
    }

    /// The N eigenvalues with Im λ > 0 (ascending in |λ| as started), or `None`.
    fn upper_eigenvalues(&self, work: &mut Work) -> Option<Vec<c64>> {
        let n = self.n();
        let omega = self.undamped()?;
        // start each root at its undamped frequency, damped by the classical estimate
        // ζ = φᵀCφ / (2ω φᵀMφ) with the undamped mode shape φ (one step of inverse iteration)
        let ratios = self.modal_dampings(&omega, work)?;
        let mut z: Vec<c64> = omega
            .iter()
            .zip(&ratios)
            .map(|(&w, r)| {
                let zeta = (r / (2.0 * w)).clamp(0.0, 0.5);
                c64::new(-zeta * w, w * (1.0 - zeta * zeta).sqrt())
            })
            .collect();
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
    fn modal_dampings(&self, omega: &[f64], work: &mut Work) -> Option<Vec<f64>> {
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

    /// The size of Q(λ)'s terms near `z` (its entries cancel to nothing at a root): what a
    /// residual is round-off against (the runs keep the rows' sizes: [`TermScale`]).
    #[cfg(test)]
    fn term_scale(&self, z: c64) -> f64 {
        TermScale::of(self).at(z)
    }

    /// One step of inverse iteration at `z`: x ← Q(z)⁻¹x, normalised (`scale`: Q's
    /// [`TridiagonalQep::term_scale`] near z). The runs take it in batches
    /// ([`TridiagonalQep::batch_inverse_step`]); the tests measure backward errors with it.
    #[cfg(test)]
    fn inverse_step(&self, z: c64, x: &mut [c64], work: &mut Work, scale: f64) -> Option<()> {
        self.q_at(z, &mut work.diag, &mut work.off);
        tridiagonal::solve(&mut work.diag, &work.off, &mut work.solve, x, scale)?;
        normalise(x)
    }

    /// A vector no mode singles out, to start inverse iteration from, into `x`.
    fn start_vector(&self, x: &mut [c64]) {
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
    fn eigenpairs(&self, roots: &[c64], work: &mut Work) -> Option<(Vec<c64>, Vec<c64>)> {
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
    fn batch_inverse_step(&self, roots: &[c64], x: &mut [c64], work: &mut Work) -> Option<()> {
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
    fn rayleigh_step(&self, z: c64, x: &[c64], work: &mut Work) -> c64 {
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
    fn residual(&self, z: c64, x: &[c64], work: &mut Work) -> f64 {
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

    /// The modes, or `None` where this method does not apply (see the module's docs).
    pub(crate) fn state_modes(&self) -> Option<StateModes> {
        let n = self.n();
        let m2 = 2 * n;
        let mut work = Work::new(self);
        let upper = self.upper_eigenvalues(&mut work)?;
        let mut lam = vec![c64::new(0.0, 0.0); m2];
        let mut v = vec![c64::new(0.0, 0.0); m2 * m2];
        let mut vinv = vec![c64::new(0.0, 0.0); m2 * m2];
        let (roots, vectors) = self.eigenpairs(&upper, &mut work)?;
        let (mut phi, mut cphi, mut mphi) =
            (vec![c64::new(0.0, 0.0); n], vec![c64::new(0.0, 0.0); n], vec![c64::new(0.0, 0.0); n]);
        for (j, (&z, xs)) in roots.iter().zip(vectors.chunks_exact(n)).enumerate() {
            phi.copy_from_slice(xs);
            // a unit state vector (φ, λφ), as a general solver returns it
            let s = 1.0 / (1.0 + z.norm_sqr()).sqrt();
            phi.iter_mut().for_each(|x| *x *= s);
            // C φ and M φ
            for i in 0..n {
                let mut y = phi[i] * self.c_diag[i];
                if i > 0 {
                    y += phi[i - 1] * self.c_off[i - 1];
                }
                if i + 1 < n {
                    y += phi[i + 1] * self.c_off[i];
                }
                cphi[i] = y;
                mphi[i] = phi[i] * self.mass[i];
            }
            // φᵀ(C + 2λM)φ, unconjugated
            let norm: c64 = (0..n).map(|i| phi[i] * (cphi[i] + mphi[i] * z * 2.0)).sum();
            if !(norm.norm_sqr() > 0.0) {
                return None;
            }
            let inv = norm.inv();
            let (a, b) = (2 * j, 2 * j + 1);
            lam[a] = z;
            lam[b] = z.conj();
            for i in 0..n {
                v[i * m2 + a] = phi[i];
                v[i * m2 + b] = phi[i].conj();
                v[(n + i) * m2 + a] = z * phi[i];
                v[(n + i) * m2 + b] = (z * phi[i]).conj();
                let top = (cphi[i] + mphi[i] * z) * inv;
                let bottom = mphi[i] * inv;
                vinv[a * m2 + i] = top;
                vinv[b * m2 + i] = top.conj();
                vinv[a * m2 + n + i] = bottom;
                vinv[b * m2 + n + i] = bottom.conj();
            }
        }
        Some(StateModes { lam, v, vinv })
    }
}

/// Work space of the eigenpairs: Q(λ)'s diagonal and off-diagonal, a single solve's (tests), and
/// a batch of N systems side by side ([`tridiagonal::solve_batch`]).
struct Work {
    /// the rows' term sizes
    term_scale: TermScale,
    diag: Vec<c64>,
    off: Vec<c64>,
    #[cfg(test)]
    solve: SolveSpace,
    batch: Batch,
}

/// N tridiagonal systems of N rows, entry i of system s at i·N + s, and their scales.
struct Batch {
    d: Vec<c64>,
    e: Vec<c64>,
    x: Vec<c64>,
    scales: Vec<f64>,
    space: SolveSpace,
}

impl Batch {
    /// Solve the first k systems of n rows in place ([`tridiagonal::solve_batch`]).
    fn solve(&mut self, n: usize, k: usize) -> Option<()> {
        let len = n * k;
        tridiagonal::solve_batch(
            &mut self.d[..len],
            &self.e[..len],
            &mut self.x[..len],
            &self.scales[..k],
            &mut self.space,
        )
    }
}

impl Work {
    fn new(q: &TridiagonalQep<'_>) -> Self {
        let n = q.n();
        let z = c64::new(0.0, 0.0);
        let batch = Batch {
            d: vec![z; n * n],
            e: vec![z; n * n],
            x: vec![z; n * n],
            scales: vec![0.0; n],
            space: SolveSpace::new(n * n),
        };
        Self {
            term_scale: TermScale::of(q),
            diag: vec![z; n],
            off: vec![z; n],
            #[cfg(test)]
            solve: SolveSpace::new(n),
            batch,
        }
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

/// Q(λ)'s terms in row i are at most m_i |λ|² + c_i |λ| + k_i (c_i, k_i: the absolute row sums
/// of C and K_S): their largest over the rows is what a residual is round-off against.
struct TermScale {
    rows: Vec<[f64; 3]>,
}

impl TermScale {
    fn of(q: &TridiagonalQep<'_>) -> Self {
        let n = q.n();
        let row_sum = |d: &[f64], o: &[f64], i: usize| {
            d[i].abs() + if i > 0 { o[i - 1].abs() } else { 0.0 } + if i + 1 < n { o[i].abs() } else { 0.0 }
        };
        let rows = (0..n)
            .map(|i| [q.mass[i], row_sum(q.c_diag, q.c_off, i), row_sum(q.k_diag, q.k_off, i)])
            .collect();
        Self { rows }
    }

    /// The size of Q(z)'s terms.
    fn at(&self, z: c64) -> f64 {
        let zn = z.norm_sqr().sqrt();
        self.rows.iter().map(|[m, c, k]| (m * zn + c) * zn + k).fold(0.0f64, f64::max)
    }
}

/// Entry i of the vector inverse iteration starts from (no mode singles it out).
#[inline]
fn start_entry(i: usize) -> c64 {
    c64::new(1.0 + 0.31 * i as f64, 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    /// A building's pattern: masses, storey springs, braces stuck where `kb > 0`, Rayleigh C.
    struct Case {
        mass: Vec<f64>,
        c_diag: Vec<f64>,
        c_off: Vec<f64>,
        k_diag: Vec<f64>,
        k_off: Vec<f64>,
    }

    fn chain(k: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = k.len();
        let diag = (0..n).map(|i| k[i] + if i + 1 < n { k[i + 1] } else { 0.0 }).collect();
        let off = (1..n).map(|i| -k[i]).collect();
        (diag, off)
    }

    fn case(mass: &[f64], k: &[f64], kb: &[f64], a0: f64, a1: f64) -> Case {
        let (kd, ko) = chain(k);
        let ks: Vec<f64> = k.iter().zip(kb).map(|(a, b)| a + b).collect();
        let (k_diag, k_off) = chain(&ks);
        Case {
            mass: mass.to_vec(),
            c_diag: (0..mass.len()).map(|i| a0 * mass[i] + a1 * kd[i]).collect(),
            c_off: ko.iter().map(|x| a1 * x).collect(),
            k_diag,
            k_off,
        }
    }

    impl Case {
        fn qep(&self) -> TridiagonalQep<'_> {
            TridiagonalQep {
                mass: &self.mass,
                c_diag: &self.c_diag,
                c_off: &self.c_off,
                k_diag: &self.k_diag,
                k_off: &self.k_off,
            }
        }

        /// The first-order matrix A = [[0, I], [−M⁻¹K_S, −M⁻¹C]], dense.
        fn state_matrix(&self) -> Mat<f64> {
            let n = self.mass.len();
            let tri = |d: &[f64], o: &[f64], i: usize, j: usize| {
                if i == j {
                    d[i]
                } else if i == j + 1 {
                    o[j]
                } else if j == i + 1 {
                    o[i]
                } else {
                    0.0
                }
            };
            Mat::from_fn(2 * n, 2 * n, |i, j| {
                if i < n {
                    if j == i + n { 1.0 } else { 0.0 }
                } else {
                    let r = i - n;
                    if j < n {
                        -tri(&self.k_diag, &self.k_off, r, j) / self.mass[r]
                    } else {
                        -tri(&self.c_diag, &self.c_off, r, j - n) / self.mass[r]
                    }
                }
            })
        }
    }

    /// A small deterministic generator (no dependency for a handful of numbers).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn random_case(rng: &mut Lcg, n: usize) -> Case {
        let mass: Vec<f64> = (0..n).map(|_| 1.0e4 * (0.5 + rng.next())).collect();
        let k: Vec<f64> = (0..n).map(|_| 1.0e7 * (0.3 + rng.next())).collect();
        let kb: Vec<f64> =
            (0..n).map(|i| if rng.next() < 0.5 { k[i] * 3.0 * rng.next() } else { 0.0 }).collect();
        // ξ ≈ 0.02–0.07 around the fundamental
        let w1 = (k.iter().fold(f64::MAX, |a, &b| a.min(b)) / mass.iter().sum::<f64>()).sqrt();
        let xi = 0.02 + 0.05 * rng.next();
        case(&mass, &k, &kb, xi * w1, xi / (4.0 * w1))
    }

    /// faer's general eigenvalues of A, the reference.
    fn general_eigenvalues(c: &Case) -> Vec<c64> {
        c.state_matrix().eigenvalues().unwrap_or_else(|e| panic!("{e:?}"))
    }

    #[test]
    fn eigenvalues_equal_the_general_solvers_to_round_off() {
        let mut rng = Lcg(7);
        for n in [1, 2, 3, 5, 10, 17, 30] {
            let mut worst_seen = 0.0f64;
            for _ in 0..6 {
                let c = random_case(&mut rng, n);
                let modes = c.qep().state_modes().unwrap_or_else(|| panic!("N = {n}: no structured modes"));
                let reference = general_eigenvalues(&c);
                let scale = reference.iter().fold(0.0f64, |a, z| a.max(z.norm()));
                // each reference eigenvalue has its own structured one within round-off (the
                // first-order matrix's eigenvalues carry ε‖A‖ times their condition)
                assert_eq!(modes.lam.len(), reference.len());
                let mut taken = vec![false; modes.lam.len()];
                for r in &reference {
                    let (k, nearest) = modes
                        .lam
                        .iter()
                        .enumerate()
                        .filter(|(k, _)| !taken[*k])
                        .map(|(k, z)| (k, (z - r).norm()))
                        .fold((usize::MAX, f64::MAX), |a, b| if b.1 < a.1 { b } else { a });
                    assert!(nearest < 1e-11 * scale, "N = {n}: {r} has no match ({nearest:e})");
                    taken[k] = true;
                    worst_seen = worst_seen.max(nearest / scale);
                }
            }
            eprintln!("N = {n}: eigenvalues within {worst_seen:.1e} of the largest");
        }
    }

    #[test]
    fn state_modes_satisfy_a_v_equals_v_lambda_and_v_inverse_inverts() {
        let mut rng = Lcg(11);
        for n in [1, 4, 10, 30] {
            let c = random_case(&mut rng, n);
            let m2 = 2 * n;
            let a = c.state_matrix();
            let modes = c.qep().state_modes().unwrap_or_else(|| panic!("N = {n}: no structured modes"));
            let v = Mat::from_fn(m2, m2, |i, j| modes.v[i * m2 + j]);
            let vinv = Mat::from_fn(m2, m2, |i, j| modes.vinv[i * m2 + j]);
            let ac = Mat::from_fn(m2, m2, |i, j| c64::new(a[(i, j)], 0.0));
            let av = &ac * &v;
            let anorm = (0..m2).map(|i| (0..m2).map(|j| a[(i, j)].abs()).sum::<f64>()).fold(0.0, f64::max);
            for k in 0..m2 {
                for i in 0..m2 {
                    let r = av[(i, k)] - v[(i, k)] * modes.lam[k];
                    assert!(r.norm() < 1e-12 * anorm, "N = {n}: residual {r} at ({i}, {k})");
                }
            }
            let prod = &vinv * &v;
            for i in 0..m2 {
                for j in 0..m2 {
                    let want = if i == j { 1.0 } else { 0.0 };
                    let err = (prod[(i, j)] - want).norm();
                    assert!(err < 1e-12, "N = {n}: (V⁻¹V)[{i},{j}] off by {err:e}");
                }
            }
        }
    }

    #[test]
    fn structured_eigenvalues_have_the_smaller_backward_error() {
        // min |Q(λ)x| / |x| at each structured eigenvalue and at the general solver's, by the
        // same two steps of inverse iteration at that λ, against |λ|² max m: ours are round-off
        // of the quadratic problem, the first-order matrix's carry its scaling
        let mut rng = Lcg(7);
        for n in [2, 10, 30] {
            let (mut ours, mut general) = (0.0f64, 0.0f64);
            for _ in 0..6 {
                let c = random_case(&mut rng, n);
                let q = c.qep();
                let modes = q.state_modes().unwrap_or_else(|| panic!("N = {n}: no structured modes"));
                let mut work = Work::new(&q);
                let mass = c.mass.iter().fold(0.0f64, |a, &b| a.max(b));
                let mut backward = |z: c64| {
                    let mut x = vec![c64::new(0.0, 0.0); n];
                    q.start_vector(&mut x);
                    for _ in 0..2 {
                        q.inverse_step(z, &mut x, &mut work, q.term_scale(z))
                            .unwrap_or_else(|| panic!("N = {n}: no vector at {z}"));
                    }
                    q.residual(z, &x, &mut work) / (z.norm_sqr() * mass)
                };
                for r in general_eigenvalues(&c).iter().filter(|r| r.im > 0.0) {
                    let near = |z: &&c64| (*z - r).norm();
                    let mine = modes.lam.iter().min_by(|a, b| near(a).total_cmp(&near(b))).copied();
                    let mine = mine.unwrap_or_else(|| panic!("no eigenvalues"));
                    ours = ours.max(backward(mine));
                    general = general.max(backward(*r));
                }
            }
            eprintln!("N = {n}: backward error {ours:.1e} (structured), {general:.1e} (general)");
            assert!(ours < 5e-13 && ours <= general, "N = {n}: {ours:e} against {general:e}");
        }
    }

    #[test]
    fn one_storey_is_the_sdof_roots() {
        // m λ² + c λ + k = 0: λ = −ξω ± iω√(1 − ξ²)
        let (m, k, xi): (f64, f64, f64) = (2.0e4, 3.0e6, 0.05);
        let w = (k / m).sqrt();
        let c = case(&[m], &[k], &[0.0], 2.0 * xi * w, 0.0);
        let modes = c.qep().state_modes().unwrap_or_else(|| panic!("no structured modes"));
        let want = c64::new(-xi * w, w * (1.0 - xi * xi).sqrt());
        assert!((modes.lam[0] - want).norm() < 1e-14 * w, "{} vs {want}", modes.lam[0]);
    }

    #[test]
    fn overdamped_modes_are_left_to_the_general_solver() {
        // ξ = 1.5 at the only mode: two real roots, which conjugate pairs cannot hold
        let (m, k) = (1.0, 100.0);
        let c = case(&[m], &[k], &[0.0], 2.0 * 1.5 * 10.0, 0.0);
        assert!(c.qep().state_modes().is_none());
        // a tall building whose stiffness-proportional damping overdamps its top modes
        let n = 30;
        let c = case(&vec![1.0; n], &vec![1.0e4; n], &vec![0.0; n], 0.1, 0.05);
        assert!(c.qep().state_modes().is_none());
    }
}
