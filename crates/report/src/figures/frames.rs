//! The shear buildings' figures (stage `frames`): peak drift and floor acceleration over the
//! height, bare against damped at each τ of the grid ([`FRAME_PROFILES`]); and the roof
//! displacement and base shear over the bare frame's against τ, one curve per slip
//! distribution, with each record's optimum slip load marked ([`FRAME_SLIP_LOAD`]). Values are
//! means over the records (each record's peak, then the mean), of one model and γ².

use super::panel::{self, Axis, Curve, Layout, LegendPlace, Marker, Panel};
use super::{FRAME_PROFILES, FRAME_SLIP_LOAD, Figure, list, log_span, num, setup_lines};
use super::{synthetic_caption, synthetic_suffix};
use crate::ReportError;
use crate::data::{FrameResponseRow, Frames, distinct, same};
use plotters::style::RGBColor;
use std::path::Path;

const BARE: RGBColor = RGBColor(0, 0, 0);
const EP: &str = "elasto_plastic";

/// The colour of a slip distribution.
fn distribution_color(d: &str) -> RGBColor {
    match d {
        "weight_above" => RGBColor(31, 100, 180),
        "uniform" => RGBColor(230, 120, 20),
        _ => RGBColor(90, 90, 90),
    }
}

/// The slice drawn: elasto_plastic if present (the optimum's model), else the first model; the
/// first γ².
fn slice(fr: &Frames) -> (String, f64) {
    let models = distinct(fr.response.iter().map(|r| r.model.clone()));
    let model = if models.iter().any(|m| m == EP) {
        EP.to_string()
    } else {
        models.first().cloned().unwrap_or_default()
    };
    let gamma2 = fr.response.iter().find(|r| r.model == model).map_or(1.0, |r| r.gamma2);
    (model, gamma2)
}

/// The mean over records of `value` per storey of the rows `keep` selects: (storey, mean), in
/// storey order, and the number of records averaged.
fn profile(
    rows: &[&FrameResponseRow],
    storeys: usize,
    value: fn(&FrameResponseRow) -> f64,
) -> (Vec<(f64, f64)>, usize) {
    let mut sums = vec![(0.0, 0usize); storeys];
    for r in rows {
        if let Some(s) = sums.get_mut((r.storey - 1) as usize) {
            s.0 += value(r);
            s.1 += 1;
        }
    }
    let records = sums.iter().map(|s| s.1).min().unwrap_or(0);
    let pts = sums
        .iter()
        .enumerate()
        .filter(|(_, s)| s.1 > 0)
        .map(|(i, s)| (s.0 / s.1 as f64, (i + 1) as f64))
        .collect();
    (pts, records)
}

