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

use crate::speedup::{Budget, Setting};
use crate::{Claim, ClaimId, ExperimentError, Measure};

/// The true success probability given to the advised controller.
pub const UNRELIABLE: f64 = 0.05;

/// How often the advisor recommends it, before learning.
pub const RECOMMENDATIONS: usize = 3;

/// One episode's state across seeds.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FadingPoint {
    /// Episodes so far.
    pub episode: usize,
    /// Median executions so far.
    pub executions: f64,
    /// Median user reward of the advised pair.
    pub user_reward: f64,
    /// Median estimate `P̂` of the advised pair.
    pub p_hat: f64,
    /// Fraction of seeds whose greedy route uses the advised pair.
    pub uses_pair: f64,
    /// Fraction of seeds whose greedy route reaches the target loop-free.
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
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    if n % 2 == 1 {
        xs[n / 2]
    } else {
        0.5 * (xs[n / 2 - 1] + xs[n / 2])
    }
}

/// One seed after one episode: (executions, r_v, P̂, uses pair, reaches
/// target).
type Sample = (f64, f64, f64, bool, bool);

/// Per seed, per episode.
type Trace = Vec<Sample>;

fn run_seed(
    setting: &Setting<'_>,
    p_true: &Probabilities,
    pair: (StateId, StateId),
    budget: &Budget,
    seed: u64,
) -> Result<Trace, ExperimentError> {
    let mut l = sculpt_learn::TaskLearner::new(
        setting.graph,
        setting.task.clone(),
        setting.params,
        sculpt_advice::RewardModel::Paper,
    )?;
    let mut counts = Counts::new(setting.graph, 1.0, 1.0)?;
    let k = setting.graph.applicable(pair.0, pair.1)?;
    let prior = counts.probabilities(setting.graph);
    for _ in 0..RECOMMENDATIONS {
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
    let mut trace = Vec::with_capacity(budget.episodes);
    for episode in 0..budget.episodes {
        let episode_seed = seed.wrapping_mul(7_919).wrapping_add(episode as u64);
        budget.episode(&mut l, &mut sim, &mut counts, episode_seed)?;
        let path = l.greedy_path(setting.task.start);
        let uses = path.states.windows(2).any(|w| (w[0], w[1]) == pair);
        trace.push((
            counts.executions() as f64,
            l.user_reward(k),
            counts.estimate(k),
            uses,
            path.reaches_goal(),
        ));
    }
    Ok(trace)
}

/// Runs the study: `pair` is recommended [`RECOMMENDATIONS`] times before
/// learning, its true success probability set to [`UNRELIABLE`].
pub fn fading(
    setting: &Setting<'_>,
    pair: (StateId, StateId),
    budget: &Budget,
) -> Result<Fading, ExperimentError> {
    let k = setting.graph.applicable(pair.0, pair.1)?;
    let mut p_true = setting.p.clone();
    p_true.set(k.get(), UNRELIABLE)?;
    let traces: Vec<Trace> = (0..budget.seeds as u64)
        .into_par_iter()
        .map(|seed| run_seed(setting, &p_true, pair, budget, seed))
        .collect::<Result<_, _>>()?;
    let n = traces.len() as f64;
    let points = (0..budget.episodes)
        .map(|e| {
            let col =
                |f: &dyn Fn(&Sample) -> f64| traces.iter().map(|t| f(&t[e])).collect::<Vec<f64>>();
            FadingPoint {
                episode: e + 1,
                executions: median(col(&|x| x.0)),
                user_reward: median(col(&|x| x.1)),
                p_hat: median(col(&|x| x.2)),
                uses_pair: col(&|x| f64::from(u8::from(x.3))).iter().sum::<f64>() / n,
                reaches_target: col(&|x| f64::from(u8::from(x.4))).iter().sum::<f64>() / n,
            }
        })
        .collect();
    let name = |s: StateId| setting.world.via_points()[s.get()].name.clone();
    Ok(Fading {
        world: setting.name.clone(),
        pair: (name(pair.0), name(pair.1)),
        true_p: UNRELIABLE,
        seeds: budget.seeds,
        points,
    })
}

impl Fading {
    /// Two claims: the task is kept (every seed's final route reaches the
    /// target), and the advice fades: the median user reward at the end is
    /// at least 10 % below its peak, and at most half as many seeds follow
    /// the pair at the end as at the peak (which must be above 0: advice
    /// that never pulled cannot fade).
    pub fn claims(&self) -> Vec<Claim> {
        let last = self.points.last().expect("at least one episode");
        let peak = self
            .points
            .iter()
            .map(|p| p.user_reward)
            .fold(f64::NEG_INFINITY, f64::max);
        let peak_following = self.points.iter().map(|p| p.uses_pair).fold(0.0, f64::max);
        let scope = format!(
            "{}, P learnt, advice ({}, a^{}) ×{RECOMMENDATIONS} with true P = {}",
            self.world, self.pair.0, self.pair.1, self.true_p
        );
        let fades = last.user_reward <= 0.9 * peak
            && peak_following > 0.0
            && last.uses_pair <= 0.5 * peak_following;
        vec![
            Claim {
                id: ClaimId::IncorrectAdviceKeepsTask,
                scope: scope.clone(),
                holds: last.reaches_target == 1.0,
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
                scope,
                holds: fades,
                evidence: format!(
                    "median r_v of the advised pair: peak {:.4}, {:.4} after {} episodes ({:.0} % of the peak); median P̂ {:.3} → {:.3}; seeds whose route follows the pair: at most {:.0} %, {:.0} % at the end",
                    peak,
                    last.user_reward,
                    last.episode,
                    100.0 * last.user_reward / peak,
                    self.points[0].p_hat,
                    last.p_hat,
                    100.0 * peak_following,
                    100.0 * last.uses_pair
                ),
                measures: vec![
                    Measure::new("peak median r_v", peak),
                    Measure::new("final median r_v", last.user_reward),
                    Measure::new("peak fraction following the pair", peak_following),
                    Measure::new("final fraction following the pair", last.uses_pair),
                ],
            },
        ]
    }
}
