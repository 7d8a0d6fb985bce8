//! `cargo xtask reproduce-paper`: the paper's results, regenerated.
//!
//! Replays the embedded default scenario (`scenarios/paper.ron`, Figure 4's
//! experiment) and its naive twin (`scenarios/naive-loop.ron`, the bounds
//! off), measures the speed-up of learning with advice, and writes the
//! figures, `report.md` and `report.json` to the output folder.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use sculpt_advice::{Advice, StateId};
use sculpt_grid::Cell;
use sculpt_learn::{Counts, ExploreParams, LearnParams, Target, TaskLearner, explore};
use sculpt_scenario::{Phase, Replay, Scenario, Step};
use sculpt_topo::{Simulator, ViaPointId};
use serde_json::json;

use crate::check::project_root;
use crate::figures::{Bar, BarChart, LineChart, Mark, PathSeries, Series, WorldFigure};
use crate::{Failure, figures, flags};

const PAPER: &str = include_str!("../../scenarios/paper.ron");
const NAIVE: &str = include_str!("../../scenarios/naive-loop.ron");
const ADVERSARIAL: &str = include_str!("../../scenarios/adversarial.ron");

impl flags::ReproducePaper {
    pub(crate) fn run(self) -> Result<(), Failure> {
        let started = std::time::Instant::now();
        let out = self
            .out
            .unwrap_or_else(|| project_root().join("target/reproduce-paper"));
        let seeds = self.seeds.unwrap_or(20);
        if seeds == 0 {
            return Err(Failure::input(anyhow::anyhow!(
                "--seeds 0: at least one seed is needed"
            )));
        }
        std::fs::create_dir_all(&out)
            .map_err(|e| Failure::input(anyhow::anyhow!("cannot create {}: {e}", out.display())))?;
        let dir = project_root().join("scenarios");
        let paper = Scenario::parse(PAPER, &dir.join("paper.ron")).map_err(Failure::input)?;
        let naive = Scenario::parse(NAIVE, &dir.join("naive-loop.ron")).map_err(Failure::input)?;
        let adversarial =
            Scenario::parse(ADVERSARIAL, &dir.join("adversarial.ron")).map_err(Failure::input)?;
        if paper.task.goals.len() != 1 || advised_pairs(&paper).len() < 2 {
            return Err(Failure::input(anyhow::anyhow!(
                "scenarios/paper.ron must have one target via-point and the two pair advices of Figure 4"
            )));
        }
        let bounded = paper.replay().map_err(Failure::input)?;
        let incorrect = adversarial.replay().map_err(Failure::input)?;
        let unbounded = naive.replay().map_err(Failure::input)?;
        let speed = speedup(&paper, seeds).map_err(Failure::input)?;
        let replays = Replays {
            paper: (&paper, &bounded),
            naive: (&naive, &unbounded),
            adversarial: (&adversarial, &incorrect),
        };
        let written = write_outputs(&out, &replays, &speed, seeds)
            .map_err(|e| Failure::input(e.context(format!("writing to {}", out.display()))))?;
        println!(
            "reproduce-paper: {} files in {} ({:.1} s)",
            written.len(),
            out.display(),
            started.elapsed().as_secs_f64()
        );
        for f in written {
            println!("  {}", f.display());
        }
        Ok(())
    }
}

/// Where and from what a report was made: the commit (and whether the tree
/// had changes), the time, the machine, and the run's settings.
fn provenance(seeds: usize) -> serde_json::Value {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .current_dir(project_root())
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let seconds = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    json!({
        "commit": git(&["rev-parse", "HEAD"]).unwrap_or_else(|| "unknown".into()),
        "dirty": git(&["status", "--porcelain"]).map(|s| !s.is_empty()),
        "unix_time": seconds,
        "host": std::env::var("HOSTNAME").ok(),
        "cores": std::thread::available_parallelism().map_or(0, |n| n.get()),
        "os": std::env::consts::OS,
        "arch": std::env::consts::ARCH,
        "seeds": seeds,
        "faer_parallelism": "Par::Seq",
    })
}

/// Mean and standard deviation.
#[derive(Clone, Copy, Debug)]
struct Stat {
    mean: f64,
    sd: f64,
    n: usize,
}

