//! The stages' tables as names: one module per table with its file name and its column names
//! (units as suffixes, as `results/README.md` lists them). The stages that write a table and
//! [`crate::data`], which reads it, both name columns through these constants, so the two
//! cannot drift apart.

macro_rules! table {
    ($(#[$doc:meta])* $module:ident, $file:literal, { $($(#[$cdoc:meta])* $col:ident = $name:literal),* $(,)? }) => {
        $(#[$doc])*
        pub mod $module {
            /// File name in the stage's directory.
            pub const FILE: &str = $file;
            $($(#[$cdoc])* pub const $col: &str = $name;)*
        }
    };
}

table!(
    /// `failures.parquet` of every sweep stage: one row per case without a row.
    failures, "failures.parquet", {
        /// Index of the case in the grid.
        CASE_INDEX = "case_index",
        /// The case, described.
        CASE = "case",
        /// Why it failed.
        ERROR = "error",
    }
);

table!(
    /// `motions/summary.parquet`: one row per record.
    motions_summary, "summary.parquet", {
        /// Record name.
        RECORD = "record", /// Source file.
        SOURCE_FILE = "source_file", /// SHA-256 of the source.
        SHA256 = "sha256", /// Event line of the header.
        EVENT = "event", /// Samples.
        NPTS = "npts", /// Sample interval, s.
        DT_S = "dt_s", /// Duration, s.
        DURATION_S = "duration_s", /// PGA before scaling, g.
        PGA_G = "pga_g", /// Time of the peak, s.
        PEAK_TIME_S = "peak_time_s", /// Factor to the target PGA.
        SCALE_FACTOR = "scale_factor", /// Synthetic stand-in?
        SYNTHETIC = "synthetic",
    }
);

table!(
    /// `motions/records.parquet`: the scaled accelerations, one row per sample.
    motions_records, "records.parquet", {
        /// Record name.
        RECORD = "record", /// Time, s.
        T_S = "t_s", /// Scaled ground acceleration, m/s².
        ACCEL_MPS2 = "accel_mps2",
    }
);

table!(
    /// `validation/summary.parquet`: one row per model.
    validation_summary, "summary.parquet", {
        /// Model.
        MODEL = "model", /// Integrator.
        INTEGRATOR = "integrator", /// Peak |u|, m.
        PEAK_DISP_M = "peak_disp_m", /// Time of the peak, s.
        PEAK_TIME_S = "peak_time_s", /// Largest |f_d|, N.
        MAX_DAMPER_FORCE_N = "max_damper_force_n", /// Σ|Δu_p|, m.
        ACCUMULATED_SLIP_M = "accumulated_slip_m", /// Slider dissipation, J.
        DISSIPATED_ENERGY_J = "dissipated_energy_j", /// Input work, J.
        INPUT_ENERGY_J = "input_energy_j", /// Relative energy residual.
        ENERGY_RESIDUAL = "energy_residual", /// Steps taken.
        STEPS = "steps", /// Right-hand-side evaluations.
        RHS_EVALS = "rhs_evals",
    }
);

table!(
    /// `validation/histories.parquet`: the sampled histories of every model.
    validation_histories, "histories.parquet", {
        /// Model.
        MODEL = "model", /// Time, s.
        T_S = "t_s", /// u, m.
        DISP_M = "disp_m", /// u̇, m/s.
        VEL_MPS = "vel_mps", /// f_d, N.
        DAMPER_FORCE_N = "damper_force_n", /// u_p, m.
        SLIP_DISP_M = "slip_disp_m", /// u̇_p, m/s.
        SLIP_VEL_MPS = "slip_vel_mps", /// Slider dissipation so far, J.
        DISSIPATED_ENERGY_J = "dissipated_energy_j",
    }
);

table!(
    /// `validation/energy.parquet`: each model's energy account over its run, at the
    /// integrator's step ends (the first at or after each output instant).
    validation_energy, "energy.parquet", {
        /// Model.
        MODEL = "model", /// Time, s.
        T_S = "t_s", /// Input work ∫ f u̇ dt, J.
        INPUT_ENERGY_J = "input_energy_j", /// ½ m u̇², J.
        KINETIC_ENERGY_J = "kinetic_energy_j", /// Frame and damper-spring strain energy, J.
        STRAIN_ENERGY_J = "strain_energy_j", /// ∫ c u̇² dt, J.
        VISCOUS_ENERGY_J = "viscous_energy_j", /// Slider dissipation, J.
        DAMPER_ENERGY_J = "damper_energy_j", /// input − (kinetic + strain + viscous + damper), J.
        RESIDUAL_ENERGY_J = "residual_energy_j",
    }
);

table!(
    /// `frequency_response/response.parquet`: one row per model, γ², τ, β.
    response, "response.parquet", {
        /// Model.
        MODEL = "model", /// Integrator.
        INTEGRATOR = "integrator", /// γ².
        GAMMA2 = "gamma2", /// τ.
        TAU = "tau", /// f_s, N.
        SLIP_FORCE_N = "slip_force_n", /// β = λ/ω.
        BETA = "beta", /// ω, rad/s.
        OMEGA_RAD_S = "omega_rad_s", /// Steady max |u|, m.
        AMPLITUDE_M = "amplitude_m", /// Steady half peak-to-peak, m.
        HALF_PEAK_TO_PEAK_M = "half_peak_to_peak_m", /// Bare frame's amplitude, m.
        BARE_AMPLITUDE_M = "bare_amplitude_m", /// amplitude / bare.
        NORMALIZED = "normalized", /// Reached f_s?
        SLIPPED = "slipped", /// Cycles integrated.
        CYCLES = "cycles", /// Steady before the cap?
        CONVERGED = "converged", /// Poincaré jumps.
        EXTRAPOLATIONS = "extrapolations", /// α A λ / k.
        PI_ALPHA = "pi_alpha", /// Relative energy residual.
        ENERGY_RESIDUAL = "energy_residual",
    }
);

table!(
    /// `spectra/spectra.parquet`: one row per record, model, γ², τ, period.
    spectra, "spectra.parquet", {
        /// Record name.
        RECORD = "record", /// Synthetic stand-in?
        SYNTHETIC = "synthetic", /// Model.
        MODEL = "model", /// Integrator.
        INTEGRATOR = "integrator", /// γ².
        GAMMA2 = "gamma2", /// τ.
        TAU = "tau", /// Bare frame's period, s.
        PERIOD_S = "period_s", /// Peak |u|, m.
        PEAK_DISP_M = "peak_disp_m", /// Time of the peak, s.
        PEAK_TIME_S = "peak_time_s", /// Bare frame's peak |u|, m.
        BARE_PEAK_DISP_M = "bare_peak_disp_m", /// peak / bare.
        NORMALIZED = "normalized", /// Slip episodes.
        SLIP_COUNT = "slip_count", /// Largest |f_d|, N.
        MAX_DAMPER_FORCE_N = "max_damper_force_n", /// Slider dissipation, J.
        DISSIPATED_ENERGY_J = "dissipated_energy_j", /// Relative energy residual.
        ENERGY_RESIDUAL = "energy_residual", /// Bare frame's peak |u̇|, m/s.
        BARE_PEAK_VEL_MPS = "bare_peak_vel_mps", /// α × bare peak |u̇|.
        PI_ALPHA = "pi_alpha", /// Work of the ground motion on the frame, J.
        INPUT_ENERGY_J = "input_energy_j", /// Slider dissipation over input, E_D/E_I.
        DISSIPATION_RATIO = "dissipation_ratio",
    }
);

table!(
    /// `frames/modes.parquet`: one row per building, bare-frame mode and floor.
    frames_modes, "modes.parquet", {
        /// Building name.
        BUILDING = "building", /// Storeys N.
        STOREYS = "storeys", /// Mode number (1 = fundamental).
        MODE = "mode", /// Period, s.
        PERIOD_S = "period_s", /// Participation factor Γ_n.
        PARTICIPATION = "participation", /// Effective modal mass, kg.
        EFFECTIVE_MASS_KG = "effective_mass_kg", /// Floor (1 = lowest).
        FLOOR = "floor", /// Mass-normalised shape at the floor (roof component > 0), 1/√kg.
        SHAPE = "shape", /// Storey stiffness under the floor, N/m.
        STOREY_STIFFNESS_N_PER_M = "storey_stiffness_n_per_m", /// Floor mass, kg.
        MASS_KG = "mass_kg",
    }
);

table!(
    /// `frames/response.parquet`: one row per record, building, model, γ², τ, slip
    /// distribution and storey.
    frames_response, "response.parquet", {
        /// Record name.
        RECORD = "record", /// Synthetic stand-in?
        SYNTHETIC = "synthetic", /// Building name.
        BUILDING = "building", /// Model.
        MODEL = "model", /// Integrator.
        INTEGRATOR = "integrator", /// γ² = k_b,i / k_i.
        GAMMA2 = "gamma2", /// τ.
        TAU = "tau", /// Slip distribution.
        SLIP_DISTRIBUTION = "slip_distribution", /// Storey (1 = lowest); its floor is the one above.
        STOREY = "storey", /// Slip force of the storey, N.
        SLIP_FORCE_N = "slip_force_n", /// Peak |drift|, m.
        PEAK_DRIFT_M = "peak_drift_m", /// Bare frame's peak |drift|, m.
        BARE_PEAK_DRIFT_M = "bare_peak_drift_m", /// peak / bare.
        DRIFT_RATIO = "drift_ratio", /// Peak absolute acceleration of the floor above, m/s².
        PEAK_FLOOR_ACCEL_MPS2 = "peak_floor_accel_mps2", /// Bare frame's, m/s².
        BARE_PEAK_FLOOR_ACCEL_MPS2 = "bare_peak_floor_accel_mps2", /// peak / bare.
        ACCEL_RATIO = "accel_ratio", /// Peak |damper force|, N.
        PEAK_DAMPER_FORCE_N = "peak_damper_force_n", /// Σ|Δu_p| of the storey, m.
        ACCUMULATED_SLIP_M = "accumulated_slip_m", /// The whole building's slider dissipation, J.
        DISSIPATED_ENERGY_J = "dissipated_energy_j", /// The whole building's input energy, J.
        INPUT_ENERGY_J = "input_energy_j", /// The run's relative energy residual.
        ENERGY_RESIDUAL = "energy_residual", /// Peak base shear, N.
        PEAK_BASE_SHEAR_N = "peak_base_shear_n", /// Bare frame's peak base shear, N.
        BARE_PEAK_BASE_SHEAR_N = "bare_peak_base_shear_n", /// peak / bare.
        BASE_SHEAR_RATIO = "base_shear_ratio", /// Peak |roof displacement| relative to the ground, m.
        PEAK_ROOF_DISP_M = "peak_roof_disp_m", /// Bare frame's, m.
        BARE_PEAK_ROOF_DISP_M = "bare_peak_roof_disp_m", /// peak / bare.
        ROOF_DISP_RATIO = "roof_disp_ratio",
    }
);

table!(
    /// `frames/optimum.parquet`: one row per record, building, γ² and slip distribution: the
    /// elasto-plastic dampers' slip load minimising the peak roof displacement.
    frames_optimum, "optimum.parquet", {
        /// Record name.
        RECORD = "record", /// Synthetic stand-in?
        SYNTHETIC = "synthetic", /// Building name.
        BUILDING = "building", /// Model searched (elasto_plastic).
        MODEL = "model", /// γ² = k_b,i / k_i.
        GAMMA2 = "gamma2", /// Slip distribution.
        SLIP_DISTRIBUTION = "slip_distribution", /// No-slip threshold τ*: no storey slips for τ ≥ τ*.
        TAU_STAR = "tau_star", /// τ of the smallest peak roof displacement.
        TAU_OPT = "tau_opt", /// The roof displacement there over the bare frame's.
        ROOF_DISP_RATIO_AT_OPT = "roof_disp_ratio_at_opt", /// The largest storey drift there over the bare frame's largest.
        MAX_DRIFT_RATIO_AT_OPT = "max_drift_ratio_at_opt", /// The base shear there over the bare frame's.
        BASE_SHEAR_RATIO_AT_OPT = "base_shear_ratio_at_opt", /// Lower end of the τ range within the band of the minimum.
        TAU_BAND_LO = "tau_band_lo", /// Upper end of that range.
        TAU_BAND_HI = "tau_band_hi", /// The band, as a fraction over the minimum.
        BAND = "band", /// The minimum lies in the lowest scan interval (τ*/1000 …): τ_opt is the range's floor.
        AT_SEARCH_FLOOR = "at_search_floor", /// Runs the search made.
        RUNS = "runs",
    }
);

table!(
    /// `analysis/no_slip.parquet`: one row per record, γ², period.
    no_slip, "no_slip.parquet", {
        /// Record name.
        RECORD = "record", /// Synthetic stand-in?
        SYNTHETIC = "synthetic", /// γ².
        GAMMA2 = "gamma2", /// Bare frame's period, s.
        PERIOD_S = "period_s", /// Exact no-slip threshold τ* = γ²/(1+γ²)·PSA_s/g.
        TAU_STAR = "tau_star", /// The stiffened frame's pseudo-acceleration, g.
        PSA_STIFFENED_G = "psa_stiffened_g", /// Largest grid τ that slipped (nullable).
        TAU_SLIPPED_MAX_GRID = "tau_slipped_max_grid", /// Smallest grid τ that did not (nullable).
        TAU_STUCK_MIN_GRID = "tau_stuck_min_grid", /// τ* between the two?
        CONSISTENT = "consistent",
    }
);

table!(
    /// `analysis/no_slip_boundary.parquet`: one row per γ², τ of the frequency response.
    no_slip_boundary, "no_slip_boundary.parquet", {
        /// γ².
        GAMMA2 = "gamma2", /// τ.
        TAU = "tau", /// β above which the elasto-plastic steady state never slips (nullable).
        BETA_NO_SLIP_EXACT = "beta_no_slip_exact", /// The paper's rule 1 + 2γ².
        BETA_RULE_PAPER = "beta_rule_paper", /// Smallest grid β above which no run slipped (nullable).
        BETA_NO_SLIP_GRID = "beta_no_slip_grid", /// β of the largest normalised amplitude (nullable).
        BETA_PEAK_GRID = "beta_peak_grid", /// √(1+γ²), the stiffened frame's resonance.
        SQRT_1_PLUS_GAMMA2 = "sqrt_1_plus_gamma2",
    }
);

table!(
    /// `analysis/optimal_slip.parquet`: one row per record, model, γ², period.
    optimal_slip, "optimal_slip.parquet", {
        /// Record name.
        RECORD = "record", /// Model.
        MODEL = "model", /// γ².
        GAMMA2 = "gamma2", /// Bare frame's period, s.
        PERIOD_S = "period_s", /// τ of the smallest normalised peak.
        TAU_OPT = "tau_opt", /// The normalised peak there.
        NORMALIZED_AT_OPT = "normalized_at_opt", /// The no-slip threshold τ*.
        TAU_STAR = "tau_star", /// τ_opt / τ*.
        TAU_OPT_OVER_TAU_STAR = "tau_opt_over_tau_star", /// Lower end of the 5 % band.
        TAU_BAND_LO = "tau_band_lo", /// Upper end of the 5 % band.
        TAU_BAND_HI = "tau_band_hi", /// `continuous` or `grid`.
        METHOD = "method", /// The minimum is in the search's lowest interval (or at the grid's smallest τ).
        AT_SEARCH_FLOOR = "at_search_floor",
    }
);

table!(
    /// `analysis/model_agreement.parquet`: one row per pair of damper_assembly and
    /// elasto_plastic runs of the same case.
    model_agreement, "model_agreement.parquet", {
        /// `spectra` or `frequency_response`.
        STUDY = "study", /// Record name (empty for the frequency response).
        RECORD = "record", /// γ².
        GAMMA2 = "gamma2", /// τ.
        TAU = "tau", /// Period, s (null for the frequency response).
        PERIOD_S = "period_s", /// β (null for the spectra).
        BETA = "beta", /// Π_α, α times the run's velocity scale.
        PI_ALPHA = "pi_alpha", /// damper_assembly / elasto_plastic − 1 of the peak or amplitude.
        ASSEMBLY_OVER_ELASTO_PLASTIC_MINUS_1 = "assembly_over_elasto_plastic_minus_1",
    }
);

table!(
    /// `analysis/model_agreement_summary.parquet`: per study and decade of Π_α.
    model_agreement_summary, "model_agreement_summary.parquet", {
        /// `spectra` or `frequency_response`.
        STUDY = "study", /// Decade's lower end.
        PI_ALPHA_DECADE_LO = "pi_alpha_decade_lo", /// Decade's upper end.
        PI_ALPHA_DECADE_HI = "pi_alpha_decade_hi", /// Pairs in the decade.
        ROWS = "rows", /// Share within 1 %.
        SHARE_WITHIN_1PCT = "share_within_1pct", /// Share within 5 %.
        SHARE_WITHIN_5PCT = "share_within_5pct", /// Share within 10 %.
        SHARE_WITHIN_10PCT = "share_within_10pct",
    }
);

table!(
    /// `analysis/claims.parquet`: one row per quantitative claim of the paper.
    claims, "claims.parquet", {
        /// Short identifier.
        ID = "id", /// The paper's section.
        SECTION = "section", /// The claim, as the paper makes it.
        CLAIM = "claim", /// What the grid measures for it.
        MEASURED = "measured", /// `holds`, `holds with a qualification` or `does not hold`.
        VERDICT = "verdict", /// Where it fails (empty if nowhere).
        FAILS_WHERE = "fails_where",
    }
);
