//! A case's run from its steps: the probes as a series, the contact facts as events, to the
//! end time or until the body overturns ([`run`] for one case, [`super::run_batch`] for
//! several in one world).

use super::{ImpactMode, Scene, SimError, SimSettings};
use crate::events::{self, EventLog, Events};
use crate::excitation::GroundMotion;
use crate::mechanism::{InitialState, Mechanism};
use crate::probe::{Edge, Sample, Series, Support};

/// The result of a Rapier run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimRun {
    /// Probes, one per step (plus the initial state at `t = 0`).
    pub series: Series,
    /// Events.
    pub events: Events,
    /// Largest horizontal slip of the base relative to the foundation, m.
    pub max_slip: f64,
    /// Number of steps taken.
    pub steps: usize,
}

/// The series and events of one case, fed step by step.
pub(super) struct Recorder {
    /// Steps to take (`t_end / dt`).
    n: usize,
    series: Series,
    log: EventLog,
    max_slip: f64,
    steps: usize,
    /// Time at the start of the next step, s.
    t_start: f64,
    impact: ImpactMode,
}

impl Recorder {
    /// A recorder for `scene` (just built at `init`) run to `t_end`; the initial state is
    /// sample 0, its accelerations and forces, unknown before a step, are the first step's
    /// (`Series::hold_first_rates`).
    pub(super) fn new(
        scene: &Scene,
        mech: &Mechanism,
        ground: &GroundMotion,
        settings: &SimSettings,
        init: InitialState,
        t_end: f64,
    ) -> Self {
        let n = (t_end / settings.dt).round() as usize;
        let mut series = Series::with_capacity(n + 1);
        let (l, r) = scene.rim_points();
        series.push(&Sample {
            t: 0.0,
            ground_accel: ground.accel(0.0),
            theta: init.theta,
            omega: init.omega,
            theta_ddot: 0.0,
            uplift_left: l.y,
            uplift_right: r.y,
            bulging_disp: init.q,
            bulging_vel: init.q_dot,
            bulging_abs_accel: 0.0,
            sloshing_disp: 0.0,
            sloshing_abs_accel: 0.0,
            base_shear: 0.0,
            reaction: mech.total_weight() * ground.weight_scale(mech.g, 0.0),
            contact_left: 0.0,
            contact_right: 0.0,
            support: Support::from_touching(scene.touching()),
            slip: 0.0,
        });
        Recorder {
            n,
            series,
            log: EventLog::new(scene.touching()).with_base_width(2.0 * mech.half_width),
            max_slip: 0.0,
            steps: 0,
            t_start: 0.0,
            impact: settings.impact,
        }
    }

    /// Steps the run still has to take.
    pub(super) fn remaining(&self) -> usize {
        self.n - self.steps
    }

    /// Takes in the step `scene` has just taken (its probes `x`); returns whether the run
    /// goes on (steps remain and the body has not overturned).
    pub(super) fn record(&mut self, scene: &Scene, x: Sample) -> bool {
        self.steps += 1;
        let log = &mut self.log;
        // Facts in time order: the impact of the step, the lifts (their forces reached zero
        // at or after it), then the contact state at the step's end.
        if let Some((tau, landing, omega_before, omega_after)) = scene.last_impact() {
            let tc = self.t_start + tau;
            for (k, e) in [Edge::Left, Edge::Right].into_iter().enumerate() {
                if landing[k] {
                    log.impact(tc, e, omega_before, omega_after);
                }
            }
        }
        let lifted = scene.lifted_at();
        let mut order = [0usize, 1];
        order.sort_by(|&a, &b| {
            lifted[a]
                .unwrap_or(f64::INFINITY)
                .total_cmp(&lifted[b].unwrap_or(f64::INFINITY))
        });
        let mut state = log.touching();
        for k in order {
            if let Some(tl) = lifted[k] {
                state[k] = false;
                log.contact(tl, state, [x.uplift_left, x.uplift_right]);
            }
        }
        log.contact(x.t, scene.touching(), [x.uplift_left, x.uplift_right]);
        self.max_slip = self.max_slip.max(x.slip.abs());
        self.series.push(&x);
        self.t_start = scene.time();
        if let Some(edge) = scene.overturned() {
            log.overturned(x.t, edge);
            return false;
        }
        self.steps < self.n
    }

    /// The run, ended at `t_end` (s: the scene's time).
    pub(super) fn finish(mut self, t_end: f64) -> SimRun {
        self.series.hold_first_rates();
        let mut events = self.log.finish(t_end);
        if self.impact == ImpactMode::Solver {
            // Rapier's own solver reports no impulse: measure each landing from the series.
            for l in &mut events.landings {
                let (before, after) = events::measure_soft_landing(&self.series, l.t);
                l.omega_before = before;
                l.omega_after = after;
                l.omega_settled = after;
            }
        }
        SimRun {
            series: self.series,
            events,
            max_slip: self.max_slip,
            steps: self.steps,
        }
    }
}

/// Runs the scene to `t_end` (s), or until the body overturns. `progress` is called now and
/// then with the simulated time.
pub fn run(
    mech: &Mechanism,
    ground: &GroundMotion,
    settings: &SimSettings,
    init: InitialState,
    t_end: f64,
    mut progress: impl FnMut(f64),
) -> Result<SimRun, SimError> {
    let mut scene = Scene::new(mech, ground, settings, init)?;
    let mut rec = Recorder::new(&scene, mech, ground, settings, init, t_end);
    let every = (rec.remaining() / 200).max(1);
    let mut i = 0;
    while rec.remaining() > 0 {
        let x = scene.step()?;
        let t = x.t;
        let go_on = rec.record(&scene, x);
        if i % every == 0 {
            progress(t);
        }
        i += 1;
        if !go_on {
            break;
        }
    }
    Ok(rec.finish(scene.time()))
}
