//! `cargo xtask bench-compare`: sculpt's workloads beside the peers a user
//! would otherwise pick, in one run, as one table (docs/performance.md).
//!
//! The sculpt side is criterion (`xtask/benches/compare.rs`), each workload
//! in a process of its own so that its peak memory is its own; the peers
//! (`xtask/peers/peers.py`: scipy, pyamg, numpy, pinned in
//! `xtask/peers/requirements.txt`) run in a venv under `target/` on the
//! inputs the sculpt side wrote. Absolute times are comparable only within
//! one run; the ratios are the figures. Without Python the table has
//! sculpt's side alone, and says why.

use std::path::Path;
use std::process::Command;

use anyhow::{Context, anyhow};
use serde_json::Value;

use crate::{Failure, flags, say};

/// A workload of the table: its id, what it is, the goal in words.
struct Workload {
    id: &'static str,
    what: &'static str,
    goal: Goal,
}

/// What a workload must reach.
#[derive(Clone, Copy)]
enum Goal {
    /// The peer's median over sculpt's, at least this.
    Ratio(f64),
    /// sculpt's median at most this many seconds, and its peak memory at
    /// most this many bytes (if given).
    Within { seconds: f64, bytes: Option<f64> },
}

const WORKLOADS: [Workload; 5] = [
    Workload {
        id: "H1",
        what: "50×50 map: analysis, factorization, 10 goal fields (peer: scipy splu + 10 solves)",
        goal: Goal::Ratio(10.0),
    },
    Workload {
        id: "H2",
        what: "1000×1000 free map, one field, componentwise accurate (peer: pyamg Ruge–Stüben to 1e-10)",
        goal: Goal::Ratio(3.0),
    },
    Workload {
        id: "Q1",
        what: "one synchronous sweep, 10⁶ states × 4 actions (peer: numpy, vectorised)",
        goal: Goal::Ratio(10.0),
    },
    Workload {
        id: "W1",
        what: "warehouse-shaped 1006×1674 map to a world, automatic linkage",
        goal: Goal::Within {
            seconds: 0.3,
            bytes: None,
        },
    },
    Workload {
        id: "W2",
        what: "5000×5000 rooms map to a world, automatic linkage",
        goal: Goal::Within {
            seconds: 5.0,
            bytes: Some(2e9),
        },
    },
];

/// Where the browser test writes the paper world's latencies.
const LATENCY_FILE: &str = "target/advisor-latency/paper.json";

/// A1's goal: click to drawn frame, in milliseconds.
const A1_GOAL_MS: f64 = 16.0;

impl flags::BenchCompare {
    pub(crate) fn run(self) -> Result<(), Failure> {
        let root = crate::check::project_root();
        let dir = root.join("target/bench-compare");
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("create {}", dir.display()))
            .map_err(Failure::input)?;
        let _ = std::fs::remove_file(dir.join("sculpt-side.json"));
        let _ = std::fs::remove_file(dir.join("peers.json"));
        say!("bench-compare: building the benchmark (cargo bench --workspace --bench compare)");
        cargo_bench(&root, &dir, None, self.quick, true).map_err(Failure::input)?;
        for w in &WORKLOADS {
            say!("bench-compare: {} — {}", w.id, w.what);
            cargo_bench(&root, &dir, Some(w.id), self.quick, false).map_err(Failure::input)?;
        }
        let peers = if self.no_peers {
            Err("not run (--no-peers)".to_string())
        } else {
            run_peers(&root, &dir, self.quick)
        };
        let a1 = if self.no_browser {
            // The latencies of the browser test's last run, if there is one.
            read_json(&root.join(LATENCY_FILE)).map_err(|_| {
                format!("not run (--no-browser), and no {LATENCY_FILE} from an earlier run")
            })
        } else {
            run_browser(&root)
        };
        let side = read_json(&dir.join("sculpt-side.json")).map_err(Failure::input)?;
        let table = table(&dir, &side, &peers, &a1, self.quick);
        say!("\n{table}");
        std::fs::write(dir.join("table.md"), &table)
            .with_context(|| format!("write {}", dir.join("table.md").display()))
            .map_err(Failure::input)?;
        say!("written: {}", dir.join("table.md").display());
        Ok(())
    }
}

