//! `tankrock bench`: steps per second and real-time factor of the scenes, with the overhead of
//! our forces and probes as a ratio to a bare Rapier scene with the same bodies.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use serde_json::json;

use tankrock::excitation::GroundMotion;
use tankrock::mechanism::{InitialState, Mechanism, OscillatorMode, TankOptions};
use tankrock::model::{self, Model};
use tankrock::sim::{Scene, SimSettings};

/// Arguments of `tankrock bench`.
#[derive(Debug, clap::Args)]
#[command(
    long_about = "Measures steps per second and the real-time factor (simulated s per \
wall s) of the Rapier tank and 2DOF scenes at the default settings, and of a bare Rapier \
scene with the same bodies and no ground motion, springs or probes; the overhead of our code \
is the ratio of the two costs per step, measured in the same run. Timings depend on the \
machine and its load: compare ratios, not absolute figures."
)]
pub struct Args {
    /// Simulated seconds per case.
    #[arg(long, value_name = "S", default_value_t = 2.0)]
    pub seconds: f64,
    /// Directory holding lng-51m.toml and twodof.toml.
    #[arg(long, value_name = "DIR", default_value = "models")]
    pub models: PathBuf,
    /// Print one JSON object: {"cases": [{"name", "steps_per_s", "realtime_factor",
    /// "overhead_ratio"}]}.
    #[arg(long)]
    pub json: bool,
}

fn time_steps(scene: &mut Scene, steps: usize, bare: bool) -> Result<f64> {
    let t0 = Instant::now();
    for _ in 0..steps {
        if bare {
            scene.step_bare();
        } else {
            scene.step()?;
        }
    }
    Ok(t0.elapsed().as_secs_f64())
}

/// Runs the command; returns the exit code.
pub fn run(args: Args) -> Result<u8> {
    if !(args.seconds.is_finite() && args.seconds > 0.0 && args.seconds <= 600.0) {
        anyhow::bail!("--seconds must be in (0, 600], got {}", args.seconds);
    }
    let settings = SimSettings::default();
    let tank_path = args.models.join("lng-51m.toml");
    let twodof_path = args.models.join("twodof.toml");
    let Model::Tank(tank) = model::load(&tank_path)? else {
        anyhow::bail!("{}: expected a tank model", tank_path.display());
    };
    let Model::TwoDof(twodof) = model::load(&twodof_path)? else {
        anyhow::bail!("{}: expected a twodof model", twodof_path.display());
    };
    let tank_mech = Mechanism::tank(
        &tank,
        &TankOptions {
            uplift_width: 0.04,
            mode: OscillatorMode::Horizontal,
            pivot_load: true,
        },
    )
    .context("uplift width 0.04 not tabulated")?;
    let cases = [
        (
            "tank (FE protocol)",
            tank_mech,
            GroundMotion::fe_protocol(1.0),
        ),
        (
            "2DOF (1.5 m/s^2, 0.4 s sine)",
            Mechanism::twodof(&twodof),
            GroundMotion::harmonic(1.5, 0.4, 0.0, 1.0e3),
        ),
    ];
    let steps = (args.seconds / settings.dt).round() as usize;
    let mut rows = Vec::new();
    for (name, mech, ground) in &cases {
        let mut ours = Scene::new(mech, ground, &settings, InitialState::default())?;
        let mut bare = Scene::new(mech, ground, &settings, InitialState::default())?;
        // Warm up both (caches, first contact), then measure.
        time_steps(&mut ours, 100, false)?;
        time_steps(&mut bare, 100, true)?;
        let t_ours = time_steps(&mut ours, steps, false)?;
        let t_bare = time_steps(&mut bare, steps, true)?;
        rows.push((
            name.to_string(),
            steps as f64 / t_ours,
            args.seconds / t_ours,
            t_ours / t_bare,
        ));
        rows.push((
            format!("{name}, bare Rapier"),
            steps as f64 / t_bare,
            args.seconds / t_bare,
            1.0,
        ));
    }
    if args.json {
        let cases: Vec<_> = rows
            .iter()
            .map(|(n, sps, rt, ov)| json!({"name": n, "steps_per_s": sps, "realtime_factor": rt, "overhead_ratio": ov}))
            .collect();
        println!(
            "{}",
            json!({"dt": settings.dt, "steps": steps, "cases": cases})
        );
    } else {
        println!("{} steps of dt = {} s per case", steps, settings.dt);
        println!(
            "{:<40} {:>12} {:>10} {:>9}",
            "case", "steps/s", "realtime", "overhead"
        );
        for (n, sps, rt, ov) in &rows {
            println!("{n:<40} {sps:>12.0} {rt:>10.1} {ov:>9.3}");
        }
    }
    Ok(0)
}
