//! The bare frame's modes and Rayleigh damping against closed forms and a second eigen-method
//! (Sturm-sequence bisection on the tridiagonal M^{-1/2} K M^{-1/2}, independent of faer).

use frames::{Building, FrameError};
use std::f64::consts::PI;

/// The eigenvalues of the symmetric tridiagonal (diag a, off-diagonal b) by Sturm-sequence
/// bisection: the number of negative pivots of T − xI is the number of eigenvalues below x.
fn sturm_eigenvalues(a: &[f64], b: &[f64]) -> Vec<f64> {
    let n = a.len();
    let below = |x: f64| {
        let mut count = 0;
        let mut d = 1.0;
        for i in 0..n {
            let off = if i > 0 { b[i - 1] * b[i - 1] } else { 0.0 };
            d = a[i] - x - if i > 0 { off / d } else { 0.0 };
            if d == 0.0 {
                d = -1e-300;
            }
            if d < 0.0 {
                count += 1;
            }
        }
        count
    };
    // Gershgorin bounds
    let hi = (0..n)
        .map(|i| a[i] + if i > 0 { b[i - 1].abs() } else { 0.0 } + if i + 1 < n { b[i].abs() } else { 0.0 })
        .fold(0.0f64, f64::max);
    (0..n)
        .map(|j| {
            let (mut lo, mut up) = (0.0, hi);
            for _ in 0..200 {
                let mid = 0.5 * (lo + up);
                if mid <= lo || mid >= up {
                    break;
                }
                if below(mid) > j { up = mid } else { lo = mid }
            }
            0.5 * (lo + up)
        })
        .collect()
}

fn tridiagonal(m: &[f64], k: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = m.len();
    let a = (0..n).map(|i| (k[i] + if i + 1 < n { k[i + 1] } else { 0.0 }) / m[i]).collect();
    let b = (0..n - 1).map(|i| -k[i + 1] / (m[i] * m[i + 1]).sqrt()).collect();
    (a, b)
}

#[test]
fn uniform_building_has_the_closed_form_frequencies_and_shapes() {
    for n in [1usize, 2, 3, 10, 30] {
        let (m, k) = (2.5e5, 3.0e8);
        let b = Building::new(&vec![m; n], &vec![k; n], 0.05, (1, n.min(2))).expect("building");
        let modes = b.modes();
        let mut worst = (0.0f64, 0.0f64);
        for j in 0..n {
            let omega = 2.0 * (k / m).sqrt() * (((2 * j + 1) as f64) * PI / (2.0 * (2 * n + 1) as f64)).sin();
            worst.0 = worst.0.max((modes.omega_rad_s[j] - omega).abs() / omega);
            assert!((modes.period_s[j] - 2.0 * PI / omega).abs() <= 1e-12 * modes.period_s[j]);
            // φ_i ∝ sin(i (2j+1) π / (2N+1)), mass-normalised, roof positive
            let raw: Vec<f64> =
                (1..=n).map(|i| (i as f64 * ((2 * j + 1) as f64) * PI / (2 * n + 1) as f64).sin()).collect();
            let norm = (raw.iter().map(|x| m * x * x).sum::<f64>()).sqrt() * raw[n - 1].signum();
            for i in 0..n {
                worst.1 = worst.1.max((modes.shapes[j][i] - raw[i] / norm).abs() * m.sqrt());
            }
        }
        eprintln!("N = {n}: ω rel {:.1e}, shape {:.1e}", worst.0, worst.1);
        assert!(worst.0 < 1e-13 && worst.1 < 1e-12, "N = {n}: {worst:?}");
        assert!(modes.period_s.windows(2).all(|w| w[0] > w[1]), "longest first");
    }
}

#[test]
fn non_uniform_modes_agree_with_sturm_bisection_and_satisfy_the_eigenproblem() {
    let m = [3.1e5, 2.9e5, 2.7e5, 2.2e5, 1.9e5, 1.5e5, 1.1e5];
    let k = [5.0e8, 4.4e8, 4.1e8, 3.3e8, 2.6e8, 1.8e8, 1.2e8];
    let b = Building::new(&m, &k, 0.03, (1, 3)).expect("building");
    let (a, off) = tridiagonal(&m, &k);
    let reference = sturm_eigenvalues(&a, &off);
    let modes = b.modes();
    let kmat = b.stiffness_matrix();
    for j in 0..m.len() {
        let w2 = modes.omega_rad_s[j].powi(2);
        let rel = (w2 - reference[j]).abs() / reference[j];
        assert!(rel < 1e-13, "mode {}: {w2} vs {} ({rel:e})", j + 1, reference[j]);
        // K φ = ω² M φ and φᵀ M φ = 1
        let phi = &modes.shapes[j];
        let scale: f64 = (0..m.len()).map(|i| (m[i] * w2 * phi[i]).abs()).fold(0.0, f64::max);
        for i in 0..m.len() {
            let kphi: f64 = (0..m.len()).map(|l| kmat[(i, l)] * phi[l]).sum();
            assert!(
                (kphi - w2 * m[i] * phi[i]).abs() < 1e-12 * scale,
                "residual mode {} floor {}",
                j + 1,
                i + 1
            );
        }
        let gm: f64 = (0..m.len()).map(|i| m[i] * phi[i] * phi[i]).sum();
        assert!((gm - 1.0).abs() < 1e-13);
        // Γ from its definition
        let gamma: f64 = (0..m.len()).map(|i| m[i] * phi[i]).sum::<f64>() / gm;
        assert!((gamma - modes.participation[j]).abs() < 1e-12 * gamma.abs().max(1e-3));
    }
    let total: f64 = modes.effective_mass_kg.iter().sum();
    assert!((total - m.iter().sum::<f64>()).abs() < 1e-12 * total, "effective masses sum to Σm: {total}");
}

