//! The event-driven integrator that is exact between events, for per-storey elasto-plastic
//! dampers (k_b,i in series with a slider capped at ±f_s,i), the bare building (no dampers) and
//! the stiffened one (f_s = ∞).
//!
//! Each stick/slip pattern is a linear system with constant matrices ([`crate::pattern`]); under
//! a ramp or sine of ground acceleration its motion is known in closed form at any instant, from
//! the modal state z (x_free = V z, z_k(t) = e^{λ_k (t − t0)} z_k(t0)). The run steps on a grid
//! (sub-steps of the record's samples, at most `max_step_s`), which only says where to look: on
//! each step every event function (a stuck storey's |k_b,i (d_i − u_p,i)| reaching f_s,i, a
//! slipping storey's s_i ḋ_i reaching 0) and every peak signal (drifts, absolute floor
//! accelerations, base shear, damper forces, roof displacement) is examined by the certified searches of
//! `search.rs`, so an event or a maximum between the grid points is found wherever it is, and
//! located to round-off. A storey whose drift velocity reaches zero sticks if the motion does not
//! keep pushing it (s_i d̈_i ≤ 0, the same in both patterns at that instant); one that reaches its
//! slip force slips in the force's direction.
//!
//! Energy: the input and viscous work of every step are integrated in closed form along the
//! modal motion (each is a sum of τʲ e^{wτ} terms); the sliders dissipate Σ f_s,i × slip_i; the
//! kinetic and strain energies are read at the end. The residual of the account therefore checks
//! the motion, and is round-off.
//!
//! Files: this one is the driver (the grid, the event searches and the switch between patterns,
//! the peaks and their waiting candidates, the energy account); `exact/signals.rs` evaluates a
//! phase's closed form and bounds its derivatives; `exact/work.rs` integrates a step's work.
//! Where the time goes (30 storeys, RSN77): evaluating the signals at the pieces' ends about a
//! quarter, the patterns' eigendecompositions a sixth, the probes of the searches (each an
//! exponential per mode) an eighth. Why about 970 lines: `Run::piece` (the search of one piece
//! for events and peaks, about 250 lines) and `run` (160) are still one function each; they want
//! the cut the SDOF drivers got (issue #15 notes it as open).

use crate::building::Building;
use crate::dampers::StoreyDampers;
use crate::error::{FrameError, check_duration};
use crate::load::{Accel, GroundLoad};
use crate::pattern::{Pattern, StepFactors};
use crate::result::{FrameEnergy, FrameResult, FrameWork};
use crate::search::{self, Knot, Probe};
use signals::{Ctx, Phase, Sig, SigProbe};
use work::step_work;

mod signals;
mod work;
use crate::sink::{FrameSink, FrameState};
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};
use models::DamperKind;
use std::collections::HashMap;

pub use study::PeakReading;

/// Options of [`run`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExactOptions {
    /// The longest grid step, s (`None`: [`default_max_step`]). Results do not depend on it
    /// beyond round-off; it sets how much the searches have to split.
    pub max_step_s: Option<f64>,
    /// Peaks as the continuous maxima (default) or read at the grid instants.
    pub peak: PeakReading,
}

impl Default for ExactOptions {
    fn default() -> Self {
        Self { max_step_s: None, peak: PeakReading::Continuous }
    }
}

/// A quarter of the shortest damped period of the bare and the fully braced building (a tenth of
/// that and of the forcing period under a harmonic load).
pub fn default_max_step(building: &Building, dampers: &StoreyDampers, forcing_rad_s: Option<f64>) -> f64 {
    let mut wmax = building.modes().omega_rad_s.last().copied().unwrap_or(1.0);
    if dampers.kind != DamperKind::Elastic {
        let k: Vec<f64> =
            building.stiffness().iter().zip(&dampers.brace_stiffness_n_per_m).map(|(k, b)| k + b).collect();
        if let Ok(m) = crate::modes::Modes::of(building.mass(), &k) {
            wmax = wmax.max(m.omega_rad_s.last().copied().unwrap_or(wmax));
        }
    }
    let t_min = 2.0 * std::f64::consts::PI / wmax;
    match forcing_rad_s {
        None => t_min / 4.0,
        Some(l) => t_min.min(2.0 * std::f64::consts::PI / l) / 10.0,
    }
}

/// What ends a step early.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Event {
    /// storey i reaches its slip force in direction σ
    Yield(usize, f64),
    /// slipping storey i's drift velocity reaches zero
    SlipEnd(usize),
}

const DEPTH: u32 = 60;

/// How far (relative) a step may be from the cached grid step and still use its factors.
const GRID_SLACK: f64 = 1e-9;

/// A derivative of an event function below this fraction of its bound is taken for zero right
/// after an event: the switch to a new pattern re-projects the state onto that pattern's modes,
/// which costs about cond(V)·ε of each quantity's scale (measured: 1e-10 of the drift-velocity
/// bound on a 30-storey building), and the event just made that derivative exactly zero.
const ZERO: f64 = 1e-7;

