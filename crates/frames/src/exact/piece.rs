//! The run stepped ([`super`]): from rest through the load's segments on the grid, each grid
//! step through its pieces (a piece runs from its start to the first event or the grid point),
//! and a piece from the closed form at its ends, through the event and peak searches and its
//! work, to the counters; the pattern of each new stuck set built on its first use.

use super::signals::Ctx;
use super::{PeakReading, Run, Which, drift_of};
use crate::error::FrameError;
use crate::load::{Accel, GroundLoad};
use crate::pattern::Pattern;
use crate::sink::FrameSink;
use faer::c64;

/// How far (relative) a step may be from the cached grid step and still use its factors.
const GRID_SLACK: f64 = 1e-9;

impl<S: FrameSink> Run<S> {
    /// From rest at t = 0 through the load's segments to `t_end_s`.
    pub(super) fn start_and_step(
        &mut self,
        load: &GroundLoad<'_>,
        t_end_s: f64,
        max_step: f64,
    ) -> Result<(), FrameError> {
        let (_, _, first) = load.segment(0);
        self.cur = self.pattern()?;
        self.start_phase(0.0, first);
        // the state at rest: the ground acceleration at t = 0 is the floors' absolute acceleration
        let a0 = first.value(0.0);
        for i in 0..self.n {
            self.res.peak_floor_accel_mps2[i] = a0.abs();
        }
        self.res.peak_base_shear_n = (self.mtot * a0).abs();
        self.emit(0.0, false);
        self.segments(load, t_end_s, max_step)
    }

    /// Step the load's segments on the grid (sub-steps of each, at most `max_step`) to `t_end_s`.
    fn segments(&mut self, load: &GroundLoad<'_>, t_end_s: f64, max_step: f64) -> Result<(), FrameError> {
        for seg in 0..load.segment_count() {
            let (s0, s1, forcing) = load.segment(seg);
            if s0 >= t_end_s {
                break;
            }
            if seg > 0 {
                self.change_forcing(s0, forcing);
            }
            let s1 = s1.min(t_end_s);
            // a hair of slack: a record step of exactly max_step is one grid step, whatever its
            // rounding
            let n_sub = ((s1 - s0) / max_step - 1e-9).ceil().max(1.0);
            let h = (s1 - s0) / n_sub;
            let n_sub = n_sub as u64;
            for j in 0..n_sub {
                let tb = if j + 1 == n_sub { s1 } else { s0 + (j + 1) as f64 * h };
                self.grid_step(tb, h)?;
                if self.work.steps > 50_000_000 {
                    return Err(solvers::SolveError::TooManySteps {
                        t: self.t,
                        steps: self.work.steps,
                        limit: 50_000_000,
                    }
                    .into());
                }
            }
            if s1 >= t_end_s {
                break;
            }
        }
        Ok(())
    }

    /// The pattern of the current stuck set, factorised on first use.
    pub(super) fn pattern(&mut self) -> Result<usize, FrameError> {
        if let Some(&i) = self.index.get(&self.stuck) {
            return Ok(i);
        }
        let kb_stuck: Vec<f64> = (0..self.n).map(|i| if self.stuck[i] { self.kb[i] } else { 0.0 }).collect();
        let mut start = Vec::with_capacity(self.n);
        self.bare_start.roots(&kb_stuck, &mut start);
        let p = Pattern::new(
            &self.mass,
            &self.k_frame,
            &self.c,
            &kb_stuck,
            self.lambda,
            self.eigensolver,
            Some(&start),
        )?;
        self.work.general_eigensolves += u64::from(p.general);
        self.patterns.push(p);
        self.work.pattern_factorisations += 1;
        let i = self.patterns.len() - 1;
        self.index.insert(self.stuck.clone(), i);
        Ok(i)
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
        let t0 = self.t;
        self.move_to(t0);
        self.piece_ends(t0, tb, grid_h);
        let mut probes = 0u64;
        let event = self.first_event(t0, tb, &mut probes);
        let t1 = event.map_or(tb, |(te, _)| te);
        if t1 < tb {
            self.end_piece_at(t1);
        }
        if self.peak == PeakReading::Continuous || t1 == tb {
            self.search_peaks(t0, t1, &mut probes);
        }
        self.book_work(t0, t1);
        // samples for the sink
        while self.sink.next_sample() <= t1 {
            let ts = self.sink.next_sample().max(t0);
            self.emit(ts, false);
        }
        self.work.probes += probes;
        self.work.steps += 1;
        // advance
        self.ph.z.copy_from_slice(&self.z1);
        self.ph.t0 = t1;
        self.t = t1;
        self.carried = event.is_none()
            && matches!(self.ph.forcing, Accel::Ramp { .. })
            && !self.patterns[self.cur].general;
        if let Some((te, ev)) = event {
            self.switch(te, ev)?;
        }
        Ok(t1)
    }

