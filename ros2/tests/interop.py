"""Interop cases: the Rust actor (`rae serve`) and simulated robot
(`rae robot-sim`) driven by the official ROS 2 Python client (rclpy).

One subcommand per case; each starts the `rae` processes it needs (logs to
files, printed on failure), waits for their ready lines, talks to them with
an rclpy node, checks, and always stops what it started. Every wait is
bounded; the whole case is bounded by --budget (SIGALRM). Exit 0 when every
check passed, 1 (with the reason) otherwise. Run with no network but
loopback, e.g.

    unshare -n sh -c 'ip link set lo up; . "$(ros2/env.sh)"; \
        python3 ros2/tests/interop.py run-task --rae target/debug/rae --repo .'
"""

import argparse
import glob
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time

import rclpy
from action_msgs.msg import GoalStatus, GoalStatusArray
from nav2_msgs.action import NavigateToPose
from rae_interfaces.action import RunTask
from rae_interfaces.msg import EStop, Event, Progress
from rae_interfaces.srv import SetPaused
from rcl_interfaces.msg import Log
from rosgraph_msgs.msg import Clock
from rclpy.action import ActionClient, ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

SPEEDUP = "50"
SEED = "7"
ROLLOUTS = "100"  # the paper's number: keeps planning short on 2 cores
NAV = "/mobipick/navigate_to_pose"
COMMAND_SERVERS = ["read_current_pose", "grasp", "perceive_table", "move_arm_to_pose",
                   "set_arm_joints", "place", "store_object", "wait"]
STATUS = {GoalStatus.STATUS_SUCCEEDED: "SUCCEEDED", GoalStatus.STATUS_ABORTED: "ABORTED",
          GoalStatus.STATUS_CANCELED: "CANCELED"}
EXPECTED_STATUS = {"succeeded": GoalStatus.STATUS_SUCCEEDED, "failed": GoalStatus.STATUS_ABORTED,
                   "cancelled": GoalStatus.STATUS_CANCELED, "aborted": GoalStatus.STATUS_ABORTED,
                   "rejected": GoalStatus.STATUS_ABORTED}


class Failed(Exception):
    """A check failed."""


def check(cond, what):
    if not cond:
        raise Failed(what)


def wait_until(cond, timeout, what, step=0.02):
    """Polls cond() until true, at most `timeout` seconds; returns its value."""
    deadline = time.monotonic() + timeout
    while True:
        v = cond()
        if v:
            return v
        if time.monotonic() > deadline:
            raise Failed(f"timed out after {timeout:.0f} s: {what}")
        time.sleep(step)


def log(msg):
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", flush=True)


# ---------------------------------------------------------------- processes

class Procs:
    """The `rae` processes of one case: started, followed, always stopped."""

    def __init__(self, rae, repo, logdir):
        self.rae, self.repo, self.logdir = rae, repo, logdir
        self.procs = []  # (name, Popen, out path, err path)

    def start(self, name, args):
        return self.start_argv(name, [self.rae] + args)

    def start_argv(self, name, argv):
        n = sum(1 for p in self.procs if p[0].split("#")[0] == name)
        name = f"{name}#{n + 1}" if n else name
        out, err = (os.path.join(self.logdir, f"{name}.{x}") for x in ("out", "err"))
        log(f"start {name}: {' '.join(argv)}")
        with open(out, "wb") as o, open(err, "wb") as e:
            p = subprocess.Popen(argv, stdout=o, stderr=e, stdin=subprocess.DEVNULL, cwd=self.repo)
        p.rae_name = name
        self.procs.append((name, p, out, err))
        return p

    def files(self, p):
        return next((o, e) for (_, q, o, e) in self.procs if q is p)

    def text(self, p, which="out"):
        o, e = self.files(p)
        with open(o if which == "out" else e, "rb") as f:
            return f.read().decode("utf-8", "replace")

    def wait_line(self, p, text, timeout):
        t0 = time.monotonic()

        def ready():
            if text in self.text(p, "out"):
                return True
            rc = p.poll()
            check(rc is None, f"{p.rae_name} exited with {rc} before printing {text!r}")
            return False

        wait_until(ready, timeout, f"{p.rae_name} did not print {text!r}", step=0.05)
        log(f"{p.rae_name} ready after {time.monotonic() - t0:.1f} s")

    def stop(self, p, grace=10.0):
        """SIGTERM, then SIGKILL after `grace` s; returns the exit code."""
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
            try:
                p.wait(grace)
            except subprocess.TimeoutExpired:
                log(f"{p.rae_name} ignored SIGTERM for {grace:.0f} s: SIGKILL")
                p.kill()
                p.wait(10)
        return p.returncode

    def stop_all(self):
        for _, p, _, _ in reversed(self.procs):
            try:
                self.stop(p, grace=5.0)
            except Exception as e:  # keep stopping the others
                print(f"stopping {p.rae_name}: {e}", file=sys.stderr)

    def dump(self, limit=12000):
        for name, p, out, err in self.procs:
            for path in (out, err):
                with open(path, "rb") as f:
                    data = f.read().decode("utf-8", "replace")
                cut = data[-limit:]
                print(f"----- {name} ({os.path.basename(path)}, exit {p.returncode}, "
                      f"{len(data)} chars{', last ' + str(limit) if len(data) > limit else ''}) -----",
                      file=sys.stderr)
                print(cut, file=sys.stderr)


# ---------------------------------------------------------------- ROS side

