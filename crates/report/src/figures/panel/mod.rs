//! One chart panel and the composition of panels into a figure: the layout.
//!
//! A panel is plotters' chart (frame, grid, tick labels, axis titles, curves and point markers;
//! [`chart`]) wrapped in `<g class="panel">` with what plotters cannot say semantically, written
//! by hand ([`svg`]): the legend (`<g class="legend">`, beside the chart, never over the
//! curves), the dashed reference line (`<line class="reference">`), the panel title and any
//! message. This module sizes panels and lays them out on a grid under the figure title.
//! Text sizes: plotters writes `font-size = size / 1.24`, so the sizes below (≥ 16) give
//! ≥ 12.9 px at the figure's natural size.

mod chart;
mod series;
mod svg;

pub(crate) use series::{model_color, sequential, span, thin_minmax, thin_path};
pub(crate) use svg::esc;

use plotters::style::RGBColor;
use std::fmt::Write as _;

/// Tick labels (plotters size; 12.9 px in the SVG).
const TICK_FONT: u32 = 16;
/// Axis titles.
const DESC_FONT: u32 = 18;
/// Panel titles, px (written by hand, wrapped to two lines).
const TITLE_PX: f64 = 15.0;
/// Legend text, px (written by hand, not scaled).
const LEGEND_PX: u32 = 13;
/// Legend line pitch, px.
const LEGEND_PITCH: i32 = 19;

/// An axis: title with unit, range, scale.
#[derive(Clone, Debug)]
pub(crate) struct Axis {
    pub label: String,
    pub range: (f64, f64),
    pub log: bool,
    /// Ticks at whole numbers only (storeys, floors).
    pub whole: bool,
}

impl Axis {
    pub fn linear(label: &str, range: (f64, f64)) -> Self {
        Self { label: label.into(), range, log: false, whole: false }
    }
    pub fn log(label: &str, range: (f64, f64)) -> Self {
        Self { label: label.into(), range, log: true, whole: false }
    }
    /// A linear axis of counted things (storey 1, 2, …): labels only at whole numbers.
    pub fn whole(label: &str, range: (f64, f64)) -> Self {
        Self { whole: true, ..Self::linear(label, range) }
    }
    /// How many tick labels to ask plotters for: `most`, or for a whole-number axis no more
    /// than the whole numbers in its range (so the step is at least 1).
    pub fn labels(&self, most: usize) -> usize {
        if self.whole {
            let count = (self.range.1.floor() - self.range.0.ceil()).max(0.0) as usize + 1;
            count.clamp(1, most)
        } else {
            most
        }
    }
}

/// A point marker of a curve drawn as markers only (hand-written, one `<path class="points">`
/// per curve: a scatter of thousands of points stays small).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Marker {
    /// A filled dot.
    Dot,
    /// A hollow square.
    Square,
}

/// How a curve is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Style {
    /// A line through the points (plotters' polyline).
    Line,
    /// A marker at each point, no line; points falling on one pixel are drawn once, points
    /// above or below the y range on its edge.
    Points(Marker),
}

/// A curve, with the points that need a marker.
#[derive(Clone, Debug)]
pub(crate) struct Curve {
    pub label: String,
    pub color: RGBColor,
    pub width: u32,
    pub style: Style,
    pub points: Vec<(f64, f64)>,
    /// Rows that did not reach a steady state: hollow circles on the curve.
    pub unconverged: Vec<(f64, f64)>,
    /// x of failed cases (no value): filled triangles on the bottom axis; the line is broken
    /// there rather than drawn across.
    pub failed_x: Vec<f64>,
}

impl Curve {
    pub fn new(label: impl Into<String>, color: RGBColor, width: u32, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            color,
            width,
            style: Style::Line,
            points,
            unconverged: vec![],
            failed_x: vec![],
        }
    }

    /// Markers only: `marker` of `size` px at each point.
    pub fn points(
        label: impl Into<String>,
        color: RGBColor,
        marker: Marker,
        size: u32,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self { style: Style::Points(marker), ..Self::new(label, color, size, points) }
    }
}

/// A shaded band between two curves of the same x (a range, such as a near-optimal band);
/// drawn under the chart's lines. An empty label keeps it out of the legend.
#[derive(Clone, Debug)]
pub(crate) struct Band {
    pub label: String,
    pub color: RGBColor,
    /// (x, lower y, upper y), in x order.
    pub points: Vec<(f64, f64, f64)>,
}

/// A straight guide line across the plot (`<line class="guide">`): a vertical one at x (a
/// frequency ratio), or a horizontal one at y (a tolerance). Guides of one label share a
/// legend entry.
#[derive(Clone, Debug)]
pub(crate) struct Guide {
    pub vertical: bool,
    pub at: f64,
    pub label: String,
    pub color: RGBColor,
    /// SVG `stroke-dasharray` (empty: solid).
    pub dash: &'static str,
    pub width: f64,
}

