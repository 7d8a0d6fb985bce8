//! The advisor's page in a real browser: headless Chromium driven through
//! chromedriver's W3C WebDriver API (`tests/webdriver/mod.rs`), against the
//! server started in-process.
//!
//! `paper_advice_by_drag_undo_redo_and_save` gives the paper's two pieces of
//! advice by real drags between the via-point circles and checks the routes
//! (a) → (b) → (c) drawn, the neutralised pair and the inspector, undo and
//! redo by button and keyboard, the saved scenario (replayed to the route
//! on screen) and a refusal; every click→redraw latency is at most 100 ms.
//! It then splits the drags' latency further: the same drags dispatched by
//! the page's own script (no WebDriver input), the same requests sent by
//! the page with no gesture, and by a plain HTTP client (no browser), all
//! written to `target/advisor-latency/paper.json` for bench-compare's A1.
//! `thousand_via_points` loads a generated world of over a thousand
//! via-points through the page's file input and gives one click and one
//! drag, each within 1000 ms, and a hovered via-point's name.
//! `turtlebot3_map_view_and_labels` opens the real TurtleBot3 map as
//! `cargo xtask advise map.yaml` does: the view starts on the known region,
//! no two visible labels overlap (a hidden one shows on hover), the wheel,
//! a drag on empty space, the keys and Reset view zoom and pan, a click on
//! a free cell adds a via-point, and a drag between via-points still
//! recommends the pair. Screenshots go to
//! `target/advisor-screenshots/` (the paper's route (c), with the inspector
//! on hall-w, also to `docs/advisor.png`).
//!
//! Without `/usr/bin/chromium` and `/usr/bin/chromedriver` (or the paths in
//! `SCULPT_CHROMIUM`, `SCULPT_CHROMEDRIVER`) the tests print a skip line and
//! pass, unless `CI=true`, where they fail saying what to install.

mod support;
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
    /// Of which the page's redraw.
    draw_ms: Option<f64>,
    /// Where the latency went, as the page recorded it (`lastSplit`:
    /// `source`, `arrive`, `parse`, `wait`, `draw`, `server`, `body`).
    split: serde_json::Value,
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
                  request: b.lastRequestMs ? Number(b.lastRequestMs) : null,
                  draw: b.lastDrawMs ? Number(b.lastDrawMs) : null,
                  split: b.lastSplit ? JSON.parse(b.lastSplit) : null }};"
    );
    let what = format!("route {} after revision {after}", states.unwrap_or("(any)"));
    let v = browser
        .wait_for(&what, &probe, timeout)
        .unwrap_or_else(|e| panic!("{e}"));
    Drawn {
        revision: v["revision"].as_u64().expect("a revision"),
        latency_ms: v["latency"].as_f64().filter(|_| latency),
        request_ms: v["request"].as_f64().filter(|_| latency),
        draw_ms: v["draw"].as_f64().filter(|_| latency),
        split: if latency {
            v["split"].clone()
        } else {
            serde_json::Value::Null
        },
    }
}

/// A via-point's circle.
fn circle(browser: &Browser, name: &str) -> webdriver::Element {
    browser
        .find(&format!("[data-via-point=\"{name}\"]"))
        .unwrap_or_else(|e| panic!("the circle of {name}: {e}"))
}

/// Records one gesture's latency, printed at the end: the whole, the
/// request's part and the page's redraw.
struct Latencies(Vec<(String, f64, f64, f64, serde_json::Value)>);

impl Latencies {
    fn record(&mut self, what: &str, drawn: &Drawn) {
        let ms = drawn
            .latency_ms
            .unwrap_or_else(|| panic!("no latency recorded for {what}"));
        self.0.push((
            what.to_string(),
            ms,
            drawn.request_ms.unwrap_or(f64::NAN),
            drawn.draw_ms.unwrap_or(f64::NAN),
            drawn.split.clone(),
        ));
    }

