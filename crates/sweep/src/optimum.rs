//! The optimum slip load of the elasto-plastic damper under a record: the τ that minimises the
//! normalised peak displacement, searched continuously with the exact integrator, and the band
//! of τ within a given fraction of that minimum (how forgiving the design is).
//!
//! Only τ ∈ (0, τ*] needs searching: at and above the no-slip threshold τ* the damper is a
//! linear spring and the response is the stiffened frame's, whatever τ. A log-spaced scan over
//! three decades below τ* finds the best neighbourhood; a golden-section search inside the two
//! scan intervals around the best point refines it, and bisection refines the band's edges.

use crate::error::CaseError;
use crate::par::{SweepReport, par_map};
use crate::progress::OnProgress;
use crate::spectra::{RecordInput, record_case};
use models::DamperKind;
use solvers::Integrator;
use study::Physics;

/// Points of the log-spaced scan over [τ*/1000, τ*].
pub const SCAN_POINTS: usize = 32;
/// Golden-section iterations of the refinement (the bracket shrinks by 0.618 each).
const GOLDEN_ITERATIONS: usize = 12;
/// Local minima of the scan within this fraction of its best are all refined.
const REFINE_WITHIN: f64 = 0.02;
/// Bisections of each band edge.
const EDGE_ITERATIONS: usize = 6;

/// One case of the search: a record, γ² and period, with the threshold τ* and the bare
/// frame's peak there.
#[derive(Clone, Copy, Debug)]
pub struct OptimumCase {
    /// Index of the record.
    pub record: usize,
    /// γ².
    pub gamma2: f64,
    /// Bare frame period, s.
    pub period_s: f64,
    /// No-slip threshold τ* (from `analysis::no_slip_thresholds`).
    pub tau_star: f64,
    /// The bare frame's peak |u| (the normaliser), m.
    pub bare_peak_m: f64,
}

/// The optimum of one case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Optimum {
    /// τ of the smallest normalised peak.
    pub tau_opt: f64,
    /// That peak over the bare frame's.
    pub normalized_at_opt: f64,
    /// The contiguous τ range around `tau_opt` whose normalised peak is within `band` of the
    /// minimum; `tau_band_hi = τ*` means it reaches the no-slip response (and then holds for
    /// every larger τ).
    pub tau_band_lo: f64,
    /// Upper end of that range.
    pub tau_band_hi: f64,
    /// The minimum lies in the lowest scan interval, (τ*/1000, its next point]: the smallest
    /// peak may be below the searched range, where the response tends to the bare frame's
    /// (normalised 1) as τ → 0; `tau_opt` is then the range's floor, not an optimum.
    pub at_search_floor: bool,
    /// Runs made.
    pub runs: usize,
}

/// The normalised peak of the elasto-plastic frame at slip load `tau`.
fn normalized_peak(
    physics: &Physics,
    rec: &RecordInput<'_>,
    c: &OptimumCase,
    tau: f64,
) -> Result<f64, CaseError> {
    let exact = Integrator::Exact { max_step_s: None };
    let (case, mut peak) =
        record_case(physics, rec, c.period_s, DamperKind::ElastoPlastic, c.gamma2, tau, exact)?;
    solvers::simulate(&case, &mut peak)?;
    Ok(peak.peak_disp / c.bare_peak_m)
}

/// Search one case; `band` is the tolerated excess over the minimum (0.05 for 5 %).
pub fn search(
    physics: &Physics,
    rec: &RecordInput<'_>,
    c: &OptimumCase,
    band: f64,
) -> Result<Optimum, CaseError> {
    search_by(c.tau_star, band, |tau| normalized_peak(physics, rec, c, tau))
}

