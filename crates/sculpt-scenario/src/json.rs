//! The JSON contract of a replay (`cargo xtask run FILE... --json OUT`
//! writes an array of [`ScenarioReport`]), for independent checking.
//!
//! Every value is typed here, and the committed JSON Schema
//! `docs/json-schema.json` is generated from these types
//! ([`json_schema`]); a test fails when the two drift apart. Via-points are
//! named, never numbered; cells are `[row, col]` in the whole world, `(0,
//! 0)` at the top left. Pairs are listed in pair order: by state, then by
//! action target, the order of `graph_of`. Adding a field is a compatible
//! change; renaming or removing one bumps [`SCHEMA_VERSION`].

use schemars::JsonSchema;
use serde::Serialize;

use sculpt_advice::StateId;
use sculpt_learn::Target;
use sculpt_topo::{ActionId, ViaPointId};

use crate::by_name::{Recommendation, RouteEnd};
use crate::{Phase, Replay, Scenario, Verdict};

/// The version of this contract, the `schema_version` of every report.
///
/// Version 2 (the one vocabulary by name, `sculpt_scenario::by_name`):
/// `phases[].end` is a [`RouteEnd`] (same shape as version 1's), advice is a
/// [`Recommendation`] (same shape), and a verdict is typed — `check` is a
/// [`crate::NamedCheck`] (`{"kind": "passes_through", "state": "hall-n"}`)
/// and `observed` an [`crate::Observed`] (`{"kind": "route", "route":
/// {...}}`), replacing version 1's two strings `check` and `seen`.
pub const SCHEMA_VERSION: u32 = 2;

/// One replayed scenario.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct ScenarioReport {
    /// [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The scenario's name.
    pub scenario: String,
    /// The scenario file, as given (normalised).
    pub file: String,
    /// The scenario's description.
    pub description: String,
    /// The discount γ.
    pub gamma: f64,
    /// The final reward R.
    pub final_reward: f64,
    /// The start via-point.
    pub start: String,
    /// What the task reaches.
    pub target: TargetReport,
    /// Every via-point of the world.
    pub via_points: Vec<ViaPointReport>,
    /// The labelled phases, in timeline order.
    pub phases: Vec<PhaseReport>,
    /// The per-sweep history of the advised pairs.
    pub history: Vec<HistoryReport>,
    /// One verdict per expectation, in the file's order.
    pub verdicts: Vec<Verdict>,
    /// Whether every expectation held (false when there are none).
    pub passed: bool,
}

/// The task's target: one shape for every kind.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct TargetReport {
    /// `via_point`, `feature`, or `nothing` (a patrol task).
    pub kind: TargetKind,
    /// The via-point's or feature's name; null for `nothing`.
    pub name: Option<String>,
    /// The goal via-points: the target itself, the via-points a feature
    /// resolved to by the end of the replay (the closest ones seen to see
    /// it; empty while unseen), or none.
    pub via_points: Vec<String>,
}

/// What kind of target a task has.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum TargetKind {
    /// A via-point.
    ViaPoint,
    /// A visual feature, found by exploration.
    Feature,
    /// No target: a patrol task.
    Nothing,
}

/// A via-point.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct ViaPointReport {
    /// Its name.
    pub name: String,
    /// The maps it belongs to (two or more for a linkage via-point).
    pub maps: Vec<u32>,
    /// Its cell's row.
    pub row: usize,
    /// Its cell's column.
    pub col: usize,
}

/// A labelled snapshot of the learner.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct PhaseReport {
    /// The label of its `Converge` or `Explore` step.
    pub label: String,
    /// Whether the reward model keeps user rewards within the bounds.
    pub bounded: bool,
    /// The advice given so far, in order.
    pub advice: Vec<Recommendation>,
    /// Sweeps run so far (all phases).
    pub sweeps: usize,
    /// Whether the step's run met the tolerance.
    pub converged: bool,
    /// The goal via-points at this phase (a feature target's grow as it is
    /// seen).
    pub goals: Vec<String>,
    /// The greedy path from the start (a loop's repeated via-point is not
    /// repeated).
    pub greedy_path: Vec<String>,
    /// How the greedy path ends.
    pub end: RouteEnd,
    /// Whether the greedy path from the start repeats no via-point.
    pub loop_free: bool,
    /// Whether it reaches a goal.
    pub reached_target: bool,
    /// The via-points with `V > 0` whose greedy path runs into a loop.
    pub looping_from: Vec<String>,
    /// Controller executions so far (P learnt; 0 with P known).
    pub executions: u64,
    /// Every state-action pair, in pair order.
    pub pairs: Vec<PairReport>,
}

