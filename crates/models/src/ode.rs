//! Smooth (or, for elasto_plastic, piecewise-smooth) first-order forms of the models, for the
//! Runge–Kutta and Rosenbrock integrators.
//!
//! Every state vector carries, after the mechanical states, the running energy integrals
//! `E_in = ∫ f u̇ dt`, `E_visc = ∫ c u̇² dt` and (for damped models) `E_damp`, so that the
//! integrators integrate the energy account at their own order and the residual of
//! [`EnergyAccount`] measures their error rather than a separate quadrature's.
//!
//! | model | state |
//! |---|---|
//! | [`ElasticOde`] | u, u̇, E_in, E_visc |
//! | [`FrictionOnlyOde`] | u, u̇, E_in, E_visc, E_damp |
//! | [`AssemblyOde`] (the paper's Eq. 6) | u, u̇, u_p, E_in, E_visc, E_damp |
//! | [`AssemblySlipRateOde`] | u, u̇, s = α u̇_p, E_in, E_visc, E_damp |
//! | [`ElastoPlasticOde`] (the paper's Eq. 8) | u, u̇, u_p, E_in, E_visc, E_damp |

use crate::{DamperKind, DamperSpec, EnergyAccount, Frame, ModelError, Observation};
use std::f64::consts::{FRAC_2_PI, FRAC_PI_2};

/// A first-order system `y' = F(y, f)` driven by the external force `f(t)` (N).
///
/// `N` is the full state length (mechanical states first, then energy integrals). The trait is
/// implemented by small `Copy` structs and used generically, so integrators monomorphise over it.
pub trait OdeModel<const N: usize>: Sync {
    /// Leading components that carry the dynamics (the rest are energy quadratures): error
    /// control looks at these only.
    const DYNAMIC: usize;
    /// The law, for reports.
    fn kind(&self) -> DamperKind;
    /// The state at rest, damper unslipped.
    fn at_rest(&self) -> [f64; N];
    /// `F(y, f)`.
    fn rhs(&self, y: &[f64; N], f: f64) -> [f64; N];
    /// `∂F/∂y`, analytic.
    fn jacobian(&self, y: &[f64; N], f: f64) -> [[f64; N]; N];
    /// `∂F/∂f` (so that `∂F/∂t = ∂F/∂f · f'(t)`).
    fn force_sensitivity(&self, y: &[f64; N]) -> [f64; N];
    /// Displacement, velocity, damper force and slip at `t`.
    fn observe(&self, t: f64, y: &[f64; N]) -> Observation;
    /// The energy account of state `y`.
    fn energy(&self, y: &[f64; N]) -> EnergyAccount;
    /// Absolute floor of the error scale of component `i` (in its units), so that components
    /// that start at zero do not demand a relative accuracy of nothing.
    fn abs_floor(&self, i: usize) -> f64;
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
    /// A displacement scale: the static deflection under the slip force (or 1 mm).
    fn disp_floor(&self, f_s: f64) -> f64 {
        1e-6 * if f_s > 0.0 { f_s / self.k } else { 1e-3 }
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

impl OdeModel<4> for ElasticOde {
    const DYNAMIC: usize = 2;
    fn kind(&self) -> DamperKind {
        DamperKind::Elastic
    }
    fn at_rest(&self) -> [f64; 4] {
        [0.0; 4]
    }
    #[inline]
    fn rhs(&self, y: &[f64; 4], f: f64) -> [f64; 4] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let (u, v) = (y[0], y[1]);
        [v, (f - c * v - k * u) * inv_m, f * v, c * v * v]
    }
    fn jacobian(&self, y: &[f64; 4], f: f64) -> [[f64; 4]; 4] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let v = y[1];
        [
            [0.0, 1.0, 0.0, 0.0],
            [-k * inv_m, -c * inv_m, 0.0, 0.0],
            [0.0, f, 0.0, 0.0],
            [0.0, 2.0 * c * v, 0.0, 0.0],
        ]
    }
    fn force_sensitivity(&self, y: &[f64; 4]) -> [f64; 4] {
        [0.0, self.fr.inv_m, y[1], 0.0]
    }
    fn observe(&self, t: f64, y: &[f64; 4]) -> Observation {
        Observation { t, disp: y[0], vel: y[1], damper_force: 0.0, slip: 0.0, dissipated: 0.0 }
    }
    fn energy(&self, y: &[f64; 4]) -> EnergyAccount {
        EnergyAccount {
            input: y[2],
            kinetic: 0.5 * self.fr.m * y[1] * y[1],
            strain: 0.5 * self.fr.k * y[0] * y[0],
            viscous: y[3],
            damper: 0.0,
        }
    }
    fn abs_floor(&self, i: usize) -> f64 {
        match i {
            0 => self.fr.disp_floor(0.0),
            1 => self.fr.disp_floor(0.0) * (self.fr.k * self.fr.inv_m).sqrt(),
            _ => 1e-12,
        }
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
        self.f_s * FRAC_2_PI * (self.alpha * v).atan()
    }
}

