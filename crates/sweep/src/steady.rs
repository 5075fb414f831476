//! The steady-state amplitude under a harmonic force, from rest.
//!
//! The run starts at rest with the damper unslipped and the force applied from t = 0 (the
//! start is part of the definition: a slider that slips only in the start-up transient keeps a
//! frozen offset). After every forcing cycle the displacement envelope (max and min u) of the
//! last `window` cycles is compared with that of the `window` cycles before — comparing windows
//! rather than single cycles also settles sub-harmonic responses. The run stops when the
//! *distance to the limit* is below `rel_tol`, estimated as the change c times r/(1 − r), r the
//! change's ratio per window measured over the last 5 windows and over the 5 before, the slower
//! of the two (the geometric tail of the changes still to come), on six tests in a row. Changes
//! that no longer shrink count as integration noise and pass when below `rel_tol`/10; changes
//! that shrink with ratios that disagree pass as noise only when below `rel_tol`/10 and below
//! `rel_tol` over the whole baseline (round-off on an envelope at its limit, not a faster mode
//! still dying out); changes at round-off (≤ 1e-12) pass whatever came before them, and three
//! of them in a row are enough (far below resonance the start-up transient is gone in a few
//! cycles, and the noise that follows has random ratios). After `max_cycles` cycles the result
//! is marked unconverged.
//!
//! Why the tail and not the change alone: a start-up offset of the regularised slider creeps
//! away with the Maxwell time constant (2αf_s/π)(1/k_b + 1/k), hundreds of forcing cycles at
//! high β, and a change per window below `rel_tol` then leaves the amplitude far from its
//! limit. Measured 2026-12 (damper_assembly, β ∈ {0.5 … 10}, γ² ∈ {0.25, 1, 5}, τ ∈ {0.02, 0.08,
//! 0.14}, against RODAS4 rtol 1e-9 with rel_tol 1e-8): the change-only test stopped β = 10,
//! γ² = 0.25, τ = 0.14 after 413 cycles 2.5e-3 off (the limit needs ~6 000).
//!
//! **Poincaré extrapolation** (`extrapolate = true`, the default): near a periodic steady state
//! the map from one cycle-end state to the next is close to linear, x_{n+1} − x* ≈ M (x_n − x*),
//! and the slow parts of the approach are its eigenvalues near 1 — a creeping slider offset
//! (real, 0.998 a cycle at β = 10), and the free vibration of a frame far above resonance, which
//! decays by e^(−2πξ/β) and turns by 2π/β a forcing cycle (a complex pair: 440 cycles to 1e-6 at
//! β = 10). The run fits M by least squares to the differences of the last 12 cycle-end states
//! (reduced-rank extrapolation, as Skelboe 1980 did for the periodic steady states of circuits),
//! jumps to the fixed point x* = x_n + M (I − M)⁻¹ (x_n − x_{n−1}), and goes on from there. Only
//! the cycles after the last jump count for the steady-state test, so the reported envelope is
//! always simulated, never extrapolated. A jump needs the fits on the earlier and on the later
//! half of the differences to agree to 2 % of the jump (the map is linear over the window), for
//! elasto_plastic the slider below half its slip force throughout (its cycle map switches
//! formula at a slip; the regularised sliders' maps are smooth, and jumping while they slip cut
//! friction_only's cycles by half, measured, every row still within 7e-6), a jump at most 1000
//! times the last change, and a drift still to come above `rel_tol`; at most 8 a run.
//! Directions the differences do not excite (below 1e-5 of the dominant one) are left out of
//! the fit, not regularised: a ridge would bias a slow eigenvalue μ, and the jump moves by
//! δμ/(1 − μ)². The ODE integrators offer their state through [`solvers::Sink::adjust`] after
//! every step, the exact ones in the elastic phase (elasto_plastic: its free vibration).
//!
//! Measured 2026-12-12 on the full paper grid against a run with rel_tol 1e-8, no extrapolation
//! and rtol 1e-9: every converged row within 4e-6 (damper_assembly), 7e-7 (elasto_plastic),
//! 7e-6 (friction_only), with 0.81 M cycles integrated (1.22 M before the round-off branch and the jumps while a
//! regularised slider slips; the earlier one-mode
//! extrapolation, which needed 90 cycles of one real mode: 3.54 M; the old change-only test:
//! 1 669 damper_assembly rows off by more than 1e-5, up to 3.5e-3).

use models::{DamperKind, Observation};
use solvers::{Case, Excitation, Integrator, PeakSink, RunStats, Sink, SolveError};
use study::SteadyPlan;

/// Instants a forcing cycle on which adaptive steps must end: every cycle is then sampled the
/// same way, so the numerical steady state is periodic and the envelope does not jitter at the
/// integrator's tolerance (measured: without the grid, rows at β ≈ 2–3 never passed the test at
/// rtol 1e-7; with it none fails). 32 is finer than the steps the smooth phases take anyway.
const GRID_PER_CYCLE: u32 = 32;
/// A Poincaré extrapolation fits the linear cycle map d_{k+1} = M d_k to the differences of
/// consecutive cycle-end states, twice: on the earlier FIT_PAIRS pairs and on the later ones.
const FIT_PAIRS: usize = 5;
/// Cycle-end states a fit looks at: 2·FIT_PAIRS pairs of differences.
const FIT_SAMPLES: usize = 2 * FIT_PAIRS + 2;
/// The two fits' jumps must agree to this fraction of the jump (else the map is not yet linear,
/// or noise dominates the differences).
const FIT_AGREEMENT: f64 = 0.02;
/// Directions in which the differences carry less than this share of the largest Gram
/// eigenvalue (an amplitude below 1e-5 of it) are taken as not excited, and left alone.
const FIT_CUTOFF: f64 = 1e-10;
/// Largest jump, in multiples of the last cycle's change (a mode decaying by 0.999 a cycle).
const MAX_GAIN: f64 = 1000.0;
/// Relative distance to a cycle boundary within which a record sits on it.
const BOUNDARY: f64 = 1e-9;
/// A relative change of the envelope at or below this is round-off (a few thousand ulps):
/// its ratios measure nothing, and a mode slow enough to leave `rel_tol` still to come behind
/// such a change would need millions of cycles, far beyond the cap. Such a test passes.
const ROUND_OFF: f64 = 1e-12;
/// Extrapolations allowed in one run.
const MAX_JUMPS: u32 = 8;

