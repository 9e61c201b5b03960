//! End to end over ROS 2: robot-sim serves trial 1.1 and the actor, on a
//! `Ros2Platform` with Mobipick's bindings, collects every object. DDS
//! traffic stays in a network namespace of its own: the test re-runs
//! itself inside `unshare -n` (loopback only) and fails after 60 s.

mod common;

use mobipick::{Command, Mobipick, Scenario, Task};
use mobipick_ros2::{serve_robot, MobipickBindings, RobotConfig, RobotSimOptions, RobotSimSummary};
use rae::{Actor, ActorSettings, CommandId, Mode, Platform, PlatformError, RunReport, Status};
use rae_ros2::msgs::{CommandFeedback, CommandGoal, CommandResult};
use rae_ros2::node::{self, action_client_qos};
use rae_ros2::{names, Ros2Platform, RosNode};
use ros2_client::action::ActionClient;
use ros2_client::action_msgs::GoalStatusEnum;
use ros2_client::{ActionTypeName, ServiceMapping};
use std::collections::HashMap;
use std::process::Command as Process;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Set in the run inside the network namespace.
const INNER: &str = "MOBIPICK_ROS2_E2E_INNER";
/// This test's name (the inner run selects it exactly).
const NAME: &str = "trial_1_1_runs_to_its_end_over_ros2";
/// The whole test's bound, wall seconds.
const BOUND: Duration = Duration::from_secs(60);
/// Simulated seconds per wall second (the trial takes about 750 s).
const SPEEDUP: f64 = 100.0;

#[test]
fn trial_1_1_runs_to_its_end_over_ros2() {
    if std::env::var_os(INNER).is_some() {
        return inner();
    }
    let exe = std::env::current_exe().expect("the test binary's path");
    let script = r#"ip link set lo up && exec "$0" --exact "$1" --nocapture --test-threads=1"#;
    let mut child = Process::new("unshare")
        .args(["-n", "sh", "-c", script])
        .arg(&exe)
        .arg(NAME)
        .env(INNER, "1")
        .spawn()
        .expect("unshare runs (util-linux, as root)");
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("the child can be waited for") {
            break s;
        }
        if start.elapsed() > BOUND {
            let _ = child.kill();
            let _ = child.wait();
            panic!("the end-to-end run did not end within {} s", BOUND.as_secs());
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(status.success(), "the run inside the network namespace failed: {status}");
}

/// Sets the stop flag when dropped, so that robot-sim ends whatever happens.
struct StopOnDrop<'a>(&'a AtomicBool);

impl Drop for StopOnDrop<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Release);
    }
}

fn inner() {
    let wall = Instant::now();
    let sc = common::trial_1_1();
    let domain = sc.domain();
    let mut cfg = RobotConfig::default_config();
    cfg.use_sim_time = true;
    cfg.domain_id = Some(23);
    let stop = AtomicBool::new(false);
    let (report, actor_clock, summary) = std::thread::scope(|s| {
        let robot = s.spawn(|| {
            let opts = RobotSimOptions { speedup: SPEEDUP, ..RobotSimOptions::for_scenario(&sc) };
            serve_robot(&sc, &cfg, opts, &stop)
        });
        let (report, clock) = {
            let _stop = StopOnDrop(&stop);
            let (report, clock, mut platform) = act(&sc, &domain, &cfg, wall);
            concurrent_goals(cfg.domain_id(None).unwrap_or_else(|e| panic!("{e}")), &domain);
            concurrent_commands(&mut platform, &domain);
            (report, clock)
        };
        let stopping = Instant::now();
        let summary = robot
            .join()
            .expect("robot-sim did not panic")
            .unwrap_or_else(|e| panic!("robot-sim: {e}"));
        let stop_s = stopping.elapsed().as_secs_f64();
        assert!(stop_s < 5.0, "robot-sim took {stop_s:.1} s to stop");
        (report, clock, summary)
    });
    check(&report, actor_clock, &summary, domain.layout.target);
    eprintln!(
        "trial 1.1 over ROS 2: {} commands, collected {:?}, {:.0} simulated s in {:.1} wall s",
        report.commands.len(),
        summary.collected_names,
        summary.sim_time_s,
        wall.elapsed().as_secs_f64()
    );
}

