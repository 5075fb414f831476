//! The three-state forms with the staging spring k_b in series with the slider, (u, u̇, u_p) or
//! (u, u̇, s): the damper assembly literally (the paper's Eq. 6), the same in its slip rate, and
//! elasto-plastic (Eq. 8).

use super::{FrameConsts, OdeModel, Powers, observation};
use crate::{DamperKind, DamperSpec, Frame, ModelError, Observation};
use std::f64::consts::{FRAC_2_PI, FRAC_PI_2};

/// Constants of the two staged forms.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Staging {
    kb: f64,
    f_s: f64,
    alpha: f64,
    inv_alpha: f64,
}

impl Staging {
    fn new(frame: &Frame, damper: &DamperSpec) -> Result<Self, ModelError> {
        damper.validate()?;
        let alpha = damper.alpha_s_per_m;
        Ok(Self {
            kb: damper.brace_stiffness(frame),
            f_s: damper.slip_force_n,
            alpha,
            inv_alpha: 1.0 / alpha,
        })
    }
    #[inline]
    fn strain(&self, fr: &FrameConsts, u: f64, fd: f64) -> f64 {
        0.5 * fr.k * u * u + 0.5 * fd * fd / self.kb
    }
    /// Spring force k_b (u − u_p) of a state (u, u̇, u_p).
    #[inline]
    fn spring(&self, y: &[f64; 3]) -> f64 {
        self.kb * (y[0] - y[2])
    }
    /// Observation of a state (u, u̇, u_p).
    fn observe_up(&self, t: f64, y: &[f64; 3], slip_vel: f64) -> Observation {
        observation(t, (y[0], y[1]), self.spring(y), (y[2], slip_vel))
    }
    /// (kinetic, strain) of a state (u, u̇, u_p).
    fn stored_up(&self, fr: &FrameConsts, y: &[f64; 3]) -> (f64, f64) {
        (fr.kinetic(y[1]), self.strain(fr, y[0], self.spring(y)))
    }
}

/// The paper's Eq. 6, literally: state (u, u̇, u_p) with
/// `u̇_p = tan(π k_b (u − u_p) / (2 f_s)) / α`.
///
/// The slip rate has a pole at |k_b (u − u_p)| = f_s; an explicit stage that overshoots it
/// lands on another branch of tan. That is the paper's step-size finding, kept on purpose:
/// use [`AssemblySlipRateOde`] (same solution, no pole) for anything else.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AssemblyOde {
    fr: FrameConsts,
    st: Staging,
}

impl AssemblyOde {
    /// `frame` with the staged regularised damper `damper`.
    pub fn new(frame: &Frame, damper: &DamperSpec) -> Result<Self, ModelError> {
        Ok(Self { fr: FrameConsts::new(frame), st: Staging::new(frame, damper)? })
    }
    #[inline]
    fn slip_rate(&self, fd: f64) -> f64 {
        (FRAC_PI_2 * fd / self.st.f_s).tan() / self.st.alpha
    }
}

impl OdeModel<3> for AssemblyOde {
    fn kind(&self) -> DamperKind {
        DamperKind::DamperAssembly
    }
    #[inline]
    fn rhs(&self, y: &[f64; 3], f: f64) -> [f64; 3] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let (u, v, up) = (y[0], y[1], y[2]);
        let fd = self.st.kb * (u - up);
        [v, (f - c * v - k * u - fd) * inv_m, self.slip_rate(fd)]
    }
    fn jacobian(&self, y: &[f64; 3], _f: f64) -> [[f64; 3]; 3] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let Staging { kb, f_s, alpha, .. } = self.st;
        let th = FRAC_PI_2 * kb * (y[0] - y[2]) / f_s;
        let sec2 = 1.0 + th.tan() * th.tan();
        let dvp_du = sec2 * FRAC_PI_2 * kb / (f_s * alpha);
        [[0.0, 1.0, 0.0], [-(k + kb) * inv_m, -c * inv_m, kb * inv_m], [dvp_du, 0.0, -dvp_du]]
    }
    fn force_sensitivity(&self, _y: &[f64; 3]) -> [f64; 3] {
        [0.0, self.fr.inv_m, 0.0]
    }
    fn observe(&self, t: f64, y: &[f64; 3]) -> Observation {
        self.st.observe_up(t, y, self.slip_rate(self.st.spring(y)))
    }
    #[inline]
    fn powers(&self, y: &[f64; 3], f: f64) -> Powers {
        // d(f_d u̇_p)/dt = ḟ_d u̇_p + f_d ü_p, ḟ_d = k_b (u̇ − u̇_p), ü_p = (1 + (α u̇_p)²) π ḟ_d / (2 f_s α)
        let Staging { kb, f_s, alpha, .. } = self.st;
        let fd = kb * (y[0] - y[2]);
        let vp = self.slip_rate(fd);
        let fd_dot = kb * (y[1] - vp);
        let ap = (1.0 + alpha * vp * alpha * vp) * FRAC_PI_2 * fd_dot / (f_s * alpha);
        self.fr.frame_powers(y[1], f, (fd * vp, fd_dot * vp + fd * ap))
    }
    fn stored(&self, y: &[f64; 3]) -> (f64, f64) {
        self.st.stored_up(&self.fr, y)
    }
    fn viscous_damping(&self) -> f64 {
        self.fr.c
    }
    fn abs_floor(&self, i: usize) -> f64 {
        self.fr.floor(self.st.f_s, if i == 2 { 0 } else { i })
    }
}

