#!/usr/bin/env bash
# Make a copy of the reference (patras91/rae_release) that runs its deliver
# domain, for sanity runs and the side-by-side comparison.
#
#   setup_reference.sh REFERENCE_CHECKOUT DEST
#   cd DEST && PYTHONPATH=DEST/shim:DEST python3.7 main.py --domain deliver \
#       --problem problem12 --planner None      # or --planner UPOM --n_RO 100
#
# The reference's deliver domain is written for an older engine (module-level
# `ape` calls, `from state import state`, plain functions as methods, locks on
# state dicts); the released engine expects domain classes. This script leaves
# the domain and problem files as they are and adds shims and small patches
# (each marked "sanity-run patch" in the copy):
#  1. shim/: the modules the old files import (RAE1_and_RAEplan as `ape`,
#     state, timer, GLOBALS, gui, domain_constants, domain_orderFulfillment,
#     env_orderFulfillment), forwarding to the running engine;
#  2. actors/RAE/RAE.py: InitializeDomain imports problems/auto/<problem>_OF.py
#     and calls its ResetState(); add_new_method accepts plain functions;
#  3. actors/RAE/RAE1Stack.py: GetMethodInstances and EvaluateParameters count
#     no `self` for plain functions (else parameterised methods get no
#     parameters);
#  4. shared/gui.py: gym_minigrid imports made optional (animation only), and
#     Simulate returns when gui.start has not run yet (a stack may print first:
#     a NameError killed about one run in ten);
#  5. domains/deliver/domain_deliver.py: `wait` does not busy-wait 3 s of wall
#     clock in acting (it books nothing on the reference's Counter clock).
# Known: about one run in ten hangs in the engine's semaphore hand-off; bound
# every run with `timeout`.
set -euo pipefail
ref="${1:?usage: setup_reference.sh REFERENCE_CHECKOUT DEST}"
dest="${2:?usage: setup_reference.sh REFERENCE_CHECKOUT DEST}"
if [ ! -f "$ref/main.py" ] || [ ! -d "$ref/domains/deliver" ]; then
    echo "setup_reference.sh: $ref is not a rae_release checkout" >&2
    exit 2
fi
rm -rf "$dest"
cp -r "$ref" "$dest"
chmod -R u+w "$dest"
cd "$dest"
touch domains/deliver/problems/__init__.py domains/deliver/problems/auto/__init__.py domains/deliver/problems/manual/__init__.py
mkdir -p shim
cat > shim/domain_constants.py <<'EOF'
from domains.constants import *
EOF
cat > shim/RAE1_and_RAEplan.py <<'EOF'
# the old `ape` module, forwarding to the running rae actor
actor = None
def do_task(task, *args): return actor.do_task(task, *args)
def do_command(cmd, *args): return actor.do_command(cmd, *args)
def declare_task(t, *args): return actor.declare_task(t, *args)
def declare_methods(t, *ms): return actor.declare_methods(t, *ms)
def declare_heuristic(t, h): return actor.declare_heuristic(t, h)
def declare_commands(cs): pass
EOF
cat > shim/state.py <<'EOF'
# the shared state and rigid variables, set by the patched RAE.py
state = None
rv = None
EOF
printf 'from shared.timer import *\nfrom shared.timer import globalTimer, DURATION\n' > shim/timer.py
printf 'from shared.GLOBALS import *\n' > shim/GLOBALS.py
printf 'from shared.gui import *\n' > shim/gui.py
cat > shim/domain_orderFulfillment.py <<'EOF'
# what the problem files import; rv and state first (env_deliver imports rv from here)
from state import rv, state
from domains.deliver.domain_deliver import *
EOF
printf 'from domains.deliver.env_deliver import *\n' > shim/env_orderFulfillment.py
python3 - <<'EOF'
def patch(path, old, new):
    s = open(path).read()
    if old not in s:
        raise SystemExit("setup_reference.sh: %s is not as expected" % path)
    open(path, "w").write(s.replace(old, new, 1))

patch("actors/RAE/RAE.py", """        if domain in ['AIRS_dev', 'Mobipick']:
            pass
        else:""", """        if domain in ['AIRS_dev', 'Mobipick']:
            pass
        elif domain == 'deliver':
            # sanity-run patch: the old-style deliver domain through shims
            import state as stmod, RAE1_and_RAEplan as ape
            from shared.state import StateDict
            StateDict.AcquireLock = lambda self, k: None
            StateDict.ReleaseLock = lambda self, k: None
            stmod.state, stmod.rv, ape.actor = self.state, self.rv, self
            import actors.RAE.RAE1Stack as stack
            stack.state, stack.rv = self.state, self.rv
            module = 'domains.deliver.problems.auto.' + problem + '_OF'
            print("Importing ", module)
            self.problemModule = importlib.import_module(module)
            self.problemModule.ResetState()
        else:""")
patch("actors/RAE/RAE.py", """            assert(m.__code__.co_argcount - 1 >= q)
            
            # ensure that the variable names of the 
            # first q parameters of m match with the parameters of task t
            assert(m.__code__.co_varnames[1:q+1] == taskArgs)""", """            off = 1 if hasattr(m, '__self__') else 0  # sanity-run patch: plain functions
            assert(m.__code__.co_argcount - off >= q)
            assert(m.__code__.co_varnames[off:q+off] == taskArgs)""")
patch("actors/RAE/RAE1Stack.py", """            if len(tArgs) < q - 1:""", """            selfArg = 1 if hasattr(m, '__self__') else 0  # sanity-run patch: plain functions
            if len(tArgs) < q - selfArg:""")
patch("actors/RAE/RAE1Stack.py", """        for i in range(0, len(tArgs)):
            globals()[mArgs[i]] = tArgs[i]""", """        off = 1 if mArgs and mArgs[0] == 'self' else 0  # sanity-run patch
        for i in range(0, len(tArgs)):
            globals()[mArgs[i + off]] = tArgs[i]""")
patch("shared/gui.py", """from gym_minigrid.wrappers import *
from gym_minigrid.window import Window
from gym_minigrid.envs.keycorridor_GBLA import RoomDes, Observability, World, EnvDes, TaskDes""", """try:  # sanity-run patch: optional (animation only)
    from gym_minigrid.wrappers import *
    from gym_minigrid.window import Window
    from gym_minigrid.envs.keycorridor_GBLA import RoomDes, Observability, World, EnvDes, TaskDes
except ImportError:
    pass""")
patch("shared/gui.py", """def Simulate(*t):
""", """def Simulate(*t):
    if 'gParams' not in globals():  # sanity-run patch: a stack may print before gui.start ran
        return
""")
patch("domains/deliver/domain_deliver.py", """        t1 = time()
        while(time() - t1 < 3):
            pass
        return SUCCESS""", """        return SUCCESS  # sanity-run patch: no 3 s busy wait (wall clock only)""")
EOF
echo "setup_reference.sh: $dest is ready"
