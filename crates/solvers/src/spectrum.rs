//! The elastic displacement response spectrum of a ground-motion record: the bare frame's peak
//! relative displacement for many periods, the normaliser of every spectral result.
//!
//! Each oscillator is stepped by the Nigam–Jennings (1969) recurrence, exact for input linear
//! between samples, on sub-steps of at most `max_step_fraction × T` (so that the short-period
//! peak is not read off a coarse grid). With [`PeakReading::Continuous`] the true maximum
//! inside a step is found from the closed form wherever it could exceed the running peak.
//! Four periods advance together so that the recurrence's latency is hidden.

use crate::phase::{Forcing, Oscillator, Trajectory, find_root};

/// How the peak |u| is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PeakReading {
    /// The largest |u| at the (sub-)step instants.
    Samples,
    /// The largest |u| of the continuous solution (interior extrema located exactly).
    Continuous,
}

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

const LANES: usize = 4;

/// Peak relative displacement (m) of the bare frame with damping `opts.xi` for each period in
/// `periods_s`, under the ground acceleration `accel_mps2` sampled every `dt_s`, from rest, over
/// the record's duration.
pub fn elastic_peaks(periods_s: &[f64], dt_s: f64, accel_mps2: &[f64], opts: &SpectrumOptions) -> Vec<f64> {
    let mut out = vec![0.0; periods_s.len()];
    if accel_mps2.len() < 2 {
        return out;
    }
    // group periods by their sub-step count, then run them four at a time
    let n_sub_of = |t: f64| (dt_s / (opts.max_step_fraction * t)).ceil().max(1.0) as usize;
    let mut order: Vec<usize> = (0..periods_s.len()).collect();
    order.sort_by_key(|&i| n_sub_of(periods_s[i]));
    for chunk in order.chunk_by(|&a, &b| n_sub_of(periods_s[a]) == n_sub_of(periods_s[b])) {
        for lanes in chunk.chunks(LANES) {
            let mut omegas = [0.0; LANES];
            for l in 0..LANES {
                let p = periods_s[lanes[l.min(lanes.len() - 1)]];
                omegas[l] = 2.0 * std::f64::consts::PI / p;
            }
            let peaks = run_lanes(&omegas, n_sub_of(periods_s[lanes[0]]), dt_s, accel_mps2, opts);
            for (l, &i) in lanes.iter().enumerate() {
                out[i] = peaks[l];
            }
        }
    }
    out
}

fn run_lanes(
    omegas: &[f64; LANES],
    n_sub: usize,
    dt: f64,
    acc: &[f64],
    opts: &SpectrumOptions,
) -> [f64; LANES] {
    let h = dt / n_sub as f64;
    let mut a = [[[0.0; 2]; 2]; LANES];
    let mut b = [[[0.0; 2]; 2]; LANES];
    for l in 0..LANES {
        (a[l], b[l]) = nigam_jennings(omegas[l], opts.xi, h);
    }
    let mut x = [0.0; LANES];
    let mut v = [0.0; LANES];
    let mut peak = [0.0f64; LANES];
    let continuous = opts.peak == PeakReading::Continuous;
    let inv = 1.0 / n_sub as f64;
    for i in 0..acc.len() - 1 {
        let (g0, g1) = (acc[i], acc[i + 1]);
        for j in 0..n_sub {
            let s0 = g0 + (g1 - g0) * (j as f64 * inv);
            let s1 = g0 + (g1 - g0) * ((j + 1) as f64 * inv);
            let mut x1 = [0.0; LANES];
            let mut v1 = [0.0; LANES];
            let mut check = false;
            for l in 0..LANES {
                x1[l] = a[l][0][0] * x[l] + a[l][0][1] * v[l] + b[l][0][0] * s0 + b[l][0][1] * s1;
                v1[l] = a[l][1][0] * x[l] + a[l][1][1] * v[l] + b[l][1][0] * s0 + b[l][1][1] * s1;
                peak[l] = peak[l].max(x1[l].abs());
                // could the continuous maximum inside this step exceed the running peak?
                let bound = x[l].abs().max(x1[l].abs()) + 0.5 * h * v[l].abs().max(v1[l].abs());
                check |= v[l] * v1[l] < 0.0 && bound > peak[l];
            }
            if continuous && check {
                let t0 = (i as f64 + j as f64 * inv) * dt;
                for l in 0..LANES {
                    if v[l] * v1[l] < 0.0 {
                        let e = interior_extremum(omegas[l], opts.xi, t0, h, x[l], v[l], s0, s1);
                        peak[l] = peak[l].max(e.abs());
                    }
                }
            }
            x = x1;
            v = v1;
        }
    }
    peak
}

#[cold]
fn interior_extremum(omega: f64, xi: f64, t0: f64, h: f64, x0: f64, v0: f64, a0: f64, a1: f64) -> f64 {
    let osc = Oscillator::new(1.0, 2.0 * xi * omega, omega * omega);
    let forcing = Forcing::Ramp { t0, p0: -a0, slope: -(a1 - a0) / h };
    let tr = Trajectory::start(&osc, forcing, 0.0, t0, x0, v0);
    let v1 = tr.at(t0 + h).1;
    let tz = find_root(|t| tr.at(t).1, t0, t0 + h, v0, v1);
    tr.at(tz).0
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
}
