//! Every figure drawn from small in-memory tables and read back as XML: panel and curve
//! counts, legends, axis titles, the reference line at normalised = 1, the β guides, the
//! markers of unconverged and failed points and of the grid's runs, bands, synthetic labels,
//! text sizes and file sizes.

#![allow(clippy::unwrap_used)]

mod common;

use common::*;
use report::figures::{self, Figure};

fn parse(fig: &Figure) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(&fig.svg).unwrap_or_else(|e| panic!("{}: not XML: {e}", fig.file))
}

/// Checks every figure shares: written to disk as returned, readable text, bounded size.
/// With `FDAMP_REPORT_KEEP_SVG=<dir>` the figures are also copied there, to look at.
fn common_checks(fig: &Figure, dir: &std::path::Path) {
    if let Ok(keep) = std::env::var("FDAMP_REPORT_KEEP_SVG") {
        std::fs::create_dir_all(&keep).unwrap();
        std::fs::write(std::path::Path::new(&keep).join(&fig.file), &fig.svg).unwrap();
    }
    let on_disk = std::fs::read_to_string(dir.join(&fig.file)).unwrap();
    assert_eq!(on_disk, fig.svg, "{}: file differs from the returned SVG", fig.file);
    let doc = parse(fig);
    assert!(smallest_font(&doc) >= 12.0, "{}: text smaller than 12 px ({})", fig.file, smallest_font(&doc));
    assert!(fig.svg.len() < 400_000, "{}: {} bytes", fig.file, fig.svg.len());
    for p in panels(&doc) {
        for c in curves(p) {
            assert!(point_count(c) <= 2100, "{}: a curve of {} points", fig.file, point_count(c));
        }
        let declared: usize = p.attribute("data-curves").unwrap().parse().unwrap();
        assert!(legend_labels(p).len() >= declared, "{}: legend shorter than the curves", fig.file);
    }
    assert!(!fig.caption.is_empty() && !fig.title.is_empty());
}

fn attr(p: roxmltree::Node<'_, '_>, name: &str) -> usize {
    p.attribute(name).unwrap().parse().unwrap()
}

#[test]
fn fig03_has_displacement_and_velocity_panels_per_model() {
    let dir = tempfile::tempdir().unwrap();
    let v = validation(&VALIDATION_MODELS, &[]);
    let fig = figures::validation_histories(&v, "ω = 1 rad/s", dir.path()).unwrap();
    assert_eq!(fig.file, "fig03_validation_histories.svg");
    common_checks(&fig, dir.path());
    let doc = parse(&fig);
    let ps = panels(&doc);
    assert_eq!(ps.len(), 2 * VALIDATION_MODELS.len());
    for (i, p) in ps.iter().enumerate() {
        let model = VALIDATION_MODELS[i / 2];
        assert!(panel_title(*p).starts_with(model), "{}", panel_title(*p));
        // the first model alone; the others with the first repeated for comparison
        let n = if i < 2 { 1 } else { 2 };
        assert_eq!(curves(*p).len(), n, "panel {i}");
        assert_eq!(legend_labels(*p).len(), n);
        let t = texts(*p);
        assert!(t.iter().any(|s| s == "time t (s)"));
        let y = if i % 2 == 0 { "displacement u (m)" } else { "velocity u̇ (m/s)" };
        assert!(t.iter().any(|s| s == y), "{t:?}");
        assert!(references(*p).is_empty());
        // 5000 samples thinned to at most 2000 points
        assert!(curves(*p).iter().all(|c| point_count(*c) <= 2002 && point_count(*c) > 1000));
    }
    assert!(texts(doc.root_element()).iter().any(|s| s == "ω = 1 rad/s"), "setup line under the title");
}

