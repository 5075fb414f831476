//! Where a run's results go. Kernels push observations into a [`Sink`] instead of building
//! histories: sweeps use [`PeakSink`] (O(1) memory per case), plotted runs [`HistorySink`],
//! which asks for the motion at regular instants ([`Sink::next_sample`]) so that a history is
//! the motion, not the integrator's step points.

use models::{EnergyAccount, Observation};

/// Receives a run as it happens.
pub trait Sink {
    /// The state at t = 0, at every accepted step end, and at every located event.
    fn record(&mut self, obs: &Observation);
    /// The state just after a located event (a yield, slip end, stick or breakaway of the
    /// exact integrators). Default: [`Sink::record`].
    fn event(&mut self, obs: &Observation) {
        self.record(obs);
    }
    /// The state just before a located event, at the same instant as the [`Sink::event`] that
    /// follows (where the damper force jumps, the two differ). Default: ignored.
    fn before_event(&mut self, _obs: &Observation) {}
    /// The next instant at which the sink wants the motion (∞: none). After each accepted
    /// step the integrators pass every instant up to the step's end to [`Sink::sample`], in
    /// order, evaluated from the closed form (exact) or their interpolant (the others); the
    /// sink must then move this on. Default: none, so sinks that keep no history pay nothing.
    #[inline]
    fn next_sample(&self) -> f64 {
        f64::INFINITY
    }
    /// The motion at the instant [`Sink::next_sample`] asked for. Default: ignored.
    fn sample(&mut self, _obs: &Observation) {}
    /// The integrator reports every slip through [`Sink::slip_started`] (the exact
    /// integrators and Newmark, which know their phases); called once at the start of such a
    /// run. Default: ignored.
    fn slips_reported(&mut self) {}
    /// A slip began at `t`: a slip phase started from stick or from an elastic phase, or
    /// reversed direction. Default: ignored.
    fn slip_started(&mut self, _t: f64) {}
    /// An extremum of the displacement strictly between two records, located by the
    /// integrator (velocity zero inside a step). Default: ignored.
    fn extremum(&mut self, _t: f64, _disp: f64) {}
    /// Would an interior extremum of about `approx_disp` change what this sink keeps? An
    /// integrator that locates extrema by root finding may skip one the sink does not need
    /// (and that no event depends on). Default: every one is needed.
    fn needs_extremum(&self, _approx_disp: f64) -> bool {
        true
    }
    /// Stop the run early (checked after every record; e.g. a steady state was reached).
    fn done(&self) -> bool {
        false
    }
    /// Offered the full state `y` after every accepted step of the ODE integrators, and after
    /// every grid step of the exact ones while the damper is elastic, as (u, u̇, u_p) (after
    /// [`Sink::record`]); return true after changing it to continue the run from the new state
    /// (the integrator re-evaluates what it needs and books the change of stored energy as
    /// input, so the energy account still closes; the exact integrators refuse a state outside
    /// the elastic range). The steady-state search uses it to jump to the fixed point of the
    /// cycle map. Default: never.
    fn adjust(&mut self, _t: f64, _y: &mut [f64]) -> bool {
        false
    }
    /// Does the sink keep the energy account over time? Only then do the integrators build it
    /// at t = 0 and at every accepted step end and pass it to [`Sink::energy`]. Default: no, so
    /// sinks that keep no energy history pay nothing.
    #[inline]
    fn wants_energy(&self) -> bool {
        false
    }
    /// The energy account at `t` (t = 0 and every accepted step end; only if
    /// [`Sink::wants_energy`]). Default: ignored.
    fn energy(&mut self, _t: f64, _account: &EnergyAccount) {}
}

/// Discards everything.
#[derive(Clone, Copy, Debug, Default)]
pub struct NullSink;

impl Sink for NullSink {
    fn record(&mut self, _obs: &Observation) {}
}

