//! Command-line grammar of `cargo xtask` (xflags).

use std::path::PathBuf;

xflags::xflags! {
    /// sculpt's commands. Run `cargo xtask <command> --help` for one command.
    cmd xtask {
        /// Print the harmonic field of a map as CSV: one grid row per line,
        /// each value in Rust's shortest round-trip `{:e}` form.
        cmd potential {
            /// Map file: a text map (`#` obstacle, `.` free), a PGM image, or a
            /// ROS map_server YAML.
            required --map map: PathBuf
            /// Goal cell as ROW,COL (0-based, row 0 at the top).
            required --goal goal: String
            /// Which field: `psi` (default; 1 at the goal, 0 on obstacles) or
            /// `phi` (= 1 - psi; 0 at the goal, 1 on obstacles).
            optional --field field: String
        }
        /// Replay scenario files: a summary per scenario; exit status 0 when
        /// every expectation holds, 1 when one fails, 2 on bad input.
        cmd run {
            /// Scenario files (RON).
            repeated files: PathBuf
            /// Also write the replays as JSON to this file.
            optional --json json: PathBuf
        }
        /// Replay every scenario under `scenarios/` (what CI runs).
        cmd check {}
        /// Regenerate the paper's results (Figures 3–6, survival curves of the
        /// speed-up, the fading and smoothing figures, report.md and
        /// report.json) from the embedded default scenario
        /// `scenarios/paper.ron`.
        cmd reproduce-paper {
            /// Output folder (default target/reproduce-paper).
            optional --out out: PathBuf
            /// Seeds per condition of the learnt-P studies (default 200).
            optional --seeds seeds: usize
            /// Compare with the committed golden report
            /// (docs/golden/report.json) and docs/figure4.svg; exit 1 on drift.
            optional --check
            /// Rewrite the golden report and docs/figure4.svg from this run.
            optional --bless
        }
        /// Print the harmonic controller's path, one ROW,COL per line, start
        /// first, goal last. Exit status 1 when the goal cannot be reached, 2
        /// on bad input.
        cmd path {
            /// Map file: a text map, a PGM image, or a ROS map_server YAML.
            required --map map: PathBuf
            /// Goal cell as ROW,COL.
            required --goal goal: String
            /// Start cell as ROW,COL.
            required --start start: String
        }
    }
}
