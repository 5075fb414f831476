//! The crate's error type.

use std::path::PathBuf;

/// Why a figure or the page could not be made.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A table could not be read, or lacks a column.
    #[error(transparent)]
    Table(#[from] tables::TableError),
    /// A table's rows do not fit together (e.g. a history row for a model with no summary row).
    #[error("{table}: {problem}")]
    Inconsistent {
        /// The table.
        table: String,
        /// What does not fit.
        problem: String,
    },
    /// plotters failed while drawing a panel.
    #[error("{figure}: drawing panel \"{panel}\": {problem}")]
    Draw {
        /// Figure file name.
        figure: String,
        /// Panel title.
        panel: String,
        /// plotters' message.
        problem: String,
    },
    /// A file could not be written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The IO error.
        source: std::io::Error,
    },
}
