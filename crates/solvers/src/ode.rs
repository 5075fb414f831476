//! Runge–Kutta-type integrators for the [`OdeModel`] forms: fixed-step RK4 (the paper's),
//! adaptive Dormand–Prince 5(4) with dense output, the L-stable Rosenbrock methods ROS3, RODAS3
//! and RODAS4 with an analytic Jacobian for the stiff damper-assembly model, and
//! [`auto_switching`] between Dormand–Prince and RODAS4 by a stiffness estimate.
//!
//! All push every accepted step into the sink, the interior extremum of u inside a step
//! (velocity zero), and the motion at the instants the sink asks for ([`Sink::next_sample`]),
//! from their interpolant: cubic Hermite for RK4 and the Rosenbrock methods, the 4th-order
//! dense output for Dormand–Prince.
//!
//! The energy account is integrated alongside by Simpson's rule on the model's [`Powers`] at
//! the step's ends and at a cubic-Hermite mid-step state (built from the right-hand sides the
//! methods evaluate anyway), so its residual reflects the integrator's error.

use crate::linalg::Inverse;
use crate::sink::{Sink, hermite, hermite_extremum};
use crate::{SolveError, Work};
use models::ode::{OdeModel, Powers};
use models::{EnergyAccount, Load, Observation};

/// The state at the end of an ODE run, its energy account and what it cost.
#[derive(Clone, Copy, Debug)]
pub struct OdeRun<const N: usize> {
    /// Final time, s.
    pub t: f64,
    /// Final state.
    pub state: [f64; N],
    /// Energy account at the end.
    pub energy: EnergyAccount,
    /// Work counters.
    pub work: Work,
}

/// Running energy integrals.
#[derive(Clone, Copy, Debug, Default)]
struct EnergySum {
    input: f64,
    viscous: f64,
    damper: f64,
    /// the powers at the end of the last step: the start of the next
    last: Option<Powers>,
}

impl EnergySum {
    /// Add [t, t + h] from the end states, their derivatives, the start force, the powers at the
    /// end (from [`OdeModel::at_step_end`]) and the mid-step force: input and viscous power by
    /// Simpson's rule with the cubic Hermite mid-step velocity, the damper's by the trapezoid
    /// corrected with the end slopes, h/2 (P0 + P1) + h²/12 (P0' − P1') (the same order, and no
    /// mid-step evaluation of the damper law; measured: 2–3 % of a spectrum run), never below
    /// zero. States begin with (u, u̇), as everywhere here.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn add<const N: usize, M: OdeModel<N>>(
        &mut self,
        model: &M,
        h: f64,
        (y0, f0, p0): (&[f64; N], &[f64; N], f64),
        (y1, f1, c): (&[f64; N], &[f64; N], Powers),
        pm: f64,
    ) {
        let a = self.last.unwrap_or_else(|| model.powers(y0, p0));
        self.last = Some(c);
        let (v0, v1) = (y0[1], y1[1]);
        let vm = 0.5 * (v0 + v1) + 0.125 * h * (f0[1] - f1[1]);
        let w = h / 6.0;
        self.input += w * (a.input + 4.0 * pm * vm + c.input);
        self.viscous += w * (a.viscous + 4.0 * model.viscous_damping() * vm * vm + c.viscous);
        // the corrected trapezoid integrates a cubic, which can dip below zero where the power
        // rises from or falls to nothing; the slider only dissipates
        let dissipated = 0.5 * h * (a.damper + c.damper) + h * h / 12.0 * (a.damper_rate - c.damper_rate);
        self.damper += dissipated.max(0.0);
    }

    /// The state jumped from `old` to `new` (a sink's [`Sink::adjust`]): book the change of
    /// stored energy as input, and restart the quadrature at the new state.
    fn jumped<const N: usize, M: OdeModel<N>>(&mut self, model: &M, old: &[f64; N], new: &[f64; N]) {
        let (k0, s0) = model.stored(old);
        let (k1, s1) = model.stored(new);
        self.input += (k1 + s1) - (k0 + s0);
        self.last = None;
    }

    fn account<const N: usize, M: OdeModel<N>>(&self, model: &M, y: &[f64; N]) -> EnergyAccount {
        let (kinetic, strain) = model.stored(y);
        EnergyAccount { input: self.input, kinetic, strain, viscous: self.viscous, damper: self.damper }
    }
}

#[inline]
fn observe<const N: usize, M: OdeModel<N>>(model: &M, t: f64, y: &[f64; N], e: &EnergySum) -> Observation {
    with_dissipation(model.observe(t, y), e)
}

#[inline]
fn with_dissipation(o: Observation, e: &EnergySum) -> Observation {
    Observation { dissipated: e.damper, ..o }
}

/// Pass the sink the motion at each instant it asks for in the accepted step [t0, t1], from
/// the interpolant `at`; the dissipation, (d0, d1) at the ends, is interpolated linearly.
#[inline]
fn samples<const N: usize, M: OdeModel<N>, S: Sink>(
    model: &M,
    sink: &mut S,
    (t0, t1): (f64, f64),
    (d0, d1): (f64, f64),
    at: impl Fn(f64) -> [f64; N],
) {
    while sink.next_sample() <= t1 {
        let ts = sink.next_sample().max(t0);
        let th = (ts - t0) / (t1 - t0);
        sink.sample(&Observation { dissipated: d0 + th * (d1 - d0), ..model.observe(ts, &at(ts)) });
    }
}

/// Error control of the adaptive integrators.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveConfig {
    /// Relative tolerance on every state, relative to the largest magnitude it has
    /// reached so far (so the error is controlled relative to the response amplitude).
    pub rtol: f64,
    /// Largest step, s.
    pub h_max: f64,
    /// Step budget; exceeding it is [`SolveError::TooManySteps`].
    pub max_steps: u64,
}

impl AdaptiveConfig {
    /// `rtol` with no step cap and a budget of 20 million steps.
    pub fn with_rtol(rtol: f64) -> Self {
        Self { rtol, h_max: f64::INFINITY, max_steps: 20_000_000 }
    }

