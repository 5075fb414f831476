//! Runge–Kutta-type integrators for the [`OdeModel`] forms, one file per method family:
//! fixed-step RK4 (the paper's, [`rk4`]), adaptive Dormand–Prince 5(4) with dense output
//! ([`dopri5`]), the L-stable Rosenbrock methods ROS3, RODAS3 and RODAS4 with the model's
//! analytic Jacobian ([`rosenbrock`], one driver for the three tableaus), and stiffness switching
//! between Dormand–Prince and RODAS4 ([`switching`]); step-size control in [`control`], the energy
//! quadrature in [`energy`].
//!
//! Every method pushes each accepted step into the sink, the interior extremum of u inside a step
//! (velocity zero), and the motion at the instants the sink asks for ([`Sink::next_sample`]),
//! from its interpolant: cubic Hermite for RK4 and the Rosenbrock methods, the 4th-order dense
//! output for Dormand–Prince. The energy account is integrated beside the state, not in it (see
//! [`energy`]), so the Rosenbrock solves stay the size of the mechanics.

mod control;
mod dopri5;
mod energy;
mod rk4;
mod rosenbrock;
mod switching;

pub use control::AdaptiveConfig;
pub use dopri5::dopri5;
pub use rk4::rk4;
pub use rosenbrock::{Rodas3, Rodas4, Ros3, RosenbrockMethod, Tableau, rosenbrock, rosenbrock_lanes};
pub use switching::auto_switching;

use crate::sink::{Sink, hermite, hermite_extremum};
use crate::{SolveError, Work};
use dopri5::DenseStep;
use energy::EnergySum;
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

#[inline]
fn observe<const N: usize, M: OdeModel<N>>(model: &M, t: f64, y: &[f64; N], e: &EnergySum) -> Observation {
    with_dissipation(model.observe(t, y), e)
}

/// Pass the energy account to a sink that keeps it ([`Sink::wants_energy`]).
#[inline(always)]
fn report_energy<const N: usize, M: OdeModel<N>, S: Sink>(
    model: &M,
    sink: &mut S,
    t: f64,
    y: &[f64; N],
    e: &EnergySum,
) {
    if sink.wants_energy() {
        sink.energy(t, &e.account(model, y));
    }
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
    report_energy(model, sink, t1, y1, e);
}
