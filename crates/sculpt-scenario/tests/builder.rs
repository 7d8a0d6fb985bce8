//! Scenarios built in code: validated as files are, written back as files
//! that load to the same scenario, and refused with the same errors.

use sculpt_advice::RewardModel;
use sculpt_learn::{LearnParams, Update};
use sculpt_scenario::{
    NamedCheck, Problem, Recommendation, Scenario, ScenarioBuilder, ScenarioError,
};
use sculpt_topo::{ExecutionModel, WorkLimits};

/// A 20×40 grid of two rooms joined by two doors, in 20×20 maps.
fn rooms() -> Vec<String> {
    (0..20)
        .map(|r| {
            (0..40)
                .map(|c| {
                    if c == 20 && r != 5 && r != 15 {
                        '#'
                    } else {
                        '.'
                    }
                })
                .collect()
        })
        .collect()
}

fn two_rooms() -> ScenarioBuilder {
    Scenario::builder("two-rooms")
        .description("two rooms, two doors")
        .grid_world(rooms(), (20, 20))
        .auto_linkage(true)
        .via_point("west", 10, 3)
        .via_point("north", 2, 10)
        .via_point("east", 10, 36)
        .reach("west", "east")
        .known(&ExecutionModel::LengthDecay { per_cell: 0.99 })
        .seed(3)
}

#[test]
fn a_built_scenario_is_the_file_it_writes() {
    let built = two_rooms()
        .converge("plain")
        .advise(Recommendation::Pair {
            state: "west".into(),
            action: "north".into(),
        })
        .converge("advised")
        .expect("plain", NamedCheck::ReachesTarget)
        .expect(
            "advised",
            NamedCheck::PassesThrough {
                state: "north".into(),
            },
        )
        .expect("advised", NamedCheck::LoopFree)
        .build()
        .unwrap_or_else(|e| panic!("{e}"));
    // Linkage via-points were placed on the shared border.
    assert!(built.world().via_point_count() > 3);
    let ron = built.to_ron(built.timeline(), built.expect());
    let parsed = Scenario::parse_uploaded(&ron, "two-rooms.ron").unwrap_or_else(|e| panic!("{e}"));
    let (a, b) = (built.replay().unwrap(), parsed.replay().unwrap());
    assert!(a.passed(), "{:?}", a.verdicts);
    assert_eq!(a.phases, b.phases, "the same phases, bit for bit");
    assert_eq!(a.verdicts, b.verdicts);
    assert_eq!(parsed.to_ron(parsed.timeline(), parsed.expect()), ron);
    assert_eq!(built.name(), "two-rooms");
    assert_eq!(built.description(), "two rooms, two doors");
    assert_eq!(built.seed(), 3);
}

#[test]
fn every_section_is_carried() {
    let params = LearnParams {
        gamma: 0.8,
        alpha_v: 0.5,
        update: Update::InPlace,
        ..LearnParams::PAPER
    };
    let s = two_rooms()
        .final_reward(10.0)
        .avoid("north", -1.0)
        .learning(&params)
        .rewards(&RewardModel::Generic { k: 0.01 })
        .learnt(
            &ExecutionModel::LengthDecay { per_cell: 0.98 },
            (2.0, 1.0),
            0.3,
            20,
            2,
        )
        .explore(5, "explored")
        .build()
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.task().final_reward, 10.0);
    assert_eq!(s.task().avoid.len(), 1);
    assert_eq!(s.params(), params);
    assert!(matches!(s.model(), RewardModel::Generic { k } if *k == 0.01));
    match s.probabilities() {
        sculpt_scenario::ProbabilitySource::Learnt { prior, explore } => {
            assert_eq!(*prior, (2.0, 1.0));
            assert_eq!(
                (explore.epsilon, explore.max_steps, explore.sweeps_per_step),
                (0.3, 20, 2)
            );
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(s.timeline().len(), 1);
}

fn refusal(b: ScenarioBuilder) -> String {
    match b.build() {
        Ok(_) => panic!("accepted"),
        Err(e @ ScenarioError::Invalid { .. }) => e.to_string(),
        Err(e) => panic!("another error: {e:?}"),
    }
}

#[test]
fn a_builder_is_refused_as_a_file_would_be() {
    let unknown = refusal(two_rooms().reach("west", "eest").converge("a"));
    assert!(
        unknown.starts_with("two-rooms (built):1:1: unknown via-point \"eest\""),
        "{unknown}"
    );
    assert!(unknown.contains("did you mean \"east\""), "{unknown}");
    let pair = refusal(two_rooms().converge("a").advise(Recommendation::Pair {
        state: "west".into(),
        action: "east".into(),
    }));
    assert!(pair.contains("not applicable"), "{pair}");
    let epsilon = refusal(
        two_rooms()
            .learnt(&ExecutionModel::Deterministic, (1.0, 1.0), 2.0, 10, 1)
            .explore(3, "e"),
    );
    assert!(epsilon.contains("epsilon = 2"), "{epsilon}");
    let phase = refusal(two_rooms().converge("a").expect("b", NamedCheck::Converged));
    assert!(phase.contains("no phase \"b\""), "{phase}");
    let empty = refusal(two_rooms());
    assert!(empty.contains("timeline is empty"), "{empty}");
    let nan = refusal(two_rooms().final_reward(f64::NAN).converge("a"));
    assert!(nan.contains("final_reward"), "{nan}");
    let per_pair = refusal(
        two_rooms()
            .known(&ExecutionModel::PerPair(vec![1.0]))
            .converge("a"),
    );
    assert!(per_pair.contains("per-pair execution model"), "{per_pair}");
    let tiny = refusal(
        two_rooms()
            .converge("a")
            .within(WorkLimits { max_bytes: 1000 }),
    );
    assert!(tiny.contains("too large to build"), "{tiny}");
    let rows = refusal(
        two_rooms()
            .grid_world(vec!["..x".into()], (20, 20))
            .converge("a"),
    );
    assert!(rows.contains("expected '#' or '.'"), "{rows}");
    // The kinds, as a program reads them.
    let kind = |b: ScenarioBuilder| b.build().unwrap_err().problem().cloned();
    assert_eq!(
        kind(
            two_rooms()
                .grid_world(vec!["..x".into()], (20, 20))
                .converge("a")
        ),
        Some(Problem::BadGrid)
    );
    assert_eq!(
        kind(two_rooms().grid_world(vec![], (20, 20)).converge("a")),
        Some(Problem::Missing)
    );
    assert_eq!(
        kind(
            two_rooms()
                .converge("a")
                .within(WorkLimits { max_bytes: 1000 })
        ),
        Some(Problem::TooLarge)
    );
    assert_eq!(
        kind(
            two_rooms()
                .known(&ExecutionModel::PerPair(vec![]))
                .converge("a")
        ),
        Some(Problem::Conflict)
    );
    assert!(
        matches!(kind(two_rooms().reach("west", "eest").converge("a")), Some(Problem::UnknownName { closest, .. }) if closest == ["east", "west"])
    );
}
