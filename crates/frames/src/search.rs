//! Certified searches on a smooth signal q(t) known in closed form: the first instant it reaches a
//! threshold, and its largest |q − c|, over an interval. Both rest on the cubic Hermite
//! interpolant H of q through the interval's end values and slopes, and a bound B4 on |q⁗|
//! there: |q − H| ≤ B4 w⁴/384 and |q' − H'| ≤ B4 w³ √3/216 (Birkhoff and Priver's constants; we
//! use 1/96 for the second) on an interval of width w. An interval is ruled out (never reaches
//! the threshold, cannot beat the incumbent) or certified monotone from H alone, or split in two;
//! splitting shrinks the error sixteenfold, so a few levels reach round-off. Nothing here depends
//! on the step the caller chose: a longer step only costs more splits.

/// A point of the signal: (t, q, q').
pub(crate) type Knot = (f64, f64, f64);

/// H and H' at t.
#[inline]
pub(crate) fn hermite(a: Knot, b: Knot, t: f64) -> (f64, f64) {
    let w = b.0 - a.0;
    let s = (t - a.0) / w;
    let (s2, s3) = (s * s, s * s * s);
    let h = (2.0 * s3 - 3.0 * s2 + 1.0) * a.1
        + (s3 - 2.0 * s2 + s) * w * a.2
        + (-2.0 * s3 + 3.0 * s2) * b.1
        + (s3 - s2) * w * b.2;
    let dh = ((6.0 * s2 - 6.0 * s) * a.1 + (-6.0 * s2 + 6.0 * s) * b.1) / w
        + (3.0 * s2 - 4.0 * s + 1.0) * a.2
        + (3.0 * s2 - 2.0 * s) * b.2;
    (h, dh)
}

/// dH/ds = A s² + B s + C on s ∈ [0, 1].
#[inline]
fn dh_coeffs(a: Knot, b: Knot) -> (f64, f64, f64) {
    let w = b.0 - a.0;
    let (qa, da, qb, db) = (a.1, a.2 * w, b.1, b.2 * w);
    (6.0 * qa + 3.0 * da - 6.0 * qb + 3.0 * db, -6.0 * qa - 4.0 * da + 6.0 * qb - 2.0 * db, da)
}

/// The interior critical points of H (s in (0, 1)), as times.
#[inline]
fn critical_points(a: Knot, b: Knot) -> [Option<f64>; 2] {
    let (qa, qb, qc) = dh_coeffs(a, b);
    let w = b.0 - a.0;
    let inside = |s: f64| (s > 0.0 && s < 1.0).then_some(a.0 + s * w);
    if qa.abs() <= 1e-14 * (qb.abs() + qc.abs()) {
        return [if qb != 0.0 { inside(-qc / qb) } else { None }, None];
    }
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 {
        return [None, None];
    }
    let sq = disc.sqrt();
    // the stable pair of quadratic roots
    let q = -0.5 * (qb + qb.signum() * sq);
    let r1 = q / qa;
    let r2 = if q != 0.0 { qc / q } else { r1 };
    [inside(r1), inside(r2)]
}

/// A bound on max |H − c| over [a, b] from the knots alone, without H's critical points: H's
/// value weights are non-negative and sum to one, each slope weight is at most 4/27 in modulus.
#[inline]
pub(crate) fn hermite_abs_bound(a: Knot, b: Knot, c: f64) -> f64 {
    (a.1 - c).abs().max((b.1 - c).abs()) + slope_allowance(a, b)
}

/// How far the slope terms can take H beyond its value weights' mix of the ends (each slope
/// weight is at most 4/27 in modulus, at s = 1/3 and 2/3).
#[inline]
fn slope_allowance(a: Knot, b: Knot) -> f64 {
    4.0 / 27.0 * (b.0 - a.0) * (a.2.abs() + b.2.abs())
}

/// max of H over [a, b] (signed) and where.
#[inline]
pub(crate) fn hermite_max(a: Knot, b: Knot) -> (f64, f64) {
    let mut best = if a.1 >= b.1 { (a.0, a.1) } else { (b.0, b.1) };
    for t in critical_points(a, b).into_iter().flatten() {
        let v = hermite(a, b, t).0;
        if v > best.1 {
            best = (t, v);
        }
    }
    best
}

