//! Newmark average acceleration with a return map per storey converges to the exact building
//! integrator at order 2, and its N = 1 case is the SDOF Newmark's.

mod common;

use frames::exact::{self, ExactOptions};
use frames::{Building, GroundLoad, NullFrameSink, SlipDistribution, StoreyDampers, newmark};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// The observed order from errors at steps h, h/2, h/4, …
fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn newmark_converges_at_order_two_to_the_exact_method() {
    let rec = common::head(&common::rsn77(0.36), 12.0);
    let b = Building::with_fundamental_period(&[2.0e5, 2.0e5, 1.5e5], &[3.0, 2.5, 2.0], 0.5, 0.05, (1, 2))
        .expect("building");
    let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
    let t_end = 12.0;
    let cases = [
        ("elastic", StoreyDampers::elastic(3)),
        (
            "elasto_plastic",
            StoreyDampers::elasto_plastic(
                StoreyDampers::braces_from_gamma2(&b, 1.0),
                SlipDistribution::WeightAbove.slip_forces(&b, 0.1, common::G_MPS2),
            ),
        ),
    ];
    for (name, d) in cases {
        let reference =
            exact::run(&b, &d, &load, t_end, &ExactOptions::default(), &mut NullFrameSink).expect("exact");
        let mut errors = Vec::new();
        for k in 0..4 {
            let dt = rec.dt_s / f64::from(1u32 << (k + 1));
            let r = newmark::run(&b, &d, &load, t_end, dt).expect("newmark");
            // the final state is where the whole history's error shows (a peak has one instant)
            let err =
                (0..3).map(|i| (r.final_disp_m[i] - reference.final_disp_m[i]).abs()).fold(0.0, f64::max)
                    / reference.peak_drift_m.iter().fold(0.0f64, |a, &b| a.max(b));
            let slip_err = (0..3)
                .map(|i| rel(r.accumulated_slip_m[i], reference.accumulated_slip_m[i].max(1e-300)))
                .fold(0.0, f64::max);
            eprintln!(
                "{name} dt = {dt:.5}: final-state error {err:.2e}, peak drift {:.2e}, slip {:.2e}, energy residual {:.1e}",
                rel(r.peak_drift_m[0], reference.peak_drift_m[0]),
                if name == "elastic" { 0.0 } else { slip_err },
                r.energy.relative_residual()
            );
            errors.push(err);
        }
        let p = orders(&errors);
        eprintln!("{name}: observed orders {p:?}");
        let last = p[p.len() - 1];
        assert!((1.8..2.3).contains(&last), "{name}: order {last} ({p:?})");
    }
}

#[test]
fn one_storey_newmark_equals_the_sdof_newmark() {
    use models::{Frame, GroundMotion};
    let rec = common::head(&common::rsn77(0.36), 10.0);
    let frame = Frame::with_period(1.0, 0.5, 0.05).expect("frame");
    let b = Building::new(&[1.0], &[frame.stiffness()], 0.05, (1, 1)).expect("building");
    let (kb, fs) = (frame.stiffness(), 0.06 * common::G_MPS2);
    let g = GroundMotion::new(1.0, rec.dt_s, &rec.accel_mps2).expect("record");
    let mut sink = solvers::PeakSink::new(fs, 1e-9);
    let sdof = solvers::newmark::elasto_plastic(&frame, kb, fs, &g, 10.0, 0.005, &mut sink).expect("sdof");
    let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
    let r = newmark::run(&b, &StoreyDampers::elasto_plastic(vec![kb], vec![fs]), &load, 10.0, 0.005)
        .expect("frame");
    eprintln!(
        "newmark N = 1: final u {:.2e}, slip {:.2e}",
        rel(r.final_disp_m[0], sdof.disp),
        rel(r.accumulated_slip_m[0], sink.accumulated_slip)
    );
    assert!(rel(r.final_disp_m[0], sdof.disp) < 1e-9);
    assert!(rel(r.accumulated_slip_m[0], sink.accumulated_slip) < 1e-9);
    assert!(rel(r.energy.input, sdof.energy.input) < 1e-9);
}