    /// Prints every latency, writes them to
    /// `target/advisor-latency/WORLD.json` (read by `cargo xtask
    /// bench-compare`, row A1), then holds each to `limit`.
    fn check(&self, world: &str, limit: f64) {
        let rows: Vec<serde_json::Value> = self
            .0
            .iter()
            .map(|(what, ms, request, draw, split)| {
                serde_json::json!({"gesture": what, "latency_ms": ms, "request_ms": request, "draw_ms": draw, "split": split})
            })
            .collect();
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/advisor-latency");
        let file = dir.join(format!("{}.json", world.replace(' ', "-")));
        std::fs::create_dir_all(&dir)
            .and_then(|()| std::fs::write(&file, serde_json::to_string_pretty(&rows).unwrap()))
            .unwrap_or_else(|e| panic!("write {}: {e}", file.display()));
        for (what, ms, request, draw, split) in &self.0 {
            say(&format!(
                "latency {world}: {what}: {ms:.1} ms (limit {limit} ms; the page's redraw took {draw:.1} ms; the fetch's answer came after {request:.1} ms, the event stream's snapshot may come first; split {split})"
            ));
        }
        for (what, ms, ..) in &self.0 {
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
    latencies.0.extend(in_the_page(&browser, &server));
    latencies.0.extend(outside_the_browser(&server));
    latencies.check("paper", PAPER_LIMIT_MS);
}

/// The two pieces of advice again in the browser, with WebDriver's input
/// out of the way, to split the drags' latency further (bench-compare's A1
/// notes): on a fresh paper page, each drag dispatched by the page's own
/// script as pointer events (the same handlers, the same request, the same
/// redraw, timed from the pointerup event as a real drag is), rows named
/// "dispatched in the page"; then, on another fresh session that no page
/// shows, the same requests sent by the page's `timedApi` with no gesture
/// and no redraw, rows named "in the page, no gesture" (the time to the
/// answer's headers, and the server's answer to them).
fn in_the_page(browser: &Browser, server: &Server) -> Vec<(String, f64, f64, f64, Value)> {
    const ADVICE: [(&str, &str, &str); 2] = [
        ("start", "west-office", ROUTE_B),
        ("hall-w", "start", ROUTE_C),
    ];
    let short = Duration::from_secs(10);
    browser.goto(&server.url()).expect("the page loads again");
    let mut after = wait_route(browser, Some(ROUTE_A), -1, false, Duration::from_secs(30)).revision;
    let mut rows = Vec::new();
    for (k, (from, to, route)) in ADVICE.iter().enumerate() {
        browser
            .script(
                "const [from, to] = arguments;
                 const circle = (n) => document.querySelector(`[data-via-point=\"${n}\"]`);
                 const at = (e) => { const r = e.getBoundingClientRect();
                                     return { clientX: r.left + r.width / 2, clientY: r.top + r.height / 2 }; };
                 const map = document.getElementById('map');
                 const pointer = { bubbles: true, cancelable: true, pointerId: 1, pointerType: 'mouse',
                                   isPrimary: true, button: 0, buttons: 1 };
                 const [a, b] = [at(circle(from)), at(circle(to))];
                 circle(from).dispatchEvent(new PointerEvent('pointerdown', { ...pointer, ...a }));
                 map.dispatchEvent(new PointerEvent('pointermove', { ...pointer, ...b }));
                 map.dispatchEvent(new PointerEvent('pointerup', { ...pointer, buttons: 0, ...b }));
                 return true;",
                vec![Value::from(*from), Value::from(*to)],
            )
            .expect("the dispatched drag");
        let drawn = wait_route(browser, Some(route), after as i64, true, short);
        after = drawn.revision;
        rows.push((
            format!("dispatched in the page: pair {from} → {to} ({})", k + 1),
            drawn.latency_ms.expect("a latency"),
            drawn.request_ms.unwrap_or(f64::NAN),
            drawn.draw_ms.unwrap_or(f64::NAN),
            drawn.split,
        ));
    }
    let timed = browser
        .script(
            "return (async () => {
               const { timedApi } = await import('/api.js');
               const id = (await timedApi('POST', '/api/sessions', { bundled: 'paper' })).data.id;
               const rows = [];
               for (const pair of arguments[0]) {
                 const t = performance.now();
                 const { timing } = await timedApi('POST', `/api/sessions/${id}/advice?world=false`, { pair });
                 rows.push({ headers: timing.headersAt - t, parsed: timing.parsedAt - t, server: timing.serverMs,
                             answer: timing.sentAt === null ? null : timing.headersAt - timing.sentAt });
               }
               return rows;
             })();",
            vec![serde_json::json!(ADVICE.map(|(from, to, _)| [from, to]))],
        )
        .expect("the page's own requests");
    for (k, ((from, to, _), t)) in ADVICE
        .iter()
        .zip(timed.as_array().expect("rows"))
        .enumerate()
    {
        rows.push((
            format!("in the page, no gesture: pair {from} → {to} ({})", k + 1),
            t["headers"].as_f64().expect("headers"),
            t["parsed"].as_f64().expect("parsed"),
            f64::NAN,
            t.clone(),
        ));
    }
    rows
}

