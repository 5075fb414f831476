//! Is a stage fresh? The same computation `fdamp` uses to fingerprint what it writes and
//! `xtask` uses to decide what to run, so the two can never disagree.

use crate::config::Plan;
use crate::fingerprint::{code_hash, fingerprint, sha256_file};
use crate::manifest::{FileEntry, Manifest, UpstreamEntry};
use crate::stage::Stage;
use std::path::Path;

/// The input files of a stage, by path as the config names them. For `motions`: the listed
/// records that exist (missing ones are the stage's business: it reports them).
pub fn stage_inputs(plan: &Plan, stage: Stage) -> std::io::Result<Vec<FileEntry>> {
    let mut out = Vec::new();
    if stage == Stage::Motions {
        for name in &plan.motions.records {
            let p = plan.motions.dir.join(name);
            if p.is_file() {
                out.push(FileEntry {
                    path: format!("{}/{}", plan.motions.dir_as_written.trim_end_matches('/'), name),
                    sha256: sha256_file(&p)?,
                    bytes: std::fs::metadata(&p)?.len(),
                });
            }
        }
    }
    Ok(out)
}

/// The upstream entries of `stage`, from the upstream manifests; an error names the upstream
/// stage that has not run.
pub fn upstream_entries(results: &Path, stage: Stage) -> Result<Vec<UpstreamEntry>, String> {
    let mut out = Vec::new();
    for up in stage.upstream() {
        match Manifest::read(results, *up).map_err(|e| e.to_string())? {
            Some(m) => out.push(UpstreamEntry { stage: up.name().into(), outputs_digest: m.outputs_digest }),
            None => {
                return Err(format!(
                    "upstream stage {up} has no results in {}: run it first",
                    results.display()
                ));
            }
        }
    }
    Ok(out)
}

/// Everything a stage's fingerprint is made of, as it stands now.
#[derive(Clone, Debug)]
pub struct StageState {
    /// Resolved tables.
    pub params: serde_json::Value,
    /// Input files.
    pub inputs: Vec<FileEntry>,
    /// Upstream digests (empty with `missing_upstream` set if an upstream has not run).
    pub upstream: Vec<UpstreamEntry>,
    /// Set when an upstream stage has no manifest.
    pub missing_upstream: Option<String>,
    /// Source hash.
    pub code_hash: String,
    /// The fingerprint of all of the above.
    pub fingerprint: String,
}

impl StageState {
    /// Gather the current state of `stage` (`root` is the workspace, for the code hash).
    pub fn current(plan: &Plan, results: &Path, stage: Stage, root: &Path) -> std::io::Result<Self> {
        let params = plan.stage_params(stage);
        let inputs = stage_inputs(plan, stage)?;
        let (upstream, missing_upstream) = match upstream_entries(results, stage) {
            Ok(u) => (u, None),
            Err(e) => (Vec::new(), Some(e)),
        };
        let code_hash = code_hash(root, stage)?;
        let fingerprint = fingerprint(stage, &params, &inputs, &upstream, &code_hash);
        Ok(Self { params, inputs, upstream, missing_upstream, code_hash, fingerprint })
    }
}

/// Fresh, or dirty with the reason.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Freshness {
    /// Outputs are there, intact, and computed from exactly the current inputs and code.
    Fresh,
    /// Must run, because …
    Dirty(String),
}

fn changed_keys(old: &serde_json::Value, new: &serde_json::Value, prefix: &str, out: &mut Vec<String>) {
    match (old, new) {
        (serde_json::Value::Object(a), serde_json::Value::Object(b)) => {
            let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                let p = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                match (a.get(k), b.get(k)) {
                    (Some(x), Some(y)) => changed_keys(x, y, &p, out),
                    _ => out.push(p),
                }
            }
        }
        (a, b) if a != b => out.push(prefix.into()),
        _ => {}
    }
}

/// Compare a stage's manifest with its current state.
pub fn freshness(results: &Path, stage: Stage, now: &StageState) -> Freshness {
    let m = match Manifest::read(results, stage) {
        Ok(Some(m)) => m,
        Ok(None) => return Freshness::Dirty("no manifest: never run, or interrupted".into()),
        Err(e) => return Freshness::Dirty(format!("unreadable manifest: {e}")),
    };
    if let Some(e) = &now.missing_upstream {
        return Freshness::Dirty(e.clone());
    }
    if let Err(e) = m.verify_outputs(results) {
        return Freshness::Dirty(e);
    }
    if m.params != now.params {
        let mut keys = Vec::new();
        changed_keys(&m.params, &now.params, "", &mut keys);
        return Freshness::Dirty(format!("parameters changed: {}", keys.join(", ")));
    }
    if m.inputs != now.inputs {
        let old: Vec<_> = m.inputs.iter().map(|i| (&i.path, &i.sha256)).collect();
        let mut what: Vec<String> = Vec::new();
        for i in &now.inputs {
            match m.inputs.iter().find(|o| o.path == i.path) {
                None => what.push(format!("{} appeared", i.path)),
                Some(o) if o.sha256 != i.sha256 => what.push(format!("{} changed", i.path)),
                _ => {}
            }
        }
        for (p, _) in old {
            if !now.inputs.iter().any(|i| &i.path == p) {
                what.push(format!("{p} disappeared"));
            }
        }
        return Freshness::Dirty(format!("input files: {}", what.join(", ")));
    }
    if m.upstream != now.upstream {
        let names: Vec<_> =
            now.upstream.iter().filter(|u| !m.upstream.contains(u)).map(|u| u.stage.clone()).collect();
        return Freshness::Dirty(format!("upstream results changed: {}", names.join(", ")));
    }
    if m.code_hash != now.code_hash {
        return Freshness::Dirty("the code that computes it changed".into());
    }
    if m.fingerprint != now.fingerprint {
        return Freshness::Dirty("fingerprint differs".into());
    }
    Freshness::Fresh
}
