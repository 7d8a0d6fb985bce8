//! A small W3C WebDriver client for the browser tests: chromedriver started
//! as a child process (killed on drop), one headless Chromium session,
//! element lookup by CSS selector, real pointer and key input through the
//! Actions API, scripts and screenshots. HTTP/1.1 over `std::net::TcpStream`
//! and `serde_json`, nothing else; also used for the test's own requests to
//! the advisor server.

#![allow(dead_code)]

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

/// The key of an element reference in W3C WebDriver JSON.
const ELEMENT_KEY: &str = "element-6066-11e4-a52e-4f735466cecf";

/// The WebDriver key values of the modifier keys.
pub const CONTROL: &str = "\u{E009}";
/// Shift.
pub const SHIFT: &str = "\u{E008}";
/// The arrow keys.
pub const ARROW_LEFT: &str = "\u{E012}";
/// Up.
pub const ARROW_UP: &str = "\u{E013}";
/// Right.
pub const ARROW_RIGHT: &str = "\u{E014}";
/// Down.
pub const ARROW_DOWN: &str = "\u{E015}";

type Result<T> = std::result::Result<T, String>;

// ---------------------------------------------------------------------------
// HTTP
// ---------------------------------------------------------------------------

/// A response: status, headers (names lower case) and body.
#[derive(Debug)]
pub struct Response {
    /// The status code.
    pub status: u16,
    /// The headers, names in lower case.
    pub headers: Vec<(String, String)>,
    /// The body (chunked transfer decoded).
    pub body: Vec<u8>,
}

impl Response {
    /// The body as text.
    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }

    /// The body as JSON.
    pub fn json(&self) -> Result<Value> {
        serde_json::from_slice(&self.body)
            .map_err(|e| format!("not JSON ({e}): {}", truncate(&self.text(), 400)))
    }

    /// A header's value.
    pub fn header(&self, name: &str) -> Option<&str> {
        let name = name.to_ascii_lowercase();
        self.headers
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v.as_str())
    }
}

/// One HTTP/1.1 request (`Connection: close`) to `addr`, with `Host: addr`.
pub fn request(
    addr: SocketAddr,
    method: &str,
    path: &str,
    body: Option<(&str, &[u8])>,
    timeout: Duration,
) -> Result<Response> {
    let mut stream =
        TcpStream::connect_timeout(&addr, timeout).map_err(|e| format!("connect {addr}: {e}"))?;
    stream
        .set_read_timeout(Some(timeout))
        .and_then(|()| stream.set_write_timeout(Some(timeout)))
        .map_err(|e| e.to_string())?;
    let mut head = format!("{method} {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n");
    if let Some((content_type, bytes)) = body {
        head.push_str(&format!(
            "Content-Type: {content_type}\r\nContent-Length: {}\r\n",
            bytes.len()
        ));
    } else if method == "POST" {
        head.push_str("Content-Length: 0\r\n");
    }
    head.push_str("\r\n");
    stream
        .write_all(head.as_bytes())
        .and_then(|()| stream.write_all(body.map_or(&[][..], |(_, b)| b)))
        .map_err(|e| format!("{method} {path}: write: {e}"))?;
    let raw = read_response(&mut stream).map_err(|e| format!("{method} {path}: read: {e}"))?;
    parse_response(&raw).map_err(|e| format!("{method} {path}: {e}"))
}

/// Reads one response: to its Content-Length, to the last chunk, or to the
/// end of the stream (chromedriver keeps connections open despite
/// `Connection: close`).
fn read_response(stream: &mut TcpStream) -> std::io::Result<Vec<u8>> {
    let mut raw = Vec::new();
    let mut buf = [0u8; 64 * 1024];
    loop {
        if let Some(end) = raw.windows(4).position(|w| w == b"\r\n\r\n") {
            let head = String::from_utf8_lossy(&raw[..end]).to_ascii_lowercase();
            let length = head
                .lines()
                .find_map(|l| l.strip_prefix("content-length:"))
                .and_then(|v| v.trim().parse::<usize>().ok());
            let chunked = head.contains("transfer-encoding: chunked");
            let body = &raw[end + 4..];
            let complete = match length {
                Some(n) => body.len() >= n,
                None if chunked => body.ends_with(b"0\r\n\r\n"),
                None => false,
            };
            if complete {
                return Ok(raw);
            }
        }
        let n = stream.read(&mut buf)?;
        if n == 0 {
            return Ok(raw);
        }
        raw.extend_from_slice(&buf[..n]);
    }
}

