//! A small HTTP/1.1 client over `std::net::TcpStream`, raw enough to send
//! malformed requests, and helpers to start a server on a free port.
#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;

use sculpt_advisor::{Server, ServerConfig};
use serde_json::Value;

/// A server on 127.0.0.1 and a free port, with the default configuration.
pub fn server() -> Server {
    Server::start(ServerConfig::default()).expect("the server starts")
}

/// A server with a changed configuration.
pub fn server_with(change: impl FnOnce(&mut ServerConfig)) -> Server {
    let mut config = ServerConfig::default();
    change(&mut config);
    Server::start(config).expect("the server starts")
}

/// A response, read whole.
#[derive(Debug)]
pub struct Response {
    pub status: u16,
    pub headers: Vec<(String, String)>,
    pub body: Vec<u8>,
}

impl Response {
    /// The first header of that name (case-insensitive).
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }

    /// The body as text.
    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }

    /// The body as JSON (panics with the body if it is not).
    pub fn json(&self) -> Value {
        serde_json::from_slice(&self.body)
            .unwrap_or_else(|e| panic!("not JSON ({e}): {} {}", self.status, self.text()))
    }

    /// The error code of a JSON error body, checking its shape.
    pub fn error_code(&self) -> String {
        let json = self.json();
        let error = &json["error"];
        assert!(error["code"].is_string(), "{json}");
        assert!(error["message"].is_string(), "{json}");
        assert!(
            error["hint"].is_string() || error["hint"].is_null(),
            "{json}"
        );
        error["code"].as_str().unwrap_or_default().to_string()
    }
}

/// A client of one server.
#[derive(Clone, Debug)]
pub struct Client {
    pub addr: SocketAddr,
    /// The Host header sent (by default `127.0.0.1:PORT`).
    pub host: String,
}

impl Client {
    pub fn new(server: &Server) -> Client {
        Client {
            addr: server.addr(),
            host: server.addr().to_string(),
        }
    }

    /// A request with a body and extra headers.
    pub fn request(
        &self,
        method: &str,
        path: &str,
        headers: &[(&str, &str)],
        body: &[u8],
    ) -> Response {
        let mut head = format!(
            "{method} {path} HTTP/1.1\r\nHost: {}\r\nConnection: close\r\nContent-Length: {}\r\n",
            self.host,
            body.len()
        );
        for (name, value) in headers {
            head.push_str(&format!("{name}: {value}\r\n"));
        }
        head.push_str("\r\n");
        let mut bytes = head.into_bytes();
        bytes.extend_from_slice(body);
        raw_reading(self.addr, &bytes, method != "HEAD")
    }

    pub fn get(&self, path: &str) -> Response {
        self.request("GET", path, &[], b"")
    }

    /// A POST with a JSON body.
    pub fn post_json(&self, path: &str, body: &str) -> Response {
        self.request(
            "POST",
            path,
            &[("Content-Type", "application/json")],
            body.as_bytes(),
        )
    }

