//! The stopping rule: per-cycle envelope of the displacement, and the test of its distance to
//! the limit.
//!
//! After every forcing cycle the envelope (max and min u) of the last `window` cycles is compared
//! with that of the `window` cycles before (windows, not single cycles, also settle sub-harmonic
//! responses). The test passes when the *distance to the limit* is below `rel_tol`, estimated as
//! the change c times r/(1 − r), r the change's ratio per window over the last 5 windows and
//! over the 5 before, the slower of the two (the geometric tail of the changes still to come),
//! on six tests in a row. The change alone is not enough: a start-up offset of the regularised
//! slider creeps away with the Maxwell time constant (2αf_s/π)(1/k_b + 1/k), hundreds of cycles
//! at high β, while each window's change is already below `rel_tol`.
//!
//! Changes that no longer shrink count as integration noise and pass when below `rel_tol`/10;
//! changes that shrink with ratios that disagree pass as noise only when below `rel_tol`/10 and
//! below `rel_tol` over the whole baseline (round-off on an envelope at its limit, not a faster
//! mode still dying out); changes at round-off (≤ [`ROUND_OFF`]) pass whatever came before, and
//! three of them in a row are enough. After `max_cycles` cycles the result is unconverged.

use super::linalg::{DIMS, Vec3};
use models::Observation;
use solvers::{PeakSink, Sink};
use study::SteadyPlan;

/// Relative distance to a cycle boundary within which a record sits on it.
pub(super) const BOUNDARY: f64 = 1e-9;
/// A relative change of the envelope at or below this is round-off (a few thousand ulps):
/// its ratios measure nothing, and a mode slow enough to leave `rel_tol` still to come behind
/// such a change would need millions of cycles, far beyond the cap. Such a test passes.
const ROUND_OFF: f64 = 1e-12;

/// Per-cycle envelope and the stopping rule.
pub(super) struct CycleSink {
    pub(super) period: f64,
    pub(super) plan: SteadyPlan,
    /// (max u, min u) of each completed cycle since the last jump
    pub(super) cycles: Vec<(f64, f64)>,
    /// max |f_d| over each completed cycle since the last jump, N
    pub(super) cycle_force: Vec<f64>,
    pub(super) cur_force: f64,
    /// cycles completed before the last jump
    pub(super) closed_before: usize,
    /// the state at each cycle end since the last jump (the last FIT_SAMPLES)
    pub(super) samples: Vec<Vec3>,
    /// max |y_i| over the steps since the last jump
    pub(super) state_scale: Vec3,
    pub(super) last_sample: usize,
    pub(super) slip_force: f64,
    /// may a jump be made while the slider is near its slip force? (smooth models only)
    pub(super) jump_while_slipping: bool,
    pub(super) jumps: u32,
    /// change between the last window and the one before, relative, at each completed cycle
    /// from the first test on
    pub(super) changes: Vec<f64>,
    /// consecutive tests passed
    pub(super) passes: u32,
    /// consecutive tests whose change was round-off
    pub(super) round_off_passes: u32,
    pub(super) current: usize,
    pub(super) cur_max: f64,
    pub(super) cur_min: f64,
    pub(super) converged: bool,
    pub(super) peaks: PeakSink,
}

impl CycleSink {
    pub(super) fn new(period: f64, plan: SteadyPlan, slip_force: f64, slip_tol: f64) -> Self {
        Self {
            period,
            plan,
            cycles: Vec::new(),
            cycle_force: Vec::new(),
            cur_force: 0.0,
            closed_before: 0,
            samples: Vec::new(),
            state_scale: [0.0; DIMS],
            last_sample: 0,
            slip_force,
            jump_while_slipping: false,
            jumps: 0,
            changes: Vec::new(),
            passes: 0,
            round_off_passes: 0,
            current: 0,
            cur_max: f64::MIN,
            cur_min: f64::MAX,
            converged: false,
            peaks: PeakSink::new(slip_force, slip_tol),
        }
    }

    pub(super) fn envelope(&self, from: usize, to: usize) -> (f64, f64) {
        self.cycles[from..to].iter().fold((f64::MIN, f64::MAX), |(a, b), &(mx, mn)| (a.max(mx), b.min(mn)))
    }

    /// Cycles completed over the run.
    pub(super) fn cycles_run(&self) -> usize {
        self.closed_before + self.cycles.len()
    }