/// Per-cycle envelope and the stopping rule.
struct CycleSink {
    period: f64,
    plan: SteadyPlan,
    /// (max u, min u) of each completed cycle since the last jump
    cycles: Vec<(f64, f64)>,
    /// max |f_d| over each completed cycle since the last jump, N
    cycle_force: Vec<f64>,
    cur_force: f64,
    /// cycles completed before the last jump
    closed_before: usize,
    /// the state at each cycle end since the last jump (the last FIT_SAMPLES)
    samples: Vec<Vec3>,
    /// max |y_i| over the steps since the last jump
    state_scale: Vec3,
    last_sample: usize,
    slip_force: f64,
    /// may a jump be made while the slider is near its slip force? (smooth models only)
    jump_while_slipping: bool,
    jumps: u32,
    /// change between the last window and the one before, relative, at each completed cycle
    /// from the first test on
    changes: Vec<f64>,
    /// consecutive tests passed
    passes: u32,
    /// consecutive tests whose change was round-off
    round_off_passes: u32,
    current: usize,
    cur_max: f64,
    cur_min: f64,
    converged: bool,
    peaks: PeakSink,
}

impl CycleSink {
    fn new(period: f64, plan: SteadyPlan, slip_force: f64, slip_tol: f64) -> Self {
        Self {
            period,
            plan,
            cycles: Vec::new(),
            cycle_force: Vec::new(),
            cur_force: 0.0,
            closed_before: 0,
            samples: Vec::new(),
            state_scale: [0.0; DIMS],
            last_sample: 0,
            slip_force,
            jump_while_slipping: false,
            jumps: 0,
            changes: Vec::new(),
            passes: 0,
            round_off_passes: 0,
            current: 0,
            cur_max: f64::MIN,
            cur_min: f64::MAX,
            converged: false,
            peaks: PeakSink::new(slip_force, slip_tol),
        }
    }

    fn envelope(&self, from: usize, to: usize) -> (f64, f64) {
        self.cycles[from..to].iter().fold((f64::MIN, f64::MAX), |(a, b), &(mx, mn)| (a.max(mx), b.min(mn)))
    }

    /// Cycles completed over the run.
    fn cycles_run(&self) -> usize {
        self.closed_before + self.cycles.len()
    }

    fn close_cycle(&mut self) {
        self.cycles.push((self.cur_max, self.cur_min));
        self.cycle_force.push(self.cur_force);
        self.cur_max = f64::MIN;
        self.cur_min = f64::MAX;
        self.cur_force = 0.0;
        let n = self.cycles.len();
        let w = self.plan.window_cycles as usize;
        if n >= (self.plan.min_cycles as usize).max(2 * w) {
            let (a_max, a_min) = self.envelope(n - w, n);
            let (b_max, b_min) = self.envelope(n - 2 * w, n - w);
            let scale = a_max.abs().max(a_min.abs()).max(f64::MIN_POSITIVE);
            let change = (a_max - b_max).abs().max((a_min - b_min).abs()) / scale;
            self.changes.push(change);
            let tol = self.plan.rel_tol;
            // distance to the limit if the changes keep shrinking by r per window:
            // change · (r + r² + …) = change · r/(1 − r)
            let j = self.changes.len();
            let half = (5 * w).min((j - 1) / 2);
            let pass = change <= tol
                && (change <= ROUND_OFF.min(0.1 * tol)
                    || half >= w && {
                        // the ratio per window over the last `half` cycles and over the `half`
                        // before, and the slower of the two: a faster mode dying out in the
                        // earlier stretch must not pass for a fast decay of what is left (a long
                        // baseline keeps r from being noisy; the tail divides by 1 − r)
                        let c = &self.changes;
                        let per_window = |a: f64, b: f64| (a / b).powf(w as f64 / half as f64);
                        let r_late = per_window(change, c[j - 1 - half]);
                        let r_early = per_window(c[j - 1 - half], c[j - 1 - 2 * half]);
                        let r = r_late.max(r_early);
                        if r < 1.0 && (r_late - r_early).abs() <= 0.25 * (1.0 - r) {
                            // a clean geometric decay (the two ratios agree): its tail is small
                            change * r / (1.0 - r) <= tol
                        } else if r >= 1.0 {
                            // not shrinking: integration noise, which is fine well below tol
                            change <= 0.1 * tol
                        } else {
                            // shrinking, but the ratios disagree: a faster mode still dying out
                            // (its changes were large over the baseline), or noise whose ratios
                            // are random — the round-off of an envelope already at its limit
                            // (measured: such rows, elasto_plastic after an exact jump, never
                            // passed six tests in a row and ran to the cap). Noise passes when
                            // it stayed small over the whole baseline.
                            change <= 0.1 * tol && c[j - 1 - 2 * half..j].iter().all(|&x| x <= tol)
                        }
                    });
            self.passes = if pass { self.passes + 1 } else { 0 };
            let round_off = change <= ROUND_OFF.min(0.1 * tol);
            self.round_off_passes = if round_off { self.round_off_passes + 1 } else { 0 };
            // six consecutive tests: a change passing through zero, or the beat of a decaying
            // free vibration, passes a test or three, not six (measured: with three, a row
            // stopped 2e-5 short of its limit after an extrapolation); but three changes in a
            // row at round-off are no such coincidence (far below resonance the transient is
            // gone in a few cycles, and the other three cycles cost a third of such a row)
            self.converged = self.passes >= 6 || self.round_off_passes >= 3;
        }
    }