/// `cargo bench --workspace --bench compare`, for one workload (or, with
/// `build_only`, only compiling it, its output shown). `--workspace`, not
/// `-p xtask`: the features of the dependencies are then unified as in
/// `cargo bench --workspace`, so a workspace that has built its benches
/// (CI's "benches compile" step) does not build faer and the rest again.
fn cargo_bench(
    root: &Path,
    dir: &Path,
    only: Option<&str>,
    quick: bool,
    build_only: bool,
) -> anyhow::Result<()> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(root)
        .args(["bench", "-q", "--workspace", "--bench", "compare"])
        .env("SCULPT_BENCH_DIR", dir)
        .env("CRITERION_HOME", dir.join("criterion"));
    if build_only {
        cmd.arg("--no-run");
    } else {
        cmd.arg("--");
        if quick {
            cmd.arg("--quick");
            cmd.env("SCULPT_BENCH_QUICK", "1");
        }
        cmd.env("SCULPT_BENCH_ONLY", only.unwrap_or_default());
    }
    let status = cmd.status().context("run cargo bench")?;
    if !status.success() {
        return Err(anyhow!(
            "cargo bench --workspace --bench compare failed ({status})"
        ));
    }
    Ok(())
}

/// Installs the pinned peers into `target/bench-venv` (once) and runs them;
/// `Err` says why there is no peer column.
fn run_peers(root: &Path, dir: &Path, quick: bool) -> Result<Value, String> {
    let python = std::env::var("SCULPT_PYTHON").unwrap_or_else(|_| "python3".into());
    let venv = root.join("target/bench-venv");
    let venv_python = venv.join("bin/python");
    let requirements = root.join("xtask/peers/requirements.txt");
    let stamp = venv.join("requirements.txt");
    let wanted = std::fs::read_to_string(&requirements).map_err(|e| format!("{e}"))?;
    if std::fs::read_to_string(&stamp).ok().as_deref() != Some(wanted.as_str()) {
        say!(
            "bench-compare: installing the peers into {} ({})",
            venv.display(),
            requirements.display()
        );
        let made = Command::new(&python)
            .args(["-m", "venv"])
            .arg(&venv)
            .status()
            .map_err(|e| {
                format!("no Python ({python}: {e}); set SCULPT_PYTHON to a python3 with venv")
            })?;
        if !made.success() {
            return Err(format!("`{python} -m venv` failed ({made})"));
        }
        let pip = Command::new(&venv_python)
            .args(["-m", "pip", "install", "-q", "-r"])
            .arg(&requirements)
            .status()
            .map_err(|e| format!("pip: {e}"))?;
        if !pip.success() {
            return Err(format!(
                "pip install -r {} failed ({pip})",
                requirements.display()
            ));
        }
        std::fs::write(&stamp, &wanted).map_err(|e| format!("{e}"))?;
    }
    say!("bench-compare: the peers (xtask/peers/peers.py)");
    let repeat = if quick { "3" } else { "10" };
    let ran = Command::new(&venv_python)
        .arg(root.join("xtask/peers/peers.py"))
        .arg(dir)
        .args(["--repeat", repeat])
        .status()
        .map_err(|e| format!("peers.py: {e}"))?;
    if !ran.success() {
        return Err(format!("peers.py failed ({ran})"));
    }
    read_json(&dir.join("peers.json")).map_err(|e| format!("{e:#}"))
}

