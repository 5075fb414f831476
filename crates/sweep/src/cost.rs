//! Estimated cost of one case, for splitting a sweep into parts of equal wall time
//! (`fdamp stage NAME --shard K/N`). Only ratios between cases matter; the unit is about a
//! microsecond of one core on the machine the constants were calibrated on.
//!
//! The constants were fitted to per-case wall times of the paper's grids, measured one thread
//! at a time with the release build (docs/performance.md, "Sharding"): per-case costs there
//! span 200× (frequency response) and 60× (spectra), and a split by case count is off by up
//! to 40 % at two parts and 90 % at eight, where these estimates stay within 5 % and 15 %.
//!
//! - **Spectra** (and each run of the optimum search): the integrators end a step on every
//!   record sample and take a few more per cycle of the frame's stiffest period
//!   T/√(1+γ²), so the cost is `w × npts × (1 + 6 dt √(1+γ²) / T) × τ^(−0.1)` (more slip at
//!   small τ: more events); `w` = 1 for the exact integrator, 2.5 for the adaptive and implicit
//!   ones (RODAS4 solves a linear system per stage; measured 2.5× over the grid); fixed-step
//!   methods cost their step count.
//! - **Frequency response**: a steady state costs cycles × steps per cycle, both of which grow
//!   towards low β (more frame cycles per forcing cycle) and with stiffness; the fit is a power
//!   law per model, `w β^a (1+γ²)^b τ^c` (friction_only: flat; damper_assembly:
//!   0.18 β^−0.17 (1+γ²)^0.30 τ^−0.35; elasto_plastic: 0.039 β^−0.46 (1+γ²)^0.76 τ^−0.27, ms).

use models::DamperKind;
use solvers::Integrator;

/// The relative cost of a step of `integrator` on a record, and, for fixed-step methods, their
/// step (the cost is then their step count, whatever the record's sampling).
fn record_weight(integrator: Integrator) -> (f64, Option<f64>) {
    match integrator {
        Integrator::Exact { .. } => (1.0, None),
        Integrator::Rk4 { dt_s } | Integrator::Newmark { dt_s } => (0.5, Some(dt_s)),
        _ => (2.5, None),
    }
}

/// One run of the frame of period `period_s` with a damper of `gamma2`, `tau` under a record of
/// `npts` samples `dt_s` apart, integrated by `integrator`.
pub fn record_run(
    integrator: Integrator,
    npts: usize,
    dt_s: f64,
    period_s: f64,
    gamma2: f64,
    tau: f64,
) -> f64 {
    let (w, fixed) = record_weight(integrator);
    let duration = npts as f64 * dt_s;
    let stiff_period = period_s / (1.0 + gamma2.max(0.0)).sqrt();
    let steps = match fixed {
        Some(h) if h > 0.0 => duration / h,
        _ => npts as f64 + 6.0 * duration / stiff_period.max(1e-9),
    };
    w * steps * tau.max(1e-6).powf(-0.1) * 1e-1
}

/// One steady-state case of the frequency response.
pub fn steady_case(model: DamperKind, gamma2: f64, tau: f64, beta: f64) -> f64 {
    let (w, a, b, c) = match model {
        DamperKind::DamperAssembly => (183.0, -0.17, 0.30, -0.35),
        DamperKind::ElastoPlastic => (39.0, -0.46, 0.76, -0.27),
        _ => (490.0, 0.0, 0.0, 0.0),
    };
    w * beta.max(1e-6).powf(a) * (1.0 + gamma2.max(0.0)).powf(b) * tau.max(1e-6).powf(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn costs_follow_the_measured_trends() {
        let exact = Integrator::Exact { max_step_s: None };
        let rodas = Integrator::Rodas4 { rtol: 1e-6 };
        // short periods and long records cost more; RODAS4 more than the exact integrator
        assert!(
            record_run(exact, 4000, 0.01, 0.05, 1.0, 0.04)
                > 2.0 * record_run(exact, 4000, 0.01, 5.0, 1.0, 0.04)
        );
        assert!(
            record_run(exact, 4000, 0.01, 1.0, 1.0, 0.04)
                > 1.9 * record_run(exact, 2000, 0.01, 1.0, 1.0, 0.04)
        );
        assert!(
            record_run(rodas, 4000, 0.01, 1.0, 1.0, 0.04)
                > 2.0 * record_run(exact, 4000, 0.01, 1.0, 1.0, 0.04)
        );
        // low beta costs more than high beta for the staged models
        for m in [DamperKind::DamperAssembly, DamperKind::ElastoPlastic] {
            assert!(steady_case(m, 1.0, 0.04, 0.05) > 2.0 * steady_case(m, 1.0, 0.04, 10.0));
        }
        // every estimate is positive and finite, even at degenerate inputs
        for c in [record_run(exact, 0, 0.0, 0.0, -1.0, 0.0), steady_case(DamperKind::Coulomb, 0.0, 0.0, 0.0)]
        {
            assert!(c.is_finite() && c >= 0.0);
        }
    }
}
