//! The impact stage of the Rapier scene ([`super::ImpactMode::Law`]): Newton's impact law
//! ([`crate::impact`]) applied to the Rapier bodies at the instant a lifted rim point reaches
//! the ground.
//!
//! Why a stage: Rapier's solver resolves an impact with one projected Gauss-Seidel pass over
//! soft, warm-started contacts and an end-of-step restitution pass over the "new" contact
//! points only, without friction and without the other edge; it meets Housner's rule only for
//! slender blocks and does not deliver a set restitution (`tests/README.md`, "Landings"). The
//! stage solves the impact exactly on the mechanism's own mass matrix and hands Rapier bodies
//! whose rim points already obey it, so that the step's contacts have nothing left to add.
//!
//! How: at the start of a step, a rim point that carried no contact force in the last step
//! and would reach the ground within this step at its current approach speed `v` lands after
//! `tau = height / v`. The world takes the whole step with that point out of the solver;
//! then the bodies' state at the contact is taken from the step (symplectic Euler with the
//! step's mean acceleration, what a world step of `tau` would give), the law sets the
//! velocities of the body (and of a riding oscillator, which takes its share through the
//! joint), and the rest of the step is one symplectic Euler step with the accelerations
//! after the impact ([`Scene::resolve_within`]). The bodies' state is read into the
//! generalized coordinates of [`crate::planar`] and written back from them. (The first
//! builds split the world step at the contact into two Rapier steps; with every world step
//! of the same length, cases can share one world, [`super::run_batch`], and nothing needs
//! the warm start rescaled after a short remainder.)
//!
//! Until the stage has landed it, a lifted rim point's contacts are kept from the solver by a
//! contact-modification hook ([`LiftedEdges`]): Rapier's speculative contacts would otherwise
//! start the impact a step early (measured: a corner 1.4 steps of travel above the ground
//! already took a solver impulse) and resolve part of it their own way.

use rapier3d_f64::prelude::*;

use super::Scene;
use crate::impact::{self, Law};
use crate::mechanism::OscillatorMode;
use crate::planar::{self, Gen, Loading, Support3, Q, S, THETA, X, Y};
use crate::probe::Edge;

/// Steps for which a body the impact law has brought to a dead stop (both rim points at rest
/// on the ground) is kept at rest, unless the held state needs the ground to pull first.
///
/// The warm start of the steps after an impact carries the contact's load distribution from
/// before it (all of it on the old pivot); pinned for a few steps, Rapier's contact shares the
/// load out before the body can move on it. Measured on the paper's tank at dt 1e-4 s (FE,
/// the dead stop on the right edge at 2.0476 s): without it the old pivot pushed the tank off
/// the landed edge (left contact 4.98e8 N against its 2.73e8 N share), the edge chattered for
/// 0.8 ms and a re-landing started a 2 ms hop; the second uplift came out 1.05 % off the
/// direct integration. Every check and test holds with 2 to 4 steps at dt 5e-5 and 1e-4 s;
/// 1 step is too few at 1e-4 s, and 1 ms (10 steps there) delays a landing under El Centro by
/// 2.1 ms (`tests/README.md`, "Longer steps").
pub const DEAD_STOP_HOLD_STEPS: f64 = 3.0;

/// A landing the stage will resolve in this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Due {
    /// Time from the start of the step to the contact, s (`0 <= tau <= dt`).
    pub tau: f64,
    /// The rim points that land (left, right).
    pub landing: [bool; 2],
}

/// One impact resolved by the stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Resolved {
    /// Time from the start of the step to the contact, s.
    pub tau: f64,
    /// The rim points that landed (left, right).
    pub landing: [bool; 2],
    /// Angular velocity at the contact, before the impact, rad/s.
    pub omega_before: f64,
    /// Angular acceleration just after the impact, rad/s^2.
    pub theta_ddot_after: f64,
    /// The rim points the law sends up (left, right): a rebounding landing point, or the
    /// old pivot lifting as the body rotates on about the landed edge.
    pub leaving: [bool; 2],
}

