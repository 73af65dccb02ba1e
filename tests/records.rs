//! Ground-motion record readers: PEER .AT2 (both header forms) and two-column CSV, and their
//! errors with line numbers.

use std::path::Path;

use tankrock::error::RecordError;
use tankrock::excitation::{self, parse_at2, parse_csv, AccelUnit, G_STANDARD};

#[test]
fn bundled_el_centro_reads() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/records/elcentro-1940-180.AT2");
    let r = excitation::read_at2(&path).unwrap();
    assert_eq!(r.accel.len(), 4000);
    assert_eq!(r.uniform_dt(), Some(0.01));
    // shared/records/README.md: peak about 0.313 g at 2.15 s.
    let (i, pga) =
        r.accel.iter().enumerate().fold(
            (0, 0.0f64),
            |m, (i, a)| if a.abs() > m.1 { (i, a.abs()) } else { m },
        );
    assert!(
        (pga / G_STANDARD - 0.313).abs() < 0.002,
        "PGA {} g",
        pga / G_STANDARD
    );
    assert!((r.times[i] - 2.15).abs() < 0.05, "peak at {} s", r.times[i]);
}

/// The other two components of the same record (`models/records/README.md`): the 270
/// component (same processing as the 180 one, 4000 points) and the NGA-West2 vertical one
/// (5378 points, a header with a trailing comma); the peaks the README states (0.2148 g at
/// 11.48 s, 0.1781 g at 3.37 s) read from the files' own values, to the README's digits.
#[test]
fn bundled_el_centro_270_and_up_read() {
    for (file, n, peak_g, at) in [
        ("elcentro-1940-270.AT2", 4000, 0.2148, 11.48),
        ("elcentro-1940-up.AT2", 5378, 0.1781, 3.37),
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("models/records")
            .join(file);
        let r = excitation::read_at2(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(r.accel.len(), n, "{file}: points");
        assert_eq!(r.uniform_dt(), Some(0.01), "{file}: step");
        let (i, pga) = r.accel.iter().enumerate().fold((0, 0.0f64), |m, (i, a)| {
            if a.abs() > m.1 {
                (i, a.abs())
            } else {
                m
            }
        });
        let g = pga / G_STANDARD;
        assert!(
            (g - peak_g).abs() < 5e-5,
            "{file}: PGA {g} g, README {peak_g} g"
        );
        assert!(
            (r.times[i] - at).abs() < 0.006,
            "{file}: peak at {} s, README {at} s",
            r.times[i]
        );
    }
}

const BODY: &str = "  .1000000E-01  -.2000000E-01   .3000000E-01\n";

#[test]
fn both_header_forms() {
    let old = format!("title\nevent\nunits G\nNPTS=    3, DT= .01000 SEC\n{BODY}");
    let nga = format!("title\nevent\nunits G\n    3    0.0100    NPTS, DT\n{BODY}");
    for text in [old, nga] {
        let r = parse_at2(Path::new("x.AT2"), &text).unwrap();
        assert_eq!(r.accel.len(), 3);
        assert!((r.accel[1] + 0.02 * G_STANDARD).abs() < 1e-12);
        assert!((r.times[2] - 0.02).abs() < 1e-12);
    }
}

fn line_of(e: RecordError) -> usize {
    match e {
        RecordError::Line { line, .. } => line,
        other => panic!("expected a line error, got {other}"),
    }
}

#[test]
fn malformed_at2_files() {
    let bad_header = format!("a\nb\nc\nPOINTS 3 STEP 0.01\n{BODY}");
    let e = parse_at2(Path::new("x.AT2"), &bad_header).unwrap_err();
    assert!(e.to_string().starts_with("x.AT2:4:"), "{e}");
    assert_eq!(line_of(e), 4);

    let bad_value = "a\nb\nc\nNPTS= 3, DT= .01 SEC\n .1E-01 abc .3E-01\n";
    let e = parse_at2(Path::new("x.AT2"), bad_value).unwrap_err();
    assert!(e.to_string().contains("'abc' is not a number"), "{e}");
    assert_eq!(line_of(e), 5);

    let short = "a\nb\nc\nNPTS= 5, DT= .01 SEC\n .1E-01 .2E-01\n";
    let e = parse_at2(Path::new("x.AT2"), short).unwrap_err();
    assert!(e.to_string().contains("NPTS = 5, the file holds 2"), "{e}");

    let e = parse_at2(Path::new("x.AT2"), "only\ntwo lines\n").unwrap_err();
    assert!(e.to_string().contains("4 header lines"), "{e}");

    let e = excitation::read_at2(Path::new("no/such/file.AT2")).unwrap_err();
    assert!(matches!(e, RecordError::Io { .. }), "{e}");
}

#[test]
fn csv_records() {
    let text = "time_s,accel_g\n0.0, 0.0\n0.01, 0.5\n0.02, -0.5\n";
    let r = parse_csv(Path::new("r.csv"), text, AccelUnit::G).unwrap();
    assert_eq!(r.accel.len(), 3);
    assert!((r.accel[1] - 0.5 * G_STANDARD).abs() < 1e-12);
    let r = parse_csv(
        Path::new("r.csv"),
        "0 1\n0.5 2\n",
        AccelUnit::MetresPerSecondSquared,
    )
    .unwrap();
    assert_eq!(r.accel, vec![1.0, 2.0]);

    let e = parse_csv(Path::new("r.csv"), "t,a\n0,0\n0.01,x\n", AccelUnit::G).unwrap_err();
    assert_eq!(line_of(e), 3);
    let e = parse_csv(Path::new("r.csv"), "0,0\n0.02,1\n0.01,2\n", AccelUnit::G).unwrap_err();
    assert!(e.to_string().contains("does not increase"), "{e}");
    assert_eq!(line_of(e), 3);
    let e = parse_csv(Path::new("r.csv"), "0,nan\n0.01,0\n", AccelUnit::G).unwrap_err();
    assert_eq!(line_of(e), 1);
}
