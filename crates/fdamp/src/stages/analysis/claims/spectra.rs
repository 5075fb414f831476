//! The response-spectra claims (Figs 8–11) and the model agreement: the assembly against the
//! elasto-plastic model by Π_α, the no-slip threshold as an identity, the sensitivity to γ²,
//! where the reduction is consistent, and the optimum slip load.

use super::{Claim, Data, distinct, pct, verdict};
use anyhow::Result;

pub(super) fn model_agreement(d: &Data<'_>) -> Result<Vec<Claim>> {
    let (plan, agreement) = (d.plan, &d.agreement);
    let mut claims = Vec::new();
    // --- model agreement
    let (study, ratio) = (agreement.strs("study")?, agreement.f64s("assembly_over_elasto_plastic_minus_1")?);
    for (which, label) in
        [("spectra", "spectra (Figs 8-11)"), ("frequency_response", "frequency response (Figs 5-6)")]
    {
        let r: Vec<f64> =
            (0..agreement.rows()).filter(|&k| study[k] == which).map(|k| ratio[k].abs()).collect();
        let within = |x: f64| r.iter().filter(|&&v| v <= x).count() as f64 / r.len().max(1) as f64;
        let worst = r.iter().copied().fold(0.0, f64::max);
        claims.push(Claim {
            id: if which == "spectra" { "assembly_equals_elasto_plastic_spectra" } else { "assembly_equals_elasto_plastic_fr" },
            section: if which == "spectra" { "Response spectra; conclusions" } else { "Frequency response (Figs 5-6)" },
            claim: "The damper-assembly and elasto-plastic models give almost identical responses.",
            measured: format!(
                "{label}, α = {} s/m: {} of {} pairs within 1 %, {} within 5 %, {} within 10 %; worst {}; the agreement \
                 grows with Π_α (model_agreement_summary.parquet)",
                plan.physics.alpha_s_per_m,
                pct(within(0.01)),
                r.len(),
                pct(within(0.05)),
                pct(within(0.10)),
                pct(worst)
            ),
            verdict: verdict(within(0.05)),
            fails_where: if which == "spectra" {
                "small Π_α (short periods: small velocities relative to 1/α): the regularised slider creeps below f_s".into()
            } else {
                "small Π_α = α A λ / k (low β: a stiff frame moves slowly): the regularised slider creeps below f_s".into()
            },
        });
    }

    Ok(claims)
}

pub(super) fn no_slip_identity(d: &Data<'_>) -> Result<Vec<Claim>> {
    let no_slip = &d.no_slip;
    let mut claims = Vec::new();
    // --- spectra
    let consistent = no_slip.bools("consistent")?;
    let n_ok = consistent.iter().filter(|c| **c).count();
    claims.push(Claim {
        id: "no_slip_threshold_vs_psa",
        section: "Response spectra",
        claim: "The τ beyond which τ has no effect varies with the ground motion and is correlated with its pseudo-spectral acceleration.",
        measured: format!(
            "an identity, not a correlation: the elasto-plastic damper never slips from rest iff τ ≥ τ* = γ²/(1+γ²)·PSA_s/g, \
             PSA_s the record's pseudo-acceleration at T/√(1+γ²), ξ/√(1+γ²); τ* lies between the grid's last slipping and \
             first sticking τ on {n_ok} of {} (record, γ², period) rows",
            consistent.len()
        ),
        verdict: if n_ok == consistent.len() { "holds" } else { "holds with a qualification" },
        fails_where: String::new(),
    });

    Ok(claims)
}

pub(super) fn gamma_sensitivity(d: &Data<'_>) -> Result<Vec<Claim>> {
    let sp = &d.sp;
    let mut claims = Vec::new();
    let (srec, smodel, sg2, stau, speriod, snorm) = (
        sp.strs("record")?,
        sp.strs("model")?,
        sp.f64s("gamma2")?,
        sp.f64s("tau")?,
        sp.f64s("period_s")?,
        sp.f64s("normalized")?,
    );
    let sg2s = distinct(sg2);
    let index: std::collections::HashMap<(String, String, u64, u64, u64), f64> = (0..sp.rows())
        .map(|k| {
            (
                (
                    srec[k].clone(),
                    smodel[k].clone(),
                    sg2[k].to_bits(),
                    stau[k].to_bits(),
                    speriod[k].to_bits(),
                ),
                snorm[k],
            )
        })
        .collect();
    let mut steps = Vec::new();
    for w in sg2s.windows(2) {
        let mut d = Vec::new();
        for k in (0..sp.rows()).filter(|&k| sg2[k] == w[0]) {
            if let Some(v) = index.get(&(
                srec[k].clone(),
                smodel[k].clone(),
                w[1].to_bits(),
                stau[k].to_bits(),
                speriod[k].to_bits(),
            )) {
                d.push((v - snorm[k]).abs());
            }
        }
        steps.push((w[0], w[1], d.iter().sum::<f64>() / d.len().max(1) as f64));
    }
    let text: Vec<String> = steps.iter().map(|(a, b, d)| format!("{a}→{b}: {d:.3}")).collect();
    let below1: f64 = steps.iter().filter(|s| s.1 <= 1.0).map(|s| s.2).fold(0.0, f64::max);
    let above2: f64 = steps.iter().filter(|s| s.0 >= 2.0).map(|s| s.2).fold(0.0, f64::max);
    claims.push(Claim {
        id: "little_change_beyond_gamma2_1_to_2",
        section: "Response spectra; discussion",
        claim: "The response is sensitive to γ² below 1, not very sensitive above 1, and insignificantly changed above 2.",
        measured: format!("mean |Δ normalised peak| between neighbouring γ² of the spectra grid: {}", text.join(", ")),
        verdict: if above2 < 0.5 * below1 { "holds" } else { "holds with a qualification" },
        fails_where: String::new(),
    });

    Ok(claims)
}

