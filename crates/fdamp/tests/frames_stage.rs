//! Stage `frames` end to end on two generated records and a 2-storey building: the tables have
//! their columns; a τ too large ever to slip gives the stiffened building's drifts and roof
//! displacement (run here through the `frames` crate) with no slip; a τ → 0 gives the bare
//! frame's; energy accounts close to round-off; the no-slip threshold τ* of `optimum.parquet`
//! separates slipping from sticking runs, and its optimum is no worse than a brute-force scan's.

use std::path::Path;
use std::process::Command;

const CONFIG: &str = r#"
[motions]
dir = "gm"
records = ["A.AT2", "B.AT2"]

[frames]
models = ["elasto_plastic"]
gamma2 = [1.0]
tau = [0.000001, 0.05, 1000.0]
slip_distribution = ["weight_above", "uniform"]

[[frames.buildings]]
name = "two"
mass_kg = [2.0, 1.0]
stiffness_profile = [1.5, 1.0]
fundamental_period_s = 0.4
"#;

fn write_record(path: &Path, seed: u64, pga: f64) {
    let mut spec = motion::SyntheticSpec::preset_set()[0].clone();
    spec.seed = seed;
    spec.duration_s = 6.0;
    spec.strong_end_s = 3.0;
    spec.pga_g = pga;
    std::fs::write(path, motion::write_at2(&motion::synthesize(&spec))).expect("write record");
}

fn stage(dir: &Path, name: &str) {
    let out = Command::new(env!("CARGO_BIN_EXE_fdamp"))
        .args(["stage", name, "--config"])
        .arg(dir.join("study.toml"))
        .arg("--results")
        .arg(dir.join("results"))
        .output()
        .expect("fdamp runs");
    assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
}

fn table(dir: &Path, file: &str) -> tables::Table {
    tables::read_parquet(&dir.join("results").join(file), None).expect("table")
}

