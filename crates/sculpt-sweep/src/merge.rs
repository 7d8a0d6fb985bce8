//! Merging a records folder: every key exactly once, sorted, with the
//! summary per condition and the paired comparisons with the baseline.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use rayon::prelude::*;
use sculpt_experiment::stats::{CensoredSummary, Outcome as Time, Quartiles, holm};
use sculpt_experiment::{Comparison, Verdict, compare_paired};
use serde::Serialize;

use crate::SweepError;
use crate::file::{Claim, Manifest, RecordKind};
use crate::key::Key;
use crate::run::{Outcome, Record, SpeedRecord};
use crate::store::{RECORDS, TEMPORARY, read_manifest};

/// A merged sweep: what `merge --out FILE.json` writes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Merged {
    /// The sweep.
    pub sweep: Manifest,
    /// Keys in all, and of those failed.
    pub runs: usize,
    /// Runs that failed.
    pub failed: usize,
    /// The failed runs, by key, with their errors.
    pub failures: Vec<Record>,
    /// Per scenario and final reward (Speed records).
    pub speed: Vec<Group>,
    /// Per scenario, final reward and schedule (Report records).
    pub reports: Vec<ReportSummary>,
    /// Every record, sorted by key.
    pub records: Vec<Record>,
}

/// One scenario at one final reward: each schedule's runs and its
/// comparison with the baseline.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Group {
    /// The scenario.
    pub scenario: String,
    /// R.
    pub final_reward: f64,
    /// Per schedule, in the sweep's order.
    pub conditions: Vec<Condition>,
    /// Each other schedule against the baseline, paired by seed.
    pub comparisons: Vec<Paired>,
}

/// One schedule's runs in a group.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Condition {
    /// The schedule.
    pub schedule: String,
    /// Runs that gave measures.
    pub runs: usize,
    /// Runs that failed.
    pub failed: usize,
    /// Its reference route (P known, its advice given), by names.
    pub reference_route: Vec<String>,
    /// That route's value.
    pub reference_value: f64,
    /// The floor of the time to it with P learnt.
    pub floor_executions: usize,
    /// Cumulative regret (reference units): median and quartiles.
    pub regret: Quartiles,
    /// Time to the reference route: Kaplan–Meier quartiles, settled
    /// fraction with its Wilson interval, the survival curve.
    pub time: CensoredSummary,
    /// The routes the runs ended on, most frequent first (ties by route).
    pub final_routes: Vec<FinalRoute>,
}

/// A route runs ended on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FinalRoute {
    /// By names.
    pub route: Vec<String>,
    /// Its value relative to the reference's, minus 1.
    pub relative_value: f64,
    /// Runs that ended on it.
    pub runs: usize,
}

/// A schedule against the baseline on the seeds both ran.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Paired {
    /// The comparison, exactly as `reproduce-paper`'s studies make it
    /// (Holm-adjusted across the merged file's tested comparisons).
    pub comparison: Comparison,
    /// Its verdict on the schedule's claim.
    pub verdict: Verdict,
}

/// One schedule's Report runs in a group.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReportSummary {
    /// The scenario.
    pub scenario: String,
    /// R.
    pub final_reward: f64,
    /// The schedule.
    pub schedule: String,
    /// Runs replayed.
    pub runs: usize,
    /// Of those, runs whose every expectation passed.
    pub passed: usize,
    /// Runs that failed.
    pub failed: usize,
}

fn records_error(path: &Path, message: impl Into<String>) -> SweepError {
    SweepError::Records {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// Reads every record of the records folder `dir` (file order).
fn read_records(dir: &Path) -> Result<Vec<Record>, SweepError> {
    let folder = dir.join(RECORDS);
    let mut names: Vec<_> = std::fs::read_dir(&folder)
        .map_err(|e| records_error(&folder, format!("cannot list the records: {e}")))?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| !n.to_string_lossy().starts_with(TEMPORARY))
        })
        .collect();
    names.sort();
    names
        .par_iter()
        .map(|p| {
            let text = std::fs::read_to_string(p)
                .map_err(|e| records_error(p, format!("cannot read: {e}")))?;
            serde_json::from_str(&text).map_err(|e| {
                records_error(
                    p,
                    format!(
                        "not a record of a sweep: {e} (hint: remove the file and rerun its shard)"
                    ),
                )
            })
        })
        .collect()
}

