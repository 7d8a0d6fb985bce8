//! Tasks and their task rewards, and the learner's parameters.

use sculpt_advice::{Graph, StateId};

use crate::LearnError;

/// A navigation task `T` and its fixed task reward `r_τ,T`.
///
/// `r_τ(s, a^t) = R · [t is a goal] + avoid(t) + intermediate(s, t)`.
/// Goals are absorbing: they have no outgoing actions in the learner and
/// their value is 0, so `Q(s, a^goal) = R` for a sure transition.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// Where the robot starts (greedy paths and state advice start here).
    pub start: StateId,
    /// The goal states (possibly none: a patrol task lives on intermediate
    /// rewards).
    pub goals: Vec<StateId>,
    /// `R`, the reward on a transition into a goal (default 1: the paper's
    /// quadruple is not scale-free, and `ω_*`'s 0.1 per discouragement is
    /// meant against values of order 1).
    pub final_reward: f64,
    /// Rewards (usually negative) on transitions into states to avoid.
    pub avoid: Vec<(StateId, f64)>,
    /// Rewards on chosen pairs `(s, a^t)` (doors, corridors; a patrol loop).
    pub intermediate: Vec<(StateId, StateId, f64)>,
}

impl Task {
    /// Reach `goal` from `start` with `R = 1` and no other rewards.
    pub fn reach(start: StateId, goal: StateId) -> Task {
        Task {
            start,
            goals: vec![goal],
            final_reward: 1.0,
            avoid: Vec::new(),
            intermediate: Vec::new(),
        }
    }

    /// Checks the task against `graph`: states exist, intermediate pairs are
    /// applicable, rewards are finite.
    pub fn validate(&self, graph: &Graph) -> Result<(), LearnError> {
        graph.check(self.start)?;
        for (i, &g) in self.goals.iter().enumerate() {
            graph.check(g)?;
            if self.goals[..i].contains(&g) {
                return Err(LearnError::InvalidParameter {
                    name: "goals",
                    value: g.0 as f64,
                    expected: "each goal state listed once",
                });
            }
        }
        finite("final_reward", self.final_reward)?;
        for &(s, r) in &self.avoid {
            graph.check(s)?;
            finite("avoid reward", r)?;
        }
        for &(s, t, r) in &self.intermediate {
            graph.applicable(s, t)?;
            finite("intermediate reward", r)?;
        }
        Ok(())
    }
}

fn finite(name: &'static str, v: f64) -> Result<(), LearnError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(LearnError::InvalidParameter {
            name,
            value: v,
            expected: "a finite number",
        })
    }
}

/// How a sweep updates `Q`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Update {
    /// Table 1 as the paper runs it: every pair from the previous sweep's
    /// values (Jacobi). Parallel over states and deterministic.
    Synchronous,
    /// In place (Gauss–Seidel): each state's new value is used by the states
    /// updated after it in the same sweep. Sequential.
    InPlace,
}

/// Parameters of LEARN-WITH-USER-REWARDS.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LearnParams {
    /// Discount factor γ in (0, 1). The paper does not give it: 0.9.
    pub gamma: f64,
    /// Smoothing of the user reward (Table 1, step 1b), in (0, 1]. The paper
    /// does not give it: 0.1.
    pub alpha_v: f64,
    /// Stop when the largest change of `Q` and of `r_v` in a sweep is below
    /// this (> 0).
    pub tolerance: f64,
    /// Stop after this many sweeps at most (≥ 1).
    pub max_sweeps: usize,
    /// Synchronous (the paper) or in place.
    pub update: Update,
}

impl LearnParams {
    /// The reading of docs/readings.md: γ = 0.9, α_v = 0.1, tolerance 1e-10, at most
    /// 100 000 sweeps, synchronous.
    pub const PAPER: LearnParams = LearnParams {
        gamma: 0.9,
        alpha_v: 0.1,
        tolerance: 1e-10,
        max_sweeps: 100_000,
        update: Update::Synchronous,
    };

    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), LearnError> {
        let bad = |name, value, expected| {
            Err(LearnError::InvalidParameter {
                name,
                value,
                expected,
            })
        };
        if !(self.gamma > 0.0 && self.gamma < 1.0) {
            return bad("gamma", self.gamma, "a number strictly between 0 and 1");
        }
        if !(self.alpha_v > 0.0 && self.alpha_v <= 1.0) {
            return bad("alpha_v", self.alpha_v, "a number in (0, 1]");
        }
        if !(self.tolerance > 0.0 && self.tolerance.is_finite()) {
            return bad("tolerance", self.tolerance, "a finite number > 0");
        }
        if self.max_sweeps == 0 {
            return bad("max_sweeps", 0.0, "an integer >= 1");
        }
        Ok(())
    }
}

/// Success probabilities `P(t | s, a^t)`, one per pair of a graph, each
/// checked to lie in [0, 1] once, at construction.
#[derive(Clone, Debug, PartialEq)]
pub struct Probabilities {
    p: Vec<f64>,
}

impl Probabilities {
    /// Checks `p` against `graph`: one value per pair, each in [0, 1].
    pub fn new(graph: &Graph, p: Vec<f64>) -> Result<Probabilities, LearnError> {
        if p.len() != graph.pair_count() {
            return Err(LearnError::ProbabilityCount {
                pairs: graph.pair_count(),
                got: p.len(),
            });
        }
        match p.iter().position(|v| !(0.0..=1.0).contains(v)) {
            Some(pair) => Err(LearnError::Probability {
                pair,
                value: p[pair],
            }),
            None => Ok(Probabilities { p }),
        }
    }

    /// `P = 1` for every pair of `graph`.
    pub fn certain(graph: &Graph) -> Probabilities {
        Probabilities {
            p: vec![1.0; graph.pair_count()],
        }
    }

    /// The values, in pair order.
    pub fn as_slice(&self) -> &[f64] {
        &self.p
    }

    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.p.len()
    }

    /// Whether there are no pairs.
    pub fn is_empty(&self) -> bool {
        self.p.is_empty()
    }

    /// Sets one pair's probability (e.g. a new estimate).
    pub fn set(&mut self, pair: usize, value: f64) -> Result<(), LearnError> {
        if pair >= self.p.len() {
            return Err(LearnError::ProbabilityCount {
                pairs: self.p.len(),
                got: pair + 1,
            });
        }
        if !(0.0..=1.0).contains(&value) {
            return Err(LearnError::Probability { pair, value });
        }
        self.p[pair] = value;
        Ok(())
    }
}
