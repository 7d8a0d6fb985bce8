//! The crate's one error type: every problem with a scenario, located as
//! `file:line:column`.

use std::fmt;
use std::path::PathBuf;

/// A scenario that cannot be loaded or replayed: where, what, and how to fix
/// it. Displays as `file:line:column: message (hint: …)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScenarioError {
    /// The scenario file.
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is wrong.
    pub message: String,
    /// How to fix it (may be empty).
    pub hint: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: {}",
            self.file.display(),
            self.line,
            self.column,
            self.message
        )?;
        if !self.hint.is_empty() {
            write!(f, " (hint: {})", self.hint)?;
        }
        Ok(())
    }
}

impl std::error::Error for ScenarioError {}

/// Locates errors in one scenario's text: semantic errors carry no span of
/// their own, so they point at the first occurrence of the offending item
/// (a quoted name, a key) in the file, or at its start.
pub(crate) struct Locator<'a> {
    pub file: &'a std::path::Path,
    pub text: &'a str,
}

impl Locator<'_> {
    /// An error at 1-based `line:column`.
    pub fn at(
        &self,
        line: usize,
        column: usize,
        message: impl Into<String>,
        hint: impl Into<String>,
    ) -> ScenarioError {
        ScenarioError {
            file: self.file.to_path_buf(),
            line: line.max(1),
            column: column.max(1),
            message: message.into(),
            hint: hint.into(),
        }
    }

    /// An error at the first occurrence of `needle` (e.g. `"hall-x"` with
    /// its quotes, or `gamma:`), or at 1:1.
    pub fn near(
        &self,
        needle: &str,
        message: impl Into<String>,
        hint: impl Into<String>,
    ) -> ScenarioError {
        let (line, column) = self.position_of(needle).unwrap_or((1, 1));
        self.at(line, column, message, hint)
    }

    /// An error at the `n`-th (0-based) occurrence of `needle`, or at the
    /// first, or at 1:1.
    pub fn nth(
        &self,
        needle: &str,
        n: usize,
        message: impl Into<String>,
        hint: impl Into<String>,
    ) -> ScenarioError {
        match self.text.match_indices(needle).nth(n) {
            Some((offset, _)) => {
                let (line, column) = line_column(self.text, offset);
                self.at(line, column, message, hint)
            }
            None => self.near(needle, message, hint),
        }
    }

    /// An error at a quoted name `"name"`.
    pub fn name(
        &self,
        name: &str,
        message: impl Into<String>,
        hint: impl Into<String>,
    ) -> ScenarioError {
        self.near(&format!("\"{name}\""), message, hint)
    }

    fn position_of(&self, needle: &str) -> Option<(usize, usize)> {
        let offset = self.text.find(needle)?;
        Some(line_column(self.text, offset))
    }
}

/// 1-based line and column (in characters) of byte `offset` in `text`.
pub(crate) fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}
