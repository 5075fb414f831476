//! The exact building integrator against independent references: modal superposition with the
//! Nigam–Jennings recurrence (bare frame, classical damping), a matrix exponential of Van Loan's
//! augmented system (the braced frame, non-classical damping), and itself across grids.

mod common;

use faer::Mat;
use frames::exact::{self, ExactOptions, PeakReading};
use frames::{Building, FrameResult, GroundLoad, NullFrameSink, SlipDistribution, StoreyDampers};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn three_storey() -> Building {
    Building::with_fundamental_period(&[2.0e5, 2.0e5, 1.5e5], &[3.0, 2.5, 2.0], 0.5, 0.05, (1, 2))
        .expect("building")
}

fn ten_storey() -> Building {
    Building::with_fundamental_period(&[1.0e5; 10], &[1.0; 10], 1.2, 0.05, (1, 2)).expect("building")
}

fn run(
    b: &Building,
    d: &StoreyDampers,
    load: &GroundLoad<'_>,
    t_end: f64,
    opts: ExactOptions,
) -> FrameResult {
    exact::run(b, d, load, t_end, &opts, &mut NullFrameSink).unwrap_or_else(|e| panic!("{e}"))
}

fn samples_on(dt: f64) -> ExactOptions {
    ExactOptions { max_step_s: Some(dt), peak: PeakReading::Samples, ..ExactOptions::default() }
}

/// Peak drifts, floor accelerations and roof displacement at the samples by modal superposition:
/// each mode is an SDOF oscillator x_n (ẍ + 2ξ_nω_nẋ + ω_n²x = −a_g) stepped by
/// `solvers::spectrum::nigam_jennings`, u = Σ Γ_n φ_n x_n, and ü + a_g = −Σ Γ_n φ_n (2ξ_nω_n ẋ_n +
/// ω_n² x_n).
fn modal_superposition(b: &Building, dt: f64, a: &[f64], steps: usize) -> (Vec<f64>, Vec<f64>, f64) {
    let n = b.storeys();
    let modes = b.modes();
    let mut x = vec![[0.0f64; 2]; n];
    let mats: Vec<_> = (0..n)
        .map(|j| {
            let w = modes.omega_rad_s[j];
            solvers::spectrum::nigam_jennings(w, b.damping_ratio_at(w), dt)
        })
        .collect();
    let (mut drift, mut accel, mut roof) = (vec![0.0f64; n], vec![0.0f64; n], 0.0f64);
    for s in 0..steps {
        let (a0, a1) = (a[s], a.get(s + 1).copied().unwrap_or(0.0));
        for j in 0..n {
            let (ma, mb) = &mats[j];
            let [p, v] = x[j];
            x[j] = [
                ma[0][0] * p + ma[0][1] * v + mb[0][0] * a0 + mb[0][1] * a1,
                ma[1][0] * p + ma[1][1] * v + mb[1][0] * a0 + mb[1][1] * a1,
            ];
        }
        let mut prev = 0.0;
        for i in 0..n {
            let (mut u, mut acc) = (0.0, 0.0);
            for j in 0..n {
                let w = modes.omega_rad_s[j];
                let g = modes.participation[j] * modes.shapes[j][i];
                u += g * x[j][0];
                acc -= g * (2.0 * b.damping_ratio_at(w) * w * x[j][1] + w * w * x[j][0]);
            }
            drift[i] = drift[i].max((u - prev).abs());
            accel[i] = accel[i].max(acc.abs());
            prev = u;
        }
        // the loop ended on the top floor: prev is u_N
        roof = roof.max(prev.abs());
    }
    (drift, accel, roof)
}

