"""A Mobipick robot written with rclpy that is slow on purpose, for the
bridge's fault cases (ros2/tests/interop.py starts it).

It serves every server of ros2/robot.toml under /mobipick (the eight
rae_interfaces/action/Command servers and nav2_msgs/action/NavigateToPose),
answers each goal request after --accept-delay seconds, then runs the goal
for --run seconds (honouring cancel requests) and succeeds with no
observations. With --clock-rate it publishes /clock (that many robot
seconds per wall second, from 1 s) for --clock-for wall seconds, then
stops publishing it (and goes on serving). It prints one line per event on stdout, flushed, for the
driver to read:

    stall-robot: serving
    accepted <server> <goal uuid hex>
    cancel <server> <goal uuid hex>
    ended <server> <goal uuid hex> <succeeded|canceled>

Usage: python3 stall_robot.py [--accept-delay 0] [--run 1000]
                              [--clock-rate 0] [--clock-for 1e9]
Exits on SIGTERM or SIGINT.
"""

import argparse
import signal
import sys
import threading
import time

import rclpy
from rosgraph_msgs.msg import Clock
from nav2_msgs.action import NavigateToPose
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor

from rae_interfaces.action import Command

COMMAND_SERVERS = ["read_current_pose", "grasp", "perceive_table", "move_arm_to_pose",
                   "set_arm_joints", "place", "store_object", "wait"]
LOCK = threading.Lock()


def say(line):
    with LOCK:
        print(line, flush=True)


def uuid_hex(goal_id):
    return bytes(goal_id.uuid).hex()


class Stalling:
    """The callbacks of one server."""

    def __init__(self, name, action, accept_delay, run_s):
        self.name, self.action = name, action
        self.accept_delay, self.run_s = accept_delay, run_s

    def goal(self, _request):
        time.sleep(self.accept_delay)
        return GoalResponse.ACCEPT

    def accepted(self, handle):
        say(f"accepted {self.name} {uuid_hex(handle.goal_id)}")
        handle.execute()

    def cancel(self, handle):
        say(f"cancel {self.name} {uuid_hex(handle.goal_id)}")
        return CancelResponse.ACCEPT

    def execute(self, handle):
        until = time.monotonic() + self.run_s
        while time.monotonic() < until:
            if handle.is_cancel_requested:
                handle.canceled()
                say(f"ended {self.name} {uuid_hex(handle.goal_id)} canceled")
                return self.result()
            time.sleep(0.05)
        handle.succeed()
        say(f"ended {self.name} {uuid_hex(handle.goal_id)} succeeded")
        return self.result()

    def result(self):
        if self.action is Command:
            return Command.Result(ok=True, observations_json="[]", message="stall-robot")
        return NavigateToPose.Result(error_code=NavigateToPose.Result.NONE, error_msg="")


def publish_clock(node, args, stop):
    """/clock at 100 Hz for --clock-for wall seconds, then silence."""
    pub = node.create_publisher(Clock, "/clock", 10)
    t0 = time.monotonic()
    while not stop.is_set() and time.monotonic() - t0 < args.clock_for:
        t = 1.0 + (time.monotonic() - t0) * args.clock_rate
        m = Clock()
        m.clock.sec, m.clock.nanosec = int(t), int((t - int(t)) * 1e9)
        pub.publish(m)
        time.sleep(0.01)
    say("clock stopped")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--accept-delay", type=float, default=0.0, help="seconds before a goal is accepted")
    ap.add_argument("--run", type=float, default=1000.0, help="seconds each goal runs")
    ap.add_argument("--clock-rate", type=float, default=0.0, help="robot s per wall s on /clock (0: none)")
    ap.add_argument("--clock-for", type=float, default=1e9, help="wall s to publish /clock for")
    args = ap.parse_args()
    rclpy.init()
    node = rclpy.create_node("stall_robot", namespace="/mobipick")
    group = ReentrantCallbackGroup()
    servers = [("navigate_to_pose", NavigateToPose)] + [(n, Command) for n in COMMAND_SERVERS]
    keep = []
    for name, action in servers:
        s = Stalling(name, action, args.accept_delay, args.run)
        keep.append(ActionServer(node, action, name, execute_callback=s.execute, goal_callback=s.goal,
                                 handle_accepted_callback=s.accepted, cancel_callback=s.cancel,
                                 callback_group=group))
    executor = MultiThreadedExecutor(num_threads=16)
    executor.add_node(node)
    stop = threading.Event()
    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, lambda *_: stop.set())
    spin = threading.Thread(target=executor.spin, daemon=True)
    spin.start()
    if args.clock_rate > 0:
        threading.Thread(target=publish_clock, args=(node, args, stop), daemon=True).start()
    say("stall-robot: serving")
    stop.wait()
    executor.shutdown(timeout_sec=2)
    sys.stdout.flush()


if __name__ == "__main__":
    main()
    # As interop.py: skip a teardown that can abort with the middleware's threads winding down.
    import os
    os._exit(0)
