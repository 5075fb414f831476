//! Resolving a raw config into a validated [`Plan`]: `base` files merged key by key, grids
//! expanded, record patterns matched, names parsed, and every error naming the file and the
//! TOML key.

use crate::grid::expand;
use crate::schema::{
    ConfigError, RawConfig, RawFrames, RawFrequencyResponse, RawIntegrator, RawMotions, RawPhysics,
    RawReport, RawSpectra, RawValidation,
};
use std::collections::BTreeMap;
use std::path::Path;
use study::{
    DamperKind, FrameBuildingPlan, FramesPlan, FrequencyPlan, Integrator, ModelChoice, MotionsPlan,
    PeakReading, Physics, Plan, RecordSelection, ReportPlan, SpectraPlan, SteadyPlan, ValidationPlan,
};

/// Read and resolve a config file (following `base`).
pub fn load_plan(path: &Path) -> Result<Plan, ConfigError> {
    RawConfig::load(path)?.resolve(path)
}

/// Merge `over` into `base`, key by key (tables recursively; other values replaced).
fn merge(base: &mut toml::Table, over: toml::Table) {
    for (k, v) in over {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

/// The names of the files in `dir` that match `pattern`, in name order (empty if `dir` is absent).
fn matching_files(dir: &Path, pattern: &str) -> Result<Vec<String>, String> {
    if pattern.contains('/') || pattern.contains('\\') {
        return Err(format!("\"{pattern}\" is matched against file names in `dir`: no directory separators"));
    }
    let p = glob::Pattern::new(pattern).map_err(|e| format!("\"{pattern}\" is not a valid pattern: {e}"))?;
    let Ok(entries) = std::fs::read_dir(dir) else { return Ok(Vec::new()) };
    let mut names: Vec<String> = entries
        .flatten()
        .filter(|e| e.path().is_file())
        .filter_map(|e| e.file_name().to_str().map(str::to_string))
        .filter(|n| p.matches(n))
        .collect();
    names.sort();
    Ok(names)
}

fn load_table(path: &Path, depth: u32) -> Result<toml::Table, ConfigError> {
    let text =
        std::fs::read_to_string(path).map_err(|source| ConfigError::Read { path: path.into(), source })?;
    let mut table: toml::Table = toml::from_str(&text)
        .map_err(|e| ConfigError::Parse { path: path.into(), message: e.to_string() })?;
    if let Some(base) = table.remove("base") {
        let Some(b) = base.as_str() else {
            return Err(ConfigError::Invalid {
                path: path.into(),
                key: "base".into(),
                problem: "expected a file name".into(),
            });
        };
        if depth > 8 {
            return Err(ConfigError::Invalid {
                path: path.into(),
                key: "base".into(),
                problem: "more than 8 levels of base files (a cycle?)".into(),
            });
        }
        let base_path = path.parent().unwrap_or(Path::new(".")).join(b);
        let mut merged = load_table(&base_path, depth + 1)?;
        // The synthetic fallback belongs to the record list it was written beside: a file that
        // names its own records (or directory) must opt in itself.
        if let Some(toml::Value::Table(m)) = table.get_mut("motions")
            && (m.contains_key("records") || m.contains_key("dir"))
            && !m.contains_key("synthetic_fallback")
        {
            m.insert("synthetic_fallback".into(), toml::Value::Boolean(false));
        }
        merge(&mut merged, table);
        table = merged;
    }
    Ok(table)
}

impl RawConfig {
    /// Read `path` (following `base`), with the paper's values for everything not given.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let table = load_table(path, 0)?;
        let raw: RawConfig = toml::Table::try_into(table)
            .map_err(|e| ConfigError::Parse { path: path.into(), message: e.to_string() })?;
        Ok(raw)
    }

    /// Validate and expand. `path` is the file this came from: relative directories are joined
    /// to its directory, and every error names it with the offending key.
    pub fn resolve(&self, path: &Path) -> Result<Plan, ConfigError> {
        let c = Check { path };
        Ok(Plan {
            config_path: path.into(),
            physics: self.physics.resolve(&c)?,
            motions: self.motions.resolve(&c)?,
            validation: self.validation.resolve(&c)?,
            frequency_response: self.frequency_response.resolve(&c)?,
            spectra: self.spectra.resolve(&c)?,
            frames: self.frames.resolve(&c)?,
            report: self.report.resolve(&c)?,
        })
    }
}

/// The checks every table's resolution uses; errors name the config file and the key.
struct Check<'a> {
    path: &'a Path,
}

