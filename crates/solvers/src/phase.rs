//! Closed-form motion of one linear phase `m ü + c u̇ + K u = p(t) + F0`, the building block of
//! the exact integrators (and of the fast elastic spectrum).
//!
//! Within a phase the solution is `u = u_p(t) + y(t)`: a particular solution for the forcing
//! on the current segment (a ramp `p0 + s (t − t0)` or a sine `A sin λt`) plus a free damped
//! oscillation `y` propagated exactly by the 2×2 matrix `Φ(τ)`. For ramps this is the
//! Nigam–Jennings recurrence; it holds for any step, so events can be located anywhere.

/// The forcing law on one segment of a load, in a form the exact integrators follow exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Forcing {
    /// `p(t) = p0 + slope (t − t0)`, N.
    Ramp {
        /// Segment start, s.
        t0: f64,
        /// Force at t0, N.
        p0: f64,
        /// dp/dt, N/s.
        slope: f64,
    },
    /// `p(t) = amp sin(λ t)`, N.
    Sine {
        /// Amplitude, N.
        amp: f64,
        /// Circular frequency λ, rad/s.
        lambda: f64,
    },
}

impl Forcing {
    #[inline]
    pub(crate) fn value(&self, t: f64) -> f64 {
        match *self {
            Forcing::Ramp { t0, p0, slope } => p0 + slope * (t - t0),
            Forcing::Sine { amp, lambda } => amp * (lambda * t).sin(),
        }
    }

    /// dp/dt at t, N/s.
    #[inline]
    pub(crate) fn rate(&self, t: f64) -> f64 {
        match *self {
            Forcing::Ramp { slope, .. } => slope,
            Forcing::Sine { amp, lambda } => amp * lambda * (lambda * t).cos(),
        }
    }
}

/// An under-damped linear oscillator `m ü + c u̇ + K u = …` with its derived constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Oscillator {
    pub m: f64,
    pub c: f64,
    pub k: f64,
    sigma: f64,
    wd: f64,
    w2: f64,
    /// 1/k and 1/m: the closed forms are evaluated every step, and a division there sits on
    /// the step's critical path
    inv_k: f64,
    inv_m: f64,
}

impl Oscillator {
    pub(crate) fn new(m: f64, c: f64, k: f64) -> Self {
        let w2 = k / m;
        let sigma = c / (2.0 * m);
        let wd = (w2 - sigma * sigma).max(0.0).sqrt();
        Self { m, c, k, sigma, wd, w2, inv_k: 1.0 / k, inv_m: 1.0 / m }
    }

    /// Φ(τ): free motion (y, ẏ)(0) ↦ (y, ẏ)(τ).
    #[inline]
    pub(crate) fn free(&self, tau: f64) -> [[f64; 2]; 2] {
        self.free_from(&self.trig(tau))
    }

    /// e^{−στ}, sin ω_d τ and cos ω_d τ: what Φ(τ) and the work factors of a step τ share.
    #[inline]
    pub(crate) fn trig(&self, tau: f64) -> Trig {
        let (s, c) = (self.wd * tau).sin_cos();
        Trig { tau, e: (-self.sigma * tau).exp(), s, c }
    }

    /// Φ(τ) from the transcendentals of τ.
    #[inline]
    pub(crate) fn free_from(&self, t: &Trig) -> [[f64; 2]; 2] {
        let (e, s, c) = (t.e, t.s, t.c);
        let sw = s / self.wd;
        [[e * (c + self.sigma * sw), e * sw], [-e * self.w2 * sw, e * (c - self.sigma * sw)]]
    }

    /// A particular solution (u_p, u̇_p) at `t` for `p(t) + f0`.
    #[inline]
    pub(crate) fn particular(&self, forcing: &Forcing, f0: f64, t: f64) -> (f64, f64) {
        match *forcing {
            Forcing::Ramp { t0, p0, slope } => {
                let vp = slope * self.inv_k;
                ((p0 + slope * (t - t0) + f0 - self.c * vp) * self.inv_k, vp)
            }
            Forcing::Sine { amp, lambda } => {
                let re = self.k - self.m * lambda * lambda;
                let im = self.c * lambda;
                let d = re * re + im * im;
                let (ps, pc) = (amp * re / d, -amp * im / d);
                let (s, c) = (lambda * t).sin_cos();
                (ps * s + pc * c + f0 * self.inv_k, lambda * (ps * c - pc * s))
            }
        }
    }

