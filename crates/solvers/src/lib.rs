//! Time integrators for the damper models, each generic over the model and the load, with no
//! allocation per step.
//!
//! **For**: stepping a model of `models` through a load and pushing what happens into a
//! [`Sink`]; work counters and energy accounts; the fast elastic response spectrum.
//!
//! **Not for**: choosing cases, parallelism, IO, tables. Kernels are serial and `Send`; the
//! `sweep` crate fans them out.
//!
//! | integrator | models | why |
//! |---|---|---|
//! | [`rk4`] fixed step | every ODE form | the paper's method; reproduces its step-size finding |
//! | [`dopri5`] Dormand–Prince 5(4), dense output | smooth forms | error control |
//! | [`rodas4`] / [`rodas3`] Rosenbrock 4(3) / 3(2), L-stable, analytic Jacobian | damper_assembly, friction_only at large α | stiffness ∝ (1 + (α u̇_p)²) defeats explicit steps |
//! | [`exact`] event-driven piecewise-exact | elastic, elasto_plastic, coulomb | no step-size error; yield, reversal, stick located to round-off |
//! | [`newmark`] average acceleration + return mapping | elasto_plastic | what OpenSees users run; a familiar cross-check |
//!
//! [`simulate`] is the one place that matches a model kind and an integrator name to a
//! monomorphised kernel.

mod error;
pub mod exact;
mod linalg;
pub mod newmark;
mod ode;
mod phase;
pub mod simulate;
mod sink;
pub mod spectrum;
mod work;

pub use error::SolveError;
pub use ode::{AdaptiveConfig, OdeRun, dopri5, rk4, rodas3, rodas4};
pub use simulate::{Case, Excitation, Integrator, RunStats, simulate};
pub use sink::{HistorySink, NullSink, PeakSink, Sink, hermite_extremum};
pub use work::Work;
