//! The one vocabulary by via-point name: routes and how they end,
//! recommendations, timeline steps, expectations and what a check
//! observed, and a
//! recommendation neutralised by the bound. The scenario JSON
//! ([`crate::json`]), the experiment (`sculpt-experiment`), the session
//! (`sculpt-session`) and the advisor's HTTP API all use these types, and
//! their English is rendered here only, by [`std::fmt::Display`]: a front
//! end reads the typed fields and never parses a sentence.
//!
//! Each serialises as JSON with a `kind` tag in `snake_case` where it has
//! variants (`{"kind": "loop", "at": "start"}`); via-points are named, never
//! numbered.

use std::fmt;

use schemars::JsonSchema;
use sculpt_advice::{Advice, Graph, StateId};
use sculpt_learn::PathEnd;
use sculpt_topo::World;
use serde::Serialize;

fn name(world: &World, s: StateId) -> String {
    world.via_points()[s.get()].name.clone()
}

/// How a greedy route ends.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RouteEnd {
    /// At a goal.
    Goal,
    /// It comes back to the via-point `at`: a loop.
    Loop {
        /// The via-point it returns to.
        at: String,
    },
    /// At a via-point without actions that is not a goal.
    DeadEnd,
}

impl RouteEnd {
    /// The end of a greedy path of `world`'s learner.
    pub fn of(world: &World, end: PathEnd) -> RouteEnd {
        match end {
            PathEnd::Goal => RouteEnd::Goal,
            PathEnd::Loop(s) => RouteEnd::Loop { at: name(world, s) },
            PathEnd::DeadEnd => RouteEnd::DeadEnd,
        }
    }
}

impl fmt::Display for RouteEnd {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RouteEnd::Goal => f.write_str("reaches the target"),
            RouteEnd::Loop { at } => write!(f, "loops back to {at}"),
            RouteEnd::DeadEnd => f.write_str("stops at a dead end"),
        }
    }
}

/// A greedy route by names: the via-points visited, the start first (a
/// loop's repeated via-point is not repeated), and how it ends.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, JsonSchema)]
pub struct Route {
    /// The via-points visited, the start first.
    pub states: Vec<String>,
    /// How it ends.
    pub end: RouteEnd,
}

impl Route {
    /// The route of a greedy path (`states`, `end`) on `world`.
    pub fn of(world: &World, states: &[StateId], end: PathEnd) -> Route {
        Route {
            states: states.iter().map(|&s| name(world, s)).collect(),
            end: RouteEnd::of(world, end),
        }
    }

    /// Whether it ends at a goal.
    pub fn reaches_goal(&self) -> bool {
        self.end == RouteEnd::Goal
    }

    /// The via-points as `a → b → c`.
    pub fn text(&self) -> String {
        arrows(&self.states)
    }
}

/// `a → b → c (how it ends)`.
impl fmt::Display for Route {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({})", self.text(), self.end)
    }
}

/// Names joined by arrows: `a → b → c`.
pub fn arrows<S: AsRef<str>>(names: &[S]) -> String {
    names
        .iter()
        .map(AsRef::as_ref)
        .collect::<Vec<_>>()
        .join(" → ")
}

/// A recommendation by via-point names: the paper's two kinds of advice.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Recommendation {
    /// Recommend the action `a^action` at `state`: the pair
    /// `(state, a^action)`.
    Pair {
        /// The state.
        state: String,
        /// The action's target via-point.
        action: String,
    },
    /// Recommend the via-point `state`: each pair of the path to it from
    /// `from` (null: the task's start).
    State {
        /// The recommended via-point.
        state: String,
        /// Where the recommended path starts; null for the task's start.
        from: Option<String>,
    },
}

impl Recommendation {
    /// A piece of advice of `world`'s learner, by names.
    pub fn of(world: &World, advice: &Advice) -> Recommendation {
        match *advice {
            Advice::Pair { state, target } => Recommendation::Pair {
                state: name(world, state),
                action: name(world, target),
            },
            Advice::State { state, from } => Recommendation::State {
                state: name(world, state),
                from: from.map(|f| name(world, f)),
            },
        }
    }
}

/// `pair (s, a^t)`, `state s`, `state s from f`.
impl fmt::Display for Recommendation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Recommendation::Pair { state, action } => write!(f, "pair ({state}, a^{action})"),
            Recommendation::State { state, from: None } => write!(f, "state {state}"),
            Recommendation::State {
                state,
                from: Some(from),
            } => write!(f, "state {state} from {from}"),
        }
    }
}

