//! Loading a scenario: RON text → DTOs → validated core types.

use std::path::{Path, PathBuf};

use sculpt_advice::{Advice, Graph, RewardModel, StateId};
use sculpt_grid::{LoadOptions, Tiling, UnknownAs, load_map};
use sculpt_learn::{ExploreParams, LearnError, LearnParams, Target, Task, Update, graph_of};
use sculpt_topo::{
    ExecutionModel, PointList, PointSpec, TopoError, World, WorldConfig, auto_linkage,
};

use crate::ScenarioError;
use crate::dto::*;
use crate::error::{Locator, line_column};

/// One step of a scenario's timeline.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    /// Sweep until converged (or the budget); snapshot the phase `label`.
    Converge(String),
    /// Exactly this many sweeps.
    Sweeps(usize),
    /// Explore this many episodes (P learnt); snapshot the phase `label`.
    Explore(usize, String),
    /// Give a piece of advice.
    Advise(Advice),
}

/// A check on a phase's snapshot.
#[derive(Clone, Debug, PartialEq)]
pub enum Check {
    /// The greedy path from the start is exactly this.
    GreedyPath(Vec<StateId>),
    /// The greedy path from the start passes through this via-point.
    PassesThrough(StateId),
    /// The greedy path from the start does not visit this via-point.
    Avoids(StateId),
    /// From every state with `V > 0` the greedy path repeats no state.
    LoopFree,
    /// The greedy path from the start runs into a loop.
    Loops,
    /// The greedy path from the start reaches a goal.
    ReachesTarget,
    /// Every positive user reward is below the upper bound and every negative
    /// one at or above the lower bound.
    WithinBounds,
    /// The phase's run met the tolerance.
    Converged,
    /// Sweeps to settle on the final route without advice, divided by the
    /// same with the timeline's advice given up front, is at least this.
    SpeedupAtLeast(f64),
}

/// An expectation: a check on a labelled phase.
#[derive(Clone, Debug, PartialEq)]
pub struct Expectation {
    /// The phase label (a `Converge` or `Explore` step).
    pub phase: String,
    /// The check.
    pub check: Check,
}

/// Where the success probabilities come from.
#[derive(Clone, Debug, PartialEq)]
pub enum ProbabilitySource {
    /// Stated by the execution model (the slip model's are estimated by
    /// Monte Carlo before learning, 400 runs per pair).
    Known,
    /// Learnt from executions in the simulator.
    Learnt {
        /// Beta prior `(a, b)`.
        prior: (f64, f64),
        /// The exploration schedule (its `episodes` are set per step).
        explore: ExploreParams,
    },
}

/// A validated scenario, ready to replay.
#[derive(Debug)]
pub struct Scenario {
    /// The scenario's name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// The file it was loaded from.
    pub path: PathBuf,
    /// The world.
    pub world: World,
    /// The learner's graph of the world (`graph_of`).
    pub graph: Graph,
    /// The task (goals empty for a feature target until it is seen).
    pub task: Task,
    /// What the target is.
    pub target: Target,
    /// Learning parameters.
    pub params: LearnParams,
    /// How advice becomes reward.
    pub model: RewardModel,
    /// How controllers execute.
    pub execution: ExecutionModel,
    /// Known or learnt P.
    pub probabilities: ProbabilitySource,
    /// Seed of the simulator and of exploration.
    pub seed: u64,
    /// The timeline.
    pub timeline: Vec<Step>,
    /// The expectations.
    pub expect: Vec<Expectation>,
    pub(crate) text: String,
}

