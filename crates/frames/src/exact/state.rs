//! Between the modal and the physical state of the exact integrator: a phase starts from the
//! physical state (z = V⁻¹ (x − x_p)), a new load segment changes the particular solution but not
//! the motion, and the physical state at an instant (for a sink, an event, the run's end) is the
//! particular solution plus V z(t). At a piece's ends the searches need u's higher derivatives
//! too: the free motion's come from its equation, M y⁽ʲ⁺²⁾ = −C y⁽ʲ⁺¹⁾ − K_S y⁽ʲ⁾, whose matrices
//! are tridiagonal, so each order costs O(N) where the modal sums cost O(N²).

use super::signals::{Ctx, Sig};
use super::{Run, Which};
use crate::load::Accel;
use crate::sink::{FrameSink, FrameState};
use faer::c64;

/// y⁽ʲ⁺²⁾ = −M⁻¹(C y⁽ʲ⁺¹⁾ + K_S y⁽ʲ⁾) at every floor (y[i][j] = u_i⁽ʲ⁾), the free motion's
/// equation of motion, with C and K_S given as (diagonal, off-diagonal) of their tridiagonals:
/// (A y)_i = d_i y_i + o_{i−1} y_{i−1} + o_i y_{i+1}.
fn next_order(
    y: &mut [[f64; 5]],
    j: usize,
    (cd, co): (&[f64], &[f64]),
    (kd, ko): (&[f64], &[f64]),
    minv: &[f64],
) {
    let n = y.len();
    for i in 0..n {
        let mut s = cd[i] * y[i][j + 1] + kd[i] * y[i][j];
        if i > 0 {
            s += co[i - 1] * y[i - 1][j + 1] + ko[i - 1] * y[i - 1][j];
        }
        if i + 1 < n {
            s += co[i] * y[i + 1][j + 1] + ko[i] * y[i + 1][j];
        }
        y[i][j + 2] = -s * minv[i];
    }
}

impl<S: FrameSink> Run<S> {
    /// Start the phase of the current pattern at t from the physical state in (x_u, x_v).
    pub(super) fn start_phase(&mut self, t: f64, forcing: Accel) {
        let n = self.n;
        self.carried = false;
        // F0 = Bᵀ e, e_i = k_b,i u_p,i (stuck) or −s_i f_s,i (slipping)
        let e = |i: usize| if self.stuck[i] { self.kb[i] * self.up[i] } else { -self.dir[i] * self.fs[i] };
        for j in 0..n {
            self.ph.s0[j] = e(j) - if j + 1 < n { e(j + 1) } else { 0.0 };
        }
        let p = &self.patterns[self.cur];
        p.ks_factor.solve_in_place(&mut self.ph.s0);
        for j in 0..n {
            self.ph.bs0[j] = self.ph.s0[j] - if j > 0 { self.ph.s0[j - 1] } else { 0.0 };
        }
        self.ph.forcing = forcing;
        self.ph.t0 = t;
        // y = x − x_p, z = V⁻¹ y
        self.particular_state(t);
        let (up, vp) = (&self.pu, &self.pv);
        let m2 = 2 * n;
        let p = &self.patterns[self.cur];
        // y is real and V⁻¹'s paired rows are exact conjugates (`Pattern::new`): a pair's second
        // amplitude is the first's conjugate, taken so instead of summed again
        let stride = if p.conj_pairs { 2 } else { 1 };
        for k in (0..m2).step_by(stride) {
            let mut acc = c64::new(0.0, 0.0);
            for j in 0..n {
                acc += p.vinv[k * m2 + j] * (self.x_u[j] - up[j])
                    + p.vinv[k * m2 + n + j] * (self.x_v[j] - vp[j]);
            }
            self.ph.z[k] = acc;
            if p.conj_pairs {
                self.ph.z[k + 1] = acc.conj();
            }
        }
        debug_assert!(self.q_base.is_none(), "the last phase's free viscous work is not booked");
    }

