//! sculpt's figures as SVG text, for any front end (the `cargo xtask`
//! runner, a browser advisor) to draw the same pictures.
//!
//! - [`world_svg`]: the world ([`WorldFigure`]): obstacles, maps, via
//!   points, start and target, the paths taken ([`PathSeries`], solid, dashed
//!   or faint) and the advised pairs ([`Mark`]) — the paper's Figures 2–4.
//! - [`line_chart_svg`]: a [`LineChart`] of [`Series`] drawn as lines, dashed
//!   lines or right-continuous steps ([`SeriesStyle`]), with censoring ticks,
//!   vertical event markers and an optional fixed y range — user rewards and
//!   Q-values sweep by sweep (Figures 5 and 6), Kaplan–Meier survival curves.
//! - [`quartile_chart_svg`]: a [`QuartileChart`]: per entry a median dot and
//!   a q1–q3 whisker, with quantiles not reached within the budget
//!   (censored) drawn as arrows past the top of the axis.
//!
//! Pure and deterministic: every function takes plain data and returns the
//! SVG text (same input, same bytes); nothing here reads or writes files, and
//! nothing computes statistics — the caller passes medians, quartiles and
//! survival points ready to draw. Text is emitted as SVG `<text>` elements
//! laid out with plotters' built-in width estimate, so no font is needed to
//! draw; the viewer renders the text in its own `sans-serif`.
//!
//! Bad data is an error ([`PlotError`]), never skipped, clamped or a panic: a
//! NaN reward or a cell off the map is a bug upstream that a figure should
//! not hide.
//!
//! # Example
//!
//! A survival curve: the share of seeds still without their final path after
//! each sweep, with one seed censored at sweep 40.
//!
//! ```
//! use sculpt_plot::{LineChart, Series, SeriesStyle, line_chart_svg};
//!
//! let survival = [(0.0, 1.0), (12.0, 0.75), (30.0, 0.5), (55.0, 0.5)];
//! let series = [Series {
//!     label: "advice",
//!     points: &survival,
//!     style: SeriesStyle::Step,
//!     marks: &[(40.0, 0.5)],
//! }];
//! let chart = LineChart {
//!     title: "Sweeps to the final path",
//!     x_label: "sweep",
//!     y_label: "share of seeds not settled",
//!     series: &series,
//!     events: &[],
//!     y_range: Some((0.0, 1.0)),
//!     marks_label: Some("censored"),
//! };
//! let svg = line_chart_svg(&chart)?;
//! assert!(svg.starts_with("<svg") && svg.contains("censored"));
//! assert_eq!(svg, line_chart_svg(&chart)?, "same input, same bytes");
//!
//! // Bad data is an error naming the series and the point.
//! let bad = [(0.0, 1.0), (f64::NAN, 0.5)];
//! let series = [Series::new("advice", &bad)];
//! let err = line_chart_svg(&LineChart { series: &series, ..chart }).unwrap_err();
//! assert_eq!(err.to_string(), "point 1 of series \"advice\" is not finite: (NaN, 0.5)");
//! # Ok::<(), sculpt_plot::PlotError>(())
//! ```

#![deny(missing_docs)]
#![forbid(unsafe_code)]

mod axis;
mod canvas;
mod error;
mod legend;
mod line;
mod markers;
mod quartile;
#[cfg(test)]
mod testing;
mod world;

pub use error::PlotError;
pub use line::{LineChart, Series, SeriesStyle, line_chart_svg};
pub use quartile::{QuartileChart, QuartileEntry, QuartileGroup, quartile_chart_svg};
pub use world::{Mark, PathSeries, WorldFigure, world_svg};