/// Why a recommendation by names does not resolve to advice: typed, for a
/// front end to branch on, and rendered in one place (its
/// [`Refusal::message`] and [`Refusal::hint`], and its `Display`, which
/// joins them). The session, the Python face and the scenario layer all
/// resolve names through [`resolve`] and [`via_point`].
#[derive(Clone, Debug, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Refusal {
    /// A name that is not a via-point of the world.
    UnknownViaPoint {
        /// The name given (cut at `sculpt_topo::HINTED_NAME_LEN`
        /// characters).
        name: String,
        /// Up to three known names close to it.
        closest: Vec<String>,
    },
    /// The action `a^action` is not applicable at `state`.
    NotApplicable {
        /// The state.
        state: String,
        /// The action's target.
        action: String,
        /// The targets of the actions applicable at `state`.
        applicable: Vec<String>,
    },
    /// A recommended via-point that is where its path would start.
    EmptyRecommendation {
        /// The via-point.
        state: String,
    },
}

impl Refusal {
    /// What is wrong, in words.
    pub fn message(&self) -> String {
        match self {
            Refusal::UnknownViaPoint { name, .. } => format!("no via-point named {name:?}"),
            Refusal::NotApplicable { state, action, .. } => format!(
                "action a^{action} is not applicable at via-point {state}: they share no map region"
            ),
            Refusal::EmptyRecommendation { state } => format!(
                "via-point {state} is where the path starts: recommend another via-point, or give from"
            ),
        }
    }

    /// What would be accepted (empty when there is nothing to suggest).
    pub fn hint(&self) -> String {
        match self {
            Refusal::UnknownViaPoint { closest, .. } if !closest.is_empty() => {
                format!("did you mean {}?", closest.join(", "))
            }
            Refusal::NotApplicable {
                state, applicable, ..
            } => {
                let list: Vec<String> = applicable.iter().map(|t| format!("a^{t}")).collect();
                format!(
                    "applicable at {state}: {}",
                    if list.is_empty() {
                        "none".to_string()
                    } else {
                        list.join(", ")
                    }
                )
            }
            _ => String::new(),
        }
    }

    /// The refusal of `(s, a^t)` when it is not a pair of `graph`.
    pub fn not_applicable(world: &World, graph: &Graph, s: StateId, t: StateId) -> Refusal {
        Refusal::NotApplicable {
            state: name(world, s),
            action: name(world, t),
            applicable: graph
                .targets(s)
                .iter()
                .map(|&x| name(world, StateId(x)))
                .collect(),
        }
    }
}

/// `message (hint)`, or the message alone.
impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let hint = self.hint();
        if hint.is_empty() {
            write!(f, "{}", self.message())
        } else {
            write!(f, "{} ({hint})", self.message())
        }
    }
}

impl std::error::Error for Refusal {}

/// The via-point called `name`, or [`Refusal::UnknownViaPoint`] with the
/// closest names.
pub fn via_point(world: &World, name: &str) -> Result<StateId, Refusal> {
    world
        .via_point_id(name)
        .map(|v| StateId(v.0))
        .map_err(|_| unknown(name, world.via_points().iter().map(|v| v.name.as_str())))
}

/// [`Refusal::UnknownViaPoint`] of `name` among the `known` names: up to
/// three close ones, and the name cut at `sculpt_topo::HINTED_NAME_LEN`
/// characters.
pub fn unknown<'a>(name: &str, known: impl IntoIterator<Item = &'a str>) -> Refusal {
    let closest = sculpt_topo::closest_names(name, known)
        .into_iter()
        .map(str::to_string)
        .collect();
    let name = if name.chars().count() > sculpt_topo::HINTED_NAME_LEN {
        let short: String = name.chars().take(sculpt_topo::HINTED_NAME_LEN).collect();
        format!("{short}…")
    } else {
        name.to_string()
    };
    Refusal::UnknownViaPoint { name, closest }
}

