//! Two horizontal components and the azimuth: the plane's engines take the ground motion's
//! component along the excitation axis, `a_1 cos(azimuth) - a_2 sin(azimuth)`.

mod common;

use std::f64::consts::FRAC_PI_2;
use std::path::Path;

use tankrock::excitation::{self, AccelUnit, GroundMotion, Motion};
use tankrock::run::{self, Engine, RunOptions};

fn record(name: &str, scale: f64) -> excitation::Record {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models/records")
        .join(name);
    excitation::read_record(&path, AccelUnit::MetresPerSecondSquared)
        .unwrap_or_else(|e| panic!("{e}"))
        .scaled(scale)
}

fn pair(scale: f64) -> GroundMotion {
    GroundMotion::record(record("elcentro-1940-180.AT2", scale))
        .with_horizontal_y(Motion::Record(record("elcentro-1940-270.AT2", scale)))
        .expect("two records")
}

/// The projection on the sample times of the records: at azimuth 0 the first component bit
/// for bit, at 90 degrees minus the second (to the rounding of cos(pi/2) = 6e-17 times the
/// first); the velocity the integral of the acceleration.
#[test]
fn the_excitation_axis_sees_the_projection() {
    let first = Motion::Record(record("elcentro-1940-180.AT2", 1.0));
    let second = Motion::Record(record("elcentro-1940-270.AT2", 1.0));
    let g0 = pair(1.0);
    let g90 = pair(1.0).with_azimuth(FRAC_PI_2).unwrap();
    let g30 = pair(1.0).with_azimuth(30f64.to_radians()).unwrap();
    let (s, c) = 30f64.to_radians().sin_cos();
    for k in 0..3999 {
        let t = 0.01 * k as f64 + 0.003;
        assert_eq!(g0.accel(t), first.accel(t), "azimuth 0 at {t} s");
        let e90 = -second.accel(t);
        assert!(
            (g90.accel(t) - e90).abs() <= 1e-15 * first.accel(t).abs().max(1e-300) + 1e-15,
            "azimuth 90 at {t} s: {} vs {e90}",
            g90.accel(t)
        );
        let e30 = first.accel(t) * c - second.accel(t) * s;
        assert!((g30.accel(t) - e30).abs() < 1e-12, "azimuth 30 at {t} s");
    }
    // The velocity is the exact integral of the (piecewise linear) acceleration: a central
    // difference over 1e-4 s inside a sample interval matches it to 1e-9 m/s^2.
    for t in [1.2345, 7.777, 21.0537] {
        let h = 1e-4;
        let dv = (g30.velocity(t + h) - g30.velocity(t - h)) / (2.0 * h);
        assert!(
            (dv - g30.accel(t)).abs() < 1e-9,
            "at {t} s: {dv} vs {}",
            g30.accel(t)
        );
    }
    // The peak along the axis is the largest at a sample time of either record.
    let sampled = (0..4000)
        .map(|k| g30.accel(0.01 * k as f64).abs())
        .fold(0.0, f64::max);
    assert!(
        (g30.peak() - sampled).abs() < 1e-12,
        "{} vs {sampled}",
        g30.peak()
    );
}

/// Circular shaking (two sines of one amplitude 90 degrees apart) has the same peak along
/// every direction, A; the closed form of the peak against the sampled sine at other phases.
#[test]
fn circular_shaking_is_the_same_along_every_direction() {
    let a = 2.0;
    for phase_deg in [90.0, 45.0, 0.0, -120.0] {
        let g = GroundMotion::harmonic(a, 0.4, 0.5, 4.0)
            .with_horizontal_y(
                Motion::harmonic(a, 0.4, 0.5, 4.0).with_phase(f64::to_radians(phase_deg)),
            )
            .unwrap();
        for az in [0.0, 20.0, 90.0, 135.0, 250.0] {
            let turned = g.clone().with_azimuth(f64::to_radians(az)).unwrap();
            let sampled = (0..40000)
                .map(|k| turned.accel(0.5 + 1e-4 * k as f64).abs())
                .fold(0.0, f64::max);
            assert!(
                (turned.peak() - sampled).abs() < 1e-5 * a,
                "phase {phase_deg}, azimuth {az}: closed form {} vs sampled {sampled}",
                turned.peak()
            );
            if phase_deg == 90.0 {
                assert!(
                    (turned.peak() - a).abs() < 1e-12,
                    "circular: {}",
                    turned.peak()
                );
            }
        }
    }
}

#[test]
fn a_second_component_of_another_kind_is_an_error() {
    let sine = GroundMotion::harmonic(1.0, 0.4, 0.0, 4.0);
    let e = sine
        .clone()
        .with_horizontal_y(Motion::Record(record("elcentro-1940-270.AT2", 1.0)))
        .unwrap_err();
    assert!(e.to_string().contains("sine beside a sine"), "{e}");
    let e = sine
        .with_horizontal_y(Motion::harmonic(1.0, 0.5, 0.0, 4.0))
        .unwrap_err();
    assert!(e.to_string().contains("period, start and duration"), "{e}");
    let e = pair(1.0).with_azimuth(f64::NAN).unwrap_err();
    assert!(e.to_string().contains("--azimuth"), "{e}");
}

