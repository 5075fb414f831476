//! Series and colours for panels: thinning long series for drawing, axis spans, and the
//! colours shared by every figure.

use plotters::style::RGBColor;

/// At most about `max` points of a series sampled in x order, keeping each bucket's smallest
/// and largest y (in order), so peaks survive the thinning.
pub(crate) fn thin_minmax(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    let n = points.len();
    let buckets = (max / 2).max(1);
    if n <= max {
        return points.to_vec();
    }
    let mut out = Vec::with_capacity(2 * buckets + 2);
    for b in 0..buckets {
        let (i0, i1) = (b * n / buckets, ((b + 1) * n / buckets).min(n));
        if i0 >= i1 {
            continue;
        }
        let chunk = &points[i0..i1];
        let (mut lo, mut hi) = (0, 0);
        for (k, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = k;
            }
            if p.1 > chunk[hi].1 {
                hi = k;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    if out.last() != points.last() {
        out.push(points[n - 1]);
    }
    out
}

/// At most about `max` points of a parametric curve (a hysteresis loop): every k-th point plus
/// every turning point of x or y, so corners and loop tips survive.
pub(crate) fn thin_path(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    let n = points.len();
    if n <= max {
        return points.to_vec();
    }
    let turning = |i: usize| {
        let (a, b, c) = (points[i - 1], points[i], points[i + 1]);
        (b.0 - a.0) * (c.0 - b.0) < 0.0 || (b.1 - a.1) * (c.1 - b.1) < 0.0
    };
    let turns = (1..n - 1).filter(|&i| turning(i)).count();
    let stride = n.div_ceil(max.saturating_sub(turns).max(max / 4).max(1));
    (0..n).filter(|&i| i == 0 || i == n - 1 || i % stride == 0 || turning(i)).map(|i| points[i]).collect()
}

/// A range covering `values` with a margin; `(lo, hi)` if there are none.
pub(crate) fn span(values: impl IntoIterator<Item = f64>, pad: f64, fallback: (f64, f64)) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return fallback;
    }
    if hi - lo < 1e-12 * hi.abs().max(1e-12) {
        let d = hi.abs().max(1e-3) * 0.1;
        return (lo - d, hi + d);
    }
    let d = (hi - lo) * pad;
    (lo - d, hi + d)
}

/// Colours of a sequence (τ): dark blue to yellow-green along viridis, stopping before its
/// pale end so every curve reads on white.
pub(crate) fn sequential(i: usize, n: usize) -> RGBColor {
    const STOPS: [(u8, u8, u8); 6] =
        [(68, 1, 84), (65, 68, 135), (42, 120, 142), (34, 168, 132), (122, 209, 81), (200, 200, 30)];
    let t = if n <= 1 { 0.0 } else { i as f64 / (n - 1) as f64 } * (STOPS.len() - 1) as f64;
    let k = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - k as f64;
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Colour of a model, the same in every figure.
pub(crate) fn model_color(model: &str) -> RGBColor {
    match model {
        "friction_only" => RGBColor(230, 120, 20),
        "damper_assembly" => RGBColor(31, 100, 180),
        "elasto_plastic" => RGBColor(40, 150, 50),
        "coulomb" => RGBColor(148, 80, 180),
        _ => RGBColor(90, 90, 90),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_peaks_and_bounds_the_count() {
        let pts: Vec<_> =
            (0..10_000).map(|i| (i as f64, if i == 4321 { 9.0 } else { (i % 7) as f64 })).collect();
        let t = thin_minmax(&pts, 2000);
        assert!(t.len() <= 2002, "{}", t.len());
        assert!(t.contains(&(4321.0, 9.0)));
        let loop_: Vec<_> = (0..8000).map(|i| ((i as f64 * 0.01).sin(), (i as f64 * 0.01).cos())).collect();
        let t = thin_path(&loop_, 2000);
        assert!(t.len() <= 2100 && t.len() > 500, "{}", t.len());
    }
}
