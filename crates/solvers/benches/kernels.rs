//! Timings of the kernels on a real record (RSN77_SFERN_PUL164, 4172 samples at 0.01 s, from
//! `shared/ground_motions`; a synthetic stand-in of the same length when that is absent):
//!
//! - `spectrum`: the elastic spectrum, 100 log-spaced periods 0.05–5 s, sub-steps ≤ T/10, both
//!   peak readings, and a plain one-period-at-a-time Nigam–Jennings loop for scale (the issue
//!   asks for ≤ 1 ms on one core).
//! - `ground_motion`: one run of the case of `tests/efficiency.rs` (T = 0.5 s, ξ = 0.05, γ² = 1,
//!   τ = 0.06, PGA 0.36 g), each integrator at the setting that test found for a peak |u| within
//!   1e-4: elasto_plastic exact vs RK4, damper_assembly (α = 100) RODAS4 and ROS3 vs RK4.
//!
//! Run with `cargo bench --workspace --bench kernels`.

#[path = "../tests/common/mod.rs"]
mod common;

use common::{Record, case, damper, record};
use divan::{Bencher, black_box};
use models::DamperKind;
use solvers::spectrum::{PeakReading, SpectrumOptions, elastic_peaks, nigam_jennings};
use solvers::{Integrator, PeakSink, simulate};
use std::sync::LazyLock;

static RECORD: LazyLock<Record> = LazyLock::new(|| {
    let r = record();
    eprintln!("record: {} ({} samples at {} s)", r.name, r.accel_mps2.len(), r.dt_s);
    r
});

static PERIODS: LazyLock<Vec<f64>> =
    LazyLock::new(|| (0..100).map(|i| 0.05 * 100f64.powf(f64::from(i) / 99.0)).collect());

fn main() {
    // load (and report) the record before the table starts
    LazyLock::force(&RECORD);
    divan::main();
}

mod spectrum {
    use super::*;

    fn bench_reading(bencher: Bencher, peak: PeakReading) {
        let rec = &*RECORD;
        let opts = SpectrumOptions { xi: 0.05, max_step_fraction: 0.1, peak };
        bencher.bench(|| elastic_peaks(black_box(&PERIODS), rec.dt_s, black_box(&rec.accel_mps2), &opts));
    }

    #[divan::bench]
    fn continuous(bencher: Bencher) {
        bench_reading(bencher, PeakReading::Continuous);
    }

    #[divan::bench]
    fn samples(bencher: Bencher) {
        bench_reading(bencher, PeakReading::Samples);
    }

    /// The same spectrum (sampled peaks) one period at a time: the latency-bound baseline.
    #[divan::bench]
    fn scalar_loop(bencher: Bencher) {
        let rec = &*RECORD;
        bencher.bench(|| {
            let acc = black_box(&rec.accel_mps2);
            black_box(&*PERIODS)
                .iter()
                .map(|&t| {
                    let n_sub = (rec.dt_s / (0.1 * t)).ceil().max(1.0) as usize;
                    let (a, b) =
                        nigam_jennings(2.0 * std::f64::consts::PI / t, 0.05, rec.dt_s / n_sub as f64);
                    let (mut x, mut v, mut peak) = (0.0f64, 0.0f64, 0.0f64);
                    for w in acc.windows(2) {
                        for j in 0..n_sub {
                            let s0 = w[0] + (w[1] - w[0]) * (j as f64 / n_sub as f64);
                            let s1 = w[0] + (w[1] - w[0]) * ((j + 1) as f64 / n_sub as f64);
                            (x, v) = (
                                a[0][0] * x + a[0][1] * v + b[0][0] * s0 + b[0][1] * s1,
                                a[1][0] * x + a[1][1] * v + b[1][0] * s0 + b[1][1] * s1,
                            );
                            peak = peak.max(x.abs());
                        }
                    }
                    peak
                })
                .collect::<Vec<f64>>()
        });
    }
}

mod ground_motion {
    use super::*;

    fn bench_run(bencher: Bencher, kind: DamperKind, integrator: Integrator) {
        let rec = &*RECORD;
        let c = case(rec, damper(kind), integrator);
        bencher.bench(|| {
            let mut sink = PeakSink::default();
            let stats = simulate(black_box(&c), &mut sink).expect("the benchmark case runs");
            (sink.peak_disp, stats.work.rhs_evals)
        });
    }

    #[divan::bench]
    fn elasto_plastic_exact(bencher: Bencher) {
        bench_run(bencher, DamperKind::ElastoPlastic, Integrator::Exact { max_step_s: None });
    }

    #[divan::bench(sample_count = 20)]
    fn elasto_plastic_rk4(bencher: Bencher) {
        let dt_s = common::RK4_DT_ELASTO_PLASTIC_S;
        bench_run(bencher, DamperKind::ElastoPlastic, Integrator::Rk4 { dt_s });
    }

    #[divan::bench(sample_count = 50)]
    fn damper_assembly_rodas4(bencher: Bencher) {
        let rtol = common::RODAS4_RTOL_ASSEMBLY;
        bench_run(bencher, DamperKind::DamperAssembly, Integrator::Rodas4 { rtol });
    }

    #[divan::bench(sample_count = 50)]
    fn damper_assembly_ros3(bencher: Bencher) {
        let rtol = common::ROS3_RTOL_ASSEMBLY;
        bench_run(bencher, DamperKind::DamperAssembly, Integrator::Ros3 { rtol });
    }

    #[divan::bench(sample_count = 50)]
    fn damper_assembly_rk4(bencher: Bencher) {
        let dt_s = common::RK4_DT_ASSEMBLY_S;
        bench_run(bencher, DamperKind::DamperAssembly, Integrator::Rk4 { dt_s });
    }
}
