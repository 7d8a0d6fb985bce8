//! The server: its runtime and listener, and the state its handlers share.

use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

use axum::serve::ListenerExt;
use sculpt_session::Opening;
use std::sync::atomic::{AtomicUsize, Ordering};
use tokio::runtime::Runtime;

use tokio::sync::{OwnedSemaphorePermit, Semaphore, oneshot};

use crate::actor::{self, Command, Op, Opened, Output, Source};
use crate::config::{Initial, ServerConfig, derive_allowed_hosts};
use crate::error::{AdvisorError, ApiError};
use crate::registry::{Registry, SessionInfo, new_id};
use crate::{bundled, routes};

/// What the request handlers share.
pub(crate) struct Shared {
    registry: Mutex<Registry>,
    /// Slots for sessions being opened at once.
    openings: Arc<Semaphore>,
    /// Openings waiting for a slot now, and how many may.
    waiting: AtomicUsize,
    max_waiting: usize,
    queue_capacity: usize,
    /// The ceiling on an uploaded world's work.
    world_limits: sculpt_topo::WorkLimits,
    /// The largest body accepted.
    pub(crate) max_body_bytes: usize,
    /// The repository root (bundled scenarios).
    pub(crate) root: PathBuf,
    hosts: Vec<String>,
    origins: Vec<String>,
}

impl Shared {
    fn new(config: &ServerConfig, addr: SocketAddr) -> Shared {
        let hosts = derive_allowed_hosts(addr, &config.allowed_hosts);
        // A browser's Origin carries the port unless it is the scheme's
        // default: only the server's own port is accepted.
        let suffix = format!(":{}", addr.port());
        let origins = hosts
            .iter()
            .filter(|h| h.ends_with(&suffix) || addr.port() == 80)
            .map(|h| format!("http://{h}"))
            .collect();
        Shared {
            registry: Mutex::new(Registry::new(config.max_sessions)),
            openings: Arc::new(Semaphore::new(config.max_openings.max(1))),
            waiting: AtomicUsize::new(0),
            max_waiting: config.max_queued_openings,
            queue_capacity: config.queue_capacity,
            world_limits: sculpt_topo::WorkLimits {
                max_bytes: config.max_world_bytes,
            },
            max_body_bytes: config.max_body_bytes,
            root: config.root.clone(),
            hosts,
            origins,
        }
    }

    fn registry(&self) -> MutexGuard<'_, Registry> {
        // A panic while holding the lock leaves a consistent map: go on.
        self.registry.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Whether a Host header value (lower case) is accepted.
    pub(crate) fn host_allowed(&self, host: &str) -> bool {
        self.hosts.iter().any(|h| h == host)
    }

    /// Whether an Origin header value (lower case) is accepted.
    pub(crate) fn origin_allowed(&self, origin: &str) -> bool {
        self.origins.iter().any(|o| o == origin)
    }

    /// The open sessions.
    pub(crate) fn list(&self) -> Vec<SessionInfo> {
        self.registry().list()
    }

    /// A session's handle (404 `unknown_session` if there is none).
    pub(crate) fn handle(&self, id: &str) -> Result<actor::Handle, ApiError> {
        let short: String = id.chars().take(64).collect();
        self.registry()
            .get(id)
            .ok_or_else(|| ApiError::unknown_session(&short))
    }

    /// Sends a command and waits for its answer.
    pub(crate) async fn command(&self, id: &str, op: Op, world: bool) -> Result<Output, ApiError> {
        let (reply, answer) = oneshot::channel();
        self.handle(id)?.send(id, Command { op, world, reply })?;
        answer
            .await
            .map_err(|_| ApiError::internal("the session ended before answering"))?
    }

    /// A slot to open a session in: at once if one is free, else after the
    /// openings queued before (tokio's semaphore is fair); 503 `busy` with
    /// `Retry-After` when `max_queued_openings` are waiting already. A
    /// request whose client goes away leaves the queue.
    async fn slot(&self) -> Result<OwnedSemaphorePermit, ApiError> {
        if let Ok(permit) = self.openings.clone().try_acquire_owned() {
            return Ok(permit);
        }
        let _waiting = Waiting::join(&self.waiting, self.max_waiting)
            .ok_or_else(|| ApiError::busy("opening sessions"))?;
        self.openings
            .clone()
            .acquire_owned()
            .await
            .map_err(|_| ApiError::internal("the server is shutting down"))
    }

