//! Sharded stage runs: one of N deterministic parts of a stage's case list, written beside the
//! stage's results, and the check that a set of parts can be merged.
//!
//! A part lives in `results/.parts-<stage>/<K>-of-<N>/` (`rows.parquet`, `failures.parquet`,
//! `part.json`). It is written like a stage: its `part.json` is removed first, the files go to a
//! staging directory (`.staging-<K>-of-<N>`), which is renamed into place, and `part.json` is
//! written last — so a part directory without `part.json` is a part that failed or was
//! interrupted. `part.json` carries the stage's fingerprint when the part ran: a part whose
//! fingerprint differs from the stage's now is stale (other parameters, inputs, upstream
//! results or code). The stage's own directory is untouched until `merge` commits it.
//!
//! The split ([`split`]) is contiguous in case order and balanced by an estimated cost per
//! case (the estimate is the numerics' business: `sweep`), so merging is concatenation.

use crate::commit::atomic_write;
use crate::fingerprint::sha256_file;
use crate::manifest::FileEntry;
use crate::stage::Stage;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// The stages whose case lists can be split: the three sweeps. (`motions` reads a few files and
/// `validation` runs one case per model; `report` draws; each takes seconds whole.)
pub const SHARDABLE: [Stage; 3] = [Stage::FrequencyResponse, Stage::Spectra, Stage::Analysis];

/// Part `index` of `count` (1-based, as `--shard K/N` and Slurm's `--array=1-N` say it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Shard {
    /// K, 1 ≤ K ≤ N.
    pub index: usize,
    /// N ≥ 1.
    pub count: usize,
}

impl Shard {
    /// Every part of an `count`-way split, in order.
    pub fn all(count: usize) -> impl Iterator<Item = Shard> {
        (1..=count).map(move |index| Shard { index, count })
    }

    /// This part's cases under [`split`].
    pub fn range(self, costs: &[f64], align: usize) -> Range<usize> {
        split(costs, self.count, align)[self.index - 1].clone()
    }

