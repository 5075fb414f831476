//! The steady-state amplitude under a harmonic force, from rest.
//!
//! A run starts at rest with the damper unslipped and the force applied from t = 0 (a slider
//! that slips only in the start-up transient keeps a frozen offset: the start is part of the
//! definition), on a step grid of [`GRID_PER_CYCLE`] instants a cycle, and stops when the
//! displacement envelope's *distance to its limit* is below `rel_tol` (the stopping rule:
//! `cycles`). Near the limit, the cycle-end states are extrapolated to the fixed point of their
//! fitted linear cycle map (`extrapolate`), so slow modes cost tens of cycles, not thousands.
//! The reported envelope is always simulated, never extrapolated.
//! `docs/performance.md` (section "Steady states") holds what was tried and measured on the way here.

mod cycles;
mod extrapolate;
mod linalg;

use cycles::CycleSink;
use models::DamperKind;
use solvers::{Case, Excitation, Integrator, RunStats, SolveError};
use study::SteadyPlan;

/// Instants a forcing cycle on which adaptive steps must end: every cycle is then sampled the
/// same way, so the numerical steady state is periodic and the envelope does not jitter at the
/// integrator's tolerance (without the grid, rows at β ≈ 2–3 never passed the test). 32 is
/// finer than the steps the smooth phases take anyway.
const GRID_PER_CYCLE: u32 = 32;

/// The integrator of a steady-state run when the config names none: for the regularised
/// models DOPRI5/RODAS4 switching (stiff only while slipping; most cycles are smooth) at
/// [`steady_rtol`], else the model's accurate default.
pub fn default_integrator(kind: DamperKind, rel_tol: f64) -> Integrator {
    if kind.is_regularised() {
        Integrator::Auto { rtol: steady_rtol(kind, rel_tol) }
    } else {
        solvers::default_integrator(kind)
    }
}

/// The integrator tolerance of a regularised model's steady-state runs for the test tolerance
/// `rel_tol`: the integrator's error must sit below what the test measures (it extrapolates
/// from the changes per window). friction_only near resonance needs a tenth of it, the
/// assembly a third (`docs/performance.md` has the measurements).
pub fn steady_rtol(kind: DamperKind, rel_tol: f64) -> f64 {
    if kind == DamperKind::FrictionOnly { rel_tol / 10.0 } else { rel_tol / 3.0 }
}

