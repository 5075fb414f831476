//! The structured solver against faer's general one and the closed forms: eigenvalues,
//! A V = V Λ with V⁻¹ V = I, backward errors, one storey, overdamped modes.

use super::*;
use faer::Mat;

/// A building's pattern: masses, storey springs, braces stuck where `kb > 0`, Rayleigh C.
struct Case {
    mass: Vec<f64>,
    c_diag: Vec<f64>,
    c_off: Vec<f64>,
    k_diag: Vec<f64>,
    k_off: Vec<f64>,
}

fn chain(k: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = k.len();
    let diag = (0..n).map(|i| k[i] + if i + 1 < n { k[i + 1] } else { 0.0 }).collect();
    let off = (1..n).map(|i| -k[i]).collect();
    (diag, off)
}

fn case(mass: &[f64], k: &[f64], kb: &[f64], a0: f64, a1: f64) -> Case {
    let (kd, ko) = chain(k);
    let ks: Vec<f64> = k.iter().zip(kb).map(|(a, b)| a + b).collect();
    let (k_diag, k_off) = chain(&ks);
    Case {
        mass: mass.to_vec(),
        c_diag: (0..mass.len()).map(|i| a0 * mass[i] + a1 * kd[i]).collect(),
        c_off: ko.iter().map(|x| a1 * x).collect(),
        k_diag,
        k_off,
    }
}

impl Case {
    fn qep(&self) -> TridiagonalQep<'_> {
        TridiagonalQep {
            mass: &self.mass,
            c_diag: &self.c_diag,
            c_off: &self.c_off,
            k_diag: &self.k_diag,
            k_off: &self.k_off,
        }
    }

    /// The first-order matrix A = [[0, I], [−M⁻¹K_S, −M⁻¹C]], dense.
    fn state_matrix(&self) -> Mat<f64> {
        let n = self.mass.len();
        let tri = |d: &[f64], o: &[f64], i: usize, j: usize| {
            if i == j {
                d[i]
            } else if i == j + 1 {
                o[j]
            } else if j == i + 1 {
                o[i]
            } else {
                0.0
            }
        };
        Mat::from_fn(2 * n, 2 * n, |i, j| {
            if i < n {
                if j == i + n { 1.0 } else { 0.0 }
            } else {
                let r = i - n;
                if j < n {
                    -tri(&self.k_diag, &self.k_off, r, j) / self.mass[r]
                } else {
                    -tri(&self.c_diag, &self.c_off, r, j - n) / self.mass[r]
                }
            }
        })
    }
}

/// A small deterministic generator (no dependency for a handful of numbers).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn random_case(rng: &mut Lcg, n: usize) -> Case {
    let mass: Vec<f64> = (0..n).map(|_| 1.0e4 * (0.5 + rng.next())).collect();
    let k: Vec<f64> = (0..n).map(|_| 1.0e7 * (0.3 + rng.next())).collect();
    let kb: Vec<f64> = (0..n).map(|i| if rng.next() < 0.5 { k[i] * 3.0 * rng.next() } else { 0.0 }).collect();
    // ξ ≈ 0.02–0.07 around the fundamental
    let w1 = (k.iter().fold(f64::MAX, |a, &b| a.min(b)) / mass.iter().sum::<f64>()).sqrt();
    let xi = 0.02 + 0.05 * rng.next();
    case(&mass, &k, &kb, xi * w1, xi / (4.0 * w1))
}

/// faer's general eigenvalues of A, the reference.
fn general_eigenvalues(c: &Case) -> Vec<c64> {
    c.state_matrix().eigenvalues().unwrap_or_else(|e| panic!("{e:?}"))
}

#[test]
fn eigenvalues_equal_the_general_solvers_to_round_off() {
    let mut rng = Lcg(7);
    for n in [1, 2, 3, 5, 10, 17, 30] {
        let mut worst_seen = 0.0f64;
        for _ in 0..6 {
            let c = random_case(&mut rng, n);
            let modes = c.qep().state_modes(None).unwrap_or_else(|| panic!("N = {n}: no structured modes"));
            let reference = general_eigenvalues(&c);
            let scale = reference.iter().fold(0.0f64, |a, z| a.max(z.norm()));
            // each reference eigenvalue has its own structured one within round-off (the
            // first-order matrix's eigenvalues carry ε‖A‖ times their condition)
            assert_eq!(modes.lam.len(), reference.len());
            let mut taken = vec![false; modes.lam.len()];
            for r in &reference {
                let (k, nearest) = modes
                    .lam
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| !taken[*k])
                    .map(|(k, z)| (k, (z - r).norm()))
                    .fold((usize::MAX, f64::MAX), |a, b| if b.1 < a.1 { b } else { a });
                assert!(nearest < 1e-11 * scale, "N = {n}: {r} has no match ({nearest:e})");
                taken[k] = true;
                worst_seen = worst_seen.max(nearest / scale);
            }
        }
        eprintln!("N = {n}: eigenvalues within {worst_seen:.1e} of the largest");
    }
}

