//! The ground acceleration a building is shaken by: a record (linear between samples, zero after
//! the last) or a harmonic a_g = A sin λt.

use crate::error::{FrameError, check};

/// A ground acceleration history a_g(t), m/s².
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GroundLoad<'a> {
    /// Samples `dt_s` apart from t = 0, linear between them and zero after the last (free
    /// vibration), as `models::GroundMotion`.
    Record {
        /// Sample interval, s.
        dt_s: f64,
        /// a_g at the samples, m/s².
        accel_mps2: &'a [f64],
    },
    /// a_g = `amp_mps2` sin(`freq_rad_s` t).
    Harmonic {
        /// Amplitude A, m/s².
        amp_mps2: f64,
        /// λ, rad/s.
        freq_rad_s: f64,
    },
}

/// The law of a_g on one segment of a load.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Accel {
    /// a_g = a0 + slope (t − t0).
    Ramp { t0: f64, a0: f64, slope: f64 },
    /// a_g = amp sin(λ t).
    Sine { amp: f64, lambda: f64 },
}

impl Accel {
    #[inline]
    pub(crate) fn value(&self, t: f64) -> f64 {
        match *self {
            Accel::Ramp { t0, a0, slope } => a0 + slope * (t - t0),
            Accel::Sine { amp, lambda } => amp * (lambda * t).sin(),
        }
    }

    /// a_g and its first three derivatives at t.
    #[inline]
    pub(crate) fn derivatives(&self, t: f64) -> [f64; 4] {
        match *self {
            Accel::Ramp { t0, a0, slope } => [a0 + slope * (t - t0), slope, 0.0, 0.0],
            Accel::Sine { amp, lambda } => {
                let (s, c) = (lambda * t).sin_cos();
                let (a1, a2) = (amp * lambda, amp * lambda * lambda);
                [amp * s, a1 * c, -a2 * s, -a2 * lambda * c]
            }
        }
    }
}

impl GroundLoad<'_> {
    /// Check the record (≥ 2 finite samples, dt > 0) or the harmonic (finite A, λ > 0).
    pub fn validate(&self) -> Result<(), FrameError> {
        match *self {
            GroundLoad::Record { dt_s, accel_mps2 } => {
                check("dt_s", None, dt_s, dt_s > 0.0, "a sample interval > 0 s")?;
                if accel_mps2.len() < 2 {
                    return Err(FrameError::OutOfRange {
                        name: "ground motion samples",
                        storey: None,
                        value: accel_mps2.len() as f64,
                        expected: "at least 2 samples",
                    });
                }
                if let Some(&a) = accel_mps2.iter().find(|a| !a.is_finite()) {
                    return Err(FrameError::OutOfRange {
                        name: "ground acceleration",
                        storey: None,
                        value: a,
                        expected: "finite samples in m/s^2",
                    });
                }
                Ok(())
            }
            GroundLoad::Harmonic { amp_mps2, freq_rad_s } => {
                check("harmonic amplitude", None, amp_mps2, true, "a finite amplitude in m/s^2")?;
                check("harmonic frequency", None, freq_rad_s, freq_rad_s > 0.0, "a frequency > 0 rad/s")
            }
        }
    }

    /// The forcing frequency of a harmonic load.
    pub(crate) fn forcing_frequency(&self) -> Option<f64> {
        match *self {
            GroundLoad::Harmonic { freq_rad_s, .. } => Some(freq_rad_s),
            GroundLoad::Record { .. } => None,
        }
    }

    /// Number of segments.
    pub(crate) fn segment_count(&self) -> usize {
        match *self {
            GroundLoad::Record { accel_mps2, .. } => accel_mps2.len(),
            GroundLoad::Harmonic { .. } => 1,
        }
    }

    /// Segment `i`: start, end (may be ∞) and the law on it.
    pub(crate) fn segment(&self, i: usize) -> (f64, f64, Accel) {
        match *self {
            GroundLoad::Record { dt_s, accel_mps2 } => {
                let n = accel_mps2.len();
                if i + 1 < n {
                    let t0 = i as f64 * dt_s;
                    let (a0, a1) = (accel_mps2[i], accel_mps2[i + 1]);
                    (t0, (i + 1) as f64 * dt_s, Accel::Ramp { t0, a0, slope: (a1 - a0) / dt_s })
                } else {
                    let t0 = (n - 1) as f64 * dt_s;
                    (t0, f64::INFINITY, Accel::Ramp { t0, a0: 0.0, slope: 0.0 })
                }
            }
            GroundLoad::Harmonic { amp_mps2, freq_rad_s } => {
                (0.0, f64::INFINITY, Accel::Sine { amp: amp_mps2, lambda: freq_rad_s })
            }
        }
    }

    /// a_g(t), m/s² (right-continuous at a record's last sample: zero after it).
    pub fn accel(&self, t: f64) -> f64 {
        match *self {
            GroundLoad::Record { dt_s, accel_mps2 } => {
                let x = (t / dt_s).max(0.0);
                let i = x.floor() as usize;
                if i + 1 < accel_mps2.len() {
                    let f = x - i as f64;
                    accel_mps2[i] + f * (accel_mps2[i + 1] - accel_mps2[i])
                } else if i + 1 == accel_mps2.len() && x == i as f64 {
                    accel_mps2[i]
                } else {
                    0.0
                }
            }
            GroundLoad::Harmonic { amp_mps2, freq_rad_s } => amp_mps2 * (freq_rad_s * t).sin(),
        }
    }
}
