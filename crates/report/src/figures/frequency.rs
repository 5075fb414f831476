//! Figs 5 and 6: normalised steady-state amplitude against β = λ/ω.

use super::panel::{self, Axis, Curve, Guide, Layout, LegendPlace, Panel};
use super::{FIG05, FIG06, Figure, failure_matches, marker_note, num, setup_lines};
use crate::ReportError;
use crate::data::{BoundaryRow, FrequencyResponse, FrequencyRow, distinct, has_staging, same};
use plotters::style::RGBColor;
use std::path::Path;

/// Legend labels of the β guides.
const BETA_ONE: &str = "β = 1";
const BETA_ROOT: &str = "β = √(1+γ²)";
const BETA_RULE: &str = "β = 1 + 2γ² (paper's rule)";
const BETA_EXACT: &str = "exact no-slip β";
const BETA_EXACT_PER_TAU: &str = "exact no-slip β (τ's colour)";

/// The β guides of a panel for γ² = `gamma2`: β = 1, √(1+γ²), the paper's 1 + 2γ², and, for
/// each (τ, colour) of `taus`, the exact no-slip boundary of `boundary` (when there is one).
/// Returns the guides and, per τ, the exact boundary drawn (for the caption).
fn beta_guides(
    boundary: &[BoundaryRow],
    gamma2: f64,
    taus: &[(f64, RGBColor)],
    per_tau_colour: bool,
) -> (Vec<Guide>, Vec<(f64, Option<f64>)>) {
    let grey = RGBColor(120, 120, 120);
    let mut g = vec![
        Guide::vertical(1.0, BETA_ONE, grey, ""),
        Guide::vertical((1.0 + gamma2).sqrt(), BETA_ROOT, RGBColor(0, 0, 0), "3 3"),
        Guide::vertical(1.0 + 2.0 * gamma2, BETA_RULE, RGBColor(190, 0, 0), "9 4"),
    ];
    g[0].width = 1.0;
    let mut exact = Vec::new();
    for &(tau, color) in taus {
        let b = boundary
            .iter()
            .find(|b| same(b.gamma2, gamma2) && same(b.tau, tau))
            .and_then(|b| b.beta_no_slip_exact);
        exact.push((tau, b));
        if let Some(b) = b {
            let (label, color) = if per_tau_colour {
                (BETA_EXACT_PER_TAU, color)
            } else {
                (BETA_EXACT, RGBColor(40, 150, 50))
            };
            let mut line = Guide::vertical(b, label, color, "2 3");
            line.width = 2.0;
            g.push(line);
        }
    }
    (g, exact)
}