    /// Is the particular solution defined (no undamped resonance with the sine)?
    pub(crate) fn can_follow(&self, forcing: &Forcing) -> bool {
        match *forcing {
            Forcing::Ramp { .. } => true,
            Forcing::Sine { lambda, .. } => {
                let re = self.k - self.m * lambda * lambda;
                (re * re + (self.c * lambda).powi(2)).sqrt() > 1e-10 * self.k
            }
        }
    }

    /// Bounds on |d⁴u/dt⁴| and |d⁴u̇/dt⁴| along `tr` (for the error of cubic Hermite
    /// estimates, h⁴/384 times these): the free part's velocity is a damped sinusoid of
    /// amplitude R = √(ẏ² + ((σ ẏ + ω² y)/ω_d)²) at t0, and each derivative multiplies its
    /// amplitude by ω = √(σ² + ω_d²) (so ω³R and ω⁴R); a sine's particular part, of amplitude
    /// U, adds λ⁴U and λ⁵U (a ramp's adds nothing).
    pub(crate) fn fourth_derivative_bounds(&self, tr: &Trajectory<'_>) -> (f64, f64) {
        let [y, yd] = tr.y0;
        let q = (self.sigma * yd + self.w2 * y) / self.wd;
        let r = (yd * yd + q * q).sqrt();
        let w3r = self.w2 * self.w2.sqrt() * r;
        let (pu, pv) = match tr.forcing {
            Forcing::Ramp { .. } => (0.0, 0.0),
            Forcing::Sine { amp, lambda } => {
                let re = self.k - self.m * lambda * lambda;
                let im = self.c * lambda;
                let l4 = lambda * lambda * lambda * lambda;
                let u = amp.abs() / (re * re + im * im).sqrt();
                (l4 * u, l4 * lambda * u)
            }
        };
        (w3r + pu, self.w2 * self.w2 * r + pv)
    }

    /// The factors [`Oscillator::work`] needs for steps of length h = `t.tau` under a ramp
    /// (`lambda = 0`) or a sine of frequency `lambda`, from the transcendentals of h (shared
    /// with Φ(h), [`Oscillator::free_from`]).
    pub(crate) fn work_coeffs(&self, t: &Trig, lambda: f64) -> WorkCoeffs {
        let h = t.tau;
        let zh = Cx::new(-self.sigma * h, self.wd * h);
        let (e, s, c) = (t.e, t.s, t.c);
        let ez = Cx::new(e * c, e * s);
        let (z1, zpsi) = phi1_psi(zh, ez);
        let z2 = phi1_psi(zh.scale(2.0), ez.mul(ez)).0;
        let r = phi1_real(-2.0 * self.sigma * h, e * e);
        let (mut l2, mut lp, mut lm) = (Cx::new(0.0, 0.0), Cx::new(0.0, 0.0), Cx::new(0.0, 0.0));
        if lambda != 0.0 {
            let (sl, cl) = (lambda * h).sin_cos();
            let el = Cx::new(cl, sl);
            let lh = Cx::new(0.0, lambda * h);
            l2 = phi1_psi(lh.scale(2.0), el.mul(el)).0;
            lp = phi1_psi(lh.add(zh), el.mul(ez)).0;
            lm = phi1_psi(lh.add(zh.conj()), el.mul(ez.conj())).0;
        }
        WorkCoeffs { h, lambda, z1, zpsi, z2, r, l2, lp, lm }
    }

