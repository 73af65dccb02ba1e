//! The Rapier scene: a [`Mechanism`] built in rapier3d (double precision) on a rigid
//! foundation, stepped under a [`GroundMotion`], probed every step.
//!
//! # What is built
//! - The foundation: a fixed box whose top face is `y = 0` (ground frame), or a kinematic box
//!   moving with the ground velocity (inertial frame, [`Frame::Inertial`]).
//! - The body: one dynamic rigid body with the mechanism's mass, CG and inertia given
//!   explicitly (colliders have zero density), rotations about X and Y locked so it moves in
//!   the X-Y plane (translation along Z is left free: locking it as well makes Rapier drop
//!   friction, see `shared/design/rapier-notes.md`). Its collider is chosen by
//!   [`ContactGeometry`].
//! - The oscillator:
//!   - riding (2DOF model): a dynamic body on a prismatic joint along the body's own X axis at
//!     height `H_1`, with gravity;
//!   - horizontal (tank analogue): a dynamic body free to move along X only (Y, Z and all
//!     rotations locked), gravity off, no collider.
//!
//!   The spring `k` and dashpot `c` act between the oscillator and its attachment point as an
//!   explicit force pair `F = k x_1 + c x_1'` recomputed every step (Rapier's implicit motor
//!   spring damps a 2.5 Hz oscillator numerically by more than the 1 % it should have).
//! - The ground motion (ground frame): the pseudo-force `-m z''(t)` on every excited
//!   part, applied at its centre of gravity; gravity is ramped for the FE protocol.
//! - The pivot load (tank analogue option): a vertical force at the lower rim point (at the
//!   edge the body tips towards when flat).
//!
//! # Probes
//! Every step: rotation (from the body's quaternion), angular velocity, angular acceleration
//! (the angular velocity differenced over the step: landing impulses included), uplift of the
//! two rim points of the excitation plane, the spring displacement and the oscillator's
//! absolute acceleration, and the contact force (normal and Coulomb friction impulses of the
//! solver's manifolds divided by `dt`). Events are found from these series by
//! [`crate::events::detect`].

mod settings;

pub use settings::{ContactGeometry, Frame, SimSettings};

use rapier3d_f64::prelude::*;

use crate::excitation::GroundMotion;
use crate::mechanism::{InitialState, Mechanism, OscillatorMode};
use crate::probe::{Series, Support};

/// An error of the Rapier simulation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A probe became NaN or infinite, or the body flew off.
    #[error("the Rapier simulation blew up at t = {t:.6} s ({what})")]
    BlowUp {
        /// Time, s.
        t: f64,
        /// What was found.
        what: String,
    },
    /// A setting is out of range.
    #[error("invalid simulation setting: {0}")]
    Setting(String),
}

/// The Rapier scene of one mechanism under one ground motion.
pub struct Scene {
    world: PhysicsWorld,
    mech: Mechanism,
    ground: GroundMotion,
    settings: SimSettings,
    body: RigidBodyHandle,
    body_collider: ColliderHandle,
    foundation: RigidBodyHandle,
    foundation_collider: ColliderHandle,
    osc: Option<RigidBodyHandle>,
    osc_rest_x: f64,
    attach_rest_x: f64,
    t: f64,
    steps: u64,
    prev_omega: f64,
    prev_osc_vx: f64,
    last_support: Support,
    foundation_rest_x: f64,
    last_slip: f64,
}

/// One probe sample (see [`Series`] for the meaning of each field).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time at the end of the step, s.
    pub t: f64,
    /// Ground acceleration applied during the step, m/s^2.
    pub ground_accel: f64,
    /// Rotation, rad.
    pub theta: f64,
    /// Angular velocity, rad/s.
    pub omega: f64,
    /// Angular acceleration over the step, rad/s^2.
    pub theta_ddot: f64,
    /// Lift of the left rim point, m.
    pub uplift_left: f64,
    /// Lift of the right rim point, m.
    pub uplift_right: f64,
    /// Spring displacement, m.
    pub bulging_disp: f64,
    /// Absolute horizontal acceleration of the oscillator, m/s^2.
    pub bulging_abs_accel: f64,
    /// Horizontal contact force on the body, N.
    pub base_shear: f64,
    /// Vertical contact force on the body, N.
    pub reaction: f64,
    /// Horizontal slip of the body's base centre, m (relative to the foundation).
    pub slip: f64,
}

