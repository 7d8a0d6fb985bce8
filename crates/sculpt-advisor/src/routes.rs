//! The HTTP API: routes, the Host and Origin guard, body limits, and the
//! responses.

use std::convert::Infallible;
use std::sync::Arc;

use axum::Router;
use axum::body::Body;
use axum::extract::rejection::PathRejection;
use axum::extract::{Path, RawQuery, Request, State};
use axum::http::{HeaderMap, HeaderValue, Method, StatusCode, Uri, header};
use axum::middleware::{Next, from_fn_with_state};
use axum::response::sse::{Event as SseEvent, KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use axum::routing::{MethodRouter, get, post};
use tokio_stream::wrappers::BroadcastStream;
use tokio_stream::{Stream, StreamExt};

use crate::actor::{Op, Output};
use crate::error::ApiError;
use crate::parse;
use crate::server::Shared;

const JS: &str = "text/javascript; charset=utf-8";

/// The page, embedded: every file of `page/` with its path and its type
/// (the modules are ES modules that `main.js` imports; no build step).
const ASSETS: &[(&str, &str, &str)] = &[
    (
        "/",
        include_str!("../page/index.html"),
        "text/html; charset=utf-8",
    ),
    (
        "/advisor.css",
        include_str!("../page/advisor.css"),
        "text/css; charset=utf-8",
    ),
    ("/main.js", include_str!("../page/main.js"), JS),
    ("/api.js", include_str!("../page/api.js"), JS),
    ("/state.js", include_str!("../page/state.js"), JS),
    ("/dom.js", include_str!("../page/dom.js"), JS),
    ("/snapshots.js", include_str!("../page/snapshots.js"), JS),
    ("/commands.js", include_str!("../page/commands.js"), JS),
    ("/viewport.js", include_str!("../page/viewport.js"), JS),
    ("/map.js", include_str!("../page/map.js"), JS),
    ("/labels.js", include_str!("../page/labels.js"), JS),
    ("/gestures.js", include_str!("../page/gestures.js"), JS),
    (
        "/route-summary.js",
        include_str!("../page/route-summary.js"),
        JS,
    ),
    ("/inspector.js", include_str!("../page/inspector.js"), JS),
    ("/timeline.js", include_str!("../page/timeline.js"), JS),
    ("/curves.js", include_str!("../page/curves.js"), JS),
    ("/explore.js", include_str!("../page/explore.js"), JS),
    ("/drafts.js", include_str!("../page/drafts.js"), JS),
    ("/header.js", include_str!("../page/header.js"), JS),
    ("/messages.js", include_str!("../page/messages.js"), JS),
];

/// What the page may load: itself only (no CDN); inline styles for the
/// SVG figures.
const CSP: &str = "default-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; \
                   connect-src 'self'; frame-ancestors 'none'; base-uri 'none'; form-action 'self'";

type Shared_ = State<Arc<Shared>>;
type IdPath = Result<Path<String>, PathRejection>;

/// The router of the whole API, guarded.
pub(crate) fn router(shared: Arc<Shared>) -> Router {
    let session = "/api/sessions/{id}";
    let page = ASSETS
        .iter()
        .fold(Router::new(), |router, &(path, text, kind)| {
            router.route(path, get(move || async move { asset(text, kind) }))
        });
    page.route("/api/sessions", get(list).post(create))
        .route(session, get(snapshot))
        .route(&format!("{session}/advice"), on_post(advice))
        .route(&format!("{session}/undo"), on_post(|_| Ok(Op::Undo)))
        .route(&format!("{session}/redo"), on_post(|_| Ok(Op::Redo)))
        .route(&format!("{session}/explore"), on_post(explore))
        .route(&format!("{session}/via-points"), on_post(via_point))
        .route(&format!("{session}/task"), on_post(task))
        .route(&format!("{session}/scenario"), get(scenario))
        .route(&format!("{session}/events"), get(events))
        .fallback(not_found)
        .method_not_allowed_fallback(method_not_allowed)
        .layer(from_fn_with_state(shared.clone(), guard))
        .with_state(shared)
}

/// Marks an API response as not to be cached.
pub(crate) fn no_store(response: &mut Response) {
    response
        .headers_mut()
        .insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
}

fn asset(text: &'static str, content_type: &'static str) -> Response {
    let mut response = ([(header::CONTENT_TYPE, content_type)], text).into_response();
    response.headers_mut().insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(CSP),
    );
    response
}

