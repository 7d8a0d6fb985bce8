//! Routes as data: via-point names, how they end, and the cells the
//! controllers drive through, so that a reader can check and draw them
//! without the Rust types.

use sculpt_advice::StateId;
use sculpt_learn::PathEnd;
use sculpt_topo::{ViaPointId, World};
use serde::Serialize;

/// How a greedy route ends.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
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

/// A greedy route from the start.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Route {
    /// The via-points visited, the start first (a loop's repeated via-point
    /// is not repeated).
    pub states: Vec<String>,
    /// How it ends.
    pub end: RouteEnd,
    /// The grid cells `(row, col)` the controllers drive through, joined; a
    /// loop's closing controller included.
    pub cells: Vec<(usize, usize)>,
}

impl Route {
    /// The route of a greedy path on `world`.
    pub fn of(world: &World, states: &[StateId], end: PathEnd) -> Route {
        let name = |s: StateId| world.via_points()[s.get()].name.clone();
        let mut walk = states.to_vec();
        let end = match end {
            PathEnd::Goal => RouteEnd::Goal,
            PathEnd::DeadEnd => RouteEnd::DeadEnd,
            PathEnd::Loop(back) => {
                walk.push(back);
                RouteEnd::Loop { at: name(back) }
            }
        };
        let mut cells: Vec<(usize, usize)> = Vec::new();
        for w in walk.windows(2) {
            let edge = world
                .edge(ViaPointId(w[0].0), ViaPointId(w[1].0).action())
                .expect("greedy steps are applicable controllers");
            let skip = usize::from(!cells.is_empty());
            cells.extend(edge.cells[skip..].iter().map(|c| (c.row, c.col)));
        }
        Route {
            states: states.iter().map(|&s| name(s)).collect(),
            end,
            cells,
        }
    }

    /// Whether it ends at a goal.
    pub fn reaches_goal(&self) -> bool {
        self.end == RouteEnd::Goal
    }

    /// `a → b → c`.
    pub fn text(&self) -> String {
        self.states.join(" → ")
    }

    /// How it ends, in words.
    pub fn ending(&self) -> String {
        match &self.end {
            RouteEnd::Goal => "reaches the target".into(),
            RouteEnd::Loop { at } => format!("loops back to {at}"),
            RouteEnd::DeadEnd => "stops at a dead end".into(),
        }
    }
}