fn stat(xs: &[f64]) -> Stat {
    let n = xs.len();
    let mean = xs.iter().sum::<f64>() / n.max(1) as f64;
    let var = if n > 1 {
        xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64
    } else {
        0.0
    };
    Stat {
        mean,
        sd: var.sqrt(),
        n,
    }
}

/// One condition of the speed-up experiment.
struct Condition {
    label: &'static str,
    advice: Vec<Advice>,
    /// Sweeps to settle on the final route, known P (deterministic).
    sweeps: usize,
    /// Controller executions until the greedy path settled on the
    /// condition's final route, P learnt, per seed; `Err(total)` when it
    /// never settled within the episodes (then at least `total`).
    executions: Vec<Result<u64, u64>>,
}

struct Speedup {
    conditions: Vec<Condition>,
    episodes: usize,
}

/// Sweeps (known P) and controller executions (P learnt from the length
/// decay model, ε-greedy exploration) until the greedy path from the start
/// settles on its final route, with no advice, with advice that agrees
/// with the optimal route (the pairs of path (a)), and with advice 1 (which
/// tunes the route to (b)).
fn speedup(s: &Scenario, seeds: usize) -> Result<Speedup, sculpt_scenario::ScenarioError> {
    let fail = |e: sculpt_learn::LearnError| sculpt_scenario::ScenarioError {
        file: s.path.clone(),
        line: 1,
        column: 1,
        message: e.to_string(),
        hint: String::new(),
    };
    let p = s.known_probabilities()?;
    let start = s.task.start;
    let plain_route = {
        let mut l =
            TaskLearner::new(&s.graph, s.task.clone(), s.params, s.model.clone()).map_err(fail)?;
        l.run(&p).map_err(fail)?;
        l.greedy_path(start).states
    };
    let agreeing: Vec<Advice> = plain_route
        .windows(2)
        .map(|w| Advice::Pair {
            state: w[0],
            target: w[1],
        })
        .collect();
    let tuning: Vec<Advice> = s
        .timeline
        .iter()
        .filter_map(|st| match st {
            Step::Advise(a) => Some(*a),
            _ => None,
        })
        .take(1)
        .collect();
    let plans = [
        ("no advice", Vec::new()),
        ("advice along path (a)", agreeing),
        ("advice 1 (tuning)", tuning),
    ];
    let episodes = 150;
    let bar = ProgressBar::new((plans.len() * seeds) as u64);
    bar.set_style(
        ProgressStyle::with_template("{msg:>24} [{bar:40}] {pos}/{len} runs ({elapsed})")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    let mut conditions = Vec::new();
    for (label, advice) in plans {
        bar.set_message(label);
        let mut known =
            TaskLearner::new(&s.graph, s.task.clone(), s.params, s.model.clone()).map_err(fail)?;
        for a in &advice {
            known.advise(a, &p).map_err(fail)?;
        }
        let (_, sweeps) = known.run_until_stable_path(&p).map_err(fail)?;
        let route = known.greedy_path(start).states;
        let mut executions = Vec::with_capacity(seeds);
        for seed in 0..seeds as u64 {
            let params = LearnParams { ..s.params };
            let mut l = TaskLearner::new(&s.graph, s.task.clone(), params, s.model.clone())
                .map_err(fail)?;
            let mut counts = Counts::new(&s.graph, 1.0, 1.0).map_err(fail)?;
            let prior = counts.probabilities(&s.graph);
            for a in &advice {
                l.advise(a, &prior).map_err(fail)?;
            }
            let mut sim = Simulator::new(&s.world, s.execution.clone(), 1000 + seed)
                .map_err(|e| fail(e.into()))?;
            let explore_params = ExploreParams {
                episodes,
                max_steps: 40,
                seed,
                ..ExploreParams::DEFAULT
            };
            let report = explore(
                &mut l,
                &mut sim,
                &mut counts,
                Target::States,
                &explore_params,
                Some(&route),
            )
            .map_err(fail)?;
            executions.push(report.executions_to_reference.ok_or(report.executions));
            bar.inc(1);
        }
        conditions.push(Condition {
            label,
            advice,
            sweeps,
            executions,
        });
    }
    bar.finish_and_clear();
    Ok(Speedup {
        conditions,
        episodes,
    })
}

fn cell_of(s: &Scenario, v: StateId) -> Cell {
    s.world.via_points()[v.get()].cell
}

/// The geometric cells of a greedy path (controller paths joined); a loop
/// closes back on its first state.
fn geometric(s: &Scenario, phase: &Phase) -> Vec<Cell> {
    let mut states = phase.greedy_path.clone();
    if let sculpt_learn::PathEnd::Loop(back) = phase.end {
        states.push(back);
    }
    let mut cells = Vec::new();
    for w in states.windows(2) {
        let edge = s
            .world
            .edge(ViaPointId(w[0].0), ViaPointId(w[1].0).action())
            .expect("greedy steps are applicable");
        let skip = usize::from(!cells.is_empty());
        cells.extend_from_slice(&edge.cells[skip..]);
    }
    cells
}

/// How a greedy path ended, in words.
fn ending(s: &Scenario, p: &Phase) -> String {
    match p.end {
        sculpt_learn::PathEnd::Goal => "reaches the target".into(),
        sculpt_learn::PathEnd::Loop(back) => format!("loops back to {}", s.state_name(back)),
        sculpt_learn::PathEnd::DeadEnd => "stops at a dead end".into(),
    }
}

fn phase<'r>(r: &'r Replay, label: &str) -> &'r Phase {
    r.phases
        .iter()
        .find(|p| p.label == label)
        .expect("the embedded scenarios have these phases")
}

