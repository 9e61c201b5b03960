#!/usr/bin/env python3
"""Make one runnable copy of the authors' reference (patras91/rae_release)
for the five benchmark domains: fetch, nav, explore, rescue, deliver.

    python3 tools/reference/prepare_reference.py REFERENCE_CHECKOUT DEST

DEST is made afresh (refused if it exists and is not a copy this script
made). Each fix is an edit of the copy anchored on text that must be there
exactly once, or a file added; every fix is printed and listed with why in
DEST/FIXES.md. Only what stops the reference from running is fixed. How to
run each domain afterwards (flags, environment): `side_by_side.py`'s
`reference_command`, also written to DEST/FIXES.md.

The fixes were found by the five domain porters (crates/domains/*/README.md);
their adapters are reused: crates/domains/nav/reference/nav_adapter.py,
crates/domains/rescue/tools/run_reference.py (copied to DEST/run_rescue.py),
tools/reference/explore_port.py, and the deliver shims of
crates/domains/deliver/reference/setup_reference.sh (written here again, as
that script makes its own copy). Standard library only.
"""
import os
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MARK = ".prepared-by-side-by-side"

GYM_OLD = """from gym_minigrid.wrappers import *
from gym_minigrid.window import Window
from gym_minigrid.envs.keycorridor_GBLA import RoomDes, Observability, World, EnvDes, TaskDes"""

# (domains it is for, file, anchor, replacement, why)
EDITS = [
    ("all", "shared/gui.py", GYM_OLD,
     "try:  # side-by-side fix: gym is needed by the animation only\n"
     + "\n".join("    " + l for l in GYM_OLD.split("\n")) + "\nexcept ImportError:\n    pass",
     "shared/gui.py imports gym_minigrid, which needs gym (not installed, not a dependency of "
     "acting or planning): every run stops at import. The import is made optional."),
    ("all", "shared/gui.py", "def Simulate(*t):\n",
     "def Simulate(*t):\n    if 'gParams' not in globals():  # side-by-side fix: printed before gui.start ran\n"
     "        return\n",
     "main.py starts the actor's thread before gui.start() defines gui.gParams; a stack that "
     "prints at once dies with a NameError and the run hangs (deliver: about 1 run in 10; rescue: "
     "seen in problem91). Such a message is dropped instead."),
    ("nav explore", "shared/setup.py", '        elif domain == "UnitTest":',
     '        elif domain == "nav":  # side-by-side fix\n'
     '            from domains.nav.nav_adapter import NavDomain\n'
     '            self.domain = NavDomain(self.state, self.rv, self.actor)\n'
     '        elif domain == "explore":  # side-by-side fix\n'
     '            from domains.explore.domain_explore import ExploreDomain, ExploreEnv\n'
     '            self.env = ExploreEnv(self.state, self.rv)\n'
     '            self.domain = ExploreDomain(self.state, self.rv, self.actor, self.env)\n'
     '        elif domain == "UnitTest":',
     "Setup builds a domain only for fetch, AIRS, Mobipick and UnitTest: nav and explore got "
     "no methods. nav: the adapter (nav_adapter.py) runs the old-style domain_nav.py/env_nav.py "
     "unchanged; explore: the class-style port (explore_port.py)."),
    ("nav deliver", "actors/RAE/RAE.py",
     "        if domain in ['AIRS_dev', 'Mobipick']:\n            pass\n        else:",
     "        if domain in ['AIRS_dev', 'Mobipick']:\n            pass\n"
     "        elif domain == 'nav':  # side-by-side fix\n"
     "            from domains.nav.nav_adapter import load_problem\n"
     "            self.problemModule = load_problem(problem, self.state, self.rv)\n"
     "        elif domain == 'deliver':  # side-by-side fix: the old-style domain through shim/\n"
     "            import state as stmod, RAE1_and_RAEplan as ape\n"
     "            from shared.state import StateDict\n"
     "            StateDict.AcquireLock = lambda self, k: None\n"
     "            StateDict.ReleaseLock = lambda self, k: None\n"
     "            stmod.state, stmod.rv, ape.actor = self.state, self.rv, self\n"
     "            import actors.RAE.RAE1Stack as stack\n"
     "            stack.state, stack.rv = self.state, self.rv\n"
     "            self.problemModule = importlib.import_module(\n"
     "                'domains.deliver.problems.auto.' + problem + '_OF')\n"
     "            self.problemModule.ResetState()\n"
     "        else:",
     "InitializeDomain imports domains.<d>.problems.auto.<p>_<d> and calls "
     "SetInitialStateVariables; the nav and deliver files are <p>_SD.py / <p>_OF.py of an "
     "older style with ResetState() (nav: loaded by the adapter; deliver: imported with the "
     "shims of shim/, its state locks made no-ops as the old engine's were)."),
    ("deliver", "actors/RAE/RAE.py",
     "            assert(m.__code__.co_argcount - 1 >= q)\n",
     "            off = 1 if hasattr(m, '__self__') else 0  # side-by-side fix: plain functions\n"
     "            assert(m.__code__.co_argcount - off >= q)\n",
     "add_new_method asserts a `self` argument; deliver's methods are plain functions."),
    ("deliver", "actors/RAE/RAE.py",
     "            assert(m.__code__.co_varnames[1:q+1] == taskArgs)",
     "            assert(m.__code__.co_varnames[off:q+off] == taskArgs)",
     "(the same for the argument names)"),
    ("deliver", "actors/RAE/RAE1Stack.py", "            if len(tArgs) < q - 1:",
     "            selfArg = 1 if hasattr(m, '__self__') else 0  # side-by-side fix: plain functions\n"
     "            if len(tArgs) < q - selfArg:",
     "GetMethodInstances counts a `self` argument: deliver's parameterised methods (plain "
     "functions) got no parameters."),
    ("nav deliver", "actors/RAE/RAE1Stack.py",
     "    def EvaluateParameters(self, expr, mArgs, tArgs):\n",
     "    def EvaluateParameters(self, expr, mArgs, tArgs):\n"
     "        if mArgs and mArgs[0] == 'self':  # side-by-side fix: bound methods\n"
     "            mArgs = mArgs[1:]\n",
     "EvaluateParameters binds the task's arguments to the method's first names, `self` "
     "included: a bound method's parameters were evaluated with the names shifted by one."),
    ("nav", "planners/UPOM/UPOM.py",
     'if self.domain == "SD" and cmd.__name__ == "helpRobot":',
     'if self.domain in ("SD", "nav") and cmd.__name__ == "helpRobot":',
     "UPOM books helpRobot's cost 7 only for a domain named SD (the acting side does it for "
     "nav): with --domain nav every rollout reaching helpRobot stopped on a KeyError."),
    ("deliver", "domains/deliver/domain_deliver.py",
     "        t1 = time()\n        while(time() - t1 < 3):\n            pass\n        return SUCCESS",
     "        return SUCCESS  # side-by-side fix: no 3 s busy wait (wall clock only)",
     "`wait` busy-waits 3 s of wall clock in acting (nothing on the Counter clock): runs hit "
     "the timeout. It returns at once."),
]