/// The impact law's result in the stage's terms.
struct Law3 {
    /// What the stage reports.
    resolved: Resolved,
    /// The velocities after the impact, half a step back (symplectic Euler's stored ones).
    vel_back: Gen,
    /// The accelerations just after the impact.
    acc_after: Gen,
}

/// The support state of the contact flags (left, right).
fn support_of(touching: [bool; 2]) -> Support3 {
    match touching {
        [true, true] => Support3::Held,
        [true, false] => Support3::Pivot(Edge::Left),
        [false, true] => Support3::Pivot(Edge::Right),
        [false, false] => Support3::Free,
    }
}

/// One case's entry in the contact-modification hook.
#[derive(Debug, Clone, Copy)]
pub(super) struct Lifted {
    /// The body's collider.
    pub body_collider: ColliderHandle,
    /// The body's rigid body.
    pub body: RigidBodyHandle,
    /// Which edges' contacts to drop (left, right).
    pub lifted: [bool; 2],
    /// A round base of this radius (m): its solver contacts are put on the rim points of
    /// the excitation plane, `(+-radius, 0, 0)` in the body frame (see [`LiftedEdges`]).
    pub rim: Option<f64>,
}

/// Puts the solver contact `c` at the body point `on_body` (world) over the ground's top at
/// height `top` (m): anchors on the body and straight below on the ground, in the pair's
/// order (`body_first`), and the gap between them as its distance. Both contact hooks (the
/// plane's round base, [`LiftedEdges`], and the 3D rim, `space3d::scene`) place their points
/// so.
pub(crate) fn place_contact(c: &mut SolverContact, body_first: bool, on_body: Vector, top: f64) {
    let g = Vector::new(on_body.x, top, on_body.z);
    if body_first {
        c.anchor1 = on_body;
        c.anchor2 = g;
    } else {
        c.anchor1 = g;
        c.anchor2 = on_body;
    }
    c.dist = on_body.y - top;
}

/// The contact-modification hook, for every case of the world: drops the solver contacts of
/// the rim points that are off the ground and not yet landed by the stage; on a round base
/// ([`super::ContactGeometry::Cylinder`]) moves each solver contact to the rim point of its
/// side. parry approximates a cylinder's flat cap by an inscribed square whose corners
/// follow the contact, so its contact points sit inside the rim (up to `R / sqrt 2` from
/// the axis); the rim of a round base rocking in the plane touches the ground at its two
/// extreme points only, which is where the contact goes (with its distance to the ground
/// there, each point keeping its own warm start).
pub(super) struct LiftedEdges<'a> {
    /// The cases of the world.
    pub cases: &'a [Lifted],
}

impl PhysicsHooks for LiftedEdges<'_> {
    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        let Some(case) = self
            .cases
            .iter()
            .find(|c| context.collider1 == c.body_collider || context.collider2 == c.body_collider)
        else {
            return;
        };
        if !case.lifted.iter().any(|&l| l) && case.rim.is_none() {
            return;
        }
        let body_first = context.collider1 == case.body_collider;
        let pose = *context.bodies[case.body].position();
        let lifted = case.lifted;
        let rim = case.rim;
        if let Some(m) = context.rigid_mut() {
            // Inside the hook the anchors are world-space points.
            m.solver_contacts.retain(|c| {
                let p = if body_first { c.anchor1 } else { c.anchor2 };
                let local = pose.inverse_transform_point(p);
                let edge = usize::from(local.x >= 0.0);
                !lifted[edge]
            });
            if let Some(r) = rim {
                for c in m.solver_contacts.iter_mut() {
                    let (on_body, on_ground) = if body_first {
                        (c.anchor1, c.anchor2)
                    } else {
                        (c.anchor2, c.anchor1)
                    };
                    let local = pose.inverse_transform_point(on_body);
                    let x = if local.x >= 0.0 { r } else { -r };
                    let p = pose.transform_point(Vector::new(x, 0.0, 0.0));
                    place_contact(c, body_first, p, on_ground.y);
                }
            }
        }
    }
}

