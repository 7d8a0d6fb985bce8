//! Sessions as actors: one thread per session owns its scenario (or draft)
//! and its [`Session`], takes commands from a bounded channel in the order
//! they were sent, replies over a oneshot, and publishes events.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::time::{Duration, Instant};

use axum::http::StatusCode;
use sculpt_scenario::Scenario;
use sculpt_session::{Draft, Opening, Recommendation, Session, SessionLimits, Snapshot, WorldView};
use sculpt_topo::WorkLimits;
use tokio::sync::{OwnedSemaphorePermit, broadcast, oneshot};

use crate::error::ApiError;

/// What a session is opened from. Paths here are the server's own (the
/// command line's FILE, the bundled scenarios), never a client's.
#[derive(Clone, Debug)]
pub(crate) enum Source {
    /// A scenario file.
    ScenarioFile {
        /// The file.
        path: PathBuf,
        /// Fresh or keeping its timeline.
        opening: Opening,
    },
    /// A scenario's text, uploaded.
    ScenarioText {
        /// The RON text.
        text: String,
        /// Fresh or keeping its timeline.
        opening: Opening,
    },
    /// A map file: a draft.
    MapFile(PathBuf),
    /// A text map, uploaded: a draft.
    MapText {
        /// Its name.
        name: String,
        /// `#` obstacle, `.` free.
        text: String,
    },
}

/// What a command asks of a session.
#[derive(Clone, Debug)]
pub(crate) enum Op {
    /// The current snapshot.
    Snapshot,
    /// A recommendation.
    Advise(Recommendation),
    /// Undo the last step.
    Undo,
    /// Redo the last step undone.
    Redo,
    /// Episodes of exploration.
    Explore(usize),
    /// A via-point added to a draft.
    AddViaPoint {
        /// Its name.
        name: String,
        /// Its global cell.
        cell: [usize; 2],
    },
    /// A draft's task: it becomes a learning session.
    SetTask {
        /// The start via-point.
        start: String,
        /// The target via-point.
        target: String,
    },
    /// The session as a scenario file.
    Scenario,
}

/// A session's answer.
#[derive(Debug)]
pub(crate) enum Output {
    /// A snapshot as JSON.
    Snapshot(String),
    /// The session as RON, with the scenario's name.
    Ron {
        /// The scenario's name.
        name: String,
        /// The RON text.
        text: String,
    },
}

impl Output {
    /// A snapshot's JSON (the RON text of a scenario answer).
    fn into_json(self) -> String {
        match self {
            Output::Snapshot(json) => json,
            Output::Ron { text, .. } => text,
        }
    }
}

/// The oneshot a command is answered on.
pub(crate) type ReplyTx = oneshot::Sender<Result<Output, ApiError>>;

/// One command.
pub(crate) struct Command {
    /// What to do.
    pub(crate) op: Op,
    /// Whether a snapshot in the answer carries the world.
    pub(crate) world: bool,
    /// Where the answer goes.
    pub(crate) reply: ReplyTx,
}

/// An event for the session's SSE subscribers: the event name and its
/// JSON data.
#[derive(Clone, Debug)]
pub(crate) struct Event {
    /// `snapshot` or `progress`.
    pub(crate) name: &'static str,
    /// JSON.
    pub(crate) data: Arc<str>,
}

/// How the rest of the server reaches a session's actor.
#[derive(Clone, Debug)]
pub(crate) struct Handle {
    commands: SyncSender<Command>,
    events: broadcast::Sender<Event>,
    revision: Arc<AtomicU64>,
    /// Set when the session is closed (evicted): its actor answers what is
    /// queued with `unknown_session` and ends.
    closed: Arc<AtomicBool>,
}

/// What an opened session's first answer holds.
#[derive(Debug)]
pub(crate) struct Opened {
    /// The handle.
    pub(crate) handle: Handle,
    /// Its name.
    pub(crate) name: String,
    /// The first snapshot, with the world, as JSON.
    pub(crate) snapshot: String,
}

