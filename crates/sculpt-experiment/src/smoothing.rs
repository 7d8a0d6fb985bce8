//! "An incremental user reward update scheme is essential for
//! oscillation-free convergence", measured: the same advice with the
//! smoothing rate α_v from 0.05 to 1 (1 = no smoothing). Two workloads: the
//! paper's two pieces of advice, and random advice timelines on the same
//! world with random states to avoid (seeded), where discouragement and
//! penalties interact. A run *oscillates* when it does not converge within
//! the sweep budget; the sign changes of the advised pairs' ΔQ are counted
//! as well.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;
use sculpt_advice::{Advice, PairId, RewardModel, StateId};
use sculpt_learn::{LearnParams, Task, TaskLearner, Update};
use serde::Serialize;

use crate::speedup::Setting;
use crate::{Claim, ClaimId, ExperimentError, Measure};

/// The rates compared.
pub const ALPHAS: [f64; 5] = [0.05, 0.1, 0.2, 0.5, 1.0];

/// Sweeps a run may take before it counts as oscillating.
pub const SWEEP_BUDGET: usize = 20_000;

/// One rate's numbers.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SmoothingRow {
    /// α_v.
    pub alpha_v: f64,
    /// Paper advice: converged within the budget.
    pub paper_converged: bool,
    /// Paper advice: sweeps after advice 1 and 2 together.
    pub paper_sweeps: usize,
    /// Paper advice: sign changes of the advised pairs' ΔQ (changes above
    /// 1e-12 only).
    pub paper_sign_changes: usize,
    /// Random timelines that did not converge within the budget.
    pub random_oscillating: usize,
    /// Random timelines run.
    pub random_runs: usize,
    /// Median sweeps of the random timelines that converged.
    pub random_median_sweeps: f64,
    /// Random tasks on random graphs (with states to avoid) that did not
    /// converge within the budget.
    pub graphs_oscillating: usize,
    /// Random graph tasks run.
    pub graphs_runs: usize,
    /// The case the property tests found ([`found_case`]): converged within
    /// the budget (in place).
    pub found_case_converged: bool,
}

/// The study.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Smoothing {
    /// The world.
    pub world: String,
    /// Per α_v.
    pub rows: Vec<SmoothingRow>,
}

/// Runs `timeline` (advice, each given once, converging after each) with
/// α_v; returns (converged, sweeps, sign changes of the advised pairs' ΔQ).
fn run(
    setting: &Setting<'_>,
    task: &Task,
    alpha_v: f64,
    timeline: &[Advice],
) -> Result<(bool, usize, usize), ExperimentError> {
    let params = LearnParams {
        alpha_v,
        max_sweeps: SWEEP_BUDGET,
        ..setting.params
    };
    let mut l = TaskLearner::new(setting.graph, task.clone(), params, RewardModel::Paper)?;
    l.run(&setting.p)?;
    let (mut converged, mut sweeps, mut flips) = (true, 0, 0);
    for a in timeline {
        let pairs: Vec<PairId> = l.advise(a, &setting.p)?;
        let mut last: Vec<(f64, f64)> = pairs.iter().map(|&k| (l.q(k), 0.0)).collect();
        let mut done = false;
        for _ in 0..SWEEP_BUDGET {
            let s = l.sweep(&setting.p)?;
            sweeps += 1;
            for (i, &k) in pairs.iter().enumerate() {
                let d = l.q(k) - last[i].0;
                if d * last[i].1 < 0.0 && d.abs() > 1e-12 {
                    flips += 1;
                }
                last[i] = (l.q(k), if d.abs() > 1e-12 { d } else { last[i].1 });
            }
            if s.max_dq < params.tolerance && s.max_drv < params.tolerance {
                done = true;
                break;
            }
        }
        converged &= done;
    }
    Ok((converged, sweeps, flips))
}

/// A random timeline: 2 states to avoid (−10) and 3–6 pieces of pair
/// advice, each repeated 1–8 times, half of them into a state to avoid
/// where the advised state has such an action.
fn random_case(setting: &Setting<'_>, seed: u64) -> (Task, Vec<Advice>) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let g = setting.graph;
    let n = g.states() as u32;
    let mut task = setting.task.clone();
    for _ in 0..2 {
        let s = StateId(rng.random_range(0..n));
        if s != task.start && !task.goals.contains(&s) && !task.avoid.iter().any(|a| a.0 == s) {
            task.avoid.push((s, -10.0));
        }
    }
    let mut timeline = Vec::new();
    for _ in 0..rng.random_range(3..=6) {
        let Some(advice) = random_pair(&mut rng, g, &task, true) else {
            continue;
        };
        for _ in 0..rng.random_range(1..=8) {
            timeline.push(advice);
        }
    }
    (task, timeline)
}

