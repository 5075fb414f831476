//! Stage `analysis`'s tables as typed rows: the no-slip threshold and boundary, the optimum
//! slip load, the agreement of the two staged models, and the claims with their verdicts.
//! Nullable columns are `Option`s.

use crate::ReportError;
use crate::schema::{
    claims as C, model_agreement as MA, model_agreement_summary as MS, no_slip as NS, no_slip_boundary as NB,
    optimal_slip as OS,
};
use std::path::Path;
use tables::{Table, read_parquet};

/// One row of `no_slip.parquet`.
#[derive(Clone, Debug, PartialEq)]
pub struct NoSlipRow {
    /// Record name.
    pub record: String,
    /// A synthetic stand-in record.
    pub synthetic: bool,
    /// γ².
    pub gamma2: f64,
    /// Bare frame's period, s.
    pub period_s: f64,
    /// Exact threshold τ*: the elasto-plastic damper never slips iff τ ≥ τ*.
    pub tau_star: f64,
    /// Largest grid τ whose elasto_plastic run slipped.
    pub tau_slipped_max_grid: Option<f64>,
    /// Smallest grid τ whose run did not.
    pub tau_stuck_min_grid: Option<f64>,
    /// τ* lies between the two.
    pub consistent: bool,
}

/// One row of `no_slip_boundary.parquet`.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundaryRow {
    /// γ².
    pub gamma2: f64,
    /// τ.
    pub tau: f64,
    /// β above which the elasto-plastic steady state never slips (none: it slips at no β).
    pub beta_no_slip_exact: Option<f64>,
    /// The paper's rule, 1 + 2γ².
    pub beta_rule_paper: f64,
    /// √(1+γ²).
    pub sqrt_1_plus_gamma2: f64,
}

/// One row of `optimal_slip.parquet`.
#[derive(Clone, Debug, PartialEq)]
pub struct OptimumRow {
    /// Record name.
    pub record: String,
    /// Model.
    pub model: String,
    /// γ².
    pub gamma2: f64,
    /// Bare frame's period, s.
    pub period_s: f64,
    /// τ of the smallest normalised peak.
    pub tau_opt: f64,
    /// The normalised peak at τ_opt.
    pub normalized_at_opt: f64,
    /// τ*.
    pub tau_star: f64,
    /// τ_opt / τ*.
    pub tau_opt_over_tau_star: f64,
    /// The 5 % band, lower end.
    pub tau_band_lo: f64,
    /// The 5 % band, upper end.
    pub tau_band_hi: f64,
    /// `continuous` or `grid`.
    pub method: String,
}

/// One row of `model_agreement.parquet`.
#[derive(Clone, Debug, PartialEq)]
pub struct Agreement {
    /// `spectra` or `frequency_response`.
    pub study: String,
    /// Record (empty for the frequency response).
    pub record: String,
    /// γ².
    pub gamma2: f64,
    /// τ.
    pub tau: f64,
    /// Π_α.
    pub pi_alpha: f64,
    /// damper_assembly / elasto_plastic − 1.
    pub ratio_minus_1: f64,
}

/// One row of `model_agreement_summary.parquet`.
#[derive(Clone, Debug, PartialEq)]
pub struct AgreementDecade {
    /// `spectra` or `frequency_response`.
    pub study: String,
    /// Decade of Π_α, lower end.
    pub decade_lo: f64,
    /// Upper end.
    pub decade_hi: f64,
    /// Pairs.
    pub rows: i64,
    /// Shares within 1 %, 5 %, 10 %.
    pub within: [f64; 3],
}

/// A claim's verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// At least 95 % of the cases behave as stated.
    Holds,
    /// From 50 %.
    Qualified,
    /// Below.
    DoesNotHold,
    /// A verdict this crate does not know (shown as written).
    Other,
}

impl Verdict {
    /// From the table's text.
    pub fn parse(s: &str) -> Self {
        match s.trim() {
            "holds" => Self::Holds,
            "holds with a qualification" => Self::Qualified,
            "does not hold" => Self::DoesNotHold,
            _ => Self::Other,
        }
    }
}

/// One row of `claims.parquet`.
#[derive(Clone, Debug, PartialEq)]
pub struct ClaimRow {
    /// Identifier.
    pub id: String,
    /// The paper's section.
    pub section: String,
    /// The claim.
    pub claim: String,
    /// What the grid measures.
    pub measured: String,
    /// The verdict as written.
    pub verdict: String,
    /// Where it fails.
    pub fails_where: String,
}

