//! Command-line grammar of `cargo xtask` (xflags), and the help shown from it.
//!
//! The grammar below is the one source of the commands, their arguments and
//! their help text. xflags renders the whole tree as one text; the functions
//! after the grammar cut it into the top-level help (the commands, each with
//! the first paragraph of its doc) and one section per command, so that
//! `cargo xtask run --help` and `cargo xtask help run` show `run` only.
//! Each command's doc starts with a one-sentence paragraph: its summary in
//! the list of commands.

use std::path::PathBuf;
use std::sync::OnceLock;

xflags::xflags! {
    /// sculpt's commands: cargo xtask <command> [ARGS] [OPTIONS].
    ///
    /// `cargo xtask help <command>` (or `cargo xtask <command> --help`)
    /// shows one command's arguments and options.
    cmd xtask {
        /// Print the harmonic field of a map as CSV.
        ///
        /// One grid row per line, each value in Rust's shortest round-trip
        /// `{:e}` form. Exit status 2 on bad input.
        cmd potential {
            /// Map file (required): a text map (`#` obstacle, `.` free), a PGM
            /// image, or a ROS map_server YAML.
            required --map map: PathBuf
            /// Goal cell as ROW,COL (required; 0-based, row 0 at the top).
            required --goal goal: String
            /// Which field: `psi` (default; 1 at the goal, 0 on obstacles) or
            /// `phi` (= 1 - psi; 0 at the goal, 1 on obstacles).
            optional --field field: String
        }
        /// Replay scenario files and check their expectations.
        ///
        /// A summary per scenario; exit status 0 when every expectation
        /// holds, 1 when one fails, 2 on bad input.
        cmd run {
            /// Scenario files (RON).
            repeated files: PathBuf
            /// Also write the replays as JSON to this file.
            optional --json json: PathBuf
        }
        /// Replay every scenario under `scenarios/` (what CI runs).
        cmd check {}
        /// Regenerate the paper's results: figures, report.md, report.json.
        ///
        /// Figures 3–6, survival curves of the speed-up, the fading and
        /// smoothing figures, report.md and report.json, from the embedded
        /// default scenario `scenarios/paper.ron`.
        cmd reproduce-paper {
            /// Output folder (default target/reproduce-paper).
            optional --out out: PathBuf
            /// Seeds per condition of the learnt-P studies (default 200;
            /// also caps the robustness runs' 50).
            optional --seeds seeds: usize
            /// Compare with the committed golden report
            /// (docs/golden/report.json) and docs/figure4.svg; exit 1 on drift.
            optional --check
            /// Rewrite the golden report and docs/figure4.svg from this run.
            optional --bless
        }
        /// Run a sweep file's runs (or one shard of them) into a records folder.
        ///
        /// Each run's record is one JSON file in DIR/records, written whole
        /// (temporary name, then rename); a rerun skips the records present,
        /// so it resumes. A run that fails is recorded with its error.
        /// docs/sweeps.md describes the sweep file and the shards. Exit
        /// status 1 when a record cannot be written (those written are
        /// kept), 2 on bad input.
        cmd sweep {
            /// The sweep file (RON).
            required file: PathBuf
            /// The records folder (required; made if missing).
            required --out out: PathBuf
            /// Run shard I of N only (1-based: 1/N to N/N): the keys whose
            /// stable hash mod N is I − 1.
            optional --shard shard: String
            /// Keep the first N seeds of the file (a quick look; a sweep of
            /// its own, in its own folder).
            optional --seeds seeds: usize
            /// Runs at a time (default: the machine's cores).
            optional --jobs jobs: usize
        }
        /// Merge a records folder: every key once, sorted, summarised.
        ///
        /// Checks that every key of the sweep is recorded exactly once
        /// (exit status 1 naming up to 10 missing or duplicate keys), sorts
        /// the records by key and adds the summary per condition and the
        /// paired comparisons with the baseline. The file is byte-identical
        /// whatever the shards, their order or the engine.
        cmd merge {
            /// The records folder of `sweep --out`.
            required dir: PathBuf
            /// The merged file to write (required).
            required --out out: PathBuf
        }
        /// Print the harmonic controller's path from a start cell to a goal.
        ///
        /// One ROW,COL per line, start first, goal last. Exit status 1 when
        /// the goal cannot be reached, 2 on bad input.
        cmd path {
            /// Map file (required): a text map, a PGM image, or a ROS
            /// map_server YAML.
            required --map map: PathBuf
            /// Goal cell as ROW,COL (required).
            required --goal goal: String
            /// Start cell as ROW,COL (required).
            required --start start: String
        }
        /// Serve the browser advisor: a page to give advice and watch the learner.
        ///
        /// Opens FILE (a scenario .ron, its timeline kept, or a map .yaml,
        /// .yml, .pgm or .txt to lay via-points on; by default the bundled
        /// paper scenario, fresh), prints the page's URL with the session
        /// (http://127.0.0.1:8765/?session=ID) and serves until Ctrl-C.
        /// docs/advisor.md describes the page and its API.
        cmd advise {
            /// Scenario or map file to open (default: the bundled paper scenario).
            optional file: PathBuf
            /// Address to listen on, ADDR or ADDR:PORT (default 127.0.0.1).
            /// Anything but loopback is warned about: the advisor has no
            /// authentication.
            optional --bind bind: String
            /// Port to listen on (default 8765; 0 picks a free one).
            optional --port port: u16
        }
        /// Measure sculpt beside its peers (scipy, pyamg, numpy) in one run, as a table.
        ///
        /// Runs the criterion workloads H1, H2, Q1, W1, W2 (xtask/benches/
        /// compare.rs), each in its own process; installs the pinned peers
        /// (xtask/peers/requirements.txt) into target/bench-venv and runs
        /// them on the same inputs; runs the browser test for A1 when
        /// Chromium is installed. Prints the table with ratios and goals and
        /// writes target/bench-compare/table.md. Without Python the table
        /// has sculpt's side alone and says why. Not a pass/fail check:
        /// exit status 0 whatever the ratios, 2 if a benchmark fails to run.
        cmd bench-compare {
            /// A smoke run: criterion's --quick, 3 peer runs, W2 on a
            /// 2000×2000 map (not figures).
            optional --quick
            /// Leave out the peers (sculpt's side alone).
            optional --no-peers
            /// Do not run the browser test: A1 is read from its last run
            /// (target/advisor-latency/paper.json), if there is one.
            optional --no-browser
        }
        /// Print the list of commands, or one command's arguments and options.
        cmd help {
            /// The command to describe; without it, the list of commands.
            optional command: String
        }
    }
}