impl Check<'_> {
    fn bad(&self, key: &str, problem: String) -> ConfigError {
        ConfigError::Invalid { path: self.path.into(), key: key.into(), problem }
    }

    fn positive(&self, key: &str, v: f64) -> Result<f64, ConfigError> {
        if v > 0.0 && v.is_finite() {
            Ok(v)
        } else {
            Err(self.bad(key, format!("{v} must be a finite number > 0")))
        }
    }

    /// A grid (list or range) of finite positive values.
    fn grid(&self, key: &str, v: &toml::Value) -> Result<Vec<f64>, ConfigError> {
        let g = expand(v).map_err(|e| self.bad(key, e))?;
        if let Some(x) = g.iter().find(|x| !(**x > 0.0 && x.is_finite())) {
            return Err(self.bad(key, format!("{x} is not a finite number > 0")));
        }
        Ok(g)
    }

    /// Model names and the integrators chosen for them (`None`: the stage's default).
    fn models(
        &self,
        key: &str,
        names: &[String],
        settings: &BTreeMap<String, RawIntegrator>,
    ) -> Result<Vec<ModelChoice>, ConfigError> {
        if names.is_empty() {
            return Err(self.bad(key, "no models: name at least one".into()));
        }
        let mut out: Vec<ModelChoice> = Vec::new();
        for (i, n) in names.iter().enumerate() {
            let kind: DamperKind = n.parse().map_err(|e| self.bad(&format!("{key}[{i}]"), e))?;
            out.push((kind, None));
        }
        let ikey = key.replace("models", "integrators");
        for (name, raw) in settings {
            let kind: DamperKind = name.parse().map_err(|e| self.bad(&format!("{ikey}.{name}"), e))?;
            let integ = Integrator::from_parts(&raw.method, raw.dt_s, raw.rtol, raw.max_step_s)
                .map_err(|e| self.bad(&format!("{ikey}.{name}.method"), e))?;
            for (key_s, v) in [("dt_s", raw.dt_s), ("rtol", raw.rtol), ("max_step_s", raw.max_step_s)] {
                if let Some(v) = v {
                    self.positive(&format!("{ikey}.{name}.{key_s}"), v)?;
                }
            }
            for slot in out.iter_mut().filter(|(k, _)| *k == kind) {
                slot.1 = Some(integ);
            }
        }
        Ok(out)
    }
}

impl RawPhysics {
    fn resolve(&self, c: &Check<'_>) -> Result<Physics, ConfigError> {
        Ok(Physics {
            mass_kg: c.positive("physics.mass_kg", self.mass_kg)?,
            g_mps2: c.positive("physics.g_mps2", self.g_mps2)?,
            xi: if (0.0..1.0).contains(&self.xi) {
                self.xi
            } else {
                return Err(c.bad("physics.xi", format!("{} must be in [0, 1)", self.xi)));
            },
            alpha_s_per_m: c.positive("physics.alpha_s_per_m", self.alpha_s_per_m)?,
        })
    }
}

impl RawMotions {
    fn resolve(&self, c: &Check<'_>) -> Result<MotionsPlan, ConfigError> {
        let dir = c.path.parent().unwrap_or(Path::new(".")).join(&self.dir);
        let records = match &self.records {
            RecordSelection::List(l) if l.is_empty() => {
                return Err(c.bad("motions.records", "the list is empty; name at least one AT2 file".into()));
            }
            RecordSelection::List(l) => l.clone(),
            RecordSelection::Pattern(p) => {
                matching_files(&dir, p).map_err(|e| c.bad("motions.records", e))?
            }
        };
        Ok(MotionsPlan {
            dir_as_written: self.dir.clone(),
            dir,
            selection: self.records.clone(),
            records,
            synthetic_fallback: self.synthetic_fallback,
            target_pga_g: c.positive("motions.target_pga_g", self.target_pga_g)?,
        })
    }
}

