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
            let advice = &s["action"]["advice"];
            assert_eq!(advice["kind"], "pair", "{advice}");
            (
                advice["state"].as_str().unwrap().to_string(),
                advice["action"].as_str().unwrap().to_string(),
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

/// 32 clients open a paper session at once: openings beyond the slots
/// (`max_openings`, 4) queue, so every one succeeds, each with its own id.
#[test]
fn a_burst_of_openings_queues_and_all_succeed() {
    let server = support::server();
    let client = Client::new(&server);
    let ids: Vec<String> = std::thread::scope(|scope| {
        let threads: Vec<_> = (0..32)
            .map(|_| {
                let client = client.clone();
                scope.spawn(move || {
                    let r = client.post_json("/api/sessions", r#"{"bundled": "paper"}"#);
                    assert_eq!(r.status, 201, "{}", r.text());
                    r.json()["id"].as_str().expect("an id").to_string()
                })
            })
            .collect();
        threads
            .into_iter()
            .map(|t| t.join().expect("a client thread"))
            .collect()
    });
    let unique: HashSet<&String> = ids.iter().collect();
    assert_eq!(unique.len(), 32);
    let listed = client.get("/api/sessions").json();
    assert_eq!(
        listed["sessions"].as_array().map(Vec::len),
        Some(32),
        "{listed}"
    );
}

/// Past the queue's bound an opening is refused with 503 `busy` and
/// `Retry-After`; the others open. One slot and one place in the queue:
/// of 8 at once, at least 2 open and every refusal says when to retry.
#[test]
fn openings_past_the_queue_are_refused_with_retry_after() {
    let server = support::server_with(|c| {
        c.max_openings = 1;
        c.max_queued_openings = 1;
    });
    let client = Client::new(&server);
    let responses: Vec<support::Response> = std::thread::scope(|scope| {
        let threads: Vec<_> = (0..8)
            .map(|_| {
                let client = client.clone();
                scope.spawn(move || client.post_json("/api/sessions", r#"{"bundled": "paper"}"#))
            })
            .collect();
        threads
            .into_iter()
            .map(|t| t.join().expect("a client thread"))
            .collect()
    });
    let opened = responses.iter().filter(|r| r.status == 201).count();
    let refused: Vec<&support::Response> = responses.iter().filter(|r| r.status != 201).collect();
    assert!(opened >= 2, "one in the slot and one queued open");
    assert!(
        !refused.is_empty(),
        "8 at once overflow one slot and one place"
    );
    for r in refused {
        assert_eq!(
            (r.status, r.error_code().as_str()),
            (503, "busy"),
            "{}",
            r.text()
        );
        assert_eq!(r.header("retry-after"), Some("1"));
    }
}
