//! The energy account over a run (`EnergyHistorySink`), for every integrator: on the bare
//! frame under a sine it is held to the closed-form motion (stored energy from the textbook
//! (u, u̇), input and viscous work by a fine quadrature of it); with a damper, every point must
//! balance and the last must be the run's final account; and keeping it changes nothing.

use models::linear::harmonic_from_rest;
use models::{DamperKind, DamperSpec, EnergyAccount, Frame, Harmonic};
use solvers::{Case, EnergyHistorySink, Excitation, Integrator, Pair, PeakSink, simulate};

const AMP: f64 = 1.0;
const LAMBDA: f64 = 0.4;
const T_END: f64 = 100.0;

fn every_integrator() -> [(Integrator, f64); 8] {
    // (integrator, relative tolerance against the closed form)
    [
        (Integrator::Exact { max_step_s: None }, 1e-12),
        (Integrator::Rk4 { dt_s: 0.01 }, 2e-9),
        (Integrator::Dopri5 { rtol: 1e-8 }, 2e-6),
        (Integrator::Rodas4 { rtol: 1e-8 }, 2e-6),
        (Integrator::Rodas3 { rtol: 1e-8 }, 2e-6),
        (Integrator::Ros3 { rtol: 1e-8 }, 2e-6),
        (Integrator::Auto { rtol: 1e-8 }, 2e-6),
        (Integrator::Newmark { dt_s: 0.002 }, 1e-5),
    ]
}

fn case(kind: DamperKind, integrator: Integrator) -> Case<'static> {
    let frame = Frame::new(1.0, 1.0, 0.05).expect("valid frame");
    let damper = DamperSpec { kind, gamma2: 100.0, slip_force_n: 0.4, alpha_s_per_m: 100.0 };
    let load = Harmonic::new(AMP, LAMBDA).expect("valid load");
    Case { frame, damper, excitation: Excitation::Harmonic(load), t_end_s: T_END, integrator }
}

fn energy_history(case: &Case<'_>, interval: f64) -> (Vec<(f64, EnergyAccount)>, EnergyAccount) {
    let mut sink = EnergyHistorySink::new(interval);
    let stats = simulate(case, &mut sink).unwrap_or_else(|e| panic!("{case:?}: {e}"));
    (sink.finish(), stats.energy)
}

/// ∫ g over [a, b] by composite Simpson with panels of at most 1 ms.
fn simpson(g: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let n = (2.0 * ((b - a) / 2e-3).ceil()).max(2.0) as usize;
    let h = (b - a) / n as f64;
    let inner: f64 = (1..n).map(|i| g(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 }).sum();
    h / 3.0 * (g(a) + inner + g(b))
}

#[test]
fn the_bare_frames_energy_history_is_the_closed_forms_for_every_integrator() {
    let frame = Frame::new(1.0, 1.0, 0.05).expect("valid frame");
    let (m, c, k) = (frame.mass(), frame.damping(), frame.stiffness());
    let vel = |t: f64| harmonic_from_rest(&frame, AMP, LAMBDA, t).1;
    for (integrator, tol) in every_integrator() {
        let (points, _) = energy_history(&case(DamperKind::Elastic, integrator), 0.5);
        assert!(points.len() > 150, "{integrator}: {} points for 100 s at 0.5 s", points.len());
        assert_eq!(points[0].0, 0.0, "{integrator}: starts at rest");
        let (mut input, mut viscous, mut prev, mut worst) = (0.0, 0.0, 0.0, 0.0f64);
        let scale = points.iter().map(|(_, e)| e.input.abs()).fold(0.0, f64::max);
        for &(t, e) in &points {
            input += simpson(|s| AMP * (LAMBDA * s).sin() * vel(s), prev, t);
            viscous += simpson(|s| c * vel(s) * vel(s), prev, t);
            prev = t;
            let (u, v) = harmonic_from_rest(&frame, AMP, LAMBDA, t);
            let stored = 0.5 * m * v * v + 0.5 * k * u * u;
            for (what, got, want) in [
                ("stored", e.kinetic + e.strain, stored),
                ("input", e.input, input),
                ("viscous", e.viscous, viscous),
            ] {
                let err = (got - want).abs() / scale;
                worst = worst.max(err);
                assert!(err <= tol, "{integrator} at t = {t}: {what} {got} against {want} (error {err:.1e})");
            }
            assert_eq!(e.damper, 0.0, "{integrator}: no damper, no dissipation");
        }
        println!("{integrator}: worst relative error {worst:.1e} over {} points", points.len());
    }
}

