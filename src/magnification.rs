//! Magnification growth (paper Fig. 9): how the peak absolute acceleration of a damped SDOF
//! oscillator under harmonic base excitation develops, cycle by cycle, from rest.
//!
//! The oscillator is `x'' + 2 h w x' + w^2 x = -z''(t)` with `z''(t) = A sin(W t)`,
//! `w = 2 pi / T`, `W = 2 pi / T_d`, `x(0) = x'(0) = 0`. Its absolute acceleration is
//! `x'' + z'' = -(w^2 x + 2 h w x')`. The response is evaluated in closed form (steady-state
//! particular solution plus the damped free vibration that satisfies the rest initial
//! conditions), so the growth has no integration error.
//!
//! **How "after n cycles" is counted:** the excitation starts at `t = 0`; cycle `n` ends at
//! `t = n T_d`; `S(n)` is the largest `|x'' + z''|` over `0 <= t <= n T_d`, divided by `A`.
//! The maxima are located by bisection on the sign of the time derivative of the absolute
//! acceleration (also in closed form), to 1e-12 s.
//!
//! # Example
//! ```
//! use tankrock::magnification::Sdof;
//! let sdof = Sdof::new(0.4, 0.01, 0.4).unwrap();
//! let s = sdof.growth(3);
//! // The undamped resonant envelope grows by about pi per cycle.
//! assert!(s[0] > 2.9 && s[0] < 3.2);
//! ```

use std::f64::consts::PI;

use crate::error::{require_positive, ArgError};

/// The paper's own reading of its Fig. 9 (1 % damping, driving period = natural period): `S`
/// of 5 to 15 over the first three waves, 10 to 11 for the second.
pub const PAPER_FIG9_READING: &str =
    "paper's reading of Fig. 9: S = 5-15 over the first three waves, 10-11 for the second";

/// A damped SDOF oscillator under `A sin(2 pi t / T_d)` base acceleration, starting at rest.
/// Responses are per unit amplitude `A`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sdof {
    /// Natural period `T`, s.
    pub period: f64,
    /// Damping ratio `h`, in `[0, 1)`.
    pub damping: f64,
    /// Driving period `T_d`, s.
    pub driving_period: f64,
    w: f64,
    big_w: f64,
    wd: f64,
    // Particular solution x_p = p sin(W t) + q cos(W t); zero when resonant and undamped.
    p: f64,
    q: f64,
    // Homogeneous part e^{-h w t} (c1 cos(wd t) + c2 sin(wd t)).
    c1: f64,
    c2: f64,
    // Undamped resonance: x = t cos(w t) / (2 w) - sin(w t) / (2 w^2).
    resonant_undamped: bool,
}

/// Relative displacement, velocity and absolute acceleration of the oscillator at one instant,
/// per unit excitation amplitude (m, m/s, m/s^2 per m/s^2 of `A`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Relative displacement `x`.
    pub x: f64,
    /// Relative velocity `x'`.
    pub v: f64,
    /// Absolute acceleration `x'' + z''`.
    pub abs_accel: f64,
    /// Time derivative of the absolute acceleration.
    pub abs_jerk: f64,
}

impl Sdof {
    /// An oscillator with natural period `period` (s), damping ratio `damping` in `[0, 1)`,
    /// driven at `driving_period` (s).
    pub fn new(period: f64, damping: f64, driving_period: f64) -> Result<Self, ArgError> {
        require_positive("--period", period)?;
        require_positive("--driving-period", driving_period)?;
        if !(damping.is_finite() && (0.0..1.0).contains(&damping)) {
            return Err(ArgError::new(
                "--damping",
                format!("must be a damping ratio in [0, 1), got {damping}"),
            ));
        }
        let w = 2.0 * PI / period;
        let big_w = 2.0 * PI / driving_period;
        let wd = w * (1.0 - damping * damping).sqrt();
        let den = (w * w - big_w * big_w).powi(2) + (2.0 * damping * w * big_w).powi(2);
        let resonant_undamped = den == 0.0;
        let (p, q) = if resonant_undamped {
            (0.0, 0.0)
        } else {
            (
                -(w * w - big_w * big_w) / den,
                2.0 * damping * w * big_w / den,
            )
        };
        // x(0) = q + c1 = 0; x'(0) = p W - h w c1 + wd c2 = 0.
        let c1 = -q;
        let c2 = (-p * big_w + damping * w * c1) / wd;
        Ok(Sdof {
            period,
            damping,
            driving_period,
            w,
            big_w,
            wd,
            p,
            q,
            c1,
            c2,
            resonant_undamped,
        })
    }

