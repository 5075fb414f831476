//! Which records a study runs on: a missing listed record is an error naming it and the
//! directory; the synthetic stand-in set only when the config opts in and none is present; a
//! pattern takes a whole directory of records in name order.

use pipeline::{Manifest, Stage};
use std::path::Path;
use std::process::Command;

fn write_record(path: &Path, seed: u64) {
    let mut spec = motion::SyntheticSpec::preset_set()[0].clone();
    spec.seed = seed;
    spec.duration_s = 3.0;
    spec.strong_end_s = 1.5;
    spec.name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("r").to_string();
    std::fs::write(path, motion::write_at2(&motion::synthesize(&spec))).expect("write record");
}

fn motions(dir: &Path, config: &str) -> std::process::Output {
    std::fs::write(dir.join("study.toml"), config).expect("write config");
    Command::new(env!("CARGO_BIN_EXE_fdamp"))
        .args(["stage", "motions", "--config"])
        .arg(dir.join("study.toml"))
        .arg("--results")
        .arg(dir.join("results"))
        .output()
        .expect("fdamp runs")
}

#[test]
fn a_misspelt_record_is_an_error_not_a_synthetic_study() {
    let t = tempfile::tempdir().expect("tempdir");
    std::fs::create_dir_all(t.path().join("gm")).expect("mkdir");
    write_record(&t.path().join("gm/A.AT2"), 1);
    let out = motions(t.path(), "[motions]\ndir = \"gm\"\nrecords = [\"nope.AT2\"]\n");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "must fail");
    assert!(err.contains("nope.AT2") && err.contains("gm") && err.contains("study.toml"), "{err}");
    assert!(err.contains("synthetic_fallback"), "says how to opt in: {err}");
    assert!(Manifest::read(&t.path().join("results"), Stage::Motions).expect("readable").is_none());

    // one present, one missing: an error even with the fallback (a partial set is neither)
    let cfg = "[motions]\ndir = \"gm\"\nrecords = [\"A.AT2\", \"nope.AT2\"]\nsynthetic_fallback = true\n";
    let out = motions(t.path(), cfg);
    assert!(!out.status.success(), "{}", String::from_utf8_lossy(&out.stdout));
    assert!(String::from_utf8_lossy(&out.stderr).contains("1 of 2"));

    // opted in, none present: the synthetic set, said so
    let cfg = "[motions]\ndir = \"gm\"\nrecords = [\"nope.AT2\"]\nsynthetic_fallback = true\n";
    let out = motions(t.path(), cfg);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let m = Manifest::read(&t.path().join("results"), Stage::Motions).expect("readable").expect("written");
    assert!(m.synthetic && m.notes.iter().any(|n| n.contains("SYNTHETIC")), "{:?}", m.notes);
}

#[test]
fn a_pattern_takes_every_matching_record_in_name_order() {
    let t = tempfile::tempdir().expect("tempdir");
    let gm = t.path().join("suite");
    std::fs::create_dir_all(&gm).expect("mkdir");
    let names: Vec<String> = (0..12).rev().map(|i| format!("REC{i:03}")).collect();
    for (k, n) in names.iter().enumerate() {
        write_record(&gm.join(format!("{n}.AT2")), k as u64 + 1);
    }
    std::fs::write(gm.join("README.txt"), "not a record").expect("write");
    let out = motions(t.path(), "[motions]\ndir = \"suite\"\nrecords = \"*.AT2\"\n");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary =
        tables::read_parquet(&t.path().join("results/motions/summary.parquet"), None).expect("table");
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(summary.strs("record").expect("col"), sorted.as_slice(), "all twelve, in name order");
    let m = Manifest::read(&t.path().join("results"), Stage::Motions).expect("readable").expect("written");
    assert_eq!(m.inputs.len(), 12, "every file is an input of the fingerprint");
    // the files were written by motion::synthesize: generated, wherever they are read from
    assert!(
        m.synthetic && m.notes.iter().any(|n| n.contains("12 of the 12 records are SYNTHETIC")),
        "{:?}",
        m.notes
    );
    assert!(summary.bools("synthetic").expect("col").iter().all(|&s| s));

    // a pattern that matches nothing is an error naming it
    let out = motions(t.path(), "[motions]\ndir = \"suite\"\nrecords = \"*.at2\"\n");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("*.at2") && err.contains("matches no file"), "{err}");
}

