//! Routes as data: via-point names, how they end, and the cells the
//! controllers drive through, so that a reader can check and draw them
//! without the Rust types.

use sculpt_advice::StateId;
use sculpt_learn::PathEnd;
use sculpt_scenario::RouteEnd;
use sculpt_topo::{ViaPointId, World};
use serde::Serialize;

/// A greedy route from the start, by names (the one vocabulary,
/// [`sculpt_scenario::Route`]), with the cells its controllers drive
/// through.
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
        if let PathEnd::Loop(back) = end {
            walk.push(back);
        }
        let end = RouteEnd::of(world, end);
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
        sculpt_scenario::by_name::arrows(&self.states)
    }

    /// How it ends, in words ([`RouteEnd`]'s `Display`).
    pub fn ending(&self) -> String {
        self.end.to_string()
    }

    /// The route without its cells.
    pub fn by_name(&self) -> sculpt_scenario::Route {
        sculpt_scenario::Route {
            states: self.states.clone(),
            end: self.end.clone(),
        }
    }
}
