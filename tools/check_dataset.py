#!/usr/bin/env python3
"""Open a `rae learn data` file the way a Python user would and check it.

Usage: python3 tools/check_dataset.py data/decisions-1-of-1.arrow
Needs pyarrow (and pandas for the Feather route): pip install pyarrow pandas.
Prints the rows, the feature lengths and the first decision; exits 1 when
the file breaks its own schema (docs/learning-data.md).
"""
import json
import sys

import pyarrow.ipc


def main(path):
    table = pyarrow.ipc.open_file(path).read_all()
    meta = json.loads(table.schema.metadata[b"rae.dataset"])
    features = meta["features"]
    n_context, n_candidate = len(features["context"]), len(features["candidate"])
    problems = []
    context = table.column("context").to_pylist()
    if any(len(c) != n_context for c in context):
        problems.append("a context of another length than the schema's")
    for n, cands in zip(table.column("n_candidates").to_pylist(),
                        table.column("candidate_features").to_pylist()):
        if len(cands) != n or any(len(c) != n_candidate for c in cands):
            problems.append("a candidate list that breaks the schema")
            break
    try:
        import pandas
        frame = pandas.read_feather(path)
        if len(frame) != table.num_rows:
            problems.append("pandas reads another number of rows")
    except ImportError:
        frame = None
    print(f"{path}: {table.num_rows} rows, {meta['format']} v{meta['format_version']}, "
          f"{features['domain']} features v{features['version']}: "
          f"context {n_context}, candidate {n_candidate}"
          + ("" if frame is None else f"; pandas {frame.shape}"))
    if table.num_rows:
        row = table.slice(0, 1).to_pylist()[0]
        print(f"first: {row['task']} chose {row['candidate_instance'][row['chosen']]} "
              f"of {row['n_candidates']} (q {row['q']}), root utility {row['root_utility']:.2f}")
    for p in problems:
        print("BROKEN:", p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
