//! Random requests to every endpoint: random methods, paths under
//! `/api/…`, random and malformed bodies. The server answers each with a
//! 2xx or a 4xx (never a 5xx), every 4xx is a JSON error body, and it still
//! answers afterwards.

mod support;

use std::sync::OnceLock;

use proptest::prelude::*;
use sculpt_advisor::Server;
use support::Client;

/// One server and one paper session for all cases.
fn fixture() -> &'static (Server, String) {
    static FIXTURE: OnceLock<(Server, String)> = OnceLock::new();
    FIXTURE.get_or_init(|| {
        let server = support::server();
        let (id, _) = Client::new(&server).open_bundled("paper");
        (server, id)
    })
}

/// The session endpoints with the method each takes, and a few that do
/// not exist.
const ENDPOINTS: [(&str, &str); 12] = [
    ("", "GET"),
    ("/advice", "POST"),
    ("/advice", "POST"),
    ("/undo", "POST"),
    ("/redo", "POST"),
    ("/explore", "POST"),
    ("/via-points", "POST"),
    ("/task", "POST"),
    ("/scenario", "GET"),
    ("/events", "GET"),
    ("/nothing", "GET"),
    ("/advice/extra", "POST"),
];

const METHODS: [&str; 7] = ["GET", "POST", "PUT", "DELETE", "PATCH", "HEAD", "OPTIONS"];

/// A session id: the real one (`None`), a random word, or a
/// percent-encoded one (some not UTF-8).
fn id() -> impl Strategy<Value = Option<String>> {
    prop_oneof![
        6 => Just(None),
        1 => "[a-z0-9_.-]{0,20}".prop_map(Some),
        1 => prop::sample::select(vec!["%ff%fe", "%2e%2e", "%00", "a%20b", "%zz", "..", "%2F"]).prop_map(|s| Some(s.to_string())),
    ]
}

/// A method, a path (`{ID}` standing for the real session's id) and
/// whether it names the real session: mostly an endpoint with its own
/// method, sometimes another method, sometimes another path under `/api`.
fn request_line() -> impl Strategy<Value = (&'static str, String, bool)> {
    let query = prop::sample::select(vec![
        "",
        "",
        "?world=false",
        "?world=true",
        "?world=nope",
        "?x=1&world=0",
        "?world",
    ]);
    let kind = prop_oneof![8 => Just(0u8), 1 => Just(1u8), 1 => Just(2u8), 1 => Just(3u8)];
    (
        kind,
        id(),
        prop::sample::select(ENDPOINTS.to_vec()),
        prop::sample::select(METHODS.to_vec()),
        query,
        "[a-z/]{0,12}",
    )
        .prop_map(
            |(kind, id, (endpoint, own), other, query, random)| match kind {
                2 => (other, format!("/api/{random}{query}"), false),
                3 => (
                    if random.len() % 2 == 0 { "POST" } else { other },
                    format!("/api/sessions{query}"),
                    false,
                ),
                _ => {
                    let method = if kind == 0 { own } else { other };
                    let real = id.is_none();
                    let shown = id.unwrap_or_else(|| "{ID}".to_string());
                    (
                        method,
                        format!("/api/sessions/{shown}{endpoint}{query}"),
                        real,
                    )
                }
            },
        )
}

fn json_value() -> impl Strategy<Value = serde_json::Value> {
    let leaf = prop_oneof![
        Just(serde_json::Value::Null),
        any::<bool>().prop_map(serde_json::Value::from),
        any::<i64>().prop_map(serde_json::Value::from),
        any::<f64>()
            .prop_filter("finite", |f| f.is_finite())
            .prop_map(serde_json::Value::from),
        prop::sample::select(vec![
            "start",
            "west-office",
            "hall-w",
            "target",
            "NaN",
            "Infinity",
            "",
            "x\u{0}y"
        ])
        .prop_map(serde_json::Value::from),
    ];
    leaf.prop_recursive(3, 12, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(serde_json::Value::from),
            prop::collection::btree_map(
                prop::sample::select(vec![
                    "pair", "state", "from", "episodes", "name", "cell", "start", "target",
                    "bundled", "ron", "map_text", "fresh"
                ])
                .prop_map(String::from),
                inner,
                0..4
            )
            .prop_map(|m| serde_json::Value::Object(m.into_iter().collect())),
        ]
    })
}

const VALID: [&str; 8] = [
    r#"{"pair": ["start", "west-office"]}"#,
    r#"{"pair": ["hall-w", "start"]}"#,
    r#"{"state": "hall-n"}"#,
    r#"{"state": "target", "from": "west-office"}"#,
    r#"{"episodes": 3}"#,
    r#"{"name": "door", "cell": [1, 1]}"#,
    r#"{"start": "start", "target": "target"}"#,
    r#"{"bundled": "paper"}"#,
];

fn body() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        1 => Just(Vec::new()),
        2 => prop::collection::vec(any::<u8>(), 0..200),
        2 => (prop::sample::select(VALID.to_vec()), any::<prop::sample::Index>())
            .prop_map(|(v, cut)| v.as_bytes()[..cut.index(v.len() + 1)].to_vec()),
        2 => prop::sample::select(VALID.to_vec()).prop_map(|v| v.as_bytes().to_vec()),
        2 => json_value().prop_map(|v| v.to_string().into_bytes()),
        1 => prop::sample::select(vec![
            r#"{"episodes": 1e999}"#, r#"{"episodes": 18446744073709551616}"#, r#"{"episodes": -1}"#,
            r#"{"episodes": "NaN"}"#, r#"{"episodes": NaN}"#, r#"{"cell": [1e308, -0.0], "name": "n"}"#,
            r#"{"pair": ["start", "west-office", "x"]}"#, r#"{"pair": [null, {}]}"#, "[[[[[[[[[[[[", r#""\ud800""#,
            "Scenario(name: \"x\", world: Grid(rows: []))",
        ]).prop_map(|v| v.as_bytes().to_vec()),
    ]
}

fn content_type() -> impl Strategy<Value = Option<&'static str>> {
    prop::sample::select(vec![
        Some("application/json"),
        Some("text/plain"),
        Some("application/json; charset=utf-8"),
        None,
    ])
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn every_answer_is_2xx_or_a_json_4xx(
        (method, path, real) in request_line(),
        body in body(),
        content_type in content_type(),
    ) {
        let (server, id) = fixture();
        let client = Client::new(server);
        let path = if real { path.replace("{ID}", id) } else { path };
        // An event stream would not end: its status is all there is to see.
        prop_assume!(!(method == "GET" && path.contains("/events") && real));
        let headers: Vec<(&str, &str)> = content_type.map(|c| ("Content-Type", c)).into_iter().collect();
        let response = client.request(method, &path, &headers, &body);
        prop_assert!(
            (200..300).contains(&response.status) || (400..500).contains(&response.status),
            "{method} {path}: {} {}", response.status, response.text()
        );
        if response.status >= 400 && method != "HEAD" {
            let json: serde_json::Value = serde_json::from_slice(&response.body)
                .map_err(|e| TestCaseError::fail(format!("{method} {path}: not JSON ({e}): {}", response.text())))?;
            prop_assert!(json["error"]["code"].is_string(), "{json}");
            prop_assert!(json["error"]["message"].is_string(), "{json}");
        }
        let alive = client.get("/api/sessions");
        prop_assert_eq!(alive.status, 200);
    }
}
