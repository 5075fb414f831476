//! `results/<stage>/manifest.json`: what a stage read, computed and wrote. Written last, so its
//! presence means the stage's outputs are complete.

use crate::fingerprint::Fingerprinter;
use crate::stage::Stage;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A file with its content hash.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileEntry {
    /// Path: relative to the stage directory for outputs; as the config names it for inputs.
    pub path: String,
    /// SHA-256, hex.
    pub sha256: String,
    /// Size, bytes.
    pub bytes: u64,
}

/// An upstream stage as this one saw it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct UpstreamEntry {
    /// Stage name.
    pub stage: String,
    /// Its [`Manifest::outputs_digest`].
    pub outputs_digest: String,
}

/// A stage's manifest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Stage name.
    pub stage: String,
    /// [`crate::fingerprint::fingerprint`] of everything below.
    pub fingerprint: String,
    /// Hash of the code that computed the stage.
    pub code_hash: String,
    /// The resolved config tables the stage used.
    pub params: serde_json::Value,
    /// Input files.
    pub inputs: Vec<FileEntry>,
    /// Upstream stages' output digests.
    pub upstream: Vec<UpstreamEntry>,
    /// Output files (relative to the stage directory), with hashes.
    pub outputs: Vec<FileEntry>,
    /// Hash of `outputs` (what downstream fingerprints include).
    pub outputs_digest: String,
    /// True when any output was computed from synthetic records.
    pub synthetic: bool,
    /// Version of the fdamp binary.
    pub fdamp_version: String,
    /// Git revision of the workspace the stage ran in (`unknown: <why>` outside a checkout).
    #[serde(default)]
    pub git_revision: String,
    /// Start time, UTC, ISO 8601.
    pub started_utc: String,
    /// Wall time of the stage, s.
    pub wall_s: f64,
    /// Things the user should know (missing records, failures, …).
    pub notes: Vec<String>,
    /// Stage-specific figures (cases, failures, cases per second, …).
    pub summary: serde_json::Value,
}

/// A manifest that exists but cannot be read.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {problem}")]
pub struct ManifestError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong.
    pub problem: String,
}

impl Manifest {
    /// `results/<stage>/manifest.json`.
    pub fn path(results: &Path, stage: Stage) -> PathBuf {
        results.join(stage.name()).join("manifest.json")
    }

    /// The manifest of `stage` under `results`, `None` if there is none.
    pub fn read(results: &Path, stage: Stage) -> Result<Option<Manifest>, ManifestError> {
        let path = Self::path(results, stage);
        match std::fs::read(&path) {
            Ok(bytes) => serde_json::from_slice(&bytes)
                .map(Some)
                .map_err(|e| ManifestError { path, problem: format!("not a valid manifest: {e}") }),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(ManifestError { path, problem: e.to_string() }),
        }
    }

    /// Digest of an output list.
    pub fn digest_outputs(outputs: &[FileEntry]) -> String {
        let mut fp = Fingerprinter::new();
        for o in outputs {
            fp.add(&o.path, o.sha256.as_bytes());
        }
        fp.finish()
    }

    /// Check that every output is present with the recorded hash; the first difference.
    pub fn verify_outputs(&self, results: &Path) -> Result<(), String> {
        let dir = results.join(&self.stage);
        for o in &self.outputs {
            let p = dir.join(&o.path);
            match crate::fingerprint::sha256_file(&p) {
                Ok(h) if h == o.sha256 => {}
                Ok(_) => return Err(format!("output {} was modified after the stage wrote it", o.path)),
                Err(_) => return Err(format!("output {} is missing", o.path)),
            }
        }
        Ok(())
    }
}
