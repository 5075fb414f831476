//! Sharded sweep stages end to end, through the `fdamp` binary: every sweep stage run in parts
//! (`fdamp stage NAME --shard K/N`) and merged (`fdamp merge NAME`) gives the bytes of every
//! table of an unsharded run, and a manifest that differs only in its timing fields; merge
//! refuses missing, interrupted and stale parts and names them; `--only-missing` skips the
//! parts that are there.

use pipeline::Stage;
use std::path::{Path, PathBuf};
use std::process::Command;

const CONFIG: &str = r#"
# a reduced grid for the sharding tests
[motions]
dir = "gm"
records = ["A.AT2", "B.AT2"]

[frequency_response]
beta = [0.1, 0.5, 1.0, 3.0, 10.0]
gamma2 = [0.5, 1.0]
tau = [0.04, 0.1]
steady = { rel_tol = 1e-6, window_cycles = 3, min_cycles = 10, max_cycles = 400 }

[spectra]
periods_s = [0.1, 0.3, 0.7, 1.5, 3.0]
gamma2 = [0.5, 2.0]
tau = [0.02, 0.1]
"#;

fn write_record(path: &Path, seed: u64, pga: f64, duration: f64) {
    let mut spec = motion::SyntheticSpec::preset_set()[0].clone();
    spec.seed = seed;
    spec.duration_s = duration;
    spec.strong_end_s = duration / 2.0;
    spec.pga_g = pga;
    let r = motion::synthesize(&spec);
    std::fs::write(path, motion::write_at2(&r)).expect("write record");
}

struct Study {
    _dir: tempfile::TempDir,
    config: PathBuf,
    base: PathBuf,
}

fn study() -> Study {
    let dir = tempfile::tempdir().expect("tempdir");
    let base = dir.path().to_path_buf();
    std::fs::create_dir_all(base.join("gm")).expect("mkdir");
    // records of different lengths, so that an equal split by cases is not an equal split by cost
    write_record(&base.join("gm/A.AT2"), 1, 0.5, 6.0);
    write_record(&base.join("gm/B.AT2"), 2, 0.3, 12.0);
    std::fs::write(base.join("study.toml"), CONFIG).expect("write config");
    Study { config: base.join("study.toml"), base, _dir: dir }
}

/// Run `fdamp ARGS --config … --results RESULTS`: Ok(stderr) or Err(stderr).
fn fdamp(s: &Study, results: &Path, args: &[&str], env: &[(&str, &str)]) -> Result<String, String> {
    let out = Command::new(env!("CARGO_BIN_EXE_fdamp"))
        .args(args)
        .arg("--config")
        .arg(&s.config)
        .arg("--results")
        .arg(results)
        .envs(env.iter().copied())
        .output()
        .map_err(|e| e.to_string())?;
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    if out.status.success() { Ok(err) } else { Err(err) }
}

fn run(s: &Study, results: &Path, args: &[&str]) -> String {
    fdamp(s, results, args, &[]).unwrap_or_else(|e| panic!("fdamp {args:?} failed: {e}"))
}

/// Every file of `results/<stage>/` but the manifest, with its bytes.
fn tables(results: &Path, stage: Stage) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(results.join(stage.name()))
        .expect("stage dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "manifest.json")
        .map(|n| {
            let bytes = std::fs::read(results.join(stage.name()).join(&n)).expect("read");
            (n, bytes)
        })
        .collect();
    out.sort();
    out
}

/// A manifest without its timing fields (`started_utc`, `wall_s`, and the summary's `wall_s`
/// and `cases_per_s`).
fn manifest_but_timing(results: &Path, stage: Stage) -> serde_json::Value {
    let text = std::fs::read_to_string(results.join(stage.name()).join("manifest.json")).expect("manifest");
    let mut m: serde_json::Value = serde_json::from_str(&text).expect("json");
    let o = m.as_object_mut().expect("object");
    o.remove("started_utc").expect("started_utc");
    o.remove("wall_s").expect("wall_s");
    let summary = o.get_mut("summary").and_then(|s| s.as_object_mut()).expect("summary");
    summary.remove("wall_s").expect("summary.wall_s");
    summary.remove("cases_per_s");
    m
}

