//! The scene's bodies, inserted into a world one part at a time: the foundation, the body in
//! its initial pose, the oscillator (riding on a prismatic joint, or a horizontal mass), the
//! sloshing mass. [`super::Scene::build`] puts them together.

use rapier3d_f64::prelude::*;

use super::{Frame, ImpactMode, SimError, SimSettings, STEPS_PER_SPRING_PERIOD};
use crate::excitation::GroundMotion;
use crate::mechanism::{InitialState, Mechanism, Oscillator, OscillatorMode};

/// A mass that moves horizontally only, tied by an explicit spring to the body (the sloshing
/// mass; the horizontal bulging mass is built the same way).
#[derive(Debug, Clone, Copy)]
pub(super) struct Horizontal {
    pub body: RigidBodyHandle,
    /// Its x at rest, m.
    pub rest_x: f64,
    /// The x of the body point it is tied to at rest, m.
    pub attach_rest_x: f64,
}

/// The checks a scene's build makes before it touches a world: the settings, an oscillator
/// period the explicit spring can follow, a finite initial state.
pub(super) fn check(
    mech: &Mechanism,
    settings: &SimSettings,
    init: InitialState,
) -> Result<(), SimError> {
    super::check_settings(settings)?;
    if let Some(o) = mech.oscillator {
        // The spring force is explicit, set once per step: symplectic Euler is stable
        // below dt = T / pi and accurate to a per cent below T / 20.
        if o.period < STEPS_PER_SPRING_PERIOD * settings.dt {
            return Err(SimError::Setting(format!(
                "the oscillator's period {} s spans fewer than {STEPS_PER_SPRING_PERIOD} steps of dt = {} s: its explicit spring force would be inaccurate or unstable; lower --dt to {} s or less",
                o.period,
                settings.dt,
                o.period / STEPS_PER_SPRING_PERIOD
            )));
        }
    }
    if ![init.theta, init.omega, init.q, init.q_dot]
        .iter()
        .all(|v| v.is_finite())
    {
        return Err(SimError::Setting(format!(
            "the initial state must be finite, got theta {} rad, omega {} rad/s, q {} m, q' {} m/s",
            init.theta, init.omega, init.q, init.q_dot
        )));
    }
    Ok(())
}

/// The foundation: a box whose top face is `y = 0`, fixed (ground frame) or moving with the
/// ground velocity (inertial frame).
pub(super) fn insert_foundation(
    world: &mut PhysicsWorld,
    mech: &Mechanism,
    ground: &GroundMotion,
    settings: &SimSettings,
    groups: InteractionGroups,
) -> (RigidBodyHandle, ColliderHandle) {
    let extent = 4.0 * mech.half_width.max(mech.body_height) + 10.0;
    let builder = match settings.frame {
        Frame::Ground => RigidBodyBuilder::fixed(),
        Frame::Inertial => RigidBodyBuilder::kinematic_velocity_based().linvel(Vector::new(
            ground.velocity(0.0),
            0.0,
            0.0,
        )),
    }
    .translation(Vector::new(0.0, -1.0, 0.0));
    let foundation = world.insert_body(builder);
    let collider = world.insert_collider(
        ColliderBuilder::cuboid(extent, 1.0, extent)
            .collision_groups(groups)
            .friction(settings.friction)
            .restitution(collider_restitution(settings))
            .friction_combine_rule(CoefficientCombineRule::Max)
            .restitution_combine_rule(CoefficientCombineRule::Max),
        Some(foundation),
    );
    (foundation, collider)
}

/// With the impact law the colliders have no restitution of their own: the law is the
/// landing's restitution.
fn collider_restitution(settings: &SimSettings) -> f64 {
    match settings.impact {
        ImpactMode::Law => 0.0,
        ImpactMode::Solver => settings.restitution,
    }
}

/// The body's initial pose: rotated by `init.theta` about the edge it pivots on, at rest
/// relative to the foundation.
pub(super) struct Pose0 {
    /// The body origin (base centre), m.
    pub origin: Vector,
    /// Its rotation.
    pub rot: Rotation,
    /// The x of the pivot edge, m.
    pivot_x: f64,
    /// The foundation's velocity, m/s (the inertial frame's ground velocity, else 0).
    pub base_v: f64,
}

impl Pose0 {
    /// The pose of `init`.
    pub(super) fn of(
        mech: &Mechanism,
        ground: &GroundMotion,
        settings: &SimSettings,
        init: InitialState,
    ) -> Self {
        let b = mech.half_width;
        let pivot_x = if init.theta > 0.0 { -b } else { b };
        let (s, c) = init.theta.sin_cos();
        Pose0 {
            origin: Vector::new(pivot_x - c * pivot_x, -s * pivot_x, 0.0),
            rot: Rotation::from_rotation_z(init.theta),
            pivot_x,
            base_v: match settings.frame {
                Frame::Ground => 0.0,
                Frame::Inertial => ground.velocity(0.0),
            },
        }
    }
}

