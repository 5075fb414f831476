//! End-to-end checks of the synthetic presets: deterministic, distinct, at their PGA, starting
//! at rest with zero final velocity, and surviving an AT2 write → parse round trip unchanged.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::BTreeSet;

use motion::{Quantity, SyntheticSpec, parse_at2, synthesize, write_at2};

#[test]
fn presets_are_four_distinct_valid_records() {
    let presets = SyntheticSpec::preset_set();
    assert_eq!(presets.len(), 4);
    let names: BTreeSet<_> = presets.iter().map(|p| p.name.as_str()).collect();
    let seeds: BTreeSet<_> = presets.iter().map(|p| p.seed).collect();
    assert_eq!((names.len(), seeds.len()), (4, 4));
    for p in &presets {
        p.validate().unwrap();
        assert!((20.0..=40.0).contains(&p.duration_s), "{}", p.name);
        assert!(p.dt_s == 0.01 || p.dt_s == 0.02, "{}", p.name);
    }
    let records: Vec<_> = presets.iter().map(synthesize).collect();
    for (i, a) in records.iter().enumerate() {
        for b in &records[i + 1..] {
            assert_ne!(a.values, b.values, "{} vs {}", a.name, b.name);
        }
    }
}

#[test]
fn same_seed_same_record_other_seed_other_record() {
    let spec = SyntheticSpec::preset_set().remove(1);
    let a = synthesize(&spec);
    let b = synthesize(&spec.clone());
    assert_eq!(a, b);
    assert!(a.values.iter().zip(&b.values).all(|(x, y)| x.to_bits() == y.to_bits()));
    let c = synthesize(&SyntheticSpec { seed: spec.seed + 1, ..spec.clone() });
    assert_eq!(c.npts(), a.npts());
    let differing = a.values.iter().zip(&c.values).filter(|(x, y)| x != y).count();
    assert!(differing > a.npts() * 9 / 10, "only {differing} of {} samples differ", a.npts());
}

#[test]
fn each_preset_has_its_pga_starts_at_rest_and_ends_still() {
    for spec in SyntheticSpec::preset_set() {
        let r = synthesize(&spec);
        let n = r.npts();
        assert_eq!(n, (spec.duration_s / spec.dt_s).round() as usize, "{}", spec.name);
        assert_eq!(r.pga_g(), spec.pga_g, "{}", spec.name);
        assert_eq!(r.header.quantity, Quantity::Acceleration);
        assert!(r.header.title.contains("SYNTHETIC") && r.header.event.contains("SYNTHETIC"));
        assert_eq!(r.values[0], 0.0, "{}: starts at rest", spec.name);
        // Trapezoidal final velocity, relative to the velocity scale pga * duration.
        let dt = r.dt_s();
        let v_end = dt * (r.values.iter().sum::<f64>() - 0.5 * (r.values[0] + r.values[n - 1]));
        assert!(v_end.abs() < 1e-12 * spec.pga_g * spec.duration_s, "{}: v_end {v_end} g s", spec.name);
        // Not a constant or a spike: the strong phase holds many cycles near the peak.
        let strong = r.values.iter().filter(|v| v.abs() > 0.5 * spec.pga_g).count();
        assert!(strong >= 10, "{}: {strong} samples above half the PGA", spec.name);
        // The scaled motion hits the paper's 0.36 g.
        let s = r.scale_to_pga(0.36, 9.81).unwrap();
        assert!((s.pga_mps2() / 9.81 - 0.36).abs() < 1e-12 * 0.36);
    }
}

#[test]
fn synthetic_records_round_trip_through_at2_unchanged() {
    for spec in SyntheticSpec::preset_set() {
        let r = synthesize(&spec);
        let text = write_at2(&r);
        let back = parse_at2(text.as_bytes(), &format!("{}.AT2", spec.name)).unwrap();
        assert_eq!(back, r, "{}", spec.name);
        assert_eq!(write_at2(&back), text);
    }
}

#[test]
fn a_generated_record_read_back_is_still_synthetic_and_a_recorded_one_is_not() {
    let mut rec = synthesize(&SyntheticSpec::preset_set()[0]);
    assert!(rec.header.is_synthetic());
    let back = parse_at2(write_at2(&rec).as_bytes(), "gen.AT2").unwrap();
    assert!(back.header.is_synthetic(), "title {:?}", back.header.title);
    rec.header.title = "PEER NGA STRONG MOTION DATABASE RECORD".into();
    let recorded = parse_at2(write_at2(&rec).as_bytes(), "rec.AT2").unwrap();
    assert!(!recorded.header.is_synthetic());
    // the word alone, elsewhere in the title, does not make a record synthetic
    rec.header.title = "PEER RECORD (NOT SYNTHETIC GROUND MOTION)".into();
    assert!(!parse_at2(write_at2(&rec).as_bytes(), "r.AT2").unwrap().header.is_synthetic());
}
