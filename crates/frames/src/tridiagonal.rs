//! Three kernels on tridiagonal matrices for the stick/slip patterns: for their modes
//! ([`crate::qep`]) the eigenvalues of a real symmetric one (implicit QL) and a solve with a
//! complex symmetric one (Gaussian elimination with partial pivoting), and for their static
//! offsets the LDLᵀ factors of a real positive definite one. Hand-written because faer's dense routines would first
//! reduce or factorise what is already banded (ARCHITECTURE.md says why it matters here).

use faer::c64;

/// √(a² + b²) without hypot's care for overflow (matrix entries of ordinary size).
#[inline]
fn pythag(a: f64, b: f64) -> f64 {
    (a * a + b * b).sqrt()
}

/// The eigenvalues of the symmetric tridiagonal matrix with diagonal `d` and off-diagonal `e`
/// (`e[i]` joins i and i + 1; `e[n − 1]` is work space), into `d`, unordered: the implicit QL
/// method with Wilkinson's shift (EISPACK's tql1). `None` if an eigenvalue takes over 40
/// sweeps.
pub(crate) fn symmetric_eigenvalues(d: &mut [f64], e: &mut [f64]) -> Option<()> {
    let n = d.len();
    if n == 0 {
        return Some(());
    }
    e[n - 1] = 0.0;
    for l in 0..n {
        let mut sweeps = 0;
        loop {
            // the first negligible off-diagonal from l on splits the matrix
            let mut m = l;
            while m + 1 < n && e[m].abs() > f64::EPSILON * (d[m].abs() + d[m + 1].abs()) {
                m += 1;
            }
            if m == l {
                break;
            }
            sweeps += 1;
            if sweeps > 40 {
                return None;
            }
            let mut g = (d[l + 1] - d[l]) / (2.0 * e[l]);
            let mut r = pythag(g, 1.0);
            g = d[m] - d[l] + e[l] / (g + r.copysign(g));
            let (mut s, mut c, mut p) = (1.0, 1.0, 0.0);
            let mut deflated = false;
            for i in (l..m).rev() {
                let f = s * e[i];
                let b = c * e[i];
                r = pythag(f, g);
                e[i + 1] = r;
                if r == 0.0 {
                    d[i + 1] -= p;
                    e[m] = 0.0;
                    deflated = true;
                    break;
                }
                let ri = 1.0 / r;
                s = f * ri;
                c = g * ri;
                g = d[i + 1] - p;
                r = (d[i] - g) * s + 2.0 * c * b;
                p = s * r;
                d[i + 1] = g + p;
                g = c * r - b;
            }
            if !deflated {
                d[l] -= p;
                e[l] = g;
                e[m] = 0.0;
            }
        }
    }
    d.iter().all(|x| x.is_finite()).then_some(())
}

/// The LDLᵀ factors of a real symmetric positive definite tridiagonal matrix (a pattern's K_S:
/// the static offsets and the ramps' particular solutions solve with it), without pivoting,
/// which such a matrix does not need.
pub(crate) struct SpdFactor {
    /// L's subdiagonal
    lower: Vec<f64>,
    /// 1/D
    pivot_inv: Vec<f64>,
}

impl SpdFactor {
    /// The factors of the matrix with diagonal `d` and off-diagonal `e` (`e[i]` joining i and
    /// i + 1), or `None` if a pivot is not positive (the matrix is not positive definite).
    pub(crate) fn new(d: &[f64], e: &[f64]) -> Option<Self> {
        let n = d.len();
        let mut lower = vec![0.0; n.saturating_sub(1)];
        let mut pivot_inv = vec![0.0; n];
        let mut pivot = *d.first()?;
        for i in 0..n {
            if i > 0 {
                lower[i - 1] = e[i - 1] * pivot_inv[i - 1];
                pivot = d[i] - lower[i - 1] * e[i - 1];
            }
            if !(pivot > 0.0 && pivot.is_finite()) {
                return None;
            }
            pivot_inv[i] = 1.0 / pivot;
        }
        Some(Self { lower, pivot_inv })
    }

    /// Solve T x = b in place.
    pub(crate) fn solve_in_place(&self, b: &mut [f64]) {
        let n = self.pivot_inv.len();
        for i in 1..n {
            b[i] -= self.lower[i - 1] * b[i - 1];
        }
        for (x, d) in b.iter_mut().zip(&self.pivot_inv) {
            *x *= d;
        }
        for i in (0..n.saturating_sub(1)).rev() {
            b[i] -= self.lower[i] * b[i + 1];
        }
    }
}