fn parse_response(raw: &[u8]) -> Result<Response> {
    let end = raw
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .ok_or("no end of headers")?;
    let head = String::from_utf8_lossy(&raw[..end]);
    let mut lines = head.split("\r\n");
    let status = lines
        .next()
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|s| s.parse().ok())
        .ok_or("no status line")?;
    let headers: Vec<(String, String)> = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(n, v)| (n.trim().to_ascii_lowercase(), v.trim().to_string()))
        .collect();
    let mut body = raw[end + 4..].to_vec();
    let chunked = headers
        .iter()
        .any(|(n, v)| n == "transfer-encoding" && v.eq_ignore_ascii_case("chunked"));
    if chunked {
        body = dechunk(&body)?;
    }
    Ok(Response {
        status,
        headers,
        body,
    })
}

fn dechunk(mut data: &[u8]) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    loop {
        let line_end = data
            .windows(2)
            .position(|w| w == b"\r\n")
            .ok_or("bad chunk")?;
        let size_text = String::from_utf8_lossy(&data[..line_end]);
        let size = usize::from_str_radix(size_text.split(';').next().unwrap_or("").trim(), 16)
            .map_err(|_| format!("bad chunk size {size_text:?}"))?;
        data = &data[line_end + 2..];
        if size == 0 {
            return Ok(out);
        }
        if data.len() < size {
            return Err("truncated chunk".into());
        }
        out.extend_from_slice(&data[..size]);
        data = data.get(size + 2..).unwrap_or(&[]);
    }
}

fn truncate(text: &str, n: usize) -> String {
    text.chars().take(n).collect()
}

/// A free local port (bound, read, released).
pub fn free_port() -> Result<u16> {
    let listener = TcpListener::bind("127.0.0.1:0").map_err(|e| e.to_string())?;
    Ok(listener.local_addr().map_err(|e| e.to_string())?.port())
}

/// Standard base64 (with padding) to bytes.
pub fn base64_decode(text: &str) -> Result<Vec<u8>> {
    let value = |c: u8| -> Result<u32> {
        Ok(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return Err(format!("not base64: {:?}", c as char)),
        } as u32)
    };
    let clean: Vec<u8> = text
        .bytes()
        .filter(|c| !c.is_ascii_whitespace() && *c != b'=')
        .collect();
    let mut out = Vec::with_capacity(clean.len() * 3 / 4);
    for chunk in clean.chunks(4) {
        let mut acc = 0u32;
        for (i, &c) in chunk.iter().enumerate() {
            acc |= value(c)? << (18 - 6 * i);
        }
        let bytes = acc.to_be_bytes();
        out.extend_from_slice(&bytes[1..chunk.len()]);
    }
    Ok(out)
}

// ---------------------------------------------------------------------------
// Finding the browser
// ---------------------------------------------------------------------------

/// Where Chromium and chromedriver are (`SCULPT_CHROMIUM`,
/// `SCULPT_CHROMEDRIVER` override the Debian paths).
#[derive(Clone, Debug)]
pub struct BrowserPaths {
    /// The browser binary.
    pub chromium: PathBuf,
    /// The driver binary.
    pub chromedriver: PathBuf,
}

