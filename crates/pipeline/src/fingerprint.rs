//! Content hashes: of files, of the code that computes a stage, and of a stage's whole input.

use crate::manifest::{FileEntry, UpstreamEntry};
use crate::stage::Stage;
use sha2::{Digest, Sha256};
use std::io::Read;
use std::path::Path;

/// SHA-256 of `bytes`, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

fn hex(d: &[u8]) -> String {
    use std::fmt::Write;
    d.iter().fold(String::with_capacity(64), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

/// SHA-256 of a file's contents, streamed.
pub fn sha256_file(path: &Path) -> std::io::Result<String> {
    let mut f = std::fs::File::open(path)?;
    let mut h = Sha256::new();
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let n = f.read(&mut buf)?;
        if n == 0 {
            break;
        }
        h.update(&buf[..n]);
    }
    Ok(hex(&h.finalize()))
}

/// Accumulates labelled parts into one hash (labels and lengths included, so parts cannot run
/// into each other).
#[derive(Clone, Default)]
pub struct Fingerprinter(Sha256);

impl Fingerprinter {
    /// A fresh hash.
    pub fn new() -> Self {
        Self(Sha256::new())
    }
    /// Add one labelled part.
    pub fn add(&mut self, label: &str, bytes: &[u8]) -> &mut Self {
        self.0.update((label.len() as u64).to_le_bytes());
        self.0.update(label.as_bytes());
        self.0.update((bytes.len() as u64).to_le_bytes());
        self.0.update(bytes);
        self
    }
    /// The hex digest.
    pub fn finish(&self) -> String {
        hex(&self.0.clone().finalize())
    }
}

/// One source file of the workspace: its path relative to the workspace root (`/`-separated)
/// and the SHA-256 of its contents.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct SourceFile {
    /// `crates/solvers/src/exact/mod.rs`.
    pub path: String,
    /// SHA-256 of the contents, hex.
    pub sha256: String,
}

/// A code path a stage names that the source does not have.
#[derive(Debug, thiserror::Error)]
#[error(
    "stage {stage}: its code path {path} is not in {source_of} (is this an fdamp workspace of the same \
     version? the list is Stage::code_paths in crates/pipeline/src/stage.rs)"
)]
pub struct MissingCodePath {
    /// The stage.
    pub stage: Stage,
    /// The path it names.
    pub path: &'static str,
    /// Where it was looked for (a workspace, or "the code this binary was built from").
    pub source_of: String,
}

/// The source files a code hash can cover, read from a workspace: `Cargo.lock` and every file
/// under `crates/*/src`, sorted by path. `fdamp`'s build script embeds the same list, made the
/// same way, for the code it is built from (`crates/fdamp/build.rs`; a test holds the two equal).
pub fn source_files(root: &Path) -> std::io::Result<Vec<SourceFile>> {
    let mut files = Vec::new();
    let lock = root.join("Cargo.lock");
    if lock.is_file() {
        files.push(lock);
    }
    let crates = root.join("crates");
    if crates.is_dir() {
        for e in std::fs::read_dir(&crates)? {
            collect(&e?.path().join("src"), &mut files)?;
        }
    }
    let mut out = Vec::with_capacity(files.len());
    for f in files {
        let rel = f.strip_prefix(root).unwrap_or(&f);
        let path = rel.components().map(|c| c.as_os_str().to_string_lossy()).collect::<Vec<_>>().join("/");
        out.push(SourceFile { path, sha256: sha256_file(&f)? });
    }
    out.sort();
    Ok(out)
}

/// Hash of the source that computes `stage`: every file of `files` under one of
/// [`Stage::code_paths`] (path and content hash, in sorted order). A code path with no file
/// is an error naming it; `source_of` says where the files came from, for that message.
pub fn code_hash(stage: Stage, files: &[SourceFile], source_of: &str) -> Result<String, MissingCodePath> {
    let mut fp = Fingerprinter::new();
    for rel in stage.code_paths() {
        let under = |f: &&SourceFile| {
            f.path == rel || (f.path.starts_with(rel) && f.path.as_bytes().get(rel.len()) == Some(&b'/'))
        };
        let mut any = false;
        for f in files.iter().filter(under) {
            fp.add(&f.path, f.sha256.as_bytes());
            any = true;
        }
        if !any {
            return Err(MissingCodePath { stage, path: rel, source_of: source_of.into() });
        }
    }
    Ok(fp.finish())
}

