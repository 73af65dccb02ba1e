//! Signal processing: zero-phase Butterworth low-pass filter and peaks between events.
//!
//! The paper passes the FE angular acceleration "through a 3 Hz low-pass filter"; the usual
//! reading is a zero-phase Butterworth filter: the filter designed by the bilinear transform
//! (with pre-warping) as cascaded second-order sections, run forward and backward
//! (`filtfilt`), so the magnitude response is `|H(f)|^2 = 1 / (1 + (f_w / f_c)^(2n))` at the
//! pre-warped frequency and there is no phase lag. The ends are padded by odd reflection over
//! three time constants to limit edge transients, and each pass starts from the steady state
//! of its first value (as scipy's `filtfilt` does). The reflection's centre is the level of
//! the signal at that end, a robust (Theil-Sen) straight line over the last time constant
//! `1 / (2 pi f_c)`, not the last raw sample: a reflection about a landing impulse on the
//! last step would lift the whole pad to twice the impulse.

use std::f64::consts::PI;

use crate::error::ArgError;

/// The value at `x[0]` of the Theil-Sen line through `x` (samples at unit spacing; at most
/// 64 of them, evenly spread, enter): the median of the pairwise slopes and the median
/// intercept. Exact for a straight line and unmoved by a few outliers (up to 29 % of the
/// points), such as a landing impulse on the last sample.
fn end_level(x: &[f64]) -> f64 {
    let stride = x.len().div_ceil(64).max(1);
    let pts: Vec<(f64, f64)> = x
        .iter()
        .enumerate()
        .step_by(stride)
        .map(|(k, &y)| (k as f64, y))
        .collect();
    if pts.len() < 2 {
        return x.first().copied().unwrap_or(0.0);
    }
    let mut slopes = Vec::with_capacity(pts.len() * (pts.len() - 1) / 2);
    for (i, a) in pts.iter().enumerate() {
        for b in &pts[i + 1..] {
            slopes.push((b.1 - a.1) / (b.0 - a.0));
        }
    }
    let slope = median(&mut slopes);
    let mut intercepts: Vec<f64> = pts.iter().map(|p| p.1 - slope * p.0).collect();
    median(&mut intercepts)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// One biquad section `H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    /// Numerator.
    pub b: [f64; 3],
    /// Denominator (a0 = 1).
    pub a: [f64; 2],
}

/// A Butterworth low-pass filter as cascaded sections.
#[derive(Debug, Clone, PartialEq)]
pub struct Butterworth {
    /// The sections (a first-order one, as a biquad with `b2 = a2 = 0`, for odd orders).
    pub sections: Vec<Biquad>,
    /// Cut-off frequency, Hz.
    pub cutoff: f64,
    /// Sample rate, Hz.
    pub sample_rate: f64,
    /// Order.
    pub order: usize,
}

impl Butterworth {
    /// Designs a low-pass of `order` (1..=12) with cut-off `cutoff` Hz for samples at
    /// `sample_rate` Hz (the cut-off must be below the Nyquist frequency).
    pub fn lowpass(order: usize, cutoff: f64, sample_rate: f64) -> Result<Self, ArgError> {
        if !(1..=12).contains(&order) {
            return Err(ArgError::new(
                "--filter-order",
                format!("must be 1..=12, got {order}"),
            ));
        }
        if !(cutoff.is_finite() && cutoff > 0.0 && cutoff < 0.5 * sample_rate) {
            return Err(ArgError::new(
                "--filter-hz",
                format!(
                    "must be positive and below the Nyquist frequency {} Hz, got {cutoff}",
                    0.5 * sample_rate
                ),
            ));
        }
        // Pre-warped analogue cut-off (rad/s) for the bilinear transform s = 2 fs (1 - z^-1)/(1 + z^-1).
        let fs = sample_rate;
        let k = 2.0 * fs;
        let wc = k * (PI * cutoff / fs).tan();
        let mut sections = Vec::new();
        for i in 0..order / 2 {
            // Analogue pole pair: s^2 + 2 sin(theta) wc s + wc^2 with theta the pole angle.
            let theta = PI * (2 * i + 1) as f64 / (2 * order) as f64;
            let q2 = 2.0 * theta.sin() * wc; // coefficient of s
            let w2 = wc * wc;
            let a0 = k * k + q2 * k + w2;
            sections.push(Biquad {
                b: [w2 / a0, 2.0 * w2 / a0, w2 / a0],
                a: [(2.0 * w2 - 2.0 * k * k) / a0, (k * k - q2 * k + w2) / a0],
            });
        }
        if order % 2 == 1 {
            let a0 = k + wc;
            sections.push(Biquad {
                b: [wc / a0, wc / a0, 0.0],
                a: [(wc - k) / a0, 0.0],
            });
        }
        Ok(Butterworth {
            sections,
            cutoff,
            sample_rate,
            order,
        })
    }

    /// Runs the filter forward once (causal), from rest.
    pub fn forward(&self, x: &[f64]) -> Vec<f64> {
        self.run(x, false)
    }