impl RawValidation {
    fn resolve(&self, c: &Check<'_>) -> Result<ValidationPlan, ConfigError> {
        Ok(ValidationPlan {
            omega_rad_s: c.positive("validation.omega_rad_s", self.omega_rad_s)?,
            slip_force_n: c.positive("validation.slip_force_n", self.slip_force_n)?,
            gamma2: c.positive("validation.gamma2", self.gamma2)?,
            force_amplitude_n: c.positive("validation.force_amplitude_n", self.force_amplitude_n)?,
            forcing_rad_s: c.positive("validation.forcing_rad_s", self.forcing_rad_s)?,
            t_end_s: c.positive("validation.t_end_s", self.t_end_s)?,
            models: c.models("validation.models", &self.models, &self.integrators)?,
            output_interval_s: if self.output_interval_s >= 0.0 {
                self.output_interval_s
            } else {
                return Err(c.bad("validation.output_interval_s", "must be >= 0".into()));
            },
        })
    }
}

impl RawFrequencyResponse {
    fn resolve(&self, c: &Check<'_>) -> Result<FrequencyPlan, ConfigError> {
        let st = &self.steady;
        if !(st.rel_tol >= 1e-12 && st.rel_tol < 1.0) {
            return Err(c.bad(
                "frequency_response.steady.rel_tol",
                format!("{} is outside [1e-12, 1): the integrators run at a fraction of it", st.rel_tol),
            ));
        }
        if st.max_cycles < st.min_cycles || st.window_cycles == 0 {
            return Err(c.bad(
                "frequency_response.steady",
                "need window_cycles >= 1 and max_cycles >= min_cycles".into(),
            ));
        }
        Ok(FrequencyPlan {
            force_amplitude_n: c.positive("frequency_response.force_amplitude_n", self.force_amplitude_n)?,
            forcing_rad_s: c.positive("frequency_response.forcing_rad_s", self.forcing_rad_s)?,
            beta: c.grid("frequency_response.beta", &self.beta)?,
            gamma2: c.grid("frequency_response.gamma2", &self.gamma2)?,
            tau: c.grid("frequency_response.tau", &self.tau)?,
            models: c.models("frequency_response.models", &self.models, &self.integrators)?,
            steady: SteadyPlan {
                rel_tol: c.positive("frequency_response.steady.rel_tol", st.rel_tol)?,
                window_cycles: st.window_cycles,
                min_cycles: st.min_cycles,
                max_cycles: st.max_cycles,
                extrapolate: st.extrapolate,
            },
        })
    }
}

impl RawSpectra {
    fn resolve(&self, c: &Check<'_>) -> Result<SpectraPlan, ConfigError> {
        Ok(SpectraPlan {
            periods_s: c.grid("spectra.periods_s", &self.periods_s)?,
            gamma2: c.grid("spectra.gamma2", &self.gamma2)?,
            tau: c.grid("spectra.tau", &self.tau)?,
            models: c.models("spectra.models", &self.models, &self.integrators)?,
            max_step_fraction: match self.max_step_fraction {
                x if x > 0.0 && x <= 0.5 => x,
                x => return Err(c.bad("spectra.max_step_fraction", format!("{x} must be in (0, 0.5]"))),
            },
            peak: match self.peak.as_str() {
                "continuous" => PeakReading::Continuous,
                "samples" => PeakReading::Samples,
                other => {
                    return Err(c.bad(
                        "spectra.peak",
                        format!("\"{other}\": expected \"continuous\" or \"samples\""),
                    ));
                }
            },
        })
    }
}

