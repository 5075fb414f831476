//! The frequency-response claims (Figs 5–6): where the reduction is largest, the new peak,
//! the region where τ has no effect, friction-only against the assembly, and the trends in τ
//! and γ.

use super::{Claim, Data, pct, verdict};
use anyhow::Result;

pub(super) fn fr_min_at_beta_1(d: &Data<'_>) -> Result<Vec<Claim>> {
    let (fr, staged, g2s, taus) = (&d.fr, d.staged, d.g2s.clone(), d.taus.clone());
    let mut claims = Vec::new();
    let mut at_one = (0, 0, f64::INFINITY, 0.0f64);
    for m in staged {
        for &g in &g2s {
            for &t in &taus {
                let c = fr.curve(m, g, t);
                let Some(&(b, _)) = c.iter().min_by(|a, b| a.1.total_cmp(&b.1)) else { continue };
                at_one.0 += usize::from((b - 1.0).abs() <= 0.06);
                at_one.1 += 1;
                at_one.2 = at_one.2.min(b);
                at_one.3 = at_one.3.max(b);
            }
        }
    }
    let share = at_one.0 as f64 / at_one.1.max(1) as f64;
    claims.push(Claim {
        id: "fr_min_at_beta_1",
        section: "Frequency response (Figs 5-6)",
        claim: "The maximum response reduction is at β = 1, for every γ and τ.",
        measured: format!(
            "β of the smallest normalised amplitude within 6 % of 1 (two grid steps) for {} of {} curves \
             (damper_assembly and elasto_plastic, every γ², τ); overall between β = {:.3} and {:.3}",
            at_one.0, at_one.1, at_one.2, at_one.3
        ),
        verdict: verdict(share),
        fails_where: if share < 1.0 {
            "curves whose minimum lies off β = 1 (see response.parquet)".into()
        } else {
            String::new()
        },
    });

    Ok(claims)
}

pub(super) fn fr_new_peak(d: &Data<'_>) -> Result<Vec<Claim>> {
    let (boundary, taus) = (&d.boundary, d.taus.clone());
    let mut claims = Vec::new();
    let (btau, bpeak, broot) =
        (boundary.f64s("tau")?, boundary.opt_f64s("beta_peak_grid")?, boundary.f64s("sqrt_1_plus_gamma2")?);
    let mut monotone = 0;
    for &t in &taus {
        let peaks: Vec<f64> =
            (0..boundary.rows()).filter(|&k| btau[k] == t).filter_map(|k| bpeak[k]).collect();
        monotone += usize::from(peaks.windows(2).all(|w| w[1] >= w[0]));
    }
    let ratios: Vec<f64> = (0..boundary.rows()).filter_map(|k| bpeak[k].map(|p| p / broot[k])).collect();
    let (rmin, rmax) = ratios.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
    let tau_max = taus.last().copied().unwrap_or(0.0);
    let at_tau_max: Vec<f64> = (0..boundary.rows())
        .filter(|&k| btau[k] == tau_max)
        .filter_map(|k| bpeak[k].map(|p| p / broot[k]))
        .collect();
    claims.push(Claim {
        id: "fr_new_peak_moves_right_with_gamma",
        section: "Frequency response (Figs 5-6)",
        claim: "An amplification peak appears at another β; it moves right with increasing γ, and sits at β ≈ √(1+γ²) where the damper does not slip.",
        measured: format!(
            "elasto_plastic: the peak's β rises with γ² for {monotone} of {} τ; β_peak/√(1+γ²) is {rmin:.2}–{rmax:.2} over \
             the grid and {:.2}–{:.2} at the largest τ = {tau_max} (the peak sits where the damper stops slipping, above \
             the no-slip resonance, and approaches it as τ grows)",
            taus.len(),
            at_tau_max.iter().copied().fold(f64::INFINITY, f64::min),
            at_tau_max.iter().copied().fold(0.0, f64::max)
        ),
        verdict: if monotone == taus.len() { "holds with a qualification" } else { "does not hold" },
        fails_where: "β ≈ √(1+γ²) only in the no-slip limit: at slipping τ the peak is higher (up to the factor above)".into(),
    });

    // τ has no effect for β > 1 + 2γ²: the spread over τ of the normalised amplitude there
    Ok(claims)
}