impl Scenario {
    /// Reads and validates the scenario file at `path`. Relative file names
    /// inside it are relative to its folder.
    ///
    /// # Errors
    /// Every problem as `file:line:column: message (hint: …)`: a missing,
    /// empty, binary or truncated file; RON syntax; unknown fields; unknown
    /// via-points or features; actions not applicable; numbers out of range,
    /// NaN or infinite; map files that do not load.
    pub fn load(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| ScenarioError {
            file: path.to_path_buf(),
            line: 1,
            column: 1,
            message: format!("cannot read the scenario: {e}"),
            hint: "check the path".into(),
        })?;
        let text = match String::from_utf8(bytes) {
            Ok(t) => t,
            Err(e) => {
                let valid = e.utf8_error().valid_up_to();
                let prefix = std::str::from_utf8(&e.as_bytes()[..valid]).unwrap_or("");
                let (line, column) = line_column(prefix, prefix.len());
                return Err(ScenarioError {
                    file: path.to_path_buf(),
                    line,
                    column,
                    message: format!(
                        "not UTF-8 text (invalid byte at offset {valid}): is this a binary file?"
                    ),
                    hint: "a scenario is a RON text file, `Scenario(...)`".into(),
                });
            }
        };
        Scenario::parse(&text, path)
    }

    /// Validates scenario `text` as if read from `path` (used for error
    /// locations and to resolve relative file names).
    pub fn parse(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
        let loc = Locator { file: path, text };
        if text.trim().is_empty() {
            return Err(loc.at(
                1,
                1,
                "empty scenario file",
                "a scenario is `Scenario(name: ..., world: ..., task: ...)`",
            ));
        }
        let dto: ScenarioDto = ron::from_str(text).map_err(|e| {
            loc.at(
                e.span.start.line,
                e.span.start.col,
                format!("{}", e.code),
                "see docs/scenarios.md for the format",
            )
        })?;
        build(dto, &loc)
    }
}

fn dir_of(path: &Path) -> PathBuf {
    path.parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

fn points(list: &[PointDto]) -> Vec<PointSpec> {
    list.iter()
        .map(|(n, r, c)| PointSpec::new(n.clone(), *r, *c))
        .collect()
}

/// The largest map side a scenario may ask for: one harmonic factorization
/// per map, so maps far larger than the paper's 50×50 are slow and memory
/// hungry.
const MAX_MAP_SIDE: usize = 1000;

fn topo_error(loc: &Locator<'_>, e: TopoError) -> ScenarioError {
    let hint = "fix the via-point, feature or map it names";
    match &e {
        TopoError::OnObstacle { name, .. }
        | TopoError::OutsideWorld { name, .. }
        | TopoError::DuplicateName { name, .. }
        | TopoError::InvalidName { name, .. }
        | TopoError::UnknownName { name, .. } => loc.name(name, e.to_string(), hint),
        TopoError::NotApplicable { from, .. } => loc.name(
            from,
            e.to_string(),
            "pick an action applicable at that state",
        ),
        TopoError::SharedCell { second, .. } => loc.name(second, e.to_string(), "move one of them"),
        TopoError::InvalidParameter { name, .. } => {
            loc.near(&format!("{name}:"), e.to_string(), "")
        }
        _ => loc.at(1, 1, e.to_string(), hint),
    }
}

fn finite(loc: &Locator<'_>, key: &str, v: f64) -> Result<(), ScenarioError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(loc.near(
            &format!("{key}:"),
            format!("{key} = {v}: expected a finite number"),
            "NaN and inf are not allowed",
        ))
    }
}