/// The body: the mechanism's mass, CG and inertia given explicitly (its collider has no
/// density), rotations about x and y locked, turning at `init.omega` about its pivot; its
/// collider `base`.
#[allow(clippy::too_many_arguments)]
pub(super) fn insert_body(
    world: &mut PhysicsWorld,
    mech: &Mechanism,
    settings: &SimSettings,
    init: InitialState,
    pose: &Pose0,
    weight: f64,
    groups: InteractionGroups,
    base: ColliderBuilder,
) -> (RigidBodyHandle, ColliderHandle) {
    let com_local = Vector::new(0.0, mech.body_cg_height, 0.0);
    let com_world = pose.origin + pose.rot * com_local;
    let pivot_world = Vector::new(pose.pivot_x, 0.0, 0.0);
    let rel = com_world - pivot_world;
    let com_vel = Vector::new(-init.omega * rel.y + pose.base_v, init.omega * rel.x, 0.0);
    let i = mech.body_inertia;
    let builder = if settings.anchored {
        RigidBodyBuilder::fixed()
    } else {
        RigidBodyBuilder::dynamic()
    };
    let body = world.insert_body(
        builder
            .pose(Pose::from_parts(pose.origin, pose.rot))
            .locked_axes(LockedAxes::ROTATION_LOCKED_X | LockedAxes::ROTATION_LOCKED_Y)
            .gravity_scale(weight)
            .additional_mass_properties(MassProperties::new(
                com_local,
                mech.body_mass,
                Vector::new(i, i, i),
            ))
            .linvel(com_vel)
            .angvel(Vector::new(0.0, 0.0, init.omega))
            .can_sleep(false),
    );
    let collider = base
        .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS)
        .collision_groups(groups)
        .density(0.0)
        .friction(settings.friction)
        .restitution(collider_restitution(settings))
        .friction_combine_rule(CoefficientCombineRule::Max)
        .restitution_combine_rule(CoefficientCombineRule::Max);
    let body_collider = world.insert_collider(collider, Some(body));
    (body, body_collider)
}

/// The oscillator's body and where its spring is measured from.
pub(super) struct OscillatorParts {
    /// Its body, if the mechanism has an oscillator.
    pub osc: Option<RigidBodyHandle>,
    /// The oscillator's x at rest, m.
    pub rest_x: f64,
    /// The x of the body point its spring is tied to at rest, m.
    pub attach_rest_x: f64,
}

/// The oscillator: riding (a dynamic body on a prismatic joint along the body's x axis at
/// height `H_1`, with weight) or horizontal (a mass moving along x only, without weight).
pub(super) fn insert_oscillator(
    world: &mut PhysicsWorld,
    mech: &Mechanism,
    body: RigidBodyHandle,
    init: InitialState,
    pose: &Pose0,
    weight: f64,
) -> OscillatorParts {
    let Some(o) = &mech.oscillator else {
        return OscillatorParts {
            osc: None,
            rest_x: 0.0,
            attach_rest_x: 0.0,
        };
    };
    let (origin, rot, base_v) = (pose.origin, pose.rot, pose.base_v);
    let anchor_local = Vector::new(0.0, o.height, 0.0);
    let anchor_world = origin + rot * anchor_local;
    let osc = match o.mode {
        OscillatorMode::Riding => {
            let pos = anchor_world + rot * Vector::new(init.q, 0.0, 0.0);
            // Rapier needs a positive rotational inertia on a jointed body: a point mass
            // gets 1e-6 of the body's inertia about its edge.
            let i1 = o.inertia.max(1e-6 * mech.inertia_about_edge());
            let h = world.insert_body(
                RigidBodyBuilder::dynamic()
                    .pose(Pose::from_parts(pos, rot))
                    .locked_axes(LockedAxes::ROTATION_LOCKED_X | LockedAxes::ROTATION_LOCKED_Y)
                    .gravity_scale(weight)
                    .additional_mass_properties(MassProperties::new(
                        Vector::ZERO,
                        o.mass,
                        Vector::new(i1, i1, i1),
                    ))
                    .linvel(Vector::new(base_v, 0.0, 0.0) + rot * Vector::new(init.q_dot, 0.0, 0.0))
                    .can_sleep(false),
            );
            let joint = PrismaticJointBuilder::new(Vector::X)
                .local_anchor1(anchor_local)
                .local_anchor2(Vector::ZERO);
            world.insert_impulse_joint(body, h, joint);
            h
        }
        OscillatorMode::Horizontal => world.insert_body(horizontal_mass(
            o,
            anchor_world.x + init.q,
            base_v + init.q_dot,
        )),
    };
    OscillatorParts {
        osc: Some(osc),
        rest_x: anchor_world.x,
        attach_rest_x: anchor_world.x,
    }
}

/// The sloshing mass, if the mechanism has one: a horizontal mass at rest at its height.
pub(super) fn insert_sloshing(
    world: &mut PhysicsWorld,
    mech: &Mechanism,
    pose: &Pose0,
) -> Option<Horizontal> {
    mech.sloshing.map(|o| {
        let anchor_world = pose.origin + pose.rot * Vector::new(0.0, o.height, 0.0);
        Horizontal {
            body: world.insert_body(horizontal_mass(&o, anchor_world.x, pose.base_v)),
            rest_x: anchor_world.x,
            attach_rest_x: anchor_world.x,
        }
    })
}

/// A dynamic body of mass `o.mass` at height `o.height` that moves along x only, without
/// weight, starting at `x` with the base's velocity `vx`.
fn horizontal_mass(o: &Oscillator, x: f64, vx: f64) -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic()
        .translation(Vector::new(x, o.height, 0.0))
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
        .linvel(Vector::new(vx, 0.0, 0.0))
        .can_sleep(false)
}
