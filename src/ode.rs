//! Direct integration of a [`Mechanism`], independent of Rapier: the ground truth for the
//! dynamics between landings and, with Newton's impact law ([`crate::impact`]), for the
//! landings.
//!
//! # Equations of motion
//!
//! The mechanism's generalized coordinates, mass matrix and forces are those of
//! [`crate::planar`] (Lagrange's equations of the paper's Eq. 1, with the body's weight and
//! excitation split: the body `M` weighs, only `M_e` feels the ground). Three support states:
//! - **held** (flat on both edges): only the oscillator moves; the two edges' contact forces
//!   follow from the moment balance;
//! - **pivot** on one edge: minimal coordinates `(theta, q)`; for the riding oscillator these
//!   are exactly the printed Eq. (2) and (3) (checked term by term in `planar`'s tests), plus
//!   the damping `c x1'` the paper leaves out of Eq. (2) on purpose;
//! - **free** (a hop): all four coordinates move under gravity.
//!
//! # Events (exact, located on the dense output)
//! - Onset: held, the contact force of one edge reaches zero — the exact moment balance.
//!   (The printed Eq. (4) has `RM = (m_1 R_1 sin(alpha_1) + m_2 R_2 sin(alpha_2)) g`: it
//!   leaves out `m_1 g x_1`, the shift of the vibrant mass's weight; the moment balance
//!   includes it.)
//! - Landing: pivoting, `theta` returns to zero; the impact is resolved by the
//!   [`LandingRule`] and the next support state follows from the rim points' velocities.
//! - Lift-off: pivoting, the pivot's normal force reaches zero (the ground cannot pull): the
//!   body hops.
//! - Touch-down: free, a rim point reaches the ground (an impact).
//! - Overturning: pivoting, the centre of gravity of the weighing parts passes over the pivot;
//!   the run stops.
//! - Sliding: held or pivoting, the shear exceeds `mu` times the normal force. Contacts stick
//!   in this integrator, so the run ends with [`OdeError::Slides`] (Rapier follows a sliding
//!   base).
//!
//! # Landing rules
//! - [`LandingRule::Newton`] (the default): Newton's impact law at the rim points with the
//!   mechanism's own mass matrix (restitution `e`, friction `mu`, see [`crate::impact`]).
//!   A point that would rebound for less than [`impact::REST_TIME`] stays on the ground
//!   ([`impact::settle`]), so that a geometric sequence of ever smaller impacts ends.
//! - [`LandingRule::Housner`]: angular momentum of the whole system about the new pivot is
//!   conserved and the riding mass keeps its momentum along the frictionless slider; a ratio
//!   `<= 0` is a dead stop (the first build's rule; equal to Newton's law at `e = 0` for a
//!   single body).
//! - [`LandingRule::Rebound`]: the landing edge rebounds, `theta'+ = -e theta'-` about the
//!   same pivot, whatever the body's shape (what a contact restitution coefficient was first
//!   taken to do).
//!
//! # Integration
//!
//! Dormand-Prince 5(4) ([`crate::integrate`]), relative tolerance 1e-10; steps stop at every
//! kink of the ground motion. Outputs are sampled on a uniform grid; a landing's impulse is
//! added to the raw angular acceleration as a one-sample spike of the same area.

use crate::events::{EventLog, Events};
use crate::excitation::GroundMotion;
use crate::hybrid::{self, Flow, HybridFailure, HybridSettings, HybridState, HybridSystem};
use crate::impact::{self, Law};
use crate::integrate::{self, Tolerances};
pub use crate::mechanism::InitialState;
use crate::mechanism::{Mechanism, OscillatorMode};
use crate::planar::{self, Dynamics, Gen, Loading, Oscillators, Support3, N, Q, S, THETA, X, Y};
use crate::probe::{Edge, Sample, Series, Support};

/// A step or event that advances time by less than this (s) is a stall; 10 000 stalls in a
/// row end the run with [`OdeError::ImpactLoop`]. Measured: the 2DOF model under a 3 m/s^2,
/// 0.4 s sine with e = 0.5 ends a hop sequence at 0.74995 s with its left rim grazing the
/// ground, and cycled landing -> pivot in tension -> flight -> landing every 1.5e-10 s (a
/// hang eating 1.8 GB) before this guard, which had counted steps under 1e-12 s.
pub const STALL_ADVANCE: f64 = 1e-9;