class Ros:
    """One rclpy node spun by a background executor; records progress and /rosout."""

    def __init__(self):
        rclpy.init()
        self.node = rclpy.create_node("rae_interop")
        self.group = ReentrantCallbackGroup()
        self.progress = []  # (monotonic, Progress)
        self.rosout = []  # Log
        self.status_ids = {}  # goal uuid hex -> (server, first seen)
        self.node.create_subscription(Progress, "/rae/progress", self._on_progress, 100,
                                      callback_group=self.group)
        # Reliable and volatile: matches the transient-local /rosout writers too.
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE)
        self.node.create_subscription(Log, "/rosout", self.rosout.append, qos, callback_group=self.group)
        self.executor = MultiThreadedExecutor(num_threads=8)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def _on_progress(self, m):
        self.progress.append((time.monotonic(), m))

    def follow_robot_goals(self, names):
        """Records every goal id the robot's servers report on their status topics."""
        qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
        for name in names:
            def seen(msg, name=name):
                for s in msg.status_list:
                    self.status_ids.setdefault(bytes(s.goal_info.goal_id.uuid).hex(), (name, time.monotonic()))
            self.node.create_subscription(GoalStatusArray, f"/mobipick/{name}/_action/status", seen, qos,
                                          callback_group=self.group)

    def progress_of(self, goal_hex=None, since=0.0):
        return [m for (t, m) in list(self.progress) if t >= since and (goal_hex is None or m.goal_id == goal_hex)]

    def run_task_client(self):
        c = ActionClient(self.node, RunTask, "/rae/run_task", callback_group=self.group)
        check(c.wait_for_server(timeout_sec=15), "no /rae/run_task action server within 15 s")
        return c

    def close(self):
        self.executor.shutdown(timeout_sec=5)
        # The spin thread must have left rcl's wait before the node goes.
        self.thread.join(timeout=5)
        self.node.destroy_node()
        rclpy.try_shutdown()


class Goal:
    """One RunTask goal: its feedback, handle and result."""

    def __init__(self, client, task, args_json):
        self.task, self.args = task, args_json
        self.feedback = []  # (monotonic, Feedback)
        self.handle = self.result_future = None
        self.sent_at = time.monotonic()
        self.sent = client.send_goal_async(RunTask.Goal(task=task, args_json=args_json),
                                           feedback_callback=self._fb)

    def _fb(self, m):
        self.feedback.append((time.monotonic(), m.feedback))

    def __str__(self):
        return f"RunTask {self.task} {self.args}"

    def response(self, timeout=15):
        """Waits for the goal response; True if accepted."""
        wait_until(self.sent.done, timeout, f"{self}: no goal response")
        self.handle = self.sent.result()
        log(f"{self}: {'accepted' if self.handle.accepted else 'rejected'} "
            f"{time.monotonic() - self.sent_at:.2f} s after sending")
        if self.handle.accepted:
            self.result_future = self.handle.get_result_async()
        return self.handle.accepted

    def accepted(self, timeout=15):
        check(self.response(timeout), f"{self}: goal rejected")
        return self

    @property
    def hex(self):
        return bytes(self.handle.goal_id.uuid).hex()

    def done(self):
        return self.result_future is not None and self.result_future.done()

    def result(self, timeout):
        """Waits for the result: (status, outcome, utility, report dict)."""
        wait_until(self.done, timeout, f"{self}: no result")
        r = self.result_future.result()
        res = r.result
        try:
            report = json.loads(res.report_json)
        except ValueError as e:
            raise Failed(f"{self}: report_json is not JSON ({e}): {res.report_json[:300]!r}")
        log(f"{self}: {STATUS.get(r.status, r.status)} outcome={res.outcome!r} utility={res.utility:.3f} "
            f"after {time.monotonic() - self.sent_at:.1f} s, {len(report.get('commands', []))} commands")
        check(EXPECTED_STATUS.get(res.outcome) == r.status,
              f"{self}: status {STATUS.get(r.status, r.status)} does not fit outcome {res.outcome!r}")
        return r.status, res.outcome, res.utility, report

    def first_feedback(self, timeout, cond=lambda f: True, what="a feedback"):
        return wait_until(lambda: next((f for (_, f) in list(self.feedback) if cond(f)), None),
                          timeout, f"{self}: {what}")


def expect(goal, timeout, status, outcome):
    st, out, util, report = goal.result(timeout)
    check(st == status and out == outcome,
          f"{goal}: expected {STATUS[status]}/{outcome!r}, got {STATUS.get(st, st)}/{out!r}; "
          f"reason: {report.get('reason')}; problems: {json.dumps(report.get('problems'))[:800]}")
    return util, report


def name_of(command):
    """`{"Move": [...]}` -> "Move"; a unit variant is its string."""
    return next(iter(command)) if isinstance(command, dict) else str(command)


def commands(report, name=None):
    cs = report.get("commands")
    check(isinstance(cs, list), f"report has no command list: {json.dumps(report)[:300]}")
    return [c for c in cs if name is None or name_of(c.get("command")) == name]


class NavServer:
    """A Python nav2_msgs/action/NavigateToPose server: accepts (or rejects)
    every goal, drives there in `delay` wall seconds with feedback, honours
    cancel requests."""

    def __init__(self, ros, mode="accept", delay=0.3):
        self.mode, self.delay = mode, delay
        self.goals, self.cancels, self.finished = [], 0, 0
        self.server = ActionServer(ros.node, NavigateToPose, NAV, execute_callback=self._execute,
                                   goal_callback=self._goal, cancel_callback=self._cancel,
                                   callback_group=ros.group)

    def _goal(self, req):
        p = req.pose
        self.goals.append((p.header.frame_id, p.pose.position.x, p.pose.position.y, p.pose.orientation))
        return GoalResponse.REJECT if self.mode == "reject" else GoalResponse.ACCEPT

    def _cancel(self, _handle):
        self.cancels += 1
        return CancelResponse.ACCEPT

    def _execute(self, handle):
        goal = handle.request.pose
        t0 = time.monotonic()
        while True:
            if handle.is_cancel_requested:
                handle.canceled()
                return NavigateToPose.Result(error_code=NavigateToPose.Result.UNKNOWN, error_msg="cancelled")
            frac = min(1.0, (time.monotonic() - t0) / self.delay) if self.delay > 0 else 1.0
            fb = NavigateToPose.Feedback()
            fb.current_pose.header.frame_id = goal.header.frame_id
            fb.current_pose.pose.position.x = goal.pose.position.x * frac
            fb.current_pose.pose.position.y = goal.pose.position.y * frac
            fb.current_pose.pose.orientation = goal.pose.orientation
            fb.distance_remaining = float(math.hypot(goal.pose.position.x, goal.pose.position.y) * (1 - frac))
            fb.navigation_time.sec = int(time.monotonic() - t0)
            handle.publish_feedback(fb)
            if frac >= 1.0:
                break
            time.sleep(0.1)
        handle.succeed()
        self.finished += 1
        return NavigateToPose.Result(error_code=NavigateToPose.Result.NONE, error_msg="")


# ---------------------------------------------------------------- set-up