pub(super) fn consistent_reduction(d: &Data<'_>) -> Result<Vec<Claim>> {
    let sp = &d.sp;
    let (smodel, speriod, snorm) = (sp.strs("model")?, sp.f64s("period_s")?, sp.f64s("normalized")?);
    let mut claims = Vec::new();
    let periods = distinct(speriod);
    let mut consistent_reduction = Vec::new();
    for &t in &periods {
        let v: Vec<f64> = (0..sp.rows())
            .filter(|&k| speriod[k] == t && smodel[k] == "elasto_plastic")
            .map(|k| snorm[k])
            .collect();
        if !v.is_empty() && v.iter().all(|&x| x < 1.0) {
            consistent_reduction.push(t);
        }
    }
    claims.push(Claim {
        id: "consistent_reduction_only_near_one_period",
        section: "Response spectra",
        claim: "Except for a period of 1.0 s, no period shows a consistent reduction or amplification across records.",
        measured: format!(
            "periods where every elasto_plastic run (every record, γ², τ) is below the bare frame: {} of {} ({})",
            consistent_reduction.len(),
            periods.len(),
            if consistent_reduction.is_empty() {
                "none".to_string()
            } else {
                format!("{:.3}–{:.3} s", consistent_reduction[0], consistent_reduction[consistent_reduction.len() - 1])
            }
        ),
        verdict: if consistent_reduction.iter().all(|&t| (0.8..=1.25).contains(&t)) {
            "holds"
        } else {
            "does not hold"
        },
        fails_where: if consistent_reduction.iter().all(|&t| (0.8..=1.25).contains(&t)) {
            String::new()
        } else {
            "a band of periods shows consistent reduction on this record set (above), not only 1 s".into()
        },
    });

    Ok(claims)
}

pub(super) fn optimum_pattern(d: &Data<'_>) -> Result<Vec<Claim>> {
    let optimum = &d.optimum;
    let mut claims = Vec::new();
    let (omodel, oratio) = (optimum.strs("model")?, optimum.f64s("tau_opt_over_tau_star")?);
    let floor = optimum.bools("at_search_floor")?;
    let ep = |k: &usize| omodel[*k] == "elasto_plastic";
    // an optimum at the search's floor is no optimum (no slip load in the range does better
    // than the τ → 0 limit, the bare frame): left out of the quartiles, and counted
    let at_floor = (0..optimum.rows()).filter(ep).filter(|&k| floor[k]).count();
    let mut r: Vec<f64> = (0..optimum.rows()).filter(ep).filter(|&k| !floor[k]).map(|k| oratio[k]).collect();
    r.sort_by(f64::total_cmp);
    let q = |p: f64| r.get(((r.len() as f64 - 1.0) * p).round() as usize).copied().unwrap_or(f64::NAN);
    claims.push(Claim {
        id: "optimum_slip_load_has_no_pattern",
        section: "Response spectra; abstract; conclusions",
        claim: "The optimum slip load cannot be set from system properties alone or ground-motion characteristics alone; no pattern is apparent.",
        measured: format!(
            "continuous optimum of elasto_plastic over {} (record, γ², period): τ_opt/τ* has quartiles {:.2}, {:.2}, {:.2} \
             (5–95 %: {:.3}–{:.2}): scaled by the record's own no-slip threshold it does not collapse to one value \
             ({at_floor} more cases have no optimum in (τ*/1000, τ*]: their smallest peak is at the search's floor, \
             where the response tends to the bare frame's)",
            r.len(),
            q(0.25),
            q(0.5),
            q(0.75),
            q(0.05),
            q(0.95)
        ),
        verdict: if q(0.75) / q(0.25).max(1e-12) > 1.5 { "holds" } else { "does not hold" },
        fails_where: String::new(),
    });

    Ok(claims)
}
