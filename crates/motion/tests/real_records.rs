//! End-to-end checks against the real PEER files in `../shared/ground_motions`: every file
//! parses to the NPTS, DT, peak and time of peak that `SOURCES.md` documents; the velocity and
//! displacement companions agree with integrals of the acceleration; and malformed copies made in
//! memory from a real file fail with the right error and line.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::collections::BTreeSet;
use std::path::Path;

use motion::{At2Error, Quantity, Record, parse_at2, read_at2, sha256_hex, write_at2};

/// One row of SOURCES.md. Every number here is transcribed from SOURCES.md (the summary table
/// and the per-file "NPTS ..., DT ...", "signed ... at t = ..." and "Size ..., sha256 ..."
/// lines), not printed by this crate. `peak` keeps the digits SOURCES.md gives, and is compared
/// to half a unit in its last digit.
struct Expected {
    file: &'static str,
    bytes: u64,
    sha256: &'static str,
    npts: usize,
    dt_s: f64,
    npts_line: usize,
    peak: &'static str,
    t_peak_s: f64,
    quantity: Quantity,
}

use Quantity::{Acceleration, Displacement, Velocity};

#[rustfmt::skip]
const EXPECTED: &[Expected] = &[
    Expected { file: "RSN77_SFERN_PUL164.AT2", bytes: 63673, sha256: "ea1186e852208172b90d20416fb18e9a9683881ed49fff92299982d73f131b16", npts: 4172, dt_s: 0.01, npts_line: 4, peak: "+1.21904", t_peak_s: 7.75, quantity: Acceleration },
    Expected { file: "SFERN_PUL164_oldNGA.AT2", bytes: 63480, sha256: "fabaab2c7fbe6634659f72d2bb3d204b2e9c32ab22bad98c7ed5e95edd59cff7", npts: 4164, dt_s: 0.01, npts_line: 4, peak: "+1.22591", t_peak_s: 7.75, quantity: Acceleration },
    Expected { file: "RSN77_SFERN_PUL164_crlf_nocomma.AT2", bytes: 64512, sha256: "0d102dedfbbfbeb81f6b39347ed096e905888089f5676450366209d5031dc0c9", npts: 4172, dt_s: 0.01, npts_line: 4, peak: "+1.21904", t_peak_s: 7.75, quantity: Acceleration },
    Expected { file: "RSN825_CAPEMEND_CPM000.AT2", bytes: 23303, sha256: "987413520748b152a3afcad18104aa2c088a6c745bfe9060070766c4e5d44111", npts: 1500, dt_s: 0.02, npts_line: 4, peak: "+1.49357", t_peak_s: 3.0, quantity: Acceleration },
    Expected { file: "CAPEMEND_CPM000_oldPEER.AT2", bytes: 23033, sha256: "a5b416808bde6e8025f0308af425e72ea4fa129b3a319b358a59cceab5fac15d", npts: 1500, dt_s: 0.02, npts_line: 4, peak: "+1.49731", t_peak_s: 3.0, quantity: Acceleration },
    Expected { file: "SUBST_RSN1013_NORTHR_LDM064.AT2", bytes: 82051, sha256: "8af0e57a965eed10484ab7429bc7a411272bffc50578d706492e76f0e84d6f8d", npts: 5315, dt_s: 0.005, npts_line: 4, peak: "+0.426305", t_peak_s: 3.045, quantity: Acceleration },
    Expected { file: "SUBST_NORTHR_Rinaldi318.AT2", bytes: 30476, sha256: "8738628f18dff2fcf8ada750d9a3db15f81bba627b2f756f7e6d86db413d6637", npts: 1991, dt_s: 0.01, npts_line: 4, peak: "+0.472348", t_peak_s: 4.22, quantity: Acceleration },
    Expected { file: "SUBST_RSN1148_KOCAELI_ARE090.AT2", bytes: 92597, sha256: "1c276c70f3782d5c72d1168b1338e326afa97893b0633b5c9713534d4f9f8bcc", npts: 6000, dt_s: 0.005, npts_line: 4, peak: "-0.134198", t_peak_s: 17.35, quantity: Acceleration },
    Expected { file: "SUBST_RSN1602_DUZCE_BOL000.AT2", bytes: 86283, sha256: "b0062423d91a7e01f25656622693dd0b6f08ff62f5d823312821929639ce20ad", npts: 5590, dt_s: 0.01, npts_line: 4, peak: "+0.739247", t_peak_s: 10.76, quantity: Acceleration },
    Expected { file: "SUBST_RSN1605_DUZCE_DZC180.AT2", bytes: 79927, sha256: "d7bf10375b57c6b9256ad501357a9f9708f3c539fd8e761c4e5fbbb4f830ec35", npts: 5177, dt_s: 0.005, npts_line: 4, peak: "-0.404297", t_peak_s: 4.78, quantity: Acceleration },
    Expected { file: "SUBST_RSN1616_DUZCE_362-N.AT2", bytes: 66671, sha256: "22bbbb4161088a827022ad24140420dab3b6ee3f90c569692b27e5406c305716", npts: 4316, dt_s: 0.01, npts_line: 4, peak: "+0.0441477", t_peak_s: 18.85, quantity: Acceleration },
    Expected { file: "SUBST_RSN1616_DUZCE_362-N.VT2", bytes: 66670, sha256: "d9c246bd6b7e0267d192ae1139e2cec97faa1d4b9e6ab05d28a2d079c5d2265b", npts: 4316, dt_s: 0.01, npts_line: 4, peak: "-7.09882", t_peak_s: 25.28, quantity: Velocity },
    Expected { file: "SUBST_RSN1616_DUZCE_362-N.DT2", bytes: 66672, sha256: "786a576376222217f1203885c05eac643ca764f7cc86d24872d6dcb1e4077daf", npts: 4316, dt_s: 0.01, npts_line: 4, peak: "+7.08958", t_peak_s: 22.34, quantity: Displacement },
    Expected { file: "VAR_NORTHR_ARL360_PEA_crlf.at2", bytes: 31450, sha256: "79ca86a7bb2a1f30151f1f222a38d08842e81ca52c401a55dc5915b83dbbc847", npts: 2000, dt_s: 0.02, npts_line: 4, peak: "+0.308057", t_peak_s: 5.1, quantity: Acceleration },
    Expected { file: "VAR_IMPVALL40_IELC180_oldPEER.AT2", bytes: 61049, sha256: "edcd5353db8a9305227293142a3b8b8a7622b273f886c5e739dea451f0111063", npts: 4000, dt_s: 0.01, npts_line: 4, peak: "-0.312881", t_peak_s: 2.15, quantity: Acceleration },
    Expected { file: "VAR_IMPVALL40_IELC180_oldPEER.DT2", bytes: 61050, sha256: "50e4b304021c781fecd480a621c82e5e31e7b26b46175f2996f1945ad741af81", npts: 4000, dt_s: 0.01, npts_line: 4, peak: "+13.3061", t_peak_s: 4.16, quantity: Displacement },
    Expected { file: "VAR_LAZIO84_ISE-WE_lowercase_dt.AT2", bytes: 99901, sha256: "4ed21957a18aa19a93eee565a97846893792cbfab300d93e926f85648d05fe8f", npts: 6557, dt_s: 0.00244, npts_line: 4, peak: "-0.0675736", t_peak_s: 3.0622, quantity: Acceleration },
    Expected { file: "VAR_ELCENTRO40_Peknold_8F10.AT2", bytes: 16031, sha256: "e096f0458ae7565ac8e9fac80eda018e4715a357ea4c14504ce1cfa6556c53a6", npts: 1559, dt_s: 0.02, npts_line: 4, peak: "-0.31882", t_peak_s: 2.02, quantity: Acceleration },
    Expected { file: "VAR_NCALIF54_GM11_one_per_line.AT2", bytes: 108065, sha256: "1da431ed18b276040ad2b657e2bf308b146ca43b3ad74c79e8008494960e781c", npts: 8000, dt_s: 0.005, npts_line: 4, peak: "-0.163387", t_peak_s: 6.895, quantity: Acceleration },
    Expected { file: "VAR_KOBE95_TAK000_NGA1_crlf.AT2", bytes: 63402, sha256: "cf5c54564db2a87b9574a2550e67dcd8e18068dfa056b19597a468f1928275ce", npts: 4096, dt_s: 0.01, npts_line: 4, peak: "+0.617711", t_peak_s: 5.82, quantity: Acceleration },
    Expected { file: "VAR_RSN8883_14383980_13849090.AT2", bytes: 249490, sha256: "18654aac5d11a1dcdf7deeb1a6d05cddec085def22214c9b947e4a426fcb3108", npts: 16396, dt_s: 0.005, npts_line: 4, peak: "+0.0956788", t_peak_s: 28.035, quantity: Acceleration },
    Expected { file: "VAR_RSN753_LOMAP_CLS000_trailing_blank.AT2", bytes: 121762, sha256: "1865b6d3762424b9b9869a6ea9282f1104d77afd7b0cc5f0e78ea6e3914493d7", npts: 7995, dt_s: 0.005, npts_line: 4, peak: "+0.644726", t_peak_s: 2.625, quantity: Acceleration },
    Expected { file: "EDGE_ELCENTRO40_begin_end_markers.at2", bytes: 16070, sha256: "fcc4417f9eba2083d8573010659d1e8177e1f795f47a8e8faa9382ef6fa753a0", npts: 1559, dt_s: 0.02, npts_line: 7, peak: "-0.31882", t_peak_s: 2.02, quantity: Acceleration },
    Expected { file: "EDGE_SAC_Oak_2_50_5_FN_not_PEER.AT2", bytes: 105161, sha256: "5ab18c9512eb1cc8f1583ccf508faef024a4de7518a30652a3c4d394da8a0ff4", npts: 7997, dt_s: 0.005, npts_line: 7, peak: "-0.909937", t_peak_s: 5.15, quantity: Acceleration },
];

