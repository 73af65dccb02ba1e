//! Newton's impact law at the rim points of the planar mechanism: the reference every engine's
//! landings answer to (`shared/design/model.md`, section 5).
//!
//! At an impact each rim point in or entering contact may take a normal impulse `P_n >= 0`;
//! its normal velocity after the impact satisfies `v_n+ >= -e v_n-`, with equality where it
//! takes an impulse (complementarity); the contact sticks, `v_t+ = 0`, while
//! `|P_t| <= mu P_n` (else it slides with `|P_t| = mu P_n` against the slip); and the velocity
//! jump is `M (u+ - u-) = J^T P` with the whole mechanism's mass matrix
//! ([`crate::planar::mass_matrix`]): a riding oscillator takes impulses through its joint
//! (its slider coordinate is part of `u`), a spring passes none (it is a force), and the tank
//! analogue's horizontal bulging mass has no inertia coupling to the body, so it is
//! unaffected.
//!
//! The solution is found by enumerating the active sets (which points take an impulse) and
//! keeping the admissible one. For one body landing on `B` while pivoting on `A` the two
//! candidates are "B alone" (A leaves the ground) and "A and B" (A stays, B rebounds:
//! `theta'+ = -e theta'-`); for a uniform block the first gives
//! `theta'+ / theta'- = 1 - 1.5 (1 + e) sin^2(alpha)` and is admissible exactly when Housner's
//! `r = 1 - 1.5 sin^2(alpha)` is positive; at `e = 0` it is Housner's rule and the second a
//! dead stop. A flat drop rebounds at exactly `e`.
//!
//! Note: both rim points lie on the base line, so a horizontal impulse has the same effect
//! wherever it acts along it; with both points active the tangential condition is one row
//! (the base does not slide) and the friction check is on the sum, `|P_t| <= mu (P_nA + P_nB)`.

use crate::mechanism::Mechanism;
use crate::planar::{self, Gen, Loading, Support3, N};
use crate::probe::Edge;

/// Normal rebound speed of a rim point below which it stays on the ground, m/s.
pub const REST_SPEED: f64 = 1e-4;
/// Flight time of a rebound below which the rim point stays on the ground, s: ends a
/// geometric (Zeno) sequence of ever shorter rebounds at a time scale both engines resolve
/// (10 Rapier steps at the default 1e-4 s; the direct integration resolves any).
pub const REST_TIME: f64 = 1e-3;

/// The coefficients of the law.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Law {
    /// Coefficient of restitution `e` of the normal velocity, in `[0, 1]`.
    pub restitution: f64,
    /// Coulomb friction coefficient `mu` of the impulse (>= 0).
    pub friction: f64,
}

/// The result of one impact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impact {
    /// Generalized velocities after the impact.
    pub vel: Gen,
    /// Normal impulse at the left and right rim points, N s.
    pub normal_impulse: [f64; 2],
    /// Total tangential impulse of the foundation on the body, N s.
    pub tangent_impulse: f64,
    /// Which rim points took an impulse (left, right).
    pub active: [bool; 2],
    /// The contact slid (the sticking impulse was outside the friction cone).
    pub sliding: bool,
    /// Normal velocity of each rim point after the impact, m/s (left, right).
    pub normal_velocity: [f64; 2],
    /// When [`settle`] ended a rebound sequence here: the time the sequence it replaced would
    /// still have taken to die out, s (its accumulation point; 0 otherwise). Until then the
    /// body stays where the sequence leaves it: at rest on the ground.
    pub settles_in: f64,
}

