//! Pins for the survivors of the mutation run over sculpt-advisor
//! (`docs/mutants.md`, section "sculpt-advisor"): each test asserts, over
//! HTTP or through the public API, a behaviour no older test pinned, with
//! the expected value written out.

mod support;

use std::time::Duration;

use sculpt_advisor::{ErrorCode, ServerCode, derive_allowed_hosts};
use serde_json::Value;
use support::Client;

/// A JSON advice body padded with spaces (which JSON allows after the
/// value) to exactly `len` bytes.
fn padded_advice(len: usize) -> String {
    let body = r#"{"pair": ["start", "west-office"]}"#;
    assert!(body.len() <= len);
    format!("{body}{}", " ".repeat(len - body.len()))
}

/// A POST of `body` in the given chunks (`Transfer-Encoding: chunked`, no
/// length declared).
fn chunked_post(server: &sculpt_advisor::Server, path: &str, chunks: &[&str]) -> support::Response {
    let mut request = format!(
        "POST {path} HTTP/1.1\r\nHost: {}\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\nConnection: close\r\n\r\n",
        server.addr()
    );
    for chunk in chunks {
        request.push_str(&format!("{:x}\r\n{chunk}\r\n", chunk.len()));
    }
    request.push_str("0\r\n\r\n");
    support::raw(server.addr(), request.as_bytes())
}

/// A body of exactly `max_body_bytes` is accepted, one byte more is not:
/// declared with `Content-Length`, or counted as it arrives when chunked
/// (in two chunks, or in one chunk larger than the limit).
#[test]
fn a_body_may_be_exactly_the_limit() {
    let server = support::server_with(|c| c.max_body_bytes = 1000);
    let client = Client::new(&server);
    let (id, _) = client.open_bundled("paper");
    let path = format!("/api/sessions/{id}/advice?world=false");

    let exact = client.post_json(&path, &padded_advice(1000));
    assert_eq!(exact.status, 200, "{}", exact.text());
    let over = client.post_json(&path, &padded_advice(1001));
    assert_eq!(
        (over.status, over.error_code().as_str()),
        (413, "too_large")
    );
    assert_eq!(
        over.json()["error"]["message"],
        "the body is larger than 1000 bytes"
    );

    let body = padded_advice(1000);
    let (a, b) = body.split_at(600);
    let two = chunked_post(&server, &path, &[a, b]);
    assert_eq!(two.status, 200, "{}", two.text());
    let body = padded_advice(1001);
    let (a, b) = body.split_at(600);
    let two_over = chunked_post(&server, &path, &[a, b]);
    assert_eq!(
        (two_over.status, two_over.error_code().as_str()),
        (413, "too_large")
    );
    let one_over = chunked_post(&server, &path, &[&padded_advice(1001)]);
    assert_eq!(
        (one_over.status, one_over.error_code().as_str()),
        (413, "too_large")
    );
    let one = chunked_post(&server, &path, &[&padded_advice(999)]);
    assert_eq!(one.status, 200, "{}", one.text());
}

/// An absolute-form request target naming the server's own host is
/// answered (only another host is refused).
#[test]
fn an_absolute_target_of_the_servers_own_host_is_answered() {
    let server = support::server();
    let addr = server.addr();
    let own = support::raw(
        addr,
        format!(
            "GET http://{addr}/api/sessions HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n"
        )
        .as_bytes(),
    );
    assert_eq!(own.status, 200, "{}", own.text());
    assert_eq!(own.json(), serde_json::json!({"sessions": []}));
    let other = support::raw(
        addr,
        format!("GET http://localhost:1/api/sessions HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n")
            .as_bytes(),
    );
    assert_eq!(
        (other.status, other.error_code().as_str()),
        (403, "forbidden_host")
    );
}

/// API answers, successes and refusals alike, are never to be cached.
#[test]
fn api_answers_are_not_cached() {
    let server = support::server();
    let client = Client::new(&server);
    let (id, _) = client.open_bundled("paper");
    for (response, status) in [
        (client.get("/api/sessions"), 200),
        (client.get(&format!("/api/sessions/{id}?world=false")), 200),
        (client.advise(&id, "start", "west-office"), 200),
        (client.get(&format!("/api/sessions/{id}/scenario")), 200),
        (client.get("/api/sessions/nope"), 404),
        (client.post_json("/api/sessions", "{}"), 400),
    ] {
        assert_eq!(response.status, status, "{}", response.text());
        assert_eq!(
            response.header("cache-control"),
            Some("no-store"),
            "{status}: {:?}",
            response.headers
        );
    }
}