/// max of |H − c| over [a, b] and where.
#[inline]
pub(crate) fn hermite_max_abs(a: Knot, b: Knot, c: f64) -> (f64, f64) {
    let mut best =
        if (a.1 - c).abs() >= (b.1 - c).abs() { (a.0, (a.1 - c).abs()) } else { (b.0, (b.1 - c).abs()) };
    for t in critical_points(a, b).into_iter().flatten() {
        let v = (hermite(a, b, t).0 - c).abs();
        if v > best.1 {
            best = (t, v);
        }
    }
    best
}

/// (min, max) of H' over [a, b].
#[inline]
pub(crate) fn slope_range(a: Knot, b: Knot) -> (f64, f64) {
    let (qa, qb, qc) = dh_coeffs(a, b);
    let w = b.0 - a.0;
    let (mut lo, mut hi) = (a.2.min(b.2), a.2.max(b.2));
    if qa != 0.0 {
        let s = -qb / (2.0 * qa);
        if s > 0.0 && s < 1.0 {
            let v = (qa * s * s + qb * s + qc) / w;
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    (lo, hi)
}

/// |q − H| on an interval of width w, given |q⁗| ≤ b4.
#[inline]
pub(crate) fn value_error(b4: f64, w: f64) -> f64 {
    let w2 = w * w;
    // times the reciprocal (a division is a long wait on every piece's ~40 bounds); its rounding
    // is 1e-16 of a bound that carries a 1e-12 margin
    b4 * w2 * w2 * (1.0 / 384.0)
}

/// |q' − H'| on an interval of width w, given |q⁗| ≤ b4 (√3/216 ≈ 1/125, rounded up).
#[inline]
pub(crate) fn slope_error(b4: f64, w: f64) -> f64 {
    b4 * w * w * w * (1.0 / 96.0)
}

/// A signal the searches can probe: q and q' (and q'') at any t of the interval.
pub(crate) trait Probe {
    /// (q, q', q'') at t.
    fn at(&mut self, t: f64) -> [f64; 3];

    /// A bound Ω on the signal's frequencies (|q⁽ʲ⁺¹⁾| ≲ Ω |q⁽ʲ⁾| for its parts), which lets
    /// [`root`] stop one probe early; ∞ if unknown.
    fn frequency(&self) -> f64 {
        f64::INFINITY
    }
}

/// The root of e(t) = σ q(t) − θ in [lo, hi] with e(lo) < 0 ≤ e(hi), by Halley's method on the
/// analytic derivatives kept inside the bracket (bisection where a step would leave it), to
/// round-off in t. Halley's error after a step δ is about K δ³ with K ≲ max(Ω², (e''/e')²) for
/// a signal of frequencies up to Ω ([`Probe::frequency`]): once that is below a tenth of t's
/// rounding, the step's end is the root without probing it.
pub(crate) fn root<P: Probe>(p: &mut P, sigma: f64, theta: f64, lo: Knot, hi: Knot) -> f64 {
    let (mut a, mut b) = (lo.0, hi.0);
    let (ea, eb) = (sigma * lo.1 - theta, sigma * hi.1 - theta);
    if eb == 0.0 {
        return b;
    }
    // start from the secant
    let mut x = a - ea * (b - a) / (eb - ea);
    if !(x > a && x < b) {
        x = 0.5 * (a + b);
    }
    let omega2 = p.frequency().powi(2);
    for _ in 0..100 {
        let [q, dq, ddq] = p.at(x);
        let (e, de, dde) = (sigma * q - theta, sigma * dq, sigma * ddq);
        if e == 0.0 {
            return x;
        }
        if e < 0.0 {
            a = x;
        } else {
            b = x;
        }
        if b - a <= 4.0 * f64::EPSILON * a.abs().max(b.abs()).max(1e-300) {
            return b;
        }
        // Halley's step (Newton's where its correction is not small)
        let newton = e / de;
        let c = 0.5 * newton * dde / de;
        let halley = c.abs() < 0.5;
        let step = if halley { newton / (1.0 - c) } else { newton };
        let next = x - step;
        let rounding = 2.0 * f64::EPSILON * x.abs().max(1e-300);
        // Halley's next error is about |(e''/2e')² − e'''/6e'| δ³: Ω bounds the signal's parts,
        // e''/e' is the point's own ratio, which grows without bound near a stationary point (a
        // grazing crossing), so the larger of the two squared stands for it
        let ratio2 = omega2.max((dde / de).powi(2));
        if step.abs() <= rounding || (halley && ratio2 * step.abs().powi(3) <= 0.1 * rounding) {
            return if next >= a && next <= b { next } else { x };
        }
        x = if step.is_finite() && next > a && next < b { next } else { 0.5 * (a + b) };
    }
    b
}

/// The first t in (a, b] where e = σ q − θ reaches 0, given e(a) < 0; `b4` bounds |q⁗| on
/// [a, b].
pub(crate) fn first_up<P: Probe>(
    p: &mut P,
    sigma: f64,
    theta: f64,
    a: Knot,
    b: Knot,
    b4: f64,
    depth: u32,
) -> Option<f64> {
    let ea: Knot = (a.0, sigma * a.1 - theta, sigma * a.2);
    let eb: Knot = (b.0, sigma * b.1 - theta, sigma * b.2);
    let w = b.0 - a.0;
    let err0 = value_error(b4, w);
    // H ≤ its larger end plus the slope terms' allowance: most steps are ruled out without H's
    // critical points
    if ea.1.max(eb.1) + slope_allowance(ea, eb) + err0 < 0.0 {
        return None;
    }
    let (tm, hmax) = hermite_max(ea, eb);
    if hmax + err0 < 0.0 {
        return None;
    }
    let (lo, hi) = slope_range(ea, eb);
    let err1 = slope_error(b4, w);
    if lo - err1 > 0.0 {
        return (eb.1 >= 0.0).then(|| root(p, sigma, theta, a, b));
    }
    if hi + err1 < 0.0 {
        return None;
    }
    let scale = a.1.abs().max(b.1.abs()).max(theta.abs()).max(w * a.2.abs()).max(w * b.2.abs());
    if err0 <= 1e-15 * scale || depth == 0 || w <= 1e-15 * b.0.abs() {
        if eb.1 >= 0.0 {
            return Some(root(p, sigma, theta, a, b));
        }
        // a near-tangency: look at H's maximum itself
        if tm > a.0 && tm < b.0 {
            let [q, dq, _] = p.at(tm);
            if sigma * q - theta >= 0.0 {
                return Some(root(p, sigma, theta, a, (tm, q, dq)));
            }
        }
        return None;
    }
    let m = 0.5 * (a.0 + b.0);
    let [qm, dqm, _] = p.at(m);
    let mid = (m, qm, dqm);
    if sigma * qm - theta >= 0.0 {
        return first_up(p, sigma, theta, a, mid, b4, depth - 1)
            .or_else(|| Some(root(p, sigma, theta, a, mid)));
    }
    first_up(p, sigma, theta, a, mid, b4, depth - 1)
        .or_else(|| first_up(p, sigma, theta, mid, b, b4, depth - 1))
}

/// The relative accuracy of a located maximum: H's maximum is within this of q's once the
/// interpolation error is (the peaks are then good to ~1e-13, far inside what the tests and the
/// tables need; 1e-15 cost two more splits per new peak).
const PEAK_TOL: f64 = 1e-13;

/// The largest |q − c| over [a, b] if it exceeds `incumbent`: (t, |q − c|), to round-off.
pub(crate) fn max_abs<P: Probe>(
    p: &mut P,
    c: f64,
    a: Knot,
    b: Knot,
    b4: f64,
    incumbent: f64,
    depth: u32,
) -> Option<(f64, f64)> {
    let w = b.0 - a.0;
    let err0 = value_error(b4, w);
    let (tm, hm) = hermite_max_abs(a, b, c);
    if hm + err0 <= incumbent {
        return None;
    }
    let ends =
        if (a.1 - c).abs() >= (b.1 - c).abs() { (a.0, (a.1 - c).abs()) } else { (b.0, (b.1 - c).abs()) };
    let (lo, hi) = slope_range(a, b);
    let err1 = slope_error(b4, w);
    if lo - err1 > 0.0 || hi + err1 < 0.0 {
        return (ends.1 > incumbent).then_some(ends);
    }
    let scale = hm.max(incumbent);
    if err0 <= PEAK_TOL * scale || depth == 0 || w <= 1e-15 * b.0.abs() {
        // H is within round-off of q here: its maximum is q's
        return (hm > incumbent).then_some((tm, hm));
    }
    let m = 0.5 * (a.0 + b.0);
    let [qm, dqm, _] = p.at(m);
    let mid = (m, qm, dqm);
    // the more promising half first: the peak it finds rules out more of the other
    let (first, second) = if hermite_max_abs(mid, b, c).1 > hermite_max_abs(a, mid, c).1 {
        ((mid, b), (a, mid))
    } else {
        ((a, mid), (mid, b))
    };
    let one = max_abs(p, c, first.0, first.1, b4, incumbent, depth - 1);
    let inc = one.map_or(incumbent, |l| l.1.max(incumbent));
    let two = max_abs(p, c, second.0, second.1, b4, inc, depth - 1);
    match (one, two) {
        (_, Some(r)) => Some(r),
        (l, None) => l,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Fn3<F: FnMut(f64) -> [f64; 3]>(F, u64);
    impl<F: FnMut(f64) -> [f64; 3]> Probe for Fn3<F> {
        fn at(&mut self, t: f64) -> [f64; 3] {
            self.1 += 1;
            (self.0)(t)
        }
    }

    #[test]
    fn the_knot_bound_holds_and_is_reached() {
        // a deterministic spread of knots (values, slopes, widths, offsets of both signs)
        let mut x = 0.123_f64;
        let mut next = || {
            x = (x * 9301.0 + 0.4927).fract();
            2.0 * x - 1.0
        };
        for _ in 0..10_000 {
            let w = 0.01 + next().abs();
            let a = (1.0, next(), 10.0 * next());
            let b = (1.0 + w, next(), 10.0 * next());
            let c = 0.5 * next();
            let exact = hermite_max_abs(a, b, c).1;
            // and H on a fine grid never exceeds it either
            let grid = (0..=200)
                .map(|j| (hermite(a, b, a.0 + w * j as f64 / 200.0).0 - c).abs())
                .fold(0.0, f64::max);
            let bound = hermite_abs_bound(a, b, c);
            assert!(bound >= exact * (1.0 - 1e-12) && bound >= grid * (1.0 - 1e-12), "{a:?} {b:?} {c}");
        }
        // reached: zero end values, slopes w·h10's and h11's extremes (s = 1/3 and 2/3 of the
        // same sign add up at neither, so take one slope at a time)
        let (a, b) = ((0.0, 0.0, 1.0), (1.0, 0.0, 0.0));
        assert!((hermite_max_abs(a, b, 0.0).1 - hermite_abs_bound(a, b, 0.0)).abs() < 1e-15);
    }

    /// q(t) = sin(ω t) with its frequency known.
    struct KnownSine(f64, u64);
    impl Probe for KnownSine {
        fn at(&mut self, t: f64) -> [f64; 3] {
            self.1 += 1;
            let (s, c) = (self.0 * t).sin_cos();
            [s, self.0 * c, -self.0 * self.0 * s]
        }
        fn frequency(&self) -> f64 {
            self.0
        }
    }

    #[test]
    fn a_root_is_located_to_round_off_in_a_few_probes() {
        // sin(ω t) = θ on the rising side, from the ends of a step around it, t far from zero
        // (its rounding is then coarse) and near it
        for (w, theta, t0) in [(80.0f64, 0.3f64, 20.0f64), (3.0, -0.7, 0.001), (150.0, 0.95, 41.0)] {
            let k = 2.0 * std::f64::consts::PI / w;
            let base = (t0 / k).floor() * k;
            let exact = base + theta.asin() / w;
            let knot = |t: f64| (t, (w * t).sin(), w * (w * t).cos());
            let (lo, hi) = (knot(exact - 0.2 / w), knot(exact + 0.15 / w));
            let mut known = KnownSine(w, 0);
            let r = root(&mut known, 1.0, theta, lo, hi);
            let mut unknown = Fn3(|t: f64| [(w * t).sin(), w * (w * t).cos(), -w * w * (w * t).sin()], 0);
            let r_full = root(&mut unknown, 1.0, theta, lo, hi);
            assert!((r - exact).abs() <= 8.0 * f64::EPSILON * exact.abs(), "{r} vs {exact}");
            assert!(
                (r - r_full).abs() <= 8.0 * f64::EPSILON * exact.abs(),
                "{r} vs {r_full} (to the last step)"
            );
            assert!(
                known.1 <= unknown.1 && known.1 <= 4,
                "{} probes (to the last step: {})",
                known.1,
                unknown.1
            );
        }
        // a grazing crossing: sin(ω t) = 1 − g just below a maximum, where e' → 0 and e''/e' ≫ Ω
        // (the early stop must not take a step's end there for the root)
        for (w, g) in [(100.0f64, 1e-6f64), (1000.0, 1e-8), (10.0, 1e-12)] {
            let k = 2.0 * std::f64::consts::PI / w;
            let peak_t = ((20.0 / k).floor() + 0.25) * k;
            let knot = |t: f64| (t, (w * t).sin(), w * (w * t).cos());
            let (lo, hi) = (knot(peak_t - 1.0 / w), knot(peak_t));
            let mut known = KnownSine(w, 0);
            let r = root(&mut known, 1.0, 1.0 - g, lo, hi);
            let mut unknown = Fn3(|t: f64| [(w * t).sin(), w * (w * t).cos(), -w * w * (w * t).sin()], 0);
            let r_full = root(&mut unknown, 1.0, 1.0 - g, lo, hi);
            let ulps = (r - r_full).abs() / (f64::EPSILON * r.abs());
            assert!(
                ulps <= 4.0,
                "ω = {w}, g = {g}: the early stop's root {ulps} units of rounding from the full iteration's"
            );
        }
    }

    #[test]
    fn finds_the_first_crossing_even_when_the_ends_do_not_show_it() {
        // q = sin(10 t) on [0, 1]: crosses 0.9 first near asin(0.9)/10 though q(1) < 0.9
        let mut p = Fn3(|t: f64| [(10.0 * t).sin(), 10.0 * (10.0 * t).cos(), -100.0 * (10.0 * t).sin()], 0);
        let k = |t: f64| (t, (10.0 * t).sin(), 10.0 * (10.0 * t).cos());
        let r = first_up(&mut p, 1.0, 0.9, k(0.0), k(1.0), 1e4, 60).expect("crossing");
        assert!((r - 0.9f64.asin() / 10.0).abs() < 1e-15, "{r}");
        // downward crossing of −0.5 by σ = −1
        let r = first_up(&mut p, -1.0, 0.5, k(0.0), k(1.0), 1e4, 60).expect("crossing");
        assert!((r - (std::f64::consts::PI + 0.5f64.asin()) / 10.0).abs() < 1e-14, "{r}");
        // never reaching 1.5
        assert!(first_up(&mut p, 1.0, 1.5, k(0.0), k(1.0), 1e4, 60).is_none());
    }

    #[test]
    fn finds_the_largest_value_between_the_ends() {
        let f = |t: f64| (3.0 * t).sin() * (-t).exp();
        let df = |t: f64| (-t).exp() * (3.0 * (3.0 * t).cos() - (3.0 * t).sin());
        let mut p2 = Fn3(move |t: f64| [f(t), df(t), 0.0], 0);
        let k = |t: f64| (t, f(t), df(t));
        // true maximum at tan(3t) = 3; |f⁗| ≤ |−1 + 3i|⁴ = 100
        let t_star = 3f64.atan() / 3.0;
        let (t, v) = max_abs(&mut p2, 0.0, k(0.0), k(1.0), 100.0, 0.0, 60).expect("max");
        assert!((v - f(t_star)).abs() <= PEAK_TOL * v, "{v} vs {}", f(t_star));
        assert!(p2.1 < 40, "{} probes", p2.1);
        assert!((t - t_star).abs() < 1e-6, "{t}");
        assert!(max_abs(&mut p2, 0.0, k(0.0), k(1.0), 300.0, 0.7, 60).is_none());
    }
}
