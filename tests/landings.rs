//! The landing grid: Rapier's landings against Newton's impact law at the rim points, for
//! uniform blocks of every aspect ratio and restitution, the flat drop, the 2DOF model and the
//! tank analogue against the direct integration (`tankrock validate landings`). The
//! tolerances and their reasons are the constants of `tankrock::validate::landings`:
//! - blocks at e = 0: |omega+/omega- - law| <= 0.005, no hop above 0.1 mm, a squat block's
//!   dead stop leaves it within 1e-5 rad of flat;
//! - blocks at e > 0 and flat drops: |ratio - law| <= 0.02;
//! - the 2DOF model under 3.0 and 1.0 m/s^2 sines of 0.4 s (first 2 s): the same number of
//!   landings as the direct integration, each within 1 % in time and 2 % of |omega-| in
//!   omega+;
//! - the tank under the FE protocol at e = 0, 0.3, 0.7: the same landings (edges, times within
//!   10 ms) as the direct integration over the first 2 s of rocking (or to the reference's
//!   predictability horizon), mean omega+/omega- within 0.05 of the law's.
//!
//! The references are independent of the engine under test: the law's closed form for
//! uniform blocks, `e` for the flat drop, the direct integrator for the mechanisms.

mod common;

use tankrock::excitation::GroundMotion;
use tankrock::mechanism::Mechanism;
use tankrock::sim::SimSettings;
use tankrock::validate::landings::{self, GridRow};

fn assert_rows(rows: &[GridRow]) {
    for r in rows {
        let c = &r.check;
        eprintln!(
            "{}: measured {:.6} law {:.6} error {:.2e} (tolerance {:.1e}){}",
            c.name,
            c.measured,
            c.expected,
            c.error,
            c.tolerance,
            if c.pass { "" } else { "  FAIL" }
        );
    }
    let failed: Vec<String> = rows
        .iter()
        .filter(|r| !r.check.pass)
        .map(|r| {
            format!(
                "{}: measured {:.6}, law {:.6}, error {:.3e} > {:.1e}",
                r.check.name, r.check.measured, r.check.expected, r.check.error, r.check.tolerance
            )
        })
        .collect();
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

#[test]
fn blocks_over_every_aspect_ratio_and_restitution() {
    let rows = landings::block_rows(
        &landings::GRID_ALPHAS,
        &landings::GRID_RESTITUTIONS,
        &SimSettings::default(),
        false,
    )
    .unwrap();
    // 12 aspect angles x 5 restitutions, plus the e = 0 settled / dead-stop and hop rows.
    assert_eq!(rows.len(), 12 * 5 + 12 * 2);
    assert_rows(&rows);
}

#[test]
fn flat_drop_rebounds_at_the_set_restitution() {
    let rows =
        landings::flat_drop_rows(&landings::GRID_RESTITUTIONS, &SimSettings::default(), false)
            .unwrap();
    assert_eq!(rows.len(), 4);
    assert_rows(&rows);
}

#[test]
fn twodof_landings_follow_the_direct_integration() {
    let m = Mechanism::twodof(&common::twodof());
    for a in [3.0, 1.0] {
        let g = GroundMotion::harmonic(a, 0.4, 0.0, 2.0);
        let agr =
            landings::agreement(&m, &g, 2.0, 0.0, |_| (0.0, 2.0), &SimSettings::default()).unwrap();
        assert!(
            !agr.rapier.is_empty(),
            "the 2DOF model lands under {a} m/s^2"
        );
        assert_rows(&landings::twodof_rows(&format!("2DOF {a} m/s^2"), &agr));
    }
}

#[test]
fn tank_landings_follow_the_direct_integration_and_the_law() {
    let m = common::tank_analogue(true);
    for e in [0.0, 0.3, 0.7] {
        let window = |ev: &tankrock::events::Events| {
            let t0 = ev.onset.map_or(0.0, |o| o.t);
            (t0, t0 + 2.0)
        };
        let agr = landings::agreement(
            &m,
            &GroundMotion::fe_protocol(1.0),
            5.0,
            e,
            window,
            &SimSettings::default(),
        )
        .unwrap();
        // At least 1.5 s of the 2 s are predictable at every e (measured: all of it at 0 and
        // 0.3, 1.81 s at 0.7).
        let t0 = agr.ode.first().map_or(0.0, |l| l.0);
        assert!(
            agr.window_end.0 - t0 > 1.5,
            "e {e}: window {:?}",
            agr.window_end
        );
        assert_rows(&landings::tank_rows(&format!("tank FE e {e}"), &agr));
    }
}
