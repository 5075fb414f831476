//! `claims.parquet`: each quantitative finding of the paper, what the full grid measures for
//! it, and a verdict. The numbers come from the stage tables (`frequency_response`, `spectra`)
//! and the analysis tables written just before; the RK4 step claim runs its own small study.
//!
//! Verdicts follow one rule: a claim stated for "all cases" *holds* when at least 95 % of the
//! cases it covers behave as stated, *holds with a qualification* from 50 %, and *does not
//! hold* below; claims about a trend or an identity say what was compared. Where the paper is
//! vague the reading taken is in the `measured` text. The file is a list of independent checks
//! over the same tables, read top to bottom in the paper's order; it stays one file for that.

use anyhow::Result;
use models::{DamperKind, DamperSpec, Frame, GroundMotion, Harmonic};
use pipeline::Plan;
use solvers::{Case, Excitation, Integrator, PeakSink};
use std::path::Path;
use sweep::analysis::largest_converged_rk4_step;
use sweep::spectra::RecordInput;
use tables::{Column, Table, read_parquet, write_parquet};

/// One claim and its check.
struct Claim {
    id: &'static str,
    section: &'static str,
    claim: &'static str,
    measured: String,
    verdict: &'static str,
    fails_where: String,
}

fn verdict(share: f64) -> &'static str {
    if share >= 0.95 {
        "holds"
    } else if share >= 0.5 {
        "holds with a qualification"
    } else {
        "does not hold"
    }
}

fn pct(x: f64) -> String {
    format!("{:.1} %", 100.0 * x)
}

/// The frequency-response rows as plain vectors.
struct Fr {
    model: Vec<String>,
    gamma2: Vec<f64>,
    tau: Vec<f64>,
    beta: Vec<f64>,
    norm: Vec<f64>,
    /// Half peak-to-peak over the bare amplitude: the oscillation without a permanent offset.
    norm_hpp: Vec<f64>,
}

impl Fr {
    fn read(t: &Table) -> Result<Self> {
        Ok(Self {
            model: t.strs("model")?.to_vec(),
            gamma2: t.f64s("gamma2")?.to_vec(),
            tau: t.f64s("tau")?.to_vec(),
            beta: t.f64s("beta")?.to_vec(),
            norm: t.f64s("normalized")?.to_vec(),
            norm_hpp: {
                let (h, b) = (t.f64s("half_peak_to_peak_m")?, t.f64s("bare_amplitude_m")?);
                h.iter().zip(b).map(|(h, b)| h / b).collect()
            },
        })
    }
    /// (β, normalised) of one curve, ascending in β.
    fn curve(&self, model: &str, g2: f64, tau: f64) -> Vec<(f64, f64)> {
        self.curve_of(model, g2, tau, &self.norm)
    }
    /// (β, half peak-to-peak normalised) of one curve, ascending in β.
    fn curve_hpp(&self, model: &str, g2: f64, tau: f64) -> Vec<(f64, f64)> {
        self.curve_of(model, g2, tau, &self.norm_hpp)
    }
    fn curve_of(&self, model: &str, g2: f64, tau: f64, y: &[f64]) -> Vec<(f64, f64)> {
        let mut c: Vec<(f64, f64)> = (0..self.model.len())
            .filter(|&k| self.model[k] == model && self.gamma2[k] == g2 && self.tau[k] == tau)
            .map(|k| (self.beta[k], y[k]))
            .collect();
        c.sort_by(|a, b| a.0.total_cmp(&b.0));
        c
    }
}

fn distinct(v: &[f64]) -> Vec<f64> {
    let mut d = v.to_vec();
    d.sort_by(f64::total_cmp);
    d.dedup();
    d
}

/// The tables every claim reads.
struct Data<'a> {
    plan: &'a Plan,
    fr: Fr,
    sp: Table,
    boundary: Table,
    agreement: Table,
    no_slip: Table,
    optimum: Table,
    staged: [&'static str; 2],
    g2s: Vec<f64>,
    taus: Vec<f64>,
}

