//! The closed form of a phase, evaluated: the signals the exact integrator's searches examine
//! (storey drifts and drift velocities, absolute floor accelerations, base shear, the roof's
//! displacement) and their
//! derivatives at any instant from the modal state, the particular solution's part of each, and
//! bounds on their derivatives from the modal amplitudes (the free motion decays, so a bound
//! at a phase's start holds for the rest of it).

use crate::load::Accel;
use crate::pattern::{DRIFT_ORDERS, Pattern};
use crate::search::Probe;
use faer::c64;

/// The signals the searches examine.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Sig {
    /// d_i
    Drift(usize),
    /// ḋ_i
    DriftVel(usize),
    /// ü_i + a_g
    Accel(usize),
    /// −Σ m_i (ü_i + a_g)
    Base,
    /// u_N, the top floor's displacement relative to the ground
    Roof,
}

impl Sig {
    /// The power of λ in the free part.
    pub(super) fn power(self) -> i32 {
        match self {
            Sig::Drift(_) | Sig::Roof => 0,
            Sig::DriftVel(_) => 1,
            Sig::Accel(_) | Sig::Base => 2,
        }
    }
}

/// The current linear phase: its pattern's closed form from the modal state at `t0`.
#[derive(Clone)]
pub(super) struct Phase {
    pub(super) t0: f64,
    pub(super) z: Vec<c64>,
    pub(super) forcing: Accel,
    /// K_S⁻¹ F0 and B K_S⁻¹ F0
    pub(super) s0: Vec<f64>,
    pub(super) bs0: Vec<f64>,
}

impl Phase {
    /// At rest from t = 0 under `forcing` (z and the offsets zero), for N storeys.
    pub(super) fn at_rest(n: usize, forcing: Accel) -> Self {
        Phase { t0: 0.0, z: vec![c64::new(0.0, 0.0); 2 * n], forcing, s0: vec![0.0; n], bs0: vec![0.0; n] }
    }
}

/// A pattern's closed form, evaluated.
pub(super) struct Ctx<'a> {
    pub(super) p: &'a Pattern,
    pub(super) ph: &'a Phase,
    pub(super) mtot: f64,
}

