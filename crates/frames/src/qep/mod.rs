//! The structured solver of a stick/slip pattern's modes ([`crate::pattern_modes`]): the
//! quadratic eigenproblem (λ²M + λC + K_S)φ = 0 with M diagonal, C and K_S tridiagonal. The
//! eigenvalues are the roots of the continuant det(λ²M + λC + K_S), found by Aberth–Ehrlich
//! iteration from the bare frame's modes braced (`start.rs`) or the undamped frequencies; each
//! vector by tridiagonal inverse iteration with a Rayleigh-functional refinement of its root;
//! V⁻¹ from the symmetric pencil's orthogonality.
//! O(N²) a pattern; `None` wherever it does not apply (overdamped modes). Here: the problem, its
//! terms' scale, the modes' assembly and the work space; the roots in `roots.rs` from the starts
//! of `start.rs`, the vectors in `vectors.rs`.

use crate::pattern_modes::StateModes;
use crate::tridiagonal::{self, SolveSpace};
use faer::c64;

mod roots;
mod start;
#[cfg(test)]
mod tests;
mod vectors;

pub(crate) use start::BareStart;

/// The pattern's matrices: M = diag(`mass`), C and K_S tridiagonal and symmetric (diagonals
/// of N, off-diagonals of N − 1).
pub(crate) struct TridiagonalQep<'a> {
    pub mass: &'a [f64],
    pub c_diag: &'a [f64],
    pub c_off: &'a [f64],
    pub k_diag: &'a [f64],
    pub k_off: &'a [f64],
}

impl TridiagonalQep<'_> {
    fn n(&self) -> usize {
        self.mass.len()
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

    /// The size of Q(λ)'s terms near `z` (its entries cancel to nothing at a root): what a
    /// residual is round-off against (the runs keep the rows' sizes: [`TermScale`]).
    #[cfg(test)]
    fn term_scale(&self, z: c64) -> f64 {
        TermScale::of(self).at(z)
    }

    /// The modes, or `None` where this method does not apply (see the module's docs); the
    /// roots' iteration from `start` if given (one root per mode, Im λ > 0: [`BareStart`]), else
    /// (or if it fails from there) from the undamped frequencies.
    pub(crate) fn state_modes(&self, start: Option<&[c64]>) -> Option<StateModes> {
        let n = self.n();
        let m2 = 2 * n;
        let mut work = Work::new(self);
        let upper = self.upper_eigenvalues(&mut work, start)?;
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
