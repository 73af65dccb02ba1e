//! The paper's tank in Rapier: the anchored bulging oscillator against the exact SDOF growth,
//! reciprocal uplift under the FE protocol, the analogue against its direct integration.

mod common;

use tankrock::excitation::GroundMotion;
use tankrock::magnification::Sdof;
use tankrock::mechanism::{InitialState, Mechanism};
use tankrock::ode::{self, OdeSettings};
use tankrock::sim::{self, SimSettings};

fn analogue(pivot_load: bool) -> Mechanism {
    common::tank_analogue(pivot_load)
}

/// With the tank anchored, the bulging mass on its spring is the SDOF oscillator of Fig. 9:
/// its peak absolute acceleration after each of 10 resonant cycles must match the exact
/// closed form within 1 %.
///
/// Why 1 % is honest: the explicit spring force in a symplectic Euler step has a period error
/// of (w dt)^2 / 24 = 2.5e-8 and no numerical damping, so the growth is reproduced to far
/// better than 1 %; the peak is sampled every dt = 1e-4 s, which misses it by at most
/// (w dt)^2 / 2 = 1.2e-6 relative. Rapier's own implicit motor spring loses ~10 % over 10
/// cycles, and a damping ratio off by 0.1 % (absolute) moves S(10) by 1.5 %.
#[test]
fn anchored_tank_reproduces_sdof_growth() {
    let m = analogue(true);
    let ground = GroundMotion::harmonic(1.0, 0.4, 0.0, 4.0);
    let s = SimSettings {
        anchored: true,
        ..SimSettings::default()
    };
    let r = sim::run(&m, &ground, &s, InitialState::default(), 4.0, |_| {}).unwrap();
    let exact = Sdof::new(0.4, 0.01, 0.4).unwrap().growth(10);
    let mut peak: f64 = 0.0;
    let mut worst: f64 = 0.0;
    let mut k = 0;
    for n in 1..=10 {
        while k < r.series.len() && r.series.t[k] <= n as f64 * 0.4 + 1e-9 {
            peak = peak.max(r.series.bulging_abs_accel[k].abs());
            k += 1;
        }
        let rel = (peak - exact[n - 1]).abs() / exact[n - 1];
        worst = worst.max(rel);
        assert!(
            rel < 0.01,
            "cycle {n}: Rapier S = {peak:.5}, exact S = {:.5}, error {:.3} %",
            exact[n - 1],
            100.0 * rel
        );
    }
    eprintln!(
        "anchored SDOF growth: worst error {:.4} % over 10 cycles",
        100.0 * worst
    );
}

/// Under the paper's FE protocol (1 s gravity ramp, then 4 s of a 0.4 s, 1.0 m/s^2 sine) the
/// tank rocks on alternate edges: both edges lift, by similar amounts, and they take turns
/// (the FE result: "the left and right bottom edge uplifts reciprocally").
///
/// Criterion: each edge lifts more than 5 mm (the direct integration gives 19.6 / 19.4 mm),
/// the larger maximum is within a factor 1.5 of the smaller, and the pivot changes side at
/// least 8 times in the 3 s of rocking.
#[test]
fn uplift_is_reciprocal_under_the_fe_protocol() {
    let m = analogue(true);
    let ground = GroundMotion::fe_protocol(1.0);
    let s = SimSettings::default();
    let r = sim::run(&m, &ground, &s, InitialState::default(), 5.0, |_| {}).unwrap();
    let ev = &r.events;
    let l = r.series.uplift_left.iter().fold(0.0f64, |a, b| a.max(*b));
    let rr = r.series.uplift_right.iter().fold(0.0f64, |a, b| a.max(*b));
    let switches = ev
        .uplifts
        .windows(2)
        .filter(|w| w[0].edge != w[1].edge)
        .count();
    eprintln!(
        "max uplift left {:.3} mm, right {:.3} mm, {} uplifts, {} side changes",
        l * 1e3,
        rr * 1e3,
        ev.uplifts.len(),
        switches
    );
    assert!(l > 5e-3 && rr > 5e-3, "left {l:.4} m, right {rr:.4} m");
    assert!(
        l.max(rr) < 1.5 * l.min(rr),
        "left {l:.4} m vs right {rr:.4} m"
    );
    assert!(switches >= 8, "only {switches} side changes");
    assert!(
        ev.hops.is_empty(),
        "hops with the pivot load: {:?}",
        ev.hops
    );
}