/// The search of [`search`] over any normalised response `f(τ)` with no-slip threshold
/// `tau_star` (the shear buildings' stage searches its roof displacement with it).
pub fn search_by<E>(
    tau_star: f64,
    band: f64,
    mut response: impl FnMut(f64) -> Result<f64, E>,
) -> Result<Optimum, E> {
    let mut runs = 0;
    let mut f = |tau: f64| {
        runs += 1;
        response(tau)
    };
    let lo = tau_star * 1e-3;
    let ratio = (tau_star / lo).powf(1.0 / (SCAN_POINTS - 1) as f64);
    let taus: Vec<f64> = (0..SCAN_POINTS)
        .map(|k| if k + 1 == SCAN_POINTS { tau_star } else { lo * ratio.powi(k as i32) })
        .collect();
    let values: Vec<f64> = taus.iter().map(|&t| f(t)).collect::<Result<_, _>>()?;
    let k = (0..SCAN_POINTS).min_by(|&a, &b| values[a].total_cmp(&values[b])).unwrap_or(0);
    // golden section in log τ over the scan intervals either side of every local minimum of
    // the scan close to the best (the response is not unimodal in τ: the best scan point's
    // neighbourhood need not hold the global minimum)
    let (mut best_tau, mut best) = (taus[k], values[k]);
    let local_minima: Vec<usize> = (0..SCAN_POINTS)
        .filter(|&i| {
            (i == 0 || values[i] <= values[i - 1]) && (i + 1 == SCAN_POINTS || values[i] <= values[i + 1])
        })
        .filter(|&i| values[i] <= values[k] * (1.0 + REFINE_WITHIN))
        .collect();
    for &m in &local_minima {
        let (tau, v) = golden(&mut f, taus[m.saturating_sub(1)], taus[(m + 1).min(SCAN_POINTS - 1)])?;
        if v < best {
            (best_tau, best) = (tau, v);
        }
    }
    // the band: the contiguous run of scan points within it around the best one, edges bisected
    let limit = best * (1.0 + band);
    let inside = |v: f64| v <= limit;
    let (mut i_lo, mut i_hi) = (k, k);
    while i_lo > 0 && inside(values[i_lo - 1]) {
        i_lo -= 1;
    }
    while i_hi + 1 < SCAN_POINTS && inside(values[i_hi + 1]) {
        i_hi += 1;
    }
    let mut edge = |out_tau: f64, in_tau: f64| -> Result<f64, E> {
        let (mut o, mut i) = (out_tau.ln(), in_tau.ln());
        for _ in 0..EDGE_ITERATIONS {
            let m = 0.5 * (o + i);
            if inside(f(m.exp())?) { i = m } else { o = m }
        }
        Ok(i.exp())
    };
    let band_lo = if i_lo == 0 { taus[0] } else { edge(taus[i_lo - 1], taus[i_lo])? };
    let band_hi = if i_hi + 1 == SCAN_POINTS { taus[i_hi] } else { edge(taus[i_hi + 1], taus[i_hi])? };
    Ok(Optimum {
        tau_opt: best_tau,
        normalized_at_opt: best,
        tau_band_lo: band_lo.min(best_tau),
        tau_band_hi: band_hi.max(best_tau),
        at_search_floor: best_tau <= taus[1],
        runs,
    })
}

/// The minimum of `f` over [a, b] by golden-section search in log τ: `(τ, f(τ))`.
fn golden<E>(f: &mut impl FnMut(f64) -> Result<f64, E>, a: f64, b: f64) -> Result<(f64, f64), E> {
    let phi = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (a.ln(), b.ln());
    let (mut x1, mut x2) = (b - phi * (b - a), a + phi * (b - a));
    let (mut f1, mut f2) = (f(x1.exp())?, f(x2.exp())?);
    for _ in 0..GOLDEN_ITERATIONS {
        if f1 <= f2 {
            b = x2;
            (x2, f2) = (x1, f1);
            x1 = b - phi * (b - a);
            f1 = f(x1.exp())?;
        } else {
            a = x1;
            (x1, f1) = (x2, f2);
            x2 = a + phi * (b - a);
            f2 = f(x2.exp())?;
        }
    }
    Ok(if f1 <= f2 { (x1.exp(), f1) } else { (x2.exp(), f2) })
}