/// A recommendation by names as advice of `world`'s learner on `graph`: a
/// pair must be applicable; a state must exist and not be where its path
/// starts (`from`, else `start`). Whether a recommended state can be
/// reached is the learner's to say (it plans the path).
pub fn resolve(
    world: &World,
    graph: &Graph,
    start: StateId,
    request: &Recommendation,
) -> Result<Advice, Refusal> {
    match request {
        Recommendation::Pair { state, action } => {
            let (s, t) = (via_point(world, state)?, via_point(world, action)?);
            if graph.pair(s, t).is_none() {
                return Err(Refusal::not_applicable(world, graph, s, t));
            }
            Ok(Advice::Pair {
                state: s,
                target: t,
            })
        }
        Recommendation::State { state, from } => {
            let s = via_point(world, state)?;
            let f = from.as_deref().map(|f| via_point(world, f)).transpose()?;
            if f.unwrap_or(start) == s {
                return Err(Refusal::EmptyRecommendation {
                    state: state.clone(),
                });
            }
            Ok(Advice::State { state: s, from: f })
        }
    }
}

/// A timeline step, by names (a scenario's [`crate::Step`]).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum NamedStep {
    /// Sweep to the tolerance; snapshot the phase `label`.
    Converge {
        /// The phase's label.
        label: String,
    },
    /// Exactly `count` sweeps.
    Sweeps {
        /// How many.
        count: usize,
    },
    /// `episodes` episodes of exploration; snapshot the phase `label`.
    Explore {
        /// How many.
        episodes: usize,
        /// The phase's label.
        label: String,
    },
    /// A recommendation.
    Advise {
        /// The recommendation.
        recommendation: Recommendation,
    },
}

impl NamedStep {
    /// A step of `world`'s scenario, by names.
    pub fn of(world: &World, step: &crate::Step) -> NamedStep {
        match step {
            crate::Step::Converge(label) => NamedStep::Converge {
                label: label.clone(),
            },
            crate::Step::Sweeps(count) => NamedStep::Sweeps { count: *count },
            crate::Step::Explore(episodes, label) => NamedStep::Explore {
                episodes: *episodes,
                label: label.clone(),
            },
            crate::Step::Advise(a) => NamedStep::Advise {
                recommendation: Recommendation::of(world, a),
            },
        }
    }
}

/// `converge (label)`, `N sweeps`, `explore N episodes (label)`, `advise …`.
impl fmt::Display for NamedStep {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NamedStep::Converge { label } => write!(f, "converge ({label})"),
            NamedStep::Sweeps { count } => write!(f, "{count} sweeps"),
            NamedStep::Explore { episodes, label } => {
                write!(f, "explore {episodes} episodes ({label})")
            }
            NamedStep::Advise { recommendation } => write!(f, "advise {recommendation}"),
        }
    }
}

/// An expectation's check, by names (a scenario's [`crate::Check`]).
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum NamedCheck {
    /// The greedy path from the start is exactly `states`.
    GreedyPath {
        /// The path expected.
        states: Vec<String>,
    },
    /// The greedy path from the start passes through `state`.
    PassesThrough {
        /// The via-point.
        state: String,
    },
    /// The greedy path from the start does not visit `state`.
    Avoids {
        /// The via-point.
        state: String,
    },
    /// From every state with `V > 0` the greedy path repeats no state.
    LoopFree,
    /// The greedy path from the start runs into a loop.
    Loops,
    /// The greedy path from the start reaches a goal.
    ReachesTarget,
    /// Every user reward lies within its bounds.
    WithinBounds,
    /// The phase's run met the tolerance.
    Converged,
    /// The advice's speed-up with P known is at least `ratio`.
    SpeedupAtLeast {
        /// The least ratio of sweeps (without advice / with it).
        ratio: f64,
    },
}

impl fmt::Display for NamedCheck {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NamedCheck::GreedyPath { states } => write!(f, "greedy path {}", arrows(states)),
            NamedCheck::PassesThrough { state } => write!(f, "passes through {state}"),
            NamedCheck::Avoids { state } => write!(f, "avoids {state}"),
            NamedCheck::LoopFree => f.write_str("loop-free from every state with V > 0"),
            NamedCheck::Loops => f.write_str("the greedy path loops"),
            NamedCheck::ReachesTarget => f.write_str("reaches the target"),
            NamedCheck::WithinBounds => f.write_str("user rewards within the bounds"),
            NamedCheck::Converged => f.write_str("converged"),
            NamedCheck::SpeedupAtLeast { ratio } => write!(f, "speed-up at least {ratio}"),
        }
    }
}

/// A pair whose user reward lies outside its bounds.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct OutsideBounds {
    /// The state.
    pub state: String,
    /// The action's target.
    pub action: String,
    /// The smoothed user reward `r_v`.
    pub user_reward: f64,
    /// The lower bound.
    pub lower_bound: f64,
    /// The upper bound.
    pub upper_bound: f64,
}

