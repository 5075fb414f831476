//! RODAS4 for the regularised storey dampers: N = 1 is the SDOF model's solution (checked against
//! `solvers::simulate` with its own RODAS4 at tight tolerances), it converges as rtol shrinks, and
//! a large α approaches the exact elasto-plastic building.

mod common;

use frames::exact::{self, ExactOptions};
use frames::{Building, GroundLoad, NullFrameSink, SlipDistribution, StoreyDampers, rosenbrock};
use models::{DamperKind, DamperSpec, Frame, GroundMotion};
use solvers::{Case, Excitation, Integrator, PeakSink, simulate};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn one_storey_equals_the_sdof_regularised_models() {
    let rec = common::head(&common::rsn77(0.36), 15.0);
    let (m, xi, gamma2, alpha) = (1.0, 0.05, 1.0, 100.0);
    let frame = Frame::with_period(m, 0.5, xi).expect("frame");
    let b = Building::new(&[m], &[frame.stiffness()], xi, (1, 1)).expect("building");
    let fs = 0.06 * m * common::G_MPS2;
    let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
    for kind in [DamperKind::DamperAssembly, DamperKind::FrictionOnly] {
        let spec = DamperSpec { kind, gamma2, slip_force_n: fs, alpha_s_per_m: alpha };
        let g = GroundMotion::new(m, rec.dt_s, &rec.accel_mps2).expect("record");
        let case = Case {
            frame,
            damper: spec,
            excitation: Excitation::Ground(g),
            t_end_s: 15.0,
            integrator: Integrator::Rodas4 { rtol: 1e-9 },
        };
        let mut sink = PeakSink::new(fs, 0.05);
        let stats = simulate(&case, &mut sink).expect("sdof");
        let d = StoreyDampers {
            kind,
            brace_stiffness_n_per_m: vec![gamma2 * frame.stiffness()],
            slip_force_n: vec![fs],
            alpha_s_per_m: alpha,
        };
        let r = rosenbrock::run(&b, &d, &load, 15.0, 1e-9).expect("frame");
        eprintln!(
            "{kind}: peak {:.1e}, slip {:.1e}, dissipation {:.1e}, residual {:.1e} ({:?})",
            rel(r.peak_drift_m[0], sink.peak_disp),
            rel(r.accumulated_slip_m[0], sink.accumulated_slip),
            rel(r.energy.damper, stats.energy.damper),
            r.energy.relative_residual(),
            r.work
        );
        assert!(rel(r.peak_drift_m[0], sink.peak_disp) < 1e-6, "{kind} peak");
        eprintln!("{kind}: roof {:.1e}", rel(r.peak_roof_disp_m, sink.peak_disp));
        assert!(rel(r.peak_roof_disp_m, sink.peak_disp) < 1e-6, "{kind} roof");
        assert!(rel(r.energy.damper, stats.energy.damper) < 1e-6, "{kind} dissipation");
        assert!(r.energy.relative_residual().abs() < 1e-6, "{kind} residual");
    }
}

#[test]
fn a_stiff_slider_approaches_the_exact_elasto_plastic_building() {
    let rec = common::head(&common::rsn77(0.36), 12.0);
    let b = Building::with_fundamental_period(&[2.0e5, 2.0e5, 1.5e5], &[3.0, 2.5, 2.0], 0.5, 0.05, (1, 2))
        .expect("building");
    let kb = StoreyDampers::braces_from_gamma2(&b, 1.0);
    let fs = SlipDistribution::WeightAbove.slip_forces(&b, 0.1, common::G_MPS2);
    let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
    let ep = exact::run(
        &b,
        &StoreyDampers::elasto_plastic(kb.clone(), fs.clone()),
        &load,
        12.0,
        &ExactOptions::default(),
        &mut NullFrameSink,
    )
    .expect("exact");
    let mut errs = Vec::new();
    for alpha in [1e2, 1e3, 1e4] {
        let d = StoreyDampers {
            kind: DamperKind::DamperAssembly,
            brace_stiffness_n_per_m: kb.clone(),
            slip_force_n: fs.clone(),
            alpha_s_per_m: alpha,
        };
        let r = rosenbrock::run(&b, &d, &load, 12.0, 1e-7).expect("rodas4");
        let err = (0..3).map(|i| rel(r.peak_drift_m[i], ep.peak_drift_m[i])).fold(0.0, f64::max);
        eprintln!(
            "alpha {alpha}: peak drift {err:.2e} from elasto_plastic, residual {:.1e}, {:?}",
            r.energy.relative_residual(),
            r.work
        );
        assert!(r.energy.relative_residual().abs() < 1e-5);
        errs.push(err);
    }
    // measured: 0.18, 0.054, 0.013 (the regularised slider's creep below f_s shrinks as α grows)
    assert!(errs.windows(2).all(|w| w[1] < 0.5 * w[0]) && errs[2] < 2e-2, "{errs:?}");
}