/// What happens when a rim point hits the ground.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LandingRule {
    /// Newton's impact law at the rim points (restitution and friction of the settings).
    Newton,
    /// Angular momentum about the new pivot conserved (Housner 1963).
    Housner,
    /// The landing edge rebounds with `theta'+ = -e theta'-` about the same pivot.
    Rebound,
}

/// Settings of the direct integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OdeSettings {
    /// Output sample interval, s.
    pub output_dt: f64,
    /// Integrator tolerances.
    pub tol: Tolerances,
    /// Landing rule.
    pub landing: LandingRule,
    /// Restitution `e` and friction `mu` of the impacts.
    pub law: Law,
    /// Largest number of integrator steps (a budget; `None`: none).
    pub max_steps: Option<usize>,
}

impl Default for OdeSettings {
    fn default() -> Self {
        OdeSettings {
            output_dt: 1e-3,
            tol: Tolerances::default(),
            landing: LandingRule::Newton,
            law: Law {
                restitution: 0.0,
                friction: 10.0,
            },
            max_steps: None,
        }
    }
}

/// The result of a direct integration.
#[derive(Debug, Clone, PartialEq)]
pub struct OdeRun {
    /// Sampled probes.
    pub series: Series,
    /// Exact events.
    pub events: Events,
}

/// An error of the direct integration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OdeError {
    /// The state became NaN or infinite.
    #[error("the direct integration blew up at t = {t:.6} s (the state became NaN or infinite)")]
    BlowUp {
        /// Time, s.
        t: f64,
    },
    /// The step size fell below its floor (a stiff or discontinuous problem).
    #[error(
        "the direct integration could not meet its tolerance at t = {t:.6} s (step below 1e-12 s)"
    )]
    StepTooSmall {
        /// Time, s.
        t: f64,
    },
    /// Too many contact changes without time advancing: a rebound sequence that does not end,
    /// or a rim point grazing the ground that the pivot would have to pull and that lands
    /// again as soon as it is released.
    #[error("the contact state changed {0} times within {STALL_ADVANCE:e} s each at t = {1:.6} s (a rim point grazing the ground with no net contact force): the direct integration cannot go on; use --engine rapier for this case, or change the excitation slightly")]
    ImpactLoop(usize, f64),
    /// The run took more integrator steps than its budget.
    #[error("the direct integration took more than {max} steps by t = {t:.6} s (--max-steps): shorten --end or raise --max-steps")]
    Budget {
        /// The budget.
        max: usize,
        /// Time reached, s.
        t: f64,
    },
    /// The contact would slide: the direct integration keeps its contacts stuck.
    #[error(
        "the base would slide at t = {t:.6} s (the shear exceeds mu = {mu} times the normal force); the direct integration keeps contacts stuck and cannot follow: raise --friction, keep the pivot load on, or use --engine rapier"
    )]
    Slides {
        /// Time, s.
        t: f64,
        /// Friction coefficient.
        mu: f64,
    },
}

impl From<integrate::Failure> for OdeError {
    fn from(f: integrate::Failure) -> Self {
        match f {
            integrate::Failure::NotFinite { t } => OdeError::BlowUp { t },
            integrate::Failure::StepTooSmall { t } => OdeError::StepTooSmall { t },
        }
    }
}

/// The support state and where it holds the body.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// Flat, base centre at `x`; no edge lifts before `until` (s: the end of a rebound
    /// sequence replaced by its limit, see [`impact::settle`]).
    Held { x: f64, until: f64 },
    /// Turning about `edge`, whose rim point is at `(x, 0)`.
    Pivot { edge: Edge, x: f64 },
    /// In the air.
    Free,
}

