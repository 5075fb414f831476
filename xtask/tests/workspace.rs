//! `cargo xtask` finds the workspace at run time: the xtask binary run in a second clone (as with
//! a `CARGO_TARGET_DIR` shared between clones) computes staleness over that clone's tree.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    let dir = std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo test sets CARGO_MANIFEST_DIR");
    PathBuf::from(dir).join("..")
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("mkdir");
    for e in std::fs::read_dir(from).expect("readable").flatten() {
        let (src, dst) = (e.path(), to.join(e.file_name()));
        if src.is_dir() { copy_dir(&src, &dst) } else { std::fs::copy(&src, &dst).map(|_| ()).expect("copy") }
    }
}

fn status(clone: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["status"])
        .current_dir(clone)
        .env_remove("CARGO_MANIFEST_DIR")
        .output()
        .expect("xtask runs")
}

#[test]
fn xtask_run_in_another_clone_uses_that_clones_tree() {
    let t = tempfile::tempdir().expect("tempdir");
    let clone = t.path().join("clone");
    copy_dir(&root().join("crates"), &clone.join("crates"));
    for f in ["Cargo.toml", "Cargo.lock", "pipeline.toml"] {
        std::fs::copy(root().join(f), clone.join(f)).expect("copy");
    }
    let out = status(&clone);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let first = text.lines().next().unwrap_or_default();
    assert!(first.contains(&clone.display().to_string()), "works on the clone: {first}");
    assert!(text.contains("motions") && text.contains("no manifest"), "{text}");

    // the clone loses a code path: the error names it and the clone, not ours
    std::fs::remove_dir_all(clone.join("crates/sweep/src")).expect("rm");
    let out = status(&clone);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{}", String::from_utf8_lossy(&out.stdout));
    assert!(err.contains("crates/sweep/src") && err.contains(&clone.display().to_string()), "{err}");

    // outside any workspace, xtask says so
    let plain = tempfile::tempdir().expect("tempdir");
    let out = status(plain.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("no fdamp workspace"), "{err}");
}
