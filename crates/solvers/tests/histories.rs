//! Histories sampled at output instants, the exact integrators' energy account, and the slip
//! count: each held to something the sampling, the quadrature or the counter did not produce
//! (the linear closed form, the same motion integrated on another grid, energy balance,
//! the steady cycle's closed-form work, Den Hartog's two slips a cycle).

mod common;

use models::linear::{harmonic_from_rest, steady_amplitude};
use models::{DamperKind, DamperSpec, Frame, GroundMotion, Harmonic, Observation};
use solvers::{Case, Excitation, HistorySink, Integrator, Pair, PeakSink, Sink, simulate};

fn damper(kind: DamperKind, gamma2: f64, f_s: f64) -> DamperSpec {
    DamperSpec { kind, gamma2, slip_force_n: f_s, alpha_s_per_m: 100.0 }
}

fn harmonic_case(
    frame: Frame,
    d: DamperSpec,
    amp: f64,
    lambda: f64,
    t_end: f64,
    i: Integrator,
) -> Case<'static> {
    let h = Harmonic::new(amp, lambda).expect("valid load");
    Case { frame, damper: d, excitation: Excitation::Harmonic(h), t_end_s: t_end, integrator: i }
}

fn sampled(case: &Case<'_>, interval: f64) -> Vec<Observation> {
    let mut h = HistorySink::new(interval);
    simulate(case, &mut h).unwrap_or_else(|e| panic!("{case:?}: {e}"));
    h.finish()
}

/// The points of a history that are samples: at whole multiples of `interval`.
fn on_grid(points: &[Observation], interval: f64) -> Vec<Observation> {
    points
        .iter()
        .filter(|o| {
            let k = (o.t / interval).round();
            k > 0.0 && o.t == k * interval
        })
        .copied()
        .collect()
}

#[test]
fn an_exact_history_is_the_closed_form_at_every_sample() {
    // the bare frame under a sine: the textbook solution at each output instant
    let frame = Frame::new(1.0, 1.0, 0.05).expect("valid");
    let (amp, lambda, dt) = (1.0, 0.4, 0.02);
    let case = harmonic_case(
        frame,
        damper(DamperKind::Elastic, 0.0, 1.0),
        amp,
        lambda,
        100.0,
        Integrator::Exact { max_step_s: None },
    );
    let pts = sampled(&case, dt);
    let samples = on_grid(&pts, dt);
    assert!(samples.len() >= 4999, "{} samples of 5000", samples.len());
    let scale = steady_amplitude(&frame, amp, lambda);
    for o in &samples {
        let (u, v) = harmonic_from_rest(&frame, amp, lambda, o.t);
        assert!((o.disp - u).abs() < 1e-12 * scale && (o.vel - v).abs() < 1e-12 * scale, "{o:?}: {u} {v}");
    }
    assert!(pts.windows(2).all(|w| w[0].t <= w[1].t), "time order");
}

#[test]
fn an_exact_history_of_a_slider_is_the_motion_on_any_grid() {
    // the grid's step ends are the motion at those instants (the exact integrator lands on
    // them); the samples of a run on another grid, from the closed form in between, must agree
    let frame = Frame::new(1.0, 1.0, 0.05).expect("valid");
    let dt = 0.05;
    for (kind, gamma2) in [(DamperKind::ElastoPlastic, 1.0), (DamperKind::Coulomb, 0.0)] {
        let d = damper(kind, gamma2, 0.4);
        let on_steps = harmonic_case(frame, d, 1.0, 0.4, 100.0, Integrator::Exact { max_step_s: Some(dt) });
        let reference = on_grid(&sampled(&on_steps, 0.0), dt);
        assert!(reference.len() >= 1999, "{kind}: {} step ends", reference.len());
        let coarse = harmonic_case(frame, d, 1.0, 0.4, 100.0, Integrator::Exact { max_step_s: Some(0.37) });
        let pts = sampled(&coarse, dt);
        let samples = on_grid(&pts, dt);
        let mut checked = 0;
        for r in &reference {
            // both grids put t = kΔ on the same float only where k Δ rounds alike; compare those
            if let Some(s) = samples.iter().find(|s| s.t == r.t) {
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-11 * (1.0 + b.abs());
                assert!(
                    close(s.disp, r.disp)
                        && close(s.vel, r.vel)
                        && close(s.damper_force, r.damper_force)
                        && close(s.slip, r.slip)
                        && close(s.slip_vel, r.slip_vel),
                    "{kind} at {}: sampled {s:?}, step end {r:?}",
                    r.t
                );
                checked += 1;
            }
        }
        assert!(checked > 1900, "{kind}: {checked} instants compared");
        // a jump of the damper force is drawn as a jump: both sides at one instant
        if kind == DamperKind::Coulomb {
            let jumps = pts
                .windows(2)
                .filter(|w| w[0].t == w[1].t && (w[0].damper_force - w[1].damper_force).abs() > 0.5 * 0.4)
                .count();
            assert!(jumps >= 10, "{kind}: {jumps} drawn jumps");
        }
        assert!(pts.windows(2).all(|w| w[0].t <= w[1].t), "{kind}: time order");
    }
}

