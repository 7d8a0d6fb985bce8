//! The experiment on the bundled scenarios, and the verdict rules pinned on
//! made-up study numbers (a verdict must follow its numbers, and say no
//! when the effect is absent).

use sculpt_experiment::{
    ALONG_A, Budget, ClaimId, Condition, ExperimentError, NO_ADVICE, Robustness, RouteEnd, Setting,
    Study, TUNING, Verdict, advice_choice, along, figure4, study,
};
use sculpt_learn::optimal_learner;
use sculpt_scenario::Scenario;

fn scenario(name: &str) -> Scenario {
    Scenario::load(format!(
        "{}/../../scenarios/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn names(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn figure4_at_r1_has_three_different_paths_for_the_papers_reason() {
    let s = scenario("paper.ron");
    let f = figure4(&s, 1.0).unwrap();
    let (a, b, c) = (f.phase("a"), f.phase("b"), f.phase("c"));
    assert_eq!(
        names(&a.route.states),
        ["start", "hall-n", "hall-e", "target"]
    );
    assert_eq!(
        names(&b.route.states),
        ["start", "west-office", "hall-w", "hall-s", "target"]
    );
    assert_eq!(
        names(&c.route.states),
        ["start", "west-office", "hall-n", "hall-e", "target"]
    );
    assert_eq!(
        f.phase("naive").route.end,
        RouteEnd::Loop { at: "start".into() }
    );
    // Cells: the route's controllers joined, from the start's cell to the
    // target's.
    let cell = |n: &str| {
        let v = &s.world().via_points()[s.world().via_point_id(n).unwrap().0 as usize];
        (v.cell.row, v.cell.col)
    };
    assert_eq!(c.route.cells.first(), Some(&cell("start")));
    assert_eq!(c.route.cells.last(), Some(&cell("target")));
    assert!(
        c.route
            .cells
            .windows(2)
            .all(|w| w[0].0.abs_diff(w[1].0) <= 1 && w[0].1.abs_diff(w[1].1) <= 1)
    );
    for claim in f.claims(&s) {
        assert!(claim.holds(), "{claim:?}");
    }
    // (a) is optimal by value, (b) and (c) are worth less.
    assert!((a.true_value - f.optimal_value).abs() < 1e-12);
    assert!(b.true_value < a.true_value && c.true_value < a.true_value);
    // History of Figures 5 and 6: both pairs, sweep by sweep, advice 1
    // before advice 2.
    assert!(f.advice_sweeps[0] < f.advice_sweeps[1]);
    assert!(
        f.history
            .iter()
            .any(|h| h.pair == "2" && h.sweep > f.advice_sweeps[1])
    );
}

#[test]
fn at_r100_advice_one_cannot_tune_the_route() {
    let s = scenario("paper.ron");
    let f = figure4(&s, 100.0).unwrap();
    assert_eq!(f.phase("b").route.states, f.phase("a").route.states);
    let claims = f.claims(&s);
    let get = |id| claims.iter().find(|c| c.id == id).unwrap().holds();
    assert!(!get(ClaimId::AdviceOneGivesB));
    assert!(!get(ClaimId::DiscouragementReroutesC));
    assert!(get(ClaimId::BoundsKeepCLoopFree) && get(ClaimId::LoopWithoutBounds));
}

#[test]
fn a_scenario_of_another_shape_is_refused() {
    let e = figure4(&scenario("turtlebot3.ron"), 1.0).unwrap_err();
    assert!(matches!(e, ExperimentError::Shape { .. }), "{e}");
    assert!(e.to_string().contains("turtlebot3.ron"), "{e}");
}

/// The paper world's speed-up study, small: 16 seeds of 40 episodes.
fn small_study(s: &Scenario) -> Study {
    let p = s.known_probabilities().unwrap();
    let task = s.task().clone();
    let optimal = optimal_learner(s.graph(), &task, s.params(), &p).unwrap();
    let best = optimal.greedy_path(task.start).states;
    let setting = Setting {
        name: "paper world".into(),
        world: s.world(),
        graph: s.graph(),
        task,
        params: s.params(),
        execution: s.execution().clone(),
        p,
    };
    let advice = sculpt_experiment::Figure4Advice::of(s).unwrap();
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
            advice: vec![sculpt_advice::Advice::Pair {
                state: advice.first.0,
                target: advice.first.1,
            }],
        },
    ];
    let budget = Budget {
        seeds: 16,
        episodes: 40,
        ..Budget::DEFAULT
    };
    let robust = Robustness {
        seeds: 4,
        budgets: vec![20, 40],
        ..Robustness::paper()
    };
    study(&setting, &conditions, &budget, Some(&robust), &|_, _| {}).unwrap()
}

