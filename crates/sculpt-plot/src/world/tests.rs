use super::*;
use crate::testing::{assert_texts, elements, polylines_in, text_y};
use sculpt_grid::Occupancy;

/// A 12×12 world of four 6×6 maps with a wall between the top two.
fn small_grid() -> Grid {
    Grid::from_fn(12, 12, |c| {
        if c.col == 6 && c.row < 4 {
            Occupancy::Obstacle
        } else {
            Occupancy::Free
        }
    })
}

/// The 4-connected cells from `from` to `to`: along the row first, then the
/// column.
fn line(from: Cell, to: Cell) -> Vec<Cell> {
    let mut cells = vec![from];
    let mut c = from;
    while c != to {
        if c.col != to.col {
            c.col = if c.col < to.col { c.col + 1 } else { c.col - 1 };
        } else {
            c.row = if c.row < to.row { c.row + 1 } else { c.row - 1 };
        }
        cells.push(c);
    }
    cells
}

fn path<'a>(label: &'a str, cells: &'a [Cell]) -> PathSeries<'a> {
    PathSeries {
        label,
        cells,
        dashed: false,
        faint: false,
    }
}

fn bare(grid: &Grid) -> WorldFigure<'_> {
    WorldFigure {
        title: "t",
        grid,
        map_rows: 0,
        map_cols: 0,
        via_points: &[],
        start: Cell::new(0, 0),
        target: Cell::new(grid.rows() - 1, grid.cols() - 1),
        paths: &[],
        marks: &[],
    }
}

const BLUE: &str = "#0072B2";
const VERMILLION: &str = "#D55E00";

#[test]
fn world_has_title_axes_legend_and_names() {
    let grid = small_grid();
    let via = vec![
        ("v1".to_owned(), Cell::new(1, 1)),
        ("v<2>&".to_owned(), Cell::new(10, 10)),
    ];
    let a = line(Cell::new(1, 1), Cell::new(10, 10));
    let b = [
        line(Cell::new(1, 1), Cell::new(8, 1)),
        line(Cell::new(8, 1), Cell::new(10, 10)),
    ]
    .concat();
    let paths = [
        path("(a) no advice", &a),
        PathSeries {
            dashed: true,
            ..path("(b) advice 1", &b)
        },
    ];
    let marks = [Mark {
        label: "1",
        from: Cell::new(7, 1),
        to: Cell::new(8, 1),
    }];
    let fig = WorldFigure {
        title: "Figure 4: paths",
        map_rows: 6,
        map_cols: 6,
        via_points: &via,
        start: Cell::new(1, 1),
        target: Cell::new(10, 10),
        paths: &paths,
        marks: &marks,
        ..bare(&grid)
    };
    let svg = world_svg(&fig).unwrap();
    assert_texts(
        &svg,
        &[
            "Figure 4: paths",
            "column",
            "row",
            "(a) no advice",
            "(b) advice 1",
            "start",
            "target",
            "via point",
            "advised pair",
            "v1",
            "v<2>&",
            "1",
        ],
    );
    assert!(svg.contains("v&lt;2&gt;&amp;"), "names are escaped");
    assert_eq!(svg, world_svg(&fig).unwrap(), "deterministic");
    // One solid polyline through all of path (a); path (b) in many dashes.
    let solid = polylines_in(&svg, BLUE);
    assert!(
        solid.iter().any(|p| p.points().len() == a.len()),
        "{solid:?}"
    );
    assert!(polylines_in(&svg, VERMILLION).len() > 5);
    // One inner map border each way.
    let borders = polylines_in(&svg, "#9A9A9A");
    assert_eq!(borders.len(), 1 + 1, "{borders:?}");
}

#[test]
fn world_row_zero_is_at_the_top() {
    let grid = Grid::new(10, 10);
    let via = [
        ("top".to_owned(), Cell::new(0, 0)),
        ("bottom".to_owned(), Cell::new(9, 0)),
        ("right".to_owned(), Cell::new(0, 9)),
    ];
    let fig = WorldFigure {
        via_points: &via,
        ..bare(&grid)
    };
    let svg = world_svg(&fig).unwrap();
    assert!(text_y(&svg, "top") < text_y(&svg, "bottom"));
    assert_eq!(text_y(&svg, "top"), text_y(&svg, "right"));
}