impl Scene {
    /// Builds the scene with the body at `init` (a non-zero rotation tilts it about the edge
    /// it pivots on: positive about the left edge).
    pub fn new(
        mech: &Mechanism,
        ground: &GroundMotion,
        settings: &SimSettings,
        init: InitialState,
    ) -> Result<Self, SimError> {
        check_settings(settings)?;
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, -mech.g * ground.gravity_scale(0.0), 0.0);
        let ip = &mut world.integration_parameters;
        ip.dt = settings.dt;
        ip.num_solver_iterations = settings.substeps;
        ip.num_internal_pgs_iterations = settings.pgs_iterations;
        let soft = SpringCoefficients::new(settings.contact_hz, settings.contact_damping);
        ip.contact_softness = soft;
        ip.static_contact_softness = soft;
        ip.normalized_prediction_distance = settings.prediction_distance;
        ip.contact_recycling = false;
        ip.friction_model = FrictionModel::Coulomb;
        ip.length_unit = 1.0;

        let b = mech.half_width;
        let extent = 4.0 * b.max(mech.body_height) + 10.0;
        let foundation_builder =
            match settings.frame {
                Frame::Ground => RigidBodyBuilder::fixed(),
                Frame::Inertial => RigidBodyBuilder::kinematic_velocity_based()
                    .linvel(Vector::new(ground.velocity(0.0), 0.0, 0.0)),
            }
            .translation(Vector::new(0.0, -1.0, 0.0));
        let foundation = world.insert_body(foundation_builder);
        let foundation_collider = world.insert_collider(
            ColliderBuilder::cuboid(extent, 1.0, extent)
                .friction(settings.friction)
                .restitution(settings.restitution)
                .friction_combine_rule(CoefficientCombineRule::Max)
                .restitution_combine_rule(CoefficientCombineRule::Max),
            Some(foundation),
        );

        // Initial pose: rotate about the pivot edge.
        let pivot_x = if init.theta > 0.0 { -b } else { b };
        let (s, c) = init.theta.sin_cos();
        let origin = Vector::new(pivot_x - c * pivot_x, -s * pivot_x, 0.0);
        let rot = Rotation::from_rotation_z(init.theta);
        // The body starts at rest relative to the foundation.
        let base_v = match settings.frame {
            Frame::Ground => 0.0,
            Frame::Inertial => ground.velocity(0.0),
        };
        let com_local = Vector::new(0.0, mech.body_cg_height, 0.0);
        let com_world = origin + rot * com_local;
        let pivot_world = Vector::new(pivot_x, 0.0, 0.0);
        let rel = com_world - pivot_world;
        let com_vel = Vector::new(-init.omega * rel.y + base_v, init.omega * rel.x, 0.0);
        let i = mech.body_inertia;
        let body_builder = if settings.anchored {
            RigidBodyBuilder::fixed()
        } else {
            RigidBodyBuilder::dynamic()
        };
        let body = world.insert_body(
            body_builder
                .pose(Pose::from_parts(origin, rot))
                .locked_axes(LockedAxes::ROTATION_LOCKED_X | LockedAxes::ROTATION_LOCKED_Y)
                .additional_mass_properties(MassProperties::new(
                    com_local,
                    mech.body_mass,
                    Vector::new(i, i, i),
                ))
                .linvel(com_vel)
                .angvel(Vector::new(0.0, 0.0, init.omega))
                .can_sleep(false),
        );
        let collider = base_collider(mech, settings)?
            .density(0.0)
            .friction(settings.friction)
            .restitution(settings.restitution)
            .friction_combine_rule(CoefficientCombineRule::Max)
            .restitution_combine_rule(CoefficientCombineRule::Max);
        let body_collider = world.insert_collider(collider, Some(body));

