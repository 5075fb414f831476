//! The analysis stage's figures: the exact no-slip threshold τ* against the grid's runs, the
//! optimum slip load and its 5 % band, the agreement of the two staged models against Π_α,
//! and the share of the input energy the slider dissipates (E_D/E_I spectra).

use super::panel::{self, Axis, Band, Curve, Guide, Layout, LegendPlace, Marker, Panel};
use super::{
    DISSIPATION_RATIO, Figure, MODEL_AGREEMENT, NO_SLIP_THRESHOLD, OPTIMAL_SLIP, list, log_span, num,
    record_label, setup_lines, synthetic_caption, synthetic_suffix,
};
use crate::ReportError;
use crate::data::{Analysis, Spectra, distinct, same};
use plotters::style::RGBColor;
use std::path::Path;

const PERIOD: &str = "period T (s)";
const EP: &str = "elasto_plastic";
const SLIPPED: RGBColor = RGBColor(215, 60, 20);
const STUCK: RGBColor = RGBColor(30, 120, 60);
const STAR: RGBColor = RGBColor(20, 40, 140);

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v
}

/// τ* against period, one panel per record (rows) and γ² of `gamma2` (columns): the exact
/// threshold as a line, and every elasto_plastic run of the spectra grid at its (T, τ) as a
/// filled dot if it slipped (`slip_count` > 0) or a hollow square if it did not. Where τ* is
/// right, the dots lie below the line and the squares above it.
pub fn no_slip_threshold(
    an: &Analysis,
    sp: &Spectra,
    gamma2: &[f64],
    setup: &str,
    dir: &Path,
) -> Result<Figure, ReportError> {
    let records = distinct(an.no_slip.iter().map(|r| (r.record.clone(), r.synthetic)));
    let shown = |g: f64| gamma2.iter().any(|&x| same(x, g));
    let t_range = log_span(an.no_slip.iter().map(|r| r.period_s), 1.0, (0.05, 5.0));
    let runs: Vec<_> = sp.rows.iter().filter(|r| r.model == EP && shown(r.gamma2)).collect();
    let y_range = log_span(
        an.no_slip.iter().filter(|r| shown(r.gamma2)).map(|r| r.tau_star).chain(runs.iter().map(|r| r.tau)),
        1.4,
        (0.01, 1.0),
    );
    let mut panels = Vec::new();
    let mut notes = Vec::new();
    let (mut n_slip, mut n_stuck, mut n_bad) = (0, 0, 0);
    for (record, synthetic) in &records {
        for &g in gamma2 {
            let mut p = Panel::new(
                format!("{}, γ² = {}", record_label(record, *synthetic), num(g)),
                Axis::log(PERIOD, t_range),
                Axis::log("slip load ratio τ (−)", y_range),
            );
            let mut star: Vec<(f64, f64)> = an
                .no_slip
                .iter()
                .filter(|r| &r.record == record && same(r.gamma2, g))
                .map(|r| (r.period_s, r.tau_star))
                .collect();
            star.sort_by(|a, b| a.0.total_cmp(&b.0));
            n_bad += an
                .no_slip
                .iter()
                .filter(|r| &r.record == record && same(r.gamma2, g) && !r.consistent)
                .count();
            let mine: Vec<_> = runs.iter().filter(|r| &r.record == record && same(r.gamma2, g)).collect();
            let slipped: Vec<(f64, f64)> =
                mine.iter().filter(|r| r.slip_count > 0).map(|r| (r.period_s, r.tau)).collect();
            let stuck: Vec<(f64, f64)> =
                mine.iter().filter(|r| r.slip_count == 0).map(|r| (r.period_s, r.tau)).collect();
            n_slip += slipped.len();
            n_stuck += stuck.len();
            if star.is_empty() {
                let msg = format!("no rows for γ² = {}", num(g));
                notes.push(format!("{NO_SLIP_THRESHOLD}: {record}: {msg} in analysis/no_slip.parquet"));
                p.message = Some(msg);
            } else {
                p.curves.push(Curve::points("slipped", SLIPPED, Marker::Dot, 5, slipped));
                p.curves.push(Curve::points("stuck", STUCK, Marker::Square, 5, stuck));
                p.curves.push(Curve::new("τ* (exact)", STAR, 2, star));
            }
            panels.push(p);
        }
    }
    if panels.is_empty() {
        let mut p = Panel::new("no rows", Axis::log(PERIOD, t_range), Axis::log("τ (−)", y_range));
        p.message = Some("analysis/no_slip.parquet has no rows".into());
        panels.push(p);
    }
    let cols = gamma2.len().clamp(1, 4);
    let layout = Layout { width: 470, height: 320, legend: LegendPlace::Bottom(34), cols };
    let synthetic = records.iter().any(|(_, s)| *s);
    let title = format!(
        "No-slip threshold τ* of the elasto-plastic damper against the grid{}",
        synthetic_suffix(synthetic)
    );
    let drawn = panel::draw_all(&panels, &layout, NO_SLIP_THRESHOLD)?;
    let svg = panel::compose(&title, &setup_lines(setup), &drawn, &layout);
    let taus = sorted(distinct(runs.iter().map(|r| r.tau)));
    let caption = format!(
        "The exact threshold τ* = γ²/(1+γ²)·PSA_s/g above which the elasto-plastic damper never slips from rest \
         (analysis/no_slip.parquet, column tau_star; PSA_s of the frame stiffened by the brace), against the \
         frame period on log axes, one row per record ({}) and one column per γ² ({}, the report's spectra γ²). \
         Markers: every elasto_plastic run of the spectra grid (spectra/spectra.parquet, τ = {}) at its period \
         and τ, a filled dot where it slipped (slip_count > 0, {n_slip} runs) and a hollow square where it did \
         not ({n_stuck}); where τ* is exact the dots lie below the line and the squares above it. {}{}",
        records.iter().map(|(r, _)| r.as_str()).collect::<Vec<_>>().join(", "),
        list(gamma2),
        list(&taus),
        if n_bad == 0 {
            "Every (record, γ², period) drawn is consistent (column consistent).".to_string()
        } else {
            format!("{n_bad} (record, γ², period) rows drawn are not consistent (column consistent = false).")
        },
        synthetic_caption(synthetic)
    );
    Figure { file: NO_SLIP_THRESHOLD.into(), title, caption, svg, notes }.write(dir, setup)
}

