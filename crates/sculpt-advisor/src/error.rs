//! The errors: [`AdvisorError`] for the server's own API (start, open), and
//! [`ApiError`], the JSON error every refused request gets.

use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use schemars::JsonSchema;
use sculpt_session::{ErrorCode as SessionCode, SessionError};
use serde::Serialize;

/// Why the server did not start, or did not open a session for its owner.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AdvisorError {
    /// The address could not be bound (in use, not local, no permission).
    #[error("cannot listen on {addr}: {source}")]
    Bind {
        /// The address asked for.
        addr: std::net::SocketAddr,
        /// What the system said.
        source: std::io::Error,
    },
    /// The runtime or a session thread could not be started.
    #[error("cannot start the server: {0}")]
    Start(#[source] std::io::Error),
    /// A file of a kind the advisor does not open.
    #[error(
        "{path}: cannot open a file of this kind: expected a scenario (.ron) or a map (.yaml, .yml, .pgm, .txt)"
    )]
    UnknownFileKind {
        /// The file.
        path: std::path::PathBuf,
    },
    /// A session could not be opened; `error` says why, as a client would
    /// be told.
    #[error("{0}")]
    Open(ApiError),
    /// The server has shut down.
    #[error("the server has shut down")]
    ShutDown,
}

/// A refused request: the HTTP status and the JSON body
/// `{"error": {"code", "message", "hint"}}`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ApiError {
    /// The HTTP status (4xx; 503 when busy).
    pub status: StatusCode,
    /// A stable machine-readable name, e.g. `unknown_via_point`.
    pub code: ErrorCode,
    /// What is wrong, in words.
    pub message: String,
    /// What would be accepted, if there is something to say.
    pub hint: Option<String>,
}

impl std::fmt::Display for ApiError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ({}): {}",
            self.status.as_u16(),
            self.code,
            self.message
        )?;
        if let Some(hint) = &self.hint {
            write!(f, " (hint: {hint})")?;
        }
        Ok(())
    }
}

impl std::error::Error for ApiError {}

/// The JSON body of every error response.
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct ErrorBody {
    /// The error.
    pub error: ErrorDetail,
}

/// The `error` of an [`ErrorBody`].
#[derive(Clone, Debug, Serialize, JsonSchema)]
pub struct ErrorDetail {
    /// A stable machine-readable name: one of the server's own
    /// ([`ServerCode`]) or a session's ([`sculpt_session::ErrorCode`]).
    pub code: ErrorCode,
    /// What is wrong, in words.
    pub message: String,
    /// What would be accepted, or `null`.
    pub hint: Option<String>,
}

/// The stable name of an API error: the server's own, or a session's.
/// Serialised as the name alone (`"busy"`, `"unknown_via_point"`); the API
/// schema lists every one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum ErrorCode {
    /// Refused by the server before reaching a session.
    Server(ServerCode),
    /// Refused by the session.
    Session(SessionCode),
}

/// The server's own error names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ServerCode {
    /// 400: malformed JSON or a body of the wrong shape.
    BadRequest,
    /// 403: a `Host` the server does not answer to.
    ForbiddenHost,
    /// 403: a request from another origin.
    ForbiddenOrigin,
    /// 404: no such path.
    NotFound,
    /// 404: no such session (or it was closed).
    UnknownSession,
    /// 405: the method is not allowed on the path.
    MethodNotAllowed,
    /// 413: the body is too large.
    TooLarge,
    /// 503: too many requests waiting (with `Retry-After`).
    Busy,
    /// 409: a draft's edit on a learning session.
    NotADraft,
    /// 422: a bundled scenario name not in the list.
    UnknownScenario,
    /// 500: a bug of the server.
    Internal,
}

impl ServerCode {
    /// Every server code.
    pub const ALL: [ServerCode; 11] = [
        ServerCode::BadRequest,
        ServerCode::ForbiddenHost,
        ServerCode::ForbiddenOrigin,
        ServerCode::NotFound,
        ServerCode::UnknownSession,
        ServerCode::MethodNotAllowed,
        ServerCode::TooLarge,
        ServerCode::Busy,
        ServerCode::NotADraft,
        ServerCode::UnknownScenario,
        ServerCode::Internal,
    ];

    /// The stable name, e.g. `busy`.
    pub fn as_str(self) -> &'static str {
        match self {
            ServerCode::BadRequest => "bad_request",
            ServerCode::ForbiddenHost => "forbidden_host",
            ServerCode::ForbiddenOrigin => "forbidden_origin",
            ServerCode::NotFound => "not_found",
            ServerCode::UnknownSession => "unknown_session",
            ServerCode::MethodNotAllowed => "method_not_allowed",
            ServerCode::TooLarge => "too_large",
            ServerCode::Busy => "busy",
            ServerCode::NotADraft => "not_a_draft",
            ServerCode::UnknownScenario => "unknown_scenario",
            ServerCode::Internal => "internal",
        }
    }
}

