//! Tidy checks that keep the documentation honest, run by `cargo test` (after
//! rust-analyzer's `xtask/src/tidy.rs`).

#[cfg(test)]
mod tests {
    use std::path::{Path, PathBuf};

    /// The workspace, from the environment `cargo test` runs the test in (never baked in).
    fn root() -> PathBuf {
        let dir = std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo test sets CARGO_MANIFEST_DIR");
        PathBuf::from(dir).join("..")
    }

    fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).expect("readable dir").flatten() {
            let p = e.path();
            if p.is_dir() {
                rust_files(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }

    #[test]
    fn every_crate_is_named_in_architecture_md() {
        let arch = std::fs::read_to_string(root().join("ARCHITECTURE.md")).expect("ARCHITECTURE.md");
        let mut missing = Vec::new();
        for e in std::fs::read_dir(root().join("crates")).expect("crates/").flatten() {
            if e.path().join("Cargo.toml").is_file() {
                let name = e.file_name().to_string_lossy().into_owned();
                if !arch.contains(&format!("`crates/{name}`")) {
                    missing.push(name);
                }
            }
        }
        assert!(missing.is_empty(), "crates not described in ARCHITECTURE.md's code map: {missing:?}");
    }

    #[test]
    fn every_rust_file_opens_with_a_module_doc_comment() {
        let mut files = Vec::new();
        rust_files(&root().join("crates"), &mut files);
        rust_files(&root().join("xtask"), &mut files);
        let bad: Vec<_> = files
            .iter()
            .filter(|f| !std::fs::read_to_string(f).unwrap_or_default().trim_start().starts_with("//!"))
            .map(|f| f.strip_prefix(root()).unwrap_or(f).display().to_string())
            .collect();
        assert!(bad.is_empty(), "files without a leading //! doc comment: {bad:?}");
    }

    #[test]
    fn every_crate_doc_says_what_it_is_not_for() {
        let mut bad = Vec::new();
        for e in std::fs::read_dir(root().join("crates")).expect("crates/").flatten() {
            let lib = e.path().join("src/lib.rs");
            if lib.is_file() {
                let text = std::fs::read_to_string(&lib).unwrap_or_default();
                let doc: String =
                    text.lines().take_while(|l| l.starts_with("//!")).collect::<Vec<_>>().join("\n");
                if !(doc.contains("For") && doc.contains("Not for")) {
                    bad.push(lib.strip_prefix(root()).unwrap_or(&lib).display().to_string());
                }
            }
        }
        assert!(bad.is_empty(), "crate docs must say what the crate is for and not for: {bad:?}");
    }

    #[test]
    fn no_peer_record_is_tracked() {
        // PEER's terms forbid redistributing their records: no .AT2/.VT2/.DT2 in the tree except
        // the project's own synthetic ones, which live under results/ (ignored).
        let out = std::process::Command::new("git").arg("ls-files").current_dir(root()).output();
        let Ok(out) = out else { return };
        let listed = String::from_utf8_lossy(&out.stdout);
        let bad: Vec<_> = listed
            .lines()
            .filter(|l| {
                let l = l.to_ascii_lowercase();
                l.ends_with(".at2") || l.ends_with(".vt2") || l.ends_with(".dt2")
            })
            .collect();
        assert!(bad.is_empty(), "record files tracked by git: {bad:?}");
    }
}
