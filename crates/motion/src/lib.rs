//! PEER AT2 ground-motion records: parse, validate, write, measure the peak, scale to a target
//! PGA, and synthesise stand-in records.
//!
//! **For:** turning the text of a PEER NGA `.AT2` file (and its `.VT2`/`.DT2` velocity and
//! displacement companions) into a [`Record`], checking it thoroughly enough that a bad file
//! fails with a message naming the file and line ([`At2Error`]), writing records back
//! ([`write_at2`]), hashing inputs ([`sha256_hex`]), scaling to a PGA in m/s²
//! ([`Record::scale_to_pga`]), and generating deterministic synthetic records ([`synthesize`]).
//!
//! **Not for:** Parquet, TOML, parallelism, solvers or spectra; those live in other crates. Only
//! [`read_at2`] touches the file system; everything else works on bytes and values in memory.
//! No record data ships with this crate: PEER's terms forbid redistributing their files.
//!
//! # Units
//! A record's values are kept in the file's units: **g** for AT2 acceleration, cm/s for VT2,
//! cm for DT2 ([`Quantity`]). Conversion to m/s² happens once, in [`Record::scale_to_pga`], with
//! the `g_mps2` the caller passes (so the study decides between 9.81 and 9.80665). Time steps are
//! in seconds; value `i` is at `t = i · dt`, from `t = 0`; duration is `npts · dt`.
//!
//! # Accepted format
//! - **Header:** free-text lines, then the NPTS/DT line, found by key among the first
//!   [`NPTS_SEARCH_LINES`] (50) lines: the first line containing the words `NPTS` and `DT` (any
//!   case) whose fields parse. Usually line 4; line 7 in some hand-made files (after
//!   `*** Begin data ***`). [`Header`] keeps every line up to it; title = line 1, event = line 2,
//!   units = the first header line mentioning units or a quantity, else line 3.
//! - **NPTS/DT line, keyed:** `NPTS=   4172, DT=   .0100 SEC,` and its variants: no comma
//!   (`NPTS=   4172  DT= ...`), no `SEC`, no trailing comma, text after it (filter poles
//!   `-5 POLE @ .06000 HZ ...`), lower-case `dt=`, `:` instead of `=`, DT with a leading zero
//!   (`0.005`) or a Fortran `D` exponent, DT before NPTS.
//! - **NPTS/DT line, count first:** `4164    0.0100    NPTS, DT` (older PEER/NGA files).
//! - **NPTS** is a whole number ≥ 1; **DT** a positive finite number. NPTS is checked against the
//!   most values the rest of the file could hold (one digit and one separator each) *before*
//!   anything is allocated ([`At2Error::NptsTooLarge`]).
//! - **Values:** separated by blanks, any number per line (1, 5 and 8 occur); Fortran E with or
//!   without a leading zero (`-.1234567E-02`, `0.305422E-03`), normalised (`8.6900441E-08`),
//!   lower-case `e`, `D` exponents, fixed point (`-0.00128`, F10.5). Fixed-point fields that ran
//!   together (`-12.34567-23.45678`) are split at each sign following a digit or point, when every
//!   piece has a decimal point; `1.234-05` (an E field without `E`) is an error, not a guess.
//!   NaN and infinities are rejected.
//! - **Lines:** LF, CRLF, CR CR LF, or CR alone (old Mac: used only when there is no LF); trailing
//!   blanks, a missing final newline, blank lines and a UTF-8 byte-order mark are fine.
//! - **Text encoding:** header and trailing lines are read leniently (a Latin-1 `ü` in a station
//!   name becomes U+FFFD); a data line with bytes that are not UTF-8 is an
//!   [`At2Error::NotUtf8`] naming the line.
//! - **Quantity:** from the units line (`ACCELERATION`/`VELOCITY`/`DISPLACEMENT`), else the
//!   extension (`.AT2`/`.VT2`/`.DT2`, any case), else `G` in the units line, else `Unknown`.
//!
//! # Value count policy
//! A record is never silently shorter or longer than its header says:
//! - fewer values than NPTS before the end of the file is [`At2Error::CountMismatch`] (truncated
//!   file, or NPTS wrong);
//! - a token that is not a finite number among the first NPTS values is [`At2Error::BadValue`],
//!   with its line, its position in the line and its index in the record;
//! - after exactly NPTS values, any line (or rest of the last data line) that starts with a number
//!   is extra data, [`At2Error::TooManyValues`] (reporting how many values the file holds);
//! - after exactly NPTS values, lines that start with text (`*** End Data ***`) and blank lines
//!   are ignored.
//!
//! # Writing
//! [`write_at2`] writes the NGA-West2 layout with 17 significant digits, so that
//! `parse_at2(write_at2(r))` gives back every value and DT bit for bit.

mod error;
mod header;
mod lex;
mod parse;
mod record;
mod synthetic;
mod write;

pub use error::{At2Error, MotionError};
pub use parse::{MAX_FILE_BYTES, NPTS_SEARCH_LINES, parse_at2, read_at2};
pub use record::{Header, Peak, Quantity, Record, ScaledMotion};
pub use synthetic::{MAX_SYNTHETIC_NPTS, SYNTHETIC_TITLE, SyntheticSpec, synthesize, try_synthesize};
pub use write::write_at2;

/// SHA-256 of `bytes` as 64 lower-case hex digits (for fingerprinting input files).
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest as _;
    use std::fmt::Write as _;
    let digest = sha2::Sha256::digest(bytes);
    let mut hex = String::with_capacity(64);
    for b in digest {
        // Writing to a String cannot fail.
        let _ = write!(hex, "{b:02x}");
    }
    hex
}

#[cfg(test)]
mod tests {
    #[test]
    fn sha256_of_known_inputs() {
        assert_eq!(
            super::sha256_hex(b""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
        assert_eq!(
            super::sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
