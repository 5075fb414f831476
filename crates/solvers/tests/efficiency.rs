//! Accuracy at equal cost on a ground motion: the step RK4 needs for a peak |u| within 1e-4 of
//! the right answer, against the exact integrator (elasto_plastic) and the Rosenbrock methods (damper_assembly).
//! It doubles as the paper's step-size finding for ground motion, and pins the settings the
//! benchmarks in `benches/kernels.rs` time. Counts, not times, are asserted here.
//!
//! The case (`tests/common/mod.rs`): frame T = 0.5 s, ξ = 0.05, m = 1 kg; damper γ² = 1,
//! τ = 0.06 (f_s = 0.06 · 9.81 N), α = 100 s/m for the assembly; RSN77_SFERN_PUL164 (4172
//! samples at 0.01 s) scaled to PGA 0.36 g with g = 9.81, run to its last sample.
//!
//! A setting is *reliable* when it and every finer setting of its ladder meet 1e-4: RK4 on the
//! elasto-plastic form does not converge monotonically (its right-hand side jumps at yield, so
//! the error is O(dt) with a sign that depends on where yield falls in a step), and RK4 on the
//! assembly is stability-limited (wrong by up to 400 % above a critical step without diverging,
//! right to 1e-6 just below it).
//!
//! What the searches find (2026-12, RSN77):
//! - elasto_plastic: RK4 needs dt = 2e-5 s (500 steps per sample, 8.3e6 evaluations); coarser
//!   steps meet 1e-4 by luck (6.25e-5 s) and miss it again (5e-5 s, 2.5e-5 s). The exact
//!   integrator takes 4171 steps and 15 885 closed-form evaluations (525× fewer).
//! - damper_assembly, α = 100: RK4 needs dt = 0.01/11 s (183 525 force evaluations). The
//!   Rosenbrock methods end a step on each of the record's 4171 kinks, so their evaluations per
//!   step set the ratio: RODAS4 (6 a step) is reliable from rtol 2e-4 with 28 139 (6.5× fewer),
//!   RODAS3 (3 a step) from 1e-4 with 17 916 (10.2×), ROS3 (2 a step) from 5e-5 with 13 346
//!   (**13.8×**; 9.3× if each of its 6 488 Jacobians is counted as an evaluation too).
//! - damper_assembly, α = 1000: RK4 needs dt = 8e-5 s (2.1e6); RODAS4 60×, RODAS3 78×, ROS3 115×.
//! - wall time (`cargo xtask bench --kernels-only`) is the fair comparison of unequal
//!   evaluations: see `benches/kernels.rs`.

mod common;

use common::{Record, case, damper, record};
use models::DamperKind;
use solvers::{Integrator, PeakSink, RunStats, simulate};

const TOL: f64 = 1e-4;
const EXACT: Integrator = Integrator::Exact { max_step_s: None };

/// RK4 steps: the record's dt divided by these, coarse to fine (so steps end on the samples).
const RK4_DIVISORS: [u32; 33] = [
    1, 2, 3, 4, 5, 6, 8, 10, 11, 12, 14, 16, 20, 25, 32, 40, 50, 64, 80, 100, 125, 160, 200, 250, 320, 400,
    500, 640, 800, 1000, 1250, 1600, 2000,
];
/// RODAS4 tolerances, coarse to fine.
const RTOLS: [f64; 13] = [1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5, 1e-6, 1e-7, 1e-8];

/// One run: the table's row.
struct Row {
    integrator: &'static str,
    setting: f64,
    peak_m: f64,
    rel_err: f64,
    stats: Option<RunStats>,
}

fn run(rec: &Record, kind: DamperKind, alpha: f64, integrator: Integrator, reference: f64) -> Row {
    let d = models::DamperSpec { alpha_s_per_m: alpha, ..damper(kind) };
    let mut sink = PeakSink::default();
    let setting = match integrator {
        Integrator::Rk4 { dt_s } => dt_s,
        Integrator::Rodas4 { rtol } | Integrator::Rodas3 { rtol } | Integrator::Ros3 { rtol } => rtol,
        _ => f64::NAN,
    };
    match simulate(&case(rec, d, integrator), &mut sink) {
        Ok(stats) => Row {
            integrator: integrator.name(),
            setting,
            peak_m: sink.peak_disp,
            rel_err: sink.peak_disp / reference - 1.0,
            stats: Some(stats),
        },
        // a diverged RK4 run is an inaccurate one
        Err(_) => Row {
            integrator: integrator.name(),
            setting,
            peak_m: f64::NAN,
            rel_err: f64::INFINITY,
            stats: None,
        },
    }
}

