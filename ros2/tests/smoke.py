"""Smoke test of the ROS 2 env that ros2/env.sh builds.

In one process, with rclpy and Fast DDS: an ActionServer and an ActionClient
for rae_interfaces/action/Command and for nav2_msgs/action/NavigateToPose
(one goal each: accepted, feedback, result), a rae_interfaces/srv/SetPaused
call and a rae_interfaces/msg/EStop publish/subscribe. Every wait is bounded;
exits non-zero on any failure. Run it with no network but loopback:

    unshare -n sh -c 'ip link set lo up; . "$(ros2/env.sh)"; python3 ros2/tests/smoke.py'
"""

import signal
import sys
import time

import rclpy
from action_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped
from nav2_msgs.action import NavigateToPose
from rae_interfaces.action import Command, RunTask
from rae_interfaces.msg import EStop, Event, ObjectSighting, Progress
from rae_interfaces.srv import SetPaused
from rclpy.action import ActionClient, ActionServer
from rclpy.executors import SingleThreadedExecutor

STEP_TIMEOUT = 10.0  # seconds for any one wait
TOTAL_TIMEOUT = 60  # seconds for the whole script, enforced by SIGALRM


class SmokeFailure(Exception):
    """A check of the smoke test failed."""


def check(cond, what):
    """Raises SmokeFailure(what) unless cond holds."""
    if not cond:
        raise SmokeFailure(what)


def wait_for(executor, future, what):
    """Spins until future is done, at most STEP_TIMEOUT; returns its result."""
    executor.spin_until_future_complete(future, timeout_sec=STEP_TIMEOUT)
    check(future.done(), f"timed out after {STEP_TIMEOUT}s: {what}")
    return future.result()


def spin_until(executor, cond, what):
    """Spins until cond() holds, at most STEP_TIMEOUT."""
    deadline = time.monotonic() + STEP_TIMEOUT
    while not cond():
        check(time.monotonic() < deadline, f"timed out after {STEP_TIMEOUT}s: {what}")
        executor.spin_once(timeout_sec=0.05)


def round_trip(node, executor, action_type, name, goal, feedback, result, check_result):
    """Serves action `name` and sends it one goal; checks feedback and result."""

    def execute(goal_handle):
        goal_handle.publish_feedback(feedback)
        goal_handle.succeed()
        return result

    server = ActionServer(node, action_type, name, execute)
    client = ActionClient(node, action_type, name)
    got_feedback = []
    t0 = time.monotonic()
    try:
        check(client.wait_for_server(timeout_sec=STEP_TIMEOUT), f"{name}: no server")
        sent = client.send_goal_async(goal, feedback_callback=lambda m: got_feedback.append(m))
        handle = wait_for(executor, sent, f"{name}: goal response")
        check(handle.accepted, f"{name}: goal rejected")
        res = wait_for(executor, handle.get_result_async(), f"{name}: result")
        check(res.status == GoalStatus.STATUS_SUCCEEDED, f"{name}: status {res.status}")
        check_result(res.result)
        # Feedback travels on its own topic and may land after the result.
        spin_until(executor, lambda: got_feedback, f"{name}: feedback")
        return got_feedback[0].feedback, time.monotonic() - t0
    finally:
        client.destroy()
        server.destroy()


def command_case(node, executor):
    """rae_interfaces/action/Command: one goal, one feedback, one result."""
    goal = Command.Goal(name="pick", args_json='["cup", "table"]')
    feedback = Command.Feedback(progress=0.5, message="half way")
    result = Command.Result(ok=True, observations_json='[{"holding": "cup"}]', message="done")

    def check_result(r):
        check(r.ok and r.observations_json == result.observations_json, f"Command result {r}")

    fb, secs = round_trip(node, executor, Command, "smoke/command", goal, feedback, result, check_result)
    check(abs(fb.progress - 0.5) < 1e-6 and fb.message == "half way", f"Command feedback {fb}")
    print(f"ok: rae_interfaces/action/Command round trip {secs * 1000:.0f} ms")