#[test]
fn the_energy_figure_has_an_account_and_a_residual_panel_per_model() {
    let dir = tempfile::tempdir().unwrap();
    let drawn = &VALIDATION_MODELS[..3];
    let v = validation(drawn, &["coulomb"]);
    let fig = figures::energy_balance(&v, "ω = 1 rad/s", dir.path()).unwrap();
    assert_eq!(fig.file, "validation_energy.svg");
    common_checks(&fig, dir.path());
    let doc = parse(&fig);
    let ps = panels(&doc);
    assert_eq!(ps.len(), 2 * drawn.len() + 1, "two panels a model, one for the failed");
    for (i, p) in ps.iter().take(2 * drawn.len()).enumerate() {
        assert!(panel_title(*p).starts_with(drawn[i / 2]), "{}", panel_title(*p));
        let labels = legend_labels(*p);
        if i % 2 == 0 {
            assert_eq!(labels, ["input ∫f u̇ dt", "kinetic + strain", "viscous ∫c u̇² dt", "damper"]);
            assert!(texts(*p).iter().any(|s| s == "energy (J)"));
        } else {
            assert_eq!(labels, ["input − (stored + viscous + damper)"]);
            // the fixture's residual grows to 1e-9 × 100 s
            assert!(panel_title(*p).contains("1.0e-7 J"), "{}", panel_title(*p));
        }
        assert!(curves(*p).iter().all(|c| point_count(*c) == 201), "every kept step end drawn");
    }
    assert!(fig.caption.contains("validation/energy.parquet"));
    assert!(fig.notes.iter().any(|n| n.contains("coulomb failed")));
}

#[test]
fn fig03_and_fig04_show_a_failed_model_as_a_message() {
    let dir = tempfile::tempdir().unwrap();
    let v = validation(&["friction_only", "elasto_plastic"], &["damper_assembly"]);
    let fig = figures::validation_histories(&v, "", dir.path()).unwrap();
    let doc = parse(&fig);
    assert_eq!(panels(&doc).len(), 6);
    let msgs: Vec<_> = doc.descendants().filter(|n| n.attribute("class") == Some("message")).collect();
    assert_eq!(msgs.len(), 2);
    assert!(msgs[0].text().unwrap().contains("step size underflow"));
    assert!(fig.notes.iter().any(|n| n.contains("damper_assembly failed")));
    let fig = figures::hysteresis(&v, "", dir.path()).unwrap();
    assert_eq!(panels(&parse(&fig)).len(), 6);
}

#[test]
fn fig04_has_a_hysteresis_and_a_force_velocity_panel_per_model() {
    let dir = tempfile::tempdir().unwrap();
    let v = validation(&VALIDATION_MODELS, &[]);
    let fig = figures::hysteresis(&v, "", dir.path()).unwrap();
    assert_eq!(fig.file, "fig04_hysteresis.svg");
    common_checks(&fig, dir.path());
    let doc = parse(&fig);
    let ps = panels(&doc);
    assert_eq!(ps.len(), 2 * VALIDATION_MODELS.len());
    for (i, p) in ps.iter().enumerate() {
        let (row, col) = (i / VALIDATION_MODELS.len(), i % VALIDATION_MODELS.len());
        assert!(panel_title(*p).starts_with(VALIDATION_MODELS[col]));
        assert_eq!(curves(*p).len(), 1);
        assert_eq!(legend_labels(*p).len(), 1);
        assert!(legend_labels(*p)[0].contains("5000 samples"));
        let t = texts(*p);
        assert!(t.iter().any(|s| s == "damper force (N)"));
        // the staged models' force against the slider's slip velocity (the paper's Coulomb-like
        // curve), the others' against u̇, which is their slip velocity
        let staged = matches!(VALIDATION_MODELS[col], "damper_assembly" | "elasto_plastic");
        let x = match (row, staged) {
            (0, _) => "displacement u (m)",
            (_, true) => "slip velocity u̇_p (m/s)",
            (_, false) => "velocity u̇ (m/s)",
        };
        assert!(t.iter().any(|s| s == x), "{t:?}");
    }
}