/// Peak displacement (continuous, where the integrator locates interior extrema), its time,
/// the largest damper force, the accumulated slip Σ|Δu_p|, and the number of slip episodes.
#[derive(Clone, Copy, Debug)]
pub struct PeakSink {
    /// max |u|, m.
    pub peak_disp: f64,
    /// Time of max |u|, s.
    pub peak_time: f64,
    /// max |f_d|, N.
    pub max_damper_force: f64,
    /// Σ |Δu_p| over records, m.
    pub accumulated_slip: f64,
    /// The number of slips. Where the integrator reports them ([`Sink::slips_reported`]: the
    /// exact integrators and Newmark) every slip phase it enters counts, from stick or an
    /// elastic phase or by a reversal (exact, and independent of the grid). Otherwise (the
    /// regularised sliders, whose force only approaches f_s) it is inferred from the force at
    /// the integrator's accepted step ends (never from a history's output instants): a slip
    /// begins where |f_d| reaches (1 − `slip_tolerance`) f_s after having been below
    /// 0.9 f_s (0 when no slip force is given).
    pub slip_count: u64,
    reported: bool,
    slip_force: f64,
    slip_tolerance: f64,
    armed: bool,
    last_slip: Option<f64>,
}

impl PeakSink {
    /// A fresh sink. `slip_force` (N) enables slip counting; `slip_tolerance` is the relative
    /// distance to f_s that counts as slipping (use ~1e-9 for exact elasto-plastic runs, a few
    /// per cent for the regularised slider, whose force only approaches f_s).
    pub fn new(slip_force: f64, slip_tolerance: f64) -> Self {
        Self {
            peak_disp: 0.0,
            peak_time: 0.0,
            max_damper_force: 0.0,
            accumulated_slip: 0.0,
            slip_count: 0,
            reported: false,
            slip_force,
            slip_tolerance,
            armed: true,
            last_slip: None,
        }
    }

    fn disp(&mut self, t: f64, u: f64) {
        if u.abs() > self.peak_disp {
            self.peak_disp = u.abs();
            self.peak_time = t;
        }
    }
}

impl Default for PeakSink {
    fn default() -> Self {
        Self::new(0.0, 0.0)
    }
}

impl Sink for PeakSink {
    #[inline]
    fn record(&mut self, o: &Observation) {
        self.disp(o.t, o.disp);
        let f = o.damper_force.abs();
        self.max_damper_force = self.max_damper_force.max(f);
        if let Some(prev) = self.last_slip {
            self.accumulated_slip += (o.slip - prev).abs();
        }
        self.last_slip = Some(o.slip);
        if self.slip_force > 0.0 && !self.reported {
            if self.armed && f >= self.slip_force * (1.0 - self.slip_tolerance) {
                self.slip_count += 1;
                self.armed = false;
            } else if !self.armed && f < 0.9 * self.slip_force {
                self.armed = true;
            }
        }
    }
    #[inline]
    fn extremum(&mut self, t: f64, disp: f64) {
        self.disp(t, disp);
    }
    fn slips_reported(&mut self) {
        self.reported = true;
    }
    #[inline]
    fn slip_started(&mut self, _t: f64) {
        self.slip_count += 1;
    }
    /// Only extrema that may reach the peak so far (1 % margin, far above the error of the
    /// estimates integrators pass).
    #[inline]
    fn needs_extremum(&self, approx_disp: f64) -> bool {
        approx_disp.abs() >= 0.99 * self.peak_disp
    }
}

/// Keeps a history for plotting and the `--history` output: with an interval Δ > 0, the
/// motion at t = 0, Δ, 2Δ, … (from the integrator's closed form or interpolant), every event
/// (before and after it, so that a jump of the damper force is drawn as a jump) and the last
/// step's end; with Δ = 0, every record and event as the integrator made them.
#[derive(Clone, Debug, Default)]
pub struct HistorySink {
    /// Kept observations in time order.
    pub points: Vec<Observation>,
    interval: f64,
    next: f64,
    count: u64,
    last: Option<Observation>,
}

impl HistorySink {
    /// Sample every `interval` seconds (`interval = 0`: keep every record).
    pub fn new(interval: f64) -> Self {
        let interval = if interval > 0.0 && interval.is_finite() { interval } else { 0.0 };
        let next = if interval > 0.0 { interval } else { f64::INFINITY };
        Self { points: Vec::new(), interval, next, count: 1, last: None }
    }