fn print_table(title: &str, rows: &[Row]) {
    println!("{title}");
    println!(
        "  {:<8} {:>11} {:>15} {:>10} {:>10} {:>11}",
        "method", "setting", "peak |u|, m", "rel. err", "steps", "rhs_evals"
    );
    for r in rows {
        let (steps, evals) = r.stats.map_or((0, 0), |s| (s.work.steps, s.work.rhs_evals));
        println!(
            "  {:<8} {:>11.4e} {:>15.9e} {:>10.2e} {:>10} {:>11}",
            r.integrator, r.setting, r.peak_m, r.rel_err, steps, evals
        );
    }
}

/// The coarsest row from which on every row meets the tolerance, if any.
fn reliable(rows: &[Row]) -> Option<&Row> {
    let first_fine = rows.iter().rposition(|r| !(r.rel_err.abs() <= TOL)).map_or(0, |i| i + 1);
    rows.get(first_fine)
}

fn evals(r: &Row) -> u64 {
    r.stats.map_or(u64::MAX, |s| s.work.rhs_evals)
}

#[test]
fn elasto_plastic_rk4_needs_500_steps_a_sample_where_exact_needs_one() {
    let rec = record();
    let mut ex = PeakSink::default();
    let exact = simulate(&case(&rec, damper(DamperKind::ElastoPlastic), EXACT), &mut ex).expect("exact runs");
    let reference = ex.peak_disp;
    let rows: Vec<Row> = RK4_DIVISORS
        .iter()
        .map(|&n| {
            let dt = rec.dt_s / f64::from(n);
            run(&rec, DamperKind::ElastoPlastic, 0.0, Integrator::Rk4 { dt_s: dt }, reference)
        })
        .collect();
    println!("record {} ({} samples at {} s)", rec.name, rec.accel_mps2.len(), rec.dt_s);
    print_table(
        "elasto_plastic",
        &[Row {
            integrator: "exact",
            setting: f64::NAN,
            peak_m: reference,
            rel_err: 0.0,
            stats: Some(exact),
        }],
    );
    print_table("", &rows);
    let rk4 = reliable(&rows).expect("RK4 meets 1e-4 at the finest step");
    let (rk4_evals, exact_evals) = (evals(rk4), exact.work.rhs_evals);
    println!(
        "RK4 is reliable from dt = {:.4e} s: {rk4_evals} evaluations, {:.0}× the exact integrator's {exact_evals}",
        rk4.setting,
        rk4_evals as f64 / exact_evals as f64
    );
    // the exact integrator steps on the samples and locates every yield and slip end
    assert_eq!(exact.work.steps, rec.accel_mps2.len() as u64 - 1);
    assert!(exact.work.events > 10, "{:?}", exact.work);
    if rec.real {
        assert_eq!(rk4.setting, common::RK4_DT_ELASTO_PLASTIC_S, "update the pinned step and the doc");
        // and early luck is not reliability: coarser steps that meet 1e-4 exist, then miss again
        let lucky = rows.iter().position(|r| r.rel_err.abs() <= TOL).expect("some step meets 1e-4");
        assert!(rows[lucky].setting > rk4.setting, "RK4 on a jumping rhs converges erratically");
        assert!(rk4_evals > 400 * exact_evals, "{rk4_evals} vs {exact_evals}");
        assert!(exact_evals < 4 * exact.work.steps, "{:?}", exact.work);
    }
}

