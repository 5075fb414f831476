//! The stick/slip events of the exact integrator: a stuck storey's brace force reaching ±f_s,i
//! (a yield) and a slipping storey's drift velocity reaching zero (a slip end), each the first
//! crossing of a closed-form signal certified by the Hermite-bound searches, and the switch to
//! the pattern that follows.

use super::signals::{Ctx, Sig, SigProbe};
use super::{DEPTH, Run, ZERO};
use crate::error::FrameError;
use crate::search::{self, Knot, Probe};
use crate::sink::FrameSink;

/// What ends a step early.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Event {
    /// storey i reaches its slip force in direction σ
    Yield(usize, f64),
    /// slipping storey i's drift velocity reaches zero
    SlipEnd(usize),
}

impl<S: FrameSink> Run<S> {
    /// The earliest event in (t0, tb] over the storeys that can slip, from the drifts at the
    /// piece's ends and their bounds ([`Run::piece_ends`]).
    pub(super) fn first_event(&mut self, t0: f64, tb: f64, probes: &mut u64) -> Option<(f64, Event)> {
        let ctx = Ctx { p: &self.patterns[self.cur], ph: &self.ph, mtot: self.mtot };
        let mut event: Option<(f64, Event)> = None;
        for i in 0..self.n {
            if !self.active[i] {
                continue;
            }
            let (da, db) = (self.da[i], self.db[i]);
            let found = if self.stuck[i] {
                let sig = Sig::Drift(i);
                let (qa, qb) = ([da[0], da[1], da[2], da[3]], [db[0], db[1]]);
                let r = self.yield_drift[i];
                if stays_inside(qa, qb, self.up[i], r, tb - t0, self.dbound4[i]) {
                    continue;
                }
                let bd = ctx.storey_drift_bounds(i, &self.zabs);
                let bounds = (bd[1], bd[2], bd[4]);
                let mut best: Option<(f64, Event)> = None;
                for sigma in [1.0, -1.0] {
                    let theta = sigma * self.up[i] + r;
                    let mut pr = SigProbe { ctx: &ctx, sig, z: &mut self.zt, count: &mut *probes };
                    if let Some(te) = first_crossing(&mut pr, sigma, theta, (t0, qa), (tb, qb), bounds)
                        && best.is_none_or(|(tb_, _)| te < tb_)
                    {
                        best = Some((te, Event::Yield(i, sigma)));
                    }
                }
                best
            } else {
                let sig = Sig::DriftVel(i);
                let (qa, qb) = ([da[1], da[2], da[3], da[4]], [db[1], db[2]]);
                let bd = ctx.storey_drift_bounds(i, &self.zabs);
                let bounds = (bd[2], bd[3], bd[5]);
                let mut pr = SigProbe { ctx: &ctx, sig, z: &mut self.zt, count: &mut *probes };
                first_crossing(&mut pr, -self.dir[i], 0.0, (t0, qa), (tb, qb), bounds)
                    .map(|te| (te, Event::SlipEnd(i)))
            };
            if let Some((te, ev)) = found
                && event.is_none_or(|(t_best, _)| te < t_best)
            {
                event = Some((te, ev));
            }
        }
        event
    }

    /// Change the pattern at an event (the piece that ends at te has its end knots there).
    pub(super) fn switch(&mut self, te: f64, ev: Event) -> Result<(), FrameError> {
        self.work.events += 1;
        self.state_from_end_knots();
        let drift = |u: &[f64], i: usize| u[i] - if i > 0 { u[i - 1] } else { 0.0 };
        match ev {
            Event::Yield(i, sigma) => {
                self.stuck[i] = false;
                self.dir[i] = sigma;
                self.slip_from[i] = drift(&self.x_u, i);
                self.res.peak_damper_force_n[i] = self.fs[i];
            }
            Event::SlipEnd(i) => {
                let ctx = Ctx { p: &self.patterns[self.cur], ph: &self.ph, mtot: self.mtot };
                ctx.z_at(te, &mut self.zt);
                let [_, acc, jerk, _] = ctx.eval(Sig::DriftVel(i), te, &self.zt);
                let (a2, a3) = (self.dir[i] * acc, self.dir[i] * jerk);
                // d̈ decides (the same in both patterns at this instant); where it is round-off of
                // zero (the drift velocity grazes zero), the jerk does
                let noise = ZERO * ctx.bound_at(Sig::DriftVel(i), 1, &self.zt);
                let pushes = if a2.abs() > noise { a2 > 0.0 } else { a3 > 0.0 };
                if pushes {
                    // the motion keeps pushing: the slip goes on
                    return Ok(());
                }
                let d = drift(&self.x_u, i);
                self.slip[i] += (d - self.slip_from[i]).abs();
                self.stuck[i] = true;
                self.up[i] = d - self.dir[i] * self.fs[i] / self.kb[i];
            }
        }
        self.close_free_viscous();
        self.cur = self.pattern()?;
        let forcing = self.ph.forcing;
        self.start_phase(te, forcing);
        if self.sink.wants_events() {
            self.emit(te, true);
        }
        Ok(())
    }
}

