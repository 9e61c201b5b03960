#!/usr/bin/env bash
# Convert the authors' problem files (patras91/rae_release, BSD-3) into this
# project's TOML problem files, one domain after the other.
#
#   tools/reference/convert.sh REFERENCE_CHECKOUT [OUT_DIR]
#
# REFERENCE_CHECKOUT is a checkout of rae_release (for example
# ../shared/reference-code/rae_release); OUT_DIR defaults to
# problems/reference. PYTHON names the interpreter (default python3; the
# converters use only the standard library). Each domain's converter is
# convert_NAME.py beside this script; the output is deterministic, so a
# second run over the same checkout leaves `git status` clean.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
ref="${1:?usage: convert.sh REFERENCE_CHECKOUT [OUT_DIR]}"
out="${2:-$here/../../problems/reference}"
python="${PYTHON:-python3}"
if [ ! -d "$ref/domains" ]; then
    echo "convert.sh: $ref is not a rae_release checkout (no domains/ folder)" >&2
    exit 2
fi
for d in fetch nav explore rescue deliver; do
    if [ ! -f "$here/convert_$d.py" ]; then
        echo "convert.sh: no converter for $d ($here/convert_$d.py)" >&2
        exit 2
    fi
    "$python" "$here/convert_$d.py" "$ref" "$out/$d"
done
cp "$ref/LICENSE.txt" "$out/LICENSE.txt"
