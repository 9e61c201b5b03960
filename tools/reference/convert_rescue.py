#!/usr/bin/env python3
"""Convert the reference's rescue ("SR") problem files into TOML problem files.

    python3 tools/reference/convert_rescue.py REFERENCE_CHECKOUT OUT_DIR

REFERENCE_CHECKOUT is a checkout of patras91/rae_release (BSD-3); every
folder under domains/rescue/problems/ (auto, manual, training) becomes
OUT_DIR/<set>/<problem>.toml (`problem19_SR.py` -> `problem19.toml`).

A problem file is data written as Python: it imports `domain_searchAndRescue`,
`timer` and `state` (modules the checkout does not have). We run each file
with small stand-ins for those three modules (a namespace for `rv`, one for
`state`, one for `DURATION`), call its `ResetState()`, and write what it set.
None of the reference's domain code is imported. Standard library only; the
output depends only on the input files (sorted, fixed formatting), so a
second run leaves `git status` clean.
"""

import ast
import math
import os
import sys
import types

UNK = "Unknown"  # the reference's domains/constants.py spells them so
OK = "ok"
NIL = "nil"

# The reference's status words, and ours (snake case, one enum per kind).
PERSON_STATUS = {UNK: "unknown", "OK": "ok", OK: "ok", "injured": "injured", "dead": "dead"}
LOCATION_STATUS = {UNK: "unknown", "hasDebri": "has_debri", "clear": "clear", "OK": "ok"}
ROBOT_STATUS = {UNK: "unknown", "free": "free", "busy": "busy"}
ROBOT_REAL = {"OK": "ok", OK: "ok"}
ROBOT_KIND = {"wheeled": "wheeled", "uav": "uav"}
WEATHER = {"clear": "clear", "rainy": "rainy", "foggy": "foggy", "dustStorm": "dust_storm"}
ALTITUDE = {"high": "high", "low": "low"}
TASKS = {
    "moveTo": ("move_to", ["robot", "location"]),
    "rescue": ("rescue", ["robot", "person"]),
    "helpPerson": ("help_person", ["robot", "person"]),
    "getSupplies": ("get_supplies", ["robot"]),
    "survey": ("survey", ["robot", "location"]),
    "getRobot": ("get_robot", []),
    "adjustAltitude": ("adjust_altitude", ["robot"]),
}


class ConvertError(Exception):
    """A problem file this converter cannot read, with its name and why."""


class Namespace:
    """An object that takes any attribute (the stand-in for rv, state, DURATION)."""


def stand_ins():
    """The three modules a problem file imports, and the objects it writes."""
    rv, state, duration = Namespace(), Namespace(), Namespace()
    duration.TIME, duration.COUNTER = None, None
    dom = types.ModuleType("domain_searchAndRescue")
    dom.rv, dom.UNK, dom.OK, dom.NIL = rv, UNK, OK, NIL
    dom.__all__ = ["rv", "UNK", "OK", "NIL"]
    timer = types.ModuleType("timer")
    timer.DURATION = duration
    st = types.ModuleType("state")
    st.state = state
    return {"domain_searchAndRescue": dom, "timer": timer, "state": st}, rv, state, duration


def run_problem(path):
    """Execute one problem file with the stand-ins; return (rv, state, duration, tasks, events)."""
    modules, rv, state, duration = stand_ins()
    saved = {k: sys.modules.get(k) for k in modules}
    sys.modules.update(modules)
    try:
        with open(path) as f:
            source = f.read()
        scope = {"__name__": "problem", "__file__": path}
        exec(compile(source, path, "exec"), scope)
        if "ResetState" not in scope:
            raise ConvertError("%s: no ResetState()" % path)
        scope["ResetState"]()
    finally:
        for k, v in saved.items():
            if v is None:
                sys.modules.pop(k, None)
            else:
                sys.modules[k] = v
    return source, rv, state, duration, scope.get("tasks", {}), scope.get("eventsEnv", {})


def source_order(source, attr):
    """The names of `rv.ATTR = {...}` in the order the file writes them (a
    Python set has no order of its own; we keep the author's)."""
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Assign) and len(node.targets) == 1:
            t = node.targets[0]
            if isinstance(t, ast.Attribute) and t.attr == attr and getattr(t.value, "id", None) == "rv":
                if isinstance(node.value, (ast.Set, ast.List, ast.Tuple)):
                    return [ast.literal_eval(e) for e in node.value.elts]
                if isinstance(node.value, ast.Dict) and not node.value.keys:
                    return []
    return None