#[test]
fn world_edge_cases_do_not_panic() {
    let one = Grid::new(1, 1);
    let single = [Cell::new(0, 0)];
    let paths = [
        path("empty", &[]),
        PathSeries {
            dashed: true,
            ..path("single", &single)
        },
    ];
    let marks = [Mark {
        label: "self",
        from: Cell::new(0, 0),
        to: Cell::new(0, 0),
    }];
    let fig = WorldFigure {
        title: "1x1",
        map_rows: 50,
        map_cols: 50,
        paths: &paths,
        marks: &marks,
        ..bare(&one)
    };
    let svg = world_svg(&fig).unwrap();
    assert_texts(&svg, &["1x1", "empty", "single", "self", "column", "row"]);

    let tall = Grid::new(100, 1);
    let fig = WorldFigure {
        title: "tall",
        ..bare(&tall)
    };
    assert_texts(&world_svg(&fig).unwrap(), &["tall"]);
    // Cells thinner than a pixel still draw.
    let thin = Grid::new(2000, 1);
    let single = [Cell::new(5, 0)];
    let paths = [path("a", &single), path("b", &single)];
    let fig = WorldFigure {
        title: "thin",
        paths: &paths,
        ..bare(&thin)
    };
    assert_texts(&world_svg(&fig).unwrap(), &["thin", "a", "b"]);
}

#[test]
fn world_draws_a_loop() {
    let grid = Grid::new(6, 6);
    let cells = [
        line(Cell::new(0, 0), Cell::new(3, 3)),
        line(Cell::new(3, 3), Cell::new(3, 1)),
        line(Cell::new(3, 1), Cell::new(2, 1)),
        line(Cell::new(2, 1), Cell::new(2, 3)),
        line(Cell::new(2, 3), Cell::new(3, 3)),
    ]
    .concat();
    let paths = [path("loop", &cells)];
    let fig = WorldFigure {
        title: "Figure 3: a simple loop",
        paths: &paths,
        ..bare(&grid)
    };
    let svg = world_svg(&fig).unwrap();
    assert_texts(&svg, &["Figure 3: a simple loop", "loop"]);
    // One polyline through every revisited centre, in order: the first and
    // the fourth visit of (3, 3) are the same pixel.
    let lines = polylines_in(&svg, BLUE);
    let points = lines
        .iter()
        .map(|l| l.points())
        .max_by_key(Vec::len)
        .unwrap();
    assert_eq!(points.len(), cells.len());
    let visits: Vec<usize> = (0..cells.len())
        .filter(|&i| cells[i] == Cell::new(3, 3))
        .collect();
    assert!(visits.len() >= 2);
    assert!(visits.iter().all(|&i| points[i] == points[visits[0]]));
}

