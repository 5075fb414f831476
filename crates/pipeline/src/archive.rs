//! Archiving results for publication: every stage's outputs and manifest, plus a top-level
//! `ARCHIVE_MANIFEST.json` (git revision, resolved config, tool versions, sha256 of every file,
//! whether the records were synthetic), in one `.tar.gz`; and verifying such an archive.

use crate::fingerprint::{sha256_file, sha256_hex};
use crate::manifest::Manifest;
use crate::stage::Stage;
use serde::{Deserialize, Serialize};
use std::io::Read;
use std::path::{Path, PathBuf};

/// Name of the top-level manifest inside an archive.
pub const MANIFEST_NAME: &str = "ARCHIVE_MANIFEST.json";

/// A file in the archive.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ArchivedFile {
    /// Path inside the archive (`spectra/spectra.parquet`).
    pub path: String,
    /// SHA-256, hex.
    pub sha256: String,
    /// Size, bytes.
    pub bytes: u64,
}

/// The archive's top-level manifest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArchiveManifest {
    /// Creation time, UTC.
    pub created_utc: String,
    /// `git rev-parse HEAD` of the workspace, or "unknown".
    pub git_revision: String,
    /// Did the work tree have uncommitted changes?
    pub git_dirty: bool,
    /// The resolved configuration (every table).
    pub config: serde_json::Value,
    /// Tool versions (`rustc`, `cargo`, `fdamp`).
    pub tools: serde_json::Value,
    /// True if any stage ran on synthetic records.
    pub synthetic: bool,
    /// Every other file of the archive with its hash.
    pub files: Vec<ArchivedFile>,
}

/// Why an archive could not be made or does not verify.
#[derive(Debug, thiserror::Error)]
pub enum ArchiveError {
    /// A stage has no complete results.
    #[error("stage {0} has no manifest in the results: run it (cargo xtask reproduce) before archiving")]
    Incomplete(Stage),
    /// Filesystem trouble.
    #[error("{path}: {problem}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What failed.
        problem: String,
    },
    /// The archive does not match its manifest.
    #[error("{archive}: {problem}")]
    Mismatch {
        /// The archive.
        archive: PathBuf,
        /// The first difference, naming the file.
        problem: String,
    },
}

fn io(path: &Path, e: impl std::fmt::Display) -> ArchiveError {
    ArchiveError::Io { path: path.into(), problem: e.to_string() }
}

/// Collect the files to archive: each stage's manifest and outputs (relative to `results`).
fn stage_files(results: &Path) -> Result<(Vec<(String, PathBuf)>, bool), ArchiveError> {
    let mut files = Vec::new();
    let mut synthetic = false;
    for stage in Stage::ALL {
        let m = Manifest::read(results, stage)
            .map_err(|e| io(&Manifest::path(results, stage), e))?
            .ok_or(ArchiveError::Incomplete(stage))?;
        synthetic |= m.synthetic;
        m.verify_outputs(results).map_err(|p| io(&results.join(stage.name()), p))?;
        files.push((format!("{}/manifest.json", stage.name()), Manifest::path(results, stage)));
        for o in &m.outputs {
            files.push((format!("{}/{}", stage.name(), o.path), results.join(stage.name()).join(&o.path)));
        }
    }
    Ok((files, synthetic))
}

