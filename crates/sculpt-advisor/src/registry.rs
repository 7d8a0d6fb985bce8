//! The open sessions, by id, with least-recently-used eviction.

use std::collections::HashMap;
use std::hash::{BuildHasher, Hasher};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::Serialize;

use crate::actor::Handle;

/// One open session, as `GET /api/sessions` lists it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub(crate) struct SessionInfo {
    /// Its id.
    pub(crate) id: String,
    /// Its scenario's (or map's) name.
    pub(crate) name: String,
    /// Its revision.
    pub(crate) revision: u64,
}

struct Entry {
    handle: Handle,
    name: String,
    created: u64,
    used: u64,
}

/// The sessions, at most `max` of them.
pub(crate) struct Registry {
    sessions: HashMap<String, Entry>,
    clock: u64,
    max: usize,
}

impl Registry {
    /// An empty registry keeping at most `max` sessions (at least one).
    pub(crate) fn new(max: usize) -> Registry {
        Registry {
            sessions: HashMap::new(),
            clock: 0,
            max: max.max(1),
        }
    }

    fn tick(&mut self) -> u64 {
        self.clock += 1;
        self.clock
    }

    /// The session's handle, marking it used.
    pub(crate) fn get(&mut self, id: &str) -> Option<Handle> {
        let now = self.tick();
        let entry = self.sessions.get_mut(id)?;
        entry.used = now;
        Some(entry.handle.clone())
    }

    /// Adds a session; returns the ids of the sessions closed to make room
    /// (the least recently used). Their actors end after the command they
    /// are running; what they have queued is refused.
    pub(crate) fn insert(&mut self, id: String, handle: Handle, name: String) -> Vec<String> {
        let mut evicted = Vec::new();
        while self.sessions.len() >= self.max {
            let oldest = self
                .sessions
                .iter()
                .min_by_key(|(_, e)| e.used)
                .map(|(id, _)| id.clone());
            let Some(oldest) = oldest else { break };
            if let Some(entry) = self.sessions.remove(&oldest) {
                // Its queued commands are answered `unknown_session`, not
                // run: an evicted session stops working at once.
                entry.handle.close();
            }
            evicted.push(oldest);
        }
        let now = self.tick();
        self.sessions.insert(
            id,
            Entry {
                handle,
                name,
                created: now,
                used: now,
            },
        );
        evicted
    }

    /// The sessions, oldest first.
    pub(crate) fn list(&self) -> Vec<SessionInfo> {
        let mut entries: Vec<(&String, &Entry)> = self.sessions.iter().collect();
        entries.sort_by_key(|(_, e)| e.created);
        entries
            .into_iter()
            .map(|(id, e)| SessionInfo {
                id: id.clone(),
                name: e.name.clone(),
                revision: e.handle.revision(),
            })
            .collect()
    }

    /// Closes every session.
    pub(crate) fn clear(&mut self) {
        self.sessions.clear();
    }
}

/// A new session id: 16 hex digits, from std's randomly keyed hasher and a
/// counter (unpredictable enough for a local tool; not a secret).
pub(crate) fn new_id() -> String {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let mut hasher = std::collections::hash_map::RandomState::new().build_hasher();
    hasher.write_u64(COUNTER.fetch_add(1, Ordering::Relaxed));
    hasher.write_u128(
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0),
    );
    format!("{:016x}", hasher.finish())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_differ() {
        let ids: std::collections::HashSet<String> = (0..1000).map(|_| new_id()).collect();
        assert_eq!(ids.len(), 1000);
        assert!(ids.iter().all(|id| id.len() == 16));
    }
}
