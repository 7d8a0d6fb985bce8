//! Pins for the survivors of the mutation run over sculpt-scenario
//! (`docs/mutants.md`, section "sculpt-scenario"): each test asserts a
//! behaviour no older test pinned, with the expected value written out.

use std::path::{Path, PathBuf};

use sculpt_advice::StateId;
use sculpt_scenario::{Check, Expectation, Problem, Replayer, Scenario, Step};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .and_then(Path::parent)
        .unwrap()
        .to_path_buf()
}

fn load(name: &str) -> Scenario {
    Scenario::load(root().join("scenarios").join(name)).unwrap_or_else(|e| panic!("{e}"))
}

fn id(s: &Scenario, name: &str) -> StateId {
    StateId(s.world().via_point_id(name).unwrap().0)
}

fn names(s: &Scenario, states: &[StateId]) -> Vec<String> {
    states
        .iter()
        .map(|&x| s.state_name(x).to_string())
        .collect()
}

/// `naive-loop.ron`'s last phase loops back to the start and never reaches
/// the target; `paper.ron`'s first phase reaches it without a loop.
#[test]
fn phases_say_whether_they_loop_and_reach_the_target() {
    let naive = load("naive-loop.ron").replay().unwrap();
    let last = naive.phases.last().unwrap();
    assert_eq!(last.label, "naive");
    assert!(!last.loop_free());
    assert!(!last.reached_target());
    let paper = load("paper.ron").replay().unwrap();
    assert_eq!(paper.phases[0].label, "a");
    assert!(paper.phases[0].loop_free());
    assert!(paper.phases[0].reached_target());
}

/// One verdict per expectation, in the file's order, each with its phase,
/// and its English `PHASE: CHECK: OBSERVED`.
#[test]
fn verdicts_follow_the_expectations_and_print_in_words() {
    let s = load("naive-loop.ron");
    let replay = s.replay().unwrap();
    let phases: Vec<&str> = replay.verdicts.iter().map(|v| v.phase.as_str()).collect();
    assert_eq!(phases, ["a", "naive", "naive"]);
    let text: Vec<String> = replay.verdicts.iter().map(|v| v.to_string()).collect();
    assert_eq!(
        text,
        [
            "a: greedy path start → hall-n → hall-e → target: start → hall-n → hall-e → target (reaches the target)",
            "naive: the greedy path loops: start → west-office → hall-w (loops back to start)",
            "naive: greedy path start → west-office → hall-w: start → west-office → hall-w (loops back to start)",
        ]
    );
    assert!(replay.passed());
}

/// `naive-loop.ron` with expectations its last phase fails: the replay
/// and its JSON report have not passed; without expectations the report
/// has not passed either (nothing was checked), with them all holding it
/// has.
#[test]
fn a_failed_or_missing_expectation_is_not_a_pass() {
    let s = load("naive-loop.ron");
    let held = s.replay().unwrap();
    assert!(s.to_json(&held).passed);
    let failing = [
        Expectation {
            phase: "a".into(),
            check: Check::ReachesTarget,
        },
        Expectation {
            phase: "naive".into(),
            check: Check::ReachesTarget,
        },
        Expectation {
            phase: "naive".into(),
            check: Check::LoopFree,
        },
        Expectation {
            phase: "naive".into(),
            check: Check::Avoids(id(&s, "west-office")),
        },
    ];
    let failed = s.with_timeline(s.timeline(), &failing).unwrap();
    let replay = failed.replay().unwrap();
    let passed: Vec<bool> = replay.verdicts.iter().map(|v| v.passed).collect();
    assert_eq!(passed, [true, false, false, false]);
    assert!(!replay.passed());
    assert!(!failed.to_json(&replay).passed);
    let unchecked = s.with_timeline(s.timeline(), &[]).unwrap();
    let replay = unchecked.replay().unwrap();
    assert!(replay.verdicts.is_empty());
    assert!(replay.passed(), "all of no verdicts held");
    assert!(!unchecked.to_json(&replay).passed);
}

/// A via-point target is reported as itself.
#[test]
fn a_via_point_target_is_reported_by_name() {
    let s = load("paper.ron");
    let report = s.to_json(&s.replay().unwrap());
    assert_eq!(
        serde_json::to_value(&report.target).unwrap(),
        serde_json::json!({"kind": "via_point", "name": "target", "via_points": ["target"]})
    );
}

