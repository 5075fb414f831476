//! RODAS4 (Hairer & Wanner's Rosenbrock method: order 4, embedded order 3, L-stable, stiffly
//! accurate) for the regularised storey dampers, where the slider's stiffness (π k_b/2αf_s)(1 + s²)
//! defeats explicit steps: `damper_assembly` (state (u, u̇, s), s_i = α u̇_p,i, the slip-rate form
//! of `models::ode::AssemblySlipRateOde` per storey) and `friction_only` (state (u, u̇), the
//! slider f_s (2/π) atan(α ḋ_i) across each storey); `elastic` too, for comparison.
//!
//! Each step factorises I/(hγ) − J of the 3N-state (2N) Jacobian in place with faer's partially
//! pivoted LU (no allocation per step), and its six stages solve with it. Steps adapt to rtol
//! relative to each state's running maximum, and end on every record sample (the input has a kink
//! there). Input, viscous and slider work are integrated by the trapezoidal rule corrected with
//! the end slopes (fourth order), so the energy residual is the method's error, not round-off.

use crate::building::Building;
use crate::dampers::StoreyDampers;
use crate::error::{FrameError, check_duration};
use crate::load::{Accel, GroundLoad};
use crate::result::{FrameEnergy, FrameResult, FrameWork, hermite_peak};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{Conj, Mat, Par};
use models::DamperKind;
use solvers::{Rodas4, RosenbrockMethod, Tableau};
use std::f64::consts::FRAC_2_PI;

// RODAS4's coefficients, as `solvers` transcribes them (one transcription for the SDOF frame and
// the building), in the form (I/(hγ) − J) K_i = F(t + α_i h, y + Σ a_ij K_j) + Σ (c_ij/h) K_j
// + γ_i h ∂F/∂t, y1 = y + Σ m_j K_j.
const TAB: Tableau<6> = <Rodas4 as RosenbrockMethod<6>>::TAB;
const GAMMA: f64 = TAB.gamma();
const ALPHA: [f64; 6] = *TAB.alpha();
const GAMMA_I: [f64; 6] = *TAB.gamma_i();
const A: [[f64; 6]; 6] = *TAB.a();
const C: [[f64; 6]; 6] = *TAB.c();
const M: [f64; 6] = *TAB.m();
const E: [f64; 6] = *TAB.e();

/// The building and its regularised dampers as an ODE.
struct Model {
    n: usize,
    /// 3N (damper_assembly) or 2N
    dim: usize,
    assembly: bool,
    mass: Vec<f64>,
    k: Vec<f64>,
    c: Vec<f64>,
    k_storey: Vec<f64>,
    kb: Vec<f64>,
    fs: Vec<f64>,
    alpha: f64,
    /// π k_b / (2 f_s)
    gain: Vec<f64>,
    friction: bool,
}

