//! Small dense linear algebra for the Rosenbrock stages: LU with partial pivoting, and the
//! inverse the stages apply (cofactors up to 3×3).
//!
//! Hand-written rather than faer: the matrices are 4×4 to 6×6 on the stack, solved millions of
//! times; a fixed-size loop the compiler unrolls beats any general library call here.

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
/// multiply–subtracts on it, the product one level (measured: spectra runs 12 % faster).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Inverse<const N: usize>([[f64; N]; N]);

impl<const N: usize> Inverse<N> {
    /// `a⁻¹`, by cofactors for N ≤ 3 (a shallow expression), by LU with partial pivoting
    /// otherwise; `None` if `a` is singular or the inverse is not finite. Inlined: a
    /// Rosenbrock step inverts once, and the call and the per-entry checks were a tenth of a
    /// spectrum run (measured).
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
}
