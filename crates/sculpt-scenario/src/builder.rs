//! Scenarios built in code: [`ScenarioBuilder`] records a scenario by
//! names, section by section, and lowers it through the same validation a
//! file goes through (`build/`), without writing text and parsing it back.

use std::path::{Path, PathBuf};

use sculpt_advice::RewardModel;
use sculpt_grid::Grid;
use sculpt_learn::{LearnParams, Update};
use sculpt_topo::{ExecutionModel, WorkLimits};

use crate::by_name::{NamedCheck, Recommendation};
use crate::dto::{
    CheckDto, ExecutionDto, LearningDto, ProbabilitiesDto, RecommendDto, RewardsDto, ScenarioDto,
    StepDto, TargetDto, TaskDto, UpdateDto, WorldDto,
};
use crate::error::Places;
use crate::spans::Spans;
use crate::{Scenario, ScenarioError};

/// A scenario built in code, by names: a `Grid` world (the whole occupancy
/// grid inline, split into maps), a task, learning and reward settings, a
/// timeline and expectations. [`ScenarioBuilder::build`] validates it
/// exactly as a scenario file is validated, so every refusal a file gets
/// (an unknown via-point, a non-applicable pair, `epsilon = 2`, …) a
/// builder gets too; the built scenario's [`Scenario::to_ron`] writes it
/// as a file. Unset sections take the file format's defaults
/// (`docs/scenarios.md`): R = 1, γ = 0.9, α_v = 0.1, P known and
/// deterministic, the paper's reward model, seed 0.
///
/// Errors of a built scenario are located at `<NAME> (built):1:1` (there is
/// no file); the message names the value.
///
/// # Example
/// ```
/// use sculpt_scenario::{NamedCheck, Recommendation, Scenario};
/// use sculpt_topo::ExecutionModel;
///
/// let rows: Vec<String> = (0..10).map(|_| ".".repeat(20)).collect();
/// let scenario = Scenario::builder("corridor")
///     .grid_world(rows, (10, 10))
///     .via_point("west", 5, 1)
///     .via_point("door", 5, 10)
///     .via_point("east", 5, 18)
///     .reach("west", "east")
///     .known(&ExecutionModel::LengthDecay { per_cell: 0.99 })
///     .converge("plain")
///     .advise(Recommendation::State { state: "door".into(), from: None })
///     .converge("advised")
///     .expect("advised", NamedCheck::ReachesTarget)
///     .build()?;
/// assert!(scenario.replay()?.passed());
/// assert_eq!(scenario.world().via_point_count(), 3);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct ScenarioBuilder {
    dto: ScenarioDto,
    limits: Option<WorkLimits>,
    /// A setting no scenario can hold, refused by `build`: (the value's
    /// path, what is wrong).
    refused: Option<(&'static str, String)>,
}

impl Scenario {
    /// A builder of a scenario called `name` (see [`ScenarioBuilder`]).
    pub fn builder(name: impl Into<String>) -> ScenarioBuilder {
        ScenarioBuilder {
            dto: ScenarioDto {
                name: name.into(),
                description: String::new(),
                world: WorldDto::Grid {
                    rows: Vec::new(),
                    map_size: (50, 50),
                    auto_linkage: false,
                    via_points: Vec::new(),
                    features: Vec::new(),
                    sensing_radius: 12.0,
                    max_memory_gb: None,
                },
                task: TaskDto {
                    start: String::new(),
                    target: TargetDto::Nothing,
                    final_reward: 1.0,
                    avoid: Vec::new(),
                    intermediate: Vec::new(),
                },
                learning: LearningDto::default(),
                rewards: RewardsDto::Paper,
                timeline: Vec::new(),
                expect: Vec::new(),
            },
            limits: None,
            refused: None,
        }
    }
}

impl ScenarioBuilder {
    /// Free text.
    pub fn description(mut self, text: impl Into<String>) -> Self {
        self.dto.description = text.into();
        self
    }

    /// The whole occupancy grid, one string per row (`#` obstacle, `.`
    /// free), split into maps of `map_size` (rows, columns).
    pub fn grid_world(mut self, rows: Vec<String>, map_size: (usize, usize)) -> Self {
        let WorldDto::Grid {
            rows: r,
            map_size: m,
            ..
        } = &mut self.dto.world
        else {
            unreachable!("a builder's world is a Grid world")
        };
        *r = rows;
        *m = map_size;
        self
    }

    /// [`ScenarioBuilder::grid_world`] of a [`Grid`].
    pub fn grid(self, grid: &Grid, map_size: (usize, usize)) -> Self {
        let rows = grid.to_string().lines().map(String::from).collect();
        self.grid_world(rows, map_size)
    }

    /// A via-point called `name` at global cell (`row`, `col`).
    pub fn via_point(mut self, name: impl Into<String>, row: usize, col: usize) -> Self {
        self.grid_parts().via_points.push((name.into(), row, col));
        self
    }