class Ctx:
    def __init__(self, args, procs, ros, logdir):
        self.args, self.procs, self.ros, self.logdir = args, procs, ros, logdir
        found = sorted(glob.glob(os.path.join(args.repo, "scenarios", "1.1-*.toml")))
        check(found, f"no scenario of trial 1.1 in {args.repo}/scenarios")
        self.scenario = found[0]
        self.n_configs = 0

    def config(self, servers=None, **top):
        """Writes a robot.toml: top-level settings, then `[servers.X]` tables."""
        self.n_configs += 1
        path = os.path.join(self.logdir, f"robot{self.n_configs}.toml")
        lines = []
        for k, v in top.items():
            lines.append(f"{k} = {toml_value(v)}")
        for name, fields in (servers or {}).items():
            lines.append(f"\n[servers.{name}]")
            lines += [f"{k} = {toml_value(v)}" for k, v in fields.items()]
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        log(f"config {path}: {' | '.join(l.strip() for l in lines if l.strip())}")
        return path

    def robot(self, without=(), config=None):
        args = ["robot-sim", "--ros2", self.scenario, "--speedup", SPEEDUP, "--seed", SEED]
        if config:
            args += ["--config", config]
        if without:
            args += ["--without", ",".join(without)]
        p = self.procs.start("robot-sim", args)
        self.procs.wait_line(p, "robot-sim: serving", 30)
        return p

    # RustDDS announces its participant every 10 s: when a first
    # announcement is missed (a busy host), discovery takes one more period.
    def serve_args(self, config, sim_time, wait_robot="30"):
        args = ["serve", "--ros2", self.scenario, "--config", config, "--seed", SEED,
                "--rollouts", ROLLOUTS, "--wait-robot", wait_robot]
        return args + (["--use-sim-time"] if sim_time else [])

    def serve(self, config, sim_time, wait_robot="30"):
        p = self.procs.start("serve", self.serve_args(config, sim_time, wait_robot))
        self.procs.wait_line(p, "serve: ready", 50)
        return p


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    return json.dumps(v)  # a TOML basic string for the ASCII names used here


COLLECT = ("collect_all_objs", "1")
DRIVE_START = ("drive", '[1, "Start"]')
DRIVE_TABLE1 = ("drive", '[1, {"Base": 0}]')


def sim_case(ctx, sim_time=True, **top):
    """robot-sim plus serve on a config with `top` settings; (client, robot, serve)."""
    robot = ctx.robot()
    serve = ctx.serve(ctx.config(use_sim_time=sim_time, **top), sim_time)
    return ctx.ros.run_task_client(), robot, serve


def stderr_lines(ctx, p, *words):
    return [l for l in ctx.procs.text(p, "err").splitlines() if all(w in l for w in words)]


def stall_robot(ctx, accept_delay=0.0, run=1000.0, clock_rate=0.0, clock_for=1e9):
    """The rclpy robot of ros2/tests/stall_robot.py: slow to accept, slow to run."""
    script = os.path.join(ctx.args.repo, "ros2", "tests", "stall_robot.py")
    p = ctx.procs.start_argv("stall-robot", [sys.executable, script, "--accept-delay", str(accept_delay),
                                             "--run", str(run), "--clock-rate", str(clock_rate),
                                             "--clock-for", str(clock_for)])
    ctx.procs.wait_line(p, "stall-robot: serving", 30)
    return p


def robot_lines(ctx, robot, word):
    """The stall robot's `word` lines, split: [[word, server, goal hex, ...], ...]."""
    return [l.split() for l in ctx.procs.text(robot).splitlines() if l.startswith(word + " ")]


def pauser(ctx):
    """A function that calls /rae/set_paused and returns when it was answered."""
    srv = ctx.ros.node.create_client(SetPaused, "/rae/set_paused", callback_group=ctx.ros.group)
    check(srv.wait_for_service(timeout_sec=10), "no /rae/set_paused service")

    def set_paused(p):
        fut = srv.call_async(SetPaused.Request(paused=p))
        wait_until(fut.done, 10, f"no answer to SetPaused({p})")
        check(fut.result().ok, f"SetPaused({p}) answered {fut.result()}")
        return time.monotonic()

    return set_paused


def subscribed(pub, what):
    wait_until(lambda: pub.get_subscription_count() > 0, 10, f"nobody subscribes {what}")
    time.sleep(0.5)  # the count is ours; give the other side's match a moment too


# ---------------------------------------------------------------- the cases

def case_run_task(ctx):
    """A collect goal: feedback while it runs, a succeeded result with a report."""
    client, robot, serve = sim_case(ctx)
    g = Goal(client, *COLLECT).accepted()
    util, report = expect(g, 100, GoalStatus.STATUS_SUCCEEDED, "succeeded")
    check(util > 0, f"{g}: utility {util} (nothing delivered?)")
    keys = documented_result_keys(ctx)
    check(sorted(report) == sorted(keys), f"{g}: report_json keys {sorted(report)}, documented {keys}")
    check(report["total"] == 4 and 1 <= report["collected"] == len(report["collected_names"]) <= 4,
          f"{g}: collected {report['collected']} {report['collected_names']} of {report['total']}")
    check(report["utility"] == util and report["reason"] is None, f"{g}: utility or reason: {report}")
    log(f"{g}: collected {report['collected']} of {report['total']}: {report['collected_names']}")
    cs = commands(report)
    check(cs, f"{g}: the report lists no commands")
    check(all(c.get("root") == report.get("root") and c.get("ok") is not None for c in cs),
          f"{g}: a command of another root or without an end: {json.dumps(cs)[:500]}")
    check(any(name_of(c["command"]) == "Place" and c["ok"] for c in cs), f"{g}: no Place succeeded")
    # Feedback travels on its own topic and may land after the result.
    wait_until(lambda: g.feedback, 3, f"{g}: no feedback at all")
    fbs = [f for _, f in g.feedback]
    log(f"{g}: {len(fbs)} feedbacks, e.g. stack={list(fbs[0].stack)} last_command={fbs[0].last_command!r}")
    check(any(f.stack and f.stack[0].startswith("collect_all_objs") for f in fbs),
          f"{g}: no feedback whose stack starts with the root task")
    check(any(f.last_command and f.last_outcome for f in fbs), f"{g}: no feedback names a last command")
    wait_until(lambda: any(m.state == "succeeded" for m in ctx.ros.progress_of(g.hex)), 5,
               f"no /rae/progress message for goal {g.hex} in state 'succeeded'")
    for p in (serve, robot):
        t0 = time.monotonic()
        rc = ctx.procs.stop(p)
        check(rc == 0, f"{p.rae_name} exited with {rc} on SIGTERM (expected a clean 0)")
        log(f"{p.rae_name} stopped cleanly in {time.monotonic() - t0:.1f} s")


