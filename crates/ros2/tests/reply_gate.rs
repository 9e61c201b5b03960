//! A reply reaches a client whose reply reader is announced after its
//! request (the race CI hit as "no goal response"): a server that waits at
//! its `ReplyGate` delivers it, one that answers at once loses it. The
//! client here is raw DDS, so the test decides when its reader appears.

mod support;

use rae_ros2::msgs::{SetPausedRequest, SetPausedResponse};
use rae_ros2::node::{name, reliable};
use rae_ros2::reply::REPLY_WAIT;
use rae_ros2::RosNode;
use ros2_client::dds::rustdds::{
    no_key, CDRDeserializerAdapter, CDRSerializerAdapter, DomainParticipant, QosPolicies, TopicKind,
};
use ros2_client::{ServiceMapping, ServiceTypeName};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

const SERVICE: &str = "/gate_test/set_paused";

type Writer = no_key::DataWriter<SetPausedRequest, CDRSerializerAdapter<SetPausedRequest>>;
type Reader = no_key::DataReader<SetPausedResponse, CDRDeserializerAdapter<SetPausedResponse>>;

/// A client as raw DDS: its request writer at once, its reply reader later.
struct LateClient {
    dp: DomainParticipant,
    qos: QosPolicies,
    writer: Writer,
    service: String,
}

impl LateClient {
    fn new() -> LateClient {
        LateClient::on(SERVICE, "rae_interfaces::srv::dds_::SetPaused_Request_")
    }

    /// A request writer on `service` (its DDS request type `ty`).
    fn on(service: &str, ty: &str) -> LateClient {
        let dp = DomainParticipant::new(0).expect("client participant");
        let qos = QosPolicies::from(reliable(10));
        let topic = dp
            .create_topic(format!("rq{service}Request"), ty.into(), &qos, TopicKind::NoKey)
            .expect("request topic");
        let publisher = dp.create_publisher(&qos).expect("publisher");
        let writer = publisher.create_datawriter_no_key_cdr(&topic, None).expect("request writer");
        LateClient { dp, qos, writer, service: service.into() }
    }

    fn ask(&self, paused: bool) {
        // Volatile: a request written before our writer matched the server's
        // reader would be lost too (discovered, then a moment for the match).
        let topic = format!("rq{}Request", self.service);
        let found = || {
            self.dp
                .discovered_readers()
                .iter()
                .any(|r| *r.subscription_topic_data.topic_name() == topic)
        };
        assert!(eventually(Duration::from_secs(10), found), "the client found the server's reader");
        std::thread::sleep(Duration::from_millis(200));
        self.writer.write(SetPausedRequest { paused }, None).expect("request written");
    }

    fn reader(&self) -> Reader {
        let topic = self
            .dp
            .create_topic(
                format!("rr{}Reply", self.service),
                "rae_interfaces::srv::dds_::SetPaused_Response_".into(),
                &self.qos,
                TopicKind::NoKey,
            )
            .expect("reply topic");
        let subscriber = self.dp.create_subscriber(&self.qos).expect("subscriber");
        subscriber.create_datareader_no_key_cdr(&topic, None).expect("reply reader")
    }
}

