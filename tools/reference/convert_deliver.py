#!/usr/bin/env python3
"""Convert the reference's deliver ("OF", order fulfilment) problems to TOML.

    python3 tools/reference/convert_deliver.py REFERENCE_CHECKOUT OUT_DIR

REFERENCE_CHECKOUT is a checkout of patras91/rae_release (BSD-3; see
problems/reference/README.md); OUT_DIR/<set>/<problem>.toml is written for
every set folder of domains/deliver/problems (auto, manual; deliver has no
training set). Standard library only, deterministic output.

A problem file is data written as Python: it is executed here with small
stand-in modules for its imports (`domain_orderFulfillment`, `timer`,
`state`, `numpy`), never with the reference's domain code. The duration
functions are called with symbolic arguments: `np.random.normal(5, .5)`
inside `max(1, ...)` is recorded as a normal distribution clipped below at
1, `1 + dist` as one plus the distance. The set of pallets (a Python set,
whose iteration order changes from process to process) is read in the order
its literal is written, from the file's syntax tree.
"""

import ast
import os
import sys
import types

NIL = "nil"


class Symbol:
    """A duration function's argument; `1 + dist` on it is recorded."""

    def __init__(self, name):
        self.name = name

    def __radd__(self, other):
        return ("plus", other, self.name)

    __add__ = __radd__


class Dist:
    """A draw of numpy.random inside a duration function."""

    def __init__(self, kind, a, b):
        self.kind, self.a, self.b = kind, float(a), float(b)


def sym_max(*args):
    """`max(1, draw)`: the draw clipped below."""
    consts = [a for a in args if isinstance(a, (int, float))]
    dists = [a for a in args if isinstance(a, Dist)]
    if len(dists) != 1 or len(consts) + 1 != len(args):
        raise ValueError("unsupported max() in a duration function: %r" % (args,))
    d = dists[0]
    d.min = float(max(consts)) if consts else None
    return d


def fake_modules():
    """Stand-ins for what a problem file imports."""
    rv = types.SimpleNamespace()
    state = types.SimpleNamespace()
    duration = types.SimpleNamespace(TIME={}, COUNTER={})
    dom = types.ModuleType("domain_orderFulfillment")
    dom.rv, dom.NIL = rv, NIL
    dom.__all__ = ["rv", "NIL"]
    timer = types.ModuleType("timer")
    timer.DURATION = duration
    st = types.ModuleType("state")
    st.state = state
    np = types.ModuleType("numpy")
    np.random = types.SimpleNamespace(
        normal=lambda m, s: Dist("normal", m, s),
        beta=lambda a, b: Dist("beta", a, b),
        uniform=lambda a, b: Dist("uniform", a, b),
    )
    return {"domain_orderFulfillment": dom, "timer": timer, "state": st, "numpy": np}, rv, state, duration


def load(path):
    mods, rv, state, duration = fake_modules()
    saved = {k: sys.modules.get(k) for k in mods}
    sys.modules.update(mods)
    try:
        text = open(path).read()
        g = {"__name__": "problem", "max": sym_max}
        exec(compile(text, path, "exec"), g)
        g["ResetState"]()
    finally:
        for k, v in saved.items():
            if v is None:
                sys.modules.pop(k, None)
            else:
                sys.modules[k] = v
    return text, g, rv, state, duration


# The reference's command names, and ours.
COMMANDS = [
    ("lookupDB", "lookup_db"),
    ("wrap", "wrap"),
    ("pickup", "pickup"),
    ("putdown", "putdown"),
    ("loadMachine", "load_machine"),
    ("moveRobot", "move_robot"),
    ("acquireRobot", "acquire_robot"),
    ("freeRobot", "free_robot"),
    ("wait", "wait"),
]
ARGS = {
    "moveRobot": ["id", "r", "loc1", "loc2", "dist"],
    "lookupDB": ["id", "item"],
    "wrap": ["id", "orderName", "m", "item"],
    "pickup": ["id", "r", "item"],
    "putdown": ["id", "r", "item"],
    "loadMachine": ["id", "orderName", "r", "m", "item"],
}


