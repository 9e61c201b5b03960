#!/usr/bin/env python3
"""Convert the authors' fetch ("CR") problem files into this project's TOML.

    python3 tools/reference/convert_fetch.py REFERENCE_CHECKOUT OUT_DIR

REFERENCE_CHECKOUT is a checkout of patras91/rae_release (BSD-3); every
problem file under its domains/fetch/problems/<set>/ (auto, manual,
training, auto_AIJ) becomes OUT_DIR/<set>/<problem>.toml, named by the
file's stem without its domain suffix (problem12_fetch.py -> problem12.toml).

A problem file is Python that assigns the map (rv), the initial state, the
command durations, the tasks with their arrival times and the events. This
converter executes it with small stand-in modules for its imports (a
recording `rv` and `state`, DURATION, and the constants NIL and UNK); it never
imports the reference's domain code. Two layouts exist: the `auto` set
defines SetInitialStateVariables(state, rv); the older sets assign rv at
module level and define ResetState(). Sets (rv.OBJECTS = {'o1', 'o2'}) have
no stable order in Python, so their members are written sorted.

Standard library only; the output depends only on the input files.
"""

import json
import os
import sys
import types

NIL = "nil"
UNK = "Unknown"
SETS = ["auto", "manual", "training", "auto_AIJ"]
# The reference's command names, in its DURATION tables, and ours.
COMMANDS = [
    ("put", "put"),
    ("take", "take"),
    ("perceive", "perceive"),
    ("charge", "charge"),
    ("move", "move"),
    ("moveToEmergency", "move_to_emergency"),
    ("moveCharger", "move_charger"),
    ("addressEmergency", "address_emergency"),
    ("wait", "wait"),
]


class ConvertError(Exception):
    """A problem file this converter cannot read; the message names it."""


class Recorder:
    """Stands in for the reference's `rv` and `state`: keeps what is assigned."""

    def __init__(self):
        object.__setattr__(self, "_values", {})

    def __setattr__(self, key, value):
        self._values[key] = value

    def __getattr__(self, key):
        try:
            return self._values[key]
        except KeyError:
            raise AttributeError(key) from None


class Duration:
    """Stands in for shared.timer.DURATION."""

    def __init__(self):
        self.TIME = {}
        self.COUNTER = {}


def stand_ins(rv, state, duration):
    """The modules a problem file imports, as stand-ins."""
    constants = {"NIL": NIL, "UNK": UNK, "SUCCESS": "Success", "FAILURE": "Failure"}
    mods = {}
    for name in ["domains", "domains.fetch", "shared"]:
        m = types.ModuleType(name)
        m.__path__ = []
        mods[name] = m
    for name in ["domains.fetch.domain_fetch", "domain_fetch", "domain_chargeableRobot"]:
        m = types.ModuleType(name)
        m.__dict__.update(constants)
        m.rv = rv
        m.__all__ = list(constants) + ["rv"]
        mods[name] = m
    for name in ["shared.timer", "timer"]:
        m = types.ModuleType(name)
        m.DURATION = duration
        mods[name] = m
    m = types.ModuleType("state")
    m.state = state
    mods["state"] = m
    return mods


def load(path):
    """Execute one problem file with stand-ins; return (rv, state, duration, tasks, events)."""
    rv, state, duration = Recorder(), Recorder(), Duration()
    mods = stand_ins(rv, state, duration)
    saved = {k: sys.modules.get(k) for k in mods}
    sys.modules.update(mods)
    try:
        with open(path, encoding="utf-8") as f:
            code = compile(f.read(), path, "exec")
        scope = {"__name__": "problem", "__file__": path}
        exec(code, scope)
        if "SetInitialStateVariables" in scope:
            scope["SetInitialStateVariables"](state, rv)
        elif "ResetState" in scope:
            scope["ResetState"]()
        else:
            raise ConvertError(f"{path}: neither SetInitialStateVariables nor ResetState is defined")
    except ConvertError:
        raise
    except Exception as e:  # the file's own error, named with the file
        raise ConvertError(f"{path}: executing the problem file failed: {type(e).__name__}: {e}") from e
    finally:
        for k, v in saved.items():
            if v is None:
                sys.modules.pop(k, None)
            else:
                sys.modules[k] = v
    for key in ["tasks", "eventsEnv"]:
        if key not in scope:
            raise ConvertError(f"{path}: no `{key}` is defined")
    return rv, state, duration, scope["tasks"], scope["eventsEnv"]


def ordered(values, path, what):
    """A list as the file gives it; a set sorted (Python gives it no stable order)."""
    if isinstance(values, (set, frozenset)):
        return sorted(values, key=str)
    if isinstance(values, (list, tuple)):
        return list(values)
    raise ConvertError(f"{path}: {what} must be a list or a set, got {values!r}")


