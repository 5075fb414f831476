//! Running stages in dependency order, each only if it is stale. The decision is made here so
//! that `cargo xtask` and the end-to-end tests use the same code; how a stage is run (the
//! release `fdamp` binary, or the test build) is the caller's `runner`.

use crate::fingerprint::CodeSource;
use crate::stage::Stage;
use crate::status::{Freshness, StageState, freshness};
use std::path::Path;
use study::Plan;

/// What happened to a stage.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Action {
    /// It was fresh and did not run.
    Fresh,
    /// It ran, because …
    Ran(String),
}

/// `stages` and everything upstream of them, in dependency order.
pub fn with_upstream(stages: &[Stage]) -> Vec<Stage> {
    let mut needed: Vec<Stage> = stages.to_vec();
    let mut i = 0;
    while i < needed.len() {
        for up in needed[i].upstream() {
            if !needed.contains(up) {
                needed.push(*up);
            }
        }
        i += 1;
    }
    Stage::ALL.into_iter().filter(|s| needed.contains(s)).collect()
}

/// Run each of `stages` (in the order given) that is stale or in `force`, calling `runner`;
/// stop at the first failure. `log` hears one line per stage. Code hashes are taken over
/// `code` (the workspace's tree: the runner builds the binary from it).
pub fn run_stages(
    plan: &Plan,
    results: &Path,
    code: &CodeSource,
    stages: &[Stage],
    force: &[Stage],
    runner: &mut dyn FnMut(Stage) -> Result<(), String>,
    log: &mut dyn FnMut(&str),
) -> Result<Vec<(Stage, Action)>, String> {
    let mut out: Vec<(Stage, Action)> = Vec::new();
    for &stage in stages {
        let state =
            StageState::current(plan, results, stage, code).map_err(|e| format!("stage {stage}: {e}"))?;
        let why = match freshness(results, stage, &state) {
            Freshness::Fresh if !force.contains(&stage) => {
                let reran: Vec<&str> = stage
                    .upstream()
                    .iter()
                    .filter(|up| out.iter().any(|(s, a)| s == *up && matches!(a, Action::Ran(_))))
                    .map(|s| s.name())
                    .collect();
                if reran.is_empty() {
                    log(&format!("{stage:<18} fresh"));
                } else {
                    log(&format!(
                        "{stage:<18} fresh: {} re-ran with identical outputs (early cut-off)",
                        reran.join(", ")
                    ));
                }
                out.push((stage, Action::Fresh));
                continue;
            }
            Freshness::Fresh => "forced".to_string(),
            Freshness::Dirty(why) => why.to_string(),
        };
        log(&format!("{stage:<18} running: {why}"));
        runner(stage).map_err(|e| format!("stage {stage} failed: {e}"))?;
        out.push((stage, Action::Ran(why)));
    }
    Ok(out)
}
