//! `cargo xtask reproduce-paper`: the paper's results, regenerated.
//!
//! The experiment lives in `sculpt-experiment` ([`PaperRun`]); this command
//! loads the embedded scenarios, runs it with a progress bar, and renders
//! the value it returns: figures (`sculpt-plot`), `report.md` and
//! `report.json`. `--check` compares the fresh `report.json` with the
//! committed golden report (numbers to a relative 1e-9, provenance
//! excluded) and `docs/figure4.svg` with the fresh Figure 4; `--bless`
//! rewrites both.

use std::path::{Path, PathBuf};

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use sculpt_experiment::{Config, Inputs, PaperRun, Provenance};
use sculpt_scenario::Scenario;
use serde_json::{Value, json};

use crate::check::project_root;
use crate::{Failure, flags};

const PAPER: &str = include_str!("../../scenarios/paper.ron");
const ADVERSARIAL: &str = include_str!("../../scenarios/adversarial.ron");
const TURTLEBOT: &str = include_str!("../../scenarios/turtlebot3.ron");
const GENERATED: &str = include_str!("../../scenarios/generated.ron");

/// The committed golden report and Figure 4, relative to the project root.
const GOLDEN: &str = "docs/golden/report.json";
const FIGURE4: &str = "docs/figure4.svg";

/// Relative tolerance of `--check` on numbers.
const TOLERANCE: f64 = 1e-9;

impl flags::ReproducePaper {
    pub(crate) fn run(self) -> Result<(), Failure> {
        let started = std::time::Instant::now();
        let root = project_root();
        let out = self
            .out
            .clone()
            .unwrap_or_else(|| root.join("target/reproduce-paper"));
        let mut config = Config::paper();
        if let Some(seeds) = self.seeds {
            config.budget.seeds = seeds;
            config.robustness.seeds = config.robustness.seeds.min(seeds);
        }
        config.provenance = provenance();
        let dir = root.join("scenarios");
        let parse =
            |text: &str, name: &str| Scenario::parse(text, &dir.join(name)).map_err(Failure::input);
        let (paper, adversarial) = (
            parse(PAPER, "paper.ron")?,
            parse(ADVERSARIAL, "adversarial.ron")?,
        );
        let turtlebot = parse(TURTLEBOT, "turtlebot3.ron")?;
        let generated = parse(GENERATED, "generated.ron")?;
        let inputs = Inputs {
            paper: &paper,
            adversarial: &adversarial,
            more: vec![
                ("TurtleBot3 world", &turtlebot),
                ("generated world (seed 1)", &generated),
            ],
        };
        let bar = progress_bar();
        let run = PaperRun::run(&inputs, &config, &|what, done, of| {
            bar.set_message(what.to_string());
            bar.set_length(of as u64);
            bar.set_position(done as u64);
        })
        .map_err(Failure::input)?;
        bar.finish_and_clear();
        let written = write_outputs(&out, &run, &paper).map_err(Failure::input)?;
        crate::say!(
            "reproduce-paper: {} files in {} ({:.1} s)",
            written.len(),
            out.display(),
            started.elapsed().as_secs_f64()
        );
        for f in &written {
            crate::say!("  {}", f.display());
        }
        if self.bless {
            bless(&root, &out).map_err(Failure::input)?;
        } else if self.check {
            check(&root, &out)?;
        }
        Ok(())
    }
}

fn progress_bar() -> ProgressBar {
    let bar = ProgressBar::new(1);
    bar.set_style(
        ProgressStyle::with_template("{msg:>40} [{bar:30}] {pos}/{len} ({elapsed})")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    bar
}

/// Where a report was made: the commit, the machine.
fn provenance() -> Provenance {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .current_dir(project_root())
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let dirty = git(&["status", "--porcelain"]).is_some_and(|s| !s.is_empty());
    Provenance {
        commit: git(&["rev-parse", "HEAD"]).map_or_else(
            || "unknown".into(),
            |c| {
                if dirty {
                    format!("{c} (with changes)")
                } else {
                    c
                }
            },
        ),
        platform: format!("{} {}", std::env::consts::OS, std::env::consts::ARCH),
        cores: std::thread::available_parallelism().map_or(0, |n| n.get()),
    }
}

fn write_outputs(out: &Path, run: &PaperRun, paper: &Scenario) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut files: Vec<(String, String)> = crate::figures::all(run, paper)?;
    files.push(("report.md".into(), crate::report::markdown(run)));
    let json =
        serde_json::to_string_pretty(&json!({ "provenance": run.config.provenance, "run": run }))?;
    files.push(("report.json".into(), json + "\n"));
    let mut written = Vec::new();
    for (name, text) in files {
        let path = out.join(name);
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
        written.push(path);
    }
    Ok(written)
}

/// The run without what differs between machines and commits.
fn comparable(report: &Value) -> Value {
    let mut run = report["run"].clone();
    if let Some(config) = run.get_mut("config").and_then(Value::as_object_mut) {
        config.remove("provenance");
    }
    run
}