    /// Starts opening a session in `permit`'s slot: its id and the receiver
    /// of its opening.
    fn begin(
        &self,
        source: Source,
        permit: OwnedSemaphorePermit,
    ) -> Result<(String, oneshot::Receiver<Result<Opened, ApiError>>), ApiError> {
        let id = new_id();
        let ready = actor::spawn(&id, source, self.queue_capacity, self.world_limits, permit)?;
        Ok((id, ready))
    }

    /// Registers an opened session; its first snapshot (with the world).
    fn finish(
        &self,
        id: &str,
        opened: Result<Opened, oneshot::error::RecvError>,
    ) -> Result<String, ApiError> {
        let opened = opened.map_err(|_| ApiError::internal("the session failed while opening"))?;
        self.registry()
            .insert(id.to_string(), opened.handle, opened.name);
        Ok(opened.snapshot)
    }

    /// Opens a session (from a request): its id and first snapshot.
    pub(crate) async fn open(&self, source: Source) -> Result<(String, String), ApiError> {
        let permit = self.slot().await?;
        let (id, ready) = self.begin(source, permit)?;
        let opened = match ready.await {
            Ok(result) => Ok(result?),
            Err(e) => Err(e),
        };
        let snapshot = self.finish(&id, opened)?;
        Ok((id, snapshot))
    }

    /// Opens a session from outside the runtime (blocking): its id.
    fn open_blocking(&self, source: Source) -> Result<String, ApiError> {
        let permit = self
            .openings
            .clone()
            .try_acquire_owned()
            .map_err(|_| ApiError::busy("opening sessions"))?;
        let (id, ready) = self.begin(source, permit)?;
        let opened = match ready.blocking_recv() {
            Ok(result) => Ok(result?),
            Err(e) => Err(e),
        };
        self.finish(&id, opened)?;
        Ok(id)
    }
}

/// The advisor's HTTP server, running on threads of its own (a tokio
/// runtime inside), so that its owner stays synchronous. It stops on
/// [`Server::shutdown`] or when dropped.
pub struct Server {
    shared: Arc<Shared>,
    addr: SocketAddr,
    runtime: Option<Runtime>,
    stop: Option<oneshot::Sender<()>>,
    served: Option<tokio::task::JoinHandle<()>>,
    initial: Option<String>,
}

impl std::fmt::Debug for Server {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Server")
            .field("addr", &self.addr)
            .finish_non_exhaustive()
    }
}

impl Server {
    /// Binds `config.bind`, starts serving, and opens `config.initial` if
    /// given.
    ///
    /// # Errors
    /// [`AdvisorError::Bind`] when the address cannot be bound,
    /// [`AdvisorError::Start`] when the runtime cannot start, and the
    /// errors of [`Server::open_file`] or [`Server::open_bundled`] for the
    /// initial session.
    pub fn start(config: ServerConfig) -> Result<Server, AdvisorError> {
        let bind = config.bind;
        let std_listener = std::net::TcpListener::bind(bind)
            .map_err(|source| AdvisorError::Bind { addr: bind, source })?;
        std_listener
            .set_nonblocking(true)
            .map_err(AdvisorError::Start)?;
        let addr = std_listener.local_addr().map_err(AdvisorError::Start)?;
        let runtime = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .thread_name("sculpt-advisor")
            .enable_all()
            .build()
            .map_err(AdvisorError::Start)?;
        let listener = {
            let _entered = runtime.enter();
            tokio::net::TcpListener::from_std(std_listener).map_err(AdvisorError::Start)?
        };
        let shared = Arc::new(Shared::new(&config, addr));
        let app = routes::router(shared.clone());
        let (stop, stopped) = oneshot::channel::<()>();
        // TCP_NODELAY on every connection: without it a reply written in
        // more than one segment waits for the client's delayed ACK (Nagle's
        // algorithm), up to 40 ms on Linux, on every command.
        let listener = listener.tap_io(|tcp| {
            if let Err(e) = tcp.set_nodelay(true) {
                eprintln!("sculpt-advisor: cannot set TCP_NODELAY: {e}");
            }
        });
        let served = runtime.spawn(async move {
            let serve = axum::serve(listener, app).with_graceful_shutdown(async {
                drop(stopped.await);
            });
            if let Err(e) = serve.await {
                eprintln!("sculpt-advisor: the server stopped: {e}");
            }
        });
        let mut server = Server {
            shared,
            addr,
            runtime: Some(runtime),
            stop: Some(stop),
            served: Some(served),
            initial: None,
        };
        server.initial = match &config.initial {
            None => None,
            Some(Initial::File(path)) => Some(server.open_file(path)?),
            Some(Initial::Bundled(name)) => Some(server.open_bundled(name)?),
        };
        Ok(server)
    }

