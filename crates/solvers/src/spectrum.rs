//! The elastic displacement response spectrum of a ground-motion record: the bare frame's peak
//! relative displacement for many periods, the normaliser of every spectral result.
//!
//! Each oscillator is stepped by the Nigam–Jennings (1969) recurrence, exact for input linear
//! between samples, on sub-steps of at most `max_step_fraction × T` (so that the short-period
//! peak is not read off a coarse grid). With [`PeakReading::Continuous`] the true maximum
//! inside a step is found from the closed form wherever it could exceed the peak (see
//! `run_lanes` for how that test is kept off the hot loop).
//!
//! PEER's published spectra are the [`PeakReading::Samples`] reading with sub-steps ≤ T/10:
//! `tests/peer_spectra.rs` reproduces them to their five printed digits. The continuous reading
//! is the true maximum, up to 1.5 % above that below 0.1 s, and does not depend on the sub-step.
//!
//! Speed: eight periods advance together, their coefficients laid out lane by lane so that the
//! compiler vectorises the recurrence and the recurrence's latency is hidden. 100 periods
//! 0.05–5 s on a 4172-sample record take about 0.5 ms (samples) and 0.8 ms (continuous) on one
//! core of the development machine (`cargo bench --workspace --bench kernels`), against 2.4 ms for
//! one period at a time.

use crate::phase::{Forcing, Oscillator, Trajectory};
use crate::sink::hermite_extremum;

pub use study::PeakReading;

/// Options of [`elastic_peaks`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpectrumOptions {
    /// Viscous damping ratio ξ.
    pub xi: f64,
    /// Sub-step so that h ≤ this fraction of the period (0.1 is the usual rule).
    pub max_step_fraction: f64,
    /// Peak reading.
    pub peak: PeakReading,
}

impl Default for SpectrumOptions {
    fn default() -> Self {
        Self { xi: 0.05, max_step_fraction: 0.1, peak: PeakReading::Continuous }
    }
}

/// Nigam–Jennings matrices (A, B) for `ẍ + 2ξωẋ + ω²x = −a(t)`, a linear over the step Δt:
/// `[x, ẋ]ᵢ₊₁ = A [x, ẋ]ᵢ + B [aᵢ, aᵢ₊₁]`. Written as in Nigam & Jennings (1969).
pub fn nigam_jennings(omega: f64, xi: f64, dt: f64) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
    let q = (1.0 - xi * xi).sqrt();
    let wd = omega * q;
    let e = (-xi * omega * dt).exp();
    let (s, c) = (wd * dt).sin_cos();
    let t2 = (2.0 * xi * xi - 1.0) / (omega * omega * dt);
    let t3 = 2.0 * xi / (omega * omega * omega * dt);
    let w2 = omega * omega;
    let a = [[e * (c + xi / q * s), e * s / wd], [-e * omega / q * s, e * (c - xi / q * s)]];
    let b11 = e * ((t2 + xi / omega) * s / wd + (t3 + 1.0 / w2) * c) - t3;
    let b12 = -e * (t2 * s / wd + t3 * c) - 1.0 / w2 + t3;
    let b21 = e * ((t2 + xi / omega) * (c - xi / q * s) - (t3 + 1.0 / w2) * (wd * s + xi * omega * c))
        + 1.0 / (w2 * dt);
    let b22 = -e * (t2 * (c - xi / q * s) - t3 * (wd * s + xi * omega * c)) - 1.0 / (w2 * dt);
    (a, [[b11, b12], [b21, b22]])
}

/// Oscillators advanced together: eight hide the recurrence's latency (a multiply and two adds,
/// about 12 cycles, per step) behind the work of the others.
const LANES: usize = 8;
/// Chunks of at most this many periods use a half-width kernel instead of padding.
const HALF: usize = 4;

