//! The `potential` and `path` commands, run as a user runs them: output
//! format, agreement with the library, and exit statuses.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use sculpt_grid::Cell;
use sculpt_harmonic::DirectSolver;

fn xtask(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .output()
        .expect("xtask runs")
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn turtlebot() -> String {
    root()
        .join("scenarios/maps/turtlebot3_world/map.yaml")
        .display()
        .to_string()
}

/// A small map written to a temporary file, unique per test.
fn text_map(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sculpt-xtask-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

const MAP: &str = "......\n.##.#.\n......\n..#...\n";

#[test]
fn potential_prints_the_library_field_as_round_trip_csv() {
    let file = text_map("potential.txt", MAP);
    let out = xtask(&[
        "potential",
        "--map",
        file.to_str().unwrap(),
        "--goal",
        "3,5",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let grid = sculpt_grid::Grid::parse_text(MAP).unwrap();
    let field = DirectSolver::new(&grid)
        .unwrap()
        .field(&[Cell::new(3, 5)])
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), grid.rows());
    for (r, line) in lines.iter().enumerate() {
        let values: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(values.len(), grid.cols());
        for (c, v) in values.iter().enumerate() {
            // `{:e}` round-trips exactly.
            assert_eq!(
                v.to_bits(),
                field.psi(Cell::new(r, c)).to_bits(),
                "({r}, {c})"
            );
        }
    }
    assert_eq!(
        lines[1].split(',').nth(1),
        Some("0e0"),
        "obstacles print 0 for psi"
    );
    let phi = xtask(&[
        "potential",
        "--map",
        file.to_str().unwrap(),
        "--goal",
        "3,5",
        "--field",
        "phi",
    ]);
    let phi = String::from_utf8(phi.stdout).unwrap();
    assert_eq!(
        phi.lines().nth(1).unwrap().split(',').nth(1),
        Some("1e0"),
        "obstacles print 1 for phi"
    );
    assert_eq!(
        phi.lines().nth(3).unwrap().split(',').nth(5),
        Some("0e0"),
        "phi is 0 at the goal"
    );
}

#[test]
fn path_on_the_turtlebot3_map_runs_start_to_goal() {
    let out = xtask(&[
        "path",
        "--map",
        &turtlebot(),
        "--start",
        "184,148",
        "--goal",
        "178,245",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let cells: Vec<(usize, usize)> = text
        .lines()
        .map(|l| {
            let (r, c) = l.split_once(',').unwrap();
            (r.parse().unwrap(), c.parse().unwrap())
        })
        .collect();
    assert_eq!(cells.first(), Some(&(184, 148)));
    assert_eq!(cells.last(), Some(&(178, 245)));
    for w in cells.windows(2) {
        assert!(w[0].0.abs_diff(w[1].0) <= 1 && w[0].1.abs_diff(w[1].1) <= 1);
    }
}

#[test]
fn exit_statuses() {
    let file = text_map("walls.txt", "..#..\n..#..\n");
    let map = file.to_str().unwrap();
    let unreachable = xtask(&["path", "--map", map, "--start", "0,0", "--goal", "0,4"]);
    assert_eq!(unreachable.status.code(), Some(1));
    let msg = String::from_utf8_lossy(&unreachable.stderr);
    assert!(
        msg.contains("unreachable") && msg.contains("walls.txt"),
        "{msg}"
    );
    for args in [
        vec![
            "path",
            "--map",
            "no/such/map.txt",
            "--start",
            "0,0",
            "--goal",
            "0,1",
        ],
        vec!["path", "--map", map, "--start", "0,0", "--goal", "0;1"],
        vec!["path", "--map", map, "--start", "0,2", "--goal", "0,1"],
        vec!["path", "--map", map, "--start", "0,0", "--goal", "9,9"],
        vec!["potential", "--map", map, "--goal", "0,0", "--field", "chi"],
        vec!["potential", "--goal", "0,0"],
        vec!["frobnicate"],
    ] {
        let out = xtask(&args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(!out.stderr.is_empty());
    }
    let bad = text_map("ragged.txt", "...\n..\n");
    let out = xtask(&[
        "path",
        "--map",
        bad.to_str().unwrap(),
        "--start",
        "0,0",
        "--goal",
        "0,1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&out.stderr);
    assert!(msg.contains("ragged.txt") && msg.contains('2'), "{msg}");
}

#[test]
fn run_replays_scenarios_with_exit_statuses() {
    let paper = root().join("scenarios/paper.ron").display().to_string();
    let json = std::env::temp_dir().join(format!("sculpt-xtask-{}-run.json", std::process::id()));
    let ok = xtask(&["run", &paper, "--json", json.to_str().unwrap()]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let text = String::from_utf8(ok.stdout).unwrap();
    assert!(
        text.contains("paper") && text.contains("8/8 expectations hold"),
        "{text}"
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc[0]["scenario"], "paper");
    assert_eq!(doc[0]["phases"][0]["greedy_path"][1], "hall-n");

    // A failing expectation: exit 1, naming it and what was seen.
    let failing = std::fs::read_to_string(&paper).unwrap().replace(
        r#"("a", GreedyPath(["start", "hall-n", "hall-e", "target"]))"#,
        r#"("a", PassesThrough("hall-w"))"#,
    );
    let file = root()
        .join("target")
        .join(format!("xtask-failing-{}.ron", std::process::id()));
    std::fs::write(
        &file,
        failing.replace("\"worlds/", "\"../scenarios/worlds/"),
    )
    .unwrap();
    let out = xtask(&["run", file.to_str().unwrap()]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("FAIL [a] passes through hall-w: start → hall-n → hall-e → target"),
        "{text}"
    );

    // Bad input: exit 2 with file:line:column.
    std::fs::write(&file, "Scenario(name: \"x\",\n  world: Nowhere,\n)").unwrap();
    let out = xtask(&["run", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&out.stderr);
    assert!(msg.contains(&format!("{}:2:", file.display())), "{msg}");
    let out = xtask(&["run", "no/such/scenario.ron"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("no/such/scenario.ron: no such scenario file")
    );
    let _ = std::fs::remove_file(&file);
}

#[test]
fn reproduce_paper_writes_its_files() {
    let out_dir = std::env::temp_dir().join(format!("sculpt-reproduce-{}", std::process::id()));
    let out = xtask(&[
        "reproduce-paper",
        "--out",
        out_dir.to_str().unwrap(),
        "--seeds",
        "3",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "figure3.svg",
        "figure4.svg",
        "figure5.svg",
        "figure6.svg",
        "survival-0.svg",
        "survival-1.svg",
        "survival-2.svg",
        "speedup.svg",
        "fading-reward.svg",
        "fading-route.svg",
        "smoothing.svg",
        "report.md",
        "report.json",
    ] {
        let path = out_dir.join(f);
        assert!(
            std::fs::metadata(&path)
                .map(|m| m.len() > 100)
                .unwrap_or(false),
            "{} missing",
            path.display()
        );
    }
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("report.json")).unwrap())
            .unwrap();
    let run = &report["run"];
    let phases = run["scales"][0]["figure4"]["phases"].as_array().unwrap();
    let labels: Vec<&str> = phases
        .iter()
        .map(|p| p["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["a", "b", "c", "naive", "c-without-f2"]);
    assert_eq!(phases[3]["loop_free"], false);
    assert_eq!(phases[3]["route"]["end"]["kind"], "loop");
    assert_eq!(phases[2]["route"]["end"]["kind"], "goal");
    assert_eq!(run["config"]["budget"]["seeds"], 3);
    assert_eq!(
        run["config"]["final_rewards"],
        serde_json::json!([1.0, 10.0, 100.0])
    );
    let loop_claim = run["claims"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["id"] == "loop_without_bounds")
        .unwrap();
    assert_eq!(loop_claim["verdict"], "yes");
    let md = std::fs::read_to_string(out_dir.join("report.md")).unwrap();
    assert!(
        md.contains("| Without the bounds the same advice forms the loop of Figure 3 | paper world, P known, R = 1 | yes |"),
        "{md}"
    );
    assert!(
        md.contains("| claim | on | R = 1 | R = 10 | R = 100 |"),
        "{md}"
    );
    assert!(!md.contains('±'), "censored counts are never mean ± sd");
    let _ = std::fs::remove_dir_all(&out_dir);
}

/// `cargo xtask potential … | head -1`: the reader closes the pipe after one
/// line; the command ends quietly (status 0, no panic, no backtrace).
#[test]
fn a_closed_pipe_ends_quietly() {
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["potential", "--map", &turtlebot(), "--goal", "184,148"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("xtask runs");
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.contains('e'), "a CSV row of the field: {first:.80}");
    // The reader is gone: the rest of the 384 rows meet a closed pipe.
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// The commands of the grammar, in the order the help lists them.
const COMMANDS: [&str; 10] = [
    "potential",
    "run",
    "check",
    "reproduce-paper",
    "sweep",
    "merge",
    "path",
    "advise",
    "bench-compare",
    "help",
];

fn stdout_of(out: &Output) -> String {
    String::from_utf8(out.stdout.clone()).unwrap()
}

fn stderr_of(out: &Output) -> String {
    String::from_utf8(out.stderr.clone()).unwrap()
}

/// The help of one command names only that command: no other command's
/// header and none of the other commands' flags.
#[test]
fn run_help_shows_run_only() {
    for args in [["run", "--help"], ["run", "-h"], ["help", "run"]] {
        let out = xtask(&args);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr_of(&out));
        assert!(out.stderr.is_empty(), "{args:?}: {}", stderr_of(&out));
        let text = stdout_of(&out);
        assert!(text.starts_with("cargo xtask run\n"), "{args:?}: {text}");
        for wanted in ["<files>...", "--json <json>", "-h, --help"] {
            assert!(text.contains(wanted), "{args:?} lacks {wanted}: {text}");
        }
        for other in [
            "--map",
            "--seeds",
            "reproduce-paper",
            "potential",
            "COMMANDS:",
        ] {
            assert!(!text.contains(other), "{args:?} shows {other}: {text}");
        }
    }
    assert_eq!(
        xtask(&["run", "--help"]).stdout,
        xtask(&["help", "run"]).stdout
    );
}

#[test]
fn every_command_has_its_own_help() {
    for command in COMMANDS {
        let out = xtask(&["help", command]);
        assert_eq!(out.status.code(), Some(0), "{command}: {}", stderr_of(&out));
        let text = stdout_of(&out);
        assert!(
            text.starts_with(&format!("cargo xtask {command}\n")),
            "{command}: {text}"
        );
        assert_eq!(
            text.matches("cargo xtask ").count(),
            // `help`'s own text mentions none; the header is the only one.
            1,
            "{command}: one header, no other command's section: {text}"
        );
        assert_eq!(xtask(&[command, "--help"]).stdout, out.stdout, "{command}");
    }
    let path = stdout_of(&xtask(&["help", "path"]));
    for flag in ["--map <map>", "--goal <goal>", "--start <start>"] {
        assert!(path.contains(flag), "{path}");
    }
    let reproduce = stdout_of(&xtask(&["reproduce-paper", "--help"]));
    for flag in ["--out <out>", "--seeds <seeds>", "--check", "--bless"] {
        assert!(reproduce.contains(flag), "{reproduce}");
    }
}

/// `help` and `--help` without a command: the commands, one line each with
/// its summary, and no command's options.
#[test]
fn top_level_help_lists_the_commands() {
    let out = xtask(&["help"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr_of(&out));
    assert!(out.stderr.is_empty());
    let text = stdout_of(&out);
    assert!(text.starts_with("cargo xtask\n"), "{text}");
    let listed: Vec<&str> = text
        .lines()
        .skip_while(|l| *l != "COMMANDS:")
        .skip(1)
        .take_while(|l| !l.is_empty())
        .map(|l| l.split_whitespace().next().unwrap())
        .collect();
    assert_eq!(listed, COMMANDS, "{text}");
    let run = text.lines().find(|l| l.starts_with("    run ")).unwrap();
    assert!(
        run.ends_with(" Replay scenario files and check their expectations."),
        "the first paragraph of run's doc: {run}"
    );
    for detail in ["--json", "--map", "--seeds", "<files>"] {
        assert!(
            !text.contains(detail),
            "{detail} in the top-level help: {text}"
        );
    }
    for flag in ["--help", "-h"] {
        let other = xtask(&[flag]);
        assert_eq!(other.status.code(), Some(0), "{flag}");
        assert_eq!(other.stdout, out.stdout, "{flag}");
    }
    // `help --help` is the help of `help`.
    let help = xtask(&["help", "--help"]);
    assert_eq!(help.status.code(), Some(0));
    assert!(stdout_of(&help).starts_with("cargo xtask help\n"));
}

/// A mistyped command: exit 2, nothing on stdout, the closest command
/// suggested on stderr with the list of commands.
#[test]
fn an_unknown_command_suggests_the_closest() {
    for (typed, meant) in [
        ("rnu", "run"),
        ("pth", "path"),
        ("chekc", "check"),
        ("potental", "potential"),
        ("reproduce", "reproduce-paper"),
    ] {
        let out = xtask(&[typed, "scenarios/paper.ron"]);
        assert_eq!(out.status.code(), Some(2), "{typed}");
        assert!(out.stdout.is_empty(), "{typed}: {}", stdout_of(&out));
        let msg = stderr_of(&out);
        assert!(
            msg.starts_with(&format!(
                "error: unknown command `{typed}`; did you mean `{meant}`?\n"
            )),
            "{typed}: {msg}"
        );
        for command in COMMANDS {
            assert!(msg.contains(&format!("`{command}`")), "{typed}: {msg}");
        }
    }
    let out = xtask(&["frobnicate"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let msg = stderr_of(&out);
    assert!(
        msg.starts_with("error: unknown command `frobnicate`\n"),
        "{msg}"
    );
    assert!(!msg.contains("did you mean"), "{msg}");
}

/// `help` about a command that does not exist: exit 2 on stderr, naming the
/// commands there are (and the likely one).
#[test]
fn help_for_an_unknown_command_names_the_commands() {
    let out = xtask(&["help", "rnu"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty(), "{}", stdout_of(&out));
    let msg = stderr_of(&out);
    assert!(
        msg.contains("unknown command `rnu`; did you mean `run`?"),
        "{msg}"
    );
    for command in COMMANDS {
        assert!(msg.contains(&format!("`{command}`")), "{msg}");
    }
    let out = xtask(&["help", "nothing-like-it"]);
    assert_eq!(out.status.code(), Some(2));
    let msg = stderr_of(&out);
    assert!(!msg.contains("did you mean"), "{msg}");
    assert!(msg.contains("`reproduce-paper`"), "{msg}");
    // Two commands to describe: bad input.
    let out = xtask(&["help", "run", "path"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
}

/// No command, or a bad flag after a known one: exit 2 on stderr, pointing
/// to the help.
#[test]
fn a_missing_command_or_flag_points_to_the_help() {
    let out = xtask(&[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let msg = stderr_of(&out);
    assert!(msg.starts_with("error: a command is required\n"), "{msg}");
    assert!(msg.contains("COMMANDS:"), "{msg}");
    let out = xtask(&["path", "--map", "m.txt", "--goal", "0,0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let msg = stderr_of(&out);
    assert!(
        msg.contains("`--start`") && msg.contains("see `cargo xtask help path`"),
        "{msg}"
    );
    let out = xtask(&["run", "--jsn", "x.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_of(&out).contains("--jsn"));
}

/// `advise --help` shows the advisor's arguments and options.
#[test]
fn advise_help_shows_its_options() {
    let out = xtask(&["advise", "--help"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr_of(&out));
    let text = stdout_of(&out);
    assert!(text.starts_with("cargo xtask advise\n"), "{text}");
    for wanted in ["[file]", "--bind <bind>", "--port <port>", "Ctrl-C"] {
        assert!(
            text.contains(wanted),
            "advise --help lacks {wanted}: {text}"
        );
    }
    let bad = xtask(&["advise", "--bind", "nowhere"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr_of(&bad).contains("--bind"), "{}", stderr_of(&bad));
}

/// `advise --port 0` prints the page's URL with the session, and the
/// session is served there: advice given over the API, the session saved,
/// and `cargo xtask run` on the saved file replays it to the same route.
#[test]
fn advise_serves_the_paper_session_and_its_save_replays_with_run() {
    use std::io::{BufRead, BufReader, Read, Write};
    let mut child = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["advise", "--port", "0"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("xtask runs");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let url = line.trim().to_string();
    let rest = url.strip_prefix("http://127.0.0.1:").expect(&url);
    let (port, id) = rest.split_once("/?session=").expect(&url);
    let request = |method: &str, path: &str, body: &str| {
        let mut stream = std::net::TcpStream::connect(format!("127.0.0.1:{port}")).unwrap();
        write!(
            stream,
            "{method} {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
            body.len()
        )
        .unwrap();
        let mut response = String::new();
        stream.read_to_string(&mut response).unwrap();
        response
    };
    let first = request("GET", &format!("/api/sessions/{id}?world=false"), "");
    let advised = [
        r#"{"pair": ["start", "west-office"]}"#,
        r#"{"pair": ["hall-w", "start"]}"#,
    ]
    .map(|body| {
        request(
            "POST",
            &format!("/api/sessions/{id}/advice?world=false"),
            body,
        )
    });
    let saved = request("GET", &format!("/api/sessions/{id}/scenario"), "");
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(first.starts_with("HTTP/1.1 200"), "{first:.300}");
    assert!(first.contains(r#""name":"paper""#), "{first:.300}");
    for a in &advised {
        assert!(a.starts_with("HTTP/1.1 200"), "{a:.300}");
    }
    assert!(saved.starts_with("HTTP/1.1 200"), "{saved:.300}");
    let ron = saved.split_once("\r\n\r\n").expect("a body").1;
    let dir = std::env::temp_dir().join(format!("sculpt-advise-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("saved.ron");
    std::fs::write(&file, ron).unwrap();
    let out = xtask(&["run", file.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("start → west-office → hall-n → hall-e → target"),
        "route (c) replayed: {text}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
