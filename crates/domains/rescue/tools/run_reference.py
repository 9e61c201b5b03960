#!/usr/bin/env python3
"""Run the reference's rescue domain as shipped, with the small adapter it needs.

    cd COPY_OF_RAE_RELEASE && python3.7 /path/to/run_reference.py --problem problem19 [main.py flags]

The flags are main.py's (--planner None for RAE alone, --n_RO, --depth,
--heuristic, ...); --domain is set to rescue. What the shipped code lacks,
and this adapter supplies (the reference's own files are not changed):

1. shared/setup.py's Setup builds the domain and environment only for
   fetch, AIRS, Mobipick and UnitTest: for "rescue" it builds none, so no
   task has methods. Here Setup also builds RescueDomain and RescueEnv from
   domains/rescue/domain_rescue.py for "rescue".
2. actors/RAE/RAE.py imports the problem as module
   domains.rescue.problems.auto.<problem>_rescue and calls its
   SetInitialStateVariables(state, rv); the files are named <problem>_SR.py
   and define ResetState() instead. Here the file is loaded from its path
   and ResetState() called.
3. The problem files import `domain_searchAndRescue`, `timer` and `state`,
   modules that do not exist: here `timer` is shared/timer.py (so DURATION
   is the one the actor reads), `state` holds the actor's state object, and
   `domain_searchAndRescue` gives `rv` (the actor's), UNK and OK.
4. shared/gui.py imports gym_minigrid, which needs gym (not a dependency of
   the planners): empty stand-ins for its modules.
5. main.py starts the actor's thread before gui.start() defines
   gui.gParams; a command that prints at once (a failed first
   changeAltitude) then dies with a NameError and the run hangs (seen in 1
   of 10 runs of problem91). gParams is set before the actor starts.
"""

import importlib.util
import os
import runpy
import sys
import types

sys.path.insert(0, os.getcwd())


def stub_gui_dependencies():
    """shared/gui.py imports gym_minigrid (which needs gym) for fetch's
    animation only; give it empty stand-ins so the import succeeds."""
    names = {
        "gym_minigrid": [],
        "gym_minigrid.wrappers": [],
        "gym_minigrid.window": ["Window"],
        "gym_minigrid.envs": [],
        "gym_minigrid.envs.keycorridor_GBLA": ["RoomDes", "Observability", "World", "EnvDes", "TaskDes"],
    }
    for name, attrs in names.items():
        m = types.ModuleType(name)
        for a in attrs:
            setattr(m, a, type(a, (), {}))
        sys.modules[name] = m


stub_gui_dependencies()

from domains import constants  # noqa: E402
from shared import timer as shared_timer  # noqa: E402
import shared.setup as setup  # noqa: E402
import actors.RAE.RAE as rae_module  # noqa: E402

PROBLEM_SET = os.environ.get("RESCUE_SET", "auto")


def initialize_domain(self, domain, problem, startState=None):
    self.domain = domain
    dom = types.ModuleType("domain_searchAndRescue")
    dom.rv, dom.UNK, dom.OK, dom.NIL = self.rv, constants.UNK, constants.OK, constants.NIL
    dom.__all__ = ["rv", "UNK", "OK", "NIL"]
    st = types.ModuleType("state")
    st.state = self.state
    sys.modules.update({"domain_searchAndRescue": dom, "timer": shared_timer, "state": st})
    path = os.path.join("domains", "rescue", "problems", PROBLEM_SET, problem + "_SR.py")
    spec = importlib.util.spec_from_file_location("rescue_problem", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.ResetState()
    self.problemModule = module


original_setup_init = setup.Setup.__init__


def setup_init(self, domain, problem, actor, useLearningStrategy, planner, plannerParams, v, startState=None):
    original_setup_init(self, domain, problem, actor, useLearningStrategy, planner, plannerParams, v, startState)
    if domain == "rescue":
        from domains.rescue.domain_rescue import RescueDomain, RescueEnv
        self.env = RescueEnv(self.state, self.rv)
        self.domain = RescueDomain(self.state, self.rv, self.actor, self.env)


rae_module.rae.InitializeDomain = initialize_domain
from shared import gui  # noqa: E402

gui.gParams = gui.GUIParams("rescue", "off", False)
setup.Setup.__init__ = setup_init

if "--domain" not in sys.argv:
    sys.argv += ["--domain", "rescue"]
runpy.run_path("main.py", run_name="__main__")
