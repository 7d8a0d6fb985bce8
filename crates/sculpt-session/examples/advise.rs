//! An advisor's session on the paper world, driven from code: the paper's
//! advice 1 and 2 by via-point names, what the bound does to advice 2, undo,
//! and the session saved as a scenario.
//!
//! `cargo run -p sculpt-session --example advise`

use sculpt_scenario::Scenario;
use sculpt_session::{Opening, Recommendation, Session, SessionLimits};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/paper.ron");
    let scenario = Scenario::load(path)?;
    let mut session = Session::open(&scenario, Opening::Fresh, &SessionLimits::default())?;
    let show = |s: &Session<'_>, what: &str| {
        let l = s
            .snapshot(false)
            .learning
            .expect("the paper scenario has a task");
        eprintln!("{what:<28} {}", l.route.states.join(" → "));
        for n in &l.neutralised {
            eprintln!(
                "{:<28} ({}, a^{}): {}",
                "", n.held.state, n.held.action, n.text
            );
        }
    };
    let pair = |f: &str, t: &str| Recommendation::Pair {
        state: f.into(),
        action: t.into(),
    };
    show(&session, "no advice: route (a)");
    session.advise(&pair("start", "west-office"))?;
    show(&session, "advice 1: route (b)");
    session.advise(&pair("hall-w", "start"))?;
    show(&session, "advice 2: route (c)");
    if let Err(e) = session.advise(&pair("start", "target")) {
        eprintln!("{:<28} refused: {e}", "advice (start, a^target)");
    }
    session.undo()?;
    show(&session, "undo: route (b) again");
    let saved = session.to_ron()?;
    let replay = Scenario::parse_uploaded(&saved, "saved.ron")?.replay()?;
    eprintln!(
        "saved as {} lines of RON; its replay checks {} expectations: {}",
        saved.lines().count(),
        replay.verdicts.len(),
        if replay.passed() {
            "all hold"
        } else {
            "FAILED"
        }
    );
    Ok(())
}
