//! plotters' part of a panel: the chart (axes with 1–2–5 log ticks, grid, curves, markers),
//! drawn into an SVG string.

use super::{Axis, Curve, DESC_FONT, Layout, LegendPlace, Panel, Style, TICK_FONT};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, KeyPointWeight, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::ops::Range;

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

/// Draw the chart of `p` with plotters (its plot area `top` px below the panel's top, the
/// legend's room left free): the SVG document plotters wrote, and where the plot went.
pub(super) fn plot(p: &Panel, layout: &Layout, top: u32) -> Result<(String, Geometry), DrawError> {
    let (w, h) = (layout.width, layout.height);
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
        let g = match (p.x.log, p.y.log) {
            (false, false) => draw_chart(&plot_area, p, top, lin(xr), lin(yr)),
            (true, false) => draw_chart(&plot_area, p, top, log(xr), lin(yr)),
            (false, true) => draw_chart(&plot_area, p, top, lin(xr), log(yr)),
            (true, true) => draw_chart(&plot_area, p, top, log(xr), log(yr)),
        };
        g.and_then(|g| root.present().map(|()| g))?
    };
    Ok((buf, geometry))
}

/// Where plotters put the chart, in panel pixels.
pub(super) struct Geometry {
    pub(super) plot: (Range<i32>, Range<i32>),
    pub(super) reference: Option<(i32, i32, i32)>,
    /// Per curve: the pixels of its markers (empty for a line), each once.
    pub(super) markers: Vec<Vec<(i32, i32)>>,
    /// Per band: its outline (lower edge forward, upper edge back).
    pub(super) bands: Vec<Vec<(i32, i32)>>,
    /// Per guide: its ends, or `None` outside the plot.
    pub(super) guides: Vec<Option<(i32, i32, i32, i32)>>,
}

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
pub(super) type DrawError = DrawingAreaErrorKind<std::io::Error>;

/// The chart of a panel as plotters draws it.
type Chart<'a, 'b, X, Y> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<X, Y>>;

/// The panel's axis ranges, and what of the data falls inside them.
struct Window {
    /// the x range as given (a reference line runs from its first end to its second)
    xr: (f64, f64),
    /// (min, max) of each range
    x: (f64, f64),
    y: (f64, f64),
    x_log: bool,
    y_log: bool,
}

impl Window {
    fn of(p: &Panel) -> Self {
        let (xr, yr) = (p.x.range, p.y.range);
        Self {
            xr,
            x: (xr.0.min(xr.1), xr.0.max(xr.1)),
            y: (yr.0.min(yr.1), yr.0.max(yr.1)),
            x_log: p.x.log,
            y_log: p.y.log,
        }
    }

    /// A finite point within the x range (and positive on a log axis); y is clamped, not
    /// tested.
    fn inside(&self, (a, b): (f64, f64)) -> bool {
        a.is_finite()
            && b.is_finite()
            && (!self.x_log || a > 0.0)
            && (!self.y_log || b > 0.0)
            && a >= self.x.0
            && a <= self.x.1
    }

    /// y into the plot (the bottom for non-positive values on a log axis).
    fn clamp_y(&self, b: f64) -> f64 {
        if self.y_log && b <= 0.0 { self.y.0 } else { b.clamp(self.y.0, self.y.1) }
    }
}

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
    draw_mesh(&mut chart, p)?;
    let win = Window::of(p);
    let markers = p.curves.iter().map(|c| marker_pixels(&chart, &win, c)).collect();
    for c in p.curves.iter().filter(|c| c.style == Style::Line) {
        draw_line(&mut chart, &win, c)?;
    }
    let plot = chart.plotting_area().get_pixel_range();
    let reference = p.reference.as_ref().and_then(|(ry, _)| {
        (*ry >= win.y.0 && *ry <= win.y.1).then(|| {
            let (x0, py) = chart.backend_coord(&(win.xr.0, *ry));
            let (x1, _) = chart.backend_coord(&(win.xr.1, *ry));
            (x0, x1, py)
        })
    });
    let bands = p.bands.iter().map(|b| band_outline(&chart, &win, &b.points)).collect();
    let guides = p.guides.iter().map(|g| guide_ends(&chart, &win, g.at, g.vertical)).collect();
    Ok(Geometry { plot, reference, markers, bands, guides })
}

