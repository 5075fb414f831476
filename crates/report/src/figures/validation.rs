//! Figs 3 and 4: the validation case's time histories, hysteresis loops and force–velocity
//! plots, one row (Fig. 3) or column (Fig. 4) per model; and its energy account over time
//! ([`VALIDATION_ENERGY`]), one row per model.

use super::panel::{self, Axis, Curve, Layout, LegendPlace, Panel};
use super::{FIG03, FIG04, Figure, MAX_POINTS, VALIDATION_ENERGY, setup_lines};
use crate::ReportError;
use crate::data::{Validation, ValidationModel};
use plotters::style::RGBColor;
use std::path::Path;

const COMPARISON: RGBColor = RGBColor(165, 165, 165);

/// A column of a model's history.
type HistoryColumn = fn(&ValidationModel) -> &[f64];

fn model_title(m: &ValidationModel) -> String {
    format!("{} ({})", m.model, m.integrator)
}

/// Message for a model of the plan that has no summary row (it failed).
fn failed_models(v: &Validation) -> Vec<(String, String)> {
    v.failures
        .iter()
        .map(|f| (f.text("model").unwrap_or("?").to_string(), f.error.clone()))
        .filter(|(m, _)| !v.models.iter().any(|x| &x.model == m))
        .collect()
}

fn zip(a: &[f64], b: &[f64]) -> Vec<(f64, f64)> {
    a.iter().copied().zip(b.iter().copied()).collect()
}

/// Fig. 3: displacement (left) and velocity (right) against time, one row per model; from the
/// second row on, the first model's curve is repeated in grey for comparison.
pub fn validation_histories(v: &Validation, setup: &str, dir: &Path) -> Result<Figure, ReportError> {
    let all = |f: HistoryColumn| -> Vec<f64> { v.models.iter().flat_map(|m| f(m).iter().copied()).collect() };
    let t_range = panel::span(all(|m| &m.history.t_s), 0.0, (0.0, 1.0));
    let u_range = panel::span(all(|m| &m.history.disp_m), 0.06, (-1.0, 1.0));
    let v_range = panel::span(all(|m| &m.history.vel_mps), 0.06, (-1.0, 1.0));
    let first = v.models.first();
    let mut panels = Vec::new();
    let kinds: [(&str, HistoryColumn, (f64, f64)); 2] = [
        ("displacement u (m)", |m| &m.history.disp_m, u_range),
        ("velocity u̇ (m/s)", |m| &m.history.vel_mps, v_range),
    ];
    for m in &v.models {
        for (label, col, range) in kinds {
            let what = if label.starts_with("disp") { "displacement" } else { "velocity" };
            let mut p = Panel::new(
                format!("{}: {what}", model_title(m)),
                Axis::linear("time t (s)", t_range),
                Axis::linear(label, range),
            );
            if let Some(f) = first.filter(|f| f.model != m.model) {
                let pts = panel::thin_minmax(&zip(&f.history.t_s, col(f)), MAX_POINTS);
                p.curves.push(Curve::new(format!("{} (comparison)", f.model), COMPARISON, 1, pts));
            }
            let pts = panel::thin_minmax(&zip(&m.history.t_s, col(m)), MAX_POINTS);
            let label = format!("{}, {} samples", m.model, m.history.t_s.len());
            p.curves.push(Curve::new(label, panel::model_color(&m.model), 2, pts));
            panels.push(p);
        }
    }
    for (model, error) in failed_models(v) {
        for (label, _, range) in kinds {
            let mut p = Panel::new(
                format!("{model}: failed"),
                Axis::linear("time t (s)", t_range),
                Axis::linear(label, range),
            );
            p.message = Some(format!("no history: {error}"));
            panels.push(p);
        }
    }
    let layout = Layout { width: 600, height: 310, legend: LegendPlace::Bottom(50), cols: 2 };
    let title = "Fig. 3: Validation case, displacement and velocity time histories";
    let drawn = panel::draw_all(&panels, &layout, FIG03)?;
    let svg = panel::compose(title, &setup_lines(setup), &drawn, &layout);
    let models: Vec<String> = v.models.iter().map(model_title).collect();
    let caption = format!(
        "Displacement u and velocity u̇ of the frame under the harmonic validation load, one row per \
         model ({}), from validation/histories.parquet (thinned to at most {MAX_POINTS} points a curve, \
         keeping each interval's extremes). Grey: the first model repeated for comparison.",
        models.join(", ")
    );
    let notes =
        failed_models(v).into_iter().map(|(m, e)| format!("validation: model {m} failed: {e}")).collect();
    Figure { file: FIG03.into(), title: title.into(), caption, svg, notes }.write(dir, setup)
}

