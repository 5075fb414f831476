//! The closed form of one stick/slip pattern: with a set S of stuck storeys, the building is the
//! linear system `M ü + C u̇ + K_S u = −M 1 a_g(t) + F0` (K_S = K + Bᵀ diag(k_b,i, i ∈ S) B; F0 a
//! constant set by the slips), i.e. ẋ = A x + b(t) for x = (u, u̇). A's eigendecomposition
//! (complex: the braces make the damping non-classical; [`crate::pattern_modes`]) gives the free
//! motion at any instant, x_free(t) = V e^{Λ(t − t0)} V⁻¹ x_free(t0); the forced part is a
//! particular solution (a ramp's is linear in t, a sine's a complex amplitude). Everything here
//! is computed once per pattern and kept in the run's cache. Here: its tables, built; what the
//! integrator evaluates with them in `evaluate.rs`.

use crate::error::FrameError;
use crate::pattern_modes::{self, PatternEigensolver, StateModes};
use crate::tridiagonal::SpdFactor;
use crate::viscous::ViscousPotential;
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};

mod evaluate;
#[cfg(test)]
mod tests;

pub(crate) use evaluate::{cexp, phi1};

/// The sine parts of a pattern for a harmonic load of frequency λ: U_g solves
/// (K_S − λ²M + iλC) U_g = M 1, so a_g = A sin λt has the particular motion Im(−A U_g e^{iλt}).
pub(crate) struct SineParts {
    pub ug: Vec<c64>,
    /// B U_g
    pub bug: Vec<c64>,
    /// 1ᵀ M U_g
    pub mu: c64,
    /// U_gᵀ C U_g and U_gᴴ C U_g
    pub ucu: c64,
    pub ucub: f64,
    /// the work potentials of a harmonic (see [`ViscousPotential`]): 1ᵀ M V_v,k / (λ_k ± iλ),
    /// U_gᵀ C V_v,k / (λ_k + iλ), conj(U_g)ᵀ C V_v,k / (λ_k − iλ)
    pub rv_p: Vec<c64>,
    pub rv_m: Vec<c64>,
    pub cu_p: Vec<c64>,
    pub cub_m: Vec<c64>,
}

/// e^{λ_k h} for one step length h (the run's grid step, cached per pattern).
pub(crate) struct StepFactors {
    pub h: f64,
    pub e: Vec<c64>,
}

impl StepFactors {
    pub(crate) fn empty(m2: usize) -> Self {
        Self { h: f64::NAN, e: vec![c64::new(0.0, 0.0); m2] }
    }

    /// Fill for step `h` of `lam`.
    pub(crate) fn fill(&mut self, lam: &[c64], h: f64) {
        self.h = h;
        for (e, l) in self.e.iter_mut().zip(lam) {
            *e = cexp(l * h);
        }
    }
}

/// The orders of the drifts' derivative bounds a pattern tabulates (0 … 5).
pub(crate) const DRIFT_ORDERS: usize = 6;

