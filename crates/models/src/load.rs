//! External loads: a harmonic force and a ground acceleration record.

use crate::error::{ModelError, check};

/// An external force history f(t) in N, with what the integrators need to respect its kinks.
pub trait Load: Sync {
    /// f(t), N.
    fn force(&self, t: f64) -> f64;
    /// The right derivative df/dt at t, N/s (Rosenbrock methods use it).
    fn rate(&self, t: f64) -> f64;
    /// The first instant strictly after `t` at which df/dt jumps (`f64::INFINITY` if none).
    /// Adaptive integrators end a step there rather than step across a kink.
    fn next_breakpoint(&self, t: f64) -> f64;
}

/// f(t) = A sin(λ t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Harmonic {
    /// Amplitude A, N.
    pub amplitude_n: f64,
    /// Forcing circular frequency λ, rad/s.
    pub freq_rad_s: f64,
}

impl Harmonic {
    /// A harmonic force with finite amplitude and `freq_rad_s > 0`.
    pub fn new(amplitude_n: f64, freq_rad_s: f64) -> Result<Self, ModelError> {
        check("force_amplitude_n", amplitude_n, true, "a finite amplitude in N")?;
        check("forcing_rad_s", freq_rad_s, freq_rad_s > 0.0, "a forcing frequency > 0 rad/s")?;
        Ok(Self { amplitude_n, freq_rad_s })
    }
    /// Forcing period 2π/λ, s.
    pub fn period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.freq_rad_s
    }
}

impl Load for Harmonic {
    #[inline]
    fn force(&self, t: f64) -> f64 {
        self.amplitude_n * (self.freq_rad_s * t).sin()
    }
    #[inline]
    fn rate(&self, t: f64) -> f64 {
        self.amplitude_n * self.freq_rad_s * (self.freq_rad_s * t).cos()
    }
    #[inline]
    fn next_breakpoint(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
}

/// Base excitation: the force −m a_g(t) with a_g linear between samples `dt_s` apart, starting
/// at t = 0, and zero after the last sample (free vibration).
#[derive(Clone, Copy, Debug)]
pub struct GroundMotion<'a> {
    mass_kg: f64,
    dt_s: f64,
    inv_dt: f64,
    accel_mps2: &'a [f64],
}

impl<'a> GroundMotion<'a> {
    /// Borrow a record (accelerations in m/s²) for a frame of mass `mass_kg`.
    pub fn new(mass_kg: f64, dt_s: f64, accel_mps2: &'a [f64]) -> Result<Self, ModelError> {
        check("mass_kg", mass_kg, mass_kg > 0.0, "a mass > 0 kg")?;
        check("dt_s", dt_s, dt_s > 0.0, "a sample interval > 0 s")?;
        if accel_mps2.len() < 2 {
            return Err(ModelError::BadGroundMotion {
                problem: format!("{} samples; at least 2 are needed", accel_mps2.len()),
            });
        }
        if let Some(i) = accel_mps2.iter().position(|a| !a.is_finite()) {
            return Err(ModelError::BadGroundMotion {
                problem: format!("sample {i} is {} (not finite)", accel_mps2[i]),
            });
        }
        Ok(Self { mass_kg, dt_s, inv_dt: 1.0 / dt_s, accel_mps2 })
    }
    /// Sample interval, s.
    pub fn dt(&self) -> f64 {
        self.dt_s
    }
    /// Ground accelerations, m/s².
    pub fn samples(&self) -> &'a [f64] {
        self.accel_mps2
    }
    /// Frame mass, kg.
    pub fn mass(&self) -> f64 {
        self.mass_kg
    }
    /// Time of the last sample, s.
    pub fn duration(&self) -> f64 {
        (self.accel_mps2.len() - 1) as f64 * self.dt_s
    }
    /// The force −m a_g at sample `i` (0 past the end), N.
    #[inline]
    pub fn force_at_sample(&self, i: usize) -> f64 {
        -self.mass_kg * self.accel_mps2.get(i).copied().unwrap_or(0.0)
    }

    #[inline]
    fn segment(&self, t: f64) -> (usize, f64) {
        let x = (t * self.inv_dt).max(0.0);
        let i = x.floor();
        (i as usize, x - i)
    }
}

impl Load for GroundMotion<'_> {
    #[inline]
    fn force(&self, t: f64) -> f64 {
        let (i, frac) = self.segment(t);
        let n = self.accel_mps2.len();
        if i + 1 >= n {
            return if i + 1 == n && frac == 0.0 { self.force_at_sample(i) } else { 0.0 };
        }
        let a = self.accel_mps2[i] + frac * (self.accel_mps2[i + 1] - self.accel_mps2[i]);
        -self.mass_kg * a
    }
    #[inline]
    fn rate(&self, t: f64) -> f64 {
        let (i, _) = self.segment(t);
        if i + 1 >= self.accel_mps2.len() {
            return 0.0;
        }
        -self.mass_kg * (self.accel_mps2[i + 1] - self.accel_mps2[i]) * self.inv_dt
    }
    #[inline]
    fn next_breakpoint(&self, t: f64) -> f64 {
        let last = self.duration();
        if t >= last {
            return f64::INFINITY;
        }
        let (i, _) = self.segment(t);
        let mut next = (i + 1) as f64 * self.dt_s;
        if next - t <= 1e-9 * self.dt_s {
            next += self.dt_s;
        }
        next.min(last)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ground_motion_is_linear_between_samples_and_zero_after() {
        let a = [0.0, 1.0, -1.0];
        let g = GroundMotion::new(2.0, 0.5, &a).expect("valid");
        assert_eq!(g.force(0.25), -1.0);
        assert_eq!(g.force(0.75), 0.0);
        assert_eq!(g.force(1.0), 2.0);
        assert_eq!(g.force(1.5), 0.0);
        assert_eq!(g.rate(0.1), -4.0);
        assert_eq!(g.next_breakpoint(0.0), 0.5);
        assert_eq!(g.next_breakpoint(0.5), 1.0);
        assert_eq!(g.next_breakpoint(0.7), 1.0);
        assert_eq!(g.next_breakpoint(1.0), f64::INFINITY);
    }

    #[test]
    fn bad_records_are_refused() {
        assert!(matches!(GroundMotion::new(1.0, 0.01, &[0.0]), Err(ModelError::BadGroundMotion { .. })));
        let e = GroundMotion::new(1.0, 0.01, &[0.0, f64::NAN]).err().map(|e| e.to_string());
        assert!(e.is_some_and(|m| m.contains("sample 1")));
    }
}