/// One command's part of xflags' help tree.
struct Section {
    /// Its name, as typed.
    name: &'static str,
    /// The lines after its `xtask NAME` header, trailing blank lines removed.
    lines: Vec<&'static str>,
}

/// xflags' help tree, cut up.
struct HelpTree {
    /// The top-level doc (after the `xtask` header), up to its options.
    doc: Vec<&'static str>,
    /// The top-level `OPTIONS:` block (the `--help` flag every command takes).
    options: Vec<&'static str>,
    /// The commands, in grammar order.
    commands: Vec<Section>,
}

fn trim_trailing_blanks(lines: &mut Vec<&str>) {
    while lines.last().is_some_and(|l| l.trim().is_empty()) {
        lines.pop();
    }
}

/// Cuts the text xflags renders for the grammar: a top part (`xtask`, the
/// doc, `OPTIONS:`, `SUBCOMMANDS:`), then per command a header line
/// `xtask NAME` at the start of a line followed by its doc, `ARGS:` and
/// `OPTIONS:`, indented.
fn tree() -> &'static HelpTree {
    static TREE: OnceLock<HelpTree> = OnceLock::new();
    TREE.get_or_init(|| {
        let mut top: Vec<&'static str> = Vec::new();
        let mut commands: Vec<Section> = Vec::new();
        for line in Xtask::HELP_.lines() {
            if let Some(name) = line.strip_prefix("xtask ").filter(|n| !n.contains(' ')) {
                commands.push(Section {
                    name,
                    lines: Vec::new(),
                });
            } else if let Some(section) = commands.last_mut() {
                section.lines.push(line);
            } else if line != "xtask" && line != "SUBCOMMANDS:" {
                top.push(line);
            }
        }
        for section in &mut commands {
            trim_trailing_blanks(&mut section.lines);
        }
        let split = top
            .iter()
            .position(|l| *l == "OPTIONS:")
            .unwrap_or(top.len());
        let mut options = top.split_off(split);
        trim_trailing_blanks(&mut top);
        trim_trailing_blanks(&mut options);
        HelpTree {
            doc: top,
            options,
            commands,
        }
    })
}

/// The commands' names, in grammar order.
pub(crate) fn command_names() -> impl Iterator<Item = &'static str> {
    tree().commands.iter().map(|c| c.name)
}

/// Whether `name` is a command.
pub(crate) fn is_command(name: &str) -> bool {
    command_names().any(|c| c == name)
}

