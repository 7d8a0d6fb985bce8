//! Variants of a scenario for sweeps: the same world with another final
//! reward, seed or timeline, validated as a file is.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::build::Names;
use crate::dto::StepDto;
use crate::error::Places;
use crate::spans::Spans;
use crate::{Scenario, ScenarioError, Step};

/// Timeline steps by via-point names, written exactly as a scenario's
/// `timeline: [...]` (`Converge("label")`, `Sweeps(n)`,
/// `Explore(n, "label")`, `Advise(Pair("a", "b"))`, `Advise(State("a"))`,
/// `Advise(StateFrom("a", "from"))`), not yet resolved against a world: a
/// sweep file holds one per advice schedule and applies it to every
/// scenario of the sweep. Deserialize it from RON.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(transparent)]
pub struct Fragment(Vec<StepDto>);

impl Fragment {
    /// Steps in the fragment.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether it has no step.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The fragment as RON, as a scenario's timeline writes it.
    pub fn to_ron(&self) -> String {
        ron::to_string(&self.0).expect("steps are names and numbers")
    }

    /// Whether every step is an `Advise` step.
    pub fn only_advice(&self) -> bool {
        self.0.iter().all(|s| matches!(s, StepDto::Advise(_)))
    }

    /// The steps resolved against `scenario`'s world. Errors are located at
    /// `WHERE:1:1` (`where_` names the fragment, e.g. the sweep file and
    /// schedule), the message naming the value (`timeline[i]`).
    ///
    /// # Errors
    /// An unknown via-point (with the closest names), an action that is not
    /// applicable at its state.
    pub fn steps(&self, scenario: &Scenario, where_: &str) -> Result<Vec<Step>, ScenarioError> {
        let file = PathBuf::from(where_);
        let spans = Spans::default();
        let places = Places {
            file: &file,
            spans: &spans,
            reads_files: false,
            ceiling: None,
        };
        let names = Names {
            world: &scenario.world,
            graph: &scenario.graph,
            places: &places,
        };
        self.0
            .iter()
            .enumerate()
            .map(|(i, step)| {
                let at = format!("timeline[{i}]");
                Ok(match step {
                    StepDto::Converge(label) => Step::Converge(label.clone()),
                    StepDto::Sweeps(n) => Step::Sweeps(*n),
                    StepDto::Explore(n, label) => Step::Explore(*n, label.clone()),
                    StepDto::Advise(r) => {
                        Step::Advise(crate::build::timeline::advice(r, &names, &at)?)
                    }
                })
            })
            .collect()
    }
}

/// How a [`Variant`]'s steps meet the scenario's timeline.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Edit {
    /// The steps replace the scenario's timeline; its expectations on
    /// phases that no longer exist are dropped.
    #[default]
    Replace,
    /// The steps follow the scenario's timeline; its expectations stay.
    Append,
}

/// What [`Scenario::variant`] changes; `None` keeps the scenario's own.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Variant {
    /// The task's final reward R.
    pub final_reward: Option<f64>,
    /// The seed of the simulator and of exploration.
    pub seed: Option<u64>,
    /// Steps (resolved with [`Fragment::steps`]) and how they meet the
    /// timeline.
    pub timeline: Option<(Edit, Vec<Step>)>,
}

impl Scenario {
    /// This scenario with `variant`'s changes, validated by the code that
    /// validates a file (the world is rebuilt from its grid, inline, as
    /// [`Scenario::to_ron`] writes it: a world build's work). Errors are
    /// located at `NAME (variant):1:1`, the message naming the value.
    ///
    /// # Errors
    /// What a file with these values would give: a final reward that is not
    /// finite and positive, an `Explore` step with P known, an empty
    /// timeline, a feature target with no `Explore` step, …
    pub fn variant(&self, variant: &Variant) -> Result<Scenario, ScenarioError> {
        let (timeline, expect) = match &variant.timeline {
            None => (self.timeline.clone(), self.expect.clone()),
            Some((Edit::Append, steps)) => {
                let mut t = self.timeline.clone();
                t.extend(steps.iter().cloned());
                (t, self.expect.clone())
            }
            Some((Edit::Replace, steps)) => {
                let phases: Vec<&str> = steps
                    .iter()
                    .filter_map(|s| match s {
                        Step::Converge(l) | Step::Explore(_, l) => Some(l.as_str()),
                        _ => None,
                    })
                    .collect();
                let kept = self
                    .expect
                    .iter()
                    .filter(|e| phases.contains(&e.phase.as_str()))
                    .cloned()
                    .collect();
                (steps.clone(), kept)
            }
        };
        let mut dto = self.saved_dto(&timeline, &expect);
        if let Some(r) = variant.final_reward {
            dto.task.final_reward = r;
        }
        if let Some(seed) = variant.seed {
            dto.learning.seed = seed;
        }
        let file = PathBuf::from(format!("{} (variant)", self.name));
        let anything = sculpt_topo::WorkLimits {
            max_bytes: u64::MAX,
        };
        crate::builder::lower(dto, &file, anything)
    }
}
