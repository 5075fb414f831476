//! The steady-state amplitude under a harmonic force, from rest.
//!
//! The run starts at rest with the damper unslipped and the force applied from t = 0 (the
//! start is part of the definition: a slider that slips only in the start-up transient keeps a
//! frozen offset). After every forcing cycle the displacement envelope (max and min u) of the
//! last `window` cycles is compared with that of the `window` cycles before — comparing windows
//! rather than single cycles also settles sub-harmonic responses. The run stops when the
//! *distance to the limit* is below `rel_tol`, estimated as the change c times r/(1 − r), r the
//! change's ratio per window measured over the last 10 windows (the geometric tail of the
//! changes still to come), on three tests in a row; changes that no longer shrink count as
//! integration noise and pass when below `rel_tol`/10. After `max_cycles` cycles the result
//! is marked unconverged.
//!
//! Why the tail and not the change alone: a start-up offset of the regularised slider creeps
//! away with the Maxwell time constant (2αf_s/π)(1/k_b + 1/k), hundreds of forcing cycles at
//! high β, and a change per window below `rel_tol` then leaves the amplitude far from its
//! limit. Measured 2026-12 (damper_assembly, β ∈ {0.5 … 10}, γ² ∈ {0.25, 1, 5}, τ ∈ {0.02, 0.08,
//! 0.14}, against RODAS4 rtol 1e-9 with rel_tol 1e-8): the change-only test stopped β = 10,
//! γ² = 0.25, τ = 0.14 after 413 cycles 2.5e-3 off (the limit needs ~6 000); the tail test
//! keeps every row within 2.2e-5 and needs up to ~6 000 cycles there.

use models::Observation;
use pipeline::SteadyPlan;
use solvers::{Case, Excitation, PeakSink, RunStats, Sink, SolveError};

/// Instants a forcing cycle on which adaptive steps must end: every cycle is then sampled the
/// same way, so the numerical steady state is periodic and the envelope does not jitter at the
/// integrator's tolerance (measured: without the grid, rows at β ≈ 2–3 never passed the test at
/// rtol 1e-7; with it none fails). 32 is finer than the steps the smooth phases take anyway.
const GRID_PER_CYCLE: u32 = 32;

/// Per-cycle envelope and the stopping rule.
struct CycleSink {
    period: f64,
    plan: SteadyPlan,
    /// (max u, min u) of each completed cycle
    cycles: Vec<(f64, f64)>,
    /// change between the last window and the one before, relative, at each completed cycle
    /// from the first test on
    changes: Vec<f64>,
    /// consecutive tests passed
    passes: u32,
    current: usize,
    cur_max: f64,
    cur_min: f64,
    converged: bool,
    peaks: PeakSink,
}

impl CycleSink {
    fn new(period: f64, plan: SteadyPlan, slip_force: f64, slip_tol: f64) -> Self {
        Self {
            period,
            plan,
            cycles: Vec::new(),
            changes: Vec::new(),
            passes: 0,
            current: 0,
            cur_max: f64::MIN,
            cur_min: f64::MAX,
            converged: false,
            peaks: PeakSink::new(slip_force, slip_tol),
        }
    }

    fn envelope(&self, from: usize, to: usize) -> (f64, f64) {
        self.cycles[from..to].iter().fold((f64::MIN, f64::MAX), |(a, b), &(mx, mn)| (a.max(mx), b.min(mn)))
    }