    /// The work of the load, ∫ p u̇ dt, and of the viscous force, ∫ c u̇² dt, along `tr` over
    /// [t0, t0 + h] (`p0`: the load at t0), in closed form: u̇ is the particular solution's
    /// velocity (a constant for a ramp, a sinusoid for a sine) plus Re(W e^{zτ}), so every
    /// product is a sum of terms τʲ e^{wτ} with j ≤ 1 and known integrals.
    #[inline]
    pub(crate) fn work(&self, tr: &Trajectory<'_>, p0: f64, wc: &WorkCoeffs) -> (f64, f64) {
        let h = wc.h;
        let [y, yd] = tr.y0;
        let w = Cx::new(yd, (self.w2 * y + self.sigma * yd) / self.wd);
        let free_sq = 0.5 * (w.norm2() * wc.r + w.mul(w).mul(wc.z2).re);
        match tr.forcing {
            Forcing::Ramp { slope, .. } => {
                let vp = slope * self.inv_k;
                let input = h
                    * (vp * (p0 + 0.5 * slope * h) + w.mul(wc.z1.scale(p0).add(wc.zpsi.scale(slope * h))).re);
                let viscous = self.c * h * (vp * vp + 2.0 * vp * w.mul(wc.z1).re + free_sq);
                (input, viscous)
            }
            Forcing::Sine { amp, lambda } => {
                let re = self.k - self.m * lambda * lambda;
                let im = self.c * lambda;
                let d = amp / (re * re + im * im);
                let (s0, c0) = (lambda * tr.t0).sin_cos();
                let eit = Cx::new(c0, s0);
                // p = Re(P e^{iλτ}), particular u̇ = Re(Q e^{iλτ})
                let pc = Cx::new(0.0, -amp).mul(eit);
                let q = Cx::new(lambda * re * d, -lambda * im * d).mul(eit);
                let input = 0.5
                    * h
                    * (pc.mul(q).mul(wc.l2).re
                        + pc.mul(q.conj()).re
                        + pc.mul(w).mul(wc.lp).re
                        + pc.mul(w.conj()).mul(wc.lm).re);
                let viscous = self.c
                    * h
                    * (0.5 * (q.norm2() + q.mul(q).mul(wc.l2).re)
                        + q.mul(w).mul(wc.lp).re
                        + q.mul(w.conj()).mul(wc.lm).re
                        + free_sq);
                (input, viscous)
            }
        }
    }

    /// Half the damped period π/ω_d, s: the spacing of the acceleration's zeros in free motion.
    pub(crate) fn half_period(&self) -> f64 {
        std::f64::consts::PI / self.wd
    }

    /// Acceleration of `m ü + c u̇ + K u = p + f0`.
    #[inline]
    pub(crate) fn accel(&self, p: f64, f0: f64, u: f64, v: f64) -> f64 {
        (p + f0 - self.c * v - self.k * u) * self.inv_m
    }
}

/// e^{−στ}, sin ω_d τ, cos ω_d τ of an oscillator for a time τ ([`Oscillator::trig`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Trig {
    pub tau: f64,
    e: f64,
    s: f64,
    c: f64,
}

/// A complex number, for the closed-form work integrals.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Cx {
    re: f64,
    im: f64,
}

