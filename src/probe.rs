//! Probes: the time series every engine records at every output step, and the events.
//!
//! Conventions (both engines): the excitation plane is X (horizontal, positive to the right)
//! and Y (up); the rotation `theta` is counter-clockwise positive, so `theta > 0` is rocking on
//! the **left** edge with the **right** edge lifted. Uplift is the height of a bottom rim point
//! above the foundation top, m. Base shear and reaction are the horizontal and vertical forces
//! of the foundation on the structure, N.

use serde::Serialize;

/// A bottom edge of the body in the excitation plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Edge {
    /// The edge at `x = -b`.
    Left,
    /// The edge at `x = +b`.
    Right,
}

impl Edge {
    /// The other edge.
    pub fn other(self) -> Edge {
        match self {
            Edge::Left => Edge::Right,
            Edge::Right => Edge::Left,
        }
    }
    /// `"left"` or `"right"`.
    pub fn name(self) -> &'static str {
        match self {
            Edge::Left => "left",
            Edge::Right => "right",
        }
    }
}

/// What touches the foundation at a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Support {
    /// Both edges on the ground.
    Flat,
    /// Pivoting on the left edge (right edge lifted).
    Left,
    /// Pivoting on the right edge (left edge lifted).
    Right,
    /// Both edges off the ground (a hop).
    Airborne,
}

impl Support {
    /// What touches the ground given the uplift of the left and right rim points (m): an edge
    /// is off the ground when its uplift exceeds `threshold` (m).
    pub fn from_uplift(left: f64, right: f64, threshold: f64) -> Support {
        match (left > threshold, right > threshold) {
            (false, false) => Support::Flat,
            (false, true) => Support::Left,
            (true, false) => Support::Right,
            (true, true) => Support::Airborne,
        }
    }

    /// Numeric code for CSV: 0 flat, -1 left pivot, 1 right pivot, 2 airborne.
    pub fn code(self) -> i8 {
        match self {
            Support::Flat => 0,
            Support::Left => -1,
            Support::Right => 1,
            Support::Airborne => 2,
        }
    }
}

/// The probes, one entry per output step (all vectors have the same length).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    /// Time, s.
    pub t: Vec<f64>,
    /// Horizontal ground acceleration `z_H''`, m/s^2.
    pub ground_accel: Vec<f64>,
    /// Rotation `theta`, rad.
    pub theta: Vec<f64>,
    /// Angular velocity, rad/s.
    pub omega: Vec<f64>,
    /// Angular acceleration including landing impulses (raw), rad/s^2.
    pub theta_ddot: Vec<f64>,
    /// Angular acceleration with the landing impulses taken out, rad/s^2.
    pub theta_ddot_smooth: Vec<f64>,
    /// Uplift of the left bottom edge, m.
    pub uplift_left: Vec<f64>,
    /// Uplift of the right bottom edge, m.
    pub uplift_right: Vec<f64>,
    /// Bulging (spring) displacement `x_1`, m.
    pub bulging_disp: Vec<f64>,
    /// Absolute horizontal acceleration of the bulging mass `x_1'' + z_H''`, m/s^2.
    pub bulging_abs_accel: Vec<f64>,
    /// Base shear (horizontal force of the foundation on the structure), N.
    pub base_shear: Vec<f64>,
    /// Vertical reaction of the foundation, N.
    pub reaction: Vec<f64>,
    /// What touches the ground.
    pub support: Vec<Support>,
}

impl Series {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
    /// The uniform sample interval, s (0 for fewer than two samples).
    pub fn dt(&self) -> f64 {
        if self.t.len() < 2 {
            0.0
        } else {
            (self.t[self.t.len() - 1] - self.t[0]) / (self.t.len() - 1) as f64
        }
    }
}

/// Uplift onset: the first time an edge leaves the ground.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Onset {
    /// Time, s.
    pub t: f64,
    /// The edge that lifts.
    pub edge: Edge,
    /// The edge the body pivots on.
    pub pivot: Edge,
}

/// A landing: a lifted edge comes back to the ground.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Landing {
    /// Time of contact, s.
    pub t: f64,
    /// The edge that lands.
    pub edge: Edge,
    /// Angular velocity just before contact, rad/s.
    pub omega_before: f64,
    /// Settled angular velocity after the landing, rad/s (0 for a dead stop).
    pub omega_after: f64,
}

impl Landing {
    /// Effective restitution `-omega_after / omega_before` (positive for a rebound on the
    /// same edge, negative when the body goes on rocking about the landed edge).
    pub fn restitution(&self) -> f64 {
        if self.omega_before == 0.0 {
            0.0
        } else {
            -self.omega_after / self.omega_before
        }
    }
}

/// A hop: both edges off the ground at once.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Hop {
    /// Start, s.
    pub t: f64,
    /// Duration, s.
    pub duration: f64,
    /// Largest lift of the lower edge during the hop, m.
    pub height: f64,
}

/// Events of a run.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Events {
    /// First uplift, if any.
    pub onset: Option<Onset>,
    /// Every uplift start (including the first), time and pivot.
    pub uplifts: Vec<Onset>,
    /// Every landing.
    pub landings: Vec<Landing>,
    /// Every hop.
    pub hops: Vec<Hop>,
    /// Times where the pivot reaction would be negative (the direct integrator keeps the pivot
    /// on the ground; a contact cannot pull), s.
    pub tension: Vec<f64>,
}

impl Events {
    /// Effective landing restitution over the landings that arrived with a measurable angular
    /// velocity (|omega_before| > 1e-6 rad/s): the mean `|omega_after / omega_before|` and the
    /// mean signed [`Landing::restitution`]. `None` without such a landing.
    pub fn effective_restitution(&self) -> Option<(f64, f64)> {
        let useful: Vec<&Landing> = self
            .landings
            .iter()
            .filter(|l| l.omega_before.abs() > 1e-6)
            .collect();
        if useful.is_empty() {
            return None;
        }
        let n = useful.len() as f64;
        let magnitude = useful
            .iter()
            .map(|l| (l.omega_after / l.omega_before).abs())
            .sum::<f64>()
            / n;
        let signed = useful.iter().map(|l| l.restitution()).sum::<f64>() / n;
        Some((magnitude, signed))
    }
}
