#!/usr/bin/env python3
"""Convert the reference's nav ("SD", spring doors) problem files to TOML.

    python3 tools/reference/convert_nav.py REFERENCE_CHECKOUT OUT_DIR

REFERENCE_CHECKOUT is a checkout of patras91/rae_release (BSD-3); every
`domains/nav/problems/<set>/problemN_SD.py` (sets auto, manual, training)
becomes `OUT_DIR/<set>/problemN.toml`, in the format that
crates/domains/nav/README.md describes.

A problem file is data written as Python: it imports `domain_springDoor`,
`timer` and `state` and assigns the duration tables, the rigid variables
(`rv.*`), a `ResetState()` that sets the state variables, `tasks` and
`eventsEnv`. It is executed here with small stand-in modules for those
imports (never the reference's domain code), then `ResetState()` is
called, and what it set is written out. Standard library only; the output
is deterministic (a second run gives the same bytes).
"""

import os
import re
import sys
import types

NIL = "nil"  # the reference's domains/constants.py
UNK = "Unknown"

# The duration tables' keys, in the order a converted file lists them.
DURATION_KEYS = [
    "unlatch1", "unlatch2", "holdDoor", "passDoor", "releaseDoor",
    "closeDoors", "move", "take", "put", "helpRobot",
]
SETS = ["auto", "manual", "training"]


class ConvertError(Exception):
    """A problem file this converter cannot read faithfully."""


class Bag:
    """Stands in for the reference's State, RV and Duration objects."""


def stand_ins():
    """Fresh stand-in modules for one problem file's imports."""
    state, rv, duration = Bag(), Bag(), Bag()
    duration.TIME, duration.COUNTER = {}, {}
    dom = types.ModuleType("domain_springDoor")
    dom.NIL, dom.UNK, dom.rv, dom.state = NIL, UNK, rv, state
    dom.__all__ = ["NIL", "UNK", "rv", "state"]
    timer = types.ModuleType("timer")
    timer.DURATION = duration
    st = types.ModuleType("state")
    st.state, st.rv = state, rv
    return {"domain_springDoor": dom, "timer": timer, "state": st}, state, rv, duration


def load(path):
    """Execute one problem file with the stand-ins; return what it holds."""
    mods, state, rv, duration = stand_ins()
    saved = {k: sys.modules.get(k) for k in mods}
    sys.modules.update(mods)
    try:
        with open(path, encoding="utf-8") as f:
            code = compile(f.read(), path, "exec")
        env = {"__name__": "problem"}
        exec(code, env)  # noqa: S102 - the reference's data files, by design
        if "ResetState" not in env:
            raise ConvertError("no ResetState()")
        env["ResetState"]()
    finally:
        for k, v in saved.items():
            if v is None:
                sys.modules.pop(k, None)
            else:
                sys.modules[k] = v
    return env, state, rv, duration


def toml_str(s):
    return '"' + str(s).replace("\\", "\\\\").replace('"', '\\"') + '"'


def toml_num(v, what):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ConvertError("%s: expected a number, got %r" % (what, v))
    if isinstance(v, float) and v.is_integer():
        v = int(v)
    return str(v)


def location(v, what):
    if isinstance(v, bool) or not isinstance(v, int):
        raise ConvertError("%s: a location must be an integer, got %r" % (what, v))
    return str(v)


def inline(pairs):
    return "{ " + ", ".join("%s = %s" % (k, v) for k, v in pairs) + " }"


