//! Stage `report`: every figure of the paper as SVG and `report.html`, from the tables of the
//! other stages. The drawing is the `report` crate's; this module reads the tables, states the
//! parameters each figure came from, and gathers the provenance. All files are written flat
//! into the stage directory (the stage commit hashes its top-level files only).

use super::Outcome;
use anyhow::{Context, Result};
use pipeline::workspace::GitRevision;
use pipeline::{Manifest, Plan, Stage};
use report::data::{Analysis, Frames, FrequencyResponse, Motions, Spectra, Validation};
use report::figures::{self, Figure};
use report::page::{self, PageInput, Provenance, StageInfo};
use serde_json::json;
use std::path::Path;

/// `friction_only rodas4, damper_assembly rodas4, …`: the pairs the table's rows name, in
/// order of first appearance (the stage's defaults are the numerics' policy; the rows say
/// what ran).
fn integrators<'a>(pairs: impl Iterator<Item = (&'a str, &'a str)>) -> String {
    let mut seen: Vec<(&str, &str)> = Vec::new();
    for p in pairs {
        if !seen.contains(&p) {
            seen.push(p);
        }
    }
    seen.iter().map(|(m, i)| format!("{m} {i}")).collect::<Vec<_>>().join(", ")
}

/// The first `n` records (in the motions table's order) for the figures with a row per record,
/// and the line the figures' setup gains when that is not all of them.
fn first_records(motions: &Motions, spectra: &Spectra, n: usize) -> (Motions, Spectra, String) {
    let total = motions.records.len();
    if total <= n {
        return (motions.clone(), spectra.clone(), String::new());
    }
    let keep: Vec<&str> = motions.records.iter().take(n).map(|r| r.record.as_str()).collect();
    let m = Motions { records: motions.records.iter().take(n).cloned().collect() };
    let s = Spectra {
        rows: spectra.rows.iter().filter(|r| keep.contains(&r.record.as_str())).cloned().collect(),
        failures: spectra.failures.clone(),
    };
    let line = format!(
        "; records 1–{n} of {total} drawn ([report] figure_records), every record is in the tables \
         (motions/summary.parquet, spectra/spectra.parquet)"
    );
    (m, s, line)
}

/// The tables the report draws from, as the upstream stages wrote them.
struct Tables {
    motions: Motions,
    validation: Validation,
    frequency: FrequencyResponse,
    spectra: Spectra,
    analysis: Analysis,
    frames: Frames,
}

impl Tables {
    fn read(results: &Path) -> Result<Self> {
        let dir = |s: Stage| results.join(s.name());
        let read_err = |s: Stage| format!("reading the output of stage {s}");
        Ok(Self {
            motions: Motions::read(&dir(Stage::Motions)).with_context(|| read_err(Stage::Motions))?,
            validation: Validation::read(&dir(Stage::Validation))
                .with_context(|| read_err(Stage::Validation))?,
            frequency: FrequencyResponse::read(&dir(Stage::FrequencyResponse))
                .with_context(|| read_err(Stage::FrequencyResponse))?,
            spectra: Spectra::read(&dir(Stage::Spectra)).with_context(|| read_err(Stage::Spectra))?,
            analysis: Analysis::read(&dir(Stage::Analysis)).with_context(|| read_err(Stage::Analysis))?,
            frames: Frames::read(&dir(Stage::Frames)).with_context(|| read_err(Stage::Frames))?,
        })
    }
}

/// The regularisation constants of Fig. 1, s/m (the study's α is added when it is not one).
const FIG01_ALPHAS: [f64; 3] = [10.0, 100.0, 1000.0];

/// The analysis tables restricted to the records drawn (`keep`; all when empty).
fn analysis_for(a: &Analysis, drawn: &Motions) -> Analysis {
    let keep = |r: &str| drawn.records.iter().any(|m| m.record == r);
    Analysis {
        no_slip: a.no_slip.iter().filter(|r| keep(&r.record)).cloned().collect(),
        optimal: a.optimal.iter().filter(|r| keep(&r.record)).cloned().collect(),
        ..a.clone()
    }
}