def need(rec, key, path, what):
    try:
        return getattr(rec, key)
    except AttributeError:
        raise ConvertError(f"{path}: {what}.{key} is not assigned") from None


def q(s):
    """A TOML basic string (JSON's escapes are TOML's)."""
    return json.dumps(str(s))


def pos_value(v, path, name):
    if v == UNK:
        return '"unknown"'
    if isinstance(v, bool) or not isinstance(v, (int, str)):
        raise ConvertError(f"{path}: state.pos[{name!r}] = {v!r} is neither a location, a robot nor UNK")
    if isinstance(v, int):
        return "{ location = %d }" % v
    return "{ robot = %s }" % q(v)


def load_value(v, path, robot):
    if v == NIL:
        return '"nil"'
    if not isinstance(v, str):
        raise ConvertError(f"{path}: state.load[{robot!r}] = {v!r} is not NIL or a name")
    return q(v)


def number(v, path, what):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ConvertError(f"{path}: {what} = {v!r} is not a number")
    return repr(v) if isinstance(v, float) else str(v)


def convert(path, rel, name):
    """The TOML text of one problem file."""
    rv, state, duration, tasks, events = load(path)
    locations = ordered(need(rv, "LOCATIONS", path, "rv"), path, "rv.LOCATIONS")
    edges = need(rv, "EDGES", path, "rv")
    objects = ordered(need(rv, "OBJECTS", path, "rv"), path, "rv.OBJECTS")
    robots = ordered(need(rv, "ROBOTS", path, "rv"), path, "rv.ROBOTS")
    loc = need(state, "loc", path, "state")
    charge = need(state, "charge", path, "state")
    load_ = need(state, "load", path, "state")
    pos = need(state, "pos", path, "state")
    containers = need(state, "containers", path, "state")
    emergency = need(state, "emergencyHandling", path, "state")
    view = need(state, "view", path, "state")
    if events:
        raise ConvertError(
            f"{path}: eventsEnv is not empty ({events!r}); the fetch domain defines no events"
        )

    out = []
    w = out.append
    w(f"# Converted from the authors' rae_release (patras91/rae_release, BSD-3; see ../../LICENSE.txt):")
    w(f"# {rel}, by tools/reference/convert_fetch.py. Do not edit by hand: convert again.")
    w('domain = "fetch"')
    w(f"name = {q(name)}")
    w(f"source = {q(rel)}")
    w("# rv.ROBOTS and rv.OBJECTS (a set in the file is written sorted)")
    w("robots = [%s]" % ", ".join(q(r) for r in robots))
    w("objects = [%s]" % ", ".join(q(o) for o in objects))
    w("# eventsEnv (empty in every fetch problem: the domain defines no events)")
    w("events = []")
    w("")
    w("# state.emergencyHandling, as the file gives it (it may name robots the problem lacks)")
    w("[emergency_handling]")
    for r, v in emergency.items():
        if not isinstance(v, bool):
            raise ConvertError(f"{path}: state.emergencyHandling[{r!r}] = {v!r} is not a bool")
        w(f"{r} = {'true' if v else 'false'}")
    for table, src in [("counter", duration.COUNTER), ("time", duration.TIME)]:
        w("")
        w(f"# DURATION.{table.upper()}")
        w(f"[duration.{table}]")
        for theirs, ours in COMMANDS:
            if theirs not in src:
                raise ConvertError(f"{path}: DURATION.{table.upper()} has no {theirs!r}")
            w(f"{ours} = {number(src[theirs], path, f'DURATION.{table.upper()}[{theirs!r}]')}")
        extra = sorted(set(src) - {t for t, _ in COMMANDS})
        if extra:
            raise ConvertError(f"{path}: DURATION.{table.upper()} names unknown commands {extra}")
    w("")
    w("# rv.LOCATIONS in order, each with rv.EDGES, state.containers (what is really there) and state.view")
    for l in locations:
        if l not in edges:
            raise ConvertError(f"{path}: rv.EDGES has no entry for location {l!r}")
        if l not in view:
            raise ConvertError(f"{path}: state.view has no entry for location {l!r}")
        w("[[location]]")
        w(f"id = {number(l, path, 'a location')}")
        w("edges = [%s]" % ", ".join(number(e, path, f"rv.EDGES[{l!r}]") for e in edges[l]))
        if l in containers:
            w("contains = [%s]" % ", ".join(q(o) for o in ordered(containers[l], path, f"state.containers[{l!r}]")))
        else:
            # One manual problem's state.containers lacks a location; its
            # absence is kept (the reference's perceive there raises KeyError).
            w("# (no state.containers entry for this location)")
        w(f"viewed = {'true' if view[l] else 'false'}")
    for l in list(edges) + list(containers) + list(view):
        if l not in locations:
            raise ConvertError(f"{path}: location {l!r} is not in rv.LOCATIONS")
    w("")
    w("# state.loc, state.charge and state.load, one table per robot the state places")
    for r, l in loc.items():
        for what, d in [("charge", charge), ("load", load_)]:
            if r not in d:
                raise ConvertError(f"{path}: state.{what} has no entry for robot {r!r}")
        w("[[robot]]")
        w(f"name = {q(r)}")
        w(f"loc = {number(l, path, f'state.loc[{r!r}]')}")
        w(f"charge = {number(charge[r], path, f'state.charge[{r!r}]')}")
        w(f"load = {load_value(load_[r], path, r)}")
    for what, d in [("charge", charge), ("load", load_)]:
        for r in d:
            if r not in loc:
                raise ConvertError(f"{path}: state.{what} names robot {r!r}, which state.loc does not")
    w("")
    w("# state.pos: where each object and charger is")
    for thing, v in pos.items():
        w("[[item]]")
        w(f"name = {q(thing)}")
        w(f"pos = {pos_value(v, path, thing)}")
    w("")
    w("# tasks: arrival time (the reference's task counter) and the task, in the file's order")
    for at in sorted(tasks):
        if isinstance(at, bool) or not isinstance(at, int):
            raise ConvertError(f"{path}: task time {at!r} is not an integer")
        group = tasks[at]
        if group and isinstance(group[0], str):
            # One manual file gives a bare task instead of a list of tasks
            # (the reference would iterate over its letters); read it as one.
            w(f"# (the file gives this task bare, not in a list: {group!r})")
            group = [group]
        for t in group:
            w("[[task]]")
            w(f"at = {at}")
            if len(t) == 3 and t[0] in ("fetch", "search"):
                w(f"kind = {q(t[0])}")
                w(f"robot = {q(t[1])}")
                w(f"object = {q(t[2])}")
            elif len(t) == 4 and t[0] == "emergency":
                w('kind = "emergency"')
                w(f"robot = {q(t[1])}")
                w(f"location = {number(t[2], path, 'an emergency location')}")
                w(f"emergency = {number(t[3], path, 'an emergency id')}")
            else:
                raise ConvertError(f"{path}: task {t!r} at {at} is none of fetch(r, o), search(r, o), emergency(r, l, i)")
    return "\n".join(out) + "\n"


