//! Piecewise-exact, event-driven integration of the rate-independent models: `elastic`
//! (Nigam–Jennings), `elasto_plastic` and `coulomb`.
//!
//! Each phase of these models is a linear oscillator with a constant extra force:
//!
//! | model | phase | stiffness | extra force F0 | ends when |
//! |---|---|---|---|---|
//! | elastic | — | k | 0 | — |
//! | elasto_plastic | elastic | k + k_b | k_b u_p | \|k_b (u − u_p)\| reaches f_s (yield) |
//! | elasto_plastic | slip in direction d | k | −d f_s | u̇ = 0 (slip end) |
//! | coulomb | stick | — (u̇ ≡ 0) | — | \|f − k u\| reaches f_s (breakaway) |
//! | coulomb | slip in direction d | k | −d f_s | u̇ = 0 (stick or reversal) |
//!
//! and the loads are piecewise linear (records) or sinusoidal, so the motion in a phase is
//! known in closed form ([`crate::phase`]). The integrator steps on a grid (sub-steps of the
//! record's samples, at most `max_step` long) only to look for events and to report; each
//! event is located by root finding on the closed form, to round-off, and the new phase starts
//! there. There is no step-size error: refining the grid changes results only at round-off.
//! That needs every event inside a step to be seen, not only those the end values show: a
//! rough record can turn the velocity through zero and back within one step (a slip end, or a
//! pair of extrema one of which yields), so a step whose velocity may dip is cut at the dip
//! (`Driver::velocity_dip`, exact for records), and an extremum inside a step is examined
//! before its end value; `tests/verification.rs` holds results on four grids equal
//! (docs/performance.md has what missing these cost).
//!
//! Interior extrema of u (velocity zeros inside a step) are located too, so the peak is the
//! continuous one, not the largest sample.
//!
//! Energy: every term is exact to round-off. The damper's dissipation is f_s × accumulated
//! slip; the input and viscous work of each step are integrated in closed form along the
//! phase's motion ([`Oscillator::work`]), independently of the stored energies, so the
//! residual of the account checks the motion.
//!
//! A history sink gets the motion at the instants it asks for from the closed form, and the
//! state before and after every event; every slip phase entered is reported to the sink
//! ([`Sink::slip_started`]).
//!
//! The driver (its state, the step and the run) is here; locating events and switching phase
//! is in [`events`]; the root finders are in `roots.rs`, the closed forms in `phase.rs`. The
//! driver stays one file (about 590 lines): its state (phase, trajectory, caches, sums) is what
//! every method reads and advances, and the step reads as one state machine against the table
//! above.

pub use crate::phase::Forcing;
use crate::phase::{Oscillator, Trajectory, Trig, WorkCoeffs};
use crate::sink::Sink;
use crate::{SolveError, Work};
use models::{EnergyAccount, Frame, GroundMotion, Harmonic, Load, Observation};

mod events;

/// A load the exact integrators can follow: a sequence of segments, each with one
/// [`Forcing`] law, covering [0, ∞).
pub trait ExactLoad: Load {
    /// Number of segments.
    fn segment_count(&self) -> usize;
    /// Segment `i`: start, end (may be ∞) and the forcing on it.
    fn segment(&self, i: usize) -> (f64, f64, Forcing);
}

impl ExactLoad for Harmonic {
    fn segment_count(&self) -> usize {
        1
    }
    fn segment(&self, _i: usize) -> (f64, f64, Forcing) {
        (0.0, f64::INFINITY, Forcing::Sine { amp: self.amplitude_n, lambda: self.freq_rad_s })
    }
}

impl ExactLoad for GroundMotion<'_> {
    fn segment_count(&self) -> usize {
        self.samples().len()
    }
    fn segment(&self, i: usize) -> (f64, f64, Forcing) {
        let dt = self.dt();
        let n = self.samples().len();
        if i + 1 < n {
            let (p0, p1) = (self.force_at_sample(i), self.force_at_sample(i + 1));
            let t0 = i as f64 * dt;
            (t0, (i + 1) as f64 * dt, Forcing::Ramp { t0, p0, slope: (p1 - p0) / dt })
        } else {
            let t0 = (n - 1) as f64 * dt;
            (t0, f64::INFINITY, Forcing::Ramp { t0, p0: 0.0, slope: 0.0 })
        }
    }
}

