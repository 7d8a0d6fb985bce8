//! "Incorrect advice is ultimately ignored, as its effects diminish over
//! time", measured with P learnt: the advisor recommends a controller that
//! in truth almost always fails. As the robot tries it, its estimate `P̂`
//! and so its `Q` fall, and `f₁ ∝ (1 − γ) Q` shrinks with them: the user
//! reward and the pull of the advice fade, while the task stays achieved.

use rayon::prelude::*;
use sculpt_advice::{Advice, StateId};
use sculpt_learn::{Counts, Probabilities};
use sculpt_topo::{ExecutionModel, Simulator};
use serde::Serialize;

use crate::speedup::{ALPHA, Budget, Setting};
use crate::stats::{
    SignedRank, bootstrap_interval, format_p, quantile, sign_test, wilcoxon_signed_rank,
};
use crate::{Claim, ClaimId, ExperimentError, Measure, Verdict};

/// The true success probability given to the advised controller.
pub const UNRELIABLE: f64 = 0.05;

/// How often the advisor recommends it, before learning.
pub const RECOMMENDATIONS: usize = 3;

/// One episode's state across seeds.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FadingPoint {
    /// Episodes so far.
    pub episode: usize,
    /// Median executions so far (advised runs).
    pub executions: f64,
    /// Median user reward of the advised pair.
    pub user_reward: f64,
    /// Median estimate `P̂` of the advised pair.
    pub p_hat: f64,
    /// Fraction of advised runs whose greedy route uses the advised pair.
    pub uses_pair: f64,
    /// The same for the unadvised runs with the same seeds.
    pub uses_pair_unadvised: f64,
    /// Fraction of advised runs whose greedy route reaches the target
    /// loop-free.
    pub reaches_target: f64,
}

/// The study.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Fading {
    /// The world.
    pub world: String,
    /// The advised pair `(state, target)` by name.
    pub pair: (String, String),
    /// Its true success probability (made unreliable).
    pub true_p: f64,
    /// Seeds.
    pub seeds: usize,
    /// Per episode.
    pub points: Vec<FadingPoint>,
    /// The episode (1-based) at which the pull of the advice (the advised
    /// minus the unadvised fraction following the pair) was largest.
    pub peak_episode: usize,
    /// Seeds following the pair at the peak but not at the end, and the
    /// other way round (advised runs): the paired change of the pull.
    pub pull_change: (usize, usize),
    /// Exact sign (McNemar) test of that change.
    pub pull_p: f64,
    /// Seeds following the pair at the end: advised only, unadvised only.
    pub end_pull: (usize, usize),
    /// Exact sign (McNemar) test of the pull at the end.
    pub end_pull_p: f64,
    /// The episode at which the median user reward peaked.
    pub reward_peak_episode: usize,
    /// Per seed `r_v` at the end minus at that peak: signed-rank test.
    pub reward_change: SignedRank,
    /// Median of that change and its 95 % bootstrap interval.
    pub reward_change_median: f64,
    /// See `reward_change_median`.
    pub reward_change_ci: (f64, f64),
}

fn median(xs: Vec<f64>) -> f64 {
    quantile(&xs, 0.5).unwrap_or(f64::NAN)
}

/// One seed after one episode.
#[derive(Clone, Copy, Debug)]
struct Sample {
    executions: f64,
    user_reward: f64,
    p_hat: f64,
    uses: bool,
    reaches: bool,
}

/// Per episode.
type Trace = Vec<Sample>;

fn run_seed(
    setting: &Setting<'_>,
    p_true: &Probabilities,
    pair: (StateId, StateId),
    budget: &Budget,
    seed: u64,
    advised: bool,
) -> Result<Trace, ExperimentError> {
    let mut l = sculpt_learn::TaskLearner::new(
        setting.graph,
        setting.task.clone(),
        setting.params,
        sculpt_advice::RewardModel::Paper,
    )?;
    let counts = Counts::new(setting.graph, 1.0, 1.0)?;
    let k = setting.graph.applicable(pair.0, pair.1)?;
    let prior = counts.probabilities(setting.graph);
    for _ in 0..if advised { RECOMMENDATIONS } else { 0 } {
        l.advise(
            &Advice::Pair {
                state: pair.0,
                target: pair.1,
            },
            &prior,
        )?;
    }
    let model = ExecutionModel::PerPair(p_true.as_slice().to_vec());
    let mut sim = Simulator::new(setting.world, model, seed ^ 0xFADE)?;
    let mut exploration = budget.exploration(setting.world, counts, seed ^ 0xFADE)?;
    let mut trace = Vec::with_capacity(budget.episodes);
    budget.episodes(
        &mut exploration,
        &mut l,
        &mut sim,
        0..budget.episodes,
        &mut |_| {},
        |l, x| {
            let path = l.greedy_path(setting.task.start);
            trace.push(Sample {
                executions: x.counts().executions() as f64,
                user_reward: l.user_reward(k),
                p_hat: x.counts().estimate(k),
                uses: path.states.windows(2).any(|w| (w[0], w[1]) == pair),
                reaches: path.reaches_goal(),
            });
        },
    )?;
    Ok(trace)
}