/// Every figure, each with the line of parameters it came from.
fn draw_figures(plan: &Plan, t: &Tables, out: &Path) -> Result<Vec<Figure>> {
    let (drawn_motions, drawn_spectra, shown) =
        first_records(&t.motions, &t.spectra, plan.report.figure_records);
    let ph = &plan.physics;
    let v = &plan.validation;
    let fr = &plan.frequency_response;
    let rp = &plan.report;
    let physics = format!("m = {} kg, ξ = {}, α = {} s/m", ph.mass_kg, ph.xi, ph.alpha_s_per_m);
    let validation_setup = format!(
        "ω = {} rad/s, {physics}, f_s = {} N, γ² = {}, f(t) = {} sin({} t) N, 0–{} s",
        v.omega_rad_s, v.slip_force_n, v.gamma2, v.force_amplitude_n, v.forcing_rad_s, v.t_end_s
    );
    let frequency_setup = format!(
        "f(t) = {} sin({} t) N, ω = λ/β, {physics}, f_s = τ m g (g = {} m/s²); {}",
        fr.force_amplitude_n,
        fr.forcing_rad_s,
        ph.g_mps2,
        integrators(t.frequency.rows.iter().map(|r| (r.model.as_str(), r.integrator.as_str())))
    );
    let spectra_setup = format!(
        "records scaled to {} g PGA; {physics}, f_s = τ m g; {}{shown}",
        plan.motions.target_pga_g,
        integrators(t.spectra.rows.iter().map(|r| (r.model.as_str(), r.integrator.as_str())))
    );
    let motions_setup = format!("every record scaled to PGA = {} g{shown}", plan.motions.target_pga_g);

    let mut alphas = FIG01_ALPHAS.to_vec();
    alphas.push(ph.alpha_s_per_m);
    let boundary = &t.analysis.boundary;
    let mut figs: Vec<Figure> = vec![
        figures::friction_law(&alphas, ph.alpha_s_per_m, "", out)?,
        figures::validation_histories(&t.validation, &validation_setup, out)?,
        figures::hysteresis(&t.validation, &validation_setup, out)?,
        figures::energy_balance(&t.validation, &validation_setup, out)?,
        figures::freq_response_tau(&t.frequency, boundary, rp.fig05_gamma2, &frequency_setup, out)?,
        figures::freq_response_models(
            &t.frequency,
            boundary,
            &rp.fig06_gamma2,
            &rp.fig06_tau,
            &frequency_setup,
            out,
        )?,
        figures::ground_motions(&drawn_motions, &motions_setup, out)?,
    ];
    for (i, &g) in rp.spectra_gamma2.iter().enumerate() {
        figs.push(figures::spectra(&drawn_spectra, i, g, &spectra_setup, out)?);
    }
    let drawn_analysis = analysis_for(&t.analysis, &drawn_motions);
    let agreement_setup = format!("{physics}; spectra and frequency_response grids, every row");
    figs.extend([
        figures::no_slip_threshold(&drawn_analysis, &drawn_spectra, &rp.spectra_gamma2, &spectra_setup, out)?,
        figures::optimal_slip(&drawn_analysis, &rp.spectra_gamma2, &spectra_setup, out)?,
        figures::model_agreement(&t.analysis, &agreement_setup, out)?,
        figures::dissipation_ratio(&drawn_spectra, None, &spectra_setup, out)?,
    ]);
    let frames_setup = frames_setup(plan, &t.frames);
    figs.extend([
        figures::frame_profiles(&t.frames, &frames_setup, out)?,
        figures::frame_slip_load(&t.frames, &frames_setup, out)?,
    ]);
    Ok(figs)
}

