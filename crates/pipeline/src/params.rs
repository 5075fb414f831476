//! A stage's parameters as the fingerprint sees them: the serialisation of the plans it reads
//! (never hand-written JSON, so a plan field cannot be missing from it).

use crate::stage::Stage;
use serde_json::{Value as Json, json};
use study::Plan;

fn value<T: serde::Serialize>(t: &T) -> Json {
    serde_json::to_value(t).unwrap_or_else(|e| unreachable!("plain data always serialises: {e}"))
}

/// The resolved tables a stage depends on, as canonical JSON keyed by table name (the stage
/// fingerprint hashes this: comments, formatting and other tables do not count).
pub fn stage_params(plan: &Plan, stage: Stage) -> Json {
    let physics = value(&plan.physics);
    match stage {
        Stage::Motions => json!({ "physics": physics, "motions": value(&plan.motions) }),
        Stage::Validation => json!({ "physics": physics, "validation": value(&plan.validation) }),
        Stage::FrequencyResponse => {
            json!({ "physics": physics, "frequency_response": value(&plan.frequency_response) })
        }
        Stage::Spectra => json!({ "physics": physics, "spectra": value(&plan.spectra) }),
        Stage::Analysis => json!({ "physics": physics, "frequency_response": value(&plan.frequency_response),
                                   "spectra": value(&plan.spectra) }),
        Stage::Frames => json!({ "physics": physics, "frames": value(&plan.frames) }),
        Stage::Report => json!({ "report": value(&plan.report) }),
    }
}

