//! Response spectra of a recorded accelerogram by the exact piecewise-linear SDOF recursion
//! (Nigam-Jennings, [`crate::magnification::nigam_jennings`]).
//!
//! For each period `T` and damping ratio `h`: `sd` = peak |relative displacement| (m),
//! `psa = (2 pi / T)^2 sd` (pseudo-acceleration, m/s^2), `sa_abs` = peak |absolute
//! acceleration| (m/s^2). The closed form's `S = S_AH^ratio(T_b, h_b)` for a record is
//! `sa_abs(T_b, h_b) / pga`.
//!
//! Note: the recursion is exact for an input linear between samples; the record's own time
//! step is refined (each interval split) so that at least 100 steps fall in a period, which
//! keeps the sampled peak within (pi/100)^2/2 = 5e-4 of the true one.

use serde::Serialize;

use crate::error::ArgError;
use crate::excitation::Record;
use crate::magnification::nigam_jennings;

/// One spectral ordinate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ordinate {
    /// Period, s.
    pub period: f64,
    /// Damping ratio.
    pub damping: f64,
    /// Peak absolute acceleration, m/s^2.
    pub sa_abs: f64,
    /// Pseudo-acceleration, m/s^2.
    pub psa: f64,
    /// Peak relative displacement, m.
    pub sd: f64,
}

/// The ordinate of `record` for one period and damping ratio.
pub fn ordinate(record: &Record, period: f64, damping: f64) -> Result<Ordinate, ArgError> {
    crate::error::require_positive("period", period)?;
    if !(damping.is_finite() && (0.0..1.0).contains(&damping)) {
        return Err(ArgError::new(
            "--damping",
            format!("must be in [0, 1), got {damping}"),
        ));
    }
    let dt = record
        .uniform_dt()
        .ok_or_else(|| ArgError::new("record", "needs a uniform time step"))?;
    // Refine the step: at least 100 steps per period (linear interpolation between samples
    // leaves the input unchanged).
    let split = ((100.0 * dt / period).ceil() as usize).max(1);
    let h = dt / split as f64;
    let mut a = Vec::with_capacity(record.accel.len() * split);
    for i in 0..record.accel.len() {
        if i + 1 == record.accel.len() {
            a.push(record.accel[i]);
            break;
        }
        for j in 0..split {
            let f = j as f64 / split as f64;
            a.push(record.accel[i] + f * (record.accel[i + 1] - record.accel[i]));
        }
    }
    // Free vibration after the record: ten periods of zeros (the peak may come after).
    a.extend(std::iter::repeat_n(
        0.0,
        ((10.0 * period) / h).ceil() as usize,
    ));
    let resp = nigam_jennings(&a, h, period, damping);
    let (mut sd, mut sa) = (0.0f64, 0.0f64);
    for (x, acc) in resp {
        sd = sd.max(x.abs());
        sa = sa.max(acc.abs());
    }
    let w = 2.0 * std::f64::consts::PI / period;
    Ok(Ordinate {
        period,
        damping,
        sa_abs: sa,
        psa: w * w * sd,
        sd,
    })
}

/// The spectrum of `record` at every (damping, period) pair, dampings outer.
pub fn spectrum(
    record: &Record,
    periods: &[f64],
    dampings: &[f64],
) -> Result<Vec<Ordinate>, ArgError> {
    let mut out = Vec::with_capacity(periods.len() * dampings.len());
    for &h in dampings {
        for &t in periods {
            out.push(ordinate(record, t, h)?);
        }
    }
    Ok(out)
}

/// `S = sa_abs(T_b, h_b) / pga` of the record for the closed form.
pub fn s_ratio(record: &Record, period: f64, damping: f64) -> Result<f64, ArgError> {
    let pga = record.pga();
    if pga == 0.0 {
        return Err(ArgError::new("record", "has zero peak ground acceleration"));
    }
    Ok(ordinate(record, period, damping)?.sa_abs / pga)
}
