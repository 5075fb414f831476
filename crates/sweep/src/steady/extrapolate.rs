//! Poincaré extrapolation: jump to the fixed point of the fitted cycle map.
//!
//! Near a periodic steady state the map from one cycle-end state to the next is close to linear,
//! x_{n+1} − x* ≈ M (x_n − x*), and the slow parts of the approach are its eigenvalues near 1: a
//! creeping slider offset (real), and the free vibration of a frame far above resonance, which
//! decays by e^(−2πξ/β) and turns by 2π/β a forcing cycle (a complex pair: no single ratio
//! describes it). M is fitted by least squares to the differences of the last [`FIT_SAMPLES`]
//! cycle-end states (reduced-rank extrapolation, as Skelboe 1980 did for the periodic steady
//! states of circuits), and the state jumps to x* = x_n + M (I − M)⁻¹ (x_n − x_{n−1}); the
//! stopping rule then starts afresh.
//!
//! A jump needs the fits on the earlier and on the later half of the differences to agree to
//! [`FIT_AGREEMENT`] of the jump (the map is linear over the window); for elasto_plastic the
//! slider below half its slip force throughout (its cycle map switches formula at a slip; the
//! regularised sliders' maps are smooth); a jump at most [`MAX_GAIN`] times the last change; a
//! drift still to come above `rel_tol`; at most [`MAX_JUMPS`] a run. Directions the differences
//! do not excite are left out of the fit, not regularised: a ridge would bias a slow eigenvalue
//! μ, and the jump moves by δμ/(1 − μ)². The integrators offer their state through
//! [`solvers::Sink::adjust`] after every step (the exact ones in the elastic phase only).

use super::cycles::{BOUNDARY, CycleSink};
use super::linalg::{DIMS, Mat3, Vec3, solve_small, symmetric_eigen};

/// A Poincaré extrapolation fits the linear cycle map d_{k+1} = M d_k to the differences of
/// consecutive cycle-end states, twice: on the earlier FIT_PAIRS pairs and on the later ones.
const FIT_PAIRS: usize = 5;
/// Cycle-end states a fit looks at: 2·FIT_PAIRS pairs of differences.
pub(super) const FIT_SAMPLES: usize = 2 * FIT_PAIRS + 2;
/// The two fits' jumps must agree to this fraction of the jump (else the map is not yet linear,
/// or noise dominates the differences).
const FIT_AGREEMENT: f64 = 0.02;
/// Directions in which the differences carry less than this share of the largest Gram
/// eigenvalue (an amplitude below 1e-5 of it) are taken as not excited, and left alone.
const FIT_CUTOFF: f64 = 1e-10;
/// Largest jump, in multiples of the last cycle's change (a mode decaying by 0.999 a cycle).
const MAX_GAIN: f64 = 1000.0;
/// Relative distance to a cycle boundary within which a record sits on it.
/// Extrapolations allowed in one run.
const MAX_JUMPS: u32 = 8;

impl CycleSink {
    /// Given the state `y` at a step end, replace it by the fixed point of the fitted cycle map
    /// when it is a cycle end and the fit may be trusted. Returns true if it jumped.
    pub(super) fn extrapolate(&mut self, t: f64, y: &mut [f64]) -> bool {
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
        // made across one land far off)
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
        self.samples.clear();
        self.state_scale = [0.0; DIMS];
        self.restart(y[0]);
        true
    }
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

#[cfg(test)]
mod tests {
    use super::super::cycles::observation as obs;
    use super::*;
    use solvers::Sink;
    use study::SteadyPlan;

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
}
