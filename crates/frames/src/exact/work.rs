//! The input and viscous work of one step of the exact integrator, in closed form: along a phase
//! u̇ is the particular solution's velocity (constant for a ramp, a sinusoid for a sine) plus
//! Σ_k V_v,k z_k e^{λ_k τ}, so p·u̇ and u̇ᵀCu̇ are sums of τʲ e^{wτ} terms whose integrals the
//! pattern's step factors hold.

use super::Run;
use super::signals::Phase;
use crate::load::Accel;
use crate::pattern::{Pattern, StepFactors};
use crate::sink::FrameSink;
use faer::c64;

impl<S: FrameSink> Run<S> {
    /// Book the input and viscous work of the piece [t0, t1] (`on_grid`: a whole grid step,
    /// whose factors the pattern caches); z1 holds z(t1).
    pub(super) fn book_work(&mut self, t0: f64, t1: f64, on_grid: bool) {
        let hh = t1 - t0;
        if hh > 0.0 {
            let lambda = self.lambda.unwrap_or(0.0);
            if !on_grid {
                let p = &self.patterns[self.cur];
                self.factors.fill(&p.lam, hh, lambda);
            }
            let p = &self.patterns[self.cur];
            let f = if on_grid { &p.grid } else { &self.factors };
            let (mut wi, mut wv) = step_work(p, &self.ph, f, t0, self.mtot);
            let delta = hh - f.h;
            if delta != 0.0 {
                // the work over the difference, to first order: δ times the powers at t1
                let (pin, pvis) = self.powers_at(t1);
                wi += delta * pin;
                wv += delta * pvis;
            }
            self.input += wi;
            self.viscous += wv;
        }
    }

    /// The input and viscous powers, pᵀu̇ and u̇ᵀCu̇, at t1 (z1 holds z(t1)).
    fn powers_at(&mut self, t1: f64) -> (f64, f64) {
        let n = self.n;
        let m2 = 2 * n;
        let p = &self.patterns[self.cur];
        let (ag, vp_scale) = match self.ph.forcing {
            Accel::Ramp { t0, a0, slope } => (a0 + slope * (t1 - t0), -slope),
            Accel::Sine { amp, lambda } => (amp * (lambda * t1).sin(), 0.0),
        };
        for i in 0..n {
            let mut v = 0.0;
            for k in 0..m2 {
                v += (p.vv[i * m2 + k] * self.z1[k]).re;
            }
            let vp = match self.ph.forcing {
                Accel::Ramp { .. } => vp_scale * p.g1[i],
                Accel::Sine { amp, lambda } => p.sine.as_ref().map_or(0.0, |s| {
                    (-amp * s.ug[i] * c64::new(0.0, lambda) * c64::new(0.0, lambda * t1).exp()).im
                }),
            };
            self.x_v[i] = v + vp;
        }
        let mut pin = 0.0;
        let mut pvis = 0.0;
        for i in 0..n {
            pin -= self.mass[i] * ag * self.x_v[i];
            let cv: f64 = (0..n).map(|j| self.c[(i, j)] * self.x_v[j]).sum();
            pvis += self.x_v[i] * cv;
        }
        (pin, pvis)
    }
}

/// The input and viscous work of the step of `f.h` from `t0` along the phase (z at t0).
fn step_work(p: &Pattern, ph: &Phase, f: &StepFactors, t0: f64, mtot: f64) -> (f64, f64) {
    let m2 = p.m2();
    let z = &ph.z;
    let h = f.h;
    // the free motion's viscous work, Σ_kl G_kl z_k z_l ∫ e^{(λ_k + λ_l)τ}
    // G and the integrals are symmetric in (k, l): the diagonal once, the rest twice
    let mut ff = c64::new(0.0, 0.0);
    for k in 0..m2 {
        let base = k * m2;
        let mut row = c64::new(0.0, 0.0);
        for l in k + 1..m2 {
            row += p.gmat[base + l] * z[l] * f.e0kl[base + l];
        }
        ff += z[k] * (row * 2.0 + p.gmat[base + k] * z[k] * f.e0kl[base + k]);
    }
    let _ = mtot;
    match ph.forcing {
        Accel::Ramp { t0: ts, a0, slope } => {
            let ag0 = a0 + slope * (t0 - ts);
            let mut free_in = c64::new(0.0, 0.0);
            let mut cross = c64::new(0.0, 0.0);
            for k in 0..m2 {
                free_in += p.rv[k] * z[k] * (f.e0[k] * ag0 + f.e1[k] * slope);
                cross += p.cg1[k] * z[k] * f.e0[k];
            }
            let input = slope * p.mg1 * (ag0 * h + 0.5 * slope * h * h) - free_in.re;
            let viscous = h * slope * slope * p.g1cg1 - 2.0 * slope * cross.re + ff.re;
            (input, viscous)
        }
        Accel::Sine { amp, lambda } => {
            let Some(s) = &p.sine else { return (0.0, ff.re) };
            let e = c64::new(0.0, lambda * t0).exp();
            let i2 = c64::new(0.0, 2.0);
            let pi = -amp * e / i2;
            let a2l = amp * amp * lambda;
            let pq = a2l * e * e * s.mu / c64::new(0.0, 4.0);
            let pqb = a2l * s.mu.conj() / c64::new(0.0, 4.0);
            let mut free_in = c64::new(0.0, 0.0);
            let mut cross = c64::new(0.0, 0.0);
            let (qe, qeb) = (-amp * lambda * e / 2.0, -amp * lambda * e.conj() / 2.0);
            for k in 0..m2 {
                free_in += p.rv[k] * z[k] * (pi * f.e0p[k] + pi.conj() * f.e0m[k]);
                cross += z[k] * (qe * s.cu[k] * f.e0p[k] + qeb * s.cub[k] * f.e0m[k]);
            }
            let input = 2.0 * (pq * f.e02).re + 2.0 * pqb.re * h + free_in.re;
            let q2 = amp * amp * lambda * lambda / 4.0;
            let viscous =
                2.0 * (q2 * e * e * s.ucu * f.e02).re + 2.0 * q2 * s.ucub * h + 2.0 * cross.re + ff.re;
            (input, viscous)
        }
    }
}
