//! `docs/advisor-schema.json` is the generated schema, and real bodies meet
//! it.

mod support;

use std::path::PathBuf;

use support::Client;

fn path() -> PathBuf {
    sculpt_advisor::default_root().join("docs/advisor-schema.json")
}

/// The committed schema is the generated one. To regenerate it:
/// `SCULPT_BLESS=1 cargo test -p sculpt-advisor --test schema`.
#[test]
fn the_committed_schema_is_fresh() {
    let generated = sculpt_advisor::json_schema();
    if std::env::var_os("SCULPT_BLESS").is_some() {
        let text = serde_json::to_string_pretty(&generated).unwrap() + "\n";
        std::fs::write(path(), text).unwrap();
    }
    let text = std::fs::read_to_string(path()).expect("docs/advisor-schema.json is committed");
    let committed: serde_json::Value =
        serde_json::from_str(&text).expect("the committed schema is JSON");
    assert!(
        committed == generated,
        "docs/advisor-schema.json is stale: regenerate it with \
         SCULPT_BLESS=1 cargo test -p sculpt-advisor --test schema"
    );
}

#[test]
fn snapshots_and_errors_meet_the_schema() {
    let schema = sculpt_advisor::json_schema();
    let snapshot = jsonschema::validator_for(&schema["snapshot"]).expect("a valid schema");
    let error = jsonschema::validator_for(&schema["error"]).expect("a valid schema");
    let server = support::server();
    let client = Client::new(&server);
    let (id, first) = client.open_bundled("paper");
    let advised = client.advise(&id, "hall-w", "start").json();
    for body in [&first, &advised] {
        let problems: Vec<String> = snapshot.iter_errors(body).map(|e| e.to_string()).collect();
        assert!(problems.is_empty(), "{problems:?}");
    }
    for refused in [
        client.get("/api/sessions/nope"),
        client.advise(&id, "start", "nowhere"),
    ] {
        let body = refused.json();
        let problems: Vec<String> = error.iter_errors(&body).map(|e| e.to_string()).collect();
        assert!(problems.is_empty(), "{problems:?}");
    }
}