    /// The directory name of this part: `<K>-of-<N>`.
    pub fn dir_name(self) -> String {
        format!("{}-of-{}", self.index, self.count)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("shard \"{s}\": expected K/N with 1 <= K <= N, e.g. 2/8");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) =
            (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// Split cases `0..costs.len()` into `count` contiguous ranges of about equal total cost, each
/// boundary a multiple of `align` (cases run in groups of `align` stay together) and placed at
/// the aligned point whose cost prefix is nearest to k/count of the total. Deterministic: a
/// pure function of the costs. Ranges may be empty (more parts than groups).
pub fn split(costs: &[f64], count: usize, align: usize) -> Vec<Range<usize>> {
    let (n, count, align) = (costs.len(), count.max(1), align.max(1));
    // prefix[j] = cost of the cases before aligned boundary j (boundary j is case min(j·align, n))
    let mut prefix = vec![0.0];
    let mut acc = 0.0;
    for chunk in costs.chunks(align) {
        acc += chunk.iter().map(|c| c.max(0.0)).sum::<f64>();
        prefix.push(acc);
    }
    let mut bounds = vec![0usize];
    for k in 1..count {
        let target = acc * k as f64 / count as f64;
        let j = prefix.partition_point(|&p| p < target);
        let j =
            if j > 0 && j < prefix.len() && target - prefix[j - 1] < prefix[j] - target { j - 1 } else { j };
        let at = (j * align).min(n).max(*bounds.last().unwrap_or(&0));
        bounds.push(at);
    }
    bounds.push(n);
    bounds.windows(2).map(|w| w[0]..w[1]).collect()
}

/// `results/.parts-<stage>/`.
pub fn parts_dir(results: &Path, stage: Stage) -> PathBuf {
    results.join(format!(".parts-{}", stage.name()))
}

/// `results/.parts-<stage>/<K>-of-<N>/`.
pub fn part_dir(results: &Path, stage: Stage, shard: Shard) -> PathBuf {
    parts_dir(results, stage).join(shard.dir_name())
}

/// File name of a part's manifest.
pub const PART_MANIFEST: &str = "part.json";

/// `part.json`: what one part computed, from what.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartManifest {
    /// Stage name.
    pub stage: String,
    /// The stage's fingerprint when the part ran.
    pub fingerprint: String,
    /// Which part.
    pub shard: Shard,
    /// First case of the part (index into the stage's full case list).
    pub case_start: usize,
    /// One past its last case.
    pub case_end: usize,
    /// Cases in the stage's full list.
    pub cases_total: usize,
    /// Estimated cost of the part's cases (arbitrary unit: estimated integrator steps).
    pub estimated_cost: f64,
    /// Estimated cost of the whole list, same unit.
    pub estimated_cost_total: f64,
    /// Rows the part wrote (before any expansion the merge does).
    pub rows: usize,
    /// Cases of the part that failed (rows of its `failures.parquet`).
    pub failures: usize,
    /// Output files with hashes.
    pub outputs: Vec<FileEntry>,
    /// Wall time of the part's sweep, s.
    pub sweep_wall_s: f64,
    /// Wall time of the whole part run, s.
    pub wall_s: f64,
    /// Start time, UTC, ISO 8601.
    pub started_utc: String,
    /// Host the part ran on (`HOSTNAME`, or `unknown`).
    pub host: String,
    /// Version of the fdamp binary.
    pub fdamp_version: String,
    /// Git revision of the workspace it ran in.
    pub git_revision: String,
}

/// What is there for one part.
#[derive(Clone, Debug, PartialEq)]
pub enum PartState {
    /// Complete and computed from the current fingerprint.
    Ready(Box<PartManifest>),
    /// Never ran (no directory).
    Missing,
    /// The directory is there but `part.json` is not: the run failed or was interrupted.
    Incomplete,
    /// `part.json` cannot be read, or an output is missing or modified: why.
    Damaged(String),
    /// Computed from another fingerprint (parameters, inputs, upstream results or code changed).
    Stale,
}

impl fmt::Display for PartState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PartState::Ready(m) => write!(
                f,
                "ready: cases {}..{}, {} failures, {:.1} s on {}",
                m.case_start, m.case_end, m.failures, m.wall_s, m.host
            ),
            PartState::Missing => f.write_str("missing: never ran"),
            PartState::Incomplete => f.write_str("failed or interrupted: no part.json"),
            PartState::Damaged(why) => write!(f, "damaged: {why}"),
            PartState::Stale => f.write_str("stale: computed from other parameters, inputs or code"),
        }
    }
}

/// The state of part `shard` of `stage` against the stage's current `fingerprint`.
pub fn part_state(results: &Path, stage: Stage, shard: Shard, fingerprint: &str) -> PartState {
    let dir = part_dir(results, stage, shard);
    if !dir.is_dir() {
        return PartState::Missing;
    }
    let path = dir.join(PART_MANIFEST);
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return PartState::Incomplete,
        Err(e) => return PartState::Damaged(format!("{}: {e}", path.display())),
    };
    let m: PartManifest = match serde_json::from_slice(&bytes) {
        Ok(m) => m,
        Err(e) => return PartState::Damaged(format!("{}: not a valid part manifest: {e}", path.display())),
    };
    if m.fingerprint != fingerprint || m.shard != shard || m.stage != stage.name() {
        return PartState::Stale;
    }
    for o in &m.outputs {
        match sha256_file(&dir.join(&o.path)) {
            Ok(h) if h == o.sha256 => {}
            Ok(_) => return PartState::Damaged(format!("{} was modified after the part wrote it", o.path)),
            Err(_) => return PartState::Damaged(format!("{} is missing", o.path)),
        }
    }
    PartState::Ready(Box::new(m))
}

