//! Replies that reach the asker: before a service or action server answers,
//! it waits until every participant that writes requests to it has a reader
//! for the reply.
//!
//! Why: replies are reliable and volatile, and RustDDS marks whatever a
//! writer wrote before it matched a reader as a gap for that reader. A
//! client's request can arrive before our side has discovered the client's
//! reply reader (the two endpoints are announced separately); a reply
//! written then is lost, and rclpy never asks again. CI saw it as "no goal
//! response" for a RunTask goal the actor ran to the end. Fast DDS's own
//! servers wait for the reply reader the same way (for 100 ms); ros2-client
//! does not, and keeps its reply writer private, so the wait reads the
//! participant's discovery tables instead.

use futures_timer::Delay;
use ros2_client::dds::rustdds::DomainParticipant;
use std::collections::BTreeMap;
use std::time::{Duration, Instant};

/// The longest a reply waits for its reader (then it is sent anyway).
pub const REPLY_WAIT: Duration = Duration::from_secs(3);

/// How often a waiting reply looks again.
const LOOK: Duration = Duration::from_millis(10);

/// After a reader shows up in discovery, the time given to the DDS event
/// loop to match it with our writer (discovery tells that loop through a
/// channel of its own).
const MATCH_GRACE: Duration = Duration::from_millis(50);

/// One service's request and reply topics, as DDS names them.
#[derive(Clone)]
pub struct ReplyGate {
    participant: DomainParticipant,
    request: String,
    reply: String,
}

impl ReplyGate {
    /// The gate of the service `full` (an absolute ROS name such as
    /// `/rae/set_paused`).
    pub fn service(participant: &DomainParticipant, full: &str) -> ReplyGate {
        let full = if full.starts_with('/') { full.to_string() } else { format!("/{full}") };
        ReplyGate {
            participant: participant.clone(),
            request: format!("rq{full}Request"),
            reply: format!("rr{full}Reply"),
        }
    }

    /// Whether every participant writing requests has at least as many reply
    /// readers as request writers (a client has one of each).
    pub fn open(&self) -> bool {
        // Keyed by participant (GUID prefix; the type is RustDDS's, unnamed here).
        let mut need = BTreeMap::new();
        for w in self.participant.discovered_writers() {
            if *w.publication_topic_data.topic_name() == self.request {
                *need.entry(w.writer_proxy.remote_writer_guid.prefix).or_insert(0i64) += 1;
            }
        }
        if need.is_empty() {
            return true;
        }
        for r in self.participant.discovered_readers() {
            if *r.subscription_topic_data.topic_name() == self.reply {
                if let Some(n) = need.get_mut(&r.reader_proxy.remote_reader_guid.prefix) {
                    *n -= 1;
                }
            }
        }
        need.values().all(|&n| n <= 0)
    }

    /// Wait until [`ReplyGate::open`], at most [`REPLY_WAIT`]; whether it
    /// opened.
    pub async fn wait(&self) -> bool {
        if self.open() {
            return true;
        }
        let give_up = Instant::now() + REPLY_WAIT;
        while Instant::now() < give_up {
            Delay::new(LOOK).await;
            if self.open() {
                Delay::new(MATCH_GRACE).await;
                return true;
            }
        }
        false
    }
}

/// The gates of an action's three services.
#[derive(Clone)]
pub struct ActionGates {
    /// `send_goal`: accepting or rejecting a goal.
    pub goal: ReplyGate,
    /// `cancel_goal`: answering a cancel request.
    pub cancel: ReplyGate,
    /// `get_result`: sending a result.
    pub result: ReplyGate,
}

impl ActionGates {
    /// The gates of the action `full` (`/rae/run_task`).
    pub fn new(participant: &DomainParticipant, full: &str) -> ActionGates {
        let full = full.trim_end_matches('/');
        let gate = |s: &str| ReplyGate::service(participant, &format!("{full}/_action/{s}"));
        ActionGates {
            goal: gate("send_goal"),
            cancel: gate("cancel_goal"),
            result: gate("get_result"),
        }
    }
}
