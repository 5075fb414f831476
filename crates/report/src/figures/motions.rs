//! Fig. 7: the scaled accelerograms, one panel per record.

use super::panel::{self, Axis, Curve, Layout, LegendPlace, Panel};
use super::{FIG07, Figure, MAX_POINTS, setup_lines};
use crate::ReportError;
use crate::data::{MotionRecord, Motions};
use plotters::style::RGBColor;
use std::path::Path;

/// `San Fernando, 2/9/1971, Pacoima Dam (upper left abut), 164` → the event line as the AT2
/// header gives it (event, date, station, component), and the scale.
fn record_title(r: &MotionRecord) -> String {
    let event = r.event.trim();
    // a synthetic record's header line starts with its own name
    let event = event.strip_prefix("SYNTHETIC ").unwrap_or(event);
    let event = event.strip_prefix(r.record.as_str()).map_or(event, |e| e.trim_start_matches([',', ' ']));
    let event = if event.is_empty() { "(no event line in the header)" } else { event };
    format!("{}{}: {}; ×{:.3}", if r.synthetic { "SYNTHETIC " } else { "" }, r.record, event, r.scale_factor)
}

/// Fig. 7: ground acceleration (scaled) against time, one panel per record, titled with the
/// record, the header's event line (event, date, station, component) and the scale factor.
pub fn ground_motions(m: &Motions, setup: &str, dir: &Path) -> Result<Figure, ReportError> {
    let t_range = panel::span(m.records.iter().flat_map(|r| r.t_s.iter().copied()), 0.0, (0.0, 1.0));
    let a_max = m.records.iter().flat_map(|r| &r.accel_mps2).fold(0.0f64, |a, &b| a.max(b.abs()));
    let a_range = (-a_max * 1.1 - 1e-9, a_max * 1.1 + 1e-9);
    let mut panels = Vec::new();
    for r in &m.records {
        let mut p = Panel::new(
            record_title(r),
            Axis::linear("time t (s)", t_range),
            Axis::linear("ground accel. (m/s²)", a_range),
        );
        let pts: Vec<(f64, f64)> = r.t_s.iter().copied().zip(r.accel_mps2.iter().copied()).collect();
        let color = if r.synthetic { RGBColor(176, 0, 0) } else { RGBColor(31, 100, 180) };
        let label = format!(
            "{}scaled: PGA {:.3} g × {:.3} = {:.3} g; {} samples, dt = {} s",
            if r.synthetic { "SYNTHETIC, " } else { "" },
            r.pga_g,
            r.scale_factor,
            r.pga_g * r.scale_factor,
            r.npts,
            super::num(r.dt_s)
        );
        p.curves.push(Curve::new(label, color, 1, panel::thin_minmax(&pts, MAX_POINTS)));
        if r.t_s.is_empty() {
            p.message = Some("no samples in records.parquet".into());
        }
        panels.push(p);
    }
    let synthetic = m.synthetic();
    let title = if synthetic {
        "Fig. 7: Ground motions, scaled (SYNTHETIC records, not the paper's)".to_string()
    } else {
        "Fig. 7: Ground motions, scaled".to_string()
    };
    let layout = Layout { width: 1120, height: 250, legend: LegendPlace::Bottom(34), cols: 1 };
    let drawn = panel::draw_all(&panels, &layout, FIG07)?;
    let svg = panel::compose(&title, &setup_lines(setup), &drawn, &layout);
    let caption = format!(
        "Ground acceleration of each record after scaling to the target PGA (motions/records.parquet, \
         column accel_mps2; thinned to at most {MAX_POINTS} points keeping each interval's extremes), \
         titled with the AT2 header's event line (event, date, station, component) and the scale \
         factor from motions/summary.parquet.{}",
        if synthetic {
            " SYNTHETIC records (red) are stand-ins generated because the listed PEER files were absent."
        } else {
            ""
        }
    );
    let notes = if synthetic {
        vec!["Fig. 7: SYNTHETIC records drawn (the listed PEER records were not found)".into()]
    } else {
        vec![]
    };
    Figure { file: FIG07.into(), title, caption, svg, notes }.write(dir, setup)
}