#[test]
fn faint_paths_are_thin_light_and_underneath() {
    let grid = Grid::new(8, 8);
    let old = line(Cell::new(0, 0), Cell::new(7, 7));
    let new = line(Cell::new(0, 0), Cell::new(7, 0));
    let single = [Cell::new(4, 4)];
    // The faint path is listed second but must be drawn first.
    let paths = [
        path("now", &new),
        PathSeries {
            faint: true,
            ..path("before", &old)
        },
        PathSeries {
            faint: true,
            ..path("a point", &single)
        },
    ];
    let fig = WorldFigure {
        paths: &paths,
        ..bare(&grid)
    };
    let svg = world_svg(&fig).unwrap();
    let faint = polylines_in(&svg, VERMILLION);
    let solid = polylines_in(&svg, BLUE);
    // The path itself and its legend key.
    assert_eq!(faint.len(), 2, "{faint:?}");
    assert_eq!(solid.len(), 2, "{solid:?}");
    for f in &faint {
        assert_eq!(f.attr("opacity"), Some("0.4"), "{f:?}");
        assert_eq!(f.attr("stroke-width"), Some("2"), "{f:?}");
    }
    for s in &solid {
        assert_eq!(s.attr("opacity"), Some("1"), "{s:?}");
        assert_eq!(s.attr("stroke-width"), Some("3"), "{s:?}");
    }
    let faint_at = svg.find(&format!("stroke=\"{VERMILLION}\"")).unwrap();
    let solid_at = svg.find(&format!("stroke=\"{BLUE}\"")).unwrap();
    assert!(faint_at < solid_at, "the faint path is drawn first");
    // A faint single cell is a light dot.
    let dots: Vec<_> = elements(&svg, "circle")
        .into_iter()
        .filter(|c| c.attr("fill") == Some("#009E73"))
        .collect();
    assert_eq!(dots.len(), 1, "{dots:?}");
    assert_eq!(dots[0].attr("opacity"), Some("0.4"));

    // Faint and dashed: light dashes.
    let paths = [PathSeries {
        faint: true,
        dashed: true,
        ..path("before", &old)
    }];
    let svg = world_svg(&WorldFigure {
        paths: &paths,
        ..bare(&grid)
    })
    .unwrap();
    let dashes = polylines_in(&svg, BLUE);
    assert!(dashes.len() > 3, "{dashes:?}");
    assert!(dashes.iter().all(|d| d.attr("opacity") == Some("0.4")));
}

#[test]
fn paths_are_offset_along_the_diagonal() {
    let grid = Grid::new(10, 10);
    let cells = line(Cell::new(5, 0), Cell::new(5, 9));
    let paths = [path("a", &cells), path("b", &cells)];
    let svg = world_svg(&WorldFigure {
        paths: &paths,
        ..bare(&grid)
    })
    .unwrap();
    let longest = |color| {
        polylines_in(&svg, color)
            .iter()
            .map(|l| l.points())
            .max_by_key(Vec::len)
            .unwrap()
    };
    let (a, b) = (longest(BLUE), longest(VERMILLION));
    // 68 px per cell, gap 0.4 cells: ±0.2 cells ≈ ±14 px on each axis; b is
    // right of a and (y up in data) above it.
    let (dx, dy) = (b[0].0 - a[0].0, b[0].1 - a[0].1);
    assert!((26..=28).contains(&dx), "{dx}");
    assert!((-28..=-26).contains(&dy), "{dy}");
}

#[test]
fn world_rejects_cells_outside_the_grid() {
    let grid = Grid::new(4, 4);
    let outside = [Cell::new(0, 0), Cell::new(4, 0)];
    let paths = [path("bad", &outside)];
    let fig = WorldFigure {
        paths: &paths,
        ..bare(&grid)
    };
    let err = world_svg(&fig).unwrap_err();
    assert_eq!(
        err,
        PlotError::CellOutsideGrid {
            what: "cell 1 of path \"bad\"".to_owned(),
            cell: Cell::new(4, 0),
            rows: 4,
            cols: 4
        }
    );
    assert_eq!(
        err.to_string(),
        "cell 1 of path \"bad\" at (4, 0) is outside the 4x4 grid"
    );

    let what = |fig: WorldFigure<'_>| match world_svg(&fig) {
        Err(PlotError::CellOutsideGrid { what, .. }) => what,
        other => panic!("{other:?}"),
    };
    let far = Cell::new(0, 9);
    assert_eq!(
        what(WorldFigure {
            start: far,
            ..bare(&grid)
        }),
        "the start"
    );
    assert_eq!(
        what(WorldFigure {
            target: far,
            ..bare(&grid)
        }),
        "the target"
    );
    let via = [("v".to_owned(), far)];
    assert_eq!(
        what(WorldFigure {
            via_points: &via,
            ..bare(&grid)
        }),
        "via point \"v\""
    );
    let from = [Mark {
        label: "1",
        from: far,
        to: Cell::new(0, 0),
    }];
    assert_eq!(
        what(WorldFigure {
            marks: &from,
            ..bare(&grid)
        }),
        "the state of mark \"1\""
    );
    let to = [Mark {
        label: "2",
        from: Cell::new(0, 0),
        to: far,
    }];
    assert_eq!(
        what(WorldFigure {
            marks: &to,
            ..bare(&grid)
        }),
        "the action's cell of mark \"2\""
    );
}