#[test]
fn fig05_has_one_curve_per_tau_a_reference_line_and_the_markers() {
    let dir = tempfile::tempdir().unwrap();
    let fr = frequency();
    let fig = figures::freq_response_tau(&fr, &analysis().boundary, 1.0, "A = 1 N", dir.path()).unwrap();
    assert_eq!(fig.file, "fig05_freq_response_tau.svg");
    common_checks(&fig, dir.path());
    let doc = parse(&fig);
    let ps = panels(&doc);
    assert_eq!(ps.len(), 2);
    assert!(panel_title(ps[0]).starts_with("damper_assembly"));
    assert!(panel_title(ps[1]).starts_with("elasto_plastic"));
    for p in &ps {
        // a failed case inside a curve splits it in two
        assert_eq!(curves(*p).len(), FR_TAU.len() + triangles(*p));
        assert_eq!(attr(*p, "data-curves"), FR_TAU.len());
        let labels = legend_labels(*p);
        for t in FR_TAU {
            assert!(labels.contains(&format!("τ = {t}")), "{labels:?}");
        }
        assert!(labels.contains(&"bare frame (= 1)".to_string()));
        let t = texts(*p);
        assert!(t.iter().any(|s| s == "frequency ratio β = λ/ω (−)"));
        assert!(t.iter().any(|s| s == "normalised amplitude (−)"));
        // log axis: 1-2-5 ticks
        for tick in ["0.05", "0.1", "0.2", "0.5", "1", "2", "5", "10"] {
            assert!(t.iter().any(|s| s == tick), "tick {tick} missing: {t:?}");
        }
        let r = references(*p);
        assert_eq!(r.len(), 1);
        assert!(r[0].attribute("stroke-dasharray").is_some());
        assert_eq!(r[0].attribute("y1"), r[0].attribute("y2"));
    }
    // damper_assembly: one unconverged row (τ = 0.1, β index 3), drawn as a ring and explained
    assert_eq!(rings(ps[0]), 1);
    assert_eq!(attr(ps[0], "data-unconverged"), 1);
    assert!(legend_labels(ps[0]).contains(&"not converged".to_string()));
    assert_eq!(triangles(ps[0]), 0);
    // elasto_plastic: one failed case, a triangle on the axis, and the curve has one point less
    assert_eq!(rings(ps[1]), 0);
    assert_eq!(triangles(ps[1]), 1);
    assert!(legend_labels(ps[1]).contains(&"failed (no value)".to_string()));
    // the τ = 0.04 line is broken at the failed β (two pieces, one point missing), not joined across
    let counts: Vec<_> = curves(ps[1]).iter().map(|c| point_count(*c)).collect();
    assert_eq!(counts.len(), FR_TAU.len() + 1, "{counts:?}");
    assert_eq!(counts.iter().sum::<usize>(), FR_TAU.len() * FR_BETA - 1, "{counts:?}");
    assert!(fig.caption.contains("converged = false") && fig.caption.contains("failures.parquet"));
}

#[test]
fn fig05_reference_line_sits_at_normalised_one() {
    let dir = tempfile::tempdir().unwrap();
    let fig = figures::freq_response_tau(&frequency(), &analysis().boundary, 0.5, "", dir.path()).unwrap();
    let doc = parse(&fig);
    let p = panels(&doc)[0];
    let y_ref: f64 = references(p)[0].attribute("y1").unwrap().parse().unwrap();
    // the y tick labelled "1" is drawn at the reference line's height (within a pixel)
    let tick = p
        .descendants()
        .find(|n| {
            n.has_tag_name("text")
                && n.text().map(str::trim) == Some("1")
                && n.attribute("text-anchor") == Some("end")
        })
        .expect("a y tick labelled 1");
    let y_tick: f64 = tick.attribute("y").unwrap().parse().unwrap();
    assert!((y_ref - y_tick).abs() <= 1.5, "reference at {y_ref}, tick 1 at {y_tick}");
}