#[test]
fn interpolated_samples_are_as_accurate_as_the_steps() {
    // the adaptive methods' samples come from their interpolant: on the bare frame their error
    // against the closed form must stay at the size of the step ends' error
    let frame = Frame::new(1.0, 1.0, 0.05).expect("valid");
    let d = damper(DamperKind::Elastic, 0.0, 1.0);
    let err = |pts: &[Observation]| {
        pts.iter().map(|o| (o.disp - harmonic_from_rest(&frame, 1.0, 0.4, o.t).0).abs()).fold(0.0, f64::max)
            / steady_amplitude(&frame, 1.0, 0.4)
    };
    for integ in [
        Integrator::Rk4 { dt_s: 0.05 },
        Integrator::Dopri5 { rtol: 1e-6 },
        Integrator::Rodas4 { rtol: 1e-6 },
        Integrator::Ros3 { rtol: 1e-6 },
        Integrator::Auto { rtol: 1e-6 },
        Integrator::Newmark { dt_s: 0.01 },
    ] {
        let case = harmonic_case(frame, d, 1.0, 0.4, 100.0, integ);
        let steps = sampled(&case, 0.0);
        let samples = on_grid(&sampled(&case, 0.02), 0.02);
        assert!(samples.len() >= 4999, "{integ:?}: {}", samples.len());
        let (e_steps, e_samples) = (err(&steps), err(&samples));
        println!("{integ:?}: step ends {e_steps:.2e}, samples {e_samples:.2e}");
        assert!(e_samples <= 2.0 * e_steps + 1e-9, "{integ:?}: samples {e_samples:e} vs steps {e_steps:e}");
    }
}

#[test]
fn sampling_does_not_change_the_run() {
    // a history sink asks for instants; the integrator's steps, and so every result, stay as
    // they were
    let frame = Frame::new(1.0, 1.0, 0.05).expect("valid");
    for (kind, integ) in [
        (DamperKind::ElastoPlastic, Integrator::Exact { max_step_s: None }),
        (DamperKind::Coulomb, Integrator::Exact { max_step_s: None }),
        (DamperKind::FrictionOnly, Integrator::Rodas4 { rtol: 1e-6 }),
        (DamperKind::DamperAssembly, Integrator::Rodas4 { rtol: 1e-6 }),
        (DamperKind::DamperAssembly, Integrator::Dopri5 { rtol: 1e-6 }),
    ] {
        let case = harmonic_case(frame, damper(kind, 1.0, 0.4), 1.0, 0.4, 100.0, integ);
        let mut alone = PeakSink::new(0.4, if kind.is_regularised() { 0.05 } else { 1e-9 });
        let a = simulate(&case, &mut alone).expect("runs");
        for interval in [0.005, 0.02, 0.3] {
            let mut peak = PeakSink::new(0.4, if kind.is_regularised() { 0.05 } else { 1e-9 });
            let mut hist = HistorySink::new(interval);
            let b = simulate(&case, &mut Pair(&mut hist, &mut peak)).expect("runs");
            // (a history sink asks for every interior extremum, which costs evaluations)
            let key = |r: &solvers::RunStats| (r.work.steps, r.work.rejected, r.work.events, r.energy);
            assert_eq!(key(&a), key(&b), "{kind} {integ:?} at {interval} s");
            assert_eq!(
                (alone.peak_disp, alone.slip_count, alone.accumulated_slip),
                (peak.peak_disp, peak.slip_count, peak.accumulated_slip),
                "{kind} {integ:?} at {interval} s"
            );
        }
    }
}

