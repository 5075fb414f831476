//! Parameter errors.

/// A parameter that makes no physical sense, named with its value and what is expected.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A parameter outside its admissible range.
    #[error("{name} = {value} is out of range: expected {expected}")]
    OutOfRange {
        /// Parameter name as the user writes it (e.g. `mass_kg`).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What would be accepted.
        expected: &'static str,
    },
    /// A ground-motion record that cannot drive a simulation.
    #[error("ground motion: {problem}")]
    BadGroundMotion {
        /// What is wrong.
        problem: String,
    },
}

pub(crate) fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<(), ModelError> {
    if ok && value.is_finite() { Ok(()) } else { Err(ModelError::OutOfRange { name, value, expected }) }
}