/// The actor on a ROS 2 platform runs the root task to its end.
fn act(
    sc: &Scenario,
    domain: &Mobipick,
    cfg: &RobotConfig,
    wall: Instant,
) -> (RunReport<Mobipick>, f64, Platform2) {
    let bindings = MobipickBindings::new(cfg, domain).unwrap_or_else(|e| panic!("{e}"));
    let settings = bindings.config().platform_settings();
    let id = cfg.domain_id(None).unwrap_or_else(|e| panic!("{e}"));
    let ros = RosNode::new(&cfg.actor_namespace, "actor", id).unwrap_or_else(|e| panic!("{e}"));
    let platform = Ros2Platform::new(ros, bindings, settings).unwrap_or_else(|e| panic!("{e}"));
    platform.wait_for_robot(cfg.wait_robot_s).unwrap_or_else(|e| panic!("{e}"));
    let actor_settings =
        ActorSettings { plan_beside: true, seed: sc.seed, ..ActorSettings::new(Mode::First) };
    let mut actor =
        Actor::new(domain, sc.utility(), actor_settings, platform, domain.initial_state())
            .unwrap_or_else(|e| panic!("{e}"));
    actor.submit(Task::CollectAllObjs(domain.robot));
    while actor.step().unwrap_or_else(|e| panic!("the actor: {e}")) {
        assert!(wall.elapsed() < BOUND, "the actor is still running after {} s", BOUND.as_secs());
    }
    let clock = actor.platform().now().0;
    let (report, platform) = actor.into_parts();
    (report, clock, platform)
}

type Platform2 = Ros2Platform<Mobipick, MobipickBindings>;

type CommandClient = ActionClient<CommandGoal, CommandResult, CommandFeedback>;

/// Poll `read` until `done` or `within`, handing each response to `each`.
fn poll<T>(within: Duration, mut read: impl FnMut() -> Option<T>, mut each: impl FnMut(T) -> bool) {
    let until = Instant::now() + within;
    while Instant::now() < until {
        match read() {
            Some(x) => {
                if each(x) {
                    return;
                }
            }
            None => std::thread::sleep(Duration::from_millis(2)),
        }
    }
}

/// Several goals at once on one server, from one client that sorts the
/// responses by request (ros2-client's own async calls drop responses for
/// other requests): each ends on its own time, a cancelled one ends as
/// cancelled, an undecodable one is rejected.
fn concurrent_goals(domain_id: u16, domain: &Mobipick) {
    let mut ros = RosNode::new("/rae", "probe", domain_id).unwrap_or_else(|e| panic!("{e}"));
    let name = node::name("/mobipick/wait").unwrap_or_else(|e| panic!("{e}"));
    let ty = ActionTypeName::new("rae_interfaces", "Command");
    let client: CommandClient = ros
        .node
        .create_action_client(ServiceMapping::Enhanced, &name, &ty, action_client_qos())
        .unwrap_or_else(|e| panic!("{e:?}"));
    let node = &ros.node;
    let until = std::time::Instant::now() + Duration::from_secs(10);
    let discovered = node::wait_for_action_server(node, &client, until);
    assert!(discovered, "/mobipick/wait not found");
    let goal = |robot: u8, secs: u16| {
        let (name, args_json) =
            names::split(&Command::Wait(mobipick::Robot(robot), secs)).expect("a variant");
        CommandGoal { name, args_json }
    };
    let r = domain.robot.0;
    let labels = ["long", "short", "cancelled", "foreign"];
    let goals = [goal(r, 40), goal(r, 20), goal(r, 3000), goal(9, 1)];
    let sent: Vec<_> = goals
        .into_iter()
        .map(|g| client.send_goal(g).unwrap_or_else(|e| panic!("{e:?}")))
        .collect();
    let mut accepted = HashMap::new();
    poll(
        Duration::from_secs(5),
        || client.goal_client().receive_response().unwrap_or_else(|e| panic!("{e:?}")),
        |(req, resp)| {
            let i = sent.iter().position(|(q, _)| *q == req).expect("a response to one of ours");
            accepted.insert(labels[i], resp.accepted);
            accepted.len() == labels.len()
        },
    );
    let want: HashMap<_, _> = labels.iter().map(|&l| (l, l != "foreign")).collect();
    assert_eq!(accepted, want);
    let started = Instant::now();
    let asked: Vec<_> = sent[..3]
        .iter()
        .map(|(_, g)| client.request_result(*g).unwrap_or_else(|e| panic!("{e:?}")))
        .collect();
    std::thread::sleep(Duration::from_millis(50));
    client.cancel_goal(sent[2].1).unwrap_or_else(|e| panic!("{e:?}"));
    let mut ends = Vec::new();
    poll(
        Duration::from_secs(10),
        || client.result_client().receive_response().unwrap_or_else(|e| panic!("{e:?}")),
        |(req, resp)| {
            let i = asked.iter().position(|q| *q == req).expect("a result we asked for");
            ends.push((labels[i], resp.status, resp.result, started.elapsed()));
            ends.len() == 3
        },
    );
    let order: Vec<&str> = ends.iter().map(|e| e.0).collect();
    assert_eq!(order, ["cancelled", "short", "long"], "{ends:?}");
    assert_eq!(ends[0].1, GoalStatusEnum::Canceled);
    assert!(!ends[0].2.ok);
    for (label, status, result, _) in &ends[1..] {
        assert_eq!(*status, GoalStatusEnum::Succeeded, "{label}");
        let obs: Vec<mobipick::Observation> =
            names::observations(&result.observations_json).expect("observations");
        assert!(
            result.ok && obs == vec![mobipick::Observation::EStop(false)],
            "{label}: {result:?}"
        );
    }
    // 40 simulated s are 0.4 wall s: the two waits ran side by side.
    assert!(ends[2].3 < Duration::from_millis(1500), "{ends:?}");
}