#[test]
fn fig05_for_a_gamma2_outside_the_grid_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let fig = figures::freq_response_tau(&frequency(), &analysis().boundary, 3.0, "", dir.path()).unwrap();
    let doc = parse(&fig);
    assert!(panels(&doc).iter().all(|p| curves(*p).is_empty()));
    assert_eq!(doc.descendants().filter(|n| n.attribute("class") == Some("message")).count(), 2);
    assert!(fig.notes.iter().any(|n| n.contains("γ² = 3") && n.contains("table γ²: 0.5, 1, 2")));
}

#[test]
fn fig06_compares_the_models_on_a_gamma2_by_tau_grid() {
    let dir = tempfile::tempdir().unwrap();
    let fr = frequency();
    let (g2, tau) = ([0.5, 1.0, 2.0], [0.04, 0.1]);
    let fig = figures::freq_response_models(&fr, &analysis().boundary, &g2, &tau, "", dir.path()).unwrap();
    assert_eq!(fig.file, "fig06_freq_response_models.svg");
    common_checks(&fig, dir.path());
    let doc = parse(&fig);
    let ps = panels(&doc);
    assert_eq!(ps.len(), 6);
    for (i, p) in ps.iter().enumerate() {
        let (g, t) = (g2[i / 2], tau[i % 2]);
        assert_eq!(panel_title(*p), format!("γ² = {g}, τ = {t}"));
        let labels = legend_labels(*p);
        for m in FR_MODELS {
            assert!(labels.contains(&m.to_string()));
        }
        assert_eq!(references(*p).len(), 1);
        // friction_only failed once (recorded for the first γ²): it is missing from every γ²
        let expect_tri = usize::from(t == 0.1) + usize::from(g == 1.0 && t == 0.04);
        assert_eq!(triangles(*p), expect_tri, "panel {i}");
        assert_eq!(
            curves(*p).len(),
            FR_MODELS.len() + expect_tri,
            "panel {i}: failed cases split their line"
        );
        assert_eq!(rings(*p), usize::from(g == 1.0 && t == 0.1), "panel {i}");
    }
}

#[test]
fn fig07_has_a_panel_per_record_and_labels_synthetic_ones() {
    let dir = tempfile::tempdir().unwrap();
    let m = motions();
    let fig = figures::ground_motions(&m, "PGA = 0.36 g", dir.path()).unwrap();
    assert_eq!(fig.file, "fig07_ground_motions.svg");
    common_checks(&fig, dir.path());
    let doc = parse(&fig);
    let ps = panels(&doc);
    assert_eq!(ps.len(), 2);
    let t0 = panel_title(ps[0]);
    assert!(t0.contains("San Fernando") && t0.contains("Pacoima Dam") && t0.contains("164"), "{t0}");
    assert!(t0.contains("×0.295") && !t0.contains("SYNTHETIC"), "{t0}");
    let t1 = panel_title(ps[1]);
    assert!(t1.starts_with("SYNTHETIC SYNTH2_NORTHR_ROCK: seed 1"), "{t1}");
    let title = doc.descendants().find(|n| n.attribute("class") == Some("figure-title")).unwrap();
    assert!(title.text().unwrap().contains("SYNTHETIC"));
    for p in &ps {
        assert_eq!(curves(*p).len(), 1);
        let t = texts(*p);
        assert!(t.iter().any(|s| s == "time t (s)") && t.iter().any(|s| s == "ground accel. (m/s²)"));
    }
    // 8000 samples thinned
    assert!(point_count(curves(ps[1])[0]) <= 2002);
    let n0 = point_count(curves(ps[0])[0]);
    assert!(n0 > 1000 && n0 <= 2002, "{n0}");
}

