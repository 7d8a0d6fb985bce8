//! What a session looks like from outside: plain data with serde and JSON
//! Schema derives, by via-point names (never internal indices). The HTTP
//! API of `sculpt-advisor` sends these as JSON; `docs/advisor.md` documents
//! them with their schema.

use schemars::JsonSchema;
use sculpt_scenario::{NamedStep, Neutralised, Recommendation, Route};
use serde::Serialize;

/// A global grid cell `[row, col]`, `(0, 0)` top-left.
pub type CellView = [usize; 2];

/// Everything about a session at one revision.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Snapshot {
    /// Increases by one with every change of the session (advice, undo,
    /// redo, exploration, an edit of the world or the task).
    pub revision: u64,
    /// The scenario's name and description.
    pub scenario: ScenarioView,
    /// The revision at which the world last changed.
    pub world_revision: u64,
    /// The task, once there is one (a session opened on a map has none until
    /// a start and a target are chosen).
    pub task: Option<TaskView>,
    /// What is learnt so far; `None` while there is no task.
    pub learning: Option<LearningView>,
    /// The timeline of advice and exploration, with what can be undone and
    /// redone.
    pub timeline: TimelineView,
    /// The world: maps, obstacles, via-points, features, pairs with their
    /// cell paths. It changes only when the world is edited; requests may
    /// leave it out (`?world=false`), and `world_revision` says when to
    /// fetch it again. Serialised last, so that a server can append the
    /// world's JSON (serialised once per world revision) to a snapshot
    /// serialised without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub world: Option<WorldView>,
}

/// The scenario a session was opened on.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct ScenarioView {
    /// Its name.
    pub name: String,
    /// Free text.
    pub description: String,
}

/// The world: the occupancy grid, its maps, via-points, features and the
/// controllers' paths.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct WorldView {
    /// Grid rows.
    pub rows: usize,
    /// Grid columns.
    pub cols: usize,
    /// The occupancy grid, one string per row: `#` obstacle, `.` free.
    pub grid: Vec<String>,
    /// The maps the grid is split into.
    pub maps: Vec<MapView>,
    /// The via-points (the learner's states), in the world's order.
    pub via_points: Vec<ViaPointView>,
    /// The visual features.
    pub features: Vec<FeatureView>,
    /// Every state-action pair `(s, a^t)` with the cells its controller
    /// follows.
    pub pairs: Vec<PairPathView>,
}

/// One map of the world.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct MapView {
    /// Its index in the tiling (row-major).
    pub index: usize,
    /// Its top-left global cell.
    pub origin: CellView,
    /// Its size `[rows, cols]`.
    pub size: [usize; 2],
}

/// A via-point of the world.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct ViaPointView {
    /// Its name.
    pub name: String,
    /// Its global cell.
    pub cell: CellView,
    /// Whether it lies on a border shared by two or more maps.
    pub linkage: bool,
    /// The maps it belongs to (indices of [`WorldView::maps`]).
    pub maps: Vec<usize>,
}

/// A visual feature of the world.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct FeatureView {
    /// Its name.
    pub name: String,
    /// Its global cell.
    pub cell: CellView,
}

/// The controller of one pair and its path.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct PairPathView {
    /// The state `s`.
    pub from: String,
    /// The target `t` of the action `a^t`.
    pub to: String,
    /// The cells of the controller's path, `s` first and `t` last.
    pub cells: Vec<CellView>,
    /// Its length in cells (1 per orthogonal step, √2 per diagonal one).
    pub length: f64,
}

/// The task being learnt.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct TaskView {
    /// The start via-point.
    pub start: String,
    /// The target.
    pub target: TargetView,
    /// The final reward `R`.
    pub final_reward: f64,
    /// Whether P is learnt from executions (then `explore` is available).
    pub probabilities_learnt: bool,
    /// The reward model (`Paper`, `Generic`, `Unbounded`, `Potential`).
    pub rewards: String,
    /// Whether the reward model keeps user rewards within the bounds.
    pub bounded: bool,
}

/// What the task aims for.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum TargetView {
    /// A via-point.
    ViaPoint {
        /// Its name.
        name: String,
    },
    /// A visual feature (the goals are the via-points that see it, once
    /// seen).
    Feature {
        /// Its name.
        name: String,
    },
    /// No target (a patrol).
    Nothing,
}

