//! Errors of this crate: [`At2Error`] for reading AT2 text, [`MotionError`] for scaling and
//! synthesising records.
//!
//! Every [`At2Error`] names the file (`file`, as the caller gave it) and, where one line is to
//! blame, its 1-based `line`, so that the message reads like a compiler diagnostic
//! (`RSN77.AT2:4: DT "abc" is not a number ...`) and says what to do about it where that helps.

use crate::record::Quantity;

/// Why an AT2 (or VT2/DT2) file could not be read. Line numbers are 1-based.
#[non_exhaustive]
#[derive(thiserror::Error, Debug)]
pub enum At2Error {
    /// The file could not be opened, inspected or read.
    #[error("{file}: cannot read the file: {source}")]
    Io {
        /// The path as given.
        file: String,
        /// What the operating system said.
        source: std::io::Error,
    },

    /// The file is bigger than [`crate::MAX_FILE_BYTES`]; it is not read at all.
    #[error(
        "{file}: the file is {bytes} bytes, more than the {max_bytes} bytes an AT2 record may \
         have (the largest PEER records are a few MB); is this the right file?"
    )]
    FileTooLarge {
        /// The path as given.
        file: String,
        /// Size of the file.
        bytes: u64,
        /// The limit, [`crate::MAX_FILE_BYTES`].
        max_bytes: u64,
    },

    /// The file has no bytes, or only whitespace.
    #[error("{file}: the file is empty (an AT2 file has a header and NPTS values)")]
    Empty {
        /// The origin as given.
        file: String,
    },

    /// A data line holds bytes that are not UTF-8 (header lines are read leniently, see the
    /// crate docs).
    #[error(
        "{file}:{line}: byte {byte_offset} of the file is not valid UTF-8 text; data lines must \
         hold only numbers (re-download the file or convert it to ASCII)"
    )]
    NotUtf8 {
        /// The origin as given.
        file: String,
        /// Line holding the bad byte.
        line: usize,
        /// 0-based offset of the first bad byte from the start of the file.
        byte_offset: usize,
    },

    /// No line among the first [`crate::NPTS_SEARCH_LINES`] names both NPTS and DT.
    #[error(
        "{file}: no NPTS/DT line in the first {searched_lines} lines (expected a line such as \
         \"NPTS=   4172, DT=   .0100 SEC,\" or \"4164    0.0100    NPTS, DT\", usually line 4); \
         is this an AT2 file?"
    )]
    MissingNptsDt {
        /// The origin as given.
        file: String,
        /// How many lines were searched.
        searched_lines: usize,
    },

    /// The NPTS field is not a whole number of at least 1 (or overflows `u64`).
    #[error(
        "{file}:{line}: NPTS \"{text}\" is not a whole number of at least 1 (expected e.g. \
         \"NPTS=   4172\")"
    )]
    BadNpts {
        /// The origin as given.
        file: String,
        /// The NPTS/DT line.
        line: usize,
        /// The NPTS field as written (may be empty).
        text: String,
    },

    /// The DT field is not a number.
    #[error("{file}:{line}: DT \"{text}\" is not a number (expected e.g. \"DT=   .0100 SEC\")")]
    BadDt {
        /// The origin as given.
        file: String,
        /// The NPTS/DT line.
        line: usize,
        /// The DT field as written (may be empty).
        text: String,
    },

    /// DT is a number but zero, negative, NaN or infinite.
    #[error("{file}:{line}: DT = {dt} s; the time step must be a positive finite number of seconds")]
    NonPositiveDt {
        /// The origin as given.
        file: String,
        /// The NPTS/DT line.
        line: usize,
        /// The value read.
        dt: f64,
    },

    /// NPTS is more than the rest of the file could hold even at one digit and one separator per
    /// value. Checked before anything is allocated.
    #[error(
        "{file}:{line}: NPTS = {npts}, but the {remaining_bytes} bytes after this line can hold \
         at most {max_possible} values; the header is wrong or the file is truncated"
    )]
    NptsTooLarge {
        /// The origin as given.
        file: String,
        /// The NPTS/DT line.
        line: usize,
        /// The NPTS read.
        npts: u64,
        /// Bytes after the NPTS/DT line.
        remaining_bytes: usize,
        /// The most values those bytes could hold.
        max_possible: usize,
    },

    /// A token among the first NPTS values is not a finite number.
    #[error(
        "{file}:{line}: value \"{text}\" (token {column} of the line, value {value_index} of \
         NPTS = {npts}) is not a finite number; values must look like -.1234567E-02 or 0.00630"
    )]
    BadValue {
        /// The origin as given.
        file: String,
        /// Line of the token.
        line: usize,
        /// 1-based position of the token among the line's whitespace-separated tokens.
        column: usize,
        /// 1-based index the value would have had in the record.
        value_index: usize,
        /// NPTS from the header.
        npts: usize,
        /// The token as written.
        text: String,
    },

    /// The file ends before NPTS values were read: it is truncated, or NPTS is wrong.
    #[error(
        "{file}:{last_data_line}: the file ends after {n_values} values (the last on this line) \
         but the header says NPTS = {npts_header}; the file is truncated (download it again) or \
         NPTS is wrong. Records are never read shorter than NPTS"
    )]
    CountMismatch {
        /// The origin as given.
        file: String,
        /// NPTS from the header.
        npts_header: usize,
        /// Values found.
        n_values: usize,
        /// Line of the last value found (the NPTS/DT line if there were none).
        last_data_line: usize,
    },

    /// More numeric values follow the NPTS values the header announced.
    #[error(
        "{file}:{first_extra_line}: the header says NPTS = {npts_header} but the file holds \
         {n_values} values; the extra ones start on this line. Fix NPTS or remove the extra \
         values (text lines after the data, like \"*** End Data ***\", are fine)"
    )]
    TooManyValues {
        /// The origin as given.
        file: String,
        /// NPTS from the header.
        npts_header: usize,
        /// Numeric values found in the file (at least `npts_header + 1`).
        n_values: usize,
        /// Line of the first value past NPTS.
        first_extra_line: usize,
    },
}