/// The largest lift of each uplift, from the event model: from an uplift of an edge to that
/// edge's next landing (or the end), in order: (uplift time, edge, peak uplift in m).
fn uplift_peaks(
    s: &tankrock::probe::Series,
    ev: &tankrock::events::Events,
) -> Vec<(f64, char, f64)> {
    use tankrock::probe::Edge;
    ev.uplifts
        .iter()
        .map(|u| {
            let end = ev
                .landings
                .iter()
                .find(|l| l.edge == u.edge && l.t > u.t)
                .map_or(f64::INFINITY, |l| l.t);
            let lift = match u.edge {
                Edge::Left => &s.uplift_left,
                Edge::Right => &s.uplift_right,
            };
            let peak =
                s.t.iter()
                    .zip(lift)
                    .filter(|(t, _)| **t >= u.t && **t <= end)
                    .fold(0.0f64, |a, (_, y)| a.max(*y));
            let c = if u.edge == Edge::Left { 'L' } else { 'R' };
            (u.t, c, peak)
        })
        .collect()
}

/// The Rapier tank analogue against the direct integration of the same analogue under the FE
/// protocol, uplift by uplift over the whole run: the same uplifts (edges, start within 1 ms)
/// and every peak uplift within 1 % (0.26 mm at the first, 17-20 mm later).
///
/// Why 1 % is honest: both engines integrate the same equations between landings (measured
/// 0.05 %) and the landings follow the same impact law (the tank's are dead stops, Housner
/// ratio -0.25); what is left is Rapier's soft contact (the resting penetration under the
/// pivot load, ~1.5 um against 20 mm of uplift) and its first-order step. With Rapier's own
/// solver resolving the landings the later peaks scattered by 20 % (its effective restitution
/// of a few per cent), which this test would catch.
#[test]
fn rapier_tank_agrees_with_direct_integration_uplift_by_uplift() {
    let m = analogue(true);
    let ground = GroundMotion::fe_protocol(1.0);
    let s = SimSettings::default();
    let r = sim::run(&m, &ground, &s, InitialState::default(), 5.0, |_| {}).unwrap();
    let o = ode::simulate(
        &m,
        &ground,
        InitialState::default(),
        5.0,
        &OdeSettings {
            output_dt: s.dt,
            ..OdeSettings::default()
        },
    )
    .unwrap();
    let pr = uplift_peaks(&r.series, &r.events);
    let po = uplift_peaks(&o.series, &o.events);
    assert_eq!(pr.len(), po.len(), "uplifts: rapier {pr:?}, ode {po:?}");
    assert!(pr.len() >= 10, "{pr:?}");
    for (k, ((tr, er, ur), (to, eo, uo))) in pr.iter().zip(&po).enumerate() {
        eprintln!(
            "uplift {}: rapier {er} {:.6} mm from {tr:.4} s, ode {eo} {:.6} mm from {to:.4} s",
            k + 1,
            ur * 1e3,
            uo * 1e3
        );
        assert_eq!(er, eo, "uplift {}: edges differ", k + 1);
        assert!(
            (tr - to).abs() < 1e-3,
            "uplift {}: starts at {tr:.4} s vs {to:.4} s",
            k + 1
        );
        assert!(
            (ur - uo).abs() < 0.01 * uo,
            "uplift {}: rapier {ur:.6} m, ode {uo:.6} m",
            k + 1
        );
    }
}

/// Without the pivot load the analogue's base shear exceeds friction (mu = 1) times the weight it
/// carries (only shell, bottom and rocking fluid weigh on it), so the Rapier tank slides
/// instead of rocking, and the direct integration (whose contacts stick) stops with a named
/// error when the shear exceeds the friction. This is why the pivot load is on by default.
#[test]
fn without_pivot_load_the_tank_slides() {
    let m = analogue(false);
    let ground = GroundMotion::fe_protocol(1.0);
    // A physical friction coefficient (the default 10 mirrors the FE model's no-slip constraint).
    let s = SimSettings {
        friction: 1.0,
        ..SimSettings::default()
    };
    let r = sim::run(&m, &ground, &s, InitialState::default(), 5.0, |_| {}).unwrap();
    let o = ode::simulate(
        &m,
        &ground,
        InitialState::default(),
        5.0,
        &OdeSettings {
            law: tankrock::impact::Law {
                restitution: 0.0,
                friction: 1.0,
            },
            ..OdeSettings::default()
        },
    );
    eprintln!("no pivot load: slip {:.2} mm, ode {o:?}", r.max_slip * 1e3);
    assert!(r.max_slip > 2e-3, "slip {:.4} m", r.max_slip);
    assert!(
        matches!(o, Err(ode::OdeError::Slides { .. })),
        "the direct integration must report the slide"
    );
    let with = sim::run(
        &analogue(true),
        &ground,
        &s,
        InitialState::default(),
        5.0,
        |_| {},
    )
    .unwrap();
    assert!(
        with.max_slip < 2e-3,
        "with the pivot load the slip is {:.4} m",
        with.max_slip
    );
}
