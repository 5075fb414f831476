//! The paper's claims made exact: the no-slip threshold of the elasto-plastic damper from rest
//! under a record, the β above which its harmonic steady state never slips, and the agreement
//! of the damper assembly with the elasto-plastic model.
//!
//! Below its slip force the elasto-plastic damper is a linear spring k_b = γ² k, so the frame is
//! the *stiffened* linear frame: k + k_b, the frame's own c, ω_s = ω √(1+γ²), ξ_s = ξ/√(1+γ²).
//! The damper never slips iff k_b max|u_s| < f_s for that frame's response u_s, which turns
//! "the threshold is correlated with PSA" into an identity: τ* = γ²/(1+γ²) · PSA_s / g.

use crate::spectra::RecordInput;
use solvers::spectrum::{PeakReading, SpectrumOptions, elastic_spectrum};
use solvers::{Case, Integrator, PeakSink};
use study::Physics;

/// The no-slip threshold of one (record, γ², period).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoSlip {
    /// τ* = k_b max|u_s| / (m g): the elasto-plastic damper never slips from rest iff τ ≥ τ*.
    pub tau_star: f64,
    /// PSA_s / g of the stiffened frame (period T/√(1+γ²), damping ξ/√(1+γ²)), continuous peak.
    pub psa_stiffened_g: f64,
}

/// τ* for every γ² and period of one record (`periods_s` of the bare frame), from the
/// stiffened frame's elastic spectrum read at its continuous peak, sub-stepped to at most
/// `max_step_fraction` of its period. Indexed `[gamma2][period]`.
pub fn no_slip_thresholds(
    physics: &Physics,
    record: &RecordInput<'_>,
    gamma2: &[f64],
    periods_s: &[f64],
    max_step_fraction: f64,
) -> Vec<Vec<NoSlip>> {
    gamma2
        .iter()
        .map(|&g2| {
            let stiff = (1.0 + g2).sqrt();
            let opts =
                SpectrumOptions { xi: physics.xi / stiff, max_step_fraction, peak: PeakReading::Continuous };
            let ts: Vec<f64> = periods_s.iter().map(|t| t / stiff).collect();
            let peaks = elastic_spectrum(&ts, record.dt_s, record.accel_mps2, &opts);
            ts.iter()
                .zip(&peaks)
                .map(|(&t_s, p)| {
                    let w_s = std::f64::consts::TAU / t_s;
                    let psa_g = w_s * w_s * p.disp_m / physics.g_mps2;
                    NoSlip { tau_star: g2 / (1.0 + g2) * psa_g, psa_stiffened_g: psa_g }
                })
                .collect()
        })
        .collect()
}

/// The grid's view of a threshold: the largest τ whose run slipped and the smallest that did
/// not (`None` where there is no such τ), and whether τ* lies between them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridBracket {
    /// Largest grid τ whose elasto-plastic run slipped.
    pub slipped_max: Option<f64>,
    /// Smallest grid τ whose run did not slip.
    pub stuck_min: Option<f64>,
    /// slipped_max < τ* ≤ stuck_min (each bound only where it exists), and every τ below
    /// the stuck one slipped (the grid is not contradictory).
    pub consistent: bool,
}

/// Compare τ* with the grid runs `(τ, slipped)` of one (record, γ², period).
pub fn bracket(tau_star: f64, runs: &[(f64, bool)]) -> GridBracket {
    let slipped_max = runs.iter().filter(|r| r.1).map(|r| r.0).reduce(f64::max);
    let stuck_min = runs.iter().filter(|r| !r.1).map(|r| r.0).reduce(f64::min);
    let ordered = match (slipped_max, stuck_min) {
        (Some(s), Some(u)) => s < u,
        _ => true,
    };
    let consistent =
        ordered && slipped_max.is_none_or(|s| s < tau_star) && stuck_min.is_none_or(|u| tau_star <= u);
    GridBracket { slipped_max, stuck_min, consistent }
}

/// The β above which the harmonic steady state of the elasto-plastic frame never slips, for
/// the frequency-response study (force A sin λt on m, frame ω = λ/β): its steady state is the
/// stiffened frame's while k_b X_s < f_s, and k_b X_s = γ²/(1+γ²) · A / D(r), r = β/√(1+γ²),
/// D² = (1 − r²)² + (2 ξ_s r)², which falls as r grows past resonance. `None` where it never
/// slips at any β.
pub fn beta_no_slip(physics: &Physics, force_amplitude_n: f64, gamma2: f64, tau: f64) -> Option<f64> {
    let stiff = (1.0 + gamma2).sqrt();
    let xi_s = physics.xi / stiff;
    let c = gamma2 / (1.0 + gamma2) * force_amplitude_n / (tau * physics.mass_kg * physics.g_mps2);
    // D² = c² as a quadratic in r²: r⁴ − 2(1 − 2ξ_s²) r² + 1 − c² = 0; the larger root
    let b = 1.0 - 2.0 * xi_s * xi_s;
    let disc = b * b - (1.0 - c * c);
    if !(disc >= 0.0) {
        return None;
    }
    let r2 = b + disc.sqrt();
    (r2 > 0.0).then(|| stiff * r2.sqrt())
}

