//! Synthetic accelerograms: filtered, enveloped Gaussian white noise ([`synthesize`]), and four
//! named presets that stand in for the paper's four records ([`SyntheticSpec::preset_set`]).
//!
//! The model is documented on [`synthesize`].

use crate::error::MotionError;
use crate::record::{Header, Quantity, Record};
use crate::write::npts_dt_line;

/// Largest number of samples [`SyntheticSpec::validate`] accepts (10⁷, e.g. 1000 s at 10 kHz).
pub const MAX_SYNTHETIC_NPTS: usize = 10_000_000;

/// Parameters of one synthetic record; see [`synthesize`] for the model.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntheticSpec {
    /// Record name (file stem when written).
    pub name: String,
    /// Seed of the noise generator.
    pub seed: u64,
    /// Length, s; the record has `round(duration_s / dt_s)` samples.
    pub duration_s: f64,
    /// Time step, s.
    pub dt_s: f64,
    /// Peak ground acceleration of the result, g.
    pub pga_g: f64,
    /// Kanai–Tajimi ground frequency ω_g, rad/s (must be below the Nyquist frequency π/dt).
    pub ground_freq_rad_s: f64,
    /// Kanai–Tajimi ground damping ratio ζ_g (dimensionless, > 0).
    pub ground_damping: f64,
    /// Clough–Penzien high-pass frequency ω_f, rad/s; 0 disables the high-pass.
    pub high_pass_freq_rad_s: f64,
    /// Clough–Penzien damping ratio ζ_f (dimensionless, > 0 when the high-pass is on).
    pub high_pass_damping: f64,
    /// Envelope rise time t1, s: the envelope grows as `(t/t1)²` up to t1.
    pub rise_time_s: f64,
    /// End of the strong phase t2, s (≥ t1): the envelope is 1 from t1 to t2.
    pub strong_end_s: f64,
    /// Envelope decay rate c, 1/s: `exp(-c (t - t2))` after t2.
    pub decay_per_s: f64,
}

impl SyntheticSpec {
    /// Four distinct deterministic records standing in for the paper's four (Table 1), which are
    /// PEER records we may not redistribute. Rough likenesses only (duration, time step, PGA,
    /// site stiffness); none reproduces a real record's waveform.
    ///
    /// | name | stands in for | duration, dt | PGA | ω_g, ζ_g | envelope t1, t2, c |
    /// |---|---|---|---|---|---|
    /// | `SYNTH1_SFERN_ROCK` | San Fernando 1971, Pacoima Dam (rock, near fault) | 40 s, 0.01 s | 1.22 g | 25 rad/s, 0.6 | 1.5, 8, 0.30 |
    /// | `SYNTH2_NORTHR_ROCK` | Northridge 1994, Pacoima Dam downstream (rock) | 30 s, 0.01 s | 0.43 g | 20 rad/s, 0.6 | 2, 10, 0.25 |
    /// | `SYNTH3_CAPEMEND_SOIL` | Cape Mendocino 1992 (stiff soil, near fault) | 30 s, 0.02 s | 1.49 g | 15.6 rad/s, 0.6 | 1, 6, 0.35 |
    /// | `SYNTH4_DUZCE_FAR` | Duzce 1999, Arcelik (stiff soil, 149 km) | 40 s, 0.01 s | 0.10 g | 10 rad/s, 0.4 | 5, 20, 0.20 |
    pub fn preset_set() -> Vec<SyntheticSpec> {
        let spec = |name: &str, seed, duration_s, dt_s, pga_g, wg, zg, wf, zf, t1, t2, c| SyntheticSpec {
            name: name.to_string(),
            seed,
            duration_s,
            dt_s,
            pga_g,
            ground_freq_rad_s: wg,
            ground_damping: zg,
            high_pass_freq_rad_s: wf,
            high_pass_damping: zf,
            rise_time_s: t1,
            strong_end_s: t2,
            decay_per_s: c,
        };
        vec![
            spec("SYNTH1_SFERN_ROCK", 19710209, 40.0, 0.01, 1.22, 25.0, 0.6, 1.5, 0.6, 1.5, 8.0, 0.30),
            spec("SYNTH2_NORTHR_ROCK", 19940117, 30.0, 0.01, 0.43, 20.0, 0.6, 1.0, 0.7, 2.0, 10.0, 0.25),
            spec("SYNTH3_CAPEMEND_SOIL", 19920425, 30.0, 0.02, 1.49, 15.6, 0.6, 2.0, 0.6, 1.0, 6.0, 0.35),
            spec("SYNTH4_DUZCE_FAR", 19991112, 40.0, 0.01, 0.10, 10.0, 0.4, 0.8, 0.7, 5.0, 20.0, 0.20),
        ]
    }

