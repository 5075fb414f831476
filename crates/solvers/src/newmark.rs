//! Newmark's average-acceleration method (γ = ½, β = ¼) with a return-mapping elasto-plastic
//! damper: what OpenSees users run (`integrator Newmark 0.5 0.25` with a `Steel01`-like
//! elastic–perfectly-plastic material), kept as a familiar cross-check of the exact integrator.
//! Second order in the step away from yield events, first order across them.

use crate::sink::{Sink, hermite, hermite_extremum};
use crate::{SolveError, Work};
use models::{EnergyAccount, Frame, Load, Observation};

/// End state, energy and cost of a Newmark run.
#[derive(Clone, Copy, Debug)]
pub struct NewmarkRun {
    /// Final time, s.
    pub t: f64,
    /// Final displacement, m.
    pub disp: f64,
    /// Final velocity, m/s.
    pub vel: f64,
    /// Energy account at the end (input and viscous by the trapezoidal rule).
    pub energy: EnergyAccount,
    /// Work (`rhs_evals` counts residual evaluations of the Newton iterations).
    pub work: Work,
}

/// Return mapping of the elastic–perfectly-plastic spring: (force, tangent, new u_p).
#[inline]
fn return_map(kb: f64, f_s: f64, u: f64, up: f64) -> (f64, f64, f64) {
    let trial = kb * (u - up);
    if trial.abs() <= f_s {
        (trial, kb, up)
    } else {
        let f = f_s * trial.signum();
        (f, 0.0, u - f / kb)
    }
}

/// Elasto-plastic frame (`kb` N/m, `f_s` N; `kb = 0` gives the bare frame) from rest under
/// `load`, fixed step `dt`.
pub fn elasto_plastic<L: Load, S: Sink>(
    frame: &Frame,
    kb: f64,
    f_s: f64,
    load: &L,
    t_end: f64,
    dt: f64,
    sink: &mut S,
) -> Result<NewmarkRun, SolveError> {
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(SolveError::BadSetting { name: "dt_s", value: dt, expected: "a step > 0 s" });
    }
    let (m, c, k) = (frame.mass(), frame.damping(), frame.stiffness());
    let (gamma, beta) = (0.5, 0.25);
    let (mut t, mut u, mut v, mut up) = (0.0, 0.0, 0.0, 0.0);
    let mut p = load.force(0.0);
    let mut fd = 0.0;
    let mut a = (p - c * v - k * u - fd) / m;
    let mut work = Work::default();
    let (mut e_in, mut e_visc, mut e_damp) = (0.0, 0.0, 0.0);
    let account = |u: f64, v: f64, fd: f64, input: f64, viscous: f64, damper: f64| {
        let spring = if kb > 0.0 { 0.5 * fd * fd / kb } else { 0.0 };
        EnergyAccount { input, kinetic: 0.5 * m * v * v, strain: 0.5 * k * u * u + spring, viscous, damper }
    };
    sink.record(&Observation {
        t,
        disp: u,
        vel: v,
        damper_force: fd,
        slip: up,
        slip_vel: 0.0,
        dissipated: e_damp,
    });
    if sink.wants_energy() {
        sink.energy(t, &account(u, v, fd, e_in, e_visc, e_damp));
    }
    // the direction of the last step's slip (0: none): a slip starts on a step that slips
    // after one that did not, or the other way
    let mut slipping = 0.0;
    sink.slips_reported();
    let n = (t_end / dt - 1e-9).ceil().max(0.0) as u64;
    let scale = if f_s.is_finite() && kb > 0.0 { f_s / kb } else { 1e-3 };
    for i in 0..n {
        let t1 = if i + 1 == n { t_end } else { (i + 1) as f64 * dt };
        let h = t1 - t;
        let p1 = load.force(t1);
        let (c1, c2) = (1.0 / (beta * h * h), gamma / (beta * h));
        let mut u1 = u + h * v + 0.5 * h * h * a; // explicit predictor
        let (mut fd1, mut up1) = (fd, up);
        for iter in 0..50 {
            let (f, kt, upn) = if kb > 0.0 { return_map(kb, f_s, u1, up) } else { (0.0, 0.0, up) };
            let a1 = c1 * (u1 - u) - v / (beta * h) - (0.5 / beta - 1.0) * a;
            let v1 = v + h * ((1.0 - gamma) * a + gamma * a1);
            let r = m * a1 + c * v1 + k * u1 + f - p1;
            work.rhs_evals += 1;
            let kt_eff = m * c1 + c * c2 + k + kt;
            let du = -r / kt_eff;
            u1 += du;
            fd1 = f;
            up1 = upn;
            if du.abs() <= 1e-13 * (u1.abs() + scale) {
                let (f, _, upn) = if kb > 0.0 { return_map(kb, f_s, u1, up) } else { (0.0, 0.0, up) };
                fd1 = f;
                up1 = upn;
                break;
            }
            if iter == 49 {
                return Err(SolveError::Diverged { t: t1, what: "Newton iteration of the return mapping" });
            }
        }
        let a1 = c1 * (u1 - u) - v / (beta * h) - (0.5 / beta - 1.0) * a;
        let v1 = v + h * ((1.0 - gamma) * a + gamma * a1);
        if !(u1.is_finite() && v1.is_finite()) {
            return Err(SolveError::Diverged { t: t1, what: "state" });
        }
        e_in += 0.5 * h * (p * v + p1 * v1);
        e_visc += 0.5 * h * c * (v * v + v1 * v1);
        if kb > 0.0 {
            e_damp += f_s * (up1 - up).abs();
        }
        if let Some((te, ue)) = hermite_extremum(t, u, v, t1, u1, v1) {
            sink.extremum(te, ue);
        }
        work.steps += 1;
        let slip_vel = (up1 - up) / h;
        let dir = if up1 != up { slip_vel.signum() } else { 0.0 };
        if dir != 0.0 && dir != slipping {
            sink.slip_started(t);
        }
        slipping = dir;
        while sink.next_sample() <= t1 {
            let ts = sink.next_sample().max(t);
            let th = (ts - t) / h;
            let [us, vs] = hermite([u, v], [v, a], [u1, v1], [v1, a1], h, th);
            let ups = up + th * (up1 - up);
            sink.sample(&Observation {
                t: ts,
                disp: us,
                vel: vs,
                damper_force: kb * (us - ups),
                slip: ups,
                slip_vel,
                dissipated: e_damp,
            });
        }
        (t, u, v, a, p, fd, up) = (t1, u1, v1, a1, p1, fd1, up1);
        sink.record(&Observation {
            t,
            disp: u,
            vel: v,
            damper_force: fd,
            slip: up,
            slip_vel,
            dissipated: e_damp,
        });
        if sink.wants_energy() {
            sink.energy(t, &account(u, v, fd, e_in, e_visc, e_damp));
        }
        if sink.done() {
            break;
        }
    }
    let energy = account(u, v, fd, e_in, e_visc, e_damp);
    Ok(NewmarkRun { t, disp: u, vel: v, energy, work })
}
