//! The steady-state amplitude under a harmonic force, from rest.
//!
//! The run starts at rest with the damper unslipped and the force applied from t = 0 (the
//! start is part of the definition: a slider that slips only in the start-up transient keeps a
//! frozen offset). It stops as soon as the displacement envelope of the last `window` forcing
//! cycles agrees with that of the `window` cycles before, to `rel_tol` — comparing windows
//! rather than single cycles also settles sub-harmonic responses — or after `max_cycles`
//! cycles, when the result is marked unconverged.
//!
//! **Known limitation** (measured 2026-12, not fixed): the test bounds the change per window,
//! not the distance to the limit. Where the transient decays slowly — high β (ω = λ/β small,
//! viscous decay rate ξω) with the regularised slider's creep relaxing over tens of forcing
//! cycles — the change per window falls below `rel_tol` long before the amplitude has settled:
//! damper_assembly at β = 10, γ² = 0.25 stops after 413–1443 cycles with amplitudes 2e-4 to
//! 2.5e-3 (relative) off the value a 1e-9 test reaches after 1295–6111 cycles; rows with
//! β ≤ 1.5 agree to 1e-5. A geometric tail estimate (change × r/(1 − r), r the ratio of
//! successive window changes) would bound the distance, but needs integrator noise well below
//! `rel_tol` to estimate r, and several times more cycles at high β.

use models::Observation;
use pipeline::SteadyPlan;
use solvers::{Case, Excitation, PeakSink, RunStats, Sink, SolveError};

/// Per-cycle envelope and the stopping rule.
struct CycleSink {
    period: f64,
    plan: SteadyPlan,
    /// (max u, min u) of each completed cycle
    cycles: Vec<(f64, f64)>,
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
            let tol = self.plan.rel_tol * scale;
            self.converged = (a_max - b_max).abs() <= tol && (a_min - b_min).abs() <= tol;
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
    let run = Case { t_end_s: plan.max_cycles as f64 * period, ..*case };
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