/// Build every claim; `records` are the scaled records (for the RK4 study on a record).
pub fn write(plan: &Plan, results: &Path, out: &Path, records: &[RecordInput<'_>]) -> Result<usize> {
    let fr = Fr::read(&read_parquet(&results.join("frequency_response/response.parquet"), None)?)?;
    let read = |f: &str| read_parquet(&out.join(f), None);
    let (g2s, taus) = (distinct(&fr.gamma2), distinct(&fr.tau));
    let d = Data {
        plan,
        sp: read_parquet(&results.join("spectra/spectra.parquet"), None)?,
        boundary: read("no_slip_boundary.parquet")?,
        agreement: read("model_agreement.parquet")?,
        no_slip: read("no_slip.parquet")?,
        optimum: read("optimal_slip.parquet")?,
        staged: ["damper_assembly", "elasto_plastic"],
        fr,
        g2s,
        taus,
    };
    let mut claims = Vec::new();
    claims.extend(fr_min_at_beta_1(&d)?);
    claims.extend(fr_new_peak(&d)?);
    claims.extend(fr_tau_no_effect(&d)?);
    claims.extend(friction_only(&d)?);
    claims.extend(fr_trends(&d)?);
    claims.extend(model_agreement(&d)?);
    claims.push(rk4_claim(plan, records)?);
    claims.extend(no_slip_identity(&d)?);
    claims.extend(gamma_sensitivity(&d)?);
    claims.extend(consistent_reduction(&d)?);
    claims.extend(optimum_pattern(&d)?);
    let n = claims.len();
    let col = |f: fn(&Claim) -> String| Column::Str(claims.iter().map(f).collect());
    let t = Table::new()
        .with("id", col(|c| c.id.into()))?
        .with("section", col(|c| c.section.into()))?
        .with("claim", col(|c| c.claim.into()))?
        .with("measured", col(|c| c.measured.clone()))?
        .with("verdict", col(|c| c.verdict.into()))?
        .with("fails_where", col(|c| c.fails_where.clone()))?;
    write_parquet(&t, &out.join("claims.parquet"))?;
    Ok(n)
}

/// The paper's "the assembly needs a 10× smaller time step": the largest RK4 step converged to
/// 1 % in peak |u|, on the validation case and on the first record, for both staged models.
fn rk4_claim(plan: &Plan, records: &[RecordInput<'_>]) -> Result<Claim> {
    let ph = &plan.physics;
    let v = &plan.validation;
    let harmonic = |kind: DamperKind| -> Result<Case<'_>> {
        Ok(Case {
            frame: Frame::new(ph.mass_kg, v.omega_rad_s, ph.xi)?,
            damper: DamperSpec {
                kind,
                gamma2: v.gamma2,
                slip_force_n: v.slip_force_n,
                alpha_s_per_m: ph.alpha_s_per_m,
            },
            excitation: Excitation::Harmonic(Harmonic::new(v.force_amplitude_n, v.forcing_rad_s)?),
            t_end_s: v.t_end_s,
            integrator: Integrator::Exact { max_step_s: None },
        })
    };
    let mut text = Vec::new();
    let mut ratios = Vec::new();
    rk4_study(
        format!("validation case (α = {} s/m)", ph.alpha_s_per_m),
        &harmonic,
        0.1,
        &mut text,
        &mut ratios,
    )?;
    if let Some(r) = records.first() {
        let (acc, dt) = (r.accel_mps2, r.dt_s);
        let on_record = |kind: DamperKind| -> Result<Case<'_>> {
            let frame = Frame::with_period(ph.mass_kg, 1.0, ph.xi)?;
            let slip = 0.04 * ph.mass_kg * ph.g_mps2;
            Ok(Case {
                frame,
                damper: DamperSpec { kind, gamma2: 1.0, slip_force_n: slip, alpha_s_per_m: ph.alpha_s_per_m },
                excitation: Excitation::Ground(GroundMotion::new(ph.mass_kg, dt, acc)?),
                t_end_s: (acc.len() - 1) as f64 * dt,
                integrator: Integrator::Exact { max_step_s: None },
            })
        };
        rk4_study(format!("{} (T = 1 s, γ² = 1, τ = 0.04)", r.name), &on_record, dt, &mut text, &mut ratios)?;
    }
    let lo = ratios.iter().copied().fold(f64::INFINITY, f64::min);
    Ok(Claim {
        id: "assembly_needs_10x_smaller_rk4_step",
        section: "Response spectra; conclusions",
        claim: "The damper-assembly model needs a time step about 10× smaller than the elasto-plastic model (RK4).",
        measured: format!("largest RK4 step from which the peak stays within 1 % of a converged reference: {}", text.join("; ")),
        verdict: if ratios.len() == 2 && lo >= 5.0 { "holds" } else if lo >= 2.0 { "holds with a qualification" } else { "does not hold" },
        fails_where: "the ratio grows with α (the assembly's stiffness ∝ α); stiff-safe integrators (RODAS4, auto) do not need it".into(),
    })
}