/// Write `<dir>/<date>-<tag>.tar.gz` from the complete results under `results`, then verify it.
/// `tag` is typically the short git revision. Returns the archive's path.
pub fn create(
    results: &Path,
    dir: &Path,
    tag: &str,
    mut manifest: ArchiveManifest,
) -> Result<PathBuf, ArchiveError> {
    let (files, synthetic) = stage_files(results)?;
    manifest.synthetic = synthetic;
    manifest.files = files
        .iter()
        .map(|(name, p)| {
            Ok(ArchivedFile {
                path: name.clone(),
                sha256: sha256_file(p).map_err(|e| io(p, e))?,
                bytes: std::fs::metadata(p).map_err(|e| io(p, e))?.len(),
            })
        })
        .collect::<Result<_, ArchiveError>>()?;
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let date: String = manifest.created_utc.chars().take(10).filter(|c| *c != '-').collect();
    let path = dir.join(format!("{date}-{tag}.tar.gz"));
    let tmp = dir.join(format!(".{date}-{tag}.tar.gz.tmp-{}", std::process::id()));
    {
        let f = std::fs::File::create(&tmp).map_err(|e| io(&tmp, e))?;
        let gz = flate2::write::GzEncoder::new(f, flate2::Compression::default());
        let mut tar = tar::Builder::new(gz);
        let json = serde_json::to_vec_pretty(&manifest).map_err(|e| io(&path, e))?;
        append(&mut tar, MANIFEST_NAME, &json).map_err(|e| io(&tmp, e))?;
        for (name, p) in &files {
            let bytes = std::fs::read(p).map_err(|e| io(p, e))?;
            append(&mut tar, name, &bytes).map_err(|e| io(&tmp, e))?;
        }
        let gz = tar.into_inner().map_err(|e| io(&tmp, e))?;
        let f = gz.finish().map_err(|e| io(&tmp, e))?;
        f.sync_all().map_err(|e| io(&tmp, e))?;
    }
    std::fs::rename(&tmp, &path).map_err(|e| io(&path, e))?;
    verify(&path)?;
    Ok(path)
}

fn append<W: std::io::Write>(tar: &mut tar::Builder<W>, name: &str, bytes: &[u8]) -> std::io::Result<()> {
    let mut h = tar::Header::new_gnu();
    h.set_size(bytes.len() as u64);
    h.set_mode(0o644);
    h.set_mtime(0); // reproducible archives: no timestamps
    h.set_cksum();
    tar.append_data(&mut h, name, bytes)
}

/// Re-read an archive and check every file against its manifest. The error names the first
/// file that is missing, extra, or different (or being read when the archive turned corrupt).
pub fn verify(archive: &Path) -> Result<ArchiveManifest, ArchiveError> {
    let bad = |problem: String| ArchiveError::Mismatch { archive: archive.into(), problem };
    let f = std::fs::File::open(archive).map_err(|e| io(archive, e))?;
    let mut tar = tar::Archive::new(flate2::read::GzDecoder::new(f));
    let mut seen: Vec<(String, String)> = Vec::new();
    let mut manifest: Option<ArchiveManifest> = None;
    let mut last = String::from("(the start)");
    let entries = tar.entries().map_err(|e| bad(format!("not a readable tar.gz: {e}")))?;
    for entry in entries {
        let mut entry = entry.map_err(|e| bad(format!("corrupt after {last}: {e}")))?;
        let name = entry.path().map(|p| p.to_string_lossy().into_owned()).unwrap_or_else(|_| "?".into());
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).map_err(|e| bad(format!("corrupt while reading {name}: {e}")))?;
        if name == MANIFEST_NAME {
            manifest = Some(
                serde_json::from_slice(&bytes)
                    .map_err(|e| bad(format!("{MANIFEST_NAME} is not valid: {e}")))?,
            );
        } else {
            seen.push((name.clone(), sha256_hex(&bytes)));
        }
        last = name;
    }
    let manifest = manifest.ok_or_else(|| bad(format!("no {MANIFEST_NAME} in the archive")))?;
    for f in &manifest.files {
        match seen.iter().find(|(n, _)| *n == f.path) {
            None => return Err(bad(format!("{} is listed in the manifest but missing", f.path))),
            Some((_, h)) if *h != f.sha256 => {
                return Err(bad(format!("{} does not match its sha256 in the manifest", f.path)));
            }
            _ => {}
        }
    }
    if let Some((n, _)) = seen.iter().find(|(n, _)| !manifest.files.iter().any(|f| f.path == *n)) {
        return Err(bad(format!("{n} is in the archive but not in its manifest")));
    }
    Ok(manifest)
}
