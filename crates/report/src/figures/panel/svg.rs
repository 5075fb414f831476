//! The hand-written SVG of a panel, and the post-processing of plotters' output: the chart's
//! body cut out of plotters' document with repeated points dropped; the title, reference line,
//! message and legend written beside it.

use super::{
    FAILED_LABEL, Guide, LEGEND_PITCH, LEGEND_PX, Marker, Panel, Style, TITLE_PX, UNCONVERGED_LABEL,
};
use plotters::style::RGBColor;
use std::fmt::Write as _;

/// The body of plotters' document (a `<svg …>` line, the body, `</svg>`).
pub(super) fn chart_body(doc: &str) -> &str {
    let body = doc.split_once('\n').map_or("", |(_, b)| b);
    body.trim_end().strip_suffix("</svg>").unwrap_or(body)
}

/// plotters rounds points to whole pixels and writes every one: drop a point equal to the one
/// before it in each `points="…"` list (the drawing is unchanged, the file smaller).
pub(super) fn dedup_points(svg: &str) -> String {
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

/// The panel title's lines, centred on `cx`.
pub(super) fn panel_title(out: &mut String, lines: &[String], cx: i32) {
    for (i, line) in lines.iter().enumerate() {
        let _ = writeln!(
            out,
            r##"<text class="panel-title" x="{cx}" y="{}" text-anchor="middle" font-family="sans-serif" font-size="{TITLE_PX}" fill="#000000">{}</text>"##,
            19 + 20 * i,
            esc(line)
        );
    }
}

/// The dashed reference line from `x0` to `x1` at height `y`.
pub(super) fn reference_line(out: &mut String, x0: i32, x1: i32, y: i32) {
    let _ = writeln!(
        out,
        r##"<line class="reference" x1="{x0}" y1="{y}" x2="{x1}" y2="{y}" stroke="#303030" stroke-width="1.5" stroke-dasharray="7 5"/>"##
    );
}

/// A shaded band (light, under the curves).
pub(super) fn band(out: &mut String, color: RGBColor, outline: &[(i32, i32)]) {
    if outline.len() < 3 {
        return;
    }
    let mut pts = String::with_capacity(outline.len() * 9);
    for (x, y) in outline {
        let _ = write!(pts, "{x},{y} ");
    }
    let _ = writeln!(
        out,
        r#"<polygon class="band" points="{}" fill="{}" fill-opacity="{BAND_OPACITY}" stroke="none"/>"#,
        pts.trim_end(),
        hex(color)
    );
}

/// Opacity of a band's fill.
const BAND_OPACITY: f64 = 0.16;

/// The path data of `marker` at each pixel (`M x y h0`, a zero-length segment, drawn as a dot
/// by a round cap; a square as a closed path).
fn marker_path(marker: Marker, size: u32, pixels: &[(i32, i32)]) -> String {
    let mut d = String::with_capacity(pixels.len() * 12);
    let h = (size as i32 / 2).max(2);
    for &(x, y) in pixels {
        let _ = match marker {
            Marker::Dot => write!(d, "M{x} {y}h0"),
            Marker::Square => write!(d, "M{} {}h{}v{}h-{}z", x - h, y - h, 2 * h, 2 * h, 2 * h),
        };
    }
    d
}

/// A curve's markers as one path.
pub(super) fn markers(out: &mut String, color: RGBColor, marker: Marker, size: u32, pixels: &[(i32, i32)]) {
    if pixels.is_empty() {
        return;
    }
    let _ = writeln!(
        out,
        "{}",
        marker_element(color, marker, size, &marker_path(marker, size, pixels), "points")
    );
}

fn marker_element(color: RGBColor, marker: Marker, size: u32, d: &str, class: &str) -> String {
    match marker {
        Marker::Dot => format!(
            r#"<path class="{class}" data-points="{}" d="{d}" stroke="{}" stroke-width="{size}" stroke-linecap="round" fill="none"/>"#,
            d.matches('M').count(),
            hex(color)
        ),
        Marker::Square => format!(
            r#"<path class="{class}" data-points="{}" d="{d}" stroke="{}" stroke-width="1.5" fill="none"/>"#,
            d.matches('M').count(),
            hex(color)
        ),
    }
}

/// A guide line between two pixels.
pub(super) fn guide(out: &mut String, g: &Guide, (x0, y0, x1, y1): (i32, i32, i32, i32)) {
    let _ = writeln!(
        out,
        r#"<line class="guide" x1="{x0}" y1="{y0}" x2="{x1}" y2="{y1}" stroke="{}" stroke-width="{}"{}/>"#,
        hex(g.color),
        g.width,
        if g.dash.is_empty() { String::new() } else { format!(r#" stroke-dasharray="{}""#, g.dash) }
    );
}

/// A message in place of the data, centred on `(cx, cy)`.
pub(super) fn message(out: &mut String, text: &str, (cx, cy): (i32, i32)) {
    let _ = writeln!(
        out,
        r##"<text class="message" x="{cx}" y="{cy}" text-anchor="middle" font-size="15" fill="#B00000">{}</text>"##,
        esc(text)
    );
}

/// The sample drawn before a legend label.
enum Sample {
    Line { color: RGBColor, width: f64, dash: &'static str },
    Marker { color: RGBColor, marker: Marker, size: u32 },
    Band(RGBColor),
    Ring,
    Triangle,
}

/// Legend entries, in a column from (x, y0), or (`wrap = Some(x_max)`) side by side in rows.
pub(super) fn legend(out: &mut String, p: &Panel, x: i32, y0: i32, wrap: Option<i32>) {
    let dark = RGBColor(48, 48, 48);
    let mut entries: Vec<(Sample, &str)> = p
        .curves
        .iter()
        .map(|c| match c.style {
            Style::Line => {
                (Sample::Line { color: c.color, width: c.width.max(2) as f64, dash: "" }, c.label.as_str())
            }
            Style::Points(marker) => {
                (Sample::Marker { color: c.color, marker, size: c.width }, c.label.as_str())
            }
        })
        .collect();
    for label in p.extra_labels() {
        if let Some(b) = p.bands.iter().find(|b| b.label == label) {
            entries.push((Sample::Band(b.color), label));
        } else if let Some(g) = p.guides.iter().find(|g| g.label == label) {
            entries.push((Sample::Line { color: g.color, width: g.width.max(1.5), dash: g.dash }, label));
        }
    }
    if p.unconverged() > 0 {
        entries.push((Sample::Ring, UNCONVERGED_LABEL));
    }
    if p.failed() > 0 {
        entries.push((Sample::Triangle, FAILED_LABEL));
    }
    if let Some((_, label)) = &p.reference {
        entries.push((Sample::Line { color: dark, width: 2.0, dash: "7 5" }, label.as_str()));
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
            Sample::Line { color, width, dash } => writeln!(
                out,
                r#"<line class="sample" x1="{cx}" y1="{y}" x2="{}" y2="{y}" stroke="{}" stroke-width="{width}"{}/>"#,
                cx + 26,
                hex(color),
                if dash.is_empty() { String::new() } else { format!(r#" stroke-dasharray="{dash}""#) }
            ),
            Sample::Marker { color, marker, size } => {
                writeln!(
                    out,
                    "{}",
                    marker_element(
                        color,
                        marker,
                        size,
                        &marker_path(marker, size, &[(cx + 13, y)]),
                        "sample"
                    )
                )
            }
            Sample::Band(color) => writeln!(
                out,
                r#"<rect class="sample" x="{cx}" y="{}" width="26" height="12" fill="{}" fill-opacity="{}"/>"#,
                y - 6,
                hex(color),
                (BAND_OPACITY * 2.0).min(1.0)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repeated_pixels_are_dropped_from_point_lists() {
        let s = r#"<polyline points="1,2 1,2 3,4 1,2 "/><line x1="0"/><polyline points="5,5 5,5 "/>"#;
        assert_eq!(
            dedup_points(s),
            r#"<polyline points="1,2 3,4 1,2 "/><line x1="0"/><polyline points="5,5 "/>"#
        );
    }
}
