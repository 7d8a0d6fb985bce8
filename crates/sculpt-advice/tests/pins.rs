//! Exact expectations for the parts of `sculpt-advice` that the learner's
//! tests do not pin on their own (found by `cargo mutants`, see
//! docs/mutants.md): the lower bound with a task reward, the discouragement
//! with a task reward, the potentials of potential shaping, the model's
//! checks and printing, `Bias::is_zero`, and the refusals of the graph
//! constructors. Every expected value is a literal worked out by hand.

use sculpt_advice::{
    AdviceError, Bias, Graph, PairContext, PairId, RewardModel, StateId, lower_bound, potentials,
};

fn id(k: u32) -> StateId {
    StateId(k)
}

/// `L(s, a) = −max_b Q(s, b) − r_τ(s, a)`, with a non-zero task reward of
/// either sign (values exact in binary).
#[test]
fn lower_bound_subtracts_the_task_reward() {
    assert_eq!(lower_bound(0.75, -0.25), -0.5);
    assert_eq!(lower_bound(2.0, 0.5), -2.5);
    assert_eq!(lower_bound(-1.0, 0.0), 1.0);
}

/// The discouragement's bound `L' = −max_{b≠a} Q(s, b) − r_τ(s, a)` takes
/// the task reward with its sign: `ω*(3) · L'` with `ω*(3) = 3/4`.
#[test]
fn discouragement_takes_the_task_reward_into_its_bound() {
    let ctx = |task_reward: f64| PairContext {
        bias: -3,
        gamma: 0.9,
        q: 0.5,
        max_q_other: 0.5,
        max_q: 0.5,
        task_reward,
    };
    // r_τ = −0.25: L' = −0.5 + 0.25 = −0.25, ω* L' = −0.1875 > ω_*(−3) = −0.3.
    assert_eq!(RewardModel::Paper.user_reward(&ctx(-0.25)), Some(-0.1875));
    // r_τ = +0.25: L' = −0.75, ω* L' = −0.5625 < −0.3, so ω_* wins.
    assert_eq!(RewardModel::Paper.user_reward(&ctx(0.25)), Some(-0.3));
    // r_τ = −1: L' = +0.5 > 0, clamped: a discouragement never rewards.
    assert_eq!(RewardModel::Paper.user_reward(&ctx(-1.0)), Some(0.0));
}

/// `Φ(t) = k · ω*(β(t))`, `β(t)` the sum of the *positive* biases of the
/// pairs into `t`. `0 → {1, 2}` and `3 → {1, 2}`: recommending `(0, a¹)`
/// once and `(3, a¹)` twice gives biases `+1, −1` at 0 and `+2, −2` at 3,
/// so `β(1) = 3`, `Φ(1) = k · 3/4`; state 2 only receives negative biases
/// and 0, 3 receive none: `Φ = 0`.
#[test]
fn potentials_sum_the_positive_biases_into_each_state() {
    let graph = Graph::from_adjacency(&[vec![1, 2], vec![], vec![], vec![1, 2]]).unwrap();
    let mut bias = Bias::new();
    bias.recommend(&graph, id(0), id(1)).unwrap();
    bias.recommend(&graph, id(3), id(1)).unwrap();
    bias.recommend(&graph, id(3), id(1)).unwrap();
    assert_eq!(bias.to_dense(&graph), [1, -1, 2, -2]);
    assert_eq!(potentials(2.0, &graph, &bias), [0.0, 1.5, 0.0, 0.0]);
    // A single positive bias: β(1) = 1, Φ(1) = k / 2.
    let mut once = Bias::new();
    once.recommend(&graph, id(0), id(1)).unwrap();
    assert_eq!(potentials(4.0, &graph, &once), [0.0, 2.0, 0.0, 0.0]);
    // No advice: every potential is 0, one per state.
    assert_eq!(potentials(4.0, &graph, &Bias::new()), [0.0; 4]);
}

/// `validate` accepts a finite `k ≥ 0` (0 included) and refuses the rest,
/// naming the parameter.
#[test]
fn model_parameters_are_checked() {
    for k in [0.0, 0.5, 30.0] {
        assert_eq!(RewardModel::Generic { k }.validate(), Ok(()));
        assert_eq!(RewardModel::Unbounded { k }.validate(), Ok(()));
        assert_eq!(RewardModel::Potential { k }.validate(), Ok(()));
    }
    assert_eq!(RewardModel::Paper.validate(), Ok(()));
    for k in [-1.0, f64::INFINITY, f64::NEG_INFINITY] {
        for model in [
            RewardModel::Generic { k },
            RewardModel::Unbounded { k },
            RewardModel::Potential { k },
        ] {
            assert_eq!(
                model.validate(),
                Err(AdviceError::InvalidParameter {
                    name: "k",
                    value: k,
                    expected: "a finite number >= 0",
                }),
                "{model:?}"
            );
        }
    }
    assert!(matches!(
        RewardModel::Generic { k: f64::NAN }.validate(),
        Err(AdviceError::InvalidParameter { name: "k", .. })
    ));
}

