//! Named points (via-points and visual features) and their small text list
//! format.

use sculpt_grid::Cell;

use crate::{ItemKind, TopoError};

/// A named point at a global cell: a via-point or a visual feature, before
/// validation against a world.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PointSpec {
    /// Unique name within its kind: letters, digits, `_` and `-`.
    pub name: String,
    /// Global cell, `(row, col)` with `(0, 0)` the world's top-left cell.
    pub cell: Cell,
}

impl PointSpec {
    /// A point named `name` at `(row, col)`.
    pub fn new(name: impl Into<String>, row: usize, col: usize) -> PointSpec {
        PointSpec {
            name: name.into(),
            cell: Cell::new(row, col),
        }
    }
}

/// The via-points and features of a points list.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PointList {
    /// Via-points, in file order.
    pub via_points: Vec<PointSpec>,
    /// Visual features, in file order.
    pub features: Vec<PointSpec>,
}

/// Whether `name` is a valid via-point or feature name.
pub(crate) fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

impl PointList {
    /// Parses a points list: one item per line, `via NAME ROW COL` or
    /// `feature NAME ROW COL` (global 0-based row and column), fields
    /// separated by spaces or tabs; blank lines and lines starting with `#`
    /// are ignored. `source_name` (a file name) is used in error messages,
    /// which read `source:line: message`.
    ///
    /// Names are checked here for their characters; uniqueness and
    /// placement are checked when a world is built.
    pub fn parse(text: &str, source_name: &str) -> Result<PointList, TopoError> {
        let mut list = PointList::default();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let err = |message: String| TopoError::Points {
                source_name: source_name.to_string(),
                line: i + 1,
                message,
            };
            let fields: Vec<&str> = line.split_whitespace().collect();
            let (kind, target) = match fields[0] {
                "via" => (ItemKind::ViaPoint, &mut list.via_points),
                "feature" => (ItemKind::Feature, &mut list.features),
                other => {
                    return Err(err(format!(
                        "unknown item {other:?}: expected `via NAME ROW COL` or `feature NAME ROW COL`"
                    )));
                }
            };
            if fields.len() != 4 {
                return Err(err(format!(
                    "expected 4 fields `{} NAME ROW COL`, found {}",
                    fields[0],
                    fields.len()
                )));
            }
            let name = fields[1];
            if !valid_name(name) {
                return Err(err(format!(
                    "invalid {kind} name {name:?}: use letters, digits, '_' and '-'"
                )));
            }
            let number = |what: &str, s: &str| {
                s.parse::<usize>()
                    .map_err(|_| err(format!("{what} {s:?} is not a non-negative integer")))
            };
            let row = number("row", fields[2])?;
            let col = number("column", fields[3])?;
            target.push(PointSpec::new(name, row, col));
        }
        Ok(list)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_reports_lines() {
        let list =
            PointList::parse("# a world\nvia start 3 4\n\nfeature poster 10 12\n", "<t>").unwrap();
        assert_eq!(list.via_points, [PointSpec::new("start", 3, 4)]);
        assert_eq!(list.features, [PointSpec::new("poster", 10, 12)]);
        for (text, needle) in [
            ("via a 1\n", "<t>:1: expected 4 fields"),
            ("\nvia a 1 x\n", "<t>:2: column \"x\""),
            ("door a 1 2\n", "<t>:1: unknown item \"door\""),
            ("via a.b 1 2\n", "<t>:1: invalid via-point name"),
            ("via a -1 2\n", "<t>:1: row \"-1\""),
        ] {
            let msg = PointList::parse(text, "<t>").unwrap_err().to_string();
            assert!(
                msg.starts_with(needle),
                "{msg:?} should start with {needle:?}"
            );
        }
    }
}