/// Peak drift (left) and peak absolute floor acceleration (right) over the height, one row per
/// building and slip distribution: the bare frame in black, the damped building at each τ.
pub fn frame_profiles(fr: &Frames, setup: &str, dir: &Path) -> Result<Figure, ReportError> {
    let (model, gamma2) = slice(fr);
    let rows: Vec<&FrameResponseRow> =
        fr.response.iter().filter(|r| r.model == model && same(r.gamma2, gamma2)).collect();
    let buildings = distinct(rows.iter().map(|r| r.building.clone()));
    let distributions = distinct(rows.iter().map(|r| r.slip_distribution.clone()));
    let mut taus = distinct(rows.iter().map(|r| r.tau));
    taus.sort_by(f64::total_cmp);
    let records = distinct(rows.iter().map(|r| r.record.clone()));
    let mut panels = Vec::new();
    let mut notes = Vec::new();
    type Pick = fn(&FrameResponseRow) -> f64;
    let kinds: [(&str, &str, Pick, Pick); 2] = [
        ("peak storey drift", "peak drift (m)", |r| r.bare_peak_drift_m, |r| r.peak_drift_m),
        (
            "peak floor acceleration",
            "peak absolute acceleration (m/s²)",
            |r| r.bare_peak_floor_accel_mps2,
            |r| r.peak_floor_accel_mps2,
        ),
    ];
    for b in &buildings {
        let n = fr
            .storeys(b)
            .max(rows.iter().filter(|r| &r.building == b).map(|r| r.storey as usize).max().unwrap_or(1));
        for d in &distributions {
            let mine: Vec<&FrameResponseRow> =
                rows.iter().copied().filter(|r| &r.building == b && &r.slip_distribution == d).collect();
            for (what, xlabel, bare, damped) in kinds {
                let first_tau: Vec<&FrameResponseRow> =
                    mine.iter().copied().filter(|r| same(r.tau, taus[0])).collect();
                let (bare_pts, _) = profile(&first_tau, n, bare);
                let mut curves = vec![Curve::new("bare frame", BARE, 3, bare_pts)];
                for (i, &tau) in taus.iter().enumerate() {
                    let at: Vec<&FrameResponseRow> =
                        mine.iter().copied().filter(|r| same(r.tau, tau)).collect();
                    let (pts, k) = profile(&at, n, damped);
                    if k < records.len() {
                        notes.push(format!(
                            "{FRAME_PROFILES}: {b}, {d}, τ = {}: mean over {k} of {} records (the others failed)",
                            num(tau),
                            records.len()
                        ));
                    }
                    curves.push(Curve::new(
                        format!("τ = {}", num(tau)),
                        panel::sequential(i, taus.len()),
                        2,
                        pts,
                    ));
                }
                let hi = curves.iter().flat_map(|c| c.points.iter().map(|p| p.0)).fold(0.0, f64::max);
                let ylabel = if what.contains("drift") { "storey" } else { "floor" };
                let mut p = Panel::new(
                    format!("{b}, {d}: {what}"),
                    Axis::linear(xlabel, (0.0, if hi > 0.0 { hi * 1.08 } else { 1.0 })),
                    Axis::whole(ylabel, (0.5, n as f64 + 0.5)),
                );
                p.curves = curves;
                panels.push(p);
            }
        }
    }
    if panels.is_empty() {
        let mut p = Panel::new(
            "no rows",
            Axis::linear("peak drift (m)", (0.0, 1.0)),
            Axis::whole("storey", (0.5, 1.5)),
        );
        p.message = Some("frames/response.parquet has no rows".into());
        panels.push(p);
    }
    let labels: Vec<String> = std::iter::once("bare frame".to_string())
        .chain(taus.iter().map(|t| format!("τ = {}", num(*t))))
        .collect();
    let lw = panel::legend_width(labels.iter().map(String::as_str));
    let height = panels.iter().map(panel::min_height).max().unwrap_or(0).max(360);
    let layout = Layout { width: 520 + lw, height, legend: LegendPlace::Right(lw), cols: 2 };
    let synthetic = fr.synthetic();
    let title = format!("Shear buildings: peak response over the height{}", synthetic_suffix(synthetic));
    let drawn = panel::draw_all(&panels, &layout, FRAME_PROFILES)?;
    let svg = panel::compose(&title, &setup_lines(setup), &drawn, &layout);
    let caption = format!(
        "Peak storey drift (left, at the storey's height) and peak absolute floor acceleration (right, at the \
         floor above the storey) of the shear buildings (frames/response.parquet), each the mean over the records \
         ({}) of each record's peak; one row per building ({}) and slip distribution ({}); black: the bare frame \
         (no dampers), coloured: {model} dampers with γ² = {} at τ = {} (slip force per unit weight, spread as \
         the distribution says).{}",
        records.join(", "),
        buildings.join(", "),
        distributions.join(", "),
        num(gamma2),
        list(&taus),
        synthetic_caption(synthetic)
    );
    Figure { file: FRAME_PROFILES.into(), title, caption, svg, notes }.write(dir, setup)
}

/// The mean over records of `value` at each τ of the rows (one row per case: storey 1), in τ
/// order.
fn mean_over_tau(rows: &[&FrameResponseRow], value: fn(&FrameResponseRow) -> f64) -> Vec<(f64, f64)> {
    let mut taus = distinct(rows.iter().map(|r| r.tau));
    taus.sort_by(f64::total_cmp);
    taus.iter()
        .map(|&t| {
            let v: Vec<f64> = rows.iter().filter(|r| same(r.tau, t)).map(|r| value(r)).collect();
            (t, v.iter().sum::<f64>() / v.len() as f64)
        })
        .collect()
}

