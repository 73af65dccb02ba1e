//! `tankrock sweep` and `tankrock sweep-merge`.

use std::io::{IsTerminal, Write as _};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::{bail, Context, Result};

use tankrock::model;
use tankrock::sweep::{self, Axis, MotionTemplate, Param};

use super::args::parse_range_or_list;
use super::args::{read_record, run_options, tmp_path, CsvUnit, EngineArgs};

/// Arguments of `tankrock sweep`.
#[derive(Debug, clap::Args)]
#[command(
    long_about = "Runs the Cartesian product of the --grid axes in parallel, one CSV row \
per case (onset, landings, peaks, estimate ratios). The output does not depend on --jobs; \
--shard K/N runs every N-th case starting at case K-1, so that the N shards of a cluster job \
array split the sweep without overlap, and `tankrock sweep-merge` joins them."
)]
pub struct Args {
    /// Model file, e.g. models/lng-51m.toml.
    pub model: PathBuf,
    /// An axis: name=values with values start:end[:step] or a,b,c. Names: amplitude
    /// (m/s^2), period (s), restitution, uplift_width, friction, scale. Repeatable; the last
    /// axis varies fastest.
    #[arg(long, value_name = "NAME=VALUES", required = true)]
    pub grid: Vec<String>,
    /// Ground motion: a sine (with --period/--duration) instead of the FE protocol.
    #[arg(long)]
    pub harmonic: bool,
    /// Period of the sine when not swept, s.
    #[arg(long, value_name = "S", default_value_t = 0.4)]
    pub period: f64,
    /// Duration of the sine, s.
    #[arg(long, value_name = "S", default_value_t = 4.0)]
    pub duration: f64,
    /// A record instead (its scale can be swept with scale=...).
    #[arg(long, value_name = "FILE")]
    pub record: Option<PathBuf>,
    #[command(flatten)]
    pub engine: EngineArgs,
    /// Worker threads.
    #[arg(long, value_name = "N", default_value_t = 2)]
    pub jobs: usize,
    /// Run only shard K of N (1-based), e.g. 2/8.
    #[arg(long, value_name = "K/N", default_value = "1/1")]
    pub shard: String,
    /// Write the CSV here (default: standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

/// Arguments of `tankrock sweep-merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Shard CSV files of one sweep.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Output file (default: standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

fn parse_shard(s: &str) -> Result<(usize, usize)> {
    let (k, n) = s.split_once('/').context("--shard must be K/N, e.g. 2/8")?;
    let k: usize = k.trim().parse().context("--shard: K must be an integer")?;
    let n: usize = n.trim().parse().context("--shard: N must be an integer")?;
    if n == 0 || k == 0 || k > n {
        bail!("--shard: need 1 <= K <= N, got {k}/{n}");
    }
    Ok((k, n))
}

fn write_out(path: &Option<PathBuf>, text: &str) -> Result<()> {
    match path {
        None => {
            print!("{text}");
            Ok(())
        }
        Some(p) => {
            let tmp = tmp_path(p);
            std::fs::write(&tmp, text).with_context(|| format!("writing {}", tmp.display()))?;
            std::fs::rename(&tmp, p).with_context(|| format!("writing {}", p.display()))?;
            Ok(())
        }
    }
}

/// Runs `sweep`.
pub fn run(args: Args) -> Result<u8> {
    let model = model::load(&args.model)?;
    let mut axes = Vec::new();
    for g in &args.grid {
        let (name, values) = g
            .split_once('=')
            .with_context(|| format!("--grid {g}: expected name=values"))?;
        let param = Param::parse(name.trim())?;
        if axes.iter().any(|a: &Axis| a.param == param) {
            bail!("--grid {name} is given twice");
        }
        let values = parse_range_or_list(&format!("--grid {name}"), values)?;
        axes.push(Axis { param, values });
    }
    let count = sweep::case_count(&axes);
    if count > 100_000 {
        bail!("the grid has {count} cases; more than 100000 is surely a mistake");
    }
    let shard = parse_shard(&args.shard)?;
    if args.jobs == 0 || args.jobs > 256 {
        bail!("--jobs must be 1..=256, got {}", args.jobs);
    }
    let template = match &args.record {
        Some(p) => MotionTemplate::Record(read_record(p, CsvUnit::Mps2, 1.0)?),
        None if args.harmonic => MotionTemplate::Harmonic {
            amplitude: 1.0,
            period: args.period,
            start: 0.0,
            duration: args.duration,
        },
        None => MotionTemplate::Fe,
    };
    let probe_ground = tankrock::excitation::GroundMotion::fe_protocol(1.0);
    let base = run_options(&args.engine, &probe_ground)?;
    let mine = (0..count).filter(|i| i % shard.1 == shard.0 - 1).count();
    let bar = (std::io::stderr().is_terminal() && mine > 1)
        .then(|| indicatif::ProgressBar::new(mine as u64));
    let done = AtomicU64::new(0);
    let progress = || {
        let d = done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Some(b) = &bar {
            b.set_position(d);
        }
    };
    let rows = sweep::run_sweep(&model, &template, &base, &axes, shard, args.jobs, &progress)?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let mut text = sweep::header(&axes);
    text.push('\n');
    for r in rows {
        text.push_str(&r);
        text.push('\n');
    }
    write_out(&args.csv, &text)?;
    Ok(0)
}

/// Runs `sweep-merge`.
pub fn merge(args: MergeArgs) -> Result<u8> {
    let mut files = Vec::new();
    for p in &args.files {
        let text =
            std::fs::read_to_string(p).with_context(|| format!("{}: cannot read", p.display()))?;
        files.push((p.display().to_string(), text));
    }
    let merged = sweep::merge(&files).map_err(|e| anyhow::anyhow!(e))?;
    let mut out = std::io::stdout();
    match &args.csv {
        None => out.write_all(merged.as_bytes())?,
        Some(_) => write_out(&args.csv, &merged)?,
    }
    Ok(0)
}
