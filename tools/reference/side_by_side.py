#!/usr/bin/env python3
"""Run the authors' reference code and ours on the same benchmark problems,
interleaved, and write one table per domain.

    python3 tools/reference/side_by_side.py \\
        --reference /work/shared/reference-code/rae_release \\
        --python /tmp/ref37/bin/python \\
        [--rae target/release/rae] [--domains fetch,nav,explore,rescue,deliver] \\
        [--sample 20] [--repeats 3] [--seeds 5] [--budgets 10,100,1000] \\
        [--timeout 120] [--out docs/side-by-side.md] [--runs docs/side-by-side-runs.jsonl]
    python3 tools/reference/side_by_side.py --tables-only [--runs F ...] [same counts]

The reference runs under Python 3.7 with numpy (`--python`), from a copy
made by prepare_reference.py (beside this file; its fixes, only what stops
the reference from running, are listed in the document). Per domain,
`--sample` problems of its `auto/` set (evenly spaced in problem-number
order: deterministic) run in the reference `--repeats` times per mode, each
bounded by `--timeout` seconds of wall clock: a run killed then is a *hang*,
one that exits with an error or prints no result a *crash*; both are counted
and left out of the measures. The reference's generator is not seeded,
except nav's (`NAV_SEED` = the repeat's number, the adapter's); rescue and
deliver reseed numpy themselves as they go. Ours runs every problem of the
set `--seeds` times per mode (seeds 1..N), with the reference's rules
(`--reference-rules`), with ours, and with ours on the reference's world
(`--reference-world`). Modes: RAE alone (ours `--mode first`,
the reference `--planner None`) and UPOM at each budget (ours `--mode planner
--rollouts N`, the reference `--planner UPOM --n_RO N`). Budgets run in that
order, outermost; within a budget problems in order, and for each problem
the reference's runs and ours alternate, so both meet the same load.

Per-domain reference invocation: fetch gets `--heuristic domainSpecific`
(its default h2 raises a KeyError at the depth limit); rescue runs through
`run_rescue.py` (the rescue adapter); deliver with the shims on PYTHONPATH.

Measures, per root task. The reference prints one `v2` line per root task:
`v2 succ total retries simCounter realCounter eff height tasks commands
util`, then one line of its planning list: per planner call three numbers
(current utility, expected, their sum), mixed with the names of commands run
(`fail`, `wait0`...). Success ratio: succeeded tasks over tasks. Efficiency:
`eff`, which is 0 for a failed task (the actor sets it so) and 1 / the sum of
command costs for one that succeeded, a failed command costing 20; a task that
succeeded without a command prints `inf`, counted here as 1, as ours counts it
(`suite::summarise`). Retry ratio: retries over tasks. Each is averaged per
problem (over its runs), then over problems, with a 95 % t interval over
problems. Rollouts per CPU second: rollouts over the CPU time of the run's
process and its children (acting included). Reference rollouts = planner
calls (numbers on the planning line / 3) x n_RO: every call runs its n_RO
rollouts (a call cut by its time limit would not be listed, but that limit,
0.7 x 300 s, is beyond the run timeout). Ours: the `rollouts` of its result.
The CPU of one more rollout (the document's speed section): per problem, the
mean CPU and rollouts of its runs at UPOM 100 and 1000; the extra CPU over the
extra rollouts, pooled over the problems every implementation ran at both, so
that the fixed costs of a run (process start, loading, acting) cancel.

Resumable: every run is appended to the first `--runs` file as a JSON line
the moment it ends; a run already in any `--runs` file (same implementation,
domain, problem, mode, repeat or seed) is not run again. Two processes may
run different domains at once, each with its own first `--runs` file.
Standard library only.
"""

import argparse
import json
import math
import os
import resource
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import prepare_reference  # noqa: E402 (beside this file)

DOMAINS = ["fetch", "nav", "explore", "rescue", "deliver"]
IMPLS = ["reference", "ours-reference", "ours-ours", "ours-world"]

# Two-sided 95 % t quantiles by degrees of freedom (then the normal's).
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306,
       9: 2.262, 10: 2.228, 11: 2.201, 12: 2.179, 13: 2.160, 14: 2.145, 15: 2.131,
       16: 2.120, 17: 2.110, 18: 2.101, 19: 2.093, 20: 2.086, 25: 2.060, 30: 2.042,
       40: 2.021, 60: 2.000, 120: 1.980}


