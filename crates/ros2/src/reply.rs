//! Replies that reach the asker: before a service or action server answers,
//! it waits until the asker has a reader for the reply.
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
//!
//! Whom to wait for: a service request names its asker (the request id's
//! writer), so its reply waits for that participant alone. ros2-client's
//! action server does not tell who sent a goal or a cancel request, so
//! those replies wait for every participant whose request writer appeared
//! within the last [`REPLY_WAIT`] and has no reply reader yet: the race
//! above lasts moments, and a participant that has written requests
//! without a reply reader for longer (a broken client, a tool that only
//! writes) is no one a reply can wait for. Each wait is bounded by
//! [`REPLY_WAIT`] and runs beside the server's other work.

use futures_timer::Delay;
use ros2_client::dds::rustdds::{DomainParticipant, GUID};
use ros2_client::RmwRequestId;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The longest a reply waits for its reader (then it is sent anyway).
pub const REPLY_WAIT: Duration = Duration::from_secs(3);

/// How often a waiting reply looks again.
const LOOK: Duration = Duration::from_millis(10);

/// After a reader shows up in discovery, the time given to the DDS event
/// loop to match it with our writer (discovery tells that loop through a
/// channel of its own).
const MATCH_GRACE: Duration = Duration::from_millis(50);

/// A participant, as its GUID prefix (RustDDS's type, unnamed in its API).
pub type Prefix = [u8; 12];

/// The participant of an endpoint.
pub(crate) fn prefix_of(guid: GUID) -> Prefix {
    let bytes = guid.to_bytes();
    std::array::from_fn(|i| bytes[i])
}

/// Whom a reply is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Asker {
    /// The participant that wrote the request (a service's request id names it).
    Known(Prefix),
    /// Not told (ros2-client's action server hides the request id).
    Unknown,
}

impl Asker {
    /// The asker of the request `id`.
    pub fn of(id: &RmwRequestId) -> Asker {
        Asker::Known(prefix_of(GUID::from(id.writer_gid)))
    }
}

/// One service's request and reply topics, as DDS names them.
#[derive(Clone)]
pub struct ReplyGate {
    participant: DomainParticipant,
    request: String,
    reply: String,
    /// When each participant lacking a reply reader was first seen lacking.
    lacking_since: Arc<Mutex<BTreeMap<Prefix, Instant>>>,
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
            lacking_since: Arc::new(Mutex::new(BTreeMap::new())),
        }
    }

    /// The participants writing requests that have fewer reply readers than
    /// request writers (a client has one of each).
    fn lacking(&self) -> BTreeSet<Prefix> {
        let mut need = BTreeMap::new();
        for w in self.participant.discovered_writers() {
            if *w.publication_topic_data.topic_name() == self.request {
                *need.entry(prefix_of(w.writer_proxy.remote_writer_guid)).or_insert(0i64) += 1;
            }
        }
        if need.is_empty() {
            return BTreeSet::new();
        }
        for r in self.participant.discovered_readers() {
            if *r.subscription_topic_data.topic_name() == self.reply {
                if let Some(n) = need.get_mut(&prefix_of(r.reader_proxy.remote_reader_guid)) {
                    *n -= 1;
                }
            }
        }
        need.into_iter().filter(|&(_, n)| n > 0).map(|(p, _)| p).collect()
    }

    /// Note who lacks a reply reader since when (call it often: an
    /// unknown asker's reply waits only for participants seen lacking for
    /// less than [`REPLY_WAIT`]); the participants lacking one now.
    pub fn look(&self) -> BTreeSet<Prefix> {
        let lacking = self.lacking();
        let now = Instant::now();
        let mut since = self.lacking_since.lock().unwrap_or_else(|p| p.into_inner());
        since.retain(|p, _| lacking.contains(p));
        for p in &lacking {
            since.entry(*p).or_insert(now);
        }
        lacking
    }

    /// Whether every participant writing requests has a reply reader.
    pub fn open(&self) -> bool {
        self.lacking().is_empty()
    }

    /// Whether a reply to `asker` can be written now.
    pub fn open_for(&self, asker: Asker) -> bool {
        let lacking = self.look();
        match asker {
            Asker::Known(p) => !lacking.contains(&p),
            Asker::Unknown => {
                let since = self.lacking_since.lock().unwrap_or_else(|p| p.into_inner());
                let now = Instant::now();
                !lacking.iter().any(|p| since.get(p).is_some_and(|t| now - *t < REPLY_WAIT))
            }
        }
    }

    /// Wait until [`ReplyGate::open_for`] `asker`, at most [`REPLY_WAIT`];
    /// whether it opened.
    pub async fn wait_for(&self, asker: Asker) -> bool {
        if self.open_for(asker) {
            return true;
        }
        let give_up = Instant::now() + REPLY_WAIT;
        while Instant::now() < give_up {
            Delay::new(LOOK).await;
            if self.open_for(asker) {
                Delay::new(MATCH_GRACE).await;
                return true;
            }
        }
        false
    }

    /// [`ReplyGate::wait_for`] an unknown asker.
    pub async fn wait(&self) -> bool {
        self.wait_for(Asker::Unknown).await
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

    /// [`ReplyGate::look`] at all three.
    pub fn look(&self) {
        self.goal.look();
        self.cancel.look();
        self.result.look();
    }
}