    /// Add the last record (call once the run is over).
    pub fn finish(mut self) -> Vec<Observation> {
        if let Some(p) = self.last.take()
            && self.points.last().is_none_or(|q| p.t > q.t)
        {
            self.points.push(p);
        }
        self.points
    }
}

impl Sink for HistorySink {
    fn record(&mut self, o: &Observation) {
        if self.interval == 0.0 || self.points.is_empty() {
            self.points.push(*o);
        } else {
            self.last = Some(*o);
        }
    }
    fn event(&mut self, o: &Observation) {
        self.points.push(*o);
    }
    fn before_event(&mut self, o: &Observation) {
        self.points.push(*o);
    }
    fn next_sample(&self) -> f64 {
        self.next
    }
    fn sample(&mut self, o: &Observation) {
        self.points.push(*o);
        self.count += 1;
        self.next = self.count as f64 * self.interval;
    }
}

/// Two sinks fed by one run: everything goes to both (`done` if either is) except samples,
/// which the first asks for and gets.
#[derive(Debug)]
pub struct Pair<'a, A, B>(pub &'a mut A, pub &'a mut B);

impl<A: Sink, B: Sink> Sink for Pair<'_, A, B> {
    fn record(&mut self, o: &Observation) {
        self.0.record(o);
        self.1.record(o);
    }
    fn event(&mut self, o: &Observation) {
        self.0.event(o);
        self.1.event(o);
    }
    fn before_event(&mut self, o: &Observation) {
        self.0.before_event(o);
        self.1.before_event(o);
    }
    fn extremum(&mut self, t: f64, u: f64) {
        self.0.extremum(t, u);
        self.1.extremum(t, u);
    }
    fn needs_extremum(&self, approx_disp: f64) -> bool {
        self.0.needs_extremum(approx_disp) || self.1.needs_extremum(approx_disp)
    }
    fn done(&self) -> bool {
        self.0.done() || self.1.done()
    }
    fn next_sample(&self) -> f64 {
        self.0.next_sample()
    }
    fn sample(&mut self, o: &Observation) {
        self.0.sample(o);
    }
    fn slips_reported(&mut self) {
        self.0.slips_reported();
        self.1.slips_reported();
    }
    fn slip_started(&mut self, t: f64) {
        self.0.slip_started(t);
        self.1.slip_started(t);
    }
    fn wants_energy(&self) -> bool {
        self.0.wants_energy() || self.1.wants_energy()
    }
    fn energy(&mut self, t: f64, account: &EnergyAccount) {
        if self.0.wants_energy() {
            self.0.energy(t, account);
        }
        if self.1.wants_energy() {
            self.1.energy(t, account);
        }
    }
}

/// Keeps the energy account over a run: at t = 0, then at the first accepted step end at or
/// after each multiple of the interval (every step end with interval 0), and the last one.
/// Step ends, not interpolated instants: the account is what the integrator booked there.
#[derive(Clone, Debug, Default)]
pub struct EnergyHistorySink {
    /// (t, account) in time order.
    pub points: Vec<(f64, EnergyAccount)>,
    interval: f64,
    next: f64,
    last: Option<(f64, EnergyAccount)>,
}

impl EnergyHistorySink {
    /// Keep about one account every `interval` seconds (0: every step end).
    pub fn new(interval: f64) -> Self {
        let interval = if interval > 0.0 && interval.is_finite() { interval } else { 0.0 };
        Self { points: Vec::new(), interval, next: 0.0, last: None }
    }

    /// Add the last step end (call once the run is over).
    pub fn finish(mut self) -> Vec<(f64, EnergyAccount)> {
        if let Some(p) = self.last.take()
            && self.points.last().is_none_or(|q| p.0 > q.0)
        {
            self.points.push(p);
        }
        self.points
    }
}

impl Sink for EnergyHistorySink {
    fn record(&mut self, _obs: &Observation) {}
    fn needs_extremum(&self, _approx_disp: f64) -> bool {
        false
    }
    fn wants_energy(&self) -> bool {
        true
    }
    fn energy(&mut self, t: f64, account: &EnergyAccount) {
        if t >= self.next {
            self.points.push((t, *account));
            self.last = None;
            // the next multiple of the interval strictly after t
            self.next =
                if self.interval > 0.0 { ((t / self.interval).floor() + 1.0) * self.interval } else { t };
        } else {
            self.last = Some((t, *account));
        }
    }
}

