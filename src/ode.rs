//! Direct integration of a [`Mechanism`], independent of Rapier: the ground truth for the
//! dynamics between landings.
//!
//! # Equations of motion (derived from the paper's Lagrangian, Eq. 1)
//!
//! Coordinates about the current pivot: `theta` (counter-clockwise positive) and the spring
//! coordinate `q`. The pivot is the left edge (`a = +b`, `theta >= 0`) or the right edge
//! (`a = -b`, `theta <= 0`), where `a` is the horizontal offset of the body's centre line from
//! the pivot. `g_s = g` times the gravity ramp. The ground acceleration `z''` acts as the
//! pseudo-force `-m z''` on every excited part (the analysis is in the ground's frame).
//!
//! **Riding oscillator** (the 2DOF model, `q = x_1` along the body's x axis at height `H_1`):
//!
//! ```text
//! m1 x1'' - m1 H1 theta'' = m1 (x1 + a) theta'^2 - m1 g_s sin(theta) - m1 z'' cos(theta)
//!                           - k x1 - c x1'                                           (Eq. 2)
//! -m1 H1 x1'' + [m1((a + x1)^2 + H1^2) + I1 + J_O] theta''
//!     = -2 m1 x1' theta' (x1 + a) - m1 g_s ((a + x1) cos(theta) - H1 sin(theta))
//!       - M g_s (a cos(theta) - H_c sin(theta))
//!       + z'' [m1 ((a + x1) sin(theta) + H1 cos(theta)) + M_e (a sin(theta) + H_e cos(theta))]   (Eq. 3)
//! ```
//!
//! with `J_O = I_c + M (b^2 + H_c^2)`. With `a = R sin(alpha)`, `H = R cos(alpha)` these are
//! exactly the printed Eq. (2) and (3) (our derivation agrees with them term by term), plus
//! the damping `c x1'` the paper leaves out of Eq. (2) on purpose, and with the body's weight
//! and excitation split (`M` weighs, only `M_e` is excited).
//!
//! **Horizontal oscillator** (the tank analogue, `q = X_b`, the bulging mass's horizontal
//! displacement in the ground frame): the spring stretch is
//! `x1 = X_b - (a (cos(theta) - 1) - H1 sin(theta))`, its rate
//! `x1' = X_b' + (a sin(theta) + H1 cos(theta)) theta'`, the spring force `F = k x1 + c x1'`,
//! and
//!
//! ```text
//! m_b X_b'' = -F - m_b z''
//! J_O theta'' = -(a sin(theta) + H1 cos(theta)) F - M g_s (a cos(theta) - H_c sin(theta))
//!               + M_e z'' (a sin(theta) + H_e cos(theta))
//! ```
//!
//! # Uplift onset (the exact moment balance; Eq. 4 as printed leaves a term out)
//!
//! While flat, the body is held and only the oscillator moves. The body lifts about the left
//! edge when the angular acceleration that pivoting would give is positive; with
//! `theta = theta' = 0` this is, for the riding oscillator,
//! `OM - RM > 0` with `OM = m_1 H_1 (x1'' + z'') + M_e H_e z''` (where
//! `m1 (x1'' + z'') = -(k x1 + c x1')`) and `RM = m_1 g (b + x_1) + M g b`. The printed
//! Eq. (4) has `RM = (m_1 R_1 sin(alpha_1) + m_2 R_2 sin(alpha_2)) g`: it leaves out
//! `m_1 g x_1`, the shift of the vibrant mass's weight. For the right edge, mirror
//! (`b -> -b`, and the moment must be negative). For the horizontal oscillator the bulging mass
//! has no weight: `OM = -H_1 F + M_e H_e z''`, `RM = M g b`.
//!
//! # Landings
//!
//! When `theta` returns to zero the landed edge hits the foundation:
//! - [`LandingRule::Housner`]: angular momentum of the whole system about the new pivot is
//!   conserved, and (riding) the vibrant mass keeps its momentum along the frictionless
//!   slider, `x1' - H1 theta'` unchanged. For the body and a riding mass at `x_1`:
//!   `theta'+ / theta'- = [I + M(H_c^2 - b^2) + m1((x1 + b)(x1 - b) + H1^2) + I1] /
//!   [I + M(H_c^2 + b^2) + m1((x1 -/+ b)^2 + H1^2) + I1]`; for a uniform block
//!   `1 - 1.5 sin^2(alpha)`. A ratio `<= 0` means the body cannot go on rocking about the new
//!   edge: a dead stop, it lands flat.
//! - [`LandingRule::Restitution`]: the landing edge rebounds, `theta'+ = -e theta'-` about
//!   the same pivot (what a contact restitution coefficient does); `e = 0` is a dead stop.
//!
//! # Integration
//!
//! Dormand-Prince 5(4) with adaptive steps (relative tolerance 1e-10) and its 4th-order dense
//! output; events (onset on either edge, landing) are located on the dense output by
//! bisection to 1e-12 s; steps stop at every kink of the ground motion. Outputs are sampled
//! on a uniform grid.

