//! Loading a scenario: RON text → DTOs → validated core types.

use std::path::{Path, PathBuf};

use sculpt_advice::{Advice, Graph, RewardModel, StateId};
use sculpt_learn::{ExploreParams, LearnParams, Target, Task};
use sculpt_topo::{ExecutionModel, World};

use crate::ScenarioError;
use crate::dto::ScenarioDto;
use crate::error::{Location, Places, normalise};
use crate::spans::{Spans, line_column};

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
///
/// Its parts are read through methods and cannot be changed in place: a
/// scenario is only ever made by validating a whole (a file, a text, or a
/// [`crate::ScenarioBuilder`]), so what [`Scenario::to_ron`] writes is
/// always what it holds. To change one, build another.
///
/// ```compile_fail
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/paper.ron");
/// let mut scenario = sculpt_scenario::Scenario::load(path).unwrap();
/// scenario.params.gamma = 0.5; // private: a scenario is not edited in place
/// ```
#[derive(Debug)]
pub struct Scenario {
    /// The scenario's name.
    pub(crate) name: String,
    /// Free text.
    pub(crate) description: String,
    /// The file it was loaded from (normalised: `a/../b` is `b`).
    pub(crate) path: PathBuf,
    /// The world.
    pub(crate) world: World,
    /// The learner's graph of the world (`graph_of`).
    pub(crate) graph: Graph,
    /// The task (goals empty for a feature target until it is seen).
    pub(crate) task: Task,
    /// What the target is.
    pub(crate) target: Target,
    /// Learning parameters.
    pub(crate) params: LearnParams,
    /// How advice becomes reward.
    pub(crate) model: RewardModel,
    /// How controllers execute.
    pub(crate) execution: ExecutionModel,
    /// Known or learnt P.
    pub(crate) probabilities: ProbabilitySource,
    /// Seed of the simulator and of exploration.
    pub(crate) seed: u64,
    /// The timeline.
    pub(crate) timeline: Vec<Step>,
    /// The expectations.
    pub(crate) expect: Vec<Expectation>,
    /// Where each value of the file is, for located errors.
    pub(crate) spans: Spans,
    /// The file as parsed (or as built), for [`Scenario::to_ron`].
    pub(crate) dto: ScenarioDto,
}

impl Scenario {
    /// The scenario's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Free text.
    pub fn description(&self) -> &str {
        &self.description
    }

    /// The file it was loaded from (normalised: `a/../b` is `b`).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The learner's graph of the world (`graph_of`).
    pub fn graph(&self) -> &Graph {
        &self.graph
    }

    /// The task (goals empty for a feature target until it is seen).
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// What the target is.
    pub fn target(&self) -> Target {
        self.target
    }

    /// Learning parameters.
    pub fn params(&self) -> LearnParams {
        self.params
    }

    /// How advice becomes reward.
    pub fn model(&self) -> &RewardModel {
        &self.model
    }

    /// How controllers execute.
    pub fn execution(&self) -> &ExecutionModel {
        &self.execution
    }

    /// Known or learnt P.
    pub fn probabilities(&self) -> &ProbabilitySource {
        &self.probabilities
    }

    /// Seed of the simulator and of exploration.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The timeline.
    pub fn timeline(&self) -> &[Step] {
        &self.timeline
    }

    /// The expectations.
    pub fn expect(&self) -> &[Expectation] {
        &self.expect
    }
}