/// One RK4 step study: the largest converged step of elasto_plastic and of damper_assembly on
/// the case `make` builds, against a converged reference (exact, or RODAS4 at rtol 1e-9).
fn rk4_study<'a>(
    label: String,
    make: &dyn Fn(DamperKind) -> Result<Case<'a>>,
    dt0: f64,
    text: &mut Vec<String>,
    ratios: &mut Vec<f64>,
) -> Result<()> {
    let reference = |c: &Case<'_>, kind: DamperKind| -> f64 {
        let mut c = *c;
        c.integrator = if kind == DamperKind::ElastoPlastic {
            Integrator::Exact { max_step_s: None }
        } else {
            Integrator::Rodas4 { rtol: 1e-9 }
        };
        let mut p = PeakSink::default();
        solvers::simulate(&c, &mut p).map(|_| p.peak_disp).unwrap_or(f64::NAN)
    };
    let mut dts = Vec::new();
    for kind in [DamperKind::ElastoPlastic, DamperKind::DamperAssembly] {
        let c = make(kind)?;
        dts.push(largest_converged_rk4_step(&c, reference(&c, kind), 0.01, dt0));
    }
    match (dts[0], dts[1]) {
        (Some(ep), Some(da)) => {
            ratios.push(ep / da);
            text.push(format!(
                "{label}: elasto_plastic {ep:.2e} s, damper_assembly {da:.2e} s ({:.0}×)",
                ep / da
            ));
        }
        other => text.push(format!("{label}: converged steps {other:?}")),
    }
    Ok(())
}

fn fr_min_at_beta_1(d: &Data<'_>) -> Result<Vec<Claim>> {
    let (fr, staged, g2s, taus) = (&d.fr, d.staged, d.g2s.clone(), d.taus.clone());
    let mut claims = Vec::new();
    let mut at_one = (0, 0, f64::INFINITY, 0.0f64);
    for m in staged {
        for &g in &g2s {
            for &t in &taus {
                let c = fr.curve(m, g, t);
                let Some(&(b, _)) = c.iter().min_by(|a, b| a.1.total_cmp(&b.1)) else { continue };
                at_one.0 += usize::from((b - 1.0).abs() <= 0.06);
                at_one.1 += 1;
                at_one.2 = at_one.2.min(b);
                at_one.3 = at_one.3.max(b);
            }
        }
    }
    let share = at_one.0 as f64 / at_one.1.max(1) as f64;
    claims.push(Claim {
        id: "fr_min_at_beta_1",
        section: "Frequency response (Figs 5-6)",
        claim: "The maximum response reduction is at β = 1, for every γ and τ.",
        measured: format!(
            "β of the smallest normalised amplitude within 6 % of 1 (two grid steps) for {} of {} curves \
             (damper_assembly and elasto_plastic, every γ², τ); overall between β = {:.3} and {:.3}",
            at_one.0, at_one.1, at_one.2, at_one.3
        ),
        verdict: verdict(share),
        fails_where: if share < 1.0 {
            "curves whose minimum lies off β = 1 (see response.parquet)".into()
        } else {
            String::new()
        },
    });

    Ok(claims)
}