/// The reply `reader` gets within `limit`, if any.
fn reply(reader: &mut Reader, limit: Duration) -> Option<SetPausedResponse> {
    let until = Instant::now() + limit;
    while Instant::now() < until {
        if let Ok(Some(s)) = reader.take_next_sample() {
            return Some(s.into_value());
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    None
}

/// Poll `cond` every 10 ms for at most `limit`; whether it held.
fn eventually(limit: Duration, mut cond: impl FnMut() -> bool) -> bool {
    let until = Instant::now() + limit;
    while Instant::now() < until {
        if cond() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    cond()
}

#[test]
fn replies_wait_for_the_askers_reader() {
    if !support::in_netns("replies_wait_for_the_askers_reader") {
        return;
    }
    let mut ros = RosNode::new("/gate_test", "server", 0).expect("server node");
    let gate = ros.service_gate(SERVICE);
    let server = ros
        .node
        .create_server::<SetPausedRequest, SetPausedResponse>(
            ServiceMapping::Enhanced,
            &name(SERVICE).expect("a ROS name"),
            &ServiceTypeName::new("rae_interfaces", "SetPaused"),
            reliable(10),
            reliable(10),
        )
        .expect("server");
    assert!(gate.open(), "no one asks yet: the gate is open");
    let request = || loop {
        if let Ok(Some(r)) = server.receive_request() {
            break r;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let answer =
        |paused: bool| SetPausedResponse { ok: paused, message: format!("paused {paused}") };

    // Answered at once, before the client's reader is known: lost.
    let first = LateClient::new();
    assert!(
        eventually(Duration::from_secs(10), || !gate.open()),
        "a request writer without a reply reader closes the gate"
    );
    first.ask(true);
    let (id, req) = request();
    assert!(req.paused);
    server.send_response(id, answer(true)).expect("response written");
    let mut late = first.reader();
    assert!(eventually(Duration::from_secs(10), || gate.open()), "its reader opens the gate");
    assert_eq!(
        reply(&mut late, Duration::from_secs(2)),
        None,
        "a reply written before the reader matched is lost (the race the gate is for)"
    );

    // Answered at the gate: the reply waits for the reader and arrives.
    let second = LateClient::new();
    assert!(eventually(Duration::from_secs(10), || !gate.open()), "a new asker closes the gate");
    second.ask(false);
    let (id, req) = request();
    assert!(!req.paused);
    std::thread::scope(|s| {
        let answered = s.spawn(|| {
            let t = Instant::now();
            let opened = futures::executor::block_on(gate.wait());
            server.send_response(id, answer(false)).expect("response written");
            (opened, t.elapsed())
        });
        std::thread::sleep(Duration::from_millis(500));
        let mut reader = second.reader();
        let (opened, waited) = answered.join().expect("the answering thread");
        assert!(opened, "the gate opened when the reader appeared");
        assert!(
            waited >= Duration::from_millis(400),
            "the reply waited for the reader: {waited:?}"
        );
        assert_eq!(
            reply(&mut reader, Duration::from_secs(5)),
            Some(answer(false)),
            "the reply arrived"
        );
    });

    // An asker that never reads replies: the wait gives up after REPLY_WAIT.
    let _mute = LateClient::new();
    assert!(eventually(Duration::from_secs(10), || !gate.open()), "a mute asker closes the gate");
    let t = Instant::now();
    assert!(!futures::executor::block_on(gate.wait()), "the gate stays shut");
    let waited = t.elapsed();
    assert!(
        waited >= REPLY_WAIT && waited < REPLY_WAIT + Duration::from_secs(2),
        "the wait is bounded by REPLY_WAIT: {waited:?}"
    );
}

fn repo() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    root.canonicalize().unwrap_or(root)
}

/// Runs `ros2/tests/asker.py TASK ARGS` (rclpy) in the ROS 2 Python
/// environment `ros2/env.sh` builds; its JSON line.
fn ask_with_rclpy(task: &str, args: &str) -> serde_json::Value {
    let root = repo();
    let env = Command::new(root.join("ros2/env.sh"))
        .current_dir(&root)
        .stderr(Stdio::inherit())
        .output()
        .expect("ros2/env.sh runs");
    let printed = String::from_utf8_lossy(&env.stdout).into_owned();
    assert!(env.status.success(), "ros2/env.sh failed: {printed}");
    let activate = printed.lines().last().unwrap_or_default().trim().to_string();
    assert!(Path::new(&activate).is_file(), "ros2/env.sh printed no activate.sh: {printed}");
    let script =
        format!(". '{activate}' && exec timeout 60 python3 ros2/tests/asker.py {task} '{args}'");
    let out = Command::new("sh")
        .args(["-c", &script])
        .current_dir(&root)
        .stderr(Stdio::inherit())
        .output()
        .expect("sh runs");
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(out.status.success(), "asker.py failed ({}): {text}", out.status);
    let line = text.lines().rev().find(|l| l.starts_with('{')).unwrap_or_default();
    serde_json::from_str(line).unwrap_or_else(|e| panic!("asker.py printed no JSON ({e}): {text}"))
}

#[test]
fn a_participant_that_never_reads_replies_delays_no_one() {
    if !support::in_netns("a_participant_that_never_reads_replies_delays_no_one") {
        return;
    }
    let stop_robot = Arc::new(AtomicBool::new(false));
    let robot = support::echo_robot(0, Duration::from_millis(10), stop_robot.clone());
    let domain = support::Echo::new();
    let ros = RosNode::new("/rae", "rae_actor", 0).expect("actor node");
    let p = rae_ros2::Ros2Platform::new(
        ros,
        rae_ros2::JsonBindings::new("/echo/command"),
        rae_ros2::PlatformSettings::default(),
    )
    .expect("platform");
    p.wait_for_robot(10.0).expect("the echo server appears");
    let stop = AtomicBool::new(false);
    // Request writers that never get a reply reader, on the actor's
    // SetPaused and send_goal services, known well before anyone asks.
    let _mute_paused =
        LateClient::on("/rae/set_paused", "rae_interfaces::srv::dds_::SetPaused_Request_");
    let _mute_goal = LateClient::on(
        "/rae/run_task/_action/send_goal",
        "rae_interfaces::action::dds_::RunTask_SendGoal_Request_",
    );
    let asked = std::thread::scope(|s| {
        let served = s.spawn(|| support::serve_echo(&domain, p, &stop));
        std::thread::sleep(REPLY_WAIT + Duration::from_secs(1));
        let asked = std::panic::catch_unwind(|| ask_with_rclpy("say", "1"));
        stop.store(true, Ordering::Release);
        served.join().expect("serve ends").expect("serve ran");
        asked
    });
    stop_robot.store(true, Ordering::Release);
    robot.join().expect("the robot thread ends");
    let asked = asked.unwrap_or_else(|p| std::panic::resume_unwind(p));
    eprintln!("replies with two mute participants about: {asked}");
    assert_eq!(asked["accepted"], true, "the goal was accepted: {asked}");
    // A reply that waited for the mute ones would take REPLY_WAIT (3 s).
    let limit = 1.5;
    for (what, s) in [
        ("SetPaused(true)", &asked["set_paused_s"][0]),
        ("SetPaused(false)", &asked["set_paused_s"][1]),
        ("the RunTask goal", &asked["goal_s"]),
    ] {
        let s = s.as_f64().unwrap_or(f64::INFINITY);
        assert!(s < limit, "{what} was answered after {s:.2} s: it waited for participants that never read replies");
    }
}