def convert(path, set_name, stem):
    """The TOML text of one problem file."""
    env, state, rv, duration = load(path)
    robots = list(rv.ROBOTS)
    doors = list(rv.DOORS)
    out = []
    put = out.append
    put("# Converted by tools/reference/convert_nav.py from the reference's")
    put("# domains/nav/problems/%s/%s_SD.py (patras91/rae_release, BSD-3;" % (set_name, stem))
    put("# see problems/reference/README.md). Do not edit: convert again.")
    put('domain = "nav"')
    put("name = %s" % toml_str(stem))
    put("source = %s" % toml_str("domains/nav/problems/%s/%s_SD.py" % (set_name, stem)))
    put("")

    # Duration tables.
    for table, attr in (("counter", "COUNTER"), ("time", "TIME")):
        d = getattr(duration, attr)
        unknown = sorted(set(d) - set(DURATION_KEYS))
        if unknown:
            raise ConvertError("DURATION.%s: unknown commands %s" % (attr, unknown))
        put("[durations.%s]" % table)
        for k in DURATION_KEYS:
            if k in d:
                put("%s = %s" % (k, toml_num(d[k], "DURATION.%s[%r]" % (attr, k))))
        put("")

    # The rigid variables.
    put("[map]")
    put("locations = [%s]" % ", ".join(location(l, "rv.LOCATIONS") for l in rv.LOCATIONS))
    put("robots = [%s]" % ", ".join(toml_str(r) for r in robots))
    put("doors = [%s]" % ", ".join(toml_str(d) for d in doors))
    put("door_types = %s" % inline(
        (d, toml_str(rv.DOORTYPES[d])) for d in doors if d in rv.DOORTYPES))
    extra = sorted(set(rv.DOORTYPES) - set(doors))
    if extra:
        raise ConvertError("rv.DOORTYPES names doors not in rv.DOORS: %s" % extra)
    put("")
    for at, to in rv.EDGES.items():
        put("[[map.edges]]")
        put("at = %s" % location(at, "rv.EDGES"))
        put("to = [%s]" % ", ".join(location(l, "rv.EDGES[%r]" % at) for l in to))
        put("")
    for (a, b), d in rv.DOORLOCATIONS.items():
        put("[[map.door_locations]]")
        put("between = [%s, %s]" % (location(a, "rv.DOORLOCATIONS"), location(b, "rv.DOORLOCATIONS")))
        put("door = %s" % toml_str(d))
        put("")

    # The state variables ResetState() set.
    known = {"load", "status", "loc", "pos", "doorStatus", "doorType", "done"}
    unknown = sorted(set(vars(state)) - known)
    if unknown:
        raise ConvertError("ResetState sets unknown state variables %s" % unknown)
    put("[state]")
    put("load = %s" % inline((r, toml_str(v)) for r, v in state.load.items()))
    if hasattr(state, "status"):
        put("status = %s" % inline((r, toml_str(v)) for r, v in state.status.items()))
    else:
        put("# not in the source file (whose fetch would then fail on the missing")
        put("# variable): every robot free")
        put("status = %s" % inline((r, toml_str("free")) for r in robots))
    put("loc = %s" % inline((r, location(v, "state.loc[%r]" % r)) for r, v in state.loc.items()))
    pos = []
    for o, v in state.pos.items():
        pos.append((o, toml_str(v) if isinstance(v, str) else location(v, "state.pos[%r]" % o)))
    put("pos = %s" % inline(pos))
    put("door_status = %s" % inline((d, toml_str(v)) for d, v in state.doorStatus.items()))
    put("door_type = %s" % inline(
        (d, toml_str("unknown" if v == UNK else v)) for d, v in state.doorType.items()))
    if hasattr(state, "done"):
        put("# state.done (%r) is set by the source but read by no method: left out" % (state.done,))
    put("")

    # Tasks by arrival, in the reference's order.
    tasks = env.get("tasks")
    if not isinstance(tasks, dict):
        raise ConvertError("no tasks dictionary")
    events = env.get("eventsEnv", {})
    if events:
        raise ConvertError("eventsEnv is not empty (%r): the nav domain defines no event "
                           "functions, so the reference could not run it" % (events,))
    for at in sorted(tasks):
        if isinstance(at, bool) or not isinstance(at, int) or at < 1:
            raise ConvertError("tasks: arrival %r is not a positive integer" % (at,))
        for t in tasks[at]:
            put("[[tasks]]")
            put("at = %d" % at)
            name, args = t[0], list(t[1:])
            if name == "fetch" and len(args) == 3:
                put('task = "fetch"')
                put("robot = %s" % toml_str(args[0]))
                put("object = %s" % toml_str(args[1]))
                put("to = %s" % location(args[2], "tasks[%d] fetch" % at))
            elif name == "moveTo" and len(args) == 2:
                put('task = "move_to"')
                put("robot = %s" % toml_str(args[0]))
                put("to = %s" % location(args[1], "tasks[%d] moveTo" % at))
            elif name == "collision" and len(args) == 1:
                put('task = "collision"')
                put("robot = %s" % toml_str(args[0]))
            else:
                raise ConvertError("tasks[%d]: unknown task %r" % (at, t))
            put("")
    return "\n".join(out).rstrip("\n") + "\n"


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: convert_nav.py REFERENCE_CHECKOUT OUT_DIR\n")
        return 2
    ref, out_dir = argv[1], argv[2]
    problems = os.path.join(ref, "domains", "nav", "problems")
    if not (os.path.isfile(os.path.join(ref, "domains", "nav", "domain_nav.py"))
            and os.path.isdir(problems)):
        sys.stderr.write("convert_nav.py: %s is not a rae_release checkout "
                         "(no domains/nav/domain_nav.py and domains/nav/problems/)\n" % ref)
        return 2
    count = 0
    for set_name in SETS:
        folder = os.path.join(problems, set_name)
        if not os.path.isdir(folder):
            continue
        names = [f for f in os.listdir(folder) if re.fullmatch(r"problem\d+_SD\.py", f)]
        names.sort(key=lambda f: int(re.sub(r"\D", "", f)))
        os.makedirs(os.path.join(out_dir, set_name), exist_ok=True)
        for f in names:
            stem = f[: -len("_SD.py")]
            src = os.path.join(folder, f)
            try:
                text = convert(src, set_name, stem)
            except (ConvertError, AttributeError, KeyError, TypeError, ValueError) as e:
                sys.stderr.write("convert_nav.py: %s: %s\n" % (src, e))
                return 1
            with open(os.path.join(out_dir, set_name, stem + ".toml"), "w",
                      encoding="utf-8", newline="\n") as g:
                g.write(text)
            count += 1
    print("convert_nav.py: wrote %d problems under %s" % (count, out_dir))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
