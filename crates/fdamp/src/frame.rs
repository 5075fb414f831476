//! `fdamp frame`: one shear-building run from the command line, for tools that drive fdamp.

use anyhow::{Context, bail};
use clap::Args;
use frames::exact::{ExactOptions, PatternEigensolver, PeakReading};
use frames::{
    Building, FrameHistory, FrameResult, GroundLoad, NullFrameSink, SlipDistribution, StoreyDampers,
};
use models::DamperKind;
use serde_json::json;
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

/// One N-storey shear building from rest, a damper in every storey. Lists are per storey,
/// lowest first, comma-separated. Give the braces as `--kb-n-per-m` or `--gamma2` (k_b,i = γ² k_i),
/// the slip forces as `--slip-force-n` or `--tau` with `--slip-distribution`, the load as
/// `--ground-motion FILE.AT2` (scaled to `--pga-g`) or `--harmonic AMP,FREQ` (a ground
/// acceleration AMP sin(FREQ t) in m/s² and rad/s).
///
/// Example: three storeys with elasto-plastic dampers on a record, as JSON:
///
///   fdamp frame --mass-kg 2e5,2e5,1.5e5 --stiffness-n-per-m 3e8,2.5e8,2e8 --model elasto_plastic
///   --gamma2 1 --tau 0.05 --ground-motion RSN77.AT2 --json
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct FrameArgs {
    /// Floor masses m_i, kg.
    #[arg(long, value_parser = parse_list, required = true)]
    mass_kg: List,
    /// Storey stiffnesses k_i, N/m.
    #[arg(long, value_parser = parse_list, required = true)]
    stiffness_n_per_m: List,
    /// Damping ratio ξ at the Rayleigh modes, 0 < ξ < 1.
    #[arg(long, default_value_t = 0.05)]
    xi: f64,
    /// The two bare-frame modes Rayleigh damping puts ξ at ("p,q", 1-based; "1,1" for N = 1).
    #[arg(long, value_parser = parse_modes)]
    rayleigh_modes: Option<(usize, usize)>,
    /// Damper model: elastic, elasto_plastic, damper_assembly, friction_only.
    #[arg(long, value_parser = parse_kind)]
    model: DamperKind,
    /// Brace stiffnesses k_b,i, N/m.
    #[arg(long, value_parser = parse_list, conflicts_with = "gamma2")]
    kb_n_per_m: Option<List>,
    /// Brace stiffness ratio γ² = k_b,i/k_i, the same in every storey.
    #[arg(long)]
    gamma2: Option<f64>,
    /// Slip forces f_s,i, N.
    #[arg(long, value_parser = parse_list, conflicts_with = "tau")]
    slip_force_n: Option<List>,
    /// Slip load per unit weight τ, spread by --slip-distribution.
    #[arg(long)]
    tau: Option<f64>,
    /// weight_above (f_s,i = τ g Σ_{j≥i} m_j) or uniform (f_s,i = τ g Σ m_j / N).
    #[arg(long, value_parser = parse_distribution, default_value = "weight_above")]
    slip_distribution: SlipDistribution,
    /// Regularisation α of the slider, s/m (damper_assembly, friction_only).
    #[arg(long, default_value_t = 100.0)]
    alpha: f64,
    /// Base excitation by a PEER AT2 record.
    #[arg(long, conflicts_with = "harmonic")]
    ground_motion: Option<PathBuf>,
    /// Scale the record to this PGA, g.
    #[arg(long, default_value_t = 0.36)]
    pga_g: f64,
    /// Gravity used with --tau and --pga-g, m/s².
    #[arg(long, default_value_t = 9.81)]
    g: f64,
    /// Harmonic ground acceleration "AMP,FREQ": AMP sin(FREQ t), m/s² and rad/s.
    #[arg(long, value_parser = parse_pair, allow_hyphen_values = true)]
    harmonic: Option<(f64, f64)>,
    /// Duration, s (default: the record's length, or 20 forcing periods).
    #[arg(long)]
    t_end: Option<f64>,
    /// Integrator: exact (elastic, elasto_plastic; the default there), newmark (with --dt),
    /// rodas4 (damper_assembly, friction_only; the default there).
    #[arg(long)]
    integrator: Option<String>,
    /// Step of newmark, s.
    #[arg(long)]
    dt: Option<f64>,
    /// Relative tolerance of rodas4 (default 1e-6).
    #[arg(long)]
    rtol: Option<f64>,
    /// Longest grid step of the exact integrator, s (results do not depend on it).
    #[arg(long)]
    max_step: Option<f64>,
    /// Read the peaks at the grid instants instead of the continuous maxima (exact only).
    #[arg(long)]
    sample_peaks: bool,
    /// Find every stick/slip pattern's modes with faer's general eigensolver instead of the
    /// structured tridiagonal one (exact only; a cross-check: results agree to round-off).
    #[arg(long)]
    general_eigensolver: bool,
    /// Write the history (t_s, then per floor/storey disp_m_i, abs_accel_mps2_i,
    /// damper_force_n_i, slip_m_i) to this .csv or .parquet file (exact only).
    #[arg(long)]
    history: Option<PathBuf>,
    /// History sampling interval, s.
    #[arg(long, default_value_t = 0.01)]
    output_interval: f64,
    /// Print one JSON object instead of text: periods_s (bare frame, longest first), per storey
    /// peak_drift_m, peak_damper_force_n, accumulated_slip_m, per floor peak_floor_accel_mps2
    /// (absolute), each peak with its *_time_s; peak_base_shear_n and peak_roof_disp_m with
    /// times; energy_j (input, kinetic, strain, viscous, damper), energy_residual, counters.
    #[arg(long)]
    json: bool,
}