/// End state, energy and cost of an exact run.
#[derive(Clone, Copy, Debug)]
pub struct ExactRun {
    /// Final time, s.
    pub t: f64,
    /// Final displacement, m.
    pub disp: f64,
    /// Final velocity, m/s.
    pub vel: f64,
    /// Final slip displacement, m.
    pub slip: f64,
    /// Energy account at the end.
    pub energy: EnergyAccount,
    /// Work. `rhs_evals` counts the closed-form evaluations made: the motion (u, u̇) of a phase at
    /// an instant (each grid step's end, each root-finder iterate, each located event and each
    /// sample a sink asks for) and, in a Coulomb stick, the force balance |f − k u| − f_s.
    pub work: Work,
}

/// The default grid step: under a record, a quarter of the shortest period in play (the
/// stiffened frame's; the event search is exact on any step below half the damped period, see
/// `Driver::velocity_dip`, and measured: grids of a fiftieth to four tenths of the period give
/// the same spectra to 5e-13); under a harmonic load, a tenth of the shorter of that and the
/// forcing period (there the acceleration is not a pure damped sinusoid, and the dip search
/// relies on its Hermite error bound alone).
pub fn default_max_step(frame: &Frame, gamma2: f64, forcing_rad_s: Option<f64>) -> f64 {
    let stiff = frame.period() / (1.0 + gamma2.max(0.0)).sqrt();
    match forcing_rad_s {
        None => stiff / 4.0,
        Some(l) => stiff.min(2.0 * std::f64::consts::PI / l) / 10.0,
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    Elastic,
    Stick,
    Slip(f64),
}

/// The running energy integrals.
#[derive(Clone, Copy, Debug, Default)]
struct Integrals {
    input: f64,
    viscous: f64,
    damper: f64,
}

/// Shared state of the rate-independent drivers.
struct Driver<'o> {
    stiff: &'o Oscillator,
    soft: &'o Oscillator,
    kb: f64,
    f_s: f64,
    t: f64,
    u: f64,
    v: f64,
    up: f64,
    phase: Phase,
    sums: Integrals,
    work: Work,
    /// Φ(τ) of the stiff and soft oscillators for the last τ asked (almost always the grid step)
    cache: [(f64, [[f64; 2]; 2]); 2],
    /// the work integrals' factors of the stiff and soft oscillators for the grid step
    work_cache: [WorkCoeffs; 2],
    /// the grid step of the current segment
    grid_h: f64,
    /// where the last event-free step ended, on which motion, with the particular solution and
    /// the forcing there: the next step starts from them (a sine forcing costs trig calls)
    step_end: Option<StepEnd>,
}

/// The end of an event-free step of the exact integrators (see `Driver::step_end`).
#[derive(Clone, Copy, Debug)]
struct StepEnd {
    t: f64,
    /// 0: the elastic phase's oscillator, 1: the other
    slot: usize,
    f0: f64,
    forcing: Forcing,
    particular: (f64, f64),
    p: f64,
}

/// How far (relative) a step may be from the grid step and still use its work factors (see
/// `Driver::step_work`).
const GRID_SLACK: f64 = 1e-9;

