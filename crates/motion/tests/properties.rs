//! Property tests: AT2 write → parse round-trips bit for bit, the parser never panics (on
//! arbitrary bytes, on AT2-like text, and on random mutations of valid files), and PGA scaling is
//! exact. Each test prints how many inputs it ran.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::collections::BTreeMap;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use motion::{Header, Quantity, Record, parse_at2, write_at2};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};

/// Finite floats: every class and sign of `f64` (normal, subnormal, ±0, extremes), and values in
/// the range records hold.
fn finite() -> impl Strategy<Value = f64> {
    use proptest::num::f64 as class;
    prop_oneof![
        class::POSITIVE | class::NEGATIVE | class::NORMAL | class::SUBNORMAL | class::ZERO,
        -2.0f64..2.0,
    ]
}

fn record(name: &str, title: String, event: String, units: String, dt_s: f64, values: Vec<f64>) -> Record {
    let npts = values.len();
    Record {
        name: name.to_string(),
        header: Header {
            lines: vec![],
            title,
            event,
            units,
            npts,
            dt_s,
            npts_line: 4,
            quantity: Quantity::Acceleration,
        },
        values,
    }
}

/// Runs `test` on `cases` inputs from `strategy` and reports how many ran.
fn run<S: Strategy>(
    label: &str,
    cases: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) {
    let start = std::time::Instant::now();
    let count = AtomicUsize::new(0);
    let mut runner = TestRunner::new(Config { cases, failure_persistence: None, ..Config::default() });
    let result = runner.run(&strategy, |v| {
        count.fetch_add(1, Ordering::Relaxed);
        test(v)
    });
    if let Err(e) = result {
        panic!("{label}: {e}");
    }
    eprintln!("{label}: {} inputs in {:.2?}", count.load(Ordering::Relaxed), start.elapsed());
}

#[test]
fn write_then_parse_round_trips_bit_for_bit() {
    let strategy =
        (prop::collection::vec(finite(), 1..2000), 1e-4f64..1.0, "[ -~]{0,60}", "[ -~]{0,60}", "[ -~]{0,60}");
    run("round trip", 300, strategy, |(values, dt_s, title, event, units)| {
        let r = record("p", title, event, units, dt_s, values);
        let back =
            parse_at2(write_at2(&r).as_bytes(), "p.AT2").map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(back.values.len(), r.values.len());
        for (a, b) in back.values.iter().zip(&r.values) {
            prop_assert_eq!(a.to_bits(), b.to_bits(), "{} vs {}", a, b);
        }
        prop_assert_eq!(back.header.dt_s.to_bits(), r.header.dt_s.to_bits());
        prop_assert_eq!(back.header.npts, r.values.len());
        prop_assert_eq!(&back.header.title, r.header.title.trim_end());
        prop_assert_eq!(&back.header.event, r.header.event.trim_end());
        prop_assert_eq!(&back.header.units, r.header.units.trim_end());
        prop_assert_eq!(back.name, "p");
        Ok(())
    });
}

/// Outcomes of a fuzz run: "Ok" or the error variant's name, with counts.
#[derive(Default)]
struct Outcomes(Mutex<BTreeMap<String, usize>>);

impl Outcomes {
    /// Parses `bytes`, checks what every successful parse must satisfy, and records the outcome.
    fn check(&self, bytes: &[u8]) -> Result<(), TestCaseError> {
        let kind = match parse_at2(bytes, "fuzz.AT2") {
            Ok(r) => {
                prop_assert_eq!(r.values.len(), r.header.npts);
                prop_assert!(r.header.npts >= 1);
                prop_assert!(r.header.dt_s.is_finite() && r.header.dt_s > 0.0);
                prop_assert!(r.values.iter().all(|v| v.is_finite()));
                prop_assert_eq!(r.header.lines.len(), r.header.npts_line);
                prop_assert!(r.header.npts_line <= motion::NPTS_SEARCH_LINES);
                "Ok".to_string()
            }
            Err(e) => {
                let debug = format!("{e:?}");
                debug[..debug.find([' ', '{']).unwrap_or(debug.len())].to_string()
            }
        };
        *self.0.lock().unwrap().entry(kind).or_default() += 1;
        Ok(())
    }

    /// Prints the outcome counts and returns how many distinct outcomes there were.
    fn report(&self, label: &str) -> usize {
        let map = self.0.lock().unwrap();
        eprintln!("{label} outcomes: {map:?}");
        map.len()
    }
}

#[test]
fn parse_never_panics_on_arbitrary_bytes() {
    let outcomes = Outcomes::default();
    run("arbitrary bytes", 3000, prop::collection::vec(any::<u8>(), 0..600), |b| outcomes.check(&b));
    outcomes.report("arbitrary bytes");
    // Files built from the pieces AT2 files are made of reach every branch of the parser.
    let outcomes = Outcomes::default();
    run("AT2-like files", 3000, at2_like_file(), |b| outcomes.check(&b));
    assert!(outcomes.report("AT2-like files") >= 8, "AT2-like files should reach Ok and most errors");
}

