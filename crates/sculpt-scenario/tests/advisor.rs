//! What an interactive advisor builds on: the incremental [`Replayer`],
//! the self-contained `Grid` world, uploaded scenarios that read no file,
//! and [`Scenario::to_ron`], whose output replays to the same phases.

use std::path::{Path, PathBuf};

use sculpt_scenario::{Replayer, Scenario, Step};
use sculpt_topo::World;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .and_then(Path::parent)
        .unwrap()
        .to_path_buf()
}

fn bundled() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    assert!(files.len() >= 8, "{files:?}");
    files
}

fn load(name: &str) -> Scenario {
    Scenario::load(root().join("scenarios").join(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// The commented example of `docs/scenarios.md` (it uses every kind of
/// step and advice, avoid and intermediate rewards).
fn documented_example() -> Scenario {
    let doc = std::fs::read_to_string(root().join("docs/scenarios.md")).unwrap();
    let start = doc.find("```ron\n").expect("a ron block") + "```ron\n".len();
    let end = start + doc[start..].find("```").unwrap();
    Scenario::parse(&doc[start..end], &root().join("scenarios/doc-example.ron"))
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn stepping_the_timeline_is_the_replay() {
    for file in bundled() {
        let s = Scenario::load(&file).unwrap();
        let replay = s.replay().unwrap();
        let mut r = Replayer::new(&s).unwrap();
        let mut returned = Vec::new();
        for step in s.timeline() {
            let phase = r.step(step).unwrap();
            let labelled = matches!(step, Step::Converge(_) | Step::Explore(..));
            assert_eq!(phase.is_some(), labelled, "{step:?}");
            returned.extend(phase);
        }
        assert_eq!(r.phases(), replay.phases, "{}", file.display());
        assert_eq!(returned, replay.phases);
        assert_eq!(r.learner().history(), replay.history);
        let last = replay.phases.last().unwrap();
        assert_eq!(r.executions(), last.executions);
        assert_eq!(r.advice(), last.advice);
        assert!(std::ptr::eq(r.scenario(), &s));
        // A snapshot now is the last phase, relabelled.
        let again = r.snapshot("again", last.converged);
        assert_eq!(again.pairs, last.pairs);
        assert_eq!(again.greedy_path, last.greedy_path);
        assert_eq!(again.label, "again");
        assert_eq!(r.probabilities().as_slice().len(), s.graph().pair_count());
    }
}

#[test]
fn a_cloned_replayer_continues_identically() {
    let s = load("learnt-p.ron");
    let mut a = Replayer::new(&s).unwrap();
    a.step(&Step::Explore(40, "first".into())).unwrap();
    let mut b = a.clone();
    let pa = a.step(&Step::Explore(40, "second".into())).unwrap();
    let pb = b.step(&Step::Explore(40, "second".into())).unwrap();
    assert_eq!(pa, pb);
    assert_eq!(a.probabilities(), b.probabilities());
}

#[test]
fn exploring_with_progress_is_the_explore_step() {
    for name in ["learnt-p.ron", "feature-target.ron"] {
        let s = load(name);
        let (mut plain, mut shown) = (Replayer::new(&s).unwrap(), Replayer::new(&s).unwrap());
        for step in s.timeline() {
            let want = plain.step(step).unwrap();
            let got = match step {
                Step::Explore(episodes, label) => {
                    let mut calls = Vec::new();
                    let phase = shown
                        .explore_with_progress(*episodes, 7, label, &mut |done, of, _| {
                            calls.push((done, of))
                        })
                        .unwrap();
                    // Before, then after each of 7 chunks, strictly growing.
                    assert_eq!(calls.len(), 8, "{calls:?}");
                    assert_eq!(calls.first(), Some(&(0, *episodes)));
                    assert_eq!(calls.last(), Some(&(*episodes, *episodes)));
                    assert!(calls.windows(2).all(|w| w[0].0 < w[1].0));
                    Some(phase)
                }
                step => shown.step(step).unwrap(),
            };
            assert_eq!(got, want, "{name}: {step:?}");
        }
        assert_eq!(shown.phases(), plain.phases());
        assert_eq!(shown.executions(), plain.executions());
        assert!(shown.executions() > 0);
        assert_eq!(shown.probabilities(), plain.probabilities());
    }
}

/// The paper world's four 50×50 text maps as one 100×100 grid, row-major.
fn paper_rows() -> Vec<String> {
    let map = |k: usize| -> Vec<String> {
        let path = root().join(format!("scenarios/worlds/paper/map-{k}.txt"));
        let text = std::fs::read_to_string(path).unwrap();
        text.lines().map(String::from).collect()
    };
    let maps: Vec<Vec<String>> = (0..4).map(map).collect();
    let mut rows = Vec::new();
    for (left, right) in [(0, 1), (2, 3)] {
        for (l, r) in maps[left].iter().zip(&maps[right]) {
            rows.push(format!("{l}{r}"));
        }
    }
    assert_eq!((rows.len(), rows[0].len()), (100, 100));
    rows
}

/// The paper's points file as inline lists: (via-points, features).
fn paper_points() -> (String, String) {
    let text = std::fs::read_to_string(root().join("scenarios/worlds/paper/points.txt")).unwrap();
    let (mut vias, mut features) = (Vec::new(), Vec::new());
    for line in text.lines().filter(|l| !l.trim_start().starts_with('#')) {
        let f: Vec<&str> = line.split_whitespace().collect();
        if let [kind, name, row, col] = f[..] {
            let entry = format!("(\"{name}\", {row}, {col})");
            match kind {
                "via" => vias.push(entry),
                _ => features.push(entry),
            }
        }
    }
    (vias.join(", "), features.join(", "))
}

/// `paper.ron` with its world replaced by `world`.
fn paper_with_world(world: &str) -> String {
    let text = std::fs::read_to_string(root().join("scenarios/paper.ron")).unwrap();
    let start = text.find("    world: Maps(").unwrap();
    let end = start + text[start..].find("    ),\n").unwrap() + "    ),\n".len();
    format!("{}    world: {world},\n{}", &text[..start], &text[end..])
}

fn assert_same_world(a: &World, b: &World) {
    assert_eq!(a.tiling(), b.tiling());
    assert_eq!(a.grid(), b.grid());
    assert_eq!(a.via_points(), b.via_points());
    assert_eq!(a.features(), b.features());
    assert_eq!(a.edges(), b.edges());
    assert_eq!(a.config(), b.config());
}

#[test]
fn a_grid_world_is_the_paper_world() {
    let paper = load("paper.ron");
    let rows: Vec<String> = paper_rows().iter().map(|r| format!("{r:?}")).collect();
    let (vias, features) = paper_points();
    let world = format!(
        "Grid(rows: [{}], map_size: (50, 50), auto_linkage: false, via_points: [{vias}], features: [{features}], sensing_radius: 12.0, max_memory_gb: None)",
        rows.join(", ")
    );
    let grid = Scenario::parse_uploaded(&paper_with_world(&world), "grid.ron")
        .unwrap_or_else(|e| panic!("{e}"));
    // The Maps layout of 2×2 50×50 maps is the same tiling.
    assert_eq!(grid.world().tiling().map_rows(), 50);
    assert_eq!(grid.world().tiling().len(), 4);
    assert_same_world(grid.world(), paper.world());
    let (want, got) = (paper.replay().unwrap(), grid.replay().unwrap());
    assert_eq!(got.phases, want.phases);
    assert!(got.passed(), "{:?}", got.verdicts);
}

#[test]
fn a_grid_world_is_the_split_world_of_its_grid() {
    // The same 100×100 grid as a text map file, split with automatic
    // linkage, and inline: the same world, linkage via-points included.
    let dir = root().join("target").join("scenario-tests");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("paper-100.txt"), paper_rows().join("\n") + "\n").unwrap();
    let tail = "map_size: (50, 50), auto_linkage: true, via_points: [(\"start\", 8, 10), (\"target\", 90, 88), (\"west-office\", 40, 8)], features: [(\"poster\", 96, 92)]";
    let scenario = |world: String| {
        format!(
            "Scenario(name: \"s\", world: {world}, task: Task(start: \"start\", target: ViaPoint(\"target\")),\n\
             timeline: [Converge(\"a\"), Advise(Pair(\"start\", \"west-office\")), Converge(\"b\")],\n\
             expect: [(\"b\", ReachesTarget)])"
        )
    };
    let split = scenario(format!("Split(map: \"paper-100.txt\", {tail})"));
    let split = Scenario::parse(&split, &dir.join("split.ron")).unwrap_or_else(|e| panic!("{e}"));
    let rows: Vec<String> = paper_rows().iter().map(|r| format!("{r:?}")).collect();
    let grid = scenario(format!("Grid(rows: [{}], {tail})", rows.join(", ")));
    let grid = Scenario::parse_uploaded(&grid, "grid.ron").unwrap_or_else(|e| panic!("{e}"));
    assert!(split.world().via_points().iter().any(|v| v.is_linkage()));
    assert_same_world(grid.world(), split.world());
    let (want, got) = (split.replay().unwrap(), grid.replay().unwrap());
    assert_eq!(got.phases, want.phases);
    assert!(got.passed(), "{:?}", got.verdicts);
}

#[test]
fn a_saved_scenario_replays_to_the_same_route() {
    let mut scenarios: Vec<Scenario> = bundled()
        .iter()
        .map(|f| Scenario::load(f).unwrap())
        .collect();
    scenarios.push(documented_example());
    for s in &scenarios {
        let text = s.to_ron(s.timeline(), s.expect());
        let saved = Scenario::parse_uploaded(&text, "x.ron")
            .unwrap_or_else(|e| panic!("{}: {e}\n{text}", s.name()));
        let reparsed = Scenario::parse(&text, Path::new("x.ron")).unwrap();
        assert_same_world(saved.world(), s.world());
        assert_same_world(reparsed.world(), s.world());
        assert_eq!(
            (&saved.name(), &saved.description()),
            (&s.name(), &s.description())
        );
        assert_eq!((&saved.task(), saved.params()), (&s.task(), s.params()));
        assert_eq!(format!("{:?}", saved.model()), format!("{:?}", s.model()));
        assert_eq!(saved.execution(), s.execution());
        assert_eq!(
            (&saved.probabilities(), saved.seed()),
            (&s.probabilities(), s.seed())
        );
        assert_eq!(
            (&saved.timeline(), &saved.expect()),
            (&s.timeline(), &s.expect())
        );
        let (want, got) = (s.replay().unwrap(), saved.replay().unwrap());
        // Phases compare greedy paths and every pair's P, rewards and Q
        // with ==: bit for bit.
        assert_eq!(got, want, "{}", s.name());
        // Saving the saved scenario writes the same text.
        assert_eq!(saved.to_ron(saved.timeline(), saved.expect()), text);
    }
}

#[test]
fn a_session_is_saved_with_its_own_timeline() {
    let s = load("paper.ron");
    let timeline = vec![
        Step::Converge("plain".into()),
        s.timeline()[1].clone(),
        Step::Sweeps(3),
        Step::Converge("advised".into()),
    ];
    let text = s.to_ron(&timeline, &[]);
    assert!(
        text.contains("Advise(Pair(\"start\", \"west-office\"))"),
        "{text}"
    );
    let saved = Scenario::parse_uploaded(&text, "session.ron").unwrap();
    assert_eq!(saved.timeline(), timeline);
    assert!(saved.expect().is_empty());
    let mut r = Replayer::new(&s).unwrap();
    for step in &timeline {
        r.step(step).unwrap();
    }
    assert_eq!(saved.replay().unwrap().phases, r.phases());
}

/// `learnt-p.ron` with another ε and timeline.
fn learnt_p_with(epsilon: f64, timeline: &str) -> Scenario {
    let path = root().join("scenarios/learnt-p.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    let text = text
        .replace("epsilon: 0.2", &format!("epsilon: {epsilon:?}"))
        .replace(r#"Explore(300, "explored"),"#, timeline);
    Scenario::parse(&text, &path).unwrap_or_else(|e| panic!("{e}"))
}

/// The `Explore` steps of a timeline are one exploration: the second
/// continues the random stream (and the counts) of the first. With ε = 1
/// the robot's choices do not depend on what it learnt, so two steps of 40
/// record exactly the executions one step of 80 does — the convergence run
/// between them changes Q, never the stream. (A restarted stream, as
/// before schema version 2, would repeat the first 40 episodes' choices.)
#[test]
fn explore_steps_continue_one_exploration() {
    let counts = |s: &Scenario| {
        let mut r = Replayer::new(s).unwrap();
        for step in s.timeline() {
            r.step(step).unwrap();
        }
        r.exploration().counts().clone()
    };
    let two = learnt_p_with(1.0, r#"Explore(40, "a"), Explore(40, "explored"),"#);
    let one = learnt_p_with(1.0, r#"Explore(80, "explored"),"#);
    assert_eq!(counts(&two), counts(&one));
    // With ε < 1 the convergence between the steps can change the greedy
    // choices, so the two differ (and neither restarts).
    let two = learnt_p_with(0.2, r#"Explore(40, "a"), Explore(40, "explored"),"#);
    let first_twice = learnt_p_with(0.2, r#"Explore(40, "a"), Converge("explored"),"#);
    assert!(counts(&two).executions() > counts(&first_twice).executions());
}
