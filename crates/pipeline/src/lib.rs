//! pipeline.toml schema, resolved plan, stage fingerprints, manifests, atomic output commit.
//!
//! (skeleton: filled in by its issue)
