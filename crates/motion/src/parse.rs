//! Reading AT2 text: [`parse_at2`] (bytes in memory, no IO) and [`read_at2`] (a file).
//!
//! The accepted format variants and the value-count policy are documented in the crate docs;
//! this module implements them. The parser never panics and never allocates in proportion to
//! what the header claims, only to what the bytes could hold. [`parse_at2`] reads in steps:
//! the header up to the count line (NPTS, DT), the check that NPTS fits the bytes left, the
//! values, and the header's fields (`header.rs`); the lines and tokens are `lex.rs`'s. The file
//! runs past 300 lines for its tests: one per accepted variant and per error of the whole read.

use std::io::Read;
use std::path::Path;

use crate::error::At2Error;
use crate::header::{header_of, npts_dt};
use crate::lex::{Lines, has_word, is_blank, number, split_run_together};
use crate::record::Record;

/// Files larger than this (256 MiB) are refused by [`read_at2`] without being read. The largest
/// PEER records are a few MB.
pub const MAX_FILE_BYTES: u64 = 256 << 20;

/// How many lines from the top are searched for the NPTS/DT line.
pub const NPTS_SEARCH_LINES: usize = 50;

/// Reads and parses one AT2/VT2/DT2 file. Error messages name the file as `path` displays.
///
/// # Errors
/// [`At2Error::Io`] if the file cannot be read, [`At2Error::FileTooLarge`] above
/// [`MAX_FILE_BYTES`] (checked before reading), and everything [`parse_at2`] returns.
pub fn read_at2(path: &Path) -> Result<Record, At2Error> {
    let file = path.display().to_string();
    let io = |source| At2Error::Io { file: file.clone(), source };
    let handle = std::fs::File::open(path).map_err(io)?;
    let bytes_on_disk = handle.metadata().map_err(io)?.len();
    if bytes_on_disk > MAX_FILE_BYTES {
        return Err(At2Error::FileTooLarge { file, bytes: bytes_on_disk, max_bytes: MAX_FILE_BYTES });
    }
    let mut bytes = Vec::new();
    // `take` also guards a file that grows between the size check and the read.
    handle.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(At2Error::FileTooLarge { file, bytes: bytes.len() as u64, max_bytes: MAX_FILE_BYTES });
    }
    parse_at2(&bytes, &file)
}

/// Parses the text of an AT2 (or VT2/DT2) file. `origin` names the file in error messages; the
/// record's name is its file stem, and its extension is the fallback for [`Quantity`].
///
/// # Errors
/// One [`At2Error`] variant per problem, with the file and the 1-based line: see the enum.
pub fn parse_at2(text_bytes: &[u8], origin: &str) -> Result<Record, At2Error> {
    const BOM: &[u8] = b"\xEF\xBB\xBF";
    let base = if text_bytes.starts_with(BOM) { BOM.len() } else { 0 };
    let body = &text_bytes[base..];
    if body.iter().all(|b| is_blank(*b)) {
        return Err(At2Error::Empty { file: origin.to_string() });
    }
    let mut lines = Lines::new(body, base);
    let count = count_line(&mut lines, origin)?;
    let npts = check_npts(&count, text_bytes.len(), origin)?;
    let values = read_values(lines, npts, count.header_lines.len(), origin)?;
    let (name, header) = header_of(origin, count, npts);
    Ok(Record { name, header, values })
}

/// The header up to and including the line with NPTS and DT, and what that line says.
pub(crate) struct CountLine {
    /// Every line read, the count line last.
    pub(crate) header_lines: Vec<String>,
    /// NPTS as written.
    pub(crate) npts: u64,
    /// DT, s.
    pub(crate) dt_s: f64,
    /// Byte offset where the values start (after the count line).
    pub(crate) data_start: usize,
}

