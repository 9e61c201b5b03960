"""Run the reference's old-style nav domain (domain_nav.py, env_nav.py,
problem files with ResetState) unchanged inside its release's class-based
actor, for comparison runs (ours; prepare.py copies it into a COPY of the
reference). The domain file is executed with stand-ins for its imports
(alg forwards to the actor); its methods get a `self` first argument, as
the actor's checks of method signatures expect of a class's methods."""
import os, re, sys, types, random
import numpy
from domains import constants
from shared import gui, GLOBALS
from shared import timer as shared_timer
import actors.RAE.RAE1Stack as stackmod

HERE = os.path.dirname(os.path.abspath(__file__))

def _strip_imports(src):
    out = []
    for line in src.splitlines():
        if re.match(r"^(from|import)\s", line):
            out.append("pass")
        else:
            out.append(line)
    return "\n".join(out)

class _Alg:
    def __init__(self, actor, binder):
        self.actor, self.binder = actor, binder
    def do_task(self, t, *a): return self.actor.do_task(t, *a)
    def do_command(self, c, *a): return self.actor.do_command(c, *a)
    def declare_commands(self, *a, **k): pass
    def declare_task(self, t, *a): self.actor.declare_task(t, *a)
    def declare_methods(self, t, *ms):
        self.actor.declare_methods(t, *[types.MethodType(m, self.binder) for m in ms])
    def declare_heuristic(self, t, h): self.actor.declare_heuristic(t, h)

class NavDomain:
    def __init__(self, state, rv, actor):
        seed = os.environ.get("NAV_SEED")
        if seed is not None:
            numpy.random.seed(int(seed))
        stackmod.state, stackmod.rv = state, rv  # EvaluateParameters evals there
        ns = {"__name__": "domain_nav_adapted"}
        for k in dir(constants):
            if not k.startswith("__"):
                ns[k] = getattr(constants, k)
        ns.update(alg=_Alg(actor, self), state=state, rv=rv, gui=gui, GLOBALS=GLOBALS,
                  globalTimer=shared_timer.globalTimer, numpy=numpy, random=random)
        src = open(os.path.join(HERE, "domain_nav.py")).read()
        src = re.sub(r"^def (\w+_Method\d)\(", r"def \1(self, ", src, flags=re.M)
        exec(compile(_strip_imports(src), "domain_nav.py", "exec"), ns)
        env = open(os.path.join(HERE, "env_nav.py")).read()
        exec(compile(_strip_imports(env), "env_nav.py", "exec"), ns)
        self.ns = ns

def load_problem(problem, state, rv):
    path = os.path.join(HERE, "problems", os.environ.get("NAV_SET", "auto"), problem + "_SD.py")
    ns = {"NIL": constants.NIL, "UNK": constants.UNK, "DURATION": shared_timer.DURATION,
          "state": state, "rv": rv}
    exec(compile(_strip_imports(open(path).read()), path, "exec"), ns)
    ns["ResetState"]()
    if not hasattr(state, "status"):
        state.status = {r: "free" for r in rv.ROBOTS}
    return types.SimpleNamespace(tasks=ns["tasks"], eventsEnv=ns["eventsEnv"])
