//! The one error type of sessions.

use schemars::JsonSchema;
use sculpt_grid::GridError;
use sculpt_learn::LearnError;
use sculpt_scenario::{Refusal, ScenarioError};
use sculpt_topo::TopoError;
use serde::Serialize;

/// Why a session refused a request. Every variant names the problem by
/// via-point names and says what would be accepted; [`SessionError::code`]
/// is a stable machine-readable name for it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SessionError {
    /// A via-point name that is not in the world.
    #[error("unknown via-point {name:?}")]
    UnknownViaPoint {
        /// The name given.
        name: String,
        /// The closest known names, for the hint.
        known: Vec<String>,
    },
    /// The recommended pair's action is not applicable at its state.
    #[error("{}", not_applicable_text(from, to, applicable))]
    NotApplicable {
        /// The state.
        from: String,
        /// The action's target.
        to: String,
        /// The targets of the actions applicable at `from`.
        applicable: Vec<String>,
    },
    /// A recommended via-point that cannot be reached from where the path
    /// to it would start.
    #[error("via-point {state} cannot be reached from {from}: there is no path to recommend")]
    Unreachable {
        /// The via-point recommended.
        state: String,
        /// Where the path would start.
        from: String,
    },
    /// A recommendation of the state the path starts from (an empty path).
    #[error(
        "via-point {state} is where the path starts: recommend another via-point, or give from"
    )]
    EmptyRecommendation {
        /// The via-point.
        state: String,
    },
    /// `undo` with nothing to undo.
    #[error("nothing to undo: the first step of the timeline cannot be undone")]
    NothingToUndo,
    /// `redo` with nothing undone.
    #[error("nothing to redo")]
    NothingToRedo,
    /// `explore` asked of a task whose P is known.
    #[error(
        "this scenario's success probabilities are known: there is nothing to explore (open a scenario with probabilities: Learnt(...))"
    )]
    NothingToExplore,
    /// A count out of its range.
    #[error("{what} = {value}: expected {expected}")]
    OutOfRange {
        /// What was given.
        what: &'static str,
        /// The value.
        value: u64,
        /// The accepted range.
        expected: String,
    },
    /// The timeline holds as many steps as a session keeps.
    #[error(
        "the timeline is full ({limit} steps): save the session and open the saved scenario to go on"
    )]
    TimelineFull {
        /// The limit.
        limit: usize,
    },
    /// The session cannot be saved as a scenario now: the scenario it
    /// would write does not load (the cause).
    #[error("the session cannot be saved as a scenario now: {cause}")]
    NotSavable {
        /// Why the scenario it would write does not load (in the message
        /// too, so it is not also the error's `source`).
        cause: Box<ScenarioError>,
    },
    /// A request that needs a task before one is chosen (a session opened
    /// on a map).
    #[error("there is no task yet: choose a start and a target first")]
    NoTask,
    /// An edit of a draft's world or task that is not valid.
    #[error(transparent)]
    InvalidEdit(#[from] InvalidEdit),
    /// The scenario did not load or does not replay.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The learner refused.
    #[error("learning failed: {0}")]
    Learn(#[from] LearnError),
    /// The world refused.
    #[error("the world failed: {0}")]
    World(#[from] TopoError),
}

/// Why an edit of a draft was refused, typed. A loader's error is part
/// of the message (the API sends the message alone), so it is a field, not
/// the error's `source`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum InvalidEdit {
    /// The map file does not load.
    #[error("{}: the map does not load: {cause}", path.display())]
    MapFile {
        /// The server-side path.
        path: std::path::PathBuf,
        /// The loader's error.
        cause: GridError,
    },
    /// The uploaded map text is not a map.
    #[error("the map text does not parse: {0}")]
    MapText(GridError),
    /// The map cannot be split into 50×50 maps.
    #[error("the map cannot be split into 50×50 maps: {0}")]
    Split(GridError),
    /// A via-point name not of ASCII letters, digits, `_` and `-`.
    #[error("via-point name {0:?}: use ASCII letters, digits, `_` and `-`")]
    BadName(String),
    /// A via-point name already taken.
    #[error("a via-point is already named {0:?}")]
    NameTaken(String),
    /// A cell outside the map.
    #[error("cell {cell:?} is outside the {rows}×{cols} map")]
    Outside {
        /// The cell `[row, col]`.
        cell: [usize; 2],
        /// The map's rows.
        rows: usize,
        /// The map's columns.
        cols: usize,
    },
    /// A cell on an obstacle.
    #[error("cell {0:?} is an obstacle: place via-points on free cells")]
    Obstacle([usize; 2]),
    /// A task whose target is its start.
    #[error("the target {0:?} is the start: choose two via-points")]
    TargetIsStart(String),
}

/// The one rendering of the refusal ([`Refusal`]'s).
fn not_applicable_text(from: &str, to: &str, applicable: &[String]) -> String {
    Refusal::NotApplicable {
        state: from.to_string(),
        action: to.to_string(),
        applicable: applicable.to_vec(),
    }
    .to_string()
}

impl From<Refusal> for SessionError {
    fn from(r: Refusal) -> SessionError {
        match r {
            Refusal::UnknownViaPoint { name, closest } => SessionError::UnknownViaPoint {
                name,
                known: closest,
            },
            Refusal::NotApplicable {
                state,
                action,
                applicable,
            } => SessionError::NotApplicable {
                from: state,
                to: action,
                applicable,
            },
            Refusal::EmptyRecommendation { state } => SessionError::EmptyRecommendation { state },
        }
    }
}

/// The kind of a [`SessionError`], by a stable name (`unknown_via_point`,
/// …): what a client branches on. Serialised as that name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ErrorCode {
    /// A via-point name not in the world.
    UnknownViaPoint,
    /// A pair whose action is not applicable at its state.
    NotApplicable,
    /// A recommended via-point with no path to it.
    Unreachable,
    /// A recommended via-point that is the path's own start.
    EmptyRecommendation,
    /// Undo at the first step.
    NothingToUndo,
    /// Redo with nothing undone.
    NothingToRedo,
    /// Exploration with P known.
    NothingToExplore,
    /// A count or budget outside its range.
    OutOfRange,
    /// The timeline holds as many steps as it may.
    TimelineFull,
    /// A learning command before the task is chosen.
    NoTask,
    /// A timeline that would not load as a scenario.
    NotSavable,
    /// An edit of a draft's world that is refused.
    InvalidEdit,
    /// A scenario that does not parse or validate.
    InvalidScenario,
    /// The learner refused.
    LearningFailed,
    /// The world refused.
    WorldFailed,
}

