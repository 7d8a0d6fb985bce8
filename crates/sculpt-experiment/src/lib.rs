//! The paper's experiment as a typed value that front ends only render.
//!
//! [`PaperRun::run`] takes the paper scenario (a world, a task and the two
//! pieces of advice of Figure 4), the adversarial scenario (incorrect
//! advice) and, optionally, more worlds, and returns everything the report
//! says, as data:
//!
//! - [`Figure4`] at each final reward `R` (1, 10, 100): the phases (a), (b),
//!   (c), the naive twin without the bounds and the counterfactual without
//!   f₂, each with its route (via-points, ending, controller cells) and its
//!   true value; the advised pairs' `r_v` and `Q` sweep by sweep (Figures 5
//!   and 6).
//! - [`AdviceChoice`] at each `R`: the candidates for the two pieces of
//!   advice and how many of them reproduce Figure 4.
//! - [`Study`] per world: "advice speeds up learning" measured without a
//!   threshold, against each condition's reference route — cumulative
//!   regret and time to the reference route, with P known (sweeps, both
//!   update modes, against the floor no learner can beat) and P learnt
//!   (executions, every seed's [`Trace`]; conditions paired by seed and
//!   compared by the Wilcoxon signed-rank and sign tests with bootstrap
//!   intervals, Holm-corrected across the run; "within x %" only as a
//!   sensitivity table; robustness at other budgets and with a decaying ε).
//! - [`Fading`]: incorrect advice towards an unreliable controller, P
//!   learnt, against unadvised runs with the same seeds.
//! - [`Smoothing`]: α_v from 0.05 to 1, oscillation and sweeps.
//! - [`Claim`]s, each with its [`ClaimId`], scope, [`Verdict`], evidence
//!   and numbers, and the [`ScaleRow`] table: which verdict at which `R`.
//!
//! Everything is deterministic given the seeds in [`Config`]; runs are
//! parallel over seeds (rayon) and collected in seed order.
//!
//! # Example
//! ```no_run
//! use sculpt_experiment::{Config, Inputs, PaperRun};
//! use sculpt_scenario::Scenario;
//!
//! let paper = Scenario::load("scenarios/paper.ron")?;
//! let adversarial = Scenario::load("scenarios/adversarial.ron")?;
//! let config = Config { final_rewards: vec![1.0], ..Config::quick() };
//! let run = PaperRun::run(&Inputs { paper: &paper, adversarial: &adversarial, more: vec![] }, &config, &|_, _, _| {})?;
//! for claim in &run.claims {
//!     println!("{:?} ({}): {}", claim.id, claim.scope, claim.verdict.word());
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod claim;
mod error;
mod fading;
mod figure4;
mod route;
mod smoothing;
mod speedup;
pub mod stats;
mod trace;
pub mod worlds;

pub use crate::claim::{Claim, ClaimId, Measure, Verdict};
pub use crate::error::ExperimentError;
pub use crate::fading::{Fading, FadingPoint, RECOMMENDATIONS, UNRELIABLE, fading};
pub use crate::figure4::{
    AdviceChoice, Figure4, Figure4Advice, HistoryPoint, PhaseRecord, advice_choice, bounds_hold,
    figure4, figure4_at, loop_free,
};
pub use crate::route::Route;
pub use crate::smoothing::{ALPHAS, SWEEP_BUDGET, Smoothing, SmoothingRow, found_case, smoothing};
pub use crate::speedup::{
    ALONG_A, ALPHA, Budget, Comparison, Condition, ConditionResult, EQUIVALENCE_MARGIN, FinalRoute,
    KnownRun, NO_ADVICE, PairedRegret, PairedTime, RESAMPLES, Reference, Robustness, RobustnessRow,
    SENSITIVITY, Schedule, SeedMeasure, SeedOutcome, SensitivityCell, Setting, Study, TUNING,
    WINDOW, along, compare_paired, study,
};
pub use crate::trace::{Criterion, Horizon, RouteSpan, Trace};
pub use sculpt_scenario::RouteEnd;

