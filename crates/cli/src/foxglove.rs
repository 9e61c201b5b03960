//! `--foxglove [ADDR]`: the live view served over the Foxglove WebSocket
//! protocol while the run happens, paced on the wall clock.

use anyhow::{Context, Result};
use clap::Args;
use mobipick::{Mobipick, Scenario, State};
use mobipick_foxglove::{LiveServer, LiveSettings, Message, ReportFeed, Truth};
use rae::RunReport;
use rae_cli::exit::BadInput;
use rae_cli::flags;

/// The live view's flags.
#[derive(Args, Clone)]
pub struct FoxgloveArgs {
    /// Serve the run live to Foxglove (its WebSocket protocol) on ADDR
    /// (HOST:PORT, default 127.0.0.1:8765) while it happens.
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "127.0.0.1:8765")]
    foxglove: Option<String>,
    /// With --foxglove: simulated seconds per wall-clock second.
    #[arg(long, default_value_t = 10.0, requires = "foxglove")]
    speed: f64,
    /// With --foxglove: hold the start until a client connects.
    #[arg(long, requires = "foxglove")]
    wait_client: bool,
}

/// HOST:PORT, checked.
fn address(addr: &str) -> Result<(String, u16), BadInput> {
    let bad = || BadInput(format!("--foxglove {addr:?}: expected HOST:PORT, e.g. 127.0.0.1:8765"));
    let (host, port) = addr.rsplit_once(':').ok_or_else(bad)?;
    let port: u16 = port.parse().map_err(|_| bad())?;
    let host = host.trim_start_matches('[').trim_end_matches(']');
    if host.is_empty() {
        return Err(bad());
    }
    Ok((host.to_string(), port))
}

/// A warning when `host` is not a loopback address: the live view has no
/// access control, so anyone who can reach the address can watch the lab.
fn exposure(host: &str) -> Option<String> {
    let loopback = host.eq_ignore_ascii_case("localhost")
        || host.parse::<std::net::IpAddr>().is_ok_and(|ip| ip.is_loopback());
    (!loopback).then(|| {
        format!(
            "rae: warning: --foxglove {host} is not a loopback address: the live view has no access control, and anyone who can reach {host} can watch this run (use 127.0.0.1 unless that is meant)"
        )
    })
}

impl FoxgloveArgs {
    /// Whether the live view is asked for.
    pub fn any(&self) -> bool {
        self.foxglove.is_some()
    }

    /// Check the flags before anything runs (the scenario is not read yet).
    pub fn check(&self) -> Result<(), BadInput> {
        if let Some(addr) = &self.foxglove {
            flags::check("--speed", self.speed)?;
            address(addr)?;
        }
        Ok(())
    }
}

/// A live view being served.
pub struct Live {
    server: LiveServer,
    watch: ReportFeed,
    buf: Vec<Message>,
}

impl Live {
    /// Start serving if asked; prints where to connect (on standard error:
    /// standard output may carry JSON).
    pub fn start(args: &FoxgloveArgs, sc: &Scenario) -> Result<Option<Live>> {
        let Some(addr) = &args.foxglove else { return Ok(None) };
        args.check()?;
        let (host, port) = address(addr)?;
        if let Some(warning) = exposure(&host) {
            eprintln!("{warning}");
        }
        let settings = LiveSettings { host, port, speed: args.speed };
        let server = LiveServer::start(&settings).context("starting the live view")?;
        eprintln!(
            "Foxglove: open a connection to ws://{}:{} (Foxglove WebSocket), {} simulated s per s",
            settings.host,
            server.port(),
            args.speed
        );
        if args.wait_client {
            eprintln!("waiting for a client to connect ...");
            server.wait_for_client(None);
        }
        Ok(Some(Live { server, watch: ReportFeed::new(sc), buf: Vec::new() }))
    }

    /// Show what is new: paced to simulated time `now`.
    pub fn observe(
        &mut self,
        report: &RunReport<Mobipick>,
        state: &State,
        now: f64,
        utility: f64,
        truth: Option<&Truth>,
    ) {
        self.buf.clear();
        self.watch.update(report, state, now, utility, truth, &mut self.buf);
        self.server.pace(now);
        self.server.send(&self.buf);
    }

    /// Stop serving.
    pub fn stop(self) {
        self.server.stop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn addresses() {
        assert_eq!(address("127.0.0.1:8765").unwrap(), ("127.0.0.1".into(), 8765));
        assert_eq!(address("[::1]:9000").unwrap(), ("::1".into(), 9000));
        assert!(address("8765").is_err());
        assert!(address(":8765").is_err());
        assert!(address("localhost:99999").is_err());
    }

    #[test]
    fn only_loopback_addresses_pass_without_a_warning() {
        for host in ["127.0.0.1", "127.8.9.10", "::1", "localhost", "LOCALHOST"] {
            assert_eq!(exposure(host), None, "{host}");
        }
        for host in ["0.0.0.0", "::", "192.0.2.7", "lab-pc"] {
            let w = exposure(host).unwrap_or_else(|| panic!("{host} is not loopback"));
            assert!(w.contains("no access control"), "{w}");
        }
    }
}