/// Where the amplitude peak and the last slip sit on a grid of β (ascending) for one (γ², τ):
/// `(β of the largest normalised amplitude, the smallest β above which no run slipped)`.
pub fn grid_peak_and_no_slip(rows: &[(f64, f64, bool)]) -> (Option<f64>, Option<f64>) {
    let peak = rows.iter().max_by(|a, b| a.1.total_cmp(&b.1)).map(|r| r.0);
    let last_slip = rows.iter().rposition(|r| r.2);
    let no_slip = match last_slip {
        None => rows.first().map(|r| r.0),
        Some(i) => rows.get(i + 1).map(|r| r.0),
    };
    (peak, no_slip)
}

/// The largest fixed RK4 step of `dt0`, `dt0/2`, `dt0/4`, … (at most 16 halvings) whose peak
/// |u| of `case`, and that of the next halving, are within `tol` of `reference` (a run that
/// fails counts as not converged). `None` if none is.
pub fn largest_converged_rk4_step(case: &Case<'_>, reference: f64, tol: f64, dt0: f64) -> Option<f64> {
    let converged = |dt: f64| {
        let mut c = *case;
        c.integrator = Integrator::Rk4 { dt_s: dt };
        let mut peak = PeakSink::default();
        solvers::simulate(&c, &mut peak).is_ok()
            && peak.peak_disp.is_finite()
            && (peak.peak_disp / reference - 1.0).abs() <= tol
    };
    let mut previous: Option<f64> = None;
    for k in 0..=16 {
        let dt = dt0 / f64::from(1u32 << k);
        if converged(dt) {
            if let Some(p) = previous {
                return Some(p);
            }
            previous = Some(dt);
        } else {
            previous = None;
        }
    }
    None
}

/// How many compared runs of one Π_α decade agree within 1 %, 5 % and 10 %.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DecadeShare {
    /// The decade's lower end, 10^k (it holds 10^k ≤ Π_α < 10^(k+1)).
    pub decade_lo: f64,
    /// Runs in it.
    pub rows: usize,
    /// Shares of them with |ratio − 1| ≤ 0.01, 0.05, 0.10.
    pub within: [f64; 3],
}

