//! De-amplification of rocking by landing impacts: the question the paper leaves as future
//! work. With a restitution coefficient `e` it guesses that the angular acceleration falls to
//! `e^n` times the closed form after `n` landings (0.7 or 0.49 for one or two landings at
//! `e = 0.7`). This module runs the tank for a set of restitutions (landings by Newton's
//! impact law, [`crate::impact`]) in the chosen engine and, beside it, in the direct
//! integration, and compares landing by landing the simulated peak filtered angular
//! acceleration with the closed-form estimate and with that hypothesis, with the set `e` and
//! with the effective restitution the run's landings had.

use rayon::prelude::*;
use serde::Serialize;

use crate::excitation::GroundMotion;
use crate::model::Model;
use crate::run::{self, Engine, Outcome, RunError, RunOptions};

/// One landing of a de-amplification run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LandingRow {
    /// Landing number (1 = after the first landing).
    pub n: usize,
    /// Time of the peak after landing `n`, s.
    pub t: f64,
    /// Peak |filtered angular acceleration| between landing `n` and the next, rad/s^2.
    pub theta_ddot_filtered: f64,
    /// The closed-form estimate at that time (Eq. 16, paper parameters), rad/s^2.
    pub estimate: Option<f64>,
    /// `theta_ddot_filtered / estimate`.
    pub ratio: Option<f64>,
    /// The paper's hypothesis for `ratio`: `e^n` with the set restitution.
    pub hypothesis_set: f64,
    /// The same with the effective restitution measured in the run.
    pub hypothesis_effective: f64,
    /// The direct integration of the same run: its peak after its landing `n`, rad/s^2.
    pub direct_theta_ddot_filtered: Option<f64>,
    /// Its ratio to its own estimate at that time.
    pub direct_ratio: Option<f64>,
}

/// One restitution coefficient.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Run {
    /// The restitution set on the colliders.
    pub restitution: f64,
    /// Effective landing restitution: `sum |omega_after| / sum |omega_before|` over the
    /// landings ([`crate::events::Events::effective_restitution`]).
    pub effective_restitution: f64,
    /// The same signed (positive: rebound about the old edge; negative: rotation goes on
    /// about the landed edge).
    pub effective_signed: f64,
    /// Landings seen in the run.
    pub landings_seen: usize,
    /// Per landing.
    pub landings: Vec<LandingRow>,
    /// Peak before the first landing (from onset), rad/s^2, and its estimate.
    pub before_first: Option<(f64, Option<f64>)>,
    /// Least-squares decay factor per landing of `ratio` (`ratio_n ~ c q^n`), if defined.
    pub fitted_decay: Option<f64>,
    /// Hops in the run.
    pub hops: usize,
    /// Largest uplift of either edge, m.
    pub max_uplift: f64,
    /// The body overturned at this time, s (the run stopped there).
    pub overturned: Option<f64>,
    /// The direct integration's effective restitution and landing count, when it ran.
    pub direct: Option<(f64, usize)>,
    /// The error budget of the run from Eq. (16) to Rapier (tank models, with the direct
    /// integration beside).
    pub budget: Option<crate::budget::Budget>,
}

/// Runs the model once per restitution in `restitutions` (in parallel), reporting `landings`
/// landings each; with `direct`, the direct integration of each run beside it and, for tank
/// models, the error budget (the paper's equations and both analogue engines,
/// [`crate::budget`]). `s_record`, when given, is the constant `S` from a record's spectrum.
/// Returns each run's summary and outcome.
pub fn deamplify(
    model: &Model,
    ground: &GroundMotion,
    base: &RunOptions,
    restitutions: &[f64],
    landings: usize,
    s_record: Option<f64>,
    direct: bool,
) -> Result<Vec<(Run, Outcome)>, RunError> {
    restitutions
        .par_iter()
        .map(|&e| {
            let mut opts = *base;
            opts.sim.restitution = e;
            let out = run::run(model, ground, &opts, |_| {})?;
            let w = opts.tank.uplift_width;
            let mut summary = summarise(model, &out, e, landings, s_record, w);
            if direct && opts.engine != Engine::Ode {
                let ode = match model {
                    Model::Tank(_) => {
                        let (b, [_, ode, _]) = crate::budget::budget(
                            model,
                            ground,
                            &opts,
                            Some(&out),
                            landings,
                            s_record,
                        )?;
                        summary.budget = Some(b);
                        ode
                    }
                    _ => run::run(
                        model,
                        ground,
                        &RunOptions {
                            engine: Engine::Ode,
                            ..opts
                        },
                        |_| {},
                    )
                    .ok(),
                };
                if let Some(ode) = ode {
                    let d = summarise(model, &ode, e, landings, s_record, w);
                    for row in &mut summary.landings {
                        if let Some(dr) = d.landings.iter().find(|x| x.n == row.n) {
                            row.direct_theta_ddot_filtered = Some(dr.theta_ddot_filtered);
                            row.direct_ratio = dr.ratio;
                        }
                    }
                    summary.direct = Some((d.effective_restitution, d.landings_seen));
                }
            }
            Ok((summary, out))
        })
        .collect()
}