/// Read lines until one names NPTS and DT with values (within [`NPTS_SEARCH_LINES`]); the
/// first malformed such line is the error when none parses.
fn count_line(lines: &mut Lines<'_>, origin: &str) -> Result<CountLine, At2Error> {
    let mut header_lines: Vec<String> = Vec::new();
    let mut first_error: Option<At2Error> = None;
    for line in lines.by_ref().take(NPTS_SEARCH_LINES) {
        let text = String::from_utf8_lossy(line.text).into_owned();
        let parsed =
            if has_word(&text, "NPTS") && has_word(&text, "DT") { Some(npts_dt(&text)) } else { None };
        header_lines.push(text);
        match parsed {
            Some(Ok((npts, dt_s))) => {
                return Ok(CountLine { header_lines, npts, dt_s, data_start: line.next_start });
            }
            Some(Err(e)) => {
                first_error.get_or_insert_with(|| e.at(origin.to_string(), line.number));
            }
            None => {}
        }
    }
    Err(first_error
        .unwrap_or(At2Error::MissingNptsDt { file: origin.to_string(), searched_lines: header_lines.len() }))
}

/// NPTS as a length, if the bytes after the count line can hold that many values (each needs
/// at least one byte and one separator, none after the last).
fn check_npts(count: &CountLine, total_bytes: usize, origin: &str) -> Result<usize, At2Error> {
    let remaining_bytes = total_bytes - count.data_start;
    let max_possible = remaining_bytes.div_ceil(2);
    if count.npts > max_possible as u64 {
        return Err(At2Error::NptsTooLarge {
            file: origin.to_string(),
            line: count.header_lines.len(),
            npts: count.npts,
            remaining_bytes,
            max_possible,
        });
    }
    // Fits in usize: it is at most max_possible.
    Ok(count.npts as usize)
}