#[test]
fn spectra_figures_have_a_row_per_record_and_a_column_per_model() {
    let dir = tempfile::tempdir().unwrap();
    let sp = spectra();
    let fig = figures::spectra(&sp, 2, 1.0, "", dir.path()).unwrap();
    assert_eq!(fig.file, "fig10_spectra_gamma2_1.svg");
    common_checks(&fig, dir.path());
    let doc = parse(&fig);
    let ps = panels(&doc);
    assert_eq!(ps.len(), SP_RECORDS.len() * 2);
    for (i, p) in ps.iter().enumerate() {
        let (rec, syn) = SP_RECORDS[i / 2];
        let model = ["damper_assembly", "elasto_plastic"][i % 2];
        let title = panel_title(*p);
        assert!(title.contains(rec) && title.ends_with(model), "{title}");
        assert_eq!(title.starts_with("SYNTHETIC"), syn);
        let split = usize::from(syn && model == "elasto_plastic");
        assert_eq!(curves(*p).len(), SP_TAU.len() + split, "panel {i}");
        assert_eq!(references(*p).len(), 1);
        let t = texts(*p);
        assert!(t.iter().any(|s| s == "period T (s)") && t.iter().any(|s| s == "normalised peak |u| (−)"));
        assert_eq!(triangles(*p), usize::from(syn && model == "elasto_plastic"), "panel {i}");
        assert_eq!(rings(*p), 0);
    }
    let title = doc.descendants().find(|n| n.attribute("class") == Some("figure-title")).unwrap();
    assert!(title.text().unwrap().contains("γ² = 1") && title.text().unwrap().contains("SYNTHETIC"));
}

#[test]
fn spectra_file_names_number_from_eight_and_print_gamma2_shortest() {
    assert_eq!(figures::spectra_file_name(0, 0.25), "fig08_spectra_gamma2_0.25.svg");
    assert_eq!(figures::spectra_file_name(1, 0.5), "fig09_spectra_gamma2_0.5.svg");
    assert_eq!(figures::spectra_file_name(2, 1.0), "fig10_spectra_gamma2_1.svg");
    assert_eq!(figures::spectra_file_name(3, 2.0), "fig11_spectra_gamma2_2.svg");
    assert_eq!(figures::spectra_file_name(4, 0.75), "fig12_spectra_gamma2_0.75.svg");
}

/// Texts of the x ticks of a panel with their x (px): plotters writes them centred.
fn x_ticks(p: roxmltree::Node<'_, '_>) -> Vec<(String, f64)> {
    p.descendants()
        .filter(|n| {
            n.has_tag_name("text")
                && n.attribute("text-anchor") == Some("middle")
                && n.attribute("class").is_none()
        })
        .filter_map(|n| Some((n.text()?.trim().to_string(), n.attribute("x")?.parse().ok()?)))
        .collect()
}

/// Texts of the y ticks of a panel, bottom to top: plotters writes them right-aligned.
fn y_ticks(p: roxmltree::Node<'_, '_>) -> Vec<String> {
    let mut ticks: Vec<(f64, String)> = p
        .descendants()
        .filter(|n| n.has_tag_name("text") && n.attribute("text-anchor") == Some("end"))
        .filter_map(|n| Some((n.attribute("y")?.parse().ok()?, n.text()?.trim().to_string())))
        .filter(|(_, t)| !t.is_empty())
        .collect();
    ticks.sort_by(|a, b| b.0.total_cmp(&a.0));
    ticks.into_iter().map(|(_, t)| t).collect()
}

#[test]
fn fig05_and_fig06_mark_the_beta_boundaries() {
    let dir = tempfile::tempdir().unwrap();
    let (fr, an) = (frequency(), analysis());
    let fig = figures::freq_response_tau(&fr, &an.boundary, 1.0, "", dir.path()).unwrap();
    let doc = parse(&fig);
    for p in panels(&doc) {
        // β = 1, √2, 3 and one exact boundary per τ that has one (τ = 0.14 never slips)
        let v = vertical_guides(p);
        assert_eq!(v.len(), 3 + FR_TAU.len() - 1, "{v:?}");
        let labels = legend_labels(p);
        for l in ["β = 1", "β = √(1+γ²)", "β = 1 + 2γ² (paper's rule)", "exact no-slip β (τ's colour)"]
        {
            assert!(labels.iter().any(|x| x == l), "{labels:?}");
        }
        // the β = 1 guide sits on the tick labelled 1
        let one = x_ticks(p).into_iter().find(|(t, _)| t == "1").expect("tick 1").1;
        assert!(v.iter().any(|x| (x - one).abs() <= 1.5), "{v:?} vs tick 1 at {one}");
    }
    assert!(fig.caption.contains("τ = 0.14: none") && fig.caption.contains("beta_no_slip_exact"));
    let fig =
        figures::freq_response_models(&fr, &an.boundary, &[0.5, 1.0], &[0.04, 0.14], "", dir.path()).unwrap();
    common_checks(&fig, dir.path());
    let doc = parse(&fig);
    for (i, p) in panels(&doc).into_iter().enumerate() {
        assert_eq!(vertical_guides(p).len(), if i % 2 == 0 { 4 } else { 3 }, "panel {i}");
    }
}