use sculpt_advice::Advice;
use sculpt_scenario::Scenario;
use serde::Serialize;

/// What a run is made of.
pub struct Inputs<'a> {
    /// The paper scenario: P known, timeline `Converge, Advise(Pair),
    /// Converge, Advise(Pair), Converge`.
    pub paper: &'a Scenario,
    /// Incorrect advice on the same world (P known).
    pub adversarial: &'a Scenario,
    /// More worlds for the speed-up study: `(name, scenario)` with P known
    /// (its execution model is the truth the learner explores), e.g. the
    /// TurtleBot3 map and the generated world (`scenarios/generated.ron`,
    /// [`worlds::Generated::scenario`]).
    pub more: Vec<(&'a str, &'a Scenario)>,
}

/// Where and from what a run was made (filled by the front end).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Provenance {
    /// The commit of the code, if known.
    pub commit: String,
    /// OS and architecture.
    pub platform: String,
    /// Cores available.
    pub cores: usize,
}

/// How much to run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Config {
    /// The speed-up studies' budget.
    pub budget: Budget,
    /// The robustness runs (other budgets, a decaying ε) at the first `R`.
    pub robustness: Robustness,
    /// The final rewards of the scale table (the first is the headline).
    pub final_rewards: Vec<f64>,
    /// The discounts of the γ table (Figure 4's claims at each γ and `R`).
    pub gammas: Vec<f64>,
    /// Seeds of the fading study.
    pub fading_seeds: usize,
    /// Random timelines per α_v in the smoothing study.
    pub smoothing_runs: usize,
    /// Provenance, copied into the run.
    pub provenance: Provenance,
}

impl Config {
    /// The report's configuration: 200 seeds, R = 1, 10, 100.
    pub fn paper() -> Config {
        Config {
            budget: Budget::DEFAULT,
            robustness: Robustness::paper(),
            final_rewards: vec![1.0, 10.0, 100.0],
            gammas: vec![0.9, 0.95, 0.99],
            fading_seeds: 100,
            smoothing_runs: 100,
            provenance: Provenance::default(),
        }
    }

    /// A small configuration for tests and quick looks (20 seeds).
    pub fn quick() -> Config {
        Config {
            budget: Budget {
                seeds: 20,
                ..Budget::DEFAULT
            },
            robustness: Robustness {
                seeds: 10,
                ..Robustness::paper()
            },
            fading_seeds: 10,
            smoothing_runs: 10,
            ..Config::paper()
        }
    }
}

/// What the run was made with, read from the scenario.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Setup {
    /// The paper scenario's name and file.
    pub scenario: String,
    /// Maps, down × across, and their size.
    pub maps: (usize, usize, usize, usize),
    /// Via-points.
    pub via_points: usize,
    /// State-action pairs (controllers).
    pub pairs: usize,
    /// γ.
    pub gamma: f64,
    /// α_v.
    pub alpha_v: f64,
    /// The true execution model, in words.
    pub execution: String,
    /// The two pieces of advice, in words.
    pub advice: [String; 2],
}

/// Which claims hold at which final reward.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScaleRow {
    /// The claim.
    pub id: ClaimId,
    /// Its scope, without the `R`.
    pub scope: String,
    /// Verdict per final reward of [`Config::final_rewards`] (`None`: not
    /// measured at that `R`).
    pub verdicts: Vec<Option<Verdict>>,
}

/// Figure 4's claims at each discount γ and final reward `R`: where the
/// routes (a), (b), (c), the loop without bounds and the bounds hold, and
/// for which agent discounts the reward frozen after (c) is loop-free.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GammaTable {
    /// The columns: `(γ, R)`, γ-major.
    pub columns: Vec<(f64, f64)>,
    /// One row per Figure-4 claim: its verdict in each column.
    pub rows: Vec<ScaleRow>,
    /// Per column, the (c) reward's safe agent discounts (`None`: it loops
    /// at its own γ).
    pub safe_discounts: Vec<Option<(f64, f64)>>,
    /// Per column, route (c) by names.
    pub route_c: Vec<String>,
}