/// Solves the impact of `m` at configuration `pos` with pre-impact velocities `vel`; the rim
/// points in or entering contact are `candidates` (left, right).
///
/// Use for: a landing (the lifted point and the old pivot are candidates), a flat drop (both),
/// an impact in flight (the point that hits). Returns the pre-impact state unchanged when no
/// candidate approaches the ground.
pub fn solve(m: &Mechanism, pos: &Gen, vel: &Gen, candidates: [bool; 2], law: Law) -> Impact {
    let p = Problem::new(m, pos, vel, law);
    if !(0..2).any(|i| candidates[i] && p.vn_before[i] < -p.tol_v) {
        return p.unchanged();
    }
    let targets = [p.target(0), p.target(1)];
    // Active sets: each point alone (the approaching one first), then both.
    let mut sets: Vec<[bool; 2]> = Vec::new();
    let order = if p.vn_before[1] < p.vn_before[0] {
        [1, 0]
    } else {
        [0, 1]
    };
    for i in order {
        if candidates[i] {
            let mut set = [false; 2];
            set[i] = true;
            sets.push(set);
        }
    }
    if candidates[0] && candidates[1] {
        sets.push([true, true]);
    }
    let mut best: Option<(f64, Impact)> = None;
    for set in sets {
        let Some(result) = p.solve_set(set, targets) else {
            continue;
        };
        let violation = p.violation(&result, candidates, targets);
        if violation <= 1e-9 {
            return result;
        }
        if best.as_ref().is_none_or(|(v, _)| violation < *v) {
            best = Some((violation, result));
        }
    }
    best.map_or(p.unchanged(), |(_, r)| r)
}

/// [`solve`], then the end of a rebound sequence: a candidate point that leaves the ground
/// slower than [`REST_SPEED`] (a rebound, or the old pivot lifting), or whose rebound would
/// be back on the ground within [`REST_TIME`] (its flight `T = 2 v / a` under the normal
/// acceleration `a` it has just after the impact, with `load`), is taken as staying on it,
/// and the impact is solved again with it held at rest.
///
/// Use for: every impact of an engine. Note: it replaces the tail of a geometric (Zeno)
/// sequence of ever smaller rebounds (flights `T, e T, e^2 T, ...`) by its limit, the body at
/// rest on the ground, reached `T / (1 - e)` later ([`Impact::settles_in`]): the engines keep
/// the body down until then, so that where the tail is cut does not move what follows. At
/// `e = 1` a rebound shorter than [`REST_TIME`] is stopped without a wait (the engines could
/// not resolve it alike; the energy lost is that of a rebound lasting under 1 ms).
pub fn settle(
    m: &Mechanism,
    pos: &Gen,
    vel: &Gen,
    candidates: [bool; 2],
    law: Law,
    load: &Loading,
) -> Impact {
    let r = solve(m, pos, vel, candidates, law);
    let tiny = 1e-9 * Problem::new(m, pos, vel, law).speed_scale;
    let stays: [bool; 2] = std::array::from_fn(|i| candidates[i] && r.normal_velocity[i] <= tiny);
    let support = match stays {
        [true, true] => return r,
        [true, false] => Support3::Pivot(Edge::Left),
        [false, true] => Support3::Pivot(Edge::Right),
        [false, false] => Support3::Free,
    };
    let load = Loading {
        load_at: match support {
            Support3::Pivot(e) => e,
            _ => load.load_at,
        },
        ..*load
    };
    let d = planar::dynamics(m, support, &load, pos, &r.vel);
    // Flight time of each candidate's rebound (infinite when it accelerates away).
    let flight: [f64; 2] = std::array::from_fn(|i| {
        let v = r.normal_velocity[i];
        if !candidates[i] || v <= tiny {
            return f64::INFINITY;
        }
        // The rim point's normal acceleration: J_n u'' - omega^2 r_y.
        let e = [Edge::Left, Edge::Right][i];
        let jn = planar::jacobian(pos, planar::rim(m, e))[1];
        let ry = planar::rotate(pos[planar::THETA], planar::rim(m, e)).1;
        let w = r.vel[planar::THETA];
        let a: f64 = (0..N).map(|k| jn[k] * d.acc[k]).sum::<f64>() - w * w * ry;
        if a < 0.0 {
            2.0 * v / -a
        } else {
            f64::INFINITY
        }
    });
    let slow: [bool; 2] = std::array::from_fn(|i| {
        candidates[i]
            && r.normal_velocity[i] > tiny
            && (r.normal_velocity[i] < REST_SPEED || flight[i] < REST_TIME)
    });
    if !slow.iter().any(|&x| x) {
        return r;
    }
    let p = Problem::new(m, pos, vel, law);
    let set: [bool; 2] = std::array::from_fn(|i| r.active[i] || slow[i]);
    let targets: [f64; 2] = std::array::from_fn(|i| if slow[i] { 0.0 } else { p.target(i) });
    let Some(mut settled) = p.solve_set(set, targets) else {
        return r;
    };
    // Elastic rebounds do not die out: an elastic one shorter than REST_TIME is simply
    // stopped (the energy of a rebound shorter than 1 ms), with nothing to wait for.
    settled.settles_in = if law.restitution < 1.0 {
        (0..2)
            .filter(|&i| slow[i] && flight[i].is_finite())
            .map(|i| flight[i] / (1.0 - law.restitution))
            .fold(0.0, f64::max)
    } else {
        0.0
    };
    settled
}