    /// A visual feature called `name` at global cell (`row`, `col`).
    pub fn feature(mut self, name: impl Into<String>, row: usize, col: usize) -> Self {
        self.grid_parts().features.push((name.into(), row, col));
        self
    }

    /// Whether linkage via-points are placed automatically on the shared
    /// borders of the maps (default false).
    pub fn auto_linkage(mut self, on: bool) -> Self {
        *self.grid_parts().auto_linkage = on;
        self
    }

    /// The radius within which a feature is seen (default 12 cells).
    pub fn sensing_radius(mut self, cells: f64) -> Self {
        *self.grid_parts().sensing_radius = cells;
        self
    }

    /// The most work the world may take (default: the scenario layer's,
    /// 8 GiB of the estimate); also the ceiling a scenario's
    /// `max_memory_gb` may not raise, as for an uploaded scenario.
    pub fn within(mut self, limits: WorkLimits) -> Self {
        self.limits = Some(limits);
        self
    }

    /// The task: reach via-point `target` from `start`.
    pub fn reach(mut self, start: impl Into<String>, target: impl Into<String>) -> Self {
        self.dto.task.start = start.into();
        self.dto.task.target = TargetDto::ViaPoint(target.into());
        self
    }

    /// The task: find the visual feature `feature` from `start` (P learnt).
    pub fn find(mut self, start: impl Into<String>, feature: impl Into<String>) -> Self {
        self.dto.task.start = start.into();
        self.dto.task.target = TargetDto::Feature(feature.into());
        self
    }

    /// The final reward R (default 1).
    pub fn final_reward(mut self, r: f64) -> Self {
        self.dto.task.final_reward = r;
        self
    }

    /// A reward (usually negative) on transitions into `state`.
    pub fn avoid(mut self, state: impl Into<String>, reward: f64) -> Self {
        self.dto.task.avoid.push((state.into(), reward));
        self
    }

    /// A reward on the pair (`from`, a^`to`).
    pub fn intermediate(
        mut self,
        from: impl Into<String>,
        to: impl Into<String>,
        reward: f64,
    ) -> Self {
        self.dto
            .task
            .intermediate
            .push((from.into(), to.into(), reward));
        self
    }

    /// γ, α_v, the tolerance, the sweep budget and the update mode.
    pub fn learning(mut self, params: &LearnParams) -> Self {
        let l = &mut self.dto.learning;
        l.gamma = params.gamma;
        l.alpha_v = params.alpha_v;
        l.tolerance = params.tolerance;
        l.max_sweeps = params.max_sweeps;
        l.update = match params.update {
            Update::Synchronous => UpdateDto::Synchronous,
            Update::InPlace => UpdateDto::InPlace,
        };
        self
    }

    /// P known, stated by `model`. A per-pair model cannot be written in a
    /// scenario: [`ScenarioBuilder::build`] refuses it.
    pub fn known(mut self, model: &ExecutionModel) -> Self {
        match execution(model) {
            Some(m) => self.dto.learning.probabilities = ProbabilitiesDto::Known(m),
            None => self.refuse_model(),
        }
        self
    }

    fn refuse_model(&mut self) {
        self.refused = Some((
            "learning.probabilities",
            "a per-pair execution model cannot be written in a scenario: use Deterministic, LengthDecay or Slip".into(),
        ));
    }

    /// P learnt by exploring `model` in the simulator, with the Beta
    /// `prior`, ε, the steps per episode and the sweeps per step.
    pub fn learnt(
        mut self,
        model: &ExecutionModel,
        prior: (f64, f64),
        epsilon: f64,
        max_steps: usize,
        sweeps_per_step: usize,
    ) -> Self {
        match execution(model) {
            Some(model) => {
                self.dto.learning.probabilities = ProbabilitiesDto::Learnt {
                    model,
                    prior,
                    epsilon,
                    max_steps,
                    sweeps_per_step,
                }
            }
            None => self.refuse_model(),
        }
        self
    }

    /// The seed of the simulator and of exploration (default 0).
    pub fn seed(mut self, seed: u64) -> Self {
        self.dto.learning.seed = seed;
        self
    }

    /// How advice becomes reward (default the paper's quadruple).
    pub fn rewards(mut self, model: &RewardModel) -> Self {
        self.dto.rewards = match *model {
            RewardModel::Paper => RewardsDto::Paper,
            RewardModel::Generic { k } => RewardsDto::Generic { k },
            RewardModel::Unbounded { k } => RewardsDto::Unbounded { k },
            RewardModel::Potential { k } => RewardsDto::Potential { k },
            RewardModel::Custom(_) => {
                self.refused = Some((
                    "rewards",
                    "a reward model of the caller's own cannot be written in a scenario: use Paper, Generic, Unbounded or Potential".into(),
                ));
                return self;
            }
        };
        self
    }

