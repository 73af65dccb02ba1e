//! The Rapier build of the paper's 2DOF model against the direct integration of its equations
//! of motion (Eq. 2-3), up to the first landing.

mod common;

use tankrock::excitation::GroundMotion;
use tankrock::mechanism::{InitialState, Mechanism};
use tankrock::ode::{self, OdeSettings};
use tankrock::sim::{self, SimSettings};

/// Rotation and spring displacement agree within 0.5 % of their peak values over the interval
/// up to the first landing, with Rapier at its default settings.
///
/// Why 0.5 % is honest: the 2DOF model is a genuine rigid mechanism, so the only differences
/// are numerical — Rapier's symplectic Euler step (second-order positions, measured 0.004 % of
/// peak for x_1 at dt = 1.25e-4 s), its soft contact (the flat block tilts on it by about
/// 1e-7 rad, 0.02 % of the peak rotation) and the moment the soft contact lets go, which
/// shifts the uplift by a fraction of a step. A wrong mass, lever arm, sign or a missing term
/// in either model shows as percent-level errors (a 1 % error in k alone gives ~1 %).
#[test]
fn rapier_2dof_agrees_with_direct_integration_until_first_landing() {
    let m = Mechanism::twodof(&common::twodof());
    // 1.5 m/s^2 at the spring-mass period: OM beats RM in the third cycle.
    let ground = GroundMotion::harmonic(1.5, 0.4, 0.0, 3.0);
    let s = SimSettings::default();
    let r = sim::run(&m, &ground, &s, InitialState::default(), 2.0, |_| {}).unwrap();
    let o = ode::simulate(
        &m,
        &ground,
        InitialState::default(),
        2.0,
        &OdeSettings {
            output_dt: s.dt,
            ..OdeSettings::default()
        },
    )
    .unwrap();
    let onset = o
        .events
        .onset
        .expect("the 2DOF model rocks under 1.5 m/s^2");
    let landing = o.events.landings.first().expect("a first landing").t;
    assert!(landing > onset.t);
    let n = o.series.len().min(r.series.len());
    let (mut e_th, mut e_x, mut p_th, mut p_x) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 0..n {
        if o.series.t[k] > landing {
            break;
        }
        assert!(
            (o.series.t[k] - r.series.t[k]).abs() < 1e-9,
            "time grids differ"
        );
        e_th = e_th.max((r.series.theta[k] - o.series.theta[k]).abs());
        e_x = e_x.max((r.series.bulging_disp[k] - o.series.bulging_disp[k]).abs());
        p_th = p_th.max(o.series.theta[k].abs());
        p_x = p_x.max(o.series.bulging_disp[k].abs());
    }
    eprintln!(
        "onset {:.4} s, first landing {:.4} s: rotation error {:.3e} of peak {:.3e} ({:.3} %), x1 error {:.3e} of peak {:.3e} ({:.3} %)",
        onset.t, landing, e_th, p_th, 100.0 * e_th / p_th, e_x, p_x, 100.0 * e_x / p_x
    );
    assert!(
        e_th <= 5e-3 * p_th,
        "rotation: error {e_th:.3e} > 0.5 % of peak {p_th:.3e}"
    );
    assert!(
        e_x <= 5e-3 * p_x,
        "spring displacement: error {e_x:.3e} > 0.5 % of peak {p_x:.3e}"
    );
}

/// The ground-frame build (fixed foundation, pseudo-forces) and the inertial-frame build
/// (kinematic foundation moving with the ground) describe the same motion when every part
/// feels the ground acceleration, as in the 2DOF model.
///
/// Tolerance 1 % of the peak up to the first landing: both builds carry the errors of the
/// test above (0.5 %) plus, in the inertial frame, the foundation's velocity being set once
/// per step (the contact transmits the ground acceleration through friction, with the
/// compliance of the soft contact).
#[test]
fn ground_and_inertial_frames_agree() {
    let m = Mechanism::twodof(&common::twodof());
    let ground = GroundMotion::harmonic(1.5, 0.4, 0.0, 3.0);
    let mut s = SimSettings::default();
    let g = sim::run(&m, &ground, &s, InitialState::default(), 1.5, |_| {}).unwrap();
    s.frame = sim::Frame::Inertial;
    let i = sim::run(&m, &ground, &s, InitialState::default(), 1.5, |_| {}).unwrap();
    let ev = &g.events;
    let end = ev.landings.first().map_or(1.5, |l| l.t);
    assert!(
        ev.onset.is_some(),
        "the 2DOF model rocks in the ground frame"
    );
    let (mut e_th, mut e_x, mut p_th, mut p_x) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 0..g.series.len().min(i.series.len()) {
        if g.series.t[k] > end {
            break;
        }
        e_th = e_th.max((g.series.theta[k] - i.series.theta[k]).abs());
        e_x = e_x.max((g.series.bulging_disp[k] - i.series.bulging_disp[k]).abs());
        p_th = p_th.max(g.series.theta[k].abs());
        p_x = p_x.max(g.series.bulging_disp[k].abs());
    }
    eprintln!(
        "frames up to {end:.4} s: rotation {:.3} % of peak, x1 {:.3} % of peak",
        100.0 * e_th / p_th,
        100.0 * e_x / p_x
    );
    assert!(
        e_th <= 1e-2 * p_th,
        "rotation differs by {e_th:.3e} (peak {p_th:.3e})"
    );
    assert!(
        e_x <= 1e-2 * p_x,
        "x1 differs by {e_x:.3e} (peak {p_x:.3e})"
    );
}
