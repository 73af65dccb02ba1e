//! Magnification growth (paper Fig. 9) against an independent integration of the SDOF
//! oscillator and against its steady-state limit.

use tankrock::magnification::Sdof;

/// Classical RK4 on `x'' + 2 h w x' + w^2 x = -sin(W t)` from rest with a fine fixed step,
/// written here independently of the closed form; returns `S(n)` sampled at every step.
fn rk4_growth(period: f64, h: f64, td: f64, cycles: usize, steps_per_cycle: usize) -> Vec<f64> {
    let w = 2.0 * std::f64::consts::PI / period;
    let bw = 2.0 * std::f64::consts::PI / td;
    let f = |t: f64, x: f64, v: f64| -> (f64, f64) {
        (v, -(bw * t).sin() - 2.0 * h * w * v - w * w * x)
    };
    let dt = td / steps_per_cycle as f64;
    let (mut x, mut v) = (0.0_f64, 0.0_f64);
    let mut peak: f64 = 0.0;
    let mut out = Vec::new();
    for n in 0..cycles {
        for k in 0..steps_per_cycle {
            let t = (n * steps_per_cycle + k) as f64 * dt;
            let (k1x, k1v) = f(t, x, v);
            let (k2x, k2v) = f(t + dt / 2.0, x + dt / 2.0 * k1x, v + dt / 2.0 * k1v);
            let (k3x, k3v) = f(t + dt / 2.0, x + dt / 2.0 * k2x, v + dt / 2.0 * k2v);
            let (k4x, k4v) = f(t + dt, x + dt * k3x, v + dt * k3v);
            x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            peak = peak.max((w * w * x + 2.0 * h * w * v).abs());
        }
        out.push(peak);
    }
    out
}

/// Tolerance 1e-6 relative: RK4 at 20 000 steps per cycle has a global error near 1e-12 of the
/// response, and sampling the peak at a step of T/20 000 misses it by at most
/// (2 pi / 20 000)^2 / 2 = 5e-8 relative. The closed form must agree to well inside that.
#[test]
fn growth_matches_independent_integration() {
    for (t, h, td) in [
        (0.4, 0.01, 0.4),
        (0.4, 0.05, 0.4),
        (0.4, 0.01, 0.3),
        (1.0, 0.02, 1.2),
    ] {
        let exact = Sdof::new(t, h, td).unwrap().growth(10);
        let rk4 = rk4_growth(t, h, td, 10, 20_000);
        for (n, (a, b)) in exact.iter().zip(&rk4).enumerate() {
            let rel = (a - b).abs() / b;
            assert!(
                rel < 1e-6,
                "T {t} h {h} Td {td} cycle {}: closed form {a:.9}, RK4 {b:.9}, rel {rel:.2e}",
                n + 1
            );
        }
    }
}

/// At resonance the growth tends to the steady amplitude sqrt(1 + 4 h^2) / (2 h) (about
/// 1/(2h) = 50 for h = 1 %). After 300 cycles the transient has decayed by
/// exp(-2 pi h 300) <= 6.5e-9, so the peak must be within 1e-6 of the limit.
#[test]
fn growth_tends_to_steady_state_at_resonance() {
    for h in [0.01, 0.02, 0.05] {
        let sdof = Sdof::new(0.4, h, 0.4).unwrap();
        let g = sdof.growth(300);
        let limit = (1.0 + 4.0 * h * h).sqrt() / (2.0 * h);
        assert!((sdof.steady_state() - limit).abs() < 1e-12 * limit);
        let last = *g.last().unwrap();
        assert!(
            (last - limit).abs() < 1e-6 * limit,
            "h {h}: S(300) = {last:.9}, steady state {limit:.9}"
        );
    }
}

/// Undamped resonance grows without bound, by pi per cycle on the envelope
/// (x = t cos(wt) / (2w) - ...): S(n) ~ pi n for large n.
#[test]
fn undamped_resonance_grows_linearly() {
    let g = Sdof::new(0.4, 0.0, 0.4).unwrap().growth(50);
    let per_cycle = (g[49] - g[39]) / 10.0;
    assert!(
        (per_cycle - std::f64::consts::PI).abs() < 1e-3,
        "growth per cycle {per_cycle}, expected pi"
    );
}
