//! Why one case of a sweep produced no row: kept typed until the stage writes it as a row of
//! `failures.parquet` (its `Display` is the row's `error` text).

use models::ModelError;
use solvers::SolveError;

/// A case that failed, by cause.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CaseError {
    /// The case's parameters were rejected while it was set up.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The run stopped without an answer.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// A shear building's run (`frames`) rejected or failed the case.
    #[error(transparent)]
    Frame(#[from] frames::FrameError),
    /// The run the case is normalised by (named: "the bare frame of record …") failed, so the
    /// case was not run; that run's own failure row says why.
    #[error("not run: {reference} failed")]
    ReferenceFailed {
        /// The reference run.
        reference: String,
    },
    /// The case's code panicked (the message, or `?` if it was not a string).
    #[error("panicked: {0}")]
    Panic(String),
    /// A grouped kernel returned the wrong number of results for its group.
    #[error("internal: {results} results for a group of {cases} cases")]
    GroupSize {
        /// Results returned.
        results: usize,
        /// Cases in the group.
        cases: usize,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_are_the_failure_rows_text() {
        assert_eq!(CaseError::Panic("boom".into()).to_string(), "panicked: boom");
        assert_eq!(
            CaseError::GroupSize { results: 3, cases: 4 }.to_string(),
            "internal: 3 results for a group of 4 cases"
        );
        let solve = SolveError::Diverged { t: 0.0, what: "no complete forcing cycle" };
        assert_eq!(CaseError::from(solve.clone()).to_string(), solve.to_string());
    }
}
