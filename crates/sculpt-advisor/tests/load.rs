//! Load: 50 client threads on 20 paper sessions send 2000 recommendations
//! in all, each client its own sequence to its own session. Afterwards
//! every session's timeline holds exactly the recommendations sent to it,
//! each client's in the order it sent them, and nothing failed. Prints the
//! latencies (p50, p99, max).
//!
//! The recommendations are of greedy pairs (each state's current greedy
//! action, those of the route first), so the learner stays cheap: the route
//! does not change. Each client takes two pairs of its own, in a pattern of
//! its own; few pairs are advised per session, which keeps the snapshots
//! (whose curves grow with the advised pairs and the sweeps) small.

mod support;

use std::collections::HashSet;
use std::time::{Duration, Instant};

use serde_json::Value;
use support::Client;

const SESSIONS: usize = 20;
const CLIENTS: usize = 50;
const REQUESTS: usize = 2000;

type Pair = (String, String);

/// The greedy pairs of a snapshot: `(s, greedy(s))` for every state that
/// has a greedy action and is not a goal, those of the route first.
fn greedy_pairs(snapshot: &Value) -> Vec<Pair> {
    let mut pairs: Vec<Pair> = snapshot["learning"]["states"]
        .as_array()
        .expect("states")
        .iter()
        .filter(|s| s["goal"] == false)
        .filter_map(|s| {
            Some((
                s["name"].as_str()?.to_string(),
                s["greedy"].as_str()?.to_string(),
            ))
        })
        .collect();
    let route = support::route(snapshot);
    pairs.sort_by_key(|(from, _)| !route.contains(from));
    pairs
}

/// The advised pairs of a session's timeline, in order.
fn timeline_pairs(snapshot: &Value) -> Vec<Pair> {
    snapshot["timeline"]["steps"]
        .as_array()
        .expect("steps")
        .iter()
        .filter(|s| s["action"]["kind"] == "advice")
        .map(|s| {
            let pair = &s["action"]["advice"]["pair"];
            (
                pair[0].as_str().unwrap().to_string(),
                pair[1].as_str().unwrap().to_string(),
            )
        })
        .collect()
}

fn percentile(sorted: &[Duration], p: f64) -> Duration {
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

#[test]
fn concurrent_advice_is_applied_in_order_and_none_is_lost() {
    let began = Instant::now();
    let server = support::server();
    let client = Client::new(&server);
    let sessions: Vec<(String, Value)> = (0..SESSIONS)
        .map(|_| client.open_bundled("paper"))
        .collect();
    let pairs = greedy_pairs(&sessions[0].1);
    assert!(pairs.len() >= 6, "{pairs:?}");
    // Client c works on session c % SESSIONS; the clients of one session
    // (at most 3) take disjoint pairs, each in an order of its own (a
    // Thue–Morse pattern shifted by the client).
    let plans: Vec<(usize, Vec<Pair>)> = (0..CLIENTS)
        .map(|c| {
            let (session, rank) = (c % SESSIONS, c / SESSIONS);
            let own = &pairs[2 * rank..2 * rank + 2];
            let sequence = (0..REQUESTS / CLIENTS)
                .map(|k| own[((k + c).count_ones() % 2) as usize].clone())
                .collect();
            (session, sequence)
        })
        .collect();
    let ids: Vec<String> = sessions.iter().map(|(id, _)| id.clone()).collect();
    let latencies: Vec<Duration> = std::thread::scope(|scope| {
        let threads: Vec<_> = plans
            .iter()
            .map(|(session, sequence)| {
                let (client, id) = (client.clone(), ids[*session].clone());
                scope.spawn(move || {
                    sequence
                        .iter()
                        .map(|(from, to)| {
                            let sent = Instant::now();
                            let response = client.advise(&id, from, to);
                            assert_eq!(response.status, 200, "{}", response.text());
                            sent.elapsed()
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        threads
            .into_iter()
            .flat_map(|t| t.join().expect("a client thread"))
            .collect()
    });
    assert_eq!(latencies.len(), REQUESTS);
    for (s, id) in ids.iter().enumerate() {
        let snapshot = client
            .get(&format!("/api/sessions/{id}?world=false"))
            .json();
        let timeline = timeline_pairs(&snapshot);
        let mine: Vec<&(usize, Vec<Pair>)> =
            plans.iter().filter(|(session, _)| *session == s).collect();
        let sent: usize = mine.iter().map(|(_, sequence)| sequence.len()).sum();
        assert_eq!(
            timeline.len(),
            sent,
            "session {s}: every recommendation, no other"
        );
        for (_, sequence) in mine {
            let own: HashSet<&Pair> = sequence.iter().collect();
            let seen: Vec<&Pair> = timeline.iter().filter(|p| own.contains(p)).collect();
            assert_eq!(
                seen,
                sequence.iter().collect::<Vec<_>>(),
                "session {s}: in the client's order"
            );
        }
        assert_eq!(
            snapshot["revision"].as_u64(),
            Some(sent as u64),
            "session {s}: one revision per change"
        );
    }
    let mut sorted = latencies;
    sorted.sort();
    eprintln!(
        "load: {REQUESTS} recommendations from {CLIENTS} clients on {SESSIONS} sessions in {:.2?}: \
         latency p50 {:.2?}, p99 {:.2?}, max {:.2?}",
        began.elapsed(),
        percentile(&sorted, 0.5),
        percentile(&sorted, 0.99),
        sorted[sorted.len() - 1],
    );
}