/// `τ 0.02: 3.1, τ 0.04: none`: the exact boundaries drawn, for a caption.
fn exact_note(exact: &[(f64, Option<f64>)]) -> String {
    exact
        .iter()
        .map(|(t, b)| {
            format!(
                "τ = {}: {}",
                num(*t),
                b.map_or("none (it never slips)".to_string(), |b| format!("{b:.3}"))
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

const GUIDE_CAPTION: &str = "Vertical lines: β = 1 (grey), √(1+γ²) (black, dashed; the frame stiffened by the \
    brace resonates there while the damper sticks), the paper's rule 1 + 2γ² above which τ ceases to have any \
    effect (red, dashed), and the exact β above which the elasto-plastic steady state never slips \
    (analysis/no_slip_boundary.parquet, column beta_no_slip_exact; dotted)";

const Y_LABEL: &str = "normalised amplitude (−)";
const X_LABEL: &str = "frequency ratio β = λ/ω (−)";

/// The curve of one (model, γ², τ): points in β order, unconverged rows, failed βs.
fn curve(
    fr: &FrequencyResponse,
    model: &str,
    gamma2: f64,
    tau: f64,
    label: String,
    color: plotters::style::RGBColor,
    width: u32,
) -> Curve {
    let mut rows: Vec<&FrequencyRow> =
        fr.rows.iter().filter(|r| r.model == model && same(r.gamma2, gamma2) && same(r.tau, tau)).collect();
    rows.sort_by(|a, b| a.beta.total_cmp(&b.beta));
    let mut c = Curve::new(label, color, width, rows.iter().map(|r| (r.beta, r.normalized)).collect());
    c.unconverged = rows.iter().filter(|r| !r.converged).map(|r| (r.beta, r.normalized)).collect();
    c.failed_x = fr
        .failures
        .iter()
        .filter(|f| failure_matches(f, model, &[("gamma2", gamma2), ("tau", tau)], &[]))
        .filter_map(|f| f.number("beta"))
        .collect();
    c
}

fn ranges(fr: &FrequencyResponse, panels: &[Panel]) -> ((f64, f64), (f64, f64)) {
    let b = panel::span(
        fr.rows.iter().map(|r| r.beta).chain(fr.failures.iter().filter_map(|f| f.number("beta"))),
        0.0,
        (0.05, 10.0),
    );
    let b = if b.0 > 0.0 && b.1 > b.0 { b } else { (b.1.max(1e-3) / 2.0, b.1.max(1e-3) * 2.0) };
    let hi = panels.iter().flat_map(|p| &p.curves).flat_map(|c| &c.points).map(|p| p.1).fold(1.0, f64::max);
    (b, (0.0, hi * 1.06))
}

fn models_in(fr: &FrequencyResponse) -> Vec<String> {
    distinct(fr.rows.iter().map(|r| r.model.clone()))
}

fn empty_message(fr: &FrequencyResponse, model: &str, gamma2: f64) -> Option<String> {
    let has = fr.rows.iter().any(|r| r.model == model && (!has_staging(model) || same(r.gamma2, gamma2)));
    (!has).then(|| format!("no rows for {model}, γ² = {}", num(gamma2)))
}

/// `(table γ²: 0.25, 0.5; τ: 0.02, 0.1)`
fn grid_note(fr: &FrequencyResponse) -> String {
    let list = |v: Vec<f64>| {
        let mut v = v;
        v.sort_by(f64::total_cmp);
        v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ")
    };
    format!(
        " (table γ²: {}; τ: {})",
        list(distinct(fr.rows.iter().map(|r| r.gamma2))),
        list(distinct(fr.rows.iter().map(|r| r.tau)))
    )
}

/// Fig. 5: for γ² = `gamma2`, one panel per staged model (damper_assembly left, elasto_plastic
/// right), one curve per τ of the table.
pub fn freq_response_tau(
    fr: &FrequencyResponse,
    boundary: &[BoundaryRow],
    gamma2: f64,
    setup: &str,
    dir: &Path,
) -> Result<Figure, ReportError> {
    let taus = {
        let mut t = distinct(fr.rows.iter().filter(|r| same(r.gamma2, gamma2)).map(|r| r.tau));
        t.sort_by(f64::total_cmp);
        t
    };
    let mut models = vec!["damper_assembly".to_string(), "elasto_plastic".to_string()];
    let extra: Vec<String> =
        models_in(fr).into_iter().filter(|m| has_staging(m) && !models.contains(m)).collect();
    models.extend(extra);
    let mut panels = Vec::new();
    let mut notes = Vec::new();
    let coloured: Vec<(f64, RGBColor)> =
        taus.iter().enumerate().map(|(i, &t)| (t, panel::sequential(i, taus.len()))).collect();
    let (guides, exact) = beta_guides(boundary, gamma2, &coloured, true);
    for m in &models {
        let mut p = Panel::new(
            format!("{m}, γ² = {}", num(gamma2)),
            Axis::log(X_LABEL, (1.0, 2.0)),
            Axis::linear(Y_LABEL, (0.0, 1.0)),
        );
        for (i, &t) in taus.iter().enumerate() {
            let c = curve(fr, m, gamma2, t, format!("τ = {}", num(t)), panel::sequential(i, taus.len()), 2);
            if !c.points.is_empty() || !c.failed_x.is_empty() {
                p.curves.push(c);
            }
        }
        p.reference = Some((1.0, "bare frame (= 1)".into()));
        p.guides = guides.clone();
        p.message = empty_message(fr, m, gamma2);
        if let Some(msg) = &p.message {
            notes.push(format!("Fig. 5: {msg}{} in frequency_response/response.parquet", grid_note(fr)));
        }
        panels.push(p);
    }
    let (xr, yr) = ranges(fr, &panels);
    for p in &mut panels {
        p.x.range = xr;
        p.y.range = yr;
    }
    let labels: Vec<&str> = panels.iter().flat_map(|p| p.curves.iter().map(|c| c.label.as_str())).collect();
    let lw = panel::legend_width(labels.into_iter().chain([
        panel::UNCONVERGED_LABEL,
        panel::FAILED_LABEL,
        "bare frame (= 1)",
        BETA_RULE,
    ]));
    let height = panels.iter().map(panel::min_height).max().unwrap_or(0).max(420);
    let layout = Layout { width: 560 + lw, height, legend: LegendPlace::Right(lw), cols: 2 };
    let title = format!("Fig. 5: Frequency response for γ² = {}, every τ", num(gamma2));
    let drawn = panel::draw_all(&panels, &layout, FIG05)?;
    let svg = panel::compose(&title, &setup_lines(setup), &drawn, &layout);
    let (unc, failed) = (drawn.iter().map(|d| d.unconverged).sum(), drawn.iter().map(|d| d.failed).sum());
    let caption = format!(
        "Steady-state displacement amplitude normalised by the bare frame's (column normalized of \
         frequency_response/response.parquet) against β = λ/ω on a log axis, for γ² = {} and every τ \
         of the table ({}); {} (left) and {} (right). Dashed: normalised = 1, the frame without damper. \
         {GUIDE_CAPTION}, in the τ's colour: {}.{}",
        num(gamma2),
        taus.iter().map(|t| num(*t)).collect::<Vec<_>>().join(", "),
        models[0],
        models[1],
        exact_note(&exact),
        marker_note(unc, failed)
    );
    Figure { file: FIG05.into(), title, caption, svg, notes }.write(dir, setup)
}

/// Fig. 6: one panel per (γ², τ) of `gamma2` × `tau` (rows γ², columns τ), every model of the
/// table as a curve.
pub fn freq_response_models(
    fr: &FrequencyResponse,
    boundary: &[BoundaryRow],
    gamma2: &[f64],
    tau: &[f64],
    setup: &str,
    dir: &Path,
) -> Result<Figure, ReportError> {
    let models = models_in(fr);
    let mut panels = Vec::new();
    let mut notes = Vec::new();
    let mut exact_all = Vec::new();
    for &g in gamma2 {
        for &t in tau {
            let mut p = Panel::new(
                format!("γ² = {}, τ = {}", num(g), num(t)),
                Axis::log(X_LABEL, (1.0, 2.0)),
                Axis::linear(Y_LABEL, (0.0, 1.0)),
            );
            let mut missing = Vec::new();
            for m in &models {
                // the damper assembly drawn wide under the others: where the models agree, both show
                let width = if m == "damper_assembly" { 4 } else { 2 };
                let c = curve(fr, m, g, t, m.clone(), panel::model_color(m), width);
                if c.points.is_empty() && c.failed_x.is_empty() {
                    missing.push(m.as_str());
                } else {
                    p.curves.push(c);
                }
            }
            if !missing.is_empty() {
                let msg = format!("no rows for {}, γ² = {}, τ = {}", missing.join(", "), num(g), num(t));
                notes.push(format!("Fig. 6: {msg}{} in frequency_response/response.parquet", grid_note(fr)));
                if p.curves.is_empty() {
                    p.message = Some(format!("no rows for γ² = {}, τ = {}", num(g), num(t)));
                }
            }
            p.reference = Some((1.0, "bare frame (= 1)".into()));
            let (guides, exact) = beta_guides(boundary, g, &[(t, RGBColor(40, 150, 50))], false);
            p.guides = guides;
            exact_all.extend(exact.into_iter().map(|(t, b)| (g, t, b)));
            panels.push(p);
        }
    }
    let (xr, _) = ranges(fr, &panels);
    // one y range per row (γ²), so the τ columns compare directly
    let cols = tau.len().max(1);
    for row in panels.chunks_mut(cols) {
        let (_, yr) = ranges(fr, row);
        for p in row {
            p.x.range = xr;
            p.y.range = yr;
        }
    }
    let lw = panel::legend_width(models.iter().map(String::as_str).chain([
        panel::UNCONVERGED_LABEL,
        panel::FAILED_LABEL,
        "bare frame (= 1)",
        BETA_RULE,
    ]));
    let height = panels.iter().map(panel::min_height).max().unwrap_or(0).max(360);
    let layout = Layout { width: 520 + lw, height, legend: LegendPlace::Right(lw), cols };
    let title = "Fig. 6: Frequency response of the damper models for several γ² and τ".to_string();
    let drawn = panel::draw_all(&panels, &layout, FIG06)?;
    let svg = panel::compose(&title, &setup_lines(setup), &drawn, &layout);
    let (unc, failed) = (drawn.iter().map(|d| d.unconverged).sum(), drawn.iter().map(|d| d.failed).sum());
    let caption = format!(
        "Normalised steady-state amplitude (frequency_response/response.parquet, column normalized) \
         against β on a log axis for the models {} compared; rows γ² = {}, columns τ = {}. One y range \
         per row. damper_assembly is drawn wide underneath, so where elasto_plastic lies on it both are \
         visible. Dashed: normalised = 1. {GUIDE_CAPTION}, green: {}.{}",
        models.join(", "),
        gamma2.iter().map(|v| num(*v)).collect::<Vec<_>>().join(", "),
        tau.iter().map(|v| num(*v)).collect::<Vec<_>>().join(", "),
        exact_all
            .iter()
            .map(|(g, t, b)| format!(
                "γ² = {}, τ = {}: {}",
                num(*g),
                num(*t),
                b.map_or("none (it never slips)".to_string(), |b| format!("{b:.3}"))
            ))
            .collect::<Vec<_>>()
            .join("; "),
        marker_note(unc, failed)
    );
    Figure { file: FIG06.into(), title, caption, svg, notes }.write(dir, setup)
}