use crate::excitation::GroundMotion;
pub use crate::mechanism::InitialState;
use crate::mechanism::{Mechanism, OscillatorMode};
use crate::probe::{Edge, Events, Landing, Onset, Series, Support};

/// What happens when a lifted edge lands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LandingRule {
    /// Angular momentum about the new pivot conserved (Housner 1963).
    Housner,
    /// The landing edge rebounds with `theta'+ = -e theta'-` about the same pivot.
    Restitution(f64),
}

/// Settings of the direct integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OdeSettings {
    /// Output sample interval, s.
    pub output_dt: f64,
    /// Relative error tolerance per step.
    pub rtol: f64,
    /// Largest step, s.
    pub max_step: f64,
    /// Landing rule.
    pub landing: LandingRule,
    /// Angular velocity below which a rebound is taken as a dead stop, rad/s.
    pub min_rebound: f64,
}

impl Default for OdeSettings {
    fn default() -> Self {
        OdeSettings {
            output_dt: 1e-3,
            rtol: 1e-10,
            max_step: 2e-3,
            landing: LandingRule::Housner,
            min_rebound: 1e-7,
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
    #[error("the direct integration blew up at t = {t:.6} s (state {state:?})")]
    BlowUp {
        /// Time, s.
        t: f64,
        /// The offending state.
        state: [f64; 4],
    },
    /// The step size fell below its floor (a stiff or discontinuous problem).
    #[error(
        "the direct integration could not meet its tolerance at t = {t:.6} s (step below 1e-12 s)"
    )]
    StepTooSmall {
        /// Time, s.
        t: f64,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Flat,
    Pivot(Edge),
}

type State = [f64; 4];

/// The equations of motion of one mechanism under one ground motion.
struct System<'a> {
    m: &'a Mechanism,
    ground: &'a GroundMotion,
}

/// Accelerations and forces at one instant.
#[derive(Debug, Clone, Copy)]
struct Kinetics {
    theta_ddot: f64,
    q_ddot: f64,
    /// Spring stretch x1 and absolute horizontal acceleration of the oscillator mass.
    x1: f64,
    osc_abs_accel: f64,
    base_shear: f64,
    reaction: f64,
}

impl<'a> System<'a> {
    fn a_of(&self, edge: Edge) -> f64 {
        match edge {
            Edge::Left => self.m.half_width,
            Edge::Right => -self.m.half_width,
        }
    }

