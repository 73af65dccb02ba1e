//! One event model for both engines: onset, uplifts and landings of the Rapier scene against
//! the direct integration of the same mechanism, and the invariants of the event lists.
//!
//! Tolerances (the event issue's): the same number of uplifts and landings; onset within
//! 2 ms (Rapier's onset is the step where the lifting edge's contact force reaches zero,
//! interpolated; the direct integration's is the exact moment balance); landing times within
//! 1 ms (the impact law resolves a landing at the instant of contact, so there is no impact
//! duration to add). With the first build's 0.1 mm uplift threshold the onset was 27 ms late
//! on the tank and missed a whole rocking cycle of the 2DOF model at 1.0 m/s^2.

mod common;

use tankrock::events::Events;
use tankrock::excitation::GroundMotion;
use tankrock::mechanism::{InitialState, Mechanism};
use tankrock::model::BlockModel;
use tankrock::ode::{self, OdeSettings};
use tankrock::probe::Edge;
use tankrock::sim::{self, SimSettings};

/// Strictly ordered lists, and every landing of an edge preceded (since that edge's last
/// landing) by a time it was off the ground: an uplift of it, or a hop, or the start.
fn assert_invariants(label: &str, ev: &Events, starts_lifted: Option<Edge>) {
    for w in ev.uplifts.windows(2) {
        assert!(w[0].t < w[1].t, "{label}: uplifts out of order {w:?}");
    }
    for w in ev.landings.windows(2) {
        assert!(w[0].t < w[1].t, "{label}: landings out of order {w:?}");
    }
    for (k, l) in ev.landings.iter().enumerate() {
        let prev = ev.landings[..k]
            .iter()
            .rev()
            .find(|p| p.edge == l.edge)
            .map_or(f64::NEG_INFINITY, |p| p.t);
        let lifted = ev
            .uplifts
            .iter()
            .any(|u| u.edge == l.edge && u.t >= prev && u.t <= l.t)
            || ev.hops.iter().any(|h| h.t >= prev && h.t <= l.t)
            || (prev == f64::NEG_INFINITY && starts_lifted == Some(l.edge));
        assert!(
            lifted,
            "{label}: landing {l:?} without an uplift of its edge before it"
        );
    }
}

fn compare(label: &str, r: &Events, o: &Events, starts_lifted: Option<Edge>) {
    assert_invariants(&format!("{label} rapier"), r, starts_lifted);
    assert_invariants(&format!("{label} direct"), o, starts_lifted);
    eprintln!(
        "{label}: uplifts {} / {}, landings {} / {} (rapier / direct)",
        r.uplifts.len(),
        o.uplifts.len(),
        r.landings.len(),
        o.landings.len()
    );
    assert_eq!(r.uplifts.len(), o.uplifts.len(), "{label}: uplifts");
    assert_eq!(r.landings.len(), o.landings.len(), "{label}: landings");
    match (r.onset, o.onset) {
        (Some(a), Some(b)) => {
            eprintln!("{label}: onset {:.5} / {:.5} s", a.t, b.t);
            assert_eq!(a.edge, b.edge, "{label}: onset edge");
            assert!(
                (a.t - b.t).abs() < 2e-3,
                "{label}: onset {} vs {}",
                a.t,
                b.t
            );
        }
        (None, None) => {}
        (a, b) => panic!("{label}: onset {a:?} vs {b:?}"),
    }
    let worst = r
        .landings
        .iter()
        .zip(&o.landings)
        .map(|(a, b)| {
            assert_eq!(a.edge, b.edge, "{label}: landing edges {a:?} {b:?}");
            (a.t - b.t).abs()
        })
        .fold(0.0f64, f64::max);
    eprintln!(
        "{label}: worst landing time difference {:.3} ms",
        worst * 1e3
    );
    assert!(worst < 1e-3, "{label}: landing times differ by {worst} s");
}

fn both(m: &Mechanism, ground: &GroundMotion, init: InitialState, t_end: f64) -> (Events, Events) {
    let s = SimSettings::default();
    let r = sim::run(m, ground, &s, init, t_end, |_| {}).unwrap();
    let o = ode::simulate(
        m,
        ground,
        init,
        t_end,
        &OdeSettings {
            output_dt: s.dt,
            ..OdeSettings::default()
        },
    )
    .unwrap();
    (r.events, o.events)
}

#[test]
fn twodof_events_agree() {
    let m = Mechanism::twodof(&common::twodof());
    for a in [1.0, 3.0] {
        let g = GroundMotion::harmonic(a, 0.4, 0.0, 2.0);
        let (r, o) = both(&m, &g, InitialState::default(), 2.0);
        assert!(
            !o.landings.is_empty(),
            "the 2DOF model lands under {a} m/s^2"
        );
        compare(&format!("2DOF {a} m/s^2"), &r, &o, None);
    }
}

#[test]
fn housner_block_events_agree() {
    let b = BlockModel {
        name: "b".into(),
        g: 9.81,
        width: 1.0,
        height: 4.0,
        depth: 1.0,
        density: 2000.0,
    };
    let m = Mechanism::block(&b);
    let still = GroundMotion::pulse(0.0, 0.0, 0.0);
    let init = InitialState {
        theta: -0.5 * b.alpha(),
        ..InitialState::default()
    };
    let (r, o) = both(&m, &still, init, 5.0);
    assert!(o.landings.len() >= 5, "{:?}", o.landings);
    compare("Housner block", &r, &o, Some(Edge::Left));
}

