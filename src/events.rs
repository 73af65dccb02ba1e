//! The event model: onset, uplifts, landings, hops and overturning, read the same way from
//! every engine.
//!
//! An engine does not find events itself; it reports *facts* to an [`EventLog`] in time
//! order:
//! - [`EventLog::contact`]: which rim points touch the ground (carry a contact force) from
//!   time `t` on, and how high each rim point is. The direct integrators know the exact
//!   instants (the contact force of the lifting edge reaches zero; a lifted point reaches the
//!   ground); the Rapier scene reports every step from the normal impulses of each edge's
//!   contact points.
//! - [`EventLog::impact`]: an impulse at a rim point, with the angular velocity before and
//!   after it (from the impact law, [`crate::impact`], or measured). A point that takes an
//!   impulse has touched the ground at that instant even if it rebounds at once.
//! - [`EventLog::overturned`]: the centre of gravity passed over the pivot; the run stops.
//!
//! From these the log derives:
//! - **uplift** (the first is the **onset**): an edge leaves the ground while the other
//!   touches; `pivot` is the other edge (a body released on one edge lifts at `t = 0`);
//! - **landing**: a lifted edge touches again: time, edge, `omega_before`, `omega_after` (once
//!   the first impulse is over), `omega_settled` (once its bounces are over) and the number of
//!   bounces;
//! - **bounce**: an edge (either one) that leaves the ground within [`DEBOUNCE`] of a landing
//!   and touches again within [`DEBOUNCE`] of it is chatter of that landing (e.g. the soft
//!   contact's rebound, the old pivot popping up while the load moves over to the landed
//!   edge, or Newton's rebounds that die out geometrically); it is not a new uplift, a new
//!   landing or a hop;
//! - **lift-off chatter**: an edge that lifts, touches again *at rest* (rim-point speed
//!   below [`crate::impact::REST_SPEED`], see [`EventLog::with_base_width`]) within
//!   [`DEBOUNCE`] of its uplift (no landing in between) and lifts again within [`DEBOUNCE`]
//!   of that touch has lifted once, at its first lift: the touch is no landing (the soft
//!   contact letting go of a heavy edge over a few steps). A touch that is not followed by a lift within
//!   [`DEBOUNCE`] is a landing, however short the uplift was;
//! - **hop**: both edges off the ground (start, duration, the largest height of the lower rim
//!   point), bounces excepted;
//! - **overturned**: time and the edge the body fell over.
//!
//! Events are strictly ordered in time and every landing of an edge follows a time when it
//! was off the ground.

use serde::Serialize;

use crate::probe::{Edge, Series};

/// Time after a landing within which the same edge's lift and touch are a bounce of it, s.
/// Long against the soft contact's rebounds (a few ms) and the geometric tail of Newton's
/// rebounds, short against a rocking half-cycle (0.1-1 s for the bodies here).
pub const DEBOUNCE: f64 = 0.02;

/// Uplift onset: an edge leaves the ground while the other stays.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Onset {
    /// Time, s.
    pub t: f64,
    /// The edge that lifts.
    pub edge: Edge,
    /// The edge the body pivots on.
    pub pivot: Edge,
}

/// A landing: a lifted edge comes back to the ground.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Landing {
    /// Time of contact, s.
    pub t: f64,
    /// The edge that lands.
    pub edge: Edge,
    /// Angular velocity just before contact, rad/s.
    pub omega_before: f64,
    /// Angular velocity once the first impulse is over, rad/s (0 for a dead stop).
    pub omega_after: f64,
    /// Angular velocity once the landing's bounces are over, rad/s (= `omega_after` without
    /// bounces).
    pub omega_settled: f64,
    /// Bounces of the landed edge within [`DEBOUNCE`].
    pub bounces: usize,
}

impl Landing {
    /// Effective restitution `-omega_after / omega_before` (positive for a rebound on the
    /// same edge, negative when the body goes on rocking about the landed edge).
    pub fn restitution(&self) -> f64 {
        if self.omega_before == 0.0 {
            0.0
        } else {
            -self.omega_after / self.omega_before
        }
    }
}