/// The part counts N for which a part directory of `stage` exists, ascending.
pub fn counts_present(results: &Path, stage: Stage) -> Vec<usize> {
    let mut out: Vec<usize> = std::fs::read_dir(parts_dir(results, stage))
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let (_, n) = name.split_once("-of-")?;
            if name.starts_with('.') { None } else { n.parse().ok() }
        })
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// Why a set of parts cannot be merged.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MergeError {
    /// No part directory at all.
    #[error("stage {stage}: no parts under {dir}: run `fdamp stage {stage} --shard K/N` for K = 1..N first")]
    NoParts {
        /// Stage.
        stage: Stage,
        /// Where they were looked for.
        dir: PathBuf,
    },
    /// Parts of several splits are there.
    #[error(
        "stage {stage}: parts of {counts:?}-way splits are under {dir}: say which with --shards N (or delete the other)"
    )]
    SeveralSplits {
        /// Stage.
        stage: Stage,
        /// The counts found.
        counts: Vec<usize>,
        /// The parts directory.
        dir: PathBuf,
    },
    /// Some parts are not ready.
    #[error(
        "stage {stage}: cannot merge {count} parts: {} not ready — {}. Re-run them with `fdamp stage {stage} --shard K/{count}` for each, or all at once with `cargo xtask merge {stage} --only-missing` (or `cargo xtask slurm --stages {stage} --shards {count} --only-missing --submit`)",
        .bad.len(), .bad.iter().map(|(s, st)| format!("part {s} {st}")).collect::<Vec<_>>().join("; ")
    )]
    NotReady {
        /// Stage.
        stage: Stage,
        /// N.
        count: usize,
        /// The parts to re-run and why.
        bad: Vec<(Shard, PartState)>,
    },
    /// The ready parts do not tile the case list (a bug, or hand-edited parts).
    #[error(
        "stage {stage}: part {shard} covers cases {start}..{end}, expected to start at {expected} of {total}: re-run it"
    )]
    Gap {
        /// Stage.
        stage: Stage,
        /// The part.
        shard: Shard,
        /// Its range.
        start: usize,
        /// Its range.
        end: usize,
        /// Where it should start.
        expected: usize,
        /// Cases in all.
        total: usize,
    },
}

/// Every part of `stage`'s `count`-way split (`None`: the one split present), checked: all
/// ready with `fingerprint`, tiling the case list in order. Returns them in order.
pub fn ready_parts(
    results: &Path,
    stage: Stage,
    count: Option<usize>,
    fingerprint: &str,
) -> Result<Vec<PartManifest>, MergeError> {
    let count = match count {
        Some(n) => n,
        None => match counts_present(results, stage).as_slice() {
            [] => return Err(MergeError::NoParts { stage, dir: parts_dir(results, stage) }),
            [n] => *n,
            many => {
                return Err(MergeError::SeveralSplits {
                    stage,
                    counts: many.to_vec(),
                    dir: parts_dir(results, stage),
                });
            }
        },
    };
    let states: Vec<(Shard, PartState)> =
        Shard::all(count).map(|s| (s, part_state(results, stage, s, fingerprint))).collect();
    let bad: Vec<(Shard, PartState)> =
        states.iter().filter(|(_, st)| !matches!(st, PartState::Ready(_))).cloned().collect();
    if !bad.is_empty() {
        return Err(MergeError::NotReady { stage, count, bad });
    }
    let parts: Vec<PartManifest> = states
        .into_iter()
        .filter_map(|(_, st)| match st {
            PartState::Ready(m) => Some(*m),
            _ => None,
        })
        .collect();
    let mut expected = 0;
    let total = parts.first().map_or(0, |p| p.cases_total);
    for p in &parts {
        if p.case_start != expected || p.case_end < p.case_start || p.cases_total != total {
            return Err(MergeError::Gap {
                stage,
                shard: p.shard,
                start: p.case_start,
                end: p.case_end,
                expected,
                total,
            });
        }
        expected = p.case_end;
    }
    if let Some(last) = parts.last()
        && expected != total
    {
        return Err(MergeError::Gap {
            stage,
            shard: last.shard,
            start: last.case_start,
            end: last.case_end,
            expected,
            total,
        });
    }
    Ok(parts)
}