def t95(df):
    """The two-sided 95 % t quantile at df degrees of freedom (rounded down)."""
    if df <= 0:
        return float("nan")
    if df >= 200:
        return 1.960
    return T95[max(k for k in T95 if k <= df)]


def mean_ci(values):
    """Mean and 95 % t half-width (nan with fewer than two values)."""
    n = len(values)
    if n == 0:
        return (float("nan"), float("nan"))
    m = sum(values) / n
    if n < 2:
        return (m, float("nan"))
    var = sum((v - m) ** 2 for v in values) / (n - 1)
    return (m, t95(n - 1) * math.sqrt(var / n))


def problem_number(name):
    digits = "".join(c for c in name if c.isdigit())
    return (int(digits) if digits else 1 << 62, name)


def problems_of(domain):
    folder = os.path.join(ROOT, "problems", "reference", domain, "auto")
    names = [f[:-5] for f in os.listdir(folder) if f.endswith(".toml")]
    return folder, sorted(names, key=problem_number)


def sample(names, k):
    """k problems evenly spaced in the given order (all when k >= len)."""
    if k >= len(names):
        return list(names)
    step = len(names) / k
    return [names[int(i * step)] for i in range(k)]


def cpu_of_children():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def reference_command(copy, python, domain, problem, budget, repeat):
    """The argument list and environment of one reference run."""
    env = dict(os.environ)
    if domain == "rescue":
        args = [python, "run_rescue.py", "--problem", problem]
    else:
        args = [python, "main.py", "--domain", domain, "--problem", problem]
    if domain == "fetch":
        args += ["--heuristic", "domainSpecific"]
    if domain == "nav":
        env["NAV_SEED"] = str(repeat)
    if domain == "deliver":
        env["PYTHONPATH"] = os.path.join(copy, "shim") + os.pathsep + copy
    if budget is None:
        args += ["--planner", "None"]
    else:
        args += ["--planner", "UPOM", "--n_RO", str(budget)]
    return args, env


def is_number(token):
    try:
        float(token)
        return True
    except ValueError:
        return False


def parse_reference(out):
    """Per-task results and planner calls from a reference run's stdout."""
    tasks, calls = [], 0
    lines = out.splitlines()
    for i, line in enumerate(lines):
        if not line.startswith("v2 "):
            continue
        f = line.split()
        eff = float(f[6])
        tasks.append({"succ": int(f[1]), "total": int(f[2]), "retries": int(f[3]),
                      # a task that succeeded without a command prints inf: as ours, 1
                      "eff": 1.0 if math.isinf(eff) else eff,
                      "eff_inf": math.isinf(eff), "commands": int(f[9])})
        if i + 1 < len(lines) and not lines[i + 1].startswith("v2 "):
            calls += sum(is_number(t) for t in lines[i + 1].split()) // 3
    return tasks, calls


