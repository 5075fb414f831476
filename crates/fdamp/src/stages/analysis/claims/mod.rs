//! `claims.parquet`: each quantitative finding of the paper, what the full grid measures for
//! it, and a verdict. The numbers come from the stage tables (`frequency_response`, `spectra`)
//! and the analysis tables written just before; the RK4 step claim runs its own small study.
//!
//! Verdicts follow one rule: a claim stated for "all cases" *holds* when at least 95 % of the
//! cases it covers behave as stated, *holds with a qualification* from 50 %, and *does not
//! hold* below; claims about a trend or an identity say what was compared. Where the paper is
//! vague the reading taken is in the `measured` text. The checks are independent, one function
//! each, in a file per section: `frequency.rs`, `rk4.rs`, `spectra.rs`.

mod frequency;
mod rk4;
mod spectra;

use anyhow::Result;
use frequency::{fr_min_at_beta_1, fr_new_peak, fr_tau_no_effect, fr_trends, friction_only};
use pipeline::Plan;
use report::schema::claims as C;
use rk4::rk4_claim;
use spectra::{consistent_reduction, gamma_sensitivity, model_agreement, no_slip_identity, optimum_pattern};
use std::path::Path;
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
        .with(C::ID, col(|c| c.id.into()))?
        .with(C::SECTION, col(|c| c.section.into()))?
        .with(C::CLAIM, col(|c| c.claim.into()))?
        .with(C::MEASURED, col(|c| c.measured.clone()))?
        .with(C::VERDICT, col(|c| c.verdict.into()))?
        .with(C::FAILS_WHERE, col(|c| c.fails_where.clone()))?;
    write_parquet(&t, &out.join(C::FILE))?;
    Ok(n)
}