impl Guide {
    pub fn vertical(at: f64, label: impl Into<String>, color: RGBColor, dash: &'static str) -> Self {
        Self { vertical: true, at, label: label.into(), color, dash, width: 1.5 }
    }
    pub fn horizontal(at: f64, label: impl Into<String>, color: RGBColor, dash: &'static str) -> Self {
        Self { vertical: false, ..Self::vertical(at, label, color, dash) }
    }
}

/// One panel to draw.
#[derive(Clone, Debug)]
pub(crate) struct Panel {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub curves: Vec<Curve>,
    /// Shaded bands, under everything else.
    pub bands: Vec<Band>,
    /// Guide lines, over the curves.
    pub guides: Vec<Guide>,
    /// Dashed horizontal reference line at this y, with its legend label.
    pub reference: Option<(f64, String)>,
    /// Shown in the middle of an empty panel (no rows, a failed model, …).
    pub message: Option<String>,
}

impl Panel {
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Self {
        Self {
            title: title.into(),
            x,
            y,
            curves: vec![],
            bands: vec![],
            guides: vec![],
            reference: None,
            message: None,
        }
    }

    pub fn unconverged(&self) -> usize {
        self.curves.iter().map(|c| c.unconverged.len()).sum()
    }

    pub fn failed(&self) -> usize {
        self.curves.iter().map(|c| c.failed_x.len()).sum()
    }

    /// Entries of the legend, for sizing.
    fn legend_entries(&self) -> usize {
        self.curves.len()
            + self.extra_labels().len()
            + usize::from(self.unconverged() > 0)
            + usize::from(self.failed() > 0)
            + usize::from(self.reference.is_some())
    }

    /// Legend labels of the bands and guides, each once, in order (bands first).
    pub fn extra_labels(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for l in
            self.bands.iter().map(|b| b.label.as_str()).chain(self.guides.iter().map(|g| g.label.as_str()))
        {
            if !l.is_empty() && !out.contains(&l) {
                out.push(l);
            }
        }
        out
    }
}

/// Where a panel's legend goes.
#[derive(Clone, Copy, Debug)]
pub(crate) enum LegendPlace {
    /// A column of this width right of the chart (many entries).
    Right(u32),
    /// A band of this height under the chart, entries side by side (few entries).
    Bottom(u32),
}

/// Pixel sizes of a figure's panels.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Layout {
    /// Panel width, including a right legend column.
    pub width: u32,
    /// Panel height, including a bottom legend band.
    pub height: u32,
    pub legend: LegendPlace,
    pub cols: usize,
}

/// Legend column wide enough for these labels (13 px text: about 7.2 px a character).
pub(crate) fn legend_width<'a>(labels: impl IntoIterator<Item = &'a str>) -> u32 {
    let longest = labels.into_iter().map(|l| l.chars().count()).max().unwrap_or(0);
    (longest as f64 * 7.4 + 46.0).clamp(120.0, 300.0) as u32
}

/// Labels of the marker legend entries (for [`legend_width`]).
pub(crate) const UNCONVERGED_LABEL: &str = "not converged";
pub(crate) const FAILED_LABEL: &str = "failed (no value)";

/// Height that fits the legend of `panel` under a title.
pub(crate) fn min_height(panel: &Panel) -> u32 {
    (60 + LEGEND_PITCH * panel.legend_entries() as i32 + 50) as u32
}

/// A panel drawn, ready to place.
pub(crate) struct Drawn {
    pub svg: String,
    pub title: String,
    pub curves: usize,
    pub unconverged: usize,
    pub failed: usize,
}

