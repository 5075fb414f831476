//! End to end: the pipeline on a small study in a temporary directory, through the `fdamp`
//! binary and the same staleness logic `cargo xtask` uses. Checks the tables' columns and a few
//! physically known values, incremental re-runs, recovery from an interrupted stage, thread-count
//! independence, and archives.

use pipeline::Stage;
use pipeline::orchestrate::{Action, run_stages};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The workspace, from the environment `cargo test` runs the test in (never baked in).
fn root() -> PathBuf {
    let dir = std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo test sets CARGO_MANIFEST_DIR");
    PathBuf::from(dir).join("../..")
}

struct Study {
    _dir: tempfile::TempDir,
    base: PathBuf,
    config: PathBuf,
    results: PathBuf,
}

const CONFIG: &str = r#"
# a small study for the end-to-end tests
[motions]
dir = "gm"
records = ["A.AT2", "B.AT2"]

[validation]
t_end_s = 30.0

[frequency_response]
beta = [0.5, 1.0, 10.0]
gamma2 = [0.5, 1.0]
tau = [0.000001, 0.04, 0.1]
steady = { rel_tol = 1e-6, window_cycles = 3, min_cycles = 10, max_cycles = 400 }

[spectra]
periods_s = [0.2, 1.0]
gamma2 = [0.5]
tau = [0.04, 3.0]

[frames]
tau = [0.05]
slip_distribution = ["uniform"]

[[frames.buildings]]
name = "two"
mass_kg = [1.0, 1.0]
stiffness_profile = [1.0, 1.0]
fundamental_period_s = 0.5

[report]
fig05_gamma2 = 1.0
fig06_gamma2 = [0.5, 1.0]
fig06_tau = [0.04, 0.1]
spectra_gamma2 = [0.5]
"#;

fn write_record(path: &Path, seed: u64, pga: f64) {
    let mut spec = motion::SyntheticSpec::preset_set()[0].clone();
    spec.seed = seed;
    spec.duration_s = 8.0;
    spec.strong_end_s = 4.0;
    spec.pga_g = pga;
    let r = motion::synthesize(&spec);
    std::fs::write(path, motion::write_at2(&r)).expect("write record");
}

fn study() -> Study {
    let dir = tempfile::tempdir().expect("tempdir");
    let base = dir.path().to_path_buf();
    std::fs::create_dir_all(base.join("gm")).expect("mkdir");
    write_record(&base.join("gm/A.AT2"), 1, 0.5);
    write_record(&base.join("gm/B.AT2"), 2, 0.2);
    std::fs::write(base.join("study.toml"), CONFIG).expect("write config");
    Study { config: base.join("study.toml"), results: base.join("results"), base, _dir: dir }
}

fn fdamp(s: &Study, stage: Stage, env: &[(&str, &str)]) -> Result<(), String> {
    let out = Command::new(env!("CARGO_BIN_EXE_fdamp"))
        .args(["stage", stage.name(), "--config"])
        .arg(&s.config)
        .arg("--results")
        .arg(&s.results)
        .envs(env.iter().copied())
        .output()
        .map_err(|e| e.to_string())?;
    if out.status.success() { Ok(()) } else { Err(String::from_utf8_lossy(&out.stderr).into_owned()) }
}

/// `cargo xtask reproduce`, with the test build of fdamp: which stages ran.
fn reproduce(s: &Study) -> Vec<Stage> {
    let plan = pipeline::load_plan(&s.config).expect("config");
    let mut runner = |st: Stage| fdamp(s, st, &[]);
    let code = pipeline::CodeSource::from_tree(&root()).expect("source tree");
    let actions = run_stages(&plan, &s.results, &code, &Stage::ALL, &[], &mut runner, &mut |_| {})
        .unwrap_or_else(|e| panic!("{e}"));
    actions.into_iter().filter(|(_, a)| matches!(a, Action::Ran(_))).map(|(st, _)| st).collect()
}

fn table(s: &Study, stage: &str, file: &str) -> tables::Table {
    tables::read_parquet(&s.results.join(stage).join(file), None).expect("table")
}