/// The same two pieces of advice on a fresh paper session of the same
/// server from a plain HTTP client (no browser): for each, the time to the
/// whole response and to the snapshot's event on the session's stream, as
/// `(what, event ms, response ms, NaN, split)` rows whose names start with
/// "outside the browser" (bench-compare's A1 notes; not held to a limit
/// beyond the page's).
fn outside_the_browser(server: &Server) -> Vec<(String, f64, f64, f64, Value)> {
    use std::time::Instant;
    let client = support::Client::new(server);
    let (id, _) = client.open_bundled("paper");
    let mut events = client.events(&id);
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        while let Some((name, _)) = events.next() {
            if name == "snapshot" && tx.send(Instant::now()).is_err() {
                break;
            }
        }
    });
    // The stream's first snapshot, if it sends one on connecting.
    std::thread::sleep(Duration::from_millis(200));
    while rx.try_recv().is_ok() {}
    [("start", "west-office"), ("hall-w", "start")]
        .iter()
        .enumerate()
        .map(|(k, (from, to))| {
            let t0 = Instant::now();
            let response = client.advise(&id, from, to);
            let answered = t0.elapsed().as_secs_f64() * 1e3;
            assert_eq!(response.status, 200, "{}", response.text());
            let event = rx
                .recv_timeout(Duration::from_secs(10))
                .expect("the advice's snapshot on the event stream");
            let event_ms = event.duration_since(t0).as_secs_f64() * 1e3;
            let split = serde_json::json!({
                "server": response.header("server-timing"),
                "bytes": response.body.len(),
            });
            (
                format!("outside the browser: pair {from} → {to} ({})", k + 1),
                event_ms,
                answered,
                f64::NAN,
                split,
            )
        })
        .collect()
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

    // Too crowded to name every via-point: a hovered one is named, on top.
    browser.hover(&circle(&browser, off)).expect("hover");
    browser
        .wait_for(
            &format!("the label of {off} on hover"),
            &format!(
                "const t = document.querySelector('#via-point-labels [data-label-for=\"{off}\"]');
                 return t && t.classList.contains('raised') && t === t.parentNode.lastElementChild
                   && t.getBoundingClientRect().width > 0 ? true : null;"
            ),
            Duration::from_secs(10),
        )
        .unwrap_or_else(|e| panic!("{e}"));
    latencies.check("thousand via-points", LARGE_LIMIT_MS);
}

/// A rectangle of the page, in CSS pixels.
#[derive(Clone, Copy, Debug)]
struct Rect {
    l: f64,
    t: f64,
    r: f64,
    b: f64,
}