/// `text` in lines of at most `width` characters (broken at spaces), at most `lines` of them;
/// what does not fit ends in `…`.
pub(crate) fn wrap(text: &str, width: usize, lines: usize) -> Vec<String> {
    let width = width.max(8);
    let mut out: Vec<String> = Vec::new();
    let mut cur = String::new();
    for word in text.split(' ') {
        let n = cur.chars().count();
        if n > 0 && n + 1 + word.chars().count() > width {
            out.push(std::mem::take(&mut cur));
        }
        if !cur.is_empty() {
            cur.push(' ');
        }
        cur.push_str(word);
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    if out.len() > lines {
        out.truncate(lines);
        out[lines - 1].push_str(" …");
    }
    for l in &mut out {
        if l.chars().count() > width {
            *l = l.chars().take(width - 1).collect::<String>() + "…";
        }
    }
    out
}

fn chart_width(layout: &Layout) -> u32 {
    match layout.legend {
        LegendPlace::Right(lw) => layout.width - lw,
        LegendPlace::Bottom(_) => layout.width,
    }
}

/// A panel title in lines; centred over the plot (right of the y labels), so kept clear of the
/// panel's edges.
fn title_lines(p: &Panel, layout: &Layout) -> Vec<String> {
    wrap(&p.title, ((chart_width(layout) as f64 - 110.0) / (TITLE_PX * 0.6)) as usize, 2)
}

/// Draw the panels of one figure at `layout`'s size, their plots aligned (the same room for
/// titles in every panel); `figure` names the figure in errors.
pub(crate) fn draw_all(
    panels: &[Panel],
    layout: &Layout,
    figure: &str,
) -> Result<Vec<Drawn>, crate::ReportError> {
    let lines = panels.iter().map(|p| title_lines(p, layout).len()).max().unwrap_or(1);
    panels.iter().map(|p| draw(p, layout, lines, figure)).collect()
}

/// Draw one panel, leaving room for `lines` title lines.
fn draw(p: &Panel, layout: &Layout, lines: usize, figure: &str) -> Result<Drawn, crate::ReportError> {
    let (w, h) = (layout.width, layout.height);
    let title = title_lines(p, layout);
    let top = 12 + 20 * lines.max(title.len()) as u32;
    let (doc, geometry) = chart::plot(p, layout, top).map_err(|e| crate::ReportError::Draw {
        figure: figure.into(),
        panel: p.title.clone(),
        problem: e.to_string(),
    })?;
    let body = svg::chart_body(&doc);
    let mut out = String::with_capacity(body.len() + 2048);
    for (b, poly) in p.bands.iter().zip(&geometry.bands) {
        svg::band(&mut out, b.color, poly);
    }
    out.push_str(&svg::dedup_points(body));
    for (c, pts) in p.curves.iter().zip(&geometry.markers) {
        if let Style::Points(m) = c.style {
            svg::markers(&mut out, c.color, m, c.width, pts);
        }
    }
    for (g, line) in p.guides.iter().zip(&geometry.guides) {
        if let Some((x0, y0, x1, y1)) = *line {
            svg::guide(&mut out, g, (x0, y0, x1, y1));
        }
    }
    let (px, py) = &geometry.plot;
    svg::panel_title(&mut out, &title, (px.start + px.end) / 2);
    if let Some((x0, x1, y)) = geometry.reference {
        svg::reference_line(&mut out, x0, x1, y);
    }
    if let Some(m) = &p.message {
        svg::message(&mut out, m, ((px.start + px.end) / 2, (py.start + py.end) / 2));
    }
    match layout.legend {
        LegendPlace::Right(lw) => svg::legend(&mut out, p, (w - lw) as i32 + 4, py.start + 6, None),
        LegendPlace::Bottom(lh) => svg::legend(&mut out, p, px.start, (h - lh) as i32 + 12, Some(px.end)),
    }
    Ok(Drawn {
        svg: out,
        title: p.title.clone(),
        curves: p.curves.len(),
        unconverged: p.unconverged(),
        failed: p.failed(),
    })
}

/// A whole figure: title lines over a grid of drawn panels, as a standalone SVG document.
pub(crate) fn compose(title: &str, subtitle: &[String], panels: &[Drawn], layout: &Layout) -> String {
    let cols = layout.cols.max(1);
    let rows = panels.len().div_ceil(cols);
    let margin = 10u32;
    let title_h = 34 + 20 * subtitle.len() as u32;
    let width = cols as u32 * layout.width + 2 * margin;
    let height = title_h + rows as u32 * layout.height + margin;
    let mut s = String::with_capacity(panels.iter().map(|p| p.svg.len()).sum::<usize>() + 4096);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif">"#
    );
    let _ = writeln!(s, "<title>{}</title>", esc(title));
    let _ = writeln!(s, r##"<rect width="{width}" height="{height}" fill="#FFFFFF"/>"##);
    let _ = writeln!(
        s,
        r##"<text class="figure-title" x="{}" y="24" text-anchor="middle" font-size="19" font-weight="bold" fill="#000000">{}</text>"##,
        width / 2,
        esc(title)
    );
    for (i, line) in subtitle.iter().enumerate() {
        let _ = writeln!(
            s,
            r##"<text class="figure-subtitle" x="{}" y="{}" text-anchor="middle" font-size="14" fill="{}">{}</text>"##,
            width / 2,
            46 + 20 * i,
            if line.contains("SYNTHETIC") { "#B00000" } else { "#303030" },
            esc(line)
        );
    }
    for (i, p) in panels.iter().enumerate() {
        let (r, c) = (i / cols, i % cols);
        let _ = writeln!(
            s,
            r#"<g class="panel" transform="translate({},{})" data-title="{}" data-curves="{}" data-unconverged="{}" data-failed="{}">"#,
            margin + c as u32 * layout.width,
            title_h + r as u32 * layout.height,
            esc(&p.title),
            p.curves,
            p.unconverged,
            p.failed
        );
        s.push_str(&p.svg);
        s.push_str("</g>\n");
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn titles_wrap_on_spaces_and_are_cut_with_an_ellipsis() {
        assert_eq!(wrap("a short title", 40, 2), vec!["a short title"]);
        assert_eq!(wrap("alpha beta gamma delta", 11, 2), vec!["alpha beta", "gamma delta"]);
        let w = wrap("one two three four five six seven", 9, 2);
        assert_eq!(w.len(), 2);
        assert!(w[1].ends_with('…'));
    }
}