/// Everything at one final reward.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AtScale {
    /// `R`.
    pub final_reward: f64,
    /// Figure 4.
    pub figure4: Figure4,
    /// The adversarial scenario's route after its advice.
    pub adversarial: PhaseRecord,
    /// The speed-up study on the paper world.
    pub paper_study: Study,
    /// The fading study.
    pub fading: Fading,
    /// The smoothing study.
    pub smoothing: Smoothing,
    /// How Figure 4's advice was chosen: the candidates and how many
    /// reproduce it.
    pub advice_choice: AdviceChoice,
    /// The claims at this `R`.
    pub claims: Vec<Claim>,
}

/// The whole experiment.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PaperRun {
    /// What it was made with.
    pub setup: Setup,
    /// How much was run.
    pub config: Config,
    /// Per final reward.
    pub scales: Vec<AtScale>,
    /// The speed-up studies of the other worlds (at the first `R`).
    pub more_studies: Vec<Study>,
    /// The headline claims (the first `R`, and the other worlds).
    pub claims: Vec<Claim>,
    /// Which claim holds at which `R`.
    pub scale_table: Vec<ScaleRow>,
    /// Figure 4's claims at which γ and `R`.
    pub gamma_table: GammaTable,
}

fn describe_execution(e: &sculpt_topo::ExecutionModel) -> String {
    match e {
        sculpt_topo::ExecutionModel::Deterministic => "P = 1".into(),
        sculpt_topo::ExecutionModel::LengthDecay { per_cell } => format!("P = {per_cell}^length"),
        sculpt_topo::ExecutionModel::PerPair(_) => "P given per pair".into(),
        sculpt_topo::ExecutionModel::Slip {
            p_slip,
            budget_factor,
        } => {
            format!("slip {p_slip} per step, budget {budget_factor}× the path")
        }
    }
}

impl<'s> Setting<'s> {
    /// The setting of `scenario` with final reward `r` (its world, graph,
    /// task, learning parameters and execution model; P known as the
    /// execution model states it), named after the scenario.
    ///
    /// # Errors
    /// The scenario's known probabilities (estimated by Monte Carlo for
    /// the slip model) could not be had.
    pub fn of(scenario: &'s Scenario, r: f64) -> Result<Setting<'s>, ExperimentError> {
        setting(scenario.name(), scenario, r)
    }
}

fn setting<'s>(name: &str, s: &'s Scenario, r: f64) -> Result<Setting<'s>, ExperimentError> {
    Ok(Setting {
        name: name.into(),
        world: s.world(),
        graph: s.graph(),
        task: sculpt_learn::Task {
            final_reward: r,
            ..s.task().clone()
        },
        params: s.params(),
        execution: s.execution().clone(),
        p: s.known_probabilities()?,
    })
}

/// Progress: `(what, done, of)`.
pub type Progress<'a> = &'a (dyn Fn(&str, usize, usize) + Sync);

