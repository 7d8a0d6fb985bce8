//! The report's figures: the values of a [`PaperRun`] handed to
//! `sculpt-plot`. Nothing is computed here but the unit conversions of
//! drawing (names to cells, curves to points).

use anyhow::Context;
use sculpt_experiment::{PaperRun, Route, Study};
use sculpt_grid::Cell;
use sculpt_plot::{
    LineChart, Mark, PathSeries, QuartileChart, QuartileEntry, QuartileGroup, Series, SeriesStyle,
    WorldFigure, line_chart_svg, quartile_chart_svg, world_svg,
};
use sculpt_scenario::Scenario;

/// Every figure as `(file name, SVG)`.
pub(crate) fn all(run: &PaperRun, paper: &Scenario) -> anyhow::Result<Vec<(String, String)>> {
    let head = &run.scales[0];
    let fig = &head.figure4;
    let mut out = vec![
        (
            "figure3.svg".to_string(),
            world(
                paper,
                "Figure 3: without the bounds, advice 2 closes a loop",
                &[("naive", fig.phase("naive").route.clone(), true)],
                &[],
            )?,
        ),
        (
            "figure4.svg".to_string(),
            world(
                paper,
                "Figure 4: paths (a), (b), (c) and the advised pairs 1 and 2",
                &[
                    ("(a) no advice", fig.phase("a").route.clone(), false),
                    ("(b) after advice 1", fig.phase("b").route.clone(), false),
                    ("(c) after advice 2", fig.phase("c").route.clone(), false),
                ],
                &["1", "2"],
            )?,
        ),
    ];
    let events: Vec<(f64, &str)> = vec![
        (fig.advice_sweeps[0] as f64, "advice 1"),
        (fig.advice_sweeps[1] as f64, "advice 2"),
    ];
    for (name, title, y_label, pick) in [
        (
            "figure5.svg",
            "Figure 5: user rewards of the advised pairs",
            "smoothed user reward r_v",
            0usize,
        ),
        ("figure6.svg", "Figure 6: Q of the advised pairs", "Q", 1),
    ] {
        let series: Vec<(String, Vec<(f64, f64)>)> = ["1", "2"]
            .iter()
            .map(|p| {
                let pts = fig
                    .history
                    .iter()
                    .filter(|h| h.pair == *p)
                    .map(|h| (h.sweep as f64, if pick == 0 { h.user_reward } else { h.q }))
                    .collect();
                (format!("pair {p}"), pts)
            })
            .collect();
        out.push((
            name.into(),
            lines(title, "sweep", y_label, &series, &events, None)?,
        ));
    }
    let studies: Vec<&Study> = std::iter::once(&head.paper_study)
        .chain(&run.more_studies)
        .collect();
    for (i, st) in studies.iter().enumerate() {
        out.push((format!("survival-{i}.svg"), survival(st)?));
    }
    out.push(("speedup.svg".into(), quartiles(&studies)?));
    out.extend(fading(run)?);
    out.push(("smoothing.svg".into(), smoothing(run)?));
    Ok(out)
}

fn cell_of(s: &Scenario, name: &str) -> Cell {
    let id = s
        .world()
        .via_point_id(name)
        .expect("routes name via-points of the world");
    s.world().via_points()[id.0 as usize].cell
}

fn world(
    s: &Scenario,
    title: &str,
    routes: &[(&str, Route, bool)],
    marks: &[&str],
) -> anyhow::Result<String> {
    let cells: Vec<Vec<Cell>> = routes
        .iter()
        .map(|r| r.1.cells.iter().map(|&(r, c)| Cell::new(r, c)).collect())
        .collect();
    let paths: Vec<PathSeries<'_>> = routes
        .iter()
        .zip(&cells)
        .map(|((label, _, dashed), cells)| PathSeries {
            label,
            cells,
            dashed: *dashed,
            faint: false,
        })
        .collect();
    let advice: Vec<(Cell, Cell)> = s
        .timeline()
        .iter()
        .filter_map(|st| match st {
            sculpt_scenario::Step::Advise(sculpt_advice::Advice::Pair { state, target }) => Some((
                cell_of(s, s.state_name(*state)),
                cell_of(s, s.state_name(*target)),
            )),
            _ => None,
        })
        .collect();
    let marks: Vec<Mark<'_>> = marks
        .iter()
        .zip(&advice)
        .map(|(label, &(from, to))| Mark { label, from, to })
        .collect();
    let via: Vec<(String, Cell)> = s
        .world()
        .via_points()
        .iter()
        .map(|v| (v.name.clone(), v.cell))
        .collect();
    let target = s.task().goals.first().map_or(via[0].1, |g| via[g.get()].1);
    let tiling = s.world().tiling();
    world_svg(&WorldFigure {
        title,
        grid: s.world().grid(),
        map_rows: tiling.map_rows(),
        map_cols: tiling.map_cols(),
        via_points: &via,
        start: via[s.task().start.get()].1,
        target,
        paths: &paths,
        marks: &marks,
    })
    .with_context(|| format!("drawing {title}"))
}

