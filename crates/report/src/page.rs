//! `report.html`: one self-contained page (inline CSS, inline SVG; no script, font, stylesheet
//! or image is fetched, so it opens offline as a single file) with every figure and its
//! caption, the run's provenance, a table of headline numbers and the stages' notes. It opens
//! with the paper's claims as the `analysis` stage checked them (`claims.parquet`), each with
//! its verdict.

use crate::ReportError;
use crate::data::{
    Analysis, Frames, FrequencyResponse, Motions, Spectra, Validation, Verdict, distinct, same,
};
use crate::figures::{Figure, esc};
use std::fmt::Write as _;
use std::path::Path;

/// Where and when the results were made.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Provenance {
    /// `git rev-parse --short HEAD`, or `unknown`.
    pub git_revision: String,
    /// `git status --porcelain` lines (empty: a clean tree), or `["unknown"]`.
    pub git_status: Vec<String>,
    /// The configuration file as given.
    pub config_path: String,
    /// SHA-256 of the resolved parameters (canonical JSON), hex.
    pub config_hash: String,
    /// When the page was made, UTC, ISO 8601.
    pub generated_utc: String,
    /// Version of the program that made it.
    pub program_version: String,
}

/// One upstream stage as its manifest describes it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StageInfo {
    /// Stage name.
    pub stage: String,
    /// Its fingerprint.
    pub fingerprint: String,
    /// Start time, UTC.
    pub started_utc: String,
    /// Wall time, s.
    pub wall_s: f64,
    /// Computed from synthetic records.
    pub synthetic: bool,
    /// Input files (path, sha256).
    pub inputs: Vec<(String, String)>,
    /// The manifest's notes.
    pub notes: Vec<String>,
}

/// Everything the page shows.
#[derive(Clone, Copy, Debug)]
pub struct PageInput<'a> {
    /// Provenance.
    pub provenance: &'a Provenance,
    /// Upstream stages, in pipeline order.
    pub stages: &'a [StageInfo],
    /// Stage `motions`.
    pub motions: &'a Motions,
    /// Stage `validation`.
    pub validation: &'a Validation,
    /// Stage `frequency_response`.
    pub frequency: &'a FrequencyResponse,
    /// Stage `spectra`.
    pub spectra: &'a Spectra,
    /// Stage `analysis`.
    pub analysis: &'a Analysis,
    /// Stage `frames`.
    pub frames: &'a Frames,
    /// The figures, in order.
    pub figures: &'a [Figure],
    /// The report's own notes (slices without rows, …).
    pub notes: &'a [String],
    /// The resolved parameters, pretty JSON.
    pub params_json: &'a str,
}

/// An extreme of the normalised response and where it occurs.
#[derive(Clone, Debug, PartialEq)]
pub struct Extreme {
    /// The value.
    pub value: f64,
    /// Where: `β = 1, τ = 0.14` or `RSN77…, T = 1 s, τ = 0.02`.
    pub at: String,
}

/// Smallest (largest reduction) and largest (largest amplification) normalised response of one
/// model for one γ².
#[derive(Clone, Debug, PartialEq)]
pub struct Headline {
    /// γ².
    pub gamma2: f64,
    /// Model.
    pub model: String,
    /// min normalized.
    pub min: Extreme,
    /// max normalized.
    pub max: Extreme,
    /// Rows considered.
    pub rows: usize,
    /// Rows left out (not converged).
    pub left_out: usize,
}

