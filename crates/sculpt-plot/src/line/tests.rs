use super::*;
use crate::testing::{assert_texts, elements, polylines_in, texts};

const BLUE: &str = "#0072B2";
const VERMILLION: &str = "#D55E00";

fn chart<'a>(series: &'a [Series<'a>]) -> LineChart<'a> {
    LineChart {
        title: "t",
        x_label: "x",
        y_label: "y",
        series,
        events: &[],
        y_range: None,
        marks_label: None,
    }
}

fn step<'a>(label: &'a str, points: &'a [(f64, f64)]) -> Series<'a> {
    Series {
        style: SeriesStyle::Step,
        ..Series::new(label, points)
    }
}

/// The pixel rows of the horizontal grid lines, top first.
fn grid_rows(svg: &str) -> Vec<i32> {
    let mut rows: Vec<i32> = elements(svg, "line")
        .iter()
        .filter(|l| l.attr("stroke") == Some("#DDDDDD") && l.num("y1") == l.num("y2"))
        .map(|l| l.num("y1") as i32)
        .collect();
    rows.sort_unstable();
    rows
}

/// The polyline in `color` with the most points (the series, not its legend
/// key).
fn longest(svg: &str, color: &str) -> Vec<(i32, i32)> {
    polylines_in(svg, color)
        .iter()
        .map(|l| l.points())
        .max_by_key(Vec::len)
        .unwrap_or_default()
}

#[test]
fn line_chart_has_title_axes_legend_and_events() {
    let r: Vec<(f64, f64)> = (0..200)
        .map(|i| (i as f64, (i as f64 / 20.0).sin()))
        .collect();
    let q = [(120.0, 0.5), (150.0, 0.75)];
    let series = [Series::new("r_v(s, a')", &r), Series::new("Q(s, a')", &q)];
    let chart = LineChart {
        title: "Figure 5: user reward",
        x_label: "sweep",
        y_label: "user reward",
        events: &[(120.0, "advice 1"), (160.0, "advice 2")],
        ..chart(&series)
    };
    let svg = line_chart_svg(&chart).unwrap();
    assert_texts(
        &svg,
        &[
            "Figure 5: user reward",
            "sweep",
            "user reward",
            "r_v(s, a')",
            "Q(s, a')",
            "advice 1",
            "advice 2",
        ],
    );
    assert_eq!(svg, line_chart_svg(&chart).unwrap(), "deterministic");
    // One polyline through all 200 points; dots only on the short series.
    assert_eq!(longest(&svg, BLUE).len(), r.len());
    let dots = |fill: &str| {
        elements(&svg, "circle")
            .iter()
            .filter(|c| c.attr("fill") == Some(fill))
            .count()
    };
    assert_eq!(dots(BLUE), 0);
    assert_eq!(dots(VERMILLION), q.len());
}

#[test]
fn line_chart_edge_cases() {
    let single = [(3.0, 2.0)];
    let flat = [(0.0, 1.0), (5.0, 1.0)];
    let series = [
        Series::new("empty", &[]),
        Series::new("single", &single),
        Series::new("flat", &flat),
        step("step single", &single),
    ];
    let edges = LineChart {
        title: "edges",
        ..chart(&series)
    };
    assert_texts(
        &line_chart_svg(&edges).unwrap(),
        &["edges", "empty", "single", "flat", "step single"],
    );

    let nothing = LineChart {
        title: "nothing",
        events: &[(1.0, "only an event")],
        ..chart(&[])
    };
    assert_texts(
        &line_chart_svg(&nothing).unwrap(),
        &["nothing", "only an event"],
    );
    let empty = LineChart {
        events: &[],
        ..nothing
    };
    assert_texts(&line_chart_svg(&empty).unwrap(), &["nothing", "x", "y"]);
    let fixed_empty = LineChart {
        y_range: Some((0.0, 1.0)),
        ..empty
    };
    assert_texts(
        &line_chart_svg(&fixed_empty).unwrap(),
        &["nothing", "0", "1"],
    );
}

#[test]
fn step_vertices_go_across_then_down() {
    assert_eq!(step_vertices(&[]), vec![]);
    assert_eq!(step_vertices(&[(1.0, 2.0)]), vec![(1.0, 2.0)]);
    assert_eq!(
        step_vertices(&[(0.0, 1.0), (1.0, 0.5), (3.0, 0.2)]),
        vec![(0.0, 1.0), (1.0, 1.0), (1.0, 0.5), (3.0, 0.5), (3.0, 0.2)]
    );
    // Two events at one time: one vertical drop; a level carried on: one
    // horizontal run, no repeated vertex.
    assert_eq!(
        step_vertices(&[(0.0, 1.0), (2.0, 0.8), (2.0, 0.6), (5.0, 0.6)]),
        vec![(0.0, 1.0), (2.0, 1.0), (2.0, 0.8), (2.0, 0.6), (5.0, 0.6)]
    );
    // Rising steps (a cumulative incidence) work the same way.
    assert_eq!(
        step_vertices(&[(0.0, 0.0), (1.0, 0.5)]),
        vec![(0.0, 0.0), (1.0, 0.0), (1.0, 0.5)]
    );
}

#[test]
fn a_step_series_is_drawn_across_then_down_on_a_fixed_axis() {
    let km = [(0.0, 1.0), (1.0, 0.5), (2.0, 0.25), (3.0, 0.25)];
    let series = [step("km", &km), Series::new("same points, joined", &km)];
    let svg = line_chart_svg(&LineChart {
        y_range: Some((0.0, 1.0)),
        ..chart(&series)
    })
    .unwrap();
    let s = longest(&svg, BLUE);
    assert_eq!(s.len(), 6, "{s:?}");
    // Across, down, across, down, across.
    for (i, pair) in s.windows(2).enumerate() {
        if i % 2 == 0 {
            assert_eq!(pair[0].1, pair[1].1, "segment {i} is horizontal: {s:?}");
            assert!(pair[0].0 < pair[1].0, "and goes right: {s:?}");
        } else {
            assert_eq!(pair[0].0, pair[1].0, "segment {i} is vertical: {s:?}");
            assert!(pair[0].1 < pair[1].1, "and goes down: {s:?}");
        }
    }
    // The plain line joins the same points directly: the step's vertices 0,
    // 2, 4 and 5.
    let line = longest(&svg, VERMILLION);
    assert_eq!(line, vec![s[0], s[2], s[4], s[5]]);
    // The fixed range: the top grid line is y = 1, the bottom one y = 0, and
    // 0.5 is half-way.
    let rows = grid_rows(&svg);
    let (top, bottom) = (rows[0], rows[rows.len() - 1]);
    assert_eq!(s[0].1, top);
    assert!((s[2].1 - (top + bottom) / 2).abs() <= 1, "{s:?} {rows:?}");
    // No dots on a step series.
    assert!(
        !elements(&svg, "circle")
            .iter()
            .any(|c| c.attr("fill") == Some(BLUE))
    );
}

#[test]
fn marks_are_ticks_on_the_curve() {
    let km = [(0.0, 1.0), (1.0, 0.5), (2.0, 0.25)];
    let series = [Series {
        marks: &[(1.5, 0.5)],
        ..step("km", &km)
    }];
    let with_label = LineChart {
        y_range: Some((0.0, 1.0)),
        marks_label: Some("censored"),
        ..chart(&series)
    };
    let svg = line_chart_svg(&with_label).unwrap();
    let s = longest(&svg, BLUE);
    let ticks: Vec<Vec<(i32, i32)>> = polylines_in(&svg, BLUE)
        .iter()
        .map(|l| l.points())
        .filter(|p| p.len() == 2 && p[0].0 == p[1].0)
        .collect();
    assert_eq!(ticks.len(), 1, "{ticks:?}");
    let tick = &ticks[0];
    assert_eq!(tick[1].1 - tick[0].1, 10, "{tick:?}");
    // Centred on the level 0.5 between x = 1 and x = 2.
    let (x1, x2, level) = (s[1].0, s[3].0, s[2].1);
    assert!((tick[0].0 - (x1 + x2) / 2).abs() <= 1, "{tick:?} {s:?}");
    assert_eq!((tick[0].1 + tick[1].1) / 2, level, "{tick:?} {s:?}");
    assert_texts(&svg, &["censored"]);

    // No legend entry without a label, or without marks.
    let no_label = LineChart {
        marks_label: None,
        ..with_label
    };
    assert!(!texts(&line_chart_svg(&no_label).unwrap()).contains(&"censored".to_owned()));
    let unmarked = [step("km", &km)];
    let no_marks = LineChart {
        series: &unmarked,
        ..with_label
    };
    assert!(!texts(&line_chart_svg(&no_marks).unwrap()).contains(&"censored".to_owned()));
}

#[test]
fn marks_count_in_the_automatic_range() {
    let points = [(0.0, 0.0), (1.0, 1.0)];
    let series = [Series {
        marks: &[(10.0, 5.0)],
        ..Series::new("s", &points)
    }];
    let svg = line_chart_svg(&chart(&series)).unwrap();
    let texts = texts(&svg);
    assert!(texts.contains(&"10".to_owned()), "{texts:?}");
    assert!(texts.contains(&"5".to_owned()), "{texts:?}");
}

#[test]
fn a_dashed_series_is_dashed() {
    let points = [(0.0, 0.0), (10.0, 1.0)];
    let series = [
        Series {
            style: SeriesStyle::Dashed,
            ..Series::new("dashed", &points)
        },
        Series::new("solid", &points),
    ];
    let svg = line_chart_svg(&chart(&series)).unwrap();
    // The series' dashes and the legend key's.
    let dashes = polylines_in(&svg, BLUE);
    assert!(dashes.len() > 20, "{}", dashes.len());
    assert!(dashes.iter().all(|d| d.points().len() == 2));
    assert_eq!(polylines_in(&svg, VERMILLION).len(), 2, "line and key");
}

#[test]
fn line_chart_rejects_non_finite_data() {
    for bad in [(f64::NAN, 1.0), (1.0, f64::NAN), (1.0, f64::INFINITY)] {
        let points = [(0.0, 0.0), bad];
        let series = [Series::new("bad", &points)];
        let err = line_chart_svg(&chart(&series)).unwrap_err();
        assert!(
            matches!(&err, PlotError::NonFinitePoint { series, item: "point", index: 1, .. } if series == "bad"),
            "{err:?}"
        );
        assert!(err.to_string().contains("\"bad\""), "{err}");
        let series = [Series {
            marks: &[(0.5, 0.5), (0.5, 0.5), bad],
            ..Series::new("marked", &[])
        }];
        let err = line_chart_svg(&chart(&series)).unwrap_err();
        assert!(
            matches!(
                &err,
                PlotError::NonFinitePoint {
                    item: "mark",
                    index: 2,
                    ..
                }
            ),
            "{err:?}"
        );
    }
    let err = line_chart_svg(&LineChart {
        events: &[(f64::NAN, "e")],
        ..chart(&[])
    })
    .unwrap_err();
    assert!(
        matches!(&err, PlotError::NonFiniteEvent { label, x } if label == "e" && x.is_nan()),
        "{err:?}"
    );
    assert_eq!(err.to_string(), "event \"e\" is at a non-finite x: NaN");
}

#[test]
fn a_step_series_must_not_go_back() {
    let back = [(0.0, 1.0), (2.0, 0.5), (2.0, 0.4), (1.0, 0.2)];
    let series = [step("km", &back)];
    let err = line_chart_svg(&chart(&series)).unwrap_err();
    assert_eq!(
        err,
        PlotError::Unsorted {
            series: "km".to_owned(),
            index: 3,
            x: 1.0,
            previous: 2.0
        }
    );
    // A line may go back (a loop in a phase plot, say).
    let series = [Series::new("line", &back)];
    assert!(line_chart_svg(&chart(&series)).is_ok());
}

#[test]
fn a_fixed_range_is_checked_and_holds_the_data() {
    let points = [(0.0, 1.0), (1.0, 0.5)];
    let series = [Series::new("s", &points)];
    for bad in [
        (1.0, 0.0),
        (0.5, 0.5),
        (f64::NAN, 1.0),
        (0.0, f64::INFINITY),
    ] {
        let err = line_chart_svg(&LineChart {
            y_range: Some(bad),
            ..chart(&series)
        })
        .unwrap_err();
        assert!(
            matches!(err, PlotError::InvalidRange { axis: "y", .. }),
            "{bad:?}: {err:?}"
        );
    }
    let err = line_chart_svg(&LineChart {
        y_range: Some((0.0, 0.9)),
        ..chart(&series)
    })
    .unwrap_err();
    assert_eq!(
        err,
        PlotError::OutsideRange {
            series: "s".to_owned(),
            item: "point",
            index: 0,
            y: 1.0,
            lo: 0.0,
            hi: 0.9
        }
    );
    let marked = [Series {
        marks: &[(0.5, -0.1)],
        ..Series::new("s", &points)
    }];
    let err = line_chart_svg(&LineChart {
        y_range: Some((0.0, 1.0)),
        ..chart(&marked)
    })
    .unwrap_err();
    assert!(
        matches!(
            err,
            PlotError::OutsideRange {
                item: "mark",
                index: 0,
                ..
            }
        ),
        "{err:?}"
    );
    // The ends are inside.
    assert!(
        line_chart_svg(&LineChart {
            y_range: Some((0.5, 1.0)),
            ..chart(&series)
        })
        .is_ok()
    );
}

#[test]
fn data_too_large_to_pad_is_an_error() {
    let points = [(0.0, -f64::MAX), (1.0, f64::MAX)];
    let series = [Series::new("huge", &points)];
    let err = line_chart_svg(&chart(&series)).unwrap_err();
    assert!(
        matches!(err, PlotError::InvalidRange { axis: "y", .. }),
        "{err:?}"
    );
    let points = [(-f64::MAX, 0.0), (f64::MAX, 1.0)];
    let series = [Series::new("wide", &points)];
    let err = line_chart_svg(&chart(&series)).unwrap_err();
    assert!(
        matches!(err, PlotError::InvalidRange { axis: "x", .. }),
        "{err:?}"
    );
}

#[test]
fn extreme_finite_values_draw_or_fail_cleanly() {
    let values = [
        0.0,
        -0.0,
        f64::MIN_POSITIVE,
        5e-324,
        1e-12,
        1.0 + f64::EPSILON,
        -1e300,
        1e300,
        f64::MAX / 4.0,
        -f64::MAX,
        f64::MAX,
    ];
    for &a in &values {
        for &b in &values {
            for style in [SeriesStyle::Line, SeriesStyle::Step, SeriesStyle::Dashed] {
                let points = [(a, b), (b.abs(), a)];
                let series = [Series {
                    style,
                    marks: &[(a, a)],
                    ..Series::new("s", &points)
                }];
                let events = [(b, "e")];
                let result = line_chart_svg(&LineChart {
                    events: &events,
                    ..chart(&series)
                });
                match result {
                    Ok(svg) => assert!(svg.ends_with("</svg>\n"), "{a} {b}"),
                    Err(PlotError::InvalidRange { .. } | PlotError::Unsorted { .. }) => {}
                    Err(other) => panic!("{a} {b} {style:?}: {other}"),
                }
            }
        }
    }
}
