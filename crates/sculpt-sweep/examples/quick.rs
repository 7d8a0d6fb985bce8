//! A quick look at the bundled sweep: its first few seeds, in two shards,
//! merged; prints each comparison's verdict.
//!
//! `cargo run -p sculpt-sweep --example quick`
#![allow(clippy::print_stdout)]

use sculpt_sweep::{Shard, Sweep, merge, run_shard};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/sweeps/advice-speedup.ron"
    );
    let seeds: usize = std::env::args().nth(1).map_or(Ok(10), |s| s.parse())?;
    let sweep = Sweep::load(file)?.with_seeds(seeds);
    let dir = std::env::temp_dir().join(format!("sculpt-sweep-quick-{}", std::process::id()));
    let t = std::time::Instant::now();
    for i in 1..=2 {
        run_shard(&sweep, &dir, Shard::new(i, 2)?, 2, &|_, _| {})?;
    }
    let elapsed = t.elapsed();
    let merged = merge(&dir)?;
    println!(
        "{} runs ({} failed) in {:.2} s",
        merged.runs,
        merged.failed,
        elapsed.as_secs_f64()
    );
    for g in &merged.speed {
        for p in &g.comparisons {
            let c = &p.comparison;
            println!(
                "{} R={}: {} vs {}: median regret difference {:.3} [{:.3}, {:.3}], p_holm {:.3}, {}",
                g.scenario,
                g.final_reward,
                c.other,
                c.baseline,
                c.regret.median_difference,
                c.regret.ci95.0,
                c.regret.ci95.1,
                c.p(),
                p.verdict.word()
            );
        }
    }
    for f in merged.failures.iter().take(3) {
        println!("failed: {} {:?}", f.key, f.outcome);
    }
    std::fs::remove_dir_all(&dir)?;
    Ok(())
}
