//! The peaks of the exact integrator: on every piece, each peak signal (base shear, drifts, floor
//! accelerations, stuck braces' forces, roof displacement) is bounded from its ends and its fourth
//! derivative's bound; a piece that may beat the peak so far takes its ends at once and leaves
//! its interior as a waiting candidate, located only if it still can win (see [`Deferred`]).
//! Read at the grid instants instead, a peak is the largest end value.

use super::signals::{Ctx, Phase, Sig, SigProbe};
use super::{DEPTH, Run};
use crate::result::FrameResult;
use crate::search::{self, Knot};
use crate::sink::FrameSink;
use study::PeakReading;

/// One piece of a peak signal: |q − c| between the knots `a` and `b`, |q⁗| ≤ `b4`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Candidate {
    sig: Sig,
    c: f64,
    a: Knot,
    b: Knot,
    b4: f64,
}

/// A step whose maximum of one peak signal may beat the peak so far but has not been located: it
/// is located only if it still can at the end of the run, or when [`WAITING`] others of the same
/// signal wait and a later one arrives while all still can. While a response grows, each step's
/// end value soon beats the waiting steps' bounds, and they are dropped without the splits that
/// locating them costs (a response just starting from rest has bounds far above its values for a
/// few steps: with one waiting, each of those was located to the last digit of a value
/// 10⁻²⁰ of the peak to come).
struct Waiting {
    pattern: usize,
    ph: Phase,
    cand: Candidate,
    /// a bound on the piece's maximum
    upper: f64,
}

/// How many steps of one signal may wait at once.
const WAITING: usize = 8;

/// The waiting steps of one peak signal, oldest first (`queue[..len]`; the rest is space kept
/// for reuse, so waiting allocates only the first time the queue grows that long).
pub(super) struct Deferred {
    queue: Vec<Waiting>,
    len: usize,
}

impl Deferred {
    /// Nothing waiting.
    pub(super) fn idle() -> Self {
        Deferred { queue: Vec::new(), len: 0 }
    }

    /// The waiting steps, oldest first.
    fn waiting(&self) -> &[Waiting] {
        &self.queue[..self.len]
    }

    /// Drop every waiting step that cannot beat `inc`.
    fn drop_below(&mut self, inc: f64) {
        let mut kept = 0;
        for j in 0..self.len {
            if self.queue[j].upper > inc {
                self.queue.swap(kept, j);
                kept += 1;
            }
        }
        self.len = kept;
    }

    /// Drop the oldest waiting step (its space kept for reuse; the queue is not empty).
    fn drop_oldest(&mut self) {
        self.queue[..self.len].rotate_left(1);
        self.len -= 1;
    }

    /// Wait with `cand` of the phase `ph` of pattern `pattern` (copied into kept space where
    /// there is some).
    fn hold(&mut self, pattern: usize, ph: &Phase, cand: Candidate, upper: f64) {
        if self.len == self.queue.len() {
            self.queue.push(Waiting { pattern, ph: ph.clone(), cand, upper });
        } else {
            let w = &mut self.queue[self.len];
            w.pattern = pattern;
            w.ph.t0 = ph.t0;
            w.ph.z.copy_from_slice(&ph.z);
            w.ph.forcing = ph.forcing;
            w.ph.s0.copy_from_slice(&ph.s0);
            w.ph.bs0.copy_from_slice(&ph.bs0);
            w.cand = cand;
            w.upper = upper;
        }
        self.len += 1;
    }
}

/// Which peak a signal feeds.
#[derive(Clone, Copy, Debug)]
pub(super) enum Slot {
    Base,
    Drift(usize),
    Accel(usize),
    Force(usize),
    Roof,
}

impl Slot {
    /// The number of peak signals of an N-storey building.
    pub(super) fn count(n: usize) -> usize {
        3 * n + 2
    }

    /// The slot of index j: 0 the base shear, then the N drifts, the N floor accelerations, the
    /// N brace forces, and the roof displacement last.
    pub(super) fn of(j: usize, n: usize) -> Slot {
        match j {
            0 => Slot::Base,
            j if j <= n => Slot::Drift(j - 1),
            j if j <= 2 * n => Slot::Accel(j - n - 1),
            j if j <= 3 * n => Slot::Force(j - 2 * n - 1),
            _ => Slot::Roof,
        }
    }