/// The `npts` values after the count line (line `npts_line`). While they are read every token
/// must be a number; after them, the rest of a line (or a whole line) that starts with a number
/// is extra data and an error, anything else trailing text and ignored.
fn read_values(lines: Lines<'_>, npts: usize, npts_line: usize, origin: &str) -> Result<Vec<f64>, At2Error> {
    let file = || origin.to_string();
    let mut values: Vec<f64> = Vec::with_capacity(npts.min(1 << 20));
    let mut last_data_line = npts_line;
    let mut extra_values = 0usize;
    let mut first_extra_line = 0usize;
    let mut pieces = Vec::new();
    for line in lines {
        if values.len() < npts
            && let Err(e) = std::str::from_utf8(line.text)
        {
            return Err(At2Error::NotUtf8 {
                file: file(),
                line: line.number,
                byte_offset: line.start + e.valid_up_to(),
            });
        }
        let mut tokens = line.text.split(|b| is_blank(*b)).filter(|t| !t.is_empty()).enumerate();
        while values.len() < npts {
            let Some((column, token)) = tokens.next() else {
                break;
            };
            if let Some(v) = number(token) {
                values.push(v);
            } else if split_run_together(token, &mut pieces) {
                let room = npts - values.len();
                values.extend(pieces.iter().take(room));
                if pieces.len() > room {
                    extra_values += pieces.len() - room;
                    first_extra_line = line.number;
                }
            } else {
                return Err(At2Error::BadValue {
                    file: file(),
                    line: line.number,
                    column: column + 1,
                    value_index: values.len() + 1,
                    npts,
                    text: String::from_utf8_lossy(token).into_owned(),
                });
            }
            last_data_line = line.number;
        }
        if values.len() == npts {
            let before = extra_values;
            for (_, token) in tokens {
                if number(token).is_some() {
                    extra_values += 1;
                } else if split_run_together(token, &mut pieces) {
                    extra_values += pieces.len();
                } else {
                    break;
                }
            }
            if extra_values > before && first_extra_line == 0 {
                first_extra_line = line.number;
            }
        }
    }
    if values.len() < npts {
        return Err(At2Error::CountMismatch {
            file: file(),
            npts_header: npts,
            n_values: values.len(),
            last_data_line,
        });
    }
    if extra_values > 0 {
        return Err(At2Error::TooManyValues {
            file: file(),
            npts_header: npts,
            n_values: npts + extra_values,
            first_extra_line,
        });
    }
    Ok(values)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::record::Quantity;

    const GOOD: &str = "PEER NGA STRONG MOTION DATABASE RECORD\n\
        San Fernando, 2/9/1971, Pacoima Dam (upper left abut), 164\n\
        ACCELERATION TIME SERIES IN UNITS OF G\n\
        NPTS=      7, DT=   .0100 SEC,\n\
        \x20 -.4486975E-03  -.4515424E-03  -.4542831E-03  -.4565326E-03  -.4567085E-03\n\
        \x20 -.4541641E-03   .1219040E+01\n";

    fn parse(text: &str) -> Result<Record, At2Error> {
        parse_at2(text.as_bytes(), "RSN77.AT2")
    }

    #[test]
    fn standard_nga_west2_file() {
        let r = parse(GOOD).unwrap();
        assert_eq!(r.name, "RSN77");
        assert_eq!(r.header.npts, 7);
        assert_eq!(r.header.dt_s, 0.01);
        assert_eq!(r.header.npts_line, 4);
        assert_eq!(r.header.lines.len(), 4);
        assert_eq!(r.header.title, "PEER NGA STRONG MOTION DATABASE RECORD");
        assert_eq!(r.header.event, "San Fernando, 2/9/1971, Pacoima Dam (upper left abut), 164");
        assert_eq!(r.header.units, "ACCELERATION TIME SERIES IN UNITS OF G");
        assert_eq!(r.header.quantity, Quantity::Acceleration);
        assert_eq!(r.values[0], -0.4486975e-3);
        assert_eq!(r.values[6], 1.21904);
        assert_eq!(r.peak().index, 6);
    }

    #[test]
    fn npts_line_is_found_by_key_not_position() {
        let text = "Data for El Centro\n1559 points\nThe units are (g)\n*** Begin data ***\n\
                    NPTS=  3, DT= .02000 SEC\n   0.00630   0.00364\n   0.00099\n*** End Data ***\n\n\n";
        let r = parse_at2(text.as_bytes(), "dir/elCentro.at2").unwrap();
        assert_eq!(r.name, "elCentro");
        assert_eq!(r.header.npts_line, 5);
        assert_eq!(r.header.units, "The units are (g)");
        assert_eq!(r.header.quantity, Quantity::Acceleration);
        assert_eq!(r.values, vec![0.0063, 0.00364, 0.00099]);
    }

    #[test]
    fn a_header_line_that_only_mentions_npts_and_dt_is_skipped() {
        let text = "Title naming NPTS and DT in words\nx\ny\nNPTS= 2, DT= .01\n1 2\n";
        let r = parse(text).unwrap();
        assert_eq!(r.header.npts_line, 4);
        assert_eq!(r.values, vec![1.0, 2.0]);
    }

    #[test]
    fn line_endings_and_number_styles() {
        for text in [
            "a\r\nb\r\nc\r\nNPTS= 4, DT= .01 SEC\r\n 0.305422E-03 -.1234567E-02\r\n4.739435e-04 8.6900441E-08\r\n",
            "a\r\r\nb\r\r\nc\r\r\nNPTS= 4, DT= .01 SEC\r\r\n 0.305422E-03 -.1234567E-02\r\r\n4.739435e-04 8.6900441E-08",
            "a\rb\rc\rNPTS= 4, DT= .01 SEC\r 0.305422D-03 -.1234567d-02\r4.739435e-04 8.6900441E-08 \r  \r",
        ] {
            let r = parse(text).unwrap();
            assert_eq!(r.header.npts_line, 4, "{text:?}");
            assert_eq!(r.values, vec![0.305422e-3, -0.1234567e-2, 4.739435e-4, 8.6900441e-8]);
        }
    }

    #[test]
    fn fixed_width_fields_that_run_together_are_split() {
        let text = "a\nb\nc\nNPTS= 4, DT= .01\n -12.34567-23.45678  1.00000\n  -0.00001\n";
        assert_eq!(parse(text).unwrap().values, vec![-12.34567, -23.45678, 1.0, -0.00001]);
        // A Fortran E field without its `E` is ambiguous: an error, not a guess.
        let text = "a\nb\nc\nNPTS= 2, DT= .01\n 1.234-05 1.0\n";
        assert!(matches!(
            parse(text),
            Err(At2Error::BadValue { line: 5, column: 1, value_index: 1, ref text, .. }) if text == "1.234-05"
        ));
    }

    #[test]
    fn utf8_bom_and_latin1_header_text_are_tolerated() {
        let mut bytes =
            b"\xEF\xBB\xBFPEER\nD\xFCzce, 11/12/1999\nUNITS OF G\nNPTS= 1, DT= .01\n0.5\n".to_vec();
        let r = parse_at2(&bytes, "x.AT2").unwrap();
        assert_eq!(r.header.title, "PEER");
        assert_eq!(r.header.event, "D\u{FFFD}zce, 11/12/1999");
        bytes.push(b'\xFF');
        // A stray byte after the data is trailing text too.
        assert!(parse_at2(&bytes, "x.AT2").is_ok());
    }

    #[test]
    fn empty() {
        for text in ["", " \n\r\n\t  \n"] {
            assert!(matches!(parse(text), Err(At2Error::Empty { ref file }) if file == "RSN77.AT2"));
        }
    }

    #[test]
    fn missing_npts_dt() {
        let e = parse("PEER\nevent\nUNITS OF G\n 0.1 0.2 0.3\n").unwrap_err();
        assert!(matches!(e, At2Error::MissingNptsDt { searched_lines: 4, .. }), "{e:?}");
        let long: String = (0..200).map(|i| format!("{i}.0\n")).collect();
        let e = parse(&long).unwrap_err();
        assert!(matches!(e, At2Error::MissingNptsDt { searched_lines: NPTS_SEARCH_LINES, .. }), "{e:?}");
        assert!(e.to_string().contains("NPTS=   4172, DT=   .0100 SEC,"));
    }

    #[test]
    fn bad_npts() {
        for (line, text) in [
            ("NPTS= abc, DT= .01", "abc"),
            ("NPTS= -5, DT= .01", "-5"),
            ("NPTS= 0, DT= .01", "0"),
            ("NPTS= 12.5, DT= .01", "12.5"),
            ("NPTS=, DT= .01", ""),
            ("NPTS= 99999999999999999999999, DT= .01", "99999999999999999999999"),
            ("x4164 0.01 NPTS, DT", "x4164"),
        ] {
            let e = parse(&format!("a\nb\nc\n{line}\n1\n")).unwrap_err();
            match e {
                At2Error::BadNpts { file, line: 4, text: t } => {
                    assert_eq!((file.as_str(), t.as_str()), ("RSN77.AT2", text));
                }
                other => panic!("{line}: {other:?}"),
            }
        }
    }

    #[test]
    fn bad_dt() {
        let e = parse("a\nb\nc\nNPTS= 3, DT= abc SEC\n1 2 3\n").unwrap_err();
        assert!(matches!(e, At2Error::BadDt { line: 4, ref text, .. } if text == "abc"), "{e:?}");
        assert_eq!(
            e.to_string(),
            "RSN77.AT2:4: DT \"abc\" is not a number (expected e.g. \"DT=   .0100 SEC\")"
        );
        let e = parse("a\nb\nc\n4164 NPTS, DT\n1 2 3\n").unwrap_err();
        assert!(matches!(e, At2Error::BadDt { line: 4, ref text, .. } if text.is_empty()), "{e:?}");
    }

    #[test]
    fn non_positive_dt() {
        for (dt_text, check) in [
            ("0.0", (|d: f64| d == 0.0) as fn(f64) -> bool),
            (".000", |d| d == 0.0),
            ("-.0100", |d| d == -0.01),
            ("NaN", |d| d.is_nan()),
            ("inf", |d| d == f64::INFINITY),
            ("1E999", |d| d == f64::INFINITY),
        ] {
            let e = parse(&format!("a\nb\nc\nNPTS= 3, DT= {dt_text} SEC\n1 2 3\n")).unwrap_err();
            match e {
                At2Error::NonPositiveDt { line: 4, dt, .. } => {
                    assert!(check(dt), "{dt_text}: {dt}")
                }
                other => panic!("{dt_text}: {other:?}"),
            }
        }
    }

    #[test]
    fn bad_value_names_line_token_and_index() {
        let text = "a\nb\nc\nNPTS= 6, DT= .01\n 1.0 2.0 3.0\n 4.0 abc 6.0\n";
        let e = parse(text).unwrap_err();
        match &e {
            At2Error::BadValue { file, line, column, value_index, npts, text } => {
                assert_eq!(
                    (file.as_str(), *line, *column, *value_index, *npts, text.as_str()),
                    ("RSN77.AT2", 6, 2, 5, 6, "abc")
                );
            }
            other => panic!("{other:?}"),
        }
        assert!(e.to_string().starts_with("RSN77.AT2:6: value \"abc\""), "{e}");
        // Non-finite spellings are not accepted as data.
        for bad in ["NaN", "inf", "-infinity", "1e400"] {
            let text = format!("a\nb\nc\nNPTS= 2, DT= .01\n 1.0 {bad}\n");
            assert!(matches!(parse(&text), Err(At2Error::BadValue { line: 5, column: 2, .. })), "{bad}");
        }
    }

    #[test]
    fn npts_far_beyond_the_file_is_refused_before_allocating() {
        let text = "a\nb\nc\nNPTS= 1000000000000, DT= .01\n 1.0 2.0 3.0\n";
        match parse(text).unwrap_err() {
            At2Error::NptsTooLarge { line, npts, remaining_bytes, max_possible, .. } => {
                assert_eq!((line, npts, remaining_bytes, max_possible), (4, 1_000_000_000_000, 13, 7));
            }
            other => panic!("{other:?}"),
        }
        // The bound is tight: "1 2 3" is five bytes and holds three values.
        assert_eq!(parse("NPTS= 3, DT= .01\n1 2 3").unwrap().values, vec![1.0, 2.0, 3.0]);
        assert!(matches!(
            parse("NPTS= 4, DT= .01\n1 2 3"),
            Err(At2Error::NptsTooLarge { max_possible: 3, .. })
        ));
    }

    #[test]
    fn non_utf8_in_data_names_the_line() {
        let mut bytes = GOOD.as_bytes().to_vec();
        let at = GOOD.find("-.4515424").unwrap();
        bytes[at] = 0xC3;
        match parse_at2(&bytes, "RSN77.AT2").unwrap_err() {
            At2Error::NotUtf8 { file, line, byte_offset } => {
                assert_eq!((file.as_str(), line, byte_offset), ("RSN77.AT2", 5, at));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn truncated_file_is_a_count_mismatch() {
        let cut = GOOD.find("   .1219040E+01").unwrap();
        match parse(&GOOD[..cut]).unwrap_err() {
            At2Error::CountMismatch { file, npts_header, n_values, last_data_line } => {
                assert_eq!((file.as_str(), npts_header, n_values, last_data_line), ("RSN77.AT2", 7, 6, 6));
            }
            other => panic!("{other:?}"),
        }
        match parse("a\nb\nc\nNPTS= 2, DT= .01\n\n  \n\n").unwrap_err() {
            At2Error::CountMismatch { n_values: 0, last_data_line: 4, .. } => {}
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn too_many_values() {
        let text = format!("{GOOD}  .1 .2\n*** End Data ***\n .3\n");
        match parse(&text).unwrap_err() {
            At2Error::TooManyValues { npts_header, n_values, first_extra_line, .. } => {
                assert_eq!((npts_header, n_values, first_extra_line), (7, 10, 7));
            }
            other => panic!("{other:?}"),
        }
        // Extra values on the last data line count too.
        let text = "a\nb\nc\nNPTS= 2, DT= .01\n1 2 3\n";
        assert!(matches!(parse(text), Err(At2Error::TooManyValues { n_values: 3, first_extra_line: 5, .. })));
    }

    #[test]
    fn trailing_text_after_exactly_npts_values_is_ignored() {
        let text = format!("{GOOD}*** End Data ***\n\n   \nend 2 3\n");
        assert_eq!(parse(&text).unwrap().values.len(), 7);
    }
}
