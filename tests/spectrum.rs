//! Response spectra: the Nigam-Jennings recursion against closed forms and a fine-step
//! integrator.

use std::f64::consts::PI;
use std::path::Path;

use tankrock::excitation::{self, Record};
use tankrock::magnification::nigam_jennings;
use tankrock::spectrum;

fn record(dt: f64, accel: Vec<f64>) -> Record {
    Record {
        source: "test".into(),
        times: (0..accel.len()).map(|i| i as f64 * dt).collect(),
        accel,
    }
}

/// A long sine at the oscillator's period: the absolute-acceleration spectrum tends to the
/// steady-state resonant amplification sqrt(1 + 4h^2) / (2h). After 300 cycles the transient
/// has decayed by exp(-2 pi h 300) < 1e-8 (h >= 1 %), and the sampled sine (200 samples a
/// period, linear in between) differs from the true one by (2 pi / 200)^2 / 8 = 1.2e-4, so
/// 0.1 % is an honest bound.
#[test]
fn sine_at_resonance_gives_the_steady_state_amplification() {
    let t = 0.4;
    let dt = t / 200.0;
    for h in [0.01, 0.05] {
        let n = 300 * 200;
        let a: Vec<f64> = (0..=n)
            .map(|i| (2.0 * PI * i as f64 * dt / t).sin())
            .collect();
        let o = spectrum::ordinate(&record(dt, a), t, h).unwrap();
        let expected = (1.0 + 4.0 * h * h).sqrt() / (2.0 * h);
        let rel = (o.sa_abs - expected).abs() / expected;
        eprintln!(
            "h {h}: sa_abs {:.5}, steady state {expected:.5}, {:.4} %",
            o.sa_abs,
            100.0 * rel
        );
        assert!(
            rel < 1e-3,
            "h {h}: sa_abs {:.5}, expected {expected:.5} ({:.3} %)",
            o.sa_abs,
            100.0 * rel
        );
        // Pseudo-acceleration: w^2 sd, steady state 1 / (2h) for the relative displacement.
        let psa_expected = 1.0 / (2.0 * h);
        assert!(
            (o.psa - psa_expected).abs() / psa_expected < 1e-3,
            "h {h}: psa {}",
            o.psa
        );
    }
}

/// A single short pulse (one sample of height a0, a triangle of area a0 dt) is an impulse
/// I = a0 dt: x(t) = -(I / wd) exp(-h w t) sin(wd t), whose peak is at tan(wd t*) = wd / (h w).
/// With dt = T / 2000 the triangle's finite width changes the peak by O((w dt)^2) = 1e-5:
/// 0.05 % is honest.
#[test]
fn single_impulse_matches_the_impulse_response() {
    let t = 1.0;
    let h = 0.05;
    let dt = t / 2000.0;
    let mut a = vec![0.0; 4000];
    a[10] = 3.0;
    let o = spectrum::ordinate(&record(dt, a), t, h).unwrap();
    let w = 2.0 * PI / t;
    let wd = w * (1.0f64 - h * h).sqrt();
    let imp = 3.0 * dt;
    let ts = (wd / (h * w)).atan() / wd;
    let sd = imp / wd * (-h * w * ts).exp() * (wd * ts).sin();
    let rel = (o.sd - sd).abs() / sd;
    eprintln!(
        "impulse: sd {:.6e}, closed form {sd:.6e}, {:.4} %",
        o.sd,
        100.0 * rel
    );
    assert!(
        rel < 5e-4,
        "sd {:.6e}, closed form {sd:.6e} ({:.3} %)",
        o.sd,
        100.0 * rel
    );
}

/// The spectrum's ordinate (the recursion on its own refined step, at least 100 steps a
/// period, plus free vibration after the record) against classical RK4 with the record
/// linearly interpolated and a step of dt/40 on El Centro 1940, for short and long periods,
/// and the bare recursion on RK4's own fine input. Within 0.5 %: RK4's own error at that step
/// is below 1e-6; the ordinate samples its peak at >= 100 steps a period, missing it by at most
/// (pi/100)^2/2 = 5e-4.
#[test]
fn nigam_jennings_matches_a_fine_step_integrator_on_el_centro() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/records/elcentro-1940-180.AT2");
    let rec = excitation::read_at2(&path).unwrap();
    let dt = rec.uniform_dt().unwrap();
    for (period, h) in [(0.1, 0.05), (0.4, 0.01), (1.0, 0.05), (3.0, 0.02)] {
        let sub = 40;
        let hstep = dt / sub as f64;
        // Fine input for both methods.
        let mut fine = Vec::new();
        for i in 0..rec.accel.len() - 1 {
            for j in 0..sub {
                let f = j as f64 / sub as f64;
                fine.push(rec.accel[i] + f * (rec.accel[i + 1] - rec.accel[i]));
            }
        }
        fine.push(*rec.accel.last().unwrap());
        let nj = nigam_jennings(&fine, hstep, period, h);
        let nj_peak = nj.iter().fold(0.0f64, |m, (_, a)| m.max(a.abs()));
        let w = 2.0 * PI / period;
        let acc = |k: usize, f: f64| -> f64 {
            let a0 = fine[k.min(fine.len() - 1)];
            let a1 = fine[(k + 1).min(fine.len() - 1)];
            a0 + f * (a1 - a0)
        };
        let deriv = |x: f64, v: f64, ag: f64| (v, -ag - 2.0 * h * w * v - w * w * x);
        let (mut x, mut v) = (0.0f64, 0.0f64);
        let mut peak = 0.0f64;
        for k in 0..fine.len() - 1 {
            let (k1x, k1v) = deriv(x, v, acc(k, 0.0));
            let (k2x, k2v) = deriv(x + 0.5 * hstep * k1x, v + 0.5 * hstep * k1v, acc(k, 0.5));
            let (k3x, k3v) = deriv(x + 0.5 * hstep * k2x, v + 0.5 * hstep * k2v, acc(k, 0.5));
            let (k4x, k4v) = deriv(x + hstep * k3x, v + hstep * k3v, acc(k, 1.0));
            x += hstep / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += hstep / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            peak = peak.max((w * w * x + 2.0 * h * w * v).abs());
        }
        let rel = (nj_peak - peak).abs() / peak;
        let ord = spectrum::ordinate(&rec, period, h).unwrap().sa_abs;
        let rel_ord = (ord - peak).abs() / peak;
        eprintln!(
            "T {period} h {h}: recursion {nj_peak:.5}, ordinate {ord:.5}, RK4 {peak:.5}: {:.4} % / {:.4} %",
            100.0 * rel,
            100.0 * rel_ord
        );
        assert!(
            rel < 5e-3,
            "T {period} h {h}: recursion {nj_peak:.5}, RK4 {peak:.5}"
        );
        assert!(
            rel_ord < 5e-3,
            "T {period} h {h}: ordinate {ord:.5}, RK4 {peak:.5}"
        );
    }
}