impl Rect {
    fn of(v: &Value) -> Rect {
        let n = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k} in {v}"));
        Rect {
            l: n("l"),
            t: n("t"),
            r: n("r"),
            b: n("b"),
        }
    }

    /// Whether the two overlap by more than half a pixel both ways.
    fn overlaps(&self, o: &Rect) -> bool {
        let tol = 0.5;
        self.l < o.r - tol && o.l < self.r - tol && self.t < o.b - tol && o.t < self.b - tol
    }

    fn centre(&self) -> (f64, f64) {
        ((self.l + self.r) / 2.0, (self.t + self.b) / 2.0)
    }
}

/// A via-point's label as drawn: its box, and whether it is hidden, raised
/// and on top of the others.
#[derive(Debug)]
struct Label {
    name: String,
    rect: Rect,
    hidden: bool,
    raised: bool,
    on_top: bool,
}

fn labels(browser: &Browser) -> Vec<Label> {
    let v = browser
        .script(
            "return [...document.querySelectorAll('#via-point-labels [data-label-for]')].map((t) => {
               const r = t.getBoundingClientRect(); const cs = getComputedStyle(t);
               return { name: t.dataset.labelFor, l: r.left, t: r.top, r: r.right, b: r.bottom,
                        hidden: cs.visibility !== 'visible' || cs.display === 'none' || r.width === 0,
                        raised: t.classList.contains('raised'), top: t === t.parentNode.lastElementChild };
             });",
            vec![],
        )
        .expect("the labels");
    v.as_array()
        .expect("a list")
        .iter()
        .map(|l| Label {
            name: l["name"].as_str().expect("a name").to_string(),
            rect: Rect::of(l),
            hidden: l["hidden"].as_bool().expect("hidden"),
            raised: l["raised"].as_bool().expect("raised"),
            on_top: l["top"].as_bool().expect("top"),
        })
        .collect()
}

/// Asserts that no two visible labels overlap; the visible and hidden counts.
fn assert_disjoint(labels: &[Label], when: &str) -> (usize, usize) {
    let visible: Vec<&Label> = labels.iter().filter(|l| !l.hidden).collect();
    for (i, a) in visible.iter().enumerate() {
        for b in &visible[i + 1..] {
            assert!(
                !a.rect.overlaps(&b.rect),
                "{when}: the labels of {} {:?} and {} {:?} overlap",
                a.name,
                a.rect,
                b.name,
                b.rect
            );
        }
    }
    (visible.len(), labels.len() - visible.len())
}

/// The map's viewBox as (x, y, w, h).
fn view_box(browser: &Browser) -> (f64, f64, f64, f64) {
    let v = browser
        .script(
            "return document.querySelector('#map').getAttribute('viewBox');",
            vec![],
        )
        .expect("the viewBox");
    let n: Vec<f64> = v
        .as_str()
        .expect("a viewBox")
        .split_whitespace()
        .map(|x| x.parse().expect("a number"))
        .collect();
    (n[0], n[1], n[2], n[3])
}

/// An element's box on the page.
fn rect_of(browser: &Browser, css: &str) -> Rect {
    let v = browser
        .script(
            "const r = document.querySelector(arguments[0]).getBoundingClientRect();
             return { l: r.left, t: r.top, r: r.right, b: r.bottom };",
            vec![Value::from(css)],
        )
        .unwrap_or_else(|e| panic!("{css}: {e}"));
    Rect::of(&v)
}