    /// Number of samples, `round(duration_s / dt_s)` (0 if either is not finite and positive).
    pub fn npts(&self) -> usize {
        let n = (self.duration_s / self.dt_s).round();
        if n.is_finite() && n > 0.0 { n.min(usize::MAX as f64) as usize } else { 0 }
    }

    /// Checks every field against the ranges documented on it.
    ///
    /// # Errors
    /// [`MotionError::BadSpec`] naming the first field out of range.
    pub fn validate(&self) -> Result<(), MotionError> {
        let bad =
            |field, value, why| Err(MotionError::BadSpec { name: self.name.clone(), field, value, why });
        let pos = |v: f64| v.is_finite() && v > 0.0;
        let nonneg = |v: f64| v.is_finite() && v >= 0.0;
        if !pos(self.dt_s) {
            return bad("dt_s", self.dt_s, "a positive finite number of seconds");
        }
        if !pos(self.duration_s) || !(2..=MAX_SYNTHETIC_NPTS).contains(&self.npts()) {
            return bad("duration_s", self.duration_s, "between 2 and 10^7 time steps long");
        }
        if !pos(self.pga_g) {
            return bad("pga_g", self.pga_g, "a positive finite number of g");
        }
        let nyquist = std::f64::consts::PI / self.dt_s;
        if !pos(self.ground_freq_rad_s) || self.ground_freq_rad_s >= nyquist {
            return bad("ground_freq_rad_s", self.ground_freq_rad_s, "positive and below pi/dt_s");
        }
        if !pos(self.ground_damping) {
            return bad("ground_damping", self.ground_damping, "a positive damping ratio");
        }
        if !nonneg(self.high_pass_freq_rad_s) || self.high_pass_freq_rad_s >= nyquist {
            return bad(
                "high_pass_freq_rad_s",
                self.high_pass_freq_rad_s,
                "0 (off) or positive and below pi/dt_s",
            );
        }
        if self.high_pass_freq_rad_s > 0.0 && !pos(self.high_pass_damping) {
            return bad("high_pass_damping", self.high_pass_damping, "a positive damping ratio");
        }
        if !pos(self.rise_time_s) {
            return bad("rise_time_s", self.rise_time_s, "a positive number of seconds");
        }
        if !(self.strong_end_s.is_finite() && self.strong_end_s >= self.rise_time_s) {
            return bad("strong_end_s", self.strong_end_s, "finite and at least rise_time_s");
        }
        if !nonneg(self.decay_per_s) {
            return bad("decay_per_s", self.decay_per_s, "a non-negative rate in 1/s");
        }
        Ok(())
    }

    /// Envelope at time `t_s`.
    fn envelope(&self, t_s: f64) -> f64 {
        if t_s < self.rise_time_s {
            let r = t_s / self.rise_time_s;
            r * r
        } else if t_s <= self.strong_end_s {
            1.0
        } else {
            (-self.decay_per_s * (t_s - self.strong_end_s)).exp()
        }
    }
}

