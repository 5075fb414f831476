//! The paper's step-size claim: the largest fixed RK4 step at which each staged model's peak is
//! converged, on the validation case and on a record.

use super::Claim;
use anyhow::Result;
use models::{DamperKind, DamperSpec, Frame, Harmonic};
use pipeline::Plan;
use solvers::{Case, Excitation, Integrator, PeakSink};
use sweep::analysis::largest_converged_rk4_step;
use sweep::spectra::RecordInput;

/// The paper's "the assembly needs a 10× smaller time step": the largest RK4 step converged to
/// 1 % in peak |u|, on the validation case and on the first record, for both staged models.
pub(super) fn rk4_claim(plan: &Plan, records: &[RecordInput<'_>]) -> Result<Claim> {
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
        let exact = Integrator::Exact { max_step_s: None };
        let on_record = |kind: DamperKind| -> Result<Case<'_>> {
            Ok(sweep::spectra::record_case(ph, r, 1.0, kind, 1.0, 0.04, exact)?.0)
        };
        rk4_study(
            format!("{} (T = 1 s, γ² = 1, τ = 0.04)", r.name),
            &on_record,
            r.dt_s,
            &mut text,
            &mut ratios,
        )?;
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
pub(super) fn rk4_study<'a>(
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