    fn kinetics(&self, phase: Phase, t: f64, y: &State) -> Kinetics {
        let m = self.m;
        let z = self.ground.accel(t);
        let gs = m.g * self.ground.gravity_scale(t);
        let (mm, hc, me, he) = (
            m.body_mass,
            m.body_cg_height,
            m.excited_mass,
            m.excited_cg_height,
        );
        let (th, w, q, qd) = (y[0], y[1], y[2], y[3]);
        match phase {
            Phase::Flat => {
                let (q_ddot, abs_acc, m1, weight1) = match &m.oscillator {
                    Some(o) => {
                        let qdd = (-o.stiffness() * q - o.damping() * qd) / o.mass - z;
                        let wt = if o.has_weight() { o.mass * gs } else { 0.0 };
                        (qdd, qdd + z, o.mass, wt)
                    }
                    None => (0.0, 0.0, 0.0, 0.0),
                };
                Kinetics {
                    theta_ddot: 0.0,
                    q_ddot,
                    x1: q,
                    osc_abs_accel: abs_acc,
                    base_shear: me * z + m1 * abs_acc,
                    reaction: mm * gs + weight1 + m.pivot_load,
                }
            }
            Phase::Pivot(edge) => {
                let a = self.a_of(edge);
                let (s, c) = th.sin_cos();
                let j_o = m.inertia_about_edge();
                // Body CG relative to the pivot and its acceleration terms.
                let rcx = a * c - hc * s;
                let rcy = a * s + hc * c;
                let (theta_ddot, q_ddot, x1, osc_abs, osc_fx, osc_fy) = match &m.oscillator {
                    None => {
                        let tdd = (-mm * gs * rcx + me * z * (a * s + he * c)) / j_o;
                        (tdd, 0.0, 0.0, 0.0, 0.0, 0.0)
                    }
                    Some(o) if o.mode == OscillatorMode::Riding => {
                        let (m1, h1, k, cd) = (o.mass, o.height, o.stiffness(), o.damping());
                        let u = a + q;
                        let fx = m1 * u * w * w - m1 * gs * s - m1 * z * c - k * q - cd * qd;
                        let ft =
                            -2.0 * m1 * qd * w * u - m1 * gs * (u * c - h1 * s) - mm * gs * rcx
                                + z * (m1 * (u * s + h1 * c) + me * (a * s + he * c));
                        let m11 = m1;
                        let m12 = -m1 * h1;
                        let m22 = m1 * (u * u + h1 * h1) + o.inertia + j_o;
                        let det = m11 * m22 - m12 * m12;
                        let qdd = (fx * m22 - m12 * ft) / det;
                        let tdd = (m11 * ft - m12 * fx) / det;
                        // Absolute acceleration of m1 (ground frame + z''): position
                        // X = u c - h1 s, Y = u s + h1 c.
                        let ax = qdd * c
                            - 2.0 * qd * w * s
                            - u * (s * tdd + c * w * w)
                            - h1 * (c * tdd - s * w * w);
                        let ay = qdd * s + 2.0 * qd * w * c + u * (c * tdd - s * w * w)
                            - h1 * (s * tdd + c * w * w);
                        // Horizontal absolute acceleration along the body's axis for the
                        // probe is the horizontal component + z''.
                        (tdd, qdd, q, ax + z, m1 * (ax + z), m1 * (ay + gs))
                    }
                    Some(o) => {
                        // Horizontal oscillator.
                        let (mb, h1, k, cd) = (o.mass, o.height, o.stiffness(), o.damping());
                        let lever = a * s + h1 * c;
                        let x1 = q - (a * (c - 1.0) - h1 * s);
                        let x1d = qd + lever * w;
                        let f = k * x1 + cd * x1d;
                        let qdd = -f / mb - z;
                        let tdd = (-lever * f - mm * gs * rcx + me * z * (a * s + he * c)) / j_o;
                        (tdd, qdd, x1, qdd + z, mb * (qdd + z), 0.0)
                    }
                };
                // Body CG acceleration (relative to the ground frame).
                let acx = -rcy * theta_ddot - rcx * w * w;
                let acy = rcx * theta_ddot - rcy * w * w;
                Kinetics {
                    theta_ddot,
                    q_ddot,
                    x1,
                    osc_abs_accel: osc_abs,
                    base_shear: mm * acx + me * z + osc_fx,
                    reaction: mm * (acy + gs) + osc_fy + m.pivot_load,
                }
            }
        }
    }

    fn deriv(&self, phase: Phase, t: f64, y: &State) -> State {
        let k = self.kinetics(phase, t, y);
        match phase {
            Phase::Flat => [0.0, 0.0, y[3], k.q_ddot],
            Phase::Pivot(_) => [y[1], k.theta_ddot, y[3], k.q_ddot],
        }
    }

