#!/bin/bash
# The sanity comparison of the README (not a test): the reference, RAE alone
# (--planner None), N runs of every auto problem, one "problemP runS v2 ..." line each.
# Needs a copy of rae_release at $REF (shared/gui.py with its gym imports guarded) and
# a Python 3.7 with numpy at $PY.  Usage: REF=/tmp/rae-fetch PY=/tmp/ref37-fetch/bin/python N=3 reference_rae.sh > ref.txt
cd "${REF:?}"
N=${N:-3}
for p in $(seq 1 123); do
  for s in $(seq 1 $N); do
    out=$(timeout 20 nice "${PY:?}" main.py --domain fetch --problem problem$p --planner None 2>&1 | grep '^v2')
    [ -z "$out" ] && out="TIMEOUT"
    echo "problem$p run$s $(echo $out | tr '\n' '|')"
  done
done