/// Peak relative displacement (m) of the bare frame with damping `opts.xi` for each period in
/// `periods_s`, under the ground acceleration `accel_mps2` sampled every `dt_s`, from rest, over
/// the record's duration (no free vibration after the last sample).
///
/// Each period is computed independently of the others: its result does not depend on which
/// periods are asked for with it.
pub fn elastic_peaks(periods_s: &[f64], dt_s: f64, accel_mps2: &[f64], opts: &SpectrumOptions) -> Vec<f64> {
    elastic_spectrum(periods_s, dt_s, accel_mps2, opts).iter().map(|p| p.disp_m).collect()
}

/// The bare frame's peaks at one period.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ElasticPeaks {
    /// Peak |u|, m, read as [`SpectrumOptions::peak`] says.
    pub disp_m: f64,
    /// Peak |u̇|, m/s, at the (sub-)step instants (a velocity scale, e.g. for Π_α; it is not
    /// refined between them).
    pub vel_mps: f64,
}

/// [`elastic_peaks`] with the peak relative velocity beside each peak displacement (the same
/// run: the velocity costs nothing extra).
pub fn elastic_spectrum(
    periods_s: &[f64],
    dt_s: f64,
    accel_mps2: &[f64],
    opts: &SpectrumOptions,
) -> Vec<ElasticPeaks> {
    let mut out = vec![ElasticPeaks::default(); periods_s.len()];
    if accel_mps2.len() < 2 {
        return out;
    }
    // group periods by their sub-step count, then run them eight (or four) at a time
    let n_sub_of = |t: f64| (dt_s / (opts.max_step_fraction * t)).ceil().max(1.0) as usize;
    let mut order: Vec<usize> = (0..periods_s.len()).collect();
    order.sort_by_key(|&i| n_sub_of(periods_s[i]));
    for chunk in order.chunk_by(|&a, &b| n_sub_of(periods_s[a]) == n_sub_of(periods_s[b])) {
        let n_sub = n_sub_of(periods_s[chunk[0]]);
        for lanes in chunk.chunks(LANES) {
            let omega = |l: usize| 2.0 * std::f64::consts::PI / periods_s[lanes[l.min(lanes.len() - 1)]];
            let (disp, vel): (Vec<f64>, Vec<f64>) = if lanes.len() <= HALF {
                let omegas = std::array::from_fn(omega);
                let (d, v) = dispatch::<HALF>(&omegas, n_sub, dt_s, accel_mps2, opts);
                (d.to_vec(), v.to_vec())
            } else {
                let omegas = std::array::from_fn(omega);
                let (d, v) = dispatch::<LANES>(&omegas, n_sub, dt_s, accel_mps2, opts);
                (d.to_vec(), v.to_vec())
            };
            for (l, &i) in lanes.iter().enumerate() {
                out[i] = ElasticPeaks { disp_m: disp[l], vel_mps: vel[l] };
            }
        }
    }
    out
}

fn dispatch<const L: usize>(
    omegas: &[f64; L],
    n_sub: usize,
    dt: f64,
    acc: &[f64],
    opts: &SpectrumOptions,
) -> ([f64; L], [f64; L]) {
    match opts.peak {
        PeakReading::Samples => run_lanes::<L, false>(omegas, opts.xi, n_sub, dt, acc),
        PeakReading::Continuous => run_lanes::<L, true>(omegas, opts.xi, n_sub, dt, acc),
    }
}

/// The Nigam–Jennings coefficients of `L` oscillators, one array per coefficient so that the
/// lanes of each sit side by side (one vector load each).
struct Coefficients<const L: usize> {
    a00: [f64; L],
    a01: [f64; L],
    a10: [f64; L],
    a11: [f64; L],
    b00: [f64; L],
    b01: [f64; L],
    b10: [f64; L],
    b11: [f64; L],
}

