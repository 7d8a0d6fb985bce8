//! The learning and rewards sections.

use sculpt_advice::RewardModel;
use sculpt_learn::{ExploreParams, LearnError, LearnParams, Update};

/// Mixed into a scenario's seed for its exploration's ε-greedy stream (the
/// simulator uses the seed itself).
pub(crate) const EXPLORE_STREAM: u64 = 0x9E37_79B9_7F4A_7C15;
use sculpt_topo::{ExecutionModel, TopoError, World};

use super::finite;
use crate::ProbabilitySource;
use crate::ScenarioError;
use crate::dto::{ExecutionDto, LearningDto, ProbabilitiesDto, RewardsDto, UpdateDto};
use crate::error::Places;

/// The validated learning section.
pub(super) struct Learnt {
    pub params: LearnParams,
    pub execution: ExecutionModel,
    pub probabilities: ProbabilitySource,
    pub seed: u64,
}

pub(super) fn build_learning(
    l: &LearningDto,
    world: &World,
    places: &Places<'_>,
) -> Result<Learnt, ScenarioError> {
    let params = LearnParams {
        gamma: l.gamma,
        alpha_v: l.alpha_v,
        tolerance: l.tolerance,
        max_sweeps: l.max_sweeps,
        update: match l.update {
            UpdateDto::Synchronous => Update::Synchronous,
            UpdateDto::InPlace => Update::InPlace,
        },
    };
    params.validate().map_err(|e| match &e {
        LearnError::InvalidParameter { name, .. } => places.invalid(
            &format!("learning.{name}"),
            crate::error::Problem::OutOfRange,
            e.to_string(),
            "",
        ),
        _ => places.learn(e),
    })?;
    let (execution, probabilities, model_path) = match &l.probabilities {
        ProbabilitiesDto::Known(e) => (
            execution_of(e),
            ProbabilitySource::Known,
            "learning.probabilities.0",
        ),
        ProbabilitiesDto::Learnt { model, .. } => (
            execution_of(model),
            learnt(&l.probabilities, l.seed, places)?,
            "learning.probabilities.model",
        ),
    };
    execution.validate(world).map_err(|e| match &e {
        TopoError::InvalidParameter { name, .. } => places.invalid(
            &format!("{model_path}.{name}"),
            crate::error::Problem::OutOfRange,
            e.to_string(),
            "",
        ),
        _ => places.world(e),
    })?;
    Ok(Learnt {
        params,
        execution,
        probabilities,
        seed: l.seed,
    })
}

fn execution_of(e: &ExecutionDto) -> ExecutionModel {
    match *e {
        ExecutionDto::Deterministic => ExecutionModel::Deterministic,
        ExecutionDto::LengthDecay { per_cell } => ExecutionModel::LengthDecay { per_cell },
        ExecutionDto::Slip {
            p_slip,
            budget_factor,
        } => ExecutionModel::Slip {
            p_slip,
            budget_factor,
        },
    }
}

/// `Learnt(...)`: the prior and the exploration schedule.
fn learnt(
    dto: &ProbabilitiesDto,
    seed: u64,
    places: &Places<'_>,
) -> Result<ProbabilitySource, ScenarioError> {
    let ProbabilitiesDto::Learnt {
        prior,
        epsilon,
        max_steps,
        sweeps_per_step,
        ..
    } = dto
    else {
        return Ok(ProbabilitySource::Known);
    };
    let at = |key: &str| format!("learning.probabilities.{key}");
    finite(places, &at("prior.0"), "prior a", prior.0)?;
    finite(places, &at("prior.1"), "prior b", prior.1)?;
    finite(places, &at("epsilon"), "epsilon", *epsilon)?;
    if !(0.0..=1.0).contains(epsilon) {
        return Err(places.invalid(
            &at("epsilon"),
            crate::error::Problem::OutOfRange,
            format!("epsilon = {epsilon}: expected a probability in [0, 1]"),
            "the chance of a random action in an exploration step",
        ));
    }
    if !(prior.0 >= 0.0 && prior.1 >= 0.0 && prior.0 + prior.1 > 0.0) {
        return Err(places.invalid(
            &at("prior"),
            crate::error::Problem::OutOfRange,
            format!("prior {prior:?}: a Beta prior (a, b) needs a, b >= 0 and a + b > 0"),
            "(1.0, 1.0) is the uniform prior",
        ));
    }
    for (key, value) in [
        ("max_steps", *max_steps),
        ("sweeps_per_step", *sweeps_per_step),
    ] {
        if value == 0 {
            return Err(places.invalid(
                &at(key),
                crate::error::Problem::OutOfRange,
                format!("{key} = 0: expected an integer >= 1"),
                "",
            ));
        }
    }
    let explore = ExploreParams {
        epsilon: *epsilon,
        episodes: 0,
        max_steps: *max_steps,
        sweeps_per_step: *sweeps_per_step,
        // Its own stream: the simulator uses `seed` itself.
        seed: seed ^ EXPLORE_STREAM,
    };
    Ok(ProbabilitySource::Learnt {
        prior: *prior,
        explore,
    })
}

pub(super) fn build_rewards(
    dto: &RewardsDto,
    places: &Places<'_>,
) -> Result<RewardModel, ScenarioError> {
    let model = match *dto {
        RewardsDto::Paper => RewardModel::Paper,
        RewardsDto::Generic { k } => RewardModel::Generic { k },
        RewardsDto::Unbounded { k } => RewardModel::Unbounded { k },
        RewardsDto::Potential { k } => RewardModel::Potential { k },
    };
    model.validate().map_err(|e| {
        places.invalid(
            "rewards.k",
            crate::error::Problem::OutOfRange,
            e.to_string(),
            "",
        )
    })?;
    Ok(model)
}