/// An NPTS/DT line in one of the accepted forms, or close to one, with good or bad fields.
fn npts_dt_line() -> impl Strategy<Value = String> {
    let npts = prop_oneof![
        4 => (1usize..40).prop_map(|n| n.to_string()),
        1 => prop::sample::select(vec!["abc", "-1", "0", "1000000000000", "99999999999999999999999", "", "4.5"])
            .prop_map(str::to_string),
    ];
    let dt =
        prop::sample::select(vec![".0100", "0.005", ".02", "1D-2", "0", "-0.01", "nan", "inf", "abc", ""]);
    let keyed = (
        prop::sample::select(vec!["NPTS", "npts"]),
        prop::sample::select(vec!["=", "= ", ":", " ", "=   ", ""]),
        npts.clone(),
        prop::sample::select(vec![", ", "  ", ","]),
        prop::sample::select(vec!["DT", "dt"]),
        prop::sample::select(vec!["=", "= ", " ", "=   "]),
        dt.clone(),
        prop::sample::select(vec!["", " SEC", " SEC,", " SEC,   5 POLE @    50.00000 HZ"]),
    )
        .prop_map(|(k1, s1, n, sep, k2, s2, d, tail)| format!("{k1}{s1}{n}{sep}{k2}{s2}{d}{tail}"));
    let count_first = (npts, dt).prop_map(|(n, d)| format!("{n}    {d}    NPTS, DT"));
    prop_oneof![3 => keyed, 1 => count_first]
}

/// A whole AT2-like file: 0-6 free-text lines, an NPTS/DT line, data lines of mostly good
/// numbers in several styles with some bad tokens, a trailer, and one kind of line ending.
fn at2_like_file() -> impl Strategy<Value = Vec<u8>> {
    let text_line = prop::sample::select(vec![
        "PEER NGA STRONG MOTION DATABASE RECORD",
        "ACCELERATION TIME SERIES IN UNITS OF G",
        "*** Begin data ***",
        "",
        "D\u{FC}zce",
    ]);
    let good = (-2.0f64..2.0, 0usize..4).prop_map(|(v, style)| match style {
        0 => format!("{v:.7E}").into_bytes(),
        1 => format!("{v:10.5}").into_bytes(),
        2 => format!("{v:e}").into_bytes(),
        _ => format!("{v:.6}").replace("0.", ".").into_bytes(),
    });
    let bad = prop::sample::select(vec![
        b"abc".to_vec(),
        b"1.234-05".to_vec(),
        b"-0.12345-0.23456".to_vec(),
        b"nan".to_vec(),
        b"\xFF".to_vec(),
        b"1.0D-03".to_vec(),
    ]);
    let token = prop_oneof![20 => good, 1 => bad];
    (
        prop::collection::vec(text_line, 0..7),
        npts_dt_line(),
        prop::collection::vec(token, 0..45),
        1usize..9,
        prop::sample::select(vec!["\n", "\r\n", "\r\r\n", "\r"]),
        prop::sample::select(vec!["", "*** End Data ***", "   ", "\n\n"]),
    )
        .prop_map(|(head, npts_line, tokens, per_line, eol, trailer)| {
            let mut out = Vec::new();
            for line in head.iter().copied().chain([npts_line.as_str()]) {
                out.extend_from_slice(line.as_bytes());
                out.extend_from_slice(eol.as_bytes());
            }
            for chunk in tokens.chunks(per_line) {
                for t in chunk {
                    out.extend_from_slice(b"  ");
                    out.extend_from_slice(t);
                }
                out.extend_from_slice(eol.as_bytes());
            }
            out.extend_from_slice(trailer.as_bytes());
            out
        })
}

/// Insert, replace or delete bytes at random places (half of them in the first 400 bytes,
/// where the header is), or cut the file.
fn mutate(base: &[u8], edits: &[(usize, u8, u8)]) -> Vec<u8> {
    let mut b = base.to_vec();
    for &(pos, byte, op) in edits {
        let len = b.len().max(1);
        let at = if op & 1 == 0 { pos % len.min(400) } else { pos % len };
        match op >> 1 {
            0 if at < b.len() => b[at] = byte,
            1 => b.insert(at.min(b.len()), byte),
            2 if at < b.len() => {
                b.remove(at);
            }
            3 => b.truncate(at),
            _ => {}
        }
    }
    b
}

#[test]
fn parse_never_panics_on_mutated_valid_files() {
    let values: Vec<f64> = (0..300).map(|i| (i as f64 * 0.37).sin() * 0.3).collect();
    let written = write_at2(&record(
        "w",
        "PEER NGA STRONG MOTION DATABASE RECORD".into(),
        "x".into(),
        "ACCELERATION TIME SERIES IN UNITS OF G".into(),
        0.01,
        values,
    ));
    let mut bases = vec![written.into_bytes()];
    if let Some(dir) = common::shared_ground_motions("parse_never_panics_on_mutated_valid_files") {
        for f in
            ["RSN77_SFERN_PUL164.AT2", "SFERN_PUL164_oldNGA.AT2", "EDGE_ELCENTRO40_begin_end_markers.at2"]
        {
            bases.push(std::fs::read(dir.join(f)).unwrap());
        }
    }
    for base in &bases {
        parse_at2(base, "base.AT2").unwrap();
    }
    let edits = prop::collection::vec((any::<usize>(), any::<u8>(), 0u8..8), 1..8);
    let strategy = (0..bases.len(), edits);
    let outcomes = Outcomes::default();
    run("mutated files", 2000, strategy, |(i, edits)| outcomes.check(&mutate(&bases[i], &edits)));
    assert!(outcomes.report("mutated files") >= 6, "mutations should reach Ok and several errors");
}

#[test]
fn scaling_to_a_pga_is_exact() {
    let strategy = (prop::collection::vec(-5.0f64..5.0, 1..500), 1e-4f64..10.0, 9.0f64..10.0);
    run("scaling", 2000, strategy, |(values, target, g)| {
        let r = record("s", String::new(), String::new(), String::new(), 0.01, values);
        prop_assume!(r.pga_g() > 0.0);
        let s = r.scale_to_pga(target, g).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let peak = s.accel_mps2.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        prop_assert!(((peak / g) - target).abs() <= 1e-12 * target, "{} vs {}", peak / g, target);
        prop_assert_eq!(s.accel_mps2.len(), r.values.len());
        prop_assert_eq!(s.dt_s, 0.01);
        Ok(())
    });
}
