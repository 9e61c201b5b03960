//! One action server of the simulated robot: goals decoded, accepted and
//! run on the world, several at once, each cancellable; the end of each
//! sent when it is due on the simulated clock.

use super::Sim;
use crate::bindings::stamped;
use crate::decode::Undecodable;
use futures::channel::oneshot;
use futures::stream::FuturesUnordered;
use futures::{pin_mut, select, FutureExt, StreamExt};
use futures_timer::Delay;
use mobipick::{Command, Mobipick, Observation};
use rae::Report;
use rae_ros2::msgs::{
    CommandFeedback, CommandGoal, CommandResult, Duration as RosDuration, NavigateToPoseFeedback,
    NavigateToPoseGoal, NavigateToPoseResult, Time,
};
use rae_ros2::reply::ActionGates;
use ros2_client::action::{AsyncActionServer, GoalEndStatus, NewGoalHandle};
use ros2_client::action_msgs::GoalId;
use ros2_client::Message;
use std::collections::BTreeMap;
use std::fmt::Debug;
use std::sync::atomic::Ordering;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// How often a waiting loop looks at the stop flag.
const TICK: Duration = Duration::from_millis(20);
/// How long a finished goal waits for its client to ask for the result.
const RESULT_WAIT: Duration = Duration::from_secs(10);
/// How long one try at sending a result reads requests before looking again.
const RESULT_TRY: Duration = Duration::from_millis(10);
/// The same, once stopping.
const STOP_RESULT_WAIT: Duration = Duration::from_millis(500);
/// How long stopping waits for the running goals to end.
const STOP_WAIT: Duration = Duration::from_secs(2);

/// What one kind of server's goals are.
pub(crate) trait Goals {
    /// The goal.
    type G: Message + Clone + Debug + 'static;
    /// The result.
    type R: Message + Clone + Debug + 'static;
    /// The feedback.
    type F: Message + Debug + 'static;
    /// The command a goal to `server` stands for.
    fn decode(&self, sim: &Sim<'_>, server: &str, goal: &Self::G) -> Result<Command, Undecodable>;
    /// The end of a command the world finished (`took` sim s, at sim `ended`):
    /// how it ended, its result, and a feedback to publish first.
    fn done(
        &self,
        sim: &Sim<'_>,
        took: f64,
        ended: f64,
        report: Report<Mobipick>,
        note: Option<String>,
    ) -> (GoalEndStatus, Self::R, Option<Self::F>);
    /// The result of a goal cut short, for `why`.
    fn cut(&self, why: &str) -> Self::R;
}

/// `rae_interfaces/Command` goals.
pub(crate) struct CommandGoals;
/// `nav2_msgs/NavigateToPose` goals.
pub(crate) struct DriveGoals;

impl Goals for CommandGoals {
    type G = CommandGoal;
    type R = CommandResult;
    type F = CommandFeedback;

    fn decode(
        &self,
        sim: &Sim<'_>,
        server: &str,
        goal: &CommandGoal,
    ) -> Result<Command, Undecodable> {
        sim.decoder.command(server, goal)
    }

    fn done(
        &self,
        _sim: &Sim<'_>,
        _took: f64,
        _ended: f64,
        report: Report<Mobipick>,
        note: Option<String>,
    ) -> (GoalEndStatus, CommandResult, Option<CommandFeedback>) {
        match serde_json::to_string(&report.observations) {
            Ok(observations_json) => {
                let status =
                    if report.ok { GoalEndStatus::Succeeded } else { GoalEndStatus::Aborted };
                let message = note.unwrap_or_default();
                (status, CommandResult { ok: report.ok, observations_json, message }, None)
            }
            Err(e) => (
                GoalEndStatus::Aborted,
                self.cut(&format!("its observations are not JSON: {e}")),
                None,
            ),
        }
    }

    fn cut(&self, why: &str) -> CommandResult {
        CommandResult { ok: false, observations_json: "[]".into(), message: why.to_string() }
    }
}

impl Goals for DriveGoals {
    type G = NavigateToPoseGoal;
    type R = NavigateToPoseResult;
    type F = NavigateToPoseFeedback;

    fn decode(
        &self,
        sim: &Sim<'_>,
        _server: &str,
        goal: &NavigateToPoseGoal,
    ) -> Result<Command, Undecodable> {
        sim.decoder.navigate(goal, sim.from())
    }

