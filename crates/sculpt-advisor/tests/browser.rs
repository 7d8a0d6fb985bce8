//! The advisor's page in a real browser: headless Chromium driven through
//! chromedriver's W3C WebDriver API (`tests/webdriver/mod.rs`), against the
//! server started in-process.
//!
//! `paper_advice_by_drag_undo_redo_and_save` gives the paper's two pieces of
//! advice by real drags between the via-point circles and checks the routes
//! (a) → (b) → (c) drawn, the neutralised pair and the inspector, undo and
//! redo by button and keyboard, the saved scenario (replayed to the route
//! on screen) and a refusal; every click→redraw latency is at most 100 ms.
//! `thousand_via_points` loads a generated world of over a thousand
//! via-points through the page's file input and gives one click and one
//! drag, each within 1000 ms. Screenshots go to `target/advisor-screenshots/`
//! (the paper's route (c), with the inspector on hall-w, also to
//! `docs/advisor.png`).
//!
//! Without `/usr/bin/chromium` and `/usr/bin/chromedriver` (or the paths in
//! `SCULPT_CHROMIUM`, `SCULPT_CHROMEDRIVER`) the tests print a skip line and
//! pass, unless `CI=true`, where they fail saying what to install.

mod webdriver;

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Duration;

use sculpt_advisor::{Server, ServerConfig};
use sculpt_scenario::Scenario;
use serde_json::Value;
use webdriver::{Browser, CONTROL, SHIFT, say};

/// Figure 4's routes, as `#route`'s `data-states`.
const ROUTE_A: &str = "start,hall-n,hall-e,target";
const ROUTE_B: &str = "start,west-office,hall-w,hall-s,target";
const ROUTE_C: &str = "start,west-office,hall-n,hall-e,target";

/// The largest click→redraw latency accepted on the paper world, and on the
/// world of a thousand via-points.
const PAPER_LIMIT_MS: f64 = 100.0;
const LARGE_LIMIT_MS: f64 = 1000.0;

/// The tests share two cores with the browser: one at a time, so that
/// neither's latencies include the other's work.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

fn repository() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn screenshots() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| repository().join("target"))
        .join("advisor-screenshots")
}

/// The test's own view of one redraw.
struct Drawn {
    revision: u64,
    latency_ms: Option<f64>,
    /// Of which the request and its answer.
    request_ms: Option<f64>,
}

/// Waits until `#route` shows `states` (any when `None`) at a revision after
/// `after`; with `latency`, also until the page has recorded the latency of
/// that redraw.
fn wait_route(
    browser: &Browser,
    states: Option<&str>,
    after: i64,
    latency: bool,
    timeout: Duration,
) -> Drawn {
    let want = states.map_or("null".to_string(), |s| Value::from(s).to_string());
    let probe = format!(
        "const r = document.querySelector('#route'); const b = document.body.dataset;
         const want = {want};
         if (!r || !r.dataset.revision || Number(r.dataset.revision) <= {after}) return null;
         if (want !== null && r.dataset.states !== want) return null;
         if ({latency} && b.latencyRevision !== r.dataset.revision) return null;
         return {{ revision: Number(r.dataset.revision), latency: b.lastLatencyMs ? Number(b.lastLatencyMs) : null,
                  request: b.lastRequestMs ? Number(b.lastRequestMs) : null }};"
    );
    let what = format!("route {} after revision {after}", states.unwrap_or("(any)"));
    let v = browser
        .wait_for(&what, &probe, timeout)
        .unwrap_or_else(|e| panic!("{e}"));
    Drawn {
        revision: v["revision"].as_u64().expect("a revision"),
        latency_ms: v["latency"].as_f64().filter(|_| latency),
        request_ms: v["request"].as_f64().filter(|_| latency),
    }
}

/// A via-point's circle.
fn circle(browser: &Browser, name: &str) -> webdriver::Element {
    browser
        .find(&format!("[data-via-point=\"{name}\"]"))
        .unwrap_or_else(|e| panic!("the circle of {name}: {e}"))
}

/// Records one gesture's latency, printed at the end.
struct Latencies(Vec<(String, f64, f64)>);

impl Latencies {
    fn record(&mut self, what: &str, drawn: &Drawn) {
        let ms = drawn
            .latency_ms
            .unwrap_or_else(|| panic!("no latency recorded for {what}"));
        self.0
            .push((what.to_string(), ms, drawn.request_ms.unwrap_or(f64::NAN)));
    }

