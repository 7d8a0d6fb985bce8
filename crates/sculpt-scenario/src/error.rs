//! The crate's one error type, and how errors find their place in a file.

use std::fmt;
use std::path::{Component, Path, PathBuf};

use sculpt_learn::LearnError;
use sculpt_topo::TopoError;

use crate::spans::Spans;

/// A place in a file: `file:line:column`, 1-based, columns in characters.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// The file (the scenario, or a file it names, such as a points list).
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file.display(), self.line, self.column)
    }
}

/// The cause behind a located error (a map file's loader, an I/O error).
pub type Cause = Box<dyn std::error::Error + Send + Sync + 'static>;

/// Why a scenario cannot be loaded or replayed.
///
/// Errors with a place display as `file:line:column: message (hint: …)`;
/// the cause, where there is one, is the [`std::error::Error::source`]
/// (print the chain, as `anyhow`'s `{:#}` does, to see it). Run-time
/// failures of the learner or the world belong to no place in the file and
/// display as `file: …` with the failure as their source.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// No file at this path.
    #[error("{}: no such scenario file (hint: paths are relative to the current folder)", file.display())]
    Missing {
        /// The path given.
        file: PathBuf,
    },
    /// The path names a folder.
    #[error("{}: is a folder, not a scenario file (hint: name a .ron file in it)", file.display())]
    NotAFile {
        /// The path given.
        file: PathBuf,
    },
    /// The file exists but cannot be read (permissions, I/O).
    #[error("{}: cannot read the scenario file", file.display())]
    Read {
        /// The path given.
        file: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not UTF-8 text.
    #[error(
        "{location}: not UTF-8 text (invalid byte at offset {offset}): is this a binary file? (hint: a scenario is a RON text file, `Scenario(...)`)"
    )]
    NotText {
        /// Where the first invalid byte is.
        location: Location,
        /// Its byte offset.
        offset: usize,
    },
    /// The text is not a scenario: RON syntax, an unknown or missing field,
    /// a value of the wrong type or out of range.
    #[error("{location}: {message}{}", hint_text(hint))]
    Syntax {
        /// Where the parser stopped.
        location: Location,
        /// What the parser expected, with the path of the value it was
        /// reading.
        message: String,
        /// How to fix it (may be empty).
        hint: String,
    },
    /// The scenario is well formed but says something invalid: an unknown
    /// via-point, an action that is not applicable, a number out of range,
    /// a map file that does not load.
    #[error("{location}: {message}{}", hint_text(hint))]
    Invalid {
        /// The offending value.
        location: Location,
        /// What kind of problem it is, for a program to branch on (boxed:
        /// errors stay small).
        problem: Box<Problem>,
        /// What is wrong, in words.
        message: String,
        /// How to fix it (may be empty).
        hint: String,
        /// The cause (a map loader's error, an I/O error), if any.
        #[source]
        source: Option<Cause>,
    },
    /// The learner failed while the scenario ran.
    #[error("{}: learning failed", file.display())]
    Learn {
        /// The scenario file.
        file: PathBuf,
        /// The learner's error.
        #[source]
        source: Box<LearnError>,
    },
    /// The world (its solvers, controllers or simulator) failed.
    #[error("{}: the world failed", file.display())]
    World {
        /// The scenario file.
        file: PathBuf,
        /// The world's error.
        #[source]
        source: Box<TopoError>,
    },
}

/// What kind of problem a [`ScenarioError::Invalid`] is: the typed part
/// of the error, for a program (a binding, an advisor) to branch on; the
/// message says it in words and the location says where.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Problem {
    /// A via-point or feature name not in the world.
    UnknownName {
        /// A via-point or a feature.
        kind: sculpt_topo::ItemKind,
        /// The name given.
        name: String,
        /// Up to three known names close to it ([`sculpt_topo::closest_names`]).
        closest: Vec<String>,
    },
    /// An action that is not applicable at its state.
    NotApplicable {
        /// The state.
        state: String,
        /// The action's target.
        action: String,
        /// The targets of the actions applicable at the state.
        applicable: Vec<String>,
    },
    /// A recommended via-point with no path to it.
    Unreachable {
        /// The via-point recommended.
        state: String,
        /// Where the path would start.
        from: String,
    },
    /// An expectation naming a phase the timeline does not have.
    UnknownPhase {
        /// The phase named.
        phase: String,
    },
    /// A number that is NaN, infinite or outside its range (or a count of
    /// maps that does not match the layout).
    OutOfRange,
    /// A name or phase label given twice, or two via-points on one cell.
    Duplicate,
    /// A via-point or feature with an invalid name, outside the world or
    /// on an obstacle.
    BadPoint,
    /// An inline grid that is not a grid, or a map of the wrong size.
    BadGrid,
    /// Something required is missing or empty: the file, the maps, the
    /// rows, the timeline, the expectations.
    Missing,
    /// Settings that do not go together: an `Explore` step with P known, a
    /// target that is the start, a limit an upload may not raise, …
    Conflict,
    /// A file name in a scenario that may read none (an upload).
    NamesAFile,
    /// A world above its work limit.
    TooLarge,
    /// A map or points file that does not load, or a grid that cannot be
    /// laid out (the cause is the error's source).
    Load,
}

