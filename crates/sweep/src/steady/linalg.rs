//! The extrapolation's fixed-size vectors and matrices (u, u̇ and at most one damper state),
//! and the small dense linear algebra it uses, which lives in `solvers::linalg` (the one home
//! for it in the workspace).

pub(super) use solvers::linalg::{solve_leading as solve_small, symmetric_eigen};

/// Dimension of the states the extrapolation handles (u, u̇ and at most one damper state).
pub(super) const DIMS: usize = 3;
pub(super) type Vec3 = [f64; DIMS];
pub(super) type Mat3 = [[f64; DIMS]; DIMS];
