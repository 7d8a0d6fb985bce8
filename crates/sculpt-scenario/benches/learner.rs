//! The paper world's learner from a loaded scenario: a fresh learner,
//! converged, advised with the paper's advice 1, converged again. The same
//! call from Python (`sculpt.Learner(s); .run(); .advise(pair=…); .run()`)
//! is timed by crates/sculpt-py/bench/learner.py; the difference is the
//! binding's overhead.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use sculpt_advice::Advice;
use sculpt_learn::TaskLearner;
use sculpt_scenario::Scenario;

fn advise_and_run(c: &mut Criterion) {
    let s = Scenario::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/paper.ron"
    ))
    .expect("the bundled paper scenario");
    let p = s.known_probabilities().expect("P known");
    let id = |n: &str| sculpt_advice::StateId(s.world().via_point_id(n).expect("a via-point").0);
    let advice = Advice::Pair {
        state: id("start"),
        target: id("west-office"),
    };
    c.bench_function(
        "paper world: new learner, run, advise (start, west-office), run",
        |b| {
            b.iter(|| {
                let mut l =
                    TaskLearner::new(s.graph(), s.task().clone(), s.params(), s.model().clone())
                        .expect("a valid learner");
                l.run(&p).expect("runs");
                l.advise(&advice, &p).expect("applicable");
                black_box(l.run(&p).expect("runs"));
            });
        },
    );
}

criterion_group!(benches, advise_and_run);
criterion_main!(benches);
