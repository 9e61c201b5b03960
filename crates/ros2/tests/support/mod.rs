//! Shared by the bridge's tests and its latency benchmark: a one-command
//! domain (`Echo`), a Rust `Command` action server answering it, a Rust
//! `RunTask` client, and re-running a test inside a network namespace.

#![allow(dead_code)]

use futures::{select, FutureExt, StreamExt};
use opmodel::{Context, Domain, Method, Rng, Sampled, Seconds};
use rae::{ActorSettings, Mode};
use rae_ros2::msgs::*;
use rae_ros2::node::{action_client_qos, action_server_qos, name};
use rae_ros2::{JsonBindings, Ros2Platform, RosNode, ServeOptions, Served};
use ros2_client::action::{AsyncActionServer, GoalEndStatus};
use ros2_client::{ActionTypeName, ServiceMapping};
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// Say(n): ping the robot n times.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Task {
    /// Ping n times.
    Say(u32),
    /// Ping once, with n.
    Once(u32),
}

/// The robot's one command.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Command {
    /// Ping with a number; the robot hears it.
    Ping(u32),
}

/// What the robot reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Observation {
    /// It heard this number.
    Heard(u32),
}

/// The echo domain.
pub struct Echo {
    methods: Vec<Method<Echo>>,
}

impl Echo {
    /// The domain.
    pub fn new() -> Echo {
        let say = Method::new(
            "say",
            |_: &Task| true,
            |ctx: &mut dyn Context<Echo>, t: &Task, _: &()| match t {
                Task::Say(n) => {
                    for k in 0..*n {
                        ctx.command(Command::Ping(k))?;
                    }
                    Ok(())
                }
                Task::Once(n) => ctx.command(Command::Ping(*n)),
            },
        );
        Echo { methods: vec![say] }
    }
}

impl Domain for Echo {
    type State = Vec<u32>;
    type Task = Task;
    type Command = Command;
    type Params = ();
    type Observation = Observation;
    fn methods(&self) -> &[Method<Self>] {
        &self.methods
    }
    fn model(&self, _c: &Command, _s: &mut Vec<u32>, _rng: &mut Rng) -> Sampled {
        Sampled { ok: true, cost: opmodel::Seconds(1.0), label: opmodel::Label::OK }
    }
    fn reward(&self, _c: &Command, ok: bool, _s: &Vec<u32>) -> f64 {
        if ok {
            1.0
        } else {
            0.0
        }
    }
    fn observe(&self, s: &mut Vec<u32>, o: &Observation) {
        let Observation::Heard(n) = o;
        s.push(*n);
    }
    fn timeout(&self, _c: &Command) -> Seconds {
        Seconds(5.0)
    }
    fn check_task(&self, t: &Task) -> Result<(), opmodel::Invalid> {
        match t {
            Task::Say(n) if *n > 100 => {
                Err(opmodel::Invalid::new("Say.0", format!("{n} pings: at most 100")))
            }
            _ => Ok(()),
        }
    }
}

/// Serve `/echo/command` until `stop`: every goal answers ok after `delay`
/// with `[{"Heard": n}]` (and feedback first); `Ping(666)` is rejected.
pub fn echo_robot(
    domain: u16,
    delay: Duration,
    stop: Arc<AtomicBool>,
) -> std::thread::JoinHandle<()> {
    std::thread::spawn(move || {
        let mut ros = RosNode::new("/echo", "echo_robot", domain).expect("robot node");
        let server = ros
            .node
            .create_action_server::<CommandGoal, CommandResult, CommandFeedback>(
                ServiceMapping::Enhanced,
                &name("/echo/command").expect("a valid name"),
                &ActionTypeName::new("rae_interfaces", "Command"),
                action_server_qos(),
            )
            .expect("the echo server");
        let server = AsyncActionServer::new(server);
        let mut ending = futures::stream::FuturesUnordered::new();
        futures::executor::block_on(async {
            while !stop.load(Ordering::Acquire) {
                select! {
                    g = server.receive_new_goal().fuse() => {
                        let Ok(h) = g else { continue };
                        let goal = server.get_new_goal(h.clone()).expect("the goal just received");
                        if goal.args_json.trim() == "666" {
                            let _ = server.reject_goal(h).await;
                            continue;
                        }
                        let acc = server.accept_goal(h).await.expect("accept");
                        let exec = server.start_executing_goal(acc).await.expect("execute");
                        let _ = server.publish_feedback(exec.clone(), CommandFeedback { progress: 0.5, message: "half".into() }).await;
                        let result = CommandResult {
                            ok: true,
                            observations_json: format!("[{{\"Heard\":{}}}]", goal.args_json.trim()),
                            message: String::new(),
                        };
                        let server = &server;
                        ending.push(async move {
                            futures_timer::Delay::new(delay).await;
                            let _ = server.send_result_response(exec, GoalEndStatus::Succeeded, result).await;
                        });
                    }
                    _ = ending.select_next_some() => {}
                    _ = futures_timer::Delay::new(Duration::from_millis(20)).fuse() => {}
                }
            }
        });
        drop(ros);
    })
}

