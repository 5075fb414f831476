//! The energy account of the ODE integrators, integrated beside the state: input and viscous
//! power by Simpson's rule with a cubic-Hermite mid-step velocity (from right-hand sides the
//! methods evaluate anyway), the slider's by the trapezoid corrected with the end slopes the
//! model returns with its powers (same order, no mid-step evaluation of the damper law). The
//! residual input − (kinetic + strain + viscous + damper) then measures integration error.

use models::EnergyAccount;
use models::ode::{OdeModel, Powers};

/// Running energy integrals.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct EnergySum {
    input: f64,
    viscous: f64,
    pub(super) damper: f64,
    /// the powers at the end of the last step: the start of the next
    last: Option<Powers>,
}

impl EnergySum {
    /// Add [t, t + h] from the end states, their derivatives, the start force, the powers at the
    /// end (from [`OdeModel::at_step_end`]) and the mid-step force: input and viscous power by
    /// Simpson's rule with the cubic Hermite mid-step velocity, the damper's by the trapezoid
    /// corrected with the end slopes, h/2 (P0 + P1) + h²/12 (P0' − P1') (the same order, and no
    /// mid-step evaluation of the damper law), never below zero. States begin with (u, u̇), as everywhere here.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn add<const N: usize, M: OdeModel<N>>(
        &mut self,
        model: &M,
        h: f64,
        (y0, f0, p0): (&[f64; N], &[f64; N], f64),
        (y1, f1, c): (&[f64; N], &[f64; N], Powers),
        pm: f64,
    ) {
        let a = self.last.unwrap_or_else(|| model.powers(y0, p0));
        self.last = Some(c);
        let (v0, v1) = (y0[1], y1[1]);
        let vm = 0.5 * (v0 + v1) + 0.125 * h * (f0[1] - f1[1]);
        let w = h / 6.0;
        self.input += w * (a.input + 4.0 * pm * vm + c.input);
        self.viscous += w * (a.viscous + 4.0 * model.viscous_damping() * vm * vm + c.viscous);
        // the corrected trapezoid integrates a cubic, which can dip below zero where the power
        // rises from or falls to nothing; the slider only dissipates
        let dissipated = 0.5 * h * (a.damper + c.damper) + h * h / 12.0 * (a.damper_rate - c.damper_rate);
        self.damper += dissipated.max(0.0);
    }

    /// The state jumped from `old` to `new` (a sink's [`Sink::adjust`]): book the change of
    /// stored energy as input, and restart the quadrature at the new state.
    pub(super) fn jumped<const N: usize, M: OdeModel<N>>(
        &mut self,
        model: &M,
        old: &[f64; N],
        new: &[f64; N],
    ) {
        let (k0, s0) = model.stored(old);
        let (k1, s1) = model.stored(new);
        self.input += (k1 + s1) - (k0 + s0);
        self.last = None;
    }

    pub(super) fn account<const N: usize, M: OdeModel<N>>(&self, model: &M, y: &[f64; N]) -> EnergyAccount {
        let (kinetic, strain) = model.stored(y);
        EnergyAccount { input: self.input, kinetic, strain, viscous: self.viscous, damper: self.damper }
    }
}