    fn point(&mut self, t: f64, u: f64) {
        // a record on a cycle boundary (to 1e-9 of a period: the step grid's k·T/32 rounds
        // either way) belongs to both cycles
        // t ≥ 0: truncation is floor (through i64: `floor` and `as usize` are slow on the
        // baseline x86-64 target, and this runs every step)
        let k = (t / self.period + BOUNDARY) as i64 as usize;
        while self.current < k {
            if (t - k as i64 as f64 * self.period).abs() <= BOUNDARY * self.period {
                self.cur_max = self.cur_max.max(u);
                self.cur_min = self.cur_min.min(u);
            }
            self.close_cycle();
            self.current += 1;
        }
        self.cur_max = self.cur_max.max(u);
        self.cur_min = self.cur_min.min(u);
    }

    /// The Poincaré extrapolation (see the module doc): given the state `y` at a step end,
    /// replace it by the estimated limit of the cycle-end states when they converge along one
    /// slow mode. Returns true if it jumped.
    fn extrapolate(&mut self, t: f64, y: &mut [f64]) -> bool {
        let dims = y.len().min(DIMS);
        for i in 0..dims {
            self.state_scale[i] = self.state_scale[i].max(y[i].abs());
        }
        let k = (t / self.period).round();
        if (t - k * self.period).abs() > BOUNDARY * self.period || k as usize <= self.last_sample {
            return false;
        }
        // samples one cycle apart only (an integrator that steps over a cycle end breaks the run)
        if k as usize != self.last_sample + 1 {
            self.samples.clear();
        }
        self.last_sample = k as usize;
        let mut x = [0.0; DIMS];
        x[..dims].copy_from_slice(&y[..dims]);
        self.samples.push(x);
        if self.samples.len() > FIT_SAMPLES {
            self.samples.remove(0);
        }
        if !self.plan.extrapolate
            || self.converged
            || self.jumps >= MAX_JUMPS
            || self.samples.len() < FIT_SAMPLES
            || self.cycles.len() < FIT_SAMPLES
        {
            return false;
        }
        // only where the cycle map is smooth: the regularised sliders' everywhere (the fits'
        // agreement keeps the jump in the map's linear range), elasto_plastic's with the slider
        // well below its slip force throughout (a slip is a switch of the map's formula: jumps
        // made across one were measured 3.6e-3 off)
        let nf = self.cycle_force.len();
        if !self.jump_while_slipping
            && self.cycle_force[nf - FIT_SAMPLES..]
                .iter()
                .chain([&self.cur_force])
                .any(|&f| !(f < 0.5 * self.slip_force))
        {
            return false;
        }
        let Some(jump) = cycle_map_jump(&self.samples, &self.state_scale, dims) else {
            return false;
        };
        // worth it only while the drift still to come is above the tolerance
        let last = self.samples[FIT_SAMPLES - 1];
        let drift =
            (0..dims).map(|i| jump[i].abs() / last[i].abs().max(f64::MIN_POSITIVE)).fold(0.0, f64::max);
        if drift < self.plan.rel_tol {
            return false;
        }
        for i in 0..dims {
            y[i] = last[i] + jump[i];
        }
        self.jumps += 1;
        // the envelope so far belongs to the trajectory before the jump
        self.samples.clear();
        self.state_scale = [0.0; DIMS];
        self.closed_before += self.cycles.len();
        self.cycles.clear();
        self.cycle_force.clear();
        self.changes.clear();
        self.passes = 0;
        self.round_off_passes = 0;
        self.cur_max = y[0];
        self.cur_min = y[0];
        self.cur_force = 0.0;
        true
    }
}

/// Dimension of the states the extrapolation handles (u, u̇ and at most one damper state).
const DIMS: usize = 3;
type Vec3 = [f64; DIMS];
type Mat3 = [[f64; DIMS]; DIMS];

/// Solve `a x = b` on the leading `n × n` block by Gaussian elimination with partial pivoting;
/// `None` if singular. (3×3 at most, once per extrapolation attempt: no library call pays.)
fn solve_small(mut a: Mat3, mut b: Vec3, n: usize) -> Option<Vec3> {
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))?;
        if !(a[p][k].abs() > 0.0) || !a[p][k].is_finite() {
            return None;
        }
        a.swap(p, k);
        b.swap(p, k);
        for i in k + 1..n {
            let l = a[i][k] / a[k][k];
            for j in k..n {
                a[i][j] -= l * a[k][j];
            }
            b[i] -= l * b[k];
        }
    }
    let mut x = [0.0; DIMS];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| a[i][j] * x[j]).sum();
        x[i] = (b[i] - s) / a[i][i];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Eigen-decomposition `g = V diag(λ) Vᵀ` of a symmetric matrix (leading `n × n`) by cyclic