/// τ_opt (left, with its 5 % band shaded) and τ_opt/τ* (right) against period, one row per
/// record, one curve per γ² of `gamma2`; elasto_plastic, continuous search.
pub fn optimal_slip(an: &Analysis, gamma2: &[f64], setup: &str, dir: &Path) -> Result<Figure, ReportError> {
    let rows: Vec<_> = an
        .optimal
        .iter()
        .filter(|r| r.model == EP && r.method == "continuous" && gamma2.iter().any(|&g| same(g, r.gamma2)))
        .collect();
    let records = distinct(rows.iter().map(|r| r.record.clone()));
    let t_range = log_span(rows.iter().map(|r| r.period_s), 1.0, (0.05, 5.0));
    let tau_range = log_span(
        rows.iter().flat_map(|r| [r.tau_opt, r.tau_band_lo, r.tau_band_hi, r.tau_star]),
        1.3,
        (1e-3, 1.0),
    );
    let ratio_range = log_span(rows.iter().map(|r| r.tau_opt_over_tau_star), 1.3, (1e-2, 1.0));
    let ratio_range = (ratio_range.0, ratio_range.1.max(1.3));
    let mut panels = Vec::new();
    let mut notes = Vec::new();
    for record in &records {
        let label = record_label(record, an.record_synthetic(record));
        let mut left = Panel::new(
            format!("{label}: τ_opt"),
            Axis::log(PERIOD, t_range),
            Axis::log("τ_opt (−)", tau_range),
        );
        let mut right = Panel::new(
            format!("{label}: τ_opt / τ*"),
            Axis::log(PERIOD, t_range),
            Axis::log("τ_opt / τ* (−)", ratio_range),
        );
        for (i, &g) in gamma2.iter().enumerate() {
            let mut mine: Vec<_> = rows.iter().filter(|r| &r.record == record && same(r.gamma2, g)).collect();
            mine.sort_by(|a, b| a.period_s.total_cmp(&b.period_s));
            if mine.is_empty() {
                notes.push(format!("{OPTIMAL_SLIP}: {record}: no elasto_plastic rows for γ² = {}", num(g)));
                continue;
            }
            let color = panel::sequential(i, gamma2.len());
            let label = format!("γ² = {}", num(g));
            left.bands.push(Band {
                label: "5 % band (shaded)".into(),
                color,
                points: mine.iter().map(|r| (r.period_s, r.tau_band_lo, r.tau_band_hi)).collect(),
            });
            left.curves.push(Curve::new(
                label.clone(),
                color,
                2,
                mine.iter().map(|r| (r.period_s, r.tau_opt)).collect(),
            ));
            right.curves.push(Curve::new(
                label,
                color,
                2,
                mine.iter().map(|r| (r.period_s, r.tau_opt_over_tau_star)).collect(),
            ));
        }
        right.reference = Some((1.0, "τ_opt = τ* (no slip)".into()));
        panels.push(left);
        panels.push(right);
    }
    if panels.is_empty() {
        let mut p = Panel::new("no rows", Axis::log(PERIOD, t_range), Axis::log("τ_opt (−)", tau_range));
        p.message = Some("analysis/optimal_slip.parquet has no elasto_plastic rows".into());
        panels.push(p);
    }
    let labels: Vec<String> = gamma2.iter().map(|g| format!("γ² = {}", num(*g))).collect();
    let lw = panel::legend_width(
        labels.iter().map(String::as_str).chain(["5 % band (shaded)", "τ_opt = τ* (no slip)"]),
    );
    let height = panels.iter().map(panel::min_height).max().unwrap_or(0).max(330);
    let layout = Layout { width: 580 + lw, height, legend: LegendPlace::Right(lw), cols: 2 };
    let synthetic = records.iter().any(|r| an.record_synthetic(r));
    let title = format!("Optimum slip load of the elasto-plastic damper{}", synthetic_suffix(synthetic));
    let drawn = panel::draw_all(&panels, &layout, OPTIMAL_SLIP)?;
    let svg = panel::compose(&title, &setup_lines(setup), &drawn, &layout);
    let caption = format!(
        "The slip load ratio τ_opt of the smallest normalised peak (analysis/optimal_slip.parquet, model \
         elasto_plastic, method continuous: a search with the exact integrator over (0, τ*]) against the frame \
         period on log axes, one row per record ({}), one curve per γ² ({}); left: τ_opt with the contiguous τ \
         range whose normalised peak is within 5 % of the optimum shaded in the curve's colour (columns \
         tau_band_lo, tau_band_hi; a band reaching τ* means every larger τ is also within it); right: τ_opt/τ* \
         (column tau_opt_over_tau_star), dashed at 1 where the optimum is not to slip at all.{}",
        records.join(", "),
        list(gamma2),
        synthetic_caption(synthetic)
    );
    Figure { file: OPTIMAL_SLIP.into(), title, caption, svg, notes }.write(dir, setup)
}