#[test]
fn tank_events_agree_under_the_fe_protocol() {
    let m = common::tank_analogue(true);
    let (r, o) = both(
        &m,
        &GroundMotion::fe_protocol(1.0),
        InitialState::default(),
        5.0,
    );
    assert!(o.landings.len() >= 10, "{:?}", o.landings);
    compare("tank FE", &r, &o, None);
}

/// A real accelerogram (El Centro 1940 x 2, first 6 s, e = 0): the same landing sequence
/// (count and edges) in both engines up to the direct integration's predictability horizon
/// (`validate::landings::agreement`; here it is past 6 s), each landing within 2 ms.
/// Guards the lift-off chatter rule: before it, Rapier's soft contact letting go of the
/// heavy edge at 2.5323 s (a touch 66 us after the lift, at 2.5e-8 rad/s) counted as a
/// landing and shifted every later one.
///
/// Why 2 ms and not the FE protocol's 1 ms: Rapier's onsets come 0.04-0.13 ms after the
/// exact moment balance (its contact force is read from the step's impulses), and the
/// record has slow zero crossings of that balance, where a small lag moves the landing that
/// ends the uplift by more: at the first builds' dt 5e-5 s the onset at 5.655 s lagged
/// 0.44 ms and the landing at 5.765 s (2.2e-3 rad/s) came 1.02 ms early. Measured at the
/// default dt 1e-4 s with the dead-stop hold: all eleven landings within 0.08 ms.
#[test]
fn tank_landings_agree_under_el_centro() {
    let m = common::tank_analogue(true);
    let rec = common::el_centro(2.0);
    let a = tankrock::validate::landings::agreement(
        &m,
        &GroundMotion::record(rec),
        6.0,
        0.0,
        |_| (0.0, 6.0),
        &SimSettings::default(),
    )
    .unwrap();
    eprintln!(
        "El Centro x2: {} / {} landings (rapier / direct) to {:.3} s{}",
        a.rapier.len(),
        a.ode.len(),
        a.window_end.0,
        if a.window_end.1 {
            " (predictability horizon)"
        } else {
            ""
        }
    );
    assert!(a.ode.len() >= 8, "only {} landings compared", a.ode.len());
    assert_eq!(a.rapier.len(), a.ode.len(), "landings");
    for (r, o) in a.rapier.iter().zip(&a.ode) {
        eprintln!(
            "  rapier {:.5} s edge {}, direct {:.5} s edge {}",
            r.0, r.1, o.0, o.1
        );
        assert_eq!(r.1, o.1, "edge of the landing at {:.5} s", o.0);
        assert!(
            (r.0 - o.0).abs() < 2e-3,
            "landing {:.5} s vs {:.5} s",
            r.0,
            o.0
        );
    }
}

/// The same record at e = 0.7 to 3 s: rebound trains on either edge, each ended by the
/// impact law's rest rule and a hold. Guarded the warm start after a split step's tiny
/// remainder (when the world step was split at a landing): a 4e-8 s remainder at 2.3597 s
/// handed the next step 1225 times its impulse, the tank's right edge flew up at 0.018 rad/s
/// and landed at 2.559 s where the direct integration lands at 2.487 s (72 ms); now the
/// landing is resolved within one world step and no remainder exists. Tolerance 5 ms: the first
/// train's rest is reached at a different bounce (Rapier's 5th, the direct integration's
/// 6th), which moves the end of the hold by 1.1 ms; the next train inherits it and its
/// shorter flights spread it to 4.1 ms (measured) by its last bounce at 2.598 s.
#[test]
fn tank_rebound_trains_agree_under_el_centro() {
    let m = common::tank_analogue(true);
    let rec = common::el_centro(2.0);
    let a = tankrock::validate::landings::agreement(
        &m,
        &GroundMotion::record(rec),
        3.0,
        0.7,
        |_| (0.0, 3.0),
        &SimSettings::default(),
    )
    .unwrap();
    assert!(a.ode.len() >= 10, "only {} landings compared", a.ode.len());
    assert_eq!(a.rapier.len(), a.ode.len(), "landings");
    for (r, o) in a.rapier.iter().zip(&a.ode) {
        eprintln!(
            "  rapier {:.5} s edge {}, direct {:.5} s edge {}",
            r.0, r.1, o.0, o.1
        );
        assert_eq!(r.1, o.1, "edge of the landing at {:.5} s", o.0);
        assert!(
            (r.0 - o.0).abs() < 5e-3,
            "landing {:.5} s vs {:.5} s",
            r.0,
            o.0
        );
    }
}

/// A block under a pulse 20 % above its overturning threshold falls over at the same time
/// (10 ms) in both engines, and Rapier's threshold is the exact one to within three
/// bisection brackets (tankrock::validate::overturning).
#[test]
fn overturning_agrees_with_the_exact_threshold() {
    let b = BlockModel {
        name: "b".into(),
        g: 9.81,
        width: 1.0,
        height: 4.0,
        depth: 1.0,
        density: 2000.0,
    };
    let checks = tankrock::validate::overturning(&b, &[1.0], &SimSettings::default()).unwrap();
    for c in &checks {
        eprintln!(
            "{}: measured {:.6} expected {:.6} error {:.2e} (tolerance {:.1e})",
            c.name, c.measured, c.expected, c.error, c.tolerance
        );
    }
    assert_eq!(checks.len(), 2);
    assert!(checks.iter().all(|c| c.pass), "{checks:?}");
}
