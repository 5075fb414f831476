//! Event location and phase switching of the exact integrators' driver: where a step must be
//! cut so that u̇ changes sign at most once in it, the yield of an elastic phase, the end of a
//! slip, a Coulomb breakaway, and the phase that follows an event. Each event is a root of a
//! closed-form function of the phase's motion, located to round-off; every evaluation is
//! counted in the driver's work.

use super::{Driver, Phase};
use crate::phase::{Forcing, Trajectory};
use crate::roots::{find_root, find_root_newton};
use crate::sink::Sink;
use std::cell::Cell;

/// `f()`, counted in `evals`: the exact integrators count the closed-form evaluations they make.
#[inline(always)]
fn counted<T>(evals: &Cell<u64>, f: impl FnOnce() -> T) -> T {
    evals.set(evals.get() + 1);
    f()
}

/// Where the chord through (a, fa) and (b, fb) crosses zero: the first guess of a root.
fn secant(a: f64, b: f64, fa: f64, fb: f64) -> f64 {
    a - fa * (b - a) / (fb - fa)
}

/// Find a point in (t, t + tau) where `g` has the sign `want` (> 0 if true), when g(t) ≈ 0:
/// halve towards t. `None` if there is none down to 2⁻⁴⁰ tau.
fn leave_zero(g: &impl Fn(f64) -> f64, t: f64, tau: f64, want_positive: bool) -> Option<f64> {
    let mut s = tau;
    for _ in 0..40 {
        s *= 0.5;
        let val = g(t + s);
        if (val > 0.0) == want_positive && val != 0.0 {
            return Some(t + s);
        }
    }
    None
}