/// Largest |ratio − 1| of the signed panel; rows beyond it are drawn on its edge.
const AGREEMENT_CLIP: f64 = 0.25;
/// Smallest |ratio − 1| of the log panel; smaller ones (exact agreement) on its bottom edge.
const AGREEMENT_FLOOR: f64 = 1e-6;

/// damper_assembly / elasto_plastic − 1 against Π_α on a log axis: every pair of
/// `model_agreement.parquet`, spectra and frequency_response as two series; left |ratio − 1|
/// on a log axis (every pair, guides at 1 % and 5 %), right the signed value within ±25 %
/// (guides at ±1 % and ±5 %).
pub fn model_agreement(an: &Analysis, setup: &str, dir: &Path) -> Result<Figure, ReportError> {
    let studies = [("spectra", RGBColor(31, 100, 180)), ("frequency_response", RGBColor(230, 120, 20))];
    let pi_range = log_span(an.agreement.iter().map(|r| r.pi_alpha), 1.3, (0.1, 1e4));
    let finite: Vec<f64> = an.agreement.iter().map(|r| r.ratio_minus_1).filter(|v| v.is_finite()).collect();
    let clipped = finite.iter().filter(|v| v.abs() > AGREEMENT_CLIP).count();
    let top = finite.iter().fold(0.0f64, |a, v| a.max(v.abs())).max(0.1) * 1.5;
    let bottom = finite.iter().map(|v| v.abs()).filter(|v| *v > 0.0).fold(f64::INFINITY, f64::min);
    let bottom = if bottom.is_finite() { (bottom / 1.5).max(AGREEMENT_FLOOR) } else { AGREEMENT_FLOOR };
    let x_label = "Π_α = α × velocity scale (−)";
    let grey = RGBColor(60, 60, 60);
    let mut panels = Vec::new();
    for signed in [false, true] {
        let mut p = if signed {
            Panel::new(
                format!("signed, within ±{:.0} %", 100.0 * AGREEMENT_CLIP),
                Axis::log(x_label, pi_range),
                Axis::linear("damper_assembly / elasto_plastic − 1 (−)", (-AGREEMENT_CLIP, AGREEMENT_CLIP)),
            )
        } else {
            Panel::new(
                "every pair, |ratio − 1| on a log axis",
                Axis::log(x_label, pi_range),
                Axis::log("|damper_assembly / elasto_plastic − 1| (−)", (bottom, top)),
            )
        };
        for (study, color) in studies {
            let pts: Vec<(f64, f64)> = an
                .agreement
                .iter()
                .filter(|r| r.study == study)
                .map(|r| (r.pi_alpha, if signed { r.ratio_minus_1 } else { r.ratio_minus_1.abs() }))
                .collect();
            let n = pts.len();
            if n > 0 {
                p.curves.push(Curve::points(format!("{study} ({n} pairs)"), color, Marker::Dot, 3, pts));
            }
        }
        for (at, label, dash) in [(0.01, "±1 %", "2 3"), (0.05, "±5 %", "8 4")] {
            p.guides.push(Guide::horizontal(at, label, grey, dash));
            if signed {
                p.guides.push(Guide::horizontal(-at, label, grey, dash));
            }
        }
        if p.curves.is_empty() {
            p.message = Some("analysis/model_agreement.parquet has no rows".into());
        }
        panels.push(p);
    }
    let lw = panel::legend_width(panels[0].curves.iter().map(|c| c.label.as_str()).chain(["±5 %"]));
    let layout = Layout { width: 560 + lw, height: 440, legend: LegendPlace::Right(lw), cols: 2 };
    let synthetic = an.synthetic();
    let title =
        format!("Damper assembly against the elasto-plastic model, by Π_α{}", synthetic_suffix(synthetic));
    let drawn = panel::draw_all(&panels, &layout, MODEL_AGREEMENT)?;
    let svg = panel::compose(&title, &setup_lines(setup), &drawn, &layout);
    let summary: Vec<String> = an
        .agreement_summary
        .iter()
        .map(|d| {
            format!(
                "{} Π_α {}–{}: {:.0} % within 1 %, {:.0} % within 5 % ({} pairs)",
                d.study,
                num(d.decade_lo),
                num(d.decade_hi),
                100.0 * d.within[0],
                100.0 * d.within[1],
                d.rows
            )
        })
        .collect();
    let caption = format!(
        "The damper assembly's peak (spectra) or steady amplitude (frequency response) over the elasto-plastic \
         model's, minus 1, for every case both ran (analysis/model_agreement.parquet, column \
         assembly_over_elasto_plastic_minus_1), against Π_α (column pi_alpha: α times the run's velocity scale) on \
         a log axis; one dot per pair (pairs on one pixel drawn once), spectra and frequency_response as two \
         series. Left: the magnitude of every pair on a log axis (below {AGREEMENT_FLOOR:e} on the bottom edge), \
         dashed at 1 % and 5 %; right: the signed value within ±{:.0} % ({clipped} pairs beyond it drawn on the \
         edge), dashed at ±1 % and ±5 %. By decade (model_agreement_summary.parquet): {}.{}",
        100.0 * AGREEMENT_CLIP,
        if summary.is_empty() { "no rows".to_string() } else { summary.join("; ") },
        synthetic_caption(synthetic)
    );
    Figure { file: MODEL_AGREEMENT.into(), title, caption, svg, notes: vec![] }.write(dir, setup)
}

