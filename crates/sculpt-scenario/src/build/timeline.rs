//! The timeline and the expectations.

use sculpt_advice::Advice;

use super::{Names, finite};
use crate::dto::{CheckDto, RecommendDto, ScenarioDto, StepDto, TargetDto};
use crate::{Check, Expectation, ProbabilitySource, ScenarioError, Step};

pub(super) fn build_timeline(
    dto: &ScenarioDto,
    names: &Names<'_>,
    probabilities: &ProbabilitySource,
) -> Result<Vec<Step>, ScenarioError> {
    let places = names.places;
    if dto.timeline.is_empty() {
        return Err(places.invalid(
            "timeline",
            crate::error::Problem::Missing,
            "the timeline is empty: nothing would be learnt or checked",
            "add at least one labelled step, e.g. timeline: [Converge(\"final\")]",
        ));
    }
    let mut timeline = Vec::with_capacity(dto.timeline.len());
    for (i, step) in dto.timeline.iter().enumerate() {
        let at = format!("timeline[{i}]");
        timeline.push(match step {
            StepDto::Converge(label) => Step::Converge(label.clone()),
            StepDto::Sweeps(n) => Step::Sweeps(*n),
            StepDto::Explore(n, label) => {
                if *probabilities == ProbabilitySource::Known {
                    return Err(places.invalid(
                        &at,
                        crate::error::Problem::Conflict,
                        "Explore needs P learnt, but the scenario states P",
                        "use learning: Learning(probabilities: Learnt(model: ...)), or Converge",
                    ));
                }
                Step::Explore(*n, label.clone())
            }
            StepDto::Advise(r) => Step::Advise(advice(r, names, &at)?),
        });
    }
    check_labels(dto, names)?;
    let explores = timeline.iter().any(|s| matches!(s, Step::Explore(..)));
    if matches!(dto.task.target, TargetDto::Feature(_)) && !explores {
        return Err(places.invalid(
            "task.target",
            crate::error::Problem::Conflict,
            "a feature target is found by exploration, but the timeline has no Explore step",
            "add Explore(EPISODES, \"label\") to the timeline",
        ));
    }
    Ok(timeline)
}

pub(crate) fn advice(
    r: &RecommendDto,
    names: &Names<'_>,
    at: &str,
) -> Result<Advice, ScenarioError> {
    let arg = |k: usize| format!("{at}.0.{k}");
    Ok(match r {
        RecommendDto::Pair(a, b) => {
            let pair = (names.state(a, &arg(0))?, names.state(b, &arg(1))?);
            let (state, target) = names.pair(pair, at)?;
            Advice::Pair { state, target }
        }
        RecommendDto::State(s) => Advice::State {
            state: names.state(s, &arg(0))?,
            from: None,
        },
        RecommendDto::StateFrom(s, from) => Advice::State {
            state: names.state(s, &arg(0))?,
            from: Some(names.state(from, &arg(1))?),
        },
    })
}

/// The labels of the timeline's phases, with the path of each label.
fn labels(dto: &ScenarioDto) -> Vec<(&str, String)> {
    dto.timeline
        .iter()
        .enumerate()
        .filter_map(|(i, s)| match s {
            StepDto::Converge(l) => Some((l.as_str(), format!("timeline[{i}].0"))),
            StepDto::Explore(_, l) => Some((l.as_str(), format!("timeline[{i}].1"))),
            _ => None,
        })
        .collect()
}

fn check_labels(dto: &ScenarioDto, names: &Names<'_>) -> Result<(), ScenarioError> {
    let labels = labels(dto);
    for (i, (label, path)) in labels.iter().enumerate() {
        if let Some((_, first)) = labels[..i].iter().find(|(l, _)| l == label) {
            return Err(names.places.invalid(
                path,
                crate::error::Problem::Duplicate,
                format!("phase label {label:?} is used twice"),
                format!(
                    "the first is at {}; give each Converge/Explore step its own label",
                    names.places.location(first)
                ),
            ));
        }
    }
    Ok(())
}

pub(super) fn build_expectations(
    dto: &ScenarioDto,
    names: &Names<'_>,
    probabilities: &ProbabilitySource,
) -> Result<Vec<Expectation>, ScenarioError> {
    let labels: Vec<&str> = labels(dto).into_iter().map(|(l, _)| l).collect();
    let mut expect = Vec::with_capacity(dto.expect.len());
    for (i, (phase, check)) in dto.expect.iter().enumerate() {
        let at = format!("expect[{i}]");
        if !labels.contains(&phase.as_str()) {
            return Err(names.places.invalid(
                &format!("{at}.0"),
                crate::error::Problem::UnknownPhase {
                    phase: phase.clone(),
                },
                format!("no phase {phase:?} in the timeline"),
                format!(
                    "the phases are the labels of Converge and Explore steps: {}",
                    labels.join(", ")
                ),
            ));
        }
        let check = self::check(check, names, &format!("{at}.1"), dto, probabilities)?;
        expect.push(Expectation {
            phase: phase.clone(),
            check,
        });
    }
    Ok(expect)
}

fn check(
    check: &CheckDto,
    names: &Names<'_>,
    at: &str,
    dto: &ScenarioDto,
    probabilities: &ProbabilitySource,
) -> Result<Check, ScenarioError> {
    let places = names.places;
    let arg = format!("{at}.0");
    Ok(match check {
        CheckDto::GreedyPath(list) => Check::GreedyPath(
            list.iter()
                .enumerate()
                .map(|(j, n)| names.state(n, &format!("{arg}[{j}]")))
                .collect::<Result<_, _>>()?,
        ),
        CheckDto::PassesThrough(n) => Check::PassesThrough(names.state(n, &arg)?),
        CheckDto::Avoids(n) => Check::Avoids(names.state(n, &arg)?),
        CheckDto::LoopFree => Check::LoopFree,
        CheckDto::Loops => Check::Loops,
        CheckDto::ReachesTarget if matches!(dto.task.target, TargetDto::Nothing) => {
            return Err(places.invalid(
                at,
                crate::error::Problem::Conflict,
                "ReachesTarget, but the task has no target",
                "use Loops or GreedyPath for a patrol task",
            ));
        }
        CheckDto::ReachesTarget => Check::ReachesTarget,
        CheckDto::WithinBounds => Check::WithinBounds,
        CheckDto::Converged => Check::Converged,
        CheckDto::SpeedupAtLeast(x) => {
            finite(places, &arg, "SpeedupAtLeast", *x)?;
            if *probabilities != ProbabilitySource::Known {
                return Err(places.invalid(
                    at,
                    crate::error::Problem::Conflict,
                    "SpeedupAtLeast measures sweeps with P known, but the scenario learns P",
                    "use learning: Learning(probabilities: Known(...))",
                ));
            }
            Check::SpeedupAtLeast(*x)
        }
    })
}