impl ClaimRow {
    /// The verdict, parsed.
    pub fn verdict(&self) -> Verdict {
        Verdict::parse(&self.verdict)
    }
}

/// Stage `analysis`'s output.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Analysis {
    /// `no_slip.parquet`.
    pub no_slip: Vec<NoSlipRow>,
    /// `no_slip_boundary.parquet`.
    pub boundary: Vec<BoundaryRow>,
    /// `optimal_slip.parquet`.
    pub optimal: Vec<OptimumRow>,
    /// `model_agreement.parquet`.
    pub agreement: Vec<Agreement>,
    /// `model_agreement_summary.parquet`.
    pub agreement_summary: Vec<AgreementDecade>,
    /// `claims.parquet`.
    pub claims: Vec<ClaimRow>,
}

/// The tables of [`Analysis`], in its field order.
pub struct AnalysisTables<'a> {
    /// `no_slip.parquet`.
    pub no_slip: &'a Table,
    /// `no_slip_boundary.parquet`.
    pub boundary: &'a Table,
    /// `optimal_slip.parquet`.
    pub optimal: &'a Table,
    /// `model_agreement.parquet`.
    pub agreement: &'a Table,
    /// `model_agreement_summary.parquet`.
    pub agreement_summary: &'a Table,
    /// `claims.parquet`.
    pub claims: &'a Table,
}

impl Analysis {
    /// From the six tables.
    pub fn from_tables(t: &AnalysisTables<'_>) -> Result<Self, ReportError> {
        Ok(Self {
            no_slip: read_no_slip(t.no_slip)?,
            boundary: read_boundary(t.boundary)?,
            optimal: read_optimal(t.optimal)?,
            agreement: read_agreement(t.agreement)?,
            agreement_summary: read_agreement_summary(t.agreement_summary)?,
            claims: read_claims(t.claims)?,
        })
    }

    /// The six tables in `dir`.
    pub fn read(dir: &Path) -> Result<Self, ReportError> {
        let r = |file: &str| read_parquet(&dir.join(file), None);
        let (no_slip, boundary, optimal) = (r(NS::FILE)?, r(NB::FILE)?, r(OS::FILE)?);
        let (agreement, agreement_summary, claims) = (r(MA::FILE)?, r(MS::FILE)?, r(C::FILE)?);
        Self::from_tables(&AnalysisTables {
            no_slip: &no_slip,
            boundary: &boundary,
            optimal: &optimal,
            agreement: &agreement,
            agreement_summary: &agreement_summary,
            claims: &claims,
        })
    }

    /// Any row from a synthetic record?
    pub fn synthetic(&self) -> bool {
        self.no_slip.iter().any(|r| r.synthetic)
    }

    /// Is `record` a synthetic stand-in (as `no_slip.parquet` says)?
    pub fn record_synthetic(&self, record: &str) -> bool {
        self.no_slip.iter().any(|r| r.record == record && r.synthetic)
    }
}

/// The rows of `no_slip` (`NoSlipRow`).
fn read_no_slip(n: &Table) -> Result<Vec<NoSlipRow>, ReportError> {
    let (rec, syn, g, p) =
        (n.strs(NS::RECORD)?, n.bools(NS::SYNTHETIC)?, n.f64s(NS::GAMMA2)?, n.f64s(NS::PERIOD_S)?);
    let (ts, sl, st, c) = (
        n.f64s(NS::TAU_STAR)?,
        n.opt_f64s(NS::TAU_SLIPPED_MAX_GRID)?,
        n.opt_f64s(NS::TAU_STUCK_MIN_GRID)?,
        n.bools(NS::CONSISTENT)?,
    );
    Ok((0..n.rows())
        .map(|k| NoSlipRow {
            record: rec[k].clone(),
            synthetic: syn[k],
            gamma2: g[k],
            period_s: p[k],
            tau_star: ts[k],
            tau_slipped_max_grid: sl[k],
            tau_stuck_min_grid: st[k],
            consistent: c[k],
        })
        .collect())
}

