//! Adaptive Dormand–Prince 5(4) with its 4th-order dense output. The attempt function is
//! shared with the stiffness-switching driver, and `#[inline(always)]` so that both are compiled
//! with it in place.

use super::control::{AdaptiveConfig, Controller, initial_step};
use super::energy::EnergySum;
use super::{OdeRun, axpy, observe, offer_jump, report_energy, samples, with_dissipation};
use crate::sink::Sink;
use crate::{SolveError, Work};
use models::ode::{OdeModel, Powers};
use models::{Load, Observation};

// Dormand–Prince 5(4) coefficients (Dormand & Prince 1980; dense output: Hairer, Nørsett &
// Wanner, Solving ODEs I, §II.6).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// The continuous extension of one Dormand–Prince step, order 4.
#[derive(Clone, Copy, Debug)]
pub struct DenseStep<const N: usize> {
    t0: f64,
    h: f64,
    r: [[f64; N]; 5],
}

impl<const N: usize> DenseStep<N> {
    /// The interpolated state at `t` in the step.
    pub fn at(&self, t: f64) -> [f64; N] {
        let th = (t - self.t0) / self.h;
        let th1 = 1.0 - th;
        let mut y = [0.0; N];
        for i in 0..N {
            let r = &self.r;
            y[i] = r[0][i] + th * (r[1][i] + th1 * (r[2][i] + th * (r[3][i] + th1 * r[4][i])));
        }
        y
    }
}

/// One Dormand–Prince attempt of step `hh` from `(t, y)` with `k1 = F(y)`, ending at `t1`.
pub(super) struct DpAttempt<const N: usize> {
    pub(super) y1: [f64; N],
    /// F at y1 (first same as last: the next step's k1), and the powers and observation there
    pub(super) k7: [f64; N],
    pub(super) end: (Powers, Observation),
    pub(super) err: [f64; N],
    /// k3, k4, k5, k6 (for the dense output) and the stage y6 (for the stiffness estimate)
    k: [[f64; N]; 4],
    y6: [f64; N],
    /// the force at t + h (a harmonic force costs a sine: evaluated once)
    pub(super) p1: f64,
}

impl<const N: usize> DpAttempt<N> {
    /// Hairer's stiffness estimate h·‖k7 − k6‖/‖y1 − y6‖ (y6 and y1 are both at t + h): near or
    /// above 3.3 the step is limited by stability, not accuracy.
    pub(super) fn h_lambda(&self, hh: f64) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..N {
            num += (self.k7[i] - self.k[3][i]) * (self.k7[i] - self.k[3][i]);
            den += (self.y1[i] - self.y6[i]) * (self.y1[i] - self.y6[i]);
        }
        if den > 0.0 { hh * (num / den).sqrt() } else { 0.0 }
    }

    /// The continuous extension of the (accepted) step.
    pub(super) fn dense(&self, t0: f64, hh: f64, y: &[f64; N], k1: &[f64; N]) -> DenseStep<N> {
        let [k3, k4, k5, k6] = &self.k;
        let mut r = [[0.0; N]; 5];
        for i in 0..N {
            let ydiff = self.y1[i] - y[i];
            let bspl = hh * k1[i] - ydiff;
            r[0][i] = y[i];
            r[1][i] = ydiff;
            r[2][i] = bspl;
            r[3][i] = ydiff - hh * self.k7[i] - bspl;
            r[4][i] = hh * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * self.k7[i]);
        }
        DenseStep { t0, h: hh, r }
    }
}