impl Phase {
    fn support(self) -> Support3 {
        match self {
            Phase::Held { .. } => Support3::Held,
            Phase::Pivot { edge, .. } => Support3::Pivot(edge),
            Phase::Free => Support3::Free,
        }
    }
    fn touching(self) -> [bool; 2] {
        match self {
            Phase::Held { .. } => [true, true],
            Phase::Pivot {
                edge: Edge::Left, ..
            } => [true, false],
            Phase::Pivot {
                edge: Edge::Right, ..
            } => [false, true],
            Phase::Free => [false, false],
        }
    }
}

/// State vector: positions then velocities.
type State = [f64; 2 * N];

fn split(y: &State) -> (Gen, Gen) {
    (
        std::array::from_fn(|i| y[i]),
        std::array::from_fn(|i| y[N + i]),
    )
}

fn join(pos: &Gen, vel: &Gen) -> State {
    std::array::from_fn(|i| if i < N { pos[i] } else { vel[i - N] })
}

/// The equations of motion of one mechanism under one ground motion.
struct System<'a> {
    m: &'a Mechanism,
    ground: &'a GroundMotion,
    /// Friction coefficient of the contacts (their sticking is checked, not modelled past).
    mu: f64,
}

impl System<'_> {
    fn loading(&self, t: f64, phase: Phase, pos: &Gen) -> Loading {
        let scale = self.ground.weight_scale(self.m.g, t);
        let load_at = match phase {
            Phase::Pivot { edge, .. } => edge,
            // Held: added afterwards to the edge the body tips towards.
            Phase::Held { .. } => Edge::Left,
            Phase::Free => {
                let l = planar::point(pos, planar::rim(self.m, Edge::Left)).1;
                let r = planar::point(pos, planar::rim(self.m, Edge::Right)).1;
                if l <= r {
                    Edge::Left
                } else {
                    Edge::Right
                }
            }
        };
        Loading {
            g: self.m.g * scale,
            ground_accel: self.ground.accel(t),
            pivot_load: match phase {
                Phase::Held { .. } => 0.0,
                _ => self.m.pivot_load * scale,
            },
            load_at,
        }
    }

    fn dynamics(&self, phase: Phase, t: f64, y: &State) -> Dynamics {
        let (pos, vel) = split(y);
        let load = self.loading(t, phase, &pos);
        let mut d = planar::dynamics(self.m, phase.support(), &load, &pos, &vel);
        if let Phase::Held { .. } = phase {
            // The pivot load rests on the edge the body tips towards (the one carrying more).
            let l = self.m.pivot_load * self.ground.weight_scale(self.m.g, t);
            if d.normal_left >= d.normal_right {
                d.normal_left += l;
            } else {
                d.normal_right += l;
            }
        }
        d
    }

    fn rim_heights(&self, pos: &Gen) -> [f64; 2] {
        [Edge::Left, Edge::Right].map(|e| planar::point(pos, planar::rim(self.m, e)).1)
    }

    fn sample(&self, phase: Phase, t: f64, y: &State) -> Sample {
        let y = self.project(phase, y);
        let (pos, vel) = split(&y);
        let d = self.dynamics(phase, t, &y);
        let z = self.ground.accel(t);
        let [ul, ur] = self.rim_heights(&pos);
        let (x1, x1d) = planar::spring(self.m, &pos, &vel).unwrap_or((0.0, 0.0));
        let sloshing = self.m.sloshing.is_some();
        Sample {
            t,
            ground_accel: z,
            theta: pos[THETA],
            omega: vel[THETA],
            theta_ddot: d.acc[THETA],
            uplift_left: ul.max(0.0),
            uplift_right: ur.max(0.0),
            bulging_disp: x1,
            bulging_vel: x1d,
            bulging_abs_accel: self.oscillator_accel(&pos, &vel, &d.acc) + z,
            sloshing_disp: planar::sloshing_spring(self.m, &pos, &vel).map_or(0.0, |s| s.0),
            sloshing_abs_accel: if sloshing { d.acc[S] + z } else { 0.0 },
            base_shear: d.shear,
            reaction: d.reaction(),
            contact_left: d.normal_left,
            contact_right: d.normal_right,
            support: Support::from_touching(phase.touching()),
            slip: 0.0,
        }
    }

    /// Horizontal acceleration of the oscillator mass in the ground frame, m/s^2.
    fn oscillator_accel(&self, pos: &Gen, vel: &Gen, acc: &Gen) -> f64 {
        match &self.m.oscillator {
            None => 0.0,
            Some(o) if o.mode == OscillatorMode::Horizontal => acc[Q],
            Some(o) => {
                // X = x + q cos(theta) - H1 sin(theta).
                let (s, c) = pos[THETA].sin_cos();
                let (w, qd) = (vel[THETA], vel[Q]);
                acc[X] + acc[Q] * c
                    - 2.0 * qd * w * s
                    - pos[Q] * (s * acc[THETA] + c * w * w)
                    - o.height * (c * acc[THETA] - s * w * w)
            }
        }
    }

    /// Resolves an impact at `t` of the rim points `candidates` with the landing rule, and
    /// the support state that follows. `pivot` is the old pivot (landings from a pivot).
    fn impact(
        &self,
        t: f64,
        y: &State,
        candidates: [bool; 2],
        pivot: Option<Edge>,
        s: &OdeSettings,
    ) -> (State, Phase) {
        let t_now = t;
        let (mut pos, vel) = split(y);
        // The contact sits on the ground to the bisection's rounding: put it on it, so that a
        // rebound starts from height zero and its return is a crossing.
        let lowest = self
            .rim_heights(&pos)
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        if lowest < 0.0 {
            pos[Y] -= lowest;
        }
        let mut hold = 0.0;
        let vel_after = match (s.landing, pivot) {
            (LandingRule::Housner, Some(p)) => self.housner(&pos, &vel, p),
            (LandingRule::Rebound, Some(p)) => self.rebound(&pos, &vel, p, s.law.restitution),
            _ => {
                let load = self.loading(t, Phase::Free, &pos);
                let r = impact::settle(self.m, &pos, &vel, candidates, s.law, &load);
                hold = r.settles_in;
                r.vel
            }
        };
        // The support state: points at the ground that do not move away touch.
        let heights = self.rim_heights(&pos);
        let scale = 1e-9
            * vel[X]
                .abs()
                .max(vel[Y].abs())
                .max(vel[THETA].abs() * (self.m.half_width + self.m.body_height))
                .max(1e-9);
        let touching: [bool; 2] = std::array::from_fn(|i| {
            let e = [Edge::Left, Edge::Right][i];
            let vn = planar::point_velocity(&pos, &vel_after, planar::rim(self.m, e)).1;
            (candidates[i] || heights[i].abs() < 1e-12) && vn <= scale
        });
        let phase = match touching {
            [true, true] => Phase::Held {
                x: pos[X],
                until: t_now + hold,
            },
            [true, false] => Phase::Pivot {
                edge: Edge::Left,
                x: planar::point(&pos, planar::rim(self.m, Edge::Left)).0,
            },
            [false, true] => Phase::Pivot {
                edge: Edge::Right,
                x: planar::point(&pos, planar::rim(self.m, Edge::Right)).0,
            },
            [false, false] => Phase::Free,
        };
        let y_after = self.project(phase, &join(&pos, &vel_after));
        (y_after, phase)
    }

    /// Housner's rule: angular momentum of the whole system about the new pivot conserved;
    /// the riding mass keeps its momentum along the slider. A ratio <= 0 is a dead stop.
    fn housner(&self, pos: &Gen, vel: &Gen, old: Edge) -> Gen {
        let m = self.m;
        let a_old = -planar::rim(m, old).0;
        let a_new = -a_old;
        let w = vel[THETA];
        let mut num = m.body_inertia + m.body_mass * (a_new * a_old + m.body_cg_height.powi(2));
        let mut den = m.body_inertia + m.body_mass * (a_new * a_new + m.body_cg_height.powi(2));
        let riding = m.oscillator.filter(|o| o.mode == OscillatorMode::Riding);
        if let Some(o) = riding {
            let x1 = pos[Q];
            num += o.inertia + o.mass * ((a_new + x1) * (a_old + x1) + o.height.powi(2));
            den += o.inertia + o.mass * ((a_new + x1).powi(2) + o.height.powi(2));
        }
        let r = num / den;
        let (w_after, about) = if r > 0.0 {
            (r * w, old.other())
        } else {
            (0.0, old)
        };
        let q_dot = vel[Q] + riding.map_or(0.0, |o| o.height * (w_after - w));
        let x = planar::point(pos, planar::rim(m, about)).0;
        let osc = Oscillators {
            q_dot,
            ..Oscillators::of(pos, vel)
        };
        planar::pivot_state(m, about, x, pos[THETA], w_after, osc).1
    }

    /// The rebound rule `theta'+ = -e theta'-` about the old pivot.
    fn rebound(&self, pos: &Gen, vel: &Gen, old: Edge, e: f64) -> Gen {
        let m = self.m;
        let w = vel[THETA];
        let w_after = -e * w;
        let riding = m.oscillator.filter(|o| o.mode == OscillatorMode::Riding);
        let q_dot = vel[Q] + riding.map_or(0.0, |o| o.height * (w_after - w));
        let x = planar::point(pos, planar::rim(m, old)).0;
        let osc = Oscillators {
            q_dot,
            ..Oscillators::of(pos, vel)
        };
        planar::pivot_state(m, old, x, pos[THETA], w_after, osc).1
    }
}