#[test]
fn obstacles_are_merged_into_horizontal_runs() {
    let grid = Grid::from_fn(3, 6, |c| match (c.row, c.col) {
        (0, _) => Occupancy::Obstacle,
        (1, 1 | 2 | 4) => Occupancy::Obstacle,
        _ => Occupancy::Free,
    });
    assert_eq!(obstacle_runs(&grid), vec![(0, 0, 5), (1, 1, 2), (1, 4, 4)]);

    // A 100×100 world with walls around its four maps stays small.
    let grid = Grid::from_fn(100, 100, |c| {
        let wall = |v: usize| v == 0 || v == 99 || v == 50;
        if wall(c.row) || (wall(c.col) && c.row % 50 != 25) {
            Occupancy::Obstacle
        } else {
            Occupancy::Free
        }
    });
    let runs = obstacle_runs(&grid).len();
    let fig = WorldFigure {
        map_rows: 50,
        map_cols: 50,
        ..bare(&grid)
    };
    let svg = world_svg(&fig).unwrap();
    let rects = svg.matches("<rect").count();
    assert!(rects <= runs + 10, "{rects} rects for {runs} runs");
    let dark = elements(&svg, "rect")
        .iter()
        .filter(|r| r.attr("fill") == Some("#4A4A4A"))
        .count();
    assert_eq!(dark, runs);
    assert!(svg.len() < 100_000, "{} bytes", svg.len());
}

#[test]
fn map_borders_every_map() {
    assert_eq!(borders(100, 50).collect::<Vec<_>>(), vec![50]);
    assert_eq!(borders(12, 6).collect::<Vec<_>>(), vec![6]);
    assert_eq!(borders(13, 6).collect::<Vec<_>>(), vec![6, 12]);
    assert_eq!(borders(12, 0).count(), 0);
    assert_eq!(borders(12, 50).count(), 0);
}

#[test]
fn world_cells_are_square() {
    for (rows, cols) in [(100, 100), (50, 100), (100, 50), (7, 3), (1, 1)] {
        let l = WorldLayout::new(rows, cols, &[]);
        let sx = f64::from(l.plot_w - 1) / cols as f64;
        let sy = f64::from(l.plot_h - 1) / rows as f64;
        assert!(
            (sx - sy).abs() * (rows.max(cols) as f64) < 1.0,
            "{rows}x{cols}: {sx} {sy}"
        );
        assert!(l.width <= 900 && l.height <= 900, "{l:?}");
    }
}

#[test]
fn paths_are_offset_symmetrically() {
    assert_eq!(path_offset(0, 1, 0.4), 0.0);
    assert_eq!(path_offset(0, 3, 0.4), -0.4);
    assert_eq!(path_offset(1, 3, 0.4), 0.0);
    assert_eq!(path_offset(2, 3, 0.4), 0.4);
    assert_eq!(path_offset(0, 2, 0.4), -0.2);
    assert_eq!(path_offset(1, 2, 0.4), 0.2);
}

#[test]
fn twin_marks_are_drawn_apart() {
    let grid = Grid::new(6, 6);
    let (a, b) = (Cell::new(2, 2), Cell::new(2, 3));
    let one = [Mark {
        label: "1",
        from: a,
        to: b,
    }];
    let twins = [
        one[0],
        Mark {
            label: "2",
            from: b,
            to: a,
        },
    ];
    let heads = |marks: &[Mark<'_>]| -> Vec<Vec<(i32, i32)>> {
        let svg = world_svg(&WorldFigure {
            marks,
            ..bare(&grid)
        })
        .unwrap();
        elements(&svg, "polygon")
            .iter()
            .map(|p| p.points())
            .collect()
    };
    // A horizontal arrow: the head's tip is on the centre line alone, moved
    // up (to its left) by the twin offset when its reverse is advised too.
    let alone = heads(&one)[0][0];
    let twin = heads(&twins)[0][0];
    assert_eq!(twin.0, alone.0);
    assert_eq!(twin.1, alone.1 - TWIN_OFFSET_PX as i32);
}