    pub(super) fn close_cycle(&mut self) {
        self.cycles.push((self.cur_max, self.cur_min));
        self.cycle_force.push(self.cur_force);
        self.cur_max = f64::MIN;
        self.cur_min = f64::MAX;
        self.cur_force = 0.0;
        let n = self.cycles.len();
        let w = self.plan.window_cycles as usize;
        if n >= (self.plan.min_cycles as usize).max(2 * w) {
            let (a_max, a_min) = self.envelope(n - w, n);
            let (b_max, b_min) = self.envelope(n - 2 * w, n - w);
            let scale = a_max.abs().max(a_min.abs()).max(f64::MIN_POSITIVE);
            let change = (a_max - b_max).abs().max((a_min - b_min).abs()) / scale;
            self.changes.push(change);
            let tol = self.plan.rel_tol;
            let pass = self.passes_test(change);
            self.passes = if pass { self.passes + 1 } else { 0 };
            let round_off = change <= ROUND_OFF.min(0.1 * tol);
            self.round_off_passes = if round_off { self.round_off_passes + 1 } else { 0 };
            // six consecutive tests: a change passing through zero, or the beat of a decaying
            // free vibration, passes a test or three, not six (with three, a row
            // stopped 2e-5 short of its limit after an extrapolation); but three changes in a
            // row at round-off are no such coincidence (far below resonance the transient is
            // gone in a few cycles, and the other three cycles cost a third of such a row)
            self.converged = self.passes >= 6 || self.round_off_passes >= 3;
        }
    }

    /// Does the latest `change` (the last entry of `changes`) pass the test: the distance to
    /// the limit it implies, the change times r/(1 − r), below `rel_tol`, or noise (see the
    /// module doc)?
    fn passes_test(&self, change: f64) -> bool {
        let tol = self.plan.rel_tol;
        let w = self.plan.window_cycles as usize;
        // distance to the limit if the changes keep shrinking by r per window:
        // change · (r + r² + …) = change · r/(1 − r)
        let j = self.changes.len();
        let half = (5 * w).min((j - 1) / 2);
        change <= tol
            && (change <= ROUND_OFF.min(0.1 * tol)
                || half >= w && {
                    // the ratio per window over the last `half` cycles and over the `half`
                    // before, and the slower of the two: a faster mode dying out in the
                    // earlier stretch must not pass for a fast decay of what is left (a long
                    // baseline keeps r from being noisy; the tail divides by 1 − r)
                    let c = &self.changes;
                    let per_window = |a: f64, b: f64| (a / b).powf(w as f64 / half as f64);
                    let r_late = per_window(change, c[j - 1 - half]);
                    let r_early = per_window(c[j - 1 - half], c[j - 1 - 2 * half]);
                    let r = r_late.max(r_early);
                    if r < 1.0 && (r_late - r_early).abs() <= 0.25 * (1.0 - r) {
                        // a clean geometric decay (the two ratios agree): its tail is small
                        change * r / (1.0 - r) <= tol
                    } else if r >= 1.0 {
                        // not shrinking: integration noise, which is fine well below tol
                        change <= 0.1 * tol
                    } else {
                        // shrinking, but the ratios disagree: a faster mode still dying out
                        // (its changes were large over the baseline), or noise whose ratios
                        // are random — the round-off of an envelope already at its limit
                        // (such rows, elasto_plastic after an exact jump, never
                        // passed six tests in a row and ran to the cap). Noise passes when
                        // it stayed small over the whole baseline.
                        change <= 0.1 * tol && c[j - 1 - 2 * half..j].iter().all(|&x| x <= tol)
                    }
                })
    }

    pub(super) fn point(&mut self, t: f64, u: f64) {
        // a record on a cycle boundary (to 1e-9 of a period: the step grid's k·T/32 rounds
        // either way) belongs to both cycles
        // t ≥ 0: truncation is floor (through i64: `floor` and `as usize` are slow on the
        // baseline x86-64 target, and this runs every step)
        let k = (t / self.period + BOUNDARY) as i64 as usize;
        while self.current < k {
            if (t - k as i64 as f64 * self.period).abs() <= BOUNDARY * self.period {
                self.cur_max = self.cur_max.max(u);
                self.cur_min = self.cur_min.min(u);
            }
            self.close_cycle();
            self.current += 1;
        }
        self.cur_max = self.cur_max.max(u);
        self.cur_min = self.cur_min.min(u);
    }

    /// Start the test afresh from displacement `u` after a jump of the state: the envelope so
    /// far belongs to the trajectory before it.
    pub(super) fn restart(&mut self, u: f64) {
        self.closed_before += self.cycles.len();
        self.cycles.clear();
        self.cycle_force.clear();
        self.changes.clear();
        self.passes = 0;
        self.round_off_passes = 0;
        self.cur_max = u;
        self.cur_min = u;
        self.cur_force = 0.0;
    }
}

impl Sink for CycleSink {
    fn record(&mut self, o: &Observation) {
        self.peaks.record(o);
        self.cur_force = self.cur_force.max(o.damper_force.abs());
        self.point(o.t, o.disp);
    }
    fn adjust(&mut self, t: f64, y: &mut [f64]) -> bool {
        self.extrapolate(t, y)
    }
    fn extremum(&mut self, t: f64, u: f64) {
        self.peaks.extremum(t, u);
        self.point(t, u);
    }
    fn done(&self) -> bool {
        self.converged
    }
    fn slips_reported(&mut self) {
        self.peaks.slips_reported();
    }
    fn slip_started(&mut self, t: f64) {
        self.peaks.slip_started(t);
    }
}

