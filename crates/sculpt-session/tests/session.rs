//! Sessions on the bundled scenarios: the paper's advice by names, undo and
//! redo exactly, saving as a scenario that replays to the same route, and
//! every refusal by name.

use proptest::prelude::*;
use sculpt_scenario::{NamedStep, Scenario};
use sculpt_session::*;

fn bundled(name: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{name}.ron", env!("CARGO_MANIFEST_DIR"));
    Scenario::load(path).expect("bundled scenario loads")
}

fn pair(f: &str, t: &str) -> Recommendation {
    Recommendation::Pair {
        state: f.into(),
        action: t.into(),
    }
}

fn learning(s: &Session<'_>) -> LearningView {
    s.snapshot(false).learning.expect("a task")
}

fn route(s: &Session<'_>) -> Vec<String> {
    learning(s).route.route.states
}

const A: [&str; 4] = ["start", "hall-n", "hall-e", "target"];
const B: [&str; 5] = ["start", "west-office", "hall-w", "hall-s", "target"];
const C: [&str; 5] = ["start", "west-office", "hall-n", "hall-e", "target"];

fn open(scenario: &Scenario) -> Session<'_> {
    Session::open(scenario, Opening::Fresh, &SessionLimits::default()).unwrap()
}

#[test]
fn the_papers_advice_gives_b_then_c_and_undo_brings_b_back() {
    let paper = bundled("paper");
    let mut s = open(&paper);
    assert_eq!(route(&s), A);
    assert_eq!(s.revision(), 0);
    assert!(learning(&s).previous_route.is_none());
    s.advise(&pair("start", "west-office")).unwrap();
    assert_eq!(route(&s), B);
    assert_eq!(learning(&s).previous_route.unwrap().states, A);
    assert!(learning(&s).neutralised.is_empty());
    s.advise(&pair("hall-w", "start")).unwrap();
    let c = learning(&s);
    assert_eq!(c.route.states, C);
    assert_eq!(c.route.end, RouteEnd::Goal);
    assert_eq!(c.previous_route.unwrap().states, B);
    // Figure 3 made visible: the recommendation is held at its bound, and
    // following it would close the loop.
    assert_eq!(c.neutralised.len(), 1, "{:?}", c.neutralised);
    let n = &c.neutralised[0].held;
    assert_eq!((n.state.as_str(), n.action.as_str()), ("hall-w", "start"));
    assert_eq!(
        n.closes_loop.as_deref().unwrap(),
        ["hall-w", "start", "west-office", "hall-w"]
    );
    assert_eq!(n.greedy.as_deref(), Some("hall-s"));
    assert!(
        n.user_reward > 0.0 && n.user_reward < n.upper_bound,
        "{n:?}"
    );
    assert_eq!(c.neutralised[0].text, n.to_string());
    assert_eq!(s.revision(), 2);
    s.undo().unwrap();
    assert_eq!(route(&s), B);
    assert_eq!(learning(&s).previous_route.unwrap().states, C);
    let t = s.snapshot(false).timeline;
    assert_eq!(t.steps.len(), 2);
    assert_eq!(t.redo.len(), 1);
    assert!(t.can_undo);
    s.redo().unwrap();
    assert_eq!(route(&s), C);
    assert_eq!(s.revision(), 4);
}