/// Why a record could not be scaled or synthesised.
#[non_exhaustive]
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum MotionError {
    /// The target PGA is zero, negative, NaN or infinite.
    #[error("target PGA {target_pga_g} g: it must be a positive finite number of g")]
    NonPositiveTarget {
        /// The target asked for, in g.
        target_pga_g: f64,
    },

    /// The acceleration of gravity given is zero, negative, NaN or infinite.
    #[error("g = {g_mps2} m/s^2: it must be a positive finite number (9.80665 is standard)")]
    NonPositiveGravity {
        /// The value given, in m/s².
        g_mps2: f64,
    },

    /// The record is empty or all zeros: no factor brings its PGA to the target.
    #[error("record {name}: it has no non-zero value (npts = {npts}), so it cannot be scaled")]
    ZeroRecord {
        /// Record name.
        name: String,
        /// Its number of values.
        npts: usize,
    },

    /// A value of the record is NaN or infinite (only possible for records built by hand).
    #[error("record {name}: value {index} is {value}, not a finite number")]
    NonFiniteValue {
        /// Record name.
        name: String,
        /// 0-based index of the value.
        index: usize,
        /// The value.
        value: f64,
    },

    /// The record is a velocity or displacement history; only accelerations scale to a PGA.
    #[error("record {name}: it is a {quantity:?} history, not an acceleration in g; scale the AT2 file")]
    NotAcceleration {
        /// Record name.
        name: String,
        /// What the header says it is.
        quantity: Quantity,
    },

    /// The record's time step is not a positive finite number (records built by hand).
    #[error("record {name}: dt = {dt_s} s is not a positive finite number")]
    BadTimeStep {
        /// Record name.
        name: String,
        /// The time step.
        dt_s: f64,
    },

    /// A [`crate::SyntheticSpec`] field is out of range.
    #[error("synthetic spec {name}: {field} = {value} is invalid: {why}")]
    BadSpec {
        /// Spec name.
        name: String,
        /// Field name, as in the struct.
        field: &'static str,
        /// The value given.
        value: f64,
        /// What the field must be.
        why: &'static str,
    },
}
