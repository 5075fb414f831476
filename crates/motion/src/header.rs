//! The meaning of an AT2 header: NPTS and DT from the line that names them (keyed or count-first
//! form), and the record's name, title, event, units and quantity from the free-text lines
//! above it. [`crate::parse`] finds the lines; this reads them.

use std::path::Path;

use crate::error::At2Error;
use crate::lex::{has_word, parse_f64, word_start};
use crate::parse::CountLine;
use crate::record::{Header, Quantity};

/// The record's name (the file stem of `origin`) and its [`Header`]: title and event from the
/// first two free-text lines, units from the line naming them (else the third).
pub(crate) fn header_of(origin: &str, count: CountLine, npts: usize) -> (String, Header) {
    let path = Path::new(origin);
    let name = path.file_stem().map_or_else(|| origin.to_string(), |s| s.to_string_lossy().into_owned());
    let npts_line = count.header_lines.len();
    let free_text = &count.header_lines[..npts_line - 1];
    let line_or_empty = |i: usize| free_text.get(i).cloned().unwrap_or_default();
    let units = free_text
        .iter()
        .find(|l| {
            let up = l.to_ascii_uppercase();
            ["UNITS", "ACCELERATION", "VELOCITY", "DISPLACEMENT"].iter().any(|k| up.contains(k))
        })
        .cloned()
        .unwrap_or_else(|| line_or_empty(2));
    let quantity = quantity_of(&units, path);
    let header = Header {
        title: line_or_empty(0),
        event: line_or_empty(1),
        units,
        lines: count.header_lines,
        npts,
        dt_s: count.dt_s,
        npts_line,
        quantity,
    };
    (name, header)
}

/// What was wrong with an NPTS/DT line, before the file and line are known.
pub(crate) enum FieldError {
    Npts(String),
    Dt(String),
    DtValue(f64),
}

impl FieldError {
    pub(crate) fn at(self, file: String, line: usize) -> At2Error {
        match self {
            FieldError::Npts(text) => At2Error::BadNpts { file, line, text },
            FieldError::Dt(text) => At2Error::BadDt { file, line, text },
            FieldError::DtValue(dt) => At2Error::NonPositiveDt { file, line, dt },
        }
    }
}

/// Reads NPTS and DT from a line that names both. Two forms:
/// keyed (`NPTS=   4172, DT=   .0100 SEC,`; `=` or `:` optional, any order, any case, any
/// trailing text) and count-first (`4164    0.0100    NPTS, DT`: the first two fields before
/// the word NPTS).
pub(crate) fn npts_dt(line: &str) -> Result<(u64, f64), FieldError> {
    let field_sep = |c: char| c.is_whitespace() || c == ',';
    let npts_at = word_start(line, "NPTS").unwrap_or(0);
    let after_npts = keyed_value(&line[npts_at + 4..]);
    let (npts_text, dt_text) = match after_npts {
        Some(npts_text) => {
            let dt_at = word_start(line, "DT").unwrap_or(0);
            let dt_text = keyed_value(&line[dt_at + 2..]).unwrap_or_default();
            (npts_text, dt_text)
        }
        None => {
            let mut fields = line[..npts_at].split(field_sep).filter(|f| !f.is_empty());
            (fields.next().unwrap_or_default(), fields.next().unwrap_or_default())
        }
    };
    let npts = match npts_text.parse::<u64>() {
        Ok(n) if n >= 1 && npts_text.bytes().all(|b| b.is_ascii_digit()) => n,
        _ => return Err(FieldError::Npts(npts_text.to_string())),
    };
    let dt = parse_f64(dt_text).ok_or_else(|| FieldError::Dt(dt_text.to_string()))?;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(FieldError::DtValue(dt));
    }
    Ok((npts, dt))
}

/// The value after a key: optional blanks, then `=` or `:` and blanks, then the field up to a
/// blank or comma. `None` when there is neither a separator nor a value starting with a digit,
/// sign or point (then the line is in count-first form).
fn keyed_value(after_key: &str) -> Option<&str> {
    let rest = after_key.trim_start();
    let (had_separator, rest) = match rest.strip_prefix(['=', ':']) {
        Some(r) => (true, r.trim_start()),
        None => (false, rest),
    };
    let starts_like_number = rest.starts_with(|c: char| c.is_ascii_digit() || "+-.".contains(c));
    if !had_separator && !starts_like_number {
        return None;
    }
    let end = rest.find(|c: char| c.is_whitespace() || c == ',').unwrap_or(rest.len());
    Some(&rest[..end])
}

/// The quantity from the units line's words, else the extension, else a `G` in the units line.
fn quantity_of(units: &str, path: &Path) -> Quantity {
    let up = units.to_ascii_uppercase();
    if up.contains("ACCEL") {
        return Quantity::Acceleration;
    }
    if up.contains("VELOC") {
        return Quantity::Velocity;
    }
    if up.contains("DISPL") {
        return Quantity::Displacement;
    }
    let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_uppercase());
    match ext.as_deref() {
        Some("AT2") => Quantity::Acceleration,
        Some("VT2") => Quantity::Velocity,
        Some("DT2") => Quantity::Displacement,
        _ if has_word(units, "G") => Quantity::Acceleration,
        _ => Quantity::Unknown,
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::parse::parse_at2;

    #[test]
    fn npts_dt_line_variants() {
        let cases: &[(&str, u64, f64)] = &[
            ("NPTS=   4172, DT=   .0100 SEC,", 4172, 0.01),
            ("NPTS=   4172  DT=   .0100 SEC,", 4172, 0.01),
            ("NPTS=   1500  DT=   .0200 SEC", 1500, 0.02),
            ("NPTS=   5177  DT=   .0050 SEC,   5 POLE @    50.00000 HZ,  -5 POLE @      .06000", 5177, 0.005),
            ("NPTS=   6557, dt=  .00244", 6557, 0.00244),
            ("NPTS=  8000, DT= .0050", 8000, 0.005),
            ("NPTS=  16396, DT=   0.005 SEC", 16396, 0.005),
            ("npts: 10 dt: 1.0D-02", 10, 0.01),
            ("DT= .02 SEC, NPTS= 99", 99, 0.02),
            ("4164    0.0100    NPTS, DT", 4164, 0.01),
            ("7997 0.0050 NPTS, DT ", 7997, 0.005),
            ("  1559,  .02000  NPTS, DT", 1559, 0.02),
        ];
        for &(line, n, dt) in cases {
            match npts_dt(line) {
                Ok(got) => assert_eq!(got, (n, dt), "{line}"),
                Err(_) => panic!("{line} did not parse"),
            }
        }
    }

    #[test]
    fn quantity_from_units_line_or_extension() {
        let body = "\nNPTS= 1, DT= .01\n1\n";
        let q = |units: &str, origin: &str| {
            parse_at2(format!("t\ne\n{units}{body}").as_bytes(), origin).unwrap().header.quantity
        };
        assert_eq!(q("VELOCITY TIME SERIES IN UNITS OF CM/S", "x.AT2"), Quantity::Velocity);
        assert_eq!(q("DISPLACEMENT TIME SERIES IN UNITS OF CM", "x"), Quantity::Displacement);
        assert_eq!(q("ACCELERATION TIME HISTORY IN UNITS OF G", "x.txt"), Quantity::Acceleration);
        assert_eq!(q("free text", "x.vt2"), Quantity::Velocity);
        assert_eq!(q("free text", "x.DT2"), Quantity::Displacement);
        assert_eq!(q("free text", "x.txt"), Quantity::Unknown);
        assert_eq!(q("in g", "x.txt"), Quantity::Acceleration);
    }
}