/// The real TurtleBot3 map, opened as `cargo xtask advise map.yaml` opens
/// it (a draft with 13 linkage via-points): the view starts on the known
/// region, the labels are disjoint (hidden ones shown on hover), the wheel
/// zooms about the pointer, a drag on empty space pans, the keys zoom and
/// pan, Reset view comes back; zoomed in, a click on a free cell adds a
/// via-point and keeps the view; once the task is set, a drag between
/// via-points still recommends the pair.
#[test]
fn turtlebot3_map_view_and_labels() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let Some((browser, server)) = start_browser() else {
        return;
    };
    let shots = screenshots();
    let short = Duration::from_secs(10);
    let id = server
        .open_file(&repository().join("scenarios/maps/turtlebot3_world/map.yaml"))
        .expect("the map opens as a draft");
    browser.goto(&server.session_url(&id)).expect("the page");
    wait_route(&browser, None, -1, false, Duration::from_secs(30));
    let snapshot = get_json(&server, &format!("/api/sessions/{id}"));
    assert!(snapshot["task"].is_null(), "a draft");
    let world = &snapshot["world"];
    let (rows, cols) = (
        world["rows"].as_f64().expect("rows"),
        world["cols"].as_f64().expect("cols"),
    );
    let points = world["via_points"].as_array().expect("via-points");
    assert!(points.len() >= 10, "{} via-points", points.len());

    // The view starts on the known region: it holds every free cell and
    // every via-point, and is a small part of the whole map.
    let grid: Vec<&str> = world["grid"]
        .as_array()
        .expect("grid")
        .iter()
        .map(|r| r.as_str().expect("a row"))
        .collect();
    let free_rows: Vec<usize> = (0..grid.len()).filter(|&r| grid[r].contains('.')).collect();
    let (top, bottom) = (free_rows[0] as f64, *free_rows.last().unwrap() as f64 + 1.0);
    let left = grid.iter().filter_map(|r| r.find('.')).min().unwrap() as f64;
    let right = grid.iter().filter_map(|r| r.rfind('.')).max().unwrap() as f64 + 1.0;
    let home = view_box(&browser);
    let (x, y, w, h) = home;
    assert!(
        x <= left && y <= top && x + w >= right && y + h >= bottom,
        "the view {home:?} holds the free cells (rows {top}..{bottom}, columns {left}..{right})"
    );
    assert!(
        w * h <= 0.25 * rows * cols,
        "the view {home:?} is cropped to the known region of the {rows}×{cols} map"
    );
    let frame = rect_of(&browser, "#map");
    for p in points {
        let name = p["name"].as_str().expect("a name");
        let c = rect_of(&browser, &format!("[data-via-point=\"{name}\"]"));
        assert!(
            c.l >= frame.l && c.r <= frame.r && c.t >= frame.t && c.b <= frame.b,
            "{name} {c:?} is in view {frame:?}"
        );
    }

    // Every visible label is clear of every other.
    let initial = labels(&browser);
    assert_eq!(initial.len(), points.len(), "a label per via-point");
    let (visible, hidden) = assert_disjoint(&initial, "the initial view");
    say(&format!(
        "turtlebot3: {} via-points, view {w:.0}×{h:.0} of {cols}×{rows} cells; labels: {visible} shown, {hidden} hidden",
        points.len()
    ));
    assert!(
        visible * 2 >= initial.len(),
        "most labels are shown at the initial view: {visible} of {}",
        initial.len()
    );
    browser
        .screenshot(&shots.join("turtlebot3.png"))
        .expect("screenshot");

    // Zooming out (the - key): the labels stay disjoint, more of them are
    // hidden; a hidden one shows, raised on top, when its via-point is hovered.
    let mut shown = initial;
    for step in 0..12 {
        if shown.iter().any(|l| l.hidden) {
            break;
        }
        browser.press("-").expect("-");
        shown = labels(&browser);
        assert_disjoint(&shown, &format!("after {} presses of -", step + 1));
    }
    let zoomed_out = view_box(&browser);
    assert!(
        zoomed_out.2 > w,
        "- zooms out: {zoomed_out:?} from {home:?}"
    );
    let hidden = shown
        .iter()
        .find(|l| l.hidden)
        .expect("a label hidden when zoomed out")
        .name
        .clone();
    browser.hover(&circle(&browser, &hidden)).expect("hover");
    let raised = labels(&browser);
    let label = raised.iter().find(|l| l.name == hidden).expect("the label");
    assert!(
        !label.hidden && label.raised && label.on_top,
        "hovering {hidden} shows its label on top: {label:?}"
    );
    say(&format!(
        "turtlebot3: zoomed out to {:.0}×{:.0}: {} labels hidden; {hidden}'s shows on hover",
        zoomed_out.2,
        zoomed_out.3,
        shown.iter().filter(|l| l.hidden).count()
    ));

    // Reset view: back to the known region.
    browser
        .click(&browser.find("#reset-view").expect("#reset-view"))
        .expect("reset");
    let reset = view_box(&browser);
    assert!(
        (reset.0 - x).abs() < 1e-6 && (reset.2 - w).abs() < 1e-6,
        "reset: {reset:?}, the initial view {home:?}"
    );

    // The wheel zooms about the pointer: the via-point under it stays put.
    let anchor = points[points.len() / 2]["name"].as_str().expect("a name");
    let css = format!("[data-via-point=\"{anchor}\"]");
    let before = rect_of(&browser, &css).centre();
    browser
        .wheel(&circle(&browser, anchor), (0, 0), -300)
        .expect("wheel");
    let zoomed = browser
        .wait_for(
            "the wheel's zoom",
            &format!(
                "const b = document.querySelector('#map').getAttribute('viewBox').split(' ').map(Number);
                 return b[2] < {w} - 1e-6 ? b : null;"
            ),
            short,
        )
        .unwrap_or_else(|e| panic!("{e}"));
    let after = rect_of(&browser, &css).centre();
    assert!(
        (after.0 - before.0).abs() < 1.5 && (after.1 - before.1).abs() < 1.5,
        "{anchor} stays under the pointer: {before:?} → {after:?}"
    );
    assert_disjoint(&labels(&browser), "zoomed in by the wheel");
    say(&format!(
        "turtlebot3: the wheel zoomed to {zoomed}, {anchor} stayed at ({:.1}, {:.1})",
        after.0, after.1
    ));

    // A drag on empty space pans: the world follows the pointer.
    let (bx, by, bw, _) = view_box(&browser);
    let scale = bw / (frame.r - frame.l);
    let map_el = browser.find("#map").expect("#map");
    let empty = browser
        .script(
            "const r = document.querySelector('#map').getBoundingClientRect();
             for (let fy = 0.2; fy < 0.9; fy += 0.05) for (let fx = 0.2; fx < 0.9; fx += 0.05) {
               const x = r.left + fx * r.width, y = r.top + fy * r.height;
               const ok = (px, py) => { const e = document.elementFromPoint(px, py);
                 return e && e.closest('#map') && !e.closest('[data-via-point], .view-controls'); };
               if (ok(x, y) && ok(x + 120, y + 60))
                 return [Math.round(x - (r.left + r.width / 2)), Math.round(y - (r.top + r.height / 2))];
             }
             return null;",
            vec![],
        )
        .expect("an empty spot");
    let at = (empty[0].as_i64().expect("x"), empty[1].as_i64().expect("y"));
    browser.drag_by(&map_el, at, (120, 60)).expect("pan");
    let (px, py, _, _) = view_box(&browser);
    assert!(
        (bx - px - 120.0 * scale).abs() < 4.0 * scale
            && (by - py - 60.0 * scale).abs() < 4.0 * scale,
        "a drag of (120, 60) px pans by ({:.2}, {:.2}) cells: from ({bx:.2}, {by:.2}) to ({px:.2}, {py:.2})",
        120.0 * scale,
        60.0 * scale
    );
    browser
        .wait_for(
            "no refusal and still a draft after the pan",
            "const m = document.querySelector('#message'); return m.hidden ? true : null;",
            short,
        )
        .unwrap_or_else(|e| panic!("a pan is not a click: {e}"));

    // The keys: an arrow pans, + zooms in, 0 resets.
    browser.press(webdriver::ARROW_RIGHT).expect("→");
    let (kx, _, _, _) = view_box(&browser);
    assert!(kx > px, "→ pans east: {px} → {kx}");
    browser.press(webdriver::ARROW_DOWN).expect("↓");
    browser.press("+").expect("+");
    let plus = view_box(&browser);
    assert!(plus.2 < bw, "+ zooms in: {bw} → {}", plus.2);
    browser.press("0").expect("0");
    assert!((view_box(&browser).2 - w).abs() < 1e-6, "0 resets the view");

    // Zoomed in, a click on a free cell still adds a via-point (the name is
    // asked for), and the view stays where it was.
    browser.press("+").expect("+");
    let before_click = view_box(&browser);
    let free = browser
        .script(
            "const r = document.querySelector('#map').getBoundingClientRect();
             for (let fy = 0.3; fy < 0.8; fy += 0.04) for (let fx = 0.3; fx < 0.8; fx += 0.04) {
               const x = r.left + fx * r.width, y = r.top + fy * r.height;
               const e = document.elementFromPoint(x, y);
               if (e && e.classList.contains('free'))
                 return [Math.round(x - (r.left + r.width / 2)), Math.round(y - (r.top + r.height / 2))];
             }
             return null;",
            vec![],
        )
        .expect("a free cell");
    let (fx, fy) = (free[0].as_i64().expect("x"), free[1].as_i64().expect("y"));
    browser
        .click_at(&map_el, fx, fy)
        .expect("click a free cell");
    browser
        .answer_prompt("added")
        .expect("the via-point's name");
    let added = browser
        .wait_for(
            "the new via-point",
            "return document.querySelector('[data-via-point=\"added\"]') ? document.body.dataset.revision : null;",
            short,
        )
        .unwrap_or_else(|e| panic!("{e}"));
    let kept = view_box(&browser);
    assert!(
        (kept.0 - before_click.0).abs() < 1e-6 && (kept.2 - before_click.2).abs() < 1e-6,
        "the draft keeps its view: {before_click:?} → {kept:?}"
    );
    say(
        "turtlebot3: zoomed in, a click on a free cell added the via-point \"added\"; the view stayed",
    );
    let laid_out: i64 = added
        .as_str()
        .and_then(|r| r.parse().ok())
        .expect("a revision");

    // The task, chosen in the draft panel (its first and last via-points).
    browser
        .click(&browser.find("#set-task").expect("#set-task"))
        .expect("set the task");
    let tasked = wait_route(&browser, None, laid_out, false, Duration::from_secs(60));
    let now = get_json(&server, &format!("/api/sessions/{id}?world=false"));
    let route = now["learning"]["route"]["states"]
        .as_array()
        .expect("a route")
        .clone();
    let from = route[0].as_str().expect("the start").to_string();
    let next = route.get(1).and_then(Value::as_str).unwrap_or_default();

    // Zoomed in by the wheel on the start, a drag from it to another
    // via-point recommends that pair.
    browser
        .wheel(&circle(&browser, &from), (0, 0), -120)
        .expect("wheel on the start");
    let in_view = |name: &str| {
        let c = rect_of(&browser, &format!("[data-via-point=\"{name}\"]"));
        c.l >= frame.l && c.r <= frame.r && c.t >= frame.t && c.b <= frame.b
    };
    let to = world["pairs"]
        .as_array()
        .expect("pairs")
        .iter()
        .filter(|p| p["from"] == from.as_str() && p["to"] != next)
        .filter_map(|p| p["to"].as_str())
        .find(|t| in_view(t))
        .expect("another action of the start, in view")
        .to_string();
    browser
        .drag(&circle(&browser, &from), &circle(&browser, &to))
        .expect("drag");
    let advised = wait_route(&browser, None, tasked.revision as i64, true, short);
    let now = get_json(&server, &format!("/api/sessions/{id}?world=false"));
    let last = now["timeline"]["steps"]
        .as_array()
        .and_then(|s| s.last())
        .expect("a step")
        .clone();
    assert_eq!(
        last["action"]["advice"],
        serde_json::json!({"kind": "pair", "state": from, "action": to}),
        "the drag recommended ({from}, a^{to})"
    );
    say(&format!(
        "turtlebot3: task set; drag {from} → {to} recommended the pair in {:.1} ms",
        advised.latency_ms.unwrap_or(f64::NAN)
    ));
}