    /// The lifting moment about `edge` while flat, signed so that positive means "lifts".
    fn lift_tendency(&self, edge: Edge, t: f64, y: &State) -> f64 {
        let m = self.m;
        let a = self.a_of(edge);
        let z = self.ground.accel(t);
        let gs = m.g * self.ground.gravity_scale(t);
        let (q, qd) = (y[2], y[3]);
        let body = -m.body_mass * gs * a + m.excited_mass * m.excited_cg_height * z;
        let moment = match &m.oscillator {
            None => body,
            Some(o) if o.mode == OscillatorMode::Riding => {
                // F_theta + H1 F_x at theta = theta' = 0.
                body - o.mass * gs * (a + q)
                    + o.mass * o.height * z
                    + o.height * (-o.mass * z - o.stiffness() * q - o.damping() * qd)
            }
            Some(o) => body - o.height * (o.stiffness() * q + o.damping() * qd),
        };
        match edge {
            Edge::Left => moment,
            Edge::Right => -moment,
        }
    }

    /// Event function of the current phase: (value, kind). Crossing from negative to positive
    /// (onset) or from positive to non-positive (landing, value = |theta| signed).
    fn events(&self, phase: Phase, t: f64, y: &State) -> [f64; 2] {
        match phase {
            Phase::Flat => [
                self.lift_tendency(Edge::Left, t, y),
                self.lift_tendency(Edge::Right, t, y),
            ],
            Phase::Pivot(Edge::Left) => [y[0], f64::NAN],
            Phase::Pivot(Edge::Right) => [-y[0], f64::NAN],
        }
    }
}

// Dormand-Prince 5(4) coefficients.
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
// Dense output coefficients (Hairer & Wanner, DOPRI5 "contd5").
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// One accepted step with its dense output.
struct Step {
    t0: f64,
    h: f64,
    rcont: [[f64; 4]; 5],
}

impl Step {
    fn eval(&self, t: f64) -> State {
        let s = ((t - self.t0) / self.h).clamp(0.0, 1.0);
        let s1 = 1.0 - s;
        let mut y = [0.0; 4];
        for (i, yi) in y.iter_mut().enumerate() {
            let r = &self.rcont;
            *yi = r[0][i] + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * r[4][i])));
        }
        y
    }
}

fn dopri_step(
    sys: &System<'_>,
    phase: Phase,
    t: f64,
    y: &State,
    k1: &State,
    h: f64,
) -> (State, State, f64, [State; 7]) {
    let mut k = [[0.0; 4]; 7];
    k[0] = *k1;
    for s in 1..7 {
        let mut ys = *y;
        for (i, v) in ys.iter_mut().enumerate() {
            for (j, kj) in k.iter().enumerate().take(s) {
                *v += h * A[s][j] * kj[i];
            }
        }
        k[s] = sys.deriv(phase, t + C[s] * h, &ys);
    }
    let mut y_new = *y;
    for (i, v) in y_new.iter_mut().enumerate() {
        for j in 0..6 {
            *v += h * A[6][j] * k[j][i];
        }
    }
    // Error estimate.
    let mut err: f64 = 0.0;
    let atol = 1e-14;
    for i in 0..4 {
        let mut e = 0.0;
        for j in 0..7 {
            e += h * E[j] * k[j][i];
        }
        let sc = atol + 1.0 * y[i].abs().max(y_new[i].abs());
        err = err.max((e / sc).abs());
    }
    (y_new, k[6], err, k)
}

fn dense(y0: &State, y1: &State, k: &[State; 7], h: f64) -> [[f64; 4]; 5] {
    let mut r = [[0.0; 4]; 5];
    for i in 0..4 {
        let dy = y1[i] - y0[i];
        let bspl = h * k[0][i] - dy;
        r[0][i] = y0[i];
        r[1][i] = dy;
        r[2][i] = bspl;
        r[3][i] = dy - h * k[6][i] - bspl;
        let mut d = 0.0;
        for j in 0..7 {
            d += D[j] * k[j][i];
        }
        r[4][i] = h * d;
    }
    r
}