    fn validate(&self) -> Result<(), SolveError> {
        if !(self.rtol > 1e-14 && self.rtol < 1.0) {
            return Err(SolveError::BadSetting {
                name: "rtol",
                value: self.rtol,
                expected: "1e-14 < rtol < 1",
            });
        }
        if !(self.h_max > 0.0) {
            return Err(SolveError::BadSetting {
                name: "h_max_s",
                value: self.h_max,
                expected: "h_max > 0 s",
            });
        }
        Ok(())
    }
}

#[inline]
fn axpy<const N: usize>(y: &[f64; N], terms: &[(f64, &[f64; N])]) -> [f64; N] {
    let mut out = *y;
    for (c, k) in terms {
        if *c != 0.0 {
            for i in 0..N {
                out[i] += c * k[i];
            }
        }
    }
    out
}

/// Offer the state to the sink ([`Sink::adjust`]); after a jump, re-evaluate F and book the
/// jump's energy.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn offer_jump<const N: usize, M: OdeModel<N>, S: Sink>(
    model: &M,
    sink: &mut S,
    t: f64,
    y: &mut [f64; N],
    p: f64,
    f: &mut [f64; N],
    e: &mut EnergySum,
    work: &mut Work,
) {
    let old = *y;
    if sink.adjust(t, y) {
        *f = model.rhs(y, p);
        work.rhs_evals += 1;
        e.jumped(model, &old, y);
    }
}

#[inline]
fn check_finite<const N: usize>(t: f64, y: &[f64; N]) -> Result<(), SolveError> {
    if y.iter().all(|x| x.is_finite()) { Ok(()) } else { Err(SolveError::Diverged { t, what: "state" }) }
}

/// Fixed-step classical RK4 over `[0, t_end]` from rest, step `dt` (the last step is shortened
/// to land on `t_end`).
pub fn rk4<const N: usize, M: OdeModel<N>, L: Load, S: Sink>(
    model: &M,
    load: &L,
    t_end: f64,
    dt: f64,
    sink: &mut S,
) -> Result<OdeRun<N>, SolveError> {
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(SolveError::BadSetting { name: "dt_s", value: dt, expected: "a step > 0 s" });
    }
    let mut y = model.at_rest();
    let mut t = 0.0;
    let mut work = Work::default();
    let mut e = EnergySum::default();
    sink.record(&observe(model, t, &y, &e));
    let mut p = load.force(t);
    let mut k1 = model.rhs(&y, p);
    work.rhs_evals += 1;
    let n = (t_end / dt - 1e-9).ceil().max(0.0) as u64;
    for i in 0..n {
        let t1 = if i + 1 == n { t_end } else { (i + 1) as f64 * dt };
        let h = t1 - t;
        let pm = load.force(t + 0.5 * h);
        let p1 = load.force(t1);
        let k2 = model.rhs(&axpy(&y, &[(0.5 * h, &k1)]), pm);
        let k3 = model.rhs(&axpy(&y, &[(0.5 * h, &k2)]), pm);
        let k4 = model.rhs(&axpy(&y, &[(h, &k3)]), p1);
        let y1 = axpy(&y, &[(h / 6.0, &k1), (h / 3.0, &k2), (h / 3.0, &k3), (h / 6.0, &k4)]);
        check_finite(t1, &y1)?;
        let (f1, pw1, ob1) = model.at_step_end(t1, &y1, p1); // f1: the next step's k1
        work.rhs_evals += 4;
        work.steps += 1;
        let d0 = e.damper;
        e.add(model, h, (&y, &k1, p), (&y1, &f1, pw1), pm);
        if let Some((te, ue)) = hermite_extremum(t, y[0], y[1], t1, y1[0], y1[1]) {
            sink.extremum(te, ue);
        }
        samples(model, sink, (t, t1), (d0, e.damper), |ts| hermite(y, k1, y1, f1, h, (ts - t) / h));
        (y, t, p, k1) = (y1, t1, p1, f1);
        sink.record(&with_dissipation(ob1, &e));
        offer_jump(model, sink, t, &mut y, p, &mut k1, &mut e, &mut work);
        if sink.done() {
            break;
        }
    }
    Ok(OdeRun { t, state: y, energy: e.account(model, &y), work })
}

/// Step-size control shared by the adaptive methods.
struct Controller<const N: usize> {
    cfg: AdaptiveConfig,
    /// running max |y_i|, floored by the model's absolute scale
    reference: [f64; N],
    /// 1 / (error order)
    inv_order: f64,
    /// the error order, when it is a whole number
    order: u32,
    rejected_last: bool,
}

impl<const N: usize> Controller<N> {
    fn new<M: OdeModel<N>>(model: &M, cfg: AdaptiveConfig, error_order: f64) -> Self {
        let mut reference = [0.0; N];
        for (i, r) in reference.iter_mut().enumerate() {
            *r = model.abs_floor(i);
        }
        let order = if error_order.fract() == 0.0 { error_order as u32 } else { 0 };
        Self { cfg, reference, inv_order: 1.0 / error_order, order, rejected_last: false }
    }

    /// RMS of err_i / (rtol · max(|y_i|, |y1_i|, reference_i)).
    fn norm(&self, y: &[f64; N], y1: &[f64; N], err: &[f64; N]) -> f64 {
        let mut s = 0.0;
        for i in 0..N {
            let sc = self.cfg.rtol * larger(larger(y[i].abs(), y1[i].abs()), self.reference[i]);
            let e = err[i] / sc;
            s += e * e;
        }
        (s / N as f64).sqrt()
    }

    fn accept(&mut self, y1: &[f64; N]) {
        for i in 0..N {
            self.reference[i] = larger(self.reference[i], y1[i].abs());
        }
    }