/// One rigid body of a 3D run at an impact ([`solve_rigid3`]): its mass, the inverse of its
/// inertia tensor about the CG in world axes, where its CG is and how it moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rigid3 {
    /// Mass, kg.
    pub mass: f64,
    /// Inverse inertia tensor about the CG, world axes (rows), kg^-1 m^-2.
    pub inverse_inertia: [[f64; 3]; 3],
    /// CG, world, m.
    pub cg: rapier3d_f64::prelude::Vector,
    /// CG velocity, m/s.
    pub vel: rapier3d_f64::prelude::Vector,
    /// Angular velocity, world, rad/s.
    pub omega: rapier3d_f64::prelude::Vector,
}

/// `m v` for a 3x3 matrix given by rows.
pub fn mat_vec(
    m: &[[f64; 3]; 3],
    v: rapier3d_f64::prelude::Vector,
) -> rapier3d_f64::prelude::Vector {
    rapier3d_f64::prelude::Vector::new(
        m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
        m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
        m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z,
    )
}

/// The result of a 3D impact ([`solve_rigid3`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impact3 {
    /// CG velocity after the impact, m/s.
    pub vel: rapier3d_f64::prelude::Vector,
    /// Angular velocity after the impact, rad/s.
    pub omega: rapier3d_f64::prelude::Vector,
    /// Which points took an impulse.
    pub active: [bool; 2],
    /// Normal (vertical) impulse at each point, N s.
    pub normal_impulse: [f64; 2],
    /// Normal velocity of each point after the impact, m/s.
    pub normal_velocity: [f64; 2],
    /// The sticking impulse left the friction cone (`|P_t| > mu P_n`): the contact would
    /// slide, which this law does not follow.
    pub sliding: bool,
}

/// Newton's impact law (module docs) for one rigid body in 3D at up to two contact points on
/// the level ground (normal `+Y`): `points[0]` (the old pivot) and `points[1]` (the point that
/// lands), both candidates. The active sets are tried as in the plane: the approaching point
/// alone, the other alone, both; the first admissible one is the answer (points in it take
/// `P_n >= 0` with `v_n+ = -e v_n-` and stick; the others leave, `v_n+ >= -e v_n-`). A point
/// whose rebound would be slower than [`REST_SPEED`] stays on the ground (its target is 0),
/// which ends a rebound sequence at the same scale as in the plane. With both points active,
/// the tangential velocity along the line through them is fixed by rigidity, so it is one row
/// (at the first point), not two.
///
/// Use for: the landings of both 3D engines ([`crate::space3d`]).
pub fn solve_rigid3(
    body: &Rigid3,
    points: [rapier3d_f64::prelude::Vector; 2],
    law: Law,
) -> Impact3 {
    use rapier3d_f64::prelude::Vector;
    let r = points.map(|p| p - body.cg);
    let velocity = |v: Vector, w: Vector, i: usize| v + w.cross(r[i]);
    let vn: [f64; 2] = std::array::from_fn(|i| velocity(body.vel, body.omega, i).y);
    let unchanged = Impact3 {
        vel: body.vel,
        omega: body.omega,
        active: [false; 2],
        normal_impulse: [0.0; 2],
        normal_velocity: vn,
        sliding: false,
    };
    let speed = vn[0].abs().max(vn[1].abs());
    let tol = 1e-9 * speed.max(f64::MIN_POSITIVE);
    if !vn.iter().any(|&v| v < -tol) {
        return unchanged;
    }
    let mut targets: [f64; 2] = std::array::from_fn(|i| -law.restitution * vn[i].min(0.0));
    let sets: [[bool; 2]; 3] = if vn[1] <= vn[0] {
        [[false, true], [true, false], [true, true]]
    } else {
        [[true, false], [false, true], [true, true]]
    };
    let admissible = |targets: &[f64; 2]| {
        let mut best: Option<(f64, Impact3)> = None;
        for set in sets {
            let Some(x) = rigid3_set(body, &r, set, targets, law) else {
                continue;
            };
            let violation = (0..2)
                .map(|i| {
                    if set[i] {
                        (-x.normal_impulse[i]).max(0.0) / body.mass
                    } else {
                        (targets[i] - x.normal_velocity[i]).max(0.0)
                    }
                })
                .fold(0.0, f64::max);
            if violation <= 1e-9 * speed {
                return Some(x);
            }
            if best.as_ref().is_none_or(|(v, _)| violation < *v) {
                best = Some((violation, x));
            }
        }
        best.map(|(_, x)| x)
    };
    let Some(first) = admissible(&targets) else {
        return unchanged;
    };
    // A rebound slower than REST_SPEED stays on the ground.
    let slow: Vec<usize> = (0..2)
        .filter(|&i| first.normal_velocity[i] > tol && first.normal_velocity[i] < REST_SPEED)
        .collect();
    if slow.is_empty() {
        return first;
    }
    for &i in &slow {
        targets[i] = 0.0;
    }
    admissible(&targets).unwrap_or(first)
}