/// Work space of [`solve_batch`] for up to its length of entries (n rows times k systems).
pub(crate) struct SolveSpace {
    lower: Vec<c64>,
    upper: Vec<c64>,
    upper2: Vec<c64>,
    /// the reciprocals of the final pivots (the back substitution multiplies by them)
    pivot_inv: Vec<c64>,
}

impl SolveSpace {
    pub(crate) fn new(len: usize) -> Self {
        let z = c64::new(0.0, 0.0);
        Self { lower: vec![z; len], upper: vec![z; len], upper2: vec![z; len], pivot_inv: vec![z; len] }
    }
}

/// Solve T x = b in place for the complex symmetric tridiagonal T (diagonal `d`, overwritten;
/// off-diagonal `e`, `e[i]` joining i and i + 1) by Gaussian elimination with partial pivoting
/// (LAPACK's gtsv). A pivot below ε × `scale` (the size of T's terms) is replaced by that: T is
/// singular at an eigenvalue found to the last bit, and inverse iteration wants the solve
/// anyway. `None` only for a result that is not finite. (The runs solve in batches,
/// [`solve_batch`]; this one system is the tests' reference.)
#[cfg(test)]
pub(crate) fn solve(
    d: &mut [c64],
    e: &[c64],
    work: &mut SolveSpace,
    b: &mut [c64],
    scale: f64,
) -> Option<()> {
    solve_batch(d, e, b, &[scale], work)
}