/// Axes, tick labels and grid.
fn draw_mesh<X, Y>(chart: &mut Chart<'_, '_, X, Y>, p: &Panel) -> Result<(), DrawError>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    // plotters' linear ticks can land a rounding error off zero (-1.1e-16): snap to the span
    let (xs, ys) = ((p.x.range.1 - p.x.range.0).abs(), (p.y.range.1 - p.y.range.0).abs());
    let snap = |v: f64, span: f64| if v.abs() < 1e-9 * span { 0.0 } else { v };
    let whole = |a: &Axis, v: f64| !a.whole || (v - v.round()).abs() < 1e-9;
    let fmt_x = |v: &f64| if whole(&p.x, *v) { fmt_tick(snap(*v, xs)) } else { String::new() };
    let fmt_y = |v: &f64| if whole(&p.y, *v) { fmt_tick(snap(*v, ys)) } else { String::new() };
    chart
        .configure_mesh()
        .x_desc(p.x.label.as_str())
        .y_desc(p.y.label.as_str())
        .x_labels(p.x.labels(9))
        .y_labels(p.y.labels(7))
        .max_light_lines(4)
        .x_label_formatter(&fmt_x)
        .y_label_formatter(&fmt_y)
        .label_style(("sans-serif", TICK_FONT))
        .axis_desc_style(("sans-serif", DESC_FONT))
        .bold_line_style(RGBColor(200, 200, 200).stroke_width(1))
        .light_line_style(RGBColor(236, 236, 236).stroke_width(1))
        .axis_style(RGBColor(60, 60, 60))
        .draw()
}

/// The pixels of a marker curve's points, each once (none for a line: drawn by plotters).
fn marker_pixels<X, Y>(chart: &Chart<'_, '_, X, Y>, win: &Window, c: &Curve) -> Vec<(i32, i32)>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    if c.style == Style::Line {
        return Vec::new();
    }
    let mut px: Vec<(i32, i32)> = c
        .points
        .iter()
        .filter(|&&(a, b)| b.is_finite() && win.inside((a, win.y.0)))
        .map(|&(a, b)| chart.backend_coord(&(a, win.clamp_y(b))))
        .collect();
    px.sort_unstable();
    px.dedup();
    px
}

/// A line curve: broken at non-finite or off-scale points and at failed cases between two
/// points (never joined across them), with rings at unconverged rows and triangles on the
/// bottom axis at failed cases.
fn draw_line<X, Y>(chart: &mut Chart<'_, '_, X, Y>, win: &Window, c: &Curve) -> Result<(), DrawError>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let style = ShapeStyle { color: c.color.to_rgba(), filled: false, stroke_width: c.width };
    let mut run: Vec<(f64, f64)> = Vec::new();
    let clamp = |(a, b): (f64, f64)| (a, b.clamp(win.y.0, win.y.1));
    for &pt in &c.points {
        let failed_between =
            run.last().is_some_and(|&(x0, _)| c.failed_x.iter().any(|&fx| (fx - x0) * (fx - pt.0) < 0.0));
        if failed_between {
            chart.draw_series(LineSeries::new(std::mem::take(&mut run), style))?;
        }
        if win.inside(pt) {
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
        c.unconverged.iter().filter(|&&pt| win.inside(pt)).map(|&pt| Circle::new(clamp(pt), 5, ring)),
    )?;
    let fill = c.color.filled();
    let y_floor = win.y.0;
    chart.draw_series(
        c.failed_x
            .iter()
            .filter(|&&fx| win.inside((fx, y_floor)))
            .map(|&fx| EmptyElement::at((fx, y_floor)) + TriangleMarker::new((0, -8), 7, fill)),
    )?;
    Ok(())
}

/// A band's outline in pixels: its lower edge forward, its upper edge back.
fn band_outline<X, Y>(
    chart: &Chart<'_, '_, X, Y>,
    win: &Window,
    points: &[(f64, f64, f64)],
) -> Vec<(i32, i32)>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let pts: Vec<_> = points
        .iter()
        .filter(|&&(a, lo, hi)| win.inside((a, win.y.0)) && lo.is_finite() && hi.is_finite())
        .collect();
    let lower = pts.iter().map(|&&(a, lo, _)| chart.backend_coord(&(a, win.clamp_y(lo))));
    let upper = pts.iter().rev().map(|&&(a, _, hi)| chart.backend_coord(&(a, win.clamp_y(hi))));
    lower.chain(upper).collect()
}

/// A guide line's ends in pixels, or `None` outside the plot.
fn guide_ends<X, Y>(
    chart: &Chart<'_, '_, X, Y>,
    win: &Window,
    at: f64,
    vertical: bool,
) -> Option<(i32, i32, i32, i32)>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    if !at.is_finite() {
        return None;
    }
    if vertical {
        (at >= win.x.0 && at <= win.x.1 && (!win.x_log || at > 0.0)).then(|| {
            let (x, y0) = chart.backend_coord(&(at, win.y.0));
            let (_, y1) = chart.backend_coord(&(at, win.y.1));
            (x, y0, x, y1)
        })
    } else {
        (at >= win.y.0 && at <= win.y.1 && (!win.y_log || at > 0.0)).then(|| {
            let (x0, y) = chart.backend_coord(&(win.x.0, at));
            let (x1, _) = chart.backend_coord(&(win.x.1, at));
            (x0, y, x1, y)
        })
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
    fn tick_labels_are_short() {
        assert_eq!(fmt_tick(0.30000000000000004), "0.3");
        assert_eq!(fmt_tick(1.0), "1");
        assert_eq!(fmt_tick(-0.4), "-0.4");
        assert_eq!(fmt_tick(2.5e-5), "2.5e-5");
    }
}