/// The medians and shares across seeds, episode by episode.
fn points(traces: &[(Trace, Trace)], episodes: usize) -> Vec<FadingPoint> {
    let n = traces.len() as f64;
    let share =
        |f: &dyn Fn(&(Trace, Trace)) -> bool| traces.iter().filter(|t| f(t)).count() as f64 / n;
    (0..episodes)
        .map(|e| {
            let col = |f: &dyn Fn(&Sample) -> f64| {
                traces.iter().map(|t| f(&t.0[e])).collect::<Vec<f64>>()
            };
            FadingPoint {
                episode: e + 1,
                executions: median(col(&|x| x.executions)),
                user_reward: median(col(&|x| x.user_reward)),
                p_hat: median(col(&|x| x.p_hat)),
                uses_pair: share(&|t| t.0[e].uses),
                uses_pair_unadvised: share(&|t| t.1[e].uses),
                reaches_target: share(&|t| t.0[e].reaches),
            }
        })
        .collect()
}

/// Runs the study: `pair` is recommended [`RECOMMENDATIONS`] times before
/// learning, its true success probability set to [`UNRELIABLE`]; the same
/// seeds run without the advice for the comparison.
pub fn fading(
    setting: &Setting<'_>,
    pair: (StateId, StateId),
    budget: &Budget,
) -> Result<Fading, ExperimentError> {
    let k = setting.graph.applicable(pair.0, pair.1)?;
    let mut p_true = setting.p.clone();
    p_true.set(k.get(), UNRELIABLE)?;
    let traces: Vec<(Trace, Trace)> = (0..budget.seeds as u64)
        .into_par_iter()
        .map(|seed| {
            Ok((
                run_seed(setting, &p_true, pair, budget, seed, true)?,
                run_seed(setting, &p_true, pair, budget, seed, false)?,
            ))
        })
        .collect::<Result<_, ExperimentError>>()?;
    let points = points(&traces, budget.episodes);
    let last = budget.episodes - 1;
    let peak = (0..budget.episodes)
        .max_by(|&a, &b| {
            let pull = |e: usize| points[e].uses_pair - points[e].uses_pair_unadvised;
            pull(a).total_cmp(&pull(b)).then(b.cmp(&a))
        })
        .expect("at least one episode");
    let count = |f: &dyn Fn(&(Trace, Trace)) -> bool| traces.iter().filter(|t| f(t)).count();
    let pull_change = (
        count(&|t| t.0[peak].uses && !t.0[last].uses),
        count(&|t| !t.0[peak].uses && t.0[last].uses),
    );
    let end_pull = (
        count(&|t| t.0[last].uses && !t.1[last].uses),
        count(&|t| !t.0[last].uses && t.1[last].uses),
    );
    let reward_peak = (0..budget.episodes)
        .max_by(|&a, &b| {
            points[a]
                .user_reward
                .total_cmp(&points[b].user_reward)
                .then(b.cmp(&a))
        })
        .expect("at least one episode");
    let change: Vec<f64> = traces
        .iter()
        .map(|t| t.0[last].user_reward - t.0[reward_peak].user_reward)
        .collect();
    let stat = |idx: &[usize]| {
        let v: Vec<f64> = idx.iter().map(|&i| change[i]).collect();
        quantile(&v, 0.5).unwrap_or(0.0)
    };
    let name = |s: StateId| setting.world.via_points()[s.get()].name.clone();
    Ok(Fading {
        world: setting.name.clone(),
        pair: (name(pair.0), name(pair.1)),
        true_p: UNRELIABLE,
        seeds: budget.seeds,
        peak_episode: peak + 1,
        pull_change,
        pull_p: sign_test(pull_change.0, pull_change.1),
        end_pull,
        end_pull_p: sign_test(end_pull.0, end_pull.1),
        reward_peak_episode: reward_peak + 1,
        reward_change: wilcoxon_signed_rank(&change),
        reward_change_median: quantile(&change, 0.5).unwrap_or(0.0),
        reward_change_ci: bootstrap_interval(
            change.len(),
            &stat,
            0.95,
            crate::speedup::RESAMPLES,
            0xFADE,
        )
        .unwrap_or((0.0, 0.0)),
        points,
    })
}