/// Integrates `m` under `ground` from `t = 0` to `t_end` (s).
///
/// A non-zero initial rotation starts the body pivoting on the corresponding edge (positive:
/// left edge), at rest unless `init.omega` says otherwise.
pub fn simulate(
    m: &Mechanism,
    ground: &GroundMotion,
    init: InitialState,
    t_end: f64,
    settings: &OdeSettings,
) -> Result<OdeRun, OdeError> {
    let sys = System {
        m,
        ground,
        mu: settings.law.friction,
    };
    let b = m.half_width;
    let phase = if init.theta > 0.0 || (init.theta == 0.0 && init.omega > 0.0) {
        Phase::Pivot {
            edge: Edge::Left,
            x: -b,
        }
    } else if init.theta < 0.0 || init.omega < 0.0 {
        Phase::Pivot {
            edge: Edge::Right,
            x: b,
        }
    } else {
        Phase::Held { x: 0.0, until: 0.0 }
    };
    let y = sys.project(
        phase,
        &join(
            &[0.0, 0.0, init.theta, init.q, 0.0],
            &[0.0, 0.0, init.omega, init.q_dot, 0.0],
        ),
    );
    let mut log = EventLog::new(phase.touching()).with_base_width(2.0 * b);
    let dt_out = settings.output_dt;
    let mut series = Series::with_capacity((t_end / dt_out).round() as usize + 1);
    let mut impulses: Vec<(f64, f64)> = Vec::new();
    let run = HybridSettings::under(
        ground,
        t_end,
        dt_out,
        settings.tol,
        settings.max_steps,
        STALL_ADVANCE,
    );
    let mut failed = None;
    let reached = hybrid::run(
        &sys,
        phase,
        y,
        &run,
        |ph, ts, ys| series.push(&sys.sample(ph, ts, ys)),
        |s, event| match sys.on_event(s, event, settings, &mut log, &mut impulses) {
            Ok(flow) => flow,
            Err(e) => {
                failed = Some(e);
                Flow::Stop
            }
        },
    )?;
    if let Some(e) = failed {
        return Err(e);
    }
    hybrid::add_impulses(&mut series.theta_ddot, &impulses, dt_out);
    let events = log.finish(series.t.last().copied().unwrap_or(reached));
    Ok(OdeRun { series, events })
}

