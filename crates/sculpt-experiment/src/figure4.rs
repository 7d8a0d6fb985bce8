//! The Figure-4 experiment with P known: path (a) without advice, (b) after
//! advice 1, (c) after advice 2 with the bounds, the naive twin without
//! them, and the counterfactual without f₂ that tells why (c) is what it is.

use std::sync::Arc;

use sculpt_advice::{Advice, PairContext, PairId, RewardModel, StateId, UserRewardFn};
use sculpt_learn::{FrozenReward, LearnParams, Probabilities, Task, TaskLearner};
use sculpt_scenario::{Scenario, Step};
use serde::Serialize;

use crate::claim::{Claim, ClaimId, Measure};
use crate::{ExperimentError, Route};
use sculpt_learn::{optimal_learner, route_value};

/// The two pieces of advice of Figure 4, as pairs `(state, target)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Figure4Advice {
    /// Advice 1, `(s, a′)`.
    pub first: (StateId, StateId),
    /// Advice 2, `(t, a^s)`.
    pub second: (StateId, StateId),
}

impl Figure4Advice {
    /// The advice of a scenario whose timeline is `Converge, Advise(Pair),
    /// Converge, Advise(Pair), Converge` (the paper scenario's shape).
    pub fn of(s: &Scenario) -> Result<Figure4Advice, ExperimentError> {
        let pairs: Vec<(StateId, StateId)> = s
            .timeline()
            .iter()
            .filter_map(|st| match st {
                Step::Advise(Advice::Pair { state, target }) => Some((*state, *target)),
                _ => None,
            })
            .collect();
        let shape_ok = s.timeline().len() == 5
            && matches!(s.timeline()[0], Step::Converge(_))
            && matches!(s.timeline()[2], Step::Converge(_))
            && matches!(s.timeline()[4], Step::Converge(_))
            && pairs.len() == 2;
        if !shape_ok {
            return Err(ExperimentError::Shape {
                scenario: s.path().display().to_string(),
                expected: "timeline [Converge(a), Advise(Pair(s, a′)), Converge(b), Advise(Pair(t, s)), Converge(c)]",
            });
        }
        Ok(Figure4Advice {
            first: pairs[0],
            second: pairs[1],
        })
    }
}

/// One converged phase of the experiment.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PhaseRecord {
    /// `a`, `b`, `c`, `naive`, `c-without-f2`.
    pub label: String,
    /// The greedy route from the start.
    pub route: Route,
    /// The route's value under the true P and the task reward alone.
    pub true_value: f64,
    /// Sweeps run by this phase.
    pub sweeps: usize,
    /// Whether the phase converged.
    pub converged: bool,
    /// Whether every state with `V > 0` reaches the goal greedily.
    pub loop_free: bool,
    /// Whether every user reward lies within its bounds (see
    /// [`bounds_hold`]).
    pub within_bounds: bool,
    /// The state `t` of advice 2 at the end of the phase: why (c) is what
    /// it is (Figure 4's phases only).
    pub at_t: Option<AtT>,
}

/// The state `t` of advice 2 in one phase.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AtT {
    /// Its name.
    pub via_point: String,
    /// `V(t)`.
    pub value: f64,
    /// `(target, Q, r_v)` of each action at `t`.
    pub actions: Vec<(String, f64, f64)>,
}

/// One sweep of the advised pairs' history (Figures 5 and 6).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HistoryPoint {
    /// Sweep since the start of phase (a).
    pub sweep: usize,
    /// `"1"` or `"2"`: which advice's pair.
    pub pair: String,
    /// Its smoothed user reward.
    pub user_reward: f64,
    /// Its `Q`.
    pub q: f64,
}

/// The Figure-4 experiment at one final reward `R` and one discount γ.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Figure4 {
    /// The final reward `R`.
    pub final_reward: f64,
    /// The discount the learner ran at.
    pub gamma: f64,
    /// The agent discounts for which the composite reward frozen after
    /// phase c is loop-free (`[low, high]` on the 1e-4 lattice; `None` if
    /// it loops at its own γ).
    pub safe_discounts: Option<(f64, f64)>,
    /// Phases a, b, c, naive, c-without-f2.
    pub phases: Vec<PhaseRecord>,
    /// The optimal value from the start (true P, no advice).
    pub optimal_value: f64,
    /// The advised pairs sweep by sweep, phases a → c.
    pub history: Vec<HistoryPoint>,
    /// The sweeps at which advice 1 and 2 were given.
    pub advice_sweeps: [usize; 2],
}

