//! Cost of one building run against the number of storeys N (1, 3, 10, 30): uniform buildings
//! (T₁ = 0.5, 0.5, 1.2, 3.0 s, ξ = 0.05 at modes 1 and 2), elasto-plastic dampers with
//! γ² = 1 and τ = 0.05 distributed by the weight above, on RSN77 (4172 samples at 0.01 s, from
//! `shared/ground_motions`; a synthetic stand-in of the same length when that is absent) at
//! 0.36 g: the exact integrator (continuous peaks; with the patterns' modes from the tridiagonal
//! structure, the default, and from faer's general eigensolver), and Newmark at dt = 0.001 s for
//! scale. The work counters of each run (steps, events, pattern factorisations) are printed
//! first, so the cost per step is the time over the steps.
//!
//! `exact_peer_case` is the OpenSeesPy benchmark's case (`docs/peers/opensees_shear_building.py`:
//! 10 storeys of 1 kg, T₁ = 1.0 s, the same dampers and record): the run alone, to set against
//! the peer's `analyze` alone; `exact_peer_case_patterns_cached` the same run with its
//! stick/slip patterns already built, so the difference is what building them costs.
//!
//! The runs allocate through mimalloc, as the `fdamp` binary does.
//!
//! Run with `cargo bench --workspace --bench frames`.

#[path = "../tests/common/mod.rs"]
mod common;

use divan::{Bencher, black_box};
use frames::exact::{self, ExactOptions};
use frames::{Building, GroundLoad, NullFrameSink, SlipDistribution, StoreyDampers, newmark};
use std::sync::LazyLock;

#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

static RECORD: LazyLock<common::Record> = LazyLock::new(|| common::rsn77(0.36));

fn building(n: usize) -> (Building, StoreyDampers) {
    let t1 = match n {
        1 | 3 => 0.5,
        10 => 1.2,
        _ => 3.0,
    };
    let modes = (1, n.min(2));
    let b = Building::with_fundamental_period(&vec![1.0e5; n], &vec![1.0; n], t1, 0.05, modes)
        .unwrap_or_else(|e| panic!("{e}"));
    let d = StoreyDampers::elasto_plastic(
        StoreyDampers::braces_from_gamma2(&b, 1.0),
        SlipDistribution::WeightAbove.slip_forces(&b, 0.05, common::G_MPS2),
    );
    (b, d)
}

fn main() {
    let rec = &*RECORD;
    eprintln!("record: {} ({} samples at {} s)", rec.name, rec.accel_mps2.len(), rec.dt_s);
    let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
    for n in [1, 3, 10, 30] {
        let (b, d) = building(n);
        for (name, eigensolver) in [
            ("structured", exact::PatternEigensolver::Structured),
            ("general", exact::PatternEigensolver::General),
        ] {
            let opts = ExactOptions { eigensolver, ..ExactOptions::default() };
            match exact::run(&b, &d, &load, 41.71, &opts, &mut NullFrameSink) {
                Ok(r) => eprintln!("N = {n}: exact ({name} eigensolver) {:?}", r.work),
                Err(e) => eprintln!("N = {n}: exact ({name} eigensolver) failed: {e}"),
            }
        }
    }
    divan::main();
}

#[divan::bench(args = [1, 3, 10, 30])]
fn exact_elasto_plastic(bencher: Bencher, n: usize) {
    let rec = &*RECORD;
    let (b, d) = building(n);
    let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
    bencher.bench(|| {
        exact::run(black_box(&b), &d, &load, 41.71, &ExactOptions::default(), &mut NullFrameSink)
            .map(|r| r.peak_drift_m[0])
    });
}

/// The same runs with every pattern's modes from faer's general eigensolver instead of the
/// structured one: what the tridiagonal structure saves.
#[divan::bench(args = [1, 3, 10, 30])]
fn exact_elasto_plastic_general_eigensolver(bencher: Bencher, n: usize) {
    let rec = &*RECORD;
    let (b, d) = building(n);
    let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
    let opts = ExactOptions { eigensolver: exact::PatternEigensolver::General, ..ExactOptions::default() };
    bencher.bench(|| {
        exact::run(black_box(&b), &d, &load, 41.71, &opts, &mut NullFrameSink).map(|r| r.peak_drift_m[0])
    });
}

#[divan::bench(args = [1, 3, 10, 30])]
fn newmark_elasto_plastic_dt_1ms(bencher: Bencher, n: usize) {
    let rec = &*RECORD;
    let (b, d) = building(n);
    let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
    bencher.bench(|| newmark::run(black_box(&b), &d, &load, 41.71, 0.001).map(|r| r.peak_drift_m[0]));
}

/// The OpenSeesPy peer's case: 10 uniform storeys of 1 kg, T₁ = 1.0 s, ξ = 0.05 at modes 1 and 2,
/// γ² = 1, τ = 0.05 by the weight above, RSN77 at 0.36 g to its last sample (`fdamp frame …
/// --json` runs the same).
struct PeerCase {
    building: Building,
    dampers: StoreyDampers,
    load: GroundLoad<'static>,
    t_end_s: f64,
}

fn peer_case() -> PeerCase {
    let rec = &*RECORD;
    let building = Building::with_fundamental_period(&[1.0; 10], &[1.0; 10], 1.0, 0.05, (1, 2))
        .unwrap_or_else(|e| panic!("{e}"));
    let dampers = StoreyDampers::elasto_plastic(
        StoreyDampers::braces_from_gamma2(&building, 1.0),
        SlipDistribution::WeightAbove.slip_forces(&building, 0.05, common::G_MPS2),
    );
    let load = GroundLoad::Record { dt_s: rec.dt_s, accel_mps2: &rec.accel_mps2 };
    PeerCase { building, dampers, load, t_end_s: rec.dt_s * (rec.accel_mps2.len() - 1) as f64 }
}

#[divan::bench]
fn exact_peer_case(bencher: Bencher) {
    let c = peer_case();
    bencher.bench(|| {
        exact::run(
            black_box(&c.building),
            &c.dampers,
            &c.load,
            c.t_end_s,
            &ExactOptions::default(),
            &mut NullFrameSink,
        )
        .map(|r| r.peak_drift_m[0])
    });
}

/// The peer case with every stick/slip pattern it meets already in the cache (one run before
/// the timing): the run without the patterns' construction, so `exact_peer_case` less this is
/// what building them costs.
#[divan::bench]
fn exact_peer_case_patterns_cached(bencher: Bencher) {
    let c = peer_case();
    let opts = ExactOptions::default();
    let mut cache = exact::PatternCache::new();
    let run = |cache: &mut exact::PatternCache| {
        exact::run_cached(
            black_box(&c.building),
            &c.dampers,
            &c.load,
            c.t_end_s,
            &opts,
            &mut NullFrameSink,
            cache,
        )
        .map(|r| r.peak_drift_m[0])
    };
    run(&mut cache).unwrap_or_else(|e| panic!("{e}"));
    bencher.bench_local(|| run(&mut cache));
}
