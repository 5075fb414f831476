//! The elastic spectrum against the pseudo-spectral accelerations PEER publishes for two
//! NGA-West2 horizontal pairs (RSN 8883 and 8884, periods 0.01–20 s; the data and their source
//! are described in `shared/ground_motions/peer_reference/README.md`, read from there and never
//! copied into the repository).
//!
//! What the data show (2026-12, this code; relative errors of PSA, 444 values per reading):
//! - PEER's numbers are the **sampled** peak on sub-steps of at most T/10: with
//!   [`PeakReading::Samples`] and `max_step_fraction = 0.1` the components (ξ = 0.05) agree to
//!   the five published digits: max 5e-7 below 1 s, 3e-6 for 1–5 s, 7e-5 for 5–20 s (where one
//!   value is printed with four digits); median 1.6e-7. RotD50 built from the same sub-step
//!   histories agrees to 4.4e-5 (median 7e-6) at ξ = 0.02 and 0.05.
//! - Without sub-stepping the sampled peak is up to 2 % low below 0.1 s; sub-stepping more finely
//!   (T/50) moves it *away* from PEER (up to 1.4 % high), towards the true maximum.
//! - [`PeakReading::Continuous`] reads the true maximum of the response, which lies between the
//!   samples: it is never below PEER's value and above it by at most 1.5 % (median 0.09 %) below
//!   0.1 s, 0.7 % (0.02 %) for 0.1–1 s, 0.05 % for 1–5 s and 0.02 % for 5–20 s; median 0.01 %
//!   overall. It does not depend on the sub-step.
//! - Continuing the free vibration after the record (zero padding of 40 s) changes no value: the
//!   records end at rest (baseline-corrected), so the long-period peaks occur during the record.
//!   The spectrum therefore has no free-vibration option.
//!
//! Set `FDAMP_SHARED_GROUND_MOTIONS` to the `ground_motions` directory to point the tests at the
//! data; without it they look in `../shared/ground_motions` beside the workspace, and skip (with a
//! message) if it is absent, unless `FDAMP_REQUIRE_SHARED_DATA=1`.

use solvers::spectrum::{PeakReading, SpectrumOptions, elastic_peaks, nigam_jennings};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// Standard gravity, m/s². AT2 values and PEER's PSA are both in g, and the response is linear
/// in the input, so g cancels as long as one value converts both ways; this is the one that
/// defines the unit g, so the m/s² in between are true m/s².
const G: f64 = 9.80665;

/// Period bands of the error report, s (the last one is closed).
const BANDS: [(f64, f64); 4] = [(0.0, 0.1), (0.1, 1.0), (1.0, 5.0), (5.0, 20.0)];

fn peer_dir() -> Option<PathBuf> {
    let base = std::env::var_os("FDAMP_SHARED_GROUND_MOTIONS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/ground_motions"));
    let dir = base.join("peer_reference");
    if dir.join("peer_nga_west2_spectra.json").is_file() {
        return Some(dir);
    }
    if std::env::var("FDAMP_REQUIRE_SHARED_DATA").is_ok_and(|v| v == "1") {
        panic!("FDAMP_REQUIRE_SHARED_DATA=1 but {} has no peer_nga_west2_spectra.json", dir.display());
    }
    println!("SKIP: no PEER reference data at {} (set FDAMP_SHARED_GROUND_MOTIONS)", dir.display());
    None
}

/// One component: its ground acceleration in m/s².
struct Component {
    name: String,
    dt_s: f64,
    accel_mps2: Vec<f64>,
}

/// The published spectra at one damping ratio, PSA in g.
struct Published {
    xi: f64,
    /// h1, h2, where given.
    components: Option<[Vec<f64>; 2]>,
    rotd50: Vec<f64>,
}

/// One horizontal pair and its published spectra.
struct Pair {
    rsn: u64,
    periods_s: Vec<f64>,
    components: [Component; 2],
    spectra: Vec<Published>,
}

fn floats(v: &serde_json::Value, what: &str) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("{what} is not a list"))
        .iter()
        .map(|x| x.as_f64().unwrap_or_else(|| panic!("{what} holds a non-number")))
        .collect()
}

