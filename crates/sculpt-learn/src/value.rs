//! True values: what a route is worth under the *true* success probabilities
//! and the task reward alone (no user reward), the yardstick of "learning is
//! over" and of "the best path".

use sculpt_advice::{Advice, Graph, StateId};

use crate::{LearnError, LearnParams, PathEnd, Probabilities, Task, TaskLearner};

/// The task reward `r_τ(s, a^t)`: `R` into a goal, the avoid reward of `t`,
/// and the intermediate reward of the pair.
pub fn task_reward(task: &Task, s: StateId, t: StateId) -> f64 {
    let goal = if task.goals.contains(&t) {
        task.final_reward
    } else {
        0.0
    };
    let avoid: f64 = task.avoid.iter().filter(|a| a.0 == t).map(|a| a.1).sum();
    let extra: f64 = task
        .intermediate
        .iter()
        .filter(|i| (i.0, i.1) == (s, t))
        .map(|i| i.2)
        .sum();
    goal + avoid + extra
}

/// The expected discounted task reward from `states[0]` of a robot that
/// follows the route `states` (each controller retried where it failed, as
/// the model has it: a failure leaves the robot where it was), under the
/// success probabilities `p`. A route that ends at a goal is evaluated
/// backwards exactly: `V(s_i) = P_i (r_i + γ V(s_{i+1})) / (1 − γ (1 − P_i))`.
/// A route that loops back to `back` is evaluated on its cycle by fixed-point
/// iteration to 1e-14 (a contraction by γ); a dead end is worth 0 there.
pub fn route_value(
    graph: &Graph,
    task: &Task,
    p: &Probabilities,
    gamma: f64,
    states: &[StateId],
    end: PathEnd,
) -> f64 {
    let step = |s: StateId, t: StateId, v_next: f64, v_here: f64| -> f64 {
        let k = graph.pair(s, t).expect("route steps are pairs");
        let pk = p.as_slice()[k.get()];
        pk * (task_reward(task, s, t) + gamma * v_next) + (1.0 - pk) * gamma * v_here
    };
    let n = states.len();
    let mut v = vec![0.0; n];
    match end {
        PathEnd::Goal | PathEnd::DeadEnd => {
            for i in (0..n.saturating_sub(1)).rev() {
                let k = graph
                    .pair(states[i], states[i + 1])
                    .expect("route steps are pairs");
                let pk = p.as_slice()[k.get()];
                let r = task_reward(task, states[i], states[i + 1]);
                v[i] = pk * (r + gamma * v[i + 1]) / (1.0 - gamma * (1.0 - pk));
            }
        }
        PathEnd::Loop(back) => {
            let j = states
                .iter()
                .position(|&s| s == back)
                .expect("loops close on the route");
            for _ in 0..100_000 {
                let mut change = 0.0f64;
                for i in (0..n).rev() {
                    let (t, v_next) = if i + 1 < n {
                        (states[i + 1], v[i + 1])
                    } else {
                        (back, v[j])
                    };
                    let new = step(states[i], t, v_next, v[i]);
                    change = change.max((new - v[i]).abs());
                    v[i] = new;
                }
                if change < 1e-14 {
                    break;
                }
            }
        }
    }
    v.first().copied().unwrap_or(0.0)
}

/// The optimal value of every state under the task reward alone: the
/// learner without advice (paper model), run to 1e-13.
pub fn optimal_learner<'g>(
    graph: &'g Graph,
    task: &Task,
    params: LearnParams,
    p: &Probabilities,
) -> Result<TaskLearner<'g>, LearnError> {
    let params = LearnParams {
        tolerance: 1e-13,
        max_sweeps: params.max_sweeps.max(1_000_000),
        ..params
    };
    let mut l = TaskLearner::new(
        graph,
        task.clone(),
        params,
        sculpt_advice::RewardModel::Paper,
    )?;
    l.run(p)?;
    Ok(l)
}

/// The true value of `learner`'s greedy route from the task's start under
/// `p` (task reward only).
pub fn greedy_value(learner: &TaskLearner<'_>, p: &Probabilities) -> f64 {
    let path = learner.greedy_path(learner.task().start);
    route_value(
        learner.graph(),
        learner.task(),
        p,
        learner.params().gamma,
        &path.states,
        path.end,
    )
}

/// What [`sweeps_to_value`] measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SweepsToValue {
    /// The first sweep after which the greedy route's true value stayed at
    /// or above `(1 − within) · reference` until the run stopped.
    pub to_criterion: usize,
    /// Sweeps until the run met its tolerance (or its budget).
    pub to_tolerance: usize,
    /// Whether the tolerance was met.
    pub converged: bool,
}