/// Which models keep user rewards within the bounds by construction, and
/// how each prints.
#[test]
fn models_say_whether_they_are_bounded_and_print_their_parameters() {
    struct Zero;
    impl sculpt_advice::UserRewardFn for Zero {
        fn user_reward(&self, _: &PairContext) -> f64 {
            0.0
        }
    }
    let custom = RewardModel::Custom(std::sync::Arc::new(Zero));
    let cases = [
        (RewardModel::Paper, true, "Paper"),
        (RewardModel::Generic { k: 0.5 }, true, "Generic { k: 0.5 }"),
        (
            RewardModel::Unbounded { k: 2.0 },
            false,
            "Unbounded { k: 2 }",
        ),
        (
            RewardModel::Potential { k: 30.0 },
            false,
            "Potential { k: 30 }",
        ),
        (custom, false, "Custom(..)"),
    ];
    for (model, bounded, printed) in cases {
        assert_eq!(model.is_bounded(), bounded, "{printed}");
        assert_eq!(format!("{model:?}"), printed);
    }
}

/// `is_zero`: true without advice, false after one recommendation, and true
/// again once every action at the state was recommended equally often (the
/// entries are kept, all zero).
#[test]
fn bias_is_zero_only_when_every_entry_is() {
    let graph = Graph::from_adjacency(&[vec![1, 2], vec![], vec![]]).unwrap();
    let mut bias = Bias::new();
    assert!(bias.is_zero());
    bias.recommend(&graph, id(0), id(1)).unwrap();
    assert!(!bias.is_zero());
    bias.recommend(&graph, id(0), id(2)).unwrap();
    assert_eq!(
        bias.entries().collect::<Vec<_>>(),
        [(PairId(0), 0), (PairId(1), 0)]
    );
    assert!(bias.is_zero());
}

/// The CSR constructor's refusals, each with its reason: offsets that do
/// not start at 0 (while ending right), offsets that end past the targets
/// (while starting right), decreasing offsets.
#[test]
fn malformed_csr_is_refused_with_its_reason() {
    let ends = AdviceError::Malformed("offsets must start at 0 and end at the number of pairs");
    // Starts at 1, ends at targets.len() = 2.
    assert_eq!(Graph::from_csr(vec![1, 2], vec![5, 6]), Err(ends.clone()));
    // Starts at 0, ends at 3 with two targets.
    assert_eq!(Graph::from_csr(vec![0, 3], vec![1, 2]), Err(ends.clone()));
    assert_eq!(Graph::from_csr(vec![], vec![]), Err(ends));
    // Row 1 would run from 2 back to 1.
    assert_eq!(
        Graph::from_csr(vec![0, 2, 1, 2], vec![1, 2]),
        Err(AdviceError::Malformed("offsets must not decrease"))
    );
    assert_eq!(
        Graph::from_csr(vec![0, 1, 1], vec![2]),
        Err(AdviceError::UnknownState {
            state: 2,
            states: 2
        })
    );
    assert_eq!(
        Graph::from_csr(vec![0, 0, 1], vec![1]),
        Err(AdviceError::SelfLoop { state: 1 })
    );
    assert_eq!(
        Graph::from_adjacency(&[vec![1], vec![2]]),
        Err(AdviceError::UnknownState {
            state: 2,
            states: 2
        })
    );
}

/// A state index equal to the number of states is out of range: `check`,
/// `applicable` and `pair` refuse it.
#[test]
fn the_state_one_past_the_last_is_unknown() {
    let graph = Graph::from_adjacency(&[vec![1], vec![0]]).unwrap();
    let unknown = AdviceError::UnknownState {
        state: 2,
        states: 2,
    };
    assert_eq!(graph.check(id(1)), Ok(()));
    assert_eq!(graph.check(id(2)), Err(unknown.clone()));
    assert_eq!(graph.applicable(id(2), id(0)), Err(unknown.clone()));
    assert_eq!(graph.applicable(id(0), id(2)), Err(unknown));
    assert_eq!(graph.pair(id(2), id(0)), None);
    assert_eq!(
        graph.applicable(id(1), id(1)),
        Err(AdviceError::NotApplicable {
            state: 1,
            target: 1
        })
    );
}