    /// A new peak `v` (in the peak's units) at t; a brace's force is capped at f_s (`fs`).
    pub(super) fn set(self, r: &mut FrameResult, fs: &[f64], t: f64, v: f64) {
        match self {
            Slot::Base => (r.peak_base_shear_n, r.peak_base_shear_time_s) = (v, t),
            Slot::Drift(i) => (r.peak_drift_m[i], r.peak_drift_time_s[i]) = (v, t),
            Slot::Accel(i) => (r.peak_floor_accel_mps2[i], r.peak_floor_accel_time_s[i]) = (v, t),
            Slot::Force(i) => r.peak_damper_force_n[i] = v.min(fs[i]),
            Slot::Roof => (r.peak_roof_disp_m, r.peak_roof_disp_time_s) = (v, t),
        }
    }
}

impl<S: FrameSink> Run<S> {
    /// Every peak signal over the piece [t0, t1] (z1 holds z(t1), da/db the drifts at the ends):
    /// the continuous maxima, or the values at t1 when the peaks are read at the grid instants.
    pub(super) fn search_peaks(&mut self, t0: f64, t1: f64, probes: &mut u64) {
        let continuous = self.peak == PeakReading::Continuous;
        let mut live = std::mem::take(&mut self.live);
        live.clear();
        if continuous {
            self.not_ruled_out(t0, t1, &mut live);
            debug_assert!(
                (0..Slot::count(self.n)).all(|j| live.contains(&j) != self.candidate_rules_out(j, t0, t1)),
                "the early rule-out and the generic test differ at t = {t0}"
            );
        } else {
            live.extend(0..Slot::count(self.n));
        }
        for &slot_index in &live {
            let slot = Slot::of(slot_index, self.n);
            let Some((sig, c)) = self.signal_of(slot) else { continue };
            let (inc, scale) = self.peak_so_far(slot);
            let (qa, qb, b4) = self.ends(sig, continuous);
            let found = if continuous {
                let cand = Candidate { sig, c, a: (t0, qa[0], qa[1]), b: (t1, qb[0], qb[1]), b4 };
                self.candidate(slot_index, cand, inc, probes)
            } else {
                ((qb[0] - c).abs() > inc).then_some((t1, (qb[0] - c).abs()))
            };
            if let Some((t, v)) = found {
                slot.set(&mut self.res, &self.fs, t, v * scale);
            }
        }
        self.live = live;
    }

    /// The peak signals ([`Slot::of`]'s indices, in order) that may beat their peaks so far on
    /// the piece [t0, t1], into `live`: the others are ruled out by their ends' Hermite bound, the
    /// first test of [`Run::candidate`], made here family by family straight from the knots (most
    /// signals, most pieces, end here), or have nothing to look for.
    fn not_ruled_out(&self, t0: f64, t1: f64, live: &mut Vec<usize>) {
        let n = self.n;
        let w = t1 - t0;
        let below = |qa: [f64; 2], qb: [f64; 2], c: f64, b4: f64, inc: f64| {
            search::hermite_abs_bound((t0, qa[0], qa[1]), (t1, qb[0], qb[1]), c) + search::value_error(b4, w)
                <= inc
        };
        let (ya, yb, aa, ab) = (&self.ya, &self.yb, self.ag_a, self.ag_b);
        let ctx = Ctx { p: &self.patterns[self.cur], ph: &self.ph, mtot: self.mtot };
        let r = &self.res;
        let (qa, qb) = (self.knot(Sig::Base, ya, aa), self.knot(Sig::Base, yb, ab));
        if !below(qa, qb, 0.0, ctx.bound4(Sig::Base, &self.free4), r.peak_base_shear_n) {
            live.push(0);
        }
        for i in 0..n {
            let (da, db) = (&self.da[i], &self.db[i]);
            if !below([da[0], da[1]], [db[0], db[1]], 0.0, self.dbound4[i], r.peak_drift_m[i]) {
                live.push(1 + i);
            }
        }
        for i in 0..n {
            let (qa, qb) = (self.knot(Sig::Accel(i), ya, aa), self.knot(Sig::Accel(i), yb, ab));
            if !below(qa, qb, 0.0, ctx.bound4(Sig::Accel(i), &self.free4), r.peak_floor_accel_mps2[i]) {
                live.push(1 + n + i);
            }
        }
        for i in 0..n {
            // a stuck brace's force |k_b (d − u_p)| while its peak is below f_s
            if !(self.stuck[i] && self.kb[i] > 0.0) || r.peak_damper_force_n[i] >= self.fs[i] {
                continue;
            }
            let (da, db) = (&self.da[i], &self.db[i]);
            let inc = r.peak_damper_force_n[i] * self.kb_inv[i];
            if !below([da[0], da[1]], [db[0], db[1]], self.up[i], self.dbound4[i], inc) {
                live.push(1 + 2 * n + i);
            }
        }
        let (qa, qb) = (self.knot(Sig::Roof, ya, aa), self.knot(Sig::Roof, yb, ab));
        if !below(qa, qb, 0.0, ctx.bound4(Sig::Roof, &self.free4), r.peak_roof_disp_m) {
            live.push(1 + 3 * n);
        }
    }

