//! One ROS 2 node: the DDS context (domain id), the node, its spinner on a
//! thread of its own, the QoS profiles ROS 2 peers expect, and `/rosout`.

use crate::error::Ros2Error;
use crate::reply::{ActionGates, ReplyGate};
use futures::{pin_mut, FutureExt};
use ros2_client::dds::rustdds::DomainParticipant;
use ros2_client::{
    action::{ActionClient, ActionClientQosPolicies, ActionServerQosPolicies},
    qos::{Durability, History, Reliability, WhenFull},
    rosout, Context, ContextOptions, Name, Node, NodeLoggingHandle, NodeName, NodeOptions,
    QosProfile,
};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

pub use ros2_client::ros2::LogLevel;

/// The ROS domain id: the configuration's, else `$ROS_DOMAIN_ID`, else 0.
pub fn domain_id(configured: Option<u16>) -> Result<u16, Ros2Error> {
    if let Some(id) = configured {
        return check_domain(id as i64, "the configuration's domain_id");
    }
    match std::env::var("ROS_DOMAIN_ID") {
        Err(_) => Ok(0),
        Ok(v) if v.trim().is_empty() => Ok(0),
        Ok(v) => match v.trim().parse::<i64>() {
            Ok(id) => check_domain(id, "$ROS_DOMAIN_ID"),
            Err(_) => Err(Ros2Error::Config(format!("$ROS_DOMAIN_ID is '{v}', not a number"))),
        },
    }
}

fn check_domain(id: i64, what: &str) -> Result<u16, Ros2Error> {
    // RTPS port arithmetic allows 0..=232; ROS 2 documents 0..=101 and 215..=232.
    if (0..=232).contains(&id) {
        Ok(id as u16)
    } else {
        Err(Ros2Error::Config(format!("{what} is {id}: a ROS domain id is 0 to 232")))
    }
}

/// Reliable, volatile, keep-last: services, feedback, topics.
pub fn reliable(depth: usize) -> QosProfile {
    QosProfile::publisher_default()
        .reliability(Reliability::Reliable { when_full: WhenFull::DEFAULT })
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth })
}

/// The QoS of an action client's endpoints, as ROS 2 peers expect them.
pub fn action_client_qos() -> ActionClientQosPolicies {
    ActionClientQosPolicies {
        goal_service: reliable(10),
        result_service: reliable(10),
        cancel_service: reliable(10),
        feedback_subscription: reliable(10),
        status_subscription: reliable(1).durability(Durability::TransientLocal),
    }
}

/// The QoS of an action server's endpoints, as ROS 2 peers expect them.
pub fn action_server_qos() -> ActionServerQosPolicies {
    ActionServerQosPolicies {
        goal_service: reliable(10),
        result_service: reliable(10),
        cancel_service: reliable(10),
        feedback_publisher: reliable(10),
        status_publisher: reliable(1).durability(Durability::TransientLocal),
    }
}

/// A ROS name `/ns/base` from a full name (`/mobipick/grasp`, `grasp`).
pub fn name(full: &str) -> Result<Name, Ros2Error> {
    let full = if full.starts_with('/') { full.to_string() } else { format!("/{full}") };
    let (ns, base) = full.rsplit_once('/').unwrap_or(("", full.as_str()));
    let ns = if ns.is_empty() { "/" } else { ns };
    Name::new(ns, base).map_err(|e| Ros2Error::Config(format!("'{full}' is not a ROS name: {e:?}")))
}

/// A node with its spinner running.
pub struct RosNode {
    /// The node (create endpoints on it).
    pub node: Node,
    /// The DDS participant under the node (its discovery tables).
    participant: DomainParticipant,
    spinner: Option<JoinHandle<()>>,
}

impl RosNode {
    /// Create `/namespace/base` on `domain`.
    pub fn new(namespace: &str, base: &str, domain: u16) -> Result<RosNode, Ros2Error> {
        let context = Context::with_options(ContextOptions::new().domain_id(domain))
            .map_err(|e| Ros2Error::Ros(format!("cannot open ROS domain {domain}: {e:?}")))?;
        let node_name = NodeName::new(namespace, base)
            .map_err(|e| Ros2Error::Config(format!("node name {namespace}/{base}: {e:?}")))?;
        let mut node = context
            .new_node(node_name, NodeOptions::new().enable_rosout(true))
            .map_err(|e| Ros2Error::Ros(format!("cannot create node {base}: {e:?}")))?;
        let spinner = node.spinner().map_err(|e| Ros2Error::Ros(format!("spinner: {e:?}")))?;
        let handle = std::thread::Builder::new()
            .name(format!("ros2-spin-{base}"))
            .spawn(move || {
                // The spinner runs discovery and graph upkeep until the node drops.
                let _ = futures::executor::block_on(spinner.spin());
            })
            .map_err(|e| Ros2Error::Ros(format!("cannot start the spinner thread: {e}")))?;
        Ok(RosNode { node, participant: context.domain_participant(), spinner: Some(handle) })
    }

