//! RON DTOs → a validated [`Scenario`], every error at the value it is
//! about.

pub(crate) mod learning;
mod task;
pub(crate) mod timeline;
mod world;

use sculpt_advice::{Graph, StateId};
use sculpt_learn::graph_of;
use sculpt_topo::World;

use crate::dto::ScenarioDto;
use crate::error::Places;
use crate::spans::Spans;
use crate::{Scenario, ScenarioError};

/// Validates `dto` (read from `places.file`) into a scenario; its `spans`
/// are left empty for the caller to fill.
pub(crate) fn build(dto: ScenarioDto, places: &Places<'_>) -> Result<Scenario, ScenarioError> {
    let world = world::build_world(&dto.world, places)?;
    let graph = graph_of(&world);
    let names = Names {
        world: &world,
        graph: &graph,
        places,
    };
    let (task, target) = task::build_task(&dto.task, &names)?;
    let learnt = learning::build_learning(&dto.learning, &world, places)?;
    let model = learning::build_rewards(&dto.rewards, places)?;
    let timeline = timeline::build_timeline(&dto, &names, &learnt.probabilities)?;
    let expect = timeline::build_expectations(&dto, &names, &learnt.probabilities)?;
    Ok(Scenario {
        name: dto.name.clone(),
        description: dto.description.clone(),
        path: places.file.to_path_buf(),
        task,
        target,
        params: learnt.params,
        model,
        execution: learnt.execution,
        probabilities: learnt.probabilities,
        seed: learnt.seed,
        timeline,
        expect,
        graph,
        world,
        spans: Spans::default(),
        dto,
    })
}

/// Via-point names of one world, resolved with errors at their place.
pub(crate) struct Names<'a> {
    pub world: &'a World,
    pub graph: &'a Graph,
    pub places: &'a Places<'a>,
}

impl Names<'_> {
    /// The state named `name`, written at `path` in the file.
    pub fn state(&self, name: &str, path: &str) -> Result<StateId, ScenarioError> {
        self.world
            .via_point_id(name)
            .map(|v| StateId(v.0))
            .map_err(|e| {
                let known = self.world.via_points().iter().map(|v| v.name.as_str());
                let problem = crate::error::Problem::unknown_name(
                    sculpt_topo::ItemKind::ViaPoint,
                    name,
                    known,
                );
                self.places.invalid(
                    path, problem,
                    e.to_string(),
                    "via-points are declared by the world's points file, via_points and auto_linkage",
                )
            })
    }

    /// The name of state `s`.
    pub fn name(&self, s: StateId) -> &str {
        &self.world.via_points()[s.get()].name
    }

    /// The targets of the actions applicable at `s`, by name.
    pub fn applicable_names(&self, s: StateId) -> Vec<String> {
        self.graph
            .targets(s)
            .iter()
            .map(|&t| self.name(StateId(t)).to_string())
            .collect()
    }

    /// The pair `(a, a^b)`, written at `path`, if applicable.
    pub fn pair(
        &self,
        (a, b): (StateId, StateId),
        path: &str,
    ) -> Result<(StateId, StateId), ScenarioError> {
        if self.graph.pair(a, b).is_some() {
            return Ok((a, b));
        }
        let (an, bn) = (self.name(a), self.name(b));
        let refusal = crate::Refusal::NotApplicable {
            state: an.to_string(),
            action: bn.to_string(),
            applicable: self.applicable_names(a),
        };
        Err(self.places.invalid(
            path,
            crate::error::Problem::NotApplicable {
                state: an.to_string(),
                action: bn.to_string(),
                applicable: self.applicable_names(a),
            },
            refusal.message(),
            refusal.hint(),
        ))
    }
}

/// `value`, called `what` and written at `path`, is a finite number.
pub(crate) fn finite(
    places: &Places<'_>,
    path: &str,
    what: &str,
    value: f64,
) -> Result<(), ScenarioError> {
    if value.is_finite() {
        return Ok(());
    }
    Err(places.invalid(
        path,
        crate::error::Problem::OutOfRange,
        format!("{what} = {value}: expected a finite number"),
        "NaN and inf are not allowed",
    ))
}
