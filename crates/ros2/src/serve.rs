//! The actor as a ROS 2 node: `RunTask` goals become root tasks (several at
//! once, interleaved), a cancelled goal stops its root task and its command
//! on the robot, `SetPaused` pauses and resumes, `progress` is published on
//! every change, and everything notable goes to `/rosout`.
//!
//! Two threads: the ROS side (an async loop over the action server, the
//! pause service and the actor's answers) and the actor's loop, which alone
//! owns the actor; they talk over channels, and the ROS side wakes the
//! platform's wait when new work arrives.

use crate::bindings::Bindings;
use crate::error::Ros2Error;
use crate::msgs::*;
use crate::names;
use crate::node::{self, action_server_qos, Logger};
use crate::platform::{Ros2Platform, Waker};
use crate::reply::{ActionGates, Asker, ReplyGate};
use futures::channel::mpsc as amp;
use futures::future::LocalBoxFuture;
use futures::stream::FuturesUnordered;
use futures::{select, FutureExt, StreamExt};
use futures_timer::Delay;
use opmodel::{Domain, Seconds, Utility};
use rae::{Actor, ActorSettings, Platform, RunReport};
use ros2_client::action::{AsyncActionServer, ExecutingGoalHandle, GoalEndStatus, NewGoalHandle};
use ros2_client::action_msgs::GoalId;
use ros2_client::{ActionTypeName, MessageTypeName, ServiceMapping, ServiceTypeName};
use std::collections::{BTreeMap, HashMap};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, Sender};
use std::time::Duration;

/// Where the actor node lives and how it paces itself.
#[derive(Clone, Debug)]
pub struct ServeOptions {
    /// Namespace of `run_task`, `set_paused`, `progress` (default `/rae`).
    pub namespace: String,
    /// Stop once this many goals have ended (for tests and benchmarks;
    /// `None`: serve until stopped).
    pub max_goals: Option<usize>,
    /// Told once the actor's servers exist (a launcher's "ready" line).
    pub ready: Option<Sender<()>>,
}

impl Default for ServeOptions {
    fn default() -> Self {
        ServeOptions { namespace: "/rae".into(), max_goals: None, ready: None }
    }
}

/// What a served session did.
pub struct Served<D: Domain> {
    /// The actor's report over every root task.
    pub report: RunReport<D>,
    /// Goals accepted.
    pub goals: usize,
    /// Goals that ended (succeeded, failed or cancelled) before the stop;
    /// the others were open and ended aborted.
    pub ended: usize,
}

enum ToActor<D: Domain> {
    Goal { id: GoalId, task: D::Task },
    Cancel { id: GoalId },
    Pause(bool),
}

enum ToRos {
    Feedback { id: GoalId, feedback: RunTaskFeedback },
    Result { id: GoalId, status: GoalEndStatus, result: RunTaskResult },
}

/// The hex form of a goal id.
fn hex(id: &GoalId) -> String {
    id.uuid.simple().to_string()
}

/// What a domain adds to each RunTask result's `report_json`: keys of its
/// own (what was collected, ...), from the belief when the root ended.
pub type Summary<'a, D> =
    dyn Fn(&<D as Domain>::State) -> serde_json::Map<String, serde_json::Value> + Sync + 'a;

/// The keys of every RunTask result's `report_json` and what each holds,
/// in the order written (a domain's [`Summary`] adds its own after them).
pub const RESULT_KEYS: [(&str, &str); 11] = [
    ("root", "the root task's index in the actor's run"),
    ("task", "the root task (Rust debug form)"),
    (
        "outcome",
        "`succeeded`, `failed`, `cancelled`, `aborted` (the actor shut down) or `rejected`",
    ),
    (
        "reason",
        "why it did not succeed (the failure, or why the goal was refused); `null` on success",
    ),
    ("started", "when it started, s on the actor's clock"),
    ("ended", "when it ended, s on the actor's clock (`null`: it never ran)"),
    ("utility", "its utility (the paper's Eq. 1 over what it did)"),
    (
        "commands",
        "every command it dispatched: the command, when, whether ok, timed out or refused",
    ),
    ("decisions", "every choice between method instances: task, time, candidates, chosen, by whom"),
    (
        "problems",
        "what went wrong without stopping the run (`kind` names it, `message` says why): this \
         root's and those of no root",
    ),
    ("summary_of", "the domain whose keys follow (empty: none)"),
];

