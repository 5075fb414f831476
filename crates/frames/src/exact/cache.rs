//! The stick/slip patterns kept across runs: a pattern depends on the building, the braces k_b
//! and a harmonic's frequency, not on the slip forces, so the runs of a slip-load search (the
//! `frames` stage re-runs one building at ~55 values of τ) factorise each stuck set once. The
//! cache knows what it was built for and starts afresh for anything else.

use crate::building::Building;
use crate::pattern::Pattern;
use crate::pattern_modes::PatternEigensolver;
use std::collections::HashMap;

/// What a cache's patterns were computed for.
#[derive(Clone, Debug, PartialEq)]
struct Key {
    mass: Vec<f64>,
    stiffness: Vec<f64>,
    rayleigh: (f64, f64),
    kb: Vec<f64>,
    lambda: Option<f64>,
    eigensolver: PatternEigensolver,
}

/// Patterns of one building, brace set and load frequency, for [`super::run_cached`].
#[derive(Default)]
pub struct PatternCache {
    key: Option<Key>,
    pub(super) patterns: Vec<Pattern>,
    pub(super) index: HashMap<Vec<bool>, usize>,
}

impl PatternCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// The number of patterns held.
    pub fn len(&self) -> usize {
        self.patterns.len()
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.patterns.is_empty()
    }

    /// Make the cache serve `building` with braces `kb` under a load of frequency `lambda`
    /// (`None`: a record), its patterns' modes by `eigensolver`: kept if it already does,
    /// emptied otherwise.
    pub(super) fn prepare(
        &mut self,
        building: &Building,
        kb: &[f64],
        lambda: Option<f64>,
        eigensolver: PatternEigensolver,
    ) {
        let key = Key {
            mass: building.mass().to_vec(),
            stiffness: building.stiffness().to_vec(),
            rayleigh: building.rayleigh(),
            kb: kb.to_vec(),
            lambda,
            eigensolver,
        };
        if self.key.as_ref() != Some(&key) {
            self.patterns.clear();
            self.index.clear();
            self.key = Some(key);
        }
        // the grid factors are refilled on a pattern's first step in this run, as in a fresh
        // one (the step length they were cached for carries the round-off of that instant), so
        // a run's numbers do not depend on what ran before it
        for p in &mut self.patterns {
            p.grid.h = f64::NAN;
        }
    }
}