/// A hop: both edges off the ground at once.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Hop {
    /// Start, s.
    pub t: f64,
    /// Duration, s.
    pub duration: f64,
    /// Largest lift of the lower rim point during the hop, m.
    pub height: f64,
}

/// The body fell over.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Overturn {
    /// Time the centre of gravity passed over the pivot, s.
    pub t: f64,
    /// The edge it fell over (the pivot).
    pub edge: Edge,
}

/// Events of a run.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Events {
    /// First uplift, if any.
    pub onset: Option<Onset>,
    /// Every uplift start (including the first), time and pivot.
    pub uplifts: Vec<Onset>,
    /// Every landing.
    pub landings: Vec<Landing>,
    /// Every hop.
    pub hops: Vec<Hop>,
    /// Overturning, after which the run stopped.
    pub overturned: Option<Overturn>,
}

impl Events {
    /// Effective landing restitution over the landings that arrived with a measurable angular
    /// velocity (|omega_before| > 1e-6 rad/s): `sum |omega_after| / sum |omega_before|`, and
    /// the same with the sign of [`Landing::restitution`] (`sum -omega_after sgn(omega_before)`
    /// over the same sum). Weighting by `|omega_before|` keeps the near-dead landings at the
    /// end of a rebound sequence from dominating. `None` without such a landing.
    pub fn effective_restitution(&self) -> Option<(f64, f64)> {
        let useful: Vec<&Landing> = self
            .landings
            .iter()
            .filter(|l| l.omega_before.abs() > 1e-6)
            .collect();
        if useful.is_empty() {
            return None;
        }
        let before: f64 = useful.iter().map(|l| l.omega_before.abs()).sum();
        let magnitude = useful.iter().map(|l| l.omega_after.abs()).sum::<f64>() / before;
        let signed = useful
            .iter()
            .map(|l| -l.omega_after * l.omega_before.signum())
            .sum::<f64>()
            / before;
        Some((magnitude, signed))
    }
}

fn slot(e: Edge) -> usize {
    match e {
        Edge::Left => 0,
        Edge::Right => 1,
    }
}

/// A lift that may still turn out to be a bounce.
#[derive(Debug, Clone, Copy)]
struct Pending {
    t: f64,
    /// Was the other edge on the ground at the lift (an uplift), or not (a hop)?
    other_down: bool,
}

/// A touch held back as possible lift-off chatter: its time and the angular velocities
/// before and after its impulse (none for a soft contact's touch).
type HeldTouch = (f64, Option<(f64, f64)>);

/// Builds [`Events`] from the facts an engine reports (see the module docs).
#[derive(Debug, Clone)]
pub struct EventLog {
    events: Events,
    touching: [bool; 2],
    /// Index into `events.landings` and time of the last landing (either edge).
    last_landing: Option<(usize, f64)>,
    /// A lift within [`DEBOUNCE`] of the last landing, not yet known to be a bounce.
    pending: [Option<Pending>; 2],
    /// An open flight (both edges off): start time, largest height of the lower rim point.
    hop: Option<(f64, f64)>,
    /// A touch within [`DEBOUNCE`] of the same edge's uplift, not yet known to be lift-off
    /// chatter: its time and angular velocities.
    chatter: [Option<HeldTouch>; 2],
    /// Angular velocity below which an impact is a touch at rest (may be chatter), rad/s.
    rest_omega: f64,
}

impl EventLog {
    /// A log for a body that starts touching the ground with `touching` (left, right). A
    /// body released on one edge (the other lifted) has its onset at `t = 0`.
    pub fn new(touching: [bool; 2]) -> Self {
        let hop = (!touching[0] && !touching[1]).then_some((0.0, 0.0));
        let mut events = Events::default();
        if touching[0] != touching[1] {
            let (edge, pivot) = if touching[0] {
                (Edge::Right, Edge::Left)
            } else {
                (Edge::Left, Edge::Right)
            };
            events.uplifts.push(Onset {
                t: 0.0,
                edge,
                pivot,
            });
        }
        EventLog {
            events,
            touching,
            last_landing: None,
            pending: [None, None],
            hop,
            chatter: [None, None],
            rest_omega: 0.0,
        }
    }