/// Serve until `stop` is set (or `max_goals` goals have ended).
#[allow(clippy::too_many_arguments)]
pub fn serve<D: Domain, B: Bindings<D>>(
    domain: &D,
    utility: Utility,
    settings: ActorSettings,
    platform: Ros2Platform<D, B>,
    state: D::State,
    opts: &ServeOptions,
    stop: &AtomicBool,
) -> Result<Served<D>, Ros2Error> {
    let none = |_: &D::State| serde_json::Map::new();
    serve_with(domain, utility, settings, platform, state, opts, stop, "", &none)
}

/// [`serve`], each result's report carrying the domain's `summary` (named `domain_name`).
#[allow(clippy::too_many_arguments)]
pub fn serve_with<D: Domain, B: Bindings<D>>(
    domain: &D,
    utility: Utility,
    settings: ActorSettings,
    mut platform: Ros2Platform<D, B>,
    state: D::State,
    opts: &ServeOptions,
    stop: &AtomicBool,
    domain_name: &str,
    summary: &Summary<'_, D>,
) -> Result<Served<D>, Ros2Error> {
    let summary = Summarised { name: domain_name, of: summary };
    let ns = opts.namespace.trim_end_matches('/').to_string();
    let logger = platform.logger();
    let waker = platform.waker();
    let ros_err = |what: &str, e: &dyn std::fmt::Debug| Ros2Error::Ros(format!("{what}: {e:?}"));
    let ros = platform.node_mut();
    let gates = ros.action_gates(&format!("{ns}/run_task"));
    let paused_gate = ros.service_gate(&format!("{ns}/set_paused"));
    let node = &mut ros.node;
    let run_task = node
        .create_action_server::<RunTaskGoal, RunTaskResult, RunTaskFeedback>(
            ServiceMapping::Enhanced,
            &node::name(&format!("{ns}/run_task"))?,
            &ActionTypeName::new("rae_interfaces", "RunTask"),
            action_server_qos(),
        )
        .map_err(|e| ros_err("RunTask server", &e))?;
    let paused = node
        .create_server::<SetPausedRequest, SetPausedResponse>(
            ServiceMapping::Enhanced,
            &node::name(&format!("{ns}/set_paused"))?,
            &ServiceTypeName::new("rae_interfaces", "SetPaused"),
            node::reliable(10),
            node::reliable(10),
        )
        .map_err(|e| ros_err("SetPaused server", &e))?;
    let topic = node
        .create_topic(
            &node::name(&format!("{ns}/progress"))?,
            MessageTypeName::new("rae_interfaces", "Progress"),
            &node::reliable(10),
        )
        .map_err(|e| ros_err("progress topic", &e))?;
    let progress = node
        .create_publisher::<Progress>(&topic, None)
        .map_err(|e| ros_err("progress publisher", &e))?;
    let mut actor = Actor::new(domain, utility, settings, platform, state)?;
    let (to_actor, inbox) = mpsc::channel();
    let (to_ros, outbox) = amp::unbounded();
    let ros_done = AtomicBool::new(false);
    logger.info(&format!("the actor serves {ns}/run_task"));
    if let Some(ready) = &opts.ready {
        let _ = ready.send(());
    }
    std::thread::scope(|s| {
        let ros = s.spawn(|| {
            let server = AsyncActionServer::new(run_task);
            let side = RosSide {
                domain,
                server: &server,
                paused: &paused,
                gates,
                paused_gate,
                to_actor,
                waker,
                logger: logger.clone(),
            };
            futures::executor::block_on(side.run(outbox, &ros_done));
        });
        let mut lp = ActorLoop {
            goals: BTreeMap::new(),
            events: BTreeMap::new(),
            seen: 0,
            accepted: 0,
            ended: 0,
            last: HashMap::new(),
        };
        let pause = |p: &mut Ros2Platform<D, B>, paused| p.pause_robot_clock(paused);
        let out =
            lp.run(&mut actor, &inbox, &to_ros, &progress, &logger, opts, stop, pause, &summary);
        ros_done.store(true, Ordering::Release);
        let _ = ros.join();
        out.map(|()| (lp.accepted, lp.ended))
    })
    .map(|(goals, ended)| Served { report: actor.into_report(), goals, ended })
}

