//! Exact behaviour that the mutation run of `docs/mutants.md` found
//! unpinned: error codes, revisions, labels, the session's budgets at
//! their boundaries, drafts' names, refusals of loaded steps, and undo to
//! the start after the first checkpoint has left the recent window.

use sculpt_scenario::Step::{Converge, Explore, Sweeps};
use sculpt_scenario::{Scenario, Step};
use sculpt_session::*;
use sculpt_topo::{ExecutionModel, WorkLimits};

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

fn open(scenario: &Scenario) -> Session<'_> {
    Session::open(scenario, Opening::Fresh, &SessionLimits::default()).unwrap()
}

fn learning(s: &Session<'_>) -> LearningView {
    s.snapshot(false).learning.expect("a task")
}

fn labels(s: &Session<'_>) -> Vec<String> {
    let t = s.snapshot(false).timeline;
    t.steps.into_iter().map(|x| x.label).collect()
}

/// `scenario` with another timeline, as an upload.
fn with_timeline(scenario: &Scenario, timeline: &[Step]) -> Scenario {
    let text = scenario.to_ron(timeline, &[]);
    Scenario::parse_uploaded(&text, "timeline.ron").unwrap_or_else(|e| panic!("{e}"))
}

fn pair_step(s: &Scenario, f: &str, t: &str) -> Step {
    let id = |n: &str| sculpt_advice::StateId(s.world().via_point_id(n).unwrap().0);
    Step::Advise(sculpt_advice::Advice::Pair {
        state: id(f),
        target: id(t),
    })
}

fn state_step(s: &Scenario, state: &str) -> Step {
    let id = |n: &str| sculpt_advice::StateId(s.world().via_point_id(n).unwrap().0);
    Step::Advise(sculpt_advice::Advice::State {
        state: id(state),
        from: None,
    })
}

fn out_of_range(e: &SessionError) -> (&'static str, u64, String) {
    match e {
        SessionError::OutOfRange {
            what,
            value,
            expected,
        } => (what, *value, expected.clone()),
        e => panic!("not out of range: {e:?}"),
    }
}

#[test]
fn error_codes_print_their_names_and_say_which_are_conflicts() {
    let conflicts: Vec<&str> = ErrorCode::ALL
        .iter()
        .filter(|c| c.is_conflict())
        .map(|c| c.as_str())
        .collect();
    assert_eq!(
        conflicts,
        [
            "nothing_to_undo",
            "nothing_to_redo",
            "nothing_to_explore",
            "timeline_full",
            "no_task",
            "not_savable",
        ]
    );
    assert!(!ErrorCode::UnknownViaPoint.is_conflict());
    assert!(ErrorCode::TimelineFull.is_conflict());
    assert_eq!(ErrorCode::NoTask.to_string(), "no_task");
    assert_eq!(
        format!("{}", ErrorCode::UnknownViaPoint),
        "unknown_via_point"
    );
    for code in ErrorCode::ALL {
        assert_eq!(code.to_string(), code.as_str());
    }
}

#[test]
fn revisions_start_at_zero_and_set_revision_sets_both() {
    let paper = bundled("paper");
    let mut s = open(&paper);
    assert_eq!((s.revision(), s.world_revision()), (0, 0));
    s.set_revision(7);
    assert_eq!((s.revision(), s.world_revision()), (7, 7));
    let snap = s.snapshot(false);
    assert_eq!((snap.revision, snap.world_revision), (7, 7));
    // Advice changes the revision, not the world's.
    s.advise(&pair("start", "west-office")).unwrap();
    assert_eq!((s.revision(), s.world_revision()), (8, 7));
    let snap = s.snapshot(false);
    assert_eq!((snap.revision, snap.world_revision), (8, 7));
}

