//! The in-memory record ([`Record`], [`Header`]), its peak, and scaling to a target PGA
//! ([`Record::scale_to_pga`] → [`ScaledMotion`], the one place g is converted to m/s²).

use crate::error::MotionError;

/// What a record's values measure, from the header's units line (or, failing that, the file
/// extension `.AT2`/`.VT2`/`.DT2`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// Ground acceleration in g (AT2).
    Acceleration,
    /// Ground velocity in cm/s (VT2).
    Velocity,
    /// Ground displacement in cm (DT2).
    Displacement,
    /// Neither the units line nor the extension says.
    Unknown,
}

impl Quantity {
    /// The unit PEER files use for this quantity: `"g"`, `"cm/s"`, `"cm"`, or `"?"`.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Acceleration => "g",
            Quantity::Velocity => "cm/s",
            Quantity::Displacement => "cm",
            Quantity::Unknown => "?",
        }
    }
}

/// What a file's header says, kept so that a record can be traced and written back.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// All header lines verbatim (trailing CR and blanks trimmed), from line 1 up to and
    /// including the NPTS/DT line.
    pub lines: Vec<String>,
    /// Line 1, e.g. `PEER NGA STRONG MOTION DATABASE RECORD` (empty if line 1 is the NPTS line).
    pub title: String,
    /// Line 2: event, date, station, component as free text (empty if absent).
    pub event: String,
    /// The units line, e.g. `ACCELERATION TIME SERIES IN UNITS OF G`: the first header line that
    /// mentions units or a quantity, else line 3 (empty if absent).
    pub units: String,
    /// Number of values the header announces.
    pub npts: usize,
    /// Time step, s.
    pub dt_s: f64,
    /// 1-based line number of the NPTS/DT line.
    pub npts_line: usize,
    /// What the values measure.
    pub quantity: Quantity,
}

/// One ground-motion record: header plus values in the file's units (g for AT2, cm/s for VT2,
/// cm for DT2). Value `i` is at time `i * dt_s`, starting at `t = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// File stem (`RSN77_SFERN_PUL164` for `RSN77_SFERN_PUL164.AT2`), or the synthetic name.
    pub name: String,
    /// The header as read (or as a synthetic record describes itself).
    pub header: Header,
    /// The values, in file units; `values.len() == header.npts` for parsed records.
    pub values: Vec<f64>,
}

/// The largest absolute value of a record and where it occurs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// `|signed|`, in file units.
    pub abs: f64,
    /// The value itself, with its sign.
    pub signed: f64,
    /// 0-based index of the first value reaching the peak.
    pub index: usize,
    /// `index * dt`, s.
    pub time_s: f64,
}

impl Record {
    /// Time step, s.
    pub fn dt_s(&self) -> f64 {
        self.header.dt_s
    }

    /// Number of values.
    pub fn npts(&self) -> usize {
        self.values.len()
    }

    /// `npts * dt`, s (the PEER convention, not `(npts - 1) * dt`).
    pub fn duration_s(&self) -> f64 {
        self.values.len() as f64 * self.header.dt_s
    }

    /// The peak absolute value; the earliest one on ties. An empty record gives all zeros.
    /// NaN values (possible only in records built by hand) are skipped.
    pub fn peak(&self) -> Peak {
        let mut best = Peak { abs: 0.0, signed: 0.0, index: 0, time_s: 0.0 };
        for (i, &v) in self.values.iter().enumerate() {
            if v.abs() > best.abs {
                best.abs = v.abs();
                best.signed = v;
                best.index = i;
            }
        }
        if best.abs == 0.0 {
            best.signed = self.values.first().copied().unwrap_or(0.0);
        }
        best.time_s = best.index as f64 * self.header.dt_s;
        best
    }

    /// Peak ground acceleration in g: `peak().abs`. Meaningful for acceleration records only
    /// (for a VT2/DT2 it is the peak velocity or displacement in file units).
    pub fn pga_g(&self) -> f64 {
        self.peak().abs
    }

