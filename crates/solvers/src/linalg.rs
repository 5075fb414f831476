//! Small dense linear algebra on fixed-size arrays, for systems of the models' size (2×2 and
//! 3×3): the iteration-matrix inverse the Rosenbrock stages apply (`Inverse`, cofactors up to
//! 3×3, LU beyond), LU with partial pivoting, and for callers outside the kernels a pivoted
//! solve ([`solve_leading`]) and a cyclic-Jacobi symmetric eigen-decomposition
//! ([`symmetric_eigen`]) on the leading n×n block of an `[[f64; N]; N]`.
//!
//! Hand-written rather than faer: the matrices live on the stack and are solved millions of
//! times; a fixed-size loop the compiler unrolls beats a general library call at this size.

/// An LU factorisation `P A = L U` of an N×N matrix, stored in place.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lu<const N: usize> {
    lu: [[f64; N]; N],
    /// 1 / U_ii: back substitution multiplies (divisions would sit on its critical path)
    inv_diag: [f64; N],
    perm: [usize; N],
}

impl<const N: usize> Lu<N> {
    /// Factorise `a`; `None` if a pivot is zero or not finite (singular matrix).
    pub(crate) fn factor(mut a: [[f64; N]; N]) -> Option<Self> {
        let mut perm = [0usize; N];
        for (i, p) in perm.iter_mut().enumerate() {
            *p = i;
        }
        for k in 0..N {
            let mut piv = k;
            let mut best = a[k][k].abs();
            for (i, row) in a.iter().enumerate().skip(k + 1) {
                if row[k].abs() > best {
                    best = row[k].abs();
                    piv = i;
                }
            }
            if !(best > 0.0) || !best.is_finite() {
                return None;
            }
            if piv != k {
                a.swap(piv, k);
                perm.swap(piv, k);
            }
            let inv = 1.0 / a[k][k];
            for i in k + 1..N {
                let l = a[i][k] * inv;
                a[i][k] = l;
                if l != 0.0 {
                    for j in k + 1..N {
                        a[i][j] -= l * a[k][j];
                    }
                }
            }
        }
        let mut inv_diag = [0.0; N];
        for i in 0..N {
            inv_diag[i] = 1.0 / a[i][i];
        }
        Some(Self { lu: a, inv_diag, perm })
    }

    /// Solve `A x = b`.
    pub(crate) fn solve(&self, b: &[f64; N]) -> [f64; N] {
        let mut x = [0.0; N];
        for i in 0..N {
            x[i] = b[self.perm[i]];
        }
        for i in 0..N {
            let mut s = x[i];
            for j in 0..i {
                s -= self.lu[i][j] * x[j];
            }
            x[i] = s;
        }
        for i in (0..N).rev() {
            let mut s = x[i];
            for j in i + 1..N {
                s -= self.lu[i][j] * x[j];
            }
            x[i] = s * self.inv_diag[i];
        }
        x
    }
}

/// The inverse of a small matrix, for solving with it several times: each solve is then a
/// matrix–vector product of independent rows. A Rosenbrock step's stages are a chain (each
/// stage's right-hand side needs the previous stage's solution), and the chain's latency, not
/// its arithmetic, sets the cost of a step: forward and back substitution put six dependent
/// multiply–subtracts on it, the product one level.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Inverse<const N: usize>([[f64; N]; N]);

impl<const N: usize> Inverse<N> {
    /// `a⁻¹`, by cofactors for N ≤ 3 (a shallow expression), by LU with partial pivoting
    /// otherwise; `None` if `a` is singular or the inverse is not finite. Inlined, and one
    /// finiteness test for all entries: a Rosenbrock step inverts once, on its critical path.
    #[inline(always)]
    pub(crate) fn of(a: [[f64; N]; N]) -> Option<Self> {
        let mut inv = [[0.0; N]; N];
        match N {
            1 => inv[0][0] = 1.0 / a[0][0],
            2 => {
                let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
                let r = 1.0 / det;
                inv[0][0] = a[1][1] * r;
                inv[0][1] = -a[0][1] * r;
                inv[1][0] = -a[1][0] * r;
                inv[1][1] = a[0][0] * r;
            }
            3 => {
                // adjugate: inv[j][i] = cofactor(i, j) / det
                let c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
                let c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2];
                let c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
                let det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
                let r = 1.0 / det;
                inv[0][0] = c00 * r;
                inv[1][0] = c01 * r;
                inv[2][0] = c02 * r;
                inv[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) * r;
                inv[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) * r;
                inv[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) * r;
                inv[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) * r;
                inv[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) * r;
                inv[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) * r;
            }
            _ => {
                let lu = Lu::factor(a)?;
                for j in 0..N {
                    let mut e = [0.0; N];
                    e[j] = 1.0;
                    let col = lu.solve(&e);
                    for i in 0..N {
                        inv[i][j] = col[i];
                    }
                }
            }
        }
        // one test for all: a NaN or an infinity anywhere makes the sum non-finite
        inv.iter().flatten().sum::<f64>().is_finite().then_some(Self(inv))
    }

    /// `a⁻¹ b`.
    #[inline(always)]
    pub(crate) fn apply(&self, b: &[f64; N]) -> [f64; N] {
        let mut x = [0.0; N];
        for i in 0..N {
            let mut s = 0.0;
            for j in 0..N {
                s += self.0[i][j] * b[j];
            }
            x[i] = s;
        }
        x
    }
}

