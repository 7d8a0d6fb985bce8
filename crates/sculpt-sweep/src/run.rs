//! Running a sweep's keys: one record per key.

use std::collections::HashMap;

use rayon::prelude::*;
use sculpt_advice::Advice;
use sculpt_experiment::{Reference, Setting};
use sculpt_scenario::{Edit, Scenario, Step, Variant};
use serde::{Deserialize, Serialize};

use crate::file::{RecordKind, ScheduleSpec, Sweep};
use crate::key::Key;

/// One run's record: its key and what it gave.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    /// The run.
    pub key: Key,
    /// What it gave.
    pub outcome: Outcome,
}

/// What a run gave.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Outcome {
    /// The learning-speed measures (record kind `Speed`).
    Speed(SpeedRecord),
    /// The replay report, as one element of `cargo xtask run --json`
    /// (record kind `Report`).
    Report(serde_json::Value),
    /// The run failed: a scenario that does not load, advice its world
    /// refuses, a learner error. Never a lost key.
    Failed {
        /// The error and its causes, `: `-separated.
        error: String,
    },
}

/// The learning-speed measures of one P-learnt run (see
/// `sculpt_experiment::SeedMeasure`), by names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedRecord {
    /// Cumulative regret, in units of the reference's value.
    pub regret: f64,
    /// Executions to the reference route, or to the censoring.
    pub time: f64,
    /// Whether it settled on the reference route (`false`: censored at
    /// `time`).
    pub settled: bool,
    /// The greedy route at the end of the budget.
    pub final_route: Vec<String>,
    /// Its true value relative to the reference's, minus 1.
    pub final_relative_value: f64,
    /// The condition's reference route (P known, advice given).
    pub reference_route: Vec<String>,
    /// Its true value.
    pub reference_value: f64,
    /// The floor of the time to this reference with P learnt.
    pub floor_executions: usize,
}

/// The error and its causes.
fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        let text = c.to_string();
        if !s.contains(&text) {
            s.push_str(": ");
            s.push_str(&text);
        }
        cause = c.source();
    }
    s
}

/// A condition made ready once for all its seeds.
enum Prepared<'s> {
    Speed {
        setting: Box<Setting<'s>>,
        advice: Vec<Advice>,
        reference: Reference,
        floor: usize,
        budget: sculpt_experiment::Budget,
    },
    Report {
        scenario: &'s Scenario,
        timeline: Option<(Edit, Vec<Step>)>,
    },
}

type Combo = (usize, usize, usize); // (scenario, R, schedule) indices

/// Runs `keys` of `sweep`, `jobs` at a time, handing each record to
/// `emit` as soon as it is made (from any of the threads). Stops at the
/// first error `emit` returns.
pub(crate) fn run_keys<E: Send>(
    sweep: &Sweep,
    keys: &[Key],
    jobs: usize,
    emit: &(dyn Fn(Record) -> Result<(), E> + Sync),
) -> Result<(), E> {
    let m = sweep.manifest();
    let index = |k: &Key| -> Combo {
        (
            m.scenarios
                .iter()
                .position(|s| s.name == k.scenario)
                .expect("a key of the sweep"),
            m.final_rewards
                .iter()
                .position(|&r| r == k.final_reward)
                .expect("a key of the sweep"),
            m.schedules
                .iter()
                .position(|h| h.name == k.schedule)
                .expect("a key of the sweep"),
        )
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .expect("a thread pool");
    pool.install(|| {
        let mut wanted: Vec<usize> = keys.iter().map(|k| index(k).0).collect();
        wanted.sort_unstable();
        wanted.dedup();
        let loaded: HashMap<usize, Result<Scenario, String>> = wanted
            .par_iter()
            .map(|&i| {
                let s = Scenario::load(&sweep.scenario_paths()[i]).map_err(|e| chain(&e));
                (i, s)
            })
            .collect();
        let mut combos: Vec<Combo> = keys.iter().map(index).collect();
        combos.sort_unstable();
        combos.dedup();
        let prepared: HashMap<Combo, Result<Prepared<'_>, String>> = combos
            .par_iter()
            .map(|&c| {
                let p = match &loaded[&c.0] {
                    Ok(s) => prepare(s, m.final_rewards[c.1], &m.schedules[c.2], &m.record),
                    Err(e) => Err(e.clone()),
                };
                (c, p)
            })
            .collect();
        keys.par_iter().try_for_each(|k| {
            let outcome = match &prepared[&index(k)] {
                Ok(p) => run(p, k),
                Err(e) => Outcome::Failed { error: e.clone() },
            };
            emit(Record {
                key: k.clone(),
                outcome,
            })
        })
    })
}

/// Advice along the route `set` converges to with P known and no advice,
/// one `Pair` per step.
fn along_optimal(set: &Setting<'_>) -> Result<Vec<Advice>, String> {
    let optimal = sculpt_learn::optimal_learner(set.graph, &set.task, set.params, &set.p)
        .map_err(|e| chain(&e))?;
    Ok(sculpt_experiment::along(
        &optimal.greedy_path(set.task.start).states,
    ))
}

/// The schedule's steps resolved against `s`'s world.
fn schedule_steps(s: &Scenario, h: &ScheduleSpec) -> Result<Vec<Step>, String> {
    h.fragment()
        .steps(s, &format!("schedule {:?}", h.name))
        .map_err(|e| chain(&e))
}

fn advice_in(steps: &[Step]) -> impl Iterator<Item = Advice> + '_ {
    steps.iter().filter_map(|st| match st {
        Step::Advise(a) => Some(*a),
        _ => None,
    })
}

