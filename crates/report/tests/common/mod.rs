//! Small synthetic tables, built in memory, in the stages' column layout; and SVG inspection
//! helpers shared by the tests.

#![allow(dead_code, clippy::unwrap_used)]

use report::data::{Analysis, AnalysisTables, FailedCase, FrequencyResponse, Motions, Spectra, Validation};
use tables::{Column, Table};

fn f(v: Vec<f64>) -> Column {
    Column::F64(v)
}
fn s(v: Vec<&str>) -> Column {
    Column::Str(v.into_iter().map(String::from).collect())
}

pub const VALIDATION_MODELS: [&str; 4] = ["friction_only", "damper_assembly", "elasto_plastic", "coulomb"];
/// Samples per validation history (more than the 2000 drawn, to exercise the thinning).
pub const HISTORY_POINTS: usize = 5000;

pub fn validation(models: &[&str], failed: &[&str]) -> Validation {
    let n = models.len();
    let summary = Table::new()
        .with("model", s(models.to_vec()))
        .and_then(|t| t.with("integrator", s(vec!["rodas4"; n])))
        .and_then(|t| t.with("peak_disp_m", f((0..n).map(|i| 1.0 + 0.01 * i as f64).collect())))
        .and_then(|t| t.with("peak_time_s", f(vec![20.0; n])))
        .and_then(|t| t.with("max_damper_force_n", f(vec![0.4; n])))
        .and_then(|t| t.with("accumulated_slip_m", f(vec![12.0; n])))
        .and_then(|t| t.with("dissipated_energy_j", f(vec![4.8; n])))
        .and_then(|t| t.with("input_energy_j", f(vec![5.0; n])))
        .and_then(|t| t.with("energy_residual", f(vec![1e-7; n])))
        .and_then(|t| t.with("steps", Column::I64(vec![1000; n])))
        .and_then(|t| t.with("rhs_evals", Column::I64(vec![6000; n])))
        .unwrap();
    let mut cols: [Vec<f64>; 6] = Default::default();
    let mut model = Vec::new();
    for (k, m) in models.iter().enumerate() {
        for i in 0..HISTORY_POINTS {
            let t = 100.0 * i as f64 / (HISTORY_POINTS - 1) as f64;
            let u = (0.4 * t).sin() * (1.0 + 0.01 * k as f64);
            let v = 0.4 * (0.4 * t).cos();
            let force = 0.4 * (20.0 * v).atan() * 2.0 / std::f64::consts::PI;
            model.push(*m);
            for (c, x) in cols.iter_mut().zip([t, u, v, force, u - force / 100.0, 0.01 * t]) {
                c.push(x);
            }
        }
    }
    let [t, u, v, fo, sl, e] = cols;
    let hist = Table::new()
        .with("model", s(model))
        .and_then(|x| x.with("t_s", f(t)))
        .and_then(|x| x.with("disp_m", f(u)))
        .and_then(|x| x.with("vel_mps", f(v.clone())))
        .and_then(|x| x.with("damper_force_n", f(fo)))
        .and_then(|x| x.with("slip_disp_m", f(sl)))
        .and_then(|x| x.with("slip_vel_mps", f(v.clone())))
        .and_then(|x| x.with("dissipated_energy_j", f(e)))
        .unwrap();
    let failures = failed
        .iter()
        .enumerate()
        .map(|(i, m)| {
            FailedCase::new(i as i64, &format!("model {m}, integrator rk4"), "step size underflow at t = 3")
        })
        .collect();
    // an energy account that closes up to a small drift
    let mut e: [Vec<f64>; 7] = Default::default();
    let mut model = Vec::new();
    for m in models {
        for i in 0..=200 {
            let t = 0.5 * i as f64;
            let (input, viscous, damper) = (0.12 * t, 0.02 * t, 0.095 * t);
            let (kinetic, strain) = (0.002 * (1.0 + (0.8 * t).cos()), 0.003 * (1.0 - (0.8 * t).cos()));
            let residual = 1e-9 * t;
            let stored = kinetic + strain;
            model.push(*m);
            let row = [t, input + stored + residual, kinetic, strain, viscous, damper, residual];
            for (c, x) in e.iter_mut().zip(row) {
                c.push(x);
            }
        }
    }
    let [t, input, kinetic, strain, viscous, damper, residual] = e;
    let energy = Table::new()
        .with("model", s(model))
        .and_then(|x| x.with("t_s", f(t)))
        .and_then(|x| x.with("input_energy_j", f(input)))
        .and_then(|x| x.with("kinetic_energy_j", f(kinetic)))
        .and_then(|x| x.with("strain_energy_j", f(strain)))
        .and_then(|x| x.with("viscous_energy_j", f(viscous)))
        .and_then(|x| x.with("damper_energy_j", f(damper)))
        .and_then(|x| x.with("residual_energy_j", f(residual)))
        .unwrap();
    Validation::from_tables(&summary, &hist, &energy, failures).unwrap()
}