#[test]
fn fig01_draws_the_regularised_law_beside_sgn() {
    let dir = tempfile::tempdir().unwrap();
    let fig = figures::friction_law(&[10.0, 100.0, 1000.0, 100.0], 100.0, "", dir.path()).unwrap();
    assert_eq!(fig.file, "fig01_friction_law.svg");
    common_checks(&fig, dir.path());
    let doc = parse(&fig);
    let ps = panels(&doc);
    assert_eq!(ps.len(), 1);
    assert_eq!(curves(ps[0]).len(), 4, "sgn and three α (100 once)");
    let labels = legend_labels(ps[0]);
    assert!(labels[0].starts_with("sgn(v)"));
    assert!(labels.iter().any(|l| l.contains("α = 100 s/m (this study)")), "{labels:?}");
    assert!(texts(ps[0]).iter().any(|t| t == "relative velocity v (m/s)"));
    assert!(fig.svg.len() < 60_000, "{} bytes", fig.svg.len());
}

#[test]
fn the_no_slip_figure_has_a_panel_per_record_and_gamma2_with_the_grid_runs() {
    let dir = tempfile::tempdir().unwrap();
    let (an, sp) = (analysis(), spectra());
    let fig = figures::no_slip_threshold(&an, &sp, &SP_GAMMA2, "PGA 0.36 g", dir.path()).unwrap();
    assert_eq!(fig.file, "analysis_no_slip_threshold.svg");
    common_checks(&fig, dir.path());
    let doc = parse(&fig);
    let ps = panels(&doc);
    assert_eq!(ps.len(), SP_RECORDS.len() * SP_GAMMA2.len());
    let mut markers = 0;
    for (i, p) in ps.iter().enumerate() {
        let (rec, syn) = SP_RECORDS[i / SP_GAMMA2.len()];
        let title = panel_title(*p);
        assert!(title.contains(rec) && title.starts_with("SYNTHETIC") == syn, "{title}");
        assert_eq!(curves(*p).len(), 1, "the τ* line");
        let sets = marker_sets(*p);
        assert_eq!(sets.len(), 2, "slipped and stuck runs: {sets:?}");
        markers += sets.iter().map(|s| s.1).sum::<usize>();
        let labels = legend_labels(*p);
        assert_eq!(labels, ["slipped", "stuck", "τ* (exact)"]);
    }
    // every elasto_plastic run is a marker (none share a pixel here), the failed case has none
    let ep = sp.rows.iter().filter(|r| r.model == "elasto_plastic").count();
    assert_eq!(markers, ep);
    let title = doc.descendants().find(|n| n.attribute("class") == Some("figure-title")).unwrap();
    assert!(title.text().unwrap().contains("SYNTHETIC"));
    assert!(fig.caption.contains("no_slip.parquet") && fig.caption.contains("slip_count"));
    assert!(fig.caption.contains("consistent"));
    assert!(fig.svg.len() < 250_000, "{} bytes", fig.svg.len());
}