/// Fig. 4: damper force against displacement (top row) and against the slider's slip velocity
/// (bottom row: u̇_p for the staged models, where it is the paper's Coulomb-like curve; u̇
/// for friction_only and coulomb, where the two are one), one column per model.
pub fn hysteresis(v: &Validation, setup: &str, dir: &Path) -> Result<Figure, ReportError> {
    let all = |f: HistoryColumn| -> Vec<f64> { v.models.iter().flat_map(|m| f(m).iter().copied()).collect() };
    let u_range = panel::span(all(|m| &m.history.disp_m), 0.06, (-1.0, 1.0));
    let v_range = panel::span(all(|m| &m.history.slip_vel_mps), 0.06, (-1.0, 1.0));
    let f_range = panel::span(all(|m| &m.history.damper_force_n), 0.08, (-1.0, 1.0));
    let mut panels = Vec::new();
    let staged = |m: &ValidationModel| matches!(m.model.as_str(), "damper_assembly" | "elasto_plastic");
    let rows: [(&str, &str, HistoryColumn, (f64, f64)); 2] = [
        ("hysteresis", "displacement u (m)", |m| &m.history.disp_m, u_range),
        ("force vs velocity", "velocity u̇ (m/s)", |m| &m.history.slip_vel_mps, v_range),
    ];
    let failed = failed_models(v);
    for (row, (what, xlabel, col, xr)) in rows.into_iter().enumerate() {
        for m in &v.models {
            let (what, xlabel) = if row == 1 && staged(m) {
                ("force vs slip velocity", "slip velocity u̇_p (m/s)")
            } else {
                (what, xlabel)
            };
            let mut p = Panel::new(
                format!("{}: {what}", m.model),
                Axis::linear(xlabel, xr),
                Axis::linear("damper force (N)", f_range),
            );
            let pts = panel::thin_path(&zip(col(m), &m.history.damper_force_n), MAX_POINTS);
            let label = format!("{}, {} samples", model_title(m), m.history.t_s.len());
            p.curves.push(Curve::new(label, panel::model_color(&m.model), 2, pts));
            panels.push(p);
        }
        for (model, error) in &failed {
            let mut p = Panel::new(
                format!("{model}: failed"),
                Axis::linear(xlabel, xr),
                Axis::linear("damper force (N)", f_range),
            );
            p.message = Some(format!("no history: {error}"));
            panels.push(p);
        }
    }
    let cols = (v.models.len() + failed.len()).max(1);
    let layout = Layout { width: 400, height: 340, legend: LegendPlace::Bottom(50), cols };
    let title = "Fig. 4: Hysteresis loops (top) and friction force vs slip velocity (bottom)";
    let drawn = panel::draw_all(&panels, &layout, FIG04)?;
    let svg = panel::compose(title, &setup_lines(setup), &drawn, &layout);
    let models: Vec<&str> = v.models.iter().map(|m| m.model.as_str()).collect();
    let caption = format!(
        "Damper (friction) force against frame displacement u (hysteresis loops, top) and against the \
         slip velocity (bottom: the slider's u̇_p for damper_assembly and elasto_plastic, the paper's \
         Coulomb-like curve; u̇ itself for friction_only and coulomb), one column per model ({}), from \
         validation/histories.parquet (columns disp_m, slip_vel_mps, damper_force_n: the motion at every \
         output instant and on both sides of every event, so a jump of the force is drawn as a jump; \
         thinned to about {MAX_POINTS} points keeping every turning point).",
        models.join(", ")
    );
    let notes = failed.into_iter().map(|(m, e)| format!("validation: model {m} failed: {e}")).collect();
    Figure { file: FIG04.into(), title: title.into(), caption, svg, notes }.write(dir, setup)
}