/// The estimated cost of each search of [`optimal_slip`]: about 70 runs of the exact integrator
/// each (the count varies little), so a run's cost ([`crate::cost::record_run`]).
pub fn optimum_costs(records: &[RecordInput<'_>], cases: &[OptimumCase]) -> Vec<f64> {
    let exact = Integrator::Exact { max_step_s: None };
    cases
        .iter()
        .map(|c| {
            let r = &records[c.record];
            70.0 * crate::cost::record_run(
                exact,
                r.accel_mps2.len(),
                r.dt_s,
                c.period_s,
                c.gamma2,
                c.tau_star,
            )
        })
        .collect()
}

/// [`search`] over every case, in parallel (results in case order; a failing case is a failure).
pub fn optimal_slip(
    physics: &Physics,
    records: &[RecordInput<'_>],
    cases: &[OptimumCase],
    band: f64,
    progress: OnProgress<'_>,
) -> SweepReport<Optimum> {
    par_map(
        "optimal slip",
        progress,
        cases,
        |c| format!("record {}, gamma2 {}, period {} s", records[c.record].name, c.gamma2, c.period_s),
        |c| search(physics, &records[c.record], c, band),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::no_slip_thresholds;
    use solvers::spectrum::{SpectrumOptions, elastic_peaks};

    #[test]
    fn the_search_finds_the_minimum_a_brute_force_scan_finds() {
        let dt = 0.01;
        let acc: Vec<f64> = (0..1200)
            .map(|i| {
                let t = i as f64 * dt;
                let env = (t / 1.5).min(1.0) * (-(t - 5.0).max(0.0) / 2.0).exp();
                env * (4.0 * (6.3 * t).sin() + 2.5 * (2.9 * t + 0.7).sin() + (17.0 * t).cos())
            })
            .collect();
        let rec = RecordInput { name: "r".into(), synthetic: true, dt_s: dt, accel_mps2: &acc };
        let p = Physics { mass_kg: 1.0, g_mps2: 9.81, xi: 0.05, alpha_s_per_m: 100.0 };
        for (g2, t) in [(1.0, 0.6), (0.25, 1.5)] {
            let star = no_slip_thresholds(&p, &rec, &[g2], &[t], 0.1)[0][0].tau_star;
            let bare = elastic_peaks(&[t], dt, &acc, &SpectrumOptions { xi: p.xi, ..Default::default() })[0];
            let c = OptimumCase { record: 0, gamma2: g2, period_s: t, tau_star: star, bare_peak_m: bare };
            let got = search(&p, &rec, &c, 0.05).expect("runs");
            // brute force: 600 log-spaced τ over the same range
            let brute = (0..600)
                .map(|k| {
                    let tau = star * 1e-3 * 1000f64.powf(k as f64 / 599.0);
                    (tau, normalized_peak(&p, &rec, &c, tau).expect("runs"))
                })
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("points");
            assert!(
                got.normalized_at_opt <= brute.1 * (1.0 + 1e-3),
                "γ² {g2}, T {t}: search {got:?} vs brute force {brute:?}"
            );
            assert!(got.normalized_at_opt < 1.0, "a damper that slips helps somewhere: {got:?}");
            assert!(got.tau_band_lo <= got.tau_opt && got.tau_opt <= got.tau_band_hi);
            // the band's edges are where the response crosses 5 % over the optimum (to the
            // bisection's resolution), unless they are the ends of the search range
            let f = |tau: f64| normalized_peak(&p, &rec, &c, tau).expect("runs");
            assert!(f(got.tau_band_lo) <= got.normalized_at_opt * 1.05 + 1e-12);
            assert!(f(got.tau_band_hi) <= got.normalized_at_opt * 1.05 + 1e-12);
        }
    }
}