impl Figure4 {
    /// The phase labelled `label`.
    pub fn phase(&self, label: &str) -> &PhaseRecord {
        self.phases
            .iter()
            .find(|p| p.label == label)
            .expect("Figure4 records every phase")
    }
}

/// The paper model with every negative user reward switched off: f₁ only.
struct WithoutF2;

impl UserRewardFn for WithoutF2 {
    fn user_reward(&self, c: &PairContext) -> f64 {
        if c.bias > 0 {
            RewardModel::Paper.user_reward(c).unwrap_or(0.0)
        } else {
            0.0
        }
    }
}

/// Property (i) on every pair ([`sculpt_advice::within_bounds`]).
pub fn bounds_hold(l: &TaskLearner<'_>) -> bool {
    (0..l.graph().pair_count()).all(|k| {
        let k = PairId(k as u32);
        sculpt_advice::within_bounds(l.user_reward(k), l.bounds(k), sculpt_advice::BOUND_NOISE)
    })
}

/// Whether the optimal policy of the learner's composite reward, at its
/// own γ and under `p`, reaches a goal without repeating a state from every
/// state with `V > 0` ([`FrozenReward::loop_free_at`]: the one loop-free
/// check of the Python face, the replay and the experiment).
pub fn loop_free(l: &TaskLearner<'_>, p: &Probabilities) -> bool {
    FrozenReward::of(l, p)
        .and_then(|f| f.loop_free_at(l.params().gamma))
        .is_ok_and(|c| c.loop_free())
}

struct Ctx<'a> {
    s: &'a Scenario,
    task: Task,
    params: LearnParams,
    p: Probabilities,
    t: StateId,
}

impl Ctx<'_> {
    fn record(
        &self,
        label: &str,
        l: &TaskLearner<'_>,
        sweeps: usize,
        converged: bool,
    ) -> PhaseRecord {
        let path = l.greedy_path(self.task.start);
        PhaseRecord {
            label: label.into(),
            route: Route::of(self.s.world(), &path.states, path.end),
            true_value: route_value(
                self.s.graph(),
                &self.task,
                &self.p,
                self.params.gamma,
                &path.states,
                path.end,
            ),
            sweeps,
            converged,
            loop_free: loop_free(l, &self.p),
            within_bounds: bounds_hold(l),
            at_t: Some(AtT {
                via_point: self.s.state_name(self.t).into(),
                value: l.v(self.t),
                actions: self
                    .s
                    .graph()
                    .pairs(self.t)
                    .map(|k| {
                        let k = PairId(k as u32);
                        let target = self.s.state_name(self.s.graph().target(k)).to_string();
                        (target, l.q(k), l.user_reward(k))
                    })
                    .collect(),
            }),
        }
    }

    /// Runs phases a → b → c with `model`, returning the learner and records.
    fn run(
        &self,
        model: RewardModel,
        advice: Figure4Advice,
        labels: [&str; 3],
    ) -> Result<(TaskLearner<'_>, Vec<PhaseRecord>, [usize; 2]), ExperimentError> {
        let mut l = TaskLearner::new(self.s.graph(), self.task.clone(), self.params, model)?;
        let mut records = Vec::new();
        let mut at = [0; 2];
        let r = l.run(&self.p)?;
        records.push(self.record(labels[0], &l, r.sweeps, r.converged));
        for (i, (state, target)) in [advice.first, advice.second].into_iter().enumerate() {
            at[i] = l.sweeps();
            l.advise(&Advice::Pair { state, target }, &self.p)?;
            let r = l.run(&self.p)?;
            records.push(self.record(labels[i + 1], &l, r.sweeps, r.converged));
        }
        Ok((l, records, at))
    }
}

/// Runs the Figure-4 experiment of scenario `s` with final reward `r` at
/// the scenario's γ.
pub fn figure4(s: &Scenario, r: f64) -> Result<Figure4, ExperimentError> {
    figure4_at(s, r, s.params().gamma)
}

