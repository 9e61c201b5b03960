//! Helpers shared by the UPOM behaviour tests (upom_rules, upom_convergence, ucb_rule,
//! upom_replay). Each test crate uses only part of this module.
#![allow(dead_code)]

use opmodel::{CommandRecord, Decay, Domain, Entry, Seconds, Utility};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use upom::{Answer, Settings};

/// Planner settings with a rollout budget and a seed, the rest default.
pub fn settings(rollouts: u32, seed: u64) -> Settings {
    Settings::default().with_rollouts(rollouts).with_seed(seed)
}

/// The answer as JSON, without its wall time (the only field allowed to
/// differ between two identical calls).
pub fn answer_json<D: Domain>(answer: &Answer<D>) -> serde_json::Value {
    let mut v = serde_json::to_value(answer).expect("an answer serialises");
    v.as_object_mut().expect("an answer is a JSON object").remove("wall_s");
    v
}

/// Eq. 1 with constant shares: every reward counts fully (c1 = 1, k = 0),
/// no time limit, so a rollout's utility is the sum of its rewards.
pub fn reward_sum() -> Utility {
    Utility::decayed(Decay { c1: 1.0, c2: 0.0, k: 0.0, eta: Seconds::NEVER })
        .expect("valid constants")
}

/// A command entry of a record.
pub fn command_entry<D: Domain>(
    command: D::Command,
    ok: bool,
    cost: f64,
    reward: f64,
    time_after: f64,
    state_after: D::State,
) -> Entry<D> {
    Entry::Command(CommandRecord {
        command,
        ok,
        cost: Seconds(cost),
        reward,
        time_after: Seconds(time_after),
        ended_at: None,
        state_after: Arc::new(state_after),
    })
}

/// A file name in the temporary directory that no other test (or test
/// process) uses.
pub fn unique_temp_path(tag: &str) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    std::env::temp_dir().join(format!("upom-test-{tag}-{}-{nanos}-{n}.json", std::process::id()))
}

/// Whether two floats agree to a relative tolerance.
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}
pub mod warehouse;
