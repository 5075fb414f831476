//! The response-spectrum study (Figs 8–11): peak |u| of the damped frame under each record,
//! normalised by the bare frame's peak at the same period and ξ.
//!
//! The input is linear between the record's samples (the exact integrators follow it exactly,
//! on a grid of a quarter of the shortest period in play, T/√(1+γ²), where they look for events:
//! their results do not depend on it; RODAS4 ends a step on every sample). The bare frame's
//! spectrum, the normaliser, is sub-stepped to at most `max_step_fraction` of the period (which
//! matters only for `peak = "samples"`: PEER's convention is a tenth). With
//! `peak = "continuous"` the peak is the maximum of the continuous solution: located exactly
//! inside steps by the exact integrators, on the cubic Hermite interpolant by RODAS4 and RK4.

use crate::error::CaseError;
use crate::par::{SweepReport, par_map_grouped};
use crate::progress::{OnProgress, Progress};
use crate::studies::{damper_at, slip_tolerance};
use models::{DamperKind, Frame, GroundMotion};
use solvers::spectrum::{ElasticPeaks, SpectrumOptions, elastic_spectrum};
use solvers::{Case, Excitation, Integrator, PeakSink, RunStats};
use study::{Physics, SpectraPlan};

/// A scaled record as the study needs it.
#[derive(Clone, Debug)]
pub struct RecordInput<'a> {
    /// Record name.
    pub name: String,
    /// Synthetic stand-in?
    pub synthetic: bool,
    /// Sample interval, s.
    pub dt_s: f64,
    /// Scaled ground acceleration, m/s².
    pub accel_mps2: &'a [f64],
}

/// One row of the spectra table.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectrumRow {
    /// Index of the record in the input list.
    pub record: usize,
    /// Model.
    pub model: DamperKind,
    /// Integrator.
    pub integrator: Integrator,
    /// γ².
    pub gamma2: f64,
    /// τ.
    pub tau: f64,
    /// Natural period of the bare frame, s.
    pub period_s: f64,
    /// Peak |u| with the damper, m.
    pub peak_disp_m: f64,
    /// Time of the peak, s.
    pub peak_time_s: f64,
    /// Peak |u| of the bare frame, m.
    pub bare_peak_disp_m: f64,
    /// peak / bare.
    pub normalized: f64,
    /// Slip episodes.
    pub slip_count: u64,
    /// Largest |damper force|, N.
    pub max_damper_force_n: f64,
    /// Energy dissipated by the slider, J.
    pub dissipated_energy_j: f64,
    /// Work of the ground motion on the frame (−∫ m a_g u̇ dt), J.
    pub input_energy_j: f64,
    /// Relative energy residual.
    pub energy_residual: f64,
    /// The bare frame's peak |u̇| at this period (at the sub-step instants), m/s.
    pub bare_peak_vel_mps: f64,
    /// Π_α = α × the bare frame's peak |u̇| at this period: how sharp the regularised slider is
    /// on this record's velocity scale (the spectra's analogue of the frequency response's
    /// α A λ / k; large is Coulomb-like).
    pub pi_alpha: f64,
}

/// Cases run together by the interleaving kernel; a part of the case list that starts at a
/// multiple of it groups its cases as the whole list does.
pub const LANES: usize = 4;

#[derive(Clone, Copy, Debug)]
struct SpecCase {
    record: usize,
    model: DamperKind,
    integrator: Integrator,
    gamma2: f64,
    tau: f64,
    period: usize,
}

/// One run of a spectra grid point: the frame of period `period_s` with damper `kind` (γ², τ)
/// under the whole record, from rest, and the peak sink that reads it.
pub fn record_case<'a>(
    physics: &Physics,
    rec: &RecordInput<'a>,
    period_s: f64,
    kind: DamperKind,
    gamma2: f64,
    tau: f64,
    integrator: Integrator,
) -> Result<(Case<'a>, PeakSink), CaseError> {
    let frame = Frame::with_period(physics.mass_kg, period_s, physics.xi)?;
    let damper = damper_at(physics, kind, gamma2, tau);
    let g = GroundMotion::new(physics.mass_kg, rec.dt_s, rec.accel_mps2)?;
    let case = Case { frame, damper, excitation: Excitation::Ground(g), t_end_s: g.duration(), integrator };
    Ok((case, PeakSink::new(damper.slip_force_n, slip_tolerance(kind))))
}