/// The damper assembly written in the dimensionless slip rate `s = α u̇_p`: the slider force is
/// `f_d = (2 f_s/π) atan(s)`, bounded for every s, and compatibility `ḟ_d = k_b (u̇ − u̇_p)`
/// gives `ṡ = (π k_b / 2 f_s)(1 + s²)(u̇ − s/α)`. No pole, same solution as [`AssemblyOde`];
/// the stiffness `(π k_b / 2 α f_s)(1 + s²)` remains, so use an implicit integrator.
/// The slip displacement is recovered as `u_p = u − f_d/k_b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AssemblySlipRateOde {
    fr: FrameConsts,
    st: Staging,
    /// π k_b / (2 f_s)
    gain: f64,
}

impl AssemblySlipRateOde {
    /// `frame` with the staged regularised damper `damper`.
    pub fn new(frame: &Frame, damper: &DamperSpec) -> Result<Self, ModelError> {
        let st = Staging::new(frame, damper)?;
        Ok(Self { fr: FrameConsts::new(frame), st, gain: FRAC_PI_2 * st.kb / st.f_s })
    }
    #[inline]
    fn force(&self, s: f64) -> f64 {
        self.st.f_s * FRAC_2_PI * libm::atan(s)
    }
    /// `F(y, f)` given the slider force `fd` of `y`.
    #[inline(always)]
    fn rhs_with(&self, y: &[f64; 3], f: f64, fd: f64) -> [f64; 3] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let (u, v, s) = (y[0], y[1], y[2]);
        [v, (f - c * v - k * u - fd) * inv_m, self.gain * (1.0 + s * s) * (v - s * self.st.inv_alpha)]
    }
    /// The observation of `y` given its slider force `fd`.
    #[inline(always)]
    fn observe_with(&self, t: f64, y: &[f64; 3], fd: f64) -> Observation {
        observation(t, (y[0], y[1]), fd, (y[0] - fd / self.st.kb, y[2] * self.st.inv_alpha))
    }
    /// (f_d s/α, d/dt) given f_d = (2 f_s/π) atan s and ṡ: (f_d'(s) s + f_d) ṡ/α.
    #[inline]
    fn damper_power(&self, s: f64, fd: f64, s_dot: f64) -> (f64, f64) {
        let dfd_ds = self.st.f_s * FRAC_2_PI / (1.0 + s * s);
        (fd * s * self.st.inv_alpha, (dfd_ds * s + fd) * s_dot * self.st.inv_alpha)
    }
}