#[test]
fn the_study_runs_and_reruns_only_what_changed() {
    let s = study();
    assert_eq!(reproduce(&s), Stage::ALL.to_vec(), "a fresh study runs every stage");

    // --- tables: columns are a contract; a few values physics fixes
    let summary = table(&s, "motions", "summary.parquet");
    assert_eq!(summary.strs("record").expect("col"), &["A", "B"], "listed records present, in order");
    assert!(
        summary.bools("synthetic").expect("col").iter().all(|&x| x),
        "read from files that motion::synthesize wrote: synthetic all the same"
    );
    for col in ["npts", "dt_s", "duration_s", "pga_g", "scale_factor", "sha256", "source_file"] {
        assert!(summary.names().iter().any(|n| n == col), "summary.parquet lacks {col}");
    }
    let h = table(&s, "validation", "histories.parquet");
    for col in ["model", "t_s", "disp_m", "vel_mps", "damper_force_n", "slip_disp_m"] {
        h.f64s(col).map(|_| ()).or_else(|_| h.strs(col).map(|_| ())).unwrap_or_else(|e| panic!("{e}"));
    }
    let e = table(&s, "validation", "energy.parquet");
    let (input, residual) =
        (e.f64s("input_energy_j").expect("col"), e.f64s("residual_energy_j").expect("col"));
    let parts: Vec<&[f64]> = ["kinetic_energy_j", "strain_energy_j", "viscous_energy_j", "damper_energy_j"]
        .iter()
        .map(|c| e.f64s(c).expect("col"))
        .collect();
    assert!(e.rows() > 4, "an energy history per model");
    let scale = input.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    for i in 0..e.rows() {
        // the residual column is what it says, and the integrators close the balance
        let rest: f64 = parts.iter().map(|p| p[i]).sum();
        assert!((input[i] - rest - residual[i]).abs() <= 1e-12 * input[i].abs().max(1.0), "row {i}");
        assert!(residual[i].abs() <= 1e-3 * scale, "row {i}: residual {} of {scale} J", residual[i]);
    }
    let fr = table(&s, "frequency_response", "response.parquet");
    let (models, tau, beta, norm) = (
        fr.strs("model").expect("col"),
        fr.f64s("tau").expect("col"),
        fr.f64s("beta").expect("col"),
        fr.f64s("normalized").expect("col"),
    );
    assert_eq!(fr.rows(), 3 * 2 * 3 * 3, "every model, gamma2, tau, beta");
    for i in 0..fr.rows() {
        if tau[i] < 1e-5 {
            assert!(
                (norm[i] - 1.0).abs() < 2e-3,
                "tau -> 0 is the bare frame: {} at beta {}",
                norm[i],
                beta[i]
            );
        }
        assert!(norm[i].is_finite() && norm[i] > 0.0);
    }
    assert!(models.iter().any(|m| m == "friction_only"));
    let sp = table(&s, "spectra", "spectra.parquet");
    assert_eq!(sp.rows(), 2 * 2 * 2 * 2, "records x models x tau x periods (one gamma2)");
    let (pi, vel) = (sp.f64s("pi_alpha").expect("col"), sp.f64s("bare_peak_vel_mps").expect("col"));
    for i in 0..sp.rows() {
        assert!(vel[i] > 0.0 && (pi[i] / (100.0 * vel[i]) - 1.0).abs() < 1e-12, "pi_alpha = alpha v_bare");
    }
    let (ei, ratio) = (sp.f64s("input_energy_j").expect("col"), sp.f64s("dissipation_ratio").expect("col"));
    for i in 0..sp.rows() {
        // the slider cannot take more than came in
        assert!(
            ei[i] > 0.0 && (0.0..=1.0).contains(&ratio[i]),
            "row {i}: E_I {} E_D/E_I {}",
            ei[i],
            ratio[i]
        );
    }
    let (tau, slips, norm) = (
        sp.f64s("tau").expect("col"),
        sp.i64s("slip_count").expect("col"),
        sp.f64s("normalized").expect("col"),
    );
    for i in 0..sp.rows() {
        if tau[i] == 3.0 {
            // (that such rows equal the stiffened linear frame is checked in sweep/tests/studies.rs)
            assert_eq!(slips[i], 0, "tau = 3 never slips under 0.36 g");
        }
        assert!(norm[i].is_finite() && norm[i] > 0.0);
    }
    for st in ["validation", "frequency_response", "spectra"] {
        assert_eq!(table(&s, st, "failures.parquet").names(), &["case_index", "case", "error"]);
    }
    for fig in [
        "fig01_friction_law.svg",
        "fig03_validation_histories.svg",
        "validation_energy.svg",
        "fig05_freq_response_tau.svg",
        "analysis_no_slip_threshold.svg",
        "analysis_optimal_slip.svg",
        "analysis_model_agreement.svg",
        "analysis_dissipation_ratio.svg",
        "frames_profiles.svg",
        "frames_slip_load.svg",
        "report.html",
    ] {
        assert!(s.results.join("report").join(fig).is_file(), "report/{fig} missing");
    }
    // the page opens with every claim of the analysis stage
    let html = std::fs::read_to_string(s.results.join("report/report.html")).expect("read");
    assert!(html.contains("What the paper found, checked"));
    for id in table(&s, "analysis", "claims.parquet").strs("id").expect("col") {
        assert!(html.contains(&format!("<tr id=\"claim-{id}\">")), "claim {id} missing from report.html");
    }

    // --- incrementality
    assert!(reproduce(&s).is_empty(), "a second run does nothing");
    let text = std::fs::read_to_string(&s.config).expect("read");
    std::fs::write(&s.config, format!("# an edited comment\n{text}")).expect("write");
    assert!(reproduce(&s).is_empty(), "comments are not parameters");
    std::fs::write(&s.config, text.replace("tau = [0.04, 3.0]", "tau = [0.05, 3.0]")).expect("write");
    // status says what reproduce will do: spectra runs for its own reason, analysis because it
    // reads [spectra] too, report waits on both
    let plan = pipeline::load_plan(&s.config).expect("config");
    let code = pipeline::CodeSource::from_tree(&root()).expect("source tree");
    let pending = pipeline::status::pending(&plan, &s.results, &Stage::ALL, &code).expect("status");
    let shown: Vec<String> = pending.iter().map(|(st, p)| format!("{st} {p}")).collect();
    use pipeline::status::{Dirty, Pending};
    assert_eq!(pending[0].1, Pending::Fresh, "{shown:?}");
    assert!(
        matches!(&pending[3].1, Pending::Dirty(Dirty::ParamsChanged(k)) if k == &["spectra.tau"]),
        "{shown:?}"
    );
    assert!(
        matches!(&pending[4].1, Pending::Dirty(Dirty::ParamsChanged(_))),
        "analysis reads [spectra]: {shown:?}"
    );
    assert_eq!(pending[5].1, Pending::Fresh, "frames reads neither [spectra] nor spectra: {shown:?}");
    assert_eq!(pending[6].1, Pending::WaitsOn(vec![Stage::Spectra, Stage::Analysis]), "report: {shown:?}");
    assert!(shown[6].contains("waits on spectra"), "{shown:?}");
    assert_eq!(reproduce(&s), vec![Stage::Spectra, Stage::Analysis, Stage::Report], "a [spectra] value");
    write_record(&s.base.join("gm/B.AT2"), 3, 0.2);
    assert_eq!(
        reproduce(&s),
        vec![Stage::Motions, Stage::Spectra, Stage::Analysis, Stage::Frames, Stage::Report],
        "an input record"
    );
    let text = std::fs::read_to_string(&s.config).expect("read");
    let edited = text.replace("[frames]\ntau = [0.05]", "[frames]\ntau = [0.06]");
    assert_ne!(edited, text, "the [frames] tau line is where the test expects it");
    std::fs::write(&s.config, edited).expect("write");
    assert_eq!(
        reproduce(&s),
        vec![Stage::Frames, Stage::Report],
        "a [frames] value re-runs frames and report only"
    );
    std::fs::remove_file(s.results.join("validation/histories.parquet")).expect("rm");
    // the re-run writes identical tables, so the report downstream stays fresh
    assert_eq!(reproduce(&s), vec![Stage::Validation], "a deleted output");

    // --- an interrupted stage: dirty afterwards, then completes with the same tables
    let before = std::fs::read(s.results.join("spectra/spectra.parquet")).expect("read");
    let e = fdamp(&s, Stage::Spectra, &[("FDAMP_TEST_ABORT_BEFORE_COMMIT", "spectra")]);
    assert!(e.is_err(), "the hook aborts the stage");
    assert!(pipeline::Manifest::read(&s.results, Stage::Spectra).expect("readable").is_none());
    assert!(s.results.join("spectra/spectra.parquet").is_file(), "the old table is still whole");
    assert_eq!(
        reproduce(&s),
        vec![Stage::Spectra],
        "only the interrupted stage re-runs (same tables: analysis stays fresh)"
    );
    assert_eq!(std::fs::read(s.results.join("spectra/spectra.parquet")).expect("read"), before);

    // --- thread count does not change the tables
    let one = Command::new(env!("CARGO_BIN_EXE_fdamp"))
        .args(["stage", "frequency_response", "--config"])
        .arg(&s.config)
        .arg("--results")
        .arg(s.base.join("results_1thread"))
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .expect("runs");
    assert!(one.status.success(), "{}", String::from_utf8_lossy(&one.stderr));
    let a = tables::read_parquet(&s.base.join("results_1thread/frequency_response/response.parquet"), None);
    assert_eq!(a.expect("table"), table(&s, "frequency_response", "response.parquet"));

    // --- archive: verifies, and a flipped byte is caught with the file named
    let manifest = pipeline::archive::ArchiveManifest {
        created_utc: pipeline::time::now_utc(),
        git_revision: "test".into(),
        git_dirty: false,
        config: pipeline::all_params(&pipeline::load_plan(&s.config).expect("config")),
        tools: serde_json::json!({}),
        synthetic: false,
        files: vec![],
    };
    let path =
        pipeline::archive::create(&s.results, &s.base.join("archive"), "test", manifest).expect("archive");
    let m = pipeline::archive::verify(&path).expect("verifies");
    assert!(m.files.iter().any(|f| f.path == "spectra/spectra.parquet"));
    let mut bytes = std::fs::read(&path).expect("read");
    let mid = bytes.len() / 2;
    bytes[mid] ^= 0x40;
    std::fs::write(&path, &bytes).expect("write");
    let e = pipeline::archive::verify(&path).expect_err("a flipped byte");
    let msg = e.to_string();
    let names_a_file =
        m.files.iter().any(|f| msg.contains(&f.path)) || msg.contains(pipeline::archive::MANIFEST_NAME);
    assert!(names_a_file, "the error names the file: {msg}");
}