/// The energy account of the validation case over time, one row per model: input work, stored
/// (kinetic + strain), viscous and damper dissipation (left), and the residual input − (stored +
/// viscous + damper) on its own scale (right), which shows how far each integrator is from
/// closing the balance.
pub fn energy_balance(v: &Validation, setup: &str, dir: &Path) -> Result<Figure, ReportError> {
    let all = |f: fn(&ValidationModel) -> &[f64]| -> Vec<f64> {
        v.models.iter().flat_map(|m| f(m).iter().copied()).collect()
    };
    let t_range = panel::span(all(|m| &m.energy.t_s), 0.0, (0.0, 1.0));
    let e_range = panel::span(all(|m| &m.energy.input_j), 0.06, (0.0, 1.0));
    let e_range = (e_range.0.min(0.0), e_range.1);
    let mut panels = Vec::new();
    for m in &v.models {
        let e = &m.energy;
        let stored: Vec<f64> = e.kinetic_j.iter().zip(&e.strain_j).map(|(k, s)| k + s).collect();
        let mut p = Panel::new(
            format!("{}: energy", model_title(m)),
            Axis::linear("time t (s)", t_range),
            Axis::linear("energy (J)", e_range),
        );
        for (label, color, values) in [
            ("input ∫f u̇ dt", RGBColor(0, 0, 0), &e.input_j),
            ("kinetic + strain", RGBColor(31, 119, 180), &stored),
            ("viscous ∫c u̇² dt", RGBColor(44, 160, 44), &e.viscous_j),
            ("damper", RGBColor(214, 39, 40), &e.damper_j),
        ] {
            let pts = panel::thin_minmax(&zip(&e.t_s, values), MAX_POINTS);
            p.curves.push(Curve::new(label, color, 2, pts));
        }
        panels.push(p);
        let r_range = panel::span(e.residual_j.clone(), 0.1, (-1e-12, 1e-12));
        let worst = e.residual_j.iter().fold(0.0f64, |a, r| a.max(r.abs()));
        let last_input = e.input_j.last().copied().unwrap_or(0.0);
        let mut p = Panel::new(
            format!(
                "{}: residual (largest |r| {worst:.1e} J, {:.1e} of the input)",
                m.model,
                worst / last_input.abs().max(f64::MIN_POSITIVE)
            ),
            Axis::linear("time t (s)", t_range),
            Axis::linear("residual (J)", r_range),
        );
        let pts = panel::thin_minmax(&zip(&e.t_s, &e.residual_j), MAX_POINTS);
        p.curves.push(Curve::new("input − (stored + viscous + damper)", RGBColor(110, 110, 110), 2, pts));
        panels.push(p);
    }
    for (model, error) in failed_models(v) {
        let mut p = Panel::new(
            format!("{model}: failed"),
            Axis::linear("time t (s)", t_range),
            Axis::linear("energy (J)", e_range),
        );
        p.message = Some(format!("no energy history: {error}"));
        panels.push(p);
    }
    let layout = Layout { width: 600, height: 310, legend: LegendPlace::Bottom(50), cols: 2 };
    let title = "Validation case: energy balance over time";
    let drawn = panel::draw_all(&panels, &layout, VALIDATION_ENERGY)?;
    let svg = panel::compose(title, &setup_lines(setup), &drawn, &layout);
    let models: Vec<String> = v.models.iter().map(model_title).collect();
    let caption = format!(
        "The energy account of the validation case over time, one row per model ({}), from \
         validation/energy.parquet: input work ∫f u̇ dt, energy stored in the frame and the damper's \
         spring (kinetic + strain), viscous dissipation ∫c u̇² dt and the slider's dissipation (left); \
         the residual input − (stored + viscous + damper) on its own scale (right): round-off for the \
         exact integrators, the quadrature and integration error for the others. Values at the \
         integrator's step ends, the first at or after each output instant.",
        models.join(", ")
    );
    let notes =
        failed_models(v).into_iter().map(|(m, e)| format!("validation: model {m} failed: {e}")).collect();
    Figure { file: VALIDATION_ENERGY.into(), title: title.into(), caption, svg, notes }.write(dir, setup)
}