impl Scene {
    /// The body's (and a riding oscillator's) state as generalized coordinates relative to the
    /// foundation (see [`crate::planar`]); a horizontal oscillator, which an impact leaves
    /// alone, is given as zero.
    pub(super) fn generalized(&self) -> (Gen, Gen) {
        let body = &self.world.bodies[self.body];
        let o = body.translation();
        let q = body.rotation();
        let theta = 2.0 * q.z.atan2(q.w);
        let w = body.angvel().z;
        let com = body.center_of_mass();
        let v_com = body.linvel();
        let vf = self.foundation_velocity_x();
        // v_O = v_com - omega x (com - O).
        let r = com - o;
        let v_o = (v_com.x + w * r.y - vf, v_com.y - w * r.x);
        let dx = self.foundation_x() - self.foundation_rest_x;
        let (qq, qd) = match (self.mech.oscillator, self.osc) {
            (Some(osc), _) if osc.mode == OscillatorMode::Riding => {
                self.spring_state().unwrap_or((0.0, 0.0))
            }
            // The bulging mass's own horizontal displacement and velocity.
            (Some(_), Some(h)) => {
                let b = &self.world.bodies[h];
                (b.translation().x - self.osc_rest_x - dx, b.linvel().x - vf)
            }
            _ => (0.0, 0.0),
        };
        let (ss, sd) = match &self.slosh {
            Some(h) => {
                let b = &self.world.bodies[h.body];
                (b.translation().x - h.rest_x - dx, b.linvel().x - vf)
            }
            None => (0.0, 0.0),
        };
        ([o.x - dx, o.y, theta, qq, ss], [v_o.0, v_o.1, w, qd, sd])
    }

    /// Whether the body at rest on both edges would need the ground to pull on one of them now
    /// (the held state's normal forces, [`planar::dynamics`]): a dead-stop hold ends there, as
    /// the direct integration's held phase does at its onset event.
    pub(super) fn held_needs_tension(&self) -> bool {
        let (pos, vel) = self.generalized();
        let load = self.loading(&pos);
        let d = planar::dynamics(
            &self.mech,
            Support3::Held,
            &load,
            &pos,
            &[0.0, 0.0, 0.0, vel[Q], vel[S]],
        );
        !(d.normal_left > 0.0 && d.normal_right > 0.0)
    }

    /// Keeps the body at rest on both edges (during [`Scene::hold_until`]): its velocity is set
    /// to zero, a riding oscillator keeps its own motion along the slider.
    pub(super) fn hold_at_rest(&mut self) {
        let (_, vel) = self.generalized();
        self.set_generalized_velocity(&[0.0, 0.0, 0.0, vel[Q], vel[S]]);
    }

    /// Sets the Rapier body (and a riding oscillator) to the generalized state `pos`, `vel`;
    /// a horizontal oscillator is left alone.
    fn set_generalized(&mut self, pos: &Gen, vel: &Gen) {
        let dx = self.foundation_x() - self.foundation_rest_x;
        let rot = Rotation::from_rotation_z(pos[THETA]);
        let body = &mut self.world.bodies[self.body];
        let z = body.translation().z;
        let origin = Vector::new(pos[X] + dx, pos[Y], z);
        body.set_position(Pose::from_parts(origin, rot), true);
        if let (Some(h), Some(osc)) = (self.osc, self.mech.oscillator) {
            if osc.mode == OscillatorMode::Riding {
                let anchor = origin + rot * Vector::new(0.0, osc.height, 0.0);
                let rider = &mut self.world.bodies[h];
                rider.set_position(
                    Pose::from_parts(anchor + rot * Vector::new(pos[Q], 0.0, 0.0), rot),
                    true,
                );
            }
        }
        self.set_generalized_velocity(vel);
    }

