//! Why a run stopped without an answer.

/// A run that could not produce a trustworthy answer, with the time it happened at.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// The adaptive step fell below round-off at time `t` (the solution is blowing up or the
    /// tolerance is below what f64 can deliver).
    #[error("step size underflow at t = {t} s (h = {h:e} s): the solution is stiff or singular here")]
    StepUnderflow {
        /// Time, s.
        t: f64,
        /// The step that was attempted, s.
        h: f64,
    },
    /// The step budget ran out.
    #[error(
        "gave up at t = {t} s after {steps} steps (limit {limit}); loosen the tolerance or raise max_steps"
    )]
    TooManySteps {
        /// Time reached, s.
        t: f64,
        /// Steps taken.
        steps: u64,
        /// The budget.
        limit: u64,
    },
    /// The state became NaN or infinite (an explicit method went unstable, or a stage crossed
    /// the tan pole of the paper's damper-assembly form).
    #[error("the solution diverged at t = {t} s ({what}); use a smaller step or a stiff integrator")]
    Diverged {
        /// Time, s.
        t: f64,
        /// What was not finite.
        what: &'static str,
    },
    /// The integrator cannot run this model or load.
    #[error("integrator {integrator} cannot run model {model}: {why}")]
    Unsupported {
        /// Integrator name.
        integrator: &'static str,
        /// Model name.
        model: &'static str,
        /// What to use instead.
        why: &'static str,
    },
    /// A parameter was rejected by the model.
    #[error(transparent)]
    Model(#[from] models::ModelError),
    /// A bad integrator setting.
    #[error("{name} = {value} is out of range: expected {expected}")]
    BadSetting {
        /// Setting name (e.g. `dt_s`).
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is accepted.
        expected: &'static str,
    },
}
