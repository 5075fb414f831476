//! The bare shear building: floor masses, storey stiffnesses, its matrices and its Rayleigh
//! damping, validated once at construction.

use crate::error::{FrameError, check};
use crate::modes::Modes;
use faer::Mat;

/// An N-storey shear building on a fixed base. Floor i (1 = lowest) has mass m_i (kg); storey i
/// joins floor i−1 to floor i (floor 0 is the ground) with stiffness k_i (N/m), so the storey
/// drift is d_i = u_i − u_{i−1} for relative floor displacements u. Damping is Rayleigh,
/// C = a₀M + a₁K, with ratio ξ at modes p and q of this bare frame (the dampers' stiffness is
/// not in C).
#[derive(Clone, Debug)]
pub struct Building {
    mass_kg: Vec<f64>,
    stiffness_n_per_m: Vec<f64>,
    xi: f64,
    rayleigh_modes: (usize, usize),
    a0: f64,
    a1: f64,
    modes: Modes,
}

impl Building {
    /// A building with masses `mass_kg` (> 0, kg, lowest floor first), storey stiffnesses
    /// `stiffness_n_per_m` (> 0, N/m, as many), damping ratio `0 < xi < 1` at the bare frame's
    /// modes `rayleigh_modes = (p, q)` (1-based, ≤ N; p = q puts ξ at that mode with equal mass
    /// and stiffness parts, which for N = 1 is the SDOF frame's c = 2ξmω).
    pub fn new(
        mass_kg: &[f64],
        stiffness_n_per_m: &[f64],
        xi: f64,
        rayleigh_modes: (usize, usize),
    ) -> Result<Self, FrameError> {
        let n = mass_kg.len();
        if n == 0 {
            return Err(FrameError::NoStoreys);
        }
        if stiffness_n_per_m.len() != n {
            return Err(FrameError::LengthMismatch {
                what: "stiffness_n_per_m",
                got: stiffness_n_per_m.len(),
                storeys: n,
            });
        }
        for (i, &m) in mass_kg.iter().enumerate() {
            check("mass_kg", Some(i + 1), m, m > 0.0, "a mass > 0 kg")?;
        }
        for (i, &k) in stiffness_n_per_m.iter().enumerate() {
            check("stiffness_n_per_m", Some(i + 1), k, k > 0.0, "a stiffness > 0 N/m")?;
        }
        check("xi", None, xi, xi > 0.0 && xi < 1.0, "a damping ratio with 0 < xi < 1")?;
        let (p, q) = rayleigh_modes;
        for mode in [p, q] {
            if mode == 0 || mode > n {
                return Err(FrameError::ModeAboveN { mode, storeys: n });
            }
        }
        let modes = Modes::of(mass_kg, stiffness_n_per_m)?;
        let (wp, wq) = (modes.omega_rad_s[p - 1], modes.omega_rad_s[q - 1]);
        let a0 = 2.0 * xi * wp * wq / (wp + wq);
        let a1 = 2.0 * xi / (wp + wq);
        Ok(Self {
            mass_kg: mass_kg.to_vec(),
            stiffness_n_per_m: stiffness_n_per_m.to_vec(),
            xi,
            rayleigh_modes,
            a0,
            a1,
            modes,
        })
    }

    /// Number of storeys N.
    pub fn storeys(&self) -> usize {
        self.mass_kg.len()
    }
    /// Floor masses m_i, kg.
    pub fn mass(&self) -> &[f64] {
        &self.mass_kg
    }
    /// Storey stiffnesses k_i, N/m.
    pub fn stiffness(&self) -> &[f64] {
        &self.stiffness_n_per_m
    }
    /// Total mass Σ m_i, kg.
    pub fn total_mass(&self) -> f64 {
        self.mass_kg.iter().sum()
    }
    /// The damping ratio ξ at the Rayleigh modes.
    pub fn xi(&self) -> f64 {
        self.xi
    }
    /// The Rayleigh modes (p, q), 1-based.
    pub fn rayleigh_modes(&self) -> (usize, usize) {
        self.rayleigh_modes
    }
    /// Rayleigh coefficients (a₀ in 1/s, a₁ in s): C = a₀M + a₁K.
    pub fn rayleigh(&self) -> (f64, f64) {
        (self.a0, self.a1)
    }
    /// The damping ratio Rayleigh damping gives a mode of circular frequency ω:
    /// a₀/(2ω) + a₁ω/2.
    pub fn damping_ratio_at(&self, omega_rad_s: f64) -> f64 {
        self.a0 / (2.0 * omega_rad_s) + self.a1 * omega_rad_s / 2.0
    }
    /// The bare frame's modes.
    pub fn modes(&self) -> &Modes {
        &self.modes
    }

    /// The stiffness matrix of storey springs `k` (N/m, one per storey) on the floors:
    /// tridiagonal, K_ii = k_i + k_{i+1} (k_{N+1} = 0), K_{i,i+1} = K_{i+1,i} = −k_{i+1}.
    pub fn chain_matrix(k: &[f64]) -> Mat<f64> {
        let n = k.len();
        Mat::from_fn(n, n, |i, j| {
            let above = if i + 1 < n { k[i + 1] } else { 0.0 };
            if i == j {
                k[i] + above
            } else if j == i + 1 {
                -k[j]
            } else if i == j + 1 {
                -k[i]
            } else {
                0.0
            }
        })
    }
    /// The bare frame's stiffness matrix K, N/m.
    pub fn stiffness_matrix(&self) -> Mat<f64> {
        Self::chain_matrix(&self.stiffness_n_per_m)
    }
    /// The mass matrix M = diag(m), kg.
    pub fn mass_matrix(&self) -> Mat<f64> {
        let n = self.storeys();
        Mat::from_fn(n, n, |i, j| if i == j { self.mass_kg[i] } else { 0.0 })
    }
    /// The damping matrix C = a₀M + a₁K, N·s/m.
    pub fn damping_matrix(&self) -> Mat<f64> {
        let k = self.stiffness_matrix();
        let n = self.storeys();
        Mat::from_fn(n, n, |i, j| {
            let m = if i == j { self.mass_kg[i] } else { 0.0 };
            self.a0 * m + self.a1 * k[(i, j)]
        })
    }

    /// A building of masses `mass_kg` whose storey stiffnesses are `profile` (relative, > 0)
    /// scaled so that the bare frame's fundamental period is `period_s`.
    pub fn with_fundamental_period(
        mass_kg: &[f64],
        profile: &[f64],
        period_s: f64,
        xi: f64,
        rayleigh_modes: (usize, usize),
    ) -> Result<Self, FrameError> {
        check("fundamental_period_s", None, period_s, period_s > 0.0, "a period > 0 s")?;
        let unscaled = Self::new(mass_kg, profile, xi, rayleigh_modes)?;
        // ω² scales with the stiffness: T₁ ∝ 1/√scale
        let ratio = unscaled.modes.period_s[0] / period_s;
        let k: Vec<f64> = profile.iter().map(|k| k * ratio * ratio).collect();
        Self::new(mass_kg, &k, xi, rayleigh_modes)
    }
}