impl Model {
    #[inline]
    fn drift(x: &[f64], i: usize) -> f64 {
        x[i] - if i > 0 { x[i - 1] } else { 0.0 }
    }
    /// The storey forces f_d (into `fd`) of state y.
    #[inline]
    fn forces(&self, y: &[f64], fd: &mut [f64]) {
        let n = self.n;
        for i in 0..n {
            fd[i] = if self.assembly {
                self.fs[i] * FRAC_2_PI * libm::atan(y[2 * n + i])
            } else if self.friction {
                self.fs[i] * FRAC_2_PI * libm::atan(self.alpha * Self::drift(&y[n..2 * n], i))
            } else {
                0.0
            };
        }
    }
    /// F(t, y) into `out` given a_g.
    #[inline]
    fn rhs(&self, ag: f64, y: &[f64], fd: &mut [f64], out: &mut [f64]) {
        let n = self.n;
        self.forces(y, fd);
        let (u, v) = (&y[..n], &y[n..2 * n]);
        for i in 0..n {
            out[i] = v[i];
            let mut f = -self.mass[i] * ag - fd[i] + if i + 1 < n { fd[i + 1] } else { 0.0 };
            for j in 0..n {
                f -= self.c[i * n + j] * v[j] + self.k[i * n + j] * u[j];
            }
            out[n + i] = f / self.mass[i];
        }
        if self.assembly {
            for i in 0..n {
                let s = y[2 * n + i];
                out[2 * n + i] = self.gain[i] * (1.0 + s * s) * (Self::drift(v, i) - s / self.alpha);
            }
        }
    }
    /// G = I/(hγ) − J(y), column-major in `g`.
    fn iteration_matrix(&self, y: &[f64], hg: f64, g: &mut Mat<f64>) {
        let (n, dim) = (self.n, self.dim);
        for j in 0..dim {
            for i in 0..dim {
                g[(i, j)] = 0.0;
            }
        }
        for i in 0..n {
            g[(i, n + i)] = -1.0;
            for j in 0..n {
                g[(n + i, j)] = self.k[i * n + j] / self.mass[i];
                g[(n + i, n + j)] = self.c[i * n + j] / self.mass[i];
            }
        }
        // the dampers: f_d,i acts +on floor i, −on floor i−1 (a = … − (Bᵀ f)/m)
        for i in 0..n {
            if self.assembly {
                let s = y[2 * n + i];
                let dfd = self.fs[i] * FRAC_2_PI / (1.0 + s * s);
                g[(n + i, 2 * n + i)] += dfd / self.mass[i];
                if i > 0 {
                    g[(n + i - 1, 2 * n + i)] -= dfd / self.mass[i - 1];
                }
                let q = 1.0 + s * s;
                let dv = Self::drift(&y[n..2 * n], i);
                g[(2 * n + i, n + i)] -= self.gain[i] * q;
                if i > 0 {
                    g[(2 * n + i, n + i - 1)] += self.gain[i] * q;
                }
                g[(2 * n + i, 2 * n + i)] -=
                    self.gain[i] * (2.0 * s * (dv - s / self.alpha) - q / self.alpha);
            } else if self.friction {
                let av = self.alpha * Self::drift(&y[n..2 * n], i);
                let dfd = self.fs[i] * FRAC_2_PI * self.alpha / (1.0 + av * av);
                // ∂f_i/∂v_i = dfd, ∂f_i/∂v_{i−1} = −dfd
                let rows = [(i, 1.0), (i.wrapping_sub(1), -1.0)];
                let cols = [(i, 1.0), (i.wrapping_sub(1), -1.0)];
                for &(r, sr) in &rows {
                    if r >= n {
                        continue;
                    }
                    for &(cidx, sc) in &cols {
                        if cidx >= n {
                            continue;
                        }
                        g[(n + r, n + cidx)] += sr * sc * dfd / self.mass[r];
                    }
                }
            }
        }
        for i in 0..dim {
            g[(i, i)] += 1.0 / hg;
        }
    }
    /// (input, viscous, slider) powers and their time derivatives at (y, ẏ) given a_g, ȧ_g.
    fn powers(&self, ag: f64, ag_rate: f64, y: &[f64], yd: &[f64], fd: &mut [f64]) -> ([f64; 3], [f64; 3]) {
        let n = self.n;
        self.forces(y, fd);
        let (v, a) = (&y[n..2 * n], &yd[n..2 * n]);
        let (mut mv, mut ma, mut vcv, mut vca) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..n {
            mv += self.mass[i] * v[i];
            ma += self.mass[i] * a[i];
            let (mut cv, mut ca) = (0.0, 0.0);
            for j in 0..n {
                cv += self.c[i * n + j] * v[j];
                ca += self.c[i * n + j] * a[j];
            }
            vcv += v[i] * cv;
            vca += v[i] * ca;
        }
        let (mut pd, mut dpd) = (0.0, 0.0);
        for i in 0..n {
            if self.assembly {
                let (s, sd) = (y[2 * n + i], yd[2 * n + i]);
                let dfd = self.fs[i] * FRAC_2_PI / (1.0 + s * s);
                pd += fd[i] * s / self.alpha;
                dpd += (dfd * s + fd[i]) * sd / self.alpha;
            } else if self.friction {
                let (w, wd) = (Self::drift(v, i), Self::drift(a, i));
                let av = self.alpha * w;
                let dfd = self.fs[i] * FRAC_2_PI * self.alpha / (1.0 + av * av);
                pd += fd[i] * w;
                dpd += (dfd * w + fd[i]) * wd;
            }
        }
        ([-ag * mv, vcv, pd], [-ag_rate * mv - ag * ma, 2.0 * vca, dpd])
    }
}

