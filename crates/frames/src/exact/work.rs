//! The input and viscous work of one step of the exact integrator, in closed form: along a phase
//! u̇ is the particular solution's velocity (constant for a ramp, a sinusoid for a sine) plus
//! Σ_k V_v,k z_k e^{λ_k τ}, so p·u̇ and u̇ᵀCu̇ are sums of τʲ e^{wτ} terms whose integrals the
//! pattern's step factors hold.

use super::signals::Phase;
use crate::load::Accel;
use crate::pattern::{Pattern, StepFactors};
use faer::c64;

/// The input and viscous work of the step of `f.h` from `t0` along the phase (z at t0).
pub(super) fn step_work(p: &Pattern, ph: &Phase, f: &StepFactors, t0: f64, mtot: f64) -> (f64, f64) {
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