fn fr_new_peak(d: &Data<'_>) -> Result<Vec<Claim>> {
    let (boundary, taus) = (&d.boundary, d.taus.clone());
    let mut claims = Vec::new();
    let (btau, bpeak, broot) =
        (boundary.f64s("tau")?, boundary.opt_f64s("beta_peak_grid")?, boundary.f64s("sqrt_1_plus_gamma2")?);
    let mut monotone = 0;
    for &t in &taus {
        let peaks: Vec<f64> =
            (0..boundary.rows()).filter(|&k| btau[k] == t).filter_map(|k| bpeak[k]).collect();
        monotone += usize::from(peaks.windows(2).all(|w| w[1] >= w[0]));
    }
    let ratios: Vec<f64> = (0..boundary.rows()).filter_map(|k| bpeak[k].map(|p| p / broot[k])).collect();
    let (rmin, rmax) = ratios.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
    let tau_max = taus.last().copied().unwrap_or(0.0);
    let at_tau_max: Vec<f64> = (0..boundary.rows())
        .filter(|&k| btau[k] == tau_max)
        .filter_map(|k| bpeak[k].map(|p| p / broot[k]))
        .collect();
    claims.push(Claim {
        id: "fr_new_peak_moves_right_with_gamma",
        section: "Frequency response (Figs 5-6)",
        claim: "An amplification peak appears at another β; it moves right with increasing γ, and sits at β ≈ √(1+γ²) where the damper does not slip.",
        measured: format!(
            "elasto_plastic: the peak's β rises with γ² for {monotone} of {} τ; β_peak/√(1+γ²) is {rmin:.2}–{rmax:.2} over \
             the grid and {:.2}–{:.2} at the largest τ = {tau_max} (the peak sits where the damper stops slipping, above \
             the no-slip resonance, and approaches it as τ grows)",
            taus.len(),
            at_tau_max.iter().copied().fold(f64::INFINITY, f64::min),
            at_tau_max.iter().copied().fold(0.0, f64::max)
        ),
        verdict: if monotone == taus.len() { "holds with a qualification" } else { "does not hold" },
        fails_where: "β ≈ √(1+γ²) only in the no-slip limit: at slipping τ the peak is higher (up to the factor above)".into(),
    });

    // τ has no effect for β > 1 + 2γ²: the spread over τ of the normalised amplitude there
    Ok(claims)
}