    /// The exact state at time `t` (s) per unit amplitude.
    pub fn state(&self, t: f64) -> State {
        let (w, h, bw) = (self.w, self.damping, self.big_w);
        let (x, v) = if self.resonant_undamped {
            let (s, c) = (w * t).sin_cos();
            (
                t * c / (2.0 * w) - s / (2.0 * w * w),
                // d/dt: c/(2w) - t s/2 - c/(2w) = -t s / 2
                -t * s / 2.0,
            )
        } else {
            let (sw, cw) = (bw * t).sin_cos();
            let (sd, cd) = (self.wd * t).sin_cos();
            let e = (-h * w * t).exp();
            let hom = self.c1 * cd + self.c2 * sd;
            let hom_d = -self.c1 * self.wd * sd + self.c2 * self.wd * cd;
            (
                self.p * sw + self.q * cw + e * hom,
                self.p * bw * cw - self.q * bw * sw + e * (hom_d - h * w * hom),
            )
        };
        let ground = (bw * t).sin();
        let rel_accel = -ground - 2.0 * h * w * v - w * w * x;
        State {
            x,
            v,
            abs_accel: -(w * w * x + 2.0 * h * w * v),
            abs_jerk: -(w * w * v + 2.0 * h * w * rel_accel),
        }
    }

    /// `S(n)` for `n = 1..=cycles`: the peak `|x'' + z''| / A` over `0 <= t <= n T_d`.
    pub fn growth(&self, cycles: usize) -> Vec<f64> {
        // Sample each cycle finely enough that no two extrema of the absolute acceleration
        // fall between samples (the fastest content has the shorter of the two periods).
        let fastest = self.period.min(self.driving_period);
        let per_cycle = ((self.driving_period / fastest) * 400.0).ceil() as usize;
        let dt = self.driving_period / per_cycle as f64;
        let mut out = Vec::with_capacity(cycles);
        let mut peak: f64 = 0.0;
        let mut t0 = 0.0;
        let mut s0 = self.state(t0);
        for n in 1..=cycles {
            for k in 1..=per_cycle {
                let t1 = ((n - 1) * per_cycle + k) as f64 * dt;
                let s1 = self.state(t1);
                if s0.abs_jerk.signum() != s1.abs_jerk.signum() {
                    peak = peak.max(self.refine_extremum(t0, t1).abs());
                }
                peak = peak.max(s1.abs_accel.abs());
                t0 = t1;
                s0 = s1;
            }
            out.push(peak);
        }
        out
    }

    /// The absolute acceleration at the zero of the jerk between `a` and `b`.
    fn refine_extremum(&self, mut a: f64, mut b: f64) -> f64 {
        let sa = self.state(a).abs_jerk.signum();
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if self.state(m).abs_jerk.signum() == sa {
                a = m;
            } else {
                b = m;
            }
            if b - a < 1e-12 {
                break;
            }
        }
        self.state(0.5 * (a + b)).abs_accel
    }

    /// Steady-state amplitude of the absolute acceleration per unit ground amplitude
    /// (transmissibility), `sqrt((1 + (2 h r)^2) / ((1 - r^2)^2 + (2 h r)^2))` with
    /// `r = T / T_d`; `1/(2h) sqrt(1 + 4 h^2)` at resonance. Infinite for undamped resonance.
    pub fn steady_state(&self) -> f64 {
        let r = self.big_w / self.w;
        let hr2 = (2.0 * self.damping * r).powi(2);
        ((1.0 + hr2) / ((1.0 - r * r).powi(2) + hr2)).sqrt()
    }
}

