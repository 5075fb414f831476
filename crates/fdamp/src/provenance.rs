//! Where this binary's code came from, and the workspace it runs in.
//!
//! Stage manifests take their code hash from the source embedded at build time
//! (`build.rs`), so they describe the code that computed the outputs. When the binary runs
//! inside a workspace whose tree differs from that code for the stage at hand (a binary built
//! in another clone through a shared `CARGO_TARGET_DIR`, or source edited since the build), it
//! refuses: outputs would be fingerprinted as code the user does not have.

use anyhow::bail;
use pipeline::workspace::{self, GitRevision};
use pipeline::{CodeSource, SourceFile, Stage};
use std::path::Path;

mod embedded {
    include!(concat!(env!("OUT_DIR"), "/built_from.rs"));
}

/// The source this binary was built from.
pub fn built_from() -> CodeSource {
    CodeSource {
        files: embedded::BUILT_FROM
            .iter()
            .map(|(p, h)| SourceFile { path: (*p).into(), sha256: (*h).into() })
            .collect(),
        described_as: "the code this fdamp binary was built from".into(),
    }
}

/// The revision and code a run is recorded with.
pub struct Provenance {
    /// The git revision of the workspace it runs in (or why there is none).
    pub git: GitRevision,
    /// The code the stage's hash is taken over: what this binary was built from.
    pub code: CodeSource,
}

/// Find the workspace (`explicit`, else `cargo`'s `CARGO_MANIFEST_DIR`, else above the config,
/// else above the current directory) and check that its tree is the code this binary was built
/// from, for each of `stages`.
pub fn establish(explicit: Option<&Path>, config: &Path, stages: &[Stage]) -> anyhow::Result<Provenance> {
    let config_dir = config.parent().unwrap_or(Path::new("."));
    let root = workspace::locate(explicit, &[config_dir])?;
    let code = built_from();
    if let Some(root) = &root {
        let tree = CodeSource::from_tree(root)?;
        for &stage in stages {
            let ours = code.stage_hash(stage)?;
            let theirs = tree.stage_hash(stage)?;
            if ours != theirs {
                let paths = stage.code_paths();
                let differ: Vec<String> = pipeline::differing_files(&code.files, &tree.files)
                    .into_iter()
                    .filter(|f| paths.iter().any(|p| f == p || f.starts_with(&format!("{p}/"))))
                    .collect();
                let shown = differ.iter().take(6).cloned().collect::<Vec<_>>().join(", ");
                let more =
                    if differ.len() > 6 { format!(" and {} more", differ.len() - 6) } else { String::new() };
                bail!(
                    "stage {stage}: this fdamp binary was built from other source than the workspace at {} \
                     ({shown}{more} differ). Its outputs would be fingerprinted as code this tree does not \
                     have. Rebuild it from this tree (`cargo build --release -p fdamp`, or run the stage \
                     through `cargo xtask stage {stage}`, which rebuilds first); with a CARGO_TARGET_DIR \
                     shared between clones, a build in another clone may have replaced it.",
                    root.display()
                );
            }
        }
    }
    let git = workspace::git_revision(root.as_deref());
    Ok(Provenance { git, code })
}
