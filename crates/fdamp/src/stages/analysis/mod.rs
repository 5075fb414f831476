//! Stage `analysis`: the paper's claims made exact or measured on the whole grid, from the
//! tables of `motions`, `frequency_response` and `spectra` — the no-slip threshold τ* of the
//! elasto-plastic damper per record, γ² and period (`no_slip.parquet`), the β above which its
//! harmonic steady state never slips (`no_slip_boundary.parquet`), the optimum slip load and
//! its 5 % band (`optimal_slip.parquet`: continuous for elasto_plastic, on the grid for
//! damper_assembly), and where the damper assembly agrees with the elasto-plastic model
//! (`model_agreement.parquet` and its summary by Π_α decade), and every quantitative claim of
//! the paper with what the grid measures and a verdict (`claims.parquet`, `claims.rs`).
//! Missing values are nulls (a bound the grid does not have), never NaN. One writer per table
//! here (each a read of the upstream tables and a table out, 50–100 lines), the claims in
//! `claims/`: about 560 lines, kept together because the writers share the stage's inputs.

mod claims;

use super::Outcome;
use super::shards::{CASE_INDEX, Rows, Slice};
use super::spectra::read_records;
use anyhow::{Context, Result};
use pipeline::shard::Shard;
use pipeline::{Plan, Stage};
use report::schema::{
    model_agreement as MA, model_agreement_summary as MS, no_slip as NS, no_slip_boundary as NB,
    optimal_slip as OS,
};
use serde_json::json;
use std::collections::HashMap;
use std::path::Path;
use sweep::analysis::{NoSlip, beta_no_slip, bracket, grid_peak_and_no_slip, no_slip_thresholds};
use sweep::optimum::{OptimumCase, optimal_slip};
use sweep::spectra::RecordInput;
use tables::{Column, Table, read_parquet, write_parquet};

const EP: &str = "elasto_plastic";
const DA: &str = "damper_assembly";
/// The band of "near-optimal" slip loads: within this fraction of the smallest normalised peak.
const BAND: f64 = 0.05;

pub fn run(plan: &Plan, results: &Path, out: &Path) -> Result<Outcome> {
    let t0 = std::time::Instant::now();
    let inputs = Inputs::read(plan, results)?;
    let (mut rows, _) = sweep_with(plan, &inputs, None)?;
    rows.wall_s = t0.elapsed().as_secs_f64();
    finish_with(plan, results, &inputs, rows, out)
}

/// What every step of the stage reads: the upstream tables, the records and the thresholds τ*.
struct Inputs {
    spectra: Table,
    response: Table,
    recs: super::spectra::Records,
    /// `stars[record][gamma2][period]`.
    stars: Vec<Vec<Vec<NoSlip>>>,
}

impl Inputs {
    fn read(plan: &Plan, results: &Path) -> Result<Self> {
        let read = |stage: Stage, file: &str| {
            read_parquet(&results.join(stage.name()).join(file), None)
                .with_context(|| format!("reading the output of stage {stage}"))
        };
        let spectra = read(Stage::Spectra, "spectra.parquet")?;
        let response = read(Stage::FrequencyResponse, "response.parquet")?;
        let recs = read_records(results).context("reading the output of stage motions")?;
        let sp = &plan.spectra;
        let stars = recs
            .inputs()
            .iter()
            .map(|r| no_slip_thresholds(&plan.physics, r, &sp.gamma2, &sp.periods_s, sp.max_step_fraction))
            .collect();
        Ok(Self { spectra, response, recs, stars })
    }
}

/// The optimum search (the stage's one costly sweep) over `shard`'s cases (all when `None`):
/// the elasto_plastic rows of `optimal_slip.parquet` with `case_index` and `runs` (exact runs
/// the search made).
pub fn sweep(plan: &Plan, results: &Path, shard: Option<Shard>) -> Result<(Rows, Slice)> {
    sweep_with(plan, &Inputs::read(plan, results)?, shard)
}

/// `optimal_slip.parquet` and every other table of the stage from the search's rows of every
/// case, and the manifest's notes and summary.
pub fn finish(plan: &Plan, results: &Path, rows: Rows, out: &Path) -> Result<Outcome> {
    let t0 = std::time::Instant::now();
    let inputs = Inputs::read(plan, results)?;
    let mut rows = rows;
    rows.wall_s += t0.elapsed().as_secs_f64();
    finish_with(plan, results, &inputs, rows, out)
}

