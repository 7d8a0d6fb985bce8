//! Every endpoint's happy path on the bundled paper scenario, and every
//! kind of refusal, over real HTTP.

mod support;

use sculpt_scenario::Scenario;
use serde_json::Value;
use support::{Client, route};

const ROUTE_A: [&str; 4] = ["start", "hall-n", "hall-e", "target"];
const ROUTE_B: [&str; 5] = ["start", "west-office", "hall-w", "hall-s", "target"];
const ROUTE_C: [&str; 5] = ["start", "west-office", "hall-n", "hall-e", "target"];

#[test]
fn the_page_and_its_assets_are_served() {
    let server = support::server();
    let client = Client::new(&server);
    let check = |path: &str, kind: &str| {
        let response = client.get(path);
        assert_eq!(response.status, 200, "{path}");
        assert!(
            response
                .header("content-type")
                .unwrap_or("")
                .starts_with(kind),
            "{path}: {:?}",
            response.header("content-type")
        );
        assert!(
            response.header("content-security-policy").is_some(),
            "{path}"
        );
        assert_eq!(response.header("x-content-type-options"), Some("nosniff"));
        response.text()
    };
    check("/?session=abc", "text/html");
    let index = check("/", "text/html");
    assert!(index.contains(r#"<script type="module" src="/main.js"></script>"#));
    assert!(index.contains(r#"href="/advisor.css""#));
    check("/advisor.css", "text/css");

    // The modules, followed from main.js through their imports: every one is
    // served as JavaScript by the server itself (nothing from elsewhere).
    let mut seen = vec!["/main.js".to_string()];
    let mut next = 0;
    while next < seen.len() {
        let path = seen[next].clone();
        next += 1;
        let text = check(&path, "text/javascript");
        for line in text.lines().filter(|l| l.starts_with("import ")) {
            let target = line
                .rsplit_once(" from '")
                .and_then(|(_, rest)| rest.strip_suffix("';"))
                .unwrap_or_else(|| panic!("{path}: an import of a local module: {line}"));
            let target = target
                .strip_prefix("./")
                .unwrap_or_else(|| panic!("{path}: imports {target}, not a module of the page"));
            let target = format!("/{target}");
            if !seen.contains(&target) {
                seen.push(target);
            }
        }
    }
    assert!(seen.len() >= 10, "the page's modules: {seen:?}");
    assert_eq!(client.get("/advisor.js").status, 404);
}

/// The paper's Figure 4 through the API: advice 1, advice 2, undo, redo,
/// the session's listing, its snapshot with and without the world.
#[test]
fn advice_undo_and_redo_on_the_paper_scenario() {
    let server = support::server();
    let client = Client::new(&server);
    let (id, first) = client.open_bundled("paper");
    assert!(
        first["world"]["via_points"]
            .as_array()
            .is_some_and(|v| v.len() > 20)
    );
    assert_eq!(route(&first), ROUTE_A);
    assert_eq!(first["timeline"]["can_undo"], false);

    let b = client.advise(&id, "start", "west-office");
    assert_eq!(b.status, 200, "{}", b.text());
    let b = b.json();
    assert_eq!(route(&b), ROUTE_B);
    assert!(
        b.get("world").is_none(),
        "?world=false leaves the world out"
    );

    let c = client.post_json(
        &format!("/api/sessions/{id}/advice"),
        r#"{"pair": ["hall-w", "start"]}"#,
    );
    assert_eq!(c.status, 200, "{}", c.text());
    let c = c.json();
    assert_eq!(route(&c), ROUTE_C);
    assert!(c["world"].is_object(), "the world by default");
    let neutralised = c["learning"]["neutralised"]
        .as_array()
        .expect("neutralised");
    assert!(
        neutralised.iter().any(|n| n["state"] == "hall-w"
            && n["action"] == "start"
            && n["closes_loop"] == serde_json::json!(["hall-w", "start", "west-office", "hall-w"])
            && n["text"]
                .as_str()
                .is_some_and(|t| t.starts_with("neutralised by the bound"))),
        "{neutralised:?}"
    );
    assert!(c["revision"].as_u64() > b["revision"].as_u64());
    assert_eq!(c["timeline"]["steps"].as_array().map(Vec::len), Some(3));

    let undone = client.post_json(&format!("/api/sessions/{id}/undo?world=false"), "");
    assert_eq!(undone.status, 200, "{}", undone.text());
    let undone = undone.json();
    assert_eq!(route(&undone), ROUTE_B);
    assert_eq!(undone["timeline"]["redo"].as_array().map(Vec::len), Some(1));
    let redone = client.post_json(&format!("/api/sessions/{id}/redo?world=false"), "");
    assert_eq!(redone.status, 200, "{}", redone.text());
    assert_eq!(route(&redone.json()), ROUTE_C);

    let snapshot = client
        .get(&format!("/api/sessions/{id}?world=false"))
        .json();
    assert_eq!(route(&snapshot), ROUTE_C);
    assert!(snapshot.get("world").is_none());
    assert!(client.get(&format!("/api/sessions/{id}")).json()["world"].is_object());

    let list = client.get("/api/sessions").json();
    let sessions = list["sessions"].as_array().expect("sessions");
    assert_eq!(sessions.len(), 1, "{list}");
    assert_eq!(sessions[0]["id"], id.as_str());
    assert_eq!(sessions[0]["name"], "paper");
    assert_eq!(sessions[0]["revision"], snapshot["revision"]);
}

/// The saved scenario is accepted as an upload and replays to the same
/// final route; posting it back opens a session at that route.
#[test]
fn the_saved_scenario_replays_to_the_same_route() {
    let server = support::server();
    let client = Client::new(&server);
    let (id, _) = client.open_bundled("paper");
    client.advise(&id, "start", "west-office");
    let last = client.advise(&id, "hall-w", "start").json();
    let saved = client.get(&format!("/api/sessions/{id}/scenario"));
    assert_eq!(saved.status, 200);
    assert_eq!(
        saved.header("content-type"),
        Some("text/plain; charset=utf-8")
    );
    assert_eq!(
        saved.header("content-disposition"),
        Some("attachment; filename=\"paper.ron\"")
    );
    let text = saved.text();
    let scenario =
        Scenario::parse_uploaded(&text, "saved.ron").unwrap_or_else(|e| panic!("{e}\n{text}"));
    let replay = scenario.replay().unwrap_or_else(|e| panic!("{e}"));
    let phase = replay.phases.last().expect("a phase");
    let names: Vec<&str> = phase
        .greedy_path
        .iter()
        .map(|&s| scenario.state_name(s))
        .collect();
    assert_eq!(names, route(&last));

    let reopened = client.request(
        "POST",
        "/api/sessions",
        &[("Content-Type", "text/plain")],
        text.as_bytes(),
    );
    assert_eq!(reopened.status, 201, "{}", reopened.text());
    assert_eq!(route(&reopened.json()["snapshot"]), ROUTE_C);
    let as_json = serde_json::json!({"ron": text, "fresh": true}).to_string();
    let fresh = client.post_json("/api/sessions", &as_json);
    assert_eq!(fresh.status, 201, "{}", fresh.text());
    assert_eq!(route(&fresh.json()["snapshot"]), ROUTE_A);
}

#[test]
fn events_deliver_a_snapshot_after_advice() {
    let server = support::server();
    let client = Client::new(&server);
    let (id, first) = client.open_bundled("paper");
    let mut events = client.events(&id);
    let answered = client.advise(&id, "start", "west-office");
    let answer = answered.json();
    let (name, data) = events.next().expect("an event");
    assert_eq!(name, "snapshot");
    // One snapshot, serialised once: the event's data is the answer's body
    // (both without the world), byte for byte.
    assert_eq!(data.as_bytes(), &answered.body[..]);
    let event: Value = serde_json::from_str(&data).expect("JSON data");
    assert_eq!(event["revision"], answer["revision"]);
    assert!(event["revision"].as_u64() > first["revision"].as_u64());
    assert!(event.get("world").is_none(), "events leave the world out");
    assert_eq!(route(&event), ROUTE_B);
}

#[test]
fn exploration_sends_progress_then_a_snapshot() {
    let server = support::server();
    let client = Client::new(&server);
    let (id, first) = client.open_bundled("learnt-p");
    assert_eq!(first["task"]["probabilities_learnt"], true);
    let mut events = client.events(&id);
    let answer = client.post_json(
        &format!("/api/sessions/{id}/explore?world=false"),
        r#"{"episodes": 40}"#,
    );
    assert_eq!(answer.status, 200, "{}", answer.text());
    let mut names = Vec::new();
    while let Some((name, data)) = events.next() {
        let done = name == "snapshot";
        if name == "progress" {
            let progress: Value = serde_json::from_str(&data).unwrap();
            assert_eq!(progress["what"], "explore");
            assert_eq!(progress["of"], 40);
            if progress["done"].as_u64() > Some(0) {
                // The route after the chunk just explored.
                let states = progress["route"]["states"].as_array().unwrap();
                assert!(!states.is_empty(), "{data}");
            }
        }
        names.push(name);
        if done {
            break;
        }
    }
    assert!(names.len() >= 2 && names[0] == "progress", "{names:?}");
    let explored = answer.json();
    assert!(explored["learning"]["executions"].as_u64() > first["learning"]["executions"].as_u64());
    let too_many = client.post_json(&format!("/api/sessions/{id}/explore"), r#"{"episodes": 0}"#);
    assert_eq!(
        (too_many.status, too_many.error_code().as_str()),
        (422, "out_of_range")
    );
}

#[test]
fn a_map_is_a_draft_until_its_task_is_chosen() {
    let server = support::server();
    let client = Client::new(&server);
    let map: String = (0..12)
        .map(|r| {
            if r == 6 {
                "....##..............\n"
            } else {
                "....................\n"
            }
        })
        .collect();
    let body = serde_json::json!({"map_text": map, "name": "lab"}).to_string();
    let opened = client.post_json("/api/sessions", &body);
    assert_eq!(opened.status, 201, "{}", opened.text());
    let opened = opened.json();
    let id = opened["id"].as_str().unwrap().to_string();
    assert!(opened["snapshot"]["task"].is_null());
    let advice = client.advise(&id, "a", "b");
    assert_eq!(
        (advice.status, advice.error_code().as_str()),
        (409, "no_task")
    );
    for (name, cell) in [("door", "[1, 1]"), ("desk", "[10, 18]")] {
        let added = client.post_json(
            &format!("/api/sessions/{id}/via-points?world=false"),
            &format!(r#"{{"name": "{name}", "cell": {cell}}}"#),
        );
        assert_eq!(added.status, 200, "{}", added.text());
    }
    let obstacle = client.post_json(
        &format!("/api/sessions/{id}/via-points"),
        r#"{"name": "x", "cell": [6, 4]}"#,
    );
    assert_eq!(
        (obstacle.status, obstacle.error_code().as_str()),
        (422, "invalid_edit")
    );
    let task = client.post_json(
        &format!("/api/sessions/{id}/task"),
        r#"{"start": "door", "target": "desk"}"#,
    );
    assert_eq!(task.status, 200, "{}", task.text());
    let task = task.json();
    assert_eq!(route(&task).first().map(String::as_str), Some("door"));
    assert_eq!(route(&task).last().map(String::as_str), Some("desk"));
    let again = client.post_json(
        &format!("/api/sessions/{id}/via-points"),
        r#"{"name": "z", "cell": [2, 2]}"#,
    );
    assert_eq!(
        (again.status, again.error_code().as_str()),
        (409, "not_a_draft")
    );
    let saved = client.get(&format!("/api/sessions/{id}/scenario"));
    assert_eq!(saved.status, 200, "{}", saved.text());
    Scenario::parse_uploaded(&saved.text(), "lab.ron").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn the_host_must_be_the_servers_own() {
    let server = support::server();
    let port = server.addr().port();
    let mut client = Client::new(&server);
    for host in [
        "evil.example",
        "evil.example:80",
        &format!("127.0.0.2:{port}"),
        &format!("localhost:{}", port + 1),
    ] {
        client.host = host.to_string();
        let response = client.get("/api/sessions");
        assert_eq!(
            (response.status, response.error_code().as_str()),
            (403, "forbidden_host"),
            "{host}"
        );
        assert_eq!(client.get("/").status, 403, "the page too: {host}");
    }
    for host in [
        format!("localhost:{port}"),
        format!("LOCALHOST:{port}"),
        "localhost".into(),
        format!("127.0.0.1:{port}"),
        format!("[::1]:{port}"),
    ] {
        client.host = host.clone();
        assert_eq!(client.get("/api/sessions").status, 200, "{host}");
    }
    let no_host = support::raw(server.addr(), b"GET /api/sessions HTTP/1.0\r\n\r\n");
    assert_eq!(
        (no_host.status, no_host.error_code().as_str()),
        (403, "forbidden_host")
    );
    let absolute = support::raw(
        server.addr(),
        format!("GET http://evil.example/api/sessions HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n\r\n").as_bytes(),
    );
    assert_eq!(absolute.status, 403);
}

#[test]
fn other_origins_are_refused() {
    let server = support::server();
    let client = Client::new(&server);
    let port = server.addr().port();
    let body = br#"{"bundled": "paper"}"#;
    for origin in [
        "http://evil.example",
        "null",
        &format!("http://localhost:{}", port + 1),
        "http://localhost",
    ] {
        let response = client.request(
            "POST",
            "/api/sessions",
            &[("Content-Type", "application/json"), ("Origin", origin)],
            body,
        );
        assert_eq!(
            (response.status, response.error_code().as_str()),
            (403, "forbidden_origin"),
            "{origin}"
        );
    }
    let cross = client.request(
        "GET",
        "/api/sessions",
        &[("Sec-Fetch-Site", "cross-site")],
        b"",
    );
    assert_eq!(cross.status, 403);
    let own = client.request(
        "GET",
        "/api/sessions",
        &[("Origin", &format!("http://localhost:{port}"))],
        b"",
    );
    assert_eq!(own.status, 200);
    assert!(
        client.get("/api/sessions").json()["sessions"]
            .as_array()
            .is_some_and(Vec::is_empty)
    );
}

#[test]
fn bodies_are_limited() {
    let server = support::server_with(|c| c.max_body_bytes = 1000);
    let client = Client::new(&server);
    let (id, _) = client.open_bundled("paper");
    let big = format!(
        r#"{{"pair": ["start", "west-office"], "x": "{}"}}"#,
        "y".repeat(2000)
    );
    let response = client.post_json(&format!("/api/sessions/{id}/advice"), &big);
    assert_eq!(
        (response.status, response.error_code().as_str()),
        (413, "too_large")
    );
    // Declared too large: refused before the body is read.
    let declared = support::raw(
        server.addr(),
        format!("POST /api/sessions HTTP/1.1\r\nHost: {}\r\nContent-Length: 5000000\r\nConnection: close\r\n\r\n{{}}", server.addr()).as_bytes(),
    );
    assert_eq!(declared.status, 413);
    // Chunked, no length: counted as it arrives.
    let chunk = "z".repeat(600);
    let chunked = support::raw(
        server.addr(),
        format!(
            "POST /api/sessions HTTP/1.1\r\nHost: {}\r\nTransfer-Encoding: chunked\r\nConnection: close\r\n\r\n258\r\n{chunk}\r\n258\r\n{chunk}\r\n0\r\n\r\n",
            server.addr()
        )
        .as_bytes(),
    );
    assert_eq!(
        (chunked.status, chunked.error_code().as_str()),
        (413, "too_large")
    );
    assert_eq!(
        client.advise(&id, "start", "west-office").status,
        200,
        "still serving"
    );
}

#[test]
fn refusals_are_json_with_the_right_status() {
    let server = support::server();
    let client = Client::new(&server);
    let (id, _) = client.open_bundled("paper");
    let s = |path: &str| format!("/api/sessions/{id}{path}");
    let cases: Vec<(support::Response, u16, &str)> = vec![
        (client.get("/api/sessions/nope"), 404, "unknown_session"),
        (
            client.advise("nope", "start", "west-office"),
            404,
            "unknown_session",
        ),
        (client.get("/api/nothing"), 404, "not_found"),
        (client.get("/favicon.ico"), 404, "not_found"),
        (
            client.request("DELETE", "/api/sessions", &[], b""),
            405,
            "method_not_allowed",
        ),
        (client.get(&s("/advice")), 405, "method_not_allowed"),
        (
            client.request("PUT", &s(""), &[], b""),
            405,
            "method_not_allowed",
        ),
        (
            client.post_json(&s("/advice"), r#"{"pair": ["start", "west-office""#),
            400,
            "bad_request",
        ),
        (
            client.post_json(&s("/advice"), r#"{"pair": "start"}"#),
            400,
            "bad_request",
        ),
        (
            client.post_json(&s("/explore"), r#"{"episodes": 1e999}"#),
            400,
            "bad_request",
        ),
        (client.get(&s("?world=perhaps")), 400, "bad_request"),
        (
            client.advise(&id, "start", "nowhere"),
            422,
            "unknown_via_point",
        ),
        (client.advise(&id, "start", "target"), 422, "not_applicable"),
        (client.post_json(&s("/undo"), ""), 409, "nothing_to_undo"),
        (client.post_json(&s("/redo"), ""), 409, "nothing_to_redo"),
        (
            client.post_json(&s("/explore"), r#"{"episodes": 5}"#),
            409,
            "nothing_to_explore",
        ),
        (
            client.post_json(&s("/via-points"), r#"{"name": "x", "cell": [1, 1]}"#),
            409,
            "not_a_draft",
        ),
        (
            client.post_json("/api/sessions", r#"{"bundled": "../paper"}"#),
            422,
            "unknown_scenario",
        ),
        (
            client.request("POST", "/api/sessions", &[], b"Scenario(name: \"x\")"),
            422,
            "invalid_scenario",
        ),
        (
            client.post_json("/api/sessions", r##"{"map_text": "#x#"}"##),
            422,
            "invalid_edit",
        ),
    ];
    for (response, status, code) in cases {
        assert_eq!(
            (response.status, response.error_code().as_str()),
            (status, code),
            "{}",
            response.text()
        );
        assert_eq!(response.header("content-type"), Some("application/json"));
    }
    let bad = client
        .post_json(&s("/advice"), r#"{"pair": ["start", "west-office""#)
        .json();
    let message = bad["error"]["message"].as_str().unwrap();
    assert!(
        message.contains("not valid JSON") && message.contains("line 1"),
        "{message}"
    );
    let unknown = client.advise(&id, "start", "west-offise").json();
    assert!(
        unknown["error"]["hint"]
            .as_str()
            .is_some_and(|h| h.contains("west-office")),
        "{unknown}"
    );
    let wrong_field = client
        .post_json(&s("/advice"), r#"{"pair": ["start", 7]}"#)
        .json();
    assert!(
        wrong_field["error"]["message"]
            .as_str()
            .unwrap()
            .contains("`pair`"),
        "{wrong_field}"
    );
}

#[test]
fn the_least_recently_used_session_is_closed_first() {
    let server = support::server_with(|c| c.max_sessions = 2);
    let client = Client::new(&server);
    let (first, _) = client.open_bundled("paper");
    let (second, _) = client.open_bundled("paper");
    assert_eq!(
        client
            .get(&format!("/api/sessions/{first}?world=false"))
            .status,
        200
    );
    let (third, _) = client.open_bundled("paper");
    assert_eq!(
        client.get(&format!("/api/sessions/{second}")).status,
        404,
        "the least recently used"
    );
    for id in [&first, &third] {
        assert_eq!(
            client
                .get(&format!("/api/sessions/{id}?world=false"))
                .status,
            200
        );
    }
    assert_eq!(
        client.get("/api/sessions").json()["sessions"]
            .as_array()
            .map(Vec::len),
        Some(2)
    );
}

#[test]
fn the_owner_opens_files_and_bundled_scenarios() {
    let root = sculpt_advisor::default_root();
    let server = support::server_with(|c| {
        c.initial = Some(sculpt_advisor::Initial::Bundled("paper".into()))
    });
    let client = Client::new(&server);
    let initial = server
        .initial_session()
        .expect("an initial session")
        .to_string();
    assert_eq!(
        route(&client.get(&format!("/api/sessions/{initial}")).json()),
        ROUTE_A
    );
    assert_eq!(
        server.session_url(&initial),
        format!("http://{}/?session={initial}", server.addr())
    );

    let kept = server
        .open_file(&root.join("scenarios/paper.ron"))
        .expect("opens");
    let snapshot = client
        .get(&format!("/api/sessions/{kept}?world=false"))
        .json();
    assert_eq!(route(&snapshot), ROUTE_C, "the timeline kept");
    assert_eq!(
        snapshot["timeline"]["steps"].as_array().map(Vec::len),
        Some(3)
    );

    let map = server
        .open_file(&root.join("scenarios/maps/turtlebot3_world/map.yaml"))
        .expect("a map opens as a draft");
    assert!(client.get(&format!("/api/sessions/{map}")).json()["task"].is_null());

    assert!(matches!(
        server.open_file(std::path::Path::new("x.exe")),
        Err(sculpt_advisor::AdvisorError::UnknownFileKind { .. })
    ));
    assert!(matches!(
        server.open_file(&root.join("missing.ron")),
        Err(sculpt_advisor::AdvisorError::Open(_))
    ));
    assert!(server.open_bundled("../../etc/passwd").is_err());
    server.shutdown();
}

#[test]
fn a_bound_address_in_use_is_an_error() {
    let server = support::server();
    let taken = sculpt_advisor::Server::start(sculpt_advisor::ServerConfig {
        bind: server.addr(),
        ..Default::default()
    });
    assert!(matches!(
        taken,
        Err(sculpt_advisor::AdvisorError::Bind { .. })
    ));
}

#[test]
fn uploaded_worlds_are_held_to_the_servers_ceiling() {
    // A ceiling below the paper world's estimate: its saved scenario and a
    // map are both refused when uploaded, never built.
    let server = support::server_with(|c| c.max_world_bytes = 10_000);
    let client = Client::new(&server);
    let paper = Scenario::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/paper.ron"
    ))
    .unwrap();
    let text = paper.to_ron(paper.timeline(), paper.expect());
    let refused = client.request(
        "POST",
        "/api/sessions",
        &[("Content-Type", "text/plain")],
        text.as_bytes(),
    );
    assert_eq!(refused.status, 422, "{}", refused.text());
    assert!(refused.text().contains("estimated"), "{}", refused.text());
    let map = vec![".".repeat(200); 200].join("\n");
    let body = serde_json::json!({"map_text": map, "name": "big"}).to_string();
    let refused = client.post_json("/api/sessions", &body);
    assert_eq!(refused.status, 422, "{}", refused.text());
    // A scenario cannot raise the ceiling itself.
    let raised = text.replace("max_memory_gb: None", "max_memory_gb: Some(100.0)");
    assert_ne!(raised, text, "the saved world states max_memory_gb");
    let refused = client.request(
        "POST",
        "/api/sessions",
        &[("Content-Type", "text/plain")],
        raised.as_bytes(),
    );
    assert_eq!(refused.status, 422, "{}", refused.text());
    assert!(
        refused.text().contains("cannot raise the work limit"),
        "{}",
        refused.text()
    );
    // Within the default ceiling the same upload opens.
    let server = support::server();
    let opened = Client::new(&server).request(
        "POST",
        "/api/sessions",
        &[("Content-Type", "text/plain")],
        text.as_bytes(),
    );
    assert_eq!(opened.status, 201, "{}", opened.text());
}

/// A command's snapshot says how long the server took for it and when it
/// left (`Server-Timing`), for the page's split of its latency; the first
/// figure is the server's time, so it lies within the request's own.
#[test]
fn a_commands_snapshot_carries_its_server_timing() {
    let server = support::server();
    let client = Client::new(&server);
    let (id, _) = client.open_bundled("paper");
    let before = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_secs_f64()
        * 1e3;
    let asked = std::time::Instant::now();
    let b = client.advise(&id, "start", "west-office");
    let took = asked.elapsed().as_secs_f64() * 1e3;
    assert_eq!(b.status, 200, "{}", b.text());
    let timing = b.header("server-timing").expect("a Server-Timing header");
    let number = |prefix: &str| -> f64 {
        let rest = &timing[timing
            .find(prefix)
            .unwrap_or_else(|| panic!("{prefix} in {timing}"))
            + prefix.len()..];
        let end = rest
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(rest.len());
        rest[..end]
            .parse()
            .unwrap_or_else(|e| panic!("{timing}: {e}"))
    };
    assert!(timing.starts_with("session;dur="), "{timing}");
    let dur = number("session;dur=");
    assert!(
        dur > 0.0 && dur <= took,
        "server {dur} ms, request {took} ms: {timing}"
    );
    let sent = number("sent;desc=\"");
    assert!(
        sent >= before - 1.0 && sent <= before + took + 1.0,
        "sent at {sent}, asked at {before}, took {took} ms: {timing}"
    );
    // An error carries none: there is no snapshot to time.
    let refused = client.advise(&id, "start", "nowhere");
    assert_eq!(refused.status, 422, "{}", refused.text());
    assert_eq!(refused.header("server-timing"), None);
}
