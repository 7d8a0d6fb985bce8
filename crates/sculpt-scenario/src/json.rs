//! A replay as JSON, for independent checking.

use serde_json::{Value, json};

use crate::{Replay, Scenario};

impl Scenario {
    /// The replay as JSON: `{"scenario", "gamma", "start", "target",
    /// "via_points": [{"name", "maps", "row", "col"}], "phases": [{"label",
    /// "bounded", "advice", "sweeps", "greedy_path", "end", "loop_free",
    /// "reached_target", "executions", "pairs": [{"from", "to", "p",
    /// "task_reward", "user_reward", "bias", "q", "lower_bound",
    /// "upper_bound"}]}], "history": [...], "verdicts": [...]}`. Pairs are
    /// listed in action-index order per state.
    pub fn to_json(&self, replay: &Replay) -> Value {
        let name = |s: sculpt_advice::StateId| self.state_name(s).to_string();
        let via_points: Vec<Value> = self
            .world
            .via_points()
            .iter()
            .map(|v| json!({"name": v.name, "maps": v.maps.iter().map(|m| m.0).collect::<Vec<_>>(), "row": v.cell.row, "col": v.cell.col}))
            .collect();
        let target = match self.target {
            sculpt_learn::Target::Feature(f) => json!({"feature": self.world.feature(f).name}),
            sculpt_learn::Target::States => {
                json!(self.task.goals.iter().map(|&g| name(g)).collect::<Vec<_>>())
            }
        };
        let phases: Vec<Value> = replay
            .phases
            .iter()
            .map(|p| {
                json!({
                    "label": p.label,
                    "bounded": p.bounded,
                    "advice": p.advice,
                    "sweeps": p.sweeps,
                    "converged": p.converged,
                    "greedy_path": p.greedy_path.iter().map(|&s| name(s)).collect::<Vec<_>>(),
                    "end": format!("{:?}", p.end),
                    "loop_free": p.loop_free(),
                    "reached_target": p.reached_target(),
                    "executions": p.executions,
                    "pairs": p.pairs.iter().map(|r| json!({
                        "from": name(r.from), "to": name(r.to), "p": r.p, "task_reward": r.task_reward,
                        "user_reward": r.user_reward, "bias": r.bias, "q": r.q,
                        "lower_bound": r.bounds.0, "upper_bound": r.bounds.1,
                    })).collect::<Vec<_>>(),
                })
            })
            .collect();
        let history: Vec<Value> = replay
            .history
            .iter()
            .map(|h| {
                let (s, t) = (self.graph.source(h.pair), self.graph.target(h.pair));
                json!({"sweep": h.sweep, "from": name(s), "to": name(t), "user_reward": h.user_reward, "q": h.q, "bias": h.bias})
            })
            .collect();
        let verdicts: Vec<Value> = replay
            .verdicts
            .iter()
            .map(
                |v| json!({"phase": v.phase, "check": v.check, "passed": v.passed, "seen": v.seen}),
            )
            .collect();
        json!({
            "scenario": self.name,
            "gamma": self.params.gamma,
            "start": name(self.task.start),
            "target": target,
            "via_points": via_points,
            "phases": phases,
            "history": history,
            "verdicts": verdicts,
        })
    }
}
