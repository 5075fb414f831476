//! One chart panel (plotters) and the composition of panels into a figure.
//!
//! plotters draws the chart of a panel (frame, grid, tick labels, axis titles, curves and
//! point markers) into a string; this module wraps it in `<g class="panel">`, adds what
//! plotters cannot say semantically (the legend, `<g class="legend">`, beside the chart, never
//! over the curves; the dashed reference line, `<line class="reference">`) and lays panels out
//! on a grid under the figure title. Text sizes: plotters writes `font-size = size / 1.24`, so
//! the sizes below (≥ 16) give ≥ 12.9 px at the figure's natural size.

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, KeyPointWeight, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::ops::Range;

/// Tick labels (plotters size; 12.9 px in the SVG).
const TICK_FONT: u32 = 16;
/// Axis titles.
const DESC_FONT: u32 = 18;
/// Panel titles, px (written by this module, wrapped to two lines).
const TITLE_PX: f64 = 15.0;
/// Legend text, px (written by this module, not scaled).
const LEGEND_PX: u32 = 13;
/// Legend line pitch, px.
const LEGEND_PITCH: i32 = 19;

/// An axis: title with unit, range, scale.
#[derive(Clone, Debug)]
pub(crate) struct Axis {
    pub label: String,
    pub range: (f64, f64),
    pub log: bool,
}

impl Axis {
    pub fn linear(label: &str, range: (f64, f64)) -> Self {
        Self { label: label.into(), range, log: false }
    }
    pub fn log(label: &str, range: (f64, f64)) -> Self {
        Self { label: label.into(), range, log: true }
    }
}

/// A curve, with the points that need a marker.
#[derive(Clone, Debug)]
pub(crate) struct Curve {
    pub label: String,
    pub color: RGBColor,
    pub width: u32,
    pub points: Vec<(f64, f64)>,
    /// Rows that did not reach a steady state: hollow circles on the curve.
    pub unconverged: Vec<(f64, f64)>,
    /// x of failed cases (no value): filled triangles on the bottom axis; the line is broken
    /// there rather than drawn across.
    pub failed_x: Vec<f64>,
}

impl Curve {
    pub fn new(label: impl Into<String>, color: RGBColor, width: u32, points: Vec<(f64, f64)>) -> Self {
        Self { label: label.into(), color, width, points, unconverged: vec![], failed_x: vec![] }
    }
}

/// One panel to draw.
#[derive(Clone, Debug)]
pub(crate) struct Panel {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub curves: Vec<Curve>,
    /// Dashed horizontal reference line at this y, with its legend label.
    pub reference: Option<(f64, String)>,
    /// Shown in the middle of an empty panel (no rows, a failed model, …).
    pub message: Option<String>,
}

