//! Den Hartog (1930): the steady, non-stop response of a frame with Coulomb friction to a
//! harmonic force. J. P. Den Hartog, "Forced vibrations with combined viscous and Coulomb
//! damping", Phil. Mag. 9 (1930) 801–817.
//!
//! Two independent routes, both used as test oracles for the `coulomb` integrator and for
//! `friction_only` as α grows:
//! - [`amplitude_ratio_undamped`]: Den Hartog's closed form for c = 0,
//!   `X/x_st = √(V² − μ² U²)`, `V = 1/(1 − r²)`, `U = tan(π/2r)/r`, valid below the bound
//!   [`nonstop_bound`];
//! - [`nonstop_steady_state`]: his half-cycle construction, re-derived for any c ≥ 0. The
//!   steady motion is odd-symmetric, `x(t + π/λ) = −x(t)`, and during the half-cycle between
//!   two velocity zeros the friction is the constant −F, so the motion is a linear-oscillator
//!   solution. Requiring x: −X → X, u̇: 0 → 0 gives two linear equations for the force's phase
//!   components and a quadratic for X. The answer is accepted only if the velocity keeps its
//!   sign over the half-cycle and the mass does not stick at the reversal (non-stop motion).
//!
//! At c = 0 the second reproduces the first (a test below); for c > 0 it is the reference.

use crate::Frame;
use std::f64::consts::PI;

/// Den Hartog's `X / x_st` for `m ẍ + k x ± F = P0 cos(Ω t)`, c = 0, with `r = Ω/ω` and
/// `μ = F/P0`, or `None` where the formula has no real value or the motion stops
/// (`μ ≥ μ_b(r)`).
pub fn amplitude_ratio_undamped(r: f64, mu: f64) -> Option<f64> {
    if !(r > 0.0 && mu >= 0.0) || (r - 1.0).abs() < 1e-9 {
        return None;
    }
    if mu >= nonstop_bound(r) {
        return None;
    }
    let v = 1.0 / (1.0 - r * r);
    let u = (PI / (2.0 * r)).tan() / r;
    let rad = v * v - mu * mu * u * u;
    (rad > 0.0).then(|| rad.sqrt())
}

/// Den Hartog's bound μ_b(r) on `F/P0` below which the c = 0 motion never stops:
/// `μ_b = √(V² / (U² + (S/r²)²))`, `S = max_{θ∈(0,π)} [r sin(θ/r) + U r² (cos θ − cos(θ/r))]/sin θ`.
pub fn nonstop_bound(r: f64) -> f64 {
    let v = 1.0 / (1.0 - r * r);
    let u = (PI / (2.0 * r)).tan() / r;
    let s = |th: f64| (r * (th / r).sin() + u * r * r * (th.cos() - (th / r).cos())) / th.sin();
    // dense scan, then golden-section refinement around the best sample
    let n = 2000;
    let (mut best, mut best_th) = (f64::NEG_INFINITY, PI / 2.0);
    for i in 1..n {
        let th = PI * i as f64 / n as f64;
        let val = s(th);
        if val > best {
            best = val;
            best_th = th;
        }
    }
    let (mut a, mut b) = ((best_th - PI / n as f64).max(1e-9), (best_th + PI / n as f64).min(PI - 1e-9));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let (x1, x2) = (b - g * (b - a), a + g * (b - a));
        if s(x1) > s(x2) { b = x2 } else { a = x1 }
    }
    let smax = s(0.5 * (a + b)).max(best);
    (v * v / (u * u + (smax / (r * r)).powi(2))).sqrt()
}

/// The non-stop steady state found by the half-cycle construction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NonStopSteadyState {
    /// Amplitude X (half the peak-to-peak), m.
    pub amplitude_m: f64,
    /// Phase φ of the force `P0 cos(λ t + φ)` relative to the instant the mass is at −X, rad.
    pub phase_rad: f64,
}