/// States by name, joined by arrows.
#[test]
fn names_join_states_with_arrows() {
    let s = load("paper.ron");
    let path = [id(&s, "start"), id(&s, "hall-n"), id(&s, "target")];
    assert_eq!(s.names(&path), "start → hall-n → target");
    assert_eq!(s.names(&[]), "");
}

/// A pair that is not applicable lists the actions that are, by name.
#[test]
fn a_refused_pair_lists_the_applicable_actions() {
    let path = root().join("scenarios/paper.ron");
    let text = std::fs::read_to_string(&path).unwrap().replacen(
        r#"target: ViaPoint("target"))"#,
        r#"target: ViaPoint("target"), intermediate: [("start", "target", -0.1)])"#,
        1,
    );
    let e = Scenario::parse(&text, &path).unwrap_err();
    assert_eq!(
        e.problem(),
        Some(&Problem::NotApplicable {
            state: "start".into(),
            action: "target".into(),
            applicable: [
                "desk",
                "copier",
                "west-office",
                "meeting",
                "hall-n",
                "hall-w"
            ]
            .map(String::from)
            .to_vec(),
        })
    );
}

/// `.. ` above the root stays at the root: `/../x` is `/x`.
#[test]
fn a_parent_of_the_root_is_the_root() {
    let e = Scenario::load("/../sculpt-no-such-scenario.ron").unwrap_err();
    assert_eq!(
        e.to_string(),
        "/sculpt-no-such-scenario.ron: no such scenario file (hint: paths are relative to the current folder)"
    );
}

/// The looping states of a phase: those with `V > 0` whose greedy path
/// loops. In `naive-loop.ron`'s last phase the start, the west office and
/// the west hall are on the loop; the target, a goal, is not listed.
#[test]
fn looping_states_are_those_with_value_on_a_loop() {
    let s = load("naive-loop.ron");
    let replay = s.replay().unwrap();
    let last = replay.phases.last().unwrap();
    let from = names(&s, &last.looping_from);
    for on_loop in ["start", "west-office", "hall-w"] {
        assert!(from.iter().any(|n| n == on_loop), "{on_loop}: {from:?}");
    }
    assert!(!from.iter().any(|n| n == "target"), "{from:?}");
    assert!(!replay.phases[0].looping_from.iter().any(|_| true));
}

/// A closed room of two via-points behind a wall: no reward reaches them,
/// so `V = 0` there, and their greedy path loops (`x → y → x`, ties to the
/// first action). They are not "looping from a state with V > 0".
#[test]
fn states_without_value_are_not_looping_states() {
    let text = r#"Scenario(
    name: "room",
    world: Grid(
        rows: ["...#..", "...#..", "...#.."],
        map_size: (3, 3),
        via_points: [("a", 0, 0), ("b", 2, 0), ("x", 0, 5), ("y", 2, 5)],
    ),
    task: Task(start: "a", target: ViaPoint("b")),
    timeline: [Converge("done")],
    expect: [("done", LoopFree), ("done", ReachesTarget)],
)"#;
    let s = Scenario::parse_uploaded(text, "room.ron").unwrap_or_else(|e| panic!("{e}"));
    let mut r = Replayer::new(&s).unwrap();
    let phase = r.step(&Step::Converge("done".into())).unwrap().unwrap();
    let x = id(&s, "x");
    assert_eq!(r.learner().v(x), 0.0);
    let path = r.learner().greedy_path(x);
    assert_eq!(names(&s, &path.states), ["x", "y"]);
    assert_eq!(path.end, sculpt_learn::PathEnd::Loop(x));
    assert!(phase.looping_from.is_empty(), "{:?}", phase.looping_from);
    let replay = s.replay().unwrap();
    assert_eq!(
        replay.verdicts[0].to_string(),
        "done: loop-free from every state with V > 0: no loop"
    );
    assert!(replay.passed(), "{:?}", replay.verdicts);
}

/// `take_history` hands the history over and leaves none behind.
#[test]
fn taking_the_history_empties_it() {
    let s = load("paper.ron");
    let mut r = Replayer::new(&s).unwrap();
    for step in s.timeline() {
        r.step(step).unwrap();
    }
    let history = r.learner().history().to_vec();
    assert!(!history.is_empty());
    assert_eq!(r.take_history(), history);
    assert!(r.learner().history().is_empty());
}