#[test]
fn elastic_response_equals_modal_superposition_with_the_exact_recurrence() {
    let rec = common::head(&common::rsn77(0.36), 20.0);
    for b in [three_storey(), ten_storey()] {
        let n = b.storeys();
        let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
        let steps = rec.accel_mps2.len() - 1;
        let t_end = steps as f64 * rec.dt_s;
        let r = run(&b, &StoreyDampers::elastic(n), &load, t_end, samples_on(rec.dt_s));
        let (drift, accel, roof) = modal_superposition(&b, rec.dt_s, &rec.accel_mps2, steps);
        let worst_d = (0..n).map(|i| rel(r.peak_drift_m[i], drift[i])).fold(0.0, f64::max);
        let worst_a = (0..n).map(|i| rel(r.peak_floor_accel_mps2[i], accel[i])).fold(0.0, f64::max);
        let roof_err = rel(r.peak_roof_disp_m, roof);
        eprintln!(
            "N = {n}: peak drift {worst_d:.1e}, floor accel {worst_a:.1e}, roof disp {roof_err:.1e} from modal superposition"
        );
        // the reference's accelerations sum N modal terms that cancel down the height: round-off of
        // a few 1e-12 on the upper floors (its drifts agree with a matrix exponential to 3e-13)
        assert!(worst_d < 1e-11 && worst_a < 5e-11, "N = {n}: {worst_d:e} {worst_a:e}");
        assert!(roof_err < 1e-11, "N = {n}: roof {roof_err:e}");
        // sanity: |u_N| ≤ Σ |d_i| at every instant; and these first-mode buildings move their roof
        // by more than any one storey drifts (not a theorem, a check of the scale)
        let sum: f64 = r.peak_drift_m.iter().sum();
        let max = r.peak_drift_m.iter().fold(0.0f64, |a, &b| a.max(b));
        assert!(r.peak_roof_disp_m <= sum && r.peak_roof_disp_m > max, "{} {sum} {max}", r.peak_roof_disp_m);
        assert!(r.energy.relative_residual().abs() < 1e-10, "{:e}", r.energy.relative_residual());
    }
}

/// e^{A} by scaling and squaring with a degree-24 Taylor polynomial (‖A/2^s‖₁ ≤ 1/2).
fn expm(a: &Mat<f64>) -> Mat<f64> {
    let n = a.nrows();
    let norm = (0..n).map(|j| (0..n).map(|i| a[(i, j)].abs()).sum::<f64>()).fold(0.0, f64::max);
    let s = if norm > 0.5 { (norm / 0.5).log2().ceil() as i32 } else { 0 };
    let scaled = Mat::from_fn(n, n, |i, j| a[(i, j)] / 2f64.powi(s));
    let mut result = Mat::<f64>::identity(n, n);
    let mut term = Mat::<f64>::identity(n, n);
    for k in 1..=24 {
        term = &term * &scaled;
        term = Mat::from_fn(n, n, |i, j| term[(i, j)] / k as f64);
        result = Mat::from_fn(n, n, |i, j| result[(i, j)] + term[(i, j)]);
    }
    for _ in 0..s {
        result = &result * &result;
    }
    result
}

/// Peak drifts and roof displacement at the samples of the braced, never-slipping building,
/// stepped by e^{Â dt} of the augmented system (x, a_g, ȧ_g): ẋ = A x − (0, 1) a_g, ȧ_g = slope,
/// slope' = 0.
fn van_loan_stiffened(b: &Building, kb: &[f64], dt: f64, acc: &[f64], steps: usize) -> (Vec<f64>, f64) {
    let n = b.storeys();
    let ktot = Building::new(
        b.mass(),
        &b.stiffness().iter().zip(kb).map(|(k, x)| k + x).collect::<Vec<_>>(),
        b.xi(),
        (1, 1),
    )
    .expect("braced")
    .stiffness_matrix();
    let c = b.damping_matrix();
    let m = b.mass();
    let dim = 2 * n + 2;
    let aug = Mat::from_fn(dim, dim, |i, j| {
        let v = if i < n {
            if j == i + n { 1.0 } else { 0.0 }
        } else if i < 2 * n {
            let r = i - n;
            if j < n {
                -ktot[(r, j)] / m[r]
            } else if j < 2 * n {
                -c[(r, j - n)] / m[r]
            } else if j == 2 * n {
                -1.0
            } else {
                0.0
            }
        } else if i == 2 * n && j == 2 * n + 1 {
            1.0
        } else {
            0.0
        };
        v * dt
    });
    let phi = expm(&aug);
    let mut x = vec![0.0; dim];
    let (mut peaks, mut roof) = (vec![0.0f64; n], 0.0f64);
    for s in 0..steps {
        let (a0, a1) = (acc[s], acc.get(s + 1).copied().unwrap_or(0.0));
        x[2 * n] = a0;
        x[2 * n + 1] = (a1 - a0) / dt;
        let next: Vec<f64> = (0..dim).map(|i| (0..dim).map(|j| phi[(i, j)] * x[j]).sum()).collect();
        x = next;
        for i in 0..n {
            let d = x[i] - if i > 0 { x[i - 1] } else { 0.0 };
            peaks[i] = peaks[i].max(d.abs());
        }
        roof = roof.max(x[n - 1].abs());
    }
    (peaks, roof)
}

