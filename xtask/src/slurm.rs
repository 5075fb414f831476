//! `cargo xtask slurm`: the sharded stages as a chain of Slurm jobs, and `cargo xtask merge`.
//!
//! The chain, in stage order, each job `--dependency=afterok` on the one before:
//! a job for the stale upstream stages the first sharded stage needs (if any); per sharded stage
//! a job array (`--array=1-N`, task K runs `fdamp stage NAME --shard K/N --only-missing`) and a
//! merge job (`fdamp merge NAME --shards N`); stages between and after them (downstream, up to
//! the report) in plain jobs. The scripts call the release `fdamp` by absolute path with the
//! results directory, config and workspace as absolute paths, so compute nodes need a shared
//! filesystem and nothing else (no cargo, no Rust). Nothing names a cluster: partition, time
//! limit and CPUs per task are options, and anything else goes in `--sbatch-arg`.

use crate::orchestrate::Context;
use anyhow::{Context as _, bail};
use pipeline::shard::{PartState, SHARDABLE, Shard, counts_present, part_state};
use pipeline::status::{Pending, StageState};
use pipeline::{Plan, Stage};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What the user asked `cargo xtask slurm` for.
pub struct SlurmOptions {
    /// Stages to shard, in any order.
    pub stages: Vec<Stage>,
    /// N.
    pub shards: usize,
    /// `#SBATCH --partition`.
    pub partition: Option<String>,
    /// `#SBATCH --time`.
    pub time: Option<String>,
    /// `#SBATCH --cpus-per-task` (and the rayon thread count of each task).
    pub cpus_per_task: Option<usize>,
    /// More `#SBATCH` lines, verbatim (`--account=x`, `--mem=4G`, …).
    pub sbatch_args: Vec<String>,
    /// Array tasks only for parts that are not ready.
    pub only_missing: bool,
    /// Where the scripts go.
    pub out: PathBuf,
    /// The fdamp binary the jobs run (default: the release build, built first).
    pub fdamp: Option<PathBuf>,
    /// Submit with sbatch.
    pub submit: bool,
    /// Stop after the last merge (no jobs for the stages downstream).
    pub no_downstream: bool,
}

/// One job of the chain.
#[derive(Debug)]
pub struct Job {
    /// Script file name.
    pub file: String,
    /// `--array` value, for the arrays.
    pub array: Option<String>,
    /// The script.
    pub script: String,
}

fn abs(p: &Path) -> anyhow::Result<PathBuf> {
    std::path::absolute(p).with_context(|| format!("making {} absolute", p.display()))
}

