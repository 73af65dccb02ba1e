//! The overturning threshold of a model under a one-sine pulse: the smallest amplitude `A` of
//! `A sin(2 pi t / T)` for `0 <= t < T` that makes it fall over, for a list of periods `T` (a
//! rocking spectrum).
//!
//! Overturning is the event of [`crate::events`]: the centre of gravity of the weighing parts
//! passes over the pivot. Whether a body overturns is not monotone in the amplitude (a block
//! can survive some amplitudes above the smallest that topples it), so the search scans
//! upwards from the rocking onset `g b / h`-like bound in steps of [`SCAN_RATIO`] to the
//! first amplitude that overturns, then bisects between it and the last that did not, to a
//! relative [`BISECT_TOLERANCE`]. Each run lasts the pulse plus [`FREE_TIME`] of free rocking.

use serde::Serialize;

use crate::excitation::GroundMotion;
use crate::model::Model;
use crate::ode::OdeError;
use crate::run::{self, RunError, RunOptions};

/// Ratio between the amplitudes of the upward scan.
pub const SCAN_RATIO: f64 = 1.05;
/// Relative width of the final bisection bracket.
pub const BISECT_TOLERANCE: f64 = 1e-3;
/// Free rocking after the pulse before a run is called safe, s.
pub const FREE_TIME: f64 = 4.0;
/// Largest amplitude tried, m/s^2 (about 10 g).
pub const MAX_AMPLITUDE: f64 = 100.0;

/// The threshold at one period.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Threshold {
    /// Period of the pulse, s.
    pub period: f64,
    /// The smallest amplitude found to overturn the body, m/s^2 (`None`: none up to
    /// [`MAX_AMPLITUDE`]).
    pub amplitude: Option<f64>,
    /// The largest amplitude below it that did not, m/s^2.
    pub safe_below: f64,
    /// Time of the overturning at `amplitude`, s.
    pub t: Option<f64>,
    /// Runs it took.
    pub runs: usize,
    /// The scan stopped at this amplitude because the base slid there (m/s^2): the direct
    /// integration keeps contacts stuck and cannot follow a slide.
    pub slides_at: Option<f64>,
}

/// What one pulse did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// It fell over at this time, s.
    Overturned(f64),
    /// It is standing (rocking or at rest) at the end of the run.
    Standing,
    /// Its base slid (direct integration only), at this time, s.
    Slides(f64),
}

/// What `model` does under a one-sine pulse of `amplitude` (m/s^2) and `period` (s).
pub fn pulse(
    model: &Model,
    amplitude: f64,
    period: f64,
    opts: &RunOptions,
) -> Result<Outcome, RunError> {
    let ground = GroundMotion::harmonic(amplitude, period, 0.0, period);
    let o = RunOptions {
        end: period + FREE_TIME,
        ..*opts
    };
    match run::run(model, &ground, &o, |_| {}) {
        Ok(out) => Ok(out
            .events
            .overturned
            .map_or(Outcome::Standing, |e| Outcome::Overturned(e.t))),
        Err(RunError::Ode(OdeError::Slides { t, .. })) => Ok(Outcome::Slides(t)),
        Err(e) => Err(e),
    }
}

/// The overturning threshold of `model` at `period` (s), scanning from `start` (m/s^2, a
/// lower bound such as the rocking onset).
pub fn threshold(
    model: &Model,
    period: f64,
    start: f64,
    opts: &RunOptions,
) -> Result<Threshold, RunError> {
    let mut runs = 0;
    let mut safe = start;
    let mut a = start;
    let none = |safe, runs, slides_at| Threshold {
        period,
        amplitude: None,
        safe_below: safe,
        t: None,
        runs,
        slides_at,
    };
    let (mut hi, mut t_hi) = loop {
        a *= SCAN_RATIO;
        if a > MAX_AMPLITUDE {
            return Ok(none(safe, runs, None));
        }
        runs += 1;
        match pulse(model, a, period, opts)? {
            Outcome::Overturned(t) => break (a, t),
            Outcome::Standing => safe = a,
            Outcome::Slides(_) => return Ok(none(safe, runs, Some(a))),
        }
    };
    let mut lo = safe;
    while (hi - lo) > BISECT_TOLERANCE * hi {
        let mid = 0.5 * (lo + hi);
        runs += 1;
        match pulse(model, mid, period, opts)? {
            Outcome::Overturned(t) => {
                hi = mid;
                t_hi = t;
            }
            Outcome::Standing => lo = mid,
            Outcome::Slides(_) => return Ok(none(lo, runs, Some(mid))),
        }
    }
    Ok(Threshold {
        period,
        amplitude: Some(hi),
        safe_below: lo,
        t: Some(t_hi),
        runs,
        slides_at: None,
    })
}
