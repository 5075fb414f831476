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
//! accelerations, base shear, damper forces, roof displacement) is examined by the certified
//! searches of `search.rs`, so an event or a maximum between the grid points is found wherever it
//! is, and located to round-off. A storey whose drift velocity reaches zero sticks if the motion
//! does not keep pushing it (s_i d̈_i ≤ 0, the same in both patterns at that instant); one that
//! reaches its slip force slips in the force's direction.
//!
//! Energy: the input and viscous work of every piece are integrated in closed form along the
//! modal motion (each is a sum of τʲ e^{wτ} terms, whose integrals are differences of potentials
//! at the piece's ends); the sliders dissipate Σ f_s,i × slip_i; the
//! kinetic and strain energies are read at the end. The residual of the account therefore checks
//! the motion, and is round-off.
//!
//! Files: this one holds the entry points, the options and the run's state, from its start to
//! its results; `piece.rs` steps it (the grid, each step's pieces, a piece from the closed form
//! at its ends to the counters, the patterns built on first use); `state.rs` moves between the modal and the physical
//! state (a phase's start, a change of forcing, what a sink gets, u's derivatives at a piece's
//! ends); `events.rs` locates the yield
//! and slip-end events and switches the pattern; `peaks.rs` searches the peak signals and keeps
//! their waiting candidates; `signals.rs` evaluates a phase's closed form and bounds its
//! derivatives; `work.rs` integrates a piece's work; `cache.rs` keeps the patterns across runs
//! ([`run_cached`]). The cut is the SDOF driver's
//! (`solvers/src/exact/`): a new event kind touches `events.rs`, a new peak signal `peaks.rs` and
//! `signals.rs`, and `piece.rs` only sequences a piece.

use crate::building::Building;
use crate::dampers::StoreyDampers;
use crate::error::{FrameError, check_duration};
use crate::load::{Accel, GroundLoad};
use crate::pattern::Pattern;
use crate::qep::BareStart;
use crate::result::{FrameEnergy, FrameResult, FrameWork};
use crate::sink::FrameSink;
use faer::{Mat, c64};
use models::DamperKind;
use peaks::{Deferred, Slot};
use signals::Phase;
use std::collections::HashMap;

mod cache;
mod events;
mod peaks;
mod piece;
mod signals;
mod state;
mod work;

pub use crate::pattern_modes::PatternEigensolver;
pub use cache::PatternCache;
pub use study::PeakReading;

/// Options of [`run`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExactOptions {
    /// The longest grid step, s (`None`: [`default_max_step`]). Results do not depend on it
    /// beyond round-off; it sets how much the searches have to split.
    pub max_step_s: Option<f64>,
    /// Peaks as the continuous maxima (default) or read at the grid instants.
    pub peak: PeakReading,
    /// How each stick/slip pattern's modes are found. Results agree to round-off.
    pub eigensolver: PatternEigensolver,
}

