//! Bad dampers, loads and settings are refused with the input named, before any stepping.

use frames::exact::{self, ExactOptions};
use frames::{Building, FrameError, GroundLoad, NullFrameSink, StoreyDampers, newmark, rosenbrock};
use models::DamperKind;

fn building() -> Building {
    Building::new(&[1.0, 1.0], &[100.0, 100.0], 0.05, (1, 2)).expect("building")
}

#[test]
fn dampers_are_checked_against_the_building() {
    let b = building();
    let load = GroundLoad::Harmonic { amp_mps2: 1.0, freq_rad_s: 5.0 };
    let run =
        |d: &StoreyDampers| exact::run(&b, d, &load, 1.0, &ExactOptions::default(), &mut NullFrameSink).err();
    let e = run(&StoreyDampers::elasto_plastic(vec![1.0], vec![1.0, 1.0]));
    assert!(
        matches!(e, Some(FrameError::LengthMismatch { what: "brace_stiffness_n_per_m", got: 1, storeys: 2 })),
        "{e:?}"
    );
    let e = run(&StoreyDampers::elasto_plastic(vec![1.0, 1.0], vec![1.0, 0.0]));
    assert!(matches!(e, Some(FrameError::OutOfRange { name: "slip_force_n", storey: Some(2), .. })), "{e:?}");
    let e = run(&StoreyDampers::elasto_plastic(vec![1.0, -1.0], vec![1.0, 1.0]));
    assert!(matches!(
        e,
        Some(FrameError::OutOfRange { name: "brace_stiffness_n_per_m", storey: Some(2), .. })
    ));
    let assembly = StoreyDampers {
        kind: DamperKind::DamperAssembly,
        brace_stiffness_n_per_m: vec![1.0, 1.0],
        slip_force_n: vec![1.0, f64::INFINITY],
        alpha_s_per_m: 10.0,
    };
    let e = rosenbrock::run(&b, &assembly, &load, 1.0, 1e-6).err();
    assert!(
        matches!(e, Some(FrameError::OutOfRange { name: "slip_force_n", storey: Some(2), .. })),
        "an infinite slip force is elasto_plastic's only: {e:?}"
    );
}

#[test]
fn integrators_refuse_models_they_do_not_run_and_bad_settings() {
    let b = building();
    let load = GroundLoad::Harmonic { amp_mps2: 1.0, freq_rad_s: 5.0 };
    let assembly = StoreyDampers {
        kind: DamperKind::DamperAssembly,
        brace_stiffness_n_per_m: vec![1.0, 1.0],
        slip_force_n: vec![1.0, 1.0],
        alpha_s_per_m: 10.0,
    };
    let e = exact::run(&b, &assembly, &load, 1.0, &ExactOptions::default(), &mut NullFrameSink).err();
    assert!(
        matches!(e, Some(FrameError::Solve(solvers::SolveError::Unsupported { integrator: "exact", .. }))),
        "{e:?}"
    );
    let e = newmark::run(&b, &assembly, &load, 1.0, 0.01).err();
    assert!(matches!(
        e,
        Some(FrameError::Solve(solvers::SolveError::Unsupported { integrator: "newmark", .. }))
    ));
    let ep = StoreyDampers::elasto_plastic(vec![1.0, 1.0], vec![1.0, 1.0]);
    let e = rosenbrock::run(&b, &ep, &load, 1.0, 1e-6).err();
    assert!(matches!(
        e,
        Some(FrameError::Solve(solvers::SolveError::Unsupported { integrator: "rodas4", .. }))
    ));
    let e = newmark::run(&b, &ep, &load, 1.0, 0.0).err();
    assert!(matches!(e, Some(FrameError::Solve(solvers::SolveError::BadSetting { name: "dt_s", .. }))));
    let opts = ExactOptions { max_step_s: Some(-1.0), ..ExactOptions::default() };
    let e = exact::run(&b, &ep, &load, 1.0, &opts, &mut NullFrameSink).err();
    assert!(matches!(e, Some(FrameError::Solve(solvers::SolveError::BadSetting { name: "max_step_s", .. }))));
    let e = exact::run(&b, &ep, &load, f64::NAN, &ExactOptions::default(), &mut NullFrameSink).err();
    assert!(matches!(e, Some(FrameError::Solve(solvers::SolveError::BadSetting { name: "t_end_s", .. }))));
}

#[test]
fn loads_are_checked() {
    let b = building();
    let d = StoreyDampers::elastic(2);
    let run =
        |l: &GroundLoad<'_>| exact::run(&b, &d, l, 1.0, &ExactOptions::default(), &mut NullFrameSink).err();
    let e = run(&GroundLoad::Record { dt_s: 0.01, accel_mps2: &[0.0] });
    assert!(matches!(e, Some(FrameError::OutOfRange { name: "ground motion samples", .. })), "{e:?}");
    let e = run(&GroundLoad::Record { dt_s: 0.0, accel_mps2: &[0.0, 1.0] });
    assert!(matches!(e, Some(FrameError::OutOfRange { name: "dt_s", .. })));
    let e = run(&GroundLoad::Record { dt_s: 0.01, accel_mps2: &[0.0, f64::NAN] });
    assert!(matches!(e, Some(FrameError::OutOfRange { name: "ground acceleration", .. })));
    let e = run(&GroundLoad::Harmonic { amp_mps2: 1.0, freq_rad_s: 0.0 });
    assert!(matches!(e, Some(FrameError::OutOfRange { name: "harmonic frequency", .. })));
}
