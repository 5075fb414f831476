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

    /// The "Crate graph" table of ARCHITECTURE.md: crate → the workspace crates it may use.
    fn allowed_graph() -> std::collections::BTreeMap<String, Vec<String>> {
        let arch = std::fs::read_to_string(root().join("ARCHITECTURE.md")).expect("ARCHITECTURE.md");
        let section =
            arch.split("### Crate graph").nth(1).expect("ARCHITECTURE.md has a \"### Crate graph\" section");
        let mut out = std::collections::BTreeMap::new();
        for line in section.lines().skip_while(|l| !l.starts_with("| crate")).skip(2) {
            if !line.starts_with('|') {
                break;
            }
            let cells: Vec<&str> = line.split('|').map(str::trim).collect();
            let names = |c: &str| -> Vec<String> {
                c.split(',')
                    .map(|n| n.trim().trim_matches('`').to_string())
                    .filter(|n| !n.is_empty() && n != "—")
                    .collect()
            };
            out.insert(cells[1].trim_matches('`').to_string(), names(cells[2]));
        }
        out
    }

    fn metadata() -> serde_json::Value {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let out = std::process::Command::new(cargo)
            .args(["metadata", "--format-version", "1"])
            .current_dir(root())
            .output()
            .expect("cargo metadata runs");
        assert!(out.status.success(), "cargo metadata: {}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON")
    }

    #[test]
    fn the_crate_graph_is_the_one_architecture_md_draws() {
        let allowed = allowed_graph();
        let meta = metadata();
        let members: Vec<&str> = meta["packages"]
            .as_array()
            .expect("packages")
            .iter()
            .filter(|p| p["source"].is_null())
            .map(|p| p["name"].as_str().expect("name"))
            .collect();
        let mut problems = Vec::new();
        for p in meta["packages"].as_array().expect("packages").iter().filter(|p| p["source"].is_null()) {
            let name = p["name"].as_str().expect("name");
            let Some(may) = allowed.get(name) else {
                problems.push(format!("{name} is not in ARCHITECTURE.md's crate graph"));
                continue;
            };
            for d in p["dependencies"].as_array().expect("dependencies") {
                let dep = d["name"].as_str().expect("name");
                let normal = d["kind"].is_null() || d["kind"] == "build";
                if normal && members.contains(&dep) && !may.iter().any(|m| m == dep) {
                    problems.push(format!("{name} depends on {dep}, which ARCHITECTURE.md does not allow"));
                }
            }
        }
        assert!(problems.is_empty(), "{problems:#?}");
    }

    #[test]
    fn xtask_builds_neither_polars_plotters_rayon_nor_the_kernels() {
        // `cargo tree -p xtask` resolves features for xtask alone, as `cargo xtask` builds it
        // (`cargo metadata` unifies them over the workspace: polars turns on indexmap's rayon)
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let out = std::process::Command::new(cargo)
            .args(["tree", "-p", "xtask", "-e", "normal", "--prefix", "none", "--format", "{p}"])
            .current_dir(root())
            .output()
            .expect("cargo tree runs");
        assert!(out.status.success(), "cargo tree: {}", String::from_utf8_lossy(&out.stderr));
        let text = String::from_utf8_lossy(&out.stdout);
        let names: Vec<&str> = text.lines().filter_map(|l| l.split_whitespace().next()).collect();
        assert!(names.contains(&"pipeline"), "the graph is xtask's: {names:?}");
        for banned in
            ["polars", "plotters", "rayon", "models", "solvers", "sweep", "tables", "report", "faer"]
        {
            assert!(!names.contains(&banned), "xtask's graph contains {banned}: {names:?}");
        }
    }
}
