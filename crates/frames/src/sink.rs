//! Where a building run's history goes, if anywhere: the integrators pass a [`FrameSink`] the
//! state at the instants it asks for and around every event; peaks are kept by the integrators
//! themselves ([`crate::FrameResult`]), so a run without a history pays nothing here.

/// The state of a building at an instant (borrowed from the integrator's workspace).
#[derive(Clone, Copy, Debug)]
pub struct FrameState<'a> {
    /// Time, s.
    pub t: f64,
    /// Relative floor displacements u_i, m.
    pub disp: &'a [f64],
    /// Relative floor velocities u̇_i, m/s.
    pub vel: &'a [f64],
    /// Absolute floor accelerations ü_i + a_g, m/s².
    pub abs_accel: &'a [f64],
    /// Storey damper forces f_d,i, N.
    pub damper_force: &'a [f64],
    /// Storey slips u_p,i, m.
    pub slip: &'a [f64],
}

/// Receives a building run's history.
pub trait FrameSink {
    /// The next instant the sink wants the state at (∞: none).
    fn next_sample(&self) -> f64 {
        f64::INFINITY
    }
    /// The state at the instant [`FrameSink::next_sample`] asked for; the sink must move that on.
    fn sample(&mut self, _state: &FrameState<'_>) {}
    /// The state just after a located event. Default: ignored.
    fn event(&mut self, _state: &FrameState<'_>) {}
    /// Whether the sink keeps the states after events ([`FrameSink::event`]); an integrator
    /// need not assemble them otherwise. Default: yes (a sink that keeps nothing says no).
    fn wants_events(&self) -> bool {
        true
    }
}

/// Keeps nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NullFrameSink;

impl FrameSink for NullFrameSink {
    fn wants_events(&self) -> bool {
        false
    }
}

/// One row of a [`FrameHistory`].
#[derive(Clone, Debug, PartialEq)]
pub struct FrameRow {
    /// Time, s.
    pub t: f64,
    /// Relative floor displacements, m.
    pub disp: Vec<f64>,
    /// Absolute floor accelerations, m/s².
    pub abs_accel: Vec<f64>,
    /// Storey damper forces, N.
    pub damper_force: Vec<f64>,
    /// Storey slips, m.
    pub slip: Vec<f64>,
}

/// The state every `interval` seconds from t = 0 (and after each event).
#[derive(Clone, Debug, Default)]
pub struct FrameHistory {
    /// The rows in time order.
    pub rows: Vec<FrameRow>,
    interval: f64,
    count: u64,
}

impl FrameHistory {
    /// Every `interval` seconds (> 0).
    pub fn new(interval: f64) -> Self {
        Self { rows: Vec::new(), interval, count: 0 }
    }
    fn push(&mut self, s: &FrameState<'_>) {
        self.rows.push(FrameRow {
            t: s.t,
            disp: s.disp.to_vec(),
            abs_accel: s.abs_accel.to_vec(),
            damper_force: s.damper_force.to_vec(),
            slip: s.slip.to_vec(),
        });
    }
}

impl FrameSink for FrameHistory {
    fn next_sample(&self) -> f64 {
        if self.interval > 0.0 { self.count as f64 * self.interval } else { f64::INFINITY }
    }
    fn sample(&mut self, s: &FrameState<'_>) {
        self.push(s);
        self.count += 1;
    }
    fn event(&mut self, s: &FrameState<'_>) {
        self.push(s);
    }
}

impl<T: FrameSink + ?Sized> FrameSink for &mut T {
    fn next_sample(&self) -> f64 {
        (**self).next_sample()
    }
    fn sample(&mut self, s: &FrameState<'_>) {
        (**self).sample(s);
    }
    fn event(&mut self, s: &FrameState<'_>) {
        (**self).event(s);
    }
    fn wants_events(&self) -> bool {
        (**self).wants_events()
    }
}
