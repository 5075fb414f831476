//! A stick/slip pattern's modes: eigenvalues Λ, V (state eigenvectors as columns) and V⁻¹ of
//! (λ²M + λC + K_S)φ = 0, by the structured solver ([`crate::qep`], O(N²)) where it applies and
//! passes its check, else by faer's general eigensolver of the 2N × 2N first-order matrix; and
//! the check itself, V V⁻¹ r = r on two test vectors.

use crate::error::FrameError;
use crate::qep::TridiagonalQep;
use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, c64};

/// The eigensolver of the stick/slip patterns.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PatternEigensolver {
    /// From the shear building's tridiagonal structure (O(N²) a pattern), with faer's general
    /// eigensolver for any pattern it does not apply to or whose checks it fails (overdamped
    /// modes, chiefly); `FrameWork::general_eigensolves` counts those.
    #[default]
    Structured,
    /// faer's general eigensolver of the 2N × 2N first-order matrix for every pattern: the
    /// reference the structured one is checked against.
    General,
}

/// The modes of the pattern with masses `mass`, stiffness `ks` and damping `c` (dense, N × N) by
/// `eigensolver`, and whether faer's general solver gave them. The structured solver is tried
/// only where K_S and C are tridiagonal (its roots from `start` if given, else from the undamped
/// start), and its modes are taken only if V⁻¹ inverts V to round-off.
pub(crate) fn pattern_modes(
    mass: &[f64],
    ks: &Mat<f64>,
    c: &Mat<f64>,
    eigensolver: PatternEigensolver,
    start: Option<&[c64]>,
) -> Result<(StateModes, bool), FrameError> {
    let n = mass.len();
    let banded =
        (0..n).all(|i| (0..n).all(|j| i.abs_diff(j) <= 1 || (ks[(i, j)] == 0.0 && c[(i, j)] == 0.0)));
    if eigensolver == PatternEigensolver::Structured && banded {
        let diag = |a: &Mat<f64>| -> Vec<f64> { (0..n).map(|i| a[(i, i)]).collect() };
        let off = |a: &Mat<f64>| -> Vec<f64> { (0..n.saturating_sub(1)).map(|i| a[(i, i + 1)]).collect() };
        let (c_diag, c_off, k_diag, k_off) = (diag(c), off(c), diag(ks), off(ks));
        let qep = TridiagonalQep { mass, c_diag: &c_diag, c_off: &c_off, k_diag: &k_diag, k_off: &k_off };
        // the structured modes come in exact conjugate pairs by construction
        let paired = Some(true);
        if let Some(m) =
            qep.state_modes(start).filter(|m| inverse_error(&m.v, &m.vinv, paired) < STRUCTURED_INVERSE_ERROR)
        {
            return Ok((m, false));
        }
    }
    Ok((general_modes(mass, ks, c)?, true))
}

/// The largest |V V⁻¹ r − r| / |r| over two vectors no pattern singles out: a defective or
/// nearly defective A (a critically damped mode) has no usable V⁻¹, and V (V⁻¹ r) then misses
/// r by about ε cond(V) (the whole product V V⁻¹ would cost as much as the inverse). `paired`:
/// whether the modes are known to come in exact conjugate pairs (`None`: look).
fn inverse_error(v: &[c64], vinv: &[c64], paired: Option<bool>) -> f64 {
    let m2 = (v.len() as f64).sqrt().round() as usize;
    // the structured modes come in exact conjugate pairs (2j, 2j + 1), V's columns and V⁻¹'s rows
    // both: for a real r, y = V⁻¹r pairs too, and V y is twice the real part of the first
    // members' sum (a quarter of the products); else every product
    let look = || {
        m2.is_multiple_of(2)
            && (0..m2 / 2).all(|j| {
                (0..m2).all(|i| {
                    v[i * m2 + 2 * j + 1] == v[i * m2 + 2 * j].conj()
                        && vinv[(2 * j + 1) * m2 + i] == vinv[2 * j * m2 + i].conj()
                })
            })
    };
    debug_assert!(
        paired != Some(true)
            || look()
            || v.iter().chain(vinv).any(|x| !(x.re.is_finite() && x.im.is_finite())),
        "modes said to be paired are not"
    );
    let paired = paired.unwrap_or_else(look);
    let (stride, weight) = if paired { (2, 2.0) } else { (1, 1.0) };
    let mut worst = 0.0f64;
    let mut y = vec![c64::new(0.0, 0.0); m2];
    for r in [|j: usize| 1.0 + j as f64 * 0.37, |j: usize| if j.is_multiple_of(2) { 1.0 } else { -0.61 }] {
        for k in (0..m2).step_by(stride) {
            y[k] = vinv[k * m2..(k + 1) * m2].iter().enumerate().map(|(j, v)| v * r(j)).sum();
        }
        let scale = (0..m2).map(r).fold(0.0f64, |a, b| a.max(b.abs()));
        for i in 0..m2 {
            let back: c64 = (0..m2).step_by(stride).map(|k| v[i * m2 + k] * y[k]).sum();
            let back = if paired { c64::new(back.re * weight, 0.0) } else { back };
            worst = worst.max((back - r(i)).norm_sqr().sqrt() / scale);
        }
    }
    worst
}