impl PaperRun {
    /// Runs everything.
    pub fn run(
        inputs: &Inputs<'_>,
        config: &Config,
        progress: Progress<'_>,
    ) -> Result<PaperRun, ExperimentError> {
        let s = inputs.paper;
        let advice = Figure4Advice::of(s)?;
        let names = |(a, b): (sculpt_advice::StateId, sculpt_advice::StateId)| {
            format!("({}, a^{})", s.state_name(a), s.state_name(b))
        };
        let tiling = s.world().tiling();
        let setup = Setup {
            scenario: format!(
                "{} ({})",
                s.name(),
                s.path().file_name().map_or_else(
                    || s.path().display().to_string(),
                    |f| f.to_string_lossy().into_owned()
                )
            ),
            maps: (
                tiling.maps_down(),
                tiling.maps_across(),
                tiling.map_rows(),
                tiling.map_cols(),
            ),
            via_points: s.graph().states(),
            pairs: s.graph().pair_count(),
            gamma: s.params().gamma,
            alpha_v: s.params().alpha_v,
            execution: describe_execution(s.execution()),
            advice: [names(advice.first), names(advice.second)],
        };
        if config.final_rewards.is_empty()
            || config
                .final_rewards
                .iter()
                .any(|r| !(r.is_finite() && *r > 0.0))
        {
            return Err(ExperimentError::InvalidParameter {
                name: "final_rewards",
                expected: "one or more finite final rewards > 0",
            });
        }
        let mut scales = config
            .final_rewards
            .iter()
            .enumerate()
            .map(|(i, &r)| at_scale(inputs, config, advice, r, i == 0, progress))
            .collect::<Result<Vec<_>, _>>()?;
        let mut more_studies = more_studies(inputs, config, progress)?;
        holm_family(&mut scales, &mut more_studies);
        for sc in &mut scales {
            sc.claims = scale_claims(inputs, sc);
        }
        let mut claims = scales[0].claims.clone();
        claims.extend(
            more_studies
                .iter()
                .flat_map(|st| st.claims())
                .filter(|c| c.id == ClaimId::SpeedupExecutions || c.id == ClaimId::SpeedupSweeps),
        );
        let scale_table = scale_table(&scales);
        let gamma_table = gamma_table(inputs.paper, config, progress)?;
        Ok(PaperRun {
            setup,
            config: config.clone(),
            scales,
            more_studies,
            claims,
            scale_table,
            gamma_table,
        })
    }
}

/// Figure 4 at every `(γ, R)` of the configuration.
fn gamma_table(
    s: &sculpt_scenario::Scenario,
    config: &Config,
    progress: Progress<'_>,
) -> Result<GammaTable, ExperimentError> {
    if config.gammas.is_empty() || config.gammas.iter().any(|g| !(*g > 0.0 && *g < 1.0)) {
        return Err(ExperimentError::InvalidParameter {
            name: "gammas",
            expected: "one or more discounts strictly between 0 and 1",
        });
    }
    let mut columns = Vec::new();
    let mut figures = Vec::new();
    for &g in &config.gammas {
        for &r in &config.final_rewards {
            progress(&format!("γ = {g}, R = {r}: Figure 4"), 0, 1);
            figures.push(figure4_at(s, r, g)?);
            columns.push((g, r));
        }
    }
    let claims: Vec<Vec<Claim>> = figures.iter().map(|f| f.claims(s)).collect();
    let rows = verdict_rows(&claims.iter().map(Vec::as_slice).collect::<Vec<_>>());
    Ok(GammaTable {
        columns,
        rows,
        safe_discounts: figures.iter().map(|f| f.safe_discounts).collect(),
        route_c: figures.iter().map(|f| f.phase("c").route.text()).collect(),
    })
}

fn at_scale(
    inputs: &Inputs<'_>,
    config: &Config,
    advice: Figure4Advice,
    r: f64,
    headline: bool,
    progress: Progress<'_>,
) -> Result<AtScale, ExperimentError> {
    let s = inputs.paper;
    let tag = format!("R = {r}");
    progress(&format!("{tag}: Figure 4"), 0, 1);
    let fig = figure4(s, r)?;
    let advice_choice = advice_choice(s, r)?;
    let set = setting("paper world", s, r)?;
    let optimal = sculpt_learn::optimal_learner(set.graph, &set.task, set.params, &set.p)?;
    let tuning = Advice::Pair {
        state: advice.first.0,
        target: advice.first.1,
    };
    let conditions = conditions(&optimal, Some(tuning));
    let label = format!("{tag}: speed-up, paper world");
    let paper_study = study(
        &set,
        &conditions,
        &config.budget,
        headline.then_some(&config.robustness),
        &|d, n| progress(&label, d, n),
    )?;
    progress(&format!("{tag}: fading"), 0, 1);
    let fading_budget = Budget {
        seeds: config.fading_seeds,
        ..config.budget
    };
    let fading = fading(&set, fading_pair(&set, &optimal)?, &fading_budget)?;
    progress(&format!("{tag}: smoothing"), 0, 1);
    let pair_advice: Vec<Advice> = [advice.first, advice.second]
        .iter()
        .map(|&(state, target)| Advice::Pair { state, target })
        .collect();
    let smoothing = smoothing(&set, &pair_advice, config.smoothing_runs)?;
    let adversarial = adversarial(inputs.adversarial, r)?;
    Ok(AtScale {
        final_reward: r,
        figure4: fig,
        adversarial,
        paper_study,
        fading,
        smoothing,
        advice_choice,
        claims: Vec::new(),
    })
}