impl Ctx<'_> {
    /// z(t) into `out`.
    #[inline]
    pub(super) fn z_at(&self, t: f64, out: &mut [c64]) {
        self.p.exp_into(t - self.ph.t0, &self.ph.z, out);
    }

    /// (q, q', q'', q‴) of `sig` at t, given z(t).
    #[inline]
    pub(super) fn eval(&self, sig: Sig, t: f64, z: &[c64]) -> [f64; 4] {
        self.eval_n::<4>(sig, t, z)
    }

    /// The modal row of `sig` and its sign.
    #[inline]
    fn row(&self, sig: Sig) -> (&[c64], f64) {
        let p = self.p;
        let m2 = p.m2();
        match sig {
            Sig::Drift(i) | Sig::DriftVel(i) => (&p.dd[i * m2..(i + 1) * m2], 1.0),
            Sig::Accel(i) => (&p.vu[i * m2..(i + 1) * m2], 1.0),
            Sig::Base => (&p.r[..], -1.0),
            Sig::Roof => (&p.vu[(p.n - 1) * m2..p.n * m2], 1.0),
        }
    }

    /// The first `NV` (≤ 5) of q, q', q'', … of `sig` at t, given z(t).
    #[inline]
    pub(super) fn eval_n<const NV: usize>(&self, sig: Sig, t: f64, z: &[c64]) -> [f64; NV] {
        let p = self.p;
        let m2 = p.m2();
        let (row, scale) = self.row(sig);
        let pw = sig.power();
        // a conjugate pair's second term is the first's conjugate (row, z and λ all are, exactly:
        // see `Pattern::new` and the amplitudes' check in `piece_ends`): its real part counts twice
        let (stride, weight) = if p.conj_pairs { (2, 2.0) } else { (1, 1.0) };
        let mut out = [0.0; NV];
        for k in (0..m2).step_by(stride) {
            let l = p.lam[k];
            let mut w = row[k] * z[k];
            for _ in 0..pw {
                w *= l;
            }
            out[0] += w.re;
            for o in out.iter_mut().skip(1) {
                w *= l;
                *o += w.re;
            }
        }
        let part = self.particular(sig, t);
        std::array::from_fn(|j| out[j] * (weight * scale) + part[j])
    }

    /// The particular solution's part of `sig` and its first four derivatives at t.
    #[inline]
    pub(super) fn particular(&self, sig: Sig, t: f64) -> [f64; 5] {
        let p = self.p;
        match self.ph.forcing {
            Accel::Ramp { t0, a0, slope } => {
                let ag = a0 + slope * (t - t0);
                match sig {
                    Sig::Drift(i) => {
                        [self.ph.bs0[i] - ag * p.bg1[i] + slope * p.bg2[i], -slope * p.bg1[i], 0.0, 0.0, 0.0]
                    }
                    Sig::DriftVel(i) => [-slope * p.bg1[i], 0.0, 0.0, 0.0, 0.0],
                    Sig::Accel(_) => [ag, slope, 0.0, 0.0, 0.0],
                    Sig::Base => [-self.mtot * ag, -self.mtot * slope, 0.0, 0.0, 0.0],
                    Sig::Roof => {
                        let i = p.n - 1;
                        [self.ph.s0[i] - ag * p.g1[i] + slope * p.g2[i], -slope * p.g1[i], 0.0, 0.0, 0.0]
                    }
                }
            }
            Accel::Sine { amp, lambda } => {
                let (coef, offset, shift) = self.sine_coef(sig, amp, lambda);
                let e = c64::new(0.0, lambda * t).exp();
                let il = c64::new(0.0, lambda);
                let mut w = coef * e;
                for _ in 0..shift {
                    w *= il;
                }
                let q0 = w.im;
                w *= il;
                let q1 = w.im;
                w *= il;
                let q2 = w.im;
                w *= il;
                let q3 = w.im;
                w *= il;
                [offset + q0, q1, q2, q3, w.im]
            }
        }
    }

    /// A sine's particular part of `sig` as Im(coef (iλ)^shift e^{iλt}) + offset.
    #[inline]
    pub(super) fn sine_coef(&self, sig: Sig, amp: f64, lambda: f64) -> (c64, f64, u32) {
        let Some(s) = &self.p.sine else { return (c64::new(0.0, 0.0), 0.0, 0) };
        let l2 = lambda * lambda;
        match sig {
            Sig::Drift(i) => (-amp * s.bug[i], self.ph.bs0[i], 0),
            Sig::DriftVel(i) => (-amp * s.bug[i], 0.0, 1),
            Sig::Accel(i) => (amp * (1.0 + l2 * s.ug[i]), 0.0, 0),
            Sig::Base => (-amp * (self.mtot + l2 * s.mu), 0.0, 0),
            Sig::Roof => (-amp * s.ug[self.p.n - 1], self.ph.s0[self.p.n - 1], 0),
        }
    }

    /// Every storey's bound on |d_i⁗| from the phase's start on into `out`, given the free
    /// motion's part of every fourth-derivative bound in `free4` ([`Pattern::fourth_bounds`] of
    /// the groups' |z(t0)|; the free motion decays: |z_k(t)| ≤ |z_k(t0)|). Each piece needs it
    /// for the peaks and the stuck storeys' yields; the other orders only where a search looks
    /// closer ([`Ctx::storey_drift_bounds`]).
    #[inline]
    pub(super) fn drift_fourth_bounds(&self, free4: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&free4[..out.len()]);
        if let (Accel::Sine { amp, lambda }, Some(s)) = (self.ph.forcing, &self.p.sine) {
            for (o, bug) in out.iter_mut().zip(&s.bug) {
                *o += (amp * bug).norm() * lambda.powi(4);
            }
        }
        for o in out {
            *o *= 1.0 + 1e-12;
        }
    }

    /// Bounds on |d_i⁽ʲ⁾|, j = 0..5, of storey i from the phase's start on, as
    /// [`Ctx::drift_fourth_bounds`] gives the fourth.
    #[inline]
    pub(super) fn storey_drift_bounds(&self, i: usize, zabs: &[f64]) -> [f64; DRIFT_ORDERS] {
        let mut out = self.p.storey_drift_bounds(zabs, i);
        if let (Accel::Sine { amp, lambda }, Some(s)) = (self.ph.forcing, &self.p.sine) {
            let c = (amp * s.bug[i]).norm();
            for (j, o) in out.iter_mut().enumerate() {
                *o += c * lambda.powi(j as i32);
            }
        }
        out.map(|b| b * (1.0 + 1e-12))
    }

    /// A bound on |q⁽ᵒʳᵈᵉʳ⁾| of `sig` from the modal state `z` on (one-off: it computes the
    /// powers of |λ| itself).
    pub(super) fn bound_at(&self, sig: Sig, order: usize, z: &[c64]) -> f64 {
        let j = sig.power() as usize + order;
        let (row, _) = self.row(sig);
        row.iter()
            .zip(z)
            .zip(&self.p.lam_abs)
            .map(|((a, zk), l)| a.norm_sqr().sqrt() * zk.norm_sqr().sqrt() * l.powi(j as i32))
            .sum()
    }

    /// A bound on |q⁗| of `sig` from the phase's start on, given the free motion's part of every
    /// such bound in `free4` ([`Pattern::fourth_bounds`] of the groups' |z(t0)|). Not for a drift:
    /// those are [`Ctx::drift_fourth_bounds`] and [`Ctx::storey_drift_bounds`].
    #[inline]
    pub(super) fn bound4(&self, sig: Sig, free4: &[f64]) -> f64 {
        let p = self.p;
        let row = match sig {
            Sig::Accel(i) => p.n + i,
            Sig::Base => 2 * p.n,
            Sig::Roof => 2 * p.n + 1,
            Sig::Drift(_) | Sig::DriftVel(_) => unreachable!("drift bounds come from drift_fourth_bounds"),
        };
        let free = free4[row];
        let part = match self.ph.forcing {
            Accel::Ramp { .. } => 0.0,
            Accel::Sine { amp, lambda } => {
                let (coef, _, shift) = self.sine_coef(sig, amp, lambda);
                coef.norm() * lambda.powi(shift as i32 + 4)
            }
        };
        // a relative margin for the rounding of the sums
        (free + part) * (1.0 + 1e-12)
    }
}

/// A probe of one signal along the phase.
pub(super) struct SigProbe<'a, 'b> {
    pub(super) ctx: &'a Ctx<'b>,
    pub(super) sig: Sig,
    pub(super) z: &'a mut [c64],
    pub(super) count: &'a mut u64,
}

impl Probe for SigProbe<'_, '_> {
    #[inline]
    fn frequency(&self) -> f64 {
        let forcing = match self.ctx.ph.forcing {
            Accel::Ramp { .. } => 0.0,
            Accel::Sine { lambda, .. } => lambda,
        };
        self.ctx.p.lam_max.max(forcing)
    }

    #[inline]
    fn at(&mut self, t: f64) -> [f64; 3] {
        *self.count += 1;
        self.ctx.z_at(t, self.z);
        let [q, dq, ddq, _] = self.ctx.eval(self.sig, t, self.z);
        [q, dq, ddq]
    }
}