/// One state-action pair at a phase: its controller and its tables.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct PairReport {
    /// The state.
    pub from: String,
    /// The action's target.
    pub to: String,
    /// The controller's path length, in cells (diagonal steps count √2).
    pub length: f64,
    /// The controller's path, `[row, col]` cells from `from` to `to`.
    pub cells: Vec<[usize; 2]>,
    /// The success probability (the estimate, when P is learnt).
    pub p: f64,
    /// The task reward `r_τ`.
    pub task_reward: f64,
    /// The smoothed user reward `r_v`.
    pub user_reward: f64,
    /// The bias.
    pub bias: i64,
    /// `Q`.
    pub q: f64,
    /// The lower bound on the user reward at this `Q`.
    pub lower_bound: f64,
    /// The upper bound on the user reward at this `Q`.
    pub upper_bound: f64,
}

/// An advised pair after one sweep.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct HistoryReport {
    /// The learner's sweep count.
    pub sweep: usize,
    /// The state.
    pub from: String,
    /// The action's target.
    pub to: String,
    /// The smoothed user reward.
    pub user_reward: f64,
    /// `Q`.
    pub q: f64,
    /// The bias.
    pub bias: i64,
}

/// The JSON Schema of a `--json` file (an array of [`ScenarioReport`]),
/// as committed in `docs/json-schema.json`.
pub fn json_schema() -> serde_json::Value {
    let schema = schemars::schema_for!(Vec<ScenarioReport>);
    serde_json::to_value(schema).expect("a schema serialises")
}

impl Scenario {
    /// The replay as its JSON report (see [`crate::json`]).
    pub fn to_json(&self, replay: &Replay) -> ScenarioReport {
        let name = |s: StateId| self.state_name(s).to_string();
        let via_points = self
            .world
            .via_points()
            .iter()
            .map(|v| ViaPointReport {
                name: v.name.clone(),
                maps: v.maps.iter().map(|m| m.0).collect(),
                row: v.cell.row,
                col: v.cell.col,
            })
            .collect();
        ScenarioReport {
            schema_version: SCHEMA_VERSION,
            scenario: self.name.clone(),
            file: self.path.display().to_string(),
            description: self.description.clone(),
            gamma: self.params.gamma,
            final_reward: self.task.final_reward,
            start: name(self.task.start),
            target: self.target_report(replay),
            via_points,
            phases: replay.phases.iter().map(|p| self.phase_report(p)).collect(),
            history: replay
                .history
                .iter()
                .map(|h| HistoryReport {
                    sweep: h.sweep,
                    from: name(self.graph.source(h.pair)),
                    to: name(self.graph.target(h.pair)),
                    user_reward: h.user_reward,
                    q: h.q,
                    bias: h.bias,
                })
                .collect(),
            verdicts: replay.verdicts.clone(),
            passed: replay.passed() && !replay.verdicts.is_empty(),
        }
    }

    fn target_report(&self, replay: &Replay) -> TargetReport {
        let names = |goals: &[StateId]| {
            goals
                .iter()
                .map(|&g| self.state_name(g).to_string())
                .collect()
        };
        match self.target {
            Target::Feature(f) => TargetReport {
                kind: TargetKind::Feature,
                name: Some(self.world.feature(f).name.clone()),
                via_points: replay
                    .phases
                    .last()
                    .map_or_else(Vec::new, |p| names(&p.goals)),
            },
            Target::States if self.task.goals.is_empty() => TargetReport {
                kind: TargetKind::Nothing,
                name: None,
                via_points: Vec::new(),
            },
            Target::States => TargetReport {
                kind: TargetKind::ViaPoint,
                name: self
                    .task
                    .goals
                    .first()
                    .map(|&g| self.state_name(g).to_string()),
                via_points: names(&self.task.goals),
            },
        }
    }

    fn phase_report(&self, p: &Phase) -> PhaseReport {
        let names = |states: &[StateId]| {
            states
                .iter()
                .map(|&s| self.state_name(s).to_string())
                .collect()
        };
        PhaseReport {
            label: p.label.clone(),
            bounded: p.bounded,
            advice: p.advice.iter().map(|a| self.recommendation(a)).collect(),
            sweeps: p.sweeps,
            converged: p.converged,
            goals: names(&p.goals),
            greedy_path: names(&p.greedy_path),
            end: RouteEnd::of(&self.world, p.end),
            loop_free: p.loop_free(),
            reached_target: p.reached_target(),
            looping_from: names(&p.looping_from),
            executions: p.executions,
            pairs: p
                .pairs
                .iter()
                .map(|r| {
                    let edge = self
                        .world
                        .edge(ViaPointId(r.from.0), ActionId(r.to.0))
                        .expect("every pair of the graph is an edge of the world");
                    PairReport {
                        from: self.state_name(r.from).to_string(),
                        to: self.state_name(r.to).to_string(),
                        length: edge.length,
                        cells: edge.cells.iter().map(|c| [c.row, c.col]).collect(),
                        p: r.p,
                        task_reward: r.task_reward,
                        user_reward: r.user_reward,
                        bias: r.bias,
                        q: r.q,
                        lower_bound: r.bounds.0,
                        upper_bound: r.bounds.1,
                    }
                })
                .collect(),
        }
    }
}