/// Integrates `m` under `ground` from `t = 0` to `t_end` (s).
///
/// A non-zero initial rotation starts the body pivoting on the corresponding edge (positive:
/// left edge).
pub fn simulate(
    m: &Mechanism,
    ground: &GroundMotion,
    init: InitialState,
    t_end: f64,
    settings: &OdeSettings,
) -> Result<OdeRun, OdeError> {
    let sys = System { m, ground };
    let mut phase = if init.theta > 0.0 || (init.theta == 0.0 && init.omega > 0.0) {
        Phase::Pivot(Edge::Left)
    } else if init.theta < 0.0 || init.omega < 0.0 {
        Phase::Pivot(Edge::Right)
    } else {
        Phase::Flat
    };
    let mut y: State = [init.theta, init.omega, init.q, init.q_dot];
    let mut t = 0.0;
    let mut events = Events::default();
    let mut out = Series::default();
    let dt_out = settings.output_dt;
    let n_out = (t_end / dt_out).round() as usize;
    let mut next_out = 0usize;
    // Landing impulses to add to the raw angular acceleration: (time, delta omega).
    let mut impulses: Vec<(f64, f64)> = Vec::new();
    let breaks: Vec<f64> = ground
        .breakpoints()
        .into_iter()
        .filter(|b| *b > 0.0 && *b < t_end)
        .collect();
    let mut bi = 0usize;
    let mut h = settings.max_step.min(1e-4);
    let mut in_tension = false;

    // A flat body may need to lift at once (e.g. a block released on an inclined ground).
    if phase == Phase::Flat {
        if let Some(edge) = lifting_edge(&sys, t, &y) {
            start_uplift(&mut phase, edge, t, &mut events);
        }
    }

    let record = |out: &mut Series,
                  phase: Phase,
                  t: f64,
                  y: &State,
                  in_tension: &mut bool,
                  events: &mut Events| {
        let k = sys.kinetics(phase, t, y);
        let b2 = 2.0 * m.half_width;
        let (ul, ur, sup) = match phase {
            Phase::Flat => (0.0, 0.0, Support::Flat),
            Phase::Pivot(Edge::Left) => (0.0, b2 * y[0].max(0.0).sin(), Support::Left),
            Phase::Pivot(Edge::Right) => (b2 * (-y[0]).max(0.0).sin(), 0.0, Support::Right),
        };
        let tension = k.reaction < 0.0;
        if tension && !*in_tension {
            events.tension.push(t);
        }
        *in_tension = tension;
        out.t.push(t);
        out.ground_accel.push(ground.accel(t));
        out.theta.push(y[0]);
        out.omega.push(y[1]);
        out.theta_ddot.push(k.theta_ddot);
        out.theta_ddot_smooth.push(k.theta_ddot);
        out.uplift_left.push(ul);
        out.uplift_right.push(ur);
        out.bulging_disp.push(k.x1);
        out.bulging_abs_accel.push(k.osc_abs_accel);
        out.base_shear.push(k.base_shear);
        out.reaction.push(k.reaction);
        out.support.push(sup);
    };

    // Sample t = 0.
    record(&mut out, phase, 0.0, &y, &mut in_tension, &mut events);
    next_out += 1;

    let mut k1 = sys.deriv(phase, t, &y);
    let mut guard = 0usize;
    while t < t_end - 1e-15 {
        guard += 1;
        if guard > 50_000_000 {
            return Err(OdeError::StepTooSmall { t });
        }
        while bi < breaks.len() && breaks[bi] <= t + 1e-14 {
            bi += 1;
        }
        let limit = if bi < breaks.len() { breaks[bi] } else { t_end };
        let mut hh = h.min(settings.max_step).min(limit - t);
        let hit_limit = (limit - t) <= hh * (1.0 + 1e-12);
        if hit_limit {
            hh = limit - t;
        }
        let (y_new, k7, err, ks) = dopri_step(&sys, phase, t, &y, &k1, hh);
        if !y_new.iter().all(|v| v.is_finite()) {
            return Err(OdeError::BlowUp { t, state: y });
        }
        let tol = settings.rtol;
        if err > tol {
            h = hh * (0.9 * (tol / err).powf(0.2)).max(0.2);
            if h < 1e-12 {
                return Err(OdeError::StepTooSmall { t });
            }
            continue;
        }
        let t_new = if hit_limit { limit } else { t + hh };
        let step = Step {
            t0: t,
            h: t_new - t,
            rcont: dense(&y, &y_new, &ks, hh),
        };
        // Event location on the dense output.
        let ev0 = sys.events(phase, t, &y);
        let ev1 = sys.events(phase, t_new, &y_new);
        let mut event: Option<(f64, usize)> = None;
        for i in 0..2 {
            if ev1[i].is_nan() {
                continue;
            }
            let crossed = match phase {
                Phase::Flat => ev0[i] <= 0.0 && ev1[i] > 0.0,
                Phase::Pivot(_) => {
                    (ev0[i] > 0.0 && ev1[i] <= 0.0) || (ev0[i] == 0.0 && ev1[i] < 0.0)
                }
            };
            if crossed {
                let te = bisect(
                    |tt| sys.events(phase, tt, &step.eval(tt))[i],
                    t,
                    t_new,
                    phase,
                );
                if event.is_none_or(|(tb, _)| te < tb) {
                    event = Some((te, i));
                }
            }
        }
        let t_stop = event.map_or(t_new, |e| e.0);
        // Output samples up to t_stop.
        while next_out <= n_out && (next_out as f64) * dt_out <= t_stop + 1e-12 {
            let ts = next_out as f64 * dt_out;
            let ys = if ts >= t_new { y_new } else { step.eval(ts) };
            record(&mut out, phase, ts, &ys, &mut in_tension, &mut events);
            next_out += 1;
        }
        match event {
            None => {
                t = t_new;
                y = y_new;
                k1 = k7;
            }
            Some((te, i)) => {
                let ye = step.eval(te);
                t = te;
                y = ye;
                match phase {
                    Phase::Flat => {
                        let edge = if i == 0 { Edge::Left } else { Edge::Right };
                        y[0] = 0.0;
                        y[1] = 0.0;
                        start_uplift(&mut phase, edge, t, &mut events);
                    }
                    Phase::Pivot(pivot) => {
                        y[0] = 0.0;
                        let w_before = y[1];
                        land(&sys, &mut phase, pivot, &mut y, settings);
                        let w_after = y[1];
                        events.landings.push(Landing {
                            t,
                            edge: pivot.other(),
                            omega_before: w_before,
                            omega_after: w_after,
                        });
                        impulses.push((t, w_after - w_before));
                        if phase == Phase::Flat {
                            if let Some(edge) = lifting_edge(&sys, t, &y) {
                                start_uplift(&mut phase, edge, t, &mut events);
                            }
                        } else if let Phase::Pivot(p) = phase {
                            if p != pivot {
                                events.uplifts.push(Onset {
                                    t,
                                    edge: p.other(),
                                    pivot: p,
                                });
                            }
                        }
                    }
                }
                k1 = sys.deriv(phase, t, &y);
            }
        }
        if err > 0.0 {
            h = hh * (0.9 * (tol / err).powf(0.2)).clamp(0.2, 5.0);
        } else {
            h = hh * 5.0;
        }
    }
    // The raw angular acceleration carries each landing impulse as a one-sample spike of the
    // same area (what differencing a sampled angular velocity does).
    for (ti, dw) in impulses {
        let idx = ((ti / dt_out).round() as usize).min(out.len().saturating_sub(1));
        out.theta_ddot[idx] += dw / dt_out;
    }
    Ok(OdeRun {
        series: out,
        events,
    })
}

