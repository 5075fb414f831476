//! One simulation, described by data: the single `match` that turns a model kind and an
//! integrator name into a monomorphised kernel. Everything above this (CLI, sweeps) speaks
//! [`Case`]; everything below is generic code with no `dyn` in the loop.

use crate::exact::{self, ExactLoad};
use crate::ode::{
    AdaptiveConfig, Rodas3, Rodas4, Ros3, auto_switching, dopri5, rk4, rosenbrock, rosenbrock_lanes,
};
use crate::sink::Sink;
use crate::{SolveError, Work, newmark};
use models::ode::{
    AssemblyOde, AssemblySlipRateOde, ElasticOde, ElastoPlasticOde, FrictionOnlyOde, OdeModel,
};
use models::{DamperKind, DamperSpec, EnergyAccount, Frame, GroundMotion, Harmonic};

pub use study::Integrator;

/// The accurate default for a model: exact where the model is piecewise linear; RODAS4 at
/// rtol 1e-4 (relative to each state's running maximum: peak errors of 1e-5 to 1e-4) for the
/// regularised ones. `docs/performance.md` has the measurements and the alternatives tried.
pub fn default_integrator(kind: DamperKind) -> Integrator {
    match kind {
        DamperKind::Elastic | DamperKind::ElastoPlastic | DamperKind::Coulomb => {
            Integrator::Exact { max_step_s: None }
        }
        DamperKind::FrictionOnly | DamperKind::DamperAssembly => Integrator::Rodas4 { rtol: 1e-4 },
    }
}

/// The load of a case.
#[derive(Clone, Copy, Debug)]
pub enum Excitation<'a> {
    /// A harmonic force A sin(λt).
    Harmonic(Harmonic),
    /// Base excitation by a record.
    Ground(GroundMotion<'a>),
}

/// One simulation: frame, damper, load, duration and integrator.
#[derive(Clone, Copy, Debug)]
pub struct Case<'a> {
    /// The frame.
    pub frame: Frame,
    /// The damper (its kind picks the model).
    pub damper: DamperSpec,
    /// The load.
    pub excitation: Excitation<'a>,
    /// Duration from rest, s.
    pub t_end_s: f64,
    /// Integrator.
    pub integrator: Integrator,
}

/// What a run cost and its energy account at the end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunStats {
    /// Work counters.
    pub work: Work,
    /// Energy account at `t_end`.
    pub energy: EnergyAccount,
}

/// Run `case`, pushing its history into `sink`.
pub fn simulate<S: Sink>(case: &Case<'_>, sink: &mut S) -> Result<RunStats, SolveError> {
    case.damper.validate()?;
    if !(case.t_end_s > 0.0 && case.t_end_s.is_finite()) {
        return Err(SolveError::BadSetting {
            name: "t_end_s",
            value: case.t_end_s,
            expected: "a duration > 0 s",
        });
    }
    match &case.excitation {
        Excitation::Harmonic(h) => dispatch(case, h, Some(h.freq_rad_s), sink),
        Excitation::Ground(g) => dispatch(case, g, None, sink),
    }
}