    /// The closed form at a piece's ends, which the event and peak searches share: the modal
    /// amplitudes |z(t0)|, z at tb, the floors' u with four derivatives at both ends (from the
    /// equation of motion) and so every storey's drift, and the drifts' bounds.
    fn piece_ends(&mut self, t0: f64, tb: f64, grid_h: f64) {
        let n = self.n;
        let m2 = 2 * n;
        {
            let p = &self.patterns[self.cur];
            debug_assert!(
                !p.conj_pairs || (0..n).all(|j| self.ph.z[2 * j + 1] == self.ph.z[2 * j].conj()),
                "the modal amplitudes of a conjugate-paired pattern are not conjugate pairs at t = {t0}"
            );
            p.group_moduli(&self.ph.z, &mut self.zabs[..p.bound_width]);
        }
        let h = tb - t0;
        // the grid's instants carry round-off of ulp(t), so grid steps differ from the cached
        // length by up to ~1e-12 relative late in a record: within GRID_SLACK the cached
        // e^{λh} are used and corrected by the difference δ (to O((λδ)³), far below round-off);
        // the work needs no factors (`work.rs`)
        let use_grid = (h - grid_h).abs() <= GRID_SLACK * grid_h;
        {
            let p = &mut self.patterns[self.cur];
            if use_grid && !((p.grid.h - grid_h).abs() <= GRID_SLACK * grid_h) {
                p.grid.fill(&p.lam, grid_h);
            }
        }
        let ctx = Ctx { p: &self.patterns[self.cur], ph: &self.ph, mtot: self.mtot };
        if use_grid {
            let delta = h - ctx.p.grid.h;
            // a conjugate pair's second factor and amplitude are the first's conjugates
            let stride = if ctx.p.conj_pairs { 2 } else { 1 };
            for k in (0..m2).step_by(stride) {
                let x = ctx.p.lam[k] * delta;
                let corr = if delta == 0.0 { c64::new(1.0, 0.0) } else { 1.0 + x * (1.0 + 0.5 * x) };
                self.z1[k] = ctx.p.grid.e[k] * corr * self.ph.z[k];
                if ctx.p.conj_pairs {
                    self.z1[k + 1] = self.z1[k].conj();
                }
            }
        } else {
            ctx.z_at(tb, &mut self.z1);
        }
        ctx.p.fourth_bounds(&self.zabs, &mut self.free4);
        ctx.drift_fourth_bounds(&self.free4, &mut self.dbound4);
        if self.carried {
            self.start_from_carried(t0);
        } else {
            let z0 = std::mem::take(&mut self.ph.z);
            self.derivatives_at(t0, &z0, Which::Start);
            self.ph.z = z0;
        }
        self.carried = false;
        let z1 = std::mem::take(&mut self.z1);
        self.derivatives_at(tb, &z1, Which::End);
        self.z1 = z1;
        for i in 0..n {
            self.da[i] = drift_of(&self.ya, i);
            self.db[i] = drift_of(&self.yb, i);
        }
    }

    /// End the piece early, at an event at t1: z and the drifts there.
    fn end_piece_at(&mut self, t1: f64) {
        let ctx = Ctx { p: &self.patterns[self.cur], ph: &self.ph, mtot: self.mtot };
        ctx.z_at(t1, &mut self.z1);
        let z1 = std::mem::take(&mut self.z1);
        self.derivatives_at(t1, &z1, Which::End);
        self.z1 = z1;
        for i in 0..self.n {
            self.db[i] = drift_of(&self.yb, i);
        }
    }
}
