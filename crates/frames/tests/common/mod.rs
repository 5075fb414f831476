//! Records and buildings shared by the building tests and the benchmark.
#![allow(dead_code)] // each includer uses part of it

use std::path::{Path, PathBuf};

/// g of the study, m/s².
pub const G_MPS2: f64 = 9.81;

/// A ground acceleration record in m/s².
pub struct Record {
    /// Where it came from.
    pub name: String,
    /// Sample interval, s.
    pub dt_s: f64,
    /// Samples, m/s².
    pub accel_mps2: Vec<f64>,
}

/// `shared/ground_motions`: `FDAMP_SHARED_GROUND_MOTIONS`, else beside the workspace.
pub fn shared_dir() -> PathBuf {
    std::env::var_os("FDAMP_SHARED_GROUND_MOTIONS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/ground_motions"))
}

/// RSN77 (4172 samples at 0.01 s) scaled to `pga_g`, or a synthetic record of the same length
/// when the shared data are absent (an error under `FDAMP_REQUIRE_SHARED_DATA=1`).
pub fn rsn77(pga_g: f64) -> Record {
    let path = shared_dir().join("RSN77_SFERN_PUL164.AT2");
    let raw = match motion::read_at2(&path) {
        Ok(r) => r,
        Err(e) => {
            if std::env::var("FDAMP_REQUIRE_SHARED_DATA").is_ok_and(|v| v == "1") {
                panic!("FDAMP_REQUIRE_SHARED_DATA=1: {e}");
            }
            let mut spec = motion::SyntheticSpec::preset_set()[0].clone();
            spec.duration_s = 41.72;
            motion::synthesize(&spec)
        }
    };
    let scaled = raw.scale_to_pga(pga_g, G_MPS2).unwrap_or_else(|e| panic!("{e}"));
    Record { name: raw.name, dt_s: scaled.dt_s, accel_mps2: scaled.accel_mps2 }
}

/// The first `seconds` of a record.
pub fn head(r: &Record, seconds: f64) -> Record {
    let n = ((seconds / r.dt_s).round() as usize + 1).min(r.accel_mps2.len());
    Record { name: r.name.clone(), dt_s: r.dt_s, accel_mps2: r.accel_mps2[..n].to_vec() }
}
