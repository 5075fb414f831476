//! `fdamp frame` as other tools meet it: its JSON object, its agreement with `fdamp simulate` at
//! N = 1, and its errors for bad buildings.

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

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_str(stdout(o).trim()).expect("one JSON object")
}

#[test]
fn frame_json_has_its_keys_and_one_storey_matches_simulate() {
    // m = 2 kg, T = 0.5 s: k = m (2π/T)²; brace γ² = 1; harmonic ground acceleration 3 m/s² at
    // 9 rad/s is the force −6 sin(9t) N of `fdamp simulate`
    let k = 2.0 * (2.0 * std::f64::consts::PI / 0.5f64).powi(2);
    let ks = format!("{k}");
    let o = fdamp(&[
        "frame",
        "--mass-kg",
        "2",
        "--stiffness-n-per-m",
        &ks,
        "--rayleigh-modes",
        "1,1",
        "--model",
        "elasto_plastic",
        "--gamma2",
        "1",
        "--slip-force-n",
        "1.5",
        "--harmonic",
        "3,9",
        "--t-end",
        "10",
        "--json",
    ]);
    let v = json(&o);
    let mut keys: Vec<&str> = v.as_object().expect("object").keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "accumulated_slip_m",
            "counters",
            "energy_j",
            "energy_residual",
            "integrator",
            "model",
            "peak_base_shear_n",
            "peak_base_shear_time_s",
            "peak_damper_force_n",
            "peak_drift_m",
            "peak_drift_time_s",
            "peak_floor_accel_mps2",
            "peak_floor_accel_time_s",
            "peak_roof_disp_m",
            "peak_roof_disp_time_s",
            "periods_s"
        ]
    );
    let s = json(&fdamp(&[
        "simulate",
        "--model",
        "elasto_plastic",
        "--mass",
        "2",
        "--period",
        "0.5",
        "--gamma2",
        "1",
        "--slip-force",
        "1.5",
        "--harmonic",
        "-6,9",
        "--t-end",
        "10",
        "--json",
    ]));
    let f = |x: &serde_json::Value| x.as_f64().expect("number");
    let (drift, disp) = (f(&v["peak_drift_m"][0]), f(&s["peak_disp_m"]));
    assert!((drift - disp).abs() < 1e-10 * disp, "{drift} vs {disp}");
    // one storey: the roof's displacement is the drift, the SDOF frame's displacement
    let roof = f(&v["peak_roof_disp_m"]);
    assert!((roof - disp).abs() < 1e-10 * disp, "roof {roof} vs {disp}");
    let (t, t_s) = (f(&v["peak_drift_time_s"][0]), f(&s["peak_time_s"]));
    assert!((t - t_s).abs() < 1e-9, "peak time {t} vs {t_s}");
    assert_eq!(f(&v["peak_roof_disp_time_s"]), t, "one storey: the roof's peak is the drift's");
    let (diss, diss_s) = (f(&v["energy_j"]["damper"]), f(&s["dissipated_energy_j"]));
    assert!((diss - diss_s).abs() < 1e-9 * diss_s, "dissipated {diss} vs {diss_s}");
    let (input, input_s) = (f(&v["energy_j"]["input"]), f(&s["input_energy_j"]));
    assert!((input - input_s).abs() < 1e-9 * input_s, "input {input} vs {input_s}");
    let (slip, slip_s) = (f(&v["accumulated_slip_m"][0]), f(&s["accumulated_slip_m"]));
    assert!((slip - slip_s).abs() < 1e-9 * slip_s, "{slip} vs {slip_s}");
    assert!((f(&v["periods_s"][0]) - 0.5).abs() < 1e-12);
    assert!(f(&v["energy_residual"]).abs() < 1e-9);
    assert!(v["counters"]["events"].as_u64().expect("events") > 0);
}