/// Whether a stuck storey's |d − u_p| stays below r = f_s/k_b on the piece for certain: its
/// Hermite bound from the ends (`qa`: d and three derivatives, `qb`: d and ḋ) and the fourth derivative's bound `b4`
/// over the width `w`, with a margin that also keeps it clear of [`first_crossing`]'s "starts on
/// the threshold" test. Both directions' searches would rule the piece out by the same bound,
/// each alone; most pieces of a stuck storey end here.
#[inline]
fn stays_inside(qa: [f64; 4], qb: [f64; 2], up: f64, r: f64, w: f64, b4: f64) -> bool {
    let reach = (qa[0] - up).abs().max((qb[0] - up).abs())
        + 4.0 / 27.0 * w * (qa[1].abs() + qb[1].abs())
        + search::value_error(b4, w);
    reach + 1e-9 * (up.abs() + r + qa[0].abs() + qb[0].abs()) < r
}

/// The first t in (a, b] where σ q − θ reaches 0, given q and three derivatives at a and q, q'
/// at b. When it starts on zero (just after an event,
/// or grazing) it must be seen to leave it first: with e = σ q − θ ≈ e' τ + e'' τ²/2 + e''' τ³/6 +
/// R, |R| ≤ B4 τ⁴/24, the sign of the first non-zero derivative says whether the event is here
/// at once, and otherwise gives an interval it cannot come back in, after which the search
/// starts. `bounds` are (B1, B2, B4) on |q'|, |q''|, |q⁗|: a derivative below [`ZERO`] of its
/// bound is round-off of a zero (the event that just happened made it zero).
fn first_crossing<P: Probe>(
    p: &mut P,
    sigma: f64,
    theta: f64,
    (ta, qa): (f64, [f64; 4]),
    (tb, qb): (f64, [f64; 2]),
    (b1, b2, b4): (f64, f64, f64),
) -> Option<f64> {
    let ea = sigma * qa[0] - theta;
    let scale = theta.abs().max(qa[0].abs()).max(qb[0].abs()).max(1e-300);
    let mut a: Knot = (ta, qa[0], qa[1]);
    if ea >= -1e-9 * scale {
        let w = tb - ta;
        let (mut e1, mut e2, e3) = (sigma * qa[1], sigma * qa[2], sigma * qa[3]);
        if e1.abs() <= ZERO * b1 + 1e-300 {
            e1 = 0.0;
        }
        if e2.abs() <= ZERO * b2 + 1e-300 {
            e2 = 0.0;
        }
        let leaves = if e1 != 0.0 {
            e1 > 0.0
        } else if e2 != 0.0 {
            e2 > 0.0
        } else {
            !(e3 < 0.0)
        };
        if leaves {
            return Some(ta);
        }
        // Q(τ) = e' + e''τ/2 + e'''τ²/6 + B4τ³/24 ≥ e/τ: Q(0) ≤ 0 and Q has one minimum on
        // τ > 0, so Q < 0 on (0, τ] if Q(τ) < 0
        let mut tau = w;
        let mut ok = false;
        for _ in 0..60 {
            if e1 + 0.5 * e2 * tau + e3 * tau * tau / 6.0 + b4 * tau * tau * tau / 24.0 < 0.0 {
                ok = true;
                break;
            }
            tau *= 0.5;
        }
        if !ok {
            return Some(ta);
        }
        if ta + tau >= tb {
            return None;
        }
        let [q, dq, _] = p.at(ta + tau);
        a = (ta + tau, q, dq);
        if sigma * q - theta >= 0.0 {
            // cannot happen if the bound holds; treat as an immediate event
            return Some(ta);
        }
    }
    search::first_up(p, sigma, theta, a, (tb, qb[0], qb[1]), b4, DEPTH)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// q(t) = b + a sin(ω t + φ) with its derivatives, and |q⁗| ≤ a ω⁴.
    struct Sine {
        a: f64,
        w: f64,
        phi: f64,
        b: f64,
    }

    impl Sine {
        fn d(&self, t: f64) -> [f64; 4] {
            let (s, c) = (self.w * t + self.phi).sin_cos();
            let (a, w) = (self.a, self.w);
            [self.b + a * s, a * w * c, -a * w * w * s, -a * w * w * w * c]
        }
    }

    impl Probe for Sine {
        fn at(&mut self, t: f64) -> [f64; 3] {
            let d = self.d(t);
            [d[0], d[1], d[2]]
        }
    }

    /// Both directions' searches and `stays_inside` on one piece: whether it is ruled out, and
    /// whether either search found a yield.
    fn both_ways(q: &mut Sine, up: f64, r: f64, t0: f64, w: f64) -> (bool, bool) {
        let (qa, qb) = (q.d(t0), q.d(t0 + w));
        let qb = [qb[0], qb[1]];
        let b4 = q.a * q.w.powi(4);
        let bounds = (q.a * q.w, q.a * q.w * q.w, b4);
        let found: Vec<f64> = [1.0, -1.0]
            .into_iter()
            .filter_map(|sigma| first_crossing(q, sigma, sigma * up + r, (t0, qa), (t0 + w, qb), bounds))
            .collect();
        let inside = stays_inside(qa, qb, up, r, w, b4);
        if inside {
            assert!(found.is_empty(), "ruled out, yet a yield at {found:?}");
            // and the signal really stays inside on a fine grid
            for j in 0..=100 {
                let d = q.d(t0 + w * j as f64 / 100.0)[0];
                assert!((d - up).abs() < r, "|d − u_p| = {} ≥ r = {r}", (d - up).abs());
            }
        }
        (inside, !found.is_empty())
    }

    #[test]
    fn a_storey_ruled_out_in_both_directions_has_no_yield_in_either() {
        // a deterministic spread of pieces of a stuck storey (|d − u_p| < r at the start):
        // amplitudes, frequencies, phases, offsets and widths
        let mut x = 0.377_f64;
        let mut next = || {
            x = (x * 9301.0 + 0.4927).fract();
            x
        };
        let (mut ruled_out, mut crossed) = (0, 0);
        for _ in 0..20_000 {
            let mut q = Sine { a: next(), w: 1.0 + 30.0 * next(), phi: 6.3 * next(), b: next() - 0.5 };
            let (up, r) = (0.4 * (next() - 0.5), 0.2 + 1.5 * next());
            let (t0, w) = (next(), 0.002 + 0.1 * next());
            if (q.d(t0)[0] - up).abs() >= r {
                continue;
            }
            let (inside, found) = both_ways(&mut q, up, r, t0, w);
            ruled_out += usize::from(inside);
            crossed += usize::from(found);
        }
        // neither outcome is rare: the test looks at both
        assert!(ruled_out > 2_000 && crossed > 500, "{ruled_out} ruled out, {crossed} crossed");
        // starts a hair inside the threshold (δ r with δ = 1e-11 … 1e-9), on pieces short enough
        // that the ends and the bound stay inside too: the searches take a start within 1e-9 of
        // the threshold for one on it (a yield at once if it moves toward it), so the rule-out
        // must keep clear of those (without its margin it does not, and this fails)
        let mut edge = 0;
        for k in 0..2_000 {
            let delta = 10f64.powf(-11.0 + 2.0 * next());
            let mut q = Sine { a: 1e-3 * (0.5 + next()), w: 1.0 + 5.0 * next(), phi: 6.3 * next(), b: 0.0 };
            let (r, t0, w) = (0.5 + next(), next(), 1e-9 * (0.1 + next()));
            // d(t0) = u_p ± r (1 − δ), u_p = 0
            let side = if k % 2 == 0 { 1.0 } else { -1.0 };
            q.b = side * r * (1.0 - delta) - q.d(t0)[0];
            let up = 0.0;
            let (_, found) = both_ways(&mut q, up, r, t0, w);
            edge += usize::from(found);
        }
        assert!(edge > 100, "only {edge} of the starts at the threshold yielded");
    }
}