fn fr_tau_no_effect(d: &Data<'_>) -> Result<Vec<Claim>> {
    let (fr, staged, g2s, taus, boundary) = (&d.fr, d.staged, d.g2s.clone(), d.taus.clone(), &d.boundary);
    let (bg2, btau, bexact, brule, bgrid) = (
        boundary.f64s("gamma2")?,
        boundary.f64s("tau")?,
        boundary.opt_f64s("beta_no_slip_exact")?,
        boundary.f64s("beta_rule_paper")?,
        boundary.opt_f64s("beta_no_slip_grid")?,
    );
    let mut claims = Vec::new();
    let mut worst = (0.0f64, 0.0, 0.0);
    let mut worst_hpp = 0.0f64;
    let mut rule_fails = Vec::new();
    for m in staged {
        for &g in &g2s {
            let curves_hpp: Vec<Vec<(f64, f64)>> = taus.iter().map(|&t| fr.curve_hpp(m, g, t)).collect();
            if let Some(first) = curves_hpp.first() {
                for (i, &(b, _)) in first.iter().enumerate() {
                    if b > 1.0 + 2.0 * g {
                        let vals: Vec<f64> =
                            curves_hpp.iter().filter_map(|c| c.get(i).map(|p| p.1)).collect();
                        let (lo, hi) =
                            vals.iter().fold((f64::INFINITY, 0.0f64), |(a, z), &v| (a.min(v), z.max(v)));
                        worst_hpp = worst_hpp.max(hi / lo - 1.0);
                    }
                }
            }
            let curves: Vec<Vec<(f64, f64)>> = taus.iter().map(|&t| fr.curve(m, g, t)).collect();
            let Some(first) = curves.first() else { continue };
            for (i, &(b, _)) in first.iter().enumerate() {
                if b <= 1.0 + 2.0 * g {
                    continue;
                }
                let vals: Vec<f64> = curves.iter().filter_map(|c| c.get(i).map(|p| p.1)).collect();
                let (lo, hi) = vals.iter().fold((f64::INFINITY, 0.0f64), |(a, z), &v| (a.min(v), z.max(v)));
                let spread = hi / lo - 1.0;
                if spread > worst.0 {
                    worst = (spread, g, b);
                }
                if spread > 1e-3 && !rule_fails.contains(&format!("{m} γ² = {g}")) {
                    rule_fails.push(format!("{m} γ² = {g}"));
                }
            }
        }
    }
    let exact_above_rule: Vec<String> = (0..boundary.rows())
        .filter(|&k| bexact[k].is_some_and(|b| b > brule[k]))
        .map(|k| format!("γ² = {}, τ = {}", bg2[k], btau[k]))
        .collect();
    let grid_above_rule = (0..boundary.rows()).filter(|&k| bgrid[k].is_some_and(|b| b > brule[k])).count();
    claims.push(Claim {
        id: "fr_tau_no_effect_beyond_1_plus_2gamma2",
        section: "Frequency response (Fig. 5); conclusions",
        claim: "τ ceases to have any effect on the response for β > 1 + 2γ².",
        measured: format!(
            "at β > 1 + 2γ², the largest spread over τ of the steady oscillation (half peak-to-peak) is {}, but of \
             the normalised peak |u| {} (γ² = {}, β = {:.3}): runs from rest still slip in their start-up transient \
             above the rule for {grid_above_rule} of {} (γ², τ), and the permanent set they leave shifts the \
             oscillation by an amount that depends on τ; the exact boundary above which the steady state never \
             slips (no_slip_boundary.parquet) exceeds the rule for {} (γ², τ) and is below it elsewhere",
            pct(worst_hpp),
            pct(worst.0),
            worst.1,
            worst.2,
            boundary.rows(),
            exact_above_rule.len(),
        ),
        verdict: if rule_fails.is_empty() {
            "holds"
        } else if worst_hpp <= 0.01 {
            "holds with a qualification"
        } else {
            "does not hold"
        },
        fails_where: {
            let mut w = vec!["the peak |u| from rest keeps a τ-dependent offset from transient slip".to_string()];
            if !exact_above_rule.is_empty() {
                w.push(format!("the steady state itself still slips above the rule at {}", exact_above_rule.join("; ")));
            }
            w.join("; ")
        },
    });

    // friction only underestimates
    // near resonance (0.5 ≤ β ≤ 2), where the paper's Fig. 6 compares them; far from it all
    // models tend to the bare frame
    Ok(claims)
}

fn friction_only(d: &Data<'_>) -> Result<Vec<Claim>> {
    let (fr, g2s, taus) = (&d.fr, d.g2s.clone(), d.taus.clone());
    let mut claims = Vec::new();
    let mut under = (0, 0, Vec::new());
    for &g in &g2s {
        for &t in &taus {
            let (fo, da) = (fr.curve("friction_only", g, t), fr.curve("damper_assembly", g, t));
            for (a, b) in fo.iter().zip(&da).filter(|(a, _)| (0.5..=2.0).contains(&a.0)) {
                under.0 += usize::from(a.1 < b.1);
                under.1 += 1;
                under.2.push(a.1 / b.1);
            }
        }
    }
    under.2.sort_by(f64::total_cmp);
    let median = under.2.get(under.2.len() / 2).copied().unwrap_or(f64::NAN);
    let low = under.2.first().copied().unwrap_or(f64::NAN);
    let share = under.0 as f64 / under.1.max(1) as f64;
    claims.push(Claim {
        id: "friction_only_underestimates",
        section: "Frequency response (Fig. 6); conclusions",
        claim: "The friction-only model grossly underestimates the response.",
        measured: format!(
            "near resonance (0.5 ≤ β ≤ 2): friction_only below damper_assembly at {} of {} (γ², τ, β) points; ratio \
             friction_only / damper_assembly median {median:.3}, smallest {low:.3}",
            under.0, under.1
        ),
        verdict: verdict(share),
        fails_where: if share < 1.0 {
            "points where friction_only is not below (far from resonance both are ≈ 1)".into()
        } else {
            String::new()
        },
    });

    // increasing τ: more reduction and more amplification; increasing γ: less response
    Ok(claims)
}

