//! Writing a [`Record`] as AT2 text in the NGA-West2 layout, with enough digits that
//! [`crate::parse_at2`] reads back the same `f64` bits.

use std::fmt::Write as _;

use crate::record::Record;

/// Values per data line, as in NGA-West2 files.
const VALUES_PER_LINE: usize = 5;

/// Writes `record` in the NGA-West2 layout: line 1 the title, line 2 the event, line 3 the units
/// line (each as in the header, line breaks replaced by blanks), line 4
/// `NPTS=   4172, DT=   .0100 SEC,`, then the values five to a line, LF line ends, final newline.
///
/// Values are written as `{:.16E}` (17 significant digits, e.g. `-4.4869750000000000E-4`) and DT
/// as its shortest round-trip decimal, so `parse_at2(write_at2(r))` reproduces every value and
/// DT bit for bit. NPTS is the number of values. The other header lines of the source file (for
/// files with more than 4) are not written. Non-finite values are written as Rust prints them
/// (`NaN`, `inf`), which [`crate::parse_at2`] then rejects.
pub fn write_at2(record: &Record) -> String {
    let h = &record.header;
    let mut out = String::with_capacity(200 + record.values.len() * 26);
    for line in [&h.title, &h.event, &h.units] {
        out.push_str(line.replace(['\n', '\r'], " ").trim_end());
        out.push('\n');
    }
    out.push_str(&npts_dt_line(record.values.len(), h.dt_s));
    out.push('\n');
    for chunk in record.values.chunks(VALUES_PER_LINE) {
        for v in chunk {
            // Writing to a String cannot fail.
            let _ = write!(out, "{v:>25.16E}");
        }
        out.push('\n');
    }
    out
}

/// The NGA-West2 NPTS/DT line, e.g. `NPTS=   4172, DT=   .0100 SEC,`: DT with at least four
/// decimals, no leading zero, and every digit needed to round-trip.
pub(crate) fn npts_dt_line(npts: usize, dt_s: f64) -> String {
    // `Display` for f64 prints the shortest decimal that parses back to the same bits, and
    // never uses an exponent.
    let mut dt = format!("{dt_s}");
    if dt.chars().all(|c| c.is_ascii_digit()) {
        dt.push('.');
    }
    if let Some(point) = dt.find('.') {
        let decimals = dt.len() - point - 1;
        dt.extend(std::iter::repeat_n('0', 4usize.saturating_sub(decimals)));
    }
    if let Some(rest) = dt.strip_prefix("0.") {
        dt = format!(".{rest}");
    }
    format!("NPTS={npts:>7}, DT={dt:>8} SEC,")
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::parse::parse_at2;

    #[test]
    fn npts_line_matches_nga_west2() {
        assert_eq!(npts_dt_line(4172, 0.01), "NPTS=   4172, DT=   .0100 SEC,");
        assert_eq!(npts_dt_line(6557, 0.00244), "NPTS=   6557, DT=  .00244 SEC,");
        assert_eq!(npts_dt_line(16396, 0.005), "NPTS=  16396, DT=   .0050 SEC,");
        assert_eq!(npts_dt_line(3, 2.0), "NPTS=      3, DT=  2.0000 SEC,");
        assert_eq!(npts_dt_line(1, 0.1 + 0.2), "NPTS=      1, DT=.30000000000000004 SEC,");
    }

    #[test]
    fn written_file_reads_back_bit_for_bit() {
        let text = "PEER NGA STRONG MOTION DATABASE RECORD\nev\nACCELERATION TIME SERIES IN UNITS OF G\n\
                    NPTS=   6, DT=   .0100 SEC,\n 1 -0 5e-324 -1.7976931348623157e308 0.1 0.30000000000000004\n";
        let r = parse_at2(text.as_bytes(), "a.AT2").unwrap();
        let written = write_at2(&r);
        assert!(
            written.starts_with(
                "PEER NGA STRONG MOTION DATABASE RECORD\nev\nACCELERATION TIME SERIES IN UNITS OF G\n\
             NPTS=      6, DT=   .0100 SEC,\n     1.0000000000000000E0    -0.0000000000000000E0"
            ),
            "{written}"
        );
        let back = parse_at2(written.as_bytes(), "a.AT2").unwrap();
        let bits = |r: &Record| r.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(&r));
        assert_eq!(back.header.dt_s.to_bits(), r.header.dt_s.to_bits());
        assert_eq!(write_at2(&back), written);
    }
}