/// Checks that `records` hold every key of `manifest` exactly once.
fn check_keys(dir: &Path, manifest: &Manifest, records: &[Record]) -> Result<(), SweepError> {
    let expected: HashMap<String, Key> =
        manifest.keys().into_iter().map(|k| (k.text(), k)).collect();
    let mut seen: HashMap<String, usize> = HashMap::new();
    for r in records {
        *seen.entry(r.key.text()).or_default() += 1;
    }
    let mut missing: Vec<&Key> = expected
        .iter()
        .filter(|(t, _)| !seen.contains_key(*t))
        .map(|(_, k)| k)
        .collect();
    missing.sort();
    let mut extra: Vec<Key> = records
        .iter()
        .filter(|r| seen[&r.key.text()] > 1 || !expected.contains_key(&r.key.text()))
        .map(|r| r.key.clone())
        .collect();
    extra.sort();
    extra.dedup();
    if missing.is_empty() && extra.is_empty() {
        return Ok(());
    }
    let list = |v: Vec<String>| -> String {
        let mut s = v.iter().take(10).cloned().collect::<Vec<_>>().join("; ");
        if v.len() > 10 {
            s.push_str(&format!("; and {} more", v.len() - 10));
        }
        s
    };
    let mut parts = Vec::new();
    if !missing.is_empty() {
        parts.push(format!(
            "{} of {} keys missing: {} (hint: rerun their shards; a rerun skips the records present)",
            missing.len(),
            expected.len(),
            list(missing.iter().map(|k| k.to_string()).collect())
        ));
    }
    if !extra.is_empty() {
        parts.push(format!(
            "{} keys recorded twice or not of this sweep: {} (hint: records folders of two sweeps were mixed; keep one file per key)",
            extra.len(),
            list(extra.iter().map(|k| k.to_string()).collect())
        ));
    }
    Err(SweepError::Incomplete {
        dir: dir.to_path_buf(),
        message: parts.join("; "),
        missing: missing.len(),
        duplicate: extra.len(),
    })
}

/// Merges the records folder `dir`.
///
/// # Errors
/// [`SweepError::Records`] for a folder or file that is not a sweep's;
/// [`SweepError::Incomplete`] when a key is missing or recorded twice.
pub fn merge(dir: &Path) -> Result<Merged, SweepError> {
    let manifest = read_manifest(dir)?;
    let mut records = read_records(dir)?;
    check_keys(dir, &manifest, &records)?;
    records.sort_by(|a, b| a.key.cmp(&b.key));
    let failures: Vec<Record> = records
        .iter()
        .filter(|r| matches!(r.outcome, Outcome::Failed { .. }))
        .cloned()
        .collect();
    let (speed, reports) = match manifest.record {
        RecordKind::Speed { episodes, .. } => {
            (speed_groups(&manifest, &records, episodes), Vec::new())
        }
        RecordKind::Report => (Vec::new(), report_summaries(&manifest, &records)),
    };
    Ok(Merged {
        runs: records.len(),
        failed: failures.len(),
        failures,
        speed,
        reports,
        records,
        sweep: manifest,
    })
}

impl Merged {
    /// The merged file's bytes: compact JSON and a newline. The same bytes
    /// whatever the shards, their order or the engine that ran them.
    pub fn to_json(&self) -> Vec<u8> {
        let mut v = serde_json::to_vec(self).expect("a merged sweep is JSON");
        v.push(b'\n');
        v
    }
}

type GroupKey = (usize, usize); // (scenario, R) indices

fn speed_groups(m: &Manifest, records: &[Record], episodes: usize) -> Vec<Group> {
    // Per (scenario, R, schedule): the Speed records by seed.
    let mut by: BTreeMap<(GroupKey, usize), BTreeMap<u64, &SpeedRecord>> = BTreeMap::new();
    let mut failed: HashMap<(GroupKey, usize), usize> = HashMap::new();
    for r in records {
        let g = (
            m.scenarios
                .iter()
                .position(|s| s.name == r.key.scenario)
                .expect("checked"),
            m.final_rewards
                .iter()
                .position(|&x| x == r.key.final_reward)
                .expect("checked"),
        );
        let h = m
            .schedules
            .iter()
            .position(|h| h.name == r.key.schedule)
            .expect("checked");
        match &r.outcome {
            Outcome::Speed(s) => {
                by.entry((g, h)).or_default().insert(r.key.seed, s);
            }
            _ => *failed.entry((g, h)).or_default() += 1,
        }
    }
    let base = m
        .schedules
        .iter()
        .position(|h| h.name == m.baseline)
        .expect("checked");
    let mut groups = Vec::new();
    for si in 0..m.scenarios.len() {
        for ri in 0..m.final_rewards.len() {
            let g = (si, ri);
            let conditions: Vec<Condition> = (0..m.schedules.len())
                .filter_map(|h| {
                    by.get(&(g, h)).map(|runs| {
                        condition(
                            &m.schedules[h].name,
                            runs,
                            failed.get(&(g, h)).copied().unwrap_or(0),
                        )
                    })
                })
                .collect();
            let comparisons = match by.get(&(g, base)) {
                Some(b) => (0..m.schedules.len())
                    .filter(|&h| h != base)
                    .filter_map(|h| {
                        by.get(&(g, h))
                            .and_then(|o| paired(m, base, h, b, o, episodes))
                    })
                    .collect(),
                None => Vec::new(),
            };
            if !conditions.is_empty() {
                groups.push(Group {
                    scenario: m.scenarios[si].name.clone(),
                    final_reward: m.final_rewards[ri],
                    conditions,
                    comparisons,
                });
            }
        }
    }
    decide(&mut groups);
    groups
}