impl System<'_> {
    /// An event of the phase at `s`: onset, a landing, lift-off, overturning, an impact in
    /// flight; the state and phase after it go back into `s`, the facts into `log`, the jump
    /// of angular velocity into `impulses`.
    fn on_event(
        &self,
        s: &mut HybridState<Phase, { 2 * N }>,
        event: usize,
        settings: &OdeSettings,
        log: &mut EventLog,
        impulses: &mut Vec<(f64, f64)>,
    ) -> Result<Flow, OdeError> {
        let m = self.m;
        let t = s.t;
        let (pos, vel) = split(&s.y);
        match (s.phase, event) {
            (Phase::Held { x, .. }, i @ (0 | 1)) => {
                // Onset: the edge whose contact force reached zero lifts.
                let pivot = if i == 0 { Edge::Left } else { Edge::Right };
                s.phase = Phase::Pivot {
                    edge: pivot,
                    x: x + planar::rim(m, pivot).0,
                };
                s.y = self.project(s.phase, &s.y);
                log.contact(t, s.phase.touching(), [0.0, 0.0]);
            }
            (Phase::Pivot { edge, .. }, 0) => {
                // The other edge lands.
                let w_before = vel[THETA];
                let mut pos0 = pos;
                pos0[THETA] = 0.0;
                let y0 = self.project(s.phase, &join(&pos0, &vel));
                let (y1, next) = self.impact(t, &y0, [true, true], Some(edge), settings);
                let w_after = y1[N + THETA];
                impulses.push((t, w_after - w_before));
                log.impact(t, edge.other(), w_before, w_after);
                s.phase = next;
                s.y = y1;
                // Short first steps resolve a short rebound.
                s.h = s.h.min(1e-6);
                log.contact(t, s.phase.touching(), self.rim_heights(&split(&s.y).0));
            }
            (Phase::Pivot { .. }, 1) => {
                // The pivot would have to pull: the body leaves the ground.
                s.phase = Phase::Free;
                log.contact(t, s.phase.touching(), self.rim_heights(&pos));
            }
            (Phase::Pivot { edge, .. }, 2) => {
                log.overturned(t, edge);
                return Ok(Flow::Stop);
            }
            (Phase::Held { .. } | Phase::Pivot { .. }, _) => {
                return Err(OdeError::Slides { t, mu: self.mu });
            }
            (Phase::Free, i) => {
                let heights = self.rim_heights(&pos);
                let candidates: [bool; 2] =
                    std::array::from_fn(|k| k == i || heights[k].abs() < 1e-9);
                let w_before = vel[THETA];
                let (y1, next) = self.impact(t, &s.y, candidates, None, settings);
                let w_after = y1[N + THETA];
                impulses.push((t, w_after - w_before));
                for (k, e) in [Edge::Left, Edge::Right].into_iter().enumerate() {
                    if candidates[k] {
                        log.impact(t, e, w_before, w_after);
                    }
                }
                s.phase = next;
                s.y = y1;
                s.h = s.h.min(1e-6);
                log.contact(t, s.phase.touching(), self.rim_heights(&split(&s.y).0));
            }
        }
        Ok(Flow::Continue)
    }
}