impl Driver<'_> {
    /// Φ(τ) of the current phase's oscillator, from the cache when τ is the cached step to
    /// within 1e-13 relative (a time shift of that size is below the results' round-off).
    #[inline]
    /// With Φ, the transcendentals of τ when they were computed (the step's work factors may
    /// need them).
    fn free(&mut self, tau: f64) -> ([[f64; 2]; 2], Option<Trig>) {
        let slot = usize::from(self.phase != Phase::Elastic);
        let (h, phi) = self.cache[slot];
        if (tau - h).abs() <= 1e-13 * h {
            return (phi, None);
        }
        let trig = self.osc().trig(tau);
        let phi = self.osc().free_from(&trig);
        self.cache[slot] = (tau, phi);
        (phi, Some(trig))
    }

    fn osc(&self) -> &Oscillator {
        match self.phase {
            Phase::Elastic => self.stiff,
            _ => self.soft,
        }
    }

    /// The input and viscous work of the step [self.t, self.t + h] along `tr` (`p1`, `v1`: the
    /// load and the velocity at its end). The factors are cached per oscillator for the grid
    /// step and used for any step within `GRID_SLACK` of the cached length, adding the work over
    /// the difference δ to first order (p1 u̇1 δ and c u̇1² δ; the second-order term,
    /// ~δ²|d(p u̇)/dt|, is ~1e-24 of the step's work): the grid's instants carry round-off of the
    /// order of ulp(t), so its step lengths (each segment's (s1 − s0)/n and each sub-step's
    /// tb − t) vary by up to ~1e-12 relative late in a record, and an exact-match cache missed
    /// 60 % of the grid steps. Steps cut at events and dips compute their own factors, and do not
    /// evict the grid step's.
    #[inline]
    fn step_work(
        &mut self,
        tr: &Trajectory<'_>,
        h: f64,
        (p0, p1): (f64, f64),
        v1: f64,
        trig: Option<Trig>,
    ) -> (f64, f64) {
        let slot = usize::from(self.phase != Phase::Elastic);
        let lambda = match tr.forcing {
            Forcing::Sine { lambda, .. } => lambda,
            Forcing::Ramp { .. } => 0.0,
        };
        let cached = self.work_cache[slot];
        let wc = if (h - cached.h).abs() <= GRID_SLACK * cached.h && cached.lambda == lambda {
            cached
        } else {
            let trig = trig.filter(|t| t.tau == h).unwrap_or_else(|| tr.osc.trig(h));
            let wc = tr.osc.work_coeffs(&trig, lambda);
            if (h - self.grid_h).abs() <= GRID_SLACK * self.grid_h {
                self.work_cache[slot] = wc;
            }
            wc
        };
        let (input, viscous) = tr.osc.work(tr, p0, &wc);
        let delta = h - wc.h;
        (input + delta * p1 * v1, viscous + delta * tr.osc.c * v1 * v1)
    }

    fn offset(&self) -> f64 {
        match self.phase {
            Phase::Elastic => self.kb * self.up,
            Phase::Slip(d) => -d * self.f_s,
            Phase::Stick => 0.0,
        }
    }

    fn damper_force(&self, p: f64) -> f64 {
        match self.phase {
            Phase::Elastic => self.kb * (self.u - self.up),
            Phase::Slip(d) => d * self.f_s,
            Phase::Stick => p - self.soft.k * self.u,
        }
    }

    fn observe(&self, p: f64) -> Observation {
        Observation {
            t: self.t,
            disp: self.u,
            vel: self.v,
            damper_force: self.damper_force(p),
            slip: self.up,
            slip_vel: if matches!(self.phase, Phase::Slip(_)) { self.v } else { 0.0 },
            dissipated: self.sums.damper,
        }
    }

    /// Record the state at a step's end (forcing `p`), and its energy account for a sink that
    /// keeps one.
    #[inline]
    fn record<S: Sink>(&self, p: f64, sink: &mut S) {
        sink.record(&self.observe(p));
        if sink.wants_energy() {
            sink.energy(self.t, &self.energy(p));
        }
    }

    /// Pass the sink the motion at each instant it asks for up to `t1`, along `tr` (no event
    /// before `t1`; the state is still at the step's start).
    #[inline]
    fn samples<S: Sink>(&mut self, tr: &Trajectory<'_>, t1: f64, sink: &mut S) {
        let mut evals = 0;
        while sink.next_sample() <= t1 {
            let ts = sink.next_sample().max(self.t);
            let (u, v) = if self.phase == Phase::Stick { (self.u, 0.0) } else { tr.at(ts) };
            evals += u64::from(self.phase != Phase::Stick);
            let p = tr.forcing.value(ts);
            let (fd, up, vp, dissipated) = match self.phase {
                Phase::Elastic => (self.kb * (u - self.up), self.up, 0.0, self.sums.damper),
                Phase::Stick => (p - self.soft.k * u, self.up, 0.0, self.sums.damper),
                Phase::Slip(d) => {
                    let up = if self.kb > 0.0 { u - d * self.f_s / self.kb } else { u };
                    (d * self.f_s, up, v, self.sums.damper + self.f_s * (u - self.u).abs())
                }
            };
            sink.sample(&Observation {
                t: ts,
                disp: u,
                vel: v,
                damper_force: fd,
                slip: up,
                slip_vel: vp,
                dissipated,
            });
        }
        self.work.rhs_evals += evals;
    }

    fn energy(&self, p: f64) -> EnergyAccount {
        let fd = self.damper_force(p);
        let spring = if self.kb > 0.0 && self.phase != Phase::Stick { 0.5 * fd * fd / self.kb } else { 0.0 };
        EnergyAccount {
            input: self.sums.input,
            kinetic: 0.5 * self.soft.m * self.v * self.v,
            strain: 0.5 * self.soft.k * self.u * self.u + spring,
            viscous: self.sums.viscous,
            damper: self.sums.damper,
        }
    }

    /// Offer the state (u, u̇, u_p) to [`Sink::adjust`] in the elastic phase (the only linear
    /// one: a jump elsewhere would have to re-decide the phase). A new state outside the
    /// elastic range is refused (the sink has then restarted its bookkeeping for nothing: it
    /// only proposes jumps well inside the range); an accepted one books its change of stored
    /// energy as input.
    fn offer_jump<S: Sink>(&mut self, sink: &mut S) {
        if self.phase != Phase::Elastic {
            return;
        }
        let old = [self.u, self.v, self.up];
        let mut y = old;
        if !sink.adjust(self.t, &mut y) {
            return;
        }
        if !y.iter().all(|x| x.is_finite()) || (self.kb * (y[0] - y[2])).abs() >= self.f_s {
            return;
        }
        let stored = |u: f64, v: f64, up: f64| {
            0.5 * self.soft.m * v * v + 0.5 * self.soft.k * u * u + 0.5 * self.kb * (u - up) * (u - up)
        };
        self.sums.input += stored(y[0], y[1], y[2]) - stored(old[0], old[1], old[2]);
        (self.u, self.v, self.up) = (y[0], y[1], y[2]);
    }

    /// Move along the current phase's trajectory to `t1` (no event inside), accounting energy
    /// and passing the sink the samples it asks for. `p0`, `p1`: the forcing at the start and at
    /// `t1`; `trig`: the transcendentals of some τ if known (used when τ = t1 − t).
    #[inline]
    fn advance<S: Sink>(
        &mut self,
        tr: &Trajectory<'_>,
        (t1, u1, v1): (f64, f64, f64),
        (p0, p1): (f64, f64),
        trig: Option<Trig>,
        sink: &mut S,
    ) {
        self.samples(tr, t1, sink);
        let h = t1 - self.t;
        if h > 0.0 && self.phase != Phase::Stick {
            let (input, viscous) = self.step_work(tr, h, (p0, p1), v1, trig);
            self.sums.input += input;
            self.sums.viscous += viscous;
            if let Phase::Slip(_) = self.phase {
                self.sums.damper += self.f_s * (u1 - self.u).abs();
            }
        }
        self.t = t1;
        self.u = u1;
        self.v = v1;
        if let Phase::Slip(d) = self.phase {
            self.up = if self.kb > 0.0 { u1 - d * self.f_s / self.kb } else { u1 };
        }
    }

    /// Integrate the step [self.t, tb] of `forcing`, handling every event inside it.
    fn step<S: Sink>(&mut self, forcing: Forcing, tb: f64, sink: &mut S) -> Result<(), SolveError> {
        let mut events_here = 0;
        while self.t < tb {
            if events_here > 32 {
                return Err(SolveError::Diverged { t: self.t, what: "events (chattering between phases)" });
            }
            if self.phase == Phase::Stick {
                if !self.stick_step(forcing, tb, sink) {
                    break;
                }
                events_here += 1;
                continue;
            }
            let osc = *self.osc();
            let (f0, slot) = (self.offset(), usize::from(self.phase != Phase::Elastic));
            // the step before ended here on the same motion: its end values are this start's
            let carried = self
                .step_end
                .filter(|c| c.t == self.t && c.slot == slot && c.f0 == f0 && c.forcing == forcing);
            let tr = match carried {
                Some(c) => Trajectory::start_from(&osc, forcing, f0, self.t, (self.u, self.v), c.particular),
                None => Trajectory::start(&osc, forcing, f0, self.t, self.u, self.v),
            };
            let p0 = carried.map_or_else(|| forcing.value(self.t), |c| c.p);
            let tau = tb - self.t;
            let (phi, mut trig) = self.free(tau);
            let ((mut u1, mut v1), mut particular) = tr.at_with_particular(tb, &phi);
            self.work.rhs_evals += 1;
            // a velocity that dips through zero and back inside the step hides a slip end or a
            // pair of extrema from the end values: end this step at the dip, so that each part
            // has at most one sign change of u̇
            let mut tb_here = tb;
            if u1.is_finite()
                && v1.is_finite()
                && let Some(tm) = self.velocity_dip(&tr, tb, (p0, forcing.value(tb)), (u1, v1))
            {
                tb_here = tm;
                let tt = self.osc().trig(tm - self.t);
                trig = Some(tt);
                ((u1, v1), particular) = tr.at_with_particular(tm, &self.osc().free_from(&tt));
                self.work.rhs_evals += 1;
            }
            let tb = tb_here;
            if !(u1.is_finite() && v1.is_finite()) {
                return Err(SolveError::Diverged { t: tb, what: "state" });
            }
            let event = match self.phase {
                Phase::Elastic => self.find_yield(&tr, tb, u1, v1, sink),
                Phase::Slip(d) => self.find_slip_end(&tr, tb, d, v1),
                Phase::Stick => None,
            };
            match event {
                None => {
                    let p1 = forcing.value(tb);
                    self.advance(&tr, (tb, u1, v1), (p0, p1), trig, sink);
                    self.work.steps += 1;
                    self.step_end = Some(StepEnd { t: tb, slot, f0, forcing, particular, p: p1 });
                    self.record(p1, sink);
                }
                Some(te) => {
                    let tt = osc.trig(te - self.t);
                    let (ue, ve) = tr.at_with(te, &osc.free_from(&tt));
                    self.work.rhs_evals += 1;
                    let pe = forcing.value(te);
                    self.advance(&tr, (te, ue, ve), (p0, pe), Some(tt), sink);
                    sink.before_event(&self.observe(pe));
                    if self.switch(forcing) {
                        sink.slip_started(te);
                    }
                    self.work.events += 1;
                    events_here += 1;
                    self.step_end = None;
                    sink.event(&self.observe(pe));
                }
            }
        }
        Ok(())
    }
}