struct RosSide<'a, D: Domain> {
    domain: &'a D,
    server: &'a AsyncActionServer<RunTaskGoal, RunTaskResult, RunTaskFeedback>,
    paused: &'a ros2_client::Server<SetPausedRequest, SetPausedResponse>,
    /// Replies wait for the asker's reply readers (see `crate::reply`).
    gates: ActionGates,
    paused_gate: ReplyGate,
    to_actor: Sender<ToActor<D>>,
    waker: Waker<D>,
    logger: Logger,
}

impl<D: Domain> RosSide<'_, D> {
    /// The domain's own checks of a task (ids in range, ...); a panic in
    /// them counts as a refusal.
    fn valid(&self, task: D::Task) -> Result<D::Task, String> {
        let checked = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            self.domain.check_task(&task)
        }));
        match checked {
            Ok(Ok(())) => Ok(task),
            Ok(Err(invalid)) => Err(format!("task {task:?}: {invalid}")),
            Err(_) => Err(format!("task {task:?}: the domain's check panicked")),
        }
    }

    async fn run(self, mut outbox: amp::UnboundedReceiver<ToRos>, done: &AtomicBool) {
        let me = &self;
        let mut handles: BTreeMap<GoalId, ExecutingGoalHandle<RunTaskGoal>> = BTreeMap::new();
        // Replies waiting at their gates, each beside the others and beside
        // new goals, cancels and pauses (see `crate::reply`).
        let mut replies: FuturesUnordered<LocalBoxFuture<'_, Replied<D>>> = FuturesUnordered::new();
        while !done.load(Ordering::Acquire) {
            select! {
                g = me.server.receive_new_goal().fuse() => {
                    let Ok(h) = g else { continue };
                    let Some(goal) = me.server.get_new_goal(h.clone()) else { continue };
                    let task = names::join::<D::Task>("task", &goal.task, &goal.args_json)
                        .map_err(|e| e.to_string())
                        .and_then(|t| me.valid(t));
                    replies.push(me.answer_goal(h, task).boxed_local());
                }
                c = me.server.receive_cancel_request().fuse() => {
                    let Ok(c) = c else { continue };
                    let ours: Vec<GoalId> = c.goals().filter(|g| handles.contains_key(g)).collect();
                    for &id in &ours {
                        me.logger.info(&format!("RunTask goal {} cancelled", hex(&id)));
                        let _ = me.to_actor.send(ToActor::Cancel { id });
                    }
                    me.waker.wake();
                    replies.push(async move {
                        me.gates.cancel.wait().await;
                        let _ = me.server.respond_to_cancel_requests(&c, ours.into_iter()).await;
                        Replied::Nothing
                    }.boxed_local());
                }
                r = me.paused.async_receive_request().fuse() => {
                    let Ok((req_id, req)) = r else { continue };
                    let what = if req.paused { "paused" } else { "resumed" };
                    me.logger.info(&format!("the actor is {what}"));
                    let _ = me.to_actor.send(ToActor::Pause(req.paused));
                    me.waker.wake();
                    let resp = SetPausedResponse { ok: true, message: format!("the actor is {what}") };
                    replies.push(async move {
                        me.paused_gate.wait_for(Asker::of(&req_id)).await;
                        let _ = me.paused.async_send_response(req_id, resp).await;
                        Replied::Nothing
                    }.boxed_local());
                }
                m = outbox.next() => match m {
                    Some(ToRos::Feedback { id, feedback }) => {
                        if let Some(h) = handles.get(&id).cloned() {
                            let _ = me.server.publish_feedback(h, feedback).await;
                        }
                    }
                    Some(ToRos::Result { id, status, result }) => {
                        if let Some(h) = handles.remove(&id) {
                            replies.push(async move {
                                me.gates.result.wait().await;
                                // Resolves when the client asks for the result.
                                let _ = me.server.send_result_response(h, status, result).await;
                                Replied::Nothing
                            }.boxed_local());
                        }
                    }
                    None => break,
                },
                r = replies.select_next_some() => {
                    if let Replied::Accepted { id, exec, task } = r {
                        handles.insert(id, exec);
                        me.logger.info(&format!("RunTask goal {} accepted: {task:?}", hex(&id)));
                        let _ = me.to_actor.send(ToActor::Goal { id, task });
                        me.waker.wake();
                    }
                }
                _ = Delay::new(Duration::from_millis(50)).fuse() => {
                    // Who lacks a reply reader since when (see `crate::reply`).
                    me.gates.look();
                    me.paused_gate.look();
                }
            }
        }
        // Results the actor sent as it stopped (the goals still open,
        // ended aborted) are handed over before the drain, not dropped.
        while let Ok(m) = outbox.try_recv() {
            if let ToRos::Result { id, status, result } = m {
                if let Some(h) = handles.remove(&id) {
                    replies.push(
                        async move {
                            me.gates.result.wait().await;
                            let _ = me.server.send_result_response(h, status, result).await;
                            Replied::Nothing
                        }
                        .boxed_local(),
                    );
                }
            }
        }
        // Let clients that are asking fetch results already sent (bounded).
        let drain = async { while replies.next().await.is_some() {} }.fuse();
        let timer = Delay::new(Duration::from_secs(2)).fuse();
        futures::pin_mut!(drain, timer);
        select! { _ = drain => {}, _ = timer => {} }
    }

    /// Accept or reject a new goal once its asker can read the answer.
    async fn answer_goal(
        &self,
        h: NewGoalHandle<RunTaskGoal>,
        task: Result<D::Task, String>,
    ) -> Replied<D> {
        self.gates.goal.wait().await;
        match task {
            Err(e) => {
                self.logger.error(&format!("RunTask goal rejected: {e}"));
                // A goal response has no room for a reason: the goal is
                // accepted and ends at once, its result saying why
                // (outcome "rejected").
                let Ok(acc) = self.server.accept_goal(h).await else { return Replied::Nothing };
                let Ok(exec) = self.server.start_executing_goal(acc).await else {
                    return Replied::Nothing;
                };
                self.gates.result.wait().await;
                let _ = self
                    .server
                    .send_result_response(exec, GoalEndStatus::Aborted, rejected(&e))
                    .await;
                Replied::Nothing
            }
            Ok(task) => {
                let id = h.goal_id();
                let Ok(acc) = self.server.accept_goal(h).await else { return Replied::Nothing };
                let Ok(exec) = self.server.start_executing_goal(acc).await else {
                    return Replied::Nothing;
                };
                Replied::Accepted { id, exec, task }
            }
        }
    }
}

