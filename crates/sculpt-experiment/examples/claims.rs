//! Runs the paper experiment on the bundled scenarios (a quick
//! configuration unless `--full` is given) and prints each claim.
//!
//! `cargo run -p sculpt-experiment --example claims [-- --full]`

#![allow(clippy::print_stdout)]

use sculpt_experiment::{Config, Inputs, PaperRun};
use sculpt_scenario::Scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let paper = Scenario::load(format!("{root}/paper.ron"))?;
    let adversarial = Scenario::load(format!("{root}/adversarial.ron"))?;
    let turtlebot = Scenario::load(format!("{root}/turtlebot3.ron"))?;
    let full = std::env::args().any(|a| a == "--full");
    let config = if full {
        Config::paper()
    } else {
        Config {
            final_rewards: vec![1.0],
            ..Config::quick()
        }
    };
    let inputs = Inputs {
        paper: &paper,
        adversarial: &adversarial,
        more: vec![("TurtleBot3 world", &turtlebot)],
    };
    let started = std::time::Instant::now();
    let run = PaperRun::run(&inputs, &config, &|_, _, _| {})?;
    for c in &run.claims {
        println!(
            "[{}] {:?} ({}): {}",
            c.verdict.word(),
            c.id,
            c.scope,
            c.evidence
        );
    }
    eprintln!("{:.1} s", started.elapsed().as_secs_f64());
    Ok(())
}