/// The rows of `boundary` (`BoundaryRow`).
fn read_boundary(b: &Table) -> Result<Vec<BoundaryRow>, ReportError> {
    let (g, ta, ex, ru, sq) = (
        b.f64s(NB::GAMMA2)?,
        b.f64s(NB::TAU)?,
        b.opt_f64s(NB::BETA_NO_SLIP_EXACT)?,
        b.f64s(NB::BETA_RULE_PAPER)?,
        b.f64s(NB::SQRT_1_PLUS_GAMMA2)?,
    );
    Ok((0..b.rows())
        .map(|k| BoundaryRow {
            gamma2: g[k],
            tau: ta[k],
            beta_no_slip_exact: ex[k],
            beta_rule_paper: ru[k],
            sqrt_1_plus_gamma2: sq[k],
        })
        .collect())
}

/// The rows of `optimal` (`OptimumRow`).
fn read_optimal(o: &Table) -> Result<Vec<OptimumRow>, ReportError> {
    let (rec, m, g, p) =
        (o.strs(OS::RECORD)?, o.strs(OS::MODEL)?, o.f64s(OS::GAMMA2)?, o.f64s(OS::PERIOD_S)?);
    let (opt, nat, star, ratio) = (
        o.f64s(OS::TAU_OPT)?,
        o.f64s(OS::NORMALIZED_AT_OPT)?,
        o.f64s(OS::TAU_STAR)?,
        o.f64s(OS::TAU_OPT_OVER_TAU_STAR)?,
    );
    let (lo, hi, me) = (o.f64s(OS::TAU_BAND_LO)?, o.f64s(OS::TAU_BAND_HI)?, o.strs(OS::METHOD)?);
    Ok((0..o.rows())
        .map(|k| OptimumRow {
            record: rec[k].clone(),
            model: m[k].clone(),
            gamma2: g[k],
            period_s: p[k],
            tau_opt: opt[k],
            normalized_at_opt: nat[k],
            tau_star: star[k],
            tau_opt_over_tau_star: ratio[k],
            tau_band_lo: lo[k],
            tau_band_hi: hi[k],
            method: me[k].clone(),
        })
        .collect())
}

/// The rows of `agreement` (`Agreement`).
fn read_agreement(a: &Table) -> Result<Vec<Agreement>, ReportError> {
    let (s, rec, g, ta) = (a.strs(MA::STUDY)?, a.strs(MA::RECORD)?, a.f64s(MA::GAMMA2)?, a.f64s(MA::TAU)?);
    let (pi, r) = (a.f64s(MA::PI_ALPHA)?, a.f64s(MA::ASSEMBLY_OVER_ELASTO_PLASTIC_MINUS_1)?);
    Ok((0..a.rows())
        .map(|k| Agreement {
            study: s[k].clone(),
            record: rec[k].clone(),
            gamma2: g[k],
            tau: ta[k],
            pi_alpha: pi[k],
            ratio_minus_1: r[k],
        })
        .collect())
}

/// The rows of `agreement_summary` (`AgreementDecade`).
fn read_agreement_summary(d: &Table) -> Result<Vec<AgreementDecade>, ReportError> {
    let (s, lo, hi, rows) = (
        d.strs(MS::STUDY)?,
        d.f64s(MS::PI_ALPHA_DECADE_LO)?,
        d.f64s(MS::PI_ALPHA_DECADE_HI)?,
        d.i64s(MS::ROWS)?,
    );
    let (w1, w5, w10) =
        (d.f64s(MS::SHARE_WITHIN_1PCT)?, d.f64s(MS::SHARE_WITHIN_5PCT)?, d.f64s(MS::SHARE_WITHIN_10PCT)?);
    Ok((0..d.rows())
        .map(|k| AgreementDecade {
            study: s[k].clone(),
            decade_lo: lo[k],
            decade_hi: hi[k],
            rows: rows[k],
            within: [w1[k], w5[k], w10[k]],
        })
        .collect())
}

/// The rows of `claims` (`ClaimRow`).
fn read_claims(c: &Table) -> Result<Vec<ClaimRow>, ReportError> {
    let (id, se, cl) = (c.strs(C::ID)?, c.strs(C::SECTION)?, c.strs(C::CLAIM)?);
    let (me, ve, fw) = (c.strs(C::MEASURED)?, c.strs(C::VERDICT)?, c.strs(C::FAILS_WHERE)?);
    Ok((0..c.rows())
        .map(|k| ClaimRow {
            id: id[k].clone(),
            section: se[k].clone(),
            claim: cl[k].clone(),
            measured: me[k].clone(),
            verdict: ve[k].clone(),
            fails_where: fw[k].clone(),
        })
        .collect())
}