/// An open part run: outputs go into [`PartCommit::dir`]; [`PartCommit::commit`] moves them to
/// the part's directory and writes `part.json` last. Dropped without commit, the part stays
/// missing or incomplete (its `part.json` was removed at [`PartCommit::begin`]).
#[derive(Debug)]
pub struct PartCommit {
    dest: PathBuf,
    staging: PathBuf,
}

impl PartCommit {
    /// Start part `shard` of `stage`: remove its `part.json`, make a fresh staging directory.
    pub fn begin(results: &Path, stage: Stage, shard: Shard) -> std::io::Result<Self> {
        let dest = part_dir(results, stage, shard);
        match std::fs::remove_file(dest.join(PART_MANIFEST)) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(e),
        }
        let staging = parts_dir(results, stage).join(format!(".staging-{}", shard.dir_name()));
        if staging.exists() {
            std::fs::remove_dir_all(&staging)?;
        }
        std::fs::create_dir_all(&staging)?;
        Ok(Self { dest, staging })
    }

    /// Where to write the part's files.
    pub fn dir(&self) -> &Path {
        &self.staging
    }

    /// Move the files into place and write `manifest` (its `outputs` filled in here).
    pub fn commit(self, mut manifest: PartManifest) -> std::io::Result<PartManifest> {
        let mut names: Vec<_> = std::fs::read_dir(&self.staging)?.collect::<Result<Vec<_>, _>>()?;
        names.sort_by_key(|e| e.file_name());
        manifest.outputs.clear();
        for e in names {
            if e.file_type()?.is_file() {
                manifest.outputs.push(FileEntry {
                    path: e.file_name().to_string_lossy().into_owned(),
                    sha256: sha256_file(&e.path())?,
                    bytes: e.metadata()?.len(),
                });
            }
        }
        if self.dest.exists() {
            std::fs::remove_dir_all(&self.dest)?;
        }
        std::fs::rename(&self.staging, &self.dest)?;
        let json = serde_json::to_vec_pretty(&manifest).map_err(std::io::Error::other)?;
        atomic_write(&self.dest.join(PART_MANIFEST), &json)?;
        Ok(manifest)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_reject_nonsense() {
        assert_eq!("2/8".parse::<Shard>(), Ok(Shard { index: 2, count: 8 }));
        for bad in ["0/4", "5/4", "1/0", "x/2", "3", "1/2/3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad} accepted");
        }
        assert_eq!(Shard { index: 3, count: 4 }.to_string(), "3/4");
    }

    #[test]
    fn split_tiles_the_cases_aligned_and_balances_cost() {
        // costs spanning three orders of magnitude, front-loaded
        let costs: Vec<f64> = (0..1003).map(|i| 1000.0 / (1.0 + i as f64)).collect();
        for n in [1, 2, 3, 7, 16] {
            let parts = split(&costs, n, 4);
            assert_eq!(parts.len(), n);
            assert_eq!(parts[0].start, 0);
            assert_eq!(parts[n - 1].end, costs.len());
            assert!(parts.windows(2).all(|w| w[0].end == w[1].start));
            assert!(parts[..n - 1].iter().all(|r| r.end % 4 == 0), "{parts:?}");
            let total: f64 = costs.iter().sum();
            for r in &parts {
                let c: f64 = costs[r.clone()].iter().sum();
                // within the cost of one aligned group of the ideal share
                assert!((c - total / n as f64).abs() <= 2.0 * 4.0 * 1000.0, "{n}: {r:?} costs {c}");
            }
        }
        // the largest case first: with equal shares unreachable the cut is nearest the target
        let p = split(&[10.0, 1.0, 1.0, 1.0], 2, 1);
        assert_eq!(p, vec![0..1, 1..4]);
        // more parts than cases: empty parts, still tiling
        let p = split(&[1.0, 1.0], 4, 1);
        assert_eq!(p.iter().map(|r| r.len()).sum::<usize>(), 2);
        assert_eq!(split(&[], 3, 4), vec![0..0, 0..0, 0..0]);
        // the same costs, the same split
        assert_eq!(split(&costs, 5, 4), split(&costs.clone(), 5, 4));
    }

    fn manifest(shard: Shard, start: usize, end: usize) -> PartManifest {
        PartManifest {
            stage: "spectra".into(),
            fingerprint: "fp".into(),
            shard,
            case_start: start,
            case_end: end,
            cases_total: 10,
            estimated_cost: 1.0,
            estimated_cost_total: 2.0,
            rows: end - start,
            failures: 0,
            outputs: vec![],
            sweep_wall_s: 0.0,
            wall_s: 0.0,
            started_utc: "now".into(),
            host: "here".into(),
            fdamp_version: "0".into(),
            git_revision: "unknown: test".into(),
        }
    }

    #[test]
    fn merge_refuses_missing_incomplete_stale_and_damaged_parts_naming_them() {
        let dir = tempfile::tempdir().expect("tempdir");
        let r = dir.path();
        let st = Stage::Spectra;
        let [one, two] = [Shard { index: 1, count: 2 }, Shard { index: 2, count: 2 }];
        assert!(matches!(ready_parts(r, st, None, "fp"), Err(MergeError::NoParts { .. })));
        let c = PartCommit::begin(r, st, one).expect("begin");
        std::fs::write(c.dir().join("rows.parquet"), b"rows").expect("write");
        c.commit(manifest(one, 0, 6)).expect("commit");
        let e = ready_parts(r, st, None, "fp").expect_err("part 2 missing").to_string();
        assert!(e.contains("part 2/2 missing"), "{e}");
        // an interrupted part: directory, no part.json
        let c = PartCommit::begin(r, st, two).expect("begin");
        std::fs::write(c.dir().join("rows.parquet"), b"half").expect("write");
        c.commit(manifest(two, 6, 10)).expect("commit");
        std::fs::remove_file(part_dir(r, st, two).join(PART_MANIFEST)).expect("rm");
        let e = ready_parts(r, st, None, "fp").expect_err("part 2 incomplete").to_string();
        assert!(e.contains("part 2/2 failed or interrupted"), "{e}");
        // re-run: ready, and the two tile 0..10
        let c = PartCommit::begin(r, st, two).expect("begin");
        std::fs::write(c.dir().join("rows.parquet"), b"rows2").expect("write");
        c.commit(manifest(two, 6, 10)).expect("commit");
        let parts = ready_parts(r, st, None, "fp").expect("ready");
        assert_eq!(parts.iter().map(|p| p.case_end).collect::<Vec<_>>(), vec![6, 10]);
        // another fingerprint: both stale
        let e = ready_parts(r, st, None, "other").expect_err("stale").to_string();
        assert!(e.contains("part 1/2 stale") && e.contains("part 2/2 stale"), "{e}");
        // a modified output
        std::fs::write(part_dir(r, st, one).join("rows.parquet"), b"edited").expect("edit");
        let e = ready_parts(r, st, None, "fp").expect_err("damaged").to_string();
        assert!(e.contains("part 1/2 damaged: rows.parquet was modified"), "{e}");
        // parts of another split beside these
        let c = PartCommit::begin(r, st, Shard { index: 1, count: 3 }).expect("begin");
        c.commit(manifest(Shard { index: 1, count: 3 }, 0, 3)).expect("commit");
        assert!(matches!(ready_parts(r, st, None, "fp"), Err(MergeError::SeveralSplits { .. })));
        assert_eq!(counts_present(r, st), vec![2, 3]);
    }
}
