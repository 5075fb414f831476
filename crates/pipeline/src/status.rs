//! Is a stage fresh? The same computation `fdamp` uses to fingerprint what it writes and
//! `xtask` uses to decide what to run, so the two can never disagree.

use crate::fingerprint::{CodeSource, MissingCodePath, fingerprint, sha256_file};
use crate::manifest::{FileEntry, Manifest, UpstreamEntry};
use crate::stage::Stage;
use std::fmt;
use std::path::Path;
use study::Plan;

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

/// Why the state of a stage could not be gathered.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StateError {
    /// An input file could not be read.
    #[error("reading its input files: {0}")]
    Io(#[from] std::io::Error),
    /// The code it names is not there.
    #[error(transparent)]
    MissingCode(#[from] MissingCodePath),
}

impl StageState {
    /// Gather the current state of `stage`, its code hash over `code`.
    pub fn current(plan: &Plan, results: &Path, stage: Stage, code: &CodeSource) -> Result<Self, StateError> {
        let params = crate::params::stage_params(plan, stage);
        let inputs = stage_inputs(plan, stage)?;
        let (upstream, missing_upstream) = match upstream_entries(results, stage) {
            Ok(u) => (u, None),
            Err(e) => (Vec::new(), Some(e)),
        };
        let code_hash = code.stage_hash(stage)?;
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
    Dirty(Dirty),
}

/// Why a stage must run.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Dirty {
    /// No manifest: never run, or interrupted.
    NoManifest,
    /// The manifest exists but cannot be read.
    UnreadableManifest(String),
    /// An upstream stage has no results.
    MissingUpstream(String),
    /// An output is missing or its hash differs from the manifest's.
    OutputsDamaged(String),
    /// These keys of its tables changed.
    ParamsChanged(Vec<String>),
    /// These input files appeared, changed or disappeared.
    InputsChanged(Vec<String>),
    /// These upstream stages' outputs changed.
    UpstreamChanged(Vec<String>),
    /// The code that computes it changed.
    CodeChanged,
    /// The fingerprint differs (nothing else does: a format change).
    FingerprintDiffers,
}

impl fmt::Display for Dirty {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Dirty::NoManifest => f.write_str("no manifest: never run, or interrupted"),
            Dirty::UnreadableManifest(e) => write!(f, "unreadable manifest: {e}"),
            Dirty::MissingUpstream(e) | Dirty::OutputsDamaged(e) => f.write_str(e),
            Dirty::ParamsChanged(keys) => write!(f, "parameters changed: {}", keys.join(", ")),
            Dirty::InputsChanged(what) => write!(f, "input files: {}", what.join(", ")),
            Dirty::UpstreamChanged(names) => write!(f, "upstream results changed: {}", names.join(", ")),
            Dirty::CodeChanged => f.write_str("the code that computes it changed"),
            Dirty::FingerprintDiffers => f.write_str("fingerprint differs"),
        }
    }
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
        Ok(None) => return Freshness::Dirty(Dirty::NoManifest),
        Err(e) => return Freshness::Dirty(Dirty::UnreadableManifest(e.to_string())),
    };
    if let Some(e) = &now.missing_upstream {
        return Freshness::Dirty(Dirty::MissingUpstream(e.clone()));
    }
    if let Err(e) = m.verify_outputs(results) {
        return Freshness::Dirty(Dirty::OutputsDamaged(e));
    }
    if m.params != now.params {
        let mut keys = Vec::new();
        changed_keys(&m.params, &now.params, "", &mut keys);
        return Freshness::Dirty(Dirty::ParamsChanged(keys));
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
        return Freshness::Dirty(Dirty::InputsChanged(what));
    }
    if m.upstream != now.upstream {
        let names: Vec<_> =
            now.upstream.iter().filter(|u| !m.upstream.contains(u)).map(|u| u.stage.clone()).collect();
        return Freshness::Dirty(Dirty::UpstreamChanged(names));
    }
    if m.code_hash != now.code_hash {
        return Freshness::Dirty(Dirty::CodeChanged);
    }
    if m.fingerprint != now.fingerprint {
        return Freshness::Dirty(Dirty::FingerprintDiffers);
    }
    Freshness::Fresh
}

/// What `reproduce` will do with a stage, as `status` shows it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Pending {
    /// Fresh, and nothing upstream will run: it will not run.
    Fresh,
    /// Dirty for a reason of its own: it will run.
    Dirty(Dirty),
    /// Fresh now, but these upstream stages will run first; it runs only if their outputs then
    /// change (otherwise it stays fresh: early cut-off).
    WaitsOn(Vec<Stage>),
}

impl fmt::Display for Pending {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Pending::Fresh => f.write_str("fresh"),
            Pending::Dirty(why) => write!(f, "dirty: {why}"),
            Pending::WaitsOn(up) => {
                let names: Vec<&str> = up.iter().map(|s| s.name()).collect();
                write!(
                    f,
                    "waits on {}: runs if {} outputs change, stays fresh if not",
                    names.join(", "),
                    if names.len() == 1 { "its" } else { "their" }
                )
            }
        }
    }
}

/// What `reproduce` would do with each of `stages` (in dependency order) now: fresh, dirty with
/// its reason, or waiting on upstream stages that will run.
pub fn pending(
    plan: &Plan,
    results: &Path,
    stages: &[Stage],
    code: &CodeSource,
) -> Result<Vec<(Stage, Pending)>, (Stage, StateError)> {
    let mut out: Vec<(Stage, Pending)> = Vec::new();
    for &stage in stages {
        let state = StageState::current(plan, results, stage, code).map_err(|e| (stage, e))?;
        let will_run: Vec<Stage> = stage
            .upstream()
            .iter()
            .copied()
            .filter(|up| out.iter().any(|(s, p)| s == up && *p != Pending::Fresh))
            .collect();
        let p = match freshness(results, stage, &state) {
            Freshness::Dirty(Dirty::MissingUpstream(_)) if !will_run.is_empty() => Pending::WaitsOn(will_run),
            Freshness::Dirty(why) => Pending::Dirty(why),
            Freshness::Fresh if will_run.is_empty() => Pending::Fresh,
            Freshness::Fresh => Pending::WaitsOn(will_run),
        };
        out.push((stage, p));
    }
    Ok(out)
}