#[test]
fn braced_building_equals_the_matrix_exponential_and_unreached_dampers_change_nothing() {
    let rec = common::head(&common::rsn77(0.36), 15.0);
    let b = three_storey();
    let n = b.storeys();
    let kb = StoreyDampers::braces_from_gamma2(&b, 1.0);
    let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
    let steps = rec.accel_mps2.len() - 1;
    let t_end = steps as f64 * rec.dt_s;
    let stiff = run(&b, &StoreyDampers::stiffened(kb.clone()), &load, t_end, samples_on(rec.dt_s));
    let (reference, roof) = van_loan_stiffened(&b, &kb, rec.dt_s, &rec.accel_mps2, steps);
    let worst = (0..n).map(|i| rel(stiff.peak_drift_m[i], reference[i])).fold(0.0, f64::max);
    let roof_err = rel(stiff.peak_roof_disp_m, roof);
    eprintln!("braced building vs Van Loan expm: peak drift {worst:.1e}, roof disp {roof_err:.1e}");
    assert!(worst < 1e-11, "{worst:e}");
    assert!(roof_err < 1e-11, "roof {roof_err:e}");
    // elasto-plastic dampers whose slip force is never reached: the braced building exactly
    let continuous = ExactOptions::default();
    let stiff_c = run(&b, &StoreyDampers::stiffened(kb.clone()), &load, t_end, continuous);
    let forces: Vec<f64> = stiff_c.peak_damper_force_n.iter().map(|f| 1.01 * f).collect();
    let ep = run(&b, &StoreyDampers::elasto_plastic(kb, forces), &load, t_end, continuous);
    assert_eq!(ep.work.events, 0);
    for i in 0..n {
        assert!(rel(ep.peak_drift_m[i], stiff_c.peak_drift_m[i]) < 1e-13);
        assert!(rel(ep.peak_floor_accel_mps2[i], stiff_c.peak_floor_accel_mps2[i]) < 1e-13);
        assert_eq!(ep.accumulated_slip_m[i], 0.0);
    }
    assert!(rel(ep.peak_roof_disp_m, stiff_c.peak_roof_disp_m) < 1e-13);
    assert!(rel(ep.energy.input, stiff_c.energy.input) < 1e-13);
}

fn damped(b: &Building, tau: f64, dist: SlipDistribution) -> StoreyDampers {
    StoreyDampers::elasto_plastic(
        StoreyDampers::braces_from_gamma2(b, 1.0),
        dist.slip_forces(b, tau, common::G_MPS2),
    )
}