    /// The base is `width` (m) wide, the distance of a landing rim point from the pivot: an
    /// impact whose rim-point speed `|omega| width` is below [`crate::impact::REST_SPEED`]
    /// is a touch at rest, which may be lift-off chatter (module docs). Without it only
    /// touches reported without an impulse (a soft contact's) can be.
    pub fn with_base_width(mut self, width: f64) -> Self {
        self.rest_omega = crate::impact::REST_SPEED / width.max(f64::MIN_POSITIVE);
        self
    }

    /// Which rim points touch now (left, right).
    pub fn touching(&self) -> [bool; 2] {
        self.touching
    }

    /// The number of landings so far.
    pub fn landings(&self) -> usize {
        self.events.landings.len()
    }

    /// Reports that from `t` on the rim points touching the ground are `touching` (left,
    /// right), with the rim points at heights `uplift` (m).
    pub fn contact(&mut self, t: f64, touching: [bool; 2], uplift: [f64; 2]) {
        self.expire(t);
        if let Some((_, h)) = self.hop.as_mut() {
            *h = h.max(uplift[0].min(uplift[1]));
        }
        for e in [Edge::Left, Edge::Right] {
            let i = slot(e);
            if self.touching[i] && !touching[i] {
                self.lift(t, e, touching[1 - i]);
                self.touching[i] = false;
            }
        }
        for e in [Edge::Left, Edge::Right] {
            let i = slot(e);
            if !self.touching[i] && touching[i] {
                self.touch(t, e, None);
            }
        }
    }

    /// Reports an impulse at `edge` at `t` with the angular velocity before and after it.
    /// The edge has touched the ground at `t` (an impulse on an edge that is already down,
    /// e.g. the old pivot of a landing, is no event); report its contact state after the
    /// impulse with [`EventLog::contact`].
    pub fn impact(&mut self, t: f64, edge: Edge, omega_before: f64, omega_after: f64) {
        self.expire(t);
        if !self.touching[slot(edge)] {
            self.touch(t, edge, Some((omega_before, omega_after)));
        }
    }

    /// Reports that the body fell over `edge` at `t`.
    pub fn overturned(&mut self, t: f64, edge: Edge) {
        self.expire(t);
        self.events.overturned = Some(Overturn { t, edge });
    }

    /// Finishes the log at the run's end time `t_end` (s).
    pub fn finish(mut self, t_end: f64) -> Events {
        self.expire(f64::INFINITY);
        if let Some((t0, h)) = self.hop.take() {
            self.events.hops.push(Hop {
                t: t0,
                duration: t_end - t0,
                height: h,
            });
        }
        let ev = &mut self.events;
        ev.uplifts.sort_by(|a, b| a.t.total_cmp(&b.t));
        ev.hops.sort_by(|a, b| a.t.total_cmp(&b.t));
        ev.onset = ev.uplifts.first().copied();
        self.events
    }

    /// The events so far (landings may still gain bounces).
    pub fn events(&self) -> &Events {
        &self.events
    }

    fn recent(&self, t: f64) -> bool {
        self.last_landing.is_some_and(|(_, tl)| t - tl < DEBOUNCE)
    }

    fn lift(&mut self, t: f64, e: Edge, other_down: bool) {
        let i = slot(e);
        if let Some((tc, _)) = self.chatter[i] {
            if t - tc < DEBOUNCE {
                // Lift-off chatter: the uplift goes on from its first lift.
                self.chatter[i] = None;
                return;
            }
        }
        self.flush_chatter();
        let recent = self.recent(t);
        if recent {
            self.pending[i] = Some(Pending { t, other_down });
        } else {
            self.commit_lift(t, e, other_down);
        }
    }

