//! What can go wrong building or running a shear building, with the offending input named.

/// A building, damper set, load or run that cannot give a trustworthy answer.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrameError {
    /// A building needs at least one storey.
    #[error("a building needs at least one storey (mass_kg is empty)")]
    NoStoreys,
    /// Two per-storey lists of different lengths.
    #[error("{what} has {got} entries but the building has {storeys} storeys (one per storey)")]
    LengthMismatch {
        /// The list, as the user names it (e.g. `stiffness_n_per_m`).
        what: &'static str,
        /// Its length.
        got: usize,
        /// The number of storeys (the length of `mass_kg`).
        storeys: usize,
    },
    /// A parameter outside its admissible range; `storey` is 1-based where the parameter is a
    /// per-storey list.
    #[error("{name}{} = {value} is out of range: expected {expected}", storey.map(|s| format!(" of storey {s}")).unwrap_or_default())]
    OutOfRange {
        /// Parameter name (e.g. `mass_kg`).
        name: &'static str,
        /// The storey (1 = lowest) if per storey.
        storey: Option<usize>,
        /// The offending value.
        value: f64,
        /// What is accepted.
        expected: &'static str,
    },
    /// A Rayleigh mode number that the building does not have.
    #[error("rayleigh mode {mode} is not a mode of a {storeys}-storey building (expected 1..={storeys})")]
    ModeAboveN {
        /// The mode asked for (1 = fundamental).
        mode: usize,
        /// The number of storeys (= modes).
        storeys: usize,
    },
    /// A linear-algebra step failed (an eigen-solver that did not converge, a singular or
    /// defective system matrix).
    #[error("linear algebra: {what}")]
    LinearAlgebra {
        /// What failed and where.
        what: String,
    },
    /// A bad integrator setting or an unsupported combination.
    #[error(transparent)]
    Solve(#[from] solvers::SolveError),
}

/// `Ok` if `value` is finite and `ok`, else [`FrameError::OutOfRange`].
pub(crate) fn check(
    name: &'static str,
    storey: Option<usize>,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<(), FrameError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(FrameError::OutOfRange { name, storey, value, expected })
    }
}

/// A run's duration must be positive and finite.
pub(crate) fn check_duration(t_end_s: f64) -> Result<(), FrameError> {
    if t_end_s > 0.0 && t_end_s.is_finite() {
        Ok(())
    } else {
        Err(solvers::SolveError::BadSetting { name: "t_end_s", value: t_end_s, expected: "a duration > 0 s" }
            .into())
    }
}