#[test]
fn elasto_plastic_energy_closes_and_the_sliders_dissipate_their_slip_times_force() {
    let rec = common::rsn77(0.36);
    for b in [three_storey(), ten_storey()] {
        for dist in SlipDistribution::ALL {
            let d = damped(&b, 0.05, dist);
            let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
            let r = run(&b, &d, &load, 45.0, ExactOptions::default());
            let e = r.energy;
            let plastic: f64 = (0..b.storeys()).map(|i| d.slip_force_n[i] * r.accumulated_slip_m[i]).sum();
            let from_balance = e.input - e.kinetic - e.strain - e.viscous;
            eprintln!(
                "N = {} {}: residual {:.1e}, dissipation {:.1e} off the balance, events {}, patterns {}, probes {}",
                b.storeys(),
                dist.as_str(),
                e.relative_residual(),
                rel(from_balance, plastic),
                r.work.events,
                r.work.pattern_factorisations,
                r.work.probes
            );
            assert!(r.work.events > 10, "the dampers slip");
            assert!(e.relative_residual().abs() < 1e-9);
            assert!(rel(e.damper, plastic) < 1e-14);
            assert!(rel(from_balance, plastic) < 1e-9 * e.input / plastic);
            for i in 0..b.storeys() {
                assert!(r.peak_damper_force_n[i] <= d.slip_force_n[i] * (1.0 + 1e-12));
            }
        }
    }
}

#[test]
fn runs_sharing_a_pattern_cache_equal_fresh_runs_bit_for_bit() {
    // a slip-load search's runs (one building and brace set, several τ, in a scrambled order)
    // take their patterns from one cache: every number as a fresh run's, fewer factorisations
    let rec = common::rsn77(0.36);
    let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
    let b = ten_storey();
    let mut cache = exact::PatternCache::new();
    let (mut fresh_patterns, mut cached_patterns) = (0, 0);
    for tau in [0.05, 0.2, 0.02, 0.05, 0.1] {
        let d = damped(&b, tau, SlipDistribution::WeightAbove);
        let fresh = run(&b, &d, &load, 45.0, ExactOptions::default());
        let cached =
            exact::run_cached(&b, &d, &load, 45.0, &ExactOptions::default(), &mut NullFrameSink, &mut cache)
                .unwrap_or_else(|e| panic!("{e}"));
        fresh_patterns += fresh.work.pattern_factorisations;
        cached_patterns += cached.work.pattern_factorisations;
        let mut c = cached.clone();
        c.work.pattern_factorisations = fresh.work.pattern_factorisations;
        assert_eq!(c, fresh, "τ = {tau}");
    }
    eprintln!(
        "pattern factorisations: {fresh_patterns} fresh, {cached_patterns} from one cache ({} kept)",
        cache.len()
    );
    assert!(cached_patterns < fresh_patterns / 2 && cached_patterns as usize == cache.len());
    // another brace set (and another building) empties the cache rather than reuse it
    let stiffer = StoreyDampers::elasto_plastic(
        StoreyDampers::braces_from_gamma2(&b, 2.0),
        SlipDistribution::WeightAbove.slip_forces(&b, 0.05, common::G_MPS2),
    );
    for (bb, d) in
        [(&b, stiffer), (&three_storey(), damped(&three_storey(), 0.05, SlipDistribution::Uniform))]
    {
        let fresh = run(bb, &d, &load, 45.0, ExactOptions::default());
        let cached =
            exact::run_cached(bb, &d, &load, 45.0, &ExactOptions::default(), &mut NullFrameSink, &mut cache)
                .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(cached, fresh);
        assert_eq!(cache.len() as u64, fresh.work.pattern_factorisations);
    }
}

