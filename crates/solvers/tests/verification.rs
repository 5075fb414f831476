//! Verification of every integrator against something it did not produce: textbook closed
//! forms, Den Hartog's Coulomb solution, the no-slip limit, convergence order under step
//! refinement, the α → ∞ limits, energy balance, symmetry and homogeneity, and agreement
//! between independent integrators on the paper's validation case.

use models::den_hartog::{amplitude_ratio_undamped, nonstop_steady_state};
use models::linear::{harmonic_from_rest, ramp_from_rest, steady_amplitude, step_from_rest};
use models::{DamperKind, DamperSpec, Frame, GroundMotion, Harmonic, Observation};
use solvers::{Case, Excitation, HistorySink, Integrator, PeakSink, RunStats, Sink, simulate};

const EXACT: Integrator = Integrator::Exact { max_step_s: None };

fn damper(kind: DamperKind, gamma2: f64, f_s: f64, alpha: f64) -> DamperSpec {
    DamperSpec { kind, gamma2, slip_force_n: f_s, alpha_s_per_m: alpha }
}

fn harmonic(
    frame: Frame,
    d: DamperSpec,
    amp: f64,
    lambda: f64,
    t_end: f64,
    integrator: Integrator,
) -> Case<'static> {
    Case {
        frame,
        damper: d,
        excitation: Excitation::Harmonic(Harmonic::new(amp, lambda).expect("valid load")),
        t_end_s: t_end,
        integrator,
    }
}

fn history(case: &Case<'_>) -> (Vec<Observation>, RunStats) {
    let mut h = HistorySink::new(0.0);
    let stats = simulate(case, &mut h).unwrap_or_else(|e| panic!("{case:?}: {e}"));
    (h.finish(), stats)
}

fn peak(case: &Case<'_>) -> (PeakSink, RunStats) {
    let mut p = PeakSink::new(case.damper.slip_force_n, 1e-9);
    let stats = simulate(case, &mut p).unwrap_or_else(|e| panic!("{case:?}: {e}"));
    (p, stats)
}

/// The paper's validation case (Figs 3–4), τ = 0.4 read as f_s = 0.4 N.
fn validation(kind: DamperKind, integrator: Integrator) -> Case<'static> {
    let frame = Frame::new(1.0, 1.0, 0.05).expect("valid");
    harmonic(frame, damper(kind, 100.0, 0.4, 100.0), 1.0, 0.4, 100.0, integrator)
}

/// Max |u_num − u_closed| over the records, relative to max |u_closed|.
fn error_vs(points: &[Observation], exact: impl Fn(f64) -> (f64, f64)) -> f64 {
    let (mut err, mut scale) = (0.0f64, 0.0f64);
    for o in points {
        let (u, _) = exact(o.t);
        err = err.max((o.disp - u).abs());
        scale = scale.max(u.abs());
    }
    err / scale
}

// ---------------------------------------------------------------- linear frame

#[test]
fn every_integrator_reproduces_the_linear_closed_form() {
    let frame = Frame::new(1.3, 2.0, 0.05).expect("valid");
    let (a, l) = (0.8, 1.3);
    let cases = [
        (EXACT, 1e-11),
        (Integrator::Exact { max_step_s: Some(0.37) }, 1e-11),
        (Integrator::Rk4 { dt_s: 1e-3 }, 1e-9),
        (Integrator::Dopri5 { rtol: 1e-9 }, 1e-7),
        (Integrator::Rodas4 { rtol: 1e-9 }, 1e-7),
        (Integrator::Rodas3 { rtol: 1e-9 }, 1e-7),
        (Integrator::Ros3 { rtol: 1e-9 }, 1e-7),
        (Integrator::Auto { rtol: 1e-9 }, 1e-7),
        (Integrator::Newmark { dt_s: 1e-3 }, 1e-5),
    ];
    for (integ, tol) in cases {
        let (pts, _) = history(&harmonic(frame, DamperSpec::elastic(), a, l, 30.0, integ));
        let e = error_vs(&pts, |t| harmonic_from_rest(&frame, a, l, t));
        assert!(e < tol, "{integ:?}: relative error {e:e} ≥ {tol:e}");
    }
}

#[test]
fn nigam_jennings_is_exact_for_ramp_and_step_input() {
    let frame = Frame::new(2.0, 5.0, 0.03).expect("valid");
    let dt = 0.02;
    // ground acceleration a_g = r t ⇒ force −m r t (a ramp), sampled exactly
    let r = 0.7;
    let ramp: Vec<f64> = (0..500).map(|i| r * i as f64 * dt).collect();
    let g = GroundMotion::new(frame.mass(), dt, &ramp).expect("valid");
    let case = Case {
        frame,
        damper: DamperSpec::elastic(),
        excitation: Excitation::Ground(g),
        t_end_s: 9.9,
        integrator: EXACT,
    };
    let (pts, _) = history(&case);
    let e = error_vs(&pts, |t| ramp_from_rest(&frame, -frame.mass() * r, t));
    assert!(e < 1e-12, "ramp: {e:e}");
    // constant a_g from t = 0: a force step
    let step = vec![-0.3; 500];
    let g = GroundMotion::new(frame.mass(), dt, &step).expect("valid");
    let case = Case { excitation: Excitation::Ground(g), ..case };
    let (pts, _) = history(&case);
    let e = error_vs(&pts, |t| step_from_rest(&frame, 0.3 * frame.mass(), t));
    assert!(e < 1e-12, "step: {e:e}");
}

