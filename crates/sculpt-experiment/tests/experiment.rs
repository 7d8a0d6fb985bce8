//! The experiment on the bundled scenarios, and the verdict rules pinned on
//! made-up study numbers (a verdict must follow its numbers, and say no
//! when the effect is absent).

use sculpt_experiment::stats::{CensoredSummary, Outcome};
use sculpt_experiment::{
    ALONG_A, Budget, ClaimId, Comparison, ConditionResult, ExperimentError, NO_ADVICE, RouteEnd,
    Study, TUNING, figure4,
};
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
        assert!(claim.holds, "{claim:?}");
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
    let get = |id| claims.iter().find(|c| c.id == id).unwrap().holds;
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

fn condition(label: &str, settle: &[Option<f64>], sweeps: usize) -> ConditionResult {
    let outcomes: Vec<Outcome> = settle
        .iter()
        .map(|t| t.map_or(Outcome::censored(1000.0), Outcome::settled))
        .collect();
    ConditionResult {
        label: label.into(),
        reference_value: 0.5,
        reference_route: vec![],
        sweeps_to_criterion: [sweeps, sweeps],
        sweeps_to_tolerance: [10 * sweeps, 10 * sweeps],
        executions: CensoredSummary::new(&outcomes),
    }
}

fn study(
    other: &str,
    fast: &[Option<f64>],
    slow: &[Option<f64>],
    p: f64,
    sweeps: (usize, usize),
) -> Study {
    Study {
        world: "w".into(),
        size: (3, 4),
        budget: Budget::DEFAULT,
        conditions: vec![
            condition(NO_ADVICE, slow, sweeps.0),
            condition(other, fast, sweeps.1),
        ],
        comparisons: vec![Comparison {
            baseline: NO_ADVICE.into(),
            other: other.into(),
            log_rank: (9.0, p),
            fisher_p: 0.01,
        }],
    }
}

#[test]
fn speedup_verdicts_follow_the_numbers() {
    let fast = [Some(5.0), Some(6.0), Some(7.0)];
    let slow = [Some(50.0), None, None];
    let get = |st: &Study, id, scope: &str| {
        st.claims()
            .into_iter()
            .find(|c| c.id == id && c.scope.contains(scope))
            .unwrap()
            .holds
    };
    // Faster and significant: holds. The censored median of the baseline
    // counts as later than any settled one.
    let st = study(ALONG_A, &fast, &slow, 0.001, (5, 3));
    assert!(get(&st, ClaimId::SpeedupExecutions, "P learnt"));
    assert!(get(&st, ClaimId::SpeedupSweeps, "synchronous"));
    // Not significant: no, whatever the medians.
    assert!(!get(
        &study(ALONG_A, &fast, &slow, 0.2, (5, 3)),
        ClaimId::SpeedupExecutions,
        "P learnt"
    ));
    // Equal sweeps: no.
    assert!(!get(
        &study(ALONG_A, &fast, &slow, 0.001, (3, 3)),
        ClaimId::SpeedupSweeps,
        "in place"
    ));
    // Tuning costs time when the advised runs are the slow ones.
    let st = study(TUNING, &slow, &fast, 0.001, (3, 5));
    assert!(get(&st, ClaimId::TuningCostsTime, "P learnt"));
    assert!(get(&st, ClaimId::TuningCostsTime, "synchronous"));
    let st = study(TUNING, &fast, &slow, 0.001, (5, 3));
    assert!(!get(&st, ClaimId::TuningCostsTime, "P learnt"));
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
