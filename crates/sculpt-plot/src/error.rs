//! The one error type of the crate.

use sculpt_grid::Cell;
use thiserror::Error;

/// Why a figure could not be drawn.
///
/// Bad data is reported, never skipped or clamped: a NaN reward or a cell off
/// the map is a bug upstream that a figure should not hide.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum PlotError {
    /// A point or a censoring mark of a chart series has a non-finite
    /// coordinate.
    #[error("{item} {index} of series {series:?} is not finite: ({x}, {y})")]
    NonFinitePoint {
        /// Label of the series.
        series: String,
        /// `"point"` or `"mark"`.
        item: &'static str,
        /// Position of the point (or mark) in its slice.
        index: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
    },
    /// A point or a censoring mark lies outside the chart's fixed y range.
    #[error(
        "{item} {index} of series {series:?} has y = {y}, outside the fixed y range {lo}..{hi}"
    )]
    OutsideRange {
        /// Label of the series.
        series: String,
        /// `"point"` or `"mark"`.
        item: &'static str,
        /// Position of the point (or mark) in its slice.
        index: usize,
        /// Its y.
        y: f64,
        /// Bottom of the fixed range.
        lo: f64,
        /// Top of the fixed range.
        hi: f64,
    },
    /// A step series whose x goes backwards: it is not a function of x.
    #[error(
        "point {index} of step series {series:?} has x = {x}, before the previous point's x = {previous}: a step series needs non-decreasing x"
    )]
    Unsorted {
        /// Label of the series.
        series: String,
        /// Position of the offending point.
        index: usize,
        /// Its x.
        x: f64,
        /// The x of the point before it.
        previous: f64,
    },
    /// A vertical event marker at a non-finite x.
    #[error("event {label:?} is at a non-finite x: {x}")]
    NonFiniteEvent {
        /// Label of the event.
        label: String,
        /// Its x.
        x: f64,
    },
    /// An axis range that cannot be drawn: a fixed range that is not finite or
    /// empty, or data so large that the padded range overflows.
    #[error("the {axis} range {lo}..{hi} cannot be drawn: it needs finite ends with lo < hi")]
    InvalidRange {
        /// `"x"` or `"y"`.
        axis: &'static str,
        /// Bottom (or left) end.
        lo: f64,
        /// Top (or right) end.
        hi: f64,
    },
    /// A cell of the world figure lies outside its grid.
    #[error("{what} at {cell} is outside the {rows}x{cols} grid")]
    CellOutsideGrid {
        /// What the cell is, e.g. `cell 3 of path "(a) no advice"`.
        what: String,
        /// The cell.
        cell: Cell,
        /// Rows of the grid.
        rows: usize,
        /// Columns of the grid.
        cols: usize,
    },
    /// A quantile of a quartile chart is not finite.
    #[error("the {quantile} of {entry:?} in group {group:?} is not finite: {value}")]
    NonFiniteQuantile {
        /// Name of the group.
        group: String,
        /// Label of the entry.
        entry: String,
        /// `"q1"`, `"median"` or `"q3"`.
        quantile: &'static str,
        /// The value.
        value: f64,
    },
    /// Quartiles out of order: they must satisfy `q1 <= median <= q3`, and a
    /// quantile may be "not reached" (`None`) only if every quantile above it
    /// is too.
    #[error(
        "the quartiles of {entry:?} in group {group:?} are out of order: q1 {}, median {}, q3 {} (need q1 <= median <= q3, with only the upper ones not reached)",
        quantile_text(*.q1),
        quantile_text(*.median),
        quantile_text(*.q3)
    )]
    QuantilesOutOfOrder {
        /// Name of the group.
        group: String,
        /// Label of the entry.
        entry: String,
        /// First quartile (`None`: not reached).
        q1: Option<f64>,
        /// Median (`None`: not reached).
        median: Option<f64>,
        /// Third quartile (`None`: not reached).
        q3: Option<f64>,
    },
    /// The drawing backend failed (not expected when drawing into a string).
    #[error("rendering the {figure} failed: {message}")]
    Render {
        /// Which kind of figure, e.g. `"line chart"`.
        figure: &'static str,
        /// The backend's message.
        message: String,
    },
}

fn quantile_text(q: Option<f64>) -> String {
    q.map_or_else(|| "not reached".to_owned(), |v| v.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every message, as a user reads it. (Each variant is also returned by
    /// the drawing functions' tests, except `Render`, which a string backend
    /// cannot produce.)
    #[test]
    fn messages_name_the_place() {
        let cases = [
            (
                PlotError::NonFinitePoint {
                    series: "Q(s, a)".into(),
                    item: "mark",
                    index: 3,
                    x: 1.0,
                    y: f64::NAN,
                },
                "mark 3 of series \"Q(s, a)\" is not finite: (1, NaN)",
            ),
            (
                PlotError::OutsideRange {
                    series: "km".into(),
                    item: "point",
                    index: 0,
                    y: 1.5,
                    lo: 0.0,
                    hi: 1.0,
                },
                "point 0 of series \"km\" has y = 1.5, outside the fixed y range 0..1",
            ),
            (
                PlotError::Unsorted {
                    series: "km".into(),
                    index: 2,
                    x: 1.0,
                    previous: 3.0,
                },
                "point 2 of step series \"km\" has x = 1, before the previous point's x = 3: \
                 a step series needs non-decreasing x",
            ),
            (
                PlotError::NonFiniteEvent {
                    label: "advice 1".into(),
                    x: f64::INFINITY,
                },
                "event \"advice 1\" is at a non-finite x: inf",
            ),
            (
                PlotError::InvalidRange {
                    axis: "y",
                    lo: 1.0,
                    hi: 0.0,
                },
                "the y range 1..0 cannot be drawn: it needs finite ends with lo < hi",
            ),
            (
                PlotError::CellOutsideGrid {
                    what: "via point \"v1\"".into(),
                    cell: Cell::new(50, 3),
                    rows: 50,
                    cols: 100,
                },
                "via point \"v1\" at (50, 3) is outside the 50x100 grid",
            ),
            (
                PlotError::NonFiniteQuantile {
                    group: "sweeps".into(),
                    entry: "advice".into(),
                    quantile: "median",
                    value: f64::NAN,
                },
                "the median of \"advice\" in group \"sweeps\" is not finite: NaN",
            ),
            (
                PlotError::QuantilesOutOfOrder {
                    group: "sweeps".into(),
                    entry: "advice".into(),
                    q1: Some(3.0),
                    median: Some(2.5),
                    q3: None,
                },
                "the quartiles of \"advice\" in group \"sweeps\" are out of order: q1 3, \
                 median 2.5, q3 not reached (need q1 <= median <= q3, with only the upper \
                 ones not reached)",
            ),
            (
                PlotError::Render {
                    figure: "line chart",
                    message: "Bad layout".into(),
                },
                "rendering the line chart failed: Bad layout",
            ),
        ];
        for (err, message) in cases {
            assert_eq!(err.to_string(), message);
        }
    }
}
