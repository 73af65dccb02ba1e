//! Excitation: horizontal ground acceleration `z_H''(t)` and, for the paper's FE protocol, a
//! gravity ramp.
//!
//! - [`GroundMotion::Harmonic`]: `A sin(2 pi (t - t0) / T)` for `t0 <= t < t0 + duration`.
//! - [`GroundMotion::fe_protocol`]: the paper's FE run (Section 5): gravity ramped in over the
//!   first second, then a 0.4 s sine of 1.0 m/s^2 for 4 s.
//! - [`GroundMotion::Pulse`]: a constant acceleration over an interval (for tests).
//! - [`GroundMotion::Record`]: a recorded accelerogram, linear between samples, from a PEER
//!   `.AT2` file ([`read_at2`]) or a two-column CSV file ([`read_csv`]).
//!
//! Time is in s, accelerations in m/s^2. The ground velocity and displacement (for the
//! inertial-frame build with a moving foundation) are exact integrals of the acceleration.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use crate::error::RecordError;

/// Standard gravity used to convert records in g, m/s^2.
pub const G_STANDARD: f64 = 9.80665;

/// A horizontal ground motion.
#[derive(Debug, Clone, PartialEq)]
pub enum GroundMotion {
    /// `amplitude sin(2 pi (t - start) / period)` for `start <= t < start + duration`.
    Harmonic {
        /// Amplitude `A`, m/s^2.
        amplitude: f64,
        /// Period `T`, s.
        period: f64,
        /// Start time `t0`, s.
        start: f64,
        /// Duration, s.
        duration: f64,
        /// Gravity ramp-in time before which gravity grows linearly from 0, s (0 = none).
        gravity_ramp: f64,
    },
    /// A constant acceleration `amplitude` for `start <= t < start + duration`.
    Pulse {
        /// Acceleration, m/s^2.
        amplitude: f64,
        /// Start time, s.
        start: f64,
        /// Duration, s.
        duration: f64,
    },
    /// A recorded accelerogram, linear between samples, zero after its end.
    Record(Record),
}

/// A sampled accelerogram.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Where it came from (for reports).
    pub source: String,
    /// Sample times, s, strictly increasing, starting at `times[0]`.
    pub times: Vec<f64>,
    /// Accelerations at the sample times, m/s^2 (already scaled).
    pub accel: Vec<f64>,
}

impl Record {
    /// The peak absolute ground acceleration, m/s^2.
    pub fn pga(&self) -> f64 {
        self.accel.iter().fold(0.0, |m, a| m.max(a.abs()))
    }
    /// The uniform time step, if the samples are uniform to 1e-9 s.
    pub fn uniform_dt(&self) -> Option<f64> {
        if self.times.len() < 2 {
            return None;
        }
        let dt = self.times[1] - self.times[0];
        self.times
            .windows(2)
            .all(|w| ((w[1] - w[0]) - dt).abs() < 1e-9)
            .then_some(dt)
    }
    /// Multiplies every acceleration by `scale`.
    pub fn scaled(mut self, scale: f64) -> Self {
        for a in &mut self.accel {
            *a *= scale;
        }
        self
    }
    fn index(&self, t: f64) -> Option<usize> {
        if t < self.times[0] || t >= *self.times.last().unwrap() {
            return None;
        }
        // Largest i with times[i] <= t.
        Some(self.times.partition_point(|&x| x <= t) - 1)
    }
}

impl GroundMotion {
    /// A sine `amplitude sin(2 pi (t - start)/period)` from `start` for `duration`.
    pub fn harmonic(amplitude: f64, period: f64, start: f64, duration: f64) -> Self {
        GroundMotion::Harmonic {
            amplitude,
            period,
            start,
            duration,
            gravity_ramp: 0.0,
        }
    }

    /// The paper's FE protocol (Section 5): gravity ramped in over 1 s, then 4 s of a 0.4 s
    /// sine of `amplitude` (1.0 m/s^2 in the paper).
    pub fn fe_protocol(amplitude: f64) -> Self {
        GroundMotion::Harmonic {
            amplitude,
            period: 0.4,
            start: 1.0,
            duration: 4.0,
            gravity_ramp: 1.0,
        }
    }

    /// The same motion with every acceleration multiplied by `k`.
    pub fn scaled(&self, k: f64) -> GroundMotion {
        let mut g = self.clone();
        match &mut g {
            GroundMotion::Harmonic { amplitude, .. } | GroundMotion::Pulse { amplitude, .. } => {
                *amplitude *= k
            }
            GroundMotion::Record(r) => r.accel.iter_mut().for_each(|a| *a *= k),
        }
        g
    }

