//! Step-size control of the adaptive methods: the error norm relative to each state's running
//! magnitude, the step proposal, and landing on the load's kinks. The factor e^(−1/q) for the
//! usual orders q = 3, 4, 5 comes from a bit-level guess and one Newton step (to 0.1–0.4 %,
//! which step control does not notice) instead of `cbrt`, square roots or `powf`.

use crate::SolveError;
use models::ode::OdeModel;

/// Error control of the adaptive integrators.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveConfig {
    /// Relative tolerance on every state, relative to the largest magnitude it has
    /// reached so far (so the error is controlled relative to the response amplitude).
    pub rtol: f64,
    /// Largest step, s.
    pub h_max: f64,
    /// Step budget; exceeding it is [`SolveError::TooManySteps`].
    pub max_steps: u64,
}

impl AdaptiveConfig {
    /// `rtol` with no step cap and a budget of 20 million steps.
    pub fn with_rtol(rtol: f64) -> Self {
        Self { rtol, h_max: f64::INFINITY, max_steps: 20_000_000 }
    }

    pub(super) fn validate(&self) -> Result<(), SolveError> {
        if !(self.rtol > 1e-14 && self.rtol < 1.0) {
            return Err(SolveError::BadSetting {
                name: "rtol",
                value: self.rtol,
                expected: "1e-14 < rtol < 1",
            });
        }
        if !(self.h_max > 0.0) {
            return Err(SolveError::BadSetting {
                name: "h_max_s",
                value: self.h_max,
                expected: "h_max > 0 s",
            });
        }
        Ok(())
    }
}

/// Step-size control shared by the adaptive methods.
pub(super) struct Controller<const N: usize> {
    cfg: AdaptiveConfig,
    /// running max |y_i|, floored by the model's absolute scale
    pub(super) reference: [f64; N],
    /// 1 / (error order)
    inv_order: f64,
    /// the error order, when it is a whole number
    order: u32,
    rejected_last: bool,
}

impl<const N: usize> Controller<N> {
    pub(super) fn new<M: OdeModel<N>>(model: &M, cfg: AdaptiveConfig, error_order: f64) -> Self {
        let mut reference = [0.0; N];
        for (i, r) in reference.iter_mut().enumerate() {
            *r = model.abs_floor(i);
        }
        let order = if error_order.fract() == 0.0 { error_order as u32 } else { 0 };
        Self { cfg, reference, inv_order: 1.0 / error_order, order, rejected_last: false }
    }

    /// RMS of err_i / (rtol · max(|y_i|, |y1_i|, reference_i)).
    pub(super) fn norm(&self, y: &[f64; N], y1: &[f64; N], err: &[f64; N]) -> f64 {
        let mut s = 0.0;
        for i in 0..N {
            let sc = self.cfg.rtol * larger(larger(y[i].abs(), y1[i].abs()), self.reference[i]);
            let e = err[i] / sc;
            s += e * e;
        }
        (s / N as f64).sqrt()
    }

    pub(super) fn accept(&mut self, y1: &[f64; N]) {
        for i in 0..N {
            self.reference[i] = larger(self.reference[i], y1[i].abs());
        }
    }

    /// Next step after an attempt with error norm `e` (accepted iff e ≤ 1).
    pub(super) fn propose(&mut self, h: f64, e: f64) -> f64 {
        let e = e.max(1e-10);
        // e^(−1/q); the common orders without `powf`
        let root = match self.order {
            4 => inverse_fourth_root_approx(e),
            3 => 1.0 / cbrt_approx(e),
            5 => 1.0 / fifth_root_approx(e),
            _ => e.powf(-self.inv_order),
        };
        let mut fac = (0.9 * root).clamp(0.2, 5.0);
        if e > 1.0 {
            self.rejected_last = true;
            fac = fac.min(0.9);
        } else {
            if self.rejected_last {
                fac = fac.min(1.0);
            }
            self.rejected_last = false;
        }
        (h * fac).min(self.cfg.h_max)
    }

    /// Clip `h` to land on the load's next kink (or t_end) without leaving a sliver.
    pub(super) fn clip(&self, t: f64, h: f64, stop: f64) -> (f64, bool) {
        let rem = stop - t;
        if h >= rem * (1.0 - 1e-12) {
            (rem, true)
        } else if h > 0.5 * rem {
            (0.5 * rem, false)
        } else {
            (h, false)
        }
    }
}

/// Cube root of `x > 0` to 0.1 % (relative), for the step-size factor of the order-3 methods,
/// which needs no more (`f64::cbrt` is a slow software routine). A guess from a third of the
/// exponent bits, then one Newton step.
#[inline]
fn cbrt_approx(x: f64) -> f64 {
    let y = f64::from_bits(x.to_bits() / 3 + 0x2a9f_7893_782d_a1ce);
    (2.0 * y + x / (y * y)) * (1.0 / 3.0)
}

/// The larger of `a` and `b` by one comparison (`f64::max` also sorts out NaNs, which costs
/// instructions on every step; the states here are finite, checked before they are used).
#[inline(always)]
fn larger(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

/// x^(−1/4) for `x > 0` to 0.3 % (relative), for the order-4 methods' step-size factor (two
/// square roots and a division would sit on the step's critical path). A guess from a quarter
/// of the exponent bits, then one Newton step.
#[inline]
fn inverse_fourth_root_approx(x: f64) -> f64 {
    let y = f64::from_bits(0x4fea_ef26_ce91_4000 - x.to_bits() / 4);
    let y2 = y * y;
    y * (1.25 - 0.25 * x * y2 * y2)
}

/// Fifth root of `x > 0` to 0.4 % (relative), for DOPRI5's step-size factor (instead of
/// `powf`). A guess from a fifth of the exponent bits, then one Newton step.
#[inline]
fn fifth_root_approx(x: f64) -> f64 {
    let y = f64::from_bits(x.to_bits() / 5 + 0x3325_b080_4571_e666);
    let y2 = y * y;
    (4.0 * y + x / (y2 * y2)) * 0.2
}

pub(super) fn initial_step(t_end: f64, h_max: f64) -> f64 {
    (1e-6 * t_end.max(1.0)).min(h_max)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_approximate_cube_root_is_good_to_a_tenth_of_a_percent() {
        let mut worst: f64 = 0.0;
        let mut x = 1e-12;
        while x < 1e12 {
            worst = worst.max((super::cbrt_approx(x) / x.cbrt() - 1.0).abs());
            x *= 1.0173;
        }
        assert!(worst < 1.1e-3, "worst relative error {worst:e}");
    }

    #[test]
    fn the_approximate_inverse_fourth_root_is_good_to_a_third_of_a_percent() {
        let mut worst: f64 = 0.0;
        let mut x = 1e-10;
        while x < 1e10 {
            worst = worst.max((super::inverse_fourth_root_approx(x) * x.sqrt().sqrt() - 1.0).abs());
            x *= 1.0173;
        }
        assert!(worst < 3.1e-3, "worst relative error {worst:e}");
    }

    #[test]
    fn the_approximate_fifth_root_is_good_to_half_a_percent() {
        let mut worst: f64 = 0.0;
        let mut x = 1e-12;
        while x < 1e12 {
            worst = worst.max((super::fifth_root_approx(x) / x.powf(0.2) - 1.0).abs());
            x *= 1.0173;
        }
        assert!(worst < 3.5e-3, "worst relative error {worst:e}");
    }
}