impl Cx {
    #[inline]
    fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }
    #[inline]
    fn mul(self, o: Cx) -> Cx {
        Cx::new(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }
    #[inline]
    fn scale(self, a: f64) -> Cx {
        Cx::new(self.re * a, self.im * a)
    }
    #[inline]
    fn add(self, o: Cx) -> Cx {
        Cx::new(self.re + o.re, self.im + o.im)
    }
    #[inline]
    fn conj(self) -> Cx {
        Cx::new(self.re, -self.im)
    }
    #[inline]
    fn norm2(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
    #[inline]
    fn div(self, o: Cx) -> Cx {
        let d = 1.0 / o.norm2();
        self.mul(o.conj()).scale(d)
    }
}

const SERIES: usize = 16;
/// (1/(j+1)!, 1/(j! (j+2))), j = 0..SERIES
const SERIES_COEFFS: [(f64, f64); SERIES] = {
    let mut c = [(0.0, 0.0); SERIES];
    let mut fact = 1.0;
    let mut j = 0;
    while j < SERIES {
        if j > 0 {
            fact *= j as f64;
        }
        c[j] = (1.0 / (fact * (j + 1) as f64), 1.0 / (fact * (j + 2) as f64));
        j += 1;
    }
    c
};

/// (∫₀¹ e^{xs} ds, ∫₀¹ s e^{xs} ds) = ((eˣ − 1)/x, (eˣ − φ₁)/x), given eˣ; by their Taylor
/// series (to 1e-18) where |x| < 1/2 and the differences would cancel.
#[inline]
fn phi1_psi(x: Cx, ex: Cx) -> (Cx, Cx) {
    if x.norm2() < 0.25 {
        // φ₁ = Σ xʲ/(j+1)!, ψ = Σ xʲ/(j! (j+2)), j = 0..15, by Horner
        let (mut p, mut q) = (Cx::new(0.0, 0.0), Cx::new(0.0, 0.0));
        for j in (0..SERIES).rev() {
            p = p.mul(x).add(Cx::new(SERIES_COEFFS[j].0, 0.0));
            q = q.mul(x).add(Cx::new(SERIES_COEFFS[j].1, 0.0));
        }
        (p, q)
    } else {
        let phi = Cx::new(ex.re - 1.0, ex.im).div(x);
        (phi, Cx::new(ex.re - phi.re, ex.im - phi.im).div(x))
    }
}

/// φ₁(x) = (eˣ − 1)/x for real x, given eˣ: [`phi1_psi`]'s first value with the imaginary
/// parts (all zero) left out, so the same numbers (the damping exponent −2σh is small, and the
/// complex series cost four times the real one).
#[inline]
fn phi1_real(x: f64, ex: f64) -> f64 {
    if x * x < 0.25 {
        let mut p = 0.0;
        for j in (0..SERIES).rev() {
            p = p * x + SERIES_COEFFS[j].0;
        }
        p
    } else {
        // as Cx::div: (eˣ − 1) x̄ / |x|²
        (ex - 1.0) * x * (1.0 / (x * x))
    }
}

/// The step-length-dependent factors of [`Oscillator::work`] for steps of length `h` (and a
/// sine of frequency `lambda`; 0 for ramps): ∫₀ʰ e^{wτ} dτ / h for the exponents w the
/// products of the free motion (z = −σ + iω_d) and the forcing (iλ) make.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WorkCoeffs {
    pub h: f64,
    pub lambda: f64,
    /// φ₁(zh), ψ(zh), φ₁(2zh), φ₁(−2σh)
    z1: Cx,
    zpsi: Cx,
    z2: Cx,
    r: f64,
    /// φ₁(2iλh), φ₁((iλ + z)h), φ₁((iλ + z̄)h)
    l2: Cx,
    lp: Cx,
    lm: Cx,
}

impl WorkCoeffs {
    /// Coefficients for no step yet (never matching a step length).
    pub(crate) const NONE: WorkCoeffs = WorkCoeffs {
        h: f64::NAN,
        lambda: 0.0,
        z1: Cx { re: 0.0, im: 0.0 },
        zpsi: Cx { re: 0.0, im: 0.0 },
        z2: Cx { re: 0.0, im: 0.0 },
        r: 0.0,
        l2: Cx { re: 0.0, im: 0.0 },
        lp: Cx { re: 0.0, im: 0.0 },
        lm: Cx { re: 0.0, im: 0.0 },
    };
}

/// The motion from a known state, evaluable at any time of the phase.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Trajectory<'a> {
    pub osc: &'a Oscillator,
    pub forcing: Forcing,
    pub f0: f64,
    pub t0: f64,
    /// free part (y, ẏ) at t0
    pub y0: [f64; 2],
}

impl<'a> Trajectory<'a> {
    /// (u, u̇, ü) at t.
    #[inline]
    pub(crate) fn state(&self, t: f64) -> (f64, f64, f64) {
        let (u, v) = self.at(t);
        (u, v, self.osc.accel(self.forcing.value(t), self.f0, u, v))
    }

    #[inline]
    pub(crate) fn start(osc: &'a Oscillator, forcing: Forcing, f0: f64, t0: f64, u: f64, v: f64) -> Self {
        Self::start_from(osc, forcing, f0, t0, (u, v), osc.particular(&forcing, f0, t0))
    }

    /// As [`Trajectory::start`], given the particular solution at `t0` (known from the step
    /// before when it ended there with the same oscillator, forcing and offset).
    #[inline]
    pub(crate) fn start_from(
        osc: &'a Oscillator,
        forcing: Forcing,
        f0: f64,
        t0: f64,
        (u, v): (f64, f64),
        (up, vp): (f64, f64),
    ) -> Self {
        Self { osc, forcing, f0, t0, y0: [u - up, v - vp] }
    }

