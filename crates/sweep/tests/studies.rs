//! The studies on small grids, checked against what physics says they must give: rows where
//! the damper never slipped equal the stiffened linear frame, τ → 0 gives the bare frame,
//! far above resonance τ does not matter, and results do not depend on the thread count.

use models::linear::steady_amplitude;
use models::{DamperKind, Frame};
use solvers::Integrator;
use solvers::spectrum::{PeakReading, SpectrumOptions, elastic_peaks};
use study::{FrequencyPlan, Physics, SpectraPlan, SteadyPlan};
use sweep::spectra::{RecordInput, spectra};
use sweep::studies::frequency_response;

fn physics() -> Physics {
    Physics { mass_kg: 1.0, g_mps2: 9.81, xi: 0.05, alpha_s_per_m: 100.0 }
}

fn freq_plan(beta: Vec<f64>, gamma2: Vec<f64>, tau: Vec<f64>, models: &[DamperKind]) -> FrequencyPlan {
    FrequencyPlan {
        force_amplitude_n: 1.0,
        forcing_rad_s: 10.0,
        beta,
        gamma2,
        tau,
        models: models.iter().map(|&k| (k, Some(solvers::default_integrator(k)))).collect(),
        steady: SteadyPlan {
            rel_tol: 1e-7,
            window_cycles: 3,
            min_cycles: 10,
            max_cycles: 3000,
            extrapolate: true,
        },
    }
}

#[test]
fn frequency_response_rows_that_never_slipped_are_the_stiffened_frame() {
    let plan = freq_plan(
        vec![0.3, 1.0, 2.5, 10.0],
        vec![0.25, 2.0],
        vec![0.02, 0.14],
        &[DamperKind::ElastoPlastic, DamperKind::DamperAssembly],
    );
    let r = frequency_response(&plan, &physics(), &sweep::no_progress);
    assert!(r.failures.is_empty(), "{:?}", r.failures);
    let mut no_slip = 0;
    for (_, row) in &r.rows {
        // The regularised slider creeps below f_s (a Maxwell element with relaxation time
        // 2 α f_s / (π k_b), hundreds of seconds at small γ² and large τ): its start-up offset
        // relaxes slowly, and such rows may honestly end unconverged. The exact
        // elasto-plastic model keeps its offset frozen and always settles.
        if row.model == DamperKind::ElastoPlastic {
            assert!(row.converged, "{row:?}");
        }
        let frame = Frame::new(1.0, row.omega_rad_s, 0.05).expect("valid");
        let bare = steady_amplitude(&frame, 1.0, 10.0);
        assert!((row.bare_amplitude_m - bare).abs() < 1e-15 * bare);
        if row.model == DamperKind::ElastoPlastic && !row.slipped {
            no_slip += 1;
            let stiff = steady_amplitude(&frame.stiffened(row.gamma2), 1.0, 10.0);
            assert!((row.amplitude_m - stiff).abs() < 1e-5 * stiff, "{row:?}: stiffened {stiff}");
        }
    }
    assert!(no_slip >= 3, "the grid should contain rows where the damper never slips ({no_slip})");
}