/// Runs the Figure-4 experiment of scenario `s` with final reward `r` and
/// the learner at discount `gamma` (the rest of the scenario's parameters
/// kept).
pub fn figure4_at(s: &Scenario, r: f64, gamma: f64) -> Result<Figure4, ExperimentError> {
    let advice = Figure4Advice::of(s)?;
    let params = LearnParams {
        gamma,
        ..s.params()
    };
    params.validate()?;
    let ctx = Ctx {
        s,
        task: Task {
            final_reward: r,
            ..s.task().clone()
        },
        params,
        p: s.known_probabilities()?,
        t: advice.second.0,
    };
    let (paper, mut phases, advice_sweeps) =
        ctx.run(RewardModel::Paper, advice, ["a", "b", "c"])?;
    let naive = ctx.run(RewardModel::Unbounded { k: r }, advice, ["-", "-", "naive"])?;
    let no_f2 = ctx.run(
        RewardModel::Custom(Arc::new(WithoutF2)),
        advice,
        ["-", "-", "c-without-f2"],
    )?;
    phases.push(naive.1[2].clone());
    phases.push(no_f2.1[2].clone());
    let optimal = optimal_learner(s.graph(), &ctx.task, params, &ctx.p)?;
    let safe_discounts = FrozenReward::of(&paper, &ctx.p)?.safe_discounts().interval;
    let k1 = s.graph().applicable(advice.first.0, advice.first.1)?;
    let k2 = s.graph().applicable(advice.second.0, advice.second.1)?;
    let history = paper
        .history()
        .iter()
        .filter_map(|h| {
            let pair = if h.pair == k1 {
                "1"
            } else if h.pair == k2 {
                "2"
            } else {
                return None;
            };
            Some(HistoryPoint {
                sweep: h.sweep,
                pair: pair.into(),
                user_reward: h.user_reward,
                q: h.q,
            })
        })
        .collect();
    Ok(Figure4 {
        final_reward: r,
        gamma,
        safe_discounts,
        phases,
        optimal_value: optimal.v(ctx.task.start),
        history,
        advice_sweeps,
    })
}

impl Figure4 {
    fn scope(&self) -> String {
        format!("paper world, P known, R = {}", self.final_reward)
    }

    fn claim(&self, id: ClaimId, holds: bool, evidence: String, measures: Vec<Measure>) -> Claim {
        Claim {
            id,
            scope: self.scope(),
            verdict: crate::Verdict::of(holds),
            evidence,
            measures,
        }
    }

    /// The claims this experiment decides.
    pub fn claims(&self, s: &Scenario) -> Vec<Claim> {
        let advice = Figure4Advice::of(s).expect("checked when the experiment ran");
        let mut out = self.path_claims(s, advice);
        out.push(self.rerouted(s, advice, &self.scope()));
        let (b, c, naive) = (self.phase("b"), self.phase("c"), self.phase("naive"));
        out.push(self.claim(
            ClaimId::LoopWithoutBounds,
            matches!(naive.route.end, crate::RouteEnd::Loop { .. }),
            format!(
                "unbounded (k = R): {} ({})",
                naive.route.text(),
                naive.route.ending()
            ),
            vec![],
        ));
        let word = |ok: bool| if ok { "all within" } else { "a reward outside" };
        out.push(self.claim(
            ClaimId::UserRewardsWithinBounds,
            b.within_bounds && c.within_bounds,
            format!(
                "phase b: {}; phase c: {}",
                word(b.within_bounds),
                word(c.within_bounds)
            ),
            vec![],
        ));
        out
    }

    /// (a) best by value, (b) through advice 1, (c) loop-free.
    fn path_claims(&self, s: &Scenario, advice: Figure4Advice) -> Vec<Claim> {
        let (a, b, c) = (self.phase("a"), self.phase("b"), self.phase("c"));
        let (x, y) = (s.state_name(advice.first.0), s.state_name(advice.first.1));
        let through_1 = b.route.states.windows(2).any(|w| w[0] == x && w[1] == y);
        let gap = |v: f64| (self.optimal_value - v) / self.optimal_value.abs().max(1e-300);
        vec![
            self.claim(
                ClaimId::BestPathByValue,
                gap(a.true_value).abs() <= 1e-9,
                format!(
                    "(a) {} is worth {:.6} under the true P; the optimum is {:.6} ({:.2e} below); (b) is worth {:.6} ({:.2} % below), (c) {:.6} ({:.2} % below)",
                    a.route.text(), a.true_value, self.optimal_value, gap(a.true_value),
                    b.true_value, 100.0 * gap(b.true_value), c.true_value, 100.0 * gap(c.true_value)
                ),
                vec![
                    Measure::new("value of (a)", a.true_value),
                    Measure::new("optimal value", self.optimal_value),
                    Measure::new("value of (b)", b.true_value),
                    Measure::new("value of (c)", c.true_value),
                ],
            ),
            self.claim(
                ClaimId::AdviceOneGivesB,
                b.route.reaches_goal() && b.route.states != a.route.states && through_1,
                format!(
                    "(b) = {} ({} the advised pair, {} (a))",
                    b.route.text(),
                    if through_1 { "through" } else { "not through" },
                    if b.route.states == a.route.states { "equal to" } else { "differs from" }
                ),
                vec![Measure::new("hops of (b)", (b.route.states.len() - 1) as f64)],
            ),
            self.claim(
                ClaimId::BoundsKeepCLoopFree,
                c.route.reaches_goal() && c.loop_free && c.converged,
                format!(
                    "(c) = {} ({}); loop-free from every state with V > 0: {}",
                    c.route.text(), c.route.ending(), c.loop_free
                ),
                vec![Measure::new("sweeps of phase c", c.sweeps as f64)],
            ),
        ]
    }
}

