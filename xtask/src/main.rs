//! `cargo xtask`: sculpt's commands. Thin by design: each command parses its
//! flags, calls the library crates, and prints.
//!
//! Exit status: 0 on success, 1 when the command ran but its answer is "no"
//! (a goal that cannot be reached, an expectation that failed), 2 on bad
//! input (a missing or malformed file, a bad cell, a bad flag, an unknown
//! command, for which the closest command is suggested).
//!
//! Help goes to stdout with status 0: `cargo xtask help` or `--help` lists
//! the commands; `cargo xtask help COMMAND` or `cargo xtask COMMAND --help`
//! shows that command only (see `flags.rs`, the grammar it comes from).

mod advise;
mod bench_compare;
mod check;
mod figures;
mod flags;
mod path;
mod potential;
mod report;
mod reproduce_paper;
mod run;
mod sweep;

use std::ffi::OsString;
use std::process::ExitCode;

use sculpt_grid::{Cell, Grid, LoadOptions};

/// A failed command: the message and the exit status it maps to.
pub(crate) struct Failure {
    code: u8,
    error: anyhow::Error,
}

impl Failure {
    /// Bad input: exit status 2.
    pub(crate) fn input(error: impl Into<anyhow::Error>) -> Failure {
        Failure {
            code: 2,
            error: error.into(),
        }
    }

    /// The command ran and the answer is negative: exit status 1.
    pub(crate) fn negative(error: impl Into<anyhow::Error>) -> Failure {
        Failure {
            code: 1,
            error: error.into(),
        }
    }
}

/// Writes one line to stdout. A closed pipe (`cargo xtask run X | head`)
/// ends the program quietly with status 0, as command-line tools do; any
/// other write error is reported once and exits with status 2.
pub(crate) fn say_line(args: std::fmt::Arguments<'_>) {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(args).and_then(|()| out.write_all(b"\n")) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to stdout: {e}");
        std::process::exit(2);
    }
}

/// `println!` through [`say_line`]: safe on a closed pipe.
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::say_line(format_args!($($arg)*))
    };
}
pub(crate) use say;

fn main() -> ExitCode {
    let args: Vec<OsString> = std::env::args_os().skip(1).collect();
    if args.is_empty() {
        eprintln!("error: a command is required\n\n{}", flags::top_help());
        return ExitCode::from(2);
    }
    // The first word names the command: one that is not in the grammar is
    // refused here, with a suggestion, before xflags' generic message.
    let command = args.first().map(|a| a.to_string_lossy().into_owned());
    if let Some(typed) = command.as_deref().filter(|c| !c.starts_with('-')) {
        if !flags::is_command(typed) {
            eprintln!("error: {}", flags::unknown_command(typed));
            return ExitCode::from(2);
        }
    }
    let known = command.as_deref().filter(|c| flags::is_command(c));
    let flags = match flags::Xtask::from_vec(args) {
        Ok(flags) => flags,
        // `--help` anywhere: the command's own help, or the top-level one.
        Err(e) if e.is_help() => {
            say!("{}", help_text(known));
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("error: {e}");
            match known {
                Some(c) => eprintln!("see `cargo xtask help {c}`"),
                None => eprintln!("\n{}", flags::top_help()),
            }
            return ExitCode::from(2);
        }
    };
    let result = match flags.subcommand {
        flags::XtaskCmd::Potential(cmd) => cmd.run(),
        flags::XtaskCmd::Path(cmd) => cmd.run(),
        flags::XtaskCmd::Run(cmd) => cmd.run(),
        flags::XtaskCmd::Check(cmd) => cmd.run(),
        flags::XtaskCmd::ReproducePaper(cmd) => cmd.run(),
        flags::XtaskCmd::Advise(cmd) => cmd.run(),
        flags::XtaskCmd::Sweep(cmd) => cmd.run(),
        flags::XtaskCmd::Merge(cmd) => cmd.run(),
        flags::XtaskCmd::BenchCompare(cmd) => cmd.run(),
        flags::XtaskCmd::Help(cmd) => help(cmd.command.as_deref()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure { code, error }) => {
            eprintln!("error: {error:#}");
            ExitCode::from(code)
        }
    }
}

/// The help of `command`, or the top-level help.
fn help_text(command: Option<&str>) -> String {
    command
        .and_then(flags::command_help)
        .unwrap_or_else(flags::top_help)
}

/// `cargo xtask help [COMMAND]`: the top-level help, or one command's; an
/// unknown command is bad input.
fn help(command: Option<&str>) -> Result<(), Failure> {
    match command {
        Some(c) if !flags::is_command(c) => Err(Failure::input(anyhow::anyhow!(
            "{}",
            flags::unknown_command(c)
        ))),
        _ => {
            say!("{}", help_text(command));
            Ok(())
        }
    }
}

/// Parses `ROW,COL` (0-based) for the flag `--name`.
pub(crate) fn parse_cell(name: &str, text: &str) -> Result<Cell, Failure> {
    let parsed = text
        .split_once(',')
        .and_then(|(r, c)| Some(Cell::new(r.trim().parse().ok()?, c.trim().parse().ok()?)));
    parsed.ok_or_else(|| {
        Failure::input(anyhow::anyhow!(
            "--{name} {text:?}: expected ROW,COL with two non-negative integers, e.g. --{name} 12,30"
        ))
    })
}

/// Loads a map file of any supported format, unknown cells as obstacles.
pub(crate) fn load_grid(path: &std::path::Path) -> Result<Grid, Failure> {
    sculpt_grid::load_map(path, &LoadOptions::default())
        .map(|m| m.grid)
        .map_err(Failure::input)
}