    /// A `Converge` step: sweep to the tolerance, snapshot phase `label`.
    pub fn converge(mut self, label: impl Into<String>) -> Self {
        self.dto.timeline.push(StepDto::Converge(label.into()));
        self
    }

    /// A `Sweeps(n)` step.
    pub fn sweeps(mut self, n: usize) -> Self {
        self.dto.timeline.push(StepDto::Sweeps(n));
        self
    }

    /// An `Explore(episodes, label)` step (P learnt).
    pub fn explore(mut self, episodes: usize, label: impl Into<String>) -> Self {
        self.dto
            .timeline
            .push(StepDto::Explore(episodes, label.into()));
        self
    }

    /// An `Advise` step.
    pub fn advise(mut self, recommendation: Recommendation) -> Self {
        let dto = match recommendation {
            Recommendation::Pair { state, action } => RecommendDto::Pair(state, action),
            Recommendation::State { state, from: None } => RecommendDto::State(state),
            Recommendation::State {
                state,
                from: Some(from),
            } => RecommendDto::StateFrom(state, from),
        };
        self.dto.timeline.push(StepDto::Advise(dto));
        self
    }

    /// An expectation: `check` holds at phase `phase`.
    pub fn expect(mut self, phase: impl Into<String>, check: NamedCheck) -> Self {
        let check = match check {
            NamedCheck::GreedyPath { states } => CheckDto::GreedyPath(states),
            NamedCheck::PassesThrough { state } => CheckDto::PassesThrough(state),
            NamedCheck::Avoids { state } => CheckDto::Avoids(state),
            NamedCheck::LoopFree => CheckDto::LoopFree,
            NamedCheck::Loops => CheckDto::Loops,
            NamedCheck::ReachesTarget => CheckDto::ReachesTarget,
            NamedCheck::WithinBounds => CheckDto::WithinBounds,
            NamedCheck::Converged => CheckDto::Converged,
            NamedCheck::SpeedupAtLeast { ratio } => CheckDto::SpeedupAtLeast(ratio),
        };
        self.dto.expect.push((phase.into(), check));
        self
    }

    /// Validates the scenario as a file would be (see
    /// [`ScenarioBuilder`]).
    ///
    /// # Errors
    /// Every refusal [`Scenario::parse_uploaded`] gives a file, located at
    /// `<NAME> (built):1:1`; a per-pair execution model or a reward model
    /// of the caller's own, which no scenario can hold.
    pub fn build(self) -> Result<Scenario, ScenarioError> {
        let file = PathBuf::from(format!("{} (built)", self.dto.name));
        let limits = self.limits.unwrap_or(WorkLimits::DEFAULT);
        if let Some((path, message)) = self.refused {
            let spans = Spans::default();
            let places = places(&file, &spans, limits);
            return Err(places.invalid(path, crate::error::Problem::Conflict, message, ""));
        }
        lower(self.dto, &file, limits)
    }

    fn grid_parts(&mut self) -> WorldDtoParts<'_> {
        let WorldDto::Grid {
            via_points,
            features,
            auto_linkage,
            sensing_radius,
            ..
        } = &mut self.dto.world
        else {
            unreachable!("a builder's world is a Grid world")
        };
        WorldDtoParts {
            via_points,
            features,
            auto_linkage,
            sensing_radius,
        }
    }
}

/// The parts of a `Grid` world section a builder fills in.
struct WorldDtoParts<'a> {
    via_points: &'a mut Vec<(String, usize, usize)>,
    features: &'a mut Vec<(String, usize, usize)>,
    auto_linkage: &'a mut bool,
    sensing_radius: &'a mut f64,
}

/// An execution model as the scenario format writes it, if it can.
fn execution(model: &ExecutionModel) -> Option<ExecutionDto> {
    Some(match *model {
        ExecutionModel::Deterministic => ExecutionDto::Deterministic,
        ExecutionModel::LengthDecay { per_cell } => ExecutionDto::LengthDecay { per_cell },
        ExecutionModel::Slip {
            p_slip,
            budget_factor,
        } => ExecutionDto::Slip {
            p_slip,
            budget_factor,
        },
        _ => return None,
    })
}

/// The places of a scenario made in code: no spans, no files to read,
/// `ceiling` as for an uploaded scenario.
fn places<'a>(file: &'a Path, spans: &'a Spans, ceiling: WorkLimits) -> Places<'a> {
    Places {
        file,
        spans,
        reads_files: false,
        ceiling: Some(ceiling),
    }
}

/// Lowers a DTO made in code (no text, no spans) through the validation of
/// a file, reading no file; the world held to `ceiling` (which its
/// `max_memory_gb` may lower, not raise), as for an uploaded scenario.
pub(crate) fn lower(
    dto: ScenarioDto,
    file: &Path,
    ceiling: WorkLimits,
) -> Result<Scenario, ScenarioError> {
    let spans = Spans::default();
    crate::build::build(dto, &places(file, &spans, ceiling))
}
