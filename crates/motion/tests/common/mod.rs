//! Shared helpers of the integration tests: where the PEER records of `../shared` are.
//!
//! The records are read in place and never copied into the repository (PEER's terms forbid
//! redistributing them).

use std::path::{Path, PathBuf};

/// The directory of shared ground-motion files: `$FDAMP_SHARED_GROUND_MOTIONS`, else
/// `../../../shared/ground_motions` from this crate. `None` (after printing a SKIP line) when it
/// is absent, unless `FDAMP_REQUIRE_SHARED_DATA=1`, in which case absence fails the test.
pub fn shared_ground_motions(test: &str) -> Option<PathBuf> {
    let dir = std::env::var_os("FDAMP_SHARED_GROUND_MOTIONS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/ground_motions"));
    if dir.is_dir() {
        return Some(dir);
    }
    let required = std::env::var("FDAMP_REQUIRE_SHARED_DATA").is_ok_and(|v| v == "1");
    assert!(
        !required,
        "{test}: FDAMP_REQUIRE_SHARED_DATA=1 but the shared ground motions are not at {} \
         (set FDAMP_SHARED_GROUND_MOTIONS to their directory)",
        dir.display()
    );
    eprintln!(
        "SKIP {test}: no shared ground motions at {}; set FDAMP_SHARED_GROUND_MOTIONS to the \
         directory holding SOURCES.md and the .AT2 files",
        dir.display()
    );
    None
}
