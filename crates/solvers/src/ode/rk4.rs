//! Fixed-step classical RK4, the paper's method: on the paper's damper-assembly form it
//! reproduces the step-size finding (a stage that overshoots the tan pole diverges).

use super::energy::EnergySum;
use super::{OdeRun, axpy, check_finite, observe, offer_jump, report_energy, samples, with_dissipation};
use crate::sink::{Sink, hermite, hermite_extremum};
use crate::{SolveError, Work};
use models::Load;
use models::ode::OdeModel;

/// Fixed-step classical RK4 over `[0, t_end]` from rest, step `dt` (the last step is shortened
/// to land on `t_end`).
pub fn rk4<const N: usize, M: OdeModel<N>, L: Load, S: Sink>(
    model: &M,
    load: &L,
    t_end: f64,
    dt: f64,
    sink: &mut S,
) -> Result<OdeRun<N>, SolveError> {
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(SolveError::BadSetting { name: "dt_s", value: dt, expected: "a step > 0 s" });
    }
    let mut y = model.at_rest();
    let mut t = 0.0;
    let mut work = Work::default();
    let mut e = EnergySum::default();
    sink.record(&observe(model, t, &y, &e));
    report_energy(model, sink, t, &y, &e);
    let mut p = load.force(t);
    let mut k1 = model.rhs(&y, p);
    work.rhs_evals += 1;
    let n = (t_end / dt - 1e-9).ceil().max(0.0) as u64;
    for i in 0..n {
        let t1 = if i + 1 == n { t_end } else { (i + 1) as f64 * dt };
        let h = t1 - t;
        let pm = load.force(t + 0.5 * h);
        let p1 = load.force(t1);
        let k2 = model.rhs(&axpy(&y, &[(0.5 * h, &k1)]), pm);
        let k3 = model.rhs(&axpy(&y, &[(0.5 * h, &k2)]), pm);
        let k4 = model.rhs(&axpy(&y, &[(h, &k3)]), p1);
        let y1 = axpy(&y, &[(h / 6.0, &k1), (h / 3.0, &k2), (h / 3.0, &k3), (h / 6.0, &k4)]);
        check_finite(t1, &y1)?;
        let (f1, pw1, ob1) = model.at_step_end(t1, &y1, p1); // f1: the next step's k1
        work.rhs_evals += 4;
        work.steps += 1;
        let d0 = e.damper;
        e.add(model, h, (&y, &k1, p), (&y1, &f1, pw1), pm);
        if let Some((te, ue)) = hermite_extremum(t, y[0], y[1], t1, y1[0], y1[1]) {
            sink.extremum(te, ue);
        }
        samples(model, sink, (t, t1), (d0, e.damper), |ts| hermite(y, k1, y1, f1, h, (ts - t) / h));
        (y, t, p, k1) = (y1, t1, p1, f1);
        sink.record(&with_dissipation(ob1, &e));
        report_energy(model, sink, t, &y, &e);
        offer_jump(model, sink, t, &mut y, p, &mut k1, &mut e, &mut work);
        if sink.done() {
            break;
        }
    }
    Ok(OdeRun { t, state: y, energy: e.account(model, &y), work })
}