/// RK4 (paper's form) and RODAS4, RODAS3, ROS3 (slip-rate form) on damper_assembly at `alpha`
/// against RODAS4 at rtol 1e-10: the ladders, in that order.
fn assembly_search(rec: &Record, alpha: f64, finest_divisor: u32) -> [Vec<Row>; 4] {
    let kind = DamperKind::DamperAssembly;
    let reference = run(rec, kind, alpha, Integrator::Rodas4 { rtol: 1e-10 }, 1.0).peak_m;
    let rk4: Vec<Row> = RK4_DIVISORS
        .iter()
        .filter(|&&n| n <= finest_divisor)
        .map(|&n| run(rec, kind, alpha, Integrator::Rk4 { dt_s: rec.dt_s / f64::from(n) }, reference))
        .collect();
    let rodas: Vec<Row> =
        RTOLS.iter().map(|&rtol| run(rec, kind, alpha, Integrator::Rodas4 { rtol }, reference)).collect();
    print_table(
        &format!("damper_assembly, α = {alpha} s/m (reference: rodas4 rtol 1e-10, peak {reference:.9e} m)"),
        &rk4,
    );
    print_table("", &rodas);
    let rodas3: Vec<Row> =
        RTOLS.iter().map(|&rtol| run(rec, kind, alpha, Integrator::Rodas3 { rtol }, reference)).collect();
    print_table("", &rodas3);
    let ros3: Vec<Row> =
        RTOLS.iter().map(|&rtol| run(rec, kind, alpha, Integrator::Ros3 { rtol }, reference)).collect();
    print_table("", &ros3);
    [rk4, rodas, rodas3, ros3]
}

#[test]
fn rosenbrock_methods_need_fewer_force_evaluations_than_rk4_on_the_assembly() {
    let rec = record();
    let samples = rec.accel_mps2.len() as u64;
    // (α, RK4 step, RODAS4 rtol, RK4/RODAS4, RK4/RODAS3, RK4/ROS3)
    let mut found = Vec::new();
    for (alpha, finest) in [(100.0, 100), (1000.0, 200)] {
        let [rk4, rodas4, rodas3, ros3] = assembly_search(&rec, alpha, finest);
        let a = reliable(&rk4).expect("RK4 meets 1e-4 at its finest step");
        let ratio = |rows: &[Row], name: &str| {
            let r = reliable(rows).unwrap_or_else(|| panic!("{name} meets 1e-4 at its finest tolerance"));
            let q = evals(a) as f64 / evals(r) as f64;
            let jac = r.stats.map_or(0, |s| s.work.jacobian_evals);
            println!(
                "α = {alpha}: {name} reliable from rtol {:.0e}: {} force evaluations (+ {jac} Jacobians), {q:.1}× fewer than RK4's {} at dt = {:.4e} s",
                r.setting,
                evals(r),
                evals(a),
                a.setting
            );
            (r.setting, q)
        };
        let (rtol4, q4) = ratio(&rodas4, "RODAS4");
        let (_, q3) = ratio(&rodas3, "RODAS3");
        let (rtol_ros3, qr) = ratio(&ros3, "ROS3");
        if rec.real && alpha == 100.0 {
            assert_eq!(rtol_ros3, common::ROS3_RTOL_ASSEMBLY, "update the pinned tolerance and the doc");
        }
        // RODAS4 stops at every kink of the record, at ≥ 6 evaluations a step
        let b = reliable(&rodas4).expect("RODAS4");
        assert!(evals(b) >= 6 * (samples - 1), "{}", evals(b));
        found.push((alpha, a.setting, rtol4, q4, q3, qr));
    }
    println!("(α, RK4 dt, RODAS4 rtol, RK4/RODAS4, RK4/RODAS3, RK4/ROS3): {found:?}");
    if rec.real {
        let (_, dt, rtol, q4, q3, qr) = found[0];
        assert_eq!(dt, common::RK4_DT_ASSEMBLY_S, "update the pinned step and the doc");
        assert_eq!(rtol, common::RODAS4_RTOL_ASSEMBLY, "update the pinned tolerance and the doc");
        // measured 6.5×, 10.2×, 13.8× at α = 100 (module doc)
        assert!(q4 > 5.5 && q3 > 9.0, "α = 100: RODAS4 {q4:.2}×, RODAS3 {q3:.2}×");
        assert!(qr >= 10.0, "α = 100: ROS3 {qr:.2}× (the issue asks ≥ 10×)");
        let (_, _, _, q4, q3, qr) = found[1];
        assert!(q4 > 40.0 && q3 > 60.0 && qr > 80.0, "α = 1000: {q4:.1}×, {q3:.1}×, {qr:.1}×");
    }
}