/// What has been learnt at the current revision.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct LearningView {
    /// The greedy route from the start.
    pub route: RouteView,
    /// The route before the last change, drawn faint (`None` at the first
    /// revision).
    pub previous_route: Option<RouteView>,
    /// Sweeps run so far.
    pub sweeps: usize,
    /// Whether the last convergence run met the tolerance.
    pub converged: bool,
    /// Controller executions so far (P learnt).
    pub executions: u64,
    /// The goals (a feature target's, once seen).
    pub goals: Vec<String>,
    /// Every via-point's value and greedy action.
    pub states: Vec<StateView>,
    /// Every pair's numbers, in the order of [`WorldView::pairs`].
    pub pairs: Vec<PairView>,
    /// The pairs recommended (positive bias) whose state's greedy action is
    /// another one: the bound holds the recommendation below what it would
    /// take to win.
    pub neutralised: Vec<NeutralisedView>,
    /// The per-sweep history of the advised pairs: the live r_v and Q
    /// curves (Figures 5 and 6), for the 24 most recently advised pairs,
    /// each thinned to at most 200 points (every k-th sweep; the last
    /// always kept).
    pub curves: Vec<CurveView>,
}

/// One via-point's value.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct StateView {
    /// Its name.
    pub name: String,
    /// `V(s) = max_a Q(s, a)` (0 at a goal, which ends the task).
    pub v: f64,
    /// The target of the greedy action, if any action is applicable.
    pub greedy: Option<String>,
    /// Whether it is a goal.
    pub goal: bool,
}

/// One pair's numbers.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct PairView {
    /// The state `s`.
    pub from: String,
    /// The target `t` of the action `a^t`.
    pub to: String,
    /// `Q(s, a)`.
    pub q: f64,
    /// The success probability (the estimate, when learnt).
    pub p: f64,
    /// The task reward `r_τ(s, a)`.
    pub task_reward: f64,
    /// The smoothed user reward `r_v(s, a)`.
    pub user_reward: f64,
    /// The bias: recommendations of the pair minus discouragements.
    pub bias: i64,
    /// The lower bound `L` of the user reward at this `Q`.
    pub lower: f64,
    /// The upper bound `U` of the user reward at this `Q`.
    pub upper: f64,
}

/// A greedy route ([`sculpt_scenario::Route`], flattened: `states` and the
/// typed `end`) and its sentences, rendered by the scenario layer's
/// `Display` (the one place the English is made), so that a front end
/// shows them without wording route ends itself.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct RouteView {
    /// The via-points visited and how the route ends.
    #[serde(flatten)]
    pub route: Route,
    /// The whole route in words: `start → hall-w (loops back to start)`.
    pub text: String,
    /// How it ends, in words: `reaches the target`, `loops back to start`
    /// or `stops at a dead end`.
    pub end_text: String,
}

impl From<Route> for RouteView {
    fn from(route: Route) -> RouteView {
        RouteView {
            text: route.to_string(),
            end_text: route.end.to_string(),
            route,
        }
    }
}

/// A route view reads as the route it shows (`view.states`, `view.end`).
impl std::ops::Deref for RouteView {
    type Target = Route;
    fn deref(&self) -> &Route {
        &self.route
    }
}

/// A recommendation held at its bound: the typed cause
/// ([`sculpt_scenario::Neutralised`], flattened) and its sentence, rendered
/// by the scenario layer's `Display` (the one place the English is made).
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct NeutralisedView {
    /// The recommended pair, the greedy action that stays, the loop it
    /// would have closed, its user reward and the bound.
    #[serde(flatten)]
    pub held: Neutralised,
    /// In words: `neutralised by the bound: …`.
    pub text: String,
}

/// The per-sweep history of one advised pair.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct CurveView {
    /// The state `s`.
    pub from: String,
    /// The target `t` of the action `a^t`.
    pub to: String,
    /// The sweep of each point.
    pub sweeps: Vec<usize>,
    /// The smoothed user reward after each of those sweeps.
    pub user_reward: Vec<f64>,
    /// `Q` after each of those sweeps.
    pub q: Vec<f64>,
}

/// The timeline: the steps given, and the steps undone that can be redone.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct TimelineView {
    /// The steps in effect, oldest first. The first (the initial
    /// convergence, or the loaded scenario's first phase) cannot be undone.
    pub steps: Vec<StepView>,
    /// The steps undone, the next to redo first.
    pub redo: Vec<StepView>,
    /// Whether `undo` has something to undo.
    pub can_undo: bool,
}

/// One step of the timeline.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct StepView {
    /// Its label (the phase label in a saved scenario).
    pub label: String,
    /// What it did.
    pub action: ActionView,
    /// The greedy route after it (`None` while there is no task).
    pub route: Option<RouteView>,
}

/// What a timeline step did.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ActionView {
    /// Learning from the scenario's start (or its first phase).
    Start,
    /// A recommendation.
    Advice {
        /// The recommendation.
        advice: Recommendation,
    },
    /// Episodes of exploration (P learnt).
    Explore {
        /// How many.
        episodes: usize,
    },
    /// Steps replayed from the loaded scenario's timeline.
    Scenario {
        /// Each step, typed by names.
        steps: Vec<NamedStep>,
    },
}
