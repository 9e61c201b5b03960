#!/usr/bin/env python3
"""Convert the reference's explore (EE) problem files into TOML problem files.

    python3 tools/reference/convert_explore.py REFERENCE_CHECKOUT OUT_DIR

REFERENCE_CHECKOUT is a checkout of patras91/rae_release (BSD-3); this writes
OUT_DIR/<set>/<problem>.toml for every set folder (auto, manual, training) of
domains/explore/problems/. Standard library only.

A problem file is Python: it assigns rigid variables (rv.*), the duration
tables, a ResetState() that assigns the initial state, and the `tasks` and
`eventsEnv` dictionaries. It is run here with small stand-ins for the modules
it imports (no code of the reference's domain is imported); ResetState() is
called on a stand-in state, and what it assigned is written out. Dictionary
orders are the file's (the reference's shortest paths break ties by them), so
the output is deterministic: a second run leaves the files as they were.
"""

import os
import sys

SETS = ("auto", "manual", "training")
NIL = "nil"
# The commands' duration table keys, in the order the files list them.
DURATION_KEYS = ("survey", "monitor", "screen", "sample", "process", "fly", "deposit",
                 "transferData", "take", "put", "move", "charge", "negotiate", "handleAlien")


class Namespace:
    """A stand-in for the reference's `state`, `rv` and `DURATION` objects."""


def alien_spotted(*args):
    """A stand-in for the reference's `alienSpotted` event function."""
    return args


class ConvertError(Exception):
    pass


def q(s):
    """A TOML basic string."""
    return '"' + str(s).replace("\\", "\\\\").replace('"', '\\"') + '"'


def num(x, where):
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise ConvertError("%s: expected a number, got %r" % (where, x))
    return repr(x) if isinstance(x, float) else str(x)


def load(path):
    """Run a problem file with stand-ins; return its namespace and state."""
    with open(path) as f:
        lines = f.readlines()
    # Drop the imports: their names are provided below.
    src = "".join(l for l in lines if not (l.startswith("from ") or l.startswith("import ")))
    state, rv, duration = Namespace(), Namespace(), Namespace()
    g = {"NIL": NIL, "state": state, "rv": rv, "DURATION": duration,
         "alienSpotted": alien_spotted, "__name__": "problem"}
    exec(compile(src, path, "exec"), g)
    if "ResetState" not in g:
        raise ConvertError("%s: no ResetState()" % path)
    g["ResetState"]()
    return g, state, rv, duration


def task_list(key, value, path):
    """The reference's tasks at one time: a list of [name, args...] lists.
    A file that gives one task unwrapped ([name, args...]) is read as that
    one task (the reference's actor would iterate over its characters)."""
    if isinstance(value, list) and value and isinstance(value[0], str):
        return [value], True
    if not isinstance(value, list) or not all(isinstance(t, list) for t in value):
        raise ConvertError("%s: tasks[%r] is not a list of tasks" % (path, key))
    return value, False


def task_toml(t, where):
    name = t[0]
    args = t[1:]
    out = ["task = %s" % q(name)]
    shapes = {
        "doActivities": ("robot", "activities"),
        "explore": ("robot", "activity", "location"),
        "getEquipment": ("robot", "activity"),
        "flyTo": ("robot", "location"),
        "moveTo": ("robot", "location"),
        "recharge": ("robot",),
        "depositData": ("robot",),
        "handleEmergency": ("robot", "location"),
    }
    if name not in shapes:
        raise ConvertError("%s: unknown task %r" % (where, name))
    if len(args) != len(shapes[name]):
        raise ConvertError("%s: %s takes %d arguments, got %r" % (where, name, len(shapes[name]), args))
    for field, value in zip(shapes[name], args):
        if field == "activities":
            acts = ", ".join("[%s, %s]" % (q(a), q(l)) for a, l in value)
            out.append("activities = [%s]" % acts)
        else:
            out.append("%s = %s" % (field, q(value)))
    return out