fn fr_trends(d: &Data<'_>) -> Result<Vec<Claim>> {
    let (fr, staged, g2s, taus) = (&d.fr, d.staged, d.g2s.clone(), d.taus.clone());
    let mut claims = Vec::new();
    let (mut tau_trend, mut gamma_trend, mut cases) = (0, 0, 0);
    for m in staged {
        for &g in &g2s {
            let mins: Vec<f64> = taus
                .iter()
                .map(|&t| fr.curve(m, g, t).iter().map(|p| p.1).fold(f64::INFINITY, f64::min))
                .collect();
            let maxs: Vec<f64> =
                taus.iter().map(|&t| fr.curve(m, g, t).iter().map(|p| p.1).fold(0.0, f64::max)).collect();
            tau_trend +=
                usize::from(mins.windows(2).all(|w| w[1] <= w[0]) && maxs.windows(2).all(|w| w[1] >= w[0]));
            cases += 1;
        }
        for &t in &taus {
            let at1: Vec<f64> = g2s
                .iter()
                .filter_map(|&g| {
                    fr.curve(m, g, t)
                        .iter()
                        .min_by(|a, b| (a.0 - 1.0).abs().total_cmp(&(b.0 - 1.0).abs()))
                        .map(|p| p.1)
                })
                .collect();
            gamma_trend += usize::from(at1.windows(2).all(|w| w[1] <= w[0]));
        }
    }
    claims.push(Claim {
        id: "fr_tau_increases_reduction_and_amplification",
        section: "Frequency response (Fig. 6)",
        claim: "With increasing τ the response reduction and the amplification both increase.",
        measured: format!(
            "the smallest normalised amplitude falls and the largest rises with τ (both monotone over the τ grid) for \
             {tau_trend} of {cases} (model, γ²) curve sets"
        ),
        verdict: verdict(tau_trend as f64 / cases.max(1) as f64),
        fails_where: "γ² where the reduction or the amplification is not monotone in τ (response.parquet)".into(),
    });
    claims.push(Claim {
        id: "fr_gamma_decreases_response",
        section: "Frequency response (Fig. 6)",
        claim: "With increasing γ the response keeps decreasing.",
        measured: format!(
            "the normalised amplitude at β = 1 falls with γ² for {gamma_trend} of {} (model, τ)",
            2 * taus.len()
        ),
        verdict: verdict(gamma_trend as f64 / (2 * taus.len()).max(1) as f64),
        fails_where: "read at β = 1; at other β the amplification peak moves with γ² (see the peak claim)"
            .into(),
    });

    Ok(claims)
}

