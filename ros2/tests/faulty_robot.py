"""A robot that fails the same way every time, written with rclpy: it
serves one of Mobipick's action servers (the rest come from `rae robot-sim
--without NAME`) and answers every goal with one fault.

Faults (--fault):
  fail       Command goals succeed at the action level with ok=false
  garbage    Command results whose observations_json the domain cannot
             read (an unknown variant, wrong types, not JSON, in turn)
  abort      Command goals aborted by the server
  nav_error  NavigateToPose goals aborted with a Nav2 error code
  silent     goals accepted and never answered

Usage: python3 faulty_robot.py --fault F --action /mobipick/grasp [--for 120]
Prints "faulty-robot: serving" when ready; exits after --for seconds or on
SIGTERM; prints how many goals it got on exit.
"""

import argparse
import signal
import sys
import threading
import time

import rclpy
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node

from nav2_msgs.action import NavigateToPose
from rae_interfaces.action import Command

GARBAGE = ['[{"Teleported": 3}]', '[{"Holding": "yes"}]', "not json at all"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fault", required=True,
                    choices=["fail", "garbage", "abort", "nav_error", "silent"])
    ap.add_argument("--action", required=True)
    ap.add_argument("--nav", action="store_true", help="serve NavigateToPose, not Command")
    ap.add_argument("--for", dest="lifetime", type=float, default=120.0)
    a = ap.parse_args()
    rclpy.init()
    node = Node("faulty_robot")
    group = ReentrantCallbackGroup()
    stop = threading.Event()
    goals = []

    def execute(handle):
        goals.append(time.monotonic())
        n = len(goals)
        if a.fault == "silent":
            # Never answers: waits until cancelled or stopped.
            while not stop.is_set() and not handle.is_cancel_requested:
                time.sleep(0.05)
            handle.canceled()
            return NavigateToPose.Result() if a.nav else Command.Result()
        if a.nav:
            handle.abort()
            r = NavigateToPose.Result()
            r.error_code = 204  # nav2 NavigateToPose: NO_VALID_PATH
            r.error_msg = "no valid path (faulty robot)"
            print("faulty-robot: goal %d aborted with error code 204" % n, flush=True)
            return r
        r = Command.Result()
        r.ok = False
        r.observations_json = "[]"
        if a.fault == "fail":
            r.message = "the gripper holds nothing (faulty robot)"
            handle.succeed()
        elif a.fault == "garbage":
            r.ok = True
            r.observations_json = GARBAGE[(n - 1) % len(GARBAGE)]
            r.message = "done"
            handle.succeed()
        else:
            r.message = "aborted (faulty robot)"
            handle.abort()
        print("faulty-robot: goal %d %s" % (n, a.fault), flush=True)
        return r

    ActionServer(node, NavigateToPose if a.nav else Command, a.action,
                 execute_callback=execute,
                 goal_callback=lambda _g: GoalResponse.ACCEPT,
                 cancel_callback=lambda _h: CancelResponse.ACCEPT,
                 callback_group=group)
    executor = MultiThreadedExecutor(num_threads=4)
    executor.add_node(node)
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    print("faulty-robot: serving %s (%s)" % (a.action, a.fault), flush=True)
    deadline = time.monotonic() + a.lifetime
    try:
        while not stop.is_set() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
    finally:
        stop.set()
        print("faulty-robot: %d goals" % len(goals), flush=True)
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
