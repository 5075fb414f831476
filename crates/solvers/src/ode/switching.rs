//! Stiffness switching between Dormand–Prince 5(4) and RODAS4, as LSODA switches between Adams
//! and BDF, for the regularised sliders: stiff only while slipping.

use super::control::{AdaptiveConfig, Controller, initial_step};
use super::dopri5::{DenseStep, dopri5_attempt};
use super::energy::EnergySum;
use super::rosenbrock::{RODAS4, Rodas4, iteration_matrix, linearise, rosenbrock_combine, rosenbrock_stage};
use super::{OdeRun, finish_step, observe, offer_jump, report_energy};
use crate::sink::Sink;
use crate::{SolveError, Work};
use models::ode::{OdeModel, Powers};
use models::{Load, Observation};

/// Spectral radius of `J`, estimated by power iteration on `B = D⁻¹ J D` (D: the running
/// scales of the state, which balance the units; eigenvalues do not change under the
/// scaling): the growth of ‖B^k x‖ from k = 2 to 6, x = (1, …, 1). A complex dominant pair
/// makes the growth wobble, so this is an estimate within a small factor, which is all the
/// switch needs. `B^k x = D⁻¹ J^k (D x)`, so the iterates are `J^k` applied to the scales,
/// unnormalised (six products cannot overflow for any rate a step could resolve; a
/// non-finite or zero result is reported as such): no division or square root inside the
/// loop.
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

/// Which method the next attempt uses, and how many RODAS4 steps in a row DOPRI5 would have
/// been stable at.
#[derive(Clone, Copy, Debug, Default)]
struct Mode {
    stiff: bool,
    calm: u32,
}

impl Mode {
    /// Hairer's h·|λ| above which a DOPRI5 step is limited by stability.
    const TO_STIFF: f64 = 3.25;
    /// h·ρ(J) below which DOPRI5 would be stable at the step RODAS4 proposes ...
    const TO_NONSTIFF: f64 = 1.5;
    /// ... on this many consecutive steps.
    const CALM_STEPS: u32 = 3;

    /// After a DOPRI5 attempt (accepted or not): limited by stability, the next is RODAS4.
    #[inline(always)]
    fn after_dopri5_attempt(&mut self, h_lambda: f64) {
        if h_lambda > Self::TO_STIFF {
            *self = Mode { stiff: true, calm: 0 };
        }
    }

    /// After an accepted RODAS4 step, with h·ρ(J) for the step it proposes next.
    #[inline(always)]
    fn after_rodas4_step(&mut self, h_rho: f64) {
        self.calm = if h_rho < Self::TO_NONSTIFF { self.calm + 1 } else { 0 };
        if self.calm >= Self::CALM_STEPS {
            *self = Mode { stiff: false, calm: 0 };
        }
    }
}

/// An attempted step of either method: the end state and its derivative, what an accepted step
/// books (`end`: powers, observation and force at t1; `None` if rejected), the error norm, and
/// the Dormand–Prince dense output where an accepted step has samples to give.
struct Tried<const N: usize> {
    y1: [f64; N],
    fy1: [f64; N],
    end: Option<(Powers, Observation, f64)>,
    en: f64,
    dense: Option<DenseStep<N>>,
}

/// A RODAS4 attempt with the Jacobian and ∂F/∂t at the step's start (`None`: the iteration
/// matrix is singular).
#[inline(always)]
fn rodas4_attempt<const N: usize, M: OdeModel<N>, L: Load>(
    model: &M,
    load: &L,
    (t, y, fy0): (f64, &[f64; N], &[f64; N]),
    (hh, t1): (f64, f64),
    (jac, dfdt): (&[[f64; N]; N], &[f64; N]),
    ctl: &Controller<N>,
    work: &mut Work,
) -> Option<Tried<N>> {
    work.lu_decompositions += 1;
    let lu = iteration_matrix(jac, hh, RODAS4.gamma)?;
    let (mut k, mut fs) = ([[0.0; N]; 6], *fy0);
    for st in 0..6 {
        rosenbrock_stage::<N, 6, Rodas4, M, L>(
            st,
            (model, load),
            (t, y, t1, hh),
            &lu,
            dfdt,
            &mut fs,
            &mut k,
            work,
        );
    }
    let (y1, err) = rosenbrock_combine::<N, 6, Rodas4>(y, &k);
    let en = if y1.iter().all(|x| x.is_finite()) { ctl.norm(y, &y1, &err) } else { f64::INFINITY };
    if en > 1.0 {
        return Some(Tried { y1, fy1: *fy0, end: None, en, dense: None });
    }
    work.rhs_evals += 1;
    let p1 = load.force(t1);
    let (fy1, pw1, ob1) = model.at_step_end(t1, &y1, p1);
    Some(Tried { y1, fy1, end: Some((pw1, ob1, p1)), en, dense: None })
}

