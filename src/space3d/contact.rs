//! The near-level contact models of the 3D engines, in one place: how the Rapier scene
//! spreads a round base's pivot (the patch), which corners hold a box, and where the 3D
//! direct integration rocks on a hinge; and the tilt under which these models, not the
//! rigid rim, decide the rolling ([`regularised_tilt`]). No dependency on either engine.

/// Largest half-length of rim, m, over which the pivot's contact is spread (at most 5 % of
/// the radius): two points either side of the lowest rim point, giving the pivot torsional
/// friction near the level (the Rapier scene's `patch_half_angle`: as long as the arc of the rim
/// within [`PATCH_DEPTH`] of the ground, which shrinks as the body tilts). The points lie on
/// the rim's tangent at the lowest point, the line the body rocks about (on the rim itself
/// they sat 4.9 mm inside it, and the FE protocol's first landing came 0.7 ms late).
pub const PIVOT_HALF_WIDTH: f64 = 0.5;

/// The depth of the pivot's contact patch, m: the rim within this height of its lowest point
/// stands on the ground (the Rapier scene's `patch_half_angle`). It is the penetration of the
/// paper's tank into the default soft contact at rest (0.28 um at 1000 Hz), held fixed so
/// that the patch does not change with the contact's stiffness. The uniaxial runs do not
/// depend on it (19.557-19.559 mm and the same 15 landings for 0.01-10 um); the rolling
/// under two components does: the tank's largest uplift under circular shaking is 57 / 66 /
/// 73 / 127 / 146 mm for 0.01 / 0.1 / 0.3 / 1 / 10 um (and 69.5-73.5 mm for a contact of
/// 500-2000 Hz at 0.3 um), which is what a rolling round base's contact model decides.
pub const PATCH_DEPTH: f64 = 3e-7;

/// A pivot patch shorter than this half-length, m, is one point: two points a few
/// millimetres apart resist the spin of a rolling body as if locked (measured: a drum's
/// steady precession at tilt 0.1 lost 15 % of its tilt in four turns on a 1 mm pair, 0.1 %
/// on one point).
pub const MIN_PATCH_HALF_WIDTH: f64 = 0.01;

/// A box's corners within this height of its lowest corner stay in its contact while it
/// rocks (unless they come down on the ground within the step: a landing, for the law), m:
/// the other corner of the edge it rocks on, which a sideways lean of up to `BOX_REACH / d`
/// (5e-4 rad on the Housner block) leaves on the ground's soft contact. (At the patch's
/// 0.3 um the edge fell to one corner on a sideways rotation of 1e-7 rad/s, and the landing
/// times wandered by 1 ms with the step.)
pub const BOX_REACH: f64 = 1e-3;

/// Height of the far rim above the ground below which the base rocks about the rim's tangent
/// at the contact point (a hinge: the base near the contact point on the ground) instead of
/// rolling on a point (module docs), m.
pub const ROLL_RISE: f64 = 1e-3;

/// The tilt (rad) under which a base of radius `radius` (m) rolls on a regularised contact
/// in one of the 3D engines: Rapier spreads its pivot along the rim's tangent while the arc
/// within `patch_depth` (m; [`PATCH_DEPTH`] by default) of the ground is longer than
/// [`MIN_PATCH_HALF_WIDTH`] either side (`sin(tilt) < 2 R d / w^2`), and the direct
/// integration rocks on a hinge while the far rim is under [`ROLL_RISE`]
/// (`sin(tilt) < rise / 2R`). At the default depth, the paper's tank (R = 25.6 m): 0.15 rad,
/// every tilt it reaches; the Housner block as a drum (R = 0.5 m): 3.0e-3 rad. Below it the rolling under two
/// components depends on those contact models, which the validation does not cross-check.
pub fn regularised_tilt(radius: f64, patch_depth: f64) -> f64 {
    let patch = 2.0 * radius * patch_depth / MIN_PATCH_HALF_WIDTH.powi(2);
    let hinge = ROLL_RISE / (2.0 * radius);
    patch.max(hinge).min(1.0).asin()
}