    fn commit_lift(&mut self, t: f64, e: Edge, other_down: bool) {
        if other_down {
            self.events.uplifts.push(Onset {
                t,
                edge: e,
                pivot: e.other(),
            });
        } else if self.hop.is_none() {
            self.hop = Some((t, 0.0));
        }
    }

    /// Whether a touch of `e` at `t` may be chatter of its lift-off: at rest (no impulse, or
    /// one below the rest speed), the other edge down, no flight, and the last uplift of `e`
    /// less than [`DEBOUNCE`] ago with no landing since.
    fn may_be_chatter(&self, t: f64, e: Edge, omegas: Option<(f64, f64)>) -> bool {
        let i = slot(e);
        if omegas.is_some_and(|(wb, _)| wb.abs() >= self.rest_omega) {
            return false;
        }
        let Some(u) = self.events.uplifts.iter().rev().find(|u| u.edge == e) else {
            return false;
        };
        self.touching[1 - i]
            && self.hop.is_none()
            && self.pending[i].is_none()
            && t - u.t < DEBOUNCE
            && self.last_landing.is_none_or(|(_, tl)| tl < u.t)
    }

    /// Touches held back as possible chatter are landings after all.
    fn flush_chatter(&mut self) {
        for e in [Edge::Left, Edge::Right] {
            if let Some((tc, omegas)) = self.chatter[slot(e)].take() {
                self.land(tc, e, omegas);
            }
        }
    }

    fn touch(&mut self, t: f64, e: Edge, omegas: Option<(f64, f64)>) {
        self.flush_chatter();
        let i = slot(e);
        if self.may_be_chatter(t, e, omegas) {
            self.touching[i] = true;
            self.chatter[i] = Some((t, omegas));
            return;
        }
        self.land(t, e, omegas);
    }

    /// `e` touches at `t`: a landing, or a bounce of the last one.
    fn land(&mut self, t: f64, e: Edge, omegas: Option<(f64, f64)>) {
        let i = slot(e);
        self.touching[i] = true;
        // A hop ends when either edge touches; if the other edge stays up the body now
        // pivots on this one.
        if let Some((t0, h)) = self.hop.take() {
            self.events.hops.push(Hop {
                t: t0,
                duration: t - t0,
                height: h,
            });
            if !self.touching[1 - i] && self.pending[1 - i].is_none() {
                self.events.uplifts.push(Onset {
                    t,
                    edge: e.other(),
                    pivot: e,
                });
            }
        }
        // The other edge left in a bounce flight and stays up: its lift is an uplift about
        // this edge (unless it too comes back within DEBOUNCE).
        if !self.touching[1 - i] {
            if let Some(p) = self.pending[1 - i].as_mut() {
                p.other_down = true;
            }
        }
        let (wb, wa) = omegas.unwrap_or((0.0, 0.0));
        match (self.pending[i].take(), self.last_landing) {
            (Some(_), Some((k, tl))) if t - tl < DEBOUNCE => {
                // A bounce of the last landing.
                let l = &mut self.events.landings[k];
                l.bounces += 1;
                if omegas.is_some() {
                    l.omega_settled = wa;
                }
            }
            (pending, _) => {
                if let Some(p) = pending {
                    self.commit_lift(p.t, e, p.other_down);
                }
                self.last_landing = Some((self.events.landings.len(), t));
                self.events.landings.push(Landing {
                    t,
                    edge: e,
                    omega_before: wb,
                    omega_after: wa,
                    omega_settled: wa,
                    bounces: 0,
                });
            }
        }
    }

    /// Lifts pending for longer than [`DEBOUNCE`] after their landing are real lifts; touches
    /// not followed by a lift within [`DEBOUNCE`] are landings.
    fn expire(&mut self, t: f64) {
        for e in [Edge::Left, Edge::Right] {
            let i = slot(e);
            if let Some((tc, omegas)) = self.chatter[i] {
                if t - tc >= DEBOUNCE {
                    self.chatter[i] = None;
                    self.land(tc, e, omegas);
                }
            }
            if let (Some(p), Some((_, tl))) = (self.pending[i], self.last_landing) {
                if t - tl >= DEBOUNCE {
                    self.pending[i] = None;
                    self.commit_lift(p.t, e, p.other_down);
                }
            }
        }
    }
}

