//! `cargo xtask run A B C --json OUT` and `cargo xtask check`, as a user
//! meets them: one bad file does not stop the others, the exit status is
//! the worst of them, and a scenario that checks nothing says so.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn xtask(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .output()
        .expect("xtask runs")
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// A scenario written under `target/` (its map paths from there).
fn scenario(name: &str, text: &str) -> PathBuf {
    let dir = root()
        .join("target")
        .join(format!("xtask-run-many-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(name);
    std::fs::write(
        &file,
        text.replace("\"worlds/", "\"../../scenarios/worlds/"),
    )
    .unwrap();
    file
}

fn paper() -> String {
    std::fs::read_to_string(root().join("scenarios/paper.ron")).unwrap()
}

#[test]
fn one_bad_file_does_not_stop_the_others() {
    let good = root().join("scenarios/paper.ron");
    let bad = scenario("bad.ron", &paper().replace("gamma: 0.9", "gamma: 1.5"));
    let failing = scenario(
        "failing.ron",
        &paper().replace(r#"("c", ReachesTarget)"#, r#"("c", Avoids("west-office"))"#),
    );
    let json = bad.with_file_name("out.json");
    let out = xtask(&[
        "run",
        failing.to_str().unwrap(),
        bad.to_str().unwrap(),
        good.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "the worst: bad input; {stderr}");
    assert!(
        stderr.contains("bad.ron:14:16: invalid parameter gamma = 1.5"),
        "{stderr}"
    );
    assert!(stderr.contains("expectations failed in: paper"), "{stderr}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let files: Vec<&str> = doc
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["file"].as_str().unwrap())
        .collect();
    assert_eq!(files.len(), 2, "the two good files are written: {files:?}");
    assert!(files[0].ends_with("failing.ron") && files[1].ends_with("scenarios/paper.ron"));
    assert_eq!(
        doc[1]["phases"][0]["end"],
        serde_json::json!({"kind": "goal"})
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        !stdout.contains("StateId"),
        "no Debug text in the summary: {stdout}"
    );

    // Without the bad file: the worst is a failed expectation.
    let out = xtask(&["run", failing.to_str().unwrap(), good.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn a_scenario_without_expectations_is_loud() {
    let text = paper();
    let start = text.find("    expect: [").unwrap();
    let end = start + text[start..].find("],\n").unwrap() + 3;
    let file = scenario(
        "unchecked.ron",
        &format!("{}{}", &text[..start], &text[end..]),
    );
    let out = xtask(&["run", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("0/0 expectations hold"), "{stdout}");
    assert!(stdout.contains("WARNING: NOTHING WAS CHECKED"), "{stdout}");
}