/// What a check saw, typed by what the check measures.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Observed {
    /// The greedy route from the start (`GreedyPath`, `PassesThrough`,
    /// `Avoids`, `Loops`, `ReachesTarget`).
    Route {
        /// The route.
        route: Route,
    },
    /// Sweeps run so far (`Converged`).
    Sweeps {
        /// The count.
        sweeps: usize,
    },
    /// The pairs outside their bounds, none when the check held
    /// (`WithinBounds`).
    Bounds {
        /// The pairs outside.
        outside: Vec<OutsideBounds>,
    },
    /// The via-points with `V > 0` whose greedy path loops, none when the
    /// check held (`LoopFree`).
    Loops {
        /// The via-points.
        from: Vec<String>,
    },
    /// Sweeps to the criterion without and with the advice (`SpeedupAtLeast`).
    Speedup {
        /// Without advice.
        without: usize,
        /// With the timeline's advice up front.
        with: usize,
        /// `without / max(with, 1)`.
        ratio: f64,
    },
}

impl fmt::Display for Observed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Observed::Route { route } => write!(f, "{route}"),
            Observed::Sweeps { sweeps } => write!(f, "{sweeps} sweeps"),
            Observed::Bounds { outside } if outside.is_empty() => {
                f.write_str("every user reward within its bounds")
            }
            Observed::Bounds { outside } => {
                for (i, o) in outside.iter().enumerate() {
                    if i > 0 {
                        f.write_str("; ")?;
                    }
                    write!(
                        f,
                        "({}, a^{}): r_v {:.4} outside ({:.4}, {:.4})",
                        o.state, o.action, o.user_reward, o.lower_bound, o.upper_bound
                    )?;
                }
                Ok(())
            }
            Observed::Loops { from } if from.is_empty() => f.write_str("no loop"),
            Observed::Loops { from } => write!(f, "loops from {}", from.join(", ")),
            Observed::Speedup {
                without,
                with,
                ratio,
            } => write!(
                f,
                "{without} sweeps without advice, {with} with: ×{ratio:.2}"
            ),
        }
    }
}

/// A recommended pair `(state, a^action)` (positive bias) that is not its
/// state's greedy action under a bounded reward model: the bound holds its
/// user reward below what it would take to win. The cause is typed: the
/// loop following it would have closed when it was given (the paper's
/// Figure 3), and the greedy action that stays.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct Neutralised {
    /// The state of the recommended pair.
    pub state: String,
    /// The target of its action.
    pub action: String,
    /// The greedy action's target at `state` instead (null: none).
    pub greedy: Option<String>,
    /// The loop following the recommendation would have closed when it was
    /// given (the greedy route from `action` then came back to `state`),
    /// `state` first and last; null when it would have closed none.
    pub closes_loop: Option<Vec<String>>,
    /// Its smoothed user reward `r_v`.
    pub user_reward: f64,
    /// The upper bound `U` that holds it.
    pub upper_bound: f64,
}