def case_cancel(ctx):
    """Cancelling one goal ends it cancelled; another one running goes on."""
    client, _, _ = sim_case(ctx)
    long = Goal(client, *COLLECT).accepted()
    long.first_feedback(30)
    short = Goal(client, *DRIVE_START).accepted()
    check(not long.done() and not short.done(), "a goal ended before the cancel was sent")
    fut = long.handle.cancel_goal_async()
    wait_until(fut.done, 10, f"{long}: no cancel response")
    resp = fut.result()
    check(resp.return_code == 0 and any(bytes(gi.goal_id.uuid).hex() == long.hex for gi in resp.goals_canceling),
          f"{long}: cancel response code {resp.return_code}, {len(resp.goals_canceling)} goals canceling")
    _, report = expect(long, 20, GoalStatus.STATUS_CANCELED, "cancelled")
    check("cancel" in str(report.get("reason")), f"{long}: report reason {report.get('reason')!r}")
    expect(short, 60, GoalStatus.STATUS_SUCCEEDED, "succeeded")
    wait_until(lambda: any(m.state == "cancelled" for m in ctx.ros.progress_of(long.hex)), 5,
               f"no /rae/progress message for goal {long.hex} in state 'cancelled'")


def case_queued(ctx):
    """A second goal sent while the first runs: both run (interleaved) and end."""
    client, _, _ = sim_case(ctx)
    first = Goal(client, *COLLECT).accepted()
    first.first_feedback(30)
    second = Goal(client, "drive", '[1, {"Base": 2}]').accepted()
    check(not first.done(), f"{first} ended before the second goal was accepted")
    expect(second, 60, GoalStatus.STATUS_SUCCEEDED, "succeeded")
    check(not first.done(), f"{first} had ended before {second} did: nothing interleaved")
    st, out, _, report = first.result(100)
    check(out in ("succeeded", "failed"), f"{first}: outcome {out!r}")
    check(commands(report), f"{first}: no commands")
    roots = {m.goal_id: m.root for m in ctx.ros.progress_of() if m.goal_id in (first.hex, second.hex)}
    check(len(roots) == 2 and roots[first.hex] != roots[second.hex],
          f"/rae/progress did not show both goals as roots of their own: {roots}")


def case_estop(ctx):
    """An e-stop published on /rae/estop becomes event roots; the goal still ends."""
    pub = ctx.ros.node.create_publisher(EStop, "/rae/estop", 10)
    client, _, _ = sim_case(ctx)
    g = Goal(client, *COLLECT).accepted()
    g.first_feedback(30)
    subscribed(pub, "/rae/estop")
    for engaged, event in ((True, "EStopEngaged"), (False, "EStopReleased")):
        check(not g.done(), f"{g} ended before the e-stop was {'engaged' if engaged else 'released'}")
        t = time.monotonic()
        pub.publish(EStop(engaged=engaged, source="interop"))

        def done_event():
            return next((m for m in ctx.ros.progress_of(since=t)
                         if m.goal_id == "" and event in m.task and m.state == "succeeded"), None)

        m = wait_until(done_event, 10, f"no event root {event} ended succeeded on /rae/progress")
        log(f"event root {m.root} {m.task!r} {m.state} after {time.monotonic() - t:.2f} s")
        time.sleep(1.0)
    _, out, _, report = g.result(120)
    check(out in ("succeeded", "failed"), f"{g}: outcome {out!r}")
    waits = commands(report, "Wait")
    log(f"{g}: {len(waits)} Wait commands during the e-stop")


def nav_case(ctx, config):
    ctx.robot(without=["move"])
    serve = ctx.serve(config, False)
    return ctx.ros.run_task_client(), serve


def case_navigate(ctx):
    """`move` on a Python Nav2 server: a goal in the map frame, succeeded."""
    nav = NavServer(ctx.ros, delay=0.5)
    client, _ = nav_case(ctx, ctx.config(use_sim_time=False))
    g = Goal(client, *DRIVE_TABLE1).accepted()
    _, report = expect(g, 40, GoalStatus.STATUS_SUCCEEDED, "succeeded")
    check(nav.goals and nav.finished >= 1, f"the Python NavigateToPose server got {len(nav.goals)} goals")
    frame, x, y, q = nav.goals[-1]
    log(f"NavigateToPose goal: frame {frame!r} x={x:.2f} y={y:.2f} q=({q.z:.3f}, {q.w:.3f})")
    check(frame == "map", f"the goal's frame is {frame!r}, not 'map'")
    check(math.hypot(x - 1.5, y - 3.0) < 2.5, f"the goal ({x:.2f}, {y:.2f}) is not by table_1 at (1.5, 3.0)")
    check(abs(math.sqrt(q.x ** 2 + q.y ** 2 + q.z ** 2 + q.w ** 2) - 1) < 1e-3, f"orientation not a unit quaternion: {q}")
    moves = commands(report, "Move")
    check(len(moves) == 1 and moves[0]["ok"] is True, f"{g}: Move commands {moves}")


def case_never(ctx):
    """A slow Nav2 server: with timeout "never" the drive waits it out; with 1 s it times out, Retry runs."""
    nav = NavServer(ctx.ros, delay=4.0)
    client, serve = nav_case(ctx, ctx.config(use_sim_time=False, servers={"move": {"timeout_s": "never"}}))
    g = Goal(client, *DRIVE_TABLE1).accepted()
    _, report = expect(g, 40, GoalStatus.STATUS_SUCCEEDED, "succeeded")
    check(time.monotonic() - g.sent_at >= 3.9, f"{g} succeeded before the slow server could answer")
    moves = commands(report, "Move")
    check(len(moves) == 1 and moves[0]["ok"] is True and not moves[0]["timed_out"], f"{g}: Move commands {moves}")
    took = moves[0]["ended"] - moves[0]["dispatched"]
    check(took >= 3.5, f"the Move took {took:.2f} s on the actor's clock, expected about 4")
    client.destroy()
    ctx.procs.stop(serve)

    before, cancels = len(nav.goals), nav.cancels
    ctx.serve(ctx.config(use_sim_time=False, servers={"move": {"timeout_s": 1}}), False)
    client = ctx.ros.run_task_client()
    g = Goal(client, *DRIVE_TABLE1).accepted()
    _, report = expect(g, 60, GoalStatus.STATUS_ABORTED, "failed")
    moves = commands(report, "Move")
    log(f"{g}: {len(moves)} Move attempts, {nav.cancels - cancels} cancel requests at the server")
    check(len(moves) >= 2, f"{g}: {len(moves)} Move attempts: Retry did not try again")
    check(all(m["timed_out"] and m["ok"] is False for m in moves), f"{g}: a Move did not time out: {moves}")
    check(len(nav.goals) - before == len(moves), f"the server got {len(nav.goals) - before} goals for {len(moves)} Moves")
    check(nav.cancels - cancels >= len(moves), "the actor did not cancel the goals it timed out on")