/// The run's state.
struct Run<S> {
    n: usize,
    mass: Vec<f64>,
    mtot: f64,
    k_frame: Mat<f64>,
    k_storey: Vec<f64>,
    c: Mat<f64>,
    kb: Vec<f64>,
    fs: Vec<f64>,
    /// storeys that can slip (k_b > 0 and f_s finite)
    active: Vec<bool>,
    lambda: Option<f64>,
    patterns: Vec<Pattern>,
    index: HashMap<Vec<bool>, usize>,
    cur: usize,
    stuck: Vec<bool>,
    dir: Vec<f64>,
    up: Vec<f64>,
    slip_from: Vec<f64>,
    slip: Vec<f64>,
    ph: Phase,
    t: f64,
    input: f64,
    viscous: f64,
    res: FrameResult,
    peak: PeakReading,
    work: FrameWork,
    /// the waiting peak candidates, one per peak signal ([`Slot::index`]: base shear, drifts,
    /// floor accelerations, brace forces, roof displacement)
    deferred: Vec<Deferred>,
    // workspaces
    /// drifts and four derivatives at a piece's ends, and their bounds
    da: Vec<[f64; 5]>,
    db: Vec<[f64; 5]>,
    dbound: Vec<[f64; 6]>,
    zt: Vec<c64>,
    z1: Vec<c64>,
    wz: Vec<Vec<f64>>,
    factors: StepFactors,
    rhs: Mat<f64>,
    x_u: Vec<f64>,
    x_v: Vec<f64>,
    x_a: Vec<f64>,
    x_f: Vec<f64>,
    x_p: Vec<f64>,
    /// the particular solution (u, u̇) at an instant
    pu: Vec<f64>,
    pv: Vec<f64>,
    sink: S,
}

/// Run `building` with `dampers` (elastic or elasto_plastic) from rest under `load` to `t_end_s`,
/// exactly, passing the history to `sink`.
pub fn run<S: FrameSink>(
    building: &Building,
    dampers: &StoreyDampers,
    load: &GroundLoad<'_>,
    t_end_s: f64,
    opts: &ExactOptions,
    sink: &mut S,
) -> Result<FrameResult, FrameError> {
    dampers.validate(building)?;
    load.validate()?;
    check_duration(t_end_s)?;
    let n = building.storeys();
    let (kb, fs) = dampers.piecewise_linear(
        n,
        "exact",
        "not piecewise linear; the exact building integrator runs elastic and elasto_plastic",
    )?;
    let max_step =
        opts.max_step_s.unwrap_or_else(|| default_max_step(building, dampers, load.forcing_frequency()));
    if !(max_step > 0.0 && max_step.is_finite()) {
        return Err(solvers::SolveError::BadSetting {
            name: "max_step_s",
            value: max_step,
            expected: "a grid step > 0 s",
        }
        .into());
    }
    let m2 = 2 * n;
    let active: Vec<bool> = (0..n).map(|i| kb[i] > 0.0 && fs[i].is_finite()).collect();
    let (_, _, first) = load.segment(0);
    let mut r = Run {
        n,
        mass: building.mass().to_vec(),
        mtot: building.total_mass(),
        k_frame: building.stiffness_matrix(),
        k_storey: building.stiffness().to_vec(),
        c: building.damping_matrix(),
        kb,
        fs,
        active,
        lambda: load.forcing_frequency(),
        patterns: Vec::new(),
        index: HashMap::new(),
        cur: 0,
        stuck: vec![true; n],
        dir: vec![0.0; n],
        up: vec![0.0; n],
        slip_from: vec![0.0; n],
        slip: vec![0.0; n],
        ph: Phase {
            t0: 0.0,
            z: vec![c64::new(0.0, 0.0); m2],
            forcing: first,
            s0: vec![0.0; n],
            bs0: vec![0.0; n],
        },
        t: 0.0,
        input: 0.0,
        viscous: 0.0,
        res: FrameResult {
            peak_drift_m: vec![0.0; n],
            peak_drift_time_s: vec![0.0; n],
            peak_floor_accel_mps2: vec![0.0; n],
            peak_floor_accel_time_s: vec![0.0; n],
            peak_damper_force_n: vec![0.0; n],
            accumulated_slip_m: vec![0.0; n],
            ..Default::default()
        },
        peak: opts.peak,
        work: FrameWork::default(),
        deferred: (0..Slot::count(n))
            .map(|_| Deferred {
                waiting: false,
                pattern: 0,
                ph: Phase {
                    t0: 0.0,
                    z: vec![c64::new(0.0, 0.0); m2],
                    forcing: first,
                    s0: vec![0.0; n],
                    bs0: vec![0.0; n],
                },
                sig: Sig::Base,
                c: 0.0,
                a: (0.0, 0.0, 0.0),
                b: (0.0, 0.0, 0.0),
                b4: 0.0,
                upper: 0.0,
            })
            .collect(),
        da: vec![[0.0; 5]; n],
        db: vec![[0.0; 5]; n],
        dbound: vec![[0.0; 6]; n],
        zt: vec![c64::new(0.0, 0.0); m2],
        z1: vec![c64::new(0.0, 0.0); m2],
        wz: vec![vec![0.0; m2]; 8],
        factors: StepFactors::empty(m2),
        rhs: Mat::zeros(n, 1),
        x_u: vec![0.0; n],
        x_v: vec![0.0; n],
        x_a: vec![0.0; n],
        x_f: vec![0.0; n],
        x_p: vec![0.0; n],
        pu: vec![0.0; n],
        pv: vec![0.0; n],
        sink,
    };
    r.cur = r.pattern()?;
    r.start_phase(0.0, first);
    // the state at rest: the ground acceleration at t = 0 is the floors' absolute acceleration
    let a0 = first.value(0.0);
    for i in 0..n {
        r.res.peak_floor_accel_mps2[i] = a0.abs();
    }
    r.res.peak_base_shear_n = (r.mtot * a0).abs();
    r.emit(0.0, false);
    'segments: for seg in 0..load.segment_count() {
        let (s0, s1, forcing) = load.segment(seg);
        if s0 >= t_end_s {
            break;
        }
        if seg > 0 {
            r.change_forcing(s0, forcing);
        }
        let s1 = s1.min(t_end_s);
        // a hair of slack: a record step of exactly max_step is one grid step, whatever its rounding
        let n_sub = ((s1 - s0) / max_step - 1e-9).ceil().max(1.0);
        let h = (s1 - s0) / n_sub;
        let n_sub = n_sub as u64;
        for j in 0..n_sub {
            let tb = if j + 1 == n_sub { s1 } else { s0 + (j + 1) as f64 * h };
            r.grid_step(tb, h)?;
            if r.work.steps > 50_000_000 {
                return Err(solvers::SolveError::TooManySteps {
                    t: r.t,
                    steps: r.work.steps,
                    limit: 50_000_000,
                }
                .into());
            }
        }
        if s1 >= t_end_s {
            break 'segments;
        }
    }
    Ok(r.finish())
}