    /// The address it listens on (the port chosen when `bind` had port 0).
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// The page's URL, `http://ADDR/`.
    pub fn url(&self) -> String {
        format!("http://{}/", self.addr)
    }

    /// The page's URL showing session `id`: `http://ADDR/?session=ID`.
    pub fn session_url(&self, id: &str) -> String {
        format!("{}?session={id}", self.url())
    }

    /// The id of the session opened from [`ServerConfig::initial`].
    pub fn initial_session(&self) -> Option<&str> {
        self.initial.as_deref()
    }

    /// The Host header values it answers to.
    pub fn allowed_hosts(&self) -> &[String] {
        &self.shared.hosts
    }

    /// Opens a session on a server-side file (the command line's FILE): a
    /// scenario (`.ron`, loaded with [`sculpt_scenario::Scenario::load`],
    /// its timeline kept) or a map (`.yaml`, `.yml`, `.pgm`, `.txt`, a
    /// draft to lay via-points on). Returns the session's id.
    ///
    /// # Errors
    /// [`AdvisorError::UnknownFileKind`] for another extension,
    /// [`AdvisorError::Open`] when the file does not load or open.
    pub fn open_file(&self, path: &Path) -> Result<String, AdvisorError> {
        let extension = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        let source = match extension.as_str() {
            "ron" => Source::ScenarioFile {
                path: path.to_path_buf(),
                opening: Opening::KeepTimeline,
            },
            "yaml" | "yml" | "pgm" | "txt" => Source::MapFile(path.to_path_buf()),
            _ => {
                return Err(AdvisorError::UnknownFileKind {
                    path: path.to_path_buf(),
                });
            }
        };
        self.shared
            .open_blocking(source)
            .map_err(AdvisorError::Open)
    }

    /// Opens a session on a bundled scenario (one of [`crate::BUNDLED`]),
    /// fresh: its world and task, no advice yet. Returns the session's id.
    ///
    /// # Errors
    /// [`AdvisorError::Open`] for a name not in the list or a scenario that
    /// does not open.
    pub fn open_bundled(&self, name: &str) -> Result<String, AdvisorError> {
        let path = bundled::path(&self.shared.root, name).map_err(AdvisorError::Open)?;
        let source = Source::ScenarioFile {
            path,
            opening: Opening::Fresh,
        };
        self.shared
            .open_blocking(source)
            .map_err(AdvisorError::Open)
    }

    /// Serves until the process gets Ctrl-C (SIGINT), then shuts down.
    ///
    /// # Errors
    /// [`AdvisorError::Start`] when the signal cannot be listened for.
    pub fn serve_until_ctrl_c(mut self) -> Result<(), AdvisorError> {
        let waited = match &self.runtime {
            Some(runtime) => runtime.block_on(tokio::signal::ctrl_c()),
            None => return Err(AdvisorError::ShutDown),
        };
        self.stop_serving();
        waited.map_err(AdvisorError::Start)
    }

    /// Stops serving: open sessions are closed (their threads end once they
    /// have answered what they were sent), requests in flight get up to a
    /// second to finish.
    pub fn shutdown(mut self) {
        self.stop_serving();
    }

    fn stop_serving(&mut self) {
        self.shared.registry().clear();
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(runtime) = self.runtime.take() {
            if let Some(served) = self.served.take() {
                drop(runtime.block_on(async {
                    tokio::time::timeout(Duration::from_secs(1), served).await
                }));
            }
            runtime.shutdown_timeout(Duration::from_millis(200));
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.stop_serving();
    }
}

/// A place in the queue of openings, given back when dropped (the opening
/// got its slot, or its request was dropped).
struct Waiting<'a>(&'a AtomicUsize);

impl<'a> Waiting<'a> {
    /// Joins the queue, unless `max` are in it already.
    fn join(count: &'a AtomicUsize, max: usize) -> Option<Waiting<'a>> {
        count
            .fetch_update(Ordering::AcqRel, Ordering::Acquire, |n| {
                (n < max).then_some(n + 1)
            })
            .ok()
            .map(|_| Waiting(count))
    }
}

impl Drop for Waiting<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::AcqRel);
    }
}
