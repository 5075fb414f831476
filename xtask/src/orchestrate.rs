//! Staleness and running stages through the `fdamp` binary.

use anyhow::{Context as _, bail};
use pipeline::status::{Freshness, StageState, freshness};
use pipeline::{Plan, Stage};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// Paths the commands work on.
pub struct Context {
    pub config: PathBuf,
    pub results: PathBuf,
    pub root: PathBuf,
}

impl Context {
    pub fn new(config: PathBuf, results: PathBuf) -> Self {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        Self { config, results, root }
    }

    pub fn plan(&self) -> anyhow::Result<Plan> {
        Ok(Plan::load(&self.config)?)
    }

    fn state(&self, plan: &Plan, stage: Stage) -> anyhow::Result<Freshness> {
        let st = StageState::current(plan, &self.results, stage, &self.root)
            .with_context(|| format!("stage {stage}: reading inputs"))?;
        Ok(freshness(&self.results, stage, &st))
    }

    /// Build the release `fdamp` (incremental; the first build compiles polars, several minutes).
    fn fdamp(&self) -> anyhow::Result<PathBuf> {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        eprintln!("xtask: building fdamp (release; the first build takes several minutes)");
        let status = Command::new(cargo)
            .current_dir(&self.root)
            .args(["build", "--release", "--quiet", "--package", "fdamp", "--bin", "fdamp"])
            .status()
            .context("running cargo build")?;
        if !status.success() {
            bail!("building fdamp failed");
        }
        let target = std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| self.root.join("target"));
        Ok(target.join("release").join(format!("fdamp{}", std::env::consts::EXE_SUFFIX)))
    }

    fn run_stage(&self, fdamp: &Path, stage: Stage) -> anyhow::Result<f64> {
        let t0 = Instant::now();
        let status = Command::new(fdamp)
            .arg("stage")
            .arg(stage.name())
            .arg("--config")
            .arg(&self.config)
            .arg("--results")
            .arg(&self.results)
            .status()
            .with_context(|| format!("running {}", fdamp.display()))?;
        if !status.success() {
            bail!("stage {stage} failed (see the messages above)");
        }
        Ok(t0.elapsed().as_secs_f64())
    }

    /// Run `stages` in order, each if dirty (or forced).
    fn run_stages(&self, stages: &[Stage], force: &[Stage]) -> anyhow::Result<()> {
        let plan = self.plan()?;
        let mut fdamp = None;
        let t0 = Instant::now();
        for &stage in stages {
            let why = match self.state(&plan, stage)? {
                Freshness::Fresh if !force.contains(&stage) => {
                    eprintln!("xtask: {stage:<18} fresh");
                    continue;
                }
                Freshness::Fresh => "forced".to_string(),
                Freshness::Dirty(why) => why,
            };
            eprintln!("xtask: {stage:<18} running: {why}");
            let bin = match &fdamp {
                Some(b) => b,
                None => fdamp.insert(self.fdamp()?),
            };
            let secs = self.run_stage(bin, stage)?;
            eprintln!("xtask: {stage:<18} done in {secs:.1} s");
        }
        eprintln!(
            "xtask: finished in {:.1} s; results in {}",
            t0.elapsed().as_secs_f64(),
            self.results.display()
        );
        Ok(())
    }

    pub fn reproduce(&self, force: bool) -> anyhow::Result<()> {
        let forced: &[Stage] = if force { &Stage::ALL } else { &[] };
        self.run_stages(&Stage::ALL, forced)
    }

    pub fn stage(&self, name: &str, force: bool) -> anyhow::Result<()> {
        let stage: Stage = name.parse().map_err(anyhow::Error::msg)?;
        // the stage and everything upstream of it, in dependency order
        let mut needed = vec![stage];
        let mut i = 0;
        while i < needed.len() {
            for up in needed[i].upstream() {
                if !needed.contains(up) {
                    needed.push(*up);
                }
            }
            i += 1;
        }
        let order: Vec<Stage> = Stage::ALL.into_iter().filter(|s| needed.contains(s)).collect();
        let forced: &[Stage] = if force { &[stage] } else { &[] };
        self.run_stages(&order, forced)
    }

    pub fn status(&self) -> anyhow::Result<()> {
        let plan = self.plan()?;
        for stage in Stage::ALL {
            match self.state(&plan, stage)? {
                Freshness::Fresh => println!("{stage:<18} fresh"),
                Freshness::Dirty(why) => println!("{stage:<18} dirty: {why}"),
            }
        }
        Ok(())
    }
}

/// `cargo xtask bench`: the kernels' benchmarks.
pub fn bench(ctx: &Context) -> anyhow::Result<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(&ctx.root)
        .args(["bench", "--workspace", "--bench", "kernels"])
        .status()
        .context("running cargo bench")?;
    if !status.success() {
        bail!("benchmarks failed");
    }
    Ok(())
}