impl<S: FrameSink> Run<S> {
    /// The pattern of the current stuck set, factorised on first use.
    fn pattern(&mut self) -> Result<usize, FrameError> {
        if let Some(&i) = self.index.get(&self.stuck) {
            return Ok(i);
        }
        let kb_stuck: Vec<f64> = (0..self.n).map(|i| if self.stuck[i] { self.kb[i] } else { 0.0 }).collect();
        let p = Pattern::new(&self.mass, &self.k_frame, &self.c, &kb_stuck, self.lambda)?;
        self.patterns.push(p);
        self.work.pattern_factorisations += 1;
        let i = self.patterns.len() - 1;
        self.index.insert(self.stuck.clone(), i);
        Ok(i)
    }

    /// Start the phase of the current pattern at t from the physical state in (x_u, x_v).
    fn start_phase(&mut self, t: f64, forcing: Accel) {
        let n = self.n;
        // F0 = Bᵀ e, e_i = k_b,i u_p,i (stuck) or −s_i f_s,i (slipping)
        let e = |i: usize| if self.stuck[i] { self.kb[i] * self.up[i] } else { -self.dir[i] * self.fs[i] };
        for j in 0..n {
            self.rhs[(j, 0)] = e(j) - if j + 1 < n { e(j + 1) } else { 0.0 };
        }
        let p = &self.patterns[self.cur];
        p.lu.solve_in_place(&mut self.rhs);
        for j in 0..n {
            self.ph.s0[j] = self.rhs[(j, 0)];
        }
        for j in 0..n {
            self.ph.bs0[j] = self.ph.s0[j] - if j > 0 { self.ph.s0[j - 1] } else { 0.0 };
        }
        self.ph.forcing = forcing;
        self.ph.t0 = t;
        // y = x − x_p, z = V⁻¹ y
        self.particular_state(t);
        let (up, vp) = (&self.pu, &self.pv);
        let m2 = 2 * n;
        let p = &self.patterns[self.cur];
        for k in 0..m2 {
            let mut acc = c64::new(0.0, 0.0);
            for j in 0..n {
                acc += p.vinv[k * m2 + j] * (self.x_u[j] - up[j])
                    + p.vinv[k * m2 + n + j] * (self.x_v[j] - vp[j]);
            }
            self.ph.z[k] = acc;
        }
    }

    /// The particular solution (u, u̇) at t.
    fn particular_state(&mut self, t: f64) {
        let n = self.n;
        let p = &self.patterns[self.cur];
        match self.ph.forcing {
            Accel::Ramp { t0, a0, slope } => {
                let ag = a0 + slope * (t - t0);
                for j in 0..n {
                    self.pu[j] = self.ph.s0[j] - ag * p.g1[j] + slope * p.g2[j];
                    self.pv[j] = -slope * p.g1[j];
                }
            }
            Accel::Sine { amp, lambda } => {
                let e = c64::new(0.0, lambda * t).exp();
                let s = p.sine.as_ref();
                for j in 0..n {
                    let ug = s.map_or(c64::new(0.0, 0.0), |s| s.ug[j]);
                    self.pu[j] = self.ph.s0[j] + (-amp * ug * e).im;
                    self.pv[j] = (-amp * ug * c64::new(0.0, lambda) * e).im;
                }
            }
        }
    }

