//! Sweeps run for real on the bundled scenarios: the same numbers as the
//! experiment's study, merges that do not depend on shards, order or
//! threads, resume, and every way a records folder can be wrong.

use std::path::{Path, PathBuf};

use sculpt_advice::Advice;
use sculpt_experiment::{ALONG_A, Budget, Condition, NO_ADVICE, Setting, TUNING, along, study};
use sculpt_scenario::Scenario;
use sculpt_sweep::{Outcome, Shard, Sweep, SweepError, merge, run_shard};

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// A fresh folder under the target dir.
fn folder(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("sweep-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A sweep file written next to the bundled scenarios' folder.
fn sweep(name: &str, body: &str) -> Sweep {
    let path = scenarios().join("sweeps").join(format!("test-{name}.ron"));
    Sweep::parse(body, &path).unwrap_or_else(|e| panic!("{e}"))
}

const PAPER_THREE: &str = r#"Sweep(
    name: "paper-three",
    scenarios: ["../paper.ron"],
    seeds: Range(0, 24),
    final_rewards: [1.0],
    schedules: [
        Schedule(name: "none"),
        Schedule(name: "optimal", along_optimal_route: true),
        Schedule(name: "tuning", steps: [Advise(Pair("start", "west-office"))], claim: Higher),
    ],
    record: Speed(episodes: 40),
)"#;

/// A sweep of seeds 0..n is the experiment's study of n seeds: the same
/// per-condition quartiles, survival summaries and paired tests.
#[test]
fn a_sweep_reproduces_the_study_exactly() {
    let dir = folder("study");
    let s = sweep("study", PAPER_THREE);
    run_shard(&s, &dir, Shard::ALL, 2, &|_, _| {}).unwrap();
    let merged = merge(&dir).unwrap();
    assert_eq!((merged.runs, merged.failed), (72, 0));

    let paper = Scenario::load(scenarios().join("paper.ron")).unwrap();
    let set = Setting::of(&paper, 1.0).unwrap();
    let optimal = sculpt_learn::optimal_learner(set.graph, &set.task, set.params, &set.p).unwrap();
    let best = optimal.greedy_path(set.task.start).states;
    let tuning = {
        let f = sculpt_experiment::Figure4Advice::of(&paper).unwrap();
        Advice::Pair {
            state: f.first.0,
            target: f.first.1,
        }
    };
    let conditions = [
        Condition {
            label: NO_ADVICE.into(),
            advice: vec![],
        },
        Condition {
            label: ALONG_A.into(),
            advice: along(&best),
        },
        Condition {
            label: TUNING.into(),
            advice: vec![tuning],
        },
    ];
    let budget = Budget {
        seeds: 24,
        episodes: 40,
        ..Budget::DEFAULT
    };
    let st = study(&set, &conditions, &budget, None, &|_, _| {}).unwrap();
    let g = &merged.speed[0];
    assert_eq!(g.conditions.len(), 3);
    for (c, r) in g.conditions.iter().zip(&st.conditions) {
        assert_eq!(c.regret, r.regret, "{}", c.schedule);
        assert_eq!(c.time, r.time, "{}", c.schedule);
        assert_eq!(c.reference_value, r.reference_value);
        assert_eq!(c.reference_route, r.reference_route);
    }
    assert_eq!(g.conditions[0].floor_executions, st.floor_executions);
    for (p, c) in g.comparisons.iter().zip(&st.comparisons) {
        let (mut a, mut b) = (p.comparison.clone(), c.clone());
        // Holm's family differs (the file's against the study's, unadjusted).
        a.regret.p_holm = None;
        b.regret.p_holm = None;
        a.baseline = b.baseline.clone();
        a.other = b.other.clone();
        assert_eq!(a, b);
    }
    // Advice along the optimal route is claimed to lower regret; tuning to
    // raise it.
    assert!(g.comparisons[0].comparison.claims_lower);
    assert!(!g.comparisons[1].comparison.claims_lower);
}

const SMALL: &str = r#"Sweep(
    name: "small",
    scenarios: ["../paper.ron", "../generated.ron"],
    seeds: List([5, 1, 9, 3, 7, 2]),
    final_rewards: [1.0, 10.0],
    schedules: [
        Schedule(name: "none"),
        Schedule(name: "optimal", along_optimal_route: true),
        Schedule(name: "tuning", steps: [Advise(Pair("start", "west-office"))], only: ["paper"], claim: Higher),
    ],
    record: Speed(episodes: 20),
)"#;

