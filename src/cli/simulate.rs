//! `tankrock simulate`: one run of a model under a ground motion, with Rapier or the direct
//! integrator; summary, CSV and JSON.

use std::fmt::Write as _;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use serde_json::json;

use tankrock::excitation::{AccelUnit, GroundMotion};
use tankrock::mechanism::OscillatorMode;
use tankrock::model::{self, Model};
use tankrock::ode::LandingRule;
use tankrock::report::Impulses;
use tankrock::run::{self, Engine, Outcome, RunOptions};
use tankrock::sim::{ContactGeometry, Frame, ImpactMode};

/// Arguments shared by every command that runs a simulation.
#[derive(Debug, Clone, clap::Args)]
pub struct MotionArgs {
    /// The paper's FE protocol: gravity ramped in over 1 s, then a 0.4 s sine for 4 s
    /// (amplitude 1.0 m/s^2 unless --amplitude is given). The default when no other motion
    /// is given.
    #[arg(long, value_enum)]
    pub protocol: Option<Protocol>,
    /// Harmonic ground acceleration amplitude A, m/s^2 (with --protocol fe: the FE sine's
    /// amplitude; Table 1 of the paper uses 10.0).
    #[arg(long, value_name = "M/S^2")]
    pub amplitude: Option<f64>,
    /// Period of the harmonic ground acceleration, s (default: the model's T_b or T_1).
    #[arg(long, value_name = "S")]
    pub period: Option<f64>,
    /// Start time of the harmonic ground acceleration, s.
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    pub start: f64,
    /// Duration of the harmonic ground acceleration, s.
    #[arg(long, value_name = "S", default_value_t = 4.0)]
    pub duration: f64,
    /// A recorded accelerogram: PEER .AT2 (in g) or two-column CSV (time s, acceleration).
    #[arg(long, value_name = "FILE")]
    pub record: Option<PathBuf>,
    /// Scale factor applied to the record's accelerations.
    #[arg(long, value_name = "K", default_value_t = 1.0)]
    pub scale: f64,
    /// Unit of a CSV record's acceleration column.
    #[arg(long, value_enum, default_value_t = CsvUnit::Mps2)]
    pub record_unit: CsvUnit,
}

/// Ground-motion protocols.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Protocol {
    /// The paper's explicit FE run (Section 5).
    Fe,
}

/// Unit of a CSV record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum CsvUnit {
    /// m/s^2.
    Mps2,
    /// g (9.80665 m/s^2).
    G,
}

impl From<CsvUnit> for AccelUnit {
    fn from(u: CsvUnit) -> Self {
        match u {
            CsvUnit::Mps2 => AccelUnit::MetresPerSecondSquared,
            CsvUnit::G => AccelUnit::G,
        }
    }
}