/// Run `building` with `dampers` (damper_assembly, friction_only or elastic) from rest under
/// `load` to `t_end_s` by RODAS4 at `rtol` (relative to each state's running maximum).
pub fn run(
    building: &Building,
    dampers: &StoreyDampers,
    load: &GroundLoad<'_>,
    t_end_s: f64,
    rtol: f64,
) -> Result<FrameResult, FrameError> {
    dampers.validate(building)?;
    load.validate()?;
    if !(rtol > 0.0 && rtol < 1.0) {
        return Err(
            solvers::SolveError::BadSetting { name: "rtol", value: rtol, expected: "0 < rtol < 1" }.into()
        );
    }
    check_duration(t_end_s)?;
    let n = building.storeys();
    let (assembly, friction) = match dampers.kind {
        DamperKind::DamperAssembly => (true, false),
        DamperKind::FrictionOnly => (false, true),
        DamperKind::Elastic => (false, false),
        other => {
            return Err(solvers::SolveError::Unsupported {
                integrator: "rodas4",
                model: other.as_str(),
                why: "the building's Rosenbrock method runs damper_assembly, friction_only and elastic; use exact for elasto_plastic",
            }
            .into());
        }
    };
    let kmat = building.stiffness_matrix();
    let cmat = building.damping_matrix();
    let model = Model {
        n,
        dim: if assembly { 3 * n } else { 2 * n },
        assembly,
        mass: building.mass().to_vec(),
        k: (0..n * n).map(|x| kmat[(x / n, x % n)]).collect(),
        c: (0..n * n).map(|x| cmat[(x / n, x % n)]).collect(),
        k_storey: building.stiffness().to_vec(),
        kb: if assembly { dampers.brace_stiffness_n_per_m.clone() } else { vec![0.0; n] },
        fs: if assembly || friction { dampers.slip_force_n.clone() } else { vec![0.0; n] },
        alpha: dampers.alpha_s_per_m,
        gain: (0..n)
            .map(|i| {
                if assembly {
                    std::f64::consts::FRAC_PI_2 * dampers.brace_stiffness_n_per_m[i] / dampers.slip_force_n[i]
                } else {
                    0.0
                }
            })
            .collect(),
        friction,
    };
    let dim = model.dim;
    // workspaces
    let mut y = vec![0.0; dim];
    let mut y1 = vec![0.0; dim];
    let mut ys = vec![0.0; dim];
    let mut f0 = vec![0.0; dim];
    let mut f1 = vec![0.0; dim];
    let mut fs_stage = vec![0.0; dim];
    let mut err = vec![0.0; dim];
    let mut k = vec![vec![0.0; dim]; 6];
    let mut fd = vec![0.0; n];
    let mut runmax = vec![0.0f64; dim];
    let floors: Vec<f64> = (0..dim)
        .map(|i| {
            if i < n {
                1e-6
            } else if i < 2 * n {
                1e-5
            } else {
                1e-6
            }
        })
        .collect();
    let mut g = Mat::<f64>::zeros(dim, dim);
    let mut rhs = Mat::<f64>::zeros(dim, 1);
    let mut perm = vec![0usize; dim];
    let mut perm_inv = vec![0usize; dim];
    let req = factor::lu_in_place_scratch::<usize, f64>(dim, dim, Par::Seq, Default::default())
        .or(solve::solve_in_place_scratch::<usize, f64>(dim, 1, Par::Seq));
    let mut buf = MemBuffer::new(req);
    let mut work = FrameWork::default();
    let ag0 = load.accel(0.0);
    let mut res = FrameResult {
        peak_drift_m: vec![0.0; n],
        peak_drift_time_s: vec![0.0; n],
        peak_floor_accel_mps2: vec![ag0.abs(); n],
        peak_floor_accel_time_s: vec![0.0; n],
        peak_damper_force_n: vec![0.0; n],
        accumulated_slip_m: vec![0.0; n],
        peak_base_shear_n: (building.total_mass() * ag0).abs(),
        ..Default::default()
    };
    let mut energy = [0.0f64; 3];
    let mut slip_prev = vec![0.0; n];
    let omega_max = building.modes().omega_rad_s.last().copied().unwrap_or(1.0);
    let mut h = (0.01 / omega_max).min(t_end_s);
    let mut t = 0.0;
    let mut seg = 0usize;
    let nseg = load.segment_count();
    model.rhs(ag0, &y, &mut fd, &mut f0);
    work.iterations += 1;
    let mut rejected_in_row = 0;
    while t < t_end_s {
        // the segment containing t and its end
        while seg + 1 < nseg && load.segment(seg).1 <= t * (1.0 + 1e-15) {
            seg += 1;
        }
        let (_, s1, law) = load.segment(seg);
        let t_stop = s1.min(t_end_s);
        let mut hh = h.min(t_stop - t);
        let last = hh >= t_stop - t;
        if last {
            hh = t_stop - t;
        }
        let t1 = if last { t_stop } else { t + hh };
        let ag_rate = |tt: f64| match law {
            Accel::Ramp { slope, .. } => slope,
            Accel::Sine { amp, lambda } => amp * lambda * (lambda * tt).cos(),
        };
        // ∂F/∂t: the acceleration rows, −ȧ_g
        model.iteration_matrix(&y, hh * GAMMA, &mut g);
        let (_, row_perm) = factor::lu_in_place(
            g.as_mut(),
            &mut perm,
            &mut perm_inv,
            Par::Seq,
            MemStack::new(&mut buf),
            Default::default(),
        );
        work.pattern_factorisations += 1;
        let dadt = -ag_rate(t);
        for st in 0..6 {
            if st == 0 {
                fs_stage.copy_from_slice(&f0);
            } else {
                ys.copy_from_slice(&y);
                for j in 0..st {
                    if A[st][j] != 0.0 {
                        for i in 0..dim {
                            ys[i] += A[st][j] * k[j][i];
                        }
                    }
                }
                let ts = if ALPHA[st] == 1.0 { t1 } else { t + ALPHA[st] * hh };
                model.rhs(law.value(ts), &ys, &mut fd, &mut fs_stage);
                work.iterations += 1;
            }
            for i in 0..dim {
                let mut b = fs_stage[i];
                for j in 0..st {
                    b += C[st][j] / hh * k[j][i];
                }
                if (n..2 * n).contains(&i) {
                    b += GAMMA_I[st] * hh * dadt;
                }
                rhs[(i, 0)] = b;
            }
            solve::solve_in_place_with_conj(
                g.as_ref(),
                g.as_ref(),
                row_perm,
                Conj::No,
                rhs.as_mut(),
                Par::Seq,
                MemStack::new(&mut buf),
            );
            for i in 0..dim {
                k[st][i] = rhs[(i, 0)];
            }
        }
        y1.copy_from_slice(&y);
        err.iter_mut().for_each(|e| *e = 0.0);
        for s in 0..6 {
            for i in 0..dim {
                y1[i] += M[s] * k[s][i];
                err[i] += E[s] * k[s][i];
            }
        }
        let mut norm = 0.0;
        for i in 0..dim {
            let sc = rtol * runmax[i].max(y[i].abs()).max(y1[i].abs()).max(floors[i]);
            norm += (err[i] / sc).powi(2);
        }
        let norm = (norm / dim as f64).sqrt();
        if !norm.is_finite() {
            return Err(solvers::SolveError::Diverged { t, what: "a Rosenbrock stage" }.into());
        }
        let factor = (0.9 * norm.max(1e-10).powf(-0.25)).clamp(0.2, 5.0);
        if norm > 1.0 {
            h = hh * factor.min(0.9);
            rejected_in_row += 1;
            if h < 1e-14 * t.max(1.0) || rejected_in_row > 50 {
                return Err(solvers::SolveError::StepUnderflow { t, h }.into());
            }
            continue;
        }
        rejected_in_row = 0;
        // accept
        model.rhs(law.value(t1), &y1, &mut fd, &mut f1);
        work.iterations += 1;
        let (p0, dp0) = model.powers(law.value(t), ag_rate(t), &y, &f0, &mut fd);
        let (p1, dp1) = model.powers(law.value(t1), ag_rate(t1), &y1, &f1, &mut fd);
        for j in 0..3 {
            energy[j] += 0.5 * hh * (p0[j] + p1[j]) + hh * hh / 12.0 * (dp0[j] - dp1[j]);
        }
        model.forces(&y1, &mut fd);
        let ag1 = law.value(t1);
        let mut base = 0.0;
        for i in 0..n {
            let (d0, d1) = (Model::drift(&y[..n], i), Model::drift(&y1[..n], i));
            let (w0, w1) = (Model::drift(&y[n..2 * n], i), Model::drift(&y1[n..2 * n], i));
            let cand = hermite_peak(t, d0, w0, t1, d1, w1);
            if cand.1 > res.peak_drift_m[i] {
                res.peak_drift_m[i] = cand.1;
                res.peak_drift_time_s[i] = cand.0;
            }
            let abs_acc = f1[n + i] + ag1;
            if abs_acc.abs() > res.peak_floor_accel_mps2[i] {
                res.peak_floor_accel_mps2[i] = abs_acc.abs();
                res.peak_floor_accel_time_s[i] = t1;
            }
            base += model.mass[i] * abs_acc;
            res.peak_damper_force_n[i] = res.peak_damper_force_n[i].max(fd[i].abs());
            // slip: u_p = d − f_d/k_b (assembly), the drift itself (friction_only)
            let slip = if assembly {
                d1 - fd[i] / model.kb[i]
            } else if friction {
                d1
            } else {
                0.0
            };
            res.accumulated_slip_m[i] += (slip - slip_prev[i]).abs();
            slip_prev[i] = slip;
        }
        if base.abs() > res.peak_base_shear_n {
            res.peak_base_shear_n = base.abs();
            res.peak_base_shear_time_s = t1;
        }
        let top = n - 1;
        let roof = hermite_peak(t, y[top], y[n + top], t1, y1[top], y1[n + top]);
        if roof.1 > res.peak_roof_disp_m {
            (res.peak_roof_disp_time_s, res.peak_roof_disp_m) = roof;
        }
        for i in 0..dim {
            runmax[i] = runmax[i].max(y1[i].abs());
        }
        std::mem::swap(&mut y, &mut y1);
        std::mem::swap(&mut f0, &mut f1);
        t = t1;
        work.steps += 1;
        if work.steps > 50_000_000 {
            return Err(solvers::SolveError::TooManySteps { t, steps: work.steps, limit: 50_000_000 }.into());
        }
        h = hh * factor;
        if last && factor < 1.0 {
            h = hh * factor;
        } else if last {
            // a step cut short by a sample must not shrink the next one
            h = h.max(hh);
        }
    }
    let (u, v) = (&y[..n], &y[n..2 * n]);
    model.forces(&y, &mut fd);
    let kinetic: f64 = (0..n).map(|i| 0.5 * model.mass[i] * v[i] * v[i]).sum();
    let mut strain = 0.0;
    for i in 0..n {
        let d = Model::drift(u, i);
        strain += 0.5 * model.k_storey[i] * d * d;
        if assembly {
            strain += 0.5 * fd[i] * fd[i] / model.kb[i];
        }
    }
    res.energy = FrameEnergy { input: energy[0], kinetic, strain, viscous: energy[1], damper: energy[2] };
    res.work = work;
    res.final_disp_m = u.to_vec();
    res.final_vel_m_s = v.to_vec();
    Ok(res)
}