pub const FR_MODELS: [&str; 3] = ["friction_only", "damper_assembly", "elasto_plastic"];
pub const FR_GAMMA2: [f64; 3] = [0.5, 1.0, 2.0];
pub const FR_TAU: [f64; 3] = [0.04, 0.1, 0.14];
pub const FR_BETA: usize = 12;

pub fn beta(i: usize) -> f64 {
    0.05 * (200f64).powf(i as f64 / (FR_BETA - 1) as f64)
}

/// A frequency response with: one unconverged row (damper_assembly, γ² = 1, τ = 0.1, β index 3),
/// one failed elasto_plastic case (γ² = 1, τ = 0.04, β index 7, no row), one failed
/// friction_only case recorded for the first γ² only (τ = 0.1, β index 9, no rows for any γ²).
pub fn frequency() -> FrequencyResponse {
    let (mut m, mut i, mut g, mut t, mut b, mut n, mut sl, mut c) =
        (vec![], vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
    for model in FR_MODELS {
        for &gamma2 in &FR_GAMMA2 {
            for &tau in &FR_TAU {
                for k in 0..FR_BETA {
                    if model == "elasto_plastic" && gamma2 == 1.0 && tau == 0.04 && k == 7 {
                        continue;
                    }
                    if model == "friction_only" && tau == 0.1 && k == 9 {
                        continue;
                    }
                    let be = beta(k);
                    let peak = (1.0 + gamma2).sqrt();
                    let v = 1.0 - 0.8 * (-((be.ln()).powi(2)) * 8.0).exp() * tau / 0.14
                        + 0.9 * (-((be / peak).ln().powi(2)) * 10.0).exp();
                    m.push(model);
                    i.push(if model == "elasto_plastic" { "exact" } else { "rodas4" });
                    g.push(gamma2);
                    t.push(tau);
                    b.push(be);
                    n.push(v);
                    sl.push(true);
                    c.push(!(model == "damper_assembly" && gamma2 == 1.0 && tau == 0.1 && k == 3));
                }
            }
        }
    }
    let table = Table::new()
        .with("model", s(m))
        .and_then(|x| x.with("integrator", s(i)))
        .and_then(|x| x.with("gamma2", f(g)))
        .and_then(|x| x.with("tau", f(t)))
        .and_then(|x| x.with("beta", f(b)))
        .and_then(|x| x.with("normalized", f(n)))
        .and_then(|x| x.with("slipped", Column::Bool(sl)))
        .and_then(|x| x.with("converged", Column::Bool(c)))
        .unwrap();
    let failures = vec![
        FailedCase::new(
            40,
            &format!("model elasto_plastic, gamma2 1, tau 0.04, beta {}", beta(7)),
            "step size underflow",
        ),
        FailedCase::new(
            9,
            &format!("model friction_only, gamma2 0.5, tau 0.1, beta {}", beta(9)),
            "diverged",
        ),
    ];
    FrequencyResponse::from_tables(&table, failures).unwrap()
}

pub const SP_RECORDS: [(&str, bool); 2] = [("RSN77_SFERN_PUL164", false), ("SYNTH2_NORTHR_ROCK", true)];
pub const SP_GAMMA2: [f64; 2] = [0.25, 1.0];
pub const SP_TAU: [f64; 2] = [0.02, 0.1];
pub const SP_PERIODS: [f64; 6] = [0.05, 0.1, 0.25, 0.5, 1.0, 5.0];

/// Spectra with one failed case: SYNTH2_NORTHR_ROCK, elasto_plastic, γ² = 1, τ = 0.1, T = 0.5 s.
pub fn spectra() -> Spectra {
    let (mut r, mut sy, mut m, mut i, mut g, mut t, mut p, mut n, mut sc, mut dr) =
        (vec![], vec![], vec![], vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
    for (rec, syn) in SP_RECORDS {
        for model in ["damper_assembly", "elasto_plastic"] {
            for &gamma2 in &SP_GAMMA2 {
                for &tau in &SP_TAU {
                    for &period in &SP_PERIODS {
                        if syn && model == "elasto_plastic" && gamma2 == 1.0 && tau == 0.1 && period == 0.5 {
                            continue;
                        }
                        r.push(rec);
                        sy.push(syn);
                        m.push(model);
                        i.push("exact");
                        g.push(gamma2);
                        t.push(tau);
                        p.push(period);
                        n.push(0.6 + 0.3 * (period * 3.0).sin() + tau);
                        // slips below tau_star(record, gamma2, period) (see analysis())
                        sc.push(if tau < tau_star(gamma2, period) { 3 } else { 0 });
                        dr.push(0.5 * gamma2 / (1.0 + gamma2) * (1.0 - (-period).exp()));
                    }
                }
            }
        }
    }
    let table = Table::new()
        .with("record", s(r))
        .and_then(|x| x.with("synthetic", Column::Bool(sy)))
        .and_then(|x| x.with("model", s(m)))
        .and_then(|x| x.with("integrator", s(i)))
        .and_then(|x| x.with("gamma2", f(g)))
        .and_then(|x| x.with("tau", f(t)))
        .and_then(|x| x.with("period_s", f(p)))
        .and_then(|x| x.with("normalized", f(n)))
        .and_then(|x| x.with("slip_count", Column::I64(sc)))
        .and_then(|x| x.with("dissipation_ratio", f(dr)))
        .unwrap();
    let failures = vec![FailedCase::new(
        77,
        "record SYNTH2_NORTHR_ROCK, model elasto_plastic, gamma2 1, tau 0.1, period 0.5 s",
        "diverged",
    )];
    Spectra::from_tables(&table, failures).unwrap()
}

/// The synthetic tables' no-slip threshold: τ* = γ²/(1+γ²) · 0.2/T^0.5 (a made-up PSA).
pub fn tau_star(gamma2: f64, period: f64) -> f64 {
    gamma2 / (1.0 + gamma2) * 0.2 / period.sqrt()
}

/// Rows of model_agreement: spectra pairs then frequency-response pairs.
pub const MA_SPECTRA: usize = 40;
pub const MA_FREQUENCY: usize = 60;

/// The claims of `analysis()`: one of each verdict.
pub const CLAIMS: [(&str, &str, &str); 3] = [
    ("tau_effect_beta", "holds", ""),
    ("models_identical", "holds with a qualification", "Π_α < 10: 40 % of pairs beyond 5 %"),
    ("gamma2_insensitive", "does not hold", "γ² = 1 → 2 changes the peak by 12 % at T < 0.3 s"),
];

/// The analysis tables matching `spectra()` (records, γ², periods) and `frequency()` (γ², τ):
/// no-slip thresholds [`tau_star`] (consistent everywhere), boundaries (none for τ = 0.14),
/// optima at half of τ*, model agreement pairs, and [`CLAIMS`].
pub fn analysis() -> Analysis {
    let (mut rec, mut syn, mut g, mut p, mut ts, mut psa, mut sl, mut st, mut c) =
        (vec![], vec![], vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
    for (r, s) in SP_RECORDS {
        for &gamma2 in &SP_GAMMA2 {
            for &period in &SP_PERIODS {
                let star = tau_star(gamma2, period);
                rec.push(r);
                syn.push(s);
                g.push(gamma2);
                p.push(period);
                ts.push(star);
                psa.push(star * (1.0 + gamma2) / gamma2);
                sl.push(SP_TAU.iter().copied().filter(|&t| t < star).reduce(f64::max));
                st.push(SP_TAU.iter().copied().filter(|&t| t >= star).reduce(f64::min));
                c.push(true);
            }
        }
    }
    let no_slip = Table::new()
        .with("record", s(rec.clone()))
        .and_then(|x| x.with("synthetic", Column::Bool(syn)))
        .and_then(|x| x.with("gamma2", f(g.clone())))
        .and_then(|x| x.with("period_s", f(p.clone())))
        .and_then(|x| x.with("tau_star", f(ts.clone())))
        .and_then(|x| x.with("psa_stiffened_g", f(psa)))
        .and_then(|x| x.with("tau_slipped_max_grid", Column::OptF64(sl)))
        .and_then(|x| x.with("tau_stuck_min_grid", Column::OptF64(st)))
        .and_then(|x| x.with("consistent", Column::Bool(c)))
        .unwrap();
    let (mut bg, mut bt, mut ex) = (vec![], vec![], vec![]);
    for &gamma2 in &FR_GAMMA2 {
        for &tau in &FR_TAU {
            bg.push(gamma2);
            bt.push(tau);
            ex.push((tau < 0.14).then(|| (1.0 + gamma2).sqrt() * (1.0 + 0.1 / tau)));
        }
    }
    let n = bg.len();
    let boundary = Table::new()
        .with("gamma2", f(bg.clone()))
        .and_then(|x| x.with("tau", f(bt)))
        .and_then(|x| x.with("beta_no_slip_exact", Column::OptF64(ex)))
        .and_then(|x| x.with("beta_rule_paper", f(bg.iter().map(|g| 1.0 + 2.0 * g).collect())))
        .and_then(|x| x.with("beta_no_slip_grid", Column::OptF64(vec![None; n])))
        .and_then(|x| x.with("beta_peak_grid", Column::OptF64(vec![Some(1.2); n])))
        .and_then(|x| x.with("sqrt_1_plus_gamma2", f(bg.iter().map(|g| (1.0 + g).sqrt()).collect())))
        .unwrap();
    let k = ts.len();
    let mut models = vec!["elasto_plastic"; k];
    models.extend(vec!["damper_assembly"; k]);
    let mut methods = vec!["continuous"; k];
    methods.extend(vec!["grid"; k]);
    let twice = |v: &[f64]| v.iter().chain(v).copied().collect::<Vec<f64>>();
    let opt: Vec<f64> = ts.iter().map(|t| 0.5 * t).collect();
    let optimal = Table::new()
        .with("record", s(rec.iter().chain(&rec).copied().collect()))
        .and_then(|x| x.with("model", s(models)))
        .and_then(|x| x.with("gamma2", f(twice(&g))))
        .and_then(|x| x.with("period_s", f(twice(&p))))
        .and_then(|x| x.with("tau_opt", f(twice(&opt))))
        .and_then(|x| x.with("normalized_at_opt", f(vec![0.6; 2 * k])))
        .and_then(|x| x.with("tau_star", f(twice(&ts))))
        .and_then(|x| x.with("tau_opt_over_tau_star", f(vec![0.5; 2 * k])))
        .and_then(|x| x.with("tau_band_lo", f(twice(&opt).iter().map(|t| 0.7 * t).collect())))
        .and_then(|x| x.with("tau_band_hi", f(twice(&opt).iter().map(|t| 1.5 * t).collect())))
        .and_then(|x| x.with("method", s(methods)))
        .unwrap();
    let m = MA_SPECTRA + MA_FREQUENCY;
    let study: Vec<&str> =
        (0..m).map(|i| if i < MA_SPECTRA { "spectra" } else { "frequency_response" }).collect();
    let pi: Vec<f64> = (0..m).map(|i| 0.5 * 1.2f64.powi(i as i32 % 50)).collect();
    // 1/Π_α: large at small Π_α; one pair far off (drawn on the edge)
    let ratio: Vec<f64> = (0..m)
        .map(|i| if i == 3 { 0.8 } else { 0.3 / pi[i] * if i % 2 == 0 { 1.0 } else { -1.0 } })
        .collect();
    let agreement = Table::new()
        .with("study", s(study))
        .and_then(|x| {
            x.with("record", s((0..m).map(|i| if i < MA_SPECTRA { SP_RECORDS[0].0 } else { "" }).collect()))
        })
        .and_then(|x| x.with("gamma2", f(vec![1.0; m])))
        .and_then(|x| x.with("tau", f(vec![0.1; m])))
        .and_then(|x| {
            x.with("period_s", Column::OptF64((0..m).map(|i| (i < MA_SPECTRA).then_some(1.0)).collect()))
        })
        .and_then(|x| {
            x.with("beta", Column::OptF64((0..m).map(|i| (i >= MA_SPECTRA).then_some(1.0)).collect()))
        })
        .and_then(|x| x.with("pi_alpha", f(pi)))
        .and_then(|x| x.with("assembly_over_elasto_plastic_minus_1", f(ratio)))
        .unwrap();
    let summary = Table::new()
        .with("study", s(vec!["spectra", "frequency_response"]))
        .and_then(|x| x.with("pi_alpha_decade_lo", f(vec![1.0, 10.0])))
        .and_then(|x| x.with("pi_alpha_decade_hi", f(vec![10.0, 100.0])))
        .and_then(|x| x.with("rows", Column::I64(vec![20, 30])))
        .and_then(|x| x.with("share_within_1pct", f(vec![0.5, 0.9])))
        .and_then(|x| x.with("share_within_5pct", f(vec![0.8, 1.0])))
        .and_then(|x| x.with("share_within_10pct", f(vec![0.9, 1.0])))
        .unwrap();
    let claims = Table::new()
        .with("id", s(CLAIMS.iter().map(|c| c.0).collect()))
        .and_then(|x| {
            x.with("section", s(vec!["Frequency response", "Response spectra", "Response spectra"]))
        })
        .and_then(|x| {
            x.with(
                "claim",
                s(vec![
                    "τ has no effect for β > 1 + 2γ²",
                    "both models almost identical",
                    "γ² > 2 & <insignificant>",
                ]),
            )
        })
        .and_then(|x| x.with("measured", s(vec!["96 % of rows", "70 % within 5 %", "30 % within 5 %"])))
        .and_then(|x| x.with("verdict", s(CLAIMS.iter().map(|c| c.1).collect())))
        .and_then(|x| x.with("fails_where", s(CLAIMS.iter().map(|c| c.2).collect())))
        .unwrap();
    Analysis::from_tables(&AnalysisTables {
        no_slip: &no_slip,
        boundary: &boundary,
        optimal: &optimal,
        agreement: &agreement,
        agreement_summary: &summary,
        claims: &claims,
    })
    .unwrap()
}

/// Two records: a real one of 3000 samples and a synthetic one of 8000 (thinned when drawn).
pub fn motions() -> Motions {
    let recs = [("RSN77_SFERN_PUL164", 3000usize, 0.01, false), ("SYNTH2_NORTHR_ROCK", 8000, 0.005, true)];
    let summary = Table::new()
        .with("record", s(recs.iter().map(|r| r.0).collect()))
        .and_then(|x| {
            x.with("source_file", s(vec!["ground_motions/RSN77_SFERN_PUL164.AT2", "synthetic:SYNTH2.AT2"]))
        })
        .and_then(|x| x.with("sha256", s(vec!["ab12", "cd34"])))
        .and_then(|x| {
            x.with(
                "event",
                s(vec![
                    "San Fernando, 2/9/1971, Pacoima Dam (upper left abut), 164",
                    "SYNTH2_NORTHR_ROCK, seed 1",
                ]),
            )
        })
        .and_then(|x| x.with("npts", Column::I64(recs.iter().map(|r| r.1 as i64).collect())))
        .and_then(|x| x.with("dt_s", f(recs.iter().map(|r| r.2).collect())))
        .and_then(|x| x.with("duration_s", f(recs.iter().map(|r| r.1 as f64 * r.2).collect())))
        .and_then(|x| x.with("pga_g", f(vec![1.22, 0.43])))
        .and_then(|x| x.with("peak_time_s", f(vec![7.7, 3.0])))
        .and_then(|x| x.with("scale_factor", f(vec![0.295, 0.837])))
        .and_then(|x| x.with("synthetic", Column::Bool(recs.iter().map(|r| r.3).collect())))
        .unwrap();
    let (mut r, mut t, mut a) = (vec![], vec![], vec![]);
    for (name, n, dt, _) in recs {
        for i in 0..n {
            r.push(name);
            t.push(i as f64 * dt);
            a.push(3.5 * (i as f64 * 0.37).sin() * (-(i as f64 * dt - 5.0).powi(2) / 20.0).exp());
        }
    }
    let series = Table::new()
        .with("record", s(r))
        .and_then(|x| x.with("t_s", f(t)))
        .and_then(|x| x.with("accel_mps2", f(a)))
        .unwrap();
    Motions::from_tables(&summary, &series).unwrap()
}

// ---------------------------------------------------------------------------------- SVG

/// A figure's panels (`<g class="panel">`).
pub fn panels<'a>(doc: &'a roxmltree::Document<'a>) -> Vec<roxmltree::Node<'a, 'a>> {
    doc.descendants().filter(|n| n.has_tag_name("g") && n.attribute("class") == Some("panel")).collect()
}

fn in_legend(n: roxmltree::Node<'_, '_>) -> bool {
    n.ancestors().any(|a| a.attribute("class") == Some("legend"))
}

/// Axis, tick and frame lines are this colour; data curves never are.
pub const AXIS: &str = "#3C3C3C";

/// Data curves (polylines not in the legend and not axis lines) of a panel.
pub fn curves<'a>(panel: roxmltree::Node<'a, 'a>) -> Vec<roxmltree::Node<'a, 'a>> {
    panel
        .descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") != Some(AXIS) && !in_legend(*n))
        .collect()
}

/// Points of a polyline.
pub fn point_count(polyline: roxmltree::Node<'_, '_>) -> usize {
    polyline.attribute("points").unwrap_or("").split_whitespace().count()
}

/// Legend labels of a panel.
pub fn legend_labels(panel: roxmltree::Node<'_, '_>) -> Vec<String> {
    panel
        .descendants()
        .filter(|n| n.attribute("class") == Some("legend"))
        .flat_map(|l| l.descendants().filter(|n| n.has_tag_name("text")))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

/// Unconverged markers (hollow circles) of a panel, outside its legend.
pub fn rings(panel: roxmltree::Node<'_, '_>) -> usize {
    panel
        .descendants()
        .filter(|n| n.has_tag_name("circle") && n.attribute("fill") == Some("none") && !in_legend(*n))
        .count()
}

/// Failed-case markers (filled triangles) of a panel, outside its legend.
pub fn triangles(panel: roxmltree::Node<'_, '_>) -> usize {
    panel
        .descendants()
        .filter(|n| n.has_tag_name("polygon") && n.attribute("class") != Some("band") && !in_legend(*n))
        .count()
}

/// Elements of a class in a panel, outside its legend.
pub fn of_class<'a>(panel: roxmltree::Node<'a, 'a>, class: &str) -> Vec<roxmltree::Node<'a, 'a>> {
    panel.descendants().filter(|n| n.attribute("class") == Some(class) && !in_legend(*n)).collect()
}

/// Marker paths of a panel (`<path class="points">`) with their colour and point count.
pub fn marker_sets(panel: roxmltree::Node<'_, '_>) -> Vec<(String, usize)> {
    of_class(panel, "points")
        .into_iter()
        .map(|n| {
            (
                n.attribute("stroke").unwrap_or("").to_string(),
                n.attribute("data-points").unwrap().parse().unwrap(),
            )
        })
        .collect()
}

/// x of the vertical guides of a panel, px.
pub fn vertical_guides(panel: roxmltree::Node<'_, '_>) -> Vec<f64> {
    of_class(panel, "guide")
        .into_iter()
        .filter(|n| n.attribute("x1") == n.attribute("x2"))
        .map(|n| n.attribute("x1").unwrap().parse().unwrap())
        .collect()
}

/// y of the horizontal guides of a panel, px.
pub fn horizontal_guides(panel: roxmltree::Node<'_, '_>) -> Vec<f64> {
    of_class(panel, "guide")
        .into_iter()
        .filter(|n| n.attribute("y1") == n.attribute("y2"))
        .map(|n| n.attribute("y1").unwrap().parse().unwrap())
        .collect()
}

/// Dashed reference lines of a panel.
pub fn references<'a>(panel: roxmltree::Node<'a, 'a>) -> Vec<roxmltree::Node<'a, 'a>> {
    panel.descendants().filter(|n| n.attribute("class") == Some("reference")).collect()
}