/// Advice for a random state with actions (`None` without): an action into
/// a state to avoid where the state has one — with a fair coin for any
/// action instead when `mixed` — else any of its actions.
fn random_pair(
    rng: &mut Xoshiro256PlusPlus,
    g: &sculpt_advice::Graph,
    task: &Task,
    mixed: bool,
) -> Option<Advice> {
    let s = StateId(rng.random_range(0..g.states() as u32));
    let row = g.targets(s);
    if row.is_empty() {
        return None;
    }
    let bad: Vec<u32> = row
        .iter()
        .copied()
        .filter(|&t| task.avoid.iter().any(|a| a.0.0 == t))
        .collect();
    let pick = if bad.is_empty() || (mixed && rng.random_bool(0.5)) {
        row
    } else {
        &bad[..]
    };
    let target = StateId(pick[rng.random_range(0..pick.len())]);
    Some(Advice::Pair { state: s, target })
}

/// A random task on a random graph of 8 states (each pair present with
/// probability 0.4, P = 1, one goal, two random states to avoid at −10 and
/// −5) and two pieces of pair advice *into the states to avoid* where the
/// advised state has such an action, repeated 5–10 times each: the kind of
/// case in which the property tests found an oscillation without smoothing
/// (a large `U = (1 − γ) Q − r_τ` makes `f₁` swing with `Q`). Returns
/// whether it converges within the budget in both update modes.
fn graph_case(seed: u64, alpha_v: f64) -> Result<bool, ExperimentError> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x6A09_E667);
    let n = 8u32;
    let adj: Vec<Vec<u32>> = (0..n)
        .map(|s| (0..n).filter(|&t| t != s && rng.random_bool(0.4)).collect())
        .collect();
    let g = sculpt_advice::Graph::from_adjacency(&adj)?;
    let p = sculpt_learn::Probabilities::certain(&g);
    let goal = StateId(rng.random_range(0..n));
    let mut task = Task::reach(StateId(0), goal);
    for r in [-10.0, -5.0] {
        let s = StateId(rng.random_range(0..n));
        if s != goal && !task.avoid.iter().any(|a| a.0 == s) {
            task.avoid.push((s, r));
        }
    }
    let mut advice = Vec::new();
    for _ in 0..2 {
        if let Some(a) = random_pair(&mut rng, &g, &task, false) {
            advice.push((a, rng.random_range(5..=10)));
        }
    }
    let mut converged = true;
    for update in [Update::Synchronous, Update::InPlace] {
        let params = LearnParams {
            alpha_v,
            max_sweeps: SWEEP_BUDGET,
            update,
            ..LearnParams::PAPER
        };
        let mut l = TaskLearner::new(&g, task.clone(), params, RewardModel::Paper)?;
        l.run(&p)?;
        for (a, times) in &advice {
            for _ in 0..*times {
                l.advise(a, &p)?;
            }
        }
        converged &= l.run(&p)?.converged;
    }
    Ok(converged)
}

/// The case in which `sculpt-learn`'s property tests found an oscillation
/// without smoothing: 5 states, goal 1, states 0 and 3 to avoid, advice
/// `(2, a³)` ×7 and `(3, a⁰)` ×8, P = 1, in place.
pub fn found_case() -> (sculpt_advice::Graph, Task, Vec<(Advice, usize)>) {
    let g = sculpt_advice::Graph::from_adjacency(&[
        vec![2, 3],
        vec![],
        vec![1, 3, 4],
        vec![0, 2, 4],
        vec![],
    ])
    .expect("a valid graph");
    let task = Task {
        avoid: vec![(StateId(0), -5.742082458845413), (StateId(3), -10.0)],
        ..Task::reach(StateId(0), StateId(1))
    };
    let pair = |s, t| Advice::Pair {
        state: StateId(s),
        target: StateId(t),
    };
    (g, task, vec![(pair(2, 3), 7), (pair(3, 0), 8)])
}

fn found_case_converges(alpha_v: f64) -> Result<bool, ExperimentError> {
    let (g, task, advice) = found_case();
    let p = sculpt_learn::Probabilities::certain(&g);
    let params = LearnParams {
        alpha_v,
        max_sweeps: SWEEP_BUDGET,
        update: Update::InPlace,
        ..LearnParams::PAPER
    };
    let mut l = TaskLearner::new(&g, task, params, RewardModel::Paper)?;
    for (a, times) in &advice {
        for _ in 0..*times {
            l.advise(a, &p)?;
        }
    }
    Ok(l.run(&p)?.converged)
}