impl Handle {
    /// Queues a command; `busy` when the queue is full, `unknown_session`
    /// when the actor has ended.
    pub(crate) fn send(&self, id: &str, command: Command) -> Result<(), ApiError> {
        self.commands.try_send(command).map_err(|e| match e {
            TrySendError::Full(_) => ApiError::busy(&format!("session {id:?}")),
            TrySendError::Disconnected(_) => ApiError::unknown_session(id),
        })
    }

    /// Closes the session: queued commands are refused, the actor ends.
    pub(crate) fn close(&self) {
        self.closed.store(true, Ordering::SeqCst);
    }

    /// A new subscriber to the session's events.
    pub(crate) fn subscribe(&self) -> broadcast::Receiver<Event> {
        self.events.subscribe()
    }

    /// The revision of the last change.
    pub(crate) fn revision(&self) -> u64 {
        self.revision.load(Ordering::Relaxed)
    }
}

/// Starts a session's thread and waits (without blocking a runtime thread:
/// the caller awaits the returned receiver) for it to open.
pub(crate) fn spawn(
    id: &str,
    source: Source,
    queue_capacity: usize,
    world_limits: WorkLimits,
    permit: OwnedSemaphorePermit,
) -> Result<oneshot::Receiver<Result<Opened, ApiError>>, ApiError> {
    let (commands, rx) = sync_channel(queue_capacity.max(1));
    let (events, _) = broadcast::channel(64);
    let revision = Arc::new(AtomicU64::new(0));
    let closed = Arc::new(AtomicBool::new(false));
    let handle = Handle {
        commands,
        events: events.clone(),
        revision: revision.clone(),
        closed: closed.clone(),
    };
    let (tx, ready_rx) = oneshot::channel();
    let ready_tx = ReadyTx {
        tx,
        _permit: permit,
    };
    let actor = Actor {
        rx,
        events,
        revision,
        closed,
        limits: SessionLimits::default(),
        world_limits,
        world_cache: std::cell::RefCell::new(None),
    };
    std::thread::Builder::new()
        .name(format!("sculpt-session-{id}"))
        .stack_size(16 << 20)
        .spawn(move || actor.run(source, handle, ready_tx))
        .map_err(|e| ApiError::internal(format!("cannot start a session thread: {e}")))?;
    Ok(ready_rx)
}

/// Where the opening is answered, holding the server's permit to open a
/// session until then.
pub(crate) struct ReadyTx {
    tx: oneshot::Sender<Result<Opened, ApiError>>,
    _permit: OwnedSemaphorePermit,
}

impl ReadyTx {
    /// Answers the opening and gives the permit back; `false` when nobody
    /// waits for the answer any more.
    fn send(self, result: Result<Opened, ApiError>) -> Result<(), ()> {
        self.tx.send(result).map_err(drop)
    }
}

/// The actor's state besides the session.
struct Actor {
    rx: Receiver<Command>,
    events: broadcast::Sender<Event>,
    revision: Arc<AtomicU64>,
    closed: Arc<AtomicBool>,
    limits: SessionLimits,
    /// The ceiling on an uploaded world's work.
    world_limits: WorkLimits,
    /// The world's JSON and the world revision it is of.
    world_cache: std::cell::RefCell<Option<(u64, Arc<str>)>>,
}

/// Serialises a snapshot (a failure is the server's bug), into a buffer
/// of the size of the last one, so that a large snapshot is not copied
/// again and again as its buffer grows.
fn json(snapshot: &Snapshot) -> Result<String, ApiError> {
    thread_local! {
        static LAST: std::cell::Cell<usize> = const { std::cell::Cell::new(4096) };
    }
    let mut buffer = Vec::with_capacity(LAST.get() + LAST.get() / 8);
    serde_json::to_writer(&mut buffer, snapshot)
        .map_err(|e| ApiError::internal(format!("cannot write the snapshot as JSON: {e}")))?;
    LAST.set(buffer.len());
    String::from_utf8(buffer)
        .map_err(|e| ApiError::internal(format!("the snapshot's JSON is not UTF-8: {e}")))
}