        let mut osc = None;
        let mut osc_rest_x = 0.0;
        let attach_rest_x;
        if let Some(o) = &mech.oscillator {
            let anchor_local = Vector::new(0.0, o.height, 0.0);
            let anchor_world = origin + rot * anchor_local;
            attach_rest_x = anchor_world.x;
            match o.mode {
                OscillatorMode::Riding => {
                    let pos = anchor_world + rot * Vector::new(init.q, 0.0, 0.0);
                    osc_rest_x = anchor_world.x;
                    // Rapier needs a positive rotational inertia on a jointed body: a point
                    // mass gets 1e-6 of the body's inertia about its edge.
                    let i1 = o.inertia.max(1e-6 * mech.inertia_about_edge());
                    let h = world.insert_body(
                        RigidBodyBuilder::dynamic()
                            .pose(Pose::from_parts(pos, rot))
                            .locked_axes(
                                LockedAxes::ROTATION_LOCKED_X | LockedAxes::ROTATION_LOCKED_Y,
                            )
                            .additional_mass_properties(MassProperties::new(
                                Vector::ZERO,
                                o.mass,
                                Vector::new(i1, i1, i1),
                            ))
                            .linvel(
                                Vector::new(base_v, 0.0, 0.0)
                                    + rot * Vector::new(init.q_dot, 0.0, 0.0),
                            )
                            .can_sleep(false),
                    );
                    let joint = PrismaticJointBuilder::new(Vector::X)
                        .local_anchor1(anchor_local)
                        .local_anchor2(Vector::ZERO);
                    world.insert_impulse_joint(body, h, joint);
                    osc = Some(h);
                }
                OscillatorMode::Horizontal => {
                    osc_rest_x = anchor_world.x;
                    let h = world.insert_body(
                        RigidBodyBuilder::dynamic()
                            .translation(Vector::new(anchor_world.x + init.q, o.height, 0.0))
                            .locked_axes(
                                LockedAxes::TRANSLATION_LOCKED_Y
                                    | LockedAxes::TRANSLATION_LOCKED_Z
                                    | LockedAxes::ROTATION_LOCKED,
                            )
                            .gravity_scale(0.0)
                            .additional_mass_properties(MassProperties::new(
                                Vector::ZERO,
                                o.mass,
                                Vector::new(1.0, 1.0, 1.0),
                            ))
                            .linvel(Vector::new(base_v + init.q_dot, 0.0, 0.0))
                            .can_sleep(false),
                    );
                    osc = Some(h);
                }
            }
        } else {
            attach_rest_x = 0.0;
        }
        let mut scene = Scene {
            world,
            mech: mech.clone(),
            ground: ground.clone(),
            settings: *settings,
            body,
            body_collider,
            foundation,
            foundation_collider,
            osc,
            osc_rest_x,
            attach_rest_x,
            t: 0.0,
            steps: 0,
            prev_omega: init.omega,
            prev_osc_vx: 0.0,
            foundation_rest_x: 0.0,
            last_slip: 0.0,
            last_support: if init.theta > 0.0 {
                Support::Left
            } else if init.theta < 0.0 {
                Support::Right
            } else {
                Support::Flat
            },
        };
        scene.prev_osc_vx = scene.osc_vx();
        Ok(scene)
    }

    /// Advances one step of the bare Rapier world: no ground motion, spring, pivot load or
    /// probes (the baseline of `tankrock bench`).
    pub fn step_bare(&mut self) {
        self.world.step();
        self.steps += 1;
        self.t = self.steps as f64 * self.settings.dt;
    }

    /// Raises the body by `dy` (m) without changing its velocity (for drop tests).
    pub fn lift_body(&mut self, dy: f64) {
        let b = &mut self.world.bodies[self.body];
        let t = b.translation() + Vector::new(0.0, dy, 0.0);
        b.set_translation(t, true);
    }

    /// Mechanical energy of the body (kinetic plus potential energy of its weight above the
    /// foundation top), J. Ground frame, full gravity.
    pub fn body_energy(&self) -> f64 {
        let b = &self.world.bodies[self.body];
        let v = b.linvel();
        let w = b.angvel();
        let com = b.center_of_mass();
        0.5 * self.mech.body_mass * v.length_squared()
            + 0.5 * self.mech.body_inertia * w.z * w.z
            + self.mech.body_mass * self.mech.g * com.y
    }

    /// Vertical velocity of the body's centre of mass, m/s.
    pub fn body_velocity_y(&self) -> f64 {
        self.world.bodies[self.body].linvel().y
    }

    /// Current simulated time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    fn osc_vx(&self) -> f64 {
        self.osc.map_or(0.0, |h| self.world.bodies[h].linvel().x)
    }

    fn foundation_x(&self) -> f64 {
        self.world.bodies[self.foundation].translation().x
    }

    /// The rim points of the excitation plane in world coordinates (left, right).
    fn rim_points(&self) -> (Vector, Vector) {
        let pose = self.world.bodies[self.body].position();
        let b = self.mech.half_width;
        (
            pose.transform_point(Vector::new(-b, 0.0, 0.0)),
            pose.transform_point(Vector::new(b, 0.0, 0.0)),
        )
    }

    /// Spring stretch and rate.
    fn spring_state(&self) -> Option<(f64, f64)> {
        let o = self.mech.oscillator.as_ref()?;
        let h = self.osc?;
        let body = &self.world.bodies[self.body];
        let osc = &self.world.bodies[h];
        let pose = body.position();
        let anchor = pose.transform_point(Vector::new(0.0, o.height, 0.0));
        match o.mode {
            OscillatorMode::Riding => {
                let axis = pose.rotation * Vector::X;
                let d = osc.translation() - anchor;
                let v = osc.linvel() - body.velocity_at_point(osc.translation());
                Some((d.dot(axis), v.dot(axis)))
            }
            OscillatorMode::Horizontal => {
                let x1 = (osc.translation().x - self.osc_rest_x) - (anchor.x - self.attach_rest_x);
                let v = osc.linvel().x - body.velocity_at_point(anchor).x;
                Some((x1, v))
            }
        }
    }

    /// Advances one step and returns the probes at its end.
    pub fn step(&mut self) -> Result<Sample, SimError> {
        let dt = self.settings.dt;
        // Rapier's step is symplectic Euler (kick with the forces at the start of the step,
        // then drift): time-dependent forces are evaluated at the start of the step, which
        // makes the positions second-order accurate (leapfrog).
        let z = self.ground.accel(self.t);
        let gs = self.ground.gravity_scale(self.t);
        self.world.gravity = Vector::new(0.0, -self.mech.g * gs, 0.0);
        let ground_frame = self.settings.frame == Frame::Ground;
        if !ground_frame {
            let v = self.ground.velocity(self.t + dt);
            self.world.bodies[self.foundation].set_linvel(Vector::new(v, 0.0, 0.0), true);
        }
        let spring = self.spring_state();
        let (rim_l, rim_r) = self.rim_points();
        let mech = &self.mech;
        {
            let body = &mut self.world.bodies[self.body];
            body.reset_forces(false);
            body.reset_torques(false);
            if ground_frame {
                let p =
                    body.position()
                        .transform_point(Vector::new(0.0, mech.excited_cg_height, 0.0));
                body.add_force_at_point(Vector::new(-mech.excited_mass * z, 0.0, 0.0), p, false);
            }
            if mech.pivot_load > 0.0 {
                let at = match self.last_support {
                    Support::Left => rim_l,
                    Support::Right => rim_r,
                    Support::Airborne => {
                        if rim_l.y <= rim_r.y {
                            rim_l
                        } else {
                            rim_r
                        }
                    }
                    Support::Flat => {
                        // The edge the body tips towards: the sign of the overturning moment
                        // of the spring and the pseudo-forces about the base (counter-clockwise
                        // positive tips it onto the left edge). Never the lower rim point: the
                        // load would sink that edge and pin itself there.
                        let f_spring = spring.map_or(0.0, |(x, v)| {
                            let o = mech.oscillator.unwrap();
                            o.stiffness() * x + o.damping() * v
                        });
                        let h1 = mech.oscillator.map_or(0.0, |o| o.height);
                        let pseudo = if ground_frame { z } else { 0.0 };
                        let tip =
                            -(h1 * f_spring) + mech.excited_mass * mech.excited_cg_height * pseudo;
                        if tip >= 0.0 {
                            rim_l
                        } else {
                            rim_r
                        }
                    }
                };
                body.add_force_at_point(Vector::new(0.0, -mech.pivot_load * gs, 0.0), at, false);
            }
        }
        if let (Some(o), Some(h), Some((x1, v1))) = (mech.oscillator, self.osc, spring) {
            let f = o.stiffness() * x1 + o.damping() * v1;
            let pose = *self.world.bodies[self.body].position();
            let osc_pos = self.world.bodies[h].translation();
            let dir = match o.mode {
                OscillatorMode::Riding => pose.rotation * Vector::X,
                OscillatorMode::Horizontal => Vector::X,
            };
            let at = match o.mode {
                OscillatorMode::Riding => osc_pos,
                OscillatorMode::Horizontal => pose.transform_point(Vector::new(0.0, o.height, 0.0)),
            };
            {
                let osc = &mut self.world.bodies[h];
                osc.reset_forces(false);
                let pseudo = if ground_frame { -o.mass * z } else { 0.0 };
                osc.add_force(-dir * f + Vector::new(pseudo, 0.0, 0.0), false);
            }
            self.world.bodies[self.body].add_force_at_point(dir * f, at, false);
        }

        self.world.step();
        self.steps += 1;
        self.t = self.steps as f64 * dt;
        let t = self.t;

        let body = &self.world.bodies[self.body];
        let q = body.rotation();
        let theta = 2.0 * q.z.atan2(q.w);
        let omega = body.angvel().z;
        let theta_ddot = (omega - self.prev_omega) / dt;
        self.prev_omega = omega;
        let (rim_l, rim_r) = self.rim_points();
        let top = self.world.bodies[self.foundation].translation().y + 1.0;
        let (uplift_left, uplift_right) = (rim_l.y - top, rim_r.y - top);
        let osc_vx = self.osc_vx();
        let osc_acc = (osc_vx - self.prev_osc_vx) / dt + if ground_frame { z } else { 0.0 };
        self.prev_osc_vx = osc_vx;
        let (x1, _) = self.spring_state().unwrap_or((0.0, 0.0));
        let (fx, fy) = self.contact_force();
        let b = self.mech.half_width;
        let dx = self.foundation_x() - self.foundation_rest_x;
        let thr = self.settings.uplift_threshold;
        // Slip: horizontal displacement of the edge(s) on the ground relative to the foundation.
        let slip = match (uplift_left > thr, uplift_right > thr) {
            (false, false) => 0.5 * (rim_l.x + rim_r.x) - dx,
            (false, true) => rim_l.x + b - dx,
            (true, false) => rim_r.x - b - dx,
            (true, true) => self.last_slip,
        };
        self.last_slip = slip;

        self.last_support = Support::from_uplift(uplift_left, uplift_right, thr);
        let sample = Sample {
            t,
            ground_accel: z,
            theta,
            omega,
            theta_ddot,
            uplift_left,
            uplift_right,
            bulging_disp: x1,
            bulging_abs_accel: osc_acc,
            base_shear: fx,
            reaction: fy,
            slip,
        };
        let scale = 10.0 * (self.mech.half_width + self.mech.body_height);
        if ![
            theta,
            omega,
            theta_ddot,
            uplift_left,
            uplift_right,
            x1,
            osc_acc,
            fx,
            fy,
        ]
        .iter()
        .all(|v| v.is_finite())
        {
            return Err(SimError::BlowUp {
                t,
                what: "a probe is NaN or infinite".into(),
            });
        }
        if uplift_left.abs().max(uplift_right.abs()) > scale {
            return Err(SimError::BlowUp {
                t,
                what: format!("the body left the foundation (uplift {uplift_left:.3} m / {uplift_right:.3} m)"),
            });
        }
        Ok(sample)
    }

    /// The contact force of the foundation on the body over the last step, (horizontal,
    /// vertical), N: normal impulses along the manifold normal plus the Coulomb friction
    /// impulses in world space, divided by `dt`.
    fn contact_force(&self) -> (f64, f64) {
        let Some(pair) = self
            .world
            .narrow_phase
            .contact_pair(self.body_collider, self.foundation_collider)
        else {
            return (0.0, 0.0);
        };
        // Impulses are reported as applied to the pair's first collider.
        let sign = if pair.collider1 == self.body_collider {
            1.0
        } else {
            -1.0
        };
        let mut f = Vector::ZERO;
        for m in pair.solver_manifolds() {
            let n = m.data.normal;
            for p in &m.points {
                let d = &p.data;
                // Total friction impulse of the step, in the direction of the last substep's
                // world-space friction impulse.
                let total = d.tangent_impulse.norm();
                let w = d.warmstart_tangent_world;
                let wn = w.length();
                let tangent = if wn > 0.0 {
                    w * (total / wn)
                } else {
                    Vector::ZERO
                };
                f += -n * d.impulse + tangent;
            }
        }
        let f = f * (sign / self.settings.dt);
        (f.x, f.y)
    }
}