#[test]
fn a_fresh_session_cannot_undo_and_an_undone_step_keeps_its_label() {
    let paper = bundled("paper");
    let mut s = open(&paper);
    let t = s.snapshot(false).timeline;
    assert_eq!(t.steps.len(), 1);
    assert!(!t.can_undo);
    s.advise(&pair("start", "west-office")).unwrap();
    assert!(s.snapshot(false).timeline.can_undo);
    s.undo().unwrap();
    let t = s.snapshot(false).timeline;
    assert!(!t.can_undo);
    assert_eq!(t.redo.len(), 1);
    assert_eq!(t.redo[0].label, "advice-1");
    assert_eq!(
        t.redo[0].action,
        ActionView::Advice {
            advice: pair("start", "west-office")
        }
    );
    assert_eq!(t.redo[0].route, None);
    s.redo().unwrap();
    assert_eq!(labels(&s), ["initial", "advice-1"]);
}

/// A new step's label `what-N` skips the labels a loaded timeline already
/// uses, upwards.
#[test]
fn a_new_label_skips_the_taken_ones_upwards() {
    let paper = bundled("paper");
    let scenario = with_timeline(
        &paper,
        &[
            Converge("a".into()),
            pair_step(&paper, "start", "west-office"),
            Converge("advice-2".into()),
        ],
    );
    let mut s = Session::open(&scenario, Opening::KeepTimeline, &SessionLimits::default()).unwrap();
    assert_eq!(labels(&s), ["a", "advice-2"]);
    // Step 2 would be `advice-2`, which is taken: `advice-3`.
    s.advise(&pair("hall-w", "start")).unwrap();
    assert_eq!(labels(&s), ["a", "advice-2", "advice-3"]);
    s.advise(&pair("hall-w", "hall-s")).unwrap();
    assert_eq!(labels(&s), ["a", "advice-2", "advice-3", "advice-4"]);
}

/// An `Explore` group of a loaded timeline is shown as an exploration,
/// with its episodes.
#[test]
fn a_loaded_exploration_is_shown_as_one() {
    let learnt = bundled("learnt-p");
    let scenario = with_timeline(&learnt, &[Converge("a".into()), Explore(7, "e".into())]);
    let s = Session::open(&scenario, Opening::KeepTimeline, &SessionLimits::default()).unwrap();
    let t = s.snapshot(false).timeline;
    assert_eq!(t.steps.len(), 2);
    assert_eq!(t.steps[0].action, ActionView::Start);
    assert_eq!(t.steps[1].action, ActionView::Explore { episodes: 7 });
    assert_eq!(t.steps[1].label, "e");
}

#[test]
fn exploration_requests_up_to_the_limit_are_accepted() {
    let learnt = bundled("learnt-p");
    let limits = SessionLimits {
        max_episodes: 4,
        ..SessionLimits::default()
    };
    let mut s = Session::open(&learnt, Opening::Fresh, &limits).unwrap();
    let e = s.explore(5, &mut |_, _| {}).unwrap_err();
    assert_eq!(
        out_of_range(&e),
        ("episodes", 5, "1 to 4".to_string()),
        "{e}"
    );
    assert_eq!(s.revision(), 0);
    let mut seen = Vec::new();
    s.explore(4, &mut |done, of| seen.push((done, of))).unwrap();
    // 4 episodes in 4 chunks of 1 (at most 20 chunks).
    assert_eq!(seen, [(0, 4), (1, 4), (2, 4), (3, 4), (4, 4)]);
    assert_eq!(
        s.snapshot(false).timeline.steps[1].action,
        ActionView::Explore { episodes: 4 }
    );
}

/// A loaded timeline may hold 8 steps per step of the session's limit,
/// and no more.
#[test]
fn a_loaded_timeline_of_eight_steps_per_step_kept_opens() {
    let paper = bundled("paper");
    let limits = SessionLimits {
        max_steps: 2,
        ..SessionLimits::default()
    };
    let converges = |n: usize| -> Vec<Step> { (0..n).map(|i| Converge(format!("c{i}"))).collect() };
    let sixteen = with_timeline(&paper, &converges(16));
    let s = Session::open(&sixteen, Opening::KeepTimeline, &limits).unwrap();
    assert_eq!(labels(&s), ["c14", "c15"], "folded to two steps");
    let seventeen = with_timeline(&paper, &converges(17));
    let e = Session::open(&seventeen, Opening::KeepTimeline, &limits).unwrap_err();
    assert_eq!(
        out_of_range(&e),
        ("timeline steps", 17, "at most 16 in a session".to_string())
    );
    assert_eq!(
        e.to_string(),
        "timeline steps = 17: expected at most 16 in a session"
    );
}