fn parse_kind(s: &str) -> Result<DamperKind, String> {
    let k: DamperKind = s.parse()?;
    if k == DamperKind::Coulomb {
        return Err(
            "coulomb has no building form: use elastic, elasto_plastic, damper_assembly or friction_only"
                .into(),
        );
    }
    Ok(k)
}

fn parse_distribution(s: &str) -> Result<SlipDistribution, String> {
    s.parse()
}

/// A comma-separated list of numbers (one argument, not repeated flags).
#[derive(Clone, Debug)]
struct List(Vec<f64>);

fn parse_list(s: &str) -> Result<List, String> {
    s.split(',')
        .map(|x| x.trim().parse::<f64>().map_err(|e| format!("\"{x}\" in \"{s}\": {e}")))
        .collect::<Result<Vec<f64>, String>>()
        .map(List)
}

fn parse_pair(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s.split_once(',').ok_or_else(|| format!("\"{s}\": expected AMP,FREQ such as 2.0,6.28"))?;
    let p = |x: &str| x.trim().parse::<f64>().map_err(|e| format!("\"{x}\": {e}"));
    Ok((p(a)?, p(b)?))
}

fn parse_modes(s: &str) -> Result<(usize, usize), String> {
    let (a, b) =
        s.split_once(',').ok_or_else(|| format!("\"{s}\": expected two mode numbers such as 1,2"))?;
    let p = |x: &str| x.trim().parse::<usize>().map_err(|e| format!("\"{x}\": {e}"));
    Ok((p(a)?, p(b)?))
}