#[test]
fn frame_runs_a_record_per_storey() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut spec = motion::SyntheticSpec::preset_set()[1].clone();
    spec.duration_s = 6.0;
    spec.strong_end_s = 3.0;
    let path = dir.path().join("SYN.AT2");
    std::fs::write(&path, motion::write_at2(&motion::synthesize(&spec))).expect("write");
    let hist = dir.path().join("h.csv");
    let o = fdamp(&[
        "frame",
        "--mass-kg",
        "2e5,2e5,1.5e5",
        "--stiffness-n-per-m",
        "3e8,2.5e8,2e8",
        "--model",
        "elasto_plastic",
        "--gamma2",
        "1",
        "--tau",
        "0.05",
        "--slip-distribution",
        "uniform",
        "--ground-motion",
        path.to_str().expect("utf-8"),
        "--history",
        hist.to_str().expect("utf-8"),
        "--json",
    ]);
    let v = json(&o);
    for key in
        ["periods_s", "peak_drift_m", "peak_floor_accel_mps2", "peak_damper_force_n", "accumulated_slip_m"]
    {
        assert_eq!(v[key].as_array().map(Vec::len), Some(3), "{key}");
    }
    let p: Vec<f64> = v["periods_s"].as_array().expect("periods").iter().filter_map(|x| x.as_f64()).collect();
    assert!(p[0] > p[1] && p[1] > p[2], "longest first: {p:?}");
    let text = std::fs::read_to_string(&hist).expect("history");
    assert!(text.starts_with("t_s,disp_m_1,disp_m_2,disp_m_3,abs_accel_mps2_1"), "{}", &text[..80]);
    // the roof's continuous peak is at least the history's largest |disp_m_3| (every 0.01 s), and
    // not far above it (periods of 0.1 s and more)
    let sampled = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(3).expect("disp_m_3").parse::<f64>().expect("number").abs())
        .fold(0.0f64, f64::max);
    let roof = v["peak_roof_disp_m"].as_f64().expect("roof");
    assert!(roof >= sampled && roof < 1.02 * sampled, "roof {roof} vs sampled {sampled}");
    // uniform: the same slip force in every storey, τ g Σm / N
    let fs = 0.05 * 9.81 * 5.5e5 / 3.0;
    for i in 0..3 {
        assert!(v["peak_damper_force_n"][i].as_f64().expect("force") <= fs * (1.0 + 1e-12));
    }
}

#[test]
fn bad_buildings_are_clear_errors() {
    let base = ["frame", "--model", "elastic", "--harmonic", "1,5", "--t-end", "1"];
    let cases: [(&[&str], &str); 6] = [
        (
            &["--mass-kg", "1,1,1", "--stiffness-n-per-m", "1,1"],
            "stiffness_n_per_m has 2 entries but the building has 3 storeys",
        ),
        (&["--mass-kg", "1,-1", "--stiffness-n-per-m", "1,1"], "mass_kg of storey 2 = -1"),
        (&["--mass-kg", "1,1", "--stiffness-n-per-m", "1,0"], "stiffness_n_per_m of storey 2 = 0"),
        (
            &["--mass-kg", "1,1", "--stiffness-n-per-m", "1,1", "--rayleigh-modes", "1,3"],
            "rayleigh mode 3 is not a mode of a 2-storey building",
        ),
        (&["--mass-kg", "1,1", "--stiffness-n-per-m", "1,1", "--xi", "1.5"], "xi = 1.5 is out of range"),
        (&["--mass-kg", "1,x", "--stiffness-n-per-m", "1,1"], "\"x\" in \"1,x\""),
    ];
    for (extra, want) in cases {
        let args: Vec<&str> = base.iter().chain(extra.iter()).copied().collect();
        let o = fdamp(&args);
        assert!(!o.status.success(), "{args:?} should fail");
        let err = stderr(&o);
        assert!(err.contains(want), "{args:?}: {err}");
    }
    let o = fdamp(&[
        "frame",
        "--mass-kg",
        "1,1",
        "--stiffness-n-per-m",
        "1,1",
        "--model",
        "elasto_plastic",
        "--gamma2",
        "1",
        "--harmonic",
        "1,5",
    ]);
    assert!(stderr(&o).contains("needs slip loads"), "{}", stderr(&o));
    let o = fdamp(&[
        "frame",
        "--mass-kg",
        "1,1",
        "--stiffness-n-per-m",
        "1,1",
        "--model",
        "elasto_plastic",
        "--gamma2",
        "1",
        "--slip-force-n",
        "1,1,1",
        "--harmonic",
        "1,5",
    ]);
    assert!(stderr(&o).contains("slip_force_n has 3 entries"), "{}", stderr(&o));
}
