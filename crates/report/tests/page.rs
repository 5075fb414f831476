//! `report.html`: every figure inline, captions, provenance, headline numbers, notes; and no
//! resource fetched from anywhere (it must open offline as one file).

#![allow(clippy::unwrap_used)]

mod common;

use common::*;
use report::figures::{self, Figure};
use report::page::{self, PageInput, Provenance, StageInfo};

fn all_figures(dir: &std::path::Path) -> Vec<Figure> {
    let v = validation(&VALIDATION_MODELS, &[]);
    let fr = frequency();
    let sp = spectra();
    let an = analysis();
    let mut figs = vec![
        figures::validation_histories(&v, "setup", dir).unwrap(),
        figures::hysteresis(&v, "setup", dir).unwrap(),
        figures::friction_law(&[10.0, 100.0], 100.0, "", dir).unwrap(),
        figures::freq_response_tau(&fr, &an.boundary, 1.0, "setup", dir).unwrap(),
        figures::freq_response_models(&fr, &an.boundary, &[0.5, 1.0], &[0.04, 0.1], "setup", dir).unwrap(),
        figures::ground_motions(&motions(), "setup", dir).unwrap(),
    ];
    for (i, g) in SP_GAMMA2.iter().enumerate() {
        figs.push(figures::spectra(&sp, i, *g, "setup", dir).unwrap());
    }
    figs.push(figures::no_slip_threshold(&an, &sp, &SP_GAMMA2, "setup", dir).unwrap());
    figs.push(figures::optimal_slip(&an, &SP_GAMMA2, "setup", dir).unwrap());
    figs.push(figures::model_agreement(&an, "setup", dir).unwrap());
    figs.push(figures::dissipation_ratio(&sp, None, "setup", dir).unwrap());
    figs.push(figures::frame_profiles(&frames(false), "setup", dir).unwrap());
    figs.push(figures::frame_slip_load(&frames(false), "setup", dir).unwrap());
    figs
}

fn page_html(dir: &std::path::Path) -> (String, Vec<Figure>) {
    let figs = all_figures(dir);
    let prov = Provenance {
        git_revision: "abc1234".into(),
        git_status: vec![" M crates/report/src/page.rs".into()],
        config_path: "pipeline.toml".into(),
        config_hash: "f".repeat(64),
        generated_utc: "2026-12-12T10:00:00Z".into(),
        program_version: "fdamp 0.1.0".into(),
    };
    let stages = vec![
        StageInfo {
            stage: "motions".into(),
            fingerprint: "0123".into(),
            started_utc: "2026-12-12T09:00:00Z".into(),
            wall_s: 0.1,
            synthetic: true,
            inputs: vec![("ground_motions/RSN77_SFERN_PUL164.AT2".into(), "ab12".into())],
            notes: vec![
                "3 of 4 listed records are not in ground_motions: RSN1050_NORTHR_PAC175.AT2, …".into(),
            ],
        },
        StageInfo {
            stage: "frequency_response".into(),
            notes: vec!["1 rows hit the cycle cap before a steady state (converged = false)".into()],
            ..StageInfo::default()
        },
    ];
    let (m, v, fr, sp, an) =
        (motions(), validation(&VALIDATION_MODELS, &[]), frequency(), spectra(), analysis());
    let bld = frames(false);
    let input = PageInput {
        provenance: &prov,
        stages: &stages,
        motions: &m,
        validation: &v,
        frequency: &fr,
        spectra: &sp,
        analysis: &an,
        frames: &bld,
        figures: &figs,
        notes: &["Fig. 5: a note of the report".to_string()],
        params_json: "{\n  \"report\": {}\n}",
    };
    let html = page::write(&input, &dir.join("report.html")).unwrap();
    assert_eq!(std::fs::read_to_string(dir.join("report.html")).unwrap(), html);
    (html, figs)
}

#[test]
fn the_page_holds_every_figure_inline_with_its_caption() {
    let dir = tempfile::tempdir().unwrap();
    let (html, figs) = page_html(dir.path());
    assert_eq!(html.matches("<svg").count(), figs.len());
    for f in &figs {
        let id = page::figure_id(f);
        assert!(html.contains(&format!("<figure id=\"{id}\">")), "{id}");
        // the figure's own content is there, not a reference to its file
        let title = f.svg.lines().find(|l| l.contains("class=\"figure-title\"")).unwrap();
        assert!(html.contains(title), "{id}: figure title line missing");
        assert!(html.contains(&format!("[{}]", f.file)));
        let caption_start: String = f.caption.chars().take(40).collect();
        assert!(
            html.contains(&caption_start.replace('&', "&amp;").replace('\'', "&apos;")),
            "{id}: caption missing"
        );
    }
    assert!(!html.contains("<img") && !html.contains("<object") && !html.contains("<iframe"));
}