fn model_agreement(d: &Data<'_>) -> Result<Vec<Claim>> {
    let (plan, agreement) = (d.plan, &d.agreement);
    let mut claims = Vec::new();
    // --- model agreement
    let (study, ratio) = (agreement.strs("study")?, agreement.f64s("assembly_over_elasto_plastic_minus_1")?);
    for (which, label) in
        [("spectra", "spectra (Figs 8-11)"), ("frequency_response", "frequency response (Figs 5-6)")]
    {
        let r: Vec<f64> =
            (0..agreement.rows()).filter(|&k| study[k] == which).map(|k| ratio[k].abs()).collect();
        let within = |x: f64| r.iter().filter(|&&v| v <= x).count() as f64 / r.len().max(1) as f64;
        let worst = r.iter().copied().fold(0.0, f64::max);
        claims.push(Claim {
            id: if which == "spectra" { "assembly_equals_elasto_plastic_spectra" } else { "assembly_equals_elasto_plastic_fr" },
            section: if which == "spectra" { "Response spectra; conclusions" } else { "Frequency response (Figs 5-6)" },
            claim: "The damper-assembly and elasto-plastic models give almost identical responses.",
            measured: format!(
                "{label}, α = {} s/m: {} of {} pairs within 1 %, {} within 5 %, {} within 10 %; worst {}; the agreement \
                 grows with Π_α (model_agreement_summary.parquet)",
                plan.physics.alpha_s_per_m,
                pct(within(0.01)),
                r.len(),
                pct(within(0.05)),
                pct(within(0.10)),
                pct(worst)
            ),
            verdict: verdict(within(0.05)),
            fails_where: if which == "spectra" {
                "small Π_α (short periods: small velocities relative to 1/α): the regularised slider creeps below f_s".into()
            } else {
                "small Π_α = α A λ / k (low β: a stiff frame moves slowly): the regularised slider creeps below f_s".into()
            },
        });
    }

    Ok(claims)
}

fn no_slip_identity(d: &Data<'_>) -> Result<Vec<Claim>> {
    let no_slip = &d.no_slip;
    let mut claims = Vec::new();
    // --- spectra
    let consistent = no_slip.bools("consistent")?;
    let n_ok = consistent.iter().filter(|c| **c).count();
    claims.push(Claim {
        id: "no_slip_threshold_vs_psa",
        section: "Response spectra",
        claim: "The τ beyond which τ has no effect varies with the ground motion and is correlated with its pseudo-spectral acceleration.",
        measured: format!(
            "an identity, not a correlation: the elasto-plastic damper never slips from rest iff τ ≥ τ* = γ²/(1+γ²)·PSA_s/g, \
             PSA_s the record's pseudo-acceleration at T/√(1+γ²), ξ/√(1+γ²); τ* lies between the grid's last slipping and \
             first sticking τ on {n_ok} of {} (record, γ², period) rows",
            consistent.len()
        ),
        verdict: if n_ok == consistent.len() { "holds" } else { "holds with a qualification" },
        fails_where: String::new(),
    });

    Ok(claims)
}

fn gamma_sensitivity(d: &Data<'_>) -> Result<Vec<Claim>> {
    let sp = &d.sp;
    let mut claims = Vec::new();
    let (srec, smodel, sg2, stau, speriod, snorm) = (
        sp.strs("record")?,
        sp.strs("model")?,
        sp.f64s("gamma2")?,
        sp.f64s("tau")?,
        sp.f64s("period_s")?,
        sp.f64s("normalized")?,
    );
    let sg2s = distinct(sg2);
    let index: std::collections::HashMap<(String, String, u64, u64, u64), f64> = (0..sp.rows())
        .map(|k| {
            (
                (
                    srec[k].clone(),
                    smodel[k].clone(),
                    sg2[k].to_bits(),
                    stau[k].to_bits(),
                    speriod[k].to_bits(),
                ),
                snorm[k],
            )
        })
        .collect();
    let mut steps = Vec::new();
    for w in sg2s.windows(2) {
        let mut d = Vec::new();
        for k in (0..sp.rows()).filter(|&k| sg2[k] == w[0]) {
            if let Some(v) = index.get(&(
                srec[k].clone(),
                smodel[k].clone(),
                w[1].to_bits(),
                stau[k].to_bits(),
                speriod[k].to_bits(),
            )) {
                d.push((v - snorm[k]).abs());
            }
        }
        steps.push((w[0], w[1], d.iter().sum::<f64>() / d.len().max(1) as f64));
    }
    let text: Vec<String> = steps.iter().map(|(a, b, d)| format!("{a}→{b}: {d:.3}")).collect();
    let below1: f64 = steps.iter().filter(|s| s.1 <= 1.0).map(|s| s.2).fold(0.0, f64::max);
    let above2: f64 = steps.iter().filter(|s| s.0 >= 2.0).map(|s| s.2).fold(0.0, f64::max);
    claims.push(Claim {
        id: "little_change_beyond_gamma2_1_to_2",
        section: "Response spectra; discussion",
        claim: "The response is sensitive to γ² below 1, not very sensitive above 1, and insignificantly changed above 2.",
        measured: format!("mean |Δ normalised peak| between neighbouring γ² of the spectra grid: {}", text.join(", ")),
        verdict: if above2 < 0.5 * below1 { "holds" } else { "holds with a qualification" },
        fails_where: String::new(),
    });

    Ok(claims)
}

