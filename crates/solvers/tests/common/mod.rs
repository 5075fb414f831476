//! The ground-motion case shared by the efficiency tests (`tests/efficiency.rs`) and the
//! benchmarks (`benches/kernels.rs`, which includes this file by path), so that both measure the
//! same thing with the same settings.
#![allow(dead_code)] // each includer uses part of it

use models::{DamperKind, DamperSpec, Frame, GroundMotion};
use solvers::{Case, Excitation, Integrator};
use std::path::{Path, PathBuf};

/// g of the study (τ and PGA are converted with it), m/s².
pub const G_MPS2: f64 = 9.81;
/// The frame: T = 0.5 s, ξ = 0.05, m = 1 kg.
pub const PERIOD_S: f64 = 0.5;
pub const XI: f64 = 0.05;
/// Damper: γ² = 1, τ = f_s/(m g) = 0.06.
pub const GAMMA2: f64 = 1.0;
pub const TAU: f64 = 0.06;
/// Regularisation of the damper assembly, s/m.
pub const ALPHA_S_PER_M: f64 = 100.0;
/// Target PGA, g.
pub const PGA_G: f64 = 0.36;

/// RK4 step at which elasto_plastic's peak |u| is within 1e-4 of the exact one, on RSN77
/// (found and pinned by `tests/efficiency.rs`), s.
pub const RK4_DT_ELASTO_PLASTIC_S: f64 = 0.01 / 500.0;
/// RK4 step at which damper_assembly (α = 100, the paper's Eq. 6 form) is within 1e-4 of the
/// reference, on RSN77 (pinned by `tests/efficiency.rs`), s.
pub const RK4_DT_ASSEMBLY_S: f64 = 0.01 / 11.0;
/// RODAS4 tolerance at which damper_assembly (α = 100) is within 1e-4 of the reference, on RSN77
/// (pinned by `tests/efficiency.rs`).
pub const RODAS4_RTOL_ASSEMBLY: f64 = 2e-4;
/// ROS3 tolerance from which on damper_assembly (α = 100) is within 1e-4 of the reference, on
/// RSN77 (pinned by `tests/efficiency.rs`).
pub const ROS3_RTOL_ASSEMBLY: f64 = 5e-5;

/// A ground acceleration record in m/s².
pub struct Record {
    /// Where it came from.
    pub name: String,
    pub dt_s: f64,
    pub accel_mps2: Vec<f64>,
    /// True for RSN77 from the shared data, false for the synthetic stand-in.
    pub real: bool,
}

/// `shared/ground_motions`: `FDAMP_SHARED_GROUND_MOTIONS`, else beside the workspace.
pub fn shared_dir() -> PathBuf {
    std::env::var_os("FDAMP_SHARED_GROUND_MOTIONS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/ground_motions"))
}

/// RSN77_SFERN_PUL164 (4172 samples at 0.01 s) scaled to `PGA_G`, or, when the shared data are
/// absent, the first synthetic preset lengthened to the same 4172 samples (41.72 s).
pub fn record() -> Record {
    let path = shared_dir().join("RSN77_SFERN_PUL164.AT2");
    let (raw, real) = match motion::read_at2(&path) {
        Ok(r) => (r, true),
        Err(e) => {
            if std::env::var("FDAMP_REQUIRE_SHARED_DATA").is_ok_and(|v| v == "1") {
                panic!("FDAMP_REQUIRE_SHARED_DATA=1: {e}");
            }
            let mut spec = motion::SyntheticSpec::preset_set()[0].clone();
            spec.duration_s = 41.72;
            (motion::synthesize(&spec), false)
        }
    };
    assert_eq!(raw.npts(), 4172, "{}", raw.name);
    let scaled = raw.scale_to_pga(PGA_G, G_MPS2).unwrap_or_else(|e| panic!("{e}"));
    Record { name: raw.name, dt_s: scaled.dt_s, accel_mps2: scaled.accel_mps2, real }
}

pub fn frame() -> Frame {
    Frame::with_period(1.0, PERIOD_S, XI).expect("valid frame")
}

pub fn damper(kind: DamperKind) -> DamperSpec {
    DamperSpec {
        kind,
        gamma2: GAMMA2,
        slip_force_n: TAU * frame().mass() * G_MPS2,
        alpha_s_per_m: ALPHA_S_PER_M,
    }
}

/// The case over the whole record (to its last sample).
pub fn case(rec: &Record, damper: DamperSpec, integrator: Integrator) -> Case<'_> {
    let ground = GroundMotion::new(frame().mass(), rec.dt_s, &rec.accel_mps2).expect("valid record");
    Case {
        frame: frame(),
        damper,
        excitation: Excitation::Ground(ground),
        t_end_s: ground.duration(),
        integrator,
    }
}
