//! The harmonic studies: the validation case (Figs 3–4) and the frequency response (Figs 5–6).

use crate::par::{SweepReport, par_map};
use crate::progress::OnProgress;
use crate::steady::steady_state;
use models::linear::steady_amplitude;
use models::{DamperKind, DamperSpec, EnergyAccount, Frame, Harmonic, Observation};
use solvers::{Case, EnergyHistorySink, Excitation, HistorySink, Integrator, Pair, PeakSink, RunStats};
use study::{FrequencyPlan, Physics, ValidationPlan};

/// Relative distance to f_s that counts as slipping: exact for the rate-independent models; the
/// regularised slider's force only tends to f_s, so 5 % there.
pub fn slip_tolerance(kind: DamperKind) -> f64 {
    if kind.is_regularised() { 0.05 } else { 1e-9 }
}

/// The damper of a grid point: slip load τ (f_s = τ m g) and γ², α from `[physics]`.
pub fn damper_at(physics: &Physics, kind: DamperKind, gamma2: f64, tau: f64) -> DamperSpec {
    DamperSpec {
        kind,
        gamma2,
        slip_force_n: tau * physics.mass_kg * physics.g_mps2,
        alpha_s_per_m: physics.alpha_s_per_m,
    }
}

/// One model's run of the validation case.
#[derive(Clone, Debug)]
pub struct ValidationRun {
    /// Model.
    pub model: DamperKind,
    /// Integrator used.
    pub integrator: Integrator,
    /// The history, thinned to the plan's output interval.
    pub points: Vec<Observation>,
    /// The energy account at t = 0 and about every output interval (step ends).
    pub energy: Vec<(f64, EnergyAccount)>,
    /// Peaks over the run.
    pub peaks: PeakSink,
    /// Work and energy.
    pub stats: RunStats,
}

/// The validation case for each model of the plan.
pub fn validation(
    plan: &ValidationPlan,
    physics: &Physics,
    progress: OnProgress<'_>,
) -> SweepReport<ValidationRun> {
    let models: Vec<(DamperKind, Integrator)> =
        plan.models.iter().map(|&(k, i)| (k, i.unwrap_or_else(|| solvers::default_integrator(k)))).collect();
    par_map(
        "validation",
        progress,
        &models,
        |(k, i)| format!("model {k}, integrator {i}"),
        |&(model, integrator)| {
            let frame = Frame::new(physics.mass_kg, plan.omega_rad_s, physics.xi)?;
            let damper = DamperSpec {
                kind: model,
                gamma2: plan.gamma2,
                slip_force_n: plan.slip_force_n,
                alpha_s_per_m: physics.alpha_s_per_m,
            };
            let h = Harmonic::new(plan.force_amplitude_n, plan.forcing_rad_s)?;
            let case = Case {
                frame,
                damper,
                excitation: Excitation::Harmonic(h),
                t_end_s: plan.t_end_s,
                integrator,
            };
            let mut hist = HistorySink::new(plan.output_interval_s);
            let mut peaks = PeakSink::new(plan.slip_force_n, slip_tolerance(model));
            let mut energy = EnergyHistorySink::new(plan.output_interval_s);
            let stats = solvers::simulate(&case, &mut Pair(&mut hist, &mut Pair(&mut peaks, &mut energy)))?;
            Ok(ValidationRun {
                model,
                integrator,
                points: hist.finish(),
                energy: energy.finish(),
                peaks,
                stats,
            })
        },
    )
}

/// One row of the frequency-response table.
#[derive(Clone, Debug, PartialEq)]
pub struct FrequencyRow {
    /// Model.
    pub model: DamperKind,
    /// Integrator.
    pub integrator: Integrator,
    /// γ² (friction_only has no staging: its rows repeat for every γ²).
    pub gamma2: f64,
    /// τ.
    pub tau: f64,
    /// Slip force f_s = τ m g, N.
    pub slip_force_n: f64,
    /// β = λ/ω.
    pub beta: f64,
    /// Frame ω, rad/s.
    pub omega_rad_s: f64,
    /// Steady max |u|, m.
    pub amplitude_m: f64,
    /// Steady half peak-to-peak, m.
    pub half_peak_to_peak_m: f64,
    /// Bare frame's steady amplitude (closed form), m.
    pub bare_amplitude_m: f64,
    /// amplitude / bare.
    pub normalized: f64,
    /// Did the slider reach its slip force?
    pub slipped: bool,
    /// Forcing cycles integrated (those skipped by extrapolations not counted).
    pub cycles: u32,
    /// Poincaré extrapolations made (jumps to the fixed point of the fitted cycle map).
    pub extrapolations: u32,
    /// Did the steady-state test pass before the cap?
    pub converged: bool,
    /// Π_α = α A λ / k: the regularisation's dimensionless group (large: Coulomb-like).
    pub pi_alpha: f64,
    /// Energy residual of the run, relative.
    pub energy_residual: f64,
}

#[derive(Clone, Copy, Debug)]
struct FreqCase {
    model: DamperKind,
    integrator: Integrator,
    gamma2: f64,
    tau: f64,
    beta: f64,
}