    /// Scales the record so that its PGA is `target_pga_g` and converts it to m/s² with the
    /// caller's `g_mps2` (the only place this crate converts g).
    ///
    /// `accel_mps2[i] = values[i] * (scale_factor * g_mps2)` with
    /// `scale_factor = target_pga_g / pga_g()`, so `max |accel_mps2| / g_mps2` equals the target
    /// to within a few ulps.
    ///
    /// # Errors
    /// [`MotionError::NonPositiveTarget`], [`MotionError::NonPositiveGravity`],
    /// [`MotionError::NotAcceleration`] (VT2/DT2; `Unknown` is accepted as g),
    /// [`MotionError::NonFiniteValue`], [`MotionError::BadTimeStep`], and
    /// [`MotionError::ZeroRecord`] for an empty or all-zero record.
    pub fn scale_to_pga(&self, target_pga_g: f64, g_mps2: f64) -> Result<ScaledMotion, MotionError> {
        if !(target_pga_g.is_finite() && target_pga_g > 0.0) {
            return Err(MotionError::NonPositiveTarget { target_pga_g });
        }
        if !(g_mps2.is_finite() && g_mps2 > 0.0) {
            return Err(MotionError::NonPositiveGravity { g_mps2 });
        }
        if matches!(self.header.quantity, Quantity::Velocity | Quantity::Displacement) {
            return Err(MotionError::NotAcceleration {
                name: self.name.clone(),
                quantity: self.header.quantity,
            });
        }
        let dt_s = self.header.dt_s;
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(MotionError::BadTimeStep { name: self.name.clone(), dt_s });
        }
        if let Some((index, &value)) = self.values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(MotionError::NonFiniteValue { name: self.name.clone(), index, value });
        }
        let pga = self.pga_g();
        if pga == 0.0 {
            return Err(MotionError::ZeroRecord { name: self.name.clone(), npts: self.npts() });
        }
        let scale_factor = target_pga_g / pga;
        let k = scale_factor * g_mps2;
        let accel_mps2 = self.values.iter().map(|v| v * k).collect();
        Ok(ScaledMotion { name: self.name.clone(), dt_s, scale_factor, accel_mps2, g_mps2 })
    }
}

/// A record scaled to a target PGA, in m/s²: what the solvers take as ground acceleration.
#[derive(Debug, Clone, PartialEq)]
pub struct ScaledMotion {
    /// Name of the source record.
    pub name: String,
    /// Time step, s.
    pub dt_s: f64,
    /// Dimensionless factor applied to the record's values (in g).
    pub scale_factor: f64,
    /// Ground acceleration, m/s²; sample `i` at `t = i * dt_s`.
    pub accel_mps2: Vec<f64>,
    /// The g used for the conversion, m/s².
    pub g_mps2: f64,
}

impl ScaledMotion {
    /// Number of samples.
    pub fn npts(&self) -> usize {
        self.accel_mps2.len()
    }

    /// `npts * dt`, s.
    pub fn duration_s(&self) -> f64 {
        self.accel_mps2.len() as f64 * self.dt_s
    }

    /// Peak |acceleration|, m/s².
    pub fn pga_mps2(&self) -> f64 {
        self.accel_mps2.iter().fold(0.0, |m, a| m.max(a.abs()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(values: Vec<f64>, quantity: Quantity) -> Record {
        Record {
            name: "r".into(),
            header: Header {
                lines: vec![],
                title: String::new(),
                event: String::new(),
                units: String::new(),
                npts: values.len(),
                dt_s: 0.01,
                npts_line: 1,
                quantity,
            },
            values,
        }
    }

    #[test]
    fn peak_takes_first_of_equal_magnitudes_and_keeps_sign() {
        let r = rec(vec![0.0, 0.5, -0.7, 0.7, 0.1], Quantity::Acceleration);
        let p = r.peak();
        assert_eq!((p.abs, p.signed, p.index), (0.7, -0.7, 2));
        assert!((p.time_s - 0.02).abs() < 1e-15);
        assert_eq!(r.duration_s(), 5.0 * 0.01);
    }

    #[test]
    fn scaling_hits_the_target_and_converts_once() {
        let r = rec(vec![0.0, 0.25, -0.5, 0.1], Quantity::Acceleration);
        let s = r.scale_to_pga(0.36, 9.81).expect("scalable");
        assert_eq!(s.scale_factor, 0.72);
        assert!((s.pga_mps2() / 9.81 - 0.36).abs() < 1e-15);
        assert_eq!(s.accel_mps2[2], -0.5 * (0.72 * 9.81));
    }

    #[test]
    fn scaling_refuses_what_it_cannot_do() {
        let r = rec(vec![0.0, 0.0], Quantity::Acceleration);
        assert_eq!(r.scale_to_pga(0.36, 9.81), Err(MotionError::ZeroRecord { name: "r".into(), npts: 2 }));
        let r = rec(vec![0.0, 1.0], Quantity::Acceleration);
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(r.scale_to_pga(bad, 9.81), Err(MotionError::NonPositiveTarget { .. })));
            assert!(matches!(r.scale_to_pga(0.3, bad), Err(MotionError::NonPositiveGravity { .. })));
        }
        let v = rec(vec![0.0, 1.0], Quantity::Velocity);
        assert!(matches!(
            v.scale_to_pga(0.3, 9.81),
            Err(MotionError::NotAcceleration { quantity: Quantity::Velocity, .. })
        ));
        let n = rec(vec![0.0, f64::NAN, 1.0], Quantity::Acceleration);
        assert!(matches!(n.scale_to_pga(0.3, 9.81), Err(MotionError::NonFiniteValue { index: 1, .. })));
    }
}
