"""An rclpy client that times the actor's replies (crates/ros2/tests/reply_gate.rs
starts it): two SetPaused calls and one RunTask goal.

It waits for /rae/set_paused and /rae/run_task, gives discovery a second
to settle, then asks and prints one JSON line:

    {"set_paused_s": [s, s], "goal_s": s, "accepted": true}

Usage: python3 asker.py TASK ARGS_JSON   (e.g. say 1)
Exit 1 (with the reason on stderr) if a server or an answer is missing
within 15 s.
"""

import json
import sys
import time

import rclpy
from rclpy.action import ActionClient
from rae_interfaces.action import RunTask
from rae_interfaces.srv import SetPaused


def wait(fut, node, what):
    deadline = time.monotonic() + 15
    while not fut.done():
        if time.monotonic() > deadline:
            sys.exit(f"asker: no answer to {what} within 15 s")
        rclpy.spin_once(node, timeout_sec=0.01)
    return fut.result()


def main():
    task, args = sys.argv[1], sys.argv[2]
    rclpy.init()
    node = rclpy.create_node("asker")
    paused = node.create_client(SetPaused, "/rae/set_paused")
    run = ActionClient(node, RunTask, "/rae/run_task")
    if not paused.wait_for_service(timeout_sec=15) or not run.wait_for_server(timeout_sec=15):
        sys.exit("asker: /rae/set_paused or /rae/run_task did not appear within 15 s")
    t0 = time.monotonic()
    while time.monotonic() - t0 < 1.0:
        rclpy.spin_once(node, timeout_sec=0.05)
    took = []
    for p in (True, False):
        t = time.monotonic()
        wait(paused.call_async(SetPaused.Request(paused=p)), node, f"SetPaused({p})")
        took.append(time.monotonic() - t)
    t = time.monotonic()
    handle = wait(run.send_goal_async(RunTask.Goal(task=task, args_json=args)), node, "the RunTask goal")
    goal_s = time.monotonic() - t
    print(json.dumps({"set_paused_s": took, "goal_s": goal_s, "accepted": handle.accepted}), flush=True)


if __name__ == "__main__":
    main()
    sys.stdout.flush()
    import os
    os._exit(0)  # as interop.py: skip a teardown that can abort