/// The one sentence: `neutralised by the bound: …; the bound holds r_v(s,
/// a^t) = … below U = …`.
impl fmt::Display for Neutralised {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("neutralised by the bound")?;
        match (&self.closes_loop, &self.greedy) {
            (Some(cycle), _) => write!(
                f,
                ": when it was given, following it would have closed the loop {}",
                arrows(cycle)
            )?,
            (None, Some(g)) => write!(f, ": a^{g} stays greedy at {}", self.state)?,
            (None, None) => {}
        }
        write!(
            f,
            "; the bound holds r_v({}, a^{}) = {:.4} below U = {:.4}",
            self.state, self.action, self.user_reward, self.upper_bound
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn route(states: &[&str], end: RouteEnd) -> Route {
        Route {
            states: states.iter().map(|s| s.to_string()).collect(),
            end,
        }
    }

    #[test]
    fn the_english_is_rendered_here() {
        let looped = route(&["start", "hall-w"], RouteEnd::Loop { at: "start".into() });
        assert_eq!(looped.to_string(), "start → hall-w (loops back to start)");
        assert_eq!(
            route(&["a"], RouteEnd::Goal).to_string(),
            "a (reaches the target)"
        );
        assert_eq!(RouteEnd::DeadEnd.to_string(), "stops at a dead end");
        assert!(!looped.reaches_goal());
        let pair = Recommendation::Pair {
            state: "start".into(),
            action: "west-office".into(),
        };
        assert_eq!(pair.to_string(), "pair (start, a^west-office)");
        let from = Recommendation::State {
            state: "hall-n".into(),
            from: Some("start".into()),
        };
        assert_eq!(from.to_string(), "state hall-n from start");
        let held = Neutralised {
            state: "hall-w".into(),
            action: "start".into(),
            greedy: Some("hall-n".into()),
            closes_loop: Some(vec!["hall-w".into(), "start".into(), "hall-w".into()]),
            user_reward: 0.012345,
            upper_bound: 0.02,
        };
        assert_eq!(
            held.to_string(),
            "neutralised by the bound: when it was given, following it would have closed the loop hall-w → start → hall-w; the bound holds r_v(hall-w, a^start) = 0.0123 below U = 0.0200"
        );
        let stays = Neutralised {
            closes_loop: None,
            ..held.clone()
        };
        assert!(
            stays
                .to_string()
                .starts_with("neutralised by the bound: a^hall-n stays greedy at hall-w; ")
        );
        let bare = Neutralised {
            closes_loop: None,
            greedy: None,
            ..held
        };
        assert!(
            bare.to_string()
                .starts_with("neutralised by the bound; the bound holds")
        );
    }

    /// Pins found by `cargo mutants` (docs/mutants.md): each branch of the
    /// words, and the one predicate.
    #[test]
    fn observations_in_words() {
        assert!(route(&["a"], RouteEnd::Goal).reaches_goal());
        assert_eq!(
            Observed::Bounds { outside: vec![] }.to_string(),
            "every user reward within its bounds"
        );
        let out = |state: &str, r: f64| OutsideBounds {
            state: state.into(),
            action: "t".into(),
            user_reward: r,
            lower_bound: -1.0,
            upper_bound: 0.05,
        };
        let two = Observed::Bounds {
            outside: vec![out("a", 0.1), out("b", -2.0)],
        };
        assert_eq!(
            two.to_string(),
            "(a, a^t): r_v 0.1000 outside (-1.0000, 0.0500); (b, a^t): r_v -2.0000 outside (-1.0000, 0.0500)"
        );
        let one = Observed::Bounds {
            outside: vec![out("a", 0.1)],
        };
        assert_eq!(
            one.to_string(),
            "(a, a^t): r_v 0.1000 outside (-1.0000, 0.0500)"
        );
        assert_eq!(Observed::Loops { from: vec![] }.to_string(), "no loop");
        assert_eq!(
            Observed::Loops {
                from: vec!["x".into(), "y".into()]
            }
            .to_string(),
            "loops from x, y"
        );
        assert_eq!(Observed::Sweeps { sweeps: 7 }.to_string(), "7 sweeps");
    }

    #[test]
    fn steps_in_words() {
        let advise = NamedStep::Advise {
            recommendation: Recommendation::State {
                state: "hall-n".into(),
                from: None,
            },
        };
        assert_eq!(advise.to_string(), "advise state hall-n");
        assert_eq!(NamedStep::Sweeps { count: 3 }.to_string(), "3 sweeps");
        let explore = NamedStep::Explore {
            episodes: 40,
            label: "e".into(),
        };
        assert_eq!(explore.to_string(), "explore 40 episodes (e)");
        assert_eq!(
            serde_json::to_value(&explore).unwrap(),
            serde_json::json!({"kind": "explore", "episodes": 40, "label": "e"})
        );
        assert_eq!(
            NamedStep::Converge { label: "c".into() }.to_string(),
            "converge (c)"
        );
    }

    #[test]
    fn json_is_tagged_by_kind() {
        let end = RouteEnd::Loop { at: "s".into() };
        assert_eq!(
            serde_json::to_value(&end).unwrap(),
            serde_json::json!({"kind": "loop", "at": "s"})
        );
        let pair = Recommendation::Pair {
            state: "a".into(),
            action: "b".into(),
        };
        assert_eq!(
            serde_json::to_value(&pair).unwrap(),
            serde_json::json!({"kind": "pair", "state": "a", "action": "b"})
        );
        let seen = Observed::Speedup {
            without: 6,
            with: 3,
            ratio: 2.0,
        };
        assert_eq!(seen.to_string(), "6 sweeps without advice, 3 with: ×2.00");
        assert_eq!(
            serde_json::to_value(&seen).unwrap(),
            serde_json::json!({"kind": "speedup", "without": 6, "with": 3, "ratio": 2.0})
        );
    }
}
