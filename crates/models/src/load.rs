//! External loads: a harmonic force and a ground acceleration record.

use crate::error::{ModelError, check};

/// An external force history f(t) in N, with what the integrators need to respect its kinks.
pub trait Load: Sync {
    /// f(t), N.
    fn force(&self, t: f64) -> f64;
    /// The right derivative df/dt at t, N/s (Rosenbrock methods use it).
    fn rate(&self, t: f64) -> f64;
    /// The first instant strictly after `t` at which df/dt jumps, or at which the load asks
    /// steps to end ([`Harmonic::with_step_grid`]); `f64::INFINITY` if none. Adaptive
    /// integrators end a step there rather than step across it.
    fn next_breakpoint(&self, t: f64) -> f64;
}

/// f(t) = A sin(λ t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Harmonic {
    /// Amplitude A, N.
    pub amplitude_n: f64,
    /// Forcing circular frequency λ, rad/s.
    pub freq_rad_s: f64,
    /// Spacing of the step grid adaptive integrators must land on, s (0: none). See
    /// [`Harmonic::with_step_grid`].
    grid_s: f64,
}

impl Harmonic {
    /// A harmonic force with finite amplitude and `freq_rad_s > 0`.
    pub fn new(amplitude_n: f64, freq_rad_s: f64) -> Result<Self, ModelError> {
        check("force_amplitude_n", amplitude_n, true, "a finite amplitude in N")?;
        check("forcing_rad_s", freq_rad_s, freq_rad_s > 0.0, "a forcing frequency > 0 rad/s")?;
        Ok(Self { amplitude_n, freq_rad_s, grid_s: 0.0 })
    }

    /// The same force with `per_cycle` breakpoints a forcing period: adaptive integrators then
    /// end a step on each, so in a periodic steady state every cycle is sampled at the same
    /// instants and the numerical solution is periodic too. Without the grid, step sequences
    /// that drift against the cycle make the envelope jitter from cycle to cycle at the level of
    /// the integrator's tolerance, which the steady-state test would have to wait out.
    pub fn with_step_grid(self, per_cycle: u32) -> Self {
        let grid_s = if per_cycle == 0 { 0.0 } else { self.period() / f64::from(per_cycle) };
        Self { grid_s, ..self }
    }
    /// Forcing period 2π/λ, s.
    pub fn period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.freq_rad_s
    }
}

impl Load for Harmonic {
    #[inline]
    fn force(&self, t: f64) -> f64 {
        self.amplitude_n * crate::elementary::sin_cos(self.freq_rad_s * t).0
    }
    #[inline]
    fn rate(&self, t: f64) -> f64 {
        self.amplitude_n * self.freq_rad_s * crate::elementary::sin_cos(self.freq_rad_s * t).1
    }
    #[inline]
    fn next_breakpoint(&self, t: f64) -> f64 {
        if self.grid_s == 0.0 {
            return f64::INFINITY;
        }
        // the force is smooth: these are not kinks, only the instants steps must land on
        let g = self.grid_s;
        let b = (floor_nonnegative(t / g) + 1.0) * g;
        if b - t <= 1e-9 * g { b + g } else { b }
    }
}

/// ⌊x⌋ for x ≥ 0 (times since the start) by truncation: `f64::floor` is a library call on the
/// baseline x86-64 target, and the integrators ask for the next breakpoint every step.
#[inline]
fn floor_nonnegative(x: f64) -> f64 {
    if x >= 0.0 { (x as i64) as f64 } else { x.floor() }
}

/// Base excitation: the force −m a_g(t) with a_g linear between samples `dt_s` apart, starting
/// at t = 0, and zero after the last sample (free vibration).
#[derive(Clone, Copy, Debug)]
pub struct GroundMotion<'a> {
    mass_kg: f64,
    dt_s: f64,
    inv_dt: f64,
    /// time of the last sample, s
    duration_s: f64,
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
        let duration_s = (accel_mps2.len() - 1) as f64 * dt_s;
        Ok(Self { mass_kg, dt_s, inv_dt: 1.0 / dt_s, duration_s, accel_mps2 })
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
        self.duration_s
    }
    /// The force −m a_g at sample `i` (0 past the end), N.
    #[inline]
    pub fn force_at_sample(&self, i: usize) -> f64 {
        -self.mass_kg * self.accel_mps2.get(i).copied().unwrap_or(0.0)
    }

    #[inline]
    fn segment(&self, t: f64) -> (usize, f64) {
        let x = (t * self.inv_dt).max(0.0);
        // x ≥ 0: truncation is floor, and a single instruction where `floor` is a libm call on
        // the baseline x86-64 target (integrators call this several times a step); through
        // i64, because the baseline has no unsigned conversions and `as usize` both ways
        // costs a dozen instructions (x beyond i64 saturates, far past any record's end)
        let i = x as i64;
        (i as usize, x - i as f64)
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
        let x = (t * self.inv_dt).max(0.0);
        let mut next = ((x as i64) + 1) as f64 * self.dt_s;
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
    fn a_step_grid_puts_breakpoints_on_fractions_of_the_period() {
        let h = Harmonic::new(1.0, 10.0).expect("valid");
        assert_eq!(h.next_breakpoint(3.0), f64::INFINITY);
        let g = h.with_step_grid(32);
        let cell = h.period() / 32.0;
        assert_eq!(g.next_breakpoint(0.0), cell);
        // from a grid point (or a hair before it) the next one
        assert!((g.next_breakpoint(5.0 * cell) - 6.0 * cell).abs() < 1e-15);
        assert!((g.next_breakpoint(5.0 * cell - 1e-12 * cell) - 6.0 * cell).abs() < 1e-15);
        assert!((g.next_breakpoint(5.5 * cell) - 6.0 * cell).abs() < 1e-15);
        // every 32nd is a cycle boundary
        assert!((g.next_breakpoint(31.5 * cell) - h.period()).abs() < 1e-15);
        assert_eq!(g.force(0.3), h.force(0.3));
    }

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