fn merged_bytes(dir: &Path) -> Vec<u8> {
    merge(dir).unwrap().to_json()
}

/// Serial, sharded in three (in any order), and with another thread count:
/// the same merged bytes.
#[test]
fn merges_do_not_depend_on_shards_order_or_threads() {
    let s = sweep("small", SMALL);
    assert_eq!(s.keys().len(), 6 * 2 * (3 + 2));
    let serial = folder("serial");
    let r = run_shard(&s, &serial, Shard::ALL, 1, &|_, _| {}).unwrap();
    assert_eq!((r.keys, r.ran, r.skipped, r.failed), (60, 60, 0, 0));
    let sharded = folder("sharded");
    let mut total = 0;
    for i in [3, 1, 2] {
        total += run_shard(&s, &sharded, Shard::new(i, 3).unwrap(), 2, &|_, _| {})
            .unwrap()
            .ran;
    }
    assert_eq!(total, 60);
    let a = merged_bytes(&serial);
    assert_eq!(a, merged_bytes(&sharded));
    // Records sorted by key.
    let m = merge(&serial).unwrap();
    assert!(m.records.windows(2).all(|w| w[0].key < w[1].key));
    assert_eq!(m.records[0].key.to_string(), "generated seed=1 R=1.0 none");
}

/// A rerun skips the records present; deleting some and rerunning gives
/// the same merge.
#[test]
fn a_rerun_resumes() {
    let s = sweep("small", SMALL).with_seeds(2);
    let dir = folder("resume");
    run_shard(&s, &dir, Shard::ALL, 2, &|_, _| {}).unwrap();
    let before = merged_bytes(&dir);
    let records = dir.join("records");
    let mut files: Vec<_> = std::fs::read_dir(&records)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    for f in files.iter().step_by(3) {
        std::fs::remove_file(f).unwrap();
    }
    let removed = files.iter().step_by(3).count();
    let missing = merge(&dir).unwrap_err();
    match &missing {
        SweepError::Incomplete {
            missing,
            duplicate,
            message,
            ..
        } => {
            assert_eq!((*missing, *duplicate), (removed, 0));
            assert!(message.contains("keys missing"), "{message}");
            assert!(message.contains("seed="), "{message}");
        }
        e => panic!("{e}"),
    }
    let r = run_shard(&s, &dir, Shard::ALL, 2, &|_, _| {}).unwrap();
    assert_eq!((r.ran, r.skipped), (removed, r.keys - removed));
    assert_eq!(merged_bytes(&dir), before);
    let again = run_shard(&s, &dir, Shard::ALL, 2, &|_, _| {}).unwrap();
    assert_eq!(again.ran, 0);
}

/// A record under a second name, a record of another sweep and a file that
/// is no record are all refused by the merge, named.
#[test]
fn merge_refuses_duplicates_strangers_and_junk() {
    let s = sweep("small", SMALL).with_seeds(1);
    let dir = folder("refuse");
    run_shard(&s, &dir, Shard::ALL, 2, &|_, _| {}).unwrap();
    let records = dir.join("records");
    let first = std::fs::read_dir(&records)
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    std::fs::copy(&first, records.join("copy.json")).unwrap();
    match merge(&dir).unwrap_err() {
        SweepError::Incomplete {
            missing: 0,
            duplicate: 1,
            message,
            ..
        } => {
            assert!(message.contains("recorded twice"), "{message}")
        }
        e => panic!("{e}"),
    }
    std::fs::remove_file(records.join("copy.json")).unwrap();
    std::fs::write(records.join("junk.json"), "{\"key\": 1}").unwrap();
    let e = merge(&dir).unwrap_err().to_string();
    assert!(e.contains("junk.json") && e.contains("not a record"), "{e}");
    std::fs::remove_file(records.join("junk.json")).unwrap();
    // A stray temporary file of a killed writer is ignored.
    std::fs::write(records.join(".tmp-1-0-x.json"), "{\"ke").unwrap();
    assert!(merge(&dir).is_ok());
    // Another sweep into the same folder is refused before any run.
    let other = sweep("small", SMALL).with_seeds(2);
    let e = run_shard(&other, &dir, Shard::ALL, 1, &|_, _| {}).unwrap_err();
    assert!(matches!(e, SweepError::OtherSweep { .. }), "{e}");
    assert!(e.to_string().contains("use a new --out folder"), "{e}");
}

