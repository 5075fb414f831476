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

/// Hash of the source that computes `stage`: every file under [`Stage::code_paths`] (recursively,
/// in sorted order, by path relative to `root` and contents). Missing paths hash as missing.
pub fn code_hash(root: &Path, stage: Stage) -> std::io::Result<String> {
    let mut fp = Fingerprinter::new();
    for rel in stage.code_paths() {
        let path = root.join(rel);
        let mut files = Vec::new();
        collect(&path, &mut files)?;
        if files.is_empty() {
            fp.add(rel, b"<missing>");
        }
        files.sort();
        for f in files {
            let name = f.strip_prefix(root).unwrap_or(&f).to_string_lossy().replace('\\', "/");
            fp.add(&name, &std::fs::read(&f)?);
        }
    }
    Ok(fp.finish())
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
}