def q(s):
    """A TOML basic string."""
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def num(x):
    """A TOML number: integers as integers, others with repr's round trip."""
    if isinstance(x, bool):
        raise ConvertError("a boolean where a number belongs: %r" % (x,))
    if isinstance(x, int) or (isinstance(x, float) and x.is_integer()):
        return str(int(x))
    if isinstance(x, float) and math.isfinite(x):
        return repr(x)
    raise ConvertError("not a finite number: %r" % (x,))


def loc(l, where):
    """A location (x, y) as a TOML array."""
    if not (isinstance(l, tuple) and len(l) == 2 and all(isinstance(c, (int, float)) for c in l)):
        raise ConvertError("%s: a location must be a pair of numbers, got %r" % (where, l))
    return "[%s, %s]" % (num(l[0]), num(l[1]))


def word(table, value, where):
    """The reference's word `value` in our spelling, refusing words it lacks."""
    if value not in table:
        raise ConvertError("%s: unknown value %r (known: %s)" % (where, value, ", ".join(map(repr, table))))
    return q(table[value])


def durations(table, where):
    """A DURATION table: numbers, or "distance" for the move cost function."""
    lines = []
    for name in sorted(table):
        v = table[name]
        if callable(v):
            # GetCostOfMove(r, l1, l2, dist) returns dist: check it does.
            if v("r", (0, 0), (1, 1), 7.25) != 7.25:
                raise ConvertError("%s.%s: a cost function that is not the distance" % (where, name))
            lines.append("%s = \"distance\"" % name)
        else:
            lines.append("%s = %s" % (name, num(v)))
    return lines


def get(d, key, default=None):
    return d.get(key, default) if isinstance(d, dict) else default