impl Default for ExactOptions {
    fn default() -> Self {
        Self { max_step_s: None, peak: PeakReading::Continuous, eigensolver: PatternEigensolver::Structured }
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

const DEPTH: u32 = 60;

/// A derivative of an event function below this fraction of its bound is taken for zero right
/// after an event: the switch to a new pattern re-projects the state onto that pattern's modes,
/// which costs about cond(V)·ε of each quantity's scale (measured: 1e-10 of the drift-velocity
/// bound on a 30-storey building), and the event just made that derivative exactly zero.
const ZERO: f64 = 1e-7;

/// Which end of a piece [`Run::derivatives_at`] fills.
#[derive(Clone, Copy, Debug)]
enum Which {
    Start,
    End,
}

/// Storey i's drift and four derivatives from the floors' (y[i][j] = u_i⁽ʲ⁾).
#[inline]
fn drift_of(y: &[[f64; 5]], i: usize) -> [f64; 5] {
    if i == 0 { y[0] } else { std::array::from_fn(|j| y[i][j] - y[i - 1][j]) }
}

/// The run's state.
struct Run<S> {
    n: usize,
    mass: Vec<f64>,
    /// 1/m_i (the equation of motion's derivatives at the piece ends)
    mass_inv: Vec<f64>,
    mtot: f64,
    k_frame: Mat<f64>,
    k_storey: Vec<f64>,
    c: Mat<f64>,
    kb: Vec<f64>,
    fs: Vec<f64>,
    /// storeys that can slip (k_b > 0 and f_s finite)
    active: Vec<bool>,
    /// f_s/k_b: how far a stuck storey's drift may move from its slider's position
    yield_drift: Vec<f64>,
    /// 1/k_b (a brace's peak force searched as its drift)
    kb_inv: Vec<f64>,
    lambda: Option<f64>,
    /// where a new pattern's roots start (the bare frame's modes, braced)
    bare_start: BareStart,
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
    eigensolver: PatternEigensolver,
    work: FrameWork,
    /// the waiting peak candidates, one per peak signal ([`Slot::of`]: base shear, drifts,
    /// floor accelerations, brace forces, roof displacement)
    deferred: Vec<Deferred>,
    /// the peak signals a piece could not rule out ([`Run::search_peaks`])
    live: Vec<usize>,
    // workspaces
    /// drifts and four derivatives at a piece's start, and three at its end (the end's fourth is
    /// never a knot: [`Run::derivatives_at`])
    da: Vec<[f64; 5]>,
    db: Vec<[f64; 5]>,
    /// every storey's bound on its drift's fourth derivative over the piece
    /// ([`Ctx::drift_fourth_bounds`]; the other orders per storey where a search needs them)
    dbound4: Vec<f64>,
    zt: Vec<c64>,
    z1: Vec<c64>,
    /// u and four derivatives per floor at the piece's start, three at its end, and a_g with
    /// three ([`Run::derivatives_at`])
    ya: Vec<[f64; 5]>,
    yb: Vec<[f64; 5]>,
    ag_a: [f64; 4],
    ag_b: [f64; 4],
    /// whether `yb` holds the next piece's start (u and three derivatives): a piece ended on the
    /// grid under a ramp, and nothing but a ramp's change has happened since
    /// ([`Run::carry_knots`])
    carried: bool,
    /// C 1 / M per floor: how u⁽³⁾ jumps when a ramp's level does
    c_row_sum_per_mass: Vec<f64>,
    /// C's diagonal and off-diagonal (tridiagonal: a₀M + a₁K)
    c_diag: Vec<f64>,
    c_off: Vec<f64>,
    /// the bound tables' |z| per mode group at the piece's start (its first
    /// [`Pattern::bound_width`])
    zabs: Vec<f64>,
    /// the free motion's part of the fourth derivatives' bounds of the drifts, the floor
    /// accelerations, the base shear and the roof at the piece's start
    /// ([`Pattern::fourth_bounds`])
    free4: Vec<f64>,
    /// the free motion's u and u̇ per floor ([`Pattern::free_motion`])
    free_u: Vec<f64>,
    free_v: Vec<f64>,
    /// the free motion's viscous work not yet booked is Q(z) now less this: Q(z) where the
    /// booking began plus the ramps' jumps of Q since (`None`: nothing open;
    /// [`Pattern::viscous_potential`], [`Run::close_free_viscous`])
    q_base: Option<f64>,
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
    run_cached(building, dampers, load, t_end_s, opts, sink, &mut PatternCache::new())
}

/// [`run`], taking the stick/slip patterns from `cache` and leaving the new ones there: runs of
/// one building and brace set that differ only in their slip forces (a slip-load search) share
/// them. The results are those of [`run`]; `work.pattern_factorisations` counts the new ones.
pub fn run_cached<S: FrameSink>(
    building: &Building,
    dampers: &StoreyDampers,
    load: &GroundLoad<'_>,
    t_end_s: f64,
    opts: &ExactOptions,
    sink: &mut S,
    cache: &mut PatternCache,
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
    let max_step = grid_limit(building, dampers, load, opts)?;
    let (_, _, first) = load.segment(0);
    cache.prepare(building, &kb, load.forcing_frequency(), opts.eigensolver);
    let mut r = Run::new(building, kb, fs, load.forcing_frequency(), first, opts, sink);
    // the cache's patterns go into the run and come back whatever the outcome
    r.patterns = std::mem::take(&mut cache.patterns);
    r.index = std::mem::take(&mut cache.index);
    let outcome = r.start_and_step(load, t_end_s, max_step);
    let result = outcome.map(|()| r.finish());
    cache.patterns = std::mem::take(&mut r.patterns);
    cache.index = std::mem::take(&mut r.index);
    result
}

/// The grid's longest step: the option's, else [`default_max_step`].
fn grid_limit(
    building: &Building,
    dampers: &StoreyDampers,
    load: &GroundLoad<'_>,
    opts: &ExactOptions,
) -> Result<f64, FrameError> {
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
    Ok(max_step)
}

impl<S: FrameSink> Run<S> {
    /// A run from rest of `building` with braces `kb` and slip forces `fs` (∞: never slips), the
    /// load starting with `first` (`lambda`: a harmonic's frequency), as `opts` say.
    fn new(
        building: &Building,
        kb: Vec<f64>,
        fs: Vec<f64>,
        lambda: Option<f64>,
        first: Accel,
        opts: &ExactOptions,
        sink: S,
    ) -> Self {
        let n = building.storeys();
        let m2 = 2 * n;
        let active: Vec<bool> = (0..n).map(|i| kb[i] > 0.0 && fs[i].is_finite()).collect();
        let c = building.damping_matrix();
        let yield_drift = (0..n).map(|i| fs[i] / kb[i]).collect();
        let kb_inv = kb.iter().map(|k| 1.0 / k).collect();
        let c_row_sum_per_mass =
            (0..n).map(|i| (0..n).map(|j| c[(i, j)]).sum::<f64>() / building.mass()[i]).collect();
        Run {
            n,
            mass: building.mass().to_vec(),
            mass_inv: building.mass().iter().map(|m| 1.0 / m).collect(),
            mtot: building.total_mass(),
            k_frame: building.stiffness_matrix(),
            k_storey: building.stiffness().to_vec(),
            c_diag: (0..n).map(|i| c[(i, i)]).collect(),
            c_off: (0..n.saturating_sub(1)).map(|i| c[(i, i + 1)]).collect(),
            bare_start: BareStart::new(building.modes(), &c),
            c,
            kb,
            fs,
            yield_drift,
            kb_inv,
            active,
            lambda,
            patterns: Vec::new(),
            index: HashMap::new(),
            cur: 0,
            stuck: vec![true; n],
            dir: vec![0.0; n],
            up: vec![0.0; n],
            slip_from: vec![0.0; n],
            slip: vec![0.0; n],
            ph: Phase::at_rest(n, first),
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
            eigensolver: opts.eigensolver,
            work: FrameWork::default(),
            deferred: (0..Slot::count(n)).map(|_| Deferred::idle()).collect(),
            live: Vec::with_capacity(Slot::count(n)),
            da: vec![[0.0; 5]; n],
            db: vec![[0.0; 5]; n],
            dbound4: vec![0.0; n],
            zt: vec![c64::new(0.0, 0.0); m2],
            z1: vec![c64::new(0.0, 0.0); m2],
            ya: vec![[0.0; 5]; n],
            yb: vec![[0.0; 5]; n],
            ag_a: [0.0; 4],
            ag_b: [0.0; 4],
            carried: false,
            c_row_sum_per_mass,
            zabs: vec![0.0; m2],
            free4: vec![0.0; 2 * n + 2],
            free_u: vec![0.0; n],
            free_v: vec![0.0; n],
            q_base: None,
            x_u: vec![0.0; n],
            x_v: vec![0.0; n],
            x_a: vec![0.0; n],
            x_f: vec![0.0; n],
            x_p: vec![0.0; n],
            pu: vec![0.0; n],
            pv: vec![0.0; n],
            sink,
        }
    }

    /// The run's results: the open work booked, the waiting peaks resolved, the slips and the
    /// energy account closed at the end.
    fn finish(&mut self) -> FrameResult {
        self.close_free_viscous();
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
        std::mem::take(&mut self.res)
    }
}