    /// Ground acceleration at `t`, m/s^2.
    pub fn accel(&self, t: f64) -> f64 {
        match self {
            GroundMotion::Harmonic {
                amplitude,
                period,
                start,
                duration,
                ..
            } => {
                if t >= *start && t < start + duration {
                    amplitude * (2.0 * PI * (t - start) / period).sin()
                } else {
                    0.0
                }
            }
            GroundMotion::Pulse {
                amplitude,
                start,
                duration,
            } => {
                if t >= *start && t < start + duration {
                    *amplitude
                } else {
                    0.0
                }
            }
            GroundMotion::Record(r) => match r.index(t) {
                None => 0.0,
                Some(i) => {
                    let f = (t - r.times[i]) / (r.times[i + 1] - r.times[i]);
                    r.accel[i] + f * (r.accel[i + 1] - r.accel[i])
                }
            },
        }
    }

    /// Ground velocity at `t` (the exact integral of [`Self::accel`] from rest at `t = 0`),
    /// m/s.
    pub fn velocity(&self, t: f64) -> f64 {
        match self {
            GroundMotion::Harmonic {
                amplitude,
                period,
                start,
                duration,
                ..
            } => {
                let w = 2.0 * PI / period;
                let tau = (t - start).clamp(0.0, *duration);
                amplitude / w * (1.0 - (w * tau).cos())
            }
            GroundMotion::Pulse {
                amplitude,
                start,
                duration,
            } => amplitude * (t - start).clamp(0.0, *duration),
            GroundMotion::Record(r) => {
                let mut v = 0.0;
                for i in 0..r.times.len() - 1 {
                    let (t0, t1) = (r.times[i], r.times[i + 1]);
                    if t <= t0 {
                        break;
                    }
                    let te = t.min(t1);
                    let a_te = r.accel[i] + (te - t0) / (t1 - t0) * (r.accel[i + 1] - r.accel[i]);
                    v += 0.5 * (r.accel[i] + a_te) * (te - t0);
                }
                v
            }
        }
    }

    /// Gravity scale at `t` in [0, 1]: a linear ramp-in for the FE protocol, 1 otherwise.
    pub fn gravity_scale(&self, t: f64) -> f64 {
        match self {
            GroundMotion::Harmonic { gravity_ramp, .. } if *gravity_ramp > 0.0 => {
                (t / gravity_ramp).clamp(0.0, 1.0)
            }
            _ => 1.0,
        }
    }

    /// The time after which the ground is at rest, s.
    pub fn end_time(&self) -> f64 {
        match self {
            GroundMotion::Harmonic {
                start, duration, ..
            }
            | GroundMotion::Pulse {
                start, duration, ..
            } => start + duration,
            GroundMotion::Record(r) => *r.times.last().unwrap(),
        }
    }

    /// Times where the acceleration or the gravity ramp has a kink or a jump (the direct
    /// integrator stops its steps there).
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            GroundMotion::Harmonic {
                start,
                duration,
                gravity_ramp,
                ..
            } => {
                let mut v = vec![*start, start + duration];
                if *gravity_ramp > 0.0 {
                    v.push(*gravity_ramp);
                }
                v.sort_by(f64::total_cmp);
                v
            }
            GroundMotion::Pulse {
                start, duration, ..
            } => vec![*start, start + duration],
            GroundMotion::Record(r) => r.times.clone(),
        }
    }

    /// Peak absolute ground acceleration, m/s^2.
    pub fn peak(&self) -> f64 {
        match self {
            GroundMotion::Harmonic { amplitude, .. } | GroundMotion::Pulse { amplitude, .. } => {
                amplitude.abs()
            }
            GroundMotion::Record(r) => r.pga(),
        }
    }

    /// A one-line description for reports.
    pub fn describe(&self) -> String {
        match self {
            GroundMotion::Harmonic {
                amplitude,
                period,
                start,
                duration,
                gravity_ramp,
            } => {
                let ramp = if *gravity_ramp > 0.0 {
                    format!(", gravity ramped in over {gravity_ramp} s")
                } else {
                    String::new()
                };
                format!(
                    "harmonic {amplitude} m/s^2, period {period} s, from {start} s for {duration} s{ramp}"
                )
            }
            GroundMotion::Pulse {
                amplitude,
                start,
                duration,
            } => format!("constant {amplitude} m/s^2 from {start} s for {duration} s"),
            GroundMotion::Record(r) => format!(
                "record {} ({} samples, PGA {:.4} m/s^2)",
                r.source,
                r.accel.len(),
                r.pga()
            ),
        }
    }
}

/// Largest record file read, bytes (64 MiB). The longest strong-motion records (a few
/// minutes at 200 Hz, one value per 10-15 characters) are under 1 MiB; a file 64 times that
/// is not a record.
pub const MAX_RECORD_BYTES: u64 = 64 << 20;

