//! Parallel map over cases with ordered results, failures as data, and progress reported per
//! group of cases.

use crate::error::CaseError;
use crate::progress::{OnProgress, Progress};
use rayon::prelude::*;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Instant;

/// A case that produced no row.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// Index of the case in the grid.
    pub index: usize,
    /// The case, described (model, parameters).
    pub case: String,
    /// What went wrong.
    pub error: CaseError,
}

/// The outcome of a sweep.
#[derive(Clone, Debug)]
pub struct SweepReport<R> {
    /// Rows of the cases that succeeded, with their case index, in case order.
    pub rows: Vec<(usize, R)>,
    /// Cases that failed, in case order.
    pub failures: Vec<Failure>,
    /// Number of cases.
    pub cases: usize,
    /// Wall time, s.
    pub wall_s: f64,
}

impl<R> SweepReport<R> {
    /// The report of a sweep over cases `start..` of a longer list: case indices shifted by
    /// `start`, so they index the whole list.
    pub fn offset(mut self, start: usize) -> Self {
        self.rows.iter_mut().for_each(|(i, _)| *i += start);
        self.failures.iter_mut().for_each(|f| f.index += start);
        self
    }

    /// `cases, failures, wall time, cases per second` as one line (the rate to two significant
    /// figures below 10 per second: a slow sweep's rate is not 0).
    pub fn summary_line(&self, label: &str) -> String {
        let rate = self.cases as f64 / self.wall_s.max(1e-9);
        let digits = if rate >= 10.0 {
            0
        } else if rate >= 1.0 {
            1
        } else {
            2
        };
        format!(
            "{label}: {} cases, {} failures, {:.2} s, {rate:.digits$} cases/s",
            self.cases,
            self.failures.len(),
            self.wall_s,
        )
    }
}

/// Run `f` on every case in parallel. Results come back in case order (so tables are identical
/// whatever the thread count); an `Err` or a panic in one case is recorded as a [`Failure`].
/// Progress labelled `label` goes to `progress`, a case at a time.
pub fn par_map<C, R, F, D>(
    label: &str,
    progress: OnProgress<'_>,
    cases: &[C],
    describe: D,
    f: F,
) -> SweepReport<R>
where
    C: Sync,
    R: Send,
    F: Fn(&C) -> Result<R, CaseError> + Sync,
    D: Fn(&C) -> String + Sync,
{
    par_map_grouped(label, progress, cases, 1, describe, |group| group.iter().map(&f).collect())
}