#[test]
fn rayleigh_damping_is_exactly_xi_at_its_two_modes() {
    let m = [1.0, 1.2, 0.9, 0.8, 1.1];
    let k = [900.0, 800.0, 700.0, 600.0, 500.0];
    for (p, q) in [(1, 2), (1, 3), (2, 5), (1, 1), (4, 4)] {
        for xi in [0.02, 0.05, 0.2] {
            let b = Building::new(&m, &k, xi, (p, q)).expect("building");
            let w = &b.modes().omega_rad_s;
            // the ratio mode p has under C, from φᵀ C φ / (2 ω φᵀ M φ) with C assembled
            let c = b.damping_matrix();
            for mode in [p, q] {
                let phi = &b.modes().shapes[mode - 1];
                let cphi: f64 =
                    (0..5).map(|i| (0..5).map(|j| phi[i] * c[(i, j)] * phi[j]).sum::<f64>()).sum();
                let ratio = cphi / (2.0 * w[mode - 1]);
                assert!((ratio - xi).abs() < 1e-12, "({p}, {q}) ξ = {xi}: mode {mode} has {ratio}");
                assert!((b.damping_ratio_at(w[mode - 1]) - xi).abs() < 1e-12);
            }
            // and C is classical: off-diagonal modal terms vanish
            let phi1 = &b.modes().shapes[0];
            let phi2 = &b.modes().shapes[1];
            let off: f64 = (0..5).map(|i| (0..5).map(|j| phi1[i] * c[(i, j)] * phi2[j]).sum::<f64>()).sum();
            assert!(off.abs() < 1e-12 * w[4]);
        }
    }
}

#[test]
fn bad_buildings_are_refused_with_the_input_named() {
    assert!(matches!(Building::new(&[], &[], 0.05, (1, 1)), Err(FrameError::NoStoreys)));
    let e = Building::new(&[1.0, 1.0], &[1.0], 0.05, (1, 2)).err();
    assert!(
        matches!(e, Some(FrameError::LengthMismatch { what: "stiffness_n_per_m", got: 1, storeys: 2 })),
        "{e:?}"
    );
    let e = Building::new(&[1.0, -1.0], &[1.0, 1.0], 0.05, (1, 2)).err();
    assert!(matches!(e, Some(FrameError::OutOfRange { name: "mass_kg", storey: Some(2), .. })), "{e:?}");
    let msg = e.map(|e| e.to_string()).unwrap_or_default();
    assert!(msg.contains("mass_kg of storey 2 = -1"), "{msg}");
    let e = Building::new(&[1.0, 1.0], &[1.0, 0.0], 0.05, (1, 2)).err();
    assert!(matches!(e, Some(FrameError::OutOfRange { name: "stiffness_n_per_m", storey: Some(2), .. })));
    let e = Building::new(&[1.0, 1.0], &[1.0, f64::NAN], 0.05, (1, 2)).err();
    assert!(matches!(e, Some(FrameError::OutOfRange { name: "stiffness_n_per_m", .. })));
    let e = Building::new(&[1.0, 1.0], &[1.0, 1.0], 0.05, (1, 3)).err();
    assert!(matches!(e, Some(FrameError::ModeAboveN { mode: 3, storeys: 2 })), "{e:?}");
    let e = Building::new(&[1.0, 1.0], &[1.0, 1.0], 0.05, (0, 1)).err();
    assert!(matches!(e, Some(FrameError::ModeAboveN { mode: 0, .. })));
    for xi in [0.0, 1.0, -0.1, f64::NAN] {
        let e = Building::new(&[1.0], &[1.0], xi, (1, 1)).err();
        assert!(matches!(e, Some(FrameError::OutOfRange { name: "xi", .. })), "ξ = {xi}: {e:?}");
    }
}

#[test]
fn a_building_scaled_to_a_fundamental_period_has_it() {
    let b = Building::with_fundamental_period(&[1.0; 10], &[1.0; 10], 1.2, 0.05, (1, 2)).expect("building");
    assert!((b.modes().period_s[0] - 1.2).abs() < 1e-13);
}