/// A scenario's refusal as a client error.
fn scenario_error(error: sculpt_scenario::ScenarioError) -> ApiError {
    ApiError::from(sculpt_session::SessionError::from(error))
}

/// What a panic says, if it says anything.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic".into())
}

impl Actor {
    /// The next command, unless the session was closed: then whatever is
    /// queued is refused and the loop ends.
    fn next(&self) -> Option<Command> {
        let command = self.rx.recv().ok()?;
        if !self.closed.load(Ordering::SeqCst) {
            return Some(command);
        }
        let refuse = |c: Command| drop(c.reply.send(Err(ApiError::closed())));
        refuse(command);
        while let Ok(c) = self.rx.try_recv() {
            refuse(c);
        }
        None
    }

    /// The thread: open, answer the opening, then serve commands until
    /// every handle is gone (the session was closed or the server stopped).
    fn run(self, source: Source, handle: Handle, ready: ReadyTx) {
        let opened = catch_unwind(AssertUnwindSafe(|| self.open(source, handle, ready)));
        if let Err(payload) = opened {
            // The opening's or a command's reply sender is gone with the
            // panic; its receiver sees a closed channel.
            eprintln!(
                "sculpt-advisor: a session thread failed: {}",
                panic_message(&*payload)
            );
        }
    }

