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
//! | [`rosenbrock`] with [`Rodas4`] / [`Rodas3`] / [`Ros3`]: Rosenbrock 4(3) / 3(2) / 3(2), L-stable, analytic Jacobian | damper_assembly, friction_only at large α | stiffness ∝ (1 + (α u̇_p)²) defeats explicit steps; ROS3 has the cheapest step (2 force evaluations), RODAS4 the highest order |
//! | [`auto_switching`] Dormand–Prince where not stiff, RODAS4 where stiff | the regularised models | stiff only while slipping: the smooth phases take the cheaper explicit steps |
//! | [`exact`] event-driven piecewise-exact | elastic, elasto_plastic, coulomb | no step-size error; yield, reversal, stick located to round-off |
//! | [`newmark`] average acceleration + return mapping | elasto_plastic | what OpenSees users run; a familiar cross-check |
//!
//! [`simulate`] is the one place that matches a model kind and an integrator name to a
//! monomorphised kernel.

mod error;
pub mod exact;
pub mod linalg;
pub mod newmark;
mod ode;
mod phase;
mod roots;
pub mod simulate;
mod sink;
pub mod spectrum;
mod work;

pub use error::SolveError;
pub use ode::{
    AdaptiveConfig, OdeRun, Rodas3, Rodas4, Ros3, RosenbrockMethod, Tableau, auto_switching, dopri5, rk4,
    rosenbrock, rosenbrock_lanes,
};
pub use simulate::{Case, Excitation, Integrator, RunStats, default_integrator, simulate, simulate_lanes};
pub use sink::{EnergyHistorySink, HistorySink, NullSink, Pair, PeakSink, Sink, hermite, hermite_extremum};
pub use work::Work;