impl OdeModel<3> for AssemblySlipRateOde {
    fn kind(&self) -> DamperKind {
        DamperKind::DamperAssembly
    }
    #[inline]
    fn rhs(&self, y: &[f64; 3], f: f64) -> [f64; 3] {
        self.rhs_with(y, f, self.force(y[2]))
    }
    fn jacobian(&self, y: &[f64; 3], _f: f64) -> [[f64; 3]; 3] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let (v, s) = (y[1], y[2]);
        let a = self.st.alpha;
        let q = 1.0 + s * s;
        let dfd_ds = self.st.f_s * FRAC_2_PI / q;
        [
            [0.0, 1.0, 0.0],
            [-k * inv_m, -c * inv_m, -dfd_ds * inv_m],
            [0.0, self.gain * q, self.gain * (2.0 * s * (v - s / a) - q / a)],
        ]
    }
    fn force_sensitivity(&self, _y: &[f64; 3]) -> [f64; 3] {
        [0.0, self.fr.inv_m, 0.0]
    }
    fn observe(&self, t: f64, y: &[f64; 3]) -> Observation {
        self.observe_with(t, y, self.force(y[2]))
    }
    #[inline]
    fn powers(&self, y: &[f64; 3], f: f64) -> Powers {
        self.at_step_end(0.0, y, f).1
    }
    #[inline]
    fn at_step_end(&self, t: f64, y: &[f64; 3], f: f64) -> ([f64; 3], Powers, Observation) {
        let fd = self.force(y[2]);
        let rhs = self.rhs_with(y, f, fd);
        (rhs, self.fr.frame_powers(y[1], f, self.damper_power(y[2], fd, rhs[2])), self.observe_with(t, y, fd))
    }
    fn stored(&self, y: &[f64; 3]) -> (f64, f64) {
        (self.fr.kinetic(y[1]), self.st.strain(&self.fr, y[0], self.force(y[2])))
    }
    fn viscous_damping(&self) -> f64 {
        self.fr.c
    }
    fn abs_floor(&self, i: usize) -> f64 {
        if i == 2 { 1e-6 } else { self.fr.floor(self.st.f_s, i) }
    }
}

/// The paper's Eq. 8: state (u, u̇, u_p) with `u̇_p = u̇` in the plastic phase
/// (|k_b (u − u_p)| ≥ f_s and loading further) and 0 otherwise. The right-hand side is
/// discontinuous, so Runge–Kutta methods lose their order on it; the exact event-driven
/// integrator is the accurate way to solve this model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElastoPlasticOde {
    fr: FrameConsts,
    st: Staging,
}

impl ElastoPlasticOde {
    /// `frame` with the elasto-plastic damper `damper`.
    pub fn new(frame: &Frame, damper: &DamperSpec) -> Result<Self, ModelError> {
        Ok(Self { fr: FrameConsts::new(frame), st: Staging::new(frame, damper)? })
    }
    #[inline]
    fn plastic(&self, fd: f64, v: f64) -> bool {
        fd.abs() >= self.st.f_s && fd * v > 0.0
    }
}

impl OdeModel<3> for ElastoPlasticOde {
    fn kind(&self) -> DamperKind {
        DamperKind::ElastoPlastic
    }
    #[inline]
    fn rhs(&self, y: &[f64; 3], f: f64) -> [f64; 3] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let (u, v, up) = (y[0], y[1], y[2]);
        let fd = self.st.kb * (u - up);
        let vp = if self.plastic(fd, v) { v } else { 0.0 };
        [v, (f - c * v - k * u - fd) * inv_m, vp]
    }
    fn jacobian(&self, y: &[f64; 3], _f: f64) -> [[f64; 3]; 3] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let kb = self.st.kb;
        let fd = kb * (y[0] - y[2]);
        let p = if self.plastic(fd, y[1]) { 1.0 } else { 0.0 };
        [[0.0, 1.0, 0.0], [-(k + kb) * inv_m, -c * inv_m, kb * inv_m], [0.0, p, 0.0]]
    }
    fn force_sensitivity(&self, _y: &[f64; 3]) -> [f64; 3] {
        [0.0, self.fr.inv_m, 0.0]
    }
    fn observe(&self, t: f64, y: &[f64; 3]) -> Observation {
        let fd = self.st.spring(y);
        self.st.observe_up(t, y, if self.plastic(fd, y[1]) { y[1] } else { 0.0 })
    }
    #[inline]
    fn powers(&self, y: &[f64; 3], f: f64) -> Powers {
        // plastic: f_d = ±f_s held, u̇_p = u̇, so d(f_d u̇)/dt = f_d ü
        let fd = self.st.kb * (y[0] - y[2]);
        let damper = if self.plastic(fd, y[1]) { (fd * y[1], fd * self.rhs(y, f)[1]) } else { (0.0, 0.0) };
        self.fr.frame_powers(y[1], f, damper)
    }
    fn stored(&self, y: &[f64; 3]) -> (f64, f64) {
        self.st.stored_up(&self.fr, y)
    }
    fn viscous_damping(&self) -> f64 {
        self.fr.c
    }
    fn abs_floor(&self, i: usize) -> f64 {
        self.fr.floor(self.st.f_s, if i == 2 { 0 } else { i })
    }
}
