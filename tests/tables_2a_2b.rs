//! Reproduces every entry of the paper's Tables 2a and 2b (66 values) from
//! `models/lng-51m.toml` with Eq. (16).
//!
//! Tolerance 0.001 rad/s^2: the tables print three decimals, so a faithful evaluation of
//! Eq. (16) with the paper's parameters can differ from a printed entry by up to 0.0005 from
//! rounding alone; the parameters not printed in the paper (H_b, H_r, m_sh, H_sh, back-solved
//! in shared/design/model.md) add up to about 0.0003 more. Anything beyond 0.001 is a wrong
//! formula or a wrong parameter, not rounding.

use tankrock::analytic::{estimate, Parameters};
use tankrock::model::{self, Model};

const S: [f64; 11] = [5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0];
const WIDTHS: [f64; 3] = [0.03, 0.04, 0.05];

/// Table 2a (dead weight included), rows S = 5..15, columns 3 %, 4 %, 5 %.
const TABLE_2A: [[f64; 3]; 11] = [
    [1.590, 1.497, 1.426],
    [1.956, 1.844, 1.759],
    [2.321, 2.191, 2.092],
    [2.688, 2.539, 2.426],
    [3.056, 2.888, 2.761],
    [3.424, 3.238, 3.097],
    [3.793, 3.589, 3.433],
    [4.164, 3.940, 3.770],
    [4.534, 4.292, 4.108],
    [4.906, 4.645, 4.447],
    [5.279, 4.999, 4.786],
];

/// Table 2b (dead weight excluded).
const TABLE_2B: [[f64; 3]; 11] = [
    [1.805, 1.688, 1.600],
    [2.218, 2.077, 1.972],
    [2.631, 2.467, 2.344],
    [3.046, 2.858, 2.717],
    [3.462, 3.250, 3.092],
    [3.878, 3.644, 3.467],
    [4.296, 4.038, 3.843],
    [4.715, 4.433, 4.220],
    [5.135, 4.829, 4.598],
    [5.556, 5.226, 4.977],
    [5.978, 5.624, 5.357],
];

const TOLERANCE: f64 = 1e-3;

fn tank() -> tankrock::model::TankModel {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/lng-51m.toml");
    match model::load(path.as_ref()).expect("bundled model loads") {
        Model::Tank(t) => t,
        other => panic!("lng-51m.toml is a {} model", other.kind()),
    }
}

fn check(table: &[[f64; 3]; 11], dead_weight: bool, name: &str) -> f64 {
    let tank = tank();
    let mut worst: f64 = 0.0;
    let mut failures = Vec::new();
    for (i, s) in S.iter().enumerate() {
        for (j, w) in WIDTHS.iter().enumerate() {
            let p = Parameters::from_tank(&tank, *w, dead_weight).expect("width tabulated");
            let measured = estimate(&p, *s, 10.0)
                .theta_ddot()
                .unwrap_or_else(|| panic!("{name}: S = {s}, width {w}: no rocking"));
            let expected = table[i][j];
            let err = (measured - expected).abs();
            worst = worst.max(err);
            if err > TOLERANCE {
                failures.push(format!(
                    "{name} S = {s} width {w}: measured {measured:.5}, expected {expected:.3}, \
                     error {err:.5} > {TOLERANCE}"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    eprintln!("{name}: 33 entries, largest deviation {worst:.5} rad/s^2");
    worst
}

#[test]
fn table_2a_dead_weight_included() {
    check(&TABLE_2A, true, "Table 2a");
}

#[test]
fn table_2b_dead_weight_excluded() {
    check(&TABLE_2B, false, "Table 2b");
}

/// The discrepancy columns of Table 2b, (2b - 2a) / 2a in %, from the printed entries
/// themselves: the paper's 13.5 / 12.8 / 12.2 at S = 5 and 13.2 / 12.5 / 11.9 at S = 15.
#[test]
fn discrepancy_columns() {
    let tank = tank();
    let expected = [(5.0, [13.5, 12.8, 12.2]), (15.0, [13.2, 12.5, 11.9])];
    for (s, row) in expected {
        for (j, w) in WIDTHS.iter().enumerate() {
            let th = |dw| {
                estimate(&Parameters::from_tank(&tank, *w, dw).unwrap(), s, 10.0)
                    .theta_ddot()
                    .unwrap()
            };
            let d = (th(false) - th(true)) / th(true) * 100.0;
            // One printed decimal: rounding leaves up to 0.05; the entries' own 0.001
            // tolerance moves the percentage by < 0.07 at S = 5.
            assert!(
                (d - row[j]).abs() < 0.12,
                "S = {s} width {w}: measured {d:.3} %, expected {} %",
                row[j]
            );
        }
    }
}