// ---------------------------------------------------------------- energy

#[test]
fn the_exact_energy_account_closes_to_round_off() {
    // input and viscous work in closed form, dissipation f_s Σ|Δu_p|, stored energy from the
    // state: independent terms, so only exact motion closes the balance
    let rec = common::record();
    let g = GroundMotion::new(1.0, rec.dt_s, &rec.accel_mps2).expect("valid");
    let frame = common::frame();
    let harmonic_frame = Frame::new(1.0, 1.0, 0.05).expect("valid");
    for (kind, gamma2) in
        [(DamperKind::Elastic, 0.0), (DamperKind::ElastoPlastic, 1.0), (DamperKind::Coulomb, 0.0)]
    {
        for max_step in [None, Some(0.003), Some(0.1)] {
            let f_s = common::TAU * common::G_MPS2;
            let integ = Integrator::Exact { max_step_s: max_step };
            let on_record = Case {
                frame,
                damper: damper(kind, gamma2, f_s),
                excitation: Excitation::Ground(g),
                t_end_s: g.duration(),
                integrator: integ,
            };
            let on_sine = harmonic_case(harmonic_frame, damper(kind, gamma2, 0.4), 1.0, 0.4, 100.0, integ);
            for case in [on_record, on_sine] {
                let stats = simulate(&case, &mut PeakSink::default()).expect("runs");
                let r = stats.energy.relative_residual();
                println!("{kind} {max_step:?} {}: residual {r:.1e} of {:e} J", rec.name, stats.energy.input);
                assert!(r.abs() <= 1e-10, "{kind} {max_step:?}: {:?}", stats.energy);
                assert!(stats.energy.input > 0.0);
            }
        }
    }
}

#[test]
fn the_exact_viscous_work_of_a_steady_cycle_is_pi_c_lambda_x_squared() {
    // the bare frame in its steady state dissipates π c λ X² a cycle, all of it viscous, and
    // takes as much from the load
    let frame = Frame::new(2.0, 1.3, 0.05).expect("valid");
    let (amp, lambda) = (0.7, 0.9);
    let period = 2.0 * std::f64::consts::PI / lambda;
    let t1 = 60.0 * period; // the transient has decayed to e^(−ξ ω t) ≈ 1e-9
    let account = |t_end: f64| {
        let case = harmonic_case(
            frame,
            damper(DamperKind::Elastic, 0.0, 1.0),
            amp,
            lambda,
            t_end,
            Integrator::Exact { max_step_s: None },
        );
        simulate(&case, &mut PeakSink::default()).expect("runs").energy
    };
    let (a, b) = (account(t1), account(t1 + period));
    let x = steady_amplitude(&frame, amp, lambda);
    let expected = std::f64::consts::PI * frame.damping() * lambda * x * x;
    for (what, got) in [("viscous", b.viscous - a.viscous), ("input", b.input - a.input)] {
        assert!((got - expected).abs() < 1e-7 * expected, "{what}: {got} vs {expected}");
    }
}

// ---------------------------------------------------------------- slip count

/// Counts the slips the integrator reports, and keeps when they started.
#[derive(Default)]
struct SlipTimes(Vec<f64>);
impl Sink for SlipTimes {
    fn record(&mut self, _o: &Observation) {}
    fn slip_started(&mut self, t: f64) {
        self.0.push(t);
    }
}