/// Largest number of samples in a record (a million: 83 minutes at 200 Hz, 17 at 1 kHz).
pub const MAX_RECORD_SAMPLES: usize = 1_000_000;

fn read_text(path: &Path) -> Result<String, RecordError> {
    let io = |reason| RecordError::Io {
        path: path.to_path_buf(),
        reason,
    };
    let size = std::fs::metadata(path).map_err(io)?.len();
    if size > MAX_RECORD_BYTES {
        return Err(RecordError::File {
            path: path.to_path_buf(),
            problem: format!(
                "the file has {size} bytes, more than the {MAX_RECORD_BYTES} a record can have: is it the right file?"
            ),
        });
    }
    std::fs::read_to_string(path).map_err(io)
}

fn line_err(path: &Path, line: usize, problem: impl Into<String>) -> RecordError {
    RecordError::Line {
        path: PathBuf::from(path),
        line,
        problem: problem.into(),
    }
}

/// Reads a PEER strong-motion `.AT2` file (acceleration in g) and returns it in m/s^2.
///
/// The header is four lines; the fourth gives the number of points and the time step in one
/// of two forms: `NPTS=  4000, DT= .01000 SEC` (older PEER files) or
/// `4164    0.0100    NPTS, DT` (NGA-West2). Anything else is rejected with the line number.
pub fn read_at2(path: &Path) -> Result<Record, RecordError> {
    let text = read_text(path)?;
    parse_at2(path, &text)
}

/// Parses `.AT2` text; `path` is used in messages.
pub fn parse_at2(path: &Path, text: &str) -> Result<Record, RecordError> {
    let lines: Vec<&str> = text.lines().collect();
    if lines.len() < 4 {
        return Err(RecordError::File {
            path: path.to_path_buf(),
            problem: format!(
                "a PEER .AT2 file has 4 header lines, this one has {} lines",
                lines.len()
            ),
        });
    }
    let (npts, dt) = parse_at2_header(lines[3]).ok_or_else(|| {
        line_err(
            path,
            4,
            format!(
                "expected 'NPTS= n, DT= dt SEC' or 'n dt NPTS, DT', got '{}'",
                lines[3].trim()
            ),
        )
    })?;
    if npts == 0 {
        return Err(line_err(path, 4, "NPTS must be positive"));
    }
    if npts > MAX_RECORD_SAMPLES {
        return Err(line_err(
            path,
            4,
            format!(
                "NPTS = {npts} is more than the {MAX_RECORD_SAMPLES} samples a record can have"
            ),
        ));
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(line_err(path, 4, format!("DT must be positive, got {dt}")));
    }
    // The declared count is checked against what the file holds, not trusted: nothing is
    // allocated up front beyond what the text can hold (a value takes two characters).
    let mut accel = Vec::with_capacity(npts.min(text.len() / 2 + 1));
    for (i, line) in lines.iter().enumerate().skip(4) {
        for tok in line.split_whitespace() {
            let v: f64 = tok
                .parse()
                .map_err(|_| line_err(path, i + 1, format!("'{tok}' is not a number")))?;
            if !v.is_finite() {
                return Err(line_err(
                    path,
                    i + 1,
                    format!("'{tok}' is not a finite number"),
                ));
            }
            accel.push(v * G_STANDARD);
            if accel.len() > npts {
                return Err(RecordError::File {
                    path: path.to_path_buf(),
                    problem: format!(
                        "the header announces NPTS = {npts}, the file holds more values (line {})",
                        i + 1
                    ),
                });
            }
        }
    }
    if accel.len() != npts {
        return Err(RecordError::File {
            path: path.to_path_buf(),
            problem: format!(
                "the header announces NPTS = {npts}, the file holds {} values",
                accel.len()
            ),
        });
    }
    let times = (0..npts).map(|i| i as f64 * dt).collect();
    Ok(Record {
        source: path.display().to_string(),
        times,
        accel,
    })
}

fn parse_at2_header(line: &str) -> Option<(usize, f64)> {
    let upper = line.to_ascii_uppercase();
    if upper.contains("NPTS=") || upper.contains("NPTS =") {
        // NPTS=  4000, DT= .01000 SEC
        let after_npts = upper.split("NPTS").nth(1)?.trim_start().strip_prefix('=')?;
        let npts_str: String = after_npts
            .trim_start()
            .chars()
            .take_while(|c| c.is_ascii_digit())
            .collect();
        let after_dt = upper.split("DT").nth(1)?.trim_start().strip_prefix('=')?;
        let dt_str: String = after_dt
            .trim_start()
            .chars()
            .take_while(|c| c.is_ascii_digit() || *c == '.' || *c == 'E' || *c == '-' || *c == '+')
            .collect();
        Some((npts_str.parse().ok()?, dt_str.parse().ok()?))
    } else {
        // 4164    0.0100    NPTS, DT
        let mut it = upper.split_whitespace();
        let n = it.next()?.trim_end_matches(',').parse().ok()?;
        let dt = it.next()?.trim_end_matches(',').parse().ok()?;
        let rest: String = it.collect::<Vec<_>>().join(" ");
        rest.starts_with("NPTS").then_some((n, dt))
    }
}

