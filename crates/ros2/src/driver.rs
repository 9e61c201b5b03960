//! One thread per action client drives every goal sent to that server: it
//! sends goals, reads *all* goal responses, results and feedback and hands
//! each to the goal it belongs to. (`ros2-client`'s per-goal async calls
//! drop responses meant for another goal of the same client, so concurrent
//! goals on one server need this one reader.)

use crate::bindings::{EndStatus, Ended};
use rae::CommandId;
use ros2_client::action::ActionClient;
use ros2_client::action_msgs::{GoalId, GoalStatusEnum};
use ros2_client::{Message, RmwRequestId};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// What the platform asks of a driver.
pub(crate) enum Drive<G> {
    /// Send this goal for this command.
    Start { id: CommandId, goal: G },
    /// The actor gave up on this command: cancel it on the server.
    Stop { id: CommandId },
}

/// What a driver reports.
pub(crate) enum Report {
    /// The goal ran to an end.
    Ended { id: CommandId, ended: Ended },
    /// The goal never ran (no server answered, or it was rejected).
    Refused { id: CommandId, why: String },
    /// Something the operator should know that changes no command's fate.
    Warning(String),
}

struct Sending {
    id: CommandId,
    goal: GoalId,
    since: Instant,
    stopped: bool,
}

/// A goal given up on before its server answered: if the server accepts
/// it after all, it would run untracked (and Retry may have sent another),
/// so it is cancelled then.
struct TimedOut {
    id: CommandId,
    goal: GoalId,
    since: Instant,
}

/// How long a timed-out goal's late answer is waited for (then forgotten:
/// a server this late has lost the request).
const LATE_ANSWER: Duration = Duration::from_secs(600);

struct Running<F> {
    id: CommandId,
    goal: GoalId,
    result_req: RmwRequestId,
    last: Option<F>,
}

fn status_of(s: GoalStatusEnum) -> EndStatus {
    match s {
        GoalStatusEnum::Succeeded => EndStatus::Succeeded,
        GoalStatusEnum::Aborted => EndStatus::Aborted,
        GoalStatusEnum::Canceled => EndStatus::Canceled,
        _ => EndStatus::Other,
    }
}

/// Drive `client`'s goals until the platform's end of `rx` closes.
pub(crate) fn drive<G, R, F>(
    client: Arc<ActionClient<G, R, F>>,
    rx: Receiver<Drive<G>>,
    report: impl Fn(Report),
    server: String,
    discovery: Duration,
    end: impl Fn(EndStatus, R, Option<F>) -> Ended,
) where
    G: Message + Clone + 'static,
    R: Message + Clone + 'static,
    F: Message + Clone + 'static,
{
    let mut sending: Vec<(RmwRequestId, Sending)> = Vec::new();
    let mut running: Vec<Running<F>> = Vec::new();
    let mut timed_out: Vec<(RmwRequestId, TimedOut)> = Vec::new();
    loop {
        match rx.recv_timeout(Duration::from_millis(1)) {
            Ok(Drive::Start { id, goal }) => match client.send_goal(goal) {
                Ok((req, goal)) => {
                    sending
                        .push((req, Sending { id, goal, since: Instant::now(), stopped: false }));
                }
                Err(e) => report(Report::Refused {
                    id,
                    why: format!("sending the goal to {server} failed: {e:?}"),
                }),
            },
            Ok(Drive::Stop { id }) => {
                if let Some((_, s)) = sending.iter_mut().find(|(_, s)| s.id == id) {
                    s.stopped = true;
                }
                if let Some(k) = running.iter().position(|r| r.id == id) {
                    let _ = client.cancel_goal(running.remove(k).goal);
                }
            }
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => break,
        }
        while let Ok(Some((req, resp))) = client.goal_client().receive_response() {
            if let Some(k) = timed_out.iter().position(|(r, _)| *r == req) {
                let (_, t) = timed_out.remove(k);
                if resp.accepted {
                    let _ = client.cancel_goal(t.goal);
                    report(Report::Warning(format!(
                        "action server {server} accepted the goal of command #{} {:.1} s after \
                         the actor had given up on it: cancelled it",
                        t.id.0,
                        t.since.elapsed().as_secs_f64()
                    )));
                }
                continue;
            }
            let Some(k) = sending.iter().position(|(r, _)| *r == req) else { continue };
            let (_, s) = sending.remove(k);
            if !resp.accepted {
                if !s.stopped {
                    report(Report::Refused {
                        id: s.id,
                        why: format!("action server {server} rejected the goal"),
                    });
                }
            } else if s.stopped {
                let _ = client.cancel_goal(s.goal);
            } else {
                match client.request_result(s.goal) {
                    Ok(result_req) => {
                        running.push(Running { id: s.id, goal: s.goal, result_req, last: None })
                    }
                    Err(e) => report(Report::Refused {
                        id: s.id,
                        why: format!("asking {server} for the result failed: {e:?}"),
                    }),
                }
            }
        }
        while let Ok(Some((fb, _))) = client.feedback_subscription().take() {
            if let Some(r) = running.iter_mut().find(|r| r.goal == fb.goal_id) {
                r.last = Some(fb.feedback);
            }
        }
        while let Ok(Some((req, resp))) = client.result_client().receive_response() {
            let Some(k) = running.iter().position(|r| r.result_req == req) else { continue };
            let r = running.remove(k);
            report(Report::Ended {
                id: r.id,
                ended: end(status_of(resp.status), resp.result, r.last),
            });
        }
        // Cancel answers carry nothing the actor needs.
        while let Ok(Some(_)) = client.cancel_client().receive_response() {}
        let now = Instant::now();
        timed_out.retain(|(_, t)| now.duration_since(t.since) < LATE_ANSWER);
        sending.retain(|(req, s)| {
            if now.duration_since(s.since) < discovery {
                return true;
            }
            timed_out.push((*req, TimedOut { id: s.id, goal: s.goal, since: s.since }));
            if !s.stopped {
                report(Report::Refused {
                    id: s.id,
                    why: format!(
                        "no action server {server} answered within {} s",
                        discovery.as_secs_f64()
                    ),
                });
            }
            false
        });
    }
}
