//! Rapier's contact model against theory the tool computes itself, at the default settings.
//! Each tolerance is the one the validation issue sets, with its reason.

use tankrock::model::BlockModel;
use tankrock::sim::SimSettings;
use tankrock::validate::{self, Check};

fn block(width: f64, height: f64) -> BlockModel {
    BlockModel {
        name: "block".into(),
        g: 9.81,
        width,
        height,
        depth: 1.0,
        density: 2000.0,
    }
}

fn assert_checks(checks: &[Check]) {
    let failed: Vec<String> = checks
        .iter()
        .filter(|c| !c.pass)
        .map(|c| {
            format!(
                "{}: measured {:.6e}, expected {:.6e}, error {:.3e} > tolerance {:.1e}",
                c.name, c.measured, c.expected, c.error, c.tolerance
            )
        })
        .collect();
    for c in checks {
        eprintln!(
            "{}: measured {:.6e} expected {:.6e} error {:.3e}",
            c.name, c.measured, c.expected, c.error
        );
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

/// The exact theory itself against the figures of the validation issue for the default block
/// (1 x 4 m, released at alpha/2): impacts at 0.6983, 1.8349, 2.7993, 3.6355, 4.3704 s with
/// |omega| before 0.39955, 0.36429, 0.33215, 0.30284, 0.27612 rad/s, r = 0.911765.
/// These are independent published-style numbers, so this checks the quadrature.
#[test]
fn housner_theory_matches_the_reference_sequence() {
    let b = block(1.0, 4.0);
    let (r, seq) = validate::housner_sequence(&b, 0.5 * b.alpha(), 5);
    assert!((r - 0.911765).abs() < 5e-7, "r = {r}");
    let t = [0.6983, 1.8349, 2.7993, 3.6355, 4.3704];
    let w = [0.39955, 0.36429, 0.33215, 0.30284, 0.27612];
    assert!(
        (seq[0].t - 0.698343).abs() < 5e-7,
        "first impact {}",
        seq[0].t
    );
    for k in 0..5 {
        assert!(
            (seq[k].t - t[k]).abs() < 5e-5,
            "impact {k}: {} vs {}",
            seq[k].t,
            t[k]
        );
        assert!(
            (seq[k].omega_before - w[k]).abs() < 5e-6,
            "impact {k}: {} vs {}",
            seq[k].omega_before,
            w[k]
        );
    }
}

/// Free rocking in Rapier: first impact within 0.05 %, settled ratio within 0.1 % of
/// Housner's r at each of the first five impacts, pivot slip below 0.1 mm, no bounce.
/// Tolerances: what stiff-contact peers (MuJoCo, PyBullet planar) reach, 0.01-0.05 %; Rapier
/// at the defaults measures 0.005 % and 0.0003 % with the impact law.
#[test]
fn housner_free_rocking_default_block() {
    let b = block(1.0, 4.0);
    let h = validate::housner(&b, 0.5, 5, &SimSettings::default()).unwrap();
    assert_eq!(h.measured.len(), 5, "five impacts measured");
    assert_checks(&h.checks);
}

/// The same checks with a round base (`--geometry cylinder`): parry's cylinder touches the
/// ground at the corners of a square inscribed in its cap, inside the rim, which missed
/// Housner's ratio by 3.9 %; the contact hook moves each contact onto the rim line of its
/// side. The cuboid's tolerances hold (measured: 0.000 % first impact, 0.001 % worst ratio).
#[test]
fn housner_free_rocking_on_a_round_base() {
    let b = block(1.0, 4.0);
    let settings = SimSettings {
        geometry: tankrock::sim::ContactGeometry::Cylinder,
        ..SimSettings::default()
    };
    let h = validate::housner(&b, 0.5, 5, &settings).unwrap();
    assert_eq!(h.measured.len(), 5, "five impacts measured");
    assert_checks(&h.checks);
}

/// The same checks for a stockier block 1.5 x 4.5 m released at 0.4 alpha (r = 0.85): impact
/// time, settled ratios, slip and no bounce at the same tolerances as the default block. (With
/// Rapier's own solver resolving the landings this block bounced twice; the impact law's
/// landings do not, see tests/README.md.)
#[test]
fn housner_free_rocking_other_block() {
    let b = block(1.5, 4.5);
    let h = validate::housner(&b, 0.4, 5, &SimSettings::default()).unwrap();
    eprintln!(
        "bounces: {} (largest {:.3} mm)",
        h.bounces,
        h.max_bounce_height * 1e3
    );
    assert_checks(&h.checks);
}

/// Rocking onset under harmonic ground acceleration: no uplift at 0.5 g tan(alpha); peak
/// rotation within 0.5 % of the rigid theory at 1.2 and 3 (the theory gives 0.01544 and
/// 0.02558 rad for the default block); the bisected onset amplitude within 1 % of g b / h
/// (onset is an edge's contact force reaching zero; with one Coulomb constraint per contact
/// point Rapier's warm-started friction unloaded the edge at 0.975 g b / h).
#[test]
fn rocking_onset_under_harmonic_ground_motion() {
    let b = block(1.0, 4.0);
    let o = validate::onset(&b, 0.4, 4.0, &SimSettings::default()).unwrap();
    let p12 = o.cases[1].theory_peak_theta;
    let p3 = o.cases[2].theory_peak_theta;
    assert!(
        (p12 - 0.01544).abs() < 5e-6 && (p3 - 0.02558).abs() < 5e-6,
        "theory {p12} {p3}"
    );
    assert_checks(&o.checks);
}

/// Energy: elastic landings (restitution 1), no friction, no damping: the body's total
/// energy stays within 0.5 % over 10 landings (Rapier's soft contact stores and returns
/// energy through each impact; a net drift is an energy leak or gain).
#[test]
fn energy_over_ten_elastic_landings() {
    let b = block(1.0, 4.0);
    let (drift, n) = validate::energy_drift(&b, 10, &SimSettings::default()).unwrap();
    eprintln!("energy drift {drift:.3e} over {n} landings");
    assert_eq!(n, 10, "ten landings seen");
    assert!(drift < 5e-3, "drift {drift:.3e} over {n} landings");
}