fn summarise(
    model: &Model,
    out: &Outcome,
    e: f64,
    landings: usize,
    s_record: Option<f64>,
    width: f64,
) -> Run {
    let ls = &out.events.landings;
    let (e_mag, e_sgn) = out
        .events
        .effective_restitution()
        .unwrap_or((f64::NAN, f64::NAN));
    let zmax = out.report.zmax;
    let params = match model {
        Model::Tank(t) => crate::analytic::Parameters::from_tank(t, width, true),
        _ => None,
    };
    // With a record, S is the spectrum's constant; otherwise the report's S(t).
    let estimate_at = |s: f64| -> Option<f64> {
        crate::report::closed_form(params.as_ref(), &out.mechanism, s_record.unwrap_or(s), zmax)
    };
    let mut rows = Vec::new();
    let mut before_first = None;
    for p in &out.report.peaks {
        let est = estimate_at(p.s_ratio);
        if p.landing == 0 {
            before_first = Some((p.theta_ddot_filtered, est));
            continue;
        }
        if p.landing > landings {
            break;
        }
        let ratio = est.filter(|x| *x > 0.0).map(|x| p.theta_ddot_filtered / x);
        rows.push(LandingRow {
            n: p.landing,
            t: p.t,
            theta_ddot_filtered: p.theta_ddot_filtered,
            estimate: est,
            ratio,
            hypothesis_set: e.powi(p.landing as i32),
            hypothesis_effective: e_mag.powi(p.landing as i32),
            direct_theta_ddot_filtered: None,
            direct_ratio: None,
        });
    }
    // ln(ratio_n) = ln c + n ln q, least squares.
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .filter_map(|r| r.ratio.filter(|x| *x > 0.0).map(|x| (r.n as f64, x.ln())))
        .collect();
    let fitted_decay = if pts.len() >= 2 {
        let m = pts.len() as f64;
        let sx: f64 = pts.iter().map(|p| p.0).sum();
        let sy: f64 = pts.iter().map(|p| p.1).sum();
        let sxx: f64 = pts.iter().map(|p| p.0 * p.0).sum();
        let sxy: f64 = pts.iter().map(|p| p.0 * p.1).sum();
        let den = m * sxx - sx * sx;
        (den != 0.0).then(|| ((m * sxy - sx * sy) / den).exp())
    } else {
        None
    };
    Run {
        restitution: e,
        effective_restitution: e_mag,
        effective_signed: e_sgn,
        landings_seen: ls.len(),
        landings: rows,
        before_first,
        fitted_decay,
        hops: out.events.hops.len(),
        max_uplift: out.report.max_uplift_left.max(out.report.max_uplift_right),
        overturned: out.events.overturned.map(|o| o.t),
        direct: None,
        budget: None,
    }
}

/// The landings (numbers) at which `ratio` is within 25 % of `factor^n` (the paper's
/// hypothesis with `factor` = the set or the effective restitution).
pub fn holds_at(r: &Run, factor: f64) -> Vec<usize> {
    r.landings
        .iter()
        .filter(|l| {
            let h = factor.powi(l.n as i32);
            l.ratio.is_some_and(|x| (x - h).abs() <= 0.25 * h)
        })
        .map(|l| l.n)
        .collect()
}

/// A one-line verdict on the paper's `e^n` hypothesis for one run: at which landings the
/// simulated ratio is within 25 % of `e^n`, with the set and with the effective `e`, and the
/// decay per landing fitted to the simulated ratios.
pub fn verdict(r: &Run) -> String {
    let with_ratio = r.landings.iter().filter(|l| l.ratio.is_some()).count();
    if with_ratio == 0 {
        return format!(
            "e = {}: no landing with an estimate to test the hypothesis",
            r.restitution
        );
    }
    let list = |v: Vec<usize>| {
        if v.is_empty() {
            "at none".to_string()
        } else {
            format!(
                "at n = {}",
                v.iter()
                    .map(|n| n.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    };
    format!(
        "e = {}: the hypothesis e^n holds (within 25 %) {} of {} landings with the set e, {} with the effective e = {:.3}; fitted decay of the simulated ratio {} per landing",
        r.restitution,
        list(holds_at(r, r.restitution)),
        with_ratio,
        list(holds_at(r, r.effective_restitution)),
        r.effective_restitution,
        r.fitted_decay.map_or("-".to_string(), |q| format!("{q:.3}")),
    )
}