/// Solve T_s x_s = b_s in place for k = `scales.len()` complex symmetric tridiagonal systems at
/// once, each as `solve` does one (partial pivoting, a pivot floored at ε × `scales[s]`), stored
/// row by row with the systems side by side (entry i of system s at i·k + s; `e` likewise, its
/// last row unused). The systems' eliminations are independent chains of divisions and
/// products, so stepping them together overlaps their latencies (one system alone waits on each
/// pivot's division); each system's result is its own solve's, bit for bit.
pub(crate) fn solve_batch(
    d: &mut [c64],
    e: &[c64],
    b: &mut [c64],
    scales: &[f64],
    work: &mut SolveSpace,
) -> Option<()> {
    let k = scales.len();
    let len = d.len();
    let n = len / k.max(1);
    let zero = c64::new(0.0, 0.0);
    let (dl, du, du2, pinv) =
        (&mut work.lower[..len], &mut work.upper[..len], &mut work.upper2[..len], &mut work.pivot_inv[..len]);
    let off = n.saturating_sub(1) * k;
    dl[..off].copy_from_slice(&e[..off]);
    du[..off].copy_from_slice(&e[..off]);
    du2.iter_mut().for_each(|x| *x = zero);
    // 1/x with one division (x's squared modulus), for a pivot floored at `tiny`
    let floored_inverse = |x: &mut c64, tiny: f64| {
        let mut m = x.norm_sqr();
        if m < tiny * tiny {
            *x = c64::new(tiny, 0.0);
            m = tiny * tiny;
        }
        x.conj() * (1.0 / m)
    };
    for i in 0..n.saturating_sub(1) {
        for (sys, scale) in scales.iter().enumerate() {
            let (r, r1) = (i * k + sys, (i + 1) * k + sys);
            if d[r].norm_sqr() >= dl[r].norm_sqr() {
                pinv[r] = floored_inverse(&mut d[r], f64::EPSILON * scale);
                let fact = dl[r] * pinv[r];
                d[r1] -= fact * du[r];
                b[r1] -= fact * b[r];
            } else {
                // swap rows i and i + 1; the second super-diagonal fills in (|dl| > |d| ≥ 0: no
                // floor)
                pinv[r] = dl[r].conj() * (1.0 / dl[r].norm_sqr());
                let fact = d[r] * pinv[r];
                d[r] = dl[r];
                let temp = d[r1];
                d[r1] = du[r] - fact * temp;
                if i + 2 < n {
                    du2[r] = du[r1];
                    du[r1] = -fact * du2[r];
                }
                du[r] = temp;
                let tb = b[r];
                b[r] = b[r1];
                b[r1] = tb - fact * b[r1];
            }
        }
    }
    if n > 0 {
        for (sys, scale) in scales.iter().enumerate() {
            let r = (n - 1) * k + sys;
            pinv[r] = floored_inverse(&mut d[r], f64::EPSILON * scale);
        }
    }
    for i in (0..n).rev() {
        for sys in 0..k {
            let r = i * k + sys;
            let mut x = b[r];
            if i + 1 < n {
                x -= du[r] * b[r + k];
            }
            if i + 2 < n {
                x -= du2[r] * b[r + 2 * k];
            }
            b[r] = x * pinv[r];
        }
    }
    b[..len].iter().all(|x| x.re.is_finite() && x.im.is_finite()).then_some(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// T x for the symmetric tridiagonal (d, e).
    fn apply(d: &[c64], e: &[c64], x: &[c64]) -> Vec<c64> {
        let n = d.len();
        (0..n)
            .map(|i| {
                let mut y = d[i] * x[i];
                if i > 0 {
                    y += e[i - 1] * x[i - 1];
                }
                if i + 1 < n {
                    y += e[i] * x[i + 1];
                }
                y
            })
            .collect()
    }

    #[test]
    fn the_positive_definite_factors_solve_and_refuse_an_indefinite_matrix() {
        // a graded chain (a shear building's stiffness with braces in two storeys) against the
        // product: T x = b for a known x
        let k = [3.0e7, 1.0e5, 2.5e7, 4.0e3, 8.0e6, 1.2e6];
        let n = k.len();
        let d: Vec<f64> = (0..n).map(|i| k[i] + if i + 1 < n { k[i + 1] } else { 0.0 }).collect();
        let e: Vec<f64> = (1..n).map(|i| -k[i]).collect();
        let x0: Vec<f64> = (0..n).map(|i| 1.0 - 0.37 * i as f64).collect();
        let mut b: Vec<f64> = (0..n)
            .map(|i| {
                d[i] * x0[i]
                    + if i > 0 { e[i - 1] * x0[i - 1] } else { 0.0 }
                    + if i + 1 < n { e[i] * x0[i + 1] } else { 0.0 }
            })
            .collect();
        SpdFactor::new(&d, &e).unwrap_or_else(|| panic!("positive definite")).solve_in_place(&mut b);
        for i in 0..n {
            assert!((b[i] - x0[i]).abs() < 1e-12, "x[{i}] = {} vs {}", b[i], x0[i]);
        }
        // tridiag(−1, 1, −1) has a negative eigenvalue: its second pivot is 1 − 1 = 0
        assert!(SpdFactor::new(&[1.0, 1.0, 1.0], &[-1.0, -1.0]).is_none());
    }

    #[test]
    fn the_pivoted_solve_inverts_where_every_row_must_swap() {
        // a diagonal far below the off-diagonal: each elimination step swaps rows (and the
        // second super-diagonal fills in), then one with a zero diagonal entry in the middle
        let n = 7;
        let e: Vec<c64> = (0..n - 1).map(|i| c64::new(1.0 + 0.1 * i as f64, -0.3)).collect();
        let x0: Vec<c64> = (0..n).map(|i| c64::new(i as f64 - 2.0, 0.5)).collect();
        for d0 in [
            (0..n).map(|i| c64::new(1e-4 * (i + 1) as f64, -1e-4)).collect::<Vec<_>>(),
            (0..n).map(|i| if i == 3 { c64::new(0.0, 0.0) } else { c64::new(2.5, 0.1) }).collect(),
        ] {
            let mut b = apply(&d0, &e, &x0);
            let mut d = d0.clone();
            solve(&mut d, &e, &mut SolveSpace::new(n), &mut b, 1.0).unwrap_or_else(|| panic!("not finite"));
            for i in 0..n {
                assert!((b[i] - x0[i]).norm() < 1e-12, "x[{i}] = {} vs {}", b[i], x0[i]);
            }
        }
    }

    /// One tridiagonal system: diagonal, off-diagonal, right-hand side, scale.
    struct System {
        d: Vec<c64>,
        e: Vec<c64>,
        b: Vec<c64>,
        scale: f64,
    }

    #[test]
    fn a_batch_of_systems_solves_as_each_alone() {
        // three systems side by side, one of which swaps rows at every step and one singular
        let n = 6;
        let systems: Vec<System> = (0..3)
            .map(|s| System {
                d: (0..n)
                    .map(|i| match s {
                        0 => c64::new(1e-4 * (i + 1) as f64, -1e-4),
                        1 => c64::new(2.0 - 2.0 * (std::f64::consts::PI / (n + 1) as f64).cos(), 0.0),
                        _ => c64::new(3.0 + 0.2 * i as f64, 0.4),
                    })
                    .collect(),
                e: (0..n).map(|i| c64::new(-1.0 + 0.05 * (i + s) as f64, 0.1 * s as f64)).collect(),
                b: (0..n).map(|i| c64::new(1.0 + 0.31 * i as f64, -0.2 * s as f64)).collect(),
                scale: 1.0 + s as f64,
            })
            .collect();
        let k = systems.len();
        let interleave = |f: fn(&System) -> &Vec<c64>| -> Vec<c64> {
            (0..n * k).map(|r| f(&systems[r % k])[r / k]).collect()
        };
        let (mut d, e, mut b) = (interleave(|s| &s.d), interleave(|s| &s.e), interleave(|s| &s.b));
        let scales: Vec<f64> = systems.iter().map(|s| s.scale).collect();
        solve_batch(&mut d, &e, &mut b, &scales, &mut SolveSpace::new(n * k))
            .unwrap_or_else(|| panic!("not finite"));
        for (s, sys) in systems.iter().enumerate() {
            let (mut d1, mut x) = (sys.d.clone(), sys.b.clone());
            solve(&mut d1, &sys.e, &mut SolveSpace::new(n), &mut x, sys.scale)
                .unwrap_or_else(|| panic!("not finite"));
            for i in 0..n {
                assert_eq!(b[i * k + s], x[i], "system {s}, row {i}");
            }
        }
    }

    #[test]
    fn a_singular_matrix_gives_its_null_vector() {
        // T = tridiag(−1, 2, −1) − μ I at its smallest eigenvalue μ = 2 − 2cos(π/(n+1)): the
        // solve of T x = 1 is dominated by sin(iπ/(n+1))
        let n = 6;
        let mu = 2.0 - 2.0 * (std::f64::consts::PI / (n + 1) as f64).cos();
        let mut d = vec![c64::new(2.0 - mu, 0.0); n];
        let e = vec![c64::new(-1.0, 0.0); n - 1];
        let mut x = vec![c64::new(1.0, 0.0); n];
        solve(&mut d, &e, &mut SolveSpace::new(n), &mut x, 4.0).unwrap_or_else(|| panic!("not finite"));
        let shape: Vec<f64> =
            (1..=n).map(|i| (i as f64 * std::f64::consts::PI / (n + 1) as f64).sin()).collect();
        let ratio = x[0].re / shape[0];
        for i in 0..n {
            assert!((x[i].re / ratio - shape[i]).abs() < 1e-9 && x[i].im.abs() < 1e-9 * ratio.abs(), "{i}");
        }
    }

    #[test]
    fn symmetric_eigenvalues_are_the_chains_closed_form() {
        // tridiag(−1, 2, −1): 2 − 2cos(jπ/(n+1)), and a graded one against its trace and its
        // Frobenius norm
        let n = 12;
        let mut d = vec![2.0; n];
        let mut e = vec![-1.0; n];
        symmetric_eigenvalues(&mut d, &mut e).unwrap_or_else(|| panic!("no convergence"));
        d.sort_by(f64::total_cmp);
        for (j, x) in d.iter().enumerate() {
            let want = 2.0 - 2.0 * ((j + 1) as f64 * std::f64::consts::PI / (n + 1) as f64).cos();
            assert!((x - want).abs() < 1e-14, "{j}: {x} vs {want}");
        }
        let d0: Vec<f64> = (0..n).map(|i| 10f64.powi(i as i32 % 4) + i as f64).collect();
        let e0: Vec<f64> = (0..n).map(|i| if i + 1 < n { 0.7 * (i + 1) as f64 } else { 0.0 }).collect();
        let (mut d, mut e) = (d0.clone(), e0.clone());
        symmetric_eigenvalues(&mut d, &mut e).unwrap_or_else(|| panic!("no convergence"));
        let trace: f64 = d0.iter().sum();
        assert!((d.iter().sum::<f64>() - trace).abs() < 1e-12 * trace);
        // and Σλ² = ‖T‖_F²
        let frobenius: f64 =
            d0.iter().map(|x| x * x).sum::<f64>() + 2.0 * e0.iter().map(|x| x * x).sum::<f64>();
        assert!((d.iter().map(|x| x * x).sum::<f64>() - frobenius).abs() < 1e-12 * frobenius);
    }
}