/// The impulses of one active set of [`solve_rigid3`], or `None` if its system is singular.
fn rigid3_set(
    body: &Rigid3,
    r: &[rapier3d_f64::prelude::Vector; 2],
    set: [bool; 2],
    targets: &[f64; 2],
    law: Law,
) -> Option<Impact3> {
    use rapier3d_f64::prelude::Vector;
    let inv_i = &body.inverse_inertia;
    let mat = |v: Vector| mat_vec(inv_i, v);
    // Rows: (point, direction, target).
    let mut rows: Vec<(usize, Vector, f64)> = Vec::new();
    let both = set[0] && set[1];
    let line = (r[1] - r[0]).normalize_or_zero();
    for i in 0..2 {
        if !set[i] {
            continue;
        }
        rows.push((i, Vector::Y, targets[i]));
        if both && i == 1 {
            // Rigidity fixes the relative velocity along the line of the points.
            rows.push((i, Vector::Y.cross(line).normalize_or_zero(), 0.0));
        } else {
            rows.push((i, Vector::X, 0.0));
            rows.push((i, Vector::Z, 0.0));
        }
    }
    let n = rows.len();
    let mut a = [[0.0; 6]; 6];
    let mut b = [0.0; 6];
    for (j, &(pj, dj, target)) in rows.iter().enumerate() {
        let u = body.vel + body.omega.cross(r[pj]);
        b[j] = target - u.dot(dj);
        for (k, &(pk, dk, _)) in rows.iter().enumerate() {
            // Velocity change of point pj along dj per unit impulse at pk along dk.
            let dw = mat(r[pk].cross(dk));
            a[j][k] = dk.dot(dj) / body.mass + dw.cross(r[pj]).dot(dj);
        }
    }
    let x = crate::planar::solve(a, b, n)?;
    let (mut dv, mut torque) = (Vector::ZERO, Vector::ZERO);
    let mut impulse = [Vector::ZERO; 2];
    for (k, &(pk, dk, _)) in rows.iter().enumerate() {
        impulse[pk] += dk * x[k];
        dv += dk * (x[k] / body.mass);
        torque += r[pk].cross(dk * x[k]);
    }
    let vel = body.vel + dv;
    let omega = body.omega + mat(torque);
    let normal_impulse = impulse.map(|p| p.y);
    let tangential =
        (impulse[0] + impulse[1]) - Vector::Y * (normal_impulse[0] + normal_impulse[1]);
    let sliding = tangential.length()
        > law.friction * (normal_impulse[0] + normal_impulse[1]) * (1.0 + 1e-12);
    Some(Impact3 {
        vel,
        omega,
        active: set,
        normal_impulse,
        normal_velocity: std::array::from_fn(|i| (vel + omega.cross(r[i])).y),
        sliding,
    })
}

/// One impact problem: the mass matrix and rim-point Jacobians at the impact configuration.
struct Problem {
    mm: [Gen; N],
    jac: [[Gen; 2]; 2],
    vel: Gen,
    vn_before: [f64; 2],
    law: Law,
    /// A velocity scale of the body's motion, m/s, for the tolerances.
    speed_scale: f64,
    tol_v: f64,
}