/// Refuses requests for another host (DNS rebinding) or from another
/// origin (a page elsewhere posting to the advisor), and adds the headers
/// every response carries.
async fn guard(State(shared): Shared_, request: Request, next: Next) -> Response {
    let refused = check_host(&shared, request.headers(), request.uri())
        .and_then(|()| check_origin(&shared, request.headers()));
    let mut response = match refused {
        Err(e) => e.into_response(),
        Ok(()) => next.run(request).await,
    };
    let headers = response.headers_mut();
    headers.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    headers.insert(header::X_FRAME_OPTIONS, HeaderValue::from_static("DENY"));
    headers.insert(
        header::REFERRER_POLICY,
        HeaderValue::from_static("no-referrer"),
    );
    response
}

fn forbidden_host(host: &str) -> ApiError {
    ApiError::new(
        StatusCode::FORBIDDEN,
        crate::error::ServerCode::ForbiddenHost,
        format!(
            "host {:?} is not one this advisor answers to",
            host.chars().take(80).collect::<String>()
        ),
    )
    .with_hint("open the advisor at http://localhost:PORT/ or http://127.0.0.1:PORT/")
}

fn check_host(shared: &Shared, headers: &HeaderMap, uri: &Uri) -> Result<(), ApiError> {
    let host = headers
        .get(header::HOST)
        .map(|h| h.to_str().map(str::to_ascii_lowercase))
        .transpose()
        .map_err(|_| forbidden_host("(not text)"))?;
    let Some(host) = host else {
        return Err(forbidden_host("(missing)"));
    };
    if !shared.host_allowed(&host) {
        return Err(forbidden_host(&host));
    }
    // An absolute-form target (`GET http://other/ HTTP/1.1`) names a host too.
    match uri.authority() {
        Some(authority) if !shared.host_allowed(&authority.as_str().to_ascii_lowercase()) => {
            Err(forbidden_host(authority.as_str()))
        }
        _ => Ok(()),
    }
}

fn check_origin(shared: &Shared, headers: &HeaderMap) -> Result<(), ApiError> {
    let forbidden = |what: &str| {
        ApiError::new(
            StatusCode::FORBIDDEN,
            crate::error::ServerCode::ForbiddenOrigin,
            format!(
                "requests from {:?} are not accepted: only the advisor's own page may call its API",
                what.chars().take(80).collect::<String>()
            ),
        )
    };
    if let Some(site) = headers.get("sec-fetch-site") {
        if site.as_bytes().eq_ignore_ascii_case(b"cross-site") {
            return Err(forbidden("another site"));
        }
    }
    match headers.get(header::ORIGIN) {
        None => Ok(()),
        Some(origin) => {
            let text = origin.to_str().unwrap_or("(not text)").to_ascii_lowercase();
            if shared.origin_allowed(&text) {
                Ok(())
            } else {
                Err(forbidden(&text))
            }
        }
    }
}

async fn not_found(uri: Uri) -> ApiError {
    let path: String = uri.path().chars().take(120).collect();
    let known = "GET /, GET /api/sessions, POST /api/sessions, GET /api/sessions/{id}, \
                 POST /api/sessions/{id}/advice, …";
    ApiError::new(
        StatusCode::NOT_FOUND,
        crate::error::ServerCode::NotFound,
        format!("there is nothing at {path}"),
    )
    .with_hint(format!("the routes are {known} (docs/advisor.md)"))
}

async fn method_not_allowed(method: Method, uri: Uri) -> ApiError {
    let path: String = uri.path().chars().take(120).collect();
    ApiError::new(
        StatusCode::METHOD_NOT_ALLOWED,
        crate::error::ServerCode::MethodNotAllowed,
        format!("{method} is not allowed on {path}"),
    )
    .with_hint("the API takes GET for reading and POST for changes (docs/advisor.md)")
}

/// The session id of the path (a rejection, e.g. bad percent-encoding, is
/// a 400).
fn session_id(path: IdPath) -> Result<String, ApiError> {
    path.map(|Path(id)| id)
        .map_err(|e| ApiError::bad_request(format!("the session id in the path is not valid: {e}")))
}