#[test]
fn a_loaded_exploration_may_ask_for_the_limit_and_no_more() {
    let learnt = bundled("learnt-p");
    let limits = SessionLimits {
        max_episodes: 6,
        ..SessionLimits::default()
    };
    let at = with_timeline(&learnt, &[Converge("a".into()), Explore(6, "e".into())]);
    let s = Session::open(&at, Opening::KeepTimeline, &limits).unwrap();
    assert_eq!(
        s.snapshot(false).timeline.steps[1].action,
        ActionView::Explore { episodes: 6 }
    );
    let above = with_timeline(&learnt, &[Converge("a".into()), Explore(7, "e".into())]);
    let e = Session::open(&above, Opening::KeepTimeline, &limits).unwrap_err();
    assert_eq!(
        out_of_range(&e),
        ("Explore episodes", 7, "at most 6 in a session".to_string())
    );
}

#[test]
fn a_loaded_sweeps_step_may_ask_for_the_limit_and_no_more() {
    // The paper scenario with a sweep budget of 300: `Sweeps(300)` is
    // within a session limit of 300, `Sweeps(301)` is not.
    let paper = bundled("paper");
    let text = paper
        .to_ron(paper.timeline(), &[])
        .replace("max_sweeps: 100000", "max_sweeps: 300");
    let small = Scenario::parse_uploaded(&text, "small.ron").unwrap();
    assert_eq!(small.params().max_sweeps, 300);
    let limits = SessionLimits {
        max_sweeps: 300,
        ..SessionLimits::default()
    };
    let at = with_timeline(
        &small,
        &[Converge("a".into()), Sweeps(300), Converge("b".into())],
    );
    let s = Session::open(&at, Opening::KeepTimeline, &limits).unwrap();
    assert_eq!(labels(&s), ["a", "b"]);
    let above = with_timeline(
        &small,
        &[Converge("a".into()), Sweeps(301), Converge("b".into())],
    );
    let e = Session::open(&above, Opening::KeepTimeline, &limits).unwrap_err();
    assert_eq!(
        out_of_range(&e),
        ("Sweeps", 301, "at most 300 in a session".to_string())
    );
}

/// An unknown name of exactly `HINTED_NAME_LEN` (64) characters is given
/// whole; one more character and it is cut to 64 and an ellipsis.
#[test]
fn an_unknown_name_is_shortened_only_above_64_characters() {
    assert_eq!(sculpt_topo::HINTED_NAME_LEN, 64);
    let paper = bundled("paper");
    let mut s = open(&paper);
    let name_of = |e: SessionError| match e {
        SessionError::UnknownViaPoint { name, .. } => name,
        e => panic!("{e}"),
    };
    let at = "x".repeat(64);
    assert_eq!(name_of(s.advise(&pair("start", &at)).unwrap_err()), at);
    let above = "x".repeat(65);
    assert_eq!(
        name_of(s.advise(&pair("start", &above)).unwrap_err()),
        format!("{at}…")
    );
}

/// After 17 steps the start's checkpoint is older than the 16 recent
/// ones; it is kept (the first step, a multiple of 16), so undoing to the
/// start restores it exactly.
#[test]
fn undo_back_to_the_start_after_the_recent_window_has_moved_on() {
    let paper = bundled("paper");
    let mut s = open(&paper);
    let before = learning(&s);
    let advice = [("start", "west-office"), ("hall-w", "start")];
    for i in 0..17 {
        let (f, t) = advice[i % 2];
        s.advise(&pair(f, t)).unwrap();
    }
    assert_eq!(s.snapshot(false).timeline.steps.len(), 18);
    for _ in 0..17 {
        s.undo().unwrap();
    }
    let after = learning(&s);
    assert_eq!(after.route, before.route);
    assert_eq!(after.pairs, before.pairs);
    assert_eq!(after.sweeps, before.sweeps);
    assert!(matches!(s.undo(), Err(SessionError::NothingToUndo)));
}