/// Solve `a x = b` on the leading `n × n` block (`n ≤ N`) by Gaussian elimination with partial
/// pivoting; the entries of `x` past `n` are 0. `None` if the block is singular or the solution
/// is not finite.
pub fn solve_leading<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N], n: usize) -> Option<[f64; N]> {
    debug_assert!(n <= N, "block {n} of a {N}×{N} matrix");
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))?;
        if !(a[p][k].abs() > 0.0) || !a[p][k].is_finite() {
            return None;
        }
        a.swap(p, k);
        b.swap(p, k);
        for i in k + 1..n {
            let l = a[i][k] / a[k][k];
            for j in k..n {
                a[i][j] -= l * a[k][j];
            }
            b[i] -= l * b[k];
        }
    }
    let mut x = [0.0; N];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| a[i][j] * x[j]).sum();
        x[i] = (b[i] - s) / a[i][i];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Eigen-decomposition `g = V diag(λ) Vᵀ` of the symmetric leading `n × n` block of `g`
/// (`n ≤ N`) by cyclic Jacobi rotations (at most 30 sweeps, until the off-diagonal mass is below
/// 1e-30 of the diagonal's). Returns (λ, V) with the eigenvectors as V's columns, unsorted; past
/// `n`, λ holds g's diagonal and V the identity.
pub fn symmetric_eigen<const N: usize>(mut g: [[f64; N]; N], n: usize) -> ([f64; N], [[f64; N]; N]) {
    debug_assert!(n <= N, "block {n} of a {N}×{N} matrix");
    let mut v = [[0.0; N]; N];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for _sweep in 0..30 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .filter(|(i, j)| i != j)
            .map(|(i, j)| g[i][j] * g[i][j])
            .sum();
        let diag: f64 = (0..n).map(|i| g[i][i] * g[i][i]).sum();
        if off <= 1e-30 * diag {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if g[p][q] == 0.0 {
                    continue;
                }
                let theta = (g[q][q] - g[p][p]) / (2.0 * g[p][q]);
                let sign = if theta >= 0.0 { 1.0 } else { -1.0 };
                let t = sign / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let sn = t * c;
                // G ← Jᵀ G J with the rotation J in the (p, q) plane
                for k in 0..n {
                    let (gkp, gkq) = (g[k][p], g[k][q]);
                    g[k][p] = c * gkp - sn * gkq;
                    g[k][q] = sn * gkp + c * gkq;
                }
                for k in 0..n {
                    let (gpk, gqk) = (g[p][k], g[q][k]);
                    g[p][k] = c * gpk - sn * gqk;
                    g[q][k] = sn * gpk + c * gqk;
                }
                for row in v.iter_mut().take(n) {
                    let (vp, vq) = (row[p], row[q]);
                    row[p] = c * vp - sn * vq;
                    row[q] = sn * vp + c * vq;
                }
            }
        }
    }
    (std::array::from_fn(|i| g[i][i]), v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_system_that_needs_pivoting() {
        let a = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]];
        let x_true = [1.0, -2.0, 0.5];
        let mut b = [0.0; 3];
        for i in 0..3 {
            for j in 0..3 {
                b[i] += a[i][j] * x_true[j];
            }
        }
        let x = Lu::factor(a).expect("regular").solve(&b);
        for i in 0..3 {
            assert!((x[i] - x_true[i]).abs() < 1e-14);
        }
        assert!(Lu::factor([[1.0, 2.0], [2.0, 4.0]]).is_none());
    }

    #[test]
    fn inverses_agree_with_lu_and_multiply_to_the_identity() {
        // a badly scaled 3×3 like a Rosenbrock iteration matrix of the slip-rate damper (rows
        // 1e2 to 1e8), a general 3×3 that needs pivoting, a 2×2 and a 4×4 (the LU path)
        let scaled = [[400.0, -1.0, 0.0], [1.6e4, 410.0, 6e-3], [0.0, -8e7, 2.5e3]];
        let general = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]];
        check(scaled);
        check(general);
        check([[2.0, 1.0], [-1.0, 3.0]]);
        check([[4.0, 1.0, 0.0, 2.0], [1.0, 3.0, 1.0, 0.0], [0.0, 1.0, 5.0, 1.0], [2.0, 0.0, 1.0, 6.0]]);
        assert!(Inverse::of([[1.0, 2.0], [2.0, 4.0]]).is_none());
        assert!(Inverse::of([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]]).is_none());
    }

    fn check<const N: usize>(a: [[f64; N]; N]) {
        let inv = Inverse::of(a).expect("regular");
        let lu = Lu::factor(a).expect("regular");
        for j in 0..N {
            let mut b = [0.0; N];
            for (i, bi) in b.iter_mut().enumerate() {
                *bi = (i as f64 + 1.0) * if (i + j) % 2 == 0 { 1.0 } else { -0.7 };
            }
            let (x, y) = (lu.solve(&b), inv.apply(&b));
            let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..N {
                assert!((x[i] - y[i]).abs() <= 1e-12 * scale, "{N}x{N}: {x:?} vs {y:?}");
            }
            // A · (A⁻¹ b) = b
            for i in 0..N {
                let r: f64 = (0..N).map(|k| a[i][k] * y[k]).sum();
                let row = (0..N).map(|k| (a[i][k] * y[k]).abs()).sum::<f64>();
                assert!((r - b[i]).abs() <= 1e-12 * row.max(b[i].abs()), "{N}x{N} row {i}: {r} vs {}", b[i]);
            }
        }
    }

    #[test]
    fn the_pivoted_solve_leaves_no_residual_on_the_leading_block() {
        // a 3×3 whose first pivot is zero, and its leading 2×2 block (the rest is ignored)
        let a = [[0.0, 2.0, 1.0], [1.0, 1e-3, 0.0], [3.0, 0.5, 1.0]];
        let b = [1.0, -2.0, 0.25];
        for n in [1, 2, 3] {
            let a_n = if n == 1 { [[2.0, 9.0, 9.0], [9.0, 9.0, 9.0], [9.0, 9.0, 9.0]] } else { a };
            let x = super::solve_leading(a_n, b, n).expect("regular");
            for i in 0..n {
                let r: f64 = (0..n).map(|k| a_n[i][k] * x[k]).sum();
                assert!((r - b[i]).abs() <= 1e-14, "n = {n}, row {i}: {r} vs {}", b[i]);
            }
            assert!(x[n..].iter().all(|&v| v == 0.0), "n = {n}: {x:?}");
        }
        assert!(super::solve_leading([[1.0, 2.0, 7.0], [2.0, 4.0, 1.0], [0.0; 3]], [1.0; 3], 2).is_none());
        assert!(super::solve_leading([[1.0, 2.0], [2.0, 4.0 + 1e-300]], [1.0, 0.0], 2).is_none());
    }

    #[test]
    fn the_jacobi_eigen_decomposition_reconstructs_the_matrix() {
        // a Gram-like 3×3 with a spread of eigenvalues, a diagonal one, and a 2×2 block against
        // its closed-form eigenvalues (tr/2 ± √((tr/2)² − det))
        let cases: [([[f64; 3]; 3], usize); 3] = [
            ([[4.0, 1.0, -2.0], [1.0, 2.0, 0.5], [-2.0, 0.5, 1e-3]], 3),
            ([[3.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 2.0]], 3),
            ([[2.0, 0.7, 5.0], [0.7, -1.0, 5.0], [5.0, 5.0, 5.0]], 2),
        ];
        for (g, n) in cases {
            let (lambda, v) = super::symmetric_eigen(g, n);
            let scale = (0..n).map(|i| lambda[i].abs()).fold(0.0, f64::max);
            for i in 0..n {
                for j in 0..n {
                    let vlv: f64 = (0..n).map(|k| v[i][k] * lambda[k] * v[j][k]).sum();
                    assert!(
                        (vlv - g[i][j]).abs() <= 1e-14 * scale,
                        "n = {n} ({i}, {j}): {vlv} vs {}",
                        g[i][j]
                    );
                    let vtv: f64 = (0..n).map(|k| v[k][i] * v[k][j]).sum();
                    let id = if i == j { 1.0 } else { 0.0 };
                    assert!((vtv - id).abs() <= 1e-14, "n = {n}: VᵀV ({i}, {j}) = {vtv}");
                }
            }
            if n == 2 {
                let (half_tr, det) = (0.5 * (g[0][0] + g[1][1]), g[0][0] * g[1][1] - g[0][1] * g[1][0]);
                let r = (half_tr * half_tr - det).sqrt();
                let (mut got, want) = ([lambda[0], lambda[1]], [half_tr - r, half_tr + r]);
                got.sort_by(f64::total_cmp);
                for k in 0..2 {
                    assert!((got[k] - want[k]).abs() <= 1e-14 * scale, "{got:?} vs {want:?}");
                }
            }
        }
    }
}