/// The source a code hash is computed over: a workspace's tree, or the code a binary was built
/// from (embedded by its build script).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CodeSource {
    /// The files, sorted by path.
    pub files: Vec<SourceFile>,
    /// Where they come from, for messages ("the workspace at /w").
    pub described_as: String,
}

impl CodeSource {
    /// The tree of the workspace at `root`.
    pub fn from_tree(root: &Path) -> std::io::Result<Self> {
        Ok(Self { files: source_files(root)?, described_as: format!("the workspace at {}", root.display()) })
    }
    /// The code hash of `stage` over these files.
    pub fn stage_hash(&self, stage: Stage) -> Result<String, MissingCodePath> {
        code_hash(stage, &self.files, &self.described_as)
    }
}

/// The files of `files` that differ from `other` (changed, added or removed), by path.
pub fn differing_files(files: &[SourceFile], other: &[SourceFile]) -> Vec<String> {
    let mut out: Vec<String> = files
        .iter()
        .filter(|f| !other.contains(f))
        .chain(other.iter().filter(|f| !files.contains(f)))
        .map(|f| f.path.clone())
        .collect();
    out.sort();
    out.dedup();
    out
}

fn collect(path: &Path, out: &mut Vec<std::path::PathBuf>) -> std::io::Result<()> {
    if path.is_file() {
        out.push(path.to_path_buf());
    } else if path.is_dir() {
        for entry in std::fs::read_dir(path)? {
            collect(&entry?.path(), out)?;
        }
    }
    Ok(())
}

/// A stage's fingerprint: its resolved tables, its input files' contents, its upstream stages'
/// output digests and its code hash. Never mtimes or absolute paths.
pub fn fingerprint(
    stage: Stage,
    params: &serde_json::Value,
    inputs: &[FileEntry],
    upstream: &[UpstreamEntry],
    code_hash: &str,
) -> String {
    let mut fp = Fingerprinter::new();
    fp.add("stage", stage.name().as_bytes());
    fp.add("params", params.to_string().as_bytes());
    for i in inputs {
        fp.add("input", format!("{} {}", i.path, i.sha256).as_bytes());
    }
    for u in upstream {
        fp.add("upstream", format!("{} {}", u.stage, u.outputs_digest).as_bytes());
    }
    fp.add("code", code_hash.as_bytes());
    fp.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_digest_and_labelled_parts() {
        // FIPS 180-2 test vector
        assert_eq!(sha256_hex(b"abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
        let a = Fingerprinter::new().add("x", b"ab").add("y", b"c").finish();
        let b = Fingerprinter::new().add("x", b"a").add("y", b"bc").finish();
        assert_ne!(a, b, "parts must not run into each other");
    }

    #[test]
    fn a_code_hash_covers_exactly_the_stage_paths_and_names_a_missing_one() {
        let f = |p: &str, h: &str| SourceFile { path: p.into(), sha256: h.into() };
        let mut files: Vec<SourceFile> =
            Stage::Motions.code_paths().iter().map(|p| f(&format!("{p}/x.rs"), "1")).collect();
        files.push(f("crates/report/src/lib.rs", "1"));
        let a = code_hash(Stage::Motions, &files, "test").expect("every path present");
        // a file of another crate does not change it; one of its own does
        files.last_mut().expect("one").sha256 = "2".into();
        assert_eq!(code_hash(Stage::Motions, &files, "test").expect("ok"), a);
        files[1].sha256 = "2".into();
        assert_ne!(code_hash(Stage::Motions, &files, "test").expect("ok"), a);
        // a prefix that is not a path component does not count as under it
        let lookalike = vec![f("Cargo.lock", "1"), f("crates/pipeline/srcx/a.rs", "1")];
        let e = code_hash(Stage::Motions, &lookalike, "the tree at /w").expect_err("missing");
        assert_eq!(e.path, "crates/pipeline/src");
        assert!(e.to_string().contains("crates/pipeline/src") && e.to_string().contains("/w"), "{e}");
    }
}