fn build(dto: ScenarioDto, loc: &Locator<'_>) -> Result<Scenario, ScenarioError> {
    let dir = dir_of(loc.file);
    let load_points = |file: &Option<String>| -> Result<PointList, ScenarioError> {
        let Some(file) = file else {
            return Ok(PointList::default());
        };
        let p = dir.join(file);
        let text = std::fs::read_to_string(&p).map_err(|e| {
            loc.name(
                file,
                format!("cannot read points file {}: {e}", p.display()),
                "check the path",
            )
        })?;
        PointList::parse(&text, &p.display().to_string()).map_err(|e| {
            loc.name(
                file,
                format!("in points file: {e}"),
                "see `via NAME ROW COL` / `feature NAME ROW COL`",
            )
        })
    };
    let world = match &dto.world {
        WorldDto::Maps {
            layout,
            maps,
            points: pfile,
            via_points,
            features,
            sensing_radius,
        } => {
            finite(loc, "sensing_radius", *sensing_radius)?;
            let grids = maps
                .iter()
                .map(|m| {
                    load_map(dir.join(m), &LoadOptions::default())
                        .map(|l| l.grid)
                        .map_err(|e| {
                            loc.name(m, format!("map file does not load: {e}"), "check the file")
                        })
                })
                .collect::<Result<Vec<_>, _>>()?;
            let first = grids
                .first()
                .ok_or_else(|| loc.near("maps:", "no map files", "list the maps row-major"))?;
            let (rows, cols) = (first.rows(), first.cols());
            let too_big = || {
                loc.near(
                    "layout:",
                    "the layout is too large",
                    "layout is (maps down, maps across)",
                )
            };
            let total_rows = layout.0.checked_mul(rows).ok_or_else(too_big)?;
            let total_cols = layout.1.checked_mul(cols).ok_or_else(too_big)?;
            let tiling = Tiling::new(total_rows, total_cols, rows, cols).map_err(|e| {
                loc.near(
                    "layout:",
                    e.to_string(),
                    "layout is (maps down, maps across)",
                )
            })?;
            let mut list = load_points(pfile)?;
            list.via_points.extend(points(via_points));
            list.features.extend(points(features));
            let config = WorldConfig {
                sensing_radius: *sensing_radius,
            };
            World::new(&tiling, &grids, &list.via_points, &list.features, &config).map_err(|e| {
                match e {
                    TopoError::MapSize { map, .. } => loc.name(
                        &maps[map],
                        e.to_string(),
                        "all maps of a world have one size",
                    ),
                    TopoError::MapCount { .. } => loc.near(
                        "layout:",
                        e.to_string(),
                        "list one map per layout position, row-major",
                    ),
                    e => topo_error(loc, e),
                }
            })?
        }
        WorldDto::Split {
            map,
            map_size,
            auto_linkage: auto,
            points: pfile,
            via_points,
            features,
            sensing_radius,
            unknown_as_free,
        } => {
            finite(loc, "sensing_radius", *sensing_radius)?;
            if !(1..=MAX_MAP_SIDE).contains(&map_size.0)
                || !(1..=MAX_MAP_SIDE).contains(&map_size.1)
            {
                return Err(loc.near(
                    "map_size:",
                    format!("map_size {map_size:?}: each side must be 1 to {MAX_MAP_SIDE} cells"),
                    "the paper's maps are (50, 50)",
                ));
            }
            let options = LoadOptions {
                unknown_as: if *unknown_as_free {
                    UnknownAs::Free
                } else {
                    UnknownAs::Obstacle
                },
                ..LoadOptions::default()
            };
            let grid = load_map(dir.join(map), &options)
                .map_err(|e| {
                    loc.name(
                        map,
                        format!("map file does not load: {e}"),
                        "check the file",
                    )
                })?
                .grid;
            let mut list = load_points(pfile)?;
            list.via_points.extend(points(via_points));
            list.features.extend(points(features));
            if *auto {
                let tiling = Tiling::covering(grid.rows(), grid.cols(), map_size.0, map_size.1)
                    .map_err(|e| loc.near("map_size:", e.to_string(), "map sizes are positive"))?;
                let padded = tiling
                    .pad(&grid)
                    .map_err(|e| loc.near("map_size:", e.to_string(), ""))?;
                list.via_points.extend(auto_linkage(&padded, &tiling));
            }
            let config = WorldConfig {
                sensing_radius: *sensing_radius,
            };
            World::split(
                &grid,
                map_size.0,
                map_size.1,
                &list.via_points,
                &list.features,
                &config,
            )
            .map_err(|e| topo_error(loc, e))?
        }
    };
    let graph = graph_of(&world);
    let state = |name: &str| -> Result<StateId, ScenarioError> {
        world
            .via_point_id(name)
            .map(|v| StateId(v.0))
            .map_err(|e| topo_error(loc, e))
    };

    // The task.
    let t = &dto.task;
    finite(loc, "final_reward", t.final_reward)?;
    let start = state(&t.start)?;
    let (goals, target) = match &t.target {
        TargetDto::ViaPoint(n) => (vec![state(n)?], Target::States),
        TargetDto::Feature(n) => {
            let f = world.feature_id(n).map_err(|e| topo_error(loc, e))?;
            (Vec::new(), Target::Feature(f))
        }
        TargetDto::Nothing => (Vec::new(), Target::States),
    };
    let mut avoid = Vec::new();
    for (n, r) in &t.avoid {
        finite(loc, "avoid", *r)?;
        avoid.push((state(n)?, *r));
    }
    let mut intermediate = Vec::new();
    for (a, b, r) in &t.intermediate {
        finite(loc, "intermediate", *r)?;
        let (sa, sb) = (state(a)?, state(b)?);
        if graph.pair(sa, sb).is_none() {
            return Err(loc.name(
                b,
                format!("action a^{b} is not applicable at via-point {a}"),
                "they share no map region",
            ));
        }
        intermediate.push((sa, sb, *r));
    }
    let task = Task {
        start,
        goals,
        final_reward: t.final_reward,
        avoid,
        intermediate,
    };

    // Learning.
    let l = &dto.learning;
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
    params.validate().map_err(|e| learn_error(loc, e))?;
    let execution_of = |e: &ExecutionDto| match *e {
        ExecutionDto::Deterministic => ExecutionModel::Deterministic,
        ExecutionDto::LengthDecay { per_cell } => ExecutionModel::LengthDecay { per_cell },
        ExecutionDto::Slip {
            p_slip,
            budget_factor,
        } => ExecutionModel::Slip {
            p_slip,
            budget_factor,
        },
    };
    let (execution, probabilities) = match &l.probabilities {
        ProbabilitiesDto::Known(e) => (execution_of(e), ProbabilitySource::Known),
        ProbabilitiesDto::Learnt {
            model,
            prior,
            epsilon,
            max_steps,
            sweeps_per_step,
        } => {
            for (key, v) in [
                ("prior", prior.0),
                ("prior", prior.1),
                ("epsilon", *epsilon),
            ] {
                finite(loc, key, v)?;
            }
            if !(0.0..=1.0).contains(epsilon) {
                return Err(loc.near(
                    "epsilon:",
                    format!("epsilon = {epsilon}: expected a probability in [0, 1]"),
                    "",
                ));
            }
            if !(prior.0 >= 0.0 && prior.1 >= 0.0 && prior.0 + prior.1 > 0.0) {
                return Err(loc.near(
                    "prior:",
                    "prior (a, b) needs a, b >= 0 and a + b > 0",
                    "e.g. prior: (1.0, 1.0)",
                ));
            }
            let explore = ExploreParams {
                epsilon: *epsilon,
                episodes: 0,
                max_steps: *max_steps,
                sweeps_per_step: (*sweeps_per_step).max(1),
                // Its own stream: the simulator uses `seed` itself.
                seed: l.seed ^ 0x9E37_79B9_7F4A_7C15,
            };
            (
                execution_of(model),
                ProbabilitySource::Learnt {
                    prior: *prior,
                    explore,
                },
            )
        }
    };
    execution.validate(&world).map_err(|e| {
        let key = match &e {
            TopoError::InvalidParameter { name, .. } => format!("{name}:"),
            _ => "probabilities:".to_string(),
        };
        loc.near(&key, e.to_string(), "probabilities lie in [0, 1]")
    })?;
    if matches!(target, Target::Feature(_)) && probabilities == ProbabilitySource::Known {
        return Err(loc.near(
            "Feature(",
            "a feature target is found by exploration, which needs P learnt",
            "use probabilities: Learnt(model: ...) and an Explore step",
        ));
    }

    // Rewards.
    let model = match dto.rewards {
        RewardsDto::Paper => RewardModel::Paper,
        RewardsDto::Generic { k } => RewardModel::Generic { k },
        RewardsDto::Unbounded { k } => RewardModel::Unbounded { k },
        RewardsDto::Potential { k } => RewardModel::Potential { k },
    };
    model
        .validate()
        .map_err(|e| loc.near("k:", e.to_string(), "k is a finite number >= 0"))?;

    // Timeline.
    let mut timeline = Vec::new();
    let mut advice_index = 0;
    for step in &dto.timeline {
        timeline.push(match step {
            StepDto::Converge(label) => Step::Converge(label.clone()),
            StepDto::Sweeps(n) => Step::Sweeps(*n),
            StepDto::Explore(n, label) => {
                if probabilities == ProbabilitySource::Known {
                    return Err(loc.near(
                        "Explore(",
                        "Explore needs P learnt",
                        "use probabilities: Learnt(...)",
                    ));
                }
                Step::Explore(*n, label.clone())
            }
            StepDto::Advise(r) => Step::Advise(match r {
                RecommendDto::Pair(a, b) => {
                    let (sa, sb) = (state(a)?, state(b)?);
                    if graph.pair(sa, sb).is_none() {
                        return Err(loc.nth(
                            "Advise(",
                            advice_index,
                            format!("action a^{b} is not applicable at via-point {a}"),
                            format!(
                                "applicable at {a}: {}",
                                applicable_names(&world, &graph, sa)
                            ),
                        ));
                    }
                    Advice::Pair {
                        state: sa,
                        target: sb,
                    }
                }
                RecommendDto::State(s) => Advice::State {
                    state: state(s)?,
                    from: None,
                },
                RecommendDto::StateFrom(s, from) => Advice::State {
                    state: state(s)?,
                    from: Some(state(from)?),
                },
            }),
        });
        if matches!(step, StepDto::Advise(_)) {
            advice_index += 1;
        }
    }
    if timeline.is_empty() {
        timeline.push(Step::Converge("final".into()));
    }

    // Expectations.
    let labels: Vec<&str> = timeline
        .iter()
        .filter_map(|s| match s {
            Step::Converge(l) | Step::Explore(_, l) => Some(l.as_str()),
            _ => None,
        })
        .collect();
    for (i, l) in labels.iter().enumerate() {
        if labels[..i].contains(l) {
            return Err(loc.name(
                l,
                format!("phase label {l:?} is used twice"),
                "give each Converge/Explore step its own label",
            ));
        }
    }
    if matches!(target, Target::Feature(_))
        && !timeline.iter().any(|s| matches!(s, Step::Explore(..)))
    {
        return Err(loc.near(
            "Feature(",
            "a feature target is found by exploration, but the timeline has no Explore step",
            "add Explore(EPISODES, \"label\")",
        ));
    }
    let no_target = matches!(dto.task.target, TargetDto::Nothing);
    let mut expect = Vec::new();
    for (phase, check) in &dto.expect {
        if !labels.contains(&phase.as_str()) {
            return Err(loc.name(
                phase,
                format!("no phase {phase:?} in the timeline"),
                format!("phases: {}", labels.join(", ")),
            ));
        }
        let check = match check {
            CheckDto::GreedyPath(names) => {
                Check::GreedyPath(names.iter().map(|n| state(n)).collect::<Result<_, _>>()?)
            }
            CheckDto::PassesThrough(n) => Check::PassesThrough(state(n)?),
            CheckDto::Avoids(n) => Check::Avoids(state(n)?),
            CheckDto::LoopFree => Check::LoopFree,
            CheckDto::Loops => Check::Loops,
            CheckDto::ReachesTarget if no_target => {
                return Err(loc.near(
                    "ReachesTarget",
                    "ReachesTarget, but the task has no target",
                    "use Loops or GreedyPath for a patrol task",
                ));
            }
            CheckDto::ReachesTarget => Check::ReachesTarget,
            CheckDto::WithinBounds => Check::WithinBounds,
            CheckDto::Converged => Check::Converged,
            CheckDto::SpeedupAtLeast(x) => {
                if !x.is_finite() {
                    return Err(loc.near(
                        "SpeedupAtLeast(",
                        format!("SpeedupAtLeast({x}): expected a finite number"),
                        "",
                    ));
                }
                if probabilities != ProbabilitySource::Known {
                    return Err(loc.near(
                        "SpeedupAtLeast(",
                        "SpeedupAtLeast measures sweeps with P known",
                        "use probabilities: Known(...)",
                    ));
                }
                Check::SpeedupAtLeast(*x)
            }
        };
        expect.push(Expectation {
            phase: phase.clone(),
            check,
        });
    }

    Ok(Scenario {
        name: dto.name,
        description: dto.description,
        path: loc.file.to_path_buf(),
        world,
        graph,
        task,
        target,
        params,
        model,
        execution,
        probabilities,
        seed: l.seed,
        timeline,
        expect,
        text: loc.text.to_string(),
    })
}

fn applicable_names(world: &World, graph: &Graph, s: StateId) -> String {
    let names: Vec<&str> = graph
        .targets(s)
        .iter()
        .map(|&t| world.via_points()[t as usize].name.as_str())
        .collect();
    if names.is_empty() {
        "nothing".into()
    } else {
        names.join(", ")
    }
}

fn learn_error(loc: &Locator<'_>, e: LearnError) -> ScenarioError {
    match &e {
        LearnError::InvalidParameter { name, .. } => {
            loc.near(&format!("{name}:"), e.to_string(), "see docs/scenarios.md")
        }
        _ => loc.at(1, 1, e.to_string(), ""),
    }
}