impl ErrorCode {
    /// Every code.
    pub const ALL: [ErrorCode; 15] = [
        ErrorCode::UnknownViaPoint,
        ErrorCode::NotApplicable,
        ErrorCode::Unreachable,
        ErrorCode::EmptyRecommendation,
        ErrorCode::NothingToUndo,
        ErrorCode::NothingToRedo,
        ErrorCode::NothingToExplore,
        ErrorCode::OutOfRange,
        ErrorCode::TimelineFull,
        ErrorCode::NoTask,
        ErrorCode::NotSavable,
        ErrorCode::InvalidEdit,
        ErrorCode::InvalidScenario,
        ErrorCode::LearningFailed,
        ErrorCode::WorldFailed,
    ];

    /// The stable name, e.g. `unknown_via_point`.
    pub fn as_str(self) -> &'static str {
        match self {
            ErrorCode::UnknownViaPoint => "unknown_via_point",
            ErrorCode::NotApplicable => "not_applicable",
            ErrorCode::Unreachable => "unreachable",
            ErrorCode::EmptyRecommendation => "empty_recommendation",
            ErrorCode::NothingToUndo => "nothing_to_undo",
            ErrorCode::NothingToRedo => "nothing_to_redo",
            ErrorCode::NothingToExplore => "nothing_to_explore",
            ErrorCode::OutOfRange => "out_of_range",
            ErrorCode::TimelineFull => "timeline_full",
            ErrorCode::NoTask => "no_task",
            ErrorCode::NotSavable => "not_savable",
            ErrorCode::InvalidEdit => "invalid_edit",
            ErrorCode::InvalidScenario => "invalid_scenario",
            ErrorCode::LearningFailed => "learning_failed",
            ErrorCode::WorldFailed => "world_failed",
        }
    }

    /// Whether the session's state is in the way (nothing to undo or
    /// redo, a full timeline, no task yet, nothing to explore, a timeline
    /// that cannot be saved), rather than the request naming something
    /// that does not work.
    pub fn is_conflict(self) -> bool {
        matches!(
            self,
            ErrorCode::NothingToUndo
                | ErrorCode::NothingToRedo
                | ErrorCode::TimelineFull
                | ErrorCode::NoTask
                | ErrorCode::NothingToExplore
                | ErrorCode::NotSavable
        )
    }
}

impl std::fmt::Display for ErrorCode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl SessionError {
    /// The error's kind.
    pub fn code(&self) -> ErrorCode {
        match self {
            SessionError::UnknownViaPoint { .. } => ErrorCode::UnknownViaPoint,
            SessionError::NotApplicable { .. } => ErrorCode::NotApplicable,
            SessionError::Unreachable { .. } => ErrorCode::Unreachable,
            SessionError::EmptyRecommendation { .. } => ErrorCode::EmptyRecommendation,
            SessionError::NothingToUndo => ErrorCode::NothingToUndo,
            SessionError::NothingToRedo => ErrorCode::NothingToRedo,
            SessionError::NothingToExplore => ErrorCode::NothingToExplore,
            SessionError::OutOfRange { .. } => ErrorCode::OutOfRange,
            SessionError::TimelineFull { .. } => ErrorCode::TimelineFull,
            SessionError::NoTask => ErrorCode::NoTask,
            SessionError::NotSavable { .. } => ErrorCode::NotSavable,
            SessionError::InvalidEdit { .. } => ErrorCode::InvalidEdit,
            SessionError::Scenario(_) => ErrorCode::InvalidScenario,
            SessionError::Learn(_) => ErrorCode::LearningFailed,
            SessionError::World(_) => ErrorCode::WorldFailed,
        }
    }

    /// A hint saying what would be accepted, if there is one.
    pub fn hint(&self) -> Option<String> {
        match self {
            SessionError::UnknownViaPoint { known, .. } if !known.is_empty() => {
                Some(format!("did you mean {}?", known.join(", ")))
            }
            _ => None,
        }
    }
}