#[test]
fn frames_stage_tables_and_their_limits() {
    let t = tempfile::tempdir().expect("tempdir");
    let dir = t.path();
    std::fs::create_dir_all(dir.join("gm")).expect("mkdir");
    write_record(&dir.join("gm/A.AT2"), 1, 0.5);
    write_record(&dir.join("gm/B.AT2"), 2, 0.2);
    std::fs::write(dir.join("study.toml"), CONFIG).expect("write config");
    stage(dir, "motions");
    stage(dir, "frames");

    // --- modes: one row per (building, mode, floor); effective masses sum to the total mass
    let m = table(dir, "frames/modes.parquet");
    assert_eq!(m.rows(), 4, "2 modes x 2 floors");
    let (mode, floor, period, eff) = (
        m.i64s("mode").expect("col"),
        m.i64s("floor").expect("col"),
        m.f64s("period_s").expect("col"),
        m.f64s("effective_mass_kg").expect("col"),
    );
    for col in ["building", "participation", "shape", "storey_stiffness_n_per_m", "mass_kg"] {
        assert!(m.names().iter().any(|n| n == col), "modes.parquet lacks {col}");
    }
    assert!((period[0] - 0.4).abs() < 1e-12, "T1 scaled to 0.4 s: {}", period[0]);
    let total: f64 = (0..4).filter(|&i| floor[i] == 1).map(|i| eff[i]).sum();
    assert!((total - 3.0).abs() < 1e-12, "sum of effective masses {total}");
    assert_eq!(mode, &[1, 1, 2, 2]);

    // --- response: 2 records x 3 τ x 2 distributions x 2 storeys
    let r = table(dir, "frames/response.parquet");
    assert_eq!(r.rows(), 24);
    assert_eq!(table(dir, "frames/failures.parquet").rows(), 0);
    let f = |c: &str| r.f64s(c).unwrap_or_else(|e| panic!("{c}: {e}"));
    for c in ["record", "building", "model", "integrator", "slip_distribution"] {
        r.strs(c).unwrap_or_else(|e| panic!("{c}: {e}"));
    }
    r.i64s("storey").expect("col");
    r.bools("synthetic").expect("col");
    let (tau, drift, bare, ratio, slip, resid) = (
        f("tau"),
        f("peak_drift_m"),
        f("bare_peak_drift_m"),
        f("drift_ratio"),
        f("accumulated_slip_m"),
        f("energy_residual"),
    );
    let (acc, bare_acc, acc_ratio) =
        (f("peak_floor_accel_mps2"), f("bare_peak_floor_accel_mps2"), f("accel_ratio"));
    let (roof, bare_roof, roof_ratio) =
        (f("peak_roof_disp_m"), f("bare_peak_roof_disp_m"), f("roof_disp_ratio"));
    let (base, bare_base, base_ratio) =
        (f("peak_base_shear_n"), f("bare_peak_base_shear_n"), f("base_shear_ratio"));
    for c in ["peak_damper_force_n", "dissipated_energy_j", "slip_force_n", "peak_base_shear_n"] {
        assert!(f(c).iter().all(|x| x.is_finite() && *x >= 0.0), "{c}");
    }
    for i in 0..r.rows() {
        assert!(resid[i].abs() < 1e-9, "row {i}: energy residual {}", resid[i]);
        assert!(
            (ratio[i] - drift[i] / bare[i]).abs() < 1e-15
                && (acc_ratio[i] - acc[i] / bare_acc[i]).abs() < 1e-15
                && (roof_ratio[i] - roof[i] / bare_roof[i]).abs() < 1e-15
                && (base_ratio[i] - base[i] / bare_base[i]).abs() < 1e-15
        );
        if tau[i] < 1e-3 {
            assert!((ratio[i] - 1.0).abs() < 1e-3, "row {i}: tau -> 0 is the bare frame: {}", ratio[i]);
            assert!((roof_ratio[i] - 1.0).abs() < 1e-3, "row {i}: roof {}", roof_ratio[i]);
        }
        if tau[i] > 100.0 {
            assert_eq!(slip[i], 0.0, "row {i}: never slips");
        }
    }

    // --- τ too large to slip: the stiffened building, through the frames crate itself
    let recs = table(dir, "motions/records.parquet");
    let summary = table(dir, "motions/summary.parquet");
    let (names, dts) = (summary.strs("record").expect("col"), summary.f64s("dt_s").expect("col"));
    let (rec_col, acc_col) = (recs.strs("record").expect("col"), recs.f64s("accel_mps2").expect("col"));
    let b = frames::Building::with_fundamental_period(&[2.0, 1.0], &[1.5, 1.0], 0.4, 0.05, (1, 2))
        .expect("building");
    let dampers = frames::StoreyDampers::stiffened(frames::StoreyDampers::braces_from_gamma2(&b, 1.0));
    let rrec = r.strs("record").expect("col");
    let storey = r.i64s("storey").expect("col");
    let mut checked = 0;
    for (k, name) in names.iter().enumerate() {
        let a: Vec<f64> = rec_col.iter().zip(acc_col).filter(|(n, _)| *n == name).map(|(_, a)| *a).collect();
        let load = frames::GroundLoad::Record { dt_s: dts[k], accel_mps2: &a };
        let t_end = (a.len() - 1) as f64 * dts[k];
        let opts = frames::exact::ExactOptions::default();
        let stiff = frames::exact::run(&b, &dampers, &load, t_end, &opts, &mut frames::NullFrameSink)
            .expect("stiffened run");
        for i in (0..r.rows()).filter(|&i| rrec[i] == *name && tau[i] > 100.0) {
            let s = storey[i] as usize - 1;
            let want = stiff.peak_drift_m[s];
            assert!((drift[i] - want).abs() <= 1e-9 * want, "row {i}: {} vs stiffened {want}", drift[i]);
            let want = stiff.peak_roof_disp_m;
            assert!((roof[i] - want).abs() <= 1e-9 * want, "row {i}: roof {} vs stiffened {want}", roof[i]);
            checked += 1;
        }
    }
    assert_eq!(checked, 8, "2 records x 2 distributions x 2 storeys");

    // --- the optimum: one row per record and distribution
    let o = table(dir, "frames/optimum.parquet");
    assert_eq!(o.rows(), 4, "2 records x 2 distributions");
    let of = |c: &str| o.f64s(c).unwrap_or_else(|e| panic!("{c}: {e}"));
    let (orec, odist) = (o.strs("record").expect("col"), o.strs("slip_distribution").expect("col"));
    let (star, opt, at_opt) = (of("tau_star"), of("tau_opt"), of("roof_disp_ratio_at_opt"));
    let (lo, hi) = (of("tau_band_lo"), of("tau_band_hi"));
    for c in ["max_drift_ratio_at_opt", "base_shear_ratio_at_opt", "band"] {
        assert!(of(c).iter().all(|x| x.is_finite() && *x > 0.0), "{c}");
    }
    o.bools("at_search_floor").expect("col");
    o.i64s("runs").expect("col");
    let opts = frames::exact::ExactOptions::default();
    for k in 0..o.rows() {
        let rk = names.iter().position(|n| *n == orec[k]).expect("record");
        let a: Vec<f64> =
            rec_col.iter().zip(acc_col).filter(|(n, _)| **n == orec[k]).map(|(_, a)| *a).collect();
        let load = frames::GroundLoad::Record { dt_s: dts[rk], accel_mps2: &a };
        let t_end = (a.len() - 1) as f64 * dts[rk];
        let dist: frames::SlipDistribution = odist[k].parse().expect("distribution");
        let kb = frames::StoreyDampers::braces_from_gamma2(&b, 1.0);
        let run = |tau: f64| {
            let d = frames::StoreyDampers::elasto_plastic(kb.clone(), dist.slip_forces(&b, tau, 9.81));
            frames::exact::run(&b, &d, &load, t_end, &opts, &mut frames::NullFrameSink).expect("run")
        };
        let slips = |tau: f64| run(tau).accumulated_slip_m.iter().sum::<f64>();
        // τ* separates the runs that slip from those that do not
        assert_eq!(slips(star[k] * 1.001), 0.0, "row {k}: no slip just above tau* = {}", star[k]);
        assert!(slips(star[k] * 0.999) > 0.0, "row {k}: slip just below tau* = {}", star[k]);
        // the search's optimum is no worse than a brute-force scan of the same range
        let bare = frames::exact::run(
            &b,
            &frames::StoreyDampers::elastic(2),
            &load,
            t_end,
            &opts,
            &mut frames::NullFrameSink,
        )
        .expect("bare run")
        .peak_roof_disp_m;
        let brute = (0..120)
            .map(|i| star[k] * 1e-3 * 1000f64.powf(i as f64 / 119.0))
            .map(|tau| run(tau).peak_roof_disp_m / bare)
            .fold(f64::INFINITY, f64::min);
        assert!(at_opt[k] <= brute * (1.0 + 1e-3), "row {k}: search {} vs brute force {brute}", at_opt[k]);
        let direct = run(opt[k]).peak_roof_disp_m / bare;
        assert!((direct - at_opt[k]).abs() < 1e-6, "row {k}: ratio at tau_opt {direct} vs {}", at_opt[k]);
        assert!(lo[k] <= opt[k] && opt[k] <= hi[k] && hi[k] <= star[k] * (1.0 + 1e-12));
    }
}