/// Holm's correction across the run's P-learnt tests: every comparison of
/// every study, except speed-ups whose baseline is at the floor (those are
/// not tested).
fn holm_family(scales: &mut [AtScale], more: &mut [Study]) {
    let mut family: Vec<&mut Comparison> = scales
        .iter_mut()
        .map(|sc| &mut sc.paper_study)
        .chain(more.iter_mut())
        .flat_map(|st| st.comparisons.iter_mut())
        .filter(|c| c.tested())
        .collect();
    let p: Vec<f64> = family.iter().map(|c| c.regret.wilcoxon.p).collect();
    for (c, adjusted) in family.iter_mut().zip(stats::holm(&p)) {
        c.regret.p_holm = Some(adjusted);
    }
}

/// The claims of one scale, in report order.
fn scale_claims(inputs: &Inputs<'_>, sc: &AtScale) -> Vec<Claim> {
    let r = sc.final_reward;
    let tag = format!("R = {r}");
    let mut claims = sc.figure4.claims(inputs.paper);
    claims.push(adversarial_claim(
        &sc.adversarial,
        sc.figure4.optimal_value,
        r,
    ));
    claims.extend(sc.paper_study.claims());
    claims.extend(sc.fading.claims());
    claims.extend(sc.smoothing.claims());
    for c in &mut claims {
        if !c.scope.contains("R = ") {
            c.scope = format!("{}, {tag}", c.scope);
        }
    }
    claims
}

/// The speed-up conditions: no advice, advice along the best route (the
/// greedy route of `optimal`), and, where given, the tuning advice.
fn conditions(optimal: &sculpt_learn::TaskLearner<'_>, tuning: Option<Advice>) -> Vec<Condition> {
    let best = optimal.greedy_path(optimal.task().start).states;
    let mut out = vec![
        Condition {
            label: NO_ADVICE.into(),
            advice: vec![],
        },
        Condition {
            label: ALONG_A.into(),
            advice: along(&best),
        },
    ];
    out.extend(tuning.map(|a| Condition {
        label: TUNING.into(),
        advice: vec![a],
    }));
    out
}

/// The advice of the fading study: the start's most valuable action off
/// the best route (the most plausible wrong turn), to be made unreliable.
fn fading_pair(
    set: &Setting<'_>,
    l: &sculpt_learn::TaskLearner<'_>,
) -> Result<(sculpt_advice::StateId, sculpt_advice::StateId), ExperimentError> {
    let start = set.task.start;
    let best = l.greedy_path(start).states;
    set.graph
        .pairs(start)
        .map(|k| sculpt_advice::PairId(k as u32))
        .filter(|&k| best.get(1) != Some(&set.graph.target(k)))
        .max_by(|&x, &y| l.q(x).total_cmp(&l.q(y)).then(y.cmp(&x)))
        .map(|k| (start, set.graph.target(k)))
        .ok_or(ExperimentError::InvalidParameter {
            name: "start",
            expected: "a start with an action off the best route",
        })
}