fn finish_with(plan: &Plan, results: &Path, inputs: &Inputs, rows: Rows, out: &Path) -> Result<Outcome> {
    let t0 = std::time::Instant::now();
    let mut notes = Vec::new();
    let recs = inputs.recs.inputs();
    let (spectra, response, stars) = (&inputs.spectra, &inputs.response, &inputs.stars);
    let (n_inconsistent, synthetic) = no_slip(plan, &recs, stars, spectra, out)?;
    if n_inconsistent > 0 {
        notes.push(format!(
            "no_slip.parquet: {n_inconsistent} rows where the exact threshold τ* does not lie between the grid's \
             last slipping and first sticking τ (column consistent = false)"
        ));
    }
    let boundary_rows = no_slip_boundary(plan, response, out)?;
    let agreement_rows = model_agreement(spectra, response, out)?;
    let runs: i64 = rows.rows.i64s(RUNS)?.iter().sum();
    let optimum_rows = optimal_slip_table(plan, &recs, stars, spectra, rows.rows, out)?;
    notes.extend(super::tables_out::failure_notes("analysis", &rows.failures)?);
    super::tables_out::write_failures(out, &rows.failures)?;
    let n_claims = claims::write(plan, results, out, &recs)?;
    let failures = rows.failures.rows();
    Ok(Outcome {
        synthetic,
        notes,
        summary: json!({ "no_slip_inconsistent_rows": n_inconsistent, "no_slip_boundary_rows": boundary_rows,
                         "model_agreement_rows": agreement_rows, "optimal_slip_rows": optimum_rows, "optimum_exact_runs": runs, "claims": n_claims,
                         "cases": optimum_rows + failures, "failures": failures,
                         "wall_s": rows.wall_s + t0.elapsed().as_secs_f64() }),
    })
}

/// The rows of the spectra table at each grid point (record, model, γ², period), in table
/// order: one pass over the table instead of a scan per grid point (a record suite has 10⁶
/// rows and 10⁵ grid points).
struct GridIndex {
    rows: HashMap<(String, String, u64, u64), Vec<usize>>,
}

impl GridIndex {
    fn new(rec: &[String], model: &[String], gamma2: &[f64], period: &[f64]) -> Self {
        let mut rows: HashMap<_, Vec<usize>> = HashMap::new();
        for k in 0..rec.len() {
            rows.entry((rec[k].clone(), model[k].clone(), gamma2[k].to_bits(), period[k].to_bits()))
                .or_default()
                .push(k);
        }
        Self { rows }
    }

    /// The rows at (record, model, γ², period), in table order (none: empty).
    fn rows(&self, record: &str, model: &str, gamma2: f64, period: f64) -> &[usize] {
        self.rows
            .get(&(record.to_string(), model.to_string(), gamma2.to_bits(), period.to_bits()))
            .map_or(&[], Vec::as_slice)
    }
}

