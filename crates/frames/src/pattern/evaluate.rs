//! A pattern's closed form evaluated ([`super::Pattern`]): e^{λτ} and the modal state's moves,
//! the free motion's u and u̇ at every floor, the modal amplitudes' group moduli and the
//! derivative bounds they give, the viscous potential.

use super::{DRIFT_ORDERS, Pattern};
use faer::c64;

/// e^x for complex x, with [`models::elementary::sin_cos`] for the rotation (the C library's
/// `sincos` was two thirds of the closed form's exponentials, which every probe evaluates).
#[inline]
pub(crate) fn cexp(x: c64) -> c64 {
    let (s, c) = models::elementary::sin_cos(x.im);
    let r = x.re.exp();
    c64::new(r * c, r * s)
}

/// 1/(j+1)!, j = 0..18: the series of [`phi1`].
const SERIES: [f64; 18] = {
    let mut c = [0.0; 18];
    let mut fact = 1.0;
    let mut j = 0;
    while j < 18 {
        if j > 0 {
            fact *= j as f64;
        }
        c[j] = 1.0 / (fact * (j + 1) as f64);
        j += 1;
    }
    c
};

/// φ₁(x) = ∫₀¹ e^{xs} ds = (eˣ − 1)/x given eˣ, by series where |x| < 1/2 (the closed form
/// cancels; 18 terms bring |x|¹⁸/18! below 1e-21).
#[inline]
pub(crate) fn phi1(x: c64, ex: c64) -> c64 {
    if x.norm_sqr() < 0.25 {
        let mut p = c64::new(0.0, 0.0);
        for j in (0..18).rev() {
            p = p * x + SERIES[j];
        }
        p
    } else {
        (ex - 1.0) / x
    }
}

impl Pattern {
    /// Modes (2N).
    #[inline]
    pub(crate) fn m2(&self) -> usize {
        2 * self.n
    }

    /// The bound tables' |z| per mode group: |z_a| + |z_b| for each conjugate pair, else |z_k|.
    #[inline]
    pub(crate) fn group_moduli(&self, z: &[c64], out: &mut [f64]) {
        if self.conj_pairs {
            // the pair's second amplitude is the first's conjugate: the same modulus
            for (j, o) in out.iter_mut().enumerate() {
                *o = 2.0 * z[2 * j].norm_sqr().sqrt();
            }
        } else {
            for (o, zk) in out.iter_mut().zip(z) {
                *o = zk.norm_sqr().sqrt();
            }
        }
    }

    /// The free motion's u = Re V_u z and u̇ = Re V_v z at every floor into `u` and `v`.
    #[inline]
    pub(crate) fn free_motion(&self, z: &[c64], u: &mut [f64], v: &mut [f64]) {
        let n = self.n;
        u.fill(0.0);
        v.fill(0.0);
        let (u, v) = (&mut u[..n], &mut v[..n]);
        let stride = if self.conj_pairs { 2 } else { 1 };
        for (col, zk) in self.uv_by_mode.chunks_exact(4 * n).zip(z.iter().step_by(stride)) {
            let (ur, ui, vr, vi) = (&col[..n], &col[n..2 * n], &col[2 * n..3 * n], &col[3 * n..]);
            for i in 0..n {
                u[i] += ur[i] * zk.re - ui[i] * zk.im;
                v[i] += vr[i] * zk.re - vi[i] * zk.im;
            }
        }
    }

    /// Storey i's bounds on |d_i⁽ʲ⁾|, every j < [`DRIFT_ORDERS`], of the free motion whose groups'
    /// |z| are `zabs` ([`Pattern::group_moduli`]; without the rounding margin).
    #[inline]
    pub(crate) fn storey_drift_bounds(&self, zabs: &[f64], i: usize) -> [f64; DRIFT_ORDERS] {
        let n = self.n;
        let mut out = [0.0; DRIFT_ORDERS];
        for (col, za) in self.dd_pow.chunks_exact(n * DRIFT_ORDERS).zip(zabs) {
            for (o, c) in out.iter_mut().zip(&col[i * DRIFT_ORDERS..(i + 1) * DRIFT_ORDERS]) {
                *o += c * za;
            }
        }
        out
    }

    /// The fourth derivative's bounds of the 2N + 2 peak signals ([`Pattern::fourth`]) of the
    /// free motion whose groups' |z| are `zabs`, into `out` (without the rounding margin).
    #[inline]
    pub(crate) fn fourth_bounds(&self, zabs: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        let (rows, zabs) = (2 * self.n + 2, &zabs[..self.bound_width]);
        // two groups a pass (each entry's sum in group order, as one at a time): half the loads
        // and stores of `out`
        let mut pairs = self.fourth.chunks_exact(2 * rows).zip(zabs.chunks_exact(2));
        for (cols, za) in &mut pairs {
            let (c0, c1) = cols.split_at(rows);
            for ((o, a), b) in out.iter_mut().zip(c0).zip(c1) {
                *o = (*o + a * za[0]) + b * za[1];
            }
        }
        if zabs.len() % 2 == 1 {
            let (col, za) = (&self.fourth[(zabs.len() - 1) * rows..], zabs[zabs.len() - 1]);
            for (o, c) in out.iter_mut().zip(col) {
                *o += c * za;
            }
        }
    }

    /// e^{λ_k τ} z_k into `out[k]`, for every mode.
    #[inline]
    pub(crate) fn exp_into(&self, tau: f64, z: &[c64], out: &mut [c64]) {
        if self.conj_pairs {
            for j in 0..self.n {
                let (a, b) = (2 * j, 2 * j + 1);
                let e = cexp(self.lam[a] * tau);
                out[a] = e * z[a];
                out[b] = e.conj() * z[b];
            }
        } else {
            for k in 0..out.len() {
                out[k] = cexp(self.lam[k] * tau) * z[k];
            }
        }
    }

    /// The viscous work potential Q(z) ([`ViscousPotential::value`]).
    #[inline]
    pub(crate) fn viscous_potential(&self, z: &[c64]) -> f64 {
        self.viscous.value(z)
    }
}