/// A scenario that does not load and advice a world refuses are failure
/// records, never lost keys, and the merge reports them.
#[test]
fn failing_runs_are_records_of_their_errors() {
    let s = sweep(
        "fail",
        r#"Sweep(
            name: "fail",
            scenarios: ["../paper.ron", "../no-such.ron"],
            seeds: Range(0, 2),
            schedules: [
                Schedule(name: "none"),
                Schedule(name: "bad", steps: [Advise(Pair("start", "nowhere"))]),
            ],
            record: Speed(episodes: 20),
        )"#,
    );
    let dir = folder("fail");
    let r = run_shard(&s, &dir, Shard::ALL, 2, &|_, _| {}).unwrap();
    assert_eq!((r.ran, r.failed), (8, 6));
    let m = merge(&dir).unwrap();
    assert_eq!((m.runs, m.failed, m.failures.len()), (8, 6, 6));
    let errors: Vec<String> = m
        .failures
        .iter()
        .map(|f| match &f.outcome {
            Outcome::Failed { error } => format!("{} {error}", f.key),
            o => panic!("{o:?}"),
        })
        .collect();
    assert!(
        errors
            .iter()
            .any(|e| e.starts_with("no-such") && e.contains("no-such.ron")),
        "{errors:?}"
    );
    assert!(
        errors.iter().any(|e| e.starts_with("paper")
            && e.contains("nowhere")
            && e.contains("schedule \"bad\"")),
        "{errors:?}"
    );
    // The paper world's "none" runs still summarise; its "bad" has no runs
    // to compare.
    let g = &m.speed[0];
    assert_eq!(g.scenario, "paper");
    assert_eq!(g.conditions.len(), 1);
    assert!(g.comparisons.is_empty());
}

/// Report records: each run's replay report with its seed and R.
#[test]
fn report_records_hold_the_replay_report() {
    let s = sweep(
        "report",
        r#"Sweep(
            name: "report",
            scenarios: ["../paper.ron"],
            seeds: Range(0, 1),
            final_rewards: [1.0, 10.0],
            schedules: [
                Schedule(name: "as-is"),
                Schedule(name: "advice-1-only", steps: [Converge("plain"), Advise(Pair("start", "west-office")), Converge("tuned")]),
            ],
            record: Report,
        )"#,
    );
    let dir = folder("report");
    run_shard(&s, &dir, Shard::ALL, 2, &|_, _| {}).unwrap();
    let m = merge(&dir).unwrap();
    assert_eq!((m.runs, m.failed), (4, 0));
    let as_is = m
        .reports
        .iter()
        .find(|r| r.schedule == "as-is" && r.final_reward == 1.0)
        .unwrap();
    assert_eq!((as_is.runs, as_is.passed), (1, 1));
    // Replacing the timeline drops the expectations on its phases: the
    // report of the new timeline has phases plain and tuned.
    let rec = m
        .records
        .iter()
        .find(|r| r.key.schedule == "advice-1-only")
        .unwrap();
    let Outcome::Report(v) = &rec.outcome else {
        panic!()
    };
    let text = v.to_string();
    assert!(
        text.contains("\"tuned\"") && !text.contains("\"c\""),
        "{text}"
    );
}