/// Jacobi rotations; returns (λ, V with eigenvectors as columns).
fn symmetric_eigen(mut g: Mat3, n: usize) -> (Vec3, Mat3) {
    let mut v = [[0.0; DIMS]; DIMS];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for _sweep in 0..30 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .filter(|(i, j)| i != j)
            .map(|(i, j)| g[i][j] * g[i][j])
            .sum();
        let diag: f64 = (0..n).map(|i| g[i][i] * g[i][i]).sum();
        if off <= 1e-30 * diag {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if g[p][q] == 0.0 {
                    continue;
                }
                let theta = (g[q][q] - g[p][p]) / (2.0 * g[p][q]);
                let sign = if theta >= 0.0 { 1.0 } else { -1.0 };
                let t = sign / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let sn = t * c;
                // G ← Jᵀ G J with the rotation J in the (p, q) plane
                for k in 0..n {
                    let (gkp, gkq) = (g[k][p], g[k][q]);
                    g[k][p] = c * gkp - sn * gkq;
                    g[k][q] = sn * gkp + c * gkq;
                }
                for k in 0..n {
                    let (gpk, gqk) = (g[p][k], g[q][k]);
                    g[p][k] = c * gpk - sn * gqk;
                    g[q][k] = sn * gpk + c * gqk;
                }
                for row in v.iter_mut().take(n) {
                    let (vp, vq) = (row[p], row[q]);
                    row[p] = c * vp - sn * vq;
                    row[q] = sn * vp + c * vq;
                }
            }
        }
    }
    (std::array::from_fn(|i| g[i][i]), v)
}

/// Least-squares `M` with `d[k + 1] ≈ M d[k]` over the given differences, on the subspace the
/// differences span (a pseudo-inverse of their Gram matrix: directions carrying less than
/// FIT_CUTOFF of the largest share are not excited and map to zero; a ridge would bias the
/// slow eigenvalue, and an error δ in an eigenvalue μ moves the jump by δ/(1 − μ)²).
fn fit_cycle_map(d: &[Vec3], n: usize) -> Option<Mat3> {
    let (mut g, mut c) = ([[0.0; DIMS]; DIMS], [[0.0; DIMS]; DIMS]);
    for w in d.windows(2) {
        for i in 0..n {
            for j in 0..n {
                g[i][j] += w[0][i] * w[0][j];
                c[i][j] += w[1][i] * w[0][j];
            }
        }
    }
    let (lambda, v) = symmetric_eigen(g, n);
    let top = lambda[..n].iter().copied().fold(0.0, f64::max);
    if !(top > 0.0 && top.is_finite()) {
        return None;
    }
    // G⁺ = Σ v_k v_kᵀ / λ_k over the excited directions
    let mut g_plus = [[0.0; DIMS]; DIMS];
    for k in 0..n {
        if lambda[k] > FIT_CUTOFF * top {
            for i in 0..n {
                for j in 0..n {
                    g_plus[i][j] += v[i][k] * v[j][k] / lambda[k];
                }
            }
        }
    }
    let mut m = [[0.0; DIMS]; DIMS];
    for i in 0..n {
        for j in 0..n {
            m[i][j] = (0..n).map(|k| c[i][k] * g_plus[k][j]).sum();
        }
    }
    Some(m)
}

/// The jump `x* − x_last = M (I − M)⁻¹ d_last` to the fixed point of the linear cycle map `M`.
fn fixed_point_jump(m: &Mat3, d_last: &Vec3, n: usize) -> Option<Vec3> {
    let mut i_m = [[0.0; DIMS]; DIMS];
    let mut md = [0.0; DIMS];
    for i in 0..n {
        for j in 0..n {
            i_m[i][j] = if i == j { 1.0 } else { 0.0 } - m[i][j];
            md[i] += m[i][j] * d_last[j];
        }
    }
    solve_small(i_m, md, n)
}

/// The Poincaré extrapolation of cycle-end states `samples` (one a cycle, FIT_SAMPLES of
/// them) to the fixed point of the cycle map, when the map is linear over them: fitted on the
/// earlier and on the later half of the differences, the two jumps must agree. Works in
/// coordinates scaled by each component's magnitude (the states have different units). This
/// `scale` holds each component's magnitude over the cycles (not at cycle ends only, where
/// u may pass through zero). This is reduced-rank extrapolation (Skelboe 1980, for periodic steady states of circuits): exact
/// for a linear map whatever its modes (a slow creep, a lightly damped free vibration).
fn cycle_map_jump(samples: &[Vec3], scale: &Vec3, n: usize) -> Option<Vec3> {
    // a component that never moved (the slip of an elasto-plastic damper that stays elastic)
    // has zero differences: any scale leaves it out of the fit
    let scale: Vec3 = std::array::from_fn(|i| if scale[i] > 0.0 { scale[i] } else { 1.0 });
    if !scale.iter().all(|s| s.is_finite()) {
        return None;
    }
    let d: Vec<Vec3> = samples
        .windows(2)
        .map(|w| {
            let mut v = [0.0; DIMS];
            for i in 0..n {
                v[i] = (w[1][i] - w[0][i]) / scale[i];
            }
            v
        })
        .collect();
    let d_last = d[d.len() - 1];
    let half = FIT_PAIRS;
    let early = fit_cycle_map(&d[..=half], n)?;
    let late = fit_cycle_map(&d[d.len() - 1 - half..], n)?;
    let (je, jl) = (fixed_point_jump(&early, &d_last, n)?, fixed_point_jump(&late, &d_last, n)?);
    let norm = |v: &Vec3| v[..n].iter().map(|x| x * x).sum::<f64>().sqrt();
    let diff: Vec3 = std::array::from_fn(|i| je[i] - jl[i]);
    let (size, step) = (norm(&jl), norm(&d_last));
    if !(size <= MAX_GAIN * step) || norm(&diff) > FIT_AGREEMENT * size {
        return None;
    }
    Some(std::array::from_fn(|i| jl[i] * scale[i]))
}

