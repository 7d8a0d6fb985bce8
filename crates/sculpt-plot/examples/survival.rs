//! Draws a small Kaplan–Meier-like chart, a quartile chart and a small world
//! as SVG.
//!
//! ```sh
//! cargo run -p sculpt-plot --example survival            # prints the sizes
//! cargo run -p sculpt-plot --example survival -- out/    # writes out/*.svg
//! ```
//!
//! With a directory as the first argument, the figures are written there as
//! `survival.svg`, `quartiles.svg` and `world.svg` (the directory is created
//! if needed); without one, only their sizes are printed.

// An example reports what it did on stdout.
#![allow(clippy::print_stdout)]

use std::error::Error;
use std::path::PathBuf;

use sculpt_grid::{Cell, Grid, Occupancy};
use sculpt_plot::{
    LineChart, Mark, PathSeries, QuartileChart, QuartileEntry, QuartileGroup, Series, SeriesStyle,
    WorldFigure, line_chart_svg, quartile_chart_svg, world_svg,
};

/// Two survival curves: the share of seeds whose route has not yet settled,
/// sweep by sweep; the ticks are seeds censored at the sweep budget.
fn survival_svg() -> Result<String, Box<dyn Error>> {
    let no_advice = [
        (0.0, 1.0),
        (60.0, 0.8),
        (85.0, 0.6),
        (110.0, 0.4),
        (150.0, 0.4),
    ];
    let advice = [(0.0, 1.0), (20.0, 0.6), (35.0, 0.2), (48.0, 0.0)];
    let series = [
        Series {
            label: "no advice",
            points: &no_advice,
            style: SeriesStyle::Step,
            marks: &[(150.0, 0.4)],
        },
        Series {
            label: "advice at sweep 15",
            points: &advice,
            style: SeriesStyle::Step,
            marks: &[],
        },
    ];
    let chart = LineChart {
        title: "Sweeps until the route settles (5 seeds)",
        x_label: "sweep",
        y_label: "share of seeds not settled",
        series: &series,
        events: &[(15.0, "advice")],
        y_range: Some((0.0, 1.0)),
        marks_label: Some("censored at the budget"),
    };
    Ok(line_chart_svg(&chart)?)
}

/// The same runs as medians and quartiles; without advice the third quartile
/// was not reached within 150 sweeps.
fn quartiles_svg() -> Result<String, Box<dyn Error>> {
    let sweeps = [
        QuartileEntry {
            label: "no advice",
            median: Some(110.0),
            q1: Some(85.0),
            q3: None,
            note: Some("2/5 not settled in 150"),
        },
        QuartileEntry {
            label: "advice",
            median: Some(35.0),
            q1: Some(20.0),
            q3: Some(35.0),
            note: None,
        },
    ];
    let groups = [QuartileGroup {
        name: "sweeps until the route settles",
        entries: &sweeps,
    }];
    let chart = QuartileChart {
        title: "Speed-up from advice",
        y_label: "sweeps (median, quartiles)",
        groups: &groups,
    };
    Ok(quartile_chart_svg(&chart)?)
}

/// A 12×12 world of four maps with a wall, a previous route drawn faint and
/// the current one on top.
fn world_figure_svg() -> Result<String, Box<dyn Error>> {
    let grid = Grid::from_fn(12, 12, |c| {
        if c.col == 6 && c.row < 8 {
            Occupancy::Obstacle
        } else {
            Occupancy::Free
        }
    });
    let before: Vec<Cell> = (1..11)
        .map(|r| Cell::new(r, 2))
        .chain((3..11).map(|c| Cell::new(10, c)))
        .collect();
    let now: Vec<Cell> = (1..10)
        .map(|r| Cell::new(r, 2))
        .chain((3..11).map(|c| Cell::new(9, c)))
        .collect();
    let via = [
        ("v0".to_owned(), Cell::new(1, 2)),
        ("v1".to_owned(), Cell::new(9, 2)),
        ("v2".to_owned(), Cell::new(9, 10)),
    ];
    let paths = [
        PathSeries {
            label: "before advice",
            cells: &before,
            dashed: false,
            faint: true,
        },
        PathSeries {
            label: "after advice",
            cells: &now,
            dashed: false,
            faint: false,
        },
    ];
    let marks = [Mark {
        label: "1",
        from: Cell::new(9, 2),
        to: Cell::new(9, 3),
    }];
    let fig = WorldFigure {
        title: "A small world",
        grid: &grid,
        map_rows: 6,
        map_cols: 6,
        via_points: &via,
        start: Cell::new(1, 2),
        target: Cell::new(9, 10),
        paths: &paths,
        marks: &marks,
    };
    Ok(world_svg(&fig)?)
}

fn main() -> Result<(), Box<dyn Error>> {
    let figures = [
        ("survival.svg", survival_svg()?),
        ("quartiles.svg", quartiles_svg()?),
        ("world.svg", world_figure_svg()?),
    ];
    match std::env::args_os().nth(1).map(PathBuf::from) {
        Some(dir) => {
            std::fs::create_dir_all(&dir)?;
            for (name, svg) in &figures {
                let path = dir.join(name);
                std::fs::write(&path, svg)?;
                println!("wrote {} ({} bytes)", path.display(), svg.len());
            }
        }
        None => {
            for (name, svg) in &figures {
                println!("{name}: {} bytes", svg.len());
            }
        }
    }
    Ok(())
}
