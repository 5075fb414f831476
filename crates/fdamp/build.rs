//! Embeds the source this binary is built from: the path and SHA-256 of `Cargo.lock` and of
//! every file under `crates/*/src`, sorted, exactly as `pipeline::source_files` reads a tree at
//! run time (a test holds the two equal). Stage manifests take their code hash from this list,
//! so they describe the code that computed them even when the binary runs in another clone.
//!
//! On Linux the binary is linked as a fixed-address executable (`-no-pie`): as a position-
//! independent one, its ~65 000 relative relocations cost 0.8 ms at every start (1.9 → 1.05 ms
//! for `fdamp --version`), and tools that drive `fdamp frame` start it once per run.

use sha2::{Digest, Sha256};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn collect(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_file() {
        out.push(path.to_path_buf());
    } else if let Ok(rd) = std::fs::read_dir(path) {
        for e in rd.flatten() {
            collect(&e.path(), out);
        }
    }
}

fn main() {
    if std::env::var("CARGO_CFG_TARGET_OS").is_ok_and(|os| os == "linux") {
        println!("cargo:rustc-link-arg-bins=-no-pie");
    }
    let manifest_dir = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let root = manifest_dir.join("../..");
    let mut files = Vec::new();
    let lock = root.join("Cargo.lock");
    println!("cargo:rerun-if-changed={}", lock.display());
    if lock.is_file() {
        files.push(lock);
    }
    if let Ok(rd) = std::fs::read_dir(root.join("crates")) {
        for e in rd.flatten() {
            let src = e.path().join("src");
            if src.is_dir() {
                println!("cargo:rerun-if-changed={}", src.display());
                collect(&src, &mut files);
            }
        }
    }
    let mut rows: Vec<(String, String)> = files
        .iter()
        .map(|f| {
            let rel = f.strip_prefix(&root).unwrap_or(f);
            let path =
                rel.components().map(|c| c.as_os_str().to_string_lossy()).collect::<Vec<_>>().join("/");
            let bytes = std::fs::read(f).unwrap_or_else(|e| panic!("reading {}: {e}", f.display()));
            let hex = Sha256::digest(&bytes).iter().fold(String::new(), |mut s, b| {
                let _ = write!(s, "{b:02x}");
                s
            });
            (path, hex)
        })
        .collect();
    rows.sort();
    let mut code = String::from("/// (path, sha256) of every source file this binary was built from.\n");
    code.push_str("pub const BUILT_FROM: &[(&str, &str)] = &[\n");
    for (p, h) in rows {
        let _ = writeln!(code, "    ({p:?}, {h:?}),");
    }
    code.push_str("];\n");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets it")).join("built_from.rs");
    std::fs::write(&out, code).unwrap_or_else(|e| panic!("writing {}: {e}", out.display()));
}
