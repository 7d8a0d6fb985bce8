//! Data-driven: every scenario under `scenarios/` loads, replays, meets its
//! expectations, and its JSON report meets the committed JSON Schema
//! (`docs/json-schema.json`), which is what the code generates. Errors are
//! tested in `errors.rs`.

use std::path::{Path, PathBuf};

use sculpt_scenario::Scenario;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn committed_schema() -> serde_json::Value {
    let text = std::fs::read_to_string(root().join("docs/json-schema.json"))
        .expect("docs/json-schema.json is committed");
    serde_json::from_str(&text).expect("the committed schema is JSON")
}

/// The committed schema is the generated one. To regenerate it:
/// `SCULPT_BLESS=1 cargo test -p sculpt-scenario --test scenarios`.
#[test]
fn the_committed_schema_is_fresh() {
    let generated = sculpt_scenario::json::json_schema();
    let path = root().join("docs/json-schema.json");
    if std::env::var_os("SCULPT_BLESS").is_some() {
        let text = serde_json::to_string_pretty(&generated).unwrap() + "\n";
        std::fs::write(&path, text).unwrap();
    }
    assert!(
        committed_schema() == generated,
        "docs/json-schema.json is stale: regenerate it with \
         SCULPT_BLESS=1 cargo test -p sculpt-scenario --test scenarios"
    );
}

#[test]
fn every_bundled_scenario_holds_and_its_json_meets_the_schema() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    assert!(files.len() >= 8, "{files:?}");
    let validator = jsonschema::validator_for(&committed_schema()).expect("a valid schema");
    let mut reports = Vec::new();
    for file in files {
        let scenario = Scenario::load(&file).unwrap_or_else(|e| panic!("{e}"));
        scenario.require_expectations().unwrap();
        let replay = scenario.replay().unwrap_or_else(|e| panic!("{e}"));
        let failed: Vec<_> = replay.verdicts.iter().filter(|v| !v.passed).collect();
        assert!(failed.is_empty(), "{}: {failed:?}", file.display());
        reports.push(scenario.to_json(&replay));
    }
    let doc = serde_json::to_value(&reports).unwrap();
    let errors: Vec<String> = validator
        .iter_errors(&doc)
        .take(5)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .collect();
    assert!(errors.is_empty(), "{errors:#?}");
    let mut debug_text = doc.clone();
    debug_text[0]["phases"][0]["end"] = serde_json::json!("Loop(StateId(1))");
    assert!(
        !validator.is_valid(&debug_text),
        "the schema refuses Debug text"
    );
    // Ends are data, via-points are names.
    let by_name = |n: &str| {
        doc.as_array()
            .unwrap()
            .iter()
            .find(|r| r["scenario"] == n)
            .unwrap()
    };
    let naive = &by_name("naive-loop")["phases"][2];
    assert_eq!(
        naive["end"],
        serde_json::json!({"kind": "loop", "at": "start"})
    );
    assert_eq!(
        by_name("paper")["phases"][0]["end"],
        serde_json::json!({"kind": "goal"})
    );
    let feature = &by_name("feature-target")["target"];
    assert_eq!(
        *feature,
        serde_json::json!({"kind": "feature", "name": "poster", "via_points": ["target"]})
    );
    let patrol = &by_name("patrol")["target"];
    assert_eq!(
        *patrol,
        serde_json::json!({"kind": "nothing", "name": null, "via_points": []})
    );
    let pair = &by_name("paper")["phases"][0]["pairs"][0];
    let cells = pair["cells"].as_array().unwrap();
    assert_eq!(
        cells[0],
        serde_json::json!([8, 10]),
        "from the start's cell"
    );
    assert!(pair["length"].as_f64().unwrap() >= (cells.len() - 1) as f64);
}

/// The commented example of `docs/scenarios.md` is a valid scenario that
/// replays.
#[test]
fn the_documented_example_loads_and_replays() {
    let doc = std::fs::read_to_string(root().join("docs/scenarios.md")).unwrap();
    let start = doc.find("```ron\n").expect("a ron block") + "```ron\n".len();
    let end = start + doc[start..].find("```").unwrap();
    let scenario = Scenario::parse(&doc[start..end], &root().join("scenarios/doc-example.ron"))
        .unwrap_or_else(|e| panic!("{e}"));
    let replay = scenario.replay().unwrap();
    assert_eq!(replay.phases.len(), 3);
    for v in &replay.verdicts {
        assert!(v.passed, "{v:?}");
    }
}