    fn close_cycle(&mut self) {
        self.cycles.push((self.cur_max, self.cur_min));
        self.cur_max = f64::MIN;
        self.cur_min = f64::MAX;
        let n = self.cycles.len();
        let w = self.plan.window_cycles as usize;
        if n >= (self.plan.min_cycles as usize).max(2 * w) {
            let (a_max, a_min) = self.envelope(n - w, n);
            let (b_max, b_min) = self.envelope(n - 2 * w, n - w);
            let scale = a_max.abs().max(a_min.abs()).max(f64::MIN_POSITIVE);
            let change = (a_max - b_max).abs().max((a_min - b_min).abs()) / scale;
            self.changes.push(change);
            let tol = self.plan.rel_tol;
            // distance to the limit if the changes keep shrinking by r per window:
            // change · (r + r² + …) = change · r/(1 − r); r from this window's change and the
            // change one window earlier
            let j = self.changes.len();
            let m = (10 * w).min(j - 1);
            let pass = change <= tol
                && (change == 0.0
                    || m >= w && {
                        // the ratio per window, measured over m cycles (a short baseline makes it
                        // noisy, and the tail estimate divides by 1 − r)
                        let r = (change / self.changes[j - 1 - m]).powf(w as f64 / m as f64);
                        if r < 1.0 {
                            change * r / (1.0 - r) <= tol
                        } else {
                            // not shrinking: integration noise, which is fine well below tol
                            change <= 0.1 * tol
                        }
                    });
            self.passes = if pass { self.passes + 1 } else { 0 };
            // three consecutive tests: a change passing through zero (the max and min envelopes
            // drifting in opposite phases) passes one test, not three
            self.converged = self.passes >= 3;
        }
    }

    fn point(&mut self, t: f64, u: f64) {
        let k = (t / self.period).floor() as usize;
        // a record exactly on a cycle boundary belongs to both cycles
        while self.current < k {
            if (t - k as f64 * self.period).abs() <= 1e-12 * self.period {
                self.cur_max = self.cur_max.max(u);
                self.cur_min = self.cur_min.min(u);
            }
            self.close_cycle();
            self.current += 1;
        }
        self.cur_max = self.cur_max.max(u);
        self.cur_min = self.cur_min.min(u);
    }
}

impl Sink for CycleSink {
    fn record(&mut self, o: &Observation) {
        self.peaks.record(o);
        self.point(o.t, o.disp);
    }
    fn extremum(&mut self, t: f64, u: f64) {
        self.peaks.extremum(t, u);
        self.point(t, u);
    }
    fn done(&self) -> bool {
        self.converged
    }
}

/// A steady state (or the best estimate when the cap was hit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steady {
    /// max |u| over the last `window` cycles, m.
    pub amplitude_m: f64,
    /// Half the peak-to-peak u over the last `window` cycles, m.
    pub half_peak_to_peak_m: f64,
    /// Forcing cycles run.
    pub cycles: u32,
    /// Did the envelope settle before the cap?
    pub converged: bool,
    /// Largest |damper force| over the run, N.
    pub max_damper_force_n: f64,
    /// Slip episodes over the run.
    pub slip_count: u64,
    /// Work and energy of the run.
    pub stats: RunStats,
}

