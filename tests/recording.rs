//! Rerun recordings: written, read back with Rerun's own decoder, footer present, the stable
//! entity paths there with the expected sample counts, no half file on failure.

mod common;

use tankrock::excitation::GroundMotion;
use tankrock::model::Model;
use tankrock::recording::{self, RecordingInput};
use tankrock::run::{self, RunOptions};

#[test]
fn recording_reads_back_with_footer_paths_and_counts() {
    let model = Model::Tank(common::tank());
    let ground = GroundMotion::fe_protocol(1.0);
    let opts = RunOptions {
        end: 2.5,
        ..RunOptions::default()
    };
    let out = run::run(&model, &ground, &opts, |_| {}).unwrap();
    let dir = std::env::temp_dir().join(format!("tankrock-rrd-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.rrd");
    let input = RecordingInput {
        name: "test".into(),
        model_text: "kind = \"tank\"".into(),
        command: "test".into(),
        settings: "{}".into(),
        outcome: &out,
        restitution: 0.0,
        compare: vec![],
        exaggeration: 100.0,
        rate_hz: 500.0,
    };
    let t0 = std::time::Instant::now();
    let summary = recording::write(&path, &input).unwrap();
    eprintln!("recording written in {:?}", t0.elapsed());
    assert!(path.exists() && !dir.join("run.rrd.partial").exists());
    // Decode again from disk, independently of what `write` returned.
    let back = recording::verify(&path).unwrap();
    assert_eq!(back, summary);
    assert!(back.has_footer, "no RRD footer");
    // 2.5 s at dt 5e-5 s = 50 001 samples, down-sampled by 40 to 500 Hz: 1251 rows.
    let expected = 1251;
    for p in [
        "/uplift/left",
        "/uplift/right",
        "/angular_acceleration/raw",
        "/angular_acceleration/filtered",
        "/angular_acceleration/estimate",
        "/angular_acceleration/estimate_model",
        "/angular_acceleration/estimate_deamplified",
        "/rotation",
        "/angular_velocity",
        "/bulging/displacement",
        "/bulging/absolute_acceleration",
        "/bulging/eq18",
        "/base/shear",
        "/base/eq19a",
        "/base/reaction",
        "/base/eq19b",
        "/ground/acceleration",
    ] {
        let n = back.rows.get(p).copied().unwrap_or(0);
        // Static styling adds one row to a path.
        assert!(
            n == expected || n == expected + 1,
            "{p}: {n} rows, expected {expected} (+1 static)"
        );
    }
    for p in [
        "/events/log",
        "/events/landings",
        "/world/tank",
        "/info/model",
        "/info/command",
    ] {
        assert!(
            back.rows.contains_key(p),
            "{p} missing: {:?}",
            back.rows.keys().collect::<Vec<_>>()
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failed_write_leaves_no_file() {
    let model = Model::Tank(common::tank());
    let ground = GroundMotion::fe_protocol(1.0);
    let opts = RunOptions {
        end: 0.2,
        ..RunOptions::default()
    };
    let out = run::run(&model, &ground, &opts, |_| {}).unwrap();
    let path = std::path::Path::new("/nonexistent-dir-tankrock/run.rrd");
    let input = RecordingInput {
        name: "test".into(),
        model_text: String::new(),
        command: String::new(),
        settings: String::new(),
        outcome: &out,
        restitution: 0.0,
        compare: vec![],
        exaggeration: 1.0,
        rate_hz: 500.0,
    };
    assert!(recording::write(path, &input).is_err());
    assert!(!path.exists());
}