    fn open(&self, source: Source, handle: Handle, ready: ReadyTx) {
        match source {
            Source::ScenarioFile { path, opening } => match Scenario::load(&path) {
                Ok(scenario) => self.serve_scenario(&scenario, opening, handle, ready),
                Err(e) => {
                    let _ = ready.send(Err(scenario_error(e)));
                }
            },
            Source::ScenarioText { text, opening } => {
                match Scenario::parse_uploaded_within(&text, "uploaded.ron", &self.world_limits) {
                    Ok(scenario) => self.serve_scenario(&scenario, opening, handle, ready),
                    Err(e) => {
                        let _ = ready.send(Err(scenario_error(e)));
                    }
                }
            }
            Source::MapFile(path) => {
                let name = path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "map".into());
                match Draft::from_map_file(&path) {
                    Ok(draft) => self.serve_draft(draft, name, handle, ready),
                    Err(e) => {
                        let _ = ready.send(Err(e.into()));
                    }
                }
            }
            Source::MapText { name, text } => {
                match Draft::from_map_text_within(&name, &text, &self.world_limits) {
                    Ok(draft) => self.serve_draft(draft, name, handle, ready),
                    Err(e) => {
                        let _ = ready.send(Err(e.into()));
                    }
                }
            }
        }
    }

    fn serve_scenario(
        &self,
        scenario: &Scenario,
        opening: Opening,
        handle: Handle,
        ready: ReadyTx,
    ) {
        let mut session = match Session::open(scenario, opening, &self.limits) {
            Ok(session) => session,
            Err(e) => {
                let _ = ready.send(Err(e.into()));
                return;
            }
        };
        self.revision.store(session.revision(), Ordering::Relaxed);
        let first = self
            .answer(
                session.snapshot(false),
                (session.world_view(), session.world_revision()),
                true,
                false,
            )
            .map(|output| Opened {
                handle,
                name: scenario.name().to_string(),
                snapshot: output.into_json(),
            });
        let failed = first.is_err();
        if ready.send(first).is_err() || failed {
            return;
        }
        self.session_loop(&mut session);
    }

    /// Serves commands to a learning session, in the order they arrive.
    fn session_loop(&self, session: &mut Session<'_>) {
        while let Some(Command { op, world, reply }) = self.next() {
            let before = session.revision();
            let outcome = catch_unwind(AssertUnwindSafe(|| self.apply(session, op)));
            let result = match outcome {
                Ok(result) => result,
                Err(payload) => {
                    // Its state may be half-changed: the session ends here.
                    drop(reply.send(Err(ApiError::internal(format!(
                        "the session failed: {}",
                        panic_message(&*payload)
                    )))));
                    return;
                }
            };
            let changed = session.revision() != before;
            let result = match result {
                Ok(None) => self.answer(
                    session.snapshot(false),
                    (session.world_view(), session.world_revision()),
                    world,
                    changed,
                ),
                Ok(Some(output)) => Ok(output),
                Err(e) => {
                    if changed {
                        drop(self.answer(
                            session.snapshot(false),
                            (session.world_view(), session.world_revision()),
                            false,
                            true,
                        ));
                    }
                    Err(e)
                }
            };
            drop(reply.send(result));
        }
    }

    /// One command to a learning session: `None` when its answer is the
    /// snapshot after it.
    fn apply(&self, session: &mut Session<'_>, op: Op) -> Result<Option<Output>, ApiError> {
        match op {
            Op::Snapshot => {}
            Op::Advise(advice) => session.advise(&advice)?,
            Op::Undo => session.undo()?,
            Op::Redo => session.redo()?,
            Op::Explore(episodes) => {
                let mut progress = Progress::new(&self.events);
                session.explore_with_routes(episodes, &mut |done, of, route| {
                    progress.tick(done, of, route)
                })?;
            }
            Op::AddViaPoint { .. } => return Err(ApiError::not_a_draft("adding a via-point")),
            Op::SetTask { .. } => return Err(ApiError::not_a_draft("choosing the task")),
            Op::Scenario => {
                return Ok(Some(Output::Ron {
                    name: session.scenario().name().to_string(),
                    text: session.to_ron()?,
                }));
            }
        }
        Ok(None)
    }

    /// The state after a command, serialised once: the snapshot without
    /// its world is the event stream's data (published when the state
    /// `changed`) and the reply; a reply that asks for the `world` gets the
    /// world's JSON appended (serialised once per world revision, and
    /// last in a snapshot's fields, so appending it is exact).
    fn answer(
        &self,
        snapshot: Snapshot,
        (world, world_revision): (&WorldView, u64),
        with_world: bool,
        changed: bool,
    ) -> Result<Output, ApiError> {
        debug_assert!(snapshot.world.is_none());
        let revision = snapshot.revision;
        let body: Arc<str> = json(&snapshot)?.into();
        if changed {
            self.publish(Arc::clone(&body), revision);
        }
        if !with_world {
            return Ok(Output::Snapshot(body.to_string()));
        }
        let world = self.world_json(world, world_revision)?;
        Ok(Output::Snapshot(append_world(&body, &world)))
    }

    /// The world's JSON, from the cache while its revision holds.
    fn world_json(&self, world: &WorldView, revision: u64) -> Result<Arc<str>, ApiError> {
        let mut cache = self.world_cache.borrow_mut();
        if let Some((r, json)) = &*cache
            && *r == revision
        {
            return Ok(Arc::clone(json));
        }
        let json: Arc<str> = serde_json::to_string(world)
            .map_err(|e| ApiError::internal(format!("cannot write the world as JSON: {e}")))?
            .into();
        *cache = Some((revision, Arc::clone(&json)));
        Ok(json)
    }

    /// Publishes a snapshot's JSON (without the world), if anyone listens.
    fn publish(&self, data: Arc<str>, revision: u64) {
        self.revision.store(revision, Ordering::Relaxed);
        if self.events.receiver_count() == 0 {
            return;
        }
        drop(self.events.send(Event {
            name: "snapshot",
            data,
        }));
    }

    /// Serves a draft until its task is chosen, then the learning session.
    fn serve_draft(&self, mut draft: Draft, name: String, handle: Handle, ready: ReadyTx) {
        self.revision.store(draft.revision(), Ordering::Relaxed);
        let first = self
            .answer(
                draft.snapshot(false),
                (draft.world_view(), draft.revision()),
                true,
                false,
            )
            .map(|output| Opened {
                handle,
                name: name.clone(),
                snapshot: output.into_json(),
            });
        let failed = first.is_err();
        if ready.send(first).is_err() || failed {
            return;
        }
        while let Some(Command { op, world, reply }) = self.next() {
            if let Op::SetTask { start, target } = &op {
                match self.promote(&draft, start, target) {
                    Ok(scenario) => match self.open_promoted(&scenario, &draft, world) {
                        Ok((mut session, output)) => {
                            drop(reply.send(Ok(output)));
                            return self.session_loop(&mut session);
                        }
                        Err(e) => drop(reply.send(Err(e))),
                    },
                    Err(e) => drop(reply.send(Err(e))),
                }
                continue;
            }
            let before = draft.revision();
            let outcome = catch_unwind(AssertUnwindSafe(|| draft_apply(&mut draft, op)));
            let Ok(result) = outcome else {
                drop(reply.send(Err(ApiError::internal("the draft failed"))));
                return;
            };
            let changed = draft.revision() != before;
            let result = result.and_then(|()| {
                self.answer(
                    draft.snapshot(false),
                    (draft.world_view(), draft.revision()),
                    world,
                    changed,
                )
            });
            drop(reply.send(result));
        }
    }

    /// The scenario a draft becomes with its task.
    /// Within the draft's own limits: a map the server's owner opened may
    /// be larger than an upload may.
    fn promote(&self, draft: &Draft, start: &str, target: &str) -> Result<Scenario, ApiError> {
        Ok(draft.scenario(start, target)?)
    }

    /// The learning session of a promoted draft, its revision after the
    /// draft's, and the answer to the command that promoted it.
    fn open_promoted<'s>(
        &self,
        scenario: &'s Scenario,
        draft: &Draft,
        world: bool,
    ) -> Result<(Session<'s>, Output), ApiError> {
        let mut session = Session::open(scenario, Opening::KeepTimeline, &self.limits)?;
        session.set_revision(draft.revision() + 1);
        // The world's revision moves on with the session's, so the cached
        // draft world is not taken for the promoted one.
        let output = self.answer(
            session.snapshot(false),
            (session.world_view(), session.world_revision()),
            world,
            true,
        )?;
        Ok((session, output))
    }
}