/// Reads a record by its file extension: `.AT2` (any case) as PEER (in g), anything else as
/// two-column CSV with the acceleration in `csv_unit`.
pub fn read_record(path: &Path, csv_unit: AccelUnit) -> Result<Record, RecordError> {
    let at2 = path
        .extension()
        .is_some_and(|e| e.to_string_lossy().eq_ignore_ascii_case("at2"));
    if at2 {
        read_at2(path)
    } else {
        read_csv(path, csv_unit)
    }
}

/// Units of the acceleration column of a CSV record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AccelUnit {
    /// m/s^2.
    MetresPerSecondSquared,
    /// Multiples of standard gravity (9.80665 m/s^2).
    G,
}

/// Reads a two-column CSV record `time_s, acceleration` (comma, semicolon or whitespace
/// separated; a first line that is not numeric is taken as a header; `#` starts a comment).
/// Times must increase strictly.
pub fn read_csv(path: &Path, unit: AccelUnit) -> Result<Record, RecordError> {
    let text = read_text(path)?;
    parse_csv(path, &text, unit)
}

/// Parses CSV record text; `path` is used in messages.
pub fn parse_csv(path: &Path, text: &str, unit: AccelUnit) -> Result<Record, RecordError> {
    let factor = match unit {
        AccelUnit::MetresPerSecondSquared => 1.0,
        AccelUnit::G => G_STANDARD,
    };
    let mut times = Vec::new();
    let mut accel = Vec::new();
    let mut first_data_line = true;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let cols: Vec<&str> = line
            .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .collect();
        let parsed: Option<(f64, f64)> = if cols.len() == 2 {
            cols[0].parse().ok().zip(cols[1].parse().ok())
        } else {
            None
        };
        let (t, a) = match parsed {
            Some(p) => p,
            None if first_data_line && times.is_empty() => {
                first_data_line = false;
                continue; // header
            }
            None => {
                return Err(line_err(
                    path,
                    i + 1,
                    format!("expected two numbers 'time_s, acceleration', got '{line}'"),
                ))
            }
        };
        first_data_line = false;
        if !(t.is_finite() && a.is_finite()) {
            return Err(line_err(
                path,
                i + 1,
                "time and acceleration must be finite",
            ));
        }
        if let Some(&last) = times.last() {
            if t <= last {
                return Err(line_err(
                    path,
                    i + 1,
                    format!("time {t} s does not increase (previous {last} s)"),
                ));
            }
        }
        times.push(t);
        accel.push(a * factor);
        if times.len() > MAX_RECORD_SAMPLES {
            return Err(line_err(
                path,
                i + 1,
                format!("more than the {MAX_RECORD_SAMPLES} samples a record can have"),
            ));
        }
    }
    if times.len() < 2 {
        return Err(RecordError::File {
            path: path.to_path_buf(),
            problem: "a record needs at least two samples".to_string(),
        });
    }
    Ok(Record {
        source: path.display().to_string(),
        times,
        accel,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_velocity_is_the_integral_of_acceleration() {
        let g = GroundMotion::harmonic(1.5, 0.4, 0.3, 1.0);
        let n = 200_000;
        let dt = 2.0 / n as f64;
        let mut v = 0.0;
        for i in 0..n {
            let t = (i as f64 + 0.5) * dt;
            v += g.accel(t) * dt;
        }
        assert!(
            (v - g.velocity(2.0)).abs() < 1e-6,
            "{v} vs {}",
            g.velocity(2.0)
        );
    }

    #[test]
    fn record_velocity_is_trapezoidal() {
        let r = Record {
            source: "x".into(),
            times: vec![0.0, 1.0, 2.0],
            accel: vec![0.0, 2.0, 0.0],
        };
        let g = GroundMotion::Record(r);
        assert!((g.velocity(1.0) - 1.0).abs() < 1e-12);
        assert!((g.velocity(2.0) - 2.0).abs() < 1e-12);
        assert!((g.velocity(0.5) - 0.25).abs() < 1e-12);
        assert!((g.accel(1.5) - 1.0).abs() < 1e-12);
    }
}