impl HybridSystem<{ 2 * N }, 4> for System<'_> {
    type Phase = Phase;
    /// Puts the state on the constraints of `phase` (the body is rigidly held or pivots).
    fn project(&self, phase: Phase, y: &State) -> State {
        let (pos, vel) = split(y);
        match phase {
            Phase::Free => *y,
            Phase::Held { x, .. } => join(
                &[x, 0.0, 0.0, pos[Q], pos[S]],
                &[0.0, 0.0, 0.0, vel[Q], vel[S]],
            ),
            Phase::Pivot { edge, x } => {
                let (p, v) = planar::pivot_state(
                    self.m,
                    edge,
                    x,
                    pos[THETA],
                    vel[THETA],
                    Oscillators::of(&pos, &vel),
                );
                join(&p, &v)
            }
        }
    }
    fn deriv(&self, phase: Phase, t: f64, y: &State) -> State {
        let y = self.project(phase, y);
        let d = self.dynamics(phase, t, &y);
        std::array::from_fn(|i| if i < N { y[N + i] } else { d.acc[i - N] })
    }
    /// Event functions of `phase`: each positive until it fires (see the module docs).
    fn events(&self, phase: Phase, t: f64, y: &State) -> [f64; 4] {
        let y = self.project(phase, y);
        let (pos, _) = split(&y);
        let inf = f64::INFINITY;
        // Friction margin: mu times the normal force less the shear (the contacts stick).
        let grip = |d: &Dynamics| self.mu * d.reaction() - d.shear.abs();
        match phase {
            Phase::Held { until, .. } if t < until => [inf; 4],
            Phase::Held { .. } => {
                // Without the pivot load: it rests on the other edge.
                let (p, v) = split(&y);
                let load = Loading {
                    pivot_load: 0.0,
                    ..self.loading(t, phase, &p)
                };
                let d = planar::dynamics(self.m, Support3::Held, &load, &p, &v);
                [
                    d.normal_right,
                    d.normal_left,
                    inf,
                    grip(&self.dynamics(phase, t, &y)),
                ]
            }
            Phase::Pivot { edge, x } => {
                let d = self.dynamics(phase, t, &y);
                let side = match edge {
                    Edge::Left => 1.0,
                    Edge::Right => -1.0,
                };
                let cg = planar::weight_cg_x(self.m, &pos);
                [side * pos[THETA], d.normal(edge), side * (cg - x), grip(&d)]
            }
            Phase::Free => [
                planar::point(&pos, planar::rim(self.m, Edge::Left)).1,
                planar::point(&pos, planar::rim(self.m, Edge::Right)).1,
                inf,
                inf,
            ],
        }
    }
    /// An event due at once: a flat body that must lift, a pivot that cannot carry, a body
    /// past its overturning point, a landing point already at or below the ground and still
    /// approaching it (a state just after an impact sits on the ground to rounding, moving
    /// away: not due).
    fn due(&self, phase: Phase, t: f64, y: &State) -> Option<usize> {
        let now = self.events(phase, t, y);
        let (pos, vel) = split(&self.project(phase, y));
        (0..4).find(|&i| {
            now[i] < 0.0
                && match (phase, i) {
                    (Phase::Pivot { edge, .. }, 0) => {
                        let side = if edge == Edge::Left { 1.0 } else { -1.0 };
                        side * vel[THETA] < -1e-15
                    }
                    (Phase::Free, k) => {
                        // Approaching faster than rounding (a point that has just left the
                        // ground sits on it with a velocity of 1e-19 m/s either way).
                        let e = [Edge::Left, Edge::Right][k];
                        planar::point_velocity(&pos, &vel, planar::rim(self.m, e)).1 < -1e-12
                    }
                    _ => true,
                }
        })
    }
    fn phase_end(&self, phase: Phase) -> Option<f64> {
        match phase {
            Phase::Held { until, .. } => Some(until),
            _ => None,
        }
    }
}

