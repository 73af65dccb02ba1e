//! What the foundation's contact did to the body over the last step, read from Rapier's solver
//! manifolds.

use rapier3d_f64::prelude::*;

/// The contact of the body with the foundation over one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactReading {
    /// Normal impulse of the contact points of the left edge (`x < 0` in the body frame), N s.
    pub normal_left: f64,
    /// The same for the right edge, N s.
    pub normal_right: f64,
    /// Total normal contact force on the body, vertical (the reaction), N.
    pub force_y: f64,
}

/// Reads the contact between `body` and `foundation` over the last step of length `dt` (s):
/// the normal impulses per edge and the vertical force (normal impulses along the manifold
/// normal divided by `dt`; the friction impulse is not reported by Rapier's
/// one-per-manifold friction model: the base shear comes from the momentum balance). The
/// edges `excluded` (left, right) were kept out of that step's solver: their manifold points
/// still hold the impulse of the last step they took part in, which is not read.
///
/// Note: Rapier reports impulses as applied to the pair's first collider, and its contact
/// points in each collider's local frame; an edge is told by the sign of the point's `x` in
/// the body collider's frame (the collider is centred on the body's axis).
pub fn read(
    narrow: &NarrowPhase,
    body: ColliderHandle,
    foundation: ColliderHandle,
    dt: f64,
    excluded: [bool; 2],
) -> ContactReading {
    let Some(pair) = narrow.contact_pair(body, foundation) else {
        return ContactReading::default();
    };
    let body_first = pair.collider1 == body;
    let sign = if body_first { 1.0 } else { -1.0 };
    let mut out = ContactReading::default();
    let mut f = Vector::ZERO;
    for m in pair.solver_manifolds() {
        let n = m.data.normal;
        for p in &m.points {
            let d = &p.data;
            let local = if body_first { p.local_p1 } else { p.local_p2 };
            if excluded[usize::from(local.x >= 0.0)] {
                continue;
            }
            if local.x < 0.0 {
                out.normal_left += d.impulse;
            } else {
                out.normal_right += d.impulse;
            }
            f += -n * d.impulse;
        }
    }
    out.force_y = f.y * sign / dt;
    out
}