#[inline(always)]
pub(super) fn dopri5_attempt<const N: usize, M: OdeModel<N>, L: Load>(
    model: &M,
    load: &L,
    (t, y, k1): (f64, &[f64; N], &[f64; N]),
    hh: f64,
    t1: f64,
) -> DpAttempt<N> {
    let f = |dt: f64| load.force(t + dt);
    let k2 = model.rhs(&axpy(y, &[(hh * A21, k1)]), f(C2 * hh));
    let k3 = model.rhs(&axpy(y, &[(hh * A31, k1), (hh * A32, &k2)]), f(C3 * hh));
    let k4 = model.rhs(&axpy(y, &[(hh * A41, k1), (hh * A42, &k2), (hh * A43, &k3)]), f(C4 * hh));
    let y5 = axpy(y, &[(hh * A51, k1), (hh * A52, &k2), (hh * A53, &k3), (hh * A54, &k4)]);
    let k5 = model.rhs(&y5, f(C5 * hh));
    let y6 = axpy(y, &[(hh * A61, k1), (hh * A62, &k2), (hh * A63, &k3), (hh * A64, &k4), (hh * A65, &k5)]);
    let p1 = load.force(t1);
    let k6 = model.rhs(&y6, p1);
    let y1 = axpy(y, &[(hh * A71, k1), (hh * A73, &k3), (hh * A74, &k4), (hh * A75, &k5), (hh * A76, &k6)]);
    let (k7, pw1, ob1) = model.at_step_end(t1, &y1, p1);
    let mut err = [0.0; N];
    for i in 0..N {
        err[i] = hh * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
    }
    DpAttempt { y1, k7, end: (pw1, ob1), err, k: [k3, k4, k5, k6], y6, p1 }
}

/// Adaptive Dormand–Prince 5(4) over `[0, t_end]` from rest. Steps end on the load's kinks.
/// Interior extrema of u are located on the dense output.
pub fn dopri5<const N: usize, M: OdeModel<N>, L: Load, S: Sink>(
    model: &M,
    load: &L,
    t_end: f64,
    cfg: AdaptiveConfig,
    sink: &mut S,
) -> Result<OdeRun<N>, SolveError> {
    cfg.validate()?;
    let mut ctl = Controller::new(model, cfg, 5.0);
    let mut y = model.at_rest();
    let mut t = 0.0;
    let mut work = Work::default();
    let mut e = EnergySum::default();
    sink.record(&observe(model, t, &y, &e));
    report_energy(model, sink, t, &y, &e);
    let mut p = load.force(t);
    let mut k1 = model.rhs(&y, p);
    work.rhs_evals += 1;
    let mut h = initial_step(t_end, cfg.h_max);
    while t < t_end && !sink.done() {
        if work.steps + work.rejected >= cfg.max_steps {
            return Err(SolveError::TooManySteps { t, steps: work.steps, limit: cfg.max_steps });
        }
        let stop = load.next_breakpoint(t).min(t_end);
        let (hh, lands) = ctl.clip(t, h, stop);
        if hh <= 1e-14 * t.abs().max(1.0) {
            return Err(SolveError::StepUnderflow { t, h: hh });
        }
        let t1 = if lands { stop } else { t + hh };
        let a = dopri5_attempt(model, load, (t, &y, &k1), hh, t1);
        work.rhs_evals += 6;
        let (y1, k7) = (a.y1, a.k7);
        let en = if y1.iter().all(|x| x.is_finite()) { ctl.norm(&y, &y1, &a.err) } else { f64::INFINITY };
        let h_next = ctl.propose(hh, en);
        if en <= 1.0 {
            if y[1] * y1[1] < 0.0 {
                let dense = a.dense(t, hh, &y, &k1);
                let tz = crate::roots::find_root(|s| dense.at(s)[1], t, t1, y[1], y1[1]);
                sink.extremum(tz, dense.at(tz)[0]);
            }
            let p1 = a.p1;
            let d0 = e.damper;
            e.add(model, t1 - t, (&y, &k1, p), (&y1, &k7, a.end.0), load.force(0.5 * (t + t1)));
            if sink.next_sample() <= t1 {
                let dense = a.dense(t, hh, &y, &k1);
                samples(model, sink, (t, t1), (d0, e.damper), |ts| dense.at(ts));
            }
            ctl.accept(&y1);
            work.steps += 1;
            (t, y, p, k1) = (t1, y1, p1, k7);
            sink.record(&with_dissipation(a.end.1, &e));
            report_energy(model, sink, t, &y, &e);
            offer_jump(model, sink, t, &mut y, p, &mut k1, &mut e, &mut work);
        } else {
            work.rejected += 1;
        }
        h = h_next;
        if !h.is_finite() {
            return Err(SolveError::Diverged { t, what: "step size" });
        }
    }
    Ok(OdeRun { t, state: y, energy: e.account(model, &y), work })
}