# The deliver shims: the modules its old-style files import, forwarding to the
# running engine (from setup_reference.sh, ours). On PYTHONPATH for deliver only.
SHIMS = {
    "domain_constants.py": "from domains.constants import *\n",
    "RAE1_and_RAEplan.py": (
        "# the old `ape` module, forwarding to the running rae actor\n"
        "actor = None\n"
        "def do_task(task, *args): return actor.do_task(task, *args)\n"
        "def do_command(cmd, *args): return actor.do_command(cmd, *args)\n"
        "def declare_task(t, *args): return actor.declare_task(t, *args)\n"
        "def declare_methods(t, *ms): return actor.declare_methods(t, *ms)\n"
        "def declare_heuristic(t, h): return actor.declare_heuristic(t, h)\n"
        "def declare_commands(cs): pass\n"),
    "state.py": "# set by the patched RAE.py\nstate = None\nrv = None\n",
    "timer.py": "from shared.timer import *\nfrom shared.timer import globalTimer, DURATION\n",
    "GLOBALS.py": "from shared.GLOBALS import *\n",
    "gui.py": "from shared.gui import *\n",
    "domain_orderFulfillment.py": (
        "# what the problem files import; rv and state first\n"
        "from state import rv, state\nfrom domains.deliver.domain_deliver import *\n"),
    "env_orderFulfillment.py": "from domains.deliver.env_deliver import *\n",
}