#[test]
fn merged_parts_are_the_unsharded_tables_byte_for_byte() {
    let s = study();
    let (whole, sharded) = (s.base.join("whole"), s.base.join("sharded"));
    for st in ["motions", "frequency_response", "spectra", "analysis"] {
        run(&s, &whole, &["stage", st]);
    }
    run(&s, &sharded, &["stage", "motions"]);
    let sweeps = [Stage::FrequencyResponse, Stage::Spectra, Stage::Analysis];
    for (stage, n) in sweeps.into_iter().zip([3, 4, 3]) {
        let name = stage.name();
        let mut ranges = Vec::new();
        for k in 1..=n {
            let msg = run(&s, &sharded, &["stage", name, "--shard", &format!("{k}/{n}")]);
            assert!(msg.contains(&format!("part {k}/{n}: cases")), "{msg}");
            let m = part_manifest(&sharded, stage, k, n);
            ranges.push(m.case_start..m.case_end);
        }
        assert!(ranges.iter().filter(|r| !r.is_empty()).count() >= 2, "{name}: a real split: {ranges:?}");
        assert!(!sharded.join(name).exists(), "{name}: parts do not touch the stage's directory");
        run(&s, &sharded, &["merge", name]);
        let (a, b) = (tables(&whole, stage), tables(&sharded, stage));
        assert_eq!(
            a.iter().map(|(n, _)| n).collect::<Vec<_>>(),
            b.iter().map(|(n, _)| n).collect::<Vec<_>>(),
            "{name}: the same files"
        );
        for ((file, x), (_, y)) in a.iter().zip(&b) {
            assert!(x == y, "{name}/{file}: merged bytes differ from the unsharded run's");
        }
        assert_eq!(
            manifest_but_timing(&whole, stage),
            manifest_but_timing(&sharded, stage),
            "{name}: manifests differ beyond timing"
        );
    }
    // the spectra parts follow the kernel's lanes: every boundary but the last a multiple of 4
    for k in 1..4 {
        let m = part_manifest(&sharded, Stage::Spectra, k, 4);
        assert_eq!(m.case_end % 4, 0, "part {k}/4 ends at {}", m.case_end);
    }
}

fn part_manifest(results: &Path, stage: Stage, k: usize, n: usize) -> pipeline::shard::PartManifest {
    let p = pipeline::shard::part_dir(results, stage, pipeline::shard::Shard { index: k, count: n })
        .join(pipeline::shard::PART_MANIFEST);
    serde_json::from_slice(&std::fs::read(p).expect("part.json")).expect("valid part.json")
}

#[test]
fn merge_refuses_missing_interrupted_and_stale_parts_and_only_missing_fills_them() {
    let s = study();
    let r = s.base.join("results");
    run(&s, &r, &["stage", "motions"]);
    let parts = |r: &Path| pipeline::shard::parts_dir(r, Stage::Spectra);
    run(&s, &r, &["stage", "spectra", "--shard", "1/3"]);
    run(&s, &r, &["stage", "spectra", "--shard", "3/3"]);
    let e = fdamp(&s, &r, &["merge", "spectra"], &[]).expect_err("part 2 missing");
    assert!(e.contains("part 2/3 missing") && e.contains("--shard K/3"), "{e}");
    assert!(!r.join("spectra").exists(), "a refused merge writes nothing");
    // an interrupted re-run of part 3 leaves it incomplete
    let e = fdamp(
        &s,
        &r,
        &["stage", "spectra", "--shard", "3/3"],
        &[("FDAMP_TEST_ABORT_BEFORE_COMMIT", "spectra")],
    )
    .expect_err("aborted");
    assert!(e.contains("aborting"), "{e}");
    let e = fdamp(&s, &r, &["merge", "spectra"], &[]).expect_err("parts 2, 3 not ready");
    assert!(e.contains("part 2/3 missing") && e.contains("part 3/3 failed or interrupted"), "{e}");
    assert!(!e.contains("part 1/3"), "part 1 is fine: {e}");
    // --only-missing: part 1 is skipped, 2 and 3 run
    let msg = run(&s, &r, &["stage", "spectra", "--shard", "1/3", "--only-missing"]);
    assert!(msg.contains("nothing to do"), "{msg}");
    for k in [2, 3] {
        let msg = run(&s, &r, &["stage", "spectra", "--shard", &format!("{k}/3"), "--only-missing"]);
        assert!(msg.contains(&format!("part {k}/3: cases")), "{msg}");
    }
    // a changed parameter: every part is stale
    let text = std::fs::read_to_string(&s.config).expect("read");
    std::fs::write(&s.config, text.replace("tau = [0.02, 0.1]", "tau = [0.03, 0.1]")).expect("write");
    let e = fdamp(&s, &r, &["merge", "spectra"], &[]).expect_err("stale");
    assert!((1..=3).all(|k| e.contains(&format!("part {k}/3 stale"))), "{e}");
    std::fs::write(&s.config, &text).expect("write");
    run(&s, &r, &["merge", "spectra"]);
    assert!(r.join("spectra/spectra.parquet").is_file());
    // parts of two splits side by side: merge asks which
    run(&s, &r, &["stage", "spectra", "--shard", "1/2"]);
    let e = fdamp(&s, &r, &["merge", "spectra"], &[]).expect_err("two splits");
    assert!(e.contains("--shards N"), "{e}");
    run(&s, &r, &["merge", "spectra", "--shards", "3"]);
    // stages that are not sweeps are not split
    let e = fdamp(&s, &r, &["stage", "validation", "--shard", "1/2"], &[]).expect_err("not a sweep");
    assert!(e.contains("not split into parts"), "{e}");
    assert!(parts(&r).join("1-of-3").is_dir());
}