fn run<L: ExactLoad, S: Sink>(
    frame: &Frame,
    kb: f64,
    f_s: f64,
    coulomb: bool,
    load: &L,
    t_end: f64,
    max_step: f64,
    sink: &mut S,
) -> Result<ExactRun, SolveError> {
    if !(max_step > 0.0 && max_step.is_finite()) {
        return Err(SolveError::BadSetting {
            name: "max_step_s",
            value: max_step,
            expected: "a grid step > 0 s",
        });
    }
    let (m, c, k) = (frame.mass(), frame.damping(), frame.stiffness());
    let stiff = Oscillator::new(m, c, k + kb);
    let soft = Oscillator::new(m, c, k);
    let (_, _, first) = load.segment(0);
    let p0 = first.value(0.0);
    let phase = if coulomb {
        if p0.abs() <= f_s { Phase::Stick } else { Phase::Slip(p0.signum()) }
    } else {
        Phase::Elastic
    };
    for osc in [&stiff, &soft] {
        for i in [0, load.segment_count() - 1] {
            if !osc.can_follow(&load.segment(i).2) {
                return Err(SolveError::Unsupported {
                    integrator: "exact",
                    model: "undamped frame at exact resonance",
                    why: "the forcing frequency equals a phase's natural frequency with xi = 0; use xi > 0",
                });
            }
        }
    }
    let mut dr = Driver {
        stiff: &stiff,
        soft: &soft,
        kb,
        f_s,
        t: 0.0,
        u: 0.0,
        v: 0.0,
        up: 0.0,
        phase,
        sums: Integrals::default(),
        work: Work::default(),
        cache: [(f64::NAN, [[0.0; 2]; 2]); 2],
        work_cache: [WorkCoeffs::NONE; 2],
        grid_h: f64::NAN,
        step_end: None,
    };
    sink.slips_reported();
    dr.record(p0, sink);
    if let Phase::Slip(_) = phase {
        sink.slip_started(0.0);
    }
    'segments: for i in 0..load.segment_count() {
        let (s0, s1, forcing) = load.segment(i);
        if s0 >= t_end {
            break;
        }
        let s1 = s1.min(t_end);
        let n_sub = ((s1 - s0) / max_step).ceil().max(1.0);
        let h = (s1 - s0) / n_sub;
        let n_sub = n_sub as u64;
        dr.grid_h = h;
        for j in 0..n_sub {
            let tb = if j + 1 == n_sub { s1 } else { s0 + (j + 1) as f64 * h };
            dr.step(forcing, tb, sink)?;
            dr.offer_jump(sink);
            if sink.done() {
                break 'segments;
            }
            if dr.work.steps >= 50_000_000 {
                return Err(SolveError::TooManySteps { t: dr.t, steps: dr.work.steps, limit: 50_000_000 });
            }
        }
        if s1 >= t_end {
            break 'segments;
        }
    }
    let p_end = load.force(dr.t);
    Ok(ExactRun { t: dr.t, disp: dr.u, vel: dr.v, slip: dr.up, energy: dr.energy(p_end), work: dr.work })
}

