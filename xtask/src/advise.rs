//! `cargo xtask advise [FILE] [--bind ADDR] [--port N]`: the browser
//! advisor (`sculpt-advisor`), serving until Ctrl-C.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};

use sculpt_advisor::{Server, ServerConfig, is_loopback};

use crate::check::project_root;
use crate::{Failure, flags, say};

/// The port when none is given.
const DEFAULT_PORT: u16 = 8765;

impl flags::Advise {
    pub(crate) fn run(self) -> Result<(), Failure> {
        let bind = bind_address(self.bind.as_deref(), self.port)?;
        if !is_loopback(bind) {
            eprintln!(
                "WARNING: listening on {bind}, which is not a loopback address: anyone who can reach \
                 it can open sessions and give advice (the advisor has no authentication). Requests \
                 must name {} in their Host header.",
                bind.ip()
            );
        }
        let server = Server::start(ServerConfig {
            bind,
            root: project_root(),
            ..ServerConfig::default()
        })
        .map_err(Failure::input)?;
        let id = match &self.file {
            Some(file) => server.open_file(file),
            None => server.open_bundled("paper"),
        }
        .map_err(Failure::input)?;
        say!("{}", server.session_url(&id));
        eprintln!("sculpt advisor at {} (Ctrl-C stops it)", server.url());
        server.serve_until_ctrl_c().map_err(Failure::input)
    }
}

/// `--bind` (an address, with or without a port) and `--port` as one
/// socket address: 127.0.0.1:8765 by default; `--port` wins over a port in
/// `--bind`.
fn bind_address(bind: Option<&str>, port: Option<u16>) -> Result<SocketAddr, Failure> {
    let mut addr = match bind {
        None => SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), DEFAULT_PORT),
        Some(text) => text
            .parse::<SocketAddr>()
            .or_else(|_| {
                let ip = text.trim_start_matches('[').trim_end_matches(']');
                ip.parse::<IpAddr>().map(|ip| SocketAddr::new(ip, DEFAULT_PORT))
            })
            .map_err(|_| {
                Failure::input(anyhow::anyhow!(
                    "--bind {text:?}: expected an IP address, optionally with a port, e.g. --bind 127.0.0.1 or --bind 127.0.0.1:9000"
                ))
            })?,
    };
    if let Some(port) = port {
        addr.set_port(port);
    }
    Ok(addr)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bind_addresses() {
        let at = |b: Option<&str>, p: Option<u16>| bind_address(b, p).ok().map(|a| a.to_string());
        assert_eq!(at(None, None).as_deref(), Some("127.0.0.1:8765"));
        assert_eq!(at(None, Some(0)).as_deref(), Some("127.0.0.1:0"));
        assert_eq!(at(Some("0.0.0.0"), None).as_deref(), Some("0.0.0.0:8765"));
        assert_eq!(
            at(Some("127.0.0.1:9000"), None).as_deref(),
            Some("127.0.0.1:9000")
        );
        assert_eq!(
            at(Some("127.0.0.1:9000"), Some(9001)).as_deref(),
            Some("127.0.0.1:9001")
        );
        assert_eq!(at(Some("::1"), None).as_deref(), Some("[::1]:8765"));
        assert_eq!(at(Some("[::1]"), None).as_deref(), Some("[::1]:8765"));
        assert!(at(Some("localhost"), None).is_none());
    }
}