/// Group `(Π_α, ratio − 1)` pairs by decade of Π_α (ascending) and count the agreement in each.
pub fn agreement_by_decade(rows: &[(f64, f64)]) -> Vec<DecadeShare> {
    let mut decades: Vec<i32> = rows.iter().map(|r| r.0.log10().floor() as i32).collect();
    decades.sort_unstable();
    decades.dedup();
    decades
        .into_iter()
        .map(|k| {
            let inside: Vec<f64> =
                rows.iter().filter(|r| r.0.log10().floor() as i32 == k).map(|r| r.1.abs()).collect();
            let share = |lim: f64| inside.iter().filter(|&&x| x <= lim).count() as f64 / inside.len() as f64;
            DecadeShare {
                decade_lo: 10f64.powi(k),
                rows: inside.len(),
                within: [share(0.01), share(0.05), share(0.10)],
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use models::{DamperSpec, Frame, GroundMotion};
    use solvers::Excitation;

    fn physics() -> Physics {
        Physics { mass_kg: 1.0, g_mps2: 9.81, xi: 0.05, alpha_s_per_m: 100.0 }
    }

    fn record(n: usize, dt: f64) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                let env = (t / 2.0).min(1.0) * (-(t - 6.0).max(0.0) / 3.0).exp();
                env * (3.0 * (7.1 * t).sin() + 2.0 * (2.3 * t + 0.4).sin() + 1.5 * (13.7 * t).cos())
            })
            .collect()
    }

    #[test]
    fn the_threshold_is_the_stiffened_frames_peak_from_an_independent_integrator() {
        // τ* from the Nigam–Jennings spectrum kernel against the exact event-driven integrator run
        // on the stiffened frame k(1 + γ²) with the bare frame's c (another code path)
        let (dt, acc) = (0.01, record(1500, 0.01));
        let rec = RecordInput { name: "r".into(), synthetic: true, dt_s: dt, accel_mps2: &acc };
        let p = physics();
        let (g2s, periods) = ([0.25, 1.0, 5.0], [0.1, 0.5, 2.0]);
        let got = no_slip_thresholds(&p, &rec, &g2s, &periods, 0.1);
        for (i, &g2) in g2s.iter().enumerate() {
            for (j, &t) in periods.iter().enumerate() {
                let bare = Frame::with_period(1.0, t, p.xi).expect("frame");
                let stiff = bare.stiffened(g2);
                assert!((stiff.damping() / bare.damping() - 1.0).abs() < 1e-12, "same c");
                let case = Case {
                    frame: stiff,
                    damper: DamperSpec::elastic(),
                    excitation: Excitation::Ground(GroundMotion::new(1.0, dt, &acc).expect("motion")),
                    t_end_s: (acc.len() - 1) as f64 * dt,
                    integrator: Integrator::Exact { max_step_s: Some(t / 50.0) },
                };
                let mut peak = PeakSink::default();
                solvers::simulate(&case, &mut peak).expect("runs");
                let want = g2 * bare.stiffness() * peak.peak_disp / (1.0 * p.g_mps2);
                let tau = got[i][j].tau_star;
                assert!((tau / want - 1.0).abs() < 1e-9, "γ² {g2}, T {t}: {tau} vs {want}");
            }
        }
    }

    #[test]
    fn the_no_slip_beta_is_where_the_stiffened_amplitude_meets_the_slip_force() {
        // brute force over β of the stiffened frame's steady amplitude, from its definition
        let p = physics();
        let (a, lambda) = (1.0, 10.0);
        for (g2, tau) in [(0.25, 0.02), (1.0, 0.04), (5.0, 0.02), (1.0, 0.14), (3.0, 0.005), (0.25, 0.5)] {
            let slips = |beta: f64| {
                let omega = lambda / beta;
                let k = p.mass_kg * omega * omega;
                let ks = k * (1.0 + g2);
                let cs = 2.0 * p.xi * p.mass_kg * omega;
                let x = a / ((ks - p.mass_kg * lambda * lambda).powi(2) + (cs * lambda).powi(2)).sqrt();
                g2 * k * x >= tau * p.mass_kg * p.g_mps2
            };
            let betas: Vec<f64> = (0..200_000).map(|i| 0.01 * 1.00005f64.powi(i)).collect();
            let last = betas.iter().rposition(|&b| slips(b));
            match (beta_no_slip(&p, a, g2, tau), last) {
                (Some(b), Some(i)) => {
                    assert!(
                        betas[i] <= b * (1.0 + 1e-9) && b <= betas[i + 1] * (1.0 + 1e-9),
                        "γ² {g2} τ {tau}: {b}"
                    )
                }
                (None, None) => {}
                (got, last) => panic!("γ² {g2} τ {tau}: closed form {got:?}, brute force last slip {last:?}"),
            }
        }
        // a slip load the stiffened resonance never reaches: no slip at any β
        assert_eq!(beta_no_slip(&p, a, 0.25, 0.5), None);
    }

    #[test]
    fn brackets_and_grid_readings() {
        let runs = [(0.02, true), (0.04, true), (0.06, false), (0.08, false)];
        assert!(bracket(0.05, &runs).consistent);
        assert!(!bracket(0.03, &runs).consistent && !bracket(0.07, &runs).consistent);
        assert_eq!(bracket(0.05, &runs).slipped_max, Some(0.04));
        assert!(bracket(0.5, &[(0.1, true)]).consistent && bracket(0.01, &[(0.1, false)]).consistent);
        assert!(!bracket(0.05, &[(0.02, false), (0.04, true)]).consistent, "a contradictory grid");
        let rows = [(0.5, 1.0, true), (1.0, 0.4, true), (2.0, 1.3, false), (4.0, 1.1, false)];
        assert_eq!(grid_peak_and_no_slip(&rows), (Some(2.0), Some(2.0)));
        assert_eq!(grid_peak_and_no_slip(&rows[..2]).1, None, "slips at the last β");
        let d = agreement_by_decade(&[(2.0, 0.005), (5.0, -0.03), (20.0, 0.2), (99.0, 0.0)]);
        assert_eq!(d.len(), 2);
        assert_eq!((d[0].decade_lo, d[0].rows, d[0].within), (1.0, 2, [0.5, 1.0, 1.0]));
        assert_eq!((d[1].decade_lo, d[1].rows, d[1].within), (10.0, 2, [0.5, 0.5, 0.5]));
    }
}