/// The shear buildings' parameters line: each building's periods and the damping.
fn frames_setup(plan: &Plan, fr: &Frames) -> String {
    let f = &plan.frames;
    let periods: Vec<String> = fr
        .periods
        .iter()
        .map(|(b, p)| {
            let shown: Vec<String> = p.iter().take(3).map(|t| format!("{t:.3}")).collect();
            let more = if p.len() > 3 { ", …" } else { "" };
            format!("{b}: T = {}{more} s", shown.join(", "))
        })
        .collect();
    format!(
        "records scaled to {} g PGA; {}; Rayleigh ξ = {} at modes {} and {}; the optimum's band {} %",
        plan.motions.target_pga_g,
        periods.join("; "),
        f.xi,
        f.rayleigh_modes.0,
        f.rayleigh_modes.1,
        f.optimum_band * 100.0
    )
}

/// The figures' notes, each once, in order.
fn figure_notes(figs: &[Figure]) -> Vec<String> {
    let mut notes: Vec<String> = Vec::new();
    for n in figs.iter().flat_map(|f| &f.notes) {
        if !notes.contains(n) {
            notes.push(n.clone());
        }
    }
    notes
}

/// What the upstream stages' manifests say about their runs.
fn upstream_stages(results: &Path) -> Result<Vec<StageInfo>> {
    let mut stages = Vec::new();
    for s in Stage::Report.upstream() {
        let m = Manifest::read(results, *s)?.with_context(|| format!("stage {s} has no manifest"))?;
        stages.push(StageInfo {
            stage: m.stage,
            fingerprint: m.fingerprint,
            started_utc: m.started_utc,
            wall_s: m.wall_s,
            synthetic: m.synthetic,
            inputs: m.inputs.into_iter().map(|f| (f.path, f.sha256)).collect(),
            notes: m.notes,
        });
    }
    Ok(stages)
}

/// The page's provenance: revision, configuration (hashed as its resolved parameters), time.
fn provenance(plan: &Plan, params: &serde_json::Value, git: &GitRevision) -> Provenance {
    let git_status = match git {
        GitRevision::Known { changes, .. } => changes.clone(),
        GitRevision::Unknown(_) => vec!["unknown".into()],
    };
    Provenance {
        git_revision: git.to_string(),
        git_status,
        config_path: plan.config_path.display().to_string(),
        config_hash: pipeline::sha256_hex(params.to_string().as_bytes()),
        generated_utc: pipeline::time::now_utc(),
        program_version: format!("fdamp {}", env!("CARGO_PKG_VERSION")),
    }
}

pub fn run(plan: &Plan, results: &Path, out: &Path, git: &GitRevision) -> Result<Outcome> {
    let t = Tables::read(results)?;
    let figs = draw_figures(plan, &t, out)?;
    let mut notes = figure_notes(&figs);
    let stages = upstream_stages(results)?;
    let synthetic = stages.iter().any(|s| s.synthetic)
        || t.motions.synthetic()
        || t.spectra.synthetic()
        || t.frames.synthetic();
    let params = pipeline::all_params(plan);
    let provenance = provenance(plan, &params, git);
    let params_json = serde_json::to_string_pretty(&params)?;
    let html = page::write(
        &PageInput {
            provenance: &provenance,
            stages: &stages,
            motions: &t.motions,
            validation: &t.validation,
            frequency: &t.frequency,
            spectra: &t.spectra,
            analysis: &t.analysis,
            frames: &t.frames,
            figures: &figs,
            notes: &notes,
            params_json: &params_json,
        },
        &out.join("report.html"),
    )?;
    if synthetic {
        notes.push(
            "Fig. 7, the spectra, the analysis and the shear-building figures are drawn from SYNTHETIC records"
                .into(),
        );
    }
    let sizes: serde_json::Map<String, serde_json::Value> =
        figs.iter().map(|f| (f.file.clone(), json!(f.svg.len()))).collect();
    eprintln!("report: {} figures and report.html ({} KB)", figs.len(), html.len() / 1024);
    Ok(Outcome {
        synthetic,
        notes,
        summary: json!({ "figures": figs.iter().map(|f| f.file.clone()).collect::<Vec<_>>(),
                         "svg_bytes": sizes, "html_bytes": html.len(),
                         "config_hash": provenance.config_hash, "git_revision": provenance.git_revision }),
    })
}
