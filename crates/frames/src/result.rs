//! What a building run returns: peaks per storey and floor and of the roof, damper forces,
//! slips, the energy account and the work counters.

/// The energy account of a building run at its end, J (relative-motion form: the input is
/// ∫ (−M 1 a_g)ᵀ u̇ dt).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameEnergy {
    /// ∫ pᵀ u̇ dt with p = −M 1 a_g.
    pub input: f64,
    /// ½ u̇ᵀ M u̇.
    pub kinetic: f64,
    /// ½ uᵀ K u plus each brace's ½ f_d,i²/k_b,i.
    pub strain: f64,
    /// ∫ u̇ᵀ C u̇ dt.
    pub viscous: f64,
    /// Dissipated by the sliders (elasto_plastic: Σ f_s,i × slip_i).
    pub damper: f64,
}

impl FrameEnergy {
    /// input − (kinetic + strain + viscous + damper), J.
    pub fn residual(&self) -> f64 {
        self.input - (self.kinetic + self.strain + self.viscous + self.damper)
    }
    /// The residual relative to the largest term of the account (0 when nothing happened).
    pub fn relative_residual(&self) -> f64 {
        let scale = self.input.abs().max(self.kinetic + self.strain + self.viscous + self.damper.abs());
        if scale > 0.0 { self.residual() / scale } else { 0.0 }
    }
}

/// What a building run cost.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameWork {
    /// Steps taken (grid steps and the pieces events cut them into).
    pub steps: u64,
    /// Located events (yield, slip end / stick).
    pub events: u64,
    /// Matrix factorisations: exact, the stick/slip patterns whose system was decomposed
    /// (eigendecomposition and LU, once per pattern, then reused from a cache); Newmark, the
    /// effective stiffnesses factorised (once per tangent); RODAS4, the LUs of its iteration
    /// matrix (one per attempted step).
    pub pattern_factorisations: u64,
    /// Exact: the patterns among those whose modes came from faer's general eigensolver (asked
    /// for, or the structured one did not apply or failed its checks: overdamped modes,
    /// chiefly). Zero for the others.
    pub general_eigensolves: u64,
    /// Exact: closed-form evaluations at instants other than a piece's ends (event location,
    /// interior extrema, samples). Zero for the others.
    pub probes: u64,
    /// Newmark: Newton iterations; RODAS4: right-hand-side evaluations. Zero for exact.
    pub iterations: u64,
}

/// Peaks and totals of one run. Peaks are continuous (true maxima between steps) or read at the
/// step instants, as the run's options say.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameResult {
    /// max |d_i| per storey, m.
    pub peak_drift_m: Vec<f64>,
    /// Time of each peak drift, s.
    pub peak_drift_time_s: Vec<f64>,
    /// max |ü_i + a_g| per floor, m/s².
    pub peak_floor_accel_mps2: Vec<f64>,
    /// Time of each peak floor acceleration, s.
    pub peak_floor_accel_time_s: Vec<f64>,
    /// max |f_d,i| per storey, N.
    pub peak_damper_force_n: Vec<f64>,
    /// Σ |Δu_p,i| per storey, m.
    pub accumulated_slip_m: Vec<f64>,
    /// max |Σ m_i (ü_i + a_g)|, N.
    pub peak_base_shear_n: f64,
    /// Time of the peak base shear, s.
    pub peak_base_shear_time_s: f64,
    /// max |u_N| (the roof's displacement relative to the ground, Σ of the drifts), m.
    pub peak_roof_disp_m: f64,
    /// Time of the peak roof displacement, s.
    pub peak_roof_disp_time_s: f64,
    /// Energy account at the end.
    pub energy: FrameEnergy,
    /// Work counters.
    pub work: FrameWork,
    /// Final floor displacements, m.
    pub final_disp_m: Vec<f64>,
    /// Final floor velocities, m/s.
    pub final_vel_m_s: Vec<f64>,
}

/// The largest |q| over a step from its ends (t0, q0, q̇0) and (t1, q1, q̇1): the end value, or the
/// cubic Hermite extremum inside when it is larger. How the step-based integrators read a peak
/// displacement (a drift, the roof) between their steps.
pub(crate) fn hermite_peak(t0: f64, q0: f64, v0: f64, t1: f64, q1: f64, v1: f64) -> (f64, f64) {
    let mut cand = (t1, q1.abs());
    if let Some((te, qe)) = solvers::hermite_extremum(t0, q0, v0, t1, q1, v1)
        && qe.abs() > cand.1
    {
        cand = (te, qe.abs());
    }
    cand
}