#[test]
fn elasto_plastic_below_its_slip_force_is_the_stiffened_linear_frame() {
    let frame = Frame::new(1.0, 3.0, 0.05).expect("valid");
    let gamma2 = 2.0;
    let (a, l) = (1.0, 4.0);
    let stiff = frame.stiffened(gamma2);
    // the largest spring force of the linear response, from the closed form
    let peak_u =
        (0..20_000).map(|i| harmonic_from_rest(&stiff, a, l, i as f64 * 1e-3).0.abs()).fold(0.0, f64::max);
    let f_s = 1.01 * gamma2 * frame.stiffness() * peak_u;
    for integ in [EXACT, Integrator::Newmark { dt_s: 1e-3 }] {
        let (pts, _) =
            history(&harmonic(frame, damper(DamperKind::ElastoPlastic, gamma2, f_s, 1.0), a, l, 20.0, integ));
        let e = error_vs(&pts, |t| harmonic_from_rest(&stiff, a, l, t));
        // Newmark's period error (ωh)²/12 accumulates as phase: 2e-5 after 20 s here
        let tol = if integ == EXACT { 1e-11 } else { 1e-4 };
        assert!(e < tol, "{integ:?}: {e:e}");
        assert!(pts.iter().all(|o| o.slip == 0.0), "{integ:?} slipped below f_s");
    }
}

// ---------------------------------------------------------------- Den Hartog

/// Largest and smallest displacement after `from` s, including located interior extrema.
struct RangeSink {
    from: f64,
    max: f64,
    min: f64,
}
impl RangeSink {
    fn new(from: f64) -> Self {
        Self { from, max: f64::MIN, min: f64::MAX }
    }
    fn half(&self) -> f64 {
        0.5 * (self.max - self.min)
    }
}
impl Sink for RangeSink {
    fn record(&mut self, o: &Observation) {
        self.extremum(o.t, o.disp);
    }
    fn extremum(&mut self, t: f64, u: f64) {
        if t >= self.from {
            self.max = self.max.max(u);
            self.min = self.min.min(u);
        }
    }
}

/// Half the peak-to-peak displacement over the last `cycles` forcing periods.
fn steady_half_range(points: &[Observation], t_end: f64, period: f64, cycles: f64) -> f64 {
    let (mx, mn) = points
        .iter()
        .filter(|o| o.t >= t_end - cycles * period)
        .fold((f64::MIN, f64::MAX), |(a, b), o| (a.max(o.disp), b.min(o.disp)));
    0.5 * (mx - mn)
}

fn coulomb_steady(frame: Frame, mu: f64, r: f64, integ: Integrator, kind: DamperKind, alpha: f64) -> f64 {
    let tp = 2.0 * std::f64::consts::PI / r;
    let t_end = 200.0 * tp;
    let (pts, _) = history(&harmonic(frame, damper(kind, 0.0, mu, alpha), 1.0, r, t_end, integ));
    steady_half_range(&pts, t_end, tp, 5.0)
}

#[test]
fn coulomb_matches_den_hartog_without_viscous_damping() {
    let frame = Frame::new(1.0, 1.0, 0.0).expect("valid");
    for (r, mu) in [(0.6, 0.2), (1.5, 0.3), (2.0, 0.4), (3.0, 0.5)] {
        let x_st = 1.0 / frame.stiffness();
        let expected = amplitude_ratio_undamped(r, mu).expect("inside the non-stop region") * x_st;
        let tp = 2.0 * std::f64::consts::PI / r;
        let got = coulomb_steady(
            frame,
            mu,
            r,
            Integrator::Exact { max_step_s: Some(tp / 50.0) },
            DamperKind::Coulomb,
            1.0,
        );
        assert!((got - expected).abs() < 1e-7 * expected, "r={r} mu={mu}: {got} vs Den Hartog {expected}");
    }
}

#[test]
fn coulomb_matches_the_half_cycle_construction_with_viscous_damping() {
    for (r, mu, xi) in [(1.5, 0.3, 0.05), (0.8, 0.3, 0.1), (2.5, 0.2, 0.02)] {
        let frame = Frame::new(1.0, 1.0, xi).expect("valid");
        let expected = nonstop_steady_state(&frame, 1.0, r, mu).expect("non-stop").amplitude_m;
        let tp = 2.0 * std::f64::consts::PI / r;
        let got = coulomb_steady(
            frame,
            mu,
            r,
            Integrator::Exact { max_step_s: Some(tp / 50.0) },
            DamperKind::Coulomb,
            1.0,
        );
        assert!((got - expected).abs() < 1e-7 * expected, "r={r} mu={mu} xi={xi}: {got} vs {expected}");
    }
}

#[test]
fn friction_only_approaches_den_hartog_as_alpha_grows() {
    let (r, mu, xi) = (1.5, 0.3, 0.05);
    let frame = Frame::new(1.0, 1.0, xi).expect("valid");
    let expected = nonstop_steady_state(&frame, 1.0, r, mu).expect("non-stop").amplitude_m;
    let mut errors = Vec::new();
    for alpha in [10.0, 100.0, 1000.0] {
        let got =
            coulomb_steady(frame, mu, r, Integrator::Rodas4 { rtol: 1e-8 }, DamperKind::FrictionOnly, alpha);
        errors.push((got - expected).abs() / expected);
    }
    // the regularisation error falls at least ~3× per decade of α, and is small at α = 1000
    assert!(errors[1] < errors[0] / 3.0 && errors[2] < errors[1] / 3.0, "{errors:?}");
    assert!(errors[2] < 5e-3, "{errors:?}");
}

// ---------------------------------------------------------------- convergence

