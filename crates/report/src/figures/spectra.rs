//! Figs 8–11: normalised displacement spectra for one γ², one row per record, one column per
//! model, one curve per τ.

use super::panel::{self, Axis, Curve, Layout, LegendPlace, Panel};
use super::{Figure, failure_matches, marker_note, num, setup_lines, spectra_file_name};
use crate::ReportError;
use crate::data::{Spectra, SpectraRow, distinct, same};
use std::path::Path;

const X_LABEL: &str = "period T (s)";
const Y_LABEL: &str = "normalised peak |u| (−)";

/// The `index`-th spectra figure (Fig. 8 + index) for γ² = `gamma2`: rows = records of the
/// table, columns = damper_assembly, elasto_plastic (then any other model of the table),
/// curves = τ. Synthetic records are labelled as such in the panel titles and the figure title.
pub fn spectra(
    sp: &Spectra,
    index: usize,
    gamma2: f64,
    setup: &str,
    dir: &Path,
) -> Result<Figure, ReportError> {
    let file = spectra_file_name(index, gamma2);
    let records = distinct(sp.rows.iter().map(|r| (r.record.clone(), r.synthetic)));
    let models = model_columns(sp);
    let rows: Vec<&SpectraRow> = sp.rows.iter().filter(|r| same(r.gamma2, gamma2)).collect();
    let taus = {
        let mut t = distinct(rows.iter().map(|r| r.tau));
        t.sort_by(f64::total_cmp);
        t
    };
    let t_range = panel::span(sp.rows.iter().map(|r| r.period_s), 0.0, (0.05, 5.0));
    let t_range = if t_range.0 > 0.0 && t_range.1 > t_range.0 { t_range } else { (0.05, 5.0) };
    let mut panels = Vec::new();
    let mut notes = Vec::new();
    for (record, synthetic) in &records {
        for m in &models {
            let mut p = Panel::new(
                format!("{}{record}: {m}", if *synthetic { "SYNTHETIC " } else { "" }),
                Axis::log(X_LABEL, t_range),
                Axis::linear(Y_LABEL, (0.0, 1.0)),
            );
            for (i, &t) in taus.iter().enumerate() {
                let c = tau_curve(sp, &rows, (record, m, gamma2, t), panel::sequential(i, taus.len()));
                if !c.points.is_empty() || !c.failed_x.is_empty() {
                    p.curves.push(c);
                }
            }
            if p.curves.is_empty() {
                let msg = format!("no rows for {m}, γ² = {}", num(gamma2));
                notes.push(format!("{file}: {record}: {msg} in spectra/spectra.parquet"));
                p.message = Some(msg);
            }
            p.reference = Some((1.0, REFERENCE_LABEL.into()));
            panels.push(p);
        }
    }
    if records.is_empty() {
        let mut p = Panel::new("no records", Axis::log(X_LABEL, t_range), Axis::linear(Y_LABEL, (0.0, 1.0)));
        p.message = Some("spectra.parquet has no rows".into());
        panels.push(p);
    }
    let cols = models.len();
    share_y_range_per_row(&mut panels, cols);
    let tau_labels: Vec<String> = taus.iter().map(|t| format!("τ = {}", num(*t))).collect();
    let lw = panel::legend_width(
        tau_labels.iter().map(String::as_str).chain([panel::FAILED_LABEL, REFERENCE_LABEL]),
    );
    let height = panels.iter().map(panel::min_height).max().unwrap_or(0).max(300);
    let layout = Layout { width: 500 + lw, height, legend: LegendPlace::Right(lw), cols };
    let synthetic = records.iter().any(|(_, s)| *s);
    let title = format!(
        "Fig. {}: Normalised displacement spectra for γ² = {}{}",
        8 + index,
        num(gamma2),
        if synthetic { " (SYNTHETIC records)" } else { "" }
    );
    let drawn = panel::draw_all(&panels, &layout, &file)?;
    let svg = panel::compose(&title, &setup_lines(setup), &drawn, &layout);
    let failed = drawn.iter().map(|d| d.failed).sum();
    let caption = format!(
        "Peak |u| of the frame with damper normalised by the bare frame's (spectra/spectra.parquet, \
         column normalized) against the frame period on a log axis, for γ² = {}: one row per record \
         ({}), {} (left) and {} (right), one curve per τ ({}). One y range per row. Dashed: normalised = 1.{}{}",
        num(gamma2),
        records.iter().map(|(r, _)| r.as_str()).collect::<Vec<_>>().join(", "),
        models[0],
        models[1],
        taus.iter().map(|t| num(*t)).collect::<Vec<_>>().join(", "),
        marker_note(0, failed),
        if synthetic { " Computed from SYNTHETIC records, not the paper's." } else { "" }
    );
    Figure { file, title, caption, svg, notes }.write(dir, setup)
}

/// Legend label of the reference line.
const REFERENCE_LABEL: &str = "bare frame (= 1)";

/// The panel columns: damper_assembly, elasto_plastic, then any other model of the table.
fn model_columns(sp: &Spectra) -> Vec<String> {
    let mut models = vec!["damper_assembly".to_string(), "elasto_plastic".to_string()];
    let extra: Vec<String> = distinct(sp.rows.iter().map(|r| r.model.clone()))
        .into_iter()
        .filter(|m| !models.contains(m))
        .collect();
    models.extend(extra);
    models
}

/// The curve of one τ in the panel of one record and model: its rows in period order, and the
/// periods of its failed cases.
fn tau_curve(
    sp: &Spectra,
    rows: &[&SpectraRow],
    (record, model, gamma2, tau): (&str, &str, f64, f64),
    color: plotters::style::RGBColor,
) -> Curve {
    let mut pts: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.record == record && r.model == model && same(r.tau, tau))
        .map(|r| (r.period_s, r.normalized))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut c = Curve::new(format!("τ = {}", num(tau)), color, 2, pts);
    c.failed_x = sp
        .failures
        .iter()
        .filter(|f| failure_matches(f, model, &[("gamma2", gamma2), ("tau", tau)], &[("record", record)]))
        .filter_map(|f| f.number("period"))
        .collect();
    c
}

/// One y range per row of panels (a record): the models compare directly.
fn share_y_range_per_row(panels: &mut [Panel], cols: usize) {
    for row in panels.chunks_mut(cols) {
        let hi = row.iter().flat_map(|p| &p.curves).flat_map(|c| &c.points).map(|p| p.1).fold(1.0, f64::max);
        for p in row {
            p.y.range = (0.0, hi * 1.06);
        }
    }
}
