#!/usr/bin/env python3
"""Make a COPY of the reference (patras91/rae_release) run its nav domain.

    cp -r rae_release /tmp/rae-copy && chmod -R u+w /tmp/rae-copy
    python3 crates/domains/nav/reference/prepare.py /tmp/rae-copy
    cd /tmp/rae-copy && NAV_SEED=1 timeout 120 python3.7 main.py \\
        --domain nav --problem problem1000 --planner None     # RAE alone
    (or --planner UPOM --n_RO 100; NAV_SET=manual|training for other sets)

The release cannot run nav as shipped: its nav files are of an older,
module-level style (`import RAE1_and_RAEplan as alg`, `from state import
state`, problem files with `ResetState()`), which its class-based `Setup`
and actor do not load. This script, for comparison runs only, makes four
small edits to the copy and adds `domains/nav/nav_adapter.py` (ours),
which runs `domain_nav.py` and `env_nav.py` unchanged in the actor:

1. shared/gui.py: the gym import (for the animation only) may fail;
2. shared/setup.py and actors/RAE/RAE.py: `nav` builds the adapter's
   domain and loads a problem through it (`NAV_SET`, default auto);
3. actors/RAE/RAE1Stack.py: `EvaluateParameters` skips `self`, the
   first argument of the adapter's bound methods;
4. planners/UPOM/UPOM.py: `helpRobot` costs 7 for `nav` too (it tests
   for the name `SD` and otherwise fails on a missing table entry).

`NAV_SEED` seeds numpy's global generator (the commands' outcomes). Each
edit refuses to run twice or on a file that does not hold its anchor.
"""
import os
import shutil
import sys

EDITS = [
    ("shared/gui.py",
     "from gym_minigrid.wrappers import *\n"
     "from gym_minigrid.window import Window\n"
     "from gym_minigrid.envs.keycorridor_GBLA import RoomDes, Observability, World, EnvDes, TaskDes",
     "try:  # nav comparison: gym is needed only by the animation\n"
     "    from gym_minigrid.wrappers import *\n"
     "    from gym_minigrid.window import Window\n"
     "    from gym_minigrid.envs.keycorridor_GBLA import RoomDes, Observability, World, EnvDes, TaskDes\n"
     "except ImportError:\n"
     "    pass"),
    ("shared/setup.py",
     '        elif domain == "UnitTest":',
     '        elif domain == "nav":  # nav comparison\n'
     '            from domains.nav.nav_adapter import NavDomain\n'
     '            self.domain = NavDomain(self.state, self.rv, self.actor)\n'
     '        elif domain == "UnitTest":'),
    ("actors/RAE/RAE.py",
     "        if domain in ['AIRS_dev', 'Mobipick']:\n            pass\n        else:",
     "        if domain in ['AIRS_dev', 'Mobipick']:\n            pass\n"
     "        elif domain == 'nav':  # nav comparison\n"
     "            from domains.nav.nav_adapter import load_problem\n"
     "            self.problemModule = load_problem(problem, self.state, self.rv)\n"
     "        else:"),
    ("actors/RAE/RAE1Stack.py",
     "    def EvaluateParameters(self, expr, mArgs, tArgs):\n",
     "    def EvaluateParameters(self, expr, mArgs, tArgs):\n"
     "        if mArgs and mArgs[0] == 'self':  # nav comparison: bound methods\n"
     "            mArgs = mArgs[1:]\n"),
    ("planners/UPOM/UPOM.py",
     'if self.domain == "SD" and cmd.__name__ == "helpRobot":',
     'if self.domain in ("SD", "nav") and cmd.__name__ == "helpRobot":'),
]


def main(argv):
    if len(argv) != 2:
        sys.stderr.write("usage: prepare.py COPY_OF_RAE_RELEASE\n")
        return 2
    root = argv[1]
    if not os.path.isfile(os.path.join(root, "domains", "nav", "domain_nav.py")):
        sys.stderr.write("prepare.py: %s is not a rae_release checkout\n" % root)
        return 2
    for rel, anchor, replacement in EDITS:
        path = os.path.join(root, rel)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        if "nav comparison" in text:
            sys.stderr.write("prepare.py: %s is edited already\n" % rel)
            return 1
        if text.count(anchor) != 1:
            sys.stderr.write("prepare.py: %s: the anchor is not there once\n" % rel)
            return 1
        with open(path, "w", encoding="utf-8") as f:
            f.write(text.replace(anchor, replacement))
    here = os.path.dirname(os.path.abspath(__file__))
    shutil.copy(os.path.join(here, "nav_adapter.py"), os.path.join(root, "domains", "nav"))
    print("prepare.py: %s runs nav now" % root)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