fn advised_pairs(s: &Scenario) -> Vec<(StateId, StateId)> {
    s.timeline
        .iter()
        .filter_map(|st| match st {
            Step::Advise(Advice::Pair { state, target }) => Some((*state, *target)),
            _ => None,
        })
        .collect()
}

/// The scenario replays the report is made of: the paper's (bounded), its
/// naive twin (bounds off) and the adversarial one (incorrect advice).
struct Replays<'a> {
    paper: (&'a Scenario, &'a Replay),
    naive: (&'a Scenario, &'a Replay),
    adversarial: (&'a Scenario, &'a Replay),
}

fn write_outputs(
    out: &Path,
    replays: &Replays<'_>,
    speed: &Speedup,
    seeds: usize,
) -> anyhow::Result<Vec<PathBuf>> {
    let ((s, bounded), (naive_s, naive), (adv, adv_replay)) =
        (replays.paper, replays.naive, replays.adversarial);
    let mut written = Vec::new();
    let mut write = |name: &str, text: String| -> anyhow::Result<()> {
        let path = out.join(name);
        std::fs::write(&path, text)?;
        written.push(path);
        Ok(())
    };
    let (a, b, c) = (
        phase(bounded, "a"),
        phase(bounded, "b"),
        phase(bounded, "c"),
    );
    let loop_phase = phase(naive, "naive");
    let grid = s.world.grid();
    let tiling = s.world.tiling();
    let via: Vec<(String, Cell)> = s
        .world
        .via_points()
        .iter()
        .map(|v| (v.name.clone(), v.cell))
        .collect();
    let start = cell_of(s, s.task.start);
    let target = cell_of(s, s.task.goals[0]);
    let advised = advised_pairs(s);
    let marks: Vec<Mark<'_>> = advised
        .iter()
        .zip(["1", "2"])
        .map(|(&(from, to), label)| Mark {
            label,
            from: cell_of(s, from),
            to: cell_of(s, to),
        })
        .collect();

    // Figure 4: paths (a), (b), (c).
    let (pa, pb, pc) = (geometric(s, a), geometric(s, b), geometric(s, c));
    let paths = [
        PathSeries {
            label: "(a) no advice",
            cells: &pa,
            dashed: false,
        },
        PathSeries {
            label: "(b) after advice 1",
            cells: &pb,
            dashed: false,
        },
        PathSeries {
            label: "(c) after advice 2 (bounded)",
            cells: &pc,
            dashed: true,
        },
    ];
    let fig4 = WorldFigure {
        title: "Figure 4: paths taken with and without advice",
        grid,
        map_rows: tiling.map_rows(),
        map_cols: tiling.map_cols(),
        via_points: &via,
        start,
        target,
        paths: &paths,
        marks: &marks,
    };
    write("figure4.svg", figures::world_svg(&fig4)?)?;

    // Figure 3: the loop without the bounds.
    let pl = geometric(naive_s, loop_phase);
    let loop_paths = [PathSeries {
        label: "greedy path, bounds off (loops)",
        cells: &pl,
        dashed: false,
    }];
    let fig3 = WorldFigure {
        title: "Figure 3: advice 1 and 2 without the bounds form a loop",
        paths: &loop_paths,
        ..fig4
    };
    write("figure3.svg", figures::world_svg(&fig3)?)?;

    // Figures 5 and 6: r_v and Q of the advised pairs, sweep by sweep.
    let events = [(a.sweeps as f64, "advice 1"), (b.sweeps as f64, "advice 2")];
    let series_of =
        |value: fn(&sculpt_learn::HistoryRow) -> f64| -> Vec<(String, Vec<(f64, f64)>)> {
            advised
                .iter()
                .map(|&(from, to)| {
                    let k = s
                        .graph
                        .pair(from, to)
                        .expect("advised pairs are applicable");
                    let pts = bounded
                        .history
                        .iter()
                        .filter(|h| h.pair == k)
                        .map(|h| (h.sweep as f64, value(h)))
                        .collect();
                    (
                        format!("({}, a^{})", s.state_name(from), s.state_name(to)),
                        pts,
                    )
                })
                .collect()
        };
    for (file, title, y, value) in [
        (
            "figure5.svg",
            "Figure 5: user rewards of the advised pairs",
            "user reward r_v",
            (|h: &sculpt_learn::HistoryRow| h.user_reward) as fn(&sculpt_learn::HistoryRow) -> f64,
        ),
        (
            "figure6.svg",
            "Figure 6: Q-values of the advised pairs",
            "Q",
            |h: &sculpt_learn::HistoryRow| h.q,
        ),
    ] {
        let data = series_of(value);
        let series: Vec<Series<'_>> = data
            .iter()
            .map(|(l, p)| Series {
                label: l,
                points: p,
            })
            .collect();
        let chart = LineChart {
            title,
            x_label: "sweep",
            y_label: y,
            series: &series,
            events: &events,
        };
        write(file, figures::line_chart_svg(&chart)?)?;
    }

    // Speed-up.
    // Runs that never settled count with all their executions: a lower
    // bound (censored), so a condition that fails to settle cannot look fast.
    let exec_stats: Vec<(Stat, usize)> = speed
        .conditions
        .iter()
        .map(|c| {
            let all: Vec<f64> = c
                .executions
                .iter()
                .map(|r| match r {
                    Ok(x) | Err(x) => *x as f64,
                })
                .collect();
            (
                stat(&all),
                c.executions.iter().filter(|r| r.is_err()).count(),
            )
        })
        .collect();
    let sweep_bars: Vec<Bar<'_>> = speed
        .conditions
        .iter()
        .map(|c| Bar {
            label: c.label,
            mean: c.sweeps as f64,
            sd: 0.0,
        })
        .collect();
    let exec_bars: Vec<Bar<'_>> = speed
        .conditions
        .iter()
        .zip(&exec_stats)
        .map(|(c, (st, _))| Bar {
            label: c.label,
            mean: st.mean,
            sd: st.sd,
        })
        .collect();
    let groups = [
        ("sweeps to the final route (P known)", &sweep_bars[..]),
        ("controller executions (P learnt)", &exec_bars[..]),
    ];
    let chart = BarChart {
        title: "Learning speed with and without advice",
        y_label: "until the greedy path settles",
        groups: &groups,
    };
    write("speedup.svg", figures::bar_chart_svg(&chart)?)?;

    // Claims.
    let plain = &speed.conditions[0];
    let agree = &speed.conditions[1];
    let tune = &speed.conditions[2];
    let fewest = s
        .world
        .fewest_hops(ViaPointId(s.task.start.0), ViaPointId(s.task.goals[0].0))
        .map_or(0, |p| p.len());
    let mut claims: Vec<(String, bool, String)> = Vec::new();
    claims.push((
        "Without advice the agent takes the shortest path (a)".into(),
        a.reached_target() && a.greedy_path.len() == fewest,
        format!(
            "path (a) = {} ({} controller executions; the fewest possible is {})",
            s.names(&a.greedy_path),
            a.greedy_path.len() - 1,
            fewest - 1
        ),
    ));
    let (s1, t1) = advised[0];
    claims.push((
        "Advice 1 (s, a′) makes the agent take path (b) through it".into(),
        b.greedy_path.windows(2).any(|w| w == [s1, t1]) && b.reached_target(),
        format!("path (b) = {}", s.names(&b.greedy_path)),
    ));
    claims.push((
        "Advice 2 (t, a^s) would close a loop, but with the bounds the agent takes a loop-free path (c) and still reaches the target".into(),
        c.loop_free() && c.reached_target(),
        format!("path (c) = {} ({})", s.names(&c.greedy_path), ending(s, c)),
    ));
    claims.push((
        "Without the bounds the same advice forms the loop of Figure 3".into(),
        !loop_phase.loop_free(),
        format!(
            "greedy path = {} ({})",
            naive_s.names(&loop_phase.greedy_path),
            ending(naive_s, loop_phase)
        ),
    ));
    let within = bounded
        .verdicts
        .iter()
        .filter(|v| v.check.contains("bounds"))
        .all(|v| v.passed);
    claims.push((
        "The user rewards obey the bounds (the transforms f₁, f₂ enforce them)".into(),
        within,
        bounded
            .verdicts
            .iter()
            .filter(|v| v.check.contains("bounds"))
            .map(|v| format!("[{}] {}", v.phase, v.seen))
            .collect::<Vec<_>>()
            .join("; "),
    ));
    let (pe, ae, te) = (&exec_stats[0], &exec_stats[1], &exec_stats[2]);
    claims.push((
        "Advice speeds up learning: sweeps (P known)".into(),
        agree.sweeps < plain.sweeps,
        format!(
            "sweeps until the greedy path settles on the final route: {} without advice, {} with advice along path (a)",
            plain.sweeps, agree.sweeps
        ),
    ));
    claims.push((
        "Advice speeds up learning: controller executions (P learnt)".into(),
        ae.0.mean < pe.0.mean && ae.1 <= pe.1,
        format!(
            "{} seeds, {} episodes each: {:.1} ± {:.1} executions without advice, {:.1} ± {:.1} with advice along path (a) (runs that never settled, counted with all their executions: {} and {})",
            seeds, speed.episodes, pe.0.mean, pe.0.sd, ae.0.mean, ae.0.sd, pe.1, ae.1
        ),
    ));
    claims.push((
        "Advice meant only to tune the path may cost time".into(),
        tune.sweeps > plain.sweeps || te.0.mean > pe.0.mean,
        format!(
            "advice 1: {} sweeps to its route (b) against {} to (a) without advice; executions {:.1} ± {:.1} against {:.1} ± {:.1} (never settled: {} and {})",
            tune.sweeps, plain.sweeps, te.0.mean, te.0.sd, pe.0.mean, pe.0.sd, te.1, pe.1
        ),
    ));
    {
        let before = phase(adv_replay, "a");
        let after = phase(adv_replay, "advised");
        let advised: Vec<(StateId, StateId)> = advised_pairs(adv);
        let worst = after
            .pairs
            .iter()
            .filter(|p| advised.contains(&(p.from, p.to)))
            .map(|p| p.user_reward / p.q.abs().max(1e-12))
            .fold(0.0, f64::max);
        claims.push((
            "Incorrect advice cannot change the task: the target is still reached and the advice is ignored".into(),
            after.reached_target() && after.loop_free() && after.greedy_path == before.greedy_path,
            format!(
                "advice into the dead end and backwards (adversarial.ron): path {} before, {} after; the advised pairs' user rewards settle at no more than {:.1}% of their Q (the bound allows < {:.0}%): they do not fade to 0, they stay too small to matter",
                adv.names(&before.greedy_path),
                adv.names(&after.greedy_path),
                100.0 * worst,
                100.0 * (1.0 - adv.params.gamma),
            ),
        ));
    }

    // report.md
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Reproducing \"Learning from Reinforcement and Advice Using Composite Reward Functions\"\n"
    );
    let _ = writeln!(
        md,
        "Scenario `scenarios/paper.ron` (the Figure-2 world: four 50×50 maps, {} via-points, {} state-action pairs), γ = {}, α_v = {}, P(t | s, a^t) = 0.995^length, R = {}. Generated by `cargo xtask reproduce-paper` ({} seeds).\n",
        s.world.via_point_count(),
        s.graph.pair_count(),
        s.params.gamma,
        s.params.alpha_v,
        s.task.final_reward,
        seeds
    );
    let prov = provenance(seeds);
    let _ = writeln!(
        md,
        "Commit `{}`{}, {} {} with {} cores; faer `Par::Seq`. The same commit and seeds give the same numbers on the same platform.\n",
        prov["commit"].as_str().unwrap_or("unknown"),
        if prov["dirty"] == true {
            " (with uncommitted changes)"
        } else {
            ""
        },
        std::env::consts::OS,
        std::env::consts::ARCH,
        prov["cores"]
    );
    let _ = writeln!(
        md,
        "## Claims\n\n| claim | holds | measured |\n|---|---|---|"
    );
    for (claim, holds, seen) in &claims {
        let _ = writeln!(
            md,
            "| {claim} | {} | {} |",
            if *holds { "yes" } else { "**no**" },
            seen.replace('|', "\\|")
        );
    }
    let _ = writeln!(
        md,
        "\n## Phases\n\n| phase | bounded | advice so far | sweeps | greedy path | loop-free | reaches target |\n|---|---|---|---|---|---|---|"
    );
    for (sc, p) in [(s, a), (s, b), (s, c), (naive_s, loop_phase)] {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} |",
            p.label,
            p.bounded,
            if p.advice.is_empty() {
                "none".into()
            } else {
                p.advice.join("; ")
            },
            p.sweeps,
            sc.names(&p.greedy_path),
            p.loop_free(),
            p.reached_target()
        );
    }
    let _ = writeln!(
        md,
        "\n## Speed-up\n\n| condition | sweeps to final route (P known) | controller executions (P learnt), mean ± sd | runs that never settled |\n|---|---|---|---|"
    );
    for (cnd, (st, never)) in speed.conditions.iter().zip(&exec_stats) {
        let _ = writeln!(
            md,
            "| {} | {} | {:.1} ± {:.1} (n = {}) | {} |",
            cnd.label, cnd.sweeps, st.mean, st.sd, st.n, never
        );
    }
    let _ = writeln!(
        md,
        "\nWith P known the learner is deterministic, so the sweep counts have no spread. With P learnt, each seed explores {} ε-greedy episodes (ε = 0.2) from the start with a uniform prior; the count is the controller executions after which the greedy path from the start equalled the condition's final route and never changed again.",
        speed.episodes
    );
    let _ = writeln!(
        md,
        "\n## Figures\n\n- [Figure 3](figure3.svg): the loop without the bounds\n- [Figure 4](figure4.svg): paths (a), (b), (c) and the advised pairs 1 and 2\n- [Figure 5](figure5.svg): user rewards of the advised pairs, sweep by sweep\n- [Figure 6](figure6.svg): Q of the advised pairs, sweep by sweep\n- [Speed-up](speedup.svg)\n- [report.json](report.json): every phase's tables, for independent checking"
    );
    write("report.md", md)?;

    // report.json
    let mut doc = s.to_json(bounded);
    let naive_json = naive_s.to_json(naive);
    if let (Some(phases), Some(extra)) = (
        doc["phases"].as_array_mut(),
        naive_json["phases"].as_array(),
    ) {
        phases.extend(extra.iter().filter(|p| p["label"] == "naive").cloned());
    }
    doc["speedup"] = json!({
        "seeds": seeds,
        "episodes": speed.episodes,
        "conditions": speed.conditions.iter().zip(&exec_stats).map(|(c, (st, never))| json!({
            "label": c.label,
            "advice": c.advice.iter().map(|a| s.describe(a)).collect::<Vec<_>>(),
            "sweeps_to_final_route": c.sweeps,
            "executions": c.executions,
            "executions_mean": st.mean,
            "executions_sd": st.sd,
            "never_settled": never,
        })).collect::<Vec<_>>(),
    });
    doc["provenance"] = prov;
    doc["claims"] = json!(
        claims
            .iter()
            .map(|(c, h, m)| json!({"claim": c, "holds": h, "measured": m}))
            .collect::<Vec<_>>()
    );
    write("report.json", serde_json::to_string_pretty(&doc)? + "\n")?;
    Ok(written)
}