/// The browser's paths, or `None` after printing the skip line when they are
/// missing. With `CI=true` a missing browser fails the test instead.
pub fn browser_or_skip() -> Option<BrowserPaths> {
    let from_env = |var: &str, default: &str| {
        PathBuf::from(std::env::var_os(var).unwrap_or_else(|| default.into()))
    };
    let paths = BrowserPaths {
        chromium: from_env("SCULPT_CHROMIUM", "/usr/bin/chromium"),
        chromedriver: from_env("SCULPT_CHROMEDRIVER", "/usr/bin/chromedriver"),
    };
    if paths.chromium.is_file() && paths.chromedriver.is_file() {
        return Some(paths);
    }
    let missing: Vec<String> = [&paths.chromium, &paths.chromedriver]
        .into_iter()
        .filter(|p| !p.is_file())
        .map(|p| p.display().to_string())
        .collect();
    if std::env::var("CI").as_deref() == Ok("true") {
        panic!(
            "the browser tests need Chromium and its driver, missing: {}; install them with \
             `apt-get install -y chromium chromium-driver` (Debian), or point SCULPT_CHROMIUM \
             and SCULPT_CHROMEDRIVER at them",
            missing.join(", ")
        );
    }
    say(
        "skipped: chromium and chromium-driver are not installed (apt-get install chromium chromium-driver)",
    );
    None
}

/// Prints a line to stderr past the test harness's capture, so that it shows
/// in a plain `cargo test` (skips, latencies).
pub fn say(line: &str) {
    let _ = writeln!(std::io::stderr(), "{line}");
}

// ---------------------------------------------------------------------------
// The driver and the browser session
// ---------------------------------------------------------------------------

/// A chromedriver process and one browser session in it. Dropping it ends
/// the session, kills the driver and removes the browser's profile.
pub struct Browser {
    driver: Child,
    addr: SocketAddr,
    session: String,
    profile: PathBuf,
}

impl Drop for Browser {
    fn drop(&mut self) {
        let path = format!("/session/{}", self.session);
        let _ = request(self.addr, "DELETE", &path, None, Duration::from_secs(5));
        let _ = self.driver.kill();
        let _ = self.driver.wait();
        let _ = std::fs::remove_dir_all(&self.profile);
    }
}

/// Kills a driver that never got a session.
struct DriverGuard(Option<Child>);

