//! The simulator: success rates match the configured model within
//! statistical tolerance, failures leave the robot at the start, slips
//! degrade success, and the same seed gives the same run.

use sculpt_grid::Grid;
use sculpt_topo::{
    ActionId, ExecutionModel, Outcome, PointSpec, Simulator, ViaPointId, World, WorldConfig,
};

/// A 2×2 world of 12×12 maps with rooms and doors; via-points in each map
/// and on the borders.
fn world() -> World {
    let text = "\
........................
........................
...####.........#####...
........................
........................
............#...........
.........#..#...........
.........#..#...........
.........#..............
........................
........................
........................
........................
........................
.....######.............
........................
.......#.......####.....
.......#................
.......#................
........................
........................
.................#......
.................#......
........................
";
    let grid = Grid::parse_text(text).unwrap();
    let via = [
        PointSpec::new("a", 1, 1),
        PointSpec::new("b", 10, 10),
        PointSpec::new("c", 1, 22),
        PointSpec::new("d", 22, 22),
        PointSpec::new("e", 20, 3),
        PointSpec::new("ab", 11, 5),
        PointSpec::new("cd", 11, 18),
        PointSpec::new("ac", 6, 11),
    ];
    World::split(&grid, 12, 12, &via, &[], &WorldConfig::PAPER).unwrap()
}

fn id(w: &World, name: &str) -> ViaPointId {
    w.via_point_id(name).unwrap()
}

fn rate(sim: &mut Simulator<'_>, s: ViaPointId, a: ActionId, n: usize) -> (f64, Vec<Outcome>) {
    let outcomes: Vec<Outcome> = (0..n).map(|_| sim.execute(s, a).unwrap()).collect();
    let ok = outcomes.iter().filter(|o| o.success).count();
    (ok as f64 / n as f64, outcomes)
}

/// |rate − p| within 4.5 standard errors (a false alarm about once in
/// 150 000 checks).
fn assert_close(rate: f64, p: f64, n: usize) {
    let se = (p * (1.0 - p) / n as f64).sqrt();
    assert!(
        (rate - p).abs() <= 4.5 * se + 1e-12,
        "rate {rate} vs p {p} (n {n}, se {se})"
    );
}

#[test]
fn per_pair_rates_match_the_model() {
    let w = world();
    let p: Vec<f64> = (0..w.controller_count())
        .map(|k| 0.1 + 0.8 * ((k * 37) % 11) as f64 / 10.0)
        .collect();
    let mut sim = Simulator::new(&w, ExecutionModel::PerPair(p.clone()), 1).unwrap();
    let n = 4000;
    for (k, e) in w.edges().iter().enumerate().step_by(3) {
        let (r, outcomes) = rate(&mut sim, e.from, e.to.action(), n);
        assert_close(r, p[k], n);
        for o in outcomes {
            assert_eq!(
                o.at,
                if o.success { e.to } else { e.from },
                "a failure leaves the robot at s"
            );
        }
    }
    assert!(sim.executions() > 0);
}

#[test]
fn length_decay_rates_match_the_model() {
    let w = world();
    let model = ExecutionModel::LengthDecay { per_cell: 0.98 };
    let mut sim = Simulator::new(&w, model.clone(), 2).unwrap();
    let n = 4000;
    for e in w.edges().iter().step_by(5) {
        let p = model
            .success_probability(&w, e.from, e.to.action())
            .unwrap();
        assert!((p - 0.98f64.powf(e.length)).abs() < 1e-15);
        let (r, _) = rate(&mut sim, e.from, e.to.action(), n);
        assert_close(r, p, n);
    }
}

#[test]
fn deterministic_and_slip_free_runs_always_arrive() {
    let w = world();
    let mut det = Simulator::new(&w, ExecutionModel::Deterministic, 3).unwrap();
    let mut slip0 = Simulator::new(
        &w,
        ExecutionModel::Slip {
            p_slip: 0.0,
            budget_factor: 1.0,
        },
        3,
    )
    .unwrap();
    for e in w.edges() {
        assert!(det.execute(e.from, e.to.action()).unwrap().success);
        let o = slip0.execute(e.from, e.to.action()).unwrap();
        assert!(o.success);
        assert_eq!(
            o.steps,
            e.cells.len() - 1,
            "without slips the robot follows the controller path"
        );
    }
}

#[test]
fn slips_lower_success_and_runs_repeat_with_the_seed() {
    let w = world();
    let (a, b) = (id(&w, "a"), id(&w, "b"));
    let run = |p_slip: f64, seed: u64| {
        let mut sim = Simulator::new(
            &w,
            ExecutionModel::Slip {
                p_slip,
                budget_factor: 1.3,
            },
            seed,
        )
        .unwrap();
        rate(&mut sim, a, b.action(), 1500)
    };
    let (low, out1) = run(0.05, 9);
    let (high, _) = run(0.6, 9);
    assert!(low > high + 0.1, "p_slip 0.05: {low}, p_slip 0.6: {high}");
    assert!(low < 1.0 || high < 1.0);
    let (_, out2) = run(0.05, 9);
    assert_eq!(out1, out2, "same seed, same run");
    let (_, out3) = run(0.05, 10);
    assert_ne!(out1, out3, "another seed, another run");
}

#[test]
fn bad_models_and_pairs_are_errors() {
    let w = world();
    for model in [
        ExecutionModel::LengthDecay { per_cell: 0.0 },
        ExecutionModel::LengthDecay { per_cell: f64::NAN },
        ExecutionModel::PerPair(vec![0.5; 1]),
        ExecutionModel::PerPair(vec![1.5; w.controller_count()]),
        ExecutionModel::Slip {
            p_slip: -0.1,
            budget_factor: 2.0,
        },
        ExecutionModel::Slip {
            p_slip: 0.1,
            budget_factor: 0.5,
        },
    ] {
        assert!(Simulator::new(&w, model.clone(), 0).is_err(), "{model:?}");
    }
    let mut sim = Simulator::new(&w, ExecutionModel::Deterministic, 0).unwrap();
    let (a, d) = (id(&w, "a"), id(&w, "d"));
    assert!(!w.is_applicable(a, d.action()));
    let msg = sim.execute(a, d.action()).unwrap_err().to_string();
    assert_eq!(
        msg,
        "action a^d is not applicable at via-point a: they share no map region"
    );
}