    /// A new segment of the load at t: the particular solution changes, the motion does not.
    fn change_forcing(&mut self, t: f64, forcing: Accel) {
        self.move_to(t);
        let (old, new) = (self.ph.forcing, forcing);
        match (old, new) {
            (Accel::Ramp { slope: s_old, .. }, Accel::Ramp { a0: a_new, slope: s_new, .. }) => {
                let a_old = old.value(t);
                let p = &self.patterns[self.cur];
                let (da, ds) = (a_new - a_old, s_old - s_new);
                for k in 0..p.m2() {
                    self.ph.z[k] += p.w1[k] * da + p.w2[k] * ds;
                }
                self.ph.forcing = new;
            }
            _ => {
                self.physical(t);
                self.start_phase(t, new);
            }
        }
    }

    /// Move the phase's reference time to t (z ← z(t)).
    fn move_to(&mut self, t: f64) {
        if t == self.ph.t0 {
            return;
        }
        let p = &self.patterns[self.cur];
        let tau = t - self.ph.t0;
        for k in 0..p.m2() {
            self.ph.z[k] *= (p.lam[k] * tau).exp();
        }
        self.ph.t0 = t;
    }

    /// The physical state at t (z taken at t = ph.t0 + …) into x_u, x_v, x_a (absolute), x_f.
    fn physical(&mut self, t: f64) {
        let n = self.n;
        let m2 = 2 * n;
        self.particular_state(t);
        let ctx = Ctx { p: &self.patterns[self.cur], ph: &self.ph, mtot: self.mtot };
        ctx.z_at(t, &mut self.zt);
        let (up, vp) = (&self.pu, &self.pv);
        let p = &self.patterns[self.cur];
        for i in 0..n {
            let (mut u, mut v) = (0.0, 0.0);
            for k in 0..m2 {
                u += (p.vu[i * m2 + k] * self.zt[k]).re;
                v += (p.vv[i * m2 + k] * self.zt[k]).re;
            }
            self.x_u[i] = up[i] + u;
            self.x_v[i] = vp[i] + v;
            self.x_a[i] = ctx.eval(Sig::Accel(i), t, &self.zt)[0];
        }
        for i in 0..n {
            let d = self.x_u[i] - if i > 0 { self.x_u[i - 1] } else { 0.0 };
            self.x_f[i] =
                if !self.stuck[i] { self.dir[i] * self.fs[i] } else { self.kb[i] * (d - self.up[i]) };
            self.x_p[i] = if self.stuck[i] { self.up[i] } else { d - self.dir[i] * self.fs[i] / self.kb[i] };
        }
    }

    /// The input and viscous powers, pᵀu̇ and u̇ᵀCu̇, at t1 (z1 holds z(t1)).
    fn powers_at(&mut self, t1: f64) -> (f64, f64) {
        let n = self.n;
        let m2 = 2 * n;
        let p = &self.patterns[self.cur];
        let (ag, vp_scale) = match self.ph.forcing {
            Accel::Ramp { t0, a0, slope } => (a0 + slope * (t1 - t0), -slope),
            Accel::Sine { amp, lambda } => (amp * (lambda * t1).sin(), 0.0),
        };
        for i in 0..n {
            let mut v = 0.0;
            for k in 0..m2 {
                v += (p.vv[i * m2 + k] * self.z1[k]).re;
            }
            let vp = match self.ph.forcing {
                Accel::Ramp { .. } => vp_scale * p.g1[i],
                Accel::Sine { amp, lambda } => p.sine.as_ref().map_or(0.0, |s| {
                    (-amp * s.ug[i] * c64::new(0.0, lambda) * c64::new(0.0, lambda * t1).exp()).im
                }),
            };
            self.x_v[i] = v + vp;
        }
        let mut pin = 0.0;
        let mut pvis = 0.0;
        for i in 0..n {
            pin -= self.mass[i] * ag * self.x_v[i];
            let cv: f64 = (0..n).map(|j| self.c[(i, j)] * self.x_v[j]).sum();
            pvis += self.x_v[i] * cv;
        }
        (pin, pvis)
    }

    fn emit(&mut self, t: f64, event: bool) {
        self.physical(t);
        let s = FrameState {
            t,
            disp: &self.x_u,
            vel: &self.x_v,
            abs_accel: &self.x_a,
            damper_force: &self.x_f,
            slip: &self.x_p,
        };
        if event {
            self.sink.event(&s);
        } else {
            self.sink.sample(&s);
        }
    }

    /// Advance to the grid point tb (grid step h), through any events on the way.
    fn grid_step(&mut self, tb: f64, h: f64) -> Result<(), FrameError> {
        let mut guard = 0;
        while self.t < tb {
            let te = self.piece(tb, h)?;
            if te < tb {
                guard += 1;
                if guard > 1000 + 20 * self.n {
                    return Err(FrameError::LinearAlgebra {
                        what: format!("more than {guard} events in one step at t = {te} s"),
                    });
                }
            }
        }
        Ok(())
    }