impl Drop for DriverGuard {
    fn drop(&mut self) {
        if let Some(child) = &mut self.0 {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

/// An element found in the page.
#[derive(Clone, Debug)]
pub struct Element(String);

impl Element {
    fn reference(&self) -> Value {
        json!({ ELEMENT_KEY: self.0 })
    }
}

impl Browser {
    /// Starts chromedriver on a free port and a headless Chromium session
    /// with a fresh profile and a 1400×1000 window.
    pub fn start(paths: &BrowserPaths) -> Result<Browser> {
        let port = free_port()?;
        let addr: SocketAddr = ([127, 0, 0, 1], port).into();
        let child = Command::new(&paths.chromedriver)
            .arg(format!("--port={port}"))
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| format!("cannot start {}: {e}", paths.chromedriver.display()))?;
        let mut guard = DriverGuard(Some(child));
        wait_ready(addr)?;
        let profile =
            std::env::temp_dir().join(format!("sculpt-browser-{}-{port}", std::process::id()));
        std::fs::create_dir_all(&profile).map_err(|e| e.to_string())?;
        let capabilities = json!({ "capabilities": { "alwaysMatch": {
            "browserName": "chrome",
            "unhandledPromptBehavior": "ignore",
            "goog:chromeOptions": {
                "binary": paths.chromium.display().to_string(),
                "args": [
                    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                    "--no-first-run", "--disable-background-networking",
                    "--disable-component-update", "--disable-sync",
                    format!("--user-data-dir={}", profile.display()),
                    "--window-size=1400,1000",
                ],
            },
        }}});
        let created = call(addr, "POST", "/session", Some(capabilities));
        let created = match created {
            Ok(v) => v,
            Err(e) => {
                let _ = std::fs::remove_dir_all(&profile);
                return Err(e);
            }
        };
        let session = created["sessionId"]
            .as_str()
            .ok_or_else(|| format!("no sessionId in {created}"))?
            .to_string();
        let driver = guard.0.take().ok_or("driver gone")?;
        Ok(Browser {
            driver,
            addr,
            session,
            profile,
        })
    }

    fn command(&self, method: &str, what: &str, body: Option<Value>) -> Result<Value> {
        let path = format!("/session/{}{what}", self.session);
        call(self.addr, method, &path, body)
    }

    /// Navigates and waits for the page's load event.
    pub fn goto(&self, url: &str) -> Result<()> {
        self.command("POST", "/url", Some(json!({ "url": url })))
            .map(drop)
    }

    /// The current URL.
    pub fn url(&self) -> Result<String> {
        let v = self.command("GET", "/url", None)?;
        v.as_str().map(String::from).ok_or_else(|| v.to_string())
    }

    /// The first element matching a CSS selector.
    pub fn find(&self, css: &str) -> Result<Element> {
        let body = json!({ "using": "css selector", "value": css });
        let v = self.command("POST", "/element", Some(body))?;
        v[ELEMENT_KEY]
            .as_str()
            .map(|id| Element(id.to_string()))
            .ok_or_else(|| format!("no element {css}: {v}"))
    }

    /// Runs a script (`return …;`) with arguments; its JSON result.
    pub fn script(&self, script: &str, args: Vec<Value>) -> Result<Value> {
        self.command(
            "POST",
            "/execute/sync",
            Some(json!({ "script": script, "args": args })),
        )
    }

    /// Types into an element (for a file input: the file's path).
    pub fn send_keys(&self, element: &Element, text: &str) -> Result<()> {
        let what = format!("/element/{}/value", element.0);
        self.command("POST", &what, Some(json!({ "text": text })))
            .map(drop)
    }

    /// Real pointer input: a sequence of pointer actions, then release.
    fn pointer(&self, actions: Vec<Value>) -> Result<()> {
        let body = json!({ "actions": [{
            "type": "pointer", "id": "mouse",
            "parameters": { "pointerType": "mouse" },
            "actions": actions,
        }]});
        self.command("POST", "/actions", Some(body))?;
        match self.command("DELETE", "/actions", None) {
            // The gesture opened a prompt: the input is released with it.
            Err(e) if e.contains("unexpected alert open") => Ok(()),
            other => other.map(drop),
        }
    }

    fn move_to(element: &Element, duration: u64) -> Value {
        json!({ "type": "pointerMove", "duration": duration, "origin": element.reference(), "x": 0, "y": 0 })
    }

    /// Moves the pointer to the element's centre (hover).
    pub fn hover(&self, element: &Element) -> Result<()> {
        self.pointer(vec![Self::move_to(element, 0)])
    }

    /// A real click at the element's centre.
    pub fn click(&self, element: &Element) -> Result<()> {
        self.pointer(vec![
            Self::move_to(element, 0),
            json!({ "type": "pointerDown", "button": 0 }),
            json!({ "type": "pointerUp", "button": 0 }),
        ])
    }

    /// A real click `(dx, dy)` CSS pixels off the element's centre.
    pub fn click_at(&self, element: &Element, dx: i64, dy: i64) -> Result<()> {
        self.pointer(vec![
            json!({ "type": "pointerMove", "duration": 0, "origin": element.reference(), "x": dx, "y": dy }),
            json!({ "type": "pointerDown", "button": 0 }),
            json!({ "type": "pointerUp", "button": 0 }),
        ])
    }

    /// Answers the open `prompt()` with `text` and accepts it.
    pub fn answer_prompt(&self, text: &str) -> Result<()> {
        self.command("POST", "/alert/text", Some(json!({ "text": text })))?;
        self.command("POST", "/alert/accept", None).map(drop)
    }

    /// A real drag: press on one element's centre, move to the other's,
    /// release there.
    pub fn drag(&self, from: &Element, to: &Element) -> Result<()> {
        self.pointer(vec![
            Self::move_to(from, 0),
            json!({ "type": "pointerDown", "button": 0 }),
            Self::move_to(to, 120),
            json!({ "type": "pointerUp", "button": 0 }),
        ])
    }

    /// A real drag from `(dx, dy)` CSS pixels off the element's centre, by
    /// `(by_x, by_y)`.
    pub fn drag_by(&self, element: &Element, at: (i64, i64), by: (i64, i64)) -> Result<()> {
        self.pointer(vec![
            json!({ "type": "pointerMove", "duration": 0, "origin": element.reference(), "x": at.0, "y": at.1 }),
            json!({ "type": "pointerDown", "button": 0 }),
            json!({ "type": "pointerMove", "duration": 150, "origin": "pointer", "x": by.0, "y": by.1 }),
            json!({ "type": "pointerUp", "button": 0 }),
        ])
    }

    /// A real wheel turn over the element's centre, `(dx, dy)` CSS pixels
    /// off it: `delta_y` below 0 scrolls up (zooms in on a map).
    pub fn wheel(&self, element: &Element, at: (i64, i64), delta_y: i64) -> Result<()> {
        let body = json!({ "actions": [{
            "type": "wheel", "id": "wheel",
            "actions": [{ "type": "scroll", "origin": element.reference(), "x": at.0, "y": at.1,
                          "deltaX": 0, "deltaY": delta_y, "duration": 0 }],
        }]});
        self.command("POST", "/actions", Some(body))?;
        self.command("DELETE", "/actions", None).map(drop)
    }

    /// Presses and releases one key.
    pub fn press(&self, key: &str) -> Result<()> {
        self.chord(&[], key)
    }

    /// Presses the modifiers and the key together, then releases them.
    pub fn chord(&self, modifiers: &[&str], key: &str) -> Result<()> {
        let mut actions: Vec<Value> = modifiers
            .iter()
            .chain(std::iter::once(&key))
            .map(|k| json!({ "type": "keyDown", "value": k }))
            .collect();
        actions.extend(
            std::iter::once(&key)
                .chain(modifiers.iter().rev())
                .map(|k| json!({ "type": "keyUp", "value": k })),
        );
        let body = json!({ "actions": [{ "type": "key", "id": "keyboard", "actions": actions }] });
        self.command("POST", "/actions", Some(body))?;
        self.command("DELETE", "/actions", None).map(drop)
    }

    /// A screenshot of the window, written as PNG to `path`.
    pub fn screenshot(&self, path: &Path) -> Result<()> {
        let v = self.command("GET", "/screenshot", None)?;
        let png = base64_decode(v.as_str().ok_or("no screenshot data")?)?;
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
        }
        std::fs::write(path, png).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Polls `probe` (a script returning a value, or null to go on) every
    /// 10 ms until it returns non-null, up to `timeout`.
    pub fn wait_for(&self, what: &str, probe: &str, timeout: Duration) -> Result<Value> {
        let start = Instant::now();
        loop {
            let v = self.script(probe, vec![])?;
            if !v.is_null() {
                return Ok(v);
            }
            if start.elapsed() > timeout {
                let seen = self.script(
                    "const r = document.querySelector('#route'); const m = document.querySelector('#message');\
                     return {states: r && r.dataset.states, revision: document.body.dataset.revision,\
                     message: m && !m.hidden ? m.textContent : null};",
                    vec![],
                );
                return Err(format!(
                    "timed out after {timeout:?} waiting for {what}; the page shows {seen:?}"
                ));
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }
}

/// Waits until chromedriver answers `/status` with ready.
fn wait_ready(addr: SocketAddr) -> Result<()> {
    let start = Instant::now();
    loop {
        if let Ok(v) = call(addr, "GET", "/status", None) {
            if v["ready"].as_bool() == Some(true) {
                return Ok(());
            }
        }
        if start.elapsed() > Duration::from_secs(15) {
            return Err("chromedriver did not become ready in 15 s".into());
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// One WebDriver command: its `value`, or the WebDriver error as text.
fn call(addr: SocketAddr, method: &str, path: &str, body: Option<Value>) -> Result<Value> {
    let bytes = body.map(|b| b.to_string().into_bytes());
    let body = match (&bytes, method) {
        (Some(b), _) => Some(("application/json", b.as_slice())),
        (None, "POST") => Some(("application/json", &b"{}"[..])),
        (None, _) => None,
    };
    let response = request(addr, method, path, body, Duration::from_secs(60))?;
    let v = response.json()?;
    if response.status != 200 {
        return Err(format!(
            "WebDriver {method} {path}: {} {}: {}",
            response.status,
            v["value"]["error"],
            truncate(v["value"]["message"].as_str().unwrap_or(""), 600)
        ));
    }
    Ok(v["value"].clone())
}