/// Runs the browser test (headless Chromium) and reads the latencies it
/// wrote; `Err` says why there are none.
fn run_browser(root: &Path) -> Result<Value, String> {
    let chromium = ["/usr/bin/chromium", "/usr/bin/chromedriver"];
    if let Some(missing) = chromium.iter().find(|p| !Path::new(p).exists()) {
        return Err(format!(
            "not measured: {missing} is missing (Debian's chromium and chromium-driver)"
        ));
    }
    let file = root.join(LATENCY_FILE);
    let _ = std::fs::remove_file(&file);
    say!("bench-compare: A1 — the browser test (cargo test -p sculpt-advisor --test browser)");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    // Its output (every gesture, screenshots) is shown only if it fails.
    let out = Command::new(cargo)
        .current_dir(root)
        .args(["test", "-q", "-p", "sculpt-advisor", "--test", "browser"])
        .env("CI", "true")
        .output()
        .map_err(|e| format!("cargo test: {e}"))?;
    if !out.status.success() {
        eprintln!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        return Err(format!("the browser test failed ({})", out.status));
    }
    read_json(&file).map_err(|e| format!("{e:#}"))
}

fn read_json(path: &Path) -> anyhow::Result<Value> {
    let text = std::fs::read_to_string(path).with_context(|| format!("read {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("parse {}", path.display()))
}

/// criterion's median of `compare/ID` and its 95 % interval, in seconds.
fn criterion_median(dir: &Path, id: &str) -> Option<(f64, f64, f64)> {
    let file = dir
        .join("criterion/compare")
        .join(id)
        .join("new/estimates.json");
    let v = read_json(&file).ok()?;
    let m = &v["median"];
    let ns = |x: &Value| x.as_f64().map(|n| n * 1e-9);
    Some((
        ns(&m["point_estimate"])?,
        ns(&m["confidence_interval"]["lower_bound"])?,
        ns(&m["confidence_interval"]["upper_bound"])?,
    ))
}

/// A time in the unit that suits it.
fn time(s: f64) -> String {
    if s >= 1.0 {
        format!("{s:.2} s")
    } else if s >= 1e-3 {
        format!("{:.2} ms", s * 1e3)
    } else {
        format!("{:.1} µs", s * 1e6)
    }
}

/// The table and its notes, in Markdown.
fn table(
    dir: &Path,
    side: &Value,
    peers: &Result<Value, String>,
    a1: &Result<Value, String>,
    quick: bool,
) -> String {
    let mut rows = vec![
        "| workload | sculpt (criterion median [95 % CI]) | peer (median [IQR] of runs) | ratio | goal | met |".to_string(),
        "|---|---|---|---|---|---|".to_string(),
    ];
    let mut notes = Vec::new();
    let peer_of = |id: &str| {
        peers
            .as_ref()
            .ok()
            .and_then(|p| p.get(id))
            .filter(|p| p["median_s"].is_number())
    };
    for w in &WORKLOADS {
        let Some(ours) = criterion_median(dir, w.id) else {
            rows.push(format!("| {} | not measured | | | | |", w.id));
            continue;
        };
        rows.push(match w.goal {
            Goal::Ratio(goal) => ratio_row(w.id, ours, peer_of(w.id), goal),
            Goal::Within { seconds, bytes } => within_row(w.id, ours, &side[w.id], seconds, bytes),
        });
        if let Some(check) = peer_of(w.id).and_then(|p| p["check"].as_str()) {
            notes.push(format!("{} peer: {check}", w.id));
        }
        notes.push(format!(
            "{}: {}; {}",
            w.id,
            w.what,
            describe(w.id, &side[w.id])
        ));
    }
    if let Some(ours) = criterion_median(dir, "H1 shared analysis") {
        let row = ratio_row(
            "H1, analysis shared (maps of one shape)",
            ours,
            peer_of("H1"),
            f64::NAN,
        );
        rows.push(row);
    }
    rows.push(a1_row(a1));
    notes.extend(breakdown(dir, side));
    if let Ok(rows) = a1 {
        notes.push("A1: advice → redrawn route on the paper world, from the page's own timestamps (target/advisor-latency/paper.json)".into());
        notes.extend(a1_splits(rows));
    }
    match peers {
        Ok(p) => notes.push(format!("peers: {}", p["versions"])),
        Err(why) => notes.push(format!("peers: {why}; the table has sculpt's side alone")),
    }
    if quick {
        notes.push("--quick: criterion's quick mode, 3 peer runs, W2 on a 2000×2000 map: a smoke run, not figures".into());
    }
    notes.push(
        "absolute times are comparable only within one run; the ratios are the figures".into(),
    );
    let notes: Vec<String> = notes.into_iter().map(|n| format!("- {n}")).collect();
    format!("{}\n\n{}\n", rows.join("\n"), notes.join("\n"))
}

/// Where H1's and Q1's time goes, from their breakdown benchmarks.
fn breakdown(dir: &Path, side: &Value) -> Vec<String> {
    let m = |id: &str| criterion_median(dir, id).map(|(m, _, _)| m);
    let mut out = Vec::new();
    if let (Some(a), Some(f), Some(s), Some(all)) = (
        m("H1 analysis"),
        m("H1 factorization"),
        m("H1 fields"),
        m("H1"),
    ) {
        out.push(format!(
            "H1 breakdown: symbolic analysis {}, numeric factorization {}, 10 fields {} (sum {} against {} in one)",
            time(a),
            time(f),
            time(s),
            time(a + f + s),
            time(all)
        ));
        let flops = side["H1"]["factor_flops"].as_f64().unwrap_or(f64::NAN);
        let dense = side["H1"]["dense_flops_per_s"].as_f64().unwrap_or(f64::NAN);
        out.push(format!(
            "H1 factorization: {:.2} Mflop in {} is {:.2} Gflop/s, {:.0} % of this core's dense rate ({:.1} Gflop/s, a 256×256 product)",
            flops / 1e6,
            time(f),
            flops / f / 1e9,
            100.0 * flops / f / dense,
            dense / 1e9
        ));
    }
    let h2 = &side["H2 breakdown"];
    if let Some(f) = h2["factorization_s"].as_f64() {
        let num = |k: &str| h2[k].as_f64().unwrap_or(f64::NAN);
        let (flops, dense) = (num("factor_flops"), num("dense_flops_per_s"));
        out.push(format!(
            "H2 breakdown (median of 3 runs each): as one factorization, symbolic analysis {}, numeric factorization {} ({:.1} Gflop, {:.1} Gflop/s, \
             {:.0} % of this core's dense rate; at the full rate it would take {}), one field {}; \
             faer's factorization with Par::rayon(2) {} (it parallelises inside each supernode, not across them); \
             in two halves at once (what H2 measures), analysis and factorization {}, one field {}",
            time(num("analysis_s")),
            time(f),
            flops / 1e9,
            flops / f / 1e9,
            100.0 * flops / f / dense,
            time(flops / dense),
            time(num("field_s")),
            time(num("factorization_rayon2_s")),
            time(num("split_s")),
            time(num("split_field_s")),
        ));
    }
    for id in ["W1", "W2"] {
        let w = &side[id];
        if let Some(fields) = w["field_bytes"].as_f64() {
            let mb = |k: &str| w[k].as_f64().unwrap_or(f64::NAN) / 1e6;
            out.push(format!(
                "{id} memory: the world keeps {} fields, {:.0} MB of ψ; the controllers' paths {:.0} MB; the grids {:.0} MB; peak resident {:.0} MB",
                w["field_count"],
                fields / 1e6,
                mb("path_bytes"),
                mb("grid_bytes"),
                mb("peak_resident_bytes"),
            ));
        }
    }
    if let (Some(floor), Some(q1)) = (m("Q1 streaming floor"), m("Q1")) {
        out.push(format!(
            "Q1 breakdown: streaming the sweep's bytes without the random gather takes {} ({:.0} % of the sweep); the rest, {}, is the gather of w at random successors",
            time(floor),
            100.0 * floor / q1,
            time((q1 - floor).max(0.0))
        ));
    }
    if let (Some(gather), Some(q1)) = (m("Q1 gather floor"), m("Q1")) {
        out.push(format!(
            "Q1 gather: the random reads of w alone (one per pair, nothing else) take {} ({:.0} % of the sweep)",
            time(gather),
            100.0 * gather / q1,
        ));
    }
    out
}

/// A criterion median with its interval.
fn interval((m, lo, hi): (f64, f64, f64)) -> String {
    format!("{} [{}–{}]", time(m), time(lo), time(hi))
}

/// A row against a peer: the peer's median over sculpt's, against `goal`
/// (NaN: no goal, for information).
fn ratio_row(id: &str, ours: (f64, f64, f64), peer: Option<&Value>, goal: f64) -> String {
    let goal_text = if goal.is_nan() {
        "—".to_string()
    } else {
        format!("≥ {goal}×")
    };
    let Some(p) = peer else {
        return format!("| {id} | {} | — | — | {goal_text} | — |", interval(ours));
    };
    let secs = |k: &str| p[k].as_f64().unwrap_or(f64::NAN);
    let ratio = secs("median_s") / ours.0;
    let theirs = format!(
        "{} [{}–{}], {} runs",
        time(secs("median_s")),
        time(secs("q1_s")),
        time(secs("q3_s")),
        p["runs"]
    );
    let met = match () {
        _ if goal.is_nan() => "—",
        _ if ratio >= goal => "yes",
        _ => "no",
    };
    format!(
        "| {id} | {} | {theirs} | {ratio:.1}× | {goal_text} | {met} |",
        interval(ours)
    )
}

/// A row held to a time (and memory) of its own.
fn within_row(
    id: &str,
    ours: (f64, f64, f64),
    side: &Value,
    seconds: f64,
    bytes: Option<f64>,
) -> String {
    let peak = side["peak_resident_bytes"].as_f64();
    let memory = peak
        .map(|b| format!(", peak {:.0} MB", b / 1e6))
        .unwrap_or_default();
    let met_mem = match (bytes, peak) {
        (Some(limit), Some(b)) => b <= limit,
        (Some(_), None) => false,
        (None, _) => true,
    };
    let goal = match bytes {
        Some(b) => format!("≤ {seconds} s, ≤ {:.0} GB", b / 1e9),
        None => format!("≤ {seconds} s"),
    };
    let met = if ours.0 <= seconds && met_mem {
        "yes"
    } else {
        "no"
    };
    format!(
        "| {id} | {}{memory} | — | — | {goal} | {met} |",
        interval(ours)
    )
}

/// A1's row, from the browser test's latencies of the two advice drags,
/// with the page's redraw's share of each.
fn a1_row(a1: &Result<Value, String>) -> String {
    let rows = match a1 {
        Ok(rows) => rows,
        Err(why) => return format!("| A1 | {why} | — | — | ≤ {A1_GOAL_MS} ms | — |"),
    };
    let advice: Vec<(f64, f64)> = rows
        .as_array()
        .into_iter()
        .flatten()
        .filter(|r| r["gesture"].as_str().is_some_and(|g| g.contains("advice")))
        .filter_map(|r| {
            Some((
                r["latency_ms"].as_f64()?,
                r["draw_ms"].as_f64().unwrap_or(f64::NAN),
            ))
        })
        .collect();
    let worst = advice.iter().map(|a| a.0).fold(0.0, f64::max);
    let list: Vec<String> = advice
        .iter()
        .map(|(ms, draw)| format!("{ms:.1} ms (redraw {draw:.1})"))
        .collect();
    let met = if !advice.is_empty() && worst <= A1_GOAL_MS {
        "yes"
    } else {
        "no"
    };
    format!(
        "| A1 | advice 1, 2: {} (headless Chromium, one run) | — | — | ≤ {A1_GOAL_MS} ms | {met} |",
        list.join(", ")
    )
}

/// Where each advice gesture's latency went, as the page split it
/// (`split` in the browser test's rows; none for rows without it): the
/// real drags, the same drags dispatched by the page's own script, the
/// same requests from the page with no gesture, and from a plain HTTP
/// client.
fn a1_splits(rows: &Value) -> Vec<String> {
    let ms = |v: &Value, k: &str| v[k].as_f64().map_or("?".to_string(), |x| format!("{x:.1}"));
    let named = |prefix: &'static str| {
        rows.as_array()
            .into_iter()
            .flatten()
            .filter(move |r| r["gesture"].as_str().is_some_and(|g| g.starts_with(prefix)))
    };
    let split = |r: &Value| {
        let s = &r["split"];
        format!(
            "A1 split, {}: {} ms in all; gesture to request {} ms, server {} ms, the server's answer to its headers on the page {} ms, \
             gesture to the snapshot on the page {} ms (from the {}), parse {} ms, wait {} ms, redraw {} ms",
            r["gesture"].as_str().unwrap_or("?"),
            ms(r, "latency_ms"),
            ms(s, "send"),
            ms(s, "server"),
            ms(s, "answer"),
            ms(s, "arrive"),
            match s["source"].as_str() {
                Some("event") => "event stream",
                Some("response") => "response",
                _ => "?",
            },
            ms(s, "parse"),
            ms(s, "wait"),
            ms(s, "draw"),
        )
    };
    let with_split = |r: &&Value| r["split"]["source"].is_string();
    let drags = rows
        .as_array()
        .into_iter()
        .flatten()
        .filter(|r| r["gesture"].as_str().is_some_and(|g| g.contains("advice")))
        .filter(with_split)
        .map(split);
    let dispatched = named("dispatched in the page")
        .filter(with_split)
        .map(split);
    let no_gesture = named("in the page, no gesture").map(|r| {
        format!(
            "A1 {}: the answer's headers after {} ms (server {} ms, the server's answer to its headers {} ms)",
            r["gesture"].as_str().unwrap_or("?"),
            ms(r, "latency_ms"),
            ms(&r["split"], "server"),
            ms(&r["split"], "answer"),
        )
    });
    let outside = named("outside the browser").map(|r| {
        format!(
            "A1 {}: the snapshot's event after {} ms, the whole response after {} ms (a plain HTTP client on the same server)",
            r["gesture"].as_str().unwrap_or("?"),
            ms(r, "latency_ms"),
            ms(r, "request_ms"),
        )
    });
    drags
        .chain(dispatched)
        .chain(no_gesture)
        .chain(outside)
        .collect()
}

/// The side measurements of a workload, in words.
fn describe(id: &str, v: &Value) -> String {
    match id {
        "H1" => format!(
            "{} cells, {} factor entries, componentwise residual {:.1e}",
            v["cells"],
            v["factor_entries"],
            v["componentwise_residual"].as_f64().unwrap_or(f64::NAN)
        ),
        "H2" => format!(
            "componentwise residual {:.1e}, smallest ψ {:.1e}",
            v["componentwise_residual"].as_f64().unwrap_or(f64::NAN),
            v["smallest_psi"].as_f64().unwrap_or(f64::NAN)
        ),
        "Q1" => format!(
            "{} states, {} pairs, learner tables {:.1} MB",
            v["states"],
            v["pairs"],
            v["table_bytes"].as_f64().unwrap_or(f64::NAN) / 1e6
        ),
        _ => format!(
            "{} ({} maps, {} via-points, {} controllers)",
            v["label"].as_str().unwrap_or(""),
            v["maps"],
            v["via_points"],
            v["controllers"]
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// A criterion result of `id` with median `ms` (interval ±10 %).
    fn estimate(dir: &Path, id: &str, ms: f64) {
        let d = dir.join("criterion/compare").join(id).join("new");
        std::fs::create_dir_all(&d).unwrap();
        let ns = ms * 1e6;
        let v = json!({"median": {"point_estimate": ns,
            "confidence_interval": {"lower_bound": 0.9 * ns, "upper_bound": 1.1 * ns}}});
        std::fs::write(d.join("estimates.json"), v.to_string()).unwrap();
    }

    fn peer(ms: f64) -> Value {
        json!({"median_s": ms * 1e-3, "q1_s": ms * 0.9e-3, "q3_s": ms * 1.1e-3, "runs": 7, "check": "checked"})
    }

    #[test]
    fn the_table_divides_the_peers_median_by_sculpts_and_holds_it_to_the_goal() {
        let dir = std::env::temp_dir().join(format!("sculpt-bench-table-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        estimate(&dir, "H1", 0.5);
        estimate(&dir, "H2", 1000.0);
        estimate(&dir, "Q1", 10.0);
        estimate(&dir, "W1", 301.0);
        estimate(&dir, "W2", 4000.0);
        estimate(&dir, "H1 analysis", 0.1);
        estimate(&dir, "H1 factorization", 0.2);
        estimate(&dir, "H1 fields", 0.25);
        estimate(&dir, "Q1 streaming floor", 6.0);
        estimate(&dir, "Q1 gather floor", 5.0);
        let side = json!({
            "W1": {"peak_resident_bytes": 1e8, "label": "w", "maps": 1, "via_points": 2, "controllers": 3},
            "W2": {"peak_resident_bytes": 2.1e9, "label": "r", "maps": 1, "via_points": 2, "controllers": 3,
                   "field_count": 7, "field_bytes": 1.5e9, "path_bytes": 2.5e8, "grid_bytes": 4e7},
            "H2 breakdown": {"analysis_s": 0.25, "factorization_s": 2.0, "factorization_rayon2_s": 2.5,
                             "field_s": 0.125, "factor_flops": 4e10, "dense_flops_per_s": 4e10,
                             "split_s": 1.125, "split_field_s": 0.0625},
        });
        // H1: 5 ms / 0.5 ms = 10×, just at its goal; H2: 2.9 s / 1 s
        // below 3×; Q1 120 ms / 10 ms = 12×.
        let peers =
            Ok(json!({"H1": peer(5.0), "H2": peer(2900.0), "Q1": peer(120.0), "versions": {}}));
        let a1 = Ok(
            json!([{"gesture": "drag a → b (advice 1)", "latency_ms": 15.0, "draw_ms": 4.0,
                    "split": {"source": "event", "send": 1.0, "server": 0.5, "answer": 9.0,
                              "arrive": 10.5, "parse": 0.25, "wait": 0.0, "draw": 4.0}},
                            {"gesture": "Undo button", "latency_ms": 99.0},
                            {"gesture": "outside the browser: pair a → b (1)", "latency_ms": 1.25, "request_ms": 2.0,
                             "split": {"bytes": 10}},
                            {"gesture": "drag b → c (advice 2)", "latency_ms": 16.5},
                            {"gesture": "dispatched in the page: pair a → b (1)", "latency_ms": 7.0,
                             "split": {"source": "response", "send": 0.5, "server": 0.5, "answer": 1.5,
                                       "arrive": 3.0, "parse": 0.25, "wait": 0.0, "draw": 3.5}},
                            {"gesture": "in the page, no gesture: pair a → b (1)", "latency_ms": 2.5,
                             "request_ms": 2.75, "split": {"server": 0.75, "answer": 1.25}}]),
        );
        let t = table(&dir, &side, &peers, &a1, false);
        let row = |id: &str| {
            t.lines()
                .find(|l| l.starts_with(&format!("| {id} |")))
                .unwrap_or_else(|| panic!("no row {id} in\n{t}"))
                .to_string()
        };
        assert!(
            row("H1").ends_with("| 10.0× | ≥ 10× | yes |"),
            "{}",
            row("H1")
        );
        assert!(
            row("H1").contains("500.0 µs [450.0 µs–550.0 µs]"),
            "{}",
            row("H1")
        );
        assert!(row("H2").ends_with("| 2.9× | ≥ 3× | no |"), "{}", row("H2"));
        assert!(
            row("Q1").ends_with("| 12.0× | ≥ 10× | yes |"),
            "{}",
            row("Q1")
        );
        // W1 is 1 ms over its 0.3 s; W2 is in time but over 2 GB.
        assert!(row("W1").ends_with("| ≤ 0.3 s | no |"), "{}", row("W1"));
        assert!(
            row("W2").contains("peak 2100 MB") && row("W2").ends_with("| no |"),
            "{}",
            row("W2")
        );
        // A1 takes the advice gestures only: 16.5 ms is over one frame.
        assert!(
            row("A1").contains("15.0 ms (redraw 4.0), 16.5 ms (redraw NaN)")
                && row("A1").ends_with("| no |"),
            "{}",
            row("A1")
        );
        // The split of the one gesture that has one, in its words.
        assert!(
            t.contains(
                "A1 split, drag a → b (advice 1): 15.0 ms in all; gesture to request 1.0 ms, server 0.5 ms, \
                 the server's answer to its headers on the page 9.0 ms, gesture to the snapshot \
                 on the page 10.5 ms (from the event stream), parse 0.2 ms, wait 0.0 ms, redraw 4.0 ms"
            ) && t.matches("A1 split").count() == 2,
            "{t}"
        );
        // The same drag dispatched by the page's script, and the page's
        // request with no gesture.
        assert!(
            t.contains(
                "A1 split, dispatched in the page: pair a → b (1): 7.0 ms in all; gesture to request 0.5 ms, server 0.5 ms, \
                 the server's answer to its headers on the page 1.5 ms, gesture to the snapshot \
                 on the page 3.0 ms (from the response), parse 0.2 ms, wait 0.0 ms, redraw 3.5 ms"
            ),
            "{t}"
        );
        assert!(
            t.contains(
                "A1 in the page, no gesture: pair a → b (1): the answer's headers after 2.5 ms \
                 (server 0.8 ms, the server's answer to its headers 1.2 ms)"
            ),
            "{t}"
        );
        assert!(
            t.contains("A1 outside the browser: pair a → b (1): the snapshot's event after 1.2 ms, the whole response after 2.0 ms"),
            "{t}"
        );
        assert!(
            t.contains(
                "symbolic analysis 100.0 µs, numeric factorization 200.0 µs, 10 fields 250.0 µs"
            ),
            "{t}"
        );
        assert!(t.contains("takes 6.00 ms (60 % of the sweep)"), "{t}");
        assert!(
            t.contains("W2 memory: the world keeps 7 fields, 1500 MB of ψ; the controllers' paths 250 MB; the grids 40 MB; peak resident 2100 MB")
                && !t.contains("W1 memory"),
            "{t}"
        );
        // 4e10 flops in 2 s: 20 Gflop/s, half the dense rate, 1 s at it.
        assert!(
            t.contains(
                "symbolic analysis 250.00 ms, numeric factorization 2.00 s (40.0 Gflop, 20.0 Gflop/s, \
                 50 % of this core's dense rate; at the full rate it would take 1.00 s), one field 125.00 ms; \
                 faer's factorization with Par::rayon(2) 2.50 s (it parallelises inside each supernode, \
                 not across them); in two halves at once (what H2 measures), analysis and factorization \
                 1.12 s, one field 62.50 ms"
            ),
            "{t}"
        );
        assert!(
            t.contains("(one per pair, nothing else) take 5.00 ms (50 % of the sweep)"),
            "{t}"
        );
        // Without peers: sculpt's side alone, and why.
        let alone = table(
            &dir,
            &side,
            &Err("no Python".into()),
            &Err("no chromium".into()),
            false,
        );
        assert!(
            alone.contains("| H1 | 500.0 µs [450.0 µs–550.0 µs] | — | — | ≥ 10× | — |"),
            "{alone}"
        );
        assert!(
            alone.contains("peers: no Python; the table has sculpt's side alone"),
            "{alone}"
        );
        assert!(alone.contains("| A1 | no chromium |"), "{alone}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
