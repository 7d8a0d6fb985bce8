//! `cargo xtask sweep` and `merge` as a user (or a cluster) runs them:
//! shards, resume after SIGKILL, two processes on one shard, write
//! failures, the Slurm script of docs/sweeps.md, and bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn xtask(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .output()
        .expect("xtask runs")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// A fresh folder for one test.
fn folder(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("xtask-sweep-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A sweep file in `dir` over the bundled paper and generated worlds.
fn sweep_file(dir: &Path, seeds: u64, episodes: usize) -> String {
    let s = root().join("scenarios");
    let body = format!(
        r#"Sweep(
    name: "cli",
    scenarios: ["{}", "{}"],
    seeds: Range(0, {seeds}),
    schedules: [Schedule(name: "none"), Schedule(name: "optimal", along_optimal_route: true)],
    record: Speed(episodes: {episodes}),
)"#,
        s.join("paper.ron").display(),
        s.join("generated.ron").display()
    );
    let path = dir.join("sweep.ron");
    std::fs::write(&path, body).unwrap();
    path.display().to_string()
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", text(o));
}

/// Sweeps `file` serially into `dir/serial` and merges it; the bytes.
fn serial_merge(dir: &Path, file: &str) -> Vec<u8> {
    let out = dir.join("serial");
    ok(&xtask(&[
        "sweep",
        file,
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        "1",
    ]));
    let merged = dir.join("serial.json");
    ok(&xtask(&[
        "merge",
        out.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]));
    std::fs::read(merged).unwrap()
}

fn merge_bytes(dir: &Path, name: &str) -> Vec<u8> {
    let merged = dir.join(format!("{name}.json"));
    ok(&xtask(&[
        "merge",
        dir.join(name).to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]));
    std::fs::read(merged).unwrap()
}

fn records(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir.join("records"))
        .map(|r| r.map(|e| e.unwrap().path()).collect())
        .unwrap_or_default();
    v.sort();
    v
}

/// Every file in the records folder is one whole JSON record.
fn all_whole(dir: &Path) -> usize {
    let mut n = 0;
    for p in records(dir) {
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if name.starts_with(".tmp-") {
            continue;
        }
        let t = std::fs::read_to_string(&p).unwrap();
        assert!(
            t.ends_with('\n') && t.matches('\n').count() == 1,
            "{name}: {t}"
        );
        let v: serde_json::Value =
            serde_json::from_str(&t).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            v["key"]["seed"].is_u64() && v["outcome"].is_object(),
            "{name}"
        );
        n += 1;
    }
    n
}

#[test]
fn three_shards_in_any_order_merge_to_the_serial_bytes() {
    let dir = folder("shards");
    let file = sweep_file(&dir, 10, 20);
    let serial = serial_merge(&dir, &file);
    let out = dir.join("sharded");
    for i in [2, 3, 1] {
        let o = xtask(&[
            "sweep",
            &file,
            "--out",
            out.to_str().unwrap(),
            "--shard",
            &format!("{i}/3"),
        ]);
        ok(&o);
        assert!(text(&o).contains(&format!("shard {i}/3")), "{}", text(&o));
    }
    assert_eq!(merge_bytes(&dir, "sharded"), serial);
    // A second run of a shard runs nothing.
    let o = xtask(&[
        "sweep",
        &file,
        "--out",
        out.to_str().unwrap(),
        "--shard",
        "1/3",
    ]);
    assert!(text(&o).contains(" 0 ran"), "{}", text(&o));
}

