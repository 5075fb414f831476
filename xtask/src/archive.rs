//! `cargo xtask archive`: (written with the orchestration issue).

use crate::orchestrate::Context;

pub fn create(_ctx: &Context) -> anyhow::Result<()> {
    anyhow::bail!("archive is not implemented yet")
}

pub fn verify(_file: &std::path::Path) -> anyhow::Result<()> {
    anyhow::bail!("archive --verify is not implemented yet")
}