/// `no_slip.parquet` from the thresholds `stars[record][gamma2][period]`; returns the number of
/// inconsistent rows and whether any record is synthetic.
fn no_slip(
    plan: &Plan,
    recs: &[RecordInput<'_>],
    stars: &[Vec<Vec<NoSlip>>],
    spectra: &Table,
    out: &Path,
) -> Result<(usize, bool)> {
    let sp = &plan.spectra;
    let (rec, model, g2, tau, period, slips) = (
        spectra.strs("record")?,
        spectra.strs("model")?,
        spectra.f64s("gamma2")?,
        spectra.f64s("tau")?,
        spectra.f64s("period_s")?,
        spectra.i64s("slip_count")?,
    );
    let by_point = GridIndex::new(rec, model, g2, period);
    let mut c = NoSlipColumns::default();
    for (ri, input) in recs.iter().enumerate() {
        let (name, star) = (&input.name, &stars[ri]);
        for (gi, &g) in sp.gamma2.iter().enumerate() {
            for (pi, &t) in sp.periods_s.iter().enumerate() {
                let runs: Vec<(f64, bool)> =
                    by_point.rows(name, EP, g, t).iter().map(|&k| (tau[k], slips[k] > 0)).collect();
                let s = star[gi][pi];
                let b = bracket(s.tau_star, &runs);
                c.record.push(name.clone());
                c.synthetic.push(input.synthetic);
                c.gamma2.push(g);
                c.period_s.push(t);
                c.tau_star.push(s.tau_star);
                c.psa.push(s.psa_stiffened_g);
                c.slipped_max.push(b.slipped_max);
                c.stuck_min.push(b.stuck_min);
                c.consistent.push(b.consistent || runs.is_empty());
            }
        }
    }
    let bad = c.consistent.iter().filter(|x| !**x).count();
    let synthetic = recs.iter().any(|r| r.synthetic);
    let t = Table::new()
        .with(NS::RECORD, Column::Str(c.record))?
        .with(NS::SYNTHETIC, Column::Bool(c.synthetic))?
        .with(NS::GAMMA2, Column::F64(c.gamma2))?
        .with(NS::PERIOD_S, Column::F64(c.period_s))?
        .with(NS::TAU_STAR, Column::F64(c.tau_star))?
        .with(NS::PSA_STIFFENED_G, Column::F64(c.psa))?
        .with(NS::TAU_SLIPPED_MAX_GRID, Column::OptF64(c.slipped_max))?
        .with(NS::TAU_STUCK_MIN_GRID, Column::OptF64(c.stuck_min))?
        .with(NS::CONSISTENT, Column::Bool(c.consistent))?;
    write_parquet(&t, &out.join(NS::FILE))?;
    Ok((bad, synthetic))
}

#[derive(Default)]
struct NoSlipColumns {
    record: Vec<String>,
    synthetic: Vec<bool>,
    gamma2: Vec<f64>,
    period_s: Vec<f64>,
    tau_star: Vec<f64>,
    psa: Vec<f64>,
    slipped_max: Vec<Option<f64>>,
    stuck_min: Vec<Option<f64>>,
    consistent: Vec<bool>,
}

/// `no_slip_boundary.parquet`: one row per (γ², τ) of the frequency response.
fn no_slip_boundary(plan: &Plan, response: &Table, out: &Path) -> Result<usize> {
    let fr = &plan.frequency_response;
    let (model, g2, tau, beta, norm, slipped) = (
        response.strs("model")?,
        response.f64s("gamma2")?,
        response.f64s("tau")?,
        response.f64s("beta")?,
        response.f64s("normalized")?,
        response.bools("slipped")?,
    );
    let (mut gs, mut ts, mut exact, mut rule, mut grid, mut peak, mut root) =
        (vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
    for &g in &fr.gamma2 {
        for &t in &fr.tau {
            let mut rows: Vec<(f64, f64, bool)> = (0..response.rows())
                .filter(|&k| model[k] == EP && g2[k] == g && tau[k] == t)
                .map(|k| (beta[k], norm[k], slipped[k]))
                .collect();
            rows.sort_by(|a, b| a.0.total_cmp(&b.0));
            let (p, ns) = grid_peak_and_no_slip(&rows);
            gs.push(g);
            ts.push(t);
            exact.push(beta_no_slip(&plan.physics, fr.force_amplitude_n, g, t));
            rule.push(1.0 + 2.0 * g);
            grid.push(if rows.is_empty() { None } else { ns });
            peak.push(p);
            root.push((1.0 + g).sqrt());
        }
    }
    let n = gs.len();
    let t = Table::new()
        .with(NB::GAMMA2, Column::F64(gs))?
        .with(NB::TAU, Column::F64(ts))?
        .with(NB::BETA_NO_SLIP_EXACT, Column::OptF64(exact))?
        .with(NB::BETA_RULE_PAPER, Column::F64(rule))?
        .with(NB::BETA_NO_SLIP_GRID, Column::OptF64(grid))?
        .with(NB::BETA_PEAK_GRID, Column::OptF64(peak))?
        .with(NB::SQRT_1_PLUS_GAMMA2, Column::F64(root))?;
    write_parquet(&t, &out.join(NB::FILE))?;
    Ok(n)
}

/// One compared pair: its keys, Π_α and damper_assembly / elasto_plastic − 1.
struct Pair {
    study: &'static str,
    record: String,
    gamma2: f64,
    tau: f64,
    period_s: Option<f64>,
    beta: Option<f64>,
    pi_alpha: f64,
    ratio_minus_1: f64,
}

/// `model_agreement.parquet` and `model_agreement_summary.parquet`.
fn model_agreement(spectra: &Table, response: &Table, out: &Path) -> Result<usize> {
    let mut pairs = Vec::new();
    {
        let (rec, model, g2, tau, period, peak, pi) = (
            spectra.strs("record")?,
            spectra.strs("model")?,
            spectra.f64s("gamma2")?,
            spectra.f64s("tau")?,
            spectra.f64s("period_s")?,
            spectra.f64s("peak_disp_m")?,
            spectra.f64s("pi_alpha")?,
        );
        let key = |k: usize| (rec[k].as_str(), g2[k].to_bits(), tau[k].to_bits(), period[k].to_bits());
        let ep: std::collections::HashMap<_, usize> =
            (0..spectra.rows()).filter(|&k| model[k] == EP).map(|k| (key(k), k)).collect();
        for k in (0..spectra.rows()).filter(|&k| model[k] == DA) {
            if let Some(&e) = ep.get(&key(k)) {
                pairs.push(Pair {
                    study: "spectra",
                    record: rec[k].clone(),
                    gamma2: g2[k],
                    tau: tau[k],
                    period_s: Some(period[k]),
                    beta: None,
                    pi_alpha: pi[k],
                    ratio_minus_1: peak[k] / peak[e] - 1.0,
                });
            }
        }
    }
    {
        let (model, g2, tau, beta, amp, pi) = (
            response.strs("model")?,
            response.f64s("gamma2")?,
            response.f64s("tau")?,
            response.f64s("beta")?,
            response.f64s("amplitude_m")?,
            response.f64s("pi_alpha")?,
        );
        let key = |k: usize| (g2[k].to_bits(), tau[k].to_bits(), beta[k].to_bits());
        let ep: std::collections::HashMap<_, usize> =
            (0..response.rows()).filter(|&k| model[k] == EP).map(|k| (key(k), k)).collect();
        for k in (0..response.rows()).filter(|&k| model[k] == DA) {
            if let Some(&e) = ep.get(&key(k)) {
                pairs.push(Pair {
                    study: "frequency_response",
                    record: String::new(),
                    gamma2: g2[k],
                    tau: tau[k],
                    period_s: None,
                    beta: Some(beta[k]),
                    pi_alpha: pi[k],
                    ratio_minus_1: amp[k] / amp[e] - 1.0,
                });
            }
        }
    }
    let t = Table::new()
        .with(MA::STUDY, Column::Str(pairs.iter().map(|p| p.study.to_string()).collect()))?
        .with(MA::RECORD, Column::Str(pairs.iter().map(|p| p.record.clone()).collect()))?
        .with(MA::GAMMA2, Column::F64(pairs.iter().map(|p| p.gamma2).collect()))?
        .with(MA::TAU, Column::F64(pairs.iter().map(|p| p.tau).collect()))?
        .with(MA::PERIOD_S, Column::OptF64(pairs.iter().map(|p| p.period_s).collect()))?
        .with(MA::BETA, Column::OptF64(pairs.iter().map(|p| p.beta).collect()))?
        .with(MA::PI_ALPHA, Column::F64(pairs.iter().map(|p| p.pi_alpha).collect()))?
        .with(
            "assembly_over_elasto_plastic_minus_1",
            Column::F64(pairs.iter().map(|p| p.ratio_minus_1).collect()),
        )?;
    write_parquet(&t, &out.join(MA::FILE))?;
    let mut summary = SummaryColumns::default();
    for study in ["spectra", "frequency_response"] {
        let rows: Vec<(f64, f64)> =
            pairs.iter().filter(|p| p.study == study).map(|p| (p.pi_alpha, p.ratio_minus_1)).collect();
        for d in sweep::analysis::agreement_by_decade(&rows) {
            summary.study.push(study.to_string());
            summary.lo.push(d.decade_lo);
            summary.hi.push(d.decade_lo * 10.0);
            summary.rows.push(d.rows as i64);
            summary.within.iter_mut().zip(d.within).for_each(|(c, w)| c.push(w));
        }
    }
    let [w1, w5, w10] = summary.within;
    let t = Table::new()
        .with(MS::STUDY, Column::Str(summary.study))?
        .with(MS::PI_ALPHA_DECADE_LO, Column::F64(summary.lo))?
        .with(MS::PI_ALPHA_DECADE_HI, Column::F64(summary.hi))?
        .with(MS::ROWS, Column::I64(summary.rows))?
        .with(MS::SHARE_WITHIN_1PCT, Column::F64(w1))?
        .with(MS::SHARE_WITHIN_5PCT, Column::F64(w5))?
        .with(MS::SHARE_WITHIN_10PCT, Column::F64(w10))?;
    write_parquet(&t, &out.join(MS::FILE))?;
    Ok(pairs.len())
}

#[derive(Default)]
struct SummaryColumns {
    study: Vec<String>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    rows: Vec<i64>,
    within: [Vec<f64>; 3],
}

/// The cases of the optimum search: each record, γ² and period that the spectra have.
fn optimum_cases(
    plan: &Plan,
    recs: &[RecordInput<'_>],
    stars: &[Vec<Vec<NoSlip>>],
    spectra: &Table,
) -> Result<Vec<OptimumCase>> {
    let sp = &plan.spectra;
    let (rec, period, bare) =
        (spectra.strs("record")?, spectra.f64s("period_s")?, spectra.f64s("bare_peak_disp_m")?);
    // the bare frame's peak of each (record, period), as the spectra stage normalised by it
    // (from its first row)
    let mut first: HashMap<(&str, u64), usize> = HashMap::new();
    for k in 0..spectra.rows() {
        first.entry((rec[k].as_str(), period[k].to_bits())).or_insert(k);
    }
    let bare_of = |r: &str, t: f64| first.get(&(r, t.to_bits())).map(|&k| bare[k]);
    let mut cases = Vec::new();
    for (ri, r) in recs.iter().enumerate() {
        for (gi, &g) in sp.gamma2.iter().enumerate() {
            for (pi, &t) in sp.periods_s.iter().enumerate() {
                if let Some(b) = bare_of(&r.name, t) {
                    cases.push(OptimumCase {
                        record: ri,
                        gamma2: g,
                        period_s: t,
                        tau_star: stars[ri][gi][pi].tau_star,
                        bare_peak_m: b,
                    });
                }
            }
        }
    }
    Ok(cases)
}

/// The part's column of exact runs per search (summed into the manifest, not a table column).
const RUNS: &str = "runs";

fn sweep_with(plan: &Plan, inputs: &Inputs, shard: Option<Shard>) -> Result<(Rows, Slice)> {
    let recs = inputs.recs.inputs();
    let cases = optimum_cases(plan, &recs, &inputs.stars, &inputs.spectra)?;
    let slice = Slice::select(&sweep::optimum::optimum_costs(&recs, &cases), shard, 1);
    let report =
        optimal_slip(&plan.physics, &recs, &cases[slice.range.clone()], BAND, &crate::progress::draw)
            .offset(slice.range.start);
    eprintln!("{}", report.summary_line("analysis: optimal slip (elasto_plastic, continuous)"));
    let mut c = OptimumColumns::default();
    for (i, o) in &report.rows {
        let k = &cases[*i];
        c.push(
            &recs[k.record].name,
            EP,
            k.gamma2,
            k.period_s,
            k.tau_star,
            ("continuous", o.at_search_floor),
            [o.tau_opt, o.normalized_at_opt, o.tau_band_lo, o.tau_band_hi],
        );
    }
    let t = c
        .table()?
        .with(CASE_INDEX, Column::I64(report.rows.iter().map(|(i, _)| *i as i64).collect()))?
        .with(RUNS, Column::I64(report.rows.iter().map(|(_, o)| o.runs as i64).collect()))?;
    let failures = super::tables_out::failures_table(&report.failures)?;
    Ok((Rows { rows: t, failures, wall_s: report.wall_s }, slice))
}

/// `optimal_slip.parquet`: per record, model, γ² and period, the τ of the smallest normalised
/// peak — elasto_plastic by a continuous search with the exact integrator over (0, τ*] (the
/// search's `rows`, in case order), damper_assembly on the spectra grid — its 5 % band and
/// τ_opt/τ*. Returns its row count.
fn optimal_slip_table(
    plan: &Plan,
    recs: &[RecordInput<'_>],
    stars: &[Vec<Vec<NoSlip>>],
    spectra: &Table,
    rows: Table,
    out: &Path,
) -> Result<usize> {
    let sp = &plan.spectra;
    let (rec, model, g2, tau, period, norm) = (
        spectra.strs("record")?,
        spectra.strs("model")?,
        spectra.f64s("gamma2")?,
        spectra.f64s("tau")?,
        spectra.f64s("period_s")?,
        spectra.f64s("normalized")?,
    );
    let by_point = GridIndex::new(rec, model, g2, period);
    let mut c = OptimumColumns::default();
    // damper_assembly on the grid
    for (ri, r) in recs.iter().enumerate() {
        for (gi, &g) in sp.gamma2.iter().enumerate() {
            for (pi, &t) in sp.periods_s.iter().enumerate() {
                let mut runs: Vec<(f64, f64)> =
                    by_point.rows(&r.name, DA, g, t).iter().map(|&k| (tau[k], norm[k])).collect();
                runs.sort_by(|a, b| a.0.total_cmp(&b.0));
                let Some(best) = (0..runs.len()).min_by(|&a, &b| runs[a].1.total_cmp(&runs[b].1)) else {
                    continue;
                };
                let limit = runs[best].1 * (1.0 + BAND);
                let (mut lo, mut hi) = (best, best);
                while lo > 0 && runs[lo - 1].1 <= limit {
                    lo -= 1;
                }
                while hi + 1 < runs.len() && runs[hi + 1].1 <= limit {
                    hi += 1;
                }
                let star = stars[ri][gi][pi].tau_star;
                let at_floor = best == 0;
                c.push(
                    &r.name,
                    DA,
                    g,
                    t,
                    star,
                    ("grid", at_floor),
                    [runs[best].0, runs[best].1, runs[lo].0, runs[hi].0],
                );
            }
        }
    }
    let t = Table::concat(&[rows.without(CASE_INDEX).without(RUNS), c.table()?])?;
    write_parquet(&t, &out.join(OS::FILE))?;
    Ok(t.rows())
}

#[derive(Default)]
struct OptimumColumns {
    record: Vec<String>,
    model: Vec<String>,
    gamma2: Vec<f64>,
    period_s: Vec<f64>,
    tau_opt: Vec<f64>,
    normalized: Vec<f64>,
    tau_star: Vec<f64>,
    ratio: Vec<f64>,
    band_lo: Vec<f64>,
    band_hi: Vec<f64>,
    method: Vec<String>,
    at_floor: Vec<bool>,
}

impl OptimumColumns {
    /// `optimal_slip.parquet`'s columns.
    fn table(self) -> Result<Table> {
        Ok(Table::new()
            .with(OS::RECORD, Column::Str(self.record))?
            .with(OS::MODEL, Column::Str(self.model))?
            .with(OS::GAMMA2, Column::F64(self.gamma2))?
            .with(OS::PERIOD_S, Column::F64(self.period_s))?
            .with(OS::TAU_OPT, Column::F64(self.tau_opt))?
            .with(OS::NORMALIZED_AT_OPT, Column::F64(self.normalized))?
            .with(OS::TAU_STAR, Column::F64(self.tau_star))?
            .with(OS::TAU_OPT_OVER_TAU_STAR, Column::F64(self.ratio))?
            .with(OS::TAU_BAND_LO, Column::F64(self.band_lo))?
            .with(OS::TAU_BAND_HI, Column::F64(self.band_hi))?
            .with(OS::METHOD, Column::Str(self.method))?
            .with(OS::AT_SEARCH_FLOOR, Column::Bool(self.at_floor))?)
    }

    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        record: &str,
        model: &str,
        gamma2: f64,
        period_s: f64,
        tau_star: f64,
        (method, at_floor): (&str, bool),
        [opt, norm, lo, hi]: [f64; 4],
    ) {
        self.at_floor.push(at_floor);
        self.record.push(record.into());
        self.model.push(model.into());
        self.gamma2.push(gamma2);
        self.period_s.push(period_s);
        self.tau_opt.push(opt);
        self.normalized.push(norm);
        self.tau_star.push(tau_star);
        self.ratio.push(opt / tau_star);
        self.band_lo.push(lo);
        self.band_hi.push(hi);
        self.method.push(method.into());
    }
}