/// Run `case` (its excitation must be harmonic; its `t_end_s` is ignored) to a steady state.
/// `slip_tol` is the relative distance to f_s that counts as slipping.
pub fn steady_state(case: &Case<'_>, plan: &SteadyPlan, slip_tol: f64) -> Result<Steady, SolveError> {
    let Excitation::Harmonic(h) = case.excitation else {
        return Err(SolveError::BadSetting { name: "excitation", value: 0.0, expected: "a harmonic force" });
    };
    let period = h.period();
    let mut sink = CycleSink::new(period, *plan, case.damper.slip_force_n, slip_tol);
    let run = Case {
        t_end_s: plan.max_cycles as f64 * period,
        excitation: Excitation::Harmonic(h.with_step_grid(GRID_PER_CYCLE)),
        ..*case
    };
    let stats = solvers::simulate(&run, &mut sink)?;
    if !sink.converged {
        // the run ended on the cap: close the last cycle if it is complete
        if sink.cycles.len() < plan.max_cycles as usize && sink.cur_max > f64::MIN {
            sink.close_cycle();
        }
    }
    let n = sink.cycles.len();
    let w = (plan.window_cycles as usize).min(n).max(1);
    if n == 0 {
        return Err(SolveError::Diverged { t: 0.0, what: "no complete forcing cycle" });
    }
    let (mx, mn) = sink.envelope(n - w, n);
    Ok(Steady {
        amplitude_m: mx.abs().max(mn.abs()),
        half_peak_to_peak_m: 0.5 * (mx - mn),
        cycles: n as u32,
        converged: sink.converged,
        max_damper_force_n: sink.peaks.max_damper_force,
        slip_count: sink.peaks.slip_count,
        stats,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use models::linear::steady_amplitude;
    use models::{DamperSpec, Frame, Harmonic};
    use solvers::Integrator;

    #[test]
    fn the_bare_frame_settles_on_the_closed_form_and_stops_early() {
        let plan = SteadyPlan { rel_tol: 1e-8, window_cycles: 3, min_cycles: 10, max_cycles: 5000 };
        for beta in [0.3, 1.0, 3.0] {
            let frame = Frame::new(1.0, 10.0 / beta, 0.05).expect("valid");
            let h = Harmonic::new(1.0, 10.0).expect("valid");
            let case = Case {
                frame,
                damper: DamperSpec::elastic(),
                excitation: Excitation::Harmonic(h),
                t_end_s: 1.0,
                integrator: Integrator::Exact { max_step_s: None },
            };
            let s = steady_state(&case, &plan, 1e-9).expect("runs");
            let x = steady_amplitude(&frame, 1.0, 10.0);
            assert!(s.converged && s.cycles < 5000, "beta {beta}: {} cycles", s.cycles);
            assert!((s.amplitude_m - x).abs() < 1e-6 * x, "beta {beta}: {} vs {x}", s.amplitude_m);
            assert!((s.half_peak_to_peak_m - x).abs() < 1e-6 * x);
        }
    }

    /// Feed the sink one cycle with envelope (a, −b).
    fn feed(sink: &mut CycleSink, n: usize, a: f64, b: f64) {
        let t = sink.period;
        sink.point((n as f64 + 0.25) * t, a);
        sink.point((n as f64 + 0.75) * t, -b);
    }

    #[test]
    fn a_slowly_settling_envelope_is_followed_to_its_limit() {
        // envelope 1 + 0.01 r^n, r = 0.999 a cycle (a creep of 1000 cycles' time constant): the
        // change over a 3-cycle window falls below 1e-6 when the distance is still 3.3e-4; the
        // tail test must wait until the distance itself is below the tolerance
        let plan = SteadyPlan { rel_tol: 1e-6, window_cycles: 3, min_cycles: 10, max_cycles: 100_000 };
        let mut sink = CycleSink::new(1.0, plan, 1.0, 1e-9);
        let r: f64 = 0.999;
        let mut n = 0;
        while !sink.converged && n < 100_000 {
            let a = 1.0 + 0.01 * r.powi(n as i32);
            feed(&mut sink, n, a, a);
            n += 1;
        }
        feed(&mut sink, n, 1.0, 1.0); // closes the last cycle
        let distance = 0.01 * r.powi(n as i32 - 1);
        assert!(sink.converged, "never converged");
        assert!(distance <= 2e-6, "stopped after {n} cycles, {distance:e} from the limit");
        // and not absurdly late: the distance reaches 1e-6 at n = ln(1e-4)/ln(r) ≈ 9200
        assert!(n < 11_000, "{n} cycles");
    }

    #[test]
    fn an_envelope_that_only_jitters_below_the_tolerance_passes() {
        // integration noise of 2e-8 (relative) on a settled envelope: no trend to extrapolate
        let plan = SteadyPlan { rel_tol: 1e-6, window_cycles: 3, min_cycles: 10, max_cycles: 100_000 };
        let mut sink = CycleSink::new(1.0, plan, 1.0, 1e-9);
        let mut x: u64 = 12345;
        let mut n = 0;
        while !sink.converged && n < 10_000 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let jitter = ((x >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 4e-8;
            feed(&mut sink, n, 1.0 + jitter, 1.0 - jitter);
            n += 1;
        }
        assert!(sink.converged && n < 200, "{n} cycles");
    }

    #[test]
    fn the_cap_marks_the_row_unconverged() {
        let plan = SteadyPlan { rel_tol: 1e-12, window_cycles: 3, min_cycles: 6, max_cycles: 8 };
        let frame = Frame::new(1.0, 1.0, 0.01).expect("valid");
        let case = Case {
            frame,
            damper: DamperSpec::elastic(),
            excitation: Excitation::Harmonic(Harmonic::new(1.0, 10.0).expect("valid")),
            t_end_s: 1.0,
            integrator: Integrator::Exact { max_step_s: None },
        };
        let s = steady_state(&case, &plan, 1e-9).expect("runs");
        assert!(!s.converged);
        assert_eq!(s.cycles, 8);
    }
}