fn observed_order(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn fixed_step_methods_converge_at_their_order() {
    let frame = Frame::new(1.0, 2.0, 0.05).expect("valid");
    let (a, l, t_end) = (1.0, 1.7, 10.0);
    // max error over the history (a single instant can sit on a zero of the error wave)
    let end_error = |integ: Integrator| {
        let (pts, _) = history(&harmonic(frame, DamperSpec::elastic(), a, l, t_end, integ));
        error_vs(&pts, |t| harmonic_from_rest(&frame, a, l, t))
    };
    let dts = [0.04, 0.02, 0.01, 0.005];
    let rk4: Vec<f64> = dts.iter().map(|&dt| end_error(Integrator::Rk4 { dt_s: dt })).collect();
    let nm: Vec<f64> = dts.iter().map(|&dt| end_error(Integrator::Newmark { dt_s: dt })).collect();
    for p in observed_order(&rk4) {
        assert!((p - 4.0).abs() < 0.3, "RK4 order {p} ({rk4:?})");
    }
    for p in observed_order(&nm) {
        assert!((p - 2.0).abs() < 0.2, "Newmark order {p} ({nm:?})");
    }
}

#[test]
fn rk4_is_fourth_order_on_the_smooth_friction_model_too() {
    // No closed form here: the reference is RODAS4 at rtol 1e-12, a different method.
    let case = |integ| validation(DamperKind::FrictionOnly, integ);
    let t_end = 20.0;
    let end = |integ| {
        let (pts, _) = history(&Case { t_end_s: t_end, ..case(integ) });
        pts.last().expect("records").disp
    };
    let reference = end(Integrator::Rodas4 { rtol: 1e-12 });
    let errors: Vec<f64> =
        [0.02, 0.01, 0.005].iter().map(|&dt| (end(Integrator::Rk4 { dt_s: dt }) - reference).abs()).collect();
    for p in observed_order(&errors) {
        assert!((p - 4.0).abs() < 0.5, "order {p} ({errors:?})");
    }
}

#[test]
fn rosenbrock_methods_converge_at_their_order_at_fixed_steps() {
    // rtol so loose that every step is accepted at h_max: a fixed-step run of each tableau,
    // so the observed order checks the coefficients (ROS3 3, RODAS3 3, RODAS4 4)
    let frame = Frame::new(1.0, 2.0, 0.05).expect("valid");
    let (a, l, t_end) = (1.0, 1.7, 10.0);
    let model = models::ode::ElasticOde::new(&frame);
    let load = Harmonic::new(a, l).expect("valid");
    type Method = fn(
        &models::ode::ElasticOde,
        &Harmonic,
        f64,
        solvers::AdaptiveConfig,
        &mut HistorySink,
    ) -> Result<solvers::OdeRun<2>, solvers::SolveError>;
    let methods: [(&str, Method, f64); 3] = [
        ("ros3", |m, l, t, c, s| solvers::rosenbrock(solvers::Ros3, m, l, t, c, s), 3.0),
        ("rodas3", |m, l, t, c, s| solvers::rosenbrock(solvers::Rodas3, m, l, t, c, s), 3.0),
        ("rodas4", |m, l, t, c, s| solvers::rosenbrock(solvers::Rodas4, m, l, t, c, s), 4.0),
    ];
    for (name, method, order) in methods {
        let errors: Vec<f64> = [0.04, 0.02, 0.01]
            .iter()
            .map(|&h| {
                let cfg = solvers::AdaptiveConfig { rtol: 0.9, h_max: h, max_steps: 1_000_000 };
                let mut sink = HistorySink::new(0.0);
                method(&model, &load, t_end, cfg, &mut sink).expect("runs");
                error_vs(&sink.finish(), |t| harmonic_from_rest(&frame, a, l, t))
            })
            .collect();
        for p in observed_order(&errors) {
            assert!((p - order).abs() < 0.35, "{name}: order {p}, expected {order} ({errors:?})");
        }
    }
}

#[test]
fn the_switching_integrator_uses_both_methods_where_each_belongs() {
    // the validation case slips (stiff) and sticks (not stiff): both methods take steps,
    // and the answer matches RODAS4 alone
    let (p_auto, s_auto) = peak(&validation(DamperKind::DamperAssembly, Integrator::Auto { rtol: 1e-8 }));
    let (p_ro, s_ro) = peak(&validation(DamperKind::DamperAssembly, Integrator::Rodas4 { rtol: 1e-8 }));
    let w = s_auto.work;
    assert!(w.jacobian_evals > 0 && w.jacobian_evals < w.steps, "{w:?}");
    assert!((p_auto.peak_disp - p_ro.peak_disp).abs() < 1e-6 * p_ro.peak_disp);
    assert!(w.rhs_evals < s_ro.work.rhs_evals, "auto {w:?} vs rodas4 {:?}", s_ro.work);
    // the bare frame is never stiff: Dormand–Prince throughout
    let frame = Frame::new(1.0, 2.0, 0.05).expect("valid");
    let (_, s) =
        peak(&harmonic(frame, DamperSpec::elastic(), 1.0, 1.7, 30.0, Integrator::Auto { rtol: 1e-8 }));
    assert_eq!(s.work.jacobian_evals, 0, "{:?}", s.work);
    // a stiff creeping slider (short period, small slip load): Rosenbrock throughout the stiff part
    let frame = Frame::with_period(1.0, 0.05, 0.05).expect("valid");
    let d = damper(DamperKind::DamperAssembly, 5.0, 0.02 * 9.81, 100.0);
    let (_, s) = peak(&harmonic(frame, d, 1.0, 100.0, 2.0, Integrator::Auto { rtol: 1e-6 }));
    assert!(s.work.jacobian_evals > s.work.steps / 2, "{:?}", s.work);
}

#[test]
fn adaptive_error_is_proportional_to_the_tolerance() {
    let frame = Frame::new(1.0, 2.0, 0.05).expect("valid");
    let (a, l) = (1.0, 1.7);
    for make in [
        |rtol| Integrator::Dopri5 { rtol },
        |rtol| Integrator::Rodas4 { rtol },
        |rtol| Integrator::Rodas3 { rtol },
        |rtol| Integrator::Ros3 { rtol },
        |rtol| Integrator::Auto { rtol },
    ] {
        let errs: Vec<f64> = [1e-5, 1e-7, 1e-9]
            .iter()
            .map(|&rtol| {
                let (pts, _) = history(&harmonic(frame, DamperSpec::elastic(), a, l, 30.0, make(rtol)));
                error_vs(&pts, |t| harmonic_from_rest(&frame, a, l, t))
            })
            .collect();
        for (w, rtol) in errs.windows(2).zip([1e-5, 1e-7]) {
            let ratio = w[0] / w[1];
            // 100× tighter tolerance: 100× smaller error, give or take a factor 5
            assert!(
                (20.0..500.0).contains(&ratio),
                "{:?} at rtol {rtol}: ratio {ratio} ({errs:?})",
                make(rtol)
            );
        }
        assert!(errs[2] < 1e-7, "{errs:?}");
    }
}

#[test]
fn exact_integrators_do_not_depend_on_the_grid() {
    for kind in [DamperKind::ElastoPlastic, DamperKind::Coulomb] {
        let (coarse, _) = peak(&validation(kind, EXACT));
        let (fine, _) = peak(&validation(kind, Integrator::Exact { max_step_s: Some(1e-3) }));
        assert!(
            (coarse.peak_disp - fine.peak_disp).abs() < 1e-12,
            "{kind}: {} vs {}",
            coarse.peak_disp,
            fine.peak_disp
        );
        assert!((coarse.accumulated_slip - fine.accumulated_slip).abs() < 1e-10);
    }
}

// ---------------------------------------------------------------- α → ∞ limits

#[test]
fn regularised_models_approach_their_rate_independent_limits() {
    // damper_assembly → elasto_plastic and friction_only → coulomb as α grows: the peak
    // difference falls by more than 3× per decade of α (measured: 3.6×, 5.7× for the assembly).
    for (reg, limit) in [
        (DamperKind::DamperAssembly, DamperKind::ElastoPlastic),
        (DamperKind::FrictionOnly, DamperKind::Coulomb),
    ] {
        let (target, _) = peak(&validation(limit, EXACT));
        let diffs: Vec<f64> = [1e2, 1e3, 1e4]
            .iter()
            .map(|&alpha| {
                let mut c = validation(reg, Integrator::Rodas4 { rtol: 1e-9 });
                c.damper.alpha_s_per_m = alpha;
                (peak(&c).0.peak_disp - target.peak_disp).abs() / target.peak_disp
            })
            .collect();
        println!("{reg} → {limit}: relative peak differences at α = 1e2, 1e3, 1e4 s/m: {diffs:?}");
        for w in diffs.windows(2) {
            let rate = w[0] / w[1];
            assert!(rate > 3.0, "{reg} → {limit}: differences {diffs:?}");
        }
        assert!(diffs[2] < 3e-3, "{reg} → {limit}: {diffs:?}");
    }
}

// ---------------------------------------------------------------- energy

/// Fails the test if the dissipated energy ever decreases.
struct MonotoneDissipation(f64);
impl Sink for MonotoneDissipation {
    fn record(&mut self, o: &Observation) {
        assert!(
            o.dissipated >= self.0 - 1e-15 * self.0.abs(),
            "dissipation fell from {} to {} at t = {}",
            self.0,
            o.dissipated,
            o.t
        );
        self.0 = o.dissipated;
    }
}

#[test]
fn energy_balance_closes_and_dissipation_never_decreases() {
    // (model, integrator, bound on |residual| / input)
    let cases = [
        (DamperKind::Elastic, EXACT, 1e-10),
        (DamperKind::Elastic, Integrator::Exact { max_step_s: Some(0.01) }, 1e-10),
        (DamperKind::ElastoPlastic, EXACT, 1e-10),
        (DamperKind::ElastoPlastic, Integrator::Newmark { dt_s: 1e-3 }, 1e-7),
        // the paper's Eq. 8 right-hand side jumps at yield: quadrature and RK4 are 1st order there
        (DamperKind::ElastoPlastic, Integrator::Rk4 { dt_s: 1e-3 }, 2e-5),
        (DamperKind::Coulomb, Integrator::Exact { max_step_s: Some(0.05) }, 1e-10),
        (DamperKind::FrictionOnly, Integrator::Rk4 { dt_s: 1e-3 }, 1e-10),
        // Dormand–Prince takes long steps; the energy quadrature (order 4) then dominates
        (DamperKind::FrictionOnly, Integrator::Dopri5 { rtol: 1e-8 }, 1e-6),
        (DamperKind::DamperAssembly, Integrator::Rodas4 { rtol: 1e-8 }, 1e-7),
        (DamperKind::DamperAssembly, Integrator::Rodas3 { rtol: 1e-8 }, 1e-7),
        (DamperKind::DamperAssembly, Integrator::Ros3 { rtol: 1e-8 }, 1e-7),
        (DamperKind::DamperAssembly, Integrator::Auto { rtol: 1e-8 }, 1e-7),
        (DamperKind::DamperAssembly, Integrator::Rk4 { dt_s: 1e-4 }, 1e-10),
    ];
    for (kind, integ, bound) in cases {
        let case = validation(kind, integ);
        let mut sink = MonotoneDissipation(0.0);
        let stats = simulate(&case, &mut sink).unwrap_or_else(|e| panic!("{kind} {integ:?}: {e}"));
        let res = stats.energy.relative_residual().abs();
        assert!(res < bound, "{kind} {integ:?}: energy residual {res:e} ≥ {bound:e} ({:?})", stats.energy);
        if kind != DamperKind::Elastic {
            assert!(stats.energy.damper > 1.0, "{kind}: the damper dissipated only {}", stats.energy.damper);
        }
    }
}

#[test]
fn plastic_dissipation_is_slip_force_times_accumulated_slip() {
    for integ in [EXACT, Integrator::Newmark { dt_s: 1e-3 }] {
        let case = validation(DamperKind::ElastoPlastic, integ);
        let (p, stats) = peak(&case);
        let expected = 0.4 * p.accumulated_slip;
        assert!(
            (stats.energy.damper - expected).abs() < 1e-12 * expected,
            "{integ:?}: {} vs {expected}",
            stats.energy.damper
        );
    }
}

// ---------------------------------------------------------------- symmetry, homogeneity

#[test]
fn reversing_the_load_reverses_the_response() {
    for (kind, integ) in [
        (DamperKind::ElastoPlastic, EXACT),
        (DamperKind::Coulomb, EXACT),
        (DamperKind::DamperAssembly, Integrator::Rodas4 { rtol: 1e-8 }),
        (DamperKind::FrictionOnly, Integrator::Rk4 { dt_s: 1e-3 }),
    ] {
        let plus = validation(kind, integ);
        let mut minus = plus;
        minus.excitation = Excitation::Harmonic(Harmonic::new(-1.0, 0.4).expect("valid"));
        let (a, _) = history(&plus);
        let (b, _) = history(&minus);
        assert_eq!(a.len(), b.len(), "{kind}: same steps");
        for (x, y) in a.iter().zip(&b) {
            assert!((x.disp + y.disp).abs() < 1e-9, "{kind} at t = {}: {} vs {}", x.t, x.disp, y.disp);
        }
    }
}

#[test]
fn rate_independent_models_are_homogeneous_of_degree_one() {
    for kind in [DamperKind::ElastoPlastic, DamperKind::Coulomb] {
        let base = validation(kind, Integrator::Exact { max_step_s: Some(0.05) });
        let (p1, _) = peak(&base);
        for s in [0.3, 7.0] {
            let mut scaled = base;
            scaled.damper.slip_force_n *= s;
            scaled.excitation = Excitation::Harmonic(Harmonic::new(s, 0.4).expect("valid"));
            let (ps, _) = peak(&scaled);
            assert!((ps.peak_disp - s * p1.peak_disp).abs() < 1e-10 * s * p1.peak_disp, "{kind} s={s}");
            assert!((ps.accumulated_slip - s * p1.accumulated_slip).abs() < 1e-9 * s * p1.accumulated_slip);
        }
    }
}

// ---------------------------------------------------------------- the validation case

#[test]
fn validation_case_is_converged_by_two_independent_integrators_per_model() {
    // max |u| over 0–100 s for each model by two methods that share no code path.
    let pairs = [
        (DamperKind::FrictionOnly, Integrator::Rodas4 { rtol: 1e-9 }, Integrator::Rk4 { dt_s: 5e-4 }),
        (DamperKind::DamperAssembly, Integrator::Rodas4 { rtol: 1e-9 }, Integrator::Rk4 { dt_s: 5e-5 }),
        (DamperKind::DamperAssembly, Integrator::Rodas3 { rtol: 1e-9 }, Integrator::Rk4 { dt_s: 5e-5 }),
        (DamperKind::DamperAssembly, Integrator::Ros3 { rtol: 1e-9 }, Integrator::Rk4 { dt_s: 5e-5 }),
        (DamperKind::DamperAssembly, Integrator::Auto { rtol: 1e-9 }, Integrator::Rk4 { dt_s: 5e-5 }),
        (DamperKind::FrictionOnly, Integrator::Auto { rtol: 1e-9 }, Integrator::Rk4 { dt_s: 5e-4 }),
        (DamperKind::ElastoPlastic, EXACT, Integrator::Newmark { dt_s: 2e-4 }),
    ];
    for (kind, a, b) in pairs {
        let (pa, _) = peak(&validation(kind, a));
        let (pb, _) = peak(&validation(kind, b));
        let rel = (pa.peak_disp - pb.peak_disp).abs() / pa.peak_disp;
        println!("validation {kind}: max|u| = {:.6} m ({a}) vs {:.6} m ({b})", pa.peak_disp, pb.peak_disp);
        assert!(rel < 2e-5, "{kind}: {a} gives {} m, {b} gives {} m", pa.peak_disp, pb.peak_disp);
    }
    // coulomb: exact vs friction_only at α = 10⁵ (the α → ∞ limit, rate shown above)
    let (pc, _) = peak(&validation(DamperKind::Coulomb, EXACT));
    let mut fo = validation(DamperKind::FrictionOnly, Integrator::Rodas4 { rtol: 1e-9 });
    fo.damper.alpha_s_per_m = 1e5;
    let (pf, _) = peak(&fo);
    assert!(
        (pc.peak_disp - pf.peak_disp).abs() < 1e-3 * pc.peak_disp,
        "coulomb {} vs friction_only α=1e5 {}",
        pc.peak_disp,
        pf.peak_disp
    );
    // the three staged/regularised models differ from each other by < 4 % here (paper: "almost same")
    let all: Vec<f64> = [
        DamperKind::FrictionOnly,
        DamperKind::DamperAssembly,
        DamperKind::ElastoPlastic,
        DamperKind::Coulomb,
    ]
    .iter()
    .map(|&k| peak(&validation(k, solvers::default_integrator(k))).0.peak_disp)
    .collect();
    let (lo, hi) = all.iter().fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(hi / lo < 1.04, "{all:?}");
    // and all are well below the bare frame's response
    let (bare, _) = peak(&validation(DamperKind::Elastic, EXACT));
    assert!(hi < 0.75 * bare.peak_disp, "{all:?} vs bare {}", bare.peak_disp);
}

#[test]
fn the_papers_step_size_finding() {
    // Fixed-step RK4: elasto_plastic is within 1e-3 of its exact answer at dt = 1e-3 s, while
    // the damper assembly (paper's Eq. 6 form) is far off there and needs dt ≈ 1e-4 s.
    let (ep_exact, _) = peak(&validation(DamperKind::ElastoPlastic, EXACT));
    let (ep_rk4, _) = peak(&validation(DamperKind::ElastoPlastic, Integrator::Rk4 { dt_s: 1e-3 }));
    assert!((ep_rk4.peak_disp - ep_exact.peak_disp).abs() < 1e-3 * ep_exact.peak_disp);
    let (da_ref, _) = peak(&validation(DamperKind::DamperAssembly, Integrator::Rodas4 { rtol: 1e-10 }));
    let rk4_error = |dt: f64| {
        let mut p = PeakSink::default();
        match simulate(&validation(DamperKind::DamperAssembly, Integrator::Rk4 { dt_s: dt }), &mut p) {
            Ok(_) => (p.peak_disp - da_ref.peak_disp).abs() / da_ref.peak_disp,
            Err(_) => f64::INFINITY,
        }
    };
    assert!(rk4_error(1e-3) > 0.5, "RK4 at 1e-3 s should be badly wrong: {}", rk4_error(1e-3));
    assert!(rk4_error(1e-4) < 1e-5, "RK4 at 1e-4 s should be converged: {}", rk4_error(1e-4));
    // the stiff method gets the same answer with a thousand times fewer force evaluations
    let mut p = PeakSink::default();
    let stats = simulate(&validation(DamperKind::DamperAssembly, Integrator::Rodas4 { rtol: 1e-6 }), &mut p)
        .expect("runs");
    assert!((p.peak_disp - da_ref.peak_disp).abs() < 1e-5 * da_ref.peak_disp);
    assert!(stats.work.rhs_evals * 100 < 4_000_000, "RODAS4 used {} evaluations", stats.work.rhs_evals);
}

// ---------------------------------------------------------------- cost snapshots

#[test]
fn work_counts_stay_where_they_were_measured() {
    // Snapshots of the cost of the validation case (exact: the closed-form evaluations made). A change that makes a
    // kernel do markedly more work fails here; update the numbers deliberately if it is meant.
    let snapshot = [
        (DamperKind::DamperAssembly, Integrator::Rodas4 { rtol: 1e-6 }, 10_129u64),
        (DamperKind::FrictionOnly, Integrator::Dopri5 { rtol: 1e-8 }, 10_909),
        (DamperKind::ElastoPlastic, EXACT, 2_401),
    ];
    for (kind, integ, evals) in snapshot {
        let (_, stats) = peak(&validation(kind, integ));
        let got = stats.work.rhs_evals;
        assert!(got <= evals + evals / 5, "{kind} {integ:?}: {got} evaluations, snapshot {evals}");
        assert!(
            got >= evals / 2,
            "{kind} {integ:?}: {got} evaluations, far below snapshot {evals}: update it"
        );
    }
}

// ---------------------------------------------------------------- bad input

#[test]
fn unsupported_pairs_and_bad_settings_are_errors_not_panics() {
    let mut s = solvers::NullSink;
    let e = simulate(&validation(DamperKind::Coulomb, Integrator::Rk4 { dt_s: 1e-3 }), &mut s)
        .expect_err("coulomb is exact only");
    assert!(matches!(e, solvers::SolveError::Unsupported { model: "coulomb", .. }), "{e}");
    let e = simulate(&validation(DamperKind::FrictionOnly, EXACT), &mut s).expect_err("not piecewise linear");
    assert!(matches!(e, solvers::SolveError::Unsupported { integrator: "exact", .. }), "{e}");
    let e = simulate(&validation(DamperKind::Elastic, Integrator::Rk4 { dt_s: -1.0 }), &mut s)
        .expect_err("negative step");
    assert!(matches!(e, solvers::SolveError::BadSetting { name: "dt_s", .. }), "{e}");
    let mut c = validation(DamperKind::DamperAssembly, Integrator::Rodas4 { rtol: 1e-6 });
    c.damper.alpha_s_per_m = -3.0;
    let e = simulate(&c, &mut s).expect_err("alpha < 0");
    assert!(e.to_string().contains("alpha_s_per_m = -3"), "{e}");
    // a stiff explicit run that blows up is reported, not a NaN
    let mut p = PeakSink::default();
    let r = simulate(&validation(DamperKind::DamperAssembly, Integrator::Dopri5 { rtol: 1e-6 }), &mut p);
    assert!(r.is_ok() || matches!(r, Err(solvers::SolveError::TooManySteps { .. })));
    assert!(p.peak_disp.is_finite());
}

#[test]
fn steady_amplitude_sanity_for_the_harmonic_stage() {
    // The exact elastic run settles on the closed-form steady amplitude.
    let frame = Frame::new(1.0, 10.0 / 1.3, 0.05).expect("valid");
    let h = Harmonic::new(1.0, 10.0).expect("valid");
    let t_end = 400.0 * h.period();
    let case = Case {
        frame,
        damper: DamperSpec::elastic(),
        excitation: Excitation::Harmonic(h),
        t_end_s: t_end,
        integrator: EXACT,
    };
    let mut range = RangeSink::new(t_end - 3.0 * h.period());
    simulate(&case, &mut range).expect("runs");
    let got = range.half();
    let x = steady_amplitude(&frame, 1.0, 10.0);
    assert!((got - x).abs() < 1e-9 * x, "{got} vs {x}");
}

/// Forwards to a PeakSink but asks for every interior extremum.
struct EveryExtremum(PeakSink);
impl Sink for EveryExtremum {
    fn record(&mut self, o: &Observation) {
        self.0.record(o);
    }
    fn extremum(&mut self, t: f64, u: f64) {
        self.0.extremum(t, u);
    }
    fn slips_reported(&mut self) {
        self.0.slips_reported();
    }
    fn slip_started(&mut self, t: f64) {
        self.0.slip_started(t);
    }
}

#[test]
fn skipping_the_extrema_a_peak_sink_does_not_need_leaves_the_peak_unchanged() {
    // the exact integrators skip locating velocity zeros far below the peak so far; a sink that
    // asks for all of them must see the same peak, time and slip
    let frame = Frame::with_period(1.0, 0.3, 0.05).expect("valid");
    let accel: Vec<f64> =
        (0..3000).map(|i| 3.0 * (0.9 * i as f64 * 0.01).sin() * (-(i as f64) * 0.001).exp()).collect();
    let g = GroundMotion::new(1.0, 0.01, &accel).expect("valid");
    for kind in [DamperKind::Elastic, DamperKind::ElastoPlastic, DamperKind::Coulomb] {
        let case = Case {
            frame,
            damper: damper(kind, 1.0, 0.3, 100.0),
            excitation: Excitation::Ground(g),
            t_end_s: g.duration(),
            integrator: EXACT,
        };
        let mut lean = PeakSink::new(0.3, 1e-9);
        let mut full = EveryExtremum(PeakSink::new(0.3, 1e-9));
        simulate(&case, &mut lean).expect("runs");
        simulate(&case, &mut full).expect("runs");
        let f = full.0;
        println!("{kind}: peak {} m at {} s, {} slips", f.peak_disp, f.peak_time, f.slip_count);
        assert!(f.peak_disp > 0.0 && (kind == DamperKind::Elastic || f.slip_count > 3), "{kind}: {f:?}");
        assert_eq!((lean.peak_disp, lean.peak_time), (f.peak_disp, f.peak_time), "{kind}");
        assert_eq!((lean.slip_count, lean.accumulated_slip), (f.slip_count, f.accumulated_slip), "{kind}");
    }
}

/// Changes the state once, at the first step end after `at` (what the steady-state search does
/// when it extrapolates), and records the displacement at every step.
struct JumpOnce {
    at: f64,
    done: bool,
    last: Observation,
    jumped_to: Option<(f64, f64)>,
}

impl Sink for JumpOnce {
    fn record(&mut self, o: &Observation) {
        self.last = *o;
    }
    fn adjust(&mut self, t: f64, y: &mut [f64]) -> bool {
        if self.done || t < self.at {
            return false;
        }
        self.done = true;
        y[0] = 0.5 * y[0] + 2e-3;
        y[1] = -y[1];
        self.jumped_to = Some((y[0], y[1]));
        true
    }
}

#[test]
fn a_jump_offered_by_the_sink_is_taken_and_booked_in_the_energy_account() {
    // elasto_plastic that never slips (f_s = 100 N under a 1 N force) is linear; the exact
    // integrator and RODAS4 (independent) both jump to a new state at t = 5 s (a grid step end
    // of each: exact steps of 0.05 s, RODAS4 landing on a 32-a-cycle grid of a 5 s forcing
    // period). After the jump they must follow the same trajectory, and their energy accounts
    // close with the jump's change of stored energy booked as input.
    let frame = Frame::new(1.0, 2.0, 0.05).expect("valid");
    let d = damper(DamperKind::ElastoPlastic, 1.0, 100.0, 100.0);
    let lambda = 2.0 * std::f64::consts::PI / 5.0;
    let mut ends = Vec::new();
    for integ in [Integrator::Exact { max_step_s: Some(0.05) }, Integrator::Rodas4 { rtol: 1e-11 }] {
        let mut case = harmonic(frame, d, 1.0, lambda, 20.0, integ);
        case.excitation = Excitation::Harmonic(Harmonic::new(1.0, lambda).expect("valid").with_step_grid(32));
        let blank = Observation::default();
        let mut sink = JumpOnce { at: 5.0 - 1e-9, done: false, last: blank, jumped_to: None };
        let stats = simulate(&case, &mut sink).unwrap_or_else(|e| panic!("{integ:?}: {e}"));
        assert!(sink.jumped_to.is_some(), "{integ:?} never offered the state");
        let res = stats.energy.relative_residual().abs();
        assert!(res < 1e-7, "{integ:?}: energy residual {res:e} after the jump ({:?})", stats.energy);
        ends.push(sink.last);
    }
    let (a, b) = (ends[0], ends[1]);
    assert!((a.t - 20.0).abs() < 1e-9 && (b.t - 20.0).abs() < 1e-9, "end times {} {}", a.t, b.t);
    let scale = a.disp.abs().max(1e-3);
    assert!((a.disp - b.disp).abs() < 1e-7 * scale, "after the jump: exact {} vs RODAS4 {}", a.disp, b.disp);
    assert!((a.vel - b.vel).abs() < 1e-7 * 2.0 * scale, "velocity: exact {} vs RODAS4 {}", a.vel, b.vel);
}

#[test]
fn cases_run_together_give_exactly_what_they_give_alone() {
    // simulate_lanes interleaves RODAS4 runs of damper_assembly stage by stage; every number of
    // every lane must equal its run alone, bit for bit, whatever the lanes' step sequences
    // (different periods and slip forces here, so different steps, rejections and slips)
    let accel: Vec<f64> =
        (0..2500).map(|i| 4.0 * (1.3 * i as f64 * 0.01).sin() * (-(i as f64) * 0.0015).exp()).collect();
    let g = GroundMotion::new(1.0, 0.01, &accel).expect("valid");
    let case = |period: f64, f_s: f64, integrator: Integrator| Case {
        frame: Frame::with_period(1.0, period, 0.05).expect("valid"),
        damper: damper(DamperKind::DamperAssembly, 1.5, f_s, 100.0),
        excitation: Excitation::Ground(g),
        t_end_s: g.duration(),
        integrator,
    };
    let r4 = Integrator::Rodas4 { rtol: 1e-5 };
    let sets = [
        [case(0.08, 0.02, r4), case(0.3, 0.1, r4), case(1.0, 0.05, r4), case(2.5, 0.3, r4)],
        // a lane the interleaving kernel does not take: all run one after the other
        [
            case(0.08, 0.02, r4),
            case(0.3, 0.1, Integrator::Ros3 { rtol: 1e-5 }),
            case(1.0, 0.05, r4),
            case(2.5, 0.3, r4),
        ],
    ];
    for cases in &sets {
        // a regularised slider counts as slipping within 5 % of f_s (as in the sweeps)
        let sink = |c: &Case<'_>| PeakSink::new(c.damper.slip_force_n, 0.05);
        let mut together: Vec<PeakSink> = cases.iter().map(sink).collect();
        let runs = {
            let [a, b, c, d] = &mut together[..] else { unreachable!() };
            solvers::simulate_lanes([&cases[0], &cases[1], &cases[2], &cases[3]], [a, b, c, d])
        };
        let mut steps = Vec::new();
        for (l, run) in runs.into_iter().enumerate() {
            let run = run.unwrap_or_else(|e| panic!("lane {l}: {e}"));
            let mut alone = sink(&cases[l]);
            let stats = simulate(&cases[l], &mut alone).unwrap_or_else(|e| panic!("lane {l}: {e}"));
            assert!(
                together[l].accumulated_slip > 0.0,
                "lane {l}: the slider should move: {:?}",
                together[l]
            );
            assert_eq!(
                (together[l].peak_disp, together[l].peak_time, together[l].slip_count),
                (alone.peak_disp, alone.peak_time, alone.slip_count),
                "lane {l}"
            );
            assert_eq!(together[l].accumulated_slip, alone.accumulated_slip, "lane {l}");
            assert_eq!((run.work, run.energy), (stats.work, stats.energy), "lane {l}");
            steps.push(run.work.steps);
        }
        steps.dedup();
        assert_eq!(steps.len(), 4, "the lanes should step differently: {steps:?}");
    }
}

#[test]
fn the_exact_integrators_do_not_depend_on_their_grid_step_on_a_rough_record() {
    // The grid step only decides where events are looked for; every event is located on the
    // closed form, so any grid must give the same motion to round-off. On a rough record the
    // velocity can turn through zero and back inside one step: with only the step ends to go
    // by, a grid of a tenth of the period missed slip ends and yields (measured before the
    // fix: peaks 1.4e-4 and dissipation 1.6e-4 off on the SYNTH3 stand-in record at
    // T = 0.35 s, gamma2 = 2, tau = 0.02, against a fiftieth of the period).
    let spec = motion::SyntheticSpec::preset_set().remove(2);
    let rec = motion::synthesize(&spec).scale_to_pga(0.36, 9.81).expect("scales");
    let g = GroundMotion::new(1.0, rec.dt_s, &rec.accel_mps2).expect("valid");
    for (period, gamma2, tau) in
        [(0.35274, 2.0, 0.02), (0.121, 1.5, 0.1), (0.1527, 2.0, 0.08), (1.0, 0.25, 0.02)]
    {
        let shortest = period / f64::sqrt(1.0 + gamma2);
        let run = |fraction: f64| {
            let case = Case {
                frame: Frame::with_period(1.0, period, 0.05).expect("valid"),
                damper: damper(DamperKind::ElastoPlastic, gamma2, tau * 9.81, 100.0),
                excitation: Excitation::Ground(g),
                t_end_s: g.duration(),
                integrator: Integrator::Exact { max_step_s: Some(fraction * shortest) },
            };
            let (p, stats) = peak(&case);
            (p.peak_disp, p.accumulated_slip, stats.energy.damper, stats.work.events)
        };
        let fine = run(0.02);
        for fraction in [0.1, 0.25, 0.4] {
            let coarse = run(fraction);
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-10 * a.abs().max(b.abs()).max(1e-12);
            assert!(
                close(coarse.0, fine.0) && close(coarse.1, fine.1) && close(coarse.2, fine.2),
                "T {period} gamma2 {gamma2} tau {tau}, grid {fraction} of the period: \
                 (peak, slip, dissipated, events) {coarse:?} vs {fine:?} on a fiftieth"
            );
            assert_eq!(coarse.3, fine.3, "T {period}: events");
        }
    }
}

// ---------------------------------------------------------------- exact work counts

/// Counts the samples it asks for (every `interval` s) and the events it is told of.
struct Counting {
    interval: f64,
    next: f64,
    samples: u64,
}
impl Sink for Counting {
    fn record(&mut self, _o: &Observation) {}
    fn next_sample(&self) -> f64 {
        self.next
    }
    fn sample(&mut self, _o: &Observation) {
        self.samples += 1;
        self.next += self.interval;
    }
    fn needs_extremum(&self, _approx_disp: f64) -> bool {
        false
    }
}

#[test]
fn exact_work_counts_are_the_closed_form_evaluations_made() {
    // The bare frame under a sine, no samples, no extrema asked for: no event, no velocity
    // dip on a grid of a tenth of the period, so one closed-form evaluation a grid step, and
    // the grid is ceil(t_end / max_step) steps.
    let frame = Frame::new(1.0, 2.0 * std::f64::consts::PI, 0.05).expect("valid");
    let load = Harmonic::new(1.0, 3.0).expect("valid");
    let (t_end, max_step): (f64, f64) = (10.0, 0.1);
    let grid = (t_end / max_step).ceil() as u64;
    let mut quiet = Counting { interval: f64::INFINITY, next: f64::INFINITY, samples: 0 };
    let run = solvers::exact::elastic(&frame, &load, t_end, max_step, &mut quiet).expect("runs");
    assert_eq!((run.work.steps, run.work.rhs_evals, run.work.events), (grid, grid, 0), "{:?}", run.work);
    // every sample a sink asks for is one more evaluation
    let mut counting = Counting { interval: 0.013, next: 0.013, samples: 0 };
    let run = solvers::exact::elastic(&frame, &load, t_end, max_step, &mut counting).expect("runs");
    assert_eq!(counting.samples, (t_end / 0.013).floor() as u64);
    assert_eq!(run.work.rhs_evals, grid + counting.samples, "{:?}", run.work);
    // With yields and slip ends: each event costs its Newton iterates (two or three, plus the
    // bracket's far end), not a flat forty; snapshot of this case.
    let kb = frame.stiffness();
    let run = solvers::exact::elasto_plastic(&frame, kb, 0.3, &load, t_end, max_step, &mut solvers::NullSink)
        .expect("runs");
    let w = run.work;
    assert!(w.events >= 10, "{w:?}");
    let extra = w.rhs_evals - w.steps;
    assert!(extra >= 2 * w.events && extra <= 8 * w.events, "{w:?}");
    assert_eq!((w.steps, w.events, w.rhs_evals), (100, 19, 242), "snapshot: {w:?}");
}