/// Roof displacement (left) and base shear (right) over the bare frame's against τ, one row
/// per building, one curve per slip distribution (the mean over records at each grid τ), and
/// each record's optimum (`optimum.parquet`: the searched τ of the smallest roof displacement)
/// as a square in the distribution's colour.
pub fn frame_slip_load(fr: &Frames, setup: &str, dir: &Path) -> Result<Figure, ReportError> {
    let (model, gamma2) = slice(fr);
    let rows: Vec<&FrameResponseRow> =
        fr.response.iter().filter(|r| r.model == model && same(r.gamma2, gamma2) && r.storey == 1).collect();
    let optima: Vec<_> = fr.optimum.iter().filter(|o| same(o.gamma2, gamma2)).collect();
    let buildings =
        distinct(rows.iter().map(|r| r.building.clone()).chain(optima.iter().map(|o| o.building.clone())));
    let distributions = distinct(
        rows.iter()
            .map(|r| r.slip_distribution.clone())
            .chain(optima.iter().map(|o| o.slip_distribution.clone())),
    );
    let records =
        distinct(rows.iter().map(|r| r.record.clone()).chain(optima.iter().map(|o| o.record.clone())));
    let tau_range =
        log_span(rows.iter().map(|r| r.tau).chain(optima.iter().map(|o| o.tau_opt)), 1.3, (1e-3, 1.0));
    let ratios = rows
        .iter()
        .flat_map(|r| [r.roof_disp_ratio, r.base_shear_ratio])
        .chain(optima.iter().flat_map(|o| [o.roof_disp_ratio_at_opt, o.base_shear_ratio_at_opt]));
    let hi = ratios.fold(1.0, f64::max);
    let y_range = (0.0, hi * 1.08);
    let mut panels = Vec::new();
    type Pick = fn(&FrameResponseRow) -> f64;
    type PickOpt = fn(&crate::data::FrameOptimumRow) -> f64;
    let kinds: [(&str, &str, Pick, PickOpt); 2] = [
        (
            "roof displacement",
            "peak roof displacement / bare (−)",
            |r| r.roof_disp_ratio,
            |o| o.roof_disp_ratio_at_opt,
        ),
        ("base shear", "peak base shear / bare (−)", |r| r.base_shear_ratio, |o| o.base_shear_ratio_at_opt),
    ];
    for b in &buildings {
        for (what, ylabel, value, at_opt) in kinds {
            let mut p = Panel::new(
                format!("{b}: {what}"),
                Axis::log("slip load τ (−)", tau_range),
                Axis::linear(ylabel, y_range),
            );
            for d in &distributions {
                let color = distribution_color(d);
                let mine: Vec<&FrameResponseRow> =
                    rows.iter().copied().filter(|r| &r.building == b && &r.slip_distribution == d).collect();
                if !mine.is_empty() {
                    p.curves.push(Curve::new(
                        format!("{d}, mean of records"),
                        color,
                        2,
                        mean_over_tau(&mine, value),
                    ));
                }
                let opt: Vec<(f64, f64)> = optima
                    .iter()
                    .filter(|o| &o.building == b && &o.slip_distribution == d)
                    .map(|o| (o.tau_opt, at_opt(o)))
                    .collect();
                if !opt.is_empty() {
                    p.curves.push(Curve::points(
                        format!("{d}, each record's optimum"),
                        color,
                        Marker::Square,
                        7,
                        opt,
                    ));
                }
            }
            p.reference = Some((1.0, "bare frame".into()));
            panels.push(p);
        }
    }
    if panels.is_empty() {
        let mut p = Panel::new(
            "no rows",
            Axis::log("slip load τ (−)", tau_range),
            Axis::linear("ratio (−)", y_range),
        );
        p.message = Some("frames/response.parquet and optimum.parquet have no rows".into());
        panels.push(p);
    }
    let labels: Vec<String> = distributions
        .iter()
        .flat_map(|d| [format!("{d}, mean of records"), format!("{d}, each record's optimum")])
        .chain(["bare frame".to_string()])
        .collect();
    let lw = panel::legend_width(labels.iter().map(String::as_str));
    let height = panels.iter().map(panel::min_height).max().unwrap_or(0).max(340);
    let layout = Layout { width: 520 + lw, height, legend: LegendPlace::Right(lw), cols: 2 };
    let synthetic = fr.synthetic();
    let title = format!("Shear buildings: response against the slip load{}", synthetic_suffix(synthetic));
    let drawn = panel::draw_all(&panels, &layout, FRAME_SLIP_LOAD)?;
    let svg = panel::compose(&title, &setup_lines(setup), &drawn, &layout);
    let caption = format!(
        "Peak roof displacement (left) and peak base shear (right) of the shear buildings with {model} dampers \
         (γ² = {}) over the bare frame's, against the slip load τ on a log axis; one row per building ({}); lines: \
         the mean over the records ({}) of each record's ratio at the grid τ (frames/response.parquet), one per slip \
         distribution; squares: each record's optimum slip load of elasto_plastic dampers (frames/optimum.parquet: the τ of the smallest roof \
         displacement, searched continuously with the exact integrator over [τ*/1000, τ*]) and the ratio there. \
         Dashed at 1: the bare frame.{}",
        num(gamma2),
        buildings.join(", "),
        records.join(", "),
        synthetic_caption(synthetic)
    );
    Figure { file: FRAME_SLIP_LOAD.into(), title, caption, svg, notes: vec![] }.write(dir, setup)
}