    fn check(&self, world: &str, limit: f64) {
        for (what, ms, request) in &self.0 {
            say(&format!(
                "latency {world}: {what}: {ms:.1} ms (limit {limit} ms; the fetch's answer came after {request:.1} ms, the event stream's snapshot may come first)"
            ));
        }
        for (what, ms, _) in &self.0 {
            assert!(
                *ms <= limit,
                "{world}: {what} took {ms:.1} ms from the pointer event to the redraw (limit {limit} ms)"
            );
        }
    }
}

/// The session's id from the page's URL.
fn session_of(browser: &Browser) -> String {
    let v = browser
        .script(
            "return new URLSearchParams(location.search).get('session');",
            vec![],
        )
        .expect("the URL");
    v.as_str().expect("a session in the URL").to_string()
}

/// GET a JSON document of the server.
fn get_json(server: &Server, path: &str) -> Value {
    let r = webdriver::request(server.addr(), "GET", path, None, Duration::from_secs(30))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.status, 200, "GET {path}: {}", r.text());
    r.json().unwrap_or_else(|e| panic!("{e}"))
}

/// Two via-points that share no map, with no pair between them.
fn unrelated_pair(world: &Value) -> (String, String) {
    let points = world["via_points"].as_array().expect("via-points");
    let has_pair = |a: &str, b: &str| {
        world["pairs"]
            .as_array()
            .expect("pairs")
            .iter()
            .any(|p| p["from"] == a && p["to"] == b)
    };
    for a in points {
        for b in points {
            let share = a["maps"]
                .as_array()
                .expect("maps")
                .iter()
                .any(|m| b["maps"].as_array().expect("maps").contains(m));
            let (na, nb) = (a["name"].as_str().unwrap(), b["name"].as_str().unwrap());
            if !share && !has_pair(na, nb) && a["linkage"] == false && b["linkage"] == false {
                return (na.to_string(), nb.to_string());
            }
        }
    }
    panic!("every two via-points share a map")
}

fn start_browser() -> Option<(Browser, Server)> {
    let paths = webdriver::browser_or_skip()?;
    let server = Server::start(ServerConfig::default()).expect("the server starts");
    let browser = Browser::start(&paths).unwrap_or_else(|e| panic!("the browser: {e}"));
    Some((browser, server))
}

