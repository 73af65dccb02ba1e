//! The zero-phase Butterworth low-pass against its analytic magnitude response.

use std::f64::consts::PI;

use tankrock::signal::Butterworth;

/// A sine through `filtfilt` comes out scaled by |H(f)|^2 (forward and backward) and
/// unshifted. Measured in the middle third of a long record, away from the edges.
///
/// Tolerance 1e-4 of the input amplitude: the steady-state response of a linear filter to a
/// sine is exact, and the transients of the padded ends have decayed (exp(-2 pi fc t) over
/// many time constants) in the middle third; what is left is rounding.
#[test]
fn filtfilt_matches_the_analytic_magnitude_and_has_no_phase_lag() {
    let fs = 10_000.0;
    for (order, fc) in [(4, 3.0f64), (2, 3.0), (4, 10.0), (3, 5.0)] {
        let filter = Butterworth::lowpass(order, fc, fs).unwrap();
        for f in [0.5f64, 1.0, 2.0, 3.0, 4.0, 6.0, 10.0] {
            let n = (40.0 * fs / f.min(fc)) as usize;
            let x: Vec<f64> = (0..n)
                .map(|i| (2.0 * PI * f * i as f64 / fs).sin())
                .collect();
            let y = filter.filtfilt(&x);
            let expected = filter.magnitude(f).powi(2);
            // Least-squares fit of y = a sin + b cos over the middle third.
            let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for (i, yi) in y.iter().enumerate().take(2 * n / 3).skip(n / 3) {
                let ph = 2.0 * PI * f * i as f64 / fs;
                let (s, c) = ph.sin_cos();
                ss += s * s;
                sc += s * c;
                cc += c * c;
                ys += yi * s;
                yc += yi * c;
            }
            let det = ss * cc - sc * sc;
            let a = (ys * cc - yc * sc) / det;
            let b = (yc * ss - ys * sc) / det;
            assert!(
                (a - expected).abs() < 1e-4 && b.abs() < 1e-4,
                "order {order}, fc {fc} Hz, f {f} Hz: gain {a:.6} (expected {expected:.6}), quadrature {b:.2e}"
            );
        }
        // At the cut-off the zero-phase gain is exactly 1/2 (|H|^2 = 1/2 per pass... squared).
        assert!((filter.magnitude(fc).powi(2) - 0.5).abs() < 1e-12);
    }
}