/// Synthesises the record `spec` describes: `npts()` samples in g, starting at 0, final
/// trapezoidal velocity 0, PGA exactly `pga_g`, header lines saying SYNTHETIC with every
/// parameter, units g. The header is the one [`crate::write_at2`] writes, so a write → parse
/// round trip returns an equal record.
///
/// Model, in order:
/// 1. Gaussian white noise `w_k = z_k / sqrt(dt)`, `z_k ~ N(0, 1)` from a SplitMix64 generator
///    and the Box–Muller transform, held constant over each step (zero-order hold).
/// 2. Kanai–Tajimi ground filter: `x'' + 2 ζ_g ω_g x' + ω_g² x = -w`, output the absolute
///    acceleration `a_KT = -(2 ζ_g ω_g x' + ω_g² x)`.
/// 3. Clough–Penzien high-pass (off when `high_pass_freq_rad_s == 0`):
///    `y'' + 2 ζ_f ω_f y' + ω_f² y = a_KT`, output `a_CP = y''`, which removes the long-period
///    content that makes velocity and displacement drift.
///
///    Both filters start at rest and are integrated together with classical RK4 in
///    `n = max(4, ceil(ω_max · dt / 0.1))` substeps per sample (`ω_max · h ≤ 0.1`); quadrupling
///    `n` changes the presets by less than 1e-6 of their PGA (tested).
/// 4. Jennings envelope `e(t)`: `(t/t1)²` for `t < t1`, `1` up to `t2`, `exp(-c (t - t2))` after.
/// 5. Baseline correction: subtract `λ e(t)` with `λ` chosen so that the trapezoidal integral of
///    the record (the final ground velocity) is zero. Because `e(0) = 0`, the record still
///    starts at rest: `a(0) = 0`, and `v(0) = d(0) = 0` by convention.
/// 6. Scaling to `pga_g`; the peak sample is then set to exactly `±pga_g`.
///
/// Determinism: the same spec gives the same `f64` bits on the same platform. The generator and
/// filters use only `+ - * /` and `sqrt`; `ln`, `cos`, `sin` and `exp` come from the platform's
/// math library, which may differ in the last bit between platforms.
///
/// # Panics
/// If `spec` fails [`SyntheticSpec::validate`]; use [`try_synthesize`] for specs from files.
pub fn synthesize(spec: &SyntheticSpec) -> Record {
    match try_synthesize(spec) {
        Ok(r) => r,
        Err(e) => panic!("synthesize: {e}"),
    }
}

/// [`synthesize`], returning an error for an invalid spec instead of panicking.
///
/// # Errors
/// [`MotionError::BadSpec`] from [`SyntheticSpec::validate`].
pub fn try_synthesize(spec: &SyntheticSpec) -> Result<Record, MotionError> {
    spec.validate()?;
    let substeps = Filters::new(spec).substeps(spec.dt_s);
    generate(spec, substeps)
}

/// The model with a given number of RK4 substeps per sample; `spec` is valid.
fn generate(spec: &SyntheticSpec, substeps: usize) -> Result<Record, MotionError> {
    let npts = spec.npts();
    let dt = spec.dt_s;
    let filter = Filters::new(spec);
    let h = dt / substeps as f64;

    let mut noise = Gaussian::new(spec.seed);
    let mut state = [0.0; 4];
    let mut values = Vec::with_capacity(npts);
    let mut env = Vec::with_capacity(npts);
    for k in 0..npts {
        let e = spec.envelope(k as f64 * dt);
        env.push(e);
        values.push(e * filter.output(&state));
        let w = noise.sample() / dt.sqrt();
        for _ in 0..substeps {
            filter.rk4_step(&mut state, w, h);
        }
    }

    // Final velocity v_end = dt * (sum - (first + last) / 2), likewise for the envelope.
    let trapz = |x: &[f64]| x.iter().sum::<f64>() - 0.5 * (x[0] + x[x.len() - 1]);
    let lambda = trapz(&values) / trapz(&env);
    for (a, e) in values.iter_mut().zip(&env) {
        *a -= lambda * e;
    }

    let (peak_index, peak) = values
        .iter()
        .enumerate()
        .fold((0, 0.0f64), |best, (i, v)| if v.abs() > best.1.abs() { (i, *v) } else { best });
    if !(peak.is_finite() && peak != 0.0) {
        return Err(MotionError::ZeroRecord { name: spec.name.clone(), npts });
    }
    let k = spec.pga_g / peak.abs();
    for a in &mut values {
        *a *= k;
    }
    values[peak_index] = spec.pga_g.copysign(peak);

    Ok(Record { name: spec.name.clone(), header: synthetic_header(spec, npts), values })
}