fn lifting_edge(sys: &System<'_>, t: f64, y: &State) -> Option<Edge> {
    let l = sys.lift_tendency(Edge::Left, t, y);
    let r = sys.lift_tendency(Edge::Right, t, y);
    if l > 0.0 && l >= r {
        Some(Edge::Left)
    } else if r > 0.0 {
        Some(Edge::Right)
    } else {
        None
    }
}

fn start_uplift(phase: &mut Phase, pivot: Edge, t: f64, events: &mut Events) {
    *phase = Phase::Pivot(pivot);
    let onset = Onset {
        t,
        edge: pivot.other(),
        pivot,
    };
    if events.onset.is_none() {
        events.onset = Some(onset);
    }
    events.uplifts.push(onset);
}

/// Applies the landing rule at `theta = 0`; updates the phase and the velocities.
fn land(sys: &System<'_>, phase: &mut Phase, pivot: Edge, y: &mut State, s: &OdeSettings) {
    let m = sys.m;
    let w_before = y[1];
    let riding = m.oscillator.filter(|o| o.mode == OscillatorMode::Riding);
    let (w_after, new_phase) = match s.landing {
        LandingRule::Housner => {
            let a_old = sys.a_of(pivot);
            let a_new = -a_old;
            let mut num = m.body_inertia + m.body_mass * (a_new * a_old + m.body_cg_height.powi(2));
            let mut den = m.body_inertia + m.body_mass * (a_new * a_new + m.body_cg_height.powi(2));
            if let Some(o) = riding {
                let x1 = y[2];
                num += o.inertia + o.mass * ((a_new + x1) * (a_old + x1) + o.height.powi(2));
                den += o.inertia + o.mass * ((a_new + x1).powi(2) + o.height.powi(2));
            }
            let r = num / den;
            if r > 0.0 && (r * w_before).abs() > s.min_rebound {
                (r * w_before, Phase::Pivot(pivot.other()))
            } else {
                (0.0, Phase::Flat)
            }
        }
        LandingRule::Restitution(e) => {
            let w = -e * w_before;
            if e > 0.0 && w.abs() > s.min_rebound {
                (w, Phase::Pivot(pivot))
            } else {
                (0.0, Phase::Flat)
            }
        }
    };
    if let Some(o) = riding {
        // The slider passes no impulse along its axis: x1' - H1 theta' is unchanged.
        y[3] += o.height * (w_after - w_before);
    }
    y[1] = w_after;
    *phase = new_phase;
}

