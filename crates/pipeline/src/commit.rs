//! Writing a stage's outputs so that an interruption never leaves a half-written table that
//! looks complete: clear the manifest, write into a staging directory, rename it into place,
//! write the manifest last.

use crate::fingerprint::sha256_file;
use crate::manifest::{FileEntry, Manifest};
use crate::stage::Stage;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Write `bytes` to `path` atomically: a temporary file beside it, flushed, then renamed.
pub fn atomic_write(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)
}

/// An open stage run. Outputs go into [`StageCommit::dir`]; [`StageCommit::commit`] moves them
/// into `results/<stage>/` and writes the manifest. Dropped without commit, nothing of it is
/// visible (and the stage stays dirty: its manifest was removed at [`StageCommit::begin`]).
#[derive(Debug)]
pub struct StageCommit {
    results: PathBuf,
    stage: Stage,
    staging: PathBuf,
}

impl StageCommit {
    /// Start a run of `stage` under `results`: remove its manifest (the stage is dirty from now
    /// until commit) and make a fresh staging directory.
    pub fn begin(results: &Path, stage: Stage) -> std::io::Result<Self> {
        std::fs::create_dir_all(results)?;
        match std::fs::remove_file(Manifest::path(results, stage)) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(e),
        }
        let staging = results.join(format!(".staging-{}", stage.name()));
        if staging.exists() {
            std::fs::remove_dir_all(&staging)?;
        }
        std::fs::create_dir_all(&staging)?;
        Ok(Self { results: results.into(), stage, staging })
    }

    /// Where to write outputs.
    pub fn dir(&self) -> &Path {
        &self.staging
    }

    /// Move the outputs into place and write `manifest` (its `outputs` and `outputs_digest` are
    /// filled in here). Returns the manifest as written.
    pub fn commit(self, mut manifest: Manifest) -> std::io::Result<Manifest> {
        let mut outputs = Vec::new();
        let mut names: Vec<_> = std::fs::read_dir(&self.staging)?.collect::<Result<Vec<_>, _>>()?;
        names.sort_by_key(|e| e.file_name());
        for e in names {
            if e.file_type()?.is_file() {
                let p = e.path();
                outputs.push(FileEntry {
                    path: e.file_name().to_string_lossy().into_owned(),
                    sha256: sha256_file(&p)?,
                    bytes: e.metadata()?.len(),
                });
            }
        }
        manifest.outputs_digest = Manifest::digest_outputs(&outputs);
        manifest.outputs = outputs;
        let dest = self.results.join(self.stage.name());
        if dest.exists() {
            std::fs::remove_dir_all(&dest)?;
        }
        std::fs::rename(&self.staging, &dest)?;
        let json = serde_json::to_vec_pretty(&manifest).map_err(std::io::Error::other)?;
        atomic_write(&dest.join("manifest.json"), &json)?;
        Ok(manifest)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn manifest() -> Manifest {
        Manifest {
            stage: "motions".into(),
            fingerprint: "f".into(),
            code_hash: "c".into(),
            params: serde_json::Value::Null,
            inputs: vec![],
            upstream: vec![],
            outputs: vec![],
            outputs_digest: String::new(),
            synthetic: false,
            fdamp_version: "0".into(),
            git_revision: "unknown: test".into(),
            started_utc: "now".into(),
            wall_s: 0.0,
            notes: vec![],
            summary: serde_json::Value::Null,
        }
    }

    #[test]
    fn commit_replaces_outputs_and_writes_the_manifest_last() {
        let dir = tempfile::tempdir().expect("tempdir");
        let r = dir.path();
        let c = StageCommit::begin(r, Stage::Motions).expect("begin");
        std::fs::write(c.dir().join("a.parquet"), b"one").expect("write");
        let m = c.commit(manifest()).expect("commit");
        assert_eq!(m.outputs.len(), 1);
        assert!(Manifest::read(r, Stage::Motions).expect("readable").is_some());
        m.verify_outputs(r).expect("intact");
        // an interrupted second run: manifest gone, old outputs intact, staging not visible
        let c = StageCommit::begin(r, Stage::Motions).expect("begin");
        std::fs::write(c.dir().join("a.parquet"), b"half").expect("write");
        drop(c);
        assert!(Manifest::read(r, Stage::Motions).expect("readable").is_none());
        assert_eq!(std::fs::read(r.join("motions/a.parquet")).expect("old output"), b"one");
        // modifying an output by hand is detected
        let c = StageCommit::begin(r, Stage::Motions).expect("begin");
        std::fs::write(c.dir().join("a.parquet"), b"two").expect("write");
        let m = c.commit(manifest()).expect("commit");
        std::fs::write(r.join("motions/a.parquet"), b"edited").expect("edit");
        assert!(m.verify_outputs(r).expect_err("modified").contains("modified"));
    }
}