fn dot(a: &Gen, b: &Gen) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl Problem {
    fn new(m: &Mechanism, pos: &Gen, vel: &Gen, law: Law) -> Self {
        let jac = [Edge::Left, Edge::Right].map(|e| planar::jacobian(pos, planar::rim(m, e)));
        let vn_before = [dot(&jac[0][1], vel), dot(&jac[1][1], vel)];
        let speed_scale = vel[planar::X]
            .abs()
            .max(vel[planar::Y].abs())
            .max(vel[planar::THETA].abs() * (m.half_width + m.body_height))
            .max(1e-12);
        Problem {
            mm: planar::mass_matrix(m, pos),
            jac,
            vel: *vel,
            vn_before,
            law,
            speed_scale,
            tol_v: 1e-9 * speed_scale,
        }
    }

    fn unchanged(&self) -> Impact {
        Impact {
            vel: self.vel,
            normal_impulse: [0.0; 2],
            tangent_impulse: 0.0,
            active: [false; 2],
            sliding: false,
            normal_velocity: self.vn_before,
            settles_in: 0.0,
        }
    }

    /// Newton's target normal velocity of point `i` after the impact (a point approaching
    /// slower than [`REST_SPEED`], e.g. an old pivot that only creeps on a soft contact, does
    /// not rebound).
    fn target(&self, i: usize) -> f64 {
        let v = self.vn_before[i];
        if v > -REST_SPEED {
            0.0
        } else {
            -self.law.restitution * v
        }
    }

    /// `M^-1 p` for a generalized impulse `p`.
    fn minv(&self, p: &Gen) -> Gen {
        planar::solve(self.mm, *p, N).unwrap_or([f64::NAN; N])
    }

    /// The impact with the points of `set` taking impulses that bring their normal velocities
    /// to `targets`, sticking if the friction cone allows, else sliding.
    fn solve_set(&self, set: [bool; 2], targets: [f64; 2]) -> Option<Impact> {
        let act: Vec<usize> = (0..2).filter(|&i| set[i]).collect();
        if act.is_empty() {
            return None;
        }
        // The tangent row: the mean of the active points' horizontal rows.
        let mut t_row = [0.0; N];
        for &i in &act {
            for (t, j) in t_row.iter_mut().zip(&self.jac[i][0]) {
                *t += j / act.len() as f64;
            }
        }
        let normal_rows: Vec<Gen> = act.iter().map(|&i| self.jac[i][1]).collect();
        let goals: Vec<f64> = act.iter().map(|&i| targets[i]).collect();
        let (mut pn, mut pt) = self.impulses(&normal_rows, &goals, &t_row, TangentMode::Stick)?;
        let mut sliding = false;
        let total: f64 = pn.iter().sum();
        if pt.abs() > self.law.friction * total.max(0.0) * (1.0 + 1e-12) {
            let sigma = if pt >= 0.0 { 1.0 } else { -1.0 };
            let mode = TangentMode::Slide(sigma * self.law.friction);
            (pn, pt) = self.impulses(&normal_rows, &goals, &t_row, mode)?;
            sliding = true;
        }
        // Post-impact velocities.
        let mut imp = [0.0; N];
        for (row, p) in normal_rows.iter().zip(&pn) {
            for k in 0..N {
                imp[k] += row[k] * p;
            }
        }
        for k in 0..N {
            imp[k] += t_row[k] * pt;
        }
        let dv = self.minv(&imp);
        let after: Gen = std::array::from_fn(|k| self.vel[k] + dv[k]);
        let mut normal_impulse = [0.0; 2];
        for (&i, p) in act.iter().zip(&pn) {
            normal_impulse[i] = *p;
        }
        Some(Impact {
            vel: after,
            normal_impulse,
            tangent_impulse: pt,
            active: set,
            sliding,
            normal_velocity: [dot(&self.jac[0][1], &after), dot(&self.jac[1][1], &after)],
            settles_in: 0.0,
        })
    }

    /// The normal impulses (and the tangential one) that meet `goals` on `normal_rows`.
    fn impulses(
        &self,
        normal_rows: &[Gen],
        goals: &[f64],
        t_row: &Gen,
        tangent: TangentMode,
    ) -> Option<(Vec<f64>, f64)> {
        let nn = normal_rows.len();
        let stick = matches!(tangent, TangentMode::Stick);
        let nu = nn + usize::from(stick);
        let mut cols: Vec<Gen> = Vec::with_capacity(nu);
        for row in normal_rows {
            let mut g = *row;
            if let TangentMode::Slide(sigma_mu) = tangent {
                for k in 0..N {
                    g[k] += sigma_mu * t_row[k];
                }
            }
            cols.push(self.minv(&g));
        }
        let mut rows: Vec<Gen> = normal_rows.to_vec();
        if stick {
            cols.push(self.minv(t_row));
            rows.push(*t_row);
        }
        let mut a = [[0.0; 3]; 3];
        let mut b = [0.0; 3];
        for r in 0..nu {
            for c in 0..nu {
                a[r][c] = dot(&rows[r], &cols[c]);
            }
            let goal = if r < nn { goals[r] } else { 0.0 };
            b[r] = goal - dot(&rows[r], &self.vel);
        }
        let x = planar::solve(a, b, nu)?;
        let pn = x[..nn].to_vec();
        let pt = match tangent {
            TangentMode::Stick => x[nn],
            TangentMode::Slide(sigma_mu) => sigma_mu * pn.iter().sum::<f64>(),
        };
        Some((pn, pt))
    }

    /// How far an impact is from admissible: a negative impulse (relative to the largest), or
    /// an inactive candidate going into the ground faster than its restitution allows
    /// (relative to the body's speed). Zero when admissible.
    fn violation(&self, r: &Impact, candidates: [bool; 2], targets: [f64; 2]) -> f64 {
        let imp_scale = r
            .normal_impulse
            .iter()
            .fold(0.0f64, |a, p| a.max(p.abs()))
            .max(1e-300);
        let mut v = 0.0f64;
        for i in 0..2 {
            if r.active[i] {
                v = v.max(-r.normal_impulse[i] / imp_scale);
            } else if candidates[i] {
                v = v.max((targets[i] - r.normal_velocity[i]) / self.speed_scale);
            }
        }
        v
    }
}

