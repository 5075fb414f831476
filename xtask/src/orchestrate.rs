//! Staleness (decided by `pipeline::orchestrate`) and running stages through the release
//! `fdamp` binary.

use anyhow::{Context as _, bail};
use pipeline::orchestrate::{run_stages, with_upstream};
use pipeline::{CodeSource, Plan, Stage};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// Paths the commands work on.
pub struct Context {
    pub config: PathBuf,
    pub results: PathBuf,
    /// The workspace, found at run time (`pipeline::workspace::locate`).
    pub root: PathBuf,
}

impl Context {
    /// The workspace is `explicit`, else the one `cargo run` names in `CARGO_MANIFEST_DIR` (the
    /// `cargo xtask` alias runs through it), else the nearest above the current directory.
    pub fn new(config: PathBuf, results: PathBuf, explicit: Option<&Path>) -> anyhow::Result<Self> {
        let root = pipeline::workspace::locate(explicit, &[])?.context(
            "no fdamp workspace here: run `cargo xtask` inside a clone (a directory whose Cargo.toml has \
             [workspace] and crates/fdamp/), or pass --workspace DIR",
        )?;
        Ok(Self { config, results, root })
    }

    /// The source tree of the workspace, for the stages' code hashes.
    pub fn code(&self) -> anyhow::Result<CodeSource> {
        CodeSource::from_tree(&self.root)
            .with_context(|| format!("reading the source under {}", self.root.display()))
    }

    pub fn plan(&self) -> anyhow::Result<Plan> {
        Ok(pipeline::load_plan(&self.config)?)
    }

    /// Build the release `fdamp` (incremental; the first build compiles polars, several minutes).
    pub fn fdamp(&self) -> anyhow::Result<PathBuf> {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        eprintln!("xtask: building fdamp (release; the first build takes several minutes)");
        let status = Command::new(cargo)
            .current_dir(&self.root)
            .args(["build", "--release", "--quiet", "--package", "fdamp", "--bin", "fdamp"])
            .status()
            .with_context(|| format!("running cargo build in {}", self.root.display()))?;
        if !status.success() {
            bail!("building fdamp failed");
        }
        let target = std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| self.root.join("target"));
        Ok(target.join("release").join(format!("fdamp{}", std::env::consts::EXE_SUFFIX)))
    }

    pub fn run(&self, stages: &[Stage], force: &[Stage]) -> anyhow::Result<()> {
        let plan = self.plan()?;
        let t0 = Instant::now();
        let mut bin: Option<PathBuf> = None;
        let mut runner = |stage: Stage| -> Result<(), String> {
            let fdamp = match &bin {
                Some(b) => b.clone(),
                None => bin.insert(self.fdamp().map_err(|e| format!("{e:#}"))?).clone(),
            };
            let t = Instant::now();
            let status = Command::new(&fdamp)
                .arg("stage")
                .arg(stage.name())
                .arg("--config")
                .arg(&self.config)
                .arg("--results")
                .arg(&self.results)
                .arg("--workspace")
                .arg(&self.root)
                .status()
                .map_err(|e| format!("running {}: {e}", fdamp.display()))?;
            if !status.success() {
                return Err("see the messages above".into());
            }
            eprintln!("xtask: {stage:<18} done in {:.1} s", t.elapsed().as_secs_f64());
            Ok(())
        };
        let code = self.code()?;
        run_stages(&plan, &self.results, &code, stages, force, &mut runner, &mut |l| eprintln!("xtask: {l}"))
            .map_err(anyhow::Error::msg)?;
        eprintln!(
            "xtask: finished in {:.1} s; results in {}",
            t0.elapsed().as_secs_f64(),
            self.results.display()
        );
        Ok(())
    }

    pub fn reproduce(&self, force: bool) -> anyhow::Result<()> {
        let forced: &[Stage] = if force { &Stage::ALL } else { &[] };
        self.run(&Stage::ALL, forced)
    }

    pub fn stage(&self, name: &str, force: bool) -> anyhow::Result<()> {
        let stage: Stage = name.parse().map_err(anyhow::Error::msg)?;
        let forced: &[Stage] = if force { &[stage] } else { &[] };
        self.run(&with_upstream(&[stage]), forced)
    }

    /// What `reproduce` would run, and why: each stage fresh, dirty with its reason, or waiting
    /// on upstream stages that will run.
    pub fn status(&self) -> anyhow::Result<()> {
        let plan = self.plan()?;
        let pending = pipeline::status::pending(&plan, &self.results, &Stage::ALL, &self.code()?)
            .map_err(|(stage, e)| anyhow::anyhow!("stage {stage}: {e}"))?;
        println!("workspace {}; results {}", self.root.display(), self.results.display());
        for (stage, p) in pending {
            println!("{stage:<18} {p}");
        }
        Ok(())
    }
}

/// `cargo xtask bench`: the kernels' benchmarks, then the full grids stage by stage.
pub fn bench(ctx: &Context, kernels: bool, grids: bool) -> anyhow::Result<()> {
    if kernels {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = Command::new(&cargo)
            .current_dir(&ctx.root)
            .args(["bench", "--workspace", "--bench", "kernels"])
            .status()
            .context("running cargo bench")?;
        if !status.success() {
            bail!("benchmarks failed");
        }
    }
    if grids {
        let scratch = ctx.results.join("bench");
        let b = Context { config: ctx.config.clone(), results: scratch.clone(), root: ctx.root.clone() };
        b.run(&Stage::ALL, &Stage::ALL)?;
        println!();
        println!("full grids of {} (results in {})", ctx.config.display(), scratch.display());
        println!("{:<20} {:>8} {:>9} {:>10} {:>11}", "stage", "cases", "failures", "wall_s", "cases/s");
        let mut total = 0.0;
        for stage in Stage::ALL {
            let m = pipeline::Manifest::read(&scratch, stage)?.context("a stage left no manifest")?;
            let cases = m.summary.get("cases").and_then(|v| v.as_u64());
            let failures = m.summary.get("failures").and_then(|v| v.as_u64());
            let show = |x: Option<u64>| x.map_or("-".to_string(), |v| v.to_string());
            let rate = cases.map_or("-".to_string(), |c| format!("{:.0}", c as f64 / m.wall_s.max(1e-9)));
            println!(
                "{:<20} {:>8} {:>9} {:>10.2} {:>11}",
                stage.name(),
                show(cases),
                show(failures),
                m.wall_s,
                rate
            );
            total += m.wall_s;
        }
        println!("{:<20} {:>8} {:>9} {:>10.2}", "all stages", "", "", total);
        if pipeline::Manifest::read(&scratch, Stage::Motions)?.is_some_and(|m| m.synthetic) {
            println!("(spectra on the SYNTHETIC stand-in records: no listed record was found)");
        }
    }
    Ok(())
}