impl Figure4 {
    /// (c) differs from (a) and (b) because f₂ rerouted the agent at `t`:
    /// (c) avoids `t`, `V(t)` fell from phase b to c although the advised
    /// pair's reward can only raise it, and every other action at `t` has a
    /// negative user reward (the discouragement) at c.
    fn rerouted(&self, s: &Scenario, advice: Figure4Advice, scope: &str) -> Claim {
        let (a, b, c) = (self.phase("a"), self.phase("b"), self.phase("c"));
        let t = s.state_name(advice.second.0).to_string();
        let back = s.state_name(advice.second.1).to_string();
        let (at_b, at_c) = (
            b.at_t.as_ref().expect("Figure 4 phases"),
            c.at_t.as_ref().expect("Figure 4 phases"),
        );
        let others: Vec<&(String, f64, f64)> =
            at_c.actions.iter().filter(|x| x.0 != back).collect();
        let discouraged = !others.is_empty() && others.iter().all(|x| x.2 < 0.0);
        let avoids_t = !c.route.states.contains(&t);
        let fell = at_c.value < at_b.value;
        let differs = c.route.states != a.route.states && c.route.states != b.route.states;
        let worst = others.iter().map(|x| x.2).fold(0.0f64, f64::min);
        let no_f2 = self.phase("c-without-f2");
        Claim {
            id: ClaimId::DiscouragementReroutesC,
            scope: scope.to_string(),
            verdict: crate::Verdict::of(differs && avoids_t && fell && discouraged),
            evidence: format!(
                "(c) {} (a) and (b) and {} {t}; V({t}) fell from {:.4} (b) to {:.4} (c) while its other {} actions carry user rewards down to {:.4} (f₂); with every discouragement switched off the same advice gives {}",
                if differs {
                    "differs from"
                } else {
                    "does not differ from both"
                },
                if avoids_t { "avoids" } else { "passes through" },
                at_b.value,
                at_c.value,
                others.len(),
                worst,
                no_f2.route.text()
            ),
            measures: vec![
                Measure::new("V(t), phase b", at_b.value),
                Measure::new("V(t), phase c", at_c.value),
                Measure::new("most negative r_v at t, phase c", worst),
            ],
        }
    }
}

/// How the two pieces of advice of Figure 4 were chosen, disclosed: the
/// candidates at one final reward and how many of them reproduce the
/// figure.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AdviceChoice {
    /// `R`.
    pub final_reward: f64,
    /// Candidates for advice 1: every pair `(s, a′)` with `s` on (a) (not
    /// the goal) and `a′` not (a)'s next via-point.
    pub first_candidates: usize,
    /// Those that give a route (b) through the pair, other than (a).
    pub first_through: usize,
    /// Loop-closing candidates for advice 2 after the scenario's advice 1:
    /// every pair `(t, a^u)` with `t` on (b) (not the goal) and `u` a
    /// via-point before `t` on (b).
    pub second_candidates: usize,
    /// Those that give three distinct paths by f₂: (c) reaches the target
    /// loop-free, differs from (a) and (b), and with f₂ switched off the
    /// same advice gives another route than (c).
    pub three_paths: usize,
    /// The reproducing advice-2 candidates, `(t, u)` by name.
    pub reproducing: Vec<(String, String)>,
    /// Whether the scenario's advice 2 is one of them.
    pub chosen_reproduces: bool,
    /// Over every advice-1 candidate with (b) through it: the
    /// `(advice 1, advice 2)` combinations tried, and how many reproduce.
    pub all_combinations: usize,
    /// See `all_combinations`.
    pub all_three_paths: usize,
}

/// Whether advice `(first, second)` gives three distinct paths by f₂.
fn reproduces(ctx: &Ctx<'_>, a: &[String], advice: Figure4Advice) -> Result<bool, ExperimentError> {
    let ctx = Ctx {
        s: ctx.s,
        task: ctx.task.clone(),
        params: ctx.params,
        p: ctx.p.clone(),
        t: advice.second.0,
    };
    let (_, paper, _) = ctx.run(RewardModel::Paper, advice, ["a", "b", "c"])?;
    let (b, c) = (&paper[1], &paper[2]);
    if !(c.route.reaches_goal() && c.loop_free)
        || c.route.states == a
        || c.route.states == b.route.states
    {
        return Ok(false);
    }
    let (_, no_f2, _) = ctx.run(
        RewardModel::Custom(Arc::new(WithoutF2)),
        advice,
        ["-", "-", "c"],
    )?;
    Ok(no_f2[2].route.states != c.route.states)
}

