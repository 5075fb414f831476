//! Stage `analysis` end to end on the paper's four records (the shared PEER set) and on the
//! synthetic stand-in set: the exact no-slip threshold τ* lies between the grid's last slipping
//! and first sticking τ on every row, and the tables have their columns.

use std::path::{Path, PathBuf};
use std::process::Command;

fn shared_ground_motions() -> Option<PathBuf> {
    let dir = std::env::var_os("FDAMP_SHARED_GROUND_MOTIONS").map(PathBuf::from)?;
    if dir.is_dir() {
        return Some(dir);
    }
    assert!(
        !std::env::var("FDAMP_REQUIRE_SHARED_DATA").is_ok_and(|v| v == "1"),
        "FDAMP_REQUIRE_SHARED_DATA=1 but FDAMP_SHARED_GROUND_MOTIONS={} is not a directory",
        dir.display()
    );
    None
}

/// A reduced grid (every paper τ, three γ², eight periods) on `motions`.
fn config(motions: &str) -> String {
    format!(
        "{motions}\n\
         [frequency_response]\nbeta = [0.5, 1.0, 2.0, 4.0]\ngamma2 = [1.0]\ntau = [0.02, 0.1]\n\
         models = [\"damper_assembly\", \"elasto_plastic\"]\n\
         [spectra]\nperiods_s = {{ min = 0.05, max = 5.0, count = 8, spacing = \"log\" }}\ngamma2 = [0.25, 1.0, 5.0]\n\
         models = [\"damper_assembly\", \"elasto_plastic\"]\n"
    )
}

/// The continuous optimum of elasto_plastic is at least as good as the best grid τ of the
/// spectra table (every grid τ lies in its search range, or above τ* where the response is the
/// no-slip one it also evaluates), and within its band.
fn check_optimum(dir: &Path) {
    let read = |f: &str| tables::read_parquet(&dir.join(f), None).expect("table");
    let opt = read("results/analysis/optimal_slip.parquet");
    let sp = read("results/spectra/spectra.parquet");
    let (orec, omodel, og2, operiod, onorm, method) = (
        opt.strs("record").expect("col"),
        opt.strs("model").expect("col"),
        opt.f64s("gamma2").expect("col"),
        opt.f64s("period_s").expect("col"),
        opt.f64s("normalized_at_opt").expect("col"),
        opt.strs("method").expect("col"),
    );
    let (srec, smodel, sg2, speriod, snorm) = (
        sp.strs("record").expect("col"),
        sp.strs("model").expect("col"),
        sp.f64s("gamma2").expect("col"),
        sp.f64s("period_s").expect("col"),
        sp.f64s("normalized").expect("col"),
    );
    let mut checked = 0;
    for i in 0..opt.rows() {
        let grid_best = (0..sp.rows())
            .filter(|&k| {
                srec[k] == orec[i] && smodel[k] == omodel[i] && sg2[k] == og2[i] && speriod[k] == operiod[i]
            })
            .map(|k| snorm[k])
            .fold(f64::INFINITY, f64::min);
        if method[i] == "continuous" {
            assert!(
                onorm[i] <= grid_best * (1.0 + 1e-9),
                "row {i}: continuous {} above the grid's {grid_best}",
                onorm[i]
            );
            checked += 1;
        } else {
            assert_eq!(onorm[i], grid_best, "row {i}: the grid optimum is the grid's minimum");
        }
    }
    assert!(checked > 0);
    let (lo, hi, t) = (
        opt.f64s("tau_band_lo").expect("col"),
        opt.f64s("tau_band_hi").expect("col"),
        opt.f64s("tau_opt").expect("col"),
    );
    assert!((0..opt.rows()).all(|i| lo[i] <= t[i] && t[i] <= hi[i]), "the band holds the optimum");
    // an optimum at the search's floor sits next to the τ → 0 limit, the bare frame: its peak
    // cannot be far below the bare frame's, and the flag marks exactly the lowest interval
    let (floor, star) = (opt.bools("at_search_floor").expect("col"), opt.f64s("tau_star").expect("col"));
    for i in (0..opt.rows()).filter(|&i| method[i] == "continuous") {
        let lowest_interval = 1000f64.powf(1.0 / 31.0) * 1e-3 * star[i];
        assert_eq!(
            floor[i],
            t[i] <= lowest_interval * (1.0 + 1e-12),
            "row {i}: τ_opt {} τ* {}",
            t[i],
            star[i]
        );
        if floor[i] {
            assert!(onorm[i] > 0.9, "row {i}: at the floor yet {} of the bare frame", onorm[i]);
        }
    }
}