/// Reads the body, at most the server's limit (413 beyond).
async fn body_bytes(shared: &Shared, headers: &HeaderMap, body: Body) -> Result<Vec<u8>, ApiError> {
    let limit = shared.max_body_bytes;
    let too_large = || {
        ApiError::new(
            StatusCode::PAYLOAD_TOO_LARGE,
            crate::error::ServerCode::TooLarge,
            format!("the body is larger than {limit} bytes"),
        )
    };
    let declared = headers
        .get(header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.parse::<u64>().ok());
    if declared.is_some_and(|n| n > limit as u64) {
        return Err(too_large());
    }
    let mut bytes = Vec::new();
    let mut stream = body.into_data_stream();
    while let Some(chunk) = stream.next().await {
        let chunk =
            chunk.map_err(|e| ApiError::bad_request(format!("cannot read the body: {e}")))?;
        if bytes.len() + chunk.len() > limit {
            return Err(too_large());
        }
        bytes.extend_from_slice(&chunk);
    }
    Ok(bytes)
}

fn json_response(status: StatusCode, json: String) -> Response {
    let mut response = (status, [(header::CONTENT_TYPE, "application/json")], json).into_response();
    no_store(&mut response);
    response
}

/// Sends a command to a session and turns its answer into a response. A
/// snapshot's response says in a `Server-Timing` header (`session;dur=MS`)
/// how long the server took for it, from the request's arrival at the
/// handler to the serialised snapshot: the wait for the session, the command
/// (advice, re-convergence) and the snapshot; and (`sent;desc="MS"`) when
/// the answer left, in ms since the Unix epoch. The page splits its latency
/// with them.
async fn command(shared: &Shared, id: &str, op: Op, world: bool) -> Result<Response, ApiError> {
    let started = std::time::Instant::now();
    match shared.command(id, op, world).await? {
        Output::Snapshot(json) => {
            let ms = started.elapsed().as_secs_f64() * 1e3;
            // When the answer left, in ms since the Unix epoch: a page on
            // the same machine sets it against its own clock
            // (`performance.timeOrigin`) for the transfer's part.
            let sent = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0.0, |d| d.as_secs_f64() * 1e3);
            let mut response = json_response(StatusCode::OK, json);
            let timing = format!("session;dur={ms:.3}, sent;desc=\"{sent:.3}\"");
            if let Ok(value) = HeaderValue::from_str(&timing) {
                response.headers_mut().insert("server-timing", value);
            }
            Ok(response)
        }
        Output::Ron { name, text } => {
            let disposition = format!("attachment; filename=\"{}.ron\"", file_name(&name));
            let mut response = (
                [
                    (
                        header::CONTENT_TYPE,
                        "text/plain; charset=utf-8".to_string(),
                    ),
                    (header::CONTENT_DISPOSITION, disposition),
                ],
                text,
            )
                .into_response();
            no_store(&mut response);
            Ok(response)
        }
    }
}

/// A scenario name as a safe file name: letters, digits, `-`, `_` and `.`
/// kept, anything else `_`, at most 60 characters, never empty.
fn file_name(name: &str) -> String {
    let safe: String = name
        .chars()
        .take(60)
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if safe.trim_matches('.').is_empty() {
        "session".into()
    } else {
        safe
    }
}

async fn list(State(shared): Shared_) -> Response {
    let sessions = shared.list();
    let json = serde_json::json!({ "sessions": sessions }).to_string();
    json_response(StatusCode::OK, json)
}

async fn create(
    State(shared): Shared_,
    headers: HeaderMap,
    body: Body,
) -> Result<Response, ApiError> {
    let bytes = body_bytes(&shared, &headers, body).await?;
    let is_json = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| {
            v.trim()
                .to_ascii_lowercase()
                .starts_with("application/json")
        });
    let source = parse::open(&bytes, is_json, &shared.root)?;
    let (id, snapshot) = shared.open(source).await?;
    let id_json = serde_json::Value::String(id.clone()).to_string();
    let mut response = json_response(
        StatusCode::CREATED,
        format!("{{\"id\":{id_json},\"snapshot\":{snapshot}}}"),
    );
    if let Ok(location) = HeaderValue::from_str(&format!("/api/sessions/{id}")) {
        response.headers_mut().insert(header::LOCATION, location);
    }
    Ok(response)
}

