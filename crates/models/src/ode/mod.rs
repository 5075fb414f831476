//! Smooth (or, for elasto_plastic, piecewise-smooth) first-order forms of the models, for the
//! Runge–Kutta and Rosenbrock integrators.
//!
//! The state holds the mechanical variables only. The energy account is integrated by the
//! integrators alongside, by quadrature of the model's [`Powers`] over each step, so that the
//! implicit solves stay as small as the mechanics (3×3 for the staged models).
//!
//! | model | state |
//! |---|---|
//! | [`ElasticOde`] | u, u̇ |
//! | [`FrictionOnlyOde`] | u, u̇ |
//! | [`AssemblyOde`] (the paper's Eq. 6) | u, u̇, u_p |
//! | [`AssemblySlipRateOde`] | u, u̇, s = α u̇_p |
//! | [`ElastoPlasticOde`] (the paper's Eq. 8) | u, u̇, u_p |
//!
//! This file holds what every form shares (the trait, the power flows, the frame constants, the
//! observation) and the tests that hold each form to the trait's contract; `unstaged.rs` has the
//! two-state forms (no staging spring), `staged.rs` the three with the brace k_b in series.

use crate::{DamperKind, Frame, Observation};

mod staged;
mod unstaged;

pub use staged::{AssemblyOde, AssemblySlipRateOde, ElastoPlasticOde};
pub use unstaged::{ElasticOde, FrictionOnlyOde};

/// The power flows of a state, W: what the energy account integrates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Powers {
    /// Input power f u̇.
    pub input: f64,
    /// Viscous dissipation c u̇².
    pub viscous: f64,
    /// Slider dissipation f_d u̇_p (≥ 0).
    pub damper: f64,
    /// Its rate of change d(f_d u̇_p)/dt along the motion, W/s: the energy quadrature uses it
    /// at the step ends (a corrected trapezoid), which spares a mid-step evaluation of the
    /// damper law.
    pub damper_rate: f64,
}

/// A first-order system `y' = F(y, f)` driven by the external force `f(t)` (N).
///
/// Implemented by small `Copy` structs and used generically, so integrators monomorphise over it.
pub trait OdeModel<const N: usize>: Sync {
    /// The law, for reports.
    fn kind(&self) -> DamperKind;
    /// The state at rest, damper unslipped.
    fn at_rest(&self) -> [f64; N] {
        [0.0; N]
    }
    /// `F(y, f)`.
    fn rhs(&self, y: &[f64; N], f: f64) -> [f64; N];
    /// `∂F/∂y`, analytic.
    fn jacobian(&self, y: &[f64; N], f: f64) -> [[f64; N]; N];
    /// `∂F/∂f` (so that `∂F/∂t = ∂F/∂f · f'(t)`).
    fn force_sensitivity(&self, y: &[f64; N]) -> [f64; N];
    /// Displacement, velocity, damper force and slip at `t` (`dissipated` is left 0: the
    /// integrator fills it in).
    fn observe(&self, t: f64, y: &[f64; N]) -> Observation;
    /// Power flows at state `y` under force `f`.
    fn powers(&self, y: &[f64; N], f: f64) -> Powers;
    /// `F(y, f)`, the power flows and the observation of a step-end state at once: the
    /// integrators need all three there, and a model whose damper law is a transcendental
    /// function evaluates it once for them.
    #[inline]
    fn at_step_end(&self, t: f64, y: &[f64; N], f: f64) -> ([f64; N], Powers, Observation) {
        (self.rhs(y, f), self.powers(y, f), self.observe(t, y))
    }
    /// Stored energy (kinetic, strain) of state `y`, J.
    fn stored(&self, y: &[f64; N]) -> (f64, f64);
    /// The frame's viscous coefficient c, N·s/m (the viscous power is c u̇²).
    fn viscous_damping(&self) -> f64;
    /// Absolute floor of the error scale of component `i` (in its units), so that components
    /// that start at zero do not demand a relative accuracy of nothing.
    fn abs_floor(&self, i: usize) -> f64;
}

/// The observation of a state: every model's `observe` and `at_step_end` build it here
/// (`dissipated` is left 0: the integrator fills it in).
#[inline(always)]
pub(super) fn observation(
    t: f64,
    (disp, vel): (f64, f64),
    damper_force: f64,
    (slip, slip_vel): (f64, f64),
) -> Observation {
    Observation { t, disp, vel, damper_force, slip, slip_vel, dissipated: 0.0 }
}

/// Frame constants shared by every form, precomputed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct FrameConsts {
    pub(super) m: f64,
    pub(super) inv_m: f64,
    pub(super) c: f64,
    pub(super) k: f64,
}