impl Scenario {
    /// Reads and validates the scenario file at `path`. Relative file names
    /// inside it are relative to its folder.
    ///
    /// # Errors
    /// A missing file, a folder, an unreadable or binary file; otherwise as
    /// [`Scenario::parse`].
    pub fn load(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        let file = normalise(path);
        let bytes = std::fs::read(path).map_err(|source| {
            if path.is_dir() {
                ScenarioError::NotAFile { file: file.clone() }
            } else if source.kind() == std::io::ErrorKind::NotFound {
                ScenarioError::Missing { file: file.clone() }
            } else {
                ScenarioError::Read {
                    file: file.clone(),
                    source,
                }
            }
        })?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let offset = e.utf8_error().valid_up_to();
            let prefix = std::str::from_utf8(&e.as_bytes()[..offset]).unwrap_or("");
            let (line, column) = line_column(prefix, prefix.len());
            ScenarioError::NotText {
                location: Location {
                    file: file.clone(),
                    line,
                    column,
                },
                offset,
            }
        })?;
        Scenario::parse(&text, path)
    }

    /// Validates scenario `text` as if read from `path` (used for error
    /// locations and to resolve relative file names).
    ///
    /// # Errors
    /// Every problem located as `file:line:column: message (hint: …)`: RON
    /// syntax, unknown or missing fields, values of the wrong type; unknown
    /// via-points or features, actions that are not applicable, numbers out
    /// of range, NaN or infinite, map and points files that do not load,
    /// and the rules of `docs/scenarios.md`.
    pub fn parse(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
        Scenario::parse_with(text, path, None)
    }

    /// Validates a scenario that came from elsewhere (a client of a
    /// server), called `name` in error messages: as [`Scenario::parse`],
    /// except that it reads no file, so its world is a `Grid` world (as
    /// [`Scenario::to_ron`] writes). A file name in it (`Maps`'s `maps` or
    /// `points`, `Split`'s `map` or `points`) is refused at that name.
    ///
    /// # Errors
    /// As [`Scenario::parse`], and [`ScenarioError::Invalid`] at the first
    /// file name of the world section.
    pub fn parse_uploaded(text: &str, name: &str) -> Result<Scenario, ScenarioError> {
        Scenario::parse_uploaded_within(text, name, &sculpt_topo::WorkLimits::DEFAULT)
    }

    /// [`Scenario::parse_uploaded`] with a ceiling on the world's work: the
    /// world is refused above `ceiling` (or above its own, lower,
    /// `max_memory_gb`), and a `max_memory_gb` above `ceiling` is refused
    /// at its place. A server sets the ceiling so that its sessions fit in
    /// its memory.
    ///
    /// # Errors
    /// As [`Scenario::parse_uploaded`].
    pub fn parse_uploaded_within(
        text: &str,
        name: &str,
        ceiling: &sculpt_topo::WorkLimits,
    ) -> Result<Scenario, ScenarioError> {
        Scenario::parse_with(text, Path::new(name), Some(*ceiling))
    }

    /// [`Scenario::parse`], reading the files it names, or (with a work
    /// ceiling) refusing them.
    fn parse_with(
        text: &str,
        path: &Path,
        upload: Option<sculpt_topo::WorkLimits>,
    ) -> Result<Scenario, ScenarioError> {
        let file = normalise(path);
        let spans = Spans::parse(text);
        let places = Places {
            file: &file,
            spans: &spans,
            reads_files: upload.is_none(),
            ceiling: upload,
        };
        if text.trim().is_empty() {
            return Err(places.invalid(
                "", crate::error::Problem::Missing,
                "empty scenario file",
                "a scenario is `Scenario(name: ..., world: ..., task: ..., timeline: [...], expect: [...])`",
            ));
        }
        let dto: ScenarioDto = ron::from_str(text).map_err(|e| syntax_error(&places, &e))?;
        let built = crate::build::build(dto, &places)?;
        Ok(Scenario { spans, ..built })
    }
}

/// A RON error, with the path of the value the parser was reading when the
/// error is about a value (its type or range).
fn syntax_error(places: &Places<'_>, e: &ron::error::SpannedError) -> ScenarioError {
    use ron::error::Error as E;
    let (mut line, mut column) = (e.span.start.line.max(1), e.span.start.col.max(1));
    let about_a_value = matches!(
        e.code,
        E::IntegerOutOfBounds
            | E::InvalidIntegerDigit { .. }
            | E::InvalidValueForType { .. }
            | E::ExpectedInteger
            | E::ExpectedFloat
            | E::ExpectedString
            | E::ExpectedBoolean
            | E::ExpectedDifferentLength { .. }
            | E::ExpectedArray
            | E::ExpectedOption
    );
    let mut message = e.code.to_string();
    if about_a_value {
        // At the start of the value the parser was reading (ron points
        // inside it, e.g. past a sign), named by its path.
        if let Some(path) = places.spans.path_at(line, column) {
            message = format!("{path}: {message}");
            (line, column) = places.spans.locate(path);
        }
    }
    let hint = match e.code {
        E::IntegerOutOfBounds => "counts and cells are whole numbers from 0 up",
        E::ExpectedOption => "an optional value is written Some(...) or None",
        _ => "docs/scenarios.md describes the format",
    };
    ScenarioError::Syntax {
        location: Location {
            file: places.file.to_path_buf(),
            line,
            column,
        },
        message,
        hint: hint.into(),
    }
}
