//! The command line as a user meets it: `fdamp at2 info` and `fdamp simulate`, their outputs
//! and their errors.

use std::process::{Command, Output};

fn fdamp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fdamp")).args(args).output().expect("fdamp runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn synthetic_file(dir: &std::path::Path) -> std::path::PathBuf {
    let mut spec = motion::SyntheticSpec::preset_set()[1].clone();
    spec.duration_s = 6.0;
    spec.strong_end_s = 3.0;
    let path = dir.join("SYN.AT2");
    std::fs::write(&path, motion::write_at2(&motion::synthesize(&spec))).expect("write");
    path
}

#[test]
fn at2_info_json_has_exactly_its_keys_and_reports_every_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let good = synthetic_file(dir.path());
    let bad = dir.path().join("BAD.AT2");
    std::fs::write(&bad, "TITLE\nEVENT\nUNITS\nNPTS=  3, DT= .01 SEC\n0.1 abc 0.3\n").expect("write");
    let g = good.to_str().expect("utf-8 path");
    let o = fdamp(&["at2", "info", "--json", bad.to_str().expect("utf-8"), g]);
    assert!(!o.status.success(), "a bad file makes the exit status non-zero");
    let err = stderr(&o);
    assert!(err.contains("BAD.AT2") && err.contains(":5"), "file and line named: {err}");
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 1, "the good file is still reported");
    let v: serde_json::Value = serde_json::from_str(lines[0]).expect("one JSON object per line");
    let mut keys: Vec<&str> = v.as_object().expect("object").keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "dt_s",
            "duration_s",
            "event",
            "file",
            "npts",
            "peak_time_s",
            "pga_g",
            "synthetic",
            "title",
            "units"
        ]
    );
    assert_eq!(v["npts"], 600);
    assert_eq!(v["synthetic"], true, "motion::synthesize wrote it");
}

#[test]
fn simulate_prints_the_run_as_json() {
    let o = fdamp(&[
        "simulate",
        "--model",
        "elasto_plastic",
        "--omega",
        "1",
        "--gamma2",
        "100",
        "--slip-force",
        "0.4",
        "--harmonic",
        "1,0.4",
        "--t-end",
        "100",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).expect("JSON");
    for key in [
        "peak_disp_m",
        "peak_time_s",
        "max_damper_force_n",
        "accumulated_slip_m",
        "energy_residual",
        "steps",
        "rhs_evals",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    // the paper's validation case (verified against two integrators in solvers' tests)
    let peak = v["peak_disp_m"].as_f64().expect("number");
    assert!((peak - 1.085529).abs() < 1e-5, "{peak}");
}

#[test]
fn simulate_writes_a_history_and_runs_a_record() {
    let dir = tempfile::tempdir().expect("tempdir");
    let rec = synthetic_file(dir.path());
    let hist = dir.path().join("h.csv");
    let o = fdamp(&[
        "simulate",
        "--model",
        "damper_assembly",
        "--period",
        "0.5",
        "--tau",
        "0.06",
        "--ground-motion",
        rec.to_str().expect("utf-8"),
        "--history",
        hist.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&hist).expect("history written");
    assert!(
        text.starts_with("t_s,disp_m,vel_mps,damper_force_n,slip_disp_m,slip_vel_mps,dissipated_energy_j\n")
    );
    assert!(text.lines().count() > 600, "at least one row per record sample");
}

#[test]
fn bad_parameters_are_named() {
    let base = ["simulate", "--harmonic", "1,0.4", "--t-end", "10"];
    let cases: [(&[&str], &str); 5] = [
        (&["--model", "elastic", "--omega", "1", "--mass", "-1"], "mass_kg = -1"),
        (&["--model", "elastic", "--omega", "1", "--xi", "1.2"], "xi = 1.2"),
        (
            &["--model", "damper_assembly", "--omega", "1", "--tau", "0.1", "--alpha", "0"],
            "alpha_s_per_m = 0",
        ),
        (&["--model", "elasto_plastic", "--omega", "1"], "--tau"),
        (&["--model", "maxwell", "--omega", "1"], "elasto_plastic"),
    ];
    for (extra, expect) in cases {
        let args: Vec<&str> = base.iter().chain(extra).copied().collect();
        let o = fdamp(&args);
        assert!(!o.status.success(), "{args:?} should fail");
        assert!(stderr(&o).contains(expect), "{args:?}: {}", stderr(&o));
    }
    let o =
        fdamp(&["simulate", "--model", "elastic", "--omega", "1", "--ground-motion", "/nonexistent/X.AT2"]);
    assert!(!o.status.success() && stderr(&o).contains("/nonexistent/X.AT2"), "{}", stderr(&o));
    let o = fdamp(&[
        "simulate",
        "--model",
        "coulomb",
        "--omega",
        "1",
        "--slip-force",
        "0.1",
        "--harmonic",
        "1,1",
        "--integrator",
        "rk4",
    ]);
    assert!(!o.status.success() && stderr(&o).contains("exact"), "{}", stderr(&o));
}

#[test]
fn a_closed_stdout_ends_the_run_quietly() {
    // stdout is a pipe whose reader is gone before fdamp writes (as under `| head -c 0`):
    // println! would panic; the run must end with success and say nothing
    let cases: [&[&str]; 2] = [
        &[
            "frame",
            "--mass-kg",
            "1,1",
            "--stiffness-n-per-m",
            "100,100",
            "--model",
            "elastic",
            "--harmonic",
            "1,5",
            "--t-end",
            "1",
            "--json",
        ],
        &[
            "simulate",
            "--model",
            "elasto_plastic",
            "--omega",
            "1",
            "--gamma2",
            "1",
            "--slip-force",
            "0.4",
            "--harmonic",
            "1,0.4",
            "--t-end",
            "1",
        ],
    ];
    for args in cases {
        let (reader, writer) = std::io::pipe().expect("pipe");
        drop(reader);
        let o = Command::new(env!("CARGO_BIN_EXE_fdamp"))
            .args(args)
            .stdout(writer)
            .stderr(std::process::Stdio::piped())
            .output()
            .expect("fdamp runs");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success() && err.is_empty(), "{}: {:?} {err}", args[0], o.status);
    }
}