/// An opening names exactly one of `bundled`, `ron` and `map_text`: none
/// and two are refused, each with its own message.
#[test]
fn an_opening_names_one_source() {
    let server = support::server();
    let client = Client::new(&server);
    for (body, message) in [
        ("{}", "missing field `bundled`, `ron` or `map_text`"),
        (
            r#"{"name": "lab"}"#,
            "missing field `bundled`, `ron` or `map_text`",
        ),
        (
            r#"{"bundled": "paper", "ron": "Scenario()"}"#,
            "give one of `bundled`, `ron` and `map_text`, not bundled and ron",
        ),
    ] {
        let refused = client.post_json("/api/sessions", body);
        assert_eq!(
            (refused.status, refused.error_code().as_str()),
            (400, "bad_request"),
            "{body}"
        );
        assert_eq!(refused.json()["error"]["message"], message, "{body}");
    }
}

/// The sessions are listed oldest first, and each opening past the limit
/// closes the one used least recently (a snapshot counts as a use).
#[test]
fn sessions_are_listed_oldest_first_and_the_least_used_goes() {
    let server = support::server_with(|c| c.max_sessions = 3);
    let client = Client::new(&server);
    let listed = || -> Vec<String> {
        client.get("/api/sessions").json()["sessions"]
            .as_array()
            .expect("sessions")
            .iter()
            .map(|s| s["id"].as_str().unwrap().to_string())
            .collect()
    };
    let touch = |id: &str| {
        let r = client.get(&format!("/api/sessions/{id}?world=false"));
        assert_eq!(r.status, 200, "{id}: {}", r.text());
    };
    let a = client.open_bundled("paper").0;
    let b = client.open_bundled("paper").0;
    let c = client.open_bundled("paper").0;
    assert_eq!(listed(), [a.clone(), b.clone(), c.clone()]);
    touch(&a);
    let d = client.open_bundled("paper").0;
    assert_eq!(
        listed(),
        [a.clone(), c.clone(), d.clone()],
        "b was the least recently used"
    );
    touch(&a);
    touch(&d);
    let e = client.open_bundled("paper").0;
    assert_eq!(listed(), [a.clone(), d.clone(), e.clone()], "then c");
    touch(&e);
    touch(&a);
    let f = client.open_bundled("paper").0;
    assert_eq!(listed(), [a.clone(), e.clone(), f], "then d");
}

/// A draft's snapshots: each edit is published to its events, the world
/// in an answer is the world after the edit (not an older one), and the
/// session its task makes goes on one revision after the draft's last.
#[test]
fn a_drafts_edits_are_published_and_its_world_is_current() {
    let server = support::server();
    let client = Client::new(&server);
    let map = vec!["....................".to_string(); 12].join("\n");
    let body = serde_json::json!({"map_text": map, "name": "lab"}).to_string();
    let opened = client.post_json("/api/sessions", &body);
    assert_eq!(opened.status, 201, "{}", opened.text());
    let opened = opened.json();
    let id = opened["id"].as_str().unwrap().to_string();
    assert_eq!(
        opened["snapshot"]["world"]["via_points"],
        serde_json::json!([])
    );
    let mut events = client.events(&id);

    let names = |snapshot: &Value| -> Vec<String> {
        snapshot["world"]["via_points"]
            .as_array()
            .expect("the world's via-points")
            .iter()
            .map(|v| v["name"].as_str().unwrap().to_string())
            .collect()
    };
    let door = client.post_json(
        &format!("/api/sessions/{id}/via-points"),
        r#"{"name": "door", "cell": [1, 1]}"#,
    );
    assert_eq!(door.status, 200, "{}", door.text());
    assert_eq!(names(&door.json()), ["door"]);
    let sessions = client.get("/api/sessions").json();
    assert_eq!(sessions["sessions"][0]["revision"], door.json()["revision"]);
    let (name, data) = events.next().expect("an event");
    assert_eq!(name, "snapshot");
    let event: Value = serde_json::from_str(&data).unwrap();
    assert_eq!(event["revision"], door.json()["revision"]);
    assert!(event.get("world").is_none());

    let desk = client.post_json(
        &format!("/api/sessions/{id}/via-points?world=false"),
        r#"{"name": "desk", "cell": [10, 18]}"#,
    );
    assert_eq!(desk.status, 200, "{}", desk.text());
    let desk_revision = desk.json()["revision"].as_u64().unwrap();
    let (name, data) = events.next().expect("an event");
    assert_eq!(name, "snapshot");
    assert_eq!(data.as_bytes(), &desk.body[..]);
    let now = client.get(&format!("/api/sessions/{id}")).json();
    assert_eq!(names(&now), ["door", "desk"]);
    let sessions = client.get("/api/sessions").json();
    assert_eq!(sessions["sessions"][0]["revision"], desk_revision);

    let task = client.post_json(
        &format!("/api/sessions/{id}/task"),
        r#"{"start": "door", "target": "desk"}"#,
    );
    assert_eq!(task.status, 200, "{}", task.text());
    assert_eq!(task.json()["revision"], desk_revision + 1);
    let (name, data) = events.next().expect("an event");
    assert_eq!(name, "snapshot");
    let event: Value = serde_json::from_str(&data).unwrap();
    assert_eq!(event["revision"], desk_revision + 1);
}