    /// One piece of a step: from self.t to the first event in (t, tb] or tb; returns where it
    /// ended.
    fn piece(&mut self, tb: f64, grid_h: f64) -> Result<f64, FrameError> {
        let n = self.n;
        let m2 = 2 * n;
        let t0 = self.t;
        self.move_to(t0);
        // |λ|^j |z(t0)|
        {
            let p = &self.patterns[self.cur];
            for k in 0..m2 {
                let mut w = self.ph.z[k].norm_sqr().sqrt();
                for j in 0..8 {
                    self.wz[j][k] = w;
                    w *= p.lam_abs[k];
                }
            }
        }
        let h = tb - t0;
        // the grid's instants carry round-off of ulp(t), so grid steps differ from the cached
        // length by up to ~1e-12 relative late in a record: within GRID_SLACK the cached factors
        // are used and corrected by the difference δ (to O((λδ)⁴) for the motion, O(δ²) for the
        // work, both far below round-off)
        let use_grid = (h - grid_h).abs() <= GRID_SLACK * grid_h;
        {
            let lambda = self.lambda.unwrap_or(0.0);
            let p = &mut self.patterns[self.cur];
            if use_grid && !((p.grid.h - grid_h).abs() <= GRID_SLACK * grid_h) {
                p.grid.fill(&p.lam, grid_h, lambda);
            }
        }
        let continuous = self.peak == PeakReading::Continuous;
        let mut probes = 0u64;
        let mut event: Option<(f64, Event)> = None;
        {
            let ctx = Ctx { p: &self.patterns[self.cur], ph: &self.ph, mtot: self.mtot };
            if use_grid {
                let delta = h - ctx.p.grid.h;
                for k in 0..m2 {
                    let x = ctx.p.lam[k] * delta;
                    let corr =
                        if delta == 0.0 { c64::new(1.0, 0.0) } else { 1.0 + x * (1.0 + x * (0.5 + x / 6.0)) };
                    self.z1[k] = ctx.p.grid.e[k] * corr * self.ph.z[k];
                }
            } else {
                ctx.z_at(tb, &mut self.z1);
            }
            // every storey's drift and its derivatives at both ends, and their bounds: the
            // event searches and the peaks share them
            for i in 0..n {
                self.da[i] = ctx.eval_n::<5>(Sig::Drift(i), t0, &self.ph.z);
                self.db[i] = ctx.eval_n::<5>(Sig::Drift(i), tb, &self.z1);
                self.dbound[i] = ctx.drift_bounds(i, &self.wz);
            }
            // events: the earliest over the storeys that can slip
            for i in 0..n {
                if !self.active[i] {
                    continue;
                }
                let (da, db, bd) = (self.da[i], self.db[i], self.dbound[i]);
                let found = if self.stuck[i] {
                    let sig = Sig::Drift(i);
                    let (qa, qb) = ([da[0], da[1], da[2], da[3]], [db[0], db[1], db[2], db[3]]);
                    let bounds = (bd[1], bd[2], bd[4]);
                    let r = self.fs[i] / self.kb[i];
                    let mut best: Option<(f64, Event)> = None;
                    for sigma in [1.0, -1.0] {
                        let theta = sigma * self.up[i] + r;
                        let mut pr = SigProbe { ctx: &ctx, sig, z: &mut self.zt, count: &mut probes };
                        if let Some(te) = first_crossing(&mut pr, sigma, theta, (t0, qa), (tb, qb), bounds)
                            && best.is_none_or(|(tb_, _)| te < tb_)
                        {
                            best = Some((te, Event::Yield(i, sigma)));
                        }
                    }
                    best
                } else {
                    let sig = Sig::DriftVel(i);
                    let (qa, qb) = ([da[1], da[2], da[3], da[4]], [db[1], db[2], db[3], db[4]]);
                    let bounds = (bd[2], bd[3], bd[5]);
                    let mut pr = SigProbe { ctx: &ctx, sig, z: &mut self.zt, count: &mut probes };
                    first_crossing(&mut pr, -self.dir[i], 0.0, (t0, qa), (tb, qb), bounds)
                        .map(|te| (te, Event::SlipEnd(i)))
                };
                if let Some((te, ev)) = found
                    && event.is_none_or(|(t_best, _)| te < t_best)
                {
                    event = Some((te, ev));
                }
            }
        }
        let t1 = event.map_or(tb, |(te, _)| te);
        if t1 < tb {
            let ctx = Ctx { p: &self.patterns[self.cur], ph: &self.ph, mtot: self.mtot };
            ctx.z_at(t1, &mut self.z1);
            for i in 0..n {
                self.db[i] = ctx.eval_n::<5>(Sig::Drift(i), t1, &self.z1);
            }
        }
        // peaks over [t0, t1]
        if continuous || t1 == tb {
            let ctx = Ctx { p: &self.patterns[self.cur], ph: &self.ph, mtot: self.mtot };
            // (signal, offset, scale, which peak) for the base shear, each storey's drift and
            // floor acceleration, each stuck brace's force and the roof displacement
            for slot_index in 0..Slot::count(n) {
                let slot = Slot::of(slot_index, n);
                let (sig, c) = match slot {
                    Slot::Base => (Sig::Base, 0.0),
                    Slot::Drift(i) => (Sig::Drift(i), 0.0),
                    Slot::Accel(i) => (Sig::Accel(i), 0.0),
                    Slot::Roof => (Sig::Roof, 0.0),
                    Slot::Force(i) => {
                        // a stuck brace's force stays inside ±f_s (reaching it is a yield event,
                        // located above): once the peak is f_s there is nothing to look for
                        if !(self.stuck[i] && self.kb[i] > 0.0)
                            || self.res.peak_damper_force_n[i] >= self.fs[i]
                        {
                            continue;
                        }
                        (Sig::Drift(i), self.up[i])
                    }
                };
                let (inc, scale) = self.peak_so_far(slot);
                let (qa, qb, b4) = match sig {
                    Sig::Drift(i) => {
                        let (da, db) = (self.da[i], self.db[i]);
                        ([da[0], da[1]], [db[0], db[1]], self.dbound[i][4])
                    }
                    _ => {
                        let qb = ctx.eval_n::<2>(sig, t1, &self.z1);
                        if !continuous {
                            ([0.0; 2], qb, 0.0)
                        } else {
                            (ctx.eval_n::<2>(sig, t0, &self.ph.z), qb, ctx.bound(sig, 4, &self.wz))
                        }
                    }
                };
                let found = if continuous {
                    let (ka, kb_) = ((t0, qa[0], qa[1]), (t1, qb[0], qb[1]));
                    let (_, hm) = search::hermite_max_abs(ka, kb_, c);
                    let upper = hm + search::value_error(b4, t1 - t0);
                    if upper <= inc {
                        None
                    } else {
                        // the ends are exact values: take them at once
                        let (ea, eb) = ((qa[0] - c).abs(), (qb[0] - c).abs());
                        let ends = if eb >= ea { (t1, eb) } else { (t0, ea) };
                        let mut best = (ends.1 > inc).then_some(ends);
                        let inc = inc.max(ends.1);
                        let d = &mut self.deferred[slot_index];
                        if d.waiting && d.upper <= inc {
                            d.waiting = false;
                        }
                        if upper > inc {
                            if d.waiting {
                                // two candidates: locate the older one now
                                let older = Ctx { p: &self.patterns[d.pattern], ph: &d.ph, mtot: self.mtot };
                                let mut pr =
                                    SigProbe { ctx: &older, sig: d.sig, z: &mut self.zt, count: &mut probes };
                                if let Some(r) = search::max_abs(&mut pr, d.c, d.a, d.b, d.b4, inc, DEPTH) {
                                    best = Some(r);
                                }
                            }
                            let inc2 = best.map_or(inc, |r| r.1.max(inc));
                            if upper > inc2 {
                                d.waiting = true;
                                d.pattern = self.cur;
                                d.ph.t0 = self.ph.t0;
                                d.ph.z.copy_from_slice(&self.ph.z);
                                d.ph.forcing = self.ph.forcing;
                                d.ph.s0.copy_from_slice(&self.ph.s0);
                                d.ph.bs0.copy_from_slice(&self.ph.bs0);
                                (d.sig, d.c, d.a, d.b, d.b4, d.upper) = (sig, c, ka, kb_, b4, upper);
                            } else {
                                d.waiting = false;
                            }
                        }
                        best
                    }
                } else {
                    ((qb[0] - c).abs() > inc).then_some((t1, (qb[0] - c).abs()))
                };
                if let Some((t, v)) = found {
                    slot.set(&mut self.res, &self.fs, t, v * scale);
                }
            }
        }
        // energy over [t0, t1]
        let hh = t1 - t0;
        if hh > 0.0 {
            let lambda = self.lambda.unwrap_or(0.0);
            let on_grid = use_grid && t1 == tb;
            if !on_grid {
                let p = &self.patterns[self.cur];
                self.factors.fill(&p.lam, hh, lambda);
            }
            let p = &self.patterns[self.cur];
            let f = if on_grid { &p.grid } else { &self.factors };
            let (mut wi, mut wv) = step_work(p, &self.ph, f, t0, self.mtot);
            let delta = hh - f.h;
            if delta != 0.0 {
                // the work over the difference, to first order: δ times the powers at t1
                let (pin, pvis) = self.powers_at(t1);
                wi += delta * pin;
                wv += delta * pvis;
            }
            self.input += wi;
            self.viscous += wv;
        }
        // samples for the sink
        while self.sink.next_sample() <= t1 {
            let ts = self.sink.next_sample().max(t0);
            probes += 1;
            self.emit(ts, false);
        }
        self.work.probes += probes;
        self.work.steps += 1;
        // advance
        self.ph.z.copy_from_slice(&self.z1);
        self.ph.t0 = t1;
        self.t = t1;
        if let Some((te, ev)) = event {
            self.switch(te, ev)?;
        }
        Ok(t1)
    }