/// Every resolved table (for the archive's top-level manifest and the report).
pub fn all_params(plan: &Plan) -> Json {
    value(plan)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load_plan;
    use study::{
        DamperKind, FrameBuildingPlan, FramesPlan, FrequencyPlan, Integrator, MotionsPlan, PeakReading,
        Physics, RecordSelection, ReportPlan, SpectraPlan, SteadyPlan, ValidationPlan,
    };

    fn defaults() -> Plan {
        crate::schema::RawConfig::default().resolve(std::path::Path::new("t.toml")).expect("defaults resolve")
    }

    /// A change of one plan field, named by its TOML key.
    type FieldChange = (&'static str, Box<dyn Fn(&mut Plan)>);

    /// Each closure changes one field of the plan; the destructuring below fails to compile when
    /// a field is added, so a new field cannot go without a line here.
    fn one_field_changes() -> Vec<FieldChange> {
        let p = defaults();
        let Physics { mass_kg: _, g_mps2: _, xi: _, alpha_s_per_m: _ } = p.physics;
        let MotionsPlan {
            dir_as_written: _,
            dir: _,
            selection: _,
            records: _,
            synthetic_fallback: _,
            target_pga_g: _,
        } = p.motions;
        let ValidationPlan {
            omega_rad_s: _,
            slip_force_n: _,
            gamma2: _,
            force_amplitude_n: _,
            forcing_rad_s: _,
            t_end_s: _,
            models: _,
            output_interval_s: _,
        } = p.validation;
        let FrequencyPlan {
            force_amplitude_n: _,
            forcing_rad_s: _,
            beta: _,
            gamma2: _,
            tau: _,
            models: _,
            steady,
        } = p.frequency_response;
        let SteadyPlan { rel_tol: _, window_cycles: _, min_cycles: _, max_cycles: _, extrapolate: _ } =
            steady;
        let SpectraPlan { periods_s: _, gamma2: _, tau: _, models: _, max_step_fraction: _, peak: _ } =
            p.spectra;
        let FramesPlan {
            buildings,
            xi: _,
            rayleigh_modes: _,
            models: _,
            gamma2: _,
            tau: _,
            slip_distribution: _,
            optimum_band: _,
        } = p.frames;
        let FrameBuildingPlan { name: _, mass_kg: _, stiffness_profile: _, fundamental_period_s: _ } =
            buildings[0].clone();
        let ReportPlan {
            fig05_gamma2: _,
            fig06_gamma2: _,
            fig06_tau: _,
            spectra_gamma2: _,
            figure_records: _,
        } = p.report;
        let exact = Some(Integrator::Exact { max_step_s: Some(0.01) });
        vec![
            ("physics.mass_kg", Box::new(|p| p.physics.mass_kg *= 2.0)),
            ("physics.g_mps2", Box::new(|p| p.physics.g_mps2 *= 2.0)),
            ("physics.xi", Box::new(|p| p.physics.xi *= 2.0)),
            ("physics.alpha_s_per_m", Box::new(|p| p.physics.alpha_s_per_m *= 2.0)),
            ("motions.dir", Box::new(|p| p.motions.dir_as_written.push('x'))),
            ("motions.records", Box::new(|p| p.motions.selection = RecordSelection::Pattern("*.AT2".into()))),
            ("motions.synthetic_fallback", Box::new(|p| p.motions.synthetic_fallback ^= true)),
            ("motions.target_pga_g", Box::new(|p| p.motions.target_pga_g *= 2.0)),
            ("validation.omega_rad_s", Box::new(|p| p.validation.omega_rad_s *= 2.0)),
            ("validation.slip_force_n", Box::new(|p| p.validation.slip_force_n *= 2.0)),
            ("validation.gamma2", Box::new(|p| p.validation.gamma2 *= 2.0)),
            ("validation.force_amplitude_n", Box::new(|p| p.validation.force_amplitude_n *= 2.0)),
            ("validation.forcing_rad_s", Box::new(|p| p.validation.forcing_rad_s *= 2.0)),
            ("validation.t_end_s", Box::new(|p| p.validation.t_end_s *= 2.0)),
            ("validation.models", Box::new(move |p| p.validation.models[0].1 = exact)),
            ("validation.output_interval_s", Box::new(|p| p.validation.output_interval_s *= 2.0)),
            (
                "frequency_response.force_amplitude_n",
                Box::new(|p| p.frequency_response.force_amplitude_n *= 2.0),
            ),
            ("frequency_response.forcing_rad_s", Box::new(|p| p.frequency_response.forcing_rad_s *= 2.0)),
            ("frequency_response.beta", Box::new(|p| p.frequency_response.beta[0] *= 2.0)),
            ("frequency_response.gamma2", Box::new(|p| p.frequency_response.gamma2[0] *= 2.0)),
            ("frequency_response.tau", Box::new(|p| p.frequency_response.tau[0] *= 2.0)),
            (
                "frequency_response.models",
                Box::new(|p| p.frequency_response.models[0].0 = DamperKind::Coulomb),
            ),
            ("frequency_response.steady.rel_tol", Box::new(|p| p.frequency_response.steady.rel_tol *= 2.0)),
            (
                "frequency_response.steady.window_cycles",
                Box::new(|p| p.frequency_response.steady.window_cycles += 1),
            ),
            (
                "frequency_response.steady.min_cycles",
                Box::new(|p| p.frequency_response.steady.min_cycles += 1),
            ),
            (
                "frequency_response.steady.max_cycles",
                Box::new(|p| p.frequency_response.steady.max_cycles += 1),
            ),
            (
                "frequency_response.steady.extrapolate",
                Box::new(|p| p.frequency_response.steady.extrapolate ^= true),
            ),
            ("spectra.periods_s", Box::new(|p| p.spectra.periods_s[0] *= 2.0)),
            ("spectra.gamma2", Box::new(|p| p.spectra.gamma2[0] *= 2.0)),
            ("spectra.tau", Box::new(|p| p.spectra.tau[0] *= 2.0)),
            ("spectra.models", Box::new(move |p| p.spectra.models[1].1 = exact)),
            ("spectra.max_step_fraction", Box::new(|p| p.spectra.max_step_fraction *= 2.0)),
            ("spectra.peak", Box::new(|p| p.spectra.peak = PeakReading::Samples)),
            ("frames.buildings.name", Box::new(|p| p.frames.buildings[0].name.push('x'))),
            ("frames.buildings.mass_kg", Box::new(|p| p.frames.buildings[0].mass_kg[0] *= 2.0)),
            (
                "frames.buildings.stiffness_profile",
                Box::new(|p| p.frames.buildings[0].stiffness_profile[0] *= 2.0),
            ),
            (
                "frames.buildings.fundamental_period_s",
                Box::new(|p| p.frames.buildings[0].fundamental_period_s *= 2.0),
            ),
            ("frames.xi", Box::new(|p| p.frames.xi *= 2.0)),
            ("frames.rayleigh_modes", Box::new(|p| p.frames.rayleigh_modes.1 += 1)),
            ("frames.models", Box::new(|p| p.frames.models.push(DamperKind::DamperAssembly))),
            ("frames.gamma2", Box::new(|p| p.frames.gamma2[0] *= 2.0)),
            ("frames.tau", Box::new(|p| p.frames.tau[0] *= 2.0)),
            (
                "frames.slip_distribution",
                Box::new(|p| {
                    p.frames.slip_distribution.pop();
                }),
            ),
            ("frames.optimum_band", Box::new(|p| p.frames.optimum_band *= 2.0)),
            ("report.fig05_gamma2", Box::new(|p| p.report.fig05_gamma2 *= 2.0)),
            ("report.fig06_gamma2", Box::new(|p| p.report.fig06_gamma2[0] *= 2.0)),
            ("report.fig06_tau", Box::new(|p| p.report.fig06_tau[0] *= 2.0)),
            ("report.spectra_gamma2", Box::new(|p| p.report.spectra_gamma2[0] *= 2.0)),
            ("report.figure_records", Box::new(|p| p.report.figure_records += 1)),
        ]
    }

    #[test]
    fn changing_any_field_of_a_plan_changes_its_stages_parameters_and_only_theirs() {
        let base = defaults();
        for (key, change) in one_field_changes() {
            let mut p = base.clone();
            change(&mut p);
            assert_ne!(p, base, "{key}: the change must change the plan");
            let table = key.split('.').next().unwrap_or_default();
            for stage in Stage::ALL {
                let reads = stage.tables().contains(&table);
                let differs = stage_params(&p, stage) != stage_params(&base, stage);
                assert_eq!(
                    differs, reads,
                    "{key}: stage {stage} reads [{table}]: {reads}, params changed: {differs}"
                );
            }
        }
    }

    #[test]
    fn fields_left_out_are_covered_elsewhere() {
        // the resolved directory is a path on this machine (the directory as written is in);
        // the expanded record list is the stage's input files (hashed by content)
        let mut p = defaults();
        let base = stage_params(&p, Stage::Motions);
        p.motions.dir = "/elsewhere".into();
        p.motions.records.push("X.AT2".into());
        p.config_path = "/other/pipeline.toml".into();
        assert_eq!(stage_params(&p, Stage::Motions), base);
        let dir = tempfile::tempdir().expect("tempdir");
        std::fs::write(dir.path().join("X.AT2"), "x").expect("write");
        let cfg = dir.path().join("c.toml");
        std::fs::write(&cfg, "[motions]\ndir = \".\"\nrecords = [\"X.AT2\"]\n").expect("write");
        let inputs =
            crate::status::stage_inputs(&load_plan(&cfg).expect("valid"), Stage::Motions).expect("io");
        assert_eq!(inputs.len(), 1, "the listed record is an input of the fingerprint");
    }
}