impl RawFrames {
    fn resolve(&self, c: &Check<'_>) -> Result<FramesPlan, ConfigError> {
        if self.buildings.is_empty() {
            return Err(
                c.bad("frames.buildings", "no buildings: give at least one [[frames.buildings]]".into())
            );
        }
        let mut buildings = Vec::with_capacity(self.buildings.len());
        for (i, b) in self.buildings.iter().enumerate() {
            let key = |k: &str| format!("frames.buildings[{i}].{k}");
            if b.name.is_empty() || buildings.iter().any(|o: &FrameBuildingPlan| o.name == b.name) {
                return Err(c.bad(&key("name"), format!("\"{}\" must be non-empty and unique", b.name)));
            }
            if b.mass_kg.is_empty() {
                return Err(c.bad(&key("mass_kg"), "no floors: give one mass per floor".into()));
            }
            if b.stiffness_profile.len() != b.mass_kg.len() {
                return Err(c.bad(
                    &key("stiffness_profile"),
                    format!(
                        "{} entries for {} floors (one per storey)",
                        b.stiffness_profile.len(),
                        b.mass_kg.len()
                    ),
                ));
            }
            for (k, list) in [("mass_kg", &b.mass_kg), ("stiffness_profile", &b.stiffness_profile)] {
                for &v in list {
                    c.positive(&key(k), v)?;
                }
            }
            buildings.push(FrameBuildingPlan {
                name: b.name.clone(),
                mass_kg: b.mass_kg.clone(),
                stiffness_profile: b.stiffness_profile.clone(),
                fundamental_period_s: c.positive(&key("fundamental_period_s"), b.fundamental_period_s)?,
            });
        }
        if !(self.xi > 0.0 && self.xi < 1.0) {
            return Err(c.bad("frames.xi", format!("{} must be in (0, 1)", self.xi)));
        }
        let rayleigh_modes = match self.rayleigh_modes[..] {
            [p, q] if p >= 1 && q >= 1 => (p, q),
            _ => {
                return Err(c.bad(
                    "frames.rayleigh_modes",
                    format!("{:?}: expected two mode numbers >= 1 such as [1, 2]", self.rayleigh_modes),
                ));
            }
        };
        if self.models.is_empty() {
            return Err(c.bad("frames.models", "no models: name at least one".into()));
        }
        let mut models = Vec::with_capacity(self.models.len());
        for (i, n) in self.models.iter().enumerate() {
            let kind: DamperKind = n.parse().map_err(|e| c.bad(&format!("frames.models[{i}]"), e))?;
            if !matches!(kind, DamperKind::ElastoPlastic | DamperKind::DamperAssembly) {
                return Err(c.bad(
                    &format!("frames.models[{i}]"),
                    format!(
                        "\"{n}\": expected elasto_plastic or damper_assembly (the bare frame, elastic, is \
                         always run as the reference)"
                    ),
                ));
            }
            models.push(kind);
        }
        if self.slip_distribution.is_empty() {
            return Err(c.bad("frames.slip_distribution", "empty: name weight_above and/or uniform".into()));
        }
        for (i, d) in self.slip_distribution.iter().enumerate() {
            if !matches!(d.as_str(), "weight_above" | "uniform") {
                return Err(c.bad(
                    &format!("frames.slip_distribution[{i}]"),
                    format!("\"{d}\": expected weight_above or uniform"),
                ));
            }
        }
        if !(self.optimum_band > 0.0 && self.optimum_band < 1.0) {
            return Err(c.bad(
                "frames.optimum_band",
                format!("{} must be in (0, 1), e.g. 0.05 for within 5 % of the minimum", self.optimum_band),
            ));
        }
        Ok(FramesPlan {
            buildings,
            xi: self.xi,
            rayleigh_modes,
            models,
            gamma2: c.grid("frames.gamma2", &self.gamma2)?,
            tau: c.grid("frames.tau", &self.tau)?,
            slip_distribution: self.slip_distribution.clone(),
            optimum_band: self.optimum_band,
        })
    }
}

