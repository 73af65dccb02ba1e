//! Sweeps on a cluster: the shard a job-array task runs (`--shard auto`), the Slurm script
//! `--emit-sbatch` writes (run here task by task under a stand-in `sbatch`), and a suite of
//! records as a sweep axis (`--grid record=DIR`). The real Slurm check is `tests/slurm/run.sh`
//! (opt-in: it needs root).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use tankrock::sweep::shard_from_env;

fn env(vars: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
    let map: HashMap<String, String> = vars
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    move |k| map.get(k).cloned()
}

fn slurm(id: &str, min: &str, max: &str, count: &str) -> Vec<(&'static str, String)> {
    vec![
        ("SLURM_ARRAY_TASK_ID", id.into()),
        ("SLURM_ARRAY_TASK_MIN", min.into()),
        ("SLURM_ARRAY_TASK_MAX", max.into()),
        ("SLURM_ARRAY_TASK_COUNT", count.into()),
    ]
}

fn shard(vars: &[(&str, String)], count: Option<usize>) -> Result<(usize, usize), String> {
    let v: Vec<(&str, &str)> = vars.iter().map(|(k, v)| (*k, v.as_str())).collect();
    shard_from_env(env(&v), count).map_err(|e| e.to_string())
}

#[test]
fn slurm_array_tasks_are_the_shards_in_order() {
    // --array=1-4 and --array=0-3 both give shards 1..=4 of 4.
    for (first, last) in [("1", "4"), ("0", "3")] {
        let lo: usize = first.parse().unwrap();
        for id in lo..lo + 4 {
            let got = shard(&slurm(&id.to_string(), first, last, "4"), None).unwrap();
            assert_eq!(got, (id - lo + 1, 4), "--array={first}-{last}, task {id}");
        }
    }
    // A stepped range, --array=10-16:2 (10, 12, 14, 16).
    let mut v = slurm("14", "10", "16", "4");
    v.push(("SLURM_ARRAY_TASK_STEP", "2".into()));
    assert_eq!(shard(&v, None).unwrap(), (3, 4));
    // The count, when given, must agree.
    assert_eq!(shard(&slurm("2", "1", "3", "3"), Some(3)).unwrap(), (2, 3));
    let e = shard(&slurm("2", "1", "3", "3"), Some(4)).unwrap_err();
    assert!(e.contains("3 tasks"), "{e}");
}

#[test]
fn slurm_arrays_that_are_not_one_range_are_refused() {
    // --array=1,3,7: three tasks, but not an evenly stepped range.
    let e = shard(&slurm("3", "1", "7", "3"), None).unwrap_err();
    assert!(e.contains("--array=1-3"), "{e}");
    let e = shard(&[("SLURM_ARRAY_TASK_ID", "2".into())], None).unwrap_err();
    assert!(e.contains("SLURM_ARRAY_TASK_COUNT"), "{e}");
    let e = shard(&slurm("x", "1", "4", "4"), None).unwrap_err();
    assert!(e.contains("not an integer"), "{e}");
}

#[test]
fn a_kubernetes_indexed_job_needs_its_count() {
    let v = [("JOB_COMPLETION_INDEX", "0".to_string())];
    assert_eq!(shard(&v, Some(5)).unwrap(), (1, 5));
    let v4 = [("JOB_COMPLETION_INDEX", "4".to_string())];
    assert_eq!(shard(&v4, Some(5)).unwrap(), (5, 5));
    let e = shard(&v, None).unwrap_err();
    assert!(e.contains("--shard auto/N"), "{e}");
    let v5 = [("JOB_COMPLETION_INDEX", "5".to_string())];
    assert!(shard(&v5, Some(5)).unwrap_err().contains("outside"));
    let e = shard(&[], None).unwrap_err();
    assert!(
        e.contains("SLURM_ARRAY_TASK_ID") && e.contains("JOB_COMPLETION_INDEX"),
        "{e}"
    );
}

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tankrock-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn tankrock(args: &[&str], vars: &[(&str, String)]) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_tankrock"));
    c.args(args).current_dir(env!("CARGO_MANIFEST_DIR"));
    for k in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_MAX",
        "SLURM_ARRAY_TASK_STEP",
        "JOB_COMPLETION_INDEX",
    ] {
        c.env_remove(k);
    }
    for (k, v) in vars {
        c.env(k, v);
    }
    c.output().expect("the binary runs")
}