impl Driver<'_> {
    /// Where to end the step [t, tb] early so that u̇ changes sign at most once in it, if that
    /// is needed: at the point where u̇ has the sign opposite to its sign at both ends (it then
    /// changed sign twice inside: a rough record can turn the motion around and back within a
    /// step, and the end values hide the slip end or the pair of extrema; measured, a slip end
    /// missed at a grid step of a tenth of the period). Exact for ramp loads on steps shorter
    /// than half the damped period (longer ones are cut to that first): u̇ is a constant plus a
    /// damped sinusoid, so ü has at most one zero there, and u̇ dips only if ü changes sign;
    /// the cubic Hermite estimate of u̇'s extremum, off by at most h⁴/384 · max|d⁴u̇/dt⁴|, rules
    /// the dip out cheaply on most such steps; otherwise the extremum is located (ü = 0).
    #[inline]
    pub(super) fn velocity_dip(
        &mut self,
        tr: &Trajectory<'_>,
        tb: f64,
        (p0, p1): (f64, f64),
        (u1, v1): (f64, f64),
    ) -> Option<f64> {
        let (t0, v0) = (self.t, self.v);
        let (osc, f0) = (tr.osc, tr.f0);
        if tb - t0 > 0.9 * osc.half_period() {
            return Some(t0 + 0.5 * osc.half_period());
        }
        if self.phase == Phase::Stick || v1 == 0.0 {
            return None;
        }
        let (a0, a1) = (osc.accel(p0, f0, self.u, v0), osc.accel(p1, f0, u1, v1));
        // the sign u̇ has just after t0; from rest, in an elastic phase (after a slip end), that
        // of ü (a slip from rest, coulomb's breakaway, is the slip-end search's to handle)
        let s0 = match self.phase {
            _ if v0 != 0.0 => v0.signum(),
            Phase::Elastic if a0 != 0.0 => a0.signum(),
            _ => return None,
        };
        if s0 * v1 < 0.0 {
            if v0 != 0.0 {
                // one sign change, seen by the end values: the event searches handle it
                return None;
            }
            // from rest, ending the other way: the turn inside is invisible to the searches
            // (they compare the ends); end the step where u̇ has left zero the first way
            let evals = Cell::new(0);
            let found = leave_zero(&|t| counted(&evals, || tr.at(t).1 * s0), t0, tb - t0, true);
            self.work.rhs_evals += evals.get();
            return found;
        }
        let (tm, vm) = crate::sink::hermite_extremum(t0, v0, a0, tb, v1, a1)?;
        let h = tb - t0;
        let h2 = h * h;
        let bound = h2 * h2 / 384.0 * osc.fourth_derivative_bounds(tr).1;
        if vm * s0 > bound {
            return None;
        }
        let evals = Cell::new(0);
        let ts = find_root_newton(|t| counted(&evals, || tr.accel_and_jerk(t)), (t0, tb), (a0, a1), tm);
        let vs = tr.at(ts).1;
        self.work.rhs_evals += evals.get() + 1;
        (vs * s0 <= 0.0 && ts > t0 && ts < tb).then_some(ts)
    }

    /// Elastic phase: the first time in (t, tb] where k_b (u − u_p) reaches ±f_s, if any;
    /// reports an interior displacement extremum to the sink when there is no yield.
    ///
    /// The event function is signed, `d k_b (u − u_p) − f_s` for the side d that is crossed:
    /// with |·| the start of an elastic phase that begins on the opposite side of the yield
    /// surface (f_d = −d f_s) would be a root too.
    pub(super) fn find_yield<S: Sink>(
        &mut self,
        tr: &Trajectory<'_>,
        tb: f64,
        u1: f64,
        v1: f64,
        sink: &mut S,
    ) -> Option<f64> {
        let (kb, up, f_s) = (self.kb, self.up, self.f_s);
        let mut end = None;
        let fd1 = kb * (u1 - up);
        // an extremum inside comes first: a long step can carry the motion past it and through
        // the whole elastic range to the other side, and the end value alone would put the
        // yield there
        if self.v * v1 < 0.0 {
            // the cubic Hermite estimate of the extremum is off by at most h⁴/384 · max|u⁗|:
            // when even that far out it is inside the yield surface and the sink does not need
            // it, skip locating it exactly
            let estimate = crate::sink::hermite_extremum(self.t, self.u, self.v, tb, u1, v1);
            let skip = estimate.is_some_and(|(_, ua)| {
                let h2 = (tb - self.t) * (tb - self.t);
                let off = h2 * h2 / 384.0 * tr.osc.fourth_derivative_bounds(tr).0;
                kb * ((ua - up).abs() + off) < f_s && !sink.needs_extremum(ua.signum() * (ua.abs() + off))
            });
            if !skip {
                let guess = estimate.map_or(f64::NAN, |(t, _)| t);
                let evals = Cell::new(0);
                let dv = |t: f64| {
                    counted(&evals, || {
                        let (_, v, a) = tr.state(t);
                        (v, a)
                    })
                };
                let te = find_root_newton(dv, (self.t, tb), (self.v, v1), guess);
                let ue = tr.at(te).0;
                self.work.rhs_evals += evals.get() + 1;
                let fde = kb * (ue - up);
                if fde.abs() > f_s {
                    end = Some((te, fde.signum()));
                } else {
                    sink.extremum(te, ue);
                }
            }
        }
        if end.is_none() && fd1.abs() > f_s {
            end = Some((tb, fd1.signum()));
        }
        let (t_hi, d) = end?;
        let evals = Cell::new(0);
        let g = |t: f64| counted(&evals, || d * kb * (tr.at(t).0 - up) - f_s);
        let g0 = d * kb * (self.u - up) - f_s;
        let t_lo = if g0 < 0.0 {
            self.t
        } else {
            // starting on this side of the yield surface (just after a slip end): find where
            // the motion is inside it
            match leave_zero(&g, self.t, t_hi - self.t, false) {
                Some(t) => t,
                None => {
                    self.work.rhs_evals += evals.get();
                    return Some(self.t);
                }
            }
        };
        let dg = |t: f64| {
            counted(&evals, || {
                let (u, v) = tr.at(t);
                (d * kb * (u - up) - f_s, d * kb * v)
            })
        };
        let (g_lo, g_hi) = (g(t_lo), g(t_hi));
        let root = find_root_newton(dg, (t_lo, t_hi), (g_lo, g_hi), secant(t_lo, t_hi, g_lo, g_hi));
        self.work.rhs_evals += evals.get();
        Some(root)
    }

    /// Slip phase in direction d: the first time in (t, tb] where d·u̇ reaches 0, if any.
    pub(super) fn find_slip_end(&mut self, tr: &Trajectory<'_>, tb: f64, d: f64, v1: f64) -> Option<f64> {
        if d * v1 >= 0.0 {
            return None;
        }
        let evals = Cell::new(0);
        let g = |t: f64| counted(&evals, || d * tr.at(t).1);
        let t_lo = if d * self.v > 0.0 {
            self.t
        } else {
            match leave_zero(&g, self.t, tb - self.t, true) {
                Some(t) => t,
                None => {
                    self.work.rhs_evals += evals.get();
                    return Some(self.t);
                }
            }
        };
        let dg = |t: f64| {
            counted(&evals, || {
                let (_, v, a) = tr.state(t);
                (d * v, d * a)
            })
        };
        let g_lo = g(t_lo);
        let root = find_root_newton(dg, (t_lo, tb), (g_lo, d * v1), secant(t_lo, tb, g_lo, d * v1));
        self.work.rhs_evals += evals.get();
        Some(root)
    }

    /// Decide the phase after an event at the current state; true if a slip started (a slip
    /// phase entered from another phase, or reversed).
    pub(super) fn switch(&mut self, forcing: Forcing) -> bool {
        let before = self.phase;
        let p = forcing.value(self.t);
        match self.phase {
            Phase::Elastic => {
                // yield: slip in the direction of the spring force
                let fd = self.kb * (self.u - self.up);
                let d = fd.signum();
                self.phase = Phase::Slip(d);
                self.up = self.u - d * self.f_s / self.kb;
            }
            Phase::Slip(d) => {
                self.v = 0.0;
                if self.kb > 0.0 {
                    // elasto-plastic: unload unless the motion keeps pushing in d
                    let a = self.soft.accel(p, -d * self.f_s, self.u, 0.0);
                    if d * a <= 0.0 {
                        self.phase = Phase::Elastic;
                        self.up = self.u - d * self.f_s / self.kb;
                    }
                } else {
                    // coulomb: stick if the available force is within the friction bound
                    let q = p - self.soft.k * self.u;
                    if q.abs() <= self.f_s * (1.0 - 1e-12) {
                        self.phase = Phase::Stick;
                    } else {
                        self.phase = Phase::Slip(q.signum());
                    }
                    self.up = self.u;
                }
            }
            Phase::Stick => {
                let q = p - self.soft.k * self.u;
                self.phase = Phase::Slip(q.signum());
            }
        }
        matches!(self.phase, Phase::Slip(_)) && self.phase != before
    }

    /// Coulomb stick over [t, tb]: true if the slider broke away inside (state moved to the
    /// breakaway instant, phase switched), false if it stayed stuck to tb.
    pub(super) fn stick_step<S: Sink>(&mut self, forcing: Forcing, tb: f64, sink: &mut S) -> bool {
        let (k, f_s, u) = (self.soft.k, self.f_s, self.u);
        let evals = Cell::new(0);
        let g = |t: f64| counted(&evals, || (forcing.value(t) - k * u).abs() - f_s);
        // the largest |q| in the step: ends, plus the sine's crest if inside
        let mut t_hi = None;
        if g(tb) > 0.0 {
            t_hi = Some(tb);
        } else if let Forcing::Sine { lambda, .. } = forcing {
            let period = std::f64::consts::PI / lambda;
            let first = ((self.t * lambda / std::f64::consts::PI - 0.5).ceil() + 0.5) * period;
            if first < tb && g(first) > 0.0 {
                t_hi = Some(first);
            }
        }
        // a stuck slider's motion needs no trajectory: `samples` holds u and reads the forcing
        let tr = Trajectory::start_from(self.soft, forcing, 0.0, self.t, (u, 0.0), (u, 0.0));
        match t_hi {
            None => {
                self.work.rhs_evals += evals.get();
                self.samples(&tr, tb, sink);
                self.t = tb;
                self.work.steps += 1;
                self.record(forcing.value(tb), sink);
                false
            }
            Some(t_hi) => {
                let g0 = g(self.t).min(0.0);
                let te = find_root(g, self.t, t_hi, g0, g(t_hi));
                self.work.rhs_evals += evals.get();
                self.samples(&tr, te, sink);
                self.t = te;
                let pe = forcing.value(te);
                sink.before_event(&self.observe(pe));
                if self.switch(forcing) {
                    sink.slip_started(te);
                }
                self.work.events += 1;
                sink.event(&self.observe(pe));
                true
            }
        }
    }
}