pub fn run(a: &FrameArgs) -> anyhow::Result<ExitCode> {
    let n = a.mass_kg.0.len();
    let modes = a.rayleigh_modes.unwrap_or((1, n.min(2)));
    let building = Building::new(&a.mass_kg.0, &a.stiffness_n_per_m.0, a.xi, modes).context("building")?;
    let kb = match (&a.kb_n_per_m, a.gamma2) {
        (Some(kb), _) => kb.0.clone(),
        (None, Some(g2)) => StoreyDampers::braces_from_gamma2(&building, g2),
        (None, None) if a.model.has_staging() => {
            bail!("model {} needs braces: give --kb-n-per-m (N/m per storey) or --gamma2", a.model)
        }
        (None, None) => vec![0.0; n],
    };
    let fs = match (&a.slip_force_n, a.tau) {
        (Some(f), _) => f.0.clone(),
        (None, Some(tau)) => a.slip_distribution.slip_forces(&building, tau, a.g),
        (None, None) if a.model == DamperKind::Elastic => vec![f64::INFINITY; n],
        (None, None) => {
            bail!("model {} needs slip loads: give --slip-force-n (N per storey) or --tau", a.model)
        }
    };
    let dampers = if a.model == DamperKind::Elastic {
        StoreyDampers::elastic(n)
    } else {
        StoreyDampers { kind: a.model, brace_stiffness_n_per_m: kb, slip_force_n: fs, alpha_s_per_m: a.alpha }
    };
    dampers.validate(&building).context("dampers")?;
    let scaled;
    let (load, default_t_end) = match (&a.harmonic, &a.ground_motion) {
        (Some((amp, freq)), None) => {
            let l = GroundLoad::Harmonic { amp_mps2: *amp, freq_rad_s: *freq };
            l.validate().context("--harmonic")?;
            (l, 40.0 * std::f64::consts::PI / freq)
        }
        (None, Some(path)) => {
            let rec = motion::read_at2(path)?;
            scaled = rec.scale_to_pga(a.pga_g, a.g).with_context(|| format!("scaling {}", path.display()))?;
            let l = GroundLoad::Record { dt_s: scaled.dt_s, accel_mps2: &scaled.accel_mps2 };
            (l, (scaled.accel_mps2.len() - 1) as f64 * scaled.dt_s)
        }
        _ => bail!("give the load: --ground-motion FILE.AT2 or --harmonic AMP,FREQ"),
    };
    let t_end = a.t_end.unwrap_or(default_t_end);
    let regularised = a.model.is_regularised();
    let integrator =
        a.integrator.clone().unwrap_or_else(|| if regularised { "rodas4" } else { "exact" }.into());
    if a.history.is_some() && integrator != "exact" {
        bail!("--history is written by the exact integrator only (not {integrator})");
    }
    let mut history = FrameHistory::new(a.output_interval);
    let result: FrameResult = match integrator.as_str() {
        "exact" => {
            let opts = ExactOptions {
                max_step_s: a.max_step,
                peak: if a.sample_peaks { PeakReading::Samples } else { PeakReading::Continuous },
                eigensolver: if a.general_eigensolver {
                    PatternEigensolver::General
                } else {
                    PatternEigensolver::Structured
                },
            };
            // the history is assembled only when it is written; the patterns are left to the
            // process's end (one run: freeing their thousands of tables is work nobody needs)
            let mut cache = frames::exact::PatternCache::new();
            let result = if a.history.is_some() {
                frames::exact::run_cached(&building, &dampers, &load, t_end, &opts, &mut history, &mut cache)
            } else {
                frames::exact::run_cached(
                    &building,
                    &dampers,
                    &load,
                    t_end,
                    &opts,
                    &mut NullFrameSink,
                    &mut cache,
                )
            };
            std::mem::forget(cache);
            result?
        }
        "newmark" => {
            let dt = a.dt.context("--integrator newmark needs --dt (s)")?;
            frames::newmark::run(&building, &dampers, &load, t_end, dt)?
        }
        "rodas4" => frames::rosenbrock::run(&building, &dampers, &load, t_end, a.rtol.unwrap_or(1e-6))?,
        other => bail!("unknown building integrator {other:?}: expected exact, newmark or rodas4"),
    };
    if let Some(path) = &a.history {
        write_history(path, &history, n)?;
    }
    let w = result.work;
    let e = result.energy;
    let mut out = std::io::stdout().lock();
    if a.json {
        let obj = json!({
            "model": a.model.as_str(),
            "integrator": integrator,
            "periods_s": building.modes().period_s,
            "peak_drift_m": result.peak_drift_m,
            "peak_drift_time_s": result.peak_drift_time_s,
            "peak_floor_accel_mps2": result.peak_floor_accel_mps2,
            "peak_floor_accel_time_s": result.peak_floor_accel_time_s,
            "peak_damper_force_n": result.peak_damper_force_n,
            "accumulated_slip_m": result.accumulated_slip_m,
            "peak_base_shear_n": result.peak_base_shear_n,
            "peak_base_shear_time_s": result.peak_base_shear_time_s,
            "peak_roof_disp_m": result.peak_roof_disp_m,
            "peak_roof_disp_time_s": result.peak_roof_disp_time_s,
            "energy_j": {
                "input": e.input,
                "kinetic": e.kinetic,
                "strain": e.strain,
                "viscous": e.viscous,
                "damper": e.damper,
            },
            "energy_residual": e.relative_residual(),
            "counters": {
                "steps": w.steps,
                "events": w.events,
                "pattern_factorisations": w.pattern_factorisations,
                "general_eigensolves": w.general_eigensolves,
                "probes": w.probes,
                "iterations": w.iterations,
            },
        });
        writeln!(out, "{obj}")?;
    } else {
        writeln!(out, "{n}-storey building, {} with {integrator} ({t_end} s)", a.model)?;
        let list = |v: &[f64]| v.iter().map(|x| format!("{x:.4e}")).collect::<Vec<_>>().join(", ");
        writeln!(out, "  periods             {} s", list(&building.modes().period_s))?;
        writeln!(out, "  peak drift          {} m", list(&result.peak_drift_m))?;
        writeln!(out, "  peak floor accel    {} m/s²", list(&result.peak_floor_accel_mps2))?;
        writeln!(out, "  peak damper force   {} N", list(&result.peak_damper_force_n))?;
        writeln!(out, "  accumulated slip    {} m", list(&result.accumulated_slip_m))?;
        writeln!(out, "  peak base shear     {:.4e} N", result.peak_base_shear_n)?;
        writeln!(
            out,
            "  peak roof disp      {:.4e} m (at {:.4} s)",
            result.peak_roof_disp_m, result.peak_roof_disp_time_s
        )?;
        writeln!(
            out,
            "  energy residual     {:.2e} (relative; input {:.4e} J)",
            e.relative_residual(),
            e.input
        )?;
        writeln!(
            out,
            "  work                {} steps, {} events, {} pattern factorisations ({} by the general eigensolver), {} probes",
            w.steps, w.events, w.pattern_factorisations, w.general_eigensolves, w.probes
        )?;
    }
    Ok(ExitCode::SUCCESS)
}