/// Bad sweep files: each refused at its place with a hint.
#[test]
fn bad_sweep_files_are_refused_at_their_place() {
    let cases: &[(&str, &str, usize)] = &[
        (
            "Sweep(name: \"x\", scenarios: [], seeds: Range(0, 2), schedules: [Schedule(name: \"a\")])",
            "no scenarios",
            1,
        ),
        (
            "Sweep(name: \"x\",\n scenarios: [\"../paper.ron\"],\n seeds: Range(3, 3),\n schedules: [Schedule(name: \"a\")])",
            "is empty",
            3,
        ),
        (
            "Sweep(name: \"x\", scenarios: [\"../paper.ron\"], seeds: List([1, 2, 1]), schedules: [Schedule(name: \"a\")])",
            "listed twice",
            1,
        ),
        (
            "Sweep(name: \"x\", scenarios: [\"../paper.ron\"], seeds: Range(0, 2),\n final_rewards: [1.0, NaN], schedules: [Schedule(name: \"a\")])",
            "finite number > 0",
            2,
        ),
        (
            "Sweep(name: \"x\", scenarios: [\"../paper.ron\"], seeds: Range(0, 2),\n schedules: [Schedule(name: \"a\"),\n Schedule(name: \"a\")])",
            "given twice",
            2,
        ),
        (
            "Sweep(name: \"x\", scenarios: [\"../paper.ron\"], seeds: Range(0, 2), schedules: [Schedule(name: \"a\")],\n baseline: \"b\")",
            "is not a schedule",
            2,
        ),
        (
            "Sweep(name: \"x\", scenarios: [\"../paper.ron\", \"other/paper.ron\"], seeds: Range(0, 2), schedules: [Schedule(name: \"a\")])",
            "same file name",
            1,
        ),
        (
            "Sweep(name: \"x\", scenarios: [\"../paper.ron\"], seeds: Range(0, 2), schedules: [Schedule(name: \"a\", only: [\"papr\"])])",
            "not a scenario of the sweep",
            1,
        ),
        (
            "Sweep(name: \"x\", scenarios: [\"../paper.ron\"], seeds: Range(0, 2), schedules: [Schedule(name: \"a\", steps: [Converge(\"c\")])])",
            "other than Advise",
            1,
        ),
        (
            "Sweep(name: \"x\", scenarios: [\"../paper.ron\"], seeds: Range(0, 2), schedules: [Schedule(name: \"a\")],\n\n record: Speed(episodes: 10))",
            "more than the window",
            3,
        ),
        (
            "Sweep(name: \"x\", scenarios: [\"../paper.ron\"], seeds: Range(0, 2), schedules: [Schedule(name: \"a\")], record: Speed(epsilon: 1.5))",
            "not a probability",
            1,
        ),
        (
            "Sweep(name: \"x\", scenarios: [\"../paper.ron\"], seeds: Range(0, 2),\n  schedules: [Schedule(nme: \"a\")])",
            "nme",
            2,
        ),
    ];
    for &(text, wanted, line) in cases {
        let path = scenarios().join("sweeps/bad.ron");
        match Sweep::parse(text, &path) {
            Err(e @ SweepError::Invalid { .. }) => {
                let s = e.to_string();
                assert!(s.contains(wanted), "{text}: {s}");
                assert!(s.contains("hint:"), "{text}: {s}");
                let SweepError::Invalid { line: got, .. } = e else {
                    unreachable!()
                };
                assert_eq!(got, line, "{text}: {s}");
            }
            other => panic!("{text}: {other:?}"),
        }
    }
}

/// The shard rule: `--shard I/N` is 1-based.
#[test]
fn shards_are_one_based() {
    assert!(Shard::new(0, 3).is_err());
    assert!(Shard::new(4, 3).is_err());
    assert!(Shard::new(1, 0).is_err());
    assert_eq!(Shard::parse("2/3").unwrap(), Shard::new(2, 3).unwrap());
    assert!(Shard::parse("2").is_err());
    assert!(Shard::parse("a/3").is_err());
    let s = sweep("small", SMALL);
    let per: Vec<usize> = (1..=3)
        .map(|i| {
            s.keys()
                .iter()
                .filter(|k| Shard::new(i, 3).unwrap().owns(k))
                .count()
        })
        .collect();
    assert_eq!(per.iter().sum::<usize>(), 60);
    assert!(per.iter().all(|&n| n > 0), "{per:?}");
}

/// The bundled sweep loads, with the keys the issue names: three worlds,
/// 1000 seeds, R = 1 and 10, three schedules (tuning on the paper world).
#[test]
fn the_bundled_sweep_has_its_keys() {
    let s = Sweep::load(scenarios().join("sweeps/advice-speedup.ron")).unwrap();
    let m = s.manifest();
    assert_eq!(m.seeds.len(), 1000);
    assert_eq!(m.final_rewards, [1.0, 10.0]);
    assert_eq!(s.keys().len(), 1000 * 2 * (3 + 2 + 2));
    assert_eq!(m.baseline, "none");
    assert_eq!(s.with_seeds(20).keys().len(), 20 * 2 * 7);
}
