#!/usr/bin/env python3
"""Planning with the other open root tasks in view, against planning each
root alone: `rae eval --domain NAME --modes upom --json --rows FILE` with and
without `--shared-roots`, paired over problems x seeds (the same problems,
seeds and run seeds in both), on the problems with several root tasks.

    python3 tools/shared_roots.py --rae target/debug/rae --out target/shared-roots \
        [--domains fetch nav explore deliver] [--rollouts 10 100 1000] [--seeds 5] \
        [--which open scheduled]

Prints one markdown table per domain: success ratio and efficiency (the
reference's: mean over root tasks of 1 / cost of a root that succeeded) of
each arm with 95% t intervals over problems (each problem's mean over its
seeds), the paired difference (shared minus alone, per problem, then its t
interval over problems), and the planner's CPU seconds per run (one thread
per run, so wall time is CPU time).
"""

import argparse
import json
import math
import os
import subprocess
import sys


def t95(df):
    """The 0.975 quantile of Student's t with df degrees of freedom
    (Cornish-Fisher expansion about the normal's; within 0.1% from df 5)."""
    z = 1.959963984540054
    if df <= 0:
        return float("nan")
    return (z + (z**3 + z) / (4 * df) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * df**2)
            + (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / (384 * df**3))


def mean_ci(xs):
    n = len(xs)
    m = sum(xs) / n
    if n < 2:
        return m, float("nan")
    var = sum((x - m) ** 2 for x in xs) / (n - 1)
    return m, t95(n - 1) * math.sqrt(var / n)


def run(rae, domain, rollouts, seeds, shared, out):
    tag = shared or "alone"
    rows = os.path.join(out, f"{domain}-{rollouts}-{tag}.jsonl")
    summary = os.path.join(out, f"{domain}-{rollouts}-{tag}.json")
    cmd = [rae, "eval", "--domain", domain, "--modes", "upom", "--rollouts", str(rollouts),
           "--seeds", str(seeds), "--json", "--rows", rows]
    if shared:
        cmd += ["--shared-roots", shared]
    with open(summary, "w") as f:
        subprocess.run(cmd, stdout=f, check=True)
    with open(rows) as f:
        return [json.loads(line) for line in f]


def by_run(rows):
    return {(r["scenario"], r["seed_index"]): r for r in rows}


def table(domain, rae, rollouts_list, seeds, out, which):
    lines = [f"### {domain}, --shared-roots {which}", ""]
    lines.append("| rollouts | problems | success alone | success shared | Δ success (paired) "
                 "| efficiency alone | efficiency shared | Δ efficiency (paired) "
                 "| planner CPU s/run alone | shared | × |")
    lines.append("|---:|---:|---|---|---|---|---|---|---:|---:|---:|")
    for n in rollouts_list:
        alone = by_run(run(rae, domain, n, seeds, False, out))
        shared = by_run(run(rae, domain, n, seeds, which, out))
        if alone.keys() != shared.keys():
            sys.exit(f"{domain} at {n}: the two evaluations ran different runs")
        problems = sorted({p for (p, _), r in alone.items() if r["total"] > 1})
        stats = {k: [] for k in ("sa", "ss", "ds", "ea", "es", "de")}
        cpu_a = cpu_s = 0.0
        for p in problems:
            keys = [k for k in alone if k[0] == p]
            for r, s in ((alone[k], shared[k]) for k in keys):
                if r["seed"] != s["seed"]:
                    sys.exit(f"{domain}: run {p} paired with another seed")
            def avg(f, rs):
                return sum(f(r) for r in rs) / len(rs)
            ra = [alone[k] for k in keys]
            rs = [shared[k] for k in keys]
            succ = lambda r: r["collected"] / r["total"]
            eff = lambda r: r["utility"]
            stats["sa"].append(avg(succ, ra))
            stats["ss"].append(avg(succ, rs))
            stats["ds"].append(avg(succ, rs) - avg(succ, ra))
            stats["ea"].append(avg(eff, ra))
            stats["es"].append(avg(eff, rs))
            stats["de"].append(avg(eff, rs) - avg(eff, ra))
            cpu_a += sum(r["planning_s"] for r in ra)
            cpu_s += sum(r["planning_s"] for r in rs)
        runs = len(problems) * seeds
        cell = lambda xs, d: "{:.{d}f} ± {:.{d}f}".format(*mean_ci(xs), d=d)
        lines.append(
            f"| {n} | {len(problems)} | {cell(stats['sa'], 3)} | {cell(stats['ss'], 3)} "
            f"| {cell(stats['ds'], 3)} | {cell(stats['ea'], 4)} | {cell(stats['es'], 4)} "
            f"| {cell(stats['de'], 4)} | {cpu_a / runs:.4f} | {cpu_s / runs:.4f} "
            f"| {cpu_s / cpu_a if cpu_a > 0 else float('nan'):.2f} |")
        print(f"{domain} {n}: done", file=sys.stderr)
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rae", default="target/debug/rae")
    ap.add_argument("--out", default="target/shared-roots")
    ap.add_argument("--domains", nargs="+", default=["fetch", "nav", "explore", "deliver"])
    ap.add_argument("--rollouts", nargs="+", type=int, default=[10, 100, 1000])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--which", nargs="+", default=["open", "scheduled"],
                    help="the --shared-roots values to compare with planning alone")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for d in a.domains:
        for w in a.which:
            print(table(d, a.rae, a.rollouts, a.seeds, a.out, w), flush=True)
            print(flush=True)


if __name__ == "__main__":
    main()
