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

/// The method's constants for one frame and damper.
struct Newmark {
    m: f64,
    c: f64,
    k: f64,
    kb: f64,
    f_s: f64,
    /// displacement scale of the Newton tolerance
    scale: f64,
}

/// (u, u̇, ü, u_p, f_d) at a step's end.
type State = (f64, f64, f64, f64, f64);

const GAMMA: f64 = 0.5;
const BETA: f64 = 0.25;

impl Newmark {
    fn damper(&self, u: f64, up: f64) -> (f64, f64, f64) {
        if self.kb > 0.0 { return_map(self.kb, self.f_s, u, up) } else { (0.0, 0.0, up) }
    }

    /// ü and u̇ at the end of a step of length `h` from (u, u̇, ü) that ends at displacement `u1`.
    fn kinematics(&self, (u, v, a): (f64, f64, f64), h: f64, u1: f64) -> (f64, f64) {
        let a1 = (1.0 / (BETA * h * h)) * (u1 - u) - v / (BETA * h) - (0.5 / BETA - 1.0) * a;
        (a1, v + h * ((1.0 - GAMMA) * a + GAMMA * a1))
    }

    /// One step: Newton on the end displacement with the return map's tangent, from the explicit
    /// predictor, to |Δu| ≤ 1e-13 (|u| + scale); at most 50 iterations.
    fn step(
        &self,
        (u, v, a, up, _): State,
        h: f64,
        t1: f64,
        p1: f64,
        work: &mut Work,
    ) -> Result<State, SolveError> {
        let (c1, c2) = (1.0 / (BETA * h * h), GAMMA / (BETA * h));
        let kt_eff = |kt: f64| self.m * c1 + self.c * c2 + self.k + kt;
        let mut u1 = u + h * v + 0.5 * h * h * a;
        for _ in 0..50 {
            let (f, kt, _) = self.damper(u1, up);
            let (a1, v1) = self.kinematics((u, v, a), h, u1);
            let r = self.m * a1 + self.c * v1 + self.k * u1 + f - p1;
            work.rhs_evals += 1;
            let du = -r / kt_eff(kt);
            u1 += du;
            if du.abs() <= 1e-13 * (u1.abs() + self.scale) {
                let (fd1, _, up1) = self.damper(u1, up);
                let (a1, v1) = self.kinematics((u, v, a), h, u1);
                if !(u1.is_finite() && v1.is_finite()) {
                    return Err(SolveError::Diverged { t: t1, what: "state" });
                }
                return Ok((u1, v1, a1, up1, fd1));
            }
        }
        Err(SolveError::Diverged { t: t1, what: "Newton iteration of the return mapping" })
    }

    fn account(&self, (u, v, _, _, fd): State, input: f64, viscous: f64, damper: f64) -> EnergyAccount {
        let spring = if self.kb > 0.0 { 0.5 * fd * fd / self.kb } else { 0.0 };
        EnergyAccount {
            input,
            kinetic: 0.5 * self.m * v * v,
            strain: 0.5 * self.k * u * u + spring,
            viscous,
            damper,
        }
    }
}

fn observation(t: f64, (u, v, _, up, fd): State, slip_vel: f64, dissipated: f64) -> Observation {
    Observation { t, disp: u, vel: v, damper_force: fd, slip: up, slip_vel, dissipated }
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
    let scale = if f_s.is_finite() && kb > 0.0 { f_s / kb } else { 1e-3 };
    let nm = Newmark { m: frame.mass(), c: frame.damping(), k: frame.stiffness(), kb, f_s, scale };
    let mut t = 0.0;
    let mut p = load.force(0.0);
    let mut x: State = (0.0, 0.0, p / nm.m, 0.0, 0.0);
    let mut work = Work::default();
    let (mut e_in, mut e_visc, mut e_damp) = (0.0, 0.0, 0.0);
    sink.record(&observation(t, x, 0.0, e_damp));
    if sink.wants_energy() {
        sink.energy(t, &nm.account(x, e_in, e_visc, e_damp));
    }
    // the direction of the last step's slip (0: none): a slip starts on a step that slips
    // after one that did not, or the other way
    let mut slipping = 0.0;
    sink.slips_reported();
    let n = (t_end / dt - 1e-9).ceil().max(0.0) as u64;
    for i in 0..n {
        let t1 = if i + 1 == n { t_end } else { (i + 1) as f64 * dt };
        let h = t1 - t;
        let p1 = load.force(t1);
        let x1 = nm.step(x, h, t1, p1, &mut work)?;
        let ((u, v, a, up, _), (u1, v1, a1, up1, _)) = (x, x1);
        e_in += 0.5 * h * (p * v + p1 * v1);
        e_visc += 0.5 * h * nm.c * (v * v + v1 * v1);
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
            sink.sample(&observation(ts, (us, vs, 0.0, ups, kb * (us - ups)), slip_vel, e_damp));
        }
        (t, x, p) = (t1, x1, p1);
        sink.record(&observation(t, x, slip_vel, e_damp));
        if sink.wants_energy() {
            sink.energy(t, &nm.account(x, e_in, e_visc, e_damp));
        }
        if sink.done() {
            break;
        }
    }
    Ok(NewmarkRun { t, disp: x.0, vel: x.1, energy: nm.account(x, e_in, e_visc, e_damp), work })
}
