use super::*;
use crate::testing::{Element, assert_texts, elements, polylines_in, text_y, texts};

const BLUE: &str = "#0072B2";
const VERMILLION: &str = "#D55E00";

fn entry(label: &str, q1: Option<f64>, median: Option<f64>, q3: Option<f64>) -> QuartileEntry<'_> {
    QuartileEntry {
        label,
        median,
        q1,
        q3,
        note: None,
    }
}

fn chart<'a>(groups: &'a [QuartileGroup<'a>]) -> QuartileChart<'a> {
    QuartileChart {
        title: "t",
        y_label: "y",
        groups,
    }
}

fn svg_of(entries: &[QuartileEntry<'_>]) -> String {
    let groups = [QuartileGroup { name: "g", entries }];
    quartile_chart_svg(&chart(&groups)).unwrap()
}

/// The median dots (radius 5) filled with `color`.
fn dots(svg: &str, color: &str) -> Vec<Element> {
    elements(svg, "circle")
        .into_iter()
        .filter(|c| c.attr("fill") == Some(color) && c.attr("r") == Some("5"))
        .collect()
}

/// The arrowheads filled with `color`.
fn heads(svg: &str, color: &str) -> Vec<Vec<(i32, i32)>> {
    elements(svg, "polygon")
        .iter()
        .filter(|p| p.attr("fill") == Some(color))
        .map(Element::points)
        .collect()
}

/// The vertical whiskers (and arrow shafts) in `color` on the line `x`, as
/// (top y, bottom y).
fn whiskers(svg: &str, color: &str, x: i32) -> Vec<(i32, i32)> {
    polylines_in(svg, color)
        .iter()
        .map(Element::points)
        .filter(|p| p.len() == 2 && p[0].0 == x && p[1].0 == x && p[0].1 != p[1].1)
        .map(|p| (p[0].1.min(p[1].1), p[0].1.max(p[1].1)))
        .collect()
}

/// The x of the tip of the only arrowhead in `color`.
fn arrow_x(svg: &str, color: &str) -> i32 {
    let heads = heads(svg, color);
    assert_eq!(heads.len(), 1, "{heads:?}");
    heads[0].iter().min_by_key(|p| p.1).unwrap().0
}

/// The highest horizontal grid line: just below the top of the axis.
fn top_grid_row(svg: &str) -> i32 {
    elements(svg, "line")
        .iter()
        .filter(|l| l.attr("stroke") == Some("#DDDDDD") && l.num("y1") == l.num("y2"))
        .map(|l| l.num("y1") as i32)
        .min()
        .unwrap()
}

#[test]
fn quartile_chart_has_title_axis_legend_and_groups() {
    let sweeps = [
        entry("no advice", Some(150.0), Some(180.0), Some(200.0)),
        entry("advice", Some(100.0), Some(120.0), Some(130.0)),
    ];
    let executions = [
        entry("no advice", Some(3900.0), Some(4200.0), Some(4500.0)),
        entry("advice", Some(2600.0), Some(2900.0), Some(3100.0)),
    ];
    let groups = [
        QuartileGroup {
            name: "sweeps to final path",
            entries: &sweeps,
        },
        QuartileGroup {
            name: "controller executions (P learnt)",
            entries: &executions,
        },
    ];
    let chart = QuartileChart {
        title: "Speed-up from advice",
        y_label: "median and quartiles over seeds",
        groups: &groups,
    };
    let svg = quartile_chart_svg(&chart).unwrap();
    assert_texts(
        &svg,
        &[
            "Speed-up from advice",
            "median and quartiles over seeds",
            "sweeps to final path",
            "controller executions (P learnt)",
            "no advice",
            "advice",
            "180",
            "2900",
        ],
    );
    // One legend entry per label, not per entry; no censoring.
    let texts = texts(&svg);
    assert_eq!(texts.iter().filter(|t| *t == "advice").count(), 1);
    assert!(!texts.iter().any(|t| t.contains("not reached")));
    assert!(heads(&svg, BLUE).is_empty());
    // Colours by label across groups.
    assert_eq!(dots(&svg, BLUE).len(), 2);
    assert_eq!(dots(&svg, VERMILLION).len(), 2);
    assert_eq!(svg, quartile_chart_svg(&chart).unwrap(), "deterministic");
}

#[test]
fn a_dot_at_the_median_on_a_whisker_from_q1_to_q3() {
    let svg = svg_of(&[entry("a", Some(20.0), Some(50.0), Some(60.0))]);
    let dot = &dots(&svg, BLUE)[0];
    let (cx, cy) = (dot.num("cx") as i32, dot.num("cy") as i32);
    let w = whiskers(&svg, BLUE, cx);
    assert_eq!(w.len(), 1, "{w:?}");
    let (top, bottom) = w[0];
    // The median is 3/4 of the way up from q1 to q3.
    let frac = f64::from(bottom - cy) / f64::from(bottom - top);
    assert!((frac - 0.75).abs() < 0.01, "{frac}");
    // The axis runs up to 60 × 1.15 = 69 with a grid line at 60: q3.
    assert_eq!(top, top_grid_row(&svg));
    // Caps at both ends.
    let caps = polylines_in(&svg, BLUE)
        .iter()
        .map(Element::points)
        .filter(|p| p.len() == 2 && p[0].1 == p[1].1 && p[0].0 < cx && p[1].0 > cx)
        .count();
    assert_eq!(caps, 2);
}

#[test]
fn a_q3_not_reached_is_an_arrow_past_the_top_with_its_note() {
    let censored = QuartileEntry {
        note: Some("4/10 not reached in 500"),
        ..entry("no advice", Some(200.0), Some(400.0), None)
    };
    let reached = entry("advice", Some(100.0), Some(150.0), Some(180.0));
    let svg = svg_of(&[censored, reached]);
    assert_texts(
        &svg,
        &["4/10 not reached in 500", "not reached (censored)", "400"],
    );
    let dot = &dots(&svg, BLUE)[0];
    let cx = dot.num("cx") as i32;
    let head = heads(&svg, BLUE);
    assert_eq!(head.len(), 1, "{head:?}");
    let tip = *head[0].iter().min_by_key(|p| p.1).unwrap();
    assert_eq!(tip.0, cx, "the arrow is on the entry's line");
    let top = top_grid_row(&svg);
    assert!(
        tip.1 < top - ARROW_PX / 2,
        "tip {tip:?} above the axis top {top}"
    );
    // The whisker runs from q1 up to the top of the axis, past 400.
    let w = whiskers(&svg, BLUE, cx);
    let (w_top, w_bottom) = w[0];
    assert!(w_top <= top, "{w:?}");
    assert!(w_bottom > dot.num("cy") as i32);
    // The note is above the arrow.
    assert!(text_y(&svg, "4/10 not reached in 500") < tip.1);
    // The reached entry has no arrow.
    assert!(heads(&svg, VERMILLION).is_empty());
}

#[test]
fn nothing_reached_is_an_arrow_alone() {
    let none = QuartileEntry {
        note: Some("none settled"),
        ..entry("no advice", None, None, None)
    };
    let svg = svg_of(&[none]);
    assert!(dots(&svg, BLUE).is_empty());
    let w = whiskers(&svg, BLUE, arrow_x(&svg, BLUE));
    assert_eq!(w.len(), 1, "only the arrow's shaft: {w:?}");
    assert!(w[0].1 - w[0].0 < ARROW_PX, "{w:?}");
    assert_eq!(heads(&svg, BLUE).len(), 1);
    assert_texts(&svg, &["none settled", "not reached (censored)"]);

    // A median not reached: the whisker from q1 goes up, no dot.
    let svg = svg_of(&[entry("half", Some(5.0), None, None)]);
    assert!(dots(&svg, BLUE).is_empty());
    assert_eq!(heads(&svg, BLUE).len(), 1);
    let w = whiskers(&svg, BLUE, arrow_x(&svg, BLUE));
    assert_eq!(w.len(), 2, "whisker and shaft: {w:?}");
    assert!(w[0].1 - w[0].0 > ARROW_PX, "{w:?}");
}

#[test]
fn long_notes_take_turns_in_two_rows() {
    let long = "x".repeat(60);
    let entries = [
        QuartileEntry {
            note: Some(&long),
            ..entry("a", Some(1.0), Some(2.0), None)
        },
        QuartileEntry {
            note: Some("short"),
            ..entry("b", Some(1.0), Some(2.0), None)
        },
    ];
    let svg = svg_of(&entries);
    assert_eq!(text_y(&svg, &long) - NOTE_STAGGER_PX, text_y(&svg, "short"));
    let entries = [
        QuartileEntry {
            note: Some("one"),
            ..entries[0]
        },
        entries[1],
    ];
    let svg = svg_of(&entries);
    assert_eq!(text_y(&svg, "one"), text_y(&svg, "short"));
}

#[test]
fn quartile_chart_edge_cases() {
    let zero = [entry("zero", Some(0.0), Some(0.0), Some(0.0))];
    let negative = [entry("negative", Some(-3.0), Some(-2.0), Some(-1.0))];
    let groups = [
        QuartileGroup {
            name: "none",
            entries: &[],
        },
        QuartileGroup {
            name: "z",
            entries: &zero,
        },
        QuartileGroup {
            name: "n",
            entries: &negative,
        },
    ];
    let svg = quartile_chart_svg(&QuartileChart {
        title: "edges",
        ..chart(&groups)
    })
    .unwrap();
    assert_texts(&svg, &["edges", "y", "zero", "negative", "none", "-2"]);
    // A zero line across the chart when values are negative.
    let zero_lines = polylines_in(&svg, "#1A1A1A")
        .iter()
        .map(Element::points)
        .filter(|p| p.len() == 2 && p[0].1 == p[1].1 && p[1].0 - p[0].0 > 500)
        .count();
    assert_eq!(zero_lines, 1);
    let empty = quartile_chart_svg(&QuartileChart {
        title: "empty",
        ..chart(&[])
    })
    .unwrap();
    assert_texts(&empty, &["empty", "y"]);
}

#[test]
fn bad_quantiles_are_errors() {
    let bad = |e: QuartileEntry<'_>| {
        let entries = [e];
        let groups = [QuartileGroup {
            name: "g",
            entries: &entries,
        }];
        quartile_chart_svg(&chart(&groups)).unwrap_err()
    };
    for (name, e) in [
        ("q1", entry("e", Some(f64::NAN), Some(1.0), Some(2.0))),
        ("median", entry("e", Some(0.0), Some(f64::INFINITY), None)),
        (
            "q3",
            entry("e", Some(0.0), Some(1.0), Some(f64::NEG_INFINITY)),
        ),
    ] {
        let err = bad(e);
        assert!(
            matches!(&err, PlotError::NonFiniteQuantile { group, entry, quantile, .. }
                if group == "g" && entry == "e" && quantile == &name),
            "{name}: {err:?}"
        );
    }
    for e in [
        entry("e", Some(2.0), Some(1.0), Some(3.0)),
        entry("e", Some(1.0), Some(3.0), Some(2.0)),
        entry("e", None, Some(1.0), Some(2.0)),
        entry("e", Some(1.0), None, Some(2.0)),
        entry("e", None, None, Some(2.0)),
    ] {
        let err = bad(e);
        assert_eq!(
            err,
            PlotError::QuantilesOutOfOrder {
                group: "g".to_owned(),
                entry: "e".to_owned(),
                q1: e.q1,
                median: e.median,
                q3: e.q3
            }
        );
    }
    assert_eq!(
        bad(entry("e", None, Some(1.0), Some(2.0))).to_string(),
        "the quartiles of \"e\" in group \"g\" are out of order: q1 not reached, median 1, q3 2 \
         (need q1 <= median <= q3, with only the upper ones not reached)"
    );
    let err = bad(entry("e", Some(-f64::MAX), Some(0.0), Some(f64::MAX)));
    assert!(
        matches!(err, PlotError::InvalidRange { axis: "y", .. }),
        "{err:?}"
    );
}

#[test]
fn extreme_finite_values_draw_or_fail_cleanly() {
    let values = [
        0.0,
        -0.0,
        5e-324,
        1e-12,
        -1e300,
        1e300,
        f64::MAX / 4.0,
        f64::MAX,
    ];
    for &a in &values {
        for &b in &values {
            let (lo, hi) = (a.min(b), a.max(b));
            let entries = [
                entry("e", Some(lo), Some(hi), Some(hi)),
                entry("f", Some(lo), None, None),
            ];
            let groups = [QuartileGroup {
                name: "g",
                entries: &entries,
            }];
            match quartile_chart_svg(&chart(&groups)) {
                Ok(svg) => assert!(svg.ends_with("</svg>\n"), "{a} {b}"),
                Err(PlotError::InvalidRange { .. }) => {}
                Err(other) => panic!("{a} {b}: {other}"),
            }
        }
    }
}
