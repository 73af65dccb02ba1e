//! The error budget from the paper's closed form to the rigid-body run: per landing `n`, the
//! peak filtered angular acceleration after it by five routes, each a step away from the
//! last, so that the difference between the simulation and Eq. (16) is split into the error
//! of each assumption:
//!
//! - (a) Eq. (16) with `S(t)` of the anchored bulging oscillator (the estimate the reports
//!   put beside every peak);
//! - (b) Eq. (16) with the effective `S` the bulging mass actually reached in the run of the
//!   paper's equations up to that time: (a) -> (b) is the error of the magnification factor;
//! - (c) Eq. (6)-(7) integrated ([`crate::paper`]): (b) -> (c) is the simplification of
//!   Section 4 (sin and cos dropped, centrifugal and Coriolis terms dropped, the rocking
//!   instant taken at the bulging peak);
//! - (d) the rigid analogue by direct integration ([`crate::ode`]): (c) -> (d) is the
//!   analogue's mass matrix (symmetric, where Eq. 6-7's is not) and its landings;
//! - (e) the analogue in Rapier ([`crate::sim`]): (d) -> (e) is the contact model.
//!
//! Landings are counted in each run separately (the `n`-th landing of each run).

use std::fmt::Write as _;

use serde::Serialize;

use crate::analytic::Parameters;
use crate::excitation::GroundMotion;
use crate::model::Model;
use crate::report;
use crate::run::{self, Engine, Outcome, RunError, RunOptions};

/// One landing of the budget.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BudgetRow {
    /// Landing number (0: from onset to the first landing).
    pub n: usize,
    /// Time of the peak of the paper-equation run after landing `n`, s.
    pub t: f64,
    /// `S` of the anchored oscillator at `t` (or the record's spectrum).
    pub s_anchored: f64,
    /// (a) Eq. (16) with it, rad/s^2.
    pub eq16_anchored: Option<f64>,
    /// The effective `S` reached by the bulging mass of Eq. (6)-(7) up to `t`.
    pub s_effective: f64,
    /// (b) Eq. (16) with it, rad/s^2.
    pub eq16_effective: Option<f64>,
    /// (c) Eq. (6)-(7) integrated, rad/s^2.
    pub paper: Option<f64>,
    /// (d) the analogue by direct integration, rad/s^2.
    pub analogue_direct: Option<f64>,
    /// (e) the analogue in Rapier, rad/s^2.
    pub analogue_rapier: Option<f64>,
}

/// The budget of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Budget {
    /// Peak ground acceleration, m/s^2.
    pub zmax: f64,
    /// Restitution of the landings.
    pub restitution: f64,
    /// One row per landing.
    pub rows: Vec<BudgetRow>,
    /// Why a route is missing (an engine that could not run the case), if one is.
    pub missing: Vec<String>,
}

fn peak_after(out: Option<&Outcome>, n: usize) -> Option<f64> {
    out?.report
        .peaks
        .iter()
        .find(|p| p.landing == n)
        .map(|p| p.theta_ddot_filtered)
}

/// The budget from the three runs of one tank under one ground motion: the paper's
/// equations, the analogue by direct integration and in Rapier (`params`: the paper's
/// parameters at the run's uplift width); a run that could not be made is `None` and its
/// column stays empty. `s_record`, when given, is the constant `S` of a record's spectrum
/// (route a).
pub fn from_runs(
    params: &Parameters,
    paper: &Outcome,
    direct: Option<&Outcome>,
    rapier: Option<&Outcome>,
    landings: usize,
    s_record: Option<f64>,
    restitution: f64,
) -> Budget {
    let zmax = paper.report.zmax;
    let s = &paper.series;
    let mut rows = Vec::new();
    for p in paper.report.peaks.iter().take(landings + 1) {
        let k = s.t.partition_point(|&x| x <= p.t);
        let reached = s.bulging_abs_accel[..k]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let s_eff = if zmax > 0.0 { reached / zmax } else { 0.0 };
        let s_anch = s_record.unwrap_or(p.s_ratio);
        rows.push(BudgetRow {
            n: p.landing,
            t: p.t,
            s_anchored: s_anch,
            eq16_anchored: report::closed_form(Some(params), &paper.mechanism, s_anch, zmax),
            s_effective: s_eff,
            eq16_effective: report::closed_form(Some(params), &paper.mechanism, s_eff, zmax),
            paper: Some(p.theta_ddot_filtered),
            analogue_direct: peak_after(direct, p.landing),
            analogue_rapier: peak_after(rapier, p.landing),
        });
    }
    Budget {
        zmax,
        restitution,
        rows,
        missing: Vec::new(),
    }
}

