//! Rosenbrock methods: three tableaus (ROS3, RODAS3, RODAS4) and one driver, which advances one
//! run or several at once ([`rosenbrock_lanes`]).
//!
//! Two decisions shape this file. Each tableau is a type ([`RosenbrockMethod::TAB`]), not a
//! `&Tableau` argument, so the driver is compiled with the coefficients known (the stage loops
//! unroll and zero coefficients drop out). And a step's stages are a dependency chain (each needs
//! the previous stage's solution), so one run leaves most of a core idle: the lanes driver
//! interleaves independent runs stage by stage, each run doing exactly the operations it does
//! alone. The stage function is `#[inline(always)]` and shared with the switching driver.

use super::control::{AdaptiveConfig, Controller, initial_step};
use super::energy::EnergySum;
use super::{OdeRun, finish_step, observe, offer_jump, report_energy};
use crate::linalg::Inverse;
use crate::sink::Sink;
use crate::{SolveError, Work};
use models::Load;
use models::ode::OdeModel;

/// A Rosenbrock method in the form (Hairer & Wanner, *Solving ODEs II*, §IV.7)
/// `(I/(hγ) − J) K_i = F(t + α_i h, y + Σ a_ij K_j) + Σ (c_ij/h) K_j + γ_i h ∂F/∂t`,
/// `y1 = y + Σ m_j K_j`, error estimate `Σ e_j K_j`.
#[derive(Debug)]
pub struct Tableau<const S: usize> {
    pub(super) gamma: f64,
    alpha: [f64; S],
    gamma_i: [f64; S],
    a: [[f64; S]; S],
    c: [[f64; S]; S],
    m: [f64; S],
    e: [f64; S],
    /// stage i needs a new F evaluation (false: reuse stage i − 1's)
    new_f: [bool; S],
    /// order of the error estimate's leading term (step-size exponent 1/q)
    pub(super) error_order: f64,
}

impl<const S: usize> Tableau<S> {
    /// γ of the iteration matrix I/(hγ) − J.
    pub const fn gamma(&self) -> f64 {
        self.gamma
    }
    /// α_i: stage i's time is t + α_i h.
    pub const fn alpha(&self) -> &[f64; S] {
        &self.alpha
    }
    /// γ_i: stage i's ∂F/∂t weight.
    pub const fn gamma_i(&self) -> &[f64; S] {
        &self.gamma_i
    }
    /// a_ij: stage i's state weights.
    pub const fn a(&self) -> &[[f64; S]; S] {
        &self.a
    }
    /// c_ij: stage i's weights of earlier stages' K_j / h.
    pub const fn c(&self) -> &[[f64; S]; S] {
        &self.c
    }
    /// m_j: the solution's weights.
    pub const fn m(&self) -> &[f64; S] {
        &self.m
    }
    /// e_j: the error estimate's weights.
    pub const fn e(&self) -> &[f64; S] {
        &self.e
    }
}

// RODAS3: 4 stages, 3 function evaluations, order 3 with an embedded 2nd-order estimate,
// stiffly accurate and L-stable (Sandu et al. 1997; coefficients as in KPP/FATODE).
const RODAS3: Tableau<4> = Tableau {
    gamma: 0.5,
    alpha: [0.0, 0.0, 1.0, 1.0],
    gamma_i: [0.5, 1.5, 0.0, 0.0],
    a: [[0.0; 4], [0.0, 0.0, 0.0, 0.0], [2.0, 0.0, 0.0, 0.0], [2.0, 0.0, 1.0, 0.0]],
    c: [[0.0; 4], [4.0, 0.0, 0.0, 0.0], [1.0, -1.0, 0.0, 0.0], [1.0, -1.0, -8.0 / 3.0, 0.0]],
    m: [2.0, 0.0, 1.0, 1.0],
    e: [0.0, 0.0, 0.0, 1.0],
    new_f: [true, false, true, true],
    error_order: 3.0,
};