#[test]
fn paper_advice_by_drag_undo_redo_and_save() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let Some((browser, server)) = start_browser() else {
        return;
    };
    let shots = screenshots();
    let mut latencies = Latencies(Vec::new());
    let long = Duration::from_secs(30);
    let short = Duration::from_secs(10);

    // Without ?session= the page opens the bundled paper scenario and puts
    // the new session's id into the URL: route (a).
    browser.goto(&server.url()).expect("the page loads");
    let a = wait_route(&browser, Some(ROUTE_A), -1, false, long);
    let id = session_of(&browser);
    let world = get_json(&server, &format!("/api/sessions/{id}"))["world"].clone();

    // Advice 1 by a real drag: start → west-office gives route (b).
    browser
        .drag(&circle(&browser, "start"), &circle(&browser, "west-office"))
        .expect("drag 1");
    let b = wait_route(&browser, Some(ROUTE_B), a.revision as i64, true, short);
    latencies.record("drag start → west-office (advice 1)", &b);
    browser
        .screenshot(&shots.join("paper-b.png"))
        .expect("screenshot (b)");

    // Advice 2: hall-w → start would close a loop; the bound neutralises it
    // and the route becomes (c).
    browser
        .drag(&circle(&browser, "hall-w"), &circle(&browser, "start"))
        .expect("drag 2");
    let c = wait_route(&browser, Some(ROUTE_C), b.revision as i64, true, short);
    latencies.record("drag hall-w → start (advice 2)", &c);
    browser
        .find(".neutralised[data-pair=\"hall-w,start\"]")
        .expect("the neutralised pair (hall-w, a^start) is marked on the map");
    browser.hover(&circle(&browser, "hall-w")).expect("hover");
    browser
        .wait_for(
            "the inspector on hall-w saying the pair is neutralised",
            "const t = document.querySelector('#inspector').textContent;
             return t.includes('hall-w') && t.includes('neutralised by the bound') ? t : null;",
            short,
        )
        .unwrap_or_else(|e| panic!("{e}"));
    let shot_c = shots.join("paper-c.png");
    browser.screenshot(&shot_c).expect("screenshot (c)");
    std::fs::copy(&shot_c, repository().join("docs/advisor.png")).expect("docs/advisor.png");

    // Undo by the button, redo and undo by the keyboard, redo by the button.
    browser
        .click(&browser.find("#undo").expect("#undo"))
        .expect("undo");
    let undone = wait_route(&browser, Some(ROUTE_B), c.revision as i64, true, short);
    latencies.record("Undo button", &undone);
    browser.chord(&[CONTROL, SHIFT], "z").expect("Ctrl+Shift+Z");
    let redone = wait_route(&browser, Some(ROUTE_C), undone.revision as i64, true, short);
    latencies.record("Ctrl+Shift+Z (redo)", &redone);
    browser.chord(&[CONTROL], "z").expect("Ctrl+Z");
    let undone = wait_route(&browser, Some(ROUTE_B), redone.revision as i64, true, short);
    latencies.record("Ctrl+Z (undo)", &undone);
    browser
        .click(&browser.find("#redo").expect("#redo"))
        .expect("redo");
    let last = wait_route(&browser, Some(ROUTE_C), undone.revision as i64, true, short);
    latencies.record("Redo button", &last);

    // Save: the page's link downloads the session as RON, which replays to
    // the route on screen.
    let href = browser
        .script(
            "return document.querySelector('#save').getAttribute('href');",
            vec![],
        )
        .expect("#save");
    let href = href.as_str().expect("an href");
    assert_eq!(href, format!("/api/sessions/{id}/scenario"));
    let saved = webdriver::request(server.addr(), "GET", href, None, long).expect("the download");
    assert_eq!(saved.status, 200, "{}", saved.text());
    let scenario = Scenario::parse_uploaded(&saved.text(), "paper.ron")
        .unwrap_or_else(|e| panic!("the saved scenario parses: {e}\n{}", saved.text()));
    let replay = scenario.replay().expect("the saved scenario replays");
    let phase = replay.phases.last().expect("a phase");
    let names: Vec<&str> = phase
        .greedy_path
        .iter()
        .map(|&s| scenario.state_name(s))
        .collect();
    assert_eq!(names.join(","), ROUTE_C, "the saved scenario's last route");

    // A pair of via-points that share no map is refused, visibly.
    let (from, to) = unrelated_pair(&world);
    browser
        .drag(&circle(&browser, &from), &circle(&browser, &to))
        .expect("drag 3");
    let message = browser
        .wait_for(
            "the refusal in #message",
            "const m = document.querySelector('#message.error');
             return m && !m.hidden && m.textContent.trim() ? m.textContent : null;",
            short,
        )
        .unwrap_or_else(|e| panic!("{e}"));
    let message = message.as_str().unwrap_or_default().to_string();
    assert!(
        message.contains("not applicable") && message.contains(&from),
        "the refusal of ({from}, a^{to}) says why: {message}"
    );
    let still = browser
        .script(
            "return document.querySelector('#route').dataset.states;",
            vec![],
        )
        .expect("#route");
    assert_eq!(still, ROUTE_C, "a refusal leaves the route");
    say(&format!(
        "refusal of ({from}, a^{to}) shown: {}",
        message.trim()
    ));
    say(&format!("screenshots: {}", shots.display()));
    latencies.check("paper", PAPER_LIMIT_MS);
}

/// A 500×500 grid (100 maps of 50×50, 2×2 pillars every 10 cells) with ten
/// named via-points per map (1000) and automatic linkage via-points.
fn thousand_scenario() -> (String, Vec<String>) {
    let size = 500;
    let rows: Vec<String> = (0..size)
        .map(|r| {
            (0..size)
                .map(|c| {
                    if r % 10 >= 4 && r % 10 <= 5 && c % 10 >= 4 && c % 10 <= 5 {
                        '#'
                    } else {
                        '.'
                    }
                })
                .collect()
        })
        .collect();
    let mut names = Vec::new();
    let mut points = Vec::new();
    for map_row in 0..10 {
        for map_col in 0..10 {
            for (k, (r, c)) in [12, 37]
                .iter()
                .flat_map(|r| [9, 17, 25, 33, 41].map(|c| (*r, c)))
                .enumerate()
            {
                let name = format!("p{map_row}-{map_col}-{k}");
                points.push(format!(
                    "(\"{name}\", {}, {})",
                    map_row * 50 + r,
                    map_col * 50 + c
                ));
                names.push(name);
            }
        }
    }
    let grid: Vec<String> = rows.iter().map(|r| format!("\"{r}\"")).collect();
    let text = format!(
        "Scenario(\n  name: \"thousand\",\n  description: \"A generated 500x500 world: 100 maps, 1000 named via-points and the linkage ones\",\n  \
         world: Grid(rows: [{}], map_size: (50, 50), auto_linkage: true, via_points: [{}]),\n  \
         task: Task(start: \"p0-0-0\", target: ViaPoint(\"p9-9-9\")),\n  \
         learning: Learning(probabilities: Known(LengthDecay(per_cell: 0.995))),\n  \
         timeline: [Converge(\"a\")],\n  expect: [(\"a\", ReachesTarget)],\n)\n",
        grid.join(", "),
        points.join(", ")
    );
    (text, names)
}

