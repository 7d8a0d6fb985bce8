//! The server side of one click: `Session::advise`, `snapshot(false)` and
//! the snapshot serialised to JSON (what the actor does for
//! `POST /api/sessions/{id}/advice?world=false`), on the paper world and on
//! a generated world of about 1000 via-points.
//!
//! Each iteration starts from a clone of the same session (made outside
//! the timing), so every click is the first advice on a converged session.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use sculpt_scenario::Scenario;
use sculpt_session::{Opening, Recommendation, Session, SessionLimits};

/// Maps down and across of the generated world.
const MAPS: usize = 10;
/// Each map's side, in cells.
const SIDE: usize = 50;
/// Via-point offsets inside a map, on a 3×3 lattice.
const LATTICE: [usize; 3] = [8, 25, 42];

/// A scenario of a 500×500 grid split into 10×10 maps of 50×50 cells: two
/// pillars per map, nine via-points per map on a lattice, and linkage
/// via-points placed automatically on the shared borders (about 1000
/// via-points in all). Start in the top-left map, target in the
/// bottom-right one.
fn large_world() -> String {
    let n = MAPS * SIDE;
    let mut rows = vec![vec![b'.'; n]; n];
    for mr in 0..MAPS {
        for mc in 0..MAPS {
            for (r0, c0) in [(15, 15), (33, 31)] {
                for r in r0..r0 + 4 {
                    for c in c0..c0 + 4 {
                        rows[mr * SIDE + r][mc * SIDE + c] = b'#';
                    }
                }
            }
        }
    }
    let rows: Vec<String> = rows
        .into_iter()
        .map(|r| format!("{:?}", String::from_utf8_lossy(&r)))
        .collect();
    let mut points = Vec::new();
    for mr in 0..MAPS {
        for mc in 0..MAPS {
            for (i, (r, c)) in LATTICE
                .iter()
                .flat_map(|&r| LATTICE.iter().map(move |&c| (r, c)))
                .enumerate()
            {
                points.push(format!(
                    "(\"v-{mr}-{mc}-{i}\", {}, {})",
                    mr * SIDE + r,
                    mc * SIDE + c
                ));
            }
        }
    }
    let last = MAPS - 1;
    format!(
        "Scenario(name: \"large\", world: Grid(rows: [{}], map_size: ({SIDE}, {SIDE}), auto_linkage: true, \
         via_points: [{}]), task: Task(start: \"v-0-0-4\", target: ViaPoint(\"v-{last}-{last}-4\")), \
         timeline: [Converge(\"initial\")])",
        rows.join(", "),
        points.join(", ")
    )
}

fn paper() -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper.ron");
    Scenario::load(path).expect("the paper scenario loads")
}

/// One click: advise, snapshot without the world, JSON.
fn click(mut session: Session<'_>, advice: &Recommendation) -> String {
    session.advise(advice).expect("the advice is taken");
    serde_json::to_string(&session.snapshot(false)).expect("a snapshot serialises")
}

fn bench_click(c: &mut Criterion, name: &str, scenario: &Scenario, advice: Recommendation) {
    let session =
        Session::open(scenario, Opening::Fresh, &SessionLimits::default()).expect("opens");
    let json = click(session.clone(), &advice);
    eprintln!(
        "{name}: {} via-points, {} pairs, snapshot without the world {} bytes",
        scenario.world().via_points().len(),
        session.world_view().pairs.len(),
        json.len()
    );
    c.bench_function(name, |b| {
        b.iter_batched(
            || session.clone(),
            |session| black_box(click(session, black_box(&advice))),
            BatchSize::LargeInput,
        )
    });
}

fn benches(c: &mut Criterion) {
    let pair = |f: &str, t: &str| Recommendation::Pair {
        state: f.into(),
        action: t.into(),
    };
    let paper = paper();
    bench_click(c, "click/paper", &paper, pair("start", "west-office"));
    let large =
        Scenario::parse_uploaded(&large_world(), "large.ron").expect("the large world builds");
    assert!(
        large.world().via_points().len() >= 1000,
        "{} via-points",
        large.world().via_points().len()
    );
    let mut small = Criterion::default().sample_size(10).configure_from_args();
    bench_click(
        &mut small,
        "click/1000-via-points",
        &large,
        pair("v-0-0-4", "v-0-0-5"),
    );
}

criterion_group!(advice, benches);
criterion_main!(advice);