    /// Next step after an attempt with error norm `e` (accepted iff e ≤ 1).
    fn propose(&mut self, h: f64, e: f64) -> f64 {
        let e = e.max(1e-10);
        // e^(−1/q); the common orders without `powf` (a measurable share of a cheap step)
        let root = match self.order {
            4 => inverse_fourth_root_approx(e),
            3 => 1.0 / cbrt_approx(e),
            5 => 1.0 / fifth_root_approx(e),
            _ => e.powf(-self.inv_order),
        };
        let mut fac = (0.9 * root).clamp(0.2, 5.0);
        if e > 1.0 {
            self.rejected_last = true;
            fac = fac.min(0.9);
        } else {
            if self.rejected_last {
                fac = fac.min(1.0);
            }
            self.rejected_last = false;
        }
        (h * fac).min(self.cfg.h_max)
    }

    /// Clip `h` to land on the load's next kink (or t_end) without leaving a sliver.
    fn clip(&self, t: f64, h: f64, stop: f64) -> (f64, bool) {
        let rem = stop - t;
        if h >= rem * (1.0 - 1e-12) {
            (rem, true)
        } else if h > 0.5 * rem {
            (0.5 * rem, false)
        } else {
            (h, false)
        }
    }
}

/// Cube root of `x > 0` to 0.1 % (relative), for the step-size factor of the order-3 methods,
/// which needs no more: `f64::cbrt` is a slow software routine (14 % of a ROS3 step, measured).
/// A guess from a third of the exponent bits, then one Newton step.
#[inline]
fn cbrt_approx(x: f64) -> f64 {
    let y = f64::from_bits(x.to_bits() / 3 + 0x2a9f_7893_782d_a1ce);
    (2.0 * y + x / (y * y)) * (1.0 / 3.0)
}