    /// [`Run::not_ruled_out`]'s verdict on signal `j` as the generic path reaches it (the first test of
    /// [`Run::candidate`] on [`Run::ends`]): the debug builds hold the two equal.
    fn candidate_rules_out(&self, j: usize, t0: f64, t1: f64) -> bool {
        let slot = Slot::of(j, self.n);
        let Some((sig, c)) = self.signal_of(slot) else { return true };
        let (inc, _) = self.peak_so_far(slot);
        let (qa, qb, b4) = self.ends(sig, true);
        search::hermite_abs_bound((t0, qa[0], qa[1]), (t1, qb[0], qb[1]), c)
            + search::value_error(b4, t1 - t0)
            <= inc
    }

    /// The signal that feeds `slot` and the offset c its peak is |q − c| of, or none where there
    /// is nothing to look for.
    fn signal_of(&self, slot: Slot) -> Option<(Sig, f64)> {
        Some(match slot {
            Slot::Base => (Sig::Base, 0.0),
            Slot::Drift(i) => (Sig::Drift(i), 0.0),
            Slot::Accel(i) => (Sig::Accel(i), 0.0),
            Slot::Roof => (Sig::Roof, 0.0),
            Slot::Force(i) => {
                // a stuck brace's force stays inside ±f_s (reaching it is a yield event,
                // located above): once the peak is f_s there is nothing to look for
                if !(self.stuck[i] && self.kb[i] > 0.0) || self.res.peak_damper_force_n[i] >= self.fs[i] {
                    return None;
                }
                (Sig::Drift(i), self.up[i])
            }
        })
    }

    /// (q, q') of `sig` at the piece's ends and a bound on |q⁗| (the drifts' from
    /// [`Run::piece_ends`]; only q(t1) when not `continuous`).
    fn ends(&self, sig: Sig, continuous: bool) -> ([f64; 2], [f64; 2], f64) {
        match sig {
            Sig::Drift(i) => {
                let (da, db) = (self.da[i], self.db[i]);
                ([da[0], da[1]], [db[0], db[1]], self.dbound4[i])
            }
            _ => {
                let qb = self.knot(sig, &self.yb, self.ag_b);
                if !continuous {
                    ([0.0; 2], qb, 0.0)
                } else {
                    let ctx = Ctx { p: &self.patterns[self.cur], ph: &self.ph, mtot: self.mtot };
                    (self.knot(sig, &self.ya, self.ag_a), qb, ctx.bound4(sig, &self.free4))
                }
            }
        }
    }

    /// (q, q') of a signal other than a drift from the floors' derivatives `y` and a_g's `ag` at
    /// one end of the piece.
    fn knot(&self, sig: Sig, y: &[[f64; 5]], ag: [f64; 4]) -> [f64; 2] {
        match sig {
            Sig::Accel(i) => [y[i][2] + ag[0], y[i][3] + ag[1]],
            Sig::Base => {
                let (mut q, mut dq) = (0.0, 0.0);
                for (m, yi) in self.mass.iter().zip(y) {
                    q -= m * (yi[2] + ag[0]);
                    dq -= m * (yi[3] + ag[1]);
                }
                [q, dq]
            }
            Sig::Roof => [y[self.n - 1][0], y[self.n - 1][1]],
            Sig::Drift(i) | Sig::DriftVel(i) => {
                let d = super::drift_of(y, i);
                if matches!(sig, Sig::Drift(_)) { [d[0], d[1]] } else { [d[1], d[2]] }
            }
        }
    }

