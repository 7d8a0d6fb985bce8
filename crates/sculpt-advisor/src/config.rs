//! The server's configuration, and the Host names it answers to.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::path::PathBuf;

/// The session a server opens when it starts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Initial {
    /// A server-side file: a scenario (`.ron`, its timeline kept) or a map
    /// (`.yaml`, `.yml`, `.pgm`, `.txt`, a draft without a task).
    File(PathBuf),
    /// A bundled scenario by name (`paper`, …), opened fresh.
    Bundled(String),
}

/// How a [`crate::Server`] runs.
#[derive(Clone, Debug)]
pub struct ServerConfig {
    /// Where to listen. By default `127.0.0.1:0` (a free port, for tests);
    /// `cargo xtask advise` uses `127.0.0.1:8765`.
    pub bind: SocketAddr,
    /// Sessions kept at once. By default 32; opening one more closes the
    /// least recently used.
    pub max_sessions: usize,
    /// Sessions being opened at once (each loads a world on its own
    /// thread). By default 4; more openings wait in a queue of
    /// `max_queued_openings`.
    pub max_openings: usize,
    /// Openings that wait for one of the `max_openings` slots, first come
    /// first served. By default 64; an opening past them is refused with
    /// 503 `busy` and a `Retry-After` header.
    pub max_queued_openings: usize,
    /// Requests one session queues. By default 64; one more is refused with
    /// 503 `busy`.
    pub queue_capacity: usize,
    /// The most work one uploaded scenario's or map's world may take, in
    /// bytes of the scenario layer's estimate. By default 512 MiB, so that
    /// `max_sessions` worlds fit in 16 GiB; an upload above it is refused
    /// (422), as is an uploaded `max_memory_gb` above it.
    pub max_world_bytes: u64,
    /// The largest request body accepted, in bytes. By default 4 MiB; a
    /// larger one is refused with 413 `too_large`.
    pub max_body_bytes: usize,
    /// Host names accepted besides the derived ones (`localhost`,
    /// `127.0.0.1`, `[::1]` and the bound address, each with and without
    /// the port): e.g. a machine's name when binding elsewhere than
    /// loopback. By default none.
    pub allowed_hosts: Vec<String>,
    /// The repository root, where the bundled scenarios are
    /// (`scenarios/NAME.ron`). By default the root this crate was built in.
    pub root: PathBuf,
    /// A session to open at start, by default none.
    pub initial: Option<Initial>,
}

impl Default for ServerConfig {
    fn default() -> ServerConfig {
        ServerConfig {
            bind: SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), 0),
            max_sessions: 32,
            max_openings: 4,
            max_queued_openings: 64,
            queue_capacity: 64,
            max_body_bytes: 4 << 20,
            max_world_bytes: 512 << 20,
            allowed_hosts: Vec::new(),
            root: default_root(),
            initial: None,
        }
    }
}

/// The repository this crate was built in: `crates/sculpt-advisor/../..`.
pub fn default_root() -> PathBuf {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    manifest
        .parent()
        .and_then(|p| p.parent())
        .map(PathBuf::from)
        .unwrap_or(manifest)
}

/// The Host header values accepted for a server bound at `addr`: the
/// loopback names, the bound host and `extra`, each bare and with `:port`,
/// lower case.
pub fn derive_allowed_hosts(addr: SocketAddr, extra: &[String]) -> Vec<String> {
    let bound = match addr.ip() {
        IpAddr::V4(ip) => ip.to_string(),
        IpAddr::V6(ip) => format!("[{ip}]"),
    };
    let mut names: Vec<String> = ["localhost", "127.0.0.1", "[::1]"]
        .into_iter()
        .map(String::from)
        .chain(std::iter::once(bound))
        .chain(extra.iter().map(|h| h.trim().to_ascii_lowercase()))
        .filter(|h| !h.is_empty())
        .collect();
    names.dedup();
    let port = addr.port();
    let mut hosts = Vec::with_capacity(names.len() * 2);
    for name in names {
        let with_port = format!("{name}:{port}");
        for host in [name, with_port] {
            if !hosts.contains(&host) {
                hosts.push(host);
            }
        }
    }
    hosts
}

/// Whether the address is a loopback one (`127.0.0.0/8`, `::1`).
pub fn is_loopback(addr: SocketAddr) -> bool {
    addr.ip().is_loopback()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hosts_are_derived_with_and_without_the_port() {
        let addr: SocketAddr = "127.0.0.1:8765".parse().unwrap();
        let hosts = derive_allowed_hosts(addr, &["Lab.Local".into()]);
        for h in [
            "localhost",
            "localhost:8765",
            "127.0.0.1",
            "127.0.0.1:8765",
            "[::1]",
            "[::1]:8765",
            "lab.local",
            "lab.local:8765",
        ] {
            assert!(hosts.iter().any(|x| x == h), "{h} in {hosts:?}");
        }
        assert_eq!(hosts.len(), 8, "no duplicates: {hosts:?}");
        let v6: SocketAddr = "[::1]:9".parse().unwrap();
        assert!(derive_allowed_hosts(v6, &[]).contains(&"[::1]:9".to_string()));
        let any: SocketAddr = "0.0.0.0:80".parse().unwrap();
        assert!(derive_allowed_hosts(any, &[]).contains(&"0.0.0.0:80".to_string()));
        assert!(!is_loopback(any));
        assert!(is_loopback(addr));
    }
}