/// The cubic Hermite interpolant at θ ∈ [0, 1] of a step of length `h` with end states `y0`,
/// `y1` and their derivatives `f0`, `f1`.
#[inline]
pub fn hermite<const N: usize>(
    y0: [f64; N],
    f0: [f64; N],
    y1: [f64; N],
    f1: [f64; N],
    h: f64,
    theta: f64,
) -> [f64; N] {
    let (t2, t3) = (theta * theta, theta * theta * theta);
    let (h00, h10, h01, h11) =
        (2.0 * t3 - 3.0 * t2 + 1.0, t3 - 2.0 * t2 + theta, -2.0 * t3 + 3.0 * t2, t3 - t2);
    std::array::from_fn(|i| h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i])
}

/// The interior extremum of the cubic Hermite interpolant of u over a step with end values
/// (u, u̇), if u̇ changes sign inside: `Some((t, u))`.
#[inline]
pub fn hermite_extremum(t0: f64, u0: f64, v0: f64, t1: f64, u1: f64, v1: f64) -> Option<(f64, f64)> {
    if !(v0 * v1 < 0.0) {
        return None;
    }
    let h = t1 - t0;
    // u(θ) = h00 u0 + h10 h v0 + h01 u1 + h11 h v1; u'(θ)/h is a quadratic in θ.
    let (d0, d1, du) = (h * v0, h * v1, u1 - u0);
    // du/dθ = a θ² + b θ + c
    let a = 3.0 * (-2.0 * du + d0 + d1);
    let b = 2.0 * (3.0 * du - 2.0 * d0 - d1);
    let c = d0;
    let theta = if a.abs() < 1e-14 * (b.abs() + c.abs()) {
        -c / b
    } else {
        let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
        let r1 = (-b + disc) / (2.0 * a);
        let r2 = (-b - disc) / (2.0 * a);
        if (0.0..=1.0).contains(&r1) { r1 } else { r2 }
    };
    if !(0.0..=1.0).contains(&theta) {
        return None;
    }
    let (t2, t3) = (theta * theta, theta * theta * theta);
    let u = (2.0 * t3 - 3.0 * t2 + 1.0) * u0
        + (t3 - 2.0 * t2 + theta) * d0
        + (-2.0 * t3 + 3.0 * t2) * u1
        + (t3 - t2) * d1;
    Some((t0 + theta * h, u))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_extremum_of_a_cubic_is_exact() {
        // u = −(t − 0.3)² + 1 on [0, 1]: Hermite reproduces a quadratic exactly.
        let u = |t: f64| 1.0 - (t - 0.3) * (t - 0.3);
        let v = |t: f64| -2.0 * (t - 0.3);
        let (t, x) = hermite_extremum(0.0, u(0.0), v(0.0), 1.0, u(1.0), v(1.0)).expect("inside");
        assert!((t - 0.3).abs() < 1e-14 && (x - 1.0).abs() < 1e-14, "{t} {x}");
        // a true cubic, u = t³ − t on [0, 1]: minimum at 1/√3
        let (t, x) = hermite_extremum(0.0, 0.0, -1.0, 1.0, 0.0, 2.0).expect("inside");
        assert!((t - 1.0 / 3f64.sqrt()).abs() < 1e-14);
        assert!((x - (t * t * t - t)).abs() < 1e-14);
        assert!(hermite_extremum(0.0, 0.0, 1.0, 1.0, 1.0, 1.0).is_none());
    }

    #[test]
    fn peak_sink_counts_slip_episodes_with_hysteresis() {
        let mut s = PeakSink::new(1.0, 1e-9);
        for (i, f) in [0.0, 0.5, 1.0, 1.0, 0.95, 1.0, 0.2, -1.0, -0.1].iter().enumerate() {
            s.record(&Observation {
                t: i as f64,
                disp: *f,
                vel: 0.0,
                damper_force: *f,
                ..Default::default()
            });
        }
        assert_eq!(s.slip_count, 2, "0.95 does not re-arm; 0.2 does");
        assert_eq!(s.peak_disp, 1.0);
        assert_eq!(s.peak_time, 2.0);
    }
}