/// Holm across the file's tested comparisons, then the verdicts.
fn decide(groups: &mut [Group]) {
    let mut family: Vec<&mut Paired> = groups
        .iter_mut()
        .flat_map(|g| g.comparisons.iter_mut())
        .filter(|p| p.comparison.tested())
        .collect();
    let p: Vec<f64> = family
        .iter()
        .map(|c| c.comparison.regret.wilcoxon.p)
        .collect();
    for (c, adjusted) in family.iter_mut().zip(holm(&p)) {
        c.comparison.regret.p_holm = Some(adjusted);
    }
    for c in groups.iter_mut().flat_map(|g| g.comparisons.iter_mut()) {
        c.verdict = c.comparison.verdict();
    }
}

fn condition(schedule: &str, runs: &BTreeMap<u64, &SpeedRecord>, failed: usize) -> Condition {
    let first = runs.values().next().expect("a condition with runs");
    let regret: Vec<f64> = runs.values().map(|r| r.regret).collect();
    let times: Vec<Time> = runs
        .values()
        .map(|r| Time {
            time: r.time,
            settled: r.settled,
        })
        .collect();
    let mut finals: Vec<FinalRoute> = Vec::new();
    for r in runs.values() {
        match finals.iter_mut().find(|f| f.route == r.final_route) {
            Some(f) => f.runs += 1,
            None => finals.push(FinalRoute {
                route: r.final_route.clone(),
                relative_value: r.final_relative_value,
                runs: 1,
            }),
        }
    }
    finals.sort_by(|a, b| b.runs.cmp(&a.runs).then(a.route.cmp(&b.route)));
    Condition {
        schedule: schedule.into(),
        runs: runs.len(),
        failed,
        reference_route: first.reference_route.clone(),
        reference_value: first.reference_value,
        floor_executions: first.floor_executions,
        regret: Quartiles::of(&regret).expect("a condition with runs"),
        time: CensoredSummary::new(&times),
        final_routes: finals,
    }
}

/// The other schedule `h` against the baseline on the seeds both ran.
fn paired(
    m: &Manifest,
    base: usize,
    h: usize,
    b: &BTreeMap<u64, &SpeedRecord>,
    o: &BTreeMap<u64, &SpeedRecord>,
    episodes: usize,
) -> Option<Paired> {
    let seeds: Vec<u64> = b.keys().filter(|s| o.contains_key(s)).copied().collect();
    if seeds.is_empty() {
        return None;
    }
    let measures = |runs: &BTreeMap<u64, &SpeedRecord>| -> (Vec<f64>, Vec<Time>) {
        seeds
            .iter()
            .map(|s| {
                let r = runs[s];
                (
                    r.regret,
                    Time {
                        time: r.time,
                        settled: r.settled,
                    },
                )
            })
            .unzip()
    };
    let ((rb, tb), (ro, to)) = (measures(b), measures(o));
    let floor = b.values().next().expect("runs").floor_executions;
    let comparison = compare_paired(
        [&m.schedules[base].name, &m.schedules[h].name],
        m.schedules[h].claim == Claim::Lower,
        [(&rb, &tb), (&ro, &to)],
        floor,
        (h as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ episodes as u64,
    );
    Some(Paired {
        comparison,
        verdict: Verdict::NotTestable,
    })
}

fn report_summaries(m: &Manifest, records: &[Record]) -> Vec<ReportSummary> {
    let mut out = Vec::new();
    for s in &m.scenarios {
        for &r in &m.final_rewards {
            for h in m.schedules.iter().filter(|h| h.applies_to(&s.name)) {
                let mine = records.iter().filter(|x| {
                    x.key.scenario == s.name && x.key.final_reward == r && x.key.schedule == h.name
                });
                let (mut runs, mut passed, mut failed) = (0, 0, 0);
                for x in mine {
                    match &x.outcome {
                        Outcome::Report(v) => {
                            runs += 1;
                            if v.get("passed").and_then(serde_json::Value::as_bool) == Some(true) {
                                passed += 1;
                            }
                        }
                        _ => failed += 1,
                    }
                }
                out.push(ReportSummary {
                    scenario: s.name.clone(),
                    final_reward: r,
                    schedule: h.name.clone(),
                    runs,
                    passed,
                    failed,
                });
            }
        }
    }
    out
}