/// One pattern's closed form.
pub(crate) struct Pattern {
    /// storeys
    pub n: usize,
    /// eigenvalues λ_k of A (2N)
    pub lam: Vec<c64>,
    /// whether faer's general eigensolver gave the modes (asked for, or the structured one did
    /// not apply or failed its checks: overdamped modes, chiefly)
    pub general: bool,
    /// whether the modes come in exact conjugate pairs (2j, 2j + 1), λ and V's columns both (as
    /// faer returns an underdamped building's): e^{λ̄τ} is then conj(e^{λτ}) bit for bit, and
    /// [`Pattern::exp_into`] computes half the exponentials
    pub conj_pairs: bool,
    pub lam_abs: Vec<f64>,
    /// the largest |λ_k|: a bound on the free motion's frequencies
    pub lam_max: f64,
    /// V's displacement half, row-major N × 2N (the velocity half is in [`Pattern::uv_by_mode`])
    pub vu: Vec<c64>,
    /// B V_u: the drifts' rows
    pub dd: Vec<c64>,
    /// the number of mode groups the bound tables sum over ([`Pattern::group_moduli`]): N
    /// conjugate pairs, or the 2N modes one by one
    pub bound_width: usize,
    /// |B V_u|_ik |λ_k|ʲ, laid out [g][i][j] (group g, storey i, j < [`DRIFT_ORDERS`]): the
    /// derivative bounds accumulate group by group, every storey's at once
    /// ([`Pattern::storey_drift_bounds`])
    pub dd_pow: Vec<f64>,
    /// the fourth derivative's bound rows of every peak signal, laid out [g][row] for the 2N + 2
    /// rows: the N drifts |B V_u|_ik |λ_k|⁴, the N floor accelerations |V_u|_ik |λ_k|⁶, the base
    /// shear |1ᵀ M V_u|_k |λ_k|⁶, the roof |V_u|_(N−1)k |λ_k|⁴ ([`Pattern::fourth_bounds`])
    pub fourth: Vec<f64>,
    /// V_u's and V_v's entries mode by mode: for mode k, Re V_u, Im V_u, Re V_v, Im V_v (N
    /// each), so the free motion's u and u̇ at every floor accumulate mode by mode, 2N
    /// independent sums at once ([`Pattern::free_motion`]). With conjugate pairs only each
    /// pair's first mode, doubled: z is conjugate-paired too, so Re(V_b z_b) = Re(V_a z_a)
    pub uv_by_mode: Vec<f64>,
    /// V⁻¹, row-major 2N × 2N
    pub vinv: Vec<c64>,
    /// K_S's factors (a shear building's K_S is tridiagonal and positive definite)
    pub ks_factor: SpdFactor,
    /// K_S's diagonal and off-diagonal (a shear building's stiffness is tridiagonal): the
    /// equation of motion's derivatives ([`crate::exact`]'s `state.rs`)
    pub ks_diag: Vec<f64>,
    pub ks_off: Vec<f64>,
    /// K_S⁻¹ M 1, K_S⁻¹ C K_S⁻¹ M 1, and B of each
    pub g1: Vec<f64>,
    pub g2: Vec<f64>,
    pub bg1: Vec<f64>,
    pub bg2: Vec<f64>,
    /// V⁻¹ (g1, 0) and V⁻¹ (g2, −g1): how the modal state moves when a ramp's level or slope
    /// jumps (the particular solution changes, the motion does not)
    pub w1: Vec<c64>,
    pub w2: Vec<c64>,
    /// 1ᵀ M V_u (base shear), 2N
    pub r: Vec<c64>,
    /// the free motion's viscous work potential Q(z) ([`ViscousPotential`])
    pub viscous: ViscousPotential,
    /// G_q w1, G_q w2 and w1ᵀG_q w1, w1ᵀG_q w2, w2ᵀG_q w2 (their real parts): Q after a ramp's
    /// jump ([`Pattern::w1`]) without re-evaluating it
    pub gw1: Vec<c64>,
    pub gw2: Vec<c64>,
    pub q11: f64,
    pub q12: f64,
    pub q22: f64,
    /// 1ᵀ M V_v,k / λ_k and / λ_k², g1ᵀ C V_v,k / λ_k: the input and cross work's potentials
    /// (∫ e^{λτ} = (e^{λh} − 1)/λ, ∫ τ e^{λτ} = h e^{λh}/λ − (e^{λh} − 1)/λ²)
    pub rv_l: Vec<c64>,
    pub rv_l2: Vec<c64>,
    pub cg1_l: Vec<c64>,
    /// 1ᵀ M g1, g1ᵀ C g1
    pub mg1: f64,
    pub g1cg1: f64,
    pub sine: Option<SineParts>,
    /// the factors for the run's grid step
    pub grid: StepFactors,
}

/// Dense row-major helpers.
fn la_err(what: &str) -> FrameError {
    FrameError::LinearAlgebra { what: what.to_string() }
}