impl ErrorCode {
    /// The stable name, e.g. `busy` or `unknown_via_point`.
    pub fn as_str(self) -> &'static str {
        match self {
            ErrorCode::Server(c) => c.as_str(),
            ErrorCode::Session(c) => c.as_str(),
        }
    }
}

impl std::fmt::Display for ErrorCode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl PartialEq<&str> for ErrorCode {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

impl ApiError {
    /// An error of the server's own, with no hint.
    pub fn new(status: StatusCode, code: ServerCode, message: impl Into<String>) -> ApiError {
        ApiError {
            status,
            code: ErrorCode::Server(code),
            message: message.into(),
            hint: None,
        }
    }

    /// The same error with a hint.
    pub fn with_hint(mut self, hint: impl Into<String>) -> ApiError {
        self.hint = Some(hint.into());
        self
    }

    /// 400 `bad_request`: malformed JSON or a body of the wrong shape.
    pub fn bad_request(message: impl Into<String>) -> ApiError {
        ApiError::new(StatusCode::BAD_REQUEST, ServerCode::BadRequest, message)
    }

    /// 404 `unknown_session`.
    pub fn unknown_session(id: &str) -> ApiError {
        ApiError::new(
            StatusCode::NOT_FOUND,
            ServerCode::UnknownSession,
            format!(
                "there is no session {id:?} (it may have been closed to make room for newer ones)"
            ),
        )
        .with_hint("GET /api/sessions lists the open sessions; POST /api/sessions opens one")
    }

    /// 404 `unknown_session`, for a request queued to a session that was
    /// closed before it ran.
    pub fn closed() -> ApiError {
        ApiError::new(
            StatusCode::NOT_FOUND,
            ServerCode::UnknownSession,
            "the session was closed to make room for newer ones before this request ran",
        )
        .with_hint("GET /api/sessions lists the open sessions; POST /api/sessions opens one")
    }

    /// 503 `busy`, answered with `Retry-After: 1`
    /// ([`ApiError::RETRY_AFTER_SECONDS`]).
    pub fn busy(what: &str) -> ApiError {
        ApiError::new(
            StatusCode::SERVICE_UNAVAILABLE,
            ServerCode::Busy,
            format!("{what} is busy: too many requests are waiting"),
        )
        .with_hint("retry in a moment")
    }

    /// 409 `not_a_draft`: an edit of the world on a session that already
    /// has a task.
    pub fn not_a_draft(what: &str) -> ApiError {
        ApiError::new(
            StatusCode::CONFLICT,
            ServerCode::NotADraft,
            format!(
                "{what} is only possible on a session opened on a map, before its task is chosen"
            ),
        )
    }

    /// 500 `internal`: a bug of the server (a session thread that failed).
    pub fn internal(message: impl Into<String>) -> ApiError {
        ApiError::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            ServerCode::Internal,
            message,
        )
    }

    /// The body, as serialised.
    pub fn body(&self) -> ErrorBody {
        ErrorBody {
            error: ErrorDetail {
                code: self.code,
                message: self.message.clone(),
                hint: self.hint.clone(),
            },
        }
    }
}

/// The status of a session's refusal: 409 when the session's state is in
/// the way (nothing to undo or redo, a full timeline, no task yet, nothing
/// to explore), 422 otherwise (the request names something that does not
/// work: an unknown via-point, a pair that is not applicable, …).
pub fn session_status(error: &SessionError) -> StatusCode {
    if error.code().is_conflict() {
        StatusCode::CONFLICT
    } else {
        StatusCode::UNPROCESSABLE_ENTITY
    }
}

impl From<SessionError> for ApiError {
    fn from(error: SessionError) -> ApiError {
        ApiError {
            status: session_status(&error),
            code: ErrorCode::Session(error.code()),
            message: error.to_string(),
            hint: error.hint(),
        }
    }
}

impl ApiError {
    /// The `Retry-After` of every 503 response, in seconds.
    pub const RETRY_AFTER_SECONDS: u32 = 1;
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let retry = self.status == StatusCode::SERVICE_UNAVAILABLE;
        let mut response = (self.status, axum::Json(self.body())).into_response();
        if retry {
            response.headers_mut().insert(
                axum::http::header::RETRY_AFTER,
                axum::http::HeaderValue::from(ApiError::RETRY_AFTER_SECONDS),
            );
        }
        crate::routes::no_store(&mut response);
        response
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every code serialises as its name, and docs/advisor.md's table of
    /// errors names every one.
    #[test]
    fn codes_serialise_as_their_names_and_are_documented() {
        let doc = include_str!("../../../docs/advisor.md");
        let all = ServerCode::ALL
            .map(ErrorCode::Server)
            .into_iter()
            .chain(SessionCode::ALL.map(ErrorCode::Session));
        for code in all {
            let json = serde_json::to_value(code).unwrap();
            assert_eq!(json, serde_json::json!(code.as_str()));
            assert!(
                doc.contains(&format!("`{}`", code.as_str())),
                "{code} is not in docs/advisor.md"
            );
        }
    }
}