    fn done(
        &self,
        sim: &Sim<'_>,
        took: f64,
        ended: f64,
        report: Report<Mobipick>,
        note: Option<String>,
    ) -> (GoalEndStatus, NavigateToPoseResult, Option<NavigateToPoseFeedback>) {
        // The localised pose the world reports is what Nav2's feedback carries.
        let base = report.observations.iter().find_map(|o| match o {
            Observation::Base(p, _) => Some(*p),
            _ => None,
        });
        let feedback = base.map(|p| {
            let mut current_pose = stamped(&sim.decoder.config.config.frame, p);
            current_pose.header.stamp = Time::from_secs(ended);
            NavigateToPoseFeedback {
                current_pose,
                navigation_time: RosDuration::from_secs(took),
                ..NavigateToPoseFeedback::default()
            }
        });
        if report.ok {
            (GoalEndStatus::Succeeded, NavigateToPoseResult::default(), feedback)
        } else {
            let error_msg = note.unwrap_or_else(|| "the drive failed".into());
            (
                GoalEndStatus::Aborted,
                NavigateToPoseResult { error_code: NavigateToPoseResult::UNKNOWN, error_msg },
                feedback,
            )
        }
    }

    fn cut(&self, why: &str) -> NavigateToPoseResult {
        NavigateToPoseResult {
            error_code: NavigateToPoseResult::UNKNOWN,
            error_msg: why.to_string(),
        }
    }
}

enum End {
    Done,
    Canceled,
    Stopped,
}

type Cancels = Mutex<BTreeMap<GoalId, oneshot::Sender<()>>>;

fn lock(c: &Cancels) -> std::sync::MutexGuard<'_, BTreeMap<GoalId, oneshot::Sender<()>>> {
    // Only senders live in the map: a panic elsewhere leaves it usable.
    c.lock().unwrap_or_else(|e| e.into_inner())
}

/// One action server's name and reply gates.
pub(crate) struct Endpoint {
    /// The full ROS name (`/mobipick/grasp`).
    pub(crate) name: String,
    /// Replies wait for the asker's reply readers (see `rae_ros2::reply`).
    pub(crate) gates: ActionGates,
}

/// Serve `server` until the stop flag is set, then end its running goals.
pub(crate) async fn serve<K: Goals>(
    sim: &Sim<'_>,
    server: &AsyncActionServer<K::G, K::R, K::F>,
    at: &Endpoint,
    kind: K,
) {
    let name = at.name.as_str();
    let cancels: Cancels = Mutex::new(BTreeMap::new());
    let mut running = FuturesUnordered::new();
    let new_goal = server.receive_new_goal().fuse();
    let cancel = server.receive_cancel_request().fuse();
    pin_mut!(new_goal, cancel);
    while !sim.stop.load(Ordering::Acquire) {
        let tick = Delay::new(TICK).fuse();
        pin_mut!(tick);
        select! {
            h = new_goal => {
                new_goal.set(server.receive_new_goal().fuse());
                let h = match h {
                    Ok(h) => h,
                    Err(e) => {
                        sim.logger.warn(&format!("{name}: a goal could not be read: {e:?}"));
                        continue;
                    }
                };
                let decoded = match server.get_new_goal(h.clone()) {
                    Some(g) => kind.decode(sim, name, &g).map_err(|e| (format!("{g:?}"), e)),
                    None => Err((String::new(), Undecodable("the goal vanished".into()))),
                };
                match decoded {
                    Ok(command) => {
                        let (tx, rx) = oneshot::channel();
                        lock(&cancels).insert(h.goal_id(), tx);
                        running.push(run_goal(sim, server, at, &kind, h, command, rx, &cancels));
                    }
                    Err((goal, why)) => {
                        sim.rejected.fetch_add(1, Ordering::AcqRel);
                        sim.logger.warn(&format!("{name}: rejected the goal {goal}: {why}"));
                        at.gates.goal.wait().await;
                        if let Err(e) = server.reject_goal(h).await {
                            sim.logger.warn(&format!("{name}: the rejection was not sent: {e:?}"));
                        }
                    }
                }
            }
            c = cancel => {
                cancel.set(server.receive_cancel_request().fuse());
                let c = match c {
                    Ok(c) => c,
                    Err(e) => {
                        sim.logger.warn(&format!("{name}: a cancel request could not be read: {e:?}"));
                        continue;
                    }
                };
                let ours: Vec<GoalId> = {
                    let map = lock(&cancels);
                    c.goals().filter(|g| map.contains_key(g)).collect()
                };
                at.gates.cancel.wait().await;
                if let Err(e) = server.respond_to_cancel_requests(&c, ours.iter().copied()).await {
                    sim.logger.warn(&format!("{name}: the cancel response was not sent: {e:?}"));
                }
                let mut map = lock(&cancels);
                for g in ours {
                    if let Some(tx) = map.remove(&g) {
                        let _ = tx.send(());
                    }
                }
            }
            _ = running.select_next_some() => {}
            _ = tick => {}
        }
    }
    // Every running goal sees the stop flag and ends as aborted.
    let drain = async { while running.next().await.is_some() {} }.fuse();
    let limit = Delay::new(STOP_WAIT).fuse();
    pin_mut!(drain, limit);
    select! {
        _ = drain => {}
        _ = limit => sim.logger.warn(&format!("{name}: goals still running at the stop were left")),
    }
}