def navigate_case(node, executor):
    """nav2_msgs/action/NavigateToPose: one goal, one feedback, one result."""
    pose = PoseStamped()
    pose.header.frame_id = "map"
    pose.pose.position.x, pose.pose.position.y = 1.5, -2.0
    pose.pose.orientation.w = 1.0
    goal = NavigateToPose.Goal(pose=pose, behavior_tree="")
    feedback = NavigateToPose.Feedback(current_pose=pose, number_of_recoveries=1, distance_remaining=0.25)
    feedback.navigation_time.sec = 3
    result = NavigateToPose.Result(error_code=NavigateToPose.Result.NONE, error_msg="")

    def check_result(r):
        check(r.error_code == NavigateToPose.Result.NONE, f"NavigateToPose result {r}")

    fb, secs = round_trip(node, executor, NavigateToPose, "navigate_to_pose", goal, feedback, result, check_result)
    check(
        fb.current_pose.pose.position.x == 1.5 and fb.navigation_time.sec == 3 and fb.number_of_recoveries == 1,
        f"NavigateToPose feedback {fb}",
    )
    check(NavigateToPose.Result.TIMEOUT == 9003, "NavigateToPose.Result.TIMEOUT != 9003")
    print(f"ok: nav2_msgs/action/NavigateToPose round trip {secs * 1000:.0f} ms")


def service_and_topic_case(node, executor):
    """rae_interfaces/srv/SetPaused call and rae_interfaces/msg/EStop pub/sub."""

    def serve(req, resp):
        resp.ok, resp.message = True, f"paused={req.paused}"
        return resp

    srv = node.create_service(SetPaused, "smoke/set_paused", serve)
    cli = node.create_client(SetPaused, "smoke/set_paused")
    check(cli.wait_for_service(timeout_sec=STEP_TIMEOUT), "SetPaused: no service")
    resp = wait_for(executor, cli.call_async(SetPaused.Request(paused=True)), "SetPaused: response")
    check(resp.ok and resp.message == "paused=True", f"SetPaused response {resp}")
    print("ok: rae_interfaces/srv/SetPaused call")

    got = []
    sub = node.create_subscription(EStop, "smoke/estop", got.append, 10)
    pub = node.create_publisher(EStop, "smoke/estop", 10)
    # Publish until the subscription has matched and received one.
    deadline = time.monotonic() + STEP_TIMEOUT
    while not got:
        check(time.monotonic() < deadline, "EStop: nothing received")
        pub.publish(EStop(engaged=True, source="smoke"))
        executor.spin_once(timeout_sec=0.1)
    check(got[0].engaged and got[0].source == "smoke", f"EStop received {got[0]}")
    print("ok: rae_interfaces/msg/EStop publish/subscribe")
    for ent in (srv, cli, sub, pub):
        ent.destroy()


def types_case():
    """The other interfaces exist with their fields and constants."""
    check(ObjectSighting.MOVED == 1 and ObjectSighting().pose.header.frame_id == "", "ObjectSighting")
    check(Progress(stack=["a", "b"]).stack == ["a", "b"], "Progress")
    check(Event(task="t").task == "t", "Event")
    check(RunTask.Result(outcome="succeeded").outcome == "succeeded", "RunTask")


def main():
    def on_alarm(_sig, _frame):
        raise SmokeFailure(f"whole smoke test took over {TOTAL_TIMEOUT}s")

    signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(TOTAL_TIMEOUT)
    rclpy.init()
    node = rclpy.create_node("rae_env_smoke")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        types_case()
        command_case(node, executor)
        navigate_case(node, executor)
        service_and_topic_case(node, executor)
    except SmokeFailure as e:
        print(f"FAILED: {e}", file=sys.stderr)
        return 1
    finally:
        signal.alarm(0)
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown()
    print("smoke: 4 passed, 0 failed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
