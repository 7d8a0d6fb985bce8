//! Data-driven: every scenario under `scenarios/` loads, replays, and meets
//! its expectations; bad scenarios fail with located, useful errors.

use std::path::{Path, PathBuf};

use sculpt_scenario::Scenario;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn every_bundled_scenario_holds() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    assert!(files.len() >= 8, "{files:?}");
    for file in files {
        let scenario = Scenario::load(&file).unwrap_or_else(|e| panic!("{e}"));
        let replay = scenario.replay().unwrap_or_else(|e| panic!("{e}"));
        let failed: Vec<_> = replay.verdicts.iter().filter(|v| !v.passed).collect();
        assert!(failed.is_empty(), "{}: {failed:?}", file.display());
        assert!(
            !replay.verdicts.is_empty(),
            "{} checks nothing",
            file.display()
        );
    }
}

/// Writes `text` as a scenario beside the bundled ones (so relative map
/// paths resolve) and loads it.
fn load(name: &str, text: &[u8]) -> String {
    let dir = root().join("target").join("scenario-tests");
    std::fs::create_dir_all(&dir).unwrap();
    // Relative paths in the text are written from `scenarios/`.
    let file = dir.join(name);
    std::fs::write(&file, text).unwrap();
    match Scenario::load(&file) {
        Ok(_) => panic!("{name} should not load"),
        Err(e) => e.to_string(),
    }
}

const GOOD: &str = r#"Scenario(
    name: "t",
    world: Maps(
        layout: (2, 2),
        maps: ["../../scenarios/worlds/paper/map-0.txt", "../../scenarios/worlds/paper/map-1.txt", "../../scenarios/worlds/paper/map-2.txt", "../../scenarios/worlds/paper/map-3.txt"],
        points: Some("../../scenarios/worlds/paper/points.txt"),
    ),
    task: Task(start: "start", target: ViaPoint("target")),
    learning: Learning(gamma: 0.9, probabilities: Known(Deterministic)),
    timeline: [Converge("a"), Advise(Pair("start", "hall-w")), Converge("b")],
    expect: [("b", ReachesTarget)],
)
"#;

#[test]
fn the_template_is_good() {
    let dir = root().join("target").join("scenario-tests");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("good.ron");
    std::fs::write(&file, GOOD).unwrap();
    let s = Scenario::load(&file).unwrap();
    assert!(s.replay().unwrap().passed());
}

#[test]
fn errors_are_located_and_explained() {
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "empty.ron",
            String::new(),
            "empty.ron:1:1: empty scenario file",
        ),
        (
            "truncated.ron",
            GOOD[..GOOD.len() / 2].to_string(),
            "truncated.ron:",
        ),
        (
            "unknown-via.ron",
            GOOD.replace("\"hall-w\")", "\"hall-x\")"),
            "unknown-via.ron:10:52: unknown via-point \"hall-x\", did you mean \"hall-n\" or \"hall-w\" or \"hall-e\"?",
        ),
        (
            "not-applicable.ron",
            GOOD.replace("Pair(\"start\", \"hall-w\")", "Pair(\"start\", \"target\")"),
            "action a^target is not applicable at via-point start",
        ),
        (
            "gamma.ron",
            GOOD.replace("gamma: 0.9", "gamma: 1.5"),
            "gamma.ron:9:24: invalid parameter gamma = 1.5",
        ),
        (
            "nan.ron",
            GOOD.replace("gamma: 0.9", "gamma: NaN"),
            "invalid parameter gamma = NaN",
        ),
        (
            "prob.ron",
            GOOD.replace("Known(Deterministic)", "Known(LengthDecay(per_cell: 1.5))"),
            "invalid parameter per_cell = 1.5",
        ),
        (
            "map.ron",
            GOOD.replace("map-3.txt", "map-9.txt"),
            "map file does not load",
        ),
        (
            "field.ron",
            GOOD.replace("name: \"t\",", "name: \"t\", colour: 3,"),
            "field.ron:2:",
        ),
        (
            "phase.ron",
            GOOD.replace("(\"b\", ReachesTarget)", "(\"z\", ReachesTarget)"),
            "no phase \"z\" in the timeline",
        ),
        (
            "twice.ron",
            GOOD.replace("Converge(\"b\")", "Converge(\"a\")")
                .replace("(\"b\", Reaches", "(\"a\", Reaches"),
            "phase label \"a\" is used twice",
        ),
        (
            "nothing.ron",
            GOOD.replace("ViaPoint(\"target\")", "Nothing"),
            "ReachesTarget, but the task has no target",
        ),
        (
            "layout.ron",
            GOOD.replace("layout: (2, 2)", "layout: (18446744073709551615, 2)"),
            "layout.ron:4:9: the layout is too large",
        ),
        (
            "shared.ron",
            GOOD.replace(
                "points: Some(",
                "via_points: [(\"twin\", 8, 10)], points: Some(",
            ),
            "via-points \"start\" and \"twin\" are both at (8, 10)",
        ),
        (
            "advise-at.ron",
            GOOD.replace(
                "Advise(Pair(\"start\", \"hall-w\"))",
                "Advise(Pair(\"start\", \"target\"))",
            ),
            "advise-at.ron:10:31: action a^target",
        ),
    ];
    for (name, text, expected) in cases {
        let msg = load(name, text.as_bytes());
        assert!(
            msg.contains(expected),
            "{name}: {msg:?} should contain {expected:?}"
        );
        assert!(
            msg.contains(name),
            "{name}: the error names the file: {msg}"
        );
    }
    let binary = load("binary.ron", &[0x53, 0x63, 0xff, 0xfe, 0x00, 0x01]);
    assert!(
        binary.contains("binary.ron:1:3: not UTF-8 text"),
        "{binary}"
    );
    let missing = Scenario::load(root().join("scenarios/does-not-exist.ron"))
        .unwrap_err()
        .to_string();
    assert!(
        missing.contains("does-not-exist.ron:1:1: cannot read the scenario"),
        "{missing}"
    );
}

/// The commented example of `docs/scenarios.md` is a valid scenario that
/// replays.
#[test]
fn the_documented_example_loads_and_replays() {
    let doc = std::fs::read_to_string(root().join("docs/scenarios.md")).unwrap();
    let start = doc.find("```ron\n").expect("a ron block") + "```ron\n".len();
    let end = start + doc[start..].find("```").unwrap();
    let scenario = Scenario::parse(&doc[start..end], &root().join("scenarios/doc-example.ron"))
        .unwrap_or_else(|e| panic!("{e}"));
    let replay = scenario.replay().unwrap();
    assert_eq!(replay.phases.len(), 3);
    for v in &replay.verdicts {
        assert!(v.passed, "{v:?}");
    }
}