// ---- refusals of a person's step and of a loaded one ----

/// Two 50×50 maps with a wall down their shared border: `a` and `b` on
/// the left, `c` and `d` on the right, no path between the halves.
fn split_world() -> Scenario {
    let row = format!("{}##{}", ".".repeat(49), ".".repeat(49));
    Scenario::builder("split")
        .grid_world(vec![row; 50], (50, 50))
        .via_point("a", 25, 10)
        .via_point("b", 25, 30)
        .via_point("c", 25, 70)
        .via_point("d", 25, 90)
        .reach("a", "b")
        .known(&ExecutionModel::LengthDecay { per_cell: 0.995 })
        .converge("initial")
        .build()
        .unwrap_or_else(|e| panic!("{e}"))
}

/// A person's recommendation of a via-point that cannot be reached is
/// refused by names (`Unreachable`); the same advice in a loaded timeline
/// is the learner's error.
#[test]
fn an_unreachable_recommendation_is_refused_by_names_or_as_the_learners() {
    let split = split_world();
    let mut s = open(&split);
    let e = s
        .advise(&Recommendation::State {
            state: "c".into(),
            from: None,
        })
        .unwrap_err();
    assert!(
        matches!(&e, SessionError::Unreachable { state, from } if state == "c" && from == "a"),
        "{e:?}"
    );
    assert_eq!(e.code(), ErrorCode::Unreachable);
    assert_eq!(s.revision(), 0);
    let loaded = with_timeline(
        &split,
        &[
            Converge("initial".into()),
            state_step(&split, "c"),
            Converge("b".into()),
        ],
    );
    let e = Session::open(&loaded, Opening::KeepTimeline, &SessionLimits::default()).unwrap_err();
    assert!(
        matches!(
            &e,
            SessionError::Learn(sculpt_learn::LearnError::Advice(
                sculpt_advice::AdviceError::NoPath { .. }
            ))
        ),
        "{e:?}"
    );
    assert_eq!(e.code(), ErrorCode::LearningFailed);
}

// ---- drafts ----

#[test]
fn via_point_names_may_hold_underscores_and_hyphens() {
    let text = vec![".".repeat(100); 50].join("\n");
    let mut d = Draft::from_map_text("lab", &text).unwrap();
    d.add_via_point("west-1", [25, 10]).unwrap();
    d.add_via_point("east_2", [25, 90]).unwrap();
    d.add_via_point("a-b_c", [10, 40]).unwrap();
    let names: Vec<String> = d
        .snapshot(true)
        .world
        .unwrap()
        .via_points
        .into_iter()
        .filter(|v| !v.linkage)
        .map(|v| v.name)
        .collect();
    assert_eq!(names, ["west-1", "east_2", "a-b_c"]);
    for bad in ["a b", "a.b", "é", ""] {
        let e = d.add_via_point(bad, [20, 20]).unwrap_err();
        assert!(
            matches!(&e, SessionError::InvalidEdit(InvalidEdit::BadName(n)) if n == bad),
            "{bad:?}: {e:?}"
        );
    }
}

#[test]
fn a_drafts_name_keeps_letters_digits_underscores_and_hyphens() {
    let text = vec![".".repeat(50); 50].join("\n");
    let name = |n: &str| {
        Draft::from_map_text(n, &text)
            .unwrap()
            .snapshot(false)
            .scenario
            .name
    };
    assert_eq!(name("my map_v2-b.txt"), "my-map_v2-b-txt");
    assert_eq!(name("a b"), "a-b");
    assert_eq!(name(""), "map");
}

#[test]
fn a_draft_keeps_its_work_limits() {
    let text = vec![".".repeat(50); 50].join("\n");
    assert_eq!(
        Draft::from_map_text("lab", &text).unwrap().limits(),
        WorkLimits::DEFAULT
    );
    let small = WorkLimits { max_bytes: 1 << 30 };
    let d = Draft::from_map_text_within("lab", &text, &small).unwrap();
    assert_eq!(d.limits(), small);
    assert_eq!(d.limits().max_bytes, 1_073_741_824);
}