#[test]
fn the_optimum_figure_shades_the_band_and_draws_the_ratio() {
    let dir = tempfile::tempdir().unwrap();
    let an = analysis();
    let fig = figures::optimal_slip(&an, &SP_GAMMA2, "", dir.path()).unwrap();
    assert_eq!(fig.file, "analysis_optimal_slip.svg");
    common_checks(&fig, dir.path());
    let doc = parse(&fig);
    let ps = panels(&doc);
    assert_eq!(ps.len(), 2 * SP_RECORDS.len());
    for (i, p) in ps.iter().enumerate() {
        assert_eq!(curves(*p).len(), SP_GAMMA2.len(), "panel {i}: a curve per γ²");
        let bands = of_class(*p, "band");
        if i % 2 == 0 {
            assert!(panel_title(*p).ends_with(": τ_opt"));
            assert_eq!(bands.len(), SP_GAMMA2.len(), "a band per γ²");
            assert!(legend_labels(*p).iter().any(|l| l == "5 % band (shaded)"));
        } else {
            assert!(panel_title(*p).ends_with("τ_opt / τ*"));
            assert!(bands.is_empty());
            assert_eq!(references(*p).len(), 1, "τ_opt = τ*");
        }
        assert_eq!(panel_title(*p).starts_with("SYNTHETIC"), SP_RECORDS[i / 2].1);
    }
    assert!(fig.caption.contains("continuous") && fig.caption.contains("tau_band_lo"));
}

#[test]
fn the_agreement_figure_has_two_series_and_tolerance_guides() {
    let dir = tempfile::tempdir().unwrap();
    let an = analysis();
    let fig = figures::model_agreement(&an, "", dir.path()).unwrap();
    assert_eq!(fig.file, "analysis_model_agreement.svg");
    common_checks(&fig, dir.path());
    let doc = parse(&fig);
    let ps = panels(&doc);
    assert_eq!(ps.len(), 2);
    for (i, p) in ps.iter().enumerate() {
        let sets = marker_sets(*p);
        assert_eq!(sets.len(), 2, "{sets:?}");
        // the log panel: 1 % and 5 %; the signed one: ±1 %, ±5 %
        assert_eq!(horizontal_guides(*p).len(), 2 + 2 * i, "panel {i}");
        let labels = legend_labels(*p);
        assert!(labels.contains(&format!("spectra ({MA_SPECTRA} pairs)")), "{labels:?}");
        assert!(labels.contains(&format!("frequency_response ({MA_FREQUENCY} pairs)")), "{labels:?}");
        assert!(labels.contains(&"±1 %".to_string()) && labels.contains(&"±5 %".to_string()));
        assert!(texts(*p).iter().any(|t| t == "Π_α = α × velocity scale (−)"));
    }
    let off = an.agreement.iter().filter(|r| r.ratio_minus_1.abs() > 0.25).count();
    assert!(
        off > 1 && fig.caption.contains(&format!("({off} pairs beyond it drawn on the edge)")),
        "{}",
        fig.caption
    );
    assert!(fig.caption.contains("spectra Π_α 1–10: 50 % within 1 %"), "{}", fig.caption);
}

#[test]
fn the_dissipation_figure_has_a_panel_per_record_and_a_curve_per_gamma2() {
    let dir = tempfile::tempdir().unwrap();
    let sp = spectra();
    assert_eq!(figures::median_tau(&sp), Some(0.1), "upper middle of [0.02, 0.1]");
    let fig = figures::dissipation_ratio(&sp, None, "", dir.path()).unwrap();
    assert_eq!(fig.file, "analysis_dissipation_ratio.svg");
    common_checks(&fig, dir.path());
    let doc = parse(&fig);
    let ps = panels(&doc);
    assert_eq!(ps.len(), SP_RECORDS.len());
    for (i, p) in ps.iter().enumerate() {
        let title = panel_title(*p);
        assert!(title.ends_with(SP_RECORDS[i].0) && title.starts_with("SYNTHETIC") == SP_RECORDS[i].1);
        assert_eq!(legend_labels(*p).len(), SP_GAMMA2.len());
        assert!(texts(*p).iter().any(|t| t == "E_D / E_I (−)"));
    }
    let title = doc.descendants().find(|n| n.attribute("class") == Some("figure-title")).unwrap();
    assert!(title.text().unwrap().contains("elasto_plastic, τ = 0.1"));
    assert!(fig.caption.contains("median of the grid's τ") && fig.caption.contains("dissipation_ratio"));
    let fig = figures::dissipation_ratio(&sp, Some(0.02), "", dir.path()).unwrap();
    assert!(fig.caption.contains("τ = 0.02 (as configured"), "{}", fig.caption);
}