fn num(v: f64) -> String {
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn sig(v: f64, digits: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-3..5).contains(&mag) {
        return format!("{v:.*e}", digits.saturating_sub(1));
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{v:.decimals$}")
}

fn extremes<'r, R: 'r>(
    rows: impl IntoIterator<Item = &'r R>,
    value: impl Fn(&R) -> f64,
    at: impl Fn(&R) -> String,
) -> Option<(Extreme, Extreme)> {
    let (mut lo, mut hi): (Option<&R>, Option<&R>) = (None, None);
    for r in rows {
        let v = value(r);
        if !v.is_finite() {
            continue;
        }
        if lo.is_none_or(|l| v < value(l)) {
            lo = Some(r);
        }
        if hi.is_none_or(|h| v > value(h)) {
            hi = Some(r);
        }
    }
    let (lo, hi) = (lo?, hi?);
    Some((Extreme { value: value(lo), at: at(lo) }, Extreme { value: value(hi), at: at(hi) }))
}

/// Per γ² and model: extremes of the frequency response over its converged rows.
pub fn frequency_headlines(fr: &FrequencyResponse) -> Vec<Headline> {
    let mut out = Vec::new();
    let mut gammas = distinct(fr.rows.iter().map(|r| r.gamma2));
    gammas.sort_by(f64::total_cmp);
    for g in gammas {
        for m in distinct(fr.rows.iter().map(|r| r.model.clone())) {
            let all: Vec<_> = fr.rows.iter().filter(|r| r.model == m && same(r.gamma2, g)).collect();
            let ok: Vec<_> = all.iter().copied().filter(|r| r.converged).collect();
            if let Some((min, max)) = extremes(
                ok.iter().copied(),
                |r| r.normalized,
                |r| format!("β = {}, τ = {}", sig(r.beta, 3), num(r.tau)),
            ) {
                out.push(Headline {
                    gamma2: g,
                    model: m,
                    min,
                    max,
                    rows: ok.len(),
                    left_out: all.len() - ok.len(),
                });
            }
        }
    }
    out
}

/// Per γ² and model: extremes of the spectra over every record, τ and period.
pub fn spectra_headlines(sp: &Spectra) -> Vec<Headline> {
    let mut out = Vec::new();
    let mut gammas = distinct(sp.rows.iter().map(|r| r.gamma2));
    gammas.sort_by(f64::total_cmp);
    for g in gammas {
        for m in distinct(sp.rows.iter().map(|r| r.model.clone())) {
            let rows: Vec<_> = sp.rows.iter().filter(|r| r.model == m && same(r.gamma2, g)).collect();
            if let Some((min, max)) = extremes(
                rows.iter().copied(),
                |r| r.normalized,
                |r| format!("{}, T = {} s, τ = {}", r.record, sig(r.period_s, 3), num(r.tau)),
            ) {
                out.push(Headline { gamma2: g, model: m, min, max, rows: rows.len(), left_out: 0 });
            }
        }
    }
    out
}

/// The SVG document as an inline element: no XML namespace attribute (HTML puts `<svg>` in
/// the SVG namespace itself), so the page holds no URL at all.
fn inline_svg(svg: &str) -> String {
    let s = svg.trim_start();
    let s = s.strip_prefix("<?xml").and_then(|r| r.split_once("?>")).map_or(s, |(_, r)| r.trim_start());
    s.replacen(r#" xmlns="http://www.w3.org/2000/svg""#, "", 1)
}

/// Id of a figure's anchor: its file name without `.svg`.
pub fn figure_id(f: &Figure) -> String {
    f.file.trim_end_matches(".svg").to_string()
}

const CSS: &str = "
body { font-family: sans-serif; max-width: 1700px; margin: 1.5em auto; padding: 0 1em; color: #111; line-height: 1.4; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: .2em; margin-top: 1.8em; }
table { border-collapse: collapse; margin: .6em 0; font-size: .92em; }
th, td { border: 1px solid #ccc; padding: .25em .55em; text-align: left; vertical-align: top; }
th { background: #f2f2f2; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
code, .hash { font-family: monospace; font-size: .92em; }
td.hash, td code { word-break: break-all; }
td.hash { min-width: 12em; }
.synthetic { background: #fde8e8; border: 2px solid #b00000; color: #800000; padding: .6em 1em; font-weight: bold; }
figure { margin: 2em 0; border-top: 1px solid #ddd; padding-top: 1em; }
figure svg { max-width: 100%; height: auto; display: block; margin: 0 auto; }
figcaption { margin-top: .6em; font-size: .95em; }
nav ol { columns: 2; }
table.claims td { max-width: 38em; } table.claims td.verdict { font-weight: bold; white-space: nowrap; }
td.holds { background: #e3f4e1; color: #14591b; } td.qualified { background: #fff3d6; color: #7a4d00; }
td.fails { background: #fde8e8; color: #8a0000; }
pre { background: #f7f7f7; padding: .8em; overflow-x: auto; font-size: .85em; }
";

/// The page as HTML text.
pub fn render(p: &PageInput<'_>) -> String {
    let mut h = String::with_capacity(p.figures.iter().map(|f| f.svg.len()).sum::<usize>() + 64 * 1024);
    let synthetic = p.motions.synthetic() || p.spectra.synthetic() || p.stages.iter().any(|s| s.synthetic);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>fdamp report{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n",
        if synthetic { " (SYNTHETIC records)" } else { "" }
    );
    h.push_str(
        "<h1>Friction damper assembly on an SDOF frame: a reproduction</h1>\n\
         <p>Reproduction of D. Patankar and M. Shrikhande, <i>Modeling considerations of friction damper \
         assembly for seismic analysis</i> (IIT Roorkee). Every number on this page is read from the \
         pipeline's tables under <code>results/</code>; each caption names its table.</p>\n",
    );
    if synthetic {
        h.push_str(
            "<p class=\"synthetic\">SYNTHETIC ground motions: the listed PEER records were not found, so \
             Fig. 7, the spectra (Figs 8 onwards), the analysis figures and the spectra claims are computed \
             from synthetic stand-in records, not the paper's.</p>\n",
        );
    }
    claims(&mut h, p.analysis, synthetic);
    h.push_str("<nav><h2>Contents</h2><ol>\n<li><a href=\"#claims\">What the paper found, checked</a></li>\n<li><a href=\"#provenance\">Provenance</a></li>\n<li><a href=\"#headlines\">Headline numbers</a></li>\n");
    for f in p.figures {
        let _ = writeln!(h, "<li><a href=\"#{}\">{}</a></li>", figure_id(f), esc(&f.title));
    }
    h.push_str("<li><a href=\"#notes\">Notes</a></li>\n<li><a href=\"#parameters\">Resolved parameters</a></li>\n</ol></nav>\n");

    provenance(&mut h, p);
    headlines(&mut h, p);

    h.push_str("<h2 id=\"figures\">Figures</h2>\n");
    for f in p.figures {
        let _ = write!(
            h,
            "<figure id=\"{}\">\n{}\n<figcaption><b>{}</b>. {} <span class=\"hash\">[{}]</span></figcaption>\n</figure>\n",
            figure_id(f),
            inline_svg(&f.svg),
            esc(&f.title),
            esc(&f.caption),
            esc(&f.file)
        );
    }

    h.push_str("<h2 id=\"notes\">Notes</h2>\n");
    let mut any = false;
    h.push_str("<ul>\n");
    for s in p.stages {
        for n in &s.notes {
            any = true;
            let _ = writeln!(h, "<li><b>{}</b>: {}</li>", esc(&s.stage), esc(n.trim()));
        }
    }
    for n in p.notes {
        any = true;
        let _ = writeln!(h, "<li><b>report</b>: {}</li>", esc(n));
    }
    if !any {
        h.push_str("<li>No stage reported missing records, failed cases or unconverged rows.</li>\n");
    }
    h.push_str("</ul>\n");
    let _ = write!(
        h,
        "<h2 id=\"parameters\">Resolved parameters</h2>\n<details><summary>All tables of the resolved \
         configuration (their SHA-256 is the config hash above)</summary>\n<pre>{}</pre>\n</details>\n",
        esc(p.params_json)
    );
    h.push_str("</body>\n</html>\n");
    h
}

/// CSS class and text of a verdict cell.
fn verdict_cell(v: Verdict) -> &'static str {
    match v {
        Verdict::Holds => "holds",
        Verdict::Qualified => "qualified",
        Verdict::DoesNotHold => "fails",
        Verdict::Other => "other",
    }
}

/// The first section: every claim of `claims.parquet` with what was measured and its verdict.
fn claims(h: &mut String, a: &Analysis, synthetic: bool) {
    let count = |v: Verdict| a.claims.iter().filter(|c| c.verdict() == v).count();
    let _ = write!(
        h,
        "<h2 id=\"claims\">What the paper found, checked</h2>\n<p>Each quantitative claim of the paper, what the \
         full grids measure for it and a verdict (analysis/claims.parquet). A claim made for all cases <b>holds</b> \
         when at least 95 % of the cases it covers behave as stated, <b>holds with a qualification</b> from 50 %, \
         and <b>does not hold</b> below. Of {} claims: {} hold, {} hold with a qualification, {} do not hold.{}</p>\n",
        a.claims.len(),
        count(Verdict::Holds),
        count(Verdict::Qualified),
        count(Verdict::DoesNotHold),
        if synthetic {
            " <b>The spectra claims are measured on SYNTHETIC records, not the paper's.</b>"
        } else {
            ""
        }
    );
    h.push_str(
        "<table class=\"claims\">\n<tr><th>claim</th><th>section</th><th>measured</th><th>verdict</th>\
         <th>where it fails</th></tr>\n",
    );
    for c in &a.claims {
        let _ = writeln!(
            h,
            "<tr id=\"claim-{}\"><td>{}</td><td>{}</td><td>{}</td><td class=\"verdict {}\">{}</td><td>{}</td></tr>",
            esc(&c.id),
            esc(&c.claim),
            esc(&c.section),
            esc(&c.measured),
            verdict_cell(c.verdict()),
            esc(&c.verdict),
            if c.fails_where.trim().is_empty() { "—".to_string() } else { esc(&c.fails_where) }
        );
    }
    if a.claims.is_empty() {
        h.push_str("<tr><td colspan=\"5\">analysis/claims.parquet has no rows</td></tr>\n");
    }
    h.push_str("</table>\n");
}

fn provenance(h: &mut String, p: &PageInput<'_>) {
    let v = p.provenance;
    let status = if v.git_status.is_empty() {
        "clean".to_string()
    } else if v.git_status == ["unknown"] {
        "unknown".to_string()
    } else {
        format!(
            "<details><summary>{} uncommitted changes</summary><pre>{}</pre></details>",
            v.git_status.len(),
            esc(&v.git_status.join("\n"))
        )
    };
    let _ = write!(
        h,
        "<h2 id=\"provenance\">Provenance</h2>\n<table>\n\
         <tr><th>git revision</th><td><code>{}</code>; working tree: {}</td></tr>\n\
         <tr><th>configuration</th><td><code>{}</code></td></tr>\n\
         <tr><th>config hash (SHA-256 of the resolved parameters)</th><td class=\"hash\">{}</td></tr>\n\
         <tr><th>generated (UTC)</th><td>{}</td></tr>\n\
         <tr><th>program</th><td>{}</td></tr>\n</table>\n",
        esc(&v.git_revision),
        status,
        esc(&v.config_path),
        esc(&v.config_hash),
        esc(&v.generated_utc),
        esc(&v.program_version)
    );
    h.push_str(
        "<h3>Ground-motion records</h3>\n<table>\n<tr><th>record</th><th>source file</th><th>SHA-256</th>\
         <th>synthetic</th><th>event line</th><th>samples</th><th>dt (s)</th><th>PGA read (g)</th>\
         <th>scale factor</th></tr>\n",
    );
    for r in &p.motions.records {
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td><code>{}</code></td><td class=\"hash\">{}</td><td>{}</td><td>{}</td>\
             <td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
            esc(&r.record),
            esc(&r.source_file),
            esc(&r.sha256),
            if r.synthetic { "<b>SYNTHETIC</b>" } else { "no" },
            esc(&r.event),
            r.npts,
            num(r.dt_s),
            sig(r.pga_g, 4),
            sig(r.scale_factor, 4)
        );
    }
    h.push_str("</table>\n<h3>Stages</h3>\n<table>\n<tr><th>stage</th><th>fingerprint</th><th>started (UTC)</th><th>wall (s)</th><th>synthetic</th><th>input files (SHA-256)</th></tr>\n");
    for s in p.stages {
        let inputs: Vec<String> = s
            .inputs
            .iter()
            .map(|(f, sha)| format!("<code>{}</code> <span class=\"hash\">{}</span>", esc(f), esc(sha)))
            .collect();
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td class=\"hash\">{}</td><td>{}</td><td class=\"num\">{:.2}</td><td>{}</td><td>{}</td></tr>",
            esc(&s.stage),
            esc(&s.fingerprint),
            esc(&s.started_utc),
            s.wall_s,
            if s.synthetic { "<b>yes</b>" } else { "no" },
            if inputs.is_empty() { "none".into() } else { inputs.join("<br>") }
        );
    }
    h.push_str("</table>\n");
}

fn headlines(h: &mut String, p: &PageInput<'_>) {
    h.push_str(
        "<h2 id=\"headlines\">Headline numbers</h2>\n<h3>Validation case (validation/summary.parquet)</h3>\n\
         <table>\n<tr><th>model</th><th>integrator</th><th>peak |u| (m)</th><th>at t (s)</th>\
         <th>max |damper force| (N)</th><th>accumulated slip (m)</th><th>dissipated energy (J)</th>\
         <th>input energy (J)</th><th>energy residual</th><th>steps</th></tr>\n",
    );
    for m in &p.validation.models {
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>\
             <td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{:.1e}</td><td class=\"num\">{}</td></tr>",
            esc(&m.model),
            esc(&m.integrator),
            sig(m.peak_disp_m, 4),
            sig(m.peak_time_s, 4),
            sig(m.max_damper_force_n, 4),
            sig(m.accumulated_slip_m, 4),
            sig(m.dissipated_energy_j, 4),
            sig(m.input_energy_j, 4),
            m.energy_residual,
            m.steps
        );
    }
    for f in &p.validation.failures {
        let _ = writeln!(h, "<tr><td colspan=\"10\">failed: {}: {}</td></tr>", esc(&f.case), esc(&f.error));
    }
    h.push_str("</table>\n");
    headline_table(
        h,
        "Frequency response (frequency_response/response.parquet): largest reduction (min normalized) \
         and largest amplification (max normalized), over converged rows",
        &frequency_headlines(p.frequency),
    );
    headline_table(
        h,
        "Response spectra (spectra/spectra.parquet): min and max normalized over every record, τ and period",
        &spectra_headlines(p.spectra),
    );
    frames_optimum_table(h, p.frames);
}

/// The shear buildings' optimum slip load per record, building, γ² and distribution.
fn frames_optimum_table(h: &mut String, fr: &Frames) {
    h.push_str(
        "<h3>Shear buildings: optimum slip load of elasto_plastic dampers (frames/optimum.parquet)</h3>\n\
         <table>\n<tr><th>building</th><th>slip distribution</th><th>γ²</th><th>record</th>\
         <th>τ* (no slip above)</th><th>τ_opt (least roof displacement)</th><th>roof displacement / bare</th>\
         <th>base shear / bare</th></tr>\n",
    );
    for o in &fr.optimum {
        let floor = if o.at_search_floor { " (at the search's floor τ*/1000)" } else { "" };
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td>{}</td><td class=\"num\">{}</td>\
             <td class=\"num\">{}{floor}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
            esc(&o.building),
            esc(&o.slip_distribution),
            num(o.gamma2),
            esc(&o.record),
            sig(o.tau_star, 3),
            sig(o.tau_opt, 3),
            sig(o.roof_disp_ratio_at_opt, 3),
            sig(o.base_shear_ratio_at_opt, 3),
        );
    }
    if fr.optimum.is_empty() {
        h.push_str("<tr><td colspan=\"8\">no rows (no frames stage, or every search failed)</td></tr>\n");
    }
    h.push_str("</table>\n");
}

fn headline_table(h: &mut String, title: &str, rows: &[Headline]) {
    let _ = write!(
        h,
        "<h3>{}</h3>\n<table>\n<tr><th>γ²</th><th>model</th><th>min normalized</th><th>where</th>\
         <th>max normalized</th><th>where</th><th>rows</th></tr>\n",
        esc(title)
    );
    for r in rows {
        let left_out =
            if r.left_out > 0 { format!(" ({} not converged, left out)", r.left_out) } else { String::new() };
        let _ = writeln!(
            h,
            "<tr><td class=\"num\">{}</td><td>{}</td><td class=\"num\">{}</td><td>{}</td><td class=\"num\">{}</td><td>{}</td><td class=\"num\">{}{}</td></tr>",
            num(r.gamma2),
            esc(&r.model),
            sig(r.min.value, 3),
            esc(&r.min.at),
            sig(r.max.value, 3),
            esc(&r.max.at),
            r.rows,
            left_out
        );
    }
    if rows.is_empty() {
        h.push_str("<tr><td colspan=\"7\">no rows</td></tr>\n");
    }
    h.push_str("</table>\n");
}

/// Render the page and write it to `path`; returns the HTML.
pub fn write(p: &PageInput<'_>, path: &Path) -> Result<String, ReportError> {
    let html = render(p);
    std::fs::write(path, html.as_bytes()).map_err(|source| ReportError::Io { path: path.into(), source })?;
    Ok(html)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_with_significant_digits() {
        assert_eq!(sig(0.0123456, 3), "0.0123");
        assert_eq!(sig(12.3456, 3), "12.3");
        assert_eq!(sig(1.5e-7, 2), "1.5e-7");
        assert_eq!(num(0.10000000000000001), "0.1");
    }

    #[test]
    fn inline_svg_drops_the_namespace_url() {
        let s = inline_svg(
            "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"1\"></svg>",
        );
        assert_eq!(s, "<svg width=\"1\"></svg>");
    }
}