#[test]
fn the_study_is_deterministic_and_its_per_seed_records_add_up() {
    let s = scenario("paper.ron");
    let st = small_study(&s);
    assert_eq!(st, small_study(&s), "seeded: the same study twice");
    // The final reward is 3 controllers from the start along (a): no
    // learner's route can be it before sweep (execution) 3.
    assert_eq!(st.floor_sweeps, [3, 3]);
    assert_eq!(st.floor_executions, 3);
    for c in &st.conditions {
        assert_eq!(c.seeds.len(), 16);
        assert_eq!(c.final_routes.iter().map(|f| f.runs).sum::<usize>(), 16);
        assert!(c.final_routes.iter().filter(|f| f.is_reference).count() <= 1);
        for o in &c.seeds {
            assert!(o.regret >= 0.0 && o.final_route < c.final_routes.len());
            if o.time.settled {
                assert!(o.time.time >= st.floor_executions as f64, "{o:?}");
            }
        }
        // The summary is the seeds' own.
        let regrets: Vec<f64> = c.seeds.iter().map(|o| o.regret).collect();
        assert_eq!(
            c.regret.median,
            sculpt_experiment::stats::quantile(&regrets, 0.5).unwrap()
        );
        let reached = c.seeds.iter().filter(|o| o.time.settled).count();
        assert_eq!(c.time.settled, reached);
        // Within 2 % is looser than the route itself: at least as many
        // runs get there.
        assert!(c.sensitivity[3].settled >= c.sensitivity[0].settled);
    }
    let tuning = st.condition(TUNING).unwrap();
    assert_eq!(
        tuning.reference_route,
        ["start", "west-office", "hall-w", "hall-s", "target"]
    );
    // With P known the route is the reference at the floor without advice:
    // a speed-up cannot be tested there; tuning can (13 sweeps).
    let claims = st.claims();
    let known = |id, scope: &str| {
        claims
            .iter()
            .find(|c| c.id == id && c.scope.contains(scope))
            .unwrap()
            .verdict
    };
    assert_eq!(
        known(ClaimId::SpeedupSweeps, "synchronous"),
        Verdict::NotTestable
    );
    assert_eq!(known(ClaimId::TuningCostsTime, "synchronous"), Verdict::Yes);
    assert_eq!(tuning.known[0].sweeps_to_route, Some(13));
    // Robustness rows: per schedule, budget and advised condition.
    assert_eq!(st.robustness.len(), 2 * 2 * 2);
}

#[test]
fn the_advice_choice_is_disclosed_and_the_chosen_advice_reproduces_at_r1_only() {
    let s = scenario("paper.ron");
    let one = advice_choice(&s, 1.0).unwrap();
    assert!(one.chosen_reproduces, "{one:?}");
    assert!(one.three_paths >= 1 && one.three_paths <= one.second_candidates);
    assert!(one.reproducing.contains(&("hall-w".into(), "start".into())));
    assert!(one.first_through <= one.first_candidates);
    let hundred = advice_choice(&s, 100.0).unwrap();
    assert!(!hundred.chosen_reproduces);
    assert_eq!(hundred.all_three_paths, 0);
}

#[test]
fn routes_serialise_as_data() {
    let s = scenario("paper.ron");
    let f = figure4(&s, 1.0).unwrap();
    let v = serde_json::to_value(&f.phase("naive").route).unwrap();
    assert_eq!(v["end"], serde_json::json!({"kind": "loop", "at": "start"}));
    assert_eq!(v["states"][0], "start");
    assert_eq!(
        serde_json::to_value(&f.phase("a").route).unwrap()["end"],
        serde_json::json!({"kind": "goal"})
    );
}

/// `scenarios/generated.ron` is the generated world of seed 1, written by
/// `Generated::scenario` (rewrite it with `SCULPT_BLESS=1`), and loads to
/// the same world: the same via-points in the same order, the same
/// controllers.
#[test]
fn the_generated_world_is_the_bundled_scenario_file() {
    let g = sculpt_experiment::worlds::generated(1).unwrap();
    let s = g.scenario().unwrap();
    let text = s.to_ron(s.timeline(), s.expect());
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/generated.ron");
    if std::env::var_os("SCULPT_BLESS").is_some() {
        std::fs::write(&path, &text).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == text,
        "scenarios/generated.ron is stale: rewrite it with SCULPT_BLESS=1 cargo test -p sculpt-experiment --test experiment"
    );
    let loaded = Scenario::load(&path).unwrap();
    let cells = |w: &sculpt_topo::World| -> Vec<(String, usize, usize)> {
        w.via_points()
            .iter()
            .map(|v| (v.name.clone(), v.cell.row, v.cell.col))
            .collect()
    };
    assert_eq!(cells(loaded.world()), cells(&g.world));
    assert_eq!(loaded.graph().pair_count(), g.graph.pair_count());
    for k in 0..g.graph.pair_count() {
        let k = sculpt_advice::PairId(k as u32);
        assert_eq!(loaded.graph().target(k), g.graph.target(k));
    }
    assert_eq!(loaded.graph().states(), 57);
}