impl OdeModel<5> for FrictionOnlyOde {
    const DYNAMIC: usize = 2;
    fn kind(&self) -> DamperKind {
        DamperKind::FrictionOnly
    }
    fn at_rest(&self) -> [f64; 5] {
        [0.0; 5]
    }
    #[inline]
    fn rhs(&self, y: &[f64; 5], f: f64) -> [f64; 5] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let (u, v) = (y[0], y[1]);
        let fd = self.friction(v);
        [v, (f - c * v - k * u - fd) * inv_m, f * v, c * v * v, fd * v]
    }
    fn jacobian(&self, y: &[f64; 5], f: f64) -> [[f64; 5]; 5] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let v = y[1];
        let av = self.alpha * v;
        let dfd = self.f_s * FRAC_2_PI * self.alpha / (1.0 + av * av);
        let fd = self.friction(v);
        [
            [0.0, 1.0, 0.0, 0.0, 0.0],
            [-k * inv_m, -(c + dfd) * inv_m, 0.0, 0.0, 0.0],
            [0.0, f, 0.0, 0.0, 0.0],
            [0.0, 2.0 * c * v, 0.0, 0.0, 0.0],
            [0.0, fd + dfd * v, 0.0, 0.0, 0.0],
        ]
    }
    fn force_sensitivity(&self, y: &[f64; 5]) -> [f64; 5] {
        [0.0, self.fr.inv_m, y[1], 0.0, 0.0]
    }
    fn observe(&self, t: f64, y: &[f64; 5]) -> Observation {
        Observation {
            t,
            disp: y[0],
            vel: y[1],
            damper_force: self.friction(y[1]),
            slip: y[0],
            dissipated: y[4],
        }
    }
    fn energy(&self, y: &[f64; 5]) -> EnergyAccount {
        EnergyAccount {
            input: y[2],
            kinetic: 0.5 * self.fr.m * y[1] * y[1],
            strain: 0.5 * self.fr.k * y[0] * y[0],
            viscous: y[3],
            damper: y[4],
        }
    }
    fn abs_floor(&self, i: usize) -> f64 {
        let d = self.fr.disp_floor(self.f_s);
        match i {
            0 => d,
            1 => d * (self.fr.k * self.fr.inv_m).sqrt(),
            _ => 1e-12,
        }
    }
}

/// Constants of the two staged forms.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Staging {
    kb: f64,
    f_s: f64,
    alpha: f64,
}

impl Staging {
    fn new(frame: &Frame, damper: &DamperSpec) -> Result<Self, ModelError> {
        damper.validate()?;
        Ok(Self { kb: damper.brace_stiffness(frame), f_s: damper.slip_force_n, alpha: damper.alpha_s_per_m })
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
}

impl OdeModel<6> for AssemblyOde {
    const DYNAMIC: usize = 3;
    fn kind(&self) -> DamperKind {
        DamperKind::DamperAssembly
    }
    fn at_rest(&self) -> [f64; 6] {
        [0.0; 6]
    }
    #[inline]
    fn rhs(&self, y: &[f64; 6], f: f64) -> [f64; 6] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let Staging { kb, f_s, alpha } = self.st;
        let (u, v, up) = (y[0], y[1], y[2]);
        let fd = kb * (u - up);
        let vp = (FRAC_PI_2 * fd / f_s).tan() / alpha;
        [v, (f - c * v - k * u - fd) * inv_m, vp, f * v, c * v * v, fd * vp]
    }
    fn jacobian(&self, y: &[f64; 6], f: f64) -> [[f64; 6]; 6] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let Staging { kb, f_s, alpha } = self.st;
        let (u, v, up) = (y[0], y[1], y[2]);
        let fd = kb * (u - up);
        let th = FRAC_PI_2 * fd / f_s;
        let vp = th.tan() / alpha;
        let sec2 = 1.0 + th.tan() * th.tan();
        let dvp_du = sec2 * FRAC_PI_2 * kb / (f_s * alpha);
        // E_damp' = fd vp: d/du = kb vp + fd dvp/du, d/dup = −(same).
        let de = kb * vp + fd * dvp_du;
        [
            [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            [-(k + kb) * inv_m, -c * inv_m, kb * inv_m, 0.0, 0.0, 0.0],
            [dvp_du, 0.0, -dvp_du, 0.0, 0.0, 0.0],
            [0.0, f, 0.0, 0.0, 0.0, 0.0],
            [0.0, 2.0 * c * v, 0.0, 0.0, 0.0, 0.0],
            [de, 0.0, -de, 0.0, 0.0, 0.0],
        ]
    }
    fn force_sensitivity(&self, y: &[f64; 6]) -> [f64; 6] {
        [0.0, self.fr.inv_m, 0.0, y[1], 0.0, 0.0]
    }
    fn observe(&self, t: f64, y: &[f64; 6]) -> Observation {
        Observation {
            t,
            disp: y[0],
            vel: y[1],
            damper_force: self.st.kb * (y[0] - y[2]),
            slip: y[2],
            dissipated: y[5],
        }
    }
    fn energy(&self, y: &[f64; 6]) -> EnergyAccount {
        let e = y[0] - y[2];
        EnergyAccount {
            input: y[3],
            kinetic: 0.5 * self.fr.m * y[1] * y[1],
            strain: 0.5 * self.fr.k * y[0] * y[0] + 0.5 * self.st.kb * e * e,
            viscous: y[4],
            damper: y[5],
        }
    }
    fn abs_floor(&self, i: usize) -> f64 {
        let d = self.fr.disp_floor(self.st.f_s);
        match i {
            0 | 2 => d,
            1 => d * (self.fr.k * self.fr.inv_m).sqrt(),
            _ => 1e-12,
        }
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
        self.st.f_s * FRAC_2_PI * s.atan()
    }
}