    /// u and its first four derivatives (three at a piece's end) at t into `y` (y[i][j] = u_i⁽ʲ⁾),
    /// given z at t; the end's a_g with three derivatives goes with it. The free motion y = V z (u, u̇) continues by the
    /// homogeneous equation, M y⁽ʲ⁺²⁾ = −C y⁽ʲ⁺¹⁾ − K_S y⁽ʲ⁾, so its rounding stays relative to the
    /// free amplitude (the whole equation would cancel F0 and M1a_g against the static offsets,
    /// which a residual drift makes large); the particular solution's derivatives are known
    /// (a ramp's is linear in t, a sine's a complex amplitude).
    pub(super) fn derivatives_at(&mut self, t: f64, z: &[c64], y: Which) {
        let n = self.n;
        self.particular_state(t);
        let p = &self.patterns[self.cur];
        let ag = self.ph.forcing.derivatives(t);
        let out = match y {
            Which::Start => &mut self.ya,
            Which::End => &mut self.yb,
        };
        p.free_motion(z, &mut self.free_u, &mut self.free_v);
        for ((o, u), v) in out.iter_mut().zip(&self.free_u).zip(&self.free_v) {
            o[0] = *u;
            o[1] = *v;
        }
        // C = a₀M + a₁K and K_S are tridiagonal ([`next_order`]).
        // The end of a piece is read to the third order only (its fourth is never a knot)
        let (cd, co, kd, ko) = (&self.c_diag[..n], &self.c_off[..n - 1], &p.ks_diag[..n], &p.ks_off[..n - 1]);
        let minv = &self.mass_inv[..n];
        let out = &mut out[..n];
        let orders = match y {
            Which::Start => 3,
            Which::End => 2,
        };
        for j in 0..orders {
            next_order(out, j, (cd, co), (kd, ko), minv);
        }
        // plus the particular solution
        match self.ph.forcing {
            Accel::Ramp { .. } => {
                for i in 0..n {
                    out[i][0] += self.pu[i];
                    out[i][1] += self.pv[i];
                }
            }
            Accel::Sine { amp, lambda } => {
                // u_p = s0 + Im(−A U_g e^{iλt}): the j-th derivative is Im(−A U_g (iλ)ʲ e^{iλt})
                let e = c64::new(0.0, lambda * t).exp();
                let il = c64::new(0.0, lambda);
                for i in 0..n {
                    out[i][0] += self.pu[i];
                    out[i][1] += self.pv[i];
                    let Some(sp) = &p.sine else { continue };
                    let mut w = -amp * sp.ug[i] * e * il;
                    for o in &mut out[i][2..2 + orders] {
                        w *= il;
                        *o += w.im;
                    }
                }
            }
        }
        match y {
            Which::Start => self.ag_a = ag,
            Which::End => self.ag_b = ag,
        }
    }

    /// The start of a piece from the last one's end (`carried`: the same instant, a ramp's
    /// change at most since, which [`Run::carry_knots`] applied): its u and three derivatives
    /// as they are, the fourth from the equation of motion (the free motion's: a ramp's
    /// particular part has none), a_g's from the forcing. The closed form at the start would give
    /// the same to round-off, for twice the work (its O(N²) modal sums).
    pub(super) fn start_from_carried(&mut self, t: f64) {
        let n = self.n;
        let p = &self.patterns[self.cur];
        let (cd, co, kd, ko) = (&self.c_diag[..n], &self.c_off[..n - 1], &p.ks_diag[..n], &p.ks_off[..n - 1]);
        let minv = &self.mass_inv[..n];
        let (ya, yb) = (&mut self.ya[..n], &self.yb[..n]);
        ya.copy_from_slice(yb);
        next_order(ya, 2, (cd, co), (kd, ko), minv);
        self.ag_a = self.ph.forcing.derivatives(t);
        #[cfg(debug_assertions)]
        {
            let carried = self.ya.clone();
            let z0 = self.ph.z.clone();
            self.derivatives_at(t, &z0, Which::Start);
            let scale = self.ya.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
            for (c, d) in carried.iter().zip(&self.ya) {
                for (j, (x, y)) in c.iter().zip(d).enumerate() {
                    debug_assert!(
                        (x - y).abs() <= 1e-9 * scale,
                        "carried knot of order {j} at t = {t}: {x} against the closed form's {y}"
                    );
                }
            }
            self.ya = carried;
        }
    }

    /// A ramp's change at t (level by `da`, slope by −`ds`) in knots carried to the next piece
    /// ([`Run::start_from_carried`]): u and u̇ are continuous, ü jumps with the level (by −da:
    /// the absolute acceleration is continuous) and u⁽³⁾ with both (M u⁽³⁾ = −C ü − K u̇ − M ȧ_g).
    fn carry_knots(&mut self, da: f64, ds: f64) {
        for (y, c1) in self.yb.iter_mut().zip(&self.c_row_sum_per_mass) {
            y[2] -= da;
            y[3] += da * c1 + ds;
        }
    }

    /// The particular solution (u, u̇) at t.
    fn particular_state(&mut self, t: f64) {
        let n = self.n;
        let p = &self.patterns[self.cur];
        match self.ph.forcing {
            Accel::Ramp { t0, a0, slope } => {
                let ag = a0 + slope * (t - t0);
                for j in 0..n {
                    self.pu[j] = self.ph.s0[j] - ag * p.g1[j] + slope * p.g2[j];
                    self.pv[j] = -slope * p.g1[j];
                }
            }
            Accel::Sine { amp, lambda } => {
                let e = c64::new(0.0, lambda * t).exp();
                let s = p.sine.as_ref();
                for j in 0..n {
                    let ug = s.map_or(c64::new(0.0, 0.0), |s| s.ug[j]);
                    self.pu[j] = self.ph.s0[j] + (-amp * ug * e).im;
                    self.pv[j] = (-amp * ug * c64::new(0.0, lambda) * e).im;
                }
            }
        }
    }