fn check_settings(s: &SimSettings) -> Result<(), SimError> {
    let pos = |name: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(SimError::Setting(format!(
                "{name} must be positive, got {v}"
            )))
        }
    };
    pos("dt", s.dt)?;
    pos("contact frequency", s.contact_hz)?;
    pos("contact damping ratio", s.contact_damping)?;
    pos("uplift threshold", s.uplift_threshold)?;
    if !(s.prediction_distance.is_finite() && s.prediction_distance >= 0.0) {
        return Err(SimError::Setting(format!(
            "prediction distance must be >= 0, got {}",
            s.prediction_distance
        )));
    }
    if s.pgs_iterations == 0 || s.pgs_iterations > 256 {
        return Err(SimError::Setting(format!(
            "PGS iterations must be 1..=256, got {}",
            s.pgs_iterations
        )));
    }
    if s.substeps == 0 || s.substeps > 64 {
        return Err(SimError::Setting(format!(
            "substeps must be 1..=64, got {}",
            s.substeps
        )));
    }
    if !(s.friction.is_finite() && s.friction >= 0.0) {
        return Err(SimError::Setting(format!(
            "friction must be >= 0, got {}",
            s.friction
        )));
    }
    if !(s.restitution.is_finite() && (0.0..=1.0).contains(&s.restitution)) {
        return Err(SimError::Setting(format!(
            "restitution must be in [0, 1], got {}",
            s.restitution
        )));
    }
    if let ContactGeometry::Hull(n) = s.geometry {
        if !(4..=1024).contains(&n) || n % 2 != 0 {
            return Err(SimError::Setting(format!(
                "a hull needs an even number of sides in 4..=1024, got {n}"
            )));
        }
    }
    Ok(())
}