/// Quote for a POSIX shell.
fn sh(s: &str) -> String {
    if !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || "/._-=:,+@%".contains(c)) {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// A Slurm time limit: `MM`, `MM:SS`, `HH:MM:SS`, `D-HH`, `D-HH:MM`, `D-HH:MM:SS`.
pub fn parse_time(s: &str) -> Result<String, String> {
    let (days, rest) = s.split_once('-').map_or((None, s), |(d, r)| (Some(d), r));
    let nums = |t: &str| !t.is_empty() && t.chars().all(|c| c.is_ascii_digit());
    let parts: Vec<&str> = rest.split(':').collect();
    let ok = days.is_none_or(nums) && parts.iter().all(|p| nums(p)) && (1..=3).contains(&parts.len());
    if ok {
        Ok(s.to_string())
    } else {
        Err(format!("time \"{s}\": expected HH:MM:SS (or Slurm's D-HH:MM:SS, MM)"))
    }
}

/// The jobs for `opts`, in submission order (each after the one before).
pub fn plan_jobs(ctx: &Context, plan: &Plan, fdamp: &Path, opts: &SlurmOptions) -> anyhow::Result<Vec<Job>> {
    if opts.shards == 0 {
        bail!("--shards must be at least 1");
    }
    for s in &opts.stages {
        if !SHARDABLE.contains(s) {
            let names: Vec<&str> = SHARDABLE.iter().map(|s| s.name()).collect();
            bail!("--stages: {s} is not split into parts; the sweep stages are {}", names.join(", "));
        }
    }
    let sharded: Vec<Stage> = Stage::ALL.into_iter().filter(|s| opts.stages.contains(s)).collect();
    let Some(&first) = sharded.first() else { bail!("--stages: name at least one stage") };
    let code = ctx.code()?;
    let (results, config, root) = (abs(&ctx.results)?, abs(&ctx.config)?, abs(&ctx.root)?);
    // stages downstream of a sharded one run after it, always (their inputs are being made);
    // every other stage they or the sharded ones need runs first, in one job, if stale now
    let downstream = |s: Stage| !sharded.contains(&s) && sharded.iter().any(|x| upstream_of(*x, s));
    let after: Vec<Stage> =
        Stage::ALL.into_iter().filter(|s| downstream(*s) && !opts.no_downstream).collect();
    let mut wanted = sharded.clone();
    wanted.extend(&after);
    let others: Vec<Stage> = pipeline::orchestrate::with_upstream(&wanted)
        .into_iter()
        .filter(|s| !sharded.contains(s) && !after.contains(s))
        .collect();
    let pending = pipeline::status::pending(plan, &ctx.results, &others, &code)
        .map_err(|(stage, e)| anyhow::anyhow!("stage {stage}: {e}"))?;
    let before: Vec<Stage> = pending.iter().filter(|(_, p)| *p != Pending::Fresh).map(|(s, _)| *s).collect();
    let fdamp = abs(fdamp)?;
    let common = format!(
        "--config {} --results {} --workspace {}",
        sh(&config.display().to_string()),
        sh(&results.display().to_string()),
        sh(&root.display().to_string())
    );
    let logs = abs(&opts.out)?.join("logs");
    let header = |name: &str, array: Option<&str>| {
        let mut h = String::from("#!/bin/bash\n");
        let _ = writeln!(h, "#SBATCH --job-name={}", sh(name));
        let log = if array.is_some() { "%x-%A_%a.out" } else { "%x-%j.out" };
        let _ = writeln!(h, "#SBATCH --output={}", sh(&logs.join(log).display().to_string()));
        let _ = writeln!(h, "#SBATCH --ntasks=1");
        if let Some(a) = array {
            let _ = writeln!(h, "#SBATCH --array={a}");
        }
        if let Some(p) = &opts.partition {
            let _ = writeln!(h, "#SBATCH --partition={}", sh(p));
        }
        if let Some(t) = &opts.time {
            let _ = writeln!(h, "#SBATCH --time={t}");
        }
        if let Some(c) = opts.cpus_per_task {
            let _ = writeln!(h, "#SBATCH --cpus-per-task={c}");
        }
        for a in &opts.sbatch_args {
            let _ = writeln!(h, "#SBATCH {a}");
        }
        h.push_str(
            "# written by `cargo xtask slurm`; submit the chain with submit.sh (or `cargo xtask slurm ... --submit`)\n\
             set -euo pipefail\n\
             # one rayon thread per CPU Slurm gave the task (all of the node's when it says nothing)\n\
             if [ -n \"${SLURM_CPUS_PER_TASK:-}\" ]; then export RAYON_NUM_THREADS=\"$SLURM_CPUS_PER_TASK\"; fi\n",
        );
        let _ = writeln!(h, "FDAMP={}", sh(&fdamp.display().to_string()));
        h
    };
    let stage_job = |stages: &[Stage], n: usize| {
        let names: Vec<&str> = stages.iter().map(|s| s.name()).collect();
        let mut s = header(&format!("fdamp-{}", names.join("+")), None);
        for st in stages {
            let _ = writeln!(s, "\"$FDAMP\" stage {} {common}", st.name());
        }
        Job { file: format!("{n:02}-{}.sbatch", names.join("+")), array: None, script: s }
    };
    let mut jobs = Vec::new();
    if !before.is_empty() {
        jobs.push(stage_job(&before, jobs.len() + 1));
    }
    let mut plain: Vec<Stage> = Vec::new();
    for st in Stage::ALL.into_iter().filter(|s| sharded.contains(s) || after.contains(s)) {
        if !sharded.contains(&st) {
            plain.push(st);
            continue;
        }
        if !plain.is_empty() {
            jobs.push(stage_job(&plain, jobs.len() + 1));
            plain.clear();
        }
        let n = opts.shards;
        // with --only-missing, the array skips ready parts of the first sharded stage (the later
        // ones read outputs this chain has not written yet: their fingerprints are not known)
        let state = if opts.only_missing && st == first {
            Some(StageState::current(plan, &ctx.results, st, &code)?)
        } else {
            None
        };
        let tasks: Vec<usize> = match state {
            Some(state) if state.missing_upstream.is_none() => Shard::all(n)
                .filter(|s| {
                    !matches!(part_state(&ctx.results, st, *s, &state.fingerprint), PartState::Ready(_))
                })
                .map(|s| s.index)
                .collect(),
            _ => (1..=n).collect(),
        };
        if !tasks.is_empty() {
            let array = compress(&tasks);
            let mut s = header(&format!("fdamp-{}-part", st.name()), Some(&array));
            let _ = writeln!(
                s,
                "\"$FDAMP\" stage {} --shard \"$SLURM_ARRAY_TASK_ID/{n}\" --only-missing {common}",
                st.name()
            );
            jobs.push(Job {
                file: format!("{:02}-{}-parts.sbatch", jobs.len() + 1, st.name()),
                array: Some(array),
                script: s,
            });
        }
        let mut s = header(&format!("fdamp-{}-merge", st.name()), None);
        let _ = writeln!(s, "\"$FDAMP\" merge {} --shards {n} {common}", st.name());
        jobs.push(Job {
            file: format!("{:02}-{}-merge.sbatch", jobs.len() + 1, st.name()),
            array: None,
            script: s,
        });
    }
    if !plain.is_empty() {
        jobs.push(stage_job(&plain, jobs.len() + 1));
    }
    Ok(jobs)
}

/// Is `up` (transitively) upstream of `stage`?
fn upstream_of(up: Stage, stage: Stage) -> bool {
    stage.upstream().iter().any(|u| *u == up || upstream_of(up, *u))
}

/// `1,2,3,5,7,8` → `1-3,5,7-8`.
fn compress(tasks: &[usize]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < tasks.len() {
        let mut j = i;
        while j + 1 < tasks.len() && tasks[j + 1] == tasks[j] + 1 {
            j += 1;
        }
        out.push(if i == j { tasks[i].to_string() } else { format!("{}-{}", tasks[i], tasks[j]) });
        i = j + 1;
    }
    out.join(",")
}

/// The `submit.sh` that submits `jobs` in order, each after the one before.
fn submit_script(jobs: &[Job]) -> String {
    let mut s = String::from(
        "#!/bin/bash\n# written by `cargo xtask slurm`: submits the chain, each job after the one before (afterok)\n\
         set -euo pipefail\ncd \"$(dirname \"$0\")\"\nprev=\"\"\n",
    );
    for j in jobs {
        let _ = writeln!(
            s,
            "id=$(sbatch --parsable ${{prev:+--dependency=afterok:$prev}} {}); id=${{id%%;*}}; echo \"{} $id\"; prev=$id",
            j.file, j.file
        );
    }
    s
}

/// `cargo xtask slurm --stages … --shards N …`: write the scripts, and submit them if asked.
pub fn slurm(ctx: &Context, opts: &SlurmOptions) -> anyhow::Result<()> {
    let plan = ctx.plan()?;
    let fdamp = match &opts.fdamp {
        Some(f) => f.clone(),
        None => ctx.fdamp()?,
    };
    if !fdamp.is_file() {
        bail!("--fdamp {}: no such file", fdamp.display());
    }
    let jobs = plan_jobs(ctx, &plan, &fdamp, opts)?;
    std::fs::create_dir_all(opts.out.join("logs"))
        .with_context(|| format!("creating {}", opts.out.display()))?;
    for j in &jobs {
        let p = opts.out.join(&j.file);
        std::fs::write(&p, &j.script).with_context(|| format!("writing {}", p.display()))?;
    }
    let submit = opts.out.join("submit.sh");
    std::fs::write(&submit, submit_script(&jobs)).with_context(|| format!("writing {}", submit.display()))?;
    set_executable(&submit)?;
    eprintln!("xtask: wrote {} jobs to {}:", jobs.len(), opts.out.display());
    for j in &jobs {
        eprintln!("  {}{}", j.file, j.array.as_ref().map_or(String::new(), |a| format!("  (array {a})")));
    }
    if !opts.submit {
        eprintln!("xtask: submit them with {} (or add --submit)", submit.display());
        return Ok(());
    }
    let mut prev: Option<String> = None;
    for j in &jobs {
        let mut cmd = Command::new("sbatch");
        cmd.arg("--parsable").current_dir(&opts.out);
        if let Some(p) = &prev {
            cmd.arg(format!("--dependency=afterok:{p}"));
        }
        let out = cmd.arg(&j.file).output().map_err(|e| {
            anyhow::anyhow!(
                "running sbatch: {e}. Is Slurm installed here (sbatch on PATH, SLURM_CONF set)? The scripts are in {}",
                opts.out.display()
            )
        })?;
        if !out.status.success() {
            bail!("sbatch {} failed: {}", j.file, String::from_utf8_lossy(&out.stderr).trim());
        }
        let id = String::from_utf8_lossy(&out.stdout).trim().split(';').next().unwrap_or("").to_string();
        println!("{} {id}", j.file);
        prev = Some(id);
    }
    Ok(())
}

#[cfg(unix)]
fn set_executable(p: &Path) -> anyhow::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(p, std::fs::Permissions::from_mode(0o755))
        .with_context(|| format!("chmod {}", p.display()))
}
#[cfg(not(unix))]
fn set_executable(_: &Path) -> anyhow::Result<()> {
    Ok(())
}