#[derive(Clone, Copy)]
enum TangentMode {
    Stick,
    /// Sliding: `P_t = sigma mu sum P_n`.
    Slide(f64),
}

/// The angular-velocity ratio `theta'+ / theta'-` the law gives for a landing of `m` standing
/// flat (`theta = 0`) while turning about `pivot` with `omega` (the other edge lands), the
/// oscillator at `q`, `q_dot`.
///
/// Use for: the law's value in validation tables (the landing of a body at rest on its old
/// pivot); for a uniform block `1 - 1.5 (1 + e) sin^2(alpha)` where that is positive, else
/// `-e`.
pub fn landing_ratio(m: &Mechanism, pivot: Edge, omega: f64, q: f64, q_dot: f64, law: Law) -> f64 {
    let x_pivot = planar::rim(m, pivot).0;
    let osc = planar::Oscillators {
        q,
        q_dot,
        ..Default::default()
    };
    let (pos, vel) = planar::pivot_state(m, pivot, x_pivot, 0.0, omega, osc);
    let r = solve(m, &pos, &vel, [true, true], law);
    r.vel[planar::THETA] / omega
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

    fn law(e: f64) -> Law {
        Law {
            restitution: e,
            friction: 10.0,
        }
    }

    /// The closed form of the module docs for every aspect ratio and restitution: "B alone"
    /// `1 - 1.5 (1 + e) sin^2 alpha` when Housner's r > 0, else "A and B" `-e`.
    #[test]
    fn uniform_block_closed_form() {
        for (w, h) in [
            (1.0, 4.0),
            (1.5, 4.5),
            (2.0, 4.0),
            (4.0, 6.0),
            (4.0, 2.0),
            (6.0, 2.0),
        ] {
            let m = block(w, h);
            let alpha = (w / h).atan();
            let r_h = 1.0 - 1.5 * alpha.sin().powi(2);
            for e in [0.0, 0.3, 0.5, 0.7, 0.9, 1.0] {
                let expected = if r_h > 0.0 {
                    1.0 - 1.5 * (1.0 + e) * alpha.sin().powi(2)
                } else {
                    -e
                };
                for (pivot, omega) in [(Edge::Left, -0.4), (Edge::Right, 0.4)] {
                    let got = landing_ratio(&m, pivot, omega, 0.0, 0.0, law(e));
                    assert!(
                        (got - expected).abs() < 1e-12,
                        "{w} x {h} e {e} pivot {pivot:?}: {got} vs {expected}"
                    );
                }
            }
        }
    }

    /// A flat drop rebounds at exactly e, with equal impulses on both edges.
    #[test]
    fn flat_drop_rebounds_at_e() {
        let m = block(1.0, 0.5);
        for e in [0.0, 0.3, 0.7, 1.0] {
            let vel = [0.0, -1.0, 0.0, 0.0, 0.0];
            let r = solve(&m, &[0.0; N], &vel, [true, true], law(e));
            assert!((r.vel[1] - e).abs() < 1e-12, "e {e}: {:?}", r.vel);
            assert!(r.vel[2].abs() < 1e-12 && r.vel[0].abs() < 1e-12);
            assert!((r.normal_impulse[0] - r.normal_impulse[1]).abs() < 1e-9);
        }
    }

    /// Without friction a slender block's corner impact conserves energy at e = 1 and takes
    /// no tangential impulse.
    #[test]
    fn frictionless_elastic_impact_conserves_energy() {
        let m = block(1.0, 4.0);
        let (pos, vel) = planar::pivot_state(&m, Edge::Left, -0.5, 0.0, -0.4, Default::default());
        let r = solve(
            &m,
            &pos,
            &vel,
            [false, true],
            Law {
                restitution: 1.0,
                friction: 0.0,
            },
        );
        let e0 = planar::energy(&m, &pos, &vel);
        let e1 = planar::energy(&m, &pos, &r.vel);
        assert!((e1 - e0).abs() < 1e-9 * e0, "{e0} -> {e1}");
        assert_eq!(r.tangent_impulse, 0.0);
    }

    /// At e = 0 "B alone" conserves the angular momentum about B (Housner's derivation),
    /// checked on the 2DOF mechanism with its riding mass at an offset and moving.
    #[test]
    fn angular_momentum_about_the_landing_edge() {
        let m = Mechanism::twodof(&crate::model::TwoDofModel {
            name: "2dof".into(),
            g: 9.81,
            width: 1.0,
            height: 4.0,
            depth: 1.0,
            m_1: 500.0,
            i_1: 10.0,
            h_1: 3.0,
            t_1: 0.4,
            h_damping: 0.0,
            m_2: 8000.0,
            i_2: 8000.0 * 17.0 / 12.0,
            h_2: 2.0,
        });
        let osc = planar::Oscillators {
            q: 0.04,
            q_dot: 0.2,
            ..Default::default()
        };
        let (pos, vel) = planar::pivot_state(&m, Edge::Left, -0.5, 0.0, -0.3, osc);
        let r = solve(&m, &pos, &vel, [true, true], law(0.0));
        assert_eq!(r.active, [false, true]);
        // Angular momentum about the right rim point (0.5, 0): body + rider.
        let l = |v: &Gen| {
            let b = (0.5, 0.0);
            let c = planar::point(&pos, (0.0, 2.0));
            let vc = planar::point_velocity(&pos, v, (0.0, 2.0));
            let o = m.oscillator.unwrap();
            let p1 = planar::point(&pos, (pos[3], o.height));
            let vr = planar::point_velocity(&pos, v, (pos[3], o.height));
            let v1 = (vr.0 + v[3] * pos[2].cos(), vr.1 + v[3] * pos[2].sin());
            m.body_mass * ((c.0 - b.0) * vc.1 - (c.1 - b.1) * vc.0)
                + (m.body_inertia + o.inertia) * v[2]
                + o.mass * ((p1.0 - b.0) * v1.1 - (p1.1 - b.1) * v1.0)
        };
        let (l0, l1) = (l(&vel), l(&r.vel));
        assert!((l1 - l0).abs() < 1e-9 * l0.abs(), "{l0} -> {l1}");
        // And the slider passes no impulse along its axis: the rider's momentum along the
        // body axis is unchanged.
        let o = m.oscillator.unwrap();
        let along = |v: &Gen| {
            let vr = planar::point_velocity(&pos, v, (pos[3], o.height));
            vr.0 + v[3]
        };
        assert!((along(&vel) - along(&r.vel)).abs() < 1e-12);
    }
}