/// Steady, non-stop motion of `m ẍ + c ẋ + k x + F sgn(ẋ) = P0 cos(λ t)` (equivalently
/// `P0 sin(λt)`: only the time origin differs), or `None` if the construction gives no
/// non-stop solution (the mass sticks at some part of the cycle).
pub fn nonstop_steady_state(
    frame: &Frame,
    amplitude_n: f64,
    freq_rad_s: f64,
    friction_n: f64,
) -> Option<NonStopSteadyState> {
    let (m, c, k) = (frame.mass(), frame.damping(), frame.stiffness());
    let (w, z) = (frame.omega(), frame.xi());
    let wd = w * (1.0 - z * z).sqrt();
    let l = freq_rad_s;
    let tau = PI / l;
    // receptance H = 1/(k − m λ² + i c λ)
    let (dr, di) = (k - m * l * l, c * l);
    let den = dr * dr + di * di;
    let (hr, hi) = (dr / den, -di / den);
    // homogeneous propagator Φ(τ)
    let e = (-z * w * tau).exp();
    let (s, co) = (wd * tau).sin_cos();
    let phi = [[e * (co + z * w / wd * s), e * s / wd], [-e * w * w / wd * s, e * (co - z * w / wd * s)]];
    // (Φ + I) z0 = −w(X), w(X) = X (e1 + Φ e1) + (F/k)(e1 − Φ e1), z0 = M [a, b]
    let fk = friction_n / k;
    let wx = [1.0 + phi[0][0], phi[1][0]];
    let w0 = [fk * (1.0 - phi[0][0]), -fk * phi[1][0]];
    let pi_ = [[phi[0][0] + 1.0, phi[0][1]], [phi[1][0], phi[1][1] + 1.0]];
    let mm = [[hr, hi], [-l * hi, l * hr]];
    // [a, b] = −M⁻¹ (Φ+I)⁻¹ w(X) = X p + q
    let solve2 = |a: [[f64; 2]; 2], b: [f64; 2]| {
        let d = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        [(b[0] * a[1][1] - a[0][1] * b[1]) / d, (a[0][0] * b[1] - a[1][0] * b[0]) / d]
    };
    let p = solve2(mm, solve2(pi_, wx));
    let q = solve2(mm, solve2(pi_, w0));
    let (p, q) = ([-p[0], -p[1]], [-q[0], -q[1]]);
    let qa = p[0] * p[0] + p[1] * p[1];
    let qb = 2.0 * (p[0] * q[0] + p[1] * q[1]);
    let qc = q[0] * q[0] + q[1] * q[1] - amplitude_n * amplitude_n;
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 {
        return None;
    }
    let x = (-qb + disc.sqrt()) / (2.0 * qa);
    if !(x > 0.0) {
        return None;
    }
    let (a, b) = (x * p[0] + q[0], x * p[1] + q[1]);
    // the force a cos λt + b sin λt = P0 cos(λ t + φ): a = P0 cos φ, b = −P0 sin φ
    let phase = (-b).atan2(a);
    // non-stop checks: no sticking at the reversal, velocity positive over the half-cycle
    if amplitude_n * phase.cos() + k * x - friction_n <= 0.0 {
        return None;
    }
    let xp0 = a * hr + b * hi;
    let vp0 = l * (-a * hi + b * hr);
    let (h0x, h0v) = (-x - xp0 + fk, -vp0);
    let scale = x * w;
    for i in 1..400 {
        let t = tau * i as f64 / 400.0;
        let (sl, cl) = (l * t).sin_cos();
        let vp = l * (a * (-hr * sl - hi * cl) + b * (hr * cl - hi * sl));
        let e = (-z * w * t).exp();
        let (s, co) = (wd * t).sin_cos();
        let vh = e * (h0v * co - (w * w * h0x + z * w * h0v) / wd * s);
        if vp + vh < -1e-9 * scale {
            return None;
        }
    }
    let _ = m;
    Some(NonStopSteadyState { amplitude_m: x, phase_rad: phase })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bound_matches_the_values_quoted_by_den_hartog() {
        // PHYSICS.md: μ_b → π/4 at r = 1; ≈ 0.14 at r = 0.4; ≈ 0.6 at r = 2.
        assert!((nonstop_bound(1.0 + 1e-4) - PI / 4.0).abs() < 2e-3, "{}", nonstop_bound(1.0001));
        assert!((nonstop_bound(0.4) - 0.14).abs() < 0.01, "{}", nonstop_bound(0.4));
        assert!((nonstop_bound(2.0) - 0.6).abs() < 0.03, "{}", nonstop_bound(2.0));
    }

    #[test]
    fn zero_friction_is_the_linear_amplitude() {
        for r in [0.5, 0.8, 1.5, 3.0] {
            let x = amplitude_ratio_undamped(r, 0.0).expect("valid");
            assert!((x - 1.0 / (1.0 - r * r).abs()).abs() < 1e-12);
        }
    }

    #[test]
    fn half_cycle_construction_reproduces_the_closed_form_without_viscosity() {
        // An independent re-derivation must agree with Den Hartog's formula where both apply.
        let frame = Frame::new(1.0, 1.0, 0.0).expect("valid");
        let mut compared = 0;
        for &r in &[0.6, 0.8, 1.3, 2.0, 3.0] {
            for &mu in &[0.05, 0.2, 0.4, 0.55] {
                let closed = amplitude_ratio_undamped(r, mu);
                let built = nonstop_steady_state(&frame, 1.0, r, mu).map(|s| s.amplitude_m);
                match (closed, built) {
                    (Some(a), Some(b)) => {
                        assert!((a - b).abs() < 1e-9 * a, "r={r} mu={mu}: {a} vs {b}");
                        compared += 1;
                    }
                    (None, None) => {}
                    // near the bound the two stop criteria may differ by the scan resolution
                    (a, b) => assert!(
                        (mu - nonstop_bound(r)).abs() < 0.02,
                        "r={r} mu={mu}: closed {a:?} vs built {b:?}, bound {}",
                        nonstop_bound(r)
                    ),
                }
            }
        }
        assert!(compared >= 12, "only {compared} cases inside the non-stop region");
    }

    #[test]
    fn viscous_damping_lowers_the_amplitude() {
        let f0 = Frame::new(1.0, 1.0, 0.0).expect("valid");
        let f1 = Frame::new(1.0, 1.0, 0.05).expect("valid");
        let a0 = nonstop_steady_state(&f0, 1.0, 1.5, 0.2).expect("non-stop").amplitude_m;
        let a1 = nonstop_steady_state(&f1, 1.0, 1.5, 0.2).expect("non-stop").amplitude_m;
        assert!(a1 < a0 && a1 > 0.8 * a0, "{a1} vs {a0}");
    }
}
