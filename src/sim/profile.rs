//! Where a step of the scene goes: wall time per phase of our stage and per stage of Rapier's
//! pipeline, summed over the steps (`tankrock bench --profile`).
//!
//! The timers run only in a build with the `profile` feature (`cargo build --release
//! --features profile`), which also turns on Rapier's own stage timers (its `profiler`
//! feature). In any other build every figure stays zero and the step carries no timer: the
//! profile costs nothing where it is not asked for.

use serde::Serialize;

/// Wall time of the scene's steps by phase, s (summed over [`StepProfile::steps`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct StepProfile {
    /// Steps profiled.
    pub steps: u64,
    /// Ours: spring state, gravity, ground pseudo-forces, pivot load and spring forces.
    pub forces_s: f64,
    /// Ours: holds and the landing check (the rim points' motion in generalized coordinates).
    pub landing_check_s: f64,
    /// Ours: the impact law at a landing (a step split there).
    pub impact_s: f64,
    /// Rapier's world steps, as a whole (two in a step split at a landing).
    pub world_s: f64,
    /// Ours: reading the contact manifolds and updating the contact states.
    pub contact_s: f64,
    /// Ours: the probes and the blow-up check.
    pub probe_s: f64,
    /// Rapier's stages inside [`StepProfile::world_s`] (zero without the `profile` feature).
    pub rapier: RapierStages,
}

/// Rapier's own stage timers (its `Counters`), summed over the world steps, s.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct RapierStages {
    /// Propagating user changes (forces, velocities and poses we set) into the pipeline.
    pub user_changes_s: f64,
    /// Broad phase (the BVH of the colliders' AABBs, before and after the solve).
    pub broad_phase_s: f64,
    /// Narrow phase: contact manifolds of the pair, our contact-modification hook.
    pub narrow_phase_s: f64,
    /// Islands: their construction and the solver's contact graph.
    pub islands_s: f64,
    /// The constraint solver: velocity constraints, integration of the velocities.
    pub solver_s: f64,
    /// Position update of the bodies and the colliders.
    pub update_s: f64,
    /// Continuous collision detection.
    pub ccd_s: f64,
    /// The whole pipeline step as Rapier times it.
    pub step_s: f64,
}

impl RapierStages {
    /// Adds the stage times of the world step just taken.
    pub(super) fn add(&mut self, c: &rapier3d_f64::counters::Counters) {
        let s = |t: &rapier3d_f64::counters::Timer| t.time().as_secs_f64();
        self.user_changes_s += s(&c.stages.user_changes);
        self.broad_phase_s += s(&c.cd.broad_phase_time) + s(&c.cd.final_broad_phase_time);
        self.narrow_phase_s += s(&c.cd.narrow_phase_time);
        self.islands_s +=
            s(&c.stages.island_construction_time) + s(&c.stages.island_constraints_collection_time);
        self.solver_s += s(&c.stages.solver_time);
        self.update_s += s(&c.stages.update_time);
        self.ccd_s += s(&c.stages.ccd_time);
        self.step_s += s(&c.step_time);
    }
}

/// A lap timer over the phases of one step: [`Laps::lap`] adds the time since the last lap to
/// a [`StepProfile`] slot. A no-op without the `profile` feature.
pub(super) struct Laps {
    #[cfg(feature = "profile")]
    last: std::time::Instant,
}

impl Laps {
    /// Starts timing now.
    #[inline]
    pub(super) fn start() -> Self {
        Laps {
            #[cfg(feature = "profile")]
            last: std::time::Instant::now(),
        }
    }

    /// Adds the time since the last lap (or the start) to `slot`, s.
    #[inline]
    pub(super) fn lap(&mut self, slot: &mut f64) {
        #[cfg(feature = "profile")]
        {
            let now = std::time::Instant::now();
            *slot += (now - self.last).as_secs_f64();
            self.last = now;
        }
        #[cfg(not(feature = "profile"))]
        let _ = slot;
    }
}