/// The loop-closing advice-2 candidates on route (b).
fn loop_closing(
    s: &Scenario,
    b: &[StateId],
    goal: &dyn Fn(StateId) -> bool,
) -> Vec<(StateId, StateId)> {
    let mut out = Vec::new();
    for (i, &t) in b.iter().enumerate() {
        if goal(t) {
            continue;
        }
        for &u in &b[..i] {
            if s.graph().pair(t, u).is_some() {
                out.push((t, u));
            }
        }
    }
    out
}

/// The advice-1 candidates: every pair `(s, a′)` with `s` on route `a`
/// (not a goal) and `a′` not `a`'s next via-point.
fn first_candidates(
    s: &Scenario,
    a: &[StateId],
    goal: &dyn Fn(StateId) -> bool,
) -> Vec<(StateId, StateId)> {
    a.iter()
        .enumerate()
        .filter(|&(_, &x)| !goal(x))
        .flat_map(|(i, &x)| {
            let next = a.get(i + 1).copied();
            s.graph()
                .pairs(x)
                .map(|k| s.graph().target(PairId(k as u32)))
                .filter(move |&t| Some(t) != next)
                .map(move |t| (x, t))
        })
        .collect()
}

/// Enumerates the candidates for Figure 4's advice at final reward `r`.
pub fn advice_choice(s: &Scenario, r: f64) -> Result<AdviceChoice, ExperimentError> {
    use rayon::prelude::*;
    let chosen = Figure4Advice::of(s)?;
    let task = Task {
        final_reward: r,
        ..s.task().clone()
    };
    let ctx = Ctx {
        s,
        task: task.clone(),
        params: s.params(),
        p: s.known_probabilities()?,
        t: chosen.second.0,
    };
    let mut l = TaskLearner::new(s.graph(), task.clone(), s.params(), RewardModel::Paper)?;
    l.run(&ctx.p)?;
    let a = l.greedy_path(task.start).states;
    let a_names: Vec<String> = a.iter().map(|&x| s.state_name(x).to_string()).collect();
    let goal = |x: StateId| task.goals.contains(&x);
    let firsts = first_candidates(s, &a, &goal);
    // Route (b) of each advice-1 candidate, if it goes through the pair.
    let bs: Vec<Option<Vec<StateId>>> = firsts
        .par_iter()
        .map(|&(x, t)| -> Result<_, ExperimentError> {
            let mut l = l.clone();
            l.advise(
                &Advice::Pair {
                    state: x,
                    target: t,
                },
                &ctx.p,
            )?;
            l.run(&ctx.p)?;
            let b = l.greedy_path(task.start);
            let through = b.states.windows(2).any(|w| (w[0], w[1]) == (x, t));
            Ok((through && b.reaches_goal() && b.states != a).then_some(b.states))
        })
        .collect::<Result<_, _>>()?;
    let combos: Vec<Figure4Advice> = firsts
        .iter()
        .zip(&bs)
        .filter_map(|(&first, b)| b.as_ref().map(|b| (first, b)))
        .flat_map(|(first, b)| {
            loop_closing(s, b, &goal)
                .into_iter()
                .map(move |second| Figure4Advice { first, second })
        })
        .collect();
    let results: Vec<bool> = combos
        .par_iter()
        .map(|&adv| reproduces(&ctx, &a_names, adv))
        .collect::<Result<_, _>>()?;
    let mine: Vec<(Figure4Advice, bool)> = combos
        .iter()
        .zip(&results)
        .filter(|(c, _)| c.first == chosen.first)
        .map(|(&c, &ok)| (c, ok))
        .collect();
    let name = |x: StateId| s.state_name(x).to_string();
    Ok(AdviceChoice {
        final_reward: r,
        first_candidates: firsts.len(),
        first_through: bs.iter().filter(|b| b.is_some()).count(),
        second_candidates: mine.len(),
        three_paths: mine.iter().filter(|m| m.1).count(),
        reproducing: mine
            .iter()
            .filter(|m| m.1)
            .map(|(c, _)| (name(c.second.0), name(c.second.1)))
            .collect(),
        chosen_reproduces: mine.iter().any(|(c, ok)| *ok && c.second == chosen.second),
        all_combinations: combos.len(),
        all_three_paths: results.iter().filter(|&&x| x).count(),
    })
}