impl Problem {
    /// [`Problem::UnknownName`] for `name`, with the closest of `known`.
    pub(crate) fn unknown_name<'a>(
        kind: sculpt_topo::ItemKind,
        name: &str,
        known: impl IntoIterator<Item = &'a str>,
    ) -> Problem {
        Problem::UnknownName {
            kind,
            name: name.to_string(),
            closest: sculpt_topo::closest_names(name, known)
                .into_iter()
                .map(String::from)
                .collect(),
        }
    }
}

fn hint_text(hint: &str) -> String {
    if hint.is_empty() {
        String::new()
    } else {
        format!(" (hint: {hint})")
    }
}

impl ScenarioError {
    /// What kind of problem an [`ScenarioError::Invalid`] is (`None` for
    /// the other variants, whose variant is their kind).
    pub fn problem(&self) -> Option<&Problem> {
        match self {
            ScenarioError::Invalid { problem, .. } => Some(&**problem),
            _ => None,
        }
    }

    /// The place in a file this error points at, if it has one.
    pub fn location(&self) -> Option<&Location> {
        match self {
            ScenarioError::NotText { location, .. }
            | ScenarioError::Syntax { location, .. }
            | ScenarioError::Invalid { location, .. } => Some(location),
            _ => None,
        }
    }
}

/// `path` with `.` and `dir/..` removed (lexically), for messages:
/// `crates/x/../../scenarios/a.ron` → `scenarios/a.ron`.
pub(crate) fn normalise(path: &Path) -> PathBuf {
    let mut out: Vec<Component<'_>> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match out.last() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir | Component::Prefix(_)) => {}
                _ => out.push(c),
            },
            c => out.push(c),
        }
    }
    if out.is_empty() {
        PathBuf::from(".")
    } else {
        out.iter().collect()
    }
}

/// One scenario's text and the places of its values: makes located errors.
pub(crate) struct Places<'a> {
    /// The scenario file (normalised).
    pub file: &'a Path,
    /// Its values' places.
    pub spans: &'a Spans,
    /// Whether the scenario may name files to read (maps, points lists):
    /// false for an uploaded scenario ([`crate::Scenario::parse_uploaded`]).
    pub reads_files: bool,
    /// The most work an uploaded scenario's world may take (`None` for a
    /// file, whose `max_memory_gb` may raise the default).
    pub ceiling: Option<sculpt_topo::WorkLimits>,
}

impl Places<'_> {
    /// The place of the value at `path` (see [`Spans::locate`]).
    pub fn location(&self, path: &str) -> Location {
        let (line, column) = self.spans.locate(path);
        Location {
            file: self.file.to_path_buf(),
            line,
            column,
        }
    }

    /// An [`ScenarioError::Invalid`] at the value at `path`.
    pub fn invalid(
        &self,
        path: &str,
        problem: Problem,
        message: impl Into<String>,
        hint: impl Into<String>,
    ) -> ScenarioError {
        ScenarioError::Invalid {
            location: self.location(path),
            problem: Box::new(problem),
            message: message.into(),
            hint: hint.into(),
            source: None,
        }
    }

    /// An [`ScenarioError::Invalid`] at `path` with a cause.
    pub fn caused(
        &self,
        path: &str,
        message: impl Into<String>,
        source: impl Into<Cause>,
    ) -> ScenarioError {
        ScenarioError::Invalid {
            location: self.location(path),
            problem: Box::new(Problem::Load),
            message: message.into(),
            hint: String::new(),
            source: Some(source.into()),
        }
    }

    /// A run-time failure of the learner.
    pub fn learn(&self, source: LearnError) -> ScenarioError {
        ScenarioError::Learn {
            file: self.file.to_path_buf(),
            source: Box::new(source),
        }
    }

    /// A run-time failure of the world.
    pub fn world(&self, source: TopoError) -> ScenarioError {
        ScenarioError::World {
            file: self.file.to_path_buf(),
            source: Box::new(source),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_are_normalised_lexically() {
        for (given, want) in [
            ("crates/x/../../scenarios/a.ron", "scenarios/a.ron"),
            ("./a/./b.ron", "a/b.ron"),
            ("../a.ron", "../a.ron"),
            ("/r/../a.ron", "/a.ron"),
            ("a/..", "."),
        ] {
            assert_eq!(normalise(Path::new(given)), PathBuf::from(want), "{given}");
        }
    }
}