impl Sink for CycleSink {
    fn record(&mut self, o: &Observation) {
        self.peaks.record(o);
        self.cur_force = self.cur_force.max(o.damper_force.abs());
        self.point(o.t, o.disp);
    }
    fn adjust(&mut self, t: f64, y: &mut [f64]) -> bool {
        self.extrapolate(t, y)
    }
    fn extremum(&mut self, t: f64, u: f64) {
        self.peaks.extremum(t, u);
        self.point(t, u);
    }
    fn done(&self) -> bool {
        self.converged
    }
    fn slips_reported(&mut self) {
        self.peaks.slips_reported();
    }
    fn slip_started(&mut self, t: f64) {
        self.peaks.slip_started(t);
    }
}

/// The integrator of a steady-state run when the config names none: for the regularised
/// models DOPRI5/RODAS4 switching (stiff only while slipping; most cycles are smooth) at
/// [`steady_rtol`], else the model's accurate default.
pub fn default_integrator(kind: DamperKind, rel_tol: f64) -> Integrator {
    if kind.is_regularised() {
        Integrator::Auto { rtol: steady_rtol(kind, rel_tol) }
    } else {
        solvers::default_integrator(kind)
    }
}

/// The integrator tolerance of a regularised model's steady-state runs for the test tolerance
/// `rel_tol`: the integrator's error must sit below what the test measures (it extrapolates
/// from the changes per window). friction_only near resonance needs a tenth of it, the
/// assembly a third (`docs/performance.md` has the measurements).
pub fn steady_rtol(kind: DamperKind, rel_tol: f64) -> f64 {
    if kind == DamperKind::FrictionOnly { rel_tol / 10.0 } else { rel_tol / 3.0 }
}

/// A steady state (or the best estimate when the cap was hit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steady {
    /// max |u| over the last `window` cycles, m.
    pub amplitude_m: f64,
    /// Half the peak-to-peak u over the last `window` cycles, m.
    pub half_peak_to_peak_m: f64,
    /// Forcing cycles integrated (cycles skipped by extrapolations not counted).
    pub cycles: u32,
    /// Poincaré extrapolations made.
    pub jumps: u32,
    /// Did the envelope settle before the cap?
    pub converged: bool,
    /// Largest |damper force| over the run, N.
    pub max_damper_force_n: f64,
    /// Slip episodes over the run.
    pub slip_count: u64,
    /// Work and energy of the run.
    pub stats: RunStats,
}

/// Run `case` (its excitation must be harmonic; its `t_end_s` is ignored) to a steady state.
/// `slip_tol` is the relative distance to f_s that counts as slipping.
pub fn steady_state(case: &Case<'_>, plan: &SteadyPlan, slip_tol: f64) -> Result<Steady, SolveError> {
    let Excitation::Harmonic(h) = case.excitation else {
        return Err(SolveError::BadSetting { name: "excitation", value: 0.0, expected: "a harmonic force" });
    };
    let period = h.period();
    let mut sink = CycleSink::new(period, *plan, case.damper.slip_force_n, slip_tol);
    sink.jump_while_slipping = case.damper.kind.is_regularised();
    let run = Case {
        t_end_s: plan.max_cycles as f64 * period,
        excitation: Excitation::Harmonic(h.with_step_grid(GRID_PER_CYCLE)),
        ..*case
    };
    let stats = solvers::simulate(&run, &mut sink)?;
    if !sink.converged {
        // the run ended on the cap: close the last cycle if it is complete
        if sink.cycles_run() < plan.max_cycles as usize && sink.cur_max > f64::MIN {
            sink.close_cycle();
        }
    }
    let n = sink.cycles.len();
    let w = (plan.window_cycles as usize).min(n).max(1);
    if n == 0 {
        return Err(SolveError::Diverged { t: 0.0, what: "no complete forcing cycle" });
    }
    let (mx, mn) = sink.envelope(n - w, n);
    Ok(Steady {
        amplitude_m: mx.abs().max(mn.abs()),
        half_peak_to_peak_m: 0.5 * (mx - mn),
        cycles: sink.cycles_run() as u32,
        jumps: sink.jumps,
        converged: sink.converged,
        max_damper_force_n: sink.peaks.max_damper_force,
        slip_count: sink.peaks.slip_count,
        stats,
    })
}

#[cfg(test)]
mod tests {

    #[test]
    fn steady_runs_default_to_switching_at_a_fraction_of_the_test_tolerance() {
        use models::DamperKind as K;
        assert_eq!(default_integrator(K::FrictionOnly, 1e-6), Integrator::Auto { rtol: 1e-7 });
        assert_eq!(default_integrator(K::DamperAssembly, 1e-6), Integrator::Auto { rtol: 1e-6 / 3.0 });
        assert_eq!(default_integrator(K::ElastoPlastic, 1e-6), solvers::default_integrator(K::ElastoPlastic));
    }

    use super::*;
    use models::linear::steady_amplitude;
    use models::{DamperSpec, Frame, Harmonic};
    use solvers::Integrator;