async fn snapshot(
    State(shared): Shared_,
    path: IdPath,
    RawQuery(query): RawQuery,
) -> Result<Response, ApiError> {
    let id = session_id(path)?;
    let world = parse::world_flag(query.as_deref())?;
    command(&shared, &id, Op::Snapshot, world).await
}

/// A POST on a session: the id, `?world`, the body read within the limit
/// and made into a command by `op`, then the command's answer.
fn on_post(op: fn(&[u8]) -> Result<Op, ApiError>) -> MethodRouter<Arc<Shared>> {
    post(
        move |State(shared): Shared_,
              path: IdPath,
              RawQuery(query): RawQuery,
              headers: HeaderMap,
              body: Body| async move {
            let id = session_id(path)?;
            let world = parse::world_flag(query.as_deref())?;
            let bytes = body_bytes(&shared, &headers, body).await?;
            command(&shared, &id, op(&bytes)?, world).await
        },
    )
}

fn advice(bytes: &[u8]) -> Result<Op, ApiError> {
    parse::advice(bytes).map(Op::Advise)
}

fn explore(bytes: &[u8]) -> Result<Op, ApiError> {
    parse::explore(bytes).map(Op::Explore)
}

fn via_point(bytes: &[u8]) -> Result<Op, ApiError> {
    let (name, cell) = parse::via_point(bytes)?;
    Ok(Op::AddViaPoint { name, cell })
}

fn task(bytes: &[u8]) -> Result<Op, ApiError> {
    let (start, target) = parse::task(bytes)?;
    Ok(Op::SetTask { start, target })
}

async fn scenario(State(shared): Shared_, path: IdPath) -> Result<Response, ApiError> {
    let id = session_id(path)?;
    command(&shared, &id, Op::Scenario, false).await
}

async fn events(
    State(shared): Shared_,
    path: IdPath,
) -> Result<Sse<impl Stream<Item = Result<SseEvent, Infallible>>>, ApiError> {
    let id = session_id(path)?;
    // Subscribed before the response starts: a change made after the
    // client has the response headers is never missed.
    let receiver = shared.handle(&id)?.subscribe();
    let stream = BroadcastStream::new(receiver).filter_map(|event| {
        // A subscriber that lags behind skips to the newest events.
        let event = event.ok()?;
        Some(Ok(SseEvent::default().event(event.name).data(&*event.data)))
    });
    Ok(Sse::new(stream).keep_alive(KeepAlive::default()))
}

#[cfg(test)]
mod tests {
    use super::{ASSETS, file_name};

    /// Every file of `page/` is served, under its own name (`index.html` as
    /// `/`), and nothing else.
    #[test]
    fn every_page_file_is_embedded() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("page");
        let mut files: Vec<String> = std::fs::read_dir(&dir)
            .expect("page/")
            .map(|e| {
                e.expect("an entry")
                    .file_name()
                    .to_string_lossy()
                    .into_owned()
            })
            .map(|name| {
                if name == "index.html" {
                    "/".to_string()
                } else {
                    format!("/{name}")
                }
            })
            .collect();
        let mut served: Vec<String> = ASSETS.iter().map(|(p, _, _)| p.to_string()).collect();
        files.sort();
        served.sort();
        assert_eq!(files, served);
        for (path, text, kind) in ASSETS {
            let name = if *path == "/" {
                "index.html"
            } else {
                &path[1..]
            };
            let on_disk = std::fs::read_to_string(dir.join(name)).expect("the file");
            assert_eq!(*text, on_disk, "{path}");
            let js = path.ends_with(".js");
            assert_eq!(kind.starts_with("text/javascript"), js, "{path}: {kind}");
        }
    }

    #[test]
    fn file_names_are_safe() {
        assert_eq!(file_name("paper"), "paper");
        assert_eq!(file_name("a\"b\r\nc/../d"), "a_b__c_.._d");
        assert_eq!(file_name(".."), "session");
        assert_eq!(file_name(""), "session");
    }
}