/// The first progress event of an exploration is sent at once, before any
/// episode: `done` 0 and no route yet.
#[test]
fn exploration_progress_starts_at_zero() {
    let server = support::server();
    let client = Client::new(&server);
    let (id, _) = client.open_bundled("learnt-p");
    let mut events = client.events(&id);
    let answer = client.post_json(
        &format!("/api/sessions/{id}/explore?world=false"),
        r#"{"episodes": 20}"#,
    );
    assert_eq!(answer.status, 200, "{}", answer.text());
    let (name, data) = events.next().expect("an event");
    assert_eq!(name, "progress");
    assert_eq!(data, r#"{"done":0,"of":20,"route":null,"what":"explore"}"#);
}

/// A request queued behind a long one on a session that is then closed to
/// make room is refused, not run: 404 `unknown_session`, saying so.
#[test]
fn an_evicted_session_refuses_what_it_had_queued() {
    let server = support::server_with(|c| c.max_sessions = 1);
    let client = Client::new(&server);
    let (id, _) = client.open_bundled("learnt-p");
    let mut events = client.events(&id);
    let long = {
        let (client, id) = (client.clone(), id.clone());
        std::thread::spawn(move || {
            client.post_json(
                &format!("/api/sessions/{id}/explore?world=false"),
                r#"{"episodes": 30000}"#,
            )
        })
    };
    // The exploration has started: its first progress event.
    let (name, _) = events.next().expect("an event");
    assert_eq!(name, "progress");
    let queued = {
        let (client, id) = (client.clone(), id.clone());
        std::thread::spawn(move || client.advise(&id, "start", "west-office"))
    };
    std::thread::sleep(Duration::from_millis(300));
    let (other, _) = client.open_bundled("paper");
    let refused = queued.join().expect("the queued request");
    assert_eq!(
        (refused.status, refused.error_code().as_str()),
        (404, "unknown_session"),
        "{}",
        refused.text()
    );
    assert_eq!(
        refused.json()["error"]["message"],
        "the session was closed to make room for newer ones before this request ran"
    );
    // The request that was running when the session was closed finishes.
    assert_eq!(long.join().expect("the exploration").status, 200);
    assert_eq!(
        client.get(&format!("/api/sessions/{id}")).status,
        404,
        "closed"
    );
    assert_eq!(
        client
            .get(&format!("/api/sessions/{other}?world=false"))
            .status,
        200
    );
}

/// While one opening holds the only slot, one more may wait
/// (`max_queued_openings: 1`) and the next is refused at once with 503
/// `busy` and `Retry-After: 1`; once they are done, the place in the queue
/// is free again.
#[test]
fn one_opening_may_wait_for_the_slot_and_the_next_is_busy() {
    let server = support::server_with(|c| {
        c.max_openings = 1;
        c.max_queued_openings = 1;
    });
    let client = Client::new(&server);
    for round in 0..2 {
        let open = |body: String| {
            let client = client.clone();
            std::thread::spawn(move || client.post_json("/api/sessions", &body))
        };
        // A map of 1500 × 1500 free cells takes about a second to open.
        let big = vec![".".repeat(1500); 1500].join("\n");
        let slow = open(serde_json::json!({"map_text": big, "name": "big"}).to_string());
        std::thread::sleep(Duration::from_millis(100));
        let waiting = open(r#"{"bundled": "paper"}"#.to_string());
        std::thread::sleep(Duration::from_millis(100));
        let refused = client.post_json("/api/sessions", r#"{"bundled": "paper"}"#);
        assert_eq!(
            (refused.status, refused.error_code().as_str()),
            (503, "busy"),
            "round {round}: {}",
            refused.text()
        );
        assert_eq!(refused.header("retry-after"), Some("1"));
        assert_eq!(slow.join().unwrap().status, 201, "round {round}");
        assert_eq!(waiting.join().unwrap().status, 201, "round {round}");
    }
}

/// The server's own errors print as `STATUS (CODE): MESSAGE (hint: HINT)`;
/// codes print and compare as their names.
#[test]
fn errors_print_their_status_code_message_and_hint() {
    let server = support::server();
    let e = server.open_bundled("nope").unwrap_err();
    assert_eq!(
        e.to_string(),
        "422 (unknown_scenario): there is no bundled scenario \"nope\" (hint: the bundled scenarios are paper, adversarial, naive-loop, learnt-p, patrol, pbrs, feature-target, turtlebot3)"
    );
    let busy = ErrorCode::Server(ServerCode::Busy);
    assert_eq!(busy.to_string(), "busy");
    assert_eq!(format!("[{busy}]"), "[busy]");
    assert!(busy == "busy");
    assert!(busy != "bus");
    assert!(busy != "internal");
}

/// The server's `Debug` shows its address, and it answers exactly the
/// loopback names and its bound address, each bare and with its port.
#[test]
fn the_server_shows_its_address_and_its_host_names() {
    let server = support::server();
    let addr = server.addr();
    let port = addr.port();
    assert_eq!(
        format!("{server:?}"),
        format!("Server {{ addr: {addr}, .. }}")
    );
    assert_eq!(server.url(), format!("http://{addr}/"));
    let expected: Vec<String> = [
        "localhost".to_string(),
        format!("localhost:{port}"),
        "127.0.0.1".to_string(),
        format!("127.0.0.1:{port}"),
        "[::1]".to_string(),
        format!("[::1]:{port}"),
    ]
    .into();
    assert_eq!(server.allowed_hosts(), &expected[..]);
    assert_eq!(derive_allowed_hosts(addr, &[]), expected);
}

/// `serve_until_ctrl_c` serves until the process gets SIGINT, then stops
/// serving and returns `Ok`.
#[test]
fn serve_until_ctrl_c_serves_until_sigint() {
    let server = support::server();
    let addr = server.addr();
    let serving = std::thread::spawn(move || server.serve_until_ctrl_c());
    // The thread must have installed its handler before the signal comes
    // (tokio's, process-wide); on a loaded 2-core machine, give it time.
    std::thread::sleep(Duration::from_millis(1500));
    assert!(!serving.is_finished(), "it serves until Ctrl-C");
    let client = Client {
        addr,
        host: addr.to_string(),
    };
    assert_eq!(client.get("/api/sessions").status, 200);
    let sent = std::process::Command::new("kill")
        .args(["-INT", &std::process::id().to_string()])
        .status()
        .expect("kill runs");
    assert!(sent.success());
    let returned = serving.join().expect("the serving thread");
    assert!(returned.is_ok(), "{returned:?}");
    assert!(
        std::net::TcpStream::connect_timeout(&addr, Duration::from_secs(2)).is_err(),
        "no longer listening"
    );
}

/// Shutting down, or dropping, a server lets a request in flight finish:
/// an opening that takes a few tenths of a second, started just before,
/// is answered 201, and the server listens no more afterwards.
#[test]
fn a_request_in_flight_finishes_when_the_server_stops() {
    for how in ["shutdown", "drop"] {
        let server = support::server();
        let addr = server.addr();
        let client = Client::new(&server);
        // 800 × 800 free cells: about a third of a second to open.
        let map = vec![".".repeat(800); 800].join("\n");
        let body = serde_json::json!({"map_text": map, "name": "lab"}).to_string();
        let opening = std::thread::spawn(move || client.post_json("/api/sessions", &body));
        // Long enough for the request to be accepted on a loaded machine,
        // short enough for the opening to be still running.
        std::thread::sleep(Duration::from_millis(150));
        if how == "shutdown" {
            server.shutdown();
        } else {
            drop(server);
        }
        let answered = opening.join().expect("the opening");
        assert_eq!(answered.status, 201, "{how}: {}", answered.text());
        assert!(
            std::net::TcpStream::connect_timeout(&addr, Duration::from_secs(2)).is_err(),
            "{how}: no longer listening"
        );
    }
}
