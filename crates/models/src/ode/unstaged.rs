//! The two-state forms, (u, u̇): the bare frame and the regularised Coulomb slider acting on the
//! frame's own velocity (the paper's Eq. 1–3).

use super::{FrameConsts, OdeModel, Powers, observation};
use crate::{DamperKind, DamperSpec, Frame, ModelError, Observation};
use std::f64::consts::FRAC_2_PI;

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
