//! The one error type of sessions.

use sculpt_learn::LearnError;
use sculpt_scenario::ScenarioError;
use sculpt_topo::TopoError;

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
    #[error("action a^{to} is not applicable at via-point {from}: they share no map region (applicable at {from}: {})", applicable_text(.applicable))]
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
    /// The session cannot be saved as a scenario now.
    #[error("the session cannot be saved as a scenario now: {reason}")]
    NotSavable {
        /// Why the scenario it would write does not load.
        reason: String,
    },
    /// A request that needs a task before one is chosen (a session opened
    /// on a map).
    #[error("there is no task yet: choose a start and a target first")]
    NoTask,
    /// An edit of the world or the task that is not valid.
    #[error("{message}")]
    InvalidEdit {
        /// What is wrong.
        message: String,
    },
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

fn applicable_text(names: &[String]) -> String {
    if names.is_empty() {
        "none".into()
    } else {
        names
            .iter()
            .map(|n| format!("a^{n}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl SessionError {
    /// A stable name of the error's kind, e.g. `unknown_via_point`.
    pub fn code(&self) -> &'static str {
        match self {
            SessionError::UnknownViaPoint { .. } => "unknown_via_point",
            SessionError::NotApplicable { .. } => "not_applicable",
            SessionError::Unreachable { .. } => "unreachable",
            SessionError::EmptyRecommendation { .. } => "empty_recommendation",
            SessionError::NothingToUndo => "nothing_to_undo",
            SessionError::NothingToRedo => "nothing_to_redo",
            SessionError::NothingToExplore => "nothing_to_explore",
            SessionError::OutOfRange { .. } => "out_of_range",
            SessionError::TimelineFull { .. } => "timeline_full",
            SessionError::NoTask => "no_task",
            SessionError::NotSavable { .. } => "not_savable",
            SessionError::InvalidEdit { .. } => "invalid_edit",
            SessionError::Scenario(_) => "invalid_scenario",
            SessionError::Learn(_) => "learning_failed",
            SessionError::World(_) => "world_failed",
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