fn more_studies(
    inputs: &Inputs<'_>,
    config: &Config,
    progress: Progress<'_>,
) -> Result<Vec<Study>, ExperimentError> {
    let r = config.final_rewards[0];
    let settings = inputs
        .more
        .iter()
        .map(|(name, sc)| setting(name, sc, r))
        .collect::<Result<Vec<_>, _>>()?;
    settings
        .iter()
        .map(|set| {
            let optimal = sculpt_learn::optimal_learner(set.graph, &set.task, set.params, &set.p)?;
            let conditions = conditions(&optimal, None);
            let label = format!("speed-up, {}", set.name);
            study(
                set,
                &conditions,
                &config.budget,
                Some(&config.robustness),
                &|d, n| progress(&label, d, n),
            )
        })
        .collect()
}

fn adversarial(s: &Scenario, r: f64) -> Result<PhaseRecord, ExperimentError> {
    let task = sculpt_learn::Task {
        final_reward: r,
        ..s.task().clone()
    };
    let p = s.known_probabilities()?;
    let mut l =
        sculpt_learn::TaskLearner::new(s.graph(), task.clone(), s.params(), s.model().clone())?;
    l.run(&p)?;
    for step in s.timeline() {
        if let sculpt_scenario::Step::Advise(a) = step {
            l.advise(a, &p)?;
        }
    }
    let report = l.run(&p)?;
    let path = l.greedy_path(task.start);
    Ok(PhaseRecord {
        label: "adversarial".into(),
        route: Route::of(s.world(), &path.states, path.end),
        true_value: sculpt_learn::route_value(
            s.graph(),
            &task,
            &p,
            s.params().gamma,
            &path.states,
            path.end,
        ),
        sweeps: report.sweeps,
        converged: report.converged,
        loop_free: loop_free(&l, &p),
        within_bounds: bounds_hold(&l),
        at_t: None,
    })
}

fn adversarial_claim(a: &PhaseRecord, optimal: f64, r: f64) -> Claim {
    Claim {
        id: ClaimId::IncorrectAdviceKeepsTask,
        scope: format!("paper world, P known, advice into the dead end and backwards, R = {r}"),
        verdict: crate::Verdict::of(a.route.reaches_goal() && a.loop_free),
        evidence: format!(
            "after the advice: {} ({}), worth {:.4} against the optimal {:.4} ({:.1} % less): the target is reached, the route is {}",
            a.route.text(),
            a.route.ending(),
            a.true_value,
            optimal,
            100.0 * (optimal - a.true_value) / optimal,
            if (optimal - a.true_value).abs() <= 1e-9 * optimal {
                "unchanged"
            } else {
                "diverted"
            }
        ),
        measures: vec![
            Measure::new("true value", a.true_value),
            Measure::new("optimal value", optimal),
        ],
    }
}

fn scale_table(scales: &[AtScale]) -> Vec<ScaleRow> {
    let columns: Vec<&[Claim]> = scales.iter().map(|sc| sc.claims.as_slice()).collect();
    verdict_rows(&columns)
}

/// One row per claim (by id and scope without its `R`), its verdict in
/// each column of claims.
fn verdict_rows(columns: &[&[Claim]]) -> Vec<ScaleRow> {
    let strip = |scope: &str| scope.split(", R = ").next().unwrap_or(scope).to_string();
    let mut rows: Vec<ScaleRow> = Vec::new();
    for (i, claims) in columns.iter().enumerate() {
        for c in *claims {
            let scope = strip(&c.scope);
            let row = match rows
                .iter_mut()
                .position(|r| r.id == c.id && r.scope == scope)
            {
                Some(j) => &mut rows[j],
                None => {
                    rows.push(ScaleRow {
                        id: c.id,
                        scope,
                        verdicts: vec![None; columns.len()],
                    });
                    rows.last_mut().expect("just pushed")
                }
            };
            row.verdicts[i] = Some(c.verdict);
        }
    }
    rows
}