/// The exact response of the SDOF oscillator (period `period` s, damping ratio `damping`)
/// to a base acceleration that is linear between samples `accel` (m/s^2) spaced `dt` (s),
/// from rest: the Nigam-Jennings recursion (the closed-form solution over each interval of a
/// linearly varying load). Returns the absolute acceleration `x'' + z''` at each sample.
pub fn response_to_samples(accel: &[f64], dt: f64, period: f64, damping: f64) -> Vec<f64> {
    nigam_jennings(accel, dt, period, damping)
        .into_iter()
        .map(|(_, a)| a)
        .collect()
}

/// The Nigam-Jennings recursion: relative displacement `x` (m) and absolute acceleration
/// `x'' + z''` (m/s^2) at each sample of a base acceleration linear between samples.
pub fn nigam_jennings(accel: &[f64], dt: f64, period: f64, damping: f64) -> Vec<(f64, f64)> {
    let w = 2.0 * PI / period;
    let z = damping;
    let sq = (1.0 - z * z).sqrt();
    let wd = w * sq;
    let k = w * w;
    let e = (-z * w * dt).exp();
    let (s, c) = (wd * dt).sin_cos();
    let a = e * (z / sq * s + c);
    let b = e * (s / wd);
    let cc = (2.0 * z / (w * dt)
        + e * (((1.0 - 2.0 * z * z) / (wd * dt) - z / sq) * s - (1.0 + 2.0 * z / (w * dt)) * c))
        / k;
    let d = (1.0 - 2.0 * z / (w * dt)
        + e * ((2.0 * z * z - 1.0) / (wd * dt) * s + 2.0 * z / (w * dt) * c))
        / k;
    let ap = -e * (w / sq * s);
    let bp = e * (c - z / sq * s);
    let cp = (-1.0 / dt + e * ((w / sq + z / (dt * sq)) * s + c / dt)) / k;
    let dp = (1.0 - e * (z / sq * s + c)) / (k * dt);
    let mut out = Vec::with_capacity(accel.len());
    let (mut u, mut v) = (0.0, 0.0);
    if !accel.is_empty() {
        out.push((0.0, 0.0));
    }
    for i in 1..accel.len() {
        let (p0, p1) = (-accel[i - 1], -accel[i]);
        let un = a * u + b * v + cc * p0 + d * p1;
        let vn = ap * u + bp * v + cp * p0 + dp * p1;
        u = un;
        v = vn;
        out.push((u, -(k * u + 2.0 * z * w * v)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_satisfies_rest_initial_conditions() {
        for (t, h, td) in [
            (0.4, 0.01, 0.4),
            (0.4, 0.05, 0.3),
            (1.0, 0.0, 1.0),
            (0.5, 0.0, 0.7),
        ] {
            let s = Sdof::new(t, h, td).unwrap();
            let z = s.state(0.0);
            assert!(
                z.x.abs() < 1e-15 && z.v.abs() < 1e-15,
                "{t} {h} {td}: {z:?}"
            );
        }
    }

    #[test]
    fn nigam_jennings_matches_the_closed_form_for_a_sine() {
        let (t, h) = (0.4, 0.01);
        let dt = 0.005;
        let accel: Vec<f64> = (0..2001)
            .map(|i| (2.0 * PI * i as f64 * dt / t).sin())
            .collect();
        let nj = response_to_samples(&accel, dt, t, h);
        let exact = Sdof::new(t, h, t).unwrap();
        // The sine is linear between samples only approximately: the recursion is exact for
        // the piecewise-linear input, which differs from the sine by O(dt^2): 1e-3 relative.
        for (i, a) in nj.iter().enumerate().step_by(97) {
            let e = exact.state(i as f64 * dt).abs_accel;
            assert!(
                (a - e).abs() < 1e-3 * 50.0,
                "t {}: {a} vs {e}",
                i as f64 * dt
            );
        }
    }

    #[test]
    fn bad_arguments_are_errors() {
        assert_eq!(Sdof::new(-1.0, 0.01, 0.4).unwrap_err().name, "--period");
        assert_eq!(Sdof::new(0.4, 1.5, 0.4).unwrap_err().name, "--damping");
        assert_eq!(Sdof::new(0.4, f64::NAN, 0.4).unwrap_err().name, "--damping");
        assert_eq!(
            Sdof::new(0.4, 0.01, 0.0).unwrap_err().name,
            "--driving-period"
        );
    }
}