/// How the first line of every record [`synthesize`] makes begins: a file written from one
/// ([`crate::write_at2`]) keeps it, so the record is known for generated wherever it goes
/// ([`crate::Header::is_synthetic`]).
pub const SYNTHETIC_TITLE: &str = "SYNTHETIC GROUND MOTION, NOT A RECORDED EARTHQUAKE";

fn synthetic_header(spec: &SyntheticSpec, npts: usize) -> Header {
    let title = format!("{SYNTHETIC_TITLE} (fdamp motion::synthesize)");
    let event = format!(
        "SYNTHETIC {}, seed {}, Kanai-Tajimi wg={} rad/s zg={}, Clough-Penzien wf={} rad/s zf={}, \
         Jennings envelope t1={} s t2={} s c={} 1/s, baseline-corrected, PGA {} g",
        spec.name,
        spec.seed,
        spec.ground_freq_rad_s,
        spec.ground_damping,
        spec.high_pass_freq_rad_s,
        spec.high_pass_damping,
        spec.rise_time_s,
        spec.strong_end_s,
        spec.decay_per_s,
        spec.pga_g,
    )
    .replace(['\n', '\r'], " ");
    let units = "ACCELERATION TIME SERIES IN UNITS OF G".to_string();
    let lines =
        vec![title.clone(), event.trim_end().to_string(), units.clone(), npts_dt_line(npts, spec.dt_s)];
    Header {
        title,
        event: lines[1].clone(),
        units,
        lines,
        npts,
        dt_s: spec.dt_s,
        npts_line: 4,
        quantity: Quantity::Acceleration,
    }
}

/// The Kanai–Tajimi and Clough–Penzien filters in series, state `[x, x', y, y']`.
struct Filters {
    /// `2 ζ_g ω_g`, `ω_g²`, `2 ζ_f ω_f`, `ω_f²`.
    c_g: f64,
    k_g: f64,
    c_f: f64,
    k_f: f64,
    omega_max: f64,
}

impl Filters {
    fn new(spec: &SyntheticSpec) -> Self {
        let (wg, wf) = (spec.ground_freq_rad_s, spec.high_pass_freq_rad_s);
        Filters {
            c_g: 2.0 * spec.ground_damping * wg,
            k_g: wg * wg,
            c_f: if wf > 0.0 { 2.0 * spec.high_pass_damping * wf } else { 0.0 },
            k_f: wf * wf,
            omega_max: wg.max(wf),
        }
    }

    /// RK4 substeps per sample so that `ω_max h ≤ 0.1` (at least 4; at most 32 since
    /// `ω_max < π/dt`).
    fn substeps(&self, dt: f64) -> usize {
        ((self.omega_max * dt / 0.1).ceil() as usize).max(4)
    }

    fn a_kt(&self, s: &[f64; 4]) -> f64 {
        -(self.c_g * s[1] + self.k_g * s[0])
    }

    /// The filtered acceleration `a_CP = y''` for state `s`.
    fn output(&self, s: &[f64; 4]) -> f64 {
        self.a_kt(s) - self.c_f * s[3] - self.k_f * s[2]
    }

    fn rhs(&self, s: &[f64; 4], w: f64) -> [f64; 4] {
        let a_kt = self.a_kt(s);
        [s[1], a_kt - w, s[3], a_kt - self.c_f * s[3] - self.k_f * s[2]]
    }