/// Run `LN` cases at once, each into its own sink; each result is exactly
/// `simulate(cases[l], sinks[l])`. Cases RODAS4 runs on damper_assembly under ground motion
/// are interleaved stage by stage ([`crate::ode::rosenbrock_lanes`]: a Rosenbrock step is a chain
/// of dependent stages, and two chains share a core better than one); any other combination
/// runs one case after the other.
pub fn simulate_lanes<const LN: usize, S: Sink>(
    cases: [&Case<'_>; LN],
    sinks: [&mut S; LN],
) -> [Result<RunStats, SolveError>; LN] {
    let rtol = match cases[0].integrator {
        Integrator::Rodas4 { rtol } => Some(rtol),
        _ => None,
    };
    let grounds: [Option<&GroundMotion<'_>>; LN] = std::array::from_fn(|l| match &cases[l].excitation {
        Excitation::Ground(g) => Some(g),
        Excitation::Harmonic(_) => None,
    });
    let models: [Option<AssemblySlipRateOde>; LN] = std::array::from_fn(|l| {
        let c = cases[l];
        let fits = c.damper.kind == DamperKind::DamperAssembly
            && rtol.is_some_and(|r| c.integrator == Integrator::Rodas4 { rtol: r })
            && c.t_end_s > 0.0
            && c.t_end_s.is_finite();
        if fits { AssemblySlipRateOde::new(&c.frame, &c.damper).ok() } else { None }
    });
    if let (Some(rtol), true, true) =
        (rtol, grounds.iter().all(Option::is_some), models.iter().all(Option::is_some))
    {
        let models: [&AssemblySlipRateOde; LN] =
            std::array::from_fn(|l| models[l].as_ref().expect("checked"));
        let loads: [&GroundMotion<'_>; LN] = std::array::from_fn(|l| grounds[l].expect("checked"));
        let t_end = std::array::from_fn(|l| cases[l].t_end_s);
        let runs = rosenbrock_lanes(Rodas4, models, loads, t_end, AdaptiveConfig::with_rtol(rtol), sinks);
        return runs.map(|r| r.map(|run| RunStats { work: run.work, energy: run.energy }));
    }
    let mut sinks = sinks;
    std::array::from_fn(|l| simulate(cases[l], &mut *sinks[l]))
}

fn ode<const N: usize, M: OdeModel<N>, L: ExactLoad, S: Sink>(
    model: &M,
    load: &L,
    case: &Case<'_>,
    sink: &mut S,
) -> Result<RunStats, SolveError> {
    let run = match case.integrator {
        Integrator::Rk4 { dt_s } => rk4(model, load, case.t_end_s, dt_s, sink)?,
        Integrator::Dopri5 { rtol } => {
            dopri5(model, load, case.t_end_s, AdaptiveConfig::with_rtol(rtol), sink)?
        }
        Integrator::Rodas4 { rtol } => {
            rosenbrock(Rodas4, model, load, case.t_end_s, AdaptiveConfig::with_rtol(rtol), sink)?
        }
        Integrator::Rodas3 { rtol } => {
            rosenbrock(Rodas3, model, load, case.t_end_s, AdaptiveConfig::with_rtol(rtol), sink)?
        }
        Integrator::Ros3 { rtol } => {
            rosenbrock(Ros3, model, load, case.t_end_s, AdaptiveConfig::with_rtol(rtol), sink)?
        }
        Integrator::Auto { rtol } => {
            auto_switching(model, load, case.t_end_s, AdaptiveConfig::with_rtol(rtol), sink)?
        }
        other => {
            return Err(SolveError::Unsupported {
                integrator: other.name(),
                model: model.kind().as_str(),
                why: "not a Runge-Kutta method; use rk4, dopri5, ros3, rodas3, rodas4 or auto",
            });
        }
    };
    Ok(RunStats { work: run.work, energy: run.energy })
}

fn dispatch<L: ExactLoad, S: Sink>(
    case: &Case<'_>,
    load: &L,
    forcing: Option<f64>,
    sink: &mut S,
) -> Result<RunStats, SolveError> {
    let (frame, d) = (&case.frame, &case.damper);
    let kind = d.kind;
    let unsupported =
        |why| Err(SolveError::Unsupported { integrator: case.integrator.name(), model: kind.as_str(), why });
    let kb = d.brace_stiffness(frame);
    let max_step = |given: Option<f64>, gamma2: f64| {
        given.unwrap_or_else(|| exact::default_max_step(frame, gamma2, forcing))
    };
    match (kind, case.integrator) {
        (DamperKind::Elastic, Integrator::Exact { max_step_s }) => {
            let r = exact::elastic(frame, load, case.t_end_s, max_step(max_step_s, 0.0), sink)?;
            Ok(RunStats { work: r.work, energy: r.energy })
        }
        (DamperKind::ElastoPlastic, Integrator::Exact { max_step_s }) => {
            let r = exact::elasto_plastic(
                frame,
                kb,
                d.slip_force_n,
                load,
                case.t_end_s,
                max_step(max_step_s, d.gamma2),
                sink,
            )?;
            Ok(RunStats { work: r.work, energy: r.energy })
        }
        (DamperKind::Coulomb, Integrator::Exact { max_step_s }) => {
            let r =
                exact::coulomb(frame, d.slip_force_n, load, case.t_end_s, max_step(max_step_s, 0.0), sink)?;
            Ok(RunStats { work: r.work, energy: r.energy })
        }
        (DamperKind::Coulomb, _) => {
            unsupported("coulomb is set-valued at zero velocity; only the exact integrator runs it")
        }
        (DamperKind::Elastic, Integrator::Newmark { dt_s }) => {
            let r = newmark::elasto_plastic(frame, 0.0, 0.0, load, case.t_end_s, dt_s, sink)?;
            Ok(RunStats { work: r.work, energy: r.energy })
        }
        (DamperKind::ElastoPlastic, Integrator::Newmark { dt_s }) => {
            let r = newmark::elasto_plastic(frame, kb, d.slip_force_n, load, case.t_end_s, dt_s, sink)?;
            Ok(RunStats { work: r.work, energy: r.energy })
        }
        (_, Integrator::Exact { .. }) => {
            unsupported("not piecewise linear; exact runs elastic, elasto_plastic and coulomb")
        }
        (_, Integrator::Newmark { .. }) => unsupported("newmark runs elastic and elasto_plastic"),
        (DamperKind::Elastic, _) => ode(&ElasticOde::new(frame), load, case, sink),
        (DamperKind::FrictionOnly, _) => ode(&FrictionOnlyOde::new(frame, d)?, load, case, sink),
        (DamperKind::ElastoPlastic, _) => ode(&ElastoPlasticOde::new(frame, d)?, load, case, sink),
        (DamperKind::DamperAssembly, Integrator::Rk4 { .. }) => {
            ode(&AssemblyOde::new(frame, d)?, load, case, sink)
        }
        (DamperKind::DamperAssembly, _) => ode(&AssemblySlipRateOde::new(frame, d)?, load, case, sink),
    }
}