    /// Sets the Rapier bodies' velocities from generalized velocities (relative to the
    /// foundation); positions are left alone.
    fn set_generalized_velocity(&mut self, vel: &Gen) {
        let vf = self.foundation_velocity_x();
        let w = vel[THETA];
        let body = &mut self.world.bodies[self.body];
        let o = body.translation();
        let r = body.center_of_mass() - o;
        let v_com = Vector::new(vel[X] - w * r.y + vf, vel[Y] + w * r.x, 0.0);
        body.set_linvel(v_com, true);
        body.set_angvel(Vector::new(0.0, 0.0, w), true);
        let rot = *body.rotation();
        if let (Some(h), Some(osc)) = (self.osc, self.mech.oscillator) {
            if osc.mode == OscillatorMode::Riding {
                let rider = &mut self.world.bodies[h];
                let r1 = rider.translation() - o;
                let axis = rot * Vector::X;
                let v1 =
                    Vector::new(vel[X] - w * r1.y + vf, vel[Y] + w * r1.x, 0.0) + axis * vel[Q];
                rider.set_linvel(v1, true);
                rider.set_angvel(Vector::new(0.0, 0.0, w), true);
            }
        }
    }

    /// The loading at the start of the step (gravity ramp, ground acceleration, pivot load at
    /// the lower rim point), in the foundation's frame (where the generalized coordinates
    /// are measured: the ground acceleration is a pseudo-force there in either build).
    fn loading(&self, pos: &Gen) -> Loading {
        let scale = self.ground.weight_scale(self.mech.g, self.t);
        let lower = if planar::point(pos, planar::rim(&self.mech, Edge::Left)).1
            <= planar::point(pos, planar::rim(&self.mech, Edge::Right)).1
        {
            Edge::Left
        } else {
            Edge::Right
        };
        Loading {
            g: self.mech.g * scale,
            ground_accel: self.ground.accel(self.t),
            pivot_load: self.mech.pivot_load * scale,
            load_at: lower,
        }
    }

    /// Height above the foundation top (m) and vertical velocity (m/s) of each rim point,
    /// from the body's pose and velocity directly (this runs every step of a rocking phase;
    /// the foundation moves horizontally only).
    pub(super) fn rim_motion(&self) -> [(f64, f64); 2] {
        let body = &self.world.bodies[self.body];
        let top = self.world.bodies[self.foundation].translation().y + 1.0;
        let b = self.mech.half_width;
        [-b, b].map(|x| {
            let p = body.position().transform_point(Vector::new(x, 0.0, 0.0));
            (p.y - top, body.velocity_at_point(p).y)
        })
    }

    /// The landing in the step that starts now, if a rim point that is off the ground
    /// (`touching` false) reaches it within `dt`.
    pub(super) fn landing_due(&self, touching: [bool; 2], dt: f64) -> Option<Due> {
        let motion = self.rim_motion();
        let tau: [Option<f64>; 2] = std::array::from_fn(|i| {
            let (y, v) = motion[i];
            (!touching[i] && v < 0.0 && y + v * dt <= 0.0).then(|| (y.max(0.0) / -v).min(dt))
        });
        let first = tau.iter().flatten().copied().reduce(f64::min)?;
        Some(Due {
            tau: first,
            landing: std::array::from_fn(|i| tau[i].is_some_and(|t| t <= first + 1e-12)),
        })
    }

