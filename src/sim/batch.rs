//! Several cases stepped in one Rapier world: one pipeline call per step for all of them.
//!
//! Why: a step of the tank scene costs about 4 us, and nearly all of it is Rapier's fixed
//! cost per pipeline call (the solver's stage machine for a single contact pair,
//! `tankrock bench --profile`); stepped in one world, cases share it (`tankrock bench`: the
//! sweep throughput by batch size).
//!
//! How: each case is a [`Scene`] whose bodies sit in the shared world in their own collision
//! group (a body touches only its own foundation). The world is lent to one case at a time
//! (`std::mem::swap` of the boxed world with the case's empty placeholder): every case sets
//! its forces and plans its step, the world takes one step, every case resolves its landing
//! within the step and reads its probes. Every world step has the same length (landings are
//! resolved on the bodies' own path, `landing::resolve_within`) and Rapier solves islands
//! apart, so a case's numbers are those of its own run, bit for bit (`tests/batch.rs`). A
//! case that ends (its end time, an overturn, an error) leaves the world.

use super::record::{Recorder, SimRun};
use super::{new_world, step_world, RapierStages, Scene, SimError, SimSettings, MAX_BATCH};
use crate::excitation::GroundMotion;
use crate::mechanism::{InitialState, Mechanism};

/// One case of [`run_batch`].
#[derive(Debug, Clone)]
pub struct RunSpec {
    /// The mechanism.
    pub mech: Mechanism,
    /// Its ground motion.
    pub ground: GroundMotion,
    /// Scene settings; the world settings ([`SimSettings::same_world`]) must be the first
    /// case's.
    pub settings: SimSettings,
    /// Initial state.
    pub init: InitialState,
    /// End time, s.
    pub t_end: f64,
}

/// A case in the shared world.
struct Running {
    scene: Scene,
    rec: Recorder,
}

/// Runs every case to its end time (or until it overturns), stepping them together in one
/// Rapier world; each result is what [`super::run`] gives for the case alone, bit for bit.
/// At most [`MAX_BATCH`] cases; a case whose world settings differ from the first case's is
/// an error of its own (the others run).
pub fn run_batch(cases: &[RunSpec]) -> Vec<Result<SimRun, SimError>> {
    let mut results: Vec<Option<Result<SimRun, SimError>>> = vec![None; cases.len()];
    let Some(first) = cases.first() else {
        return Vec::new();
    };
    if let Err(e) = super::check_settings(&first.settings) {
        return cases.iter().map(|_| Err(e.clone())).collect();
    }
    let mut world = new_world(&first.settings);
    let mut running: Vec<(usize, Running)> = Vec::new();
    for (k, c) in cases.iter().enumerate() {
        if k >= MAX_BATCH {
            results[k] = Some(Err(SimError::Setting(format!(
                "a batch holds at most {MAX_BATCH} cases; case {k} is beyond it"
            ))));
            continue;
        }
        if !c.settings.same_world(&first.settings) {
            results[k] = Some(Err(SimError::Setting(format!(
                "case {k} of a batch has other world settings than case 0 (dt, substeps, PGS iterations, contact, prediction distance): run it on its own"
            ))));
            continue;
        }
        match Scene::new_in(&mut world, k, &c.mech, &c.ground, &c.settings, c.init) {
            Ok(mut scene) => {
                let rec = Recorder::new(&scene, &c.mech, &c.ground, &c.settings, c.init, c.t_end);
                std::mem::swap(&mut world, &mut scene.world);
                if rec.remaining() == 0 {
                    lend(&mut world, &mut scene, |s| s.leave_world());
                    results[k] = Some(Ok(rec.finish(scene.time())));
                } else {
                    running.push((k, Running { scene, rec }));
                }
            }
            Err(e) => results[k] = Some(Err(e)),
        }
    }
    let mut stages = RapierStages::default();
    while !running.is_empty() {
        let mut plans = Vec::with_capacity(running.len());
        let mut lifted = Vec::with_capacity(running.len());
        for (_, r) in running.iter_mut() {
            let plan = lend(&mut world, &mut r.scene, |s| s.begin_step());
            lifted.push(r.scene.lifted_entry(&plan));
            plans.push(plan);
        }
        step_world(&mut world, &lifted, &mut stages);
        let mut k = 0;
        for plan in plans {
            let (_, r) = &mut running[k];
            let outcome = lend(&mut world, &mut r.scene, |s| {
                let go_on = match s.end_step(plan) {
                    Ok(x) => Ok(r.rec.record(s, x)),
                    Err(e) => Err(e),
                };
                if !matches!(go_on, Ok(true)) {
                    s.leave_world();
                }
                go_on
            });
            if let Ok(true) = outcome {
                k += 1;
                continue;
            }
            // The case has ended: out of the list (in place, the others keep their order).
            let (case, r) = running.remove(k);
            results[case] = Some(outcome.map(|_| r.rec.finish(r.scene.time())));
        }
    }
    results
        .into_iter()
        .map(|r| r.expect("every case ends with a result"))
        .collect()
}

/// Runs `f` on `scene` with the shared `world` lent to it.
fn lend<T>(
    world: &mut Box<rapier3d_f64::prelude::PhysicsWorld>,
    scene: &mut Scene,
    f: impl FnOnce(&mut Scene) -> T,
) -> T {
    std::mem::swap(world, &mut scene.world);
    let out = f(scene);
    std::mem::swap(world, &mut scene.world);
    out
}

impl Scene {
    /// Removes this case's bodies (and their colliders and joints) from the world it holds.
    fn leave_world(&mut self) {
        let handles = [
            Some(self.body),
            self.osc,
            self.slosh.map(|s| s.body),
            Some(self.foundation),
        ];
        for h in handles.into_iter().flatten() {
            self.world.remove_body(h);
        }
    }
}