/// The snapshot says how a route ends in the scenario layer's words, so a
/// front end shows the server's sentence (the page never words an end).
#[test]
fn routes_carry_their_sentences_from_the_one_renderer() {
    let naive = bundled("naive-loop");
    let mut s = open(&naive);
    let a = learning(&s).route;
    assert_eq!(a.end_text, "reaches the target");
    assert_eq!(
        a.text,
        "start → hall-n → hall-e → target (reaches the target)"
    );
    s.advise(&pair("start", "west-office")).unwrap();
    s.advise(&pair("hall-w", "start")).unwrap();
    let looped = learning(&s);
    let at = RouteEnd::Loop { at: "start".into() };
    assert_eq!(looped.route.end, at);
    assert_eq!(looped.route.end_text, "loops back to start");
    assert_eq!(looped.route.end_text, at.to_string());
    assert_eq!(looped.route.text, looped.route.route.to_string());
    let before = looped.previous_route.unwrap();
    assert_eq!(before.end_text, before.end.to_string());
    // The same sentences on the timeline, and flattened beside the typed
    // fields in the JSON the advisor sends.
    let snap = s.snapshot(false);
    let last = snap.timeline.steps.last().unwrap().route.clone().unwrap();
    assert_eq!(last.end_text, "loops back to start");
    let json = serde_json::to_value(&snap).unwrap();
    let route = &json["learning"]["route"];
    assert_eq!(route["end"]["kind"], "loop");
    assert_eq!(route["end"]["at"], "start");
    assert_eq!(route["end_text"], "loops back to start");
    assert_eq!(route["states"][0], "start");
}