/// Replaces the raw angular acceleration around each landing (from the sample before contact
/// to the end of the impact) by a hold of the value before the landing, giving the angular
/// acceleration without the landing impulses. The result goes to `s.theta_ddot_smooth`.
pub fn remove_impulses(s: &mut Series, events: &Events) {
    let dt = s.dt().max(1e-12);
    let n = s.len();
    s.theta_ddot_smooth = s.theta_ddot.clone();
    for l in &events.landings {
        let ic = ((l.t - s.t[0]) / dt).floor().max(0.0) as usize;
        if ic >= n {
            continue;
        }
        let i0 = ic.saturating_sub(2);
        let w0 = i0.saturating_sub((0.02 / dt) as usize);
        let calm = s.theta_ddot[w0..=i0]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let limit = 2.0 * calm + 1e-6;
        let hold_value = s.theta_ddot[i0];
        let hold = ((0.002 / dt) as usize).max(3);
        let mut run = 0usize;
        let end = n.min(ic + (0.2 / dt) as usize);
        let mut j_end = end;
        for j in ic..end {
            if s.theta_ddot[j].abs() <= limit {
                run += 1;
                if run >= hold {
                    j_end = j + 1 - run;
                    break;
                }
            } else {
                run = 0;
            }
        }
        for v in &mut s.theta_ddot_smooth[i0..j_end] {
            *v = hold_value;
        }
    }
}