    #[test]
    fn the_bare_frame_settles_on_the_closed_form_and_stops_early() {
        let plan = SteadyPlan {
            rel_tol: 1e-8,
            window_cycles: 3,
            min_cycles: 10,
            max_cycles: 5000,
            extrapolate: true,
        };
        for beta in [0.3, 1.0, 3.0] {
            let frame = Frame::new(1.0, 10.0 / beta, 0.05).expect("valid");
            let h = Harmonic::new(1.0, 10.0).expect("valid");
            let case = Case {
                frame,
                damper: DamperSpec::elastic(),
                excitation: Excitation::Harmonic(h),
                t_end_s: 1.0,
                integrator: Integrator::Exact { max_step_s: None },
            };
            let s = steady_state(&case, &plan, 1e-9).expect("runs");
            let x = steady_amplitude(&frame, 1.0, 10.0);
            assert!(s.converged && s.cycles < 5000, "beta {beta}: {} cycles", s.cycles);
            assert!((s.amplitude_m - x).abs() < 1e-6 * x, "beta {beta}: {} vs {x}", s.amplitude_m);
            assert!((s.half_peak_to_peak_m - x).abs() < 1e-6 * x);
        }
    }

    /// An observation of displacement `u` at `t` (nothing else matters to the cycle sink here).
    fn obs(t: f64, u: f64) -> Observation {
        Observation { t, disp: u, ..Observation::default() }
    }

    /// Feed the sink one cycle with envelope (a, −b).
    fn feed(sink: &mut CycleSink, n: usize, a: f64, b: f64) {
        let t = sink.period;
        sink.point((n as f64 + 0.25) * t, a);
        sink.point((n as f64 + 0.75) * t, -b);
    }

    /// Feed cycles with envelope (max, −min) = `env(n)` until the sink converges (or `cap`);
    /// the number of cycles fed.
    fn settle(env: impl FnMut(i32) -> (f64, f64), cap: i32) -> (CycleSink, i32) {
        let plan = SteadyPlan {
            rel_tol: 1e-6,
            window_cycles: 3,
            min_cycles: 10,
            max_cycles: 100_000,
            extrapolate: false,
        };
        let mut env = env;
        let mut sink = CycleSink::new(1.0, plan, 1.0, 1e-9);
        let mut n = 0;
        while !sink.converged && n < cap {
            let (a, b) = env(n);
            feed(&mut sink, n as usize, a, b);
            n += 1;
        }
        (sink, n)
    }

    #[test]
    fn a_slowly_settling_envelope_is_followed_to_its_limit() {
        // envelope 1 + 0.01 r^n, r = 0.999 a cycle (a creep of 1000 cycles' time constant): the
        // change over a 3-cycle window falls below 1e-6 when the distance is still 3.3e-4; the
        // tail test must wait until the distance itself is below the tolerance
        let env = |n: i32| 1.0 + 0.01 * 0.999f64.powi(n);
        let (sink, n) = settle(|n| (env(n), env(n)), 100_000);
        let distance = env(n - 1) - 1.0;
        assert!(sink.converged, "never converged");
        assert!(distance <= 2e-6, "stopped after {n} cycles, {distance:e} from the limit");
        // and not absurdly late: the distance reaches 1e-6 at n = ln(1e-4)/ln(r) ≈ 9200
        assert!(n < 11_000, "{n} cycles");
    }

    #[test]
    fn a_fast_transient_dying_out_does_not_hide_a_slow_creep() {
        // 1 + 0.05·0.7^n + 2e-4·0.999^n: measured against the change 30 cycles back, the ratio
        // would reflect the fast mode and the tail look tiny after ~40 cycles, 1.9e-4 short
        for (fast, rate) in [(0.05, 0.7), (0.01, 0.5)] {
            let env = |n: i32| 1.0 + fast * f64::powi(rate, n) + 2e-4 * 0.999f64.powi(n);
            let (sink, n) = settle(|n| (env(n), env(n)), 100_000);
            let distance = env(n - 1) - 1.0;
            assert!(
                sink.converged && distance <= 2e-6,
                "stopped after {n} cycles, {distance:e} from the limit"
            );
        }
    }