#[test]
fn every_pair_carries_its_numbers_and_bounds() {
    let paper = bundled("paper");
    let mut s = open(&paper);
    s.advise(&pair("start", "west-office")).unwrap();
    let snap = s.snapshot(true);
    let world = snap.world.unwrap();
    let l = snap.learning.unwrap();
    assert_eq!(world.pairs.len(), l.pairs.len());
    for (w, p) in world.pairs.iter().zip(&l.pairs) {
        assert_eq!((&w.from, &w.to), (&p.from, &p.to));
        assert!(w.cells.len() >= 2);
        assert!(p.lower <= p.upper || p.bias == 0, "{p:?}");
    }
    let advised = l
        .pairs
        .iter()
        .find(|p| p.from == "start" && p.to == "west-office")
        .unwrap();
    // The paper's bias: n_s − 1 for the recommended action, −1 for the
    // others at its state.
    let at_start = l.pairs.iter().filter(|p| p.from == "start").count() as i64;
    assert_eq!(advised.bias, at_start - 1);
    for other in l
        .pairs
        .iter()
        .filter(|p| p.from == "start" && p.to != "west-office")
    {
        assert_eq!(other.bias, -1);
        assert!(other.user_reward <= 0.0);
    }
    assert!(advised.user_reward > 0.0 && advised.user_reward < advised.upper);
    // V is the largest Q at each non-goal state.
    for st in &l.states {
        let best = l
            .pairs
            .iter()
            .filter(|p| p.from == st.name)
            .map(|p| p.q)
            .fold(f64::NEG_INFINITY, f64::max);
        if !st.goal && best.is_finite() {
            assert_eq!(st.v, best, "{}", st.name);
        }
    }
    // The live curves: one per advised pair, one point per sweep.
    assert_eq!(l.curves.len(), 1);
    let curve = &l.curves[0];
    assert_eq!(
        (curve.from.as_str(), curve.to.as_str()),
        ("start", "west-office")
    );
    assert_eq!(curve.sweeps.len(), curve.user_reward.len());
    assert!(curve.sweeps.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(*curve.user_reward.last().unwrap(), advised.user_reward);
}

#[test]
fn a_saved_session_replays_to_the_same_route_and_numbers() {
    let paper = bundled("paper");
    let mut s = open(&paper);
    s.advise(&pair("start", "west-office")).unwrap();
    s.advise(&Recommendation::State {
        state: "hall-s".into(),
        from: Some("west-office".into()),
    })
    .unwrap();
    s.advise(&pair("hall-w", "start")).unwrap();
    let ron = s.to_ron().unwrap();
    let saved =
        Scenario::parse_uploaded(&ron, "saved.ron").unwrap_or_else(|e| panic!("{e}\n{ron}"));
    let replay = saved.replay().unwrap();
    assert!(replay.passed(), "{:?}", replay.verdicts);
    assert!(replay.verdicts.len() >= 3, "{:?}", replay.verdicts);
    let last = replay.phases.last().unwrap();
    assert_eq!(
        saved.names(&last.greedy_path).replace(" → ", ","),
        route(&s).join(",")
    );
    let mine = learning(&s).pairs;
    for (row, p) in last.pairs.iter().zip(&mine) {
        assert_eq!(row.q.to_bits(), p.q.to_bits());
        assert_eq!(row.user_reward.to_bits(), p.user_reward.to_bits());
    }
    // Opening the saved scenario with its timeline gives the same session.
    let reopened = Session::open(&saved, Opening::KeepTimeline, &SessionLimits::default()).unwrap();
    assert_eq!(route(&reopened), route(&s));
    assert_eq!(reopened.snapshot(false).timeline.steps.len(), 4);
}

#[test]
fn a_loaded_timeline_is_undone_step_by_step() {
    let paper = bundled("paper");
    let mut s = Session::open(&paper, Opening::KeepTimeline, &SessionLimits::default()).unwrap();
    let t = s.snapshot(false).timeline;
    let labels: Vec<&str> = t.steps.iter().map(|x| x.label.as_str()).collect();
    assert_eq!(labels, ["a", "b", "c"]);
    assert_eq!(t.steps[0].action, ActionView::Start);
    assert_eq!(
        t.steps[1].action,
        ActionView::Advice {
            advice: pair("start", "west-office")
        }
    );
    assert_eq!(route(&s), C);
    s.undo().unwrap();
    assert_eq!(route(&s), B);
    s.undo().unwrap();
    assert_eq!(route(&s), A);
    assert!(matches!(s.undo(), Err(SessionError::NothingToUndo)));
}

#[test]
fn refusals_name_the_via_points() {
    let paper = bundled("paper");
    let mut s = open(&paper);
    let e = s.advise(&pair("start", "hall-x")).unwrap_err();
    assert_eq!(e.code().as_str(), "unknown_via_point");
    assert!(e.to_string().contains("\"hall-x\""), "{e}");
    assert!(e.hint().unwrap().contains("hall-"), "{:?}", e.hint());
    let e = s.advise(&pair("start", "target")).unwrap_err();
    assert_eq!(e.code().as_str(), "not_applicable");
    assert!(
        e.to_string()
            .contains("a^target is not applicable at via-point start"),
        "{e}"
    );
    assert!(e.to_string().contains("a^west-office"), "{e}");
    let e = s
        .advise(&Recommendation::State {
            state: "start".into(),
            from: None,
        })
        .unwrap_err();
    assert_eq!(e.code().as_str(), "empty_recommendation");
    assert_eq!(s.undo().unwrap_err().code().as_str(), "nothing_to_undo");
    assert_eq!(s.redo().unwrap_err().code().as_str(), "nothing_to_redo");
    assert_eq!(
        s.explore(5, &mut |_, _| {}).unwrap_err().code().as_str(),
        "nothing_to_explore"
    );
    // Nothing refused changed anything.
    assert_eq!(s.revision(), 0);
    assert_eq!(route(&s), A);
}

#[test]
fn the_timeline_is_bounded() {
    let paper = bundled("paper");
    let limits = SessionLimits {
        max_steps: 2,
        max_episodes: 10,
        max_sweeps: 100_000,
    };
    let mut s = Session::open(&paper, Opening::Fresh, &limits).unwrap();
    s.advise(&pair("start", "west-office")).unwrap();
    let e = s.advise(&pair("start", "west-office")).unwrap_err();
    assert_eq!(e.code().as_str(), "timeline_full");
    assert!(e.to_string().contains("2 steps"), "{e}");
}

#[test]
fn new_advice_clears_redo() {
    let paper = bundled("paper");
    let mut s = open(&paper);
    s.advise(&pair("start", "west-office")).unwrap();
    s.undo().unwrap();
    s.advise(&pair("hall-w", "start")).unwrap();
    assert!(s.snapshot(false).timeline.redo.is_empty());
    assert_eq!(s.redo().unwrap_err().code().as_str(), "nothing_to_redo");
}

#[test]
fn exploration_reports_progress_and_undoes() {
    let learnt = bundled("learnt-p");
    let mut s = open(&learnt);
    let before = learning(&s);
    let mut seen = Vec::new();
    s.explore(30, &mut |done, of| seen.push((done, of)))
        .unwrap();
    assert_eq!(seen.last(), Some(&(30, 30)));
    assert!(seen.windows(2).all(|w| w[0].0 <= w[1].0));
    let after = learning(&s);
    assert!(after.executions > before.executions);
    assert_eq!(
        s.snapshot(false).timeline.steps[1].action,
        ActionView::Explore { episodes: 30 }
    );
    let e = s.explore(0, &mut |_, _| {}).unwrap_err();
    assert_eq!(e.code().as_str(), "out_of_range");
    s.undo().unwrap();
    assert_eq!(learning(&s).executions, before.executions);
    s.redo().unwrap();
    assert_eq!(learning(&s), after_without_previous(&after, &s));
}

/// `after` with the previous route of the session's current view (a redo
/// comes from another route than the first exploration did).
fn after_without_previous(after: &LearningView, s: &Session<'_>) -> LearningView {
    LearningView {
        previous_route: learning(s).previous_route,
        ..after.clone()
    }
}

#[test]
fn a_draft_becomes_a_session() {
    let text = vec![".".repeat(100); 50].join("\n");
    let mut d = Draft::from_map_text("lab", &text).unwrap();
    let linkage = d.snapshot(true).world.unwrap().via_points.len();
    assert!(linkage >= 1);
    assert!(d.snapshot(true).task.is_none());
    d.add_via_point("west", [25, 10]).unwrap();
    d.add_via_point("east", [25, 90]).unwrap();
    assert_eq!(d.revision(), 2);
    // Refused edits carry a typed cause.
    let e = d.add_via_point("west", [20, 20]).unwrap_err();
    assert!(
        matches!(&e, SessionError::InvalidEdit(InvalidEdit::NameTaken(n)) if n == "west"),
        "{e:?}"
    );
    assert!(e.to_string().contains("already named"), "{e}");
    let e = d.add_via_point("far", [60, 20]).unwrap_err();
    assert!(
        matches!(
            e,
            SessionError::InvalidEdit(InvalidEdit::Outside {
                cell: [60, 20],
                rows: 50,
                cols: 100
            })
        ),
        "{e:?}"
    );
    let e = d.add_via_point("bad name", [20, 20]).unwrap_err();
    assert!(
        matches!(&e, SessionError::InvalidEdit(InvalidEdit::BadName(n)) if n == "bad name"),
        "{e:?}"
    );
    assert!(e.to_string().contains("letters"), "{e}");
    let e = d.scenario("west", "west").unwrap_err();
    assert!(
        matches!(&e, SessionError::InvalidEdit(InvalidEdit::TargetIsStart(n)) if n == "west"),
        "{e:?}"
    );
    assert_eq!(e.code(), ErrorCode::InvalidEdit);
    assert!(matches!(
        Draft::from_map_text("x", "..#\n.?.").unwrap_err(),
        SessionError::InvalidEdit(InvalidEdit::MapText(_))
    ));
    let e = d.scenario("west", "nowhere").unwrap_err();
    assert_eq!(e.code().as_str(), "unknown_via_point");
    let scenario = d.scenario("west", "east").unwrap();
    // Built, not parsed: its file is the one it writes, which loads back
    // to the same scenario.
    let ron = scenario.to_ron(scenario.timeline(), scenario.expect());
    let again = Scenario::parse_uploaded(&ron, "lab.ron").unwrap_or_else(|e| panic!("{e}\n{ron}"));
    assert_eq!(again.to_ron(again.timeline(), again.expect()), ron);
    assert_eq!(
        again.world().via_point_count(),
        scenario.world().via_point_count()
    );
    let s = Session::open(&scenario, Opening::KeepTimeline, &SessionLimits::default()).unwrap();
    let r = route(&s);
    assert_eq!(r.first().unwrap(), "west");
    assert_eq!(r.last().unwrap(), "east");
    assert_eq!(learning(&s).route.end, RouteEnd::Goal);
}

#[test]
fn obstacles_refuse_via_points() {
    let mut rows = vec![".".repeat(60); 20];
    rows[5] = "#".repeat(60);
    let mut d = Draft::from_map_text("walls", &rows.join("\n")).unwrap();
    let e = d.add_via_point("x", [5, 3]).unwrap_err();
    assert!(
        matches!(e, SessionError::InvalidEdit(InvalidEdit::Obstacle([5, 3]))),
        "{e:?}"
    );
    assert!(e.to_string().contains("obstacle"), "{e}");
}

#[derive(Clone, Debug)]
enum Op {
    Advise(usize),
    Undo,
    Redo,
}

/// Pairs of the paper world to advise, by names.
const PAIRS: [(&str, &str); 5] = [
    ("start", "west-office"),
    ("hall-w", "start"),
    ("hall-w", "hall-s"),
    ("start", "hall-n"),
    ("hall-n", "hall-e"),
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// After any sequence of advice, undo and redo, the session is exactly
    /// (bit for bit) a fresh session given the advice in effect.
    #[test]
    fn undo_and_redo_are_exact(ops in prop::collection::vec(
        prop_oneof![(0..PAIRS.len()).prop_map(Op::Advise), Just(Op::Undo), Just(Op::Redo)], 1..8)) {
        let paper = bundled("paper");
        let mut s = open(&paper);
        let mut effect: Vec<usize> = Vec::new();
        let mut undone: Vec<usize> = Vec::new();
        for op in &ops {
            match op {
                Op::Advise(i) => {
                    s.advise(&pair(PAIRS[*i].0, PAIRS[*i].1)).unwrap();
                    effect.push(*i);
                    undone.clear();
                }
                Op::Undo => match effect.pop() {
                    Some(i) => { s.undo().unwrap(); undone.push(i); }
                    None => prop_assert!(s.undo().is_err()),
                },
                Op::Redo => match undone.pop() {
                    Some(i) => { s.redo().unwrap(); effect.push(i); }
                    None => prop_assert!(s.redo().is_err()),
                },
            }
        }
        let mut fresh = open(&paper);
        for &i in &effect {
            fresh.advise(&pair(PAIRS[i].0, PAIRS[i].1)).unwrap();
        }
        let (mine, theirs) = (learning(&s), learning(&fresh));
        prop_assert_eq!(&mine.route, &theirs.route);
        for (a, b) in mine.pairs.iter().zip(&theirs.pairs) {
            prop_assert_eq!(a.q.to_bits(), b.q.to_bits());
            prop_assert_eq!(a.user_reward.to_bits(), b.user_reward.to_bits());
            prop_assert_eq!(a.bias, b.bias);
        }
        prop_assert_eq!(s.snapshot(false).timeline.steps.len(), effect.len() + 1);
        prop_assert_eq!(s.snapshot(false).timeline.redo.len(), undone.len());
    }
}

#[test]
fn undo_far_back_replays_from_a_sparse_checkpoint_exactly() {
    // 40 steps: more than the 16 recent checkpoints kept, so undoing to
    // step 5 replays from the sparse checkpoint at 0 (or 16) forward.
    let paper = bundled("paper");
    let mut s = open(&paper);
    let advice: Vec<Recommendation> = (0..40)
        .map(|i| {
            let (f, t) = PAIRS[i % PAIRS.len()];
            pair(f, t)
        })
        .collect();
    for a in &advice {
        s.advise(a).unwrap();
    }
    for _ in 0..35 {
        s.undo().unwrap();
    }
    let mut fresh = open(&paper);
    for a in &advice[..5] {
        fresh.advise(a).unwrap();
    }
    let (mine, theirs) = (learning(&s), learning(&fresh));
    assert_eq!(mine.route, theirs.route);
    for (a, b) in mine.pairs.iter().zip(&theirs.pairs) {
        assert_eq!(a.q.to_bits(), b.q.to_bits());
        assert_eq!(a.user_reward.to_bits(), b.user_reward.to_bits());
    }
    assert_eq!(mine.curves, theirs.curves);
    assert_eq!(mine.sweeps, theirs.sweeps);
    // Redo all the way gives the 40-step state again.
    for _ in 0..35 {
        s.redo().unwrap();
    }
    let mut all = open(&paper);
    for a in &advice {
        all.advise(a).unwrap();
    }
    assert_eq!(learning(&s).pairs, learning(&all).pairs);
}

#[test]
fn a_saved_exploration_replays_exactly() {
    let learnt = bundled("learnt-p");
    let mut s = open(&learnt);
    let mut calls = 0;
    s.explore(45, &mut |_, _| calls += 1).unwrap();
    // 45 episodes in chunks of 3: progress before and after each of 15.
    assert_eq!(calls, 16);
    // One request is one `Explore(45)` step, however many chunks it ran in;
    // a second request continues the same exploration (its stream and
    // counts), and the saved timeline replays both exactly.
    s.explore(20, &mut |_, _| {}).unwrap();
    let ron = s.to_ron().unwrap();
    assert_eq!(ron.matches("Explore(").count(), 2, "{ron}");
    assert!(
        ron.contains("Explore(45,") && ron.contains("Explore(20,"),
        "{ron}"
    );
    let saved = Scenario::parse_uploaded(&ron, "saved.ron").unwrap();
    let replay = saved.replay().unwrap();
    assert!(replay.passed(), "{:?}", replay.verdicts);
    let last = replay.phases.last().unwrap();
    assert_eq!(last.executions, learning(&s).executions);
    for (row, p) in last.pairs.iter().zip(&learning(&s).pairs) {
        assert_eq!(row.q.to_bits(), p.q.to_bits());
        assert_eq!(row.p.to_bits(), p.p.to_bits());
    }
    // Deterministic: the same requests give the same state, bit for bit.
    let mut again = open(&learnt);
    again.explore(45, &mut |_, _| {}).unwrap();
    again.explore(20, &mut |_, _| {}).unwrap();
    assert_eq!(learning(&again).pairs, learning(&s).pairs);
}

#[test]
fn curves_stay_small_however_long_the_session() {
    let paper = bundled("paper");
    let mut s = open(&paper);
    // Every pair of the world advised once: more pairs than the curves
    // kept, and thousands of sweeps.
    let world = s.snapshot(true).world.unwrap();
    for p in world.pairs.iter().take(40) {
        s.advise(&pair(&p.from, &p.to)).unwrap();
    }
    let l = learning(&s);
    assert_eq!(l.curves.len(), MAX_CURVES);
    let last = &world.pairs[39];
    let newest = l.curves.last().unwrap();
    assert_eq!((&newest.from, &newest.to), (&last.from, &last.to));
    for c in &l.curves {
        assert!(c.sweeps.len() <= MAX_CURVE_POINTS, "{}", c.sweeps.len());
        assert_eq!(c.sweeps.len(), c.q.len());
        assert_eq!(
            *c.sweeps.last().unwrap(),
            l.sweeps,
            "the last point is kept"
        );
        assert!(c.sweeps.windows(2).all(|w| w[0] < w[1]));
    }
    let first = l.curves.first().unwrap();
    let row = l
        .pairs
        .iter()
        .find(|p| p.from == first.from && p.to == first.to)
        .unwrap();
    assert_eq!(*first.q.last().unwrap(), row.q);
}

#[test]
fn a_ros_map_opens_as_a_draft_named_after_its_folder() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/maps/turtlebot3_world/map.yaml"
    );
    let mut d = Draft::from_map_file(std::path::Path::new(path)).unwrap();
    let snap = d.snapshot(true);
    assert_eq!(snap.scenario.name, "turtlebot3_world");
    let world = snap.world.unwrap();
    // Split into 50×50 maps, linkage via-points on the shared borders.
    assert!(world.maps.iter().all(|m| m.size == [50, 50]));
    assert!(world.via_points.iter().all(|v| v.linkage));
    assert!(!world.via_points.is_empty());
    let e = Draft::from_map_file(std::path::Path::new("no/such/map.yaml")).unwrap_err();
    assert!(e.to_string().contains("no/such/map.yaml"), "{e}");
    // Two via-points placed in free space far apart, and the task between them.
    let free: Vec<[usize; 2]> = (0..world.rows)
        .flat_map(|r| (0..world.cols).map(move |c| [r, c]))
        .filter(|&[r, c]| world.grid[r].as_bytes()[c] == b'.')
        .collect();
    let (a, b) = (free[free.len() / 3], free[2 * free.len() / 3]);
    d.add_via_point("here", a).unwrap();
    d.add_via_point("there", b).unwrap();
    let scenario = d.scenario("here", "there").unwrap();
    let s = Session::open(&scenario, Opening::KeepTimeline, &SessionLimits::default()).unwrap();
    assert_eq!(route(&s).first().map(String::as_str), Some("here"));
}