/// Every text of a node, trimmed.
pub fn texts(node: roxmltree::Node<'_, '_>) -> Vec<String> {
    node.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

/// The title of a panel (its `panel-title` lines joined).
pub fn panel_title(panel: roxmltree::Node<'_, '_>) -> String {
    panel
        .descendants()
        .filter(|n| n.attribute("class") == Some("panel-title"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The smallest font size of any text in the document, px.
pub fn smallest_font(doc: &roxmltree::Document<'_>) -> f64 {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.attribute("font-size").and_then(|s| s.parse::<f64>().ok()))
        .fold(f64::INFINITY, f64::min)
}

/// Buildings, distributions, τ and records of [`frames`].
pub const BLD_BUILDINGS: [(&str, usize); 2] = [("two", 2), ("three", 3)];
pub const BLD_DISTRIBUTIONS: [&str; 2] = ["weight_above", "uniform"];
pub const BLD_TAU: [f64; 3] = [0.02, 0.05, 0.1];
pub const BLD_RECORDS: [&str; 2] = ["A", "B"];

/// Stage `frames`'s rows for [`BLD_BUILDINGS`] × [`BLD_DISTRIBUTIONS`] × [`BLD_TAU`] ×
/// [`BLD_RECORDS`], elasto_plastic at γ² = 1; drifts fall with τ and rise up the building. With
/// `drop`, the rows of record B at the largest τ are missing (a failed case).
pub fn frames(drop: bool) -> report::data::Frames {
    use report::data::{FrameOptimumRow, FrameResponseRow, Frames};
    let mut response = Vec::new();
    let mut optimum = Vec::new();
    for (r, rec) in BLD_RECORDS.iter().enumerate() {
        for (b, n) in BLD_BUILDINGS {
            for (d, dist) in BLD_DISTRIBUTIONS.iter().enumerate() {
                for (k, &tau) in BLD_TAU.iter().enumerate() {
                    if drop && r == 1 && k + 1 == BLD_TAU.len() {
                        continue;
                    }
                    for storey in 1..=n {
                        let bare = 0.01 * (1.0 + r as f64) * (n + 1 - storey) as f64;
                        let ratio = 0.9 - 0.1 * k as f64 - 0.05 * d as f64;
                        response.push(FrameResponseRow {
                            record: rec.to_string(),
                            synthetic: false,
                            building: b.into(),
                            model: "elasto_plastic".into(),
                            gamma2: 1.0,
                            tau,
                            slip_distribution: dist.to_string(),
                            storey: storey as i64,
                            peak_drift_m: bare * ratio,
                            bare_peak_drift_m: bare,
                            peak_floor_accel_mps2: 3.0 + storey as f64 * ratio,
                            bare_peak_floor_accel_mps2: 3.0 + storey as f64,
                            roof_disp_ratio: ratio,
                            base_shear_ratio: ratio + 0.05,
                        });
                    }
                }
                optimum.push(FrameOptimumRow {
                    record: rec.to_string(),
                    synthetic: false,
                    building: b.into(),
                    gamma2: 1.0,
                    slip_distribution: dist.to_string(),
                    tau_star: 0.4,
                    tau_opt: 0.08 + 0.01 * r as f64,
                    roof_disp_ratio_at_opt: 0.6,
                    base_shear_ratio_at_opt: 0.7,
                    at_search_floor: false,
                });
            }
        }
    }
    let periods = BLD_BUILDINGS
        .iter()
        .map(|(b, n)| (b.to_string(), (0..*n).map(|i| 1.0 / (i + 1) as f64).collect()))
        .collect();
    Frames { periods, response, optimum, failures: vec![] }
}