    /// (ü, d³u/dt³) at t: the acceleration and its rate, for locating an extremum of u̇.
    #[inline]
    pub(crate) fn accel_and_jerk(&self, t: f64) -> (f64, f64) {
        let (_, v, a) = self.state(t);
        (a, (self.forcing.rate(t) - self.osc.c * a - self.osc.k * v) * self.osc.inv_m)
    }

    /// (u, u̇) at t, computing Φ(t − t0).
    #[inline]
    pub(crate) fn at(&self, t: f64) -> (f64, f64) {
        self.at_with(t, &self.osc.free(t - self.t0))
    }

    /// (u, u̇) at t with a precomputed Φ(t − t0).
    #[inline]
    pub(crate) fn at_with(&self, t: f64, phi: &[[f64; 2]; 2]) -> (f64, f64) {
        self.at_with_particular(t, phi).0
    }

    /// (u, u̇) at t with a precomputed Φ(t − t0), and the particular solution there.
    #[inline]
    pub(crate) fn at_with_particular(&self, t: f64, phi: &[[f64; 2]; 2]) -> ((f64, f64), (f64, f64)) {
        let (up, vp) = self.osc.particular(&self.forcing, self.f0, t);
        let y = phi[0][0] * self.y0[0] + phi[0][1] * self.y0[1];
        let yd = phi[1][0] * self.y0[0] + phi[1][1] * self.y0[1];
        ((up + y, vp + yd), (up, vp))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::roots::{find_root, find_root_newton};

    #[test]
    fn newton_finds_a_velocity_zero_of_a_trajectory_as_regula_falsi_does() {
        // converging onto a bracket end: the converged point, not a bisection, comes back
        let osc = Oscillator::new(1.0, 0.4, 2000.0);
        let tr =
            Trajectory::start(&osc, Forcing::Ramp { t0: 0.0, p0: 0.3, slope: -5.0 }, 0.1, 0.0, 1e-3, 0.05);
        let v = |t: f64| tr.at(t).1;
        let mut checked = 0;
        for i in 0..300 {
            let (a, b) = (i as f64 * 0.003, (i + 1) as f64 * 0.003);
            if v(a) * v(b) < 0.0 {
                let r1 = find_root(v, a, b, v(a), v(b));
                for guess in [a + 1e-9, 0.5 * (a + b), b - 1e-9] {
                    let dv = |t: f64| {
                        let (_, v, acc) = tr.state(t);
                        (v, acc)
                    };
                    let r2 = find_root_newton(dv, (a, b), (v(a), v(b)), guess);
                    assert!((r1 - r2).abs() <= 1e-14 * r1, "[{a}, {b}] from {guess}: {r1} vs {r2}");
                }
                checked += 1;
            }
        }
        assert!(checked > 10, "{checked} zeros");
    }

    #[test]
    fn trajectory_satisfies_the_phase_equation() {
        let osc = Oscillator::new(1.3, 0.2, 5.0);
        for forcing in
            [Forcing::Ramp { t0: 0.5, p0: 0.3, slope: -1.1 }, Forcing::Sine { amp: 0.7, lambda: 3.0 }]
        {
            let tr = Trajectory::start(&osc, forcing, 0.25, 0.5, 0.1, -0.2);
            let (u, v) = tr.at(0.5);
            assert!((u - 0.1).abs() < 1e-15 && (v + 0.2).abs() < 1e-15);
            for t in [0.7, 1.3, 2.9] {
                let h = 1e-5;
                let (u, v) = tr.at(t);
                let a = (tr.at(t + h).1 - tr.at(t - h).1) / (2.0 * h);
                let du = (tr.at(t + h).0 - tr.at(t - h).0) / (2.0 * h);
                assert!((du - v).abs() < 1e-8);
                let res = osc.m * a + osc.c * v + osc.k * u - forcing.value(t) - 0.25;
                assert!(res.abs() < 1e-7, "{forcing:?} residual {res}");
                assert!((a - osc.accel(forcing.value(t), 0.25, u, v)).abs() < 1e-7);
            }
        }
    }
}
