//! Rerun recordings (`.rrd`) a person can open and read at a glance.
//!
//! Everything goes through `send_columns` on a `sim_time` duration timeline. Entity paths are
//! stable across recordings:
//! - `uplift/left`, `uplift/right` (m);
//! - `angular_acceleration/raw` (translucent; the largest |value| of each bin, so landing
//!   impulses survive the down-sampling), `angular_acceleration/filtered`,
//!   `angular_acceleration/estimate` (Eq. 16 at the current `S`),
//!   `angular_acceleration/estimate_model` (the closed form with the analogue's own
//!   parameters), `angular_acceleration/estimate_deamplified` (`e^n` times the estimate after
//!   landing `n`, with the set restitution);
//! - `rotation` (rad), `angular_velocity` (rad/s);
//! - `bulging/displacement` (m), `bulging/absolute_acceleration` and `bulging/eq18` (m/s^2);
//! - `base/shear` and `base/eq19a`, `base/reaction` and `base/eq19b` (N);
//! - `ground/acceleration` (m/s^2);
//! - `events/landings`, `events/onset` (markers on the uplift view) and `events/log` (a text
//!   log entry per event);
//! - `world/...`: the foundation, the tank rotating about its current pivot (rotation
//!   exaggerated by a stated factor), the bulging mass, the two rim points coloured by contact
//!   state;
//! - `info/model`, `info/command`: the model file and the command line, as static text.
//!
//! Extra runs (e.g. the direct integration beside Rapier) are logged under `compare/<name>/...`
//! with the same sub-paths for the series.
//!
//! The file is written under a temporary name, the stream is dropped (which writes the RRD
//! footer), the file is decoded again and checked, and only then renamed to the requested
//! name: a failure never leaves a half file there.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rerun::blueprint::{
    Blueprint, Horizontal, Spatial3DView, Tabs, TextDocumentView, TextLogView, TimeSeriesView,
    Vertical,
};
use rerun::{RecordingStream, RecordingStreamBuilder, TimeColumn};

use crate::probe::{Series, Support};
use crate::report::Report;
use crate::run::Outcome;

/// An error while writing or checking a recording.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// The Rerun SDK failed.
    #[error("{path}: writing the recording failed: {message}")]
    Write {
        /// The requested file.
        path: PathBuf,
        /// Rerun's message.
        message: String,
    },
    /// The written file does not decode or has no footer.
    #[error("{path}: the written recording does not check out: {message}")]
    Check {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

/// What goes into a recording.
pub struct RecordingInput<'a> {
    /// The recording's name (shown in the viewer).
    pub name: String,
    /// The model file's text.
    pub model_text: String,
    /// The command line that made it.
    pub command: String,
    /// The run's settings (e.g. pretty JSON).
    pub settings: String,
    /// The main run.
    pub outcome: &'a Outcome,
    /// The set restitution (for `estimate_deamplified`).
    pub restitution: f64,
    /// Further runs to show beside it, with a short name each.
    pub compare: Vec<(String, &'a Outcome)>,
    /// Rotation exaggeration of the 3D view.
    pub exaggeration: f64,
    /// Sample rate of the series in the file, Hz.
    pub rate_hz: f64,
}

/// Entity paths and row counts of a recording, from decoding it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RrdSummary {
    /// Rows per entity path of the recording store (blueprint excluded).
    pub rows: BTreeMap<String, usize>,
    /// Whether the file ends with an RRD footer.
    pub has_footer: bool,
}