/// The angular velocities of a soft-contact landing measured from the series (for engines
/// that do not report an impulse, i.e. Rapier's own solver): `omega_before` extrapolated to
/// the contact time `tc` from the samples before it; `omega_after` a line fitted to the
/// angular velocity once the impact is over (the angular acceleration back within twice its
/// range before the impact for 10 ms), extrapolated back to `tc`.
pub fn measure_soft_landing(s: &Series, tc: f64) -> (f64, f64) {
    let n = s.len();
    let dt = s.dt().max(1e-12);
    let ic = (((tc - s.t[0]) / dt).ceil().max(1.0) as usize).min(n - 1);
    let ib = ic.saturating_sub(1);
    let ib0 = ib.saturating_sub(3);
    let slope_b = if ib > ib0 {
        (s.omega[ib] - s.omega[ib0]) / (s.t[ib] - s.t[ib0])
    } else {
        0.0
    };
    let omega_before = s.omega[ib] + slope_b * (tc - s.t[ib]);
    let w0 = ib.saturating_sub((0.02 / dt) as usize);
    let calm = s.theta_ddot[w0..=ib]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let limit = 2.0 * calm + 1e-6;
    let hold = ((0.01 / dt) as usize).max(3);
    let mut run = 0usize;
    let end = n.min(ic + (0.2 / dt) as usize);
    let mut ie = None;
    for j in ic..end {
        if s.theta_ddot[j].abs() <= limit {
            run += 1;
            if run >= hold {
                ie = Some(j + 1 - run);
                break;
            }
        } else {
            run = 0;
        }
    }
    let omega_after = match ie {
        Some(j0) => {
            let j1 = (j0 + (0.01 / dt) as usize).min(n - 1);
            if j1 > j0 {
                let slope = (s.omega[j1] - s.omega[j0]) / (s.t[j1] - s.t[j0]);
                s.omega[j0] - slope * (s.t[j0] - tc)
            } else {
                s.omega[j0]
            }
        }
        None => s.omega[(ic + 1).min(n - 1)],
    };
    (omega_before, omega_after)
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOWN: [f64; 2] = [0.0, 0.0];

    #[test]
    fn rocking_cycle() {
        let mut log = EventLog::new([true, true]);
        log.contact(1.0, [true, false], [0.0, 1e-3]);
        log.impact(1.5, Edge::Right, -0.2, 0.1);
        log.contact(1.5, [false, true], [1e-6, 0.0]);
        log.impact(2.0, Edge::Left, 0.1, 0.0);
        log.contact(2.0, [true, true], DOWN);
        let ev = log.finish(3.0);
        assert_eq!(ev.onset.unwrap().t, 1.0);
        assert_eq!(ev.onset.unwrap().pivot, Edge::Left);
        assert_eq!(ev.uplifts.len(), 2);
        assert_eq!(ev.uplifts[1].edge, Edge::Left);
        assert_eq!(ev.landings.len(), 2);
        assert_eq!(ev.landings[0].omega_after, 0.1);
        assert!(ev.hops.is_empty());
    }

    /// A body released on one edge: the onset is the release, the lifted edge and the pivot
    /// named; flat or airborne starts have none.
    #[test]
    fn released_on_one_edge_has_its_onset_at_zero() {
        let ev = EventLog::new([false, true]).finish(1.0);
        let o = ev.onset.expect("no onset");
        assert_eq!((o.t, o.edge, o.pivot), (0.0, Edge::Left, Edge::Right));
        assert!(EventLog::new([true, true]).finish(1.0).onset.is_none());
        assert!(EventLog::new([false, false]).finish(1.0).onset.is_none());
    }

    /// A heavy edge let go over a few steps: lift, touch 66 us later, lift again. One
    /// uplift at the first lift, no landing; the landing that ends the uplift is counted.
    #[test]
    fn lift_off_chatter_is_one_uplift() {
        let mut log = EventLog::new([true, true]).with_base_width(51.5);
        log.contact(2.532314, [false, true], [1e-9, 0.0]);
        log.impact(2.532380, Edge::Left, 2.5e-8, -1e-9);
        log.contact(2.532380, [true, true], DOWN);
        log.contact(2.532381, [false, true], [1e-9, 0.0]);
        log.impact(2.5848, Edge::Left, 4e-4, 1e-6);
        log.contact(2.5848, [true, true], DOWN);
        let ev = log.finish(3.0);
        assert_eq!(ev.uplifts.len(), 1, "{:?}", ev.uplifts);
        assert_eq!(ev.uplifts[0].t, 2.532314);
        assert_eq!(ev.landings.len(), 1, "{:?}", ev.landings);
        assert_eq!(ev.landings[0].t, 2.5848);
    }

    /// A short uplift that ends on the ground (the edge stays down) is an uplift and a
    /// landing, however short: near the onset threshold that is all the rocking there is.
    /// So is a fast return that lifts again at once (a Newton rebound).
    #[test]
    fn a_short_uplift_that_stays_down_is_a_landing() {
        let mut log = EventLog::new([true, true]).with_base_width(51.5);
        log.contact(0.5, [true, false], [0.0, 1e-7]);
        log.impact(0.51, Edge::Right, -2e-3, 1e-3);
        log.contact(0.51, [true, false], [0.0, 0.0]);
        log.contact(0.8, [true, false], [0.0, 1e-3]);
        let ev = log.finish(0.9);
        assert_eq!(
            ev.landings.len(),
            1,
            "a rebound is a landing: {:?}",
            ev.landings
        );
        let mut log = EventLog::new([true, true]).with_base_width(51.5);
        log.contact(1.0, [true, false], [0.0, 1e-7]);
        log.impact(1.005, Edge::Right, -1e-4, 0.0);
        log.contact(1.005, [true, true], DOWN);
        log.contact(1.5, [true, true], DOWN);
        let ev = log.finish(2.0);
        assert_eq!(ev.uplifts.len(), 1);
        assert_eq!(ev.landings.len(), 1);
        assert_eq!(
            (ev.landings[0].t, ev.landings[0].omega_before),
            (1.005, -1e-4)
        );
    }

    /// Chatter: the landed edge leaves and touches again within DEBOUNCE: one landing with a
    /// bounce, no uplift, no hop.
    #[test]
    fn bounces_merge() {
        let mut log = EventLog::new([true, false]);
        log.impact(1.0, Edge::Right, -0.4, -0.35);
        log.contact(1.0, [false, false], [1e-6, 0.0]);
        log.impact(1.01, Edge::Right, -0.35, -0.33);
        log.contact(1.01, [false, true], [1e-5, 0.0]);
        let ev = log.finish(2.0);
        assert_eq!(ev.landings.len(), 1);
        assert_eq!(ev.landings[0].bounces, 1);
        assert_eq!(ev.landings[0].omega_after, -0.35);
        assert_eq!(ev.landings[0].omega_settled, -0.33);
        assert!(ev.hops.is_empty(), "{:?}", ev.hops);
        // Released on its left edge (the onset at 0); the left edge left during the bounce
        // flight and stays up: an uplift at 1.0 s.
        assert_eq!(ev.uplifts.len(), 2);
        assert_eq!((ev.uplifts[0].t, ev.uplifts[0].edge), (0.0, Edge::Right));
        assert_eq!((ev.uplifts[1].t, ev.uplifts[1].edge), (1.0, Edge::Left));
    }

    /// A rebound about the old pivot that lasts longer than DEBOUNCE is an uplift of the
    /// landed edge, logged at its lift time, and its return is a new landing.
    #[test]
    fn long_rebound_is_an_uplift() {
        let mut log = EventLog::new([true, false]);
        log.impact(1.0, Edge::Right, -0.4, 0.12);
        log.contact(1.0, [true, false], [0.0, 0.0]);
        log.contact(1.05, [true, false], [0.0, 1e-3]);
        log.impact(1.2, Edge::Right, -0.12, 0.0);
        log.contact(1.2, [true, true], DOWN);
        let ev = log.finish(2.0);
        assert_eq!(ev.landings.len(), 2);
        // The release (0 s) and the rebound (1.0 s).
        assert_eq!(ev.uplifts.len(), 2);
        assert_eq!(ev.uplifts[1].t, 1.0);
        assert!(ev.landings[0].t < ev.uplifts[1].t + 1e-12);
    }

    /// After a dead stop the old pivot pops up and down again within DEBOUNCE (the load moving
    /// over to the landed edge on a soft contact): chatter of the landing, not a landing.
    #[test]
    fn old_pivot_chatter_merges() {
        let mut log = EventLog::new([true, false]);
        log.impact(2.0, Edge::Right, -0.016, 0.0);
        log.contact(2.0, [true, true], DOWN);
        log.contact(2.0001, [false, true], [1e-7, 0.0]);
        log.impact(2.0004, Edge::Left, 4e-6, 7e-6);
        log.contact(2.0004, [true, true], DOWN);
        log.contact(2.01, [false, true], [1e-6, 0.0]);
        log.impact(2.2, Edge::Left, 0.016, 0.0);
        log.contact(2.2, [true, true], DOWN);
        let ev = log.finish(3.0);
        assert_eq!(ev.landings.len(), 2, "{:?}", ev.landings);
        assert_eq!(ev.landings[0].bounces, 1);
        assert_eq!(ev.landings[1].edge, Edge::Left);
        // The release (0 s) and the real uplift of the old pivot (2.01 s).
        assert_eq!(ev.uplifts.len(), 2);
        assert_eq!((ev.uplifts[1].t, ev.uplifts[1].edge), (2.01, Edge::Left));
    }

    #[test]
    fn hop_from_a_pivot() {
        let mut log = EventLog::new([true, false]);
        log.contact(1.0, [false, false], [0.0, 0.01]);
        log.contact(1.02, [false, false], [0.002, 0.01]);
        log.impact(1.05, Edge::Left, -0.1, 0.0);
        log.contact(1.05, [true, false], [0.0, 0.01]);
        let ev = log.finish(2.0);
        assert_eq!(ev.hops.len(), 1);
        assert!((ev.hops[0].duration - 0.05).abs() < 1e-12);
        assert_eq!(ev.hops[0].height, 0.002);
    }
}
