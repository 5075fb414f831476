//! Newmark's average-acceleration method (γ = ½, β = ¼) for the building, with an
//! elastic–perfectly-plastic return map per storey and Newton iterations on the consistent
//! tangent: what OpenSees users run (a chain of zeroLength elements, Elastic + ElasticPP in
//! parallel per storey, `integrator Newmark 0.5 0.25`, `algorithm Newton`), kept as a familiar
//! cross-check of [`crate::exact`]. Second order in the step away from yield and stick events.
//!
//! Peaks are read at the step instants (drifts and the roof displacement also at the cubic
//! Hermite extremum inside a step); the energy account integrates input and viscous power by the
//! trapezoidal rule, so its residual is the method's (second order), not round-off.

use crate::building::Building;
use crate::dampers::StoreyDampers;
use crate::error::{FrameError, check_duration};
use crate::load::GroundLoad;
use crate::result::{FrameEnergy, FrameResult, FrameWork, hermite_peak};
use faer::Mat;
use faer::linalg::solvers::{PartialPivLu, Solve};
use std::collections::HashMap;

/// Return map of the brace–slider: (force, tangent, new u_p) for drift `d` from the committed
/// plastic drift `up`.
#[inline]
fn return_map(kb: f64, fs: f64, d: f64, up: f64) -> (f64, f64, f64) {
    let trial = kb * (d - up);
    if trial.abs() <= fs {
        (trial, kb, up)
    } else {
        let f = fs * trial.signum();
        (f, 0.0, d - f / kb)
    }
}