impl Pattern {
    /// The pattern of `mass`, bare-frame `k_frame` and `c` with the braces `kb_stuck` (k_b,i for
    /// stuck storeys, 0 for slipping ones or none), for a harmonic of frequency `lambda` if given,
    /// its modes by `eigensolver` (the structured one falls back to the general one where it
    /// does not apply: [`Pattern::general`] says which gave them; the structured one's roots from
    /// `start` if given: [`crate::qep::BareStart`]).
    pub(crate) fn new(
        mass: &[f64],
        k_frame: &Mat<f64>,
        c: &Mat<f64>,
        kb_stuck: &[f64],
        lambda: Option<f64>,
        eigensolver: PatternEigensolver,
        start: Option<&[c64]>,
    ) -> Result<Self, FrameError> {
        let n = mass.len();
        let m2 = 2 * n;
        let ks = Mat::from_fn(n, n, |i, j| {
            let mut v = k_frame[(i, j)];
            // Bᵀ diag(kb) B: storey s joins floors s−1 and s
            let kb = |s: usize| kb_stuck[s];
            if i == j {
                v += kb(i) + if i + 1 < n { kb(i + 1) } else { 0.0 };
            } else if j == i + 1 {
                v -= kb(j);
            } else if i == j + 1 {
                v -= kb(i);
            }
            v
        });
        let (StateModes { lam, v: vrows, mut vinv }, general) =
            pattern_modes::pattern_modes(mass, &ks, c, eigensolver, start)?;
        let conj_pairs = (0..n).all(|j| {
            let (a, b) = (2 * j, 2 * j + 1);
            lam[b] == lam[a].conj()
                && lam[a].im != 0.0
                && (0..m2).all(|i| vrows[i * m2 + b] == vrows[i * m2 + a].conj())
        });
        if conj_pairs {
            // V⁻¹'s second row of a pair is the first's conjugate (exactly so from the structured
            // solver, to ε·cond(V) from faer's inverse): made exact, every amplitude z = V⁻¹ y of a
            // real y, and every jump of a ramp (w1, w2), comes in exact conjugate pairs, which the
            // modal sums fold on
            for j in 0..n {
                let (a, b) = (2 * j, 2 * j + 1);
                for i in 0..m2 {
                    vinv[b * m2 + i] = vinv[a * m2 + i].conj();
                }
            }
        }
        let vu: Vec<c64> = vrows[..n * m2].to_vec();
        let vv: Vec<c64> = vrows[n * m2..].to_vec();
        let mut dd = vec![c64::new(0.0, 0.0); n * m2];
        for i in 0..n {
            for k in 0..m2 {
                dd[i * m2 + k] =
                    vu[i * m2 + k] - if i > 0 { vu[(i - 1) * m2 + k] } else { c64::new(0.0, 0.0) };
            }
        }
        // a shear building's K_S and C are tridiagonal: the static solves, the piece ends'
        // derivatives and the structured modes take them so
        if !(0..n).all(|i| (0..n).all(|j| i.abs_diff(j) <= 1 || (ks[(i, j)] == 0.0 && c[(i, j)] == 0.0))) {
            return Err(la_err(
                "a pattern's stiffness and damping must be tridiagonal (a shear building's chain)",
            ));
        }
        let ks_diag: Vec<f64> = (0..n).map(|i| ks[(i, i)]).collect();
        let ks_off: Vec<f64> = (0..n.saturating_sub(1)).map(|i| ks[(i, i + 1)]).collect();
        let ks_factor = SpdFactor::new(&ks_diag, &ks_off)
            .ok_or_else(|| la_err("a pattern's stiffness K_S is not positive definite"))?;
        let mut g1 = mass.to_vec();
        ks_factor.solve_in_place(&mut g1);
        let cg: Vec<f64> = (0..n).map(|i| (0..n).map(|j| c[(i, j)] * g1[j]).sum::<f64>()).collect();
        let mut g2 = cg.clone();
        ks_factor.solve_in_place(&mut g2);
        let drift =
            |x: &[f64]| -> Vec<f64> { (0..n).map(|i| x[i] - if i > 0 { x[i - 1] } else { 0.0 }).collect() };
        // a per-mode vector of a real input: with conjugate pairs, each pair's second entry is
        // the first's conjugate (exactly: conjugation commutes with the real products and sums)
        let per_mode = |f: &dyn Fn(usize) -> c64| -> Vec<c64> {
            let mut out = vec![c64::new(0.0, 0.0); m2];
            let stride = if conj_pairs { 2 } else { 1 };
            for k in (0..m2).step_by(stride) {
                out[k] = f(k);
                if conj_pairs {
                    out[k + 1] = out[k].conj();
                }
            }
            out
        };
        let project = |top: &[f64], bottom: &[f64]| -> Vec<c64> {
            per_mode(&|k| (0..n).map(|j| vinv[k * m2 + j] * top[j] + vinv[k * m2 + n + j] * bottom[j]).sum())
        };
        let w1 = project(&g1, &vec![0.0; n]);
        let neg_g1: Vec<f64> = g1.iter().map(|x| -x).collect();
        let w2 = project(&g2, &neg_g1);
        let row_m = |v: &[c64]| -> Vec<c64> { per_mode(&|k| (0..n).map(|i| v[i * m2 + k] * mass[i]).sum()) };
        let r = row_m(&vu);
        let rv = row_m(&vv);
        // C V_v (C is banded: its zeros skipped), for the work's potentials
        let mut cvv = vec![c64::new(0.0, 0.0); n * m2];
        for i in 0..n {
            for j in 0..n {
                let cij = c[(i, j)];
                if cij != 0.0 {
                    for k in 0..m2 {
                        cvv[i * m2 + k] += vv[j * m2 + k] * cij;
                    }
                }
            }
        }
        let cg1 = per_mode(&|k| (0..n).map(|i| cvv[i * m2 + k] * g1[i]).sum());
        let viscous = ViscousPotential::new(&vv, &cvv, &lam, conj_pairs);
        let gw1 = viscous.apply(&w1);
        let gw2 = viscous.apply(&w2);
        let dot_re = |a: &[c64], b: &[c64]| -> f64 { a.iter().zip(b).map(|(x, y)| (x * y).re).sum() };
        let (q11, q12, q22) = (dot_re(&w1, &gw1), dot_re(&w1, &gw2), dot_re(&w2, &gw2));
        let rv_l = per_mode(&|k| rv[k] / lam[k]);
        let rv_l2 = per_mode(&|k| rv[k] / (lam[k] * lam[k]));
        let cg1_l = per_mode(&|k| cg1[k] / lam[k]);
        let mg1 = (0..n).map(|i| mass[i] * g1[i]).sum();
        let g1cg1 = (0..n).map(|i| g1[i] * cg[i]).sum();
        let sine = match lambda {
            None => None,
            Some(l) => {
                let z = Mat::from_fn(n, n, |i, j| {
                    let m = if i == j { mass[i] } else { 0.0 };
                    c64::new(ks[(i, j)] - l * l * m, l * c[(i, j)])
                });
                let rhs = Mat::from_fn(n, 1, |i, _| c64::new(mass[i], 0.0));
                let um = z.partial_piv_lu().solve(&rhs);
                let ug: Vec<c64> = (0..n).map(|i| um[(i, 0)]).collect();
                if ug.iter().any(|x| !x.re.is_finite() || !x.im.is_finite()) {
                    return Err(la_err(
                        "the harmonic's particular solution is singular (resonance of an undamped pattern)",
                    ));
                }
                let bug =
                    (0..n).map(|i| ug[i] - if i > 0 { ug[i - 1] } else { c64::new(0.0, 0.0) }).collect();
                let mu = (0..n).map(|i| ug[i] * mass[i]).sum();
                let cu_vec: Vec<c64> = (0..n).map(|i| (0..n).map(|j| ug[j] * c[(i, j)]).sum()).collect();
                let ucu = (0..n).map(|i| ug[i] * cu_vec[i]).sum();
                let ucub = (0..n).map(|i| (ug[i].conj() * cu_vec[i]).re).sum();
                let cu: Vec<c64> = (0..m2).map(|k| (0..n).map(|i| cvv[i * m2 + k] * ug[i]).sum()).collect();
                let cub: Vec<c64> =
                    (0..m2).map(|k| (0..n).map(|i| cvv[i * m2 + k] * ug[i].conj()).sum()).collect();
                let il = c64::new(0.0, l);
                let rv_p = (0..m2).map(|k| rv[k] / (lam[k] + il)).collect();
                let rv_m = (0..m2).map(|k| rv[k] / (lam[k] - il)).collect();
                let cu_p = (0..m2).map(|k| cu[k] / (lam[k] + il)).collect();
                let cub_m = (0..m2).map(|k| cub[k] / (lam[k] - il)).collect();
                Some(SineParts { ug, bug, mu, ucu, ucub, rv_p, rv_m, cu_p, cub_m })
            }
        };
        // |x| as √(x x̄): hypot's care for overflow is not needed here and costs 420 calls
        let modulus = |v: &[c64]| -> Vec<f64> { v.iter().map(|x| x.norm_sqr().sqrt()).collect() };
        let lam_abs = modulus(&lam);
        // the bound tables read each group's first member only (a pair's second has the same
        // moduli): the rows' other columns are left at 0 (rows of 2N entries, so stepping by 2
        // over the whole table takes every row's even columns)
        let member_moduli = |v: &[c64]| -> Vec<f64> {
            let stride = if conj_pairs { 2 } else { 1 };
            let mut out = vec![0.0; v.len()];
            for (o, x) in out.iter_mut().zip(v).step_by(stride) {
                *o = x.norm_sqr().sqrt();
            }
            out
        };
        let dd_abs = member_moduli(&dd);
        let vu_abs = member_moduli(&vu);
        let r_abs = member_moduli(&r);
        // the bound tables sum over mode groups: a conjugate pair's |row| and |λ| are equal, so
        // its two terms are one with |z_a| + |z_b| (half the products); else each mode alone
        let width = if conj_pairs { n } else { m2 };
        let member = |g: usize| if conj_pairs { 2 * g } else { g };
        let mut dd_pow = vec![0.0; width * n * DRIFT_ORDERS];
        for g in 0..width {
            let k = member(g);
            for i in 0..n {
                let mut w = dd_abs[i * m2 + k];
                for j in 0..DRIFT_ORDERS {
                    dd_pow[(g * n + i) * DRIFT_ORDERS + j] = w;
                    w *= lam_abs[k];
                }
            }
        }
        let mut fourth = Vec::with_capacity(width * (2 * n + 2));
        for g in 0..width {
            let k = member(g);
            let (l4, l6) = (lam_abs[k].powi(4), lam_abs[k].powi(6));
            fourth.extend((0..n).map(|i| dd_abs[i * m2 + k] * l4));
            fourth.extend((0..n).map(|i| vu_abs[i * m2 + k] * l6));
            fourth.push(r_abs[k] * l6);
            fourth.push(vu_abs[(n - 1) * m2 + k] * l4);
        }
        let (stride, weight) = if conj_pairs { (2, 2.0) } else { (1, 1.0) };
        let mut uv_by_mode = Vec::with_capacity(4 * n * m2);
        for k in (0..m2).step_by(stride) {
            uv_by_mode.extend((0..n).map(|i| weight * vu[i * m2 + k].re));
            uv_by_mode.extend((0..n).map(|i| weight * vu[i * m2 + k].im));
            uv_by_mode.extend((0..n).map(|i| weight * vv[i * m2 + k].re));
            uv_by_mode.extend((0..n).map(|i| weight * vv[i * m2 + k].im));
        }
        Ok(Self {
            n,
            general,
            lam_max: lam_abs.iter().fold(0.0, |a: f64, b| a.max(*b)),
            lam_abs,
            lam,
            conj_pairs,
            bound_width: width,
            dd_pow,
            fourth,
            uv_by_mode,
            vu,
            dd,
            vinv,
            ks_factor,
            ks_diag,
            ks_off,
            bg1: drift(&g1),
            bg2: drift(&g2),
            g1,
            g2,
            w1,
            w2,
            r,
            viscous,
            gw1,
            gw2,
            q11,
            q12,
            q22,
            rv_l,
            rv_l2,
            cg1_l,
            mg1,
            g1cg1,
            sine,
            grid: StepFactors::empty(m2),
        })
    }
}