    /// The DDS participant under the node.
    pub(crate) fn participant(&self) -> &DomainParticipant {
        &self.participant
    }

    /// The gates of the action server `full` (see [`crate::reply`]).
    pub fn action_gates(&self, full: &str) -> ActionGates {
        ActionGates::new(&self.participant, full)
    }

    /// The gate of the service server `full` (see [`crate::reply`]).
    pub fn service_gate(&self, full: &str) -> ReplyGate {
        ReplyGate::service(&self.participant, full)
    }

    /// A handle that logs to `/rosout` from any thread.
    pub fn logger(&self) -> Logger {
        Logger { handle: std::sync::Arc::new(self.node.logging_handle()) }
    }
}

impl Drop for RosNode {
    fn drop(&mut self) {
        self.node.stop_spinner();
        if let Some(h) = self.spinner.take() {
            let _ = h.join();
        }
    }
}

/// How often a wait for a server looks again at what has been matched.
///
/// ros2-client wakes a wait only on a match event, sent without blocking
/// into a queue of 8: in a burst of discovery on a loaded host the one
/// event a wait needs can be dropped, and that wait would never end (seen
/// in CI: one of nine servers "missing" after 30 s while the robot served
/// all nine). A fresh wait reads the match tables first, so waiting in
/// slices of this length recovers from a dropped event.
const RECHECK: Duration = Duration::from_millis(250);

/// Wait until `client`'s goal, result and cancel services are all matched
/// with a server, at most until `until`; whether they are.
pub fn wait_for_action_server<G, R, F>(
    node: &Node,
    client: &ActionClient<G, R, F>,
    until: Instant,
) -> bool
where
    G: ros2_client::Message + Clone + 'static,
    R: ros2_client::Message + Clone + 'static,
    F: ros2_client::Message,
{
    wait_until(until, || {
        futures::future::join3(
            client.goal_client().wait_for_service(node),
            client.result_client().wait_for_service(node),
            client.cancel_client().wait_for_service(node),
        )
        .map(|_| ())
    })
}

/// Run fresh `wait()` futures in slices of [`RECHECK`] until one ends (true)
/// or `until` passes (false).
fn wait_until<W: std::future::Future<Output = ()>>(
    until: Instant,
    mut wait: impl FnMut() -> W,
) -> bool {
    loop {
        let slice = until.saturating_duration_since(Instant::now()).min(RECHECK);
        let ended = futures::executor::block_on(async {
            let wait = wait().fuse();
            let timer = futures_timer::Delay::new(slice).fuse();
            pin_mut!(wait, timer);
            // Biased: a server already there wins over a deadline already past.
            futures::select_biased! {
                _ = wait => true,
                _ = timer => false,
            }
        });
        if ended {
            return true;
        }
        if Instant::now() >= until {
            return false;
        }
    }
}

/// Logs to `/rosout` (and to stderr at warning level and above).
#[derive(Clone)]
pub struct Logger {
    handle: std::sync::Arc<NodeLoggingHandle>,
}

impl Logger {
    /// Log `msg` at `level`.
    pub fn log(&self, level: LogLevel, msg: &str) {
        if matches!(level, LogLevel::Warn | LogLevel::Error | LogLevel::Fatal) {
            eprintln!("[{level:?}] {msg}");
        }
        rosout!(*self.handle, level, "{msg}");
    }
    /// Log at info level.
    pub fn info(&self, msg: &str) {
        self.log(LogLevel::Info, msg)
    }
    /// Log at warning level.
    pub fn warn(&self, msg: &str) {
        self.log(LogLevel::Warn, msg)
    }
    /// Log at error level.
    pub fn error(&self, msg: &str) {
        self.log(LogLevel::Error, msg)
    }
}

/// Best effort, volatile, keep-last (`/clock`: matches any publisher).
pub fn best_effort(depth: usize) -> QosProfile {
    QosProfile::publisher_default()
        .reliability(Reliability::BestEffort)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth })
}