/// `snapshot` (a JSON object serialised without its world, which is its
/// last field) with `"world": WORLD` appended.
fn append_world(snapshot: &str, world: &str) -> String {
    let open = snapshot
        .strip_suffix('}')
        .expect("a snapshot serialises as a JSON object");
    let mut out = String::with_capacity(snapshot.len() + world.len() + 10);
    out.push_str(open);
    out.push_str(",\"world\":");
    out.push_str(world);
    out.push('}');
    out
}

/// One command to a draft (its task is handled by [`Actor::serve_draft`]).
fn draft_apply(draft: &mut Draft, op: Op) -> Result<(), ApiError> {
    let no_task = || ApiError::from(sculpt_session::SessionError::NoTask);
    match op {
        Op::Snapshot => Ok(()),
        Op::AddViaPoint { name, cell } => Ok(draft.add_via_point(&name, cell)?),
        Op::Advise(_) | Op::Undo | Op::Redo | Op::Explore(_) | Op::Scenario => Err(no_task()),
        Op::SetTask { .. } => Err(ApiError::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            crate::error::ServerCode::Internal,
            "a task reached the draft's edits",
        )),
    }
}

/// Exploration progress, sent at most every 50 ms (and at the end).
struct Progress<'a> {
    events: &'a broadcast::Sender<Event>,
    last: Option<Instant>,
}

impl<'a> Progress<'a> {
    const EVERY: Duration = Duration::from_millis(50);