impl RawReport {
    fn resolve(&self, c: &Check<'_>) -> Result<ReportPlan, ConfigError> {
        Ok(ReportPlan {
            fig05_gamma2: self.fig05_gamma2,
            fig06_gamma2: self.fig06_gamma2.clone(),
            fig06_tau: self.fig06_tau.clone(),
            spectra_gamma2: self.spectra_gamma2.clone(),
            figure_records: if self.figure_records > 0 {
                self.figure_records
            } else {
                return Err(c.bad("report.figure_records", "must be at least 1".into()));
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::stage_params;
    use crate::schema::RawConfig;
    use crate::stage::Stage;

    fn resolve(text: &str) -> Result<Plan, ConfigError> {
        let raw: RawConfig = toml::from_str(text)
            .map_err(|e| ConfigError::Parse { path: "t.toml".into(), message: e.to_string() })?;
        raw.resolve(Path::new("dir/t.toml"))
    }

    #[test]
    fn an_empty_file_is_the_papers_study() {
        let p = resolve("").expect("defaults are valid");
        assert_eq!(p.frequency_response.beta.len(), 200);
        assert_eq!(p.spectra.periods_s.len(), 100);
        assert_eq!(p.spectra.gamma2, crate::schema::PAPER_GAMMA2.to_vec());
        assert_eq!(p.motions.dir, Path::new("dir/ground_motions"));
        assert_eq!(p.validation.models.len(), 4);
        // integrators not chosen: the stages' defaults (sweep's and solvers' policy)
        assert_eq!(p.frequency_response.models[0], (DamperKind::FrictionOnly, None));
        assert_eq!(p.spectra.models[0], (DamperKind::DamperAssembly, None));
    }

    #[test]
    fn errors_name_the_key() {
        let e = resolve("[spectra]\ntau = [0.1, -2]\n").expect_err("negative tau").to_string();
        assert!(e.contains("`spectra.tau`") && e.contains("-2"), "{e}");
        let e = resolve("[spectra]\nmodels = [\"maxwell\"]\n").expect_err("bad model").to_string();
        assert!(e.contains("spectra.models[0]") && e.contains("elasto_plastic"), "{e}");
        let e = resolve("[spectra.integrators.damper_assembly]\nmethod = \"euler\"\n")
            .expect_err("bad")
            .to_string();
        assert!(e.contains("spectra.integrators.damper_assembly.method") && e.contains("rodas4"), "{e}");
        let e = resolve("[physics]\nxi = 1.5\n").expect_err("xi").to_string();
        assert!(e.contains("physics.xi"), "{e}");
        let e = resolve("[physics]\nmass = 1.0\n").expect_err("unknown key").to_string();
        assert!(e.contains("mass") && e.contains("mass_kg"), "{e}");
        let e = resolve("[frequency_response]\nbeta = { min = 0, max = 1, count = 5, spacing = \"log\" }\n")
            .expect_err("log from 0")
            .to_string();
        assert!(e.contains("frequency_response.beta") && e.contains("min > 0"), "{e}");
    }

    #[test]
    fn frames_defaults_and_errors() {
        let p = resolve("").expect("valid");
        let names: Vec<&str> = p.frames.buildings.iter().map(|b| b.name.as_str()).collect();
        assert_eq!(names, ["3-storey", "10-storey"]);
        assert_eq!(p.frames.buildings[1].mass_kg.len(), 10);
        assert_eq!(p.frames.models, [DamperKind::ElastoPlastic]);
        let e = resolve(
            "[[frames.buildings]]\nname = \"a\"\nmass_kg = [1, 1]\nstiffness_profile = [1]\n\
                         fundamental_period_s = 0.5\n",
        )
        .expect_err("lengths")
        .to_string();
        assert!(e.contains("frames.buildings[0].stiffness_profile"), "{e}");
        let e = resolve("[frames]\nmodels = [\"elastic\"]\n").expect_err("elastic").to_string();
        assert!(e.contains("frames.models[0]") && e.contains("reference"), "{e}");
        let e = resolve("[frames]\nslip_distribution = [\"top\"]\n").expect_err("dist").to_string();
        assert!(e.contains("frames.slip_distribution[0]"), "{e}");
    }

    #[test]
    fn integrators_can_be_chosen_per_model() {
        let p =
            resolve("[spectra.integrators.damper_assembly]\nmethod = \"rk4\"\ndt_s = 1e-4\n").expect("valid");
        assert_eq!(p.spectra.models[0], (DamperKind::DamperAssembly, Some(Integrator::Rk4 { dt_s: 1e-4 })));
        assert_eq!(p.spectra.models[1].1, None, "not chosen: the stage's default");
    }

    #[test]
    fn stage_params_ignore_other_tables() {
        let a = resolve("").expect("valid");
        let b = resolve("[spectra]\ntau = [0.5]\n").expect("valid");
        assert_eq!(stage_params(&a, Stage::Validation), stage_params(&b, Stage::Validation));
        assert_ne!(stage_params(&a, Stage::Spectra), stage_params(&b, Stage::Spectra));
    }

    #[test]
    fn records_may_be_a_pattern_over_the_directory_in_name_order() {
        let dir = tempfile::tempdir().expect("tempdir");
        std::fs::create_dir_all(dir.path().join("gm")).expect("mkdir");
        for f in ["b.AT2", "a.AT2", "c.at2", "notes.txt"] {
            std::fs::write(dir.path().join("gm").join(f), "x").expect("write");
        }
        let cfg = dir.path().join("c.toml");
        std::fs::write(&cfg, "[motions]\ndir = \"gm\"\nrecords = \"*.AT2\"\n").expect("write");
        let p = load_plan(&cfg).expect("valid");
        assert_eq!(p.motions.records, ["a.AT2", "b.AT2"], "name order, case-sensitive");
        assert_eq!(stage_params(&p, Stage::Motions)["motions"]["records"], serde_json::json!("*.AT2"));
        std::fs::write(&cfg, "[motions]\ndir = \"gm\"\nrecords = \"gm/*.AT2\"\n").expect("write");
        let e = load_plan(&cfg).expect_err("a path").to_string();
        assert!(e.contains("motions.records") && e.contains("separators"), "{e}");
    }

    #[test]
    fn a_config_with_its_own_records_does_not_inherit_the_synthetic_fallback() {
        let dir = tempfile::tempdir().expect("tempdir");
        std::fs::write(dir.path().join("a.toml"), "[motions]\nsynthetic_fallback = true\n").expect("write");
        let write = |name: &str, body: &str| {
            std::fs::write(dir.path().join(name), format!("base = \"a.toml\"\n{body}")).expect("write")
        };
        write("same.toml", "[physics]\nxi = 0.03\n");
        write("own.toml", "[motions]\nrecords = [\"mine.AT2\"]\n");
        write("own_dir.toml", "[motions]\ndir = \"elsewhere\"\n");
        write("opted.toml", "[motions]\nrecords = [\"mine.AT2\"]\nsynthetic_fallback = true\n");
        let fallback = |f: &str| load_plan(&dir.path().join(f)).expect("valid").motions.synthetic_fallback;
        assert!(fallback("same.toml"), "the base's record list, the base's fallback");
        assert!(!fallback("own.toml") && !fallback("own_dir.toml"), "own records: no inherited fallback");
        assert!(fallback("opted.toml"));
        assert!(!RawConfig::default().motions.synthetic_fallback, "off unless asked for");
    }

    #[test]
    fn base_files_are_overridden_key_by_key() {
        let dir = tempfile::tempdir().expect("tempdir");
        std::fs::write(dir.path().join("a.toml"), "[physics]\nxi = 0.02\nmass_kg = 3.0\n").expect("write");
        std::fs::write(dir.path().join("b.toml"), "base = \"a.toml\"\n[physics]\nxi = 0.03\n")
            .expect("write");
        let p = load_plan(&dir.path().join("b.toml")).expect("valid");
        assert_eq!((p.physics.xi, p.physics.mass_kg), (0.03, 3.0));
    }
}

#[cfg(test)]
mod shipped {
    use super::*;
    use crate::schema::RawConfig;
    use std::path::PathBuf;

    fn workspace() -> PathBuf {
        let dir = std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo test sets CARGO_MANIFEST_DIR");
        PathBuf::from(dir).join("../..")
    }

    #[test]
    fn the_shipped_pipeline_toml_states_the_defaults() {
        // pipeline.toml documents every key; it must say exactly what the code defaults to.
        let path = workspace().join("pipeline.toml");
        let shipped = load_plan(&path).expect("pipeline.toml resolves");
        let mut defaults = RawConfig::default().resolve(&path).expect("defaults resolve");
        // except the one key the shipped file sets on purpose: its own record list may fall back
        // to the synthetic set (a user's config must opt in)
        assert!(shipped.motions.synthetic_fallback && !defaults.motions.synthetic_fallback);
        defaults.motions.synthetic_fallback = true;
        assert_eq!(shipped, defaults);
    }

    #[test]
    fn the_shared_records_config_resolves() {
        let p = load_plan(&workspace().join("configs/shared_records.toml")).expect("resolves");
        assert!(!p.motions.synthetic_fallback, "a missing shared record must be an error");
        assert_eq!(p.motions.records.len(), 4);
        assert!(p.motions.dir.ends_with("shared/ground_motions"));
        assert_eq!(p.spectra.periods_s.len(), 100, "the rest comes from the base file");
    }
}