/// With `keep_phases(false)` a step still returns its phase but does not
/// keep it; turned back on, the next is kept.
#[test]
fn phases_are_kept_only_when_asked() {
    let s = load("paper.ron");
    let mut r = Replayer::new(&s).unwrap();
    r.keep_phases(false);
    let first = r.step(&Step::Converge("first".into())).unwrap().unwrap();
    assert_eq!(first.label, "first");
    assert!(r.phases().is_empty());
    r.keep_phases(true);
    r.step(&Step::Converge("second".into())).unwrap();
    let labels: Vec<&str> = r.phases().iter().map(|p| p.label.as_str()).collect();
    assert_eq!(labels, ["second"]);
}

/// `SpeedupAtLeast` observes the sweeps to the criterion without and with
/// the advice (those of `Scenario::speedup`) and their ratio, and holds
/// from that ratio down, not above it. In `pbrs.ron` the shaping advice
/// slows learning down: 3 sweeps without it, 37 with it (the run's
/// numbers), a ratio of 3/37, neither `3 % 37` nor `3 · 37`.
#[test]
fn the_speed_up_is_the_ratio_of_the_sweeps() {
    let s = load("pbrs.ron");
    let (plain, advised) = s.speedup().unwrap();
    assert_eq!((plain.to_criterion, advised.to_criterion), (3, 37));
    let ratio = 3.0 / 37.0;
    let at = |x: f64| Expectation {
        phase: "shaped".into(),
        check: Check::SpeedupAtLeast(x),
    };
    let checked = s
        .with_timeline(s.timeline(), &[at(ratio), at(ratio * 1.001)])
        .unwrap();
    let verdicts = checked.replay().unwrap().verdicts;
    assert_eq!(
        verdicts[0].observed,
        sculpt_scenario::Observed::Speedup {
            without: 3,
            with: 37,
            ratio
        }
    );
    assert!(verdicts[0].passed);
    assert!(!verdicts[1].passed);
}

/// Unbounded user rewards leave the bounds: `WithinBounds` on
/// `naive-loop.ron`'s last phase fails and lists the two advised pairs,
/// each with its user reward outside its bounds.
#[test]
fn pairs_outside_their_bounds_are_listed() {
    let s = load("naive-loop.ron");
    let within = Expectation {
        phase: "naive".into(),
        check: Check::WithinBounds,
    };
    let checked = s.with_timeline(s.timeline(), &[within]).unwrap();
    let verdict = &checked.replay().unwrap().verdicts[0];
    assert!(!verdict.passed);
    let sculpt_scenario::Observed::Bounds { outside } = &verdict.observed else {
        panic!("{:?}", verdict.observed)
    };
    let pairs: Vec<(&str, &str)> = outside
        .iter()
        .map(|o| (o.state.as_str(), o.action.as_str()))
        .collect();
    for advised in [("start", "west-office"), ("hall-w", "start")] {
        assert!(pairs.contains(&advised), "{advised:?}: {pairs:?}");
    }
    for o in outside {
        assert!(
            o.user_reward > o.upper_bound || o.user_reward < o.lower_bound,
            "{o:?}"
        );
    }
}

/// A 3×6 grid scenario of one map, `world_extra` added to its world section and
/// `learning` as its learning section.
fn strip(world_extra: &str, learning: &str) -> String {
    format!(
        r#"Scenario(
    name: "strip",
    world: Grid(rows: ["......", "......", "......"], map_size: (3, 6), via_points: [("a", 1, 0), ("b", 1, 5)]{world_extra}),
    task: Task(start: "a", target: ViaPoint("b")),
    learning: {learning},
    timeline: [Explore(1, "e")],
    expect: [("e", ReachesTarget)],
)"#
    )
}

fn learnt_with_prior(prior: &str) -> String {
    strip(
        "",
        &format!("Learning(probabilities: Learnt(model: Deterministic, prior: {prior}))"),
    )
}

/// A Beta prior needs a, b >= 0 and a + b > 0: each condition alone.
#[test]
fn a_beta_prior_needs_non_negative_parts_and_a_positive_sum() {
    for ok in ["(1.0, 1.0)", "(0.0, 1.0)", "(1.0, 0.0)", "(0.5, 0.25)"] {
        Scenario::parse_uploaded(&learnt_with_prior(ok), "p.ron")
            .unwrap_or_else(|e| panic!("{ok}: {e}"));
    }
    for bad in ["(0.0, 0.0)", "(-1.0, 2.0)", "(2.0, -1.0)", "(-1.0, -1.0)"] {
        let e = match Scenario::parse_uploaded(&learnt_with_prior(bad), "p.ron") {
            Ok(_) => panic!("{bad} is accepted"),
            Err(e) => e,
        };
        assert_eq!(e.problem(), Some(&Problem::OutOfRange), "{bad}");
        assert!(
            e.to_string()
                .contains("a Beta prior (a, b) needs a, b >= 0 and a + b > 0"),
            "{bad}: {e}"
        );
    }
}

