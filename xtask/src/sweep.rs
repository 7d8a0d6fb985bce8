//! `cargo xtask sweep` and `cargo xtask merge`: sculpt-sweep's shards and
//! merge from the command line (what a Slurm job array or a Kubernetes
//! Indexed Job runs).

use indicatif::{ProgressBar, ProgressStyle};
use sculpt_sweep::{Shard, Sweep, SweepError, merge, run_shard};

use crate::{Failure, flags, say};

/// Write errors and incomplete folders are answers ("no"); the rest is
/// bad input.
fn failure(e: SweepError) -> Failure {
    match e {
        SweepError::Write { .. } | SweepError::Incomplete { .. } => Failure::negative(e),
        _ => Failure::input(e),
    }
}

impl flags::Sweep {
    pub(crate) fn run(self) -> Result<(), Failure> {
        let started = std::time::Instant::now();
        let mut sweep = Sweep::load(&self.file).map_err(failure)?;
        if let Some(n) = self.seeds {
            if n == 0 {
                return Err(Failure::input(anyhow::anyhow!(
                    "--seeds 0 keeps no run (hint: --seeds 20 for a quick look)"
                )));
            }
            sweep = sweep.with_seeds(n);
        }
        let shard = match &self.shard {
            None => Shard::ALL,
            Some(text) => Shard::parse(text).map_err(|_| {
                Failure::input(anyhow::anyhow!(
                    "--shard {text:?}: expected I/N with 1 ≤ I ≤ N, e.g. --shard 1/4 (shards are 1-based)"
                ))
            })?,
        };
        let jobs = self
            .jobs
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        let bar = ProgressBar::new(0);
        bar.set_style(
            ProgressStyle::with_template(
                "sweep {msg} [{bar:30}] {pos}/{len} ({elapsed}, ETA {eta})",
            )
            .expect("a valid template")
            .progress_chars("=> "),
        );
        bar.set_message(format!(
            "{} {}/{}",
            sweep.manifest().name,
            shard.index,
            shard.count
        ));
        let report = run_shard(&sweep, &self.out, shard, jobs, &|done, todo| {
            bar.set_length(todo as u64);
            bar.set_position(done as u64);
        });
        bar.finish_and_clear();
        let report = report.map_err(failure)?;
        say!(
            "sweep {}: shard {}/{}: {} keys, {} ran ({} failed, recorded), {} already recorded; {:.1} s, {} jobs -> {}",
            sweep.manifest().label(),
            shard.index,
            shard.count,
            report.keys,
            report.ran,
            report.failed,
            report.skipped,
            started.elapsed().as_secs_f64(),
            jobs,
            self.out.display()
        );
        Ok(())
    }
}

impl flags::Merge {
    pub(crate) fn run(self) -> Result<(), Failure> {
        let merged = merge(&self.dir).map_err(failure)?;
        let bytes = merged.to_json();
        std::fs::write(&self.out, &bytes).map_err(|e| {
            Failure::negative(anyhow::anyhow!("{}: cannot write: {e}", self.out.display()))
        })?;
        say!(
            "merge {}: {} records ({} failed) -> {} ({} bytes)",
            merged.sweep.label(),
            merged.runs,
            merged.failed,
            self.out.display(),
            bytes.len()
        );
        for f in merged.failures.iter().take(10) {
            if let sculpt_sweep::Outcome::Failed { error } = &f.outcome {
                say!("  failed: {}: {error}", f.key);
            }
        }
        for g in &merged.speed {
            for p in &g.comparisons {
                let c = &p.comparison;
                say!(
                    "  {} R={}: {} vs {} ({} pairs): median regret difference {:+.3} [95 % CI {:+.3}, {:+.3}], Holm-adjusted {}: {}",
                    g.scenario,
                    g.final_reward,
                    c.other,
                    c.baseline,
                    c.regret.n,
                    c.regret.median_difference,
                    c.regret.ci95.0,
                    c.regret.ci95.1,
                    sculpt_experiment::stats::format_p(c.p()),
                    p.verdict.word()
                );
            }
        }
        for r in &merged.reports {
            say!(
                "  {} R={} {}: {} of {} replays passed, {} failed",
                r.scenario,
                r.final_reward,
                r.schedule,
                r.passed,
                r.runs,
                r.failed
            );
        }
        Ok(())
    }
}