#[test]
fn state_modes_satisfy_a_v_equals_v_lambda_and_v_inverse_inverts() {
    let mut rng = Lcg(11);
    for n in [1, 4, 10, 30] {
        let c = random_case(&mut rng, n);
        let m2 = 2 * n;
        let a = c.state_matrix();
        let modes = c.qep().state_modes(None).unwrap_or_else(|| panic!("N = {n}: no structured modes"));
        let v = Mat::from_fn(m2, m2, |i, j| modes.v[i * m2 + j]);
        let vinv = Mat::from_fn(m2, m2, |i, j| modes.vinv[i * m2 + j]);
        let ac = Mat::from_fn(m2, m2, |i, j| c64::new(a[(i, j)], 0.0));
        let av = &ac * &v;
        let anorm = (0..m2).map(|i| (0..m2).map(|j| a[(i, j)].abs()).sum::<f64>()).fold(0.0, f64::max);
        for k in 0..m2 {
            for i in 0..m2 {
                let r = av[(i, k)] - v[(i, k)] * modes.lam[k];
                assert!(r.norm() < 1e-12 * anorm, "N = {n}: residual {r} at ({i}, {k})");
            }
        }
        let prod = &vinv * &v;
        for i in 0..m2 {
            for j in 0..m2 {
                let want = if i == j { 1.0 } else { 0.0 };
                let err = (prod[(i, j)] - want).norm();
                assert!(err < 1e-12, "N = {n}: (V⁻¹V)[{i},{j}] off by {err:e}");
            }
        }
    }
}

#[test]
fn structured_eigenvalues_have_the_smaller_backward_error() {
    // min |Q(λ)x| / |x| at each structured eigenvalue and at the general solver's, by the
    // same two steps of inverse iteration at that λ, against |λ|² max m: ours are round-off
    // of the quadratic problem, the first-order matrix's carry its scaling
    let mut rng = Lcg(7);
    for n in [2, 10, 30] {
        let (mut ours, mut general) = (0.0f64, 0.0f64);
        for _ in 0..6 {
            let c = random_case(&mut rng, n);
            let q = c.qep();
            let modes = q.state_modes(None).unwrap_or_else(|| panic!("N = {n}: no structured modes"));
            let mut work = Work::new(&q);
            let mass = c.mass.iter().fold(0.0f64, |a, &b| a.max(b));
            let mut backward = |z: c64| {
                let mut x = vec![c64::new(0.0, 0.0); n];
                q.start_vector(&mut x);
                for _ in 0..2 {
                    q.inverse_step(z, &mut x, &mut work, q.term_scale(z))
                        .unwrap_or_else(|| panic!("N = {n}: no vector at {z}"));
                }
                q.residual(z, &x, &mut work) / (z.norm_sqr() * mass)
            };
            for r in general_eigenvalues(&c).iter().filter(|r| r.im > 0.0) {
                let near = |z: &&c64| (*z - r).norm();
                let mine = modes.lam.iter().min_by(|a, b| near(a).total_cmp(&near(b))).copied();
                let mine = mine.unwrap_or_else(|| panic!("no eigenvalues"));
                ours = ours.max(backward(mine));
                general = general.max(backward(*r));
            }
        }
        eprintln!("N = {n}: backward error {ours:.1e} (structured), {general:.1e} (general)");
        assert!(ours < 5e-13 && ours <= general, "N = {n}: {ours:e} against {general:e}");
    }
}

#[test]
fn one_storey_is_the_sdof_roots() {
    // m λ² + c λ + k = 0: λ = −ξω ± iω√(1 − ξ²)
    let (m, k, xi): (f64, f64, f64) = (2.0e4, 3.0e6, 0.05);
    let w = (k / m).sqrt();
    let c = case(&[m], &[k], &[0.0], 2.0 * xi * w, 0.0);
    let modes = c.qep().state_modes(None).unwrap_or_else(|| panic!("no structured modes"));
    let want = c64::new(-xi * w, w * (1.0 - xi * xi).sqrt());
    assert!((modes.lam[0] - want).norm() < 1e-14 * w, "{} vs {want}", modes.lam[0]);
}