    /// The new peak (t, |q − c|) of `cand`'s slot beyond `inc`, if this piece shows one: its
    /// larger end at once; its interior, if its bound may still win, waits (locating the older
    /// candidate first, if one was waiting).
    fn candidate(
        &mut self,
        slot_index: usize,
        cand: Candidate,
        inc: f64,
        probes: &mut u64,
    ) -> Option<(f64, f64)> {
        let Candidate { c, a: ka, b: kb_, b4, .. } = cand;
        let err = search::value_error(b4, kb_.0 - ka.0);
        if search::hermite_abs_bound(ka, kb_, c) + err <= inc {
            return None;
        }
        let (_, hm) = search::hermite_max_abs(ka, kb_, c);
        let upper = hm + err;
        if upper <= inc {
            return None;
        }
        // the ends are exact values: take them at once
        let (ea, eb) = ((ka.1 - c).abs(), (kb_.1 - c).abs());
        let ends = if eb >= ea { (kb_.0, eb) } else { (ka.0, ea) };
        let mut best = (ends.1 > inc).then_some(ends);
        let mut inc = inc.max(ends.1);
        self.deferred[slot_index].drop_below(inc);
        if upper > inc {
            if self.deferred[slot_index].len == WAITING {
                // the queue is full: locate its oldest now
                let w = &self.deferred[slot_index].waiting()[0];
                let older = Ctx { p: &self.patterns[w.pattern], ph: &w.ph, mtot: self.mtot };
                let o = w.cand;
                let mut pr = SigProbe { ctx: &older, sig: o.sig, z: &mut self.zt, count: &mut *probes };
                let found = search::max_abs(&mut pr, o.c, o.a, o.b, o.b4, inc, DEPTH);
                self.deferred[slot_index].drop_oldest();
                if let Some(r) = found {
                    // beyond inc, so beyond the ends too
                    best = Some(r);
                    inc = r.1;
                    self.deferred[slot_index].drop_below(inc);
                }
            }
            if upper > inc {
                self.deferred[slot_index].hold(self.cur, &self.ph, cand, upper);
            }
        }
        best
    }

    /// The peak of `slot` so far in the units its signal is searched in, and the scale from
    /// those to the peak's (a brace's force is searched as its drift from u_p, scaled by k_b).
    fn peak_so_far(&self, slot: Slot) -> (f64, f64) {
        match slot {
            Slot::Base => (self.res.peak_base_shear_n, 1.0),
            Slot::Drift(i) => (self.res.peak_drift_m[i], 1.0),
            Slot::Accel(i) => (self.res.peak_floor_accel_mps2[i], 1.0),
            Slot::Force(i) => (self.res.peak_damper_force_n[i] * self.kb_inv[i], self.kb[i]),
            Slot::Roof => (self.res.peak_roof_disp_m, 1.0),
        }
    }

    /// Locate the candidates still waiting (they may beat the peaks found), oldest first.
    pub(super) fn resolve_deferred(&mut self) {
        let n = self.n;
        let mut probes = 0;
        for j in 0..self.deferred.len() {
            let slot = Slot::of(j, n);
            for k in 0..self.deferred[j].len {
                let (inc, scale) = self.peak_so_far(slot);
                let d = &self.deferred[j].waiting()[k];
                if d.upper <= inc {
                    continue;
                }
                let ctx = Ctx { p: &self.patterns[d.pattern], ph: &d.ph, mtot: self.mtot };
                let o = d.cand;
                let mut pr = SigProbe { ctx: &ctx, sig: o.sig, z: &mut self.zt, count: &mut probes };
                if let Some((t, v)) = search::max_abs(&mut pr, o.c, o.a, o.b, o.b4, inc, DEPTH) {
                    slot.set(&mut self.res, &self.fs, t, v * scale);
                }
            }
            self.deferred[j].len = 0;
        }
        self.work.probes += probes;
    }
}