def duration_toml(ref_name, entry, where):
    if isinstance(entry, (int, float)) and not isinstance(entry, bool):
        return '{ kind = "fixed", seconds = %s }' % num(entry)
    if not callable(entry):
        raise ValueError("%s: %s is neither a number nor a function" % (where, ref_name))
    n = entry.__code__.co_argcount
    names = ARGS.get(ref_name, ["a%d" % i for i in range(n)])
    if len(names) != n:
        raise ValueError("%s: %s takes %d arguments, expected %d" % (where, ref_name, n, len(names)))
    out = entry(*[Symbol(x) for x in names])
    if isinstance(out, tuple) and out[0] == "plus" and out[2] == "dist":
        return '{ kind = "plus_distance", seconds = %s }' % num(out[1])
    if isinstance(out, Dist):
        if out.kind == "normal":
            body = 'kind = "normal", mean = %s, sd = %s' % (num(out.a), num(out.b))
        elif out.kind == "beta":
            body = 'kind = "beta", a = %s, b = %s' % (num(out.a), num(out.b))
        else:
            body = 'kind = "uniform", low = %s, high = %s' % (num(out.a), num(out.b))
        if getattr(out, "min", None) is not None:
            body += ", min = %s" % num(out.min)
        return "{ %s }" % body
    raise ValueError("%s: unsupported duration function for %s: %r" % (where, ref_name, out))


def num(x):
    if isinstance(x, bool):
        raise ValueError("a boolean where a number was expected")
    if isinstance(x, int):
        return str(x)
    r = repr(float(x))
    return r if ("." in r or "e" in r or "inf" in r or "nan" in r) else r + ".0"


def q(s):
    return '"%s"' % str(s).replace("\\", "\\\\").replace('"', '\\"')


def pallet_order(text, where):
    """The pallets in the order the set literal writes them."""
    tree = ast.parse(text)
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign) and len(node.targets) == 1:
            t = node.targets[0]
            if isinstance(t, ast.Attribute) and t.attr == "PALLETS":
                if isinstance(node.value, (ast.Set, ast.List, ast.Tuple)):
                    return [ast.literal_eval(e) for e in node.value.elts]
                if isinstance(node.value, ast.Dict):
                    return [ast.literal_eval(e) for e in node.value.keys]
    raise ValueError("%s: no rv.PALLETS literal" % where)