/// A steady state (or the best estimate when the cap was hit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steady {
    /// max |u| over the last `window` cycles, m.
    pub amplitude_m: f64,
    /// Half the peak-to-peak u over the last `window` cycles, m.
    pub half_peak_to_peak_m: f64,
    /// Forcing cycles integrated (cycles skipped by extrapolations not counted).
    pub cycles: u32,
    /// Poincaré extrapolations made.
    pub jumps: u32,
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
    sink.jump_while_slipping = case.damper.kind.is_regularised();
    let run = Case {
        t_end_s: plan.max_cycles as f64 * period,
        excitation: Excitation::Harmonic(h.with_step_grid(GRID_PER_CYCLE)),
        ..*case
    };
    let stats = solvers::simulate(&run, &mut sink)?;
    if !sink.converged {
        // the run ended on the cap: close the last cycle if it is complete
        if sink.cycles_run() < plan.max_cycles as usize && sink.cur_max > f64::MIN {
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
        cycles: sink.cycles_run() as u32,
        jumps: sink.jumps,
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

    #[test]
    fn steady_runs_default_to_switching_at_a_fraction_of_the_test_tolerance() {
        use models::DamperKind as K;
        assert_eq!(default_integrator(K::FrictionOnly, 1e-6), Integrator::Auto { rtol: 1e-7 });
        assert_eq!(default_integrator(K::DamperAssembly, 1e-6), Integrator::Auto { rtol: 1e-6 / 3.0 });
        assert_eq!(default_integrator(K::ElastoPlastic, 1e-6), solvers::default_integrator(K::ElastoPlastic));
    }

    #[test]
    fn the_bare_frame_settles_on_the_closed_form_and_stops_early() {
        let plan = SteadyPlan {
            rel_tol: 1e-8,
            window_cycles: 3,
            min_cycles: 10,
            max_cycles: 5000,
            extrapolate: true,
        };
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

    /// The steady state of one frequency-response row (λ = 10 rad/s, A = 1 N, ξ = 0.05,
    /// α = 100 s/m, `auto` at `rtol`), with the stopping rule at `rel_tol`.
    fn row(
        kind: models::DamperKind,
        (beta, tau): (f64, f64),
        rel_tol: f64,
        rtol: f64,
        extrapolate: bool,
    ) -> Steady {
        let plan = SteadyPlan { rel_tol, window_cycles: 3, min_cycles: 6, max_cycles: 20_000, extrapolate };
        let case = Case {
            frame: Frame::new(1.0, 10.0 / beta, 0.05).expect("valid"),
            damper: DamperSpec { kind, gamma2: 1.0, slip_force_n: tau * 9.81, alpha_s_per_m: 100.0 },
            excitation: Excitation::Harmonic(Harmonic::new(1.0, 10.0).expect("valid")),
            t_end_s: 1.0,
            integrator: Integrator::Auto { rtol },
        };
        steady_state(&case, &plan, 0.05).expect("runs")
    }

    #[test]
    fn a_row_far_below_resonance_stops_soon_and_on_its_limit() {
        let kind = models::DamperKind::DamperAssembly;
        let s = row(kind, (0.1, 0.08), 1e-6, 1e-6 / 3.0, true);
        let tight = row(kind, (0.1, 0.08), 1e-9, 1e-10, false);
        // 10 cycles (without the round-off branch: 30)
        assert!(s.converged && s.cycles <= 11, "{} cycles", s.cycles);
        let err = (s.amplitude_m / tight.amplitude_m - 1.0).abs();
        assert!(err < 1e-6, "{} vs {}: {err:e}", s.amplitude_m, tight.amplitude_m);
    }

    #[test]
    fn a_regularised_slider_near_its_slip_force_may_jump() {
        // friction_only far above resonance: the slider's force stays above half its slip
        // force, and without jumps the slow approach took 838 cycles; its cycle map is smooth,
        // so the fit may be used there (not so elasto_plastic's, which switches at a slip)
        let kind = models::DamperKind::FrictionOnly;
        let s = row(kind, (10.0, 0.14), 1e-6, 1e-7, true);
        let tight = row(kind, (10.0, 0.14), 1e-9, 1e-10, false);
        assert!(s.max_damper_force_n > 0.5 * 0.14 * 9.81, "the case should be near its slip force");
        assert!(s.converged && s.cycles < 100 && s.jumps >= 1, "{} cycles, {} jumps", s.cycles, s.jumps);
        let err = (s.amplitude_m / tight.amplitude_m - 1.0).abs();
        assert!(err < 1e-6, "{} vs {} ({} cycles): {err:e}", s.amplitude_m, tight.amplitude_m, tight.cycles);
    }

    #[test]
    fn a_row_at_its_limit_to_round_off_passes_the_test() {
        // elasto_plastic far above resonance never slips: the exact integrator's jump lands on
        // the periodic state, and the envelope's changes are round-off in a repeating pattern
        // (2e-15, 6e-15, 1e-14, 9e-15, …) whose ratios are neither a clean decay nor growth.
        // With only those two branches the row ran to the cap of 10 000 cycles.
        let plan = SteadyPlan {
            rel_tol: 1e-6,
            window_cycles: 3,
            min_cycles: 6,
            max_cycles: 10_000,
            extrapolate: true,
        };
        let beta = 9.232325452886464;
        let case = Case {
            frame: Frame::new(1.0, 10.0 / beta, 0.05).expect("valid"),
            damper: DamperSpec {
                kind: models::DamperKind::ElastoPlastic,
                gamma2: 0.5,
                slip_force_n: 0.06 * 9.81,
                alpha_s_per_m: 100.0,
            },
            excitation: Excitation::Harmonic(Harmonic::new(1.0, 10.0).expect("valid")),
            t_end_s: 1.0,
            integrator: Integrator::Exact { max_step_s: None },
        };
        let s = steady_state(&case, &plan, 1e-9).expect("runs");
        assert!(s.converged && s.cycles < 100 && s.jumps >= 1, "{} cycles, {} jumps", s.cycles, s.jumps);
    }

    #[test]
    fn the_cap_marks_the_row_unconverged() {
        let plan =
            SteadyPlan { rel_tol: 1e-12, window_cycles: 3, min_cycles: 6, max_cycles: 8, extrapolate: true };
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