/// Learning speed, P known: runs `learner` (advice already given) sweep by
/// sweep to its tolerance and reports when the greedy route's *true* value
/// (under `p`, the true probabilities, which the learner also uses) came
/// within `within` of `reference` for good.
pub fn sweeps_to_value(
    learner: &mut TaskLearner<'_>,
    p: &Probabilities,
    reference: f64,
    within: f64,
) -> Result<SweepsToValue, LearnError> {
    let mut last_outside = 0;
    loop {
        let s = learner.sweep(p)?;
        if greedy_value(learner, p) < (1.0 - within) * reference {
            last_outside = s.sweep;
        }
        let tolerance = learner.params().tolerance;
        let converged = s.max_dq < tolerance && s.max_drv < tolerance;
        if converged || s.sweep >= learner.params().max_sweeps {
            return Ok(SweepsToValue {
                to_criterion: last_outside + 1,
                to_tolerance: s.sweep,
                converged,
            });
        }
    }
}

/// The speed-up of `advice` with P known: sweeps from scratch until the
/// greedy route's true value is within `within` of the value of the route
/// each learner converges to, without and with the advice given before the
/// first sweep. `new_learner` makes a fresh learner. Returns `(without,
/// with)`.
pub fn advice_speedup<'g>(
    new_learner: &dyn Fn() -> Result<TaskLearner<'g>, LearnError>,
    advice: &[Advice],
    p: &Probabilities,
    within: f64,
) -> Result<(SweepsToValue, SweepsToValue), LearnError> {
    let measure = |advice: &[Advice]| -> Result<SweepsToValue, LearnError> {
        let mut reference = new_learner()?;
        for a in advice {
            reference.advise(a, p)?;
        }
        reference.run(p)?;
        let value = greedy_value(&reference, p);
        let mut l = new_learner()?;
        for a in advice {
            l.advise(a, p)?;
        }
        sweeps_to_value(&mut l, p, value, within)
    };
    Ok((measure(&[])?, measure(advice)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweeps_to_value_counts_the_true_value_of_the_greedy_route() {
        // 0 → {1, 2}; 1 → 4 → 5 → 3 (goal) is worth 0.729, 2 → 3 is worth
        // 0.9. Before values arrive the tie goes to 1; the second
        // synchronous sweep turns the route to 2 (within 1 % of 0.9 from
        // then on); Q(0, a¹) settles at sweep 4 and sweep 5 changes nothing.
        let g = Graph::from_adjacency(&[vec![1, 2], vec![4], vec![3], vec![], vec![5], vec![3]])
            .unwrap();
        let p = Probabilities::certain(&g);
        let new = || {
            TaskLearner::new(
                &g,
                Task::reach(StateId(0), StateId(3)),
                LearnParams::PAPER,
                sculpt_advice::RewardModel::Paper,
            )
        };
        let mut l = new().unwrap();
        let r = sweeps_to_value(&mut l, &p, 0.9, 0.01).unwrap();
        assert_eq!((r.to_criterion, r.to_tolerance, r.converged), (2, 5, true));
        // Advice along the best route cannot beat the sweep that carries
        // its value: f₁ ∝ Q and f₂'s bound are 0 while Q is 0, so the first
        // sweep still ties; the same 2 sweeps, and more to the tolerance.
        let advice = [Advice::Pair {
            state: StateId(0),
            target: StateId(2),
        }];
        let (without, with) = advice_speedup(&new, &advice, &p, 0.01).unwrap();
        assert_eq!(without, r);
        assert_eq!(with.to_criterion, 2);
        assert!(with.to_tolerance > without.to_tolerance);
    }

    #[test]
    fn route_values_by_hand() {
        // 0 → 1 → 2 (goal), P 0.5 then 1; 1 → 0 closes a loop.
        let g = Graph::from_adjacency(&[vec![1], vec![0, 2], vec![]]).unwrap();
        let p = Probabilities::new(&g, vec![0.5, 1.0, 1.0]).unwrap();
        let task = Task::reach(StateId(0), StateId(2));
        let states = [StateId(0), StateId(1), StateId(2)];
        // V(1) = 1; V(0) = 0.5 · 0.9 / (1 − 0.45) = 9/11.
        let v = route_value(&g, &task, &p, 0.9, &states, PathEnd::Goal);
        assert!((v - 9.0 / 11.0).abs() < 1e-15, "{v}");
        // The loop 0 → 1 → 0 without reward is worth 0.
        let v = route_value(&g, &task, &p, 0.9, &states[..2], PathEnd::Loop(StateId(0)));
        assert!(v.abs() < 1e-13, "{v}");
        // With a penalty into 1 the loop is worth a negative fixed value:
        // V0 = 0.5 (−1 + 0.9 V1) + 0.45 V0, V1 = 0.9 V0.
        let task = Task {
            avoid: vec![(StateId(1), -1.0)],
            ..task
        };
        let v = route_value(&g, &task, &p, 0.9, &states[..2], PathEnd::Loop(StateId(0)));
        let v0 = -0.5 / (1.0 - 0.45 - 0.5 * 0.81);
        assert!((v - v0).abs() < 1e-12, "{v} vs {v0}");
        assert_eq!(task_reward(&task, StateId(0), StateId(1)), -1.0);
    }
}