    /// Applies the impact law to a landing within the step just taken, on the bodies' own
    /// path: the world has advanced the whole step `dt` from `start` (the generalized state at
    /// the step's start) with the landing point out of the solver; the state at the contact,
    /// `tau` into the step, is that of symplectic Euler with the step's mean acceleration
    /// (`v(tau) = v0 + tau a`, `u(tau) = u0 + tau v(tau)`, what a world step of length `tau`
    /// gives); the law acts there, and the rest of the step, `dt - tau`, is one symplectic
    /// Euler step with the accelerations after the impact. The body (and a riding
    /// oscillator) are then set to the end of the step; a horizontal oscillator, which the
    /// impact leaves alone, keeps the world's step.
    ///
    /// The first build split the world step at the contact instead (two Rapier steps of
    /// `tau` and `dt - tau`); with every world step of the same length, cases can share one
    /// world without one case's landing splitting another's step.
    pub(super) fn resolve_within(&mut self, due: Due, start: (Gen, Gen)) -> Resolved {
        let dt = self.settings.dt;
        let tau = due.tau;
        let (pos0, vel0) = start;
        let (_, vel1) = self.generalized();
        let vel_tau: Gen = std::array::from_fn(|k| vel0[k] + tau * (vel1[k] - vel0[k]) / dt);
        let pos_tau: Gen = std::array::from_fn(|k| pos0[k] + tau * vel_tau[k]);
        let r = self.resolve(due, self.touching, &pos_tau, &vel_tau);
        let rest = dt - tau;
        let vel_end: Gen = std::array::from_fn(|k| r.vel_back[k] + rest * r.acc_after[k]);
        let pos_end: Gen = std::array::from_fn(|k| pos_tau[k] + rest * vel_end[k]);
        self.set_generalized(&pos_end, &vel_end);
        r.resolved
    }

    /// Applies the impact law to the landing points `landing` at the state `pos`, `vel_step`
    /// (symplectic Euler's: the velocity half a step behind), with the points that touched
    /// in the last step (`touching`) and any other point at the ground as candidates.
    fn resolve(&mut self, due: Due, touching: [bool; 2], pos: &Gen, vel_step: &Gen) -> Law3 {
        let (pos, vel_step) = (*pos, *vel_step);
        let landing = due.landing;
        let heights =
            [Edge::Left, Edge::Right].map(|e| planar::point(&pos, planar::rim(&self.mech, e)).1);
        let candidates: [bool; 2] =
            std::array::from_fn(|i| landing[i] || touching[i] || heights[i].abs() < 1e-9);
        let s = &self.settings;
        let law = Law {
            restitution: s.restitution,
            friction: s.friction,
        };
        let load = self.loading(&pos);
        // Rapier's velocities are symplectic Euler's: the mean velocity over the last step,
        // half a step behind its positions. The law acts on the velocity at the contact, a
        // half step of acceleration ahead; the result goes back half a step of the motion
        // after the impact (both errors would be first order in dt: a landing's rebound
        // arrived 1.3 steps early per flight without this, `tests/README.md`).
        let half = 0.5 * s.dt;
        let before = support_of(touching);
        let a_pre = planar::dynamics(&self.mech, before, &load, &pos, &vel_step).acc;
        let vel: Gen = std::array::from_fn(|k| vel_step[k] + half * a_pre[k]);
        let r = impact::settle(&self.mech, &pos, &vel, candidates, law, &load);
        let tiny = 1e-12;
        let after = support_of(std::array::from_fn(|i| {
            candidates[i] && r.normal_velocity[i] <= tiny
        }));
        let load_after = Loading {
            load_at: match after {
                Support3::Pivot(e) => e,
                _ => load.load_at,
            },
            ..load
        };
        let a_post = match after {
            Support3::Held => [0.0; planar::N],
            _ => planar::dynamics(&self.mech, after, &load_after, &pos, &r.vel).acc,
        };
        let vel_back: Gen = std::array::from_fn(|k| r.vel[k] - half * a_post[k]);
        if r.settles_in > 0.0 && after == Support3::Held {
            // A rebound sequence replaced by its limit: the body stays at rest on both edges
            // until the sequence would have died out.
            self.hold_until = self.t + due.tau + r.settles_in;
        }
        if after == Support3::Held {
            // A dead stop: see `DEAD_STOP_HOLD_STEPS`.
            self.rest_until = self.t + due.tau + DEAD_STOP_HOLD_STEPS * self.settings.dt;
        }
        Law3 {
            resolved: Resolved {
                tau: due.tau,
                landing,
                omega_before: vel[THETA],
                theta_ddot_after: a_post[THETA],
                leaving: std::array::from_fn(|i| candidates[i] && r.normal_velocity[i] > tiny),
            },
            vel_back,
            acc_after: a_post,
        }
    }
}