    fn new(events: &'a broadcast::Sender<Event>) -> Progress<'a> {
        Progress { events, last: None }
    }

    /// Sends `done` of `of` and the route after the chunk just explored
    /// (the page draws it as P is learnt).
    fn tick(&mut self, done: usize, of: usize, route: Option<&sculpt_session::Route>) {
        let due = self.last.is_none_or(|t| t.elapsed() >= Self::EVERY);
        if !(due || done >= of) || self.events.receiver_count() == 0 {
            return;
        }
        self.last = Some(Instant::now());
        let data = serde_json::json!({"what": "explore", "done": done, "of": of, "route": route})
            .to_string();
        drop(self.events.send(Event {
            name: "progress",
            data: data.into(),
        }));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_queue_is_busy_and_a_gone_actor_unknown() {
        let (commands, rx) = sync_channel(1);
        let (events, _) = broadcast::channel(4);
        let handle = Handle {
            commands,
            events,
            revision: Arc::new(AtomicU64::new(0)),
            closed: Arc::new(AtomicBool::new(false)),
        };
        let command = || Command {
            op: Op::Snapshot,
            world: false,
            reply: oneshot::channel().0,
        };
        assert!(handle.send("s", command()).is_ok());
        let busy = handle.send("s", command()).unwrap_err();
        assert_eq!((busy.status.as_u16(), busy.code.as_str()), (503, "busy"));
        drop(rx);
        let gone = handle.send("s", command()).unwrap_err();
        assert_eq!(
            (gone.status.as_u16(), gone.code.as_str()),
            (404, "unknown_session")
        );
    }

    #[test]
    fn a_closed_session_refuses_what_it_has_queued() {
        let (commands, rx) = sync_channel(4);
        let (events, _) = broadcast::channel(4);
        let closed = Arc::new(AtomicBool::new(false));
        let actor = Actor {
            rx,
            events,
            revision: Arc::new(AtomicU64::new(0)),
            closed: closed.clone(),
            limits: SessionLimits::default(),
            world_limits: WorkLimits::DEFAULT,
            world_cache: std::cell::RefCell::new(None),
        };
        let mut replies = Vec::new();
        for _ in 0..3 {
            let (reply, answer) = oneshot::channel();
            commands
                .try_send(Command {
                    op: Op::Undo,
                    world: false,
                    reply,
                })
                .unwrap();
            replies.push(answer);
        }
        // Open: the first command is handed over.
        assert!(actor.next().is_some());
        closed.store(true, Ordering::SeqCst);
        // Closed: the rest are refused, and the loop ends.
        assert!(actor.next().is_none());
        for mut answer in replies.into_iter().skip(1) {
            let refused = answer.try_recv().unwrap().unwrap_err();
            assert_eq!(
                (refused.status.as_u16(), refused.code.as_str()),
                (404, "unknown_session")
            );
        }
    }

    #[test]
    fn progress_is_throttled_but_the_end_is_sent() {
        let (events, mut rx) = broadcast::channel(1024);
        let mut progress = Progress::new(&events);
        for done in 1..=1000 {
            progress.tick(done, 1000, None);
        }
        let mut seen = Vec::new();
        while let Ok(event) = rx.try_recv() {
            seen.push(event.data.to_string());
        }
        assert!(seen.len() < 10, "{seen:?}");
        assert_eq!(
            seen.last().map(String::as_str),
            Some(r#"{"done":1000,"of":1000,"route":null,"what":"explore"}"#)
        );
    }

    /// The reply with the world is byte for byte the snapshot serialised
    /// with it: the world is the last field, so appending it is exact.
    #[test]
    fn appending_the_world_is_serialising_it() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/paper.ron");
        let scenario = Scenario::load(path).unwrap();
        let session = Session::open(&scenario, Opening::Fresh, &SessionLimits::default()).unwrap();
        let whole = serde_json::to_string(&session.snapshot(true)).unwrap();
        let without = serde_json::to_string(&session.snapshot(false)).unwrap();
        let world = serde_json::to_string(session.world_view()).unwrap();
        assert_eq!(append_world(&without, &world), whole);
        let draft = Draft::from_map_text("lab", &".".repeat(60)).unwrap();
        let whole = serde_json::to_string(&draft.snapshot(true)).unwrap();
        let without = serde_json::to_string(&draft.snapshot(false)).unwrap();
        let world = serde_json::to_string(draft.world_view()).unwrap();
        assert_eq!(append_world(&without, &world), whole);
    }
}
