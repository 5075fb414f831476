//! The AT2 reader's lexical layer: the input split into numbered lines (either terminator,
//! trailing blanks dropped, byte offsets kept for the error messages), whole-word matching of the
//! header's keys, and numbers as PEER's files write them (Fortran `D` exponents, fixed-width
//! fields that ran together). What the words and numbers mean is `parse.rs`'s; its tests, one per
//! accepted variant, pin this layer too.

/// One line of the input: its 1-based number, the byte offset of its start in the whole input,
/// its text without the terminator and trailing blanks, and where the next line starts.
pub(crate) struct Line<'a> {
    pub(crate) number: usize,
    pub(crate) start: usize,
    pub(crate) text: &'a [u8],
    pub(crate) next_start: usize,
}

/// Splits on `\n` (a preceding `\r`, or several, are trailing blanks), or on `\r` alone when the
/// input has no `\n` at all (old Mac files).
pub(crate) struct Lines<'a> {
    rest: &'a [u8],
    offset: usize,
    number: usize,
    terminator: u8,
}

impl<'a> Lines<'a> {
    pub(crate) fn new(body: &'a [u8], offset: usize) -> Self {
        let terminator = if body.contains(&b'\n') || !body.contains(&b'\r') { b'\n' } else { b'\r' };
        Lines { rest: body, offset, number: 0, terminator }
    }
}

impl<'a> Iterator for Lines<'a> {
    type Item = Line<'a>;

    fn next(&mut self) -> Option<Line<'a>> {
        if self.rest.is_empty() {
            return None;
        }
        let (raw, consumed) = match self.rest.iter().position(|&b| b == self.terminator) {
            Some(i) => (&self.rest[..i], i + 1),
            None => (self.rest, self.rest.len()),
        };
        let keep = raw.iter().rposition(|b| !is_blank(*b)).map_or(0, |i| i + 1);
        self.number += 1;
        let line = Line {
            number: self.number,
            start: self.offset,
            text: &raw[..keep],
            next_start: self.offset + consumed,
        };
        self.rest = &self.rest[consumed..];
        self.offset += consumed;
        Some(line)
    }
}

pub(crate) fn is_blank(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n' | b'\x0b' | b'\x0c')
}

/// Whether `word` appears in `text` as a whole word (ASCII letters and digits delimit words),
/// ignoring case.
pub(crate) fn has_word(text: &str, word: &str) -> bool {
    word_start(text, word).is_some()
}

/// Byte offset of the first whole-word, case-insensitive occurrence of `word` in `text`.
pub(crate) fn word_start(text: &str, word: &str) -> Option<usize> {
    let mut pos = 0;
    for piece in text.split(|c: char| !c.is_ascii_alphanumeric()) {
        if piece.eq_ignore_ascii_case(word) {
            return Some(pos);
        }
        pos += piece.len();
        // The delimiter: one char, possibly multi-byte.
        pos += text[pos..].chars().next().map_or(0, char::len_utf8);
    }
    None
}

/// `str::parse::<f64>` after mapping a Fortran `D` exponent to `E`.
pub(crate) fn parse_f64(text: &str) -> Option<f64> {
    if text.contains(['D', 'd']) { text.replace(['D', 'd'], "E").parse().ok() } else { text.parse().ok() }
}

/// A data token as a finite number.
pub(crate) fn number(token: &[u8]) -> Option<f64> {
    let v = parse_f64(std::str::from_utf8(token).ok()?)?;
    v.is_finite().then_some(v)
}

/// Splits fixed-width fields that ran together (`-0.12345-0.23456`, as Fortran `F10.5` writes
/// values of 10 characters or more) at each sign that follows a digit or a point. Succeeds, with
/// the numbers in `out`, only if there are at least two pieces and each has a decimal point and
/// parses; so `1.234-05` (a Fortran E field without the `E`) is not split and stays an error.
pub(crate) fn split_run_together(token: &[u8], out: &mut Vec<f64>) -> bool {
    out.clear();
    let mut start = 0;
    for i in 1..=token.len() {
        let at_split = i < token.len()
            && matches!(token[i], b'-' | b'+')
            && (token[i - 1].is_ascii_digit() || token[i - 1] == b'.');
        if i == token.len() || at_split {
            let piece = &token[start..i];
            match number(piece) {
                Some(v) if piece.contains(&b'.') => out.push(v),
                _ => return false,
            }
            start = i;
        }
    }
    out.len() >= 2
}
