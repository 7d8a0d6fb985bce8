//! One step of an agent ([`EnvLayout`]) on the paper world: the layout, an
//! invalid action, a failure that stays, the reward paid on success (task
//! and user), truncation at exactly the step limit, and both autoreset
//! modes.

mod common;

use common::{paper_world, state};
use sculpt_advice::StateId;
use sculpt_learn::{Autoreset, EnvLayout, Task, model_probabilities};
use sculpt_topo::{ExecutionModel, Simulator};

#[test]
fn steps_pay_on_success_and_stay_on_failure() {
    let world = paper_world();
    let graph = common::graph(&world);
    let (start, target) = (state(&world, "start"), state(&world, "target"));
    let layout = EnvLayout::new(&graph, &Task::reach(start, target));
    assert_eq!(layout.states(), graph.states());
    assert_eq!(layout.pairs(), graph.pair_count());
    assert_eq!(layout.start(), start);
    assert!(layout.is_goal(target) && !layout.is_goal(start));
    let width = (0..graph.states() as u32)
        .map(|s| graph.n_actions(StateId(s)))
        .max()
        .unwrap();
    assert_eq!(layout.width(), width);
    assert_eq!(layout.targets(start), graph.targets(start));
    let mut mask = vec![0i8; width];
    layout.mask_into(start, &mut mask);
    let d = graph.n_actions(start);
    assert_eq!(mask.iter().filter(|&&m| m == 1).count(), d);
    assert!(mask[..d].iter().all(|&m| m == 1));
    assert_eq!(layout.pair_of(start, d as i64), None);
    assert_eq!(layout.pair_of(start, -1), None);
    assert_eq!(
        layout.pair_of(start, 0).unwrap().get(),
        layout.first_pair(start)
    );

    let p_model = ExecutionModel::LengthDecay { per_cell: 0.995 };
    let mut sim = Simulator::new(&world, p_model.clone(), 3).unwrap();
    let user: Vec<f64> = (0..graph.pair_count()).map(|k| k as f64 * 1e-3).collect();
    // An index without a controller: stays, pays nothing, flagged.
    let s = layout.step(&mut sim, start, d as i64, Some(&user)).unwrap();
    assert!(s.invalid && !s.success && s.at == start && s.reward() == 0.0);
    // Many tries of one action: successes pay r_τ + r_v and move, failures
    // stay and pay nothing.
    let (mut won, mut lost) = (0, 0);
    for _ in 0..400 {
        let s = layout.step(&mut sim, start, 0, Some(&user)).unwrap();
        let k = layout.pair_of(start, 0).unwrap().get();
        if s.success {
            won += 1;
            assert_eq!(s.at, StateId(graph.targets(start)[0]));
            assert_eq!(s.user_reward, user[k]);
            assert_eq!(s.reward(), s.task_reward + user[k]);
        } else {
            lost += 1;
            assert_eq!((s.at, s.reward()), (start, 0.0));
        }
    }
    let p = model_probabilities(&world, &graph, &p_model).unwrap();
    let pk = p.as_slice()[layout.first_pair(start)];
    assert!(
        pk < 1.0 && won > 0 && lost > 0,
        "P = {pk}: {won} won, {lost} lost"
    );
}

#[test]
fn truncation_and_both_autoreset_modes() {
    let world = paper_world();
    let graph = common::graph(&world);
    let (start, target) = (state(&world, "start"), state(&world, "target"));
    let layout = EnvLayout::new(&graph, &Task::reach(start, target));
    let mut sim = Simulator::new(&world, ExecutionModel::Deterministic, 1).unwrap();
    let bad = layout.width() as i64; // never a controller: the robot stays
    for mode in [Autoreset::NextStep, Autoreset::SameStep] {
        let mut ep = layout.episode();
        for i in 1..=3u32 {
            let a = layout
                .advance(&mut sim, &mut ep, bad, 3, mode, None)
                .unwrap();
            assert_eq!(a.truncated, i == 3, "{mode:?} step {i}");
            assert!(!a.terminated());
            if i == 3 && mode == Autoreset::SameStep {
                assert_eq!((a.terminal, ep.steps, ep.ended), (Some(start), 0, false));
            } else {
                assert_eq!(a.terminal, None);
            }
        }
        let a = layout
            .advance(&mut sim, &mut ep, bad, 3, mode, None)
            .unwrap();
        match mode {
            // The step after the end resets instead of acting.
            Autoreset::NextStep => {
                assert_eq!((a.step, a.obs, ep.steps), (None, start, 0));
            }
            // It acts: the first step of the next episode.
            Autoreset::SameStep => {
                assert!(a.step.is_some() && ep.steps == 1 && !a.truncated);
            }
        }
    }
    // Reaching the goal terminates; SameStep reports where it ended.
    let path = graph.fewest_hops(start, target).unwrap();
    let mut ep = layout.episode();
    for (i, k) in path.iter().enumerate() {
        let here = graph.source(*k);
        let a_idx = (k.get() - layout.first_pair(here)) as i64;
        let a = layout
            .advance(&mut sim, &mut ep, a_idx, 100, Autoreset::SameStep, None)
            .unwrap();
        let last = i + 1 == path.len();
        assert_eq!(a.terminated(), last);
        if last {
            assert_eq!((a.terminal, a.obs), (Some(target), start));
            assert_eq!(a.step.unwrap().task_reward, 1.0);
        }
    }
}