/// The tank under El Centro x 2 with its two components turned by 90 degrees is the run of
/// the 270 component alone, mirrored (a_x = -a_270): onset on the other edge at the same
/// time, the uplifts of the two edges swapped. Both engines, to 6 s. Tolerances: the direct
/// integration differs only by the 6e-17 of cos(pi/2) times the 180 component (measured:
/// the same onset, uplifts within 1e-13; allowed 1e-9 s and 1e-9); Rapier computes a
/// mirrored scene in the same left-to-right order, not mirrored, so a mirrored run agrees to
/// its solver's round-off as the contact amplifies it (measured: onset 2.7 us apart, uplifts
/// 3e-6 and 9e-6; allowed a tenth of a step and 1e-4). A sign or axis error changes the
/// uplifts by tens of per cent.
#[test]
fn a_turned_pair_runs_as_its_projection() {
    let model = common::load("lng-51m.toml");
    for engine in [Engine::Ode, Engine::Rapier] {
        let opts = RunOptions {
            engine,
            end: 6.0,
            ..RunOptions::default()
        };
        let turned = pair(2.0).with_azimuth(FRAC_PI_2).unwrap();
        let alone = GroundMotion::record(record("elcentro-1940-270.AT2", 2.0));
        let a = run::run(&model, &turned, &opts, |_| {}).unwrap();
        let b = run::run(&model, &alone, &opts, |_| {}).unwrap();
        let (oa, ob) = (a.events.onset.unwrap(), b.events.onset.unwrap());
        assert_eq!(
            oa.edge,
            ob.edge.other(),
            "{engine:?}: the onset edge mirrors"
        );
        let (dt_tol, rel_tol) = match engine {
            Engine::Rapier => (0.1 * opts.sim.dt, 1e-4),
            _ => (1e-9, 1e-9),
        };
        assert!(
            (oa.t - ob.t).abs() < dt_tol,
            "{engine:?}: onset {} vs {}",
            oa.t,
            ob.t
        );
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs().max(1e-12);
        let (ra, rb) = (&a.report, &b.report);
        assert!(
            rel(ra.max_uplift_left, rb.max_uplift_right) < rel_tol
                && rel(ra.max_uplift_right, rb.max_uplift_left) < rel_tol,
            "{engine:?}: uplifts {} / {} m against {} / {} m mirrored",
            ra.max_uplift_left,
            ra.max_uplift_right,
            rb.max_uplift_right,
            rb.max_uplift_left
        );
        assert_eq!(
            a.events.landings.len(),
            b.events.landings.len(),
            "{engine:?}: landings"
        );
    }
}

/// The sweep's `azimuth` axis over a record pair: at 0 the rows' results are the single
/// record's, bit for bit; at 90 degrees the 270 component's mirrored (the direct
/// integration: the same numbers to 1e-9, edges swapped).
#[test]
fn a_sweep_turns_the_pair() {
    use tankrock::sweep::{self, Axis, MotionTemplate, Param};
    let model = common::load("lng-51m.toml");
    let base = RunOptions {
        engine: Engine::Ode,
        ..RunOptions::default()
    };
    let sweep_rows = |template: &MotionTemplate, axes: &[Axis]| {
        let n = axes.iter().map(|a| a.values.len()).product();
        let all: Vec<usize> = (0..n).collect();
        sweep::run_cases(&model, template, &base, axes, &all, 1, 1, &|_, _| {}).unwrap()
    };
    let scale = Axis {
        param: Param::Scale,
        values: vec![2.0],
    };
    let turned = sweep_rows(
        &MotionTemplate::RecordPair(
            record("elcentro-1940-180.AT2", 1.0),
            record("elcentro-1940-270.AT2", 1.0),
        ),
        &[
            scale.clone(),
            Axis {
                param: Param::Azimuth,
                values: vec![0.0, 90.0],
            },
        ],
    );
    let first = sweep_rows(
        &MotionTemplate::Record(record("elcentro-1940-180.AT2", 1.0)),
        std::slice::from_ref(&scale),
    );
    let second = sweep_rows(
        &MotionTemplate::Record(record("elcentro-1940-270.AT2", 1.0)),
        std::slice::from_ref(&scale),
    );
    // case,scale,azimuth,rocked,onset_s,onset_edge,landings,hops,uplift_left,uplift_right,...
    let cells = |row: &str, skip: usize| -> Vec<String> {
        row.split(',').skip(skip).map(str::to_string).collect()
    };
    assert_eq!(
        cells(&turned[0], 3),
        cells(&first[0], 2),
        "azimuth 0 is the first record alone"
    );
    let (t, s) = (cells(&turned[1], 3), cells(&second[0], 2));
    let num = |v: &str| v.parse::<f64>().unwrap();
    assert!(
        (num(&t[1]) - num(&s[1])).abs() < 1e-9,
        "onset {} vs {}",
        t[1],
        s[1]
    );
    assert_ne!(t[2], s[2], "the onset edge mirrors");
    assert_eq!(t[3], s[3], "landings");
    for (a, b) in [(5, 6), (6, 5)] {
        let (x, y) = (num(&t[a]), num(&s[b]));
        assert!((x - y).abs() < 1e-9 * y, "uplift {x} vs mirrored {y}");
    }
}