    /// Change the pattern at an event.
    fn switch(&mut self, te: f64, ev: Event) -> Result<(), FrameError> {
        self.work.events += 1;
        self.physical(te);
        let drift = |u: &[f64], i: usize| u[i] - if i > 0 { u[i - 1] } else { 0.0 };
        match ev {
            Event::Yield(i, sigma) => {
                self.stuck[i] = false;
                self.dir[i] = sigma;
                self.slip_from[i] = drift(&self.x_u, i);
                self.res.peak_damper_force_n[i] = self.fs[i];
            }
            Event::SlipEnd(i) => {
                let ctx = Ctx { p: &self.patterns[self.cur], ph: &self.ph, mtot: self.mtot };
                ctx.z_at(te, &mut self.zt);
                let [_, acc, jerk, _] = ctx.eval(Sig::DriftVel(i), te, &self.zt);
                let (a2, a3) = (self.dir[i] * acc, self.dir[i] * jerk);
                // d̈ decides (the same in both patterns at this instant); where it is round-off of
                // zero (the drift velocity grazes zero), the jerk does
                let noise = ZERO * ctx.bound_at(Sig::DriftVel(i), 1, &self.zt);
                let pushes = if a2.abs() > noise { a2 > 0.0 } else { a3 > 0.0 };
                if pushes {
                    // the motion keeps pushing: the slip goes on
                    return Ok(());
                }
                let d = drift(&self.x_u, i);
                self.slip[i] += (d - self.slip_from[i]).abs();
                self.stuck[i] = true;
                self.up[i] = d - self.dir[i] * self.fs[i] / self.kb[i];
            }
        }
        self.cur = self.pattern()?;
        let forcing = self.ph.forcing;
        self.start_phase(te, forcing);
        self.emit(te, true);
        Ok(())
    }