/// The bare frame, exactly (Nigam–Jennings for records; closed form for a sine).
pub fn elastic<L: ExactLoad, S: Sink>(
    frame: &Frame,
    load: &L,
    t_end: f64,
    max_step: f64,
    sink: &mut S,
) -> Result<ExactRun, SolveError> {
    run(frame, 0.0, f64::INFINITY, false, load, t_end, max_step, sink)
}

/// The elasto-plastic damper (staging stiffness `kb` N/m, slip force `f_s` N), exactly.
pub fn elasto_plastic<L: ExactLoad, S: Sink>(
    frame: &Frame,
    kb: f64,
    f_s: f64,
    load: &L,
    t_end: f64,
    max_step: f64,
    sink: &mut S,
) -> Result<ExactRun, SolveError> {
    if !(kb > 0.0 && f_s > 0.0) {
        return Err(SolveError::BadSetting {
            name: "brace stiffness and slip force",
            value: kb.min(f_s),
            expected: "k_b > 0 and f_s > 0",
        });
    }
    run(frame, kb, f_s, false, load, t_end, max_step, sink)
}

/// Exact Coulomb friction with slip force `f_s` N: stick while |f − k u| ≤ f_s at u̇ = 0.
pub fn coulomb<L: ExactLoad, S: Sink>(
    frame: &Frame,
    f_s: f64,
    load: &L,
    t_end: f64,
    max_step: f64,
    sink: &mut S,
) -> Result<ExactRun, SolveError> {
    if !(f_s > 0.0) {
        return Err(SolveError::BadSetting { name: "slip_force_n", value: f_s, expected: "f_s > 0" });
    }
    run(frame, 0.0, f_s, true, load, t_end, max_step, sink)
}