def case_reject(ctx):
    """A Nav2 server that rejects: the drive fails at once; other goals still work."""
    nav = NavServer(ctx.ros, mode="reject", delay=0.3)
    client, _ = nav_case(ctx, ctx.config(use_sim_time=False))
    g = Goal(client, *DRIVE_TABLE1).accepted()
    _, report = expect(g, 30, GoalStatus.STATUS_ABORTED, "failed")
    moves = commands(report, "Move")
    check(moves and all("reject" in (m.get("refused") or "") for m in moves),
          f"{g}: the Moves do not show the refusal: {moves}")
    check(len(nav.goals) >= len(moves), f"the server saw {len(nav.goals)} goals for {len(moves)} Moves")
    log(f"{g}: {len(moves)} Moves refused: {moves[0]['refused']!r}")
    g = Goal(client, "explore", "1").accepted()
    _, report = expect(g, 60, GoalStatus.STATUS_SUCCEEDED, "succeeded")
    check(any(name_of(c["command"]) == "MoveArmToPose" and c["ok"] for c in commands(report)),
          f"{g}: no arm command succeeded")
    nav.mode = "accept"
    g = Goal(client, *DRIVE_TABLE1).accepted()
    expect(g, 30, GoalStatus.STATUS_SUCCEEDED, "succeeded")


def case_no_server(ctx):
    """A server that is not there: serve fails naming it, or (--wait-robot 0) goes on without it."""
    ctx.robot()
    cfg = ctx.config(use_sim_time=True, discovery_timeout_s=1, servers={"grasp": {"action": "/nowhere/grasp"}})
    p = ctx.procs.start("serve", ctx.serve_args(cfg, True, wait_robot="2"))
    wait_until(lambda: p.poll() is not None, 30, "serve --wait-robot 2 did not exit without /nowhere/grasp")
    text = ctx.procs.text(p, "out") + ctx.procs.text(p, "err")
    named = [l for l in text.splitlines() if "/nowhere/grasp" in l]
    log(f"serve --wait-robot 2 exited {p.returncode}: {named[:1]}")
    check(p.returncode != 0, f"serve exited {p.returncode} without its grasp server")
    check(named, "serve's error does not name /nowhere/grasp")
    check(not any("/mobipick/" in l for l in named), f"serve also names servers that are there: {named}")

    ctx.serve(cfg, True, wait_robot="0")
    client = ctx.ros.run_task_client()
    g = Goal(client, *COLLECT).accepted()
    _, out, _, report = g.result(120)
    check(out in ("succeeded", "failed"), f"{g}: outcome {out!r}")
    grasps = commands(report, "Grasp")
    check(grasps, f"{g}: no Grasp was tried")
    check(all("/nowhere/grasp" in (c.get("refused") or "") for c in grasps),
          f"{g}: a Grasp does not show the missing server: {grasps}")
    g = Goal(client, *DRIVE_START).accepted()
    expect(g, 30, GoalStatus.STATUS_SUCCEEDED, "succeeded")


def case_malformed(ctx):
    """Malformed goals are rejected, a malformed event is logged and ignored; the actor goes on."""
    pub = ctx.ros.node.create_publisher(Event, "/rae/event", 10)
    client, _, serve = sim_case(ctx)
    for task, args, why in (("fly", "1", "unknown name"), ("drive", "[1,", "not JSON"),
                            ("drive", '[1, {"Base": 9}]', "Base")):
        # The reason reaches the client: the goal ends at once, its result says why.
        g = Goal(client, task, args).accepted()
        _, report = expect(g, 15, GoalStatus.STATUS_ABORTED, "rejected")
        check(why in (report.get("reason") or ""), f"{g}: reason {report.get('reason')!r} lacks {why!r}")
        check(not commands(report), f"{g}: a rejected goal dispatched commands")
        wait_until(lambda: stderr_lines(ctx, serve, "rejected", task), 5, f"serve logged no rejection of {g}")
        log(f"{g} rejected: {report['reason']}")
    subscribed(pub, "/rae/event")
    t = time.monotonic()
    pub.publish(Event(task="bogus", args_json="1", observations_json="[]"))
    pub.publish(Event(task="", args_json="", observations_json="{not json"))
    wait_until(lambda: stderr_lines(ctx, serve, "bogus"), 10, "serve logged nothing of the event task 'bogus'")
    wait_until(lambda: stderr_lines(ctx, serve, "not json"), 10, "serve logged nothing of the bad observations")
    wait_until(lambda: any("bogus" in m.msg for m in list(ctx.ros.rosout)), 10, "/rosout has no entry on 'bogus'")
    check(not any("bogus" in m.task.lower() for m in ctx.ros.progress_of(since=t)), "a root was started for 'bogus'")
    g = Goal(client, *DRIVE_TABLE1).accepted()
    expect(g, 40, GoalStatus.STATUS_SUCCEEDED, "succeeded")
    check(serve.poll() is None, f"serve exited with {serve.returncode}")


