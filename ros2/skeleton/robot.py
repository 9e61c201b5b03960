"""A minimal Mobipick robot for the RAE actor, written from
docs/robot-contract.md alone: a starting point for a lab's own robot.

It serves what the contract asks for under /mobipick: Nav2's
nav2_msgs/action/NavigateToPose at navigate_to_pose, and one
rae_interfaces/action/Command server per other command. Its world is the
scenario file's truth, kept as simply as honesty allows:

- the base is where the last drive was sent (drives always arrive);
- the robot is "at" a table when its base is within AT_M of the table's
  centre (the base and side poses), and "sees" it within SEES_M (the scan
  pose too);
- perceive_table reports every object on a table it sees, at its true pose;
  read_current_pose finds an object on a table it is at, and glimpses the
  others there; grasp, place and store_object succeed when the object, the
  gripper and the base allow it and fail (ok false) otherwise;
- every command takes --step wall seconds.

A lab replaces the bodies of World's methods with calls to its skills.

Usage: python3 robot.py SCENARIO.toml [--step 0.05] [--namespace /mobipick]
Prints "skeleton-robot: serving" when ready; stops on SIGINT or SIGTERM.
"""

import argparse
import json
import math
import signal
import sys
import threading
import time
import tomllib

import rclpy
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node

from nav2_msgs.action import NavigateToPose
from rae_interfaces.action import Command

AT_M = 1.5
SEES_M = 2.5
COMMANDS = ["read_current_pose", "grasp", "perceive_table", "move_arm_to_pose",
            "set_arm_joints", "place", "store_object", "wait"]


def obs(variant, *args):
    """One observation as the contract writes it: {"Variant": argument}
    for one argument, {"Variant": [arguments]} for several."""
    return {variant: args[0] if len(args) == 1 else list(args)}


def pose(x, y, theta=0.0):
    return {"x": x, "y": y, "theta": theta}


