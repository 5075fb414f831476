//! The input and viscous work of one piece of the exact integrator, in closed form: along a
//! phase u̇ is the particular solution's velocity (constant for a ramp, a sinusoid for a sine)
//! plus Σ_k V_v,k z_k e^{λ_k τ}, so p·u̇ and u̇ᵀCu̇ are sums of τʲ e^{wτ} terms. Each integral is a
//! difference of potentials at the piece's ends (the pattern's [`Pattern::viscous`], `rv_l`, …), so a
//! piece of any length (an event cuts most) costs the same as a grid step and needs no factors.
//! The free motion's own viscous work telescopes along a phase: its O(N²) potential is taken at
//! the phase's ends only, the ramps' jumps in between in O(N) each.

use super::Run;
use super::signals::Phase;
use crate::load::Accel;
use crate::pattern::{Pattern, phi1};
use crate::sink::FrameSink;
use faer::c64;

impl<S: FrameSink> Run<S> {
    /// Book the input and viscous work of the piece [t0, t1] (z1 holds z(t1)), but for the free
    /// motion's own viscous work: that is Q(z) at the phase's end less Q(z) at its start and the
    /// ramps' jumps on the way ([`Run::close_free_viscous`]), so Q is evaluated once per phase,
    /// not once per piece.
    pub(super) fn book_work(&mut self, t0: f64, t1: f64) {
        let p = &self.patterns[self.cur];
        if self.q_base.is_none() {
            self.q_base = Some(p.viscous_potential(&self.ph.z));
        }
        let hh = t1 - t0;
        if hh > 0.0 {
            let (wi, wv) = step_work(p, &self.ph, &self.z1, t0, hh);
            self.input += wi;
            self.viscous += wv;
        }
    }

    /// Book the free motion's viscous work since [`Run::q_base`] was set: Q(z) now less it
    /// (before the phase's z or pattern changes other than along the motion).
    pub(super) fn close_free_viscous(&mut self) {
        if let Some(q0) = self.q_base.take() {
            let q = self.patterns[self.cur].viscous_potential(&self.ph.z);
            self.viscous += q - q0;
        }
    }
}

/// The input work and the viscous work but for the free motion's own (which
/// [`Run::close_free_viscous`] books) of the piece of length `h` from `t0` along the phase (z at
/// t0), given z1 = z(t0 + h).
fn step_work(p: &Pattern, ph: &Phase, z1: &[c64], t0: f64, h: f64) -> (f64, f64) {
    let m2 = p.m2();
    let z0 = &ph.z;
    match ph.forcing {
        Accel::Ramp { t0: ts, a0, slope } => {
            let ag0 = a0 + slope * (t0 - ts);
            // Σ rv_k z_k ∫e^{λτ}, Σ rv_k z_k ∫τe^{λτ}, Σ cg1_k z_k ∫e^{λτ}; only their real parts
            // count, so a conjugate pair's second term (the first's conjugate) is the first again
            let (stride, weight) = if p.conj_pairs { (2, 2.0) } else { (1, 1.0) };
            let (mut i0, mut i1, mut cross) = (c64::new(0.0, 0.0), c64::new(0.0, 0.0), c64::new(0.0, 0.0));
            for k in (0..m2).step_by(stride) {
                let dz = z1[k] - z0[k];
                i0 += p.rv_l[k] * dz;
                i1 += p.rv_l[k] * z1[k] * h - p.rv_l2[k] * dz;
                cross += p.cg1_l[k] * dz;
            }
            let free_in = (i0 * ag0 + i1 * slope).re * weight;
            let input = slope * p.mg1 * (ag0 * h + 0.5 * slope * h * h) - free_in;
            let viscous = h * slope * slope * p.g1cg1 - 2.0 * slope * cross.re * weight;
            (input, viscous)
        }
        Accel::Sine { amp, lambda } => {
            let Some(s) = &p.sine else { return (0.0, 0.0) };
            let e = c64::new(0.0, lambda * t0).exp();
            let i2 = c64::new(0.0, 2.0);
            let pi = -amp * e / i2;
            let a2l = amp * amp * lambda;
            let pq = a2l * e * e * s.mu / c64::new(0.0, 4.0);
            let pqb = a2l * s.mu.conj() / c64::new(0.0, 4.0);
            let el = c64::new(0.0, lambda * h).exp();
            // ∫₀ʰ e^{2iλτ} dτ
            let x2 = c64::new(0.0, 2.0 * lambda * h);
            let e02 = phi1(x2, el * el) * h;
            let (qe, qeb) = (-amp * lambda * e / 2.0, -amp * lambda * e.conj() / 2.0);
            // Σ w_k z_k ∫e^{(λ_k ± iλ)τ} = Σ w_k/(λ_k ± iλ) (z1_k e^{±iλh} − z0_k)
            let (mut free_in, mut cross) = (c64::new(0.0, 0.0), c64::new(0.0, 0.0));
            for k in 0..m2 {
                let (dp, dm) = (z1[k] * el - z0[k], z1[k] * el.conj() - z0[k]);
                free_in += pi * s.rv_p[k] * dp + pi.conj() * s.rv_m[k] * dm;
                cross += qe * s.cu_p[k] * dp + qeb * s.cub_m[k] * dm;
            }
            let input = 2.0 * (pq * e02).re + 2.0 * pqb.re * h + free_in.re;
            let q2 = amp * amp * lambda * lambda / 4.0;
            let viscous = 2.0 * (q2 * e * e * s.ucu * e02).re + 2.0 * q2 * s.ucub * h + 2.0 * cross.re;
            (input, viscous)
        }
    }
}