#[test]
fn the_exact_slip_count_does_not_depend_on_the_grid() {
    let rec = common::record();
    let g = GroundMotion::new(1.0, rec.dt_s, &rec.accel_mps2).expect("valid");
    let f_s = common::TAU * common::G_MPS2;
    for (kind, gamma2) in [(DamperKind::ElastoPlastic, 1.0), (DamperKind::Coulomb, 0.0)] {
        let counts: Vec<(u64, u64)> = [None, Some(0.002), Some(0.0037), Some(0.05)]
            .into_iter()
            .map(|max_step_s| {
                let case = Case {
                    frame: common::frame(),
                    damper: damper(kind, gamma2, f_s),
                    excitation: Excitation::Ground(g),
                    t_end_s: g.duration(),
                    integrator: Integrator::Exact { max_step_s },
                };
                let mut peak = PeakSink::new(f_s, 1e-9);
                let mut slips = SlipTimes::default();
                simulate(&case, &mut Pair(&mut slips, &mut peak)).expect("runs");
                (peak.slip_count, slips.0.len() as u64)
            })
            .collect();
        println!("{kind} on {}: {counts:?}", rec.name);
        assert!(counts[0].0 > 5, "{kind}: {counts:?}");
        assert!(counts.iter().all(|&c| c == (counts[0].0, counts[0].0)), "{kind}: {counts:?}");
    }
}

#[test]
fn coulomb_slips_twice_a_cycle_in_den_hartogs_steady_state() {
    // without sticking (Den Hartog's non-stop regime) the slider reverses at each extremum:
    // two slips a forcing cycle, no more
    let frame = Frame::new(1.0, 1.0, 0.0).expect("valid");
    for (r, mu) in [(0.6, 0.2), (1.5, 0.3), (3.0, 0.5)] {
        let period = 2.0 * std::f64::consts::PI / r;
        let t_end = 120.0 * period;
        let case = harmonic_case(
            frame,
            damper(DamperKind::Coulomb, 0.0, mu),
            1.0,
            r,
            t_end,
            Integrator::Exact { max_step_s: Some(period / 37.0) },
        );
        let mut slips = SlipTimes::default();
        simulate(&case, &mut slips).expect("runs");
        let late = slips.0.iter().filter(|&&t| t >= t_end - 20.0 * period).count();
        assert_eq!(late, 40, "r={r} mu={mu}: {late} slips in the last 20 cycles");
    }
}

#[test]
fn the_regularised_slip_count_does_not_depend_on_the_output_or_the_step_limit() {
    // the rule reads the force at the integrator's accepted steps only, and the slider's force
    // near f_s is a plateau of many steps: neither an output grid nor a step cap changes it
    let frame = Frame::new(1.0, 1.0, 0.05).expect("valid");
    for (kind, gamma2) in [(DamperKind::FrictionOnly, 0.0), (DamperKind::DamperAssembly, 1.0)] {
        let mut counts = Vec::new();
        for h_max in [f64::INFINITY, 0.1, 0.02] {
            for interval in [0.0, 0.02, 0.5] {
                let cfg = solvers::AdaptiveConfig { rtol: 1e-6, h_max, max_steps: 10_000_000 };
                let mut peak = PeakSink::new(0.4, 0.05);
                let mut hist = HistorySink::new(interval);
                let h = Harmonic::new(1.0, 0.4).expect("valid");
                let d = damper(kind, gamma2, 0.4);
                let mut sink = Pair(&mut hist, &mut peak);
                match kind {
                    DamperKind::FrictionOnly => {
                        let m = models::ode::FrictionOnlyOde::new(&frame, &d).expect("valid");
                        solvers::rosenbrock(solvers::Rodas4, &m, &h, 100.0, cfg, &mut sink)
                            .map(|_| ())
                            .expect("runs");
                    }
                    _ => {
                        let m = models::ode::AssemblySlipRateOde::new(&frame, &d).expect("valid");
                        solvers::rosenbrock(solvers::Rodas4, &m, &h, 100.0, cfg, &mut sink)
                            .map(|_| ())
                            .expect("runs");
                    }
                }
                counts.push(peak.slip_count);
            }
        }
        println!("{kind}: {counts:?}");
        assert!(counts[0] >= 6, "{kind}: {counts:?}");
        assert!(counts.iter().all(|&c| c == counts[0]), "{kind}: {counts:?}");
    }
}