/// What a reply that waited at its gate leaves to do.
enum Replied<D: Domain> {
    /// A goal accepted and executing: the actor gets its task.
    Accepted { id: GoalId, exec: ExecutingGoalHandle<RunTaskGoal>, task: D::Task },
    /// Nothing more.
    Nothing,
}

struct ActorLoop {
    goals: BTreeMap<usize, GoalId>,
    /// Roots started by events, followed on the progress topic only.
    events: BTreeMap<usize, ()>,
    /// Roots seen so far (event roots are found past this).
    seen: usize,
    accepted: usize,
    ended: usize,
    last: HashMap<usize, (RunTaskFeedback, &'static str)>,
}

impl ActorLoop {
    #[allow(clippy::too_many_arguments)]
    fn run<D: Domain, P: Platform<D>>(
        &mut self,
        actor: &mut Actor<'_, D, P>,
        inbox: &Receiver<ToActor<D>>,
        to_ros: &amp::UnboundedSender<ToRos>,
        progress: &ros2_client::Publisher<Progress>,
        logger: &Logger,
        opts: &ServeOptions,
        stop: &AtomicBool,
        mut on_pause: impl FnMut(&mut P, bool),
        summary: &Summarised<'_, D>,
    ) -> Result<(), Ros2Error> {
        let mut cancelled: Vec<usize> = Vec::new();
        while !stop.load(Ordering::Acquire) && opts.max_goals.is_none_or(|m| self.ended < m) {
            while let Ok(m) = inbox.try_recv() {
                match m {
                    ToActor::Goal { id, task } => {
                        let root = actor.submit(task);
                        self.goals.insert(root, id);
                        self.accepted += 1;
                    }
                    ToActor::Cancel { id } => {
                        if let Some((&root, _)) = self.goals.iter().find(|(_, g)| **g == id) {
                            if actor.cancel_root(root, "its RunTask goal was cancelled") {
                                cancelled.push(root);
                            }
                        }
                    }
                    ToActor::Pause(p) => {
                        actor.set_paused(p);
                        // The robot's clock stands still while the actor does.
                        on_pause(actor.platform_mut(), p);
                    }
                }
            }
            let now = actor.platform().now();
            // Wake at least every half second (robot time) to look at new work.
            actor.step_until(Seconds(now.0 + 0.5))?;
            self.report(actor, to_ros, progress, logger, &cancelled, summary);
        }
        // Stopped: goals still open end aborted, with what they did (a
        // root that ended meanwhile keeps its own outcome).
        for (&root, &id) in &self.goals {
            if !actor.root_ended(root) {
                actor.cancel_root(root, "the actor is shutting down");
            }
            let result = result_of(actor, root, "aborted", summary);
            let _ =
                to_ros.unbounded_send(ToRos::Result { id, status: GoalEndStatus::Aborted, result });
        }
        self.goals.clear();
        Ok(())
    }

