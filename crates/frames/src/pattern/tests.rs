//! A pattern's tables against direct sums and identities: the folded tables, the bounds, the
//! viscous potential against the energy it stands for and its ramp jump's expansion.

use super::*;
use crate::building::Building;

/// A 3-storey pattern, damping ξ at modes 1 and 2, modes by `solver`: with `braced`, the
/// lowest and the top storey stuck (braces of 0.7 k), else the bare frame.
fn pattern(xi: f64, braced: bool, solver: PatternEigensolver) -> Pattern {
    let b = Building::with_fundamental_period(&[2.0e5, 1.5e5, 1.0e5], &[1.0, 0.8, 0.6], 0.5, xi, (1, 2))
        .unwrap_or_else(|e| panic!("{e}"));
    let kb: Vec<f64> = (0..3).map(|i| if braced && i != 1 { 0.7 * b.stiffness()[i] } else { 0.0 }).collect();
    Pattern::new(b.mass(), &b.stiffness_matrix(), &b.damping_matrix(), &kb, None, solver, None)
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_ramps_jump_in_the_viscous_potential_is_its_quadratic_expansion() {
    // Q(z + δ) − Q(z) = 2 Re zᵀG δ + Q(δ), and the jump's constants q11, q12, q22 are Q's
    // values: what `change_forcing` adds to the open viscous work without evaluating Q
    for (xi, braced, solver) in [
        (0.05, true, PatternEigensolver::Structured),
        (0.05, true, PatternEigensolver::General),
        (0.9, false, PatternEigensolver::General),
        (0.9, true, PatternEigensolver::Structured),
    ] {
        let p = pattern(xi, braced, solver);
        let m2 = p.m2();
        let amplitudes = |y: &[f64]| -> Vec<c64> {
            let mut z: Vec<c64> = (0..m2).map(|k| (0..m2).map(|j| p.vinv[k * m2 + j] * y[j]).sum()).collect();
            if p.conj_pairs {
                for j in 0..p.n {
                    z[2 * j + 1] = z[2 * j].conj();
                }
            }
            z
        };
        let y1: Vec<f64> = (0..m2).map(|j| 0.3 - 0.17 * j as f64 + 0.05 * (j * j) as f64).collect();
        let y2: Vec<f64> = (0..m2).map(|j| (1.3 * j as f64).sin()).collect();
        let (z, d) = (amplitudes(&y1), amplitudes(&y2));
        let q = |v: &[c64]| p.viscous_potential(v);
        let sum: Vec<c64> = z.iter().zip(&d).map(|(a, b)| a + b).collect();
        let cross: f64 = z.iter().zip(&p.viscous.apply(&d)).map(|(a, b)| (a * b).re).sum();
        let (jump, expansion) = (q(&sum) - q(&z), 2.0 * cross + q(&d));
        let scale = q(&z).abs().max(q(&d).abs());
        assert!((jump - expansion).abs() <= 1e-10 * scale, "ξ = {xi}, {solver:?}: {jump} vs {expansion}");
        let w12: Vec<c64> = p.w1.iter().zip(&p.w2).map(|(a, b)| a + b).collect();
        let q12 = 0.5 * (q(&w12) - q(&p.w1) - q(&p.w2));
        let s = q(&p.w1).abs().max(q(&p.w2).abs());
        assert!((p.q11 - q(&p.w1)).abs() <= 1e-10 * s, "q11 {} vs {}", p.q11, q(&p.w1));
        assert!((p.q22 - q(&p.w2)).abs() <= 1e-10 * s, "q22 {} vs {}", p.q22, q(&p.w2));
        assert!((p.q12 - q12).abs() <= 1e-10 * s, "q12 {} vs {q12}", p.q12);
    }
}

#[test]
fn the_folded_tables_give_the_direct_sums() {
    let cases = [
        (0.05, true, PatternEigensolver::Structured, true),
        (0.05, true, PatternEigensolver::General, true),
        // the bare frame's third mode is overdamped at ξ = 0.9 (ξ₃ ≈ 1.2): no conjugate pairs,
        // every mode on its own
        (0.9, false, PatternEigensolver::General, false),
    ];
    for (xi, braced, solver, paired) in cases {
        let p = pattern(xi, braced, solver);
        let (n, m2) = (p.n, p.m2());
        assert_eq!(p.conj_pairs, paired, "ξ = {xi}, {solver:?}");
        // the amplitudes of a real state
        let y: Vec<f64> = (0..m2).map(|j| 0.3 - 0.17 * j as f64 + 0.05 * (j * j) as f64).collect();
        let z: Vec<c64> = (0..m2).map(|k| (0..m2).map(|j| p.vinv[k * m2 + j] * y[j]).sum()).collect();
        if paired {
            assert!((0..n).all(|j| z[2 * j + 1] == z[2 * j].conj()), "z not paired, ξ = {xi}, {solver:?}");
        }
        // u = Re V_u z over every mode, and V V⁻¹ y = y
        let (mut u, mut v) = (vec![0.0; n], vec![0.0; n]);
        p.free_motion(&z, &mut u, &mut v);
        let scale = y.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for i in 0..n {
            let direct: f64 = (0..m2).map(|k| (p.vu[i * m2 + k] * z[k]).re).sum();
            assert!((u[i] - direct).abs() <= 1e-13 * scale, "u_{i}: {} vs {direct}", u[i]);
            assert!((u[i] - y[i]).abs() <= 1e-10 * scale, "u_{i}: {} vs y {}", u[i], y[i]);
            assert!((v[i] - y[n + i]).abs() <= 1e-10 * scale, "v_{i}: {} vs y {}", v[i], y[n + i]);
        }
        // the bounds: Σ_k |row_k| |λ_k|ʲ |z_k| over every mode, whichever way the tables sum
        let mut zabs = vec![0.0; p.bound_width];
        p.group_moduli(&z, &mut zabs);
        let modulus = |row: &[c64]| -> Vec<f64> { row.iter().map(|x| x.norm()).collect() };
        let direct = |row: &[f64], power: i32| -> f64 {
            (0..m2).map(|k| row[k] * p.lam_abs[k].powi(power) * z[k].norm()).sum()
        };
        let mut peak = vec![0.0; 2 * n + 2];
        p.fourth_bounds(&zabs, &mut peak);
        for i in 0..n {
            let by_storey = p.storey_drift_bounds(&zabs, i);
            for (j, b) in by_storey.iter().enumerate() {
                let d = direct(&modulus(&p.dd[i * m2..(i + 1) * m2]), j as i32);
                assert!((b - d).abs() <= 1e-13 * d, "storey {i}, order {j}: {b} vs {d}");
            }
            assert!(
                (peak[i] - by_storey[4]).abs() <= 1e-13 * by_storey[4],
                "storey {i}: the two sums differ"
            );
            let d = direct(&modulus(&p.vu[i * m2..(i + 1) * m2]), 6);
            assert!((peak[n + i] - d).abs() <= 1e-13 * d, "floor {i}: {} vs {d}", peak[n + i]);
        }
        // the viscous potential: all the free motion's energy is dissipated in the end, so
        // Q(z) = ∫₀^∞ −u̇ᵀCu̇ … = −(½ u̇ᵀMu̇ + ½ uᵀK_S u) of the state it stands for (here y)
        let mass = [2.0e5, 1.5e5, 1.0e5];
        let ks_u = |i: usize| {
            p.ks_diag[i] * y[i]
                + if i > 0 { p.ks_off[i - 1] * y[i - 1] } else { 0.0 }
                + if i + 1 < n { p.ks_off[i] * y[i + 1] } else { 0.0 }
        };
        let energy: f64 = (0..n).map(|i| 0.5 * mass[i] * y[n + i] * y[n + i] + 0.5 * y[i] * ks_u(i)).sum();
        let q = p.viscous_potential(&z);
        assert!(
            (q + energy).abs() <= 1e-10 * energy,
            "ξ = {xi}, {solver:?}: Q = {q} against −E = {}",
            -energy
        );
        let base = direct(&modulus(&p.r), 6);
        let roof = direct(&modulus(&p.vu[(n - 1) * m2..]), 4);
        assert!((peak[2 * n] - base).abs() <= 1e-13 * base, "base shear: {} vs {base}", peak[2 * n]);
        assert!((peak[2 * n + 1] - roof).abs() <= 1e-13 * roof, "roof: {} vs {roof}", peak[2 * n + 1]);
    }
}
