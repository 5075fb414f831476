//! Parallel map over cases with ordered results, failures as data and a progress bar.

use indicatif::{ParallelProgressIterator, ProgressBar, ProgressDrawTarget, ProgressStyle};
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
    pub error: String,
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
    /// `cases, failures, wall time, cases per second` as one line.
    pub fn summary_line(&self, label: &str) -> String {
        format!(
            "{label}: {} cases, {} failures, {:.2} s, {:.0} cases/s",
            self.cases,
            self.failures.len(),
            self.wall_s,
            self.cases as f64 / self.wall_s.max(1e-9)
        )
    }
}

/// Run `f` on every case in parallel. Results come back in case order (so tables are identical
/// whatever the thread count); an `Err` or a panic in one case is recorded as a [`Failure`].
/// A progress bar labelled `label` is drawn on stderr when it is a terminal.
pub fn par_map<C, R, F, D>(label: &str, cases: &[C], describe: D, f: F) -> SweepReport<R>
where
    C: Sync,
    R: Send,
    F: Fn(&C) -> Result<R, String> + Sync,
    D: Fn(&C) -> String + Sync,
{
    let t0 = Instant::now();
    let bar = ProgressBar::with_draw_target(Some(cases.len() as u64), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{prefix:>18} {bar:40} {pos}/{len} cases, {per_sec}, eta {eta}")
    {
        bar.set_style(style);
    }
    bar.set_prefix(label.to_string());
    let out: Vec<(usize, Result<R, String>)> = cases
        .par_iter()
        .enumerate()
        .progress_with(bar.clone())
        .map(|(i, c)| {
            let r = match catch_unwind(AssertUnwindSafe(|| f(c))) {
                Ok(r) => r,
                Err(p) => Err(format!(
                    "panicked: {}",
                    p.downcast_ref::<String>()
                        .map(String::as_str)
                        .or(p.downcast_ref::<&str>().copied())
                        .unwrap_or("?")
                )),
            };
            (i, r)
        })
        .collect();
    bar.finish_and_clear();
    let mut rows = Vec::with_capacity(out.len());
    let mut failures = Vec::new();
    for (i, r) in out {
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
    fn order_is_kept_and_failures_do_not_stop_the_sweep() {
        let cases: Vec<u32> = (0..1000).collect();
        let r = par_map(
            "test",
            &cases,
            |c| format!("case {c}"),
            |&c| {
                if c == 500 {
                    panic!("boom at {c}");
                }
                if c % 100 == 7 { Err(format!("odd {c}")) } else { Ok(c * 2) }
            },
        );
        assert_eq!(r.cases, 1000);
        assert_eq!(r.failures.len(), 11);
        assert!(r.failures.iter().any(|f| f.index == 500 && f.error.contains("boom at 500")));
        assert!(r.rows.windows(2).all(|w| w[0].0 < w[1].0));
        assert!(r.rows.iter().all(|(i, v)| *v == 2 * *i as u32));
    }
}