    /// The peak of `slot` so far in the units its signal is searched in, and the scale from
    /// those to the peak's (a brace's force is searched as its drift from u_p, scaled by k_b).
    fn peak_so_far(&self, slot: Slot) -> (f64, f64) {
        match slot {
            Slot::Base => (self.res.peak_base_shear_n, 1.0),
            Slot::Drift(i) => (self.res.peak_drift_m[i], 1.0),
            Slot::Accel(i) => (self.res.peak_floor_accel_mps2[i], 1.0),
            Slot::Force(i) => (self.res.peak_damper_force_n[i] / self.kb[i], self.kb[i]),
            Slot::Roof => (self.res.peak_roof_disp_m, 1.0),
        }
    }

    /// Locate the candidates still waiting (they may beat the peaks found).
    fn resolve_deferred(&mut self) {
        let n = self.n;
        let mut probes = 0;
        for j in 0..self.deferred.len() {
            let d = &self.deferred[j];
            if !d.waiting {
                continue;
            }
            let slot = Slot::of(j, n);
            let (inc, scale) = self.peak_so_far(slot);
            if d.upper <= inc {
                continue;
            }
            let ctx = Ctx { p: &self.patterns[d.pattern], ph: &d.ph, mtot: self.mtot };
            let mut pr = SigProbe { ctx: &ctx, sig: d.sig, z: &mut self.zt, count: &mut probes };
            if let Some((t, v)) = search::max_abs(&mut pr, d.c, d.a, d.b, d.b4, inc, DEPTH) {
                slot.set(&mut self.res, &self.fs, t, v * scale);
            }
        }
        for d in &mut self.deferred {
            d.waiting = false;
        }
        self.work.probes += probes;
    }

    fn finish(mut self) -> FrameResult {
        self.resolve_deferred();
        let t = self.t;
        self.physical(t);
        let n = self.n;
        let drift = |u: &[f64], i: usize| u[i] - if i > 0 { u[i - 1] } else { 0.0 };
        for i in 0..n {
            if !self.stuck[i] {
                self.slip[i] += (drift(&self.x_u, i) - self.slip_from[i]).abs();
            }
        }
        let kinetic: f64 = (0..n).map(|i| 0.5 * self.mass[i] * self.x_v[i] * self.x_v[i]).sum();
        let mut strain = 0.0;
        for i in 0..n {
            let d = drift(&self.x_u, i);
            strain += 0.5 * self.k_storey[i] * d * d;
            if self.kb[i] > 0.0 {
                strain += 0.5 * self.x_f[i] * self.x_f[i] / self.kb[i];
            }
        }
        let damper: f64 = (0..n).map(|i| if self.active[i] { self.fs[i] * self.slip[i] } else { 0.0 }).sum();
        self.res.accumulated_slip_m = self.slip.clone();
        self.res.energy = FrameEnergy { input: self.input, kinetic, strain, viscous: self.viscous, damper };
        self.res.work = self.work;
        self.res.final_disp_m = self.x_u.clone();
        self.res.final_vel_m_s = self.x_v.clone();
        self.res
    }
}