def run_reference(copy, python, domain, problem, budget, repeat, timeout):
    """One reference run: its per-task results, planner calls, status, CPU s."""
    args, env = reference_command(copy, python, domain, problem, budget, repeat)
    before = cpu_of_children()
    started = time.time()
    p = subprocess.Popen(args, cwd=copy, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        out, err = p.communicate(timeout=timeout)
        status = "ok" if p.returncode == 0 else "crash"
    except subprocess.TimeoutExpired:
        # the whole group: the planner runs in child processes
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
        status = "hang"
    cpu = cpu_of_children() - before
    tasks, calls = parse_reference(out)
    if status == "ok" and not tasks:
        status = "crash"
    if status == "hang":
        tasks = []  # a hung run has no result: not counted as failed
    tail = (err or "").strip().splitlines()[-1:] if status == "crash" else []
    return {"impl": "reference", "domain": domain, "problem": problem, "budget": budget,
            "rep": repeat, "status": status, "tasks": tasks, "calls": calls,
            "rollouts": calls * (budget or 0), "cpu_s": round(cpu, 3),
            "wall_s": round(time.time() - started, 3), "error": tail[0] if tail else None}


def run_ours(rae, folder, domain, problem, budget, seed, rules):
    """One run of ours (a failure to run stops the script: it is a bug)."""
    args = [rae, "run", os.path.join(folder, problem + ".toml"), "--json", "--seed", str(seed)]
    if budget is None:
        args += ["--mode", "first"]
    else:
        args += ["--mode", "planner", "--rollouts", str(budget)]
    if rules == "reference":
        args.append("--reference-rules")
    elif rules == "world":
        args.append("--reference-world")
    before = cpu_of_children()
    started = time.time()
    p = subprocess.run(args, capture_output=True, text=True)
    cpu = cpu_of_children() - before
    if p.returncode != 0:
        raise SystemExit("ours failed on %s %s: %s" % (domain, problem, p.stderr.strip()))
    r = json.loads(p.stdout)
    return {"impl": "ours-" + rules, "domain": domain, "problem": problem, "budget": budget,
            "rep": seed, "status": "ok", "roots": r["roots"], "succeeded": r["succeeded"],
            "efficiency": r["efficiency"], "retries": r["retries"], "rollouts": r["rollouts"],
            "decisions": r.get("decisions"), "cpu_s": round(cpu, 3),
            "planning_s": r.get("planning_s"), "wall_s": round(time.time() - started, 3)}


def key(r):
    return (r["impl"], r["domain"], r["problem"], r["budget"], r["rep"])


def per_run(r):
    """(success ratio, efficiency, retry ratio) of one finished run."""
    if r["impl"] == "reference":
        t = r["tasks"]
        n = sum(x["total"] for x in t)
        return (sum(x["succ"] for x in t) / n, sum(x["eff"] for x in t) / len(t),
                sum(x["retries"] for x in t) / n)
    n = r["roots"]
    if n == 0:
        return (float("nan"),) * 3
    return (r["succeeded"] / n, r["efficiency"], r["retries"] / n)


def rows_of(runs, domain, budgets):
    rows = []
    for b in budgets:
        sampled = {r["problem"] for r in runs if r["domain"] == domain
                   and r["impl"] == "reference" and r["budget"] == b}
        # Ours also on the reference's sample alone: the same problems.
        for impl in IMPLS + ["ours-reference on its sample"]:
            own = impl.split(" ")[0]
            rs = [r for r in runs if r["domain"] == domain and r["impl"] == own
                  and r["budget"] == b and (own == impl or r["problem"] in sampled)]
            if not rs or (own != impl and not sampled):
                continue
            done = [r for r in rs if r["status"] == "ok"]
            by_problem = {}
            for r in done:
                by_problem.setdefault(r["problem"], []).append(per_run(r))
            means = [tuple(sum(v[i] for v in vs) / len(vs) for i in range(3))
                     for vs in by_problem.values()]
            cols = [mean_ci([m[i] for m in means if not math.isnan(m[i])]) for i in range(3)]
            cpu = sum(r["cpu_s"] for r in done)
            rollouts = sum(r["rollouts"] for r in done)
            rate = rollouts / cpu if cpu > 0 and b is not None else None
            rows.append((b, impl, len(by_problem), len(rs), cols, rate,
                         sum(r["status"] == "hang" for r in rs),
                         sum(r["status"] == "crash" for r in rs)))
    return rows


def cell(mc, digits, sign=""):
    """A mean and its interval as a table cell (`sign` "+" to sign the mean)."""
    if math.isnan(mc[0]):
        return "-"
    mean = ("%+.*f" if sign else "%.*f") % (digits, mc[0])
    if math.isnan(mc[1]):
        return mean
    return "%s ± %.*f" % (mean, digits, mc[1])


def table(runs, domain, budgets):
    out = ["| mode | implementation | problems | runs | success ratio | efficiency "
           "| retry ratio | rollouts per CPU s | hangs | crashes |",
           "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for b, impl, np_, nr, cols, rate, hangs, crashes in rows_of(runs, domain, budgets):
        mode = "RAE alone" if b is None else "UPOM %d" % b
        out.append("| %s | %s | %d | %d | %s | %s | %s | %s | %d | %d |" % (
            mode, impl, np_, nr, cell(cols[0], 3), cell(cols[1], 4), cell(cols[2], 3),
            "-" if rate is None else "{:,.0f}".format(rate), hangs, crashes))
    return "\n".join(out)


def marginal(runs, domain, impl, problems, low, high):
    """CPU seconds per extra rollout from budget `low` to `high`, pooled over
    `problems` (per problem: mean CPU and mean rollouts of its finished runs
    at each budget): what one more rollout costs, without the run's fixed
    costs (process start, problem loading, acting)."""
    d_cpu = d_ro = 0.0
    for p in problems:
        means = []
        for b in (low, high):
            rs = [r for r in runs if r["domain"] == domain and r["impl"] == impl
                  and r["problem"] == p and r["budget"] == b and r["status"] == "ok"]
            if not rs:
                return None
            means.append((sum(r["cpu_s"] for r in rs) / len(rs),
                          sum(r["rollouts"] for r in rs) / len(rs)))
        d_cpu += means[1][0] - means[0][0]
        d_ro += means[1][1] - means[0][1]
    return d_cpu / d_ro if d_ro > 0 else None


def planning_rate(runs, domain, impl, problems, budget):
    """Seconds of ours' planner calls per rollout at `budget`, pooled over
    `problems` (every call's fixed costs included: an upper bound on what one
    more rollout costs); None when a run lacks the figure."""
    rs = [r for r in runs if r["domain"] == domain and r["impl"] == impl
          and r["problem"] in problems and r["budget"] == budget and r["status"] == "ok"]
    if not rs or any(r.get("planning_s") is None for r in rs):
        return None
    rollouts = sum(r["rollouts"] for r in rs)
    return sum(r["planning_s"] for r in rs) / rollouts if rollouts else None


def speed_table(runs, domains, low=100, high=1000):
    """Per domain: the CPU of one more rollout (UPOM `low` to `high`), on the
    problems the reference ran at both budgets, for each implementation; and
    ours' planner time per rollout at `high` on the same problems."""
    out = ["| domain | problems | reference µs per rollout | ours-reference | ours-ours "
           "| reference / ours-ours | ours-ours planner µs per rollout at %d "
           "| reference / that |" % high, "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for d in domains:
        def done(impl, b):
            return {r["problem"] for r in runs if r["domain"] == d and r["impl"] == impl
                    and r["budget"] == b and r["status"] == "ok"}
        both = done("reference", low) & done("reference", high)
        both &= done("ours-ours", low) & done("ours-ours", high)
        both &= done("ours-reference", low) & done("ours-reference", high)
        if not both:
            out.append("| %s | 0 | - | - | - | - | - | - |" % d)
            continue
        slopes = [marginal(runs, d, impl, sorted(both), low, high) for impl in IMPLS[:3]]
        plan = planning_rate(runs, d, "ours-ours", both, high)
        us = ["-" if x is None else "{:,.2f}".format(x * 1e6) for x in slopes + [plan]]

        def ratio(x):
            return ("-" if None in (slopes[0], x) or x <= 0
                    else "{:,.0f}".format(slopes[0] / x))
        out.append("| %s | %d | %s | %s | %s | %s | %s | %s |" % (
            d, len(both), us[0], us[1], us[2], ratio(slopes[2]), us[3], ratio(plan)))
    return "\n".join(out)


def paired_table(runs, domains, budgets):
    """Per domain and mode: ours-world minus ours-reference, paired by
    problem (problem means over their seeds), every problem both ran."""
    out = ["| domain | mode | problems | success ratio, ours-world - ours-reference "
           "| efficiency, ours-world - ours-reference |", "|---|---|---:|---:|---:|"]
    for d in domains:
        for b in budgets:
            means = {}
            for impl in ("ours-world", "ours-reference"):
                by = {}
                for r in runs:
                    if (r["domain"] == d and r["impl"] == impl and r["budget"] == b
                            and r["status"] == "ok"):
                        by.setdefault(r["problem"], []).append(per_run(r))
                means[impl] = {p: [sum(v[i] for v in vs) / len(vs) for i in range(2)]
                               for p, vs in by.items()}
            both = sorted(set(means["ours-world"]) & set(means["ours-reference"]))
            if not both:
                continue
            diffs = [[means["ours-world"][p][i] - means["ours-reference"][p][i] for p in both]
                     for i in range(2)]
            mode = "RAE alone" if b is None else "UPOM %d" % b
            out.append("| %s | %s | %d | %s | %s |" % (
                d, mode, len(both), cell(mean_ci(diffs[0]), 3, "+"), cell(mean_ci(diffs[1]), 4, "+")))
    return "\n".join(out)



def expected(domain, args):
    """Runs per mode when complete: (reference, each of ours)."""
    _, names = problems_of(domain)
    return min(args.sample, len(names)) * args.repeats, len(names) * args.seeds


def completeness(runs, domain, budgets, args):
    ref_n, ours_n = expected(domain, args)
    parts = []
    for b in budgets:
        got = [sum(1 for r in runs if r["domain"] == domain and r["impl"] == impl
                   and r["budget"] == b) for impl in IMPLS]
        mode = "RAE alone" if b is None else "UPOM %d" % b
        want = [ref_n, ours_n, ours_n, ours_n]
        if got == want:
            parts.append("%s complete" % mode)
        elif not any(got):
            parts.append("%s not run" % mode)
        else:
            parts.append("%s partial (reference %d of %d runs, ours %d and %d of %d)"
                         % (mode, got[0], ref_n, got[1], got[2], ours_n))
    return "; ".join(parts) + "."


def fixes_for(domain):
    out = [(rel, why) for ds, rel, _, _, why in prepare_reference.EDITS
           if ds == "all" or domain in ds.split()]
    out += [(rel, why) for d, rel, _, why in prepare_reference.ADDED if d == domain]
    return out


def write_doc(path, runs, args, budgets):
    cmd = "python3 tools/reference/side_by_side.py " + " ".join(args.argv)
    lines = ["# Side by side with the authors' code", "",
             "Made by `%s`" % cmd,
             "on %s from the runs in %s (see the script's doc for every definition)." % (
                 time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
                 ", ".join("`%s`" % r for r in args.runs)), "",
             "- `reference`: the authors' code (rae_release, Python 3.7.16, numpy 1.21.6), a copy",
             "  made by `tools/reference/prepare_reference.py` (its fixes below), %d problems of"
             % args.sample,
             "  `auto/` x %d runs per mode, each bounded by %g s (hangs, crashes: counted, left out)."
             % (args.repeats, args.timeout),
             "- `ours-reference`: ours with `--reference-rules`; `ours-ours`: ours with its",
             "  defaults; `ours-world`: ours with `--reference-world` (below); every problem",
             "  of `auto/` x seeds 1..%d; `ours-reference on its" % args.seeds,
             "  sample`: the same runs of ours on the reference's sampled problems only.",
             "- Intervals: 95 % t over problems (problem means over their runs). Efficiency: 0 for",
             "  a failed task, 1 for one that succeeded without a command (the reference prints",
             "  inf), else 1 / cost. Rollouts per CPU s: all CPU of the run (acting included).",
             "- Same machine, both implementations interleaved problem by problem, 2 cores shared",
             "  with other work: rates are comparable within a table, not absolute. (The script",
             "  runs only what the runs file lacks: rows of one implementation re-made after a",
             "  change to it ran without the other's beside them.)", "",
             "## Speed: the CPU of one more rollout", "",
             "Rollouts per CPU second in the tables below count all of a run's CPU: the",
             "reference's Python start, problem loading and acting weigh on it most at small",
             "budgets. Here the fixed costs cancel: per problem, the mean CPU and rollouts of",
             "its runs at UPOM 100 and at UPOM 1000; the extra CPU over the extra rollouts,",
             "pooled over the problems every implementation ran at both budgets. A run of ours",
             "at 1000 rollouts takes a few ms of CPU, near the granularity of the kernel's CPU",
             "accounting and the jitter of starting a 100 MB binary, so its slope moved by up to 20 %",
             "between two runs of the script here; the last columns take instead the wall",
             "clock of ours' planner calls over their rollouts at UPOM 1000 on the same",
             "problems: every call's fixed costs included, an upper bound on one more rollout",
             "(on a loaded machine wall clock counts others' work too).", "",
             speed_table(runs, args.domains), "",
             "## Our rules on the reference's problems", "",
             "`ours-world` (ours with `--reference-world`): our planner's and actor's rules on",
             "the reference's world and with its cost booking (a failed command costs 20), so",
             "that success and efficiency mean what they mean for `ours-reference`; `ours-ours`",
             "also changes the world (each domain's README says how: clocks, reseeding), which",
             "moves RAE alone as much as the planner. Paired by problem over every problem of",
             "`auto/` (95 % t over problems):", "",
             paired_table(runs, args.domains, budgets), ""]
    for d in args.domains:
        lines += ["## %s" % d, "", "Status: " + completeness(runs, d, budgets, args), "",
                  table(runs, d, budgets), ""]
        infs = sum(t["eff_inf"] for r in runs if r["domain"] == d and r["impl"] == "reference"
                   for t in r.get("tasks", []))
        if infs:
            lines += ["Reference tasks that succeeded without a command (inf, counted 1): %d."
                      % infs, ""]
        fx = fixes_for(d)
        lines += ["Fixes in the reference's copy that this domain needs:", ""]
        lines += ["- `%s`: %s" % (rel, why) for rel, why in fx] + [""]
    with open(path, "w") as f:
        f.write("\n".join(lines))


def read_runs(paths):
    runs = []
    for path in paths:
        if not os.path.exists(path):
            continue
        with open(path) as f:
            for line in f:
                line = line.strip()
                if not line:
                    continue
                try:
                    runs.append(json.loads(line))
                except ValueError:
                    pass  # a line cut by a killed run: that run is made again
    return runs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--reference", help="a rae_release checkout (not modified)")
    ap.add_argument("--copy", default="/tmp/sbs-reference",
                    help="where the prepared copy is made (remade if prepare's)")
    ap.add_argument("--python", help="Python 3.7 with numpy")
    ap.add_argument("--rae", default=os.path.join(ROOT, "target/release/rae"))
    ap.add_argument("--domains", default=",".join(DOMAINS))
    ap.add_argument("--sample", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--budgets", default="10,100,1000")
    ap.add_argument("--no-rae-alone", action="store_true", help="UPOM budgets only")
    ap.add_argument("--timeout", type=float, default=120)
    ap.add_argument("--out", default="docs/side-by-side.md")
    ap.add_argument("--runs", action="append",
                    help="JSON-lines file(s) of runs; new runs go to the first "
                         "[default: docs/side-by-side-runs.jsonl]")
    ap.add_argument("--tables-only", action="store_true",
                    help="make the document again from --runs without running anything")
    args = ap.parse_args()
    args.argv = sys.argv[1:]
    args.runs = args.runs or ["docs/side-by-side-runs.jsonl"]
    args.domains = [d.strip() for d in args.domains.split(",") if d.strip()]
    for d in args.domains:
        if d not in DOMAINS:
            raise SystemExit("unknown domain %r: the known ones are %s" % (d, ", ".join(DOMAINS)))
    budgets = ([] if args.no_rae_alone else [None]) + \
        [int(b) for b in args.budgets.split(",") if b.strip()]
    runs = read_runs(args.runs)
    if args.tables_only:
        write_doc(args.out, runs, args, budgets)
        return
    if not args.reference or not args.python:
        raise SystemExit("--reference and --python are needed to run (or --tables-only)")
    if not os.access(args.rae, os.X_OK):
        raise SystemExit("%s: no binary (cargo build --release -p rae-cli)" % args.rae)
    for line in prepare_reference.prepare(os.path.abspath(args.reference),
                                          os.path.abspath(args.copy)):
        print(line, file=sys.stderr)
    copy = os.path.abspath(args.copy)
    seen = {key(r) for r in runs}
    with open(args.runs[0], "a") as log:
        def keep(r):
            runs.append(r)
            seen.add(key(r))
            log.write(json.dumps(r) + "\n")
            log.flush()
        for b in budgets:
            for d in args.domains:
                folder, names = problems_of(d)
                chosen = set(sample(names, args.sample))
                for p in names:
                    if p in chosen:
                        for rep in range(1, args.repeats + 1):
                            if ("reference", d, p, b, rep) not in seen:
                                keep(run_reference(copy, args.python, d, p, b, rep, args.timeout))
                    for s in range(1, args.seeds + 1):
                        for rules in ("reference", "ours", "world"):
                            if ("ours-" + rules, d, p, b, s) not in seen:
                                keep(run_ours(args.rae, folder, d, p, b, s, rules))
                print("%s %s %s done" % (d, "RAE alone" if b is None else "UPOM %d" % b, p),
                      file=sys.stderr, flush=True)
    write_doc(args.out, runs, args, budgets)


if __name__ == "__main__":
    main()
