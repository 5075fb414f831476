//! Finding the fdamp workspace at run time, and the git revision it is at.
//!
//! Binaries never take the workspace from a path baked in at build time: a binary built in one
//! clone (a shared `CARGO_TARGET_DIR`, a copied or installed binary) must not describe another
//! clone's tree. The workspace is an explicit `--workspace`, else the directory `cargo run` /
//! `cargo test` name in `CARGO_MANIFEST_DIR` at run time, else the first ancestor of a start
//! directory (the config file's, then the current one) that is an fdamp workspace.

use std::fmt;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Why no workspace could be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WorkspaceError {
    /// `--workspace DIR` names a directory that is not an fdamp workspace.
    #[error(
        "--workspace {}: not an fdamp workspace (expected a Cargo.toml with [workspace] and crates/fdamp/ in it)",
        .0.display()
    )]
    NotAWorkspace(PathBuf),
}

/// Is `dir` the root of an fdamp workspace (a `Cargo.toml` with `[workspace]`, and
/// `crates/fdamp/Cargo.toml`)?
pub fn is_workspace(dir: &Path) -> bool {
    dir.join("crates/fdamp/Cargo.toml").is_file()
        && std::fs::read_to_string(dir.join("Cargo.toml"))
            .is_ok_and(|t| t.lines().any(|l| l.trim() == "[workspace]"))
}

/// The nearest ancestor of `start` (itself included) that is an fdamp workspace.
pub fn find_upwards(start: &Path) -> Option<PathBuf> {
    let start = std::path::absolute(start).ok()?;
    start.ancestors().find(|d| is_workspace(d)).map(Path::to_path_buf)
}

/// The workspace a binary works in: `explicit` if given (an error if it is not one), else
/// `CARGO_MANIFEST_DIR` from the environment (set by `cargo run` and `cargo test`), else the
/// nearest workspace above each of `starts` in turn, else above the current directory.
/// `Ok(None)` outside any workspace (an installed binary run on a user's own directory).
pub fn locate(explicit: Option<&Path>, starts: &[&Path]) -> Result<Option<PathBuf>, WorkspaceError> {
    if let Some(dir) = explicit {
        return match std::path::absolute(dir) {
            Ok(d) if is_workspace(&d) => Ok(Some(d)),
            _ => Err(WorkspaceError::NotAWorkspace(dir.to_path_buf())),
        };
    }
    let from_cargo = std::env::var_os("CARGO_MANIFEST_DIR").map(PathBuf::from);
    let cwd = std::env::current_dir().ok();
    let candidates =
        from_cargo.iter().map(PathBuf::as_path).chain(starts.iter().copied()).chain(cwd.as_deref());
    for start in candidates {
        let dir = if start.as_os_str().is_empty() { Path::new(".") } else { start };
        if let Some(root) = find_upwards(dir) {
            return Ok(Some(root));
        }
    }
    Ok(None)
}

/// The revision of the code, as provenance states it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GitRevision {
    /// A git checkout at `rev`; `changes` lists `git status --porcelain` lines (empty if clean).
    Known {
        /// Full commit hash.
        rev: String,
        /// Uncommitted changes, one `git status --porcelain` line each.
        changes: Vec<String>,
    },
    /// No revision, and why.
    Unknown(String),
}

impl GitRevision {
    /// `abc1234` or `abc1234 (with uncommitted changes)`, or `unknown: <why>`.
    pub fn short(&self) -> String {
        match self {
            GitRevision::Known { rev, changes } => {
                let s: String = rev.chars().take(10).collect();
                if changes.is_empty() { s } else { format!("{s} (with uncommitted changes)") }
            }
            GitRevision::Unknown(why) => format!("unknown: {why}"),
        }
    }
    /// Are there uncommitted changes (false when unknown)?
    pub fn dirty(&self) -> bool {
        matches!(self, GitRevision::Known { changes, .. } if !changes.is_empty())
    }
}

impl fmt::Display for GitRevision {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.short())
    }
}

/// The git revision of `workspace` (`None`: the binary runs outside any workspace).
pub fn git_revision(workspace: Option<&Path>) -> GitRevision {
    let Some(root) = workspace else {
        return GitRevision::Unknown(
            "run outside an fdamp workspace (no --workspace, and no workspace above the config or the \
             current directory); the code is identified by its source hash only"
                .into(),
        );
    };
    let run = |args: &[&str]| Command::new("git").arg("-C").arg(root).args(args).output();
    match run(&["rev-parse", "--show-toplevel", "HEAD"]) {
        Err(e) => GitRevision::Unknown(format!("git could not be run ({e}) in {}", root.display())),
        Ok(o) if !o.status.success() => {
            GitRevision::Unknown(format!("{} is not a git checkout (or has no commit yet)", root.display()))
        }
        Ok(o) => {
            let text = String::from_utf8_lossy(&o.stdout).into_owned();
            let mut lines = text.lines();
            let top = lines.next().unwrap_or_default();
            let rev = lines.next().unwrap_or_default().trim().to_string();
            // A workspace inside someone else's repository (an unpacked archive under $HOME) is not
            // that repository's revision.
            let same = std::fs::canonicalize(top).ok() == std::fs::canonicalize(root).ok();
            if !same {
                return GitRevision::Unknown(format!(
                    "{} is not a git checkout of its own (it lies inside {top})",
                    root.display()
                ));
            }
            let changes = run(&["status", "--porcelain"])
                .ok()
                .filter(|o| o.status.success())
                .map(|o| String::from_utf8_lossy(&o.stdout).lines().map(str::to_string).collect())
                .unwrap_or_else(|| vec!["?? (git status failed)".into()]);
            GitRevision::Known { rev, changes }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fake_workspace(dir: &Path) {
        std::fs::create_dir_all(dir.join("crates/fdamp")).expect("mkdir");
        std::fs::write(dir.join("Cargo.toml"), "[workspace]\nmembers = []\n").expect("write");
        std::fs::write(dir.join("crates/fdamp/Cargo.toml"), "[package]\n").expect("write");
    }

    #[test]
    fn the_workspace_is_found_above_a_start_directory() {
        let t = tempfile::tempdir().expect("tempdir");
        fake_workspace(t.path());
        std::fs::create_dir_all(t.path().join("configs/deep")).expect("mkdir");
        let found = find_upwards(&t.path().join("configs/deep")).expect("found");
        assert_eq!(std::fs::canonicalize(found).ok(), std::fs::canonicalize(t.path()).ok());
        let other = tempfile::tempdir().expect("tempdir");
        assert_eq!(find_upwards(other.path()), None, "a plain directory is not a workspace");
        assert!(matches!(locate(Some(other.path()), &[]), Err(WorkspaceError::NotAWorkspace(_))));
    }

    #[test]
    fn a_directory_that_is_not_a_checkout_says_so() {
        let t = tempfile::tempdir().expect("tempdir");
        fake_workspace(t.path());
        match git_revision(Some(t.path())) {
            GitRevision::Unknown(why) => assert!(why.contains("not a git checkout"), "{why}"),
            k => {
                // the temporary directory may lie inside a checkout (TMPDIR under a repository)
                panic!("expected unknown, got {k:?}")
            }
        }
        assert!(git_revision(None).short().starts_with("unknown: run outside"));
    }
}