    /// Opens a session on a bundled scenario; its id and first snapshot.
    pub fn open_bundled(&self, name: &str) -> (String, Value) {
        let response = self.post_json("/api/sessions", &format!(r#"{{"bundled": "{name}"}}"#));
        assert_eq!(response.status, 201, "{}", response.text());
        let json = response.json();
        let id = json["id"].as_str().expect("an id").to_string();
        (id, json["snapshot"].clone())
    }

    /// Gives advice; the response.
    pub fn advise(&self, id: &str, from: &str, to: &str) -> Response {
        self.post_json(
            &format!("/api/sessions/{id}/advice?world=false"),
            &format!(r#"{{"pair": ["{from}", "{to}"]}}"#),
        )
    }

    /// Opens an SSE stream of a session's events.
    pub fn events(&self, id: &str) -> Events {
        let mut stream = TcpStream::connect(self.addr).expect("connects");
        stream
            .set_read_timeout(Some(Duration::from_secs(30)))
            .unwrap();
        let head = format!(
            "GET /api/sessions/{id}/events HTTP/1.1\r\nHost: {}\r\nAccept: text/event-stream\r\n\r\n",
            self.host
        );
        stream.write_all(head.as_bytes()).unwrap();
        let mut reader = BufReader::new(stream);
        let (status, headers) = read_head(&mut reader);
        assert_eq!(status, 200, "{headers:?}");
        let chunked = headers
            .iter()
            .any(|(n, v)| n.eq_ignore_ascii_case("transfer-encoding") && v.contains("chunked"));
        Events {
            reader,
            chunked,
            buffer: Vec::new(),
        }
    }
}

/// Sends raw bytes and reads the whole response (the server closes the
/// connection after it: requests say `Connection: close`).
pub fn raw(addr: SocketAddr, bytes: &[u8]) -> Response {
    raw_reading(addr, bytes, true)
}

/// [`raw`], reading the body only if `body` (a HEAD response has none).
pub fn raw_reading(addr: SocketAddr, bytes: &[u8], body: bool) -> Response {
    let mut stream = TcpStream::connect(addr).expect("connects");
    stream
        .set_read_timeout(Some(Duration::from_secs(60)))
        .unwrap();
    stream.write_all(bytes).expect("sends");
    let mut reader = BufReader::new(stream);
    let (status, headers) = read_head(&mut reader);
    let header = |name: &str| {
        headers
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.clone())
    };
    let body = if !body {
        Vec::new()
    } else if header("transfer-encoding").is_some_and(|v| v.contains("chunked")) {
        let mut body = Vec::new();
        while let Some(chunk) = read_chunk(&mut reader) {
            body.extend_from_slice(&chunk);
        }
        body
    } else if let Some(length) = header("content-length").and_then(|v| v.parse::<usize>().ok()) {
        let mut body = vec![0; length];
        reader.read_exact(&mut body).expect("the body");
        body
    } else {
        let mut body = Vec::new();
        let _ = reader.read_to_end(&mut body);
        body
    };
    Response {
        status,
        headers,
        body,
    }
}

fn read_head(reader: &mut impl BufRead) -> (u16, Vec<(String, String)>) {
    let mut line = String::new();
    reader.read_line(&mut line).expect("a status line");
    let status = line
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("a status line: {line:?}"));
    let mut headers = Vec::new();
    loop {
        line.clear();
        reader.read_line(&mut line).expect("a header line");
        let trimmed = line.trim_end();
        if trimmed.is_empty() {
            break;
        }
        if let Some((name, value)) = trimmed.split_once(':') {
            headers.push((name.trim().to_string(), value.trim().to_string()));
        }
    }
    (status, headers)
}

/// One chunk of a chunked body; `None` at the last one.
fn read_chunk(reader: &mut impl BufRead) -> Option<Vec<u8>> {
    let mut line = String::new();
    reader.read_line(&mut line).ok()?;
    let size = usize::from_str_radix(line.trim().split(';').next()?, 16).ok()?;
    if size == 0 {
        return None;
    }
    let mut chunk = vec![0; size + 2];
    reader.read_exact(&mut chunk).ok()?;
    chunk.truncate(size);
    Some(chunk)
}

/// An SSE stream.
pub struct Events {
    reader: BufReader<TcpStream>,
    chunked: bool,
    buffer: Vec<u8>,
}

impl Events {
    /// The next event other than keep-alive comments: its name and data.
    pub fn next(&mut self) -> Option<(String, String)> {
        loop {
            if let Some(end) = self.buffer.windows(2).position(|w| w == b"\n\n") {
                let bytes: Vec<u8> = self.buffer.drain(..end + 2).collect();
                let block = String::from_utf8_lossy(&bytes).into_owned();
                let mut name = String::from("message");
                let mut data = Vec::new();
                for line in block.lines() {
                    if let Some(v) = line.strip_prefix("event:") {
                        name = v.trim().to_string();
                    } else if let Some(v) = line.strip_prefix("data:") {
                        data.push(v.strip_prefix(' ').unwrap_or(v).to_string());
                    }
                }
                if !data.is_empty() {
                    return Some((name, data.join("\n")));
                }
                continue;
            }
            let more = if self.chunked {
                read_chunk(&mut self.reader)?
            } else {
                let mut buf = vec![0; 4096];
                let n = self.reader.read(&mut buf).ok()?;
                if n == 0 {
                    return None;
                }
                buf.truncate(n);
                buf
            };
            self.buffer.extend_from_slice(&more);
        }
    }
}

/// The route of a snapshot's learning view.
pub fn route(snapshot: &Value) -> Vec<String> {
    snapshot["learning"]["route"]["states"]
        .as_array()
        .unwrap_or_else(|| panic!("a route in {snapshot}"))
        .iter()
        .map(|s| s.as_str().unwrap_or_default().to_string())
        .collect()
}