    fn rk4_step(&self, s: &mut [f64; 4], w: f64, h: f64) {
        let add = |a: &[f64; 4], b: &[f64; 4], f: f64| std::array::from_fn(|i| a[i] + f * b[i]);
        let k1 = self.rhs(s, w);
        let k2 = self.rhs(&add(s, &k1, h / 2.0), w);
        let k3 = self.rhs(&add(s, &k2, h / 2.0), w);
        let k4 = self.rhs(&add(s, &k3, h), w);
        for i in 0..4 {
            s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
}

/// Standard normal samples: SplitMix64 (Steele, Lea & Flood 2014) and the Box–Muller transform,
/// both outputs used.
struct Gaussian {
    state: u64,
    spare: Option<f64>,
}

impl Gaussian {
    fn new(seed: u64) -> Self {
        Gaussian { state: seed, spare: None }
    }

    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in the open interval (0, 1): 53 random bits, offset by half an ulp.
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn sample(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let r = (-2.0 * self.uniform().ln()).sqrt();
        let theta = std::f64::consts::TAU * self.uniform();
        self.spare = Some(r * theta.sin());
        r * theta.cos()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn small(seed: u64) -> SyntheticSpec {
        SyntheticSpec { name: "T".into(), seed, duration_s: 10.0, ..SyntheticSpec::preset_set()[0].clone() }
    }

    #[test]
    fn splitmix64_matches_the_reference_sequence() {
        // First outputs of the reference C implementation (Vigna, splitmix64.c) for seed 0.
        let mut g = Gaussian::new(0);
        assert_eq!(g.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(g.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(g.next_u64(), 0x06C4_5D18_8009_454F);
    }

    #[test]
    fn gaussian_has_unit_variance() {
        let mut g = Gaussian::new(7);
        let n = 200_000;
        let (mut s, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let z = g.sample();
            s += z;
            s2 += z * z;
        }
        let mean = s / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01 && (var - 1.0).abs() < 0.01, "mean {mean} var {var}");
    }

    #[test]
    fn record_starts_at_rest_ends_at_zero_velocity_and_has_the_pga() {
        let spec = small(1);
        let r = synthesize(&spec);
        assert_eq!(r.npts(), 1000);
        assert_eq!(r.values[0], 0.0);
        assert_eq!(r.pga_g(), spec.pga_g);
        let v_end = r.dt_s() * (r.values.iter().sum::<f64>() - 0.5 * (r.values[0] + r.values[999]));
        // Relative to the scale of velocity, pga * duration.
        assert!(v_end.abs() < 1e-12 * spec.pga_g * spec.duration_s, "{v_end}");
    }

    #[test]
    fn filter_integration_is_converged_at_the_chosen_substeps() {
        for spec in SyntheticSpec::preset_set() {
            let n = Filters::new(&spec).substeps(spec.dt_s);
            let chosen = generate(&spec, n).unwrap();
            let fine = generate(&spec, 4 * n).unwrap();
            let diff = chosen.values.iter().zip(&fine.values).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            // Measured: at most 2.3e-7 of the PGA (SYNTH3, 0.02 s steps).
            assert!(diff < 1e-6 * spec.pga_g, "{}: {n} vs {} substeps differ by {diff} g", spec.name, 4 * n);
        }
    }

    #[test]
    fn invalid_specs_are_named() {
        let mut s = small(1);
        s.ground_freq_rad_s = 400.0; // above pi / 0.01
        assert!(matches!(try_synthesize(&s), Err(MotionError::BadSpec { field: "ground_freq_rad_s", .. })));
        let mut s = small(1);
        s.dt_s = f64::NAN;
        assert!(matches!(s.validate(), Err(MotionError::BadSpec { field: "dt_s", .. })));
        let mut s = small(1);
        s.strong_end_s = 0.5;
        assert!(matches!(s.validate(), Err(MotionError::BadSpec { field: "strong_end_s", .. })));
        let mut s = small(1);
        s.duration_s = 1e9;
        assert!(matches!(s.validate(), Err(MotionError::BadSpec { field: "duration_s", .. })));
        for p in SyntheticSpec::preset_set() {
            p.validate().unwrap();
        }
    }

    #[test]
    fn high_pass_removes_long_period_drift() {
        // Final displacement (double trapezoid), averaged over seeds: the Clough-Penzien filter
        // takes out the long-period content that makes it drift.
        let final_disp = |r: &Record| {
            let (mut v, mut d) = (0.0, 0.0);
            for w in r.values.windows(2) {
                let v_next = v + 0.5 * (w[0] + w[1]) * r.dt_s();
                d += 0.5 * (v + v_next) * r.dt_s();
                v = v_next;
            }
            d.abs()
        };
        let mean = |high_pass_freq_rad_s: f64| {
            (1..=16)
                .map(|seed| final_disp(&synthesize(&SyntheticSpec { high_pass_freq_rad_s, ..small(seed) })))
                .sum::<f64>()
                / 16.0
        };
        let (on, off) = (mean(1.5), mean(0.0));
        assert!(on < 0.5 * off, "mean |d_end| {on} with the high-pass vs {off} without");
    }
}