fn load(dir: &Path) -> Vec<Pair> {
    let path = dir.join("peer_nga_west2_spectra.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let json: serde_json::Value = serde_json::from_str(&text).expect("the reference file is JSON");
    let pairs = json.as_array().expect("a list of records");
    pairs
        .iter()
        .map(|rec| {
            let rsn = rec["rsn"].as_u64().expect("rsn");
            let component = |i: usize| {
                let file = rec["fnames"][i].as_str().expect("fnames are two file names");
                let r = motion::read_at2(&dir.join(file)).unwrap_or_else(|e| panic!("{e}"));
                assert_eq!(r.header.quantity, motion::Quantity::Acceleration, "{file}");
                Component {
                    name: r.name.clone(),
                    dt_s: r.dt_s(),
                    accel_mps2: r.values.iter().map(|a| a * G).collect(),
                }
            };
            let spectra = rec["spectra"]
                .as_array()
                .expect("spectra")
                .iter()
                .map(|s| Published {
                    xi: s["damping"].as_f64().expect("damping"),
                    components: s.get("h1").zip(s.get("h2")).map(|(h1, h2)| {
                        [floats(h1, &format!("RSN{rsn} h1")), floats(h2, &format!("RSN{rsn} h2"))]
                    }),
                    rotd50: floats(&s["rotd50"], "rotd50"),
                })
                .collect();
            Pair {
                rsn,
                periods_s: floats(&rec["period"], "period"),
                components: [component(0), component(1)],
                spectra,
            }
        })
        .collect()
}

fn psa_g(period_s: f64, sd_m: f64) -> f64 {
    let w = 2.0 * PI / period_s;
    w * w * sd_m / G
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
}

/// Signed relative errors (computed/published − 1) by period band.
#[derive(Default)]
struct Errors {
    by_band: [Vec<f64>; BANDS.len()],
}

impl Errors {
    fn push(&mut self, period_s: f64, computed: f64, published: f64) {
        let band =
            BANDS.iter().position(|&(lo, hi)| period_s >= lo && period_s < hi).unwrap_or(BANDS.len() - 1);
        self.by_band[band].push(computed / published - 1.0);
    }
    fn all(&self) -> Vec<f64> {
        self.by_band.iter().flatten().copied().collect()
    }
    fn max_abs(v: &[f64]) -> f64 {
        v.iter().fold(0.0, |m, e| m.max(e.abs()))
    }
    fn report(&self, label: &str) {
        println!("{label}");
        println!(
            "  {:>12} {:>5} {:>11} {:>11} {:>11} {:>11}",
            "band, s", "n", "max |e|", "median |e|", "min e", "max e"
        );
        for (b, e) in self.by_band.iter().enumerate() {
            let (lo, hi) = BANDS[b];
            let min = e.iter().copied().fold(f64::INFINITY, f64::min);
            let max = e.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let med = median(e.iter().map(|x| x.abs()).collect());
            println!(
                "  {:>5}–{:<6} {:>5} {:>11.2e} {:>11.2e} {:>11.2e} {:>11.2e}",
                lo,
                hi,
                e.len(),
                Self::max_abs(e),
                med,
                min,
                max
            );
        }
        let all = self.all();
        println!(
            "  all: max |e| {:.2e}, median |e| {:.2e}",
            Self::max_abs(&all),
            median(all.iter().map(|x| x.abs()).collect())
        );
    }
}

/// Component spectra against PEER's h1/h2 with the given options, for every damping that has them.
fn component_errors(pairs: &[Pair], max_step_fraction: f64, peak: PeakReading) -> Errors {
    let mut errors = Errors::default();
    for pair in pairs {
        for published in &pair.spectra {
            let Some(h) = &published.components else { continue };
            let opts = SpectrumOptions { xi: published.xi, max_step_fraction, peak };
            for (c, reference) in pair.components.iter().zip(h) {
                let sd = elastic_peaks(&pair.periods_s, c.dt_s, &c.accel_mps2, &opts);
                for ((&t, &sd), &r) in pair.periods_s.iter().zip(&sd).zip(reference) {
                    errors.push(t, psa_g(t, sd), r);
                }
            }
        }
    }
    errors
}

#[test]
fn component_spectra_match_peer_when_read_like_peer() {
    let Some(dir) = peer_dir() else { return };
    let pairs = load(&dir);
    assert_eq!(pairs.len(), 2);
    assert!(
        pairs.iter().all(|p| p.periods_s.len() == 111 && p.spectra.iter().any(|s| s.components.is_some()))
    );
    component_errors(&pairs, 1e9, PeakReading::Samples).report("Samples, no sub-steps:");
    component_errors(&pairs, 0.02, PeakReading::Samples).report("Samples, sub-steps ≤ T/50:");
    let e = component_errors(&pairs, 0.1, PeakReading::Samples);
    e.report("Samples, sub-steps ≤ T/10 (PEER's convention):");
    // PEER prints five significant digits (rounding ≤ 5e-5 relative); one long-period value has four.
    let all = e.all();
    assert!(Errors::max_abs(&all) < 1e-4, "max {:.2e}", Errors::max_abs(&all));
    assert!(Errors::max_abs(&e.by_band[0]) < 5e-6 && Errors::max_abs(&e.by_band[1]) < 5e-6);
    assert!(median(all.iter().map(|x| x.abs()).collect()) < 1e-6);
}

#[test]
fn continuous_peaks_lie_at_or_just_above_peer() {
    let Some(dir) = peer_dir() else { return };
    let pairs = load(&dir);
    let e = component_errors(&pairs, 0.1, PeakReading::Continuous);
    e.report("Continuous, sub-steps ≤ T/10:");
    let all = e.all();
    // the true maximum is never below the sampled one (up to PEER's rounding)
    assert!(all.iter().all(|&x| x > -1e-4), "min {:.2e}", all.iter().copied().fold(0.0, f64::min));
    // and between samples T/10 apart it can only be a little higher (≤ 1 − cos(π/10) ≈ 5 %)
    let band_max = [0.02, 0.01, 1e-3, 5e-4];
    for (b, tol) in band_max.iter().enumerate() {
        let got = Errors::max_abs(&e.by_band[b]);
        assert!(got < *tol, "band {:?}: max {got:.2e} ≥ {tol:.0e}", BANDS[b]);
    }
    assert!(median(all.iter().map(|x| x.abs()).collect()) < 5e-4);
    // the continuous reading does not depend on the sub-step
    let fine = component_errors(&pairs, 0.02, PeakReading::Continuous).all();
    let coarse = component_errors(&pairs, 1e9, PeakReading::Continuous).all();
    for ((a, b), c) in all.iter().zip(&fine).zip(&coarse) {
        assert!((a - b).abs() < 1e-9 && (a - c).abs() < 1e-9, "{a} {b} {c}");
    }
}

/// u(t) of one oscillator at every sub-step instant (≤ `fraction` × T apart), from rest.
fn displacement_history(period_s: f64, xi: f64, c: &Component, fraction: f64) -> Vec<f64> {
    let n_sub = (c.dt_s / (fraction * period_s)).ceil().max(1.0) as usize;
    let (a, b) = nigam_jennings(2.0 * PI / period_s, xi, c.dt_s / n_sub as f64);
    let acc = &c.accel_mps2;
    let (mut x, mut v) = (0.0, 0.0);
    let mut out = Vec::with_capacity(acc.len() * n_sub);
    for w in acc.windows(2) {
        for j in 0..n_sub {
            let s0 = w[0] + (w[1] - w[0]) * (j as f64 / n_sub as f64);
            let s1 = w[0] + (w[1] - w[0]) * ((j + 1) as f64 / n_sub as f64);
            (x, v) = (
                a[0][0] * x + a[0][1] * v + b[0][0] * s0 + b[0][1] * s1,
                a[1][0] * x + a[1][1] * v + b[1][0] * s0 + b[1][1] * s1,
            );
            out.push(x);
        }
    }
    out
}

/// RotD50 (Boore 2010) of PSA, g: the median over rotation angles 0°, 1°, …, 179° of the
/// sampled peak of the rotated response `u₁ cos θ + u₂ sin θ` (linearity lets the two components'
/// responses be rotated instead of the records).
fn rotd50_g(period_s: f64, xi: f64, pair: &Pair) -> f64 {
    let [c1, c2] = &pair.components;
    assert_eq!(c1.dt_s, c2.dt_s, "RSN{}: components with different dt", pair.rsn);
    let u1 = displacement_history(period_s, xi, c1, 0.1);
    let u2 = displacement_history(period_s, xi, c2, 0.1);
    let peaks: Vec<f64> = (0..180)
        .map(|deg| {
            let (s, c) = f64::from(deg).to_radians().sin_cos();
            u1.iter().zip(&u2).fold(0.0f64, |m, (a, b)| m.max((a * c + b * s).abs()))
        })
        .collect();
    psa_g(period_s, median(peaks))
}

#[test]
fn rotd50_matches_peer_at_every_damping() {
    let Some(dir) = peer_dir() else { return };
    let pairs = load(&dir);
    let mut dampings = Vec::new();
    let mut e = Errors::default();
    for pair in &pairs {
        for published in &pair.spectra {
            dampings.push(published.xi);
            for (&t, &r) in pair.periods_s.iter().zip(&published.rotd50) {
                e.push(t, rotd50_g(t, published.xi, pair), r);
            }
        }
    }
    dampings.sort_by(f64::total_cmp);
    dampings.dedup();
    e.report(&format!("RotD50 at ξ = {dampings:?}, sampled peaks, sub-steps ≤ T/10:"));
    assert!(dampings.len() >= 2, "{dampings:?}");
    assert!(Errors::max_abs(&e.all()) < 1e-4, "max {:.2e}", Errors::max_abs(&e.all()));
}

#[test]
fn free_vibration_after_these_records_changes_nothing() {
    let Some(dir) = peer_dir() else { return };
    for pair in load(&dir) {
        let longest = pair.periods_s.iter().copied().fold(0.0, f64::max);
        for c in &pair.components {
            let mut padded = c.accel_mps2.clone();
            padded.resize(c.accel_mps2.len() + (2.0 * longest / c.dt_s) as usize, 0.0);
            for peak in [PeakReading::Samples, PeakReading::Continuous] {
                let opts = SpectrumOptions { xi: 0.05, max_step_fraction: 0.1, peak };
                let bare = elastic_peaks(&pair.periods_s, c.dt_s, &c.accel_mps2, &opts);
                let tail = elastic_peaks(&pair.periods_s, c.dt_s, &padded, &opts);
                for (t, (a, b)) in pair.periods_s.iter().zip(bare.iter().zip(&tail)) {
                    assert!(
                        (b / a - 1.0).abs() < 1e-12,
                        "{} T = {t} s: {a} without, {b} with the tail",
                        c.name
                    );
                }
            }
        }
    }
}
