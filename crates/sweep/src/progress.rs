//! Progress of a sweep, reported to the caller (the binary draws it; this library draws
//! nothing). Reported per case or group of cases, never per step.

/// One progress event of a labelled sweep (or pre-pass).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Progress<'a> {
    /// A sweep of `total` units (cases, records) starts.
    Started {
        /// What runs (`spectra`, `bare spectra`, …).
        label: &'a str,
        /// Units to do.
        total: usize,
    },
    /// `done` more units finished (from any thread).
    Advanced {
        /// As in `Started`.
        label: &'a str,
        /// Units just finished.
        done: usize,
    },
    /// The sweep is over.
    Finished {
        /// As in `Started`.
        label: &'a str,
    },
}

/// Where progress goes: called from the sweep's worker threads.
pub type OnProgress<'a> = &'a (dyn Fn(Progress<'_>) + Sync);

/// Report nothing.
pub fn no_progress(_: Progress<'_>) {}
