//! Elementary functions the kernels call in their inner loops, where the C library's are a
//! measurable part of a run (the measurements: `docs/performance.md`): one place for them.

/// (sin θ, cos θ) to within 2 ulp of 1 for |θ| < 2²⁰·π/2 (a million radians: 160 000 forcing
/// cycles), inlined and branch-free: the integrators evaluate the harmonic force at every stage,
/// the exact building integrator e^{λτ} at every probe, and the C library's `sincos` was 18 %
/// of a frequency-response run (this one takes three quarters of its time). θ is reduced by the
/// nearest multiple n of π/2, with π/2 split in three parts (Cody & Waite; the first two have 33
/// significant bits, so n times each is exact), and sin and cos of the remainder |r| ≤ π/4 are
/// Taylor polynomials to r¹⁵ and r¹⁶ (truncation below 5e-17), in Estrin's scheme for a short
/// dependency chain.
#[inline]
pub fn sin_cos(theta: f64) -> (f64, f64) {
    const PIO2_1: f64 = 1.570_796_326_734_125_6;
    const PIO2_2: f64 = 6.077_100_506_303_966e-11;
    const PIO2_3: f64 = 2.022_266_248_795_950_6e-21;
    // 1.5·2⁵²: adding and subtracting it rounds to the nearest integer (|x| < 2⁵¹)
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let n = (theta * std::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let r = ((theta - n * PIO2_1) - n * PIO2_2) - n * PIO2_3;
    let z = r * r;
    let (z2, z4) = (z * z, z * z * z * z);
    // sin r = r + r z S(z), cos r = 1 + z C(z)
    let sp = (-1.0 / 6.0 + z * (1.0 / 120.0))
        + z2 * (-1.0 / 5_040.0 + z * (1.0 / 362_880.0))
        + z4 * ((-1.0 / 39_916_800.0 + z * (1.0 / 6_227_020_800.0)) + z2 * (-1.0 / 1_307_674_368_000.0));
    let cp = (-0.5 + z * (1.0 / 24.0))
        + z2 * (-1.0 / 720.0 + z * (1.0 / 40_320.0))
        + z4 * ((-1.0 / 3_628_800.0 + z * (1.0 / 479_001_600.0))
            + z2 * (-1.0 / 87_178_291_200.0 + z * (1.0 / 20_922_789_888_000.0)));
    let (s, c) = (r + r * z * sp, 1.0 + z * cp);
    // θ = n·π/2 + r: rotate (sin r, cos r) by n quarter turns
    match (n as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_harmonic_sine_and_cosine_agree_with_the_library_to_round_off() {
        let (mut worst, mut theta) = (0.0f64, -7.0);
        while theta < 1.0e6 {
            let (s, c) = super::sin_cos(theta);
            worst = worst.max((s - theta.sin()).abs()).max((c - theta.cos()).abs());
            theta += if theta < 100.0 { 0.000_37 } else { 0.731 };
        }
        assert!(worst <= 4.5e-16, "worst absolute difference {worst:e}");
        assert_eq!(super::sin_cos(0.0), (0.0, 1.0));
    }
}