#[test]
fn results_do_not_depend_on_the_search_grid() {
    let rec = common::rsn77(0.36);
    let b = ten_storey();
    let d = damped(&b, 0.04, SlipDistribution::WeightAbove);
    let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
    let h = exact::default_max_step(&b, &d, None);
    let runs: Vec<FrameResult> = [h, h / 2.0, h * 2.0, rec.dt_s]
        .iter()
        .map(|&s| run(&b, &d, &load, 45.0, ExactOptions { max_step_s: Some(s), ..ExactOptions::default() }))
        .collect();
    let base = &runs[0];
    let mut worst = 0.0f64;
    for r in &runs[1..] {
        for i in 0..b.storeys() {
            worst = worst
                .max(rel(r.peak_drift_m[i], base.peak_drift_m[i]))
                .max(rel(r.peak_floor_accel_mps2[i], base.peak_floor_accel_mps2[i]))
                .max(rel(r.accumulated_slip_m[i], base.accumulated_slip_m[i]))
                .max(rel(r.peak_damper_force_n[i], base.peak_damper_force_n[i]));
        }
        worst = worst
            .max(rel(r.peak_base_shear_n, base.peak_base_shear_n))
            .max(rel(r.peak_roof_disp_m, base.peak_roof_disp_m));
        assert_eq!(r.work.events, base.work.events);
    }
    eprintln!("grids h/2, 2h, dt against h = {h:.4} s: worst relative difference {worst:.1e}");
    assert!(worst < 1e-10, "{worst:e}");
    // the continuous peaks are the true maxima: never below the sample-instant reading
    let samples = run(&b, &d, &load, 45.0, samples_on(rec.dt_s));
    let ratio = |c: &[f64], s: &[f64]| c.iter().zip(s).map(|(c, s)| c / s).fold(0.0f64, f64::max);
    eprintln!(
        "continuous over sample-instant peaks: drift up to {:.4}, floor acceleration up to {:.4}, roof {:.6}",
        ratio(&base.peak_drift_m, &samples.peak_drift_m),
        ratio(&base.peak_floor_accel_mps2, &samples.peak_floor_accel_mps2),
        base.peak_roof_disp_m / samples.peak_roof_disp_m
    );
    assert!(base.peak_roof_disp_m >= samples.peak_roof_disp_m);
    for i in 0..b.storeys() {
        assert!(base.peak_drift_m[i] >= samples.peak_drift_m[i]);
        assert!(base.peak_floor_accel_mps2[i] >= samples.peak_floor_accel_mps2[i]);
    }
    // and read on a grid 20 times finer than the record's (its samples, where the floor
    // accelerations have their kinks, among the instants) the peaks come up to the located ones
    // from below, within (ωh)²/8 of each for the building's highest braced frequency ω (a
    // quarter period is the default grid step h)
    let h_fine = rec.dt_s / 20.0;
    let omega_max = 2.0 * std::f64::consts::PI / (4.0 * h);
    let allowed = (omega_max * h_fine).powi(2) / 8.0;
    let fine = run(&b, &d, &load, 45.0, samples_on(h_fine));
    let mut gap = 0.0f64;
    for (c, s) in [
        (&base.peak_drift_m, &fine.peak_drift_m),
        (&base.peak_floor_accel_mps2, &fine.peak_floor_accel_mps2),
        (
            &vec![base.peak_base_shear_n, base.peak_roof_disp_m],
            &vec![fine.peak_base_shear_n, fine.peak_roof_disp_m],
        ),
    ] {
        for (c, s) in c.iter().zip(s.iter()) {
            assert!(c >= s, "a located peak {c} below the fine grid's reading {s}");
            gap = gap.max((c - s) / c);
        }
    }
    eprintln!("located peaks above a grid of dt/20's reading by at most {gap:.1e} (allowed {allowed:.1e})");
    assert!(gap < allowed, "{gap:e}");
}

#[test]
fn harmonic_ground_motion_closes_the_energy_account_on_any_grid() {
    let b = three_storey();
    let d = damped(&b, 0.1, SlipDistribution::Uniform);
    let load = GroundLoad::Harmonic { amp_mps2: 3.0, freq_rad_s: 2.0 * std::f64::consts::PI / 0.6 };
    let r1 = run(&b, &d, &load, 12.0, ExactOptions::default());
    let r2 = run(&b, &d, &load, 12.0, ExactOptions { max_step_s: Some(0.013), ..ExactOptions::default() });
    eprintln!("harmonic: residual {:.1e}, events {}", r1.energy.relative_residual(), r1.work.events);
    assert!(r1.work.events > 10);
    assert!(r1.energy.relative_residual().abs() < 1e-9);
    for i in 0..3 {
        assert!(rel(r1.peak_drift_m[i], r2.peak_drift_m[i]) < 1e-10);
        assert!(rel(r1.accumulated_slip_m[i], r2.accumulated_slip_m[i]) < 1e-10);
    }
}