#[test]
fn with_a_damper_every_point_balances_and_the_last_is_the_final_account() {
    let models = [
        (DamperKind::ElastoPlastic, Integrator::Exact { max_step_s: None }, 1e-10),
        (DamperKind::Coulomb, Integrator::Exact { max_step_s: None }, 1e-10),
        (DamperKind::ElastoPlastic, Integrator::Newmark { dt_s: 0.002 }, 1e-4),
        (DamperKind::DamperAssembly, Integrator::Rodas4 { rtol: 1e-6 }, 1e-4),
        (DamperKind::FrictionOnly, Integrator::Rodas4 { rtol: 1e-6 }, 1e-4),
        (DamperKind::FrictionOnly, Integrator::Rk4 { dt_s: 0.005 }, 1e-4),
        (DamperKind::DamperAssembly, Integrator::Auto { rtol: 1e-6 }, 1e-4),
    ];
    for (kind, integrator, tol) in models {
        let (points, last) = energy_history(&case(kind, integrator), 0.25);
        let end = points.last().expect("points");
        assert_eq!(end.0, T_END, "{kind} {integrator}: the last point is the run's end");
        assert_eq!(end.1, last, "{kind} {integrator}: the last point is the final account");
        let scale = last.input;
        assert!(last.damper > 0.1 * scale, "{kind} {integrator}: the damper takes a share ({last:?})");
        for w in points.windows(2) {
            assert!(w[1].0 > w[0].0, "{kind} {integrator}: time order");
            assert!(w[1].0 - w[0].0 < 0.25 + 1.0, "{kind} {integrator}: gaps follow the interval");
            assert!(w[1].1.damper >= w[0].1.damper, "{kind} {integrator}: dissipation never decreases");
        }
        for (t, e) in &points {
            let r = e.residual() / scale;
            assert!(r.abs() <= tol, "{kind} {integrator} at t = {t}: residual {r:.1e}");
        }
    }
}

#[test]
fn keeping_the_energy_history_does_not_change_the_run() {
    for (kind, integrator) in [
        (DamperKind::ElastoPlastic, Integrator::Exact { max_step_s: None }),
        (DamperKind::DamperAssembly, Integrator::Rodas4 { rtol: 1e-6 }),
        (DamperKind::DamperAssembly, Integrator::Dopri5 { rtol: 1e-6 }),
        (DamperKind::FrictionOnly, Integrator::Rk4 { dt_s: 0.01 }),
        (DamperKind::ElastoPlastic, Integrator::Newmark { dt_s: 0.01 }),
    ] {
        let c = case(kind, integrator);
        let mut alone = PeakSink::new(0.4, 1e-9);
        let a = simulate(&c, &mut alone).expect("runs");
        let (mut peaks, mut energy) = (PeakSink::new(0.4, 1e-9), EnergyHistorySink::new(0.1));
        let b = simulate(&c, &mut Pair(&mut peaks, &mut energy)).expect("runs");
        assert_eq!((a.energy, a.work), (b.energy, b.work), "{kind} {integrator}");
        assert_eq!(
            (alone.peak_disp, alone.peak_time, alone.slip_count),
            (peaks.peak_disp, peaks.peak_time, peaks.slip_count),
            "{kind} {integrator}"
        );
    }
}