def case_robot_killed(ctx):
    """The robot dies mid-goal: the goal fails in bounded time; a new robot is used."""
    servers = {n: {"timeout_s": 3} for n in ["move"] + COMMAND_SERVERS}
    cfg = ctx.config(use_sim_time=False, discovery_timeout_s=1, servers=servers)
    robot = ctx.robot()
    ctx.serve(cfg, False)
    client = ctx.ros.run_task_client()
    g = Goal(client, *COLLECT).accepted()
    g.first_feedback(30, lambda f: f.last_outcome == "running", "a feedback with last_outcome 'running'")
    check(not g.done(), f"{g} ended before the robot was killed")
    robot.kill()
    robot.wait(5)
    t = time.monotonic()
    log("robot-sim killed (SIGKILL)")
    _, report = expect(g, 90, GoalStatus.STATUS_ABORTED, "failed")
    bad = [c for c in commands(report) if c.get("timed_out") or c.get("refused")]
    log(f"{g}: ended {time.monotonic() - t:.1f} s after the kill; {len(bad)} commands timed out or refused")
    check(bad, f"{g}: no command timed out or was refused: {commands(report)}")
    ctx.robot()
    time.sleep(3)  # let the actor's node discover the new robot
    g = Goal(client, *DRIVE_TABLE1).accepted()
    expect(g, 40, GoalStatus.STATUS_SUCCEEDED, "succeeded")


def case_pause(ctx):
    """SetPaused: progress says "paused", no command starts for 1 s; resumed, the goal completes."""
    ctx.ros.follow_robot_goals(["navigate_to_pose"] + COMMAND_SERVERS)
    client, _, _ = sim_case(ctx)
    set_paused = pauser(ctx)
    g = Goal(client, *COLLECT).accepted()
    g.first_feedback(30, lambda f: f.last_command, "a feedback naming a command")
    check(not g.done(), f"{g} ended before the pause")
    t = set_paused(True)
    m = wait_until(lambda: next((m for m in ctx.ros.progress_of(g.hex, since=t) if m.state == "paused"), None),
                   5, f"no /rae/progress in state 'paused' for goal {g.hex}")
    tp = time.monotonic()
    log(f"paused {tp - t:.2f} s after SetPaused; last command {m.last_command!r} {m.last_outcome!r}")
    time.sleep(1.0)
    window = ctx.ros.progress_of(g.hex, since=tp)
    check(all(x.state == "paused" for x in window), f"states while paused: {[x.state for x in window]}")
    check(all(x.last_command == m.last_command for x in window),
          f"a command started while paused: {[x.last_command for x in window]}")
    outs = [m.last_outcome] + [x.last_outcome for x in window]
    check(not any(a != "running" and b == "running" for a, b in zip(outs, outs[1:])),
          f"a command was dispatched while paused: outcomes {outs}")
    new = [h for h, (_, seen) in ctx.ros.status_ids.items() if seen > tp + 0.3]
    check(not new, f"the robot's servers got {len(new)} new goals while paused")
    log(f"{len(window)} progress messages while paused; {len(ctx.ros.status_ids)} robot goals seen so far")
    t = set_paused(False)
    wait_until(lambda: any(x.state == "running" for x in ctx.ros.progress_of(g.hex, since=t)), 10,
               "no /rae/progress in state 'running' after resuming")
    expect(g, 120, GoalStatus.STATUS_SUCCEEDED, "succeeded")
    # The status topics are live evidence only if they showed the goals sent after resuming.
    after = [h for h, (_, seen) in ctx.ros.status_ids.items() if seen > t]
    log(f"{len(after)} robot goals seen on the status topics after resuming")
    check(after, "the robot's status topics showed no goals at all after resuming")


def case_term_robot_gone(ctx):
    """Two goals running on an rclpy robot, the robot killed, SIGTERM at once: serve exits within
    10 s, on the wall clock and on the robot's /clock."""
    for sim_time in (False, True):
        robot = stall_robot(ctx, clock_rate=1.0 if sim_time else 0.0)
        serve = ctx.serve(ctx.config(use_sim_time=sim_time, discovery_timeout_s=2), sim_time)
        client = ctx.ros.run_task_client()
        goals = [Goal(client, *COLLECT).accepted(), Goal(client, *DRIVE_TABLE1).accepted()]
        wait_until(lambda: len(robot_lines(ctx, robot, "accepted")) >= 2, 30, "the robot did not get two goals")
        check(not any(g.done() for g in goals), "a goal ended before the robot was killed")
        robot.kill()
        robot.wait(5)
        serve.send_signal(signal.SIGTERM)
        t = time.monotonic()
        clock = "/clock" if sim_time else "the wall clock"
        log(f"on {clock}: robot killed with {len(robot_lines(ctx, robot, 'accepted'))} goals running; "
            f"serve sent SIGTERM")
        try:
            serve.wait(10)
        except subprocess.TimeoutExpired:
            raise Failed(f"on {clock}: serve still runs 10 s after SIGTERM (the robot gone, 2 goals open)")
        log(f"on {clock}: serve exited {serve.returncode} {time.monotonic() - t:.1f} s after SIGTERM")
        t = time.monotonic()
        client.destroy()
        check(time.monotonic() - t < 10, f"the driver's own client took {time.monotonic() - t:.1f} s to close")


def case_late_accept(ctx):
    """A robot that accepts goals after discovery_timeout_s: each goal accepted late is cancelled."""
    robot = stall_robot(ctx, accept_delay=3.0, run=30.0)
    serve = ctx.serve(ctx.config(use_sim_time=False, discovery_timeout_s=1), False)
    client = ctx.ros.run_task_client()
    g = Goal(client, *DRIVE_TABLE1).accepted()
    _, report = expect(g, 60, GoalStatus.STATUS_ABORTED, "failed")
    moves = commands(report, "Move")
    check(moves and all("answered within" in (m.get("refused") or "") for m in moves),
          f"{g}: the Moves were not refused for a late answer: {moves}")
    # Each goal the robot accepted (late) must get a cancel request soon after.
    accepted = wait_until(lambda: robot_lines(ctx, robot, "accepted"), 10, "the robot accepted no goal")
    time.sleep(4.0)  # the last goal's late acceptance, and its cancel
    accepted = {w[2] for w in robot_lines(ctx, robot, "accepted")}
    cancelled = {w[2] for w in robot_lines(ctx, robot, "cancel")}
    log(f"{g}: {len(moves)} Moves refused; the robot accepted {len(accepted)} goals late, "
        f"got {len(cancelled & accepted)} cancel requests for them")
    check(accepted <= cancelled, f"{len(accepted - cancelled)} of {len(accepted)} goals accepted late "
          f"run untracked, never cancelled")
    warned = stderr_lines(ctx, serve, "accepted the goal of command")
    check(warned, "serve said nothing on stderr of a goal accepted late")