ADDED = [
    ("nav", "domains/nav/nav_adapter.py", "crates/domains/nav/reference/nav_adapter.py",
     "runs the old-style nav domain in the class-based actor (methods bound to an object, "
     "`alg` forwarding to the actor), loads a problem (NAV_SET, default auto) and seeds numpy "
     "from NAV_SEED."),
    ("rescue", "run_rescue.py", "crates/domains/rescue/tools/run_reference.py",
     "a wrapper of main.py (`python run_rescue.py --problem P ...`): Setup builds no rescue "
     "domain; the problem files are <p>_SR.py with ResetState() and import modules that do not "
     "exist; both supplied at run time (its doc lists them)."),
]


def fail(msg):
    sys.stderr.write("prepare_reference.py: %s\n" % msg)
    sys.exit(2)


def prepare(ref, dest):
    """Copy REF to DEST and apply every fix; returns the lines of FIXES.md."""
    if not os.path.isfile(os.path.join(ref, "main.py")) or \
            not os.path.isdir(os.path.join(ref, "domains", "deliver")):
        fail("%s is not a rae_release checkout (no main.py, domains/deliver)" % ref)
    if os.path.exists(dest):
        if not os.path.exists(os.path.join(dest, MARK)):
            fail("%s exists and was not made by this script: not touched" % dest)
        shutil.rmtree(dest)
    shutil.copytree(ref, dest, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    for d, _, files in os.walk(dest):
        for f in files + ["."]:
            p = os.path.join(d, f)
            os.chmod(p, os.stat(p).st_mode | 0o200)
    open(os.path.join(dest, MARK), "w").close()
    doc = ["# Fixes applied to this copy of the reference", "",
           "Made by `tools/reference/prepare_reference.py %s %s`. Only what stops the reference"
           % (ref, dest), "from running is changed; each edit is marked `side-by-side fix`.", ""]
    n = 0
    for domains, rel, old, new, why in EDITS:
        path = os.path.join(dest, rel)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        if text.count(old) != 1:
            fail("%s: the anchor of a fix is not there exactly once: the checkout differs" % rel)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text.replace(old, new))
        n += 1
        doc.append("%d. `%s` (%s): %s" % (n, rel, domains, why))
    for domain, rel, src, why in ADDED:
        shutil.copy(os.path.join(ROOT, src), os.path.join(dest, rel))
        n += 1
        doc.append("%d. added `%s` (%s; ours, from `%s`): %s" % (n, rel, domain, src, why))
    sys.path.insert(0, HERE)
    import explore_port  # noqa: E402 (beside this file)
    explore_port.port(dest)
    n += 1
    doc.append("%d. `domains/explore/domain_explore.py` rewritten, `problemN_explore.py` wrappers "
               "added (explore; `tools/reference/explore_port.py`): the domain is of the old "
               "module-level style (`import RAE1_and_RAEplan as alg`, `from state import state`) "
               "that the released engine cannot import, its problem files are `problemN_EE.py` "
               "with `ResetState()`; the port makes it the class style mechanically." % n)
    shim = os.path.join(dest, "shim")
    os.makedirs(shim)
    for name, text in SHIMS.items():
        with open(os.path.join(shim, name), "w") as f:
            f.write(text)
    for sub in ("problems", "problems/auto", "problems/manual"):
        open(os.path.join(dest, "domains/deliver", sub, "__init__.py"), "a").close()
    n += 1
    doc.append("%d. added `shim/` (deliver; from `crates/domains/deliver/reference/"
               "setup_reference.sh`): the modules deliver's old-style files import "
               "(RAE1_and_RAEplan, state, timer, GLOBALS, gui, domain_constants, "
               "domain_orderFulfillment, env_orderFulfillment), forwarding to the running "
               "engine; deliver runs with `PYTHONPATH=DEST/shim:DEST`." % n)
    doc += ["", "## How each domain is run (from DEST)", "",
            "- fetch: `python main.py --domain fetch --problem P --heuristic domainSpecific ...` "
            "(the default h2 raises a KeyError at the depth limit)",
            "- nav: `NAV_SEED=S python main.py --domain nav --problem P ...`",
            "- explore: `python main.py --domain explore --problem P ...`",
            "- rescue: `python run_rescue.py --problem P ...`",
            "- deliver: `PYTHONPATH=DEST/shim:DEST python main.py --domain deliver --problem P ...`",
            "", "with `--planner None` (RAE alone) or `--planner UPOM --n_RO N`.", ""]
    with open(os.path.join(dest, "FIXES.md"), "w") as f:
        f.write("\n".join(doc))
    return doc


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: prepare_reference.py REFERENCE_CHECKOUT DEST\n")
        return 2
    for line in prepare(os.path.abspath(argv[1]), os.path.abspath(argv[2])):
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
