//! Fig. 1's idea: the regularised friction law (2/π)·atan(α v) beside the Coulomb law sgn(v)
//! it stands for, for several α. A pure function of v: no table.

use super::panel::{Axis, Curve, Layout, LegendPlace, Panel, sequential};
use super::{FIG01, Figure, num, setup_lines};
use crate::ReportError;
use plotters::style::RGBColor;
use std::f64::consts::PI;
use std::path::Path;

/// Half-width of the velocity range drawn, m/s.
const V_MAX: f64 = 0.05;
/// Points per curve (odd: v = 0 is one of them).
const POINTS: usize = 801;

/// Fig. 1: f/f_s = (2/π)·atan(α v) against the relative velocity v ∈ ±0.05 m/s, one curve per
/// α of `alphas` (s/m), and sgn(v) in black; `study_alpha` (the study's α) is named in the
/// legend and caption.
pub fn friction_law(
    alphas: &[f64],
    study_alpha: f64,
    setup: &str,
    dir: &Path,
) -> Result<Figure, ReportError> {
    let v: Vec<f64> = (0..POINTS).map(|i| -V_MAX + 2.0 * V_MAX * i as f64 / (POINTS - 1) as f64).collect();
    let mut p = Panel::new(
        "friction force over slip force, regularised and Coulomb",
        Axis::linear("relative velocity v (m/s)", (-V_MAX, V_MAX)),
        Axis::linear("f / f_s (−)", (-1.12, 1.12)),
    );
    let sgn = vec![(-V_MAX, -1.0), (0.0, -1.0), (0.0, 1.0), (V_MAX, 1.0)];
    p.curves.push(Curve::new("sgn(v): Coulomb (α → ∞)", RGBColor(0, 0, 0), 1, sgn));
    let mut alphas: Vec<f64> = alphas.to_vec();
    alphas.sort_by(f64::total_cmp);
    alphas.dedup();
    for (i, &a) in alphas.iter().enumerate() {
        let pts = v.iter().map(|&x| (x, 2.0 / PI * (a * x).atan())).collect();
        let mark = if crate::data::same(a, study_alpha) { " (this study)" } else { "" };
        let label = format!("(2/π) atan(α v), α = {} s/m{mark}", num(a));
        p.curves.push(Curve::new(label, sequential(i, alphas.len().max(2)), 2, pts));
    }
    let lw = super::panel::legend_width(p.curves.iter().map(|c| c.label.as_str()));
    let layout = Layout { width: 620 + lw, height: 420, legend: LegendPlace::Right(lw), cols: 1 };
    let title = "Fig. 1: Modelling of friction: the regularised law and the Coulomb law";
    let drawn = super::panel::draw_all(&[p], &layout, FIG01)?;
    let svg = super::panel::compose(title, &setup_lines(setup), &drawn, &layout);
    let at_edge: Vec<String> =
        alphas.iter().map(|&a| format!("{:.2} for α = {}", 2.0 / PI * (a * V_MAX).atan(), num(a))).collect();
    let caption = format!(
        "The friction force of the regularised slider, f = f_s (2/π) atan(α v), over f_s, against the \
         relative velocity v of the sliding surfaces, for α = {} s/m (the study's α = {} s/m), beside \
         the Coulomb law f = f_s sgn(v) it approximates (the paper's Fig. 1). Computed from the formula, \
         not a table. At v = {V_MAX} m/s the regularised force reaches {} of f_s: the law is \
         Coulomb-like only where α v ≫ 1 (see Π_α in results/README.md).",
        alphas.iter().map(|a| num(*a)).collect::<Vec<_>>().join(", "),
        num(study_alpha),
        at_edge.join(", ")
    );
    Figure { file: FIG01.into(), title: title.into(), caption, svg, notes: vec![] }.write(dir, setup)
}
