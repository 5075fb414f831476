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
        let (mut errors, mut roof_errors) = (Vec::new(), Vec::new());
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
            let roof_err = rel(r.peak_roof_disp_m, reference.peak_roof_disp_m);
            eprintln!(
                "{name} dt = {dt:.5}: final-state error {err:.2e}, peak drift {:.2e}, roof {roof_err:.2e}, slip {:.2e}, energy residual {:.1e}",
                rel(r.peak_drift_m[0], reference.peak_drift_m[0]),
                if name == "elastic" { 0.0 } else { slip_err },
                r.energy.relative_residual()
            );
            errors.push(err);
            roof_errors.push(roof_err);
        }
        let p = orders(&errors);
        eprintln!("{name}: observed orders {p:?}");
        let last = p[p.len() - 1];
        assert!((1.8..2.3).contains(&last), "{name}: order {last} ({p:?})");
        // the roof's peak, one instant, converges too: at order 2 when elastic (measured 2.6e-4,
        // 6.7e-5, 1.7e-5, 4.2e-6), less regularly across the slip events (7.3e-5 … 1.2e-6)
        let q = orders(&roof_errors);
        eprintln!("{name}: roof peak errors {roof_errors:?}, orders {q:.2?}");
        assert!(roof_errors.windows(2).all(|w| w[1] < w[0]), "{name}: roof {roof_errors:?}");
        assert!(roof_errors[3] < 1e-5, "{name}: roof {roof_errors:?}");
        if name == "elastic" {
            assert!(q.iter().all(|o| (1.8..2.3).contains(o)), "roof orders {q:?}");
        }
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
    eprintln!(
        "newmark N = 1: peak drift {:.2e}, roof {:.2e}",
        rel(r.peak_drift_m[0], sink.peak_disp),
        rel(r.peak_roof_disp_m, sink.peak_disp)
    );
    assert!(rel(r.peak_roof_disp_m, sink.peak_disp) < 1e-9);
    assert!(rel(r.final_disp_m[0], sdof.disp) < 1e-9);
    assert!(rel(r.accumulated_slip_m[0], sink.accumulated_slip) < 1e-9);
    assert!(rel(r.energy.input, sdof.energy.input) < 1e-9);
}