/// A step whose maximum of one peak signal may beat the peak so far but has not been located:
/// it is located only if it still can at the end of the run, or when a later candidate of the
/// same signal arrives while it still can (so at most one waits per signal). While a response
/// grows, each step's end value beats the last step's bound, and the candidates are dropped
/// without the splits that locating them costs.
struct Deferred {
    waiting: bool,
    pattern: usize,
    ph: Phase,
    sig: Sig,
    c: f64,
    a: Knot,
    b: Knot,
    b4: f64,
    upper: f64,
}

/// Which peak a signal feeds.
#[derive(Clone, Copy, Debug)]
enum Slot {
    Base,
    Drift(usize),
    Accel(usize),
    Force(usize),
    Roof,
}

impl Slot {
    /// The number of peak signals of an N-storey building.
    fn count(n: usize) -> usize {
        3 * n + 2
    }

    /// The slot of index j: 0 the base shear, then the N drifts, the N floor accelerations, the
    /// N brace forces, and the roof displacement last.
    fn of(j: usize, n: usize) -> Slot {
        match j {
            0 => Slot::Base,
            j if j <= n => Slot::Drift(j - 1),
            j if j <= 2 * n => Slot::Accel(j - n - 1),
            j if j <= 3 * n => Slot::Force(j - 2 * n - 1),
            _ => Slot::Roof,
        }
    }

    /// A new peak `v` (in the peak's units) at t; a brace's force is capped at f_s (`fs`).
    fn set(self, r: &mut FrameResult, fs: &[f64], t: f64, v: f64) {
        match self {
            Slot::Base => (r.peak_base_shear_n, r.peak_base_shear_time_s) = (v, t),
            Slot::Drift(i) => (r.peak_drift_m[i], r.peak_drift_time_s[i]) = (v, t),
            Slot::Accel(i) => (r.peak_floor_accel_mps2[i], r.peak_floor_accel_time_s[i]) = (v, t),
            Slot::Force(i) => r.peak_damper_force_n[i] = v.min(fs[i]),
            Slot::Roof => (r.peak_roof_disp_m, r.peak_roof_disp_time_s) = (v, t),
        }
    }
}

/// The first t in (a, b] where σ q − θ reaches 0. When it starts on zero (just after an event,
/// or grazing) it must be seen to leave it first: with e = σ q − θ ≈ e' τ + e'' τ²/2 + e''' τ³/6 +
/// R, |R| ≤ B4 τ⁴/24, the sign of the first non-zero derivative says whether the event is here
/// at once, and otherwise gives an interval it cannot come back in, after which the search
/// starts. `bounds` are (B1, B2, B4) on |q'|, |q''|, |q⁗|: a derivative below [`ZERO`] of its
/// bound is round-off of a zero (the event that just happened made it zero).
fn first_crossing<P: Probe>(
    p: &mut P,
    sigma: f64,
    theta: f64,
    (ta, qa): (f64, [f64; 4]),
    (tb, qb): (f64, [f64; 4]),
    (b1, b2, b4): (f64, f64, f64),
) -> Option<f64> {
    let ea = sigma * qa[0] - theta;
    let scale = theta.abs().max(qa[0].abs()).max(qb[0].abs()).max(1e-300);
    let mut a: Knot = (ta, qa[0], qa[1]);
    if ea >= -1e-9 * scale {
        let w = tb - ta;
        let (mut e1, mut e2, e3) = (sigma * qa[1], sigma * qa[2], sigma * qa[3]);
        if e1.abs() <= ZERO * b1 + 1e-300 {
            e1 = 0.0;
        }
        if e2.abs() <= ZERO * b2 + 1e-300 {
            e2 = 0.0;
        }
        let leaves = if e1 != 0.0 {
            e1 > 0.0
        } else if e2 != 0.0 {
            e2 > 0.0
        } else {
            !(e3 < 0.0)
        };
        if leaves {
            return Some(ta);
        }
        // Q(τ) = e' + e''τ/2 + e'''τ²/6 + B4τ³/24 ≥ e/τ: Q(0) ≤ 0 and Q has one minimum on
        // τ > 0, so Q < 0 on (0, τ] if Q(τ) < 0
        let mut tau = w;
        let mut ok = false;
        for _ in 0..60 {
            if e1 + 0.5 * e2 * tau + e3 * tau * tau / 6.0 + b4 * tau * tau * tau / 24.0 < 0.0 {
                ok = true;
                break;
            }
            tau *= 0.5;
        }
        if !ok {
            return Some(ta);
        }
        if ta + tau >= tb {
            return None;
        }
        let [q, dq, _] = p.at(ta + tau);
        a = (ta + tau, q, dq);
        if sigma * q - theta >= 0.0 {
            // cannot happen if the bound holds; treat as an immediate event
            return Some(ta);
        }
    }
    search::first_up(p, sigma, theta, a, (tb, qb[0], qb[1]), b4, DEPTH)
}