/// Wait until the command is due (robot seconds `until`; `None`: never; a
/// paused clock postpones it), cancelled or stopped.
async fn wait_end(sim: &Sim<'_>, until: Option<f64>, cancel: oneshot::Receiver<()>) -> End {
    let cancel = cancel.fuse();
    pin_mut!(cancel);
    loop {
        if sim.stop.load(Ordering::Acquire) {
            return End::Stopped;
        }
        let slice = match until.map(|u| sim.clock.wall_until(u)) {
            Some(Some(left)) => {
                if left.is_zero() {
                    return End::Done;
                }
                left.min(TICK)
            }
            Some(None) | None => TICK,
        };
        let timer = Delay::new(slice).fuse();
        pin_mut!(timer);
        select! {
            // A dropped sender (never done while the goal runs) is no cancel.
            c = cancel => if c.is_ok() { return End::Canceled },
            _ = timer => {}
        }
    }
}

#[allow(clippy::too_many_arguments)] // one goal's whole context, borrowed from its server loop
async fn run_goal<K: Goals>(
    sim: &Sim<'_>,
    server: &AsyncActionServer<K::G, K::R, K::F>,
    at: &Endpoint,
    kind: &K,
    h: NewGoalHandle<K::G>,
    command: Command,
    cancel: oneshot::Receiver<()>,
    cancels: &Cancels,
) {
    let name = at.name.as_str();
    let id = h.goal_id();
    at.gates.goal.wait().await;
    let executing = match server.accept_goal(h).await {
        Ok(accepted) => server.start_executing_goal(accepted).await,
        Err(e) => Err(e),
    };
    let executing = match executing {
        Ok(x) => x,
        Err(e) => {
            lock(cancels).remove(&id);
            sim.logger.warn(&format!("{name}: {command:?} could not be accepted: {e:?}"));
            return;
        }
    };
    sim.accepted.fetch_add(1, Ordering::AcqRel);
    let cmd_id = sim.next_id();
    let (started, took) = sim.start(cmd_id, &command);
    sim.logger.info(&format!("{name}: {command:?} at {started:.1} s, takes {took:?} s"));
    let until = took.map(|d| started + d);
    let end = wait_end(sim, until, cancel).await;
    lock(cancels).remove(&id);
    let (status, result, feedback) = match end {
        End::Done => {
            let took = took.unwrap_or(0.0);
            let (report, note) = sim.finish(cmd_id, &command, started, started + took);
            kind.done(sim, took, started + took, report, note)
        }
        End::Canceled => {
            sim.canceled.fetch_add(1, Ordering::AcqRel);
            (GoalEndStatus::Canceled, kind.cut("canceled"), None)
        }
        End::Stopped => (GoalEndStatus::Aborted, kind.cut("the robot simulator stopped"), None),
    };
    if let Some(f) = feedback {
        if let Err(e) = server.publish_feedback(executing.clone(), f).await {
            sim.logger.warn(&format!("{name}: feedback of {command:?} not sent: {e:?}"));
        }
    }
    // The library reads result requests while sending a result, keeping
    // other goals' requests aside, but a wait already reading never looks
    // there again: each try is short, and the next one looks first.
    let bound = if sim.stop.load(Ordering::Acquire) { STOP_RESULT_WAIT } else { RESULT_WAIT };
    let give_up = Instant::now() + bound;
    at.gates.result.wait().await;
    loop {
        let send = server.send_result_response(executing.clone(), status, result.clone()).fuse();
        let slice = Delay::new(RESULT_TRY).fuse();
        pin_mut!(send, slice);
        select! {
            r = send => {
                if let Err(e) = r {
                    sim.logger.warn(&format!("{name}: the result of {command:?} was not sent: {e:?}"));
                }
                return;
            }
            _ = slice => {}
        }
        if Instant::now() >= give_up {
            sim.logger.warn(&format!(
                "{name}: no client asked for the result of {command:?} within {} s",
                bound.as_secs_f64()
            ));
            return;
        }
    }
}