    /// Runs the filter forward once, from rest (`steady == false`) or from the steady state
    /// of a constant input equal to `x[0]` (no start-up step for a signal that starts at a
    /// level).
    fn run(&self, x: &[f64], steady: bool) -> Vec<f64> {
        let mut y = x.to_vec();
        for s in &self.sections {
            // Direct form II transposed; the steady state of a constant input u with output
            // g u, g = (b0 + b1 + b2) / (1 + a1 + a2): z2 = b2 u - a2 g u, z1 = b1 u - a1 g u + z2.
            let (mut z1, mut z2) = (0.0, 0.0);
            if let (true, Some(&u)) = (steady, y.first()) {
                let g = (s.b[0] + s.b[1] + s.b[2]) / (1.0 + s.a[0] + s.a[1]);
                z2 = s.b[2] * u - s.a[1] * g * u;
                z1 = s.b[1] * u - s.a[0] * g * u + z2;
            }
            for v in y.iter_mut() {
                let inp = *v;
                let out = s.b[0] * inp + z1;
                z1 = s.b[1] * inp - s.a[0] * out + z2;
                z2 = s.b[2] * inp - s.a[1] * out;
                *v = out;
            }
        }
        y
    }

    /// Zero-phase filtering (forward, then backward), with odd-reflection padding.
    pub fn filtfilt(&self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        if n == 0 {
            return Vec::new();
        }
        // Pad by about three time constants of the slowest pole, at most the signal length.
        let pad = ((3.0 * self.sample_rate / self.cutoff) as usize).min(n - 1);
        // The centre of each reflection: the level of the signal at that end, by a robust
        // straight line over one time constant 1 / (2 pi f_c) there (module docs).
        let m = ((self.sample_rate / (2.0 * PI * self.cutoff)).ceil() as usize).clamp(2, n);
        let start = end_level(&x[..m]);
        let tail: Vec<f64> = x[n - m..].iter().rev().copied().collect();
        let end = end_level(&tail);
        let mut ext = Vec::with_capacity(n + 2 * pad);
        for i in (1..=pad).rev() {
            ext.push(2.0 * start - x[i]);
        }
        ext.extend_from_slice(x);
        for i in 1..=pad {
            ext.push(2.0 * end - x[n - 1 - i]);
        }
        let mut y = self.run(&ext, true);
        y.reverse();
        let mut y = self.run(&y, true);
        y.reverse();
        y[pad..pad + n].to_vec()
    }

    /// The magnitude of the single-pass digital response at `f` Hz,
    /// `1 / sqrt(1 + (tan(pi f / fs) / tan(pi f_c / fs))^(2n))`; the zero-phase response is its
    /// square.
    pub fn magnitude(&self, f: f64) -> f64 {
        let r = (PI * f / self.sample_rate).tan() / (PI * self.cutoff / self.sample_rate).tan();
        1.0 / (1.0 + r.powi(2 * self.order as i32)).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dc_gain_is_one() {
        for order in 1..=6 {
            let f = Butterworth::lowpass(order, 3.0, 1000.0).unwrap();
            let y = f.forward(&vec![1.0; 20_000]);
            assert!(
                (y[19_999] - 1.0).abs() < 1e-9,
                "order {order}: {}",
                y[19_999]
            );
        }
    }

    /// A ramp passes through unchanged to its ends (the odd reflection continues a line), and
    /// a spike on the last sample leaves the filtered signal before it alone.
    #[test]
    fn ends_follow_the_signal_not_its_last_sample() {
        let f = Butterworth::lowpass(4, 3.0, 1000.0).unwrap();
        let ramp: Vec<f64> = (0..4000).map(|i| 1.0 + 1e-3 * i as f64).collect();
        let y = f.filtfilt(&ramp);
        for i in [0, 1, 2000, 3998, 3999] {
            // 1e-4: the pad (three time constants) leaves 1e-5 of the start-up transient of
            // a sloped signal (its slope times the filter's delay, decayed over the pad).
            assert!(
                (y[i] - ramp[i]).abs() < 1e-4,
                "ramp at {i}: {} vs {}",
                y[i],
                ramp[i]
            );
        }
        let mut spiked = vec![0.05; 4000];
        spiked[3999] = 100.0;
        let y = f.filtfilt(&spiked);
        // 167 ms before the spike (the report's edge time) only the spike's own 3 Hz share
        // is left: its area is 0.1 (rad/s^2) s; a reflection about 100 gave 13 there.
        assert!((y[3833] - 0.05).abs() < 0.05, "{}", y[3833]);
    }

    #[test]
    fn bad_design_is_an_error() {
        assert!(Butterworth::lowpass(0, 3.0, 1000.0).is_err());
        assert!(Butterworth::lowpass(4, 600.0, 1000.0).is_err());
        assert!(Butterworth::lowpass(4, f64::NAN, 1000.0).is_err());
    }
}