#[test]
fn thousand_via_points() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let Some((browser, server)) = start_browser() else {
        return;
    };
    let shots = screenshots();
    let mut latencies = Latencies(Vec::new());
    let (text, _) = thousand_scenario();
    let file = std::env::temp_dir().join(format!("sculpt-thousand-{}.ron", std::process::id()));
    std::fs::write(&file, &text).expect("the generated scenario");

    // Open the page on a paper session, then load the generated file through
    // the page's Load input: the page switches to the new session.
    let first = server.open_bundled("paper").expect("a paper session");
    browser.goto(&server.session_url(&first)).expect("the page");
    wait_route(&browser, Some(ROUTE_A), -1, false, Duration::from_secs(30));
    let load = browser.find("#load").expect("#load");
    browser
        .send_keys(&load, &file.display().to_string())
        .expect("choose the file");
    let probe = format!(
        "const id = new URLSearchParams(location.search).get('session');
         const r = document.querySelector('#route');
         return id !== '{first}' && r && r.dataset.states ? id : null;"
    );
    let id = browser
        .wait_for("the generated world", &probe, Duration::from_secs(90))
        .unwrap_or_else(|e| panic!("{e}"));
    let _ = std::fs::remove_file(&file);
    let id = id.as_str().expect("an id").to_string();
    let snapshot = get_json(&server, &format!("/api/sessions/{id}"));
    let world = &snapshot["world"];
    let count = world["via_points"].as_array().expect("via-points").len();
    assert!(count >= 1000, "{count} via-points");
    let revision = snapshot["revision"].as_i64().expect("revision");
    let route: Vec<String> = snapshot["learning"]["route"]["states"]
        .as_array()
        .expect("a route")
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect();
    say(&format!(
        "thousand: {count} via-points, {} pairs, route of {} states",
        world["pairs"].as_array().map_or(0, Vec::len),
        route.len()
    ));

    // One click: recommend a via-point off the route.
    let off = ["p5-4-2", "p4-5-7", "p6-3-1"]
        .into_iter()
        .find(|n| !route.iter().any(|s| s == n))
        .expect("a via-point off the route");
    browser.click(&circle(&browser, off)).expect("click");
    let clicked = wait_route(&browser, None, revision, true, Duration::from_secs(20));
    latencies.record(&format!("click {off} (recommend the via-point)"), &clicked);

    // One drag: recommend another action at the route's second state.
    let now = get_json(&server, &format!("/api/sessions/{id}?world=false"));
    let states = now["learning"]["route"]["states"]
        .as_array()
        .expect("route");
    let from = states[1].as_str().expect("a name");
    let next = states[2].as_str().expect("a name");
    let to = world["pairs"]
        .as_array()
        .expect("pairs")
        .iter()
        .filter(|p| p["from"] == from && p["to"] != next)
        .filter_map(|p| p["to"].as_str())
        .find(|t| t.starts_with('p'))
        .expect("another action");
    browser
        .drag(&circle(&browser, from), &circle(&browser, to))
        .expect("drag");
    let dragged = wait_route(
        &browser,
        None,
        clicked.revision as i64,
        true,
        Duration::from_secs(20),
    );
    latencies.record(
        &format!("drag {from} → {to} (recommend the pair)"),
        &dragged,
    );
    browser
        .screenshot(&shots.join("thousand.png"))
        .expect("screenshot");
    latencies.check("thousand via-points", LARGE_LIMIT_MS);
}