/// A command's summary: the first paragraph of its doc, on one line.
fn summary(section: &Section) -> String {
    section
        .lines
        .iter()
        .map(|l| l.trim())
        .take_while(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The top-level help: the doc, the commands with their summaries, the
/// options.
pub(crate) fn top_help() -> String {
    let tree = tree();
    let width = command_names().map(str::len).max().unwrap_or(0);
    let mut out = String::from("cargo xtask\n");
    for line in &tree.doc {
        out.push_str(line);
        out.push('\n');
    }
    out.push_str("\nCOMMANDS:\n");
    for section in &tree.commands {
        let line = format!("    {:width$}  {}", section.name, summary(section));
        out.push_str(line.trim_end());
        out.push('\n');
    }
    if !tree.options.is_empty() {
        out.push('\n');
        for line in &tree.options {
            out.push_str(line);
            out.push('\n');
        }
    }
    out.trim_end().to_string()
}

/// One command's help: its doc, arguments and options (with `--help`), or
/// `None` for a name that is not a command.
pub(crate) fn command_help(name: &str) -> Option<String> {
    let tree = tree();
    let section = tree.commands.iter().find(|c| c.name == name)?;
    let mut out = format!("cargo xtask {name}\n");
    let mut has_options = false;
    for line in &section.lines {
        // Section headings sit at the left margin, as in the top-level help.
        let line = match line.trim() {
            heading @ ("ARGS:" | "OPTIONS:") => {
                has_options |= heading == "OPTIONS:";
                heading
            }
            _ => line,
        };
        out.push_str(line);
        out.push('\n');
    }
    // xflags accepts `--help` after every command; its text is the
    // top-level options block.
    let help_flag = tree.options.iter().skip_while(|l| l.trim() == "OPTIONS:");
    out.push_str(if has_options { "\n" } else { "\nOPTIONS:\n" });
    for line in help_flag {
        out.push_str(line);
        out.push('\n');
    }
    Some(out.trim_end().to_string())
}

/// Edit distance between `a` and `b` with adjacent transpositions (optimal
/// string alignment): insertions, deletions, substitutions and swaps of two
/// neighbouring characters each cost 1, so `rnu` is 1 from `run`.
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // Three rows of the dynamic programme: i − 2, i − 1 and i.
    let mut before: Vec<usize> = vec![0; b.len() + 1];
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    let mut current: Vec<usize> = vec![0; b.len() + 1];
    for i in 1..=a.len() {
        current[0] = i;
        for j in 1..=b.len() {
            let substitution = usize::from(a[i - 1] != b[j - 1]);
            let mut d = (previous[j] + 1)
                .min(current[j - 1] + 1)
                .min(previous[j - 1] + substitution);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d = d.min(before[j - 2] + 1);
            }
            current[j] = d;
        }
        std::mem::swap(&mut before, &mut previous);
        std::mem::swap(&mut previous, &mut current);
    }
    previous[b.len()]
}

/// The command `typed` was probably meant to be: the closest by edit
/// distance when at most a third of the longer name is wrong (the first in
/// grammar order on a tie), else the only command it begins (`reproduce`).
pub(crate) fn suggestion(typed: &str) -> Option<&'static str> {
    let typed_len = typed.chars().count();
    let closest = command_names()
        .map(|c| (edit_distance(typed, c), c))
        .filter(|&(d, c)| d > 0 && 3 * d <= typed_len.max(c.len()))
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c);
    closest.or_else(|| {
        let mut starting = command_names().filter(|c| typed_len >= 3 && c.starts_with(typed));
        match (starting.next(), starting.next()) {
            (Some(c), None) => Some(c),
            _ => None,
        }
    })
}

/// The message for a command that does not exist: the suggestion if there
/// is one, and the commands there are.
pub(crate) fn unknown_command(typed: &str) -> String {
    let mut msg = format!("unknown command `{typed}`");
    if let Some(c) = suggestion(typed) {
        msg.push_str(&format!("; did you mean `{c}`?"));
    }
    let known: Vec<String> = command_names().map(|c| format!("`{c}`")).collect();
    msg.push_str(&format!(
        "\nthe commands are {}; `cargo xtask help` describes them",
        known.join(", ")
    ));
    msg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tree_has_every_command_in_grammar_order() {
        let names: Vec<&str> = command_names().collect();
        assert_eq!(
            names,
            [
                "potential",
                "run",
                "check",
                "reproduce-paper",
                "sweep",
                "merge",
                "path",
                "advise",
                "bench-compare",
                "help"
            ]
        );
        for section in &tree().commands {
            assert!(
                !summary(section).is_empty(),
                "{} has a summary",
                section.name
            );
        }
        assert_eq!(tree().options.first(), Some(&"OPTIONS:"));
    }

    #[test]
    fn edit_distance_counts_swaps_as_one() {
        assert_eq!(edit_distance("rnu", "run"), 1);
        assert_eq!(edit_distance("run", "run"), 0);
        assert_eq!(edit_distance("", "path"), 4);
        assert_eq!(edit_distance("chekc", "check"), 1);
        assert_eq!(edit_distance("potential", "path"), 7);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }

    #[test]
    fn suggestions() {
        assert_eq!(suggestion("rnu"), Some("run"));
        assert_eq!(suggestion("pth"), Some("path"));
        assert_eq!(suggestion("potental"), Some("potential"));
        assert_eq!(suggestion("reproduce"), Some("reproduce-paper"));
        assert_eq!(suggestion("reprodce-paper"), Some("reproduce-paper"));
        assert_eq!(suggestion("hepl"), Some("help"));
        assert_eq!(suggestion("frobnicate"), None);
        assert_eq!(suggestion("xyz"), None);
        assert_eq!(suggestion("r"), None);
    }
}