/// Runs whatever of the three engines `have` does not hold (by engine) and returns the
/// budget with the outcomes (paper, direct, Rapier). A direct integration or Rapier run that
/// fails (e.g. the stuck-contact direct integration when the base would slide) leaves its
/// column empty and says why in [`Budget::missing`].
pub fn budget(
    model: &Model,
    ground: &GroundMotion,
    opts: &RunOptions,
    have: Option<&Outcome>,
    landings: usize,
    s_record: Option<f64>,
) -> Result<(Budget, [Option<Outcome>; 3]), RunError> {
    let Model::Tank(t) = model else {
        return Err(RunError::PaperNeedsTank(
            model.name().to_string(),
            model.kind(),
        ));
    };
    let params =
        Parameters::from_tank(t, opts.tank.uplift_width, true).ok_or(RunError::UpliftWidth {
            width: opts.tank.uplift_width,
            tabulated: format!("{:?}", t.width_ratios()),
        })?;
    let get = |e: Engine| -> Result<Outcome, RunError> {
        match have {
            Some(o) if opts.engine == e => Ok(o.clone()),
            _ => run::run(model, ground, &RunOptions { engine: e, ..*opts }, |_| {}),
        }
    };
    let paper = get(Engine::Paper)?;
    let mut missing = Vec::new();
    let mut keep = |e: Engine, r: Result<Outcome, RunError>| match r {
        Ok(o) => Some(o),
        Err(err) => {
            missing.push(format!("{e:?}: {err}"));
            None
        }
    };
    let direct = keep(Engine::Ode, get(Engine::Ode));
    let rapier = keep(Engine::Rapier, get(Engine::Rapier));
    let mut b = from_runs(
        &params,
        &paper,
        direct.as_ref(),
        rapier.as_ref(),
        landings,
        s_record,
        opts.sim.restitution,
    );
    b.missing = missing;
    Ok((b, [Some(paper), direct, rapier]))
}

impl Budget {
    /// The budget as a text table, with the step ratios between the routes.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "error budget, peak filtered angular acceleration after landing n (rad/s^2), zmax {} m/s^2, e = {}:",
            self.zmax, self.restitution
        );
        let _ = writeln!(
            s,
            "   n       t s  S anch   (a) Eq.16  S eff   (b) Eq.16  (c) Eq.6-7  (d) direct  (e) Rapier   b/a   c/b   d/c   e/d"
        );
        let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.4}"));
        let r = |x: Option<f64>, y: Option<f64>| match (x, y) {
            (Some(x), Some(y)) if y != 0.0 => format!("{:.2}", x / y),
            _ => "-".to_string(),
        };
        for row in &self.rows {
            let _ = writeln!(
                s,
                "{:>4} {:>9.4} {:>7.3} {:>11} {:>6.3} {:>11} {:>11} {:>11} {:>11} {:>5} {:>5} {:>5} {:>5}",
                row.n,
                row.t,
                row.s_anchored,
                f(row.eq16_anchored),
                row.s_effective,
                f(row.eq16_effective),
                f(row.paper),
                f(row.analogue_direct),
                f(row.analogue_rapier),
                r(row.eq16_effective, row.eq16_anchored),
                r(row.paper, row.eq16_effective),
                r(row.analogue_direct, row.paper),
                r(row.analogue_rapier, row.analogue_direct),
            );
        }
        let _ = writeln!(
            s,
            "  (a) Eq. 16 with the anchored S(t); (b) with the S the bulging mass of Eq. 6-7 reached; (c) Eq. 6-7 integrated;"
        );
        let _ = writeln!(
            s,
            "  (d) the rigid analogue, direct integration; (e) the same in Rapier. b/a: magnification factor, c/b: Section 4's"
        );
        let _ = write!(
            s,
            "  simplification, d/c: the analogue's mass matrix and landings, e/d: the contact model."
        );
        for m in &self.missing {
            let _ = write!(s, "\n  missing: {m}");
        }
        s
    }
}
