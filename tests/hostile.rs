//! Hostile input and long runs, through the real binary: readers that cannot be made to
//! abort, physical ranges, forced blow-ups and budgets that leave no output behind,
//! reproducible output, sweeps that survive being killed, and messages that say one thing
//! once.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tankrock(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tankrock"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs")
}

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tankrock-hostile-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn elcentro() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models/records/elcentro-1940-180.AT2"),
    )
    .unwrap()
}

/// A header announcing 10^12 points used to abort the process (a 8 TB allocation, exit
/// 134) before any check.
#[test]
fn a_record_announcing_a_trillion_points_is_a_named_error() {
    let dir = temp_dir("npts");
    let record = elcentro();
    let lines: Vec<&str> = record.lines().collect();
    let mut text = lines[..3].join("\n");
    text.push_str("\nNPTS= 999999999999, DT= .01000 SEC\n");
    text.push_str(&lines[4..].join("\n"));
    let path = dir.join("huge.AT2");
    std::fs::write(&path, text).unwrap();
    let out = tankrock(&["simulate", "models/lng-51m.toml", "--record", s(&path)]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(err.contains("huge.AT2:4") && err.contains("NPTS"), "{err}");
    // A count that the file does not hold.
    let mut text = lines[..3].join("\n");
    text.push_str("\nNPTS= 900000, DT= .01000 SEC\n");
    text.push_str(&lines[4..].join("\n"));
    std::fs::write(&path, text).unwrap();
    let err = stderr(&tankrock(&["spectrum", s(&path)]));
    assert!(
        err.contains("announces NPTS = 900000, the file holds 4000"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Files larger than any record or model are refused by size, before they are read.
#[test]
fn oversized_files_are_refused() {
    let dir = temp_dir("size");
    let rec = dir.join("big.csv");
    let f = std::fs::File::create(&rec).unwrap();
    f.set_len(tankrock::excitation::MAX_RECORD_BYTES + 1)
        .unwrap();
    let err = stderr(&tankrock(&["spectrum", s(&rec)]));
    assert!(err.contains("big.csv") && err.contains("bytes"), "{err}");
    let model = dir.join("big.toml");
    let f = std::fs::File::create(&model).unwrap();
    f.set_len(tankrock::model::MAX_MODEL_BYTES + 1).unwrap();
    let out = tankrock(&["analytic", s(&model)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("bytes"), "{}", stderr(&out));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// 100 000 g, a 1e308 m tank: errors naming the value and its range, and the way out;
/// with --allow-extreme a warning, and still no `inf` in a table.
#[test]
fn physically_absurd_input_is_refused_or_warned() {
    let out = tankrock(&["simulate", "models/lng-51m.toml", "--amplitude", "1e6"]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("--amplitude = 1e6")
            && err.contains("[0, 50] m/s^2")
            && err.contains("--allow-extreme"),
        "{err}"
    );
    let out = tankrock(&[
        "simulate",
        "models/housner-block.toml",
        "--amplitude",
        "60",
        "--period",
        "1",
        "--end",
        "0.2",
        "--allow-extreme",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("warning: ground motion: --amplitude = 60"),
        "{}",
        stderr(&out)
    );

    let dir = temp_dir("ranges");
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("models/lng-51m.toml"))
            .unwrap();
    let huge = dir.join("huge.toml");
    std::fs::write(&huge, text.replace("D = 51.5 ", "D = 1e308 ")).unwrap();
    let out = tankrock(&["analytic", s(&huge)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("tank.D = 1e308"), "{}", stderr(&out));
    let out = tankrock(&["analytic", s(&huge), "--allow-extreme"]);
    assert_eq!(out.status.code(), Some(2));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        !stdout.contains("inf") && !stdout.contains("NaN"),
        "{stdout}"
    );
    assert!(
        stderr(&out).contains("cannot be computed"),
        "{}",
        stderr(&out)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A record poisoned with NaN at 0.5 s (the readers refuse one, so it is built here) blows
/// both engines up, each with its named error at that time.
#[test]
fn forced_blow_ups_are_named_errors() {
    use tankrock::excitation::{GroundMotion, Record};
    use tankrock::run::{self, Engine, RunError, RunOptions};
    let model = common::load("housner-block.toml");
    let times: Vec<f64> = (0..200).map(|i| i as f64 * 0.01).collect();
    let accel: Vec<f64> = times
        .iter()
        .map(|&t| {
            if (0.5..0.52).contains(&t) {
                f64::NAN
            } else {
                1.0
            }
        })
        .collect();
    let ground = GroundMotion::record(Record {
        source: "poisoned".into(),
        times,
        accel,
    });
    for engine in [Engine::Rapier, Engine::Ode] {
        let opts = RunOptions {
            engine,
            end: 1.0,
            ..RunOptions::default()
        };
        let err = run::run(&model, &ground, &opts, |_| {}).unwrap_err();
        let msg = err.to_string();
        eprintln!("{engine:?}: {msg}");
        let t = match &err {
            RunError::Sim(tankrock::sim::SimError::BlowUp { t, .. }) => *t,
            RunError::Ode(tankrock::ode::OdeError::BlowUp { t }) => *t,
            other => panic!("{engine:?}: not a blow-up: {other}"),
        };
        // The record is interpolated linearly: NaN from the sample before the poisoned one.
        assert!((0.485..=0.53).contains(&t), "{engine:?}: blew up at {t} s");
        assert!(msg.contains("blew up") || msg.contains("NaN"), "{msg}");
    }
}

/// A run that fails (the integrator's stuck base would slide; a step budget) leaves none of
/// the outputs it was asked for, and says what to do.
#[test]
fn failed_runs_leave_no_output_files() {
    let dir = temp_dir("fail");
    let (csv, rrd, png) = (
        dir.join("run.csv"),
        dir.join("run.rrd"),
        dir.join("run.png"),
    );
    let cases: [(&[&str], &str); 2] = [
        (
            &[
                "simulate",
                "models/lng-51m.toml",
                "--engine",
                "ode",
                "--pivot-load",
                "off",
            ],
            "raise --friction",
        ),
        (
            &["simulate", "models/lng-51m.toml", "--max-steps", "1000"],
            "more than --max-steps 1000",
        ),
    ];
    for (args, says) in cases {
        let mut a: Vec<&str> = args.to_vec();
        a.extend(["--csv", s(&csv), "--rrd", s(&rrd), "--png", s(&png)]);
        let out = tankrock(&a);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(says), "{args:?}: {}", stderr(&out));
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        assert!(left.is_empty(), "{args:?} left {left:?}");
    }
    // The integrators' budget.
    let out = tankrock(&[
        "simulate",
        "models/lng-51m.toml",
        "--engine",
        "ode",
        "--max-steps",
        "1000",
    ]);
    assert!(
        stderr(&out).contains("took more than 1000 steps"),
        "{}",
        stderr(&out)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The same command twice gives the same bytes; a sweep on one thread or two too.
#[test]
fn output_is_byte_identical_run_to_run_and_thread_to_thread() {
    let dir = temp_dir("repro");
    let run = |tag: &str| {
        let csv = dir.join(format!("{tag}.csv"));
        let out = tankrock(&[
            "simulate",
            "models/twodof.toml",
            "--amplitude",
            "1.5",
            "--period",
            "0.4",
            "--duration",
            "1.5",
            "--compare",
            "ode",
            "--json",
            "--csv",
            s(&csv),
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
        (out.stdout, std::fs::read(&csv).unwrap())
    };
    let (j1, c1) = run("a");
    let (j2, c2) = run("b");
    assert!(j1 == j2, "JSON differs between two runs");
    assert!(c1 == c2, "CSV differs between two runs");
    let sweep = |jobs: &str| {
        let csv = dir.join(format!("sweep{jobs}.csv"));
        let out = tankrock(&[
            "sweep",
            "models/twodof.toml",
            "--harmonic",
            "--duration",
            "1.0",
            "--grid",
            "amplitude=1,2",
            "--grid",
            "restitution=0,0.5",
            "--jobs",
            jobs,
            "--csv",
            s(&csv),
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
        std::fs::read(&csv).unwrap()
    };
    assert!(sweep("1") == sweep("2"), "--jobs 1 and --jobs 2 differ");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A sweep killed half-way (SIGKILL, then SIGINT) leaves no file under its final name;
/// `--resume` finishes it with the same bytes as an uninterrupted run.
#[test]
fn a_killed_sweep_resumes_to_the_same_file() {
    let dir = temp_dir("resume");
    let grid = [
        "sweep",
        "models/twodof.toml",
        "--harmonic",
        "--duration",
        "1.0",
        "--grid",
        "amplitude=0.8,1.2,1.6,2.0,2.4,2.8",
        "--grid",
        "restitution=0,0.5",
        "--jobs",
        "1",
        // Rows reach the partial file as each batch of cases ends: pairs here, so that a
        // kill lands between them.
        "--batch",
        "2",
    ];
    let full = dir.join("full.csv");
    let mut a = grid.to_vec();
    a.extend(["--csv", s(&full)]);
    assert!(tankrock(&a).status.success());
    let reference = std::fs::read(&full).unwrap();
    for signal in ["KILL", "INT"] {
        let out = dir.join(format!("killed-{signal}.csv"));
        let partial = dir.join(format!("killed-{signal}.csv.partial"));
        let mut a = grid.to_vec();
        a.extend(["--csv", s(&out)]);
        let mut child = Command::new(env!("CARGO_BIN_EXE_tankrock"))
            .args(&a)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        // Wait for at least three finished rows (header + 3 lines), then kill it.
        let t0 = std::time::Instant::now();
        loop {
            let rows = std::fs::read_to_string(&partial).map_or(0, |t| t.lines().count());
            if rows >= 4 || t0.elapsed().as_secs() > 60 {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        let status = Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
        let _ = child.wait();
        assert!(
            !out.exists(),
            "{signal}: the final file exists after the kill"
        );
        let kept = std::fs::read_to_string(&partial).unwrap().lines().count() - 1;
        assert!(
            (3..12).contains(&kept),
            "{signal}: {kept} rows in the partial file"
        );
        let mut a = grid.to_vec();
        a.extend(["--resume", s(&out)]);
        let res = tankrock(&a);
        assert!(res.status.success(), "{}", stderr(&res));
        assert!(
            stderr(&res).contains(&format!("resuming: {kept} of 12 cases done")),
            "{}",
            stderr(&res)
        );
        assert!(
            std::fs::read(&out).unwrap() == reference,
            "{signal}: resumed file differs"
        );
        assert!(!partial.exists());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// One cause per line, the operating system's text once.
#[test]
fn messages_say_it_once() {
    let out = tankrock(&["simulate", "models/nope.toml"]);
    let err = stderr(&out);
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
    let out = tankrock(&["simulate", "models/lng-51m.toml", "--record", "nope.AT2"]);
    let err = stderr(&out);
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
}

/// A contact state the direct integration cannot resolve (a rim point grazing the ground
/// that the pivot would have to pull and that lands again as soon as it is released) ends in a
/// named error at once, not a hang: the 2DOF model under a 3 m/s^2 sine at e = 0.5 cycled
/// landing -> tension -> flight every 1.5e-10 s at 0.74995 s, eating memory without end.
#[test]
fn a_grazing_contact_loop_is_a_named_error_not_a_hang() {
    let t0 = std::time::Instant::now();
    let out = tankrock(&[
        "simulate",
        "models/twodof.toml",
        "--engine",
        "ode",
        "--restitution",
        "0.5",
        "--amplitude",
        "3",
        "--period",
        "0.4",
        "--duration",
        "1",
        "--no-budget",
    ]);
    assert!(!out.status.success());
    let err = stderr(&out);
    assert!(
        err.contains("grazing the ground") && err.contains("--engine rapier"),
        "{err}"
    );
    // A generous bound for a shared machine: the loop is caught after 10 000 stalls (ms).
    assert!(t0.elapsed().as_secs() < 60, "took {:?}", t0.elapsed());
}