def stem(fname):
    base = fname[: -len(".py")]
    for suffix in ["_fetch", "_CR"]:
        if base.endswith(suffix):
            return base[: -len(suffix)]
    return base


def main(argv):
    if len(argv) != 3:
        print("usage: convert_fetch.py REFERENCE_CHECKOUT OUT_DIR", file=sys.stderr)
        return 2
    ref, out = argv[1], argv[2]
    problems = os.path.join(ref, "domains", "fetch", "problems")
    if not os.path.isfile(os.path.join(ref, "domains", "fetch", "domain_fetch.py")) or not os.path.isdir(problems):
        print(
            f"convert_fetch.py: {ref} is not a rae_release checkout "
            "(no domains/fetch/domain_fetch.py and domains/fetch/problems/)",
            file=sys.stderr,
        )
        return 2
    count = 0
    skipped = 0
    for s in SETS:
        folder = os.path.join(problems, s)
        if not os.path.isdir(folder):
            print(f"convert_fetch.py: {folder} is missing", file=sys.stderr)
            return 2
        names = sorted(f for f in os.listdir(folder) if f.startswith("problem") and f.endswith(".py"))
        os.makedirs(os.path.join(out, s), exist_ok=True)
        seen = {}
        for f in names:
            name = stem(f)
            if name in seen:
                print(f"convert_fetch.py: {s}/{f} and {s}/{seen[name]} both become {name}.toml", file=sys.stderr)
                return 1
            seen[name] = f
            rel = f"domains/fetch/problems/{s}/{f}"
            if os.path.getsize(os.path.join(folder, f)) == 0:
                # auto_AIJ/problem1024_CR.py is an empty file: no problem to convert.
                print(f"convert_fetch.py: skipped {rel}: the file is empty", file=sys.stderr)
                skipped += 1
                continue
            try:
                text = convert(os.path.join(folder, f), rel, name)
            except ConvertError as e:
                print(f"convert_fetch.py: {e}", file=sys.stderr)
                return 1
            with open(os.path.join(out, s, name + ".toml"), "w", encoding="utf-8", newline="\n") as g:
                g.write(text)
            count += 1
    print(f"convert_fetch.py: wrote {count} problems under {out} ({skipped} empty files skipped)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
