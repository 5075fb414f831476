//! A binary finds its workspace at run time: `fdamp` built in one clone and run in another (as
//! with a `CARGO_TARGET_DIR` shared between clones) uses the other clone's tree and revision,
//! refuses when that tree's source for the stage differs from the code it was built from, and
//! outside any workspace says why it has no revision.

use pipeline::{CodeSource, Manifest, Stage};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    let dir = std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo test sets CARGO_MANIFEST_DIR");
    PathBuf::from(dir).join("../..")
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("mkdir");
    for e in std::fs::read_dir(from).expect("readable").flatten() {
        let (src, dst) = (e.path(), to.join(e.file_name()));
        if src.is_dir() {
            copy_dir(&src, &dst);
        } else {
            std::fs::copy(&src, &dst).expect("copy");
        }
    }
}

fn git(dir: &Path, args: &[&str]) -> String {
    let out = Command::new("git")
        .arg("-C")
        .arg(dir)
        .args(["-c", "user.name=t", "-c", "user.email=t@t", "-c", "commit.gpgsign=false"])
        .args(args)
        .output()
        .expect("git runs");
    assert!(out.status.success(), "git {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).trim().to_string()
}

/// A second clone of this workspace's source (as it is on disk), committed in a repository of
/// its own, with a one-record study.
fn second_clone() -> (tempfile::TempDir, PathBuf) {
    let t = tempfile::tempdir().expect("tempdir");
    let clone = t.path().join("clone");
    copy_dir(&root().join("crates"), &clone.join("crates"));
    for f in ["Cargo.toml", "Cargo.lock"] {
        std::fs::copy(root().join(f), clone.join(f)).expect("copy");
    }
    std::fs::create_dir_all(clone.join("gm")).expect("mkdir");
    let mut spec = motion::SyntheticSpec::preset_set()[0].clone();
    spec.duration_s = 4.0;
    spec.strong_end_s = 2.0;
    std::fs::write(clone.join("gm/A.AT2"), motion::write_at2(&motion::synthesize(&spec))).expect("write");
    std::fs::write(clone.join("study.toml"), "[motions]\ndir = \"gm\"\nrecords = [\"A.AT2\"]\n")
        .expect("write");
    git(&clone, &["init", "-q"]);
    git(&clone, &["add", "-A"]);
    git(&clone, &["commit", "-q", "-m", "clone"]);
    (t, clone)
}

/// `fdamp stage motions` with the config in `dir`, run from `dir`, without cargo's environment.
fn motions_stage(dir: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fdamp"))
        .args(["stage", "motions", "--config", "study.toml", "--results", "results"])
        .current_dir(dir)
        .env_remove("CARGO_MANIFEST_DIR")
        .output()
        .expect("fdamp runs")
}

#[test]
fn a_binary_run_in_another_clone_uses_that_clones_tree_and_revision() {
    let (_t, clone) = second_clone();
    let head = git(&clone, &["rev-parse", "HEAD"]);
    let out = motions_stage(&clone);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let m = Manifest::read(&clone.join("results"), Stage::Motions).expect("readable").expect("written");
    assert!(m.git_revision.starts_with(&head[..10]), "the clone's revision, not ours: {}", m.git_revision);
    let tree = CodeSource::from_tree(&clone).expect("tree").stage_hash(Stage::Motions).expect("hash");
    assert_eq!(m.code_hash, tree, "the code hash is that of the code that ran, which is the clone's tree");

    // a change outside the stage's code does not matter to it …
    let other = clone.join("crates/report/src/lib.rs");
    let text = std::fs::read_to_string(&other).expect("read");
    std::fs::write(&other, format!("{text}\n// edited in the clone\n")).expect("write");
    let out = motions_stage(&clone);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let m = Manifest::read(&clone.join("results"), Stage::Motions).expect("readable").expect("written");
    assert!(m.git_revision.contains("uncommitted changes"), "{}", m.git_revision);

    // … a change to it makes the binary refuse, naming the file and the tree
    let own = clone.join("crates/motion/src/lib.rs");
    let text = std::fs::read_to_string(&own).expect("read");
    std::fs::write(&own, format!("{text}\n// edited in the clone\n")).expect("write");
    let out = motions_stage(&clone);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "must refuse");
    assert!(err.contains("crates/motion/src/lib.rs") && err.contains("built from other source"), "{err}");
    assert!(err.contains(&clone.display().to_string()), "names the clone: {err}");

    // a code path that is gone is an error naming it, not a hash of "missing"
    std::fs::remove_dir_all(clone.join("crates/motion/src")).expect("rm");
    let out = motions_stage(&clone);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("crates/motion/src"), "{err}");
}

#[test]
fn outside_a_workspace_the_revision_is_unknown_and_says_why() {
    let t = tempfile::tempdir().expect("tempdir");
    let dir = t.path();
    std::fs::create_dir_all(dir.join("gm")).expect("mkdir");
    let mut spec = motion::SyntheticSpec::preset_set()[0].clone();
    spec.duration_s = 4.0;
    spec.strong_end_s = 2.0;
    std::fs::write(dir.join("gm/A.AT2"), motion::write_at2(&motion::synthesize(&spec))).expect("write");
    std::fs::write(dir.join("study.toml"), "[motions]\ndir = \"gm\"\nrecords = [\"A.AT2\"]\n")
        .expect("write");
    let out = motions_stage(dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let m = Manifest::read(&dir.join("results"), Stage::Motions).expect("readable").expect("written");
    if pipeline::workspace::find_upwards(dir).is_none() {
        assert!(m.git_revision.starts_with("unknown: run outside an fdamp workspace"), "{}", m.git_revision);
    }
    // the code hash is still the one of the code that ran: this workspace's, unchanged
    let ours = CodeSource::from_tree(&root()).expect("tree").stage_hash(Stage::Motions).expect("hash");
    assert_eq!(m.code_hash, ours);
}