    /// A new segment of the load at t: the particular solution changes, the motion does not.
    pub(super) fn change_forcing(&mut self, t: f64, forcing: Accel) {
        self.move_to(t);
        let (old, new) = (self.ph.forcing, forcing);
        match (old, new) {
            (Accel::Ramp { slope: s_old, .. }, Accel::Ramp { a0: a_new, slope: s_new, .. }) => {
                let a_old = old.value(t);
                let p = &self.patterns[self.cur];
                let (da, ds) = (a_new - a_old, s_old - s_new);
                // Q(z + δ) = Q(z) + 2 zᵀG_q δ + δᵀG_q δ for δ = w1 da + w2 ds; only Q's real part
                // counts, and with conjugate pairs (z, w1, w2 and G_q w all paired) a pair's second
                // terms are the first's conjugates
                let (stride, weight) = if p.conj_pairs { (2, 2.0) } else { (1, 1.0) };
                let (mut g1, mut g2) = (c64::new(0.0, 0.0), c64::new(0.0, 0.0));
                for k in (0..p.m2()).step_by(stride) {
                    g1 += self.ph.z[k] * p.gw1[k];
                    g2 += self.ph.z[k] * p.gw2[k];
                    self.ph.z[k] += p.w1[k] * da + p.w2[k] * ds;
                    if p.conj_pairs {
                        self.ph.z[k + 1] = self.ph.z[k].conj();
                    }
                }
                let (g1, g2) = (g1.re * weight, g2.re * weight);
                if let Some(q) = self.q_base {
                    let jump = (g1 * da + g2 * ds) * 2.0
                        + p.q11 * (da * da)
                        + p.q12 * (2.0 * da * ds)
                        + p.q22 * (ds * ds);
                    self.q_base = Some(q + jump);
                }
                self.ph.forcing = new;
                if self.carried {
                    self.carry_knots(da, ds);
                }
            }
            _ => {
                self.carried = false;
                self.close_free_viscous();
                self.physical(t);
                self.start_phase(t, new);
            }
        }
    }

    /// Move the phase's reference time to t (z ← z(t)).
    pub(super) fn move_to(&mut self, t: f64) {
        if t == self.ph.t0 {
            return;
        }
        self.carried = false;
        // a move that no piece booked: its free viscous work is not the run's
        self.close_free_viscous();
        self.patterns[self.cur].exp_into(t - self.ph.t0, &self.ph.z, &mut self.zt);
        std::mem::swap(&mut self.ph.z, &mut self.zt);
        self.ph.t0 = t;
    }

    /// The physical state at t (z taken at t = ph.t0 + …) into x_u, x_v, x_a (absolute), x_f.
    pub(super) fn physical(&mut self, t: f64) {
        let n = self.n;
        self.particular_state(t);
        let ctx = Ctx { p: &self.patterns[self.cur], ph: &self.ph, mtot: self.mtot };
        ctx.z_at(t, &mut self.zt);
        let p = &self.patterns[self.cur];
        p.free_motion(&self.zt, &mut self.free_u, &mut self.free_v);
        for i in 0..n {
            self.x_u[i] = self.pu[i] + self.free_u[i];
            self.x_v[i] = self.pv[i] + self.free_v[i];
            self.x_a[i] = ctx.eval_n::<1>(Sig::Accel(i), t, &self.zt)[0];
        }
        self.brace_state();
    }

    /// At an event, the state the pattern switch needs (x_u, x_v, x_f, x_p; not the
    /// accelerations) from the piece's end knots, which hold it at the event already (u and u̇ as
    /// [`Run::physical`] sums them, bit for bit).
    pub(super) fn state_from_end_knots(&mut self) {
        for ((u, v), y) in self.x_u.iter_mut().zip(self.x_v.iter_mut()).zip(&self.yb) {
            *u = y[0];
            *v = y[1];
        }
        self.brace_state();
    }

    /// The braces' forces and the sliders' positions from x_u.
    fn brace_state(&mut self) {
        for i in 0..self.n {
            let d = self.x_u[i] - if i > 0 { self.x_u[i - 1] } else { 0.0 };
            self.x_f[i] =
                if !self.stuck[i] { self.dir[i] * self.fs[i] } else { self.kb[i] * (d - self.up[i]) };
            self.x_p[i] = if self.stuck[i] { self.up[i] } else { d - self.dir[i] * self.fs[i] / self.kb[i] };
        }
    }

    /// Pass the sink the state at t (`event`: just after an event, else a sample it asked for).
    pub(super) fn emit(&mut self, t: f64, event: bool) {
        self.physical(t);
        let s = FrameState {
            t,
            disp: &self.x_u,
            vel: &self.x_v,
            abs_accel: &self.x_a,
            damper_force: &self.x_f,
            slip: &self.x_p,
        };
        if event {
            self.sink.event(&s);
        } else {
            self.sink.sample(&s);
        }
    }
}
