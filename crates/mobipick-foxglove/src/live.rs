//! The live view: the same channels served over the Foxglove WebSocket
//! protocol (the SDK's server) while the run happens, paced on the wall
//! clock, with the scene sent again to each client that subscribes late.

use crate::feed::{Message, Topic};
use crate::ViewError;
use foxglove::websocket::{ChannelView, Client, ServerListener};
use foxglove::{Context, RawChannel, WebSocketServer, WebSocketServerHandle};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// How long the server stays up after the run's last message, for the
/// clients' queues to drain (the SDK has no flush).
pub const LINGER: Duration = Duration::from_millis(1000);

/// Where and how fast to serve.
#[derive(Clone, Debug, PartialEq)]
pub struct LiveSettings {
    /// The address to listen on (a loopback address unless asked otherwise).
    pub host: String,
    /// The port (0: any free one).
    pub port: u16,
    /// Simulated seconds per wall-clock second (at least 0.01).
    pub speed: f64,
}

impl Default for LiveSettings {
    fn default() -> Self {
        LiveSettings { host: "127.0.0.1".into(), port: 8765, speed: 10.0 }
    }
}

/// What the listener shares with the run: the latest scene (for late
/// subscribers) and the clients that subscribed to something (a probe
/// that only connects, or completes the handshake, is none).
#[derive(Default)]
struct Shared {
    scene: Mutex<Option<Vec<u8>>>,
    clients: Mutex<std::collections::BTreeSet<u32>>,
    arrived: Condvar,
    scene_channel: Mutex<Option<Arc<RawChannel>>>,
}

struct Listener(Arc<Shared>);

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    // A panic while holding these locks leaves plain data behind: go on.
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl ServerListener for Listener {
    fn on_subscribe(&self, client: Client, channel: ChannelView) {
        if lock(&self.0.clients).insert(client.id().into()) {
            self.0.arrived.notify_all();
        }
        if channel.topic() != Topic::Scene.name() {
            return;
        }
        let ch = lock(&self.0.scene_channel).clone();
        // Sent under the scene's lock, as `send` logs a new scene: this
        // client then gets the newest scene last, never an older one.
        let scene = lock(&self.0.scene);
        if let (Some(data), Some(ch), Some(sink)) = (scene.as_ref(), ch, client.sink_id()) {
            ch.log_to_sink(data, Some(sink));
        }
    }
}

/// A running live server.
pub struct LiveServer {
    handle: Option<WebSocketServerHandle>,
    channels: Vec<Arc<RawChannel>>,
    shared: Arc<Shared>,
    speed: f64,
    started: Instant,
    /// The simulated time the pacing counts from.
    t0: Option<f64>,
    // Kept alive: channels and sinks live as long as their context.
    _ctx: Arc<Context>,
}

impl LiveServer {
    /// Start serving the four channels.
    pub fn start(settings: &LiveSettings) -> Result<LiveServer, ViewError> {
        if !(settings.speed.is_finite() && settings.speed >= 0.01) {
            return Err(ViewError::Setting(format!(
                "speed {}: must be a number of at least 0.01 simulated seconds per second",
                settings.speed
            )));
        }
        let ctx = Context::new();
        let shared = Arc::new(Shared::default());
        let mut channels = Vec::new();
        for t in Topic::ALL {
            let (schema, encoding) = t.schema();
            let ch = ctx
                .channel_builder(t.name())
                .schema(schema)
                .message_encoding(encoding)
                .build_raw()
                .map_err(|e| ViewError::Server(format!("channel {}: {e}", t.name())))?;
            channels.push(ch);
        }
        *lock(&shared.scene_channel) = Some(channels[Topic::Scene.index()].clone());
        let handle = WebSocketServer::new()
            .name("rae mobipick")
            .bind(settings.host.clone(), settings.port)
            .context(&ctx)
            .listener(Arc::new(Listener(shared.clone())))
            .start_blocking()
            .map_err(|e| {
                ViewError::Server(format!("serving on {}:{}: {e}", settings.host, settings.port))
            })?;
        Ok(LiveServer {
            handle: Some(handle),
            channels,
            shared,
            speed: settings.speed,
            started: Instant::now(),
            t0: None,
            _ctx: ctx,
        })
    }

    /// The port it listens on.
    pub fn port(&self) -> u16 {
        self.handle.as_ref().map_or(0, |h| h.port())
    }

    /// Wait until a client has subscribed to a channel, or `timeout`
    /// passed (`None`: wait as long as it takes). Whether one came.
    pub fn wait_for_client(&self, timeout: Option<Duration>) -> bool {
        let deadline = timeout.map(|d| Instant::now() + d);
        let mut n = lock(&self.shared.clients);
        while n.is_empty() {
            match deadline {
                None => n = self.shared.arrived.wait(n).unwrap_or_else(|e| e.into_inner()),
                Some(d) => {
                    let left = d.saturating_duration_since(Instant::now());
                    if left.is_zero() {
                        return false;
                    }
                    n = self
                        .shared
                        .arrived
                        .wait_timeout(n, left)
                        .unwrap_or_else(|e| e.into_inner())
                        .0;
                }
            }
        }
        true
    }