impl From<HybridFailure> for OdeError {
    fn from(f: HybridFailure) -> Self {
        match f {
            HybridFailure::Integrator(f) => f.into(),
            HybridFailure::Budget { max, t } => OdeError::Budget { max, t },
            HybridFailure::Stalled { stalls, t } => OdeError::ImpactLoop(stalls, t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::BlockModel;

    fn block(w: f64, h: f64) -> Mechanism {
        Mechanism::block(&BlockModel {
            name: "b".into(),
            g: 9.81,
            width: w,
            height: h,
            depth: 1.0,
            density: 2000.0,
        })
    }

    fn still() -> GroundMotion {
        GroundMotion::pulse(0.0, 0.0, 0.0)
    }

    /// Free rocking released at theta0 = alpha/2: the first impact time and Housner's ratio
    /// (Newton's law at e = 0), and the same with the legacy Housner rule.
    #[test]
    fn housner_free_rocking() {
        let m = block(1.0, 4.0);
        let alpha = (0.25f64).atan();
        for landing in [LandingRule::Newton, LandingRule::Housner] {
            let run = simulate(
                &m,
                &still(),
                InitialState {
                    theta: alpha / 2.0,
                    ..Default::default()
                },
                2.0,
                &OdeSettings {
                    landing,
                    ..OdeSettings::default()
                },
            )
            .unwrap();
            let first = run.events.landings[0];
            // Exact quadrature (validate::fall_time): first impact at 0.698343 s.
            assert!(
                (first.t - 0.698343).abs() < 2e-6,
                "first impact {}",
                first.t
            );
            let r = first.omega_after / first.omega_before;
            assert!((r - 0.911765).abs() < 1e-6, "{landing:?}: ratio {r}");
            assert!(
                (first.omega_before.abs() - 0.39955).abs() < 1e-5,
                "{}",
                first.omega_before
            );
            assert!(run.events.hops.is_empty());
        }
    }

    /// A squat block (r < 0) stops dead at e = 0 and rebounds about its old edge at e > 0
    /// (theta'+ = -e theta'-), landing again on the same edge.
    #[test]
    fn squat_block_rebounds_about_its_old_edge() {
        let m = block(4.0, 2.0);
        let init = InitialState {
            theta: 0.1,
            ..Default::default()
        };
        let dead = simulate(&m, &still(), init, 1.5, &OdeSettings::default()).unwrap();
        assert_eq!(dead.events.landings.len(), 1);
        assert_eq!(dead.events.landings[0].omega_after, 0.0);
        assert_eq!(dead.series.theta.last().copied(), Some(0.0));
        let mut s = OdeSettings::default();
        s.law.restitution = 0.5;
        let bouncy = simulate(&m, &still(), init, 3.0, &s).unwrap();
        let l = bouncy.events.landings[0];
        assert!((l.restitution() - 0.5).abs() < 1e-9, "{l:?}");
        assert_eq!(l.edge, Edge::Right);
        assert!(bouncy.events.landings.iter().all(|l| l.edge == Edge::Right));
    }

    /// A slender block with e > 0 takes Newton's law "B alone": the corner rebounds and the
    /// block leaves the ground (1 - 1.5 (1 + e) sin^2 alpha); the flight is a hop, the corner
    /// lands again and its rebounds die out geometrically (bounces of that landing) into
    /// rocking about it.
    #[test]
    fn slender_block_hops_on_its_landing() {
        let m = block(1.0, 4.0);
        let alpha = (0.25f64).atan();
        let mut s = OdeSettings::default();
        s.law.restitution = 0.3;
        s.output_dt = 1e-4;
        let run = simulate(
            &m,
            &still(),
            InitialState {
                theta: alpha / 2.0,
                ..Default::default()
            },
            1.2,
            &s,
        )
        .unwrap();
        let ev = &run.events;
        let l = ev.landings[0];
        let expected = 1.0 - 1.5 * 1.3 * alpha.sin().powi(2);
        assert!(
            (l.omega_after / l.omega_before - expected).abs() < 1e-9,
            "{l:?} vs {expected}"
        );
        // The corner leaves at e |v_B| = 0.3 * 2b |omega|: a flight of about
        // 2 e v_B / g = 24 ms.
        let hop = ev.hops[0];
        assert!((hop.t - l.t).abs() < 1e-9, "{hop:?}");
        assert!(hop.duration > 0.02 && hop.duration < 0.03, "{hop:?}");
        // Its rebounds at e^k: flights of about 7.3 and 2.2 ms are bounces (within DEBOUNCE),
        // the next (0.7 ms) is shorter than impact::REST_TIME: the corner stays down.
        let second = ev.landings[1];
        assert_eq!(second.edge, Edge::Right);
        assert_eq!(second.bounces, 2, "{second:?}");
        // Then it rocks about the right edge: the left edge is up at the end.
        assert!(ev
            .uplifts
            .iter()
            .any(|u| u.edge == Edge::Left && u.t >= hop.t));
        assert_eq!(run.series.support.last(), Some(&Support::Right));
    }

    /// A block under a strong pulse falls over; the run stops at overturning.
    #[test]
    fn overturning_stops_the_run() {
        let m = block(1.0, 4.0);
        let g = GroundMotion::pulse(-6.0, 0.0, 2.0);
        let run = simulate(
            &m,
            &g,
            InitialState::default(),
            3.0,
            &OdeSettings::default(),
        )
        .unwrap();
        let o = run.events.overturned.expect("it must fall over");
        // A ground acceleration to the left pushes it right: pivot on the right edge.
        assert_eq!(o.edge, Edge::Right);
        assert!(run.series.t.last().unwrap() < &3.0);
        let alpha = (0.25f64).atan();
        let th = run.series.theta.last().unwrap().abs();
        assert!((th - alpha).abs() < 0.01, "{th} vs alpha {alpha}");
    }
}
