//! `cargo xtask archive [--verify FILE]`: pack the current results for publication.

use crate::orchestrate::Context;
use pipeline::archive::{ArchiveManifest, create};
use serde_json::json;
use std::process::Command;

fn output(cmd: &str, args: &[&str], dir: &std::path::Path) -> Option<String> {
    let out = Command::new(cmd).args(args).current_dir(dir).output().ok()?;
    out.status.success().then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

pub fn create_archive(ctx: &Context) -> anyhow::Result<()> {
    let plan = ctx.plan()?;
    let git = pipeline::workspace::git_revision(Some(&ctx.root));
    let dirty = git.dirty();
    let (rev, short) = match &git {
        pipeline::workspace::GitRevision::Known { rev, .. } => (rev.clone(), rev.chars().take(10).collect()),
        unknown => (unknown.to_string(), "unknown".to_string()),
    };
    let manifest = ArchiveManifest {
        created_utc: pipeline::time::now_utc(),
        git_revision: rev,
        git_dirty: dirty,
        config: pipeline::all_params(&plan),
        tools: json!({
            "rustc": output("rustc", &["--version"], &ctx.root),
            "cargo": output("cargo", &["--version"], &ctx.root),
            "fdamp": env!("CARGO_PKG_VERSION"),
        }),
        synthetic: false,
        files: vec![],
    };
    let tag = if dirty { format!("{short}-dirty") } else { short };
    let path = create(&ctx.results, &ctx.results.join("archive"), &tag, manifest)?;
    println!("{} (verified)", path.display());
    Ok(())
}

pub fn verify(file: &std::path::Path) -> anyhow::Result<()> {
    let m = pipeline::archive::verify(file)?;
    println!(
        "{}: {} files verified; git {}{}; {}",
        file.display(),
        m.files.len(),
        m.git_revision,
        if m.git_dirty { " (dirty tree)" } else { "" },
        if m.synthetic { "SYNTHETIC records" } else { "real records" }
    );
    Ok(())
}