    /// A uniform number in [0, 1) from a linear congruential generator's state.
    fn uniform(x: &mut u64) -> f64 {
        *x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*x >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn an_envelope_that_only_jitters_below_the_tolerance_passes() {
        // integration noise of 2e-8 (relative) on a settled envelope: no trend to extrapolate
        let mut x: u64 = 12345;
        let (sink, n) = settle(
            |_| {
                let jitter = (uniform(&mut x) - 0.5) * 4e-8;
                (1.0 + jitter, 1.0 - jitter)
            },
            10_000,
        );
        assert!(sink.converged && n < 200, "{n} cycles");
    }

    #[test]
    fn a_transient_gone_to_round_off_passes_at_once() {
        // a fast transient (1e-3 · 0.01ⁿ, a frame far below resonance) and then round-off whose
        // ratios are random: with the baseline still holding the transient's large changes, the
        // noise branch failed every test whose change happened to shrink, and such rows ran
        // 30 cycles instead of 17 (damper_assembly, beta = 0.1, gamma2 = 1, tau = 0.08)
        let mut x: u64 = 987;
        let (sink, n) = settle(
            |n| {
                let v = 1.0 + 1e-3 * 0.01f64.powi(n) + uniform(&mut x) * 2e-15;
                (v, v)
            },
            1000,
        );
        // the transient is round-off from the 11th cycle: three round-off passes from there (a
        // cycle closes when the next one's first point arrives); without the round-off
        // branch, 22
        assert!(sink.converged && n <= 14, "{n} cycles");
    }

    /// The steady state of one frequency-response row (λ = 10 rad/s, A = 1 N, ξ = 0.05,
    /// α = 100 s/m, `auto` at `rtol`), with the stopping rule at `rel_tol`.
    fn row(
        kind: models::DamperKind,
        (beta, tau): (f64, f64),
        rel_tol: f64,
        rtol: f64,
        extrapolate: bool,
    ) -> Steady {
        let plan = SteadyPlan { rel_tol, window_cycles: 3, min_cycles: 6, max_cycles: 20_000, extrapolate };
        let case = Case {
            frame: Frame::new(1.0, 10.0 / beta, 0.05).expect("valid"),
            damper: DamperSpec { kind, gamma2: 1.0, slip_force_n: tau * 9.81, alpha_s_per_m: 100.0 },
            excitation: Excitation::Harmonic(Harmonic::new(1.0, 10.0).expect("valid")),
            t_end_s: 1.0,
            integrator: Integrator::Auto { rtol },
        };
        steady_state(&case, &plan, 0.05).expect("runs")
    }

    #[test]
    fn a_row_far_below_resonance_stops_soon_and_on_its_limit() {
        let kind = models::DamperKind::DamperAssembly;
        let s = row(kind, (0.1, 0.08), 1e-6, 1e-6 / 3.0, true);
        let tight = row(kind, (0.1, 0.08), 1e-9, 1e-10, false);
        // 10 cycles (without the round-off branch: 30)
        assert!(s.converged && s.cycles <= 11, "{} cycles", s.cycles);
        let err = (s.amplitude_m / tight.amplitude_m - 1.0).abs();
        assert!(err < 1e-6, "{} vs {}: {err:e}", s.amplitude_m, tight.amplitude_m);
    }

    #[test]
    fn a_regularised_slider_near_its_slip_force_may_jump() {
        // friction_only far above resonance: the slider's force stays above half its slip
        // force, and without jumps the slow approach took 838 cycles; its cycle map is smooth,
        // so the fit may be used there (not so elasto_plastic's, which switches at a slip)
        let kind = models::DamperKind::FrictionOnly;
        let s = row(kind, (10.0, 0.14), 1e-6, 1e-7, true);
        let tight = row(kind, (10.0, 0.14), 1e-9, 1e-10, false);
        assert!(s.max_damper_force_n > 0.5 * 0.14 * 9.81, "the case should be near its slip force");
        assert!(s.converged && s.cycles < 100 && s.jumps >= 1, "{} cycles, {} jumps", s.cycles, s.jumps);
        let err = (s.amplitude_m / tight.amplitude_m - 1.0).abs();
        assert!(err < 1e-6, "{} vs {} ({} cycles): {err:e}", s.amplitude_m, tight.amplitude_m, tight.cycles);
    }

    /// The stopping rule for the synthetic cycle maps: tight, extrapolating.
    fn map_plan() -> SteadyPlan {
        SteadyPlan { rel_tol: 1e-8, window_cycles: 3, min_cycles: 10, max_cycles: 100_000, extrapolate: true }
    }

    #[test]
    fn extrapolation_lands_on_the_fixed_point_of_a_linear_cycle_map() {
        // cycle-end states of a linear map with a slow mode (0.995 a cycle) and a fast one
        // (0.7): x_{n+1} − x* = M (x_n − x*). The envelope follows u = x[0].
        let mut sink = CycleSink::new(1.0, map_plan(), 1.0, 1e-9);
        let fixed = [0.8, -0.1, 0.02];
        let (slow, fast) = ([1.0, 0.3, -0.2], [0.2, -1.0, 0.5]);
        let (mut a, mut b) = (0.05, 0.05); // offsets along the two modes
        let mut n = 0;
        let mut jumped_at = None;
        while !sink.converged && n < 20_000 {
            let x: Vec<f64> = (0..3).map(|i| fixed[i] + a * slow[i] + b * fast[i]).collect();
            sink.record(&obs(n as f64 + 0.5, x[0]));
            sink.record(&obs(n as f64 + 0.75, -x[0]));
            let mut y = [0.0; 3];
            for i in 0..3 {
                y[i] = fixed[i] + 0.995 * a * slow[i] + 0.7 * b * fast[i];
            }
            sink.record(&obs(n as f64 + 1.0, y[0]));
            (a, b) = (0.995 * a, 0.7 * b);
            if sink.adjust(n as f64 + 1.0, &mut y) {
                // the map continues from the new state: decompose it on the modes again (the
                // fast one is gone by now, so the residual offset is along the slow mode)
                a = (y[0] - fixed[0] - b * fast[0]) / slow[0];
                jumped_at.get_or_insert(n);
                let miss: f64 = (0..3).map(|i| (y[i] - fixed[i]).abs()).fold(0.0, f64::max);
                assert!(miss < 1e-6, "jump {} lands {miss:e} from the fixed point", sink.jumps);
            }
            n += 1;
        }
        let first = jumped_at.expect("extrapolated");
        // without the jump the slow mode needs ln(1e-8/0.05)/ln(0.995) ≈ 3 100 cycles
        assert!(sink.converged && n < 400 && first < 100, "{n} cycles, first jump after {first}");
    }

    #[test]
    fn jacobi_recovers_the_eigen_decomposition_of_a_symmetric_matrix() {
        let g = [[4.0, 1.0, -2.0], [1.0, 2.0, 0.5], [-2.0, 0.5, 3.0]];
        let (lambda, v) = symmetric_eigen(g, 3);
        for k in 0..3 {
            // G v_k = λ_k v_k, ‖v_k‖ = 1
            let norm: f64 = (0..3).map(|i| v[i][k] * v[i][k]).sum();
            assert!((norm - 1.0).abs() < 1e-12);
            for i in 0..3 {
                let gv: f64 = (0..3).map(|j| g[i][j] * v[j][k]).sum();
                assert!((gv - lambda[k] * v[i][k]).abs() < 1e-12, "{gv} vs {}", lambda[k] * v[i][k]);
            }
        }
        // trace and determinant are invariants
        assert!((lambda.iter().sum::<f64>() - 9.0).abs() < 1e-12);
        let det = 4.0 * (6.0 - 0.25) - 1.0 * (3.0 + 1.0) - 2.0 * (0.5 + 4.0);
        assert!((lambda.iter().product::<f64>() - det).abs() < 1e-10);
    }

    #[test]
    fn extrapolation_jumps_over_a_lightly_damped_free_vibration_and_a_creep() {
        // the cycle map of a frame far above resonance: the free vibration turns by 0.63 rad and
        // decays by 3 % a forcing cycle (a complex pair: no single ratio describes it) while a
        // slider offset creeps away by 0.15 % a cycle. A one-mode extrapolation never fits this;
        // the fitted linear map lands on the fixed point at once.
        let fixed = [0.01, -0.002, 0.3];
        let (rho, phi, slow) = (0.97f64, 0.63f64, 0.9985);
        // modes in state space: the pair acts on (e1, e2) = columns below, the creep on e3
        let basis = [[1.0, 0.2, 0.1], [0.0, 1.0, -0.3], [0.5, 0.1, 1.0]];
        let state = |z: [f64; 3]| -> [f64; 3] {
            std::array::from_fn(|i| fixed[i] + (0..3).map(|k| basis[i][k] * z[k]).sum::<f64>())
        };
        let step = |z: [f64; 3]| {
            let (c, s) = (rho * phi.cos(), rho * phi.sin());
            [c * z[0] - s * z[1], s * z[0] + c * z[1], slow * z[2]]
        };
        let mut sink = CycleSink::new(1.0, map_plan(), 1.0, 1e-9);
        let mut z = [3e-3, 0.0, 1e-3];
        let mut last = None;
        let mut n = 0;
        while !sink.converged && n < 20_000 {
            let x = state(z);
            sink.record(&obs(n as f64 + 0.5, x[0]));
            sink.record(&obs(n as f64 + 0.75, -x[0]));
            z = step(z);
            let mut y = state(z);
            sink.record(&obs(n as f64 + 1.0, y[0]));
            if sink.adjust(n as f64 + 1.0, &mut y) {
                // back to modal coordinates: solve basis · z = y − fixed
                let r: [f64; 3] = std::array::from_fn(|i| y[i] - fixed[i]);
                z = solve_small(basis, r, 3).expect("a regular basis");
                let miss = (0..3).map(|i| (y[i] - fixed[i]).abs() / fixed[i].abs()).fold(0.0, f64::max);
                last = Some((n, miss));
            }
            n += 1;
        }
        let (at, miss) = last.expect("extrapolated");
        assert!(miss < 1e-6, "the last jump (after {at} cycles) lands {miss:e} from the fixed point");
        // without jumps: the free vibration needs ln(1e-8/3e-3)/ln(0.97) ≈ 410 cycles, the creep
        // 6 000. The first fit sees the free vibration only (the creep's changes are 1e-3 of
        // its), the second the creep.
        assert!(sink.converged && sink.jumps <= 3 && n < 60, "{n} cycles, {} jumps", sink.jumps);
    }

    #[test]
    fn a_row_at_its_limit_to_round_off_passes_the_test() {
        // elasto_plastic far above resonance never slips: the exact integrator's jump lands on
        // the periodic state, and the envelope's changes are round-off in a repeating pattern
        // (2e-15, 6e-15, 1e-14, 9e-15, …) whose ratios are neither a clean decay nor growth.
        // With only those two branches the row ran to the cap of 10 000 cycles.
        let plan = SteadyPlan {
            rel_tol: 1e-6,
            window_cycles: 3,
            min_cycles: 6,
            max_cycles: 10_000,
            extrapolate: true,
        };
        let beta = 9.232325452886464;
        let case = Case {
            frame: Frame::new(1.0, 10.0 / beta, 0.05).expect("valid"),
            damper: DamperSpec {
                kind: models::DamperKind::ElastoPlastic,
                gamma2: 0.5,
                slip_force_n: 0.06 * 9.81,
                alpha_s_per_m: 100.0,
            },
            excitation: Excitation::Harmonic(Harmonic::new(1.0, 10.0).expect("valid")),
            t_end_s: 1.0,
            integrator: Integrator::Exact { max_step_s: None },
        };
        let s = steady_state(&case, &plan, 1e-9).expect("runs");
        assert!(s.converged && s.cycles < 100 && s.jumps >= 1, "{} cycles, {} jumps", s.cycles, s.jumps);
    }

    #[test]
    fn the_cap_marks_the_row_unconverged() {
        let plan =
            SteadyPlan { rel_tol: 1e-12, window_cycles: 3, min_cycles: 6, max_cycles: 8, extrapolate: true };
        let frame = Frame::new(1.0, 1.0, 0.01).expect("valid");
        let case = Case {
            frame,
            damper: DamperSpec::elastic(),
            excitation: Excitation::Harmonic(Harmonic::new(1.0, 10.0).expect("valid")),
            t_end_s: 1.0,
            integrator: Integrator::Exact { max_step_s: None },
        };
        let s = steady_state(&case, &plan, 1e-9).expect("runs");
        assert!(!s.converged);
        assert_eq!(s.cycles, 8);
    }
}