/// The same through the actor's platform: commands at once on one server
/// end on their own time, a cancelled one never reports, an undecodable
/// one is refused.
fn concurrent_commands(p: &mut Platform2, domain: &Mobipick) {
    let r = domain.robot;
    let ids = [CommandId(9001), CommandId(9002), CommandId(9003), CommandId(9004)];
    let [long, short, cancelled, foreign] = ids;
    let commands = [
        Command::Wait(r, 40),
        Command::Wait(r, 20),
        Command::Wait(r, 3000),
        Command::Wait(mobipick::Robot(9), 1),
    ];
    for (id, c) in ids.iter().zip(&commands) {
        p.dispatch(*id, c).unwrap_or_else(|e| panic!("{e}"));
    }
    let started = Instant::now();
    let (mut ends, mut refused) = (Vec::new(), Vec::new());
    let mut cancel_sent = false;
    while (ends.len() < 2 || refused.is_empty()) && started.elapsed() < Duration::from_secs(10) {
        if !cancel_sent && started.elapsed() > Duration::from_millis(100) {
            // Accepted by now (that takes milliseconds), and still running.
            p.cancel(cancelled);
            cancel_sent = true;
        }
        match p.wait(p.now() + opmodel::Seconds(1.0)) {
            Ok(Some(Status::Done { id, ok, observations })) => {
                assert!(ok, "#{} failed", id.0);
                assert_eq!(observations, vec![mobipick::Observation::EStop(false)]);
                ends.push((id, started.elapsed()));
            }
            Ok(Some(other)) => panic!("{other:?}"),
            Ok(None) => {}
            Err(PlatformError::Refused { id, why }) => refused.push((id, why)),
            Err(e) => panic!("{e}"),
        }
    }
    let order: Vec<CommandId> = ends.iter().map(|e| e.0).collect();
    assert_eq!(order, vec![short, long], "the shorter wait ends first: {ends:?}");
    assert!(ends[1].1 < Duration::from_millis(1500), "{ends:?}");
    assert_eq!(refused.len(), 1, "{refused:?}");
    assert_eq!(refused[0].0, foreign.0);
    assert!(refused[0].1.contains("rejected"), "{refused:?}");
    // Nothing more comes: the cancelled goal's end is not reported.
    let until = p.now() + opmodel::Seconds(30.0);
    while p.now() < until {
        match p.wait(until) {
            Ok(None) => {}
            Ok(Some(s)) => panic!("after the cancel: {s:?}"),
            Err(e) => panic!("after the cancel: {e}"),
        }
    }
}

fn check(
    report: &RunReport<Mobipick>,
    actor_clock: f64,
    summary: &RobotSimSummary,
    target: mobipick::TableId,
) {
    let root = &report.roots[0];
    assert!(!root.event);
    assert_eq!(root.outcome, Some(Ok(())), "collect_all_objs failed: {:?}", report.problems);
    // The robot's own faults (a failed drive or grasp, named with their
    // command) are reported; nothing else may be.
    let others: Vec<_> =
        report.problems.iter().filter(|p| !matches!(p, rae::Problem::Failed { .. })).collect();
    assert!(others.is_empty(), "{others:?}");
    // Every command went to a server and ended there: none refused, none timed out.
    for c in &report.commands {
        assert!(
            c.refused.is_none() && !c.timed_out && c.ok.is_some(),
            "{:?}: ok {:?}, timed out {}, refused {:?}",
            c.command,
            c.ok,
            c.timed_out,
            c.refused
        );
    }
    // The actor's commands, then twice three waits at once (one cancelled)
    // and one refused.
    assert_eq!(summary.rejected, 2);
    assert_eq!(summary.accepted, report.commands.len() + 6);
    assert_eq!(summary.canceled, 2);
    // Tools were delivered, and the actor saw each place on the target table.
    assert!(!summary.collected.is_empty(), "no tool reached the target table: {:?}", summary.log);
    let placed = report
        .commands
        .iter()
        .filter(|c| {
            matches!(c.command, Command::Place(_, _, tb) if tb == target) && c.ok == Some(true)
        })
        .count();
    assert!(placed >= 1, "no successful place on the target table");
    assert!(
        root.reward > 0.0 && root.utility > 0.0,
        "reward {} utility {}",
        root.reward,
        root.utility
    );
    // The world placed on the target table exactly as often as the actor saw it succeed.
    let name = "on target_table";
    let world_placed = summary
        .log
        .iter()
        .filter(|h| h.what.starts_with("placed") && h.what.ends_with(name))
        .count();
    assert_eq!(world_placed, placed, "{:?}", summary.log);
    assert_eq!(summary.log_len, summary.log.len());
    // The actor ran on the robot's simulated clock.
    assert!(
        actor_clock > 100.0 && actor_clock <= summary.sim_time_s,
        "{actor_clock} vs {}",
        summary.sim_time_s
    );
}