fn base_collider(mech: &Mechanism, s: &SimSettings) -> Result<ColliderBuilder, SimError> {
    let b = mech.half_width;
    let h = mech.body_height;
    let half_depth = mech.depth / 2.0;
    Ok(match s.geometry {
        ContactGeometry::Cuboid => ColliderBuilder::cuboid(b, h / 2.0, half_depth)
            .translation(Vector::new(0.0, h / 2.0, 0.0)),
        ContactGeometry::Cylinder => {
            ColliderBuilder::cylinder(h / 2.0, b).translation(Vector::new(0.0, h / 2.0, 0.0))
        }
        ContactGeometry::Hull(n) => {
            let mut pts = Vec::with_capacity(2 * n as usize);
            for k in 0..n {
                let phi = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                let (sn, cs) = phi.sin_cos();
                pts.push(Vector::new(b * cs, 0.0, b * sn));
                pts.push(Vector::new(b * cs, h, b * sn));
            }
            ColliderBuilder::convex_hull(&pts)
                .ok_or_else(|| SimError::Setting(format!("could not build a {n}-sided hull")))?
        }
    })
}

/// The result of a Rapier run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimRun {
    /// Probes, one per step (plus the initial state at `t = 0`).
    pub series: Series,
    /// Largest horizontal slip of the base relative to the foundation, m.
    pub max_slip: f64,
    /// Number of steps taken.
    pub steps: usize,
}