#[test]
fn a_vanishing_slip_load_gives_the_bare_frame_and_high_beta_ignores_tau() {
    let plan =
        freq_plan(vec![0.5, 10.0], vec![1.0], vec![1e-6, 0.02, 0.08, 0.14], &[DamperKind::ElastoPlastic]);
    let r = frequency_response(&plan, &physics(), &sweep::no_progress);
    let row = |tau: f64, beta: f64| {
        r.rows.iter().map(|(_, x)| x).find(|x| x.tau == tau && x.beta == beta).expect("row").normalized
    };
    for beta in [0.5, 10.0] {
        assert!((row(1e-6, beta) - 1.0).abs() < 1e-3, "tau→0 at beta {beta}: {}", row(1e-6, beta));
    }
    // β = 10 > 1 + 2γ²: the brace force stays below every f_s of the grid, τ has no effect
    let high: Vec<f64> = [0.02, 0.08, 0.14].iter().map(|&t| row(t, 10.0)).collect();
    for w in high.windows(2) {
        assert!((w[0] - w[1]).abs() < 1e-6, "{high:?}");
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let plan = freq_plan(
        vec![0.4, 1.0, 3.0],
        vec![0.5, 1.0],
        vec![0.04, 0.1],
        &[DamperKind::ElastoPlastic, DamperKind::FrictionOnly],
    );
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("pool");
    let a = one.install(|| frequency_response(&plan, &physics(), &sweep::no_progress));
    let b = frequency_response(&plan, &physics(), &sweep::no_progress);
    assert_eq!(a.rows, b.rows);
    assert_eq!(a.rows.len(), 3 * 2 * 2 * 2, "friction_only rows repeat for every gamma2");
}

fn synthetic_record() -> (f64, Vec<f64>) {
    let spec = &motion::SyntheticSpec::preset_set()[2];
    let r = motion::synthesize(spec);
    let s = r.scale_to_pga(0.36, 9.81).expect("scalable");
    (s.dt_s, s.accel_mps2)
}

#[test]
fn spectra_rows_that_never_slipped_are_the_stiffened_frame_and_tau_to_zero_is_bare() {
    let (dt, acc) = synthetic_record();
    let records = [RecordInput { name: "synthetic".into(), synthetic: true, dt_s: dt, accel_mps2: &acc }];
    let plan = SpectraPlan {
        periods_s: vec![0.1, 0.5, 2.0, 4.0],
        gamma2: vec![0.25, 2.0],
        tau: vec![1e-7, 0.06, 2.0],
        models: vec![(DamperKind::ElastoPlastic, Some(Integrator::Exact { max_step_s: None }))],
        max_step_fraction: 0.1,
        peak: PeakReading::Continuous,
    };
    let r = spectra(&plan, &physics(), &records, &sweep::no_progress);
    assert!(r.failures.is_empty(), "{:?}", r.failures);
    let mut no_slip = 0;
    for (_, row) in &r.rows {
        if row.tau == 1e-7 {
            assert!((row.normalized - 1.0).abs() < 1e-4, "{row:?}");
        }
        if row.slip_count == 0 {
            no_slip += 1;
            // the stiffened frame: period T/√(1+γ²), damping ξ/√(1+γ²), from the NJ spectrum
            let s = (1.0 + row.gamma2).sqrt();
            let opts =
                SpectrumOptions { xi: 0.05 / s, max_step_fraction: 0.1, peak: PeakReading::Continuous };
            let stiff = elastic_peaks(&[row.period_s / s], dt, &acc, &opts)[0];
            assert!((row.peak_disp_m - stiff).abs() < 1e-9 * stiff, "{row:?}: stiffened {stiff}");
        }
    }
    assert!(no_slip >= 4, "τ = 2 never slips: {no_slip}");
}

#[test]
fn the_steady_state_of_a_slowly_creeping_slider_is_its_limit_with_or_without_extrapolation() {
    // β = 10, γ² = 0.25, τ = 0.14: the start-up offset of the regularised slider creeps away
    // with a time constant of ~700 forcing cycles. The change-only test used to stop this row
    // after 413 cycles 2.5e-3 off; the tail test must reach the limit, and the Poincaré
    // extrapolation must reach the same limit in far fewer cycles.
    use models::{DamperSpec, Harmonic};
    use solvers::{Case, Excitation};
    use sweep::steady::steady_state;
    let frame = Frame::new(1.0, 10.0 / 10.0, 0.05).expect("valid");
    let damper = DamperSpec {
        kind: DamperKind::DamperAssembly,
        gamma2: 0.25,
        slip_force_n: 0.14 * 9.81,
        alpha_s_per_m: 100.0,
    };
    let case = Case {
        frame,
        damper,
        excitation: Excitation::Harmonic(Harmonic::new(1.0, 10.0).expect("valid")),
        t_end_s: 0.0,
        integrator: Integrator::Auto { rtol: 1e-8 },
    };
    let run = |extrapolate, rel_tol| {
        let plan = SteadyPlan { rel_tol, window_cycles: 3, min_cycles: 10, max_cycles: 20_000, extrapolate };
        steady_state(&case, &plan, 0.05).expect("runs")
    };
    let reference = run(false, 1e-8);
    let plain = run(false, 1e-6);
    let jumped = run(true, 1e-6);
    for s in [&reference, &plain, &jumped] {
        assert!(s.converged, "{s:?}");
    }
    let err = |s: &sweep::steady::Steady| (s.amplitude_m / reference.amplitude_m - 1.0).abs();
    assert!(err(&plain) < 1e-5 && err(&jumped) < 1e-5, "{:e} {:e}", err(&plain), err(&jumped));
    assert!(reference.cycles > 4000 && plain.cycles > 2000, "{} {}", reference.cycles, plain.cycles);
    assert!(jumped.jumps >= 1 && jumped.cycles * 3 < plain.cycles, "{} vs {}", jumped.cycles, plain.cycles);
}