fn consistent_reduction(d: &Data<'_>) -> Result<Vec<Claim>> {
    let sp = &d.sp;
    let (smodel, speriod, snorm) = (sp.strs("model")?, sp.f64s("period_s")?, sp.f64s("normalized")?);
    let mut claims = Vec::new();
    let periods = distinct(speriod);
    let mut consistent_reduction = Vec::new();
    for &t in &periods {
        let v: Vec<f64> = (0..sp.rows())
            .filter(|&k| speriod[k] == t && smodel[k] == "elasto_plastic")
            .map(|k| snorm[k])
            .collect();
        if !v.is_empty() && v.iter().all(|&x| x < 1.0) {
            consistent_reduction.push(t);
        }
    }
    claims.push(Claim {
        id: "consistent_reduction_only_near_one_period",
        section: "Response spectra",
        claim: "Except for a period of 1.0 s, no period shows a consistent reduction or amplification across records.",
        measured: format!(
            "periods where every elasto_plastic run (every record, γ², τ) is below the bare frame: {} of {} ({})",
            consistent_reduction.len(),
            periods.len(),
            if consistent_reduction.is_empty() {
                "none".to_string()
            } else {
                format!("{:.3}–{:.3} s", consistent_reduction[0], consistent_reduction[consistent_reduction.len() - 1])
            }
        ),
        verdict: if consistent_reduction.iter().all(|&t| (0.8..=1.25).contains(&t)) {
            "holds"
        } else {
            "does not hold"
        },
        fails_where: if consistent_reduction.iter().all(|&t| (0.8..=1.25).contains(&t)) {
            String::new()
        } else {
            "a band of periods shows consistent reduction on this record set (above), not only 1 s".into()
        },
    });

    Ok(claims)
}

fn optimum_pattern(d: &Data<'_>) -> Result<Vec<Claim>> {
    let optimum = &d.optimum;
    let mut claims = Vec::new();
    let (omodel, oratio) = (optimum.strs("model")?, optimum.f64s("tau_opt_over_tau_star")?);
    let mut r: Vec<f64> =
        (0..optimum.rows()).filter(|&k| omodel[k] == "elasto_plastic").map(|k| oratio[k]).collect();
    r.sort_by(f64::total_cmp);
    let q = |p: f64| r.get(((r.len() as f64 - 1.0) * p).round() as usize).copied().unwrap_or(f64::NAN);
    claims.push(Claim {
        id: "optimum_slip_load_has_no_pattern",
        section: "Response spectra; abstract; conclusions",
        claim: "The optimum slip load cannot be set from system properties alone or ground-motion characteristics alone; no pattern is apparent.",
        measured: format!(
            "continuous optimum of elasto_plastic over {} (record, γ², period): τ_opt/τ* has quartiles {:.2}, {:.2}, {:.2} \
             (5–95 %: {:.3}–{:.2}): scaled by the record's own no-slip threshold it does not collapse to one value",
            r.len(),
            q(0.25),
            q(0.5),
            q(0.75),
            q(0.05),
            q(0.95)
        ),
        verdict: if q(0.75) / q(0.25).max(1e-12) > 1.5 { "holds" } else { "does not hold" },
        fails_where: String::new(),
    });

    Ok(claims)
}
