//! Sweeps: deterministic whatever the number of threads; shards that together equal the
//! unsharded run.

mod common;

use tankrock::run::RunOptions;
use tankrock::sweep::{self, Axis, MotionTemplate, Param};

fn setup() -> (
    tankrock::model::Model,
    MotionTemplate,
    RunOptions,
    Vec<Axis>,
) {
    let model = common::load("twodof.toml");
    let template = MotionTemplate::Harmonic {
        amplitude: 1.5,
        period: 0.4,
        start: 0.0,
        duration: 1.5,
    };
    let axes = vec![
        Axis {
            param: Param::Amplitude,
            values: vec![0.5, 1.5, 2.0],
        },
        Axis {
            param: Param::Restitution,
            values: vec![0.0, 0.5],
        },
    ];
    (model, template, RunOptions::default(), axes)
}

#[test]
fn sweep_rows_do_not_depend_on_the_number_of_jobs() {
    let (model, template, base, axes) = setup();
    let one = sweep::run_sweep(&model, &template, &base, &axes, (1, 1), 1, &|| {}).unwrap();
    let two = sweep::run_sweep(&model, &template, &base, &axes, (1, 1), 2, &|| {}).unwrap();
    assert_eq!(one.len(), 6);
    assert_eq!(one, two, "--jobs 1 and --jobs 2 differ");
    // 0.5 m/s^2 does not rock the 2DOF model; 2.0 does.
    assert!(one[0].contains(",false,"), "{}", one[0]);
    assert!(one[4].contains(",true,"), "{}", one[4]);
}

#[test]
fn shards_together_equal_the_unsharded_sweep() {
    let (model, template, base, axes) = setup();
    let all = sweep::run_sweep(&model, &template, &base, &axes, (1, 1), 2, &|| {}).unwrap();
    let header = sweep::header(&axes);
    let mut files = Vec::new();
    let mut total = 0;
    for k in 1..=4 {
        let rows = sweep::run_sweep(&model, &template, &base, &axes, (k, 4), 1, &|| {}).unwrap();
        total += rows.len();
        files.push((
            format!("shard{k}"),
            format!("{header}\n{}\n", rows.join("\n")),
        ));
    }
    assert_eq!(total, 6, "shards overlap or miss cases");
    let merged = sweep::merge(&files).unwrap();
    let expected = format!("{header}\n{}\n", all.join("\n"));
    assert_eq!(merged, expected);
    // Merging a shard twice, or leaving one out, is an error naming the case.
    let mut dup = files.clone();
    dup.push(files[0].clone());
    assert!(sweep::merge(&dup).unwrap_err().contains("twice"));
    assert!(sweep::merge(&files[1..]).unwrap_err().contains("missing"));
}