impl Panel {
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Self {
        Self { title: title.into(), x, y, curves: vec![], reference: None, message: None }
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
            + usize::from(self.unconverged() > 0)
            + usize::from(self.failed() > 0)
            + usize::from(self.reference.is_some())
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

/// A logarithmic axis whose ticks are 1, 2, 5 × 10ᵏ (plotters' own log axis labels only the
/// decades or every integer multiple), and whose light grid lines are the integer multiples.
#[derive(Clone, Debug)]
struct Log125 {
    lo: f64,
    hi: f64,
}

impl Log125 {
    fn ticks(&self, mantissas: &[f64]) -> Vec<f64> {
        let (k0, k1) = (self.lo.log10().floor() as i32, self.hi.log10().ceil() as i32);
        let mut out = Vec::new();
        for k in k0..=k1 {
            for m in mantissas {
                let v = m * 10f64.powi(k);
                // round away the powi noise: 0.30000000000000004 -> 0.3
                let v = format!("{v:.12e}").parse().unwrap_or(v);
                if v >= self.lo * (1.0 - 1e-9) && v <= self.hi * (1.0 + 1e-9) {
                    out.push(v);
                }
            }
        }
        out
    }
}

impl Ranged for Log125 {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let f = (value.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln());
        (limit.0 as f64 + f * (limit.1 - limit.0) as f64).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        let max = hint.max_num_points();
        match hint.weight() {
            KeyPointWeight::Bold => {
                for m in [&[1.0, 2.0, 5.0][..], &[1.0, 3.0], &[1.0]] {
                    let t = self.ticks(m);
                    if t.len() <= max {
                        return t;
                    }
                }
                vec![]
            }
            KeyPointWeight::Any => {
                let t = self.ticks(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
                if t.len() <= max.max(40) { t } else { self.ticks(&[1.0]) }
            }
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

/// `0.05`, `1`, `-0.4`, `2.5e-5`: short tick labels.
pub(crate) fn fmt_tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if v.abs() >= 1e5 || v.abs() < 1e-3 {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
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

/// plotters rounds points to whole pixels and writes every one: drop a point equal to the one
/// before it in each `points="…"` list (the drawing is unchanged, the file smaller).
fn dedup_points(svg: &str) -> String {
    const KEY: &str = " points=\"";
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(i) = rest.find(KEY) {
        let (head, tail) = rest.split_at(i + KEY.len());
        out.push_str(head);
        let end = tail.find('"').unwrap_or(tail.len());
        let mut last = "";
        for p in tail[..end].split_whitespace() {
            if p != last {
                out.push_str(p);
                out.push(' ');
                last = p;
            }
        }
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// XML text escaping.
pub(crate) fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// Where plotters put the chart, in panel pixels.
struct Geometry {
    plot: (Range<i32>, Range<i32>),
    reference: Option<(i32, i32, i32)>,
}

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
type DrawError = DrawingAreaErrorKind<std::io::Error>;

fn draw_chart<X, Y>(area: &Area<'_>, p: &Panel, top: u32, x: X, y: Y) -> Result<Geometry, DrawError>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(area)
        .margin_top(top)
        .margin_right(18)
        .margin_left(6)
        .margin_bottom(4)
        .x_label_area_size(52)
        .y_label_area_size(78)
        .build_cartesian_2d(x, y)?;
    // plotters' linear ticks can land a rounding error off zero (-1.1e-16): snap to the span
    let (xs, ys) = ((p.x.range.1 - p.x.range.0).abs(), (p.y.range.1 - p.y.range.0).abs());
    let snap = |v: f64, span: f64| if v.abs() < 1e-9 * span { 0.0 } else { v };
    let fmt_x = |v: &f64| fmt_tick(snap(*v, xs));
    let fmt_y = |v: &f64| fmt_tick(snap(*v, ys));
    chart
        .configure_mesh()
        .x_desc(p.x.label.as_str())
        .y_desc(p.y.label.as_str())
        .x_labels(9)
        .y_labels(7)
        .max_light_lines(4)
        .x_label_formatter(&fmt_x)
        .y_label_formatter(&fmt_y)
        .label_style(("sans-serif", TICK_FONT))
        .axis_desc_style(("sans-serif", DESC_FONT))
        .bold_line_style(RGBColor(200, 200, 200).stroke_width(1))
        .light_line_style(RGBColor(236, 236, 236).stroke_width(1))
        .axis_style(RGBColor(60, 60, 60))
        .draw()?;
    let (xr, yr) = (p.x.range, p.y.range);
    let inside = |(a, b): (f64, f64)| {
        a.is_finite()
            && b.is_finite()
            && (!p.x.log || a > 0.0)
            && (!p.y.log || b > 0.0)
            && a >= xr.0.min(xr.1)
            && a <= xr.0.max(xr.1)
    };
    for c in &p.curves {
        let style = ShapeStyle { color: c.color.to_rgba(), filled: false, stroke_width: c.width };
        // A non-finite or off-scale point, or a failed case between two points, breaks the line
        // rather than joining across it.
        let mut run: Vec<(f64, f64)> = Vec::new();
        let clamp = |(a, b): (f64, f64)| (a, b.clamp(yr.0.min(yr.1), yr.0.max(yr.1)));
        for &pt in &c.points {
            let failed_between =
                run.last().is_some_and(|&(x0, _)| c.failed_x.iter().any(|&fx| (fx - x0) * (fx - pt.0) < 0.0));
            if failed_between {
                chart.draw_series(LineSeries::new(std::mem::take(&mut run), style))?;
            }
            if inside(pt) {
                run.push(clamp(pt));
            } else if !run.is_empty() {
                chart.draw_series(LineSeries::new(std::mem::take(&mut run), style))?;
            }
        }
        if !run.is_empty() {
            chart.draw_series(LineSeries::new(run, style))?;
        }
        let ring = ShapeStyle { color: c.color.to_rgba(), filled: false, stroke_width: 2 };
        chart.draw_series(
            c.unconverged.iter().filter(|&&pt| inside(pt)).map(|&pt| Circle::new(clamp(pt), 5, ring)),
        )?;
        let fill = c.color.filled();
        let y_floor = yr.0.min(yr.1);
        chart.draw_series(
            c.failed_x
                .iter()
                .filter(|&&fx| inside((fx, y_floor)))
                .map(|&fx| EmptyElement::at((fx, y_floor)) + TriangleMarker::new((0, -8), 7, fill)),
        )?;
    }
    let plot = chart.plotting_area().get_pixel_range();
    let reference = p.reference.as_ref().and_then(|(ry, _)| {
        let (lo, hi) = (yr.0.min(yr.1), yr.0.max(yr.1));
        (*ry >= lo && *ry <= hi).then(|| {
            let (x0, py) = chart.backend_coord(&(xr.0, *ry));
            let (x1, _) = chart.backend_coord(&(xr.1, *ry));
            (x0, x1, py)
        })
    });
    Ok(Geometry { plot, reference })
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
    let mut buf = String::new();
    let geometry = {
        let root = SVGBackend::with_string(&mut buf, (w, h)).into_drawing_area();
        let plot_area = match layout.legend {
            LegendPlace::Right(lw) => root.split_horizontally(w - lw).0,
            LegendPlace::Bottom(lh) => root.split_vertically(h - lh).0,
        };
        let (xr, yr) = (p.x.range, p.y.range);
        let lin = |r: (f64, f64)| RangedCoordf64::from(r.0..r.1);
        let log = |r: (f64, f64)| Log125 { lo: r.0, hi: r.1 };
        let top = 12 + 20 * lines.max(title.len()) as u32;
        let g = match (p.x.log, p.y.log) {
            (false, false) => draw_chart(&plot_area, p, top, lin(xr), lin(yr)),
            (true, false) => draw_chart(&plot_area, p, top, log(xr), lin(yr)),
            (false, true) => draw_chart(&plot_area, p, top, lin(xr), log(yr)),
            (true, true) => draw_chart(&plot_area, p, top, log(xr), log(yr)),
        }
        .and_then(|g| root.present().map(|()| g));
        g.map_err(|e| crate::ReportError::Draw {
            figure: figure.into(),
            panel: p.title.clone(),
            problem: e.to_string(),
        })?
    };
    // plotters' document: `<svg …>` line, body, `</svg>`; keep the body.
    let body = buf.split_once('\n').map_or("", |(_, b)| b);
    let body = body.trim_end().strip_suffix("</svg>").unwrap_or(body);
    let mut out = String::with_capacity(body.len() + 2048);
    out.push_str(&dedup_points(body));
    let (px, py) = &geometry.plot;
    for (i, line) in title.iter().enumerate() {
        let _ = writeln!(
            out,
            r##"<text class="panel-title" x="{}" y="{}" text-anchor="middle" font-family="sans-serif" font-size="{TITLE_PX}" fill="#000000">{}</text>"##,
            (px.start + px.end) / 2,
            19 + 20 * i,
            esc(line)
        );
    }
    if let Some((x0, x1, y)) = geometry.reference {
        let _ = writeln!(
            out,
            r##"<line class="reference" x1="{x0}" y1="{y}" x2="{x1}" y2="{y}" stroke="#303030" stroke-width="1.5" stroke-dasharray="7 5"/>"##
        );
    }
    if let Some(m) = &p.message {
        let (cx, cy) = ((px.start + px.end) / 2, (py.start + py.end) / 2);
        let _ = writeln!(
            out,
            r##"<text class="message" x="{cx}" y="{cy}" text-anchor="middle" font-size="15" fill="#B00000">{}</text>"##,
            esc(m)
        );
    }
    match layout.legend {
        LegendPlace::Right(lw) => legend(&mut out, p, (w - lw) as i32 + 4, py.start + 6, None),
        LegendPlace::Bottom(lh) => legend(&mut out, p, px.start, (h - lh) as i32 + 12, Some(px.end)),
    }
    Ok(Drawn {
        svg: out,
        title: p.title.clone(),
        curves: p.curves.len(),
        unconverged: p.unconverged(),
        failed: p.failed(),
    })
}

/// The sample drawn before a legend label.
enum Sample {
    Line { color: RGBColor, width: u32, dashed: bool },
    Ring,
    Triangle,
}

/// Legend entries, in a column from (x, y0), or (`wrap = Some(x_max)`) side by side in rows.
fn legend(out: &mut String, p: &Panel, x: i32, y0: i32, wrap: Option<i32>) {
    let dark = RGBColor(48, 48, 48);
    let mut entries: Vec<(Sample, &str)> = p
        .curves
        .iter()
        .map(|c| (Sample::Line { color: c.color, width: c.width.max(2), dashed: false }, c.label.as_str()))
        .collect();
    if p.unconverged() > 0 {
        entries.push((Sample::Ring, UNCONVERGED_LABEL));
    }
    if p.failed() > 0 {
        entries.push((Sample::Triangle, FAILED_LABEL));
    }
    if let Some((_, label)) = &p.reference {
        entries.push((Sample::Line { color: dark, width: 2, dashed: true }, label.as_str()));
    }
    out.push_str("<g class=\"legend\">\n");
    let (mut cx, mut y) = (x, y0);
    for (sample, label) in entries {
        let w = 32 + (label.chars().count() as f64 * 7.4) as i32 + 22;
        if let Some(x_max) = wrap
            && cx > x
            && cx + w > x_max
        {
            cx = x;
            y += LEGEND_PITCH;
        }
        let _ = match sample {
            Sample::Line { color, width, dashed } => writeln!(
                out,
                r#"<line class="sample" x1="{cx}" y1="{y}" x2="{}" y2="{y}" stroke="{}" stroke-width="{width}"{}/>"#,
                cx + 26,
                hex(color),
                if dashed { r#" stroke-dasharray="7 5""# } else { "" }
            ),
            Sample::Ring => writeln!(
                out,
                r#"<circle class="sample" cx="{}" cy="{y}" r="5" fill="none" stroke="{}" stroke-width="2"/>"#,
                cx + 13,
                hex(dark)
            ),
            Sample::Triangle => writeln!(
                out,
                r#"<polygon class="sample" points="{},{} {},{} {},{}" fill="{}"/>"#,
                cx + 13,
                y - 6,
                cx + 19,
                y + 4,
                cx + 7,
                y + 4,
                hex(dark)
            ),
        };
        let _ = writeln!(
            out,
            r##"<text x="{}" y="{y}" dy="0.35em" font-family="sans-serif" font-size="{LEGEND_PX}" fill="#000000">{}</text>"##,
            cx + 32,
            esc(label)
        );
        match wrap {
            Some(_) => cx += w,
            None => y += LEGEND_PITCH,
        }
    }
    out.push_str("</g>\n");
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

/// At most about `max` points of a series sampled in x order, keeping each bucket's smallest
/// and largest y (in order), so peaks survive the thinning.
pub(crate) fn thin_minmax(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    let n = points.len();
    let buckets = (max / 2).max(1);
    if n <= max {
        return points.to_vec();
    }
    let mut out = Vec::with_capacity(2 * buckets + 2);
    for b in 0..buckets {
        let (i0, i1) = (b * n / buckets, ((b + 1) * n / buckets).min(n));
        if i0 >= i1 {
            continue;
        }
        let chunk = &points[i0..i1];
        let (mut lo, mut hi) = (0, 0);
        for (k, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = k;
            }
            if p.1 > chunk[hi].1 {
                hi = k;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    if out.last() != points.last() {
        out.push(points[n - 1]);
    }
    out
}

/// At most about `max` points of a parametric curve (a hysteresis loop): every k-th point plus
/// every turning point of x or y, so corners and loop tips survive.
pub(crate) fn thin_path(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    let n = points.len();
    if n <= max {
        return points.to_vec();
    }
    let turning = |i: usize| {
        let (a, b, c) = (points[i - 1], points[i], points[i + 1]);
        (b.0 - a.0) * (c.0 - b.0) < 0.0 || (b.1 - a.1) * (c.1 - b.1) < 0.0
    };
    let turns = (1..n - 1).filter(|&i| turning(i)).count();
    let stride = n.div_ceil(max.saturating_sub(turns).max(max / 4).max(1));
    (0..n).filter(|&i| i == 0 || i == n - 1 || i % stride == 0 || turning(i)).map(|i| points[i]).collect()
}

/// A range covering `values` with a margin; `(lo, hi)` if there are none.
pub(crate) fn span(values: impl IntoIterator<Item = f64>, pad: f64, fallback: (f64, f64)) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return fallback;
    }
    if hi - lo < 1e-12 * hi.abs().max(1e-12) {
        let d = hi.abs().max(1e-3) * 0.1;
        return (lo - d, hi + d);
    }
    let d = (hi - lo) * pad;
    (lo - d, hi + d)
}

/// Colours of a sequence (τ): dark blue to yellow-green along viridis, stopping before its
/// pale end so every curve reads on white.
pub(crate) fn sequential(i: usize, n: usize) -> RGBColor {
    const STOPS: [(u8, u8, u8); 6] =
        [(68, 1, 84), (65, 68, 135), (42, 120, 142), (34, 168, 132), (122, 209, 81), (200, 200, 30)];
    let t = if n <= 1 { 0.0 } else { i as f64 / (n - 1) as f64 } * (STOPS.len() - 1) as f64;
    let k = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - k as f64;
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Colour of a model, the same in every figure.
pub(crate) fn model_color(model: &str) -> RGBColor {
    match model {
        "friction_only" => RGBColor(230, 120, 20),
        "damper_assembly" => RGBColor(31, 100, 180),
        "elasto_plastic" => RGBColor(40, 150, 50),
        "coulomb" => RGBColor(148, 80, 180),
        _ => RGBColor(90, 90, 90),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ticks_are_one_two_five() {
        let a = Log125 { lo: 0.05, hi: 10.0 };
        assert_eq!(a.ticks(&[1.0, 2.0, 5.0]), vec![0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0]);
        assert_eq!(a.key_points(plotters::coord::ranged1d::BoldPoints(4)), vec![0.1, 1.0, 10.0]);
    }

    #[test]
    fn titles_wrap_on_spaces_and_are_cut_with_an_ellipsis() {
        assert_eq!(wrap("a short title", 40, 2), vec!["a short title"]);
        assert_eq!(wrap("alpha beta gamma delta", 11, 2), vec!["alpha beta", "gamma delta"]);
        let w = wrap("one two three four five six seven", 9, 2);
        assert_eq!(w.len(), 2);
        assert!(w[1].ends_with('…'));
    }

    #[test]
    fn repeated_pixels_are_dropped_from_point_lists() {
        let s = r#"<polyline points="1,2 1,2 3,4 1,2 "/><line x1="0"/><polyline points="5,5 5,5 "/>"#;
        assert_eq!(
            dedup_points(s),
            r#"<polyline points="1,2 3,4 1,2 "/><line x1="0"/><polyline points="5,5 "/>"#
        );
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(fmt_tick(0.30000000000000004), "0.3");
        assert_eq!(fmt_tick(1.0), "1");
        assert_eq!(fmt_tick(-0.4), "-0.4");
        assert_eq!(fmt_tick(2.5e-5), "2.5e-5");
    }

    #[test]
    fn thinning_keeps_peaks_and_bounds_the_count() {
        let pts: Vec<_> =
            (0..10_000).map(|i| (i as f64, if i == 4321 { 9.0 } else { (i % 7) as f64 })).collect();
        let t = thin_minmax(&pts, 2000);
        assert!(t.len() <= 2002, "{}", t.len());
        assert!(t.contains(&(4321.0, 9.0)));
        let loop_: Vec<_> = (0..8000).map(|i| ((i as f64 * 0.01).sin(), (i as f64 * 0.01).cos())).collect();
        let t = thin_path(&loop_, 2000);
        assert!(t.len() <= 2100 && t.len() > 500, "{}", t.len());
    }
}
