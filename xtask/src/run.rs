//! `cargo xtask run`: replay scenario files and check their expectations.

use std::path::{Path, PathBuf};

use sculpt_scenario::json::ScenarioReport;
use sculpt_scenario::{Replay, Scenario};

use crate::{Failure, flags};

impl flags::Run {
    pub(crate) fn run(self) -> Result<(), Failure> {
        if self.files.is_empty() {
            return Err(Failure::input(anyhow::anyhow!(
                "no scenario file given: cargo xtask run FILE..."
            )));
        }
        replay_all(&self.files, self.json.as_deref(), Require::Nothing)
    }
}

/// What a command asks of every scenario beyond loading.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Require {
    /// Nothing: a scenario without expectations runs, with a warning.
    Nothing,
    /// At least one expectation (`cargo xtask check`).
    Expectations,
}

/// How one file went.
enum Outcome {
    /// Every expectation held (or there were none, and that was allowed).
    Passed,
    /// An expectation failed.
    Failed(String),
    /// The file could not be loaded or replayed.
    Bad(anyhow::Error),
}

/// Replays `files` in order, printing a summary per scenario; a bad file is
/// reported and the others still run. Writes the JSON of every replay that
/// ran to `json` when given. The exit status is the worst of the files: 2
/// for bad input, 1 for a failed expectation, 0 otherwise.
pub(crate) fn replay_all(
    files: &[PathBuf],
    json: Option<&Path>,
    require: Require,
) -> Result<(), Failure> {
    let mut outcomes = Vec::with_capacity(files.len());
    let mut reports = Vec::new();
    for file in files {
        outcomes.push(match replay_one(file, require) {
            Ok((scenario, replay)) => {
                if json.is_some() {
                    reports.push(scenario.to_json(&replay));
                }
                if replay.passed() {
                    Outcome::Passed
                } else {
                    Outcome::Failed(scenario.name().to_string())
                }
            }
            Err(e) => Outcome::Bad(e),
        });
    }
    if let Some(path) = json {
        write_json(path, &reports)?;
    }
    verdict(&outcomes)
}

fn replay_one(file: &Path, require: Require) -> Result<(Scenario, Replay), anyhow::Error> {
    let started = std::time::Instant::now();
    let scenario = Scenario::load(file)?;
    if require == Require::Expectations {
        scenario.require_expectations()?;
    }
    let replay = scenario.replay()?;
    print_summary(&scenario, &replay, started.elapsed());
    Ok((scenario, replay))
}

fn write_json(path: &Path, reports: &[ScenarioReport]) -> Result<(), Failure> {
    let text = serde_json::to_string_pretty(reports)
        .map_err(|e| Failure::input(anyhow::anyhow!("cannot serialise the reports: {e}")))?;
    std::fs::write(path, text + "\n")
        .map_err(|e| Failure::input(anyhow::anyhow!("cannot write {}: {e}", path.display())))?;
    crate::say!("wrote {} ({} scenarios)", path.display(), reports.len());
    Ok(())
}

/// The worst outcome, with every problem named.
fn verdict(outcomes: &[Outcome]) -> Result<(), Failure> {
    let bad: Vec<String> = outcomes
        .iter()
        .filter_map(|o| match o {
            Outcome::Bad(e) => Some(format!("{e:#}")),
            _ => None,
        })
        .collect();
    let failed: Vec<&str> = outcomes
        .iter()
        .filter_map(|o| match o {
            Outcome::Failed(name) => Some(name.as_str()),
            _ => None,
        })
        .collect();
    let mut problems = bad.clone();
    if !failed.is_empty() {
        problems.push(format!("expectations failed in: {}", failed.join(", ")));
    }
    let message = problems.join("\nerror: ");
    if !bad.is_empty() {
        Err(Failure::input(anyhow::anyhow!(message)))
    } else if !failed.is_empty() {
        Err(Failure::negative(anyhow::anyhow!(message)))
    } else {
        Ok(())
    }
}

fn print_summary(s: &Scenario, r: &Replay, elapsed: std::time::Duration) {
    let passed = r.verdicts.iter().filter(|v| v.passed).count();
    crate::say!(
        "{} — {} via-points, {} pairs; {}/{} expectations hold ({:.2} s)",
        s.name(),
        s.world().via_point_count(),
        s.graph().pair_count(),
        passed,
        r.verdicts.len(),
        elapsed.as_secs_f64()
    );
    for p in &r.phases {
        crate::say!(
            "  phase {:<8} sweeps {:>6}  path {}",
            p.label,
            p.sweeps,
            s.route(&p.greedy_path, p.end)
        );
    }
    for v in &r.verdicts {
        let mark = if v.passed { "ok  " } else { "FAIL" };
        crate::say!("  {mark} [{}] {}: {}", v.phase, v.check, v.observed);
    }
    if r.verdicts.is_empty() {
        crate::say!(
            "  WARNING: NOTHING WAS CHECKED: {} has no expectations (add expect: [...]; `cargo xtask check` refuses such a file)",
            s.path().display()
        );
    }
}