/// Arguments of the engine and the analogue.
#[derive(Debug, Clone, clap::Args)]
pub struct EngineArgs {
    /// Engine: the Rapier scene or the direct integration (independent of Rapier).
    #[arg(long, value_enum, default_value_t = EngineArg::Rapier)]
    pub engine: EngineArg,
    /// Ratio of uplift width to diameter selecting the tank's effective masses (tabulated
    /// in the model).
    #[arg(long, value_name = "RATIO", default_value_t = 0.04)]
    pub uplift_width: f64,
    /// Tank analogue: the bulging mass moves horizontally without weight (the paper's
    /// ledger), or rides on the tank with weight and inertia (the literal 2DOF mapping).
    #[arg(long, value_enum, default_value_t = AnalogueArg::Horizontal)]
    pub analogue: AnalogueArg,
    /// Carry the liquid that does not rock as a vertical load at the pivot (tank models).
    /// Without it the pivot goes into tension and the tank slides (see README).
    #[arg(long, value_enum, default_value_t = OnOff::On)]
    pub pivot_load: OnOff,
    /// Coefficient of restitution of the landings, in [0, 1]: Newton's impact law at the rim
    /// points takes it (both engines); with --impact solver it is set on Rapier's colliders.
    /// Default 0.
    #[arg(long, value_name = "E")]
    pub restitution: Option<f64>,
    /// Who resolves a landing in Rapier: the impact law at the instant of contact (law), or
    /// Rapier's own solver with its collider restitution (solver, the first build).
    #[arg(long, value_enum, default_value_t = ImpactArg::Law)]
    pub impact: ImpactArg,
    /// Landing rule of the direct integration: Newton's impact law at the rim points
    /// (newton), angular momentum about the new edge (housner), or theta'+ = -e theta'- about
    /// the old edge (rebound).
    #[arg(long, value_enum, default_value_t = LandingArg::Newton)]
    pub landing: LandingArg,
    /// Rapier time step, s (also the output interval of the direct integrator). Default 5e-5,
    /// chosen by `tankrock validate sweep`.
    #[arg(long, value_name = "S")]
    pub dt: Option<f64>,
    /// Rapier solver substeps. Default 1 (the explicit spring needs it).
    #[arg(long, value_name = "N")]
    pub substeps: Option<usize>,
    /// Projected Gauss-Seidel iterations per substep. Default 1.
    #[arg(long, value_name = "N")]
    pub pgs_iterations: Option<usize>,
    /// Natural frequency of the soft contact, Hz. Default 1000.
    #[arg(long, value_name = "HZ")]
    pub contact_hz: Option<f64>,
    /// Anchor the body (no rocking, no sliding): the oscillator alone.
    #[arg(long)]
    pub anchored: bool,
    /// Damping ratio of the soft contact. Default 10.
    #[arg(long, value_name = "ZETA")]
    pub contact_damping: Option<f64>,
    /// Contact geometry of the base: cuboid, cylinder or hull:N (an N-gon prism). Default
    /// cuboid.
    #[arg(long, value_name = "GEOMETRY")]
    pub geometry: Option<String>,
    /// Coulomb friction coefficient of the contact. Default 10, which mirrors the paper's FE
    /// model (its bottom plate was constrained not to slide); 0.5-1 is a physical value.
    #[arg(long, value_name = "MU")]
    pub friction: Option<f64>,
    /// Frame: ground (fixed foundation, pseudo-forces; the default) or inertial (moving
    /// foundation; every part then feels the ground through the contact).
    #[arg(long, value_enum)]
    pub frame: Option<FrameArg>,
    /// Low-pass cut-off of the angular acceleration, Hz (the paper: 3 Hz).
    #[arg(long, value_name = "HZ", default_value_t = 3.0)]
    pub filter_hz: f64,
    /// Order of the zero-phase Butterworth low-pass.
    #[arg(long, value_name = "N", default_value_t = 4)]
    pub filter_order: usize,
    /// Filter the angular acceleration with the landing impulses (as the paper's FE result)
    /// or without them.
    #[arg(long, value_enum, default_value_t = ImpulsesArg::Include)]
    pub impulses: ImpulsesArg,
    /// End time of the run, s (default: when the ground motion ends).
    #[arg(long, value_name = "S")]
    pub end: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum EngineArg {
    /// rapier3d (f64).
    Rapier,
    /// Direct integration (Dormand-Prince with event detection).
    Ode,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ImpactArg {
    /// Newton's impact law applied at the instant of contact.
    Law,
    /// Rapier's solver and collider restitution.
    Solver,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LandingArg {
    /// Newton's impact law at the rim points.
    Newton,
    /// Angular momentum about the new edge (Housner).
    Housner,
    /// theta'+ = -e theta'- about the old edge.
    Rebound,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AnalogueArg {
    /// Bulging mass moves horizontally, no weight, no rigid inertia.
    Horizontal,
    /// Bulging mass rides on the tank with weight and inertia.
    Riding,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum OnOff {
    /// On.
    On,
    /// Off.
    Off,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FrameArg {
    /// Fixed foundation, pseudo-forces.
    Ground,
    /// Kinematic foundation moving with the ground.
    Inertial,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ImpulsesArg {
    /// With the landing impulses.
    Include,
    /// Without them.
    Exclude,
}

/// Arguments of `tankrock simulate`.
#[derive(Debug, clap::Args)]
#[command(
    long_about = "Simulates a model under a ground motion and reports uplift onset, \
landings, hops and the peak filtered angular acceleration between landings next to the \
paper's closed-form estimate (Eq. 16, with S from the magnification growth of the anchored \
bulging oscillator) and the same closed form with the simulated analogue's own parameters. \
SI units throughout."
)]
pub struct Args {
    /// Model file (tank, block or twodof), e.g. models/lng-51m.toml.
    pub model: PathBuf,
    #[command(flatten)]
    pub motion: MotionArgs,
    #[command(flatten)]
    pub engine: EngineArgs,
    /// Write every probe per step to this CSV file (header row names each column's unit).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Print one JSON object on stdout instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// Initial rotation, rad (positive: tilted onto the left edge; negative: onto the right
    /// edge), released at rest: Housner's free-rocking problem with --amplitude 0.
    #[arg(long, value_name = "RAD", allow_negative_numbers = true)]
    pub theta0: Option<f64>,
    /// Write a Rerun recording (.rrd) of the run.
    #[arg(long, value_name = "FILE")]
    pub rrd: Option<PathBuf>,
    /// Rotation exaggeration of the recording's 3D view (default: so that the largest tilt
    /// shows as about 0.1 rad).
    #[arg(long, value_name = "K")]
    pub exaggeration: Option<f64>,
    /// Sample rate of the series in the recording, Hz.
    #[arg(long, value_name = "HZ", default_value_t = 500.0)]
    pub rrd_hz: f64,
    /// Also run the direct integration and put it in the recording beside the Rapier run
    /// (under compare/ode/...).
    #[arg(long)]
    pub compare_ode: bool,
    /// Draw edge uplift and the filtered angular acceleration with the estimates to this PNG.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
}

/// The exaggeration that shows the largest tilt as about 0.1 rad (1, 2 or 5 times a power of
/// ten).
pub fn auto_exaggeration(max_theta: f64) -> f64 {
    if max_theta.is_nan() || max_theta <= 0.0 {
        return 1.0;
    }
    let raw = (0.1 / max_theta).max(1.0);
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let nice = if m < 2.0 {
        1.0
    } else if m < 5.0 {
        2.0
    } else {
        5.0
    };
    nice * p
}

/// The period the harmonic motion defaults to.
fn default_period(model: &Model) -> Option<f64> {
    match model {
        Model::Tank(t) => Some(t.bulging.period),
        Model::TwoDof(m) => Some(m.t_1),
        Model::Block(_) => None,
    }
}

/// Builds the ground motion from the arguments.
pub fn ground_motion(m: &MotionArgs, model: &Model) -> Result<GroundMotion> {
    let finite = |name: &str, v: f64| -> Result<()> {
        if !v.is_finite() {
            bail!("{name} must be a finite number, got {v}");
        }
        Ok(())
    };
    finite("--scale", m.scale)?;
    if let Some(path) = &m.record {
        if m.protocol.is_some() || m.amplitude.is_some() || m.period.is_some() {
            bail!("--record cannot be combined with --protocol, --amplitude or --period");
        }
        let rec = super::spectrum::read_record(path, m.record_unit, m.scale)?;
        return Ok(GroundMotion::Record(rec));
    }
    if let Some(a) = m.amplitude {
        finite("--amplitude", a)?;
    }
    if m.protocol == Some(Protocol::Fe) || (m.amplitude.is_none() && m.period.is_none()) {
        if m.period.is_some() {
            bail!("--protocol fe fixes the period at 0.4 s; drop --period");
        }
        return Ok(GroundMotion::fe_protocol(m.amplitude.unwrap_or(1.0)));
    }
    let amplitude = m
        .amplitude
        .context("--period needs --amplitude (the harmonic ground acceleration, m/s^2)")?;
    let period = match m.period.or(default_period(model)) {
        Some(p) => p,
        None => bail!("--period is required for a block model (no natural period to default to)"),
    };
    if !(period.is_finite() && period > 0.0) {
        bail!("--period must be positive, got {period}");
    }
    if !(m.duration.is_finite() && m.duration > 0.0) {
        bail!("--duration must be positive, got {}", m.duration);
    }
    if !(m.start.is_finite() && m.start >= 0.0) {
        bail!("--start must be >= 0, got {}", m.start);
    }
    Ok(GroundMotion::harmonic(
        amplitude, period, m.start, m.duration,
    ))
}

/// Builds the run options from the arguments.
pub fn run_options(e: &EngineArgs, ground: &GroundMotion) -> Result<RunOptions> {
    let mut o = RunOptions {
        engine: match e.engine {
            EngineArg::Rapier => Engine::Rapier,
            EngineArg::Ode => Engine::Ode,
        },
        ..RunOptions::default()
    };
    o.tank.uplift_width = e.uplift_width;
    o.tank.mode = match e.analogue {
        AnalogueArg::Horizontal => OscillatorMode::Horizontal,
        AnalogueArg::Riding => OscillatorMode::Riding,
    };
    o.tank.pivot_load = e.pivot_load == OnOff::On;
    if let Some(r) = e.restitution {
        if !(r.is_finite() && (0.0..=1.0).contains(&r)) {
            bail!("--restitution must be in [0, 1], got {r}");
        }
        o.sim.restitution = r;
    }
    o.sim.impact = match e.impact {
        ImpactArg::Law => ImpactMode::Law,
        ImpactArg::Solver => ImpactMode::Solver,
    };
    o.landing = match e.landing {
        LandingArg::Newton => LandingRule::Newton,
        LandingArg::Housner => LandingRule::Housner,
        LandingArg::Rebound => LandingRule::Rebound,
    };
    if let Some(dt) = e.dt {
        o.sim.dt = dt;
    }
    if let Some(n) = e.substeps {
        o.sim.substeps = n;
    }
    if let Some(n) = e.pgs_iterations {
        o.sim.pgs_iterations = n;
    }
    o.sim.anchored = e.anchored;
    if let Some(hz) = e.contact_hz {
        o.sim.contact_hz = hz;
    }
    if let Some(z) = e.contact_damping {
        o.sim.contact_damping = z;
    }
    if let Some(mu) = e.friction {
        o.sim.friction = mu;
    }
    if let Some(f) = e.frame {
        o.sim.frame = match f {
            FrameArg::Ground => Frame::Ground,
            FrameArg::Inertial => Frame::Inertial,
        };
    }
    if let Some(g) = &e.geometry {
        o.sim.geometry = parse_geometry(g)?;
    }
    if !(o.sim.dt.is_finite() && o.sim.dt > 0.0 && o.sim.dt <= 0.01) {
        bail!("--dt must be in (0, 0.01] s, got {}", o.sim.dt);
    }
    o.filter.cutoff_hz = e.filter_hz;
    o.filter.order = e.filter_order;
    o.filter.impulses = match e.impulses {
        ImpulsesArg::Include => Impulses::Include,
        ImpulsesArg::Exclude => Impulses::Exclude,
    };
    o.end = e.end.unwrap_or_else(|| ground.end_time());
    if !(o.end.is_finite() && o.end > 0.0) {
        bail!("--end must be positive, got {}", o.end);
    }
    if o.end / o.sim.dt > 2.0e8 {
        bail!("--end / --dt asks for more than 2e8 steps; shorten the run or raise --dt");
    }
    Ok(o)
}

fn parse_geometry(s: &str) -> Result<ContactGeometry> {
    match s {
        "cuboid" => Ok(ContactGeometry::Cuboid),
        "cylinder" => Ok(ContactGeometry::Cylinder),
        _ => {
            if let Some(n) = s.strip_prefix("hull:") {
                let n: u32 = n
                    .parse()
                    .with_context(|| format!("--geometry {s}: N in hull:N must be an integer"))?;
                Ok(ContactGeometry::Hull(n))
            } else {
                bail!("--geometry must be cuboid, cylinder or hull:N, got '{s}'")
            }
        }
    }
}

/// Runs the simulation with a progress bar on a terminal.
pub fn run_with_progress(
    model: &Model,
    ground: &GroundMotion,
    opts: &RunOptions,
) -> Result<Outcome> {
    let steps = opts.end / opts.sim.dt;
    // Rapier here runs at some 10^5 steps/s: show a bar for runs expected to take > 1 s.
    let show = std::io::stderr().is_terminal() && steps > 1.0e5;
    let bar = show.then(|| {
        let b = indicatif::ProgressBar::new((opts.end * 1000.0) as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} ms simulated ({eta})")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let out = run::run(model, ground, opts, |t| {
        if let Some(b) = &bar {
            b.set_position((t * 1000.0) as u64);
        }
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    Ok(out?)
}

/// Runs the command; returns the exit code.
pub fn run(args: Args) -> Result<u8> {
    let model = model::load(&args.model)?;
    let ground = ground_motion(&args.motion, &model)?;
    let mut opts = run_options(&args.engine, &ground)?;
    if let Some(th) = args.theta0 {
        if !(th.is_finite() && th.abs() < 1.5) {
            anyhow::bail!("--theta0 must be a rotation in (-1.5, 1.5) rad, got {th}");
        }
        opts.init.theta = th;
    }
    let out = run_with_progress(&model, &ground, &opts)
        .with_context(|| format!("simulating {}", args.model.display()))?;
    if let Some(path) = &args.csv {
        write_csv(path, &out).with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(png) = &args.png {
        tankrock::figure::run_figure(
            png,
            &format!("{}; {}", model.name(), ground.describe()),
            &out,
        )?;
    }
    if let Some(rrd) = &args.rrd {
        if !(args.rrd_hz.is_finite() && args.rrd_hz > 0.0) {
            anyhow::bail!("--rrd-hz must be positive, got {}", args.rrd_hz);
        }
        let ode_out = if args.compare_ode {
            let mut o = opts;
            o.engine = Engine::Ode;
            Some(
                run::run(&model, &ground, &o, |_| {})
                    .context("the direct integration for --compare-ode")?,
            )
        } else {
            None
        };
        let max_theta = out.series.theta.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let k = args
            .exaggeration
            .unwrap_or_else(|| auto_exaggeration(max_theta));
        if !(k.is_finite() && k > 0.0) {
            anyhow::bail!("--exaggeration must be positive, got {k}");
        }
        let mut compare = Vec::new();
        if let Some(o) = &ode_out {
            compare.push(("ode".to_string(), o));
        }
        tankrock::recording::write(
            rrd,
            &tankrock::recording::RecordingInput {
                name: format!("{} - {}", out.mechanism.name, ground.describe()),
                model_text: std::fs::read_to_string(&args.model).unwrap_or_default(),
                command: std::env::args().collect::<Vec<_>>().join(" "),
                settings: serde_json::to_string_pretty(&settings_json(&opts, &ground))
                    .unwrap_or_default(),
                outcome: &out,
                restitution: opts.sim.restitution,
                compare,
                exaggeration: k,
                rate_hz: args.rrd_hz,
            },
        )?;
    }
    if args.json {
        println!("{}", json_summary(&model, &ground, &opts, &out));
    } else {
        print!(
            "{}",
            human_summary(&args.model, &model, &ground, &opts, &out)
        );
    }
    Ok(0)
}

/// The settings object of the JSON output.
pub fn settings_json(opts: &RunOptions, ground: &GroundMotion) -> serde_json::Value {
    json!({
        "engine": opts.engine,
        "sim": opts.sim,
        "landing_rule": opts.landing,
        "uplift_width": opts.tank.uplift_width,
        "analogue": opts.tank.mode,
        "pivot_load": opts.tank.pivot_load,
        "filter": opts.filter,
        "end": opts.end,
        "ground": ground.describe(),
    })
}

fn json_summary(
    model: &Model,
    ground: &GroundMotion,
    opts: &RunOptions,
    out: &Outcome,
) -> serde_json::Value {
    let r = &out.report;
    let ev = &out.events;
    json!({
        "model": model.name(),
        "rocked": out.rocked(),
        "message": if out.rocked() { serde_json::Value::Null } else { json!(no_uplift_message(opts, out)) },
        "onset": ev.onset.map(|o| json!({"t": o.t, "edge": o.edge, "pivot": o.pivot})),
        "uplifts": ev.uplifts,
        "landings": ev.landings.iter().map(|l| json!({
            "t": l.t, "edge": l.edge, "omega_before": l.omega_before, "omega_after": l.omega_after,
            "omega_settled": l.omega_settled, "bounces": l.bounces, "restitution": l.restitution(),
        })).collect::<Vec<_>>(),
        "peaks": r.peaks.iter().map(|p| json!({
            "landing": p.landing, "t": p.t, "theta_ddot_filtered": p.theta_ddot_filtered,
            "s_ratio": p.s_ratio, "estimate": p.estimate, "estimate_model": p.estimate_model,
        })).collect::<Vec<_>>(),
        "hops": ev.hops,
        "overturned": ev.overturned,
        "max_uplift_left": r.max_uplift_left,
        "max_uplift_right": r.max_uplift_right,
        "max_theta_ddot_filtered": r.max_theta_ddot_filtered,
        "effective_s": r.effective_s,
        "anchored_s": r.final_s,
        "max_slip": out.max_slip,
        "mechanism": out.mechanism,
        "settings": settings_json(opts, ground),
    })
}

fn no_uplift_message(opts: &RunOptions, out: &Outcome) -> String {
    let _ = opts;
    format!(
        "no uplift: neither edge's contact force reached zero (largest lifts: left {:.4} mm, right {:.4} mm)",
        out.report.max_uplift_left * 1e3,
        out.report.max_uplift_right * 1e3
    )
}

fn human_summary(
    path: &Path,
    model: &Model,
    ground: &GroundMotion,
    opts: &RunOptions,
    out: &Outcome,
) -> String {
    let mut s = String::new();
    let w = &mut s;
    let m = &out.mechanism;
    let _ = writeln!(w, "{} ({})", m.name, path.display());
    match opts.engine {
        Engine::Rapier => {
            let si = &opts.sim;
            let _ = writeln!(
                w,
                "engine: rapier3d-f64, dt {} s, {} substep(s), contact {} Hz zeta {}, {:?} base, friction {}, restitution {}, landings by {}, {:?} frame",
                si.dt, si.substeps, si.contact_hz, si.contact_damping, si.geometry, si.friction, si.restitution,
                match si.impact {
                    ImpactMode::Law => "the impact law",
                    ImpactMode::Solver => "Rapier's solver",
                },
                si.frame
            );
        }
        Engine::Ode => {
            let rule = match opts.landing {
                LandingRule::Newton => format!(
                    "Newton's impact law (e = {}, mu = {})",
                    opts.sim.restitution, opts.sim.friction
                ),
                LandingRule::Housner => "Housner (angular momentum about the new edge)".to_string(),
                LandingRule::Rebound => {
                    format!(
                        "rebound theta'+ = -e theta'- (e = {})",
                        opts.sim.restitution
                    )
                }
            };
            let _ = writeln!(w, "engine: direct integration (Dormand-Prince 5(4), events), landing rule {rule}, output every {} s", opts.sim.dt);
        }
    }
    let _ = writeln!(w, "ground: {}", ground.describe());
    let _ = writeln!(
        w,
        "body: M = {:.6e} kg, CG {:.3} m, J_O = {:.6e} kg m^2 about an edge, excited M_e = {:.6e} kg at {:.3} m; Housner ratio {:.4}{}",
        m.body_mass,
        m.body_cg_height,
        m.inertia_about_edge(),
        m.excited_mass,
        m.excited_cg_height,
        m.housner_ratio(),
        if m.housner_ratio() <= 0.0 { " (plastic landings are dead stops)" } else { "" }
    );
    if let Some(o) = &m.oscillator {
        let _ = writeln!(
            w,
            "oscillator: {:?}, m = {:.6e} kg at {:.3} m, T = {} s, h = {}",
            o.mode, o.mass, o.height, o.period, o.damping_ratio
        );
    }
    if let Model::Tank(_) = model {
        if m.pivot_load > 0.0 {
            let _ = writeln!(
                w,
                "pivot load: {:.4e} N (the liquid that does not rock, at the pivot)",
                m.pivot_load
            );
        } else {
            let _ = writeln!(w, "pivot load: off");
        }
    }
    let ev = &out.events;
    let r = &out.report;
    match ev.onset {
        None => {
            let _ = writeln!(w, "\n{}", no_uplift_message(opts, out));
        }
        Some(o) => {
            let _ = writeln!(
                w,
                "\nonset: t = {:.4} s, the {} edge lifts (pivot {})",
                o.t,
                o.edge.name(),
                o.pivot.name()
            );
        }
    }
    let _ = writeln!(
        w,
        "max uplift: left {:.3} mm, right {:.3} mm",
        r.max_uplift_left * 1e3,
        r.max_uplift_right * 1e3
    );
    if !ev.landings.is_empty() {
        let _ = writeln!(w, "\nlandings ({}):", ev.landings.len());
        let _ = writeln!(
            w,
            "{:>4} {:>9} {:>6} {:>14} {:>14} {:>9}",
            "n", "t s", "edge", "omega- rad/s", "omega+ rad/s", "e_eff"
        );
        for (i, l) in ev.landings.iter().enumerate().take(40) {
            let _ = writeln!(
                w,
                "{:>4} {:>9.4} {:>6} {:>14.6e} {:>14.6e} {:>9.4}",
                i + 1,
                l.t,
                l.edge.name(),
                l.omega_before,
                l.omega_after,
                l.restitution()
            );
        }
        if ev.landings.len() > 40 {
            let _ = writeln!(w, "  ... {} more (see --json)", ev.landings.len() - 40);
        }
    }
    if ev.hops.is_empty() {
        let _ = writeln!(w, "hops: none");
    } else {
        let _ = writeln!(
            w,
            "hops ({}): first at {:.4} s for {:.4} s, {:.3} mm",
            ev.hops.len(),
            ev.hops[0].t,
            ev.hops[0].duration,
            ev.hops[0].height * 1e3
        );
    }
    if let Some(o) = ev.overturned {
        let _ = writeln!(
            w,
            "OVERTURNED at t = {:.4} s over the {} edge: the centre of gravity passed over the pivot; the run stopped there",
            o.t,
            o.edge.name()
        );
    }
    if let Some(sl) = out.max_slip {
        let _ = writeln!(w, "largest slip of the base: {:.3} mm", sl * 1e3);
    }
    if !r.peaks.is_empty() {
        let _ = writeln!(
            w,
            "\npeak filtered angular acceleration between landings ({} Hz, order {}, impulses {}):",
            r.filter.cutoff_hz,
            r.filter.order,
            match r.filter.impulses {
                Impulses::Include => "included",
                Impulses::Exclude => "excluded",
            }
        );
        let _ = writeln!(
            w,
            "{:>8} {:>9} {:>12} {:>8} {:>14} {:>14}",
            "after n", "t s", "rad/s^2", "S(t)", "Eq.16 rad/s^2", "model rad/s^2"
        );
        for p in r.peaks.iter().take(40) {
            let f = |v: Option<f64>| v.map_or("no rocking".to_string(), |x| format!("{x:.4}"));
            let _ = writeln!(
                w,
                "{:>8} {:>9.4} {:>12.4} {:>8.3} {:>14} {:>14}",
                p.landing,
                p.t,
                p.theta_ddot_filtered,
                p.s_ratio,
                f(p.estimate),
                f(p.estimate_model)
            );
        }
    }
    let _ = writeln!(
        w,
        "\nmax filtered angular acceleration {:.4} rad/s^2; bulging: effective S = {:.3} (peak |x1'' + z''| / zmax) vs anchored S = {:.3}",
        r.max_theta_ddot_filtered, r.effective_s, r.final_s
    );
    s
}

/// Writes every probe per step; the file appears under its name only when complete.
pub fn write_csv(path: &Path, out: &Outcome) -> Result<()> {
    let s = &out.series;
    let r = &out.report;
    let tmp = tmp_path(path);
    {
        let f = std::fs::File::create(&tmp)?;
        let mut w = std::io::BufWriter::new(f);
        writeln!(
            w,
            "t_s,ground_accel_mps2,theta_rad,omega_radps,theta_ddot_radps2,theta_ddot_smooth_radps2,theta_ddot_filtered_radps2,uplift_left_m,uplift_right_m,bulging_disp_m,bulging_abs_accel_mps2,base_shear_N,reaction_N,support_code,s_ratio,estimate_radps2,estimate_model_radps2"
        )?;
        for i in 0..s.len() {
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                s.t[i],
                s.ground_accel[i],
                s.theta[i],
                s.omega[i],
                s.theta_ddot[i],
                s.theta_ddot_smooth[i],
                r.theta_ddot_filtered[i],
                s.uplift_left[i],
                s.uplift_right[i],
                s.bulging_disp[i],
                s.bulging_abs_accel[i],
                s.base_shear[i],
                s.reaction[i],
                s.support[i].code(),
                r.s_ratio[i],
                r.estimate[i],
                r.estimate_model[i]
            )?;
        }
        w.flush()?;
    }
    std::fs::rename(&tmp, path)?;
    Ok(())
}

/// A temporary sibling of `path` for atomic writes.
pub fn tmp_path(path: &Path) -> PathBuf {
    tankrock::atomic::partial_path(path)
}