// ROS3: 3 stages, 2 function evaluations (stage 3 reuses stage 2's), order 3 with an embedded
// 2nd-order estimate, L-stable but not stiffly accurate (Sandu, Verwer, Blom, Spee, Carmichael
// & Potra 1997, "Benchmarking stiff ODE solvers for atmospheric chemistry problems II:
// Rosenbrock solvers"; coefficients as in KPP). `tests/verification.rs` checks its order.
const ROS3: Tableau<3> = Tableau {
    gamma: 0.435_866_521_508_459,
    alpha: [0.0, 0.435_866_521_508_459, 0.435_866_521_508_459],
    gamma_i: [0.435_866_521_508_459, 0.242_919_964_548_168_04, 2.185_138_002_766_405_8],
    a: [[0.0; 3], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
    c: [[0.0; 3], [-1.015_617_108_387_770_2, 0.0, 0.0], [4.075_995_645_253_77, 9.207_679_429_833_079, 0.0]],
    m: [1.0, 6.169_794_704_382_824_5, -0.427_722_565_432_185_73],
    e: [0.5, -2.907_955_871_680_547, 0.223_540_698_978_115_7],
    new_f: [true, true, false],
    error_order: 3.0,
};

// RODAS4: 6 stages, order 4 with an embedded 3rd-order estimate, stiffly accurate, L-stable
// (Hairer & Wanner, Solving ODEs II, §VI.4; coefficients of their code RODAS).
pub(super) const RODAS4: Tableau<6> = Tableau {
    gamma: 0.25,
    alpha: [0.0, 0.386, 0.210, 0.630, 1.0, 1.0],
    gamma_i: [0.25, -0.1043, 0.1035, -0.3620000000000023e-01, 0.0, 0.0],
    a: [
        [0.0; 6],
        [0.1544e+01, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.9466785280815826, 0.2557011698983284, 0.0, 0.0, 0.0, 0.0],
        [0.3314825187068521e+01, 0.2896124015972201e+01, 0.9986419139977817, 0.0, 0.0, 0.0],
        [
            0.1221224509226641e+01,
            0.6019134481288629e+01,
            0.1253708332932087e+02,
            -0.6878860361058950,
            0.0,
            0.0,
        ],
        [
            0.1221224509226641e+01,
            0.6019134481288629e+01,
            0.1253708332932087e+02,
            -0.6878860361058950,
            1.0,
            0.0,
        ],
    ],
    c: [
        [0.0; 6],
        [-0.56688e+01, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-0.2430093356833875e+01, -0.2063599157091915, 0.0, 0.0, 0.0, 0.0],
        [-0.1073529058151375, -0.9594562251023355e+01, -0.2047028614809616e+02, 0.0, 0.0, 0.0],
        [
            0.7496443313967647e+01,
            -0.1024680431464352e+02,
            -0.3399990352819905e+02,
            0.1170890893206160e+02,
            0.0,
            0.0,
        ],
        [
            0.8083246795921522e+01,
            -0.7981132988064893e+01,
            -0.3152159432874371e+02,
            0.1631930543123136e+02,
            -0.6058818238834054e+01,
            0.0,
        ],
    ],
    m: [
        0.1221224509226641e+01,
        0.6019134481288629e+01,
        0.1253708332932087e+02,
        -0.6878860361058950,
        1.0,
        1.0,
    ],
    e: [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    new_f: [true; 6],
    error_order: 4.0,
};

/// A Rosenbrock tableau as a type: each method's driver is then compiled with its
/// coefficients known, so the stage loops unroll and zero coefficients drop out (a `&Tableau`
/// argument kept them as loads and branches). Implemented by [`Rodas4`], [`Rodas3`] and
/// [`Ros3`] (a [`Tableau`] cannot be built outside this crate).
pub trait RosenbrockMethod<const ST: usize>: Copy {
    /// The coefficients.
    const TAB: Tableau<ST>;
}

/// RODAS4: order 4 with an embedded 3rd-order estimate, six force evaluations a step, stiffly
/// accurate, L-stable (Hairer & Wanner).
#[derive(Clone, Copy, Debug)]
pub struct Rodas4;
impl RosenbrockMethod<6> for Rodas4 {
    const TAB: Tableau<6> = RODAS4;
}

/// RODAS3: order 3, three force evaluations a step, stiffly accurate, L-stable (Sandu et al.):
/// cheaper per step than RODAS4, which pays off where the load's kinks, not accuracy, set the
/// steps (records).
#[derive(Clone, Copy, Debug)]
pub struct Rodas3;
impl RosenbrockMethod<4> for Rodas3 {
    const TAB: Tableau<4> = RODAS3;
}

/// ROS3: order 3, two force evaluations and three solves with one inverse a step, L-stable
/// (Sandu et al.): the cheapest step of the three, for loads whose kinks set the steps.
#[derive(Clone, Copy, Debug)]
pub struct Ros3;
impl RosenbrockMethod<3> for Ros3 {
    const TAB: Tableau<3> = ROS3;
}

/// Stage `st` of a Rosenbrock attempt of step `hh` from `(t, y)` to `t1`, given the stages
/// before it in `k` and the inverse `inv` of the iteration matrix `I/(hγ) − J`: evaluates F
/// where the tableau asks (into `fs`, which holds F(y) before the first) and solves for `k[st]`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn rosenbrock_stage<
    const N: usize,
    const ST: usize,
    R: RosenbrockMethod<ST>,
    M: OdeModel<N>,
    L: Load,
>(
    st: usize,
    (model, load): (&M, &L),
    (t, y, t1, hh): (f64, &[f64; N], f64, f64),
    inv: &Inverse<N>,
    dfdt: &[f64; N],
    fs: &mut [f64; N],
    k: &mut [[f64; N]; ST],
    work: &mut Work,
) {
    let tab = &R::TAB;
    if st > 0 && tab.new_f[st] {
        let mut ys = *y;
        for (j, kj) in k.iter().enumerate().take(st) {
            let a = tab.a[st][j];
            if a != 0.0 {
                for i in 0..N {
                    ys[i] += a * kj[i];
                }
            }
        }
        let ts = if tab.alpha[st] == 1.0 { t1 } else { t + tab.alpha[st] * hh };
        work.rhs_evals += 1;
        *fs = model.rhs(&ys, load.force(ts));
    }
    let inv_h = 1.0 / hh;
    let mut b = *fs;
    for (j, kj) in k.iter().enumerate().take(st) {
        let c = tab.c[st][j] * inv_h;
        if c != 0.0 {
            for i in 0..N {
                b[i] += c * kj[i];
            }
        }
    }
    let gh = tab.gamma_i[st] * hh;
    if gh != 0.0 {
        for i in 0..N {
            b[i] += gh * dfdt[i];
        }
    }
    k[st] = inv.apply(&b);
}

/// The end state and error estimate of a Rosenbrock attempt from `y` with stages `k`.
#[inline(always)]
pub(super) fn rosenbrock_combine<const N: usize, const ST: usize, R: RosenbrockMethod<ST>>(
    y: &[f64; N],
    k: &[[f64; N]; ST],
) -> ([f64; N], [f64; N]) {
    let tab = &R::TAB;
    let mut y1 = *y;
    let mut err = [0.0; N];
    for (s, ks) in k.iter().enumerate() {
        for i in 0..N {
            y1[i] += tab.m[s] * ks[i];
            err[i] += tab.e[s] * ks[i];
        }
    }
    (y1, err)
}

/// `J` and `∂F/∂t = ∂F/∂f · f'(t)` at the start of a Rosenbrock step.
#[inline(always)]
pub(super) fn linearise<const N: usize, M: OdeModel<N>, L: Load>(
    model: &M,
    load: &L,
    t: f64,
    y: &[f64; N],
    p0: f64,
) -> ([[f64; N]; N], [f64; N]) {
    let jac = model.jacobian(y, p0);
    let sens = model.force_sensitivity(y);
    let rate = load.rate(t);
    let mut dfdt = [0.0; N];
    for i in 0..N {
        dfdt[i] = sens[i] * rate;
    }
    (jac, dfdt)
}

/// Invert `I/(hγ) − J`.
#[inline(always)]
pub(super) fn iteration_matrix<const N: usize>(
    jac: &[[f64; N]; N],
    hh: f64,
    gamma: f64,
) -> Option<Inverse<N>> {
    let mut g = [[0.0; N]; N];
    let d = 1.0 / (hh * gamma);
    for i in 0..N {
        for j in 0..N {
            g[i][j] = -jac[i][j];
        }
        g[i][i] += d;
    }
    Inverse::of(g)
}

/// Adaptive Rosenbrock `method` ([`Rodas4`], [`Rodas3`] or [`Ros3`]) over `[0, t_end]` from
/// rest, with the model's analytic Jacobian and the load's analytic time derivative. Steps end
/// on the load's kinks.
pub fn rosenbrock<
    const N: usize,
    const ST: usize,
    R: RosenbrockMethod<ST>,
    M: OdeModel<N>,
    L: Load,
    S: Sink,
>(
    method: R,
    model: &M,
    load: &L,
    t_end: f64,
    cfg: AdaptiveConfig,
    sink: &mut S,
) -> Result<OdeRun<N>, SolveError> {
    let [run] = rosenbrock_lanes::<N, ST, 1, R, M, L, S>(method, [model], [load], [t_end], cfg, [sink]);
    run
}

/// One lane of [`rosenbrock_lanes`]: an independent run's state between attempts.
struct Lane<const N: usize> {
    t: f64,
    y: [f64; N],
    p0: f64,
    fy0: [f64; N],
    h: f64,
    ctl: Controller<N>,
    work: Work,
    e: EnergySum,
    /// `J` and `∂F/∂t` at (t, y), kept over rejected attempts
    lin: Option<([[f64; N]; N], [f64; N])>,
    result: Option<Result<OdeRun<N>, SolveError>>,
}

/// What one lane attempts this round.
struct LaneAttempt<const N: usize> {
    hh: f64,
    t1: f64,
    inv: Inverse<N>,
}

impl<const N: usize> Lane<N> {
    /// A run at rest at t = 0, recorded in its sink.
    #[inline(always)]
    fn start<M: OdeModel<N>, L: Load, S: Sink>(
        model: &M,
        load: &L,
        t_end: f64,
        cfg: AdaptiveConfig,
        error_order: f64,
        sink: &mut S,
    ) -> Self {
        let y = model.at_rest();
        let e = EnergySum::default();
        sink.record(&observe(model, 0.0, &y, &e));
        report_energy(model, sink, 0.0, &y, &e);
        let p0 = load.force(0.0);
        let fy0 = model.rhs(&y, p0);
        Lane {
            t: 0.0,
            y,
            p0,
            fy0,
            h: initial_step(t_end, cfg.h_max),
            ctl: Controller::new(model, cfg, error_order),
            work: Work { rhs_evals: 1, ..Work::default() },
            e,
            lin: None,
            result: None,
        }
    }

    /// Decide this round's attempt: none if the run has its result (finished now, or failed:
    /// too many steps, step underflow) or its iteration matrix is singular (the step is halved
    /// and counted as rejected); otherwise the step and the iteration matrix's inverse.
    #[inline(always)]
    fn plan<M: OdeModel<N>, L: Load, S: Sink>(
        &mut self,
        model: &M,
        load: &L,
        t_end: f64,
        cfg: &AdaptiveConfig,
        gamma: f64,
        sink: &S,
    ) -> Option<LaneAttempt<N>> {
        if self.result.is_some() {
            return None;
        }
        if self.t >= t_end || sink.done() {
            let y = self.y;
            self.result =
                Some(Ok(OdeRun { t: self.t, state: y, energy: self.e.account(model, &y), work: self.work }));
            return None;
        }
        if self.work.steps + self.work.rejected >= cfg.max_steps {
            let w = self.work;
            self.result =
                Some(Err(SolveError::TooManySteps { t: self.t, steps: w.steps, limit: cfg.max_steps }));
            return None;
        }
        let (jac, _) = *self.lin.get_or_insert_with(|| {
            self.work.jacobian_evals += 1;
            linearise(model, load, self.t, &self.y, self.p0)
        });
        let stop = load.next_breakpoint(self.t).min(t_end);
        let (hh, lands) = self.ctl.clip(self.t, self.h, stop);
        if hh <= 1e-14 * self.t.abs().max(1.0) {
            self.result = Some(Err(SolveError::StepUnderflow { t: self.t, h: hh }));
            return None;
        }
        self.work.lu_decompositions += 1;
        match iteration_matrix(&jac, hh, gamma) {
            Some(inv) => Some(LaneAttempt { hh, t1: if lands { stop } else { self.t + hh }, inv }),
            None => {
                self.work.rejected += 1;
                self.h *= 0.5;
                None
            }
        }
    }

    /// Accept or reject the attempt whose stages are `k`: on acceptance, book the step (energy,
    /// extremum, samples, record), move to its end and offer the state to the sink.
    #[inline(always)]
    fn conclude<const ST: usize, R: RosenbrockMethod<ST>, M: OdeModel<N>, L: Load, S: Sink>(
        &mut self,
        model: &M,
        load: &L,
        a: &LaneAttempt<N>,
        k: &[[f64; N]; ST],
        sink: &mut S,
    ) {
        let (y1, err) = rosenbrock_combine::<N, ST, R>(&self.y, k);
        let en =
            if y1.iter().all(|x| x.is_finite()) { self.ctl.norm(&self.y, &y1, &err) } else { f64::INFINITY };
        self.h = self.ctl.propose(a.hh, en);
        if en > 1.0 {
            self.work.rejected += 1;
            return;
        }
        let (t, t1) = (self.t, a.t1);
        let p1 = load.force(t1);
        let (fy1, pw1, ob1) = model.at_step_end(t1, &y1, p1);
        self.work.rhs_evals += 1;
        finish_step(
            model,
            load,
            (t, &self.y, &self.fy0, self.p0),
            (t1, &y1, &fy1),
            (pw1, ob1),
            None,
            &mut self.e,
            sink,
        );
        self.ctl.accept(&y1);
        self.work.steps += 1;
        (self.t, self.y, self.p0, self.fy0) = (t1, y1, p1, fy1);
        offer_jump(model, sink, self.t, &mut self.y, self.p0, &mut self.fy0, &mut self.e, &mut self.work);
        self.lin = None;
    }
}

/// `LN` independent runs of the same Rosenbrock `method` (each with its own model, load, sink,
/// steps and rejections), advanced together one attempt a round and, inside an attempt, one
/// stage at a time across the lanes. Every run is exactly what [`rosenbrock`] computes for it
/// (the same operations in the same order); interleaving only lets the processor overlap the
/// lanes' dependency chains.
pub fn rosenbrock_lanes<
    const N: usize,
    const ST: usize,
    const LN: usize,
    R: RosenbrockMethod<ST>,
    M: OdeModel<N>,
    L: Load,
    S: Sink,
>(
    _method: R,
    models: [&M; LN],
    loads: [&L; LN],
    t_end: [f64; LN],
    cfg: AdaptiveConfig,
    sinks: [&mut S; LN],
) -> [Result<OdeRun<N>, SolveError>; LN] {
    let tab = &R::TAB;
    let mut sinks = sinks;
    if let Err(e) = cfg.validate() {
        return std::array::from_fn(|_| Err(e.clone()));
    }
    let mut lanes: [Lane<N>; LN] = std::array::from_fn(|l| {
        Lane::start(models[l], loads[l], t_end[l], cfg, tab.error_order, &mut *sinks[l])
    });
    loop {
        // a loop, not `array::from_fn`, whose closure is not inlined
        let mut plan: [Option<LaneAttempt<N>>; LN] = std::array::from_fn(|_| None);
        for l in 0..LN {
            plan[l] = lanes[l].plan(models[l], loads[l], t_end[l], &cfg, tab.gamma, &*sinks[l]);
        }
        if lanes.iter().all(|lane| lane.result.is_some()) {
            break;
        }
        // the attempts, stage by stage across the lanes
        let mut k = [[[0.0; N]; ST]; LN];
        let mut fs: [[f64; N]; LN] = std::array::from_fn(|l| lanes[l].fy0);
        let dfdt: [[f64; N]; LN] = std::array::from_fn(|l| lanes[l].lin.as_ref().map_or([0.0; N], |x| x.1));
        for st in 0..ST {
            for l in 0..LN {
                let (Some(a), lane) = (&plan[l], &mut lanes[l]) else { continue };
                rosenbrock_stage::<N, ST, R, M, L>(
                    st,
                    (models[l], loads[l]),
                    (lane.t, &lane.y, a.t1, a.hh),
                    &a.inv,
                    &dfdt[l],
                    &mut fs[l],
                    &mut k[l],
                    &mut lane.work,
                );
            }
        }
        for l in 0..LN {
            if let Some(a) = &plan[l] {
                lanes[l].conclude::<ST, R, M, L, S>(models[l], loads[l], a, &k[l], &mut *sinks[l]);
            }
        }
    }
    lanes.map(|lane| {
        lane.result.unwrap_or(Err(SolveError::Diverged { t: lane.t, what: "lane never finished" }))
    })
}
