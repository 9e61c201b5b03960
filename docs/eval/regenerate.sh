#!/bin/sh
# Regenerate everything docs/eval/ and EVALUATION.md take from the default
# evaluation: docs/eval/summary.json, the tables between the `rae eval
# report` markers of EVALUATION.md and docs/eval/README.md, and the two
# figures drawn from the summary. About 10 minutes on two cores (release
# build). Run from the repository's root: sh docs/eval/regenerate.sh
# (OUT=DIR keeps the rows elsewhere than /tmp/eval-100x3).
set -eu
out="${OUT:-/tmp/eval-100x3}"
cargo build --release -p rae-cli
rae=target/release/rae
nice -n 10 "$rae" eval --json --out "$out" --ucb raw,normalised > /dev/null
cp "$out/summary.json" docs/eval/summary.json
"$rae" eval report docs/eval/summary.json --write EVALUATION.md --write docs/eval/README.md
"$rae" plot eval-utility docs/eval/summary.json --out docs/eval/utility.png
"$rae" plot eval-ratios docs/eval/summary.json --out docs/eval/ratios.png
echo "regenerated from $out; the prose around the tables is yours to check"