/// One per-floor quantity of a history row.
type Column = fn(&frames::FrameRow) -> &Vec<f64>;

fn write_history(path: &std::path::Path, h: &FrameHistory, n: usize) -> anyhow::Result<()> {
    let mut names = vec!["t_s".to_string()];
    let mut cols: Vec<Vec<f64>> = vec![h.rows.iter().map(|r| r.t).collect()];
    let groups: [(&str, Column); 4] = [
        ("disp_m", |r| &r.disp),
        ("abs_accel_mps2", |r| &r.abs_accel),
        ("damper_force_n", |r| &r.damper_force),
        ("slip_m", |r| &r.slip),
    ];
    for (name, get) in groups {
        for i in 0..n {
            names.push(format!("{name}_{}", i + 1));
            cols.push(h.rows.iter().map(|r| get(r)[i]).collect());
        }
    }
    match path.extension().and_then(|e| e.to_str()) {
        Some("parquet") => {
            let mut t = tables::Table::new();
            for (name, c) in names.iter().zip(cols) {
                t = t.with(name, tables::Column::F64(c))?;
            }
            tables::write_parquet(&t, path)?;
        }
        Some("csv") => {
            use std::fmt::Write;
            let mut s = names.join(",");
            s.push('\n');
            for i in 0..h.rows.len() {
                let row: Vec<String> = cols.iter().map(|c| format!("{:e}", c[i])).collect();
                let _ = writeln!(s, "{}", row.join(","));
            }
            pipeline::atomic_write(path, s.as_bytes())
                .with_context(|| format!("writing {}", path.display()))?;
        }
        _ => bail!("--history {}: the file name must end in .parquet or .csv", path.display()),
    }
    Ok(())
}