fn run(dir: &Path, cfg: &str) -> (tables::Table, tables::Table) {
    std::fs::write(dir.join("study.toml"), cfg).expect("write config");
    for stage in ["motions", "frequency_response", "spectra", "analysis"] {
        let out = Command::new(env!("CARGO_BIN_EXE_fdamp"))
            .args(["stage", stage, "--config"])
            .arg(dir.join("study.toml"))
            .arg("--results")
            .arg(dir.join("results"))
            .output()
            .expect("fdamp runs");
        assert!(out.status.success(), "{stage}: {}", String::from_utf8_lossy(&out.stderr));
    }
    let read = |f: &str| tables::read_parquet(&dir.join("results/analysis").join(f), None).expect("table");
    (read("no_slip.parquet"), read("no_slip_boundary.parquet"))
}

fn check_no_slip(t: &tables::Table, records: usize) {
    assert_eq!(t.rows(), records * 3 * 8, "one row per record, γ² and period");
    let ok = t.bools("consistent").expect("col");
    let bad: Vec<usize> = (0..t.rows()).filter(|&i| !ok[i]).collect();
    assert!(bad.is_empty(), "τ* outside the grid's bracket on rows {bad:?}");
    let (star, psa, g2) = (
        t.f64s("tau_star").expect("col"),
        t.f64s("psa_stiffened_g").expect("col"),
        t.f64s("gamma2").expect("col"),
    );
    for i in 0..t.rows() {
        assert!(
            (star[i] - g2[i] / (1.0 + g2[i]) * psa[i]).abs() <= 1e-12 * star[i],
            "τ* = γ²/(1+γ²) PSA_s/g"
        );
    }
    // both bounds occur: the grid brackets thresholds from both sides somewhere
    assert!(t.opt_f64s("tau_slipped_max_grid").expect("col").iter().any(Option::is_some));
    assert!(t.opt_f64s("tau_stuck_min_grid").expect("col").iter().any(Option::is_some));
}

#[test]
fn the_no_slip_threshold_is_consistent_with_the_grid_on_the_synthetic_set() {
    let t = tempfile::tempdir().expect("tempdir");
    let (no_slip, boundary) =
        run(t.path(), &config("[motions]\ndir = \"none\"\nrecords = [\"X.AT2\"]\nsynthetic_fallback = true"));
    check_no_slip(&no_slip, 4);
    check_optimum(t.path());
    assert!(no_slip.bools("synthetic").expect("col").iter().all(|s| *s));
    assert_eq!(boundary.rows(), 2);
    let rule = boundary.f64s("beta_rule_paper").expect("col");
    assert_eq!(rule, &[3.0, 3.0], "the paper's β > 1 + 2γ²");
    let m = tables::read_parquet(&t.path().join("results/analysis/model_agreement.parquet"), None)
        .expect("table");
    assert_eq!(m.rows(), 4 * 3 * 7 * 8 + 4 * 2, "every spectra and frequency-response pair");
}

#[test]
fn the_no_slip_threshold_is_consistent_with_the_grid_on_the_real_records() {
    let Some(gm) = shared_ground_motions() else {
        eprintln!("SKIP: FDAMP_SHARED_GROUND_MOTIONS is not set");
        return;
    };
    let t = tempfile::tempdir().expect("tempdir");
    let motions = format!(
        "[motions]\ndir = {:?}\nrecords = [\"RSN77_SFERN_PUL164.AT2\", \"SUBST_RSN1013_NORTHR_LDM064.AT2\", \
         \"RSN825_CAPEMEND_CPM000.AT2\", \"SUBST_RSN1148_KOCAELI_ARE090.AT2\"]",
        gm.display().to_string()
    );
    let (no_slip, _) = run(t.path(), &config(&motions));
    check_no_slip(&no_slip, 4);
    check_optimum(t.path());
    assert!(no_slip.bools("synthetic").expect("col").iter().all(|s| !*s));
}