/// The paper scenario with another timeline, as an upload.
fn paper_with(timeline: Vec<sculpt_scenario::Step>) -> Scenario {
    let paper = bundled("paper");
    let text = paper.to_ron(&timeline, &[]);
    Scenario::parse_uploaded(&text, "timeline.ron").unwrap_or_else(|e| panic!("{e}"))
}

fn pair_step(s: &Scenario, f: &str, t: &str) -> sculpt_scenario::Step {
    let id = |n: &str| sculpt_advice::StateId(s.world().via_point_id(n).unwrap().0);
    sculpt_scenario::Step::Advise(sculpt_advice::Advice::Pair {
        state: id(f),
        target: id(t),
    })
}

#[test]
fn loaded_steps_of_any_shape_are_redone_exactly() {
    use sculpt_scenario::Step::{Converge, Explore, Sweeps};
    let paper = bundled("paper");
    let scenario = paper_with(vec![
        Converge("a".into()),
        pair_step(&paper, "start", "west-office"),
        Sweeps(3),
        pair_step(&paper, "hall-w", "start"),
        Converge("b".into()),
    ]);
    let mut s = Session::open(&scenario, Opening::KeepTimeline, &SessionLimits::default()).unwrap();
    // The group is shown typed, by names.
    let shown = s.snapshot(false).timeline.steps[1].action.clone();
    let advise = |state: &str, action: &str| NamedStep::Advise {
        recommendation: pair(state, action),
    };
    assert_eq!(
        shown,
        ActionView::Scenario {
            steps: vec![
                advise("start", "west-office"),
                NamedStep::Sweeps { count: 3 },
                advise("hall-w", "start"),
                NamedStep::Converge { label: "b".into() },
            ]
        }
    );
    let before = learning(&s);
    s.undo().unwrap();
    assert_eq!(route(&s), A);
    s.redo().unwrap();
    assert_eq!(learning(&s).pairs, before.pairs);
    assert_eq!(learning(&s).curves, before.curves);
    // An exploration step of a loaded timeline is redone as it was, not
    // as a new exploration of as many episodes.
    let learnt = bundled("learnt-p");
    let text = learnt.to_ron(&[Converge("a".into()), Explore(37, "e".into())], &[]);
    let scenario = Scenario::parse_uploaded(&text, "e.ron").unwrap();
    let mut s = Session::open(&scenario, Opening::KeepTimeline, &SessionLimits::default()).unwrap();
    let before = learning(&s);
    s.undo().unwrap();
    s.redo().unwrap();
    assert_eq!(learning(&s).pairs, before.pairs);
    assert_eq!(learning(&s).executions, before.executions);
}