#[test]
fn the_page_tabulates_each_buildings_optimum_slip_load() {
    let dir = tempfile::tempdir().unwrap();
    let (html, _) = page_html(dir.path());
    let start = html.find("Shear buildings: optimum slip load").expect("the frames table");
    let table = &html[start..start + html[start..].find("</table>").unwrap()];
    let rows = table.matches("<tr><td>").count();
    assert_eq!(rows, BLD_RECORDS.len() * BLD_BUILDINGS.len() * BLD_DISTRIBUTIONS.len());
    // record B of building "three", uniform: τ_opt = 0.08 + 0.01, τ* = 0.4, ratios 0.6 and 0.7, to
    // three significant digits
    assert!(
        table.contains(
            "<tr><td>three</td><td>uniform</td><td class=\"num\">1</td><td>B</td><td class=\"num\">0.400</td>\
             <td class=\"num\">0.0900</td><td class=\"num\">0.600</td><td class=\"num\">0.700</td></tr>"
        ),
        "{table}"
    );
}

#[test]
fn the_page_fetches_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let (html, _) = page_html(dir.path());
    assert!(!html.contains("http://") && !html.contains("https://"), "a URL in the page");
    assert!(!html.contains("src="), "a src attribute");
    assert!(!html.contains("<script") && !html.contains("<link") && !html.contains("@import"));
    assert!(!html.contains("url("), "a CSS url()");
    // the only links are anchors inside the page
    for (i, _) in html.match_indices("href=\"") {
        let target = &html[i + 6..];
        assert!(target.starts_with('#'), "href to {}", &target[..target.len().min(40)]);
    }
}

#[test]
fn the_page_states_provenance_headlines_and_notes() {
    let dir = tempfile::tempdir().unwrap();
    let (html, _) = page_html(dir.path());
    for needle in [
        "abc1234",
        "1 uncommitted changes",
        &"f".repeat(64),
        "2026-12-12T10:00:00Z",
        "ground_motions/RSN77_SFERN_PUL164.AT2",
        "<b>SYNTHETIC</b>",
        "3 of 4 listed records are not in ground_motions",
        "converged = false",
        "Fig. 5: a note of the report",
        "Headline numbers",
        "largest reduction",
    ] {
        assert!(html.contains(needle), "missing: {needle}");
    }
    assert!(html.contains("class=\"synthetic\""), "the synthetic banner");
    for m in VALIDATION_MODELS {
        assert!(html.contains(&format!("<tr><td>{m}</td>")), "validation row of {m}");
    }
}

#[test]
fn headlines_pick_the_extremes_and_leave_out_unconverged_rows() {
    let fr = frequency();
    let h = page::frequency_headlines(&fr);
    assert_eq!(h.len(), FR_GAMMA2.len() * FR_MODELS.len());
    for x in &h {
        let rows: Vec<_> = fr
            .rows
            .iter()
            .filter(|r| r.model == x.model && r.gamma2 == x.gamma2 && r.converged)
            .map(|r| r.normalized)
            .collect();
        assert_eq!(x.min.value, rows.iter().copied().fold(f64::INFINITY, f64::min));
        assert_eq!(x.max.value, rows.iter().copied().fold(f64::NEG_INFINITY, f64::max));
        assert!(x.min.at.starts_with("β = "), "{}", x.min.at);
        let expect_out = usize::from(x.model == "damper_assembly" && x.gamma2 == 1.0);
        assert_eq!(x.left_out, expect_out);
    }
    let s = page::spectra_headlines(&spectra());
    assert_eq!(s.len(), SP_GAMMA2.len() * 2);
    assert!(s.iter().all(|x| x.min.value <= x.max.value && x.max.at.contains("T = ")));
}

#[test]
fn the_page_opens_with_the_claims_and_colours_their_verdicts() {
    let dir = tempfile::tempdir().unwrap();
    let (html, _) = page_html(dir.path());
    let claims = html.find("<h2 id=\"claims\">What the paper found, checked</h2>").expect("claims section");
    for later in ["<nav>", "id=\"provenance\"", "id=\"headlines\"", "<figure"] {
        assert!(claims < html.find(later).unwrap(), "the claims come before {later}");
    }
    for (id, verdict, fails) in CLAIMS {
        let row_at = html.find(&format!("<tr id=\"claim-{id}\">")).unwrap_or_else(|| panic!("row {id}"));
        let row = &html[row_at..row_at + html[row_at..].find("</tr>").unwrap()];
        let class = match verdict {
            "holds" => "holds",
            "holds with a qualification" => "qualified",
            _ => "fails",
        };
        assert!(row.contains(&format!("<td class=\"verdict {class}\">{verdict}</td>")), "{row}");
        let shown = if fails.is_empty() {
            "—".to_string()
        } else {
            fails.replace('&', "&amp;").replace('<', "&lt;")
        };
        assert!(row.contains(&shown), "{row}");
    }
    assert!(html.contains("&lt;insignificant&gt;"), "claim text escaped");
    assert!(html.contains("Of 3 claims: 1 hold, 1 hold with a qualification, 1 do not hold."));
    assert!(html.contains("measured on SYNTHETIC records"));
}