impl OdeModel<6> for AssemblySlipRateOde {
    const DYNAMIC: usize = 3;
    fn kind(&self) -> DamperKind {
        DamperKind::DamperAssembly
    }
    fn at_rest(&self) -> [f64; 6] {
        [0.0; 6]
    }
    #[inline]
    fn rhs(&self, y: &[f64; 6], f: f64) -> [f64; 6] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let (u, v, s) = (y[0], y[1], y[2]);
        let fd = self.force(s);
        let vp = s / self.st.alpha;
        [v, (f - c * v - k * u - fd) * inv_m, self.gain * (1.0 + s * s) * (v - vp), f * v, c * v * v, fd * vp]
    }
    fn jacobian(&self, y: &[f64; 6], f: f64) -> [[f64; 6]; 6] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let (v, s) = (y[1], y[2]);
        let a = self.st.alpha;
        let q = 1.0 + s * s;
        let dfd_ds = self.st.f_s * FRAC_2_PI / q;
        let fd = self.force(s);
        [
            [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            [-k * inv_m, -c * inv_m, -dfd_ds * inv_m, 0.0, 0.0, 0.0],
            [0.0, self.gain * q, self.gain * (2.0 * s * (v - s / a) - q / a), 0.0, 0.0, 0.0],
            [0.0, f, 0.0, 0.0, 0.0, 0.0],
            [0.0, 2.0 * c * v, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, (dfd_ds * s + fd) / a, 0.0, 0.0, 0.0],
        ]
    }
    fn force_sensitivity(&self, y: &[f64; 6]) -> [f64; 6] {
        [0.0, self.fr.inv_m, 0.0, y[1], 0.0, 0.0]
    }
    fn observe(&self, t: f64, y: &[f64; 6]) -> Observation {
        let fd = self.force(y[2]);
        Observation {
            t,
            disp: y[0],
            vel: y[1],
            damper_force: fd,
            slip: y[0] - fd / self.st.kb,
            dissipated: y[5],
        }
    }
    fn energy(&self, y: &[f64; 6]) -> EnergyAccount {
        let fd = self.force(y[2]);
        EnergyAccount {
            input: y[3],
            kinetic: 0.5 * self.fr.m * y[1] * y[1],
            strain: 0.5 * self.fr.k * y[0] * y[0] + 0.5 * fd * fd / self.st.kb,
            viscous: y[4],
            damper: y[5],
        }
    }
    fn abs_floor(&self, i: usize) -> f64 {
        let d = self.fr.disp_floor(self.st.f_s);
        match i {
            0 => d,
            1 => d * (self.fr.k * self.fr.inv_m).sqrt(),
            2 => 1e-6,
            _ => 1e-12,
        }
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

impl OdeModel<6> for ElastoPlasticOde {
    const DYNAMIC: usize = 3;
    fn kind(&self) -> DamperKind {
        DamperKind::ElastoPlastic
    }
    fn at_rest(&self) -> [f64; 6] {
        [0.0; 6]
    }
    #[inline]
    fn rhs(&self, y: &[f64; 6], f: f64) -> [f64; 6] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let (u, v, up) = (y[0], y[1], y[2]);
        let fd = self.st.kb * (u - up);
        let vp = if self.plastic(fd, v) { v } else { 0.0 };
        [v, (f - c * v - k * u - fd) * inv_m, vp, f * v, c * v * v, fd * vp]
    }
    fn jacobian(&self, y: &[f64; 6], f: f64) -> [[f64; 6]; 6] {
        let FrameConsts { inv_m, c, k, .. } = self.fr;
        let kb = self.st.kb;
        let (u, v, up) = (y[0], y[1], y[2]);
        let fd = kb * (u - up);
        let p = if self.plastic(fd, v) { 1.0 } else { 0.0 };
        [
            [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            [-(k + kb) * inv_m, -c * inv_m, kb * inv_m, 0.0, 0.0, 0.0],
            [0.0, p, 0.0, 0.0, 0.0, 0.0],
            [0.0, f, 0.0, 0.0, 0.0, 0.0],
            [0.0, 2.0 * c * v, 0.0, 0.0, 0.0, 0.0],
            [p * kb * v, p * fd, -p * kb * v, 0.0, 0.0, 0.0],
        ]
    }
    fn force_sensitivity(&self, y: &[f64; 6]) -> [f64; 6] {
        [0.0, self.fr.inv_m, 0.0, y[1], 0.0, 0.0]
    }
    fn observe(&self, t: f64, y: &[f64; 6]) -> Observation {
        Observation {
            t,
            disp: y[0],
            vel: y[1],
            damper_force: self.st.kb * (y[0] - y[2]),
            slip: y[2],
            dissipated: y[5],
        }
    }
    fn energy(&self, y: &[f64; 6]) -> EnergyAccount {
        let e = y[0] - y[2];
        EnergyAccount {
            input: y[3],
            kinetic: 0.5 * self.fr.m * y[1] * y[1],
            strain: 0.5 * self.fr.k * y[0] * y[0] + 0.5 * self.st.kb * e * e,
            viscous: y[4],
            damper: y[5],
        }
    }
    fn abs_floor(&self, i: usize) -> f64 {
        let d = self.fr.disp_floor(self.st.f_s);
        match i {
            0 | 2 => d,
            1 => d * (self.fr.k * self.fr.inv_m).sqrt(),
            _ => 1e-12,
        }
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
        check_jacobian(&ElasticOde::new(&frame), [0.1, -0.3, 0.0, 0.0], 0.4);
        let fo = FrictionOnlyOde::new(&frame, &DamperSpec { kind: DamperKind::FrictionOnly, ..d });
        check_jacobian(&fo.expect("valid"), [0.1, 0.03, 0.0, 0.0, 0.0], -0.2);
        // u - u_p chosen so that |f_d| < f_s (inside the tan's principal branch).
        check_jacobian(&AssemblyOde::new(&frame, &d).expect("valid"), [0.1, 0.3, 0.0, 0.0, 0.0, 0.0], 0.2);
        check_jacobian(
            &AssemblySlipRateOde::new(&frame, &d).expect("valid"),
            [0.1, 0.3, 2.5, 0.0, 0.0, 0.0],
            0.2,
        );
        let ep = ElastoPlasticOde::new(&frame, &DamperSpec { kind: DamperKind::ElastoPlastic, ..d });
        let ep = ep.expect("valid");
        check_jacobian(&ep, [0.1, 0.3, 0.05, 0.0, 0.0, 0.0], 0.2); // elastic phase
        check_jacobian(&ep, [0.2, 0.3, -0.1, 0.0, 0.0, 0.0], 0.2); // plastic phase
    }

    #[test]
    fn the_two_assembly_forms_describe_the_same_state() {
        // Same (u, v, u_p) ⇒ same damper force and slip rate (s = α u̇_p).
        let (frame, d) = setup();
        let a = AssemblyOde::new(&frame, &d).expect("valid");
        let b = AssemblySlipRateOde::new(&frame, &d).expect("valid");
        let (u, v, up) = (0.05, 0.4, 0.0); // |f_d| = 0.39 N < f_s
        let fd = d.brace_stiffness(&frame) * (u - up);
        let ya = [u, v, up, 0.0, 0.0, 0.0];
        let s = d.alpha_s_per_m * a.rhs(&ya, 0.0)[2];
        let yb = [u, v, s, 0.0, 0.0, 0.0];
        let (oa, ob) = (a.observe(0.0, &ya), b.observe(0.0, &yb));
        assert!((oa.damper_force - fd).abs() < 1e-12);
        assert!((ob.damper_force - fd).abs() < 1e-12 * fd.abs().max(1.0));
        assert!((ob.slip - up).abs() < 1e-12);
        assert!((a.rhs(&ya, 0.3)[1] - b.rhs(&yb, 0.3)[1]).abs() < 1e-12);
    }
}
