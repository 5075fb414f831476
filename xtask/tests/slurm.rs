//! A sharded stage on a real Slurm, not a mock: `cargo xtask slurm --stages spectra --shards 4
//! --submit` on a reduced grid, the chain waited for, and the merged tables compared byte for
//! byte with an unsharded run. `.ci/run` starts a one-node cluster (`.ci/slurm-up`) and exports
//! `SLURM_CONF`; where no Slurm answers the test says so and skips — except under `CI=true`,
//! where it fails.
//!
//! The jobs run the test build of `fdamp` (`--fdamp`), so CI needs no release build; the scripts
//! are the ones users get.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

const CONFIG: &str = r#"
[motions]
dir = "gm"
records = ["A.AT2", "B.AT2"]

[validation]
t_end_s = 10.0

[frequency_response]
beta = [0.5, 1.0, 2.0]
gamma2 = [1.0]
tau = [0.04]
steady = { rel_tol = 1e-5, window_cycles = 3, min_cycles = 10, max_cycles = 200 }

[spectra]
periods_s = [0.2, 0.5, 1.0, 2.0]
gamma2 = [1.0]
tau = [0.02, 0.1]

[frames]
tau = [0.05]
slip_distribution = ["uniform"]

[[frames.buildings]]
name = "two"
mass_kg = [1.0, 1.0]
stiffness_profile = [1.0, 1.0]
fundamental_period_s = 0.4

[report]
fig05_gamma2 = 1.0
fig06_gamma2 = [1.0]
fig06_tau = [0.04]
spectra_gamma2 = [1.0]
"#;

fn root() -> PathBuf {
    PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo test sets CARGO_MANIFEST_DIR"))
        .join("..")
}

/// Does a Slurm controller answer here?
fn slurm_answers() -> Result<(), String> {
    match Command::new("sinfo").args(["-h", "-o", "%t"]).output() {
        Ok(o) if o.status.success() && !o.stdout.is_empty() => Ok(()),
        Ok(o) => Err(format!("sinfo failed: {}", String::from_utf8_lossy(&o.stderr).trim())),
        Err(e) => Err(format!("no sinfo on PATH ({e})")),
    }
}

/// The test build of fdamp, beside this test's own binary (`target/<profile>/deps/slurm-…`).
fn fdamp_bin() -> PathBuf {
    let exe = std::env::current_exe().expect("test binary path");
    let dir = exe.parent().and_then(Path::parent).expect("target/<profile>");
    let bin = dir.join(format!("fdamp{}", std::env::consts::EXE_SUFFIX));
    assert!(
        bin.is_file(),
        "{} is not built: run `cargo test --workspace` (it builds fdamp too)",
        bin.display()
    );
    bin
}

fn write_record(path: &Path, seed: u64, duration: f64) {
    let mut spec = motion::SyntheticSpec::preset_set()[0].clone();
    spec.seed = seed;
    spec.duration_s = duration;
    spec.strong_end_s = duration / 2.0;
    spec.pga_g = 0.4;
    std::fs::write(path, motion::write_at2(&motion::synthesize(&spec))).expect("write record");
}

fn stage_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "manifest.json")
        .map(|n| (n.clone(), std::fs::read(dir.join(&n)).expect("read")))
        .collect();
    out.sort();
    out
}