fn lines(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(String, Vec<(f64, f64)>)],
    events: &[(f64, &str)],
    y_range: Option<(f64, f64)>,
) -> anyhow::Result<String> {
    let series: Vec<Series<'_>> = series.iter().map(|(l, p)| Series::new(l, p)).collect();
    line_chart_svg(&LineChart {
        title,
        x_label,
        y_label,
        series: &series,
        events,
        y_range,
        marks_label: None,
    })
    .with_context(|| format!("drawing {title}"))
}

/// A curve's label, its points and its censoring marks.
type Curve = (String, Vec<(f64, f64)>, Vec<(f64, f64)>);

/// Kaplan–Meier curves of one study, censoring marked.
fn survival(st: &Study) -> anyhow::Result<String> {
    let curves: Vec<Curve> = st
        .conditions
        .iter()
        .map(|c| {
            let km = &c.time.curve;
            let mut pts = vec![(0.0, 1.0)];
            pts.extend(km.steps.iter().copied());
            let end = km
                .censored
                .iter()
                .copied()
                .fold(pts.last().map_or(0.0, |p| p.0), f64::max);
            pts.push((end, km.survival(end)));
            let marks = km.censored.iter().map(|&t| (t, km.survival(t))).collect();
            (c.label.clone(), pts, marks)
        })
        .collect();
    let series: Vec<Series<'_>> = curves
        .iter()
        .map(|(l, p, m)| Series {
            label: l,
            points: p,
            style: SeriesStyle::Step,
            marks: m,
        })
        .collect();
    let title = format!(
        "Runs not yet on their reference route, P learnt: {}",
        st.world
    );
    line_chart_svg(&LineChart {
        title: &title,
        x_label: "controller executions",
        y_label: "fraction of runs not on the reference (Kaplan–Meier)",
        series: &series,
        events: &[],
        y_range: Some((0.0, 1.0)),
        marks_label: Some("censored (budget ran out)"),
    })
    .context("drawing a survival curve")
}

/// Median and quartiles of cumulative regret, per world and condition.
fn quartiles(studies: &[&Study]) -> anyhow::Result<String> {
    let notes: Vec<Vec<String>> = studies
        .iter()
        .map(|st| {
            st.conditions
                .iter()
                .map(|c| format!("{}/{} reached the reference", c.time.settled, c.time.n))
                .collect()
        })
        .collect();
    let entries: Vec<Vec<QuartileEntry<'_>>> = studies
        .iter()
        .zip(&notes)
        .map(|(st, notes)| {
            st.conditions
                .iter()
                .zip(notes)
                .map(|(c, note)| QuartileEntry {
                    label: &c.label,
                    median: Some(c.regret.median),
                    q1: Some(c.regret.q1),
                    q3: Some(c.regret.q3),
                    note: Some(note),
                })
                .collect()
        })
        .collect();
    let groups: Vec<QuartileGroup<'_>> = studies
        .iter()
        .zip(&entries)
        .map(|(st, e)| QuartileGroup {
            name: &st.world,
            entries: e,
        })
        .collect();
    quartile_chart_svg(&QuartileChart {
        title: "Cumulative regret over the budget (median, quartiles; P learnt)",
        y_label: "regret (executions' worth of the reference value)",
        groups: &groups,
    })
    .context("drawing the speed-up chart")
}

fn fading(run: &PaperRun) -> anyhow::Result<Vec<(String, String)>> {
    let f = &run.scales[0].fading;
    let pts = |g: &dyn Fn(&sculpt_experiment::FadingPoint) -> f64| {
        f.points
            .iter()
            .map(|p| (p.episode as f64, g(p)))
            .collect::<Vec<_>>()
    };
    let title = format!(
        "Incorrect advice fades: ({}, a^{}), true P = {}",
        f.pair.0, f.pair.1, f.true_p
    );
    let reward = lines(
        &title,
        "episode",
        "median user reward of the advised pair",
        &[("median r_v".into(), pts(&|p| p.user_reward))],
        &[],
        None,
    )?;
    let route = lines(
        &title,
        "episode",
        "fraction of seeds / estimate",
        &[
            (
                "advised: route follows the pair".into(),
                pts(&|p| p.uses_pair),
            ),
            (
                "unadvised, same seeds: route follows the pair".into(),
                pts(&|p| p.uses_pair_unadvised),
            ),
            (
                "route reaches the target".into(),
                pts(&|p| p.reaches_target),
            ),
            ("median P̂ of the pair".into(), pts(&|p| p.p_hat)),
        ],
        &[],
        Some((0.0, 1.0)),
    )?;
    Ok(vec![
        ("fading-reward.svg".into(), reward),
        ("fading-route.svg".into(), route),
    ])
}

fn smoothing(run: &PaperRun) -> anyhow::Result<String> {
    let s = &run.scales[0].smoothing;
    let pts: Vec<(f64, f64)> = s
        .rows
        .iter()
        .map(|r| (r.alpha_v, r.paper_sweeps as f64))
        .collect();
    lines(
        "Sweeps to converge after the paper's advice, by α_v",
        "α_v (1 = no smoothing)",
        "sweeps",
        &[("paper advice".into(), pts)],
        &[],
        None,
    )
}