    /// Publish what changed: feedback and progress of open goals, results
    /// of ended ones.
    fn report<D: Domain, P: Platform<D>>(
        &mut self,
        actor: &Actor<'_, D, P>,
        to_ros: &amp::UnboundedSender<ToRos>,
        progress: &ros2_client::Publisher<Progress>,
        logger: &Logger,
        cancelled: &[usize],
        summary: &Summarised<'_, D>,
    ) {
        let now = actor.platform().now().0;
        let roots = actor.report().roots.len();
        for root in self.seen..roots {
            if actor.report().roots[root].event {
                self.events.insert(root, ());
            }
        }
        self.seen = roots;
        let mut finished = Vec::new();
        let followed: Vec<(usize, Option<GoalId>)> = self
            .goals
            .iter()
            .map(|(&r, &g)| (r, Some(g)))
            .chain(self.events.keys().map(|&r| (r, None)))
            .collect();
        for (root, id) in followed {
            let feedback = feedback_of(actor, root);
            let ended = actor.root_ended(root);
            let state = if ended {
                let r = &actor.report().roots[root];
                if cancelled.contains(&root) {
                    "cancelled"
                } else if r.outcome.as_ref().is_some_and(|o| o.is_ok()) {
                    "succeeded"
                } else {
                    "failed"
                }
            } else if actor.paused() {
                "paused"
            } else if feedback.stack.is_empty() && feedback.last_command.is_empty() {
                "queued"
            } else {
                "running"
            };
            let changed = self.last.get(&root) != Some(&(feedback.clone(), state));
            if ended || changed {
                let task = format!("{:?}", actor.report().roots[root].record.root);
                let _ = progress.publish(Progress {
                    goal_id: id.as_ref().map(hex).unwrap_or_default(),
                    root: root as u32,
                    task,
                    state: state.into(),
                    stack: feedback.stack.clone(),
                    last_command: feedback.last_command.clone(),
                    last_outcome: feedback.last_outcome.clone(),
                    utility_so_far: feedback.utility_so_far,
                    time: now,
                });
            }
            let fed = self.last.get(&root).map(|(f, _)| f) == Some(&feedback);
            if !ended {
                self.last.insert(root, (feedback.clone(), state));
            }
            let Some(id) = id else {
                if ended {
                    finished.push(root);
                }
                continue;
            };
            if ended {
                let status = match state {
                    "succeeded" => GoalEndStatus::Succeeded,
                    "cancelled" => GoalEndStatus::Canceled,
                    _ => GoalEndStatus::Aborted,
                };
                let result = result_of(actor, root, state, summary);
                logger.info(&format!(
                    "root task {root} (goal {}) {state}, utility {:.3}",
                    hex(&id),
                    result.utility
                ));
                let _ = to_ros.unbounded_send(ToRos::Result { id, status, result });
                finished.push(root);
            } else if changed && !fed {
                let _ = to_ros.unbounded_send(ToRos::Feedback { id, feedback });
            }
        }
        for root in finished {
            self.last.remove(&root);
            if self.goals.remove(&root).is_some() {
                self.ended += 1;
            }
            self.events.remove(&root);
        }
    }
}

fn shown<T: serde::Serialize + std::fmt::Debug>(v: &T) -> String {
    match names::split(v) {
        Ok((name, args)) if args == "null" => name,
        Ok((name, args)) => format!("{name} {args}"),
        Err(_) => format!("{v:?}"),
    }
}

fn feedback_of<D: Domain, P: Platform<D>>(actor: &Actor<'_, D, P>, root: usize) -> RunTaskFeedback {
    let (last_command, last_outcome) = match actor.last_command(root) {
        Some((c, how)) => (shown(c), how.to_string()),
        None => (String::new(), String::new()),
    };
    RunTaskFeedback {
        stack: actor.stack(root).iter().map(shown).collect(),
        last_command,
        last_outcome,
        utility_so_far: actor.utility_so_far(root),
    }
}

/// A domain's summary and its name.
struct Summarised<'a, D: Domain> {
    name: &'a str,
    of: &'a Summary<'a, D>,
}