#[test]
fn a_thirty_storey_building_runs_through_grazing_slip_ends_and_closes_its_energy() {
    // 30 storeys: the re-projection at each pattern switch costs ~1e-10 of the drift-velocity
    // scale, so a storey that has just stuck sees its velocity as noise of zero, and a drift
    // velocity can graze zero (d̈ ≈ 0 at ḋ = 0): both once made the run chatter between patterns
    let rec = common::rsn77(0.36);
    let n = 30;
    let b = Building::with_fundamental_period(&vec![1.0e5; n], &vec![1.0; n], 3.0, 0.05, (1, 2))
        .expect("building");
    let d = damped(&b, 0.05, SlipDistribution::WeightAbove);
    let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
    let r = run(&b, &d, &load, 41.7, ExactOptions::default());
    eprintln!("N = 30: residual {:.1e}, {:?}", r.energy.relative_residual(), r.work);
    assert!(r.work.events > 100);
    assert!(r.energy.relative_residual().abs() < 1e-9);
}

/// The largest relative difference between two runs' peaks, peak times, slips and energies
/// (relative to each list's largest entry).
fn largest_difference(a: &FrameResult, b: &FrameResult) -> f64 {
    let lists = |r: &FrameResult| {
        let e = r.energy;
        vec![
            r.peak_drift_m.clone(),
            r.peak_drift_time_s.clone(),
            r.peak_floor_accel_mps2.clone(),
            r.peak_damper_force_n.clone(),
            r.accumulated_slip_m.clone(),
            vec![r.peak_base_shear_n, r.peak_roof_disp_m],
            vec![e.input, e.kinetic, e.strain, e.viscous, e.damper],
        ]
    };
    let mut worst = 0.0f64;
    for (x, y) in lists(a).iter().zip(&lists(b)) {
        let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
        for (p, q) in x.iter().zip(y) {
            worst = worst.max((p - q).abs() / scale);
        }
    }
    worst
}

#[test]
fn the_structured_eigensolver_gives_the_general_ones_results() {
    // every pattern's modes from the tridiagonal structure or from faer's general 2N × 2N
    // eigendecomposition: the same runs to round-off, under a record and a harmonic, and a
    // building whose upper modes are overdamped takes those patterns to the general solver
    let rec = common::rsn77(0.36);
    let record = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
    let harmonic = GroundLoad::Harmonic { amp_mps2: 3.0, freq_rad_s: 2.0 * std::f64::consts::PI / 0.6 };
    let heavily_damped =
        Building::with_fundamental_period(&[1.0e5; 10], &[1.0; 10], 1.2, 0.5, (1, 2)).expect("building");
    let general = ExactOptions { eigensolver: exact::PatternEigensolver::General, ..ExactOptions::default() };
    // the last field: whether its patterns have overdamped modes
    for (name, b, load, t_end, overdamped) in [
        ("3 storeys, RSN77", three_storey(), &record, 45.0, false),
        ("10 storeys, RSN77", ten_storey(), &record, 45.0, false),
        ("10 storeys, harmonic", ten_storey(), &harmonic, 12.0, false),
        ("10 storeys, ξ = 0.5, RSN77", heavily_damped, &record, 45.0, true),
    ] {
        let d = damped(&b, 0.05, SlipDistribution::WeightAbove);
        let fast = run(&b, &d, load, t_end, ExactOptions::default());
        let reference = run(&b, &d, load, t_end, general);
        let diff = largest_difference(&fast, &reference);
        eprintln!(
            "{name}: largest difference {diff:.1e}; patterns {} ({} general) against {}",
            fast.work.pattern_factorisations,
            fast.work.general_eigensolves,
            reference.work.pattern_factorisations
        );
        assert!(diff < 1e-9, "{name}: the two eigensolvers' runs differ by {diff:e}");
        assert!(fast.work.events > 10, "{name}: the dampers slip");
        assert_eq!(reference.work.general_eigensolves, reference.work.pattern_factorisations);
        if overdamped {
            assert!(fast.work.general_eigensolves > 0, "{name}: overdamped modes go to the general solver");
        } else {
            assert_eq!(fast.work.general_eigensolves, 0, "{name}");
        }
    }
}