#[test]
fn a_long_timeline_opens_folded_with_room_to_go_on() {
    use sculpt_scenario::Step::Converge;
    let paper = bundled("paper");
    let mut timeline = vec![Converge("a".into())];
    for i in 0..9 {
        let (f, t) = PAIRS[i % PAIRS.len()];
        timeline.push(pair_step(&paper, f, t));
        timeline.push(Converge(format!("p{i}")));
    }
    let scenario = paper_with(timeline);
    let limits = SessionLimits {
        max_steps: 4,
        ..SessionLimits::default()
    };
    let full = Session::open(&scenario, Opening::KeepTimeline, &SessionLimits::default()).unwrap();
    let mut s = Session::open(&scenario, Opening::KeepTimeline, &limits).unwrap();
    let steps = s.snapshot(false).timeline.steps;
    assert_eq!(steps.len(), 4, "the first 7 phases folded into the start");
    assert_eq!(learning(&s).pairs, learning(&full).pairs);
    // Room: undo, and one more step fits again.
    s.undo().unwrap();
    s.advise(&pair("start", "west-office")).unwrap();
    assert_eq!(
        s.advise(&pair("start", "west-office"))
            .unwrap_err()
            .code()
            .as_str(),
        "timeline_full"
    );
}

#[test]
fn a_scenarios_budgets_are_held_to_the_sessions_limits() {
    use sculpt_scenario::Step::{Converge, Sweeps};
    let paper = bundled("paper");
    let scenario = paper_with(vec![
        Converge("a".into()),
        Sweeps(1_000_000),
        Converge("b".into()),
    ]);
    let e = Session::open(&scenario, Opening::KeepTimeline, &SessionLimits::default()).unwrap_err();
    assert_eq!(e.code().as_str(), "out_of_range");
    assert!(e.to_string().contains("Sweeps = 1000000"), "{e}");
    // Fresh, the timeline is not run: it opens.
    assert!(Session::open(&scenario, Opening::Fresh, &SessionLimits::default()).is_ok());
    let text = paper
        .to_ron(paper.timeline(), paper.expect())
        .replace("max_sweeps: 100000", "max_sweeps: 100000000");
    let greedy = Scenario::parse_uploaded(&text, "budget.ron").unwrap();
    let e = Session::open(&greedy, Opening::Fresh, &SessionLimits::default()).unwrap_err();
    assert!(
        e.to_string().contains("learning.max_sweeps = 100000000"),
        "{e}"
    );
}