def convert(path, rel, name):
    where = rel
    text, g, rv, state, duration = load(path)
    lines = []
    w = lines.append
    w("# Converted by tools/reference/convert_deliver.py from the reference's")
    w("# %s (patras91/rae_release, BSD-3; see ../../README.md)." % rel)
    w('domain = "deliver"')
    w("name = %s" % q(name))
    w("source = %s" % q(rel))
    # One factory: every robot and machine belongs to it, and it has one dock.
    factory = rv.FACTORY1
    if set(rv.FACTORY_UNION) != set(factory):
        raise ValueError("%s: FACTORY_UNION differs from FACTORY1" % where)
    for k, v in list(rv.ROBOTS.items()) + list(rv.MACHINES.items()):
        if v != factory:
            raise ValueError("%s: %s is not in FACTORY1" % (where, k))
    if list(rv.SHIPPING_DOC.keys()) != [factory]:
        raise ValueError("%s: SHIPPING_DOC must have FACTORY1 as its one key" % where)
    if set(rv.LOCATIONS) != set(factory):
        raise ValueError("%s: LOCATIONS and FACTORY1 differ" % where)
    w("shipping_doc = %s" % num(rv.SHIPPING_DOC[factory]))
    w("")
    w("[map]")
    w("locations = [%s]" % ", ".join(num(l) for l in rv.LOCATIONS))
    for l in rv.LOCATIONS:
        if l not in rv.GROUND_EDGES:
            raise ValueError("%s: location %r has no GROUND_EDGES entry" % (where, l))
    w("")
    for l in rv.LOCATIONS:
        w("[[map.adjacent]]")
        w("from = %s" % num(l))
        w("to = [%s]" % ", ".join(num(x) for x in rv.GROUND_EDGES[l]))
    w("")
    for (a, b) in sorted(rv.GROUND_WEIGHTS):
        w("[[map.road]]")
        w("between = [%s, %s]" % (num(a), num(b)))
        w("length = %s" % num(rv.GROUND_WEIGHTS[(a, b)]))
    w("")
    for r in rv.ROBOTS:
        w("[[robot]]")
        w("name = %s" % q(r))
        w("capacity = %s" % num(rv.ROBOT_CAPACITY[r]))
        w("at = %s" % num(state.loc[r]))
        load_ = state.load[r]
        if load_ != NIL:
            raise ValueError("%s: robot %s starts loaded (not supported)" % (where, r))
        w("busy = %s" % ("true" if state.busy[r] else "false"))
        w("")
    for m in rv.MACHINES:
        w("[[machine]]")
        w("name = %s" % q(m))
        w("at = %s" % num(state.loc[m]))
        w("uses = %s" % num(state.numUses[m]))
        if state.busy[m] is not False:
            raise ValueError("%s: machine %s starts busy (not supported)" % (where, m))
        w("")
    for p in pallet_order(text, where):
        w("[[pallet]]")
        w("name = %s" % q(p))
        # A pallet may have no location (manual/problem6): the reference's
        # body then stops with a KeyError where it reads one.
        if p in state.loc:
            w("at = %s" % num(state.loc[p]))
        w("")
    for o, avail in state.OBJECTS.items():
        w("[[object]]")
        w("name = %s" % q(o))
        w("weight = %s" % num(state.OBJ_WEIGHT[o]))
        at = state.loc[o]
        if not isinstance(at, int):
            raise ValueError("%s: object %s starts at %r, not a location" % (where, o, at))
        w("at = %s" % num(at))
        w("available = %s" % ("true" if avail else "false"))
        w("")
    for c, objs in state.OBJ_CLASS.items():
        w("[[class]]")
        w("name = %s" % q(c))
        w("objects = [%s]" % ", ".join(q(o) for o in objs))
        w("")
    for table, d in (("counter", duration.COUNTER), ("time", duration.TIME)):
        w("[durations.%s]" % table)
        for ref_name, ours in COMMANDS:
            if ref_name in d:
                w("%s = %s" % (ours, duration_toml(ref_name, d[ref_name], where)))
        unknown = set(d) - {c for c, _ in COMMANDS}
        if unknown:
            raise ValueError("%s: unknown commands in DURATION.%s: %s" % (where, table.upper(), sorted(unknown)))
        w("")
    if g.get("eventsEnv"):
        raise ValueError("%s: eventsEnv is not empty; deliver problems have no events" % where)
    for t in sorted(g["tasks"]):
        for task in g["tasks"][t]:
            if task[0] != "orderStart" or len(task) != 2:
                raise ValueError("%s: unsupported task %r" % (where, task))
            w("[[task]]")
            w("round = %s" % num(t))
            w("order = [%s]" % ", ".join(q(c) for c in task[1]))
            w("")
    return "\n".join(lines).rstrip() + "\n"


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: convert_deliver.py REFERENCE_CHECKOUT OUT_DIR\n")
        return 2
    ref, out = argv[1], argv[2]
    probs = os.path.join(ref, "domains", "deliver", "problems")
    if not (os.path.isfile(os.path.join(ref, "main.py")) and os.path.isdir(probs)):
        sys.stderr.write(
            "convert_deliver.py: %s is not a rae_release checkout (no main.py or domains/deliver/problems)\n" % ref
        )
        return 2
    count = 0
    for s in sorted(os.listdir(probs)):
        sdir = os.path.join(probs, s)
        if not os.path.isdir(sdir) or s.startswith("__"):
            continue
        for f in sorted(os.listdir(sdir)):
            if not (f.startswith("problem") and f.endswith("_OF.py")):
                continue
            name = f[: -len("_OF.py")]
            rel = "domains/deliver/problems/%s/%s" % (s, f)
            try:
                toml = convert(os.path.join(sdir, f), rel, name)
            except Exception as e:  # name the file whatever went wrong in it
                sys.stderr.write("convert_deliver.py: %s: %s\n" % (rel, e))
                return 1
            os.makedirs(os.path.join(out, s), exist_ok=True)
            with open(os.path.join(out, s, name + ".toml"), "w") as fh:
                fh.write(toml)
            count += 1
    sys.stderr.write("convert_deliver.py: %d problems written under %s\n" % (count, out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