pub(super) fn fr_tau_no_effect(d: &Data<'_>) -> Result<Vec<Claim>> {
    let (fr, staged, g2s, taus, boundary) = (&d.fr, d.staged, d.g2s.clone(), d.taus.clone(), &d.boundary);
    let (bg2, btau, bexact, brule, bgrid) = (
        boundary.f64s("gamma2")?,
        boundary.f64s("tau")?,
        boundary.opt_f64s("beta_no_slip_exact")?,
        boundary.f64s("beta_rule_paper")?,
        boundary.opt_f64s("beta_no_slip_grid")?,
    );
    let mut claims = Vec::new();
    let mut worst = (0.0f64, 0.0, 0.0);
    let mut worst_hpp = 0.0f64;
    let mut rule_fails = Vec::new();
    for m in staged {
        for &g in &g2s {
            let curves_hpp: Vec<Vec<(f64, f64)>> = taus.iter().map(|&t| fr.curve_hpp(m, g, t)).collect();
            if let Some(first) = curves_hpp.first() {
                for (i, &(b, _)) in first.iter().enumerate() {
                    if b > 1.0 + 2.0 * g {
                        let vals: Vec<f64> =
                            curves_hpp.iter().filter_map(|c| c.get(i).map(|p| p.1)).collect();
                        let (lo, hi) =
                            vals.iter().fold((f64::INFINITY, 0.0f64), |(a, z), &v| (a.min(v), z.max(v)));
                        worst_hpp = worst_hpp.max(hi / lo - 1.0);
                    }
                }
            }
            let curves: Vec<Vec<(f64, f64)>> = taus.iter().map(|&t| fr.curve(m, g, t)).collect();
            let Some(first) = curves.first() else { continue };
            for (i, &(b, _)) in first.iter().enumerate() {
                if b <= 1.0 + 2.0 * g {
                    continue;
                }
                let vals: Vec<f64> = curves.iter().filter_map(|c| c.get(i).map(|p| p.1)).collect();
                let (lo, hi) = vals.iter().fold((f64::INFINITY, 0.0f64), |(a, z), &v| (a.min(v), z.max(v)));
                let spread = hi / lo - 1.0;
                if spread > worst.0 {
                    worst = (spread, g, b);
                }
                if spread > 1e-3 && !rule_fails.contains(&format!("{m} γ² = {g}")) {
                    rule_fails.push(format!("{m} γ² = {g}"));
                }
            }
        }
    }
    let exact_above_rule: Vec<String> = (0..boundary.rows())
        .filter(|&k| bexact[k].is_some_and(|b| b > brule[k]))
        .map(|k| format!("γ² = {}, τ = {}", bg2[k], btau[k]))
        .collect();
    let grid_above_rule = (0..boundary.rows()).filter(|&k| bgrid[k].is_some_and(|b| b > brule[k])).count();
    claims.push(Claim {
        id: "fr_tau_no_effect_beyond_1_plus_2gamma2",
        section: "Frequency response (Fig. 5); conclusions",
        claim: "τ ceases to have any effect on the response for β > 1 + 2γ².",
        measured: format!(
            "at β > 1 + 2γ², the largest spread over τ of the steady oscillation (half peak-to-peak) is {}, but of \
             the normalised peak |u| {} (γ² = {}, β = {:.3}): runs from rest still slip in their start-up transient \
             above the rule for {grid_above_rule} of {} (γ², τ), and the permanent set they leave shifts the \
             oscillation by an amount that depends on τ; the exact boundary above which the steady state never \
             slips (no_slip_boundary.parquet) exceeds the rule for {} (γ², τ) and is below it elsewhere",
            pct(worst_hpp),
            pct(worst.0),
            worst.1,
            worst.2,
            boundary.rows(),
            exact_above_rule.len(),
        ),
        verdict: if rule_fails.is_empty() {
            "holds"
        } else if worst_hpp <= 0.01 {
            "holds with a qualification"
        } else {
            "does not hold"
        },
        fails_where: {
            let mut w = vec!["the peak |u| from rest keeps a τ-dependent offset from transient slip".to_string()];
            if !exact_above_rule.is_empty() {
                w.push(format!("the steady state itself still slips above the rule at {}", exact_above_rule.join("; ")));
            }
            w.join("; ")
        },
    });

    // friction only underestimates
    // near resonance (0.5 ≤ β ≤ 2), where the paper's Fig. 6 compares them; far from it all
    // models tend to the bare frame
    Ok(claims)
}