impl FrameConsts {
    pub(super) fn new(frame: &Frame) -> Self {
        Self { m: frame.mass(), inv_m: 1.0 / frame.mass(), c: frame.damping(), k: frame.stiffness() }
    }
    /// A displacement scale: a millionth of the static deflection under the slip force (or of 1 mm).
    pub(super) fn disp_floor(&self, f_s: f64) -> f64 {
        1e-6 * if f_s > 0.0 { f_s / self.k } else { 1e-3 }
    }
    pub(super) fn floor(&self, f_s: f64, i: usize) -> f64 {
        let d = self.disp_floor(f_s);
        if i == 1 { d * (self.k * self.inv_m).sqrt() } else { d }
    }
    #[inline]
    pub(super) fn kinetic(&self, v: f64) -> f64 {
        0.5 * self.m * v * v
    }
    #[inline]
    pub(super) fn frame_powers(&self, v: f64, f: f64, (damper, damper_rate): (f64, f64)) -> Powers {
        Powers { input: f * v, viscous: self.c * v * v, damper, damper_rate }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DamperSpec;

    /// Central differences of `rhs` against the analytic Jacobian and force sensitivity.
    fn check_jacobian<const N: usize, M: OdeModel<N>>(m: &M, y: [f64; N], f: f64) {
        let j = m.jacobian(&y, f);
        for col in 0..N {
            let h = 1e-7 * y[col].abs().max(1e-4);
            let (mut yp, mut ym) = (y, y);
            yp[col] += h;
            ym[col] -= h;
            let (fp, fm) = (m.rhs(&yp, f), m.rhs(&ym, f));
            for row in 0..N {
                let fd = (fp[row] - fm[row]) / (2.0 * h);
                let tol = 1e-5 * (1.0 + fd.abs().max(j[row][col].abs()));
                assert!(
                    (fd - j[row][col]).abs() <= tol,
                    "{:?} J[{row}][{col}] analytic {} vs difference {fd}",
                    m.kind(),
                    j[row][col]
                );
            }
        }
        let s = m.force_sensitivity(&y);
        let (fp, fm) = (m.rhs(&y, f + 1e-6), m.rhs(&y, f - 1e-6));
        for row in 0..N {
            let fd = (fp[row] - fm[row]) / 2e-6;
            assert!((fd - s[row]).abs() <= 1e-6 * (1.0 + fd.abs()), "{:?} dF/df[{row}]", m.kind());
        }
    }

    fn setup() -> (Frame, DamperSpec) {
        let frame = Frame::new(1.3, 2.0, 0.05).expect("valid");
        let d = DamperSpec {
            kind: DamperKind::DamperAssembly,
            gamma2: 1.5,
            slip_force_n: 0.7,
            alpha_s_per_m: 20.0,
        };
        (frame, d)
    }

    #[test]
    fn analytic_jacobians_match_finite_differences() {
        let (frame, d) = setup();
        check_jacobian(&ElasticOde::new(&frame), [0.1, -0.3], 0.4);
        let fo = FrictionOnlyOde::new(&frame, &DamperSpec { kind: DamperKind::FrictionOnly, ..d });
        check_jacobian(&fo.expect("valid"), [0.1, 0.03], -0.2);
        // u - u_p chosen so that |f_d| < f_s (inside the tan's principal branch).
        check_jacobian(&AssemblyOde::new(&frame, &d).expect("valid"), [0.1, 0.3, 0.0], 0.2);
        check_jacobian(&AssemblySlipRateOde::new(&frame, &d).expect("valid"), [0.1, 0.3, 2.5], 0.2);
        let ep = ElastoPlasticOde::new(&frame, &DamperSpec { kind: DamperKind::ElastoPlastic, ..d });
        let ep = ep.expect("valid");
        check_jacobian(&ep, [0.1, 0.3, 0.05], 0.2); // elastic phase
        check_jacobian(&ep, [0.2, 0.3, -0.1], 0.2); // plastic phase
    }

    /// The damper power's rate against a central difference of the damper power along the
    /// flow, y ± ε F(y, f) (the force frozen: the damper power does not depend on it).
    fn check_damper_rate<const N: usize, M: OdeModel<N>>(m: &M, y: [f64; N], f: f64) {
        let dy = m.rhs(&y, f);
        let eps = 1e-7;
        let shifted = |sign: f64| {
            let mut z = y;
            for i in 0..N {
                z[i] += sign * eps * dy[i];
            }
            m.powers(&z, f).damper
        };
        let fd = (shifted(1.0) - shifted(-1.0)) / (2.0 * eps);
        let rate = m.powers(&y, f).damper_rate;
        assert!(
            (fd - rate).abs() <= 1e-5 * (1e-3 + fd.abs()),
            "{:?}: rate {rate} vs difference {fd}",
            m.kind()
        );
    }

    #[test]
    fn damper_power_rates_match_finite_differences() {
        let (frame, d) = setup();
        let fo = FrictionOnlyOde::new(&frame, &DamperSpec { kind: DamperKind::FrictionOnly, ..d });
        check_damper_rate(&fo.expect("valid"), [0.1, 0.03], -0.2);
        check_damper_rate(&AssemblyOde::new(&frame, &d).expect("valid"), [0.1, 0.3, 0.0], 0.2);
        for s in [0.3, 2.5, -7.0] {
            check_damper_rate(&AssemblySlipRateOde::new(&frame, &d).expect("valid"), [0.1, 0.3, s], 0.2);
        }
        let ep = ElastoPlasticOde::new(&frame, &DamperSpec { kind: DamperKind::ElastoPlastic, ..d });
        check_damper_rate(&ep.expect("valid"), [0.2, 0.3, -0.1], 0.2); // plastic phase
        assert_eq!(ElasticOde::new(&frame).powers(&[0.1, 0.2], 0.3).damper_rate, 0.0);
    }

    #[test]
    fn the_two_assembly_forms_describe_the_same_state() {
        // Same (u, v, u_p) ⇒ same damper force and slip rate (s = α u̇_p).
        let (frame, d) = setup();
        let a = AssemblyOde::new(&frame, &d).expect("valid");
        let b = AssemblySlipRateOde::new(&frame, &d).expect("valid");
        let (u, v, up) = (0.05, 0.4, 0.0); // |f_d| = 0.39 N < f_s
        let fd = d.brace_stiffness(&frame) * (u - up);
        let ya = [u, v, up];
        let s = d.alpha_s_per_m * a.rhs(&ya, 0.0)[2];
        let yb = [u, v, s];
        let (oa, ob) = (a.observe(0.0, &ya), b.observe(0.0, &yb));
        assert!((oa.damper_force - fd).abs() < 1e-12);
        assert!((ob.damper_force - fd).abs() < 1e-12 * fd.abs().max(1.0));
        assert!((ob.slip - up).abs() < 1e-12);
        assert!((a.rhs(&ya, 0.3)[1] - b.rhs(&yb, 0.3)[1]).abs() < 1e-12);
        let (pa, pb) = (a.powers(&ya, 0.3), b.powers(&yb, 0.3));
        assert!((pa.damper - pb.damper).abs() < 1e-12 && pa.damper > 0.0);
        let rate_scale = pa.damper_rate.abs().max(1.0);
        assert!((pa.damper_rate - pb.damper_rate).abs() < 1e-10 * rate_scale, "{pa:?} vs {pb:?}");
        assert!((a.stored(&ya).1 - b.stored(&yb).1).abs() < 1e-12);
    }

    /// `at_step_end` against its three parts evaluated separately (models that override it
    /// evaluate the damper law once).
    fn check_step_end<const N: usize, M: OdeModel<N>>(m: &M, y: [f64; N], f: f64) {
        let (rhs, pw, ob) = m.at_step_end(1.5, &y, f);
        assert_eq!(rhs, m.rhs(&y, f), "{:?}", m.kind());
        assert_eq!(pw, m.powers(&y, f), "{:?}", m.kind());
        assert_eq!(ob, m.observe(1.5, &y), "{:?}", m.kind());
    }

    #[test]
    fn the_step_end_evaluation_equals_its_parts() {
        let (frame, d) = setup();
        check_step_end(&ElasticOde::new(&frame), [0.1, -0.3], 0.4);
        let fo = FrictionOnlyOde::new(&frame, &DamperSpec { kind: DamperKind::FrictionOnly, ..d });
        check_step_end(&fo.expect("valid"), [0.1, 0.03], -0.2);
        check_step_end(&AssemblyOde::new(&frame, &d).expect("valid"), [0.1, 0.3, 0.0], 0.2);
        check_step_end(&AssemblySlipRateOde::new(&frame, &d).expect("valid"), [0.1, 0.3, 2.5], 0.2);
        let ep = ElastoPlasticOde::new(&frame, &DamperSpec { kind: DamperKind::ElastoPlastic, ..d });
        check_step_end(&ep.expect("valid"), [0.2, 0.3, -0.1], 0.2);
    }
}
