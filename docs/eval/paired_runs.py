#!/usr/bin/env python3
"""Two `rae eval --out DIR` runs of one plan (same --seed, --scenarios,
--seeds, modes and budgets) that differ in one planner setting (for
example --outcome-keys), paired run by run.

Usage: python3 docs/eval/paired_runs.py A_DIR B_DIR

For each arm (mode, rollouts, UCB rule) it prints each side's mean utility
and the paired difference B - A, every interval over scenarios: a
scenario's seeds are averaged first (they are not independent: scenarios
dominate the variance), then a t 95 % interval over the scenario means.
Standard library only.
"""

import json
import math
import statistics
import sys
from collections import defaultdict
from pathlib import Path


def t975(df):
    """The 0.975 quantile of Student's t (Cornish-Fisher; 1e-4 for df >= 5)."""
    z = 1.959963984540054
    return (z + (z**3 + z) / (4 * df)
            + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * df**2)
            + (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / (384 * df**3))


def rows(folder):
    """Utility by arm, then by (scenario, seed index)."""
    out = defaultdict(dict)
    for path in sorted(Path(folder).glob("runs-*.jsonl")):
        for line in path.read_text().splitlines():
            r = json.loads(line)
            arm = (r["mode"], r["rollouts"], r["deadline_s"], r["ucb"], r["exploration"])
            out[arm][(r["scenario"], r["seed_index"])] = r["utility"]
    if not out:
        sys.exit(f"{folder}: no runs-*.jsonl rows")
    return out


def over_scenarios(values):
    """Mean and t 95 % half-width of the scenario means of {(scenario, seed): x}."""
    by = defaultdict(list)
    for (scenario, _), x in values.items():
        by[scenario].append(x)
    means = [statistics.fmean(xs) for xs in by.values()]
    n = len(means)
    half = t975(n - 1) * statistics.stdev(means) / math.sqrt(n) if n > 1 else float("nan")
    return statistics.fmean(means), half, n


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a, b = rows(sys.argv[1]), rows(sys.argv[2])
    print("| arm | A mean [95 %] | B mean [95 %] | B - A [95 %] | scenarios x seeds |")
    print("|---|---|---|---|---|")
    for arm in sorted(set(a) & set(b), key=str):
        keys = set(a[arm]) & set(b[arm])
        if keys != set(a[arm]) or keys != set(b[arm]):
            sys.exit(f"{arm}: the two runs do not hold the same scenarios and seeds")
        diff = {k: b[arm][k] - a[arm][k] for k in keys}
        cells = []
        for values in (a[arm], b[arm], diff):
            m, h, n = over_scenarios(values)
            cells.append(f"{m:.2f} [{m - h:.2f}, {m + h:.2f}]")
        mode, rollouts, deadline, ucb, c = arm
        budget = f"{rollouts} rollouts" if rollouts is not None else f"{deadline} s"
        seeds = len(keys) // n
        print(f"| {mode} {budget} {ucb} C={c:g} | {' | '.join(cells)} | {n} x {seeds} |")


if __name__ == "__main__":
    main()
