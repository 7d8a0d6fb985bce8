//! Every kind of error, located exactly: a table of (file text with `‸`
//! where the error must point, the expected `file:line:column: message
//! (hint: …)`). `{at}` in the expectation is the marker's `line:column`;
//! the file names are relative to the test folder.

use std::path::{Path, PathBuf};

use sculpt_scenario::{Scenario, ScenarioError};

/// The workspace root, without `..` (errors normalise their paths).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .and_then(Path::parent)
        .unwrap()
        .to_path_buf()
}

fn dir() -> PathBuf {
    let dir = root().join("target").join("scenario-tests");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes a test file whole (a temporary name, then a rename): tests run
/// in parallel and some write the same case file, so a reader must never
/// see one truncated mid-write.
fn write_file(path: impl AsRef<std::path::Path>, bytes: impl AsRef<[u8]>) {
    let path = path.as_ref();
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = path.with_extension(format!("tmp{}-{n}", std::process::id()));
    std::fs::write(&tmp, bytes).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}

const MARK: char = '‸';

/// 1-based line:column (in characters) of the marker.
fn marker(text: &str) -> Option<String> {
    let offset = text.find(MARK)?;
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().unwrap().chars().count() + 1;
    Some(format!("{line}:{column}"))
}

/// Writes `text` (marker removed) as `name` in the test folder and loads
/// it; the error, its folder stripped.
fn error_of(name: &str, text: &str) -> (ScenarioError, String) {
    let file = dir().join(name);
    write_file(&file, text.replace(MARK, ""));
    let e = match Scenario::load(&file) {
        Ok(_) => panic!("{name} should not load"),
        Err(e) => e,
    };
    let shown = e
        .to_string()
        .replace(&format!("{}/", dir().display()), "")
        .replace(&format!("{}/", root().display()), "");
    (e, shown)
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
    rewards: Paper,
    timeline: [Converge("a"), Advise(Pair("start", "hall-w")), Converge("b")],
    expect: [("b", ReachesTarget)],
)
"#;

fn with(replacements: &[(&str, &str)]) -> String {
    let mut text = GOOD.to_string();
    for (from, to) in replacements {
        assert!(text.contains(from), "{from:?} is in the template");
        text = text.replacen(from, to, 1);
    }
    text
}

#[test]
fn the_template_is_good() {
    let file = dir().join("good.ron");
    write_file(&file, GOOD);
    let s = Scenario::load(&file).unwrap();
    assert!(s.replay().unwrap().passed());
}

/// (file name, text with the marker, expected display).
fn cases() -> Vec<(&'static str, String, &'static str)> {
    vec![
        (
            "empty.ron",
            "‸".into(),
            "{file}:{at}: empty scenario file (hint: a scenario is `Scenario(name: ..., world: ..., task: ..., timeline: [...], expect: [...])`)",
        ),
        (
            "unknown-via.ron",
            with(&[(r#""hall-w")"#, r#"‸"hall-x")"#)]),
            r#"{file}:{at}: unknown via-point "hall-x", did you mean "hall-e" or "hall-n" or "hall-s"? (hint: via-points are declared by the world's points file, via_points and auto_linkage)"#,
        ),
        (
            // The advice is named in a comment above the timeline first.
            "comment.ron",
            with(&[
                (
                    "    timeline: [",
                    "    // Advise(Pair(\"start\", \"target\")) is not applicable: see below\n    timeline: [",
                ),
                (
                    r#"Advise(Pair("start", "hall-w"))"#,
                    r#"‸Advise(Pair("start", "target"))"#,
                ),
            ]),
            "{file}:{at}: action a^target is not applicable at via-point start: they share no map region (hint: applicable at start: a^desk, a^copier, a^west-office, a^meeting, a^hall-n, a^hall-w)",
        ),
        (
            // `k:` first appears inside `task:`.
            "k.ron",
            with(&[("rewards: Paper", "rewards: Generic(k: ‸-1.0)")]),
            "{file}:{at}: invalid parameter k = -1: a finite number >= 0",
        ),
        (
            // The label is also a via-point named earlier in the file.
            "twice.ron",
            with(&[
                (
                    r#"Converge("a"), Advise(Pair("start", "hall-w")), Converge("b")"#,
                    r#"Converge("hall-w"), Advise(Pair("start", "hall-w")), Converge(‸"hall-w")"#,
                ),
                (r#"("b", Reaches"#, r#"("hall-w", Reaches"#),
            ]),
            r#"{file}:{at}: phase label "hall-w" is used twice (hint: the first is at {file}:11:25; give each Converge/Explore step its own label)"#,
        ),
        (
            "dup-inline.ron",
            with(&[(
                "points: Some(",
                r#"via_points: [("twin", 8, 11), ‸("twin", 8, 12)], points: Some("#,
            )]),
            r#"{file}:{at}: duplicate via-point name "twin": names must be unique (hint: the first "twin" is declared at {file}:6:22)"#,
        ),
        (
            "dup-points.ron",
            with(&[(
                "points: Some(",
                r#"via_points: [‸("start", 8, 11)], points: Some("#,
            )]),
            r#"{file}:{at}: duplicate via-point name "start": names must be unique (hint: the first "start" is declared at scenarios/worlds/paper/points.txt:6:5)"#,
        ),
        (
            "intermediate.ron",
            with(&[(
                r#"target: ViaPoint("target"))"#,
                r#"target: ViaPoint("target"), intermediate: [("start", "hall-n", -0.1), ("start", "hall-n", ‸NaN)])"#,
            )]),
            "{file}:{at}: the intermediate reward = NaN: expected a finite number (hint: NaN and inf are not allowed)",
        ),
        (
            "intermediate-pair.ron",
            with(&[(
                r#"target: ViaPoint("target"))"#,
                r#"target: ViaPoint("target"), intermediate: [("start", "hall-n", -0.1), ‸("start", "target", -0.1)])"#,
            )]),
            "{file}:{at}: action a^target is not applicable at via-point start: they share no map region (hint: applicable at start: a^desk, a^copier, a^west-office, a^meeting, a^hall-n, a^hall-w)",
        ),
        (
            "gamma.ron",
            with(&[("gamma: 0.9", "gamma: ‸1.5")]),
            "{file}:{at}: invalid parameter gamma = 1.5: a number strictly between 0 and 1",
        ),
        (
            "per-cell.ron",
            with(&[("Known(Deterministic)", "Known(LengthDecay(per_cell: ‸1.5))")]),
            "{file}:{at}: invalid parameter per_cell = 1.5: a probability in (0, 1]",
        ),
        (
            "map.ron",
            with(&[(
                r#""../../scenarios/worlds/paper/map-3.txt""#,
                r#"‸"../../scenarios/worlds/paper/map-9.txt""#,
            )]),
            "{file}:{at}: map file scenarios/worlds/paper/map-9.txt does not load",
        ),
        (
            "phase.ron",
            with(&[(r#"("b", ReachesTarget)"#, r#"(‸"z", ReachesTarget)"#)]),
            r#"{file}:{at}: no phase "z" in the timeline (hint: the phases are the labels of Converge and Explore steps: a, b)"#,
        ),
        (
            "nothing.ron",
            with(&[
                (r#"ViaPoint("target")"#, "Nothing"),
                ("ReachesTarget", "‸ReachesTarget"),
            ]),
            "{file}:{at}: ReachesTarget, but the task has no target (hint: use Loops or GreedyPath for a patrol task)",
        ),
        (
            "layout.ron",
            with(&[("layout: (2, 2)", "layout: ‸(18446744073709551615, 2)")]),
            "{file}:{at}: the layout (18446744073709551615, 2) of 50×50 maps is too large (hint: layout is (maps down, maps across))",
        ),
        (
            "shared.ron",
            with(&[(
                "points: Some(",
                r#"via_points: [‸("twin", 8, 10)], points: Some("#,
            )]),
            r#"{file}:{at}: via-points "start" and "twin" are both at (8, 10): give each via-point its own cell (hint: "start" is declared at scenarios/worlds/paper/points.txt:6:5)"#,
        ),
        (
            "negative-r.ron",
            with(&[(
                r#"target: ViaPoint("target"))"#,
                r#"target: ViaPoint("target"), final_reward: ‸-1.0)"#,
            )]),
            "{file}:{at}: final_reward = -1: a task that reaches a target needs a final reward > 0 (hint: the bounds that keep advice loop-free assume R > 0; the default is 1)",
        ),
        (
            "zero-r.ron",
            with(&[(
                r#"target: ViaPoint("target"))"#,
                r#"target: ViaPoint("target"), final_reward: ‸0.0)"#,
            )]),
            "{file}:{at}: final_reward = 0: a task that reaches a target needs a final reward > 0 (hint: the bounds that keep advice loop-free assume R > 0; the default is 1)",
        ),
        (
            "same.ron",
            with(&[(r#"ViaPoint("target")"#, r#"ViaPoint(‸"start")"#)]),
            r#"{file}:{at}: the target "start" is the start: the task would be over before it begins (hint: pick a target other than the start (or Nothing for a patrol task))"#,
        ),
        (
            "empty-timeline.ron",
            with(&[
                (
                    r#"timeline: [Converge("a"), Advise(Pair("start", "hall-w")), Converge("b")]"#,
                    "timeline: ‸[]",
                ),
                (r#"expect: [("b", ReachesTarget)],"#, ""),
            ]),
            "{file}:{at}: the timeline is empty: nothing would be learnt or checked (hint: add at least one labelled step, e.g. timeline: [Converge(\"final\")])",
        ),
        (
            "no-timeline.ron",
            with(&[
                ("Scenario(", "‸Scenario("),
                (
                    r#"    timeline: [Converge("a"), Advise(Pair("start", "hall-w")), Converge("b")],"#,
                    "",
                ),
                (r#"expect: [("b", ReachesTarget)],"#, ""),
            ]),
            "{file}:{at}: the timeline is empty: nothing would be learnt or checked (hint: add at least one labelled step, e.g. timeline: [Converge(\"final\")])",
        ),
        (
            "explore.ron",
            with(&[(r#"Converge("b")"#, r#"‸Explore(10, "b")"#)]),
            "{file}:{at}: Explore needs P learnt, but the scenario states P (hint: use learning: Learning(probabilities: Learnt(model: ...)), or Converge)",
        ),
        (
            "feature-known.ron",
            with(&[(r#"ViaPoint("target")"#, r#"‸Feature("poster")"#)]),
            "{file}:{at}: a feature target is found by exploration, but the timeline has no Explore step (hint: add Explore(EPISODES, \"label\") to the timeline)",
        ),
        (
            "feature-unknown.ron",
            with(&[(r#"ViaPoint("target")"#, r#"Feature(‸"nope")"#)]),
            r#"{file}:{at}: unknown feature "nope": known features are poster, extinguisher, plant (hint: features are declared by the world's points file and features)"#,
        ),
        (
            "greedy.ron",
            with(&[(
                r#"("b", ReachesTarget)"#,
                r#"("b", GreedyPath(["start", "hall-w", ‸"hall-q"]))"#,
            )]),
            r#"{file}:{at}: unknown via-point "hall-q", did you mean "hall-e" or "hall-n" or "hall-s"? (hint: via-points are declared by the world's points file, via_points and auto_linkage)"#,
        ),
        (
            "epsilon.ron",
            with(&[
                (
                    "probabilities: Known(Deterministic)",
                    "probabilities: Learnt(model: Deterministic, epsilon: ‸1.5)",
                ),
                (r#"Converge("b")"#, r#"Explore(10, "b")"#),
            ]),
            "{file}:{at}: epsilon = 1.5: expected a probability in [0, 1] (hint: the chance of a random action in an exploration step)",
        ),
        (
            "sweeps-per-step.ron",
            with(&[
                (
                    "probabilities: Known(Deterministic)",
                    "probabilities: Learnt(model: Deterministic, sweeps_per_step: ‸0)",
                ),
                (r#"Converge("b")"#, r#"Explore(10, "b")"#),
            ]),
            "{file}:{at}: sweeps_per_step = 0: expected an integer >= 1",
        ),
        (
            "speedup-learnt.ron",
            with(&[
                (
                    "probabilities: Known(Deterministic)",
                    "probabilities: Learnt(model: Deterministic)",
                ),
                (r#"Converge("b")"#, r#"Explore(10, "b")"#),
                ("ReachesTarget", "‸SpeedupAtLeast(1.5)"),
            ]),
            "{file}:{at}: SpeedupAtLeast measures sweeps with P known, but the scenario learns P (hint: use learning: Learning(probabilities: Known(...)))",
        ),
        (
            "radius.ron",
            with(&[("points: Some(", "sensing_radius: ‸inf, points: Some(")]),
            "{file}:{at}: sensing_radius = inf: expected a finite number (hint: NaN and inf are not allowed)",
        ),
        (
            "obstacle.ron",
            with(&[(
                "points: Some(",
                r#"via_points: [‸("wall", 0, 0)], points: Some("#,
            )]),
            r#"{file}:{at}: via-point "wall" at (0, 0) lies on an obstacle: move it to a free cell (hint: cells are (row, col) in the whole world, (0, 0) at the top left)"#,
        ),
        (
            "name.ron",
            with(&[(
                "points: Some(",
                r#"via_points: [‸("two words", 8, 11)], points: Some("#,
            )]),
            r#"{file}:{at}: invalid via-point name "two words": use letters, digits, '_' and '-' (hint: a name is ASCII letters, digits, '_' and '-', with no spaces)"#,
        ),
        (
            // An integer out of range names its field.
            "max-sweeps.ron",
            with(&[("gamma: 0.9,", "gamma: 0.9, max_sweeps: ‸-3,")]),
            "{file}:{at}: learning.max_sweeps: Integer is out of bounds (hint: counts and cells are whole numbers from 0 up)",
        ),
    ]
}

#[test]
fn every_error_points_at_its_value() {
    let mut wrong = Vec::new();
    for (name, text, expected) in cases() {
        let at = marker(&text).unwrap_or_else(|| panic!("{name}: no marker"));
        let want = expected.replace("{file}", name).replace("{at}", &at);
        let (e, shown) = error_of(name, &text);
        assert!(e.location().is_some(), "{name}: located");
        if shown != want {
            wrong.push(format!("{name}:\n   got {shown}\n  want {want}"));
        }
    }
    assert!(wrong.is_empty(), "\n{}", wrong.join("\n"));
}

/// Errors in a points file point into the points file.
#[test]
fn points_file_errors_point_into_it() {
    let points = |name: &str, text: &str| {
        write_file(dir().join(name), text.replace(MARK, ""));
        with(&[("../../scenarios/worlds/paper/points.txt", name)])
    };
    let base = std::fs::read_to_string(root().join("scenarios/worlds/paper/points.txt")).unwrap();
    for (name, text, expected) in [
        (
            "bad-points.txt",
            format!("{base}‸via lonely 3\n"),
            "{file}:{at}: expected 4 fields `via NAME ROW COL`, found 3 (hint: each line is `via NAME ROW COL` or `feature NAME ROW COL`; `#` starts a comment)",
        ),
        (
            "dup-points.txt",
            format!("{base}  # the same name again, for a twin cell\n  via ‸desk 8 11\n"),
            "{file}:{at}: duplicate via-point name \"desk\": names must be unique (hint: the first \"desk\" is declared at {file}:7:5)",
        ),
    ] {
        let scenario = points(name, &text);
        let at = marker(&text).unwrap();
        let (e, shown) = error_of(&name.replace(".txt", ".ron"), &scenario);
        assert!(e.location().is_some());
        assert_eq!(shown, expected.replace("{file}", name).replace("{at}", &at));
    }
}

/// Syntax errors are located where the parser stopped.
#[test]
fn syntax_errors_are_located() {
    for (name, text, starts) in [
        (
            "truncated.ron",
            GOOD[..GOOD.len() / 2].to_string(),
            "truncated.ron:",
        ),
        (
            "field.ron",
            with(&[("name: \"t\",", "name: \"t\", colour: 3,")]),
            "field.ron:2:",
        ),
        (
            "nowhere.ron",
            "Scenario(name: \"x\",\n  world: Nowhere,\n)".to_string(),
            "nowhere.ron:2:",
        ),
    ] {
        let (e, shown) = error_of(name, &text);
        assert!(matches!(e, ScenarioError::Syntax { .. }), "{name}: {e:?}");
        assert!(shown.starts_with(starts), "{name}: {shown}");
    }
}

/// A missing file, a folder and a binary file read differently; none is
/// dressed up as a place in the file except the binary file's first bad
/// byte.
#[test]
fn io_errors_say_what_is_wrong() {
    let missing = Scenario::load(root().join("scenarios/x/../does-not-exist.ron")).unwrap_err();
    assert!(matches!(missing, ScenarioError::Missing { .. }));
    assert_eq!(
        missing.to_string(),
        format!(
            "{}/scenarios/does-not-exist.ron: no such scenario file (hint: paths are relative to the current folder)",
            root().display()
        )
    );
    let folder = Scenario::load(root().join("scenarios")).unwrap_err();
    assert!(matches!(folder, ScenarioError::NotAFile { .. }));
    assert!(
        folder.to_string().ends_with(
            "scenarios: is a folder, not a scenario file (hint: name a .ron file in it)"
        ),
        "{folder}"
    );
    let file = dir().join("binary.ron");
    write_file(&file, [0x53, 0x63, 0xff, 0xfe, 0x00, 0x01]);
    let binary = Scenario::load(&file).unwrap_err().to_string();
    assert!(binary.ends_with("binary.ron:1:3: not UTF-8 text (invalid byte at offset 2): is this a binary file? (hint: a scenario is a RON text file, `Scenario(...)`)"), "{binary}");
}

/// A map that does not load keeps its loader's error as the source.
#[test]
fn causes_are_kept() {
    let (e, _) = error_of("map-cause.ron", &with(&[("map-3.txt", "map-9.txt")]));
    let source = std::error::Error::source(&e).expect("the loader's error");
    assert!(source.to_string().contains("map-9.txt"), "{source}");
}

/// Advice the learner refuses while replaying is reported at its step, by
/// via-point names.
#[test]
fn refused_advice_names_its_via_points() {
    write_file(dir().join("walled.txt"), "...#...\n...#...\n...#...\n");
    let text = r#"Scenario(
    name: "walled",
    world: Maps(layout: (1, 1), maps: ["walled.txt"],
        via_points: [("a", 0, 0), ("c", 2, 1), ("b", 0, 6)]),
    task: Task(start: "a", target: ViaPoint("c")),
    timeline: [Converge("before"), ‸Advise(State("b")), Converge("after")],
    expect: [("after", ReachesTarget)],
)"#;
    let file = dir().join("no-path.ron");
    write_file(&file, text.replace(MARK, ""));
    let scenario = Scenario::load(&file).unwrap();
    let Err(e) = scenario.replay() else {
        panic!("the advice is refused")
    };
    let shown = e.to_string().replace(&format!("{}/", dir().display()), "");
    assert_eq!(
        shown,
        format!(
            "no-path.ron:{}: via-point b cannot be reached from a: there is no path to recommend (hint: advise a via-point the agent can reach from where it is (StateFrom names where that is))",
            marker(text).unwrap()
        )
    );
}

/// `cargo xtask check` refuses a scenario without expectations, at its
/// (empty) `expect` list, or at the scenario when it has none.
#[test]
fn a_scenario_that_checks_nothing_is_refused_where_asked() {
    for (name, text) in [
        (
            "expect-empty.ron",
            with(&[(r#"expect: [("b", ReachesTarget)]"#, "expect: ‸[]")]),
        ),
        (
            "expect-none.ron",
            with(&[
                ("Scenario(", "‸Scenario("),
                (r#"expect: [("b", ReachesTarget)],"#, ""),
            ]),
        ),
    ] {
        let file = dir().join(name);
        write_file(&file, text.replace(MARK, ""));
        let scenario = Scenario::load(&file).unwrap();
        let shown = scenario
            .require_expectations()
            .unwrap_err()
            .to_string()
            .replace(&format!("{}/", dir().display()), "");
        assert_eq!(
            shown,
            format!(
                "{name}:{}: the scenario has no expectations: a replay would check nothing (hint: add expect: [(\"PHASE\", ReachesTarget), ...] naming a Converge or Explore label)",
                marker(&text).unwrap()
            )
        );
    }
}

/// The work limit: a world over `world.max_memory_gb` is refused before it
/// is built, at the world section, with the estimate; a bad limit is
/// refused at its value.
#[test]
fn the_work_limit_is_configurable_and_located() {
    let small = with(&[(
        "        points: Some(\"../../scenarios/worlds/paper/points.txt\"),\n",
        "        points: Some(\"../../scenarios/worlds/paper/points.txt\"),\n        max_memory_gb: Some(0.0001),\n",
    )]);
    let (e, shown) = error_of("tight-limit.ron", &small);
    assert!(e.location().is_some(), "{shown}");
    assert!(
        shown.starts_with(
            "tight-limit.ron:3:12: the world is too large to build: 4 maps, 22 via-points"
        ),
        "{shown}"
    );
    assert!(
        shown.contains("against a limit of 0.0 GB") && shown.contains("raise world.max_memory_gb"),
        "{shown}"
    );
    let bad = with(&[(
        "        points: Some(\"../../scenarios/worlds/paper/points.txt\"),\n",
        "        points: Some(\"../../scenarios/worlds/paper/points.txt\"),\n        max_memory_gb: Some(-1.0),\n",
    )]);
    let (_, shown) = error_of("bad-limit.ron", &bad);
    assert!(
        shown.starts_with("bad-limit.ron:7:24: max_memory_gb = -1"),
        "{shown}"
    );
    // A generous limit loads.
    let file = dir().join("generous-limit.ron");
    write_file(&file, small.replace("Some(0.0001)", "Some(1.0)"));
    Scenario::load(&file).unwrap();
}

/// A small `Grid` world scenario: the whole map inline, no file.
const GRID: &str = r#"Scenario(
    name: "g",
    world: Grid(
        rows: [
            "......",
            "..##..",
            "......",
        ],
        map_size: (3, 3),
        via_points: [("a", 0, 0), ("m", 0, 2), ("b", 2, 5)],
    ),
    task: Task(start: "a", target: ViaPoint("b")),
    timeline: [Converge("done")],
    expect: [("done", ReachesTarget)],
)
"#;

/// The error of `text` (marker removed) parsed as an upload called `name`.
fn uploaded_error(name: &str, text: &str) -> String {
    match Scenario::parse_uploaded(&text.replace(MARK, ""), name) {
        Ok(_) => panic!("{name} should not load"),
        Err(e) => {
            assert!(e.location().is_some(), "{name}: located");
            e.to_string()
        }
    }
}

#[test]
fn a_grid_world_loads_from_its_text_alone() {
    let s = Scenario::parse_uploaded(GRID, "g.ron").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.world().tiling().len(), 2, "3×6 cells in 3×3 maps");
    assert!(s.world().via_points()[1].is_linkage());
    assert!(s.replay().unwrap().passed());
}

/// A bad row is refused at the row, naming what is wrong.
#[test]
fn grid_rows_are_checked_at_the_row() {
    let grid = |from: &str, to: &str| {
        assert!(GRID.contains(from), "{from:?}");
        GRID.replacen(from, to, 1)
    };
    for (name, text, expected) in [
        (
            "ragged.ron",
            grid(r#""..##..","#, r#"‸"..##...","#),
            "{file}:{at}: row 1 has 7 cells, but row 0 has 6: every row has as many (hint: a row is one character per cell: '#' an obstacle, '.' free)",
        ),
        (
            "char.ron",
            grid(r#""..##..","#, r#"‸"..#x..","#),
            "{file}:{at}: row 1 has 'x' at column 4: expected '#' or '.' (hint: a row is one character per cell: '#' an obstacle, '.' free)",
        ),
        (
            "no-rows.ron",
            grid(
                "rows: [\n            \"......\",\n            \"..##..\",\n            \"......\",\n        ],",
                "rows: ‸[],",
            ),
            "{file}:{at}: no rows: the grid is empty (hint: a row is one character per cell: '#' an obstacle, '.' free)",
        ),
        (
            "grid-map-size.ron",
            grid("map_size: (3, 3)", "map_size: ‸(0, 3)"),
            "{file}:{at}: map_size (0, 3): rows must be 1 to 1000 cells (hint: map_size is (rows, columns) of each map; the paper's maps are (50, 50))",
        ),
        (
            "grid-memory.ron",
            grid(
                "map_size: (3, 3)",
                "map_size: (3, 3), max_memory_gb: ‸Some(100.0)",
            ),
            "{file}:{at}: max_memory_gb = 100: an uploaded scenario cannot raise the work limit above the server's 8.6 GB (hint: leave max_memory_gb out, or run the scenario from a file with cargo xtask run)",
        ),
        (
            "grid-obstacle.ron",
            grid(r#"("b", 2, 5)"#, r#"‸("b", 1, 2)"#),
            r#"{file}:{at}: via-point "b" at (1, 2) lies on an obstacle: move it to a free cell (hint: cells are (row, col) in the whole world, (0, 0) at the top left)"#,
        ),
    ] {
        let at = marker(&text).unwrap_or_else(|| panic!("{name}: no marker"));
        let want = expected.replace("{file}", name).replace("{at}", &at);
        assert_eq!(uploaded_error(name, &text), want, "{name}");
    }
}

/// An uploaded scenario names no file: each kind of file name is refused
/// at the name, before anything is read.
#[test]
fn an_uploaded_scenario_cannot_name_files() {
    let refused = "an uploaded scenario cannot name files: the advisor never reads a path given by a client (hint: embed the map as world: Grid(rows: [...], ...) — the advisor's Save writes such scenarios)";
    let points = r#"points: Some(‸"../../scenarios/worlds/paper/points.txt")"#;
    for (name, text) in [
        (
            "maps.ron",
            with(&[(
                r#"maps: ["../../scenarios/worlds/paper/map-0.txt""#,
                r#"maps: [‸"../../scenarios/worlds/paper/map-0.txt""#,
            )]),
        ),
        (
            // No map files: the points file is still refused, at its name.
            "points.ron",
            with(&[
                (
                    r#"maps: ["../../scenarios/worlds/paper/map-0.txt", "../../scenarios/worlds/paper/map-1.txt", "../../scenarios/worlds/paper/map-2.txt", "../../scenarios/worlds/paper/map-3.txt"],"#,
                    "maps: [],",
                ),
                (
                    r#"points: Some("../../scenarios/worlds/paper/points.txt")"#,
                    points,
                ),
            ]),
        ),
        (
            "split.ron",
            GOOD.replacen(
                r#"Maps(
        layout: (2, 2),
        maps: ["../../scenarios/worlds/paper/map-0.txt", "../../scenarios/worlds/paper/map-1.txt", "../../scenarios/worlds/paper/map-2.txt", "../../scenarios/worlds/paper/map-3.txt"],"#,
                "Split(\n        map: ‸\"../../scenarios/maps/turtlebot3_world/map.yaml\",",
                1,
            ),
        ),
    ] {
        let at = marker(&text).unwrap_or_else(|| panic!("{name}: no marker"));
        assert_eq!(
            uploaded_error(name, &text),
            format!("{name}:{at}: {refused}"),
            "{name}"
        );
        // The same text, read from a file, may name files.
        if name == "maps.ron" {
            let file = dir().join(name);
            write_file(&file, text.replace(MARK, ""));
            Scenario::load(&file).unwrap();
        }
    }
}

/// Every located error of the table has a typed kind, and the kinds are
/// the ones a program would branch on (a sample of every kind).
#[test]
fn every_error_has_its_kind() {
    use sculpt_scenario::Problem as P;
    let kind = |name: &str| -> Option<P> {
        let (_, text, _) = cases().into_iter().find(|(n, _, _)| *n == name)?;
        let (e, _) = error_of(name, &text);
        e.problem().cloned()
    };
    let via = sculpt_topo::ItemKind::ViaPoint;
    assert_eq!(
        kind("unknown-via.ron"),
        Some(P::UnknownName {
            kind: via,
            name: "hall-x".into(),
            closest: vec!["hall-e".into(), "hall-n".into(), "hall-s".into()],
        })
    );
    assert!(matches!(
        kind("feature-unknown.ron"),
        Some(P::UnknownName {
            kind: sculpt_topo::ItemKind::Feature,
            ..
        })
    ));
    assert!(matches!(kind("phase.ron"), Some(P::UnknownPhase { .. })));
    for (name, want) in [
        ("empty.ron", P::Missing),
        ("empty-timeline.ron", P::Missing),
        ("gamma.ron", P::OutOfRange),
        ("epsilon.ron", P::OutOfRange),
        ("negative-r.ron", P::OutOfRange),
        ("twice.ron", P::Duplicate),
        ("dup-inline.ron", P::Duplicate),
        ("shared.ron", P::Duplicate),
        ("obstacle.ron", P::BadPoint),
        ("name.ron", P::BadPoint),
        ("same.ron", P::Conflict),
        ("explore.ron", P::Conflict),
        ("speedup-learnt.ron", P::Conflict),
        ("map.ron", P::Load),
    ] {
        assert_eq!(kind(name).as_ref(), Some(&want), "{name}");
    }
    let pair = kind("intermediate-pair.ron");
    assert!(
        matches!(&pair, Some(P::NotApplicable { applicable, .. }) if !applicable.is_empty()),
        "{pair:?}"
    );
}
