//! Small dense linear algebra of the extrapolation (n ≤ 3, once per attempt: no library call
//! pays): a solve with partial pivoting and a symmetric eigen-decomposition.
// The public equivalents planned for `solvers::linalg` replace this file once they land.

/// Dimension of the states the extrapolation handles (u, u̇ and at most one damper state).
pub(super) const DIMS: usize = 3;
pub(super) type Vec3 = [f64; DIMS];
pub(super) type Mat3 = [[f64; DIMS]; DIMS];

/// Solve `a x = b` on the leading `n × n` block by Gaussian elimination with partial pivoting;
/// `None` if singular. (3×3 at most, once per extrapolation attempt: no library call pays.)
pub(super) fn solve_small(mut a: Mat3, mut b: Vec3, n: usize) -> Option<Vec3> {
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
    let mut x = [0.0; DIMS];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| a[i][j] * x[j]).sum();
        x[i] = (b[i] - s) / a[i][i];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Eigen-decomposition `g = V diag(λ) Vᵀ` of a symmetric matrix (leading `n × n`) by cyclic
/// Jacobi rotations; returns (λ, V with eigenvectors as columns).
pub(super) fn symmetric_eigen(mut g: Mat3, n: usize) -> (Vec3, Mat3) {
    let mut v = [[0.0; DIMS]; DIMS];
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
    fn jacobi_recovers_the_eigen_decomposition_of_a_symmetric_matrix() {
        let g = [[4.0, 1.0, -2.0], [1.0, 2.0, 0.5], [-2.0, 0.5, 3.0]];
        let (lambda, v) = symmetric_eigen(g, 3);
        for k in 0..3 {
            // G v_k = λ_k v_k, ‖v_k‖ = 1
            let norm: f64 = (0..3).map(|i| v[i][k] * v[i][k]).sum();
            assert!((norm - 1.0).abs() < 1e-12);
            for i in 0..3 {
                let gv: f64 = (0..3).map(|j| g[i][j] * v[j][k]).sum();
                assert!((gv - lambda[k] * v[i][k]).abs() < 1e-12, "{gv} vs {}", lambda[k] * v[i][k]);
            }
        }
        // trace and determinant are invariants
        assert!((lambda.iter().sum::<f64>() - 9.0).abs() < 1e-12);
        let det = 4.0 * (6.0 - 0.25) - 1.0 * (3.0 + 1.0) - 2.0 * (0.5 + 4.0);
        assert!((lambda.iter().product::<f64>() - det).abs() < 1e-10);
    }
}