pub(super) fn friction_only(d: &Data<'_>) -> Result<Vec<Claim>> {
    let (fr, g2s, taus) = (&d.fr, d.g2s.clone(), d.taus.clone());
    let mut claims = Vec::new();
    let mut under = (0, 0, Vec::new());
    for &g in &g2s {
        for &t in &taus {
            let (fo, da) = (fr.curve("friction_only", g, t), fr.curve("damper_assembly", g, t));
            for (a, b) in fo.iter().zip(&da).filter(|(a, _)| (0.5..=2.0).contains(&a.0)) {
                under.0 += usize::from(a.1 < b.1);
                under.1 += 1;
                under.2.push(a.1 / b.1);
            }
        }
    }
    under.2.sort_by(f64::total_cmp);
    let median = under.2.get(under.2.len() / 2).copied().unwrap_or(f64::NAN);
    let low = under.2.first().copied().unwrap_or(f64::NAN);
    let share = under.0 as f64 / under.1.max(1) as f64;
    claims.push(Claim {
        id: "friction_only_underestimates",
        section: "Frequency response (Fig. 6); conclusions",
        claim: "The friction-only model grossly underestimates the response.",
        measured: format!(
            "near resonance (0.5 ≤ β ≤ 2): friction_only below damper_assembly at {} of {} (γ², τ, β) points; ratio \
             friction_only / damper_assembly median {median:.3}, smallest {low:.3}",
            under.0, under.1
        ),
        verdict: verdict(share),
        fails_where: if share < 1.0 {
            "points where friction_only is not below (far from resonance both are ≈ 1)".into()
        } else {
            String::new()
        },
    });

    // increasing τ: more reduction and more amplification; increasing γ: less response
    Ok(claims)
}

pub(super) fn fr_trends(d: &Data<'_>) -> Result<Vec<Claim>> {
    let (fr, staged, g2s, taus) = (&d.fr, d.staged, d.g2s.clone(), d.taus.clone());
    let mut claims = Vec::new();
    let (mut tau_trend, mut gamma_trend, mut cases) = (0, 0, 0);
    for m in staged {
        for &g in &g2s {
            let mins: Vec<f64> = taus
                .iter()
                .map(|&t| fr.curve(m, g, t).iter().map(|p| p.1).fold(f64::INFINITY, f64::min))
                .collect();
            let maxs: Vec<f64> =
                taus.iter().map(|&t| fr.curve(m, g, t).iter().map(|p| p.1).fold(0.0, f64::max)).collect();
            tau_trend +=
                usize::from(mins.windows(2).all(|w| w[1] <= w[0]) && maxs.windows(2).all(|w| w[1] >= w[0]));
            cases += 1;
        }
        for &t in &taus {
            let at1: Vec<f64> = g2s
                .iter()
                .filter_map(|&g| {
                    fr.curve(m, g, t)
                        .iter()
                        .min_by(|a, b| (a.0 - 1.0).abs().total_cmp(&(b.0 - 1.0).abs()))
                        .map(|p| p.1)
                })
                .collect();
            gamma_trend += usize::from(at1.windows(2).all(|w| w[1] <= w[0]));
        }
    }
    claims.push(Claim {
        id: "fr_tau_increases_reduction_and_amplification",
        section: "Frequency response (Fig. 6)",
        claim: "With increasing τ the response reduction and the amplification both increase.",
        measured: format!(
            "the smallest normalised amplitude falls and the largest rises with τ (both monotone over the τ grid) for \
             {tau_trend} of {cases} (model, γ²) curve sets"
        ),
        verdict: verdict(tau_trend as f64 / cases.max(1) as f64),
        fails_where: "γ² where the reduction or the amplification is not monotone in τ (response.parquet)".into(),
    });
    claims.push(Claim {
        id: "fr_gamma_decreases_response",
        section: "Frequency response (Fig. 6)",
        claim: "With increasing γ the response keeps decreasing.",
        measured: format!(
            "the normalised amplitude at β = 1 falls with γ² for {gamma_trend} of {} (model, τ)",
            2 * taus.len()
        ),
        verdict: verdict(gamma_trend as f64 / (2 * taus.len()).max(1) as f64),
        fails_where: "read at β = 1; at other β the amplification peak moves with γ² (see the peak claim)"
            .into(),
    });

    Ok(claims)
}