#[test]
fn figures_draw_the_first_records_and_the_tables_hold_all() {
    let t = tempfile::tempdir().expect("tempdir");
    let gm = t.path().join("suite");
    std::fs::create_dir_all(&gm).expect("mkdir");
    for k in 0..7 {
        write_record(&gm.join(format!("REC{k:03}.AT2")), k + 1);
    }
    let cfg = "[motions]\ndir = \"suite\"\nrecords = \"*.AT2\"\n\
               [validation]\nt_end_s = 5.0\n\
               [frequency_response]\nbeta = [1.0]\ngamma2 = [1.0]\ntau = [0.1]\n\
               [spectra]\nperiods_s = [0.3, 1.0]\ngamma2 = [1.0]\ntau = [0.1]\n\
               [frames]\ntau = [0.05]\nslip_distribution = [\"uniform\"]\n\
               [[frames.buildings]]\nname = \"two\"\nmass_kg = [1.0, 1.0]\nstiffness_profile = [1.0, 1.0]\n\
               fundamental_period_s = 0.5\n\
               [report]\nfig06_gamma2 = [1.0]\nfig06_tau = [0.1]\nspectra_gamma2 = [1.0]\nfigure_records = 3\n";
    std::fs::write(t.path().join("study.toml"), cfg).expect("write config");
    for stage in Stage::ALL {
        let out = Command::new(env!("CARGO_BIN_EXE_fdamp"))
            .args(["stage", stage.name(), "--config"])
            .arg(t.path().join("study.toml"))
            .arg("--results")
            .arg(t.path().join("results"))
            .output()
            .expect("fdamp runs");
        assert!(out.status.success(), "{stage}: {}", String::from_utf8_lossy(&out.stderr));
    }
    let sp = tables::read_parquet(&t.path().join("results/spectra/spectra.parquet"), None).expect("table");
    let mut recs: Vec<&String> = sp.strs("record").expect("col").iter().collect();
    recs.dedup();
    assert_eq!(recs.len(), 7, "the table holds every record");
    let svg =
        std::fs::read_to_string(t.path().join("results/report/fig08_spectra_gamma2_1.svg")).expect("fig 8");
    assert!(svg.contains("REC000") && svg.contains("REC002"), "the first three are drawn");
    assert!(!svg.contains("REC003") && !svg.contains("REC006"), "the others are not");
    assert!(svg.contains("records 1–3 of 7"), "and the figure says so");
}

#[test]
fn a_recorded_file_beside_a_generated_one_is_marked_per_record() {
    let t = tempfile::tempdir().expect("tempdir");
    let gm = t.path().join("gm");
    std::fs::create_dir_all(&gm).expect("mkdir");
    write_record(&gm.join("GEN.AT2"), 1);
    // the same values under a recorded record's title line
    let mut spec = motion::SyntheticSpec::preset_set()[0].clone();
    spec.duration_s = 3.0;
    spec.strong_end_s = 1.5;
    let mut rec = motion::synthesize(&spec);
    rec.header.title = "PEER NGA STRONG MOTION DATABASE RECORD".into();
    std::fs::write(gm.join("REC.AT2"), motion::write_at2(&rec)).expect("write");
    let out = motions(t.path(), "[motions]\ndir = \"gm\"\nrecords = [\"REC.AT2\", \"GEN.AT2\"]\n");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary =
        tables::read_parquet(&t.path().join("results/motions/summary.parquet"), None).expect("table");
    assert_eq!(summary.strs("record").expect("col"), &["REC", "GEN"]);
    assert_eq!(summary.bools("synthetic").expect("col"), &[false, true]);
    let m = Manifest::read(&t.path().join("results"), Stage::Motions).expect("readable").expect("written");
    assert!(m.synthetic, "a stage with any generated input says so");
    assert!(
        m.notes.iter().any(|n| n.contains("1 of the 2 records are SYNTHETIC") && n.contains("GEN")),
        "{:?}",
        m.notes
    );
}