#[test]
fn a_session_that_would_not_load_is_not_saved() {
    // A feature target is learnt by exploring; before any exploration the
    // scenario it would write has no Explore step and does not load.
    let feature = bundled("feature-target");
    let mut s = open(&feature);
    let e = s.to_ron().unwrap_err();
    assert_eq!(e.code().as_str(), "not_savable");
    assert!(e.to_string().contains("Explore"), "{e}");
    s.explore(20, &mut |_, _| {}).unwrap();
    let saved = s.to_ron().unwrap();
    assert!(Scenario::parse_uploaded(&saved, "f.ron").is_ok());
}

#[test]
fn a_long_unknown_name_gets_no_hint_and_is_shortened() {
    let paper = bundled("paper");
    let mut s = open(&paper);
    let long = "hall-".repeat(10_000);
    let e = s.advise(&pair("start", &long)).unwrap_err();
    assert_eq!(e.code().as_str(), "unknown_via_point");
    assert!(e.hint().is_none());
    assert!(e.to_string().len() < 200, "{}", e.to_string().len());
}

/// The hint for an unknown via-point does not depend on the order of the
/// session's name index (a `HashMap`, whose order differs from one session
/// to the next): ranked by edit distance, ties by name.
#[test]
fn hints_for_a_typo_are_the_same_in_every_session() {
    let paper = bundled("paper");
    for _ in 0..20 {
        let mut s = open(&paper);
        match s.advise(&pair("hall-x", "start")).unwrap_err() {
            SessionError::UnknownViaPoint { known, .. } => {
                assert_eq!(known, ["hall-e", "hall-n", "hall-s"]);
            }
            e => panic!("{e}"),
        }
    }
}