class Table:
    def __init__(self, spec):
        self.name = spec["name"]
        self.x, self.y = float(spec["x"]), float(spec["y"])
        self.yaw = math.radians(float(spec.get("yaw_deg", 0.0)))
        self.target = bool(spec.get("target", False))

    def local(self, lx, ly):
        """A table-top point (table frame) in the map frame."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return pose(self.x + c * lx - s * ly, self.y + s * lx + c * ly, self.yaw)


class World:
    """The scenario's truth: ids are indices into its tables and objects."""

    def __init__(self, scenario):
        self.tables = [Table(t) for t in scenario["tables"]]
        names = [t.name for t in self.tables]
        self.objects = []  # per object: ("on", table, pose) | ("held",) | ("inside", box)
        for o in scenario["objects"]:
            tb = names.index(o["table"])
            self.objects.append(("on", tb, self.tables[tb].local(float(o.get("x", 0.0)), float(o.get("y", 0.0)))))
        start = scenario.get("start", {})
        self.base = (float(start.get("x", 0.0)), float(start.get("y", 0.0)))
        self.holding = None
        self.pan, self.lift = 0, 0
        self.placed = 0
        self.lock = threading.Lock()

    def dist(self, tb):
        t = self.tables[tb]
        return math.hypot(self.base[0] - t.x, self.base[1] - t.y)

    def at(self):
        """The table the base stands at, if any."""
        near = [tb for tb in range(len(self.tables)) if self.dist(tb) <= AT_M]
        return min(near, key=self.dist) if near else None

    def on(self, tb):
        return [o for o, w in enumerate(self.objects) if w[0] == "on" and w[1] == tb]

    def execute(self, name, a):
        """(ok, observations, message) of one command; a = its arguments."""
        if name == "perceive_table":
            _, tb, pan, lift = a
            if self.dist(tb) > SEES_M:
                return False, [], f"{self.tables[tb].name} is out of sight"
            found = self.on(tb)
            seen = [obs("Object", o, self.objects[o][2], False) for o in found]
            bits = sum(1 << o for o in found)
            return True, seen + [obs("TablePerceived", tb, pan, lift, bits)], f"{len(found)} objects"
        if name == "read_current_pose":
            _, o, pan, lift = a
            tb = self.at()
            others = [x for x in self.on(tb) if x != o] if tb is not None else []
            seen = [obs("Glimpsed", x, self.objects[x][2]) for x in others]
            if tb is not None:
                seen.append(obs("ReadEnded", o, tb, pan, lift, sum(1 << x for x in others)))
            w = self.objects[o]
            if w[0] == "on" and w[1] == tb:
                return True, [obs("Object", o, w[2], True)] + seen, "found"
            return False, [obs("NotDetected", o, pan, lift)] + seen, "not in view"
        if name == "grasp":
            _, o, surface = a
            w = self.objects[o]
            if "Table" in surface:
                reachable = w[0] == "on" and w[1] == surface["Table"] and self.at() == surface["Table"]
            else:
                reachable = w == ("inside", surface["Box"])
            if self.holding is not None or not reachable:
                return False, [obs("Holding", self.holding)], "cannot reach it"
            self.objects[o] = ("held",)
            self.holding = o
            return True, [obs("Holding", o)], "grasped"
        if name == "place":
            _, o, tb = a
            if self.holding != o or self.at() != tb:
                return False, [obs("Holding", self.holding)], "not holding it here"
            slot = self.placed
            self.placed += 1
            p = self.tables[tb].local(((slot % 3) - 1) * 0.2, ((slot // 3 % 3) - 1) * 0.25)
            self.objects[o] = ("on", tb, p)
            self.holding = None
            seen = [obs("Holding", None), obs("Placed", o, tb)]
            if not self.tables[tb].target:
                seen.append(obs("Object", o, p, True))
            return True, seen, "placed"
        if name == "store_object":
            _, tb, o, box = a
            bw = self.objects[box]
            if self.holding != o or self.at() != tb or bw[0] != "on" or bw[1] != tb:
                return False, [obs("Holding", self.holding)], "no box here"
            self.objects[o] = ("inside", box)
            self.holding = None
            return True, [obs("Holding", None), obs("Inside", o, box)], "stored"
        if name == "move_arm_to_pose":
            _, posture = a
            return True, [obs("Arm", self.pan, self.lift, posture)], posture
        if name == "set_arm_joints":
            _, self.pan, self.lift = a
            return True, [obs("Arm", self.pan, self.lift, "observe")], "joints set"
        if name == "wait":
            return True, [obs("EStop", False)], "waited"
        raise ValueError(f"unknown command {name!r}")

    def carried(self):
        """Where every object is now, for the log."""
        def where(w):
            return self.tables[w[1]].name if w[0] == "on" else (w[0] if w[0] == "held" else f"box {w[1]}")
        return [where(w) for w in self.objects]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario")
    ap.add_argument("--step", type=float, default=0.05)
    ap.add_argument("--namespace", default="/mobipick")
    a = ap.parse_args()
    with open(a.scenario, "rb") as f:
        world = World(tomllib.load(f))
    rclpy.init()
    node = Node("skeleton_robot")
    group = ReentrantCallbackGroup()
    log = node.get_logger()

    def accept_command(goal):
        try:
            args = json.loads(goal.args_json or "null")
        except ValueError:
            log.error(f"rejected {goal.name}: args_json is not JSON: {goal.args_json!r}")
            return GoalResponse.REJECT
        if goal.name not in COMMANDS or not isinstance(args, list):
            log.error(f"rejected {goal.name} {goal.args_json}: no such command here")
            return GoalResponse.REJECT
        return GoalResponse.ACCEPT

    def run_command(handle):
        goal = handle.request
        fb = Command.Feedback(progress=0.0, message="started")
        handle.publish_feedback(fb)
        wait = float(json.loads(goal.args_json)[1]) if goal.name == "wait" else 0.0
        time.sleep(a.step + wait / 50.0)
        with world.lock:
            try:
                ok, seen, message = world.execute(goal.name, json.loads(goal.args_json))
            except (ValueError, KeyError, IndexError, TypeError) as e:
                ok, seen, message = False, [], f"cannot execute: {e}"
        if handle.is_cancel_requested:
            handle.canceled()
        elif ok:
            handle.succeed()
        else:
            handle.abort()
        print(f"skeleton-robot: {goal.name} {goal.args_json} -> {ok} ({message})", flush=True)
        return Command.Result(ok=ok, observations_json=json.dumps(seen), message=message)

    def drive(handle):
        goal = handle.request
        fb = NavigateToPose.Feedback()
        fb.current_pose = goal.pose
        time.sleep(a.step)
        if handle.is_cancel_requested:
            handle.canceled()
            return NavigateToPose.Result(error_code=NavigateToPose.Result.UNKNOWN, error_msg="cancelled")
        with world.lock:
            world.base = (goal.pose.pose.position.x, goal.pose.pose.position.y)
        handle.publish_feedback(fb)
        handle.succeed()
        print(f"skeleton-robot: drove to {world.base}", flush=True)
        return NavigateToPose.Result(error_code=NavigateToPose.Result.NONE, error_msg="")

    def cancel(_handle):
        return CancelResponse.ACCEPT

    ns = a.namespace.rstrip("/")
    servers = [ActionServer(node, NavigateToPose, f"{ns}/navigate_to_pose", execute_callback=drive,
                            cancel_callback=cancel, callback_group=group)]
    for name in COMMANDS:
        servers.append(ActionServer(node, Command, f"{ns}/{name}", execute_callback=run_command,
                                    goal_callback=accept_command, cancel_callback=cancel,
                                    callback_group=group))
    executor = MultiThreadedExecutor(num_threads=4)
    executor.add_node(node)
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    print(f"skeleton-robot: serving {len(servers)} servers under {ns}", flush=True)
    try:
        while not stop.is_set():
            executor.spin_once(timeout_sec=0.05)
    finally:
        print(f"skeleton-robot: objects at {json.dumps(world.carried())}", flush=True)
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