#[test]
fn overdamped_modes_are_left_to_the_general_solver() {
    // ξ = 1.5 at the only mode: two real roots, which conjugate pairs cannot hold
    let (m, k) = (1.0, 100.0);
    let c = case(&[m], &[k], &[0.0], 2.0 * 1.5 * 10.0, 0.0);
    assert!(c.qep().state_modes(None).is_none());
    // a tall building whose stiffness-proportional damping overdamps its top modes
    let n = 30;
    let c = case(&vec![1.0; n], &vec![1.0e4; n], &vec![0.0; n], 0.1, 0.05);
    assert!(c.qep().state_modes(None).is_none());
}

/// A random building (as [`random_case`]) with braces `kb` from `braces(k)`, its bare frame's
/// [`BareStart`] (faer's modes of the unbraced chain and its damping matrix), and the braces.
fn braced(
    rng: &mut Lcg,
    n: usize,
    braces: &dyn Fn(&mut Lcg, &[f64]) -> Vec<f64>,
) -> (Case, BareStart, Vec<f64>) {
    let mass: Vec<f64> = (0..n).map(|_| 1.0e4 * (0.5 + rng.next())).collect();
    let k: Vec<f64> = (0..n).map(|_| 1.0e7 * (0.3 + rng.next())).collect();
    let kb = braces(rng, &k);
    let w1 = (k.iter().fold(f64::MAX, |a, &b| a.min(b)) / mass.iter().sum::<f64>()).sqrt();
    let xi = 0.02 + 0.05 * rng.next();
    let c = case(&mass, &k, &kb, xi * w1, xi / (4.0 * w1));
    let modes = crate::modes::Modes::of(&mass, &k).unwrap_or_else(|e| panic!("{e}"));
    let damping = Mat::from_fn(n, n, |i, j| match i.abs_diff(j) {
        0 => c.c_diag[i],
        1 => c.c_off[i.min(j)],
        _ => 0.0,
    });
    (c, BareStart::new(&modes, &damping), kb)
}

#[test]
fn the_bare_start_is_the_exact_roots_where_braces_are_in_proportion() {
    // braces γ²k on every storey (all stuck) or none: K_S = (1 + γ²)K keeps the bare shapes, and
    // C = a₀M + a₁K is then classical for K_S, so the start's λ = −ζω + iω√(1 − ζ²) are the roots
    let mut rng = Lcg(11);
    for n in [1, 3, 10] {
        for g2 in [0.0, 1.0, 2.5] {
            let (c, start, kb) = braced(&mut rng, n, &|_, k| k.iter().map(|x| g2 * x).collect());
            let mut roots = Vec::new();
            start.roots(&kb, &mut roots);
            let reference = general_eigenvalues(&c);
            let scale = reference.iter().fold(0.0f64, |a, z| a.max(z.norm()));
            for z in &roots {
                let nearest = reference.iter().map(|r| (r - z).norm()).fold(f64::MAX, f64::min);
                assert!(nearest < 1e-10 * scale, "N = {n}, γ² = {g2}: start {z} is {nearest:e} from a root");
            }
        }
    }
}

#[test]
fn the_modes_do_not_depend_on_where_the_roots_start() {
    // from the bare start, from the undamped one, and from a start the iteration cannot use
    // (every root at one point: it falls back to the undamped start)
    let mut rng = Lcg(5);
    let random_braces = |rng: &mut Lcg, k: &[f64]| -> Vec<f64> {
        k.iter().map(|x| if rng.next() < 0.5 { x * 3.0 * rng.next() } else { 0.0 }).collect()
    };
    for n in [2, 3, 10, 17, 30] {
        for _ in 0..4 {
            let (c, start, kb) = braced(&mut rng, n, &random_braces);
            let mut roots = Vec::new();
            start.roots(&kb, &mut roots);
            let q = c.qep();
            let reference = q.state_modes(None).unwrap_or_else(|| panic!("N = {n}: no modes"));
            let scale = reference.lam.iter().fold(0.0f64, |a, z| a.max(z.norm()));
            let all_at_one = vec![roots[0]; n];
            // the bare start is taken, the degenerate one is not
            assert!(q.aberth(roots.clone()).is_some(), "N = {n}: the bare start does not settle");
            assert!(q.aberth(all_at_one.clone()).is_none(), "N = {n}: a degenerate start settled");
            for (what, s) in [("bare", &roots), ("degenerate", &all_at_one)] {
                let modes = q
                    .state_modes(Some(s))
                    .unwrap_or_else(|| panic!("N = {n}: no modes from the {what} start"));
                for z in &reference.lam {
                    let nearest = modes.lam.iter().map(|l| (l - z).norm()).fold(f64::MAX, f64::min);
                    assert!(nearest < 1e-12 * scale, "N = {n}, {what} start: {z} moved by {nearest:e}");
                }
            }
        }
    }
}