/// A Dormand–Prince attempt (the dense output only if accepted with a sample before `t1`,
/// `next_sample`), and Hairer's stiffness estimate h·|λ| from its stages.
#[inline(always)]
fn dopri5_try<const N: usize, M: OdeModel<N>, L: Load>(
    model: &M,
    load: &L,
    (t, y, fy0): (f64, &[f64; N], &[f64; N]),
    (hh, t1): (f64, f64),
    ctl: &Controller<N>,
    next_sample: f64,
    work: &mut Work,
) -> (Tried<N>, f64) {
    let a = dopri5_attempt(model, load, (t, y, fy0), hh, t1);
    work.rhs_evals += 6;
    let en = if a.y1.iter().all(|x| x.is_finite()) { ctl.norm(y, &a.y1, &a.err) } else { f64::INFINITY };
    let dense = (en <= 1.0 && next_sample <= t1).then(|| a.dense(t, hh, y, fy0));
    let end = (en <= 1.0).then_some((a.end.0, a.end.1, a.p1));
    (Tried { y1: a.y1, fy1: a.k7, end, en, dense }, a.h_lambda(hh))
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
/// cycles in smooth non-stiff motion, where a DOPRI5 step (no Jacobian, no solve) is the
/// cheaper one.
pub fn auto_switching<const N: usize, M: OdeModel<N>, L: Load, S: Sink>(
    model: &M,
    load: &L,
    t_end: f64,
    cfg: AdaptiveConfig,
    sink: &mut S,
) -> Result<OdeRun<N>, SolveError> {
    cfg.validate()?;
    let mut ctl_dp = Controller::new(model, cfg, 5.0);
    let mut ctl_ro = Controller::new(model, cfg, RODAS4.error_order);
    let mut mode = Mode::default();
    let mut y = model.at_rest();
    let mut t = 0.0;
    let mut work = Work::default();
    let mut e = EnergySum::default();
    sink.record(&observe(model, t, &y, &e));
    report_energy(model, sink, t, &y, &e);
    let mut p0 = load.force(t);
    let mut fy0 = model.rhs(&y, p0);
    work.rhs_evals += 1;
    let mut h = initial_step(t_end, cfg.h_max);
    while t < t_end && !sink.done() {
        if work.steps + work.rejected >= cfg.max_steps {
            return Err(SolveError::TooManySteps { t, steps: work.steps, limit: cfg.max_steps });
        }
        let stop = load.next_breakpoint(t).min(t_end);
        let jac_dfdt = if mode.stiff {
            work.jacobian_evals += 1;
            Some(linearise(model, load, t, &y, p0))
        } else {
            None
        };
        // retry loop (with this Jacobian when stiff)
        loop {
            let ctl = if mode.stiff { &mut ctl_ro } else { &mut ctl_dp };
            let (hh, lands) = ctl.clip(t, h, stop);
            if hh <= 1e-14 * t.abs().max(1.0) {
                return Err(SolveError::StepUnderflow { t, h: hh });
            }
            let t1 = if lands { stop } else { t + hh };
            let Tried { y1, fy1, end, en, dense } = if let Some((jac, dfdt)) = &jac_dfdt {
                let Some(tried) =
                    rodas4_attempt(model, load, (t, &y, &fy0), (hh, t1), (jac, dfdt), ctl, &mut work)
                else {
                    work.rejected += 1;
                    h *= 0.5;
                    continue;
                };
                tried
            } else {
                let (tried, h_lambda) =
                    dopri5_try(model, load, (t, &y, &fy0), (hh, t1), ctl, sink.next_sample(), &mut work);
                mode.after_dopri5_attempt(h_lambda);
                tried
            };
            h = ctl.propose(hh, en);
            if !h.is_finite() {
                return Err(SolveError::Diverged { t, what: "step size" });
            }
            if let Some((pw1, ob1, p1)) = end {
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
                    mode.after_rodas4_step(h * spectral_radius(jac, &ctl_ro.reference));
                }
                (t, y, p0, fy0) = (t1, y1, p1, fy1);
                offer_jump(model, sink, t, &mut y, p0, &mut fy0, &mut e, &mut work);
                break;
            }
            work.rejected += 1;
            if work.steps + work.rejected >= cfg.max_steps {
                return Err(SolveError::TooManySteps { t, steps: work.steps, limit: cfg.max_steps });
            }
            if mode.stiff && jac_dfdt.is_none() {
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
}