def case_clock_stops(ctx):
    """use_sim_time and a /clock that stops mid-command: the watchdog (10 s by default) fails the
    command in flight, names it on stderr, and the goal ends; the robot is asked to cancel."""
    robot = stall_robot(ctx, clock_rate=1.0, clock_for=4.0)
    serve = ctx.serve(ctx.config(use_sim_time=True), True)
    client = ctx.ros.run_task_client()
    g = Goal(client, *DRIVE_TABLE1).accepted()
    wait_until(lambda: robot_lines(ctx, robot, "accepted"), 10, "the robot got no goal")
    wait_until(lambda: "clock stopped" in ctx.procs.text(robot), 10, "the robot's /clock did not stop")
    t = time.monotonic()
    log("the robot's /clock stopped")
    _, report = expect(g, 25, GoalStatus.STATUS_ABORTED, "failed")
    log(f"{g}: ended {time.monotonic() - t:.1f} s after the /clock stopped")
    moves = commands(report, "Move")
    check(moves and "/clock" in (moves[0].get("refused") or ""), f"{g}: the Move does not name the /clock: {moves}")
    said = stderr_lines(ctx, serve, "/clock has not moved")
    check(said, "serve said nothing on stderr of the stopped /clock")
    log(f"serve: {said[0]}")
    goal = robot_lines(ctx, robot, "accepted")[0][2]
    wait_until(lambda: any(w[2] == goal for w in robot_lines(ctx, robot, "cancel")), 5,
               "the robot was not asked to cancel the goal of the failed command")


def case_pause_clock(ctx):
    """With --use-sim-time a paused actor pauses robot-sim's /clock (its pause_clock service) and
    resuming runs it again; the goal then completes."""
    clock = []
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT, durability=DurabilityPolicy.VOLATILE)
    ctx.ros.node.create_subscription(Clock, "/clock", lambda m: clock.append(m.clock.sec + m.clock.nanosec * 1e-9),
                                     qos, callback_group=ctx.ros.group)
    client, _, serve = sim_case(ctx)
    set_paused = pauser(ctx)
    g = Goal(client, *COLLECT).accepted()
    g.first_feedback(30, lambda f: f.last_command, "a feedback naming a command")
    wait_until(lambda: clock, 5, "no /clock message")
    set_paused(True)
    time.sleep(0.5)
    a = clock[-1]
    time.sleep(2.0)
    b = clock[-1]
    log(f"the robot's clock read {a:.1f} s and {b:.1f} s 2 s apart while the actor was paused (at {SPEEDUP}x)")
    check(b - a < 1.0, f"the robot's clock ran {b - a:.1f} s while the actor was paused for 2 s")
    set_paused(False)
    time.sleep(0.5)
    c = clock[-1]
    time.sleep(0.5)
    d = clock[-1]
    check(d - c > 5.0, f"the robot's clock ran only {d - c:.1f} s in 0.5 s after resuming")
    expect(g, 120, GoalStatus.STATUS_SUCCEEDED, "succeeded")


def case_robot_restarted(ctx):
    """robot-sim killed and started again mid-goal (a fresh world, its /clock back near 0): serve
    says on stderr that the robot was restarted, once (its clock's jump and its new identity are
    one restart), the domain's re-perceiving event root runs once, the collection dispatches nothing
    until it has ended, and goes on after."""
    robot = ctx.robot()
    serve = ctx.serve(ctx.config(use_sim_time=True), True)
    client = ctx.ros.run_task_client()
    g = Goal(client, *COLLECT).accepted()
    g.first_feedback(30, lambda f: f.last_command, "a feedback naming a command")
    time.sleep(1.0)
    check(not g.done(), f"{g} ended before the robot was restarted")
    robot.kill()
    robot.wait(5)
    t = time.monotonic()
    ctx.robot()
    log("robot-sim killed and started again")
    said = wait_until(lambda: stderr_lines(ctx, serve, "the robot was restarted"), 20,
                      "serve said nothing of the restarted robot")
    log(f"serve: {said[0]}")
    check(any("/clock jumped back" in l or "identity changed" in l for l in said),
          f"the warning names neither the clock nor the identity: {said}")
    m = wait_until(lambda: next((m for m in ctx.ros.progress_of(since=t)
                                 if m.goal_id == "" and "Explore" in m.task), None),
                   20, "no Explore event root on /rae/progress after the restart")
    log(f"event root {m.root} {m.task!r} {m.state}")
    # The collection is held from the moment the actor knew of the restart (the
    # exploration's first message) until that exploration has looked at the lab
    # again: none of its commands is dispatched meanwhile, and it goes on after.
    # Arrival times order the messages (the robot's clock jumped back), except
    # within one actor step: the collection's are published before the event
    # root's, so one with the exploration's end time is after it.
    begun_at = next(a for (a, e) in list(ctx.ros.progress) if e.root == m.root)
    ended_at, end = wait_until(lambda: next(((a, e) for (a, e) in list(ctx.ros.progress) if a >= t and
                                             e.root == m.root and e.state in ("succeeded", "failed")), None),
                               60, "the restart's exploration did not end within 60 s")
    log(f"event root ended {ended_at - t:.1f} s after the restart")
    mine = lambda: [(a, e) for (a, e) in list(ctx.ros.progress) if e.goal_id == g.hex]
    before = [e for (a, e) in mine() if a < begun_at]
    during = [e for (a, e) in mine() if begun_at <= a < ended_at and e.time < end.time]
    # The command in flight when the restart was known may end (or fail) meanwhile.
    in_flight = {before[-1].last_command} if before else set()
    started = {e.last_command for e in during if e.last_outcome == "running"} - in_flight
    seen = [(round(a - ended_at, 3), round(e.time, 2), e.root, e.state, e.last_command, e.last_outcome)
            for (a, e) in list(ctx.ros.progress) if a >= t and a <= ended_at + 0.5]
    check(not started,
          f"the collection dispatched {sorted(started)} while the lab was explored again: {seen}")
    after = wait_until(lambda: next((e for (a, e) in mine()
                                     if a >= ended_at and e.last_outcome == "running"), None),
                       40, "the collection did not go on after the restart's exploration")
    log(f"the collection went on with {after.last_command}")
    # One restart, told once: one warning and one exploration, whatever signs it showed.
    said = stderr_lines(ctx, serve, "the robot was restarted")
    check(len(said) == 1, f"one restart was told {len(said)} times: {said}")
    explores = {e.root for (a, e) in list(ctx.ros.progress)
                if a >= t and e.goal_id == "" and "Explore" in e.task}
    check(explores == {m.root}, f"one restart started {len(explores)} explorations: {sorted(explores)}")


