//! Parquet tables of the pipeline (polars, eager only).
//!
//! (skeleton: filled in by its issue)