/// A RunTask client on its own node.
pub struct TaskClient {
    /// The client.
    pub client: ros2_client::action::ActionClient<RunTaskGoal, RunTaskResult, RunTaskFeedback>,
    /// Its node (kept alive).
    pub ros: RosNode,
}

impl TaskClient {
    /// A client of `/rae/run_task`.
    pub fn new(domain: u16) -> TaskClient {
        let mut ros = RosNode::new("/user", "task_client", domain).expect("client node");
        let client = ros
            .node
            .create_action_client(
                ServiceMapping::Enhanced,
                &name("/rae/run_task").expect("a valid name"),
                &ActionTypeName::new("rae_interfaces", "RunTask"),
                action_client_qos(),
            )
            .expect("the RunTask client");
        // A goal sent before the server is matched would be lost (volatile).
        let until = std::time::Instant::now() + Duration::from_secs(10);
        assert!(
            rae_ros2::node::wait_for_action_server(&ros.node, &client, until),
            "the RunTask server did not appear within 10 s"
        );
        TaskClient { client, ros }
    }

    /// Send a goal and wait for its result (bounded).
    pub fn run(&self, task: &str, args: &str, within: Duration) -> Option<(bool, RunTaskResult)> {
        futures::executor::block_on(async {
            let timer = futures_timer::Delay::new(within).fuse();
            let work = async {
                let (id, resp) = self
                    .client
                    .async_send_goal(RunTaskGoal { task: task.into(), args_json: args.into() })
                    .await
                    .ok()?;
                if !resp.accepted {
                    return Some((false, RunTaskResult::default()));
                }
                let (_status, result) = self.client.async_request_result(id).await.ok()?;
                Some((true, result))
            }
            .fuse();
            futures::pin_mut!(timer, work);
            select! {
                r = work => r,
                _ = timer => None,
            }
        })
    }
}

/// Run the calling test again inside a network namespace of its own (loopback
/// only); true in the inner run, false in the outer one (which has asserted
/// the inner run's success).
pub fn in_netns(test: &str) -> bool {
    const INNER: &str = "RAE_ROS2_NETNS_INNER";
    if std::env::var_os(INNER).is_some() {
        return true;
    }
    let me = std::env::current_exe().expect("the test binary knows its path");
    let status = std::process::Command::new("unshare")
        .args(["-n", "sh", "-c", "ip link set lo up && exec \"$0\" \"$@\""])
        .arg(me)
        .args(["--exact", test, "--nocapture", "--test-threads=1"])
        .env(INNER, "1")
        .status()
        .expect("unshare runs (util-linux; the tests run as root)");
    assert!(status.success(), "the run inside the network namespace failed: {status}");
    false
}

/// The echo domain's actor served as a node on `p` until `stop` (first
/// applicable method, planning nothing).
pub fn serve_echo(
    domain: &Echo,
    p: Ros2Platform<Echo, JsonBindings<Echo>>,
    stop: &AtomicBool,
) -> Result<Served<Echo>, rae_ros2::Ros2Error> {
    let settings = ActorSettings { plan_beside: true, ..ActorSettings::new(Mode::First) };
    let utility = opmodel::Utility::success_ratio();
    rae_ros2::serve(domain, utility, settings, p, Vec::new(), &ServeOptions::default(), stop)
}