def convert(path, rel):
    """One problem file as the text of its TOML file."""
    source, rv, state, duration, tasks, events = run_problem(path)
    name = os.path.basename(path)[: -len("_SR.py")]
    st = {k: v for k, v in vars(state).items()}
    robot_kind = st.get("robotType", {})
    locs = st.get("loc", {})
    robots = list(robot_kind)
    status, real = st.get("status", {}), st.get("realStatus", {})
    people = []  # persons: in state.loc, or named in a status (manual files)
    for k in list(locs) + list(status) + list(real):
        if isinstance(k, str) and k not in robot_kind and k not in people:
            people.append(k)
    out = ["# Converted by tools/reference/convert_rescue.py from the reference's",
           "# %s (patras91/rae_release, BSD-3; see ../../LICENSE.txt)." % rel,
           "domain = \"rescue\"", "name = %s" % q(name), "source = %s" % q(rel), ""]

    out.append("[map]")
    wheeled = source_order(source, "WHEELEDROBOTS")
    if wheeled is None:
        raise ConvertError("%s: no rv.WHEELEDROBOTS" % path)
    out.append("wheeled = [%s]" % ", ".join(q(r) for r in wheeled))
    for attr, key in (("DRONES", "drones"), ("LARGEROBOTS", "large")):
        order = source_order(source, attr)
        if order is not None:
            out.append("%s = [%s]" % (key, ", ".join(q(r) for r in order)))
    obstacles = sorted(getattr(rv, "OBSTACLES", {}) or [])
    out.append("obstacles = [%s]" % ", ".join(loc(o, "rv.OBSTACLES") for o in obstacles))
    out.append("")

    out.append("[durations.counter]")
    if duration.COUNTER is None:
        raise ConvertError("%s: no DURATION.COUNTER" % path)
    out += durations(duration.COUNTER, "DURATION.COUNTER")
    out.append("")
    if duration.TIME is not None:
        out.append("[durations.time]")
        out += durations(duration.TIME, "DURATION.TIME")
        out.append("")

    images = st.get("currentImage", {})
    for r in robots:
        out.append("[[robots]]")
        out.append("name = %s" % q(r))
        out.append("kind = %s" % word(ROBOT_KIND, robot_kind[r], "state.robotType[%r]" % r))
        if r in locs:
            out.append("at = %s" % loc(locs[r], "state.loc[%r]" % r))
        if r in st.get("hasMedicine", {}):
            out.append("medicine = %s" % num(st["hasMedicine"][r]))
        if r in status:
            out.append("status = %s" % word(ROBOT_STATUS, status[r], "state.status[%r]" % r))
        if r in real:
            out.append("real_status = %s" % word(ROBOT_REAL, real[r], "state.realStatus[%r]" % r))
        if r in st.get("altitude", {}):
            out.append("altitude = %s" % word(ALTITUDE, st["altitude"][r], "state.altitude[%r]" % r))
        if get(images, r) is not None:
            raise ConvertError("%s: state.currentImage[%r] is not None" % (path, r))
        out.append("")

    for p in people:
        out.append("[[persons]]")
        out.append("name = %s" % q(p))
        if p in locs:
            out.append("at = %s" % loc(locs[p], "state.loc[%r]" % p))
        if p in status:
            out.append("status = %s" % word(PERSON_STATUS, status[p], "state.status[%r]" % p))
        if p in real:
            out.append("real_status = %s" % word(PERSON_STATUS, real[p], "state.realStatus[%r]" % p))
        out.append("")

    places = set(k for k in list(status) + list(real) if isinstance(k, tuple))
    places |= set(st.get("realPerson", {})) | set(st.get("weather", {}))
    for l in sorted(places):
        out.append("[[locations]]")
        out.append("at = %s" % loc(l, "a location key"))
        if l in status:
            out.append("status = %s" % word(LOCATION_STATUS, status[l], "state.status[%r]" % (l,)))
        if l in real:
            out.append("real_status = %s" % word(LOCATION_STATUS, real[l], "state.realStatus[%r]" % (l,)))
        person = get(st.get("realPerson", {}), l)
        if person is not None:
            out.append("person = %s" % q(person))
        if l in st.get("weather", {}):
            out.append("weather = %s" % word(WEATHER, st["weather"][l], "state.weather[%r]" % (l,)))
        out.append("")

    if any(v is not None for v in st.get("newRobot", {}).values()):
        raise ConvertError("%s: state.newRobot[1] is not None" % path)
    extra = set(st) - {"loc", "hasMedicine", "robotType", "status", "altitude", "currentImage",
                       "realStatus", "realPerson", "newRobot", "weather"}
    if extra:
        raise ConvertError("%s: state variables this converter does not know: %s" % (path, sorted(extra)))

    for at in sorted(tasks):
        for t in tasks[at]:
            if t[0] not in TASKS:
                raise ConvertError("%s: unknown task %r" % (path, t[0]))
            ours, fields = TASKS[t[0]]
            if len(t) - 1 != len(fields):
                raise ConvertError("%s: task %r takes %d arguments" % (path, t[0], len(fields)))
            out.append("[[tasks]]")
            out.append("at = %s" % num(at))
            out.append("task = %s" % q(ours))
            for f, v in zip(fields, t[1:]):
                out.append("%s = %s" % (f, loc(v, "tasks[%r]" % at) if f == "location" else q(v)))
            out.append("")
    if events:
        raise ConvertError("%s: eventsEnv is not empty; the rescue domain has no events" % path)
    return "\n".join(out).rstrip("\n") + "\n"


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: convert_rescue.py REFERENCE_CHECKOUT OUT_DIR\n")
        return 2
    ref, out_dir = argv[1], argv[2]
    problems = os.path.join(ref, "domains", "rescue", "problems")
    if not os.path.isfile(os.path.join(ref, "domains", "rescue", "domain_rescue.py")) or not os.path.isdir(problems):
        sys.stderr.write("convert_rescue.py: %s is not a rae_release checkout "
                         "(no domains/rescue/domain_rescue.py and problems/)\n" % ref)
        return 2
    count = 0
    for set_name in sorted(os.listdir(problems)):
        folder = os.path.join(problems, set_name)
        if not os.path.isdir(folder):
            continue
        target = os.path.join(out_dir, set_name)
        os.makedirs(target, exist_ok=True)
        for f in sorted(os.listdir(folder)):
            if not f.endswith("_SR.py"):
                continue
            rel = "domains/rescue/problems/%s/%s" % (set_name, f)
            try:
                text = convert(os.path.join(folder, f), rel)
            except ConvertError as e:
                sys.stderr.write("convert_rescue.py: %s\n" % e)
                return 1
            with open(os.path.join(target, f[: -len("_SR.py")] + ".toml"), "w") as g:
                g.write(text)
            count += 1
    print("convert_rescue.py: wrote %d problems under %s" % (count, out_dir))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