/// As [`par_map`], with the cases handed to `f` in consecutive groups of `group` (the last may
/// be shorter), for kernels that run several cases at once; `f` returns one result per case of
/// its group, in order. A panic fails every case of its group.
pub fn par_map_grouped<C, R, F, D>(
    label: &str,
    progress: OnProgress<'_>,
    cases: &[C],
    group: usize,
    describe: D,
    f: F,
) -> SweepReport<R>
where
    C: Sync,
    R: Send,
    F: Fn(&[C]) -> Vec<Result<R, CaseError>> + Sync,
    D: Fn(&C) -> String + Sync,
{
    let t0 = Instant::now();
    let group = group.max(1);
    progress(Progress::Started { label, total: cases.len() });
    let out: Vec<Vec<Result<R, CaseError>>> = cases
        .par_chunks(group)
        .map(|chunk| {
            let r = match catch_unwind(AssertUnwindSafe(|| f(chunk))) {
                Ok(r) if r.len() == chunk.len() => r,
                Ok(r) => {
                    let e = CaseError::GroupSize { results: r.len(), cases: chunk.len() };
                    chunk.iter().map(|_| Err(e.clone())).collect()
                }
                Err(p) => {
                    let message = p
                        .downcast_ref::<String>()
                        .map(String::as_str)
                        .or(p.downcast_ref::<&str>().copied())
                        .unwrap_or("?");
                    let e = CaseError::Panic(message.to_string());
                    chunk.iter().map(|_| Err(e.clone())).collect()
                }
            };
            progress(Progress::Advanced { label, done: chunk.len() });
            r
        })
        .collect();
    progress(Progress::Finished { label });
    let mut rows = Vec::with_capacity(cases.len());
    let mut failures = Vec::new();
    for (i, r) in out.into_iter().flatten().enumerate() {
        match r {
            Ok(v) => rows.push((i, v)),
            Err(error) => failures.push(Failure { index: i, case: describe(&cases[i]), error }),
        }
    }
    SweepReport { rows, failures, cases: cases.len(), wall_s: t0.elapsed().as_secs_f64() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_line_gives_a_slow_sweeps_rate() {
        let report = |cases, wall_s| SweepReport::<()> { rows: vec![], failures: vec![], cases, wall_s };
        assert_eq!(report(16, 40.0).summary_line("x"), "x: 16 cases, 0 failures, 40.00 s, 0.40 cases/s");
        assert_eq!(report(16, 4.0).summary_line("x"), "x: 16 cases, 0 failures, 4.00 s, 4.0 cases/s");
        assert_eq!(report(960, 3.0).summary_line("x"), "x: 960 cases, 0 failures, 3.00 s, 320 cases/s");
    }

    #[test]
    fn order_is_kept_and_failures_do_not_stop_the_sweep() {
        let cases: Vec<u32> = (0..1000).collect();
        let r = par_map(
            "test",
            &crate::no_progress,
            &cases,
            |c| format!("case {c}"),
            |&c| {
                if c == 500 {
                    panic!("boom at {c}");
                }
                if c % 100 == 7 { Err(CaseError::Panic(format!("odd {c}"))) } else { Ok(c * 2) }
            },
        );
        assert_eq!(r.cases, 1000);
        assert_eq!(r.failures.len(), 11);
        assert!(
            r.failures.iter().any(|f| f.index == 500 && f.error == CaseError::Panic("boom at 500".into()))
        );
        assert!(r.rows.windows(2).all(|w| w[0].0 < w[1].0));
        assert!(r.rows.iter().all(|(i, v)| *v == 2 * *i as u32));
    }

    #[test]
    fn grouped_cases_keep_their_order_and_a_panic_fails_its_group_only() {
        let cases: Vec<u32> = (0..101).collect();
        let r = par_map_grouped(
            "test",
            &crate::no_progress,
            &cases,
            4,
            |c| format!("case {c}"),
            |g| {
                assert!(g.len() == 4 || g == [100], "group {g:?}");
                if g.contains(&50) {
                    panic!("boom");
                }
                g.iter()
                    .map(|&c| if c % 10 == 3 { Err(CaseError::Panic(format!("odd {c}"))) } else { Ok(c + 1) })
                    .collect()
            },
        );
        assert_eq!(r.cases, 101);
        // the group 48..52 panicked; 3, 13, ... failed alone
        let failed: Vec<usize> = r.failures.iter().map(|f| f.index).collect();
        assert!([48, 49, 50, 51].iter().all(|i| failed.contains(i)));
        assert_eq!(failed.len(), 4 + 10, "{failed:?}"); // 3, 13, …, 93 and the group 48..51
        assert!(r.rows.iter().all(|(i, v)| *v == *i as u32 + 1));
        assert!(r.rows.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn progress_counts_every_case_once_between_start_and_finish() {
        use std::sync::Mutex;
        let events = Mutex::new((0usize, 0usize, 0usize)); // (started total, advanced, finished)
        let on = |e: Progress<'_>| {
            let mut ev = events.lock().unwrap_or_else(|p| p.into_inner());
            match e {
                Progress::Started { total, .. } => ev.0 = total,
                Progress::Advanced { done, .. } => ev.1 += done,
                Progress::Finished { .. } => ev.2 += 1,
            }
        };
        let cases: Vec<u32> = (0..37).collect();
        let r = par_map_grouped(
            "test",
            &on,
            &cases,
            4,
            |c| format!("case {c}"),
            |g| g.iter().map(|&c| Ok(c)).collect(),
        );
        assert_eq!(r.rows.len(), 37);
        assert_eq!(*events.lock().unwrap_or_else(|p| p.into_inner()), (37, 37, 1));
    }
}