def case_doubled(ctx):
    """On the wall clock: a second rclpy robot serving the same actions, then a second actor on the
    same domain id: serve warns of each on stderr (and of the robot's changed identity)."""
    stall_robot(ctx)
    serve = ctx.serve(ctx.config(use_sim_time=False), False)
    client = ctx.ros.run_task_client()
    g = Goal(client, *DRIVE_TABLE1).accepted()
    g.first_feedback(10)
    stall_robot(ctx)
    two = wait_until(lambda: stderr_lines(ctx, serve, "answer the actions"), 25,
                     "serve said nothing of two participants answering the robot's actions")
    log(f"serve: {two[0][:200]}")
    new = wait_until(lambda: stderr_lines(ctx, serve, "identity changed"), 5,
                     "serve said nothing of the robot's changed identity")
    log(f"serve: {new[0][:200]}")
    other = ctx.config(use_sim_time=False, actor_namespace="/rae2")
    ctx.procs.wait_line(ctx.procs.start("serve", ctx.serve_args(other, False)), "serve: ready", 50)
    actors = wait_until(lambda: stderr_lines(ctx, serve, "is an action client of"), 25,
                        "serve said nothing of a second actor on its domain id")
    log(f"serve: {actors[0][:200]}")


def documented_result_keys(ctx):
    """The report_json keys docs/robot-contract.md lists, in order."""
    with open(os.path.join(ctx.args.repo, "docs", "robot-contract.md")) as f:
        page = f.read()
    block = page.split("<!-- generated:result -->")[1].split("<!-- end:result -->")[0]
    keys = [line.split("`")[1] for line in block.splitlines() if line.startswith("| `")]
    check(len(keys) > 5, f"the page's result block lists {keys}")
    return keys


def case_shutdown(ctx):
    """serve stopped (SIGTERM) while a goal runs: the goal ends ABORTED, outcome "aborted", saying why."""
    client, _, serve = sim_case(ctx)
    g = Goal(client, *COLLECT).accepted()
    g.first_feedback(30, lambda f: f.last_command, "a feedback naming a command")
    check(not g.done(), f"{g} ended before the shutdown")
    ctx.procs.stop(serve)
    _, report = expect(g, 15, GoalStatus.STATUS_ABORTED, "aborted")
    check("shutting down" in (report.get("reason") or ""), f"{g}: reason {report.get('reason')!r}")
    check(commands(report), f"{g}: the aborted goal's report lists no commands")


def case_max_goals(ctx):
    """serve --max-goals 1 with two goals sent: it stops once the first ended and says so."""
    robot = ctx.robot()
    cfg = ctx.config(use_sim_time=True)
    serve = ctx.procs.start("serve", ctx.serve_args(cfg, True) + ["--max-goals", "1"])
    ctx.procs.wait_line(serve, "serve: ready", 50)
    client = ctx.ros.run_task_client()
    first = Goal(client, *DRIVE_TABLE1).accepted()
    second = Goal(client, *COLLECT).accepted()
    expect(first, 40, GoalStatus.STATUS_SUCCEEDED, "succeeded")
    expect(second, 20, GoalStatus.STATUS_ABORTED, "aborted")
    wait_until(lambda: serve.poll() is not None, 15, "serve did not stop after its one goal")
    line = stderr_lines(ctx, serve, "serve: stopped")
    check(line and "1 goal ended" in line[-1] and "2 accepted" in line[-1],
          f"serve's last words: {line} (expected 1 goal ended, 2 accepted)")
    log(f"serve said: {line[-1]}")
    check(robot.poll() is None, "robot-sim died")


CASES = {
    "max-goals": case_max_goals,
    "shutdown": case_shutdown,
    "run-task": case_run_task,
    "cancel": case_cancel,
    "queued": case_queued,
    "estop": case_estop,
    "navigate": case_navigate,
    "never": case_never,
    "reject": case_reject,
    "no-server": case_no_server,
    "malformed": case_malformed,
    "robot-killed": case_robot_killed,
    "pause": case_pause,
    "term-robot-gone": case_term_robot_gone,
    "late-accept": case_late_accept,
    "clock-stops": case_clock_stops,
    "pause-clock": case_pause_clock,
    "robot-restarted": case_robot_restarted,
    "doubled": case_doubled,
}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("--rae", required=True, help="the rae binary")
    ap.add_argument("--repo", required=True, help="the repository root")
    ap.add_argument("--budget", type=int, default=150, help="seconds for the whole case")
    args = ap.parse_args()
    args.rae, args.repo = os.path.abspath(args.rae), os.path.abspath(args.repo)
    logdir = tempfile.mkdtemp(prefix=f"rae-interop-{args.case}-")

    def stop_now(sig, _frame):
        raise Failed(f"the case took over {args.budget} s" if sig == signal.SIGALRM else f"signal {sig}")

    for sig in (signal.SIGALRM, signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, stop_now)
    signal.alarm(args.budget)
    procs = Procs(args.rae, args.repo, logdir)
    ros, ok, t0 = None, False, time.monotonic()
    try:
        check(os.access(args.rae, os.X_OK), f"{args.rae} is not an executable")
        ros = Ros()
        CASES[args.case](Ctx(args, procs, ros, logdir))
        ok = True
    except Failed as e:
        print(f"FAILED: {args.case}: {e}", file=sys.stderr, flush=True)
    except Exception:
        import traceback
        traceback.print_exc()
        print(f"FAILED: {args.case}: the driver raised", file=sys.stderr, flush=True)
    finally:
        signal.alarm(0)
        for sig in (signal.SIGTERM, signal.SIGINT):
            signal.signal(sig, signal.SIG_IGN)
        procs.stop_all()
        if ros:
            ros.close()
    if not ok:
        procs.dump()
        print(f"(logs kept in {logdir})", file=sys.stderr)
        return 1
    for f in os.listdir(logdir):
        os.remove(os.path.join(logdir, f))
    os.rmdir(logdir)
    log(f"{args.case}: passed in {time.monotonic() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    # Skip the interpreter's teardown: with the middleware's threads still
    # winding down it can abort ("terminate called without an active
    # exception", seen once in CI after a case had passed), and the verdict
    # is already printed.
    os._exit(code)
