//! The text map format: one line per row, `#` obstacle, `.` free.

use std::fs;
use std::path::Path;

use crate::error::GridError;
use crate::grid::{Grid, MAX_CELLS, Occupancy};

/// The source name that [`Grid::parse_text`] reports in its errors.
pub const TEXT_SOURCE_NAME: &str = "<text>";

impl Grid {
    /// Parses a text map (format below); errors name
    /// the source [`TEXT_SOURCE_NAME`] (`<text>`).
    ///
    /// # Errors
    /// [`GridError::TextEmpty`], [`GridError::TextUnexpectedChar`],
    /// [`GridError::TextRaggedRow`], [`GridError::TextBlankLine`] or
    /// [`GridError::TooLarge`].
    ///
    /// # Format
    ///
    /// The format, exactly:
    ///
    /// - Each line of the map is one row, top row first; each character is one
    ///   cell, leftmost column first: `#` is an obstacle, `.` is free.
    /// - Every row has as many cells as the first.
    /// - Lines are separated by `\n`; a `\r` just before it (CRLF files) is
    ///   ignored.
    /// - A line whose first character is `;` is a comment and is ignored,
    ///   wherever it appears.
    /// - Empty lines at the end are ignored. An empty line before a row is an
    ///   error, and so is a line of spaces: whitespace is not a cell.
    /// - Any other character is an error naming its line and column (1-based,
    ///   in characters).
    ///
    /// [`Grid`]'s `Display` prints this format, so `Grid::parse_text(&g.to_string())`
    /// gives back `g`.
    pub fn parse_text(src: &str) -> Result<Grid, GridError> {
        Grid::parse_text_named(src, TEXT_SOURCE_NAME)
    }

    /// As [`Grid::parse_text`], with errors naming `source` (a file name, or
    /// any label).
    ///
    /// # Errors
    /// As [`Grid::parse_text`].
    pub fn parse_text_named(src: &str, source: impl AsRef<Path>) -> Result<Grid, GridError> {
        parse(src, source.as_ref())
    }
}

/// Reads and parses a text map file.
///
/// # Errors
/// [`GridError::Io`] if the file cannot be read, [`GridError::TextNotUtf8`]
/// if it is not UTF-8, else as [`Grid::parse_text`].
pub fn load_text(path: impl AsRef<Path>) -> Result<Grid, GridError> {
    let path = path.as_ref();
    let bytes = fs::read(path).map_err(|source| GridError::Io {
        path: path.to_owned(),
        source,
    })?;
    let src = std::str::from_utf8(&bytes).map_err(|e| {
        let offset = e.valid_up_to();
        // The prefix is valid UTF-8 by construction.
        let prefix = String::from_utf8_lossy(&bytes[..offset]);
        let line = prefix.matches('\n').count() + 1;
        let line_start = prefix.rfind('\n').map_or(0, |i| i + 1);
        let column = prefix[line_start..].chars().count() + 1;
        GridError::TextNotUtf8 {
            path: path.to_owned(),
            offset,
            line,
            column,
        }
    })?;
    parse(src, path)
}

fn parse(src: &str, path: &Path) -> Result<Grid, GridError> {
    let mut obstacle: Vec<bool> = Vec::new();
    // (cells per row, line of the first row)
    let mut width: Option<(usize, usize)> = None;
    let mut rows = 0usize;
    let mut pending_blank: Option<usize> = None;

    for (i, raw) in src.split('\n').enumerate() {
        let line_no = i + 1;
        let line = raw.strip_suffix('\r').unwrap_or(raw);
        if line.starts_with(';') {
            continue;
        }
        if line.is_empty() {
            pending_blank.get_or_insert(line_no);
            continue;
        }
        if let Some(blank) = pending_blank {
            return Err(GridError::TextBlankLine {
                path: path.to_owned(),
                line: blank,
            });
        }
        let start = obstacle.len();
        for (j, ch) in line.chars().enumerate() {
            match ch {
                '#' => obstacle.push(true),
                '.' => obstacle.push(false),
                found => {
                    return Err(GridError::TextUnexpectedChar {
                        path: path.to_owned(),
                        line: line_no,
                        column: j + 1,
                        found,
                    });
                }
            }
        }
        let len = obstacle.len() - start;
        match width {
            None => width = Some((len, line_no)),
            Some((expected, first_line)) if expected != len => {
                return Err(GridError::TextRaggedRow {
                    path: path.to_owned(),
                    line: line_no,
                    len,
                    expected,
                    first_line,
                });
            }
            Some(_) => {}
        }
        rows += 1;
        if obstacle.len() > MAX_CELLS {
            return Err(GridError::TooLarge {
                path: path.to_owned(),
                rows: rows as u64,
                cols: len as u64,
            });
        }
    }

    let Some((cols, _)) = width else {
        return Err(GridError::TextEmpty {
            path: path.to_owned(),
        });
    };
    Ok(Grid::from_fn(rows, cols, |c| {
        if obstacle[c.row * cols + c.col] {
            Occupancy::Obstacle
        } else {
            Occupancy::Free
        }
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Cell;

    #[test]
    fn parses_rows_comments_crlf_and_trailing_blank_lines() {
        let g = Grid::parse_text("; a comment\r\n#..\r\n; between rows\r\n.#.\r\n\r\n\n").unwrap();
        assert_eq!((g.rows(), g.cols()), (2, 3));
        assert!(!g.is_free(Cell::new(0, 0)));
        assert!(g.is_free(Cell::new(0, 1)));
        assert!(!g.is_free(Cell::new(1, 1)));
        assert_eq!(g.to_string(), "#..\n.#.\n");
    }

    #[test]
    fn no_final_newline_is_fine() {
        let g = Grid::parse_text("..\n.#").unwrap();
        assert_eq!(g.to_string(), "..\n.#\n");
    }

    #[test]
    fn blank_line_inside_is_an_error() {
        let err = Grid::parse_text("..\n\n..\n").unwrap_err();
        assert!(
            matches!(err, GridError::TextBlankLine { line: 2, .. }),
            "{err:?}"
        );
        let err = Grid::parse_text("\n..\n").unwrap_err();
        assert!(
            matches!(err, GridError::TextBlankLine { line: 1, .. }),
            "{err:?}"
        );
    }

    #[test]
    fn columns_count_characters() {
        let err = Grid::parse_text("..\n.é\n").unwrap_err();
        assert!(
            matches!(
                err,
                GridError::TextUnexpectedChar {
                    line: 2,
                    column: 2,
                    found: 'é',
                    ..
                }
            ),
            "{err:?}"
        );
    }

    #[test]
    fn only_comments_is_empty() {
        let err = Grid::parse_text("; nothing\n\n").unwrap_err();
        assert!(matches!(err, GridError::TextEmpty { .. }), "{err:?}");
    }
}