/// Runs the scene to `t_end` (s). `progress` is called now and then with the simulated time.
pub fn run(
    mech: &Mechanism,
    ground: &GroundMotion,
    settings: &SimSettings,
    init: InitialState,
    t_end: f64,
    mut progress: impl FnMut(f64),
) -> Result<SimRun, SimError> {
    let mut scene = Scene::new(mech, ground, settings, init)?;
    let n = (t_end / settings.dt).round() as usize;
    let mut s = Series::default();
    let thr = settings.uplift_threshold;
    let push = |s: &mut Series, x: &Sample| {
        s.t.push(x.t);
        s.ground_accel.push(x.ground_accel);
        s.theta.push(x.theta);
        s.omega.push(x.omega);
        s.theta_ddot.push(x.theta_ddot);
        s.theta_ddot_smooth.push(x.theta_ddot);
        s.uplift_left.push(x.uplift_left);
        s.uplift_right.push(x.uplift_right);
        s.bulging_disp.push(x.bulging_disp);
        s.bulging_abs_accel.push(x.bulging_abs_accel);
        s.base_shear.push(x.base_shear);
        s.reaction.push(x.reaction);
        s.support
            .push(Support::from_uplift(x.uplift_left, x.uplift_right, thr));
    };
    // The initial state as sample 0 (forces unknown before the first step: the static weight).
    let (l, r) = scene.rim_points();
    let init_sample = Sample {
        t: 0.0,
        ground_accel: ground.accel(0.0),
        theta: init.theta,
        omega: init.omega,
        theta_ddot: 0.0,
        uplift_left: l.y,
        uplift_right: r.y,
        bulging_disp: init.q,
        bulging_abs_accel: 0.0,
        base_shear: 0.0,
        reaction: mech.total_weight() * ground.gravity_scale(0.0),
        slip: 0.0,
    };
    push(&mut s, &init_sample);
    let mut max_slip: f64 = 0.0;
    let every = (n / 200).max(1);
    for i in 0..n {
        let x = scene.step()?;
        max_slip = max_slip.max(x.slip.abs());
        push(&mut s, &x);
        if i % every == 0 {
            progress(x.t);
        }
    }
    Ok(SimRun {
        series: s,
        max_slip,
        steps: n,
    })
}
