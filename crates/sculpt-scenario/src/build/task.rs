//! The task section.

use sculpt_learn::{Target, Task};

use super::{Names, finite};
use crate::ScenarioError;
use crate::dto::{TargetDto, TaskDto};

/// The task and what its target is.
pub(super) fn build_task(t: &TaskDto, names: &Names<'_>) -> Result<(Task, Target), ScenarioError> {
    let places = names.places;
    let start = names.state(&t.start, "task.start")?;
    let (goals, target) = match &t.target {
        TargetDto::ViaPoint(n) => {
            let goal = names.state(n, "task.target.0")?;
            if goal == start {
                return Err(places.invalid(
                    "task.target.0",
                    crate::error::Problem::Conflict,
                    format!(
                        "the target {n:?} is the start: the task would be over before it begins"
                    ),
                    "pick a target other than the start (or Nothing for a patrol task)",
                ));
            }
            (vec![goal], Target::States)
        }
        TargetDto::Feature(n) => {
            let f = names.world.feature_id(n).map_err(|e| {
                let known = names.world.features().iter().map(|f| f.name.as_str());
                let problem =
                    crate::error::Problem::unknown_name(sculpt_topo::ItemKind::Feature, n, known);
                places.invalid(
                    "task.target.0",
                    problem,
                    e.to_string(),
                    "features are declared by the world's points file and features",
                )
            })?;
            (Vec::new(), Target::Feature(f))
        }
        TargetDto::Nothing => (Vec::new(), Target::States),
    };
    final_reward(t, names)?;
    let mut avoid = Vec::new();
    for (i, (n, r)) in t.avoid.iter().enumerate() {
        finite(
            places,
            &format!("task.avoid[{i}].1"),
            "the reward of avoid",
            *r,
        )?;
        avoid.push((names.state(n, &format!("task.avoid[{i}].0"))?, *r));
    }
    let mut intermediate = Vec::new();
    for (i, (a, b, r)) in t.intermediate.iter().enumerate() {
        let at = format!("task.intermediate[{i}]");
        finite(places, &format!("{at}.2"), "the intermediate reward", *r)?;
        let pair = (
            names.state(a, &format!("{at}.0"))?,
            names.state(b, &format!("{at}.1"))?,
        );
        let (sa, sb) = names.pair(pair, &at)?;
        intermediate.push((sa, sb, *r));
    }
    let task = Task {
        start,
        goals,
        final_reward: t.final_reward,
        avoid,
        intermediate,
    };
    Ok((task, target))
}

/// R is finite, and positive on a task that reaches a target.
fn final_reward(t: &TaskDto, names: &Names<'_>) -> Result<(), ScenarioError> {
    let r = t.final_reward;
    finite(names.places, "task.final_reward", "final_reward", r)?;
    if r <= 0.0 && !matches!(t.target, TargetDto::Nothing) {
        return Err(names.places.invalid(
            "task.final_reward",
            crate::error::Problem::OutOfRange,
            format!("final_reward = {r}: a task that reaches a target needs a final reward > 0"),
            "the bounds that keep advice loop-free assume R > 0; the default is 1",
        ));
    }
    Ok(())
}