#[test]
fn the_frame_profiles_have_a_drift_and_an_acceleration_panel_per_building_and_distribution() {
    let dir = tempfile::tempdir().unwrap();
    let fig = figures::frame_profiles(&frames(false), "", dir.path()).unwrap();
    assert_eq!(fig.file, "frames_profiles.svg");
    common_checks(&fig, dir.path());
    let doc = parse(&fig);
    let ps = panels(&doc);
    assert_eq!(ps.len(), 2 * BLD_BUILDINGS.len() * BLD_DISTRIBUTIONS.len());
    let mut i = 0;
    for (b, n) in BLD_BUILDINGS {
        for d in BLD_DISTRIBUTIONS {
            for what in ["peak storey drift", "peak floor acceleration"] {
                let p = ps[i];
                assert_eq!(panel_title(p), format!("{b}, {d}: {what}"));
                let cs = curves(p);
                assert_eq!(cs.len(), 1 + BLD_TAU.len(), "{b} {d} {what}: bare and one per τ");
                for c in cs {
                    assert_eq!(point_count(c), n, "a point per storey");
                }
                let labels = legend_labels(p);
                assert_eq!(labels[0], "bare frame");
                assert!(labels.iter().any(|l| l == "τ = 0.05"), "{labels:?}");
                let storeys: Vec<String> = (1..=n).map(|k| k.to_string()).collect();
                assert_eq!(y_ticks(p), storeys, "{b} {d} {what}: a tick per storey, no fractions");
                i += 1;
            }
        }
    }
    assert!(fig.notes.is_empty(), "{:?}", fig.notes);
    assert!(fig.caption.contains("mean over the records (A, B)"), "{}", fig.caption);
}

#[test]
fn the_frame_profiles_say_when_a_mean_lacks_a_record() {
    let dir = tempfile::tempdir().unwrap();
    let fig = figures::frame_profiles(&frames(true), "", dir.path()).unwrap();
    assert!(fig.notes.iter().any(|n| n.contains("τ = 0.1: mean over 1 of 2 records")), "{:?}", fig.notes);
}

#[test]
fn the_slip_load_figure_has_a_curve_per_distribution_and_each_records_optimum() {
    let dir = tempfile::tempdir().unwrap();
    let fig = figures::frame_slip_load(&frames(false), "", dir.path()).unwrap();
    assert_eq!(fig.file, "frames_slip_load.svg");
    common_checks(&fig, dir.path());
    let doc = parse(&fig);
    let ps = panels(&doc);
    assert_eq!(ps.len(), 2 * BLD_BUILDINGS.len());
    for (i, p) in ps.iter().enumerate() {
        let what = if i % 2 == 0 { "roof displacement" } else { "base shear" };
        assert_eq!(panel_title(*p), format!("{}: {what}", BLD_BUILDINGS[i / 2].0));
        let lines = curves(*p);
        assert_eq!(lines.len(), BLD_DISTRIBUTIONS.len(), "a mean curve per distribution");
        for c in lines {
            assert_eq!(point_count(c), BLD_TAU.len(), "a point per grid τ");
        }
        let marks = marker_sets(*p);
        assert_eq!(marks.len(), BLD_DISTRIBUTIONS.len(), "optimum markers per distribution");
        assert!(marks.iter().all(|(_, n)| *n == BLD_RECORDS.len()), "one per record: {marks:?}");
        assert_eq!(references(*p).len(), 1, "the bare frame at 1");
    }
    assert!(fig.caption.contains("frames/optimum.parquet"));
}