/// The exploration's random stream is its own: seeded with the scenario's
/// seed XOR 0x9E37_79B9_7F4A_7C15 (the simulator uses the seed itself).
#[test]
fn the_exploration_seed_is_the_seed_xor_a_constant() {
    let text = strip(
        "",
        "Learning(probabilities: Learnt(model: Deterministic), seed: 7)",
    );
    let s = Scenario::parse_uploaded(&text, "seed.ron").unwrap();
    assert_eq!(s.seed(), 7);
    let sculpt_scenario::ProbabilitySource::Learnt { prior, explore } = s.probabilities() else {
        panic!("{:?}", s.probabilities())
    };
    assert_eq!(*prior, (1.0, 1.0));
    assert_eq!(explore.seed, 0x9E37_79B9_7F4A_7C12);
}

/// An upload may ask for up to its ceiling plus 1 % (the default ceiling,
/// 8 GiB, is 8.59 GB: 8.6 is within it, 8.7 is not); a file may ask for any
/// finite amount above 0, but not 0, ∞ or NaN.
#[test]
fn work_limits_at_their_boundaries() {
    let known = "Learning(probabilities: Known(Deterministic))";
    let with_limit = |gb: &str| {
        strip(&format!(", max_memory_gb: Some({gb})"), known)
            .replace(r#"Explore(1, "e")"#, r#"Converge("e")"#)
    };
    Scenario::parse_uploaded(&with_limit("8.6"), "up.ron").unwrap_or_else(|e| panic!("{e}"));
    Scenario::parse_uploaded(&with_limit("0.5"), "up.ron").unwrap_or_else(|e| panic!("{e}"));
    let e = match Scenario::parse_uploaded(&with_limit("8.7"), "up.ron") {
        Ok(_) => panic!("8.7 GB is above the ceiling"),
        Err(e) => e,
    };
    assert_eq!(e.problem(), Some(&Problem::Conflict), "{e}");
    let file = Path::new("limits.ron");
    Scenario::parse(&with_limit("100.0"), file).unwrap_or_else(|e| panic!("{e}"));
    for bad in ["0.0", "-0.5", "inf", "NaN"] {
        let e = match Scenario::parse(&with_limit(bad), file) {
            Ok(_) => panic!("{bad} GB is accepted"),
            Err(e) => e,
        };
        assert_eq!(e.problem(), Some(&Problem::OutOfRange), "{bad}: {e}");
        assert!(
            e.to_string()
                .contains("expected a finite number of gigabytes > 0"),
            "{bad}: {e}"
        );
    }
}

/// The 1 % slack of an upload's limit is inclusive: with a ceiling of
/// 10⁹ bytes, 1.01 GB (1.01 · 10⁹ = 1.01 · ceiling, exactly, in f64) is
/// accepted and 1.02 GB refused.
#[test]
fn an_upload_may_ask_for_exactly_its_ceiling_and_one_percent() {
    let ceiling = sculpt_topo::WorkLimits {
        max_bytes: 1_000_000_000,
    };
    assert_eq!(1.01f64 * 1e9, 1.01 * ceiling.max_bytes as f64);
    let text = |gb: &str| {
        strip(
            &format!(", max_memory_gb: Some({gb})"),
            "Learning(probabilities: Known(Deterministic))",
        )
        .replace(r#"Explore(1, "e")"#, r#"Converge("e")"#)
    };
    Scenario::parse_uploaded_within(&text("1.01"), "up.ron", &ceiling)
        .unwrap_or_else(|e| panic!("{e}"));
    let e = match Scenario::parse_uploaded_within(&text("1.02"), "up.ron", &ceiling) {
        Ok(_) => panic!("1.02 GB is above the ceiling"),
        Err(e) => e,
    };
    assert_eq!(e.problem(), Some(&Problem::Conflict), "{e}");
}

/// A `Split` world's unknown cells are obstacles unless
/// `unknown_as_free`: a via-point on the one grey pixel of a PGM map is
/// refused as on an obstacle, and accepted with `unknown_as_free: true`.
#[test]
fn unknown_cells_are_free_only_when_asked() {
    let dir = root().join("target").join("scenario-tests");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("unknown.pgm"),
        "P2\n6 3\n255\n255 255 255 255 255 255\n255 255 128 255 255 255\n255 255 255 255 255 255\n",
    )
    .unwrap();
    let text = |free: bool| {
        format!(
            r#"Scenario(
    name: "unknown",
    world: Split(map: "unknown.pgm", map_size: (3, 6), unknown_as_free: {free},
        via_points: [("a", 1, 0), ("b", 1, 5), ("u", 1, 2)]),
    task: Task(start: "a", target: ViaPoint("b")),
    timeline: [Converge("e")],
    expect: [("e", ReachesTarget)],
)"#
        )
    };
    let file = dir.join("unknown.ron");
    let s = Scenario::parse(&text(true), &file).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.world().via_point_count(), 3);
    let e = Scenario::parse(&text(false), &file).unwrap_err();
    assert_eq!(e.problem(), Some(&Problem::BadPoint), "{e}");
    assert!(e.to_string().contains("lies on an obstacle"), "{e}");
}