/// Runs the study with the paper's `advice` and `random_runs` random
/// timelines per rate.
pub fn smoothing(
    setting: &Setting<'_>,
    advice: &[Advice],
    random_runs: usize,
) -> Result<Smoothing, ExperimentError> {
    let rows = ALPHAS
        .iter()
        .map(|&alpha_v| {
            let (paper_converged, paper_sweeps, paper_sign_changes) =
                run(setting, &setting.task, alpha_v, advice)?;
            let random: Vec<(bool, usize, usize)> = (0..random_runs as u64)
                .into_par_iter()
                .map(|seed| {
                    let (task, timeline) = random_case(setting, seed);
                    run(setting, &task, alpha_v, &timeline)
                })
                .collect::<Result<_, _>>()?;
            let graphs: Vec<bool> = (0..random_runs as u64)
                .into_par_iter()
                .map(|seed| graph_case(seed, alpha_v))
                .collect::<Result<_, _>>()?;
            let mut sweeps: Vec<f64> = random.iter().filter(|r| r.0).map(|r| r.1 as f64).collect();
            sweeps.sort_by(f64::total_cmp);
            Ok(SmoothingRow {
                alpha_v,
                paper_converged,
                paper_sweeps,
                paper_sign_changes,
                random_oscillating: random.iter().filter(|r| !r.0).count(),
                random_runs,
                random_median_sweeps: sweeps.get(sweeps.len() / 2).copied().unwrap_or(f64::NAN),
                graphs_oscillating: graphs.iter().filter(|&&c| !c).count(),
                graphs_runs: random_runs,
                found_case_converged: found_case_converges(alpha_v)?,
            })
        })
        .collect::<Result<Vec<_>, ExperimentError>>()?;
    Ok(Smoothing {
        world: setting.name.clone(),
        rows,
    })
}

impl Smoothing {
    /// Two claims. Frequency: on the random workloads, some run oscillates
    /// without smoothing (α_v = 1) and none at the default 0.1. Existence:
    /// some task oscillates without smoothing and converges with it (the
    /// random workloads and the case the property tests found).
    pub fn claims(&self) -> Vec<Claim> {
        let at = |a: f64| {
            self.rows
                .iter()
                .find(|r| r.alpha_v == a)
                .expect("rates include 0.1 and 1")
        };
        let (one, default) = (at(1.0), at(0.1));
        let osc = |r: &SmoothingRow| {
            r.random_oscillating + r.graphs_oscillating + usize::from(!r.paper_converged)
        };
        let runs = one.random_runs + one.graphs_runs + 1;
        let word = |c: bool| if c { "converges" } else { "oscillates" };
        let measures = vec![
            Measure::new(
                "oscillating on the world, α_v = 1",
                one.random_oscillating as f64,
            ),
            Measure::new(
                "oscillating on the world, α_v = 0.1",
                default.random_oscillating as f64,
            ),
            Measure::new(
                "oscillating on random graphs, α_v = 1",
                one.graphs_oscillating as f64,
            ),
            Measure::new(
                "oscillating on random graphs, α_v = 0.1",
                default.graphs_oscillating as f64,
            ),
            Measure::new("paper sweeps, α_v = 1", one.paper_sweeps as f64),
            Measure::new("paper sweeps, α_v = 0.1", default.paper_sweeps as f64),
        ];
        vec![
            Claim {
                id: ClaimId::SmoothingPreventsOscillation,
                scope: format!("{} and random graphs, P known, how often", self.world),
                verdict: crate::Verdict::of(osc(one) > 0 && osc(default) == 0),
                evidence: format!(
                    "runs not converged within {SWEEP_BUDGET} sweeps, α_v = 1 against 0.1: {} and {} of {runs} (random advice on the world {} and {} of {}; random tasks on random graphs {} and {} of {}; the paper's advice {} and {}, in {} and {} sweeps)",
                    osc(one),
                    osc(default),
                    one.random_oscillating,
                    default.random_oscillating,
                    one.random_runs,
                    one.graphs_oscillating,
                    default.graphs_oscillating,
                    one.graphs_runs,
                    word(one.paper_converged),
                    word(default.paper_converged),
                    one.paper_sweeps,
                    default.paper_sweeps
                ),
                measures,
            },
            Claim {
                id: ClaimId::SmoothingPreventsOscillation,
                scope: "a task that oscillates without smoothing exists".into(),
                verdict: crate::Verdict::of(
                    (osc(one) > 0 || !one.found_case_converged)
                        && default.found_case_converged
                        && osc(default) == 0,
                ),
                evidence: format!(
                    "the case the property tests found (5 states, two states to avoid, advice into them ×7 and ×8): α_v = 1 {}, α_v = 0.1 {}",
                    word(one.found_case_converged),
                    word(default.found_case_converged)
                ),
                measures: vec![],
            },
        ]
    }
}
