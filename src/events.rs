//! Event detection on sampled probes (used for the Rapier runs; the direct integrator reports
//! its events exactly).
//!
//! An edge is *off the ground* when its uplift exceeds the threshold. From the sequence of
//! supports:
//! - **uplift** (onset for the first): flat -> pivoting; the lifted edge and the pivot;
//! - **landing**: a lifted edge comes back below the threshold. The contact time is where its
//!   uplift crosses zero (linear between samples); `omega_before` is the angular velocity
//!   extrapolated to that time from the last samples before the threshold was crossed (the
//!   speculative contact may act a little early); `omega_after` is the *settled* angular
//!   velocity: a straight line fitted to the angular velocity once the impact is over
//!   (the angular acceleration is back within the range it had before the impact),
//!   extrapolated back to the contact time. With soft contacts the velocity right at the old
//!   edge's lift-off is not the one that carries the body to its next peak; this one is.
//! - **hop**: both edges off the ground; start, duration and the largest lift of the lower
//!   edge.
//!
//! A soft contact can let a landed edge bounce back above the threshold for a few
//! milliseconds: a re-lift and re-landing of the same edge within [`DEBOUNCE`] of its landing
//! is part of that landing (its settled angular velocity is taken after the last touch), not
//! a new uplift.

use crate::probe::{Edge, Events, Hop, Landing, Onset, Series, Support};

/// Time after a landing within which a bounce of the same edge belongs to that landing, s.
pub const DEBOUNCE: f64 = 0.02;

/// Finds the events in `s` with the uplift threshold `threshold` (m).
pub fn detect(s: &Series, threshold: f64) -> Events {
    let mut ev = Events::default();
    let n = s.len();
    if n < 2 {
        return ev;
    }
    let support = |i: usize| Support::from_uplift(s.uplift_left[i], s.uplift_right[i], threshold);
    let lifted = |i: usize, e: Edge| match e {
        Edge::Left => s.uplift_left[i] > threshold,
        Edge::Right => s.uplift_right[i] > threshold,
    };
    let mut hop_start: Option<(usize, f64)> = None;
    // Per edge (left, right): index in ev.landings and time of its last landing.
    let mut last_landing: [Option<(usize, f64)>; 2] = [None, None];
    let slot = |e: Edge| match e {
        Edge::Left => 0,
        Edge::Right => 1,
    };
    let bouncing = |last: &[Option<(usize, f64)>; 2], e: Edge, t: f64| {
        last[slot(e)].is_some_and(|(_, tl)| t - tl < DEBOUNCE)
    };
    for i in 1..n {
        let (a, b) = (support(i - 1), support(i));
        if a == b {
            if b == Support::Airborne {
                if let Some((_, h)) = hop_start.as_mut() {
                    *h = h.max(s.uplift_left[i].min(s.uplift_right[i]));
                }
            }
            continue;
        }
        // Uplift starts: an edge goes from down to up while the other stays down.
        for e in [Edge::Left, Edge::Right] {
            if !lifted(i - 1, e)
                && lifted(i, e)
                && !lifted(i, e.other())
                && !bouncing(&last_landing, e, s.t[i])
            {
                let onset = Onset {
                    t: s.t[i],
                    edge: e,
                    pivot: e.other(),
                };
                if ev.onset.is_none() {
                    ev.onset = Some(onset);
                }
                ev.uplifts.push(onset);
            }
        }
        // Landing: an edge goes from up to down.
        for e in [Edge::Left, Edge::Right] {
            if lifted(i - 1, e) && !lifted(i, e) {
                let l = landing(s, i, e);
                match last_landing[slot(e)] {
                    Some((k, tl)) if l.t - tl < DEBOUNCE => {
                        // A bounce: the same landing, settled after this touch.
                        ev.landings[k].omega_after = l.omega_after;
                    }
                    _ => {
                        last_landing[slot(e)] = Some((ev.landings.len(), l.t));
                        ev.landings.push(l);
                    }
                }
            }
        }
        if b == Support::Airborne && hop_start.is_none() {
            hop_start = Some((i, s.uplift_left[i].min(s.uplift_right[i])));
        }
        if a == Support::Airborne && b != Support::Airborne {
            if let Some((i0, h)) = hop_start.take() {
                ev.hops.push(Hop {
                    t: s.t[i0],
                    duration: s.t[i] - s.t[i0],
                    height: h,
                });
            }
        }
    }
    if let Some((i0, h)) = hop_start {
        ev.hops.push(Hop {
            t: s.t[i0],
            duration: s.t[n - 1] - s.t[i0],
            height: h,
        });
    }
    ev
}

fn uplift(s: &Series, i: usize, e: Edge) -> f64 {
    match e {
        Edge::Left => s.uplift_left[i],
        Edge::Right => s.uplift_right[i],
    }
}

/// Builds the landing of edge `e`, which went below the threshold at sample `i`.
fn landing(s: &Series, i: usize, e: Edge) -> Landing {
    let n = s.len();
    let dt = s.dt().max(1e-12);
    // Contact time: the uplift crosses zero at or after sample i - 1.
    let mut tc = s.t[i];
    let mut ic = i;
    for j in (i - 1)..n.min(i + (0.05 / dt) as usize + 2) {
        if j + 1 >= n {
            break;
        }
        let (u0, u1) = (uplift(s, j, e), uplift(s, j + 1, e));
        if u0 > 0.0 && u1 <= 0.0 {
            tc = s.t[j] + u0 / (u0 - u1) * (s.t[j + 1] - s.t[j]);
            ic = j + 1;
            break;
        }
        if u0 <= 0.0 {
            tc = s.t[j];
            ic = j;
            break;
        }
    }
    // Before: line through the last samples above the threshold, evaluated at tc.
    let ib = i.saturating_sub(1);
    let ib0 = ib.saturating_sub(3);
    let slope_b = if ib > ib0 {
        (s.omega[ib] - s.omega[ib0]) / (s.t[ib] - s.t[ib0])
    } else {
        0.0
    };
    let omega_before = s.omega[ib] + slope_b * (tc - s.t[ib]);
    // The angular-acceleration range before the impact (20 ms window).
    let w0 = ib.saturating_sub((0.02 / dt) as usize);
    let calm = s.theta_ddot[w0..=ib]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let limit = 2.0 * calm + 1e-6;
    // The impact is over when the angular acceleration stays within `limit` for 10 ms (a
    // soft contact can let the landed edge bounce for several milliseconds).
    let hold = ((0.01 / dt) as usize).max(3);
    let mut ie = None;
    let mut run = 0usize;
    let end = n.min(ic + (0.2 / dt) as usize);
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
    Landing {
        t: tc,
        edge: e,
        omega_before,
        omega_after,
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