def convert(path, rel):
    g, state, rv, duration = load(path)
    stem = os.path.basename(path)[:-len(".py")]
    name = stem[:-len("_EE")] if stem.endswith("_EE") else stem
    out = []
    out.append("# Converted by tools/reference/convert_explore.py from the reference's")
    out.append("# %s (patras91/rae_release, BSD-3; see ../../LICENSE.txt)." % rel)
    out.append("domain = \"explore\"")
    out.append("name = %s" % q(name))
    out.append("source = %s" % q(rel))
    if hasattr(state, "storm"):
        storm = state.storm.get("active")
        if not isinstance(storm, bool):
            raise ConvertError("%s: state.storm['active'] is not a boolean" % path)
        out.append("storm = %s" % ("true" if storm else "false"))
    else:
        out.append("# The reference's file sets no state.storm (a fly would stop its actor).")
    for table, attr in (("durations", "COUNTER"), ("durations_time", "TIME")):
        d = getattr(duration, attr, None)
        if not isinstance(d, dict):
            raise ConvertError("%s: DURATION.%s missing" % (path, attr))
        out.append("")
        out.append("[%s]" % table)
        for k, v in d.items():
            if callable(v):
                raise ConvertError("%s: DURATION.%s[%r] is a function" % (path, attr, k))
            out.append("%s = %s" % (k, num(v, "%s: DURATION.%s[%r]" % (path, attr, k))))
    out.append("")
    out.append("[map]")
    out.append("locations = [%s]" % ", ".join(q(l) for l in rv.LOCATIONS))
    out.append("# Directed edges in the file's order (rv.EDGES[from][to] = length).")
    out.append("edges = [")
    for a, ends in rv.EDGES.items():
        for b, length in ends.items():
            out.append("    { from = %s, to = %s, length = %s }," % (q(a), q(b), num(length, "%s: rv.EDGES[%r][%r]" % (path, a, b))))
    out.append("]")
    out.append("")
    out.append("[equipment]")
    out.append("# rv.EQUIPMENT: the equipment each activity needs.")
    for k, v in rv.EQUIPMENT.items():
        out.append("%s = %s" % (k, q(v)))
    out.append("")
    out.append("[equipment_type]")
    if hasattr(rv, "EQUIPMENTTYPE"):
        types = rv.EQUIPMENTTYPE
        out.append("# rv.EQUIPMENTTYPE: the activity each equipment serves.")
    elif hasattr(rv, "TYPE"):
        types = rv.TYPE
        out.append("# rv.TYPE: the file has no rv.EQUIPMENTTYPE (the reference's commands read it).")
    else:
        raise ConvertError("%s: neither rv.EQUIPMENTTYPE nor rv.TYPE" % path)
    for k, v in types.items():
        out.append("%s = %s" % (k, q(v)))
    robots = list(state.loc.keys())
    for attr in ("charge", "data", "load"):
        for r in getattr(state, attr):
            if r not in robots:
                robots.append(r)
    for r in robots:
        out.append("")
        out.append("[[robots]]")
        out.append("name = %s" % q(r))
        if r not in state.loc or r not in state.charge or r not in state.data or r not in state.load:
            raise ConvertError("%s: robot %r lacks loc, charge, data or load" % (path, r))
        out.append("at = %s" % q(state.loc[r]))
        out.append("charge = %s" % num(state.charge[r], "%s: charge[%r]" % (path, r)))
        out.append("data = %s" % num(state.data[r], "%s: data[%r]" % (path, r)))
        out.append("load = %s" % q(state.load[r]))
    for t, where in state.pos.items():
        out.append("")
        out.append("[[things]]")
        out.append("name = %s" % q(t))
        out.append("at = %s" % q(where))
    for key in sorted(g["tasks"]):
        tasks, unwrapped = task_list(key, g["tasks"][key], path)
        for t in tasks:
            out.append("")
            out.append("[[tasks]]")
            if unwrapped:
                out.append("# The reference's file gives this task unwrapped (%s: [...], not [[...]])." % key)
            out.append("at = %s" % num(key, "%s: tasks key" % path))
            out.extend(task_toml(t, "%s: tasks[%r]" % (path, key)))
    for key in sorted(g["eventsEnv"]):
        ev = g["eventsEnv"][key]
        if not (isinstance(ev, list) and len(ev) == 2 and ev[0] is alien_spotted and len(ev[1]) == 1):
            raise ConvertError("%s: eventsEnv[%r] is not [alienSpotted, [location]]" % (path, key))
        out.append("")
        out.append("[[events]]")
        out.append("at = %s" % num(key, "%s: eventsEnv key" % path))
        out.append("event = \"alienSpotted\"")
        out.append("location = %s" % q(ev[1][0]))
    return name, "\n".join(out) + "\n"


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: convert_explore.py REFERENCE_CHECKOUT OUT_DIR\n")
        return 2
    ref, out_dir = argv[1], argv[2]
    problems = os.path.join(ref, "domains", "explore", "problems")
    if not os.path.isfile(os.path.join(ref, "domains", "explore", "domain_explore.py")) or not os.path.isdir(problems):
        sys.stderr.write("convert_explore.py: %s is not a rae_release checkout "
                         "(no domains/explore/domain_explore.py and problems/)\n" % ref)
        return 2
    count = 0
    for s in SETS:
        d = os.path.join(problems, s)
        if not os.path.isdir(d):
            continue
        os.makedirs(os.path.join(out_dir, s), exist_ok=True)
        for f in sorted(os.listdir(d)):
            if not f.endswith("_EE.py"):
                continue
            rel = "domains/explore/problems/%s/%s" % (s, f)
            try:
                name, text = convert(os.path.join(d, f), rel)
            except ConvertError as e:
                sys.stderr.write("convert_explore.py: %s\n" % e)
                return 1
            with open(os.path.join(out_dir, s, name + ".toml"), "w") as fo:
                fo.write(text)
            count += 1
    sys.stdout.write("convert_explore.py: wrote %d problems under %s\n" % (count, out_dir))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
