//! The optimum slip load of each building under each record, per γ² and slip distribution: the
//! τ of the elasto-plastic dampers that minimises the peak roof displacement over the bare
//! frame's, searched continuously as the SDOF optimum is (`sweep::optimum::search_by`: a log
//! scan of [τ*/1000, τ*], golden-section refinement, the band's edges bisected).
//!
//! τ* is the building's no-slip threshold, from one run of the stiffened building (braces that
//! never slip): with slip forces f_s,i = τ w_i (w_i the distribution's force per unit τ), no
//! storey slips iff τ w_i ≥ max |f_b,i| for every i, so τ* = max_i max|f_b,i| / w_i; above it
//! every τ gives the stiffened building's response, so the search stops there.

use super::{exact, exact_cached, load};
use crate::stages::spectra::Records;
use frames::exact::PatternCache;
use frames::{Building, FrameError, FrameResult, SlipDistribution, StoreyDampers};
use sweep::optimum::{Optimum, search_by};
use sweep::{CaseError, SweepReport, par_map};

/// One search: a record, building, γ² and slip distribution.
pub(super) struct OptimumCase {
    pub record: usize,
    pub building: usize,
    pub gamma2: f64,
    pub distribution: SlipDistribution,
}

/// A search's result, with the response at the optimum.
pub(super) struct BuildingOptimum {
    pub tau_star: f64,
    pub optimum: Optimum,
    pub max_drift_ratio: f64,
    pub base_shear_ratio: f64,
}

fn largest(v: &[f64]) -> f64 {
    v.iter().copied().fold(0.0, f64::max)
}

/// The no-slip threshold of `building` with braces `kb` under the record, for `distribution`.
pub(super) fn no_slip_threshold(
    building: &Building,
    kb: &[f64],
    distribution: SlipDistribution,
    recs: &Records,
    record: usize,
    g: f64,
) -> Result<f64, FrameError> {
    let (l, t_end) = load(recs, record);
    let braced = exact(building, &StoreyDampers::stiffened(kb.to_vec()), &l, t_end)?;
    let per_tau = distribution.slip_forces(building, 1.0, g);
    Ok(braced.peak_damper_force_n.iter().zip(&per_tau).map(|(f, w)| f / w).fold(0.0, f64::max))
}

/// Search one case against its bare run.
fn search(
    building: &Building,
    c: &OptimumCase,
    bare: &FrameResult,
    recs: &Records,
    g: f64,
    band: f64,
) -> Result<BuildingOptimum, CaseError> {
    let kb = StoreyDampers::braces_from_gamma2(building, c.gamma2);
    let tau_star = no_slip_threshold(building, &kb, c.distribution, recs, c.record, g)?;
    let (l, t_end) = load(recs, c.record);
    // the runs differ only in their slip forces: their stick/slip patterns are shared
    let mut cache = PatternCache::new();
    let mut run = |tau: f64| {
        let fs = c.distribution.slip_forces(building, tau, g);
        exact_cached(building, &StoreyDampers::elasto_plastic(kb.clone(), fs), &l, t_end, &mut cache)
    };
    let optimum = search_by(tau_star, band, |tau| {
        run(tau).map(|r| super::rows::ratio(r.peak_roof_disp_m, bare.peak_roof_disp_m))
    })?;
    let at = run(optimum.tau_opt)?;
    Ok(BuildingOptimum {
        tau_star,
        optimum,
        max_drift_ratio: super::rows::ratio(largest(&at.peak_drift_m), largest(&bare.peak_drift_m)),
        base_shear_ratio: super::rows::ratio(at.peak_base_shear_n, bare.peak_base_shear_n),
    })
}

/// Every search, in parallel, in case order; `bare_of(record, building)` is the bare run (None:
/// it failed, and so does the search).
pub(super) fn search_all<'a>(
    buildings: &[Building],
    names: &[String],
    cases: &[OptimumCase],
    bare_of: impl Fn(usize, usize) -> Option<&'a FrameResult> + Sync,
    recs: &Records,
    g: f64,
    band: f64,
) -> SweepReport<BuildingOptimum> {
    par_map(
        "frames (optimum slip load)",
        &crate::progress::draw,
        cases,
        |c| {
            format!(
                "record {}, building {}, gamma2 {}, {}: optimum slip load",
                recs.names[c.record],
                names[c.building],
                c.gamma2,
                c.distribution.as_str()
            )
        },
        |c| {
            let bare = bare_of(c.record, c.building)
                .ok_or_else(|| super::bare_failed(recs, names, c.record, c.building))?;
            search(&buildings[c.building], c, bare, recs, g, band)
        },
    )
}
