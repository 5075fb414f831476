//! The SDOF frame and the damper parameters, validated once at construction.

use crate::error::{ModelError, check};

/// The linear frame: mass `m` (kg), natural circular frequency `ω` (rad/s) and viscous damping
/// ratio `ξ` (−). Stiffness `k = m ω²` (N/m) and damping coefficient `c = 2 ξ m ω` (N·s/m) are
/// derived, so the three can never disagree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    mass_kg: f64,
    omega_rad_s: f64,
    xi: f64,
}

impl Frame {
    /// A frame with `mass_kg > 0`, `omega_rad_s > 0` and `0 ≤ xi < 1` (the exact integrators
    /// use the under-damped closed form).
    pub fn new(mass_kg: f64, omega_rad_s: f64, xi: f64) -> Result<Self, ModelError> {
        check("mass_kg", mass_kg, mass_kg > 0.0, "a mass > 0 kg")?;
        check("omega_rad_s", omega_rad_s, omega_rad_s > 0.0, "a circular frequency > 0 rad/s")?;
        check("xi", xi, (0.0..1.0).contains(&xi), "a damping ratio with 0 <= xi < 1")?;
        Ok(Self { mass_kg, omega_rad_s, xi })
    }

    /// A frame of natural period `period_s` (s).
    pub fn with_period(mass_kg: f64, period_s: f64, xi: f64) -> Result<Self, ModelError> {
        check("period_s", period_s, period_s > 0.0, "a period > 0 s")?;
        Self::new(mass_kg, 2.0 * std::f64::consts::PI / period_s, xi)
    }

    /// Mass m, kg.
    pub fn mass(&self) -> f64 {
        self.mass_kg
    }
    /// Natural circular frequency ω, rad/s.
    pub fn omega(&self) -> f64 {
        self.omega_rad_s
    }
    /// Damping ratio ξ.
    pub fn xi(&self) -> f64 {
        self.xi
    }
    /// Stiffness k = m ω², N/m.
    pub fn stiffness(&self) -> f64 {
        self.mass_kg * self.omega_rad_s * self.omega_rad_s
    }
    /// Viscous coefficient c = 2 ξ m ω, N·s/m.
    pub fn damping(&self) -> f64 {
        2.0 * self.xi * self.mass_kg * self.omega_rad_s
    }
    /// Natural period 2π/ω, s.
    pub fn period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.omega_rad_s
    }

    /// The frame with the staging spring `k_b = γ² k` added and never slipping: same m and c,
    /// stiffness k(1+γ²), so ω' = ω√(1+γ²) and ξ' = ξ/√(1+γ²).
    pub fn stiffened(&self, gamma2: f64) -> Frame {
        let s = (1.0 + gamma2).sqrt();
        Frame { mass_kg: self.mass_kg, omega_rad_s: self.omega_rad_s * s, xi: self.xi / s }
    }
}

/// How the slip load is given: as the slip force itself or as `τ = f_s/(m g)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SlipLoad {
    /// Slip force f_s, N.
    Force(f64),
    /// Slip load per unit weight τ (−) with the gravity `g_mps2` (m/s²) that converts it.
    Tau {
        /// τ = f_s/(m g).
        tau: f64,
        /// g, m/s².
        g_mps2: f64,
    },
}

impl SlipLoad {
    /// The slip force f_s in N for a frame of mass `mass_kg`.
    pub fn slip_force(&self, mass_kg: f64) -> f64 {
        match *self {
            SlipLoad::Force(f) => f,
            SlipLoad::Tau { tau, g_mps2 } => tau * mass_kg * g_mps2,
        }
    }
}

pub use study::DamperKind;

/// A damper: its law and the parameters the law uses (the others are ignored).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DamperSpec {
    /// The law.
    pub kind: DamperKind,
    /// γ² = k_b/k (−): staging stiffness relative to the frame's.
    pub gamma2: f64,
    /// Slip force f_s, N.
    pub slip_force_n: f64,
    /// Regularisation α, s/m: (2/π) atan(α v) → sgn(v) as α → ∞.
    pub alpha_s_per_m: f64,
}

impl DamperSpec {
    /// No damper.
    pub fn elastic() -> Self {
        DamperSpec { kind: DamperKind::Elastic, gamma2: 0.0, slip_force_n: 0.0, alpha_s_per_m: 1.0 }
    }

    /// Validate the parameters the law uses.
    pub fn validate(&self) -> Result<(), ModelError> {
        if self.kind == DamperKind::Elastic {
            return Ok(());
        }
        check("slip_force_n", self.slip_force_n, self.slip_force_n > 0.0, "a slip force > 0 N")?;
        if self.kind.has_staging() {
            check("gamma2", self.gamma2, self.gamma2 > 0.0, "a stiffness ratio gamma2 = k_b/k > 0")?;
        }
        if self.kind.is_regularised() {
            check("alpha_s_per_m", self.alpha_s_per_m, self.alpha_s_per_m > 0.0, "alpha > 0 s/m")?;
        }
        Ok(())
    }

    /// Staging stiffness k_b = γ² k for `frame`, N/m.
    pub fn brace_stiffness(&self, frame: &Frame) -> f64 {
        self.gamma2 * frame.stiffness()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_quantities() {
        let f = Frame::new(2.0, 3.0, 0.05).expect("valid");
        assert_eq!(f.stiffness(), 18.0);
        assert!((f.damping() - 0.6).abs() < 1e-15);
        let s = f.stiffened(3.0);
        assert_eq!(s.omega(), 6.0);
        assert!((s.damping() - f.damping()).abs() < 1e-15, "c is unchanged by the brace");
        assert!((s.stiffness() - 4.0 * f.stiffness()).abs() < 1e-12);
    }

    #[test]
    fn rejects_nonsense_with_the_parameter_named() {
        assert!(matches!(Frame::new(-1.0, 1.0, 0.05), Err(ModelError::OutOfRange { name: "mass_kg", .. })));
        assert!(matches!(Frame::new(1.0, 1.0, 1.0), Err(ModelError::OutOfRange { name: "xi", .. })));
        assert!(matches!(
            Frame::new(1.0, f64::NAN, 0.0),
            Err(ModelError::OutOfRange { name: "omega_rad_s", .. })
        ));
        let d = DamperSpec {
            kind: DamperKind::DamperAssembly,
            gamma2: 1.0,
            slip_force_n: 1.0,
            alpha_s_per_m: 0.0,
        };
        assert!(matches!(d.validate(), Err(ModelError::OutOfRange { name: "alpha_s_per_m", .. })));
        let msg = d.validate().err().map(|e| e.to_string()).unwrap_or_default();
        assert!(msg.contains("alpha_s_per_m = 0") && msg.contains("alpha > 0"), "{msg}");
    }

    #[test]
    fn names_round_trip() {
        for k in DamperKind::ALL {
            assert_eq!(k.as_str().parse::<DamperKind>(), Ok(k));
        }
        assert!("maxwell".parse::<DamperKind>().is_err_and(|e| e.contains("elasto_plastic")));
    }

    #[test]
    fn tau_is_converted_with_the_given_g() {
        let s = SlipLoad::Tau { tau: 0.1, g_mps2: 9.81 };
        assert!((s.slip_force(2.0) - 1.962).abs() < 1e-12);
    }
}
