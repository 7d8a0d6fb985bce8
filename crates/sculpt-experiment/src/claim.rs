//! The paper's claims as typed values: which claim, on what (a world, an
//! update mode, a reward scale), whether it holds, and the numbers that
//! decided it. Front ends render them; nothing searches their text.

use serde::Serialize;

/// A claim of the paper, each checked by its own measurement.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ClaimId {
    /// "Without any external advice, the agent takes the shortest path (a)":
    /// (a) has the optimal value (expected discounted reward under the true
    /// P), not merely the fewest hops.
    BestPathByValue,
    /// Advice 1, the pair (s, a′) off path (a), gives a path (b) through it.
    AdviceOneGivesB,
    /// Advice 2, (t, a^s), would close a loop with (b); with the bounds the
    /// agent takes a loop-free path (c) that still reaches the target.
    BoundsKeepCLoopFree,
    /// (c) differs from (a) and (b) because the discouragement of t's other
    /// actions (f₂) reroutes the agent: without f₂ the same advice leaves
    /// (b).
    DiscouragementReroutesC,
    /// Without the bounds the same advice forms the loop of Figure 3.
    LoopWithoutBounds,
    /// "The user reward functions f₁ and f₂ enforce the upper and lower
    /// bounds."
    UserRewardsWithinBounds,
    /// "The learning process is generally accelerated by the provision of
    /// advice", with P known: cumulative regret over the sweeps and sweeps
    /// to the reference route.
    SpeedupSweeps,
    /// The same with P learnt: cumulative regret over the executions
    /// (paired seeds) and time to the reference route.
    SpeedupExecutions,
    /// "… the exception being advice that is intended to modify or tune the
    /// policy": advice 1 against none, the tuned route (b) as its reference
    /// (reaching (a) instead is regret, not success).
    TuningCostsTime,
    /// "The bounds prevent advice from changing the task itself": incorrect
    /// advice leaves the target reached, loop-free.
    IncorrectAdviceKeepsTask,
    /// "Incorrect advice is ultimately ignored, as its effects diminish over
    /// time", on the route: advice towards an unreliable controller, P
    /// learnt, against unadvised runs with the same seeds.
    IncorrectAdviceFades,
    /// The same, on the user reward of the advised pair.
    IncorrectRewardFades,
    /// "An incremental user reward update scheme is essential for
    /// oscillation-free convergence": α_v = 1 against smaller.
    SmoothingPreventsOscillation,
}

impl ClaimId {
    /// Every claim, in report order.
    pub const ALL: [ClaimId; 13] = [
        ClaimId::BestPathByValue,
        ClaimId::AdviceOneGivesB,
        ClaimId::BoundsKeepCLoopFree,
        ClaimId::DiscouragementReroutesC,
        ClaimId::LoopWithoutBounds,
        ClaimId::UserRewardsWithinBounds,
        ClaimId::SpeedupSweeps,
        ClaimId::SpeedupExecutions,
        ClaimId::TuningCostsTime,
        ClaimId::IncorrectAdviceKeepsTask,
        ClaimId::IncorrectAdviceFades,
        ClaimId::IncorrectRewardFades,
        ClaimId::SmoothingPreventsOscillation,
    ];

    /// The claim in words.
    pub fn statement(self) -> &'static str {
        match self {
            ClaimId::BestPathByValue => {
                "Without advice the agent takes the best path (a), by value under the true P"
            }
            ClaimId::AdviceOneGivesB => {
                "Advice 1 (s, a′) makes the agent take a path (b) through it"
            }
            ClaimId::BoundsKeepCLoopFree => {
                "Advice 2 (t, a^s) would close a loop; with the bounds path (c) is loop-free and reaches the target"
            }
            ClaimId::DiscouragementReroutesC => {
                "(c) differs from (a) and (b) because the discouragement f₂ reroutes the agent"
            }
            ClaimId::LoopWithoutBounds => {
                "Without the bounds the same advice forms the loop of Figure 3"
            }
            ClaimId::UserRewardsWithinBounds => {
                "f₁ and f₂ keep every user reward within its bounds"
            }
            ClaimId::SpeedupSweeps => "Advice speeds up learning: sweeps, P known",
            ClaimId::SpeedupExecutions => {
                "Advice speeds up learning: controller executions, P learnt"
            }
            ClaimId::TuningCostsTime => "Advice meant to tune the route costs learning time",
            ClaimId::IncorrectAdviceKeepsTask => {
                "Incorrect advice cannot change the task: the target is still reached, loop-free"
            }
            ClaimId::IncorrectAdviceFades => {
                "The pull of incorrect advice on the route diminishes over time (P learnt)"
            }
            ClaimId::IncorrectRewardFades => {
                "The user reward of incorrect advice diminishes over time (P learnt)"
            }
            ClaimId::SmoothingPreventsOscillation => {
                "Incremental smoothing of the user reward is essential for oscillation-free convergence"
            }
        }
    }
}

/// One number behind a verdict.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Measure {
    /// What it is, e.g. `"median executions, no advice"`.
    pub name: String,
    /// Its value (`null` in JSON when not reached: a censored quantile).
    pub value: Option<f64>,
}

impl Measure {
    /// A measured number.
    pub fn new(name: impl Into<String>, value: f64) -> Measure {
        Measure {
            name: name.into(),
            value: Some(value),
        }
    }

    /// A number that may be unknown (`None`: e.g. a median not reached).
    pub fn maybe(name: impl Into<String>, value: Option<f64>) -> Measure {
        Measure {
            name: name.into(),
            value,
        }
    }
}

/// What a measurement says of a claim.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The measurement supports the claim (significantly, where tested).
    Yes,
    /// It contradicts it: the opposite effect, significantly, or an effect
    /// equivalent to none within the stated margin (or, deterministic,
    /// none at all).
    No,
    /// Neither: no significant effect, and not shown equivalent to none.
    Inconclusive,
    /// The design cannot tell: the baseline is already at the floor of the
    /// measure, so nothing could beat it.
    NotTestable,
}

impl Verdict {
    /// `Yes` if `holds`, else `No`: for claims decided by a deterministic
    /// check.
    pub fn of(holds: bool) -> Verdict {
        if holds { Verdict::Yes } else { Verdict::No }
    }

    /// In words: `yes`, `no`, `inconclusive`, `not testable (floor)`.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Yes => "yes",
            Verdict::No => "no",
            Verdict::Inconclusive => "inconclusive",
            Verdict::NotTestable => "not testable (floor)",
        }
    }
}

/// A claim, checked.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Claim {
    /// Which claim.
    pub id: ClaimId,
    /// What it was checked on: a world, an update mode, …
    pub scope: String,
    /// What the measurement says.
    pub verdict: Verdict,
    /// The measurement in one sentence, with its numbers.
    pub evidence: String,
    /// The numbers themselves.
    pub measures: Vec<Measure>,
}

impl Claim {
    /// Whether the verdict is [`Verdict::Yes`].
    pub fn holds(&self) -> bool {
        self.verdict == Verdict::Yes
    }
}