/// An observation of displacement `u` at `t` (nothing else matters to the cycle sink).
#[cfg(test)]
pub(super) fn observation(t: f64, u: f64) -> Observation {
    Observation { t, disp: u, ..Observation::default() }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Feed the sink one cycle with envelope (a, −b).
    fn feed(sink: &mut CycleSink, n: usize, a: f64, b: f64) {
        let t = sink.period;
        sink.point((n as f64 + 0.25) * t, a);
        sink.point((n as f64 + 0.75) * t, -b);
    }

    /// Feed cycles with envelope (max, −min) = `env(n)` until the sink converges (or `cap`);
    /// the number of cycles fed.
    fn settle(env: impl FnMut(i32) -> (f64, f64), cap: i32) -> (CycleSink, i32) {
        let plan = SteadyPlan {
            rel_tol: 1e-6,
            window_cycles: 3,
            min_cycles: 10,
            max_cycles: 100_000,
            extrapolate: false,
        };
        let mut env = env;
        let mut sink = CycleSink::new(1.0, plan, 1.0, 1e-9);
        let mut n = 0;
        while !sink.converged && n < cap {
            let (a, b) = env(n);
            feed(&mut sink, n as usize, a, b);
            n += 1;
        }
        (sink, n)
    }

    #[test]
    fn a_slowly_settling_envelope_is_followed_to_its_limit() {
        // envelope 1 + 0.01 r^n, r = 0.999 a cycle (a creep of 1000 cycles' time constant): the
        // change over a 3-cycle window falls below 1e-6 when the distance is still 3.3e-4; the
        // tail test must wait until the distance itself is below the tolerance
        let env = |n: i32| 1.0 + 0.01 * 0.999f64.powi(n);
        let (sink, n) = settle(|n| (env(n), env(n)), 100_000);
        let distance = env(n - 1) - 1.0;
        assert!(sink.converged, "never converged");
        assert!(distance <= 2e-6, "stopped after {n} cycles, {distance:e} from the limit");
        // and not absurdly late: the distance reaches 1e-6 at n = ln(1e-4)/ln(r) ≈ 9200
        assert!(n < 11_000, "{n} cycles");
    }

    #[test]
    fn a_fast_transient_dying_out_does_not_hide_a_slow_creep() {
        // 1 + 0.05·0.7^n + 2e-4·0.999^n: measured against the change 30 cycles back, the ratio
        // would reflect the fast mode and the tail look tiny after ~40 cycles, 1.9e-4 short
        for (fast, rate) in [(0.05, 0.7), (0.01, 0.5)] {
            let env = |n: i32| 1.0 + fast * f64::powi(rate, n) + 2e-4 * 0.999f64.powi(n);
            let (sink, n) = settle(|n| (env(n), env(n)), 100_000);
            let distance = env(n - 1) - 1.0;
            assert!(
                sink.converged && distance <= 2e-6,
                "stopped after {n} cycles, {distance:e} from the limit"
            );
        }
    }

    /// A uniform number in [0, 1) from a linear congruential generator's state.
    fn uniform(x: &mut u64) -> f64 {
        *x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*x >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn an_envelope_that_only_jitters_below_the_tolerance_passes() {
        // integration noise of 2e-8 (relative) on a settled envelope: no trend to extrapolate
        let mut x: u64 = 12345;
        let (sink, n) = settle(
            |_| {
                let jitter = (uniform(&mut x) - 0.5) * 4e-8;
                (1.0 + jitter, 1.0 - jitter)
            },
            10_000,
        );
        assert!(sink.converged && n < 200, "{n} cycles");
    }

    #[test]
    fn a_transient_gone_to_round_off_passes_at_once() {
        // a fast transient (1e-3 · 0.01ⁿ, a frame far below resonance) and then round-off whose
        // ratios are random: with the baseline still holding the transient's large changes, the
        // noise branch failed every test whose change happened to shrink, and such rows ran
        // 30 cycles instead of 17 (damper_assembly, beta = 0.1, gamma2 = 1, tau = 0.08)
        let mut x: u64 = 987;
        let (sink, n) = settle(
            |n| {
                let v = 1.0 + 1e-3 * 0.01f64.powi(n) + uniform(&mut x) * 2e-15;
                (v, v)
            },
            1000,
        );
        // the transient is round-off from the 11th cycle: three round-off passes from there (a
        // cycle closes when the next one's first point arrives); without the round-off
        // branch, 22
        assert!(sink.converged && n <= 14, "{n} cycles");
    }
}
