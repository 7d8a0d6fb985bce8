//! `cargo xtask run`: replay scenario files and check their expectations.

use std::path::{Path, PathBuf};

use sculpt_scenario::{Replay, Scenario};

use crate::{Failure, flags};

impl flags::Run {
    pub(crate) fn run(self) -> Result<(), Failure> {
        if self.files.is_empty() {
            return Err(Failure::input(anyhow::anyhow!(
                "no scenario file given: cargo xtask run FILE..."
            )));
        }
        replay_all(&self.files, self.json.as_deref())
    }
}

/// Replays `files` in order, printing a summary per scenario; writes the
/// JSON of all replays to `json` when given. Bad input stops at once (exit
/// 2); failed expectations are all reported, then exit 1.
pub(crate) fn replay_all(files: &[PathBuf], json: Option<&Path>) -> Result<(), Failure> {
    let mut failed = Vec::new();
    let mut out = Vec::new();
    for file in files {
        let started = std::time::Instant::now();
        let scenario = Scenario::load(file).map_err(Failure::input)?;
        let replay = scenario.replay().map_err(Failure::input)?;
        print_summary(&scenario, &replay, started.elapsed());
        if !replay.passed() {
            failed.push(scenario.name.clone());
        }
        if json.is_some() {
            out.push(scenario.to_json(&replay));
        }
    }
    if let Some(path) = json {
        let text = serde_json::to_string_pretty(&out).expect("JSON values serialise");
        std::fs::write(path, text + "\n")
            .map_err(|e| Failure::input(anyhow::anyhow!("cannot write {}: {e}", path.display())))?;
        crate::say!("wrote {}", path.display());
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(Failure::negative(anyhow::anyhow!(
            "expectations failed in: {}",
            failed.join(", ")
        )))
    }
}

fn print_summary(s: &Scenario, r: &Replay, elapsed: std::time::Duration) {
    let passed = r.verdicts.iter().filter(|v| v.passed).count();
    crate::say!(
        "{} — {} via-points, {} pairs; {}/{} expectations hold ({:.2} s)",
        s.name,
        s.world.via_point_count(),
        s.graph.pair_count(),
        passed,
        r.verdicts.len(),
        elapsed.as_secs_f64()
    );
    for p in &r.phases {
        let path: Vec<&str> = p.greedy_path.iter().map(|&v| s.state_name(v)).collect();
        crate::say!(
            "  phase {:<8} sweeps {:>6}  path {}  ({:?})",
            p.label,
            p.sweeps,
            path.join(" → "),
            p.end
        );
    }
    for v in &r.verdicts {
        let mark = if v.passed { "ok  " } else { "FAIL" };
        crate::say!("  {mark} [{}] {}: {}", v.phase, v.check, v.seen);
    }
}
