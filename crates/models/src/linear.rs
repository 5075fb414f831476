//! Textbook closed forms of the linear SDOF `m ü + c u̇ + k u = f(t)` from rest
//! (Chopra, *Dynamics of Structures*, ch. 3–4). They are written out term by term, apart from
//! any integrator, so that tests can hold the integrators to them.

use crate::Frame;

/// Steady-state amplitude under `A sin(λ t)`: `A / √((k − m λ²)² + (c λ)²)`, m.
pub fn steady_amplitude(frame: &Frame, amplitude_n: f64, freq_rad_s: f64) -> f64 {
    let (m, c, k) = (frame.mass(), frame.damping(), frame.stiffness());
    let re = k - m * freq_rad_s * freq_rad_s;
    let im = c * freq_rad_s;
    amplitude_n / re.hypot(im)
}

/// Phase lag φ of the steady response `X sin(λ t − φ)`, rad in [0, π].
pub fn steady_phase(frame: &Frame, freq_rad_s: f64) -> f64 {
    let (m, c, k) = (frame.mass(), frame.damping(), frame.stiffness());
    (c * freq_rad_s).atan2(k - m * freq_rad_s * freq_rad_s)
}

fn damped(frame: &Frame) -> (f64, f64, f64) {
    let (w, z) = (frame.omega(), frame.xi());
    (w, z, w * (1.0 - z * z).sqrt())
}

/// (u, u̇) at `t` under `A sin(λ t)` applied from rest at t = 0: steady part plus the decaying
/// transient that makes u(0) = u̇(0) = 0.
pub fn harmonic_from_rest(frame: &Frame, amplitude_n: f64, freq_rad_s: f64, t: f64) -> (f64, f64) {
    let x = steady_amplitude(frame, amplitude_n, freq_rad_s);
    let phi = steady_phase(frame, freq_rad_s);
    let (w, z, wd) = damped(frame);
    let l = freq_rad_s;
    // transient e^{−ζωt}(C1 cos ω_d t + C2 sin ω_d t) cancels u_ss(0) = −X sin φ, u̇_ss(0) = X λ cos φ
    let c1 = x * phi.sin();
    let c2 = (z * w * c1 - x * l * phi.cos()) / wd;
    let e = (-z * w * t).exp();
    let (s, c) = (wd * t).sin_cos();
    let u = x * (l * t - phi).sin() + e * (c1 * c + c2 * s);
    let v = x * l * (l * t - phi).cos() + e * (-z * w * (c1 * c + c2 * s) + wd * (-c1 * s + c2 * c));
    (u, v)
}

/// (u, u̇) at `t ≥ 0` under a force step `F0` applied at t = 0 to the frame at rest:
/// `u = (F0/k)[1 − e^{−ζωt}(cos ω_d t + ζ/√(1−ζ²) sin ω_d t)]`.
pub fn step_from_rest(frame: &Frame, force_n: f64, t: f64) -> (f64, f64) {
    let (w, z, wd) = damped(frame);
    let ust = force_n / frame.stiffness();
    let e = (-z * w * t).exp();
    let (s, c) = (wd * t).sin_cos();
    let q = (1.0 - z * z).sqrt();
    let u = ust * (1.0 - e * (c + z / q * s));
    let v = ust * e * (w / q) * s;
    (u, v)
}

/// (u, u̇) at `t ≥ 0` under the ramp `f = r t` from rest:
/// `u = (r/k)[t − 2ζ/ω + e^{−ζωt}((2ζ/ω) cos ω_d t − ((1 − 2ζ²)/ω_d) sin ω_d t)]`.
pub fn ramp_from_rest(frame: &Frame, rate_n_per_s: f64, t: f64) -> (f64, f64) {
    let (w, z, wd) = damped(frame);
    let r = rate_n_per_s / frame.stiffness();
    let e = (-z * w * t).exp();
    let (s, c) = (wd * t).sin_cos();
    let a = 2.0 * z / w;
    let b = -(1.0 - 2.0 * z * z) / wd;
    let u = r * (t - a + e * (a * c + b * s));
    let v = r * (1.0 + e * (-z * w * (a * c + b * s) + wd * (-a * s + b * c)));
    (u, v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> Frame {
        Frame::new(1.7, 2.3, 0.07).expect("valid")
    }

    /// Residual of `m ü + c u̇ + k u − f` by central differences of the closed form.
    fn ode_residual(f: impl Fn(f64) -> (f64, f64), force: impl Fn(f64) -> f64, t: f64) -> f64 {
        let fr = frame();
        let h = 1e-5;
        let (u, v) = f(t);
        let a = (f(t + h).1 - f(t - h).1) / (2.0 * h);
        let du = (f(t + h).0 - f(t - h).0) / (2.0 * h);
        assert!((du - v).abs() < 1e-8 * (1.0 + v.abs()), "u̇ is the derivative of u");
        fr.mass() * a + fr.damping() * v + fr.stiffness() * u - force(t)
    }

    #[test]
    fn closed_forms_satisfy_the_equation_of_motion_and_start_at_rest() {
        let fr = frame();
        for t in [0.3, 1.7, 5.0] {
            let r = ode_residual(|t| harmonic_from_rest(&fr, 1.2, 3.1, t), |t| 1.2 * (3.1 * t).sin(), t);
            assert!(r.abs() < 1e-6, "harmonic residual {r}");
            let r = ode_residual(|t| step_from_rest(&fr, 0.8, t), |_| 0.8, t);
            assert!(r.abs() < 1e-6, "step residual {r}");
            let r = ode_residual(|t| ramp_from_rest(&fr, 0.5, t), |t| 0.5 * t, t);
            assert!(r.abs() < 1e-6, "ramp residual {r}");
        }
        for (u, v) in [
            harmonic_from_rest(&fr, 1.2, 3.1, 0.0),
            step_from_rest(&fr, 0.8, 0.0),
            ramp_from_rest(&fr, 0.5, 0.0),
        ] {
            assert!(u.abs() < 1e-15 && v.abs() < 1e-14, "({u}, {v}) not at rest");
        }
    }

    #[test]
    fn steady_amplitude_limits() {
        let fr = frame();
        // quasi-static: A/k; resonance: A/(c ω).
        assert!((steady_amplitude(&fr, 1.0, 1e-6) - 1.0 / fr.stiffness()).abs() < 1e-9);
        let res = steady_amplitude(&fr, 1.0, fr.omega());
        assert!((res - 1.0 / (fr.damping() * fr.omega())).abs() < 1e-12);
    }
}