/// `cargo xtask slurm --status`: for each sweep stage (or those named), the parts there and
/// their state.
pub fn status(ctx: &Context, stages: &[Stage]) -> anyhow::Result<()> {
    let plan = ctx.plan()?;
    let code = ctx.code()?;
    let stages: Vec<Stage> = if stages.is_empty() { SHARDABLE.to_vec() } else { stages.to_vec() };
    for st in stages {
        let state = StageState::current(&plan, &ctx.results, st, &code)?;
        let counts = counts_present(&ctx.results, st);
        if counts.is_empty() {
            println!("{st:<18} no parts");
            continue;
        }
        for n in counts {
            let states: Vec<(Shard, PartState)> =
                Shard::all(n).map(|s| (s, part_state(&ctx.results, st, s, &state.fingerprint))).collect();
            let ready = states.iter().filter(|(_, s)| matches!(s, PartState::Ready(_))).count();
            let note = match &state.missing_upstream {
                Some(e) => format!(" ({e}: parts cannot be current)"),
                None if ready == n => " — ready to merge".to_string(),
                None => String::new(),
            };
            println!("{st:<18} {ready}/{n} parts ready{note}");
            for (s, p) in states {
                println!("  part {s:<7} {p}");
            }
        }
    }
    Ok(())
}