/// Bisection for the crossing of `f` between `a` and `b` (f(a) on the "before" side).
fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, phase: Phase) -> f64 {
    let before = |v: f64| match phase {
        Phase::Flat => v <= 0.0,
        Phase::Pivot(_) => v > 0.0,
    };
    for _ in 0..200 {
        if b - a < 1e-13 {
            break;
        }
        let mid = 0.5 * (a + b);
        if before(f(mid)) {
            a = mid;
        } else {
            b = mid;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::BlockModel;

    fn block() -> Mechanism {
        Mechanism::block(&BlockModel {
            name: "b".into(),
            g: 9.81,
            width: 1.0,
            height: 4.0,
            depth: 1.0,
            density: 2000.0,
        })
    }

    /// Free rocking released at theta0 = alpha/2: the first impact time and Housner's ratio.
    #[test]
    fn housner_free_rocking() {
        let m = block();
        let alpha = (0.25f64).atan();
        let ground = GroundMotion::Pulse {
            amplitude: 0.0,
            start: 0.0,
            duration: 0.0,
        };
        let run = simulate(
            &m,
            &ground,
            InitialState {
                theta: alpha / 2.0,
                ..Default::default()
            },
            2.0,
            &OdeSettings::default(),
        )
        .unwrap();
        let first = run.events.landings[0];
        // shared task text: first impact at 0.698343 s for this block.
        assert!(
            (first.t - 0.698343).abs() < 2e-6,
            "first impact {}",
            first.t
        );
        let r = first.omega_after / first.omega_before;
        assert!((r - 0.911765).abs() < 1e-6, "ratio {r}");
        assert!(
            (first.omega_before.abs() - 0.39955).abs() < 1e-5,
            "{}",
            first.omega_before
        );
    }
}