fn prepare<'s>(
    s: &'s Scenario,
    r: f64,
    h: &ScheduleSpec,
    record: &RecordKind,
) -> Result<Prepared<'s>, String> {
    match record {
        RecordKind::Speed { .. } => {
            let setting = Setting::of(s, r).map_err(|e| chain(&e))?;
            // Along the optimal route, then (with `Append`) the scenario's
            // own advice, then the steps'.
            let mut advice = Vec::new();
            if h.along_optimal_route {
                advice.extend(along_optimal(&setting)?);
            }
            if h.edit == Edit::Append {
                advice.extend(advice_in(s.timeline()));
            }
            advice.extend(advice_in(&schedule_steps(s, h)?));
            let reference = setting.reference_of(&advice).map_err(|e| chain(&e))?;
            let floor = setting
                .learnt_floor(&reference.route)
                .map_err(|e| chain(&e))?;
            Ok(Prepared::Speed {
                setting: Box::new(setting),
                advice,
                reference,
                floor,
                budget: record.budget().expect("a Speed record has a budget"),
            })
        }
        RecordKind::Report => {
            let mut steps = Vec::new();
            if h.along_optimal_route {
                let setting = Setting::of(s, r).map_err(|e| chain(&e))?;
                steps.extend(along_optimal(&setting)?.into_iter().map(Step::Advise));
            }
            steps.extend(schedule_steps(s, h)?);
            // No steps: the scenario's own timeline, whatever the edit.
            let timeline = (!steps.is_empty()).then_some((h.edit, steps));
            Ok(Prepared::Report {
                scenario: s,
                timeline,
            })
        }
    }
}

fn run(p: &Prepared<'_>, k: &Key) -> Outcome {
    match p {
        Prepared::Speed {
            setting,
            advice,
            reference,
            floor,
            budget,
        } => match setting.measure(advice, reference, budget, k.seed) {
            Ok(m) => {
                let names = |r: &[sculpt_advice::StateId]| -> Vec<String> {
                    r.iter()
                        .map(|&s| setting.world.via_points()[s.get()].name.clone())
                        .collect()
                };
                Outcome::Speed(SpeedRecord {
                    regret: m.regret,
                    time: m.time.time,
                    settled: m.time.settled,
                    final_route: names(&m.final_route),
                    final_relative_value: m.final_value / reference.value - 1.0,
                    reference_route: names(&reference.route),
                    reference_value: reference.value,
                    floor_executions: *floor,
                })
            }
            Err(e) => Outcome::Failed { error: chain(&e) },
        },
        Prepared::Report { scenario, timeline } => {
            let variant = Variant {
                final_reward: Some(k.final_reward),
                seed: Some(k.seed),
                timeline: timeline.clone(),
            };
            match scenario.variant(&variant).and_then(|v| {
                let replay = v.replay()?;
                Ok(v.to_json(&replay))
            }) {
                Ok(report) => {
                    Outcome::Report(serde_json::to_value(report).expect("a report is JSON"))
                }
                Err(e) => Outcome::Failed { error: chain(&e) },
            }
        }
    }
}