/// `cargo xtask merge NAME`: merge the parts with the release fdamp; with `--only-missing`,
/// first run (here, one after another) the parts that are missing, failed or stale.
pub fn merge(ctx: &Context, stage: Stage, shards: Option<usize>, only_missing: bool) -> anyhow::Result<()> {
    let fdamp = ctx.fdamp()?;
    let plan = ctx.plan()?;
    let n = match (shards, counts_present(&ctx.results, stage).as_slice()) {
        (Some(n), _) => n,
        (None, [n]) => *n,
        (None, []) => bail!("stage {stage}: no parts under {}: pass --shards N", ctx.results.display()),
        (None, many) => bail!("stage {stage}: parts of {many:?}-way splits are there: pass --shards N"),
    };
    let run = |args: &[String]| -> anyhow::Result<()> {
        let status = Command::new(&fdamp)
            .args(args)
            .arg("--config")
            .arg(&ctx.config)
            .arg("--results")
            .arg(&ctx.results)
            .arg("--workspace")
            .arg(&ctx.root)
            .status()
            .with_context(|| format!("running {}", fdamp.display()))?;
        if !status.success() {
            bail!("fdamp {} failed: see the messages above", args.join(" "));
        }
        Ok(())
    };
    if only_missing {
        let state = StageState::current(&plan, &ctx.results, stage, &ctx.code()?)?;
        for s in Shard::all(n) {
            let st = part_state(&ctx.results, stage, s, &state.fingerprint);
            if !matches!(st, PartState::Ready(_)) {
                eprintln!("xtask: part {s} of {stage} is {st}: running it here");
                run(&["stage".into(), stage.name().into(), "--shard".into(), s.to_string()])?;
            }
        }
    }
    run(&["merge".into(), stage.name().into(), "--shards".into(), n.to_string()])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_limits_and_task_lists() {
        for ok in ["30", "10:00", "01:30:00", "2-00", "1-12:00:00"] {
            assert!(parse_time(ok).is_ok(), "{ok}");
        }
        for bad in ["", "1h", "1:2:3:4", "x-10", "10:0a"] {
            assert!(parse_time(bad).is_err(), "{bad}");
        }
        assert_eq!(compress(&[1, 2, 3, 5, 7, 8]), "1-3,5,7-8");
        assert_eq!(compress(&[4]), "4");
        assert_eq!(sh("a b'c"), r"'a b'\''c'");
        assert_eq!(sh("/x/y.toml"), "/x/y.toml");
    }

    #[test]
    fn the_chain_runs_upstream_then_parts_then_merge_then_downstream() {
        let dir = tempfile::tempdir().expect("tempdir");
        let root = std::path::PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets it"))
            .join("..");
        let config = dir.path().join("study.toml");
        std::fs::write(&config, "[motions]\ndir = \"gm\"\nrecords = [\"A.AT2\"]\n").expect("config");
        let ctx = Context { config, results: dir.path().join("results"), root };
        let plan = ctx.plan().expect("plan");
        let opts = SlurmOptions {
            stages: vec![Stage::Spectra],
            shards: 8,
            partition: Some("long".into()),
            time: Some("02:00:00".into()),
            cpus_per_task: Some(4),
            sbatch_args: vec!["--account=me".into()],
            only_missing: false,
            out: dir.path().join("slurm"),
            fdamp: None,
            submit: false,
            no_downstream: false,
        };
        let jobs = plan_jobs(&ctx, &plan, Path::new("/opt/fdamp"), &opts).expect("jobs");
        let files: Vec<&str> = jobs.iter().map(|j| j.file.as_str()).collect();
        assert_eq!(
            files,
            [
                "01-motions+validation+frequency_response+frames.sbatch",
                "02-spectra-parts.sbatch",
                "03-spectra-merge.sbatch",
                "04-analysis+report.sbatch"
            ],
            "nothing has run; frames reads only motions, analysis reads spectra, report everything"
        );
        let parts = &jobs[1].script;
        for line in [
            "#SBATCH --array=1-8",
            "#SBATCH --partition=long",
            "#SBATCH --time=02:00:00",
            "#SBATCH --cpus-per-task=4",
            "#SBATCH --account=me",
            "FDAMP=/opt/fdamp",
            "stage spectra --shard \"$SLURM_ARRAY_TASK_ID/8\" --only-missing --config",
        ] {
            assert!(parts.contains(line), "{line} missing from\n{parts}");
        }
        assert!(jobs[2].script.contains("merge spectra --shards 8"));
        let submit = submit_script(&jobs);
        assert!(submit.contains("--dependency=afterok:$prev"), "{submit}");
        // two sharded stages: the stale stages neither needs first, then each one's chain
        let opts = SlurmOptions { stages: vec![Stage::Spectra, Stage::FrequencyResponse], ..opts };
        let jobs = plan_jobs(&ctx, &plan, Path::new("/opt/fdamp"), &opts).expect("jobs");
        let files: Vec<&str> = jobs.iter().map(|j| j.file.as_str()).collect();
        assert_eq!(
            files,
            [
                "01-motions+validation+frames.sbatch",
                "02-frequency_response-parts.sbatch",
                "03-frequency_response-merge.sbatch",
                "04-spectra-parts.sbatch",
                "05-spectra-merge.sbatch",
                "06-analysis+report.sbatch",
            ]
        );
        let e = plan_jobs(
            &ctx,
            &plan,
            Path::new("/opt/fdamp"),
            &SlurmOptions { stages: vec![Stage::Report], ..opts },
        )
        .expect_err("report is not a sweep");
        assert!(e.to_string().contains("not split into parts"), "{e}");
    }
}