    /// Sleep until simulated time `t` is due on the wall clock (the first
    /// call starts the clock).
    pub fn pace(&mut self, t: f64) {
        let t0 = *self.t0.get_or_insert_with(|| {
            self.started = Instant::now();
            t
        });
        let due = Duration::from_secs_f64(((t - t0) / self.speed).clamp(0.0, 1e6));
        let now = self.started.elapsed();
        if due > now {
            std::thread::sleep(due - now);
        }
    }

    /// Send messages to every subscribed client; the latest scene is kept
    /// for those who subscribe later.
    pub fn send(&self, msgs: &[Message]) {
        for m in msgs {
            // A scene is kept and sent under its lock (see `on_subscribe`).
            let _kept = (m.topic == Topic::Scene).then(|| {
                let mut scene = lock(&self.shared.scene);
                *scene = Some(m.data.clone());
                scene
            });
            self.channels[m.topic.index()].log(&m.data);
        }
    }

    /// Stop serving, closing the clients' connections after [`LINGER`]:
    /// the SDK's server drops what is still queued for a client when it
    /// stops, and the run's last messages were just sent.
    pub fn stop(mut self) {
        if let Some(h) = self.handle.take() {
            if h.client_count() > 0 {
                std::thread::sleep(LINGER);
            }
            h.stop().wait_blocking();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::{Read, Write};

    /// Probes are no clients: a plain TCP connection, an HTTP request, and
    /// a WebSocket handshake that never subscribes (as `curl` can do) leave
    /// `--wait-client` waiting for a client that subscribes.
    #[test]
    fn probes_do_not_release_the_wait() {
        let settings = LiveSettings { port: 0, ..LiveSettings::default() };
        let server = LiveServer::start(&settings).expect("the live server starts on a free port");
        let addr = ("127.0.0.1", server.port());
        let connect = || std::net::TcpStream::connect(addr).expect("the port takes connections");
        let bare = connect();
        let ask = |text: &str| {
            let mut c = connect();
            c.write_all(text.as_bytes()).expect("the request is sent");
            c.set_read_timeout(Some(Duration::from_secs(2))).expect("a read timeout");
            let mut buf = [0u8; 512];
            let n = c.read(&mut buf).unwrap_or(0);
            (c, String::from_utf8_lossy(&buf[..n]).into_owned())
        };
        let (http, _) = ask("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUser-Agent: curl/8\r\n\r\n");
        let (ws, answer) = ask(
            "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n\
             Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\
             Sec-WebSocket-Protocol: foxglove.sdk.v1\r\n\r\n",
        );
        assert!(answer.starts_with("HTTP/1.1 101"), "the handshake was refused: {answer}");
        assert!(
            !server.wait_for_client(Some(Duration::from_millis(1500))),
            "a probe released the wait (no client subscribed)"
        );
        drop((bare, http, ws));
        server.stop();
    }

    /// The subprotocols the server takes are the ones the README names:
    /// `foxglove.sdk.v1`, not the npm client's default `foxglove.websocket.v1`
    /// (the SDK's list is fixed; when an SDK update takes it, this fails
    /// and the README's advice changes).
    #[test]
    fn the_subprotocols_are_the_ones_the_readme_names() {
        let server = LiveServer::start(&LiveSettings { port: 0, ..LiveSettings::default() })
            .expect("the live server starts on a free port");
        let handshake = |protocols: &str| {
            let mut c =
                std::net::TcpStream::connect(("127.0.0.1", server.port())).expect("connect");
            let req = format!(
                "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n\
                 Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\
                 Sec-WebSocket-Protocol: {protocols}\r\n\r\n"
            );
            c.write_all(req.as_bytes()).expect("the request is sent");
            c.set_read_timeout(Some(Duration::from_secs(2))).expect("a read timeout");
            let mut buf = [0u8; 512];
            let n = c.read(&mut buf).unwrap_or(0);
            String::from_utf8_lossy(&buf[..n]).lines().next().unwrap_or_default().to_string()
        };
        assert!(handshake("foxglove.sdk.v1").starts_with("HTTP/1.1 101"));
        assert!(handshake("foxglove.websocket.v1, foxglove.sdk.v1").starts_with("HTTP/1.1 101"));
        let old = handshake("foxglove.websocket.v1");
        assert!(old.starts_with("HTTP/1.1 400"), "foxglove.websocket.v1 alone: {old}");
        server.stop();
        let readme = include_str!("../../../README.md");
        assert!(
            readme.contains("`foxglove.sdk.v1`") && readme.contains("`foxglove.websocket.v1`"),
            "the README names the subprotocol"
        );
    }
}
