//! The free motion's viscous work potential of one stick/slip pattern: for the free motion
//! z(τ) = e^{Λτ} z0, ∫ u̇ᵀCu̇ over a piece is Q(z1) − Q(z0) with Q(z) = zᵀ G z,
//! G_kl = V_v,kᵀ C V_v,l / (λ_k + λ_l) (every λ_k + λ_l has a negative real part), so a piece
//! of any length needs no factors of its own. G is symmetric; with the modes in conjugate pairs
//! (a_j = 2j, b_j = 2j + 1, and a real state's z paired too) it is four N × N blocks of which
//! two carry everything: A_jl = G_{a_j a_l} (symmetric) and B_jl = G_{a_j b_l} (Hermitian), and
//! Q(z) = 2 Re Σ_jl (z_j A_jl z_l + z_j B_jl z̄_l) over the first members z_j = z_{a_j} — a
//! quarter of the products of the 2N × 2N form, which patterns without pairs keep.

use faer::c64;

/// Q's table, in the form the pattern's modes allow.
pub(crate) enum ViscousPotential {
    /// G's upper triangle, packed row by row (2N modes, no pairs)
    Full(Vec<c64>),
    /// A's and B's upper triangles, packed row by row (N pairs)
    Paired { a: Vec<c64>, b: Vec<c64> },
}

/// Where entry (k, l), k ≤ l, of a symmetric or Hermitian m × m matrix is in its upper triangle
/// packed row by row.
#[inline]
fn packed(m: usize, k: usize, l: usize) -> usize {
    // rows of m, m − 1, … entries before row k
    k * m - k * k.saturating_sub(1) / 2 + (l - k)
}

impl ViscousPotential {
    /// The table from V_v and C V_v (N × 2N, row-major) and the eigenvalues `lam` (2N), `paired`
    /// when the modes come in exact conjugate pairs (columns and eigenvalues).
    pub(crate) fn new(vv: &[c64], cvv: &[c64], lam: &[c64], paired: bool) -> Self {
        let m2 = lam.len();
        let n = vv.len() / m2.max(1);
        // row k of a packed triangle accumulates V_v[i][k] C V_v[i][k..] floor by floor
        let triangle = |size: usize, col: &dyn Fn(usize) -> usize, conj_right: bool| -> Vec<c64> {
            let mut t = vec![c64::new(0.0, 0.0); size * (size + 1) / 2];
            for i in 0..n {
                let (vrow, crow) = (&vv[i * m2..(i + 1) * m2], &cvv[i * m2..(i + 1) * m2]);
                for k in 0..size {
                    let (start, vk) = (packed(size, k, k), vrow[col(k)]);
                    for (g, l) in t[start..start + (size - k)].iter_mut().zip(k..size) {
                        let c = crow[col(l)];
                        *g += vk * if conj_right { c.conj() } else { c };
                    }
                }
            }
            for k in 0..size {
                let start = packed(size, k, k);
                for (g, l) in t[start..start + (size - k)].iter_mut().zip(k..size) {
                    let right = if conj_right { lam[col(l)].conj() } else { lam[col(l)] };
                    *g /= lam[col(k)] + right;
                }
            }
            t
        };
        if paired {
            let first = |j: usize| 2 * j;
            // C is real, so C V_v,b = conj(C V_v,a): B pairs a_j with conj(a_l)
            ViscousPotential::Paired { a: triangle(n, &first, false), b: triangle(n, &first, true) }
        } else {
            ViscousPotential::Full(triangle(m2, &|k| k, false))
        }
    }

    /// Q(z) (its real part: the imaginary one is round-off of a real state's).
    #[inline]
    pub(crate) fn value(&self, z: &[c64]) -> f64 {
        match self {
            ViscousPotential::Full(g) => {
                let m2 = z.len();
                let mut q = c64::new(0.0, 0.0);
                for k in 0..m2 {
                    // row k of the upper triangle: G[k][k..], the diagonal once, the rest twice
                    let start = packed(m2, k, k);
                    let row = &g[start..start + (m2 - k)];
                    let mut acc = c64::new(0.0, 0.0);
                    for (g, zl) in row[1..].iter().zip(&z[k + 1..]) {
                        acc += g * zl;
                    }
                    q += z[k] * (acc * 2.0 + row[0] * z[k]);
                }
                q.re
            }
            ViscousPotential::Paired { a, b } => {
                let n = z.len() / 2;
                let (mut sa, mut sb) = (c64::new(0.0, 0.0), 0.0);
                for j in 0..n {
                    let zj = z[2 * j];
                    let start = packed(n, j, j);
                    let (ra, rb) = (&a[start..start + (n - j)], &b[start..start + (n - j)]);
                    let (mut acc_a, mut acc_b) = (c64::new(0.0, 0.0), c64::new(0.0, 0.0));
                    for (l, (ga, gb)) in (j + 1..n).zip(ra[1..].iter().zip(&rb[1..])) {
                        let zl = z[2 * l];
                        acc_a += ga * zl;
                        acc_b += gb * zl.conj();
                    }
                    // A symmetric: its off-diagonal twice; B Hermitian: z_j B_jl z̄_l and its
                    // conjugate, twice the real part
                    sa += zj * (acc_a * 2.0 + ra[0] * zj);
                    sb += rb[0].re * zj.norm_sqr() + 2.0 * (zj * acc_b).re;
                }
                2.0 * (sa.re + sb)
            }
        }
    }

    /// G w for the 2N-vector `w` (paired like z where the table is).
    pub(crate) fn apply(&self, w: &[c64]) -> Vec<c64> {
        let m2 = w.len();
        let mut out = vec![c64::new(0.0, 0.0); m2];
        match self {
            ViscousPotential::Full(g) => {
                // each off-diagonal entry serves its row and its column
                for k in 0..m2 {
                    let start = packed(m2, k, k);
                    let row = &g[start..start + (m2 - k)];
                    out[k] += row[0] * w[k];
                    for (g, l) in row[1..].iter().zip(k + 1..m2) {
                        out[k] += g * w[l];
                        out[l] += g * w[k];
                    }
                }
            }
            ViscousPotential::Paired { a, b } => {
                // (G w)_{a_j} = Σ_l A_jl w_{a_l} + B_jl conj(w_{a_l}); (G w)_{b_j} its conjugate
                let n = m2 / 2;
                let entry = |t: &[c64], j: usize, l: usize, hermitian: bool| {
                    if j <= l {
                        t[packed(n, j, l)]
                    } else if hermitian {
                        t[packed(n, l, j)].conj()
                    } else {
                        t[packed(n, l, j)]
                    }
                };
                for j in 0..n {
                    let mut s = c64::new(0.0, 0.0);
                    for l in 0..n {
                        s += entry(a, j, l, false) * w[2 * l] + entry(b, j, l, true) * w[2 * l].conj();
                    }
                    out[2 * j] = s;
                    out[2 * j + 1] = s.conj();
                }
            }
        }
        out
    }
}