/// The larger of `a` and `b` by one comparison (`f64::max` also sorts out NaNs, which costs
/// instructions on every step; the states here are finite, checked before they are used).
#[inline(always)]
fn larger(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

/// x^(−1/4) for `x > 0` to 0.3 % (relative), for the order-4 methods' step-size factor: two
/// square roots and a division sat on the step's critical path (5 % of a spectrum run's
/// samples). A guess from a quarter of the exponent bits, then one Newton step.
#[inline]
fn inverse_fourth_root_approx(x: f64) -> f64 {
    let y = f64::from_bits(0x4fea_ef26_ce91_4000 - x.to_bits() / 4);
    let y2 = y * y;
    y * (1.25 - 0.25 * x * y2 * y2)
}

/// Fifth root of `x > 0` to 0.4 % (relative), for DOPRI5's step-size factor (`powf` was 6 % of
/// a frequency-response run, measured). A guess from a fifth of the exponent bits, then one
/// Newton step.
#[inline]
fn fifth_root_approx(x: f64) -> f64 {
    let y = f64::from_bits(x.to_bits() / 5 + 0x3325_b080_4571_e666);
    let y2 = y * y;
    (4.0 * y + x / (y2 * y2)) * 0.2
}

fn initial_step(t_end: f64, h_max: f64) -> f64 {
    (1e-6 * t_end.max(1.0)).min(h_max)
}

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
struct DpAttempt<const N: usize> {
    y1: [f64; N],
    /// F at y1 (first same as last: the next step's k1), and the powers and observation there
    k7: [f64; N],
    end: (Powers, Observation),
    err: [f64; N],
    /// k3, k4, k5, k6 (for the dense output) and the stage y6 (for the stiffness estimate)
    k: [[f64; N]; 4],
    y6: [f64; N],
    /// the force at t + h (a harmonic force costs a sine: evaluated once)
    p1: f64,
}

impl<const N: usize> DpAttempt<N> {
    /// Hairer's stiffness estimate h·‖k7 − k6‖/‖y1 − y6‖ (y6 and y1 are both at t + h): near or
    /// above 3.3 the step is limited by stability, not accuracy.
    fn h_lambda(&self, hh: f64) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..N {
            num += (self.k7[i] - self.k[3][i]) * (self.k7[i] - self.k[3][i]);
            den += (self.y1[i] - self.y6[i]) * (self.y1[i] - self.y6[i]);
        }
        if den > 0.0 { hh * (num / den).sqrt() } else { 0.0 }
    }

    /// The continuous extension of the (accepted) step.
    fn dense(&self, t0: f64, hh: f64, y: &[f64; N], k1: &[f64; N]) -> DenseStep<N> {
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
fn dopri5_attempt<const N: usize, M: OdeModel<N>, L: Load>(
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
                let tz = crate::phase::find_root(|s| dense.at(s)[1], t, t1, y[1], y1[1]);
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

/// A Rosenbrock method in the form (Hairer & Wanner, *Solving ODEs II*, §IV.7)
/// `(I/(hγ) − J) K_i = F(t + α_i h, y + Σ a_ij K_j) + Σ (c_ij/h) K_j + γ_i h ∂F/∂t`,
/// `y1 = y + Σ m_j K_j`, error estimate `Σ e_j K_j`.
struct Tableau<const S: usize> {
    gamma: f64,
    alpha: [f64; S],
    gamma_i: [f64; S],
    a: [[f64; S]; S],
    c: [[f64; S]; S],
    m: [f64; S],
    e: [f64; S],
    /// stage i needs a new F evaluation (false: reuse stage i − 1's)
    new_f: [bool; S],
    /// order of the error estimate's leading term (step-size exponent 1/q)
    error_order: f64,
}

// RODAS3: 4 stages, 3 function evaluations, order 3 with an embedded 2nd-order estimate,
// stiffly accurate and L-stable (Sandu et al. 1997; coefficients as in KPP/FATODE).
const RODAS3: Tableau<4> = Tableau {
    gamma: 0.5,
    alpha: [0.0, 0.0, 1.0, 1.0],
    gamma_i: [0.5, 1.5, 0.0, 0.0],
    a: [[0.0; 4], [0.0, 0.0, 0.0, 0.0], [2.0, 0.0, 0.0, 0.0], [2.0, 0.0, 1.0, 0.0]],
    c: [[0.0; 4], [4.0, 0.0, 0.0, 0.0], [1.0, -1.0, 0.0, 0.0], [1.0, -1.0, -8.0 / 3.0, 0.0]],
    m: [2.0, 0.0, 1.0, 1.0],
    e: [0.0, 0.0, 0.0, 1.0],
    new_f: [true, false, true, true],
    error_order: 3.0,
};

// ROS3: 3 stages, 2 function evaluations (stage 3 reuses stage 2's), order 3 with an embedded
// 2nd-order estimate, L-stable but not stiffly accurate (Sandu, Verwer, Blom, Spee, Carmichael
// & Potra 1997, "Benchmarking stiff ODE solvers for atmospheric chemistry problems II:
// Rosenbrock solvers"; coefficients as in KPP). `tests/verification.rs` checks its order.
const ROS3: Tableau<3> = Tableau {
    gamma: 0.435_866_521_508_459,
    alpha: [0.0, 0.435_866_521_508_459, 0.435_866_521_508_459],
    gamma_i: [0.435_866_521_508_459, 0.242_919_964_548_168_04, 2.185_138_002_766_405_8],
    a: [[0.0; 3], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
    c: [[0.0; 3], [-1.015_617_108_387_770_2, 0.0, 0.0], [4.075_995_645_253_77, 9.207_679_429_833_079, 0.0]],
    m: [1.0, 6.169_794_704_382_824_5, -0.427_722_565_432_185_73],
    e: [0.5, -2.907_955_871_680_547, 0.223_540_698_978_115_7],
    new_f: [true, true, false],
    error_order: 3.0,
};

// RODAS4: 6 stages, order 4 with an embedded 3rd-order estimate, stiffly accurate, L-stable
// (Hairer & Wanner, Solving ODEs II, §VI.4; coefficients of their code RODAS).
const RODAS4: Tableau<6> = Tableau {
    gamma: 0.25,
    alpha: [0.0, 0.386, 0.210, 0.630, 1.0, 1.0],
    gamma_i: [0.25, -0.1043, 0.1035, -0.3620000000000023e-01, 0.0, 0.0],
    a: [
        [0.0; 6],
        [0.1544e+01, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.9466785280815826, 0.2557011698983284, 0.0, 0.0, 0.0, 0.0],
        [0.3314825187068521e+01, 0.2896124015972201e+01, 0.9986419139977817, 0.0, 0.0, 0.0],
        [
            0.1221224509226641e+01,
            0.6019134481288629e+01,
            0.1253708332932087e+02,
            -0.6878860361058950,
            0.0,
            0.0,
        ],
        [
            0.1221224509226641e+01,
            0.6019134481288629e+01,
            0.1253708332932087e+02,
            -0.6878860361058950,
            1.0,
            0.0,
        ],
    ],
    c: [
        [0.0; 6],
        [-0.56688e+01, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-0.2430093356833875e+01, -0.2063599157091915, 0.0, 0.0, 0.0, 0.0],
        [-0.1073529058151375, -0.9594562251023355e+01, -0.2047028614809616e+02, 0.0, 0.0, 0.0],
        [
            0.7496443313967647e+01,
            -0.1024680431464352e+02,
            -0.3399990352819905e+02,
            0.1170890893206160e+02,
            0.0,
            0.0,
        ],
        [
            0.8083246795921522e+01,
            -0.7981132988064893e+01,
            -0.3152159432874371e+02,
            0.1631930543123136e+02,
            -0.6058818238834054e+01,
            0.0,
        ],
    ],
    m: [
        0.1221224509226641e+01,
        0.6019134481288629e+01,
        0.1253708332932087e+02,
        -0.6878860361058950,
        1.0,
        1.0,
    ],
    e: [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    new_f: [true; 6],
    error_order: 4.0,
};

/// A tableau as a type: each method's driver is then compiled with its coefficients known,
/// so the stage loops unroll and zero coefficients drop out (a `&Tableau` argument kept them
/// as loads and branches).
trait Method<const ST: usize> {
    const TAB: Tableau<ST>;
}
struct Rodas4;
impl Method<6> for Rodas4 {
    const TAB: Tableau<6> = RODAS4;
}
struct Rodas3;
impl Method<4> for Rodas3 {
    const TAB: Tableau<4> = RODAS3;
}
struct Ros3;
impl Method<3> for Ros3 {
    const TAB: Tableau<3> = ROS3;
}

/// Adaptive RODAS4 over `[0, t_end]` from rest, with the model's analytic Jacobian and the
/// load's analytic time derivative. Steps end on the load's kinks.
pub fn rodas4<const N: usize, M: OdeModel<N>, L: Load, S: Sink>(
    model: &M,
    load: &L,
    t_end: f64,
    cfg: AdaptiveConfig,
    sink: &mut S,
) -> Result<OdeRun<N>, SolveError> {
    rosenbrock::<N, 6, Rodas4, M, L, S>(model, load, t_end, cfg, sink)
}

/// Adaptive RODAS3 (order 3, three force evaluations a step): cheaper per step than RODAS4,
/// which pays off where the load's kinks, not accuracy, set the steps (records).
pub fn rodas3<const N: usize, M: OdeModel<N>, L: Load, S: Sink>(
    model: &M,
    load: &L,
    t_end: f64,
    cfg: AdaptiveConfig,
    sink: &mut S,
) -> Result<OdeRun<N>, SolveError> {
    rosenbrock::<N, 4, Rodas3, M, L, S>(model, load, t_end, cfg, sink)
}

/// Adaptive ROS3 (order 3, two force evaluations a step, three solves with one LU): the
/// cheapest step of the three Rosenbrock methods, for loads whose kinks set the steps.
pub fn ros3<const N: usize, M: OdeModel<N>, L: Load, S: Sink>(
    model: &M,
    load: &L,
    t_end: f64,
    cfg: AdaptiveConfig,
    sink: &mut S,
) -> Result<OdeRun<N>, SolveError> {
    rosenbrock::<N, 3, Ros3, M, L, S>(model, load, t_end, cfg, sink)
}

/// Stage `st` of a Rosenbrock attempt of step `hh` from `(t, y)` to `t1`, given the stages
/// before it in `k` and the inverse `inv` of the iteration matrix `I/(hγ) − J`: evaluates F
/// where the tableau asks (into `fs`, which holds F(y) before the first) and solves for `k[st]`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn rosenbrock_stage<const N: usize, const ST: usize, R: Method<ST>, M: OdeModel<N>, L: Load>(
    st: usize,
    (model, load): (&M, &L),
    (t, y, t1, hh): (f64, &[f64; N], f64, f64),
    inv: &Inverse<N>,
    dfdt: &[f64; N],
    fs: &mut [f64; N],
    k: &mut [[f64; N]; ST],
    work: &mut Work,
) {
    let tab = &R::TAB;
    if st > 0 && tab.new_f[st] {
        let mut ys = *y;
        for (j, kj) in k.iter().enumerate().take(st) {
            let a = tab.a[st][j];
            if a != 0.0 {
                for i in 0..N {
                    ys[i] += a * kj[i];
                }
            }
        }
        let ts = if tab.alpha[st] == 1.0 { t1 } else { t + tab.alpha[st] * hh };
        work.rhs_evals += 1;
        *fs = model.rhs(&ys, load.force(ts));
    }
    let inv_h = 1.0 / hh;
    let mut b = *fs;
    for (j, kj) in k.iter().enumerate().take(st) {
        let c = tab.c[st][j] * inv_h;
        if c != 0.0 {
            for i in 0..N {
                b[i] += c * kj[i];
            }
        }
    }
    let gh = tab.gamma_i[st] * hh;
    if gh != 0.0 {
        for i in 0..N {
            b[i] += gh * dfdt[i];
        }
    }
    k[st] = inv.apply(&b);
}

/// The end state and error estimate of a Rosenbrock attempt from `y` with stages `k`.
#[inline(always)]
fn rosenbrock_combine<const N: usize, const ST: usize, R: Method<ST>>(
    y: &[f64; N],
    k: &[[f64; N]; ST],
) -> ([f64; N], [f64; N]) {
    let tab = &R::TAB;
    let mut y1 = *y;
    let mut err = [0.0; N];
    for (s, ks) in k.iter().enumerate() {
        for i in 0..N {
            y1[i] += tab.m[s] * ks[i];
            err[i] += tab.e[s] * ks[i];
        }
    }
    (y1, err)
}

/// `J` and `∂F/∂t = ∂F/∂f · f'(t)` at the start of a Rosenbrock step.
#[inline(always)]
fn linearise<const N: usize, M: OdeModel<N>, L: Load>(
    model: &M,
    load: &L,
    t: f64,
    y: &[f64; N],
    p0: f64,
) -> ([[f64; N]; N], [f64; N]) {
    let jac = model.jacobian(y, p0);
    let sens = model.force_sensitivity(y);
    let rate = load.rate(t);
    let mut dfdt = [0.0; N];
    for i in 0..N {
        dfdt[i] = sens[i] * rate;
    }
    (jac, dfdt)
}

/// Invert `I/(hγ) − J`.
#[inline(always)]
fn iteration_matrix<const N: usize>(jac: &[[f64; N]; N], hh: f64, gamma: f64) -> Option<Inverse<N>> {
    let mut g = [[0.0; N]; N];
    let d = 1.0 / (hh * gamma);
    for i in 0..N {
        for j in 0..N {
            g[i][j] = -jac[i][j];
        }
        g[i][i] += d;
    }
    Inverse::of(g)
}

/// Bookkeeping of an accepted step shared by the Rosenbrock and switching drivers: energy,
/// interior extremum, running scales, sink; samples from `dense` (a Dormand–Prince step's) or
/// the cubic Hermite interpolant.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn finish_step<const N: usize, M: OdeModel<N>, L: Load, S: Sink>(
    model: &M,
    load: &L,
    (t, y, fy0, p0): (f64, &[f64; N], &[f64; N], f64),
    (t1, y1, fy1): (f64, &[f64; N], &[f64; N]),
    (pw1, ob1): (Powers, Observation),
    dense: Option<&DenseStep<N>>,
    e: &mut EnergySum,
    sink: &mut S,
) {
    let d0 = e.damper;
    e.add(model, t1 - t, (y, fy0, p0), (y1, fy1, pw1), load.force(0.5 * (t + t1)));
    if let Some((te, ue)) = hermite_extremum(t, y[0], y[1], t1, y1[0], y1[1]) {
        sink.extremum(te, ue);
    }
    let h = t1 - t;
    match dense {
        Some(d) => samples(model, sink, (t, t1), (d0, e.damper), |ts| d.at(ts)),
        None => {
            samples(model, sink, (t, t1), (d0, e.damper), |ts| hermite(*y, *fy0, *y1, *fy1, h, (ts - t) / h))
        }
    }
    sink.record(&with_dissipation(ob1, e));
}

fn rosenbrock<const N: usize, const ST: usize, R: Method<ST>, M: OdeModel<N>, L: Load, S: Sink>(
    model: &M,
    load: &L,
    t_end: f64,
    cfg: AdaptiveConfig,
    sink: &mut S,
) -> Result<OdeRun<N>, SolveError> {
    let [run] = rosenbrock_lanes::<N, ST, 1, R, M, L, S>([model], [load], [t_end], cfg, [sink]);
    run
}

/// One lane of [`rosenbrock_lanes`]: an independent run's state between attempts.
struct Lane<const N: usize> {
    t: f64,
    y: [f64; N],
    p0: f64,
    fy0: [f64; N],
    h: f64,
    ctl: Controller<N>,
    work: Work,
    e: EnergySum,
    /// `J` and `∂F/∂t` at (t, y), kept over rejected attempts
    lin: Option<([[f64; N]; N], [f64; N])>,
    result: Option<Result<OdeRun<N>, SolveError>>,
}

/// What one lane attempts this round.
struct LaneAttempt<const N: usize> {
    hh: f64,
    t1: f64,
    inv: Inverse<N>,
}

/// `L` independent runs of the same Rosenbrock method (each with its own model, load, sink,
/// steps and rejections), advanced together one attempt a round and, inside an attempt, one
/// stage at a time across the lanes. Every run is exactly what [`rosenbrock`] computes for it
/// (the same operations in the same order); interleaving only lets the processor overlap the
/// lanes' dependency chains: a stage needs the previous stage's solution, so one run alone
/// leaves most of the core idle.
#[allow(clippy::too_many_lines)]
fn rosenbrock_lanes<
    const N: usize,
    const ST: usize,
    const LN: usize,
    R: Method<ST>,
    M: OdeModel<N>,
    L: Load,
    S: Sink,
>(
    models: [&M; LN],
    loads: [&L; LN],
    t_end: [f64; LN],
    cfg: AdaptiveConfig,
    sinks: [&mut S; LN],
) -> [Result<OdeRun<N>, SolveError>; LN] {
    let tab = &R::TAB;
    let mut sinks = sinks;
    if let Err(e) = cfg.validate() {
        return std::array::from_fn(|_| Err(e.clone()));
    }
    let mut lanes: [Lane<N>; LN] = std::array::from_fn(|l| {
        let (model, load) = (models[l], loads[l]);
        let y = model.at_rest();
        let e = EnergySum::default();
        sinks[l].record(&observe(model, 0.0, &y, &e));
        let p0 = load.force(0.0);
        let fy0 = model.rhs(&y, p0);
        Lane {
            t: 0.0,
            y,
            p0,
            fy0,
            h: initial_step(t_end[l], cfg.h_max),
            ctl: Controller::new(model, cfg, tab.error_order),
            work: Work { rhs_evals: 1, ..Work::default() },
            e,
            lin: None,
            result: None,
        }
    });
    loop {
        // plan this round's attempts
        let mut plan: [Option<LaneAttempt<N>>; LN] = std::array::from_fn(|_| None);
        let mut running = false;
        for l in 0..LN {
            let (model, load, lane) = (models[l], loads[l], &mut lanes[l]);
            if lane.result.is_some() {
                continue;
            }
            if lane.t >= t_end[l] || sinks[l].done() {
                let y = lane.y;
                lane.result = Some(Ok(OdeRun {
                    t: lane.t,
                    state: y,
                    energy: lane.e.account(model, &y),
                    work: lane.work,
                }));
                continue;
            }
            running = true;
            if lane.work.steps + lane.work.rejected >= cfg.max_steps {
                let w = lane.work;
                lane.result =
                    Some(Err(SolveError::TooManySteps { t: lane.t, steps: w.steps, limit: cfg.max_steps }));
                continue;
            }
            let (jac, _) = *lane.lin.get_or_insert_with(|| {
                lane.work.jacobian_evals += 1;
                linearise(model, load, lane.t, &lane.y, lane.p0)
            });
            let stop = load.next_breakpoint(lane.t).min(t_end[l]);
            let (hh, lands) = lane.ctl.clip(lane.t, lane.h, stop);
            if hh <= 1e-14 * lane.t.abs().max(1.0) {
                lane.result = Some(Err(SolveError::StepUnderflow { t: lane.t, h: hh }));
                continue;
            }
            lane.work.lu_decompositions += 1;
            match iteration_matrix(&jac, hh, tab.gamma) {
                Some(inv) => {
                    plan[l] = Some(LaneAttempt { hh, t1: if lands { stop } else { lane.t + hh }, inv })
                }
                None => {
                    lane.work.rejected += 1;
                    lane.h *= 0.5;
                }
            }
        }
        if !running {
            break;
        }
        // the attempts, stage by stage across the lanes
        let mut k = [[[0.0; N]; ST]; LN];
        let mut fs: [[f64; N]; LN] = std::array::from_fn(|l| lanes[l].fy0);
        let dfdt: [[f64; N]; LN] = std::array::from_fn(|l| lanes[l].lin.as_ref().map_or([0.0; N], |x| x.1));
        for st in 0..ST {
            for l in 0..LN {
                let (Some(a), lane) = (&plan[l], &mut lanes[l]) else { continue };
                rosenbrock_stage::<N, ST, R, M, L>(
                    st,
                    (models[l], loads[l]),
                    (lane.t, &lane.y, a.t1, a.hh),
                    &a.inv,
                    &dfdt[l],
                    &mut fs[l],
                    &mut k[l],
                    &mut lane.work,
                );
            }
        }
        // accept or reject each
        for l in 0..LN {
            let Some(a) = &plan[l] else { continue };
            let (model, load) = (models[l], loads[l]);
            let lane = &mut lanes[l];
            let (y1, err) = rosenbrock_combine::<N, ST, R>(&lane.y, &k[l]);
            let en = if y1.iter().all(|x| x.is_finite()) {
                lane.ctl.norm(&lane.y, &y1, &err)
            } else {
                f64::INFINITY
            };
            lane.h = lane.ctl.propose(a.hh, en);
            if en <= 1.0 {
                let (t, t1) = (lane.t, a.t1);
                let p1 = load.force(t1);
                let (fy1, pw1, ob1) = model.at_step_end(t1, &y1, p1);
                lane.work.rhs_evals += 1;
                let sink = &mut *sinks[l];
                finish_step(
                    model,
                    load,
                    (t, &lane.y, &lane.fy0, lane.p0),
                    (t1, &y1, &fy1),
                    (pw1, ob1),
                    None,
                    &mut lane.e,
                    sink,
                );
                lane.ctl.accept(&y1);
                lane.work.steps += 1;
                (lane.t, lane.y, lane.p0, lane.fy0) = (t1, y1, p1, fy1);
                offer_jump(
                    model,
                    sink,
                    lane.t,
                    &mut lane.y,
                    lane.p0,
                    &mut lane.fy0,
                    &mut lane.e,
                    &mut lane.work,
                );
                lane.lin = None;
            } else {
                lane.work.rejected += 1;
            }
        }
    }
    lanes.map(|lane| {
        lane.result.unwrap_or(Err(SolveError::Diverged { t: lane.t, what: "lane never finished" }))
    })
}

/// Adaptive RODAS4 for `LN` independent runs at once (see [`rosenbrock_lanes`]): each result is
/// exactly what [`rodas4`] returns for that run alone.
pub fn rodas4_lanes<const N: usize, const LN: usize, M: OdeModel<N>, L: Load, S: Sink>(
    models: [&M; LN],
    loads: [&L; LN],
    t_end: [f64; LN],
    cfg: AdaptiveConfig,
    sinks: [&mut S; LN],
) -> [Result<OdeRun<N>, SolveError>; LN] {
    rosenbrock_lanes::<N, 6, LN, Rodas4, M, L, S>(models, loads, t_end, cfg, sinks)
}

/// Spectral radius of `J`, estimated by power iteration on `B = D⁻¹ J D` (D: the running
/// scales of the state, which balance the units; eigenvalues do not change under the
/// scaling): the growth of ‖B^k x‖ from k = 2 to 6, x = (1, …, 1). A complex dominant pair
/// makes the growth wobble, so this is an estimate within a small factor, which is all the
/// switch needs. `B^k x = D⁻¹ J^k (D x)`, so the iterates are `J^k` applied to the scales,
/// unnormalised (six products cannot overflow for any rate a step could resolve; a
/// non-finite or zero result is reported as such): no division or square root inside the
/// loop, which made up most of the cost (14 % of a frequency-response run, measured).
fn spectral_radius<const N: usize>(jac: &[[f64; N]; N], scale: &[f64; N]) -> f64 {
    let mut w = *scale;
    let mut w2 = [0.0; N];
    for k in 1..=6 {
        let mut z = [0.0; N];
        for i in 0..N {
            for j in 0..N {
                z[i] += jac[i][j] * w[j];
            }
        }
        w = z;
        if k == 2 {
            w2 = w;
        }
    }
    let norm2 = |v: &[f64; N]| (0..N).map(|i| (v[i] / scale[i]) * (v[i] / scale[i])).sum::<f64>();
    let (n2, n6) = (norm2(&w2), norm2(&w));
    if !(n6.is_finite() && n2.is_finite()) {
        return f64::INFINITY;
    }
    if n2 == 0.0 || n6 == 0.0 {
        return 0.0;
    }
    // (‖B⁶x‖² / ‖B²x‖²)^(1/8)
    (n6 / n2).sqrt().sqrt().sqrt()
}

/// Adaptive with automatic stiffness switching, as LSODA does between Adams and BDF:
/// Dormand–Prince 5(4) steps while the problem is not stiff, RODAS4 steps while it is.
///
/// Non-stiff → stiff as soon as Hairer's estimate of h·|λ| from the DOPRI5 stages exceeds 3.25
/// on an attempt (his code waits for 15 such steps; switching at once costs a few RODAS4 steps
/// where DOPRI5 would have done, never accuracy). Stiff → non-stiff when the spectral radius of
/// the Jacobian (at the start of the step just taken) times the step RODAS4 proposes is below
/// 1.5, on three consecutive steps. Both methods control the same error to the same `rtol`, so the switch moves cost,
/// not accuracy. Interior extrema of u are located on the cubic Hermite interpolant.
///
/// Made for the regularised damper models, stiff only while the slider slips (and, for short
/// periods, when its creep relaxes faster than the step): the harmonic studies spend most
/// cycles in smooth non-stiff motion, where DOPRI5 takes a fifth of RODAS4's steps.
pub fn auto_switching<const N: usize, M: OdeModel<N>, L: Load, S: Sink>(
    model: &M,
    load: &L,
    t_end: f64,
    cfg: AdaptiveConfig,
    sink: &mut S,
) -> Result<OdeRun<N>, SolveError> {
    const TO_STIFF: f64 = 3.25;
    const TO_NONSTIFF: f64 = 1.5;
    const CALM_STEPS: u32 = 3;
    cfg.validate()?;
    let mut ctl_dp = Controller::new(model, cfg, 5.0);
    let mut ctl_ro = Controller::new(model, cfg, RODAS4.error_order);
    let mut stiff = false;
    let mut calm = 0;
    let mut y = model.at_rest();
    let mut t = 0.0;
    let mut work = Work::default();
    let mut e = EnergySum::default();
    sink.record(&observe(model, t, &y, &e));
    let mut p0 = load.force(t);
    let mut fy0 = model.rhs(&y, p0);
    work.rhs_evals += 1;
    let mut h = initial_step(t_end, cfg.h_max);
    while t < t_end && !sink.done() {
        if work.steps + work.rejected >= cfg.max_steps {
            return Err(SolveError::TooManySteps { t, steps: work.steps, limit: cfg.max_steps });
        }
        let stop = load.next_breakpoint(t).min(t_end);
        let jac_dfdt = if stiff {
            work.jacobian_evals += 1;
            Some(linearise(model, load, t, &y, p0))
        } else {
            None
        };
        // retry loop (with this Jacobian when stiff)
        loop {
            let ctl = if stiff { &mut ctl_ro } else { &mut ctl_dp };
            let (hh, lands) = ctl.clip(t, h, stop);
            if hh <= 1e-14 * t.abs().max(1.0) {
                return Err(SolveError::StepUnderflow { t, h: hh });
            }
            let t1 = if lands { stop } else { t + hh };
            let mut dense = None;
            let (y1, fy1, end, en) = if let Some((jac, dfdt)) = &jac_dfdt {
                work.lu_decompositions += 1;
                let Some(lu) = iteration_matrix(jac, hh, RODAS4.gamma) else {
                    work.rejected += 1;
                    h *= 0.5;
                    continue;
                };
                let (mut k, mut fs) = ([[0.0; N]; 6], fy0);
                for st in 0..6 {
                    rosenbrock_stage::<N, 6, Rodas4, M, L>(
                        st,
                        (model, load),
                        (t, &y, t1, hh),
                        &lu,
                        dfdt,
                        &mut fs,
                        &mut k,
                        &mut work,
                    );
                }
                let (y1, err) = rosenbrock_combine::<N, 6, Rodas4>(&y, &k);
                let en =
                    if y1.iter().all(|x| x.is_finite()) { ctl.norm(&y, &y1, &err) } else { f64::INFINITY };
                let (fy1, end) = if en <= 1.0 {
                    work.rhs_evals += 1;
                    let p1 = load.force(t1);
                    let (fy1, pw1, ob1) = model.at_step_end(t1, &y1, p1);
                    (fy1, Some((pw1, ob1, p1)))
                } else {
                    (fy0, None)
                };
                (y1, fy1, end, en)
            } else {
                let a = dopri5_attempt(model, load, (t, &y, &fy0), hh, t1);
                work.rhs_evals += 6;
                let en = if a.y1.iter().all(|x| x.is_finite()) {
                    ctl.norm(&y, &a.y1, &a.err)
                } else {
                    f64::INFINITY
                };
                if en <= 1.0 && sink.next_sample() <= t1 {
                    dense = Some(a.dense(t, hh, &y, &fy0));
                }
                if a.h_lambda(hh) > TO_STIFF {
                    // limited by stability: the next attempt is a Rosenbrock one
                    stiff = true;
                    calm = 0;
                }
                (a.y1, a.k7, Some((a.end.0, a.end.1, a.p1)), en)
            };
            h = ctl.propose(hh, en);
            if !h.is_finite() {
                return Err(SolveError::Diverged { t, what: "step size" });
            }
            if let (true, Some((pw1, ob1, p1))) = (en <= 1.0, end) {
                finish_step(
                    model,
                    load,
                    (t, &y, &fy0, p0),
                    (t1, &y1, &fy1),
                    (pw1, ob1),
                    dense.as_ref(),
                    &mut e,
                    sink,
                );
                ctl_dp.accept(&y1);
                ctl_ro.accept(&y1);
                work.steps += 1;
                if let Some((jac, _)) = &jac_dfdt {
                    // would DOPRI5 be stable at the step RODAS4 wants next?
                    let rho = spectral_radius(jac, &ctl_ro.reference);
                    calm = if h * rho < TO_NONSTIFF { calm + 1 } else { 0 };
                    if calm >= CALM_STEPS {
                        stiff = false;
                        calm = 0;
                    }
                }
                (t, y, p0, fy0) = (t1, y1, p1, fy1);
                offer_jump(model, sink, t, &mut y, p0, &mut fy0, &mut e, &mut work);
                break;
            }
            work.rejected += 1;
            if work.steps + work.rejected >= cfg.max_steps {
                return Err(SolveError::TooManySteps { t, steps: work.steps, limit: cfg.max_steps });
            }
            if stiff && jac_dfdt.is_none() {
                // switched on a rejected DOPRI5 attempt: linearise before the retry
                break;
            }
        }
    }
    Ok(OdeRun { t, state: y, energy: e.account(model, &y), work })
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_approximate_cube_root_is_good_to_a_tenth_of_a_percent() {
        let mut worst: f64 = 0.0;
        let mut x = 1e-12;
        while x < 1e12 {
            worst = worst.max((super::cbrt_approx(x) / x.cbrt() - 1.0).abs());
            x *= 1.0173;
        }
        assert!(worst < 1.1e-3, "worst relative error {worst:e}");
    }

    #[test]
    fn the_spectral_radius_estimate_is_within_a_small_factor() {
        // a damped oscillator (a complex pair of modulus ω) in the units of a quasi-static
        // response (velocity scale λ·u, not ω·u), and a stiff 3×3 with eigenvalues −5e4, −1 ± 3i
        for (omega, lambda) in [(200.0, 10.0), (3.0, 10.0), (1e4, 1.0)] {
            let jac = [[0.0, 1.0], [-omega * omega, -0.1 * omega]];
            let rho = super::spectral_radius(&jac, &[1e-3, lambda * 1e-3]);
            assert!((rho / omega - 1.0).abs() < 0.5, "omega {omega}: {rho}");
        }
        // block-diagonal [[−1, 3], [−3, −1]] ⊕ [−5e4], mixed by a rotation of the axes
        let (c, s) = (0.6, 0.8);
        let jac = [
            [-1.0, 3.0 * c, 3.0 * s],
            [-3.0 * c, -(c * c) - 5e4 * s * s, (-1.0 + 5e4) * c * s],
            [-3.0 * s, (-1.0 + 5e4) * c * s, -(s * s) - 5e4 * c * c],
        ];
        let rho = super::spectral_radius(&jac, &[1.0, 2.0, 0.5]);
        assert!((rho / 5e4 - 1.0).abs() < 0.2, "{rho}");
        assert_eq!(super::spectral_radius(&[[0.0; 2]; 2], &[1.0, 1.0]), 0.0);
    }

    #[test]
    fn the_approximate_inverse_fourth_root_is_good_to_a_third_of_a_percent() {
        let mut worst: f64 = 0.0;
        let mut x = 1e-10;
        while x < 1e10 {
            worst = worst.max((super::inverse_fourth_root_approx(x) * x.sqrt().sqrt() - 1.0).abs());
            x *= 1.0173;
        }
        assert!(worst < 3.1e-3, "worst relative error {worst:e}");
    }

    #[test]
    fn the_approximate_fifth_root_is_good_to_half_a_percent() {
        let mut worst: f64 = 0.0;
        let mut x = 1e-12;
        while x < 1e12 {
            worst = worst.max((super::fifth_root_approx(x) / x.powf(0.2) - 1.0).abs());
            x *= 1.0173;
        }
        assert!(worst < 3.5e-3, "worst relative error {worst:e}");
    }
}