/// The structured modes are taken only if V⁻¹ inverts V to round-off (faer's are then used).
const STRUCTURED_INVERSE_ERROR: f64 = 1e-12;

/// The modes of A = [[0, I], [−M⁻¹K_S, −M⁻¹C]] by faer's general real eigensolver, with V⁻¹ by
/// its LU.
fn general_modes(mass: &[f64], ks: &Mat<f64>, c: &Mat<f64>) -> Result<StateModes, FrameError> {
    let n = mass.len();
    let m2 = 2 * n;
    let a = Mat::from_fn(m2, m2, |i, j| {
        if i < n {
            if j == i + n { 1.0 } else { 0.0 }
        } else {
            let r = i - n;
            let minv = 1.0 / mass[r];
            if j < n { -minv * ks[(r, j)] } else { -minv * c[(r, j - n)] }
        }
    });
    let evd = faer::linalg::solvers::Eigen::new_from_real(a.as_ref())
        .map_err(|e| FrameError::LinearAlgebra { what: format!("pattern eigenproblem: {e:?}") })?;
    let (u, s) = (evd.U(), evd.S().column_vector());
    let lam: Vec<c64> = (0..m2).map(|k| s[k]).collect();
    if lam.iter().any(|l| !(l.re < 0.0) || !l.im.is_finite()) {
        return Err(FrameError::LinearAlgebra {
            what: "a pattern has an eigenvalue with Re λ >= 0 (no damping?)".to_string(),
        });
    }
    let vmat = Mat::from_fn(m2, m2, |i, j| u[(i, j)]);
    let vinv_m = vmat.partial_piv_lu().inverse();
    let vrows: Vec<c64> = (0..m2 * m2).map(|x| vmat[(x / m2, x % m2)]).collect();
    let vinv: Vec<c64> = (0..m2 * m2).map(|x| vinv_m[(x / m2, x % m2)]).collect();
    let worst = inverse_error(&vrows, &vinv, None);
    if !(worst < 1e-8) {
        return Err(FrameError::LinearAlgebra {
            what: format!(
                "a pattern's eigenvectors are nearly dependent (|V V⁻¹ r − r| = {worst:e} |r|): a mode is critically damped"
            ),
        });
    }
    Ok(StateModes { lam, v: vrows, vinv })
}

/// The modes as the pattern keeps them: eigenvalues in conjugate pairs (2j with Im λ > 0, 2j + 1
/// its conjugate), V (the state eigenvectors (φ, λφ) as columns) and V⁻¹, both row-major
/// 2N × 2N.
pub(crate) struct StateModes {
    pub lam: Vec<c64>,
    pub v: Vec<c64>,
    pub vinv: Vec<c64>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_tridiagonal_patterns_take_the_structured_solver() {
        // four floors on storey springs, braces in two storeys, Rayleigh damping
        let n = 4;
        let (m, k) = ([1.2e4, 1.0e4, 1.1e4, 0.9e4], [2.0e7, 1.8e7, 1.5e7, 1.2e7]);
        let kb = [1.0e7, 0.0, 2.0e7, 0.0];
        let chain = |k: &[f64]| {
            Mat::from_fn(n, n, |i, j| {
                let above = if i + 1 < n { k[i + 1] } else { 0.0 };
                match (i.abs_diff(j), i.max(j)) {
                    (0, _) => k[i] + above,
                    (1, upper) => -k[upper],
                    _ => 0.0,
                }
            })
        };
        let ks = chain(&[k[0] + kb[0], k[1] + kb[1], k[2] + kb[2], k[3] + kb[3]]);
        let k_frame = chain(&k);
        let damping =
            Mat::from_fn(n, n, |i, j| 1e-3 * k_frame[(i, j)] + if i == j { 0.4 * m[i] } else { 0.0 });
        let general = |ks: &Mat<f64>, damping: &Mat<f64>, solver| {
            pattern_modes(&m, ks, damping, solver, None).unwrap_or_else(|e| panic!("{e}")).1
        };
        assert!(!general(&ks, &damping, PatternEigensolver::Structured));
        assert!(general(&ks, &damping, PatternEigensolver::General));
        // damping that couples floors two apart (not a shear building's Rayleigh C)
        let mut coupled = damping.clone();
        coupled[(0, 2)] = 0.1 * damping[(0, 0)];
        coupled[(2, 0)] = 0.1 * damping[(0, 0)];
        assert!(general(&ks, &coupled, PatternEigensolver::Structured));
    }
}
