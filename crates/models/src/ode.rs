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
//! The five forms stay in one file (about 500 lines of code, the rest its tests): they share the
//! frame constants, the staging spring and the observation helper, and are meant to be read side
//! by side against the paper's equations.

use crate::{DamperKind, DamperSpec, Frame, ModelError, Observation};
use std::f64::consts::{FRAC_2_PI, FRAC_PI_2};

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
fn observation(
    t: f64,
    (disp, vel): (f64, f64),
    damper_force: f64,
    (slip, slip_vel): (f64, f64),
) -> Observation {
    Observation { t, disp, vel, damper_force, slip, slip_vel, dissipated: 0.0 }
}

/// Frame constants shared by every form, precomputed once.
#[derive(Clone, Copy, Debug, PartialEq)]
struct FrameConsts {
    m: f64,
    inv_m: f64,
    c: f64,
    k: f64,
}

impl FrameConsts {
    fn new(frame: &Frame) -> Self {
        Self { m: frame.mass(), inv_m: 1.0 / frame.mass(), c: frame.damping(), k: frame.stiffness() }
    }
    /// A displacement scale: a millionth of the static deflection under the slip force (or of 1 mm).
    fn disp_floor(&self, f_s: f64) -> f64 {
        1e-6 * if f_s > 0.0 { f_s / self.k } else { 1e-3 }
    }
    fn floor(&self, f_s: f64, i: usize) -> f64 {
        let d = self.disp_floor(f_s);
        if i == 1 { d * (self.k * self.inv_m).sqrt() } else { d }
    }
    #[inline]
    fn kinetic(&self, v: f64) -> f64 {
        0.5 * self.m * v * v
    }
    #[inline]
    fn frame_powers(&self, v: f64, f: f64, (damper, damper_rate): (f64, f64)) -> Powers {
        Powers { input: f * v, viscous: self.c * v * v, damper, damper_rate }
    }
}

/// The bare frame: `m ü + c u̇ + k u = f`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElasticOde {
    fr: FrameConsts,
}

impl ElasticOde {
    /// The bare `frame`.
    pub fn new(frame: &Frame) -> Self {
        Self { fr: FrameConsts::new(frame) }
    }
}

impl OdeModel<2> for ElasticOde {
    fn kind(&self) -> DamperKind {
        DamperKind::Elastic
    }
    #[inline]
    fn rhs(&self, y: &[f64; 2], f: f64) -> [f64; 2] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        [y[1], (f - c * y[1] - k * y[0]) * inv_m]
    }
    fn jacobian(&self, _y: &[f64; 2], _f: f64) -> [[f64; 2]; 2] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        [[0.0, 1.0], [-k * inv_m, -c * inv_m]]
    }
    fn force_sensitivity(&self, _y: &[f64; 2]) -> [f64; 2] {
        [0.0, self.fr.inv_m]
    }
    fn observe(&self, t: f64, y: &[f64; 2]) -> Observation {
        observation(t, (y[0], y[1]), 0.0, (0.0, 0.0))
    }
    #[inline]
    fn powers(&self, y: &[f64; 2], f: f64) -> Powers {
        self.fr.frame_powers(y[1], f, (0.0, 0.0))
    }
    fn stored(&self, y: &[f64; 2]) -> (f64, f64) {
        (self.fr.kinetic(y[1]), 0.5 * self.fr.k * y[0] * y[0])
    }
    fn viscous_damping(&self) -> f64 {
        self.fr.c
    }
    fn abs_floor(&self, i: usize) -> f64 {
        self.fr.floor(0.0, i)
    }
}

/// Eq. 1–3: `m ü + c u̇ + k u + f_s (2/π) atan(α u̇) = f`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionOnlyOde {
    fr: FrameConsts,
    f_s: f64,
    alpha: f64,
}

impl FrictionOnlyOde {
    /// `frame` with a rigidly attached regularised slider.
    pub fn new(frame: &Frame, damper: &DamperSpec) -> Result<Self, ModelError> {
        damper.validate()?;
        Ok(Self { fr: FrameConsts::new(frame), f_s: damper.slip_force_n, alpha: damper.alpha_s_per_m })
    }
    #[inline]
    fn friction(&self, v: f64) -> f64 {
        self.f_s * FRAC_2_PI * libm::atan(self.alpha * v)
    }
    /// (f_d v, d/dt) given f_d and the acceleration: d(f_d v)/dt = (f_d'(v) v + f_d) a.
    #[inline]
    fn damper_power(&self, v: f64, fd: f64, a: f64) -> (f64, f64) {
        let av = self.alpha * v;
        let dfd_dv = self.f_s * FRAC_2_PI * self.alpha / (1.0 + av * av);
        (fd * v, (dfd_dv * v + fd) * a)
    }
}

impl OdeModel<2> for FrictionOnlyOde {
    fn kind(&self) -> DamperKind {
        DamperKind::FrictionOnly
    }
    #[inline]
    fn rhs(&self, y: &[f64; 2], f: f64) -> [f64; 2] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let (u, v) = (y[0], y[1]);
        [v, (f - c * v - k * u - self.friction(v)) * inv_m]
    }
    fn jacobian(&self, y: &[f64; 2], _f: f64) -> [[f64; 2]; 2] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let av = self.alpha * y[1];
        let dfd = self.f_s * FRAC_2_PI * self.alpha / (1.0 + av * av);
        [[0.0, 1.0], [-k * inv_m, -(c + dfd) * inv_m]]
    }
    fn force_sensitivity(&self, _y: &[f64; 2]) -> [f64; 2] {
        [0.0, self.fr.inv_m]
    }
    fn observe(&self, t: f64, y: &[f64; 2]) -> Observation {
        observation(t, (y[0], y[1]), self.friction(y[1]), (y[0], y[1]))
    }
    #[inline]
    fn powers(&self, y: &[f64; 2], f: f64) -> Powers {
        self.at_step_end(0.0, y, f).1
    }
    #[inline]
    fn at_step_end(&self, t: f64, y: &[f64; 2], f: f64) -> ([f64; 2], Powers, Observation) {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let (u, v) = (y[0], y[1]);
        let fd = self.friction(v);
        let obs = observation(t, (u, v), fd, (u, v));
        let a = (f - c * v - k * u - fd) * inv_m;
        ([v, a], self.fr.frame_powers(v, f, self.damper_power(v, fd, a)), obs)
    }
    fn stored(&self, y: &[f64; 2]) -> (f64, f64) {
        (self.fr.kinetic(y[1]), 0.5 * self.fr.k * y[0] * y[0])
    }
    fn viscous_damping(&self) -> f64 {
        self.fr.c
    }
    fn abs_floor(&self, i: usize) -> f64 {
        self.fr.floor(self.f_s, i)
    }
}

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

#[cfg(test)]
mod tests {
    use super::*;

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