impl Fading {
    /// Three claims. The task is kept: every seed's final route reaches
    /// the target. The advice's pull on the route fades: fewer advised runs
    /// follow the pair at the end than at the peak of the pull, by the
    /// paired sign test. Its user reward fades: the per-seed `r_v` at the
    /// end is below its value at the median's peak, by the signed-rank
    /// test (the evidence says by how much).
    pub fn claims(&self) -> Vec<Claim> {
        let last = self.points.last().expect("at least one episode");
        let peak = &self.points[self.peak_episode - 1];
        let reward_peak = &self.points[self.reward_peak_episode - 1];
        let scope = format!(
            "{}, P learnt, advice ({}, a^{}) ×{RECOMMENDATIONS} with true P = {}",
            self.world, self.pair.0, self.pair.1, self.true_p
        );
        let pull = |p: &FadingPoint| p.uses_pair - p.uses_pair_unadvised;
        let pull_fades =
            pull(peak) > 0.0 && self.pull_change.0 > self.pull_change.1 && self.pull_p < ALPHA;
        // When the route stopped following the pair, where r_v stood.
        let gone = self
            .points
            .iter()
            .skip(self.peak_episode - 1)
            .find(|p| pull(p) <= 0.5 * pull(peak))
            .unwrap_or(last);
        vec![
            Claim {
                id: ClaimId::IncorrectAdviceKeepsTask,
                scope: scope.clone(),
                verdict: Verdict::of(last.reaches_target == 1.0),
                evidence: format!(
                    "{:.0} % of {} seeds reach the target loop-free after {} episodes",
                    100.0 * last.reaches_target,
                    self.seeds,
                    last.episode
                ),
                measures: vec![Measure::new(
                    "fraction reaching the target",
                    last.reaches_target,
                )],
            },
            Claim {
                id: ClaimId::IncorrectAdviceFades,
                scope: scope.clone(),
                verdict: Verdict::of(pull_fades),
                evidence: format!(
                    "runs whose route follows the pair, advised against unadvised with the same seeds: {:.0} % against {:.0} % at episode {} (the largest pull), {:.0} % against {:.0} % after {} episodes; {} seeds stopped following it and {} started (sign test {}); at the end {} advised-only against {} unadvised-only (sign test {}). Meanwhile median P̂ of the pair {:.3} → {:.3}, and at episode {} (pull halved) median r_v was {:.4}, {:.0} % of its peak",
                    100.0 * peak.uses_pair,
                    100.0 * peak.uses_pair_unadvised,
                    self.peak_episode,
                    100.0 * last.uses_pair,
                    100.0 * last.uses_pair_unadvised,
                    last.episode,
                    self.pull_change.0,
                    self.pull_change.1,
                    format_p(self.pull_p),
                    self.end_pull.0,
                    self.end_pull.1,
                    format_p(self.end_pull_p),
                    self.points[0].p_hat,
                    last.p_hat,
                    gone.episode,
                    gone.user_reward,
                    100.0 * gone.user_reward / reward_peak.user_reward,
                ),
                measures: vec![
                    Measure::new("pull at the peak", pull(peak)),
                    Measure::new("pull at the end", pull(last)),
                    Measure::new("sign test p", self.pull_p),
                    Measure::new("final median P̂", last.p_hat),
                ],
            },
            self.reward_claim(scope, pull_fades),
        ]
    }

    /// The user-reward claim: `r_v` at the end against its peak, per seed.
    fn reward_claim(&self, scope: String, pull_fades: bool) -> Claim {
        let last = self.points.last().expect("at least one episode");
        let reward_peak = &self.points[self.reward_peak_episode - 1];
        let r = &self.reward_change;
        let reward_fades = r.z < 0.0 && r.p < ALPHA;
        Claim {
            id: ClaimId::IncorrectRewardFades,
            scope,
            verdict: Verdict::of(reward_fades),
            evidence: format!(
                "median r_v of the advised pair: {:.4} at its peak (episode {}), {:.4} after {} episodes ({:.0} % of the peak); per seed, end minus peak: median {:+.4} (95 % CI {:+.4} to {:+.4}), Wilcoxon {}. {}",
                reward_peak.user_reward,
                self.reward_peak_episode,
                last.user_reward,
                last.episode,
                100.0 * last.user_reward / reward_peak.user_reward,
                self.reward_change_median,
                self.reward_change_ci.0,
                self.reward_change_ci.1,
                format_p(r.p),
                if pull_fades && last.user_reward > 0.5 * reward_peak.user_reward {
                    "The route lets go of the advice long before r_v fades: what pulls it away is the falling P̂ (and Q) of the advised controller, not the user reward"
                } else {
                    ""
                }
            ),
            measures: vec![
                Measure::new("peak median r_v", reward_peak.user_reward),
                Measure::new("final median r_v", last.user_reward),
                Measure::new("median per-seed change", self.reward_change_median),
                Measure::new("Wilcoxon p", r.p),
            ],
        }
    }
}