/// `v` with a negative zero made positive (a `-0.000` utility reads as a loss).
fn unsigned_zero(v: f64) -> f64 {
    if v == 0.0 {
        0.0
    } else {
        v
    }
}

/// The result of a goal refused for `why` (it never ran).
fn rejected(why: &str) -> RunTaskResult {
    let mut json = serde_json::Map::new();
    for (key, _) in RESULT_KEYS {
        let v = match key {
            "outcome" => "rejected".into(),
            "reason" => why.into(),
            "utility" => 0.0.into(),
            "commands" | "decisions" | "problems" => serde_json::Value::Array(Vec::new()),
            "summary_of" => "".into(),
            _ => serde_json::Value::Null,
        };
        json.insert(key.to_string(), v);
    }
    let report_json = serde_json::Value::Object(json).to_string();
    RunTaskResult { outcome: "rejected".into(), utility: 0.0, report_json }
}

fn result_of<D: Domain, P: Platform<D>>(
    actor: &Actor<'_, D, P>,
    root: usize,
    outcome: &str,
    summary: &Summarised<'_, D>,
) -> RunTaskResult {
    let report = actor.report();
    let r = &report.roots[root];
    let commands: Vec<_> = report.commands.iter().filter(|c| c.root == root).collect();
    let decisions: Vec<_> = report
        .decisions
        .iter()
        .filter(|d| d.root == root)
        .map(|d| {
            serde_json::json!({ "task": format!("{:?}", d.task), "at": d.at.0,
            "candidates": d.candidates, "chosen": d.chosen, "by": d.by, "rollouts": d.rollouts })
        })
        .collect();
    // This root's problems and those of no root.
    let problems: Vec<serde_json::Value> = report
        .problems
        .iter()
        .filter_map(|p| serde_json::to_value(p).ok())
        .filter(|p| p.get("root").is_none_or(|r| r.as_u64() == Some(root as u64)))
        .collect();
    let utility = unsigned_zero(r.utility);
    let values = [
        serde_json::json!(root),
        format!("{:?}", r.record.root).into(),
        outcome.into(),
        r.outcome.as_ref().and_then(|o| o.as_ref().err()).map(|f| format!("{f}")).into(),
        r.started.0.into(),
        r.ended.map(|t| t.0).into(),
        utility.into(),
        serde_json::json!(commands),
        decisions.into(),
        problems.into(),
        summary.name.into(),
    ];
    let mut json: serde_json::Map<String, serde_json::Value> =
        RESULT_KEYS.iter().map(|(k, _)| k.to_string()).zip(values).collect();
    json.extend((summary.of)(actor.state()));
    let report_json = serde_json::Value::Object(json).to_string();
    RunTaskResult { outcome: outcome.into(), utility, report_json }
}