fn bless(root: &Path, out: &Path) -> anyhow::Result<()> {
    let report: Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json"))?)?;
    let golden = root.join(GOLDEN);
    std::fs::create_dir_all(golden.parent().expect("a file in docs/golden"))?;
    // Compact: the golden report is compared, not read.
    std::fs::write(&golden, serde_json::to_string(&comparable(&report))? + "\n")?;
    std::fs::copy(out.join("figure4.svg"), root.join(FIGURE4))?;
    crate::say!("blessed {} and {}", golden.display(), FIGURE4);
    Ok(())
}

fn check(root: &Path, out: &Path) -> Result<(), Failure> {
    let read = |p: &Path| {
        std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))
    };
    let fresh: Value =
        serde_json::from_str(&read(&out.join("report.json")).map_err(Failure::input)?)
            .map_err(Failure::input)?;
    let golden: Value = serde_json::from_str(&read(&root.join(GOLDEN)).map_err(Failure::input)?)
        .map_err(|e| Failure::input(anyhow::anyhow!("{GOLDEN}: {e}")))?;
    let mut drift = Vec::new();
    diff("run", &comparable(&fresh), &golden, &mut drift);
    let figure_same = read(&out.join("figure4.svg")).ok() == read(&root.join(FIGURE4)).ok();
    if !figure_same {
        drift.push(format!("{FIGURE4} differs from the generated figure4.svg"));
    }
    if drift.is_empty() {
        crate::say!(
            "reproduce-paper --check: the report matches {GOLDEN} (numbers to {TOLERANCE:e} relative) and {FIGURE4} is current"
        );
        return Ok(());
    }
    let shown: Vec<&String> = drift.iter().take(25).collect();
    Err(Failure::negative(anyhow::anyhow!(
        "the fresh report drifted from {GOLDEN} in {} places (a claim's verdict among them shows as `verdict`):\n  {}\nIf the change is intended, run `cargo xtask reproduce-paper --bless` and commit the result.",
        drift.len(),
        shown
            .iter()
            .map(|s| s.as_str())
            .collect::<Vec<_>>()
            .join("\n  ")
    )))
}

/// Collects the places where `a` and `b` differ (numbers to [`TOLERANCE`]).
fn diff(at: &str, a: &Value, b: &Value, out: &mut Vec<String>) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (
                x.as_f64().unwrap_or(f64::NAN),
                y.as_f64().unwrap_or(f64::NAN),
            );
            if (x - y).abs() > TOLERANCE * x.abs().max(y.abs()).max(1e-300) {
                out.push(format!("{at}: {y} in the golden report, {x} now"));
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                diff(&format!("{at}[{i}]"), u, v, out);
            }
        }
        (Value::Object(x), Value::Object(y))
            if x.len() == y.len() && x.keys().all(|k| y.contains_key(k)) =>
        {
            for (k, u) in x {
                diff(&format!("{at}.{k}"), u, &y[k], out);
            }
        }
        _ if a == b => {}
        _ => out.push(format!(
            "{at}: {} in the golden report, {} now",
            short(b),
            short(a)
        )),
    }
}

fn short(v: &Value) -> String {
    let s = v.to_string();
    if s.len() > 80 {
        format!(
            "{}…",
            &s[..s.char_indices().take(80).last().map_or(0, |c| c.0)]
        )
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drift(a: Value, b: Value) -> Vec<String> {
        let mut out = Vec::new();
        diff("run", &a, &b, &mut out);
        out
    }

    #[test]
    fn numbers_compare_to_a_relative_tolerance() {
        assert!(drift(json!({"x": 1.0}), json!({"x": 1.0 + 1e-12})).is_empty());
        assert_eq!(drift(json!({"x": 1.0}), json!({"x": 1.0 + 1e-6})).len(), 1);
        assert!(drift(json!({"x": 0.0}), json!({"x": 0.0})).is_empty());
        assert_eq!(
            drift(json!([1, 2]), json!([1, 3])),
            ["run[1]: 3 in the golden report, 2 now"]
        );
    }

    #[test]
    fn verdicts_shapes_and_text_must_match_exactly() {
        let d = drift(
            json!({"claims": [{"verdict": "no"}]}),
            json!({"claims": [{"verdict": "yes"}]}),
        );
        assert_eq!(
            d,
            ["run.claims[0].verdict: \"yes\" in the golden report, \"no\" now"]
        );
        assert_eq!(drift(json!([1]), json!([1, 2])).len(), 1);
        assert_eq!(drift(json!({"a": 1}), json!({"b": 1})).len(), 1);
        assert_eq!(drift(json!("x"), json!("y")).len(), 1);
    }

    #[test]
    fn provenance_is_not_compared() {
        let a = json!({"run": {"config": {"provenance": {"commit": "a"}, "seeds": 1}}});
        let b = json!({"run": {"config": {"provenance": {"commit": "b"}, "seeds": 1}}});
        assert_eq!(comparable(&a), comparable(&b));
    }
}