/// The frequency response's case list, in the order model, γ², τ, β (friction_only, which
/// does not depend on γ², at the first γ² only).
fn frequency_cases(plan: &FrequencyPlan) -> Vec<FreqCase> {
    let mut cases = Vec::new();
    for &(model, choice) in &plan.models {
        let integrator =
            choice.unwrap_or_else(|| crate::steady::default_integrator(model, plan.steady.rel_tol));
        let gammas: &[f64] = if model.has_staging() { &plan.gamma2 } else { &plan.gamma2[..1] };
        for &gamma2 in gammas {
            for &tau in &plan.tau {
                for &beta in &plan.beta {
                    cases.push(FreqCase { model, integrator, gamma2, tau, beta });
                }
            }
        }
    }
    cases
}

/// The estimated cost of each case of [`frequency_response_part`]'s list, in case order
/// ([`crate::cost::steady_case`]).
pub fn frequency_costs(plan: &FrequencyPlan) -> Vec<f64> {
    frequency_cases(plan).iter().map(|c| crate::cost::steady_case(c.model, c.gamma2, c.tau, c.beta)).collect()
}

/// The frequency response over the plan's grid, in the order model, γ², τ, β.
pub fn frequency_response(
    plan: &FrequencyPlan,
    physics: &Physics,
    progress: OnProgress<'_>,
) -> SweepReport<FrequencyRow> {
    let report = frequency_response_part(plan, physics, 0..usize::MAX, progress);
    expand_unstaged(report, &plan.gamma2)
}

/// The cases `range` (clipped) of the frequency response's case list, with their indices in
/// it, before friction_only's rows are repeated for every γ² ([`unstaged_expansion`] says how
/// [`frequency_response`] does that).
pub fn frequency_response_part(
    plan: &FrequencyPlan,
    physics: &Physics,
    range: std::ops::Range<usize>,
    progress: OnProgress<'_>,
) -> SweepReport<FrequencyRow> {
    let all = frequency_cases(plan);
    let range = range.start.min(all.len())..range.end.min(all.len());
    let cases = &all[range.clone()];
    let lambda = plan.forcing_rad_s;
    let amp = plan.force_amplitude_n;
    par_map(
        "frequency_response",
        progress,
        cases,
        |c| format!("model {}, gamma2 {}, tau {}, beta {}", c.model, c.gamma2, c.tau, c.beta),
        |c| {
            let frame = Frame::new(physics.mass_kg, lambda / c.beta, physics.xi)?;
            let damper = damper_at(physics, c.model, c.gamma2, c.tau);
            let f_s = damper.slip_force_n;
            let h = Harmonic::new(amp, lambda)?;
            let case = Case {
                frame,
                damper,
                excitation: Excitation::Harmonic(h),
                t_end_s: 0.0,
                integrator: c.integrator,
            };
            let s = steady_state(&case, &plan.steady, slip_tolerance(c.model))?;
            let bare = steady_amplitude(&frame, amp, lambda);
            Ok(FrequencyRow {
                model: c.model,
                integrator: c.integrator,
                gamma2: c.gamma2,
                tau: c.tau,
                slip_force_n: f_s,
                beta: c.beta,
                omega_rad_s: frame.omega(),
                amplitude_m: s.amplitude_m,
                half_peak_to_peak_m: s.half_peak_to_peak_m,
                bare_amplitude_m: bare,
                normalized: s.amplitude_m / bare,
                slipped: s.max_damper_force_n >= f_s * (1.0 - slip_tolerance(c.model)),
                cycles: s.cycles,
                extrapolations: s.jumps,
                converged: s.converged,
                pi_alpha: physics.alpha_s_per_m * amp * lambda / frame.stiffness(),
                energy_residual: s.stats.energy.relative_residual(),
            })
        },
    )
    .offset(range.start)
}

/// How the rows of models without staging are repeated for every γ², in table order: for
/// rows of models `models` (in case order), the list of (row, `Some(k)`: with γ² number k /
/// `None`: as it is) that makes the table. A run of consecutive rows of one unstaged model is
/// repeated whole for each γ² in turn.
pub fn unstaged_expansion(models: &[DamperKind], n_gamma2: usize) -> Vec<(usize, Option<usize>)> {
    let mut out = Vec::new();
    let mut block: Vec<usize> = Vec::new();
    let flush = |block: &mut Vec<usize>, out: &mut Vec<(usize, Option<usize>)>| {
        for g in 0..n_gamma2 {
            out.extend(block.iter().map(|&i| (i, Some(g))));
        }
        block.clear();
    };
    for (i, m) in models.iter().enumerate() {
        if m.has_staging() {
            flush(&mut block, &mut out);
            out.push((i, None));
        } else {
            if block.last().is_some_and(|&b| models[b] != *m) {
                flush(&mut block, &mut out);
            }
            block.push(i);
        }
    }
    flush(&mut block, &mut out);
    out
}

/// Repeat the rows of models without staging for every γ², in table order.
fn expand_unstaged(r: SweepReport<FrequencyRow>, gamma2: &[f64]) -> SweepReport<FrequencyRow> {
    let models: Vec<DamperKind> = r.rows.iter().map(|(_, row)| row.model).collect();
    let rows: Vec<(usize, FrequencyRow)> = unstaged_expansion(&models, gamma2.len())
        .into_iter()
        .map(|(k, g)| {
            let (i, row) = &r.rows[k];
            (*i, FrequencyRow { gamma2: g.map_or(row.gamma2, |g| gamma2[g]), ..row.clone() })
        })
        .collect();
    let n_extra = rows.len() + r.failures.len();
    SweepReport { rows, failures: r.failures, cases: n_extra.max(r.cases), wall_s: r.wall_s }
}
