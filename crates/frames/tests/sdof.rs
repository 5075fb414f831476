//! N = 1 is the SDOF frame: the building integrator gives `solvers::simulate`'s numbers.

mod common;

use frames::exact::{self, ExactOptions};
use frames::{Building, GroundLoad, NullFrameSink, StoreyDampers};
use models::{DamperKind, DamperSpec, Frame, GroundMotion, Harmonic};
use solvers::{Case, Excitation, Integrator, PeakSink, simulate};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn one_storey_equals_the_sdof_exact_integrator_on_a_record() {
    let rec = common::rsn77(0.36);
    let (m, period, xi, gamma2, tau) = (1.0, 0.5, 0.05, 1.0, 0.06);
    let frame = Frame::with_period(m, period, xi).expect("frame");
    let b = Building::new(&[m], &[frame.stiffness()], xi, (1, 1)).expect("building");
    assert!(rel(b.modes().period_s[0], period) < 1e-14);
    let fs = tau * m * common::G_MPS2;
    for kind in [DamperKind::Elastic, DamperKind::ElastoPlastic] {
        let spec = DamperSpec { kind, gamma2, slip_force_n: fs, alpha_s_per_m: 1.0 };
        let g = GroundMotion::new(m, rec.dt_s, &rec.accel_mps2).expect("record");
        let t_end = 30.0;
        let case = Case {
            frame,
            damper: if kind == DamperKind::Elastic { DamperSpec::elastic() } else { spec },
            excitation: Excitation::Ground(g),
            t_end_s: t_end,
            integrator: Integrator::Exact { max_step_s: None },
        };
        let mut sink = PeakSink::new(fs, 1e-9);
        let stats = simulate(&case, &mut sink).expect("sdof");
        let dampers = match kind {
            DamperKind::Elastic => StoreyDampers::elastic(1),
            _ => StoreyDampers::elasto_plastic(vec![gamma2 * frame.stiffness()], vec![fs]),
        };
        let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
        let r = exact::run(&b, &dampers, &load, t_end, &ExactOptions::default(), &mut NullFrameSink)
            .expect("frame");
        let e = r.energy;
        eprintln!(
            "{kind}: peak {} vs {} ({:e}); slip {} vs {}; input {} vs {}; residual {:e}; work {:?}",
            r.peak_drift_m[0],
            sink.peak_disp,
            rel(r.peak_drift_m[0], sink.peak_disp),
            r.accumulated_slip_m[0],
            sink.accumulated_slip,
            e.input,
            stats.energy.input,
            e.relative_residual(),
            r.work
        );
        assert!(rel(r.peak_drift_m[0], sink.peak_disp) < 1e-11, "{kind} peak");
        // one storey: the roof is the only floor, its displacement the SDOF frame's
        eprintln!("{kind}: roof {:.1e}", rel(r.peak_roof_disp_m, sink.peak_disp));
        assert!(rel(r.peak_roof_disp_m, sink.peak_disp) < 1e-11, "{kind} roof");
        assert!(rel(e.input, stats.energy.input) < 1e-9, "{kind} input");
        assert!(rel(e.viscous, stats.energy.viscous) < 1e-9, "{kind} viscous");
        assert!(e.relative_residual().abs() < 1e-10, "{kind} residual {:e}", e.relative_residual());
        if kind == DamperKind::ElastoPlastic {
            assert!(rel(r.accumulated_slip_m[0], sink.accumulated_slip) < 1e-9, "slip");
            assert!(rel(e.damper, stats.energy.damper) < 1e-9, "damper");
            assert!(rel(r.peak_damper_force_n[0], sink.max_damper_force) < 1e-12, "force");
        }
    }
}

#[test]
fn one_storey_equals_the_sdof_exact_integrator_under_a_harmonic() {
    let (m, period, xi) = (2.0, 0.4, 0.05);
    let frame = Frame::with_period(m, period, xi).expect("frame");
    let b = Building::new(&[m], &[frame.stiffness()], xi, (1, 1)).expect("building");
    let (kb, fs) = (2.0 * frame.stiffness(), 0.08 * m * common::G_MPS2);
    let (amp_g, lambda) = (2.5, 2.0 * std::f64::consts::PI / 0.55);
    // a ground acceleration A sin λt is the force −m A sin λt
    let h = Harmonic::new(-m * amp_g, lambda).expect("harmonic");
    let spec =
        DamperSpec { kind: DamperKind::ElastoPlastic, gamma2: 2.0, slip_force_n: fs, alpha_s_per_m: 1.0 };
    let case = Case {
        frame,
        damper: spec,
        excitation: Excitation::Harmonic(h),
        t_end_s: 8.0,
        integrator: Integrator::Exact { max_step_s: None },
    };
    let mut sink = PeakSink::new(fs, 1e-9);
    let stats = simulate(&case, &mut sink).expect("sdof");
    let load = GroundLoad::Harmonic { amp_mps2: amp_g, freq_rad_s: lambda };
    let d = StoreyDampers::elasto_plastic(vec![kb], vec![fs]);
    let r = exact::run(&b, &d, &load, 8.0, &ExactOptions::default(), &mut NullFrameSink).expect("frame");
    eprintln!(
        "harmonic: peak {:.1e}, slip {:.1e}, input {:.1e}, residual {:.1e}",
        rel(r.peak_drift_m[0], sink.peak_disp),
        rel(r.accumulated_slip_m[0], sink.accumulated_slip),
        rel(r.energy.input, stats.energy.input),
        r.energy.relative_residual()
    );
    assert!(rel(r.peak_drift_m[0], sink.peak_disp) < 1e-11);
    eprintln!("harmonic: roof {:.1e}", rel(r.peak_roof_disp_m, sink.peak_disp));
    assert!(rel(r.peak_roof_disp_m, sink.peak_disp) < 1e-11);
    assert!(rel(r.accumulated_slip_m[0], sink.accumulated_slip) < 1e-9);
    assert!(rel(r.energy.input, stats.energy.input) < 1e-9);
    assert!(rel(r.energy.viscous, stats.energy.viscous) < 1e-9);
    assert!(r.energy.relative_residual().abs() < 1e-10);
}
