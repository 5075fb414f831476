//! Models of the study: the linear SDOF frame, the four friction-damper laws, the loads, and the
//! closed-form solutions the solvers are checked against.
//!
//! **For**: parameters with units and validation ([`Frame`], [`DamperSpec`]), loads
//! ([`Harmonic`], [`GroundMotion`]), right-hand sides and analytic Jacobians of the smooth ODE
//! forms ([`ode`]), and reference solutions that no integrator produced ([`linear`],
//! [`den_hartog`]).
//!
//! **Not for**: time stepping (that is `solvers`), IO, parallelism, tables. Nothing here reads a
//! file, holds global state or knows of Parquet, TOML or rayon.
//!
//! # Conventions
//! SI units throughout: m in kg, ω in rad/s, forces in N, displacements in m. The frame is
//! `m ü + c u̇ + k u + f_d = f(t)` with `k = m ω²`, `c = 2 ξ m ω`. The damper's staging (brace)
//! stiffness is `k_b = γ² k`; its slip force is `f_s` (given directly or as `τ = f_s/(m g)`).
//! A ground acceleration `a_g(t)` enters as the force `f = −m a_g`.
//!
//! A note on names: the paper calls the damper assembly a "Maxwell model". In OpenSees, Maxwell
//! means spring + *viscous* dashpot; ours is spring + *friction slider* in series.

pub mod den_hartog;
pub mod elementary;
mod error;
mod frame;
pub mod linear;
mod load;
pub mod ode;

pub use error::ModelError;
pub use frame::{DamperKind, DamperSpec, Frame, SlipLoad};
pub use load::{GroundMotion, Harmonic, Load};

/// What every model reports at an instant: the quantities the tables and figures show.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Observation {
    /// Time, s.
    pub t: f64,
    /// Frame displacement u, m.
    pub disp: f64,
    /// Frame velocity u̇, m/s.
    pub vel: f64,
    /// Damper force f_d acting on the frame, N.
    pub damper_force: f64,
    /// Slip (plastic) displacement of the slider u_p, m (for friction_only/coulomb: u itself).
    pub slip: f64,
    /// Slip velocity u̇_p, m/s (0 while the slider sticks; for friction_only/coulomb: u̇).
    pub slip_vel: f64,
    /// Energy dissipated by the slider since t = 0, J.
    pub dissipated: f64,
}

/// An energy account at one instant, all in J (relative-motion form: the input is ∫ f u̇ dt).
///
/// `input = kinetic + strain + viscous + damper` holds for the exact solution; the
/// [`residual`](EnergyAccount::residual) measures how far a numerical solution is from it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergyAccount {
    /// ∫ f u̇ dt.
    pub input: f64,
    /// ½ m u̇².
    pub kinetic: f64,
    /// Recoverable strain energy: ½ k u² plus the staging spring's ½ k_b (u − u_p)².
    pub strain: f64,
    /// ∫ c u̇² dt.
    pub viscous: f64,
    /// Energy dissipated by the slider (≥ 0 and never decreasing for the exact solution).
    pub damper: f64,
}

impl EnergyAccount {
    /// `input − (kinetic + strain + viscous + damper)`, J.
    pub fn residual(&self) -> f64 {
        self.input - (self.kinetic + self.strain + self.viscous + self.damper)
    }

    /// The residual relative to the largest term of the account (0 when nothing happened).
    pub fn relative_residual(&self) -> f64 {
        let scale = self.input.abs().max(self.kinetic + self.strain + self.viscous + self.damper.abs());
        if scale > 0.0 { self.residual() / scale } else { 0.0 }
    }
}