/// Run `building` with `dampers` (elastic or elasto_plastic) from rest under `load` to
/// `t_end_s` with the fixed step `dt_s`.
pub fn run(
    building: &Building,
    dampers: &StoreyDampers,
    load: &GroundLoad<'_>,
    t_end_s: f64,
    dt_s: f64,
) -> Result<FrameResult, FrameError> {
    dampers.validate(building)?;
    load.validate()?;
    if !(dt_s > 0.0 && dt_s.is_finite()) {
        return Err(
            solvers::SolveError::BadSetting { name: "dt_s", value: dt_s, expected: "a step > 0 s" }.into()
        );
    }
    check_duration(t_end_s)?;
    let n = building.storeys();
    let (kb, fs) = dampers.piecewise_linear(n, "newmark", "newmark runs elastic and elasto_plastic")?;
    let m = building.mass();
    let kmat = building.stiffness_matrix();
    let cmat = building.damping_matrix();
    let k_storey = building.stiffness();
    let (gamma, beta) = (0.5, 0.25);
    let h = dt_s;
    let (c0, c1) = (1.0 / (beta * h * h), gamma / (beta * h));
    let drift = |u: &[f64], i: usize| u[i] - if i > 0 { u[i - 1] } else { 0.0 };
    let matvec = |a: &Mat<f64>, x: &[f64], out: &mut [f64]| {
        for i in 0..n {
            out[i] = (0..n).map(|j| a[(i, j)] * x[j]).sum();
        }
    };
    // LU of the effective stiffness per tangent (which storeys are elastic)
    let mut lus: HashMap<Vec<bool>, PartialPivLu<f64>> = HashMap::new();
    let mut work = FrameWork::default();
    let (mut u, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut up = vec![0.0; n];
    let mut f = vec![0.0; n];
    let mut slip = vec![0.0; n];
    let ag0 = load.accel(0.0);
    for i in 0..n {
        a[i] = -ag0;
    }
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
    let (mut input, mut viscous) = (0.0, 0.0);
    let mut t = 0.0;
    let steps = (t_end_s / h - 1e-9).ceil().max(1.0) as u64;
    let (mut un, mut vn, mut an) = (u.clone(), v.clone(), a.clone());
    let mut r = vec![0.0; n];
    let mut tmp = vec![0.0; n];
    let mut tmp2 = vec![0.0; n];
    let mut rhs = Mat::<f64>::zeros(n, 1);
    let mut kt = vec![0.0; n];
    let mut trial_up = up.clone();
    // which storeys are elastic in the tangent: the key of its LU (no allocation per iteration)
    let mut key = vec![false; n];
    for s in 1..=steps {
        let t1 = (s as f64 * h).min(t_end_s);
        let hs = t1 - t;
        let (c0, c1) = if hs == h { (c0, c1) } else { (1.0 / (beta * hs * hs), gamma / (beta * hs)) };
        let ag1 = load.accel(t1);
        un.copy_from_slice(&u);
        vn.copy_from_slice(&v);
        an.copy_from_slice(&a);
        let mut converged = false;
        for _ in 0..50 {
            work.iterations += 1;
            // kinematics of the trial u
            for i in 0..n {
                a[i] = c0 * (u[i] - un[i]) - vn[i] / (beta * hs) - (0.5 / beta - 1.0) * an[i];
                v[i] = vn[i] + hs * ((1.0 - gamma) * an[i] + gamma * a[i]);
            }
            for i in 0..n {
                let (fi, ki, upi) = if kb[i] > 0.0 {
                    return_map(kb[i], fs[i], drift(&u, i), up[i])
                } else {
                    (0.0, 0.0, up[i])
                };
                f[i] = fi;
                kt[i] = ki;
                trial_up[i] = upi;
            }
            // R = M a + C v + K u + Bᵀ f + M 1 a_g
            matvec(&cmat, &v, &mut tmp);
            matvec(&kmat, &u, &mut tmp2);
            let mut norm = 0.0f64;
            let mut scale = 0.0f64;
            for i in 0..n {
                let bf = f[i] - if i + 1 < n { f[i + 1] } else { 0.0 };
                r[i] = m[i] * a[i] + tmp[i] + tmp2[i] + bf + m[i] * ag1;
                norm = norm.max(r[i].abs());
                scale = scale.max((m[i] * ag1).abs()).max(tmp2[i].abs()).max((m[i] * a[i]).abs());
            }
            for (k, &t) in key.iter_mut().zip(&kt) {
                *k = t > 0.0;
            }
            if !lus.contains_key(key.as_slice()) {
                // (the last, shorter step of a run reuses the full step's matrix: Newton then
                // converges linearly to the same answer)
                let keff = Mat::from_fn(n, n, |i, j| {
                    let mut x = kmat[(i, j)] + c1 * cmat[(i, j)];
                    if i == j {
                        x += c0 * m[i] + kt[i] + if i + 1 < n { kt[i + 1] } else { 0.0 };
                    } else if j == i + 1 {
                        x -= kt[j];
                    } else if i == j + 1 {
                        x -= kt[i];
                    }
                    x
                });
                work.pattern_factorisations += 1;
                lus.insert(key.clone(), keff.partial_piv_lu());
            }
            let Some(lu) = lus.get(key.as_slice()) else {
                return Err(FrameError::LinearAlgebra {
                    what: "newmark: a tangent's LU went missing".into(),
                });
            };
            for i in 0..n {
                rhs[(i, 0)] = -r[i];
            }
            lu.solve_in_place(&mut rhs);
            let mut du_max = 0.0f64;
            let mut u_max = 0.0f64;
            for i in 0..n {
                u[i] += rhs[(i, 0)];
                du_max = du_max.max(rhs[(i, 0)].abs());
                u_max = u_max.max(u[i].abs());
            }
            if du_max <= 1e-13 * u_max.max(1e-300) || norm <= 1e-14 * scale.max(1e-300) {
                converged = true;
                break;
            }
        }
        if !converged {
            return Err(
                solvers::SolveError::Diverged { t: t1, what: "Newton iterations did not converge" }.into()
            );
        }
        // final kinematics and forces at the converged u
        for i in 0..n {
            a[i] = c0 * (u[i] - un[i]) - vn[i] / (beta * hs) - (0.5 / beta - 1.0) * an[i];
            v[i] = vn[i] + hs * ((1.0 - gamma) * an[i] + gamma * a[i]);
        }
        for i in 0..n {
            if kb[i] > 0.0 {
                let (fi, _, upi) = return_map(kb[i], fs[i], drift(&u, i), up[i]);
                f[i] = fi;
                slip[i] += (upi - up[i]).abs();
                up[i] = upi;
            }
        }
        // energy: trapezoid of p·u̇ and u̇ᵀCu̇
        let ag_prev = load.accel(t);
        let (mut p_v0, mut p_v1) = (0.0, 0.0);
        for i in 0..n {
            p_v0 += -m[i] * ag_prev * vn[i];
            p_v1 += -m[i] * ag1 * v[i];
        }
        matvec(&cmat, &vn, &mut tmp);
        let cv0: f64 = (0..n).map(|i| vn[i] * tmp[i]).sum();
        matvec(&cmat, &v, &mut tmp);
        let cv1: f64 = (0..n).map(|i| v[i] * tmp[i]).sum();
        input += 0.5 * hs * (p_v0 + p_v1);
        viscous += 0.5 * hs * (cv0 + cv1);
        // peaks at the step end, drifts also inside by the Hermite extremum
        let mut base = 0.0;
        for i in 0..n {
            let (d0, d1) = (drift(&un, i), drift(&u, i));
            let (w0, w1) = (drift(&vn, i), drift(&v, i));
            let cand = hermite_peak(t, d0, w0, t1, d1, w1);
            if cand.1 > res.peak_drift_m[i] {
                res.peak_drift_m[i] = cand.1;
                res.peak_drift_time_s[i] = cand.0;
            }
            let abs_acc = a[i] + ag1;
            if abs_acc.abs() > res.peak_floor_accel_mps2[i] {
                res.peak_floor_accel_mps2[i] = abs_acc.abs();
                res.peak_floor_accel_time_s[i] = t1;
            }
            res.peak_damper_force_n[i] = res.peak_damper_force_n[i].max(f[i].abs());
            base += m[i] * abs_acc;
        }
        if base.abs() > res.peak_base_shear_n {
            res.peak_base_shear_n = base.abs();
            res.peak_base_shear_time_s = t1;
        }
        let top = n - 1;
        let roof = hermite_peak(t, un[top], vn[top], t1, u[top], v[top]);
        if roof.1 > res.peak_roof_disp_m {
            (res.peak_roof_disp_time_s, res.peak_roof_disp_m) = roof;
        }
        t = t1;
        work.steps += 1;
    }
    let kinetic: f64 = (0..n).map(|i| 0.5 * m[i] * v[i] * v[i]).sum();
    let mut strain = 0.0;
    for i in 0..n {
        let d = drift(&u, i);
        strain += 0.5 * k_storey[i] * d * d;
        if kb[i] > 0.0 {
            strain += 0.5 * f[i] * f[i] / kb[i];
        }
    }
    let damper: f64 =
        (0..n).map(|i| if kb[i] > 0.0 && fs[i].is_finite() { fs[i] * slip[i] } else { 0.0 }).sum();
    let _ = &trial_up;
    res.accumulated_slip_m = slip;
    res.energy = FrameEnergy { input, kinetic, strain, viscous, damper };
    res.work = work;
    res.final_disp_m = u;
    res.final_vel_m_s = v;
    Ok(res)
}