#[test]
fn a_four_part_job_array_merges_into_the_unsharded_tables() {
    if let Err(why) = slurm_answers() {
        let msg = format!(
            "Slurm test: no Slurm controller answers here ({why}). `.ci/run` starts a one-node cluster \
             (as root; it installs Debian's slurmctld slurmd slurm-client munge if needed)"
        );
        assert!(std::env::var("CI").as_deref() != Ok("true"), "{msg}; under CI=true this is a failure");
        eprintln!("SKIPPED: {msg}");
        return;
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let base = dir.path();
    std::fs::create_dir_all(base.join("gm")).expect("mkdir");
    write_record(&base.join("gm/A.AT2"), 11, 5.0);
    write_record(&base.join("gm/B.AT2"), 12, 10.0);
    let config = base.join("study.toml");
    std::fs::write(&config, CONFIG).expect("config");
    let (results, jobs) = (base.join("results"), base.join("jobs"));
    let fdamp = fdamp_bin();

    let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .arg("--config")
        .arg(&config)
        .arg("--results")
        .arg(&results)
        .arg("--workspace")
        .arg(root())
        .args(["slurm", "--stages", "spectra", "--shards", "4", "--cpus-per-task", "1", "--submit", "--out"])
        .arg(&jobs)
        .arg("--fdamp")
        .arg(&fdamp)
        .output()
        .expect("xtask runs");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(out.status.success(), "xtask slurm --submit: {}{stdout}", String::from_utf8_lossy(&out.stderr));
    // "<script> <job id>" per job
    let ids: Vec<(String, String)> = stdout
        .lines()
        .filter_map(|l| l.split_once(' ').map(|(f, id)| (f.to_string(), id.trim().to_string())))
        .collect();
    let files: Vec<&str> = ids.iter().map(|(f, _)| f.as_str()).collect();
    assert_eq!(
        files,
        [
            "01-motions+validation+frequency_response+frames.sbatch",
            "02-spectra-parts.sbatch",
            "03-spectra-merge.sbatch",
            "04-analysis+report.sbatch"
        ],
        "{stdout}"
    );
    let all: Vec<&str> = ids.iter().map(|(_, id)| id.as_str()).collect();
    let t0 = Instant::now();
    loop {
        let q = Command::new("squeue")
            .args(["-h", "-o", "%i %T %r", "-j", &all.join(",")])
            .output()
            .expect("squeue");
        let text = String::from_utf8_lossy(&q.stdout).into_owned();
        if text.trim().is_empty() {
            break;
        }
        let logs = || {
            std::fs::read_dir(jobs.join("logs"))
                .into_iter()
                .flatten()
                .flatten()
                .map(|e| {
                    format!(
                        "{}:\n{}",
                        e.path().display(),
                        std::fs::read_to_string(e.path()).unwrap_or_default()
                    )
                })
                .collect::<Vec<_>>()
                .join("\n")
        };
        let failed = text.lines().any(|l| l.contains("DependencyNeverSatisfied"));
        if failed || t0.elapsed() > Duration::from_secs(900) {
            // the jobs waiting on a failed one would wait for ever: cancel them first
            let _ = Command::new("scancel").args(&all).status();
            panic!("a job failed, or the chain is still queued after 15 min:\n{text}\n{}", logs());
        }
        std::thread::sleep(Duration::from_millis(500));
    }
    let logs: Vec<PathBuf> =
        std::fs::read_dir(jobs.join("logs")).expect("logs").flatten().map(|e| e.path()).collect();
    assert_eq!(
        logs.iter().filter(|p| p.to_string_lossy().contains("fdamp-spectra-part-")).count(),
        4,
        "{logs:?}"
    );
    for (file, id) in &ids {
        let s = Command::new("scontrol").args(["show", "job", id]).output().expect("scontrol");
        let text = String::from_utf8_lossy(&s.stdout).into_owned();
        let states: Vec<&str> = text.split_whitespace().filter(|w| w.starts_with("JobState=")).collect();
        let log_text: String = logs
            .iter()
            .map(|p| std::fs::read_to_string(p).unwrap_or_default())
            .collect::<Vec<_>>()
            .join("\n");
        assert!(
            !states.is_empty() && states.iter().all(|s| *s == "JobState=COMPLETED"),
            "{file} (job {id}): {states:?}\n{log_text}"
        );
    }
    // every part ran on its own, and xtask slurm --status says so
    let st = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .arg("--config")
        .arg(&config)
        .arg("--results")
        .arg(&results)
        .arg("--workspace")
        .arg(root())
        .args(["slurm", "--status", "--stages", "spectra"])
        .output()
        .expect("xtask runs");
    let status = String::from_utf8_lossy(&st.stdout);
    assert!(status.contains("4/4 parts ready"), "{status}{}", String::from_utf8_lossy(&st.stderr));
    for stage in ["motions", "frames", "spectra", "analysis", "report"] {
        assert!(results.join(stage).join("manifest.json").is_file(), "{stage} did not commit");
    }

    // the same stage unsharded, here
    let whole = base.join("whole");
    for stage in ["motions", "spectra"] {
        let o = Command::new(&fdamp)
            .args(["stage", stage, "--config"])
            .arg(&config)
            .arg("--results")
            .arg(&whole)
            .output()
            .expect("fdamp runs");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let (a, b) = (stage_files(&whole.join("spectra")), stage_files(&results.join("spectra")));
    assert_eq!(a.len(), b.len());
    assert!(!a.is_empty());
    for ((fa, xa), (fb, xb)) in a.iter().zip(&b) {
        assert_eq!(fa, fb);
        assert!(xa == xb, "spectra/{fa}: the job array's merge differs from the unsharded run");
    }
}