/// A duplicate in a points file is located at its name, whatever the
/// indentation of its line (here 4 spaces, past the keyword's length).
#[test]
fn a_points_file_name_is_located_past_its_indentation() {
    let dir = root().join("target").join("scenario-tests");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("room.txt"), "......\n......\n......\n").unwrap();
    let points = dir.join("indented-points.txt");
    std::fs::write(&points, "via a 1 0\nvia b 1 5\n    via a 0 3\n").unwrap();
    let text = r#"Scenario(
    name: "indented",
    world: Split(map: "room.txt", map_size: (3, 6), points: Some("indented-points.txt")),
    task: Task(start: "a", target: ViaPoint("b")),
    timeline: [Converge("e")],
    expect: [("e", ReachesTarget)],
)"#;
    let e = Scenario::parse(text, &dir.join("indented.ron")).unwrap_err();
    assert_eq!(e.problem(), Some(&Problem::Duplicate), "{e}");
    assert_eq!(
        e.location(),
        Some(&sculpt_scenario::Location {
            file: points.clone(),
            line: 3,
            column: 9,
        }),
        "{e}"
    );
}

/// A `Maps` world with fewer map files than its layout has places is
/// refused at the list of maps, saying how many it needs.
#[test]
fn a_layout_needs_one_map_per_place() {
    let path = root().join("scenarios/paper.ron");
    let text =
        std::fs::read_to_string(&path)
            .unwrap()
            .replacen(r#", "worlds/paper/map-3.txt""#, "", 1);
    let e = Scenario::parse(&text, &path).unwrap_err();
    assert_eq!(e.problem(), Some(&Problem::OutOfRange), "{e}");
    assert!(
        e.to_string()
            .contains("(hint: list 4 map files, row-major, one per layout position)"),
        "{e}"
    );
    let line = text.lines().position(|l| l.contains("maps: [")).unwrap() + 1;
    assert_eq!(e.location().map(|l| l.line), Some(line), "{e}");
}

/// The paper world's maps, as written in a scenario of
/// `target/scenario-tests` (the last one replaced by `last`), and its
/// points file.
fn paper_maps_from_tests(last: &str) -> String {
    let maps: Vec<String> = (0..3)
        .map(|k| format!("\"../../scenarios/worlds/paper/map-{k}.txt\""))
        .chain([format!("\"{last}\"")])
        .collect();
    format!(
        "layout: (2, 2), maps: [{}], points: Some(\"../../scenarios/worlds/paper/points.txt\")",
        maps.join(", ")
    )
}

fn tests_dir() -> PathBuf {
    let dir = root().join("target").join("scenario-tests");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A map of another size than the first is refused at its own entry of
/// the list.
#[test]
fn a_map_of_the_wrong_size_is_refused_at_its_entry() {
    let dir = tests_dir();
    std::fs::write(dir.join("small-map.txt"), "......\n......\n......\n").unwrap();
    let text = format!(
        r#"Scenario(
    name: "sizes",
    world: Maps({}),
    task: Task(start: "start", target: ViaPoint("target")),
    timeline: [Converge("e")],
    expect: [("e", ReachesTarget)],
)"#,
        paper_maps_from_tests("small-map.txt")
    );
    let e = Scenario::parse(&text, &dir.join("sizes.ron")).unwrap_err();
    assert_eq!(e.problem(), Some(&Problem::BadGrid), "{e}");
    let at = text.find("\"small-map.txt\"").unwrap();
    let column = at - text[..at].rfind('\n').unwrap();
    assert_eq!(
        e.location().map(|l| (l.line, l.column)),
        Some((3, column)),
        "{e}"
    );
}

/// Two via-points on one cell: the error is at the one declared later,
/// the hint at the earlier, whatever their names' order (`aaa`, inline,
/// sorts before `start`, of the points file, but is declared after it).
#[test]
fn a_shared_cell_is_reported_at_the_later_declaration() {
    let dir = tests_dir();
    let text = format!(
        r#"Scenario(
    name: "shared",
    world: Maps({}, via_points: [("aaa", 8, 10)]),
    task: Task(start: "start", target: ViaPoint("target")),
    timeline: [Converge("e")],
    expect: [("e", ReachesTarget)],
)"#,
        paper_maps_from_tests("../../scenarios/worlds/paper/map-3.txt")
    );
    let file = dir.join("shared-order.ron");
    let e = Scenario::parse(&text, &file).unwrap_err();
    assert_eq!(e.problem(), Some(&Problem::Duplicate), "{e}");
    let at = text.find(r#"("aaa""#).unwrap();
    let column = at - text[..at].rfind('\n').unwrap();
    assert_eq!(
        e.location(),
        Some(&sculpt_scenario::Location {
            file: file.clone(),
            line: 3,
            column,
        }),
        "{e}"
    );
    let points = root().join("scenarios/worlds/paper/points.txt");
    assert!(
        e.to_string().ends_with(&format!(
            "(hint: \"start\" is declared at {}:6:5)",
            points.display()
        )),
        "{e}"
    );
}

/// A sensing radius that is finite but not positive is refused by the
/// world, at the value.
#[test]
fn a_non_positive_sensing_radius_is_refused_at_its_value() {
    for radius in ["0.0", "-1.0"] {
        let text = strip(
            &format!(",\n        sensing_radius: {radius}"),
            "Learning(probabilities: Known(Deterministic))",
        )
        .replace(r#"Explore(1, "e")"#, r#"Converge("e")"#);
        let e = match Scenario::parse_uploaded(&text, "radius.ron") {
            Ok(_) => panic!("{radius} is accepted"),
            Err(e) => e,
        };
        assert_eq!(e.problem(), Some(&Problem::OutOfRange), "{radius}: {e}");
        assert_eq!(
            e.location().map(|l| (l.line, l.column)),
            Some((4, 25)),
            "{radius}: {e}"
        );
        assert!(e.to_string().contains("sensing_radius"), "{e}");
    }
}

/// The builder writes the slip model as the format does, known or learnt.
#[test]
fn a_built_scenario_may_slip() {
    let slip = sculpt_topo::ExecutionModel::Slip {
        p_slip: 0.05,
        budget_factor: 1.5,
    };
    let room = || {
        Scenario::builder("slip")
            .grid_world(vec!["......".to_string(); 3], (3, 6))
            .via_point("a", 1, 0)
            .via_point("b", 1, 5)
            .reach("a", "b")
    };
    let known = room()
        .known(&slip)
        .converge("e")
        .expect("e", sculpt_scenario::NamedCheck::ReachesTarget)
        .build()
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(known.execution(), &slip);
    assert_eq!(
        known.probabilities(),
        &sculpt_scenario::ProbabilitySource::Known
    );
    let learnt = room()
        .learnt(&slip, (1.0, 1.0), 0.2, 10, 1)
        .explore(2, "e")
        .expect("e", sculpt_scenario::NamedCheck::ReachesTarget)
        .build()
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(learnt.execution(), &slip);
}

/// "V > 0" is exact (the loop check is `FrozenReward::loop_free_at`'s
/// policy iteration, with no noise threshold): a patrol of two via-points
/// whose loop `s → t → s` is worth exactly 1e-9 at `s` and exactly 0 at
/// `t` lists `s` as looping, and not `t`. With γ = ½, r(s, t) = 1e-9 and
/// r(t, s) = −5e-10 (= −½ · 1e-9 exactly, a power of two apart), P = 1
/// and in-place sweeps, the first sweep lands on the fixed point exactly:
/// Q(s, t) = 1e-9 + ½ · 0, then Q(t, s) = −5e-10 + ½ · 1e-9 = 0.
#[test]
fn a_value_just_above_zero_is_checked_and_zero_is_not() {
    let text = r#"Scenario(
    name: "threshold",
    world: Grid(rows: ["......", "......", "......"], map_size: (3, 6),
        via_points: [("s", 1, 0), ("t", 1, 5)]),
    task: Task(start: "s", target: Nothing,
        intermediate: [("s", "t", 1e-9), ("t", "s", -5e-10)]),
    learning: Learning(gamma: 0.5, update: InPlace, probabilities: Known(Deterministic)),
    timeline: [Converge("done")],
    expect: [("done", Loops)],
)"#;
    let s = Scenario::parse_uploaded(text, "threshold.ron").unwrap_or_else(|e| panic!("{e}"));
    let mut r = Replayer::new(&s).unwrap();
    let phase = r.step(&Step::Converge("done".into())).unwrap().unwrap();
    let (vs, vt) = (r.learner().v(id(&s, "s")), r.learner().v(id(&s, "t")));
    assert_eq!((vs, vt), (1e-9, 0.0));
    assert_eq!(names(&s, &phase.greedy_path), ["s", "t"]);
    assert_eq!(names(&s, &phase.looping_from), ["s"]);
    let replay = s.replay().unwrap();
    assert!(replay.passed(), "{:?}", replay.verdicts);
}

/// Every default of the format (`docs/scenarios.md`), read back from a
/// scenario that leaves them all out: the sensing radius 12, maps of
/// 50 × 50 cells, a final reward of 1, γ = 0.9, α_v = 0.1, tolerance
/// 1e-10, 100 000 sweeps, synchronous sweeps, P known and deterministic,
/// seed 0; and, for P learnt, the prior (1, 1), ε = 0.2, 50 steps an
/// episode and 1 sweep a step.
#[test]
fn defaults_of_the_format() {
    let rows: Vec<String> = (0..60)
        .map(|_| format!("\"{}\"", ".".repeat(120)))
        .collect();
    let text = |learning: &str| {
        format!(
            "Scenario(\n    name: \"defaults\",\n    description: \"every default\",\n    world: Grid(rows: [{}],\n        via_points: [(\"a\", 0, 0), (\"b\", 59, 119)]),\n    task: Task(start: \"a\", target: ViaPoint(\"b\")),\n    timeline: [Converge(\"done\")],\n    {learning}\n)",
            rows.join(", ")
        )
    };
    let s = Scenario::parse_uploaded(&text(""), "defaults.ron").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.name(), "defaults");
    assert_eq!(s.description(), "every default");
    assert_eq!(s.world().config().sensing_radius, 12.0);
    let tiling = s.world().tiling();
    assert_eq!((tiling.map_rows(), tiling.map_cols()), (50, 50));
    assert_eq!(tiling.len(), 2 * 3, "60 × 120 cells in maps of 50 × 50");
    assert_eq!(s.task().final_reward, 1.0);
    let p = s.params();
    assert_eq!(
        (p.gamma, p.alpha_v, p.tolerance, p.max_sweeps),
        (0.9, 0.1, 1e-10, 100_000)
    );
    assert_eq!(p.update, sculpt_learn::Update::Synchronous);
    assert_eq!(
        s.probabilities(),
        &sculpt_scenario::ProbabilitySource::Known
    );
    assert_eq!(s.execution(), &sculpt_topo::ExecutionModel::Deterministic);
    assert_eq!(s.seed(), 0);

    // An empty `Learning(...)` takes the same defaults field by field.
    let empty = Scenario::parse_uploaded(&text("learning: Learning(),"), "empty.ron")
        .unwrap_or_else(|e| panic!("{e}"));
    let q = empty.params();
    assert_eq!(
        (q.gamma, q.alpha_v, q.tolerance, q.max_sweeps, q.update),
        (0.9, 0.1, 1e-10, 100_000, sculpt_learn::Update::Synchronous)
    );
    assert_eq!(
        empty.probabilities(),
        &sculpt_scenario::ProbabilitySource::Known
    );

    let learnt = Scenario::parse_uploaded(
        &text("learning: Learning(probabilities: Learnt(model: Deterministic), seed: 5),"),
        "learnt.ron",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(learnt.seed(), 5);
    let sculpt_scenario::ProbabilitySource::Learnt { prior, explore } = learnt.probabilities()
    else {
        panic!("learnt: {:?}", learnt.probabilities());
    };
    assert_eq!(*prior, (1.0, 1.0));
    assert_eq!(
        (explore.epsilon, explore.max_steps, explore.sweeps_per_step),
        (0.2, 50, 1)
    );
}

/// A bundled scenario's own seed and its file, normalised.
#[test]
fn a_loaded_scenario_keeps_its_seed_and_its_file() {
    let s = load("learnt-p.ron");
    assert_eq!(s.seed(), 7);
    assert_eq!(s.path(), root().join("scenarios/learnt-p.ron"));
}

/// A plain value where an optional one is expected is refused with the
/// hint to write `Some(...)`.
#[test]
fn a_missing_some_is_refused_with_its_hint() {
    let text = "Scenario(\n    name: \"o\",\n    world: Grid(rows: [\"..\"], map_size: (1, 2), via_points: [(\"a\", 0, 0), (\"b\", 0, 1)],\n        max_memory_gb: 1.0),\n    task: Task(start: \"a\", target: ViaPoint(\"b\")),\n)";
    let e = Scenario::parse_uploaded(text, "o.ron").unwrap_err();
    let shown = e.to_string();
    // ron stops before the value, so the place is the world that holds it.
    assert_eq!(
        shown,
        "o.ron:3:12: world: Expected option (hint: an optional value is written Some(...) or None)"
    );
}

const MARK: char = '‸';

/// The `NAME:LINE:COLUMN: ` an uploaded scenario's error starts with must
/// be the marker's place (1-based, columns in characters).
fn assert_located(name: &str, text: &str, message: &str) {
    let offset = text.find(MARK).expect("a marker");
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().unwrap().chars().count() + 1;
    let e = Scenario::parse_uploaded(&text.replace(MARK, ""), name)
        .err()
        .unwrap_or_else(|| panic!("{name} should not load"));
    assert_eq!(
        e.to_string(),
        format!("{name}:{line}:{column}: {message}"),
        "{name}"
    );
}

/// Comments (line, nested block), an attribute, strings with escapes and
/// brackets, raw strings, numbers with signs, exponents, underscores and
/// hex digits, and a raw identifier: none of them is taken for a place,
/// and the bad γ is found at its value.
#[test]
fn places_are_found_past_comments_strings_and_numbers() {
    let text = r####"#![enable(implicit_some)]
// a line comment: learning: Learning(gamma: ( [ {
/* a block /* nested learning: ) */ still a comment ] gamma: 2 */
Scenario(
    name: "a \"quoted\" name with ( [ { : and gamma: 0, and a \\",
    description: r##"a raw "#string"# with ( and ] and gamma: 1"##,
    world: Grid(rows: ["..", ".."], map_size: (2, 2), via_points: [("a", 0, 0), ("b", 1, 1)]),
    task: Task(start: "a", target: ViaPoint("b"), avoid: [("b", -1.5e-3)], final_reward: 1_0.0e+0),
    learning: Learning(max_sweeps: 0x1F, r#gamma: ‸1.5),
)"####;
    assert_located(
        "places.ron",
        text,
        "invalid parameter gamma = 1.5: a number strictly between 0 and 1",
    );
}

/// Columns count characters, not bytes: a bad value after non-ASCII text
/// on its line.
#[test]
fn columns_count_characters() {
    let text = "Scenario(name: \"é\", description: \"ĉu ĝi ŝanĝiĝas?\", world: Grid(rows: [\"..\"], map_size: (1, 2), via_points: [(\"a\", 0, 0), (\"b\", 0, 1)]),\n    task: Task(start: \"a\", target: ViaPoint(\"b\")), learning: Learning(gamma: ‸-0.5))";
    assert_located(
        "columns.ron",
        text,
        "invalid parameter gamma = -0.5: a number strictly between 0 and 1",
    );
}

/// A value of the wrong range deep in a list of tuples is named by its
/// path and located at its start (the sign), not where the parser stopped.
#[test]
fn a_value_in_a_tuple_in_a_list_is_named_by_its_path() {
    let text = "Scenario(\n    name: \"deep\",\n    world: Grid(rows: [\"..\"], map_size: (1, 2),\n        via_points: [(\"a\", 0, 0), (\"b\", ‸-1, 1)]),\n    task: Task(start: \"a\", target: ViaPoint(\"b\")),\n)";
    assert_located(
        "deep.ron",
        text,
        "world.via_points[1].1: Integer is out of bounds (hint: counts and cells are whole numbers from 0 up)",
    );
}