/// The τ of the E_D/E_I figure when the caller has no preference: the median of the table's
/// τ grid (the upper one of the two middle values for an even count).
pub fn median_tau(sp: &Spectra) -> Option<f64> {
    let t = sorted(distinct(sp.rows.iter().map(|r| r.tau)));
    t.get(t.len() / 2).copied()
}

/// E_D/E_I (`dissipation_ratio`) against period, one panel per record, one curve per γ² of the
/// table, for elasto_plastic at τ = `tau` (the median grid τ when `None`).
pub fn dissipation_ratio(
    sp: &Spectra,
    tau: Option<f64>,
    setup: &str,
    dir: &Path,
) -> Result<Figure, ReportError> {
    let chosen = if tau.is_some() { "as configured" } else { "the median of the grid's τ" };
    let tau = tau.or_else(|| median_tau(sp)).unwrap_or(f64::NAN);
    let records = distinct(sp.rows.iter().map(|r| (r.record.clone(), r.synthetic)));
    let gammas = sorted(distinct(sp.rows.iter().map(|r| r.gamma2)));
    let rows: Vec<_> = sp.rows.iter().filter(|r| r.model == EP && same(r.tau, tau)).collect();
    let t_range = log_span(sp.rows.iter().map(|r| r.period_s), 1.0, (0.05, 5.0));
    let hi = rows.iter().map(|r| r.dissipation_ratio).filter(|v| v.is_finite()).fold(0.0f64, f64::max);
    let y_range = (0.0, (hi * 1.08).clamp(0.05, 1.0));
    let mut panels = Vec::new();
    let mut notes = Vec::new();
    for (record, synthetic) in &records {
        let mut p = Panel::new(
            record_label(record, *synthetic),
            Axis::log(PERIOD, t_range),
            Axis::linear("E_D / E_I (−)", y_range),
        );
        for (i, &g) in gammas.iter().enumerate() {
            let mut pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| &r.record == record && same(r.gamma2, g))
                .map(|r| (r.period_s, r.dissipation_ratio))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            if !pts.is_empty() {
                p.curves.push(Curve::new(
                    format!("γ² = {}", num(g)),
                    panel::sequential(i, gammas.len()),
                    2,
                    pts,
                ));
            }
        }
        if p.curves.is_empty() {
            let msg = format!("no elasto_plastic rows for τ = {}", num(tau));
            notes.push(format!("{DISSIPATION_RATIO}: {record}: {msg} in spectra/spectra.parquet"));
            p.message = Some(msg);
        }
        panels.push(p);
    }
    if panels.is_empty() {
        let mut p =
            Panel::new("no records", Axis::log(PERIOD, t_range), Axis::linear("E_D/E_I (−)", y_range));
        p.message = Some("spectra.parquet has no rows".into());
        panels.push(p);
    }
    let labels: Vec<String> = gammas.iter().map(|g| format!("γ² = {}", num(*g))).collect();
    let lw = panel::legend_width(labels.iter().map(String::as_str));
    let height = panels.iter().map(panel::min_height).max().unwrap_or(0).max(320);
    let layout = Layout { width: 520 + lw, height, legend: LegendPlace::Right(lw), cols: 2 };
    let synthetic = records.iter().any(|(_, s)| *s);
    let title = format!(
        "Energy dissipated by the slider over the input energy, elasto_plastic, τ = {}{}",
        num(tau),
        synthetic_suffix(synthetic)
    );
    let drawn = panel::draw_all(&panels, &layout, DISSIPATION_RATIO)?;
    let svg = panel::compose(&title, &setup_lines(setup), &drawn, &layout);
    let caption = format!(
        "The share of the ground motion's work on the frame that the slider dissipates, E_D/E_I \
         (spectra/spectra.parquet, column dissipation_ratio: dissipated_energy_j / input_energy_j at the run's end), \
         against the frame period on a log axis, for the elasto_plastic model at τ = {} ({chosen}, {}), one panel \
         per record ({}), one curve per γ² ({}).{}",
        num(tau),
        list(&sorted(distinct(sp.rows.iter().map(|r| r.tau)))),
        records.iter().map(|(r, _)| r.as_str()).collect::<Vec<_>>().join(", "),
        list(&gammas),
        synthetic_caption(synthetic)
    );
    Figure { file: DISSIPATION_RATIO.into(), title, caption, svg, notes }.write(dir, setup)
}