fn ok(out: &std::process::Output, what: &str) {
    assert!(
        out.status.success(),
        "{what}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The 2DOF model under a short sine, direct integration: 6 cases that run in well under a
/// second.
const SWEEP: [&str; 10] = [
    "sweep",
    "models/twodof.toml",
    "--harmonic",
    "--duration",
    "1",
    "--engine",
    "ode",
    "--grid",
    "amplitude=1,1.5,2",
    "--grid=restitution=0,0.5",
];

#[test]
fn shard_auto_under_an_array_merges_to_the_one_machine_sweep() {
    let dir = temp_dir("shard-auto");
    let full = dir.join("full.csv");
    let mut a = SWEEP.to_vec();
    a.extend(["--csv", full.to_str().unwrap()]);
    ok(&tankrock(&a, &[]), "unsharded");
    let mut shards = Vec::new();
    for id in 0..3 {
        let f = dir.join(format!("s{id}.csv"));
        let mut a = SWEEP.to_vec();
        a.extend(["--shard", "auto", "--csv", f.to_str().unwrap()]);
        ok(
            &tankrock(&a, &slurm(&id.to_string(), "0", "2", "3")),
            "slurm task",
        );
        shards.push(f);
    }
    let merged = dir.join("merged.csv");
    let mut m = vec!["sweep-merge", "--csv", merged.to_str().unwrap()];
    m.extend(shards.iter().map(|p| p.to_str().unwrap()));
    ok(&tankrock(&m, &[]), "merge");
    assert_eq!(
        std::fs::read(&full).unwrap(),
        std::fs::read(&merged).unwrap()
    );
    // A Kubernetes Indexed Job: index 1 of 2 holds cases 1, 3, 5.
    let mut a = SWEEP.to_vec();
    a.extend(["--shard", "auto/2"]);
    let out = tankrock(&a, &[("JOB_COMPLETION_INDEX", "1".into())]);
    ok(&out, "indexed job");
    let idx: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().to_string())
        .collect();
    assert_eq!(idx, ["1", "3", "5"]);
    // Outside any array: exit 2 and a message saying what to do.
    let mut a = SWEEP.to_vec();
    a.extend(["--shard", "auto"]);
    let out = tankrock(&a, &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("give the shard as K/N"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

fn bash() -> Option<PathBuf> {
    ["/bin/bash", "/usr/bin/bash"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.exists())
}

/// The emitted script, run as Slurm would run it (each task with its array variables, in the
/// script's --chdir), with a stand-in `sbatch` that records the merge job it is asked to
/// queue; then that merge job's command: the result must equal the one-machine sweep.
#[test]
fn the_emitted_sbatch_script_runs_the_sweep_as_an_array() {
    let Some(bash) = bash() else {
        eprintln!("skipped: no bash on this machine");
        return;
    };
    let dir = temp_dir("sbatch");
    let out_csv = dir.join("study out.csv");
    let mut a = SWEEP.to_vec();
    a.extend([
        "--jobs",
        "1",
        "--csv",
        out_csv.to_str().unwrap(),
        "--emit-sbatch",
        "3",
    ]);
    let out = tankrock(&a, &[]);
    ok(&out, "emit");
    let script = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "#SBATCH --array=1-3",
        "#SBATCH --cpus-per-task=1",
        "--shard auto",
        "--grid amplitude=1,1.5,2",
        "--grid=restitution=0,0.5",
        "sweep-merge",
    ] {
        assert!(script.contains(needle), "{needle} not in:\n{script}");
    }
    let exec = script
        .lines()
        .find(|l| l.starts_with("exec "))
        .expect("an exec line");
    assert!(
        !exec.contains("--emit-sbatch") && !exec.contains("--csv"),
        "{exec}"
    );
    let path = dir.join("sweep.sbatch");
    std::fs::write(&path, &script).unwrap();
    // The stand-in sbatch: records the --wrap command of the merge job.
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let wrap = dir.join("merge-command");
    let fake = bin.join("sbatch");
    std::fs::write(
        &fake,
        format!(
            "#!/bin/sh\nwhile [ $# -gt 0 ]; do case \"$1\" in --wrap) printf '%s' \"$2\" > '{}'; shift;; esac; shift; done\necho 42\n",
            wrap.display()
        ),
    )
    .unwrap();
    Command::new("chmod").arg("+x").arg(&fake).status().unwrap();
    let path_var = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    for id in 1..=3 {
        let out = Command::new(&bash)
            .arg(&path)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("PATH", &path_var)
            .env("SLURM_ARRAY_JOB_ID", "41")
            .env("SLURM_ARRAY_TASK_ID", id.to_string())
            .env("SLURM_ARRAY_TASK_MIN", "1")
            .env("SLURM_ARRAY_TASK_MAX", "3")
            .env("SLURM_ARRAY_TASK_COUNT", "3")
            .env("SLURM_CPUS_PER_TASK", "1")
            .output()
            .unwrap();
        ok(&out, &format!("task {id}"));
    }
    let merge = std::fs::read_to_string(&wrap).expect("task 1 queued the merge job");
    let out = Command::new("sh")
        .arg("-c")
        .arg(&merge)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    ok(&out, "merge job");
    let one = dir.join("one.csv");
    let mut a = SWEEP.to_vec();
    a.extend(["--csv", one.to_str().unwrap()]);
    ok(&tankrock(&a, &[]), "one machine");
    assert_eq!(
        std::fs::read(&out_csv).unwrap(),
        std::fs::read(&one).unwrap()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A short two-column record: a sine burst of `amplitude` m/s^2 at 0.4 s for 1 s.
fn write_record(path: &Path, amplitude: f64) {
    let mut text = String::from("# time_s, accel_mps2\n");
    for k in 0..=1000 {
        let t = k as f64 * 1e-3;
        let a = amplitude * (2.0 * std::f64::consts::PI * t / 0.4).sin();
        text.push_str(&format!("{t},{a}\n"));
    }
    std::fs::write(path, text).unwrap();
}

/// The rows of a sweep over `record=DIR`, against the same sweep with `--record FILE` for each
/// file: the same results, each row named by its file, the files in name order.
#[test]
fn a_suite_of_records_is_one_sweep_axis() {
    let dir = temp_dir("suite");
    let suite = dir.join("suite");
    std::fs::create_dir_all(&suite).unwrap();
    // Written out of order: the axis sorts by name. A file of another kind is not a record.
    write_record(&suite.join("b-strong.csv"), 2.5);
    write_record(&suite.join("a-weak.csv"), 1.5);
    std::fs::write(suite.join("notes.txt"), "not a record").unwrap();
    let base = [
        "sweep",
        "models/twodof.toml",
        "--engine",
        "ode",
        "--grid",
        "friction=5,10",
    ];
    let grid = format!("record={}", suite.display());
    let mut a = base.to_vec();
    a.extend(["--grid", &grid]);
    let out = tankrock(&a, &[]);
    ok(&out, "suite");
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert!(text.starts_with("case,friction,record,"), "{text}");
    let names: Vec<&str> = rows.iter().map(|r| r[2]).collect();
    assert_eq!(
        names,
        ["a-weak.csv", "b-strong.csv", "a-weak.csv", "b-strong.csv"]
    );
    for name in ["a-weak.csv", "b-strong.csv"] {
        let file = suite.join(name);
        let mut a = base.to_vec();
        a.extend(["--record", file.to_str().unwrap()]);
        let out = tankrock(&a, &[]);
        ok(&out, name);
        let single = String::from_utf8(out.stdout).unwrap();
        let single: Vec<Vec<&str>> = single
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect())
            .collect();
        for (k, s) in single.iter().enumerate() {
            let r = rows
                .iter()
                .find(|r| r[2] == name && r[1] == s[1])
                .unwrap_or_else(|| panic!("no row for {name}, mu = {}", s[1]));
            assert_eq!(&r[3..], &s[2..], "{name}, row {k}: suite vs --record");
        }
    }
    // The two records differ (the axis does pick the record).
    assert_ne!(&rows[0][3..], &rows[1][3..]);
    // A list of files is the same axis.
    let list = format!(
        "record={},{}",
        suite.join("a-weak.csv").display(),
        suite.join("b-strong.csv").display()
    );
    let mut a = base.to_vec();
    a.extend(["--grid", &list]);
    let out = tankrock(&a, &[]);
    ok(&out, "list");
    assert_eq!(String::from_utf8(out.stdout).unwrap(), text);
    // A folder without records, and --record together with the axis, are errors.
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let g = format!("record={}", empty.display());
    let mut a = base.to_vec();
    a.extend(["--grid", &g]);
    let out = tankrock(&a, &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no .AT2 or .csv"));
    // A missing file is named once, with the reader's cause.
    let missing = dir.join("missing.AT2");
    let g = format!("record={}", missing.display());
    let mut a = base.to_vec();
    a.extend(["--grid", &g]);
    let out = tankrock(&a, &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(err.matches("missing.AT2").count(), 1, "{err}");
    let mut a = base.to_vec();
    let f = suite.join("a-weak.csv");
    a.extend(["--grid", &grid, "--record", f.to_str().unwrap()]);
    let out = tankrock(&a, &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("both choose the record"));
    std::fs::remove_dir_all(&dir).unwrap();
}
