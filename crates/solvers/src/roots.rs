//! Bracketing root finders to round-off in t, for locating events: Newton's method kept inside
//! the bracket, for event functions with an analytic derivative (the exact integrators), and
//! the Illinois variant of regula falsi (a velocity zero on a dense output, a Coulomb
//! breakaway).

/// A root of `f` in [a, b] given `f(a) = fa`, `f(b) = fb` of opposite signs (or one zero), by
/// Newton's method from `guess` on `fd(t) = (f, f')`, kept inside the shrinking bracket (a
/// bisection where a Newton step would leave it), to round-off in t. The exact integrators'
/// events have analytic derivatives (velocity for a yield, acceleration for a velocity zero)
/// and a cubic Hermite guess good to ~1e-4 of the step: two or three iterations where regula
/// falsi takes ten to twenty, each a closed-form evaluation with an exp and a sin_cos.
pub(crate) fn find_root_newton(
    fd: impl Fn(f64) -> (f64, f64),
    (a, b): (f64, f64),
    (fa, fb): (f64, f64),
    guess: f64,
) -> f64 {
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    // (a, b) ascending from here; f has the sign it has at a on [a, root)
    let (mut a, mut b, neg_at_a) = if a <= b { (a, b, fa < 0.0) } else { (b, a, fb < 0.0) };
    let mut x = if guess > a && guess < b { guess } else { 0.5 * (a + b) };
    for _ in 0..100 {
        let (fx, dfx) = fd(x);
        if fx == 0.0 {
            return x;
        }
        if (fx < 0.0) == neg_at_a {
            a = x;
        } else {
            b = x;
        }
        if b - a <= 4.0 * f64::EPSILON * a.abs().max(b.abs()).max(1e-300) {
            return x;
        }
        let step = fx / dfx;
        let next = x - step;
        if step.abs() <= 2.0 * f64::EPSILON * x.abs().max(1e-300) {
            // converged: the Newton correction is below round-off
            return if next >= a && next <= b { next } else { x };
        }
        x = if step.is_finite() && next > a && next < b { next } else { 0.5 * (a + b) };
    }
    x
}

/// A root of `f` in [a, b] given `f(a) = fa`, `f(b) = fb` of opposite signs (or one zero), by
/// the Illinois variant of regula falsi with a bisection safeguard, to round-off in t.
pub(crate) fn find_root(f: impl Fn(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64) -> f64 {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let mut side = 0i8;
    for it in 0..200 {
        let width = b - a;
        if width.abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs()).max(1e-300) {
            break;
        }
        let mut x = (a * fb - b * fa) / (fb - fa);
        // safeguard: keep strictly inside, bisect every few iterations
        if !(x > a.min(b) && x < a.max(b)) || it % 8 == 7 {
            x = 0.5 * (a + b);
        }
        let fx = f(x);
        if fx == 0.0 {
            return x;
        }
        if (fx > 0.0) == (fb > 0.0) {
            b = x;
            fb = fx;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = x;
            fa = fx;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    if fa.abs() < fb.abs() { a } else { b }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn root_finder_reaches_round_off() {
        let r = find_root(|x| x * x - 2.0, 0.0, 2.0, -2.0, 2.0);
        assert!((r - 2f64.sqrt()).abs() < 4e-16, "{r}");
        let r = find_root(|x: f64| x.cos() - x, 0.0, 1.0, 1.0, 1f64.cos() - 1.0);
        assert!((r.cos() - r).abs() < 1e-15);
    }

    #[test]
    fn newton_root_finder_reaches_round_off_and_stays_in_the_bracket() {
        let f = |x: f64| (x * x - 2.0, 2.0 * x);
        for guess in [1.4, 0.1, 5.0, f64::NAN] {
            let r = find_root_newton(f, (0.0, 2.0), (-2.0, 2.0), guess);
            assert!((r - 2f64.sqrt()).abs() < 4e-16, "guess {guess}: {r}");
        }
        // reversed bracket and a flat derivative at the start: bisection takes over
        let g = |x: f64| (x.cos() - x, -x.sin() - 1.0);
        let r = find_root_newton(g, (1.0, 0.0), (1f64.cos() - 1.0, 1.0), 0.9);
        assert!((r.cos() - r).abs() < 1e-15, "{r}");
        let h = |x: f64| ((x - 0.3).powi(3), 3.0 * (x - 0.3).powi(2)); // a triple root
        let r = find_root_newton(h, (0.0, 1.0), (-0.027, 0.343), 0.3 + 1e-3);
        assert!((r - 0.3).abs() < 1e-5, "{r}");
    }
}
