"""The delivery example's building as a ROS 2 robot written with rclpy.

It serves rae_interfaces/action/Command at /robot/command and executes the
delivery domain's commands (move through a door, unlock, pick, drop, dock,
charge) against its own truth: which doors are locked today, the card
reader's luck, the battery's drain. The Rust actor sends goals through the
generic Command bindings (name + JSON arguments) and reads the results'
observations as the domain's. Durations are the building's seconds divided
by --speedup.

Usage: python3 delivery_robot.py [--speedup 50] [--seed 7] [--for 120]
Prints "delivery-robot: serving" when ready; exits after --for seconds or
on SIGTERM.
"""

import argparse
import json
import random
import signal
import sys
import threading
import time

import rclpy
from rclpy.action import ActionServer, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node

from rae_interfaces.action import Command

# Door -> (rooms, nominal seconds, card reader), as examples/delivery/world.rs.
DOORS = {
    "Shortcut": (("Mailroom", "Office"), 20.0, False),
    "MailroomLobby": (("Mailroom", "Lobby"), 10.0, False),
    "LobbyCorridor": (("Lobby", "Corridor"), 10.0, False),
    "CorridorOffice": (("Corridor", "Office"), 15.0, False),
    "LobbyLab": (("Lobby", "Lab"), 10.0, True),
    "LabOffice": (("Lab", "Office"), 20.0, False),
}
DOCKS = {"MailroomDock": "Mailroom", "CorridorDock": "Corridor"}


class Building:
    """Today's truth, as Building::today in examples/delivery/main.rs."""

    def __init__(self, seed):
        self.robot = "Mailroom"
        self.battery = 45.0
        self.docked = None
        self.locked = {"Shortcut", "LobbyLab", "CorridorOffice"}
        self.reader = {"LobbyLab": 0.8}
        self.drain_per_s = 0.55
        self.slowness = 1.1
        self.parcels = {"Letter": {"In": "Mailroom"}}
        self.rng = random.Random(seed)
        self.lock = threading.Lock()
        self.served = []

    def other_side(self, door):
        (a, b), _, _ = DOORS[door]
        if a == self.robot:
            return b
        if b == self.robot:
            return a
        return None

    def execute(self, name, args):
        """(ok, seconds, observations, note) of one command."""
        seen = []
        ok, seconds, note = True, 0.0, ""
        if name == "move":
            door = args
            to = self.other_side(door)
            if to is None:
                ok, note = False, "that door is not here"
            elif door in self.locked:
                ok, seconds, note = False, 30.0, "the door is locked"
                seen.append({"Door": [door, "Locked"]})
            else:
                seconds = DOORS[door][1] * self.slowness
                drain = seconds * self.drain_per_s
                self.docked = None
                if drain > self.battery:
                    self.battery = 0.0
                    ok, seconds, note = False, seconds / 2, "battery flat"
                else:
                    self.battery -= drain
                    self.robot = to
                    note = "now in the " + to
                    seen.append({"Door": [door, "Open"]})
        elif name == "unlock":
            door = args
            if self.other_side(door) is None or not DOORS[door][2]:
                ok, note = False, "no reader here"
            elif door not in self.locked or self.rng.random() < self.reader.get(door, 0.0):
                self.locked.discard(door)
                seconds, note = 4.0, "reader green"
                seen.append({"Door": [door, "Open"]})
            else:
                ok, seconds, note = False, 4.0, "reader red"
                seen.append({"Door": [door, "Locked"]})
        elif name == "pick":
            free = all(at != "Carried" for at in self.parcels.values())
            if self.parcels.get(args) == {"In": self.robot} and free:
                self.parcels[args] = "Carried"
                seconds, note = 8.0, "grasped"
                seen.append({"Parcel": [args, "Carried"]})
            else:
                ok, note = False, "nothing to pick here"
        elif name == "drop":
            if self.parcels.get(args) == "Carried":
                self.parcels[args] = {"In": self.robot}
                seconds, note = 5.0, "put down in the " + self.robot
                seen.append({"Parcel": [args, {"In": self.robot}]})
            else:
                ok, note = False, "not carrying it"
        elif name == "dock":
            if DOCKS.get(args) != self.robot:
                ok, note = False, "no dock here"
            else:
                self.docked = args
                seconds, note = 12.0, "plugged in"
        elif name == "charge":
            if self.docked != args:
                ok, note = False, "not docked"
            else:
                seconds = (100.0 - self.battery) / 2.0
                self.battery = 100.0
                note = "full"
        else:
            raise ValueError("unknown command " + repr(name))
        seen += [{"RobotIn": self.robot}, {"Battery": self.battery}, {"Docked": self.docked}]
        return ok, seconds, seen, note


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--speedup", type=float, default=50.0)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--for", dest="lifetime", type=float, default=120.0)
    ap.add_argument("--log", default="")
    a = ap.parse_args()
    rclpy.init()
    node = Node("delivery_robot")
    building = Building(a.seed)
    group = ReentrantCallbackGroup()

    def on_goal(goal):
        try:
            json.loads(goal.args_json or "null")
        except ValueError:
            node.get_logger().error("rejected a goal with bad JSON: " + goal.args_json)
            return GoalResponse.REJECT
        return GoalResponse.ACCEPT

    def execute(handle):
        name = handle.request.name
        args = json.loads(handle.request.args_json or "null")
        result = Command.Result()
        with building.lock:
            try:
                ok, seconds, seen, note = building.execute(name, args)
            except (ValueError, KeyError, TypeError) as e:
                ok, seconds, seen, note = False, 0.0, [], "cannot execute: %s" % e
            building.served.append((name, args, ok, note))
        fb = Command.Feedback()
        fb.progress = 0.0
        fb.message = note
        handle.publish_feedback(fb)
        time.sleep(seconds / a.speedup)
        result.ok = ok
        result.observations_json = json.dumps(seen)
        result.message = note
        if ok:
            handle.succeed()
        else:
            handle.abort()
        print("delivery-robot: %s %s -> %s (%s)" % (name, json.dumps(args), ok, note), flush=True)
        return result

    ActionServer(node, Command, "/robot/command", execute_callback=execute,
                 goal_callback=on_goal, callback_group=group)
    executor = MultiThreadedExecutor(num_threads=4)
    executor.add_node(node)
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    print("delivery-robot: serving /robot/command", flush=True)
    deadline = time.monotonic() + a.lifetime
    try:
        while not stop.is_set() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
    finally:
        print("delivery-robot: parcels %s, robot in %s" % (json.dumps(building.parcels), building.robot), flush=True)
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