/// The bare frame's peaks per record and period: the displacement is the normaliser, the
/// velocity the scale of Π_α. Progress (`bare spectra`) is reported a record at a time.
pub fn bare_spectra(
    plan: &SpectraPlan,
    physics: &Physics,
    records: &[RecordInput<'_>],
    progress: OnProgress<'_>,
) -> Vec<Vec<ElasticPeaks>> {
    const LABEL: &str = "bare spectra";
    let opts = SpectrumOptions { xi: physics.xi, max_step_fraction: plan.max_step_fraction, peak: plan.peak };
    progress(Progress::Started { label: LABEL, total: records.len() });
    let bare = records
        .iter()
        .map(|r| {
            let peaks = elastic_spectrum(&plan.periods_s, r.dt_s, r.accel_mps2, &opts);
            progress(Progress::Advanced { label: LABEL, done: 1 });
            peaks
        })
        .collect();
    progress(Progress::Finished { label: LABEL });
    bare
}

/// The spectra's case list, in the order record, model, γ², τ, period.
fn cases(plan: &SpectraPlan, records: usize) -> Vec<SpecCase> {
    let mut cases = Vec::new();
    for record in 0..records {
        for &(model, choice) in &plan.models {
            let integrator = choice.unwrap_or_else(|| solvers::default_integrator(model));
            for &gamma2 in &plan.gamma2 {
                for &tau in &plan.tau {
                    for period in 0..plan.periods_s.len() {
                        cases.push(SpecCase { record, model, integrator, gamma2, tau, period });
                    }
                }
            }
        }
    }
    cases
}

/// The estimated cost of each case of [`spectra`], in case order ([`crate::cost::record_run`]).
pub fn spectra_costs(plan: &SpectraPlan, records: &[RecordInput<'_>]) -> Vec<f64> {
    cases(plan, records.len())
        .iter()
        .map(|c| {
            let r = &records[c.record];
            crate::cost::record_run(
                c.integrator,
                r.accel_mps2.len(),
                r.dt_s,
                plan.periods_s[c.period],
                c.gamma2,
                c.tau,
            )
        })
        .collect()
}

/// The spectra over the plan's grid, in the order record, model, γ², τ, period.
pub fn spectra(
    plan: &SpectraPlan,
    physics: &Physics,
    records: &[RecordInput<'_>],
    progress: OnProgress<'_>,
) -> SweepReport<SpectrumRow> {
    spectra_part(plan, physics, records, 0..usize::MAX, progress)
}

/// The cases `range` of [`spectra`]'s list (clipped to it), with their indices in the whole
/// list: the same rows, bit for bit, as the whole sweep gives them (start the range at a
/// multiple of [`LANES`] to group the cases as it does).
pub fn spectra_part(
    plan: &SpectraPlan,
    physics: &Physics,
    records: &[RecordInput<'_>],
    range: std::ops::Range<usize>,
    progress: OnProgress<'_>,
) -> SweepReport<SpectrumRow> {
    let all = cases(plan, records.len());
    let range = range.start.min(all.len())..range.end.min(all.len());
    let cases = &all[range.clone()];
    let mut needed = vec![false; records.len()];
    cases.iter().for_each(|c| needed[c.record] = true);
    let used: Vec<RecordInput<'_>> =
        records.iter().zip(&needed).filter(|(_, n)| **n).map(|(r, _)| r.clone()).collect();
    let mut bare_used = bare_spectra(plan, physics, &used, progress).into_iter();
    let bare: Vec<Vec<ElasticPeaks>> =
        needed.iter().map(|&n| if n { bare_used.next().unwrap_or_default() } else { Vec::new() }).collect();
    // the case and its peak sink, or why it cannot run
    let setup = |c: &SpecCase| {
        record_case(
            physics,
            &records[c.record],
            plan.periods_s[c.period],
            c.model,
            c.gamma2,
            c.tau,
            c.integrator,
        )
    };
    let row = |c: &SpecCase, peaks: &PeakSink, stats: RunStats| {
        let bare_peak = bare[c.record][c.period].disp_m;
        SpectrumRow {
            record: c.record,
            model: c.model,
            integrator: c.integrator,
            gamma2: c.gamma2,
            tau: c.tau,
            period_s: plan.periods_s[c.period],
            peak_disp_m: peaks.peak_disp,
            peak_time_s: peaks.peak_time,
            bare_peak_disp_m: bare_peak,
            normalized: peaks.peak_disp / bare_peak,
            slip_count: peaks.slip_count,
            max_damper_force_n: peaks.max_damper_force,
            dissipated_energy_j: stats.energy.damper,
            input_energy_j: stats.energy.input,
            energy_residual: stats.energy.relative_residual(),
            bare_peak_vel_mps: bare[c.record][c.period].vel_mps,
            pi_alpha: physics.alpha_s_per_m * bare[c.record][c.period].vel_mps,
        }
    };
    // cases LANES at a time: neighbouring periods of one record, model, γ² and τ, which the
    // RODAS4 kernel interleaves (solvers::simulate_lanes; the same numbers as one at a time)
    par_map_grouped(
        "spectra",
        progress,
        cases,
        LANES,
        |c| {
            format!(
                "record {}, model {}, gamma2 {}, tau {}, period {} s",
                records[c.record].name, c.model, c.gamma2, c.tau, plan.periods_s[c.period]
            )
        },
        |group| {
            let run_alone = |c: &SpecCase| -> Result<SpectrumRow, CaseError> {
                let (case, mut peaks) = setup(c)?;
                let stats = solvers::simulate(&case, &mut peaks)?;
                Ok(row(c, &peaks, stats))
            };
            let Ok(group) = <&[SpecCase; LANES]>::try_from(group) else {
                return group.iter().map(run_alone).collect();
            };
            let set: Vec<_> = group.iter().map(setup).collect();
            if set.iter().any(Result::is_err) {
                return group.iter().map(run_alone).collect();
            }
            let mut set: Vec<(Case<'_>, PeakSink)> = set.into_iter().flatten().collect();
            let (cases, peaks): (Vec<_>, Vec<_>) = set.iter_mut().map(|(c, p)| (&*c, p)).unzip();
            let (Ok(cases), Ok(peaks)) =
                (<[&Case<'_>; LANES]>::try_from(cases), <[&mut PeakSink; LANES]>::try_from(peaks))
            else {
                return group.iter().map(run_alone).collect();
            };
            let runs = solvers::simulate_lanes(cases, peaks);
            runs.into_iter()
                .zip(&set)
                .zip(group)
                .map(|((r, (_, peaks)), c)| r.map(|st| row(c, peaks, st)).map_err(CaseError::from))
                .collect()
        },
    )
    .offset(range.start)
}