fn werr(path: &Path, e: impl std::fmt::Display) -> RecordingError {
    RecordingError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Writes `input` to `path` (atomically; see the module docs).
pub fn write(path: &Path, input: &RecordingInput<'_>) -> Result<RrdSummary, RecordingError> {
    let tmp = crate::atomic::partial_path(path);
    let result = (|| {
        let rec = RecordingStreamBuilder::new("tankrock")
            .recording_name(input.name.clone())
            .with_default_blueprint(blueprint(input.exaggeration))
            .enabled(true)
            .save(&tmp)
            .map_err(|e| werr(path, e))?;
        log_all(&rec, input).map_err(|e| werr(path, e))?;
        rec.flush_blocking().map_err(|e| werr(path, e))?;
        drop(rec); // writes the footer
        let summary = verify(&tmp).map_err(|message| RecordingError::Check {
            path: path.to_path_buf(),
            message,
        })?;
        if !summary.has_footer {
            return Err(RecordingError::Check {
                path: path.to_path_buf(),
                message: "no RRD footer".into(),
            });
        }
        std::fs::rename(&tmp, path).map_err(|e| werr(path, e))?;
        Ok(summary)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

fn blueprint(exaggeration: f64) -> Blueprint {
    let left = Vertical::new([
        TimeSeriesView::new("Edge uplift (m)")
            .with_origin("/uplift")
            .into(),
        TimeSeriesView::new("Angular acceleration, filtered, and estimates (rad/s^2)")
            .with_origin("/angular_acceleration")
            .with_contents([
                "/angular_acceleration/filtered",
                "/angular_acceleration/estimate",
                "/angular_acceleration/estimate_model",
                "/angular_acceleration/estimate_deamplified",
            ])
            .into(),
    ]);
    let right = Vertical::new([
        Spatial3DView::new(format!("Tank (rotation x{exaggeration})"))
            .with_origin("/world")
            .into(),
        TextLogView::new("Events").with_origin("/events/log").into(),
    ]);
    let main = Horizontal::new([left.into(), right.into()]).with_name("Rocking");
    let forces = Vertical::new([
        TimeSeriesView::new("Angular acceleration, raw with landing impulses (rad/s^2)")
            .with_origin("/angular_acceleration")
            .with_contents([
                "/angular_acceleration/raw",
                "/angular_acceleration/filtered",
            ])
            .into(),
        TimeSeriesView::new("Base shear (N)")
            .with_origin("/base")
            .with_contents(["/base/shear", "/base/eq19a"])
            .into(),
        TimeSeriesView::new("Vertical reaction (N)")
            .with_origin("/base")
            .with_contents(["/base/reaction", "/base/eq19b"])
            .into(),
        TimeSeriesView::new("Bulging (m, m/s^2)")
            .with_origin("/bulging")
            .into(),
        TimeSeriesView::new("Ground acceleration (m/s^2)")
            .with_origin("/ground")
            .into(),
    ])
    .with_name("Impulses, forces and bulging");
    let info = Horizontal::new([
        TextDocumentView::new("Model")
            .with_origin("/info/model")
            .into(),
        TextDocumentView::new("Command")
            .with_origin("/info/command")
            .into(),
        TimeSeriesView::new("Rotation and angular velocity")
            .with_contents(["/rotation", "/angular_velocity", "/compare/**"])
            .into(),
    ])
    .with_name("Model and comparison");
    Blueprint::new(Tabs::new([main.into(), forces.into(), info.into()]))
}

/// Down-samples: picks every `step`-th sample (`pick`) or the largest |value| of each bin.
fn decimate(v: &[f64], step: usize, peak: bool) -> Vec<f64> {
    if step <= 1 {
        return v.to_vec();
    }
    v.chunks(step)
        .map(|c| {
            if peak {
                c.iter()
                    .copied()
                    .fold(0.0f64, |m, x| if x.abs() > m.abs() { x } else { m })
            } else {
                c[0]
            }
        })
        .collect()
}

const BLUE: [u8; 4] = [31, 119, 180, 255];
const ORANGE: [u8; 4] = [255, 127, 14, 255];
const GREEN: [u8; 4] = [44, 160, 44, 255];
const RED: [u8; 4] = [214, 39, 40, 255];
const GREY: [u8; 4] = [127, 127, 127, 255];
const PURPLE: [u8; 4] = [148, 103, 189, 255];
const TRANSLUCENT: [u8; 4] = [127, 127, 127, 70];

fn style(
    rec: &RecordingStream,
    path: &str,
    name: &str,
    color: [u8; 4],
    width: f32,
) -> rerun::RecordingStreamResult<()> {
    rec.log_static(
        path,
        &rerun::SeriesLines::new()
            .with_names([name])
            .with_colors([color])
            .with_widths([width]),
    )
}

fn series(
    rec: &RecordingStream,
    path: &str,
    t: &[f64],
    v: Vec<f64>,
) -> rerun::RecordingStreamResult<()> {
    let n = t.len().min(v.len());
    rec.send_columns(
        path,
        [TimeColumn::new_duration_secs(
            "sim_time",
            t[..n].iter().copied(),
        )],
        rerun::Scalars::new(v.into_iter().take(n)).columns_of_unit_batches()?,
    )
}

fn log_series_set(
    rec: &RecordingStream,
    prefix: &str,
    s: &Series,
    r: &Report,
    step: usize,
) -> rerun::RecordingStreamResult<Vec<f64>> {
    let t = decimate(&s.t, step, false);
    let p = |x: &str| format!("{prefix}{x}");
    series(
        rec,
        &p("uplift/left"),
        &t,
        decimate(&s.uplift_left, step, false),
    )?;
    series(
        rec,
        &p("uplift/right"),
        &t,
        decimate(&s.uplift_right, step, false),
    )?;
    series(
        rec,
        &p("angular_acceleration/raw"),
        &t,
        decimate(&s.theta_ddot, step, true),
    )?;
    series(
        rec,
        &p("angular_acceleration/filtered"),
        &t,
        decimate(&r.theta_ddot_filtered, step, false),
    )?;
    series(rec, &p("rotation"), &t, decimate(&s.theta, step, false))?;
    series(
        rec,
        &p("angular_velocity"),
        &t,
        decimate(&s.omega, step, false),
    )?;
    series(
        rec,
        &p("bulging/displacement"),
        &t,
        decimate(&s.bulging_disp, step, false),
    )?;
    series(
        rec,
        &p("bulging/absolute_acceleration"),
        &t,
        decimate(&s.bulging_abs_accel, step, false),
    )?;
    series(
        rec,
        &p("base/shear"),
        &t,
        decimate(&s.base_shear, step, false),
    )?;
    series(
        rec,
        &p("base/reaction"),
        &t,
        decimate(&s.reaction, step, false),
    )?;
    Ok(t)
}

fn log_all(rec: &RecordingStream, input: &RecordingInput<'_>) -> rerun::RecordingStreamResult<()> {
    let out = input.outcome;
    let s = &out.series;
    let r = &out.report;
    let dt = s.dt().max(1e-9);
    let step = ((1.0 / input.rate_hz) / dt).round().max(1.0) as usize;

    rec.log_static(
        "info/model",
        &rerun::TextDocument::new(input.model_text.clone()).with_media_type(rerun::MediaType::TEXT),
    )?;
    rec.log_static(
        "info/command",
        &rerun::TextDocument::new(format!(
            "{}\n\ntankrock {}, rapier3d-f64 0.36.1, rerun 0.36.3\n\nSeries down-sampled from dt = {} s to {} Hz (raw angular acceleration: the largest |value| of each bin); 3D rotation exaggerated x{}.\n\nSettings:\n{}",
            input.command,
            env!("CARGO_PKG_VERSION"),
            dt,
            input.rate_hz,
            input.exaggeration,
            input.settings
        )),
    )?;

    // Styles: consistent names and colours across recordings.
    style(rec, "uplift/left", "left edge", BLUE, 2.0)?;
    style(rec, "uplift/right", "right edge", ORANGE, 2.0)?;
    style(
        rec,
        "angular_acceleration/raw",
        "raw (with impulses)",
        TRANSLUCENT,
        1.0,
    )?;
    style(rec, "angular_acceleration/filtered", "filtered", BLUE, 2.5)?;
    style(
        rec,
        "angular_acceleration/estimate",
        "Eq. 16 (paper parameters)",
        RED,
        2.0,
    )?;
    style(
        rec,
        "angular_acceleration/estimate_model",
        "closed form (analogue)",
        PURPLE,
        2.0,
    )?;
    style(
        rec,
        "angular_acceleration/estimate_deamplified",
        "e^n x Eq. 16",
        GREEN,
        2.0,
    )?;
    style(rec, "rotation", "rotation (rad)", BLUE, 1.5)?;
    style(
        rec,
        "angular_velocity",
        "angular velocity (rad/s)",
        ORANGE,
        1.5,
    )?;
    style(
        rec,
        "bulging/displacement",
        "bulging displacement (m)",
        BLUE,
        1.5,
    )?;
    style(
        rec,
        "bulging/absolute_acceleration",
        "bulging abs. acceleration (m/s^2)",
        ORANGE,
        1.5,
    )?;
    style(rec, "bulging/eq18", "Eq. 18", RED, 1.5)?;
    style(rec, "base/shear", "base shear", BLUE, 1.5)?;
    style(rec, "base/eq19a", "Eq. 19a", RED, 1.5)?;
    style(rec, "base/reaction", "vertical reaction", ORANGE, 1.5)?;
    style(rec, "base/eq19b", "Eq. 19b", RED, 1.5)?;
    style(rec, "ground/acceleration", "ground acceleration", GREY, 1.5)?;

    let t = log_series_set(rec, "", s, r, step)?;
    series(
        rec,
        "angular_acceleration/estimate",
        &t,
        decimate(&r.estimate, step, false),
    )?;
    series(
        rec,
        "angular_acceleration/estimate_model",
        &t,
        decimate(&r.estimate_model, step, false),
    )?;
    series(
        rec,
        "ground/acceleration",
        &t,
        decimate(&s.ground_accel, step, false),
    )?;
    // e^n times the estimate after landing n.
    let mut deamp = r.estimate.clone();
    let landing_times: Vec<f64> = out.events.landings.iter().map(|l| l.t).collect();
    for (i, v) in deamp.iter_mut().enumerate() {
        let n = landing_times.iter().filter(|&&tl| tl <= s.t[i]).count();
        *v *= input.restitution.powi(n as i32);
    }
    series(
        rec,
        "angular_acceleration/estimate_deamplified",
        &t,
        decimate(&deamp, step, false),
    )?;
    // Eq. 18 and 19 at the current S (tank models).
    if !r.eq18.is_empty() {
        series(rec, "bulging/eq18", &t, decimate(&r.eq18, step, false))?;
    }
    if !r.eq19a.is_empty() {
        series(rec, "base/eq19a", &t, decimate(&r.eq19a, step, false))?;
        series(rec, "base/eq19b", &t, decimate(&r.eq19b, step, false))?;
    }

    // Events.
    rec.log_static(
        "events/landings",
        &rerun::SeriesPoints::new()
            .with_names(["landing"])
            .with_colors([RED])
            .with_markers([rerun::components::MarkerShape::Cross])
            .with_marker_sizes([6.0]),
    )?;
    if !landing_times.is_empty() {
        rec.send_columns(
            "events/landings",
            [TimeColumn::new_duration_secs(
                "sim_time",
                landing_times.iter().copied(),
            )],
            rerun::Scalars::new(landing_times.iter().map(|_| 0.0)).columns_of_unit_batches()?,
        )?;
    }
    if let Some(o) = out.events.onset {
        rec.log_static(
            "events/onset",
            &rerun::SeriesPoints::new()
                .with_names(["onset"])
                .with_colors([GREEN])
                .with_markers([rerun::components::MarkerShape::Diamond])
                .with_marker_sizes([8.0]),
        )?;
        rec.send_columns(
            "events/onset",
            [TimeColumn::new_duration_secs("sim_time", [o.t])],
            rerun::Scalars::new([0.0]).columns_of_unit_batches()?,
        )?;
    }
    let mut log_t = Vec::new();
    let mut log_text = Vec::new();
    if out.events.onset.is_none() {
        log_t.push(0.0);
        log_text.push(format!(
            "no uplift: neither edge left the ground (largest lifts: left {:.4} mm, right {:.4} mm)",
            r.max_uplift_left * 1e3,
            r.max_uplift_right * 1e3
        ));
    }
    if let Some(o) = out.events.onset {
        log_t.push(o.t);
        log_text.push(format!(
            "t = {:.4} s: uplift onset, the {} edge lifts (pivot {})",
            o.t,
            o.edge.name(),
            o.pivot.name()
        ));
    }
    for (i, l) in out.events.landings.iter().enumerate() {
        log_t.push(l.t);
        log_text.push(format!(
            "t = {:.4} s: landing {} on the {} edge, omega {:.4e} -> {:.4e} rad/s (effective restitution {:.3})",
            l.t,
            i + 1,
            l.edge.name(),
            l.omega_before,
            l.omega_after,
            l.restitution()
        ));
    }
    for h in &out.events.hops {
        log_t.push(h.t);
        log_text.push(format!(
            "t = {:.4} s: hop for {:.4} s, {:.3} mm",
            h.t,
            h.duration,
            h.height * 1e3
        ));
    }
    if !log_t.is_empty() {
        let mut order: Vec<usize> = (0..log_t.len()).collect();
        order.sort_by(|a, b| log_t[*a].total_cmp(&log_t[*b]));
        let ts: Vec<f64> = order.iter().map(|&i| log_t[i]).collect();
        let texts: Vec<String> = order.iter().map(|&i| log_text[i].clone()).collect();
        rec.send_columns(
            "events/log",
            [TimeColumn::new_duration_secs("sim_time", ts)],
            rerun::TextLog::update_fields()
                .with_many_text(texts)
                .columns_of_unit_batches()?,
        )?;
    }

    // 3D: Z up; the excitation plane is X-Z.
    rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
    let m = &out.mechanism;
    let b = m.half_width as f32;
    let h = m.body_height as f32;
    rec.log_static(
        "world/foundation",
        &rerun::Boxes3D::from_centers_and_half_sizes(
            [[0.0, 0.0, -0.5]],
            [[2.0 * b + 5.0, b + 5.0, 0.5]],
        )
        .with_colors([[160, 160, 160, 255]]),
    )?;
    rec.log_static(
        "world/tank/shell",
        &rerun::Cylinders3D::from_lengths_and_radii([h], [b])
            .with_centers([[0.0, 0.0, h / 2.0]])
            .with_colors([[70, 130, 180, 120]]),
    )?;
    rec.log_static(
        "world/note",
        &rerun::TextDocument::new(format!(
            "The tank's rotation is exaggerated x{} (uplift of millimetres on a {:.1} m base is invisible at true scale); the bulging mass's displacement too.",
            input.exaggeration,
            2.0 * m.half_width
        )),
    )?;
    let step3 = ((0.01 / dt).round() as usize).max(1);
    let t3 = decimate(&s.t, step3, false);
    let mut trans = Vec::new();
    let mut rots = Vec::new();
    let mut rim_colors = Vec::new();
    let mut bulge_pos = Vec::new();
    let k = input.exaggeration;
    for i in (0..s.len()).step_by(step3) {
        let th = s.theta[i] * k;
        // Pivot: the lower rim point (left for theta > 0).
        let px = if s.theta[i] > 0.0 {
            -m.half_width
        } else {
            m.half_width
        };
        let (sn, cs) = th.sin_cos();
        // Origin of the tank frame after rotating by th about (px, 0) in the X-Z plane.
        let ox = px - (cs * px);
        let oz = -(sn * px);
        trans.push([ox as f32, 0.0, oz as f32]);
        // A counter-clockwise rotation in our X-Y plane is about -Y in this X-Z frame.
        rots.push(rerun::RotationAxisAngle::new(
            [0.0, -1.0, 0.0],
            rerun::Angle::from_radians(th as f32),
        ));
        let (cl, cr) = match s.support[i] {
            Support::Flat => (GREEN, GREEN),
            Support::Left => (GREEN, RED),
            Support::Right => (RED, GREEN),
            Support::Airborne => (RED, RED),
        };
        rim_colors.push((cl, cr));
        let hb = m.oscillator.map_or(0.0, |o| o.height);
        bulge_pos.push([
            (s.bulging_disp[i] * k) as f32 + ox as f32,
            0.0,
            hb as f32 + oz as f32,
        ]);
    }
    let time3 = || {
        [TimeColumn::new_duration_secs(
            "sim_time",
            t3.iter().copied(),
        )]
    };
    rec.send_columns(
        "world/tank",
        time3(),
        rerun::Transform3D::update_fields()
            .with_many_translation(trans)
            .with_many_rotation_axis_angle(rots)
            .columns_of_unit_batches()?,
    )?;
    rec.send_columns(
        "world/tank/rim_left",
        time3(),
        rerun::Points3D::update_fields()
            .with_positions(std::iter::repeat_n([-b, 0.0, 0.0], t3.len()))
            .with_colors(rim_colors.iter().map(|c| c.0))
            .with_radii(std::iter::repeat_n(0.03 * b, t3.len()))
            .columns_of_unit_batches()?,
    )?;
    rec.send_columns(
        "world/tank/rim_right",
        time3(),
        rerun::Points3D::update_fields()
            .with_positions(std::iter::repeat_n([b, 0.0, 0.0], t3.len()))
            .with_colors(rim_colors.iter().map(|c| c.1))
            .with_radii(std::iter::repeat_n(0.03 * b, t3.len()))
            .columns_of_unit_batches()?,
    )?;
    if m.oscillator.is_some() {
        rec.send_columns(
            "world/bulging_mass",
            time3(),
            rerun::Points3D::update_fields()
                .with_positions(bulge_pos)
                .with_colors(std::iter::repeat_n(ORANGE, t3.len()))
                .with_radii(std::iter::repeat_n(0.08 * b, t3.len()))
                .columns_of_unit_batches()?,
        )?;
    }

    // Comparison runs.
    for (name, o) in &input.compare {
        log_series_set(rec, &format!("compare/{name}/"), &o.series, &o.report, step)?;
    }
    Ok(())
}

/// Decodes `path` with Rerun's own decoder: rows per entity path of the recording store, and
/// whether the file has its footer.
pub fn verify(path: &Path) -> Result<RrdSummary, String> {
    use rerun::external::re_log_encoding::DecoderApp;
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut decoder = DecoderApp::decode_lazy(std::io::BufReader::new(file));
    let mut rows: BTreeMap<String, usize> = BTreeMap::new();
    for msg in decoder.by_ref() {
        let msg = msg.map_err(|e| e.to_string())?;
        if let rerun::log::LogMsg::ArrowMsg(store, arrow) = msg {
            if store.kind() != rerun::StoreKind::Recording {
                continue;
            }
            let chunk = rerun::log::Chunk::from_arrow_msg(&arrow).map_err(|e| e.to_string())?;
            *rows.entry(chunk.entity_path().to_string()).or_default() += chunk.num_rows();
        }
    }
    let has_footer = decoder
        .rrd_manifests()
        .map(|m| !m.is_empty())
        .unwrap_or(false);
    Ok(RrdSummary { rows, has_footer })
}