#[test]
fn a_shard_killed_mid_way_leaves_whole_records_and_a_rerun_completes_it() {
    let dir = folder("kill");
    let file = sweep_file(&dir, 300, 150);
    let out = dir.join("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args([
            "sweep",
            &file,
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            "2",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t = Instant::now();
    // Records only: a temporary file being written (`.tmp-…`, one per
    // job) is not one yet, and a kill leaves it out of the count.
    let recorded = |dir: &Path| {
        records(dir)
            .iter()
            .filter(|p| {
                !p.file_name()
                    .unwrap()
                    .to_string_lossy()
                    .starts_with(".tmp-")
            })
            .count()
    };
    while recorded(&out) < 20 {
        assert!(
            t.elapsed() < Duration::from_secs(120),
            "no records after 2 minutes"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "finished before it could be killed"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let whole = all_whole(&out);
    assert!((20..1200).contains(&whole), "{whole} records");
    let o = xtask(&[
        "merge",
        out.to_str().unwrap(),
        "--out",
        dir.join("x.json").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(
        text(&o).contains("keys missing") && text(&o).contains("and "),
        "{}",
        text(&o)
    );
    let o = xtask(&["sweep", &file, "--out", out.to_str().unwrap()]);
    ok(&o);
    assert!(
        text(&o).contains(&format!("{whole} already recorded")),
        "{}",
        text(&o)
    );
    assert_eq!(all_whole(&out), 1200);
    assert_eq!(merge_bytes(&dir, "killed"), serial_merge(&dir, &file));
}

#[test]
fn two_processes_on_one_shard_write_each_record_once() {
    let dir = folder("twice");
    let file = sweep_file(&dir, 40, 20);
    let out = dir.join("twice");
    let spawn = || {
        Command::new(env!("CARGO_BIN_EXE_xtask"))
            .args([
                "sweep",
                &file,
                "--out",
                out.to_str().unwrap(),
                "--shard",
                "1/2",
                "--jobs",
                "1",
            ])
            .output()
    };
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(spawn);
        let b = s.spawn(spawn);
        (a.join().unwrap().unwrap(), b.join().unwrap().unwrap())
    });
    ok(&a);
    ok(&b);
    let n = all_whole(&out);
    assert!(
        records(&out)
            .iter()
            .all(|p| !p.to_string_lossy().contains(".tmp-"))
    );
    ok(&xtask(&[
        "sweep",
        &file,
        "--out",
        out.to_str().unwrap(),
        "--shard",
        "2/2",
    ]));
    assert_eq!(all_whole(&out), 160);
    assert!(n < 160);
    assert_eq!(merge_bytes(&dir, "twice"), serial_merge(&dir, &file));
}

#[test]
fn a_write_failure_is_exit_1_and_keeps_the_records_written() {
    let dir = folder("full");
    let file = sweep_file(&dir, 6, 20);
    let out = dir.join("full");
    ok(&xtask(&[
        "sweep",
        &file,
        "--out",
        out.to_str().unwrap(),
        "--shard",
        "1/2",
    ]));
    let before: Vec<(PathBuf, Vec<u8>)> = records(&out)
        .into_iter()
        .map(|p| (p.clone(), std::fs::read(&p).unwrap()))
        .collect();
    // A file-size limit of 0 makes every write fail (EFBIG) as a full disk
    // does; SIGXFSZ ignored so the process sees the error.
    let o = Command::new("bash")
        .arg("-c")
        .arg(format!(
            "trap '' XFSZ; ulimit -f 0; exec '{}' sweep '{file}' --out '{}' --shard 2/2",
            env!("CARGO_BIN_EXE_xtask"),
            out.display()
        ))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let t = text(&o);
    assert!(
        t.contains("cannot write") && t.contains("records already written are kept"),
        "{t}"
    );
    let after: Vec<(PathBuf, Vec<u8>)> = records(&out)
        .into_iter()
        .map(|p| (p.clone(), std::fs::read(&p).unwrap()))
        .collect();
    assert_eq!(
        after, before,
        "records lost, changed or a temporary file left"
    );
    // Rerun without the limit: it completes.
    ok(&xtask(&[
        "sweep",
        &file,
        "--out",
        out.to_str().unwrap(),
        "--shard",
        "2/2",
    ]));
    assert_eq!(merge_bytes(&dir, "full"), serial_merge(&dir, &file));
    // A records folder that cannot be made: exit 1, naming it.
    let blocked = dir.join("blocked");
    std::fs::write(&blocked, "a file, not a folder").unwrap();
    let o = xtask(&[
        "sweep",
        &file,
        "--out",
        blocked.join("sub").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(
        text(&o).contains("blocked") && text(&o).contains("cannot write"),
        "{}",
        text(&o)
    );
}

/// The job-array script of docs/sweeps.md, run as Slurm runs it (its
/// variables set), shard by shard, with `SCULPT` the built xtask.
#[test]
fn the_slurm_script_of_the_docs_runs_a_sweep() {
    let docs = std::fs::read_to_string(root().join("docs/sweeps.md")).unwrap();
    let start = docs
        .find("#!/bin/bash\n# slurm-sweep.sh")
        .expect("the Slurm script in docs/sweeps.md");
    let script = &docs[start..start + docs[start..].find("\n```").unwrap()];
    assert!(script.contains("SLURM_ARRAY_TASK_ID + 1"));
    let dir = folder("slurm");
    let file = sweep_file(&dir, 8, 20);
    let path = dir.join("slurm-sweep.sh");
    std::fs::write(&path, script).unwrap();
    let out = dir.join("slurm");
    for id in 0..3 {
        let o = Command::new("bash")
            .arg(&path)
            .env("SLURM_ARRAY_TASK_ID", id.to_string())
            .env("SLURM_ARRAY_TASK_COUNT", "3")
            .env("SLURM_CPUS_PER_TASK", "1")
            .env("SWEEP", &file)
            .env("OUT", &out)
            .env("SCULPT", env!("CARGO_BIN_EXE_xtask"))
            .output()
            .unwrap();
        ok(&o);
        assert!(
            text(&o).contains(&format!("shard {}/3", id + 1)),
            "{}",
            text(&o)
        );
    }
    assert_eq!(merge_bytes(&dir, "slurm"), serial_merge(&dir, &file));
}

#[test]
fn bad_input_is_exit_2_with_the_fix() {
    let dir = folder("bad");
    let file = sweep_file(&dir, 4, 20);
    let out = dir.join("o");
    let o = xtask(&[
        "sweep",
        &file,
        "--out",
        out.to_str().unwrap(),
        "--shard",
        "0/3",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("1-based"), "{}", text(&o));
    let o = xtask(&[
        "sweep",
        &file,
        "--out",
        out.to_str().unwrap(),
        "--seeds",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let o = xtask(&["sweep", "no-such.ron", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("no-such.ron"), "{}", text(&o));
    let o = xtask(&[
        "merge",
        dir.to_str().unwrap(),
        "--out",
        dir.join("m.json").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("sweep.json"), "{}", text(&o));
    // --seeds N is another sweep: refused in the folder of the whole one.
    ok(&xtask(&[
        "sweep",
        &file,
        "--out",
        out.to_str().unwrap(),
        "--seeds",
        "2",
    ]));
    let o = xtask(&["sweep", &file, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("another sweep"), "{}", text(&o));
}
