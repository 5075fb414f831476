//! `fdamp simulate`: one case from the command line.

use anyhow::{Context, bail};
use clap::Args;
use models::{DamperKind, DamperSpec, Frame, GroundMotion, Harmonic, Observation, SlipLoad};
use serde_json::json;
use solvers::{Case, Excitation, HistorySink, Integrator, Pair, PeakSink};
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

/// One simulation from rest. Give the load as `--harmonic AMP,FREQ` (N, rad/s) or
/// `--ground-motion FILE.AT2` (scaled to `--pga-g`), the slip load as `--tau` (with `--g`) or
/// `--slip-force`.
///
/// Example: the paper's validation case with the elasto-plastic damper:
///
///   fdamp simulate --model elasto_plastic --omega 1 --gamma2 100 --slip-force 0.4
///   --harmonic 1,0.4 --t-end 100
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct SimulateArgs {
    /// Damper model: elastic, friction_only, coulomb, damper_assembly, elasto_plastic.
    #[arg(long, value_parser = parse_kind)]
    model: DamperKind,
    /// Frame mass m, kg.
    #[arg(long, default_value_t = 1.0)]
    mass: f64,
    /// Frame natural circular frequency ω, rad/s (or give --period).
    #[arg(long, conflicts_with = "period")]
    omega: Option<f64>,
    /// Frame natural period T, s.
    #[arg(long)]
    period: Option<f64>,
    /// Viscous damping ratio ξ of the frame, 0 ≤ ξ < 1.
    #[arg(long, default_value_t = 0.05)]
    xi: f64,
    /// Staging stiffness ratio γ² = k_b/k (damper_assembly, elasto_plastic).
    #[arg(long, default_value_t = 1.0)]
    gamma2: f64,
    /// Slip load per unit weight τ = f_s/(m g).
    #[arg(long, conflicts_with = "slip_force")]
    tau: Option<f64>,
    /// Gravity used with --tau and to convert g to m/s², m/s².
    #[arg(long, default_value_t = 9.81)]
    g: f64,
    /// Slip force f_s, N.
    #[arg(long)]
    slip_force: Option<f64>,
    /// Regularisation α of the slider, s/m (friction_only, damper_assembly).
    #[arg(long, default_value_t = 100.0)]
    alpha: f64,
    /// Harmonic force A sin(λt): "A,λ" in N and rad/s.
    #[arg(long, value_parser = parse_pair, conflicts_with = "ground_motion", allow_hyphen_values = true)]
    harmonic: Option<(f64, f64)>,
    /// Base excitation by a PEER AT2 record.
    #[arg(long)]
    ground_motion: Option<PathBuf>,
    /// Scale the record to this PGA, g.
    #[arg(long, default_value_t = 0.36)]
    pga_g: f64,
    /// Duration, s (default: the record's length, or 20 forcing periods).
    #[arg(long)]
    t_end: Option<f64>,
    /// Integrator: rk4, dopri5, ros3, rodas3, rodas4, auto, exact, newmark (default: exact where it applies,
    /// rodas4 otherwise).
    #[arg(long)]
    integrator: Option<String>,
    /// Step of rk4/newmark, s.
    #[arg(long)]
    dt: Option<f64>,
    /// Relative tolerance of the adaptive integrators (dopri5, ros3, rodas3, rodas4, auto).
    #[arg(long)]
    rtol: Option<f64>,
    /// Longest grid step of the exact integrator, s.
    #[arg(long)]
    max_step: Option<f64>,
    /// Write the time history (t_s, disp_m, vel_mps, damper_force_n, slip_disp_m,
    /// slip_vel_mps, dissipated_energy_j) to this .parquet or .csv file.
    #[arg(long)]
    history: Option<PathBuf>,
    /// Sample the history every this many seconds (from the closed form or the integrator's
    /// interpolant, plus every event); 0: every step end and event as integrated.
    #[arg(long, default_value_t = 0.0)]
    output_interval: f64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

fn parse_kind(s: &str) -> Result<DamperKind, String> {
    s.parse()
}

fn parse_pair(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s.split_once(',').ok_or_else(|| format!("\"{s}\": expected AMP,FREQ such as 1.0,0.4"))?;
    let p = |x: &str| x.trim().parse::<f64>().map_err(|e| format!("\"{x}\": {e}"));
    Ok((p(a)?, p(b)?))
}

pub fn run(a: &SimulateArgs) -> anyhow::Result<ExitCode> {
    let omega = match (a.omega, a.period) {
        (Some(w), _) => w,
        (None, Some(t)) if t > 0.0 => 2.0 * std::f64::consts::PI / t,
        (None, Some(t)) => bail!("--period {t}: expected a period > 0 s"),
        (None, None) => bail!("give the frame's --omega (rad/s) or --period (s)"),
    };
    let frame = Frame::new(a.mass, omega, a.xi).context("frame parameters")?;
    let slip = match (a.tau, a.slip_force) {
        (Some(tau), _) => SlipLoad::Tau { tau, g_mps2: a.g }.slip_force(a.mass),
        (None, Some(f)) => f,
        (None, None) if matches!(a.model, DamperKind::Elastic) => 0.0,
        (None, None) => {
            bail!("model {} needs a slip load: give --tau (with --g) or --slip-force (N)", a.model)
        }
    };
    let damper = DamperSpec { kind: a.model, gamma2: a.gamma2, slip_force_n: slip, alpha_s_per_m: a.alpha };
    damper.validate().context("damper parameters")?;
    let integrator = match &a.integrator {
        Some(name) => Integrator::from_parts(name, a.dt, a.rtol, a.max_step).map_err(anyhow::Error::msg)?,
        None => match solvers::default_integrator(a.model) {
            Integrator::Exact { .. } => Integrator::Exact { max_step_s: a.max_step },
            // the default is exact or RODAS4 only
            Integrator::Rodas4 { rtol } => Integrator::Rodas4 { rtol: a.rtol.unwrap_or(rtol) },
            other => other,
        },
    };
    let scaled;
    let (excitation, default_t_end) = match (&a.harmonic, &a.ground_motion) {
        (Some((amp, lambda)), None) => {
            let h = Harmonic::new(*amp, *lambda).context("--harmonic")?;
            (Excitation::Harmonic(h), 20.0 * h.period())
        }
        (None, Some(path)) => {
            let rec = motion::read_at2(path)?;
            scaled = rec.scale_to_pga(a.pga_g, a.g).with_context(|| format!("scaling {}", path.display()))?;
            let g = GroundMotion::new(a.mass, scaled.dt_s, &scaled.accel_mps2).context("ground motion")?;
            (Excitation::Ground(g), g.duration())
        }
        _ => bail!("give the load: --harmonic AMP,FREQ or --ground-motion FILE.AT2"),
    };
    let case = Case { frame, damper, excitation, t_end_s: a.t_end.unwrap_or(default_t_end), integrator };
    let tol = if a.model.is_regularised() { 0.05 } else { 1e-9 };
    let mut peak = PeakSink::new(slip, tol);
    let mut hist = a.history.as_ref().map(|_| HistorySink::new(a.output_interval));
    let stats = match hist.as_mut() {
        Some(h) => solvers::simulate(&case, &mut Pair(h, &mut peak))?,
        None => solvers::simulate(&case, &mut peak)?,
    };
    if let (Some(path), Some(h)) = (&a.history, hist) {
        write_history(path, &h.finish())?;
    }
    let w = stats.work;
    let mut out = std::io::stdout().lock();
    if a.json {
        let obj = json!({
            "model": a.model.as_str(),
            "integrator": integrator.name(),
            "peak_disp_m": peak.peak_disp,
            "peak_time_s": peak.peak_time,
            "max_damper_force_n": peak.max_damper_force,
            "accumulated_slip_m": peak.accumulated_slip,
            "slip_count": peak.slip_count,
            "dissipated_energy_j": stats.energy.damper,
            "input_energy_j": stats.energy.input,
            "energy_residual": stats.energy.relative_residual(),
            "steps": w.steps,
            "rejected_steps": w.rejected,
            "rhs_evals": w.rhs_evals,
            "jacobian_evals": w.jacobian_evals,
            "lu_decompositions": w.lu_decompositions,
            "events": w.events,
        });
        writeln!(out, "{obj}")?;
    } else {
        writeln!(out, "{} with {} ({} s)", a.model, integrator.name(), case.t_end_s)?;
        writeln!(out, "  peak |u|            {:.6e} m at t = {:.4} s", peak.peak_disp, peak.peak_time)?;
        writeln!(out, "  max |damper force|  {:.6e} N (slip force {slip} N)", peak.max_damper_force)?;
        writeln!(
            out,
            "  accumulated slip    {:.6e} m over {} slip episodes",
            peak.accumulated_slip, peak.slip_count
        )?;
        writeln!(
            out,
            "  dissipated energy   {:.6e} J of {:.6e} J input",
            stats.energy.damper, stats.energy.input
        )?;
        writeln!(out, "  energy residual     {:.2e} (relative)", stats.energy.relative_residual())?;
        writeln!(
            out,
            "  work                {} steps, {} rejected, {} force evaluations, {} Jacobians, {} events",
            w.steps, w.rejected, w.rhs_evals, w.jacobian_evals, w.events
        )?;
    }
    Ok(ExitCode::SUCCESS)
}

fn write_history(path: &std::path::Path, pts: &[Observation]) -> anyhow::Result<()> {
    let col = |f: fn(&Observation) -> f64| pts.iter().map(f).collect::<Vec<f64>>();
    let names =
        ["t_s", "disp_m", "vel_mps", "damper_force_n", "slip_disp_m", "slip_vel_mps", "dissipated_energy_j"];
    let cols = [
        col(|o| o.t),
        col(|o| o.disp),
        col(|o| o.vel),
        col(|o| o.damper_force),
        col(|o| o.slip),
        col(|o| o.slip_vel),
        col(|o| o.dissipated),
    ];
    match path.extension().and_then(|e| e.to_str()) {
        Some("parquet") => {
            let mut t = tables::Table::new();
            for (n, c) in names.iter().zip(cols) {
                t = t.with(n, tables::Column::F64(c))?;
            }
            tables::write_parquet(&t, path)?;
        }
        Some("csv") => {
            use std::fmt::Write;
            let mut s = names.join(",");
            s.push('\n');
            for i in 0..pts.len() {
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