fn is_record_file(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| ["AT2", "VT2", "DT2"].contains(&e.to_ascii_uppercase().as_str()))
}

/// Half a unit in the last digit of a decimal literal such as `+0.0441477`.
fn half_ulp_of_literal(literal: &str) -> f64 {
    let decimals = literal.split_once('.').map_or(0, |(_, d)| d.len());
    0.5 * 10f64.powi(-(decimals as i32))
}

fn load(dir: &Path, file: &str) -> Record {
    read_at2(&dir.join(file)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn every_shared_record_matches_sources_md() {
    let Some(dir) = common::shared_ground_motions("every_shared_record_matches_sources_md") else {
        return;
    };
    // Every record file in the directory is in the table, and every row has its file.
    let on_disk: BTreeSet<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| is_record_file(p))
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    let in_table: BTreeSet<String> = EXPECTED.iter().map(|e| e.file.to_string()).collect();
    assert_eq!(on_disk, in_table, "files in {} vs the table from SOURCES.md", dir.display());

    for exp in EXPECTED {
        let path = dir.join(exp.file);
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(bytes.len() as u64, exp.bytes, "{}: size", exp.file);
        assert_eq!(sha256_hex(&bytes), exp.sha256, "{}: sha256", exp.file);

        let r = read_at2(&path).unwrap_or_else(|e| panic!("{e}"));
        let ctx = exp.file;
        assert_eq!(r.name, exp.file.rsplit_once('.').unwrap().0, "{ctx}: name");
        assert_eq!(r.header.npts, exp.npts, "{ctx}: NPTS");
        assert_eq!(r.npts(), exp.npts, "{ctx}: values");
        assert_eq!(r.dt_s(), exp.dt_s, "{ctx}: DT");
        assert_eq!(r.header.npts_line, exp.npts_line, "{ctx}: NPTS line");
        assert_eq!(r.header.lines.len(), exp.npts_line, "{ctx}: header lines");
        assert_eq!(r.header.quantity, exp.quantity, "{ctx}: quantity");
        assert!((r.duration_s() - exp.npts as f64 * exp.dt_s).abs() < 1e-9, "{ctx}: duration");

        let peak = r.peak();
        let want: f64 = exp.peak.parse().unwrap();
        let tol = half_ulp_of_literal(exp.peak) * (1.0 + 1e-9);
        assert!((peak.signed - want).abs() <= tol, "{ctx}: peak {} vs {}", peak.signed, exp.peak);
        assert!(
            (peak.time_s - exp.t_peak_s).abs() < 1e-9,
            "{ctx}: t_peak {} vs {}",
            peak.time_s,
            exp.t_peak_s
        );
        if exp.quantity == Acceleration {
            assert_eq!(r.pga_g(), peak.abs);
        }

        // Every record writes and reads back bit for bit.
        let back = parse_at2(write_at2(&r).as_bytes(), exp.file).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(back.values.len(), r.values.len());
        assert!(back.values.iter().zip(&r.values).all(|(a, b)| a.to_bits() == b.to_bits()), "{ctx}");
        assert_eq!(back.header.dt_s.to_bits(), r.header.dt_s.to_bits(), "{ctx}");
        assert_eq!((&back.header.title, &back.header.event), (&r.header.title, &r.header.event), "{ctx}");
    }
}

#[test]
fn header_text_is_kept() {
    let Some(dir) = common::shared_ground_motions("header_text_is_kept") else {
        return;
    };
    // Header lines as shown in SOURCES.md.
    let r = load(&dir, "RSN77_SFERN_PUL164.AT2");
    assert_eq!(r.header.title, "PEER NGA STRONG MOTION DATABASE RECORD");
    assert_eq!(r.header.event, "San Fernando, 2/9/1971, Pacoima Dam (upper left abut), 164");
    assert_eq!(r.header.units, "ACCELERATION TIME SERIES IN UNITS OF G");
    assert_eq!(r.header.lines[3], "NPTS=   4172, DT=   .0100 SEC,");
    let r = load(&dir, "SUBST_RSN1616_DUZCE_362-N.VT2");
    assert_eq!(r.header.units, "VELOCITY TIME SERIES IN UNITS OF CM/S");
    let r = load(&dir, "EDGE_SAC_Oak_2_50_5_FN_not_PEER.AT2");
    assert_eq!(r.header.lines[6], "7997 0.0050 NPTS, DT");
    assert_eq!(r.header.units, "  Acceleration in g");
    let r = load(&dir, "VAR_NORTHR_ARL360_PEA_crlf.at2");
    assert_eq!(r.header.title, "PACIFIC ENGINEERING AND ANALYSIS STRONG-MOTION DATA");
}

#[test]
fn copies_of_the_same_recording_have_the_same_values() {
    let Some(dir) = common::shared_ground_motions("copies_of_the_same_recording") else {
        return;
    };
    // SOURCES.md: the CRLF/no-comma copy has values identical to the NGA-West2 file; the two
    // El Centro files hold the same data.
    let a = load(&dir, "RSN77_SFERN_PUL164.AT2");
    let b = load(&dir, "RSN77_SFERN_PUL164_crlf_nocomma.AT2");
    assert_eq!(a.values, b.values);
    let a = load(&dir, "VAR_ELCENTRO40_Peknold_8F10.AT2");
    let b = load(&dir, "EDGE_ELCENTRO40_begin_end_markers.at2");
    assert_eq!(a.values, b.values);
    // The peer_reference copy of RSN8883 is the same file.
    let c = load(&dir, "peer_reference/RSN8883_14383980_13849090.AT2");
    assert_eq!(c.values, load(&dir, "VAR_RSN8883_14383980_13849090.AT2").values);
}

#[test]
fn peer_reference_records_parse_completely() {
    let Some(dir) = common::shared_ground_motions("peer_reference_records_parse_completely") else {
        return;
    };
    let entries = std::fs::read_dir(dir.join("peer_reference")).unwrap();
    let mut n = 0;
    for path in entries.map(|e| e.unwrap().path()).filter(|p| is_record_file(p)) {
        let r = read_at2(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(r.values.len(), r.header.npts);
        assert_eq!((r.dt_s(), r.header.quantity), (0.005, Acceleration), "{}", path.display());
        n += 1;
    }
    assert_eq!(n, 4, "peer_reference/README.md lists two pairs of AT2 files");
}

fn trapezoid(x: &[f64], dt: f64, x0: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(x.len());
    let mut acc = x0;
    out.push(acc);
    for w in x.windows(2) {
        acc += 0.5 * (w[0] + w[1]) * dt;
        out.push(acc);
    }
    out
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

#[test]
fn velocity_and_displacement_companions_match_integrals_of_the_acceleration() {
    let Some(dir) = common::shared_ground_motions("companions_match_integrals") else {
        return;
    };
    let acc = load(&dir, "SUBST_RSN1616_DUZCE_362-N.AT2");
    let vel = load(&dir, "SUBST_RSN1616_DUZCE_362-N.VT2");
    let dis = load(&dir, "SUBST_RSN1616_DUZCE_362-N.DT2");
    let dt = acc.dt_s();
    let a_cm: Vec<f64> = acc.values.iter().map(|a| a * 980.665).collect();
    // SOURCES.md: the VT2 and DT2 start at 0.
    assert_eq!((vel.values[0], dis.values[0]), (0.0, 0.0));
    let v = trapezoid(&a_cm, dt, 0.0);
    // SOURCES.md measured 0.0012 cm/s (peak 7.10 cm/s).
    let dv = max_abs_diff(&v, &vel.values);
    assert!(dv < 0.002, "velocity: max |diff| {dv} cm/s");
    // SOURCES.md: integrating the VT2 reproduces the DT2 to better than 1e-4 cm.
    let dd_from_vt2 = max_abs_diff(&trapezoid(&vel.values, dt, 0.0), &dis.values);
    assert!(dd_from_vt2 < 2e-4, "displacement from VT2: max |diff| {dd_from_vt2} cm");
    // Integrating the acceleration twice (peak 7.09 cm): SOURCES.md gives no figure; measured
    // 1.2e-3 cm (the velocity error above, carried along).
    let dd = max_abs_diff(&trapezoid(&v, dt, 0.0), &dis.values);
    eprintln!(
        "max |diff|: velocity {dv:.2e} cm/s, displacement from VT2 {dd_from_vt2:.2e} cm, from AT2 {dd:.2e} cm"
    );
    assert!(dd < 2.5e-3, "displacement from AT2: max |diff| {dd} cm");
}

#[test]
fn old_peer_displacement_matches_after_fitting_initial_conditions() {
    let Some(dir) = common::shared_ground_motions("old_peer_displacement") else {
        return;
    };
    // SOURCES.md: after fitting d0 = 0.30 cm and v0 = -0.011 cm/s the double integral of the
    // AT2 (x 981) matches the DT2 within 0.027 cm.
    let acc = load(&dir, "VAR_IMPVALL40_IELC180_oldPEER.AT2");
    let dis = load(&dir, "VAR_IMPVALL40_IELC180_oldPEER.DT2");
    let dt = acc.dt_s();
    let a_cm: Vec<f64> = acc.values.iter().map(|a| a * 981.0).collect();
    let d = trapezoid(&trapezoid(&a_cm, dt, 0.0), dt, 0.0);
    // Least squares for r(t) = DT2 - d = d0 + v0 t.
    let n = d.len() as f64;
    let (mut st, mut stt, mut sr, mut str_) = (0.0, 0.0, 0.0, 0.0);
    for (i, (x, y)) in dis.values.iter().zip(&d).enumerate() {
        let t = i as f64 * dt;
        let r = x - y;
        st += t;
        stt += t * t;
        sr += r;
        str_ += t * r;
    }
    let v0 = (n * str_ - st * sr) / (n * stt - st * st);
    let d0 = (sr - v0 * st) / n;
    assert!((d0 - 0.30).abs() < 0.01 && (v0 + 0.011).abs() < 0.002, "d0 {d0} cm, v0 {v0} cm/s");
    let worst = dis
        .values
        .iter()
        .zip(&d)
        .enumerate()
        .fold(0.0f64, |m, (i, (x, y))| m.max((x - y - d0 - v0 * i as f64 * dt).abs()));
    eprintln!("fitted d0 {d0:.4} cm, v0 {v0:.5} cm/s, max |diff| {worst:.4} cm");
    assert!(worst < 0.03, "max |diff| {worst} cm");
}

/// Byte offset where 1-based line `line` starts.
fn line_start(bytes: &[u8], line: usize) -> usize {
    if line == 1 {
        return 0;
    }
    bytes.iter().enumerate().filter(|(_, b)| **b == b'\n').nth(line - 2).map(|(i, _)| i + 1).unwrap()
}

fn replace_once(bytes: &[u8], from: &str, to: &str) -> Vec<u8> {
    let text = std::str::from_utf8(bytes).unwrap();
    assert_eq!(text.matches(from).count(), 1, "{from:?} must occur once");
    text.replacen(from, to, 1).into_bytes()
}

#[test]
fn malformed_copies_of_a_real_file_fail_with_the_right_error() {
    let Some(dir) = common::shared_ground_motions("malformed_copies_of_a_real_file") else {
        return;
    };
    let good = std::fs::read(dir.join("RSN77_SFERN_PUL164.AT2")).unwrap();
    let f = "RSN77.AT2";
    let parse = |b: &[u8]| parse_at2(b, f).unwrap_err();
    // Layout (SOURCES.md): 4 header lines, 834 lines of 5 values, one of 2: 839 lines.
    let last_line = 839;

    match parse(&replace_once(&good, "DT=   .0100 SEC", "DT=   abc SEC")) {
        At2Error::BadDt { file, line: 4, text } => assert_eq!((file.as_str(), text.as_str()), (f, "abc")),
        e => panic!("{e:?}"),
    }
    match parse(&replace_once(&good, "NPTS=   4172", "NPTS=   41x2")) {
        At2Error::BadNpts { line: 4, text, .. } => assert_eq!(text, "41x2"),
        e => panic!("{e:?}"),
    }
    assert!(matches!(
        parse(&replace_once(&good, ".0100 SEC", "0.000 SEC")),
        At2Error::NonPositiveDt { line: 4, .. }
    ));

    // A letter in the third value of line 100: after lines 5..=99 (95 * 5 values), value 478.
    let mut bad = good.clone();
    // Fields are 15 wide ("  -.4486975E-03"); byte 4 of a field is its first digit.
    bad[line_start(&good, 100) + 2 * 15 + 4] = b'x';
    match parse(&bad) {
        At2Error::BadValue { line: 100, column: 3, value_index: 478, npts: 4172, .. } => {}
        e => panic!("{e:?}"),
    }

    // A non-UTF-8 byte on line 300.
    let mut bad = good.clone();
    let at = line_start(&good, 300) + 5;
    bad[at] = 0xFF;
    match parse(&bad) {
        At2Error::NotUtf8 { line: 300, byte_offset, .. } => assert_eq!(byte_offset, at),
        e => panic!("{e:?}"),
    }

    // Cut after line 500: 496 lines of 5 values.
    match parse(&good[..line_start(&good, 501)]) {
        At2Error::CountMismatch { npts_header: 4172, n_values, last_data_line: 500, .. } => {
            assert_eq!(n_values, 496 * 5)
        }
        e => panic!("{e:?}"),
    }
    match parse(&replace_once(&good, "NPTS=   4172", "NPTS=   4173")) {
        At2Error::CountMismatch { n_values: 4172, last_data_line, .. } => {
            assert_eq!(last_data_line, last_line)
        }
        e => panic!("{e:?}"),
    }
    match parse(&replace_once(&good, "NPTS=   4172", "NPTS=   4170")) {
        At2Error::TooManyValues { npts_header: 4170, n_values: 4172, first_extra_line, .. } => {
            assert_eq!(first_extra_line, last_line);
        }
        e => panic!("{e:?}"),
    }
    // NPTS = 10^12: refused before allocating, saying how many values the file could hold.
    let huge = replace_once(&good, "NPTS=   4172", "NPTS=1000000000000");
    match parse(&huge) {
        At2Error::NptsTooLarge {
            line: 4, npts: 1_000_000_000_000, remaining_bytes, max_possible, ..
        } => {
            assert_eq!(remaining_bytes, huge.len() - line_start(&huge, 5));
            assert_eq!(max_possible, remaining_bytes.div_ceil(2));
        }
        e => panic!("{e:?}"),
    }
    // Without its NPTS line.
    let mut headless = good[..line_start(&good, 4)].to_vec();
    headless.extend_from_slice(&good[line_start(&good, 5)..]);
    assert!(matches!(parse(&headless), At2Error::MissingNptsDt { searched_lines: 50, .. }));
    assert!(matches!(parse(&good[..0]), At2Error::Empty { .. }));

    // CRLF line ends and a trailing "*** End Data ***" change nothing.
    let mut crlf = String::from_utf8(good.clone()).unwrap().replace('\n', "\r\n");
    crlf.push_str("*** End Data ***\r\n\r\n");
    assert_eq!(parse_at2(crlf.as_bytes(), f).unwrap().values, parse_at2(&good, f).unwrap().values);
}

#[test]
fn read_at2_names_a_missing_file() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("no/such/file.AT2");
    match read_at2(&path).unwrap_err() {
        At2Error::Io { file, .. } => assert_eq!(file, path.display().to_string()),
        e => panic!("{e:?}"),
    }
}
