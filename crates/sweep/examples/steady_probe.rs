//! Development aid: cycles, extrapolations and work of one frequency-response row, with the
//! stage's default settings (λ = 10 rad/s, A = 1 N, m = 1 kg, ξ = 0.05, α = 100 s/m,
//! rel_tol = 1e-6), e.g. to see what a change to the steady-state search costs.
//!
//! `cargo run --release -p sweep --example steady_probe -- MODEL BETA GAMMA2 TAU [EXTRAPOLATE 0|1] [INTEGRATOR]`
use models::{DamperKind, DamperSpec, Frame, Harmonic};
use solvers::{Case, Excitation, Integrator};
use std::time::Instant;
use study::SteadyPlan;

fn arg<T: std::str::FromStr>(args: &[String], i: usize, what: &str) -> T {
    args.get(i).and_then(|s| s.parse().ok()).unwrap_or_else(|| {
        eprintln!(
            "usage: steady_probe MODEL BETA GAMMA2 TAU [EXTRAPOLATE 0|1] [INTEGRATOR] ({what} missing or bad)"
        );
        std::process::exit(2)
    })
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kind: DamperKind = arg(&args, 1, "MODEL");
    let beta: f64 = arg(&args, 2, "BETA");
    let gamma2: f64 = arg(&args, 3, "GAMMA2");
    let tau: f64 = arg(&args, 4, "TAU");
    let extrapolate = args.get(5).is_none_or(|s| s != "0");
    let rel_tol = 1e-6;
    let plan = SteadyPlan { rel_tol, window_cycles: 3, min_cycles: 6, max_cycles: 10_000, extrapolate };
    let integrator = match args.get(6) {
        Some(name) => {
            Integrator::from_parts(name, None, Some(sweep::steady::steady_rtol(kind, rel_tol)), None)
                .unwrap_or_else(|e| {
                    eprintln!("{e}");
                    std::process::exit(2)
                })
        }
        None => sweep::steady::default_integrator(kind, rel_tol),
    };
    let lambda = 10.0;
    let case = Case {
        frame: Frame::new(1.0, lambda / beta, 0.05).expect("a valid frame"),
        damper: DamperSpec { kind, gamma2, slip_force_n: tau * 9.81, alpha_s_per_m: 100.0 },
        excitation: Excitation::Harmonic(Harmonic::new(1.0, lambda).expect("a valid force")),
        t_end_s: 0.0,
        integrator,
    };
    let start = Instant::now();
    let s = match sweep::steady::steady_state(&case, &plan, 0.05) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("failed: {e}");
            std::process::exit(1)
        }
    };
    let w = s.stats.work;
    println!(
        "amplitude {:.9e} m, {} cycles, {} jumps, converged {}, {} steps ({:.1} a cycle), {} rejected, {} evaluations, {} Jacobians, {:?}",
        s.amplitude_m,
        s.cycles,
        s.jumps,
        s.converged,
        w.steps,
        w.steps as f64 / f64::from(s.cycles.max(1)),
        w.rejected,
        w.rhs_evals,
        w.jacobian_evals,
        start.elapsed()
    );
}