impl<const L: usize> Coefficients<L> {
    fn new(omegas: &[f64; L], xi: f64, h: f64) -> Self {
        let ab: [_; L] = std::array::from_fn(|l| nigam_jennings(omegas[l], xi, h));
        Self {
            a00: std::array::from_fn(|l| ab[l].0[0][0]),
            a01: std::array::from_fn(|l| ab[l].0[0][1]),
            a10: std::array::from_fn(|l| ab[l].0[1][0]),
            a11: std::array::from_fn(|l| ab[l].0[1][1]),
            b00: std::array::from_fn(|l| ab[l].1[0][0]),
            b01: std::array::from_fn(|l| ab[l].1[0][1]),
            b10: std::array::from_fn(|l| ab[l].1[1][0]),
            b11: std::array::from_fn(|l| ab[l].1[1][1]),
        }
    }
}

/// `a` if it is larger, else `b`, in one `max` instruction (a NaN `a` is skipped, as `f64::max`
/// skips it; `f64::max` spends extra instructions on a NaN `b`, which the running peaks never are).
#[inline(always)]
fn larger(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

/// Record samples per block of the continuous reading's first pass.
const BLOCK: usize = 8;

/// `L` oscillators sharing a sub-step `h = dt / n_sub`.
struct Kernel<const L: usize> {
    c: Coefficients<L>,
    n_sub: usize,
    inv: f64,
}

impl<const L: usize> Kernel<L> {
    /// Step (x, v) over the record segments `first..last` (segment i runs from sample i to
    /// i + 1), calling `each(i, j, s0, s1, x, v, x1, v1)` after sub-step j of segment i with the
    /// ground acceleration at its ends and the states before and after it.
    #[inline(always)]
    fn advance(
        &self,
        acc: &[f64],
        (first, last): (usize, usize),
        x: &mut [f64; L],
        v: &mut [f64; L],
        mut each: impl FnMut(usize, usize, f64, f64, &[f64; L], &[f64; L], &[f64; L], &[f64; L]),
    ) {
        let c = &self.c;
        for (i, g) in acc[first..=last].windows(2).enumerate() {
            let (g0, dg) = (g[0], g[1] - g[0]);
            let mut s0 = g0;
            for j in 0..self.n_sub {
                // the last sub-step ends on the sample itself
                let s1 = if j + 1 == self.n_sub { g[1] } else { g0 + dg * ((j + 1) as f64 * self.inv) };
                let mut x1 = [0.0; L];
                let mut v1 = [0.0; L];
                for l in 0..L {
                    // the forcing terms do not depend on the state: off the critical path
                    let fx = c.b00[l] * s0 + c.b01[l] * s1;
                    let fv = c.b10[l] * s0 + c.b11[l] * s1;
                    x1[l] = (c.a00[l] * x[l] + c.a01[l] * v[l]) + fx;
                    v1[l] = (c.a10[l] * x[l] + c.a11[l] * v[l]) + fv;
                }
                each(first + i, j, s0, s1, x, v, &x1, &v1);
                *x = x1;
                *v = v1;
                s0 = s1;
            }
        }
    }
}

/// Peaks of `L` oscillators over the record, on sub-steps `h = dt / n_sub`: |u| (read as
/// `CONTINUOUS` says) and |u̇| at the sub-step instants.
///
/// The continuous reading refines a step in which u̇ changes sign and whose extremum could
/// exceed the peak, bounded by |u| at its ends plus h/2 times the larger |u̇| at its ends, by
/// locating the velocity zero on the closed form. Testing that on every step costs as much as
/// the recurrence, so it is done in two passes: the first steps through the record reading
/// sampled peaks and keeping, for each block of [`BLOCK`] samples, the state at its start and
/// the largest bound any step in it can have (largest |u| + h/2 · largest |u̇|); the second
/// re-runs, with the per-step test, only the blocks whose bound exceeds the sampled peak of the
/// whole record. A step whose bound does not exceed it cannot raise the peak, so the result is
/// the one a single pass testing every step against its running peak gives, and the re-run
/// steps repeat the first pass's arithmetic exactly.
fn run_lanes<const L: usize, const CONTINUOUS: bool>(
    omegas: &[f64; L],
    xi: f64,
    n_sub: usize,
    dt: f64,
    acc: &[f64],
) -> ([f64; L], [f64; L]) {
    let h = dt / n_sub as f64;
    let k = Kernel { c: Coefficients::new(omegas, xi, h), n_sub, inv: 1.0 / n_sub as f64 };
    let segments = acc.len() - 1;
    let (mut x, mut v, mut peak, mut vpeak) = ([0.0; L], [0.0; L], [0.0f64; L], [0.0f64; L]);
    if !CONTINUOUS {
        k.advance(acc, (0, segments), &mut x, &mut v, |_, _, _, _, _, _, x1, v1| {
            for l in 0..L {
                peak[l] = larger(x1[l].abs(), peak[l]);
                vpeak[l] = larger(v1[l].abs(), vpeak[l]);
            }
        });
        return (peak, vpeak);
    }
    let half_h = 0.5 * h;
    let blocks = segments.div_ceil(BLOCK);
    let span = |b: usize| (b * BLOCK, ((b + 1) * BLOCK).min(segments));
    // first pass: sampled peaks, block starts and block bounds
    let mut starts = Vec::with_capacity(blocks);
    let mut reach = Vec::with_capacity(blocks);
    for b in 0..blocks {
        starts.push((x, v));
        let mut bx: [f64; L] = std::array::from_fn(|l| x[l].abs());
        let mut bv: [f64; L] = std::array::from_fn(|l| v[l].abs());
        k.advance(acc, span(b), &mut x, &mut v, |_, _, _, _, _, _, x1, v1| {
            for l in 0..L {
                let ax1 = x1[l].abs();
                peak[l] = larger(ax1, peak[l]);
                bx[l] = larger(ax1, bx[l]);
                bv[l] = larger(v1[l].abs(), bv[l]);
            }
        });
        reach.push(std::array::from_fn::<f64, L, _>(|l| bx[l] + half_h * bv[l]));
        for l in 0..L {
            vpeak[l] = larger(bv[l], vpeak[l]);
        }
    }
    // second pass: the blocks where an interior extremum could exceed the sampled peak
    for b in 0..blocks {
        if !(0..L).any(|l| reach[b][l] > peak[l]) {
            continue;
        }
        let (mut x, mut v) = starts[b];
        k.advance(acc, span(b), &mut x, &mut v, |i, j, s0, s1, x0, v0, x1, v1| {
            for l in 0..L {
                let bound = larger(x0[l].abs(), x1[l].abs()) + half_h * larger(v0[l].abs(), v1[l].abs());
                if v0[l] * v1[l] < 0.0 && bound > peak[l] {
                    let t0 = (i as f64 + j as f64 * k.inv) * dt;
                    let e = interior_extremum(omegas[l], xi, t0, h, (x0[l], v0[l]), (x1[l], v1[l]), (s0, s1));
                    peak[l] = larger(e.abs(), peak[l]);
                }
            }
        });
    }
    (peak, vpeak)
}

/// |u| at the velocity zero inside a step (u̇ changes sign between (x0, v0) at `t0` and
/// (x1, v1) at `t0 + h`), from the closed form under the ground acceleration `a0 → a1`.
///
/// Newton's method on u̇(t) = 0 (u̇' = ü is known from the state), started at the extremum of the
/// step's cubic Hermite interpolant and kept inside the bracket by bisection. It stops when the
/// remaining distance to the root, about u̇/ü, moves u by less than round-off
/// (½ u̇²/|ü| ≤ 1e-16 |u|): two or three closed-form evaluations from the Hermite start.
#[cold]
#[inline(never)]
fn interior_extremum(
    omega: f64,
    xi: f64,
    t0: f64,
    h: f64,
    (x0, v0): (f64, f64),
    (x1, v1): (f64, f64),
    (a0, a1): (f64, f64),
) -> f64 {
    let osc = Oscillator::new(1.0, 2.0 * xi * omega, omega * omega);
    let forcing = Forcing::Ramp { t0, p0: -a0, slope: -(a1 - a0) / h };
    let tr = Trajectory::start(&osc, forcing, 0.0, t0, x0, v0);
    // u̇ has the sign of v0 at `lo` and of v1 at `hi`
    let (mut lo, mut hi) = (t0, t0 + h);
    let mut t = hermite_extremum(t0, x0, v0, t0 + h, x1, v1).map_or(0.5 * (lo + hi), |(t, _)| t);
    let mut x = x0;
    for _ in 0..100 {
        let v;
        (x, v) = tr.at(t);
        let a = osc.accel(forcing.value(t), 0.0, x, v);
        if v * v <= 2e-16 * (a * x).abs() {
            break;
        }
        if (v > 0.0) == (v0 > 0.0) {
            lo = t;
        } else {
            hi = t;
        }
        let newton = t - v / a;
        t = if newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
        if hi - lo <= 4.0 * f64::EPSILON * hi.abs() {
            x = tr.at(t).0;
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nigam_jennings_matches_the_closed_form_propagator() {
        // Two derivations: the published coefficients vs homogeneous + particular (phase.rs).
        let (w, xi, dt) = (7.3, 0.05, 0.013);
        let (a, b) = nigam_jennings(w, xi, dt);
        let osc = Oscillator::new(1.0, 2.0 * xi * w, w * w);
        let (x0, v0, g0, g1) = (0.01, -0.2, 0.7, -1.3);
        let tr = Trajectory::start(
            &osc,
            Forcing::Ramp { t0: 0.0, p0: -g0, slope: -(g1 - g0) / dt },
            0.0,
            0.0,
            x0,
            v0,
        );
        let (x1, v1) = tr.at(dt);
        let xn = a[0][0] * x0 + a[0][1] * v0 + b[0][0] * g0 + b[0][1] * g1;
        let vn = a[1][0] * x0 + a[1][1] * v0 + b[1][0] * g0 + b[1][1] * g1;
        assert!((xn - x1).abs() < 1e-15, "{xn} vs {x1}");
        assert!((vn - v1).abs() < 1e-14, "{vn} vs {v1}");
    }

    /// A deterministic test record, m/s²: enveloped white noise from an LCG plus a strong
    /// 0.4 s pulse late in the record, so that some peaks occur long after the strong motion.
    fn test_record(n: usize, dt: f64) -> Vec<f64> {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        (0..n)
            .map(|i| {
                state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
                let noise = (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
                let t = i as f64 * dt;
                let envelope = (t / 2.0).min(1.0) * (-(t - 6.0).max(0.0) / 3.0).exp();
                let pulse = if (10.0..10.8).contains(&t) {
                    3.0 * (std::f64::consts::TAU * t / 0.4).sin()
                } else {
                    0.0
                };
                2.0 * envelope * noise + pulse
            })
            .collect()
    }

    /// From the closed form of `phase.rs` over each record segment (independent of the
    /// recurrence and of the sub-steps): the sampled peak (at the sub-step instants), the largest
    /// |u| on a grid of `points` per sub-step, and how far that can fall short of the true
    /// maximum, max|ü| Δ²/8 for a grid spacing Δ (u is within ½|ü|(Δ/2)² of its extremum at the
    /// nearest grid point, since u̇ = 0 there); and the sampled peak |u̇|.
    fn brute_force(period: f64, xi: f64, dt: f64, acc: &[f64], n_sub: usize, points: usize) -> [f64; 4] {
        let w = std::f64::consts::TAU / period;
        let osc = Oscillator::new(1.0, 2.0 * xi * w, w * w);
        let grid = dt / (n_sub * points) as f64;
        let (mut x, mut v, mut sampled, mut fine, mut max_acc) = (0.0, 0.0, 0.0f64, 0.0f64, 0.0f64);
        let mut sampled_vel = 0.0f64;
        for (i, g) in acc.windows(2).enumerate() {
            let t0 = i as f64 * dt;
            let forcing = Forcing::Ramp { t0, p0: -g[0], slope: -(g[1] - g[0]) / dt };
            let tr = Trajectory::start(&osc, forcing, 0.0, t0, x, v);
            for k in 1..=n_sub * points {
                let t = t0 + k as f64 * grid;
                let (u, du) = tr.at(t);
                fine = fine.max(u.abs());
                max_acc = max_acc.max(osc.accel(forcing.value(t), 0.0, u, du).abs());
                if k % points == 0 {
                    sampled = sampled.max(u.abs());
                    sampled_vel = sampled_vel.max(du.abs());
                }
            }
            (x, v) = tr.at(t0 + dt);
        }
        [sampled, fine, max_acc * grid * grid / 8.0, sampled_vel]
    }

    #[test]
    fn peaks_match_a_brute_force_search_of_the_closed_form() {
        let dt = 0.02;
        let acc = test_record(800, dt);
        let periods = [0.03, 0.05, 0.08, 0.13, 0.2, 0.35, 0.7, 1.5, 3.0];
        for xi in [0.0, 0.05] {
            let opts = |peak| SpectrumOptions { xi, max_step_fraction: 0.1, peak };
            let cont = elastic_peaks(&periods, dt, &acc, &opts(PeakReading::Continuous));
            let samp = elastic_peaks(&periods, dt, &acc, &opts(PeakReading::Samples));
            let vel =
                |peak| elastic_spectrum(&periods, dt, &acc, &opts(peak)).iter().map(|p| p.vel_mps).collect();
            let (vel_cont, vel_samp): (Vec<f64>, Vec<f64>) =
                (vel(PeakReading::Continuous), vel(PeakReading::Samples));
            for (k, &t) in periods.iter().enumerate() {
                let n_sub = (dt / (0.1 * t)).ceil() as usize;
                let [sampled, fine, shortfall, sampled_vel] = brute_force(t, xi, dt, &acc, n_sub, 400);
                let what = format!("T = {t} s, ξ = {xi}, {n_sub} sub-steps");
                for v in [vel_cont[k], vel_samp[k]] {
                    assert!((v / sampled_vel - 1.0).abs() < 1e-10, "{what}: velocity {v} vs {sampled_vel}");
                }
                assert!((samp[k] / sampled - 1.0).abs() < 1e-10, "{what}: samples {} vs {sampled}", samp[k]);
                let (lo, hi) = (fine * (1.0 - 1e-12), fine + shortfall + 1e-12 * fine);
                assert!(
                    cont[k] >= lo && cont[k] <= hi,
                    "{what}: continuous {} vs grid {fine} + {shortfall:e}",
                    cont[k]
                );
                assert!(cont[k] >= samp[k], "{what}");
            }
            // at short periods the continuous maximum is not a sample
            assert!(cont[0] > samp[0] * (1.0 + 1e-4), "{} {}", cont[0], samp[0]);
        }
    }

    #[test]
    fn each_period_is_independent_of_the_others_asked_with_it() {
        let dt = 0.01;
        let acc = test_record(1500, dt);
        let periods: Vec<f64> = (0..23).map(|i| 0.04 * 1.25f64.powi(i)).collect();
        for peak in [PeakReading::Samples, PeakReading::Continuous] {
            let opts = SpectrumOptions { xi: 0.05, max_step_fraction: 0.1, peak };
            let all = elastic_peaks(&periods, dt, &acc, &opts);
            for (k, &t) in periods.iter().enumerate() {
                assert_eq!(elastic_peaks(&[t], dt, &acc, &opts)[0], all[k], "{peak:?} T = {t} s");
            }
        }
        assert!(
            elastic_peaks(&periods, dt, &acc[..1], &SpectrumOptions::default()).iter().all(|&p| p == 0.0)
        );
    }
}
